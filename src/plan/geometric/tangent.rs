//! Thesis Algorithm 3.1: initial spiral, common tangent, final spiral; the four spiral
//! combinations (S_i^acc/S_i^dec x S_f^acc/S_f^dec) for each pair of turn directions and each
//! winding of the final turn, the fastest kept.
//!
//! The common tangent (thesis 3.79-3.83 fit cubic splines to the spirals and intersect their
//! tangent-line curves; derived here directly instead): parameterise by the angle `theta >= 0`
//! turned on the initial spiral, so that the tangent's heading is `psi = chi0 + s1 theta`. The
//! final spiral must turn by `phi = (s2 (chi_f - psi)) mod 2 pi + 2 pi m >= 0` (winding `m`).
//! Its free ends are `P1(theta)` (end of S_i) and `P2(theta)` (start of S_f); both have heading
//! `psi` modulo 2 pi, so the segment between them is a common tangent exactly when
//!
//! ```text
//! cross(theta) = cos(psi) (P2 - P1).y - sin(psi) (P2 - P1).x = 0,
//! along(theta) = cos(psi) (P2 - P1).x + sin(psi) (P2 - P1).y >= 0.
//! ```
//! The roots of `cross` are bracketed on a grid of theta in [0, 2 pi] (skipping the jumps of phi
//! when it wraps) and refined by Newton's method (safeguarded by bisection); each gives a leg whose straight segment is
//! Appendix B's profile from the speed at `P1` to the speed at `P2` (when it is long enough).

use super::envelope::Envelope;
use super::path::{Path2, State2};
use super::straight;
use super::turn::{direction_of_turn_sc, Ramp, Spiral};
use std::f64::consts::TAU;

/// How widely to search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Search {
    /// All four pairs of turn directions, or only Appendix A's.
    pub all_turn_pairs: bool,
    /// Extra full turns tried on the final spiral (0 or 1 is plenty).
    pub extra_windings: u32,
    /// Grid intervals over theta in [0, 2 pi].
    pub grid: usize,
    /// Only this combination (see [`FAMILIES`]): lets the wind iteration follow one
    /// continuous family when the fastest one changes under it.
    pub family: Option<usize>,
}

/// The spiral variants tried at each end.
const RAMPS: [Ramp; 4] = [Ramp::Hold, Ramp::Fast, Ramp::Slow, Ramp::Dip];

/// Number of combinations: 4 turn pairs x 4 initial ramps x 4 final ramps x 2 windings.
pub const FAMILIES: usize = 128;

impl Default for Search {
    fn default() -> Self {
        Search {
            all_turn_pairs: false,
            extra_windings: 1,
            grid: SMALL_GRID,
            family: None,
        }
    }
}

/// The winding (extra full turns of the final spiral) of the one family `search` asks for, if
/// it asks for one (numbered as in [`best_leg`]).
pub fn family_winding(search: &Search) -> Option<u32> {
    let windings = search.extra_windings.min(1) + 1;
    search.family.map(|f| (f % windings as usize) as u32)
}

/// The fastest spiral-tangent-spiral leg from `q0` to `qf`, or `None` when no combination has a
/// common tangent long enough for its speed change.
pub fn best_leg(env: &Envelope, q0: &State2, qf: &State2, search: &Search) -> Option<Path2> {
    // The anchors' (sin, cos), shared by the direction of turn and every spiral built there.
    let (sc0, scf) = (q0[2].sin_cos(), qf[2].sin_cos());
    let s1 = direction_of_turn_sc(q0, sc0, (qf[0], qf[1]));
    let s2 = direction_of_turn_sc(qf, scf, (q0[0], q0[1]));
    let pairs = [(s1, s2), (s1, -s2), (-s1, s2), (-s1, -s2)];
    let n_pairs = if search.all_turn_pairs { 4 } else { 1 };
    let rate = |s: f64| {
        if s > 0.0 {
            env.turn_left_radps
        } else {
            env.turn_right_radps
        }
    };
    let mut best: Option<(f64, Path2)> = None;
    let windings = search.extra_windings.min(1) + 1;
    let n_ramps = RAMPS.len() as u32;
    // Family index of (pair, r1, r2, winding), as numbered in [`FAMILIES`].
    let index = |pair: usize, r1: usize, r2: usize, m: u32| {
        ((pair * RAMPS.len() + r1) * RAMPS.len() + r2) * windings as usize + m as usize
    };
    let wanted = |pair: usize, r1: usize, r2: usize, m: u32| {
        search.family.is_none_or(|f| f == index(pair, r1, r2, m))
    };
    // One buffer for the grids of every initial spiral (on the stack up to the default grid's
    // size, the searches' usual one; else on the heap).
    let n_grid = search.grid.clamp(2, MAX_GRID);
    let empty: GridPoint = (0.0, (0.0, 0.0), (0.0, 0.0, 0.0));
    let mut small = [empty; SMALL_GRID + 1];
    let mut large = Vec::new();
    let grid_buf: &mut [GridPoint] = if n_grid <= SMALL_GRID {
        &mut small
    } else {
        large.resize(n_grid + 1, empty);
        &mut large
    };
    // Every winding 0 first: the extra full turn of winding 1 makes those legs slow, and a
    // good best leg lets the bounds below skip most of them.
    for m in 0..windings {
        for (pair, &(d1, d2)) in pairs[..n_pairs].iter().enumerate() {
            if !conditioned(env, rate(d1)) || !conditioned(env, rate(d2)) {
                continue;
            }
            // The final spirals of this pair, built once (on first use).
            let mut finals: [Option<Spiral>; RAMPS.len()] = [None; RAMPS.len()];
            for (i1, r1) in RAMPS.into_iter().enumerate() {
                if !(0..n_ramps).any(|i2| wanted(pair, i1, i2 as usize, m)) {
                    continue;
                }
                let si = Spiral::with_anchor_sc(env, q0, sc0, rate(d1), r1, 1.0);
                // The initial spiral's grid points, shared by every final spiral (built when
                // one of them is searched).
                let mut grid: Option<&[GridPoint]> = None;
                for (i2, r2) in RAMPS.into_iter().enumerate() {
                    if !wanted(pair, i1, i2, m) {
                        continue;
                    }
                    // A winding adds at least a full final turn: no need to try it when that
                    // alone is slower than the best leg so far.
                    let loop_s = TAU * f64::from(m) / rate(d2).abs();
                    if best.as_ref().is_some_and(|(t, _)| loop_s >= *t) {
                        continue;
                    }
                    let sf = *finals[i2].get_or_insert_with(|| {
                        Spiral::with_anchor_sc(env, qf, scf, rate(d2), r2, -1.0)
                    });
                    let tangent = Tangent {
                        si: &si,
                        sf: &sf,
                        chi0: q0[2],
                        chif: qf[2],
                        winding: f64::from(m),
                        inv_w1: 1.0 / si.turn_rate_radps().abs(),
                        inv_w2: 1.0 / sf.turn_rate_radps().abs(),
                    };
                    if best
                        .as_ref()
                        .is_some_and(|(t, _)| tangent.least_turn_time() >= *t)
                    {
                        continue;
                    }
                    let points = match grid {
                        Some(points) => points,
                        None => initial_grid(&si, sc0, d1, search.grid, grid_buf),
                    };
                    grid = Some(points);
                    combination(env, &tangent, points, &mut best);
                }
            }
        }
    }
    best.map(|(_, p)| p)
}

/// Largest size of a spiral's closed-form terms, m: `V_max / |w| + |a| / w^2`.
const MAX_TERM_M: f64 = 5e6;

/// Whether spirals at turn rate `w` can be evaluated to the boundary tolerance (1e-6 m): the
/// closed form (3.78) subtracts terms of size `V / |w|` and `|a| / w^2`, so its rounding error
/// is a few ulps of them (8 ulps of 5e6 m is 9e-9 m). A turn rate near 0 (a nearly straight
/// "turn") fails this and is not used; the other direction still is.
fn conditioned(env: &Envelope, w: f64) -> bool {
    let inv = 1.0 / w.abs();
    let accel = env.accel_up_mps2.max(-env.accel_down_mps2);
    let size = env.speed_max_mps * inv + accel * inv * inv;
    size.is_finite() && size <= MAX_TERM_M
}

/// `x mod 2 pi` in [0, 2 pi) without `fmod` for the moderate angles met here (a few turns).
fn wrap_tau(x: f64) -> f64 {
    let mut y = x;
    for _ in 0..4 {
        if y >= TAU {
            y -= TAU;
        } else if y < 0.0 {
            y += TAU;
        } else {
            return y;
        }
    }
    y.rem_euclid(TAU)
}

/// The tangent equation of one combination at `theta`.
struct Tangent<'a> {
    si: &'a Spiral,
    sf: &'a Spiral,
    chi0: f64,
    chif: f64,
    winding: f64,
    /// 1 / |w1| and 1 / |w2|.
    inv_w1: f64,
    inv_w2: f64,
}

#[derive(Debug, Clone, Copy)]
struct At {
    cross: f64,
    along: f64,
    phi: f64,
}

impl Tangent<'_> {
    fn s1(&self) -> f64 {
        self.si.turn_rate_radps().signum()
    }
    fn s2(&self) -> f64 {
        self.sf.turn_rate_radps().signum()
    }

    /// (t1, t2, psi) for `theta`.
    fn times(&self, theta: f64) -> (f64, f64, f64) {
        let psi = self.chi0 + self.s1() * theta;
        let phi = wrap_tau(self.s2() * (self.chif - psi)) + TAU * self.winding;
        let t1 = theta * self.inv_w1;
        let t2 = phi * self.inv_w2;
        (t1, t2, psi)
    }

    /// The least of t1 + t2 over theta in [0, 2 pi]: piecewise linear in theta, so at an end or
    /// where phi wraps (phi = 2 pi m there).
    fn least_turn_time(&self) -> f64 {
        let wrap = (self.s1() * (self.chif - self.chi0)).rem_euclid(TAU);
        let at_wrap = wrap / self.si.turn_rate_radps().abs()
            + TAU * self.winding / self.sf.turn_rate_radps().abs();
        self.turn_time(0.0).min(self.turn_time(TAU)).min(at_wrap)
    }

    /// t1 + t2 at `theta`: the time spent turning, a lower bound of the leg's time.
    fn turn_time(&self, theta: f64) -> f64 {
        let (t1, t2, _) = self.times(theta);
        t1 + t2
    }

    fn at(&self, theta: f64) -> Eval {
        let (_, _, psi) = self.times(theta);
        self.at_sc(theta, psi.sin_cos())
    }

    /// [`Self::at`] given (sin, cos) of the tangent heading psi.
    fn at_sc(&self, theta: f64, (s, c): (f64, f64)) -> (At, (f64, f64, f64), (f64, f64, f64)) {
        let p1 = self.si.free_end_fast(theta * self.inv_w1, s, c);
        let (at, p2) = self.with_p1(theta, (s, c), p1);
        (at, p1, p2)
    }

    /// [`Self::at`] given psi's (sin, cos) and the initial spiral's free end.
    fn at_p1(&self, theta: f64, sc: (f64, f64), p1: (f64, f64, f64)) -> At {
        self.with_p1(theta, sc, p1).0
    }

    fn with_p1(
        &self,
        theta: f64,
        (s, c): (f64, f64),
        p1: (f64, f64, f64),
    ) -> (At, (f64, f64, f64)) {
        let (_, t2, _) = self.times(theta);
        let p2 = self.sf.free_end_fast(t2, s, c);
        let (dx, dy) = (p2.0 - p1.0, p2.1 - p1.1);
        let at = At {
            cross: c * dy - s * dx,
            along: c * dx + s * dy,
            phi: t2 * self.sf.turn_rate_radps().abs(),
        };
        (at, p2)
    }
}

/// Largest grid (intervals over theta).
const MAX_GRID: usize = 64;

/// The default grid (`Search::default().grid`): grids up to it need no allocation.
const SMALL_GRID: usize = 16;

/// One grid point of an initial spiral: theta, (sin, cos) of psi, and the free end (x, y, V).
type GridPoint = (f64, (f64, f64), (f64, f64, f64));

/// The initial spiral at `grid` + 1 angles evenly spaced over [0, 2 pi] (written into
/// `points`, at least that long, which is returned cut to them). psi advances by
/// `s1 * step` per point: (sin, cos) are rotated instead of recomputed (64 rotations drift by
/// ~1e-14, and roots are refined with exact sines anyway).
fn initial_grid<'a>(
    si: &Spiral,
    chi0_sc: (f64, f64),
    s1: f64,
    grid: usize,
    points: &'a mut [GridPoint],
) -> &'a [GridPoint] {
    let n = grid.clamp(2, MAX_GRID);
    let step = TAU / n as f64;
    let inv_w1 = 1.0 / si.turn_rate_radps().abs();
    let (ds, dc) = (s1 * step).sin_cos();
    let mut sc = chi0_sc;
    for (j, point) in points.iter_mut().enumerate().take(n + 1) {
        let theta = step * j as f64;
        *point = (theta, sc, si.free_end_fast(theta * inv_w1, sc.0, sc.1));
        sc = (sc.0 * dc + sc.1 * ds, sc.1 * dc - sc.0 * ds);
    }
    &points[..=n]
}

fn combination(
    env: &Envelope,
    tangent: &Tangent,
    points: &[GridPoint],
    best: &mut Option<(f64, Path2)>,
) {
    let w2 = tangent.sf.turn_rate_radps().abs();
    // phi at a grid point: cheap (no free end), as `At::phi`.
    let phi_at = |theta: f64| tangent.times(theta).1 * w2;
    let (mut prev_theta, sc, p1) = points[0];
    let first = tangent.at_p1(prev_theta, sc, p1);
    if first.cross == 0.0 {
        finish(env, tangent, 0.0, None, best);
    }
    // The tangent equation at the previous grid point, when evaluated.
    let mut prev = Some(first);
    let mut prev_phi = first.phi;
    // t1 = theta / |w1| alone bounds the leg's time: beyond theta_max no bracket can win.
    let theta_max = best.as_ref().map_or(f64::INFINITY, |(t, _)| {
        t * tangent.si.turn_rate_radps().abs()
    });
    for (j, &(theta, sc, p1)) in points.iter().enumerate().skip(1) {
        if prev_theta > theta_max {
            break;
        }
        let phi = phi_at(theta);
        // phi is continuous between grid points unless it wrapped (a jump of about 2 pi).
        let continuous = (phi - prev_phi).abs() < std::f64::consts::PI;
        // t1 + t2 is linear in theta between grid points (phi continuous), so its smaller end
        // value bounds every leg from this bracket from below: skip brackets that cannot win
        // without evaluating the tangent equation (the free ends) there.
        let turns_s = (prev_theta * tangent.inv_w1 + prev_phi * tangent.inv_w2)
            .min(theta * tangent.inv_w1 + phi * tangent.inv_w2);
        let promising = best.as_ref().is_none_or(|(t, _)| turns_s < *t);
        if !(promising && continuous) {
            (prev, prev_phi, prev_theta) = (None, phi, theta);
            continue;
        }
        let before = match prev {
            Some(at) => at,
            None => {
                let (t, sc, p1) = points[j - 1];
                tangent.at_p1(t, sc, p1)
            }
        };
        let cur = tangent.at_p1(theta, sc, p1);
        if cur.cross == 0.0 || before.cross * cur.cross < 0.0 {
            // Only tangents flown forward are legs; a root whose ends both point backward
            // cannot be one.
            if cur.along >= 0.0 || before.along >= 0.0 {
                let (root, at) = refine(tangent, prev_theta, before.cross, theta, cur.cross);
                finish(env, tangent, root, at, best);
            }
        }
        (prev, prev_phi, prev_theta) = (Some(cur), cur.phi, theta);
    }
}

/// A root of `cross` in a bracket `[a, b]` (opposite signs or a zero end), to a cross-track
/// residual of 1e-10 m (the miss at the target; the boundary tolerance is 1e-6 m), by Newton's
/// method safeguarded by bisection. The derivative is free: the free ends move along the
/// tangent's heading as theta changes (dP1/dtheta = V1 (cos psi, sin psi) / |w1|, and P2 the
/// same with V2 / |w2|), so only the rotation of the heading changes `cross`:
/// `d cross / d theta = -s1 along` (derived from the definitions in the module header).
/// Also returns the tangent equation at the root when it was the last point evaluated (the
/// leg is built from it).
fn refine(tangent: &Tangent, mut a: f64, mut fa: f64, mut b: f64, fb: f64) -> (f64, Option<Eval>) {
    if fb == 0.0 || fb.abs() < 1e-10 {
        return (b, None);
    }
    // The first point: regula falsi.
    let mut x = b - fb * (b - a) / (fb - fa);
    for _ in 0..100 {
        if !(x.is_finite() && x > a.min(b) && x < a.max(b)) {
            x = 0.5 * (a + b);
        }
        let eval = tangent.at(x);
        let f = eval.0;
        if f.cross == 0.0 || f.cross.abs() < 1e-10 {
            return (x, Some(eval));
        }
        if f.cross * fa < 0.0 {
            b = x;
        } else {
            (a, fa) = (x, f.cross);
        }
        if (b - a).abs() <= 1e-15 * (1.0 + b.abs()) {
            return (x, Some(eval));
        }
        x -= f.cross / (-tangent.s1() * f.along);
    }
    (x, None)
}

/// [`Tangent::at`]: the tangent equation and both free ends.
type Eval = (At, (f64, f64, f64), (f64, f64, f64));

/// Builds the leg of a tangent root (`eval`: `tangent.at(theta)` if known) and keeps it if it
/// is the fastest so far.
fn finish(
    env: &Envelope,
    tangent: &Tangent,
    theta: f64,
    eval: Option<Eval>,
    best: &mut Option<(f64, Path2)>,
) {
    let (at, p1, p2) = eval.unwrap_or_else(|| tangent.at(theta));
    // A root of cross with a (slightly) negative along is a zero-length tangent up to rounding.
    if at.along < -1e-9 {
        return;
    }
    let Some(line) = straight::fastest(env, at.along.max(0.0), p1.2, p2.2) else {
        return;
    };
    let (t1, t2, _) = tangent.times(theta);
    let total = t1 + t2 + straight::duration_s(&line);
    if best.as_ref().is_some_and(|(t, _)| *t <= total) {
        return;
    }
    let mut path = Path2::new(*tangent.si.anchor());
    let pieces = tangent
        .si
        .pieces(t1)
        .into_iter()
        .chain(line)
        .chain(tangent.sf.pieces(t2));
    for piece in pieces {
        if !path.push(piece) {
            return;
        }
    }
    *best = Some((total, path));
}

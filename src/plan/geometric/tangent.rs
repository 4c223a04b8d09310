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
//! when it wraps) and refined by the Illinois method; each gives a leg whose straight segment is
//! Appendix B's profile from the speed at `P1` to the speed at `P2` (when it is long enough).

use super::path::{Path2, State2};
use super::straight;
use super::turn::{direction_of_turn, Ramp, Spiral};
use super::Envelope;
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
const RAMPS: [Ramp; 3] = [Ramp::Hold, Ramp::Fast, Ramp::Slow];

/// Number of combinations: 4 turn pairs x 3 initial ramps x 3 final ramps x 2 windings.
pub const FAMILIES: usize = 72;

impl Default for Search {
    fn default() -> Self {
        Search {
            all_turn_pairs: false,
            extra_windings: 1,
            grid: 16,
            family: None,
        }
    }
}

/// The fastest spiral-tangent-spiral leg from `q0` to `qf`, or `None` when no combination has a
/// common tangent long enough for its speed change.
pub fn best_leg(env: &Envelope, q0: &State2, qf: &State2, search: &Search) -> Option<Path2> {
    let s1 = direction_of_turn(q0, (qf[0], qf[1]));
    let s2 = direction_of_turn(qf, (q0[0], q0[1]));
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
    let mut family = 0;
    let windings = search.extra_windings.min(1) as usize + 1;
    // Whether the families `family .. family + n` include the one searched for (if any): the
    // spirals of a block are built only when they are searched.
    let wanted = |family: usize, n: usize| {
        search
            .family
            .is_none_or(|f| (family..family + n).contains(&f))
    };
    for &(d1, d2) in &pairs[..n_pairs] {
        for r1 in RAMPS {
            if !wanted(family, RAMPS.len() * windings) {
                family += RAMPS.len() * windings;
                continue;
            }
            let si = Spiral::initial(env, q0, rate(d1), r1);
            // The initial spiral's grid points are shared by every final spiral.
            let grid = initial_grid(&si, q0[2], d1, search.grid);
            for r2 in RAMPS {
                if !wanted(family, windings) {
                    family += windings;
                    continue;
                }
                let sf = Spiral::terminal(env, qf, rate(d2), r2);
                for m in 0..=search.extra_windings.min(1) {
                    family += 1;
                    if search.family.is_some_and(|f| f != family - 1) {
                        continue;
                    }
                    // A winding adds at least a full final turn: no need to try it when that
                    // alone is slower than the best leg so far.
                    let loop_s = TAU * f64::from(m) / sf.turn_rate_radps().abs();
                    if best.as_ref().is_some_and(|(t, _)| loop_s >= *t) {
                        continue;
                    }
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
                    combination(env, &tangent, &grid, &mut best);
                }
            }
        }
    }
    best.map(|(_, p)| p)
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

    fn at(&self, theta: f64) -> (At, (f64, f64, f64), (f64, f64, f64)) {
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

/// One grid point of an initial spiral: theta, (sin, cos) of psi, and the free end (x, y, V).
type GridPoint = (f64, (f64, f64), (f64, f64, f64));

/// The initial spiral at `grid` + 1 angles evenly spaced over [0, 2 pi]. psi advances by
/// `s1 * step` per point: (sin, cos) are rotated instead of recomputed (64 rotations drift by
/// ~1e-14, and roots are refined with exact sines anyway).
fn initial_grid(
    si: &Spiral,
    chi0: f64,
    s1: f64,
    grid: usize,
) -> ([GridPoint; MAX_GRID + 1], usize) {
    let n = grid.clamp(2, MAX_GRID);
    let step = TAU / n as f64;
    let inv_w1 = 1.0 / si.turn_rate_radps().abs();
    let (ds, dc) = (s1 * step).sin_cos();
    let mut sc = chi0.sin_cos();
    let mut points = [(0.0, (0.0, 0.0), (0.0, 0.0, 0.0)); MAX_GRID + 1];
    for (j, point) in points.iter_mut().enumerate().take(n + 1) {
        let theta = step * j as f64;
        *point = (theta, sc, si.free_end_fast(theta * inv_w1, sc.0, sc.1));
        sc = (sc.0 * dc + sc.1 * ds, sc.1 * dc - sc.0 * ds);
    }
    (points, n)
}

fn combination(
    env: &Envelope,
    tangent: &Tangent,
    (points, n): &([GridPoint; MAX_GRID + 1], usize),
    best: &mut Option<(f64, Path2)>,
) {
    let (mut prev_theta, sc, p1) = points[0];
    let mut prev = tangent.at_p1(prev_theta, sc, p1);
    if prev.cross == 0.0 {
        finish(env, tangent, 0.0, best);
    }
    // t1 = theta / |w1| alone bounds the leg's time: beyond theta_max no bracket can win.
    let theta_max = best.as_ref().map_or(f64::INFINITY, |(t, _)| {
        t * tangent.si.turn_rate_radps().abs()
    });
    for &(theta, sc, p1) in &points[1..=*n] {
        if prev_theta > theta_max {
            break;
        }
        let cur = tangent.at_p1(theta, sc, p1);
        // phi is continuous between grid points unless it wrapped (a jump of about 2 pi).
        let continuous = (cur.phi - prev.phi).abs() < std::f64::consts::PI;
        // t1 + t2 is linear in theta between grid points (phi continuous), so its smaller end
        // value bounds every leg from this bracket from below: skip brackets that cannot win.
        let turns_s = (prev_theta * tangent.inv_w1 + prev.phi * tangent.inv_w2)
            .min(theta * tangent.inv_w1 + cur.phi * tangent.inv_w2);
        let promising = best.as_ref().is_none_or(|(t, _)| turns_s < *t);
        if promising && continuous && (cur.cross == 0.0 || prev.cross * cur.cross < 0.0) {
            // Only tangents flown forward are legs; a root whose ends both point backward
            // cannot be one.
            if cur.along >= 0.0 || prev.along >= 0.0 {
                let root = illinois(tangent, prev_theta, prev.cross, theta, cur.cross);
                finish(env, tangent, root, best);
            }
        }
        prev = cur;
        prev_theta = theta;
    }
}

/// Illinois regula falsi on `cross` over a bracket `[a, b]` (opposite signs or a zero end),
/// to a cross-track residual of 1e-10 m (the miss at the target; the boundary tolerance is
/// 1e-6 m).
fn illinois(tangent: &Tangent, mut a: f64, mut fa: f64, mut b: f64, mut fb: f64) -> f64 {
    for _ in 0..100 {
        if fb == 0.0 || fb.abs() < 1e-10 || (b - a).abs() <= 1e-15 * (1.0 + b.abs()) {
            return b;
        }
        let c = b - fb * (b - a) / (fb - fa);
        let c = if c.is_finite() && c > a.min(b) && c < a.max(b) {
            c
        } else {
            0.5 * (a + b)
        };
        let fc = tangent.at(c).0.cross;
        if fc * fb < 0.0 {
            (a, fa) = (b, fb);
        } else {
            fa *= 0.5;
        }
        (b, fb) = (c, fc);
    }
    b
}

/// Builds the leg of a tangent root and keeps it if it is the fastest so far.
fn finish(env: &Envelope, tangent: &Tangent, theta: f64, best: &mut Option<(f64, Path2)>) {
    let (at, p1, p2) = tangent.at(theta);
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

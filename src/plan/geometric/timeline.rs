//! A leg in time: the planar air-relative path, the path-angle profile along it and the wind
//! drift, evaluated at any point without allocation. The leg is cut into cells (a planar piece,
//! further split where the path-angle profile changes formula); in each cell the planar state is
//! a closed form of the planar time `tau`, and the time is `t = int dtau / cos(gamma)` (exact
//! when gamma is constant on the cell, 8-point Gauss-Legendre per second otherwise).

use super::path::{propagate, Path2, Piece, State2};
use super::vertical::Profile;
use crate::plan::Sample;
use nalgebra::Vector3;

/// A leg ready to be evaluated, its duration computed once (the searches compare legs by it
/// many times).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Leg {
    path: Path2,
    profile: Profile,
    z0_m: f64,
    /// The drift added to the air-relative track; the duration does not depend on it.
    pub wind_mps: Vector3<f64>,
    duration_s: f64,
}

/// One cell: constant planar controls and one path-angle formula.
#[derive(Debug, Clone, Copy)]
pub struct Cell {
    pub start: State2,
    pub piece: Piece,
    /// Arclength at the cell's start, m.
    pub s0_m: f64,
    /// Time at the cell's start, s.
    pub t0_s: f64,
    /// Planar duration, s.
    pub tau_s: f64,
}

/// Upper bound on the samples of one leg (the step grows beyond it).
pub const MAX_SAMPLES: f64 = 200_000.0;

/// The default sampling step, s (planar time).
pub const DEFAULT_STEP_S: f64 = 0.1;

/// The sampling step of `leg` for a requested step (`Options::sample_step_s`; the default when
/// not positive): at least 1 ms, and at most [`MAX_SAMPLES`] samples per leg (a
/// leg of days from extreme limits is sampled more coarsely rather than exhausting memory).
/// The clearance check uses the same step, so that every sample is checked.
pub(crate) fn sample_step_s(requested_s: f64, leg: &Leg) -> f64 {
    let step = if requested_s > 0.0 {
        requested_s.max(1e-3)
    } else {
        DEFAULT_STEP_S
    };
    step.max(leg.duration_s() / MAX_SAMPLES)
}

const GL_X: [f64; 4] = [
    0.183_434_642_495_649_8,
    0.525_532_409_916_329,
    0.796_666_477_413_626_7,
    0.960_289_856_497_536_3,
];
const GL_W: [f64; 4] = [
    0.362_683_783_378_362,
    0.313_706_645_877_887_3,
    0.222_381_034_453_374_5,
    0.101_228_536_290_376_3,
];

/// Planar time to fly `ds` from speed `v` at acceleration `a` (the root of `v t + a t^2/2 = ds`
/// in its cancellation-free form `2 ds / (v + sqrt(v^2 + 2 a ds))`).
fn tau_for(ds: f64, v: f64, a: f64) -> f64 {
    let disc = (v * v + 2.0 * a * ds).max(0.0);
    let den = v + disc.sqrt();
    if den > 0.0 {
        2.0 * ds / den
    } else {
        0.0
    }
}

impl Leg {
    pub fn new(path: Path2, profile: Profile, z0_m: f64, wind_mps: Vector3<f64>) -> Self {
        let mut leg = Leg {
            path,
            profile,
            z0_m,
            wind_mps,
            duration_s: 0.0,
        };
        let mut end = 0.0;
        leg.walk(false, |c, dt| {
            end = c.t0_s + dt;
            true
        });
        leg.duration_s = end;
        leg
    }

    /// The path-angle profile.
    pub fn profile(&self) -> &Profile {
        &self.profile
    }

    /// Calls `f` on every cell in flight order, with the cell's time (`cell_time(cell,
    /// tau_s)`); stops early when it returns `false`.
    pub fn for_each_cell(&self, f: impl FnMut(&Cell, f64) -> bool) {
        self.walk(true, f);
    }

    /// The cells with their times. Without `positions` only the speed, arclength and time of
    /// each cell are tracked (enough for [`Self::cell_time`], which uses nothing else), and the
    /// cells' start positions and headings are left at the piece's start: the same arithmetic
    /// as with them (the speed is `V0 + a t` in both closed forms of `propagate`), without the
    /// trigonometry.
    fn walk(&self, positions: bool, mut f: impl FnMut(&Cell, f64) -> bool) {
        let breaks = self.profile.breaks_m();
        let mut q = self.path.start;
        let (mut s, mut t) = (0.0, 0.0);
        let at = |q: &State2, piece: &Piece, tau: f64| {
            if positions {
                propagate(q, piece, tau)
            } else {
                [q[0], q[1], q[2], q[3] + piece.accel_mps2 * tau]
            }
        };
        for piece in self.path.pieces() {
            let len = piece.length_m(q[3]);
            let mut tau_done = 0.0;
            let mut cut = [f64::INFINITY; 2];
            for (c, b) in cut.iter_mut().zip(breaks) {
                if b > s && b < s + len {
                    *c = tau_for(b - s, q[3], piece.accel_mps2).min(piece.duration_s);
                }
            }
            cut.sort_by(f64::total_cmp);
            for end in cut.into_iter().chain([piece.duration_s]) {
                if end <= tau_done || end.is_nan() || end > piece.duration_s {
                    continue;
                }
                let cell = Cell {
                    start: at(&q, piece, tau_done),
                    piece: Piece::new(end - tau_done, piece.turn_rate_radps, piece.accel_mps2),
                    s0_m: s + Piece::new(tau_done, 0.0, piece.accel_mps2).length_m(q[3]),
                    t0_s: t,
                    tau_s: end - tau_done,
                };
                let dt = self.cell_time(&cell, cell.tau_s);
                if !f(&cell, dt) {
                    return;
                }
                t += dt;
                tau_done = end;
            }
            q = at(&q, piece, piece.duration_s);
            s += len;
        }
    }

    /// Time from the cell's start to planar time `tau` into it.
    pub fn cell_time(&self, cell: &Cell, tau: f64) -> f64 {
        if self.profile.is_flat() {
            return tau;
        }
        let mid = cell.s0_m + 0.5 * cell.piece.length_m(cell.start[3]);
        let (gamma, slope) = self.profile.gamma_at(mid);
        if slope == 0.0 {
            return tau / gamma.cos();
        }
        let n = tau.ceil().clamp(1.0, 1e6) as usize;
        let h = tau / n as f64;
        let (v, a) = (cell.start[3], cell.piece.accel_mps2);
        let mut total = 0.0;
        for i in 0..n {
            let c = (i as f64 + 0.5) * h;
            for (x, w) in GL_X.iter().zip(GL_W) {
                for u in [c - 0.5 * h * x, c + 0.5 * h * x] {
                    let s = cell.s0_m + v * u + 0.5 * a * u * u;
                    total += 0.5 * h * w / self.profile.gamma_at(s).0.cos();
                }
            }
        }
        total
    }

    /// Every sample of the leg, about `step_s` apart in planar time and at every cell boundary,
    /// time stamps shifted by `offset_s`, appended to `out` (the first one too: the caller
    /// drops it when joining legs).
    pub fn samples(&self, step_s: f64, offset_s: f64, out: &mut Vec<Sample>) {
        let mut last: Option<(Cell, f64)> = None;
        self.for_each_cell(|cell, dt| {
            let n = (cell.tau_s / step_s).ceil().clamp(1.0, 1e7) as usize;
            let h = cell.tau_s / n as f64;
            for i in 0..n {
                let tau = h * i as f64;
                let t = cell.t0_s + self.cell_time(cell, tau);
                push(out, self.sample(cell, tau, t, offset_s));
            }
            last = Some((*cell, cell.t0_s + dt));
            true
        });
        match last {
            Some((cell, t)) => push(out, self.sample(&cell, cell.tau_s, t, offset_s)),
            None => {
                // A leg of no pieces (start = target): one sample; the caller adds a second.
                let cell = Cell {
                    start: self.path.start,
                    piece: Piece::default(),
                    s0_m: 0.0,
                    t0_s: 0.0,
                    tau_s: 0.0,
                };
                push(out, self.sample(&cell, 0.0, 0.0, offset_s));
            }
        }
    }

    /// Duration of the leg, s.
    pub fn duration_s(&self) -> f64 {
        self.duration_s
    }

    /// The ground-frame configuration the leg ends in.
    pub fn end(&self) -> crate::ir::Configuration {
        let q = self.path.end();
        let total = self.profile.total_m;
        crate::ir::Configuration {
            position_m: Vector3::new(q[0], q[1], self.z0_m + self.profile.dz_at(total))
                + self.wind_mps * self.duration_s,
            path_angle_rad: self.profile.gamma_at(total).0,
            heading_rad: crate::ir::normalise_heading(q[2]),
            speed_mps: q[3],
        }
    }

    /// The sample at planar time `tau` into `cell`, at time `t_s` (given, so that it can be
    /// the exact cumulative time), with `offset_s` added to the time stamp.
    pub fn sample(&self, cell: &Cell, tau: f64, t_s: f64, offset_s: f64) -> Sample {
        let q = propagate(&cell.start, &cell.piece, tau);
        let s = cell.s0_m + Piece::new(tau, 0.0, cell.piece.accel_mps2).length_m(cell.start[3]);
        let (gamma, slope) = self.profile.gamma_at(s.min(self.profile.total_m));
        let cg = gamma.cos();
        let z = self.z0_m + self.profile.dz_at(s.min(self.profile.total_m));
        let air = Vector3::new(q[0], q[1], z);
        Sample {
            t_s: offset_s + t_s,
            position_m: air + self.wind_mps * t_s,
            path_angle_rad: gamma,
            heading_rad: q[2],
            speed_mps: q[3],
            control: Vector3::new(
                slope * q[3] * cg,
                cell.piece.turn_rate_radps * cg,
                cell.piece.accel_mps2 * cg,
            ),
        }
    }
}

/// Appends `s`, replacing the previous sample when the two are closer than 1e-9 s in time (a
/// piece shorter than that, from rounding): the later state wins, except over the first sample.
fn push(out: &mut Vec<Sample>, s: Sample) {
    let close = out.last().is_some_and(|p| s.t_s - p.t_s < 1e-9);
    if !close {
        out.push(s);
    } else if out.len() > 1 {
        if let Some(p) = out.last_mut() {
            *p = s;
        }
    }
}

//! Initial guesses on the collocation grid.
//!
//! Without a warm start, the peer's documented policy (`mintime_casadi.py`, "Initial-guess
//! policy"), so that both solvers start from the same point: `T0 = max(|p_f - p_0| / V_avg,
//! 1 s)` with `V_avg = (V_min + V_max) / 2` (wind ignored); positions on the straight segment
//! at constant rate; path angle and heading blended linearly between their boundary values;
//! `V = V_avg` at interior points; controls 0. With a warm start (e.g. the fast geometric
//! generator's trajectory), its states and controls interpolated linearly in time, stretched
//! to the grid's duration, the heading shifted linearly so that it meets the winding's target.

use super::dynamics::Model;
use super::transcription::Transcription;
use crate::ir::Configuration;
use crate::plan::trajectory::{Sample, Trajectory};

/// The peer's duration guess, s.
pub(crate) fn duration_guess_s(from: &Configuration, to: &Configuration, v_avg: f64) -> f64 {
    ((to.position_m - from.position_m).norm() / v_avg).max(1.0)
}

/// The state vector of a configuration for `model`, with heading `chi`.
pub(crate) fn state_of(model: Model, c: &Configuration, chi: f64) -> Vec<f64> {
    let p = &c.position_m;
    match model {
        Model::Spatial => vec![p.x, p.y, p.z, c.path_angle_rad, chi, c.speed_mps],
        Model::Planar => vec![p.x, p.y, chi, c.speed_mps],
    }
}

fn sample_state(model: Model, s: &Sample) -> (Vec<f64>, Vec<f64>) {
    let p = &s.position_m;
    let u = &s.control;
    match model {
        Model::Spatial => (
            vec![p.x, p.y, p.z, s.path_angle_rad, s.heading_rad, s.speed_mps],
            vec![u.x, u.y, u.z],
        ),
        Model::Planar => (vec![p.x, p.y, s.heading_rad, s.speed_mps], vec![u.y, u.z]),
    }
}

/// Linear interpolation of a trajectory's states and controls at `t` (clamped to its span).
fn interpolate(model: Model, traj: &Trajectory, t: f64) -> Option<(Vec<f64>, Vec<f64>)> {
    let s = &traj.samples;
    let i = s.partition_point(|x| x.t_s <= t);
    let (a, b) = match i {
        0 => (s.first()?, s.first()?),
        i if i >= s.len() => (s.last()?, s.last()?),
        i => (&s[i - 1], &s[i]),
    };
    let (xa, ua) = sample_state(model, a);
    let (xb, ub) = sample_state(model, b);
    let w = if b.t_s > a.t_s {
        ((t - a.t_s) / (b.t_s - a.t_s)).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let lerp = |p: &[f64], q: &[f64]| -> Vec<f64> {
        p.iter().zip(q).map(|(p, q)| p + w * (q - p)).collect()
    };
    Some((lerp(&xa, &xb), lerp(&ua, &ub)))
}

/// Fills `z` (whose free duration is already set) with the guess. `x0`, `xf` are the boundary
/// states (heading of the winding), `angles` the indices blended linearly.
pub(crate) fn fill(
    tr: &Transcription,
    z: &mut [f64],
    x0: &[f64],
    xf: &[f64],
    v_avg: f64,
    warm: Option<&Trajectory>,
) {
    let times = tr.times(z);
    let total = tr.total(z).max(f64::MIN_POSITIVE);
    let (nx, nu) = (tr.nx(), tr.nu());
    let chi = tr.model.npos() + if tr.model == Model::Spatial { 1 } else { 0 };
    let last = tr.last_point();
    let warm = warm.filter(|w| w.samples.len() >= 2 && w.duration_s() > 0.0);
    let warm_ends = warm.and_then(|w| {
        let a = sample_state(tr.model, w.samples.first()?).0;
        let b = sample_state(tr.model, w.samples.last()?).0;
        Some((a[chi], b[chi]))
    });
    for (p, t) in times.iter().enumerate() {
        let s = (t / total).clamp(0.0, 1.0);
        let (xc, uc) = (tr.x_col(p), tr.u_col(p));
        let (state, control) = match (warm, warm_ends) {
            (Some(w), Some((c0, cf))) => match interpolate(tr.model, w, s * w.duration_s()) {
                Some((mut x, u)) => {
                    x[chi] += (1.0 - s) * (x0[chi] - c0) + s * (xf[chi] - cf);
                    (x, u)
                }
                None => (x0.to_vec(), vec![0.0; nu]),
            },
            _ => {
                let mut x: Vec<f64> = x0.iter().zip(xf).map(|(a, b)| a + s * (b - a)).collect();
                if p != 0 && p != last {
                    x[nx - 1] = v_avg;
                }
                (x, vec![0.0; nu])
            }
        };
        z[xc..xc + nx].copy_from_slice(&state);
        z[uc..uc + nu].copy_from_slice(&control);
    }
}

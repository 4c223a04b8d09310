//! The planner's own check: re-integrate the control samples open loop with RK4 from the
//! initial configuration and measure the final-state error.
//!
//! The control between samples is the one the transcription assumes: linear between nodes
//! (trapezoidal), the quadratic through node, midpoint and node (Hermite-Simpson), saturated
//! to the limits (the quadratic may overshoot them between samples; what is flown is
//! clamped). The wind is each phase's constant forecast; intervals never straddle a switching
//! time. Each interval takes [`SUBSTEPS`] RK4 steps (global error O(h^4), far below the
//! collocation's own O(h^2) or O(h^4) error).

use super::dynamics::Model;
use super::transcription::Transcription;
use super::Defects;
use crate::ir::Limits;
use crate::model::kinematic::{Kinematic, Planar, RateLimits};
use crate::model::{Dynamics, WindSample};
use crate::sim::integrate::rk4_step;
use nalgebra::SVector;

/// RK4 steps per collocation interval.
pub(crate) const SUBSTEPS: usize = 20;

/// Final-state error of the re-integration: `(position error norm m, max |error| over path
/// angle, heading (rad) and speed (m/s))`.
pub(crate) fn reintegration_error(tr: &Transcription, z: &[f64], limits: &Limits) -> (f64, f64) {
    let rates = RateLimits::from_limits(limits);
    match tr.model {
        Model::Spatial => run::<6, 3>(&Kinematic { limits: rates }, tr, z, 3),
        Model::Planar => run::<4, 2>(&Planar { limits: rates }, tr, z, 2),
    }
}

fn run<const N: usize, const M: usize>(
    dynamics: &impl Dynamics<N, M>,
    tr: &Transcription,
    z: &[f64],
    npos: usize,
) -> (f64, f64) {
    let durations = tr.durations(z);
    let u_at = |p: usize| SVector::<f64, M>::from_column_slice(&z[tr.u_col(p)..tr.u_col(p) + M]);
    let x_at = |p: usize| SVector::<f64, N>::from_column_slice(&z[tr.x_col(p)..tr.x_col(p) + N]);
    let mut x = x_at(0);
    for pair in tr.nodes.windows(2) {
        let (k0, k1) = (pair[0], pair[1]);
        let phase = tr.points[k1].phase;
        let h = durations[phase] / tr.phases[phase].intervals as f64;
        let wind = WindSample::steady(tr.phases[phase].wind_mps);
        let (u0, u1) = (u_at(k0), u_at(k1));
        let um = match tr.defects {
            Defects::HermiteSimpson => Some(u_at(k0 + 1)),
            Defects::Trapezoidal => None,
        };
        let control = |s: f64| -> SVector<f64, M> {
            let u = match um {
                None => u0 * (1.0 - s) + u1 * s,
                Some(um) => {
                    u0 * ((1.0 - s) * (1.0 - 2.0 * s))
                        + um * (4.0 * s * (1.0 - s))
                        + u1 * (s * (2.0 * s - 1.0))
                }
            };
            dynamics.saturate(&u)
        };
        let f = |t: f64, x: &SVector<f64, N>| {
            let s = if h > 0.0 { t / h } else { 0.0 };
            dynamics.derivative(x, &control(s), &wind)
        };
        let dt = h / SUBSTEPS as f64;
        for i in 0..SUBSTEPS {
            x = rk4_step(&f, i as f64 * dt, &x, dt);
        }
    }
    let target = x_at(tr.last_point());
    let e = x - target;
    let pos = e.rows(0, npos).norm();
    let rest = e.rows(npos, N - npos).amax();
    (pos, rest)
}

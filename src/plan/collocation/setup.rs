//! Setting up one nonlinear program: wind phases of a hypothesis, bounds, scales, the
//! boundary configurations, the clearance pairs, the starting point.

use super::dynamics::Model;
use super::guess;
use super::sqp::Nlp;
use super::transcription::{Phase, Transcription};
use super::Options;
use crate::plan::trajectory::{LegProblem, Trajectory};
use std::f64::consts::PI;

/// A lower bound on the duration, to skip wind hypotheses that end before it: the climb at
/// `V_max sin(gamma_max)` plus the vertical wind, the horizontal distance at `V_max` plus the
/// strongest horizontal forecast.
pub(super) fn lower_bound_s(problem: &LegProblem) -> f64 {
    let l = problem.limits;
    let d = problem.to.position_m - problem.from.position_m;
    let mut winds = vec![problem.wind_at(problem.start_s)];
    winds.extend(problem.wind.switching_times().map(|t| problem.wind_at(t)));
    let w_xy = winds.iter().map(|w| w.xy().norm()).fold(0.0, f64::max);
    let w_z = winds.iter().map(|w| w.z.abs()).fold(0.0, f64::max);
    let horizontal = d.xy().norm() / (l.speed_mps.max + w_xy);
    let vertical = match &l.vertical {
        Some(v) => {
            let g = v.path_angle_rad.min.abs().max(v.path_angle_rad.max.abs());
            d.z.abs() / (l.speed_mps.max * g.sin() + w_z)
        }
        None => 0.0,
    };
    let b = horizontal.max(vertical);
    if b.is_finite() {
        b
    } else {
        0.0
    }
}

/// Hypothesis `hyp`: the leg ends during the forecast segment after `breaks[hyp - 1]`; the
/// earlier phases end at the switching times, the last one is free (bounded to its segment).
pub(super) fn phases(problem: &LegProblem, breaks: &[f64], hyp: usize, n: usize) -> Vec<Phase> {
    let count = hyp + 1;
    let each = n / count;
    let mut out = Vec::with_capacity(count);
    let mut t0 = 0.0;
    for j in 0..count {
        let wind = problem.wind_at(problem.start_s + t0);
        let intervals = if j + 1 == count {
            n - each * (count - 1)
        } else {
            each
        };
        let fixed_s = (j + 1 < count).then(|| breaks[j] - t0);
        out.push(Phase {
            wind_mps: wind,
            intervals,
            fixed_s,
        });
        if j < breaks.len() {
            t0 = breaks[j];
        }
    }
    out
}

/// Largest duration of a leg, s.
const MAX_DURATION_S: f64 = 1e4;
/// Smallest duration of the free phase, s.
const MIN_DURATION_S: f64 = 1e-2;

pub(super) fn build<'a>(
    problem: &'a LegProblem,
    options: &Options,
    model: Model,
    phases: Vec<Phase>,
    chi_f: f64,
) -> Nlp<'a> {
    let l = problem.limits;
    let fixed_before: f64 = phases.iter().filter_map(|p| p.fixed_s).sum();
    let segment_end = {
        let breaks: Vec<f64> = problem
            .wind
            .switching_times()
            .map(|t| t - problem.start_s)
            .filter(|t| *t > 0.0)
            .collect();
        breaks.get(phases.len() - 1).copied()
    };
    let tr = Transcription::new(model, options.defects, phases);
    let n = tr.n_vars();
    let (nx, nu) = (tr.nx(), tr.nu());
    let mut lb = vec![f64::NEG_INFINITY; n];
    let mut ub = vec![f64::INFINITY; n];
    let mut scale = vec![1.0; n];
    let v_avg = 0.5 * (l.speed_mps.min + l.speed_mps.max);
    let dist = (problem.to.position_m - problem.from.position_m)
        .norm()
        .max(1.0);
    let t0 = guess::duration_guess_s(&problem.from, &problem.to, v_avg);
    // (min, max, typical size) of each state; (min, max) of each control.
    type Bounds = (Vec<(f64, f64, f64)>, Vec<(f64, f64)>);
    let (state_bounds, control_bounds): Bounds = match model {
        Model::Spatial => {
            let v = l.vertical.unwrap_or(crate::ir::VerticalLimits {
                path_angle_rad: crate::ir::Interval { min: 0.0, max: 0.0 },
                climb_rate_radps: crate::ir::Interval { min: 0.0, max: 0.0 },
            });
            let inf = f64::INFINITY;
            (
                vec![
                    (-inf, inf, dist),
                    (-inf, inf, dist),
                    (-inf, inf, dist),
                    (v.path_angle_rad.min, v.path_angle_rad.max, 0.5),
                    (-inf, inf, PI),
                    (l.speed_mps.min, l.speed_mps.max, l.speed_mps.max),
                ],
                vec![
                    (v.climb_rate_radps.min, v.climb_rate_radps.max),
                    (l.turn_rate_radps.min, l.turn_rate_radps.max),
                    (l.accel_mps2.min, l.accel_mps2.max),
                ],
            )
        }
        Model::Planar => {
            let inf = f64::INFINITY;
            (
                vec![
                    (-inf, inf, dist),
                    (-inf, inf, dist),
                    (-inf, inf, PI),
                    (l.speed_mps.min, l.speed_mps.max, l.speed_mps.max),
                ],
                vec![
                    (l.turn_rate_radps.min, l.turn_rate_radps.max),
                    (l.accel_mps2.min, l.accel_mps2.max),
                ],
            )
        }
    };
    for p in 0..tr.points.len() {
        for (i, (lo, hi, s)) in state_bounds.iter().enumerate() {
            let j = tr.x_col(p) + i;
            (lb[j], ub[j], scale[j]) = (*lo, *hi, *s);
        }
        for (i, (lo, hi)) in control_bounds.iter().enumerate() {
            let j = tr.u_col(p) + i;
            (lb[j], ub[j]) = (*lo, *hi);
            scale[j] = lo.abs().max(hi.abs()).max(1e-3);
        }
    }
    let d = tr.d_col();
    lb[d] = MIN_DURATION_S;
    ub[d] = segment_end
        .map_or(MAX_DURATION_S, |e| e - fixed_before)
        .max(MIN_DURATION_S);
    scale[d] = t0;
    let x0 = guess::state_of(model, &problem.from, problem.from.heading_rad);
    let xf = guess::state_of(model, &problem.to, chi_f);
    let last = tr.last_point();
    let fixed: Vec<(usize, f64)> = (0..nx).map(|i| (tr.x_col(0) + i, x0[i])).collect();
    let _ = nu;
    let clearance = (1..last)
        .flat_map(|p| problem.obstacles.items.iter().map(move |o| (p, &o.shape)))
        .collect();
    Nlp {
        tr,
        lb,
        ub,
        fixed,
        terminal: xf,
        clearance,
        // Kept with the tracking margin (`LegProblem::tracking_margin_m`) and a margin of the
        // defect tolerance, up to which the SQP may violate it: the samples then keep the
        // clearance itself, which `trajectory::verify` checks to 1e-9.
        clearance_m: problem.obstacles.clearance_m
            + problem.tracking_margin_m()
            + options.tol_defect,
        altitude_m: problem.from.position_m.z,
        scale,
        time_scale_s: t0,
    }
}

/// The starting point: the free duration from the guess's duration, then [`guess::fill`].
pub(super) fn initial(
    problem: &LegProblem,
    nlp: &Nlp,
    chi_f: f64,
    warm: Option<&Trajectory>,
) -> Vec<f64> {
    let l = problem.limits;
    let tr = &nlp.tr;
    let v_avg = 0.5 * (l.speed_mps.min + l.speed_mps.max);
    let t_guess = match warm {
        Some(w) if w.duration_s() > 0.0 => w.duration_s(),
        _ => guess::duration_guess_s(&problem.from, &problem.to, v_avg),
    };
    let mut z = vec![0.0; tr.n_vars()];
    let d = tr.d_col();
    let fixed: f64 = tr.phases.iter().filter_map(|p| p.fixed_s).sum();
    z[d] = (t_guess - fixed).max(1.0).clamp(nlp.lb[d], nlp.ub[d]);
    let x0 = guess::state_of(tr.model, &problem.from, problem.from.heading_rad);
    let xf = guess::state_of(tr.model, &problem.to, chi_f);
    guess::fill(tr, &mut z, &x0, &xf, v_avg, warm);
    z
}

//! Time-optimal legs by direct collocation (thesis 3.3 and the chapter 3 conclusion: the
//! minimum-time problem of the calculus of variations turned into a nonlinear program).
//!
//! [`solve`] flies a [`LegProblem`] in minimum time: free final time, `N` intervals of
//! trapezoidal or Hermite-Simpson defects ([`transcription`]), the forecast wind piecewise
//! constant with phase boundaries at its switching times, state and control bounds, fixed
//! boundary configurations and the clearance from every obstacle ([`obstacles`]). The program
//! is solved by SQP ([`sqp`]) whose convex subproblems are sparse QPs solved by clarabel
//! ([`qp`]). The heading is an angle: the target heading is tried with a few windings
//! `chi_f + 2 pi k` and the fastest is kept. Every result is re-integrated with RK4
//! ([`verify`]) and passed through [`crate::plan::trajectory::verify`]; failures are
//! diagnostics, never a silent bad trajectory. Method and choices: `docs/planning.md`,
//! "Direct collocation".

mod dynamics;
mod guess;
mod obstacles;
mod qp;
mod sqp;
#[cfg(test)]
mod tests;
mod transcription;
mod verify;

use crate::plan::trajectory::{self, LegProblem, Sample, Tolerance, Trajectory, Violation};
use dynamics::Model;
use nalgebra::Vector3;
use sqp::{Failure, Nlp, Outcome};
use std::f64::consts::{PI, TAU};
use transcription::{Phase, Transcription};

/// The collocation scheme.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Defects {
    /// States and controls at the N+1 nodes; control linear between nodes.
    Trapezoidal,
    /// Separated form: states and controls at nodes and midpoints; control quadratic.
    HermiteSimpson,
}

/// Settings of [`solve`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Collocation intervals N (the mission's `planner { intervals N }`), split over the
    /// wind phases as evenly as possible, the remainder to the last.
    pub intervals: usize,
    pub defects: Defects,
    /// Windings tried: target headings `chi_f + 2 pi k`, `|k| <= windings`, `chi_f` the
    /// representative nearest the initial heading.
    pub windings: u32,
    pub max_iterations: usize,
    /// On the defects (m, rad, m/s) and clearance violations (m).
    pub tol_defect: f64,
    /// On the projected gradient of the Lagrangian, scaled by each variable's size.
    pub tol_kkt: f64,
    /// On the last SQP step, scaled by each variable's size.
    pub tol_step: f64,
    /// Bound on the re-integrated final position error, m.
    pub reintegration_tol_m: f64,
    /// Bound on the re-integrated final path angle, heading (rad) and speed (m/s) errors.
    pub reintegration_tol: f64,
}

impl Default for Options {
    /// N = 50 trapezoidal as the peer's headline figures; |k| <= 1 as the peer's branches.
    /// The re-integration tolerance, 0.1 m, is a fifth of the 0.5 m spatial re-planning
    /// threshold of `missions/updated-planning.mission`: the second-order trapezoidal error
    /// at N = 50 on the thesis scenarios is 0.02 m (peer `results.json`), so a larger error
    /// means the grid is too coarse for the leg and the plan is not trusted. Angles and speed
    /// are integrals of the interpolated controls, exact for trapezoidal; Hermite-Simpson's
    /// quadratic controls are saturated where they overshoot between samples, which moves
    /// the final heading and speed by up to ~0.01 (S2, N = 50): 0.02 (about 1 degree).
    fn default() -> Self {
        Options {
            intervals: 50,
            defects: Defects::Trapezoidal,
            windings: 1,
            max_iterations: 100,
            tol_defect: 1e-8,
            tol_kkt: 1e-5,
            tol_step: 1e-8,
            reintegration_tol_m: 0.1,
            reintegration_tol: 0.02,
        }
    }
}

impl Options {
    /// The mission's planner settings (N), the rest by default.
    pub fn from_planner(planner: &crate::ir::Planner) -> Self {
        Options {
            intervals: planner.intervals as usize,
            ..Options::default()
        }
    }
}

/// A minimum-time leg.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// Samples at every collocation point (nodes, and midpoints for Hermite-Simpson).
    pub trajectory: Trajectory,
    pub duration_s: f64,
    /// SQP iterations of the winning winding.
    pub iterations: usize,
    /// Largest defect or clearance violation at the solution.
    pub defect_residual: f64,
    /// Scaled projected gradient of the Lagrangian at the solution.
    pub kkt_residual: f64,
    /// Final position error of the RK4 re-integration, m.
    pub reintegration_error_m: f64,
    /// Final path angle / heading / speed error of the re-integration.
    pub reintegration_error: f64,
    /// The winding k of the final heading `chi_f + 2 pi k`.
    pub winding: i32,
    /// Durations of the wind phases, s (one when the forecast does not switch during the leg).
    pub phase_durations_s: Vec<f64>,
    /// SQP iterations over every winding and wind hypothesis tried.
    pub total_iterations: usize,
}

/// Why no trajectory was produced.
#[derive(Debug, Clone, PartialEq, thiserror::Error, miette::Diagnostic)]
pub enum CollocationError {
    #[error("the minimum-time leg is infeasible: {reason}")]
    #[diagnostic(
        code(plan::collocation::infeasible),
        help("check the boundary configurations against the limits and the obstacles' clearance")
    )]
    Infeasible { reason: String },
    #[error(
        "the minimum-time leg did not converge after {iterations} SQP iterations \
         (defect residual {defect_residual:e}, KKT residual {kkt_residual:e})"
    )]
    #[diagnostic(
        code(plan::collocation::not_converged),
        help("raise `max_iterations`, change N, or give a warm start")
    )]
    NotConverged {
        iterations: usize,
        defect_residual: f64,
        kkt_residual: f64,
    },
    #[error(
        "re-integrating the planned controls misses the target by {error_m} m / {error} \
         (tolerances {tolerance_m} m / {tolerance})"
    )]
    #[diagnostic(
        code(plan::collocation::reintegration),
        help("the grid is too coarse for this leg: raise `intervals`")
    )]
    Reintegration {
        error_m: f64,
        error: f64,
        tolerance_m: f64,
        tolerance: f64,
    },
    #[error("the planned trajectory fails the independent check: {0}")]
    #[diagnostic(code(plan::collocation::verify))]
    Verify(Violation),
    #[error("invalid collocation problem: {0}")]
    #[diagnostic(code(plan::collocation::invalid))]
    Invalid(String),
}

/// Flies `problem` in minimum time. `initial_guess` (e.g. the geometric generator's
/// trajectory) is the warm start; without it, the straight-line policy of [`guess`].
pub fn solve(
    problem: &LegProblem,
    options: &Options,
    initial_guess: Option<&Trajectory>,
) -> Result<Solution, CollocationError> {
    validate(problem, options)?;
    let model = if problem.is_planar() {
        Model::Planar
    } else {
        Model::Spatial
    };
    let chi0 = problem.from.heading_rad;
    let base = chi0 + crate::control::rclf::wrap_angle(problem.to.heading_rad - chi0);
    let w = options.windings.min(16) as i32;
    // Each winding with the time its turn alone takes at the largest turn rate: tried from
    // the shortest, skipped once that bound exceeds the best duration found.
    let l = problem.limits;
    let mut windings: Vec<(f64, i32)> = (-w..=w)
        .map(|k| {
            let turn = base + TAU * f64::from(k) - chi0;
            let rate = if turn >= 0.0 {
                l.turn_rate_radps.max
            } else {
                -l.turn_rate_radps.min
            };
            let bound = if turn == 0.0 {
                0.0
            } else if rate > 0.0 {
                turn.abs() / rate
            } else {
                f64::INFINITY
            };
            (bound, k)
        })
        .collect();
    windings.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.abs().cmp(&b.1.abs())));
    let lower = lower_bound_s(problem);
    let breaks: Vec<f64> = problem
        .wind
        .switching_times()
        .map(|t| t - problem.start_s)
        .filter(|t| *t > 0.0)
        .collect();
    let mut total_iterations = 0;
    let mut last_error = None;
    for hyp in 0..=breaks.len() {
        if hyp < breaks.len() && breaks[hyp] < lower {
            continue;
        }
        if hyp > options.intervals.saturating_sub(1) {
            break;
        }
        let phases = phases(problem, &breaks, hyp, options.intervals);
        let mut best: Option<(Solution, Nlp)> = None;
        for &(turn_bound_s, k) in &windings {
            if best
                .as_ref()
                .is_some_and(|(b, _)| turn_bound_s >= b.duration_s)
            {
                continue;
            }
            let chi_f = base + TAU * f64::from(k);
            let nlp = build(problem, options, model, phases.clone(), chi_f);
            let z0 = initial(problem, &nlp, chi_f, initial_guess);
            match nlp.solve(z0, &settings(options)) {
                Ok(out) => {
                    if std::env::var("COL_DEBUG_W").is_ok() {
                        eprintln!(
                            "winding {k} hyp {hyp}: T {} it {}",
                            nlp.tr.total(&out.z),
                            out.iterations
                        );
                    }
                    total_iterations += out.iterations;
                    let sol = finish(problem, &nlp, out, k, options);
                    match sol {
                        Ok(s) => {
                            let better = best
                                .as_ref()
                                .is_none_or(|(b, _)| s.duration_s < b.duration_s - 1e-9);
                            if better {
                                best = Some((s, nlp));
                            }
                        }
                        Err(e) => last_error = Some(e),
                    }
                }
                Err(Failure::Infeasible { iteration }) => {
                    total_iterations += iteration;
                    last_error = Some(CollocationError::Infeasible {
                        reason: format!(
                            "the linearised subproblem has no solution (SQP iteration \
                             {iteration}, winding {k}, {} wind phase(s))",
                            hyp + 1
                        ),
                    });
                }
                Err(Failure::NotConverged(out)) => {
                    if std::env::var("COL_DEBUG_W").is_ok() {
                        eprintln!(
                            "winding {k} hyp {hyp}: not converged {} {}",
                            out.defect_residual,
                            nlp.tr.total(&out.z)
                        );
                    }
                    total_iterations += out.iterations;
                    last_error = Some(CollocationError::NotConverged {
                        iterations: out.iterations,
                        defect_residual: out.defect_residual,
                        kkt_residual: out.kkt_residual,
                    });
                }
            }
        }
        if let Some((mut s, _)) = best {
            s.total_iterations = total_iterations;
            return Ok(s);
        }
    }
    Err(last_error.unwrap_or(CollocationError::Infeasible {
        reason: "no wind hypothesis is compatible with the lower bound on the duration".into(),
    }))
}

fn settings(o: &Options) -> sqp::Settings {
    sqp::Settings {
        max_iterations: o.max_iterations,
        tol_defect: o.tol_defect,
        tol_kkt: o.tol_kkt,
        tol_step: o.tol_step,
    }
}

fn validate(problem: &LegProblem, options: &Options) -> Result<(), CollocationError> {
    if options.intervals == 0 {
        return Err(CollocationError::Invalid("N = 0 intervals".into()));
    }
    if options.intervals > 100_000 {
        return Err(CollocationError::Invalid(format!(
            "N = {} intervals is beyond what this planner is meant for",
            options.intervals
        )));
    }
    let finite = |c: &crate::ir::Configuration| {
        c.position_m.iter().all(|v| v.is_finite())
            && c.path_angle_rad.is_finite()
            && c.heading_rad.is_finite()
            && c.speed_mps.is_finite()
    };
    if !finite(&problem.from) || !finite(&problem.to) || !problem.start_s.is_finite() {
        return Err(CollocationError::Invalid(
            "non-finite boundary configuration".into(),
        ));
    }
    for c in [&problem.from, &problem.to] {
        for o in &problem.obstacles.items {
            if o.shape.distance(&c.position_m) < problem.obstacles.clearance_m {
                return Err(CollocationError::Infeasible {
                    reason: format!(
                        "a boundary configuration is inside the clearance of `{}`",
                        o.name
                    ),
                });
            }
        }
    }
    Ok(())
}

/// A lower bound on the duration, to skip wind hypotheses that end before it: the climb at
/// `V_max sin(gamma_max)` plus the vertical wind, the horizontal distance at `V_max` plus the
/// strongest horizontal forecast.
fn lower_bound_s(problem: &LegProblem) -> f64 {
    let l = problem.limits;
    let d = problem.to.position_m - problem.from.position_m;
    let mut winds = vec![problem.wind.steady_at(problem.start_s)];
    winds.extend(
        problem
            .wind
            .switching_times()
            .map(|t| problem.wind.steady_at(t)),
    );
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
fn phases(problem: &LegProblem, breaks: &[f64], hyp: usize, n: usize) -> Vec<Phase> {
    let count = hyp + 1;
    let each = n / count;
    let mut out = Vec::with_capacity(count);
    let mut t0 = 0.0;
    for j in 0..count {
        let wind = problem.wind.steady_at(problem.start_s + t0);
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

fn build<'a>(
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
    let (state_bounds, control_bounds): (Vec<(f64, f64, f64)>, Vec<(f64, f64)>) = match model {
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
        clearance_m: problem.obstacles.clearance_m,
        altitude_m: problem.from.position_m.z,
        scale,
        time_scale_s: t0,
    }
}

/// The starting point: the free duration from the guess's duration, then [`guess::fill`].
fn initial(problem: &LegProblem, nlp: &Nlp, chi_f: f64, warm: Option<&Trajectory>) -> Vec<f64> {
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

/// Samples, re-integration and the independent check.
fn finish(
    problem: &LegProblem,
    nlp: &Nlp,
    out: Outcome,
    winding: i32,
    options: &Options,
) -> Result<Solution, CollocationError> {
    let tr = &nlp.tr;
    let z = &out.z;
    let times = tr.times(z);
    let samples = (0..tr.points.len())
        .map(|p| {
            let (xc, uc) = (tr.x_col(p), tr.u_col(p));
            match tr.model {
                Model::Spatial => Sample {
                    t_s: times[p],
                    position_m: Vector3::new(z[xc], z[xc + 1], z[xc + 2]),
                    path_angle_rad: z[xc + 3],
                    heading_rad: z[xc + 4],
                    speed_mps: z[xc + 5],
                    control: Vector3::new(z[uc], z[uc + 1], z[uc + 2]),
                },
                Model::Planar => Sample {
                    t_s: times[p],
                    position_m: Vector3::new(z[xc], z[xc + 1], nlp.altitude_m),
                    path_angle_rad: 0.0,
                    heading_rad: z[xc + 2],
                    speed_mps: z[xc + 3],
                    control: Vector3::new(0.0, z[uc], z[uc + 1]),
                },
            }
        })
        .collect();
    let trajectory = Trajectory { samples };
    let (error_m, error) = verify::reintegration_error(tr, z, problem.limits);
    if !(error_m <= options.reintegration_tol_m && error <= options.reintegration_tol) {
        return Err(CollocationError::Reintegration {
            error_m,
            error,
            tolerance_m: options.reintegration_tol_m,
            tolerance: options.reintegration_tol,
        });
    }
    trajectory::verify(&trajectory, problem, &Tolerance::default())
        .map_err(CollocationError::Verify)?;
    Ok(Solution {
        duration_s: trajectory.duration_s(),
        trajectory,
        iterations: out.iterations,
        defect_residual: out.defect_residual,
        kkt_residual: out.kkt_residual,
        reintegration_error_m: error_m,
        reintegration_error: error,
        winding,
        phase_durations_s: tr.durations(z),
        total_iterations: out.iterations,
    })
}

//! Time-optimal legs by direct collocation (thesis 3.3 and the chapter 3 conclusion: the
//! minimum-time problem of the calculus of variations turned into a nonlinear program).
//!
//! [`solve`] flies a [`LegProblem`] in minimum time: free final time, `N` intervals of
//! trapezoidal or Hermite-Simpson defects ([`transcription`]), the forecast wind piecewise
//! constant with phase boundaries at its switching times, state and control bounds, fixed
//! boundary configurations and the clearance from every obstacle ([`obstacles`]). The program
//! is solved by SQP ([`sqp`]) whose convex subproblems are sparse QPs solved by clarabel
//! ([`qp`]), each first on the previous QP's active set ([`active_set`]). The heading is an
//! angle: the target heading is tried with a few windings `chi_f + 2 pi k` and the fastest is
//! kept: each first on a coarse grid, whose optimum starts the fine one, and only those near
//! the best coarse duration refined, the losers abandoned on the way ([`search`]). Every
//! result is re-integrated with RK4 ([`verify`]) and passed through
//! [`crate::plan::trajectory::verify`]; failures are diagnostics, never a silent bad
//! trajectory. Method and choices: `docs/planning.md`,
//! "Direct collocation".

mod active_set;
mod dynamics;
mod guess;
mod obstacles;
mod qp;
mod refine;
mod search;
mod setup;
mod sqp;
#[cfg(test)]
mod tests;
mod transcription;
mod verify;

use crate::plan::trajectory::{self, LegProblem, Sample, Tolerance, Trajectory, Violation};
use dynamics::Model;
use nalgebra::Vector3;
use sqp::{Nlp, Outcome};
use std::f64::consts::TAU;
use std::sync::Mutex;

pub use refine::solve_refined;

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
    /// Convergence: defects to 1e-7 (m, rad, m/s; a tenth of the 1e-6 boundary tolerance of
    /// `trajectory::verify`, the terminal state being one of them) and steps to 1e-6 scaled:
    /// the linear tail of the SQP from 1e-7 to 1e-8 took a fifth of the bridge plan's
    /// iterations and moved its total flight time by 1e-6 s.
    fn default() -> Self {
        Options {
            intervals: 50,
            defects: Defects::Trapezoidal,
            windings: 1,
            max_iterations: 100,
            tol_defect: 1e-7,
            tol_kkt: 1e-5,
            tol_step: 1e-6,
            reintegration_tol_m: 0.1,
            reintegration_tol: 0.02,
        }
    }
}

impl Options {
    /// The mission's settings: N from its `planner`; the re-integration tolerance a fifth of
    /// its supervision's spatial re-planning threshold `position_tolerance` (as the default's
    /// 0.1 m is of `missions/updated-planning.mission`'s 0.5 m): a plan is trusted to what the
    /// tracking loop corrects well before an anticipated update; the rest by default.
    pub fn for_mission(mission: &crate::ir::Mission) -> Self {
        Options {
            intervals: mission.planner.intervals as usize,
            reintegration_tol_m: mission.supervision.position_tolerance_m / RETRUST_FRACTION,
            ..Options::default()
        }
    }
}

/// The re-integration tolerance is the supervision's position tolerance divided by this.
const RETRUST_FRACTION: f64 = 5.0;

/// A minimum-time leg.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// Samples at every collocation point (nodes, and midpoints for Hermite-Simpson).
    pub trajectory: Trajectory,
    pub duration_s: f64,
    /// SQP iterations of the winning winding on the fine grid (its coarse grid's not counted).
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
    /// Windings of the winning wind hypothesis that failed (did not converge on the coarse or
    /// the fine grid, or were refused by the checks): the result is the fastest of the others, so a failed winding
    /// could have been faster.
    pub failed_windings: Vec<i32>,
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
/// Windings after the first are solved in parallel (rayon's global pool), on the coarse
/// grid and then on the fine one ([`search`]). [`solve_refined`] also refines the grid when
/// the re-integration misses.
pub fn solve(
    problem: &LegProblem,
    options: &Options,
    initial_guess: Option<&Trajectory>,
) -> Result<Solution, CollocationError> {
    solve_collecting(problem, options, initial_guess, &Mutex::new(Vec::new()))
}

/// [`solve`], keeping in `missed` every fine solution that missed the re-integration.
fn solve_collecting(
    problem: &LegProblem,
    options: &Options,
    initial_guess: Option<&Trajectory>,
    missed: &Mutex<Vec<search::Missed>>,
) -> Result<Solution, CollocationError> {
    validate(problem, options)?;
    let leg = search::Leg::new(problem, options, initial_guess, missed);
    let (chi0, base) = (problem.from.heading_rad, leg.base);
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
    let lower = leg.lower_s;
    let breaks = &leg.breaks;
    let mut total_iterations = 0;
    let mut last_error = None;
    for hyp in 0..=breaks.len() {
        if hyp < breaks.len() && breaks[hyp] < lower {
            continue;
        }
        if hyp > options.intervals.saturating_sub(1) {
            break;
        }
        let (results, spent) = leg.hypothesis(hyp, &windings);
        total_iterations += spent;
        if let Some(mut s) = pick(results, &mut total_iterations, &mut last_error) {
            s.total_iterations = total_iterations;
            return Ok(s);
        }
    }
    Err(last_error.unwrap_or(CollocationError::Infeasible {
        reason: "no wind hypothesis is compatible with the lower bound on the duration".into(),
    }))
}

/// The fastest solution of one hypothesis's `results`, with the windings that failed; adds
/// their iterations to `iterations`. The error kept in `last_error`: a re-integration miss if
/// any winding had one (a finer grid may cure it: [`solve_refined`]), else the first in the
/// order tried (the shortest turn first).
fn pick(
    results: search::Results,
    iterations: &mut usize,
    last_error: &mut Option<CollocationError>,
) -> Option<Solution> {
    let mut best: Option<Solution> = None;
    let mut failed = Vec::new();
    for (k, it, r) in results {
        *iterations += it;
        match r {
            Ok(s) => {
                if best
                    .as_ref()
                    .is_none_or(|b| s.duration_s < b.duration_s - 1e-9)
                {
                    best = Some(s);
                }
            }
            Err(e) => {
                failed.push(k);
                let miss =
                    |e: &CollocationError| matches!(e, CollocationError::Reintegration { .. });
                if last_error
                    .as_ref()
                    .is_none_or(|l: &CollocationError| miss(&e) && !miss(l))
                {
                    *last_error = Some(e);
                }
            }
        }
    }
    best.map(|s| Solution {
        failed_windings: failed,
        ..s
    })
}

fn settings(o: &Options) -> sqp::Settings<'static> {
    sqp::Settings {
        max_iterations: o.max_iterations,
        tol_defect: o.tol_defect,
        tol_kkt: o.tol_kkt,
        tol_step: o.tol_step,
        rho0: 1.0,
        abandon_above: None,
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

/// Samples, re-integration and the independent check.
fn finish(
    problem: &LegProblem,
    nlp: &Nlp,
    out: &Outcome,
    winding: i32,
    options: &Options,
) -> Result<Solution, CollocationError> {
    let tr = &nlp.tr;
    let z = &out.z;
    let trajectory = trajectory_of(nlp, z);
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
        failed_windings: Vec::new(),
    })
}

/// The samples of `z`: every collocation point, projected on nothing (the bounds hold at a
/// solution of the program).
fn trajectory_of(nlp: &Nlp, z: &[f64]) -> Trajectory {
    let tr = &nlp.tr;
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
    Trajectory { samples }
}

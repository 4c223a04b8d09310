//! The fast sub-optimal minimum-time generator (thesis 3.3, Algorithm 3.1 with Appendices A-C):
//! spirals at the largest turn rate while the speed ramps, joined by a common tangent flown with
//! Appendix B's speed profile, the fastest of every combination kept; beyond the thesis,
//! too-close configurations, 3D legs, constant wind and obstacle detours. The construction and
//! its equations: `docs/planning.md`, section "Fast generator".
//!
//! - [`turn`]: Appendix A (direction of turn) and the spirals (3.78);
//! - [`straight`]: Appendix B;
//! - [`tangent`]: Algorithm 3.1, the common tangent and the windings;
//! - [`close`]: configurations too close for the construction;
//! - [`vertical`]: the path angle along the path (3D);
//! - [`wind`]: the virtual target moving against the wind (and `memo`, the air legs its
//!   retries reuse);
//! - [`route`]: the leg among obstacles, in layers calling downward: the direct leg, the
//!   fail-fast test of trapped ends ([`reach`]), the single families (`families`), legs along
//!   the free-space path (`corridor` on [`free_space`]); [`clearance`] checks each leg;
//! - [`timeline`]: evaluating and sampling a leg.
//!
//! Entry points: [`plan`] (samples) and [`leg_time`] (duration only, allocation-free, for the
//! travel-time matrix); both build the same leg.

mod air;
pub mod clearance;
pub mod close;
mod corridor;
pub mod envelope;
mod families;
pub mod free_space;
mod maneuver;
mod memo;
pub mod path;
pub mod reach;
pub mod route;
pub mod straight;
pub mod tangent;
pub mod timeline;
pub mod turn;
pub mod vertical;
pub mod wind;

pub use families::noting_exhaustion;

#[cfg(test)]
mod tests;

pub use envelope::Envelope;

use crate::ir::Obstacles;
use crate::plan::{LegProblem, Trajectory};
use miette::Diagnostic;
use tangent::Search;
use thiserror::Error;
use timeline::sample_step_s;

/// Why the generator gives no trajectory.
#[derive(Debug, Clone, PartialEq, Error, Diagnostic)]
pub enum GeometricError {
    #[error("the limits do not allow the construction: {what}")]
    #[diagnostic(
        code(plan::geometric::unsupported_limits),
        help("the fast generator needs turns both ways and both acceleration and deceleration")
    )]
    UnsupportedLimits { what: &'static str },
    #[error("the {end} configuration is outside the limits: {what}")]
    #[diagnostic(code(plan::geometric::configuration_out_of_limits))]
    ConfigurationOutOfLimits {
        end: &'static str,
        what: &'static str,
    },
    #[error(
        "the wind ({wind_mps} m/s) is not below the minimum airspeed margin of the construction"
    )]
    #[diagnostic(
        code(plan::geometric::wind_too_strong),
        help("the virtual-target iteration needs the wind below the maximum airspeed")
    )]
    WindTooStrong { wind_mps: f64 },
    #[error(
        "the arrival-time iteration against the wind did not converge (residual {residual_m} m)"
    )]
    #[diagnostic(code(plan::geometric::wind_no_convergence))]
    WindNoConvergence { residual_m: f64 },
    #[error("an altitude change of {dz_m} m is out of reach of the construction")]
    #[diagnostic(code(plan::geometric::altitude_unreachable))]
    AltitudeUnreachable { dz_m: f64 },
    #[error("no spiral-tangent-spiral construction joins the configurations")]
    #[diagnostic(code(plan::geometric::no_construction))]
    NoConstruction,
    /// A free path exists, but no leg of the generator (direct, single family, or along the
    /// corridor) keeps the clearance; also a departure or arrival proven trapped (`reach`).
    #[error("obstacle `{obstacle}` blocks the leg and no detour keeps the clearance")]
    #[diagnostic(code(plan::geometric::path_blocked))]
    PathBlocked { obstacle: String },
    /// Proven by the fail-fast test (`reach`): every trajectory of the generator leaving the
    /// start (or reaching the target) in the leg's wind enters the obstacle's clearance.
    #[error("every trajectory {end} enters the clearance of obstacle `{obstacle}` in this wind")]
    #[diagnostic(code(plan::geometric::trapped))]
    Trapped { obstacle: String, end: reach::End },
    /// No path at all keeps the clearance between the ends (`free_space`).
    #[error("no path keeps the clearance between the ends: obstacle `{obstacle}` closes it")]
    #[diagnostic(
        code(plan::geometric::no_free_path),
        help("every path between the ends passes closer than the clearance to an obstacle: move the point out of the enclosure, or lower the clearance")
    )]
    NoFreePath { obstacle: String },
}

impl GeometricError {
    /// Whether another leg between the same ends (other families, other headings, shorter legs)
    /// could succeed where this one failed: not when the limits, the end configurations or the
    /// wind's strength are the cause.
    pub fn another_leg_may_help(&self) -> bool {
        !matches!(
            self,
            GeometricError::UnsupportedLimits { .. }
                | GeometricError::ConfigurationOutOfLimits { .. }
                | GeometricError::WindTooStrong { .. }
        )
    }
}

/// Settings of the generator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Largest time between samples (planar time), s; at least 1 ms is used.
    pub sample_step_s: f64,
    pub search: Search,
    /// Run [`reach::trapped`] before searching detours (on by default; off only to compare
    /// with the exhaustive search).
    pub fail_fast: bool,
    /// The wind solves a leg's search among obstacles may spend ([`route::MAX_SOLVES`] by
    /// default; a quarter as many again for its escape maneuvers). A leg found within a
    /// smaller budget is found within a larger one: the search's order does not depend on it.
    pub max_solves: u32,
    /// [`plan_with`] keeps the tracking margin ([`LegProblem::tracking_margin_m`]; on by
    /// default; off to compare with [`leg_time`], which prices the leg at the clearance).
    pub tracking_margin: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            sample_step_s: timeline::DEFAULT_STEP_S,
            search: Search::default(),
            fail_fast: true,
            max_solves: route::MAX_SOLVES,
            tracking_margin: true,
        }
    }
}

/// The fast trajectory of a leg with the default options.
pub fn plan(problem: &LegProblem) -> Result<Trajectory, GeometricError> {
    plan_with(problem, &Options::default())
}

/// The fast trajectory of a leg: samples every `sample_step_s` and at every switch of the
/// controls, from `problem.from` at t = 0 to `problem.to`.
///
/// The trajectory keeps the clearance grown by the problem's tracking margin
/// ([`LegProblem::tracking_margin_m`]), or where no leg does (a gap narrower than the margins),
/// the clearance itself. [`leg_time`] does not: the travel-time matrix prices its arcs at the
/// clearance (the planner's refined legs replace its estimates where they are slower), so the
/// margin costs the matrix nothing.
pub fn plan_with(problem: &LegProblem, options: &Options) -> Result<Trajectory, GeometricError> {
    let route = kept_route(problem, options)?;
    let mut samples = Vec::new();
    let mut offset = 0.0;
    for leg in route.legs() {
        let first = samples.len();
        leg.samples(
            sample_step_s(options.sample_step_s, leg),
            offset,
            &mut samples,
        );
        if first > 0 && samples.len() > first {
            samples.remove(first);
        }
        offset = samples.last().map_or(0.0, |s| s.t_s);
    }
    if samples.len() == 1 {
        // A zero-length leg (start = target): a second sample 1 ns later keeps the trajectory
        // well-formed (the vehicle drifts at most V_max * 1e-9 m).
        if let Some(mut s) = samples.first().copied() {
            s.t_s += 1e-9;
            samples.push(s);
        }
    }
    Ok(Trajectory { samples })
}

/// The route of [`plan_with`]: with the tracking margin, else at the clearance. A leg refused
/// for its limits, its ends' configurations or the wind (which the margin does not change) is
/// not searched again.
fn kept_route(problem: &LegProblem, options: &Options) -> Result<route::Route, GeometricError> {
    let margin_m = problem.tracking_margin_m();
    if margin_m <= 0.0 || !options.tracking_margin {
        return route::route(problem, options);
    }
    let grown = Obstacles {
        clearance_m: problem.obstacles.clearance_m + margin_m,
        items: problem.obstacles.items.clone(),
    };
    let kept = LegProblem {
        obstacles: &grown,
        ..*problem
    };
    match route::route(&kept, options) {
        Ok(route) => Ok(route),
        Err(e) if !e.another_leg_may_help() => Err(e),
        Err(_) => route::route(problem, options),
    }
}

/// The duration of [`plan`]'s trajectory at the clearance itself (without the tracking margin)
/// without sampling it: no allocation.
pub fn leg_time(problem: &LegProblem) -> Result<f64, GeometricError> {
    leg_time_with(problem, &Options::default())
}

pub fn leg_time_with(problem: &LegProblem, options: &Options) -> Result<f64, GeometricError> {
    Ok(route::route(problem, options)?.duration_s())
}

/// [`leg_time`] given the fail-fast test of the leg's ends (see
/// [`route::route_with_ends`]; the travel-time matrix tests each node once).
pub fn leg_time_with_ends(
    problem: &LegProblem,
    options: &Options,
    ends: impl FnOnce() -> Option<(usize, reach::End)>,
) -> Result<f64, GeometricError> {
    Ok(route::route_with_ends(problem, options, ends)?.duration_s())
}

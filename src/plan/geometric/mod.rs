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
//! - [`obstacle`]: clearance check and detour;
//! - [`reach`]: the fail-fast test of trapped departures and arrivals;
//! - [`timeline`]: evaluating and sampling a leg.
//!
//! Entry points: [`plan`] (samples) and [`leg_time`] (duration only, allocation-free, for the
//! travel-time matrix); both build the same leg.

pub mod close;
mod memo;
pub mod obstacle;
pub mod path;
pub mod reach;
pub mod straight;
pub mod tangent;
pub mod timeline;
pub mod turn;
pub mod vertical;
pub mod wind;

#[cfg(test)]
mod tests;

use crate::ir::{Configuration, Limits};
use crate::plan::{LegProblem, Trajectory};
use miette::Diagnostic;
use tangent::Search;
use thiserror::Error;
use timeline::Leg;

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
    #[error("obstacle `{obstacle}` blocks the leg and no detour keeps the clearance")]
    #[diagnostic(
        code(plan::geometric::path_blocked),
        help("the collocation planner (`trajectory optimal`) handles obstacles optimally")
    )]
    PathBlocked { obstacle: String },
}

/// The limits as the construction uses them (symbols of `turn` and `straight`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Envelope {
    pub speed_min_mps: f64,
    pub speed_max_mps: f64,
    /// a+ > 0 and a- < 0.
    pub accel_up_mps2: f64,
    pub accel_down_mps2: f64,
    /// Left (> 0) and right (< 0) turn rates used on every turn.
    pub turn_left_radps: f64,
    pub turn_right_radps: f64,
}

impl Envelope {
    pub fn from_limits(l: &Limits) -> Result<Self, GeometricError> {
        let e = Envelope {
            speed_min_mps: l.speed_mps.min,
            speed_max_mps: l.speed_mps.max,
            accel_up_mps2: l.accel_mps2.max,
            accel_down_mps2: l.accel_mps2.min,
            turn_left_radps: l.turn_rate_radps.max,
            turn_right_radps: l.turn_rate_radps.min,
        };
        let what = if !(e.speed_min_mps > 0.0
            && e.speed_max_mps >= e.speed_min_mps
            && e.speed_max_mps.is_finite())
        {
            Some("speed must be a positive range")
        } else if !(e.accel_up_mps2 > 0.0
            && e.accel_down_mps2 < 0.0
            && e.accel_up_mps2.is_finite()
            && e.accel_down_mps2.is_finite())
        {
            Some("accel must contain 0 strictly")
        } else if !(e.turn_left_radps > 0.0
            && e.turn_right_radps < 0.0
            && e.turn_left_radps.is_finite()
            && e.turn_right_radps.is_finite())
        {
            Some("turn_rate must contain 0 strictly")
        } else {
            None
        };
        match what {
            Some(what) => Err(GeometricError::UnsupportedLimits { what }),
            None => Ok(e),
        }
    }
}

/// Upper bound on the samples of one leg (the step grows beyond it).
pub const MAX_SAMPLES: f64 = 200_000.0;

/// Settings of the generator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Largest time between samples (planar time), s; at least 1 ms is used.
    pub sample_step_s: f64,
    pub search: Search,
    /// Run [`reach::trapped`] before searching detours (on by default; off only to compare
    /// with the exhaustive search).
    pub fail_fast: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            sample_step_s: 0.1,
            search: Search::default(),
            fail_fast: true,
        }
    }
}

/// The sampling step of `leg`: at least 1 ms, and at most [`MAX_SAMPLES`] samples per leg (a
/// leg of days from extreme limits is sampled more coarsely rather than exhausting memory).
/// The clearance check uses the same step, so that every sample is checked.
pub(crate) fn sample_step_s(options: &Options, leg: &Leg) -> f64 {
    let step = if options.sample_step_s > 0.0 {
        options.sample_step_s.max(1e-3)
    } else {
        Options::default().sample_step_s
    };
    step.max(leg.duration_s() / MAX_SAMPLES)
}

/// The fast trajectory of a leg with the default options.
pub fn plan(problem: &LegProblem) -> Result<Trajectory, GeometricError> {
    plan_with(problem, &Options::default())
}

/// The fast trajectory of a leg: samples every `sample_step_s` and at every switch of the
/// controls, from `problem.from` at t = 0 to `problem.to`.
pub fn plan_with(problem: &LegProblem, options: &Options) -> Result<Trajectory, GeometricError> {
    let route = obstacle::route(problem, options)?;
    let mut samples = Vec::new();
    let mut offset = 0.0;
    for leg in route.legs() {
        let first = samples.len();
        leg.samples(sample_step_s(options, leg), offset, &mut samples);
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

/// The duration of [`plan`]'s trajectory without sampling it: no allocation.
pub fn leg_time(problem: &LegProblem) -> Result<f64, GeometricError> {
    leg_time_with(problem, &Options::default())
}

pub fn leg_time_with(problem: &LegProblem, options: &Options) -> Result<f64, GeometricError> {
    Ok(obstacle::route(problem, options)?.duration_s())
}

/// [`leg_time`] given the fail-fast test of the leg's ends (see
/// [`obstacle::route_with_ends`]; the travel-time matrix tests each node once).
pub fn leg_time_with_ends(
    problem: &LegProblem,
    ends: impl FnOnce() -> Option<usize>,
) -> Result<f64, GeometricError> {
    Ok(obstacle::route_with_ends(problem, &Options::default(), ends)?.duration_s())
}

/// The leg between two configurations (ground frame) in the problem's limits and wind,
/// ignoring obstacles. With a finite `budget_s`, a windy leg that would last longer may be
/// refused early ([`GeometricError::NoConstruction`]; see `wind::solve`): for searches that
/// already have a leg that fast.
pub(crate) fn free_leg(
    problem: &LegProblem,
    from: &Configuration,
    to: &Configuration,
    options: &Options,
    budget_s: f64,
) -> Result<Leg, GeometricError> {
    let env = Envelope::from_limits(problem.limits)?;
    free_leg_checks(problem, from, to)?;
    wind::solve(problem, &env, from, to, options, budget_s)
}

/// The configuration checks of [`free_leg`].
pub(crate) fn free_leg_checks(
    problem: &LegProblem,
    from: &Configuration,
    to: &Configuration,
) -> Result<(), GeometricError> {
    for (end, c) in [("start", from), ("target", to)] {
        check_configuration(problem.limits, end, c)?;
    }
    Ok(())
}

fn check_configuration(
    l: &Limits,
    end: &'static str,
    c: &Configuration,
) -> Result<(), GeometricError> {
    let bad = |what| Err(GeometricError::ConfigurationOutOfLimits { end, what });
    let finite = c.position_m.iter().all(|v| v.is_finite())
        && c.heading_rad.is_finite()
        && c.path_angle_rad.is_finite()
        && c.speed_mps.is_finite();
    if !finite {
        return bad("non-finite value");
    }
    if !l.speed_mps.contains(c.speed_mps) {
        return bad("speed");
    }
    match &l.vertical {
        Some(v) if !v.path_angle_rad.contains(c.path_angle_rad) => bad("path angle"),
        None if c.path_angle_rad != 0.0 => bad("path angle (planar mission)"),
        _ => Ok(()),
    }
}

/// The leg in the air-relative frame from `from` to a target position `to_m` (the virtual
/// target) with `to`'s heading, speed and path angle: the planar construction, then the path
/// angle along it (3D), with full circles inserted at the fastest point when the climb needs a
/// longer path (at least `min_circles` of them).
pub(crate) fn air_leg(
    problem: &LegProblem,
    env: &Envelope,
    from: &Configuration,
    to: &Configuration,
    to_m: &nalgebra::Vector3<f64>,
    options: &Options,
    min_circles: u32,
) -> Result<(Leg, u32), GeometricError> {
    let base = air_base(problem, env, from, to, to_m, options)?;
    air_leg_from(problem, env, from, &base, min_circles)
}

/// The part of [`air_leg`] that does not depend on `min_circles`: the planar construction and
/// the climb's own design on it. The wind iteration evaluates the same virtual targets again
/// when it retries with more circles (`wind::solve_from`) and keeps these to reuse them.
#[derive(Debug, Clone, Copy)]
pub(crate) struct AirBase {
    /// The planar path, before any circle, and its length.
    path: path::Path2,
    total_m: f64,
    /// 3D: the climb (`None` on planar missions).
    climb: Option<Climb>,
}

/// The climb of an [`AirBase`]: the fastest piece boundary, the length of a circle there, the
/// end path angles, the altitude change, the least number of circles it needs and its profile.
#[derive(Debug, Clone, Copy)]
struct Climb {
    at: usize,
    loop_m: f64,
    gamma0_rad: f64,
    gammaf_rad: f64,
    dz_m: f64,
    circles: u32,
    profile: vertical::Profile,
}

impl AirBase {
    /// The least number of circles of the leg (0 on planar missions).
    pub(crate) fn circles(&self) -> u32 {
        self.climb.map_or(0, |c| c.circles)
    }
}

/// [`AirBase`] of the leg from `from` to `to_m` (see [`air_leg`]).
pub(crate) fn air_base(
    problem: &LegProblem,
    env: &Envelope,
    from: &Configuration,
    to: &Configuration,
    to_m: &nalgebra::Vector3<f64>,
    options: &Options,
) -> Result<AirBase, GeometricError> {
    let clamp = |v: f64| v.clamp(env.speed_min_mps, env.speed_max_mps);
    let q0 = [
        from.position_m.x,
        from.position_m.y,
        from.heading_rad,
        clamp(from.speed_mps),
    ];
    let qf = [to_m.x, to_m.y, to.heading_rad, clamp(to.speed_mps)];
    let path = close::leg(env, &q0, &qf, &options.search).ok_or(GeometricError::NoConstruction)?;
    let length = |p: &path::Path2| {
        let mut v = p.start[3];
        p.pieces().iter().fold(0.0, |s, piece| {
            let l = piece.length_m(v);
            v += piece.accel_mps2 * piece.duration_s;
            s + l
        })
    };
    let total_m = length(&path);
    let climb = match &problem.limits.vertical {
        None => None,
        Some(v) => {
            // The fastest piece boundary: where a circle is longest for its (fixed) duration.
            let (mut at, mut fastest, mut speed) = (0, q0[3], q0[3]);
            for (i, piece) in path.pieces().iter().enumerate() {
                speed += piece.accel_mps2 * piece.duration_s;
                if speed > fastest {
                    (at, fastest) = (i + 1, speed);
                }
            }
            let loop_m = std::f64::consts::TAU * fastest / env.turn_left_radps;
            let dz_m = to_m.z - from.position_m.z;
            let (circles, profile) = vertical::design_with_loops(
                v,
                env.speed_max_mps,
                from.path_angle_rad,
                to.path_angle_rad,
                dz_m,
                total_m,
                loop_m,
            )?;
            Some(Climb {
                at,
                loop_m,
                gamma0_rad: from.path_angle_rad,
                gammaf_rad: to.path_angle_rad,
                dz_m,
                circles,
                profile,
            })
        }
    };
    Ok(AirBase {
        path,
        total_m,
        climb,
    })
}

/// [`air_leg`] from its [`AirBase`].
pub(crate) fn air_leg_from(
    problem: &LegProblem,
    env: &Envelope,
    from: &Configuration,
    base: &AirBase,
    min_circles: u32,
) -> Result<(Leg, u32), GeometricError> {
    debug_assert_eq!(base.climb.is_some(), problem.limits.vertical.is_some());
    let mut path = base.path;
    let (circles, profile) = match (&problem.limits.vertical, &base.climb) {
        (Some(v), Some(c)) => {
            let (circles, profile) = if c.circles < min_circles {
                let longer = base.total_m + f64::from(min_circles) * c.loop_m;
                let p = vertical::design(
                    v,
                    env.speed_max_mps,
                    c.gamma0_rad,
                    c.gammaf_rad,
                    c.dz_m,
                    longer,
                )
                .ok_or(GeometricError::AltitudeUnreachable { dz_m: c.dz_m })?;
                (min_circles, p)
            } else {
                (c.circles, c.profile)
            };
            if circles > 0 {
                let turn = std::f64::consts::TAU * f64::from(circles) / env.turn_left_radps;
                if !path.insert(c.at, path::Piece::new(turn, env.turn_left_radps, 0.0)) {
                    return Err(GeometricError::NoConstruction);
                }
            }
            (circles, profile)
        }
        _ => (0, vertical::Profile::flat(base.total_m)),
    };
    Ok((
        Leg::new(path, profile, from.position_m.z, nalgebra::Vector3::zeros()),
        circles,
    ))
}

//! The generator's leg among obstacles, in layers that call downward only:
//!
//! 1. the leg of Algorithm 3.1 in the wind (`wind`), kept if it keeps the clearance
//!    (`clearance`);
//! 2. a departure or an arrival proven trapped (`reach`) is blocked at once;
//! 3. the fastest clear leg of a single family (`families`);
//! 4. legs along the free-space path around the grown obstacles (`corridor`, on `free_space`);
//! 5. out of (or into) an end through a bang-bang escape maneuver (`maneuver`).
//!
//! A leg no layer clears is `PathBlocked` when a free path exists (the generator could not
//! follow it) and `NoFreePath` when none does.

use super::corridor::{self, Failure};
use super::families::{self, Effort};
use super::reach::{self, End};
use super::timeline::{Leg, DEFAULT_STEP_S};
use super::{clearance, maneuver, tangent, wind, GeometricError, Options};

/// The wind solves a leg's search for a clear leg may spend (`families::Effort`), and a
/// quarter as many again for the escape maneuvers: on the corpus (`missionc::corpus`, seeds
/// 2000-2060) the searches that succeed spend at most 600, 320 at p99, the median 134. A
/// hopeless leg spends all of it: the budget sets how long a mission that is refused takes
/// (`docs/planning.md`, "Obstacles").
pub const MAX_SOLVES: u32 = 1_000;
use crate::ir::Configuration;
use crate::plan::LegProblem;

/// The legs of a route, flown one after the other: one leg, or several through waypoints.
#[derive(Debug, Clone)]
pub struct Route {
    legs: Vec<Leg>,
}

impl Route {
    pub fn legs(&self) -> &[Leg] {
        &self.legs
    }

    pub fn duration_s(&self) -> f64 {
        self.legs.iter().map(Leg::duration_s).sum()
    }
}

/// The fail-fast test ([`reach::trapped`]) of both ends of a leg: the obstacle that every
/// trajectory from `from` or into `to` enters, and which end, if proven.
pub fn trapped_ends(
    problem: &LegProblem,
    from: &Configuration,
    to: &Configuration,
    options: &Options,
) -> Option<(usize, End)> {
    trapped_end(problem, from, End::Departure, options)
        .map(|i| (i, End::Departure))
        .or_else(|| trapped_end(problem, to, End::Arrival, options).map(|i| (i, End::Arrival)))
}

/// The fail-fast test of one end `c` of a leg of `problem` (its limits, obstacles and steady
/// wind): the same for every leg from (or to) `c` in that wind, so the travel-time matrix runs
/// it once per node ([`route_with_ends`]).
pub fn trapped_end(
    problem: &LegProblem,
    c: &Configuration,
    end: End,
    options: &Options,
) -> Option<usize> {
    let wind = wind::steady_wind(problem);
    let step = if options.sample_step_s > 0.0 {
        options.sample_step_s.max(1e-3)
    } else {
        DEFAULT_STEP_S
    };
    reach::trapped(c, end, problem.limits, problem.obstacles, &wind, step)
}

/// The leg of `problem`, with a detour around the first obstacle hit if needed.
pub fn route(problem: &LegProblem, options: &Options) -> Result<Route, GeometricError> {
    route_with_ends(problem, options, || {
        trapped_ends(problem, &problem.from, &problem.to, options)
    })
}

/// [`route`] given the fail-fast test of the leg's ends (`trapped_end` of the start as a
/// departure, or else of the target as an arrival), called only when the direct leg hits an
/// obstacle.
pub fn route_with_ends(
    problem: &LegProblem,
    options: &Options,
    ends: impl FnOnce() -> Option<(usize, End)>,
) -> Result<Route, GeometricError> {
    let (from, to) = (&problem.from, &problem.to);
    // The direct leg; one the construction cannot make (its wind iteration at a jump of the
    // duration, a climb out of reach) may still be made of single families or of shorter legs.
    let hit = match wind::leg(problem, from, to, options, f64::INFINITY) {
        Ok(direct) => match clearance::first_violation(problem, &direct, options) {
            None => return Ok(Route { legs: vec![direct] }),
            Some(hit) => Ok(hit),
        },
        Err(e) if e.another_leg_may_help() => Err(e),
        Err(e) => return Err(e),
    };
    let name = |i: usize| problem.obstacles.items[i].name.clone();
    if hit.is_ok() && options.fail_fast {
        if let Some((i, end)) = ends() {
            return Err(GeometricError::Trapped {
                obstacle: name(i),
                end,
            });
        }
    }
    let effort = Effort::new(options.max_solves);
    if let Some(leg) = families::single_family(
        problem,
        from,
        to,
        options,
        f64::INFINITY,
        &effort,
        tangent::FAMILIES,
    ) {
        return Ok(Route { legs: vec![leg] });
    }
    let found = corridor::follow(problem, options, &effort);
    match (found, hit) {
        (Ok(legs), _) => Ok(Route { legs }),
        (Err(Failure::Stuck), Ok(i)) => {
            match maneuver::escape(problem, options, &Effort::new(options.max_solves / 4)) {
                Some(legs) => Ok(Route { legs }),
                None => Err(GeometricError::PathBlocked { obstacle: name(i) }),
            }
        }
        (Err(Failure::NoPath), Ok(i)) => Err(GeometricError::NoFreePath { obstacle: name(i) }),
        (Err(_), Err(e)) => Err(e),
    }
}

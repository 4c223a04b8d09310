//! Obstacles for the fast generator: the leg is checked against every obstacle's clearance on a
//! grid four times finer than the samples (every sample is a grid point); when it violates it,
//! the fastest clear leg of a single family of Algorithm 3.1 is taken, or else the leg is
//! repaired by a detour through one waypoint configuration beside the first obstacle
//! hit, heading along the start-target chord, i.e. two legs joined. Candidate waypoints: for a
//! vertical cylinder, the two points abeam its centre at `radius + clearance + margin`; for a
//! box, the four corners of its footprint inflated by `clearance + margin` (and, in 3D, the
//! point above its top); margins of 1, 2, 4 and 8 turning radii at V_max and the speeds V_min
//! and V_max at the waypoint. The fastest pair of legs that keeps the clearance wins; if none
//! does, the leg is `PathBlocked` (the collocation planner handles obstacles optimally and is
//! warm-started from this output).

use super::reach::{self, End};
use super::timeline::Leg;
use super::{free_leg, free_leg_checks, sample_step_s, GeometricError, Options};
use crate::ir::{Configuration, Shape};
use crate::plan::LegProblem;
use nalgebra::{Vector2, Vector3};

/// One leg, or two legs joined at a detour waypoint.
#[derive(Debug, Clone, Copy)]
pub struct Route {
    legs: [Leg; 2],
    len: usize,
}

impl Route {
    pub fn legs(&self) -> &[Leg] {
        &self.legs[..self.len]
    }

    pub fn duration_s(&self) -> f64 {
        self.legs().iter().map(Leg::duration_s).sum()
    }
}

/// The index of the first obstacle whose clearance a grid point of `leg` violates (the grid of
/// the module documentation: four points per sampling step in each cell, every sample on it).
///
/// Not every grid point is evaluated: the distance to an obstacle is 1-Lipschitz in position,
/// and the position moves at most `L = (V + |W|) / cos(gamma)` per second of planar time (`V`
/// the cell's larger end speed, `gamma` the profile's steepest path angle), so a grid point
/// with slack `d - need` certifies the next `slack / (L h)` points clear (`h` the grid step):
/// the same answer as evaluating all of them, found by jumping ("sphere tracing" along the grid).
pub fn first_violation(problem: &LegProblem, leg: &Leg, options: &Options) -> Option<usize> {
    let obstacles = &problem.obstacles;
    if obstacles.items.is_empty() {
        return None;
    }
    // A margin far above the sampling's rounding, far below any clearance.
    let need = obstacles.clearance_m + 1e-7;
    // Least slack over the obstacles, or the first obstacle violated.
    let check = |p: &Vector3<f64>| -> Result<f64, usize> {
        let mut slack = f64::INFINITY;
        for (i, o) in obstacles.items.iter().enumerate() {
            let d = o.shape.distance(p) - need;
            if d < 0.0 {
                return Err(i);
            }
            slack = slack.min(d);
        }
        Ok(slack)
    };
    let step_s = sample_step_s(options, leg);
    let profile = leg.profile();
    let gamma_max = profile
        .gamma0_rad
        .abs()
        .max(profile.plateau_rad.abs())
        .max(profile.gammaf_rad.abs());
    let cos_gamma = gamma_max.cos();
    let wind = leg.wind_mps.norm();
    let mut hit = None;
    let mut end = None;
    leg.for_each_cell(|cell, dt| {
        let n = 4.0 * (cell.tau_s / step_s).ceil().clamp(1.0, 1e7);
        let h = cell.tau_s / n;
        let v_end = cell.start[3] + cell.piece.accel_mps2 * cell.tau_s;
        // The bound on the motion per second of planar time, with 1e-9 relative to spare for
        // the rounding of the positions (~1e-12 m) against the certified distances.
        let lipschitz = (cell.start[3].max(v_end) + wind) / cos_gamma * (1.0 + 1e-9) + 1e-12;
        let mut i = 0.0;
        while i < n {
            let tau = h * i;
            let t = cell.t0_s + leg.cell_time(cell, tau);
            match check(&leg.sample(cell, tau, t, 0.0).position_m) {
                Err(o) => {
                    hit = Some(o);
                    return false;
                }
                Ok(slack) => {
                    // Points i + 1 ..= i + skip are at least `slack - skip h L >= 0` clear.
                    let skip = if lipschitz.is_finite() && h > 0.0 {
                        (slack / (lipschitz * h)).floor().min(1e7)
                    } else {
                        0.0
                    };
                    i += skip.max(0.0) + 1.0;
                }
            }
        }
        end = Some((*cell, cell.t0_s + dt));
        true
    });
    if hit.is_none() {
        if let Some((cell, t)) = end {
            hit = check(&leg.sample(&cell, cell.tau_s, t, 0.0).position_m).err();
        }
    }
    hit
}

/// The fastest leg from `from` to `to` that keeps the clearance: the generator's leg, or if it
/// violates it, the fastest clear one among every single family of Algorithm 3.1 (all turn
/// pairs, spiral variants and windings; e.g. a tight circle at the start's speed rather than an
/// accelerating spiral beside a pier).
/// `budget_s`: a leg slower than that is of no use to the caller and may be refused.
fn clear_leg(
    problem: &LegProblem,
    from: &Configuration,
    to: &Configuration,
    options: &Options,
    budget_s: f64,
) -> Option<Leg> {
    let leg = free_leg(problem, from, to, options, budget_s).ok()?;
    match first_violation(problem, &leg, options) {
        None => Some(leg),
        Some(_) => single_family(problem, from, to, options, budget_s),
    }
}

/// The fastest clear leg among the single families (see [`clear_leg`]). The families are
/// tried in the order of their calm-air legs (computed first, and reused by the wind
/// iteration), so that a fast clear one is found early and bounds the others' iterations.
fn single_family(
    problem: &LegProblem,
    from: &Configuration,
    to: &Configuration,
    options: &Options,
    budget_s: f64,
) -> Option<Leg> {
    // `free_leg`'s checks, once for all the families.
    let env = super::Envelope::from_limits(problem.limits).ok()?;
    free_leg_checks(problem, from, to).ok()?;
    let one = |family: usize| {
        let mut one = *options;
        one.search.family = Some(family);
        one.search.all_turn_pairs = true;
        one.search.extra_windings = 1;
        one
    };
    let calm: Vec<(usize, Leg, super::AirBase)> = (0..super::tangent::FAMILIES)
        .filter_map(|family| {
            let base =
                super::air_base(problem, &env, from, to, &to.position_m, &one(family)).ok()?;
            let (leg, _) = super::air_leg_from(problem, &env, from, &base, 0).ok()?;
            Some((family, leg, base))
        })
        .collect();
    // Sorted by (duration, family) through indices: the legs and bases are large to move.
    let mut order: Vec<(f64, usize, usize)> = calm
        .iter()
        .enumerate()
        .map(|(k, (family, leg, _))| (leg.duration_s(), *family, k))
        .collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let mut best: Option<Leg> = None;
    for &(_, family, k) in &order {
        let (_, calm_leg, base) = &calm[k];
        // Only a leg faster than the best clear one so far is of use (and none slower than
        // `budget_s` is kept): the budget is hard.
        let budget = super::wind::Budget {
            s: best
                .as_ref()
                .map_or(budget_s, |b| b.duration_s().min(budget_s)),
            hard: true,
        };
        let Ok(leg) = super::wind::solve_from(
            problem,
            &env,
            from,
            to,
            &one(family),
            *calm_leg,
            base,
            budget,
        ) else {
            continue;
        };
        let faster = best.as_ref().map_or(leg.duration_s() < budget_s, |b| {
            leg.duration_s() < b.duration_s()
        });
        if faster && first_violation(problem, &leg, options).is_none() {
            best = Some(leg);
        }
    }
    best
}

/// The fail-fast test ([`reach::trapped`]) of both ends of a leg: the obstacle that every
/// trajectory from `from` or into `to` enters, if proven.
fn trapped_ends(
    problem: &LegProblem,
    from: &Configuration,
    to: &Configuration,
    options: &Options,
) -> Option<usize> {
    trapped_end(problem, from, End::Departure, options)
        .or_else(|| trapped_end(problem, to, End::Arrival, options))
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
    let wind = super::wind::steady_wind(problem);
    let step = if options.sample_step_s > 0.0 {
        options.sample_step_s.max(1e-3)
    } else {
        Options::default().sample_step_s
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
    ends: impl FnOnce() -> Option<usize>,
) -> Result<Route, GeometricError> {
    let (from, to) = (&problem.from, &problem.to);
    let direct = free_leg(problem, from, to, options, f64::INFINITY)?;
    let Some(first_hit) = first_violation(problem, &direct, options) else {
        return Ok(Route {
            legs: [direct; 2],
            len: 1,
        });
    };
    let blocked = |i: usize| GeometricError::PathBlocked {
        obstacle: problem.obstacles.items[i].name.clone(),
    };
    if options.fail_fast {
        if let Some(i) = ends() {
            return Err(blocked(i));
        }
    }
    if let Some(leg) = single_family(problem, from, to, options, f64::INFINITY) {
        return Ok(Route {
            legs: [leg; 2],
            len: 1,
        });
    }
    let hit = first_hit;
    let limits = problem.limits;
    let radius = limits.speed_mps.max / limits.turn_rate_radps.max.min(-limits.turn_rate_radps.min);
    // Any leg lasts at least its distance over the largest ground speed: candidates in order of
    // that bound, and none once the bound exceeds the best pair found.
    let ground = limits.speed_mps.max + super::wind::steady_wind(problem).norm();
    let bound = |a: &Vector3<f64>, b: &Vector3<f64>| (b - a).norm() / ground;
    let mut candidates: Vec<(f64, Configuration)> =
        waypoints(problem, &problem.obstacles.items[hit].shape, radius)
            .map(|w| {
                let lb =
                    bound(&from.position_m, &w.position_m) + bound(&w.position_m, &to.position_m);
                (lb, w)
            })
            .filter(|(lb, _)| lb.is_finite())
            .collect();
    candidates.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut best: Option<(f64, Route)> = None;
    for (lb, waypoint) in candidates {
        if best.as_ref().is_some_and(|(t, _)| *t <= lb) {
            break;
        }
        // A waypoint no leg can reach or leave without entering a clearance is no detour.
        if options.fail_fast && trapped_ends(problem, &waypoint, &waypoint, options).is_some() {
            continue;
        }
        let rest = bound(&waypoint.position_m, &to.position_m);
        let budget = best.as_ref().map_or(f64::INFINITY, |(t, _)| *t - rest);
        let Some(a) = clear_leg(problem, from, &waypoint, options, budget) else {
            continue;
        };
        if best
            .as_ref()
            .is_some_and(|(t, _)| *t <= a.duration_s() + rest)
        {
            continue;
        }
        let budget = best
            .as_ref()
            .map_or(f64::INFINITY, |(t, _)| *t - a.duration_s());
        let Some(b) = clear_leg(problem, &waypoint, to, options, budget) else {
            continue;
        };
        let total = a.duration_s() + b.duration_s();
        if best.as_ref().is_some_and(|(t, _)| *t <= total) {
            continue;
        }
        best = Some((
            total,
            Route {
                legs: [a, b],
                len: 2,
            },
        ));
    }
    best.map(|(_, r)| r).ok_or_else(|| blocked(hit))
}

/// Candidate detour waypoints around `shape` (see the module documentation).
fn waypoints(
    problem: &LegProblem,
    shape: &Shape,
    radius_m: f64,
) -> impl Iterator<Item = Configuration> {
    let (p0, pf) = (problem.from.position_m, problem.to.position_m);
    let chord = (pf - p0).xy();
    let heading = if chord.norm() > 0.0 {
        chord.y.atan2(chord.x)
    } else {
        problem.from.heading_rad
    };
    let normal = Vector2::new(-heading.sin(), heading.cos());
    let clearance = problem.obstacles.clearance_m;
    let mid_z = 0.5 * (p0.z + pf.z);
    let planar = problem.is_planar();
    let gamma = problem.limits.vertical.map_or(0.0, |v| {
        0.0_f64.clamp(v.path_angle_rad.min, v.path_angle_rad.max)
    });
    let speeds = [problem.limits.speed_mps.min, problem.limits.speed_mps.max];
    let mut points: Vec<Vector3<f64>> = Vec::new();
    for margin in [1.0, 2.0, 4.0, 8.0].map(|k| k * radius_m) {
        match shape {
            Shape::Cylinder {
                center_m, radius_m, ..
            } => {
                let d = radius_m + clearance + margin;
                for side in [1.0, -1.0] {
                    let p = center_m + normal * (side * d);
                    points.push(Vector3::new(p.x, p.y, mid_z));
                }
            }
            Shape::Box(b) => {
                let e = clearance + margin;
                for (x, y) in [
                    (b.min_m.x - e, b.min_m.y - e),
                    (b.max_m.x + e, b.min_m.y - e),
                    (b.max_m.x + e, b.max_m.y + e),
                    (b.min_m.x - e, b.max_m.y + e),
                ] {
                    points.push(Vector3::new(x, y, mid_z));
                }
                if !planar {
                    let c = 0.5 * (b.min_m + b.max_m);
                    points.push(Vector3::new(c.x, c.y, b.max_m.z + e));
                }
            }
        }
    }
    points.into_iter().flat_map(move |p| {
        speeds.into_iter().map(move |v| Configuration {
            position_m: p,
            path_angle_rad: gamma,
            heading_rad: heading,
            speed_mps: v,
        })
    })
}

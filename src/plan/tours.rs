//! Inspection missions (thesis 3.3.4): the travel-time matrix, the routing, and the tours'
//! trajectories, made consistent.
//!
//! 1. The matrix: the fast generator between every ordered pair of nodes, in the forecast wind
//!    of the mission's start (`plan::matrix`). A pair it cannot connect is a forbidden arc,
//!    priced above the endurance so that no feasible tour uses it. When the forecast changes,
//!    an arc is priced in the slowest forecast segment that has a trajectory for it (a matrix
//!    per segment, the largest entry kept): a leg planned later in a stronger wind then finds
//!    no arc priced in the calm. A point some segment isolates is routed optimistically (the
//!    router has no time windows); when a leg of it fails in that segment, the plan says so,
//!    with every such point and the changes that free them in every forecast.
//! 2. The routing (`route::solve`): every point once, tours from and to the base, each tour's
//!    travel plus dwell within the endurance, total time minimal. Two searches run in
//!    parallel, from the mission's seed and from a second seed derived from it, and the
//!    cheaper is kept. Each is bounded by iteration counts, not by the clock
//!    ([`ROUTING_ITERATIONS`] at most, [`ROUTING_STALL`] without improvement), so the same
//!    mission and seed give the same tours on any machine; `planner { routing_time }` caps the
//!    wall clock as a safety net.
//! 3. Timing: tour k starts when tour k-1 has landed plus the vehicle's turnaround (battery
//!    swap); within a tour a leg starts when the previous one arrived plus its dwell. Each leg
//!    is planned with the forecast wind of its start time.
//! 4. Refinement: each leg of the chosen tours is planned by the mission's method (collocation
//!    warm-started from the fast leg for `optimal`; a leg collocation cannot solve keeps its
//!    fast trajectory and says so, `method: fast`). A leg that has no trajectory at all at its
//!    own start (its fast leg fails there) is not a plan failure: its arc is forbidden and the
//!    points are routed again (a point left with no arc in or out is then reported with why).
//!    If a refined tour breaks the endurance (a refined leg slower than its matrix estimate),
//!    the refined times replace the matrix entries and the points are routed again; at most
//!    [`MAX_ROUNDS`] rounds, then the plan fails with the tour that does not fit. A
//!    warm-started optimum is never slower than its fast leg, so the usual outcome is one
//!    round.

use super::compile::{
    fly_tour_with, plan_leg, Isolated, LegFailure, NodeRole, OnCollocationFailure, PlanError,
    PlanNode, PlannedLeg, Progress, Stage, Tour,
};
use super::geometric::GeometricError;
use super::matrix::{self, TravelTimes};
use super::suggest;
use crate::ir::Mission;
use crate::route;
use crate::wind::WindField;
use rayon::prelude::*;
use std::collections::BTreeMap;

/// Genetic iterations of each routing search, at most (deterministic for a seed).
pub const ROUTING_ITERATIONS: u64 = 5_000;

/// A routing search stops after this many iterations without a better solution. On the
/// bridge the best tours come from the initial population; on the generated 50-point mission
/// (fast legs, seeds 1-7, two searches each) five seeds reach the tours they reach with 1,500
/// and two are 0.01 % longer (1569.05 s against 1568.89 s), for 0.7 s less routing.
pub const ROUTING_STALL: u64 = 700;

/// The second search's seed is the mission's seed with these bits flipped.
const SECOND_SEED: u64 = 0x9e37_79b9_7f4a_7c15;

/// Routing rounds of the refinement loop.
pub const MAX_ROUNDS: usize = 6;

/// Routings at most whose tours' estimated arcs (`matrix::TravelTimes::estimated`) are
/// searched and, when one is dearer than its estimate, routed again before the legs are
/// planned; after the last, the tours go on to the refinement, which times every leg anyway.
pub const MAX_SEARCHES: usize = 30;

/// The routed tours and the matrix they were routed on.
pub fn inspection_tours(
    mission: &Mission,
    nodes: &[PlanNode],
    wind: &WindField,
    progress: &dyn Fn(Progress),
) -> Result<(Vec<Tour>, TravelTimes), PlanError> {
    let report = |stage, done, total| progress(Progress { stage, done, total });
    report(Stage::Matrix, 0, 1);
    let (mut times, mut segments) = forecast_matrices(mission, wind);
    report(Stage::Matrix, 1, 1);
    // Why each arc is forbidden: the matrices' reasons, then the legs that failed in their
    // own wind.
    let mut blocked = times.blocked.clone();
    isolated_points(mission, wind, nodes, &times.seconds, &blocked, &segments)?;
    let mut travel: Vec<Vec<Option<f64>>> = times.seconds.clone();
    let endurance = mission.vehicle.tour_budget_s().unwrap_or(f64::INFINITY);
    let mut round = 1;
    let mut cache = Legs::new();
    // The arcs priced by a chain of others (a large mission's, `plan::matrix`) not searched yet.
    let mut estimated: std::collections::BTreeSet<(usize, usize)> =
        times.estimated.iter().copied().collect();
    let mut searches = 0;
    loop {
        report(Stage::Routing, round - 1, MAX_ROUNDS);
        let routes = route_points(mission, nodes, &travel)?;
        // The estimated arcs of the tours are searched before any leg is planned; when one is
        // dearer than its estimate (or has no trajectory), the points are routed again.
        let used: Vec<(usize, usize)> = routes
            .iter()
            .flat_map(|r| {
                let path: Vec<usize> = std::iter::once(0)
                    .chain(r.iter().copied())
                    .chain(std::iter::once(0))
                    .collect();
                path.windows(2).map(|w| (w[0], w[1])).collect::<Vec<_>>()
            })
            .filter(|a| estimated.remove(a))
            .collect();
        if !used.is_empty() {
            searches += 1;
            let dearer = search_estimated(mission, wind, &used, &mut segments, &mut travel);
            for &(i, j) in &used {
                times.seconds[i][j] = travel[i][j];
                if travel[i][j].is_none() {
                    let reason = segments.iter().find_map(|s| {
                        s.blocked
                            .iter()
                            .find(|(a, b, _)| (*a, *b) == (i, j))
                            .map(|(_, _, e)| e.clone())
                    });
                    let reason = reason.unwrap_or(GeometricError::NoConstruction);
                    times.blocked.push((i, j, reason.clone()));
                    blocked.push((i, j, reason));
                }
            }
            times.estimated.retain(|a| estimated.contains(a));
            if dearer && searches < MAX_SEARCHES {
                isolated_points(mission, wind, nodes, &travel, &blocked, &segments)?;
                continue;
            }
        }
        let total: usize = routes.iter().map(|r| r.len() + 1).sum();
        let flown = fly_tours(
            mission,
            nodes,
            wind,
            &routes,
            &travel,
            &mut cache,
            &|done| report(Stage::Legs, done, total),
        );
        let tours = match flown {
            Ok(tours) => tours,
            // A leg with no trajectory at its own start (e.g. in a later, stronger forecast
            // than the matrix's): its arc is forbidden and the points routed again.
            Err(Failed {
                from,
                to,
                start_s,
                error,
            }) => {
                // A point no trajectory leaves (or reaches) in the forecast of the leg's start
                // can only be flown in another one: said so, with every point some forecast
                // isolates and the changes that free them in every forecast, rather than routed
                // again until the rounds run out.
                if let Some(segment) = segments.iter().rev().find(|s| s.from_s <= start_s) {
                    let here = isolated(&segment.seconds);
                    if here.contains(&(from, true)) || here.contains(&(to, false)) {
                        let mut found = isolated_anywhere(&travel, &segments);
                        // The failing leg's point first.
                        found.sort_by_key(|&(i, leaves)| {
                            !(i == from && leaves || i == to && !leaves)
                        });
                        return Err(isolated_error(
                            mission,
                            wind,
                            nodes,
                            &found,
                            &segment.blocked,
                            Some(segment.from_s),
                        ));
                    }
                }
                if round == MAX_ROUNDS {
                    return Err(*error);
                }
                travel[from][to] = None;
                if let PlanError::Leg {
                    source: LegFailure::Fast(reason),
                    ..
                } = &*error
                {
                    blocked.push((from, to, reason.clone()));
                }
                isolated_points(mission, wind, nodes, &travel, &blocked, &segments)?;
                round += 1;
                continue;
            }
        };
        // The endurance holds up to rounding of sums of ~1e3 s terms.
        let Some(over) = tours
            .iter()
            .find(|t| t.flight_time_s > endurance * (1.0 + 1e-9))
        else {
            return Ok((tours, times));
        };
        if round == MAX_ROUNDS {
            let minutes = ((over.flight_time_s + mission.vehicle.reserve_s) / 60.0).ceil();
            return Err(PlanError::EnduranceBroken {
                tour: over.nodes.iter().map(|&i| nodes[i].name.clone()).collect(),
                flight_time_s: over.flight_time_s,
                budget_s: endurance,
                endurance_s: minutes * 60.0,
                help: format!(
                    "raise the vehicle's `endurance` to at least `{minutes} min` (this tour, \
                     the reserve kept), or shorten the dwells: the refined legs are slower than \
                     the fast generator's estimates"
                ),
            });
        }
        // The refined legs' times (in their own wind) replace the matrix's estimates.
        for t in &tours {
            for leg in &t.legs {
                travel[leg.from][leg.to] = Some(leg.flight_s());
            }
        }
        round += 1;
    }
}

/// The matrix of every forecast segment (the start's, then one per switching time), and the
/// matrix routed on: an arc is priced in the slowest segment that has a trajectory for it, and
/// forbidden only when none has (module doc, 1).
fn forecast_matrices(mission: &Mission, wind: &WindField) -> (TravelTimes, Vec<Segment>) {
    let starts: Vec<f64> = std::iter::once(0.0).chain(wind.switching_times()).collect();
    let mut matrices =
        matrix::travel_times_at(mission, &matrix::mission_nodes(mission), wind, &starts);
    let matrices_estimated: Vec<Vec<(usize, usize)>> = matrices
        .iter_mut()
        .map(|t| std::mem::take(&mut t.estimated))
        .collect();
    let segments: Vec<Segment> = starts
        .into_iter()
        .zip(matrices)
        .map(|(at, t)| Segment {
            from_s: at,
            seconds: t.seconds,
            blocked: t.blocked,
        })
        .collect();
    let mut seconds = segments[0].seconds.clone();
    for later in &segments[1..] {
        for (i, row) in later.seconds.iter().enumerate() {
            for (j, t) in row.iter().enumerate() {
                let here = &mut seconds[i][j];
                *here = match (*here, t) {
                    (Some(a), Some(b)) => Some(a.max(*b)),
                    (a, b) => a.or(*b),
                };
            }
        }
    }
    let mut blocked = segments[0].blocked.clone();
    blocked.retain(|(i, j, _)| seconds[*i][*j].is_none());
    let mut estimated: Vec<(usize, usize)> = matrices_estimated.into_iter().flatten().collect();
    estimated.sort_unstable();
    estimated.dedup();
    (
        TravelTimes {
            seconds,
            blocked,
            estimated,
        },
        segments,
    )
}

/// Searches the estimated arcs `arcs` in every forecast segment, into the segments and
/// `travel` (priced as [`forecast_matrices`] does: the slowest segment with a trajectory);
/// whether one is dearer than its estimate or has no trajectory.
fn search_estimated(
    mission: &Mission,
    wind: &WindField,
    arcs: &[(usize, usize)],
    segments: &mut [Segment],
    travel: &mut [Vec<Option<f64>>],
) -> bool {
    let ir = matrix::mission_nodes(mission);
    let options = super::geometric::Options::default();
    let starts: Vec<f64> = segments.iter().map(|s| s.from_s).collect();
    let found: Vec<Vec<Result<f64, GeometricError>>> = arcs
        .par_iter()
        .map(|&(i, j)| {
            let (from, to) = ((ir[i], i == 0), (ir[j], j == 0));
            starts
                .iter()
                .map(|&at| matrix::entry(mission, wind, from, to, at, &options))
                .collect()
        })
        .collect();
    let mut dearer = false;
    for (&(i, j), times) in arcs.iter().zip(found) {
        let mut slowest: Option<f64> = None;
        for (segment, t) in segments.iter_mut().zip(times) {
            match t {
                Ok(t) => {
                    segment.seconds[i][j] = Some(t);
                    slowest = Some(slowest.map_or(t, |s| s.max(t)));
                }
                Err(e) => {
                    segment.seconds[i][j] = None;
                    segment.blocked.push((i, j, e));
                }
            }
        }
        dearer |= match (travel[i][j], slowest) {
            (Some(estimate), Some(t)) => t > estimate,
            _ => true,
        };
        travel[i][j] = slowest;
    }
    dearer
}

/// The travel times of one forecast segment (from `from_s` to the next switch), and why its
/// forbidden arcs are.
struct Segment {
    from_s: f64,
    seconds: Vec<Vec<Option<f64>>>,
    blocked: Vec<(usize, usize, GeometricError)>,
}

/// A point no trajectory leaves (or reaches) cannot be in any tour: said with the
/// generator's reason (`blocked`: why each forbidden arc is), before the router would report it
/// by number, with every other such point and the changes that free them (`plan::suggest`).
///
/// Only `travel` decides whether the mission fails here; the diagnostic then names every point
/// some forecast segment isolates too, so that its changes free them all.
fn isolated_points(
    mission: &Mission,
    wind: &WindField,
    nodes: &[PlanNode],
    travel: &[Vec<Option<f64>>],
    blocked: &[(usize, usize, GeometricError)],
    segments: &[Segment],
) -> Result<(), PlanError> {
    if isolated(travel).is_empty() {
        return Ok(());
    }
    let found = isolated_anywhere(travel, segments);
    Err(isolated_error(mission, wind, nodes, &found, blocked, None))
}

/// The points [`isolated`] by `travel`, then those some segment's matrix isolates.
fn isolated_anywhere(travel: &[Vec<Option<f64>>], segments: &[Segment]) -> Vec<(usize, bool)> {
    let mut found = isolated(travel);
    for segment in segments {
        for point in isolated(&segment.seconds) {
            if !found.iter().any(|f| f.0 == point.0) {
                found.push(point);
            }
        }
    }
    found
}

/// The points (not the base) that `travel` gives no arc out of (`true`) or, else, into.
fn isolated(travel: &[Vec<Option<f64>>]) -> Vec<(usize, bool)> {
    let n = travel.len();
    (1..n)
        .filter_map(|i| {
            let out = (0..n).any(|j| j != i && travel[i][j].is_some());
            let into = (0..n).any(|j| j != i && travel[j][i].is_some());
            (!out || !into).then_some((i, !out))
        })
        .collect()
}

/// The diagnostic of the isolated points `found` (`(node, leaves)`, see [`isolated`]), in the
/// forecast from `from_s` when only that segment isolates them.
fn isolated_error(
    mission: &Mission,
    wind: &WindField,
    nodes: &[PlanNode],
    found: &[(usize, bool)],
    blocked: &[(usize, usize, GeometricError)],
    from_s: Option<f64>,
) -> PlanError {
    let (i, leaves) = found[0];
    let arc = |j: usize| if leaves { (i, j) } else { (j, i) };
    let reason = blocked
        .iter()
        .find(|(a, b, _)| (*a, *b) == arc(0))
        .or_else(|| blocked.iter().find(|(a, b, _)| *a == i || *b == i))
        .map(|(_, _, e)| e.clone());
    let ir_nodes = matrix::mission_nodes(mission);
    // Each point's search in parallel (its own checks run in parallel too, but leave a core
    // idle while one candidate's slowest leg finishes): every point's fix is needed.
    let fixes: Vec<suggest::Fix> = found
        .par_iter()
        .map(|&(k, _)| suggest::isolated(mission, &ir_nodes, k, wind))
        .collect::<Vec<_>>()
        .into_iter()
        .map_while(|f| f)
        .collect();
    let all = fixes.len() == found.len();
    let help = if all {
        let list: Vec<String> = fixes.iter().map(ToString::to_string).collect();
        format!(
            "{}: this gives every such point a trajectory out and in, in every forecast wind",
            list.join("; ")
        )
    } else {
        "in the forecast wind the vehicle cannot leave or reach this configuration without \
         entering an obstacle's clearance, and no nearby heading or position was found to free \
         it: move the point away from the obstacle, or lower the clearance"
            .to_string()
    };
    PlanError::Isolated(Box::new(Isolated {
        point: nodes[i].name.clone(),
        direction: if leaves { "leaves" } else { "reaches" },
        from_s,
        reason,
        others: found[1..]
            .iter()
            .map(|&(k, _)| nodes[k].name.clone())
            .collect(),
        fixes: if all { fixes } else { Vec::new() },
        help,
    }))
}

/// The router on the matrix: tours as lists of node indices (base excluded).
fn route_points(
    mission: &Mission,
    nodes: &[PlanNode],
    travel: &[Vec<Option<f64>>],
) -> Result<Vec<Vec<usize>>, PlanError> {
    let endurance = mission.vehicle.tour_budget_s();
    let solution =
        match routing_instance(nodes, travel, endurance).and_then(|i| search_routes(mission, &i)) {
            // Every point fits a tour of its own (`check_servable`), yet no set of tours serves
            // them all: points reached only through the same others. Said so with the endurance
            // that routes them.
            Err(route::RouteError::NoFeasibleSolution { vehicles }) if endurance.is_some() => {
                return Err(endurance_short(mission, nodes, travel, vehicles));
            }
            found => found.map_err(|e| unservable(mission, nodes, travel, e))?,
        };
    for r in &solution.routes {
        let path: Vec<usize> = std::iter::once(0)
            .chain(r.iter().copied())
            .chain(std::iter::once(0))
            .collect();
        if let Some(w) = path.windows(2).find(|w| travel[w[0]][w[1]].is_none()) {
            return Err(PlanError::Blocked {
                from: nodes[w[0]].name.clone(),
                to: nodes[w[1]].name.clone(),
            });
        }
    }
    Ok(solution.routes)
}

/// The routing instance of `travel` (the nodes' dwells as service) within the tour budget
/// `endurance` (s).
fn routing_instance(
    nodes: &[PlanNode],
    travel: &[Vec<Option<f64>>],
    endurance: Option<f64>,
) -> Result<route::Instance, route::RouteError> {
    // Forbidden arcs: dearer than the endurance and than any tour of known arcs (whose travel
    // is at most the sum of every known entry), so the router never keeps one.
    let known: f64 = travel.iter().flatten().flatten().sum();
    let forbidden = 2.0 * endurance.unwrap_or(0.0).max(known) + 1.0;
    let matrix: Vec<Vec<f64>> = travel
        .iter()
        .map(|r| r.iter().map(|x| x.unwrap_or(forbidden)).collect())
        .collect();
    let service: Vec<f64> = nodes.iter().map(PlanNode::on_point_s).collect();
    let instance = route::Instance::new(matrix, service)?;
    match endurance {
        Some(limit) => instance.with_max_duration(limit),
        None => Ok(instance),
    }
}

/// The router's best tours of `instance`: two searches from different seeds, the cheaper kept.
fn search_routes(
    mission: &Mission,
    instance: &route::Instance,
) -> Result<route::Solution, route::RouteError> {
    // Two searches from different seeds on the two cores the plan has (nothing else runs
    // while it routes), the cheaper kept (the first on a tie): each is deterministic, so the
    // choice is too.
    let search = |seed| {
        let options = route::Options {
            time_limit: Some(std::time::Duration::from_secs_f64(
                mission.planner.routing_time_s.max(0.1),
            )),
            max_iterations: Some(ROUTING_ITERATIONS),
            max_stall: Some(ROUTING_STALL),
            seed,
        };
        route::solve(instance, &options)
    };
    let seed = mission.planner.seed;
    let (first, second) = rayon::join(|| search(seed), || search(seed ^ SECOND_SEED));
    let (first, second) = (first?, second?);
    Ok(if second.cost < first.cost {
        second
    } else {
        first
    })
}

/// Whole minutes of endurance [`endurance_short`] tries above the mission's, at most.
const MAX_EXTRA_MINUTES: f64 = 64.0;

/// Every point fits a tour of its own (`route::Instance::check_servable`'s bound), but no set
/// of tours serves them all: `plan::endurance_too_short`, with the least whole minutes of
/// endurance (the reserve kept) at which the router serves them, found by doubling then
/// bisecting the extra minutes, and the tour that needs them.
fn endurance_short(
    mission: &Mission,
    nodes: &[PlanNode],
    travel: &[Vec<Option<f64>>],
    vehicles: usize,
) -> PlanError {
    let failed = PlanError::Route(route::RouteError::NoFeasibleSolution { vehicles });
    let (Some(budget_s), reserve_s) = (mission.vehicle.tour_budget_s(), mission.vehicle.reserve_s)
    else {
        return failed;
    };
    let minutes = ((budget_s + reserve_s) / 60.0).ceil();
    let routes_at = |extra: f64| {
        let limit = (minutes + extra) * 60.0 - reserve_s;
        let instance = routing_instance(nodes, travel, Some(limit)).ok()?;
        search_routes(mission, &instance)
            .ok()
            .map(|s| (instance, s))
    };
    // Doubling: `low` extra minutes fail, `high` serve.
    let (mut low, mut high) = (0.0, 1.0);
    let (mut instance, mut found) = loop {
        match routes_at(high) {
            Some(s) => break s,
            None if high >= MAX_EXTRA_MINUTES => return failed,
            None => (low, high) = (high, 2.0 * high),
        }
    };
    while high - low > 1.0 {
        let mid = ((low + high) / 2.0_f64).floor();
        match routes_at(mid) {
            Some((i, s)) => (high, instance, found) = (mid, i, s),
            None => low = mid,
        }
    }
    // The tour of the solution that needs the most time (dwells included).
    let duration = |r: &Vec<usize>| {
        route::solution::route_travel(&instance, r)
            + r.iter().map(|&i| instance.service(i)).sum::<f64>()
    };
    let Some((tour, flight_time_s)) = found
        .routes
        .iter()
        .map(|r| (r, duration(r)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
    else {
        return failed;
    };
    let endurance_min = minutes + high;
    let mut names = vec![nodes[0].name.clone()];
    names.extend(tour.iter().map(|&i| nodes[i].name.clone()));
    names.push(nodes[0].name.clone());
    PlanError::EnduranceShort {
        tour: names,
        flight_time_s,
        budget_s,
        endurance_s: endurance_min * 60.0,
        help: format!(
            "raise the vehicle's `endurance` to at least `{endurance_min} min`{}: then a set of \
             tours serves every point; or move the base closer, or shorten the dwells",
            if reserve_s > 0.0 {
                " (the reserve kept)"
            } else {
                ""
            },
        ),
    }
}

/// A leg of a tour that has no trajectory: its arc, its start (mission time, s) and why.
struct Failed {
    from: usize,
    to: usize,
    start_s: f64,
    error: Box<PlanError>,
}

/// A point the router finds no tour for, by name, with the endurance that serves it alone.
fn unservable(
    mission: &Mission,
    nodes: &[PlanNode],
    travel: &[Vec<Option<f64>>],
    e: route::RouteError,
) -> PlanError {
    let (route::RouteError::UnservablePoint { id, limit, .. }
    | route::RouteError::EnduranceTooSmall { id, limit, .. }) = e
    else {
        return PlanError::Route(e);
    };
    // The instance's labels are 1-based: node `id - 1`.
    let i = id - 1;
    let (Some(point), Some(out), Some(back)) = (
        nodes.get(i),
        travel[0].get(i).copied().flatten(),
        travel.get(i).and_then(|r| r[0]),
    ) else {
        return PlanError::Route(e);
    };
    let round_trip_s = out + point.on_point_s() + back;
    // The endurance suggested serves every point alone (not only this one: with just enough
    // for it, the next point out of reach would be refused in turn).
    let alone =
        |k: usize| Some(travel[0].get(k).copied()?? + nodes[k].on_point_s() + travel[k][0]?);
    let worst_s = (1..nodes.len())
        .filter_map(alone)
        .fold(round_trip_s, f64::max);
    let reserve_s = mission.vehicle.reserve_s;
    let minutes = ((worst_s + reserve_s) / 60.0).ceil();
    PlanError::Unservable {
        point: point.name.clone(),
        round_trip_s,
        budget_s: limit,
        endurance_s: minutes * 60.0,
        help: format!(
            "raise the vehicle's `endurance` to at least `{minutes} min`{}: then a tour serves \
             `{}` alone, and every other point too; or move the base closer, or shorten the \
             dwell",
            if reserve_s > 0.0 {
                " (the reserve kept)"
            } else {
                ""
            },
            point.name
        ),
    }
}

/// Legs already planned, by (from, to), for a forecast that does not change in time.
type Legs = BTreeMap<(usize, usize), Result<PlannedLeg, PlanError>>;

/// Plans every leg of the tours in time order (module doc, 3 and 4).
///
/// When the forecast never switches (one steady segment from time 0), a leg does not depend on
/// its start time: every leg of the routes not yet in `cache` is then planned at once, in
/// parallel (rayon; each leg a pure function of its nodes, so the plan is the same as one after
/// the other), and kept for the next refinement rounds. Otherwise legs are planned in order,
/// each with the forecast of its start time.
fn fly_tours(
    mission: &Mission,
    nodes: &[PlanNode],
    wind: &WindField,
    routes: &[Vec<usize>],
    travel: &[Vec<Option<f64>>],
    cache: &mut Legs,
    legs_done: &dyn Fn(usize),
) -> Result<Vec<Tour>, Failed> {
    let orders: Vec<Vec<usize>> = routes
        .iter()
        .map(|r| {
            std::iter::once(0)
                .chain(r.iter().copied())
                .chain(std::iter::once(0))
                .collect()
        })
        .collect();
    let invariant = wind.switching_times().next().is_none();
    // A leg of an invariant forecast: its start time does not matter.
    let timeless_leg = |from: usize, to: usize| {
        plan_leg(
            mission,
            nodes,
            wind,
            from,
            to,
            0.0,
            OnCollocationFailure::KeepFast,
        )
    };
    if invariant {
        let mut todo: Vec<(usize, usize)> = orders
            .iter()
            .flat_map(|o| o.windows(2).map(|w| (w[0], w[1])))
            .filter(|arc| !cache.contains_key(arc))
            .collect();
        todo.sort_unstable();
        todo.dedup();
        // Longest first, handed out one at a time (`par_bridge` pulls from the iterator in
        // order): the greedy longest-processing-time schedule, so that a long leg (the ones
        // whose grid is refined cost the most) does not start last and end alone. The result
        // is a map: the order does not matter to it.
        let estimate = |&(from, to): &(usize, usize)| travel[from][to].unwrap_or(f64::INFINITY);
        todo.sort_by(|a, b| estimate(b).total_cmp(&estimate(a)).then(a.cmp(b)));
        let solved: Vec<_> = todo
            .into_iter()
            .par_bridge()
            .map(|(from, to)| ((from, to), timeless_leg(from, to)))
            .collect();
        cache.extend(solved);
    }
    let mut clock_s = 0.0;
    let mut before = 0;
    let mut tours = Vec::with_capacity(routes.len());
    for (k, order) in orders.iter().enumerate() {
        if k > 0 {
            clock_s += mission.vehicle.turnaround_s;
        }
        let done = |n: usize| legs_done(before + n);
        // The first leg that fails, kept with its arc.
        let failed = std::cell::RefCell::new(None);
        let keep = |from: usize, to: usize, start_s: f64, r: Result<PlannedLeg, PlanError>| {
            if let Err(e) = &r {
                failed
                    .borrow_mut()
                    .get_or_insert((from, to, start_s, e.clone()));
            }
            r
        };
        let tour = if invariant {
            fly_tour_with(
                nodes,
                order,
                clock_s,
                |from, to, start_s| {
                    let leg = cache
                        .get(&(from, to))
                        .cloned()
                        .unwrap_or_else(|| timeless_leg(from, to));
                    keep(from, to, start_s, leg)
                },
                &done,
            )
        } else {
            fly_tour_with(
                nodes,
                order,
                clock_s,
                |from, to, start_s| {
                    let leg = plan_leg(
                        mission,
                        nodes,
                        wind,
                        from,
                        to,
                        start_s,
                        OnCollocationFailure::KeepFast,
                    );
                    keep(from, to, start_s, leg)
                },
                &done,
            )
        };
        // Every failure goes through `keep`, which holds the first.
        let tour = match (tour, failed.into_inner()) {
            (Ok(tour), _) => tour,
            (Err(error), first) => {
                let (from, to, start_s, error) = first.unwrap_or((0, 0, clock_s, error));
                return Err(Failed {
                    from,
                    to,
                    start_s,
                    error: Box::new(error),
                });
            }
        };
        before += tour.legs.len();
        clock_s += tour.flight_time_s;
        tours.push(tour);
    }
    Ok(tours)
}

/// The inspection points of `mission` (`points`) as plan nodes, with their acquisition
/// allowance.
pub fn inspection_nodes<'a>(
    mission: &Mission,
    points: &'a [crate::ir::Node],
) -> impl Iterator<Item = PlanNode> + 'a {
    let acquire_s = crate::plan::hover::acquire_allowance_s(mission, NodeRole::Inspect);
    points.iter().map(move |p| PlanNode {
        name: p.name.clone(),
        role: NodeRole::Inspect,
        config: p.config,
        dwell_s: p.dwell_s,
        loiter: None,
        acquire_s,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::compile::tests::check_tour_legs;

    /// Five points around a pier in a steady wind, an endurance that needs two tours, the fast
    /// planner (quick enough for debug builds).
    const SMALL: &str = r#"
mission "five points" {
  vehicle "q" quadrotor {
    mass 1.6 kg
    inertia (0.02, 0.02, 0.04) kg*m^2
    arm 0.25 m
    thrust 0 N .. 30 N
    endurance 150 s
    turnaround 60 s
  }
  limits {
    speed 0.2 m/s .. 4 m/s
    path_angle -20 deg .. 20 deg
    climb_rate -15 deg/s .. 15 deg/s
    turn_rate -30 deg/s .. 30 deg/s
    accel -1.25 m/s^2 .. 1.25 m/s^2
  }
  wind {
    steady (0.5, 0.2, 0) m/s from 0 s
  }
  obstacles {
    clearance 2 m
    cylinder "pier" center (40, 0) m radius 2 m height 0 m .. 20 m
  }
  base "home" at (0, 0, 0) m heading 0 deg speed 0.5 m/s
  inspect "a" at (30, -10, 5) m heading 0 deg speed 1 m/s dwell 20 s
  inspect "b" at (50, -10, 5) m heading 90 deg speed 1 m/s dwell 20 s
  inspect "c" at (50, 10, 5) m heading 180 deg speed 1 m/s dwell 20 s
  inspect "d" at (30, 10, 8) m heading 270 deg speed 1 m/s dwell 20 s
  inspect "e" at (40, 0, 25) m heading 0 deg path_angle 0 deg speed 1 m/s dwell 20 s
  planner {
    trajectory fast
    seed 3
  }
}
"#;

    #[test]
    fn tours_visit_every_point_once_within_the_endurance_with_valid_legs() {
        let mission = crate::check_source(SMALL).mission.expect("checks");
        let plan = crate::plan::compile(&mission).expect("plans");
        assert!(plan.tours.len() >= 2, "150 s of endurance needs two tours");
        let mut seen: Vec<usize> = plan
            .tours
            .iter()
            .flat_map(|t| t.nodes[1..t.nodes.len() - 1].to_vec())
            .collect();
        seen.sort_unstable();
        assert_eq!(seen, vec![1, 2, 3, 4, 5]);
        let mut landed = 0.0;
        for (k, t) in plan.tours.iter().enumerate() {
            assert_eq!((t.nodes[0], t.nodes[t.nodes.len() - 1]), (0, 0));
            // Rounding of sums of ~100 s terms.
            assert!(t.flight_time_s <= 150.0 + 1e-6, "{}", t.flight_time_s);
            let first = t.legs[0].start_s - t.legs[0].departure_yaw_s;
            if k > 0 {
                assert!(
                    (first - (landed + 60.0)).abs() < 1e-9,
                    "turnaround between tours"
                );
            }
            let clock = check_tour_legs(&mission, &plan, t, first);
            assert!((clock - first - t.flight_time_s).abs() < 1e-9);
            landed = clock;
        }
        // The same mission and seed: the same plan.
        assert_eq!(crate::plan::compile(&mission).ok(), Some(plan));
    }

    /// Points 1 and 2 of `SMALL` (dwell 20 s) are left only toward point 3, which reaches the
    /// base: each fits a tour with 3 (10 + 20 + 10 + 20 + 10 = 70 s of a 150 s budget), both
    /// need it, and the only tour of all three, 0-1-2-3-0, takes 10 + 20 + 100 + 20 + 10 + 20 +
    /// 10 = 190 s. The router refuses at 150 s, names 4 min, and routes at 4 min.
    #[test]
    fn points_that_share_their_way_back_get_the_endurance_that_routes_them() {
        let mut mission = crate::check_source(SMALL).mission.expect("checks");
        let crate::ir::Task::Inspect(points) = &mission.task else {
            panic!("an inspection")
        };
        let nodes: Vec<PlanNode> = std::iter::once(PlanNode {
            name: mission.base.name.clone(),
            role: NodeRole::Base,
            config: mission.base.config,
            dwell_s: 0.0,
            loiter: None,
            acquire_s: 0.0,
        })
        .chain(inspection_nodes(&mission, points))
        .collect();
        let far = 200.0;
        let mut travel = vec![vec![Some(far); 6]; 6];
        for (i, row) in travel.iter_mut().enumerate() {
            row[i] = Some(0.0);
        }
        travel[0] = vec![Some(10.0); 6];
        travel[0][0] = Some(0.0);
        for (from, to, s) in [(1, 3, 10.0), (2, 3, 10.0), (1, 2, 100.0), (3, 0, 10.0)] {
            travel[from][to] = Some(s);
        }
        for i in [4, 5] {
            travel[i][0] = Some(10.0);
        }
        let refused = route_points(&mission, &nodes, &travel);
        let Err(PlanError::EnduranceShort {
            endurance_s, tour, ..
        }) = &refused
        else {
            panic!("{refused:?}")
        };
        // Whole minutes, exactly.
        assert!((*endurance_s - 240.0).abs() < 1e-9, "{endurance_s}");
        assert_eq!(tour, &["home", "a", "b", "c", "home"]);
        let suggested = refused.unwrap_err().suggested_endurance_s();
        assert!(suggested.is_some_and(|s| (s - 240.0).abs() < 1e-9));
        mission.vehicle.endurance_s = Some(240.0);
        let routes = route_points(&mission, &nodes, &travel).expect("routes at 4 min");
        assert!(routes.contains(&vec![1, 2, 3]), "{routes:?}");
    }

    #[test]
    fn progress_reports_every_stage_and_every_leg() {
        let mission = crate::check_source(SMALL).mission.expect("checks");
        let seen = std::cell::RefCell::new(Vec::new());
        let plan = crate::plan::compile_with_progress(&mission, &|p| seen.borrow_mut().push(p))
            .expect("plans");
        let seen = seen.into_inner();
        let matrix: Vec<_> = seen.iter().filter(|p| p.stage == Stage::Matrix).collect();
        assert_eq!(matrix.len(), 2);
        assert_eq!((matrix[1].done, matrix[1].total), (1, 1));
        assert!(seen.iter().any(|p| p.stage == Stage::Routing));
        // The last round's legs: 1, 2, ... up to the number of legs of the plan.
        let legs: usize = plan.tours.iter().map(|t| t.legs.len()).sum();
        let last: Vec<usize> = seen
            .iter()
            .rev()
            .take_while(|p| p.stage == Stage::Legs)
            .map(|p| p.done)
            .collect();
        assert_eq!(last, (1..=legs).rev().collect::<Vec<_>>());
        assert!(seen.iter().all(|p| p.done <= p.total));
        // Reporting changes nothing.
        assert_eq!(crate::plan::compile(&mission).ok(), Some(plan));
    }
}

//! The travel-time matrix of an inspection mission (thesis 3.3.4): the fast generator's
//! minimum time between every ordered pair of nodes (the base, then the inspection points),
//! obstacle-aware, in the forecast wind at a given mission time. Asymmetric: the time from q_i
//! to q_j depends on both configurations (position, heading, path angle, speed) and the wind.
//!
//! Computed in parallel (rayon, one task per entry); each entry is independent, so the matrix is
//! the same whatever the thread count. A pair the generator cannot connect (e.g. a departure
//! the wind pushes into an obstacle's clearance) is a forbidden arc, kept with its reason: the
//! router avoids it, and a point left with no way in or out is reported by the planner.
//!
//! A hovering vehicle may yaw on the spot before leaving the base or a point it dwells at
//! (`plan::hover`): its entry is then the yaw plus the leg from the chosen departure heading.

use super::geometric::reach::End;
use super::geometric::route::{trapped_end, trapped_ends};
use super::geometric::{self, GeometricError, Options};
use super::{hover, LegProblem};
use crate::ir::{Configuration, Mission, Node};
use crate::wind::WindField;
use rayon::prelude::*;
use std::sync::OnceLock;

/// The matrix and, for the pairs the fast generator could not connect, why.
#[derive(Debug, Clone, PartialEq)]
pub struct TravelTimes {
    /// `seconds[i][j]`: the time from node i to node j; `None` where no trajectory was found
    /// (a forbidden arc for the router); 0 on the diagonal.
    pub seconds: Vec<Vec<Option<f64>>>,
    /// `(i, j, reason)` for every `None`, in row-major order.
    pub blocked: Vec<(usize, usize, GeometricError)>,
}

/// `t[i][j]`: the fast generator's time (s) from `nodes[i]` to `nodes[j]`. The forecast wind
/// is taken at mission time `start_s` (legs are planned with the wind of their planned time;
/// the matrix, computed before the tours exist, with the wind of the mission's start).
pub fn travel_times(
    mission: &Mission,
    nodes: &[&Node],
    wind: &WindField,
    start_s: f64,
) -> TravelTimes {
    let mut matrices = travel_times_at(mission, nodes, wind, &[start_s]);
    matrices.swap_remove(0)
}

/// [`travel_times`] at each mission time of `starts` (one per forecast segment), computed in
/// one parallel pass over every entry of every matrix: a core left idle at the end of one
/// matrix (waiting for its slowest entry) starts on the next.
pub fn travel_times_at(
    mission: &Mission,
    nodes: &[&Node],
    wind: &WindField,
    starts: &[f64],
) -> Vec<TravelTimes> {
    let n = nodes.len();
    // The fail-fast test of each node as a departure and as an arrival (the same for its whole
    // row and column, in one matrix's steady wind), run on first use.
    let tests = || -> Vec<OnceLock<Option<usize>>> { (0..n).map(|_| OnceLock::new()).collect() };
    let departures: Vec<_> = starts.iter().map(|_| tests()).collect();
    let arrivals: Vec<_> = starts.iter().map(|_| tests()).collect();
    // One task per entry (rather than per row: a row of obstacle-bound legs costs many times a
    // free one, and a small matrix has few rows per thread); collected in row-major order.
    let entries: Vec<Result<f64, GeometricError>> = (0..starts.len() * n * n)
        .into_par_iter()
        .map(|k| {
            let (m, i, j) = (k / (n * n), k % (n * n) / n, k % n);
            if i == j {
                return Ok(0.0);
            }
            // Row 0 is the base (`mission_nodes`).
            let (from, to, start_s) = (nodes[i], nodes[j], starts[m]);
            let options = Options::default();
            let problem = as_written(mission, wind, from, to, start_s);
            let ends = || {
                let test = |c: &Configuration, end| trapped_end(&problem, c, end, &options);
                departures[m][i]
                    .get_or_init(|| test(&from.config, End::Departure))
                    .map(|o| (o, End::Departure))
                    .or_else(|| {
                        arrivals[m][j]
                            .get_or_init(|| test(&to.config, End::Arrival))
                            .map(|o| (o, End::Arrival))
                    })
            };
            let (from_end, to_end) = ((from, i == 0), (to, j == 0));
            entry_with_ends(mission, wind, from_end, to_end, start_s, &options, ends)
        })
        .collect();
    let mut entries = entries.into_iter();
    starts
        .iter()
        .map(|_| {
            let mut blocked = Vec::new();
            let seconds = (0..n)
                .map(|i| {
                    entries
                        .by_ref()
                        .take(n)
                        .enumerate()
                        .map(|(j, r)| match r {
                            Ok(t) => Some(t),
                            Err(e) => {
                                blocked.push((i, j, e));
                                None
                            }
                        })
                        .collect()
                })
                .collect();
            TravelTimes { seconds, blocked }
        })
        .collect()
}

/// One entry of the matrix: the fast generator's time from `from` to `to` (each with whether
/// it is the base), yaws included, in the forecast of mission time `start_s`, by the generator
/// with `options` (the matrix's: `Options::default()`).
pub fn entry(
    mission: &Mission,
    wind: &WindField,
    from: (&Node, bool),
    to: (&Node, bool),
    start_s: f64,
    options: &Options,
) -> Result<f64, GeometricError> {
    let problem = as_written(mission, wind, from.0, to.0, start_s);
    let ends = || trapped_ends(&problem, &from.0.config, &to.0.config, options);
    entry_with_ends(mission, wind, from, to, start_s, options, ends)
}

/// [`entry`] given the fail-fast test of its ends (`trapped_end` of the start as a departure,
/// or else of the target as an arrival).
fn entry_with_ends(
    mission: &Mission,
    wind: &WindField,
    (from, from_base): (&Node, bool),
    (to, to_base): (&Node, bool),
    start_s: f64,
    options: &Options,
    ends: impl FnOnce() -> Option<(usize, End)>,
) -> Result<f64, GeometricError> {
    if hover::stops(mission) {
        // Stopped at both ends (`hover::stop_leg`): the ends' configurations depend on the
        // pair in a wind below V_min, so the entry runs its own fail-fast test.
        return hover::stop_leg(
            mission,
            wind,
            &from.config,
            &to.config,
            to_base,
            start_s,
            |p| geometric::leg_time_with(p, options),
        )
        .map(|(_, s, t)| s.departure_yaw_s + t + s.arrival_yaw_s);
    }
    let may_yaw = hover::may_yaw(mission, from_base, from.dwell_s);
    let problem = as_written(mission, wind, from, to, start_s);
    let yaw_rate = hover::yaw_rate_radps(mission);
    hover::departure_with_ends(&problem, may_yaw, yaw_rate, options, ends).map(|(d, t)| d.yaw_s + t)
}

/// The leg between two nodes' configurations as written, in the mission's limits and
/// obstacles and the forecast from `start_s`.
fn as_written<'a>(
    mission: &'a Mission,
    wind: &'a WindField,
    from: &Node,
    to: &Node,
    start_s: f64,
) -> LegProblem<'a> {
    LegProblem {
        from: from.config,
        to: to.config,
        limits: &mission.limits,
        wind,
        start_s,
        obstacles: &mission.obstacles,
    }
}

/// The base followed by the mission's inspection points (or waypoints), the order of the
/// matrix's rows and columns.
pub fn mission_nodes(mission: &Mission) -> Vec<&Node> {
    let mut nodes = vec![&mission.base];
    match &mission.task {
        crate::ir::Task::Inspect(points) | crate::ir::Task::Waypoints(points) => {
            nodes.extend(points.iter())
        }
        crate::ir::Task::Track(_) => {}
    }
    nodes
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pier_matrix_is_asymmetric_and_each_entry_is_its_single_leg() {
        let m = crate::check_source(include_str!("../../missions/viaduct-pier.mission"))
            .mission
            .expect("the example checks");
        let nodes = mission_nodes(&m);
        let wind = WindField::new(&m.wind);
        let t = travel_times(&m, &nodes, &wind, 0.0);
        let n = nodes.len();
        assert_eq!(t.seconds.len(), n);
        let mut asymmetric = 0;
        for i in 0..n {
            assert_eq!(t.seconds[i].len(), n);
            assert_eq!(t.seconds[i][i], Some(0.0));
            for j in 0..n {
                match t.seconds[i][j] {
                    Some(x) if i != j => {
                        assert!(x.is_finite() && x > 0.0, "t[{i}][{j}] = {x}");
                        // Headings and wind make the directions differ by more than the
                        // generator's rounding (~1e-9 s).
                        if t.seconds[j][i].is_some_and(|y| (x - y).abs() > 1e-6) {
                            asymmetric += 1;
                        }
                    }
                    Some(_) => {}
                    None => assert!(t.blocked.iter().any(|(a, b, _)| (*a, *b) == (i, j))),
                }
            }
        }
        assert!(asymmetric >= 2, "{asymmetric} asymmetric pairs");
        assert_eq!(
            t.blocked.len(),
            t.seconds.iter().flatten().filter(|x| x.is_none()).count()
        );
        // Each entry is the single leg's between the two stops (with its yaws: a quadrotor on
        // an inspection mission stops at its points), whatever thread computed it.
        assert!(hover::stops(&m));
        let mut yawed = 0;
        for i in 0..n {
            for j in 0..n {
                if i == j {
                    continue;
                }
                let (from, to) = (&nodes[i].config, &nodes[j].config);
                let single = hover::stop_leg(&m, &wind, from, to, j == 0, 0.0, geometric::leg_time);
                yawed += single
                    .as_ref()
                    .is_ok_and(|(_, s, _)| s.departure_yaw_s > 0.0 && s.arrival_yaw_s > 0.0)
                    as usize;
                let single = single
                    .ok()
                    .map(|(_, s, t)| s.departure_yaw_s + t + s.arrival_yaw_s);
                assert!(
                    single == t.seconds[i][j],
                    "{single:?} vs {:?}",
                    t.seconds[i][j]
                );
            }
        }
        // Stopped in the wind, the vehicle faces into it: it yaws from and to the points'
        // headings, which face the pier.
        assert!(yawed >= 1, "{yawed} legs yawed at both ends");
        // P1-west faces the pier with the wind toward it: stopped, it leaves into the wind.
        assert!(t.seconds[2].iter().all(|x| x.is_some()), "P1-west's row");
    }
}

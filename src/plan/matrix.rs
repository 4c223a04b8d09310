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

/// The most entries (legs) the planner computes over the travel-time matrices of a mission,
/// every forecast segment's together: beyond, `plan::compile` refuses before any work
/// (`plan::matrix_too_large`). The matrices grow as the square of the points, each entry a
/// call of the fast generator. On the generated viaduct (`corpus::large`, a quadrotor stopping
/// at points among 20 piers and a deck) a plan costs 2.5-4 ms of CPU per leg (25 to 200
/// points), so the limit is about 10-15 minutes of CPU: 499 points in a steady forecast, 353
/// with one step (`docs/performance.md`, "Large missions").
pub const MAX_LEGS: usize = 250_000;

/// The CPU time of one leg of a plan among obstacles, s: the least of the figures behind
/// [`MAX_LEGS`], for the refusal's estimate of the work it spares.
pub const LEG_CPU_S: f64 = 2.5e-3;

/// The size of a mission's travel-time matrices, known before any is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Size {
    /// Rows (and columns): the base and the points.
    pub nodes: usize,
    /// One matrix per forecast segment for an inspection mission; one for waypoints (the
    /// plan's record); none for a track.
    pub matrices: usize,
    /// Entries off the diagonal, over every matrix: `matrices * nodes * (nodes - 1)`.
    pub legs: usize,
}

impl Size {
    /// The most points (nodes less the base) whose matrices stay within `max_legs`.
    pub fn max_points(&self, max_legs: usize) -> usize {
        let per_matrix = max_legs / self.matrices.max(1);
        // The largest n with n (n - 1) <= per_matrix, then less the base.
        let mut n = ((per_matrix as f64).sqrt() as usize).max(1) + 1;
        while n > 1 && n.saturating_mul(n - 1) > per_matrix {
            n -= 1;
        }
        n.saturating_sub(1)
    }
}

/// The matrices `plan::compile` computes for `mission` (`plan::tours`: one per forecast
/// segment of an inspection mission).
pub fn size(mission: &Mission, wind: &WindField) -> Size {
    let nodes = mission_nodes(mission).len();
    let matrices = match &mission.task {
        crate::ir::Task::Inspect(_) => 1 + wind.switching_times().count(),
        crate::ir::Task::Waypoints(_) => 1,
        crate::ir::Task::Track(_) => 0,
    };
    let legs = matrices
        .saturating_mul(nodes)
        .saturating_mul(nodes.saturating_sub(1));
    Size {
        nodes,
        matrices,
        legs,
    }
}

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
/// parallel passes over the entries of every matrix at once (a core left idle at the end of one
/// matrix, waiting for its slowest entry, starts on the next):
///
/// 1. the probes of every row (departure) and column (arrival) ([`probes_of`]), with the full
///    budget of wind solves;
/// 2. the other entries: with the full budget between a row and a column that a probe opened
///    (found an arc), else within [`FIRST_PASS_SOLVES`]. An entry whose search did not run out
///    of those (`geometric::noting_exhaustion`) is final: a larger budget runs the same search;
/// 3. those that ran out, with the full budget, unless their row or column has no arc at all
///    (no probe opened it and nothing else in it succeeded): that one keeps its reasons. A
///    departure that leaves for neither the base nor its two nearest nodes with the full
///    search, nor for any node within the small budget, is taken to have no way out.
///
/// This spares a refused mission the full search of every arc of its isolated points
/// (`docs/planning.md`, "Obstacles", with the seeds on which the matrices were the single full
/// pass's, entry by entry).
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
    // Entry k is matrix m's (i, j), row-major.
    let index = |k: usize| (k / (n * n), k % (n * n) / n, k % n);
    let at = |m: usize, i: usize, j: usize| m * n * n + i * n + j;
    // The entry and whether its search ran out of solves.
    let entry_of = |k: usize, options: &Options| -> (Result<f64, GeometricError>, bool) {
        let (m, i, j) = index(k);
        if i == j {
            return (Ok(0.0), false);
        }
        // Row 0 is the base (`mission_nodes`).
        let (from, to, start_s) = (nodes[i], nodes[j], starts[m]);
        let problem = as_written(mission, wind, from, to, start_s);
        let ends = || {
            let test = |c: &Configuration, end| trapped_end(&problem, c, end, options);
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
        geometric::noting_exhaustion(|| {
            entry_with_ends(mission, wind, from_end, to_end, start_s, options, ends)
        })
    };
    let (small, full) = (
        Options {
            max_solves: FIRST_PASS_SOLVES,
            ..Options::default()
        },
        Options::default(),
    );
    let total = starts.len() * n * n;
    // The entries of `picked` by `options(k)`, in parallel (one task per entry rather than per
    // row: a row of obstacle-bound legs costs many times a free one, and a small matrix has
    // few rows per thread), into `entries`.
    type Entry = Option<(Result<f64, GeometricError>, bool)>;
    let run =
        |entries: &mut [Entry], picked: Vec<usize>, options: &(dyn Fn(usize) -> Options + Sync)| {
            let found: Vec<_> = picked
                .par_iter()
                .map(|&k| (k, entry_of(k, &options(k))))
                .collect();
            for (k, r) in found {
                entries[k] = Some(r);
            }
        };
    let mut entries: Vec<Entry> = vec![None; total];
    let ok = |entries: &[Entry], k: usize| entries[k].as_ref().is_some_and(|e| e.0.is_ok());
    // 1: the probes of every row and column, in full.
    let probes: Vec<Vec<usize>> = (0..n).map(|i| probes_of(nodes, i)).collect();
    let mut probed: Vec<usize> = (0..starts.len())
        .flat_map(|m| {
            let probes = &probes;
            (0..n).flat_map(move |i| {
                probes[i]
                    .iter()
                    .flat_map(move |&p| [at(m, i, p), at(m, p, i)])
            })
        })
        .collect();
    probed.sort_unstable();
    probed.dedup();
    run(&mut entries, probed, &|_| full);
    let opened = |entries: &[Entry], m: usize, i: usize, row: bool| {
        probes[i]
            .iter()
            .any(|&p| ok(entries, if row { at(m, i, p) } else { at(m, p, i) }))
    };
    let open: Vec<[bool; 2]> = (0..starts.len() * n)
        .map(|mi| {
            let (m, i) = (mi / n, mi % n);
            [opened(&entries, m, i, true), opened(&entries, m, i, false)]
        })
        .collect();
    // 2: the rest, in full between a row and a column that a probe opened, else within the
    // small budget.
    let both_open = |k: usize| {
        let (m, i, j) = index(k);
        open[m * n + i][0] && open[m * n + j][1]
    };
    let rest: Vec<usize> = (0..total).filter(|&k| entries[k].is_none()).collect();
    let small_ones: Vec<usize> = rest.iter().copied().filter(|&k| !both_open(k)).collect();
    run(&mut entries, rest, &|k| {
        if both_open(k) {
            full
        } else {
            small
        }
    });
    // 3: what ran out of the small budget, in full, unless its row or column has no arc at all
    // (no probe opened it and nothing else in it succeeded).
    let shut = |entries: &[Entry], m: usize, i: usize, row: bool| {
        !open[m * n + i][if row { 0 } else { 1 }]
            && (0..n).all(|j| !ok(entries, if row { at(m, i, j) } else { at(m, j, i) }) || i == j)
    };
    let again: Vec<usize> = small_ones
        .into_iter()
        .filter(|&k| {
            let (m, i, j) = index(k);
            entries[k].as_ref().is_some_and(|e| e.1)
                && !shut(&entries, m, i, true)
                && !shut(&entries, m, j, false)
        })
        .collect();
    run(&mut entries, again, &|_| full);
    // Every entry is computed by now (pass 2 took all that pass 1 left).
    let entries: Vec<Result<f64, GeometricError>> = entries
        .into_iter()
        .map(|e| e.map_or(Err(GeometricError::NoConstruction), |(r, _)| r))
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

/// The wind solves of the entries outside the rows and columns their probes opened
/// (`geometric::Options::max_solves`). A hopeless entry spends ~360 of the full budget before
/// it fails (seed 990055), a leg in open air one; this settles the easy ones and finds the rows
/// with no arc for a few solves each. Measured (with a first version that ran this budget over
/// every entry before the probes) on the slowest refusal and two slow plans (seeds 990055,
/// 1710064, 1710147; whole process, medians of three): 150, 80, 40 and 15 solves each did
/// better than the one before, 15 by 2-8 % over 40.
const FIRST_PASS_SOLVES: u32 = 15;

/// The nodes node `i`'s row and column are probed with, in full, before the rest: the base (in
/// open air, as a rule) and the two nearest other nodes.
fn probes_of(nodes: &[&Node], i: usize) -> Vec<usize> {
    let p = nodes[i].config.position_m;
    let mut others: Vec<usize> = (1..nodes.len()).filter(|&j| j != i).collect();
    others.sort_by(|&a, &b| {
        let d = |j: usize| (nodes[j].config.position_m - p).norm();
        d(a).total_cmp(&d(b))
    });
    let base = (i != 0).then_some(0);
    base.into_iter().chain(others.into_iter().take(2)).collect()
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
    fn max_points_is_the_largest_count_within_the_limit() {
        for matrices in 1..=4 {
            for max_legs in [0, 1, 2, 11, 12, 13, 1_000, 250_000, 250_001] {
                let size = Size {
                    nodes: 10,
                    matrices,
                    legs: 0,
                };
                let points = size.max_points(max_legs);
                let legs = |p: usize| matrices * (p + 1) * p;
                assert!(legs(points) <= max_legs, "{matrices} {max_legs}: {points}");
                assert!(
                    legs(points + 1) > max_legs,
                    "{matrices} {max_legs}: {points}"
                );
            }
        }
    }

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

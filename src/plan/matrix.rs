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

/// The most legs the planner searches over the travel-time matrices of a mission, every
/// forecast segment's together: beyond, `plan::compile` refuses before any work
/// (`plan::matrix_too_large`). Each searched leg is a call of the fast generator. On the
/// generated viaduct (`corpus::large`, a quadrotor stopping at points among 20 piers and a
/// deck) a plan costs 2.5-4 ms of CPU per leg (25 to 200 points), so the limit is about 10-15
/// minutes of CPU (`docs/performance.md`, "Large missions"). Above [`NEIGHBOUR_THRESHOLD`]
/// nodes only the neighbours' arcs are searched ([`searched_legs`]), and [`MAX_POINTS`] is
/// the limit that binds.
pub const MAX_LEGS: usize = 250_000;

/// The most points (the base not counted) of a mission the planner takes, whatever the legs:
/// the matrices' entries, the chains that price the arcs not searched, the router and the plan
/// file grow as the square of the points. A 528-point survey plans in 106 s, 92 s of them
/// routing and legs, growing as about the 2.5th power of the points from 324 to 528
/// (`docs/planning.md`, "Large missions"): 1,000 points, some 8 minutes.
pub const MAX_POINTS: usize = 1_000;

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
    /// Legs searched, over every matrix, at most: `matrices * searched_legs(nodes)`.
    pub legs: usize,
}

/// The legs one matrix of `nodes` nodes searches, at most: every entry off the diagonal up to
/// [`NEIGHBOUR_THRESHOLD`] nodes, else the base's row and column and each node's arcs to and
/// from its [`NEIGHBOURS`] nearest (an arc two nodes share as neighbours counted twice, and the
/// rare arc no chain joins, searched after, not at all: `travel_times_at`).
pub fn searched_legs(nodes: usize) -> usize {
    let every = nodes.saturating_mul(nodes.saturating_sub(1));
    if nodes <= NEIGHBOUR_THRESHOLD {
        return every;
    }
    let near = nodes
        .saturating_mul(2 * NEIGHBOURS)
        .saturating_add(2 * (nodes - 1));
    near.min(every)
}

impl Size {
    /// Whether the planner takes a mission of this size: at most [`MAX_POINTS`] points and
    /// `max_legs` legs searched.
    pub fn within(&self, max_legs: usize) -> bool {
        self.nodes.saturating_sub(1) <= MAX_POINTS && self.legs <= max_legs
    }

    /// The most points (nodes less the base) a mission of these matrices may have: at most
    /// [`MAX_POINTS`], and its legs within `max_legs`.
    pub fn max_points(&self, max_legs: usize) -> usize {
        // Not monotonic at the neighbour threshold (fewer legs above it): count down.
        (0..=MAX_POINTS)
            .rev()
            .find(|&p| self.matrices.max(1).saturating_mul(searched_legs(p + 1)) <= max_legs)
            .unwrap_or(0)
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
    Size {
        nodes,
        matrices,
        legs: matrices.saturating_mul(searched_legs(nodes)),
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
    /// `(i, j)` of every arc priced by the fastest chain of searched arcs rather than searched
    /// (a large mission's non-neighbours, [`NEIGHBOUR_THRESHOLD`]), in row-major order: an
    /// estimate, which `plan::tours` searches before a tour flies it.
    pub estimated: Vec<(usize, usize)>,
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
///    search, nor for any node within the small budget, is taken to have no way out;
/// 4. above [`NEIGHBOUR_THRESHOLD`] nodes, passes 1-3 take only the arcs between neighbours
///    and those of the base ([`neighbour_arcs`]), and the others are priced by the fastest
///    chain of the arcs found ([`shortest_paths`]); an arc no chain joins is searched in full.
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
    let sparsity = Sparsity {
        above: NEIGHBOUR_THRESHOLD,
        nearest: NEIGHBOURS,
    };
    travel_times_sparse(mission, nodes, wind, starts, sparsity)
}

/// Which arcs a matrix searches: all of them up to `above` nodes (the base included), else
/// those between each node and its `nearest` nearest (both ways) and those of the base
/// ([`NEIGHBOUR_THRESHOLD`], [`NEIGHBOURS`]; the tests lower them).
#[derive(Debug, Clone, Copy)]
struct Sparsity {
    above: usize,
    nearest: usize,
}

/// [`travel_times_at`] with the arcs searched set by `sparsity`.
fn travel_times_sparse(
    mission: &Mission,
    nodes: &[&Node],
    wind: &WindField,
    starts: &[f64],
    sparsity: Sparsity,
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
    // A large mission searches only the arcs between neighbours (and those of the base); the
    // others are priced after the passes ([`shortest_paths`]).
    let searched = neighbour_arcs(nodes, sparsity);
    let searched_entry = |k: usize| {
        let (_, i, j) = index(k);
        searched.as_ref().is_none_or(|s| s[i * n + j])
    };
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
    let rest: Vec<usize> = (0..total)
        .filter(|&k| entries[k].is_none() && searched_entry(k))
        .collect();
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
    // 4 (large missions): the arcs between non-neighbours, by the fastest chain of searched
    // arcs; those no chain joins are searched, in full.
    let mut estimated = vec![false; total];
    if searched.is_some() {
        let (chained, unjoined) = shortest_paths(&mut entries, starts.len(), n);
        for k in chained {
            estimated[k] = true;
        }
        run(&mut entries, unjoined, &|_| full);
    }
    // Every entry is computed by now (pass 2 took all that pass 1 left, pass 4 the rest).
    let entries: Vec<Result<f64, GeometricError>> = entries
        .into_iter()
        .map(|e| e.map_or(Err(GeometricError::NoConstruction), |(r, _)| r))
        .collect();
    let mut entries = entries.into_iter();
    starts
        .iter()
        .enumerate()
        .map(|(m, _)| {
            let estimated = (0..n * n)
                .filter(|&ij| estimated[m * n * n + ij])
                .map(|ij| (ij / n, ij % n))
                .collect();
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
            TravelTimes {
                seconds,
                blocked,
                estimated,
            }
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

/// Above this many nodes (the base included), the matrix searches only the arcs between each
/// node and its [`NEIGHBOURS`] nearest (both ways) and those of the base: a survey makes
/// hundreds of points, and the full matrix (n^2 searches among the obstacles) then costs
/// minutes where the routing and the legs cost seconds (`docs/planning.md`, "Large
/// missions"). Below it every arc is searched, as before.
pub const NEIGHBOUR_THRESHOLD: usize = 120;

/// The nearest nodes whose arcs a large mission searches.
pub const NEIGHBOURS: usize = 16;

/// `searched[i * n + j]`: whether the arc i -> j is searched (`None`: every arc is).
fn neighbour_arcs(nodes: &[&Node], sparsity: Sparsity) -> Option<Vec<bool>> {
    let n = nodes.len();
    if n <= sparsity.above {
        return None;
    }
    let mut searched = vec![false; n * n];
    for i in 0..n {
        searched[i] = true; // the base's row
        searched[i * n] = true; // and column
        let p = nodes[i].config.position_m;
        let mut others: Vec<usize> = (1..n).filter(|&j| j != i).collect();
        others.sort_by(|&a, &b| {
            let d = |j: usize| (nodes[j].config.position_m - p).norm();
            d(a).total_cmp(&d(b))
        });
        for &j in others.iter().take(sparsity.nearest) {
            searched[i * n + j] = true;
            searched[j * n + i] = true;
        }
    }
    Some(searched)
}

/// Prices every arc that was not searched by the fastest chain of searched arcs joining its
/// ends (Dijkstra from each node over the arcs found), in each of the `matrices`. A direct leg
/// is mostly faster than a chain of legs that stops on the way (a median of 2.3 times on the
/// 300-point survey of `examples/survey_scale.rs`), but not always: a short arc that the
/// fast generator takes round a pier can be slower than the chain through a point beside it
/// (1 % of the arcs there, by up to 39 s). The router is drawn to such arcs, so `plan::tours`
/// searches every estimated arc its tours use and routes again before any leg is planned.
/// Returns the arcs so priced and those no chain joins, to be searched.
fn shortest_paths(
    entries: &mut [Option<(Result<f64, GeometricError>, bool)>],
    matrices: usize,
    n: usize,
) -> (Vec<usize>, Vec<usize>) {
    use std::cmp::Reverse;
    use std::collections::BinaryHeap;
    let (mut chained, mut unjoined) = (Vec::new(), Vec::new());
    for m in 0..matrices {
        let at = |i: usize, j: usize| m * n * n + i * n + j;
        let arcs: Vec<Vec<(usize, f64)>> = (0..n)
            .map(|i| {
                (0..n)
                    .filter(|&j| j != i)
                    .filter_map(|j| match &entries[at(i, j)] {
                        Some((Ok(t), _)) => Some((j, *t)),
                        _ => None,
                    })
                    .collect()
            })
            .collect();
        for i in 0..n {
            // Times are non-negative: ordered by their bits.
            let mut best = vec![f64::INFINITY; n];
            let mut heap = BinaryHeap::new();
            best[i] = 0.0;
            heap.push(Reverse((0.0f64.to_bits(), i)));
            while let Some(Reverse((bits, u))) = heap.pop() {
                let d = f64::from_bits(bits);
                if d > best[u] {
                    continue;
                }
                for &(v, t) in &arcs[u] {
                    let dv = d + t;
                    if dv < best[v] {
                        best[v] = dv;
                        heap.push(Reverse((dv.to_bits(), v)));
                    }
                }
            }
            for (j, &d) in best.iter().enumerate() {
                let k = at(i, j);
                if entries[k].is_none() {
                    if d.is_finite() {
                        entries[k] = Some((Ok(d), false));
                        chained.push(k);
                    } else {
                        unjoined.push(k);
                    }
                }
            }
        }
    }
    (chained, unjoined)
}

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

    /// Twelve stops in two rows of six, 12 m apart, beside a wall, in a steady wind.
    const ROWS: &str = "mission \"rows\" {
  vehicle \"quad\" quadrotor {
    mass 2.4 kg; inertia (0.03, 0.03, 0.05) kg*m^2; arm 0.3 m; thrust 0 N .. 50 N
    endurance 20 min; reserve 120 s; turnaround 4 min
  }
  limits {
    speed 0.2 m/s .. 5.5 m/s; path_angle -30 deg .. 30 deg; climb_rate -15 deg/s .. 15 deg/s
    turn_rate -25 deg/s .. 25 deg/s; accel -1.5 m/s^2 .. 1.5 m/s^2
  }
  wind { steady (1.2, 1.6, 0) m/s from 0 s }
  obstacles { clearance 2 m; box \"wall\" (-5, 4, 0) m .. (70, 6, 15) m }
  base \"home\" at (-20, -20, 0) m heading 90 deg speed 0.2 m/s
  inspect \"a0\" at (0, 0, 5) m heading 90 deg speed 0.5 m/s
  inspect \"a1\" at (12, 0, 5) m heading 90 deg speed 0.5 m/s
  inspect \"a2\" at (24, 0, 5) m heading 90 deg speed 0.5 m/s
  inspect \"a3\" at (36, 0, 5) m heading 90 deg speed 0.5 m/s
  inspect \"a4\" at (48, 0, 5) m heading 90 deg speed 0.5 m/s
  inspect \"a5\" at (60, 0, 5) m heading 90 deg speed 0.5 m/s
  inspect \"b0\" at (0, -12, 9) m heading 0 deg speed 0.5 m/s
  inspect \"b1\" at (12, -12, 9) m heading 0 deg speed 0.5 m/s
  inspect \"b2\" at (24, -12, 9) m heading 0 deg speed 0.5 m/s
  inspect \"b3\" at (36, -12, 9) m heading 0 deg speed 0.5 m/s
  inspect \"b4\" at (48, -12, 9) m heading 0 deg speed 0.5 m/s
  inspect \"b5\" at (60, -12, 9) m heading 0 deg speed 0.5 m/s
}
";

    #[test]
    fn a_neighbour_matrix_searches_the_near_arcs_and_prices_the_others_by_their_chains() {
        let outcome = crate::check_source(ROWS);
        assert!(!outcome.has_errors(), "{:?}", outcome.problems);
        let m = outcome.mission.expect("the mission checks");
        let nodes = mission_nodes(&m);
        let n = nodes.len();
        assert_eq!(n, 13);
        let wind = WindField::new(&m.wind);
        let every = Sparsity {
            above: usize::MAX,
            nearest: 0,
        };
        // Two nearest: the probes' arcs (the base and the two nearest) are the searched ones.
        let near = Sparsity {
            above: 0,
            nearest: 2,
        };
        assert!(neighbour_arcs(&nodes, every).is_none());
        let searched = neighbour_arcs(&nodes, near).expect("above the threshold");
        let full = travel_times_sparse(&m, &nodes, &wind, &[0.0], every).swap_remove(0);
        let sparse = travel_times_sparse(&m, &nodes, &wind, &[0.0], near).swap_remove(0);
        assert!(full.blocked.is_empty(), "{:?}", full.blocked);
        assert!(sparse.blocked.is_empty(), "{:?}", sparse.blocked);
        let t = |times: &TravelTimes, i: usize, j: usize| {
            let x = times.seconds[i][j].expect("every arc has a time");
            assert!(x.is_finite() && x >= 0.0, "t[{i}][{j}] = {x}");
            x
        };
        // The fastest chains of the searched arcs (Floyd-Warshall, independent of the
        // matrix's Dijkstra).
        let mut chain = vec![vec![f64::INFINITY; n]; n];
        for i in 0..n {
            for j in 0..n {
                if i == j {
                    chain[i][j] = 0.0;
                } else if searched[i * n + j] {
                    chain[i][j] = t(&sparse, i, j);
                }
            }
        }
        for k in 0..n {
            for i in 0..n {
                for j in 0..n {
                    chain[i][j] = chain[i][j].min(chain[i][k] + chain[k][j]);
                }
            }
        }
        let mut unsearched = 0;
        for i in 0..n {
            for j in (0..n).filter(|&j| j != i) {
                let (direct, priced) = (t(&full, i, j), t(&sparse, i, j));
                if searched[i * n + j] {
                    // The same search as in the full matrix.
                    assert_eq!(
                        priced.to_bits(),
                        direct.to_bits(),
                        "searched arc {i} -> {j}: {priced} s, {direct} s in the full matrix"
                    );
                } else {
                    unsearched += 1;
                    assert!(
                        (priced - chain[i][j]).abs() <= 1e-9 * chain[i][j],
                        "{i} -> {j}: {priced} s, its fastest chain {} s",
                        chain[i][j]
                    );
                    // A chain stops on the way: never faster than the direct leg here.
                    assert!(
                        priced >= direct,
                        "{i} -> {j}: chain {priced} s, direct {direct} s"
                    );
                }
            }
        }
        // Each point has at most 2 neighbours of its own, and the base's row and column are
        // searched: most of the 12 * 11 arcs between points are priced by chains.
        assert!(
            unsearched >= 12 * 11 / 2,
            "{unsearched} arcs priced by chains"
        );
    }

    #[test]
    fn max_points_is_the_largest_count_within_the_limits() {
        // Every entry up to the threshold, then the neighbours' and the base's (2 n 16 +
        // 2 (n - 1)): exact counts, so exact comparisons.
        assert_eq!(searched_legs(1), 0);
        assert_eq!(searched_legs(NEIGHBOUR_THRESHOLD), 120 * 119);
        assert_eq!(searched_legs(NEIGHBOUR_THRESHOLD + 1), 121 * 32 + 240);
        assert_eq!(searched_legs(5_001), 5_001 * 32 + 10_000);
        for matrices in 1..=4 {
            for max_legs in [0, 1, 2, 11, 12, 13, 1_000, 20_000, 250_000, 250_001] {
                let size = Size {
                    nodes: 10,
                    matrices,
                    legs: 0,
                };
                let points = size.max_points(max_legs);
                let legs = |p: usize| matrices * searched_legs(p + 1);
                assert!(points <= MAX_POINTS);
                assert!(legs(points) <= max_legs, "{matrices} {max_legs}: {points}");
                // No count above it, up to the points' limit, is within the legs'.
                assert!(
                    (points + 1..=MAX_POINTS).all(|p| legs(p) > max_legs),
                    "{matrices} {max_legs}: {points}"
                );
            }
        }
        // A steady forecast's limit is the points', not the legs'.
        let steady = Size {
            nodes: 10,
            matrices: 1,
            legs: 0,
        };
        assert_eq!(steady.max_points(MAX_LEGS), MAX_POINTS);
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

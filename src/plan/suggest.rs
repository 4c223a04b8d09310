//! The changes a planning diagnostic suggests, found by trying them: a diagnostic's help must
//! name a change that makes the mission plan, so the planner makes it and checks it first.
//!
//! An isolated point (no trajectory leaves or reaches it in the forecast wind, typically a
//! point mass facing a surface a metre or two outside the clearance, the wind toward it) is
//! fixed by the smallest change that gives it a way out and a way in, to and from its nearest
//! nodes, by the travel-time matrix's own legs (`matrix::entry`):
//! 1. another heading (a vehicle that cannot stop flies through the point in that direction),
//!    every 15 degrees, nearest first, at the point's speed, then (when the steady forecast is
//!    stronger than that) at the wind's speed plus 1 m/s, then at the slowest speed;
//! 2. failing that, the point moved straight out from its nearest obstacle by 1, 2, 4 or 8 m.
//!
//! A vehicle that stops at its points (`hover::stops`) looks along the heading but does not
//! fly it: only the move is tried. Candidates that the fail-fast test proves trapped (`reach`)
//! are skipped without planning a leg.
//!
//! A waypoint mission's leg that no method plans is helped the same way ([`leg`]): the other
//! method when it plans the leg, else a change of the target or start waypoint.

use super::compile::{PlanNode, MAX_REFINEMENTS};
use super::geometric::route::trapped_ends;
use super::geometric::Options;
use super::{collocation, geometric, matrix};
use super::{hover, LegProblem};
use crate::ir::{Configuration, Mission, Node, TrajectoryMethod};
use crate::wind::WindField;
use nalgebra::{Vector2, Vector3};
use rayon::prelude::*;

/// A change to one point of the mission.
#[derive(Debug, Clone, PartialEq)]
pub struct Fix {
    pub point: String,
    pub change: Change,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Change {
    /// Write the point with this heading (and speed).
    Heading { heading_rad: f64, speed_mps: f64 },
    /// Move the point here.
    Position { position_m: Vector3<f64> },
}

impl std::fmt::Display for Fix {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.change {
            Change::Heading {
                heading_rad,
                speed_mps,
            } => write!(
                f,
                "write `{}` with `heading {} deg speed {} m/s`",
                self.point,
                round(heading_rad.to_degrees().rem_euclid(360.0), 0),
                round(speed_mps, 2)
            ),
            Change::Position { position_m: p } => write!(
                f,
                "move `{}` to `at ({}, {}, {}) m`",
                self.point,
                round(p.x, 2),
                round(p.y, 2),
                round(p.z, 2)
            ),
        }
    }
}

/// `x` to `decimals` decimals, without trailing zeros.
fn round(x: f64, decimals: usize) -> String {
    let s = format!("{x:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

impl Fix {
    /// The point as the fix writes it (the rounding of the help's text applied, so that what
    /// the help says is what was checked).
    pub fn apply(&self, node: &mut Node) {
        match self.change {
            Change::Heading {
                heading_rad,
                speed_mps,
            } => {
                node.config.heading_rad =
                    crate::ir::normalise_heading(heading_rad.to_degrees().round().to_radians());
                node.config.speed_mps = (speed_mps * 100.0).round() / 100.0;
            }
            Change::Position { position_m } => {
                node.config.position_m = position_m.map(|x| (x * 100.0).round() / 100.0);
            }
        }
    }
}

/// Nodes a candidate is tried against: the nearest others and the base.
const NEIGHBOURS: usize = 2;

/// Candidates planned (those the fail-fast test does not reject), at most.
const PLANNED: usize = 8;

/// The wind solves a candidate's leg may spend (`geometric::Options::max_solves`): 400, the
/// p99 of the travel-time matrix's legs among obstacles that succeed (corpus seeds 970000-970199:
/// median 203, p99 404 of those above 150), so that a candidate that does not work costs
/// 40 % of a matrix entry that fails. A leg found within it is found by the matrix's larger
/// budget, so a fix found is one that plans.
const CANDIDATE_SOLVES: u32 = 400;

/// The smallest change that gives `nodes[i]` (not the base) a trajectory out to and one in
/// from its nearest nodes, in every segment of the forecast (the point may be flown at any
/// time); `None` when no candidate does (module doc).
pub fn isolated(mission: &Mission, nodes: &[&Node], i: usize, wind: &WindField) -> Option<Fix> {
    let starts: Vec<f64> = std::iter::once(0.0).chain(wind.switching_times()).collect();
    let node = nodes[i];
    let limits = &mission.limits;
    let near = neighbours(nodes, i);
    let options = Options {
        max_solves: CANDIDATE_SOLVES,
        ..Options::default()
    };
    let trapped = |c: &Configuration, start_s: f64| {
        let p = LegProblem {
            from: *c,
            to: *c,
            limits,
            wind,
            start_s,
            obstacles: &mission.obstacles,
        };
        trapped_ends(&p, c, c, &options).is_some()
    };
    let works = |candidate: &Node, planned: &mut usize| {
        let stops = hover::stops(mission);
        if starts
            .iter()
            .any(|&t| !stops && trapped(&candidate.config, t))
            || *planned >= PLANNED
        {
            return false;
        }
        *planned += 1;
        let entry = |a: (&Node, bool), b: (&Node, bool), t: f64| {
            matrix::entry(mission, wind, a, b, t, &options).is_ok()
        };
        // Every (forecast, neighbour) pair at once, in parallel: a way out in every forecast,
        // then a way in.
        let ways = |out: bool| {
            starts.par_iter().all(|&t| {
                near.par_iter().any(|&j| {
                    let (c, n) = ((candidate, i == 0), (nodes[j], j == 0));
                    if out {
                        entry(c, n, t)
                    } else {
                        entry(n, c, t)
                    }
                })
            })
        };
        ways(true) && ways(false)
    };
    first_working(mission, node, wind, works)
}

/// The first candidate change of `node` (module doc: the headings, nearest first, at its
/// speed then at `V_min`, unless the vehicle stops there; then the moves out from its nearest
/// obstacle) that `works` accepts, the planned ones counted in its second argument (reset for
/// the moves).
fn first_working(
    mission: &Mission,
    node: &Node,
    wind: &WindField,
    works: impl Fn(&Node, &mut usize) -> bool,
) -> Option<Fix> {
    let limits = &mission.limits;
    // A speed that makes way against the strongest steady forecast (the wind the generator
    // plans in): slower, every heading drifts downwind, e.g. toward the pier a point faces
    // under a deck in a tailwind.
    let strongest = std::iter::once(0.0)
        .chain(wind.switching_times())
        .map(|t| {
            let w = wind.steady_at(t);
            if mission.limits.vertical.is_some() {
                w.norm()
            } else {
                w.xy().norm()
            }
        })
        .fold(0.0, f64::max);
    let against = (strongest + 1.0).clamp(limits.speed_mps.min, limits.speed_mps.max);
    let fixed = |change: Change| {
        let fix = Fix {
            point: node.name.clone(),
            change,
        };
        let mut candidate = node.clone();
        fix.apply(&mut candidate);
        (fix, candidate)
    };
    let mut planned = 0;
    if !hover::stops(mission) {
        // The point's speed, then (when the wind is stronger than it) one that makes way
        // against the wind, then `V_min`; each once.
        let mut speeds = vec![node.config.speed_mps];
        if against > node.config.speed_mps + 0.1 && strongest >= node.config.speed_mps {
            speeds.push(against);
        }
        speeds.push(limits.speed_mps.min);
        for (k, speed_mps) in speeds.iter().enumerate() {
            if speeds[..k].iter().any(|s| (s - speed_mps).abs() < 1e-9) {
                continue;
            }
            for step in 1..=12 {
                for sign in [1.0, -1.0] {
                    if step == 12 && sign < 0.0 {
                        continue;
                    }
                    let heading_rad =
                        node.config.heading_rad + sign * (15.0 * step as f64).to_radians();
                    let (fix, candidate) = fixed(Change::Heading {
                        heading_rad,
                        speed_mps: *speed_mps,
                    });
                    if works(&candidate, &mut planned) {
                        return Some(fix);
                    }
                }
            }
        }
    }
    // Straight out from the nearest obstacle (the horizontal gradient of its distance).
    let p = node.config.position_m;
    let nearest = mission
        .obstacles
        .items
        .iter()
        .min_by(|a, b| a.shape.distance(&p).total_cmp(&b.shape.distance(&p)))?;
    let h = 0.01;
    let d = |q: Vector3<f64>| nearest.shape.distance(&q);
    let grad = Vector2::new(
        d(p + Vector3::new(h, 0.0, 0.0)) - d(p - Vector3::new(h, 0.0, 0.0)),
        d(p + Vector3::new(0.0, h, 0.0)) - d(p - Vector3::new(0.0, h, 0.0)),
    );
    if grad.norm() < 1e-9 {
        return None;
    }
    let away = grad.normalize();
    let clear = |q: &Vector3<f64>| {
        mission
            .obstacles
            .items
            .iter()
            .all(|o| o.shape.distance(q) >= mission.obstacles.clearance_m + 0.5)
    };
    let mut planned = 0;
    for metres in [1.0, 2.0, 4.0, 8.0] {
        let q = p + Vector3::new(away.x, away.y, 0.0) * metres;
        if !clear(&q) {
            continue;
        }
        let (fix, candidate) = fixed(Change::Position { position_m: q });
        if works(&candidate, &mut planned) {
            return Some(fix);
        }
    }
    None
}

/// The help of a waypoint mission's leg `nodes[k]` -> `nodes[k + 1]` (starting at mission time
/// `start_s`) that no method plans: the other method when it plans the leg (`trajectory
/// optimal`, whose collocation handles obstacles by constraints), else a change of the target
/// waypoint, then of the start one, with which the leg and its neighbours in the order have a
/// fast trajectory; `None` when nothing is found.
pub fn leg(
    mission: &Mission,
    nodes: &[PlanNode],
    wind: &WindField,
    k: usize,
    start_s: f64,
) -> Option<String> {
    let config = |i: usize| nodes[i].config;
    let problem = |a: Configuration, b: Configuration| LegProblem {
        from: a,
        to: b,
        limits: &mission.limits,
        wind,
        start_s,
        obstacles: &mission.obstacles,
    };
    if mission.planner.trajectory == TrajectoryMethod::Fast {
        let options = collocation::Options::for_mission(mission);
        let p = problem(config(k), config(k + 1));
        if collocation::solve_refined(&p, &options, None, MAX_REFINEMENTS).is_ok() {
            return Some(
                "plan the mission with `planner { trajectory optimal }`: direct collocation \
                 finds a trajectory for this leg"
                    .to_string(),
            );
        }
    }
    let flies = |a: Configuration, b: Configuration| geometric::leg_time(&problem(a, b)).is_ok();
    let as_node = |i: usize| Node {
        name: nodes[i].name.clone(),
        config: nodes[i].config,
        dwell_s: nodes[i].dwell_s,
        span: Default::default(),
        spans: Default::default(),
    };
    // The target waypoint changed: this leg and the next one fly.
    let target = first_working(mission, &as_node(k + 1), wind, |c, planned| {
        *planned += 1;
        *planned <= PLANNED
            && flies(config(k), c.config)
            && (k + 2 >= nodes.len() || flies(c.config, config(k + 2)))
    });
    // Else the start one (not the base): the leg before it and this one fly.
    let fix = target.or_else(|| {
        (k > 0).then_some(())?;
        first_working(mission, &as_node(k), wind, |c, planned| {
            *planned += 1;
            *planned <= PLANNED && flies(config(k - 1), c.config) && flies(c.config, config(k + 1))
        })
    })?;
    Some(format!(
        "{fix}: with it, this leg and the ones next to it fly"
    ))
}

/// The nearest nodes to `nodes[i]` and the base.
fn neighbours(nodes: &[&Node], i: usize) -> Vec<usize> {
    let node = nodes[i];
    let mut near: Vec<usize> = (0..nodes.len()).filter(|&j| j != i).collect();
    let distance = |j: usize| (nodes[j].config.position_m - node.config.position_m).norm();
    near.sort_by(|&a, &b| distance(a).total_cmp(&distance(b)));
    near.truncate(NEIGHBOURS);
    if !near.contains(&0) && i != 0 {
        near.push(0);
    }
    near
}

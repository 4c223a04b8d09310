//! Escape maneuvers: the last layer of the generator among obstacles. A start that faces an
//! obstacle a metre or two outside its clearance, with the wind toward it, may be left only by
//! a sharp, exactly timed maneuver that none of Algorithm 3.1's constructions is (they turn at
//! the largest rate with one ramp of the speed). Here bang-bang maneuvers are tried directly: a
//! turn at the largest rate either way through 45-225 degrees, with the speed ramped down, up,
//! or down then up (or up then down) at the acceleration limits, then a straight at full
//! acceleration; every one within the speed limits by construction (a ramp stops at its
//! bound). The clear ones (`clearance`) are tried in the order of how far from the obstacles
//! they end, and the leg goes on from the first whose end the other layers (`corridor::direct`)
//! can join to the target. A target that can only be reached by such a maneuver is the same in
//! reversed time: the maneuver is built backward from the target.
//!
//! Level flight only (the maneuver holds the altitude; the rest of the leg climbs): ends with a
//! non-zero path angle are left to the other layers.

use super::corridor;
use super::envelope::Envelope;
use super::families::Effort;
use super::path::{propagate, Path2, Piece};
use super::timeline::Leg;
use super::vertical::Profile;
use super::{clearance, wind, Options};
use crate::ir::Configuration;
use crate::plan::LegProblem;
use nalgebra::Vector3;
use std::f64::consts::PI;

/// Turn angles of the maneuvers, in quarter turns of pi.
const TURNS: [f64; 5] = [0.25, 0.5, 0.75, 1.0, 1.25];

/// Straight stretches after the turn, s.
const STRAIGHTS: [f64; 2] = [0.5, 2.0];

/// Clear maneuvers whose ends are tried, at most.
const TRIED: usize = 8;

/// The ramps of the speed during the turn: the acceleration of its first and second halves.
fn ramps(env: &Envelope) -> [(f64, f64); 5] {
    let (down, up) = (env.accel_down_mps2, env.accel_up_mps2);
    [(down, down), (up, up), (down, up), (up, down), (0.0, 0.0)]
}

/// The pieces of one maneuver, in flight order, from speed `v0` (forward) or ending at speed
/// `v0` (`backward`: the ramps are applied from the end), each ramp stopped at its speed bound.
fn pieces(
    env: &Envelope,
    v0: f64,
    turn: (f64, f64),
    ramp: (f64, f64),
    straight_s: f64,
    backward: bool,
) -> Vec<Piece> {
    let (rate, duration) = turn;
    // (duration, turn rate, acceleration) in flight order.
    let mut wanted = vec![
        (0.5 * duration, rate, ramp.0),
        (0.5 * duration, rate, ramp.1),
        (straight_s, 0.0, env.accel_up_mps2),
    ];
    if backward {
        wanted.reverse();
    }
    let mut v = v0;
    let mut out = Vec::new();
    for (t, w, a) in wanted {
        // Forward, the speed goes from v to v + a t; backward, from v back to v - a t.
        let signed = if backward { -a } else { a };
        let bound = if signed > 0.0 {
            env.speed_max_mps
        } else {
            env.speed_min_mps
        };
        let ramp_s = if signed == 0.0 {
            t
        } else {
            ((bound - v) / signed).clamp(0.0, t)
        };
        // The ramp next to where the speed is known (the piece's start forward, its end
        // backward), then the rest at the bound: in processing order either way.
        out.push(Piece::new(ramp_s, w, a));
        out.push(Piece::new(t - ramp_s, w, 0.0));
        v += signed * ramp_s;
    }
    if backward {
        out.reverse();
    }
    out.retain(|p| p.duration_s > 0.0);
    out
}

/// The maneuver's leg from its (air-frame) start state, level at altitude `z_m`.
fn leg(start: [f64; 4], pieces: &[Piece], z_m: f64, wind_mps: Vector3<f64>) -> Option<Leg> {
    let mut path = Path2::new(start);
    let mut length = 0.0;
    let mut v = start[3];
    for p in pieces {
        if !path.push(*p) {
            return None;
        }
        length += p.length_m(v);
        v += p.accel_mps2 * p.duration_s;
    }
    Some(Leg::new(path, Profile::flat(length), z_m, wind_mps))
}

/// Every maneuver leaving `c` (or, `arrival`, reaching it), in the problem's steady wind.
fn maneuvers(problem: &LegProblem, env: &Envelope, c: &Configuration, arrival: bool) -> Vec<Leg> {
    let w = wind::steady_wind(problem);
    let mut out = Vec::new();
    for rate in [env.turn_left_radps, env.turn_right_radps] {
        for quarter in TURNS {
            let turn = (rate, quarter * PI / rate.abs());
            for ramp in ramps(env) {
                for straight_s in STRAIGHTS {
                    let pieces = pieces(env, c.speed_mps, turn, ramp, straight_s, arrival);
                    let start = if arrival {
                        // The air-frame end is the target less the drift over the maneuver;
                        // back through the pieces to the start (ground = air at t = 0).
                        let total: f64 = pieces.iter().map(|p| p.duration_s).sum();
                        let end = c.position_m - w * total;
                        pieces
                            .iter()
                            .rev()
                            .fold([end.x, end.y, c.heading_rad, c.speed_mps], |q, p| {
                                propagate(&q, p, -p.duration_s)
                            })
                    } else {
                        [c.position_m.x, c.position_m.y, c.heading_rad, c.speed_mps]
                    };
                    if let Some(leg) = leg(start, &pieces, c.position_m.z, w) {
                        out.push(leg);
                    }
                }
            }
        }
    }
    out
}

/// The start configuration of a leg (ground frame; the air frame's at t = 0).
fn start_of(leg: &Leg, z_m: f64) -> Option<Configuration> {
    let mut first = None;
    leg.for_each_cell(|cell, _| {
        first = Some(cell.start);
        false
    });
    first.map(|q| Configuration {
        position_m: Vector3::new(q[0], q[1], z_m),
        path_angle_rad: 0.0,
        heading_rad: crate::ir::normalise_heading(q[2]),
        speed_mps: q[3],
    })
}

/// The leg out of (or, failing that, into) an end that only a maneuver clears (module doc).
pub(crate) fn escape(problem: &LegProblem, options: &Options, effort: &Effort) -> Option<Vec<Leg>> {
    let env = Envelope::from_limits(problem.limits).ok()?;
    let (from, to) = (problem.from, problem.to);
    let slack = |c: &Configuration| {
        problem
            .obstacles
            .items
            .iter()
            .map(|o| o.shape.distance(&c.position_m))
            .fold(f64::INFINITY, f64::min)
    };
    for arrival in [false, true] {
        let end = if arrival { to } else { from };
        if end.path_angle_rad != 0.0 {
            continue;
        }
        let mut clear: Vec<(f64, Leg, Configuration)> = maneuvers(problem, &env, &end, arrival)
            .into_iter()
            .filter(|leg| clearance::first_violation(problem, leg, options).is_none())
            .filter_map(|leg| {
                let joint = if arrival {
                    start_of(&leg, end.position_m.z)?
                } else {
                    leg.end()
                };
                Some((slack(&joint), leg, joint))
            })
            .collect();
        clear.sort_by(|a, b| b.0.total_cmp(&a.0));
        for (_, maneuver, joint) in clear.into_iter().take(TRIED) {
            let rest = if arrival {
                LegProblem {
                    to: joint,
                    ..*problem
                }
            } else {
                LegProblem {
                    from: joint,
                    ..*problem
                }
            };
            if let Some(legs) = corridor::direct(&rest, options, effort) {
                return Some(if arrival {
                    legs.into_iter().chain([maneuver]).collect()
                } else {
                    std::iter::once(maneuver).chain(legs).collect()
                });
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir::Interval;

    fn env() -> Envelope {
        Envelope {
            speed_min_mps: 0.2,
            speed_max_mps: 4.0,
            accel_up_mps2: 1.0,
            accel_down_mps2: -1.5,
            turn_left_radps: 0.5,
            turn_right_radps: -0.6,
        }
    }

    #[test]
    fn maneuvers_keep_the_speed_limits_and_reach_their_ends() {
        let env = env();
        let limits = Interval { min: 0.2, max: 4.0 };
        for v0 in [0.2, 1.0, 3.9] {
            for backward in [false, true] {
                for ramp in ramps(&env) {
                    let p = pieces(&env, v0, (0.5, 4.0), ramp, 2.0, backward);
                    // Walk the speeds in flight order: forward from v0, or backward to v0.
                    let total_a: f64 = p.iter().map(|q| q.accel_mps2 * q.duration_s).sum();
                    let mut v = if backward { v0 - total_a } else { v0 };
                    assert!(limits.contains(v), "{v}");
                    for q in &p {
                        v += q.accel_mps2 * q.duration_s;
                        assert!(limits.contains(v), "{v} after {q:?}");
                    }
                    // 4 s of turn and 2 s of straight, however the ramps were cut.
                    let t: f64 = p.iter().map(|q| q.duration_s).sum();
                    assert!((t - 6.0).abs() < 1e-12, "{t}");
                    if backward {
                        assert!((v - v0).abs() < 1e-12);
                    }
                }
            }
        }
    }
}

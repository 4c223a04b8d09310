//! What an airship can fly against what its limits ask (issue 19): its lift carries its
//! heaviness only above some airspeed, and its bank turns that lift into a turn rate that falls
//! as the speed grows (`model::airship::envelope`). A mission that asks more gets
//! `mission::limits_beyond_vehicle` (a warning, with the numbers) and limits it can fly, found
//! on the reference model (a share of each actuator range, the rest left to the tracking law).
//! In order, each step on the demand cut so far:
//! 1. the top speed is cut to the fastest straight flight that can still climb at the asked
//!    path angle and accelerate and brake at the asked rate (thrust for the rest); when no
//!    speed leaves thrust for that path angle, the fastest that accelerates and brakes level,
//!    else the fastest level flight;
//! 2. `accel` to half of what the thrust gives at the top speed;
//! 3. `path_angle` to [`PATH_ANGLE_SHARE`] of what trims at the top speed;
//! 4. `climb_rate` to [`CLIMB_SHARE`] of what trims at the top speed, then `turn_rate` to what
//!    trims there with the climb rate, acceleration and path angle at their bounds (the slowest
//!    turn of the speed range: it falls as 1/V);
//! 5. the lowest speed is raised to the slowest speed from which every faster one trims the
//!    whole demand (below it the attack range has no lift left for a turn or a pull-up).
//!
//! The configurations of the base and the points are then flown within the new speed range
//! (`rules`).

use super::super::error::CheckError;
use super::super::items::LimitSpans;
use super::super::values::{fmt_num, Reader};
use super::{cut, floor_to, nearest};
use crate::ir::{self, Interval, Limits};
use crate::model::airship::envelope::{self, Demand, REFERENCE_SHARE};
use crate::model::airship::Airship;

/// Of the climb rate the top speed trims, what the limits keep: a push-over takes normal force
/// from the turn, and the planner needs turns more than quick changes of path angle.
const CLIMB_SHARE: f64 = 0.3;

/// Of the path angle the top speed trims, what the limits keep: at the bound the thrust has
/// nothing left to pull up or push over with, and the climb rate would be cut to nothing.
const PATH_ANGLE_SHARE: f64 = 0.5;

/// Speed grid of the search, m/s (the limits are printed to 0.1 m/s).
const SPEED_STEP_MPS: f64 = 0.1;

/// Limits an airship can fly: `limits` itself, or cut (with the warning pushed to `r`).
/// `cruise_mps` is the speed it is ballasted for (`envelope::cruise_speed_mps`: the operating
/// point's, else the top speed asked).
pub fn airship_limits(
    r: &mut Reader<'_>,
    name: &str,
    a: &ir::Airship,
    limits: &mut Limits,
    spans: &LimitSpans,
    operating_speed_mps: Option<f64>,
) {
    let bound = |i: &Interval| i.max.max(-i.min);
    let asked_speed = limits.speed_mps;
    let asked = Demand {
        path_angle_rad: limits.vertical.map_or(0.0, |v| bound(&v.path_angle_rad)),
        climb_rate_radps: limits.vertical.map_or(0.0, |v| bound(&v.climb_rate_radps)),
        turn_rate_radps: bound(&limits.turn_rate_radps),
        accel_mps2: bound(&limits.accel_mps2),
    };
    let level = Demand {
        path_angle_rad: 0.0,
        climb_rate_radps: 0.0,
        turn_rate_radps: 0.0,
        accel_mps2: 0.0,
    };
    // Straight flight at the asked path angles with the asked acceleration either way: what
    // the top speed must leave thrust for.
    let speeding = Demand {
        accel_mps2: asked.accel_mps2,
        path_angle_rad: asked.path_angle_rad,
        ..level
    };
    // Straight flight that only accelerates and brakes, then level flight: when no speed of
    // the range leaves thrust for the asked path angle (the thesis's 45 deg), the top speed is
    // the fastest that flies the next of these, and step 3 cuts the path angle there.
    let braking = Demand {
        path_angle_rad: 0.0,
        ..speeding
    };
    let demands = [speeding, braking, level];
    // The fastest speed of the asked range where `model_at(v)` flies the first of `demands`
    // that flies at some speed of it.
    let fastest = |model_at: &dyn Fn(f64) -> Airship| {
        demands.iter().find_map(|d| {
            let mut v = asked_speed.max;
            loop {
                if d.flyable_at(&model_at(v), v) {
                    return Some(v);
                }
                if v <= asked_speed.min {
                    return None;
                }
                v = floor_to(v - SPEED_STEP_MPS, 1).max(asked_speed.min);
            }
        })
    };
    // With no operating point the airship is ballasted for its top speed; when it cannot
    // accelerate there (its drag near the thrust), for the fastest speed where it can.
    let cruise = operating_speed_mps
        .or_else(|| fastest(&|v| envelope::reference_model(a, v)))
        .unwrap_or(asked_speed.max);
    let model = envelope::reference_model(a, cruise);
    // 1. The top speed.
    let Some(top) = fastest(&|_| model) else {
        nothing_trims(r, name, a, spans, cruise, asked_speed);
        return;
    };
    // 2-4. The rates, each on what is already cut.
    let at_top = |d: Demand| d.flyable_at(&model, top);
    let capped = |asked: f64, found: Option<f64>, share: f64, digits: i32, deg: bool| {
        let found = found.unwrap_or(0.0) * share;
        let found = if deg {
            floor_to(found.to_degrees(), digits).to_radians()
        } else {
            floor_to(found, digits)
        };
        asked.min(found)
    };
    let mut d = level;
    let accel = envelope::largest(|x| at_top(Demand { accel_mps2: x, ..d }), 10.0, 1e-4);
    d.accel_mps2 = capped(asked.accel_mps2, accel, 0.5, 2, false);
    let gamma = envelope::largest(
        |x| {
            at_top(Demand {
                path_angle_rad: x,
                ..d
            })
        },
        (asked.path_angle_rad / PATH_ANGLE_SHARE).min(80f64.to_radians()),
        1e-5,
    );
    d.path_angle_rad = capped(asked.path_angle_rad, gamma, PATH_ANGLE_SHARE, 1, true);
    let climb = envelope::largest(
        |x| {
            at_top(Demand {
                climb_rate_radps: x,
                ..d
            })
        },
        asked.climb_rate_radps / CLIMB_SHARE,
        1e-6,
    );
    d.climb_rate_radps = capped(asked.climb_rate_radps, climb, CLIMB_SHARE, 2, true);
    let turn = envelope::largest(
        |x| {
            at_top(Demand {
                turn_rate_radps: x,
                ..d
            })
        },
        asked.turn_rate_radps,
        1e-6,
    );
    d.turn_rate_radps = capped(asked.turn_rate_radps, turn, 1.0, 2, true);
    // 5. The lowest speed: down from the top while the whole demand trims.
    let mut low = top;
    while low > asked_speed.min {
        let next = (low - SPEED_STEP_MPS).max(asked_speed.min);
        if !d.flyable_at(&model, next) {
            break;
        }
        low = next;
    }
    let low = low.max(asked_speed.min);
    let cut_speed = low > asked_speed.min || top < asked_speed.max;
    let cut_rates = d != asked;
    if !cut_speed && !cut_rates {
        return;
    }
    let mut cuts = Vec::new();
    let mut span = spans.turn_rate;
    if cut_speed {
        cuts.push(format!(
            "speed {} m/s .. {} m/s",
            fmt_num(low),
            fmt_num(top)
        ));
        limits.speed_mps = Interval { min: low, max: top };
        span = spans.speed;
    }
    let deg = |x: f64| fmt_num(nearest(x.to_degrees(), 2));
    if d.turn_rate_radps < asked.turn_rate_radps {
        cuts.push(format!(
            "turn_rate -{0} deg/s .. {0} deg/s",
            deg(d.turn_rate_radps)
        ));
        limits.turn_rate_radps = cut(&limits.turn_rate_radps, d.turn_rate_radps);
    }
    if let Some(v) = &mut limits.vertical {
        if d.path_angle_rad < asked.path_angle_rad {
            cuts.push(format!(
                "path_angle -{0} deg .. {0} deg",
                deg(d.path_angle_rad)
            ));
            v.path_angle_rad = cut(&v.path_angle_rad, d.path_angle_rad);
            span = spans.path_angle.unwrap_or(span);
        }
        if d.climb_rate_radps < asked.climb_rate_radps {
            cuts.push(format!(
                "climb_rate -{0} deg/s .. {0} deg/s",
                deg(d.climb_rate_radps)
            ));
            v.climb_rate_radps = cut(&v.climb_rate_radps, d.climb_rate_radps);
        }
    }
    if d.accel_mps2 < asked.accel_mps2 {
        cuts.push(format!(
            "accel -{0} m/s^2 .. {0} m/s^2",
            fmt_num(d.accel_mps2)
        ));
        limits.accel_mps2 = cut(&limits.accel_mps2, d.accel_mps2);
    }
    let full = envelope::ballasted(a, cruise);
    let slowest = slowest_level(&full, top);
    let fastest_turn = envelope::largest(
        |x| {
            Demand {
                turn_rate_radps: x,
                ..level
            }
            .flyable_at(&full, top)
        },
        1.0,
        1e-6,
    )
    .unwrap_or(0.0);
    r.sink.push(CheckError::LimitsBeyondVehicle {
        kind: "airship",
        vehicle: name.to_string(),
        capacity: "its lift and bank give",
        demand: format!(
            "ballasted for {} m/s, it flies level from {} m/s, and at {} m/s turns at most {} deg/s; a reference may use {} % of its thrust, bank and attack (the rest is the tracking law's)",
            fmt_num(nearest(cruise, 2)),
            fmt_num(nearest(slowest, 1)),
            fmt_num(top),
            deg(fastest_turn),
            fmt_num(100.0 * REFERENCE_SHARE),
        ),
        span,
        label: "beyond what the airship can fly".to_string(),
        help: format!(
            "planning and flight use {}{}; write limits within these to silence this",
            cuts.join(", "),
            if cut_speed {
                ", and the base and the points are flown within that speed range"
            } else {
                ""
            }
        ),
    });
}

/// The slowest level flight of `model` at or below `top`, to 0.01 m/s.
fn slowest_level(model: &Airship, top: f64) -> f64 {
    let level = Demand {
        path_angle_rad: 0.0,
        climb_rate_radps: 0.0,
        turn_rate_radps: 0.0,
        accel_mps2: 0.0,
    };
    top - envelope::largest(|d| level.flyable_at(model, top - d), top * 0.99, 1e-3).unwrap_or(0.0)
}

/// No speed of the range trims level flight: the warning says so and the limits stay.
fn nothing_trims(
    r: &mut Reader<'_>,
    name: &str,
    a: &ir::Airship,
    spans: &LimitSpans,
    cruise: f64,
    speed: Interval,
) {
    r.sink.push(CheckError::LimitsBeyondVehicle {
        kind: "airship",
        vehicle: name.to_string(),
        capacity: "its lift and bank give",
        demand: format!(
            "ballasted for {} m/s, it trims level flight at no speed of {} m/s .. {} m/s with {} % of its thrust ({} N) and attack",
            fmt_num(nearest(cruise, 2)),
            fmt_num(speed.min),
            fmt_num(speed.max),
            fmt_num(100.0 * REFERENCE_SHARE),
            fmt_num(a.thrust_n.max),
        ),
        span: spans.speed,
        label: "no steady flight in this range".to_string(),
        help: "raise the thrust or widen the attack range, or give a speed range the airship can fly".to_string(),
    });
}

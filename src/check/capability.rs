//! What a quadrotor can fly against what its limits ask (issue 19): at its top speed, the turn
//! rate, the acceleration limit and the drag at that airspeed must fit in the horizontal
//! acceleration its tilt gives a reference (`model::quadrotor::reference_acceleration_mps2`).
//! A mission that asks for more gets `mission::limits_beyond_vehicle` (a warning, with the
//! numbers) and limits it can fly: the planner and the simulator then use those.
//!
//! Steady flight at airspeed `V` with tangential acceleration `a` and turn rate `omega` asks,
//! in the rotor plane, `a + k V` along the path (`k = d_h / m`, the rotor drag the autopilot
//! compensates) and `V omega` across it; the budget `B` bounds their norm. In order:
//! 1. `a` is cut to `B / 2` (what is left at the top speed for the turn otherwise vanishes);
//! 2. the top speed `V` is cut so that `a + k V <= 0.8 B`;
//! 3. `omega` is cut to `sqrt(B^2 - (a + k V)^2) / V`.

mod airship;

pub use airship::airship_limits;

use super::error::CheckError;
use super::items::LimitSpans;
use super::values::{fmt_num, Reader};
use crate::ir::{Interval, Limits, Quadrotor};
use crate::model::quadrotor::{reference_acceleration_mps2, Quadrotor as Model, TILT_MAX_DEG};

/// Limits a quadrotor can fly: `limits` itself, or cut (with the warning pushed to `r`).
pub fn quadrotor_limits(
    r: &mut Reader<'_>,
    name: &str,
    q: &Quadrotor,
    limits: &mut Limits,
    spans: &LimitSpans,
) {
    let budget = reference_acceleration_mps2();
    let model = Model::from_ir(q);
    let k = model.rotor_drag_n_s_per_m / model.mass_kg;
    let bound = |i: &Interval| i.max.max(-i.min);
    let (v0, omega0, a0) = (
        limits.speed_mps.max,
        bound(&limits.turn_rate_radps),
        bound(&limits.accel_mps2),
    );
    let asked = ((a0 + k * v0).powi(2) + (v0 * omega0).powi(2)).sqrt();
    if asked <= budget {
        return;
    }
    // Each cut rounded down to what the warning prints, so that writing it silences it.
    let a = a0.min(floor_to(0.5 * budget, 2));
    let v = v0
        .min(floor_to((0.8 * budget - a) / k, 1))
        .max(limits.speed_mps.min);
    let along = a + k * v;
    let omega = omega0.min(
        floor_to(
            ((budget * budget - along * along).max(0.0).sqrt() / v).to_degrees(),
            1,
        )
        .to_radians(),
    );
    let mut cuts = Vec::new();
    let mut span = spans.turn_rate;
    if v < v0 {
        cuts.push(format!("speed up to {} m/s", fmt_num(v)));
        limits.speed_mps.max = v;
        span = spans.speed;
    }
    if omega < omega0 {
        cuts.push(format!(
            "turn_rate -{0} deg/s .. {0} deg/s",
            fmt_num(floor_to(omega.to_degrees(), 1))
        ));
        limits.turn_rate_radps = cut(&limits.turn_rate_radps, omega);
    }
    if a < a0 {
        cuts.push(format!("accel -{0} m/s^2 .. {0} m/s^2", fmt_num(a)));
        limits.accel_mps2 = cut(&limits.accel_mps2, a);
    }
    r.sink.push(CheckError::LimitsBeyondVehicle {
        kind: "quadrotor",
        vehicle: name.to_string(),
        capacity: "its tilt gives",
        demand: format!(
            "at {} m/s, {} deg/s of turn and {} m/s^2 of acceleration ask {} m/s^2 in the rotor plane ({} m/s^2 of them for its drag), its {} degrees of tilt give a reference {} m/s^2",
            fmt_num(v0),
            fmt_num(nearest(omega0.to_degrees(), 1)),
            fmt_num(a0),
            fmt_num(nearest(asked, 2)),
            fmt_num(nearest(k * v0, 2)),
            fmt_num(TILT_MAX_DEG),
            fmt_num(nearest(budget, 2)),
        ),
        span,
        label: "beyond what the vehicle can fly at its top speed".to_string(),
        help: format!(
            "planning and flight use {}; write limits within these to silence this",
            cuts.join(", ")
        ),
    });
}

/// `x` to `digits` decimals, to the nearest (for the figures the warning quotes).
pub(super) fn nearest(x: f64, digits: i32) -> f64 {
    let s = 10f64.powi(digits);
    (x * s).round() / s
}

/// `x` to `digits` decimals, down (for the limits it cuts to).
pub(super) fn floor_to(x: f64, digits: i32) -> f64 {
    let s = 10f64.powi(digits);
    (x * s).floor() / s
}

/// `i` with each end cut to at most `m` in magnitude.
pub(super) fn cut(i: &Interval, m: f64) -> Interval {
    Interval {
        min: i.min.max(-m),
        max: i.max.min(m),
    }
}

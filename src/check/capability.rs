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
//! 3. but `V` is kept at [`WIND_SPEED_SHARE`] times the strongest forecast wind (the Venturi
//!    factor applied) when it would fall below it, within the asked top speed, and `a` is then
//!    cut to `0.8 B - k V` (at least [`LEAST_ACCEL_SHARE`] `B`): a vehicle slower than the wind
//!    cannot hold a point in it, and the planner finds no trajectory there (corpus seed
//!    2320010: 3.95 m/s under a deck for a top speed cut to 3.9 m/s, points missed by 265 m);
//! 4. `omega` is cut to `sqrt(B^2 - (a + k V)^2) / V`.

mod airship;

pub use airship::airship_limits;

use super::error::CheckError;
use super::items::LimitSpans;
use super::values::{fmt_num, Reader};
use crate::ir::{Interval, Limits, Quadrotor};
use crate::model::quadrotor::{reference_acceleration_mps2, Quadrotor as Model, TILT_MAX_DEG};

/// The top speed a cut keeps over the strongest forecast wind: a quarter more, room to make way
/// against it and to track (the planner's speed limit is the airspeed).
pub const WIND_SPEED_SHARE: f64 = 1.25;

/// The least acceleration limit a cut leaves, as a share of the budget `B`, when the top speed
/// is kept for the wind (step 3 of the module doc): a tenth, 0.4 m/s^2 at 30 degrees of tilt.
pub const LEAST_ACCEL_SHARE: f64 = 0.1;

/// Limits a quadrotor can fly: `limits` itself, or cut (with the warning pushed to `r`).
/// `wind_mps` is the strongest forecast wind, the Venturi factor applied.
pub fn quadrotor_limits(
    r: &mut Reader<'_>,
    name: &str,
    q: &Quadrotor,
    limits: &mut Limits,
    spans: &LimitSpans,
    wind_mps: f64,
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
    let mut a = a0.min(floor_to(0.5 * budget, 2));
    let mut v = v0
        .min(floor_to((0.8 * budget - a) / k, 1))
        .max(limits.speed_mps.min);
    // Step 3: the speed the wind needs, rounded up to what the warning prints.
    let least_a = LEAST_ACCEL_SHARE * budget;
    let need = (WIND_SPEED_SHARE * wind_mps * 10.0).ceil() / 10.0;
    let need = need
        .min(v0)
        .min(floor_to((0.8 * budget - least_a.min(a)) / k, 1));
    if v < need {
        v = need;
        a = a.min(floor_to(0.8 * budget - k * v, 2));
    }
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

#[cfg(test)]
mod tests {
    use super::{LEAST_ACCEL_SHARE, WIND_SPEED_SHARE};
    use crate::model::quadrotor::{reference_acceleration_mps2, ROTOR_DRAG_PER_KG};

    /// A quadrotor mission asking 6 m/s, 30 deg/s and 2 m/s^2 (more than its tilt gives), in a
    /// steady wind of `wind` m/s along x.
    fn windy(wind: f64) -> crate::CheckOutcome {
        windy_at(wind, 6.0)
    }

    /// [`windy`] asking a top speed of `top` m/s.
    fn windy_at(wind: f64, top: f64) -> crate::CheckOutcome {
        crate::check_source(&source(wind, top))
    }

    fn source(wind: f64, top: f64) -> String {
        format!(
            r#"mission "m" {{
  vehicle "q" quadrotor {{
    mass 1.6 kg
    inertia (0.02, 0.02, 0.04) kg*m^2
    arm 0.25 m
    thrust 0 N .. 30 N
    endurance 18 min
  }}
  limits {{
    speed 0.2 m/s .. {top} m/s
    path_angle -16 deg .. 16 deg
    climb_rate -15 deg/s .. 15 deg/s
    turn_rate -30 deg/s .. 30 deg/s
    accel -2 m/s^2 .. 2 m/s^2
  }}
  wind {{
    steady ({wind}, 0, 0) m/s from 0 s
  }}
  base "home" at (0, 0, 0) m heading 0 deg speed 0.2 m/s
  inspect "p" at (40, 20, 5) m heading 90 deg speed 0.5 m/s dwell 10 s
}}"#
        )
    }

    fn codes(outcome: &crate::CheckOutcome) -> Vec<String> {
        outcome.problems.iter().map(|p| p.code_string()).collect()
    }

    #[test]
    fn the_cut_keeps_the_speed_the_wind_needs_and_stays_within_the_tilt() {
        let (budget, k) = (reference_acceleration_mps2(), ROTOR_DRAG_PER_KG);
        // Calm: the cut of the module doc's steps 1, 2 and 4 (half the budget for the
        // acceleration, 80 % along the path at the top speed), below 4 m/s.
        let calm = windy(0.0).mission.expect("checks");
        let calm_v = calm.limits.speed_mps.max;
        assert!(calm_v < 4.0, "{calm_v}");
        for wind in [0.0, 2.0, 3.5, 4.0] {
            let outcome = windy(wind);
            assert_eq!(
                codes(&outcome),
                ["mission::limits_beyond_vehicle"],
                "{wind}"
            );
            let l = outcome.mission.expect("checks").limits;
            let (v, a) = (l.speed_mps.max, l.accel_mps2.max);
            let omega = l.turn_rate_radps.max;
            // Rounded up to a tenth: within 0.1 m/s above the share of the wind.
            let need = (WIND_SPEED_SHARE * wind).min(6.0);
            assert!(v >= need.max(calm_v) - 1e-9 && v < need.max(calm_v) + 0.1 + 1e-9);
            assert!(
                a >= LEAST_ACCEL_SHARE * budget - 0.01 && a <= 2.0,
                "{wind}: {a}"
            );
            // What the reference may ask at the top speed fits the tilt's budget (the cuts
            // round down, so with no tolerance but the rounding's).
            assert!(a + k * v <= 0.8 * budget + 1e-9, "{wind}: {a} + {k} * {v}");
            let asked = ((a + k * v).powi(2) + (v * omega).powi(2)).sqrt();
            assert!(asked <= budget + 1e-9, "{wind}: {asked}");
        }
    }

    #[test]
    fn node_speeds_are_brought_into_the_cut_range() {
        let text = source(0.0, 6.0).replace("speed 0.5 m/s dwell", "speed 5 m/s dwell");
        let outcome = crate::check_source(&text);
        assert_eq!(codes(&outcome), ["mission::limits_beyond_vehicle"]);
        let m = outcome.mission.expect("checks");
        let crate::ir::Task::Inspect(points) = &m.task else {
            panic!("an inspection");
        };
        // Cut to 3.9 m/s (calm: the module doc's step 2), from the 5 m/s written.
        assert!((m.limits.speed_mps.max - 3.9).abs() < 1e-9);
        assert!((points[0].config.speed_mps - 3.9).abs() < 1e-9);
        assert!((m.base.config.speed_mps - 0.2).abs() < 1e-9);
    }

    #[test]
    fn a_wind_the_cut_vehicle_cannot_outfly_is_an_error() {
        // The tilt keeps at most (0.8 - LEAST_ACCEL_SHARE) B / k over the wind: 9.24 m/s,
        // cut to 9.2. Asked 12 m/s, a 9 m/s wind is below it (the warning only), a 9.5 m/s one
        // not (an error, though below the asked 12 m/s).
        let (budget, k) = (reference_acceleration_mps2(), ROTOR_DRAG_PER_KG);
        let top = (0.8 - LEAST_ACCEL_SHARE) * budget / k;
        assert!(top > 9.2 && top < 9.3, "{top}");
        let below = windy_at(9.0, 12.0);
        assert_eq!(codes(&below), ["mission::limits_beyond_vehicle"]);
        let l = below.mission.expect("checks").limits;
        assert!((l.speed_mps.max - 9.2).abs() < 1e-9, "{}", l.speed_mps.max);
        let above = windy_at(9.5, 12.0);
        assert_eq!(
            codes(&above),
            [
                "mission::limits_beyond_vehicle",
                "mission::wind_exceeds_speed"
            ]
        );
        assert!(above.mission.is_none());
    }
}

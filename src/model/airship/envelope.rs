//! What an airship can fly (issue 19): the flight envelope of the model, found by its trim.
//!
//! The model is heavy by its zero-incidence lift at a *cruise speed* (`AeroParams::heavy_for_cruise`,
//! the ballonets trimmed for cruise), and that speed is a property of the mission, fixed for
//! every tour and re-plan: [`cruise_speed_mps`]. Lift carries the heaviness `H`, so below some
//! airspeed no angle of attack carries it, and a turn needs the bank to tilt a normal force of
//! at least `H`: `(m + m22) V chi' <= H tan(sigma_max)` (thesis 4.47), the turn rate falls as
//! `1 / V`. The reference a plan gives may use a share of each actuator range,
//! [`REFERENCE_SHARE`]; the rest is the tracking law's, to correct the gusts with.
//!
//! A steady manoeuvre at (gamma, V) with constant rates (gamma', chi', V') is flyable when the
//! trim (`Airship::trim_rates`) finds thrust, bank and attack inside those shares. The planner
//! combines the limits freely, so a set of limits is flyable at V when every *corner* is: each
//! sign of each rate at its bound, at level flight and at either path-angle bound
//! ([`Demand::flyable_at`]). The trim's normal force grows with each demand separately and the
//! bank and thrust needed grow with their magnitude, so the corners are the hardest cases.

use super::{AeroParams, Airship};
use crate::ir::{self, Interval, Mission, VehicleKind};
use crate::model::WindSample;
use nalgebra::Vector3;

/// Of each actuator's range (thrust, bank, attack), what a planned reference may use.
pub const REFERENCE_SHARE: f64 = 0.8;

/// The speed the airship is ballasted for, m/s: the mission's first operating point's, else the
/// top of its speed limit.
pub fn cruise_speed_mps(mission: &Mission) -> f64 {
    mission
        .control
        .operating_points
        .first()
        .map_or(mission.limits.speed_mps.max, |o| o.speed_mps)
}

/// The mission's airship model: heavy for its cruise speed ([`cruise_speed_mps`]). `None` for
/// another vehicle.
pub fn of_mission(mission: &Mission) -> Option<Airship> {
    match &mission.vehicle.kind {
        VehicleKind::Airship(a) => Some(ballasted(a, cruise_speed_mps(mission))),
        _ => None,
    }
}

/// The airship heavy by its zero-incidence lift at `cruise_mps`.
pub fn ballasted(a: &ir::Airship, cruise_mps: f64) -> Airship {
    Airship::with_aero(a, AeroParams::heavy_for_cruise(a, cruise_mps))
}

/// The model a reference must trim on: the same airship with each actuator range cut to
/// [`REFERENCE_SHARE`] of itself (about its middle for bank and attack, from zero for thrust).
pub fn reference_model(a: &ir::Airship, cruise_mps: f64) -> Airship {
    let shrink = |i: Interval| Interval {
        min: i.min * REFERENCE_SHARE,
        max: i.max * REFERENCE_SHARE,
    };
    let cut = ir::Airship {
        thrust_n: shrink(a.thrust_n),
        bank_rad: shrink(a.bank_rad),
        attack_rad: shrink(a.attack_rad),
        ..a.clone()
    };
    ballasted(&cut, cruise_mps)
}

/// The magnitudes a set of kinematic limits asks (each symmetric).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Demand {
    pub path_angle_rad: f64,
    pub climb_rate_radps: f64,
    pub turn_rate_radps: f64,
    pub accel_mps2: f64,
}

impl Demand {
    /// Whether `model` trims every corner of the demand at airspeed `v` in calm air.
    pub fn flyable_at(&self, model: &Airship, v: f64) -> bool {
        let calm = WindSample::calm();
        let gammas = [0.0, self.path_angle_rad, -self.path_angle_rad];
        let signs = [1.0, -1.0];
        gammas.iter().all(|&gamma| {
            signs.iter().all(|&a| {
                signs.iter().all(|&b| {
                    signs.iter().all(|&c| {
                        let rates = Vector3::new(
                            a * self.climb_rate_radps,
                            b * self.turn_rate_radps,
                            c * self.accel_mps2,
                        );
                        model.trim_rates(gamma, 0.0, v, &rates, &calm).is_ok()
                    })
                })
            })
        })
    }

    /// Whether the demand is flyable at every speed of `speeds` (checked every `step_mps`, and
    /// at both ends).
    pub fn flyable_over(&self, model: &Airship, speeds: Interval, step_mps: f64) -> bool {
        let n = ((speeds.max - speeds.min) / step_mps).ceil().max(0.0) as usize;
        (0..=n).all(|k| self.flyable_at(model, (speeds.min + k as f64 * step_mps).min(speeds.max)))
    }
}

/// The largest `x` in `[0, hi]` for which `ok(x)` holds, by bisection to `tol` (assuming the
/// set where it holds is an interval from 0); `None` when `ok(0)` fails.
pub fn largest(ok: impl Fn(f64) -> bool, hi: f64, tol: f64) -> Option<f64> {
    if !ok(0.0) {
        return None;
    }
    if ok(hi) {
        return Some(hi);
    }
    let (mut a, mut b) = (0.0, hi);
    while b - a > tol {
        let c = 0.5 * (a + b);
        if ok(c) {
            a = c;
        } else {
            b = c;
        }
    }
    Some(a)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::airship::table_4_6;
    use std::f64::consts::PI;

    fn level() -> Demand {
        Demand {
            path_angle_rad: 0.0,
            climb_rate_radps: 0.0,
            turn_rate_radps: 0.0,
            accel_mps2: 0.0,
        }
    }

    /// The level trim's slowest speed in closed form: at the attack bound the lift
    /// `q S (CL0 + CL_alpha alpha)` plus the thrust's share `T sin(alpha)` carries the heaviness
    /// `q_c S CL0`; with T = D / cos(alpha) (V' = 0), `V^2 = V_c^2 CL0 / (CL0 + CL_alpha alpha
    /// + (CD0 + K CL^2) tan(alpha))`. Bisection to 1e-6 m/s, so 1e-4 m/s is loose.
    #[test]
    fn the_slowest_level_flight_matches_its_closed_form() {
        let ir = table_4_6();
        let model = ballasted(&ir, 10.0);
        let aero = *model.aero();
        let alpha = 15.0 * PI / 180.0;
        let cl = 0.3118 + aero.lift_slope_per_rad * alpha;
        let cd = 0.37 + aero.induced_drag_factor * cl * cl;
        let closed = 10.0 * (0.3118 / (cl + cd * alpha.tan())).sqrt();
        // The slowest speed is the smallest v where the level demand is flyable.
        let slowest = 10.0 - largest(|d| level().flyable_at(&model, 10.0 - d), 9.9, 1e-7).unwrap();
        assert!((slowest - closed).abs() < 1e-4, "{slowest} vs {closed}");
    }

    /// The bank-limited turn in closed form, at the cruise speed where alpha = 0 carries the
    /// heaviness level: the normal force `N` must satisfy `N cos(sigma) = H` and
    /// `N sin(sigma) = (m + m22) V chi'`, so at the bank bound `chi' = H tan(sigma) / ((m + m22)
    /// V)` (the attack range has room: N = H / cos 15 deg needs alpha of a few degrees).
    #[test]
    fn the_fastest_turn_at_cruise_is_the_bank_bound() {
        let ir = table_4_6();
        let model = ballasted(&ir, 10.0);
        let heaviness = model.weight_n() - model.buoyancy_n();
        let m22 = ir.mass_kg + model.added_mass_kg().y;
        let closed = heaviness * (15.0 * PI / 180.0).tan() / (m22 * 10.0);
        let turn = |w: f64| Demand {
            turn_rate_radps: w,
            ..level()
        };
        let found = largest(|w| turn(w).flyable_at(&model, 10.0), 1.0, 1e-9).unwrap();
        // 1e-6 rad/s: the bisection's 1e-9 and the trim's Newton tolerance are far below.
        assert!((found - closed).abs() < 1e-6, "{found} vs {closed}");
    }

    #[test]
    fn the_reference_model_keeps_a_share_of_each_range() {
        let ir = table_4_6();
        let full = ballasted(&ir, 10.0);
        let share = reference_model(&ir, 10.0);
        let turn = |m: &Airship| {
            largest(
                |w| {
                    Demand {
                        turn_rate_radps: w,
                        ..level()
                    }
                    .flyable_at(m, 10.0)
                },
                1.0,
                1e-9,
            )
            .unwrap()
        };
        // tan(12 deg) / tan(15 deg) of the full turn rate.
        let ratio = (12.0f64.to_radians()).tan() / (15.0f64.to_radians()).tan();
        assert!((turn(&share) / turn(&full) - ratio).abs() < 1e-5);
        // The same heaviness: the cruise trim does not depend on the ranges.
        assert!(
            (share.weight_n() - share.buoyancy_n() - (full.weight_n() - full.buoyancy_n())).abs()
                < 1e-9
        );
    }
}

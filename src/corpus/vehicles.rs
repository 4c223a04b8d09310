//! The corpus's vehicles, limits and winds: ordinary values for each kind of vehicle.

use super::scene::Region;
use super::{num, Draw, Structure, Vehicle};
use crate::model::airship::envelope;
use std::fmt::Write;

/// Standard gravity, m/s^2 (for a quadrotor's thrust).
const G0: f64 = 9.80665;

/// A vehicle's kinematic limits and its kind's own fields.
#[derive(Debug, Clone)]
pub(crate) struct Profile {
    pub vehicle: Vehicle,
    pub speed_min_mps: f64,
    pub speed_max_mps: f64,
    /// Symmetric limits: `-x .. x`.
    pub turn_rate_degps: f64,
    pub accel_mps2: f64,
    /// `None`: a planar mission (fixed altitude).
    pub vertical: Option<(f64, f64)>,
    /// The kind's fields of the `vehicle` block (mass, thrust, ...), one per line.
    fields: String,
    /// For a vehicle that cannot hover, one orbit of its loiter (how it dwells), s.
    pub loiter_orbit_s: Option<f64>,
}

impl Profile {
    /// The speed the vehicle crosses a scene at, for the endurance estimate.
    pub(crate) fn cruise_mps(&self) -> f64 {
        0.5 * (self.speed_min_mps + self.speed_max_mps)
    }

    /// The time a dwell of `dwell_s` takes: a loiter flies whole orbits, at least one.
    pub(crate) fn on_point_s(&self, dwell_s: f64) -> f64 {
        match self.loiter_orbit_s {
            Some(orbit) if dwell_s > 0.0 => dwell_s.max(orbit),
            _ => dwell_s,
        }
    }

    pub(crate) fn planar(&self) -> bool {
        self.vertical.is_none()
    }
}

pub(crate) fn profile(rng: &mut Draw, vehicle: Vehicle) -> Profile {
    match vehicle {
        Vehicle::Quadrotor | Vehicle::PointMass => {
            let fields = if vehicle == Vehicle::Quadrotor {
                let mass = rng.uniform(0.9, 6.0);
                let arm = 0.15 + 0.06 * mass + rng.uniform(0.0, 0.1);
                let inertia = 0.012 * mass * (arm / 0.25).powi(2);
                let thrust = mass * G0 * rng.uniform(1.7, 2.6);
                format!(
                    "    mass {} kg\n    inertia ({}, {}, {}) kg*m^2\n    arm {} m\n    thrust 0 N .. {} N\n",
                    num(mass, 2),
                    num(inertia, 4),
                    num(inertia, 4),
                    num(1.8 * inertia, 4),
                    num(arm, 2),
                    num(thrust.ceil(), 0)
                )
            } else {
                String::new()
            };
            let speed_min = if vehicle == Vehicle::Quadrotor {
                [0.1, 0.2, 0.2, 0.3, 0.5][rng.below(5)]
            } else {
                [0.2, 0.5, 1.0, 1.5][rng.below(4)]
            };
            let vertical = if rng.chance(0.9) {
                Some((
                    rng.uniform(15.0, 40.0).round(),
                    rng.uniform(10.0, 30.0).round(),
                ))
            } else {
                None
            };
            let speed_max = rng.uniform(3.0, 8.0).round().max(3.0);
            let turn = [20.0, 30.0, 30.0, 45.0, 60.0][rng.below(5)];
            Profile {
                vehicle,
                speed_min_mps: speed_min,
                speed_max_mps: speed_max,
                turn_rate_degps: turn,
                accel_mps2: [1.0, 1.25, 1.5, 2.0, 3.0][rng.below(5)],
                vertical,
                fields,
                loiter_orbit_s: (vehicle == Vehicle::PointMass)
                    .then(|| orbit_s(0.5 * (speed_min + speed_max), turn.to_radians())),
            }
        }
        Vehicle::Airship => {
            // Thesis Tables 4.5/4.6, with the hull scaled by up to 30 %.
            let scale = rng.uniform(0.8, 1.3);
            let fields = format!(
                "    volume {} m^3\n    mass {} kg\n    added_mass_coefficients (0.082, 0.860, 0.860)\n    lift_coefficient 0.3118\n    drag_coefficient 0.37\n    thrust 0 N .. {} N\n    thrust_rate -50 N/s .. 50 N/s\n    bank -15 deg .. 15 deg\n    bank_rate -5 deg/s .. 5 deg/s\n    attack -15 deg .. 15 deg\n    attack_rate -2 deg/s .. 2 deg/s\n",
                num(2181.7 * scale, 1),
                num(1750.0 * scale, 0),
                num((10000.0 * scale).round(), 0)
            );
            let speed_min = [3.0, 5.0, 6.0, 8.0][rng.below(4)];
            let speed_max = [10.0, 12.0, 14.0][rng.below(3)];
            let turn: f64 = [1.0, 1.5, 2.0][rng.below(3)];
            // The turn its lift and bank give at the top speed (as `check` finds it, roughly:
            // three quarters of the level turn of the reference model).
            let airship = crate::model::airship::table_4_6();
            let airship = crate::ir::Airship {
                volume_m3: 2181.7 * scale,
                mass_kg: 1750.0 * scale,
                thrust_n: crate::ir::Interval {
                    min: 0.0,
                    max: 10000.0 * scale,
                },
                ..airship
            };
            // (At the fastest speed that trims level, as `check` cuts the top speed to it.)
            let level_turn = |v: f64| {
                let model = envelope::reference_model(&airship, v);
                envelope::largest(
                    |w| {
                        envelope::Demand {
                            path_angle_rad: 0.0,
                            climb_rate_radps: 0.0,
                            turn_rate_radps: w,
                            accel_mps2: 0.0,
                        }
                        .flyable_at(&model, v)
                    },
                    1.0,
                    1e-5,
                )
            };
            let mut top = speed_max;
            while level_turn(top).is_none() && top > speed_min {
                top -= 0.1;
            }
            let flyable = level_turn(top).unwrap_or(0.0).max(0.1 * turn.to_radians());
            Profile {
                vehicle,
                speed_min_mps: speed_min,
                speed_max_mps: speed_max,
                turn_rate_degps: turn,
                accel_mps2: [0.1, 0.2, 0.3][rng.below(3)],
                vertical: Some((rng.uniform(5.0, 15.0).round(), rng.uniform(0.5, 2.0))),
                fields,
                loiter_orbit_s: Some(orbit_s(top, turn.to_radians().min(0.75 * flyable))),
            }
        }
    }
}

/// One orbit of a loiter at airspeed `v` and turn-rate limit `omega` (rad/s) in a wind of 30 %
/// of `v`: the loiter's steepest turn is 0.7 of the limit (`plan::loiter::TURN_SHARE`), on the
/// downwind side, so its radius is about `(v + w)^2 / (0.7 omega v)`; the orbit `2 pi r / v`.
fn orbit_s(v: f64, omega: f64) -> f64 {
    let w = 0.3 * v;
    let r = (v + w).powi(2) / (crate::plan::loiter::TURN_SHARE * omega * v);
    std::f64::consts::TAU * r / v
}

/// The `vehicle` block with its endurance, reserve and turnaround.
pub(crate) fn vehicle_block(p: &Profile, endurance_s: f64, rng: &mut Draw) -> String {
    let mut s = String::new();
    let name = match p.vehicle {
        Vehicle::Quadrotor => "quad",
        Vehicle::PointMass => "kinematic UAV",
        Vehicle::Airship => "LTA",
    };
    let _ = writeln!(s, "  vehicle \"{name}\" {} {{", p.vehicle.name());
    s.push_str(&p.fields);
    let minutes = (endurance_s / 60.0).ceil();
    let _ = writeln!(s, "    endurance {} min", num(minutes, 0));
    if p.vehicle != Vehicle::Airship && rng.chance(0.5) {
        let _ = writeln!(s, "    reserve {} s", [15, 30, 60][rng.below(3)]);
    }
    if rng.chance(0.6) {
        let _ = writeln!(s, "    turnaround {} min", rng.int(1, 5));
    }
    s.push_str("  }\n");
    s
}

pub(crate) fn limits_block(p: &Profile) -> String {
    let mut s = String::from("  limits {\n");
    let _ = writeln!(
        s,
        "    speed {} m/s .. {} m/s",
        num(p.speed_min_mps, 2),
        num(p.speed_max_mps, 2)
    );
    if let Some((gamma, rate)) = p.vertical {
        let _ = writeln!(s, "    path_angle -{0} deg .. {0} deg", num(gamma, 1));
        let _ = writeln!(s, "    climb_rate -{0} deg/s .. {0} deg/s", num(rate, 2));
    }
    let _ = writeln!(
        s,
        "    turn_rate -{0} deg/s .. {0} deg/s",
        num(p.turn_rate_degps, 1)
    );
    let _ = writeln!(s, "    accel -{0} m/s^2 .. {0} m/s^2", num(p.accel_mps2, 2));
    s.push_str("  }\n");
    s
}

/// The `wind` block.
pub(crate) struct WindPlan {
    pub block: String,
}

/// A forecast of one or two steady segments (a step), gusts and the scene's Venturi region,
/// the forecast times the Venturi factor always below 80 % of the maximum speed (the checker's
/// rule is below 100 %).
pub(crate) fn wind(
    rng: &mut Draw,
    structure: Structure,
    p: &Profile,
    venturi: Option<&Region>,
) -> WindPlan {
    let factor = venturi.map_or(1.0, |v| v.factor);
    let (lo, hi) = match structure {
        Structure::Survey => (1.0, 5.0),
        _ => (0.3, 3.5),
    };
    let cap = 0.8 * p.speed_max_mps / factor;
    let steady = |rng: &mut Draw, chi: f64| {
        let speed = rng.uniform(lo, hi).min(cap);
        (speed * chi.cos(), speed * chi.sin())
    };
    let mut s = String::from("  wind {\n");
    let chi = rng.angle();
    let first = steady(rng, chi);
    let _ = writeln!(
        s,
        "    steady ({}, {}, 0) m/s from 0 s",
        num(first.0, 2),
        num(first.1, 2)
    );
    if rng.chance(0.4) {
        let at = match structure {
            Structure::Survey => rng.uniform(300.0, 3000.0),
            _ => rng.uniform(30.0, 600.0),
        };
        let turn = rng.uniform(-1.0, 1.0);
        let second = steady(rng, chi + turn);
        let _ = writeln!(
            s,
            "    steady ({}, {}, 0) m/s from {} s",
            num(second.0, 2),
            num(second.1, 2),
            num(at.round(), 0)
        );
    }
    for k in 0..rng.below(3) {
        let peak = rng.uniform(0.5, 2.5);
        let chi = rng.angle();
        let vertical = if rng.chance(0.3) {
            rng.uniform(-1.0, 1.0)
        } else {
            0.0
        };
        let _ = writeln!(
            s,
            "    gust \"G{}\" ({}, {}, {}) m/s at {} s for {} s",
            k + 1,
            num(peak * chi.cos(), 2),
            num(peak * chi.sin(), 2),
            num(vertical, 2),
            num(rng.uniform(30.0, 900.0).round(), 0),
            num(rng.uniform(10.0, 60.0).round(), 0)
        );
    }
    if let Some(v) = venturi {
        let _ = writeln!(
            s,
            "    venturi \"{}\" factor {} in box {}",
            v.name,
            num(v.factor, 2),
            super::scene::corners(&v.min_m, &v.max_m)
        );
    }
    s.push_str("  }\n");
    WindPlan { block: s }
}

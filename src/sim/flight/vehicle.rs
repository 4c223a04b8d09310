//! The three closed loops `missionc sim` flies, behind one interface: the point mass under the
//! kinematic RCLF law (thesis 4.24, 4.30), the airship's 9-state model under its law
//! (4.39-4.54), and the quadrotor's rigid body under the saturation autopilot fed by a virtual
//! kinematic vehicle that the RCLF law flies (`docs/control.md`).

use super::reference::air_velocity;
use crate::control::airship::{AirshipRclf, AirshipReference};
use crate::control::autopilot::{QuadReference, QuadrotorAutopilot};
use crate::control::rclf::{KinematicRclf, Reference};
use crate::ir::Configuration;
use crate::model::airship::State as AirshipState;
use crate::model::kinematic::Kinematic;
use crate::model::quadrotor::Quadrotor;
use crate::model::{Dynamics, WindSample};
use crate::sim::integrate::rk4_step_from;
use crate::wind::WindField;
use nalgebra::{SVector, Vector3};

/// What the vehicle is asked to do over one control period.
#[derive(Debug, Clone, Copy)]
pub enum Command {
    /// Track a kinematic reference.
    Track(Reference),
    /// Hold a position with a heading (a quadrotor's inspection hover).
    Hold {
        position_m: Vector3<f64>,
        yaw_rad: f64,
    },
}

/// What the supervision level measures: position, ground velocity, and the configuration
/// through the measured wind (path angle, heading and speed of the air-relative velocity).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measured {
    pub position_m: Vector3<f64>,
    pub ground_velocity_mps: Vector3<f64>,
    pub config: Configuration,
}

/// A closed loop of one vehicle kind (one per tour: the size difference of the variants does
/// not matter).
#[allow(clippy::large_enum_variant)]
pub enum Vehicle {
    PointMass {
        model: Kinematic,
        law: KinematicRclf,
        x: SVector<f64, 6>,
        u: SVector<f64, 3>,
    },
    Quadrotor {
        model: Quadrotor,
        autopilot: QuadrotorAutopilot,
        law: KinematicRclf,
        x: SVector<f64, 12>,
        /// The virtual kinematic vehicle the law flies and the autopilot follows.
        virtual_x: SVector<f64, 6>,
        virtual_u: SVector<f64, 3>,
        rotors: nalgebra::Vector4<f64>,
    },
    Airship {
        law: AirshipRclf,
        x: AirshipState,
        u: SVector<f64, 3>,
        /// The last actuator trim of a reference (kept when a reference cannot be trimmed) and
        /// the reference's (gamma, chi, V, rates) it was computed for.
        trim: (f64, f64, f64),
        trimmed_for: [f64; 6],
    },
}

/// A reference's (gamma, chi, V, rates) within this of the last trimmed one reuses that trim
/// (rad, m/s, rad/s, m/s^2: far below what moves the trim's thrust, bank and attack).
const TRIM_REUSE_TOLERANCE: f64 = 1e-6;

/// RK4 steps per control period of the quadrotor: its fastest closed-loop pole is -8 rad/s
/// (`control::autopilot`), so h = period / 2 = 10 ms keeps h |lambda| = 0.08.
const QUAD_SUBSTEPS: usize = 2;

fn kinematic_state(c: &Configuration) -> SVector<f64, 6> {
    let p = c.position_m;
    SVector::<f64, 6>::new(p.x, p.y, p.z, c.path_angle_rad, c.heading_rad, c.speed_mps)
}

impl Vehicle {
    /// Control period, s: 20 Hz for the kinematic and airship laws (as in the thesis's
    /// scenarios, `tests/integration/tracking.rs`), 50 Hz for the quadrotor's autopilot.
    pub fn control_period_s(&self) -> f64 {
        match self {
            Vehicle::Quadrotor { .. } => 0.02,
            _ => 0.05,
        }
    }

    /// The state the integrator of each kind carries, at configuration `c` in wind `w`.
    pub fn point_mass(model: Kinematic, law: KinematicRclf, c: &Configuration) -> Self {
        Vehicle::PointMass {
            model,
            law,
            x: kinematic_state(c),
            u: SVector::zeros(),
        }
    }

    pub fn quadrotor(
        model: Quadrotor,
        autopilot: QuadrotorAutopilot,
        law: KinematicRclf,
        c: &Configuration,
        wind: Vector3<f64>,
    ) -> Self {
        let mut x = Quadrotor::hover_state(c.position_m, c.heading_rad);
        let v = air_velocity(c.path_angle_rad, c.heading_rad, c.speed_mps) + wind;
        x.fixed_rows_mut::<3>(3).copy_from(&v);
        let rotors = model.hover_rotor_thrusts();
        Vehicle::Quadrotor {
            model,
            autopilot,
            law,
            x,
            virtual_x: kinematic_state(c),
            virtual_u: SVector::zeros(),
            rotors,
        }
    }

    pub fn airship(law: AirshipRclf, x: AirshipState) -> Self {
        Vehicle::Airship {
            trim: (x[6], x[7], x[8]),
            trimmed_for: [f64::NAN; 6],
            law,
            x,
            u: SVector::zeros(),
        }
    }

    pub fn position(&self) -> Vector3<f64> {
        match self {
            Vehicle::PointMass { x, .. } => Vector3::new(x[0], x[1], x[2]),
            Vehicle::Quadrotor { x, .. } => Vector3::new(x[0], x[1], x[2]),
            Vehicle::Airship { x, .. } => Vector3::new(x[0], x[1], x[2]),
        }
    }

    /// The direction the vehicle faces, rad: a quadrotor's yaw, the others' heading.
    pub fn yaw_rad(&self) -> f64 {
        match self {
            Vehicle::PointMass { x, .. } => x[4],
            Vehicle::Quadrotor { x, .. } => x[8],
            Vehicle::Airship { x, .. } => x[4],
        }
    }

    /// The measurement, with `wind` the wind measured at the vehicle. A quadrotor slower
    /// through the air than `min_speed_mps` (hovering) is reported at that speed along its yaw.
    pub fn measure(&self, wind: Vector3<f64>, min_speed_mps: f64) -> Measured {
        let position_m = self.position();
        let (gamma, chi, v) = match self {
            Vehicle::PointMass { x, .. } => (x[3], x[4], x[5]),
            Vehicle::Airship { x, .. } => (x[3], x[4], x[5]),
            Vehicle::Quadrotor { x, .. } => {
                let air = Vector3::new(x[3], x[4], x[5]) - wind;
                let speed = air.norm();
                if speed < min_speed_mps.max(1e-6) {
                    (0.0, x[8], min_speed_mps)
                } else {
                    ((air.z / speed).asin(), air.y.atan2(air.x), speed)
                }
            }
        };
        let ground_velocity_mps = match self {
            Vehicle::Quadrotor { x, .. } => Vector3::new(x[3], x[4], x[5]),
            _ => air_velocity(gamma, chi, v) + wind,
        };
        Measured {
            position_m,
            ground_velocity_mps,
            config: Configuration {
                position_m,
                path_angle_rad: gamma,
                heading_rad: crate::ir::normalise_heading(chi),
                speed_mps: v,
            },
        }
    }

    /// After a re-plan from the measured configuration: the quadrotor's virtual vehicle is
    /// moved there (the other kinds fly their own state).
    pub fn reset_virtual(&mut self, c: &Configuration) {
        if let Vehicle::Quadrotor { virtual_x, law, .. } = self {
            let (chi, z) = (virtual_x[4], virtual_x[2]);
            *virtual_x = kinematic_state(c);
            // Keep the heading continuous with the one the law has been flying.
            virtual_x[4] = chi + crate::control::rclf::wrap_angle(c.heading_rad - chi);
            // Within the envelope the law keeps: a quadrotor's measured path angle after a
            // hover in a vertical gust can be anything (its speed is near zero), and a planar
            // mission's law (no climb rate) never turns it back: the virtual vehicle, and the
            // quadrotor after it, climbed away at 60 degrees (corpus seed 2480083).
            let (lo, hi) = law.envelope.path_angle_rad;
            virtual_x[3] = virtual_x[3].clamp(lo, hi);
            // A planar mission flies at the plan's one altitude, which its law does not
            // correct: the virtual vehicle keeps it, and the autopilot brings the quadrotor
            // back to it. Reset to the measured altitude at each re-plan, the same seed was
            // pushed up 5 m by a vertical gust, a re-plan at a time, and stayed there.
            if law.envelope.is_planar() {
                virtual_x[2] = z;
            }
        }
    }

    /// The kinematic rates `(gamma', chi', V')` last commanded (for the airship: its actuator
    /// rates `(T', sigma', alpha')`).
    pub fn last_control(&self) -> SVector<f64, 3> {
        match self {
            Vehicle::PointMass { u, .. } => *u,
            Vehicle::Quadrotor { virtual_u, .. } => *virtual_u,
            Vehicle::Airship { u, .. } => *u,
        }
    }

    /// Flies one control period `dt` from `t`: the law is told `known` (the forecast at the
    /// vehicle); the vehicle flies in `field`'s truth.
    pub fn step(
        &mut self,
        t: f64,
        dt: f64,
        command: &Command,
        known: Vector3<f64>,
        field: &WindField,
    ) {
        match self {
            Vehicle::PointMass { model, law, x, u } => {
                let reference = match command {
                    Command::Track(r) => *r,
                    Command::Hold { .. } => hold_as_reference(x, known),
                };
                *u = law
                    .control(x, &reference, &known)
                    .map_or(SVector::zeros(), |o| o.control);
                let held = model.saturate(u);
                // A planar mission's point mass holds its altitude: its model has no path angle
                // to correct it with, so the vertical wind is its altitude hold's to reject, as
                // the quadrotor's autopilot does. Carried by it, seed 2410038 rose 8 m in a
                // 0.35 m/s updraft during a dwell, stayed there, and flew into the deck.
                let planar = law.envelope.is_planar();
                let f = |s: f64, y: &SVector<f64, 6>| {
                    let mut w = field.truth_sample(s, &Vector3::new(y[0], y[1], y[2]));
                    if planar {
                        w.velocity_mps.z = 0.0;
                        w.rate_mps2.z = 0.0;
                    }
                    model.derivative(y, &held, &w)
                };
                let k1 = f(t, x);
                *x = rk4_step_from(&f, t, x, &k1, dt);
            }
            Vehicle::Quadrotor {
                model,
                autopilot,
                law,
                x,
                virtual_x,
                virtual_u,
                rotors,
            } => {
                // A planar mission's virtual vehicle keeps the plan's altitude (as in
                // `reset_virtual`): it is not carried by the vertical wind, which is the
                // autopilot's to reject (its drag feed-forward still knows it).
                let mut carried = known;
                if law.envelope.is_planar() {
                    carried.z = 0.0;
                }
                let quad_reference = match command {
                    Command::Track(r) => {
                        *virtual_u = law
                            .control(virtual_x, r, &known)
                            .map_or(SVector::zeros(), |o| o.control);
                        QuadReference {
                            known_wind_mps: known,
                            ..QuadReference::from_kinematic(virtual_x, virtual_u, Some(carried))
                        }
                    }
                    Command::Hold {
                        position_m,
                        yaw_rad,
                    } => {
                        *virtual_u = SVector::zeros();
                        QuadReference {
                            known_wind_mps: known,
                            ..QuadReference::hover(*position_m, *yaw_rad)
                        }
                    }
                };
                *rotors = model.saturate(&autopilot.control(x, &quad_reference));
                let held = *rotors;
                let f = |s: f64, y: &SVector<f64, 12>| {
                    model.derivative(
                        y,
                        &held,
                        &field.truth_sample(s, &Vector3::new(y[0], y[1], y[2])),
                    )
                };
                let h = dt / QUAD_SUBSTEPS as f64;
                for k in 0..QUAD_SUBSTEPS {
                    let s = t + k as f64 * h;
                    let k1 = f(s, x);
                    *x = rk4_step_from(&f, s, x, &k1, h);
                }
                // The virtual vehicle: one RK4 step in the known wind, its control held.
                if let Command::Track(_) = command {
                    let calm_known = WindSample::steady(carried);
                    let kin = Kinematic { limits: law.limits };
                    let held = kin.saturate(virtual_u);
                    let g = |_: f64, y: &SVector<f64, 6>| kin.derivative(y, &held, &calm_known);
                    let k1 = g(t, virtual_x);
                    *virtual_x = rk4_step_from(&g, t, virtual_x, &k1, dt);
                }
            }
            Vehicle::Airship {
                law,
                x,
                u,
                trim,
                trimmed_for,
            } => {
                let reference = match command {
                    Command::Track(r) => *r,
                    Command::Hold { .. } => hold_as_reference(
                        &SVector::<f64, 6>::new(x[0], x[1], x[2], x[3], x[4], x[5]),
                        known,
                    ),
                };
                let s = reference.state;
                let rates =
                    Vector3::new(reference.rates[0], reference.rates[1], reference.rates[2]);
                let calm = WindSample::calm();
                // The trim (a Newton solve) only when the reference's flight condition moved:
                // on its spirals and lines it is constant. In calm air it does not depend on
                // the heading (the model is invariant under rotation about the vertical).
                let key = [s[3], 0.0, s[5], rates.x, rates.y, rates.z];
                let moved = key
                    .iter()
                    .zip(trimmed_for.iter())
                    // (NaN, the initial key, always counts as moved.)
                    .any(|(a, b)| (a - b).abs().is_nan() || (a - b).abs() > TRIM_REUSE_TOLERANCE);
                if moved {
                    if let Ok(t3) = law.model.trim_rates(s[3], s[4], s[5], &rates, &calm) {
                        *trim = t3;
                    }
                    *trimmed_for = key;
                }
                let state = AirshipState::from([
                    s[0], s[1], s[2], s[3], s[4], s[5], trim.0, trim.1, trim.2,
                ]);
                let v = reference.ground_velocity_mps;
                let rate =
                    AirshipState::from([v.x, v.y, v.z, rates.x, rates.y, rates.z, 0.0, 0.0, 0.0]);
                let known_sample = WindSample::steady(known);
                *u = law
                    .control(x, &AirshipReference { state, rate }, &known_sample)
                    .control;
                let model = &law.model;
                let held = model.saturate(u);
                let f = |s: f64, y: &AirshipState| {
                    model.derivative(
                        y,
                        &held,
                        &field.truth_sample(s, &Vector3::new(y[0], y[1], y[2])),
                    )
                };
                let k1 = f(t, x);
                *x = model.project(&rk4_step_from(&f, t, x, &k1, dt));
            }
        }
    }
}

/// A reference that asks the kinematic vehicle to keep flying as it is (no correction): used
/// when a hold is asked of a vehicle that cannot hover (the supervisor gives those a loiter
/// instead; this is the safe fallback).
fn hold_as_reference(x: &SVector<f64, 6>, known: Vector3<f64>) -> Reference {
    Reference {
        state: *x,
        rates: SVector::zeros(),
        ground_velocity_mps: air_velocity(x[3], x[4], x[5]) + known,
    }
}

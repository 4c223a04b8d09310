//! What the autopilot tracks: a position, velocity and acceleration in the world frame, a yaw,
//! and the wind it knows, built from the kinematic vehicle of the RCLF law (thesis 4.24).

use crate::control::rclf::Reference;
use nalgebra::{SVector, Vector3};

/// The reference of [`super::QuadrotorAutopilot`] at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuadReference {
    /// `p_r`, world ENU (m).
    pub position_m: Vector3<f64>,
    /// `v_r`, ground velocity (m/s).
    pub velocity_mps: Vector3<f64>,
    /// `a_r`, feed-forward acceleration (m/s^2).
    pub acceleration_mps2: Vector3<f64>,
    /// `psi_r`, heading (rad), from +x toward +y like the kinematic chi.
    pub yaw_rad: f64,
    /// `w`, the wind the autopilot compensates through the drag feed-forward (the forecast;
    /// zero when unknown) (m/s).
    pub known_wind_mps: Vector3<f64>,
}

/// `V_air = V (cos chi cos gamma, sin chi cos gamma, sin gamma)` (thesis 4.24) and its time
/// derivative for the rates `(gamma', chi', V')`.
fn air_velocity(state: &SVector<f64, 6>, rates: &SVector<f64, 3>) -> (Vector3<f64>, Vector3<f64>) {
    let (gamma, chi, v) = (state[3], state[4], state[5]);
    let (sg, cg) = gamma.sin_cos();
    let (sc, cc) = chi.sin_cos();
    let dir = Vector3::new(cc * cg, sc * cg, sg);
    let d_gamma = Vector3::new(-cc * sg, -sc * sg, cg);
    let d_chi = Vector3::new(-sc * cg, cc * cg, 0.0);
    let rate = dir * rates[2] + (d_gamma * rates[0] + d_chi * rates[1]) * v;
    (dir * v, rate)
}

impl QuadReference {
    /// Hovering at `position_m` with heading `yaw_rad`, no wind known.
    pub fn hover(position_m: Vector3<f64>, yaw_rad: f64) -> Self {
        Self {
            position_m,
            velocity_mps: Vector3::zeros(),
            acceleration_mps2: Vector3::zeros(),
            yaw_rad,
            known_wind_mps: Vector3::zeros(),
        }
    }

    /// From a state `[x, y, z, gamma, chi, V]` of the kinematic vehicle (thesis 4.24), e.g. the
    /// one the RCLF law flies, and its control `(gamma', chi', V')`: the ground velocity is
    /// `V_air + w` with the known wind `w` (zero if `None`), the acceleration is `V_air'`
    /// (the wind's rate is not known), the yaw is chi (nose along the air velocity).
    pub fn from_kinematic(
        state: &SVector<f64, 6>,
        rates: &SVector<f64, 3>,
        known_wind_mps: Option<Vector3<f64>>,
    ) -> Self {
        let wind = known_wind_mps.unwrap_or_else(Vector3::zeros);
        let (v_air, a) = air_velocity(state, rates);
        Self {
            position_m: Vector3::new(state[0], state[1], state[2]),
            velocity_mps: v_air + wind,
            acceleration_mps2: a,
            yaw_rad: state[4],
            known_wind_mps: wind,
        }
    }

    /// From the RCLF law's reference: its ground velocity as given, its rates as feed-forward
    /// acceleration, yaw chi; `known_wind_mps` for the drag feed-forward.
    pub fn from_rclf(reference: &Reference, known_wind_mps: Option<Vector3<f64>>) -> Self {
        let (_, a) = air_velocity(&reference.state, &reference.rates);
        let s = &reference.state;
        Self {
            position_m: Vector3::new(s[0], s[1], s[2]),
            velocity_mps: reference.ground_velocity_mps,
            acceleration_mps2: a,
            yaw_rad: s[4],
            known_wind_mps: known_wind_mps.unwrap_or_else(Vector3::zeros),
        }
    }

    /// The same reference with another heading (an inspection may face the structure rather
    /// than the path).
    pub fn with_yaw(self, yaw_rad: f64) -> Self {
        Self { yaw_rad, ..self }
    }
}

//! The quadrotor autopilot: nested saturations (Teel) on the rigid-body model of
//! [`crate::model::quadrotor`], fed by a kinematic (RCLF) reference. Equations, gains and the
//! choices made where the thesis text is missing: `docs/control.md`, "Quadrotor autopilot".
//!
//! The thesis (abstract) develops "an autopilot based on saturation functions for quad-rotor
//! crafts" on its rigid-body model (its Eq. 2.63); neither the law nor the model is in our
//! extract. The law here follows the literature it builds on:
//!
//! - \[T92\] A. R. Teel, "Global stabilization and restricted tracking for multiple integrators
//!   with bounded controls", Systems & Control Letters 18(3), 1992: nested saturations, and the
//!   condition that a saturation level be more than twice the one nested inside it.
//! - \[CDL04\] P. Castillo, A. Dzul, R. Lozano, "Real-time stabilization and tracking of a
//!   four-rotor mini rotorcraft", IEEE TCST 12(4), 2004: the quadrotor split into altitude by
//!   feedback linearisation of the collective thrust (`T cos phi cos theta = m (g + a_z)`), and
//!   attitude/position chains of integrators stabilised by nested saturations.
//! - \[CLD05\] P. Castillo, R. Lozano, A. Dzul, "Modelling and Control of Mini-Flying Machines",
//!   Springer, 2005, ch. 3-4 (the same law, the small-angle decoupling).
//! - \[FFS18\] M. Faessler, A. Franchi, D. Scaramuzza, "Differential flatness of quadrotor
//!   dynamics subject to rotor drag ...", IEEE RA-L 3(2), 2018: the drag `-R D R^T v_a` that
//!   the model uses and the autopilot compensates.
//!
//! Structure (a cascade, every loop a [`NestedSaturation`] on a double integrator):
//!
//! ```text
//! reference (p_r, v_r, a_r, psi_r, known wind w)
//!   -> horizontal loop (x, y): a_h = a_r,h - sigma_2(k_v e_v + sigma_1(k_p e_p))   (2-D, radial)
//!   -> vertical loop (z):      a_z = a_r,z - sigma_2(k_v e_vz + sigma_1(k_p e_z))
//!   -> f = a + g e3 + D (v - w) / m          (drag compensation for the known wind w,
//!                                               D = R diag(d_h, d_h, d_v) R^T)
//!   -> tilt limit, desired roll/pitch from the direction of f (yaw-rotated), thrust
//!      T = m f_z / (cos phi cos theta)                                                 [CDL04]
//!   -> attitude loops (roll, pitch, yaw): tau = J (-sigma_2(k_v omega + sigma_1(k_p e_eta)))
//!   -> mixer inverse with priorities, each rotor clamped to its range.
//! ```

use crate::model::quadrotor::Quadrotor;
use crate::model::G0;
use nalgebra::{SVector, Vector3, Vector4};

pub use reference::QuadReference;
pub use saturation::{saturate, NestedSaturation};

mod reference;
mod saturation;
use saturation::HUGE;

/// Floor of `cos phi cos theta` in the thrust's division (cos 60 degrees): beyond 60 degrees of
/// tilt the thrust is no longer raised (the attitude loop is then recovering the vehicle).
const MIN_TILT_COSINE: f64 = 0.5;

/// Floor of the vertical component of the desired specific force, as a fraction of g: keeps
/// the thrust direction upward whatever the commanded descent.
const MIN_VERTICAL_FORCE_FRACTION: f64 = 0.1;

/// The yaw loop: a cascade of a bounded rate command and a rate loop with the torque bound,
/// `r_d = sat_{M2/k_e}(-k_e e)`, `u = sat_M2(k_v (r_d - r))`, with `k_v` and `k_e = k_p / k_v`
/// of `law` (`k_p`, `k_v`, `M2` as in [`NestedSaturation`]). Locally `u = -k_p e - k_v r`, the
/// nested saturation's double pole; but a large error turns the vehicle at `M2 / k_e` (37 deg/s
/// for a typical vehicle's yaw authority), where the nested saturation's inner level holds it
/// at `M1 / k_v` (under 4 deg/s: a 90 degree yaw took half a minute). A rate of `M2 / k_e`
/// stops within `(M2 / k_e)^2 / (2 M2) = M2 / (2 k_e^2)`, half the linear zone `M2 / k_e^2`,
/// so the vehicle does not overshoot into a reversal (`docs/control.md`).
fn yaw_cascade(law: &NestedSaturation, error: f64, rate: f64) -> f64 {
    let k_e = law.error_gain / law.rate_gain;
    let m2 = law.outer_level;
    let rate_d = (-k_e * error).clamp(-m2 / k_e, m2 / k_e);
    (law.rate_gain * (rate_d - rate)).clamp(-m2, m2)
}

/// Bandwidths and limits of the autopilot (defaults: [`AutopilotOptions::default`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AutopilotOptions {
    /// `omega_h`, double pole of the horizontal position loop (rad/s).
    pub horizontal_bandwidth_radps: f64,
    /// `omega_z`, double pole of the altitude loop (rad/s).
    pub vertical_bandwidth_radps: f64,
    /// `omega_a`, double pole of the roll and pitch loops (rad/s).
    pub attitude_bandwidth_radps: f64,
    /// `omega_psi`, double pole of the yaw loop (rad/s).
    pub yaw_bandwidth_radps: f64,
    /// Largest tilt of the thrust axis from the vertical the position loops may command (rad).
    pub tilt_max_rad: f64,
    /// `M2 / M1` of every loop; must exceed 2 (Teel's condition).
    pub level_ratio: f64,
    /// Fraction `rho` of the hover headroom of each rotor kept for roll and pitch
    /// (`r = rho h`, see `docs/control.md`), in (0, 1).
    pub attitude_reserve: f64,
}

impl Default for AutopilotOptions {
    /// `omega_h` 0.8, `omega_z` 1, `omega_a` 8, `omega_psi` 2 rad/s (the attitude 10 times
    /// faster than the position, so the cascade separates), tilt 30 degrees, `M2 = 2.5 M1`,
    /// `rho` 0.4. The reasons are in `docs/control.md`.
    fn default() -> Self {
        Self {
            horizontal_bandwidth_radps: 0.8,
            vertical_bandwidth_radps: 1.0,
            attitude_bandwidth_radps: 8.0,
            yaw_bandwidth_radps: 2.0,
            tilt_max_rad: crate::model::quadrotor::TILT_MAX_DEG.to_radians(),
            level_ratio: 2.5,
            attitude_reserve: 0.4,
        }
    }
}

/// Why an autopilot could not be built.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum AutopilotError {
    #[error("the vehicle model is not usable: {0}")]
    InvalidModel(&'static str),
    #[error("invalid autopilot option: {0}")]
    InvalidOptions(&'static str),
    #[error(
        "the thrust range cannot hold the tilt limit: {available_mps2} m/s^2 of vertical \
         acceleration left at full tilt with the attitude reserve"
    )]
    NoVerticalMargin { available_mps2: f64 },
}

/// What one evaluation computed, for traces and tests.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AutopilotCommand {
    /// The rotor thrusts `[f1, f2, f3, f4]` (N), each within the model's range.
    pub rotor_thrusts_n: Vector4<f64>,
    /// The wrench `[T, tau_x, tau_y, tau_z]` requested before the rotor clamp.
    pub requested_wrench: Vector4<f64>,
    /// Desired roll and pitch (rad).
    pub desired_roll_rad: f64,
    pub desired_pitch_rad: f64,
    /// Whether the tilt limit cut the desired horizontal force.
    pub tilt_limited: bool,
}

/// The autopilot of one vehicle: gains and levels derived once from the model.
#[derive(Debug, Clone, PartialEq)]
pub struct QuadrotorAutopilot {
    model: Quadrotor,
    options: AutopilotOptions,
    horizontal: NestedSaturation,
    vertical: NestedSaturation,
    roll: NestedSaturation,
    pitch: NestedSaturation,
    yaw: NestedSaturation,
    /// `[T_lo, T_hi]`: the collective range leaving every rotor the reserve `r` (N).
    collective_n: (f64, f64),
}

impl QuadrotorAutopilot {
    /// Gains and saturation levels from the vehicle (`docs/control.md`, "Gains and levels").
    pub fn new(model: &Quadrotor, options: AutopilotOptions) -> Result<Self, AutopilotError> {
        use AutopilotError::{InvalidModel, InvalidOptions};
        let positive = |v: f64| v.is_finite() && v > 0.0;
        let j = model.inertia_kg_m2;
        if !(positive(model.mass_kg) && positive(model.arm_m) && j.iter().all(|&v| positive(v))) {
            return Err(InvalidModel("mass, arm and inertia must be positive"));
        }
        if !positive(model.drag_to_thrust_m) {
            return Err(InvalidModel("the drag-to-thrust ratio must be positive"));
        }
        let (d_h, d_v) = (model.rotor_drag_n_s_per_m, model.axial_drag_n_s_per_m);
        if !(d_h.is_finite() && d_v.is_finite() && d_h >= 0.0 && d_v >= 0.0) {
            return Err(InvalidModel(
                "drag coefficients must be finite and non-negative",
            ));
        }
        let (f_min, f_max) = (model.rotor_thrust_n.min, model.rotor_thrust_n.max);
        let f_hover = model.hover_thrust_n() / 4.0;
        // h: how far each rotor can move from hover either way.
        let headroom = (f_hover - f_min).min(f_max - f_hover);
        if !(f_min.is_finite() && f_max.is_finite() && positive(headroom)) {
            return Err(InvalidModel(
                "hover thrust must lie strictly inside the thrust range",
            ));
        }
        let o = options;
        if !(o.attitude_reserve > 0.0 && o.attitude_reserve < 1.0) {
            return Err(InvalidOptions("attitude_reserve must be in (0, 1)"));
        }
        if !(positive(o.tilt_max_rad) && o.tilt_max_rad < 60f64.to_radians()) {
            return Err(InvalidOptions("tilt_max_rad must be in (0, 60 degrees)"));
        }
        let reserve = o.attitude_reserve * headroom;
        let collective_n = (4.0 * (f_min + reserve), 4.0 * (f_max - reserve));
        let m = model.mass_kg;
        // Vertical: what is left up at full tilt, and down, within [T_lo, T_hi].
        let up = collective_n.1 * o.tilt_max_rad.cos() / m - G0;
        let down = G0 - collective_n.0 / m;
        let vertical_level = up.min(down);
        if !positive(vertical_level) {
            return Err(AutopilotError::NoVerticalMargin {
                available_mps2: vertical_level,
            });
        }
        // Roll and pitch: each axis gets r / 2 per rotor, so both saturated need r (4 d r / 2
        // of torque each); yaw gets r / 2 per rotor too, lowest priority in the mixer.
        let d = model.moment_arm_m();
        let torque_rp = 2.0 * d * reserve;
        let torque_yaw = 2.0 * model.drag_to_thrust_m * reserve;
        let law = |w: f64, level: f64, what: &'static str| {
            NestedSaturation::new(w, level, o.level_ratio).ok_or(InvalidOptions(what))
        };
        Ok(Self {
            model: *model,
            options,
            horizontal: law(
                o.horizontal_bandwidth_radps,
                0.7 * G0 * o.tilt_max_rad.tan(),
                "horizontal bandwidth and level_ratio > 2",
            )?,
            vertical: law(
                o.vertical_bandwidth_radps,
                vertical_level,
                "vertical bandwidth and level_ratio > 2",
            )?,
            roll: law(
                o.attitude_bandwidth_radps,
                torque_rp / j.x,
                "attitude bandwidth",
            )?,
            pitch: law(
                o.attitude_bandwidth_radps,
                torque_rp / j.y,
                "attitude bandwidth",
            )?,
            yaw: law(o.yaw_bandwidth_radps, torque_yaw / j.z, "yaw bandwidth")?,
            collective_n,
        })
    }

    /// The autopilot of a vehicle with the default options.
    pub fn with_defaults(model: &Quadrotor) -> Result<Self, AutopilotError> {
        Self::new(model, AutopilotOptions::default())
    }

    pub fn model(&self) -> &Quadrotor {
        &self.model
    }

    pub fn options(&self) -> &AutopilotOptions {
        &self.options
    }

    /// The loops: horizontal, vertical, roll, pitch, yaw.
    pub fn loops(&self) -> [&NestedSaturation; 5] {
        [
            &self.horizontal,
            &self.vertical,
            &self.roll,
            &self.pitch,
            &self.yaw,
        ]
    }

    /// `[T_lo, T_hi]`, the collective thrust range the autopilot commands (N).
    pub fn collective_range_n(&self) -> (f64, f64) {
        self.collective_n
    }

    /// The rotor thrusts for state `x` (the model's 12 states) tracking `reference`. Each is in
    /// the model's rotor range for every state, NaN included; no allocation.
    pub fn control(&self, x: &SVector<f64, 12>, reference: &QuadReference) -> Vector4<f64> {
        self.command(x, reference).rotor_thrusts_n
    }

    /// [`Self::control`] with its intermediate values.
    pub fn command(&self, x: &SVector<f64, 12>, reference: &QuadReference) -> AutopilotCommand {
        let m = &self.model;
        let (phi, theta, psi) = (x[6], x[7], x[8]);
        let e_p = Vector3::new(x[0], x[1], x[2]) - reference.position_m;
        let e_v = Vector3::new(x[3], x[4], x[5]) - reference.velocity_mps;
        // Position loops [T92], [CDL04]: radial in the horizontal plane, scalar in z.
        let a_h = self.horizontal.eval(&e_p.xy(), &e_v.xy());
        let a_z = self.vertical.eval1(e_p.z, e_v.z);
        // f = T b3 / m: the loops' acceleration, gravity, the reference's acceleration and the
        // drag compensation D (v - w) / m for the known wind w, with the model's
        // D = R diag(d_h, d_h, d_v) R^T = d_h I + (d_v - d_h) b3 b3^T [FFS18]: with w exact the
        // error dynamics are exactly the loops' double integrators.
        let b3 = crate::model::quadrotor::body_to_world(phi, theta, psi)
            .column(2)
            .into_owned();
        let v_air = (Vector3::new(x[3], x[4], x[5]) - reference.known_wind_mps)
            .map(|v| v.clamp(-HUGE, HUGE));
        let (d_h, d_v) = (m.rotor_drag_n_s_per_m, m.axial_drag_n_s_per_m);
        let drag_ff = (v_air * d_h + b3 * ((d_v - d_h) * b3.dot(&v_air))) / m.mass_kg;
        let mut f = Vector3::new(a_h.x, a_h.y, a_z)
            + reference.acceleration_mps2
            + drag_ff
            + Vector3::new(0.0, 0.0, G0);
        f = f.map(|v| v.clamp(-HUGE, HUGE));
        f.z = f.z.max(MIN_VERTICAL_FORCE_FRACTION * G0);
        // Tilt limit: the horizontal part radially cut to f_z tan(tilt_max).
        let horizontal_max = f.z * self.options.tilt_max_rad.tan();
        let tilt_limited = f.xy().norm() > horizontal_max;
        let f_h = saturate(&f.xy(), horizontal_max);
        // Desired roll and pitch: b3_d = f / |f| with R = Rz(psi) Ry(theta) Rx(phi), i.e. in
        // the yaw-rotated frame b3 = (sin theta cos phi, -sin phi, cos theta cos phi).
        let (spsi, cpsi) = psi.sin_cos();
        let forward = cpsi * f_h.x + spsi * f_h.y;
        let left = -spsi * f_h.x + cpsi * f_h.y;
        let pitch_d = forward.atan2(f.z);
        let roll_d = (-left).atan2(forward.hypot(f.z));
        // Collective by feedback linearisation [CDL04]: T cos phi cos theta = m f_z.
        let tilt_cos = (phi.cos() * theta.cos()).max(MIN_TILT_COSINE);
        let thrust = (m.mass_kg * f.z / tilt_cos).clamp(self.collective_n.0, self.collective_n.1);
        // Attitude loops: angle errors wrapped, body rates as the error rates (small angles,
        // eta' ~ omega [CLD05]); tau = J alpha.
        let j = m.inertia_kg_m2;
        let tau = Vector3::new(
            j.x * self.roll.eval1(wrap(phi - roll_d), x[9]),
            j.y * self.pitch.eval1(wrap(theta - pitch_d), x[10]),
            j.z * yaw_cascade(&self.yaw, wrap(psi - reference.yaw_rad), x[11]),
        );
        let requested_wrench = Vector4::new(thrust, tau.x, tau.y, tau.z);
        AutopilotCommand {
            rotor_thrusts_n: self.allocate(&requested_wrench),
            requested_wrench,
            desired_roll_rad: roll_d,
            desired_pitch_rad: pitch_d,
            tilt_limited,
        }
    }

    /// The mixer inverse with priorities: the collective (already in `[T_lo, T_hi]`), then roll
    /// and pitch (scaled together, direction kept, to the headroom left by the collective),
    /// then yaw (clamped to what remains); each rotor finally clamped to its range (a no-op but
    /// for rounding) and a NaN replaced by the hover thrust.
    fn allocate(&self, wrench: &Vector4<f64>) -> Vector4<f64> {
        let m = &self.model;
        let (f_min, f_max) = (m.rotor_thrust_n.min, m.rotor_thrust_n.max);
        let base = m.torques_to_rotor_thrusts(&Vector4::new(wrench[0], 0.0, 0.0, 0.0));
        let rp = m.torques_to_rotor_thrusts(&Vector4::new(0.0, wrench[1], wrench[2], 0.0));
        let yaw = m.torques_to_rotor_thrusts(&Vector4::new(0.0, 0.0, 0.0, wrench[3]));
        let f0 = base[0];
        let headroom = (f0 - f_min).min(f_max - f0).max(0.0);
        // All four sign combinations of roll and pitch occur: max_i |rp_i| = |a| + |b|.
        let rp_max = rp.amax();
        let rp = if rp_max > headroom {
            rp * (headroom / rp_max)
        } else {
            rp
        };
        // Yaw: the largest fraction s in [0, 1] of the yaw share that keeps every rotor inside.
        let mut scale: f64 = 1.0;
        for i in 0..4 {
            let partial = f0 + rp[i];
            if yaw[i] > 0.0 {
                scale = scale.min((f_max - partial) / yaw[i]);
            } else if yaw[i] < 0.0 {
                scale = scale.min((f_min - partial) / yaw[i]);
            }
        }
        let scale = scale.max(0.0);
        let hover = m.hover_thrust_n() / 4.0;
        Vector4::from_fn(|i, _| {
            let f = f0 + rp[i] + scale * yaw[i];
            if f.is_nan() {
                hover.clamp(f_min, f_max)
            } else {
                f.clamp(f_min, f_max)
            }
        })
    }
}

/// An angle wrapped to (-pi, pi] (finite in, finite out).
fn wrap(a: f64) -> f64 {
    super::rclf::wrap_angle(a)
}

#[cfg(test)]
mod tests;

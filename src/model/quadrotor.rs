//! The quadrotor rigid body: 12 states, the 4 rotor thrusts as controls (`Dynamics<12, 4>` and
//! `Linearize<12, 4>` with analytic Jacobians), the X-configuration mixer and its inverse.
//!
//! The thesis models the quadrotor by the Euler-Lagrange technique (its Eq. 2.63, cited by its
//! section 4.6 for the autopilot; the equation is missing from our extract). Here the rigid body
//! is written in the equivalent Newton-Euler form: with generalised coordinates (xi, eta), the
//! Lagrangian `1/2 m |xi'|^2 + 1/2 eta'^T (W^T J W) eta' - m g z` yields equations that are the
//! body-rate Euler equations below pre-multiplied by `W^T`, so the two forms have the same
//! solutions wherever `W` is invertible (`|theta| < pi/2`) \[CLD05\], \[B07 ch. 2\].
//!
//! # Frames and signs
//!
//! - World frame: the crate's local east-north-up frame (x east, y north, z up), gravity
//!   `-g e3`.
//! - Body frame: x forward, y left, z up (FLU), origin at the centre of mass, rotors in the
//!   body x-y plane, thrust along `+z_b`. FLU is the right-handed body frame whose level,
//!   yaw-zero pose coincides with ENU (nose east).
//! - Attitude: Z-Y-X Euler angles, `R = Rz(psi) Ry(theta) Rx(phi)` maps body to world
//!   coordinates. psi (yaw) is the heading from +x (east) toward +y (north), like the crate's chi;
//!   phi > 0 (roll) lifts the left side; theta > 0 (pitch about the left axis) lowers the nose,
//!   so a positive pitch accelerates the vehicle forward. Valid for `|theta| < pi/2` (the Euler
//!   kinematics are singular at `theta = +-pi/2`; inspection flight stays far from it).
//!
//! # Rotors (X configuration, seen from above)
//!
//! ```text
//!          x_b (forward)
//!     1 (CW)   ^   4 (CCW)        rotor i at azimuth 45 + 90 (i - 1) degrees from x_b toward y_b,
//!         \    |    /             distance l from the centre:
//!           \  |  /               1 front-left, 2 rear-left, 3 rear-right, 4 front-right
//!  y_b <------ o                  (numbered counterclockwise seen from above)
//!           /     \
//!         /         \             1, 3 spin clockwise seen from above, 2, 4 counterclockwise
//!     2 (CCW)       3 (CW)
//! ```
//!
//! # Symbols and names (mapped once here; comments below use the symbols)
//!
//! | symbol | name in code | meaning |
//! | --- | --- | --- |
//! | `m` | `mass_kg` | mass |
//! | `J = diag(Jx, Jy, Jz)` | `inertia_kg_m2` | principal moments about body x, y, z |
//! | `l` | `arm_m` | centre-to-rotor distance |
//! | `d = l / sqrt 2` | `moment_arm_m()` | lever arm of each rotor about body x and y (X layout) |
//! | `k_m` | `drag_to_thrust_m` | rotor drag-torque-to-thrust ratio (m) |
//! | `d_h` | `rotor_drag_n_s_per_m` | linear drag coefficient in the rotor plane |
//! | `d_v` | `axial_drag_n_s_per_m` | linear drag coefficient along the thrust axis |
//! | `f_i` | `u[i - 1]` | thrust of rotor i (N) |
//! | `T`, `tau` | `wrench[0]`, `wrench[1..4]` | collective thrust, body torque |
//! | `xi`, `v` | `x[0..3]`, `x[3..6]` | world position, world velocity |
//! | `eta = (phi, theta, psi)` | `x[6..9]` | Z-Y-X Euler angles |
//! | `omega = (p, q, r)` | `x[9..12]` | body angular rates |
//! | `w`, `v_a = v - w` | `wind.velocity_mps`, `v_air` | wind, air-relative velocity |
//! | `R` | `body_to_world()` | rotation from body to world coordinates |
//! | `W(phi, theta)` | (`euler_rates()` applies `W^-1`) | `omega = W eta'` |
//! | `b3 = R e3` | `b3` (`Trig::thrust_axis`) | thrust direction (body z) in world coordinates |
//! | `g`, `e3` | `G0`, `(0, 0, 1)` | standard gravity, world up |
//!
//! # References
//!
//! - \[MKC12\] R. Mahony, V. Kumar, P. Corke, "Multirotor aerial vehicles: modeling, estimation,
//!   and control of quadrotor", IEEE Robotics & Automation Magazine 19(3), 2012: rigid-body
//!   equations, rotor thrust and drag torque both proportional to rotor speed squared, linear
//!   rotor drag. (They use a z-down inertial frame, `m v' = m g e3 - T R e3`; with z up the signs
//!   of both terms flip.)
//! - \[B07\] S. Bouabdallah, "Design and control of quadrotors with application to autonomous
//!   flying", PhD thesis, EPFL, 2007, ch. 2 (modelling).
//! - \[BM12\] R. Beard, T. McLain, "Small Unmanned Aircraft: Theory and Practice", Princeton UP,
//!   2012, ch. 2-3 (Z-Y-X rotation, Euler-angle kinematics, Euler's equations).
//! - \[CLD05\] P. Castillo, R. Lozano, A. Dzul, "Modelling and Control of Mini-Flying Machines",
//!   Springer, 2005 (an Euler-Lagrange quadrotor model in generalised coordinates).
//! - \[MMLK10\] N. Michael, D. Mellinger, Q. Lindsey, V. Kumar, "The GRASP multiple micro-UAV
//!   testbed", IEEE Robotics & Automation Magazine 17(3), 2010: k_F = 6.11e-8 N/rpm^2,
//!   k_M = 1.5e-9 N m/rpm^2 (AscTec Hummingbird rotors).
//! - \[FFS18\] M. Faessler, A. Franchi, D. Scaramuzza, "Differential flatness of quadrotor dynamics
//!   subject to rotor drag ...", IEEE RA-L 3(2), 2018: drag force `-R D R^T v`,
//!   `D = diag(d_x, d_y, d_z)`.

use super::{Dynamics, Linearize, WindSample, G0};
use crate::ir::{self, Interval};
use nalgebra::{Matrix3, Matrix4, SMatrix, SVector, Vector3, Vector4};
use std::f64::consts::FRAC_1_SQRT_2;

/// Default rotor drag-torque-to-thrust ratio `k_m` (m): `k_M / k_F` of \[MMLK10\]
/// (1.5e-9 / 6.11e-8 = 0.0245 m). Both coefficients multiply the same `omega_rotor^2`, so their
/// ratio is the torque per newton of thrust; values of 0.01-0.05 m are typical of small
/// quadrotor propellers. The mission language has no field for it.
pub const DRAG_TO_THRUST_M: f64 = 1.5e-9 / 6.11e-8;

/// Default linear rotor drag in the rotor plane per kilogram of vehicle, `d_h / m` (1/s).
///
/// An assumed typical value, not a measured one (the mission gives no drag data): \[MKC12\] and
/// \[FFS18\] show that the dominant aerodynamic force on a quadrotor at inspection speeds is the
/// rotor (induced + blade-flapping) drag, linear in the air-relative velocity and acting in the
/// rotor plane; identified coefficients are a few tenths of a newton per (m/s) per kilogram.
/// With 0.3 1/s a level quadrotor in a 5 m/s wind feels 0.15 m g, i.e. it must tilt about 8.5
/// degrees into the wind to hold station, a realistic figure.
pub const ROTOR_DRAG_PER_KG: f64 = 0.3;

/// The largest tilt of the thrust axis from the vertical the autopilot commands, degrees
/// (`control::autopilot::AutopilotOptions::default`, docs/control.md "Gains and levels").
pub const TILT_MAX_DEG: f64 = 30.0;

/// Of the horizontal specific force at full tilt, `g tan(TILT_MAX_DEG)`, the share a reference
/// may ask for in steady flight (its turn, its acceleration and the drag at its airspeed); the
/// rest is left to the position loops' corrections. Our choice: a quadrotor asked for more
/// than its tilt gives lags its reference in every turn, and the supervisor's re-plans from
/// the lagging vehicle aim it at the structure (issue 19).
pub const REFERENCE_SHARE: f64 = 0.7;

/// The horizontal acceleration a reference may ask of a quadrotor, m/s^2:
/// `REFERENCE_SHARE g tan(TILT_MAX_DEG)` (3.96 m/s^2).
pub fn reference_acceleration_mps2() -> f64 {
    REFERENCE_SHARE * crate::model::G0 * TILT_MAX_DEG.to_radians().tan()
}

/// Default linear drag along the thrust axis per kilogram, `d_v / m` (1/s): smaller than in the
/// rotor plane (\[FFS18\] identify it as nearly zero); an assumed value that keeps a vertical wind
/// from being entirely invisible to the body.
pub const AXIAL_DRAG_PER_KG: f64 = 0.1;

/// Signs of each rotor's contribution to the roll torque `tau_x / d` (+ for the left rotors 1, 2).
const ROLL_SIGN: [f64; 4] = [1.0, 1.0, -1.0, -1.0];
/// Signs of each rotor's contribution to the pitch torque `tau_y / d` (+ for the rear rotors 2, 3).
const PITCH_SIGN: [f64; 4] = [-1.0, 1.0, 1.0, -1.0];
/// Signs of each rotor's contribution to the yaw torque `tau_z / k_m` (+ for the clockwise
/// rotors 1, 3, whose drag torque on the airframe is counterclockwise).
const YAW_SIGN: [f64; 4] = [1.0, -1.0, 1.0, -1.0];

/// The quadrotor rigid-body model.
///
/// State `x = [x, y, z, vx, vy, vz, phi, theta, psi, p, q, r]`: position and velocity in the world
/// ENU frame (m, m/s), Z-Y-X Euler angles (rad), body FLU angular rates (rad/s). Control
/// `u = [f1, f2, f3, f4]`: rotor thrusts (N), numbered as in the module documentation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quadrotor {
    /// Mass `m` (kg).
    pub mass_kg: f64,
    /// Principal moments of inertia `Jx, Jy, Jz` about body x, y, z (kg m^2).
    pub inertia_kg_m2: Vector3<f64>,
    /// Distance `l` from the centre of mass to each rotor hub (m).
    pub arm_m: f64,
    /// Limits of each rotor's thrust (N): the mission's collective range divided by 4.
    pub rotor_thrust_n: Interval,
    /// Drag-torque-to-thrust ratio `k_m` (m): each rotor's reaction torque is `k_m f_i`.
    pub drag_to_thrust_m: f64,
    /// Linear drag coefficient `d_h` in the rotor plane (N s/m).
    pub rotor_drag_n_s_per_m: f64,
    /// Linear drag coefficient `d_v` along the thrust axis (N s/m).
    pub axial_drag_n_s_per_m: f64,
}

impl From<&ir::Quadrotor> for Quadrotor {
    fn from(q: &ir::Quadrotor) -> Self {
        Self::from_ir(q)
    }
}

impl Quadrotor {
    /// The model of a checked mission vehicle, with the default constants [`DRAG_TO_THRUST_M`],
    /// [`ROTOR_DRAG_PER_KG`] and [`AXIAL_DRAG_PER_KG`]. The mission's `thrust` is the total
    /// collective range, so each rotor gets a quarter of each bound (`[0, max / 4]` for the
    /// usual `min = 0`).
    pub fn from_ir(q: &ir::Quadrotor) -> Self {
        Self {
            mass_kg: q.mass_kg,
            inertia_kg_m2: q.inertia_kg_m2,
            arm_m: q.arm_m,
            rotor_thrust_n: Interval {
                min: q.thrust_n.min / 4.0,
                max: q.thrust_n.max / 4.0,
            },
            drag_to_thrust_m: DRAG_TO_THRUST_M,
            rotor_drag_n_s_per_m: ROTOR_DRAG_PER_KG * q.mass_kg,
            axial_drag_n_s_per_m: AXIAL_DRAG_PER_KG * q.mass_kg,
        }
    }

    /// The same model with other linear drag coefficients `d_h`, `d_v` (N s/m).
    pub fn with_drag(self, rotor_plane_n_s_per_m: f64, axial_n_s_per_m: f64) -> Self {
        Self {
            rotor_drag_n_s_per_m: rotor_plane_n_s_per_m,
            axial_drag_n_s_per_m: axial_n_s_per_m,
            ..self
        }
    }

    /// The same model without aerodynamic drag (the wind then has no effect on the body).
    pub fn without_drag(self) -> Self {
        self.with_drag(0.0, 0.0)
    }

    /// The same model with another drag-torque-to-thrust ratio `k_m` (m).
    pub fn with_drag_to_thrust(self, drag_to_thrust_m: f64) -> Self {
        Self {
            drag_to_thrust_m,
            ..self
        }
    }

    /// Lever arm `d = l / sqrt 2` of every rotor about the body x and y axes (X layout: each
    /// rotor sits at 45 degrees from both axes) \[MKC12\].
    pub fn moment_arm_m(&self) -> f64 {
        self.arm_m * FRAC_1_SQRT_2
    }

    /// The collective thrust that balances gravity, `m g` (N).
    pub fn hover_thrust_n(&self) -> f64 {
        self.mass_kg * G0
    }

    /// The rotor thrusts of a level hover: `m g / 4` each.
    pub fn hover_rotor_thrusts(&self) -> Vector4<f64> {
        Vector4::repeat(self.hover_thrust_n() / 4.0)
    }

    /// A level, motionless state at `position_m` with heading `yaw_rad`.
    pub fn hover_state(position_m: Vector3<f64>, yaw_rad: f64) -> SVector<f64, 12> {
        let mut x = SVector::<f64, 12>::zeros();
        x.fixed_rows_mut::<3>(0).copy_from(&position_m);
        x[8] = yaw_rad;
        x
    }

    /// The mixer: rotor thrusts `[f1, f2, f3, f4]` (N) to the wrench `[T, tau_x, tau_y, tau_z]`
    /// (N, N m, body FLU axes), X configuration \[MKC12\], \[B07\]:
    ///
    /// ```text
    /// T     = f1 + f2 + f3 + f4
    /// tau_x = d   (f1 + f2 - f3 - f4)     left rotors lift the left side: roll +
    /// tau_y = d   (f2 + f3 - f1 - f4)     rear rotors lower the nose:      pitch +
    /// tau_z = k_m (f1 + f3 - f2 - f4)     clockwise rotors 1, 3 yaw the body counterclockwise
    /// ```
    ///
    /// (`tau = sum r_i x f_i e3` with `r_i = d (+-1, +-1, 0)`; each rotor's drag torque opposes
    /// its spin, `k_m f_i` in magnitude.)
    pub fn rotor_thrusts_to_torques(&self, f: &Vector4<f64>) -> Vector4<f64> {
        let d = self.moment_arm_m();
        let k = self.drag_to_thrust_m;
        Vector4::new(
            (f[0] + f[1]) + (f[2] + f[3]),
            d * ((f[0] + f[1]) - (f[2] + f[3])),
            d * ((f[1] + f[2]) - (f[0] + f[3])),
            k * ((f[0] + f[2]) - (f[1] + f[3])),
        )
    }

    /// The inverse mixer: the rotor thrusts that produce the wrench `[T, tau_x, tau_y, tau_z]`.
    /// The mixer's rows are mutually orthogonal with squared norms `4, 4 d^2, 4 d^2, 4 k_m^2`,
    /// so its inverse is its transpose scaled column by column:
    /// `f_i = (T + s_x,i tau_x / d + s_y,i tau_y / d + s_z,i tau_z / k_m) / 4`.
    /// The result is not saturated (see [`Dynamics::saturate`]).
    pub fn torques_to_rotor_thrusts(&self, wrench: &Vector4<f64>) -> Vector4<f64> {
        let d = self.moment_arm_m();
        let (t, ax, ay, az) = (
            wrench[0],
            wrench[1] / d,
            wrench[2] / d,
            wrench[3] / self.drag_to_thrust_m,
        );
        Vector4::from_fn(|i, _| {
            0.25 * (t + ROLL_SIGN[i] * ax + PITCH_SIGN[i] * ay + YAW_SIGN[i] * az)
        })
    }

    /// The mixer as a matrix `M`, `[T, tau]^T = M f`.
    pub fn mixer_matrix(&self) -> Matrix4<f64> {
        let d = self.moment_arm_m();
        let k = self.drag_to_thrust_m;
        Matrix4::from_fn(|row, i| match row {
            0 => 1.0,
            1 => d * ROLL_SIGN[i],
            2 => d * PITCH_SIGN[i],
            _ => k * YAW_SIGN[i],
        })
    }
}

/// The rotation `R = Rz(psi) Ry(theta) Rx(phi)` from body (FLU) to world (ENU) coordinates
/// \[BM12 ch. 2\]: a body vector `b` is `R b` in the world frame.
pub fn body_to_world(phi: f64, theta: f64, psi: f64) -> Matrix3<f64> {
    Trig::new(phi, theta, psi).rotation()
}

/// The Euler-angle rates `(phi', theta', psi') = W(phi, theta)^-1 omega` of body rates `omega`
/// (Z-Y-X angles) \[BM12 ch. 3\]. Singular at `theta = +-pi/2`.
pub fn euler_rates(phi: f64, theta: f64, omega: &Vector3<f64>) -> Vector3<f64> {
    Trig::new(phi, theta, 0.0).euler_rates(omega.x, omega.y, omega.z)
}

/// Sines and cosines of the three Euler angles, computed once per model evaluation.
struct Trig {
    sphi: f64,
    cphi: f64,
    sth: f64,
    cth: f64,
    spsi: f64,
    cpsi: f64,
}

impl Trig {
    fn new(phi: f64, theta: f64, psi: f64) -> Self {
        let (sphi, cphi) = phi.sin_cos();
        let (sth, cth) = theta.sin_cos();
        let (spsi, cpsi) = psi.sin_cos();
        Self {
            sphi,
            cphi,
            sth,
            cth,
            spsi,
            cpsi,
        }
    }

    /// `R = Rz(psi) Ry(theta) Rx(phi)` \[BM12 ch. 2\].
    fn rotation(&self) -> Matrix3<f64> {
        let Self {
            sphi,
            cphi,
            sth,
            cth,
            spsi,
            cpsi,
        } = *self;
        Matrix3::new(
            cpsi * cth,
            cpsi * sth * sphi - spsi * cphi,
            cpsi * sth * cphi + spsi * sphi,
            spsi * cth,
            spsi * sth * sphi + cpsi * cphi,
            spsi * sth * cphi - cpsi * sphi,
            -sth,
            cth * sphi,
            cth * cphi,
        )
    }

    /// `b3 = R e3`, the third column of `R`: the thrust direction in the world frame.
    fn thrust_axis(&self) -> Vector3<f64> {
        Vector3::new(
            self.cpsi * self.sth * self.cphi + self.spsi * self.sphi,
            self.spsi * self.sth * self.cphi - self.cpsi * self.sphi,
            self.cth * self.cphi,
        )
    }

    /// `[db3/dphi, db3/dtheta, db3/dpsi]`, by differentiating `thrust_axis` term by term.
    fn thrust_axis_partials(&self) -> [Vector3<f64>; 3] {
        let Self {
            sphi,
            cphi,
            sth,
            cth,
            spsi,
            cpsi,
        } = *self;
        [
            Vector3::new(
                -cpsi * sth * sphi + spsi * cphi,
                -spsi * sth * sphi - cpsi * cphi,
                -cth * sphi,
            ),
            Vector3::new(cpsi * cth * cphi, spsi * cth * cphi, -sth * cphi),
            Vector3::new(
                -spsi * sth * cphi + cpsi * sphi,
                cpsi * sth * cphi + spsi * sphi,
                0.0,
            ),
        ]
    }

    /// `eta' = W^-1 omega` \[BM12 ch. 3\], \[B07 ch. 2\]:
    ///
    /// ```text
    /// phi'   = p + (q sin phi + r cos phi) tan theta
    /// theta' =      q cos phi - r sin phi
    /// psi'   =     (q sin phi + r cos phi) / cos theta
    /// ```
    fn euler_rates(&self, p: f64, q: f64, r: f64) -> Vector3<f64> {
        let qs_rc = q * self.sphi + r * self.cphi;
        let sec = 1.0 / self.cth;
        Vector3::new(
            p + qs_rc * self.sth * sec,
            q * self.cphi - r * self.sphi,
            qs_rc * sec,
        )
    }
}

impl Dynamics<12, 4> for Quadrotor {
    /// The rigid-body derivative, z up (\[MKC12\] with the vertical axis flipped, \[B07 ch. 2\]):
    ///
    /// ```text
    /// xi'    = v
    /// m v'   = T b3 - m g e3 + F_d,   F_d = -R diag(d_h, d_h, d_v) R^T (v - w)     [FFS18]
    /// eta'   = W(phi, theta)^-1 omega                                              [BM12]
    /// J omega' = tau - omega x J omega                                             [MKC12]
    /// ```
    ///
    /// with `(T, tau)` from the mixer. The wind rate is not used. No allocation; the sines and
    /// cosines are computed once.
    fn derivative(
        &self,
        x: &SVector<f64, 12>,
        u: &SVector<f64, 4>,
        wind: &WindSample,
    ) -> SVector<f64, 12> {
        let trig = Trig::new(x[6], x[7], x[8]);
        let (p, q, r) = (x[9], x[10], x[11]);
        let wrench = self.rotor_thrusts_to_torques(u);
        let b3 = trig.thrust_axis();
        let v_air = Vector3::new(x[3], x[4], x[5]) - wind.velocity_mps;
        // R D R^T = d_h I + (d_v - d_h) b3 b3^T for D = diag(d_h, d_h, d_v) (the rotor plane is
        // isotropic), so the drag needs only b3 [FFS18].
        let (d_h, d_v) = (self.rotor_drag_n_s_per_m, self.axial_drag_n_s_per_m);
        let drag = -(v_air * d_h + b3 * ((d_v - d_h) * b3.dot(&v_air)));
        // m v' = T b3 - m g e3 + F_d [MKC12] (z up).
        let acc = (b3 * wrench[0] + drag) / self.mass_kg;
        let eta_dot = trig.euler_rates(p, q, r);
        // J omega' = tau - omega x J omega, J diagonal: the Euler equations [BM12 ch. 3].
        let j = &self.inertia_kg_m2;
        SVector::<f64, 12>::from([
            x[3],
            x[4],
            x[5],
            acc.x,
            acc.y,
            acc.z - G0,
            eta_dot.x,
            eta_dot.y,
            eta_dot.z,
            (wrench[1] + (j.y - j.z) * q * r) / j.x,
            (wrench[2] + (j.z - j.x) * r * p) / j.y,
            (wrench[3] + (j.x - j.y) * p * q) / j.z,
        ])
    }

    fn position(&self, x: &SVector<f64, 12>) -> Vector3<f64> {
        Vector3::new(x[0], x[1], x[2])
    }

    /// Each rotor thrust clamped to [`Quadrotor::rotor_thrust_n`] (a quarter of the mission's
    /// collective range).
    fn saturate(&self, u: &SVector<f64, 4>) -> SVector<f64, 4> {
        let Interval { min, max } = self.rotor_thrust_n;
        u.map(|f| f.clamp(min, max))
    }
}

impl Linearize<12, 4> for Quadrotor {
    /// The analytic Jacobians of [`Dynamics::derivative`], term by term (`s = b3 . v_a`,
    /// `Delta = d_v - d_h`):
    ///
    /// ```text
    /// dv'/dv      = -(d_h I + Delta b3 b3^T) / m
    /// dv'/deta_k  = ((T - Delta s) db3/deta_k - Delta (db3/deta_k . v_a) b3) / m
    /// deta'/d(phi, theta, p, q, r)   from the closed form of W^-1 omega
    /// domega'/domega                 from the Euler equations' gyroscopic terms
    /// dv'/df_i    = b3 / m,   domega'/df_i = J^-1 M[1..4, i]
    /// ```
    fn jacobians(
        &self,
        x: &SVector<f64, 12>,
        u: &SVector<f64, 4>,
        wind: &WindSample,
    ) -> (SMatrix<f64, 12, 12>, SMatrix<f64, 12, 4>) {
        let trig = Trig::new(x[6], x[7], x[8]);
        let (p, q, r) = (x[9], x[10], x[11]);
        let m = self.mass_kg;
        let thrust = self.rotor_thrusts_to_torques(u)[0];
        let b3 = trig.thrust_axis();
        let v_air = Vector3::new(x[3], x[4], x[5]) - wind.velocity_mps;
        let d_h = self.rotor_drag_n_s_per_m;
        let delta = self.axial_drag_n_s_per_m - d_h;
        let s = b3.dot(&v_air);

        let mut a = SMatrix::<f64, 12, 12>::zeros();
        // xi' = v.
        for i in 0..3 {
            a[(i, 3 + i)] = 1.0;
        }
        // Translational dynamics.
        let dacc_dv = -(Matrix3::identity() * d_h + b3 * b3.transpose() * delta) / m;
        a.fixed_view_mut::<3, 3>(3, 3).copy_from(&dacc_dv);
        for (k, db3) in trig.thrust_axis_partials().iter().enumerate() {
            let col = (db3 * (thrust - delta * s) - b3 * (delta * db3.dot(&v_air))) / m;
            a.fixed_view_mut::<3, 1>(3, 6 + k).copy_from(&col);
        }
        // Euler-angle kinematics (psi does not appear in W^-1).
        let (sphi, cphi) = (trig.sphi, trig.cphi);
        let sec = 1.0 / trig.cth;
        let tan = trig.sth * sec;
        let qs_rc = q * sphi + r * cphi;
        let qc_rs = q * cphi - r * sphi;
        a[(6, 6)] = qc_rs * tan;
        a[(6, 7)] = qs_rc * sec * sec;
        a[(6, 9)] = 1.0;
        a[(6, 10)] = sphi * tan;
        a[(6, 11)] = cphi * tan;
        a[(7, 6)] = -qs_rc;
        a[(7, 10)] = cphi;
        a[(7, 11)] = -sphi;
        a[(8, 6)] = qc_rs * sec;
        a[(8, 7)] = qs_rc * tan * sec;
        a[(8, 10)] = sphi * sec;
        a[(8, 11)] = cphi * sec;
        // Euler equations: p' = (tau_x + (Jy - Jz) q r) / Jx and cyclic.
        let j = &self.inertia_kg_m2;
        a[(9, 10)] = (j.y - j.z) * r / j.x;
        a[(9, 11)] = (j.y - j.z) * q / j.x;
        a[(10, 9)] = (j.z - j.x) * r / j.y;
        a[(10, 11)] = (j.z - j.x) * p / j.y;
        a[(11, 9)] = (j.x - j.y) * q / j.z;
        a[(11, 10)] = (j.x - j.y) * p / j.z;

        let mut b = SMatrix::<f64, 12, 4>::zeros();
        let mix = self.mixer_matrix();
        for i in 0..4 {
            b.fixed_view_mut::<3, 1>(3, i).copy_from(&(b3 / m));
            b[(9, i)] = mix[(1, i)] / j.x;
            b[(10, i)] = mix[(2, i)] / j.y;
            b[(11, i)] = mix[(3, i)] / j.z;
        }
        (a, b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::numeric_jacobians;
    use nalgebra::Rotation3;

    /// The vehicle of the language reference's example (`quad-x4`), with an asymmetric inertia
    /// so that the gyroscopic terms do not vanish.
    fn quad() -> Quadrotor {
        Quadrotor::from_ir(&ir::Quadrotor {
            mass_kg: 1.6,
            inertia_kg_m2: Vector3::new(0.02, 0.03, 0.045),
            arm_m: 0.25,
            thrust_n: Interval {
                min: 0.0,
                max: 30.0,
            },
        })
    }

    /// `|a - b| <= tol`, with a message naming the quantity.
    fn assert_close(a: f64, b: f64, tol: f64, what: &str) {
        assert!(
            (a - b).abs() <= tol,
            "{what}: {a} vs {b} (difference {:e} > {tol:e})",
            (a - b).abs()
        );
    }

    /// A generic state: off the origin, moving, tilted on all three axes, rotating.
    fn generic_state() -> SVector<f64, 12> {
        SVector::<f64, 12>::from([
            3.0, -2.0, 10.0, 1.5, -0.7, 0.4, 0.2, -0.3, 2.1, 0.5, -0.4, 0.8,
        ])
    }

    // Tolerance of "zero" derivative components at hover: they are differences of O(g) = O(10)
    // quantities (4 (m g / 4) / m - g), a few roundings each, so a few ulps of 10 (~1e-15);
    // 1e-12 leaves room while any modelling error (a wrong sign or factor) is O(1).
    const HOVER_TOL: f64 = 1e-12;

    #[test]
    fn from_ir_maps_the_mission_vehicle() {
        let m = quad();
        assert_close(m.mass_kg, 1.6, 0.0, "mass");
        assert_close(m.arm_m, 0.25, 0.0, "arm");
        assert_close(m.inertia_kg_m2.z, 0.045, 0.0, "Jz");
        // The collective 0 .. 30 N shared by four rotors: 0 .. 7.5 N each (exact: / 4).
        assert_close(m.rotor_thrust_n.min, 0.0, 0.0, "rotor min");
        assert_close(m.rotor_thrust_n.max, 7.5, 0.0, "rotor max");
        assert_close(m.drag_to_thrust_m, 0.02455, 1e-5, "k_m of [MMLK10]");
        assert_close(m.rotor_drag_n_s_per_m, 0.48, 1e-15, "d_h = 0.3 m");
    }

    #[test]
    fn hover_thrust_is_weight_and_holds_position() {
        let m = quad();
        assert_close(m.hover_thrust_n(), 1.6 * G0, 1e-14, "hover thrust");
        let u = m.hover_rotor_thrusts();
        assert_close(u.sum(), m.mass_kg * G0, 1e-14, "sum of rotor thrusts");
        // Any position and heading: hover is yaw-invariant.
        for yaw in [0.0, 0.7, -2.5] {
            let x = Quadrotor::hover_state(Vector3::new(12.0, -4.0, 30.0), yaw);
            let dx = m.derivative(&x, &u, &WindSample::calm());
            for i in 0..12 {
                assert_close(
                    dx[i],
                    0.0,
                    HOVER_TOL,
                    &format!("x'[{i}] at hover, yaw {yaw}"),
                );
            }
        }
    }

    #[test]
    fn saturate_clamps_each_rotor_to_a_quarter_of_the_collective_range() {
        let m = quad();
        let s = m.saturate(&Vector4::new(-1.0, 3.0, 7.5, 9.0));
        for (got, want) in s.iter().zip([0.0, 3.0, 7.5, 7.5]) {
            // Clamping copies one of the values: exact.
            assert_close(*got, want, 0.0, "saturated thrust");
        }
    }

    #[test]
    fn mixer_signs_follow_the_documented_layout() {
        let m = quad();
        let d = m.moment_arm_m();
        // Rotor 1 (front-left, clockwise) alone: lifts the left (roll +), lifts the nose
        // (pitch -), its counterclockwise drag torque yaws + .
        let w = m.rotor_thrusts_to_torques(&Vector4::new(1.0, 0.0, 0.0, 0.0));
        assert_close(w[0], 1.0, 0.0, "T");
        assert_close(w[1], d, 1e-15, "tau_x");
        assert_close(w[2], -d, 1e-15, "tau_y");
        assert_close(w[3], m.drag_to_thrust_m, 1e-15, "tau_z");
        // r_1 x (f e3) with r_1 = d (1, 1, 0): the same torque from the geometry.
        let tau = Vector3::new(d, d, 0.0).cross(&Vector3::z());
        assert_close(w[1], tau.x, 1e-15, "geometric tau_x");
        assert_close(w[2], tau.y, 1e-15, "geometric tau_y");
    }

    #[test]
    fn mixer_and_inverse_are_inverses() {
        // Each inverse output is (sum of 4 terms) / 4 with one division and one rounding per
        // term, and the mixer re-sums 4 such values: the round trip is exact up to ~10 ulps of
        // the largest term (|T|, |tau| / d, |tau_z| / k_m <= ~30 here), i.e. <= ~1e-14
        // absolute. 1e-12 relative to that scale bounds it with margin; a wrong sign or scale
        // would be O(1).
        let m = quad();
        let wrenches = [
            Vector4::new(15.7, 0.3, -0.2, 0.05),
            Vector4::new(0.0, 0.0, 0.0, 0.0),
            Vector4::new(30.0, -1.0, 1.0, -0.3),
            Vector4::new(4.0, 0.01, 0.5, 0.2),
        ];
        for w in wrenches {
            let f = m.torques_to_rotor_thrusts(&w);
            let back = m.rotor_thrusts_to_torques(&f);
            let scale = 1.0 + f.amax();
            for i in 0..4 {
                assert_close(
                    back[i],
                    w[i],
                    1e-12 * scale,
                    &format!("wrench[{i}] round trip"),
                );
            }
        }
        let thrusts = [
            Vector4::new(1.0, 2.0, 3.0, 4.0),
            Vector4::new(7.5, 0.0, 7.5, 0.1),
        ];
        for f in thrusts {
            let back = m.torques_to_rotor_thrusts(&m.rotor_thrusts_to_torques(&f));
            for i in 0..4 {
                assert_close(back[i], f[i], 1e-12 * (1.0 + f.amax()), "thrust round trip");
            }
        }
        // The matrix form agrees with both functions: M * M_inv = I, where M_inv's columns are
        // the inverse applied to unit wrenches (entries O(1 / k_m) = O(40): 1e-12 absolute is
        // still ~1e3 ulps of margin).
        let mix = m.mixer_matrix();
        let inv = Matrix4::from_fn(|i, j| m.torques_to_rotor_thrusts(&Vector4::ith(j, 1.0))[i]);
        let id = mix * inv;
        for i in 0..4 {
            for j in 0..4 {
                let want = if i == j { 1.0 } else { 0.0 };
                assert_close(id[(i, j)], want, 1e-12, "M M^-1");
            }
        }
    }

    #[test]
    fn pure_yaw_torque_changes_only_yaw_rate() {
        let m = quad();
        let tau_z = 0.12;
        let u = m.torques_to_rotor_thrusts(&Vector4::new(m.hover_thrust_n(), 0.0, 0.0, tau_z));
        // Clockwise rotors 1 and 3 spin up.
        assert!(u[0] > u[1] && u[2] > u[3], "{u}");
        let x = Quadrotor::hover_state(Vector3::new(1.0, 2.0, 3.0), 0.4);
        let dx = m.derivative(&x, &u, &WindSample::calm());
        for i in 0..11 {
            assert_close(
                dx[i],
                0.0,
                HOVER_TOL,
                &format!("x'[{i}] under a pure yaw torque"),
            );
        }
        // r' = tau_z / Jz (~2.7 rad/s^2): rounding of the round trip only.
        assert_close(dx[11], tau_z / m.inertia_kg_m2.z, 1e-12, "r'");
    }

    #[test]
    fn pure_roll_torque_changes_only_roll_rate() {
        let m = quad();
        let tau_x = 0.2;
        let u = m.torques_to_rotor_thrusts(&Vector4::new(m.hover_thrust_n(), tau_x, 0.0, 0.0));
        // The left rotors 1, 2 push harder.
        assert!(u[0] > u[3] && u[1] > u[2], "{u}");
        let x = Quadrotor::hover_state(Vector3::zeros(), -1.2);
        let dx = m.derivative(&x, &u, &WindSample::calm());
        for i in (0..12).filter(|&i| i != 9) {
            assert_close(
                dx[i],
                0.0,
                HOVER_TOL,
                &format!("x'[{i}] under a pure roll torque"),
            );
        }
        assert_close(dx[9], tau_x / m.inertia_kg_m2.x, 1e-12, "p'");
    }

    #[test]
    fn rotational_kinetic_energy_is_conserved_without_torque() {
        // d/dt (1/2 omega^T J omega) = omega^T J omega' = omega^T (tau - omega x J omega)
        // = omega^T tau: zero with zero torque (equal rotor thrusts), whatever the attitude.
        // Computed from the derivative it is a sum of three O(|J| |omega|^3) terms that cancel
        // exactly in real arithmetic; each carries ~4 roundings, so the residue is below
        // 1e-15 times the sum of their magnitudes. 1e-13 of that sum is the bound.
        let m = quad().without_drag();
        let u = Vector4::repeat(3.0);
        let j = m.inertia_kg_m2;
        for omega in [
            Vector3::new(0.5, -0.4, 0.8),
            Vector3::new(3.0, 2.0, -5.0),
            Vector3::new(-0.01, 7.0, 0.3),
        ] {
            let mut x = generic_state();
            x.fixed_rows_mut::<3>(9).copy_from(&omega);
            let dx = m.derivative(&x, &u, &WindSample::calm());
            let terms = [
                j.x * omega.x * dx[9],
                j.y * omega.y * dx[10],
                j.z * omega.z * dx[11],
            ];
            let scale: f64 = terms.iter().map(|t| t.abs()).sum();
            assert!(scale > 1e-3, "the test must exercise the gyroscopic terms");
            assert_close(
                terms.iter().sum(),
                0.0,
                1e-13 * scale,
                "d/dt rotational energy",
            );
        }
    }

    #[test]
    fn free_fall_without_thrust() {
        // Zero thrust, no drag: v' = -g e3 whatever the attitude and rates; the products
        // b3 * 0 are exact zeros, so the only rounding is none at all. 1e-15 absolute.
        let m = quad().without_drag();
        let dx = m.derivative(&generic_state(), &Vector4::zeros(), &WindSample::calm());
        assert_close(dx[3], 0.0, 1e-15, "vx'");
        assert_close(dx[4], 0.0, 1e-15, "vy'");
        assert_close(dx[5], -G0, 1e-15, "vz'");
        // Mechanical energy 1/2 m |v|^2 + m g z is then conserved: m v . v' + m g z' = 0.
        let x = generic_state();
        let power =
            m.mass_kg * (x[3] * dx[3] + x[4] * dx[4] + x[5] * dx[5]) + m.mass_kg * G0 * dx[2];
        assert_close(power, 0.0, 1e-13, "d/dt mechanical energy");
    }

    #[test]
    fn drag_acts_on_the_air_relative_velocity() {
        let m = quad();
        let u = m.hover_rotor_thrusts();
        let x = Quadrotor::hover_state(Vector3::zeros(), 0.3);
        // A 5 m/s east wind on a level, still vehicle: pushed east by d_h * 5 / m = 1.5 m/s^2
        // (0.3 1/s * 5 m/s); b3 . v_a = 0, so no vertical component.
        let wind = WindSample::steady(Vector3::new(5.0, 0.0, 0.0));
        let dx = m.derivative(&x, &u, &wind);
        assert_close(
            dx[3],
            ROTOR_DRAG_PER_KG * 5.0,
            1e-12,
            "downwind acceleration",
        );
        assert_close(dx[4], 0.0, HOVER_TOL, "crosswind acceleration");
        assert_close(dx[5], 0.0, HOVER_TOL, "vertical acceleration");
        // A vertical wind acts through the axial coefficient d_v.
        let up = WindSample::steady(Vector3::new(0.0, 0.0, 2.0));
        let dx = m.derivative(&x, &u, &up);
        assert_close(
            dx[5],
            AXIAL_DRAG_PER_KG * 2.0,
            1e-12,
            "updraft acceleration",
        );
        // Drifting with the air: no drag, back to the calm hover.
        let mut drifting = x;
        drifting[3] = 5.0;
        let dx = m.derivative(&drifting, &u, &wind);
        for i in 3..6 {
            assert_close(dx[i], 0.0, HOVER_TOL, "no drag when drifting with the wind");
        }
    }

    #[test]
    fn positive_pitch_accelerates_forward() {
        // Heading north (psi = 90 degrees), nose down by 0.1 rad: the thrust tilts north.
        let m = quad().without_drag();
        let mut x = Quadrotor::hover_state(Vector3::zeros(), std::f64::consts::FRAC_PI_2);
        x[7] = 0.1;
        let dx = m.derivative(&x, &m.hover_rotor_thrusts(), &WindSample::calm());
        assert_close(dx[3], 0.0, 1e-12, "east acceleration");
        assert_close(dx[4], G0 * 0.1_f64.sin(), 1e-12, "north acceleration");
        // Positive roll lifts the left side: the thrust tilts to the right (east when the
        // nose points north).
        let mut x = Quadrotor::hover_state(Vector3::zeros(), std::f64::consts::FRAC_PI_2);
        x[6] = 0.1;
        let dx = m.derivative(&x, &m.hover_rotor_thrusts(), &WindSample::calm());
        assert_close(
            dx[3],
            G0 * 0.1_f64.sin(),
            1e-12,
            "east acceleration under roll",
        );
    }

    #[test]
    fn rotation_is_the_zyx_product_of_axis_rotations() {
        // Independent construction from nalgebra's axis-angle rotations; agreement to rounding
        // (entries are O(1) products of 3 factors: 1e-15).
        let (phi, theta, psi) = (0.3, -0.5, 2.0);
        let reference = Rotation3::from_axis_angle(&Vector3::z_axis(), psi)
            * Rotation3::from_axis_angle(&Vector3::y_axis(), theta)
            * Rotation3::from_axis_angle(&Vector3::x_axis(), phi);
        let rot = body_to_world(phi, theta, psi);
        let b3 = Trig::new(phi, theta, psi).thrust_axis();
        for i in 0..3 {
            for j in 0..3 {
                assert_close(rot[(i, j)], reference.matrix()[(i, j)], 1e-15, "R");
            }
            assert_close(b3[i], rot[(i, 2)], 1e-15, "b3 = R e3");
        }
    }

    #[test]
    fn euler_rates_match_the_rotation_kinematics() {
        // R' = R [omega]x for body rates omega [MKC12]: check it by a central difference of R
        // along eta' = W^-1 omega. Truncation h^2 |R'''| / 6 ~ 1e-10 * |eta'|^3 and rounding
        // eps / h ~ 2e-11 for h = 1e-5: 1e-8 bounds both.
        let (phi, theta, psi) = (0.4, 0.6, -1.0);
        let omega = Vector3::new(0.7, -0.3, 1.1);
        let eta_dot = euler_rates(phi, theta, &omega);
        let h = 1e-5;
        let rot = |s: f64| {
            body_to_world(
                phi + s * eta_dot.x,
                theta + s * eta_dot.y,
                psi + s * eta_dot.z,
            )
        };
        let r_dot = (rot(h) - rot(-h)) / (2.0 * h);
        let expected = body_to_world(phi, theta, psi) * omega.cross_matrix();
        for i in 0..3 {
            for j in 0..3 {
                assert_close(r_dot[(i, j)], expected[(i, j)], 1e-8, "R'");
            }
        }
    }

    #[test]
    fn analytic_jacobians_match_central_differences() {
        // numeric_jacobians' central difference errs by ~h^2 |f'''| + eps |f| / h ~ 1e-9
        // absolute here (|f| ~ 10-100, h ~ 6e-6); 1e-6 relative (floored at 1 for entries that
        // vanish) is three orders above that and far below any missed term.
        let m = quad();
        let wind = WindSample::steady(Vector3::new(4.0, -2.5, 0.8));
        let x_hover = Quadrotor::hover_state(Vector3::new(1.0, 1.0, 5.0), 0.5);
        let mut x_fast = generic_state();
        x_fast[7] = 1.2; // steep pitch: large tan / sec terms
        let cases = [
            (generic_state(), Vector4::new(3.5, 4.1, 3.9, 4.4), wind),
            (x_hover, m.hover_rotor_thrusts(), WindSample::calm()),
            (x_fast, Vector4::new(7.0, 1.0, 6.0, 2.0), wind),
        ];
        for (x, u, w) in cases {
            let (a, b) = m.jacobians(&x, &u, &w);
            let (an, bn) = numeric_jacobians(&m, &x, &u, &w);
            for i in 0..12 {
                for j in 0..12 {
                    let tol = 1e-6 * an[(i, j)].abs().max(1.0);
                    assert_close(a[(i, j)], an[(i, j)], tol, &format!("A[{i}, {j}]"));
                }
                for j in 0..4 {
                    let tol = 1e-6 * bn[(i, j)].abs().max(1.0);
                    assert_close(b[(i, j)], bn[(i, j)], tol, &format!("B[{i}, {j}]"));
                }
            }
        }
    }
}

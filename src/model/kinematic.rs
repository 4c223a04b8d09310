//! The kinematic point-mass model with wind (thesis 4.24) and its planar variant (thesis B.1).
//!
//! Symbols, mapped once: state `X = [x, y, z, gamma, chi, V]` (position in m, east-north-up;
//! path angle gamma, positive climbing; heading chi from +x toward +y; airspeed V), controls
//! `U = [gamma_dot, chi_dot, V_dot]`, wind `W = [Wx, Wy, Wz]`:
//!
//! ```text
//! x' = V cos(chi) cos(gamma) + Wx        gamma' = u1
//! y' = V sin(chi) cos(gamma) + Wy        chi'   = u2
//! z' = V sin(gamma)          + Wz        V'     = u3          (thesis 4.24)
//! ```
//!
//! The planar variant drops z and gamma: `X = [x, y, chi, V]`, `U = [chi_dot, V_dot]` (thesis B.1).

use super::{Dynamics, Linearize, WindSample};
use crate::ir::Limits;
use nalgebra::{SMatrix, SVector, Vector3};

/// The air-relative velocity `V (cos chi cos gamma, sin chi cos gamma, sin gamma)` (thesis
/// 4.24).
pub fn air_velocity(path_angle_rad: f64, heading_rad: f64, speed_mps: f64) -> Vector3<f64> {
    let (sg, cg) = path_angle_rad.sin_cos();
    let (sc, cc) = heading_rad.sin_cos();
    Vector3::new(cc * cg, sc * cg, sg) * speed_mps
}

/// Bounds of the controls, from the mission's `limits` (the control is clamped to them).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RateLimits {
    /// gamma-dot, rad/s (`climb_rate`; zero for a planar mission).
    pub climb_rate_radps: (f64, f64),
    /// chi-dot, rad/s (`turn_rate`).
    pub turn_rate_radps: (f64, f64),
    /// V-dot, m/s^2 (`accel`).
    pub accel_mps2: (f64, f64),
}

impl RateLimits {
    pub fn from_limits(limits: &Limits) -> Self {
        let pair = |i: crate::ir::Interval| (i.min, i.max);
        RateLimits {
            climb_rate_radps: limits
                .vertical
                .map_or((0.0, 0.0), |v| pair(v.climb_rate_radps)),
            turn_rate_radps: pair(limits.turn_rate_radps),
            accel_mps2: pair(limits.accel_mps2),
        }
    }
}

/// The 3D kinematic model, 6 states and 3 controls.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematic {
    pub limits: RateLimits,
}

/// The planar kinematic model at fixed altitude, 4 states `[x, y, chi, V]` and 2 controls.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Planar {
    pub limits: RateLimits,
}

fn clamp((lo, hi): (f64, f64), x: f64) -> f64 {
    x.clamp(lo, hi)
}

impl Dynamics<6, 3> for Kinematic {
    fn derivative(
        &self,
        x: &SVector<f64, 6>,
        u: &SVector<f64, 3>,
        wind: &WindSample,
    ) -> SVector<f64, 6> {
        let (sg, cg) = x[3].sin_cos();
        let (sc, cc) = x[4].sin_cos();
        let v = x[5];
        let w = &wind.velocity_mps;
        // Thesis (4.24), in this operation order (plans are bit-for-bit reproducible).
        SVector::<f64, 6>::new(
            v * cc * cg + w.x,
            v * sc * cg + w.y,
            v * sg + w.z,
            u[0],
            u[1],
            u[2],
        )
    }

    fn position(&self, x: &SVector<f64, 6>) -> Vector3<f64> {
        Vector3::new(x[0], x[1], x[2])
    }

    fn saturate(&self, u: &SVector<f64, 3>) -> SVector<f64, 3> {
        let l = &self.limits;
        SVector::<f64, 3>::new(
            clamp(l.climb_rate_radps, u[0]),
            clamp(l.turn_rate_radps, u[1]),
            clamp(l.accel_mps2, u[2]),
        )
    }
}

impl Linearize<6, 3> for Kinematic {
    /// Thesis (4.29): A has the position rows' partial derivatives in (gamma, chi, V); B = [0; I].
    fn jacobians(
        &self,
        x: &SVector<f64, 6>,
        _u: &SVector<f64, 3>,
        _wind: &WindSample,
    ) -> (SMatrix<f64, 6, 6>, SMatrix<f64, 6, 3>) {
        let (sg, cg) = x[3].sin_cos();
        let (sc, cc) = x[4].sin_cos();
        let v = x[5];
        let mut a = SMatrix::<f64, 6, 6>::zeros();
        // d/dgamma, d/dchi, d/dV of (x', y', z').
        a[(0, 3)] = -v * cc * sg;
        a[(0, 4)] = -v * sc * cg;
        a[(0, 5)] = cc * cg;
        a[(1, 3)] = -v * sc * sg;
        a[(1, 4)] = v * cc * cg;
        a[(1, 5)] = sc * cg;
        a[(2, 3)] = v * cg;
        a[(2, 5)] = sg;
        let mut b = SMatrix::<f64, 6, 3>::zeros();
        b[(3, 0)] = 1.0;
        b[(4, 1)] = 1.0;
        b[(5, 2)] = 1.0;
        (a, b)
    }
}

impl Dynamics<4, 2> for Planar {
    fn derivative(
        &self,
        x: &SVector<f64, 4>,
        u: &SVector<f64, 2>,
        wind: &WindSample,
    ) -> SVector<f64, 4> {
        let (sc, cc) = x[2].sin_cos();
        let v = x[3];
        let w = &wind.velocity_mps;
        // Thesis (B.1): the planar model at fixed altitude.
        SVector::<f64, 4>::new(v * cc + w.x, v * sc + w.y, u[0], u[1])
    }

    fn position(&self, x: &SVector<f64, 4>) -> Vector3<f64> {
        Vector3::new(x[0], x[1], 0.0)
    }

    fn saturate(&self, u: &SVector<f64, 2>) -> SVector<f64, 2> {
        let l = &self.limits;
        SVector::<f64, 2>::new(clamp(l.turn_rate_radps, u[0]), clamp(l.accel_mps2, u[1]))
    }
}

impl Linearize<4, 2> for Planar {
    fn jacobians(
        &self,
        x: &SVector<f64, 4>,
        _u: &SVector<f64, 2>,
        _wind: &WindSample,
    ) -> (SMatrix<f64, 4, 4>, SMatrix<f64, 4, 2>) {
        let (sc, cc) = x[2].sin_cos();
        let v = x[3];
        let mut a = SMatrix::<f64, 4, 4>::zeros();
        a[(0, 2)] = -v * sc;
        a[(0, 3)] = cc;
        a[(1, 2)] = v * cc;
        a[(1, 3)] = sc;
        let mut b = SMatrix::<f64, 4, 2>::zeros();
        b[(2, 0)] = 1.0;
        b[(3, 1)] = 1.0;
        (a, b)
    }
}

/// Closed forms of the planar model under constant controls and constant wind, for tests and
/// for the geometric planner: the spiral (thesis 3.78a-d, re-derived) and the straight segment
/// (thesis B.2).
pub mod closed_form {
    /// State `[x, y, chi, V]` after `t` seconds from `x0` with constant `chi_dot` (rad/s, non
    /// zero), `v_dot` (m/s^2) and wind `(wx, wy)`:
    ///
    /// ```text
    /// V(t)   = V0 + a t,  chi(t) = chi0 + w t
    /// x(t)   = x0 + (V sin chi - V0 sin chi0) / w + a (cos chi - cos chi0) / w^2 + Wx t
    /// y(t)   = y0 - (V cos chi - V0 cos chi0) / w + a (sin chi - sin chi0) / w^2 + Wy t
    /// ```
    /// (integrating x' = (V0 + a t) cos(chi0 + w t) by parts; thesis 3.78a-d).
    pub fn spiral(x0: [f64; 4], chi_dot: f64, v_dot: f64, wind: (f64, f64), t: f64) -> [f64; 4] {
        let [px, py, chi0, v0] = x0;
        let (w, a) = (chi_dot, v_dot);
        let chi = chi0 + w * t;
        let v = v0 + a * t;
        let (s0, c0) = chi0.sin_cos();
        let (s, c) = chi.sin_cos();
        let x = px + (v * s - v0 * s0) / w + a * (c - c0) / (w * w) + wind.0 * t;
        let y = py - (v * c - v0 * c0) / w + a * (s - s0) / (w * w) + wind.1 * t;
        [x, y, chi, v]
    }

    /// Straight segment at constant heading (thesis B.2): distance `V0 t + a t^2 / 2` along chi.
    pub fn straight(x0: [f64; 4], v_dot: f64, wind: (f64, f64), t: f64) -> [f64; 4] {
        let [px, py, chi, v0] = x0;
        let d = v0 * t + 0.5 * v_dot * t * t;
        let (s, c) = chi.sin_cos();
        [
            px + d * c + wind.0 * t,
            py + d * s + wind.1 * t,
            chi,
            v0 + v_dot * t,
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::numeric_jacobians;

    fn limits() -> RateLimits {
        RateLimits {
            climb_rate_radps: (-0.26, 0.26),
            turn_rate_radps: (-0.52, 0.52),
            accel_mps2: (-1.25, 1.25),
        }
    }

    #[test]
    fn jacobians_match_central_differences() {
        let wind = WindSample::steady(Vector3::new(0.3, -1.0, 0.2));
        let m = Kinematic { limits: limits() };
        let p = Planar { limits: limits() };
        for (gamma, chi, v) in [(0.1, 0.5, 2.0), (-0.3, 3.0, 13.0), (0.0, -2.0, 0.5)] {
            let x = SVector::<f64, 6>::new(1.0, 2.0, 3.0, gamma, chi, v);
            let u = SVector::<f64, 3>::new(0.01, -0.1, 0.3);
            let (a, b) = m.jacobians(&x, &u, &wind);
            let (an, bn) = numeric_jacobians(&m, &x, &u, &wind);
            // Central differences with h ~ 6e-6 (1 + |x|) on trigonometric terms of size
            // ~V: truncation ~h^2 V ~ 1e-9, rounding ~eps V / h ~ 1e-10: 1e-7 absolute.
            assert!((a - an).abs().max() < 1e-7 * (1.0 + v), "{a} vs {an}");
            assert!((b - bn).abs().max() < 1e-7);
            let xp = SVector::<f64, 4>::new(1.0, 2.0, chi, v);
            let up = SVector::<f64, 2>::new(-0.1, 0.3);
            let (a, b) = p.jacobians(&xp, &up, &wind);
            let (an, bn) = numeric_jacobians(&p, &xp, &up, &wind);
            assert!((a - an).abs().max() < 1e-7 * (1.0 + v));
            assert!((b - bn).abs().max() < 1e-7);
        }
    }

    #[test]
    fn controls_are_clamped_to_the_limits() {
        let m = Kinematic { limits: limits() };
        let u = m.saturate(&SVector::<f64, 3>::new(1.0, -1.0, 0.5));
        assert_eq!(u, SVector::<f64, 3>::new(0.26, -0.52, 0.5));
    }

    #[test]
    fn calm_position_rate_is_the_airspeed_vector() {
        let m = Kinematic { limits: limits() };
        let x = SVector::<f64, 6>::new(0.0, 0.0, 0.0, 0.25, 0.5, 2.0);
        let d = m.derivative(&x, &SVector::zeros(), &WindSample::calm());
        let rate = Vector3::new(d[0], d[1], d[2]);
        // A unit direction times V: exact up to rounding of the trigonometric products.
        assert!((rate.norm() - 2.0).abs() < 1e-14);
        let w = Vector3::new(1.5, -0.5, 0.25);
        let dw = m.derivative(&x, &SVector::zeros(), &WindSample::steady(w));
        assert!((Vector3::new(dw[0], dw[1], dw[2]) - rate - w).norm() < 1e-15);
    }
}

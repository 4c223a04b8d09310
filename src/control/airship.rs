//! The airship's RCLF tracking law (thesis 4.5: 4.49-4.54) on the augmented 9-state model
//! `X' = f0(X) + f1 U + f2 W` of `model::airship` (4.39-4.48).
//!
//! Symbols, mapped once: tracking error `e = X - X_ref` (heading wrapped), split as the thesis
//! does into `e1` (x, y, z), `e2` (gamma, chi, V) and `e3` (T, sigma, alpha); `L = 1/2 e'Pe`
//! (4.49) with P from the Riccati equation (4.26) on the linearisation (4.55-4.60) at the
//! operating point; `grad L = (g1, g2, g3)`; the wind input `f2 W = [W1; Bw W2; 0]` with `W1`
//! the wind velocity and `W2` its rate (4.42, 4.45, 4.48); `phi_v = e'Me` (4.53). With the
//! reference's rate `X_ref'` and the wind the law is told `W_k` (velocity and rate):
//!
//! ```text
//! d    = f0(X) + f2 W_k                                     (the model's derivative at U = 0)
//! psi0 = g1 . (d1 - X_ref,1') + g2 . (d2 - X_ref,2') + w_max |[g1; Bw' g2]| + phi_v   (4.51)
//! psi1 = g3                                                                            (4.52)
//! U    = X_ref,3' + v,   v = -psi0 psi1 / |psi1|^2 if psi0 > 0, else 0                 (4.54)
//! ```
//!
//! so that `L' <= -phi_v` for every unknown wind `|[W1 - W_k1; W2 - W_k2]| <= w_max` while `U`
//! is not saturated. The thesis's (4.51) has `w_max = 1` and no known wind or reference rate
//! (it stabilises a constant configuration). As for the kinematic law (`rclf`), P may be rotated
//! to the vehicle's heading ([`ErrorFrame::Heading`]): the airship's linearisation is
//! equivariant under rotations about the vertical too (only its position rows depend on chi),
//! and then `delta = chi - chi_op` moves at the vehicle's `chi'`, so `dL/d(delta)` multiplies
//! `d2[chi]` in psi0 and joins `g2`'s chi entry in the wind term. (The kinematic law holds
//! delta instead: there chi is a control, and the min-norm step would turn the frame; here it
//! is a state.) `U` is clamped to the rate
//! limits and to the first-order barrier that keeps T, sigma and alpha in their ranges
//! ([`Envelope`]'s barrier).

use super::rclf::{heading_frame, wrap_angle, Envelope, ErrorFrame, HeadingFrame};
use crate::model::airship::{Airship, Control, State, ATTACK, BANK, CHI, THRUST};
use crate::model::{Dynamics, WindSample};
use nalgebra::{SMatrix, SVector, Vector3};

/// The reference at one instant: the 9-state and its time derivative.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirshipReference {
    pub state: State,
    pub rate: State,
}

/// What one evaluation of the law computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirshipLawOutput {
    /// `[T', sigma', alpha']`, within the rate limits.
    pub control: Control,
    pub psi0: f64,
    pub phi_v: f64,
    pub lyapunov: f64,
}

/// The airship RCLF law at one operating point.
#[derive(Debug, Clone, PartialEq)]
pub struct AirshipRclf {
    pub model: Airship,
    pub p: SMatrix<f64, 9, 9>,
    /// Heading of the operating point P was solved at, rad.
    pub operating_heading_rad: f64,
    /// Diagonal of M (4.53).
    pub m_diag: SVector<f64, 9>,
    /// Bound of the unknown part of `[W1; W2]` (m/s and m/s^2 stacked).
    pub wind_bound: f64,
    pub frame: ErrorFrame,
}

impl AirshipRclf {
    /// The control for state `x` tracking `reference` with the known wind `known`.
    pub fn control(
        &self,
        x: &State,
        reference: &AirshipReference,
        known: &WindSample,
    ) -> AirshipLawOutput {
        let mut e = x - reference.state;
        e[CHI] = wrap_angle(e[CHI]);
        let delta = self.frame.rotation(x[CHI], self.operating_heading_rad);
        let HeadingFrame {
            gradient: g,
            dl_ddelta,
            lyapunov,
        } = heading_frame(&self.p, &e, delta);
        // L depends on the heading through delta in the heading frame only.
        let dl_ddelta = match self.frame {
            ErrorFrame::Fixed => 0.0,
            ErrorFrame::Heading => dl_ddelta,
        };
        // f0(X) + f2 W_k: the model's derivative without control (4.39).
        let d = self.model.derivative(x, &Control::zeros(), known);
        let drift: f64 = (0..6).map(|i| g[i] * (d[i] - reference.rate[i])).sum();
        let g1 = Vector3::new(g[0], g[1], g[2]);
        let g2 = Vector3::new(g[3], g[4] + dl_ddelta, g[5]);
        let bw = self.model.wind_input(x);
        let wind_gain = (g1.norm_squared() + (bw.transpose() * g2).norm_squared()).sqrt();
        let phi_v: f64 = (0..9).map(|i| self.m_diag[i] * e[i] * e[i]).sum();
        // Thesis (4.51) with the extensions of the module doc.
        let psi0 = drift + dl_ddelta * d[CHI] + self.wind_bound * wind_gain + phi_v;
        let psi1 = Vector3::new(g[THRUST], g[BANK], g[ATTACK]);
        let norm2 = psi1.norm_squared();
        let v = if psi0 > 0.0 && norm2 > f64::MIN_POSITIVE {
            psi1 * (-psi0 / norm2)
        } else {
            Vector3::zeros()
        };
        let u_ref = Vector3::new(
            reference.rate[THRUST],
            reference.rate[BANK],
            reference.rate[ATTACK],
        );
        let u = u_ref + v;
        let l = self.model.limits();
        let pair = |i: crate::ir::Interval| (i.min, i.max);
        let control = Control::new(
            Envelope::clamp(
                pair(l.thrust_rate_n_per_s),
                pair(l.thrust_n),
                x[THRUST],
                u.x,
            ),
            Envelope::clamp(pair(l.bank_rate_radps), pair(l.bank_rad), x[BANK], u.y),
            Envelope::clamp(
                pair(l.attack_rate_radps),
                pair(l.attack_rad),
                x[ATTACK],
                u.z,
            ),
        );
        AirshipLawOutput {
            control,
            psi0,
            phi_v,
            lyapunov,
        }
    }
}

#[cfg(test)]
mod tests;

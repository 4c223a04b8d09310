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
//!
//! **The smooth step** (the product's default, [`MinNormStep::Smooth`]; `docs/control.md`,
//! "The airship's smooth step"). The cut step (4.54) is the min-norm `v` in the Euclidean norm:
//! where psi1 is small it is large, clamped to the bounds, and its sign follows psi1's, which the
//! step itself flips within one control period; the commanded rates then chatter between their
//! bounds (15-17 sign changes per second). Instead, with `R = R_scale D^-2` the law's own
//! control weight (4.62, `D = diag(u_max)`) and `B = [0; 0; I]` (4.39: `X3' = U`), so that
//! `psi1 = B'Pe` and the LQR control is `-R^-1 psi1`:
//!
//! ```text
//! v = -D^2 psi1 min(psi0 / (psi1' D^2 psi1), c),   c = 1 / (tau lambda_max(D P33 D))
//! ```
//!
//! The first term is the min-norm step in the metric of R (it meets `L' <= -phi_v` as the cut
//! step does, with the least `v'Rv`); the cap `c` makes it, inside the layer, `kappa` times the
//! LQR control, `kappa = R_scale c` (about 6 for the corpus's airships, default R_scale).
//! There `psi1' = P33 v + drift = -c P33 D^2 psi1 + drift`, and `c` is set so that no mode of
//! psi1 decays faster than `tau` = [`AIRSHIP_LAYER_S`]: a control period `h <= tau / 2` then
//! shrinks psi1 without changing its sign. It is a boundary layer on the sliding variable psi1
//! (Slotine & Li, *Applied Nonlinear Control*, 1991, 7.2), whose inside is a scaled LQR law:
//! LQR's gain margin (Safonov & Athans, IEEE TAC 22(2), 1977: any gain in `[1/2, inf)` on every
//! input) keeps the linearisation stable for `kappa >= 1/2`. Outside the layer, far from the
//! reference, the step is large and clamped as the thesis's is, so transients are corrected as
//! fast. The kinematic law's smooth step (`rclf`) cuts its step to the unit ball of the scaled
//! rates instead; on the airship that corrected too late (`docs/control.md`).

use super::rclf::{heading_frame, wrap_angle, Envelope, ErrorFrame, HeadingFrame, MinNormStep};
use crate::model::airship::{Airship, Control, State, ATTACK, BANK, CHI, THRUST};
use crate::model::{Dynamics, WindSample};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

/// `tau`, the time constant of the smooth step's layer, s (module doc): within the layer no
/// mode of psi1 decays faster. Twice the airship's control period (0.05 s), so that a sampled
/// step does not overshoot psi1 = 0. On the generated surveys (48 airship missions of seeds
/// 2310000, 2420000, 2460000) a Newton step on psi1 with 0.05 s, 0.1 s and 0.2 s flew 43, 44
/// and 44 of them to success (`docs/control.md`).
pub const AIRSHIP_LAYER_S: f64 = 0.1;

/// `D = diag(u_max)` (4.62, [`crate::model::airship::ActuatorLimits::rate_magnitudes`]).
fn rate_scale(model: &Airship) -> Vector3<f64> {
    Vector3::from(model.limits().rate_magnitudes())
}

/// The smooth step's cap `c = 1 / (tau lambda_max(D P33 D))` (module doc), `P33` the actuator
/// block of `p`. Infinite (no cap: the min-norm step alone) when that block vanishes, which a
/// stabilising CARE solution with rate limits above zero does not give.
pub fn layer_cap(p: &SMatrix<f64, 9, 9>, model: &Airship) -> f64 {
    let d = Matrix3::from_diagonal(&rate_scale(model));
    let p33 = p.fixed_view::<3, 3>(6, 6).into_owned();
    let lambda_max = (d * p33 * d).symmetric_eigenvalues().max();
    if lambda_max > 0.0 {
        1.0 / (AIRSHIP_LAYER_S * lambda_max)
    } else {
        f64::INFINITY
    }
}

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
    /// The cut step of the thesis, or the smooth one (module doc).
    pub step: MinNormStep,
    /// The smooth step's cap `c` ([`layer_cap`]); unused by the thesis's step.
    pub layer_cap: f64,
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
            match self.step {
                MinNormStep::Thesis => psi1 * (-psi0 / norm2),
                MinNormStep::Smooth => {
                    // The min-norm step in R's metric, capped at the layer (module doc).
                    let d = rate_scale(&self.model);
                    let dir = psi1.component_mul(&d).component_mul(&d);
                    let den = psi1.dot(&dir);
                    if den > f64::MIN_POSITIVE {
                        dir * -(psi0 / den).min(self.layer_cap)
                    } else {
                        Vector3::zeros()
                    }
                }
            }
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

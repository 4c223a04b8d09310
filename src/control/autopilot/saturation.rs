//! The nested saturation of Teel (1992) for a double integrator, scalar or radial.
//!
//! \[T92\] A. R. Teel, "Global stabilization and restricted tracking for multiple integrators
//! with bounded controls", Systems & Control Letters 18(3), 1992. The proof of global
//! stability under `M2 > 2 M1` is in `docs/control.md`, "The nested saturation".

use nalgebra::SVector;

/// Magnitude every error is clamped to before the gains multiply it (m, m/s, rad/s): far beyond
/// any physical value, it only keeps sums of products finite for extreme states (no
/// `inf - inf`). The output does not depend on it for any error below it.
pub(super) const HUGE: f64 = 1e100;

/// The saturation `sat_M(s) = s min(1, M / |s|)` (the identity on the ball of radius M, radial
/// projection outside it; for N > 1 the norm of the result may exceed M by a rounding). For
/// N = 1 it is the clamp to [-M, M], exactly. `s` finite, `M >= 0`.
pub fn saturate<const N: usize>(s: &SVector<f64, N>, level: f64) -> SVector<f64, N> {
    if N == 1 {
        return s.map(|v| v.clamp(-level, level));
    }
    let norm = s.norm();
    if norm <= level {
        *s
    } else {
        s * (level / norm)
    }
}

/// `u = -sat_M2(k_v e' + sat_M1(k_p e))`: the nested saturations of \[T92\] for the double
/// integrator `e'' = u` (per axis, or radially on a vector). Locally `u = -k_v e' - k_p e`, with
/// `k_v = 2 omega`, `k_p = omega^2`: a double pole at `-omega`. Globally asymptotically stable
/// whenever `M2 > 2 M1` (\[T92\]; proof in `docs/control.md`), and `|u| <= M2` always.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NestedSaturation {
    /// `k_p` (1/s^2).
    pub error_gain: f64,
    /// `k_v` (1/s).
    pub rate_gain: f64,
    /// `M1`, the level of the inner saturation (units of `u`).
    pub inner_level: f64,
    /// `M2`, the level of the outer saturation: the bound of `|u|`.
    pub outer_level: f64,
}

impl NestedSaturation {
    /// The law with a double pole at `-bandwidth` and levels `outer_level` and
    /// `outer_level / ratio`; `None` unless the bandwidth and the level are positive and finite
    /// and `ratio > 2` (Teel's condition).
    pub fn new(bandwidth_radps: f64, outer_level: f64, ratio: f64) -> Option<Self> {
        let positive = |v: f64| v.is_finite() && v > 0.0;
        if !(positive(bandwidth_radps) && positive(outer_level) && ratio.is_finite() && ratio > 2.0)
        {
            return None;
        }
        Some(Self {
            error_gain: bandwidth_radps * bandwidth_radps,
            rate_gain: 2.0 * bandwidth_radps,
            inner_level: outer_level / ratio,
            outer_level,
        })
    }

    /// Whether `M2 > 2 M1` (Teel's condition).
    pub fn meets_teel_condition(&self) -> bool {
        self.outer_level > 2.0 * self.inner_level
    }

    /// `u` for an error `e` and its rate `e'` (radial saturations for N > 1).
    pub fn eval<const N: usize>(
        &self,
        error: &SVector<f64, N>,
        rate: &SVector<f64, N>,
    ) -> SVector<f64, N> {
        let e = error.map(|v| v.clamp(-HUGE, HUGE));
        let de = rate.map(|v| v.clamp(-HUGE, HUGE));
        let inner = saturate(&(e * self.error_gain), self.inner_level);
        -saturate(&(de * self.rate_gain + inner), self.outer_level)
    }

    /// The scalar law.
    pub fn eval1(&self, error: f64, rate: f64) -> f64 {
        self.eval(
            &SVector::<f64, 1>::new(error),
            &SVector::<f64, 1>::new(rate),
        )[0]
    }
}

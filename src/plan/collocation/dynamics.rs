//! The kinematic model as the transcription sees it: runtime-sized state and control slices,
//! the right-hand side, its Jacobian and the Hessians of its nonlinear rows.
//!
//! Spatial: `X = [x, y, z, gamma, chi, V]`, `U = [gamma_dot, chi_dot, V_dot]` (thesis 4.24).
//! Planar: `X = [x, y, chi, V]`, `U = [chi_dot, V_dot]` (thesis B.1). In both, the last `nu`
//! states are integrators of the controls and only the position rows are nonlinear, in the
//! `nl` "attitude" states `(gamma, chi, V)` (spatial) or `(chi, V)` (planar).

use crate::model::kinematic::{Kinematic, Planar, RateLimits};
use crate::model::{Dynamics, Linearize, WindSample};
use nalgebra::{Matrix2, Matrix3, SVector, Vector3};

/// Which variant of the kinematic model a leg is flown with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Model {
    Planar,
    Spatial,
}

/// Rate limits are irrelevant to the right-hand side; the models only clamp with them.
const NO_LIMITS: RateLimits = RateLimits {
    climb_rate_radps: (0.0, 0.0),
    turn_rate_radps: (0.0, 0.0),
    accel_mps2: (0.0, 0.0),
};

impl Model {
    pub(crate) fn nx(self) -> usize {
        match self {
            Model::Planar => 4,
            Model::Spatial => 6,
        }
    }
    pub(crate) fn nu(self) -> usize {
        match self {
            Model::Planar => 2,
            Model::Spatial => 3,
        }
    }
    /// Number of position rows (the nonlinear ones) = index of the first attitude state.
    pub(crate) fn npos(self) -> usize {
        self.nx() - self.nu()
    }

    /// `f(X, U, W)` into `out` (thesis 4.24 / B.1), through the crate's models.
    pub(crate) fn f(self, x: &[f64], u: &[f64], w: &Vector3<f64>, out: &mut [f64]) {
        let wind = WindSample::steady(*w);
        match self {
            Model::Spatial => {
                let d = Kinematic { limits: NO_LIMITS }.derivative(
                    &SVector::<f64, 6>::from_column_slice(x),
                    &SVector::<f64, 3>::from_column_slice(u),
                    &wind,
                );
                out.copy_from_slice(d.as_slice());
            }
            Model::Planar => {
                let d = Planar { limits: NO_LIMITS }.derivative(
                    &SVector::<f64, 4>::from_column_slice(x),
                    &SVector::<f64, 2>::from_column_slice(u),
                    &wind,
                );
                out.copy_from_slice(d.as_slice());
            }
        }
    }

    /// The nonzero block of `df/dX`: rows `0..npos`, columns `npos..nx`, row-major into `out`
    /// (length `npos * nu`). `df/dU = [0; I]` is implicit. (Thesis 4.29.)
    pub(crate) fn jac(self, x: &[f64], out: &mut [f64]) {
        let np = self.npos();
        let nu = self.nu();
        let wind = WindSample::calm();
        match self {
            Model::Spatial => {
                let (a, _) = Kinematic { limits: NO_LIMITS }.jacobians(
                    &SVector::<f64, 6>::from_column_slice(x),
                    &SVector::<f64, 3>::zeros(),
                    &wind,
                );
                for r in 0..np {
                    for c in 0..nu {
                        out[r * nu + c] = a[(r, np + c)];
                    }
                }
            }
            Model::Planar => {
                let (a, _) = Planar { limits: NO_LIMITS }.jacobians(
                    &SVector::<f64, 4>::from_column_slice(x),
                    &SVector::<f64, 2>::zeros(),
                    &wind,
                );
                for r in 0..np {
                    for c in 0..nu {
                        out[r * nu + c] = a[(r, np + c)];
                    }
                }
            }
        }
    }

    /// `sum_r y_r d2 f_r / dA2` over the position rows r, A the attitude states: a symmetric
    /// `nu x nu` block (row-major into `out`). Second derivatives of 4.24's position rows:
    /// `x' = V c_chi c_gamma`, `y' = V s_chi c_gamma`, `z' = V s_gamma`.
    pub(crate) fn weighted_hessian(self, x: &[f64], y: &[f64], out: &mut [f64]) {
        match self {
            Model::Spatial => {
                let (sg, cg) = x[3].sin_cos();
                let (sc, cc) = x[4].sin_cos();
                let v = x[5];
                // d2 x'/d(gamma, chi, V)2
                let hx = Matrix3::new(
                    -v * cc * cg,
                    v * sc * sg,
                    -cc * sg,
                    v * sc * sg,
                    -v * cc * cg,
                    -sc * cg,
                    -cc * sg,
                    -sc * cg,
                    0.0,
                );
                let hy = Matrix3::new(
                    -v * sc * cg,
                    -v * cc * sg,
                    -sc * sg,
                    -v * cc * sg,
                    -v * sc * cg,
                    cc * cg,
                    -sc * sg,
                    cc * cg,
                    0.0,
                );
                let hz = Matrix3::new(-v * sg, 0.0, cg, 0.0, 0.0, 0.0, cg, 0.0, 0.0);
                let h = hx * y[0] + hy * y[1] + hz * y[2];
                for r in 0..3 {
                    for c in 0..3 {
                        out[r * 3 + c] = h[(r, c)];
                    }
                }
            }
            Model::Planar => {
                let (sc, cc) = x[2].sin_cos();
                let v = x[3];
                let hx = Matrix2::new(-v * cc, -sc, -sc, 0.0);
                let hy = Matrix2::new(-v * sc, cc, cc, 0.0);
                let h = hx * y[0] + hy * y[1];
                for r in 0..2 {
                    for c in 0..2 {
                        out[r * 2 + c] = h[(r, c)];
                    }
                }
            }
        }
    }
}

//! Robust control Lyapunov function (RCLF) tracking laws (thesis chapter 4): the pointwise
//! min-norm law of Freeman & Kokotovic (thesis 4.23) applied to the kinematic vehicle (4.30),
//! with a gain schedule over operating points.
//!
//! Symbols, mapped once: tracking error `e = X - X_ref` (heading error wrapped to (-pi, pi]);
//! Lyapunov function `L = 1/2 e' P e` with P from the Riccati equation (4.26) at an operating
//! point; `grad L = P e`, split into its position part `g_p` (rows x, y, z) and its control part
//! `g_u` (rows gamma, chi, V, which `u` drives directly); `phi_v = e' M e` the desired
//! negativity (4.33). With the error dynamics
//!
//! ```text
//! e_p' = V_air(X) + W - p_ref'        e_u' = u - u_ref
//! L'   = g_p . (V_air(X) - p_ref') + g_p . W + g_u . (u - u_ref)
//! ```
//!
//! and an unknown wind bounded by `|W| <= w_max`, the worst case of `L' + phi_v` over the wind is
//! `psi0 + psi1 . v` with `v = u - u_ref` and
//!
//! ```text
//! psi0 = g_p . (V_air(X) - p_ref') + w_max |g_p| + phi_v        psi1 = g_u
//! v    = -psi0 psi1 / |psi1|^2   if psi0 > 0,   0 otherwise       (thesis 4.23, 4.30)
//! u    = sat(u_ref + v)
//! ```
//!
//! The thesis stabilises constant references (u_ref = 0, p_ref' along the reference); the
//! feed-forward `u_ref` and the reference velocity `p_ref'` extend it to curved references.
//! `psi1 = 0` with `psi0 > 0` means no control direction lowers L: `v = 0` (no division).
//!
//! Three more extensions (derived in `docs/control.md`): the known (forecast) wind `W_k` is fed
//! forward (`V_air + W_k` in psi0, and the reference's gamma, chi, V taken through the air),
//! `w_max` then bounding only the unknown rest; P may be scheduled on the vehicle's heading
//! ([`ErrorFrame::Heading`]: rotated to it, exact for the kinematic linearisation, and held
//! fixed within each evaluation, so the law never turns merely to re-frame the error); the path
//! angle and speed are kept inside their limits ([`Envelope`]).

use crate::model::kinematic::RateLimits;
use nalgebra::{SMatrix, SVector, Vector3};
use std::f64::consts::{PI, TAU};

/// The 6x6 Riccati solution of one operating point.
pub type Gain6 = SMatrix<f64, 6, 6>;

/// A scheduling point: (gamma, chi, V) and its Lyapunov matrix P.
#[derive(Debug, Clone, PartialEq)]
pub struct ScheduledGain {
    pub path_angle_rad: f64,
    pub heading_rad: f64,
    pub speed_mps: f64,
    pub p: Gain6,
}

/// Wraps an angle to (-pi, pi].
pub fn wrap_angle(a: f64) -> f64 {
    let w = (a + PI).rem_euclid(TAU) - PI;
    if w <= -PI {
        w + TAU
    } else {
        w
    }
}

/// Distance between configurations for the schedule: each difference scaled by its range,
/// `d^2 = (dgamma / gamma_span)^2 + (wrap(dchi) / pi)^2 + (dV / V_span)^2`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScheduleMetric {
    /// Width of the path-angle limits (rad); 1 for a planar mission.
    pub path_angle_span_rad: f64,
    /// Width of the speed limits (m/s).
    pub speed_span_mps: f64,
}

impl ScheduleMetric {
    pub fn distance(&self, a: (f64, f64, f64), b: (f64, f64, f64)) -> f64 {
        let dg = (a.0 - b.0) / self.path_angle_span_rad;
        let dc = wrap_angle(a.1 - b.1) / PI;
        let dv = (a.2 - b.2) / self.speed_span_mps;
        (dg * dg + dc * dc + dv * dv).sqrt()
    }
}

/// Operating points with their gains; the active one is the nearest to the reference's
/// current (gamma, chi, V) in [`ScheduleMetric`] (the first on ties).
#[derive(Debug, Clone, PartialEq)]
pub struct GainSchedule {
    pub points: Vec<ScheduledGain>,
    pub metric: ScheduleMetric,
}

impl GainSchedule {
    /// Index of the active point for a reference configuration; `None` for an empty schedule.
    pub fn active(&self, path_angle_rad: f64, heading_rad: f64, speed_mps: f64) -> Option<usize> {
        let here = (path_angle_rad, heading_rad, speed_mps);
        self.points
            .iter()
            .map(|g| {
                self.metric
                    .distance(here, (g.path_angle_rad, g.heading_rad, g.speed_mps))
            })
            .enumerate()
            .fold(None, |best: Option<(usize, f64)>, (i, d)| match best {
                Some((_, bd)) if bd <= d => best,
                _ => Some((i, d)),
            })
            .map(|(i, _)| i)
    }
}

/// Operating points chosen automatically along a reference when the mission gives none:
/// greedy farthest-point sampling of the reference's (gamma, chi, V) in the schedule metric,
/// starting from the first sample, adding the sample farthest from the chosen set until
/// `max_points` are chosen or every sample is within `radius` of one.
pub fn choose_operating_points(
    samples: &[(f64, f64, f64)],
    metric: &ScheduleMetric,
    max_points: usize,
    radius: f64,
) -> Vec<(f64, f64, f64)> {
    let Some(first) = samples.first() else {
        return Vec::new();
    };
    let mut chosen = vec![*first];
    let mut nearest: Vec<f64> = samples
        .iter()
        .map(|s| metric.distance(*s, *first))
        .collect();
    while chosen.len() < max_points {
        let Some((i, d)) = nearest
            .iter()
            .copied()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(&b.1))
        else {
            break;
        };
        if d <= radius {
            break;
        }
        chosen.push(samples[i]);
        for (k, s) in samples.iter().enumerate() {
            nearest[k] = nearest[k].min(metric.distance(*s, samples[i]));
        }
    }
    chosen
}

/// The reference at one instant: its state, its angle and speed rates (feed-forward) and its
/// ground velocity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference {
    pub state: SVector<f64, 6>,
    pub rates: SVector<f64, 3>,
    pub ground_velocity_mps: Vector3<f64>,
}

/// What one evaluation of the law computed (for traces and tests).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LawOutput {
    /// The saturated control `[gamma_dot, chi_dot, V_dot]`.
    pub control: SVector<f64, 3>,
    pub psi0: f64,
    /// `phi_v = e' M e`, the decrease rate of L the law asks for.
    pub phi_v: f64,
    /// Index of the active operating point.
    pub active: usize,
    /// `L = 1/2 e' P e`.
    pub lyapunov: f64,
}

/// The state limits the law keeps the vehicle in: path angle and speed (Table 4.1's first two
/// rows). The kinematic model integrates any rate, so without them a strong gust can drive the
/// path angle through a loop or the speed below zero.
///
/// Enforced on the rates as a first-order barrier (a choice, not from the thesis): with
/// `k =` [`Envelope::BARRIER_RATE_PER_S`], `gamma_dot` is clamped to
/// `[k (gamma_min - gamma), k (gamma_max - gamma)]` on top of its own limits, and likewise
/// `V_dot`, so the state approaches a bound at most exponentially and never crosses it (and a
/// state outside is brought back).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Envelope {
    pub path_angle_rad: (f64, f64),
    pub speed_mps: (f64, f64),
}

impl Envelope {
    /// `k`, 1/s: within (rate limit / k) of a bound the allowed rate shrinks. 2 /s keeps the
    /// full 10 deg/s climb rate of Table 4.1 until 5 deg from the path-angle bound, and `k dt`
    /// stays below 1 (no overshoot) for control periods up to 0.5 s.
    pub const BARRIER_RATE_PER_S: f64 = 2.0;

    /// From the mission's limits; a planar mission keeps the path angle at 0.
    pub fn from_limits(limits: &crate::ir::Limits) -> Self {
        Envelope {
            path_angle_rad: limits
                .vertical
                .map_or((0.0, 0.0), |v| (v.path_angle_rad.min, v.path_angle_rad.max)),
            speed_mps: (limits.speed_mps.min, limits.speed_mps.max),
        }
    }

    /// Whether the envelope holds the path angle at zero: a planar mission (no vertical
    /// limits), flown at one altitude its law does not correct.
    pub fn is_planar(&self) -> bool {
        let (lo, hi) = self.path_angle_rad;
        hi <= lo
    }

    /// `u` clamped to `rate` and to the barrier of `bound` at `value` (also used for the
    /// airship's actuator states).
    pub(crate) fn clamp(rate: (f64, f64), bound: (f64, f64), value: f64, u: f64) -> f64 {
        let k = Self::BARRIER_RATE_PER_S;
        // lo <= hi whenever rate.0 <= rate.1 and bound.0 <= bound.1.
        let lo = rate.0.max(k * (bound.0 - value)).min(rate.1);
        let hi = rate.1.min(k * (bound.1 - value)).max(rate.0);
        u.clamp(lo, hi)
    }
}

/// The kinematic RCLF tracking law (thesis 4.30) with a gain schedule.
#[derive(Debug, Clone, PartialEq)]
pub struct KinematicRclf {
    pub schedule: GainSchedule,
    /// Diagonal of M in `phi_v = e' M e` (thesis 4.33).
    pub m_diag: SVector<f64, 6>,
    /// Bound of the unknown part of the wind (what the known wind does not say), m/s (`w_max`).
    pub wind_bound_mps: f64,
    pub limits: RateLimits,
    pub envelope: Envelope,
    pub frame: ErrorFrame,
    pub step: MinNormStep,
}

/// How the law turns `psi0` and `psi1` into the correction `v` (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MinNormStep {
    /// The thesis's pointwise min-norm step (4.23) with the worst-case wind term
    /// `w_max |g_p|`: discontinuous where `g_p` or `psi1` vanishes, so in steady flight the
    /// commanded rates flip between their bounds from one control period to the next (the
    /// thesis-reproduction mode, `control rclf { law thesis }`).
    Thesis,
    /// The product's default: the same step made continuous (`docs/control.md`, "Smooth
    /// commands"). The worst-case wind term gets a boundary layer (Slotine & Li, *Applied
    /// Nonlinear Control*, 1991, 7.2: `sign` replaced by a saturation of width `Phi`),
    /// `w_max |g_p| min(1, |g_p| / Phi)` with `Phi` the gradient of a
    /// [`BOUNDARY_LAYER_M`] position error, so that near the reference psi0 is quadratic in
    /// the error and the step linear in it; and the min-norm step is taken on the controls
    /// scaled by their bounds, `g^ = psi1 * u_max` (per component),
    /// `w^ = -g^ min(psi0 / |g^|, 1) / |g^|`, `v = u_max * w^`: the min-norm step in that
    /// metric where it is within the bounds, cut to the unit ball (keeping its direction)
    /// where it is not, instead of clamped per component. The airship's law makes its step
    /// smooth its own way ([`crate::control::airship`], module doc).
    #[default]
    Smooth,
}

/// Width of the smooth law's boundary layer, as a position error, m: inside it the law no
/// longer asks for the worst-case wind's full correction, so the error is held to about this
/// size (a tenth of the default inspection accuracy) instead of being chattered to zero.
/// Inside it the correction grows linearly with the error. On the generated missions of
/// `bench/flights.sh` (seeds 1300000-1300059) 0.3 m flew two missions fewer to success and
/// lowered the chatter figure by a third: what remains is not the layer's (docs/control.md).
pub const BOUNDARY_LAYER_M: f64 = 0.03;

/// Time constant of the smooth law's sliding layer, s: within it the scaled step is
/// `w^ = -g^ / delta` instead of the unit vector `-g^ / |g^|`, and `delta` is set so that no
/// mode of `g^` decays faster than this ([`sliding_layer`]). Any control period up to half of it
/// then decays `g^` without changing its sign from one period to the next: the step's bang-bang
/// flip at `g^ = 0` is gone. 0.2 s is faster than every closed-loop pole of the thesis's gains
/// (-0.25 to -1.06 /s, docs/control.md) and twice the slowest control period we fly (0.1 s).
pub const SLIDING_LAYER_S: f64 = 0.2;

/// `delta`, the width of the sliding layer on `g^ = D psi1` (`D = diag(u_max)`, psi1 the
/// gradient of L in (gamma, chi, V)). Inside the layer `v = D w^ = -D^2 psi1 / delta`, and since
/// the controls are the rates of (gamma, chi, V), `d(g^)/dt = -(D P_uu D) g^ / delta` plus the
/// drift (P_uu the (gamma, chi, V) block of P; the heading frame's rotation leaves it alone): a
/// boundary layer on the sliding variable psi1 (Slotine & Li, *Applied Nonlinear Control*,
/// 1991, 7.2), whose width they set by the bandwidth the loop can carry. Here `delta =`
/// [`SLIDING_LAYER_S`] `|D P_uu D|_F`: the Frobenius norm bounds the largest eigenvalue, so every
/// mode decays at most at `1 / SLIDING_LAYER_S`, and a forward-Euler period `h` multiplies it by
/// `1 - h lambda / delta >= 1 - h / SLIDING_LAYER_S > 0`.
fn sliding_layer(p: &SMatrix<f64, 6, 6>, scale: &Vector3<f64>) -> f64 {
    let mut sum = 0.0;
    for i in 0..3 {
        for j in 0..3 {
            let d = scale[i] * p[(3 + i, 3 + j)] * scale[j];
            sum += d * d;
        }
    }
    SLIDING_LAYER_S * sum.sqrt()
}

/// The frame the position error is measured in by L.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ErrorFrame {
    /// `L = 1/2 e'Pe` with P as solved at the operating point: the thesis's law (4.25, 4.30).
    Fixed,
    /// P rotated about the vertical from the operating point's heading to the vehicle's
    /// (module doc): the default. The kinematic law schedules P on the heading: the rotation
    /// `delta` is held at its value of the evaluation, and `L' <= -phi_v` holds at that
    /// `delta`. Differentiating L through `delta` as well would put `dL/d(delta)` into psi1's
    /// heading component, and the min-norm step would then lower L by turning the frame (P
    /// weighs along- and cross-track error differently) instead of closing the error: under the
    /// line scenario's second gust the vehicle flew a full extra loop (docs/control.md). The
    /// airship law differentiates it, since there the heading is not a control.
    #[default]
    Heading,
}

impl ErrorFrame {
    /// `delta`, the rotation of P from the operating point's heading to the vehicle's (0 in the
    /// fixed frame).
    pub(crate) fn rotation(self, heading_rad: f64, operating_heading_rad: f64) -> f64 {
        match self {
            ErrorFrame::Fixed => 0.0,
            ErrorFrame::Heading => wrap_angle(heading_rad - operating_heading_rad),
        }
    }
}

impl KinematicRclf {
    /// The control for state `x` tracking `reference`, with `known_wind_mps` the wind the law
    /// is told (the forecast at the vehicle: fed forward; [`Self::wind_bound_mps`] bounds the
    /// rest); `None` only for an empty schedule.
    pub fn control(
        &self,
        x: &SVector<f64, 6>,
        reference: &Reference,
        known_wind_mps: &Vector3<f64>,
    ) -> Option<LawOutput> {
        let r = &reference.state;
        let active = self.schedule.active(r[3], r[4], r[5])?;
        let point = &self.schedule.points[active];
        let e = tracking_error(x, reference, known_wind_mps);
        // The quadratic form: `P` as solved (Fixed), or rotated to the vehicle's heading
        // (Heading, module doc): `L = 1/2 e~' P e~` with `e~ = T(delta)' e`, delta held.
        let delta = self.frame.rotation(x[4], point.heading_rad);
        let HeadingFrame {
            gradient: grad,
            lyapunov,
            ..
        } = heading_frame(&point.p, &e, delta);
        let g_p = Vector3::new(grad[0], grad[1], grad[2]);
        let g_u = Vector3::new(grad[3], grad[4], grad[5]);
        let (sg, cg) = x[3].sin_cos();
        let (sc, cc) = x[4].sin_cos();
        let v_air = Vector3::new(cc * cg, sc * cg, sg) * x[5];
        let phi_v: f64 = (0..6).map(|i| self.m_diag[i] * e[i] * e[i]).sum();
        // Thesis (4.23) with psi0, psi1 of (4.30) extended to a moving reference (module doc).
        let robust = match self.step {
            MinNormStep::Thesis => self.wind_bound_mps * g_p.norm(),
            MinNormStep::Smooth => {
                // Phi: |g_p| of a BOUNDARY_LAYER_M error along the stiffest position axis.
                let p = &point.p;
                let phi = BOUNDARY_LAYER_M * p[(0, 0)].max(p[(1, 1)]).max(p[(2, 2)]);
                let g = g_p.norm();
                self.wind_bound_mps * g * if g < phi { g / phi } else { 1.0 }
            }
        };
        let psi0 =
            g_p.dot(&(v_air + known_wind_mps - reference.ground_velocity_mps)) + robust + phi_v;
        let v = if psi0 <= 0.0 {
            Vector3::zeros()
        } else {
            match self.step {
                MinNormStep::Thesis => {
                    let norm2 = g_u.norm_squared();
                    if norm2 > f64::MIN_POSITIVE {
                        g_u * (-psi0 / norm2)
                    } else {
                        Vector3::zeros()
                    }
                }
                MinNormStep::Smooth => {
                    // The min-norm step in the bound-scaled controls, cut to the unit ball,
                    // and linear in g^ within the sliding layer |g^| < delta (module doc).
                    let scale = Vector3::from(u_max(&self.limits));
                    let g = g_u.component_mul(&scale);
                    let norm2 = g.norm_squared();
                    if norm2 > f64::MIN_POSITIVE {
                        let norm = norm2.sqrt();
                        let delta = sliding_layer(&point.p, &scale);
                        let w = g * -(psi0 / norm2).min(1.0 / norm.max(delta));
                        w.component_mul(&scale)
                    } else {
                        Vector3::zeros()
                    }
                }
            }
        };
        let u = reference.rates + SVector::<f64, 3>::new(v.x, v.y, v.z);
        let l = &self.limits;
        let env = &self.envelope;
        let control = SVector::<f64, 3>::new(
            Envelope::clamp(l.climb_rate_radps, env.path_angle_rad, x[3], u[0]),
            u[1].clamp(l.turn_rate_radps.0, l.turn_rate_radps.1),
            Envelope::clamp(l.accel_mps2, env.speed_mps, x[5], u[2]),
        );
        Some(LawOutput {
            control,
            psi0,
            phi_v,
            active,
            lyapunov,
        })
    }
}

/// `e = X - X_ref` with the heading error wrapped, against the reference's path angle, heading
/// and speed through the air: the ones whose ground velocity is the reference's in the known
/// wind (when that is a real airspeed). The error vanishes where the vehicle flies the
/// reference in that wind.
fn tracking_error(
    x: &SVector<f64, 6>,
    reference: &Reference,
    known_wind_mps: &Vector3<f64>,
) -> SVector<f64, 6> {
    let mut r = reference.state;
    let air = reference.ground_velocity_mps - known_wind_mps;
    let air_speed = air.norm();
    if air_speed > 1e-3 && known_wind_mps.norm() > 0.0 {
        r[3] = (air.z / air_speed).clamp(-1.0, 1.0).asin();
        r[4] = r[4] + wrap_angle(air.y.atan2(air.x) - r[4]);
        r[5] = air_speed;
    }
    let mut e = x - r;
    e[4] = wrap_angle(e[4]);
    e
}

/// `L = 1/2 e~' P e~` with `e~ = T(delta)' e`, T the rotation by `delta` of the (x, y) rows
/// (indices 0 and 1): its value, its gradient in `e` at fixed delta, and `dL/d(delta)`.
pub(crate) struct HeadingFrame<const N: usize> {
    pub gradient: SVector<f64, N>,
    pub dl_ddelta: f64,
    pub lyapunov: f64,
}

pub(crate) fn heading_frame<const N: usize>(
    p: &SMatrix<f64, N, N>,
    e: &SVector<f64, N>,
    delta: f64,
) -> HeadingFrame<N> {
    let (sd, cd) = delta.sin_cos();
    let mut et = *e;
    et[0] = cd * e[0] + sd * e[1];
    et[1] = -sd * e[0] + cd * e[1];
    let gt = p * et;
    let mut gradient = gt;
    gradient[0] = cd * gt[0] - sd * gt[1];
    gradient[1] = sd * gt[0] + cd * gt[1];
    // d e~ / d delta = (e~y, -e~x) on the rotated rows, so dL/d(delta) = G~x e~y - G~y e~x.
    HeadingFrame {
        gradient,
        dl_ddelta: gt[0] * et[1] - gt[1] * et[0],
        lyapunov: 0.5 * et.dot(&gt),
    }
}

/// `R = R_scale diag(1 / u_max^2)` (thesis 4.32 / 4.62), `u_max` one entry per control.
pub fn r_weights(r_scale: f64, u_max: &[f64]) -> nalgebra::DMatrix<f64> {
    nalgebra::DMatrix::from_fn(u_max.len(), u_max.len(), |i, j| {
        if i == j {
            r_scale / (u_max[i] * u_max[i])
        } else {
            0.0
        }
    })
}

/// The state rows and control columns the kinematic law is solved on: all of them, or for a
/// planar mission x, y, chi, V and chi', V' (thesis B.1).
pub fn kinematic_indices(planar: bool) -> (&'static [usize], &'static [usize]) {
    if planar {
        (&[0, 1, 4, 5], &[1, 2])
    } else {
        (&[0, 1, 2, 3, 4, 5], &[0, 1, 2])
    }
}

/// `u_max` of the kinematic controls `controls` (indices into gamma', chi', V').
pub fn kinematic_u_max(limits: &RateLimits, controls: &[usize]) -> Vec<f64> {
    let all = u_max(limits);
    controls.iter().map(|&k| all[k]).collect()
}

/// Largest magnitude of each control bound, `u_max` of thesis (4.32).
fn u_max(limits: &RateLimits) -> [f64; 3] {
    let m = |(lo, hi): (f64, f64)| lo.abs().max(hi.abs());
    [
        m(limits.climb_rate_radps),
        m(limits.turn_rate_radps),
        m(limits.accel_mps2),
    ]
}

/// Why a gain schedule could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SynthesisError {
    #[error("operating point {index}: {source}")]
    Riccati {
        index: usize,
        #[source]
        source: super::riccati::RiccatiError,
    },
    #[error("a control limit is zero ({which}): R = R_scale diag(1/u_max^2) is undefined")]
    ZeroControlLimit { which: &'static str },
    #[error("Q and M need {expected} diagonal entries for this law, found {found}")]
    WrongSize { expected: usize, found: usize },
    #[error("the airship cannot fly steadily at the operating point: {0}")]
    Trim(#[from] crate::model::airship::TrimError),
    #[error("the mission's vehicle is not an airship")]
    NotAnAirship,
}

/// P at each operating point from the CARE (thesis 4.26) on the kinematic linearisation (4.29),
/// `Q = diag(q_diag)`, `R = r_scale diag(1 / u_max^2)` (thesis 4.31-4.32).
pub fn kinematic_schedule(
    points: &[(f64, f64, f64)],
    q_diag: &[f64],
    r_scale: f64,
    limits: &RateLimits,
    metric: ScheduleMetric,
) -> Result<GainSchedule, SynthesisError> {
    use crate::model::kinematic::Kinematic;
    use crate::model::{Linearize, WindSample};
    use nalgebra::DMatrix;
    if q_diag.len() != 6 {
        return Err(SynthesisError::WrongSize {
            expected: 6,
            found: q_diag.len(),
        });
    }
    let umax = u_max(limits);
    // A planar mission (no climb rate): P of the planar model (thesis B.1, states x, y, chi,
    // V and controls chi', V'), embedded with zero z and gamma rows and columns, so that L
    // ignores the altitude and path angle the planar flight holds fixed and psi1 never asks
    // for a climb.
    let planar = umax[0] == 0.0;
    for (value, which) in umax.iter().zip(["climb_rate", "turn_rate", "accel"]) {
        if *value <= 0.0 && !(planar && which == "climb_rate") {
            return Err(SynthesisError::ZeroControlLimit { which });
        }
    }
    let (kept, controls) = kinematic_indices(planar);
    let model = Kinematic { limits: *limits };
    let q = DMatrix::from_fn(kept.len(), kept.len(), |i, j| {
        if i == j {
            q_diag[kept[i]]
        } else {
            0.0
        }
    });
    let r = r_weights(r_scale, &kinematic_u_max(limits, controls));
    let mut out = Vec::with_capacity(points.len());
    for (index, &(gamma, chi, v)) in points.iter().enumerate() {
        let x = SVector::<f64, 6>::new(0.0, 0.0, 0.0, gamma, chi, v);
        let (a, b) = model.jacobians(&x, &SVector::zeros(), &WindSample::calm());
        let a = DMatrix::from_fn(kept.len(), kept.len(), |i, j| a[(kept[i], kept[j])]);
        let b = DMatrix::from_fn(kept.len(), controls.len(), |i, j| b[(kept[i], controls[j])]);
        let sol = super::riccati::solve_care(&a, &b, &q, &r)
            .map_err(|source| SynthesisError::Riccati { index, source })?;
        let mut p = Gain6::zeros();
        for (i, &ki) in kept.iter().enumerate() {
            for (j, &kj) in kept.iter().enumerate() {
                p[(ki, kj)] = sol.p[(i, j)];
            }
        }
        out.push(ScheduledGain {
            path_angle_rad: gamma,
            heading_rad: chi,
            speed_mps: v,
            p,
        });
    }
    Ok(GainSchedule {
        points: out,
        metric,
    })
}

#[cfg(test)]
mod tests;

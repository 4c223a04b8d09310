//! The tracking laws of a mission, from the IR: the kinematic law (its gain schedule, one
//! Riccati solve per operating point, the wind bound it rejects, its rate limits and state
//! envelope) and the airship's 9-state law.

use super::airship::{layer_cap, AirshipRclf};
use super::rclf::{
    choose_operating_points, kinematic_schedule, r_weights, Envelope, ErrorFrame, KinematicRclf,
    MinNormStep, ScheduleMetric, SynthesisError,
};
use super::riccati::solve_care;
use crate::ir::{ControlLaw, Mission, VehicleKind};
use crate::model::airship::envelope;
use crate::model::kinematic::RateLimits;
use crate::model::{Linearize, WindSample};
use nalgebra::{DMatrix, DVector, SMatrix, SVector, Vector3};

/// Most operating points chosen automatically along a reference.
pub const AUTO_MAX_POINTS: usize = 8;

/// A reference sample within this schedule distance of a chosen point needs no point of its
/// own: 0.125 is 22.5 deg of heading alone (eight points cover a full turn).
pub const AUTO_RADIUS: f64 = 0.125;

/// The schedule metric of a mission: the widths of its path-angle (1 rad for a planar mission)
/// and speed limits.
pub fn metric(mission: &Mission) -> ScheduleMetric {
    let limits = &mission.limits;
    ScheduleMetric {
        path_angle_span_rad: limits
            .vertical
            .map_or(1.0, |v| v.path_angle_rad.max - v.path_angle_rad.min)
            .max(f64::EPSILON),
        speed_span_mps: (limits.speed_mps.max - limits.speed_mps.min).max(f64::EPSILON),
    }
}

/// Smallest bound of the unknown wind, m/s: the thesis's psi0 (4.30) adds `|grad_p L|`, a bound
/// of 1 m/s, to a law that knows no wind.
pub const MIN_WIND_BOUND_MPS: f64 = 1.0;

/// The unknown wind the law is designed to reject, `w_max` of psi0. The law is told the
/// forecast (it is fed forward); what it is not told is the gusts, whose timing is unknown but
/// whose strength the mission declares: `w_max` is the strongest gust's peak times the largest
/// Venturi factor, and at least [`MIN_WIND_BOUND_MPS`].
pub fn wind_bound_mps(mission: &Mission) -> f64 {
    gust_bound(mission, |g| g.peak_mps.norm())
}

/// The largest of `size` over the declared gusts, times the largest Venturi factor, at least
/// [`MIN_WIND_BOUND_MPS`].
fn gust_bound(mission: &Mission, size: impl Fn(&crate::ir::Gust) -> f64) -> f64 {
    let gust = mission.wind.gusts.iter().map(size).fold(0.0, f64::max);
    let venturi = mission
        .wind
        .venturi
        .iter()
        .map(|v| v.factor)
        .fold(1.0, f64::max);
    (gust * venturi).max(MIN_WIND_BOUND_MPS)
}

/// The kinematic RCLF law of `mission` (thesis 4.30): operating points from its
/// `control rclf { operating_point ... }`, or, when it gives none, chosen along `reference`
/// (its (gamma, chi, V) samples) by [`choose_operating_points`] with [`AUTO_MAX_POINTS`] and
/// [`AUTO_RADIUS`].
pub fn kinematic_law(
    mission: &Mission,
    reference: &[(f64, f64, f64)],
) -> Result<KinematicRclf, SynthesisError> {
    let control = &mission.control;
    let metric = metric(mission);
    let points: Vec<(f64, f64, f64)> = if control.operating_points.is_empty() {
        choose_operating_points(reference, &metric, AUTO_MAX_POINTS, AUTO_RADIUS)
    } else {
        control
            .operating_points
            .iter()
            .map(|o| (o.path_angle_rad, o.heading_rad, o.speed_mps))
            .collect()
    };
    if control.m_diag.len() != 6 {
        return Err(SynthesisError::WrongSize {
            expected: 6,
            found: control.m_diag.len(),
        });
    }
    let limits = RateLimits::from_limits(&mission.limits);
    let schedule = kinematic_schedule(&points, &control.q_diag, control.r_scale, &limits, metric)?;
    Ok(KinematicRclf {
        schedule,
        m_diag: SVector::<f64, 6>::from_column_slice(&control.m_diag),
        wind_bound_mps: wind_bound_mps(mission),
        limits,
        envelope: Envelope::from_limits(&mission.limits),
        frame: ErrorFrame::default(),
        step: match control.law {
            ControlLaw::Thesis => MinNormStep::Thesis,
            ControlLaw::Product => MinNormStep::Smooth,
        },
    })
}

/// The bound of the unknown `[W; W']` the airship law rejects (m/s and m/s^2 stacked): for each
/// declared gust of peak `g` over `d` seconds, the 1-cos profile's peak velocity `|g|` and
/// peak rate `pi |g| / d`, stacked; the largest, times the largest Venturi factor, at least
/// [`MIN_WIND_BOUND_MPS`].
pub fn airship_wind_bound(mission: &Mission) -> f64 {
    gust_bound(mission, |g| {
        let peak = g.peak_mps.norm();
        peak.hypot(std::f64::consts::PI * peak / g.duration_s)
    })
}

/// `u_max` of the airship's virtual controls (T', sigma', alpha'): the largest magnitude of
/// each actuator rate limit (thesis 4.62).
pub fn airship_u_max(ir: &crate::ir::Airship) -> [f64; 3] {
    crate::model::airship::ActuatorLimits::of(ir).rate_magnitudes()
}

/// Where the airship law is linearised: the mission's first operating point, else level flight
/// at the cruise speed (`model::airship::envelope::cruise_speed_mps`, the one the airship is
/// ballasted for and trims at zero attack) on the heading `heading_rad`.
pub fn airship_operating_point(mission: &Mission, heading_rad: f64) -> (f64, f64, f64) {
    mission.control.operating_points.first().map_or(
        (0.0, heading_rad, envelope::cruise_speed_mps(mission)),
        |o| (o.path_angle_rad, o.heading_rad, o.speed_mps),
    )
}

/// The airship RCLF law of `mission` (thesis 4.49-4.54) at one operating point: the mission's
/// first `operating_point`, or level flight at the cruise speed on `fallback`'s heading
/// ([`airship_operating_point`]). The model is the mission's airship statically heavy by its
/// zero-incidence lift at the cruise speed (`envelope::ballasted`: with neutral buoyancy its heading is uncontrollable at a
/// wings-level trim, `docs/control.md`), trimmed there in calm air and linearised (4.55-4.60);
/// `Q = diag(q_diag)` (4.61), `R = R_scale diag(1/u_max^2)` with `u_max` the actuator rate
/// limits (4.62).
pub fn airship_law(
    mission: &Mission,
    fallback: (f64, f64, f64),
) -> Result<AirshipRclf, SynthesisError> {
    let VehicleKind::Airship(ir) = &mission.vehicle.kind else {
        return Err(SynthesisError::NotAnAirship);
    };
    let control = &mission.control;
    for len in [control.q_diag.len(), control.m_diag.len()] {
        if len != 9 {
            return Err(SynthesisError::WrongSize {
                expected: 9,
                found: len,
            });
        }
    }
    let (gamma, chi, v) = airship_operating_point(mission, fallback.1);
    // Ballasted for the mission's cruise speed, whatever the operating point (one airship for
    // every tour and re-plan).
    let model = envelope::ballasted(ir, envelope::cruise_speed_mps(mission));
    let calm = WindSample::calm();
    let x = model.trim_state(&Vector3::zeros(), gamma, chi, v, &calm)?;
    let (a, b) = model.jacobians(&x, &SVector::zeros(), &calm);
    let umax = airship_u_max(ir);
    for (value, which) in umax.iter().zip(["thrust_rate", "bank_rate", "attack_rate"]) {
        if *value <= 0.0 {
            return Err(SynthesisError::ZeroControlLimit { which });
        }
    }
    let q = DMatrix::from_diagonal(&DVector::from_column_slice(&control.q_diag));
    let r = r_weights(control.r_scale, &umax);
    let sol = solve_care(
        &DMatrix::from_column_slice(9, 9, a.as_slice()),
        &DMatrix::from_column_slice(9, 3, b.as_slice()),
        &q,
        &r,
    )
    .map_err(|source| SynthesisError::Riccati { index: 0, source })?;
    let p = SMatrix::<f64, 9, 9>::from_column_slice(sol.p.as_slice());
    let layer_cap = layer_cap(&p, &model);
    Ok(AirshipRclf {
        model,
        p,
        operating_heading_rad: chi,
        m_diag: SVector::<f64, 9>::from_column_slice(&control.m_diag),
        wind_bound: airship_wind_bound(mission),
        frame: ErrorFrame::default(),
        step: match control.law {
            ControlLaw::Thesis => MinNormStep::Thesis,
            ControlLaw::Product => MinNormStep::Smooth,
        },
        layer_cap,
    })
}

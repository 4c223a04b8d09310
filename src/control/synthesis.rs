//! The kinematic tracking law of a mission: its gain schedule (one Riccati solve per operating
//! point), the wind bound it rejects, its rate limits and state envelope, all from the IR.

use super::rclf::{
    choose_operating_points, kinematic_schedule, Envelope, ErrorFrame, KinematicRclf,
    ScheduleMetric, SynthesisError,
};
use crate::ir::Mission;
use crate::model::kinematic::RateLimits;
use nalgebra::SVector;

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
    let gust = mission
        .wind
        .gusts
        .iter()
        .map(|g| g.peak_mps.norm())
        .fold(0.0, f64::max);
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
    })
}

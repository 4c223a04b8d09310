//! The limits as the construction uses them, and the checks of a leg's end configurations.

use super::GeometricError;
use crate::ir::{Configuration, Limits};
use crate::plan::LegProblem;

/// The limits as the construction uses them (symbols of `turn` and `straight`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Envelope {
    pub speed_min_mps: f64,
    pub speed_max_mps: f64,
    /// a+ > 0 and a- < 0.
    pub accel_up_mps2: f64,
    pub accel_down_mps2: f64,
    /// Left (> 0) and right (< 0) turn rates used on every turn.
    pub turn_left_radps: f64,
    pub turn_right_radps: f64,
}

impl Envelope {
    pub fn from_limits(l: &Limits) -> Result<Self, GeometricError> {
        let e = Envelope {
            speed_min_mps: l.speed_mps.min,
            speed_max_mps: l.speed_mps.max,
            accel_up_mps2: l.accel_mps2.max,
            accel_down_mps2: l.accel_mps2.min,
            turn_left_radps: l.turn_rate_radps.max,
            turn_right_radps: l.turn_rate_radps.min,
        };
        let what = if !(e.speed_min_mps > 0.0
            && e.speed_max_mps >= e.speed_min_mps
            && e.speed_max_mps.is_finite())
        {
            Some("speed must be a positive range")
        } else if !(e.accel_up_mps2 > 0.0
            && e.accel_down_mps2 < 0.0
            && e.accel_up_mps2.is_finite()
            && e.accel_down_mps2.is_finite())
        {
            Some("accel must contain 0 strictly")
        } else if !(e.turn_left_radps > 0.0
            && e.turn_right_radps < 0.0
            && e.turn_left_radps.is_finite()
            && e.turn_right_radps.is_finite())
        {
            Some("turn_rate must contain 0 strictly")
        } else {
            None
        };
        match what {
            Some(what) => Err(GeometricError::UnsupportedLimits { what }),
            None => Ok(e),
        }
    }
}

/// The end configurations of a leg: finite, within the limits (the construction's premise).
pub(crate) fn check_ends(
    problem: &LegProblem,
    from: &Configuration,
    to: &Configuration,
) -> Result<(), GeometricError> {
    for (end, c) in [("start", from), ("target", to)] {
        check_configuration(problem.limits, end, c)?;
    }
    Ok(())
}

fn check_configuration(
    l: &Limits,
    end: &'static str,
    c: &Configuration,
) -> Result<(), GeometricError> {
    let bad = |what| Err(GeometricError::ConfigurationOutOfLimits { end, what });
    let finite = c.position_m.iter().all(|v| v.is_finite())
        && c.heading_rad.is_finite()
        && c.path_angle_rad.is_finite()
        && c.speed_mps.is_finite();
    if !finite {
        return bad("non-finite value");
    }
    if !l.speed_mps.contains(c.speed_mps) {
        return bad("speed");
    }
    match &l.vertical {
        Some(v) if !v.path_angle_rad.contains(c.path_angle_rad) => bad("path angle"),
        None if c.path_angle_rad != 0.0 => bad("path angle (planar mission)"),
        _ => Ok(()),
    }
}

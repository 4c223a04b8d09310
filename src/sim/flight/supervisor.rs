//! The supervision level of thesis 3.3.3.2: periodic updates every `period`, and anticipated
//! updates when the spatial error `e_s = |X_r - X|` exceeds `delta_min` or the temporal error
//! `e_ct = |T_k - T_c - h|` (3.84) exceeds `eps_min`.
//!
//! Symbols: `T_k` is the duration of the reference computed at update k, `h` the lower level's
//! clock (time since that update), `T_c` the remaining time predicted now from the measured
//! configuration. `T_k - h` is what update k still expects, so `e_ct` is the drift of the
//! predicted arrival. We compare positions only in `e_s` (the configuration's angles and speed
//! are the tracking law's business) and evaluate `T_c` with the fast generator every
//! [`TEMPORAL_CHECK_S`] rather than continuously (a leg time each: tens of microseconds near a
//! structure, up to a millisecond on an airship's kilometre legs in wind).

use crate::ir::Supervision;

/// Anticipated updates wait this fraction of the period after the last update.
pub const MIN_ANTICIPATED_FRACTION: f64 = 0.25;

/// A periodic or temporal update keeps the current reference unless the new one arrives no
/// later than it (within this fraction of the remaining time, plus [`KEEP_SLACK_S`]): the fast
/// generator's choice of turns can flip between two nearly equal constructions from one
/// measurement to the next, and following each flip makes the vehicle circle. A spatial update
/// always replaces: the vehicle is off its reference.
pub const KEEP_FRACTION: f64 = 0.05;
pub const KEEP_SLACK_S: f64 = 0.5;

/// Whether a periodic or temporal update's new reference of `new_s` replaces one with
/// `remaining_s` left.
pub fn replaces(new_s: f64, remaining_s: f64) -> bool {
    new_s <= remaining_s * (1.0 + KEEP_FRACTION) + KEEP_SLACK_S
}

/// How often `T_c` is predicted at most, s.
pub const TEMPORAL_CHECK_S: f64 = 1.0;

/// Why the reference is recomputed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum UpdateKind {
    /// The period elapsed.
    Periodic,
    /// `e_s > delta_min`.
    Spatial,
    /// `e_ct > eps_min`.
    Temporal,
}

/// The supervisor's clock and the last update's prediction.
#[derive(Debug, Clone)]
pub struct Supervisor {
    settings: Supervision,
    /// Mission time of update k.
    update_s: f64,
    /// `T_k`, s.
    predicted_s: f64,
    last_temporal_check_s: f64,
}

impl Supervisor {
    /// A new reference of duration `predicted_s` starts at mission time `t`.
    pub fn new(settings: Supervision, t: f64, predicted_s: f64) -> Self {
        Supervisor {
            settings,
            update_s: t,
            predicted_s,
            last_temporal_check_s: t,
        }
    }

    /// Restarts the clock on a new reference (an update, or the next leg).
    pub fn restart(&mut self, t: f64, predicted_s: f64) {
        self.update_s = t;
        self.predicted_s = predicted_s;
        self.last_temporal_check_s = t;
    }

    /// The update due at `t`, if any, with `e_s` the spatial error and `remaining` the
    /// prediction `T_c` (called at most every [`TEMPORAL_CHECK_S`]; `None` when no leg is
    /// found from the measured configuration).
    pub fn due(
        &mut self,
        t: f64,
        spatial_error_m: f64,
        remaining: impl FnOnce() -> Option<f64>,
    ) -> Option<UpdateKind> {
        let h = t - self.update_s;
        // A tiny slack so that a period of k control steps fires on the k-th step despite
        // rounding of the accumulated time.
        if h >= self.settings.period_s - 1e-9 {
            return Some(UpdateKind::Periodic);
        }
        // Anticipated updates are at least a quarter period apart: a vehicle that cannot follow
        // a fresh reference at once (the airship's actuators) would otherwise re-plan at every
        // control step.
        if h < MIN_ANTICIPATED_FRACTION * self.settings.period_s {
            return None;
        }
        if spatial_error_m > self.settings.position_tolerance_m {
            return Some(UpdateKind::Spatial);
        }
        if t - self.last_temporal_check_s >= TEMPORAL_CHECK_S - 1e-9 {
            self.last_temporal_check_s = t;
            if let Some(t_c) = remaining() {
                let e_ct = (self.predicted_s - t_c - h).abs();
                if e_ct > self.settings.arrival_tolerance_s {
                    return Some(UpdateKind::Temporal);
                }
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settings() -> Supervision {
        Supervision {
            period_s: 2.0,
            position_tolerance_m: 1.5,
            arrival_tolerance_s: 3.0,
            point_tolerance_m: 0.3,
        }
    }

    #[test]
    fn periodic_then_spatial_then_temporal_criteria() {
        let mut s = Supervisor::new(settings(), 10.0, 20.0);
        // On time, on track: nothing until the period elapses.
        assert_eq!(s.due(11.0, 0.2, || Some(19.0)), None);
        assert_eq!(s.due(12.0, 0.2, || Some(18.0)), Some(UpdateKind::Periodic));
        s.restart(12.0, 18.0);
        // Within a quarter period of an update, no anticipated update.
        assert_eq!(s.due(12.4, 1.6, || Some(17.6)), None);
        assert_eq!(s.due(12.5, 1.6, || Some(17.5)), Some(UpdateKind::Spatial));
        // e_ct = |18 - 13.9 - 1| = 3.1 s > 3 s at the next temporal check.
        assert_eq!(s.due(13.0, 0.1, || Some(13.9)), Some(UpdateKind::Temporal));
        s.restart(13.0, 13.9);
        // Within 1 s of the last check the prediction is not asked for.
        assert_eq!(s.due(13.5, 0.1, || panic!("not asked")), None);
        // e_ct = |13.9 - 12.0 - 1| = 0.9 s: no update.
        assert_eq!(s.due(14.0, 0.1, || Some(12.0)), None);
    }

    #[test]
    fn a_periodic_update_keeps_a_reference_that_arrives_earlier() {
        assert!(replaces(10.0, 10.0));
        assert!(replaces(11.0, 10.0));
        assert!(!replaces(11.1, 10.0));
        assert!(!replaces(35.0, 18.0));
    }
}

//! The clock a loiter's reference runs on while a vehicle that cannot hover dwells (issue 19).
//!
//! A loiter is a path to follow for the dwell, not a schedule. A vehicle ahead of its
//! reference along the track would have to slow down to let it catch up, and an airship cannot
//! do that below its level-flight speed: it stalls. Corpus seed 2460002 arrived 1.3 m/s faster
//! than its loiter, was soon 100 m ahead of the reference, and was lost. So the reference runs on
//! its own clock, sped up by the vehicle's lead along the track: a path-following governor on a
//! time-parametrised reference. A vehicle behind catches up, as on a leg.
//! ArduPilot's and PX4's orbits are flown as paths too.

use crate::control::rclf::Reference;
use nalgebra::Vector3;

/// Time constant of the loiter's clock, s ([`rate`]): an along-track lead of the
/// distance flown in this time doubles the clock's rate.
pub const LOITER_CLOCK_S: f64 = 10.0;

/// The range of the loiter clock's rate against mission time ([`rate`]).
pub const LOITER_CLOCK_RATE: (f64, f64) = (1.0, 2.0);

/// The rate of a loiter's reference clock against mission time, for a vehicle at `at` with
/// the reference `r`. It is `1 + a / (|v_r| LOITER_CLOCK_S)`, with `a` the vehicle's lead along
/// the reference's ground velocity `v_r`, kept within [`LOITER_CLOCK_RATE`]: never slower than
/// mission time, so a loiter takes no longer than planned (a vehicle behind catches up, as on a
/// leg: corpus seed 2470084 ran 10 s further past its endurance with a clock slowed to half).
/// It is never so fast that the loiter (`left_s` of reference time left) would end before the
/// dwell (`dwell_left_s` of mission time left).
pub fn rate(r: &Reference, at: &Vector3<f64>, left_s: f64, dwell_left_s: f64) -> f64 {
    let v = r.ground_velocity_mps;
    let speed = v.norm();
    let (lo, hi) = LOITER_CLOCK_RATE;
    let mut rate = if speed > 1e-6 {
        let lead = (at - r.state.fixed_rows::<3>(0)).dot(&v) / speed;
        (1.0 + lead / (speed * LOITER_CLOCK_S)).clamp(lo, hi)
    } else {
        1.0
    };
    if dwell_left_s > 0.0 {
        rate = rate.min(left_s / dwell_left_s);
    }
    rate.max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::SVector;

    /// A reference at the origin flying east at 8 m/s.
    fn east() -> Reference {
        Reference {
            state: SVector::<f64, 6>::new(0.0, 0.0, 0.0, 0.0, 0.0, 8.0),
            rates: SVector::zeros(),
            ground_velocity_mps: Vector3::new(8.0, 0.0, 0.0),
        }
    }

    #[test]
    fn the_clock_follows_the_lead_along_the_track_only() {
        let r = east();
        // On the reference, or beside it: mission time.
        assert!((rate(&r, &Vector3::zeros(), 100.0, 10.0) - 1.0).abs() < 1e-12);
        assert!((rate(&r, &Vector3::new(0.0, 30.0, 5.0), 100.0, 10.0) - 1.0).abs() < 1e-12);
        // 40 m ahead: 1 + 40 / (8 * 10) = 1.5; behind: mission time (the vehicle catches up).
        assert!((rate(&r, &Vector3::new(40.0, 0.0, 0.0), 100.0, 10.0) - 1.5).abs() < 1e-12);
        assert!((rate(&r, &Vector3::new(-40.0, 0.0, 0.0), 100.0, 10.0) - 1.0).abs() < 1e-12);
        // Far ahead: the range's end.
        assert!((rate(&r, &Vector3::new(1e4, 0.0, 0.0), 100.0, 10.0) - 2.0).abs() < 1e-12);
    }

    #[test]
    fn the_loiter_does_not_end_before_the_dwell() {
        let r = east();
        let ahead = Vector3::new(1e4, 0.0, 0.0);
        // 30 s of loiter left for 20 s of dwell: at most 1.5.
        assert!((rate(&r, &ahead, 30.0, 20.0) - 1.5).abs() < 1e-12);
        // Less loiter left than dwell: slower than mission time.
        assert!((rate(&r, &ahead, 10.0, 20.0) - 0.5).abs() < 1e-12);
        // The dwell done: the lead alone.
        assert!((rate(&r, &ahead, 10.0, 0.0) - 2.0).abs() < 1e-12);
        // A stopped reference: mission time.
        let mut still = east();
        still.ground_velocity_mps = Vector3::zeros();
        assert!((rate(&still, &ahead, 100.0, 0.0) - 1.0).abs() < 1e-12);
    }
}

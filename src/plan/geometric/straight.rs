//! Straight segments (thesis Appendix B, Algorithm B.1): the fastest speed profile over a given
//! distance between two speeds: accelerate at the largest rate, cruise at V_max, decelerate at
//! the largest rate, or accelerate-decelerate when the segment is too short to reach V_max.
//!
//! Symbols: `d` distance, `V1`/`V2` speeds at the ends, `a+ > 0` and `a- < 0` the acceleration
//! bounds, `Vp` the peak speed.

use super::envelope::Envelope;
use super::path::Piece;

/// The pieces (accelerate, cruise, decelerate; zero durations allowed) of the fastest flight
/// over `distance_m` from `v1_mps` to `v2_mps`, or `None` when the distance is too short to
/// change the speed (the deceleration or acceleration alone needs more).
///
/// Thesis B.4-B.11, re-derived with the distances in closed form:
/// ```text
/// d_acc = (V_max^2 - V1^2) / (2 a+),   d_dec = (V_max^2 - V2^2) / (2 |a-|)
/// d >= d_acc + d_dec:  t_acc = (V_max - V1) / a+, t_cruise = (d - d_acc - d_dec) / V_max,
///                      t_dec = (V_max - V2) / |a-|
/// otherwise (B.2 "two particles"): (Vp^2 - V1^2) / (2 a+) + (Vp^2 - V2^2) / (2 |a-|) = d
///   =>  Vp^2 = (d + V1^2 / (2 a+) + V2^2 / (2 |a-|)) / (1 / (2 a+) + 1 / (2 |a-|)),
///       feasible iff Vp >= max(V1, V2).
/// ```
pub fn fastest(env: &Envelope, distance_m: f64, v1_mps: f64, v2_mps: f64) -> Option<[Piece; 3]> {
    let (up, down) = (env.accel_up_mps2, -env.accel_down_mps2);
    let vmax = env.speed_max_mps;
    if distance_m.is_nan() || distance_m < 0.0 {
        return None;
    }
    let d_acc = (vmax * vmax - v1_mps * v1_mps) / (2.0 * up);
    let d_dec = (vmax * vmax - v2_mps * v2_mps) / (2.0 * down);
    let (peak, cruise_s) = if distance_m >= d_acc + d_dec {
        (vmax, (distance_m - d_acc - d_dec) / vmax)
    } else {
        let k1 = 1.0 / (2.0 * up);
        let k2 = 1.0 / (2.0 * down);
        let peak2 = (distance_m + v1_mps * v1_mps * k1 + v2_mps * v2_mps * k2) / (k1 + k2);
        let peak = peak2.max(0.0).sqrt();
        let need = v1_mps.max(v2_mps);
        // Rounding of the squares: relative 1e-12 of the speeds is still "reachable".
        if peak < need - 1e-12 * (1.0 + need) {
            return None;
        }
        (peak.max(need).min(vmax), 0.0)
    };
    Some([
        Piece::new((peak - v1_mps).max(0.0) / up, 0.0, env.accel_up_mps2),
        Piece::new(cruise_s, 0.0, 0.0),
        Piece::new((peak - v2_mps).max(0.0) / down, 0.0, env.accel_down_mps2),
    ])
}

/// Duration of [`fastest`], s.
pub fn duration_s(pieces: &[Piece; 3]) -> f64 {
    pieces.iter().map(|p| p.duration_s).sum()
}

#[cfg(test)]
mod tests {
    use super::super::path::{Path2, State2};
    use super::*;

    fn env() -> Envelope {
        Envelope {
            speed_min_mps: 0.01,
            speed_max_mps: 1.0,
            accel_up_mps2: 0.12,
            accel_down_mps2: -0.12,
            turn_left_radps: 0.17,
            turn_right_radps: -0.17,
        }
    }

    fn flown(pieces: &[Piece; 3], v1: f64) -> State2 {
        let mut p = Path2::new([0.0, 0.0, 0.0, v1]);
        for piece in pieces {
            assert!(p.push(*piece));
        }
        p.end()
    }

    #[test]
    fn long_segment_cruises_at_the_maximum_speed() {
        // 0.1 -> 1 m/s: 7.5 s and 4.125 m; 1 -> 0.02 m/s: 8.1667 s and 4.1650 m; 10 m leaves
        // 1.71 m of cruise at 1 m/s.
        let p = fastest(&env(), 10.0, 0.1, 0.02).unwrap_or_default();
        let d_acc = (1.0 - 0.01) / 0.24;
        let d_dec = (1.0 - 0.0004) / 0.24;
        let t = 0.9 / 0.12 + (10.0 - d_acc - d_dec) + 0.98 / 0.12;
        // Sums of a few closed-form terms of size ~10: rounding ~1e-14.
        assert!((duration_s(&p) - t).abs() < 1e-12);
        let e = flown(&p, 0.1);
        assert!((e[0] - 10.0).abs() < 1e-12 && (e[3] - 0.02).abs() < 1e-12);
    }

    #[test]
    fn short_segment_accelerates_then_decelerates_to_the_distance() {
        let p = fastest(&env(), 2.0, 0.1, 0.02).unwrap_or_default();
        assert!(p[1].duration_s.abs() < 1e-300);
        let e = flown(&p, 0.1);
        // Peak from the closed form; the flown distance recomputes it: rounding ~1e-15 * 10.
        assert!(
            (e[0] - 2.0).abs() < 1e-12 && (e[3] - 0.02).abs() < 1e-12,
            "{e:?}"
        );
    }

    #[test]
    fn too_short_to_decelerate_is_refused() {
        // Braking from 1 to 0.02 m/s needs 4.165 m.
        assert!(fastest(&env(), 4.0, 1.0, 0.02).is_none());
        assert!(fastest(&env(), 4.2, 1.0, 0.02).is_some());
    }
}

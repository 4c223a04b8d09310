//! Configurations too close for the spiral-tangent-spiral construction (the thesis's stated
//! failure case, and the role of its intermediate circles): when no combination of Algorithm 3.1
//! has a usable common tangent, the leg goes through an intermediate configuration far enough
//! from the start that both halves have one. Candidates: a point `L` ahead, left, right or behind
//! the start, heading away from it, at V_max; the fastest pair of legs wins.
//!
//! `L = 4 R_max + 2 d_speed + 1 m` with `R_max = V_max / min |chi_dot|` (the widest circle) and
//! `d_speed = (V_max^2 - V_min^2) / (2 min |V_dot|)` (the longest speed change): beyond four
//! radii two circles always have an outer common tangent, and every straight is long enough to
//! change speed (derived).

use super::envelope::Envelope;
use super::path::{Path2, State2};
use super::tangent::{best_leg, Search};
use std::f64::consts::{FRAC_PI_2, PI};

/// The fastest leg from `q0` to `qf`: direct (Algorithm 3.1) or through an intermediate
/// configuration. `None` only if even the detour fails (not expected for valid limits).
pub fn leg(env: &Envelope, q0: &State2, qf: &State2, search: &Search) -> Option<Path2> {
    if let Some(p) = best_leg(env, q0, qf, search) {
        return Some(p);
    }
    let wide = Search {
        all_turn_pairs: true,
        ..*search
    };
    if !search.all_turn_pairs {
        if let Some(p) = best_leg(env, q0, qf, &wide) {
            return Some(p);
        }
    }
    let radius_m = env.speed_max_mps / env.turn_left_radps.min(-env.turn_right_radps);
    let slowest = env.accel_up_mps2.min(-env.accel_down_mps2);
    let v2 = env.speed_max_mps * env.speed_max_mps - env.speed_min_mps * env.speed_min_mps;
    let reach_m = 4.0 * radius_m + v2 / slowest + 1.0;
    let mut best: Option<(f64, Path2)> = None;
    for beta in [0.0, FRAC_PI_2, -FRAC_PI_2, PI] {
        let heading = q0[2] + beta;
        let mid = [
            q0[0] + reach_m * heading.cos(),
            q0[1] + reach_m * heading.sin(),
            heading,
            env.speed_max_mps,
        ];
        let (Some(a), Some(b)) = (
            best_leg(env, q0, &mid, &wide),
            best_leg(env, &mid, qf, &wide),
        ) else {
            continue;
        };
        let total = a.duration_s() + b.duration_s();
        if best.as_ref().is_some_and(|(t, _)| *t <= total) {
            continue;
        }
        let mut joined = a;
        if joined.extend(&b) {
            best = Some((total, joined));
        }
    }
    best.map(|(_, p)| p)
}

//! Constant wind: the leg is planned in the air-relative frame, where the model has no wind, to
//! a virtual target that moves against the wind, `p_virtual(T) = p_f - W T`; the ground track is
//! the air track plus `W t`, so it reaches `p_f` exactly when the air leg to `p_virtual(T)` lasts
//! `T`. The arrival time is the fixed point of `T -> duration(leg to p_f - W T)`, iterated from
//! the calm-air duration (the map contracts by about |W| / V, derived from
//! `d duration / d target ~ 1 / V`) until the ground miss `|W| |T_next - T|` is below 1e-10 m.
//!
//! The wind is the forecast segment active at the leg's start times the leg's mean Venturi
//! factor (`LegProblem::wind_at`); gusts are unknown to the planner, later forecast segments are
//! left to the collocation planner and the supervision's re-planning. On a planar mission the
//! vertical wind is ignored (the altitude is held).

use super::air::{air_base, air_leg, air_leg_from, AirBase};
use super::envelope::{check_ends, Envelope};
use super::memo::Memo;
use super::timeline::Leg;
use super::{GeometricError, Options};
use crate::ir::Configuration;
use crate::plan::LegProblem;
use nalgebra::Vector3;

/// The wind the leg is planned with.
pub fn steady_wind(problem: &LegProblem) -> Vector3<f64> {
    let w = problem.wind_at(problem.start_s);
    if problem.is_planar() {
        Vector3::new(w.x, w.y, 0.0)
    } else {
        w
    }
}

/// The leg between two configurations (ground frame) in the problem's limits and wind,
/// ignoring obstacles: the wind layer's entry point. With a finite `budget_s`, a windy leg that
/// would last longer may be refused early ([`GeometricError::NoConstruction`]; see [`solve`]):
/// for searches that already have a leg that fast.
pub(crate) fn leg(
    problem: &LegProblem,
    from: &Configuration,
    to: &Configuration,
    options: &Options,
    budget_s: f64,
) -> Result<Leg, GeometricError> {
    let env = Envelope::from_limits(problem.limits)?;
    check_ends(problem, from, to)?;
    solve(problem, &env, from, to, options, budget_s)
}

/// The leg whose ground track goes from `from` to `to` in the problem's wind.
pub fn solve(
    problem: &LegProblem,
    env: &Envelope,
    from: &Configuration,
    to: &Configuration,
    options: &Options,
    budget_s: f64,
) -> Result<Leg, GeometricError> {
    let w = steady_wind(problem);
    let speed = w.norm();
    if !speed.is_finite() || speed >= env.speed_max_mps {
        return Err(GeometricError::WindTooStrong { wind_mps: speed });
    }
    let base = air_base(problem, env, from, to, &to.position_m, options)?;
    let (leg, _) = air_leg_from(problem, env, from, &base, 0)?;
    let budget = Budget {
        s: budget_s,
        hard: false,
    };
    solve_from(problem, env, from, to, options, leg, &base, budget)
}

/// A bound on the legs a search can use: one slower than `s` seconds may be refused (and is
/// never returned by [`solve_from`] when `hard`: then a retry with more circles is not even
/// tried when a lower bound of its legs is beyond `s`, and the error is the last one tried).
/// `free_leg`'s budget is soft: its caller goes on searching when a slow leg it gets violates
/// the clearance, so the same slow leg must come back.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Budget {
    pub s: f64,
    pub hard: bool,
}

/// [`solve`] given the calm-air leg `leg` and its base (the air leg to the real target, from
/// `air_base` and `air_leg_from` with the same options).
#[allow(clippy::too_many_arguments)]
pub(crate) fn solve_from(
    problem: &LegProblem,
    env: &Envelope,
    from: &Configuration,
    to: &Configuration,
    options: &Options,
    leg: Leg,
    base: &AirBase,
    budget: Budget,
) -> Result<Leg, GeometricError> {
    let budget_s = budget.s;
    let w = steady_wind(problem);
    let speed = w.norm();
    if !speed.is_finite() || speed >= env.speed_max_mps {
        return Err(GeometricError::WindTooStrong { wind_mps: speed });
    }
    if speed == 0.0 {
        return Ok(leg);
    }
    let mut last = GeometricError::WindNoConvergence {
        residual_m: f64::INFINITY,
    };
    let mut memo = Memo::new();
    memo.seed(&to.position_m, *base, leg);
    // A climb lengthened by full circles jumps by a circle's duration when their number
    // changes: if the arrival time sits on such a jump, fly one more circle throughout.
    for min_circles in 0..4 {
        if budget.hard && legs_bound_s(env, from, to, options, speed, min_circles) > budget_s {
            break;
        }
        match arrival(
            problem,
            env,
            from,
            to,
            options,
            w,
            leg.duration_s(),
            (min_circles == 0).then_some(&leg),
            min_circles,
            budget_s,
            &mut memo,
        ) {
            Ok(mut leg) => {
                leg.wind_mps = w;
                return Ok(leg);
            }
            Err(e) => last = e,
        }
        if problem.is_planar() {
            break;
        }
    }
    if problem.is_planar() && options.search.family.is_none() {
        // The fastest family can change with the virtual target, and the duration jumps where
        // a family's tangent appears: follow each family alone and keep the fastest arrival.
        let mut best: Option<Leg> = None;
        for family in 0..super::tangent::FAMILIES {
            let mut one = *options;
            one.search.family = Some(family);
            one.search.all_turn_pairs = true;
            one.search.extra_windings = 1;
            let Ok((calm, _)) = air_leg(problem, env, from, to, &to.position_m, &one, 0) else {
                continue;
            };
            if let Ok(mut leg) = arrival(
                problem,
                env,
                from,
                to,
                &one,
                w,
                calm.duration_s(),
                Some(&calm),
                0,
                budget_s,
                &mut Memo::new(),
            ) {
                leg.wind_mps = w;
                if best
                    .as_ref()
                    .is_none_or(|b| leg.duration_s() < b.duration_s())
                {
                    best = Some(leg);
                }
            }
        }
        if let Some(leg) = best {
            return Ok(leg);
        }
    }
    Err(last)
}

/// A lower bound (s) of every leg with at least `circles` full circles from `from` to `to` in
/// a wind of `wind_mps` (derived): its planar time `P = P_c + P_o` holds the circles' `P_c >=
/// C = 2 pi circles / w+`, which bring the air track back where they started, and the rest,
/// flown at most at `V_max`; the ground displacement `d` (horizontal) is the air one plus `W T`,
/// so `d <= V_max P_o + |W| T`, and the duration `T >= P` (the path angle only slows the
/// planar time down), hence `T >= (C V_max + d) / (V_max + |W|)`. A family of winding 1
/// (`options.search.family`) also turns a full final turn, `P_o >= 2 pi / max |w|` (in the
/// too-close fallback too: both halves are of the family), so `T >= C + 2 pi / max |w|`.
/// 1e-5 m of the distance is left for the construction's own miss (1e-10 m against the wind,
/// the tangent's 1e-10 m) and 1e-9 relative for the rounding of the durations (1e-15), so the
/// bound holds for the computed ones.
fn legs_bound_s(
    env: &Envelope,
    from: &Configuration,
    to: &Configuration,
    options: &Options,
    wind_mps: f64,
    circles: u32,
) -> f64 {
    let loops_s = std::f64::consts::TAU * f64::from(circles) / env.turn_left_radps;
    let d_m = (to.position_m - from.position_m).xy().norm();
    let v = env.speed_max_mps;
    let reach = (loops_s * v + d_m - 1e-5) / (v + wind_mps);
    let turn_s = match super::tangent::family_winding(&options.search) {
        Some(m) if m > 0 => std::f64::consts::TAU / env.turn_left_radps.max(-env.turn_right_radps),
        _ => 0.0,
    };
    let bound = reach.max(loops_s + turn_s) * (1.0 - 1e-9) - 1e-9;
    if bound.is_finite() {
        bound
    } else {
        0.0
    }
}

/// The root of `g(T) = duration(air leg to p_f - W T) - T` (none beyond `budget_s`), bracketed from `g(0) > 0` by
/// doubling (g falls like `(|W| / V_max - 1) T` for large T) and refined by the Illinois method
/// to a ground miss `|W| |g| < 1e-10 m`. The fixed-point iteration is not used: it diverges
/// when |W| exceeds the airspeed flown, common at low speeds.
#[allow(clippy::too_many_arguments)]
fn arrival(
    problem: &LegProblem,
    env: &Envelope,
    from: &Configuration,
    to: &Configuration,
    options: &Options,
    w: Vector3<f64>,
    calm_s: f64,
    leg_0: Option<&Leg>,
    min_circles: u32,
    budget_s: f64,
    memo: &mut Memo,
) -> Result<Leg, GeometricError> {
    let speed = w.norm();
    let mut leg_at = |t: f64| {
        let to_m = to.position_m - w * t;
        memo.leg(
            &to_m,
            min_circles,
            || air_base(problem, env, from, to, &to_m, options),
            |base, k| air_leg_from(problem, env, from, base, k).map(|(leg, _)| leg),
        )
    };
    let g = |leg: &Leg, t: f64| leg.duration_s() - t;
    // A search that already has a leg of `budget_s` stops as soon as the bracket is beyond it:
    // the root found would be too (the same answer as without a budget, found sooner). The
    // returned leg's duration is within the residual `1e-10 / |W|` of its root: 1e-9 s more.
    let beyond = |lo: f64| lo > budget_s + 1e-10 / speed + 1e-9;
    // g(0): the calm-air leg, when the caller has it (with no extra circles).
    let leg_0 = match leg_0 {
        Some(leg) => *leg,
        None => leg_at(0.0)?,
    };
    let (mut a, mut leg_a) = (0.0, leg_0);
    let mut fa = g(&leg_a, a);
    let mut b = calm_s.max(1.0);
    let mut leg_b = leg_at(b)?;
    let mut fb = g(&leg_b, b);
    let mut doublings = 0;
    while fb > 0.0 {
        (a, fa, leg_a) = (b, fb, leg_b);
        if beyond(a) {
            return Err(GeometricError::NoConstruction);
        }
        b *= 2.0;
        leg_b = leg_at(b)?;
        fb = g(&leg_b, b);
        doublings += 1;
        if doublings > 60 {
            return Err(GeometricError::WindNoConvergence {
                residual_m: speed * fb,
            });
        }
    }
    for _ in 0..200 {
        if speed * fa.abs() < 1e-10 {
            return Ok(leg_a);
        }
        if speed * fb.abs() < 1e-10 {
            return Ok(leg_b);
        }
        if (b - a).abs() <= 1e-15 * b.abs() {
            break;
        }
        if beyond(a.min(b)) {
            return Err(GeometricError::NoConstruction);
        }
        let c = b - fb * (b - a) / (fb - fa);
        let c = if c.is_finite() && c > a.min(b) && c < a.max(b) {
            c
        } else {
            0.5 * (a + b)
        };
        let leg_c = leg_at(c)?;
        let fc = g(&leg_c, c);
        if fc * fb < 0.0 {
            (a, fa, leg_a) = (b, fb, leg_b);
        } else {
            fa *= 0.5;
        }
        (b, fb, leg_b) = (c, fc, leg_c);
    }
    Err(GeometricError::WindNoConvergence {
        residual_m: speed * fa.abs().min(fb.abs()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir::{Interval, Limits, Obstacles};
    use crate::plan::geometric::tangent::{Search, FAMILIES};
    use crate::testing::Rng;
    use crate::wind::WindField;

    /// Steep climbs on short legs (so that circles are needed) in 1.5 m/s of wind: S1's
    /// vertical limits, asymmetric turn rates and acceleration.
    fn limits() -> Limits {
        Limits {
            speed_mps: Interval { min: 0.2, max: 4.0 },
            turn_rate_radps: Interval {
                min: -0.6,
                max: 0.5,
            },
            accel_mps2: Interval {
                min: -1.25,
                max: 1.0,
            },
            ..crate::plan::geometric::tests::s1_limits()
        }
    }

    fn config(rng: &mut Rng, spread_m: f64) -> Configuration {
        Configuration {
            position_m: Vector3::new(
                spread_m * rng.uniform(),
                spread_m * rng.uniform(),
                20.0 * rng.uniform(),
            ),
            path_angle_rad: 0.3 * (rng.uniform() - 0.5),
            heading_rad: std::f64::consts::TAU * rng.uniform(),
            speed_mps: 0.5 + 3.0 * rng.uniform(),
        }
    }

    /// Every arrival with `k` extra circles, for the default search and a few single families
    /// (of windings 0 and 1), on random pairs, computed with a fresh memo and with one memo
    /// shared by the retries (which must agree); `check(problem, k, options, leg)` sees each.
    fn arrivals(
        seed: u64,
        check: impl Fn(&LegProblem, u32, &Options, &Result<Leg, GeometricError>),
    ) {
        let limits = limits();
        let obstacles = Obstacles {
            clearance_m: 0.0,
            items: Vec::new(),
        };
        let field = WindField::constant(Vector3::new(1.2, -0.9, 0.0));
        let mut rng = Rng(seed);
        let env = Envelope::from_limits(&limits).unwrap_or_else(|e| panic!("{e}"));
        for _ in 0..12 {
            let (from, to) = (config(&mut rng, 40.0), config(&mut rng, 40.0));
            let problem = LegProblem {
                from,
                to,
                limits: &limits,
                wind: &field,
                start_s: 0.0,
                obstacles: &obstacles,
            };
            let w = steady_wind(&problem);
            for family in [None, Some(1), Some(FAMILIES - 1), Some(FAMILIES / 2)] {
                let options = Options {
                    search: Search {
                        family,
                        all_turn_pairs: family.is_some(),
                        ..Search::default()
                    },
                    ..Options::default()
                };
                let Ok((calm, _)) =
                    air_leg(&problem, &env, &from, &to, &to.position_m, &options, 0)
                else {
                    continue;
                };
                let mut shared = Memo::new();
                for k in 0..4 {
                    let run = |memo: &mut Memo| {
                        let leg_0 = (k == 0).then_some(&calm);
                        let calm_s = calm.duration_s();
                        arrival(
                            &problem,
                            &env,
                            &from,
                            &to,
                            &options,
                            w,
                            calm_s,
                            leg_0,
                            k,
                            f64::INFINITY,
                            memo,
                        )
                    };
                    let fresh = run(&mut Memo::new());
                    assert_eq!(run(&mut shared), fresh, "the memo changed a leg");
                    check(&problem, k, &options, &fresh);
                }
            }
        }
    }

    #[test]
    fn the_memo_shared_by_the_retries_gives_the_legs_computed_afresh() {
        let circles = std::cell::Cell::new(0);
        arrivals(0x3e30, |_, k, _, leg| {
            if k > 0 && leg.is_ok() {
                circles.set(circles.get() + 1);
            }
        });
        assert!(circles.get() > 10, "{} retries with circles", circles.get());
    }

    #[test]
    fn no_leg_beats_the_lower_bound_of_its_circles_and_windings() {
        let count = std::cell::Cell::new(0usize);
        let winding_1 = std::cell::Cell::new(0usize);
        arrivals(0x3e31, |problem, k, options, leg| {
            let Ok(leg) = leg else {
                return;
            };
            let env = Envelope::from_limits(problem.limits).unwrap_or_else(|e| panic!("{e}"));
            let wind = steady_wind(problem).norm();
            let bound = legs_bound_s(&env, &problem.from, &problem.to, options, wind, k);
            // The bound keeps its own margins for the rounding: no tolerance here.
            assert!(
                leg.duration_s() >= bound,
                "{} s below its bound {bound} s (k = {k}, {:?})",
                leg.duration_s(),
                options.search.family
            );
            count.set(count.get() + 1);
            if super::super::tangent::family_winding(&options.search) == Some(1) {
                winding_1.set(winding_1.get() + 1);
            }
        });
        assert!(count.get() > 100, "{} legs", count.get());
        assert!(
            winding_1.get() > 10,
            "{} legs of winding 1",
            winding_1.get()
        );
    }
}

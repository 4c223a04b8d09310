//! The fastest leg that keeps the clearance among the generator's own legs: Algorithm 3.1's
//! fastest, or else the fastest clear one of its single families (turn pair, spiral variants,
//! winding: e.g. a tight circle at the start's speed instead of an accelerating spiral beside a
//! pier). The families are tried in the order of their calm-air legs; the wind iteration of a
//! family stops as soon as its bracket lies beyond the best clear leg so far.

use super::envelope::{check_ends, Envelope};
use super::timeline::Leg;
use super::{air, clearance, tangent, wind, Options};
use crate::ir::Configuration;
use crate::plan::LegProblem;
use std::cell::Cell;

/// The work a search for a clear leg may do, counted in wind solves (one leg of one family in
/// the wind: tens to hundreds of microseconds): a hopeless leg of the travel-time matrix must
/// not cost seconds. Counted rather than timed, so that a plan is the same on any machine.
#[derive(Debug)]
pub(crate) struct Effort(Cell<u32>);

thread_local! {
    /// Whether an [`Effort`] of this thread refused a solve since [`noting_exhaustion`] began.
    static EXHAUSTED: Cell<bool> = const { Cell::new(false) };
}

/// `f()` and whether a search budget ran out in it (some [`Effort::spend`] refused). When
/// none did, the result is the one any larger `Options::max_solves` gives: every search ran as
/// it would have. A leg's search runs on the calling thread (the generator has no parallelism
/// of its own), so a thread-local flag sees all of it.
pub fn noting_exhaustion<T>(f: impl FnOnce() -> T) -> (T, bool) {
    let before = EXHAUSTED.with(|e| e.replace(false));
    let out = f();
    let exhausted = EXHAUSTED.with(|e| e.get());
    // Nested, the outer call sees the inner one's exhaustion too.
    EXHAUSTED.with(|e| e.set(before || exhausted));
    (out, exhausted)
}

impl Effort {
    pub(crate) fn new(solves: u32) -> Self {
        Effort(Cell::new(solves))
    }

    /// Takes one solve from the budget; `false` once it is spent.
    pub(crate) fn spend(&self) -> bool {
        let left = self.0.get();
        if left == 0 {
            EXHAUSTED.with(|e| e.set(true));
            return false;
        }
        self.0.set(left - 1);
        true
    }
}

/// The fastest leg from `from` to `to` that keeps the clearance: the generator's leg, or if it
/// violates it, the fastest clear one among every single family of Algorithm 3.1 (all turn
/// pairs, spiral variants and windings; e.g. a tight circle at the start's speed rather than an
/// accelerating spiral beside a pier).
/// `budget_s`: a leg slower than that is of no use to the caller and may be refused.
pub(crate) fn clear_leg(
    problem: &LegProblem,
    from: &Configuration,
    to: &Configuration,
    options: &Options,
    budget_s: f64,
    effort: &Effort,
) -> Option<Leg> {
    if !effort.spend() {
        return None;
    }
    let leg = wind::leg(problem, from, to, options, budget_s).ok()?;
    match clearance::first_violation(problem, &leg, options) {
        None => Some(leg),
        Some(_) => single_family(
            problem,
            from,
            to,
            options,
            budget_s,
            effort,
            REPAIR_FAMILIES,
        ),
    }
}

/// The families [`clear_leg`] tries when the generator's leg violates the clearance: the
/// fastest in calm air (a leg between two waypoints of a corridor is short and its ends are
/// clear; the slower families wind around).
pub(crate) const REPAIR_FAMILIES: usize = 16;

/// The fastest clear leg among the first `families` single families (see [`clear_leg`]). The families are
/// tried in the order of their calm-air legs (computed first, and reused by the wind
/// iteration), so that a fast clear one is found early and bounds the others' iterations.
pub(crate) fn single_family(
    problem: &LegProblem,
    from: &Configuration,
    to: &Configuration,
    options: &Options,
    budget_s: f64,
    effort: &Effort,
    families: usize,
) -> Option<Leg> {
    // `wind::leg`'s checks, once for all the families.
    let env = Envelope::from_limits(problem.limits).ok()?;
    check_ends(problem, from, to).ok()?;
    let one = |family: usize| {
        let mut one = *options;
        one.search.family = Some(family);
        one.search.all_turn_pairs = true;
        one.search.extra_windings = 1;
        one
    };
    let calm: Vec<(usize, Leg, air::AirBase)> = (0..tangent::FAMILIES)
        .filter_map(|family| {
            let base = air::air_base(problem, &env, from, to, &to.position_m, &one(family)).ok()?;
            let (leg, _) = air::air_leg_from(problem, &env, from, &base, 0).ok()?;
            Some((family, leg, base))
        })
        .collect();
    // Sorted by (duration, family) through indices: the legs and bases are large to move.
    let mut order: Vec<(f64, usize, usize)> = calm
        .iter()
        .enumerate()
        .map(|(k, (family, leg, _))| (leg.duration_s(), *family, k))
        .collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let mut best: Option<Leg> = None;
    for &(_, family, k) in order.iter().take(families) {
        if !effort.spend() {
            break;
        }
        let (_, calm_leg, base) = &calm[k];
        // Only a leg faster than the best clear one so far is of use (and none slower than
        // `budget_s` is kept): the budget is hard.
        let budget = wind::Budget {
            s: best
                .as_ref()
                .map_or(budget_s, |b| b.duration_s().min(budget_s)),
            hard: true,
        };
        let Ok(leg) = wind::solve_from(
            problem,
            &env,
            from,
            to,
            &one(family),
            *calm_leg,
            base,
            budget,
        ) else {
            continue;
        };
        let faster = best.as_ref().map_or(leg.duration_s() < budget_s, |b| {
            leg.duration_s() < b.duration_s()
        });
        if faster && clearance::first_violation(problem, &leg, options).is_none() {
            best = Some(leg);
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exhaustion_is_noted_only_when_a_budget_refuses_and_nested_calls_pass_it_out() {
        let spend = |budget: u32, solves: u32| {
            let effort = Effort::new(budget);
            (0..solves).all(|_| effort.spend())
        };
        // A search within its budget: every solve granted, nothing noted.
        assert_eq!(noting_exhaustion(|| spend(3, 3)), (true, false));
        // One solve too many: refused, and noted.
        assert_eq!(noting_exhaustion(|| spend(3, 4)), (false, true));
        // Inside an outer call, the inner exhaustion reaches the outer one; an inner call that
        // ran within its budget does not clear what the outer one saw before it.
        let (inner, outer) = noting_exhaustion(|| {
            let first = noting_exhaustion(|| spend(1, 2)).1;
            let second = noting_exhaustion(|| spend(5, 1)).1;
            (first, second)
        });
        assert_eq!((inner, outer), ((true, false), true));
        // Each call starts afresh.
        assert_eq!(noting_exhaustion(|| spend(2, 1)), (true, false));
    }
}

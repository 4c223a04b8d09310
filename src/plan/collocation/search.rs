//! The windings of one wind hypothesis, solved by grid continuation and screened on the
//! coarse grid.
//!
//! 1. Coarse grid (`N / COARSE_DIVISOR` intervals, from the caller's starting point and from
//!    the straight-line policy, the faster kept): the
//!    winding with the shortest turn first, then in parallel the others whose turn alone
//!    (at the largest turn rate, a lower bound on their duration) is shorter than its coarse
//!    duration with the screening margin; those whose turn is shorter than the leg's lower
//!    bound can never be ruled out and run alongside the first.
//! 2. Fine grid (`N` intervals): the windings whose coarse duration is within
//!    `SCREEN_MARGIN` of the best coarse one, each from its coarse optimum (Betts, *Practical
//!    Methods for Optimal Control*, 4.7: a coarse solution starts the finer mesh) with a small
//!    initial proximal weight, in parallel: the others than the best coarse one are each
//!    abandoned once nearly converged above its fine duration by `OUTCLASS_MARGIN` (from
//!    when it is known).
//! 3. When no winding converges on the fine grid this way (or the grid is too small to
//!    coarsen), every winding is solved there from the caller's starting point, as without
//!    continuation: the shortest turn first, then those its duration does not rule out.
//!
//! A starting point that already solves the fine program (a solution given back) skips the
//! continuation and the screening: step 3 from it.
//!
//! The trapezoidal discretisation error of the duration at N / 4 is about 0.1-0.2 % on the
//! bridge legs and the thesis scenarios (`docs/planning.md`, "Direct collocation"), so the
//! 5 % margin keeps every winding that can win on the fine grid. A winding that fails on the
//! coarse grid is counted as failed when another one was solved there (the coarse program
//! has the fine one's constraints at fewer points: it is the easier of the two).

use super::dynamics::Model;
use super::setup::{build, initial, lower_bound_s, phases};
use super::sqp::{self, Bar, Failure, Nlp, Outcome};
use super::{finish, settings, trajectory_of, CollocationError, Options, Solution};
use crate::plan::trajectory::{LegProblem, Trajectory};
use rayon::prelude::*;
use std::f64::consts::TAU;
use std::sync::Mutex;

/// A coarse grid has the fine one's intervals divided by this.
const COARSE_DIVISOR: usize = 4;
/// Fewest intervals of a coarse grid.
const MIN_COARSE_INTERVALS: usize = 10;
/// Windings whose coarse duration is within this fraction of the best are refined.
const SCREEN_MARGIN: f64 = 0.05;
/// A refined winding other than the best coarse one is abandoned once nearly converged above
/// the latter's fine duration by this fraction (`sqp::NEARLY_FEASIBLE`).
const OUTCLASS_MARGIN: f64 = 0.01;
/// Convergence tolerances of the coarse programs (defects in m, rad, m/s; scaled KKT
/// residual): their optimum is only a starting point and a screening duration, which these
/// move by far less than `SCREEN_MARGIN`; the fine program is held to the caller's.
const COARSE_TOL: f64 = 1e-4;
const COARSE_TOL_KKT: f64 = 1e-2;
/// A starting point within this infeasibility (m, rad, m/s) of the fine program is a solution
/// of it: the fast generator's legs, sampled every 0.1 s and interpolated, miss the
/// trapezoidal defects by 0.05 or more on the bridge legs.
const SOLVED_GUESS_TOL: f64 = 1e-6;
/// Initial proximal weight of a fine program started from its coarse optimum: its first
/// steps are short corrections that need no damping (`rho = 1` from a rough guess).
pub(super) const WARM_RHO0: f64 = 1e-3;

/// One leg: what every winding and grid shares.
pub(super) struct Leg<'a> {
    pub problem: &'a LegProblem<'a>,
    pub options: &'a Options,
    pub model: Model,
    /// The target heading's representative nearest the initial heading, rad.
    pub base: f64,
    /// Switching times of the forecast after the leg's start, relative to it, s.
    pub breaks: Vec<f64>,
    /// A lower bound on the leg's duration on any grid, s (`setup::lower_bound_s`).
    pub lower_s: f64,
    pub guess: Option<&'a Trajectory>,
    /// Every fine solution that missed the re-integration tolerance: `(hypothesis, winding,
    /// samples)`, the start of the next finer grid (`super::solve_refined`).
    pub missed: &'a Mutex<Vec<Missed>>,
}

/// A fine solution that missed the re-integration tolerance: `(hypothesis, winding, samples)`.
pub(super) type Missed = (usize, i32, Trajectory);

/// A coarse optimum: its duration, s, and samples.
type Coarse = (f64, Trajectory);

/// What the windings of one hypothesis gave: `(winding, SQP iterations, result)` for every
/// winding tried, in a fixed order (the choice among them does not depend on it).
pub(super) type Results = Vec<(i32, usize, Result<Solution, CollocationError>)>;

impl<'a> Leg<'a> {
    /// What every winding and grid of `problem` shares: its model (planar when both ends are
    /// level at one altitude), the target heading's representative nearest the initial one,
    /// and the forecast's switching times during the leg.
    pub(super) fn new(
        problem: &'a LegProblem<'a>,
        options: &'a Options,
        guess: Option<&'a Trajectory>,
        missed: &'a Mutex<Vec<Missed>>,
    ) -> Self {
        let model = if problem.is_planar() {
            Model::Planar
        } else {
            Model::Spatial
        };
        let chi0 = problem.from.heading_rad;
        let base = chi0 + crate::control::rclf::wrap_angle(problem.to.heading_rad - chi0);
        let breaks = problem
            .wind
            .switching_times()
            .map(|t| t - problem.start_s)
            .filter(|t| *t > 0.0)
            .collect();
        Leg {
            problem,
            options,
            model,
            base,
            breaks,
            lower_s: lower_bound_s(problem),
            guess,
            missed,
        }
    }

    fn program(&self, hyp: usize, intervals: usize, k: i32) -> (Nlp<'_>, f64) {
        let chi_f = self.base + TAU * f64::from(k);
        let o = Options {
            intervals,
            ..*self.options
        };
        let phases = phases(self.problem, &self.breaks, hyp, intervals);
        (build(self.problem, &o, self.model, phases, chi_f), chi_f)
    }

    /// One SQP run: the iterations and the outcome.
    fn run(
        &self,
        nlp: &Nlp,
        chi_f: f64,
        start: Option<&Trajectory>,
        s: &sqp::Settings,
    ) -> Result<Outcome, Failure> {
        let z0 = initial(self.problem, nlp, chi_f, start);
        nlp.solve(z0, s)
    }

    /// Whether the caller's starting point already meets the fine program of winding `k`
    /// (e.g. a solution on this grid, given back as a warm start): continuation would only
    /// move it away.
    fn guess_solves(&self, hyp: usize, k: i32) -> bool {
        self.guess.is_some() && {
            let (nlp, chi_f) = self.program(hyp, self.options.intervals, k);
            let z0 = initial(self.problem, &nlp, chi_f, self.guess);
            nlp.infeasibility(&z0) <= SOLVED_GUESS_TOL
        }
    }

    /// The coarse optimum of winding `k`: iterations, and its duration and samples. With a
    /// caller's starting point (the fast generator's leg), the coarse program is also solved
    /// from the straight-line policy, and the faster optimum kept: a poor fast leg (a long
    /// detour at close range) can lead the SQP to a local optimum far above the one the
    /// straight line finds (issue 18: 5 of 100 close-range pairs, up to 3 times slower).
    fn coarse(&self, hyp: usize, n: usize, k: i32) -> (usize, Result<Coarse, CollocationError>) {
        let (nlp, chi_f) = self.program(hyp, n, k);
        let s = sqp::Settings {
            tol_defect: COARSE_TOL,
            tol_kkt: COARSE_TOL_KKT,
            tol_step: COARSE_TOL,
            ..settings(self.options)
        };
        let from = |start: Option<&Trajectory>| match self.run(&nlp, chi_f, start, &s) {
            Ok(out) => (
                out.iterations,
                Ok((nlp.tr.total(&out.z), trajectory_of(&nlp, &out.z))),
            ),
            Err(f) => failure(f, hyp, k),
        };
        if self.guess.is_none() {
            return from(None);
        }
        let ((warm_it, warm), (line_it, line)) = rayon::join(|| from(self.guess), || from(None));
        let best = match (warm, line) {
            (Ok(w), Ok(l)) => Ok(if l.0 < w.0 { l } else { w }),
            (Ok(w), Err(_)) => Ok(w),
            (Err(_), Ok(l)) => Ok(l),
            (Err(e), Err(_)) => Err(e),
        };
        (warm_it + line_it, best)
    }

    /// Winding `k` on the fine grid from `start`, checked (re-integration, `verify`); a
    /// re-integration miss is also kept in `missed`. `None` when the run was abandoned, nearly
    /// converged above `abandon_above` (`sqp::Settings`): another winding is faster.
    pub(super) fn fine(
        &self,
        hyp: usize,
        k: i32,
        start: Option<&Trajectory>,
        rho0: f64,
        abandon_above: Option<&Bar>,
    ) -> (usize, Option<Result<Solution, CollocationError>>) {
        let (nlp, chi_f) = self.program(hyp, self.options.intervals, k);
        let s = sqp::Settings {
            rho0,
            abandon_above,
            ..settings(self.options)
        };
        match self.run(&nlp, chi_f, start, &s) {
            Ok(out) => {
                let r = finish(self.problem, &nlp, &out, k, self.options);
                if let Err(CollocationError::Reintegration { .. }) = r {
                    if let Ok(mut m) = self.missed.lock() {
                        m.push((hyp, k, trajectory_of(&nlp, &out.z)));
                    }
                }
                (out.iterations, Some(r))
            }
            Err(Failure::Outclassed(out)) => (out.iterations, None),
            Err(f) => {
                let (it, r) = failure(f, hyp, k);
                (it, Some(r))
            }
        }
    }

    /// Every winding of hypothesis `hyp` (module doc). `windings`: `(turn bound s, k)`,
    /// shortest turn first. Also the SQP iterations spent on coarse grids that no result
    /// carries (when the fine grid was solved again without continuation).
    pub(super) fn hypothesis(&self, hyp: usize, windings: &[(f64, i32)]) -> (Results, usize) {
        let n = self.options.intervals / COARSE_DIVISOR;
        let mut out: Results = Vec::with_capacity(windings.len());
        let mut spent = 0;
        let solved_guess = windings.iter().any(|&(_, k)| self.guess_solves(hyp, k));
        if !solved_guess && n >= MIN_COARSE_INTERVALS.max(2 * (hyp + 1)) {
            let coarse = shortest_first(
                windings,
                self.lower_s,
                |k| self.coarse(hyp, n, k),
                |(_, c)| {
                    c.as_ref()
                        .map_or(f64::INFINITY, |(t, _)| t * (1.0 + SCREEN_MARGIN))
                },
            );
            let best = coarse
                .iter()
                .filter_map(|(_, (_, c))| c.as_ref().ok().map(|(t, _)| *t))
                .fold(f64::INFINITY, f64::min);
            let mut picked: Vec<(f64, i32, usize, &Trajectory)> = coarse
                .iter()
                .filter_map(|(k, (it, c))| match c {
                    Ok((t, traj)) if *t <= best * (1.0 + SCREEN_MARGIN) => {
                        Some((*t, *k, *it, traj))
                    }
                    _ => None,
                })
                .collect();
            // All in parallel, the best coarse winding first; the others are abandoned once
            // nearly converged above its fine duration by `OUTCLASS_MARGIN` (as soon as it is
            // known). Only losers are abandoned, so the result does not depend on the timing.
            picked.sort_by(|a, b| a.0.total_cmp(&b.0));
            let bar = Bar::new();
            let runs: Vec<_> = picked
                .par_iter()
                .enumerate()
                .map(|(i, &(_, k, coarse_it, traj))| {
                    let (fine_it, r) =
                        self.fine(hyp, k, Some(traj), WARM_RHO0, (i > 0).then_some(&bar));
                    if let (0, Some(Ok(s))) = (i, &r) {
                        bar.set(s.duration_s * (1.0 + OUTCLASS_MARGIN));
                    }
                    (k, coarse_it, fine_it, r)
                })
                .collect();
            let mut refined: Results = Vec::with_capacity(runs.len());
            for (k, coarse_it, fine_it, r) in runs {
                match r {
                    Some(r) => refined.push((k, coarse_it + fine_it, r)),
                    // Abandoned: counted with the screened-out windings below.
                    None => spent += fine_it,
                }
            }
            // A converged winding that misses the re-integration would miss it from any
            // start (the grid is too coarse: the caller refines it), so only convergence
            // failures are retried without continuation.
            let settled = refined
                .iter()
                .any(|(_, _, r)| matches!(r, Ok(_) | Err(CollocationError::Reintegration { .. })));
            if settled {
                out.extend(refined);
                // Windings that failed on the coarse grid count as failed; the screened-out
                // ones were slower.
                for (k, (it, c)) in coarse {
                    match c {
                        Err(e) => out.push((k, it, Err(e))),
                        Ok(_) if !out.iter().any(|o| o.0 == k) => spent += it,
                        Ok(_) => {}
                    }
                }
                return (out, spent);
            }
            spent += coarse.iter().map(|(_, (it, _))| it).sum::<usize>();
            spent += refined.iter().map(|(_, it, _)| it).sum::<usize>();
        }
        // Without continuation: the shortest turn first, the others its duration does not
        // rule out in parallel.
        let fine = shortest_first(
            windings,
            self.lower_s,
            |k| self.fine(hyp, k, self.guess, 1.0, None),
            |(_, r)| match r {
                Some(Ok(s)) => s.duration_s,
                _ => f64::INFINITY,
            },
        );
        out.extend(
            fine.into_iter()
                .filter_map(|(k, (it, r))| r.map(|r| (k, it, r))),
        );
        (out, spent)
    }
}

/// Solves the shortest turn of `windings` (`(turn bound s, k)`, shortest first) first, then in
/// parallel every other winding whose turn bound is below the first one's `bound` (a winding
/// that must turn longer than that cannot win); results in that order. The windings whose
/// turn bound is below `floor_s` (a lower bound on every duration, so on every `bound`) can
/// never be ruled out: they run alongside the first.
fn shortest_first<R: Send>(
    windings: &[(f64, i32)],
    floor_s: f64,
    solve: impl Fn(i32) -> R + Sync,
    bound: impl Fn(&R) -> f64,
) -> Vec<(i32, R)> {
    let Some((&(_, first), others)) = windings.split_first() else {
        return Vec::new();
    };
    let (sure, maybe): (Vec<_>, Vec<_>) = others.iter().partition(|(b, _)| *b < floor_s);
    let mut now: Vec<i32> = vec![first];
    now.extend(sure.iter().map(|(_, k)| *k));
    let mut done: Vec<(i32, R)> = now.par_iter().map(|&k| (k, solve(k))).collect();
    let limit = bound(&done[0].1);
    let later: Vec<i32> = maybe
        .iter()
        .filter(|(turn_bound_s, _)| *turn_bound_s < limit)
        .map(|(_, k)| *k)
        .collect();
    done.extend(later.par_iter().map(|&k| (k, solve(k))).collect::<Vec<_>>());
    // In the order of `windings`.
    let rank = |k: i32| windings.iter().position(|w| w.1 == k);
    done.sort_by_key(|(k, _)| rank(*k));
    done
}

/// The diagnostic of a failed SQP run, with its iterations.
fn failure<T>(f: Failure, hyp: usize, k: i32) -> (usize, Result<T, CollocationError>) {
    match f {
        Failure::Infeasible { iteration } => (
            iteration,
            Err(CollocationError::Infeasible {
                reason: format!(
                    "the linearised subproblem has no solution (SQP iteration \
                     {iteration}, winding {k}, {} wind phase(s))",
                    hyp + 1
                ),
            }),
        ),
        // Only runs given a duration to beat are abandoned (`Leg::fine` takes them apart);
        // anywhere else an abandoned run is one that did not converge.
        Failure::NotConverged(out) | Failure::Outclassed(out) => (
            out.iterations,
            Err(CollocationError::NotConverged {
                iterations: out.iterations,
                defect_residual: out.defect_residual,
                kkt_residual: out.kkt_residual,
            }),
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::{leg, s1};
    use super::*;
    use crate::wind::WindField;
    use nalgebra::Vector3;

    /// `f` given S1 as one leg, in its own piecewise wind or in a constant one, with its
    /// options.
    fn with_s1<R>(constant_wind: Option<Vector3<f64>>, f: impl FnOnce(&Leg, &Options) -> R) -> R {
        let m = s1();
        let wind = constant_wind.map_or_else(|| WindField::new(&m.wind), WindField::constant);
        let problem = leg(&m, &m.limits, &wind, &m.obstacles);
        let options = Options::for_mission(&m);
        let missed = Mutex::new(Vec::new());
        let leg = Leg::new(&problem, &options, None, &missed);
        f(&leg, &options)
    }

    /// S1 in its piecewise wind, winding 0, hypothesis 2 (the leg ends after the switch) on the
    /// coarse grid from the straight-line guess: the SQP lands on a minimiser of the violation
    /// (10.9, not zero) and used to run 24 iterations there, the last 15 at the penalty's cap
    /// with interior-point solves of 35-60 iterations; it now stops after `INFEASIBLE_STALL`.
    #[test]
    fn an_infeasible_stationary_point_is_left_early() {
        with_s1(None, |leg, options| {
            let (iterations, r) = leg.coarse(1, options.intervals / COARSE_DIVISOR, 0);
            assert!(r.is_err(), "winding 0 is infeasible from this start");
            assert!(iterations <= 15, "{iterations} iterations");
        });
    }

    /// S1 in its piecewise wind, winding +1, on the fine grid from its coarse optimum: at
    /// iteration 5 the run is stationary (KKT residual 5.6e-7) at a violation of 3.8e-6, where
    /// it used to take three more iterations (five QPs, their full steps rejected); restored
    /// by least corrections (`sqp::Nlp::restore`), it stops there, at the same duration
    /// (16.4205083 s both ways: the corrections move it by the violation's order, 1e-6, and
    /// so does `tol_defect`).
    #[test]
    fn a_stationary_nearly_feasible_run_is_restored() {
        with_s1(None, |leg, options| {
            let start = match leg.coarse(1, options.intervals / COARSE_DIVISOR, 1).1 {
                Ok((_, traj)) => traj,
                Err(e) => panic!("coarse winding +1: {e}"),
            };
            let (iterations, r) = leg.fine(1, 1, Some(&start), WARM_RHO0, None);
            match r {
                Some(Ok(s)) => {
                    assert!((s.duration_s - 16.4205083).abs() < 1e-6, "{}", s.duration_s);
                    assert!(
                        s.defect_residual <= options.tol_defect,
                        "{}",
                        s.defect_residual
                    );
                }
                other => panic!("winding +1: {other:?}"),
            }
            assert!(iterations <= 5, "{iterations} iterations");
        });
    }

    /// S1 in a 0.3 m/s tailwind: winding +1 (a loop) is within the screening margin on the
    /// coarse grid (17.09 s against 16.57 s) but loses on the fine one (16.95 s against
    /// 16.42 s). Given the winner's duration to beat, its run is abandoned within a few
    /// iterations; run to the end it converges above that duration, so abandoning it changed
    /// nothing.
    #[test]
    fn a_winding_that_cannot_win_is_abandoned() {
        with_s1(Some(Vector3::new(0.3, 0.0, 0.0)), |leg, options| {
            let n = options.intervals / COARSE_DIVISOR;
            let start = |k| match leg.coarse(0, n, k).1 {
                Ok((_, traj)) => traj,
                Err(e) => panic!("coarse winding {k}: {e}"),
            };
            let (w0, w1) = (start(0), start(1));
            let best = match leg.fine(0, 0, Some(&w0), WARM_RHO0, None).1 {
                Some(Ok(s)) => s.duration_s,
                other => panic!("winding 0: {other:?}"),
            };
            let beat = best * (1.0 + OUTCLASS_MARGIN);
            let bar = Bar::new();
            bar.set(beat);
            let (abandoned_after, r) = leg.fine(0, 1, Some(&w1), WARM_RHO0, Some(&bar));
            assert!(r.is_none(), "{r:?}");
            let (converged_after, r) = leg.fine(0, 1, Some(&w1), WARM_RHO0, None);
            match r {
                Some(Ok(s)) => assert!(s.duration_s > beat, "{} against {beat}", s.duration_s),
                other => panic!("winding 1: {other:?}"),
            }
            assert!(
                abandoned_after < converged_after,
                "{abandoned_after} against {converged_after}"
            );
        });
    }

    /// The first winding's bound (here 4 s) rules out the turns at least that long; the turns
    /// shorter than the floor (2 s) run alongside the first; results keep the windings' order.
    #[test]
    fn windings_below_the_floor_are_never_ruled_out() {
        let windings = [(0.0, 0), (1.0, 1), (3.0, -2), (5.0, -1), (30.0, 2)];
        for (limit, expected) in [(4.0, vec![0, 1, -2]), (10.0, vec![0, 1, -2, -1])] {
            let out = shortest_first(&windings, 2.0, |k| k * 10, |_| limit);
            let ks: Vec<i32> = out.iter().map(|(k, _)| *k).collect();
            assert_eq!(ks, expected);
            assert!(out.iter().all(|(k, r)| *r == k * 10));
        }
        // Even a first result that rules everything out leaves the ones below the floor.
        let out = shortest_first(&windings, 2.0, |k| k, |_| 0.0);
        assert_eq!(out.iter().map(|(k, _)| *k).collect::<Vec<_>>(), vec![0, 1]);
    }
}

//! Grid refinement when the re-integration misses: the trapezoidal error grows as h^2, so a
//! long leg may need a finer grid than the mission's `intervals`. The grid is doubled and
//! every winding that missed is solved again from its own solution on the coarser grid,
//! interpolated (Betts, *Practical Methods for Optimal Control*, 2nd ed., 4.7: a solution
//! on one mesh starts the next), with the small proximal weight of a start near the
//! optimum. Windings that failed otherwise on the coarser grid are not tried again. Only if
//! none of these warm starts converges (no solution and no new miss) is the finer grid
//! searched from the caller's starting point, as [`super::solve`] does.

use super::search::{Leg, Missed, Results, WARM_RHO0};
use super::{pick, solve_collecting, CollocationError, Options, Solution};
use crate::plan::trajectory::{LegProblem, Trajectory};
use rayon::prelude::*;
use std::sync::Mutex;

/// [`super::solve`], then up to `refinements` doublings of N while the re-integration misses
/// (module doc). The error is the last grid's.
pub fn solve_refined(
    problem: &LegProblem,
    options: &Options,
    initial_guess: Option<&Trajectory>,
    refinements: u32,
) -> Result<Solution, CollocationError> {
    let missed = Mutex::new(Vec::new());
    let mut result = solve_collecting(problem, options, initial_guess, &missed);
    let mut options = *options;
    for _ in 0..refinements {
        if !matches!(result, Err(CollocationError::Reintegration { .. })) {
            break;
        }
        options.intervals *= 2;
        let mut starts = take(&missed);
        starts.sort_by_key(|s| (s.0, s.1));
        result = from_missed(problem, &options, initial_guess, &starts, &missed);
        if !matches!(result, Ok(_) | Err(CollocationError::Reintegration { .. })) {
            take(&missed);
            result = solve_collecting(problem, &options, initial_guess, &missed);
        }
    }
    result
}

/// The missed solutions collected so far, emptying the list (a poisoned lock, which only a
/// panic could leave, reads as empty).
fn take(missed: &Mutex<Vec<Missed>>) -> Vec<Missed> {
    missed
        .lock()
        .map(|mut m| std::mem::take(&mut *m))
        .unwrap_or_default()
}

/// Each of `starts` on the grid of `options`, from its own samples; the hypotheses in order,
/// the first with a solution giving the fastest of its windings (as [`super::solve`]).
fn from_missed(
    problem: &LegProblem,
    options: &Options,
    guess: Option<&Trajectory>,
    starts: &[Missed],
    missed: &Mutex<Vec<Missed>>,
) -> Result<Solution, CollocationError> {
    let leg = Leg::new(problem, options, guess, missed);
    let mut hypotheses: Vec<usize> = starts.iter().map(|s| s.0).collect();
    hypotheses.dedup();
    let mut iterations = 0;
    let mut last_error = None;
    for hyp in hypotheses {
        let results: Results = starts
            .par_iter()
            .filter(|s| s.0 == hyp)
            .filter_map(|(h, k, samples)| {
                let (it, r) = leg.fine(*h, *k, Some(samples), WARM_RHO0, None);
                r.map(|r| (*k, it, r))
            })
            .collect();
        if let Some(mut s) = pick(results, &mut iterations, &mut last_error) {
            s.total_iterations = iterations;
            return Ok(s);
        }
    }
    Err(last_error.unwrap_or_else(|| {
        CollocationError::Invalid("internal: no missed solution to refine".into())
    }))
}

#[cfg(test)]
mod tests {
    use super::super::tests::{leg, s1};
    use super::*;
    use crate::wind::WindField;

    /// S1 (16.4 s, climb-limited) from the straight-line guess. Its trapezoidal re-integration
    /// error (0.02 m at N = 50 by the peer's figures) grows as h^2: ~0.5 m at N = 10, ~0.13 m
    /// at 20, ~0.03 m at 40. With a 0.2 m tolerance one doubling is needed, with 0.1 m two.
    #[test]
    fn a_missed_grid_is_doubled_from_its_own_solution() {
        let m = s1();
        let wind = WindField::new(&m.wind);
        let problem = leg(&m, &m.limits, &wind, &m.obstacles);
        let options = |intervals, reintegration_tol_m| Options {
            intervals,
            reintegration_tol_m,
            ..Options::default()
        };
        let coarse = options(10, 0.2);
        assert!(matches!(
            super::super::solve(&problem, &coarse, None),
            Err(CollocationError::Reintegration { .. })
        ));
        let refined = solve_refined(&problem, &coarse, None, 1).expect("refined once");
        assert_eq!(refined.trajectory.samples.len(), 21);
        assert!(refined.reintegration_error_m <= 0.2);
        // The same program from the straight-line guess (20 intervals are too few to coarsen):
        // the same optimum (both converge to the SQP's tolerances; 1e-6 relative leaves room
        // for the different paths to it), in more iterations than from the 10-interval
        // solution.
        let direct = super::super::solve(&problem, &options(20, 0.2), None).expect("direct");
        assert!((refined.duration_s - direct.duration_s).abs() <= 1e-6 * direct.duration_s);
        assert!(
            refined.iterations < direct.iterations,
            "warm {} vs cold {}",
            refined.iterations,
            direct.iterations
        );
        // Two doublings for the default tolerance.
        let coarse = options(10, 0.1);
        assert!(matches!(
            solve_refined(&problem, &coarse, None, 1),
            Err(CollocationError::Reintegration { .. })
        ));
        let twice = solve_refined(&problem, &coarse, None, 2).expect("refined twice");
        assert_eq!(twice.trajectory.samples.len(), 41);
        assert!(twice.reintegration_error_m <= 0.1);
    }
}

//! The route solver (issue 6): a duration-constrained vehicle routing problem with service
//! times, an asymmetric travel matrix, optional capacity and fleet bound, independent of
//! mission types. `solve` is the entry point: the exact method up to
//! `exact::MAX_EXACT_CLIENTS` clients, the hybrid genetic search (`genetic::run`) beyond.
//! `vrplib` reads instances, `solution::verify` is the independent checker.
//! Algorithm and figures: `docs/routing.md`.

pub mod error;
pub mod exact;
pub mod genetic;
mod individual;
pub mod instance;
mod local_search;
mod penalty;
mod population;
pub(crate) mod rng;
pub mod solution;
mod split;
pub mod vrplib;

pub use error::{RouteError, VrplibError};
pub use instance::Instance;
pub use solution::{verify, Solution, Violation};

use std::time::Duration;

/// When the search stops and how it draws: stops at the first of `time_limit` (wall clock),
/// `max_iterations` (genetic iterations after the initial population) and `max_stall`
/// (consecutive iterations without a better feasible solution, HGS-CVRP's `nbIter` stopping
/// rule); the last two are deterministic for a given seed. With neither a time limit nor an
/// iteration cap, `DEFAULT_ITERATIONS`.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    pub time_limit: Option<Duration>,
    pub max_iterations: Option<u64>,
    pub max_stall: Option<u64>,
    pub seed: u64,
}

pub const DEFAULT_ITERATIONS: u64 = 20_000;

impl Default for Options {
    fn default() -> Self {
        Options {
            time_limit: None,
            max_iterations: Some(DEFAULT_ITERATIONS),
            max_stall: None,
            seed: 1,
        }
    }
}

/// Solves `instance`: proven optimum for small instances, else the best solution the genetic
/// search finds within `options`. The result is always verified by `solution::verify`.
pub fn solve(instance: &Instance, options: &Options) -> Result<Solution, RouteError> {
    let options = if options.time_limit.is_none() && options.max_iterations.is_none() {
        Options {
            max_iterations: Some(DEFAULT_ITERATIONS),
            ..options.clone()
        }
    } else {
        options.clone()
    };
    match exact::solve_exact(instance) {
        Some(result) => result,
        None => genetic::run(instance, &options),
    }
}

//! `missionc sim --monte-carlo N`: the plan flown N times, each with its own seeded random
//! gusts in place of the mission's, and the spread of the outcomes.
//!
//! The gusts of run k are drawn from `seed` and k alone, so a run is reproducible on its own and
//! the report does not depend on how rayon schedules the runs. Each run has as many gusts as the
//! mission declares (at least two), each the thesis's 1-cosine shape (`wind`), starting
//! uniformly over the planned flight, lasting 10 to 60 s, with a peak of uniform direction
//! (horizontal, and a vertical part up to a third of it) and a magnitude uniform up to the
//! mission's strongest gust (2 m/s when it declares none). The forecast and the Venturi regions
//! are the mission's.

use super::flight::{fly, FlightError};
use crate::ir::{Gust, Mission};
use crate::plan::Plan;
use crate::route::rng::Rng;
use crate::span::Span;
use crate::wind::WindField;
use nalgebra::Vector3;
use rayon::prelude::*;
use serde::Serialize;

/// Peak of the random gusts when the mission declares none, m/s.
pub const DEFAULT_GUST_MPS: f64 = 2.0;

/// Percentiles of one quantity over the runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Percentiles {
    pub p50: f64,
    pub p90: f64,
    pub p99: f64,
    pub max: f64,
}

/// The outcome of one run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RunOutcome {
    pub seed: u64,
    pub success: bool,
    pub max_position_error_m: f64,
    pub rms_position_error_m: f64,
    pub min_clearance_m: Option<f64>,
    /// The flight diverged (its errors are then not counted in the percentiles).
    pub diverged: bool,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MonteCarloReport {
    pub runs: usize,
    pub successes: usize,
    pub success_rate: f64,
    pub max_position_error_m: Percentiles,
    pub rms_position_error_m: Percentiles,
    pub outcomes: Vec<RunOutcome>,
}

impl MonteCarloReport {
    /// Whether every number of the report is finite (the JSON writer's precondition).
    pub fn is_finite(&self) -> bool {
        let q = |p: &Percentiles| [p.p50, p.p90, p.p99, p.max];
        let outcomes = self.outcomes.iter().flat_map(|o| {
            [
                o.max_position_error_m,
                o.rms_position_error_m,
                o.min_clearance_m.unwrap_or(0.0),
            ]
        });
        q(&self.max_position_error_m)
            .into_iter()
            .chain(q(&self.rms_position_error_m))
            .chain(std::iter::once(self.success_rate))
            .chain(outcomes)
            .all(f64::is_finite)
    }
}

/// Nearest-rank percentile of sorted values (`q` in (0, 1]).
fn percentile(sorted: &[f64], q: f64) -> f64 {
    let rank = (q * sorted.len() as f64).ceil() as usize;
    sorted[rank.clamp(1, sorted.len()) - 1]
}

fn percentiles(mut values: Vec<f64>) -> Percentiles {
    values.sort_by(f64::total_cmp);
    if values.is_empty() {
        return Percentiles {
            p50: 0.0,
            p90: 0.0,
            p99: 0.0,
            max: 0.0,
        };
    }
    Percentiles {
        p50: percentile(&values, 0.5),
        p90: percentile(&values, 0.9),
        p99: percentile(&values, 0.99),
        max: values[values.len() - 1],
    }
}

/// `value` of the runs that did not diverge.
fn flown(outcomes: &[RunOutcome], value: impl Fn(&RunOutcome) -> f64) -> Vec<f64> {
    outcomes.iter().filter(|o| !o.diverged).map(value).collect()
}

/// The seed of run `k` (SplitMix of the pair, so neighbouring runs are unrelated).
pub fn run_seed(seed: u64, k: usize) -> u64 {
    Rng::new(seed ^ (k as u64).wrapping_mul(0xD1B5_4A32_D192_ED03)).next_u64()
}

/// The mission's wind with random gusts in place of its own.
pub fn random_wind(mission: &Mission, plan: &Plan, seed: u64) -> WindField {
    let mut rng = Rng::new(seed);
    let flight_end_s = plan
        .tours
        .iter()
        .flat_map(|t| t.legs.last().map(|l| l.start_s + l.trajectory.duration_s()))
        .fold(
            plan.reference.as_ref().map_or(0.0, |r| r.duration_s()),
            f64::max,
        )
        .max(1.0);
    let strongest = mission
        .wind
        .gusts
        .iter()
        .map(|g| g.peak_mps.norm())
        .fold(0.0, f64::max);
    let peak = if strongest > 0.0 {
        strongest
    } else {
        DEFAULT_GUST_MPS
    };
    let count = mission.wind.gusts.len().max(2);
    let mut wind = mission.wind.clone();
    wind.gusts = (0..count)
        .map(|i| {
            let start_s = rng.unit() * flight_end_s;
            let duration_s = 10.0 + 50.0 * rng.unit();
            let heading = std::f64::consts::TAU * rng.unit();
            let vertical = (2.0 * rng.unit() - 1.0) / 3.0;
            let direction = Vector3::new(heading.cos(), heading.sin(), vertical).normalize();
            Gust {
                name: format!("random {}", i + 1),
                peak_mps: direction * (peak * rng.unit()),
                start_s,
                duration_s,
                span: Span::default(),
            }
        })
        .collect();
    WindField::new(&wind)
}

/// Flies `runs` seeded variants of the flight (in parallel).
pub fn monte_carlo(
    mission: &Mission,
    plan: &Plan,
    runs: usize,
    seed: u64,
) -> Result<MonteCarloReport, FlightError> {
    let outcomes: Vec<RunOutcome> = (0..runs)
        .into_par_iter()
        .map(|k| {
            let s = run_seed(seed, k);
            match fly(mission, plan, &random_wind(mission, plan, s)) {
                Ok(f) => Ok(RunOutcome {
                    seed: s,
                    success: f.report.success,
                    max_position_error_m: f.report.max_position_error_m,
                    rms_position_error_m: f.report.rms_position_error_m,
                    min_clearance_m: f.report.min_clearance_m,
                    diverged: false,
                }),
                // A run the gusts drove out of the model's domain is a failed run (its seed
                // says which); a flight that cannot be set up fails them all alike.
                Err(FlightError::Diverged { .. }) => Ok(RunOutcome {
                    seed: s,
                    success: false,
                    max_position_error_m: 0.0,
                    rms_position_error_m: 0.0,
                    min_clearance_m: None,
                    diverged: true,
                }),
                Err(e) => Err(e),
            }
        })
        .collect::<Result<_, FlightError>>()?;
    let successes = outcomes.iter().filter(|o| o.success).count();
    Ok(MonteCarloReport {
        runs,
        successes,
        success_rate: if runs == 0 {
            0.0
        } else {
            successes as f64 / runs as f64
        },
        max_position_error_m: percentiles(flown(&outcomes, |o| o.max_position_error_m)),
        rms_position_error_m: percentiles(flown(&outcomes, |o| o.rms_position_error_m)),
        outcomes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_rank_percentiles() {
        let p = percentiles((1..=100).map(f64::from).rev().collect());
        assert_eq!((p.p50, p.p90, p.p99, p.max), (50.0, 90.0, 99.0, 100.0));
        let one = percentiles(vec![3.0]);
        assert_eq!((one.p50, one.p99), (3.0, 3.0));
    }

    #[test]
    fn runs_are_reproducible_and_differ() {
        let mission = crate::check_source(include_str!("../../missions/example-3-1.mission"))
            .mission
            .expect("checks");
        let plan = crate::plan::compile(&mission).expect("plans");
        let a = monte_carlo(&mission, &plan, 4, 7).expect("flies");
        let b = monte_carlo(&mission, &plan, 4, 7).expect("flies");
        assert_eq!(a, b);
        let seeds: std::collections::BTreeSet<u64> = a.outcomes.iter().map(|o| o.seed).collect();
        assert_eq!(seeds.len(), 4);
        // Different gusts give different flights.
        let errors: std::collections::BTreeSet<u64> = a
            .outcomes
            .iter()
            .map(|o| o.rms_position_error_m.to_bits())
            .collect();
        assert!(errors.len() > 1, "{a:?}");
        assert!(a.success_rate >= 0.0 && a.success_rate <= 1.0);
    }
}

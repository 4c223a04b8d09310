//! Hybrid genetic search (Vidal et al. 2012, "A hybrid genetic algorithm for multidepot and
//! periodic vehicle routing problems"; Vidal 2022, "Hybrid genetic search for the CVRP:
//! open-source implementation and SWAP* neighborhood"), for capacity *and* duration limits on
//! an asymmetric matrix: giant tours, order crossover, Split, local search on penalised costs,
//! repair, adaptive penalties, a population ranked by biased fitness, and restarts.
//! Parameters are HGS-CVRP's defaults. Reproducible from the seed for a fixed iteration count.

use super::error::RouteError;
use super::individual::Individual;
use super::instance::Instance;
use super::local_search::{neighbours, LocalSearch};
use super::penalty::{adapt, Penalties};
use super::population::{Population, MU};
use super::rng::Rng;
use super::solution::{verify, Solution};
use super::split::split;
use super::Options;
use std::collections::VecDeque;
use std::time::Instant;

/// Granular neighbourhood size (HGS-CVRP: 20).
const GRANULAR: usize = 20;
/// Iterations without improvement of the best feasible solution before a restart.
const RESTART_AFTER: u64 = 20_000;
/// Penalties are adapted every this many local searches, from the last this many outcomes.
const PENALTY_PERIOD: usize = 100;

struct Search<'a> {
    instance: &'a Instance,
    local_search: LocalSearch<'a>,
    penalties: Penalties,
    population: Population,
    rng: Rng,
    fleet: Option<usize>,
    /// Tours available to the local search (empty tours included).
    route_count: usize,
    load_feasible: VecDeque<bool>,
    duration_feasible: VecDeque<bool>,
    best: Option<Individual>,
    deadline: Option<Instant>,
}

/// Runs the genetic search until `options` stops it; returns the best feasible solution.
pub fn run(instance: &Instance, options: &Options) -> Result<Solution, RouteError> {
    instance.check_servable()?;
    let n = instance.clients();
    if n == 0 {
        return Ok(Solution {
            routes: Vec::new(),
            cost: 0.0,
            proven_optimal: true,
            iterations: 0,
        });
    }
    let penalties = Penalties::initial(instance);
    let mut search = Search {
        instance,
        local_search: LocalSearch::new(instance, neighbours(instance, GRANULAR.min(n - 1))),
        penalties,
        population: Population::default(),
        rng: Rng::new(options.seed),
        fleet: instance.max_vehicles(),
        route_count: route_estimate(instance),
        load_feasible: VecDeque::new(),
        duration_feasible: VecDeque::new(),
        best: None,
        deadline: options.time_limit.map(|t| Instant::now() + t),
    };
    if search.fleet.is_none() {
        // One tour per client is feasible (every client passed `check_servable`).
        let singles = (1..=n).map(|c| vec![c]).collect();
        search.best = Some(Individual::new(instance, &penalties, singles));
    }
    let max_iterations = options.max_iterations.unwrap_or(u64::MAX);
    let max_stall = options.max_stall.unwrap_or(u64::MAX);
    let mut iterations = 0u64;
    let mut since_improvement = 0u64;
    // Unlike `since_improvement`, not reset by a restart.
    let mut stall = 0u64;
    search.initialise();
    while iterations < max_iterations && stall < max_stall && !search.out_of_time() {
        iterations += 1;
        let first = search
            .population
            .select(&search.penalties, &mut search.rng)
            .tour
            .clone();
        let second = search
            .population
            .select(&search.penalties, &mut search.rng)
            .tour
            .clone();
        let child = order_crossover(&first, &second, &mut search.rng);
        if search.educate(child) {
            since_improvement = 0;
            stall = 0;
        } else {
            since_improvement += 1;
            stall += 1;
        }
        if iterations % PENALTY_PERIOD as u64 == 0 {
            search.adapt_penalties();
        }
        if since_improvement >= RESTART_AFTER {
            search.population.clear();
            search.initialise();
            since_improvement = 0;
        }
    }
    let best = search.best.ok_or(RouteError::NoFeasibleSolution {
        vehicles: instance.max_vehicles().unwrap_or(n),
    })?;
    let cost = verify(instance, &best.routes).map_err(|v| RouteError::InvalidInstance {
        reason: format!("internal: the search returned an infeasible solution: {v:?}"),
    })?;
    Ok(Solution {
        routes: best.routes,
        cost,
        proven_optimal: false,
        iterations,
    })
}

/// Tours offered to the local search for a free fleet: HGS's ceil(1.3 demand / capacity) + 3,
/// with a duration analogue (service plus the cheapest arc into each client, over the limit).
fn route_estimate(instance: &Instance) -> usize {
    if let Some(k) = instance.max_vehicles() {
        return k.max(1);
    }
    let n = instance.clients();
    let mut estimate = 1.0f64;
    if let Some(q) = instance.capacity().filter(|q| *q > 0.0) {
        let demand: f64 = (1..=n).map(|c| instance.demand(c)).sum();
        estimate = estimate.max(1.3 * demand / q);
    }
    if let Some(l) = instance.max_duration().filter(|l| *l > 0.0) {
        let work: f64 = (1..=n)
            .map(|c| {
                let arrive = (0..=n)
                    .filter(|&j| j != c)
                    .map(|j| instance.travel(j, c))
                    .fold(f64::INFINITY, f64::min);
                instance.service(c) + arrive
            })
            .sum();
        estimate = estimate.max(1.3 * work / l);
    }
    (estimate.ceil() as usize + 3).min(n)
}

impl Search<'_> {
    fn out_of_time(&self) -> bool {
        self.deadline.is_some_and(|d| Instant::now() >= d)
    }

    /// 4 mu random giant tours, educated (HGS-CVRP's initial population).
    fn initialise(&mut self) {
        let n = self.instance.clients();
        for k in 0..4 * MU {
            if k > 0 && self.out_of_time() {
                break;
            }
            let mut tour: Vec<usize> = (1..=n).collect();
            self.rng.shuffle(&mut tour);
            self.educate(tour);
        }
    }

    fn improve(&mut self, routes: &[Vec<usize>], penalties: Penalties) -> Individual {
        let count = self
            .route_count
            .max(routes.len() + usize::from(self.fleet.is_none()));
        let count = self.fleet.map_or(count, |k| k.max(1));
        let out = self
            .local_search
            .run(routes, count, penalties, &mut self.rng);
        Individual::new(self.instance, &self.penalties, out)
    }

    /// Split, local search, insertion, and repair of half the infeasible children (local
    /// search with penalties x10, then x100). Returns whether the best solution improved.
    fn educate(&mut self, tour: Vec<usize>) -> bool {
        let routes = split(self.instance, &self.penalties, &tour, self.fleet);
        let child = self.improve(&routes, self.penalties);
        self.record(&child);
        let mut improved = self.consider_best(&child);
        let feasible = child.is_feasible();
        let routes = child.routes.clone();
        self.population.add(child, &self.penalties);
        if !feasible && self.rng.unit() < 0.5 {
            for factor in [10.0, 100.0] {
                let repaired = self.improve(&routes, self.penalties.scaled(factor));
                if repaired.is_feasible() {
                    improved |= self.consider_best(&repaired);
                    self.population.add(repaired, &self.penalties);
                    break;
                }
            }
        }
        improved
    }

    fn record(&mut self, child: &Individual) {
        for (queue, ok) in [
            (&mut self.load_feasible, child.excess_load <= 0.0),
            (&mut self.duration_feasible, child.excess_duration <= 0.0),
        ] {
            queue.push_back(ok);
            if queue.len() > PENALTY_PERIOD {
                queue.pop_front();
            }
        }
    }

    fn consider_best(&mut self, candidate: &Individual) -> bool {
        let better = candidate.is_feasible()
            && self
                .best
                .as_ref()
                .is_none_or(|b| candidate.travel < b.travel - 1e-9);
        if better {
            self.best = Some(candidate.clone());
        }
        better
    }

    fn adapt_penalties(&mut self) {
        let share =
            |q: &VecDeque<bool>| q.iter().filter(|&&b| b).count() as f64 / q.len().max(1) as f64;
        if self.instance.capacity().is_some() {
            self.penalties.load_weight =
                adapt(self.penalties.load_weight, share(&self.load_feasible));
        }
        if self.instance.max_duration().is_some() {
            self.penalties.duration_weight = adapt(
                self.penalties.duration_weight,
                share(&self.duration_feasible),
            );
        }
        self.population.penalties_changed();
    }
}

/// Order crossover (OX, Oliver et al. 1987) on giant tours: a random circular slice of the
/// first parent, the rest in the second parent's order from the slice's end.
pub(crate) fn order_crossover(first: &[usize], second: &[usize], rng: &mut Rng) -> Vec<usize> {
    let n = first.len();
    if n < 2 {
        return first.to_vec();
    }
    let start = rng.below(n);
    let mut end = rng.below(n);
    while end == start {
        end = rng.below(n);
    }
    let max = first.iter().copied().max().unwrap_or(0);
    let mut taken = vec![false; max + 1];
    let mut child = vec![0; n];
    let mut j = start;
    loop {
        child[j] = first[j];
        taken[first[j]] = true;
        if j == end {
            break;
        }
        j = (j + 1) % n;
    }
    let mut place = (end + 1) % n;
    for k in 1..=n {
        let c = second[(end + k) % n];
        if !taken[c] {
            child[place] = c;
            place = (place + 1) % n;
        }
    }
    child
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn order_crossover_keeps_a_slice_and_is_a_permutation() {
        let mut rng = Rng::new(3);
        let a: Vec<usize> = (1..=9).collect();
        let b: Vec<usize> = (1..=9).rev().collect();
        for _ in 0..50 {
            let c = order_crossover(&a, &b, &mut rng);
            let mut sorted = c.clone();
            sorted.sort_unstable();
            assert_eq!(sorted, a);
            // At least two consecutive positions come from the first parent.
            assert!(
                c.iter().zip(&a).filter(|(x, y)| x == y).count() >= 2,
                "{c:?}"
            );
        }
    }
}

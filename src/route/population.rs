//! The population of HGS (Vidal et al. 2012; Vidal 2022, sec. 3.1): a feasible and an
//! infeasible subpopulation, each grown to mu + lambda and cut back to mu by removing clones
//! first, then the worst *biased fitness* (rank by penalised cost plus (1 - elite / size)
//! times rank by diversity contribution, the mean broken-pairs distance to the closest few).

use super::individual::Individual;
use super::penalty::Penalties;
use super::rng::Rng;

pub(crate) const MU: usize = 25;
pub(crate) const LAMBDA: usize = 40;
const ELITE: usize = 4;
const CLOSE: usize = 5;

#[derive(Default)]
struct SubPopulation {
    members: Vec<Individual>,
    distances: Vec<Vec<f64>>,
    /// Biased fitness, recomputed when members or penalties change.
    fitness: Option<Vec<f64>>,
}

impl SubPopulation {
    fn add(&mut self, individual: Individual, penalties: &Penalties) {
        let row: Vec<f64> = self
            .members
            .iter()
            .map(|m| m.distance(&individual))
            .collect();
        for (k, d) in row.iter().enumerate() {
            self.distances[k].push(*d);
        }
        let mut own = row;
        own.push(0.0);
        self.distances.push(own);
        self.members.push(individual);
        self.fitness = None;
        if self.members.len() > MU + LAMBDA {
            while self.members.len() > MU {
                self.remove_worst(penalties);
            }
        }
    }

    fn fitness(&mut self, penalties: &Penalties) -> &[f64] {
        if self.fitness.is_none() {
            self.fitness = Some(self.compute_fitness(penalties));
        }
        self.fitness.as_deref().unwrap_or(&[])
    }

    fn diversity(&self, k: usize) -> f64 {
        let mut d: Vec<f64> = (0..self.members.len())
            .filter(|&j| j != k)
            .map(|j| self.distances[k][j])
            .collect();
        let take = CLOSE.min(d.len());
        if take == 0 {
            return 0.0;
        }
        d.select_nth_unstable_by(take - 1, f64::total_cmp);
        d[..take].iter().sum::<f64>() / take as f64
    }

    fn compute_fitness(&self, penalties: &Penalties) -> Vec<f64> {
        let m = self.members.len();
        if m <= 1 {
            return vec![0.0; m];
        }
        let diversity: Vec<f64> = (0..m).map(|k| self.diversity(k)).collect();
        let mut by_cost: Vec<usize> = (0..m).collect();
        let cost: Vec<f64> = self
            .members
            .iter()
            .map(|i| i.penalised(penalties))
            .collect();
        by_cost.sort_by(|&a, &b| cost[a].total_cmp(&cost[b]));
        let mut by_diversity: Vec<usize> = (0..m).collect();
        by_diversity.sort_by(|&a, &b| diversity[b].total_cmp(&diversity[a]));
        let scale = (m - 1) as f64;
        let mut fit = vec![0.0; m];
        let div_weight = if ELITE >= m {
            0.0
        } else {
            1.0 - ELITE as f64 / m as f64
        };
        for (rank, &k) in by_cost.iter().enumerate() {
            fit[k] += rank as f64 / scale;
        }
        for (rank, &k) in by_diversity.iter().enumerate() {
            fit[k] += div_weight * rank as f64 / scale;
        }
        fit
    }

    fn remove_worst(&mut self, penalties: &Penalties) {
        let fit = self.compute_fitness(penalties);
        let m = self.members.len();
        let is_clone = |k: usize| (0..m).any(|j| j != k && self.distances[k][j] < 1e-12);
        let worst = (0..m)
            .max_by(|&a, &b| {
                is_clone(a)
                    .cmp(&is_clone(b))
                    .then(fit[a].total_cmp(&fit[b]))
            })
            .unwrap_or(0);
        self.members.swap_remove(worst);
        self.distances.swap_remove(worst);
        for row in &mut self.distances {
            row.swap_remove(worst);
        }
        self.fitness = None;
    }
}

#[derive(Default)]
pub(crate) struct Population {
    feasible: SubPopulation,
    infeasible: SubPopulation,
}

impl Population {
    pub(crate) fn add(&mut self, individual: Individual, penalties: &Penalties) {
        if individual.is_feasible() {
            self.feasible.add(individual, penalties);
        } else {
            self.infeasible.add(individual, penalties);
        }
    }

    pub(crate) fn len(&self) -> usize {
        self.feasible.members.len() + self.infeasible.members.len()
    }

    pub(crate) fn clear(&mut self) {
        *self = Population::default();
    }

    /// Penalties changed: the infeasible ranking must be recomputed.
    pub(crate) fn penalties_changed(&mut self) {
        self.infeasible.fitness = None;
    }

    /// Binary tournament on biased fitness over both subpopulations (non-empty population).
    pub(crate) fn select(&mut self, penalties: &Penalties, rng: &mut Rng) -> &Individual {
        let total = self.len().max(1);
        let (a, b) = (rng.below(total), rng.below(total));
        let nf = self.feasible.members.len();
        let fa = self.score(a, nf, penalties);
        let fb = self.score(b, nf, penalties);
        let pick = if fb < fa { b } else { a };
        if pick < nf {
            &self.feasible.members[pick]
        } else {
            &self.infeasible.members[pick - nf]
        }
    }

    fn score(&mut self, k: usize, nf: usize, penalties: &Penalties) -> f64 {
        if k < nf {
            self.feasible.fitness(penalties)[k]
        } else {
            self.infeasible
                .fitness(penalties)
                .get(k - nf)
                .copied()
                .unwrap_or(f64::INFINITY)
        }
    }
}

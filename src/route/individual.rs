//! An individual of the genetic search: a giant tour (the chromosome), its tours, its cost
//! split into travel and excesses, and the successor/predecessor arrays of the broken-pairs
//! distance (Vidal 2022, sec. 3.2).

use super::instance::Instance;
use super::penalty::Penalties;
use super::solution::route_travel;

#[derive(Debug, Clone)]
pub(crate) struct Individual {
    pub tour: Vec<usize>,
    pub routes: Vec<Vec<usize>>,
    pub travel: f64,
    pub excess_load: f64,
    pub excess_duration: f64,
    successor: Vec<usize>,
    predecessor: Vec<usize>,
}

impl Individual {
    /// Evaluates `routes` from the instance alone (the same sums as `solution::verify`).
    pub(crate) fn new(instance: &Instance, limits: &Penalties, routes: Vec<Vec<usize>>) -> Self {
        let n = instance.clients();
        let (mut travel, mut excess_load, mut excess_duration) = (0.0, 0.0, 0.0);
        let mut successor = vec![0; n + 1];
        let mut predecessor = vec![0; n + 1];
        for route in &routes {
            let t = route_travel(instance, route);
            let service: f64 = route.iter().map(|&c| instance.service(c)).sum();
            let load: f64 = route.iter().map(|&c| instance.demand(c)).sum();
            travel += t;
            excess_load += limits.excess_load(load);
            excess_duration += limits.excess_duration(t + service);
            for (k, &c) in route.iter().enumerate() {
                predecessor[c] = if k == 0 { 0 } else { route[k - 1] };
                successor[c] = route.get(k + 1).copied().unwrap_or(0);
            }
        }
        Individual {
            tour: routes.concat(),
            routes,
            travel,
            excess_load,
            excess_duration,
            successor,
            predecessor,
        }
    }

    pub(crate) fn penalised(&self, p: &Penalties) -> f64 {
        self.travel + p.load_weight * self.excess_load + p.duration_weight * self.excess_duration
    }

    pub(crate) fn is_feasible(&self) -> bool {
        self.excess_load <= 0.0 && self.excess_duration <= 0.0
    }

    /// Broken-pairs distance: the share of clients whose neighbours differ (HGS-CVRP).
    pub(crate) fn distance(&self, other: &Individual) -> f64 {
        let n = self.successor.len() - 1;
        if n == 0 {
            return 0.0;
        }
        let mut broken = 0usize;
        for i in 1..=n {
            let (s, p) = (self.successor[i], self.predecessor[i]);
            if s != other.successor[i] && s != other.predecessor[i] {
                broken += 1;
            }
            if p == 0 && other.predecessor[i] != 0 && other.successor[i] != 0 {
                broken += 1;
            }
        }
        broken as f64 / n as f64
    }
}

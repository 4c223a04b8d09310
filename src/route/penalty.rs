//! Penalised infeasibility (Vidal 2022, sec. 3): a tour over its capacity or duration limit is
//! allowed during the search and costs `travel + w_load * excess_load + w_duration *
//! excess_duration`; the weights adapt so that about a fifth of the local-search outputs stay
//! feasible for each constraint.

use super::instance::Instance;

/// The limits and the current penalty weights, copied out of the instance for the hot loops.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Penalties {
    pub capacity: f64,
    pub max_duration: f64,
    pub load_weight: f64,
    pub duration_weight: f64,
}

impl Penalties {
    /// Initial weights as in HGS-CVRP: load weight = max travel / max demand clamped to
    /// [0.1, 1000]; duration is in travel units, so its weight starts at 1.
    pub(crate) fn initial(instance: &Instance) -> Self {
        let n = instance.size();
        let max_travel = (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .map(|(i, j)| instance.travel(i, j))
            .fold(0.0, f64::max);
        let max_demand = (1..n).map(|i| instance.demand(i)).fold(0.0, f64::max);
        let load_weight = if max_demand > 0.0 {
            (max_travel / max_demand).clamp(0.1, 1000.0)
        } else {
            1.0
        };
        Penalties {
            capacity: instance.capacity().unwrap_or(f64::INFINITY),
            max_duration: instance.max_duration().unwrap_or(f64::INFINITY),
            load_weight,
            duration_weight: 1.0,
        }
    }

    pub(crate) fn scaled(self, factor: f64) -> Self {
        Penalties {
            load_weight: self.load_weight * factor,
            duration_weight: self.duration_weight * factor,
            ..self
        }
    }

    pub(crate) fn excess_load(&self, load: f64) -> f64 {
        (load - self.capacity).max(0.0)
    }

    pub(crate) fn excess_duration(&self, duration: f64) -> f64 {
        (duration - self.max_duration).max(0.0)
    }

    /// Penalised cost of one tour from its travel, load and service totals.
    #[inline]
    pub(crate) fn route_cost(&self, travel: f64, load: f64, service: f64) -> f64 {
        travel
            + self.load_weight * self.excess_load(load)
            + self.duration_weight * self.excess_duration(travel + service)
    }
}

/// Adapts a penalty weight from the feasible fraction of the last local-search outputs:
/// x1.2 below 15 %, x0.85 above 25 % (HGS-CVRP's target 20 % +- 5 %), kept in [0.1, 1e5].
pub(crate) fn adapt(weight: f64, feasible_fraction: f64) -> f64 {
    const TARGET: f64 = 0.2;
    if feasible_fraction < TARGET - 0.05 {
        (weight * 1.2).min(1e5)
    } else if feasible_fraction > TARGET + 0.05 {
        (weight * 0.85).max(0.1)
    } else {
        weight
    }
}

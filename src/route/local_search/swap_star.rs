//! SWAP* (Vidal 2022, "Hybrid genetic search for the CVRP: open-source implementation and
//! SWAP* neighborhood", sec. 4): exchange a client u of one tour with a client v of another,
//! each re-inserted at its best position in the other tour rather than in the other's place.
//! For each pair of tours, the three cheapest insertion positions of every client into the
//! other tour are computed once; the best position of u once v is removed is then among those
//! three or v's own place (the paper's Theorem 1), so all |U| |V| exchanges are priced in
//! O(|U| |V|). Relocating u (or v) alone to its best position is priced on the way, as HGS
//! does.
//!
//! Insertions and removals are priced arc by arc, so the move is exact on an asymmetric matrix
//! (nothing is reversed). The penalised cost of each tour is recomputed from its new travel,
//! load and service, so duration excess is priced exactly too.
//!
//! Tour pairs: HGS limits SWAP* to tours whose polar sectors around the depot overlap, which
//! needs coordinates; missions only have a travel matrix. Here two tours are paired when a
//! client of one has a granular neighbour (see `neighbours`) in the other: the same
//! "these tours are close" test, from the matrix alone, for every instance.

use super::{LocalSearch, IMPROVEMENT};

/// The three cheapest insertion positions (node after which to insert) and their costs.
#[derive(Debug, Clone, Copy)]
pub(super) struct ThreeBest {
    cost: [f64; 3],
    after: [usize; 3],
}

const NONE: usize = usize::MAX;

impl Default for ThreeBest {
    fn default() -> Self {
        ThreeBest {
            cost: [f64::INFINITY; 3],
            after: [NONE; 3],
        }
    }
}

impl ThreeBest {
    fn offer(&mut self, cost: f64, after: usize) {
        if cost >= self.cost[2] {
            return;
        }
        let mut k = 2;
        while k > 0 && cost < self.cost[k - 1] {
            self.cost[k] = self.cost[k - 1];
            self.after[k] = self.after[k - 1];
            k -= 1;
        }
        self.cost[k] = cost;
        self.after[k] = after;
    }
}

/// The best SWAP* (or relocation) found for one pair of tours.
struct Best {
    delta: f64,
    /// (client, node after which it goes) for each of the one or two clients moved.
    moves: [Option<(usize, usize)>; 2],
}

impl LocalSearch<'_> {
    /// One SWAP* sweep over the tour pairs that are neighbours and changed since last tried.
    /// Returns whether a move was applied.
    pub(super) fn swap_star_phase(&mut self, loop_id: u32) -> bool {
        let count = self.routes.len();
        let mut improved = false;
        let mut adjacent = self.adjacent_routes();
        for k in 0..count {
            let ru = self.route_order[k];
            let last = self.routes[ru].last_swap_star;
            self.routes[ru].last_swap_star = self.moves;
            for l in 0..count {
                let rv = self.route_order[l];
                if ru >= rv || self.routes[ru].clients == 0 || self.routes[rv].clients == 0 {
                    continue;
                }
                let changed = self.routes[ru]
                    .last_modified
                    .max(self.routes[rv].last_modified);
                if (loop_id > 0 && changed <= last) || !adjacent[ru * count + rv] {
                    continue;
                }
                #[cfg(test)]
                let before = self.total();
                if self.swap_star(ru, rv).is_some() {
                    #[cfg(test)]
                    self.assert_improved(before);
                    improved = true;
                    adjacent = self.adjacent_routes();
                }
            }
        }
        improved
    }

    /// `adjacent[a * count + b]`: a client of tour a has a granular neighbour in tour b.
    fn adjacent_routes(&self) -> Vec<bool> {
        let count = self.routes.len();
        let mut adjacent = vec![false; count * count];
        for u in 1..self.neighbours.len() {
            let ru = self.nodes[u].route;
            for &v in &self.neighbours[u] {
                let rv = self.nodes[v].route;
                adjacent[ru * count + rv] = true;
                adjacent[rv * count + ru] = true;
            }
        }
        adjacent
    }

    /// For every client of tour `from`: its removal gain (travel change, negative when the
    /// detour was positive) and its three best insertions into tour `to`.
    fn preprocess_insertions(&mut self, from: usize, to: usize) {
        let mut u = self.nodes[self.routes[from].start].next;
        while !self.nodes[u].depot {
            let (p, x) = (self.nodes[u].prev, self.nodes[u].next);
            self.removal[u] = self.t(p, x) - self.t(p, u) - self.t(u, x);
            let slot = self.slot(to, u);
            if self.inserted_at[slot] >= self.routes[to].last_modified {
                u = x;
                continue;
            }
            let mut best = ThreeBest::default();
            let mut after = self.routes[to].start;
            while !self.nodes[after].depot || after == self.routes[to].start {
                let next = self.nodes[after].next;
                best.offer(
                    self.t(after, u) + self.t(u, next) - self.t(after, next),
                    after,
                );
                after = next;
            }
            self.insertions[slot] = best;
            self.inserted_at[slot] = self.moves;
            u = x;
        }
    }

    /// Index of u's insertions into tour r.
    fn slot(&self, r: usize, u: usize) -> usize {
        r * (self.instance.clients() + 1) + u
    }

    /// Cheapest insertion of u into v's tour once v is removed: one of u's three best
    /// positions not next to v, or v's place. Returns (travel change, node to insert after).
    fn insert_without(&self, u: usize, v: usize) -> (f64, usize) {
        let best = &self.insertions[self.slot(self.nodes[v].route, u)];
        let mut found = None;
        for k in 0..3 {
            let after = best.after[k];
            if after == NONE {
                break;
            }
            if after != v && self.nodes[after].next != v {
                found = Some((best.cost[k], after));
                break;
            }
        }
        let (pv, nv) = (self.nodes[v].prev, self.nodes[v].next);
        let in_place = self.t(pv, u) + self.t(u, nv) - self.t(pv, nv);
        match found {
            Some((cost, after)) if cost <= in_place => (cost, after),
            _ => (in_place, pv),
        }
    }

    /// The best SWAP* between tours ru and rv (or relocation of one client to its best place in
    /// the other tour); applied when it lowers the penalised cost. Returns the cost change
    /// applied.
    fn swap_star(&mut self, ru: usize, rv: usize) -> Option<f64> {
        self.preprocess_insertions(ru, rv);
        self.preprocess_insertions(rv, ru);
        let p = self.penalties;
        let (a, b) = (&self.routes[ru], &self.routes[rv]);
        let (cost_a, cost_b) = (a.cost, b.cost);
        let mut best = Best {
            delta: -IMPROVEMENT,
            moves: [None, None],
        };
        let mut u = self.nodes[a.start].next;
        while !self.nodes[u].depot {
            let (du, su) = (self.demand(u), self.service(u));
            // u alone to its best place in rv.
            let best_u = &self.insertions[self.slot(rv, u)];
            let (to_v, after) = (best_u.cost[0], best_u.after[0]);
            let delta = p.route_cost(a.travel + self.removal[u], a.load - du, a.service - su)
                + p.route_cost(b.travel + to_v, b.load + du, b.service + su)
                - cost_a
                - cost_b;
            if delta < best.delta {
                best = Best {
                    delta,
                    moves: [Some((u, after)), None],
                };
            }
            let mut v = self.nodes[b.start].next;
            while !self.nodes[v].depot {
                let (dv, sv) = (self.demand(v), self.service(v));
                let (into_v, after_u) = self.insert_without(u, v);
                let (into_u, after_v) = self.insert_without(v, u);
                let delta = p.route_cost(
                    a.travel + self.removal[u] + into_u,
                    a.load - du + dv,
                    a.service - su + sv,
                ) + p.route_cost(
                    b.travel + self.removal[v] + into_v,
                    b.load - dv + du,
                    b.service - sv + su,
                ) - cost_a
                    - cost_b;
                if delta < best.delta {
                    best = Best {
                        delta,
                        moves: [Some((u, after_u)), Some((v, after_v))],
                    };
                }
                v = self.nodes[v].next;
            }
            u = self.nodes[u].next;
        }
        // v alone to its best place in ru.
        let mut v = self.nodes[b.start].next;
        while !self.nodes[v].depot {
            let (dv, sv) = (self.demand(v), self.service(v));
            let best_v = &self.insertions[self.slot(ru, v)];
            let (to_u, after) = (best_v.cost[0], best_v.after[0]);
            let delta = p.route_cost(a.travel + to_u, a.load + dv, a.service + sv)
                + p.route_cost(b.travel + self.removal[v], b.load - dv, b.service - sv)
                - cost_a
                - cost_b;
            if delta < best.delta {
                best = Best {
                    delta,
                    moves: [Some((v, after)), None],
                };
            }
            v = self.nodes[v].next;
        }
        best.moves[0]?;
        for (client, after) in best.moves.into_iter().flatten() {
            self.insert_after(client, after);
        }
        self.applied(ru, rv);
        Some(best.delta)
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::{asymmetric, penalised, random_tours};
    use super::super::{neighbours, Penalties};
    use super::*;
    use crate::route::rng::Rng;

    #[test]
    fn swap_star_changes_the_cost_by_exactly_what_it_priced() {
        // Random asymmetric instances with a binding duration limit, random tours: every
        // applied SWAP* (or relocation) must change the recomputed penalised cost by the delta
        // it was chosen for, keep every client once, and lower the cost.
        let mut applied = 0;
        for seed in 0..12 {
            let inst = asymmetric(30, seed).with_max_duration(250.0).unwrap();
            let mut p = Penalties::initial(&inst);
            p.duration_weight = 5.0;
            let mut rng = Rng::new(seed);
            let start = random_tours(&mut rng, 30, 6);
            let mut ls = LocalSearch::new(&inst, neighbours(&inst, 10));
            ls.penalties = p;
            ls.load(&start, 5);
            for ru in 0..5 {
                for rv in ru + 1..5 {
                    let before = penalised(&inst, &p, &ls.export());
                    let Some(delta) = ls.swap_star(ru, rv) else {
                        continue;
                    };
                    applied += 1;
                    let routes = ls.export();
                    let after = penalised(&inst, &p, &routes);
                    // Sums of a few dozen arcs of size ~100: 1e-9 relative is ample.
                    assert!(
                        (after - before - delta).abs() < 1e-7,
                        "{after} - {before} != {delta}"
                    );
                    assert!(delta < 0.0);
                    let mut flat = routes.concat();
                    flat.sort_unstable();
                    assert_eq!(flat, (1..=30).collect::<Vec<_>>());
                }
            }
        }
        assert!(applied >= 20, "only {applied} moves applied");
    }

    #[test]
    fn three_best_keeps_the_three_cheapest_in_order() {
        let mut best = ThreeBest::default();
        for (cost, after) in [(5.0, 1), (2.0, 2), (7.0, 3), (1.0, 4), (3.0, 5)] {
            best.offer(cost, after);
        }
        // The costs are copied, never computed: compare them exactly.
        assert_eq!(
            best.cost.map(f64::to_bits),
            [1.0, 2.0, 3.0].map(f64::to_bits)
        );
        assert_eq!(best.after, [4, 2, 5]);
    }
}

//! Local search of HGS-CVRP (Vidal 2022, sec. 3.3): granular neighbourhoods (each client is
//! tried against its `neighbours`, the closest clients), first improvement, the moves
//! relocate (1, 2, reversed 2), swap (1-1, 2-1, 2-2), intra-route 2-opt and inter-route 2-opt*
//! (both forms), and moves into an empty tour. Tours are doubly linked lists of nodes with
//! prefix sums of load, service, forward travel and *backward* travel, so that the cost of a
//! reversed segment is exact on an asymmetric matrix: reversal moves stay valid under asymmetry.
//! Moves are skipped when neither tour changed since the client was last tried (HGS's
//! `whenLastModified` / `whenLastTestRI`). After each pass over the clients, SWAP* between
//! neighbouring tours (`swap_star`).

mod swap_star;

use super::instance::Instance;
use super::penalty::Penalties;
use super::rng::Rng;
use swap_star::ThreeBest;

/// A move is applied when it lowers the penalised cost by more than this (HGS: 1e-5).
const IMPROVEMENT: f64 = 1e-6;

#[derive(Debug, Clone, Default)]
struct Node {
    /// Matrix index (0 for the depot copies).
    customer: usize,
    depot: bool,
    next: usize,
    prev: usize,
    route: usize,
    position: usize,
    cum_load: f64,
    cum_service: f64,
    /// Travel from the tour's start to here.
    cum_travel: f64,
    /// Travel of the same prefix driven backwards (here to the start).
    cum_reverse: f64,
    last_tested: u64,
}

#[derive(Debug, Clone, Default)]
struct Route {
    start: usize,
    end: usize,
    clients: usize,
    load: f64,
    service: f64,
    travel: f64,
    /// Penalised cost.
    cost: f64,
    last_modified: u64,
    /// Move count when SWAP* last tried this tour against the others.
    last_swap_star: u64,
}

/// Reusable local-search state for one instance.
pub(crate) struct LocalSearch<'a> {
    instance: &'a Instance,
    neighbours: Vec<Vec<usize>>,
    nodes: Vec<Node>,
    routes: Vec<Route>,
    order: Vec<usize>,
    /// Tours in the order SWAP* tries them (shuffled per run).
    route_order: Vec<usize>,
    /// SWAP* scratch, by client: removal gain and best insertions into the other tour.
    removal: Vec<f64>,
    /// `insertions[r * (n + 1) + u]`: u's best insertions into tour r, computed at move
    /// `inserted_at[..]` (valid while tour r is unchanged, HGS's `whenLastCalculated`).
    insertions: Vec<ThreeBest>,
    inserted_at: Vec<u64>,
    moves: u64,
    penalties: Penalties,
}

/// For each client, the `count` clients closest to it by `min(t_ij, t_ji)`, made symmetric
/// (j is a neighbour of i when i is one of j's), as HGS's correlated vertices.
pub(crate) fn neighbours(instance: &Instance, count: usize) -> Vec<Vec<usize>> {
    let n = instance.clients();
    let mut sets = vec![Vec::new(); n + 1];
    for i in 1..=n {
        let mut others: Vec<usize> = (1..=n).filter(|&j| j != i).collect();
        let key = |j: usize| instance.travel(i, j).min(instance.travel(j, i));
        others.sort_by(|&a, &b| key(a).total_cmp(&key(b)).then(a.cmp(&b)));
        for &j in others.iter().take(count) {
            sets[i].push(j);
            sets[j].push(i);
        }
    }
    for s in &mut sets {
        s.sort_unstable();
        s.dedup();
    }
    sets
}

impl<'a> LocalSearch<'a> {
    pub(crate) fn new(instance: &'a Instance, neighbours: Vec<Vec<usize>>) -> Self {
        LocalSearch {
            instance,
            order: (1..=instance.clients()).collect(),
            neighbours,
            nodes: Vec::new(),
            routes: Vec::new(),
            route_order: Vec::new(),
            removal: vec![0.0; instance.clients() + 1],
            insertions: Vec::new(),
            inserted_at: Vec::new(),
            moves: 0,
            penalties: Penalties::initial(instance),
        }
    }

    /// Improves `routes` (at most `route_count` of them) to a local optimum of the penalised
    /// cost and returns the non-empty tours.
    pub(crate) fn run(
        &mut self,
        routes: &[Vec<usize>],
        route_count: usize,
        penalties: Penalties,
        rng: &mut Rng,
    ) -> Vec<Vec<usize>> {
        self.penalties = penalties;
        self.load(routes, route_count.max(routes.len()).max(1));
        rng.shuffle(&mut self.order);
        self.route_order = (0..self.routes.len()).collect();
        rng.shuffle(&mut self.route_order);
        for list in self.neighbours.iter_mut().skip(1) {
            if rng.below(4) == 0 {
                rng.shuffle(list);
            }
        }
        self.search();
        self.export()
    }

    fn load(&mut self, routes: &[Vec<usize>], count: usize) {
        let n = self.instance.clients();
        self.nodes.clear();
        self.nodes.resize(n + 1 + 2 * count, Node::default());
        for (i, node) in self.nodes.iter_mut().enumerate().take(n + 1) {
            node.customer = i;
        }
        self.routes.clear();
        self.routes.resize(count, Route::default());
        self.moves = 1;
        for r in 0..count {
            let (start, end) = (n + 1 + r, n + 1 + count + r);
            for d in [start, end] {
                self.nodes[d].depot = true;
                self.nodes[d].customer = 0;
            }
            self.routes[r].start = start;
            self.routes[r].end = end;
            let seq = routes.get(r).map_or(&[][..], |v| &v[..]);
            self.relink(r, seq);
        }
        for node in &mut self.nodes {
            node.last_tested = 0;
        }
        self.insertions.clear();
        self.insertions
            .resize(count * (n + 1), ThreeBest::default());
        self.inserted_at.clear();
        self.inserted_at.resize(count * (n + 1), 0);
    }

    /// Makes tour `r` visit `seq` (client indices) and refreshes its data.
    fn relink(&mut self, r: usize, seq: &[usize]) {
        let (start, end) = (self.routes[r].start, self.routes[r].end);
        let mut previous = start;
        for &c in seq {
            self.nodes[previous].next = c;
            self.nodes[c].prev = previous;
            previous = c;
        }
        self.nodes[previous].next = end;
        self.nodes[end].prev = previous;
        self.refresh(r);
    }

    /// Recomputes positions and prefix sums of tour `r` (O(length)).
    fn refresh(&mut self, r: usize) {
        let inst = self.instance;
        let start = self.routes[r].start;
        let (mut load, mut service, mut travel, mut reverse) = (0.0, 0.0, 0.0, 0.0);
        let mut position = 0;
        let mut here = start;
        self.nodes[start].route = r;
        loop {
            let node = &mut self.nodes[here];
            node.position = position;
            node.route = r;
            node.cum_load = load;
            node.cum_service = service;
            node.cum_travel = travel;
            node.cum_reverse = reverse;
            if here == self.routes[r].end {
                break;
            }
            let from = node.customer;
            here = node.next;
            let to = self.nodes[here].customer;
            load += inst.demand(to);
            service += inst.service(to);
            travel += inst.travel(from, to);
            reverse += inst.travel(to, from);
            position += 1;
            debug_assert!(position <= self.nodes.len(), "tour {r} loops");
        }
        let route = &mut self.routes[r];
        route.clients = position - 1;
        route.load = load;
        route.service = service;
        route.travel = travel;
        route.cost = self.penalties.route_cost(travel, load, service);
        route.last_modified = self.moves;
    }

    fn export(&self) -> Vec<Vec<usize>> {
        let mut out = Vec::new();
        for route in &self.routes {
            let mut seq = Vec::with_capacity(route.clients);
            let mut here = self.nodes[route.start].next;
            while !self.nodes[here].depot {
                seq.push(here);
                here = self.nodes[here].next;
            }
            if !seq.is_empty() {
                out.push(seq);
            }
        }
        out
    }

    fn search(&mut self) {
        let n = self.instance.clients();
        let mut loop_id = 0u32;
        let mut completed = false;
        while !completed {
            // At least two full passes, then until a pass applies no move (as HGS).
            completed = loop_id > 1;
            for k in 0..n {
                let u = self.order[k];
                let last_tested = self.nodes[u].last_tested;
                self.nodes[u].last_tested = self.moves;
                for j in 0..self.neighbours[u].len() {
                    let v = self.neighbours[u][j];
                    let (ru, rv) = (self.nodes[u].route, self.nodes[v].route);
                    let changed = self.routes[ru]
                        .last_modified
                        .max(self.routes[rv].last_modified);
                    if loop_id > 0 && changed <= last_tested {
                        continue;
                    }
                    #[cfg(test)]
                    let before = self.total();
                    if self.client_moves(u, v) {
                        #[cfg(test)]
                        self.assert_improved(before);
                        completed = false;
                        continue;
                    }
                    let pv = self.nodes[v].prev;
                    if self.nodes[pv].depot && self.depot_moves(u, pv) {
                        #[cfg(test)]
                        self.assert_improved(before);
                        completed = false;
                    }
                }
                if loop_id > 0 {
                    if let Some(r) = self.routes.iter().position(|r| r.clients == 0) {
                        let start = self.routes[r].start;
                        if self.relocate(u, start)
                            || self.relocate_pair(u, start, false)
                            || self.relocate_pair(u, start, true)
                            || self.two_opt_star(u, start)
                        {
                            completed = false;
                        }
                    }
                }
            }
            if self.swap_star_phase(loop_id) {
                completed = false;
            }
            loop_id += 1;
        }
    }

    /// Tests: every applied move must lower the recomputed penalised cost (a mispriced move
    /// could otherwise cycle forever).
    #[cfg(test)]
    fn total(&self) -> f64 {
        self.routes.iter().map(|r| r.cost).sum()
    }

    #[cfg(test)]
    fn assert_improved(&self, before: f64) {
        let after = self.total();
        assert!(
            after < before - IMPROVEMENT / 2.0,
            "a move raised the cost: {before} -> {after}"
        );
    }

    fn client_moves(&mut self, u: usize, v: usize) -> bool {
        if self.relocate(u, v)
            || self.relocate_pair(u, v, false)
            || self.relocate_pair(u, v, true)
            || self.swap(u, v)
            || self.swap_pair_one(u, v)
            || self.swap_pairs(u, v)
        {
            return true;
        }
        if self.nodes[u].route == self.nodes[v].route {
            self.two_opt(u, v)
        } else {
            self.two_opt_star_reversed(u, v) || self.two_opt_star(u, v)
        }
    }

    /// Moves with v the start depot of a tour: insertions at the head, 2-opt* at the head.
    fn depot_moves(&mut self, u: usize, v: usize) -> bool {
        self.relocate(u, v)
            || self.relocate_pair(u, v, false)
            || self.relocate_pair(u, v, true)
            || (self.nodes[u].route != self.nodes[v].route
                && (self.two_opt_star_reversed(u, v) || self.two_opt_star(u, v)))
    }

    #[inline]
    fn t(&self, a: usize, b: usize) -> f64 {
        self.instance
            .travel(self.nodes[a].customer, self.nodes[b].customer)
    }

    fn demand(&self, a: usize) -> f64 {
        self.instance.demand(self.nodes[a].customer)
    }

    fn service(&self, a: usize) -> f64 {
        self.instance.service(self.nodes[a].customer)
    }

    /// Cost change of tour r when its travel becomes `travel` (load and service unchanged).
    fn delta_one(&self, r: usize, travel: f64) -> f64 {
        let route = &self.routes[r];
        self.penalties.route_cost(travel, route.load, route.service) - route.cost
    }

    /// Cost change of tours ru and rv given their new (travel, load, service).
    fn delta_two(
        &self,
        ru: usize,
        new_u: (f64, f64, f64),
        rv: usize,
        new_v: (f64, f64, f64),
    ) -> f64 {
        let p = &self.penalties;
        p.route_cost(new_u.0, new_u.1, new_u.2) + p.route_cost(new_v.0, new_v.1, new_v.2)
            - self.routes[ru].cost
            - self.routes[rv].cost
    }

    /// Cost change of moving a segment (travel change `removed` in u's tour, `inserted` in
    /// v's, carrying `load` and `service`).
    fn delta_transfer(
        &self,
        u: usize,
        v: usize,
        removed: f64,
        inserted: f64,
        load: f64,
        service: f64,
    ) -> f64 {
        let (ru, rv) = (self.nodes[u].route, self.nodes[v].route);
        if ru == rv {
            return self.delta_one(ru, self.routes[ru].travel + removed + inserted);
        }
        let (a, b) = (&self.routes[ru], &self.routes[rv]);
        // Penalties are never negative: a travel increase at least the tours' current
        // penalties cannot improve (HGS-CVRP's early pruning).
        if removed + inserted >= a.cost - a.travel + b.cost - b.travel {
            return 0.0;
        }
        self.delta_two(
            ru,
            (a.travel + removed, a.load - load, a.service - service),
            rv,
            (b.travel + inserted, b.load + load, b.service + service),
        )
    }

    fn applied(&mut self, ru: usize, rv: usize) -> bool {
        self.moves += 1;
        self.refresh(ru);
        if rv != ru {
            self.refresh(rv);
        }
        true
    }

    /// Relocate u after v.
    fn relocate(&mut self, u: usize, v: usize) -> bool {
        let (pu, x, y) = (self.nodes[u].prev, self.nodes[u].next, self.nodes[v].next);
        if v == pu || v == u {
            return false;
        }
        let removed = self.t(pu, x) - self.t(pu, u) - self.t(u, x);
        let inserted = self.t(v, u) + self.t(u, y) - self.t(v, y);
        let delta = self.delta_transfer(u, v, removed, inserted, self.demand(u), self.service(u));
        if delta > -IMPROVEMENT {
            return false;
        }
        let (ru, rv) = (self.nodes[u].route, self.nodes[v].route);
        self.insert_after(u, v);
        self.applied(ru, rv)
    }

    /// Relocate the pair (u, x) after v, as (u, x) or reversed as (x, u) (or-opt of 2).
    fn relocate_pair(&mut self, u: usize, v: usize, reversed: bool) -> bool {
        let (pu, x, y) = (self.nodes[u].prev, self.nodes[u].next, self.nodes[v].next);
        if self.nodes[x].depot || v == x || v == pu || v == u {
            return false;
        }
        let nx = self.nodes[x].next;
        let (removed, inserted) = if reversed {
            (
                self.t(pu, nx) - self.t(pu, u) - self.t(u, x) - self.t(x, nx),
                self.t(v, x) + self.t(x, u) + self.t(u, y) - self.t(v, y),
            )
        } else {
            // The arc (u, x) moves with the pair: it counts in each tour's duration.
            (
                self.t(pu, nx) - self.t(pu, u) - self.t(u, x) - self.t(x, nx),
                self.t(v, u) + self.t(u, x) + self.t(x, y) - self.t(v, y),
            )
        };
        let load = self.demand(u) + self.demand(x);
        let service = self.service(u) + self.service(x);
        if self.delta_transfer(u, v, removed, inserted, load, service) > -IMPROVEMENT {
            return false;
        }
        let (ru, rv) = (self.nodes[u].route, self.nodes[v].route);
        if reversed {
            self.insert_after(x, v);
            self.insert_after(u, x);
        } else {
            self.insert_after(u, v);
            self.insert_after(x, u);
        }
        self.applied(ru, rv)
    }

    /// Cost change of exchanging segment a (first `ua`, last `za`) of one tour with segment b
    /// (`ub`..`zb`) of another or the same tour (non-overlapping, non-adjacent ends).
    fn delta_exchange(&self, ua: usize, za: usize, ub: usize, zb: usize) -> f64 {
        let (pa, na) = (self.nodes[ua].prev, self.nodes[za].next);
        let (pb, nb) = (self.nodes[ub].prev, self.nodes[zb].next);
        // The segments' inner arcs move with them (they cancel within one tour).
        let inner =
            |first: usize, last: usize| self.nodes[last].cum_travel - self.nodes[first].cum_travel;
        let (ia, ib) = (inner(ua, za), inner(ub, zb));
        let da = self.t(pa, ub) + self.t(zb, na) - self.t(pa, ua) - self.t(za, na) + ib - ia;
        let db = self.t(pb, ua) + self.t(za, nb) - self.t(pb, ub) - self.t(zb, nb) + ia - ib;
        let (ra, rb) = (self.nodes[ua].route, self.nodes[ub].route);
        if ra == rb {
            return self.delta_one(ra, self.routes[ra].travel + da + db);
        }
        let seg = |first: usize, last: usize| {
            let (f, l) = (&self.nodes[first], &self.nodes[last]);
            let load = l.cum_load - f.cum_load + self.demand(first);
            let service = l.cum_service - f.cum_service + self.service(first);
            (load, service)
        };
        let (a, b) = (&self.routes[ra], &self.routes[rb]);
        if da + db >= a.cost - a.travel + b.cost - b.travel {
            return 0.0;
        }
        let (la, sa) = seg(ua, za);
        let (lb, sb) = seg(ub, zb);
        self.delta_two(
            ra,
            (a.travel + da, a.load - la + lb, a.service - sa + sb),
            rb,
            (b.travel + db, b.load - lb + la, b.service - sb + sa),
        )
    }

    /// Swap u and v.
    fn swap(&mut self, u: usize, v: usize) -> bool {
        let (pv, y) = (self.nodes[v].prev, self.nodes[v].next);
        if self.nodes[v].depot || u == pv || u == y || u == v {
            return false;
        }
        if self.delta_exchange(u, u, v, v) > -IMPROVEMENT {
            return false;
        }
        let (ru, rv) = (self.nodes[u].route, self.nodes[v].route);
        self.swap_nodes(u, v);
        self.applied(ru, rv)
    }

    /// Swap the pair (u, x) with v.
    fn swap_pair_one(&mut self, u: usize, v: usize) -> bool {
        let (x, pv, y) = (self.nodes[u].next, self.nodes[v].prev, self.nodes[v].next);
        if self.nodes[v].depot || self.nodes[x].depot || u == pv || x == pv || u == y || v == x {
            return false;
        }
        if self.delta_exchange(u, x, v, v) > -IMPROVEMENT {
            return false;
        }
        let (ru, rv) = (self.nodes[u].route, self.nodes[v].route);
        self.swap_nodes(u, v);
        self.insert_after(x, u);
        self.applied(ru, rv)
    }

    /// Swap the pair (u, x) with the pair (v, y).
    fn swap_pairs(&mut self, u: usize, v: usize) -> bool {
        let (x, pu, y) = (self.nodes[u].next, self.nodes[u].prev, self.nodes[v].next);
        if self.nodes[v].depot || self.nodes[x].depot || self.nodes[y].depot {
            return false;
        }
        if y == pu || u == y || x == v || v == self.nodes[x].next {
            return false;
        }
        if self.delta_exchange(u, x, v, y) > -IMPROVEMENT {
            return false;
        }
        let (ru, rv) = (self.nodes[u].route, self.nodes[v].route);
        self.swap_nodes(u, v);
        self.swap_nodes(x, y);
        self.applied(ru, rv)
    }

    /// Intra-route 2-opt: (u, x), (v, y) become (u, v), (x, y), reversing x..v; the reversed
    /// segment is priced with the backward prefix sums.
    fn two_opt(&mut self, u: usize, v: usize) -> bool {
        if self.nodes[u].position >= self.nodes[v].position {
            return false;
        }
        let (x, y) = (self.nodes[u].next, self.nodes[v].next);
        if x == v {
            return false;
        }
        let (nx, nv) = (&self.nodes[x], &self.nodes[v]);
        let segment_change = (nv.cum_reverse - nx.cum_reverse) - (nv.cum_travel - nx.cum_travel);
        let r = self.nodes[u].route;
        let travel =
            self.routes[r].travel + self.t(u, v) + self.t(x, y) - self.t(u, x) - self.t(v, y)
                + segment_change;
        if self.delta_one(r, travel) > -IMPROVEMENT {
            return false;
        }
        // Reverse x..v in place (the pointer walk of HGS-CVRP's move 7).
        let mut here = self.nodes[x].next;
        self.nodes[x].prev = here;
        self.nodes[x].next = y;
        while here != v {
            let node = &mut self.nodes[here];
            std::mem::swap(&mut node.next, &mut node.prev);
            here = node.prev;
        }
        self.nodes[v].next = self.nodes[v].prev;
        self.nodes[v].prev = u;
        self.nodes[u].next = v;
        self.nodes[y].prev = x;
        self.applied(r, r)
    }

    /// The clients of u's tour from its start up to `last` included.
    fn head(&self, last: usize) -> Vec<usize> {
        let mut seq = Vec::new();
        let mut here = last;
        while !self.nodes[here].depot {
            seq.push(here);
            here = self.nodes[here].prev;
        }
        seq.reverse();
        seq
    }

    /// The clients after `first_excluded` to the end of its tour.
    fn tail(&self, first_excluded: usize) -> Vec<usize> {
        let mut seq = Vec::new();
        let mut here = self.nodes[first_excluded].next;
        while !self.nodes[here].depot {
            seq.push(here);
            here = self.nodes[here].next;
        }
        seq
    }

    /// 2-opt* between tours: (u, x), (v, y) become (u, y), (v, x): the tails are exchanged.
    fn two_opt_star(&mut self, u: usize, v: usize) -> bool {
        let (ru, rv) = (self.nodes[u].route, self.nodes[v].route);
        if ru == rv {
            return false;
        }
        let (x, y) = (self.nodes[u].next, self.nodes[v].next);
        let (a, b) = (&self.routes[ru], &self.routes[rv]);
        let (nu, nv, nx, ny) = (
            &self.nodes[u],
            &self.nodes[v],
            &self.nodes[x],
            &self.nodes[y],
        );
        let first = (
            nu.cum_travel + self.t(u, y) + b.travel - ny.cum_travel,
            nu.cum_load + b.load - nv.cum_load,
            nu.cum_service + b.service - nv.cum_service,
        );
        let second = (
            nv.cum_travel + self.t(v, x) + a.travel - nx.cum_travel,
            nv.cum_load + a.load - nu.cum_load,
            nv.cum_service + a.service - nu.cum_service,
        );
        if self.delta_two(ru, first, rv, second) > -IMPROVEMENT {
            return false;
        }
        let (mut s1, mut s2) = (self.head(u), self.head(v));
        s1.extend(self.tail(v));
        s2.extend(self.tail(u));
        self.moves += 1;
        self.relink(ru, &s1);
        self.relink(rv, &s2);
        true
    }

    /// 2-opt* with reversal: (u, x), (v, y) become (u, v), (x, y): u's head then v's head
    /// backwards; u's tail backwards then v's tail. Backward travel from the prefix sums.
    fn two_opt_star_reversed(&mut self, u: usize, v: usize) -> bool {
        let (ru, rv) = (self.nodes[u].route, self.nodes[v].route);
        if ru == rv {
            return false;
        }
        let (x, y) = (self.nodes[u].next, self.nodes[v].next);
        let (a, b) = (&self.routes[ru], &self.routes[rv]);
        let end_u = &self.nodes[a.end];
        let (nu, nv, nx, ny) = (
            &self.nodes[u],
            &self.nodes[v],
            &self.nodes[x],
            &self.nodes[y],
        );
        let first = (
            nu.cum_travel + self.t(u, v) + nv.cum_reverse,
            nu.cum_load + nv.cum_load,
            nu.cum_service + nv.cum_service,
        );
        let second = (
            end_u.cum_reverse - nx.cum_reverse + self.t(x, y) + b.travel - ny.cum_travel,
            a.load - nu.cum_load + b.load - nv.cum_load,
            a.service - nu.cum_service + b.service - nv.cum_service,
        );
        if self.delta_two(ru, first, rv, second) > -IMPROVEMENT {
            return false;
        }
        let mut s1 = self.head(u);
        let mut back_v = self.head(v);
        back_v.reverse();
        s1.extend(back_v);
        let mut s2 = self.tail(u);
        s2.reverse();
        s2.extend(self.tail(v));
        self.moves += 1;
        self.relink(ru, &s1);
        self.relink(rv, &s2);
        true
    }

    /// Unlinks a and inserts it after b.
    fn insert_after(&mut self, a: usize, b: usize) {
        let (pa, na) = (self.nodes[a].prev, self.nodes[a].next);
        self.nodes[pa].next = na;
        self.nodes[na].prev = pa;
        let nb = self.nodes[b].next;
        self.nodes[a].prev = b;
        self.nodes[a].next = nb;
        self.nodes[nb].prev = a;
        self.nodes[b].next = a;
    }

    /// Exchanges the places of two non-adjacent nodes.
    fn swap_nodes(&mut self, a: usize, b: usize) {
        let (pa, na) = (self.nodes[a].prev, self.nodes[a].next);
        let (pb, nb) = (self.nodes[b].prev, self.nodes[b].next);
        self.nodes[pa].next = b;
        self.nodes[na].prev = b;
        self.nodes[pb].next = a;
        self.nodes[nb].prev = a;
        self.nodes[a].prev = pb;
        self.nodes[a].next = nb;
        self.nodes[b].prev = pa;
        self.nodes[b].next = na;
        let (ra, rb) = (self.nodes[a].route, self.nodes[b].route);
        self.nodes[a].route = rb;
        self.nodes[b].route = ra;
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::route::solution::{route_travel, verify};

    /// A random asymmetric instance: Euclidean plus a random detour per arc.
    pub(crate) fn asymmetric(n: usize, seed: u64) -> Instance {
        let mut rng = Rng::new(seed);
        let p: Vec<(f64, f64)> = (0..=n)
            .map(|_| (rng.unit() * 100.0, rng.unit() * 100.0))
            .collect();
        let m = (0..=n)
            .map(|i| {
                (0..=n)
                    .map(|j| (p[i].0 - p[j].0).hypot(p[i].1 - p[j].1) + 20.0 * rng.unit())
                    .collect()
            })
            .collect();
        let service = (0..=n).map(|_| (10.0 * rng.unit()).round()).collect();
        Instance::new(m, service).unwrap()
    }

    /// Clients 1..=n shuffled and cut into tours of `per_tour`.
    pub(crate) fn random_tours(rng: &mut Rng, n: usize, per_tour: usize) -> Vec<Vec<usize>> {
        let mut tour: Vec<usize> = (1..=n).collect();
        rng.shuffle(&mut tour);
        tour.chunks(per_tour).map(<[usize]>::to_vec).collect()
    }

    pub(crate) fn penalised(inst: &Instance, p: &Penalties, routes: &[Vec<usize>]) -> f64 {
        routes
            .iter()
            .map(|r| {
                let load = r.iter().map(|&c| inst.demand(c)).sum();
                let service = r.iter().map(|&c| inst.service(c)).sum();
                p.route_cost(route_travel(inst, r), load, service)
            })
            .sum()
    }

    #[test]
    fn local_search_keeps_every_client_and_lowers_the_exact_penalised_cost() {
        // The cost the search believes it reaches must be the recomputed one: any mispriced
        // move (e.g. a reversal on an asymmetric matrix) would show as a mismatch or a rise.
        for seed in 0..6 {
            let inst = asymmetric(40, seed).with_max_duration(400.0).unwrap();
            let mut p = Penalties::initial(&inst);
            p.duration_weight = 10.0;
            let mut rng = Rng::new(seed);
            let start = random_tours(&mut rng, 40, 8);
            let before = penalised(&inst, &p, &start);
            let mut ls = LocalSearch::new(&inst, neighbours(&inst, 10));
            let out = ls.run(&start, 8, p, &mut rng);
            let after = penalised(&inst, &p, &out);
            let believed: f64 = ls.routes.iter().map(|r| r.cost).sum();
            assert!((after - believed).abs() < 1e-6, "{after} vs {believed}");
            assert!(after < before - 1.0, "{after} !< {before}");
            // Same clients, each once (the duration may still be exceeded: penalties only).
            let mut flat: Vec<usize> = out.concat();
            flat.sort_unstable();
            assert_eq!(flat, (1..=40).collect::<Vec<_>>());
            let relaxed = asymmetric(40, seed);
            assert!(verify(&relaxed, &out).is_ok());
        }
    }
}

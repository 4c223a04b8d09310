//! The exact method for small instances: Held-Karp dynamic programming over subsets
//! (Held & Karp 1962) gives the cheapest tour through every subset of clients, then a second
//! dynamic programme over subsets partitions the clients into feasible tours (set partitioning
//! by DP, with a layer per tour when the fleet is bounded). O(2^n n^2 + K 3^n).

use super::error::RouteError;
use super::instance::Instance;
use super::solution::{verify, Solution};

/// Largest client count the exact method accepts (2^12 subsets, 3^12 = 531,441 pairs).
pub const MAX_EXACT_CLIENTS: usize = 12;

/// The proven optimum, or `None` when the instance has more than `MAX_EXACT_CLIENTS` clients.
pub fn solve_exact(instance: &Instance) -> Option<Result<Solution, RouteError>> {
    let n = instance.clients();
    if n > MAX_EXACT_CLIENTS {
        return None;
    }
    Some(optimum(instance))
}

fn optimum(instance: &Instance) -> Result<Solution, RouteError> {
    instance.check_servable()?;
    let n = instance.clients();
    let full = (1usize << n) - 1;
    let subsets = 1usize << n;
    // path[s][j]: cheapest depot -> (all of s) ending at client j+1 (j in s).
    let mut path = vec![f64::INFINITY; subsets * n.max(1)];
    let mut from = vec![usize::MAX; subsets * n.max(1)];
    for j in 0..n {
        path[(1 << j) * n + j] = instance.travel(0, j + 1);
    }
    for s in 1..subsets {
        for j in 0..n {
            let here = path[s * n + j];
            if s & (1 << j) == 0 || !here.is_finite() {
                continue;
            }
            for k in 0..n {
                if s & (1 << k) != 0 {
                    continue;
                }
                let t = s | (1 << k);
                let cost = here + instance.travel(j + 1, k + 1);
                if cost < path[t * n + k] {
                    path[t * n + k] = cost;
                    from[t * n + k] = j;
                }
            }
        }
    }
    // tour[s]: cheapest feasible tour over exactly s (infinite if infeasible), its last client.
    let mut tour = vec![f64::INFINITY; subsets];
    let mut last = vec![usize::MAX; subsets];
    for s in 1..subsets {
        let members = (0..n).filter(|j| s & (1 << j) != 0);
        let load: f64 = members.clone().map(|j| instance.demand(j + 1)).sum();
        let service: f64 = members.map(|j| instance.service(j + 1)).sum();
        if instance.capacity().is_some_and(|q| load > q) {
            continue;
        }
        for j in 0..n {
            if s & (1 << j) == 0 {
                continue;
            }
            let cost = path[s * n + j] + instance.travel(j + 1, 0);
            let fits = instance.max_duration().is_none_or(|l| cost + service <= l);
            if fits && cost < tour[s] {
                tour[s] = cost;
                last[s] = j;
            }
        }
    }
    // best[k][s]: cheapest cover of s by at most k+1 tours; the tour holding s's lowest client.
    let layers = instance.max_vehicles().unwrap_or(n).clamp(1, n.max(1));
    let mut best = vec![vec![f64::INFINITY; subsets]; layers];
    let mut choice = vec![vec![0usize; subsets]; layers];
    for k in 0..layers {
        best[k][0] = 0.0;
        for s in 1..subsets {
            let low = s & s.wrapping_neg();
            let rest = s & !low;
            // Enumerate t = low | (a subset of rest).
            let mut sub = rest;
            loop {
                let t = low | sub;
                let remaining = s & !t;
                let before = if remaining == 0 {
                    0.0
                } else if k == 0 {
                    f64::INFINITY
                } else {
                    best[k - 1][remaining]
                };
                let cost = tour[t] + before;
                if cost < best[k][s] {
                    best[k][s] = cost;
                    choice[k][s] = t;
                }
                if sub == 0 {
                    break;
                }
                sub = (sub - 1) & rest;
            }
        }
    }
    if !best[layers - 1][full].is_finite() {
        return Err(RouteError::NoFeasibleSolution { vehicles: layers });
    }
    let mut routes = Vec::new();
    let (mut s, mut k) = (full, layers - 1);
    while s != 0 {
        let t = choice[k][s];
        routes.push(rebuild(&from, n, t, last[t]));
        s &= !t;
        k = k.saturating_sub(1);
    }
    let cost = verify(instance, &routes).map_err(|v| RouteError::InvalidInstance {
        reason: format!("internal: the exact method built an infeasible solution: {v:?}"),
    })?;
    Ok(Solution {
        routes,
        cost,
        proven_optimal: true,
        iterations: 0,
    })
}

/// The client sequence of the cheapest path over `s` ending at `j` (0-based client slots).
fn rebuild(from: &[usize], n: usize, mut s: usize, mut j: usize) -> Vec<usize> {
    let mut seq = Vec::new();
    while j != usize::MAX {
        seq.push(j + 1);
        let previous = from[s * n + j];
        s &= !(1 << j);
        j = previous;
    }
    seq.reverse();
    seq
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::route::solution::route_travel;

    /// Every assignment of clients to ordered tours, by brute force (n <= 6).
    fn brute_force(instance: &Instance) -> f64 {
        fn go(
            inst: &Instance,
            left: &mut Vec<usize>,
            routes: &mut Vec<Vec<usize>>,
            best: &mut f64,
        ) {
            if left.is_empty() {
                if let Ok(c) = verify(inst, routes) {
                    *best = best.min(c);
                }
                return;
            }
            let c = left.pop().unwrap_or(0);
            for r in 0..=routes.len() {
                if r == routes.len() {
                    routes.push(vec![c]);
                    go(inst, left, routes, best);
                    routes.pop();
                } else {
                    for p in 0..=routes[r].len() {
                        routes[r].insert(p, c);
                        go(inst, left, routes, best);
                        routes[r].remove(p);
                    }
                }
            }
            left.push(c);
        }
        let mut best = f64::INFINITY;
        go(
            instance,
            &mut (1..=instance.clients()).collect(),
            &mut Vec::new(),
            &mut best,
        );
        best
    }

    #[test]
    fn the_dp_matches_brute_force_on_small_asymmetric_instances() {
        for seed in 0..4 {
            let base = crate::route::local_search::tests::asymmetric(6, seed);
            let limit = (1..=6).map(|c| base.round_trip(c)).fold(0.0, f64::max) * 1.6;
            let inst = base
                .with_max_duration(limit)
                .unwrap()
                .with_capacity(3.0, vec![0.0, 1.0, 2.0, 1.0, 1.0, 2.0, 1.0])
                .unwrap();
            let exact = solve_exact(&inst).unwrap().unwrap();
            assert!(exact.proven_optimal);
            let brute = brute_force(&inst);
            assert!(
                (exact.cost - brute).abs() < 1e-9,
                "{} vs {brute}",
                exact.cost
            );
            let recomputed: f64 = exact.routes.iter().map(|r| route_travel(&inst, r)).sum();
            assert!((recomputed - exact.cost).abs() < 1e-9);
            // With one vehicle and no limits: the optimal asymmetric tour.
            let single = crate::route::local_search::tests::asymmetric(6, seed)
                .with_max_vehicles(1)
                .unwrap();
            let one = solve_exact(&single).unwrap().unwrap();
            assert_eq!(one.routes.len(), 1);
            assert!((one.cost - brute_force(&single)).abs() < 1e-9);
        }
    }
}

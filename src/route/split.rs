//! Split (Prins 2004; Vidal 2016 "Split algorithm in O(n) for the capacitated vehicle routing
//! problem"): the optimal cutting of a giant tour into tours, as a shortest path over the tour's
//! positions where arc (i, j) is the tour serving positions i+1..=j. Tour costs are penalised
//! (capacity and duration), so Split never fails. Here the simple Bellman form: O(n B) without a
//! fleet bound (tours are cut at 1.5 times a limit, as in HGS-CVRP), O(K n^2) with K vehicles.

use super::instance::Instance;
use super::penalty::Penalties;

/// Cuts `tour` (clients) into at most `max_routes` tours (`None`: free).
pub(crate) fn split(
    instance: &Instance,
    penalties: &Penalties,
    tour: &[usize],
    max_routes: Option<usize>,
) -> Vec<Vec<usize>> {
    let n = tour.len();
    if n == 0 {
        return Vec::new();
    }
    let layers = max_routes.map_or(1, |k| k.clamp(1, n));
    let bounded = max_routes.is_some();
    // cost[k][j]: best cost of serving positions 1..=j with k+1 tours (or any number if free).
    let mut cost = vec![vec![f64::INFINITY; n + 1]; layers + 1];
    let mut pred = vec![vec![0usize; n + 1]; layers + 1];
    cost[0][0] = 0.0;
    let load_cut = 1.5 * penalties.capacity;
    let duration_cut = 1.5 * penalties.max_duration;
    for k in 0..layers {
        let (from, to) = if bounded { (k, k + 1) } else { (0, 0) };
        for i in 0..n {
            let start = cost[from][i];
            if !start.is_finite() {
                continue;
            }
            let (mut load, mut service, mut travel) = (0.0, 0.0, 0.0);
            let mut previous = 0;
            for j in (i + 1)..=n {
                let c = tour[j - 1];
                load += instance.demand(c);
                service += instance.service(c);
                travel += instance.travel(previous, c);
                previous = c;
                let closed = travel + instance.travel(c, 0);
                let total = start + penalties.route_cost(closed, load, service);
                if total < cost[to][j] {
                    cost[to][j] = total;
                    pred[to][j] = i;
                }
                let first = j == i + 1;
                if !bounded && !first && (load > load_cut || travel + service > duration_cut) {
                    break;
                }
            }
        }
        if !bounded {
            break;
        }
    }
    // Best layer at position n.
    let mut layer = if bounded {
        (1..=layers)
            .min_by(|&a, &b| cost[a][n].total_cmp(&cost[b][n]))
            .unwrap_or(layers)
    } else {
        0
    };
    let mut routes = Vec::new();
    let mut j = n;
    while j > 0 {
        let i = pred[layer][j];
        routes.push(tour[i..j].to_vec());
        j = i;
        if bounded {
            layer -= 1;
        }
    }
    routes.reverse();
    routes
}

#[cfg(test)]
mod tests {
    use super::*;

    fn on_a_line(x: &[f64]) -> Instance {
        let m = x
            .iter()
            .map(|a: &f64| x.iter().map(|b| (a - b).abs()).collect())
            .collect();
        Instance::new(m, vec![0.0; x.len()]).unwrap()
    }

    #[test]
    fn split_cuts_where_the_limit_forces_and_the_cost_is_lowest() {
        // Clients at -1, -2 (one side of the depot) and 10, 11 (the other): one tour costs
        // 26 as do the two one-sided tours (4 + 22); a limit of 22 forbids the single tour.
        let inst = on_a_line(&[0.0, -1.0, -2.0, 10.0, 11.0])
            .with_max_duration(22.0)
            .unwrap();
        let p = Penalties::initial(&inst).scaled(100.0);
        assert_eq!(
            split(&inst, &p, &[1, 2, 3, 4], None),
            vec![vec![1, 2], vec![3, 4]]
        );
        assert_eq!(
            split(&inst, &p, &[1, 2, 3, 4], Some(2)),
            vec![vec![1, 2], vec![3, 4]]
        );
        // With one vehicle, one (over-long, penalised) tour.
        assert_eq!(
            split(&inst, &p, &[1, 2, 3, 4], Some(1)),
            vec![vec![1, 2, 3, 4]]
        );
        // Clients at 1, 2, 10, 11 without a limit: one tour (22) beats any cut.
        let free = on_a_line(&[0.0, 1.0, 2.0, 10.0, 11.0]);
        let p = Penalties::initial(&free);
        assert_eq!(
            split(&free, &p, &[1, 2, 3, 4], None),
            vec![vec![1, 2, 3, 4]]
        );
        assert_eq!(
            split(&free, &p, &[1, 2, 3, 4], Some(3)),
            vec![vec![1, 2, 3, 4]]
        );
    }
}

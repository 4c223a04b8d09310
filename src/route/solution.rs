//! Solutions and the independent checker `verify`: it recomputes everything from the instance
//! (no solver data structure) and is what the tests hold every returned solution to.

use super::instance::Instance;

/// Absolute tolerance on the duration and capacity limits (the peers' checker uses the same).
pub const LIMIT_TOLERANCE: f64 = 1e-9;

#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// Tours as matrix indices (clients `1..=n`, depot excluded); no empty tour.
    pub routes: Vec<Vec<usize>>,
    /// Total travel, service excluded.
    pub cost: f64,
    /// Whether `cost` is proven optimal (the exact method ran).
    pub proven_optimal: bool,
    /// Genetic iterations done (0 for the exact method).
    pub iterations: u64,
}

impl Solution {
    /// The tours as labels (`Instance::id`, e.g. VRPLIB node ids).
    pub fn labelled_routes(&self, instance: &Instance) -> Vec<Vec<usize>> {
        self.routes
            .iter()
            .map(|r| r.iter().map(|&c| instance.id(c)).collect())
            .collect()
    }
}

/// One way a set of tours breaks the instance's rules.
#[derive(Debug, Clone, PartialEq)]
pub enum Violation {
    UnknownNode(usize),
    Missing(usize),
    Duplicate(usize),
    EmptyRoute(usize),
    Duration {
        route: usize,
        duration: f64,
        limit: f64,
    },
    Load {
        route: usize,
        load: f64,
        capacity: f64,
    },
    TooManyRoutes {
        routes: usize,
        vehicles: usize,
    },
}

/// Travel of one tour depot -> route -> depot.
pub fn route_travel(instance: &Instance, route: &[usize]) -> f64 {
    let mut previous = 0;
    let mut total = 0.0;
    for &c in route {
        total += instance.travel(previous, c);
        previous = c;
    }
    total + instance.travel(previous, 0)
}

/// Checks that every client is served exactly once and every tour keeps within the duration
/// and capacity limits and the fleet bound; returns the total travel.
pub fn verify(instance: &Instance, routes: &[Vec<usize>]) -> Result<f64, Vec<Violation>> {
    let n = instance.clients();
    let mut seen = vec![0usize; n + 1];
    let mut violations = Vec::new();
    let mut cost = 0.0;
    for (k, route) in routes.iter().enumerate() {
        if route.is_empty() {
            violations.push(Violation::EmptyRoute(k));
        }
        if let Some(&bad) = route.iter().find(|&&c| c == 0 || c > n) {
            violations.push(Violation::UnknownNode(bad));
            continue;
        }
        for &c in route {
            seen[c] += 1;
        }
        let travel = route_travel(instance, route);
        cost += travel;
        let service: f64 = route.iter().map(|&c| instance.service(c)).sum();
        if let Some(limit) = instance.max_duration() {
            if travel + service > limit + LIMIT_TOLERANCE {
                violations.push(Violation::Duration {
                    route: k,
                    duration: travel + service,
                    limit,
                });
            }
        }
        if let Some(capacity) = instance.capacity() {
            let load: f64 = route.iter().map(|&c| instance.demand(c)).sum();
            if load > capacity + LIMIT_TOLERANCE {
                violations.push(Violation::Load {
                    route: k,
                    load,
                    capacity,
                });
            }
        }
    }
    for (c, &times) in seen.iter().enumerate().skip(1) {
        match times {
            0 => violations.push(Violation::Missing(c)),
            1 => {}
            _ => violations.push(Violation::Duplicate(c)),
        }
    }
    if let Some(vehicles) = instance.max_vehicles() {
        if routes.len() > vehicles {
            violations.push(Violation::TooManyRoutes {
                routes: routes.len(),
                vehicles,
            });
        }
    }
    if violations.is_empty() {
        Ok(cost)
    } else {
        Err(violations)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Instance {
        // Depot at the origin, clients on the unit square corners (1,0), (1,1), (0,1).
        let p = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
        let m = p
            .iter()
            .map(|a: &(f64, f64)| p.iter().map(|b| (a.0 - b.0).hypot(a.1 - b.1)).collect())
            .collect();
        Instance::new(m, vec![0.5; 4]).unwrap()
    }

    #[test]
    fn a_valid_tour_costs_its_travel() {
        assert_eq!(verify(&square(), &[vec![1, 2, 3]]), Ok(4.0));
        let two = verify(&square(), &[vec![1], vec![2, 3]]).unwrap();
        assert!((two - (2.0 + 1.0 + 2f64.sqrt() + 1.0)).abs() < 1e-12);
    }

    #[test]
    fn every_rule_is_reported() {
        let inst = square();
        assert_eq!(
            verify(&inst, &[vec![1, 1], vec![]]),
            Err(vec![
                Violation::EmptyRoute(1),
                Violation::Duplicate(1),
                Violation::Missing(2),
                Violation::Missing(3)
            ])
        );
        assert_eq!(
            verify(&inst, &[vec![4]]).unwrap_err()[0],
            Violation::UnknownNode(4)
        );
        // Tour 1-2-3: travel 4 + service 1.5 = 5.5 > 5.
        let limited = inst.clone().with_max_duration(5.0).unwrap();
        assert!(matches!(
            verify(&limited, &[vec![1, 2, 3]]).unwrap_err()[..],
            [Violation::Duration { route: 0, .. }]
        ));
        assert!(verify(&limited.clone(), &[vec![1, 2], vec![3]]).is_ok());
        let loaded = inst
            .with_capacity(2.0, vec![0.0, 1.0, 1.0, 1.0])
            .unwrap()
            .with_max_vehicles(1)
            .unwrap();
        assert_eq!(
            verify(&loaded, &[vec![1, 2, 3]]).unwrap_err(),
            vec![Violation::Load {
                route: 0,
                load: 3.0,
                capacity: 2.0
            }]
        );
        assert!(matches!(
            verify(&loaded, &[vec![1, 2], vec![3]]).unwrap_err()[..],
            [Violation::TooManyRoutes {
                routes: 2,
                vehicles: 1
            }]
        ));
    }
}

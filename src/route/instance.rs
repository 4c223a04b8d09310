//! The routing problem, independent of missions: a depot (index 0) and clients `1..=n`, an
//! asymmetric travel matrix, service times, optional demands and capacity, an optional maximum
//! tour duration (travel + service of the tour's clients) and an optional fleet bound.

use super::error::RouteError;

#[derive(Debug, Clone, PartialEq)]
pub struct Instance {
    /// Number of matrix indices (depot + clients).
    size: usize,
    /// Row-major `size x size`; `travel[i * size + j]` is the cost of going from i to j.
    travel: Vec<f64>,
    service: Vec<f64>,
    demand: Vec<f64>,
    capacity: Option<f64>,
    max_duration: Option<f64>,
    max_vehicles: Option<usize>,
    /// The label of each index, e.g. the VRPLIB node id (`ids[0]` is the depot's).
    ids: Vec<usize>,
}

impl Instance {
    /// An instance with travel matrix `travel` (row i = from i; index 0 is the depot) and the
    /// service time of each index (the depot's is ignored). Labels default to `1..=size`.
    pub fn new(travel: Vec<Vec<f64>>, service: Vec<f64>) -> Result<Self, RouteError> {
        let size = travel.len();
        let invalid = |reason: String| Err(RouteError::InvalidInstance { reason });
        if size == 0 {
            return invalid("the matrix is empty (it needs at least the depot)".into());
        }
        if let Some((i, row)) = travel.iter().enumerate().find(|(_, r)| r.len() != size) {
            return invalid(format!(
                "row {i} has {} entries, expected {size}",
                row.len()
            ));
        }
        if service.len() != size {
            return invalid(format!("{} service times for {size} points", service.len()));
        }
        let mut flat = Vec::with_capacity(size * size);
        for (i, row) in travel.iter().enumerate() {
            for (j, &t) in row.iter().enumerate() {
                if !t.is_finite() || t < 0.0 {
                    return invalid(format!("travel {i} -> {j} is {t}"));
                }
                flat.push(if i == j { 0.0 } else { t });
            }
        }
        if let Some(s) = service.iter().find(|s| !s.is_finite() || **s < 0.0) {
            return invalid(format!("service time {s}"));
        }
        let mut service = service;
        service[0] = 0.0;
        Ok(Instance {
            size,
            travel: flat,
            service,
            demand: vec![0.0; size],
            capacity: None,
            max_duration: None,
            max_vehicles: None,
            ids: (1..=size).collect(),
        })
    }

    /// Adds a load capacity and the demand of each index (the depot's is ignored).
    pub fn with_capacity(mut self, capacity: f64, demand: Vec<f64>) -> Result<Self, RouteError> {
        let invalid = |reason: String| Err(RouteError::InvalidInstance { reason });
        if demand.len() != self.size {
            return invalid(format!("{} demands for {} points", demand.len(), self.size));
        }
        if !capacity.is_finite() || capacity < 0.0 {
            return invalid(format!("capacity {capacity}"));
        }
        if let Some(q) = demand.iter().find(|q| !q.is_finite() || **q < 0.0) {
            return invalid(format!("demand {q}"));
        }
        self.demand = demand;
        self.demand[0] = 0.0;
        self.capacity = Some(capacity);
        Ok(self)
    }

    /// Bounds every tour's duration (travel + service of its clients).
    pub fn with_max_duration(mut self, limit: f64) -> Result<Self, RouteError> {
        if !limit.is_finite() || limit < 0.0 {
            return Err(RouteError::InvalidInstance {
                reason: format!("maximum duration {limit}"),
            });
        }
        self.max_duration = Some(limit);
        Ok(self)
    }

    /// Bounds the number of tours (a fixed fleet).
    pub fn with_max_vehicles(mut self, vehicles: usize) -> Result<Self, RouteError> {
        if vehicles == 0 && self.size > 1 {
            return Err(RouteError::InvalidInstance {
                reason: "a fleet of 0 vehicles cannot serve any point".into(),
            });
        }
        self.max_vehicles = Some(vehicles);
        Ok(self)
    }

    /// Labels for the indices (shown in errors, used for output ids).
    pub fn with_ids(mut self, ids: Vec<usize>) -> Result<Self, RouteError> {
        if ids.len() != self.size {
            return Err(RouteError::InvalidInstance {
                reason: format!("{} labels for {} points", ids.len(), self.size),
            });
        }
        self.ids = ids;
        Ok(self)
    }

    /// Drops the capacity and demands (the mission's problem: duration only).
    pub fn without_capacity(mut self) -> Self {
        self.capacity = None;
        self.demand = vec![0.0; self.size];
        self
    }

    /// Number of clients (matrix indices `1..=clients()`).
    pub fn clients(&self) -> usize {
        self.size - 1
    }
    pub fn size(&self) -> usize {
        self.size
    }
    #[inline]
    pub fn travel(&self, from: usize, to: usize) -> f64 {
        self.travel[from * self.size + to]
    }
    pub fn service(&self, i: usize) -> f64 {
        self.service[i]
    }
    pub fn demand(&self, i: usize) -> f64 {
        self.demand[i]
    }
    pub fn capacity(&self) -> Option<f64> {
        self.capacity
    }
    pub fn max_duration(&self) -> Option<f64> {
        self.max_duration
    }
    pub fn max_vehicles(&self) -> Option<usize> {
        self.max_vehicles
    }
    pub fn id(&self, i: usize) -> usize {
        self.ids[i]
    }

    /// Whether `travel(i, j) == travel(j, i)` everywhere (within 1e-9 relative).
    pub fn is_symmetric(&self) -> bool {
        (0..self.size).all(|i| {
            (0..i).all(|j| {
                let (a, b) = (self.travel(i, j), self.travel(j, i));
                (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
            })
        })
    }

    /// Duration of the out-and-back tour to client `i`.
    pub fn round_trip(&self, i: usize) -> f64 {
        self.travel(0, i) + self.service[i] + self.travel(i, 0)
    }

    /// The least duration from the depot to every node (`back == false`) or from every node to
    /// the depot (`back == true`), through any nodes, each node passed through served on the
    /// way (a tour visits every client it passes): Dijkstra on the dense matrix (travel and
    /// service times are non-negative). Below the direct travel where the matrix breaks the
    /// triangle inequality (an asymmetric matrix with forbidden arcs priced high, e.g.).
    fn shortest_from_depot(&self, back: bool) -> Vec<f64> {
        let n = self.size;
        let arc = |a: usize, b: usize| {
            if back {
                self.travel(b, a)
            } else {
                self.travel(a, b)
            }
        };
        let mut d = vec![f64::INFINITY; n];
        let mut done = vec![false; n];
        d[0] = 0.0;
        for _ in 0..n {
            let Some(u) = (0..n)
                .filter(|&i| !done[i])
                .min_by(|&a, &b| d[a].total_cmp(&d[b]))
            else {
                break;
            };
            done[u] = true;
            // Leaving (or, back, reaching) `u` on the way serves it; the depot is not served.
            let served = if u == 0 { 0.0 } else { self.service[u] };
            for v in 0..n {
                let via = d[u] + served + arc(u, v);
                if !done[v] && via < d[v] {
                    d[v] = via;
                }
            }
        }
        d
    }

    /// The named reasons a feasible solution cannot exist, found without search: a client no
    /// tour can serve (endurance or capacity), an endurance below every out-and-back tour, a
    /// fleet that cannot carry the total demand. A client whose direct out-and-back breaks the
    /// endurance is unservable only if the least out-and-back through other clients (their
    /// service left out: a lower bound of any tour serving it) breaks it too.
    pub fn check_servable(&self) -> Result<(), RouteError> {
        let clients = 1..self.size;
        if let Some(limit) = self.max_duration {
            let mut unservable: Vec<usize> = clients
                .clone()
                .filter(|&i| self.round_trip(i) > limit)
                .collect();
            if !unservable.is_empty() {
                let (out, back) = (
                    self.shortest_from_depot(false),
                    self.shortest_from_depot(true),
                );
                unservable.retain(|&i| out[i] + self.service[i] + back[i] > limit);
            }
            if !unservable.is_empty() && unservable.len() == self.clients() {
                let best = clients
                    .clone()
                    .min_by(|&a, &b| self.round_trip(a).total_cmp(&self.round_trip(b)))
                    .unwrap_or(1);
                return Err(RouteError::EnduranceTooSmall {
                    limit,
                    id: self.ids[best],
                    round_trip: self.round_trip(best),
                });
            }
            if let Some(&i) = unservable.first() {
                return Err(RouteError::UnservablePoint {
                    id: self.ids[i],
                    round_trip: self.round_trip(i),
                    limit,
                });
            }
        }
        if let Some(capacity) = self.capacity {
            if let Some(i) = clients.clone().find(|&i| self.demand[i] > capacity) {
                return Err(RouteError::OverCapacity {
                    id: self.ids[i],
                    demand: self.demand[i],
                    capacity,
                });
            }
            if let Some(vehicles) = self.max_vehicles {
                let demand: f64 = self.demand.iter().sum();
                if demand > capacity * vehicles as f64 + 1e-9 {
                    return Err(RouteError::FleetTooSmall {
                        vehicles,
                        capacity,
                        demand,
                    });
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(n: usize) -> Instance {
        let m = (0..=n)
            .map(|i| (0..=n).map(|j| (i as f64 - j as f64).abs()).collect())
            .collect();
        Instance::new(m, vec![1.0; n + 1]).unwrap()
    }

    #[test]
    fn a_client_served_through_another_is_servable() {
        // Client 2's arc from the depot is forbidden (priced 100), but the tour 0 -> 1 -> 2 ->
        // 0 serves it in 1 + 1 + 1 + 1 + 1 = 5 (travel, and a service of 1 at each client):
        // servable within 5. Within 4 it is not: the tour passes client 1 and serves it (the
        // travel alone, 1 + 1 + 1 + service 1, would fit).
        let m = vec![
            vec![0.0, 1.0, 100.0],
            vec![1.0, 0.0, 1.0],
            vec![1.0, 1.0, 0.0],
        ];
        let instance = |limit| {
            Instance::new(m.clone(), vec![0.0, 1.0, 1.0])
                .and_then(|i| i.with_max_duration(limit))
                .unwrap()
        };
        assert_eq!(instance(5.0).check_servable(), Ok(()));
        assert!(matches!(
            instance(4.0).check_servable(),
            Err(RouteError::UnservablePoint { id: 3, .. })
        ));
    }

    #[test]
    fn unservable_point_and_too_small_endurance_are_told_apart() {
        // Round trips: 2 * i + 1 for client i.
        let far = line(3).with_max_duration(6.0).unwrap();
        assert_eq!(
            far.check_servable(),
            Err(RouteError::UnservablePoint {
                id: 4,
                round_trip: 7.0,
                limit: 6.0
            })
        );
        let tiny = line(3).with_max_duration(2.0).unwrap();
        assert!(matches!(
            tiny.check_servable(),
            Err(RouteError::EnduranceTooSmall { id: 2, .. })
        ));
        assert_eq!(
            line(3).with_max_duration(7.0).unwrap().check_servable(),
            Ok(())
        );
    }

    #[test]
    fn capacity_errors() {
        let q = vec![0.0, 3.0, 3.0, 5.0];
        let over = line(3).with_capacity(4.0, q.clone()).unwrap();
        assert!(matches!(
            over.check_servable(),
            Err(RouteError::OverCapacity { id: 4, .. })
        ));
        let fleet = line(3)
            .with_capacity(5.0, q)
            .unwrap()
            .with_max_vehicles(2)
            .unwrap();
        assert!(matches!(
            fleet.check_servable(),
            Err(RouteError::FleetTooSmall { .. })
        ));
    }

    #[test]
    fn malformed_matrices_are_rejected_and_the_diagonal_is_zeroed() {
        assert!(Instance::new(vec![vec![0.0, 1.0]], vec![0.0]).is_err());
        assert!(Instance::new(vec![vec![0.0, -1.0], vec![1.0, 0.0]], vec![0.0; 2]).is_err());
        let i = Instance::new(vec![vec![5.0, 1.0], vec![2.0, 5.0]], vec![0.0; 2]).unwrap();
        assert_eq!(
            (i.travel(0, 0), i.travel(0, 1), i.travel(1, 0)),
            (0.0, 1.0, 2.0)
        );
        assert!(!i.is_symmetric());
        assert!(line(4).is_symmetric());
    }
}

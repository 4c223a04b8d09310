//! The free-space path: the shortest polyline from a start to a target position that keeps
//! `inflation_m` (the clearance plus a margin) from every obstacle, found on a visibility
//! roadmap (Lozano-Pérez & Wesley, "An algorithm for planning collision-free paths among
//! polyhedral obstacles", CACM 1979; in 3D the roadmap is an approximation, as in LaValle,
//! *Planning Algorithms*, 2006, section 6.2.4: shortest paths there bend on obstacle edges, not
//! only at vertices, so edge points are added where the query needs them).
//!
//! It knows nothing of the vehicle: it is the corridor the generator's legs then follow
//! (`corridor`).
//!
//! **Inflated obstacles.** A box grown by `e` on every axis (it contains every point closer
//! than `e` to the box: the Chebyshev distance bounds the Euclidean one from below), a vertical
//! cylinder grown by `e` in radius and at both ends. A segment is clear when it misses every
//! grown shape: slab test for boxes (Kay & Kajiya 1986), the clipped segment's distance to the
//! axis for cylinders.
//!
//! **Roadmap vertices** (built per query, with the start and target):
//! - a box's eight grown corners, and on each of its twelve grown edges the points nearest the
//!   start and the target (the bends of a path over an edge, e.g. under a deck's edge);
//! - a cylinder's grown circle as a circumscribed 12-gon (so its sides stay outside the circle)
//!   at the start's and target's heights and just beyond both ends;
//! - in a planar mission only what lies in the mission's plane.
//!
//! Vertices inside another grown obstacle are dropped.
//!
//! **Search.** A* on the complete visibility graph with the Euclidean heuristic (admissible and
//! consistent), edges tested lazily when a vertex is expanded (Bohlin & Kavraki's lazy
//! evaluation, ICRA 2000): a few expansions of a few hundred visibility tests each.
//!
//! The start and target may lie inside the grown obstacles (inspection points are closer to
//! their surface than the margin): a segment from one of them is tested against each obstacle
//! grown only as far as that end already is from it.

use crate::ir::{Aabb, Obstacles, Shape};
use nalgebra::{Vector2, Vector3};
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// Sides of the polygon around a cylinder.
const SIDES: usize = 12;

/// A grown obstacle.
#[derive(Debug, Clone, Copy)]
enum Grown {
    Box(Aabb),
    Cylinder {
        center: Vector2<f64>,
        radius: f64,
        z: (f64, f64),
    },
}

impl Grown {
    fn of(shape: &Shape, e: f64) -> Self {
        match shape {
            Shape::Box(b) => Grown::Box(Aabb {
                min_m: b.min_m.add_scalar(-e),
                max_m: b.max_m.add_scalar(e),
            }),
            Shape::Cylinder {
                center_m,
                radius_m,
                z_min_m,
                z_max_m,
            } => Grown::Cylinder {
                center: *center_m,
                radius: radius_m + e,
                z: (z_min_m - e, z_max_m + e),
            },
        }
    }

    /// Whether the segment `a`-`b` enters the shape (touching its boundary does not).
    fn hits(&self, a: &Vector3<f64>, b: &Vector3<f64>) -> bool {
        let d = b - a;
        match self {
            Grown::Box(g) => {
                // Slab test on the open box.
                let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
                for i in 0..3 {
                    if d[i].abs() < 1e-12 {
                        if a[i] <= g.min_m[i] || a[i] >= g.max_m[i] {
                            return false;
                        }
                    } else {
                        let t1 = (g.min_m[i] - a[i]) / d[i];
                        let t2 = (g.max_m[i] - a[i]) / d[i];
                        lo = lo.max(t1.min(t2));
                        hi = hi.min(t1.max(t2));
                        if lo >= hi {
                            return false;
                        }
                    }
                }
                lo < hi
            }
            Grown::Cylinder { center, radius, z } => {
                // The part of the segment within the height range, then its distance to the
                // axis in the plane.
                let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
                if d.z.abs() < 1e-12 {
                    if a.z <= z.0 || a.z >= z.1 {
                        return false;
                    }
                } else {
                    let t1 = (z.0 - a.z) / d.z;
                    let t2 = (z.1 - a.z) / d.z;
                    lo = lo.max(t1.min(t2));
                    hi = hi.min(t1.max(t2));
                    if lo >= hi {
                        return false;
                    }
                }
                let p = a.xy() - center;
                let q = d.xy();
                let qq = q.norm_squared();
                let t = if qq > 0.0 {
                    (-p.dot(&q) / qq).clamp(lo, hi)
                } else {
                    lo
                };
                (p + q * t).norm() < *radius
            }
        }
    }

    /// How far `p` is outside the ungrown shape in this shape's own metric (Chebyshev for a
    /// box; the larger of the radial and vertical gaps for a cylinder), given the growth `e`.
    fn depth(shape: &Shape, p: &Vector3<f64>) -> f64 {
        match shape {
            Shape::Box(b) => (0..3)
                .map(|i| (b.min_m[i] - p[i]).max(p[i] - b.max_m[i]))
                .fold(f64::NEG_INFINITY, f64::max),
            Shape::Cylinder {
                center_m,
                radius_m,
                z_min_m,
                z_max_m,
            } => {
                let radial = (p.xy() - center_m).norm() - radius_m;
                let vertical = (z_min_m - p.z).max(p.z - z_max_m);
                radial.max(vertical)
            }
        }
    }
}

/// A query: the obstacles grown by `inflation_m` (a little less for the visibility tests, so
/// that vertices placed on the grown boundary see each other).
pub struct Space<'a> {
    obstacles: &'a Obstacles,
    inflation_m: f64,
    /// The mission's plane, for a planar mission.
    plane_z: Option<f64>,
}

impl<'a> Space<'a> {
    pub fn new(obstacles: &'a Obstacles, inflation_m: f64, plane_z: Option<f64>) -> Self {
        Space {
            obstacles,
            inflation_m,
            plane_z,
        }
    }

    /// Growth of the visibility tests: 0.1 % below the vertices' (and at least the clearance
    /// is kept by the legs' own check, not by this).
    fn test_growth(&self) -> f64 {
        self.inflation_m * 0.999
    }

    /// Whether the segment is clear, `ends` being how far its start and end may sit inside
    /// each obstacle's growth (for the query's own start and target).
    fn clear(&self, a: &Vector3<f64>, b: &Vector3<f64>, ends: [Option<&Vector3<f64>>; 2]) -> bool {
        let e = self.test_growth();
        self.obstacles.items.iter().all(|o| {
            let mut grow = e;
            for p in ends.into_iter().flatten() {
                let d = Grown::depth(&o.shape, p);
                if d < grow {
                    grow = d - 1e-6;
                }
            }
            grow <= 0.0 || !Grown::of(&o.shape, grow).hits(a, b)
        })
    }

    /// Inside some grown obstacle (a vertex there is of no use).
    fn blocked(&self, p: &Vector3<f64>) -> bool {
        let e = self.test_growth();
        self.obstacles
            .items
            .iter()
            .any(|o| Grown::depth(&o.shape, p) < e)
    }

    /// The roadmap's vertices for a query from `a` to `b`.
    fn vertices(&self, a: &Vector3<f64>, b: &Vector3<f64>) -> Vec<Vector3<f64>> {
        let e = self.inflation_m;
        let mut out = Vec::new();
        let in_plane = |z: f64| self.plane_z.is_none_or(|p| (p - z).abs() < 1e-9);
        for o in &self.obstacles.items {
            match Grown::of(&o.shape, e) {
                Grown::Box(g) => {
                    let (lo, hi) = (g.min_m, g.max_m);
                    let xs = [lo.x, hi.x];
                    let ys = [lo.y, hi.y];
                    let zs = [lo.z, hi.z];
                    match self.plane_z {
                        None => {
                            for &x in &xs {
                                for &y in &ys {
                                    for &z in &zs {
                                        out.push(Vector3::new(x, y, z));
                                    }
                                }
                            }
                            // The twelve edges: along each axis, at the four combinations of the
                            // other two; the points nearest the start and the target.
                            for axis in 0..3 {
                                let (i, j) = ((axis + 1) % 3, (axis + 2) % 3);
                                for &u in &[lo[i], hi[i]] {
                                    for &v in &[lo[j], hi[j]] {
                                        for q in [a, b] {
                                            let mut p = Vector3::zeros();
                                            p[axis] = q[axis].clamp(lo[axis], hi[axis]);
                                            p[i] = u;
                                            p[j] = v;
                                            out.push(p);
                                        }
                                    }
                                }
                            }
                        }
                        Some(z) => {
                            if z > lo.z && z < hi.z {
                                for &x in &xs {
                                    for &y in &ys {
                                        out.push(Vector3::new(x, y, z));
                                    }
                                }
                            }
                        }
                    }
                }
                Grown::Cylinder { center, radius, z } => {
                    let r = radius / (std::f64::consts::PI / SIDES as f64).cos();
                    let mut heights: Vec<f64> = match self.plane_z {
                        Some(p) => vec![p],
                        None => vec![a.z, b.z, z.0, z.1],
                    };
                    heights.retain(|h| *h >= z.0 && *h <= z.1 && in_plane(*h));
                    for h in heights {
                        for k in 0..SIDES {
                            let phi = std::f64::consts::TAU * k as f64 / SIDES as f64;
                            out.push(Vector3::new(
                                center.x + r * phi.cos(),
                                center.y + r * phi.sin(),
                                h,
                            ));
                        }
                    }
                }
            }
        }
        out.retain(|p| p.iter().all(|v| v.is_finite()) && !self.blocked(p));
        out
    }

    /// The shortest roadmap path from `a` to `b` (both included), or `None` when the roadmap
    /// connects them by no path.
    pub fn path(&self, a: &Vector3<f64>, b: &Vector3<f64>) -> Option<Vec<Vector3<f64>>> {
        if self.clear(a, b, [Some(a), Some(b)]) {
            return Some(vec![*a, *b]);
        }
        // Index 0 the start, 1 the target, then the vertices.
        let mut points = vec![*a, *b];
        points.extend(self.vertices(a, b));
        let n = points.len();
        let ends = |i: usize| match i {
            0 => Some(a),
            1 => Some(b),
            _ => None,
        };
        let mut g = vec![f64::INFINITY; n];
        let mut parent = vec![usize::MAX; n];
        let mut closed = vec![false; n];
        let mut open = BinaryHeap::new();
        g[0] = 0.0;
        open.push(Open {
            f: (b - a).norm(),
            node: 0,
        });
        while let Some(Open { node: u, .. }) = open.pop() {
            if closed[u] {
                continue;
            }
            if u == 1 {
                let mut path = vec![points[1]];
                let mut k = 1;
                while k != 0 {
                    k = parent[k];
                    path.push(points[k]);
                }
                path.reverse();
                return Some(path);
            }
            closed[u] = true;
            for v in 1..n {
                if closed[v] || v == u {
                    continue;
                }
                let d = (points[v] - points[u]).norm();
                if g[u] + d >= g[v] {
                    continue;
                }
                if !self.clear(&points[u], &points[v], [ends(u), ends(v)]) {
                    continue;
                }
                g[v] = g[u] + d;
                parent[v] = u;
                open.push(Open {
                    f: g[v] + (b - points[v]).norm(),
                    node: v,
                });
            }
        }
        None
    }
}

/// An entry of A*'s open list, least `f` first.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Open {
    f: f64,
    node: usize,
}

impl Eq for Open {}

impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .f
            .total_cmp(&self.f)
            .then_with(|| other.node.cmp(&self.node))
    }
}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir::Obstacle;
    use crate::span::Span;

    fn obstacles(shapes: Vec<Shape>) -> Obstacles {
        Obstacles {
            clearance_m: 1.0,
            items: shapes
                .into_iter()
                .enumerate()
                .map(|(i, shape)| Obstacle {
                    name: format!("o{i}"),
                    shape,
                    span: Span::default(),
                })
                .collect(),
        }
    }

    fn boxed(min: [f64; 3], max: [f64; 3]) -> Shape {
        Shape::Box(Aabb {
            min_m: Vector3::from(min),
            max_m: Vector3::from(max),
        })
    }

    fn length(path: &[Vector3<f64>]) -> f64 {
        path.windows(2).map(|w| (w[1] - w[0]).norm()).sum()
    }

    /// Every segment keeps `e` (less the visibility tests' 0.1 %) from every obstacle: checked
    /// on 200 points per segment against the exact distances.
    fn assert_clear(o: &Obstacles, path: &[Vector3<f64>], e: f64) {
        for w in path.windows(2) {
            for k in 0..=200 {
                let p = w[0] + (w[1] - w[0]) * (k as f64 / 200.0);
                for ob in &o.items {
                    let d = ob.shape.distance(&p);
                    let ends = (p - path[0]).norm().min((p - path[path.len() - 1]).norm());
                    // Near the query's own ends the path may start inside the growth.
                    assert!(
                        d >= 0.998 * e || ends < 2.0 * e,
                        "{p:?} is {d} m from {}",
                        ob.name
                    );
                }
            }
        }
    }

    #[test]
    fn a_clear_segment_is_the_path() {
        let o = obstacles(vec![boxed([10.0, -5.0, 0.0], [20.0, 5.0, 10.0])]);
        let s = Space::new(&o, 2.0, None);
        let (a, b) = (Vector3::new(0.0, 10.0, 5.0), Vector3::new(30.0, 10.0, 5.0));
        assert_eq!(s.path(&a, &b), Some(vec![a, b]));
    }

    #[test]
    fn a_cylinder_is_passed_by_the_shorter_side_close_to_the_optimum() {
        // A pier of radius 2 on the chord, grown to 4 m: the shortest path is two tangents to
        // the grown circle and the arc between them (closed form). The roadmap's 12-gon,
        // circumscribed about the circle, is at most 1/cos(15 deg) - 1 = 3.5 % longer.
        let o = obstacles(vec![Shape::Cylinder {
            center_m: Vector2::new(20.0, 0.0),
            radius_m: 2.0,
            z_min_m: 0.0,
            z_max_m: 30.0,
        }]);
        let s = Space::new(&o, 4.0, None);
        let (a, b) = (Vector3::new(0.0, 0.0, 10.0), Vector3::new(40.0, 0.0, 10.0));
        let path = s.path(&a, &b).expect("a path round the pier");
        assert_clear(&o, &path, 4.0);
        // Tangents of length sqrt(d^2 - r^2) from each end (d = 20 m to the axis), touching
        // the circle acos(r / d) from the axis-to-end line; the arc spans what is left of pi.
        let (r, d): (f64, f64) = (4.0, 20.0);
        let tangent = (d * d - r * r).sqrt();
        let arc = r * (std::f64::consts::PI - 2.0 * (r / d).acos());
        let exact = 2.0 * tangent + arc;
        let got = length(&path);
        assert!(
            got >= exact - 1e-9 && got <= exact * 1.035,
            "{got} vs {exact}"
        );
    }

    #[test]
    fn from_beside_a_deck_to_under_it_the_path_bends_under_the_edge() {
        // A deck 12 m wide at 20-23 m; from 3 m beside its south edge at deck height to 5 m
        // under its middle: down and under the grown edge (y = -6 - 2, z = 20 - 2), not round
        // either end of a 300 m deck.
        let o = obstacles(vec![boxed([0.0, -6.0, 20.0], [300.0, 6.0, 23.0])]);
        let s = Space::new(&o, 2.0, None);
        let (a, b) = (
            Vector3::new(100.0, -9.5, 21.0),
            Vector3::new(110.0, 0.0, 15.0),
        );
        let path = s.path(&a, &b).expect("a path under the edge");
        assert_clear(&o, &path, 2.0);
        assert_eq!(path.len(), 3, "{path:?}");
        assert!((path[1].y + 8.0).abs() < 1e-9 && (path[1].z - 18.0).abs() < 1e-9);
        assert!(length(&path) < 1.2 * (b - a).norm());
    }

    #[test]
    fn a_point_enclosed_on_every_side_has_no_path() {
        // A room: four walls, a floor and a roof, each 1 m thick, around a 10 m cube.
        let o = obstacles(vec![
            boxed([-1.0, -1.0, -1.0], [11.0, 11.0, 0.0]),
            boxed([-1.0, -1.0, 10.0], [11.0, 11.0, 11.0]),
            boxed([-1.0, -1.0, 0.0], [0.0, 11.0, 10.0]),
            boxed([10.0, -1.0, 0.0], [11.0, 11.0, 10.0]),
            boxed([0.0, -1.0, 0.0], [10.0, 0.0, 10.0]),
            boxed([0.0, 10.0, 0.0], [10.0, 11.0, 10.0]),
        ]);
        let s = Space::new(&o, 1.0, None);
        let (inside, outside) = (Vector3::new(5.0, 5.0, 5.0), Vector3::new(30.0, 5.0, 5.0));
        assert_eq!(s.path(&inside, &outside), None);
        assert_eq!(s.path(&outside, &inside), None);
        // With a door in one wall (the east wall cut in two, a 4 m gap between them), a path.
        let mut door = o.clone();
        door.items[3] = Obstacle {
            name: "east north".into(),
            shape: boxed([10.0, 7.0, 0.0], [11.0, 11.0, 10.0]),
            span: Span::default(),
        };
        door.items.push(Obstacle {
            name: "east south".into(),
            shape: boxed([10.0, -1.0, 0.0], [11.0, 3.0, 10.0]),
            span: Span::default(),
        });
        let s = Space::new(&door, 1.0, None);
        let path = s.path(&inside, &outside).expect("through the door");
        assert_clear(&door, &path, 1.0);
    }

    #[test]
    fn planar_paths_stay_in_the_plane() {
        let o = obstacles(vec![
            boxed([10.0, -5.0, 0.0], [20.0, 5.0, 10.0]),
            Shape::Cylinder {
                center_m: Vector2::new(30.0, 0.0),
                radius_m: 2.0,
                z_min_m: 0.0,
                z_max_m: 10.0,
            },
        ]);
        let s = Space::new(&o, 2.0, Some(5.0));
        let (a, b) = (Vector3::new(0.0, 0.0, 5.0), Vector3::new(45.0, 1.0, 5.0));
        let path = s.path(&a, &b).expect("round both");
        assert!(path.iter().all(|p| (p.z - 5.0).abs() < 1e-12), "{path:?}");
        assert_clear(&o, &path, 2.0);
    }
}

//! Obstacle avoidance: the clearance constraint `g(p) = d(p) - c >= 0` at every collocation
//! point, `d` the *signed* distance to the solid (negative inside, so that a guess through an
//! obstacle still has a gradient pointing out of it) and `c` the mission's clearance.
//! Outside the solid `d` equals [`crate::ir::Shape::distance`].

use crate::ir::Shape;
use nalgebra::{Vector2, Vector3};

/// Signed distance from `q`, the per-axis excess over a box's half-size (positive outside),
/// and its gradient with respect to `q`.
fn from_excess<const D: usize>(q: [f64; D]) -> (f64, [f64; D]) {
    let mut out = [0.0; D];
    let outside: f64 = q.iter().map(|v| v.max(0.0).powi(2)).sum::<f64>().sqrt();
    if outside > 0.0 {
        for (o, v) in out.iter_mut().zip(&q) {
            *o = v.max(0.0) / outside;
        }
        return (outside, out);
    }
    let (mut best, mut arg) = (f64::NEG_INFINITY, 0);
    for (i, v) in q.iter().enumerate() {
        if *v > best {
            best = *v;
            arg = i;
        }
    }
    out[arg] = 1.0;
    (best, out)
}

/// Signed distance from `p` to `shape` and its gradient in `p`.
pub(crate) fn signed_distance(shape: &Shape, p: &Vector3<f64>) -> (f64, Vector3<f64>) {
    match shape {
        Shape::Box(b) => {
            let c = (b.min_m + b.max_m) * 0.5;
            let half = (b.max_m - b.min_m) * 0.5;
            let r = p - c;
            let q = [0, 1, 2].map(|i| r[i].abs() - half[i]);
            let (d, g) = from_excess(q);
            let grad = Vector3::new(
                g[0] * r.x.signum(),
                g[1] * r.y.signum(),
                g[2] * r.z.signum(),
            );
            (d, grad)
        }
        Shape::Cylinder {
            center_m,
            radius_m,
            z_min_m,
            z_max_m,
        } => {
            let rel: Vector2<f64> = p.xy() - center_m;
            let r = rel.norm();
            let radial_dir = if r > 0.0 { rel / r } else { Vector2::x() };
            let zc = 0.5 * (z_min_m + z_max_m);
            let zh = 0.5 * (z_max_m - z_min_m);
            let q = [r - radius_m, (p.z - zc).abs() - zh];
            let (d, g) = from_excess(q);
            let grad = Vector3::new(
                g[0] * radial_dir.x,
                g[0] * radial_dir.y,
                g[1] * (p.z - zc).signum(),
            );
            (d, grad)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir::Aabb;

    fn shapes() -> Vec<Shape> {
        vec![
            Shape::Box(Aabb {
                min_m: Vector3::new(-1.0, -2.0, 0.0),
                max_m: Vector3::new(3.0, 1.0, 5.0),
            }),
            Shape::Cylinder {
                center_m: Vector2::new(2.0, -1.0),
                radius_m: 1.5,
                z_min_m: 0.0,
                z_max_m: 30.0,
            },
        ]
    }

    #[test]
    fn outside_it_is_the_ir_distance_and_inside_it_is_negative() {
        let mut rng = crate::testing::Rng(11);
        let mut u = |lo: f64, hi: f64| lo + (hi - lo) * 0.5 * (rng.uniform() + 1.0);
        for s in shapes() {
            for _ in 0..500 {
                let p = Vector3::new(u(-6.0, 8.0), u(-6.0, 6.0), u(-5.0, 35.0));
                let (d, g) = signed_distance(&s, &p);
                let exact = s.distance(&p);
                if exact > 0.0 {
                    assert!((d - exact).abs() < 1e-12, "{d} vs {exact}");
                } else {
                    assert!(d <= 0.0);
                }
                // The gradient of a distance function is a unit vector (away from ridges),
                // and matches central differences: step 1e-6 m, error ~1e-6 near curvature.
                assert!((g.norm() - 1.0).abs() < 1e-12);
                let e = 1e-6;
                for i in 0..3 {
                    let mut dp = Vector3::zeros();
                    dp[i] = e;
                    let num = (signed_distance(&s, &(p + dp)).0 - signed_distance(&s, &(p - dp)).0)
                        / (2.0 * e);
                    // Skip points within a step of a ridge (where d is not differentiable).
                    if (num.abs() - g[i].abs()).abs() > 1e-4 {
                        let near_ridge = (signed_distance(&s, &(p + dp)).1
                            - signed_distance(&s, &(p - dp)).1)
                            .norm()
                            > 1e-3;
                        assert!(near_ridge, "gradient {g} vs numeric {num} at {p}");
                    }
                }
            }
        }
    }
}

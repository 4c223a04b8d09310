//! Rings of points around a vertical cylinder, from the bottom of the surveyed band to its top.
//!
//! A cylinder of radius `r` about the vertical axis through `c`, surveyed over the band
//! `z0 .. z1` at standoff `d` with spacing `s` on the surface:
//!
//! * `m = ceil((z1 - z0) / s)` rings (at least 1), at the centres of equal bands:
//!   `z_k = z0 + (k + 1/2) (z1 - z0) / m`, so neighbouring rings are `(z1 - z0) / m <= s` apart;
//! * `n = max(3, ceil(2 pi r / s))` points per ring, at `theta_j = 2 pi j / n` from east toward
//!   north, so neighbouring image centres are `2 pi r / n <= s` apart along the surface (three at
//!   least, so that a thin column is seen from all round);
//! * each point on the circle of radius `R = r + d`: `p = (c + R (cos theta, sin theta), z_k)`,
//!   looking at the axis (`theta + pi`); flying through it counter-clockwise, the heading is
//!   `theta + pi/2`, with the surface on the left.

use super::{cells, centres, Station};
use crate::ir::normalise_heading;
use nalgebra::{Vector2, Vector3};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// The fewest points of a ring.
pub const MIN_PER_RING: f64 = 3.0;

/// `(n, m)`: points per ring and rings, as floats (module doc), for the band `z0 .. z1`.
pub fn layout(radius_m: f64, band_m: (f64, f64), spacing_m: f64) -> (f64, f64) {
    let per_ring = cells(TAU * radius_m, spacing_m).max(MIN_PER_RING);
    let rings = cells(band_m.1 - band_m.0, spacing_m);
    (per_ring, rings)
}

/// The points of `rings` rings of `per_ring` points (module doc), ring by ring from the bottom.
pub fn stations(
    center_m: Vector2<f64>,
    radius_m: f64,
    band_m: (f64, f64),
    standoff_m: f64,
    (per_ring, rings): (usize, usize),
) -> Vec<Station> {
    let ring_radius = radius_m + standoff_m;
    let mut out = Vec::with_capacity(per_ring * rings);
    for z in centres(band_m.0, band_m.1, rings) {
        for j in 0..per_ring {
            let theta = TAU * j as f64 / per_ring as f64;
            let (sin, cos) = theta.sin_cos();
            out.push(Station {
                position_m: Vector3::new(
                    center_m.x + ring_radius * cos,
                    center_m.y + ring_radius * sin,
                    z,
                ),
                facing_rad: normalise_heading(theta + PI),
                along_rad: normalise_heading(theta + FRAC_PI_2),
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir::Shape;

    const TOL: f64 = 1e-9;

    fn count(layout: (f64, f64)) -> (usize, usize) {
        (layout.0 as usize, layout.1 as usize)
    }

    #[test]
    fn counts_follow_the_closed_forms() {
        // r = 2.5 m, s = 3 m: 2 pi 2.5 / 3 = 5.24 -> 6 per ring; 0 .. 18 m: 6 rings exactly.
        assert_eq!(count(layout(2.5, (0.0, 18.0), 3.0)), (6, 6));
        // A thin column still gets three points a ring; a band lower than s one ring.
        assert_eq!(count(layout(0.2, (4.0, 5.0), 3.0)), (3, 1));
        // 2 pi 10 / 1 = 62.8 -> 63; 20 m / 1 m = 20 rings.
        assert_eq!(count(layout(10.0, (0.0, 20.0), 1.0)), (63, 20));
    }

    #[test]
    fn points_keep_the_standoff_face_the_axis_and_respect_the_spacing() {
        let center = Vector2::new(120.0, -4.0);
        let (radius, band, standoff, spacing) = (2.5, (1.0, 19.0), 4.0, 3.0);
        let layout = count(layout(radius, band, spacing));
        let points = stations(center, radius, band, standoff, layout);
        assert_eq!(points.len(), layout.0 * layout.1);
        let pier = Shape::Cylinder {
            center_m: center,
            radius_m: radius,
            z_min_m: 0.0,
            z_max_m: 20.0,
        };
        for p in &points {
            // Standoff: the distance to the solid is d.
            assert!((pier.distance(&p.position_m) - standoff).abs() < TOL);
            // Facing: the heading points from the point to the axis.
            let to_axis = center - p.position_m.xy();
            let bearing = normalise_heading(to_axis.y.atan2(to_axis.x));
            let off = (p.facing_rad - bearing).abs();
            assert!(
                off < TOL || (off - TAU).abs() < TOL,
                "{} vs {bearing}",
                p.facing_rad
            );
            // Along: square to the facing, the axis on the left.
            let left = normalise_heading(p.along_rad + FRAC_PI_2);
            assert!((left - p.facing_rad).abs() < TOL || (left - p.facing_rad).abs() > TAU - TOL);
        }
        // Spacing: the arc between neighbours on the surface and the ring pitch are at most s.
        let arc = TAU * radius / layout.0 as f64;
        assert!(arc <= spacing + TOL);
        let pitch = points[layout.0].position_m.z - points[0].position_m.z;
        assert!((pitch - (band.1 - band.0) / layout.1 as f64).abs() < TOL && pitch <= spacing);
        // The rings are centred in the band: half a pitch from each end.
        assert!((points[0].position_m.z - (band.0 + pitch / 2.0)).abs() < TOL);
        let top = points[points.len() - 1].position_m.z;
        assert!((top - (band.1 - pitch / 2.0)).abs() < TOL);
    }
}

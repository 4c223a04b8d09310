//! A grid of points on one face of an axis-aligned box, the camera square to the face.
//!
//! A face is a rectangle in two of the box's axes (`u`, `v`) at one end of the third, the
//! normal axis: `top` and `bottom` are `x, y` at `z_max` and `z_min`; `east` and `west` are
//! `y, z` at `x_max` and `x_min`; `north` and `south` are `x, z` at `y_max` and `y_min`. Optionally
//! restricted to its part inside a region box, the rectangle `[u0, u1] x [v0, v1]` is surveyed
//! at standoff `d` with spacing `s`:
//!
//! * `n_u = ceil((u1 - u0) / s)` columns and `n_v = ceil((v1 - v0) / s)` rows (at least one
//!   each), at the centres of equal cells: `u_i = u0 + (i + 1/2) (u1 - u0) / n_u`, and the same
//!   for `v`, so neighbouring image centres are at most `s` apart on the face;
//! * each point at `d` out along the outward normal: `x_normal = x_max + d` (or `x_min - d`);
//! * the order is a lawnmower's: row by row (`v` increasing), every other row reversed.
//!
//! Headings: a side face is looked at along its inward normal (`east` face: `180 deg`, the
//! camera looking west), and flown along its rows (`90 deg` on an `east`/`west` face, `0 deg`
//! on `north`/`south`). On a top or bottom face the camera looks down or up, so the heading is
//! free: the points look (and are flown) along the rectangle's longer side (`0 deg` along x,
//! `90 deg` along y).

use super::{cells, centres, Face, Station};
use crate::ir::Aabb;
use nalgebra::Vector3;
use std::f64::consts::{FRAC_PI_2, PI};

/// The normal axis, the outward sign and the two in-plane axes `(u, v)` of a face.
fn axes(face: Face) -> (usize, f64, usize, usize) {
    match face {
        Face::Top => (2, 1.0, 0, 1),
        Face::Bottom => (2, -1.0, 0, 1),
        Face::East => (0, 1.0, 1, 2),
        Face::West => (0, -1.0, 1, 2),
        Face::North => (1, 1.0, 0, 2),
        Face::South => (1, -1.0, 0, 2),
    }
}

/// The face's rectangle `((u0, u1), (v0, v1))`, within `region` if given; `None` when the
/// region leaves nothing of it.
pub fn rectangle(b: &Aabb, face: Face, region: Option<&Aabb>) -> Option<((f64, f64), (f64, f64))> {
    let (_, _, u, v) = axes(face);
    let side = |axis: usize| {
        let (mut low, mut high) = (b.min_m[axis], b.max_m[axis]);
        if let Some(r) = region {
            low = low.max(r.min_m[axis]);
            high = high.min(r.max_m[axis]);
        }
        (low < high).then_some((low, high))
    };
    Some((side(u)?, side(v)?))
}

/// `(n_u, n_v)` (module doc), as floats.
pub fn layout(rect: ((f64, f64), (f64, f64)), spacing_m: f64) -> (f64, f64) {
    let ((u0, u1), (v0, v1)) = rect;
    (cells(u1 - u0, spacing_m), cells(v1 - v0, spacing_m))
}

/// The headings `(facing, along)` of the points of a face (module doc).
fn headings(face: Face, rect: ((f64, f64), (f64, f64))) -> (f64, f64) {
    let ((u0, u1), (v0, v1)) = rect;
    let longer = if u1 - u0 >= v1 - v0 { 0.0 } else { FRAC_PI_2 };
    match face {
        Face::Top | Face::Bottom => (longer, longer),
        Face::East => (PI, FRAC_PI_2),
        Face::West => (0.0, FRAC_PI_2),
        Face::North => (3.0 * FRAC_PI_2, 0.0),
        Face::South => (FRAC_PI_2, 0.0),
    }
}

/// The grid's points (module doc).
pub fn stations(
    b: &Aabb,
    face: Face,
    rect: ((f64, f64), (f64, f64)),
    standoff_m: f64,
    (n_u, n_v): (usize, usize),
) -> Vec<Station> {
    let (normal, sign, u, v) = axes(face);
    let plane = if sign > 0.0 {
        b.max_m[normal] + standoff_m
    } else {
        b.min_m[normal] - standoff_m
    };
    let (facing_rad, along_rad) = headings(face, rect);
    let ((u0, u1), (v0, v1)) = rect;
    let columns: Vec<f64> = centres(u0, u1, n_u).collect();
    let mut out = Vec::with_capacity(n_u * n_v);
    for (row, y) in centres(v0, v1, n_v).enumerate() {
        let mut push = |x: f64| {
            let mut p = Vector3::zeros();
            p[normal] = plane;
            p[u] = x;
            p[v] = y;
            out.push(Station {
                position_m: p,
                facing_rad,
                along_rad,
            });
        };
        if row % 2 == 0 {
            columns.iter().copied().for_each(&mut push);
        } else {
            columns.iter().rev().copied().for_each(&mut push);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const TOL: f64 = 1e-9;

    fn deck() -> Aabb {
        Aabb {
            min_m: Vector3::new(0.0, -6.0, 20.0),
            max_m: Vector3::new(60.0, 6.0, 23.0),
        }
    }

    fn grid(face: Face, region: Option<&Aabb>, standoff: f64, spacing: f64) -> Vec<Station> {
        let b = deck();
        let Some(rect) = rectangle(&b, face, region) else {
            return Vec::new();
        };
        let (n_u, n_v) = layout(rect, spacing);
        stations(&b, face, rect, standoff, (n_u as usize, n_v as usize))
    }

    #[test]
    fn a_soffit_grid_has_the_closed_form_count_standoff_and_pitch() {
        // 60 m x 12 m at s = 4 m: 15 x 3 points, 3 m under the soffit.
        let points = grid(Face::Bottom, None, 3.0, 4.0);
        assert_eq!(points.len(), 45);
        let b = deck();
        for p in &points {
            assert!((p.position_m.z - 17.0).abs() < TOL);
            assert!((b.distance(&p.position_m) - 3.0).abs() < TOL);
            // The longer side is x: the points look along it.
            assert!(p.facing_rad.abs() < TOL && p.along_rad.abs() < TOL);
        }
        // Columns 4 m apart from x = 2 m; rows at y = -4, 0, 4 m; the second row reversed.
        assert!((points[0].position_m - Vector3::new(2.0, -4.0, 17.0)).norm() < TOL);
        assert!((points[1].position_m.x - 6.0).abs() < TOL);
        assert!((points[15].position_m - Vector3::new(58.0, 0.0, 17.0)).norm() < TOL);
        assert!((points[44].position_m - Vector3::new(58.0, 4.0, 17.0)).norm() < TOL);
    }

    #[test]
    fn side_faces_are_looked_at_along_their_inward_normal() {
        for (face, facing, outward) in [
            (Face::East, PI, Vector3::x()),
            (Face::West, 0.0, -Vector3::x()),
            (Face::North, 3.0 * FRAC_PI_2, Vector3::y()),
            (Face::South, FRAC_PI_2, -Vector3::y()),
        ] {
            let points = grid(face, None, 5.0, 2.0);
            assert!(!points.is_empty());
            for p in &points {
                assert!((p.facing_rad - facing).abs() < TOL, "{face:?}");
                // The facing heading is the inward normal: opposite the outward one.
                let look = Vector3::new(p.facing_rad.cos(), p.facing_rad.sin(), 0.0);
                assert!((look + outward).norm() < TOL, "{face:?}");
                assert!((deck().distance(&p.position_m) - 5.0).abs() < TOL);
            }
        }
        // The east face is 12 m x 3 m: 6 columns of 2 m, 2 rows (3 m / 2 m -> 2).
        assert_eq!(grid(Face::East, None, 5.0, 2.0).len(), 12);
    }

    #[test]
    fn a_region_restricts_the_face_and_can_leave_nothing() {
        let region = Aabb {
            min_m: Vector3::new(10.0, -100.0, 0.0),
            max_m: Vector3::new(30.0, 100.0, 100.0),
        };
        // 20 m x 12 m at 4 m: 5 x 3.
        let points = grid(Face::Bottom, Some(&region), 3.0, 4.0);
        assert_eq!(points.len(), 15);
        assert!(points
            .iter()
            .all(|p| (10.0..=30.0).contains(&p.position_m.x)));
        let away = Aabb {
            min_m: Vector3::new(100.0, -100.0, 0.0),
            max_m: Vector3::new(130.0, 100.0, 100.0),
        };
        assert!(rectangle(&deck(), Face::Bottom, Some(&away)).is_none());
    }
}

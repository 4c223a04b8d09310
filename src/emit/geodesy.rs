//! The mission's local east-north-up frame to WGS-84 geodetic coordinates and back:
//! ENU -> ECEF (rotation about the origin) -> geodetic latitude, longitude and ellipsoidal
//! height.
//!
//! Ellipsoid: WGS-84 (NIMA TR8350.2, Table 3.1: a = 6 378 137 m, 1/f = 298.257223563).
//! Geodetic to ECEF, the ENU rotation and the iterative ECEF to geodetic conversion are the
//! standard ones (e.g. Hofmann-Wellenhof, Lichtenegger & Wasle, *GNSS*, 2008, chapter 5): the
//! latitude is the fixed point of `lat = atan2(Z + e^2 N(lat) sin(lat), p)`, which contracts by
//! about e^2 per step near the surface.

use crate::ir::Origin;
use nalgebra::Vector3;

/// WGS-84 semi-major axis, m.
pub const A_M: f64 = 6_378_137.0;
/// WGS-84 flattening.
pub const F: f64 = 1.0 / 298.257_223_563;
/// First eccentricity squared, e^2 = f (2 - f).
const E2: f64 = F * (2.0 - F);

/// Most iterations of the latitude's fixed point; it converges to 1e-15 rad in about six near
/// the surface (the contraction is ~e^2 = 0.0067 per step).
const MAX_ITERATIONS: usize = 30;

/// A geodetic position: latitude and longitude in radians, height above the ellipsoid in m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geodetic {
    pub lat_rad: f64,
    pub lon_rad: f64,
    pub height_m: f64,
}

impl Geodetic {
    pub fn lat_deg(&self) -> f64 {
        self.lat_rad.to_degrees()
    }
    pub fn lon_deg(&self) -> f64 {
        self.lon_rad.to_degrees()
    }
}

impl From<Origin> for Geodetic {
    fn from(o: Origin) -> Self {
        Geodetic {
            lat_rad: o.lat_rad,
            lon_rad: o.lon_rad,
            height_m: o.alt_m,
        }
    }
}

/// Prime-vertical radius of curvature N at a latitude.
fn prime_vertical_m(lat_rad: f64) -> f64 {
    A_M / (1.0 - E2 * lat_rad.sin().powi(2)).sqrt()
}

/// Geodetic to Earth-centred Earth-fixed, m.
pub fn to_ecef(g: &Geodetic) -> Vector3<f64> {
    let n = prime_vertical_m(g.lat_rad);
    let (sl, cl) = g.lat_rad.sin_cos();
    let (so, co) = g.lon_rad.sin_cos();
    Vector3::new(
        (n + g.height_m) * cl * co,
        (n + g.height_m) * cl * so,
        (n * (1.0 - E2) + g.height_m) * sl,
    )
}

/// Earth-centred Earth-fixed to geodetic.
pub fn from_ecef(p: &Vector3<f64>) -> Geodetic {
    let lon_rad = p.y.atan2(p.x);
    let r = p.x.hypot(p.y);
    // Start from the geocentric latitude corrected for the flattening.
    let mut lat = p.z.atan2(r * (1.0 - E2));
    for _ in 0..MAX_ITERATIONS {
        let next = (p.z + E2 * prime_vertical_m(lat) * lat.sin()).atan2(r);
        let done = (next - lat).abs() < 1e-15;
        lat = next;
        if done {
            break;
        }
    }
    let n = prime_vertical_m(lat);
    let (sl, cl) = lat.sin_cos();
    // The better-conditioned of the two height formulas (cos(lat) vanishes at the poles).
    let height_m = if cl.abs() > sl.abs() {
        r / cl - n
    } else {
        p.z / sl - n * (1.0 - E2)
    };
    Geodetic {
        lat_rad: lat,
        lon_rad,
        height_m,
    }
}

/// The rows of the ECEF-to-ENU rotation at a geodetic position: east, north, up.
fn enu_axes(g: &Geodetic) -> [Vector3<f64>; 3] {
    let (sl, cl) = g.lat_rad.sin_cos();
    let (so, co) = g.lon_rad.sin_cos();
    [
        Vector3::new(-so, co, 0.0),
        Vector3::new(-sl * co, -sl * so, cl),
        Vector3::new(cl * co, cl * so, sl),
    ]
}

/// A point of the local east-north-up frame anchored at `origin` (x east, y north, z up, m).
pub fn enu_to_geodetic(origin: &Geodetic, enu_m: &Vector3<f64>) -> Geodetic {
    let [e, n, u] = enu_axes(origin);
    from_ecef(&(to_ecef(origin) + e * enu_m.x + n * enu_m.y + u * enu_m.z))
}

/// The inverse of [`enu_to_geodetic`].
pub fn geodetic_to_enu(origin: &Geodetic, g: &Geodetic) -> Vector3<f64> {
    let [e, n, u] = enu_axes(origin);
    let d = to_ecef(g) - to_ecef(origin);
    Vector3::new(e.dot(&d), n.dot(&d), u.dot(&d))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn anchor(lat_deg: f64, lon_deg: f64, h: f64) -> Geodetic {
        Geodetic {
            lat_rad: lat_deg.to_radians(),
            lon_rad: lon_deg.to_radians(),
            height_m: h,
        }
    }

    #[test]
    fn ecef_of_known_points() {
        // On the equator at the prime meridian: (a + h, 0, 0); at the pole: (0, 0, b + h) with
        // b = a (1 - f). Exact formulas, so only rounding of ~1e7 m values (~1e-9 m).
        let p = to_ecef(&anchor(0.0, 0.0, 100.0));
        assert!((p - Vector3::new(A_M + 100.0, 0.0, 0.0)).norm() < 1e-8);
        let p = to_ecef(&anchor(90.0, 0.0, 0.0));
        assert!((p.z - A_M * (1.0 - F)).abs() < 1e-8 && p.xy().norm() < 1e-8);
    }

    #[test]
    fn geodetic_round_trips_through_ecef() {
        // The iteration stops at 1e-15 rad (6e-9 m on the ground); heights to 1e-6 m absorb the
        // rounding of ~1e7 m coordinates.
        for lat in [-89.9, -60.0, -12.5, 0.0, 33.3, 48.629, 49.433, 75.0, 89.99] {
            for lon in [-179.0, -45.0, 0.0, 0.274, 2.441, 120.0] {
                for h in [-100.0, 0.0, 35.0, 9000.0] {
                    let g = anchor(lat, lon, h);
                    let back = from_ecef(&to_ecef(&g));
                    assert!((back.lat_rad - g.lat_rad).abs() < 1e-12, "{lat} {lon} {h}");
                    assert!((back.lon_rad - g.lon_rad).abs() < 1e-12, "{lat} {lon} {h}");
                    assert!((back.height_m - g.height_m).abs() < 1e-6, "{lat} {lon} {h}");
                }
            }
        }
    }

    #[test]
    fn straight_up_keeps_latitude_and_longitude() {
        let o = anchor(48.629, 2.441, 35.0);
        let g = enu_to_geodetic(&o, &Vector3::new(0.0, 0.0, 120.0));
        assert!((g.lat_rad - o.lat_rad).abs() < 1e-12 && (g.lon_rad - o.lon_rad).abs() < 1e-12);
        assert!((g.height_m - 155.0).abs() < 1e-6);
    }

    #[test]
    fn short_displacements_match_the_radii_of_curvature() {
        // d north moves the latitude by d / M (meridian radius), d east the longitude by
        // d / (N cos lat); the tangent plane rises above the ellipsoid by d^2 / (2 R). These are
        // first-order closed forms: their error is of order d^2 / R, 1.6 mm for d = 100 m, the
        // tolerance used (in metres along the ground).
        let o = anchor(49.433, 0.274, 10.0);
        let d = 100.0;
        let tol = d * d / 6.36e6;
        let n = prime_vertical_m(o.lat_rad);
        let m = A_M * (1.0 - E2) / (1.0 - E2 * o.lat_rad.sin().powi(2)).powf(1.5);
        let north = enu_to_geodetic(&o, &Vector3::new(0.0, d, 0.0));
        assert!(((north.lat_rad - o.lat_rad) * m - d).abs() < tol);
        assert!((north.lon_rad - o.lon_rad).abs() * n < tol);
        assert!((north.height_m - (10.0 + d * d / (2.0 * m))).abs() < tol);
        let east = enu_to_geodetic(&o, &Vector3::new(d, 0.0, 0.0));
        assert!(((east.lon_rad - o.lon_rad) * n * o.lat_rad.cos() - d).abs() < tol);
        assert!((east.height_m - (10.0 + d * d / (2.0 * n))).abs() < tol);
    }

    #[test]
    fn enu_round_trips() {
        // Rounding of ECEF coordinates (~1e7 m, ulp 1e-9 m) plus the iteration's 1e-15 rad.
        let o = anchor(48.629, 2.441, 35.0);
        for p in [
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(-40.0, -30.0, 0.0),
            Vector3::new(252.0, 12.0, 18.0),
            Vector3::new(-5000.0, 3000.0, 400.0),
        ] {
            let back = geodetic_to_enu(&o, &enu_to_geodetic(&o, &p));
            assert!((back - p).norm() < 1e-6, "{p:?} -> {back:?}");
        }
    }
}

//! 3D legs: the altitude change is flown along the horizontal path of the planar construction,
//! with the path angle a function of the horizontal arclength `s` (a trapezoid: ramp from gamma_0
//! to a plateau gamma_c, hold, ramp to gamma_f), like the Dubins airplane's low-altitude case;
//! when the path is too short for the climb even at the steepest plateau (its high-altitude
//! case), full circles at the path's fastest point lengthen it.
//!
//! Why it keeps every limit (derived): the horizontal path, its heading chi(s) and airspeed V(s)
//! are the planar leg's, flown with horizontal speed `ds/dt = V cos(gamma)`, so the controls
//! become `chi_dot = w cos(gamma)`, `V_dot = a cos(gamma)` (w, a those of the planar piece, both
//! within their limits, and cos(gamma) in (0, 1]) and `gamma_dot = k V cos(gamma)` with
//! `k = d gamma / ds` the ramp slope, chosen `k = gamma_dot_max / V_max` (resp. min), so
//! `|gamma_dot| <= |gamma_dot_max|`. The altitude is `dz/ds = tan(gamma)`, and on a ramp
//! `gamma = gamma_a + k s`:
//! ```text
//! z(s) = z_a + (ln cos(gamma_a) - ln cos(gamma_a + k s)) / k,     z = z_a + s tan(gamma_c) on the plateau.
//! ```
//! Time: `dt = dt_planar / cos(gamma)`.

use super::GeometricError;
use crate::ir::VerticalLimits;

/// The path-angle profile against horizontal arclength.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Profile {
    pub gamma0_rad: f64,
    pub plateau_rad: f64,
    pub gammaf_rad: f64,
    /// Slopes of the two ramps, rad/m (signed; 0 for no ramp).
    pub k1_radpm: f64,
    pub k3_radpm: f64,
    /// Lengths of the ramps and of the whole horizontal path, m.
    pub l1_m: f64,
    pub l3_m: f64,
    pub total_m: f64,
}

impl Profile {
    /// Level flight (planar missions).
    pub fn flat(total_m: f64) -> Self {
        Profile {
            gamma0_rad: 0.0,
            plateau_rad: 0.0,
            gammaf_rad: 0.0,
            k1_radpm: 0.0,
            k3_radpm: 0.0,
            l1_m: 0.0,
            l3_m: 0.0,
            total_m,
        }
    }

    pub fn is_flat(&self) -> bool {
        self.gamma0_rad == 0.0 && self.plateau_rad == 0.0 && self.gammaf_rad == 0.0
    }

    /// Arclengths where the profile changes formula.
    pub fn breaks_m(&self) -> [f64; 2] {
        [self.l1_m, self.total_m - self.l3_m]
    }

    /// Path angle and its slope d gamma / ds at `s`.
    pub fn gamma_at(&self, s: f64) -> (f64, f64) {
        let [b1, b2] = self.breaks_m();
        if s < b1 {
            (self.gamma0_rad + self.k1_radpm * s, self.k1_radpm)
        } else if s <= b2 {
            (self.plateau_rad, 0.0)
        } else {
            let g = self.plateau_rad + self.k3_radpm * (s - b2);
            (g, self.k3_radpm)
        }
    }

    /// Altitude gained from the start to `s`, m.
    pub fn dz_at(&self, s: f64) -> f64 {
        let [b1, b2] = self.breaks_m();
        let s1 = s.min(b1);
        let mut z = ramp_dz(self.gamma0_rad, self.k1_radpm, s1);
        if s > b1 {
            z += (s.min(b2) - b1) * self.plateau_rad.tan();
        }
        if s > b2 {
            z += ramp_dz(self.plateau_rad, self.k3_radpm, s - b2);
        }
        z
    }
}

/// `int_0^l tan(gamma_a + k s) ds` (derived above; `l tan(gamma_a)` when k = 0).
fn ramp_dz(gamma_a: f64, k: f64, l: f64) -> f64 {
    if k == 0.0 || l <= 0.0 {
        return l.max(0.0) * gamma_a.tan();
    }
    (gamma_a.cos().ln() - (gamma_a + k * l).cos().ln()) / k
}

/// Ramp slopes (rad per horizontal metre) that keep gamma-dot within its limits at any speed.
fn slopes(v: &VerticalLimits, speed_max_mps: f64) -> (f64, f64) {
    (
        v.climb_rate_radps.max / speed_max_mps,
        v.climb_rate_radps.min / speed_max_mps,
    )
}

/// The profile from gamma_0 to gamma_f with plateau `plateau` over `total_m`, or `None` when the
/// ramps do not fit.
fn with_plateau(
    v: &VerticalLimits,
    vmax: f64,
    g0: f64,
    gc: f64,
    gf: f64,
    total_m: f64,
) -> Option<Profile> {
    let (up, down) = slopes(v, vmax);
    let ramp = |from: f64, to: f64| {
        if to > from {
            (up, (to - from) / up)
        } else if to < from {
            (down, (to - from) / down)
        } else {
            (0.0, 0.0)
        }
    };
    let (k1, l1) = ramp(g0, gc);
    let (k3, l3) = ramp(gc, gf);
    (l1 + l3 <= total_m).then_some(Profile {
        gamma0_rad: g0,
        plateau_rad: gc,
        gammaf_rad: gf,
        k1_radpm: k1,
        k3_radpm: k3,
        l1_m: l1,
        l3_m: l3,
        total_m,
    })
}

/// The plateau range whose ramps fit in `total_m` (derived from `l1 + l3 <= total`, the ramp
/// lengths linear in the plateau on each side of [min, max](gamma_0, gamma_f)).
fn plateau_range(
    v: &VerticalLimits,
    vmax: f64,
    g0: f64,
    gf: f64,
    total_m: f64,
) -> Option<(f64, f64)> {
    let (up, down) = slopes(v, vmax);
    let (iu, id) = (1.0 / up, -1.0 / down);
    let hi = ((total_m + g0 * iu + gf * id) / (iu + id)).min(v.path_angle_rad.max);
    let lo = ((g0 * id + gf * iu - total_m) / (iu + id)).max(v.path_angle_rad.min);
    let hi = hi.max(g0.max(gf).min(v.path_angle_rad.max));
    let lo = lo.min(g0.min(gf).max(v.path_angle_rad.min));
    (with_plateau(v, vmax, g0, hi, gf, total_m).is_some()
        && with_plateau(v, vmax, g0, lo, gf, total_m).is_some())
    .then_some((lo, hi))
}

/// The profile over `total_m` reaching `dz_m`, or `None` when the path is too short.
pub fn design(
    v: &VerticalLimits,
    vmax: f64,
    g0: f64,
    gf: f64,
    dz_m: f64,
    total_m: f64,
) -> Option<Profile> {
    let (lo, hi) = plateau_range(v, vmax, g0, gf, total_m)?;
    let at = |gc: f64| with_plateau(v, vmax, g0, gc, gf, total_m);
    let (plo, phi) = (at(lo)?, at(hi)?);
    // The altitude error at each plateau is computed once and kept (`ta`, `tb` at the bracket's
    // ends, unscaled by the Illinois step) for the final choice.
    let (zlo, zhi) = (plo.dz_at(total_m), phi.dz_at(total_m));
    if dz_m < zlo - 1e-12 || dz_m > zhi + 1e-12 {
        return None;
    }
    // The altitude gained grows with the plateau (the profile rises pointwise): Illinois
    // regula falsi on the bracket [lo, hi] (piecewise smooth, kinks where the plateau passes
    // gamma_0 or gamma_f), to an altitude error of 1e-12 m (far below the 1e-6 m boundary
    // tolerance, far above the rounding of `dz_at`, ~1e-15 * total), or to a bracket of a few
    // ulps, bisecting instead when a step leaves the bracket.
    let f = |gc: f64| at(gc).map(|p| p.dz_at(total_m) - dz_m);
    let (mut a, mut b) = (lo, hi);
    let (mut fa, mut fb) = (zlo - dz_m, zhi - dz_m);
    let (mut ta, mut tb) = (fa, fb);
    for _ in 0..200 {
        if fa.abs() < 1e-12 || fb.abs() < 1e-12 {
            break;
        }
        let c = b - fb * (b - a) / (fb - fa);
        let c = if c.is_finite() && c > a.min(b) && c < a.max(b) {
            c
        } else {
            0.5 * (a + b)
        };
        if c <= a.min(b) || c >= a.max(b) {
            break;
        }
        let Some(fc) = f(c) else {
            break;
        };
        if fc * fb < 0.0 {
            (a, fa, ta) = (b, fb, tb);
        } else {
            fa *= 0.5;
        }
        (b, fb, tb) = (c, fc, fc);
    }
    let pa = at(a)?;
    let pb = at(b)?;
    Some(if ta.abs() <= tb.abs() { pa } else { pb })
}

/// At most this many circles (a climb of ~1000 circles is not a leg but a mission error).
const MAX_CIRCLES: u32 = 1024;

/// The least number of full circles of `loop_m` each to add to `total_m` so that `dz_m` can be
/// reached, and the profile; an error beyond [`MAX_CIRCLES`].
pub fn design_with_loops(
    v: &VerticalLimits,
    vmax: f64,
    g0: f64,
    gf: f64,
    dz_m: f64,
    total_m: f64,
    loop_m: f64,
) -> Result<(u32, Profile), GeometricError> {
    if let Some(p) = design(v, vmax, g0, gf, dz_m, total_m) {
        return Ok((0, p));
    }
    let fits = |k: u32| design(v, vmax, g0, gf, dz_m, total_m + f64::from(k) * loop_m);
    let mut hi = 1u32;
    while fits(hi).is_none() {
        if hi >= MAX_CIRCLES || loop_m.is_nan() || loop_m <= 0.0 {
            return Err(GeometricError::AltitudeUnreachable { dz_m });
        }
        hi *= 2;
    }
    let mut lo = hi / 2;
    // Reachable altitude only grows with the length: bisection on the number of circles.
    while hi - lo > 1 {
        let m = lo + (hi - lo) / 2;
        if fits(m).is_some() {
            hi = m;
        } else {
            lo = m;
        }
    }
    fits(hi)
        .map(|p| (hi, p))
        .ok_or(GeometricError::AltitudeUnreachable { dz_m })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir::Interval;

    fn limits() -> VerticalLimits {
        VerticalLimits {
            path_angle_rad: Interval {
                min: -0.35,
                max: 0.35,
            },
            climb_rate_radps: Interval {
                min: -0.26,
                max: 0.26,
            },
        }
    }

    #[test]
    fn climb_matches_a_numerical_integral_of_tan_gamma() {
        let v = limits();
        let p = design(&v, 4.0, 0.25, 0.0, 5.0, 30.0).unwrap_or_else(|| Profile::flat(0.0));
        assert!((p.dz_at(30.0) - 5.0).abs() < 1e-9);
        // Midpoint rule with 1e5 steps on a profile with two kinks: error ~ h^2 * tan'' * L
        // ~ (3e-4)^2 * 30 ~ 3e-6; 1e-5 m.
        let n = 100_000;
        let h = 30.0 / n as f64;
        let z: f64 = (0..n)
            .map(|i| p.gamma_at((i as f64 + 0.5) * h).0.tan() * h)
            .sum();
        assert!((z - 5.0).abs() < 1e-5, "{z}");
        assert!((p.gamma_at(0.0).0 - 0.25).abs() < 1e-15);
        assert!(p.gamma_at(30.0).0.abs() < 1e-12);
    }

    #[test]
    fn too_short_paths_get_the_fewest_circles() {
        let v = limits();
        // 20 m in 22 m of path needs about 55 m at tan(0.35) = 0.365: one 48 m circle.
        let (k, p) = design_with_loops(&v, 4.0, 0.25, 0.0, 20.0, 22.0, 48.3)
            .unwrap_or((0, Profile::flat(0.0)));
        assert_eq!(k, 1);
        assert!((p.dz_at(p.total_m) - 20.0).abs() < 1e-9);
        assert!(design(&v, 4.0, 0.25, 0.0, 20.0, 22.0).is_none());
    }
}

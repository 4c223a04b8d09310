//! Fail-fast test of trapped departures and arrivals: a cheap, conservative proof that every
//! trajectory of the kinematic model (thesis 4.24, within the limits; so every one this
//! generator can build, any family, any detour) leaving the start configuration, or reaching
//! the target one, in the leg's steady wind, enters an obstacle's clearance region. When it
//! holds no detour can help, and the leg is `Trapped` at once instead of after the whole
//! detour search (typically an inspection point a metre or two outside the clearance, facing
//! the structure, with the wind pushing toward it: `V_min > 0` forbids hovering in place).
//!
//! The proof (derived here). Over a step `[t_j, t_j+1]` from the start, the heading lies in
//! `[chi0 + w- t, chi0 + w+ t]` and the airspeed in `[max(V_min, V0 + a- t), min(V_max, V0 +
//! a+ t)]` at `t = t_j+1` (the ranges only widen: valid for the whole step), and the path
//! angle in `[gamma0 - k t, gamma0 + k t]` within its limits, `k = max |gamma_dot|`. For a
//! unit horizontal direction `n`, the support of the ground velocity set along `n` bounds
//! `n . (p(t) - p0)` from below (`c(T)`, summed over the steps), and along `n_perp` and `z` from
//! both sides; the running extremes over `[0, T]` bound the whole path so far. If `c(T) > 0`
//! then, by continuity, at some `s <= T` the path crosses the line `n . (p - p0) = c(T)` inside
//! the rectangle `[lat_lo, lat_hi] x [z_lo, z_hi]` of that line. If the rectangle's corners lie
//! inside one obstacle's clearance region (convex: a convex solid inflated by a ball), so does
//! the crossing point. Arrivals are the same argument in reversed time (heading + pi, reversed
//! wind, accelerations and rates negated). 32 directions and 48 steps over half a turn at the
//! largest turn rate; run only when the direct leg hits an obstacle (about 3 % of the bridge
//! matrix's time).
//!
//! Depth margin: the generator checks clearance on a grid (a quarter of the sampling step in
//! planar time, so at most `step / 8` from any instant), and the ground position moves at most
//! `(V_max + |W|) / cos(gamma_max)` per second of planar time: the corners must be inside the
//! clearance by that distance (plus 1e-7 m, the check's own margin) so that the grid point next
//! to the crossing is inside too, and the exhaustive search would reject every leg. (Legs over
//! `MAX_SAMPLES` steps long are checked more coarsely; for them the statement is that every
//! trajectory of the generator enters the clearance, even if between grid points.)

use crate::ir::{Configuration, Limits, Obstacles};
use nalgebra::{Vector2, Vector3};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Number of test directions and of time steps.
const DIRECTIONS: usize = 32;
const STEPS: usize = 48;

/// Which end of the leg is tested.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum End {
    /// Trajectories leaving the configuration (forward time).
    Departure,
    /// Trajectories reaching it (reversed time).
    Arrival,
}

impl std::fmt::Display for End {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            End::Departure => "leaving the start",
            End::Arrival => "reaching the target",
        })
    }
}

/// `max cos(delta - nu)` over `delta` in `[lo, hi]`.
fn max_cos(lo: f64, hi: f64, nu: f64) -> f64 {
    if hi - lo >= TAU {
        return 1.0;
    }
    if (nu - lo).rem_euclid(TAU) <= hi - lo {
        return 1.0;
    }
    (lo - nu).cos().max((hi - nu).cos())
}

/// The velocity set over one step: horizontal airspeed in `[rho_lo, rho_hi]`, heading in
/// `[d_lo, d_hi]` (plus the horizontal wind, added by the caller); vertical speed in
/// `[vz_lo, vz_hi]` (wind included).
#[derive(Debug, Clone, Copy)]
struct StepSet {
    rho_lo: f64,
    rho_hi: f64,
    d_lo: f64,
    d_hi: f64,
    vz_lo: f64,
    vz_hi: f64,
}

impl StepSet {
    /// `max n . v` over the set, `n = (cos nu, sin nu)`; `wind_along` is `n . wind` (the same
    /// for every step: computed once per direction).
    fn support(&self, nu: f64, wind_along: f64) -> f64 {
        let mc = max_cos(self.d_lo, self.d_hi, nu);
        let rho = if mc >= 0.0 { self.rho_hi } else { self.rho_lo };
        rho * mc + wind_along
    }
}

/// The obstacle (index) whose clearance every trajectory leaving (`Departure`) or reaching
/// (`Arrival`) `c` enters, if the test proves one; `None` proves nothing. `wind` is the steady
/// wind the leg is planned in (vertical component zero on planar missions), `step_s` the
/// generator's sampling step (planar time).
pub fn trapped(
    c: &Configuration,
    end: End,
    limits: &Limits,
    obstacles: &Obstacles,
    wind: &Vector3<f64>,
    step_s: f64,
) -> Option<usize> {
    if obstacles.items.is_empty() {
        return None;
    }
    let need = obstacles.clearance_m + 1e-7;
    // The configuration itself: the first (or last) grid point of every leg.
    if let Some(i) = obstacles
        .items
        .iter()
        .position(|o| o.shape.distance(&c.position_m) < need)
    {
        return Some(i);
    }
    let (v_min, v_max) = (limits.speed_mps.min, limits.speed_mps.max);
    let (a_lo, a_hi) = (limits.accel_mps2.min, limits.accel_mps2.max);
    let (w_lo, w_hi) = (limits.turn_rate_radps.min, limits.turn_rate_radps.max);
    let finite = [
        v_min, v_max, a_lo, a_hi, w_lo, w_hi, wind.x, wind.y, wind.z, step_s,
    ]
    .iter()
    .all(|v| v.is_finite());
    let w_abs = w_hi.max(-w_lo);
    if !(finite && v_min > 0.0 && v_max >= v_min && w_abs > 0.0 && step_s > 0.0) {
        return None;
    }
    // Reversed time: the motion direction is the heading + pi, the wind reversed, and the rates
    // and accelerations of the reversed path are minus the forward ones.
    let (sign, rate, accel) = match end {
        End::Departure => (1.0, (w_lo, w_hi), (a_lo, a_hi)),
        End::Arrival => (-1.0, (-w_hi, -w_lo), (-a_hi, -a_lo)),
    };
    let chi0 = c.heading_rad + if sign > 0.0 { 0.0 } else { PI };
    // The path angle changes by at most `k = max |gamma_dot|` per second, both ways in time
    // (the model's own limit, so the proof holds for any of its trajectories).
    let (gamma_lim, k) = match &limits.vertical {
        Some(v) => (
            (v.path_angle_rad.min, v.path_angle_rad.max),
            v.climb_rate_radps.max.max(-v.climb_rate_radps.min),
        ),
        None => ((0.0, 0.0), 0.0),
    };
    if !k.is_finite() {
        return None;
    }
    let gamma_abs = gamma_lim.0.abs().max(gamma_lim.1.abs());
    if gamma_abs.cos() <= 0.0 || !gamma_abs.is_finite() {
        return None;
    }
    let w_ground = sign * *wind;
    let lipschitz = (v_max + wind.norm()) / gamma_abs.cos();
    // The grid is at most step / 4 apart in planar time: any instant is within step / 8 of it.
    let margin = lipschitz * step_s / 8.0 + 1e-7;
    let allowed = obstacles.clearance_m - margin;
    if allowed < 0.0 {
        return None;
    }
    let horizon = PI / w_abs;
    let dt = horizon / STEPS as f64;
    let reach = (v_max + wind.norm()) * horizon;
    // Only obstacles the path can reach within the horizon.
    let near: Vec<usize> = (0..obstacles.items.len())
        .filter(|&i| {
            obstacles.items[i].shape.distance(&c.position_m) <= reach + obstacles.clearance_m
        })
        .collect();
    if near.is_empty() {
        return None;
    }
    let sets: Vec<StepSet> = (1..=STEPS)
        .map(|j| {
            let t = dt * j as f64;
            let v_lo = v_min.max(c.speed_mps + accel.0 * t).min(v_max);
            let v_hi = v_max.min(c.speed_mps + accel.1 * t).max(v_min);
            let g_lo = gamma_lim.0.max(c.path_angle_rad - k * t);
            let g_hi = gamma_lim.1.min(c.path_angle_rad + k * t);
            let (g_lo, g_hi) = (g_lo.min(g_hi), g_hi.max(g_lo));
            let cos_min = g_lo.cos().min(g_hi.cos());
            let cos_max = if g_lo <= 0.0 && g_hi >= 0.0 {
                1.0
            } else {
                g_lo.cos().max(g_hi.cos())
            };
            let sines = [g_lo.sin(), g_hi.sin()];
            let vz = [
                v_lo * sines[0],
                v_lo * sines[1],
                v_hi * sines[0],
                v_hi * sines[1],
            ];
            let vz_lo = sign * vz.iter().copied().fold(f64::INFINITY, f64::min);
            let vz_hi = sign * vz.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let (vz_lo, vz_hi) = (vz_lo.min(vz_hi), vz_hi.max(vz_lo));
            StepSet {
                rho_lo: v_lo * cos_min,
                rho_hi: v_hi * cos_max,
                d_lo: chi0 + rate.0 * t,
                d_hi: chi0 + rate.1 * t,
                vz_lo: vz_lo + w_ground.z,
                vz_hi: vz_hi + w_ground.z,
            }
        })
        .collect();
    // Vertical extremes over [0, t_k] (independent of the direction).
    let mut z = Vec::with_capacity(STEPS);
    let (mut z_lo, mut z_hi, mut run_lo, mut run_hi) = (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
    for s in &sets {
        z_lo += s.vz_lo * dt;
        z_hi += s.vz_hi * dt;
        run_lo = run_lo.min(z_lo);
        run_hi = run_hi.max(z_hi);
        z.push((run_lo, run_hi));
    }
    let planar = limits.vertical.is_none();
    for d in 0..DIRECTIONS {
        let nu = TAU * d as f64 / DIRECTIONS as f64;
        let n = Vector2::new(nu.cos(), nu.sin());
        let perp = Vector2::new(-n.y, n.x);
        let (mut along, mut lat_lo, mut lat_hi) = (0.0, 0.0_f64, 0.0_f64);
        let (mut run_lo, mut run_hi) = (0.0_f64, 0.0_f64);
        let wind = w_ground.xy();
        let (back, left, right) = (nu + PI, nu + FRAC_PI_2, nu - FRAC_PI_2);
        let wind_along = |nu: f64| wind.x * nu.cos() + wind.y * nu.sin();
        let (w_back, w_left, w_right) = (wind_along(back), wind_along(left), wind_along(right));
        for (s, &(zl, zh)) in sets.iter().zip(&z) {
            along -= s.support(back, w_back) * dt;
            lat_hi += s.support(left, w_left) * dt;
            lat_lo -= s.support(right, w_right) * dt;
            run_lo = run_lo.min(lat_lo);
            run_hi = run_hi.max(lat_hi);
            if along <= 0.0 {
                continue;
            }
            let base = c.position_m.xy() + n * along;
            let zs: &[f64] = if planar { &[0.0] } else { &[zl, zh] };
            for &i in &near {
                let shape = &obstacles.items[i].shape;
                let inside = [run_lo, run_hi].iter().all(|&l| {
                    let p = base + perp * l;
                    zs.iter().all(|&dz| {
                        shape.distance(&Vector3::new(p.x, p.y, c.position_m.z + dz)) <= allowed
                    })
                });
                if inside {
                    return Some(i);
                }
            }
        }
    }
    None
}

//! Legs along the free-space path: when no leg of the generator's own keeps the clearance, the
//! shortest path around the obstacles grown by the clearance and a margin (`free_space`) is the
//! corridor, and the leg is flown through a waypoint configuration at each of its bends, one
//! generator leg (in the wind, `wind::leg`) from each to the next, each checked and, if it
//! violates the clearance, replaced by its fastest clear family (`families`).
//!
//! **Waypoint configurations.** At a bend, the ground track should leave along the next
//! segment: the heading is the air heading that holds that ground direction in the steady wind
//! (the crab angle: air velocity `s d - W` with `|s d - W| = V`, `s > 0` the ground speed along
//! the unit direction `d`), of the outgoing segment or of the bisector of the two segments; the
//! path angle is the segment's slope (their mean for the bisector) within the limits; the
//! airspeed is slow (the wind plus 0.5 m/s, a tight turn that still makes way against it) or a
//! cruise (60 % of V_max). The four variants are built and the fastest clear one is kept.
//!
//! **Margins.** A turn at a bend swings outside the corner (a curve through the corner's vertex
//! lies on the outer side of both segments near it), so the margin only has to absorb the
//! generator's departures from the polyline between bends: 0.5 m, then one and two turning
//! radii at the slow speed (plus 1 and 2 m). The first margin with a clear variant wins.
//!
//! When the chord itself is clear of the grown obstacles (the generator's legs swing into one
//! near an end), the corridor is the chord with its midpoint as the one bend.

use super::families::{self, Effort};
use super::free_space::Space;
use super::timeline::Leg;
use super::{wind, Options};
use crate::ir::Configuration;
use crate::plan::LegProblem;
use nalgebra::{Vector2, Vector3};

/// Why no legs follow a corridor.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Failure {
    /// No path keeps the clearance at all (the roadmap of the obstacles grown by the clearance
    /// alone connects the ends by none).
    NoPath,
    /// Paths exist, but the generator's legs along them did not keep the clearance.
    Stuck,
}

/// How a bend's heading is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Bend {
    Outgoing,
    Bisector,
}

/// The speeds and sizes the corridor is built with (module doc).
struct Scale {
    slow_mps: f64,
    cruise_mps: f64,
    /// Turning radius at the slow speed, m.
    radius_m: f64,
    wind: Vector3<f64>,
}

impl Scale {
    fn of(problem: &LegProblem) -> Self {
        let limits = problem.limits;
        let wind = wind::steady_wind(problem);
        let (vmin, vmax) = (limits.speed_mps.min, limits.speed_mps.max);
        let turn = limits.turn_rate_radps.max.min(-limits.turn_rate_radps.min);
        let slow_mps = (wind.xy().norm() + 0.5).clamp(vmin, vmax);
        Scale {
            slow_mps,
            cruise_mps: (0.6 * vmax).max(slow_mps),
            radius_m: slow_mps / turn,
            wind,
        }
    }
}

/// The fastest clear legs from `problem.from` to `problem.to` along a corridor (module doc);
/// failing that, out of the start through an escape configuration, or into the target through
/// an approach one (`escapes`), the rest of the way by [`direct`].
pub(crate) fn follow(
    problem: &LegProblem,
    options: &Options,
    effort: &Effort,
) -> Result<Vec<Leg>, Failure> {
    let scale = Scale::of(problem);
    let (from, to) = (problem.from, problem.to);
    let mut found_path = false;
    if let Some(legs) = along(problem, options, &scale, &mut found_path, effort) {
        return Ok(legs);
    }
    let sub = |a: Configuration, b: Configuration| LegProblem {
        from: a,
        to: b,
        ..*problem
    };
    let join = |parts: [&[Leg]; 3]| parts.concat();
    // The escapes and approaches with the clear legs that join them to their ends.
    let outs: Vec<(Configuration, Leg)> = escapes(problem, &scale, &from, false)
        .into_iter()
        .filter_map(|e| {
            families::clear_leg(problem, &from, &e, options, f64::INFINITY, effort).map(|l| (e, l))
        })
        .collect();
    let ins: Vec<(Configuration, Leg)> = escapes(problem, &scale, &to, true)
        .into_iter()
        .filter_map(|a| {
            families::clear_leg(problem, &a, &to, options, f64::INFINITY, effort).map(|l| (a, l))
        })
        .collect();
    for (e, out) in &outs {
        if let Some(rest) = direct_noting(&sub(*e, to), options, &mut found_path, effort) {
            return Ok(join([&[*out], &rest, &[]]));
        }
    }
    for (a, into) in &ins {
        if let Some(first) = direct_noting(&sub(from, *a), options, &mut found_path, effort) {
            return Ok(join([&[], &first, &[*into]]));
        }
    }
    for (e, out) in &outs {
        for (a, into) in &ins {
            if let Some(mid) = direct_noting(&sub(*e, *a), options, &mut found_path, effort) {
                return Ok(join([&[*out], &mid, &[*into]]));
            }
        }
    }
    let exists = found_path
        || Space::new(
            problem.obstacles,
            problem.obstacles.clearance_m + 1e-3,
            problem.is_planar().then_some(from.position_m.z),
        )
        .path(&from.position_m, &to.position_m)
        .is_some();
    Err(if exists {
        Failure::Stuck
    } else {
        Failure::NoPath
    })
}

/// The generator's own clear leg (`families::clear_leg`), or else the legs [`along`] the
/// corridor: the way from an escape configuration on.
pub(crate) fn direct(problem: &LegProblem, options: &Options, effort: &Effort) -> Option<Vec<Leg>> {
    direct_noting(problem, options, &mut false, effort)
}

/// [`direct`], noting in `found_path` whether a corridor path exists.
fn direct_noting(
    problem: &LegProblem,
    options: &Options,
    found_path: &mut bool,
    effort: &Effort,
) -> Option<Vec<Leg>> {
    if let Some(leg) = families::clear_leg(
        problem,
        &problem.from,
        &problem.to,
        options,
        f64::INFINITY,
        effort,
    ) {
        return Some(vec![leg]);
    }
    along(problem, options, &Scale::of(problem), found_path, effort)
}

/// The fastest clear legs along the corridor from `problem.from` to `problem.to`, at the
/// first margin that has any (module doc); `found_path` is set when some margin has a path.
fn along(
    problem: &LegProblem,
    options: &Options,
    scale: &Scale,
    found_path: &mut bool,
    effort: &Effort,
) -> Option<Vec<Leg>> {
    let clearance_m = problem.obstacles.clearance_m;
    let plane = problem.is_planar().then_some(problem.from.position_m.z);
    let (a, b) = (problem.from.position_m, problem.to.position_m);
    for margin in [0.5, 1.0 + scale.radius_m, 2.0 + 2.0 * scale.radius_m] {
        let space = Space::new(problem.obstacles, clearance_m + margin, plane);
        let Some(mut path) = space.path(&a, &b) else {
            continue;
        };
        *found_path = true;
        if path.len() == 2 {
            path.insert(1, 0.5 * (a + b));
        }
        let mut best: Option<(f64, Vec<Leg>)> = None;
        for speed in [scale.slow_mps, scale.cruise_mps] {
            for bend in [Bend::Outgoing, Bend::Bisector] {
                let configs = waypoints(
                    problem,
                    &problem.from,
                    &path,
                    &problem.to,
                    speed,
                    bend,
                    &scale.wind,
                );
                let budget = best.as_ref().map_or(f64::INFINITY, |(t, _)| *t);
                if let Some(legs) = legs_through(problem, options, &configs, budget, effort) {
                    let t: f64 = legs.iter().map(Leg::duration_s).sum();
                    if best.as_ref().is_none_or(|(bt, _)| t < *bt) {
                        best = Some((t, legs));
                    }
                }
            }
        }
        if let Some((_, legs)) = best {
            return Some(legs);
        }
    }
    None
}

/// Escape configurations of an end `c` near an obstacle (`arrival`: approach configurations
/// of a target): straight out from the nearest obstacle, at two and four slow turning radii
/// (plus 1 m), heading away from it (toward the target for an approach, i.e. along the same
/// line reversed in time), at the slow speed. None when `c` is farther than that from every
/// obstacle's clearance.
fn escapes(
    problem: &LegProblem,
    scale: &Scale,
    c: &Configuration,
    arrival: bool,
) -> Vec<Configuration> {
    let p = c.position_m;
    let Some((d, shape)) = problem
        .obstacles
        .items
        .iter()
        .map(|o| (o.shape.distance(&p), o.shape))
        .min_by(|a, b| a.0.total_cmp(&b.0))
    else {
        return Vec::new();
    };
    let reach = 4.0 * scale.radius_m + 1.0;
    if d > problem.obstacles.clearance_m + reach {
        return Vec::new();
    }
    // Away from the obstacle: the horizontal gradient of the distance, by central differences
    // (the distance is 1-Lipschitz and smooth outside the solid's edges; 1 cm steps).
    let h = 0.01;
    let grad = Vector2::new(
        shape.distance(&(p + Vector3::new(h, 0.0, 0.0)))
            - shape.distance(&(p - Vector3::new(h, 0.0, 0.0))),
        shape.distance(&(p + Vector3::new(0.0, h, 0.0)))
            - shape.distance(&(p - Vector3::new(0.0, h, 0.0))),
    );
    if grad.norm() < 1e-9 {
        return Vec::new();
    }
    let away = grad.normalize();
    let clear = |q: &Vector3<f64>| {
        problem
            .obstacles
            .items
            .iter()
            .all(|o| o.shape.distance(q) >= problem.obstacles.clearance_m + 0.5)
    };
    [2.0, 4.0]
        .into_iter()
        .filter_map(|k| {
            let off = away * (k * scale.radius_m + 1.0);
            let q = p + Vector3::new(off.x, off.y, 0.0);
            // An approach flies in toward the target: along `-away`.
            let direction = if arrival { -away } else { away };
            clear(&q).then(|| Configuration {
                position_m: q,
                path_angle_rad: 0.0,
                heading_rad: crate::ir::normalise_heading(crab(
                    &direction,
                    scale.slow_mps,
                    &scale.wind.xy(),
                )),
                speed_mps: scale.slow_mps,
            })
        })
        .collect()
}

/// The configurations of a corridor from `first` to `last` along `path` (whose ends are their
/// positions): a waypoint at every bend.
fn waypoints(
    problem: &LegProblem,
    first: &Configuration,
    path: &[Vector3<f64>],
    last: &Configuration,
    speed_mps: f64,
    bend: Bend,
    wind: &Vector3<f64>,
) -> Vec<Configuration> {
    let gamma_limits = problem.limits.vertical.map(|v| v.path_angle_rad);
    let slope = |d: &Vector3<f64>| match gamma_limits {
        Some(g) => d.z.atan2(d.xy().norm()).clamp(g.min, g.max),
        None => 0.0,
    };
    let mut out = vec![*first];
    for k in 1..path.len() - 1 {
        let inward = path[k] - path[k - 1];
        let outward = path[k + 1] - path[k];
        let unit = |d: &Vector3<f64>| {
            let h = d.xy();
            (h.norm() > 1e-9).then(|| h / h.norm())
        };
        let direction = match (bend, unit(&inward), unit(&outward)) {
            (Bend::Bisector, Some(i), Some(o)) if (i + o).norm() > 1e-6 => {
                Some((i + o).normalize())
            }
            (_, _, Some(o)) => Some(o),
            (_, Some(i), None) => Some(i),
            _ => None,
        };
        let heading_rad = match direction {
            Some(d) => crab(&d, speed_mps, &wind.xy()),
            None => first.heading_rad,
        };
        let path_angle_rad = match bend {
            Bend::Outgoing => slope(&outward),
            Bend::Bisector => 0.5 * (slope(&inward) + slope(&outward)),
        };
        out.push(Configuration {
            position_m: path[k],
            path_angle_rad,
            heading_rad: crate::ir::normalise_heading(heading_rad),
            speed_mps,
        });
    }
    out.push(*last);
    out
}

/// The air heading that holds the ground direction `d` (unit) at airspeed `v` in the wind `w`
/// (module doc), or `d`'s own heading when the wind's cross component is beyond `v`.
fn crab(d: &Vector2<f64>, v: f64, w: &Vector2<f64>) -> f64 {
    let along = d.dot(w);
    let disc = v * v - (w.norm_squared() - along * along);
    let s = along + disc.max(0.0).sqrt();
    if disc < 0.0 || s <= 0.0 {
        return d.y.atan2(d.x);
    }
    let air = d * s - w;
    air.y.atan2(air.x)
}

/// One clear leg between each pair of consecutive configurations, the generator's or its
/// fastest clear family's; `None` when one has none, or once the legs so far reach `budget_s`.
fn legs_through(
    problem: &LegProblem,
    options: &Options,
    configs: &[Configuration],
    budget_s: f64,
    effort: &Effort,
) -> Option<Vec<Leg>> {
    let mut legs = Vec::with_capacity(configs.len() - 1);
    let mut total = 0.0;
    for pair in configs.windows(2) {
        let rest = budget_s - total;
        let leg = families::clear_leg(problem, &pair[0], &pair[1], options, rest, effort)?;
        total += leg.duration_s();
        if total >= budget_s {
            return None;
        }
        legs.push(leg);
    }
    Some(legs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_crab_heading_holds_the_ground_track() {
        // Ground direction north in a 2 m/s west wind at 4 m/s of airspeed: the air velocity
        // (2, s) with 4 + s^2 = 16, heading atan2(sqrt 12, 2) = 60 deg.
        let chi = crab(&Vector2::new(0.0, 1.0), 4.0, &Vector2::new(-2.0, 0.0));
        assert!(
            (chi.to_degrees() - 60.0).abs() < 1e-9,
            "{}",
            chi.to_degrees()
        );
        // The ground velocity (air + wind) is along the direction.
        let ground = Vector2::new(4.0 * chi.cos() - 2.0, 4.0 * chi.sin());
        assert!(ground.x.abs() < 1e-12 && ground.y > 0.0);
        // A cross wind above the airspeed: the direction's own heading.
        let chi = crab(&Vector2::new(1.0, 0.0), 1.0, &Vector2::new(0.0, 2.0));
        assert!(chi.abs() < 1e-12);
    }
}

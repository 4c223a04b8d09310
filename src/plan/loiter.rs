//! The dwell of a vehicle that cannot hover (point mass, airship): a loiter on a circle fixed
//! over the ground through the point, as fixed-wing autopilots orbit a point in the wind
//! (ArduPilot's LOITER_TURNS, PX4's orbit). It is planned with the plan ([`for_node`]): its
//! circle (centre, radius, direction), its entry (at the point, tangent to the vehicle's ground
//! track there) and its exit (back at the point after whole orbits, along the same track), in
//! the forecast wind at the point at the mission's start (the wind the travel-time matrix is
//! priced in). Its duration, whole orbits as close to the dwell as they come and at least one,
//! is the time the plan gives the point (`PlanNode::on_point_s`). In a wind `w` the air heading
//! must turn faster on the downwind side; the radius is the smallest whose steepest turn is
//! [`TURN_SHARE`] of the turn-rate limit. Of the two circles tangent to the track (left and
//! right), the one that keeps the obstacles' clearance is flown (else a circle through the
//! point with its centre in another direction; the one farther from them when none does, and
//! the report's clearance then says so). A circle that keeps the clearance plus the
//! supervision's position tolerance (the tracking error the supervisor lets pass on a leg) is
//! preferred to one that keeps the clearance alone: on generated point-mass missions the
//! vehicle flew 3-6 m off circles that grazed the clearance, into the structure. When the
//! airspeed cannot beat the wind there is no ground-fixed loiter: the vehicle circles in the air
//! mass for the dwell ([`in_air_mass`]).
//!
//! Geometry, for a ground circle of radius `r` and unit tangent `t(theta)` at the angle `theta`
//! about its centre: the ground speed `s` with air speed `V` solves `|s t - w| = V`,
//! `s = t.w + sqrt(V^2 - |w|^2 + (t.w)^2)`; `theta' = s / r`; the air heading is the direction
//! of `s t - w`, so `chi' = (d chi / d theta) s / r`, and `r = max |d chi / d theta| s / omega`
//! for a largest rate `omega`.

use super::compile::{NodeRole, PlanNode};
use super::hover::hovers;
use super::{Sample, Trajectory};
use crate::ir::{Configuration, Mission, Obstacles, VehicleKind};
use crate::wind::WindField;
use nalgebra::Vector3;
use std::f64::consts::TAU;

/// Of the turn-rate limit, what the loiter's steepest turn uses (the rest for the law's
/// corrections in gusts).
pub const TURN_SHARE: f64 = 0.7;

/// Directions tried for the centre of a circle through the point when neither tangent circle
/// keeps the clearance.
const CENTRE_DIRECTIONS: usize = 16;

/// Angular steps of the circle's construction (and its samples per orbit).
const STEPS: usize = 360;

/// A planned loiter: whole orbits of a ground circle from the point back to it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Loiter {
    /// The circle's centre, m (at the point's altitude).
    pub centre_m: Vector3<f64>,
    pub radius_m: f64,
    /// Counter-clockwise seen from above (to the left), else clockwise.
    pub counter_clockwise: bool,
    pub orbits: usize,
    /// The airspeed it is flown at, m/s.
    pub airspeed_mps: f64,
    /// The wind it is planned in (horizontal), m/s.
    pub wind_mps: Vector3<f64>,
    /// Whole orbits' time, s.
    pub duration_s: f64,
}

/// The loiter the plan gives `node`: for a vehicle that cannot hover, at an inspection point
/// with a dwell, in the forecast wind there at the mission's start. `None` otherwise, and when
/// the vehicle cannot beat that wind (it then circles in the air mass for the dwell).
///
/// An airship's dwell shorter than half an orbit is a pass ([`Loiter::is_pass`]): the orbits
/// nearest to it are none. The vehicle flies through the point on its legs, which arrive and
/// leave at the point's heading, and the plan gives the point no time of its own. Ours: an
/// airship turning at 1 deg/s orbits a circle 1.5 km across in 15 minutes, for a dwell of a
/// minute (corpus seed 2590051: four such orbits took 65 minutes of a 76-minute endurance), and
/// spends the dwell kilometres from the point, where a pass is within half the dwell's distance
/// of it. A point mass keeps at least one orbit: its orbits are short (tens of seconds) but in
/// a wind near its airspeed, where it holds station in flight instead (`sim::flight::station`).
pub fn for_node(mission: &Mission, node: &PlanNode) -> Option<Loiter> {
    if hovers(mission) || node.role != NodeRole::Inspect || node.dwell_s <= 0.0 {
        return None;
    }
    let p = node.config.position_m;
    let w = WindField::new(&mission.wind).forecast(0.0, &p);
    let l = plan(mission, &p, &node.config, w, node.dwell_s)?;
    let orbit_s = l.duration_s / l.orbits as f64;
    let airship = matches!(mission.vehicle.kind, VehicleKind::Airship(_));
    Some(if airship && node.dwell_s < 0.5 * orbit_s {
        Loiter {
            orbits: 0,
            duration_s: 0.0,
            ..l
        }
    } else {
        l
    })
}

/// Each node's loiter ([`for_node`]).
pub fn attach(mission: &Mission, nodes: &mut [PlanNode]) {
    for n in nodes {
        n.loiter = for_node(mission, n);
    }
}

/// The loiter for a dwell of `dwell_s` at `point` for a vehicle arriving in configuration `c`
/// in the wind `w` (held constant): whole orbits, at least one, as close to the dwell as they
/// come. `None` when the airspeed cannot beat the wind or the turn rate is zero.
pub fn plan(
    mission: &Mission,
    point: &Vector3<f64>,
    c: &Configuration,
    w: Vector3<f64>,
    dwell_s: f64,
) -> Option<Loiter> {
    let l = &mission.limits;
    let wh = Vector3::new(w.x, w.y, 0.0);
    // The airspeed: the point's, raised to beat the wind by 30 % where the limits allow.
    let v = c
        .speed_mps
        .max(1.3 * wh.norm())
        .clamp(l.speed_mps.min, l.speed_mps.max);
    let omega = TURN_SHARE * l.turn_rate_radps.max.min(-l.turn_rate_radps.min);
    if v <= 1.05 * wh.norm() || omega <= 0.0 {
        return None;
    }
    // The ground track at the point: the air velocity plus the wind, level.
    let air = Vector3::new(c.heading_rad.cos(), c.heading_rad.sin(), 0.0) * v;
    let track = (air + wh).normalize();
    // Candidates: the two circles tangent to the track (entered without a turn), then circles
    // through the point with their centre in each of CENTRE_DIRECTIONS directions, either way
    // round (entered with a turn the law flies).
    let left = Vector3::new(-track.y, track.x, 0.0);
    let mut candidates = vec![
        circle(point, &left, 1.0, v, &wh, omega),
        circle(point, &-left, -1.0, v, &wh, omega),
    ];
    for k in 0..CENTRE_DIRECTIONS {
        let a = TAU * k as f64 / CENTRE_DIRECTIONS as f64;
        let normal = Vector3::new(a.cos(), a.sin(), 0.0);
        for side in [1.0, -1.0] {
            candidates.push(circle(point, &normal, side, v, &wh, omega));
        }
    }
    let best = if mission.obstacles.items.is_empty() {
        &candidates[0]
    } else {
        let clearance: Vec<f64> = candidates
            .iter()
            .map(|k| k.least_clearance(&mission.obstacles))
            .collect();
        let turn = |k: &Circle| k.tangent().angle(&track);
        // The least turn among the circles that keep the clearance plus `margin_m`.
        let clear = |margin_m: f64| {
            (0..candidates.len())
                .filter(|&i| clearance[i] >= mission.obstacles.clearance_m + margin_m)
                .min_by(|&i, &j| turn(&candidates[i]).total_cmp(&turn(&candidates[j])))
        };
        let allowance = mission.supervision.position_tolerance_m;
        let i = clear(allowance).or_else(|| clear(0.0)).unwrap_or_else(|| {
            (0..candidates.len())
                .max_by(|&i, &j| clearance[i].total_cmp(&clearance[j]))
                .unwrap_or(0)
        });
        &candidates[i]
    };
    let orbit_s = best.orbit_s(v, &wh);
    let orbits = ((dwell_s / orbit_s).round() as usize).max(1);
    Some(Loiter {
        centre_m: best.centre,
        radius_m: best.radius_m,
        counter_clockwise: best.side > 0.0,
        orbits,
        airspeed_mps: v,
        wind_mps: wh,
        duration_s: orbits as f64 * orbit_s,
    })
}

impl Loiter {
    /// A dwell flown as a pass through the point: no orbit ([`for_node`]). Its circle is the
    /// one the vehicle would have flown (kept for the plan file's readers).
    pub fn is_pass(&self) -> bool {
        self.orbits == 0
    }

    /// The loiter's reference from the point back to it, sampled every [`STEPS`]-th of a turn
    /// (times from 0).
    pub fn trajectory(&self, point: &Vector3<f64>) -> Trajectory {
        let d = point - self.centre_m;
        let circle = Circle {
            centre: self.centre_m,
            radius_m: self.radius_m,
            theta0: d.y.atan2(d.x),
            side: if self.counter_clockwise { 1.0 } else { -1.0 },
        };
        circle.trajectory(self.airspeed_mps, &self.wind_mps, self.orbits, point.z)
    }
}

/// One ground circle through the point, its centre along `normal` from it, flown
/// counter-clockwise (`side` 1) or clockwise (-1).
struct Circle {
    centre: Vector3<f64>,
    radius_m: f64,
    /// Angle of the point about the centre, rad.
    theta0: f64,
    side: f64,
}

fn circle(
    point: &Vector3<f64>,
    normal: &Vector3<f64>,
    side: f64,
    v: f64,
    w: &Vector3<f64>,
    omega: f64,
) -> Circle {
    let theta0 = (-normal.y).atan2(-normal.x);
    // r from the steepest air-heading turn per ground angle (module doc).
    let mut steepest = 0.0f64;
    let mut previous: Option<f64> = None;
    let h = TAU / STEPS as f64;
    for k in 0..=STEPS {
        let theta = theta0 + side * h * k as f64;
        let (s, chi) = ground_speed_heading(theta, side, v, w);
        if let Some(p) = previous {
            let dchi = crate::control::rclf::wrap_angle(chi - p) / h;
            steepest = steepest.max(dchi.abs() * s);
        }
        previous = Some(chi);
    }
    Circle {
        centre: point + normal * (steepest / omega),
        radius_m: steepest / omega,
        theta0,
        side,
    }
}

/// Ground speed and air heading at angle `theta` of a circle flown on `side` at airspeed `v`.
fn ground_speed_heading(theta: f64, side: f64, v: f64, w: &Vector3<f64>) -> (f64, f64) {
    let t = Vector3::new(-theta.sin(), theta.cos(), 0.0) * side;
    let tw = t.dot(w);
    let s = tw + (v * v - w.norm_squared() + tw * tw).max(0.0).sqrt();
    let air = t * s - w;
    (s, air.y.atan2(air.x))
}

impl Circle {
    /// The ground direction at the point.
    fn tangent(&self) -> Vector3<f64> {
        Vector3::new(-self.theta0.sin(), self.theta0.cos(), 0.0) * self.side
    }

    fn at(&self, theta: f64, z: f64) -> Vector3<f64> {
        self.centre
            + Vector3::new(theta.cos(), theta.sin(), 0.0) * self.radius_m
            + Vector3::new(0.0, 0.0, z - self.centre.z)
    }

    fn least_clearance(&self, obstacles: &Obstacles) -> f64 {
        (0..STEPS)
            .map(|k| self.at(self.theta0 + TAU * k as f64 / STEPS as f64, self.centre.z))
            .flat_map(|p| obstacles.items.iter().map(move |o| o.shape.distance(&p)))
            .fold(f64::INFINITY, f64::min)
    }

    /// One orbit's time: the integral of r / s over the angle (midpoint rule, the steps of
    /// [`Circle::trajectory`]).
    fn orbit_s(&self, v: f64, w: &Vector3<f64>) -> f64 {
        let h = TAU / STEPS as f64;
        (0..STEPS)
            .map(|k| {
                let theta = self.theta0 + self.side * h * (k as f64 + 0.5);
                self.radius_m * h / ground_speed_heading(theta, self.side, v, w).0
            })
            .sum()
    }

    /// `orbits` whole orbits from the point back to it, sampled every [`STEPS`]-th of a turn.
    fn trajectory(&self, v: f64, w: &Vector3<f64>, orbits: usize, z: f64) -> Trajectory {
        let h = TAU / STEPS as f64;
        let mut samples = Vec::with_capacity(orbits * STEPS + 1);
        let mut t = 0.0;
        let mut chi_unwrapped: Option<f64> = None;
        for k in 0..=orbits * STEPS {
            let theta = self.theta0 + self.side * h * k as f64;
            let (_, chi) = ground_speed_heading(theta, self.side, v, w);
            let chi = match chi_unwrapped {
                Some(p) => p + crate::control::rclf::wrap_angle(chi - p),
                None => chi,
            };
            chi_unwrapped = Some(chi);
            samples.push(Sample {
                t_s: t,
                position_m: self.at(theta, z),
                path_angle_rad: 0.0,
                heading_rad: chi,
                speed_mps: v,
                control: Vector3::zeros(),
            });
            // Midpoint time of the next step.
            let (s_mid, _) = ground_speed_heading(theta + self.side * 0.5 * h, self.side, v, w);
            t += self.radius_m * h / s_mid;
        }
        // The turn rate applied from each sample to the next (the last holds it at 0).
        for k in 0..samples.len() - 1 {
            let dt = samples[k + 1].t_s - samples[k].t_s;
            samples[k].control.y = (samples[k + 1].heading_rad - samples[k].heading_rad) / dt;
        }
        Trajectory { samples }
    }
}

/// The fallback: circles to the left in the air mass through `c`, at its speed, at the turn
/// rate that closes one circle in `duration_s` (kept between half the turn-rate limit and the
/// limit, so a long dwell flies several tighter circles), drifting with the wind `w`.
pub fn in_air_mass(
    mission: &Mission,
    c: &Configuration,
    w: Vector3<f64>,
    duration_s: f64,
) -> Trajectory {
    let max_rate = mission
        .limits
        .turn_rate_radps
        .max
        .min(-mission.limits.turn_rate_radps.min);
    let omega = (TAU / duration_s).max(0.5 * max_rate).min(max_rate);
    let (v, chi0) = (c.speed_mps, c.heading_rad);
    let r = v / omega;
    let n = (duration_s / 0.5).ceil().max(2.0) as usize;
    let samples = (0..=n)
        .map(|k| {
            let t = duration_s * k as f64 / n as f64;
            let chi = chi0 + omega * t;
            let p = c.position_m
                + Vector3::new(
                    r * (chi.sin() - chi0.sin()),
                    -r * (chi.cos() - chi0.cos()),
                    0.0,
                )
                + w * t;
            Sample {
                t_s: t,
                position_m: p,
                path_angle_rad: 0.0,
                heading_rad: chi,
                speed_mps: v,
                control: Vector3::new(0.0, if k < n { omega } else { 0.0 }, 0.0),
            }
        })
        .collect();
    Trajectory { samples }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir::{Obstacle, Shape};
    use crate::span::Span;

    /// A point mass of 4 m/s top speed and a 30 deg/s turn rate (the example's vehicle with
    /// other limits).
    fn mission() -> Mission {
        let mut m = crate::check_source(include_str!("../../missions/example-3-1.mission"))
            .mission
            .expect("the example checks");
        m.limits.speed_mps.max = 4.0;
        m.limits.turn_rate_radps.min = -30f64.to_radians();
        m.limits.turn_rate_radps.max = 30f64.to_radians();
        m
    }

    fn config(heading_rad: f64, speed_mps: f64) -> Configuration {
        Configuration {
            position_m: Vector3::new(10.0, 20.0, 5.0),
            path_angle_rad: 0.0,
            heading_rad,
            speed_mps,
        }
    }

    /// An inspection node of `mission` at `config` with a dwell.
    fn node(c: Configuration, dwell_s: f64) -> PlanNode {
        PlanNode {
            name: "p".into(),
            role: NodeRole::Inspect,
            config: c,
            dwell_s,
            loiter: None,
            acquire_s: 0.0,
        }
    }

    /// An airship's dwell shorter than half its orbit is a pass, a longer one whole orbits; a
    /// point mass keeps at least one orbit, however short its dwell.
    #[test]
    fn a_short_dwell_of_an_airship_is_a_pass() {
        let airship = crate::check_source(include_str!("testdata/airship-survey.mission"))
            .mission
            .expect("the survey checks");
        // "survey 2" with its dwell of 63 s, at its speed and heading within the checked limits.
        let at = Configuration {
            position_m: Vector3::new(121.0, 661.0, 179.0),
            path_angle_rad: 0.0,
            heading_rad: 302.3f64.to_radians(),
            speed_mps: 9.72,
        };
        let pass = for_node(&airship, &node(at, 63.0)).expect("a loiter or a pass");
        assert!(pass.is_pass(), "{pass:?}");
        // Exactly none: the plan gives the point no time of its own.
        assert!(pass.duration_s.abs() < 1e-12, "{pass:?}");
        assert!(node_with(pass, at, 63.0).on_point_s().abs() < 1e-12);
        // Its orbit (the circle a loiter would fly) is over 10 minutes: two of them for a dwell
        // of twice that.
        let orbit_s = plan(
            &airship,
            &at.position_m,
            &at,
            airship_wind(&airship, &at),
            1.0,
        )
        .expect("an orbit")
        .duration_s;
        assert!(orbit_s > 600.0, "{orbit_s} s");
        let long = for_node(&airship, &node(at, 2.0 * orbit_s)).expect("a loiter");
        assert_eq!(long.orbits, 2);
        assert!((long.duration_s - 2.0 * orbit_s).abs() < 1e-6 * orbit_s);
        // The point mass: one whole orbit for a dwell of 1 s.
        let m = mission();
        let c = config(0.0, 2.0);
        let l = for_node(&m, &node(c, 1.0)).expect("a loiter");
        assert_eq!(l.orbits, 1);
        assert!(!l.is_pass());
    }

    fn node_with(l: Loiter, c: Configuration, dwell_s: f64) -> PlanNode {
        PlanNode {
            loiter: Some(l),
            ..node(c, dwell_s)
        }
    }

    fn airship_wind(m: &Mission, c: &Configuration) -> Vector3<f64> {
        WindField::new(&m.wind).forecast(0.0, &c.position_m)
    }

    /// Calm air: a circle of radius V / (0.7 omega) (the air heading turns as the ground
    /// angle: d chi / d theta = 1), from the point back to it, whole orbits nearest the dwell.
    #[test]
    fn in_calm_air_the_circle_has_the_kinematic_radius() {
        let m = mission();
        let c = config(0.3, 3.0);
        let omega = TURN_SHARE * 30f64.to_radians();
        let t = plan(&m, &c.position_m, &c, Vector3::zeros(), 100.0)
            .unwrap()
            .trajectory(&c.position_m);
        let r = 3.0 / omega;
        let orbit_s = TAU * r / 3.0;
        let first = t.samples[0].position_m;
        let last = t.samples[t.samples.len() - 1].position_m;
        // Rounding of the sum of 360 steps: 1e-9 m.
        assert!((first - c.position_m).norm() < 1e-9 && (last - c.position_m).norm() < 1e-9);
        let orbits = (100.0 / orbit_s).round();
        assert!(
            (t.duration_s() - orbits * orbit_s).abs() < 1e-6,
            "{}",
            t.duration_s()
        );
        let centre =
            t.samples.iter().map(|s| s.position_m).sum::<Vector3<f64>>() / t.samples.len() as f64;
        for s in &t.samples {
            // The mean of the samples is within r / 360 of the centre (the repeated point).
            assert!(((s.position_m - centre).norm() - r).abs() < r / 100.0);
        }
    }

    /// In a 2 m/s wind the ground circle is flown at the airspeed (finite differences of the
    /// samples' positions against air velocity + wind, within 0.5 %: the step is a degree), and
    /// its steepest turn is 0.7 of the turn-rate limit (within 1 %, the step's resolution).
    #[test]
    fn in_wind_the_circle_is_flown_at_the_airspeed_within_the_turn_rate() {
        let m = mission();
        let c = config(1.0, 3.0);
        let w = Vector3::new(2.0, 0.0, 0.0);
        let t = plan(&m, &c.position_m, &c, w, 60.0)
            .unwrap()
            .trajectory(&c.position_m);
        let mut steepest = 0.0f64;
        for p in t.samples.windows(2) {
            let dt = p[1].t_s - p[0].t_s;
            let ground = (p[1].position_m - p[0].position_m) / dt;
            let chi = 0.5 * (p[0].heading_rad + p[1].heading_rad);
            let air = Vector3::new(chi.cos(), chi.sin(), 0.0) * 3.0;
            assert!(
                (ground - (air + w)).norm() < 0.005 * 3.0,
                "{ground} vs {}",
                air + w
            );
            steepest = steepest.max(p[0].control.y.abs());
        }
        let omega = TURN_SHARE * 30f64.to_radians();
        assert!(
            (steepest / omega - 1.0).abs() < 0.01,
            "{steepest} vs {omega}"
        );
    }

    /// The plan's loiter of an inspection point with a dwell is its whole orbits, and the time
    /// the plan gives the point; a waypoint (no dwell) has none.
    #[test]
    fn the_plan_gives_a_point_its_loiters_whole_orbits() {
        let m = mission();
        let c = config(0.3, 3.0);
        let mut node = PlanNode {
            name: "p".into(),
            role: NodeRole::Inspect,
            config: c,
            dwell_s: 100.0,
            loiter: None,
            acquire_s: 0.0,
        };
        let l = for_node(&m, &node).expect("a point mass loiters");
        let orbit_s = l.duration_s / l.orbits as f64;
        // Whole orbits nearest the dwell: within half an orbit of it.
        assert!((l.duration_s - 100.0).abs() <= 0.5 * orbit_s + 1e-9);
        node.loiter = Some(l);
        assert!((node.on_point_s() - l.duration_s).abs() < 1e-12);
        // Its trajectory closes at the point after the planned time (1e-6 s: the sum of 360
        // midpoint steps per orbit against the same sum).
        let t = l.trajectory(&c.position_m);
        assert!((t.duration_s() - l.duration_s).abs() < 1e-6);
        node.role = NodeRole::Waypoint;
        assert!(for_node(&m, &node).is_none());
    }

    /// A wall 3 m beside the point across the track: the tangent circles run into it, so the
    /// loiter flown is one through the point that keeps the clearance.
    #[test]
    fn the_circle_keeps_clear_of_a_wall_beside_the_point() {
        let mut m = mission();
        m.obstacles.clearance_m = 1.0;
        // A wall 3 m north of the point, the track north, into it: both tangent circles
        // (radius 8.2 m, centres 8.2 m east and west of the point) reach y = 28.2.
        m.obstacles.items.push(Obstacle {
            name: "wall".into(),
            shape: Shape::Box(crate::ir::Aabb {
                min_m: Vector3::new(-100.0, 23.0, 0.0),
                max_m: Vector3::new(100.0, 24.0, 50.0),
            }),
            span: Span::new(0, 0),
        });
        let c = config(std::f64::consts::FRAC_PI_2, 3.0);
        let t = plan(&m, &c.position_m, &c, Vector3::zeros(), 60.0)
            .unwrap()
            .trajectory(&c.position_m);
        let northmost = t
            .samples
            .iter()
            .map(|s| s.position_m.y)
            .fold(f64::MIN, f64::max);
        assert!(northmost < 22.0 + 1e-9, "reaches y = {northmost}");
        let least = t
            .samples
            .iter()
            .map(|s| m.obstacles.items[0].shape.distance(&s.position_m))
            .fold(f64::INFINITY, f64::min);
        assert!(least >= 1.0, "least clearance {least}");
    }
}

//! Hover departures: a hovering vehicle (a quadrotor) may yaw on the spot before it leaves a
//! point where it stopped.
//!
//! The kinematic model (thesis 4.24) ties the heading to the air velocity and keeps the speed
//! above `V_min`, so a configuration that faces an obstacle with the wind pushing toward it
//! can have no trajectory out: the model can neither stop nor turn on the spot. A quadrotor
//! can. At a point where it stops (the base before take-off, an inspection point with a
//! dwell), it hovers, so before leaving it may yaw to another departure heading at its yaw
//! rate; the leg then starts from the point with that heading (same position, path angle and
//! speed) and the yaw time is part of the tour's flight time.
//!
//! Which heading: the point's own first (no yaw), so a point that can be left as written is
//! left as written and the thesis's construction is unchanged. Only when the generator finds
//! no trajectory from it are the other candidates tried: every [`CANDIDATE_STEP_DEG`] around
//! the point's heading, the heading straight into the wind and the bearing to the target; the
//! fastest yaw plus leg wins (ties: the smaller yaw, then the earlier candidate).
//!
//! Yaw rate: the mission's turn-rate limit (the smaller of |chi'_min| and chi'_max), the rate
//! the vehicle turns at in flight; a real multirotor yaws at least that fast in a hover.

//! **Stops.** On an inspection mission a quadrotor stops at its points and at the base: it may
//! arrive flying in any direction, stops (ground speed zero), yaws to the point's heading (where
//! its camera looks), dwells, yaws again and leaves ([`stop_problem`], [`stop_leg`]). In the
//! kinematic model a vehicle stopped in the steady wind `W` flies into it at `V = |W|`: that is
//! the configuration its legs end and start at ([`hover_config`]). In a wind below `V_min` the
//! model cannot stop: the vehicle then flies at `V_min` (at most `V_min + |W|` over the ground,
//! what the autopilot's position hold absorbs), with a free heading, the bearing of the leg's
//! chord first. The point's own speed and path angle are then not used. A point mass and an
//! airship keep the thesis's configuration semantics.
//!
use super::compile::NodeRole;
use super::geometric::{self, GeometricError, Options};
use super::LegProblem;
use crate::control::rclf::wrap_angle;
use crate::ir::{normalise_heading, Configuration, Limits, Mission, Task, VehicleKind};
use crate::wind::WindField;
use nalgebra::Vector3;

/// Spacing of the candidate departure headings, degrees.
pub const CANDIDATE_STEP_DEG: f64 = 30.0;

/// How a leg leaves its start point: with `heading_rad`, after yawing `yaw_s` on the spot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Departure {
    pub heading_rad: f64,
    pub yaw_s: f64,
}

impl Departure {
    /// Leaving as written.
    pub fn as_written(c: &Configuration) -> Self {
        Departure {
            heading_rad: c.heading_rad,
            yaw_s: 0.0,
        }
    }

    /// The start configuration of the leg.
    pub fn config(&self, point: &Configuration) -> Configuration {
        Configuration {
            heading_rad: self.heading_rad,
            ..*point
        }
    }
}

/// Whether the mission's vehicle can stop and yaw on the spot.
pub fn hovers(mission: &Mission) -> bool {
    matches!(mission.vehicle.kind, VehicleKind::Quadrotor(_))
}

/// Whether a leg may start with a yaw on the spot: a hovering vehicle at the base (before
/// take-off) or at a point it dwells at (it stops there anyway).
pub fn may_yaw(mission: &Mission, base: bool, dwell_s: f64) -> bool {
    hovers(mission) && (base || dwell_s > 0.0)
}

/// The yaw rate on the spot, rad/s (module doc).
pub fn yaw_rate_radps(mission: &Mission) -> f64 {
    let r = &mission.limits.turn_rate_radps;
    r.max.min(-r.min)
}

/// The departures worth trying from `problem.from` toward `problem.to`, the point's own first.
pub fn candidates(problem: &LegProblem, yaw_rate_radps: f64) -> Vec<Departure> {
    let from = &problem.from;
    let chi0 = from.heading_rad;
    let steps = (360.0 / CANDIDATE_STEP_DEG).round() as usize;
    let mut headings: Vec<f64> = (0..steps)
        .map(|k| chi0 + (k as f64 * CANDIDATE_STEP_DEG).to_radians())
        .collect();
    let w = problem.wind.forecast(problem.start_s, &from.position_m);
    if w.x.hypot(w.y) > 1e-9 {
        headings.push((-w.y).atan2(-w.x));
    }
    let d = problem.to.position_m - from.position_m;
    if d.x.hypot(d.y) > 1e-9 {
        headings.push(d.y.atan2(d.x));
    }
    headings
        .into_iter()
        .map(|chi| {
            let turn = wrap_angle(chi - chi0);
            Departure {
                heading_rad: normalise_heading(chi0 + turn),
                yaw_s: turn.abs() / yaw_rate_radps,
            }
        })
        .collect()
}

/// The fastest departure and its leg time (yaw excluded) by the fast generator, the yaw
/// starting at `problem.start_s` and the leg after it: the point's own heading when it has a
/// trajectory; otherwise, when `may_yaw`, the best candidate. The error is the one of the
/// point's own heading when nothing works.
pub fn departure(
    problem: &LegProblem,
    may_yaw: bool,
    yaw_rate_radps: f64,
) -> Result<(Departure, f64), GeometricError> {
    let options = Options::default();
    let own = geometric::leg_time_with(problem, &options);
    from_own(problem, may_yaw, yaw_rate_radps, own, &options)
}

/// [`departure`] given the fail-fast test of the point's own heading's leg
/// (`geometric::leg_time_with_ends`), with the generator's `options`: the travel-time matrix
/// tests each node once.
pub fn departure_with_ends(
    problem: &LegProblem,
    may_yaw: bool,
    yaw_rate_radps: f64,
    options: &Options,
    ends: impl FnOnce() -> Option<(usize, geometric::reach::End)>,
) -> Result<(Departure, f64), GeometricError> {
    let own = geometric::leg_time_with_ends(problem, options, ends);
    from_own(problem, may_yaw, yaw_rate_radps, own, options)
}

/// [`departure`] given the leg time with the point's own heading.
fn from_own(
    problem: &LegProblem,
    may_yaw: bool,
    yaw_rate_radps: f64,
    own: Result<f64, GeometricError>,
    options: &Options,
) -> Result<(Departure, f64), GeometricError> {
    match own {
        Ok(t) => Ok((Departure::as_written(&problem.from), t)),
        Err(e) if may_yaw && e.another_leg_may_help() => {
            yawed_with(problem, yaw_rate_radps, options).ok_or(e)
        }
        Err(e) => Err(e),
    }
}

/// The fastest yawed departure (the candidates after the point's own heading) and its leg time
/// (yaw excluded), for a leg the point's own heading cannot fly; `None` when none flies.
pub fn yawed(problem: &LegProblem, yaw_rate_radps: f64) -> Option<(Departure, f64)> {
    yawed_with(problem, yaw_rate_radps, &Options::default())
}

/// [`yawed`] with the generator's `options`.
fn yawed_with(
    problem: &LegProblem,
    yaw_rate_radps: f64,
    options: &Options,
) -> Option<(Departure, f64)> {
    // A zero turn-rate limit (allowed: it only has to contain 0) cannot yaw.
    if yaw_rate_radps.is_nan() || yaw_rate_radps <= 0.0 {
        return None;
    }
    let mut best: Option<(Departure, f64)> = None;
    for d in candidates(problem, yaw_rate_radps).into_iter().skip(1) {
        // The leg starts once the yaw is done, in the forecast of that time.
        let leg = LegProblem {
            from: d.config(&problem.from),
            start_s: problem.start_s + d.yaw_s,
            ..*problem
        };
        let Ok(t) = geometric::leg_time_with(&leg, options) else {
            continue;
        };
        let better = best.as_ref().is_none_or(|(b, bt)| {
            let (total, best_total) = (d.yaw_s + t, b.yaw_s + bt);
            // Equal totals up to the generator's rounding: the smaller yaw.
            total < best_total - 1e-9 || (total <= best_total + 1e-9 && d.yaw_s < b.yaw_s)
        });
        if better {
            best = Some((d, t));
        }
    }
    best
}

/// Whether the mission's vehicle stops at its nodes (module doc): a quadrotor inspecting.
pub fn stops(mission: &Mission) -> bool {
    stops_for(
        &mission.vehicle.kind,
        matches!(mission.task, Task::Inspect(_)),
    )
}

/// The time the plan gives a vehicle that stops at its points to acquire an inspection point
/// before its dwell, s: the simulator's acquisition (`sim::flight::hover::acquire`) holds the
/// point until the vehicle is within the point tolerance, still and facing the point's heading,
/// which the legs and yaws do not budget. Measured on generated missions (seeds 2360029,
/// 2360031, 16 acquisitions): 1.2-8.9 s, mean 4.5 s; tours of 6-12 points that ran 8-58 s past
/// their endurance spent 25-40 s of it acquiring. The mean, rounded up: the tour's sum is what
/// matters (the vehicle's `reserve` takes the spread).
pub const ACQUIRE_ALLOWANCE_S: f64 = 5.0;

/// [`ACQUIRE_ALLOWANCE_S`] for a node of role `role` of `mission` when the vehicle stops at its
/// points and the node is an inspection point, else 0 (the base, a waypoint, a vehicle that
/// flies through).
pub fn acquire_allowance_s(mission: &Mission, role: NodeRole) -> f64 {
    if stops(mission) && role == NodeRole::Inspect {
        ACQUIRE_ALLOWANCE_S
    } else {
        0.0
    }
}

/// [`stops`] of a vehicle kind on an inspection mission (`inspect`) or another.
pub fn stops_for(kind: &VehicleKind, inspect: bool) -> bool {
    matches!(kind, VehicleKind::Quadrotor(_)) && inspect
}

/// The heading of a vehicle stopped in the steady wind `w`: into the horizontal wind, when the
/// speed limits allow flying at its speed (`None`: free).
pub fn hover_heading(limits: &Limits, w: &Vector3<f64>) -> Option<f64> {
    let speed = w.xy().norm();
    (speed >= limits.speed_mps.min && speed <= limits.speed_mps.max)
        .then(|| normalise_heading((-w.y).atan2(-w.x)))
}

/// The configuration of a vehicle stopped at `position_m` in the steady wind `w` (module doc):
/// level, into the wind at its speed, or at `V_min` with `free_heading_rad` in a weaker wind.
pub fn hover_config(
    limits: &Limits,
    w: &Vector3<f64>,
    position_m: Vector3<f64>,
    free_heading_rad: f64,
) -> Configuration {
    let (heading_rad, speed_mps) = match hover_heading(limits, w) {
        Some(h) => (h, w.xy().norm()),
        None => (normalise_heading(free_heading_rad), limits.speed_mps.min),
    };
    Configuration {
        position_m,
        path_angle_rad: 0.0,
        heading_rad,
        speed_mps,
    }
}

/// How a leg between two stops is flown: the yaw on the spot before it (from the point's
/// heading to the departure's), and the one after it (from the arrival's heading to the next
/// point's; none at the base, where the vehicle lands).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stops {
    pub departure_yaw_s: f64,
    pub arrival_yaw_s: f64,
}

/// The leg from a stop at `from` to a stop at `to` (configurations as written: their positions
/// and headings are used), its departure yaw starting at mission time `yaw_start_s`, with the
/// free headings `free` (departure, arrival) used where the wind leaves them free. The leg
/// starts after the yaw, in the forecast of that time, and both ends are stopped in that wind
/// (the wind the generator plans the leg in).
#[allow(clippy::too_many_arguments)]
pub fn stop_problem<'a>(
    mission: &'a Mission,
    wind: &'a WindField,
    from: &Configuration,
    to: &Configuration,
    to_base: bool,
    yaw_start_s: f64,
    free: (f64, f64),
) -> (LegProblem<'a>, Stops) {
    let limits = &mission.limits;
    let rate = yaw_rate_radps(mission);
    let yaw = |a: f64, b: f64| {
        if rate > 0.0 {
            wrap_angle(b - a).abs() / rate
        } else {
            0.0
        }
    };
    let departure = |w: &Vector3<f64>| hover_heading(limits, w).unwrap_or(free.0);
    // The leg's wind (`LegProblem::wind_at`: the forecast times the leg's Venturi factor) at
    // its start: after the yaw, which depends on that wind's heading (one more pass when a
    // forecast step falls within the yaw).
    let leg_wind = |t: f64| wind.leg_wind(t, &from.position_m, &to.position_m);
    let mut start_s = yaw_start_s + yaw(from.heading_rad, departure(&leg_wind(yaw_start_s)));
    let w = leg_wind(start_s);
    start_s = yaw_start_s + yaw(from.heading_rad, departure(&w));
    let w = leg_wind(start_s);
    let leg_from = hover_config(limits, &w, from.position_m, free.0);
    let leg_to = hover_config(limits, &w, to.position_m, free.1);
    let problem = LegProblem {
        from: leg_from,
        to: leg_to,
        limits,
        wind,
        start_s,
        obstacles: &mission.obstacles,
    };
    let stops = Stops {
        departure_yaw_s: start_s - yaw_start_s,
        arrival_yaw_s: if to_base {
            0.0
        } else {
            yaw(leg_to.heading_rad, to.heading_rad)
        },
    };
    (problem, stops)
}

/// The fastest way between two stops by the fast generator (`time` gives a leg's duration).
/// Where the wind leaves the headings free, the vehicle leaves along the first segment of the
/// free-space path (`geometric::free_space`, the chord when it is clear) and arrives along its
/// last; when that has no trajectory, away from the start point's heading (the surface it
/// looks at) and along the target's, then along the chord, then the other departure headings
/// every 45 degrees. Returns the leg's problem, its yaws and its duration (yaws excluded).
#[allow(clippy::too_many_arguments)]
pub fn stop_leg<'a>(
    mission: &'a Mission,
    wind: &'a WindField,
    from: &Configuration,
    to: &Configuration,
    to_base: bool,
    yaw_start_s: f64,
    time: impl Fn(&LegProblem) -> Result<f64, GeometricError>,
) -> Result<(LegProblem<'a>, Stops, f64), GeometricError> {
    let attempt = |free: (f64, f64)| {
        let (problem, stops) = stop_problem(mission, wind, from, to, to_base, yaw_start_s, free);
        time(&problem).map(|t| (problem, stops, t))
    };
    let free = hover_heading(
        &mission.limits,
        &wind.leg_wind(yaw_start_s, &from.position_m, &to.position_m),
    )
    .is_none();
    if !free {
        return attempt((from.heading_rad, to.heading_rad));
    }
    let (out, into) = path_headings(mission, from, to);
    let first = attempt((out, into));
    let Err(e) = first else {
        return first;
    };
    if !e.another_leg_may_help() {
        return Err(e);
    }
    // Away from the surface the start point faces, toward the one the target faces (the
    // points' own headings); then the chord; then the other departures.
    let d = to.position_m - from.position_m;
    let chord = if d.xy().norm() > 1e-9 {
        d.y.atan2(d.x)
    } else {
        out
    };
    let others = [
        (from.heading_rad + std::f64::consts::PI, to.heading_rad),
        (chord, chord),
    ];
    if let Some(found) = others.into_iter().find_map(|free| attempt(free).ok()) {
        return Ok(found);
    }
    let total = |(_, s, t): &(LegProblem, Stops, f64)| s.departure_yaw_s + t + s.arrival_yaw_s;
    let mut best: Option<(LegProblem, Stops, f64)> = None;
    for k in [2, 6, 1, 7, 3, 5] {
        let heading = out + f64::from(k) * std::f64::consts::FRAC_PI_4;
        if let Ok(found) = attempt((heading, into)) {
            if best
                .as_ref()
                .is_none_or(|b| total(&found) < total(b) - 1e-9)
            {
                best = Some(found);
            }
        }
    }
    best.ok_or(e)
}

/// The headings of the first and last segments of the free-space path from `from` to `to`
/// (the obstacles grown by the clearance and 1 m), the chord's when there is none.
fn path_headings(mission: &Mission, from: &Configuration, to: &Configuration) -> (f64, f64) {
    let bearing = |a: &Vector3<f64>, b: &Vector3<f64>| {
        let d = b - a;
        (d.xy().norm() > 1e-9).then(|| d.y.atan2(d.x))
    };
    let (a, b) = (from.position_m, to.position_m);
    let chord = bearing(&a, &b).unwrap_or(from.heading_rad);
    let plane = mission.limits.vertical.is_none().then_some(a.z);
    let space = geometric::free_space::Space::new(
        &mission.obstacles,
        mission.obstacles.clearance_m + 1.0,
        plane,
    );
    match space.path(&a, &b) {
        Some(path) if path.len() > 2 => (
            bearing(&path[0], &path[1]).unwrap_or(chord),
            bearing(&path[path.len() - 2], &path[path.len() - 1]).unwrap_or(chord),
        ),
        _ => (chord, chord),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wind::WindField;

    fn viaduct() -> Mission {
        crate::check_source(include_str!("../../missions/viaduct-pier.mission"))
            .mission
            .expect("the example checks")
    }

    #[test]
    fn candidates_start_with_the_point_and_yaw_the_short_way() {
        let m = viaduct();
        let wind = WindField::new(&m.wind);
        let points = crate::plan::matrix::mission_nodes(&m);
        let problem = LegProblem {
            from: points[2].config, // P1-west, heading 0
            to: m.base.config,
            limits: &m.limits,
            wind: &wind,
            start_s: 0.0,
            obstacles: &m.obstacles,
        };
        let rate = yaw_rate_radps(&m);
        assert!((rate - 30f64.to_radians()).abs() < 1e-12);
        let c = candidates(&problem, rate);
        assert_eq!(c[0], Departure::as_written(&problem.from));
        // 12 steps of 30 deg, into the wind (west: the forecast blows east), toward the base.
        assert_eq!(c.len(), 14);
        // 180 deg is the longest yaw: 6 s at 30 deg/s.
        let longest = c.iter().map(|d| d.yaw_s).fold(0.0, f64::max);
        assert!((longest - 6.0).abs() < 1e-9, "{longest}");
        let into_wind = c[12];
        assert!((into_wind.heading_rad - std::f64::consts::PI).abs() < 1e-12);
    }

    #[test]
    fn the_pier_point_is_left_by_yawing_away_from_the_pier() {
        // P1-west faces the pier 1 m outside its clearance with the wind pushing toward it:
        // as written, no trajectory leaves it (the thesis's model cannot stop).
        let m = viaduct();
        let wind = WindField::new(&m.wind);
        let points = crate::plan::matrix::mission_nodes(&m);
        let rate = yaw_rate_radps(&m);
        for to in [0, 1, 3] {
            let problem = LegProblem {
                from: points[2].config,
                to: points[to].config,
                limits: &m.limits,
                wind: &wind,
                start_s: 0.0,
                obstacles: &m.obstacles,
            };
            assert!(departure(&problem, false, rate).is_err());
            let (d, t) = departure(&problem, true, rate).expect("a yaw frees it");
            assert!(d.yaw_s > 0.0 && t > 0.0);
            // The departure turns away from the pier (due east of the point) by at least one
            // candidate step.
            let off = wrap_angle(d.heading_rad).abs().to_degrees();
            assert!(off >= CANDIDATE_STEP_DEG - 1e-9, "{off}");
            let leg = LegProblem {
                from: d.config(&problem.from),
                start_s: d.yaw_s,
                ..problem
            };
            let trajectory = geometric::plan(&leg).expect("the chosen departure plans");
            crate::plan::trajectory::verify(
                &trajectory,
                &leg,
                &crate::plan::trajectory::Tolerance::default(),
            )
            .expect("valid");
        }
    }

    #[test]
    fn a_point_left_as_written_is_not_yawed() {
        let m = viaduct();
        let wind = WindField::new(&m.wind);
        let points = crate::plan::matrix::mission_nodes(&m);
        let problem = LegProblem {
            from: points[1].config, // P1-east: the wind carries it away from the pier
            to: points[3].config,
            limits: &m.limits,
            wind: &wind,
            start_s: 0.0,
            obstacles: &m.obstacles,
        };
        let (d, t) = departure(&problem, true, yaw_rate_radps(&m)).expect("leaves");
        assert_eq!(d, Departure::as_written(&problem.from));
        assert_eq!(Some(t), geometric::leg_time(&problem).ok());
    }

    #[test]
    fn a_stopped_vehicle_has_no_ground_speed_in_a_wind_it_can_fly_in() {
        let m = viaduct();
        for w in [
            nalgebra::Vector3::new(1.5, 0.0, 0.0),
            nalgebra::Vector3::new(-0.8, 2.1, 0.0),
        ] {
            let c = hover_config(&m.limits, &w, nalgebra::Vector3::zeros(), 1.0);
            let air =
                nalgebra::Vector3::new(c.heading_rad.cos(), c.heading_rad.sin(), 0.0) * c.speed_mps;
            // Into the wind at its speed: one rounding of atan2, cos and sin.
            assert!((air + w).norm() < 1e-12, "{:?}", air + w);
            assert!(m.limits.speed_mps.contains(c.speed_mps));
        }
        // Below V_min = 0.2 m/s: the slowest speed, the free heading.
        let c = hover_config(
            &m.limits,
            &nalgebra::Vector3::new(0.1, 0.0, 0.0),
            nalgebra::Vector3::zeros(),
            1.0,
        );
        assert!((c.speed_mps - 0.2).abs() < 1e-15 && (c.heading_rad - 1.0).abs() < 1e-15);
    }

    #[test]
    fn a_stop_leg_yaws_from_the_point_to_the_wind_and_back_to_the_next_point() {
        let m = viaduct();
        // The forecast blows east at 1.5 m/s from 10 s: stopped, the vehicle faces west.
        let wind = WindField::new(&m.wind);
        let Task::Inspect(points) = &m.task else {
            panic!("an inspection");
        };
        let (a, b) = (&points[0].config, &points[1].config);
        let (p, s) = stop_problem(&m, &wind, a, b, false, 20.0, (0.0, 0.0));
        let west = std::f64::consts::PI;
        assert!((p.from.heading_rad - west).abs() < 1e-12);
        assert!((p.to.heading_rad - west).abs() < 1e-12);
        let rate = yaw_rate_radps(&m);
        let yaw = |from: f64, to: f64| wrap_angle(to - from).abs() / rate;
        assert!((s.departure_yaw_s - yaw(a.heading_rad, west)).abs() < 1e-12);
        assert!((s.arrival_yaw_s - yaw(west, b.heading_rad)).abs() < 1e-12);
        assert!((p.start_s - 20.0 - s.departure_yaw_s).abs() < 1e-12);
        // Landing at the base: no yaw after the leg.
        let (_, s) = stop_problem(&m, &wind, a, &m.base.config, true, 20.0, (0.0, 0.0));
        assert!(s.arrival_yaw_s.abs() < 1e-15);
    }
}

//! Flying a compiled plan in closed loop (`missionc sim`): each tour from the base, leg after
//! leg, under the true wind (forecast, gusts, Venturi), with the supervision level of thesis
//! 3.3.3 re-planning on the way. `docs/simulation.md` describes the choices.
//!
//! - The vehicle's own model and law fly it ([`vehicle`]): point mass and kinematic RCLF,
//!   airship and its 9-state law, quadrotor and the saturation autopilot.
//! - A leg starts on the plan's trajectory, placed at the time the vehicle actually starts it.
//!   The law is told the forecast at the vehicle; the gusts are unknown to it and the planner.
//! - An update ([`supervisor`]) re-plans from the measured configuration to the leg's target
//!   with the wind measured at the vehicle held constant (3.3.3.1), with the fast generator
//!   (the on-board planner: a few milliseconds). A failed re-plan keeps the reference.
//! - A point is reached within the position tolerance. A vehicle that crosses the point's gate
//!   (the plane through it across its ground direction) near it but outside the tolerance has
//!   overshot it: the point is handed to the next one (3.3.3). The last point of a tour (the
//!   base, or the last waypoint) is never handed on, nor is an inspection point: the vehicle
//!   comes back to it (ours: an inspection point handed on is not inspected).
//! - Dwell is flown: a quadrotor hovers on the point; a point mass holds station into the
//!   wind when its airspeed range allows ([`station`]: its leg is re-planned to arrive so);
//!   otherwise the vehicle flies the plan's loiter (`plan::loiter`, a ground-fixed circle),
//!   a point mass's re-planned from its arrival in the measured wind, an airship's when it
//!   comes in on another heading ([`reentry`]). A vehicle that dwells flies the leg's
//!   reference to its end before the point counts as reached.
//! - A leg the plan starts with a yaw on the spot (`plan::hover`) is flown so when the vehicle
//!   is on its start point: it holds the point while it yaws ([`hover`]). After a point it
//!   did not reach (before its dwell), the yaw is skipped and the leg flown from where the
//!   vehicle is.

mod hover;
mod loiter_clock;
pub mod reference;
mod station;
pub mod supervisor;
pub mod vehicle;

use self::reference::{air_velocity, PathReference, PlanningWind};
use self::supervisor::{Supervisor, UpdateKind};
use self::vehicle::{Command, Measured, Vehicle};
use super::report::{PointOutcome, PointReport, Record, RecordSample, Replan, Report, TourReport};
use crate::control::autopilot::{AutopilotError, QuadrotorAutopilot};
use crate::control::rclf::{KinematicRclf, SynthesisError};
use crate::control::synthesis;
use crate::ir::{Configuration, ControlLaw, Mission, Obstacles, Task, VehicleKind};
use crate::model::airship::TrimError;
use crate::model::kinematic::{Kinematic, RateLimits};
use crate::model::quadrotor::Quadrotor;
use crate::model::WindSample;
use crate::plan::compile::{NodeRole, Plan, Tour};
use crate::plan::track::TrackReference;
use crate::plan::{geometric, loiter, LegProblem, Trajectory};
use crate::wind::WindField;
use nalgebra::Vector3;

/// A point not reached within three times its leg's planned time plus this is missed: room to
/// come back after a gust of a few minutes.
pub const GIVE_UP_AFTER_S: f64 = 300.0;

/// Time constant of the product law's wind estimate, s: a gust's rise (seconds to a minute)
/// passes, the turbulence of a control period does not.
pub const WIND_ESTIMATE_S: f64 = 1.0;

/// Interval of the record, s.
pub const RECORD_PERIOD_S: f64 = 0.5;

/// A quadrotor's inspection hover that strays farther than this many point tolerances (the
/// inspection accuracy) from the point has not inspected it.
pub const DWELL_DRIFT_TOLERANCES: f64 = 2.0;

/// A hovering vehicle within this many position tolerances of a point it acquires, off its
/// reference, flies to the point by its position hold (when the straight line is clear).
pub const APPROACH_TOLERANCES: f64 = 3.0;

/// A point counts as overshot when its gate is crossed within this many position tolerances.
pub const CAPTURE_TOLERANCES: f64 = 4.0;

/// Why a flight could not be flown.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum FlightError {
    #[error("the tracking law cannot be built: {0}")]
    #[diagnostic(
        code(sim::controller),
        help("the plan's operating points must be stabilisable (see `missionc plan`)")
    )]
    Controller(#[from] SynthesisError),
    #[error("the quadrotor autopilot cannot be built: {0}")]
    #[diagnostic(
        code(sim::autopilot),
        help("check the vehicle's thrust range: it must lift the mass with a reserve")
    )]
    Autopilot(#[from] AutopilotError),
    #[error("the airship cannot be trimmed at its start: {0}")]
    #[diagnostic(
        code(sim::trim),
        help("check the airship's limits and the base's speed")
    )]
    Trim(#[from] TrimError),
    #[error("the flight diverged (non-finite state) at t = {t_s:.2} s")]
    #[diagnostic(
        code(sim::diverged),
        help("the vehicle was driven outside its model's domain; please report this mission")
    )]
    Diverged { t_s: f64 },
}

/// A flown mission: the report and the record.
#[derive(Debug, Clone, PartialEq)]
pub struct Flight {
    pub report: Report,
    pub record: Record,
}

/// Flies `plan` (compiled from `mission`) in the true wind `truth` (the mission's own wind, or
/// one with other gusts for Monte Carlo runs).
pub fn fly(mission: &Mission, plan: &Plan, truth: &WindField) -> Result<Flight, FlightError> {
    let forecast = WindField::new(&mission.wind);
    let mut ctx = Context {
        mission,
        forecast: &forecast,
        truth,
        record: Record::default(),
        errors: Errors::default(),
        chatter: Chatter::new(&mission.limits),
        estimate: None,
        min_clearance_m: None,
        next_record_s: 0.0,
    };
    let law = kinematic_law(mission, plan)?;
    let (tours, track_s) = match &mission.task {
        Task::Track(track) => {
            let reference = TrackReference::new(track);
            let mut v = ctx.vehicle(&law, &track.initial, 0.0)?;
            fly_track(&mut ctx, &mut v, &reference)?;
            (Vec::new(), Some(reference.duration_s()))
        }
        _ => {
            let mut reports = Vec::with_capacity(plan.tours.len());
            let mut free_at_s = 0.0f64;
            for (k, tour) in plan.tours.iter().enumerate() {
                let planned_start = tour.legs.first().map_or(0.0, |l| l.start_s);
                let start = planned_start.max(free_at_s);
                let report = fly_tour(&mut ctx, &law, plan, k, tour, start)?;
                free_at_s = start + report.flown_s + mission.vehicle.turnaround_s;
                reports.push(report);
            }
            (reports, None)
        }
    };
    // Points are the mission's, not the plan's: a (saved) plan that leaves one out or visits
    // one twice does not make a flight succeed.
    let names: Vec<&str> = match &mission.task {
        Task::Inspect(points) | Task::Waypoints(points) => {
            points.iter().map(|p| p.name.as_str()).collect()
        }
        Task::Track(_) => Vec::new(),
    };
    let done = |name: &str| {
        tours
            .iter()
            .flat_map(|t| &t.points)
            .any(|p| p.name == name && p.counts())
    };
    let points_total = names.len();
    let points_inspected = names.iter().filter(|n| done(n)).count();
    let unvisited: Vec<String> = names
        .iter()
        .filter(|n| !tours.iter().flat_map(|t| &t.points).any(|p| p.name == **n))
        .map(|n| n.to_string())
        .collect();
    let collision = ctx.min_clearance_m.is_some_and(|c| c <= 0.0);
    let within_endurance = tours
        .iter()
        .all(|t| t.back_at_base && t.endurance_margin_s.is_none_or(|m| m >= 0.0));
    let report = Report {
        mission: mission.name.clone(),
        success: points_inspected == points_total && !collision && within_endurance,
        points_inspected,
        points_total,
        unvisited,
        max_position_error_m: ctx.errors.max_m,
        rms_position_error_m: ctx.errors.rms_m(),
        periodic_updates: tours.iter().map(|t| t.periodic_updates).sum(),
        anticipated_updates: tours.iter().map(|t| t.anticipated_updates).sum(),
        min_clearance_m: ctx.min_clearance_m,
        chatter_per_s: ctx.chatter.per_s(),
        collision,
        tours,
        track_s,
    };
    Ok(Flight {
        report,
        record: ctx.record,
    })
}

/// The kinematic law of the plan: the mission's weights at the plan's operating points (the
/// same Riccati solves as `missionc plan`, so the same P).
fn kinematic_law(mission: &Mission, plan: &Plan) -> Result<Option<KinematicRclf>, FlightError> {
    if let VehicleKind::Airship(_) = mission.vehicle.kind {
        return Ok(None);
    }
    let points: Vec<(f64, f64, f64)> = plan
        .controller
        .operating_points
        .iter()
        .map(|g| (g.path_angle_rad, g.heading_rad, g.speed_mps))
        .collect();
    let mut m = mission.clone();
    if m.control.operating_points.is_empty() {
        // Automatic points were chosen by the plan: use them as given.
        m.control.operating_points = points
            .iter()
            .map(|&(g, c, v)| crate::ir::OperatingPoint {
                path_angle_rad: g,
                heading_rad: c,
                speed_mps: v,
                span: mission.span,
            })
            .collect();
    }
    Ok(Some(synthesis::kinematic_law(&m, &points)?))
}

/// Sign changes of each commanded rate while flying a reference (not dwelling): the chatter
/// figure of the report. A change is counted when a rate goes from at least
/// [`CHATTER_FRACTION`] of its bound on one side to as much on the other (so a rate dithering
/// about zero is not counted; a rate flipping between its bounds is, every time).
#[derive(Debug, Default)]
struct Chatter {
    /// The swing a change must reach on each side, per rate (path angle, turn, speed).
    thresholds: [f64; 3],
    /// The side (+1, -1; 0 before the first) each rate was last on.
    side: [i8; 3],
    changes: [usize; 3],
    flying_s: f64,
    /// The last instant counted, s.
    last_s: Option<f64>,
}

/// Of a rate's bound: the swing a sign change must reach on each side.
pub const CHATTER_FRACTION: f64 = 0.1;

impl Chatter {
    /// For the rate bounds of `limits` (the path-angle rate's 0 when planar).
    fn new(limits: &crate::ir::Limits) -> Self {
        let bound = |r: &crate::ir::Interval| r.max.max(-r.min);
        let climb = limits.vertical.map_or(0.0, |v| bound(&v.climb_rate_radps));
        let bounds = [
            climb,
            bound(&limits.turn_rate_radps),
            bound(&limits.accel_mps2),
        ];
        Chatter {
            thresholds: bounds.map(|b| CHATTER_FRACTION * b),
            ..Chatter::default()
        }
    }

    fn add(&mut self, t_s: f64, control: &[f64; 3]) {
        // Control instants are one period apart; a gap (a dwell, a turnaround) is not flying.
        if let Some(dt) = self.last_s.map(|last| t_s - last).filter(|dt| *dt < 1.0) {
            self.flying_s += dt.max(0.0);
        }
        self.last_s = Some(t_s);
        for (k, (&u, &threshold)) in control.iter().zip(&self.thresholds).enumerate() {
            let side = if u >= threshold {
                1
            } else if u <= -threshold {
                -1
            } else {
                continue;
            };
            if self.side[k] != 0 && self.side[k] != side {
                self.changes[k] += 1;
            }
            self.side[k] = side;
        }
    }

    fn per_s(&self) -> [f64; 3] {
        self.changes.map(|n| {
            if self.flying_s > 0.0 {
                n as f64 / self.flying_s
            } else {
                0.0
            }
        })
    }
}

#[cfg(test)]
mod chatter_tests {
    use super::{Chatter, CHATTER_FRACTION};

    /// A rate flipping between its bounds every 0.1 s control period changes sign 10 times a
    /// second; one dithering within 10 % of its bound about zero, or holding a side, never.
    #[test]
    fn flips_between_bounds_count_and_dither_does_not() {
        let bounds = [1.0, 2.0, 3.0];
        let mut c = Chatter {
            thresholds: bounds.map(|b| CHATTER_FRACTION * b),
            ..Chatter::default()
        };
        for k in 0..=100 {
            let s = if k % 2 == 0 { 1.0 } else { -1.0 };
            c.add(0.1 * k as f64, &[s, 0.1 * s, 3.0]);
        }
        let per_s = c.per_s();
        // 100 flips over 10 s of flight.
        assert!((per_s[0] - 10.0).abs() < 1e-9, "{per_s:?}");
        assert_eq!((c.changes[1], c.changes[2]), (0, 0));
        // A gap of a dwell (10 s) is not flight time.
        c.add(20.0, &[1.0, 0.0, 3.0]);
        assert!((c.per_s()[0] - 10.0).abs() < 1e-9);
    }
}

#[cfg(test)]
mod reentry_tests {
    use super::{reentry, Configuration, LOITER_REENTRY_RAD};
    use crate::plan::loiter;
    use nalgebra::Vector3;

    /// A vehicle arriving on the loiter's entry flies the planned loiter, unless it re-plans at
    /// every arrival; one arriving the other way round gets a loiter entered along its own
    /// track (no obstacles: the circle tangent to the track), of the planned loiter's whole
    /// orbits.
    #[test]
    fn a_loiter_is_replanned_only_for_an_arrival_on_another_heading() {
        // The example's point mass with the limits of `plan::loiter`'s tests: 4 m/s, 30 deg/s
        // (the example's own, 1 m/s, cannot beat the wind below).
        let mut mission =
            crate::check_source(include_str!("../../../missions/example-3-1.mission"))
                .mission
                .expect("the example checks");
        mission.limits.speed_mps.max = 4.0;
        mission.limits.turn_rate_radps.min = -30f64.to_radians();
        mission.limits.turn_rate_radps.max = 30f64.to_radians();
        let point = Vector3::new(10.0, 20.0, 5.0);
        let w = Vector3::new(1.0, 0.5, 0.0);
        let at = |heading_rad: f64| Configuration {
            position_m: point,
            path_angle_rad: 0.0,
            heading_rad,
            speed_mps: 2.0,
        };
        let l = loiter::plan(&mission, &point, &at(0.0), w, 60.0).expect("it loiters");
        let planned = l.trajectory(&point);
        let entry = planned.samples[0].heading_rad;
        let near = at(entry + 0.9 * LOITER_REENTRY_RAD);
        assert!(reentry(&mission, &l, &planned, &point, &near, w, false).is_none());
        // At every arrival (a point mass): re-planned in the wind measured there.
        let measured = Vector3::new(0.2, -0.3, 0.0);
        let (_, wind) =
            reentry(&mission, &l, &planned, &point, &near, measured, true).expect("re-planned");
        assert_eq!(wind, measured);
        let reversed = at(entry + std::f64::consts::PI);
        let (again, wind) =
            reentry(&mission, &l, &planned, &point, &reversed, w, false).expect("re-planned");
        assert_eq!(wind, w);
        let first = again.samples[0];
        assert!((first.position_m - point).norm() < 1e-9);
        // Entered without a turn: the same air heading as the arrival (to the planner's
        // rounding of the tangent, 1e-9 rad).
        let turn = crate::control::rclf::wrap_angle(first.heading_rad - reversed.heading_rad);
        assert!(turn.abs() < 1e-6, "{turn}");
        // The planned loiter's time, in whole orbits of the new circle.
        assert!(again.duration_s() > 0.0);
    }
}

#[derive(Debug, Default)]
struct Errors {
    max_m: f64,
    sum_sq: f64,
    n: usize,
}

impl Errors {
    fn add(&mut self, e: f64) {
        self.max_m = self.max_m.max(e);
        self.sum_sq += e * e;
        self.n += 1;
    }
    fn rms_m(&self) -> f64 {
        if self.n == 0 {
            0.0
        } else {
            (self.sum_sq / self.n as f64).sqrt()
        }
    }
}

struct Context<'a> {
    mission: &'a Mission,
    forecast: &'a WindField,
    truth: &'a WindField,
    record: Record,
    errors: Errors,
    chatter: Chatter,
    /// The product law's wind estimate (`None` until the first control instant of a flight
    /// or tour, and always with the thesis's law).
    estimate: Option<Vector3<f64>>,
    min_clearance_m: Option<f64>,
    next_record_s: f64,
}

/// One control period's bookkeeping input.
struct Instant<'r> {
    t: f64,
    tour: usize,
    measured: Measured,
    reference: Option<&'r crate::control::rclf::Reference>,
    control: [f64; 3],
    dwelling: bool,
}

impl Context<'_> {
    fn vehicle(
        &self,
        law: &Option<KinematicRclf>,
        c: &Configuration,
        t: f64,
    ) -> Result<Vehicle, FlightError> {
        let m = self.mission;
        match (&m.vehicle.kind, law) {
            (VehicleKind::Airship(_), _) => {
                let law =
                    synthesis::airship_law(m, (c.path_angle_rad, c.heading_rad, c.speed_mps))?;
                let x = law.model.trim_state(
                    &c.position_m,
                    c.path_angle_rad,
                    c.heading_rad,
                    c.speed_mps,
                    &WindSample::calm(),
                )?;
                Ok(Vehicle::airship(law, x))
            }
            (VehicleKind::Quadrotor(q), Some(law)) => {
                let model = Quadrotor::from_ir(q);
                let autopilot = QuadrotorAutopilot::with_defaults(&model)?;
                let wind = self.forecast.forecast(t, &c.position_m);
                Ok(Vehicle::quadrotor(model, autopilot, law.clone(), c, wind))
            }
            (_, Some(law)) => Ok(Vehicle::point_mass(
                Kinematic {
                    limits: RateLimits::from_limits(&m.limits),
                },
                law.clone(),
                c,
            )),
            (_, None) => Err(FlightError::Controller(SynthesisError::NotAnAirship)),
        }
    }

    /// The wind the law is told at the control instant `t` at `p`, one period `dt` after the
    /// last: the thesis's law the forecast; the product's law an estimate of the wind at the
    /// vehicle, the measured one (ground velocity minus air velocity) through a first-order
    /// filter of time constant [`WIND_ESTIMATE_S`], from the forecast at the start.
    fn known(&mut self, t: f64, p: &Vector3<f64>, dt: f64) -> Vector3<f64> {
        if self.mission.control.law == ControlLaw::Thesis {
            return self.forecast.forecast(t, p);
        }
        let w = match self.estimate {
            None => self.forecast.forecast(t, p),
            Some(w) => w + (self.truth.truth(t, p) - w) * (dt / WIND_ESTIMATE_S).min(1.0),
        };
        self.estimate = Some(w);
        w
    }

    /// The wind `w` measured at `at` carried to `to` by the forecast's Venturi regions (their
    /// factors' ratio): what a vehicle expects at a point from what it measures on the way. A
    /// point mass approaching a point under a deck measured 1.11 m/s outside it, too little to
    /// hold station, and met 1.37 m/s there (seed 2480073): its leg had not been re-planned to
    /// arrive into the wind, and the hold began with a 110-degree turn that took it 4.8 m off.
    fn carried(&self, w: Vector3<f64>, at: &Vector3<f64>, to: &Vector3<f64>) -> Vector3<f64> {
        w * (self.forecast.venturi_factor(to) / self.forecast.venturi_factor(at))
    }

    fn measure(&self, v: &Vehicle, t: f64) -> Measured {
        let p = v.position();
        v.measure(self.truth.truth(t, &p), self.mission.limits.speed_mps.min)
    }

    /// Clearance, errors and the record at one control instant.
    fn observe(&mut self, i: Instant) -> Result<(), FlightError> {
        let p = i.measured.position_m;
        if !p.iter().all(|x| x.is_finite()) {
            return Err(FlightError::Diverged { t_s: i.t });
        }
        if let Some(d) = clearance(&self.mission.obstacles, &p) {
            self.min_clearance_m = Some(self.min_clearance_m.map_or(d, |m: f64| m.min(d)));
        }
        let (error_m, reference_m, reference) = match i.reference {
            Some(r) => {
                let rp = Vector3::new(r.state[0], r.state[1], r.state[2]);
                ((p - rp).norm(), rp, [r.state[3], r.state[4], r.state[5]])
            }
            None => (0.0, p, [0.0; 3]),
        };
        if i.reference.is_some() && !i.dwelling {
            self.errors.add(error_m);
            self.chatter.add(i.t, &i.control);
        }
        if i.t + 1e-9 >= self.next_record_s {
            self.next_record_s = i.t + RECORD_PERIOD_S;
            let c = i.measured.config;
            self.record.samples.push(RecordSample {
                t_s: i.t,
                tour: i.tour,
                position_m: p,
                reference_m,
                flown: [c.path_angle_rad, c.heading_rad, c.speed_mps],
                reference,
                control: i.control,
                error_m,
                dwelling: i.dwelling,
            });
        }
        Ok(())
    }
}

/// Whether the straight line from `a` to `b` keeps the obstacles' clearance (checked every
/// [`LINE_CHECK_M`]).
fn line_clear(obstacles: &Obstacles, a: &Vector3<f64>, b: &Vector3<f64>) -> bool {
    let n = ((b - a).norm() / LINE_CHECK_M).ceil().max(1.0) as usize;
    (0..=n).all(|k| keeps_clearance(obstacles, &(a + (b - a) * (k as f64 / n as f64))))
}

/// Whether `p` is at least the clearance away from every obstacle.
fn keeps_clearance(obstacles: &Obstacles, p: &Vector3<f64>) -> bool {
    clearance(obstacles, p).is_none_or(|d| d >= obstacles.clearance_m)
}

/// Whether a vehicle braking from its measured ground velocity at the limits' deceleration
/// stays clear of the obstacles: the straight line along that velocity over the stopping
/// distance `v^2 / (2 a)` keeps the clearance. A hold taken at speed brakes along the line it
/// flies (seed 2360046: a hold to a point 1.2 m away taken at 6.2 m/s ran into the abutment
/// behind the point).
fn stopping_clear(mission: &Mission, measured: &Measured) -> bool {
    let v = measured.ground_velocity_mps;
    let brake_mps2 = (-mission.limits.accel_mps2.min).max(mission.limits.accel_mps2.max);
    if v.norm() < 1e-9 || brake_mps2 <= 0.0 {
        return true;
    }
    let stop = measured.position_m + v * (v.norm() / (2.0 * brake_mps2));
    line_clear(&mission.obstacles, &measured.position_m, &stop)
}

/// How far from `point` a pass through it at `at_s` was over its dwell: the farthest recorded
/// sample of tour `tour` within half the dwell either side of `at_s`, m (the vehicle sees the
/// point for the dwell as it flies by).
fn pass_farthest(
    record: &Record,
    tour: usize,
    at_s: f64,
    dwell_s: f64,
    point: &Vector3<f64>,
) -> f64 {
    record
        .samples
        .iter()
        .filter(|s| s.tour == tour && (s.t_s - at_s).abs() <= 0.5 * dwell_s)
        .map(|s| (s.position_m - point).norm())
        .fold(0.0, f64::max)
}

/// Step of [`line_clear`]'s check, m.
const LINE_CHECK_M: f64 = 0.1;

fn clearance(obstacles: &Obstacles, p: &Vector3<f64>) -> Option<f64> {
    obstacles
        .items
        .iter()
        .map(|o| o.shape.distance(p))
        .reduce(f64::min)
}

fn fly_track(
    ctx: &mut Context,
    v: &mut Vehicle,
    reference: &TrackReference,
) -> Result<(), FlightError> {
    let dt = v.control_period_s();
    let end = reference.duration_s();
    let steps = (end / dt - 1e-9).ceil().max(0.0) as usize;
    for k in 0..=steps {
        let t = (k as f64 * dt).min(end);
        let r = reference.at(t);
        let measured = ctx.measure(v, t);
        let control = v.last_control();
        ctx.observe(Instant {
            t,
            tour: 0,
            measured,
            reference: Some(&r),
            control: [control[0], control[1], control[2]],
            dwelling: false,
        })?;
        if k < steps {
            let known = ctx.known(t, &measured.position_m, dt);
            let h = dt.min(end - t);
            v.step(t, h, &Command::Track(r), known, ctx.truth);
        }
    }
    Ok(())
}

/// The measured configuration made a valid start for the planner: speed and path angle within
/// the limits, level at the target's altitude on a planar mission.
fn planner_start(mission: &Mission, measured: &Configuration, to: &Configuration) -> Configuration {
    let l = &mission.limits;
    let mut c = *measured;
    c.speed_mps = c.speed_mps.clamp(l.speed_mps.min, l.speed_mps.max);
    match &l.vertical {
        Some(v) => {
            c.path_angle_rad = c
                .path_angle_rad
                .clamp(v.path_angle_rad.min, v.path_angle_rad.max)
        }
        None => {
            c.path_angle_rad = 0.0;
            c.position_m.z = to.position_m.z;
        }
    }
    c
}

/// The leg from the measured configuration `from` to `to` in the constant wind of `wind`.
fn leg_problem<'a>(
    mission: &'a Mission,
    from: &Configuration,
    to: &Configuration,
    wind: &'a WindField,
) -> LegProblem<'a> {
    LegProblem {
        from: planner_start(mission, from, to),
        to: *to,
        limits: &mission.limits,
        wind,
        start_s: 0.0,
        obstacles: &mission.obstacles,
    }
}

/// A re-plan from `from` to `to` with the wind `w` held constant (thesis 3.3.3.1).
fn replan(
    mission: &Mission,
    from: &Configuration,
    to: &Configuration,
    w: Vector3<f64>,
) -> Option<Trajectory> {
    geometric::plan(&leg_problem(mission, from, to, &WindField::constant(w))).ok()
}

/// `T_c`: the fast generator's time from `from` to `to` in the constant wind `w`.
fn remaining_s(
    mission: &Mission,
    from: &Configuration,
    to: &Configuration,
    w: Vector3<f64>,
) -> Option<f64> {
    geometric::leg_time(&leg_problem(mission, from, to, &WindField::constant(w))).ok()
}

/// The kinematic state of a measurement.
fn measured_state(m: &Measured) -> nalgebra::SVector<f64, 6> {
    let c = &m.config;
    let p = c.position_m;
    nalgebra::SVector::<f64, 6>::new(p.x, p.y, p.z, c.path_angle_rad, c.heading_rad, c.speed_mps)
}

/// A re-plan at an update of kind `kind` at `t`, from the configuration `from`, in the wind
/// `wind` it held constant.
struct Adopted<'c> {
    kind: UpdateKind,
    t: f64,
    from: &'c Configuration,
    wind: Vector3<f64>,
}

impl Adopted<'_> {
    /// Makes `trajectory` the reference: the supervisor's clock restarts on it, the virtual
    /// vehicle moves to its start, and the record keeps what the reference jumped by.
    fn adopt(
        &self,
        ctx: &mut Context,
        v: &mut Vehicle,
        supervisor: &mut Supervisor,
        reference: &mut PathReference,
        trajectory: Trajectory,
    ) {
        let t = self.t;
        let before = reference.at(t);
        supervisor.restart(t, trajectory.duration_s());
        *reference = PathReference {
            trajectory,
            origin_s: t,
            wind: PlanningWind::Constant(self.wind),
        };
        v.reset_virtual(self.from);
        let d = reference.at(t).state - before.state;
        ctx.record.replans.push(Replan {
            t_s: t,
            kind: self.kind,
            position_jump_m: d.fixed_rows::<3>(0).norm(),
            path_angle_jump_rad: d[3].abs(),
            heading_jump_rad: crate::control::rclf::wrap_angle(d[4]).abs(),
            speed_jump_mps: d[5].abs(),
        });
    }
}

/// A vehicle that arrives at a loiter's point heading farther than this from the loiter's
/// entry, rad, re-plans the loiter from its arrival ([`reentry`]).
pub const LOITER_REENTRY_RAD: f64 = std::f64::consts::FRAC_PI_4;

/// The loiter re-planned from the measured arrival `arrived` in the measured wind `w`
/// (`plan::loiter::plan`, the planner's own choice of circle: tangent to the track where the
/// clearance allows): its trajectory and wind. `None`: the planned one (`planned`, of `l`) is
/// flown. It is re-planned at `every_arrival` (a point mass), else when the vehicle arrives
/// heading more than [`LOITER_REENTRY_RAD`] from the planned loiter's entry (an airship).
///
/// The plan's loiter assumes an arrival on the point's configuration, in the forecast at the
/// mission's start. A vehicle that reached the point on another heading (after re-plans, a
/// loop) fell behind a reference that set off elsewhere at the loiter's airspeed, and cut
/// through the structure catching up (corpus seeds 2380085, 2400006: 10-25 m off the circle,
/// inside the deck and the tower). A point mass that came after the forecast's wind had
/// changed flew a loiter planned in 3.2 m/s in 0.9 m/s: its reference ran at 7 m/s over the
/// ground, the vehicle at 4.9 at most, never caught up, and cut into the abutment (2490028).
/// Re-planning every airship loiter on arrival was measured worse (43 of the 48 airship
/// surveys of seeds 2310000, 2420000 and 2460000 flew, against 48): their loiters are planned
/// for the point's speed, and a re-plan at the arrival's speed made tours longer than their
/// endurance.
fn reentry(
    mission: &Mission,
    l: &loiter::Loiter,
    planned: &crate::plan::Trajectory,
    point: &Vector3<f64>,
    arrived: &Configuration,
    w: Vector3<f64>,
    every_arrival: bool,
) -> Option<(crate::plan::Trajectory, Vector3<f64>)> {
    let entry = planned.samples.first()?.heading_rad;
    let off = crate::control::rclf::wrap_angle(arrived.heading_rad - entry).abs();
    if !every_arrival && off <= LOITER_REENTRY_RAD {
        return None;
    }
    let dwell_s = l.duration_s;
    let again = loiter::plan(mission, point, arrived, w, dwell_s)?;
    Some((again.trajectory(point), again.wind_mps))
}

/// One orbit of a ground-fixed circle entered along the track of a vehicle in configuration
/// `c` in the wind `w` (`plan::loiter::plan`: the circle tangent to the track that keeps the
/// clearance, else one through the vehicle's position that does), when every sample of it
/// keeps the obstacles' clearance: what a vehicle that cannot hover flies when no re-plan is
/// safe (issue 19: "loiters clear of obstacles"). `None` when no such circle keeps it, or the
/// vehicle cannot beat the wind.
fn clear_circle(
    mission: &Mission,
    c: &Configuration,
    w: Vector3<f64>,
) -> Option<crate::plan::Trajectory> {
    // A dwell of 0 s: one orbit (the loiter flies at least one).
    let l = loiter::plan(mission, &c.position_m, c, w, 0.0)?;
    let trajectory = l.trajectory(&c.position_m);
    let clear = trajectory
        .samples
        .iter()
        .all(|s| keeps_clearance(&mission.obstacles, &s.position_m));
    clear.then_some(trajectory)
}

/// Per-tour counters.
#[derive(Default)]
struct TourCount {
    periodic: usize,
    anticipated: usize,
    failed: usize,
    /// Stops of a hovering vehicle, or clear circles of another, left with no safe reference.
    stops: usize,
    max_error_m: f64,
}

fn fly_tour(
    ctx: &mut Context,
    law: &Option<KinematicRclf>,
    plan: &Plan,
    k: usize,
    tour: &Tour,
    start_s: f64,
) -> Result<TourReport, FlightError> {
    let mission = ctx.mission;
    let base = plan.nodes[tour.nodes[0]].config;
    let mut v = ctx.vehicle(law, &base, start_s)?;
    ctx.estimate = None;
    let dt = v.control_period_s();
    let tol = mission.supervision.position_tolerance_m;
    // The inspection accuracy, never looser than the re-planning criterion that hands over.
    let point_tol = mission.supervision.point_tolerance_m.min(tol);
    let mut t = start_s;
    let mut count = TourCount::default();
    let mut points = Vec::new();
    // The passes flown (`plan::loiter::Loiter::is_pass`): index in `points`, time, dwell, point.
    let mut passes_at: Vec<(usize, f64, f64, Vector3<f64>)> = Vec::new();
    let hovers = crate::plan::hover::hovers(mission);
    // Station keeping and loiters re-planned at every arrival are the point mass's ([`station`],
    // [`reentry`]).
    let point_mass = matches!(mission.vehicle.kind, VehicleKind::PointMass);
    let stops = plan.stops();
    let mut j = 0;
    // Whether the vehicle is on the leg's start point (the base at first).
    let mut on_point = true;
    while j < tour.legs.len() {
        let leg = &tour.legs[j];
        let target_node = &plan.nodes[leg.to];
        let target = target_node.config;
        let last = j + 1 == tour.legs.len();
        if hovers && on_point && leg.departure_yaw_s > 0.0 {
            let point = plan.nodes[leg.from].config;
            // Every leg has at least two samples (the planners; `emit::read_plan` checks it).
            let first = leg.trajectory.samples[0];
            hover::hold(
                ctx,
                &mut v,
                k,
                &mut t,
                point.position_m,
                (point.heading_rad, first.heading_rad),
                leg.departure_yaw_s,
            )?;
            let measured = ctx.measure(&v, t);
            v.reset_virtual(&Configuration {
                position_m: measured.position_m,
                path_angle_rad: first.path_angle_rad,
                heading_rad: first.heading_rad,
                speed_mps: first.speed_mps,
            });
        }
        let mut reference = PathReference {
            trajectory: leg.trajectory.clone(),
            origin_s: t,
            wind: PlanningWind::of_leg(ctx.forecast, leg.start_s, &leg.trajectory),
        };
        let mut supervisor =
            Supervisor::new(mission.supervision, t, reference.trajectory.duration_s());
        let deadline = t + 3.0 * leg.trajectory.duration_s() + GIVE_UP_AFTER_S;
        let ground_dir = if stops {
            // The leg ends stopped: the gate is across its final approach, from 1 s before.
            let samples = &leg.trajectory.samples;
            let end = leg.trajectory.duration_s();
            let last = samples[samples.len() - 1].position_m;
            let before = samples
                .iter()
                .rev()
                .find(|s| s.t_s <= end - 1.0)
                .unwrap_or(&samples[0])
                .position_m;
            let g = last - before;
            if g.norm() > 1e-6 {
                g.normalize()
            } else {
                air_velocity(0.0, target.heading_rad, 1.0)
            }
        } else {
            let g = air_velocity(target.path_angle_rad, target.heading_rad, target.speed_mps)
                + ctx.forecast.forecast(
                    leg.start_s + leg.trajectory.duration_s(),
                    &target.position_m,
                );
            if g.norm() > 1e-6 {
                g.normalize()
            } else {
                air_velocity(target.path_angle_rad, target.heading_rad, 1.0)
            }
        };
        let mut previous_gate: Option<f64> = None;
        let acquires = hovers && target_node.role == NodeRole::Inspect;
        // A vehicle that cannot hover and dwells at the point (station kept, or a loiter) flies
        // the leg's reference to its end before the point counts as reached, as a hovering
        // vehicle does: the dwell starts from the configuration the leg arrives in, not from
        // wherever the vehicle entered the tolerance (corpus seed 2480085 entered it 1.5 m
        // from a tower, still turning, 47 degrees from its arrival heading).
        // A pass (`plan::loiter::Loiter::is_pass`) is flown through: its leg to its end, as a
        // dwell's, and on into the next leg without a loiter.
        let passes = target_node.loiter.is_some_and(|l| l.is_pass());
        let dwells_flying = !hovers
            && target_node.role == NodeRole::Inspect
            && target_node.dwell_s > 0.0
            && !passes;
        let to_end = acquires || dwells_flying || passes;
        // A point mass that can hold station at the point arrives into the wind ([`station`]).
        let station_point = dwells_flying && point_mass;
        if station_point {
            let measured = ctx.measure(&v, t);
            let w = ctx.truth.truth(t, &measured.position_m);
            let at_point = ctx.carried(w, &measured.position_m, &target.position_m);
            let goal = station::goal(&mission.limits, &target.position_m, &at_point);
            if let Some(trajectory) = goal.and_then(|g| replan(mission, &measured.config, &g, w)) {
                let adopted = Adopted {
                    kind: UpdateKind::Periodic,
                    t,
                    from: &measured.config,
                    wind: w,
                };
                adopted.adopt(ctx, &mut v, &mut supervisor, &mut reference, trajectory);
            }
        }
        let outcome = loop {
            let measured = ctx.measure(&v, t);
            let offset = measured.position_m - target.position_m;
            let distance = offset.norm();
            let gate = offset.dot(&ground_dir);
            let r = reference.at(t);
            let rp = Vector3::new(r.state[0], r.state[1], r.state[2]);
            let off_reference = (measured.position_m - rp).norm() > tol;
            // A hovering vehicle at an inspection point flies its reference to the end (it
            // stops there) before it acquires the point: no jump from a moving reference to a
            // hold while it still approaches. So does a vehicle that dwells flying.
            if distance <= tol && (!to_end || t + 1e-9 >= reference.end_s()) {
                break (PointOutcome::Reached, distance);
            }
            // Near a point it acquires, off its reference or at its end, a hovering vehicle
            // flies to the point by its position hold (a straight line at the hold's approach
            // speed) when that line keeps the clearance, instead of a re-plan: from a slow
            // vehicle near the point the kinematic generator's fastest way is a loop out and
            // back at full speed.
            if acquires
                && distance <= APPROACH_TOLERANCES * tol
                && (t + 1e-9 >= reference.end_s() || off_reference)
                && line_clear(&mission.obstacles, &measured.position_m, &target.position_m)
                && stopping_clear(mission, &measured)
            {
                break (PointOutcome::Reached, distance);
            }
            // A vehicle that stops at the point is not flying through it: it comes back. So
            // does one that overshoots an inspection point (a waypoint is a fly-by).
            if !last
                && !stops
                && target_node.role != NodeRole::Inspect
                && previous_gate.is_some_and(|g| g < 0.0)
                && gate >= 0.0
                && distance <= CAPTURE_TOLERANCES * tol
            {
                break (PointOutcome::Overshot, distance);
            }
            if t > deadline {
                break (PointOutcome::Missed, distance);
            }
            previous_gate = Some(gate);
            // Supervision.
            let w = ctx.truth.truth(t, &measured.position_m);
            // The configuration the re-planner flies to: the point's, or for a vehicle that
            // stops there, stopped in the wind it plans with.
            let goal = if stops {
                let arrival = leg.trajectory.samples[leg.trajectory.samples.len() - 1];
                crate::plan::hover::hover_config(
                    &mission.limits,
                    &w,
                    target.position_m,
                    arrival.heading_rad,
                )
            } else if station_point {
                let at_point = ctx.carried(w, &measured.position_m, &target.position_m);
                station::goal(&mission.limits, &target.position_m, &at_point).unwrap_or(target)
            } else {
                target
            };
            // Within the tolerance of a point it acquires, the vehicle is on its final approach:
            // it flies the reference to its end without updates (the thesis counts it reached).
            let due = if to_end && distance <= tol {
                None
            } else {
                supervisor.due(t, (measured.position_m - rp).norm(), || {
                    remaining_s(mission, &measured.config, &goal, w)
                })
            };
            let r = if let Some(kind) = due {
                ctx.record.updates.push((t, kind));
                match kind {
                    UpdateKind::Periodic => count.periodic += 1,
                    _ => count.anticipated += 1,
                }
                let remaining = (reference.end_s() - t).max(0.0);
                let replanned = replan(mission, &measured.config, &goal, w).filter(|c| {
                    kind == UpdateKind::Spatial || supervisor::replaces(c.duration_s(), remaining)
                });
                // A vehicle that cannot hover, off its reference with no safe one from where it
                // flies, circles clear of the obstacles once, then plans again from there
                // ([`clear_circle`]): the reference it keeps otherwise passes the obstacles
                // closer than it can follow (corpus seed 2410008: 2 m off it, 2.6 m from the
                // tower, then inside it).
                let circled = replanned.is_none() && !hovers && kind == UpdateKind::Spatial;
                let candidate = replanned.or_else(|| {
                    circled
                        .then(|| clear_circle(mission, &measured.config, w))
                        .flatten()
                });
                if circled {
                    count.failed += 1;
                    count.stops += usize::from(candidate.is_some());
                }
                match candidate {
                    Some(trajectory) => {
                        let adopted = Adopted {
                            kind,
                            t,
                            from: &measured.config,
                            wind: w,
                        };
                        adopted.adopt(ctx, &mut v, &mut supervisor, &mut reference, trajectory);
                    }
                    None if hovers
                        && kind == UpdateKind::Spatial
                        && (stopping_clear(mission, &measured)
                            || w.norm() >= mission.limits.speed_mps.max) =>
                    {
                        // Off its reference with no safe one from where it flies: the
                        // quadrotor stops where it is, then plans from the hover (the one
                        // trajectory a hovering vehicle always has: none closer to the
                        // obstacles than it already is). Only where it can stop clear: one
                        // whose braking line enters the clearance keeps its reference, which
                        // the planner kept clear and which turns it away (below; corpus seed
                        // 2580086: a stop taken at 4.6 m/s, 4.7 m from a pier, braked into it;
                        // kept on its reference it passed 0.23 m from it). In a wind it cannot
                        // outfly (as fast as its top speed) it stops all the same: no reference
                        // can be flown there, the hold alone holds it (corpus seed 2630029,
                        // under a deck in a 7 m/s gust for a top speed of 5 m/s, kept its
                        // reference and was blown into the abutment).
                        count.failed += 1;
                        count.stops += 1;
                        hover::stop(ctx, &mut v, k, &mut t, measured.position_m)?;
                        let m = ctx.measure(&v, t);
                        let w = ctx.truth.truth(t, &m.position_m);
                        let from = crate::plan::hover::hover_config(
                            &mission.limits,
                            &w,
                            m.position_m,
                            v.yaw_rad(),
                        );
                        match replan(mission, &from, &goal, w) {
                            Some(trajectory) => {
                                let adopted = Adopted {
                                    kind,
                                    t,
                                    from: &from,
                                    wind: w,
                                };
                                adopted.adopt(
                                    ctx,
                                    &mut v,
                                    &mut supervisor,
                                    &mut reference,
                                    trajectory,
                                );
                            }
                            None => supervisor.restart(t, (reference.end_s() - t).max(0.0)),
                        }
                        continue;
                    }
                    None => {
                        // No safe re-plan (or none that replaces the reference): the reference
                        // is kept. A spatial update of a quadrotor that cannot stop clear
                        // (above) is a failed re-plan.
                        count.failed += usize::from(hovers && kind == UpdateKind::Spatial);
                        supervisor.restart(t, remaining)
                    }
                }
                reference.at(t)
            } else {
                r
            };
            let control = v.last_control();
            ctx.observe(Instant {
                t,
                tour: k,
                measured,
                reference: Some(&r),
                control: [control[0], control[1], control[2]],
                dwelling: false,
            })?;
            let e = (measured.position_m - Vector3::new(r.state[0], r.state[1], r.state[2])).norm();
            count.max_error_m = count.max_error_m.max(e);
            let known = ctx.known(t, &measured.position_m, dt);
            v.step(t, dt, &Command::Track(r), known, ctx.truth);
            t += dt;
        };
        on_point = outcome.0 == PointOutcome::Reached;
        points.push(PointReport {
            name: target_node.name.clone(),
            waypoint: target_node.role == NodeRole::Waypoint,
            outcome: outcome.0,
            at_s: t,
            distance_m: outcome.1,
            dwell_farthest_m: None,
            dwell_heading_error_rad: None,
        });
        // The yaw to the point's heading of a vehicle that stops there (`plan::hover`).
        if hovers && outcome.0 == PointOutcome::Reached && leg.arrival_yaw_s > 0.0 {
            let samples = &leg.trajectory.samples;
            let arrival = samples[samples.len() - 1].heading_rad;
            hover::hold(
                ctx,
                &mut v,
                k,
                &mut t,
                target.position_m,
                (arrival, target.heading_rad),
                leg.arrival_yaw_s,
            )?;
            let measured = ctx.measure(&v, t);
            v.reset_virtual(&measured.config);
        }
        // A hovering vehicle acquires an inspection point: it holds the point until it is at it
        // (within the inspection accuracy, facing the point's heading) and still.
        if acquires && outcome.0 == PointOutcome::Reached {
            let acquired = hover::acquire(
                ctx,
                &mut v,
                k,
                &mut t,
                target.position_m,
                target.heading_rad,
                point_tol,
            )?;
            let m = ctx.measure(&v, t);
            if let Some(p) = points.last_mut() {
                p.at_s = t;
                p.distance_m = (m.position_m - target.position_m).norm();
                if !acquired {
                    p.outcome = PointOutcome::Missed;
                    on_point = false;
                }
            }
            v.reset_virtual(&m.config);
        }
        // Dwell, when the point was reached (and, hovering, acquired).
        let reached = points
            .last()
            .is_some_and(|p| p.outcome == PointOutcome::Reached);
        if reached && passes {
            // Its dwell is the pass: measured once the tour is flown ([`pass_farthest`]).
            passes_at.push((points.len() - 1, t, target_node.dwell_s, target.position_m));
        }
        if reached && target_node.dwell_s > 0.0 && !passes {
            let until = t + target_node.dwell_s;
            let measured = ctx.measure(&v, t);
            let w = ctx.truth.truth(t, &measured.position_m);
            // A vehicle that cannot hover holds station into the wind where it can
            // ([`station`]), else flies the plan's loiter (`plan::loiter`); where the plan has
            // none (its airspeed cannot beat the forecast), it circles in the air mass.
            let at_point = ctx.carried(w, &measured.position_m, &target.position_m);
            let keeps_station = point_mass && station::holds(&mission.limits, &at_point);
            let circle = (!hovers && !keeps_station).then(|| match &target_node.loiter {
                Some(l) => {
                    let planned = l.trajectory(&target.position_m);
                    let again = reentry(
                        mission,
                        l,
                        &planned,
                        &target.position_m,
                        &measured.config,
                        w,
                        point_mass,
                    );
                    let (trajectory, wind_mps) = again.unwrap_or((planned, l.wind_mps));
                    PathReference {
                        trajectory,
                        origin_s: t,
                        wind: PlanningWind::Constant(wind_mps),
                    }
                }
                None => PathReference {
                    trajectory: loiter::in_air_mass(
                        mission,
                        &measured.config,
                        w,
                        target_node.dwell_s,
                    ),
                    origin_s: t,
                    wind: PlanningWind::Constant(w),
                },
            });
            let until = circle.as_ref().map_or(until, PathReference::end_s);
            v.reset_virtual(&measured.config);
            let mut farthest = 0.0f64;
            let mut heading_error = None;
            if hovers {
                let heading = (target.heading_rad, target.heading_rad);
                let held = hover::hold(
                    ctx,
                    &mut v,
                    k,
                    &mut t,
                    target.position_m,
                    heading,
                    target_node.dwell_s,
                )?;
                farthest = held.farthest_m;
                heading_error = Some(held.heading_error_rad);
            }
            if keeps_station {
                let point = target.position_m;
                farthest = station::hold(ctx, &mut v, k, &mut t, point, target_node.dwell_s, w)?;
            }
            // The loiter's own clock ([`loiter_clock`]): it starts with the dwell.
            let dwell_end = t + target_node.dwell_s;
            let mut clock = t;
            while let Some(circle) = circle.as_ref().filter(|_| clock < until - 1e-9) {
                let measured = ctx.measure(&v, t);
                farthest = farthest.max((measured.position_m - target.position_m).norm());
                let r = circle.at(clock);
                let control = v.last_control();
                ctx.observe(Instant {
                    t,
                    tour: k,
                    measured,
                    reference: Some(&r),
                    control: [control[0], control[1], control[2]],
                    dwelling: true,
                })?;
                let known = ctx.known(t, &measured.position_m, dt);
                let rate =
                    loiter_clock::rate(&r, &measured.position_m, until - clock, dwell_end - t);
                v.step(t, dt, &Command::Track(r), known, ctx.truth);
                t += dt;
                clock += rate * dt;
            }
            let measured = ctx.measure(&v, t);
            v.reset_virtual(&measured.config);
            if let Some(p) = points.last_mut() {
                p.dwell_farthest_m = Some(farthest);
                p.dwell_heading_error_rad = heading_error;
                // A hover that drifted off the point did not inspect it.
                if hovers && farthest > DWELL_DRIFT_TOLERANCES * point_tol {
                    p.outcome = PointOutcome::Missed;
                }
            }
        }
        if outcome.0 != PointOutcome::Reached && plan.nodes[leg.to].role == NodeRole::Base {
            // The base was not reached: the tour ends where the vehicle is.
            j = tour.legs.len();
        } else {
            j += 1;
        }
    }
    let flown_s = t - start_s;
    for (i, at_s, dwell_s, point) in passes_at {
        points[i].dwell_farthest_m = Some(pass_farthest(&ctx.record, k, at_s, dwell_s, &point));
    }
    // The base's return is not an inspection: its outcome says whether the tour came back.
    let mut back = true;
    let points: Vec<PointReport> = points
        .into_iter()
        .zip(tour.legs.iter())
        .filter_map(|(p, leg)| {
            if plan.nodes[leg.to].role == NodeRole::Base {
                back = p.outcome == PointOutcome::Reached;
                None
            } else {
                Some(p)
            }
        })
        .collect();
    let report = TourReport {
        planned_s: tour.flight_time_s,
        flown_s,
        endurance_margin_s: mission.vehicle.endurance_s.map(|e| e - flown_s),
        start_s,
        back_at_base: back,
        points,
        periodic_updates: count.periodic,
        anticipated_updates: count.anticipated,
        failed_updates: count.failed,
        safety_stops: count.stops,
        max_position_error_m: count.max_error_m,
    };
    Ok(report)
}

#[cfg(test)]
mod testdata_flights {
    use super::Flight;
    use crate::ir::Mission;
    use crate::wind::WindField;

    /// Checks, plans and flies a mission of `testdata/` in its own forecast.
    fn fly(source: &str) -> (Mission, Flight) {
        let mission = crate::check_source(source)
            .mission
            .expect("the mission checks");
        let plan = crate::plan::compile(&mission).expect("it plans");
        let flight = super::fly(&mission, &plan, &WindField::new(&mission.wind)).expect("it flies");
        (mission, flight)
    }

    /// The farthest the flight's recorded samples were from the altitude `z_m`, m.
    fn farthest_off(flight: &Flight, z_m: f64) -> f64 {
        flight
            .record
            .samples
            .iter()
            .map(|s| (s.position_m.z - z_m).abs())
            .fold(0.0, f64::max)
    }

    /// The least clearance of a flight that did not collide, m.
    fn clear_of_collision(report: &crate::sim::report::Report) -> f64 {
        assert!(!report.collision, "{report:?}");
        report.min_clearance_m.expect("an obstacle")
    }

    /// A planar mission's law does not correct the altitude, so its virtual vehicle keeps the
    /// plan's: before, it rose with the vertical wind the estimate measured, and was reset to the
    /// measured altitude at each re-plan (corpus seed 2480083 climbed away at 60 degrees, then
    /// flew 5 m above its points and missed them).
    #[test]
    fn a_planar_quadrotor_keeps_its_altitude_in_a_vertical_gust() {
        let (mission, flight) = fly(include_str!("testdata/planar-gust.mission"));
        assert!(mission.limits.vertical.is_none(), "a planar mission");
        let highest = farthest_off(&flight, 6.0);
        // The autopilot's altitude loop holds the 0.7 m/s updraft to 5 mm; a virtual vehicle
        // carried by the measured vertical wind took the quadrotor 1.5 m up.
        assert!(highest < 0.1, "{highest} m off the plan's altitude");
        assert!(flight.report.success);
    }

    /// A planar point mass holds its altitude in an updraft: its model has no path angle to
    /// correct it with (`vehicle`, the point mass's step).
    #[test]
    fn a_planar_point_mass_keeps_its_altitude_in_an_updraft() {
        let (mission, flight) = fly(include_str!("testdata/planar-updraft.mission"));
        assert!(mission.limits.vertical.is_none(), "a planar mission");
        let highest = farthest_off(&flight, 8.0);
        // Exactly level (the vertical wind is not applied, nothing else moves it vertically;
        // 1e-9 m for rounding). Carried by the 0.5 m/s updraft it rose 15 m and never came
        // back to its base.
        assert!(highest < 1e-9, "{highest} m off the plan's altitude");
        assert!(flight.report.success);
    }

    /// A quadrotor off its reference at speed by a pier, with no safe re-plan, stops only where
    /// its braking line keeps the clearance; otherwise it keeps its reference, which turns it
    /// away from the pier.
    #[test]
    fn a_quadrotor_that_cannot_stop_clear_keeps_its_reference() {
        let (_, flight) = fly(include_str!("testdata/stop-clear.mission"));
        let report = &flight.report;
        let clearance = clear_of_collision(report);
        // Kept on its reference it passes 0.23 m from pier P5 (inside the 2 m clearance: the
        // lag in that turn is 3.8 m, docs/simulation.md); stopped there it hit the pier (0 m).
        // 0.1 m is the line between the two.
        assert!(clearance > 0.1, "{clearance} m");
        assert!(report.tours[0].failed_updates > 0, "{report:?}");
        assert_eq!(report.points_inspected, report.points_total);
    }

    /// ... but in a wind as fast as its top speed it stops wherever it is: no reference can be
    /// flown there.
    #[test]
    fn a_quadrotor_in_a_wind_it_cannot_outfly_stops() {
        let (_, flight) = fly(include_str!("testdata/stop-in-gust.mission"));
        let report = &flight.report;
        let clearance = clear_of_collision(report);
        // Held by its stops it comes within 1.08 m of the abutment (inside the 3 m clearance:
        // the gust blows it there between stops); kept on its reference it was blown into it
        // (0 m). 0.5 m is between the two.
        assert!(clearance > 0.5, "{clearance} m");
        assert!(report.tours[0].safety_stops > 0, "{report:?}");
    }

    /// A point mass in a wind within its airspeed range holds station at its points by a pier
    /// (`station`): its loiters there would be circles of 22 m radius, through the pier.
    #[test]
    fn a_point_mass_holds_station_by_a_pier() {
        let (mission, flight) = fly(include_str!("testdata/station.mission"));
        let report = &flight.report;
        assert!(report.success, "{report:?}");
        let points = &report.tours[0].points;
        assert_eq!(points.len(), 2);
        for p in points {
            let farthest = p.dwell_farthest_m.expect("a dwell");
            // Held to 0.07-0.13 m in the steady wind; a loiter's farthest is its diameter.
            assert!(farthest < 0.5, "{}: {farthest} m", p.name);
        }
        let clearance = report.min_clearance_m.expect("an obstacle");
        assert!(clearance >= mission.obstacles.clearance_m, "{clearance} m");
    }
}

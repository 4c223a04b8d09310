//! The plan stage's entry point: a checked mission compiled into its reference plan (the
//! routed tours with their trajectories, or a track's reference) and its controller gains.
//!
//! - Track missions: the reference of `plan::track`, sampled every [`TRACK_SAMPLE_S`] and at
//!   every segment start; no tours.
//! - Waypoint missions: one tour, the base then the waypoints in order (no return), each leg the
//!   minimum-time trajectory of the mission's `planner { trajectory ... }` method (`optimal`:
//!   collocation warm-started from the fast leg; `fast`: the geometric generator), planned with
//!   the forecast wind of its start time; legs follow each other without pause.
//! - Inspection missions: routed tours (`plan::tours`: matrix, routing, refinement).
//! - Before any work: a mission whose travel-time matrices would exceed `matrix::MAX_LEGS` legs
//!   is refused (`plan::matrix_too_large`, `docs/performance.md`).
//!
//! Controller: the kinematic RCLF law for point-mass and quadrotor vehicles (the quadrotor's
//! autopilot is fed by it, `docs/control.md`), with the mission's operating points or points
//! chosen along every sample of the plan; the 9-state law for an airship.

use super::collocation::{self, CollocationError};
use super::geometric::{self, GeometricError};
use super::loiter::Loiter;
use super::matrix;
use super::track::TrackReference;
use super::{hover, suggest, LegProblem, Sample, Trajectory};
use crate::control::rclf::{kinematic_indices, kinematic_u_max, r_weights, SynthesisError};
use crate::control::synthesis;
use crate::ir::digest::MissionDigest;
use crate::ir::{self, Configuration, Mission, Task, TrajectoryMethod, VehicleKind};
use crate::wind::WindField;
use miette::{Diagnostic, SourceSpan};
use nalgebra::{DMatrix, Vector3};
use thiserror::Error;

/// Sampling period of a track's reference, s.
pub const TRACK_SAMPLE_S: f64 = 1.0;

/// The compiled plan.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    pub mission: String,
    /// The digest of the checked mission the plan was compiled from (`ir::digest`): a plan is
    /// read back only against that mission (`emit::read_plan`).
    pub mission_digest: MissionDigest,
    pub vehicle: ir::Vehicle,
    /// The base first, then the mission's points in their written order.
    pub nodes: Vec<PlanNode>,
    /// `travel_time_s[i][j]`: the fast generator's time from `nodes[i]` to `nodes[j]`; `None`
    /// where it found no trajectory (a forbidden arc).
    pub travel_time_s: Vec<Vec<Option<f64>>>,
    pub tours: Vec<Tour>,
    /// A track mission's reference.
    pub reference: Option<Trajectory>,
    pub controller: ControllerPlan,
    pub supervision: ir::Supervision,
}

impl Plan {
    /// The problem `leg` of this plan solves: from its start point with the heading of its
    /// first sample (the point's own, or the one a hovering vehicle yawed to, `plan::hover`)
    /// to its end point, in the mission's limits and obstacles and the forecast `wind` from
    /// the leg's start. What `plan::trajectory::verify` checks a leg against.
    ///
    /// A vehicle that stops at its points (`plan::hover::stops`) starts and ends the leg
    /// stopped in the forecast of the leg's start (`hover::hover_config`), with the first and
    /// last samples' headings where the wind leaves them free.
    pub fn leg_problem<'a>(
        &self,
        mission: &'a Mission,
        wind: &'a WindField,
        leg: &Leg,
    ) -> LegProblem<'a> {
        if hover::stops(mission) {
            let free =
                |s: Option<&Sample>, c: &Configuration| s.map_or(c.heading_rad, |s| s.heading_rad);
            let (a, b) = (&self.nodes[leg.from].config, &self.nodes[leg.to].config);
            let w = wind.leg_wind(leg.start_s, &a.position_m, &b.position_m);
            let samples = &leg.trajectory.samples;
            return LegProblem {
                from: hover::hover_config(
                    &mission.limits,
                    &w,
                    a.position_m,
                    free(samples.first(), a),
                ),
                to: hover::hover_config(&mission.limits, &w, b.position_m, free(samples.last(), b)),
                limits: &mission.limits,
                wind,
                start_s: leg.start_s,
                obstacles: &mission.obstacles,
            };
        }
        let point = self.nodes[leg.from].config;
        let heading_rad = leg
            .trajectory
            .samples
            .first()
            .map_or(point.heading_rad, |s| s.heading_rad);
        LegProblem {
            from: Configuration {
                heading_rad,
                ..point
            },
            to: self.nodes[leg.to].config,
            limits: &mission.limits,
            wind,
            start_s: leg.start_s,
            obstacles: &mission.obstacles,
        }
    }

    /// Whether the vehicle stops at the plan's nodes (`plan::hover::stops`).
    pub fn stops(&self) -> bool {
        let inspect = self.nodes.iter().any(|n| n.role == NodeRole::Inspect);
        hover::stops_for(&self.vehicle.kind, inspect)
    }

    pub fn total_flight_time_s(&self) -> f64 {
        // A fold from +0 (`sum` starts at -0.0, which a track mission's plan would print).
        self.tours.iter().fold(0.0, |s, t| s + t.flight_time_s)
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NodeRole {
    Base,
    Inspect,
    Waypoint,
}

#[derive(Debug, Clone, PartialEq)]
pub struct PlanNode {
    pub name: String,
    pub role: NodeRole,
    pub config: Configuration,
    pub dwell_s: f64,
    /// The loiter that flies the dwell of a vehicle that cannot hover (`plan::loiter`).
    pub loiter: Option<Loiter>,
    /// The time the plan gives a vehicle that stops at an inspection point to acquire it
    /// before its dwell (`plan::hover::acquire_allowance_s`), 0 elsewhere.
    pub acquire_s: f64,
}

impl PlanNode {
    /// The time the plan gives the node: its acquisition, then its loiter's whole orbits (none
    /// for a pass), else its dwell.
    pub fn on_point_s(&self) -> f64 {
        self.acquire_s + self.loiter.map_or(self.dwell_s, |l| l.duration_s)
    }

    /// Whether the dwell is flown as a pass through the point (`plan::loiter::for_node`).
    pub fn passes(&self) -> bool {
        self.loiter.is_some_and(|l| l.is_pass())
    }
}

/// One flight: node indices in visiting order, and the legs between them.
#[derive(Debug, Clone, PartialEq)]
pub struct Tour {
    pub nodes: Vec<usize>,
    pub legs: Vec<Leg>,
    /// Travel plus dwell, s.
    pub flight_time_s: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Leg {
    pub from: usize,
    pub to: usize,
    /// Mission time at which the leg's trajectory starts, s (after the departure yaw).
    pub start_s: f64,
    /// Time yawed on the spot at `from` before the trajectory starts, s: 0 unless a hovering
    /// vehicle turns to another departure heading (`plan::hover`); the trajectory's first
    /// sample has that heading.
    pub departure_yaw_s: f64,
    /// Time yawed on the spot at `to` after the trajectory, before the dwell, s: a vehicle that
    /// stops at its points (`plan::hover::stops`) turns from its arrival heading (the last
    /// sample's) to the point's; 0 otherwise.
    pub arrival_yaw_s: f64,
    pub method: TrajectoryMethod,
    pub trajectory: Trajectory,
}

impl Leg {
    /// Yaws and trajectory: the leg's share of its tour's flight time (the dwell apart), the
    /// travel-time matrix's entry for it.
    pub fn flight_s(&self) -> f64 {
        self.departure_yaw_s + self.trajectory.duration_s() + self.arrival_yaw_s
    }
}

/// The gains the vehicle flies with: `L = 1/2 e'Pe` per operating point.
#[derive(Debug, Clone, PartialEq)]
pub struct ControllerPlan {
    pub q: DMatrix<f64>,
    pub r: DMatrix<f64>,
    pub m: DMatrix<f64>,
    pub operating_points: Vec<OperatingGain>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct OperatingGain {
    pub path_angle_rad: f64,
    pub heading_rad: f64,
    pub speed_mps: f64,
    pub p: DMatrix<f64>,
}

/// Why a mission could not be compiled.
#[derive(Debug, Clone, PartialEq, Error, Diagnostic)]
pub enum PlanError {
    #[error("leg `{from}` -> `{to}`: {source}")]
    #[diagnostic(code(plan::leg))]
    Leg {
        from: String,
        to: String,
        #[source]
        #[diagnostic_source]
        source: LegFailure,
        /// A change that makes the leg plan, found by trying it (`plan::suggest::leg`).
        #[help]
        help: Option<String>,
    },
    #[error("controller synthesis: {0}")]
    #[diagnostic(
        code(plan::controller),
        help("the Riccati equation needs a stabilisable linearisation at every operating point; check the control block and the limits")
    )]
    Controller(#[from] SynthesisError),
    #[error(transparent)]
    #[diagnostic(transparent)]
    Route(#[from] crate::route::RouteError),
    #[error(transparent)]
    #[diagnostic(transparent)]
    Isolated(Box<Isolated>),
    #[error(
        "no tour can serve `{point}`: flying out and back with its dwell takes {round_trip_s:.1} s in the forecast wind, more than the budget of {budget_s:.1} s (the endurance less the reserve)"
    )]
    #[diagnostic(code(plan::unservable_point))]
    Unservable {
        point: String,
        round_trip_s: f64,
        budget_s: f64,
        /// The endurance (whole minutes, the reserve kept) at which a tour serves the point.
        endurance_s: f64,
        #[help]
        help: String,
    },
    #[error(
        "no set of tours serves every point within the budget of {budget_s:.1} s (the endurance less the reserve), though each fits a tour of its own: points are reached only through the same others (with the endurance of the help, the longest tour, {tour:?}, takes {flight_time_s:.1} s)"
    )]
    #[diagnostic(code(plan::endurance_too_short))]
    EnduranceShort {
        /// The base, the points, the base: the tour that needs the suggested endurance.
        tour: Vec<String>,
        flight_time_s: f64,
        budget_s: f64,
        /// The least endurance (whole minutes, the reserve kept) at which the points route.
        endurance_s: f64,
        #[help]
        help: String,
    },
    #[error("the router kept the leg `{from}` -> `{to}`, which no trajectory connects")]
    #[diagnostic(
        code(plan::blocked_leg),
        help("some points cannot be left or reached in the forecast wind without entering an obstacle's clearance; move or re-orient them")
    )]
    Blocked { from: String, to: String },
    #[error(
        "the tour {tour:?} takes {flight_time_s:.1} s with its refined trajectories, more than its budget of {budget_s:.1} s (the endurance less the reserve), after {} routing rounds",
        super::tours::MAX_ROUNDS
    )]
    #[diagnostic(code(plan::endurance_broken))]
    EnduranceBroken {
        tour: Vec<String>,
        flight_time_s: f64,
        /// The tour budget: the endurance less the reserve.
        budget_s: f64,
        /// The endurance (whole minutes, the reserve kept) that takes this tour.
        endurance_s: f64,
        #[help]
        help: String,
    },
    #[error(
        "the travel-time matrix is too large: {} nodes (the base and {} points){} make {} legs to search, each a call of the fast generator (at about {} ms of CPU a leg among obstacles, {} of work), and the matrices, their routing and the plan grow as the square of the points: the planner's limits are {} legs and {} points",
        thousands(*nodes),
        thousands(nodes - 1),
        if *matrices > 1 { format!(" in {matrices} forecast segments (a matrix each)") } else { String::new() },
        thousands(*legs),
        matrix::LEG_CPU_S * 1e3,
        duration(*legs as f64 * matrix::LEG_CPU_S),
        thousands(*limit),
        thousands(matrix::MAX_POINTS)
    )]
    #[diagnostic(code(plan::matrix_too_large))]
    MatrixTooLarge {
        /// The base and the points.
        nodes: usize,
        /// Matrices (one per forecast segment of an inspection mission).
        matrices: usize,
        /// Legs searched over every matrix, at most (`plan::matrix::searched_legs`).
        legs: usize,
        /// `plan::matrix::MAX_LEGS`.
        limit: usize,
        /// The most points within the limit, with this forecast.
        max_points: usize,
        /// The first point beyond `max_points`.
        #[label("point {} of {}: the limit is passed here", thousands(max_points + 1), thousands(nodes - 1))]
        span: Option<SourceSpan>,
        #[help]
        help: String,
    },
}

impl PlanError {
    /// The endurance (s) this refusal's help suggests, when its fix is more endurance.
    pub fn suggested_endurance_s(&self) -> Option<f64> {
        match self {
            PlanError::Unservable { endurance_s, .. }
            | PlanError::EnduranceShort { endurance_s, .. }
            | PlanError::EnduranceBroken { endurance_s, .. } => Some(*endurance_s),
            _ => None,
        }
    }
}

/// A point no trajectory leaves or reaches (`plan::isolated_point`), with every other such
/// point and the changes that free them.
#[derive(Debug, Clone, PartialEq, Error, Diagnostic)]
#[error(
    "no trajectory {direction} `{point}`{}{}{}",
    from_s.map(|t| format!(" in the forecast from {t} s")).unwrap_or_default(),
    reason.as_ref().map(|r| format!(": {r}")).unwrap_or_default(),
    if others.is_empty() {
        String::new()
    } else {
        format!(
            " (none {} {} either)",
            if others.len() == 1 { "leaves or reaches" } else { "leave or reach" },
            others.iter().map(|o| format!("`{o}`")).collect::<Vec<_>>().join(", ")
        )
    }
)]
#[diagnostic(code(plan::isolated_point))]
pub struct Isolated {
    pub point: String,
    pub direction: &'static str,
    /// When only the forecast segment from this time isolates it (a leg planned then failed).
    pub from_s: Option<f64>,
    pub reason: Option<GeometricError>,
    /// The other points no trajectory leaves or reaches.
    pub others: Vec<String>,
    /// Changes that give every isolated point a way out and in, found by trying them
    /// (`plan::suggest`); empty when none was found.
    pub fixes: Vec<suggest::Fix>,
    #[help]
    pub help: String,
}

/// Why one leg has no trajectory: the planner's own diagnostic.
#[derive(Debug, Clone, PartialEq, Error, Diagnostic)]
pub enum LegFailure {
    #[error(transparent)]
    #[diagnostic(transparent)]
    Fast(GeometricError),
    #[error(transparent)]
    #[diagnostic(transparent)]
    Optimal(Box<CollocationError>),
}

/// Where [`compile_with_progress`] is: a stage, and how much of it is done.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Progress {
    pub stage: Stage,
    pub done: usize,
    pub total: usize,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// The travel-time matrix (0 of 1, then 1 of 1).
    Matrix,
    /// Routing round `done + 1` of at most `total`.
    Routing,
    /// Legs planned in the current routing round (or the waypoint mission's legs).
    Legs,
}

/// Compiles a checked mission (the plan stage's entry point).
pub fn compile(mission: &Mission) -> Result<Plan, PlanError> {
    compile_with_progress(mission, &|_| {})
}

/// [`compile`], telling `progress` how far it is (for a progress bar: the library itself
/// never prints). Called from the compiling thread only.
pub fn compile_with_progress(
    mission: &Mission,
    progress: &dyn Fn(Progress),
) -> Result<Plan, PlanError> {
    let wind = WindField::new(&mission.wind);
    within_matrix_limit(mission, &wind, matrix::MAX_LEGS)?;
    let base = PlanNode {
        name: mission.base.name.clone(),
        role: NodeRole::Base,
        config: mission.base.config,
        dwell_s: mission.base.dwell_s,
        loiter: None,
        acquire_s: 0.0,
    };
    let mut nodes = vec![base];
    let mut matrix_seconds = None;
    let (tours, reference) = match &mission.task {
        Task::Track(track) => (Vec::new(), Some(track_reference(track))),
        Task::Waypoints(points) => {
            nodes.extend(points.iter().map(|p| node(p, NodeRole::Waypoint)));
            (vec![waypoint_tour(mission, &nodes, &wind, progress)?], None)
        }
        Task::Inspect(points) => {
            nodes.extend(super::tours::inspection_nodes(mission, points));
            super::loiter::attach(mission, &mut nodes);
            let (tours, times) = super::tours::inspection_tours(mission, &nodes, &wind, progress)?;
            matrix_seconds = Some(times.seconds);
            (tours, None)
        }
    };
    let travel_time_s = match matrix_seconds {
        Some(m) => m,
        None if nodes.len() > 1 => {
            matrix::travel_times(mission, &matrix::mission_nodes(mission), &wind, 0.0).seconds
        }
        None => vec![vec![Some(0.0)]],
    };
    let samples: Vec<(f64, f64, f64)> = reference
        .iter()
        .chain(
            tours
                .iter()
                .flat_map(|t| t.legs.iter().map(|l| &l.trajectory)),
        )
        .flat_map(|t| t.samples.iter())
        .map(|s| (s.path_angle_rad, s.heading_rad, s.speed_mps))
        .collect();
    let controller = controller(mission, &samples)?;
    Ok(Plan {
        mission: mission.name.clone(),
        mission_digest: MissionDigest::of(mission),
        vehicle: mission.vehicle.clone(),
        nodes,
        travel_time_s,
        tours,
        reference,
        controller,
        supervision: mission.supervision,
    })
}

/// Refuses, before any work, a mission whose travel-time matrices exceed `max_legs` entries
/// (`plan::matrix_too_large`), pointing at the first point beyond the limit.
fn within_matrix_limit(
    mission: &Mission,
    wind: &WindField,
    max_legs: usize,
) -> Result<(), PlanError> {
    let size = matrix::size(mission, wind);
    if size.within(max_legs) {
        return Ok(());
    }
    let max_points = size.max_points(max_legs);
    let span = match &mission.task {
        Task::Inspect(points) | Task::Waypoints(points) => points.get(max_points),
        Task::Track(_) => None,
    }
    .map(|p| p.span.into());
    let steady = matrix::Size {
        matrices: 1,
        ..size
    };
    let steps = if size.matrices > 1 && steady.max_points(max_legs) > max_points {
        format!(
            "; a steady forecast (one matrix) allows {}",
            thousands(steady.max_points(max_legs))
        )
    } else {
        String::new()
    };
    Err(PlanError::MatrixTooLarge {
        nodes: size.nodes,
        matrices: size.matrices,
        legs: size.legs,
        limit: max_legs,
        max_points,
        span,
        help: format!(
            "split the mission into missions of at most {} points each (by structure, span or area, each with its base), or inspect fewer points{steps}",
            thousands(max_points)
        ),
    })
}

/// A CPU time in words: hours from two hours up, else minutes, else seconds.
fn duration(seconds: f64) -> String {
    if seconds >= 7_200.0 {
        format!("some {:.0} hours", seconds / 3_600.0)
    } else if seconds >= 120.0 {
        format!("some {:.0} minutes", seconds / 60.0)
    } else {
        format!("some {seconds:.0} s")
    }
}

/// `n` with a comma every three digits: `25,005,000`.
fn thousands(n: usize) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (k, c) in digits.chars().enumerate() {
        if k > 0 && (digits.len() - k) % 3 == 0 {
            out.push(',');
        }
        out.push(c);
    }
    out
}

fn node(n: &ir::Node, role: NodeRole) -> PlanNode {
    PlanNode {
        name: n.name.clone(),
        role,
        config: n.config,
        dwell_s: n.dwell_s,
        loiter: None,
        acquire_s: 0.0,
    }
}

/// The track's reference sampled every [`TRACK_SAMPLE_S`] and at each segment start (also
/// what a read plan's reference is held to, `emit::read_plan`).
pub fn track_reference(track: &ir::Track) -> Trajectory {
    let reference = TrackReference::new(track);
    let end = reference.duration_s();
    let mut times: Vec<f64> = (0..)
        .map(|k| k as f64 * TRACK_SAMPLE_S)
        .take_while(|t| *t < end)
        .chain(reference.segment_starts_s())
        .chain(std::iter::once(end))
        .collect();
    times.sort_by(f64::total_cmp);
    times.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    let samples = times
        .into_iter()
        .map(|t| {
            let r = reference.at(t);
            let s = r.state;
            Sample {
                t_s: t,
                position_m: Vector3::new(s[0], s[1], s[2]),
                path_angle_rad: s[3],
                heading_rad: s[4],
                speed_mps: s[5],
                control: Vector3::new(r.rates[0], r.rates[1], r.rates[2]),
            }
        })
        .collect();
    Trajectory { samples }
}

/// The base then every waypoint in order, leg after leg.
fn waypoint_tour(
    mission: &Mission,
    nodes: &[PlanNode],
    wind: &WindField,
    progress: &dyn Fn(Progress),
) -> Result<Tour, PlanError> {
    let order: Vec<usize> = (0..nodes.len()).collect();
    let total = order.len().saturating_sub(1);
    // The start of the leg being planned, for the help of a failure.
    let clock = std::cell::Cell::new((0, 0.0));
    fly_tour_with(
        nodes,
        &order,
        0.0,
        |from, to, start_s| {
            clock.set((from, start_s));
            plan_leg(
                mission,
                nodes,
                wind,
                from,
                to,
                start_s,
                OnCollocationFailure::Fail,
            )
        },
        &|done| {
            progress(Progress {
                stage: Stage::Legs,
                done,
                total,
            })
        },
    )
    .map_err(|e| match e {
        PlanError::Leg {
            from,
            to,
            source,
            help: None,
        } => {
            let (k, start_s) = clock.get();
            PlanError::Leg {
                help: suggest::leg(mission, nodes, wind, k, start_s),
                from,
                to,
                source,
            }
        }
        other => other,
    })
}

/// What a tour does with a leg collocation cannot solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum OnCollocationFailure {
    /// Waypoint missions (the one flight asked for): collocation from the fast leg when there
    /// is one, its fast trajectory kept when collocation fails; from the straight line when
    /// the fast generator has none. The leg's error is the plan's only when neither method
    /// finds a leg (then the fast generator's, the one that says why).
    Fail,
    /// The leg keeps its fast trajectory, labelled `fast` (inspection tours, `plan::tours`);
    /// the fast leg is then required.
    KeepFast,
}

/// The legs through `order` (node indices), the first starting at mission time `start_s`,
/// each after the previous one arrived plus its yaws and dwell, given by `leg(from, to,
/// start_s)` (planned there, or solved beforehand). `leg_done` is told the number of legs
/// planned after each one (progress).
pub(crate) fn fly_tour_with(
    nodes: &[PlanNode],
    order: &[usize],
    start_s: f64,
    mut leg: impl FnMut(usize, usize, f64) -> Result<PlannedLeg, PlanError>,
    leg_done: &dyn Fn(usize),
) -> Result<Tour, PlanError> {
    let mut legs = Vec::with_capacity(order.len().saturating_sub(1));
    let mut clock_s = start_s;
    for w in order.windows(2) {
        let (from, to) = (w[0], w[1]);
        let planned = leg(from, to, clock_s)?;
        let start_s = clock_s + planned.departure_yaw_s;
        clock_s = start_s
            + planned.trajectory.duration_s()
            + planned.arrival_yaw_s
            + nodes[to].on_point_s();
        legs.push(Leg {
            from,
            to,
            start_s,
            departure_yaw_s: planned.departure_yaw_s,
            arrival_yaw_s: planned.arrival_yaw_s,
            method: planned.method,
            trajectory: planned.trajectory,
        });
        leg_done(legs.len());
    }
    Ok(Tour {
        nodes: order.to_vec(),
        legs,
        flight_time_s: clock_s - start_s,
    })
}

/// A leg as planned: its method, its trajectory and the yaws on the spot before and after it.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PlannedLeg {
    pub method: TrajectoryMethod,
    pub trajectory: Trajectory,
    pub departure_yaw_s: f64,
    pub arrival_yaw_s: f64,
}

/// One leg from `nodes[from]`, whose departure yaw starts at mission time `start_s`, to
/// `nodes[to]`, by the mission's method (a pure function of its arguments). The departure
/// heading is the point's own unless a hovering vehicle must yaw first (`plan::hover`); the
/// trajectory is planned with the forecast of its own start (after the yaw).
pub(crate) fn plan_leg(
    mission: &Mission,
    nodes: &[PlanNode],
    wind: &WindField,
    from: usize,
    to: usize,
    start_s: f64,
    on_failure: OnCollocationFailure,
) -> Result<PlannedLeg, PlanError> {
    let mut problem = LegProblem {
        from: nodes[from].config,
        to: nodes[to].config,
        limits: &mission.limits,
        wind,
        start_s,
        obstacles: &mission.obstacles,
    };
    let leg_error = |source| PlanError::Leg {
        from: nodes[from].name.clone(),
        to: nodes[to].name.clone(),
        source,
        help: None,
    };
    let node = &nodes[from];
    if hover::stops(mission) {
        let to_base = nodes[to].role == NodeRole::Base;
        let chosen = hover::stop_leg(
            mission,
            wind,
            &node.config,
            &nodes[to].config,
            to_base,
            start_s,
            geometric::leg_time,
        );
        let (problem, stops, fast) = match chosen {
            Ok((problem, stops, _)) => (problem, stops, geometric::plan(&problem)),
            Err(e) => {
                let (problem, stops) = hover::stop_problem(
                    mission,
                    wind,
                    &node.config,
                    &nodes[to].config,
                    to_base,
                    start_s,
                    (node.config.heading_rad, nodes[to].config.heading_rad),
                );
                (problem, stops, Err(e))
            }
        };
        let (method, trajectory) = leg_by_method(mission, &problem, fast, on_failure, leg_error)?;
        return Ok(PlannedLeg {
            method,
            trajectory,
            departure_yaw_s: stops.departure_yaw_s,
            arrival_yaw_s: stops.arrival_yaw_s,
        });
    }
    let mut fast = geometric::plan(&problem);
    let mut departure_yaw_s = 0.0;
    let yaw_may_help = fast
        .as_ref()
        .is_err_and(GeometricError::another_leg_may_help);
    if yaw_may_help && hover::may_yaw(mission, node.role == NodeRole::Base, node.dwell_s) {
        if let Some((d, _)) = hover::yawed(&problem, hover::yaw_rate_radps(mission)) {
            problem.from = d.config(&node.config);
            problem.start_s += d.yaw_s;
            departure_yaw_s = d.yaw_s;
            fast = geometric::plan(&problem);
        }
    }
    let (method, trajectory) = leg_by_method(mission, &problem, fast, on_failure, leg_error)?;
    Ok(PlannedLeg {
        method,
        trajectory,
        departure_yaw_s,
        arrival_yaw_s: 0.0,
    })
}

/// The leg of `problem` by the mission's method (see [`OnCollocationFailure`]), given its fast
/// trajectory.
fn leg_by_method(
    mission: &Mission,
    problem: &LegProblem,
    fast: Result<Trajectory, GeometricError>,
    on_failure: OnCollocationFailure,
    leg_error: impl Fn(LegFailure) -> PlanError,
) -> Result<(TrajectoryMethod, Trajectory), PlanError> {
    Ok(match (mission.planner.trajectory, on_failure) {
        (TrajectoryMethod::Fast, _) => (
            TrajectoryMethod::Fast,
            fast.map_err(|e| leg_error(LegFailure::Fast(e)))?,
        ),
        // Warm-started from the fast leg when there is one, kept when collocation fails;
        // collocation from its own straight-line guess otherwise.
        (TrajectoryMethod::Optimal, OnCollocationFailure::Fail) => match fast {
            Ok(fast) => match optimal_leg(problem, mission, Some(&fast)) {
                Ok(t) => (TrajectoryMethod::Optimal, t),
                Err(_) => (TrajectoryMethod::Fast, fast),
            },
            Err(e) => (
                TrajectoryMethod::Optimal,
                optimal_leg(problem, mission, None).map_err(|_| leg_error(LegFailure::Fast(e)))?,
            ),
        },
        (TrajectoryMethod::Optimal, OnCollocationFailure::KeepFast) => {
            let fast = fast.map_err(|e| leg_error(LegFailure::Fast(e)))?;
            match optimal_leg(problem, mission, Some(&fast)) {
                Ok(t) => (TrajectoryMethod::Optimal, t),
                Err(_) => (TrajectoryMethod::Fast, fast),
            }
        }
    })
}

/// Most doublings of the collocation grid when a leg's re-integration misses its tolerance.
pub const MAX_REFINEMENTS: u32 = 2;

/// The optimal leg: collocation on the mission's `intervals`, warm-started from `guess`; when
/// the RK4 re-integration misses its tolerance (the grid is too coarse for a long leg: the
/// trapezoidal error grows as h^2), the grid is doubled, warm-started from the coarser
/// solution, at most [`MAX_REFINEMENTS`] times (`collocation::solve_refined`). Any other
/// failure, or a miss on the finest grid, is the leg's error.
fn optimal_leg(
    problem: &LegProblem,
    mission: &Mission,
    guess: Option<&Trajectory>,
) -> Result<Trajectory, CollocationError> {
    let options = collocation::Options::for_mission(mission);
    collocation::solve_refined(problem, &options, guess, MAX_REFINEMENTS).map(|s| s.trajectory)
}

/// The controller gains (module doc).
fn controller(mission: &Mission, samples: &[(f64, f64, f64)]) -> Result<ControllerPlan, PlanError> {
    let c = &mission.control;
    let diag = |d: &[f64]| DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(d));
    match &mission.vehicle.kind {
        VehicleKind::Airship(ir) => {
            let fallback = samples.first().copied().unwrap_or((0.0, 0.0, 1.0));
            let law = synthesis::airship_law(mission, fallback)?;
            let (gamma, chi, v) = synthesis::airship_operating_point(mission, fallback.1);
            Ok(ControllerPlan {
                q: diag(&c.q_diag),
                r: r_weights(c.r_scale, &synthesis::airship_u_max(ir)),
                m: diag(&c.m_diag),
                operating_points: vec![OperatingGain {
                    path_angle_rad: gamma,
                    heading_rad: chi,
                    speed_mps: v,
                    p: DMatrix::from_column_slice(9, 9, law.p.as_slice()),
                }],
            })
        }
        VehicleKind::PointMass | VehicleKind::Quadrotor(_) => {
            let law = synthesis::kinematic_law(mission, samples)?;
            // A planar mission's law is the planar model's (x, y, chi, V; controls chi', V'):
            // the plan gives its 4 x 4 Q, M and P and 2 x 2 R.
            let (keep, controls) = kinematic_indices(mission.limits.vertical.is_none());
            let operating_points = law
                .schedule
                .points
                .iter()
                .map(|g| OperatingGain {
                    path_angle_rad: g.path_angle_rad,
                    heading_rad: g.heading_rad,
                    speed_mps: g.speed_mps,
                    p: reduce(&DMatrix::from_column_slice(6, 6, g.p.as_slice()), keep),
                })
                .collect();
            Ok(ControllerPlan {
                q: reduce(&diag(&c.q_diag), keep),
                r: r_weights(c.r_scale, &kinematic_u_max(&law.limits, controls)),
                m: reduce(&diag(&c.m_diag), keep),
                operating_points,
            })
        }
    }
}

/// The rows and columns `keep` of a square matrix.
fn reduce(m: &DMatrix<f64>, keep: &[usize]) -> DMatrix<f64> {
    DMatrix::from_fn(keep.len(), keep.len(), |i, j| m[(keep[i], keep[j])])
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::plan::trajectory::{verify, Tolerance};

    #[test]
    fn thousands_are_separated_by_commas() {
        let cases = [
            (0, "0"),
            (999, "999"),
            (1_000, "1,000"),
            (50_010_000, "50,010,000"),
        ];
        for (n, text) in cases {
            assert_eq!(thousands(n), text);
        }
    }

    /// A waypoint mission of `n` waypoints 10 m apart on a line.
    fn waypoints(n: usize) -> (String, Mission) {
        let mut source = String::from(
            "mission \"w\" {\n  vehicle \"v\" point_mass {\n  }\n  limits {\n    speed 1 m/s .. 5 m/s\n    turn_rate -30 deg/s .. 30 deg/s\n    accel -1 m/s^2 .. 1 m/s^2\n  }\n  base \"b\" at (0, 0, 0) m heading 0 deg speed 1 m/s\n",
        );
        for k in 0..n {
            source.push_str(&format!(
                "  waypoint \"w{k}\" at ({}, 0, 0) m heading 0 deg speed 1 m/s\n",
                10 * (k + 1)
            ));
        }
        source.push_str("}\n");
        let mission = crate::check_source(&source).mission.expect("checks");
        (source, mission)
    }

    #[test]
    fn waypoints_beyond_the_limit_are_refused_at_the_first_one_past_it() {
        let (source, mission) = waypoints(600);
        let wind = WindField::new(&mission.wind);
        // One matrix of 601 nodes, above the neighbour threshold: 601 * 32 + 2 * 600 = 20,432
        // legs; within 20,000 legs, 587 points (19,990 legs; 588 make 20,024).
        let Err(PlanError::MatrixTooLarge {
            matrices,
            legs,
            max_points,
            span,
            ..
        }) = within_matrix_limit(&mission, &wind, 20_000)
        else {
            panic!("refused");
        };
        assert_eq!((matrices, legs, max_points), (1, 20_432, 587));
        let span = span.expect("a label");
        assert!(source[span.offset()..].starts_with("waypoint \"w587\""));
        assert!(within_matrix_limit(&mission, &wind, 20_432).is_ok());
        assert!(within_matrix_limit(&mission, &wind, matrix::MAX_LEGS).is_ok());
        // Past the points' limit, whatever the legs.
        let (source, mission) = waypoints(matrix::MAX_POINTS + 1);
        let Err(PlanError::MatrixTooLarge {
            max_points, span, ..
        }) = within_matrix_limit(&mission, &wind, usize::MAX)
        else {
            panic!("refused");
        };
        assert_eq!(max_points, matrix::MAX_POINTS);
        let span = span.expect("a label");
        assert!(source[span.offset()..].starts_with("waypoint \"w1000\""));
        assert_eq!(duration(360_600.0 * matrix::LEG_CPU_S), "some 15 minutes");
        assert_eq!(duration(50_010_000.0 * matrix::LEG_CPU_S), "some 35 hours");
        assert_eq!(duration(30.0), "some 30 s");
    }

    /// Checks a tour's legs: each starts when the previous arrived plus its dwell, and passes
    /// `verify` on its own leg problem. Returns the arrival time after the last dwell.
    pub(crate) fn check_tour_legs(
        mission: &Mission,
        plan: &Plan,
        tour: &Tour,
        start_s: f64,
    ) -> f64 {
        let wind = WindField::new(&mission.wind);
        let mut clock = start_s;
        for leg in &tour.legs {
            // Sums of ~100 s terms: rounding ~1e-13.
            assert!((leg.start_s - leg.departure_yaw_s - clock).abs() < 1e-9);
            // The departure: the point's heading, or the heading yawed to on the spot at the
            // yaw rate (rounding of one division).
            let point = plan.nodes[leg.from].config;
            let heading = leg.trajectory.samples[0].heading_rad;
            let turn = crate::control::rclf::wrap_angle(heading - point.heading_rad).abs();
            assert!(
                (turn - leg.departure_yaw_s * hover::yaw_rate_radps(mission)).abs() < 1e-9,
                "{}: yaw {} s for a turn of {turn} rad",
                mission.name,
                leg.departure_yaw_s
            );
            let problem = plan.leg_problem(mission, &wind, leg);
            verify(&leg.trajectory, &problem, &Tolerance::default()).unwrap_or_else(|v| {
                panic!("{}: leg {} -> {}: {v}", mission.name, leg.from, leg.to)
            });
            clock = leg.start_s
                + leg.trajectory.duration_s()
                + leg.arrival_yaw_s
                + plan.nodes[leg.to].on_point_s();
        }
        clock
    }

    fn compiled(source: &str) -> (Mission, Plan) {
        let mission = crate::check_source(source).mission.expect("checks");
        let plan = compile(&mission).expect("compiles");
        (mission, plan)
    }

    #[test]
    fn waypoint_missions_give_one_tour_of_valid_legs() {
        for source in [
            include_str!("../../missions/example-3-1.mission"),
            include_str!("../../missions/updated-planning.mission"),
            include_str!("../../missions/airship.mission"),
        ] {
            let (mission, plan) = compiled(source);
            assert_eq!(plan.tours.len(), 1);
            let tour = &plan.tours[0];
            assert_eq!(tour.nodes, (0..plan.nodes.len()).collect::<Vec<_>>());
            let clock = check_tour_legs(&mission, &plan, tour, 0.0);
            assert!((tour.flight_time_s - clock).abs() < 1e-9);
            let n = plan.nodes.len();
            assert!(
                plan.travel_time_s.len() == n && plan.travel_time_s.iter().all(|r| r.len() == n)
            );
            assert!(!plan.controller.operating_points.is_empty());
        }
    }

    /// A quadrotor's inspection tour budgets each point's acquisition: the tour's time is its
    /// legs, yaws and dwells plus `ACQUIRE_ALLOWANCE_S` per point, and the next leg starts that
    /// much later; the base gets none.
    #[test]
    fn a_quadrotor_tour_budgets_the_acquisition_of_each_point() {
        let (mission, plan) = compiled(include_str!("../../missions/viaduct-pier.mission"));
        assert!(hover::stops(&mission));
        // Copied constants: exact.
        let exact = |a: f64, b: f64| (a - b).abs() < 1e-15;
        assert!(exact(plan.nodes[0].acquire_s, 0.0));
        assert!(
            plan.nodes[1..]
                .iter()
                .all(|n| n.role == NodeRole::Inspect
                    && exact(n.acquire_s, hover::ACQUIRE_ALLOWANCE_S))
        );
        for tour in &plan.tours {
            let start_s = tour.legs[0].start_s - tour.legs[0].departure_yaw_s;
            let clock = check_tour_legs(&mission, &plan, tour, start_s);
            // Sums of ~100 s terms: rounding ~1e-13.
            assert!((tour.flight_time_s - (clock - start_s)).abs() < 1e-9);
            let flown: f64 = tour
                .legs
                .iter()
                .map(|l| {
                    l.departure_yaw_s
                        + l.trajectory.duration_s()
                        + l.arrival_yaw_s
                        + plan.nodes[l.to].dwell_s
                })
                .sum();
            let points = tour.nodes.iter().filter(|&&k| k != 0).count();
            let budgeted = flown + points as f64 * hover::ACQUIRE_ALLOWANCE_S;
            assert!((tour.flight_time_s - budgeted).abs() < 1e-9);
        }
    }

    #[test]
    fn track_references_step_at_segment_starts_and_keep_position_continuous() {
        let (_, plan) = compiled(include_str!("../../missions/tracking-curved.mission"));
        let r = plan.reference.expect("a reference");
        assert!(r.samples.windows(2).all(|w| w[1].t_s > w[0].t_s));
        // Largest distance between consecutive samples: at most the fastest speed (13 m/s)
        // times the sampling period.
        let worst = r
            .samples
            .windows(2)
            .map(|w| (w[1].position_m - w[0].position_m).norm() / (w[1].t_s - w[0].t_s))
            .fold(0.0, f64::max);
        assert!(worst <= 13.0 + 1e-9, "{worst}");
        assert!((r.duration_s() - 1200.0).abs() < 1e-9);
    }
}

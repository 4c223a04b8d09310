//! Emit: a compiled [`Plan`] written out for people, maps and ground stations, and read back.
//!
//! - [`json`]: the `missionc.plan/1` JSON document (`docs/plan-format.md`), whose types are
//!   also the source of its JSON Schema ([`schema`]) and of [`read_plan`] ([`read`]);
//! - [`qgc`]: QGroundControl `.plan` files, one per tour; [`waypoints`]: ArduPilot "QGC WPL
//!   110" files, one per tour; [`kml`]: a KML 2.2 document of the paths, points and obstacles;
//!   [`geojson`]: an RFC 7946 feature collection; [`csv`]: the samples, one row each. All but
//!   the last need the mission's `origin`, converted by [`geodesy`] (WGS-84); the two mission
//!   formats fly the waypoints of [`tour`]: the trajectory decimated by [`decimate`].
//!
//! Writers never produce a non-finite number (serde_json would silently write `null`): every
//! number passes through [`json::Real`], whose serialisation fails on NaN and infinity, or is
//! checked before it is written (CSV), and the failure is an [`EmitError`] naming the field.

mod binding;
pub mod csv;
pub mod decimate;
pub mod geodesy;
pub mod geojson;
pub mod json;
pub mod kml;
pub mod qgc;
pub mod read;
pub mod schema;
pub mod tour;
mod verify;
mod violation;
pub mod waypoints;

pub use read::read_plan;
pub use violation::{InsideClearance, LegEnds, OutsideLimits};

use crate::ir::Mission;
use crate::plan::Plan;
use miette::{Diagnostic, SourceSpan};
use thiserror::Error;

#[derive(Debug, Clone, PartialEq, Error, Diagnostic)]
pub enum EmitError {
    #[error("internal error: the plan holds a non-finite number at `{path}`")]
    #[diagnostic(
        code(emit::non_finite),
        help("this is a bug in missionc: please report it with the mission file")
    )]
    NonFinite { path: String },
    #[error("internal error: cannot serialise the plan: {0}")]
    #[diagnostic(
        code(emit::serialise),
        help("this is a bug in missionc: please report it with the mission file")
    )]
    Serialise(String),
    #[error(
        "`--format {format}` needs the mission's `origin`: its coordinates are geodetic (WGS-84)"
    )]
    #[diagnostic(
        code(emit::no_origin),
        help("anchor the local frame: add e.g. `origin lat 49.433 deg lon 0.274 deg alt 10 m` to the mission block")
    )]
    NoOrigin {
        format: &'static str,
        #[label("this mission has no `origin`")]
        span: SourceSpan,
    },
    #[error("`--format {format}` writes tours of waypoints; a track mission has none (its reference is flown in time, which a waypoint list cannot carry)")]
    #[diagnostic(
        code(emit::qgc_track),
        help("write the reference with `--format csv`, `--format geojson` or `--format kml`, or the whole plan with `--format json`")
    )]
    QgcTrack {
        format: &'static str,
        #[label("a track mission")]
        span: SourceSpan,
    },
    #[error("tour {tour}: the first waypoint is {altitude_m:.2} m above the base; the take-off needs a positive altitude")]
    #[diagnostic(
        code(emit::takeoff_altitude),
        help("the take-off climbs vertically over the base to the first waypoint's altitude: put the points above the base")
    )]
    TakeoffAltitude {
        tour: usize,
        altitude_m: f64,
        #[label("the base")]
        span: SourceSpan,
    },
    #[error("cannot write {path}: {reason}")]
    #[diagnostic(
        code(emit::write),
        help("`-o` names a file in an existing folder you may write to (several tours: OUT's stem, `-tour1`, ... and OUT's extension, beside it)")
    )]
    Write { path: String, reason: String },
    #[error("the plan is not JSON: {message}")]
    #[diagnostic(
        code(emit::not_json),
        help("give the file `missionc plan` wrote (`--format json`)")
    )]
    NotJson { message: String },
    #[error("the plan's schema is {found}, not `missionc.plan/1`")]
    #[diagnostic(
        code(emit::wrong_schema),
        help("this missionc reads `missionc.plan/1` documents: re-plan the mission with `missionc plan`")
    )]
    WrongSchema { found: String },
    #[error("the plan is not a valid `missionc.plan/1` document at `{path}`: {message}")]
    #[diagnostic(
        code(emit::invalid_plan),
        help("the document does not follow `schema/plan.schema.json`; re-plan the mission with `missionc plan`")
    )]
    InvalidPlan { path: String, message: String },
    #[error("the plan is for mission \"{plan}\", not \"{mission}\"")]
    #[diagnostic(
        code(emit::other_mission),
        help("give the plan of this mission, or re-plan it with `missionc plan`")
    )]
    OtherMission {
        plan: String,
        mission: String,
        #[label("this mission")]
        span: SourceSpan,
    },
    #[error("the plan's nodes do not match the mission's: {message}")]
    #[diagnostic(
        code(emit::node_mismatch),
        help("the mission changed since it was planned: re-plan it with `missionc plan`")
    )]
    NodeMismatch {
        message: String,
        #[label("in the mission")]
        span: Option<SourceSpan>,
    },
    #[error("malformed trajectory at `{path}`: {reason}")]
    #[diagnostic(
        code(emit::malformed_trajectory),
        help("a trajectory has at least two samples at strictly increasing times from 0, and its `duration_s` is its last sample's time; re-plan the mission with `missionc plan`")
    )]
    MalformedTrajectory { path: String, reason: String },
    #[error("the plan was compiled from another version of this mission: {changed}")]
    #[diagnostic(
        code(emit::mission_changed),
        help("re-plan the mission, `missionc plan FILE -o PLAN`, and give the new plan")
    )]
    MissionChanged {
        /// What changed, in words (`emit::binding`).
        changed: String,
        /// Where, when the mission says it: the changed limits, wind, obstacles and points.
        #[label(collection)]
        labels: Vec<miette::LabeledSpan>,
    },
    #[error(transparent)]
    #[diagnostic(transparent)]
    OutsideLimits(Box<OutsideLimits>),
    #[error(transparent)]
    #[diagnostic(transparent)]
    InsideClearance(Box<InsideClearance>),
    #[error(transparent)]
    #[diagnostic(transparent)]
    LegEnds(Box<LegEnds>),
    #[error("`{path}` is {found_s} s, but {rule} give {expected_s} s")]
    #[diagnostic(
        code(emit::tour_timing),
        help("a tour's flight time is its legs' yaws on the spot, trajectories, acquisitions and dwells, a leg starts when the previous one and its dwell ended, a tour after the previous one landed plus the turnaround (`docs/plan-format.md`); re-plan the mission with `missionc plan`")
    )]
    TourTiming {
        path: String,
        found_s: f64,
        expected_s: f64,
        /// What the expected time is made of.
        rule: String,
    },
    #[error("tour {tour} takes {flight_time_s:.3} s, more than its budget of {budget_s:.3} s (the endurance less the reserve)")]
    #[diagnostic(
        code(emit::over_endurance),
        help("every tour fits the vehicle's endurance less its reserve; re-plan the mission with `missionc plan`")
    )]
    OverEndurance {
        tour: usize,
        flight_time_s: f64,
        budget_s: f64,
        #[label("this vehicle")]
        span: SourceSpan,
    },
    #[error("the controller's gains at `{path}` {problem}")]
    #[diagnostic(
        code(emit::controller_gains),
        help("the plan's gains are the Riccati solutions of the mission's control block (`docs/control.md`); re-plan the mission with `missionc plan`")
    )]
    ControllerGains { path: String, problem: String },
    #[error("`{path}`: the reference's {what} is {found}, the track gives {expected}")]
    #[diagnostic(
        code(emit::reference_mismatch),
        help("a track mission's reference is the track sampled every second and at every segment start; re-plan the mission with `missionc plan`")
    )]
    ReferenceMismatch {
        path: String,
        what: String,
        found: String,
        expected: String,
        #[label("the track")]
        span: SourceSpan,
    },
}

/// The output formats of `missionc plan`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// The `missionc.plan/1` document.
    Json,
    /// QGroundControl `.plan` files, one per tour.
    Qgc,
    /// ArduPilot "QGC WPL 110" waypoint files, one per tour.
    Waypoints,
    /// A KML 2.2 document: the paths, points and obstacles in 3D.
    Kml,
    /// An RFC 7946 feature collection.
    GeoJson,
    /// The samples, one row each.
    Csv,
}

/// The plan in `format`: one text per output file (several only for [`Format::Qgc`] and
/// [`Format::Waypoints`] with several tours, in tour order). The same plan always gives the same bytes.
pub fn emit(plan: &Plan, mission: &Mission, format: Format) -> Result<Vec<String>, EmitError> {
    match format {
        Format::Json => plan_json(plan).map(|t| vec![t]),
        Format::Qgc => qgc::plan_qgc(plan, mission),
        Format::Waypoints => waypoints::plan_waypoints(plan, mission),
        Format::Kml => kml::plan_kml(plan, mission).map(|t| vec![t]),
        Format::GeoJson => geojson::plan_geojson(plan, mission).map(|t| vec![t]),
        Format::Csv => csv::plan_csv(plan).map(|t| vec![t]),
    }
}

/// The plan as a `missionc.plan/1` JSON document (pretty-printed, newline-terminated; the
/// same plan always gives the same bytes).
pub fn plan_json(plan: &Plan) -> Result<String, EmitError> {
    json::to_string(plan)
}

/// The mission's origin, or the diagnostic of a format that needs it.
pub(crate) fn origin_of(
    mission: &Mission,
    format: &'static str,
) -> Result<crate::ir::Origin, EmitError> {
    mission.origin.ok_or(EmitError::NoOrigin {
        format,
        span: mission_head(mission),
    })
}

/// The `mission` keyword that opens the mission block (a label on the whole block would
/// print the whole file).
pub(crate) fn mission_head(mission: &Mission) -> SourceSpan {
    item_head(mission.span, "mission")
}

/// The keyword `word` that opens the item at `span` (a label on the whole block would print
/// the whole block).
pub(crate) fn item_head(span: crate::span::Span, word: &str) -> SourceSpan {
    crate::span::Span::new(span.start, (span.start + word.len()).min(span.end)).into()
}

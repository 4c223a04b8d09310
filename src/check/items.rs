//! Lowering the `mission` block: dispatching its items to their readers and collecting the
//! pieces ([`Parts`]) that `rules::finish` assembles and checks as a whole.

use super::error::CheckError;
use super::fields::{self, unknown_help};
use super::schema::{self, MISSION_ITEMS};
use super::values::{Reader, Sign};
use super::{control, environment, limits, places, vehicle};
use crate::ir::{
    Control, Limits, Node, Obstacles, Origin, Planner, Supervision, Track, TrajectoryMethod,
    Vehicle, Wind,
};
use crate::span::Span;
use crate::syntax::ast::{Atom, File, Statement};

/// Where each limit was written, for "limit set here" labels.
#[derive(Debug, Clone, Copy, Default)]
pub struct LimitSpans {
    pub speed: Span,
    pub path_angle: Option<Span>,
    pub turn_rate: Span,
}

/// An item that was present but could not be read is `Some(None)`: later rules skip it without
/// reporting it missing.
pub type Seen<T> = Option<Option<T>>;

/// The mission's pieces, each read on its own.
pub struct Parts {
    pub name: String,
    pub span: Span,
    pub origin: Option<Origin>,
    pub vehicle: Seen<Vehicle>,
    pub vehicle_spans: super::vehicle::VehicleSpans,
    pub limits: Seen<Limits>,
    pub limit_spans: LimitSpans,
    pub wind: Wind,
    pub obstacles: Obstacles,
    pub base: Seen<Node>,
    /// Every inspect point / waypoint that could be read, and whether any was present at all.
    pub inspect: Vec<Node>,
    pub waypoints: Vec<Node>,
    pub track: Seen<Track>,
    /// The kind and span of the first task item, for the mixed-task rule.
    pub task_kinds: Vec<(&'static str, Span)>,
    pub supervision: Supervision,
    pub planner: Planner,
    pub control: Seen<Control>,
}

/// Defaults of the optional items (docs/language.md).
pub const DEFAULT_SUPERVISION: Supervision = Supervision {
    period_s: 2.0,
    position_tolerance_m: 1.5,
    arrival_tolerance_s: 3.0,
    point_tolerance_m: 0.3,
};
pub const DEFAULT_PLANNER: Planner = Planner {
    trajectory: TrajectoryMethod::Optimal,
    intervals: 60,
    routing_time_s: 5.0,
    seed: 0,
};
pub const DEFAULT_CLEARANCE_M: f64 = 1.0;

/// Lowers a whole file: exactly one top-level `mission "name" { ... }`.
pub fn lower_file(r: &mut Reader<'_>, file: &File) -> Option<Parts> {
    let mut mission: Option<&Statement> = None;
    for stmt in &file.statements {
        if stmt.head.text != "mission" {
            r.sink.push(CheckError::UnknownItem {
                name: stmt.head.text.to_string(),
                context: "the file".to_string(),
                span: stmt.head.span,
                help: match schema::home_of(&stmt.head.text) {
                    Some(home) => format!(
                        "`{}` belongs in {home}, inside `mission \"name\" {{ ... }}`",
                        stmt.head.text
                    ),
                    None => unknown_help(&stmt.head.text, schema::TOP, "top-level items"),
                },
            });
            continue;
        }
        if let Some(first) = mission {
            r.sink.push(CheckError::DuplicateItem {
                item: "mission".to_string(),
                span: stmt.head.span,
                first: first.head.span,
            });
            continue;
        }
        mission = Some(stmt);
    }
    let Some(stmt) = mission else {
        r.sink.push(CheckError::MissingItem {
            item: "mission".to_string(),
            container: "file".to_string(),
            span: Span::new(0, 0),
            help: "a file holds one `mission \"name\" { ... }`".to_string(),
        });
        return None;
    };
    lower_mission(r, stmt)
}

fn lower_mission(r: &mut Reader<'_>, stmt: &Statement) -> Option<Parts> {
    let c = fields::clauses_before_block(r, stmt, &[], 0);
    let name = fields::name(r, stmt, &c.positional);
    fields::no_more_positional(r, stmt, &c.positional, 1);
    let items = fields::block_fields(r, stmt, MISSION_ITEMS, &|_| None)?;
    let mut parts = Parts {
        name: name.map(|(n, _)| n).unwrap_or_default(),
        span: stmt.span,
        origin: None,
        vehicle: None,
        vehicle_spans: Default::default(),
        limits: None,
        limit_spans: LimitSpans::default(),
        wind: Wind::default(),
        obstacles: Obstacles {
            clearance_m: DEFAULT_CLEARANCE_M,
            items: Vec::new(),
        },
        base: None,
        inspect: Vec::new(),
        waypoints: Vec::new(),
        track: None,
        task_kinds: Vec::new(),
        supervision: DEFAULT_SUPERVISION,
        planner: DEFAULT_PLANNER,
        control: None,
    };
    // The vehicle and limits first: other items depend on them (state size, planar missions).
    let find = |name: &str| items.iter().copied().find(|s| s.head.text == name);
    if let Some(v) = find("vehicle") {
        let (vehicle, spans) = vehicle::vehicle(r, v);
        parts.vehicle = Some(vehicle);
        parts.vehicle_spans = spans;
    }
    if let Some(l) = find("limits") {
        let (limits, spans) = limits::limits(r, l);
        parts.limits = Some(limits);
        parts.limit_spans = spans;
    }
    for item in &items {
        match item.head.as_str() {
            "vehicle" | "limits" => {}
            "origin" => parts.origin = environment::origin(r, item),
            "wind" => parts.wind = environment::wind(r, item),
            "obstacles" => parts.obstacles = environment::obstacles(r, item),
            "base" => parts.base = Some(places::node(r, item, false)),
            "inspect" => {
                parts.task_kinds.push(("inspect", item.head.span));
                if let Some(node) = places::node(r, item, true) {
                    parts.inspect.push(node);
                }
            }
            "waypoint" => {
                parts.task_kinds.push(("waypoint", item.head.span));
                if let Some(node) = places::node(r, item, false) {
                    parts.waypoints.push(node);
                }
            }
            "track" => {
                parts.task_kinds.push(("track", item.head.span));
                parts.track = Some(places::track(r, item));
            }
            "supervise" => parts.supervision = supervise(r, item),
            "planner" => parts.planner = planner(r, item),
            "control" => {
                let kind = match &parts.vehicle {
                    Some(Some(v)) => Some(v.kind.clone()),
                    _ => None,
                };
                parts.control = Some(control::control(r, item, kind.as_ref()));
            }
            _ => {}
        }
    }
    Some(parts)
}

/// One `field value` statement's single value atom.
pub fn value<'a>(
    r: &mut Reader<'_>,
    field: &'a Statement,
    block: &str,
    expected: &str,
) -> Option<&'a Atom> {
    fields::no_block(r, field);
    super::values::single(&mut r.sink, &field.head, block, &field.atoms, expected)
}

fn supervise(r: &mut Reader<'_>, stmt: &Statement) -> Supervision {
    use crate::units::Dim;
    let mut s = DEFAULT_SUPERVISION;
    fields::no_more_positional(r, stmt, &stmt.atoms.iter().collect::<Vec<_>>(), 0);
    let Some(items) = fields::block_fields(r, stmt, schema::SUPERVISE_FIELDS, &|_| None) else {
        return s;
    };
    for f in items {
        let key = f.head.as_str();
        let (dim, target) = match key {
            "period" => (Dim::TIME, &mut s.period_s),
            "position_tolerance" => (Dim::LENGTH, &mut s.position_tolerance_m),
            "point_tolerance" => (Dim::LENGTH, &mut s.point_tolerance_m),
            _ => (Dim::TIME, &mut s.arrival_tolerance_s),
        };
        let Some(atom) = value(r, f, "supervise", "a quantity") else {
            continue;
        };
        if let Some(x) = r.signed(key, atom, dim, Sign::Positive) {
            *target = x;
        }
    }
    s
}

fn planner(r: &mut Reader<'_>, stmt: &Statement) -> Planner {
    use crate::units::Dim;
    let mut p = DEFAULT_PLANNER;
    fields::no_more_positional(r, stmt, &stmt.atoms.iter().collect::<Vec<_>>(), 0);
    let Some(items) = fields::block_fields(r, stmt, schema::PLANNER_FIELDS, &|_| None) else {
        return p;
    };
    for f in items {
        let key = f.head.as_str();
        let Some(atom) = value(r, f, "planner", "a value") else {
            continue;
        };
        match key {
            "trajectory" => {
                if let Some(choice) =
                    r.choice("trajectory method", atom, schema::TRAJECTORY_METHODS)
                {
                    p.trajectory = if choice == "fast" {
                        TrajectoryMethod::Fast
                    } else {
                        TrajectoryMethod::Optimal
                    };
                }
            }
            // At least two intervals; the upper bound keeps the NLP within what a plan can use.
            "intervals" => {
                if let Some(n) = r.integer(key, atom, 2.0, 10_000.0) {
                    p.intervals = n as u32;
                }
            }
            "routing_time" => {
                if let Some(x) = r.signed(key, atom, Dim::TIME, Sign::Positive) {
                    p.routing_time_s = x;
                }
            }
            _ => {
                // Seeds are exact integers in f64: up to 2^53.
                if let Some(n) = r.integer(key, atom, 0.0, 9_007_199_254_740_992.0) {
                    p.seed = n as u64;
                }
            }
        }
    }
    p
}

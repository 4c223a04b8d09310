//! Reading configurations: the base, inspection points, waypoints and the `track` reference.

use super::error::CheckError;
use super::fields::{self, Clauses};
use super::schema;
use super::values::{Reader, Sign};
use crate::ir::{
    normalise_heading, ConfigSpans, Configuration, Node, SegmentKind, Track, TrackSegment,
};
use crate::syntax::ast::Statement;
use crate::units::Dim;

/// Path angle, heading and speed of a configuration, in SI.
pub struct Attitude {
    pub path_angle_rad: f64,
    pub heading_rad: f64,
    pub speed_mps: f64,
}

fn missing(r: &mut Reader<'_>, stmt: &Statement, field: &str, example: &str) {
    r.sink.push(CheckError::MissingField {
        item: stmt.head.text.to_string(),
        field: field.to_string(),
        span: stmt.head.span,
        help: format!("add `{field} {example}`"),
    });
}

/// A required scalar clause.
fn clause_scalar(
    r: &mut Reader<'_>,
    stmt: &Statement,
    c: &Clauses<'_>,
    key: &str,
    dim: Dim,
    example: &str,
) -> Option<f64> {
    let Some((word, atoms)) = c.get(key) else {
        missing(r, stmt, key, example);
        return None;
    };
    let atom = super::values::single(&mut r.sink, word, &stmt.head.text, atoms, "a quantity")?;
    r.scalar(key, atom, dim)
}

/// `path_angle` (default 0), `heading` (required when `with_heading`), `speed` (required).
pub fn attitude(
    r: &mut Reader<'_>,
    stmt: &Statement,
    c: &Clauses<'_>,
    with_heading: bool,
) -> Option<Attitude> {
    let path_angle = match c.get("path_angle") {
        Some(_) => clause_scalar(r, stmt, c, "path_angle", Dim::ANGLE, "0 deg"),
        None => Some(0.0),
    };
    let heading = if with_heading {
        clause_scalar(r, stmt, c, "heading", Dim::ANGLE, "90 deg").map(normalise_heading)
    } else {
        Some(0.0)
    };
    let speed = clause_scalar(r, stmt, c, "speed", Dim::SPEED, "1 m/s");
    Some(Attitude {
        path_angle_rad: path_angle?,
        heading_rad: heading?,
        speed_mps: speed?,
    })
}

/// Positions are in a local east-north-up frame: farther than this from the origin the frame
/// (and the arithmetic of the later stages) stops making sense.
const MAX_COORDINATE_M: f64 = 1e7;

/// The span of a clause's first value, or of the statement when the clause is absent.
fn clause_span(stmt: &Statement, c: &Clauses<'_>, key: &str) -> crate::span::Span {
    c.get(key).map_or(stmt.span, |(word, atoms)| {
        atoms.first().map_or(word.span, |a| a.span())
    })
}

fn configuration(
    r: &mut Reader<'_>,
    stmt: &Statement,
    c: &Clauses<'_>,
) -> Option<(Configuration, ConfigSpans)> {
    let position = match c.get("at") {
        Some((word, atoms)) => super::values::single(&mut r.sink, word, &stmt.head.text, atoms, "a position `(x, y, z) m`")
            .and_then(|atom| {
                let p = r.vector3("at", atom, Dim::LENGTH)?;
                if p.iter().any(|x| x.abs() > MAX_COORDINATE_M) {
                    r.sink.push(CheckError::OutOfDomain {
                        field: "at".to_string(),
                        requirement: "within 10,000 km of the origin on every axis".to_string(),
                        value: r.text(atom.span()),
                        span: atom.span(),
                        help: "positions are in the mission's local east-north-up frame, in metres from its origin".to_string(),
                    });
                    return None;
                }
                Some(p)
            }),
        None => {
            missing(r, stmt, "at", "(0, 0, 0) m");
            None
        }
    };
    let attitude = attitude(r, stmt, c, true);
    let attitude = attitude?;
    let spans = ConfigSpans {
        position: clause_span(stmt, c, "at"),
        path_angle: c
            .get("path_angle")
            .map(|_| clause_span(stmt, c, "path_angle")),
        speed: clause_span(stmt, c, "speed"),
    };
    Some((
        Configuration {
            position_m: position?,
            path_angle_rad: attitude.path_angle_rad,
            heading_rad: attitude.heading_rad,
            speed_mps: attitude.speed_mps,
        },
        spans,
    ))
}

/// `base`, `inspect` or `waypoint`: `"name" at (x, y, z) m [path_angle a] heading h speed v
/// [dwell t]` (dwell only on inspection points).
pub fn node(r: &mut Reader<'_>, stmt: &Statement, inspect: bool) -> Option<Node> {
    let keys = if inspect {
        schema::INSPECT_KEYS
    } else {
        schema::NODE_KEYS
    };
    let c = fields::clauses(r, stmt, keys, 0);
    let name = fields::name(r, stmt, &c.positional);
    fields::no_more_positional(r, stmt, &c.positional, 1);
    let config = configuration(r, stmt, &c);
    let dwell = match c.get("dwell") {
        Some((word, atoms)) => {
            let atom =
                super::values::single(&mut r.sink, word, &stmt.head.text, atoms, "a duration")?;
            r.signed("dwell", atom, Dim::TIME, Sign::NonNegative)
        }
        None => Some(0.0),
    };
    let (config, spans) = config?;
    Some(Node {
        name: name?.0,
        config,
        dwell_s: dwell?,
        span: stmt.span,
        spans,
    })
}

/// `track { initial ...; line ...; turn ... }`.
pub fn track(r: &mut Reader<'_>, stmt: &Statement) -> Option<Track> {
    fields::no_more_positional(r, stmt, &stmt.atoms.iter().collect::<Vec<_>>(), 0);
    let items = fields::block_fields(r, stmt, schema::TRACK_ITEMS, &|_| None)?;
    let mut initial = None;
    let mut segments = Vec::new();
    let mut ok = true;
    for item in items {
        match item.head.as_str() {
            "initial" => {
                let c = fields::clauses(r, item, schema::INITIAL_KEYS, 0);
                fields::no_more_positional(r, item, &c.positional, 0);
                initial = Some((configuration(r, item, &c), item.span));
            }
            kind => match segment(r, item, kind == "turn") {
                Some(s) => segments.push(s),
                None => ok = false,
            },
        }
    }
    let Some(initial) = initial else {
        missing(
            r,
            stmt,
            "initial",
            "at (0, 0, 0) m heading 0 deg speed 5 m/s",
        );
        return None;
    };
    if segments.is_empty() && ok {
        r.sink.push(CheckError::MissingField {
            item: "track".to_string(),
            field: "line".to_string(),
            span: stmt.head.span,
            help: "add at least one `line ...` or `turn ...` segment".to_string(),
        });
        return None;
    }
    let (initial, initial_span) = initial;
    let (initial, initial_spans) = initial?;
    ok.then_some(Track {
        initial,
        initial_span,
        initial_spans,
        segments,
    })
}

/// `line path_angle a heading h speed v for t` or
/// `turn path_angle a heading h0 .. h1 speed v for t`.
fn segment(r: &mut Reader<'_>, stmt: &Statement, turn: bool) -> Option<TrackSegment> {
    let c = fields::clauses(r, stmt, schema::SEGMENT_KEYS, 0);
    fields::no_more_positional(r, stmt, &c.positional, 0);
    let attitude = attitude(r, stmt, &c, false);
    let heading = match c.get("heading") {
        None => {
            missing(
                r,
                stmt,
                "heading",
                if turn { "0 deg .. 90 deg" } else { "0 deg" },
            );
            None
        }
        Some((word, atoms)) => {
            let what = if turn { "a heading range" } else { "a heading" };
            let atom = super::values::single(&mut r.sink, word, &stmt.head.text, atoms, what);
            match atom {
                None => None,
                Some(atom) if turn => r.raw_range("heading", atom, Dim::ANGLE),
                Some(atom) => r.scalar("heading", atom, Dim::ANGLE).map(|h| {
                    let h = normalise_heading(h);
                    (h, h)
                }),
            }
        }
    };
    let duration = clause_scalar(r, stmt, &c, "for", Dim::TIME, "60 s").and_then(|d| {
        let (_, atoms) = c.get("for")?;
        r.check_sign("for", atoms.first()?, d, Sign::Positive)
    });
    let attitude = attitude?;
    let (heading_start_rad, heading_end_rad) = heading?;
    Some(TrackSegment {
        kind: if turn {
            SegmentKind::Turn
        } else {
            SegmentKind::Line
        },
        path_angle_rad: attitude.path_angle_rad,
        heading_start_rad,
        heading_end_rad,
        speed_mps: attitude.speed_mps,
        duration_s: duration?,
        span: stmt.span,
    })
}

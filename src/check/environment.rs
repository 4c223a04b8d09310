//! Reading the `origin`, `wind` and `obstacles` items.

use super::error::CheckError;
use super::fields;
use super::items::{value, DEFAULT_CLEARANCE_M};
use super::schema;
use super::values::{fmt_num, Reader, Sign};
use crate::ir::{Aabb, Gust, Obstacle, Obstacles, Origin, Shape, SteadyWind, Venturi, Wind};
use crate::span::Span;
use crate::syntax::ast::{Atom, Statement};
use crate::units::Dim;
use nalgebra::{Vector2, Vector3};

/// `origin lat 49.4 deg lon 0.27 deg alt 10 m` (alt optional, default 0 m).
pub fn origin(r: &mut Reader<'_>, stmt: &Statement) -> Option<Origin> {
    let c = fields::clauses(r, stmt, schema::ORIGIN_KEYS, 0);
    fields::no_more_positional(r, stmt, &c.positional, 0);
    let read = |r: &mut Reader<'_>, key: &str, dim: Dim, bound: Option<f64>| -> Option<f64> {
        let Some((word, atoms)) = c.get(key) else {
            if dim == Dim::LENGTH {
                return Some(0.0);
            }
            r.sink.push(CheckError::MissingField {
                item: "origin".to_string(),
                field: key.to_string(),
                span: stmt.head.span,
                help: "write `origin lat 49.433 deg lon 0.274 deg alt 10 m`".to_string(),
            });
            return None;
        };
        let expected = if dim == Dim::LENGTH {
            "an altitude"
        } else {
            "an angle"
        };
        let atom = super::values::single(&mut r.sink, word, "origin", atoms, expected)?;
        let x = r.scalar(key, atom, dim)?;
        if let Some(limit_deg) = bound {
            let limit = limit_deg.to_radians();
            if x.abs() > limit {
                r.sink.push(CheckError::OutOfDomain {
                    field: key.to_string(),
                    requirement: format!("between -{limit_deg} deg and {limit_deg} deg"),
                    value: format!("{} deg", fmt_num(x.to_degrees())),
                    span: atom.span(),
                    help: "latitudes are within ±90 deg and longitudes within ±180 deg".to_string(),
                });
                return None;
            }
        }
        Some(x)
    };
    let lat = read(r, "lat", Dim::ANGLE, Some(90.0));
    let lon = read(r, "lon", Dim::ANGLE, Some(180.0));
    let alt = read(r, "alt", Dim::LENGTH, None);
    Some(Origin {
        lat_rad: lat?,
        lon_rad: lon?,
        alt_m: alt?,
    })
}

/// The `wind` block: `steady`, `gust` and `venturi` lines. Unreadable lines are dropped (their
/// diagnostics are reported).
pub fn wind(r: &mut Reader<'_>, stmt: &Statement) -> Wind {
    let mut wind = Wind::default();
    fields::no_more_positional(r, stmt, &stmt.atoms.iter().collect::<Vec<_>>(), 0);
    let Some(items) = fields::block_fields(r, stmt, schema::WIND_ITEMS, &|_| None) else {
        return wind;
    };
    for item in items {
        match item.head.as_str() {
            "steady" => {
                if let Some(s) = steady(r, item) {
                    wind.steady.push(s);
                }
            }
            "gust" => {
                if let Some(g) = gust(r, item) {
                    wind.gusts.push(g);
                }
            }
            _ => {
                if let Some(v) = venturi(r, item) {
                    wind.venturi.push(v);
                }
            }
        }
    }
    wind
}

fn required<'a>(
    r: &mut Reader<'_>,
    stmt: &'a Statement,
    c: &fields::Clauses<'a>,
    key: &str,
    example: &str,
) -> Option<&'a Atom> {
    let Some((word, atoms)) = c.get(key) else {
        r.sink.push(CheckError::MissingField {
            item: stmt.head.text.to_string(),
            field: key.to_string(),
            span: stmt.head.span,
            help: format!("add `{key} {example}`"),
        });
        return None;
    };
    super::values::single(&mut r.sink, word, &stmt.head.text, atoms, "a value")
}

fn positional_vector(
    r: &mut Reader<'_>,
    stmt: &Statement,
    atom: Option<&&Atom>,
    field: &str,
    dim: Dim,
) -> Option<Vector3<f64>> {
    match atom {
        Some(atom) => r.vector3(field, atom, dim),
        None => {
            r.sink.push(CheckError::MissingValue {
                field: stmt.head.text.to_string(),
                span: stmt.head.span,
                expected: "a wind vector `(x, y, z) m/s`".to_string(),
                help: format!("write `{} (1, 0, 0) m/s ...`", stmt.head.text),
            });
            None
        }
    }
}

/// `steady (wx, wy, wz) m/s from t` (`from` defaults to 0 s).
fn steady(r: &mut Reader<'_>, stmt: &Statement) -> Option<SteadyWind> {
    let c = fields::clauses(r, stmt, schema::STEADY_KEYS, 0);
    fields::no_more_positional(r, stmt, &c.positional, 1);
    let velocity = positional_vector(r, stmt, c.positional.first(), "steady", Dim::SPEED);
    let from = match c.get("from") {
        None => Some(0.0),
        Some(_) => {
            let atom = required(r, stmt, &c, "from", "0 s")?;
            r.signed("from", atom, Dim::TIME, Sign::NonNegative)
        }
    };
    Some(SteadyWind {
        velocity_mps: velocity?,
        from_s: from?,
        span: stmt.span,
    })
}

/// `gust "name" (wx, wy, wz) m/s at t for d`.
fn gust(r: &mut Reader<'_>, stmt: &Statement) -> Option<Gust> {
    let c = fields::clauses(r, stmt, schema::GUST_KEYS, 0);
    let name = fields::name(r, stmt, &c.positional);
    fields::no_more_positional(r, stmt, &c.positional, 2);
    let peak = positional_vector(r, stmt, c.positional.get(1), "gust", Dim::SPEED);
    let start = required(r, stmt, &c, "at", "400 s")
        .and_then(|atom| r.signed("at", atom, Dim::TIME, Sign::NonNegative));
    let duration = required(r, stmt, &c, "for", "60 s")
        .and_then(|atom| r.signed("for", atom, Dim::TIME, Sign::Positive));
    Some(Gust {
        name: name?.0,
        peak_mps: peak?,
        start_s: start?,
        duration_s: duration?,
        span: stmt.span,
    })
}

/// Rejects boxes without volume; `what` builds the diagnostic.
pub(super) fn check_box(min: Vector3<f64>, max: Vector3<f64>) -> Result<Aabb, String> {
    for (axis, name) in ["x", "y", "z"].iter().enumerate() {
        if min[axis] >= max[axis] {
            return Err(format!(
                "its {name} extent is {} m (from {} m to {} m)",
                fmt_num(max[axis] - min[axis]),
                fmt_num(min[axis]),
                fmt_num(max[axis])
            ));
        }
    }
    Ok(Aabb {
        min_m: min,
        max_m: max,
    })
}

/// `venturi "name" factor f in box (x, y, z) m .. (x, y, z) m`.
fn venturi(r: &mut Reader<'_>, stmt: &Statement) -> Option<Venturi> {
    let c = fields::clauses(r, stmt, schema::VENTURI_KEYS, 0);
    let name = fields::name(r, stmt, &c.positional);
    fields::no_more_positional(r, stmt, &c.positional, 1);
    let factor = required(r, stmt, &c, "factor", "1.4")
        .and_then(|atom| r.signed("factor", atom, Dim::NONE, Sign::Positive));
    match c.get("in") {
        Some((_, atoms)) => {
            if let Some(extra) = atoms.first() {
                r.sink.push(CheckError::UnexpectedArgument {
                    item: "in".to_string(),
                    found: super::values::describe(extra).to_string(),
                    span: extra.span(),
                    help: "write `in box (x, y, z) m .. (x, y, z) m`".to_string(),
                });
            }
        }
        None if c.get("box").is_some() => r.sink.push(CheckError::MissingField {
            item: "venturi".to_string(),
            field: "in".to_string(),
            span: c.get("box").map_or(stmt.head.span, |(w, _)| w.span),
            help: "write `in box (x, y, z) m .. (x, y, z) m`".to_string(),
        }),
        None => {}
    }
    let region = match c.get("box") {
        Some((word, atoms)) => super::values::single(&mut r.sink, word, "venturi", atoms, "a box")
            .and_then(|atom| {
                r.box_corners("box", atom)
                    .map(|corners| (corners, atom.span()))
            }),
        None => {
            r.sink.push(CheckError::MissingField {
                item: "venturi".to_string(),
                field: "box".to_string(),
                span: stmt.head.span,
                help: "add `in box (x, y, z) m .. (x, y, z) m`".to_string(),
            });
            None
        }
    };
    let region = match region {
        Some(((min, max), span)) => match check_box(min, max) {
            Ok(b) => Some(b),
            Err(why) => {
                r.sink.push(CheckError::DegenerateRegion {
                    name: name.clone().map(|n| n.0).unwrap_or_default(),
                    why,
                    span,
                    help: "give the low corner first and a positive extent on every axis"
                        .to_string(),
                });
                None
            }
        },
        None => None,
    };
    Some(Venturi {
        name: name?.0,
        factor: factor?,
        region: region?,
        span: stmt.span,
    })
}

/// The `obstacles` block: `clearance`, `box` and `cylinder` lines.
pub fn obstacles(r: &mut Reader<'_>, stmt: &Statement) -> Obstacles {
    let mut obstacles = Obstacles {
        clearance_m: DEFAULT_CLEARANCE_M,
        items: Vec::new(),
    };
    fields::no_more_positional(r, stmt, &stmt.atoms.iter().collect::<Vec<_>>(), 0);
    let Some(items) = fields::block_fields(r, stmt, schema::OBSTACLE_ITEMS, &|_| None) else {
        return obstacles;
    };
    for item in items {
        match item.head.as_str() {
            "clearance" => {
                if let Some(atom) = value(r, item, "obstacles", "a length") {
                    if let Some(x) = r.signed("clearance", atom, Dim::LENGTH, Sign::NonNegative) {
                        obstacles.clearance_m = x;
                    }
                }
            }
            "box" => {
                if let Some(o) = obstacle_box(r, item) {
                    obstacles.items.push(o);
                }
            }
            _ => {
                if let Some(o) = cylinder(r, item) {
                    obstacles.items.push(o);
                }
            }
        }
    }
    obstacles
}

fn degenerate(
    r: &mut Reader<'_>,
    name: &Option<(String, Span)>,
    why: String,
    span: Span,
    help: &str,
) {
    r.sink.push(CheckError::DegenerateObstacle {
        name: name.clone().map(|n| n.0).unwrap_or_default(),
        why,
        span,
        help: help.to_string(),
    });
}

/// `box "name" (x, y, z) m .. (x, y, z) m`.
fn obstacle_box(r: &mut Reader<'_>, stmt: &Statement) -> Option<Obstacle> {
    let c = fields::clauses(r, stmt, &[], 0);
    let name = fields::name(r, stmt, &c.positional);
    fields::no_more_positional(r, stmt, &c.positional, 2);
    let shape = match c.positional.get(1) {
        Some(atom) => r
            .box_corners("box", atom)
            .and_then(|(min, max)| match check_box(min, max) {
                Ok(b) => Some(Shape::Box(b)),
                Err(why) => {
                    degenerate(
                        r,
                        &name,
                        why,
                        atom.span(),
                        "give the low corner first and a positive extent on every axis",
                    );
                    None
                }
            }),
        None => {
            r.sink.push(CheckError::MissingValue {
                field: "box".to_string(),
                span: stmt.head.span,
                expected: "two corners `(x, y, z) m .. (x, y, z) m`".to_string(),
                help: "write `box \"deck\" (0, -12, 18) m .. (300, 12, 22) m`".to_string(),
            });
            None
        }
    };
    Some(Obstacle {
        name: name?.0,
        shape: shape?,
        span: stmt.span,
    })
}

/// `cylinder "name" center (x, y) m radius r height z0 .. z1` (vertical axis).
fn cylinder(r: &mut Reader<'_>, stmt: &Statement) -> Option<Obstacle> {
    let c = fields::clauses(r, stmt, schema::CYLINDER_KEYS, 0);
    let name = fields::name(r, stmt, &c.positional);
    fields::no_more_positional(r, stmt, &c.positional, 1);
    let center = required(r, stmt, &c, "center", "(100, 0) m")
        .and_then(|atom| r.vector("center", atom, Dim::LENGTH, 2))
        .map(|v| Vector2::new(v[0], v[1]));
    let radius = required(r, stmt, &c, "radius", "3 m").and_then(|atom| {
        let x = r.scalar("radius", atom, Dim::LENGTH)?;
        if x > 0.0 {
            Some(x)
        } else {
            degenerate(
                r,
                &name,
                format!("its radius is {} m", fmt_num(x)),
                atom.span(),
                "a cylinder needs a positive radius",
            );
            None
        }
    });
    let height = required(r, stmt, &c, "height", "0 m .. 18 m")
        .and_then(|atom| r.interval("height", atom, Dim::LENGTH));
    let height = height?;
    Some(Obstacle {
        name: name?.0,
        shape: Shape::Cylinder {
            center_m: center?,
            radius_m: radius?,
            z_min_m: height.min,
            z_max_m: height.max,
        },
        span: stmt.span,
    })
}

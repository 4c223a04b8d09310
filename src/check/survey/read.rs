//! Reading a `survey` statement: `survey "name" of "obstacle" [face F] standoff D
//! (spacing S | fov A overlap O) [height Z0 .. Z1] [in box A .. B] [speed V] [dwell T]`.
//! What depends on the obstacle (its kind, the clearance) is checked by `expand.rs`.

use super::{Face, Spacing, Survey};
use crate::check::error::CheckError;
use crate::check::fields::{self, Clauses};
use crate::check::schema;
use crate::check::values::{self, Reader, Sign};
use crate::span::Span;
use crate::syntax::ast::{Atom, Statement};
use crate::units::Dim;
use std::f64::consts::PI;

/// The one value of clause `key`, when the clause is present (a missing or extra value is
/// reported).
fn value<'a>(r: &mut Reader<'_>, c: &Clauses<'a>, key: &str, expected: &str) -> Option<&'a Atom> {
    let (word, atoms) = c.get(key)?;
    values::single(&mut r.sink, word, "survey", atoms, expected)
}

fn missing(r: &mut Reader<'_>, stmt: &Statement, field: &str, help: &str) {
    r.sink.push(CheckError::MissingField {
        item: "survey".to_string(),
        field: field.to_string(),
        span: stmt.head.span,
        help: help.to_string(),
    });
}

pub fn read(r: &mut Reader<'_>, stmt: &Statement) -> Option<Survey> {
    let c = fields::clauses_with_words(r, stmt, schema::SURVEY_KEYS, &["face"]);
    let name = fields::name(r, stmt, &c.positional);
    fields::no_more_positional(r, stmt, &c.positional, 1);
    let target = target(r, stmt, &c);
    let face = value(r, &c, "face", "a face").and_then(|atom| {
        let word = r.choice("face", atom, schema::SURVEY_FACES)?;
        Some((Face::from_word(word)?, atom.span()))
    });
    let standoff = match value(r, &c, "standoff", "a length") {
        Some(atom) => r
            .signed("standoff", atom, Dim::LENGTH, Sign::Positive)
            .map(|d| (d, atom.span())),
        None => {
            if c.get("standoff").is_none() {
                missing(
                    r,
                    stmt,
                    "standoff",
                    "add `standoff 4 m`: the distance from the surface",
                );
            }
            None
        }
    };
    let spacing = spacing(r, stmt, &c);
    let height = value(r, &c, "height", "a range `z0 .. z1`").and_then(|atom| {
        let i = r.interval("height", atom, Dim::LENGTH)?;
        Some((i.min, i.max, atom.span()))
    });
    let region = region(r, &c);
    let speed = value(r, &c, "speed", "a speed").and_then(|atom| {
        r.scalar("speed", atom, Dim::SPEED)
            .map(|v| (v, atom.span()))
    });
    let dwell = match value(r, &c, "dwell", "a duration") {
        Some(atom) => r.signed("dwell", atom, Dim::TIME, Sign::NonNegative),
        None if c.get("dwell").is_some() => None,
        None => Some(0.0),
    };
    // Optional clauses that were written but unreadable fail the survey (their diagnostics
    // are reported); absent ones take their defaults.
    let failed = |key: &str, read: bool| c.get(key).is_some() && !read;
    if failed("face", face.is_some())
        || failed("height", height.is_some())
        || failed("box", region.is_some())
        || failed("speed", speed.is_some())
    {
        return None;
    }
    Some(Survey {
        name: name?.0,
        span: stmt.span,
        target: target?,
        face,
        standoff_m: standoff?,
        spacing: spacing?,
        height_m: height,
        region,
        speed_mps: speed,
        dwell_s: dwell?,
    })
}

/// `of "obstacle"`: a name.
fn target(r: &mut Reader<'_>, stmt: &Statement, c: &Clauses<'_>) -> Option<(String, Span)> {
    let Some(atom) = value(r, c, "of", "the name of an obstacle") else {
        if c.get("of").is_none() {
            missing(
                r,
                stmt,
                "of",
                "add `of \"pier P1\"`: the obstacle to survey",
            );
        }
        return None;
    };
    match atom {
        Atom::Str(s) if !s.value.trim().is_empty() => Some((s.value.clone(), s.span)),
        other => {
            r.sink.push(CheckError::WrongValue {
                field: "of".to_string(),
                expected: "the name of an obstacle".to_string(),
                found: values::describe(other).to_string(),
                span: other.span(),
                help: "write `of \"pier P1\"`, the name of a `box` or `cylinder` of `obstacles`"
                    .to_string(),
            });
            None
        }
    }
}

/// `spacing s`, or `fov f overlap o` (exactly one of the two forms).
fn spacing(r: &mut Reader<'_>, stmt: &Statement, c: &Clauses<'_>) -> Option<Spacing> {
    let (given, fov, overlap) = (c.get("spacing"), c.get("fov"), c.get("overlap"));
    if given.is_some() {
        for (key, clause) in [("fov", fov), ("overlap", overlap)] {
            if let Some((word, _)) = clause {
                r.sink.push(CheckError::UnexpectedArgument {
                    item: "survey".to_string(),
                    found: format!("`{key}`"),
                    span: word.span,
                    help: "give either `spacing` or the camera's `fov` and `overlap`, not both"
                        .to_string(),
                });
            }
        }
        let atom = value(r, c, "spacing", "a length")?;
        let spacing_m = r.signed("spacing", atom, Dim::LENGTH, Sign::Positive)?;
        return Some(Spacing::Given {
            spacing_m,
            span: atom.span(),
        });
    }
    match (fov, overlap) {
        (None, None) => {
            missing(
                r,
                stmt,
                "spacing",
                "add `spacing 3 m`, or the camera's `fov 60 deg overlap 0.3`",
            );
            None
        }
        (None, Some(_)) => {
            missing(
                r,
                stmt,
                "fov",
                "add the camera's field of view, e.g. `fov 60 deg`",
            );
            None
        }
        (Some(_), None) => {
            missing(
                r,
                stmt,
                "overlap",
                "add the overlap of neighbouring images, e.g. `overlap 0.3`",
            );
            None
        }
        (Some(_), Some(_)) => {
            let fov_atom = value(r, c, "fov", "an angle");
            let overlap_atom = value(r, c, "overlap", "a fraction");
            let fov = fov_atom.and_then(|atom| {
                let x = r.scalar("fov", atom, Dim::ANGLE)?;
                within(
                    r,
                    "fov",
                    atom,
                    x,
                    x > 0.0 && x < PI,
                    "between 0 deg and 180 deg",
                )
            });
            let overlap = overlap_atom.and_then(|atom| {
                let x = r.scalar("overlap", atom, Dim::NONE)?;
                within(
                    r,
                    "overlap",
                    atom,
                    x,
                    (0.0..1.0).contains(&x),
                    "from 0 to less than 1",
                )
            });
            let span = fov_atom?.span().join(overlap_atom?.span());
            Some(Spacing::Camera {
                fov_rad: fov?,
                overlap: overlap?,
                span,
            })
        }
    }
}

/// [`Reader::within`] with the camera's help: what the spacing formula needs of its fields.
fn within(
    r: &mut Reader<'_>,
    field: &str,
    atom: &Atom,
    x: f64,
    ok: bool,
    requirement: &str,
) -> Option<f64> {
    let help = "spacing = 2 standoff tan(fov / 2) (1 - overlap): the field of view is an angle strictly between 0 and 180 deg, the overlap a fraction of the image below 1";
    r.within(field, atom, x, ok, requirement, help.to_string())
}

/// `in box (x, y, z) m .. (x, y, z) m`, as on a Venturi region.
fn region(r: &mut Reader<'_>, c: &Clauses<'_>) -> Option<(crate::ir::Aabb, Span)> {
    match (c.get("in"), c.get("box")) {
        (Some((_, atoms)), _) if !atoms.is_empty() => {
            r.sink.push(CheckError::UnexpectedArgument {
                item: "in".to_string(),
                found: values::describe(&atoms[0]).to_string(),
                span: atoms[0].span(),
                help: "write `in box (x, y, z) m .. (x, y, z) m`".to_string(),
            });
            None
        }
        (None, None) => None,
        (Some((word, _)), None) => {
            r.sink.push(CheckError::MissingField {
                item: "survey".to_string(),
                field: "box".to_string(),
                span: word.span,
                help: "write `in box (x, y, z) m .. (x, y, z) m`".to_string(),
            });
            None
        }
        (None, Some((word, _))) => {
            r.sink.push(CheckError::MissingField {
                item: "survey".to_string(),
                field: "in".to_string(),
                span: word.span,
                help: "write `in box (x, y, z) m .. (x, y, z) m`".to_string(),
            });
            None
        }
        (Some(_), Some(_)) => {
            let atom = value(r, c, "box", "a box")?;
            let (min, max) = r.box_corners("box", atom)?;
            match crate::check::environment::check_box(min, max) {
                Ok(b) => Some((b, atom.span())),
                Err(why) => {
                    r.sink.push(CheckError::OutOfDomain {
                        field: "box".to_string(),
                        requirement: "a box with a positive extent on every axis".to_string(),
                        value: r.text(atom.span()),
                        span: atom.span(),
                        help: format!("{why}: give the low corner first"),
                    });
                    None
                }
            }
        }
    }
}

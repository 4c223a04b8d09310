//! Reading the `vehicle` item: its kind and the fields of that kind.

use super::error::CheckError;
use super::fields;
use super::items::value;
use super::schema::{self, AIRSHIP_FIELDS, POINT_MASS_FIELDS, QUADROTOR_FIELDS};
use super::values::{Reader, Sign};
use crate::ir::{Airship, Interval, Quadrotor, Vehicle, VehicleKind};
use crate::span::Span;
use crate::syntax::ast::{Atom, Statement};
use crate::units::Dim;
use nalgebra::Vector3;
use std::collections::HashMap;

/// Where the vehicle's `endurance` and `thrust` values were written, for later labels.
#[derive(Debug, Clone, Copy, Default)]
pub struct VehicleSpans {
    pub endurance: Option<Span>,
    pub reserve: Option<Span>,
    pub thrust: Option<Span>,
}

/// The vehicle, and where some of its values were written.
pub fn vehicle(r: &mut Reader<'_>, stmt: &Statement) -> (Option<Vehicle>, VehicleSpans) {
    let c = fields::clauses_before_block(r, stmt, &[], 1);
    let name = fields::name(r, stmt, &c.positional);
    // `vehicle quadrotor { ... }` lacks the name, not the kind.
    let named = matches!(c.positional.first(), Some(Atom::Str(_)));
    let kind_atom = c.positional.get(usize::from(named)).copied();
    fields::no_more_positional(r, stmt, &c.positional, 1 + usize::from(named));
    let kind = match kind_atom {
        Some(atom) => r.choice("vehicle kind", atom, schema::VEHICLE_KINDS),
        None => {
            r.sink.push(CheckError::MissingField {
                item: "vehicle".to_string(),
                field: "kind".to_string(),
                span: stmt
                    .head
                    .span
                    .join(c.positional.first().map_or(stmt.head.span, |a| a.span())),
                help:
                    "write `vehicle \"name\" point_mass`, `quadrotor` or `airship` before the block"
                        .to_string(),
            });
            None
        }
    };
    let Some(kind) = kind else {
        return (None, VehicleSpans::default());
    };
    let allowed = match kind {
        "quadrotor" => QUADROTOR_FIELDS,
        "airship" => AIRSHIP_FIELDS,
        _ => POINT_MASS_FIELDS,
    };
    let other_kind = |field: &str| -> Option<CheckError> {
        let owners: Vec<&str> = [("quadrotor", QUADROTOR_FIELDS), ("airship", AIRSHIP_FIELDS)]
            .iter()
            .filter(|(_, f)| f.contains(&field))
            .map(|(k, _)| *k)
            .collect();
        (!owners.is_empty()).then(|| CheckError::FieldNotForKind {
            field: field.to_string(),
            kind: match kind {
                "airship" => "an airship vehicle".to_string(),
                other => format!("a {other} vehicle"),
            },
            owners: format!("{} vehicles", owners.join(" and ")),
            span: Span::default(),
            help: format!("remove it, or change the vehicle kind to `{}`", owners[0]),
        })
    };
    let Some(items) = fields::block_fields(r, stmt, allowed, &|f| {
        other_kind(f).map(|e| with_span(e, stmt, f))
    }) else {
        return (None, VehicleSpans::default());
    };
    let mut map: HashMap<&str, &Atom> = HashMap::new();
    for f in &items {
        if let Some(atom) = value(r, f, "vehicle", "a value") {
            map.insert(f.head.as_str(), atom);
        }
    }
    let mut b = VehicleBlock {
        map,
        head: stmt.head.span,
        kind,
        ok: true,
    };
    let endurance = b.optional(r, "endurance", Dim::TIME, Sign::Positive);
    let turnaround = b.optional(r, "turnaround", Dim::TIME, Sign::NonNegative);
    let reserve = b.optional(r, "reserve", Dim::TIME, Sign::NonNegative);
    if kind != "point_mass" {
        b.atom(r, "endurance");
    }
    let kind = match kind {
        "point_mass" => Some(VehicleKind::PointMass),
        "quadrotor" => {
            let mass = b.scalar(r, "mass", Dim::MASS, Sign::Positive);
            let arm = b.scalar(r, "arm", Dim::LENGTH, Sign::Positive);
            let inertia = b.vector(r, "inertia", Dim::INERTIA, Sign::Positive);
            let thrust = b.interval(r, "thrust", Dim::FORCE, true);
            (|| {
                Some(VehicleKind::Quadrotor(Quadrotor {
                    mass_kg: mass?,
                    inertia_kg_m2: inertia?,
                    arm_m: arm?,
                    thrust_n: thrust?,
                }))
            })()
        }
        _ => {
            // Read every field first, so that all their problems are reported.
            let volume = b.scalar(r, "volume", Dim::VOLUME, Sign::Positive);
            let mass = b.scalar(r, "mass", Dim::MASS, Sign::Positive);
            let added = b.vector(r, "added_mass_coefficients", Dim::NONE, Sign::NonNegative);
            let lift = b.scalar(r, "lift_coefficient", Dim::NONE, Sign::NonNegative);
            let drag = b.scalar(r, "drag_coefficient", Dim::NONE, Sign::NonNegative);
            let thrust = b.interval(r, "thrust", Dim::FORCE, true);
            let thrust_rate = b.interval(r, "thrust_rate", Dim::FORCE_RATE, false);
            let bank = b.interval(r, "bank", Dim::ANGLE, false);
            let bank_rate = b.interval(r, "bank_rate", Dim::ANGULAR_RATE, false);
            let attack = b.interval(r, "attack", Dim::ANGLE, false);
            let attack_rate = b.interval(r, "attack_rate", Dim::ANGULAR_RATE, false);
            (|| {
                Some(VehicleKind::Airship(Airship {
                    volume_m3: volume?,
                    mass_kg: mass?,
                    added_mass_coefficients: added?,
                    lift_coefficient: lift?,
                    drag_coefficient: drag?,
                    thrust_n: thrust?,
                    thrust_rate_n_per_s: thrust_rate?,
                    bank_rad: bank?,
                    bank_rate_radps: bank_rate?,
                    attack_rad: attack?,
                    attack_rate_radps: attack_rate?,
                }))
            })()
        }
    };
    let spans = VehicleSpans {
        endurance: b.map.get("endurance").map(|a| a.span()),
        reserve: b.map.get("reserve").map(|a| a.span()),
        thrust: b.map.get("thrust").map(|a| a.span()),
    };
    match (kind, name) {
        (Some(kind), Some((name, _))) if b.ok => (
            Some(Vehicle {
                name,
                kind,
                endurance_s: endurance,
                turnaround_s: turnaround.unwrap_or(0.0),
                reserve_s: reserve.unwrap_or(0.0),
                span: stmt.span,
            }),
            spans,
        ),
        _ => (None, spans),
    }
}

/// Puts the span of the offending field statement on a `FieldNotForKind`.
fn with_span(error: CheckError, stmt: &Statement, field: &str) -> CheckError {
    let span = stmt
        .block
        .as_ref()
        .and_then(|b| b.statements.iter().find(|s| s.head.text == field))
        .map_or(stmt.head.span, |s| s.head.span);
    match error {
        CheckError::FieldNotForKind {
            field,
            kind,
            owners,
            help,
            ..
        } => CheckError::FieldNotForKind {
            field,
            kind,
            owners,
            span,
            help,
        },
        other => other,
    }
}

/// The fields of one vehicle block by name. Reading a required field that is missing or wrong
/// reports it and clears `ok`.
struct VehicleBlock<'a> {
    map: HashMap<&'a str, &'a Atom>,
    /// The `vehicle` keyword, where missing fields are reported.
    head: Span,
    kind: &'a str,
    ok: bool,
}

impl<'a> VehicleBlock<'a> {
    /// The value of a required field, or a `missing_field` diagnostic.
    fn atom(&mut self, r: &mut Reader<'_>, field: &str) -> Option<&'a Atom> {
        let atom = self.map.get(field).copied();
        if atom.is_none() {
            self.ok = false;
            r.sink.push(CheckError::MissingField {
                item: format!("{} vehicle", self.kind),
                field: field.to_string(),
                span: self.head,
                help: format!("add `{field} ...` to the vehicle block (see docs/language.md)"),
            });
        }
        atom
    }

    fn read<T>(&mut self, value: Option<T>) -> Option<T> {
        self.ok &= value.is_some();
        value
    }

    /// An optional scalar: absent is `None` without a diagnostic.
    fn optional(&mut self, r: &mut Reader<'_>, field: &str, dim: Dim, sign: Sign) -> Option<f64> {
        let atom = *self.map.get(field)?;
        let x = r
            .scalar(field, atom, dim)
            .and_then(|x| r.check_sign(field, atom, x, sign));
        self.read(x)
    }

    fn scalar(&mut self, r: &mut Reader<'_>, field: &str, dim: Dim, sign: Sign) -> Option<f64> {
        let atom = self.atom(r, field)?;
        let x = r
            .scalar(field, atom, dim)
            .and_then(|x| r.check_sign(field, atom, x, sign));
        self.read(x)
    }

    /// A 3-vector whose every component has the required sign.
    fn vector(
        &mut self,
        r: &mut Reader<'_>,
        field: &str,
        dim: Dim,
        sign: Sign,
    ) -> Option<Vector3<f64>> {
        let atom = self.atom(r, field)?;
        let v = r.vector3(field, atom, dim).and_then(|v| {
            v.iter()
                .try_for_each(|x| r.check_sign(field, atom, *x, sign).map(|_| ()))
                .map(|()| v)
        });
        self.read(v)
    }

    /// A range; with `non_negative_low`, its low end must not be negative (thrust).
    fn interval(
        &mut self,
        r: &mut Reader<'_>,
        field: &str,
        dim: Dim,
        non_negative_low: bool,
    ) -> Option<Interval> {
        let atom = self.atom(r, field)?;
        let i = r.interval(field, atom, dim).and_then(|i| {
            if non_negative_low {
                r.check_sign(field, atom, i.min, Sign::NonNegative)?;
            }
            Some(i)
        });
        self.read(i)
    }
}

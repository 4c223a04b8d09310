//! Reading the `control rclf` item: weights, scale and operating points of the robust control
//! Lyapunov function controller (thesis 4.4, 4.5), and its defaults.

use super::error::CheckError;
use super::fields;
use super::items::value;
use super::schema;
use super::values::{fmt_num, Reader, Sign};
use crate::ir::{Control, ControlLaw, OperatingPoint, VehicleKind};
use crate::syntax::ast::Statement;
use crate::units::Dim;

/// Thesis defaults (4.31-4.33) for the 6-state kinematic controller, (4.61-4.62) for the
/// airship's 9-state one. The thesis gives no M for the airship: we extend (4.33) with 1e-3 on
/// the three actuator states.
pub fn default_control(kind: &VehicleKind) -> Control {
    match kind {
        VehicleKind::Airship(_) => Control {
            q_diag: vec![1e3, 1e3, 1e4, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0],
            r_scale: 1e4,
            m_diag: vec![0.1, 0.1, 0.1, 0.001, 1e5, 1e6, 1e-3, 1e-3, 1e-3],
            operating_points: Vec::new(),
            law: ControlLaw::default(),
        },
        _ => Control {
            q_diag: vec![100.0, 100.0, 1e4, 10.0, 10.0, 10.0],
            r_scale: 1e4,
            m_diag: vec![0.1, 0.1, 0.1, 0.001, 1e5, 1e6],
            operating_points: Vec::new(),
            law: ControlLaw::default(),
        },
    }
}

/// `control rclf { Q diag(...) R_scale x M diag(...) operating_point ... }`.
pub fn control(
    r: &mut Reader<'_>,
    stmt: &Statement,
    kind: Option<&VehicleKind>,
) -> Option<Control> {
    let c = fields::clauses_before_block(r, stmt, &[], 1);
    fields::no_more_positional(r, stmt, &c.positional, 1);
    let law = match c.positional.first() {
        Some(atom) => r.choice("controller", atom, schema::CONTROL_KINDS),
        None => {
            r.sink.push(CheckError::MissingField {
                item: "control".to_string(),
                field: "kind".to_string(),
                span: stmt.head.span,
                help: "write `control rclf { ... }`".to_string(),
            });
            None
        }
    };
    let items = fields::block_fields(r, stmt, schema::CONTROL_FIELDS, &|_| None)?;
    let n = kind.map_or(6, VehicleKind::control_state_len);
    let mut control =
        kind.map_or_else(|| default_control(&VehicleKind::PointMass), default_control);
    let mut ok = law.is_some() && kind.is_some();
    for f in items {
        let key = f.head.as_str();
        if key == "operating_point" {
            match operating_point(r, f) {
                Some(op) => control.operating_points.push(op),
                None => ok = false,
            }
            continue;
        }
        let Some(atom) = value(r, f, "control", "a value") else {
            ok = false;
            continue;
        };
        match key {
            "law" => match r.choice("law", atom, schema::CONTROL_LAWS) {
                Some("thesis") => control.law = ControlLaw::Thesis,
                Some(_) => control.law = ControlLaw::Product,
                None => ok = false,
            },
            "R_scale" => match r.signed(key, atom, Dim::NONE, Sign::Positive) {
                Some(x) => control.r_scale = x,
                None => ok = false,
            },
            _ => match r.diag(key, atom, n) {
                Some(d) if d.iter().all(|x| *x >= 0.0) => {
                    if key == "Q" {
                        control.q_diag = d;
                    } else {
                        control.m_diag = d;
                    }
                }
                Some(d) => {
                    let bad = d.iter().copied().find(|x| *x < 0.0).unwrap_or(0.0);
                    r.sink.push(CheckError::OutOfDomain {
                        field: key.to_string(),
                        requirement: "positive semi-definite".to_string(),
                        value: format!("a diagonal entry {}", fmt_num(bad)),
                        span: atom.span(),
                        help: format!("every diagonal entry of `{key}` must be zero or more"),
                    });
                    ok = false;
                }
                None => ok = false,
            },
        }
    }
    ok.then_some(control)
}

fn operating_point(r: &mut Reader<'_>, stmt: &Statement) -> Option<OperatingPoint> {
    let c = fields::clauses(r, stmt, schema::OPERATING_POINT_KEYS, 0);
    fields::no_more_positional(r, stmt, &c.positional, 0);
    let parts = super::places::attitude(r, stmt, &c, true)?;
    Some(OperatingPoint {
        path_angle_rad: parts.path_angle_rad,
        heading_rad: parts.heading_rad,
        speed_mps: parts.speed_mps,
        span: stmt.span,
    })
}

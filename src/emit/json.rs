//! The `missionc.plan/1` document: field names, SI units and radians as in
//! `docs/plan-format.md`. The types here borrow from the [`Plan`]; only this module knows the
//! JSON layout.

use super::EmitError;
use crate::ir::{TrajectoryMethod, VehicleKind};
use crate::plan::compile::{NodeRole, Plan};
use crate::plan::{Sample, Trajectory};
use nalgebra::DMatrix;
use serde::ser::Error as _;
use serde::{Serialize, Serializer};

/// The schema identifier written in every plan.
pub const SCHEMA: &str = "missionc.plan/1";

/// A number that refuses to be serialised unless finite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Real(pub f64);

impl Serialize for Real {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        if self.0.is_finite() {
            s.serialize_f64(self.0)
        } else {
            Err(S::Error::custom(NON_FINITE))
        }
    }
}

const NON_FINITE: &str = "non-finite number";

fn rows(m: &DMatrix<f64>) -> Vec<Vec<Real>> {
    m.row_iter()
        .map(|r| r.iter().copied().map(Real).collect())
        .collect()
}

#[derive(Serialize)]
struct Document<'a> {
    schema: &'static str,
    mission: &'a str,
    vehicle: Vehicle<'a>,
    nodes: Vec<Node<'a>>,
    /// `null` where no trajectory connects the pair (a forbidden arc).
    travel_time_s: Vec<Vec<Option<Real>>>,
    tours: Vec<Tour<'a>>,
    #[serde(skip_serializing_if = "Option::is_none", serialize_with = "present")]
    reference: Option<Reference>,
    total_flight_time_s: Real,
    controller: Controller,
    supervision: Supervision,
}

#[derive(Serialize)]
struct Vehicle<'a> {
    name: &'a str,
    kind: &'static str,
    endurance_s: Option<Real>,
}

#[derive(Serialize)]
struct Node<'a> {
    name: &'a str,
    kind: &'static str,
    position_m: [Real; 3],
    path_angle_rad: Real,
    heading_rad: Real,
    speed_mps: Real,
    dwell_s: Real,
}

#[derive(Serialize)]
struct Tour<'a> {
    nodes: Vec<&'a str>,
    flight_time_s: Real,
    legs: Vec<Leg<'a>>,
}

#[derive(Serialize)]
struct Leg<'a> {
    from: &'a str,
    to: &'a str,
    start_s: Real,
    duration_s: Real,
    method: &'static str,
    samples: Vec<JsonSample>,
}

#[derive(Serialize)]
struct Reference {
    duration_s: Real,
    samples: Vec<JsonSample>,
}

#[derive(Serialize)]
struct JsonSample {
    t_s: Real,
    position_m: [Real; 3],
    path_angle_rad: Real,
    heading_rad: Real,
    speed_mps: Real,
    control: [Real; 3],
}

#[derive(Serialize)]
struct Controller {
    kind: &'static str,
    #[serde(rename = "Q")]
    q: Vec<Vec<Real>>,
    #[serde(rename = "R")]
    r: Vec<Vec<Real>>,
    #[serde(rename = "M")]
    m: Vec<Vec<Real>>,
    operating_points: Vec<OperatingPoint>,
}

#[derive(Serialize)]
struct OperatingPoint {
    path_angle_rad: Real,
    heading_rad: Real,
    speed_mps: Real,
    #[serde(rename = "P")]
    p: Vec<Vec<Real>>,
}

#[derive(Serialize)]
struct Supervision {
    period_s: Real,
    position_tolerance_m: Real,
    arrival_tolerance_s: Real,
}

/// An option written as its content (it is skipped when absent): serde_path_to_error follows
/// the path into it, where `serialize_some` would stop the path at the field.
fn present<S: Serializer, T: Serialize>(value: &Option<T>, s: S) -> Result<S::Ok, S::Error> {
    match value {
        Some(v) => v.serialize(s),
        None => s.serialize_none(),
    }
}

fn samples(t: &Trajectory) -> Vec<JsonSample> {
    t.samples.iter().map(sample).collect()
}

fn sample(s: &Sample) -> JsonSample {
    let p = &s.position_m;
    JsonSample {
        t_s: Real(s.t_s),
        position_m: [Real(p.x), Real(p.y), Real(p.z)],
        path_angle_rad: Real(s.path_angle_rad),
        heading_rad: Real(s.heading_rad),
        speed_mps: Real(s.speed_mps),
        control: [Real(s.control.x), Real(s.control.y), Real(s.control.z)],
    }
}

fn document(plan: &Plan) -> Document<'_> {
    let name = |i: usize| plan.nodes.get(i).map_or("", |n| n.name.as_str());
    let c = &plan.controller;
    Document {
        schema: SCHEMA,
        mission: &plan.mission,
        vehicle: Vehicle {
            name: &plan.vehicle.name,
            kind: match plan.vehicle.kind {
                VehicleKind::PointMass => "point_mass",
                VehicleKind::Quadrotor(_) => "quadrotor",
                VehicleKind::Airship(_) => "airship",
            },
            endurance_s: plan.vehicle.endurance_s.map(Real),
        },
        nodes: plan
            .nodes
            .iter()
            .map(|n| {
                let p = &n.config.position_m;
                Node {
                    name: &n.name,
                    kind: match n.role {
                        NodeRole::Base => "base",
                        NodeRole::Inspect => "inspect",
                        NodeRole::Waypoint => "waypoint",
                    },
                    position_m: [Real(p.x), Real(p.y), Real(p.z)],
                    path_angle_rad: Real(n.config.path_angle_rad),
                    heading_rad: Real(n.config.heading_rad),
                    speed_mps: Real(n.config.speed_mps),
                    dwell_s: Real(n.dwell_s),
                }
            })
            .collect(),
        travel_time_s: plan
            .travel_time_s
            .iter()
            .map(|r| r.iter().map(|x| x.map(Real)).collect())
            .collect(),
        tours: plan
            .tours
            .iter()
            .map(|t| Tour {
                nodes: t.nodes.iter().map(|&i| name(i)).collect(),
                flight_time_s: Real(t.flight_time_s),
                legs: t
                    .legs
                    .iter()
                    .map(|l| Leg {
                        from: name(l.from),
                        to: name(l.to),
                        start_s: Real(l.start_s),
                        duration_s: Real(l.trajectory.duration_s()),
                        method: match l.method {
                            TrajectoryMethod::Optimal => "optimal",
                            TrajectoryMethod::Fast => "fast",
                        },
                        samples: samples(&l.trajectory),
                    })
                    .collect(),
            })
            .collect(),
        reference: plan.reference.as_ref().map(|r| Reference {
            duration_s: Real(r.duration_s()),
            samples: samples(r),
        }),
        total_flight_time_s: Real(plan.total_flight_time_s()),
        controller: Controller {
            kind: "rclf",
            q: rows(&c.q),
            r: rows(&c.r),
            m: rows(&c.m),
            operating_points: c
                .operating_points
                .iter()
                .map(|o| OperatingPoint {
                    path_angle_rad: Real(o.path_angle_rad),
                    heading_rad: Real(o.heading_rad),
                    speed_mps: Real(o.speed_mps),
                    p: rows(&o.p),
                })
                .collect(),
        },
        supervision: Supervision {
            period_s: Real(plan.supervision.period_s),
            position_tolerance_m: Real(plan.supervision.position_tolerance_m),
            arrival_tolerance_s: Real(plan.supervision.arrival_tolerance_s),
        },
    }
}

/// Serialises the plan; a non-finite number is reported with the path of its field.
pub fn to_string(plan: &Plan) -> Result<String, EmitError> {
    let doc = document(plan);
    let mut out = Vec::new();
    let mut ser = serde_json::Serializer::pretty(&mut out);
    match serde_path_to_error::serialize(&doc, &mut ser) {
        Ok(()) => {}
        Err(e) => {
            let path = e.path().to_string();
            let inner = e.into_inner();
            return Err(if inner.to_string().contains(NON_FINITE) {
                EmitError::NonFinite { path }
            } else {
                EmitError::Serialise(inner.to_string())
            });
        }
    }
    let mut text = String::from_utf8(out).map_err(|e| EmitError::Serialise(e.to_string()))?;
    text.push('\n');
    Ok(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plan_of(source: &str) -> Plan {
        let mission = crate::check_source(source).mission.expect("checks");
        crate::plan::compile(&mission).expect("compiles")
    }

    #[test]
    fn a_track_plan_has_its_reference_and_gains() {
        let plan = plan_of(include_str!("../../missions/tracking-curved.mission"));
        let text = to_string(&plan).expect("finite");
        let v: serde_json::Value = serde_json::from_str(&text).expect("valid JSON");
        assert_eq!(v["schema"], SCHEMA);
        assert_eq!(v["tours"].as_array().map(Vec::len), Some(0));
        let samples = v["reference"]["samples"].as_array().expect("samples");
        // 0..1200 s every second, the end included; segment starts fall on whole seconds.
        assert_eq!(samples.len(), 1201);
        assert_eq!(
            v["controller"]["operating_points"].as_array().map(Vec::len),
            Some(4)
        );
        // P1 of (4.35), entry P11 ~ 211.56.
        let p11 = v["controller"]["operating_points"][0]["P"][0][0]
            .as_f64()
            .expect("P11");
        assert!((p11 - 211.56).abs() < 0.01, "P11 = {p11}");
        // Byte-identical on a second run.
        assert_eq!(
            to_string(&plan_of(include_str!(
                "../../missions/tracking-curved.mission"
            )))
            .ok(),
            Some(text)
        );
    }

    #[test]
    fn a_non_finite_number_is_an_error_naming_its_field() {
        let mut plan = plan_of(include_str!("../../missions/tracking-line.mission"));
        if let Some(r) = plan.reference.as_mut() {
            r.samples[3].speed_mps = f64::NAN;
        }
        let e = to_string(&plan).expect_err("NaN is refused");
        assert_eq!(
            e,
            EmitError::NonFinite {
                path: "reference.samples[3].speed_mps".into()
            }
        );
    }
}

//! The `missionc.plan/1` document: field names, SI units and radians as in
//! `docs/plan-format.md`. The types here are the document: they are serialised to write a plan,
//! deserialised to read one back (`emit::read`), and their JSON Schema is generated from them
//! (`emit::schema`, committed as `schema/plan.schema.json`). Only this module knows the layout.

use super::EmitError;
use crate::ir::{digest, TrajectoryMethod, VehicleKind};
use crate::plan::compile::{NodeRole, Plan};
use crate::plan::{Sample, Trajectory};
use nalgebra::DMatrix;
use schemars::JsonSchema;
use serde::ser::Error as _;
use serde::{Deserialize, Serialize, Serializer};

/// The schema identifier written in every plan.
pub const SCHEMA: &str = "missionc.plan/1";

/// A number that refuses to be serialised unless finite. (Reading needs no such guard: JSON
/// has no NaN or infinity, and serde_json refuses a literal that overflows `f64`.)
#[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize, JsonSchema)]
#[schemars(description = "A finite number (a plan never holds NaN or infinity).")]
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

pub(crate) const NON_FINITE: &str = "non-finite number";

/// A matrix as its rows.
pub type Rows = Vec<Vec<Real>>;

fn rows(m: &DMatrix<f64>) -> Rows {
    m.row_iter()
        .map(|r| r.iter().copied().map(Real).collect())
        .collect()
}

/// A compiled plan (`docs/plan-format.md`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(title = "missionc.plan/1")]
pub struct Document {
    /// Always `missionc.plan/1`.
    #[schemars(extend("const" = "missionc.plan/1"))]
    pub schema: String,
    /// The mission's name.
    pub mission: String,
    /// The digest of the checked mission the plan was compiled from: a reader refuses the plan
    /// for any other version of the mission.
    pub mission_digest: MissionDigest,
    pub vehicle: Vehicle,
    /// The base first, then the mission's points as written.
    pub nodes: Vec<Node>,
    /// Rows = from, columns = to, in `nodes` order; `null` where no trajectory connects the
    /// pair (a forbidden arc).
    pub travel_time_s: Vec<Vec<Option<Real>>>,
    /// Empty for a track mission.
    pub tours: Vec<Tour>,
    /// A track mission's reference (absent otherwise).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "present"
    )]
    pub reference: Option<Reference>,
    pub total_flight_time_s: Real,
    pub controller: Controller,
    pub supervision: Supervision,
}

/// SHA-256 of the canonical form of the checked mission (`docs/plan-format.md`, "Bound to its
/// mission"), whole and by section, each 64 lower-case hexadecimal digits.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MissionDigest {
    #[schemars(pattern(HEX_64))]
    pub sha256: String,
    pub sections: DigestSections,
}

const HEX_64: &str = "^[0-9a-f]{64}$";

/// The digest of each section of the mission (`ir::digest::Section`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DigestSections {
    #[schemars(pattern(HEX_64))]
    pub name: String,
    #[schemars(pattern(HEX_64))]
    pub origin: String,
    #[schemars(pattern(HEX_64))]
    pub vehicle: String,
    #[schemars(pattern(HEX_64))]
    pub limits: String,
    #[schemars(pattern(HEX_64))]
    pub wind: String,
    /// The obstacles and the clearance.
    #[schemars(pattern(HEX_64))]
    pub obstacles: String,
    /// The base and the inspection points, waypoints or track.
    #[schemars(pattern(HEX_64))]
    pub points: String,
    #[schemars(pattern(HEX_64))]
    pub supervision: String,
    #[schemars(pattern(HEX_64))]
    pub planner: String,
    #[schemars(pattern(HEX_64))]
    pub control: String,
}

impl DigestSections {
    /// The digests in `ir::digest::Section::ALL` order.
    pub fn in_order(&self) -> [&str; 10] {
        [
            &self.name,
            &self.origin,
            &self.vehicle,
            &self.limits,
            &self.wind,
            &self.obstacles,
            &self.points,
            &self.supervision,
            &self.planner,
            &self.control,
        ]
    }
}

fn digest_doc(d: &digest::MissionDigest) -> MissionDigest {
    let [name, origin, vehicle, limits, wind, obstacles, points, supervision, planner, control] =
        d.sections.map(|s| digest::to_hex(&s));
    MissionDigest {
        sha256: digest::to_hex(&d.whole),
        sections: DigestSections {
            name,
            origin,
            vehicle,
            limits,
            wind,
            obstacles,
            points,
            supervision,
            planner,
            control,
        },
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum VehicleKindTag {
    PointMass,
    Quadrotor,
    Airship,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Vehicle {
    pub name: String,
    pub kind: VehicleKindTag,
    /// `null` when the mission gives none.
    pub endurance_s: Option<Real>,
    /// The battery reserve no tour may use (`vehicle { reserve }`, 0 by default): each tour's
    /// `flight_time_s` is at most `endurance_s - reserve_s`. Absent reads as 0.
    #[serde(default)]
    pub reserve_s: Real,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum NodeKind {
    Base,
    Inspect,
    Waypoint,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Node {
    pub name: String,
    pub kind: NodeKind,
    pub position_m: [Real; 3],
    pub path_angle_rad: Real,
    pub heading_rad: Real,
    pub speed_mps: Real,
    pub dwell_s: Real,
    /// The vehicle stops here (a quadrotor's base and points on an inspection mission): it
    /// arrives stopped, yaws to `heading_rad` (where it looks), dwells and yaws to leave;
    /// `speed_mps` and `path_angle_rad` are then not flown. Absent reads as `false`.
    #[serde(default)]
    pub hover: bool,
    /// How a vehicle that cannot hover flies the dwell: whole orbits of a ground-fixed circle
    /// from the point back to it, `duration_s` in all (the time the tour gives the point).
    /// `orbits` 0 is a pass: an airship's dwell shorter than half an orbit, flown through the
    /// point (`duration_s` 0). Absent for a hovering vehicle and a node without dwell.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub loiter: Option<Loiter>,
    /// The time the tour gives a vehicle that stops here to acquire the point (within the
    /// point tolerance, still, facing `heading_rad`) before its dwell, s: counted in the
    /// tour's `flight_time_s`. Absent reads as 0 (the base, waypoints, a vehicle that flies
    /// through).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub acquire_s: Real,
}

/// Whether a real is zero (an `acquire_s` left out of the file: the planner's constant or 0).
fn is_zero(x: &Real) -> bool {
    x.0.abs() < f64::MIN_POSITIVE
}

/// A planned loiter (`plan::loiter`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Loiter {
    pub centre_m: [Real; 3],
    pub radius_m: Real,
    /// Seen from above: counter-clockwise (to the left) or clockwise.
    pub direction: LoiterDirection,
    pub orbits: u32,
    pub airspeed_mps: Real,
    /// The horizontal wind it was planned in.
    pub wind_mps: [Real; 3],
    pub duration_s: Real,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum LoiterDirection {
    CounterClockwise,
    Clockwise,
}

impl Loiter {
    pub fn of(l: &crate::plan::loiter::Loiter) -> Self {
        let v = |x: &nalgebra::Vector3<f64>| [Real(x.x), Real(x.y), Real(x.z)];
        Loiter {
            centre_m: v(&l.centre_m),
            radius_m: Real(l.radius_m),
            direction: if l.counter_clockwise {
                LoiterDirection::CounterClockwise
            } else {
                LoiterDirection::Clockwise
            },
            orbits: u32::try_from(l.orbits).unwrap_or(u32::MAX),
            airspeed_mps: Real(l.airspeed_mps),
            wind_mps: v(&l.wind_mps),
            duration_s: Real(l.duration_s),
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Tour {
    /// Node names in visiting order.
    pub nodes: Vec<String>,
    /// Travel plus dwell, s.
    pub flight_time_s: Real,
    pub legs: Vec<Leg>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    Optimal,
    Fast,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Leg {
    pub from: String,
    pub to: String,
    /// Mission time of the leg's start, s (after its departure yaw).
    pub start_s: Real,
    /// Time yawed on the spot at `from` before the leg starts, s: a hovering vehicle leaving
    /// a point it could not leave with the point's heading (0 otherwise; absent reads as 0).
    #[serde(default)]
    pub departure_yaw_s: Real,
    /// Time yawed on the spot at `to` after the leg, before the dwell, s: a vehicle that stops
    /// at its points turning from the last sample's heading to the point's (0 otherwise;
    /// absent reads as 0).
    #[serde(default)]
    pub arrival_yaw_s: Real,
    pub duration_s: Real,
    pub method: Method,
    /// Sample times start at 0 at the leg's start.
    pub samples: Vec<JsonSample>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Reference {
    pub duration_s: Real,
    pub samples: Vec<JsonSample>,
}

/// A state of the kinematic model (thesis 4.24) and the control applied from it on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct JsonSample {
    pub t_s: Real,
    pub position_m: [Real; 3],
    pub path_angle_rad: Real,
    pub heading_rad: Real,
    pub speed_mps: Real,
    /// `[path-angle rate (rad/s), heading rate (rad/s), airspeed rate (m/s^2)]`.
    pub control: [Real; 3],
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ControllerKind {
    Rclf,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Controller {
    pub kind: ControllerKind,
    #[serde(rename = "Q")]
    pub q: Rows,
    #[serde(rename = "R")]
    pub r: Rows,
    #[serde(rename = "M")]
    pub m: Rows,
    pub operating_points: Vec<OperatingPoint>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct OperatingPoint {
    pub path_angle_rad: Real,
    pub heading_rad: Real,
    pub speed_mps: Real,
    #[serde(rename = "P")]
    pub p: Rows,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Supervision {
    pub period_s: Real,
    pub position_tolerance_m: Real,
    pub arrival_tolerance_s: Real,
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

pub(crate) fn vehicle_kind(kind: &VehicleKind) -> VehicleKindTag {
    match kind {
        VehicleKind::PointMass => VehicleKindTag::PointMass,
        VehicleKind::Quadrotor(_) => VehicleKindTag::Quadrotor,
        VehicleKind::Airship(_) => VehicleKindTag::Airship,
    }
}

pub(crate) fn node_kind(role: NodeRole) -> NodeKind {
    match role {
        NodeRole::Base => NodeKind::Base,
        NodeRole::Inspect => NodeKind::Inspect,
        NodeRole::Waypoint => NodeKind::Waypoint,
    }
}

/// The document of a plan.
pub fn document(plan: &Plan) -> Document {
    let name = |i: usize| {
        plan.nodes
            .get(i)
            .map_or("", |n| n.name.as_str())
            .to_string()
    };
    let c = &plan.controller;
    Document {
        schema: SCHEMA.to_string(),
        mission: plan.mission.clone(),
        mission_digest: digest_doc(&plan.mission_digest),
        vehicle: Vehicle {
            name: plan.vehicle.name.clone(),
            kind: vehicle_kind(&plan.vehicle.kind),
            endurance_s: plan.vehicle.endurance_s.map(Real),
            reserve_s: Real(plan.vehicle.reserve_s),
        },
        nodes: plan
            .nodes
            .iter()
            .map(|n| {
                let p = &n.config.position_m;
                Node {
                    name: n.name.clone(),
                    kind: node_kind(n.role),
                    position_m: [Real(p.x), Real(p.y), Real(p.z)],
                    path_angle_rad: Real(n.config.path_angle_rad),
                    heading_rad: Real(n.config.heading_rad),
                    speed_mps: Real(n.config.speed_mps),
                    dwell_s: Real(n.dwell_s),
                    hover: plan.stops() && n.role != NodeRole::Waypoint,
                    loiter: n.loiter.as_ref().map(Loiter::of),
                    acquire_s: Real(n.acquire_s),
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
                        departure_yaw_s: Real(l.departure_yaw_s),
                        arrival_yaw_s: Real(l.arrival_yaw_s),
                        duration_s: Real(l.trajectory.duration_s()),
                        method: match l.method {
                            TrajectoryMethod::Optimal => Method::Optimal,
                            TrajectoryMethod::Fast => Method::Fast,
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
            kind: ControllerKind::Rclf,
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

/// Any document as pretty JSON, newline-terminated; a non-finite number is reported with the
/// path of its field (every writer of `emit` that produces JSON goes through here).
pub(crate) fn pretty<T: Serialize>(doc: &T) -> Result<String, EmitError> {
    let mut out = Vec::new();
    let mut ser = serde_json::Serializer::pretty(&mut out);
    if let Err(e) = serde_path_to_error::serialize(doc, &mut ser) {
        let path = e.path().to_string();
        let inner = e.into_inner();
        return Err(if inner.to_string().contains(NON_FINITE) {
            EmitError::NonFinite { path }
        } else {
            EmitError::Serialise(inner.to_string())
        });
    }
    let mut text = String::from_utf8(out).map_err(|e| EmitError::Serialise(e.to_string()))?;
    text.push('\n');
    Ok(text)
}

/// Fails as [`to_string`] would on a non-finite number, writing nothing (for the formats that
/// write only part of the plan, so that a NaN they would skip is still caught).
pub(crate) fn check_finite(plan: &Plan) -> Result<(), EmitError> {
    let mut ser = serde_json::Serializer::new(std::io::sink());
    serde_path_to_error::serialize(&document(plan), &mut ser).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        if inner.to_string().contains(NON_FINITE) {
            EmitError::NonFinite { path }
        } else {
            EmitError::Serialise(inner.to_string())
        }
    })
}

/// Serialises the plan; a non-finite number is reported with the path of its field.
pub fn to_string(plan: &Plan) -> Result<String, EmitError> {
    pretty(&document(plan))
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

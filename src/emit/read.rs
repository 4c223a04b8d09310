//! Reading a `missionc.plan/1` document back into the [`Plan`] it was written from (for
//! `missionc sim FILE --plan PLAN.json`). The vehicle and the supervision come from the
//! mission; everything else from the document, checked in this order, each failure its own
//! diagnostic:
//!
//! 1. JSON at all (`emit::not_json`), then its `schema` (`emit::wrong_schema`);
//! 2. the document's shape, with the path of the first wrong field (`emit::invalid_plan`);
//! 3. the mission's name (`emit::other_mission`), then its digest: the plan is of this version
//!    of the mission (`emit::mission_changed`, saying what changed; `emit::binding`);
//! 4. the nodes: the mission's base and points in order, same kinds, configurations and
//!    dwells (`emit::node_mismatch`), and every name a tour or leg uses is one of them;
//! 5. the trajectories: at least two samples, times from 0 strictly increasing, `duration_s`
//!    the last time (`emit::malformed_trajectory`); legs chaining their tour's nodes, a
//!    reference exactly for a track mission, the mission's vehicle kind, square gains of the
//!    size of the mission's law (`emit::invalid_plan`);
//! 6. the plan flies as planned: gains, tour times and endurance, every leg by
//!    `plan::trajectory::verify`, a track's reference (`emit::verify`, its own codes).
//!
//! Numbers read back exactly (serde_json's `float_roundtrip`), so a plan written and read
//! again is equal to the original.

use super::json::{self, Document, JsonSample, Method, Real, Rows, SCHEMA};
use super::EmitError;
use crate::ir::{Mission, Node as IrNode, Task, TrajectoryMethod};
use crate::plan::compile::{ControllerPlan, Leg, NodeRole, OperatingGain, Plan, PlanNode, Tour};
use crate::plan::{Sample, Trajectory};
use nalgebra::{DMatrix, Vector3};

/// Reads a plan of `mission` (module doc).
pub fn read_plan(text: &str, mission: &Mission) -> Result<Plan, EmitError> {
    let value: serde_json::Value = serde_json::from_str(text).map_err(|e| EmitError::NotJson {
        message: e.to_string(),
    })?;
    match value.get("schema") {
        Some(serde_json::Value::String(s)) if s == SCHEMA => {}
        Some(serde_json::Value::String(s)) => {
            return Err(EmitError::WrongSchema {
                found: format!("\"{s}\""),
            })
        }
        Some(other) => {
            return Err(EmitError::WrongSchema {
                found: format!("`{other}`"),
            })
        }
        None => {
            return Err(EmitError::WrongSchema {
                found: "missing".into(),
            })
        }
    }
    let doc: Document =
        serde_path_to_error::deserialize(value).map_err(|e| EmitError::InvalidPlan {
            path: e.path().to_string(),
            message: e.inner().to_string(),
        })?;
    if doc.mission != mission.name {
        return Err(EmitError::OtherMission {
            plan: doc.mission,
            mission: mission.name.clone(),
            span: super::mission_head(mission),
        });
    }
    let mission_digest = super::binding::check(&doc, mission)?;
    let kind = json::vehicle_kind(&mission.vehicle.kind);
    if doc.vehicle.kind != kind {
        return Err(invalid(
            "vehicle.kind",
            format!(
                "the plan is for a {:?} vehicle, the mission's is a {:?}",
                doc.vehicle.kind, kind
            ),
        ));
    }
    let nodes = nodes(&doc, mission)?;
    let index = |name: &str, path: String| {
        nodes
            .iter()
            .position(|n| n.name == name)
            .ok_or_else(|| EmitError::NodeMismatch {
                message: format!("`{path}` names `{name}`, which is not a node of the mission"),
                span: None,
            })
    };
    let n = nodes.len();
    if doc.travel_time_s.len() != n || doc.travel_time_s.iter().any(|r| r.len() != n) {
        return Err(invalid(
            "travel_time_s",
            format!("expected a {n} x {n} matrix"),
        ));
    }
    let mut tours = Vec::with_capacity(doc.tours.len());
    for (k, t) in doc.tours.iter().enumerate() {
        let order = t
            .nodes
            .iter()
            .enumerate()
            .map(|(i, name)| index(name, format!("tours[{k}].nodes[{i}]")))
            .collect::<Result<Vec<_>, _>>()?;
        if t.legs.len() + 1 != order.len() {
            return Err(invalid(
                &format!("tours[{k}].legs"),
                format!("{} legs for {} nodes", t.legs.len(), order.len()),
            ));
        }
        let mut legs = Vec::with_capacity(t.legs.len());
        for (l, leg) in t.legs.iter().enumerate() {
            let path = format!("tours[{k}].legs[{l}]");
            let from = index(&leg.from, format!("{path}.from"))?;
            let to = index(&leg.to, format!("{path}.to"))?;
            if (from, to) != (order[l], order[l + 1]) {
                return Err(invalid(
                    &path,
                    format!(
                        "the leg `{}` -> `{}` is not the tour's step `{}` -> `{}`",
                        leg.from,
                        leg.to,
                        nodes[order[l]].name,
                        nodes[order[l + 1]].name
                    ),
                ));
            }
            let yaw = leg.departure_yaw_s.0;
            if yaw < 0.0 || (yaw > 0.0 && !crate::plan::hover::hovers(mission)) {
                return Err(invalid(
                    &format!("{path}.departure_yaw_s"),
                    format!(
                        "a yaw on the spot of {yaw} s: only a hovering vehicle yaws before a \
                         leg, never for a negative time"
                    ),
                ));
            }
            let arrival = leg.arrival_yaw_s.0;
            if arrival < 0.0 || (arrival > 0.0 && !crate::plan::hover::stops(mission)) {
                return Err(invalid(
                    &format!("{path}.arrival_yaw_s"),
                    format!(
                        "a yaw on the spot of {arrival} s after the leg: only a vehicle that \
                         stops at its points yaws there, never for a negative time"
                    ),
                ));
            }
            legs.push(Leg {
                from,
                to,
                start_s: leg.start_s.0,
                departure_yaw_s: leg.departure_yaw_s.0,
                arrival_yaw_s: arrival,
                method: match leg.method {
                    Method::Optimal => TrajectoryMethod::Optimal,
                    Method::Fast => TrajectoryMethod::Fast,
                },
                trajectory: trajectory(&leg.samples, leg.duration_s, &path)?,
            });
        }
        // Every tour leaves the base; an inspection tour comes back to it.
        let inspect = matches!(mission.task, Task::Inspect(_));
        if order.first() != Some(&0) || (inspect && order.last() != Some(&0)) || order.len() < 2 {
            return Err(invalid(
                &format!("tours[{k}].nodes"),
                format!(
                    "a tour must start{} at the base `{}`",
                    if inspect { " and end" } else { "" },
                    nodes[0].name
                ),
            ));
        }
        tours.push(Tour {
            nodes: order,
            legs,
            flight_time_s: t.flight_time_s.0,
        });
    }
    // Every point of the mission is flown to exactly once (the base excepted).
    if !matches!(mission.task, Task::Track(_)) {
        let mut visits = vec![0usize; n];
        for t in &tours {
            for &i in t.nodes.iter().filter(|&&i| i != 0) {
                visits[i] += 1;
            }
        }
        if let Some(i) = (1..n).find(|&i| visits[i] != 1) {
            return Err(invalid(
                "tours",
                format!(
                    "the point `{}` is visited {} times; every point exactly once",
                    nodes[i].name, visits[i]
                ),
            ));
        }
    }
    let track = matches!(mission.task, Task::Track(_));
    let reference = match (&doc.reference, track) {
        (Some(r), true) if doc.tours.is_empty() => {
            Some(trajectory(&r.samples, r.duration_s, "reference")?)
        }
        (_, true) => {
            return Err(invalid(
                "reference",
                "a track mission's plan has a reference and no tours".into(),
            ))
        }
        (None, false) => None,
        (Some(_), false) => {
            return Err(invalid(
                "reference",
                "only a track mission's plan has a reference".into(),
            ))
        }
    };
    let plan = Plan {
        mission: doc.mission.clone(),
        mission_digest,
        vehicle: mission.vehicle.clone(),
        nodes,
        travel_time_s: doc
            .travel_time_s
            .iter()
            .map(|r| r.iter().map(|x| x.map(|x| x.0)).collect())
            .collect(),
        tours,
        reference,
        controller: controller(&doc.controller, gain_size(mission))?,
        supervision: mission.supervision,
    };
    super::verify::verify(&plan, mission, doc.total_flight_time_s.0)?;
    Ok(plan)
}

fn invalid(path: &str, message: String) -> EmitError {
    EmitError::InvalidPlan {
        path: path.to_string(),
        message,
    }
}

/// Equal up to the rounding of a unit conversion (1e-9 relative: 0.1 um on 100 m), far below
/// any edit of the mission; and up to the rounding of a sum of a few hundred times recomputed
/// in the planner's order (~1e-13 relative): 1 us on 1000 s.
pub(super) fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()))
}

/// Two loiters equal to the reader's rounding ([`same`]).
fn same_loiter(a: Option<&json::Loiter>, b: Option<&json::Loiter>) -> bool {
    match (a, b) {
        (None, None) => true,
        (Some(a), Some(b)) => {
            let v = |x: &[Real; 3], y: &[Real; 3]| (0..3).all(|k| same(x[k].0, y[k].0));
            v(&a.centre_m, &b.centre_m)
                && same(a.radius_m.0, b.radius_m.0)
                && a.direction == b.direction
                && a.orbits == b.orbits
                && same(a.airspeed_mps.0, b.airspeed_mps.0)
                && v(&a.wind_mps, &b.wind_mps)
                && same(a.duration_s.0, b.duration_s.0)
        }
        _ => false,
    }
}

/// The plan's nodes, checked against the mission's (module doc, 4).
fn nodes(doc: &Document, mission: &Mission) -> Result<Vec<PlanNode>, EmitError> {
    let mut expected: Vec<(&IrNode, NodeRole)> = vec![(&mission.base, NodeRole::Base)];
    match &mission.task {
        Task::Inspect(points) => expected.extend(points.iter().map(|p| (p, NodeRole::Inspect))),
        Task::Waypoints(points) => expected.extend(points.iter().map(|p| (p, NodeRole::Waypoint))),
        Task::Track(_) => {}
    }
    let mismatch = |message: String, node: Option<&IrNode>| EmitError::NodeMismatch {
        message,
        span: node.map(|n| n.span.into()),
    };
    if doc.nodes.len() != expected.len() {
        return Err(mismatch(
            format!(
                "the plan has {} nodes, the mission {}",
                doc.nodes.len(),
                expected.len()
            ),
            None,
        ));
    }
    let mut out = Vec::with_capacity(expected.len());
    for (i, (node, (ir, role))) in doc.nodes.iter().zip(expected).enumerate() {
        if node.name != ir.name {
            return Err(mismatch(
                format!(
                    "node {} is `{}` in the plan, `{}` in the mission",
                    i + 1,
                    node.name,
                    ir.name
                ),
                Some(ir),
            ));
        }
        if node.kind != json::node_kind(role) {
            return Err(mismatch(
                format!("`{}` is not of the same kind in the plan", ir.name),
                Some(ir),
            ));
        }
        if node.hover != (crate::plan::hover::stops(mission) && role != NodeRole::Waypoint) {
            return Err(mismatch(
                format!(
                    "`{}` is {}a stop in the plan, and {}in the mission",
                    ir.name,
                    if node.hover { "" } else { "not " },
                    if node.hover { "not " } else { "" }
                ),
                Some(ir),
            ));
        }
        let c = &ir.config;
        let p = node.position_m.map(|x| x.0);
        let agree = (0..3).all(|k| same(p[k], c.position_m[k]))
            && same(node.path_angle_rad.0, c.path_angle_rad)
            && same(node.heading_rad.0, c.heading_rad)
            && same(node.speed_mps.0, c.speed_mps)
            && same(node.dwell_s.0, ir.dwell_s);
        if !agree {
            return Err(mismatch(
                format!(
                    "`{}` has another configuration or dwell in the plan",
                    ir.name
                ),
                Some(ir),
            ));
        }
        let mut planned = PlanNode {
            name: node.name.clone(),
            role,
            config: crate::ir::Configuration {
                position_m: Vector3::new(p[0], p[1], p[2]),
                path_angle_rad: node.path_angle_rad.0,
                heading_rad: node.heading_rad.0,
                speed_mps: node.speed_mps.0,
            },
            dwell_s: node.dwell_s.0,
            loiter: None,
            acquire_s: crate::plan::hover::acquire_allowance_s(mission, role),
        };
        if !same(node.acquire_s.0, planned.acquire_s) {
            return Err(mismatch(
                format!(
                    "`{}` has an acquisition of {} s in the plan, the planner gives it {} s",
                    ir.name, node.acquire_s.0, planned.acquire_s
                ),
                Some(ir),
            ));
        }
        // The loiter is the planner's for this mission (`plan::loiter::for_node`).
        planned.loiter = crate::plan::loiter::for_node(mission, &planned);
        let written = planned.loiter.as_ref().map(json::Loiter::of);
        if !same_loiter(node.loiter.as_ref(), written.as_ref()) {
            return Err(mismatch(
                format!(
                    "`{}` has {} in the plan",
                    ir.name,
                    if written.is_some() {
                        "another loiter"
                    } else {
                        "a loiter the planner does not give it"
                    }
                ),
                Some(ir),
            ));
        }
        out.push(planned);
    }
    Ok(out)
}

fn trajectory(samples: &[JsonSample], duration: Real, path: &str) -> Result<Trajectory, EmitError> {
    let malformed = |reason: String| EmitError::MalformedTrajectory {
        path: format!("{path}.samples"),
        reason,
    };
    if samples.len() < 2 {
        return Err(malformed(format!(
            "{} sample(s), at least 2 needed",
            samples.len()
        )));
    }
    if samples[0].t_s.0 != 0.0 {
        return Err(malformed(format!(
            "the first sample is at {} s, not 0",
            samples[0].t_s.0
        )));
    }
    if let Some(i) = samples.windows(2).position(|w| w[1].t_s.0 <= w[0].t_s.0) {
        return Err(malformed(format!(
            "sample {} is at {} s, not after sample {} at {} s",
            i + 1,
            samples[i + 1].t_s.0,
            i,
            samples[i].t_s.0
        )));
    }
    let last = samples[samples.len() - 1].t_s.0;
    if !same(last, duration.0) {
        return Err(malformed(format!(
            "duration_s is {} but the last sample is at {} s",
            duration.0, last
        )));
    }
    Ok(Trajectory {
        samples: samples
            .iter()
            .map(|s| Sample {
                t_s: s.t_s.0,
                position_m: Vector3::new(s.position_m[0].0, s.position_m[1].0, s.position_m[2].0),
                path_angle_rad: s.path_angle_rad.0,
                heading_rad: s.heading_rad.0,
                speed_mps: s.speed_mps.0,
                control: Vector3::new(s.control[0].0, s.control[1].0, s.control[2].0),
            })
            .collect(),
    })
}

/// A square matrix from its rows.
fn square(rows: &Rows, path: &str) -> Result<DMatrix<f64>, EmitError> {
    let n = rows.len();
    if n == 0 || rows.iter().any(|r| r.len() != n) {
        return Err(invalid(path, "expected a non-empty square matrix".into()));
    }
    Ok(DMatrix::from_fn(n, n, |i, j| rows[i][j].0))
}

/// The state length of the mission's tracking law: 9 for an airship, 6 for the kinematic law,
/// 4 for its planar variant (`docs/plan-format.md`, Controller).
fn gain_size(mission: &Mission) -> usize {
    match mission.vehicle.kind {
        crate::ir::VehicleKind::Airship(_) => 9,
        _ if mission.limits.vertical.is_none() => 4,
        _ => 6,
    }
}

fn controller(c: &json::Controller, size: usize) -> Result<ControllerPlan, EmitError> {
    let q = square(&c.q, "controller.Q")?;
    if q.nrows() != size {
        return Err(invalid(
            "controller.Q",
            format!("{0} x {0}, the mission's law has {size} states", q.nrows()),
        ));
    }
    let m = square(&c.m, "controller.M")?;
    if m.nrows() != q.nrows() {
        return Err(invalid("controller.M", "not of Q's size".into()));
    }
    let operating_points = c
        .operating_points
        .iter()
        .enumerate()
        .map(|(i, o)| {
            let path = format!("controller.operating_points[{i}].P");
            let p = square(&o.p, &path)?;
            if p.nrows() != q.nrows() {
                return Err(invalid(&path, "not of Q's size".into()));
            }
            Ok(OperatingGain {
                path_angle_rad: o.path_angle_rad.0,
                heading_rad: o.heading_rad.0,
                speed_mps: o.speed_mps.0,
                p,
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(ControllerPlan {
        q,
        r: square(&c.r, "controller.R")?,
        m,
        operating_points,
    })
}

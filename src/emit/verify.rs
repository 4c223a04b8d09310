//! A read plan checked against its mission before anything flies it (the last step of
//! `emit::read_plan`), each failure its own diagnostic naming the tour, leg and sample:
//!
//! 1. the controller's gains: at least one operating point, every entry finite, `R` symmetric
//!    positive definite, `Q`, `M` and every `P` symmetric positive semi-definite
//!    (`emit::controller_gains`);
//! 2. per tour, in mission time: each leg starts when the previous leg, its arrival yaw and
//!    the dwell ended (the first when the previous tour landed plus the turnaround), its yaws
//!    on the spot are its headings' turns at the yaw rate, and `flight_time_s` is the sum of
//!    yaws, legs, acquisitions and dwells, composed as the planner composes them
//!    (`fly_tour_with`); the plan's `total_flight_time_s` is the tours' sum
//!    (`emit::tour_timing`); an inspection tour fits the endurance less the reserve, as the
//!    planner requires (`emit::over_endurance`);
//! 3. every leg by `plan::trajectory::verify`, against the problem the planner solved for it
//!    (`Plan::leg_problem`, in the forecast wind of the leg's start): limits
//!    (`emit::outside_limits`), clearance (`emit::inside_clearance`), the configurations at
//!    its ends (`emit::leg_ends`);
//! 4. a track's reference is the one the planner samples from the track
//!    (`emit::reference_mismatch`).
//!
//! The tolerances are the planners' own acceptance tolerances (`Tolerance::default()`): a
//! plan reads back number for number, so what the planner accepted passes here unchanged.

use super::read::same;
use super::violation::{InsideClearance, LegEnds, OutsideLimits};
use super::EmitError;
use crate::control::rclf::wrap_angle;
use crate::ir::{Mission, Task};
use crate::plan::compile::{track_reference, Leg, Plan};
use crate::plan::trajectory::{verify as verify_leg, Tolerance};
use crate::plan::{hover, Sample, Trajectory, Violation};
use crate::wind::WindField;
use nalgebra::DMatrix;

/// Checks a plan read from a document (module doc); `total_flight_time_s` is the document's.
pub(super) fn verify(
    plan: &Plan,
    mission: &Mission,
    total_flight_time_s: f64,
) -> Result<(), EmitError> {
    gains(plan)?;
    let wind = WindField::new(&mission.wind);
    let mut clock_s = 0.0;
    for (k, tour) in plan.tours.iter().enumerate() {
        if k > 0 {
            clock_s += mission.vehicle.turnaround_s;
        }
        clock_s = tour_timing(plan, mission, k, clock_s)?;
        for (l, leg) in tour.legs.iter().enumerate() {
            let problem = plan.leg_problem(mission, &wind, leg);
            verify_leg(&leg.trajectory, &problem, &Tolerance::default())
                .map_err(|v| violation(plan, mission, k, l, leg, v))?;
        }
    }
    let total = plan.total_flight_time_s();
    if !same(total_flight_time_s, total) {
        return Err(EmitError::TourTiming {
            path: "total_flight_time_s".into(),
            found_s: total_flight_time_s,
            expected_s: total,
            rule: "the tours' flight times".into(),
        });
    }
    if let (Task::Track(track), Some(reference)) = (&mission.task, &plan.reference) {
        same_reference(
            reference,
            &track_reference(track),
            track.initial_span.into(),
        )?;
    }
    Ok(())
}

/// Tour `k`'s times, the tour starting at mission time `start_s` (module doc, 2); returns
/// when it landed.
fn tour_timing(plan: &Plan, mission: &Mission, k: usize, start_s: f64) -> Result<f64, EmitError> {
    let tour = &plan.tours[k];
    let mut clock_s = start_s;
    for (l, leg) in tour.legs.iter().enumerate() {
        let path = format!("tours[{k}].legs[{l}]");
        yaws(plan, mission, (k, l), leg)?;
        let expected = clock_s + leg.departure_yaw_s;
        if !same(leg.start_s, expected) {
            return Err(EmitError::TourTiming {
                path: format!("{path}.start_s"),
                found_s: leg.start_s,
                expected_s: expected,
                rule: if l == 0 && k == 0 {
                    "the mission's start and the departure yaw".into()
                } else if l == 0 {
                    "the previous tours, the turnarounds and the departure yaw".into()
                } else {
                    "the previous legs, their yaws, acquisitions and dwells and this departure yaw"
                        .into()
                },
            });
        }
        clock_s = leg.start_s
            + leg.trajectory.duration_s()
            + leg.arrival_yaw_s
            + plan.nodes[leg.to].on_point_s();
    }
    let flight_s = clock_s - start_s;
    if !same(tour.flight_time_s, flight_s) {
        return Err(EmitError::TourTiming {
            path: format!("tours[{k}].flight_time_s"),
            found_s: tour.flight_time_s,
            expected_s: flight_s,
            rule: format!(
                "tour {}'s yaws on the spot, legs, acquisitions and dwells",
                k + 1
            ),
        });
    }
    // The planner's own test (`plan::tours`): within the budget up to its rounding.
    if let (Task::Inspect(_), Some(budget_s)) = (&mission.task, mission.vehicle.tour_budget_s()) {
        if tour.flight_time_s > budget_s * (1.0 + 1e-9) {
            return Err(EmitError::OverEndurance {
                tour: k + 1,
                flight_time_s: tour.flight_time_s,
                budget_s,
                span: super::item_head(mission.vehicle.span, "vehicle"),
            });
        }
    }
    Ok(clock_s)
}

/// A leg's yaws on the spot: the turns from the node's heading to the first sample's and from
/// the last sample's to the next node's, at the yaw rate (`plan::hover`), for the vehicles that
/// make them; a vehicle that cannot yaw on the spot leaves with the node's heading.
fn yaws(
    plan: &Plan,
    mission: &Mission,
    (k, l): (usize, usize),
    leg: &Leg,
) -> Result<(), EmitError> {
    let rate = hover::yaw_rate_radps(mission);
    let samples = &leg.trajectory.samples;
    let (Some(first), Some(last)) = (samples.first(), samples.last()) else {
        return Ok(());
    };
    let turn = |from: f64, to: f64| wrap_angle(to - from).abs();
    let turn_s = |from: f64, to: f64| {
        if rate > 0.0 {
            turn(from, to) / rate
        } else {
            0.0
        }
    };
    let from_heading = plan.nodes[leg.from].config.heading_rad;
    // The first and last samples' headings are held to the boundary tolerance of the leg's
    // ends (`Tolerance::default().boundary`, rad), so a turn is known to that, and its time
    // to that over the yaw rate (plus the rounding of the division).
    let tolerance = Tolerance::default().boundary;
    let departure = if hover::hovers(mission) {
        turn_s(from_heading, first.heading_rad)
    } else {
        let error = turn(from_heading, first.heading_rad);
        if error > tolerance {
            return Err(EmitError::LegEnds(Box::new(LegEnds {
                path: format!("tours[{k}].legs[{l}].samples[0]"),
                at: at(plan, (k, l), leg, 0),
                end: "first",
                verb: "leaves",
                node: plan.nodes[leg.from].name.clone(),
                what: "heading (a vehicle that cannot yaw on the spot)",
                error: format!("{} rad", short(error)),
                span: node_span(mission, leg.from),
            })));
        }
        0.0
    };
    let arrival = if hover::stops(mission) && leg.to != 0 {
        turn_s(last.heading_rad, plan.nodes[leg.to].config.heading_rad)
    } else {
        0.0
    };
    let slack_s = if rate > 0.0 {
        tolerance / rate + 1e-9
    } else {
        1e-9
    };
    let checks = [
        (
            "departure_yaw_s",
            leg.departure_yaw_s,
            departure,
            "departure",
        ),
        ("arrival_yaw_s", leg.arrival_yaw_s, arrival, "arrival"),
    ];
    for (field, found, expected, which) in checks {
        if (found - expected).abs() > slack_s {
            return Err(EmitError::TourTiming {
                path: format!("tours[{k}].legs[{l}].{field}"),
                found_s: found,
                expected_s: expected,
                rule: format!("the {which} turn on the spot at the yaw rate"),
            });
        }
    }
    Ok(())
}

/// Where a sample is, in words: tour and leg (1-based), the leg's ends, the sample's time.
fn at(plan: &Plan, (k, l): (usize, usize), leg: &Leg, i: usize) -> String {
    let name = |i: usize| plan.nodes.get(i).map_or("?", |n| n.name.as_str());
    format!(
        "tour {}, leg {} `{}` -> `{}`, sample {i} at {:.3} s",
        k + 1,
        l + 1,
        name(leg.from),
        name(leg.to),
        leg.trajectory.samples.get(i).map_or(f64::NAN, |s| s.t_s)
    )
}

/// A size of an error for people: six decimals at most, two significant digits below 1e-3.
fn short(x: f64) -> String {
    if x != 0.0 && x.abs() < 1e-3 {
        format!("{x:.1e}")
    } else {
        let s = format!("{x:.6}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

/// `verify`'s violation as the plan's diagnostic, in the mission's words.
fn violation(
    plan: &Plan,
    mission: &Mission,
    k: usize,
    l: usize,
    leg: &Leg,
    v: Violation,
) -> EmitError {
    let name = |i: usize| plan.nodes.get(i).map_or("?", |n| n.name.as_str());
    let samples = &leg.trajectory.samples;
    let at = |i: usize| at(plan, (k, l), leg, i);
    let path = |i: usize| format!("tours[{k}].legs[{l}].samples[{i}]");
    match v {
        Violation::Limit {
            index,
            what,
            value,
            min,
            max,
        } => EmitError::OutsideLimits(Box::new(OutsideLimits {
            path: path(index),
            at: at(index),
            what,
            value,
            min,
            max,
            unit: unit(what),
            span: super::item_head(mission.limits.span, "limits"),
        })),
        Violation::Clearance {
            index,
            obstacle,
            distance_m,
        } => {
            let p = samples.get(index).map(|s| s.position_m).unwrap_or_default();
            EmitError::InsideClearance(Box::new(InsideClearance {
                path: path(index),
                at: at(index),
                position: format!("({}, {}, {}) m", p.x, p.y, p.z),
                span: mission
                    .obstacles
                    .items
                    .iter()
                    .find(|o| o.name == obstacle)
                    .map_or(super::mission_head(mission), |o| o.span.into()),
                obstacle,
                distance_m,
                clearance_m: mission.obstacles.clearance_m,
            }))
        }
        Violation::Boundary { end, what, error } => {
            let (index, node, verb) = if end == "first" {
                (0, leg.from, "leaves")
            } else {
                (samples.len().saturating_sub(1), leg.to, "reaches")
            };
            EmitError::LegEnds(Box::new(LegEnds {
                path: path(index),
                at: at(index),
                end,
                verb,
                node: name(node).to_string(),
                what,
                error: format!("{} {}", short(error), boundary_unit(what)),
                span: node_span(mission, node),
            }))
        }
        // The reader refused these before (`emit::malformed_trajectory`): kept as data.
        other => EmitError::MalformedTrajectory {
            path: format!("tours[{k}].legs[{l}].samples"),
            reason: other.to_string(),
        },
    }
}

fn boundary_unit(what: &str) -> &'static str {
    match what {
        "position" => "m",
        "speed" => "m/s",
        _ => "rad",
    }
}

fn unit(what: &str) -> &'static str {
    match what {
        "speed" => "m/s",
        "acceleration" => "m/s^2",
        "path angle" => "rad",
        _ => "rad/s",
    }
}

/// The span of plan node `i` in the mission (the base first, then the points as written).
fn node_span(mission: &Mission, i: usize) -> miette::SourceSpan {
    let points = match &mission.task {
        Task::Inspect(p) | Task::Waypoints(p) => p.as_slice(),
        Task::Track(_) => &[],
    };
    match i {
        0 => mission.base.span.into(),
        i => points
            .get(i - 1)
            .map_or(super::mission_head(mission), |n| n.span.into()),
    }
}

/// The controller's gains (module doc, 1).
fn gains(plan: &Plan) -> Result<(), EmitError> {
    let c = &plan.controller;
    if c.operating_points.is_empty() {
        return Err(EmitError::ControllerGains {
            path: "controller.operating_points".into(),
            problem: "are missing: the plan has no operating point".into(),
        });
    }
    let mut matrices = vec![
        ("controller.Q".to_string(), &c.q, false),
        ("controller.R".to_string(), &c.r, true),
        ("controller.M".to_string(), &c.m, false),
    ];
    for (i, o) in c.operating_points.iter().enumerate() {
        matrices.push((format!("controller.operating_points[{i}].P"), &o.p, false));
    }
    for (path, m, definite) in matrices {
        if let Some(problem) = not_a_weight(m, definite) {
            return Err(EmitError::ControllerGains { path, problem });
        }
    }
    Ok(())
}

/// Why `m` is not a symmetric positive (semi-)definite matrix, if it is not one. The planner's
/// matrices are diagonal or symmetrised exactly (`control::riccati`); the symmetry tolerance,
/// 1e-9 of the largest entry, only absorbs a writer's rounding. Semi-definiteness allows the
/// least eigenvalue 1e-9 of the largest entry below zero: a Riccati solution of a singular `Q`
/// has zero eigenvalues computed to rounding, about 1e-16 relative.
fn not_a_weight(m: &DMatrix<f64>, definite: bool) -> Option<String> {
    if m.iter().any(|x| !x.is_finite()) {
        return Some("hold a non-finite entry".into());
    }
    let scale = m.iter().fold(0.0_f64, |a, x| a.max(x.abs()));
    let asymmetry = (m - m.transpose())
        .iter()
        .fold(0.0_f64, |a, x| a.max(x.abs()));
    if asymmetry > 1e-9 * scale {
        return Some(format!("are not symmetric (by {asymmetry:e})"));
    }
    if definite {
        return nalgebra::Cholesky::new(m.clone())
            .is_none()
            .then(|| "are not positive definite".to_string());
    }
    let least = m.clone().symmetric_eigenvalues().min();
    (least < -1e-9 * scale)
        .then(|| format!("are not positive semi-definite (an eigenvalue of {least:e})"))
}

/// A track's reference against the planner's (module doc, 4): the same samples, to the
/// rounding of a unit conversion (`read::same`; the planner's is computed by the same code).
fn same_reference(
    found: &Trajectory,
    expected: &Trajectory,
    span: miette::SourceSpan,
) -> Result<(), EmitError> {
    let mismatch =
        |path: String, what: &str, found: String, expected: String| EmitError::ReferenceMismatch {
            path,
            what: what.into(),
            found,
            expected,
            span,
        };
    if found.samples.len() != expected.samples.len() {
        return Err(mismatch(
            "reference.samples".into(),
            "number of samples",
            found.samples.len().to_string(),
            expected.samples.len().to_string(),
        ));
    }
    let values = |s: &Sample| {
        let p = &s.position_m;
        let u = &s.control;
        [
            ("time", s.t_s),
            ("x", p.x),
            ("y", p.y),
            ("z", p.z),
            ("path angle", s.path_angle_rad),
            ("heading", s.heading_rad),
            ("speed", s.speed_mps),
            ("path-angle rate", u.x),
            ("heading rate", u.y),
            ("acceleration", u.z),
        ]
    };
    for (i, (a, b)) in found.samples.iter().zip(&expected.samples).enumerate() {
        for ((what, x), (_, y)) in values(a).into_iter().zip(values(b)) {
            if !same(x, y) {
                return Err(mismatch(
                    format!("reference.samples[{i}]"),
                    what,
                    x.to_string(),
                    y.to_string(),
                ));
            }
        }
    }
    Ok(())
}

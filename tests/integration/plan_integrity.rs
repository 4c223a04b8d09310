//! A plan is checked against its mission when it is read (`emit::read_plan`): a tampered plan,
//! or the plan of another version of the mission, is refused with its code; the untouched plan
//! is accepted. The four cases of issue 20 first, then the other checks.

use super::formats::{planned, FIVE_POINTS};
use missionc::emit::{plan_json, read_plan, EmitError};
use missionc::ir::digest::{to_hex, MissionDigest, Section};
use missionc::ir::Mission;
use serde_json::{json, Value};

fn five_points() -> (Mission, Value) {
    let (mission, plan) = planned(FIVE_POINTS);
    let text = plan_json(&plan).expect("emits");
    (mission, serde_json::from_str(&text).expect("JSON"))
}

fn mission_of(source: &str) -> Mission {
    missionc::check_source(source).mission.expect("checks")
}

fn refused(value: &Value, mission: &Mission) -> EmitError {
    read_plan(&value.to_string(), mission).expect_err("refused")
}

fn code(e: &EmitError) -> String {
    use miette::Diagnostic;
    e.code().map(|c| c.to_string()).unwrap_or_default()
}

fn render(source: &str, e: EmitError) -> String {
    let name = if source.contains("track {") {
        "tracking-line.mission"
    } else {
        "five-points.mission"
    };
    missionc::diagnostic::render_diagnostic(name, source, e, false)
}

/// The FIVE_POINTS mission with its maximum speed lowered to 2 m/s (the plan flies at 4).
fn slower() -> String {
    let from = "speed 0.2 m/s .. 4 m/s";
    assert!(FIVE_POINTS.contains(from));
    FIVE_POINTS.replace(from, "speed 0.2 m/s .. 2 m/s")
}

#[test]
fn the_untouched_plan_is_accepted() {
    let (mission, v) = five_points();
    assert!(read_plan(&v.to_string(), &mission).is_ok());
    // So is it for the mission laid out anew, commented, or with units changed: the digest is
    // of the checked mission, not of its text.
    let edited = FIVE_POINTS
        .replace("  limits {", "  // The quadrotor's envelope.\n  limits {")
        .replace("endurance 150 s", "endurance 2.5 min");
    assert!(read_plan(&v.to_string(), &mission_of(&edited)).is_ok());
}

#[test]
fn a_sample_moved_into_the_pier_is_refused() {
    let (mission, mut v) = five_points();
    v["tours"][0]["legs"][0]["samples"][100]["position_m"] = json!([40.0, 0.0, 5.0]);
    let e = refused(&v, &mission);
    assert_eq!(code(&e), "emit::inside_clearance", "{e:?}");
    match &e {
        EmitError::InsideClearance(c) => {
            assert_eq!(c.path, "tours[0].legs[0].samples[100]");
            assert_eq!(c.obstacle, "pier");
            // The pier's axis is inside the solid: distance 0.
            assert!(c.distance_m.abs() < 1e-12, "{}", c.distance_m);
        }
        other => panic!("{other:?}"),
    }
    insta::assert_snapshot!("integrity__inside_clearance", render(FIVE_POINTS, e));
}

#[test]
fn a_sample_flown_at_50_mps_is_refused() {
    let (mission, mut v) = five_points();
    v["tours"][1]["legs"][1]["samples"][37]["speed_mps"] = json!(50.0);
    let e = refused(&v, &mission);
    assert_eq!(code(&e), "emit::outside_limits", "{e:?}");
    match &e {
        EmitError::OutsideLimits(o) => {
            assert_eq!(o.path, "tours[1].legs[1].samples[37]");
            assert_eq!(o.what, "speed");
            assert!((o.value - 50.0).abs() < 1e-12);
        }
        other => panic!("{other:?}"),
    }
    insta::assert_snapshot!("integrity__outside_limits", render(FIVE_POINTS, e));
}

#[test]
fn a_rewritten_flight_time_is_refused() {
    let (mission, mut v) = five_points();
    let planned = v["tours"][1]["flight_time_s"].as_f64().expect("a time");
    v["tours"][1]["flight_time_s"] = json!(planned - 30.0);
    let e = refused(&v, &mission);
    assert_eq!(code(&e), "emit::tour_timing", "{e:?}");
    match &e {
        EmitError::TourTiming {
            path, expected_s, ..
        } => {
            assert_eq!(path, "tours[1].flight_time_s");
            // The recomputed time is the planner's, to the rounding of a sum of ten terms.
            assert!((expected_s - planned).abs() < 1e-9 * planned);
        }
        other => panic!("{other:?}"),
    }
    insta::assert_snapshot!("integrity__tour_timing", render(FIVE_POINTS, e));
}

#[test]
fn the_plan_of_a_mission_edited_since_is_refused_saying_what_changed() {
    let (_, v) = five_points();
    let source = slower();
    let e = refused(&v, &mission_of(&source));
    assert_eq!(code(&e), "emit::mission_changed", "{e:?}");
    match &e {
        EmitError::MissionChanged { changed, .. } => {
            assert_eq!(changed, "the limits changed since it was planned")
        }
        other => panic!("{other:?}"),
    }
    insta::assert_snapshot!("integrity__mission_changed", render(&source, e));
}

#[test]
fn a_forged_digest_does_not_get_past_the_verification() {
    // The digest of the edited mission written into the old plan: the legs still fly at 4 m/s.
    let (_, mut v) = five_points();
    let mission = mission_of(&slower());
    let d = MissionDigest::of(&mission);
    v["mission_digest"]["sha256"] = json!(to_hex(&d.whole));
    for (section, bytes) in Section::ALL.iter().zip(&d.sections) {
        v["mission_digest"]["sections"][section.key()] = json!(to_hex(bytes));
    }
    let e = refused(&v, &mission);
    match &e {
        EmitError::OutsideLimits(o) => {
            assert_eq!(o.what, "speed");
            assert!(o.value > o.max, "{} {}", o.value, o.max);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_changed_point_is_named_and_labelled() {
    let (_, v) = five_points();
    let source = FIVE_POINTS
        .replace(
            "(50, 10, 5) m heading 180 deg",
            "(52, 10, 5) m heading 180 deg",
        )
        .replace(
            "  planner {",
            "  inspect \"f\" at (20, 10, 5) m heading 0 deg speed 1 m/s dwell 5 s\n  planner {",
        )
        .replace("radius 2 m", "radius 2.5 m");
    let e = refused(&v, &mission_of(&source));
    match &e {
        EmitError::MissionChanged { changed, labels } => {
            assert_eq!(
                changed,
                "the obstacles (or the clearance) and the points (`c` changed; `f` added) \
                 changed since it was planned"
            );
            assert_eq!(labels.len(), 3, "{labels:?}");
        }
        other => panic!("{other:?}"),
    }
    insta::assert_snapshot!("integrity__points_changed", render(&source, e));
}

#[test]
fn a_digest_that_is_not_hexadecimal_or_not_its_sections_is_refused() {
    let (mission, v) = five_points();
    let mut bad = v.clone();
    bad["mission_digest"]["sections"]["wind"] = json!("not a digest");
    match refused(&bad, &mission) {
        EmitError::InvalidPlan { path, .. } => assert_eq!(path, "mission_digest.sections.wind"),
        other => panic!("{other:?}"),
    }
    let mut edited = v.clone();
    edited["mission_digest"]["sha256"] = json!("0".repeat(64));
    match refused(&edited, &mission) {
        EmitError::MissionChanged { changed, .. } => {
            assert!(changed.contains("the plan was edited"), "{changed}")
        }
        other => panic!("{other:?}"),
    }
    let mut missing = v;
    if let Some(o) = missing.as_object_mut() {
        o.remove("mission_digest");
    }
    assert!(matches!(
        refused(&missing, &mission),
        EmitError::InvalidPlan { .. }
    ));
}

#[test]
fn a_leg_that_does_not_end_at_its_point_is_refused() {
    let (mission, mut v) = five_points();
    let samples = v["tours"][0]["legs"][2]["samples"]
        .as_array_mut()
        .expect("samples");
    let last = samples.len() - 1;
    // Half a metre beside `a` (30, -10, 5): clear of the pier, within the limits.
    samples[last]["position_m"] = json!([30.5, -10.0, 5.0]);
    let e = refused(&v, &mission);
    match &e {
        EmitError::LegEnds(b) => {
            assert_eq!(b.path, format!("tours[0].legs[2].samples[{last}]"));
            assert_eq!(b.node, "a");
            assert_eq!(b.what, "position");
        }
        other => panic!("{other:?}"),
    }
    insta::assert_snapshot!("integrity__leg_ends", render(FIVE_POINTS, e));
}

#[test]
fn leg_starts_and_yaws_are_the_planners() {
    let (mission, v) = five_points();
    let mut late = v.clone();
    late["tours"][1]["legs"][0]["start_s"] = json!(250.0);
    match refused(&late, &mission) {
        EmitError::TourTiming { path, .. } => assert_eq!(path, "tours[1].legs[0].start_s"),
        other => panic!("{other:?}"),
    }
    // A yaw on the spot of another length than the turn at the yaw rate.
    let mut yaw = v;
    yaw["tours"][0]["legs"][1]["arrival_yaw_s"] = json!(1.0);
    match refused(&yaw, &mission) {
        EmitError::TourTiming { path, .. } => {
            assert_eq!(path, "tours[0].legs[1].arrival_yaw_s")
        }
        other => panic!("{other:?}"),
    }
}

/// Recomputes every time of the plan from its legs' durations, yaws and the nodes' dwells, as
/// the planner composes them (the turnaround between tours given).
fn retime(v: &mut Value, turnaround_s: f64) {
    let dwell: std::collections::HashMap<String, f64> = v["nodes"]
        .as_array()
        .expect("nodes")
        .iter()
        .map(|n| {
            (
                n["name"].as_str().expect("a name").to_string(),
                // The time a tour gives the node: its acquisition (absent: 0) and dwell.
                n["dwell_s"].as_f64().expect("a dwell")
                    + n.get("acquire_s").and_then(Value::as_f64).unwrap_or(0.0),
            )
        })
        .collect();
    let mut clock = 0.0;
    let mut total = 0.0;
    for (k, tour) in v["tours"]
        .as_array_mut()
        .expect("tours")
        .iter_mut()
        .enumerate()
    {
        if k > 0 {
            clock += turnaround_s;
        }
        let start = clock;
        for leg in tour["legs"].as_array_mut().expect("legs") {
            let f = |key: &str| leg[key].as_f64().expect("a number");
            let leg_start = clock + f("departure_yaw_s");
            let rest = f("duration_s") + f("arrival_yaw_s");
            leg["start_s"] = json!(leg_start);
            let to = leg["to"].as_str().expect("a name").to_string();
            clock = leg_start + rest + dwell[&to];
        }
        tour["flight_time_s"] = json!(clock - start);
        total += clock - start;
    }
    v["total_flight_time_s"] = json!(total);
}

#[test]
fn a_tour_stretched_beyond_the_endurance_is_refused() {
    let (mission, mut v) = five_points();
    // Tour 1's leg c -> b flown four times slower in time (same samples, same limits): the
    // tour's 148 s (3 points' acquisitions included) become 173 s, over the 150 s endurance.
    let leg = &mut v["tours"][0]["legs"][1];
    for s in leg["samples"].as_array_mut().expect("samples") {
        s["t_s"] = json!(4.0 * s["t_s"].as_f64().expect("a time"));
    }
    leg["duration_s"] = json!(4.0 * leg["duration_s"].as_f64().expect("a time"));
    retime(&mut v, 60.0);
    let e = refused(&v, &mission);
    match &e {
        EmitError::OverEndurance {
            tour,
            flight_time_s,
            budget_s,
            ..
        } => {
            assert_eq!(*tour, 1);
            assert!(*flight_time_s > 150.0 && (*budget_s - 150.0).abs() < 1e-9);
        }
        other => panic!("{other:?}"),
    }
    insta::assert_snapshot!("integrity__over_endurance", render(FIVE_POINTS, e));
}

#[test]
fn retiming_an_untouched_plan_changes_nothing() {
    // The helper above is the planner's composition: the times it writes are accepted.
    let (mission, mut v) = five_points();
    retime(&mut v, 60.0);
    assert!(read_plan(&v.to_string(), &mission).is_ok());
}

#[test]
fn gains_that_are_missing_or_not_positive_are_refused() {
    let (mission, v) = five_points();
    let mut none = v.clone();
    none["controller"]["operating_points"] = json!([]);
    let e = refused(&none, &mission);
    assert!(
        matches!(&e, EmitError::ControllerGains { path, .. } if path == "controller.operating_points"),
        "{e:?}"
    );
    insta::assert_snapshot!("integrity__controller_gains", render(FIVE_POINTS, e));
    // P negated: not a Lyapunov function's matrix.
    let mut negated = v.clone();
    let p = negated["controller"]["operating_points"][0]["P"].clone();
    let minus: Vec<Vec<f64>> = p
        .as_array()
        .expect("rows")
        .iter()
        .map(|r| {
            r.as_array()
                .expect("row")
                .iter()
                .map(|x| -x.as_f64().expect("number"))
                .collect()
        })
        .collect();
    negated["controller"]["operating_points"][0]["P"] = json!(minus);
    match refused(&negated, &mission) {
        EmitError::ControllerGains { path, problem } => {
            assert_eq!(path, "controller.operating_points[0].P");
            assert!(problem.contains("semi-definite"), "{problem}");
        }
        other => panic!("{other:?}"),
    }
    // An asymmetric R.
    let mut asymmetric = v;
    asymmetric["controller"]["R"][0][1] = json!(1.0);
    match refused(&asymmetric, &mission) {
        EmitError::ControllerGains { path, problem } => {
            assert_eq!(path, "controller.R");
            assert!(problem.contains("not symmetric"), "{problem}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_track_reference_that_is_not_the_tracks_is_refused() {
    let source = include_str!("../../missions/tracking-line.mission");
    let (mission, plan) = planned(source);
    let mut v: Value = serde_json::from_str(&plan_json(&plan).expect("emits")).expect("JSON");
    assert!(read_plan(&v.to_string(), &mission).is_ok());
    v["reference"]["samples"][5]["speed_mps"] = json!(9.0);
    let e = refused(&v, &mission);
    match &e {
        EmitError::ReferenceMismatch { path, what, .. } => {
            assert_eq!(path, "reference.samples[5]");
            assert_eq!(what, "speed");
        }
        other => panic!("{other:?}"),
    }
    insta::assert_snapshot!("integrity__reference_mismatch", render(source, e));
}

//! `emit::read_plan`: a written plan reads back equal; every malformed document has its
//! diagnostic.

use super::formats::{planned, with_origin, FIVE_POINTS};
use missionc::emit::{plan_json, read_plan, EmitError};
use missionc::ir::Mission;
use serde_json::{json, Value};

#[test]
fn written_plans_read_back_equal() {
    // Equal, not close: serde_json writes the shortest round-trip form and reads it back
    // exactly (`float_roundtrip`).
    for source in [
        FIVE_POINTS,
        include_str!("../../missions/tracking-line.mission"),
        include_str!("../../missions/example-3-1.mission"),
        include_str!("../../missions/airship.mission"),
    ] {
        let (mission, plan) = planned(source);
        let text = plan_json(&plan).expect("emits");
        assert_eq!(
            read_plan(&text, &mission).as_ref(),
            Ok(&plan),
            "{}",
            mission.name
        );
    }
}

fn five_points() -> (Mission, Value) {
    let (mission, plan) = planned(FIVE_POINTS);
    let text = plan_json(&plan).expect("emits");
    (mission, serde_json::from_str(&text).expect("JSON"))
}

fn read(value: &Value, mission: &Mission) -> EmitError {
    read_plan(&value.to_string(), mission).expect_err("refused")
}

fn render(source: &str, e: EmitError) -> String {
    missionc::diagnostic::render_diagnostic("mission.mission", source, e, false)
}

#[test]
fn text_that_is_not_json() {
    let (mission, _) = five_points();
    let e = read_plan("{\"schema\": \"missionc.plan/1\",", &mission).expect_err("refused");
    assert!(matches!(e, EmitError::NotJson { .. }), "{e:?}");
    insta::assert_snapshot!("read__not_json", render(FIVE_POINTS, e));
}

#[test]
fn another_schema() {
    let (mission, mut v) = five_points();
    v["schema"] = json!("missionc.plan/0");
    let e = read(&v, &mission);
    assert_eq!(
        e,
        EmitError::WrongSchema {
            found: "\"missionc.plan/0\"".into()
        }
    );
    insta::assert_snapshot!("read__wrong_schema", render(FIVE_POINTS, e));
    let e = read(&json!({"nodes": []}), &mission);
    assert!(matches!(e, EmitError::WrongSchema { .. }), "{e:?}");
}

#[test]
fn a_field_of_the_wrong_type() {
    let (mission, mut v) = five_points();
    v["tours"][1]["legs"][0]["start_s"] = json!("soon");
    let e = read(&v, &mission);
    match &e {
        EmitError::InvalidPlan { path, .. } => assert_eq!(path, "tours[1].legs[0].start_s"),
        other => panic!("{other:?}"),
    }
    insta::assert_snapshot!("read__invalid_plan", render(FIVE_POINTS, e));
}

#[test]
fn another_vehicle_or_gains_of_another_size() {
    let (mission, v) = five_points();
    let mut airship = v.clone();
    airship["vehicle"]["kind"] = json!("airship");
    assert!(matches!(
        read(&airship, &mission),
        EmitError::InvalidPlan { .. }
    ));
    let mut planar = v;
    planar["controller"]["Q"] = json!([[1.0, 0.0], [0.0, 1.0]]);
    assert!(matches!(
        read(&planar, &mission),
        EmitError::InvalidPlan { .. }
    ));
}

#[test]
fn legs_that_do_not_chain_their_tour() {
    let (mission, mut v) = five_points();
    let first = v["tours"][0]["legs"][0].clone();
    v["tours"][0]["legs"][1] = first;
    assert!(matches!(read(&v, &mission), EmitError::InvalidPlan { .. }));
}

#[test]
fn the_plan_of_another_mission() {
    let (mission, _) = five_points();
    let other = include_str!("../../missions/tracking-line.mission");
    let (_, plan) = planned(other);
    let e = read_plan(&plan_json(&plan).expect("emits"), &mission).expect_err("refused");
    assert!(matches!(e, EmitError::OtherMission { .. }), "{e:?}");
    insta::assert_snapshot!("read__other_mission", render(FIVE_POINTS, e));
}

#[test]
fn nodes_that_are_not_the_missions() {
    let (mission, v) = five_points();
    let mut renamed = v.clone();
    renamed["nodes"][2]["name"] = json!("B");
    let e = read(&renamed, &mission);
    assert!(matches!(e, EmitError::NodeMismatch { .. }), "{e:?}");
    insta::assert_snapshot!("read__node_mismatch", render(FIVE_POINTS, e));
    // A point moved in the mission since it was planned.
    let mut moved = v.clone();
    moved["nodes"][1]["position_m"][0] = json!(31.0);
    assert!(matches!(
        read(&moved, &mission),
        EmitError::NodeMismatch { .. }
    ));
    // A tour through a node the mission does not have.
    let mut unknown = v;
    unknown["tours"][0]["nodes"][1] = json!("zz");
    assert!(matches!(
        read(&unknown, &mission),
        EmitError::NodeMismatch { .. }
    ));
}

#[test]
fn trajectories_with_times_out_of_order() {
    let (mission, mut v) = five_points();
    v["tours"][0]["legs"][1]["samples"][3]["t_s"] =
        v["tours"][0]["legs"][1]["samples"][2]["t_s"].clone();
    let e = read(&v, &mission);
    match &e {
        EmitError::MalformedTrajectory { path, .. } => {
            assert_eq!(path, "tours[0].legs[1].samples")
        }
        other => panic!("{other:?}"),
    }
    insta::assert_snapshot!("read__malformed_trajectory", render(FIVE_POINTS, e));
}

#[test]
fn trajectories_too_short_late_or_of_the_wrong_duration() {
    let (mission, v) = five_points();
    let mut short = v.clone();
    let one = short["tours"][0]["legs"][0]["samples"][0].clone();
    short["tours"][0]["legs"][0]["samples"] = json!([one]);
    assert!(matches!(
        read(&short, &mission),
        EmitError::MalformedTrajectory { .. }
    ));
    let mut late = v.clone();
    late["tours"][0]["legs"][0]["samples"][0]["t_s"] = json!(0.001);
    assert!(matches!(
        read(&late, &mission),
        EmitError::MalformedTrajectory { .. }
    ));
    let mut longer = v;
    longer["tours"][0]["legs"][0]["duration_s"] = json!(1e6);
    assert!(matches!(
        read(&longer, &mission),
        EmitError::MalformedTrajectory { .. }
    ));
}

#[test]
fn a_track_plan_needs_its_reference() {
    let source = with_origin(include_str!("../../missions/tracking-line.mission"));
    let (mission, plan) = planned(&source);
    let mut v: Value = serde_json::from_str(&plan_json(&plan).expect("emits")).expect("JSON");
    if let Some(o) = v.as_object_mut() {
        o.remove("reference");
    }
    assert!(matches!(read(&v, &mission), EmitError::InvalidPlan { .. }));
}

#[test]
fn tours_that_leave_out_or_repeat_a_point() {
    let (mission, v) = five_points();
    // No tours at all: every point is left out.
    let mut none = v.clone();
    none["tours"] = json!([]);
    let e = read(&none, &mission);
    assert!(
        matches!(&e, EmitError::InvalidPlan { message, .. } if message.contains("visited 0 times")),
        "{e:?}"
    );
    // A tour flown twice: its points twice.
    let mut twice = v.clone();
    let first = twice["tours"][0].clone();
    twice["tours"].as_array_mut().expect("tours").push(first);
    let e = read(&twice, &mission);
    assert!(
        matches!(&e, EmitError::InvalidPlan { message, .. } if message.contains("visited 2 times")),
        "{e:?}"
    );
}

#[test]
fn a_yaw_on_the_spot_is_refused_for_a_vehicle_that_cannot_hover() {
    let source = include_str!("../../missions/example-3-1.mission");
    let (mission, plan) = planned(source);
    let mut value: Value = serde_json::from_str(&plan_json(&plan).expect("emits")).expect("JSON");
    // As written, the point-mass plan has no yaw, and reads back.
    assert_eq!(value["tours"][0]["legs"][0]["departure_yaw_s"], json!(0.0));
    assert!(read_plan(&value.to_string(), &mission).is_ok());
    value["tours"][0]["legs"][0]["departure_yaw_s"] = json!(2.0);
    match read(&value, &mission) {
        EmitError::InvalidPlan { path, .. } => {
            assert_eq!(path, "tours[0].legs[0].departure_yaw_s")
        }
        other => panic!("expected invalid_plan, got {other:?}"),
    }
}

//! The committed JSON Schema of `missionc.plan/1` (`schema/plan.schema.json`): generated from
//! the document's types, and every real plan validates against it.

use missionc::emit::schema::{plan_schema, SCHEMA_PATH};
use std::path::Path;

const BLESS: &str = "MISSIONC_BLESS_SCHEMA";

#[test]
fn the_committed_schema_is_the_one_the_types_generate() {
    let generated = plan_schema().expect("the schema serialises");
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(SCHEMA_PATH);
    if std::env::var_os(BLESS).is_some() {
        std::fs::write(&path, &generated).expect("write the schema");
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == generated,
        "{SCHEMA_PATH} differs from the schema of `emit::json::Document`: regenerate it with \
         `{BLESS}=1 cargo test --test integration schema::` and commit it"
    );
}

fn validator() -> (boon::Schemas, boon::SchemaIndex) {
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(SCHEMA_PATH))
        .expect("the committed schema");
    let value: serde_json::Value = serde_json::from_str(&text).expect("the schema is JSON");
    let mut schemas = boon::Schemas::new();
    let mut compiler = boon::Compiler::new();
    compiler
        .add_resource("plan.schema.json", value)
        .expect("a resource");
    let index = compiler
        .compile("plan.schema.json", &mut schemas)
        .expect("the schema compiles");
    (schemas, index)
}

fn plan_value(source: &str) -> serde_json::Value {
    let mission = missionc::check_source(source).mission.expect("checks");
    let plan = missionc::plan::compile(&mission).expect("plans");
    let text = missionc::emit::plan_json(&plan).expect("emits");
    serde_json::from_str(&text).expect("JSON")
}

fn assert_valid(name: &str, source: &str) {
    if let Err(e) = validate(&plan_value(source)) {
        panic!("{name}: {e}");
    }
}

/// Validates a plan document against the committed schema.
pub fn validate(value: &serde_json::Value) -> Result<(), String> {
    let (schemas, index) = validator();
    schemas
        .validate(value, index)
        .map_err(|e| format!("schema: {e}"))
}

#[test]
fn a_routed_plan_follows_the_schema() {
    // The example missions' plans are validated by `missions::every_example_mission_...`.
    assert_valid(
        "five-points",
        include_str!("../data/emit/five-points.mission"),
    );
}

#[test]
fn documents_of_the_wrong_shape_are_rejected() {
    let (schemas, index) = validator();
    let good = plan_value(include_str!("../../missions/tracking-line.mission"));
    assert!(schemas.validate(&good, index).is_ok());
    let mut wrong_type = good.clone();
    wrong_type["total_flight_time_s"] = serde_json::json!("0");
    assert!(schemas.validate(&wrong_type, index).is_err());
    let mut wrong_kind = good.clone();
    wrong_kind["vehicle"]["kind"] = serde_json::json!("helicopter");
    assert!(schemas.validate(&wrong_kind, index).is_err());
    let mut unknown = good.clone();
    unknown["nodes"][0]["colour"] = serde_json::json!("red");
    assert!(schemas.validate(&unknown, index).is_err());
    let mut other_schema = good.clone();
    other_schema["schema"] = serde_json::json!("missionc.plan/2");
    assert!(schemas.validate(&other_schema, index).is_err());
    let mut missing = good;
    if let Some(o) = missing.as_object_mut() {
        o.remove("controller");
    }
    assert!(schemas.validate(&missing, index).is_err());
}

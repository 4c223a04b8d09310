//! The JSON Schema (draft 2020-12) of the `missionc.plan/1` document, generated from the
//! document's types ([`super::json::Document`]) by schemars. The committed copy is
//! `schema/plan.schema.json`; a test fails when it differs from [`plan_schema`] and says how
//! to regenerate it.

use super::json::Document;
use super::EmitError;

/// Where the committed schema lives, relative to the repository root.
pub const SCHEMA_PATH: &str = "schema/plan.schema.json";

/// The schema, pretty-printed and newline-terminated (deterministic: schemars orders
/// properties as the fields are declared and definitions by name).
pub fn plan_schema() -> Result<String, EmitError> {
    let schema = schemars::schema_for!(Document);
    let mut text =
        serde_json::to_string_pretty(&schema).map_err(|e| EmitError::Serialise(e.to_string()))?;
    text.push('\n');
    Ok(text)
}

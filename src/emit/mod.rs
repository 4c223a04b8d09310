//! Emit: a compiled [`Plan`] written out for people and ground stations.
//!
//! - [`json`]: the `missionc.plan/1` JSON document (`docs/plan-format.md`).
//!
//! Writers never produce a non-finite number (serde_json would silently write `null`): every
//! number passes through [`json::Real`], whose serialisation fails on NaN and infinity, and the
//! failure is an [`EmitError`] naming the field.

pub mod json;

use crate::plan::Plan;
use miette::Diagnostic;
use thiserror::Error;

#[derive(Debug, Clone, PartialEq, Error, Diagnostic)]
pub enum EmitError {
    #[error("internal error: the plan holds a non-finite number at `{path}`")]
    #[diagnostic(
        code(emit::non_finite),
        help("this is a bug in missionc: please report it with the mission file")
    )]
    NonFinite { path: String },
    #[error("internal error: cannot serialise the plan: {0}")]
    #[diagnostic(code(emit::serialise))]
    Serialise(String),
}

/// The plan as a `missionc.plan/1` JSON document (pretty-printed, newline-terminated; the
/// same plan always gives the same bytes).
pub fn plan_json(plan: &Plan) -> Result<String, EmitError> {
    json::to_string(plan)
}

//! The diagnostics of a read plan that does not fly as planned, at one sample of one leg
//! (`emit::verify`): boxed in [`super::EmitError`], which stays small.

use miette::{Diagnostic, SourceSpan};
use thiserror::Error;

#[derive(Debug, Clone, PartialEq, Error, Diagnostic)]
#[error(
    "`{path}` ({at}): {what} {value} {unit} is outside the mission's limits {min} .. {max} {unit}"
)]
#[diagnostic(
    code(emit::outside_limits),
    help("the plan's trajectories must stay within the mission's limits; re-plan the mission with `missionc plan`")
)]
pub struct OutsideLimits {
    /// The sample's JSON path, `tours[k].legs[l].samples[i]`.
    pub path: String,
    /// The tour (1-based), the leg's ends and the sample's time, in words.
    pub at: String,
    pub what: &'static str,
    pub value: f64,
    pub min: f64,
    pub max: f64,
    pub unit: &'static str,
    #[label("the limits")]
    pub span: SourceSpan,
}

#[derive(Debug, Clone, PartialEq, Error, Diagnostic)]
#[error("`{path}` ({at}): the sample at {position} is {distance_m:.3} m from the obstacle `{obstacle}`, inside the clearance of {clearance_m} m")]
#[diagnostic(
    code(emit::inside_clearance),
    help("every sample keeps the clearance from every obstacle; re-plan the mission with `missionc plan`")
)]
pub struct InsideClearance {
    pub path: String,
    pub at: String,
    pub position: String,
    pub obstacle: String,
    pub distance_m: f64,
    pub clearance_m: f64,
    #[label("this obstacle")]
    pub span: SourceSpan,
}

#[derive(Debug, Clone, PartialEq, Error, Diagnostic)]
#[error("`{path}` ({at}): the leg's {end} sample is not the configuration it {verb} `{node}` with: {what} off by {error}")]
#[diagnostic(
    code(emit::leg_ends),
    help("a leg starts and ends at its nodes' configurations (a stopped vehicle's, in the forecast wind, for a quadrotor's inspection); re-plan the mission with `missionc plan`")
)]
pub struct LegEnds {
    pub path: String,
    pub at: String,
    pub end: &'static str,
    pub verb: &'static str,
    pub node: String,
    pub what: &'static str,
    /// How far off, with its unit.
    pub error: String,
    #[label("`{node}`")]
    pub span: SourceSpan,
}

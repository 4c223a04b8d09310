//! One integration-test binary (fewer links): end-to-end tests of the `missionc` library and CLI.

mod annotations;
mod cli;
mod diagnostics;
mod examples;
mod formats;
mod read_plan;
mod robustness;
mod route;
mod schema;
mod tracking;

//! One integration-test binary (fewer links): end-to-end tests of the `missionc` library and CLI.

mod annotations;
mod cli;
mod corpus;
mod diagnostics;
mod examples;
mod format;
mod formats;
mod fuzz_corpus;
mod lsp;
mod missions;
mod plan_diagnostics;
mod plan_integrity;
mod plots;
mod read_plan;
mod report;
mod robustness;
mod route;
mod schema;
mod sim;
mod tracking;
mod waypoints_kml;

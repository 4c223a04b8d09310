//! One integration-test binary (fewer links): end-to-end tests of the `missionc` library and CLI.

mod annotations;
mod cli;
mod diagnostics;
mod examples;
mod plots;
mod robustness;
mod route;
mod tracking;

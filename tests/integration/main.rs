//! One integration-test binary (fewer links): end-to-end tests of the `missionc` library and CLI.

mod annotations;
mod cli;
mod diagnostics;
mod examples;
mod format;
mod lsp;
mod plots;
mod robustness;
mod route;
mod sim;
mod tracking;

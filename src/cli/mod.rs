//! The subcommands of the `missionc` binary, one file each. All I/O lives here.

pub mod check;
pub mod fmt;
pub mod lsp;
pub mod output;
pub mod plan;
pub mod route;
pub mod sim;

use std::io::IsTerminal;

/// Exit codes: 0 clean, 1 a mission has errors, 2 usage or I/O error.
pub const EXIT_ERRORS: u8 = 1;
pub const EXIT_USAGE: u8 = 2;

/// Colour diagnostics when stderr is a terminal and `NO_COLOR` is unset.
pub fn color() -> bool {
    std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none()
}

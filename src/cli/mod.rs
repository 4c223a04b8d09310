//! The subcommands of the `missionc` binary, one file each. All I/O lives here.

pub mod check;
pub mod fmt;
pub mod lsp;
pub mod output;
pub mod plan;
pub mod route;
pub mod sim;

use missionc::diagnostic::render;
use missionc::ir::Mission;
use std::io::IsTerminal;
use std::path::Path;
use std::process::ExitCode;

/// Exit codes: 0 clean, 1 a mission has errors, 2 usage or I/O error.
pub const EXIT_ERRORS: u8 = 1;
pub const EXIT_USAGE: u8 = 2;

/// Colour diagnostics when stderr is a terminal and `NO_COLOR` is unset.
pub fn color() -> bool {
    std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none()
}

/// A mission file read and checked, its problems printed.
pub struct Checked {
    pub name: String,
    pub source: String,
    pub mission: Mission,
}

/// Reads and checks `file`, printing every problem; the exit code when it cannot be read (2)
/// or has errors (1).
pub fn checked(file: &Path) -> Result<Checked, ExitCode> {
    let name = file.display().to_string();
    let source = std::fs::read_to_string(file).map_err(|e| {
        eprintln!("error: cannot read {name}: {e}");
        ExitCode::from(EXIT_USAGE)
    })?;
    let outcome = missionc::check_source(&source);
    for p in outcome.problems.iter() {
        eprint!("{}", render(&name, &source, p, color()));
    }
    let has_errors = outcome.has_errors();
    match outcome.mission.filter(|_| !has_errors) {
        Some(mission) => Ok(Checked {
            name,
            source,
            mission,
        }),
        None => Err(ExitCode::from(EXIT_ERRORS)),
    }
}

//! `missionc plan`: check, compile, emit, write (atomically when to a file).

use super::{color, output::write_atomic, EXIT_ERRORS, EXIT_USAGE};
use crate::PlanFormat;
use missionc::diagnostic::{render, render_diagnostic};
use std::io::Write;
use std::process::ExitCode;

pub fn plan(
    file: &std::path::Path,
    output: Option<&std::path::Path>,
    format: PlanFormat,
) -> ExitCode {
    let name = file.display().to_string();
    let source = match std::fs::read_to_string(file) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: cannot read {name}: {e}");
            return ExitCode::from(EXIT_USAGE);
        }
    };
    let outcome = missionc::check_source(&source);
    for p in outcome.problems.iter() {
        eprint!("{}", render(&name, &source, p, color()));
    }
    let has_errors = outcome.has_errors();
    let Some(mission) = outcome.mission.filter(|_| !has_errors) else {
        return ExitCode::from(EXIT_ERRORS);
    };
    let compiled = match missionc::plan::compile(&mission) {
        Ok(p) => p,
        Err(e) => {
            eprint!("{}", render_diagnostic(&name, &source, e, color()));
            return ExitCode::from(EXIT_ERRORS);
        }
    };
    let text = match format {
        PlanFormat::Json => missionc::emit::plan_json(&compiled),
    };
    let text = match text {
        Ok(t) => t,
        Err(e) => {
            eprint!("{}", render_diagnostic(&name, &source, e, color()));
            return ExitCode::from(EXIT_ERRORS);
        }
    };
    match output {
        None => {
            let mut stdout = std::io::stdout().lock();
            if stdout.write_all(text.as_bytes()).is_err() {
                return ExitCode::from(EXIT_USAGE);
            }
        }
        Some(path) => {
            if let Err(e) = write_atomic(path, text.as_bytes()) {
                eprintln!("error: cannot write {}: {e}", path.display());
                return ExitCode::from(EXIT_USAGE);
            }
        }
    }
    ExitCode::SUCCESS
}

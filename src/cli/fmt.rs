//! `missionc fmt FILE... [--check]`: rewrites files in their canonical layout (atomically), or
//! with `--check` lists the files that would change and writes nothing.

use super::output::write_atomic;
use super::{color, EXIT_ERRORS, EXIT_USAGE};
use missionc::diagnostic::{render, Problem};
use std::path::PathBuf;
use std::process::ExitCode;

pub fn fmt(files: &[PathBuf], check: bool) -> ExitCode {
    let color = color();
    let (mut io_failed, mut syntax_errors, mut would_change) = (false, false, 0usize);
    for path in files {
        let name = path.display().to_string();
        let source = match std::fs::read_to_string(path) {
            Ok(s) => s,
            Err(e) => {
                eprintln!("error: cannot read {name}: {e}");
                io_failed = true;
                continue;
            }
        };
        let formatted = match missionc::format::format(&source) {
            Ok(f) => f,
            Err(e) => {
                eprint!("{}", render(&name, &source, &Problem::Syntax(e), color));
                syntax_errors = true;
                continue;
            }
        };
        if formatted == source {
            continue;
        }
        if check {
            println!("{name}");
            would_change += 1;
        } else if let Err(e) = write_atomic(path, formatted.as_bytes()) {
            eprintln!("error: cannot write {name}: {e}");
            io_failed = true;
        }
    }
    if io_failed {
        ExitCode::from(EXIT_USAGE)
    } else if syntax_errors || would_change > 0 {
        ExitCode::from(EXIT_ERRORS)
    } else {
        ExitCode::SUCCESS
    }
}

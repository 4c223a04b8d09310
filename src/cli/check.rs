//! `missionc check`: every problem of every file, human or JSON.

use super::{color, EXIT_ERRORS, EXIT_USAGE};
use crate::Format;
use missionc::diagnostic::{render, to_json, JsonFile};
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

pub fn check(files: &[PathBuf], format: Format, deny_warnings: bool) -> ExitCode {
    let color = color();
    let (mut errors, mut warnings, mut io_failed, mut checked) = (0usize, 0usize, false, 0usize);
    let mut stdout = std::io::stdout().lock();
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
        checked += 1;
        let outcome = missionc::check_source(&source);
        for p in &outcome.problems {
            if p.is_error() || (deny_warnings && p.is_warning()) {
                errors += 1;
            } else {
                warnings += 1;
            }
        }
        match format {
            Format::Json => {
                let diagnostics: Vec<_> = outcome
                    .problems
                    .iter()
                    .map(|p| to_json(&source, p, deny_warnings))
                    .collect();
                let report = JsonFile {
                    file: name,
                    diagnostics,
                };
                match serde_json::to_string(&report) {
                    Ok(line) => {
                        let _ = writeln!(stdout, "{line}");
                    }
                    Err(e) => {
                        eprintln!("error: internal: cannot write the JSON report: {e}");
                        io_failed = true;
                    }
                }
            }
            Format::Human => {
                for p in &outcome.problems {
                    eprint!("{}", render(&name, &source, p, color));
                }
            }
        }
    }
    if format == Format::Human {
        let plural = |n: usize, w: &str| format!("{n} {w}{}", if n == 1 { "" } else { "s" });
        let _ = writeln!(
            stdout,
            "checked {}: {}, {}",
            plural(checked, "file"),
            plural(errors, "error"),
            plural(warnings, "warning")
        );
    }
    if io_failed {
        ExitCode::from(EXIT_USAGE)
    } else if errors > 0 {
        ExitCode::from(EXIT_ERRORS)
    } else {
        ExitCode::SUCCESS
    }
}

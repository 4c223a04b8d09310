//! The `missionc` command line: reads files, runs the library's stages, prints reports.
//! All I/O lives here; the library is pure.

use clap::{Parser, Subcommand, ValueEnum};
use missionc::diagnostic::{render, render_diagnostic, to_json, JsonFile};
use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "missionc",
    version,
    about = "Compiler for wind-aware inspection flights of hovering aerial vehicles"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Parse and check missions; report every problem found.
    Check {
        /// The .mission files to check.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Output format of the diagnostics.
        #[arg(long, value_enum, default_value_t = Format::Human)]
        format: Format,
        /// Treat warnings as errors.
        #[arg(long)]
        deny_warnings: bool,
    },
    /// Compile a mission into its reference plan with controller gains (JSON).
    Plan {
        /// The .mission file.
        file: PathBuf,
        /// Write the plan here (atomically: a temporary file renamed into place) instead of
        /// standard output.
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Output format.
        #[arg(long, value_enum, default_value_t = PlanFormat::Json)]
        format: PlanFormat,
    },
    /// Solve a routing instance in VRPLIB format (see docs/routing.md).
    Route {
        /// The .vrp (or .atsp) file.
        file: PathBuf,
        /// Wall-clock budget of the search, in seconds.
        #[arg(long, default_value_t = 10.0)]
        time_limit: f64,
        /// Also stop after this many genetic iterations (reproducible runs).
        #[arg(long)]
        iterations: Option<u64>,
        /// Seed of the search.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Print `{"cost": ..., "routes": [[node ids]], "seconds": ...}`.
        #[arg(long)]
        json: bool,
        /// Drop CAPACITY, the demands and the ACVRP fleet bound (duration and service only).
        #[arg(long)]
        ignore_capacity: bool,
    },
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum PlanFormat {
    /// The `missionc.plan/1` document (docs/plan-format.md).
    Json,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Format {
    Human,
    Json,
}

/// Exit codes: 0 clean, 1 a mission has errors, 2 usage or I/O error.
const EXIT_ERRORS: u8 = 1;
const EXIT_USAGE: u8 = 2;

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Check {
            files,
            format,
            deny_warnings,
        } => check(&files, format, deny_warnings),
        Command::Plan {
            file,
            output,
            format,
        } => plan(&file, output.as_deref(), format),
        Command::Route {
            file,
            time_limit,
            iterations,
            seed,
            json,
            ignore_capacity,
        } => route(&file, time_limit, iterations, seed, json, ignore_capacity),
    }
}

fn color() -> bool {
    std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none()
}

fn plan(file: &std::path::Path, output: Option<&std::path::Path>, format: PlanFormat) -> ExitCode {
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

/// Writes `bytes` to a temporary file beside `path`, flushes it to disk and renames it over
/// `path`: readers see the old file or the whole new one, never a part (an interrupted run
/// leaves at most the temporary file, which is removed on any error here).
fn write_atomic(path: &std::path::Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let file_name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "plan".into());
    let tmp = dir.join(format!(".{file_name}.{}.tmp", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// `missionc route`: read, solve, print the cost and the tours (node ids of the file).
fn route(
    path: &std::path::Path,
    time_limit: f64,
    iterations: Option<u64>,
    seed: u64,
    json: bool,
    ignore_capacity: bool,
) -> ExitCode {
    use missionc::route::{self, error::render};
    let color = std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none();
    let name = path.display().to_string();
    let Some(limit) = (time_limit.is_finite() && time_limit >= 0.0)
        .then(|| std::time::Duration::from_secs_f64(time_limit))
    else {
        eprintln!("error: --time-limit must be a non-negative number of seconds");
        return ExitCode::from(EXIT_USAGE);
    };
    let source = match std::fs::read_to_string(path) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: cannot read {name}: {e}");
            return ExitCode::from(EXIT_USAGE);
        }
    };
    let parsed = match route::vrplib::parse(&source, ignore_capacity) {
        Ok(p) => p,
        Err(e) => {
            eprint!("{}", render(&name, Some(&source), &e, color));
            return ExitCode::from(EXIT_ERRORS);
        }
    };
    let options = route::Options {
        time_limit: Some(limit),
        max_iterations: iterations,
        seed,
    };
    let started = std::time::Instant::now();
    let solution = match route::solve(&parsed.instance, &options) {
        Ok(s) => s,
        Err(e) => {
            eprint!("{}", render(&name, None, &e, color));
            return ExitCode::from(EXIT_ERRORS);
        }
    };
    let seconds = started.elapsed().as_secs_f64();
    let routes = solution.labelled_routes(&parsed.instance);
    let mut stdout = std::io::stdout().lock();
    if json {
        let report =
            serde_json::json!({"cost": solution.cost, "routes": routes, "seconds": seconds});
        let _ = writeln!(stdout, "{report}");
    } else {
        let proven = if solution.proven_optimal {
            " (proven optimal)"
        } else {
            ""
        };
        let _ = writeln!(stdout, "cost {:.6}{proven}", solution.cost);
        let _ = writeln!(stdout, "{} tours, {seconds:.2} s", routes.len());
        for (k, r) in routes.iter().enumerate() {
            let ids: Vec<String> = r.iter().map(usize::to_string).collect();
            let _ = writeln!(stdout, "tour {}: {}", k + 1, ids.join(" "));
        }
    }
    ExitCode::SUCCESS
}

fn check(files: &[PathBuf], format: Format, deny_warnings: bool) -> ExitCode {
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

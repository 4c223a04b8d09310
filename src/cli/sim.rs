//! `missionc sim`: check, plan (or read a plan), fly it with supervision, report.

use super::output::{write_atomic, write_atomic_all};
use super::{checked, color, Checked, EXIT_ERRORS, EXIT_USAGE};
use missionc::diagnostic::render_diagnostic;
use missionc::ir::Mission;
use missionc::plan::Plan;
use missionc::sim::flight::{fly, Flight};
use missionc::sim::html::{self, MonteCarlo, ReportError};
use missionc::sim::report::{PointOutcome, Report};
use missionc::wind::WindField;
use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

pub struct SimArgs<'a> {
    pub file: &'a Path,
    pub json: bool,
    pub monte_carlo: Option<usize>,
    pub seed: u64,
    pub plot: Option<&'a Path>,
    /// A `missionc.plan/1` document of this mission to fly instead of planning it.
    pub plan: Option<&'a Path>,
    /// The HTML report page to write.
    pub report: Option<&'a Path>,
}

pub fn sim(args: &SimArgs) -> ExitCode {
    let Checked {
        name,
        source,
        mission,
    } = match checked(args.file) {
        Ok(c) => c,
        Err(code) => return code,
    };
    let plan = match args.plan {
        Some(path) => {
            let plan_name = path.display().to_string();
            let text = match std::fs::read_to_string(path) {
                Ok(t) => t,
                Err(e) => {
                    eprintln!("error: cannot read {plan_name}: {e}");
                    return ExitCode::from(EXIT_USAGE);
                }
            };
            // The plan's diagnostics point into the mission (its nodes, its name).
            match missionc::emit::read_plan(&text, &mission) {
                Ok(p) => p,
                Err(e) => {
                    eprintln!("error: {plan_name} is not a plan of {name}:");
                    eprint!("{}", render_diagnostic(&name, &source, e, color()));
                    return ExitCode::from(EXIT_ERRORS);
                }
            }
        }
        None => match super::plan::with_progress_bar(|report| {
            missionc::plan::compile_with_progress(&mission, report)
        }) {
            Ok(p) => p,
            Err(e) => {
                eprint!("{}", render_diagnostic(&name, &source, e, color()));
                return ExitCode::from(EXIT_ERRORS);
            }
        },
    };
    let out = Out {
        name: &name,
        source: &source,
    };
    if let Some(runs) = args.monte_carlo {
        return monte_carlo(&mission, &plan, runs, args, &out);
    }
    let flight = match out.fly(&mission, &plan) {
        Ok(f) => f,
        Err(code) => return code,
    };
    if let Some(path) = args.report {
        if let Err(code) = out.report(path, &mission, &plan, &flight, None) {
            return code;
        }
    }
    if let Some(dir) = args.plot {
        let figures = match missionc::sim::plot::figures(&mission, &plan, &flight) {
            Ok(f) => f,
            Err(e) => return out.fail(e, EXIT_ERRORS),
        };
        if let Err(e) = std::fs::create_dir_all(dir) {
            return out.write_failed(dir, &e);
        }
        // All figures or none: every temporary file is written before any is renamed.
        let paths: Vec<std::path::PathBuf> =
            figures.iter().map(|f| dir.join(&f.file_name)).collect();
        let files: Vec<(&Path, &[u8])> = paths
            .iter()
            .zip(&figures)
            .map(|(p, f)| (p.as_path(), f.svg.as_bytes()))
            .collect();
        if let Err((path, e)) = write_atomic_all(&files) {
            return out.write_failed(&path, &e);
        }
    }
    let mut stdout = std::io::stdout().lock();
    if args.json {
        if !flight.report.is_finite() {
            eprintln!(
                "error[sim::non_finite]: internal error: the report holds a non-finite number"
            );
            return ExitCode::from(EXIT_ERRORS);
        }
        match serde_json::to_string_pretty(&flight.report) {
            Ok(text) => {
                let _ = writeln!(stdout, "{text}");
            }
            Err(e) => {
                eprintln!("error: internal: cannot write the report: {e}");
                return ExitCode::from(EXIT_ERRORS);
            }
        }
    } else {
        let _ = write!(stdout, "{}", text_report(&flight));
    }
    if flight.report.success {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(EXIT_ERRORS)
    }
}

/// The human report.
pub fn text_report(flight: &Flight) -> String {
    let r: &Report = &flight.report;
    let mut out = String::new();
    let verdict = if r.success { "success" } else { "FAILED" };
    out += &format!("{}: {verdict}\n", r.mission);
    if let Some(t) = r.track_s {
        out += &format!("track of {t:.1} s flown\n");
    }
    for (k, t) in r.tours.iter().enumerate() {
        let margin = t
            .endurance_margin_s
            .map_or(String::new(), |m| format!(", endurance margin {m:.1} s"));
        out += &format!(
            "tour {}: start {:.1} s, planned {:.1} s, flown {:.1} s{margin}; {} periodic and {} anticipated updates{}{}\n",
            k + 1,
            t.start_s,
            t.planned_s,
            t.flown_s,
            t.periodic_updates,
            t.anticipated_updates,
            match (t.failed_updates, t.safety_stops) {
                (0, _) => String::new(),
                (n, 0) => format!(" ({n} re-plans failed)"),
                (n, s) => format!(" ({n} re-plans failed; held clear of the obstacles {s} times to plan again)"),
            },
            if t.back_at_base { "" } else { "; NOT back at the base" },
        );
        for p in &t.points {
            let what = match p.outcome {
                PointOutcome::Reached => "reached",
                PointOutcome::Overshot => "overshot (handed to the next point)",
                PointOutcome::Missed => "MISSED",
            };
            let dwell = match (p.dwell_farthest_m, p.dwell_heading_error_rad) {
                (Some(d), Some(h)) => {
                    format!("; dwell within {d:.2} m, {:.1} deg", h.to_degrees())
                }
                (Some(d), None) => format!("; dwell within {d:.2} m"),
                _ => String::new(),
            };
            out += &format!(
                "  {:<20} {what} at {:.1} s ({:.2} m){dwell}\n",
                p.name, p.at_s, p.distance_m
            );
        }
    }
    out += &format!(
        "points inspected {}/{}; position error max {:.2} m, rms {:.2} m; {} periodic, {} anticipated updates\n",
        r.points_inspected, r.points_total, r.max_position_error_m, r.rms_position_error_m, r.periodic_updates, r.anticipated_updates
    );
    match r.min_clearance_m {
        Some(c) if r.collision => out += &format!("COLLISION: minimum clearance {c:.2} m\n"),
        Some(c) => out += &format!("minimum obstacle clearance {c:.2} m\n"),
        None => out += "no obstacles\n",
    }
    out
}

/// Where the diagnostics point (the mission's name and text), and the writing of the report.
struct Out<'a> {
    name: &'a str,
    source: &'a str,
}

impl Out<'_> {
    fn fail<D: miette::Diagnostic + Send + Sync + 'static>(&self, e: D, code: u8) -> ExitCode {
        eprint!("{}", render_diagnostic(self.name, self.source, e, color()));
        ExitCode::from(code)
    }

    /// The plan flown in the mission's own wind.
    fn fly(&self, mission: &Mission, plan: &Plan) -> Result<Flight, ExitCode> {
        fly(mission, plan, &WindField::new(&mission.wind)).map_err(|e| self.fail(e, EXIT_ERRORS))
    }

    /// `sim::write`, exit 2.
    fn write_failed(&self, path: &Path, e: &std::io::Error) -> ExitCode {
        let e = ReportError::Write {
            path: path.display().to_string(),
            reason: e.to_string(),
        };
        self.fail(e, EXIT_USAGE)
    }

    /// The report page of `flight` (and of the Monte Carlo runs) written atomically to `path`.
    fn report(
        &self,
        path: &Path,
        mission: &Mission,
        plan: &Plan,
        flight: &Flight,
        monte_carlo: Option<MonteCarlo>,
    ) -> Result<(), ExitCode> {
        let page = html::page(mission, plan, flight, monte_carlo)
            .map_err(|e| self.fail(e, EXIT_ERRORS))?;
        write_atomic(path, page.as_bytes()).map_err(|e| self.write_failed(path, &e))
    }
}

fn monte_carlo(mission: &Mission, plan: &Plan, runs: usize, args: &SimArgs, out: &Out) -> ExitCode {
    let (seed, json) = (args.seed, args.json);
    let report = match missionc::sim::monte_carlo::monte_carlo(mission, plan, runs, seed) {
        Ok(r) => r,
        Err(e) => return out.fail(e, EXIT_ERRORS),
    };
    if let Some(path) = args.report {
        // The page shows the flight in the mission's own wind beside the runs.
        let written = out.fly(mission, plan).and_then(|flight| {
            let mc = MonteCarlo {
                report: &report,
                seed,
            };
            out.report(path, mission, plan, &flight, Some(mc))
        });
        if let Err(code) = written {
            return code;
        }
    }
    let mut stdout = std::io::stdout().lock();
    if json {
        match serde_json::to_string_pretty(&report) {
            Ok(text) if report.is_finite() => {
                let _ = writeln!(stdout, "{text}");
            }
            _ => {
                eprintln!(
                    "error[sim::non_finite]: internal error: the report holds a non-finite number"
                );
                return ExitCode::from(EXIT_ERRORS);
            }
        }
    } else {
        let p = |q: &missionc::sim::monte_carlo::Percentiles| {
            format!(
                "p50 {:.2}, p90 {:.2}, p99 {:.2}, max {:.2} m",
                q.p50, q.p90, q.p99, q.max
            )
        };
        let _ = writeln!(
            stdout,
            "{}: {} runs with random gusts (seed {seed}), {} successful ({:.1} %)",
            mission.name,
            report.runs,
            report.successes,
            100.0 * report.success_rate
        );
        let _ = writeln!(
            stdout,
            "max position error: {}",
            p(&report.max_position_error_m)
        );
        let _ = writeln!(
            stdout,
            "rms position error: {}",
            p(&report.rms_position_error_m)
        );
    }
    ExitCode::SUCCESS
}

//! The `missionc` command line: reads files, runs the library's stages, prints reports.
//! All I/O lives here; the library is pure.

use clap::{Parser, Subcommand, ValueEnum};
mod cli;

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
    /// Compile a mission into its reference plan with controller gains (JSON, QGroundControl,
    /// ArduPilot waypoints, KML, GeoJSON or CSV).
    Plan {
        /// The .mission file.
        file: PathBuf,
        /// Write the plan here (atomically: a temporary file renamed into place) instead of
        /// standard output; `--format qgc|waypoints` with several tours writes OUT-tour1.plan,
        /// ... (OUT's extension, or the format's).
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Output format.
        #[arg(long, value_enum, default_value_t = PlanFormat::Json)]
        format: PlanFormat,
    },
    /// Fly a mission's plan in closed loop under the true wind, with supervised re-planning.
    Sim {
        /// The .mission file.
        file: PathBuf,
        /// Print the report as JSON.
        #[arg(long)]
        json: bool,
        /// Fly the plan this many times with seeded random gusts; report the success rate and
        /// error percentiles.
        #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..), conflicts_with_all = ["plot"])]
        monte_carlo: Option<u32>,
        /// Seed of the Monte Carlo gusts.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Write SVG figures of the flight into this directory (3d, xy, xz, angles, controls,
        /// errors).
        #[arg(long, value_name = "DIR")]
        plot: Option<PathBuf>,
        /// Fly this plan (from `missionc plan FILE -o PLAN`) instead of planning the mission.
        #[arg(long, value_name = "PLAN")]
        plan: Option<PathBuf>,
        /// Write the report as one self-contained HTML page (summary, tours, points, figures;
        /// with --monte-carlo also the runs).
        #[arg(long, value_name = "OUT.html")]
        report: Option<PathBuf>,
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
    /// Rewrite missions in their canonical layout (comments kept; see docs/tooling.md).
    Fmt {
        /// The .mission files to format in place.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Write nothing; list the files that would change and exit 1 if there are any.
        #[arg(long)]
        check: bool,
    },
    /// Run the language server on standard input and output (see docs/tooling.md).
    Lsp,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum PlanFormat {
    /// The `missionc.plan/1` document (docs/plan-format.md).
    Json,
    /// QGroundControl .plan files, one per tour (needs `origin`; several tours need -o).
    Qgc,
    /// ArduPilot / Mission Planner waypoint files (QGC WPL 110), one per tour (needs
    /// `origin`; several tours need -o).
    Waypoints,
    /// A KML document of the paths, points and obstacles, for Google Earth (needs `origin`).
    Kml,
    /// A GeoJSON feature collection of the nodes and legs (needs `origin`).
    Geojson,
    /// The samples, one row each.
    Csv,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Format {
    Human,
    Json,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Check {
            files,
            format,
            deny_warnings,
        } => cli::check::check(&files, format, deny_warnings),
        Command::Plan {
            file,
            output,
            format,
        } => cli::plan::plan(&file, output.as_deref(), format),
        Command::Sim {
            file,
            json,
            monte_carlo,
            seed,
            plot,
            plan,
            report,
        } => cli::sim::sim(&cli::sim::SimArgs {
            file: &file,
            json,
            monte_carlo: monte_carlo.map(|n| n as usize),
            seed,
            plot: plot.as_deref(),
            plan: plan.as_deref(),
            report: report.as_deref(),
        }),
        Command::Route {
            file,
            time_limit,
            iterations,
            seed,
            json,
            ignore_capacity,
        } => cli::route::route(&file, time_limit, iterations, seed, json, ignore_capacity),
        Command::Fmt { files, check } => cli::fmt::fmt(&files, check),
        Command::Lsp => cli::lsp::lsp(),
    }
}

//! `missionc route`: a VRPLIB instance solved by the routing solver.

use super::{EXIT_ERRORS, EXIT_USAGE};
use std::io::{IsTerminal, Write};
use std::process::ExitCode;

/// `missionc route`: read, solve, print the cost and the tours (node ids of the file).
pub fn route(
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
        max_stall: None,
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

//! The cost of planning survey missions by their number of points (issue 22): a bridge of K
//! spans of 60 m whose K - 1 piers are surveyed in rings (16 points each) and whose soffit is
//! surveyed span by span in grids clear of the piers, the soffit spacing chosen so that the
//! mission has about the number of points asked for. Each mission is checked, then planned
//! RUNS times by `plan::compile`; the example prints the points, the tours and, as medians
//! over the runs, the time of the travel-time matrix (up to the first routing round), of the
//! rest (routing and legs) and of the whole plan.
//!
//! ```text
//! cargo run --release --example survey_scale -- [optimal|fast] [RUNS] [POINTS...]
//! ```
//! (defaults: `optimal`, the method of `missions/bridge-survey.mission`, 3 runs, 200 300 500
//! points; `docs/planning.md`, "Large missions", says why `fast` legs do not plan these).

use missionc::plan::compile::{compile_with_progress, Stage};
use std::cell::Cell;
use std::time::Instant;

/// Pier rings: height 0 .. 16 m at spacing 4 m around a pier of radius 2.5 m.
const PIER_POINTS: usize = 16;

/// Soffit grid cells of one span's 50 m x 12 m patch at spacing `s`.
fn soffit_points(s: f64) -> usize {
    ((50.0 / s).ceil() * (12.0 / s).ceil()) as usize
}

/// The mission text with about `target` points, and its soffit spacing.
fn mission(target: usize, trajectory: &str) -> String {
    let spans = (target / 60).max(2);
    let piers = spans - 1;
    let per_span = target.saturating_sub(PIER_POINTS * piers).max(spans) / spans;
    // The widest spacing (in centimetres) that gives at least `per_span` points a span.
    let spacing = (100..=5000)
        .rev()
        .map(|cm| cm as f64 / 100.0)
        .find(|s| soffit_points(*s) >= per_span)
        .unwrap_or(1.0);
    let length = 60 * spans;
    let mut text = format!(
        "mission \"survey scale {target}\" {{
  vehicle \"quad-x8\" quadrotor {{
    mass 2.4 kg; inertia (0.03, 0.03, 0.05) kg*m^2; arm 0.3 m; thrust 0 N .. 50 N
    endurance 20 min; reserve 120 s; turnaround 4 min
  }}
  limits {{
    speed 0.2 m/s .. 5.5 m/s; path_angle -30 deg .. 30 deg; climb_rate -15 deg/s .. 15 deg/s
    turn_rate -25 deg/s .. 25 deg/s; accel -1.5 m/s^2 .. 1.5 m/s^2
  }}
  wind {{
    steady (1.2, 1.6, 0) m/s from 0 s
    venturi \"under deck\" factor 1.3 in box (0, -6, 0) m .. ({length}, 6, 20) m
  }}
  obstacles {{
    clearance 2 m
    box \"deck\" (0, -6, 20) m .. ({length}, 6, 23) m
    box \"abutment A0\" (-8, -8, 0) m .. (0, 8, 23) m
    box \"abutment A1\" ({length}, -8, 0) m .. ({}, 8, 23) m
",
        length + 8
    );
    for p in 1..=piers {
        text += &format!(
            "    cylinder \"pier {p}\" center ({}, 0) m radius 2.5 m height 0 m .. 20 m\n",
            60 * p
        );
    }
    text += "  }\n  base \"home\" at (-40, -30, 0) m heading 90 deg speed 0.2 m/s\n";
    for p in 1..=piers {
        text += &format!("  survey \"pier {p} rings\" of \"pier {p}\" height 0 m .. 16 m standoff 4 m spacing 4 m dwell 10 s\n");
    }
    for k in 0..spans {
        let x0 = 60 * k + 5;
        text += &format!(
            "  survey \"span {} soffit\" of \"deck\" face bottom in box ({x0}, -6, 0) m .. ({}, 6, 20) m standoff 3 m spacing {spacing} m dwell 10 s\n",
            k + 1,
            x0 + 50
        );
    }
    text += &format!("  planner {{ trajectory {trajectory}; seed 22 }}\n}}\n");
    text
}

fn median(mut xs: Vec<f64>) -> f64 {
    xs.sort_by(f64::total_cmp);
    xs[xs.len() / 2]
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let trajectory = args.first().map_or("optimal", String::as_str).to_string();
    let runs: usize = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(3);
    let targets: Vec<usize> = match args.get(2..) {
        Some(rest) if !rest.is_empty() => rest.iter().filter_map(|a| a.parse().ok()).collect(),
        _ => vec![200, 300, 500],
    };
    println!("trajectory {trajectory}, {runs} runs each (medians)");
    println!("points  tours  check s  matrix s  routing+legs s  plan s");
    for target in targets {
        let text = mission(target, &trajectory);
        let started = Instant::now();
        let outcome = missionc::check_source(&text);
        let check_s = started.elapsed().as_secs_f64();
        let Some(m) = outcome.mission else {
            eprintln!("{text}");
            for p in &outcome.problems {
                eprint!("{}", missionc::diagnostic::render("scale", &text, p, false));
            }
            std::process::exit(1);
        };
        let points = match &m.task {
            missionc::ir::Task::Inspect(p) => p.len(),
            _ => 0,
        };
        let (mut matrix, mut rest, mut total, mut tours) = (Vec::new(), Vec::new(), Vec::new(), 0);
        for _ in 0..runs {
            let start = Instant::now();
            let routed: Cell<Option<f64>> = Cell::new(None);
            let progress = |p: missionc::plan::compile::Progress| {
                if p.stage == Stage::Routing && routed.get().is_none() {
                    routed.set(Some(start.elapsed().as_secs_f64()));
                }
            };
            let plan = match compile_with_progress(&m, &progress) {
                Ok(plan) => plan,
                Err(e) => {
                    eprintln!("{target} points: plan failed: {e:?}");
                    std::process::exit(1);
                }
            };
            let t = start.elapsed().as_secs_f64();
            let at_routing = routed.get().unwrap_or(t);
            matrix.push(at_routing);
            rest.push(t - at_routing);
            total.push(t);
            tours = plan.tours.len();
        }
        println!(
            "{points:>6}  {tours:>5}  {check_s:>7.3}  {:>8.2}  {:>14.2}  {:>6.2}",
            median(matrix),
            median(rest),
            median(total)
        );
    }
}

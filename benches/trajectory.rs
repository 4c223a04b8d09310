//! missionc's minimum-time collocation on the peer's scenarios (S1 in four constant winds and
//! the piecewise wind, S2), trapezoidal N = 50: the fastest winding's duration, iterations and
//! the median wall time of `reps` identical solves, for all windings (`windings = 1`, as the
//! peer's heading branches) and for one NLP (`windings = 0`, as the peer's headline figure).
//! Prints one JSON array on stdout; `bench/trajectory.sh` puts it beside the peer's figures.
//!
//! `cargo bench --bench trajectory [-- REPS]` (default 5).

use missionc::ir::{Configuration, Mission, Task};
use missionc::plan::collocation::{solve, Defects, Options};
use missionc::plan::LegProblem;
use missionc::wind::WindField;
use nalgebra::Vector3;
use std::time::Instant;

fn mission(text: &str) -> Result<Mission, String> {
    missionc::check_source(text)
        .mission
        .ok_or_else(|| "mission does not check".to_string())
}

fn target(m: &Mission) -> Option<Configuration> {
    match &m.task {
        Task::Waypoints(w) | Task::Inspect(w) => w.first().map(|n| n.config),
        #[allow(unreachable_patterns)]
        _ => None,
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() -> Result<(), String> {
    let reps: usize = std::env::args()
        .skip(1)
        .find_map(|a| a.parse().ok())
        .unwrap_or(5)
        .max(1);
    let s1 = mission(include_str!("../missions/updated-planning.mission"))?;
    let s2 = mission(include_str!("../missions/example-3-1.mission"))?;
    let cases: Vec<(&str, &Mission, Option<f64>)> = vec![
        ("S1 Wx=+0.0", &s1, Some(0.0)),
        ("S1 Wx=+0.3", &s1, Some(0.3)),
        ("S1 Wx=+1.5", &s1, Some(1.5)),
        ("S1 Wx=-1.5", &s1, Some(-1.5)),
        ("S1 pw-exact", &s1, None),
        ("S2", &s2, None),
    ];
    let mut out = Vec::new();
    for (label, m, wx) in cases {
        let wind = match wx {
            Some(v) => WindField::constant(Vector3::new(v, 0.0, 0.0)),
            None => WindField::new(&m.wind),
        };
        let to = target(m).ok_or("no target")?;
        let problem = LegProblem {
            from: m.base.config,
            to,
            limits: &m.limits,
            wind: &wind,
            start_s: 0.0,
            obstacles: &m.obstacles,
        };
        let mut row = serde_json::json!({ "label": label, "disc": "trap", "N": 50 });
        for (key, windings) in [("all", 1), ("one", 0)] {
            let o = Options {
                intervals: 50,
                defects: Defects::Trapezoidal,
                windings,
                ..Options::default()
            };
            let mut ms = Vec::with_capacity(reps);
            let mut last = None;
            for _ in 0..reps {
                let t = Instant::now();
                let r = solve(&problem, &o, None);
                ms.push(t.elapsed().as_secs_f64() * 1e3);
                last = Some(r);
            }
            row[key] = match last {
                Some(Ok(s)) => serde_json::json!({
                    "T": s.duration_s,
                    "winding": s.winding,
                    "iterations": s.iterations,
                    "total_iterations": s.total_iterations,
                    "failed_windings": s.failed_windings,
                    "defect_residual": s.defect_residual,
                    "kkt_residual": s.kkt_residual,
                    "reintegration_error_m": s.reintegration_error_m,
                    "ms_median": median(ms.clone()),
                    "ms_runs": ms,
                }),
                Some(Err(e)) => serde_json::json!({ "error": e.to_string() }),
                None => serde_json::Value::Null,
            };
        }
        eprintln!("{label}: {}", row);
        out.push(row);
    }
    println!("{}", serde_json::Value::Array(out));
    Ok(())
}

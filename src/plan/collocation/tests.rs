//! Tests of the collocation planner against the peer's figures and the checker.

use super::*;
use crate::ir::{Limits, Mission, Obstacles};
use crate::wind::WindField;

pub(super) fn mission(text: &str) -> Mission {
    match crate::check_source(text).mission {
        Some(m) => m,
        None => panic!("mission does not check"),
    }
}

pub(super) fn s1() -> Mission {
    mission(include_str!("../../../missions/updated-planning.mission"))
}

pub(super) fn s2() -> Mission {
    mission(include_str!("../../../missions/example-3-1.mission"))
}

fn target(m: &Mission) -> crate::ir::Configuration {
    match &m.task {
        crate::ir::Task::Waypoints(w) | crate::ir::Task::Inspect(w) => w[0].config,
        #[allow(unreachable_patterns)]
        _ => panic!("no target"),
    }
}

pub(super) fn leg<'a>(
    m: &'a Mission,
    limits: &'a Limits,
    wind: &'a WindField,
    obstacles: &'a Obstacles,
) -> LegProblem<'a> {
    LegProblem {
        from: m.base.config,
        to: target(m),
        limits,
        wind,
        start_s: 0.0,
        obstacles,
    }
}

#[test]
#[ignore]
fn explore() {
    for (name, m, wind) in [
        ("S2", s2(), None),
        ("S1 0", s1(), Some(0.0)),
        ("S1 0.3", s1(), Some(0.3)),
        ("S1 1.5", s1(), Some(1.5)),
        ("S1 -1.5", s1(), Some(-1.5)),
        ("S1 pw", s1(), None),
    ] {
        if let Ok(only) = std::env::var("COL_ONLY") {
            if only != name {
                continue;
            }
        }
        let w = match wind {
            Some(v) => WindField::constant(Vector3::new(v, 0.0, 0.0)),
            None => WindField::new(&m.wind),
        };
        let obstacles = m.obstacles.clone();
        let p = leg(&m, &m.limits, &w, &obstacles);
        for defects in [Defects::Trapezoidal, Defects::HermiteSimpson] {
            if std::env::var("COL_HS").is_ok() != (defects == Defects::HermiteSimpson) {
                continue;
            }
            let o = Options {
                defects,
                ..Options::default()
            };
            let t = std::time::Instant::now();
            let r = solve(&p, &o, None);
            let ms = t.elapsed().as_secs_f64() * 1e3;
            match r {
                Ok(s) => println!(
                    "{name} {defects:?}: T {:.6} k {} it {} total it {} defect {:e} kkt {:e} reint {:.4} ms {ms:.1} phases {:?}",
                    s.duration_s, s.winding, s.iterations, s.total_iterations, s.defect_residual, s.kkt_residual, s.reintegration_error_m, s.phase_durations_s
                ),
                Err(e) => println!("{name} {defects:?}: {e} ms {ms:.1}"),
            }
        }
    }
}

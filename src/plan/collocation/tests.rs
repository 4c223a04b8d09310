//! Tests of the collocation planner against the peer's figures and the checker.

use super::transcription::{Phase, Transcription};
use super::*;
use crate::ir::{Limits, Mission, Obstacles};
use crate::plan::trajectory::Tolerance;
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

/// A planar pier scenario: the straight line from start to goal passes 0.3 m from the axis of
/// a 2 m cylinder; the clearance is 1 m.
fn pier() -> (
    Limits,
    Obstacles,
    crate::ir::Configuration,
    crate::ir::Configuration,
) {
    let m = s2();
    let mut limits = m.limits;
    limits.speed_mps = crate::ir::Interval { min: 0.2, max: 2.0 };
    limits.turn_rate_radps = crate::ir::Interval {
        min: -0.5,
        max: 0.5,
    };
    limits.accel_mps2 = crate::ir::Interval {
        min: -0.5,
        max: 0.5,
    };
    let obstacles = Obstacles {
        clearance_m: 1.0,
        items: vec![crate::ir::Obstacle {
            name: "pier".into(),
            shape: crate::ir::Shape::Cylinder {
                center_m: nalgebra::Vector2::new(10.0, 0.3),
                radius_m: 2.0,
                z_min_m: -10.0,
                z_max_m: 30.0,
            },
            span: m.base.span,
        }],
    };
    let mut from = m.base.config;
    from.position_m = Vector3::zeros();
    from.heading_rad = 0.0;
    from.speed_mps = 1.0;
    let mut to = from;
    to.position_m = Vector3::new(20.0, 0.0, 0.0);
    (limits, obstacles, from, to)
}

/// Every sample within every limit to 1e-9, at the boundary configurations, and outside the
/// clearance: the independent checker with the acceptance tolerance, plus the explicit
/// clearance distance.
fn assert_respects(s: &Solution, p: &LegProblem) {
    let tol = Tolerance {
        limit: 1e-9,
        boundary: 1e-6,
        clearance_m: 1e-9,
    };
    if let Err(v) = trajectory::verify(&s.trajectory, p, &tol) {
        panic!("{v}");
    }
    for sample in &s.trajectory.samples {
        for o in &p.obstacles.items {
            assert!(o.shape.distance(&sample.position_m) >= p.obstacles.clearance_m - 1e-9);
        }
    }
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b
}

/// The peer's optimum on the same grid, `results.json` (`heading_mod_2pi.T_opt`, trapezoidal,
/// N = 50). The acceptance bound is 0.5 %; both solve the same NLP, so a correct SQP lands
/// much closer (1e-6 relative when both find the same local optimum).
const PEER_TOL: f64 = 5e-3;

fn s1_case(wind: Option<f64>, windings: u32) -> Solution {
    let m = s1();
    let w = match wind {
        Some(v) => WindField::constant(Vector3::new(v, 0.0, 0.0)),
        None => WindField::new(&m.wind),
    };
    let p = leg(&m, &m.limits, &w, &m.obstacles);
    let o = Options {
        windings,
        ..Options::for_mission(&m)
    };
    match solve(&p, &o, None) {
        Ok(s) => {
            assert_respects(&s, &p);
            s
        }
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn s2_matches_the_peer_and_respects_every_limit() {
    let m = s2();
    let w = WindField::new(&m.wind);
    let p = leg(&m, &m.limits, &w, &m.obstacles);
    for (defects, peer) in [
        (Defects::Trapezoidal, 14.68831164600287),
        (Defects::HermiteSimpson, 14.683526429869804),
    ] {
        let o = Options {
            defects,
            ..Options::default()
        };
        let s = match solve(&p, &o, None) {
            Ok(s) => s,
            Err(e) => panic!("{defects:?}: {e}"),
        };
        assert!(
            relative(s.duration_s, peer) < PEER_TOL,
            "{defects:?}: {}",
            s.duration_s
        );
        assert_eq!(s.winding, 0);
        assert!(s.failed_windings.is_empty());
        assert!(s.defect_residual <= o.tol_defect);
        assert!(s.reintegration_error_m <= o.reintegration_tol_m);
        assert_respects(&s, &p);
    }
}

#[test]
fn s1_still_air_is_limited_by_the_climb() {
    // Only the winning winding in debug builds (the others are the release tests below).
    let s = s1_case(Some(0.0), 0);
    assert!(
        relative(s.duration_s, 16.424245121662057) < PEER_TOL,
        "{}",
        s.duration_s
    );
    // Above the analytic bound of the climb (16.41146 s) by the trapezoidal error only.
    assert!(s.duration_s > 16.41146 && s.duration_s < 16.41146 * 1.001);
}

#[test]
#[cfg_attr(debug_assertions, ignore = "slow in debug: run with --release")]
fn s1_constant_winds_match_the_peer_with_the_fastest_winding() {
    // Peer `heading_mod_2pi.T_opt` and its best k: the tailwind needs one loop (k = 1).
    for (wx, peer, k) in [
        (0.0, 16.424245121662057, 0),
        (0.3, 16.424245121616458, 0),
        (1.5, 16.424245121638606, 1),
        (-1.5, 16.424245121472552, 0),
    ] {
        let s = s1_case(Some(wx), 1);
        assert!(
            relative(s.duration_s, peer) < PEER_TOL,
            "Wx {wx}: {}",
            s.duration_s
        );
        assert_eq!(s.winding, k, "Wx {wx}");
        assert!(
            s.failed_windings.is_empty(),
            "Wx {wx}: {:?}",
            s.failed_windings
        );
    }
}

#[test]
#[cfg_attr(debug_assertions, ignore = "slow in debug: run with --release")]
fn s1_piecewise_wind_matches_the_peer_multi_phase() {
    let s = s1_case(None, 1);
    // Peer exact multi-phase, hypothesis 2 (the leg ends after the 10 s switch), k = 1.
    assert!(
        relative(s.duration_s, 16.41042467056249) < PEER_TOL,
        "{}",
        s.duration_s
    );
    assert_eq!(s.phase_durations_s.len(), 2);
    assert!((s.phase_durations_s[0] - 10.0).abs() < 1e-12);
    assert_eq!(s.winding, 1);
}

#[test]
fn the_pier_is_flown_around_with_the_clearance() {
    let (limits, obstacles, from, to) = pier();
    let w = WindField::constant(Vector3::zeros());
    let p = LegProblem {
        from,
        to,
        limits: &limits,
        wind: &w,
        start_s: 0.0,
        obstacles: &obstacles,
    };
    let o = Options {
        intervals: 30,
        windings: 0,
        ..Options::default()
    };
    let s = match solve(&p, &o, None) {
        Ok(s) => s,
        Err(e) => panic!("{e}"),
    };
    assert_respects(&s, &p);
    // The detour is real: some sample is off the straight line by more than the pier's
    // radius plus the clearance minus its 0.3 m offset.
    let off = s
        .trajectory
        .samples
        .iter()
        .map(|x| x.position_m.y.abs())
        .fold(0.0, f64::max);
    assert!(off > 2.7 - 1e-6, "{off}");
    // Without the pier the same leg is faster.
    let none = Obstacles {
        clearance_m: 1.0,
        items: Vec::new(),
    };
    let free = LegProblem {
        obstacles: &none,
        ..p
    };
    match solve(&free, &o, None) {
        Ok(f) => assert!(f.duration_s < s.duration_s),
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn a_warm_start_from_the_solution_converges_at_once_to_the_same_time() {
    let m = s2();
    let w = WindField::new(&m.wind);
    let p = leg(&m, &m.limits, &w, &m.obstacles);
    let o = Options::default();
    let (a, b) = match solve(&p, &o, None)
        .and_then(|a| solve(&p, &o, Some(&a.trajectory)).map(|b| (a, b)))
    {
        Ok(x) => x,
        Err(e) => panic!("{e}"),
    };
    assert!(
        relative(b.duration_s, a.duration_s) < 1e-6,
        "{} vs {}",
        b.duration_s,
        a.duration_s
    );
    assert!(
        b.iterations < a.iterations,
        "{} vs {}",
        b.iterations,
        a.iterations
    );
}

#[test]
fn failures_are_diagnostics_with_stable_codes() {
    use miette::Diagnostic;
    let m = s2();
    let w = WindField::new(&m.wind);
    let p = leg(&m, &m.limits, &w, &m.obstacles);
    let code = |e: &CollocationError| e.code().map(|c| c.to_string()).unwrap_or_default();
    // N = 0.
    let bad = Options {
        intervals: 0,
        ..Options::default()
    };
    match solve(&p, &bad, None) {
        Err(e) => assert_eq!(code(&e), "plan::collocation::invalid"),
        Ok(_) => panic!("N = 0 solved"),
    }
    // A target inside the clearance of an obstacle.
    let (limits, obstacles, from, _) = pier();
    let mut to = from;
    to.position_m = Vector3::new(10.0, 2.5, 0.0);
    let q = LegProblem {
        from,
        to,
        limits: &limits,
        wind: &w,
        start_s: 0.0,
        obstacles: &obstacles,
    };
    match solve(&q, &Options::default(), None) {
        Err(e) => assert_eq!(code(&e), "plan::collocation::infeasible"),
        Ok(_) => panic!("a target inside the clearance solved"),
    }
    // A re-integration tolerance below the trapezoidal error (1.7 mm at N = 50).
    let strict = Options {
        reintegration_tol_m: 1e-6,
        ..Options::default()
    };
    match solve(&p, &strict, None) {
        Err(e) => assert_eq!(code(&e), "plan::collocation::reintegration"),
        Ok(_) => panic!("re-integration passed at 1e-6 m"),
    }
    // An iteration budget too small to converge.
    let short = Options {
        max_iterations: 2,
        ..Options::default()
    };
    match solve(&p, &short, None) {
        Err(e) => assert_eq!(code(&e), "plan::collocation::not_converged"),
        Ok(_) => panic!("converged in 2 iterations"),
    }
}

fn transcriptions() -> Vec<Transcription> {
    let mut out = Vec::new();
    for model in [Model::Spatial, Model::Planar] {
        for defects in [Defects::Trapezoidal, Defects::HermiteSimpson] {
            let phases = vec![
                Phase {
                    wind_mps: Vector3::new(0.3, -0.2, 0.1),
                    intervals: 3,
                    fixed_s: Some(4.0),
                },
                Phase {
                    wind_mps: Vector3::new(1.5, 0.4, 0.0),
                    intervals: 2,
                    fixed_s: None,
                },
            ];
            out.push(Transcription::new(model, defects, phases));
        }
    }
    out
}

fn random_z(tr: &Transcription, rng: &mut crate::testing::Rng) -> Vec<f64> {
    let mut z: Vec<f64> = (0..tr.n_vars()).map(|_| 2.0 * rng.uniform()).collect();
    let d = tr.d_col();
    z[d] = 3.0 + rng.uniform();
    for p in 0..tr.points.len() {
        // Positive speeds, as in every feasible point.
        z[tr.x_col(p) + tr.nx() - 1] = 1.5 + rng.uniform();
    }
    z
}

fn dense_jacobian(tr: &Transcription, z: &[f64]) -> Vec<Vec<f64>> {
    let mut j = vec![vec![0.0; tr.n_vars()]; tr.n_defects()];
    let mut seen = std::collections::HashSet::new();
    tr.jacobian(z, &mut |r, c, v| {
        assert!(seen.insert((r, c)), "duplicate entry ({r}, {c})");
        j[r][c] = v;
    });
    j
}

#[test]
fn defect_jacobians_match_central_differences() {
    let mut rng = crate::testing::Rng(5);
    for tr in transcriptions() {
        let z = random_z(&tr, &mut rng);
        let j = dense_jacobian(&tr, &z);
        let m = tr.n_defects();
        let (mut cp, mut cm) = (vec![0.0; m], vec![0.0; m]);
        for col in 0..tr.n_vars() {
            let e = 1e-6;
            let (mut zp, mut zm) = (z.clone(), z.clone());
            zp[col] += e;
            zm[col] -= e;
            tr.defects(&zp, &mut cp);
            tr.defects(&zm, &mut cm);
            for r in 0..m {
                let num = (cp[r] - cm[r]) / (2.0 * e);
                // Central differences, step 1e-6 on trigonometric terms of size ~h V ~ 3:
                // truncation ~e^2 h V ~ 1e-12, rounding ~1e-16 * 10 / e ~ 1e-9.
                assert!(
                    (num - j[r][col]).abs() < 1e-7,
                    "{:?} {:?}: d c{r} / d z{col}: {} vs {num}",
                    tr.model,
                    tr.defects,
                    j[r][col]
                );
            }
        }
    }
}

#[test]
fn attitude_hessians_match_differences_of_the_jacobian() {
    let mut rng = crate::testing::Rng(9);
    for tr in transcriptions() {
        let z = random_z(&tr, &mut rng);
        let y: Vec<f64> = (0..tr.n_defects()).map(|_| rng.uniform()).collect();
        let grad = |z: &[f64]| -> Vec<f64> {
            let j = dense_jacobian(&tr, z);
            (0..tr.n_vars())
                .map(|c| (0..tr.n_defects()).map(|r| y[r] * j[r][c]).sum())
                .collect()
        };
        let (nu, np) = (tr.nu(), tr.model.npos());
        let mut blocks = vec![Vec::new(); tr.points.len()];
        tr.attitude_hessians(&z, &y, &mut |p, h| blocks[p] = h.to_vec());
        for (p, block) in blocks.iter().enumerate() {
            for a in 0..nu {
                let col = tr.x_col(p) + np + a;
                let e = 1e-6;
                let (mut zp, mut zm) = (z.clone(), z.clone());
                zp[col] += e;
                zm[col] -= e;
                let (gp, gm) = (grad(&zp), grad(&zm));
                for b in 0..nu {
                    let row = tr.x_col(p) + np + b;
                    let num = (gp[row] - gm[row]) / (2.0 * e);
                    // Same step and error budget as the Jacobian test.
                    assert!(
                        (num - block[b * nu + a]).abs() < 1e-7,
                        "{:?} {:?} point {p}: H[{b}][{a}] = {} vs {num}",
                        tr.model,
                        tr.defects,
                        block[b * nu + a]
                    );
                }
            }
        }
    }
}

/// A bridge leg (`missions/bridge-inspection.mission`, "P3 south" to "soffit span 3") whose
/// winding k = +1 does not converge: its SQP
/// gets stuck at a point it cannot leave (penalty and proximal weight at their caps), which
/// the stall test ends long before the iteration budget. The leg is still solved by another
/// winding.
#[test]
fn a_stalled_winding_stops_before_the_iteration_budget() {
    let m = mission(include_str!("../../../missions/bridge-inspection.mission"));
    let node = |name: &str| match &m.task {
        crate::ir::Task::Inspect(w) => match w.iter().find(|n| n.name == name) {
            Some(n) => n.config,
            None => panic!("no point {name}"),
        },
        _ => panic!("not an inspection mission"),
    };
    let wind = WindField::new(&m.wind);
    let p = LegProblem {
        from: node("P3 south"),
        to: node("soffit span 3"),
        limits: &m.limits,
        wind: &wind,
        start_s: 0.0,
        obstacles: &m.obstacles,
    };
    let o = Options::for_mission(&m);
    match solve(&p, &o, crate::plan::geometric::plan(&p).ok().as_ref()) {
        Ok(s) => {
            assert!(
                !s.failed_windings.is_empty(),
                "{:?} {}",
                s.failed_windings,
                s.total_iterations
            );
            // Without the stall test the failed winding alone runs the whole budget from each
            // of its coarse grid's two starts (the fast leg and the straight line, `search`);
            // with it, every winding together stays below those two budgets. (About 100: the
            // windings run in parallel and abandon each other by the time they finish, so the
            // count varies by a few iterations from run to run.)
            assert!(
                s.total_iterations < 2 * o.max_iterations,
                "{} iterations",
                s.total_iterations
            );
        }
        Err(e) => panic!("{e}"),
    }
}

/// S1 in its piecewise wind (the peer's "pw-exact"), the literal final heading only (k = 0)
/// from the straight-line guess: the coarse program's SQP reaches a point it cannot leave
/// (steps rejected with the proximal weight and the penalty at their caps, the multipliers
/// moved only by the QP's round-off) and ran its whole budget of 100 iterations there, then the
/// fine one 33 more; stopped after a few such rejections, the whole leg stays below one budget.
#[test]
fn a_stuck_program_stops_after_a_few_rejections_at_the_cap() {
    let m = s1();
    let wind = WindField::new(&m.wind);
    let p = leg(&m, &m.limits, &wind, &m.obstacles);
    let o = Options {
        windings: 0,
        ..Options::default()
    };
    let s = solve(&p, &o, None).expect("a hypothesis of the wind phases converges");
    assert!(
        s.total_iterations < o.max_iterations,
        "{} iterations",
        s.total_iterations
    );
}

/// A mission's plan is trusted to a fifth of its spatial re-planning threshold: 0.1 m for S1
/// (0.5 m, the default's figure), 0.3 m for the bridge (1.5 m); N is the planner's.
#[test]
fn the_reintegration_tolerance_is_a_fifth_of_the_position_tolerance() {
    let s1 = Options::for_mission(&s1());
    assert!((s1.reintegration_tol_m - Options::default().reintegration_tol_m).abs() < 1e-12);
    let bridge = mission(include_str!("../../../missions/bridge-inspection.mission"));
    let o = Options::for_mission(&bridge);
    assert!((o.reintegration_tol_m - 0.3).abs() < 1e-12);
    assert_eq!(o.intervals, 60);
}

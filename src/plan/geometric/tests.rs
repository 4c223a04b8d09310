//! End-to-end tests of the generator against the independent checker (`plan::trajectory::verify`)
//! and against closed forms.

use super::*;
use crate::ir::{Configuration, Interval, Limits, Obstacle, Obstacles, Shape, VerticalLimits};
use crate::model::kinematic::closed_form;
use crate::plan::trajectory::{verify, Tolerance};
use crate::testing::Rng;
use crate::wind::WindField;
use nalgebra::{Vector2, Vector3};
use std::f64::consts::{FRAC_PI_2, PI};

/// Thesis Table 3.5 (Example 3.1) and the peer's S3 (random pairs): V in [0.01, 1] m/s,
/// V-dot in [-0.12, 0.12] m/s^2, chi-dot bound given.
fn planar_limits(turn_deg_s: f64) -> Limits {
    Limits {
        speed_mps: Interval {
            min: 0.01,
            max: 1.0,
        },
        vertical: None,
        turn_rate_radps: Interval {
            min: -turn_deg_s.to_radians(),
            max: turn_deg_s.to_radians(),
        },
        accel_mps2: Interval {
            min: -0.12,
            max: 0.12,
        },
        span: Default::default(),
    }
}

/// Thesis Tables 3.7/3.8 (the peer's S1).
pub(super) fn s1_limits() -> Limits {
    Limits {
        speed_mps: Interval { min: 0.1, max: 4.0 },
        vertical: Some(VerticalLimits {
            path_angle_rad: Interval {
                min: -0.35,
                max: 0.35,
            },
            climb_rate_radps: Interval {
                min: -0.26,
                max: 0.26,
            },
        }),
        turn_rate_radps: Interval {
            min: -0.52,
            max: 0.52,
        },
        accel_mps2: Interval {
            min: -1.25,
            max: 1.25,
        },
        span: Default::default(),
    }
}

fn config(x: f64, y: f64, z: f64, gamma: f64, chi: f64, v: f64) -> Configuration {
    Configuration {
        position_m: Vector3::new(x, y, z),
        path_angle_rad: gamma,
        heading_rad: chi.rem_euclid(std::f64::consts::TAU),
        speed_mps: v,
    }
}

fn no_obstacles() -> Obstacles {
    Obstacles {
        clearance_m: 0.0,
        items: Vec::new(),
    }
}

fn problem<'a>(
    from: Configuration,
    to: Configuration,
    limits: &'a Limits,
    wind: &'a WindField,
    obstacles: &'a Obstacles,
) -> LegProblem<'a> {
    LegProblem {
        from,
        to,
        limits,
        wind,
        start_s: 0.0,
        obstacles,
    }
}

/// Plans, checks with the independent checker at the acceptance tolerances and returns the
/// trajectory.
fn planned(p: &LegProblem) -> Trajectory {
    let traj = match plan(p) {
        Ok(t) => t,
        Err(e) => panic!("{e} for {:?} -> {:?}", p.from, p.to),
    };
    if let Err(v) = verify(&traj, p, &Tolerance::default()) {
        panic!("{v} for {:?} -> {:?}", p.from, p.to);
    }
    traj
}

#[test]
fn thesis_example_3_1_takes_about_15_s() {
    let source = include_str!("../../../missions/example-3-1.mission");
    let mission = crate::check_source(source).mission.unwrap();
    let crate::ir::Task::Waypoints(points) = &mission.task else {
        panic!("Example 3.1 is a waypoint mission");
    };
    let wind = WindField::new(&mission.wind);
    let p = problem(
        mission.base.config,
        points[0].config,
        &mission.limits,
        &wind,
        &mission.obstacles,
    );
    let traj = planned(&p);
    let t = traj.duration_s();
    eprintln!("Example 3.1: {t} s, {} samples", traj.samples.len());
    // The optimum is 14.6838 s (peer S2, Hermite-Simpson N = 100/200, to about 1e-4 s); the
    // thesis's sub-optimal trajectory about 15 s. Here the spiral-tangent-spiral leg with the
    // saturating spirals is the optimum's structure: no faster than the optimum less the
    // peer's discretisation error, no slower than the thesis's figure.
    assert!(t > 14.6836 && t < 15.0, "{t}");
    let lt = leg_time(&p).unwrap();
    // The same leg: the time of the last sample is the sum the leg time computes.
    assert!((lt - t).abs() < 1e-9, "{lt} vs {t}");
}

/// A random planar pair of the peer's S3 distribution (start at the origin, target in a 20 m
/// square), with some very close ones.
fn random_pair(rng: &mut Rng, close: bool) -> (Configuration, Configuration) {
    let scale = if close { 0.5 } else { 10.0 };
    let from = config(
        0.0,
        0.0,
        0.0,
        0.0,
        PI * rng.uniform(),
        0.525 + 0.475 * rng.uniform(),
    );
    let to = config(
        scale * rng.uniform(),
        scale * rng.uniform(),
        0.0,
        0.0,
        PI * rng.uniform(),
        0.525 + 0.475 * rng.uniform(),
    );
    (from, to)
}

#[test]
fn random_pairs_keep_every_limit_and_reach_the_target() {
    let limits = planar_limits(20.0);
    let calm = WindField::constant(Vector3::zeros());
    let obstacles = no_obstacles();
    let mut rng = Rng(0x5eed_0001);
    for i in 0..300 {
        let (from, to) = random_pair(&mut rng, i % 3 == 0);
        let p = problem(from, to, &limits, &calm, &obstacles);
        planned(&p);
    }
}

#[test]
fn samples_follow_the_model_between_them() {
    // Planar calm and windy legs: between two samples the control is constant, so the closed
    // form from one sample must give the next. Closed forms of size ~10 m: 1e-9 m.
    let limits = planar_limits(20.0);
    let obstacles = no_obstacles();
    let mut rng = Rng(0x5eed_0002);
    for wind in [Vector3::zeros(), Vector3::new(0.3, -0.2, 0.0)] {
        let field = WindField::constant(wind);
        for _ in 0..30 {
            let (from, to) = random_pair(&mut rng, false);
            let traj = planned(&problem(from, to, &limits, &field, &obstacles));
            for pair in traj.samples.windows(2) {
                let (a, b) = (&pair[0], &pair[1]);
                let x0 = [a.position_m.x, a.position_m.y, a.heading_rad, a.speed_mps];
                let dt = b.t_s - a.t_s;
                let (w, acc) = (a.control.y, a.control.z);
                let x1 = if w == 0.0 {
                    closed_form::straight(x0, acc, (wind.x, wind.y), dt)
                } else {
                    closed_form::spiral(x0, w, acc, (wind.x, wind.y), dt)
                };
                assert!((x1[0] - b.position_m.x).abs() < 1e-9, "{a:?} -> {b:?}");
                assert!((x1[1] - b.position_m.y).abs() < 1e-9);
                assert!((x1[2] - b.heading_rad).abs() < 1e-9);
                assert!((x1[3] - b.speed_mps).abs() < 1e-9);
            }
        }
    }
}

#[test]
fn coincident_and_reversed_configurations_get_a_trajectory() {
    // The thesis's failure case: configurations too close for spiral-tangent-spiral.
    let limits = planar_limits(10.0);
    let calm = WindField::constant(Vector3::zeros());
    let obstacles = no_obstacles();
    let a = config(1.0, 2.0, 0.0, 0.0, 0.3, 0.5);
    for b in [
        a,
        config(1.0, 2.0, 0.0, 0.0, 0.3 + PI, 0.5),
        config(1.05, 2.0, 0.0, 0.0, 0.3, 0.02),
        config(1.0, 2.1, 0.0, 0.0, 2.0, 1.0),
    ] {
        planned(&problem(a, b, &limits, &calm, &obstacles));
    }
}

#[test]
fn the_target_heading_is_reached_modulo_a_full_turn() {
    // A target straight ahead with the start's heading plus 2 pi: the fastest winding is no
    // turn at all, Appendix B's straight alone: 0.5 -> 1 m/s takes 4.1667 s and 3.125 m,
    // 1 -> 0.5 m/s as much, so 20 m takes 8.3333 + 13.75 s.
    let limits = planar_limits(10.0);
    let calm = WindField::constant(Vector3::zeros());
    let obstacles = no_obstacles();
    let from = config(0.0, 0.0, 0.0, 0.0, 0.0, 0.5);
    let mut to = config(20.0, 0.0, 0.0, 0.0, 0.0, 0.5);
    to.heading_rad = std::f64::consts::TAU - 1e-13;
    let traj = planned(&problem(from, to, &limits, &calm, &obstacles));
    let expected = 2.0 * 0.5 / 0.12 + (20.0 - 2.0 * 3.125);
    // A root of the tangent equation at theta ~ 1e-13: times within 1e-9 s.
    assert!(
        (traj.duration_s() - expected).abs() < 1e-9,
        "{}",
        traj.duration_s()
    );
}

#[test]
fn constant_wind_reaches_the_target_on_the_ground() {
    let limits = planar_limits(20.0);
    let obstacles = no_obstacles();
    let mut rng = Rng(0x5eed_0003);
    for wind in [Vector3::new(0.3, 0.0, 0.0), Vector3::new(-0.2, 0.4, 0.0)] {
        let field = WindField::constant(wind);
        for _ in 0..50 {
            let (from, to) = random_pair(&mut rng, false);
            planned(&problem(from, to, &limits, &field, &obstacles));
        }
    }
    let strong = WindField::constant(Vector3::new(1.5, 0.0, 0.0));
    let (from, to) = random_pair(&mut rng, false);
    let err = plan(&problem(from, to, &limits, &strong, &obstacles));
    assert!(matches!(err, Err(GeometricError::WindTooStrong { .. })));
}

#[test]
fn thesis_tables_3_7_3_8_climb_in_3d() {
    let limits = s1_limits();
    let obstacles = no_obstacles();
    let from = config(0.0, 0.0, 0.0, 0.25, 0.5, 2.0);
    let to = config(16.0, 14.0, 20.0, 0.0, 0.0, 0.5);
    for wind in [0.0, 0.3, 1.5, -1.5] {
        let field = WindField::constant(Vector3::new(wind, 0.0, 0.0));
        let traj = planned(&problem(from, to, &limits, &field, &obstacles));
        eprintln!("S1, Wx = {wind} m/s: {} s", traj.duration_s());
        // 16.4115 s is the analytic lower bound of any wind (peer README).
        assert!(traj.duration_s() > 16.41, "{}", traj.duration_s());
    }
}

#[test]
fn random_3d_pairs_keep_every_limit() {
    let limits = s1_limits();
    let obstacles = no_obstacles();
    let field = WindField::constant(Vector3::new(0.5, -0.3, 0.1));
    let mut rng = Rng(0x5eed_0004);
    for _ in 0..60 {
        let from = config(
            0.0,
            0.0,
            0.0,
            0.3 * rng.uniform(),
            PI * rng.uniform(),
            2.0 + 1.9 * rng.uniform(),
        );
        let to = config(
            30.0 * rng.uniform(),
            30.0 * rng.uniform(),
            15.0 * rng.uniform(),
            0.3 * rng.uniform(),
            PI * rng.uniform(),
            2.0 + 1.9 * rng.uniform(),
        );
        planned(&problem(from, to, &limits, &field, &obstacles));
    }
}

#[test]
fn a_pier_between_start_and_goal_is_flown_around() {
    let limits = planar_limits(20.0);
    let calm = WindField::constant(Vector3::zeros());
    let clear = no_obstacles();
    let pier = Obstacles {
        clearance_m: 0.5,
        items: vec![Obstacle {
            name: "pier".into(),
            shape: Shape::Cylinder {
                center_m: Vector2::new(10.0, 0.0),
                radius_m: 1.0,
                z_min_m: -10.0,
                z_max_m: 30.0,
            },
            span: Default::default(),
        }],
    };
    let from = config(0.0, 0.0, 0.0, 0.0, 0.0, 0.5);
    let to = config(20.0, 0.0, 0.0, 0.0, 0.0, 0.5);
    let direct = planned(&problem(from, to, &limits, &calm, &clear));
    // The direct leg goes through the pier ...
    let p = problem(from, to, &limits, &calm, &pier);
    assert!(verify(&direct, &p, &Tolerance::default()).is_err());
    // ... the planned one around it, with the clearance (checked by `planned`).
    let around = planned(&p);
    assert!(around.duration_s() > direct.duration_s());
    // leg_time prices the leg at the clearance, without the tracking margin.
    let at_clearance = plan_with(&p, &at_clearance()).unwrap();
    assert!((leg_time(&p).unwrap() - at_clearance.duration_s()).abs() < 1e-9);
    // With the margin (TRACKING_MARGIN_M: the ends have 8.5 m of room, 9 m from the pier's
    // surface less its 0.5 m clearance) the leg keeps it: its least distance to the pier's
    // surface is the clearance plus the margin (to 1e-6 m, above the check's 1e-7 m), and the
    // leg at the clearance comes nearer.
    let margin = p.tracking_margin_m();
    assert!(margin > 0.0);
    let least = |t: &Trajectory| {
        t.samples
            .iter()
            .map(|s| pier.items[0].shape.distance(&s.position_m))
            .fold(f64::INFINITY, f64::min)
    };
    assert!(least(&around) >= 0.5 + margin - 1e-6, "{}", least(&around));
    assert!(
        least(&at_clearance) < 0.5 + margin,
        "{}",
        least(&at_clearance)
    );
}

/// The generator's options without the tracking margin: the leg `leg_time` prices.
fn at_clearance() -> Options {
    Options {
        tracking_margin: false,
        ..Options::default()
    }
}

#[test]
fn a_target_inside_the_clearance_is_blocked() {
    let limits = planar_limits(20.0);
    let calm = WindField::constant(Vector3::zeros());
    let pier = Obstacles {
        clearance_m: 0.5,
        items: vec![Obstacle {
            name: "pier".into(),
            shape: Shape::Cylinder {
                center_m: Vector2::new(10.0, 0.0),
                radius_m: 1.0,
                z_min_m: -10.0,
                z_max_m: 30.0,
            },
            span: Default::default(),
        }],
    };
    let from = config(0.0, 0.0, 0.0, 0.0, 0.0, 0.5);
    let to = config(10.0, 1.2, 0.0, 0.0, 0.0, 0.5);
    let err = plan(&problem(from, to, &limits, &calm, &pier));
    // The fail-fast test proves it: the target is inside the clearance, so is every arrival.
    assert!(
        matches!(err, Err(GeometricError::Trapped { ref obstacle, end: reach::End::Arrival }) if obstacle == "pier"),
        "{err:?}"
    );
}

#[test]
fn limits_without_both_turn_directions_are_refused() {
    let mut limits = planar_limits(20.0);
    limits.turn_rate_radps.min = 0.0;
    let calm = WindField::constant(Vector3::zeros());
    let obstacles = no_obstacles();
    let from = config(0.0, 0.0, 0.0, 0.0, 0.0, 0.5);
    let err = leg_time(&problem(from, from, &limits, &calm, &obstacles));
    assert!(matches!(err, Err(GeometricError::UnsupportedLimits { .. })));
}

#[derive(serde::Deserialize)]
struct Reference {
    pairs: Vec<ReferencePair>,
}

#[derive(serde::Deserialize)]
#[allow(non_snake_case)]
struct ReferencePair {
    chi0: f64,
    V0: f64,
    xf: f64,
    yf: f64,
    chif: f64,
    Vf: f64,
    T_opt: f64,
}

/// Sorted fast / optimal time ratios over the reference pairs, each leg checked.
fn reference_ratios(options: &Options) -> Vec<f64> {
    let text = include_str!("../../../tests/data/trajectory/random-pairs.json");
    let reference: Reference = serde_json::from_str(text).unwrap();
    let limits = planar_limits(20.0);
    let calm = WindField::constant(Vector3::zeros());
    let obstacles = no_obstacles();
    let mut ratios: Vec<f64> = reference
        .pairs
        .iter()
        .map(|r| {
            let from = config(0.0, 0.0, 0.0, 0.0, r.chi0, r.V0);
            let to = config(r.xf, r.yf, 0.0, 0.0, r.chif, r.Vf);
            let p = problem(from, to, &limits, &calm, &obstacles);
            let traj = plan_with(&p, options).unwrap();
            assert!(verify(&traj, &p, &Tolerance::default()).is_ok());
            traj.duration_s() / r.T_opt
        })
        .collect();
    ratios.sort_by(f64::total_cmp);
    ratios
}

#[test]
fn random_pairs_are_within_10_percent_of_the_optimum_in_the_median() {
    // 200 random planar pairs with their minimum times from the CasADi peer (S3, see the
    // file's `source`). Print the figures with `-- --nocapture`.
    let mut exhaustive = Options::default();
    exhaustive.search.all_turn_pairs = true;
    for (name, options) in [
        ("Appendix A turns", Options::default()),
        ("all turn pairs", exhaustive),
    ] {
        let ratios = reference_ratios(&options);
        let n = ratios.len();
        let median = 0.5 * (ratios[n / 2 - 1] + ratios[n / 2]);
        eprintln!(
            "{name}: fast / optimal time over {n} pairs: min {:.4}, median {median:.4}, \
             90th percentile {:.4}, max {:.4}",
            ratios[0],
            ratios[n * 9 / 10 - 1],
            ratios[n - 1]
        );
        // The peer's optimum is a collocation solution (HS N = 100, within ~1e-3 relative of
        // the continuous optimum): a ratio can dip that far below 1, no further.
        assert!(ratios[0] > 0.99, "{}", ratios[0]);
        assert!(median <= 1.10, "{median}");
    }
}

#[test]
fn odd_inputs_give_errors_or_valid_trajectories_never_panics() {
    // Random limits (including degenerate and non-finite ones) and configurations: whatever
    // comes back is either an error or a trajectory the checker accepts.
    let mut rng = Rng(0x5eed_0005);
    let calm = WindField::constant(Vector3::zeros());
    let obstacles = no_obstacles();
    let odd = [0.0, -1.0, f64::NAN, f64::INFINITY, 1e-9, 1e3];
    for i in 0..200 {
        let pick = |rng: &mut Rng, x: f64| {
            if rng.below(6) == 0 {
                odd[rng.below(odd.len())]
            } else {
                x
            }
        };
        let u = rng.uniform();
        let vmin = pick(&mut rng, 0.05 + 0.05 * u);
        let u = rng.uniform();
        let vmax = pick(&mut rng, 1.0 + 0.5 * u);
        let limits = Limits {
            speed_mps: Interval {
                min: vmin,
                max: vmax,
            },
            vertical: None,
            turn_rate_radps: Interval {
                min: -pick(&mut rng, 0.3),
                max: pick(&mut rng, 0.3),
            },
            accel_mps2: Interval {
                min: -pick(&mut rng, 0.1),
                max: pick(&mut rng, 0.1),
            },
            span: Default::default(),
        };
        let v = |rng: &mut Rng| {
            let u = rng.uniform();
            pick(rng, 0.5 + 0.4 * u)
        };
        let from = config(0.0, 0.0, 0.0, 0.0, pick(&mut rng, 1.0), v(&mut rng));
        let to = config(
            pick(&mut rng, 5.0),
            3.0 * rng.uniform(),
            0.0,
            0.0,
            2.0,
            v(&mut rng),
        );
        let p = problem(from, to, &limits, &calm, &obstacles);
        if let Ok(traj) = plan(&p) {
            assert!(
                verify(&traj, &p, &Tolerance::default()).is_ok(),
                "case {i}: {limits:?}"
            );
        }
    }
}

#[test]
fn viaduct_pier_legs_fly_around_the_pier_under_the_deck() {
    // missions/viaduct-pier.mission: 3D limits, forecast wind, a pier and a deck with 2 m of
    // clearance. P1-east -> P1-west crosses the pier's axis: the leg must go around it.
    let source = include_str!("../../../missions/viaduct-pier.mission");
    let mission = crate::check_source(source).mission.unwrap();
    let crate::ir::Task::Inspect(points) = &mission.task else {
        panic!("the viaduct mission inspects points");
    };
    let calm = WindField::constant(Vector3::zeros());
    let wind = WindField::new(&mission.wind);
    let mut nodes = vec![mission.base.config];
    nodes.extend(points.iter().map(|n| n.config));
    for (i, pair) in nodes.windows(2).enumerate() {
        for field in [&calm, &wind] {
            let p = problem(pair[0], pair[1], &mission.limits, field, &mission.obstacles);
            match plan(&p) {
                Ok(traj) => {
                    assert!(verify(&traj, &p, &Tolerance::default()).is_ok());
                    eprintln!("viaduct leg {i}: {} s", traj.duration_s());
                }
                // P1-west -> deck-mid starts 1 m outside the clearance, facing the pier, with a
                // 0.3 m/s wind toward it, above V_min = 0.2 m/s: every turn away drifts toward
                // the pier by about 0.3 m/s times the turn's duration (> 1 m for a half turn at
                // 0.52 rad/s), so the fast generator may call it blocked (and only it).
                Err(GeometricError::PathBlocked { obstacle })
                    if i == 2 && !std::ptr::eq(field, &calm) =>
                {
                    assert_eq!(obstacle, "pier P1");
                }
                Err(e) => panic!("viaduct leg {i}: {e}"),
            }
        }
    }
}

/// The bridge example's nodes (base first), limits, wind and obstacles.
fn bridge() -> crate::ir::Mission {
    let source = include_str!("../../../missions/bridge-inspection.mission");
    crate::check_source(source).mission.unwrap()
}

#[test]
fn bridge_pairs_are_verified_and_the_blocked_ones_counted() {
    // missions/bridge-inspection.mission: all 272 ordered pairs of its 17 nodes, as the travel
    // time matrix asks them. Every trajectory passes the checker and lasts what `leg_time`
    // says; the example's configurations are chosen flyable in its wind, so none is blocked
    // (the trapped variant is in the fail-fast test below).
    let mission = bridge();
    let nodes = crate::plan::matrix::mission_nodes(&mission);
    let wind = WindField::new(&mission.wind);
    let mut blocked = Vec::new();
    for (i, a) in nodes.iter().enumerate() {
        for (j, b) in nodes.iter().enumerate() {
            if i == j {
                continue;
            }
            let p = problem(
                a.config,
                b.config,
                &mission.limits,
                &wind,
                &mission.obstacles,
            );
            match plan(&p) {
                Ok(traj) => {
                    if let Err(v) = verify(&traj, &p, &Tolerance::default()) {
                        panic!("{} -> {}: {v}", a.name, b.name);
                    }
                    let t = leg_time(&p).unwrap();
                    // The same leg at the clearance (no tracking margin): the last sample's
                    // time is the sum leg_time computes.
                    let at_clearance = plan_with(&p, &at_clearance()).unwrap();
                    assert!(
                        (t - at_clearance.duration_s()).abs() < 1e-9,
                        "{} -> {}",
                        a.name,
                        b.name
                    );
                }
                Err(GeometricError::PathBlocked { .. }) => blocked.push((i, j)),
                Err(e) => panic!("{} -> {}: {e}", a.name, b.name),
            }
        }
    }
    let names: Vec<_> = blocked
        .iter()
        .map(|&(i, j)| (nodes[i].name.clone(), nodes[j].name.clone()))
        .collect();
    assert!(names.is_empty(), "blocked: {names:?}");
}

/// The bridge with its pier south faces and south fascia faced from a metre or two outside
/// the clearance, the 2 m/s wind pushing toward them: departures no trajectory can make.
fn trapped_bridge() -> crate::ir::Mission {
    let mut m = bridge();
    if let crate::ir::Task::Inspect(points) = &mut m.task {
        for p in points.iter_mut() {
            let c = &mut p.config;
            if p.name.ends_with("south") {
                c.position_m.y = -6.0;
                c.heading_rad = std::f64::consts::FRAC_PI_2;
                c.speed_mps = 0.5;
            } else if p.name == "south fascia" {
                c.position_m.y = -12.0;
                c.heading_rad = std::f64::consts::FRAC_PI_2;
                c.speed_mps = 0.5;
            }
        }
    }
    m
}

#[test]
fn the_fail_fast_test_blocks_only_what_the_exhaustive_search_blocks() {
    // Every bridge pair the fail-fast test (`reach`) proves trapped is blocked by the exhaustive
    // search too (every family, the corridor with its escapes, the escape maneuvers); and the
    // viaduct's. The exhaustive search takes about 0.5 s per blocked pair in release, 5 s in
    // debug builds: there only the first proven pair is searched, all of them with
    // `cargo test --release`.
    let all = !cfg!(debug_assertions);
    let exhaustive = Options {
        fail_fast: false,
        ..Options::default()
    };
    let viaduct = crate::check_source(include_str!("../../../missions/viaduct-pier.mission"))
        .mission
        .unwrap();
    let mut checked = 0;
    for mission in [trapped_bridge(), viaduct] {
        let nodes = crate::plan::matrix::mission_nodes(&mission);
        let wind = WindField::new(&mission.wind);
        for (i, a) in nodes.iter().enumerate() {
            let mut searched = false;
            for (j, b) in nodes.iter().enumerate() {
                if i == j || (searched && !all) || (checked > 0 && !all) {
                    continue;
                }
                let p = problem(
                    a.config,
                    b.config,
                    &mission.limits,
                    &wind,
                    &mission.obstacles,
                );
                let fast = leg_time(&p);
                let Err(GeometricError::Trapped { .. }) = fast else {
                    continue;
                };
                let slow = leg_time_with(&p, &exhaustive);
                assert!(
                    matches!(slow, Err(GeometricError::PathBlocked { .. })),
                    "{} -> {}: {slow:?}",
                    a.name,
                    b.name
                );
                checked += 1;
                searched = true;
            }
        }
    }
    eprintln!("{checked} blocked pairs confirmed by the exhaustive search");
    // Three of the trapped bridge's four faces are proven (the proof's path-angle bound is
    // the model's per second, so a face a dive could leave is not; nor is the viaduct's
    // P1-west: the exhaustive search decides them).
    assert!(checked >= if all { 3 } else { 1 }, "{checked}");
}

/// A bridge deck 12 m wide at 20-23 m on one pier, 2 m of clearance, in 1.5 m/s of wind
/// along it, with the limits of the bridge example.
fn deck() -> (Limits, Obstacles, WindField) {
    let m = bridge();
    let obstacles = Obstacles {
        clearance_m: 2.0,
        items: vec![
            Obstacle {
                name: "deck".into(),
                shape: Shape::Box(crate::ir::Aabb {
                    min_m: Vector3::new(0.0, -6.0, 20.0),
                    max_m: Vector3::new(240.0, 6.0, 23.0),
                }),
                span: Default::default(),
            },
            Obstacle {
                name: "pier".into(),
                shape: Shape::Cylinder {
                    center_m: Vector2::new(120.0, 0.0),
                    radius_m: 2.5,
                    z_min_m: 0.0,
                    z_max_m: 20.0,
                },
                span: Default::default(),
            },
        ],
    };
    (
        m.limits,
        obstacles,
        WindField::constant(Vector3::new(1.5, 0.0, 0.0)),
    )
}

#[test]
fn a_leg_from_beside_the_deck_to_under_it_goes_under_the_edge() {
    // Issue 18's case: 3 m beside the deck's south edge, facing it, to 4 m under the deck on the
    // far side of the pier, either way, in the wind along the deck. The direct leg crosses the
    // deck: the corridor bends under its grown edge.
    let (limits, obstacles, wind) = deck();
    let beside = config(100.0, -11.0, 21.5, 0.0, FRAC_PI_2, 0.5);
    let under = config(140.0, 1.0, 16.0, 0.0, 0.0, 0.5);
    for (a, b) in [(beside, under), (under, beside)] {
        let p = problem(a, b, &limits, &wind, &obstacles);
        let t = planned(&p);
        // Below the deck's grown soffit somewhere on the way, as the corridor goes.
        let lowest = t
            .samples
            .iter()
            .map(|s| s.position_m.z)
            .fold(f64::INFINITY, f64::min);
        assert!(lowest < 18.0, "{lowest}");
        assert!((leg_time(&p).unwrap() - t.duration_s()).abs() < 1e-9);
    }
}

#[test]
fn a_point_beside_a_deck_edge_in_open_air_is_left_and_reached() {
    // Issue 18's `isolated_point`: a point 3 m beside a deck edge, open on three sides, facing
    // along the deck: every leg to and from the points around the deck flies.
    let (limits, obstacles, wind) = deck();
    let edge = config(60.0, -11.0, 21.5, 0.0, 0.0, 1.0);
    let others = [
        config(0.0, -40.0, 0.0, 0.0, FRAC_PI_2, 0.5),
        config(90.0, 0.0, 15.0, 0.0, 0.0, 0.5),
        config(150.0, 12.0, 21.0, 0.0, PI, 0.5),
        config(120.0, 0.0, 28.0, 0.0, 0.0, 0.5),
    ];
    for other in others {
        planned(&problem(edge, other, &limits, &wind, &obstacles));
        planned(&problem(other, edge, &limits, &wind, &obstacles));
    }
}

//! Every diagnostic code of the plan and sim stages, rendered and snapshotted (the codes and
//! their wording are stable). Where a real mission provokes the error cheaply it does; the
//! others (numerical failures no example reaches) are built from their variants, which still
//! pins the message, the code and the help a user sees.

use missionc::control::autopilot::AutopilotError;
use missionc::control::rclf::SynthesisError;
use missionc::ir::Task;
use missionc::model::airship::TrimError;
use missionc::plan::collocation::CollocationError;
use missionc::plan::compile::LegFailure;
use missionc::plan::geometric::GeometricError;
use missionc::plan::{PlanError, Violation};
use missionc::sim::flight::FlightError;
use missionc::sim::plot::PlotError;

fn render<D: miette::Diagnostic + Send + Sync + 'static>(source: &str, e: D) -> String {
    missionc::diagnostic::render_diagnostic("mission.mission", source, e, false)
}

/// The normative example flown by a point mass, which cannot yaw on the spot to leave P1-west.
fn viaduct_point_mass() -> String {
    let source = include_str!("../../missions/viaduct-pier.mission");
    let start = source.find("  vehicle").expect("a vehicle");
    let end = start + source[start..].find("  }\n").expect("its end") + 4;
    format!(
        "{}  vehicle \"kinematic\" point_mass {{\n    endurance 18 min\n  }}\n{}",
        &source[..start],
        &source[end..]
    )
}

#[test]
fn isolated_point() {
    let source = viaduct_point_mass();
    let mut mission = missionc::check_source(&source).mission.expect("checks");
    // P1-west: 1 m outside the clearance, facing the pier, with the 0.3 m/s forecast wind
    // (1.4 x under the deck) pushing toward it.
    let e = missionc::plan::compile(&mission).expect_err("P1-west is isolated");
    let PlanError::Isolated(isolated) = &e else {
        panic!("expected an isolated point, got {e:?}");
    };
    assert_eq!(
        (isolated.point.as_str(), isolated.direction),
        ("P1-west", "leaves")
    );
    assert!(isolated.reason.is_some() && isolated.others.is_empty());
    // The help's change, applied, makes the mission plan.
    let fixes = &isolated.fixes;
    assert_eq!(fixes.len(), 1);
    let Task::Inspect(points) = &mut mission.task else {
        panic!("an inspection");
    };
    let p1_west = points.iter_mut().find(|p| p.name == "P1-west");
    fixes[0].apply(p1_west.expect("P1-west"));
    missionc::plan::compile(&mission).expect("the suggested change plans");
    insta::assert_snapshot!("plan__isolated_point", render(&source, e));
}

/// The viaduct's P1-west as a waypoint flown by a point mass, then the deck's middle: facing
/// the pier 1 m outside its clearance with the wind toward it, no trajectory leaves it.
const TRAPPED_WAYPOINT: &str = r#"
mission "trapped waypoint" {
  vehicle "kinematic" point_mass {
  }
  limits {
    speed      0.2 m/s .. 4 m/s
    path_angle -20 deg .. 20 deg
    climb_rate -15 deg/s .. 15 deg/s
    turn_rate  -30 deg/s .. 30 deg/s
    accel      -1.25 m/s^2 .. 1.25 m/s^2
  }
  wind {
    steady (0.3, 0, 0) m/s from 0 s
  }
  obstacles {
    clearance 2 m
    cylinder "pier P1" center (100, 0) m radius 3 m height 0 m .. 18 m
  }
  base "home" at (0, -40, 0) m heading 90 deg speed 0.5 m/s
  waypoint "P1-west" at (94, 0, 9) m heading 0 deg speed 0.5 m/s
  waypoint "beyond" at (150, 10, 12) m heading 0 deg speed 2 m/s
  planner {
    trajectory fast
  }
}
"#;

#[test]
fn a_waypoint_leg_that_no_method_plans_names_a_change_that_plans() {
    let mut mission = missionc::check_source(TRAPPED_WAYPOINT)
        .mission
        .expect("checks");
    let e = missionc::plan::compile(&mission).expect_err("P1-west cannot be left");
    let PlanError::Leg { from, help, .. } = &e else {
        panic!("expected a leg failure, got {e:?}");
    };
    assert_eq!(from, "P1-west");
    let help = help.as_deref().expect("a help");
    insta::assert_snapshot!("plan__leg_with_fix", render(TRAPPED_WAYPOINT, e.clone()));
    // The help's change, applied to the text as written there, makes the mission plan.
    let fixed = if help.starts_with("plan the mission with `planner { trajectory optimal }`") {
        TRAPPED_WAYPOINT.replace("trajectory fast", "trajectory optimal")
    } else {
        let (point, written) = help
            .strip_prefix("write `")
            .and_then(|h| h.split_once("` with `"))
            .and_then(|(p, rest)| rest.split_once('`').map(|(w, _)| (p, w)))
            .unwrap_or_else(|| panic!("{help}"));
        let line = TRAPPED_WAYPOINT
            .lines()
            .find(|l| l.contains(&format!("waypoint \"{point}\"")))
            .unwrap_or_else(|| panic!("{point}"));
        let (head, _) = line.split_once(" heading ").unwrap_or((line, ""));
        TRAPPED_WAYPOINT.replace(line, &format!("{head} {written}"))
    };
    mission = missionc::check_source(&fixed)
        .mission
        .expect("the fix checks");
    missionc::plan::compile(&mission)
        .unwrap_or_else(|e| panic!("the fix does not plan: {e}\n{fixed}"));
}

/// A point 250 m up a 3 m/s wind for a vehicle of 4 m/s: the checker's bound (out and back at
/// the speed plus the wind) passes, the legs in the wind take longer than the endurance.
const UPWIND: &str = r#"
mission "upwind" {
  vehicle "q" quadrotor {
    mass 1.6 kg
    inertia (0.02, 0.02, 0.04) kg*m^2
    arm 0.25 m
    thrust 0 N .. 30 N
    endurance 3 min
  }
  limits {
    speed      0.2 m/s .. 4 m/s
    turn_rate  -30 deg/s .. 30 deg/s
    accel      -1.25 m/s^2 .. 1.25 m/s^2
  }
  wind {
    steady (-3, 0, 0) m/s from 0 s
  }
  base "home" at (0, 0, 10) m heading 0 deg speed 0.2 m/s
  inspect "far" at (250, 0, 10) m heading 0 deg speed 1 m/s dwell 10 s
  planner {
    trajectory fast
  }
}
"#;

#[test]
fn an_unservable_point_is_named_with_the_endurance_that_serves_it() {
    let (e, help) = unservable(UPWIND, "far");
    insta::assert_snapshot!("plan__unservable_point", render(UPWIND, e));
    the_suggested_endurance_plans(UPWIND, &help);
    // With a second point farther out (named after the first: the one the error names asks
    // for less), the endurance asked for serves it too.
    let two = UPWIND.replace(
        "  planner {",
        "  inspect \"farther\" at (330, 0, 10) m heading 0 deg speed 1 m/s dwell 10 s\n  planner {",
    );
    let (_, help) = unservable(&two, "far");
    the_suggested_endurance_plans(&two, &help);
}

/// The plan error of `source`, which must name `point` unservable, and its help.
fn unservable(source: &str, point: &str) -> (PlanError, String) {
    let e = missionc::check_source(source)
        .mission
        .map(|m| missionc::plan::compile(&m))
        .expect("checks")
        .expect_err("the wind makes it unservable");
    let PlanError::Unservable {
        point: named, help, ..
    } = &e
    else {
        panic!("expected an unservable point, got {e:?}");
    };
    assert_eq!(named, point);
    let help = help.clone();
    (e, help)
}

/// The endurance `help` asks for, written in `source`, makes it plan.
fn the_suggested_endurance_plans(source: &str, help: &str) {
    let minutes = help
        .split_once("at least `")
        .and_then(|(_, rest)| rest.split_once('`'))
        .map(|(m, _)| m.to_string())
        .unwrap_or_else(|| panic!("{help}"));
    let fixed = source.replace("endurance 3 min", &format!("endurance {minutes}"));
    let mission = missionc::check_source(&fixed)
        .mission
        .expect("the fix checks");
    missionc::plan::compile(&mission).unwrap_or_else(|e| panic!("the fix does not plan: {e}"));
}

#[test]
fn plan_errors() {
    let leg = |source| PlanError::Leg {
        from: "home".into(),
        to: "P1".into(),
        source,
        help: None,
    };
    let cases: Vec<(&str, PlanError)> = vec![
        (
            "plan__leg",
            leg(LegFailure::Fast(GeometricError::PathBlocked {
                obstacle: "pier".into(),
            })),
        ),
        (
            "plan__controller",
            PlanError::Controller(SynthesisError::ZeroControlLimit { which: "turn_rate" }),
        ),
        (
            "plan__blocked_leg",
            PlanError::Blocked {
                from: "P1".into(),
                to: "P2".into(),
            },
        ),
        (
            "plan__endurance_broken",
            PlanError::EnduranceBroken {
                tour: vec!["home".into(), "P1".into(), "home".into()],
                flight_time_s: 731.5,
                budget_s: 690.0,
                endurance_s: 780.0,
                help: "raise the vehicle's `endurance` to at least `13 min` (this tour, the reserve kept), or shorten the dwells: the refined legs are slower than the fast generator's estimates".into(),
            },
        ),
        // Built from the variant: the real case (points left only through the same others)
        // needs a matrix no cheap mission gives; `plan::tours`'s unit test builds one.
        (
            "plan__endurance_too_short",
            PlanError::EnduranceShort {
                tour: vec!["home".into(), "side 2".into(), "top 5".into(), "top 1".into(), "home".into()],
                flight_time_s: 277.3,
                budget_s: 240.0,
                endurance_s: 360.0,
                help: "raise the vehicle's `endurance` to at least `6 min` (the reserve kept): then a set of tours serves every point; or move the base closer, or shorten the dwells".into(),
            },
        ),
    ];
    for (name, e) in cases {
        insta::assert_snapshot!(name, render("", e));
    }
}

#[test]
fn geometric_errors() {
    let cases: Vec<(&str, GeometricError)> = vec![
        (
            "plan__geometric__unsupported_limits",
            GeometricError::UnsupportedLimits {
                what: "the turn rate must allow both directions",
            },
        ),
        (
            "plan__geometric__configuration_out_of_limits",
            GeometricError::ConfigurationOutOfLimits {
                end: "target",
                what: "speed",
            },
        ),
        (
            "plan__geometric__wind_too_strong",
            GeometricError::WindTooStrong { wind_mps: 14.5 },
        ),
        (
            "plan__geometric__wind_no_convergence",
            GeometricError::WindNoConvergence { residual_m: 0.25 },
        ),
        (
            "plan__geometric__altitude_unreachable",
            GeometricError::AltitudeUnreachable { dz_m: 120.0 },
        ),
        (
            "plan__geometric__no_construction",
            GeometricError::NoConstruction,
        ),
        (
            "plan__geometric__path_blocked",
            GeometricError::PathBlocked {
                obstacle: "deck".into(),
            },
        ),
        (
            "plan__geometric__trapped",
            GeometricError::Trapped {
                obstacle: "pier P1".into(),
                end: missionc::plan::geometric::reach::End::Departure,
            },
        ),
        (
            "plan__geometric__no_free_path",
            GeometricError::NoFreePath {
                obstacle: "wall".into(),
            },
        ),
    ];
    for (name, e) in cases {
        insta::assert_snapshot!(name, render("", e));
    }
}

#[test]
fn collocation_errors() {
    let cases: Vec<(&str, CollocationError)> = vec![
        (
            "plan__collocation__infeasible",
            CollocationError::Infeasible {
                reason: "the QP subproblem is primal infeasible".into(),
            },
        ),
        (
            "plan__collocation__not_converged",
            CollocationError::NotConverged {
                iterations: 100,
                defect_residual: 3.2e-4,
                kkt_residual: 1.5e-2,
            },
        ),
        (
            "plan__collocation__reintegration",
            CollocationError::Reintegration {
                error_m: 0.42,
                error: 0.01,
                tolerance_m: 0.1,
                tolerance: 0.01,
            },
        ),
        (
            "plan__collocation__verify",
            CollocationError::Verify(Violation::Clearance {
                index: 17,
                obstacle: "pier".into(),
                distance_m: 1.2,
            }),
        ),
        (
            "plan__collocation__invalid",
            CollocationError::Invalid("N must be at least 2".into()),
        ),
    ];
    for (name, e) in cases {
        insta::assert_snapshot!(name, render("", e));
    }
}

#[test]
fn sim_errors() {
    let cases: Vec<(&str, FlightError)> = vec![
        (
            "sim__controller",
            FlightError::Controller(SynthesisError::NotAnAirship),
        ),
        (
            "sim__autopilot",
            FlightError::Autopilot(AutopilotError::NoVerticalMargin {
                available_mps2: -0.8,
            }),
        ),
        (
            "sim__trim",
            FlightError::Trim(TrimError::InvalidCondition {
                speed_mps: 0.0,
                path_angle_rad: 0.0,
            }),
        ),
        ("sim__diverged", FlightError::Diverged { t_s: 412.25 }),
    ];
    for (name, e) in cases {
        insta::assert_snapshot!(name, render("", e));
    }
    let plot = PlotError::Draw {
        figure: "xy.svg".into(),
        message: "the backend refused a path".into(),
    };
    insta::assert_snapshot!("sim__plot", render("", plot));
}

#[test]
fn a_mission_of_thousands_of_points_is_refused_before_the_matrix() {
    let source = missionc::corpus::large::viaduct(5_000);
    let mission = missionc::check_source(&source).mission.expect("checks");
    let e = missionc::plan::compile(&mission).expect_err("the matrices are too large");
    let PlanError::MatrixTooLarge {
        nodes,
        matrices,
        legs,
        limit,
        max_points,
        ..
    } = &e
    else {
        panic!("expected a matrix too large, got {e:?}");
    };
    // The base and 5,000 points, in the forecast and after its step at 600 s: in each matrix
    // the base's row and column and each node's 16 neighbours both ways.
    assert_eq!(
        (*nodes, *matrices, *legs),
        (5_001, 2, 2 * (5_001 * 32 + 2 * 5_000))
    );
    assert_eq!(*limit, missionc::plan::matrix::MAX_LEGS);
    // The help's count is the points' limit, the legs of so many well within theirs.
    assert_eq!(*max_points, missionc::plan::matrix::MAX_POINTS);
    let size = |points| {
        let m = missionc::check_source(&missionc::corpus::large::viaduct(points))
            .mission
            .expect("checks");
        let wind = missionc::wind::WindField::new(&m.wind);
        missionc::plan::matrix::size(&m, &wind)
    };
    assert!(size(*max_points).within(*limit) && !size(max_points + 1).within(*limit));
    insta::assert_snapshot!("plan__matrix_too_large", render(&source, e));
}

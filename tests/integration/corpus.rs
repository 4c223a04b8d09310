//! Issue 18's CI subset of the generated corpus (`missionc::corpus`, seeds 1-30, the same
//! missions on every machine): every mission checks clean and plans, its plan follows the
//! schema, its tours keep the endurance and visit every point once, and every leg passes the
//! independent checker (`plan::trajectory::verify`). A mission no plan exists for (a point no
//! trajectory of the kinematic model leaves in the forecast wind) must be refused with a
//! diagnostic whose suggested changes, applied, make it plan. `bench/corpus.sh` runs the same
//! on hundreds of missions. The quadrotor missions among them are also flown (issue 19).
//!
//! Three tests of ten missions each, so that the test harness plans them two at a time.

use crate::missions::{check_points, check_samples};
use missionc::corpus::generate;
use missionc::ir::Task;
use missionc::plan::PlanError;

/// Plans generated missions `seeds`; returns how many were refused with a working fix.
fn plan_seeds(seeds: std::ops::RangeInclusive<u64>) -> usize {
    let mut fixed = 0;
    for seed in seeds {
        let g = generate(seed);
        let outcome = missionc::check_source(&g.source);
        assert!(
            !outcome.has_errors(),
            "seed {seed} does not check: {:?}\n{}",
            outcome.problems,
            g.source
        );
        let Some(mut mission) = outcome.mission else {
            panic!("seed {seed}: no mission");
        };
        let plan = match missionc::plan::compile(&mission) {
            Ok(plan) => plan,
            Err(PlanError::Isolated(isolated)) => {
                let fixes = &isolated.fixes;
                assert!(
                    !fixes.is_empty(),
                    "seed {seed}: `{}` isolated, no fix",
                    isolated.point
                );
                let Task::Inspect(points) = &mut mission.task else {
                    panic!("seed {seed}: not an inspection");
                };
                for fix in fixes {
                    let p = points.iter_mut().find(|p| p.name == fix.point);
                    fix.apply(p.unwrap_or_else(|| panic!("seed {seed}: {}", fix.point)));
                }
                fixed += 1;
                missionc::plan::compile(&mission)
                    .unwrap_or_else(|e| panic!("seed {seed}: the fix does not plan: {e}"))
            }
            Err(e) => panic!("seed {seed}: {e}\n{}", g.source),
        };
        let json = missionc::emit::plan_json(&plan).unwrap_or_else(|e| panic!("{seed}: {e}"));
        let value: serde_json::Value =
            serde_json::from_str(&json).unwrap_or_else(|e| panic!("{seed}: {e}"));
        crate::schema::validate(&value).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        // Read back and verified against its mission (`emit::read_plan`).
        let read = missionc::emit::read_plan(&json, &mission)
            .unwrap_or_else(|e| panic!("seed {seed}: read back: {e}"));
        assert!(read == plan, "seed {seed}: read back as another plan");
        check_points(&mission, &plan).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        check_samples(&mission, &plan).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
    }
    fixed
}

#[test]
fn generated_missions_1_to_10_plan_and_every_leg_verifies() {
    plan_seeds(1..=10);
}

#[test]
fn generated_missions_11_to_20_plan_and_every_leg_verifies() {
    plan_seeds(11..=20);
}

#[test]
fn generated_missions_21_to_30_plan_and_every_leg_verifies() {
    plan_seeds(21..=30);
}

/// Issue 19's CI subset: every quadrotor mission among `seeds` flies to success in its own
/// wind, each dwell within 0.5 m of its point and 5 degrees of its heading (the issue's
/// figures; measured at most 0.30 m and 2.0 degrees on these seeds). The other kinds do not
/// fly to success yet (docs/simulation.md, "Generated missions"); `bench/flights.sh` measures
/// them all.
fn fly_quadrotors(seeds: std::ops::RangeInclusive<u64>) -> usize {
    let mut flown = 0;
    for seed in seeds {
        let g = generate(seed);
        let Some(mission) = missionc::check_source(&g.source).mission else {
            continue;
        };
        if !matches!(
            mission.vehicle.kind,
            missionc::ir::VehicleKind::Quadrotor(_)
        ) {
            continue;
        }
        let Ok(plan) = missionc::plan::compile(&mission) else {
            continue;
        };
        let wind = missionc::wind::WindField::new(&mission.wind);
        let flight = missionc::sim::flight::fly(&mission, &plan, &wind)
            .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        let r = &flight.report;
        assert!(r.success, "seed {seed}: {r:?}");
        for p in r.tours.iter().flat_map(|t| &t.points) {
            let d = p.dwell_farthest_m.unwrap_or(0.0);
            let h = p.dwell_heading_error_rad.unwrap_or(0.0).to_degrees();
            assert!(
                d <= 0.5 && h <= 5.0,
                "seed {seed}, {}: {d} m, {h} deg",
                p.name
            );
        }
        flown += 1;
    }
    flown
}

#[test]
fn generated_quadrotor_missions_1_to_15_fly() {
    assert!(fly_quadrotors(1..=15) >= 4);
}

#[test]
fn generated_quadrotor_missions_16_to_30_fly() {
    assert!(fly_quadrotors(16..=30) >= 4);
}

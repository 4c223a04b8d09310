//! Issue 18's CI subset of the generated corpus (`missionc::corpus`, seeds 1-30, the same
//! missions on every machine): every mission checks clean and plans, its plan follows the
//! schema, its tours keep the endurance and visit every point once, and every leg passes the
//! independent checker (`plan::trajectory::verify`). A mission no plan exists for (a point no
//! trajectory of the kinematic model leaves in the forecast wind) must be refused with a
//! diagnostic whose suggested changes, applied, make it plan. `bench/corpus.sh` runs the same
//! on hundreds of missions.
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

//! `sim::flight::fly` end to end on the example missions: the plan flown in closed loop under
//! the true wind with supervision (issue 7's acceptance; `docs/simulation.md`).

use missionc::ir::Mission;
use missionc::plan::Plan;
use missionc::sim::flight::supervisor::UpdateKind;
use missionc::sim::flight::{fly, Flight};
use missionc::wind::WindField;

fn flown(source: &str) -> (Mission, Plan, Flight) {
    let mission = missionc::check_source(source)
        .mission
        .expect("the example checks");
    let plan = missionc::plan::compile(&mission).expect("the example plans");
    let flight = fly(&mission, &plan, &WindField::new(&mission.wind)).expect("the flight flies");
    (mission, plan, flight)
}

fn summary(f: &Flight) -> String {
    let r = &f.report;
    format!(
        "{}: success {}, points {}/{}, error max {:.2} m rms {:.2} m, updates {} periodic {} \
         anticipated, clearance {:?}",
        r.mission,
        r.success,
        r.points_inspected,
        r.points_total,
        r.max_position_error_m,
        r.rms_position_error_m,
        r.periodic_updates,
        r.anticipated_updates,
        r.min_clearance_m
    )
}

#[test]
fn the_updated_planning_scenario_re_plans_after_each_wind_change() {
    // Thesis 3.3.3, Tables 3.7/3.8: the wind steps from 0.3 to 1.5 m/s at 10 s and to 0.5 m/s
    // at 25 s. The planner knew 0.3 m/s only at the start (re-plans hold the measured wind).
    let (_, _, f) = flown(include_str!("../../missions/updated-planning.mission"));
    eprintln!("{}", summary(&f));
    for (t, kind) in &f.record.updates {
        eprintln!("  update at {t:.2} s: {kind:?}");
    }
    assert!(f.report.success);
    // Periodic updates every second (period 1 s) over the whole flight.
    assert!(f.report.periodic_updates as f64 >= f.report.tours[0].flown_s - 2.0);
    // After each wind change, the reference is recomputed within the next period with the new
    // wind, and the re-planned reference jumps: its position one record later differs from
    // where the previous reference would have been.
    // (Our optimal leg arrives before 25 s, so only the changes during the flight count.)
    let end = f.report.tours[0].start_s + f.report.tours[0].flown_s;
    for change in [10.0, 25.0].into_iter().filter(|c| *c < end - 1.0) {
        let update = f
            .record
            .updates
            .iter()
            .find(|(t, _)| *t > change - 1e-9)
            .expect("an update after the change");
        assert!(
            update.0 <= change + 1.0 + 1e-9,
            "first update after {change} s at {}",
            update.0
        );
    }
    // The reference is discontinuous where it is re-planned after a change: the first
    // replacement after 10 s starts the new reference away from where the old one was (in
    // position, the thesis's Figures 3.17-3.18, or in its angles and speed, 3.19-3.20).
    let jump = f
        .record
        .replans
        .iter()
        .find(|r| r.t_s > 10.0 - 1e-9)
        .expect("a re-plan after 10 s");
    eprintln!("  first re-plan after 10 s: {jump:?}");
    assert!(
        jump.position_jump_m > 0.05 || jump.heading_jump_rad > 0.05 || jump.speed_jump_mps > 0.1,
        "{jump:?}"
    );
    // The spatial criterion (the only one the thesis runs here) fired at least once.
    assert!(f
        .record
        .updates
        .iter()
        .any(|(_, k)| *k == UpdateKind::Spatial));
}

#[test]
fn every_quick_example_flies_successfully() {
    // The bridge (minutes to plan in a debug build) is flown by `the_bridge_flies` (ignored).
    for source in [
        include_str!("../../missions/example-3-1.mission"),
        include_str!("../../missions/tracking-line.mission"),
        include_str!("../../missions/tracking-curved.mission"),
        include_str!("../../missions/airship.mission"),
    ] {
        let (_, plan, f) = flown(source);
        eprintln!("{}", summary(&f));
        assert!(f.report.success, "{}", summary(&f));
        assert!(f.report.is_finite());
        assert_eq!(f.report.tours.len(), plan.tours.len());
        for t in &f.report.tours {
            assert!(t.back_at_base);
            if let Some(m) = t.endurance_margin_s {
                assert!(m >= 0.0);
            }
        }
    }
}

#[test]
#[ignore = "plans the bridge: about a minute in release, several in debug"]
fn the_bridge_flies() {
    let (_, plan, f) = flown(include_str!("../../missions/bridge-inspection.mission"));
    eprintln!("{}", summary(&f));
    assert!(f.report.success, "{}", summary(&f));
    assert_eq!(f.report.points_total, plan.nodes.len() - 1);
    assert!(f.report.min_clearance_m.is_some_and(|c| c > 0.0));
}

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
    // An update at least every period (1 s; the clock restarts at every update) over the
    // whole flight.
    let updates = f.report.periodic_updates + f.report.anticipated_updates;
    assert!(
        updates as f64 >= f.report.tours[0].flown_s - 2.0,
        "{updates} updates"
    );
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

mod cli {
    use std::process::Command;

    fn missionc() -> Command {
        Command::new(env!("CARGO_BIN_EXE_missionc"))
    }

    fn scratch(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("missionc-sim-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("temp dir");
        dir
    }

    const EXAMPLE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/missions/example-3-1.mission");
    const LINE: &str = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/missions/tracking-line.mission"
    );

    #[test]
    fn the_json_report_has_the_documented_fields() {
        let out = missionc()
            .args(["sim", EXAMPLE, "--json"])
            .output()
            .expect("runs");
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
        for field in [
            "success",
            "points_inspected",
            "max_position_error_m",
            "rms_position_error_m",
            "periodic_updates",
            "anticipated_updates",
            "min_clearance_m",
            "tours",
        ] {
            assert!(v.get(field).is_some(), "{field} missing: {v}");
        }
        assert_eq!(v["success"], true);
        let tour = &v["tours"][0];
        for field in ["planned_s", "flown_s", "endurance_margin_s"] {
            assert!(tour.get(field).is_some(), "{field} missing: {tour}");
        }
    }

    #[test]
    fn a_saved_plan_flies_like_the_compiled_one_and_plots_are_written() {
        let dir = scratch("plan");
        let plan = dir.join("plan.json");
        let status = missionc()
            .args(["plan", EXAMPLE, "-o"])
            .arg(&plan)
            .status()
            .expect("runs");
        assert!(status.success());
        let fresh = missionc()
            .args(["sim", EXAMPLE, "--json"])
            .output()
            .expect("runs");
        let saved = missionc()
            .args(["sim", EXAMPLE, "--json", "--plan"])
            .arg(&plan)
            .arg("--plot")
            .arg(dir.join("figures"))
            .output()
            .expect("runs");
        assert!(
            saved.status.success(),
            "{}",
            String::from_utf8_lossy(&saved.stderr)
        );
        // The plan round-trips exactly (emit::read_plan), so the flight is the same.
        assert_eq!(fresh.stdout, saved.stdout);
        for f in ["3d", "xy", "xz", "angles", "controls", "errors"] {
            let svg = std::fs::read_to_string(dir.join("figures").join(format!("{f}.svg")))
                .unwrap_or_else(|e| panic!("{f}.svg: {e}"));
            assert!(
                svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"),
                "{f}"
            );
        }
    }

    #[test]
    fn a_plan_of_another_mission_is_refused_with_a_diagnostic() {
        let dir = scratch("other");
        let plan = dir.join("plan.json");
        assert!(missionc()
            .args(["plan", EXAMPLE, "-o"])
            .arg(&plan)
            .status()
            .expect("runs")
            .success());
        let out = missionc()
            .args(["sim", LINE, "--plan"])
            .arg(&plan)
            .env("NO_COLOR", "1")
            .output()
            .expect("runs");
        assert_eq!(out.status.code(), Some(1));
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains("emit::other_mission"), "{stderr}");
        assert!(out.stdout.is_empty());
    }

    #[test]
    fn a_tampered_plan_is_refused_and_nothing_is_flown_or_written() {
        let dir = scratch("tampered");
        let plan = dir.join("plan.json");
        assert!(missionc()
            .args(["plan", EXAMPLE, "-o"])
            .arg(&plan)
            .status()
            .expect("runs")
            .success());
        let text = std::fs::read_to_string(&plan).expect("the plan");
        let mut v: serde_json::Value = serde_json::from_str(&text).expect("JSON");
        v["tours"][0]["legs"][0]["samples"][1]["speed_mps"] = serde_json::json!(50.0);
        std::fs::write(&plan, v.to_string()).expect("written");
        let figures = dir.join("figures");
        let out = missionc()
            .args(["sim", EXAMPLE, "--json", "--plan"])
            .arg(&plan)
            .arg("--plot")
            .arg(&figures)
            .env("NO_COLOR", "1")
            .output()
            .expect("runs");
        assert_eq!(out.status.code(), Some(1));
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains("emit::outside_limits"), "{stderr}");
        assert!(stderr.contains("tours[0].legs[0].samples[1]"), "{stderr}");
        assert!(out.stdout.is_empty(), "no report");
        assert!(!figures.exists(), "no figure");
    }

    #[test]
    fn monte_carlo_reports_a_success_rate_reproducibly() {
        let run = || {
            missionc()
                .args([
                    "sim",
                    EXAMPLE,
                    "--monte-carlo",
                    "6",
                    "--seed",
                    "3",
                    "--json",
                ])
                .output()
                .expect("runs")
        };
        let (a, b) = (run(), run());
        assert!(a.status.success(), "{}", String::from_utf8_lossy(&a.stderr));
        assert_eq!(a.stdout, b.stdout);
        let v: serde_json::Value = serde_json::from_slice(&a.stdout).expect("JSON");
        assert_eq!(v["runs"], 6);
        let rate = v["success_rate"].as_f64().expect("a number");
        assert!((0.0..=1.0).contains(&rate));
        assert!(v["max_position_error_m"]["p90"].as_f64().is_some());
    }
}

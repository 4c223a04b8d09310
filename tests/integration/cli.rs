//! The `missionc` binary end to end: exit codes, summaries, JSON output.

use std::process::{Command, Output};

fn missionc(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_missionc"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("NO_COLOR", "1")
        .output()
        .expect("missionc runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn clean_missions_exit_0_with_a_one_line_summary() {
    let out = missionc(&["check", "missions/viaduct-pier.mission"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert_eq!(stdout(&out), "checked 1 file: 0 errors, 0 warnings\n");
    assert_eq!(stderr(&out), "");
}

#[test]
fn errors_exit_1_and_are_rendered_with_code_and_help() {
    let out = missionc(&[
        "check",
        "tests/data/diag/unit_mismatch_speed_in_deg.mission",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let err = stderr(&out);
    assert!(err.contains("mission::unit_mismatch"), "{err}");
    assert!(err.contains("help:"), "{err}");
    assert!(stdout(&out).contains("1 error"), "{}", stdout(&out));
}

#[test]
fn io_and_usage_errors_exit_2() {
    let out = missionc(&["check", "does/not/exist.mission"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("cannot read"));
    let out = missionc(&["check"]);
    assert_eq!(out.status.code(), Some(2));
    let out = missionc(&["frobnicate"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn json_format_has_one_object_per_file_with_1_based_positions() {
    let out = missionc(&[
        "check",
        "--format",
        "json",
        "missions/viaduct-pier.mission",
        "tests/data/diag/unit_mismatch_speed_in_deg.mission",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let text = stdout(&out);
    let lines: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).expect("one JSON object per line"))
        .collect();
    assert_eq!(lines.len(), 2);
    assert_eq!(lines[0]["file"], "missions/viaduct-pier.mission");
    assert_eq!(lines[0]["diagnostics"], serde_json::json!([]));
    let d = &lines[1]["diagnostics"][0];
    assert_eq!(d["severity"], "error");
    assert_eq!(d["code"], "mission::unit_mismatch");
    assert!(d["message"].as_str().is_some_and(|m| m.contains("speed")));
    assert!(d["help"].is_string());
    let label = &d["labels"][0];
    for key in ["offset", "length", "line", "column"] {
        assert!(label[key].as_u64().is_some(), "{key} missing in {label}");
    }
    assert!(label["line"].as_u64() >= Some(1) && label["column"].as_u64() >= Some(1));
}

#[test]
fn deny_warnings_turns_warnings_into_errors() {
    let file = "tests/data/diag/gust_exceeds_speed_warning.mission";
    let out = missionc(&["check", file]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(stdout(&out).contains("1 warning"));
    let out = missionc(&["check", "--deny-warnings", file]);
    assert_eq!(out.status.code(), Some(1));
    let out = missionc(&["check", "--deny-warnings", "--format", "json", file]);
    let v: serde_json::Value = serde_json::from_str(stdout(&out).trim()).expect("json");
    assert_eq!(v["diagnostics"][0]["severity"], "error");
}

#[test]
fn many_files_one_summary() {
    let out = missionc(&[
        "check",
        "missions/viaduct-pier.mission",
        "missions/airship.mission",
    ]);
    assert!(
        stdout(&out).starts_with("checked 2 files:"),
        "{}",
        stdout(&out)
    );
}

#[test]
fn plan_writes_the_json_plan_to_stdout_or_atomically_to_a_file() {
    let out = missionc(&["plan", "missions/tracking-line.mission"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let plan: serde_json::Value = serde_json::from_str(&stdout(&out)).expect("JSON");
    assert_eq!(plan["schema"], "missionc.plan/1");
    assert_eq!(plan["vehicle"]["kind"], "point_mass");
    assert!(plan["reference"]["samples"]
        .as_array()
        .is_some_and(|s| s.len() > 1000));
    // -o: the same bytes in the file, nothing else left in the folder.
    let dir = std::env::temp_dir().join(format!("missionc-plan-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join("plan.json");
    let path_str = path.to_string_lossy().into_owned();
    let written = missionc(&["plan", "missions/tracking-line.mission", "-o", &path_str]);
    assert_eq!(written.status.code(), Some(0), "{}", stderr(&written));
    assert_eq!(std::fs::read_to_string(&path).ok(), Some(stdout(&out)));
    let entries: Vec<_> = std::fs::read_dir(&dir).expect("listing").collect();
    assert_eq!(entries.len(), 1, "only the plan is left");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn plan_refuses_invalid_missions_and_missing_files() {
    let bad = missionc(&["plan", "tests/data/diag/unit_mismatch_speed_in_deg.mission"]);
    assert_eq!(bad.status.code(), Some(1));
    assert!(
        stderr(&bad).contains("mission::unit_mismatch"),
        "{}",
        stderr(&bad)
    );
    assert_eq!(stdout(&bad), "");
    let missing = missionc(&["plan", "missions/no-such-file.mission"]);
    assert_eq!(missing.status.code(), Some(2));
}

#[test]
fn plan_formats_on_the_command_line() {
    let mission = "tests/data/emit/five-points.mission";
    // CSV to stdout; no progress bar when stderr is not a terminal.
    let csv = missionc(&["plan", mission, "--format", "csv"]);
    assert_eq!(csv.status.code(), Some(0), "{}", stderr(&csv));
    assert!(stdout(&csv).starts_with("tour,leg,from,to,t_s,"));
    assert_eq!(stderr(&csv), "");
    // Two tours cannot go to one stdout.
    let qgc = missionc(&["plan", mission, "--format", "qgc"]);
    assert_eq!(qgc.status.code(), Some(2));
    assert!(stderr(&qgc).contains("-o OUT"), "{}", stderr(&qgc));
    assert_eq!(stdout(&qgc), "");
    // -o: one file per tour, nothing else left in the folder.
    let dir = std::env::temp_dir().join(format!("missionc-qgc-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let out = dir.join("flight.plan").to_string_lossy().into_owned();
    let written = missionc(&["plan", mission, "--format", "qgc", "-o", &out]);
    assert_eq!(written.status.code(), Some(0), "{}", stderr(&written));
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .expect("listing")
        .filter_map(|e| e.ok().map(|e| e.file_name().to_string_lossy().into_owned()))
        .collect();
    names.sort();
    assert_eq!(names, vec!["flight-tour1.plan", "flight-tour2.plan"]);
    let first: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("flight-tour1.plan")).expect("file"),
    )
    .expect("JSON");
    assert_eq!(first["fileType"], "Plan");
    let _ = std::fs::remove_dir_all(&dir);
    // A format that needs the origin, on a mission without one: a diagnostic, exit 1.
    let geo = missionc(&[
        "plan",
        "missions/tracking-line.mission",
        "--format",
        "geojson",
    ]);
    assert_eq!(geo.status.code(), Some(1));
    assert!(stderr(&geo).contains("emit::no_origin"), "{}", stderr(&geo));
    assert_eq!(stdout(&geo), "");
}

#[test]
fn waypoints_and_kml_on_the_command_line() {
    let five = "tests/data/emit/five-points.mission";
    // Two tours cannot go to one stdout; one can.
    let two = missionc(&["plan", five, "--format", "waypoints"]);
    assert_eq!(two.status.code(), Some(2));
    assert!(
        stderr(&two).contains("OUT-tour1.waypoints"),
        "{}",
        stderr(&two)
    );
    let one = missionc(&[
        "plan",
        "tests/data/emit/deck-pass.mission",
        "--format",
        "waypoints",
    ]);
    assert_eq!(one.status.code(), Some(0), "{}", stderr(&one));
    assert!(stdout(&one).starts_with("QGC WPL 110\n0\t1\t0\t16\t"));
    // -o without an extension: the format's; one file per tour and nothing else left.
    let dir = std::env::temp_dir().join(format!("missionc-wpl-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let listing = || {
        let mut names: Vec<String> = std::fs::read_dir(&dir)
            .expect("listing")
            .filter_map(|e| e.ok().map(|e| e.file_name().to_string_lossy().into_owned()))
            .collect();
        names.sort();
        names
    };
    let out = dir.join("flight").to_string_lossy().into_owned();
    let written = missionc(&["plan", five, "--format", "waypoints", "-o", &out]);
    assert_eq!(written.status.code(), Some(0), "{}", stderr(&written));
    assert_eq!(
        listing(),
        ["flight-tour1.waypoints", "flight-tour2.waypoints"]
    );
    let kml = dir.join("flight.kml").to_string_lossy().into_owned();
    let written = missionc(&["plan", five, "--format", "kml", "-o", &kml]);
    assert_eq!(written.status.code(), Some(0), "{}", stderr(&written));
    let text = std::fs::read_to_string(&kml).expect("the KML");
    assert!(roxmltree::Document::parse(&text).is_ok());
    // A path whose folder is a file: a coded error, exit 2, nothing written.
    std::fs::write(dir.join("blocker"), "").expect("a file");
    for format in ["waypoints", "kml"] {
        let bad = dir.join("blocker/flight").to_string_lossy().into_owned();
        let failed = missionc(&["plan", five, "--format", format, "-o", &bad]);
        assert_eq!(failed.status.code(), Some(2));
        let err = stderr(&failed);
        assert!(
            err.contains("emit::write") && err.contains("blocker/flight"),
            "{err}"
        );
        assert_eq!(stdout(&failed), "");
    }
    assert_eq!(
        listing(),
        [
            "blocker",
            "flight-tour1.waypoints",
            "flight-tour2.waypoints",
            "flight.kml"
        ]
    );
    let _ = std::fs::remove_dir_all(&dir);
    // No origin: the same diagnostic as the other geodetic formats.
    for format in ["waypoints", "kml"] {
        let none = missionc(&["plan", "missions/tracking-line.mission", "--format", format]);
        assert_eq!(none.status.code(), Some(1));
        assert!(
            stderr(&none).contains("emit::no_origin"),
            "{}",
            stderr(&none)
        );
    }
}

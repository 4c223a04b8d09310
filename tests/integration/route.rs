//! `route` end to end: the exact method and the heuristic on small instances, the fixed-fleet
//! ACVRP A034-02f, the `missionc route` CLI, and the VRPLIB error corpus
//! `tests/data/vrplib/errors/` (each file's `COMMENT : expect CODE` is the code it must give;
//! rendered reports are snapshotted). Every solution is checked by `route::verify`, which
//! recomputes everything from the instance. Iteration limits, never time limits: the tests
//! are deterministic.

use missionc::route::{self, genetic, vrplib, Instance, Options};
use std::collections::BTreeSet;
use std::path::Path;
use std::process::Command;

fn data(name: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/vrplib")
        .join(name);
    std::fs::read_to_string(path).expect("readable fixture")
}

fn load(name: &str) -> Instance {
    vrplib::parse(&data(name), false)
        .expect("valid fixture")
        .instance
}

fn iterations(n: u64, seed: u64) -> Options {
    Options {
        time_limit: None,
        max_iterations: Some(n),
        max_stall: None,
        seed,
    }
}

/// The independent check: feasible, and the reported cost is the recomputed one.
fn assert_valid(instance: &Instance, solution: &route::Solution) {
    let cost = route::verify(instance, &solution.routes).expect("feasible solution");
    assert!(
        (cost - solution.cost).abs() < 1e-9,
        "{cost} vs {}",
        solution.cost
    );
}

#[test]
fn exact_method_proves_the_ten_point_optimum_and_the_heuristic_reaches_it() {
    let instance = load("ten.vrp");
    assert_eq!(instance.clients(), 10);
    let exact = route::solve(&instance, &Options::default()).expect("solvable");
    assert!(exact.proven_optimal);
    assert_valid(&instance, &exact);
    // The limits bind: the optimum needs more than one tour.
    assert!(exact.routes.len() > 1);
    for seed in 1..=3 {
        let heuristic = genetic::run(&instance, &iterations(200, seed)).expect("solvable");
        assert!(!heuristic.proven_optimal);
        assert_valid(&instance, &heuristic);
        // Costs are sums of the same doubles in possibly other orders: 1e-9 relative.
        assert!(
            (heuristic.cost - exact.cost).abs() <= 1e-9 * exact.cost,
            "seed {seed}: {} vs optimum {}",
            heuristic.cost,
            exact.cost
        );
    }
}

#[test]
fn heuristic_is_reproducible_from_the_seed() {
    let instance = load("A034-02f.vrp");
    let a = genetic::run(&instance, &iterations(60, 7)).expect("solvable");
    let b = genetic::run(&instance, &iterations(60, 7)).expect("solvable");
    assert_eq!(a, b);
}

/// The stall rule: a search stops once `max_stall` iterations in a row found nothing better,
/// long before a large iteration cap, at the same point for the same seed; without the rule it
/// runs to the cap.
#[test]
fn a_search_stops_after_its_stall_limit() {
    let instance = load("A034-02f.vrp");
    let stalling = Options {
        max_stall: Some(100),
        ..iterations(100_000, 3)
    };
    let a = route::solve(&instance, &stalling).expect("solves");
    let b = route::solve(&instance, &stalling).expect("solves");
    assert_eq!(a.routes, b.routes);
    assert_eq!(a.iterations, b.iterations);
    // At least the stall limit, and well below the cap (a 34-client instance improves within
    // its first few hundred iterations).
    assert!(
        (100..10_000).contains(&a.iterations),
        "{} iterations",
        a.iterations
    );
    assert_valid(&instance, &a);
    let capped = route::solve(&instance, &iterations(300, 3)).expect("solves");
    assert_eq!(capped.iterations, 300);
}

#[test]
fn fixed_fleet_acvrp_reaches_its_optimum() {
    // Fischetti, Toth & Vigo A034-02f: 33 clients, 2 vehicles, optimum 1406 (integer matrix).
    let instance = load("A034-02f.vrp");
    assert_eq!(instance.max_vehicles(), Some(2));
    let solution = route::solve(&instance, &iterations(1500, 1)).expect("solvable");
    assert_valid(&instance, &solution);
    assert!(solution.routes.len() <= 2);
    // An integer matrix: the sum is exact.
    assert!((solution.cost - 1406.0).abs() < 1e-9, "{}", solution.cost);
}

#[test]
fn cli_prints_json_routes_of_file_node_ids() {
    let out = Command::new(env!("CARGO_BIN_EXE_missionc"))
        .args([
            "route",
            "tests/data/vrplib/A034-02f.vrp",
            "--json",
            "--iterations",
            "50",
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("missionc runs");
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    let instance = load("A034-02f.vrp");
    // Node ids of the file -> matrix indices (the depot, node 34, is index 0).
    let index = |id: u64| (0..instance.size()).find(|&k| instance.id(k) as u64 == id);
    let routes: Vec<Vec<usize>> = json["routes"]
        .as_array()
        .expect("routes")
        .iter()
        .map(|r| {
            r.as_array()
                .expect("a route")
                .iter()
                .map(|id| index(id.as_u64().expect("id")).expect("known id"))
                .collect()
        })
        .collect();
    assert!(
        routes.iter().flatten().all(|&k| k != 0),
        "the depot is not listed"
    );
    let cost = route::verify(&instance, &routes).expect("feasible");
    assert!((cost - json["cost"].as_f64().expect("cost")).abs() < 1e-9);
    assert!(json["seconds"].as_f64().expect("seconds") >= 0.0);
}

#[test]
fn cli_exit_codes() {
    let run = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_missionc"))
            .args(args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .env("NO_COLOR", "1")
            .output()
            .expect("missionc runs")
    };
    let out = run(&["route", "tests/data/vrplib/ten.vrp"]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        text.starts_with("cost ") && text.contains("(proven optimal)"),
        "{text}"
    );
    let out = run(&["route", "tests/data/vrplib/errors/parse_not_a_number.vrp"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("route::parse"));
    assert_eq!(run(&["route", "no/such/file.vrp"]).status.code(), Some(2));
    assert_eq!(
        run(&["route", "tests/data/vrplib/ten.vrp", "--time-limit", "-1"])
            .status
            .code(),
        Some(2)
    );
}

/// The code a corpus file announces in its `COMMENT : expect CODE` line.
fn announced(source: &str) -> Option<String> {
    let rest = source.lines().find_map(|l| l.split("expect ").nth(1))?;
    rest.split_whitespace().next().map(str::to_string)
}

/// Reads and solves; returns the code and the rendered report of the first error.
fn first_error(name: &str, source: &str) -> Option<(String, String)> {
    use miette::Diagnostic;
    match vrplib::parse(source, false) {
        Err(e) => Some((
            e.code().map(|c| c.to_string()).unwrap_or_default(),
            route::error::render(name, Some(source), &e, false),
        )),
        Ok(v) => route::solve(&v.instance, &iterations(20, 1))
            .err()
            .map(|e| {
                (
                    e.code().map(|c| c.to_string()).unwrap_or_default(),
                    route::error::render(name, None, &e, false),
                )
            }),
    }
}

#[test]
fn invalid_instances_report_their_announced_code() {
    insta::glob!("../data/vrplib/errors", "*.vrp", |path| {
        let source = std::fs::read_to_string(path).expect("readable corpus file");
        let name = path
            .file_name()
            .unwrap_or_default()
            .to_string_lossy()
            .into_owned();
        let expected = announced(&source).expect("an `expect CODE` comment");
        let (code, rendered) = first_error(&name, &source).expect("an error");
        assert_eq!(code, expected, "{name}:\n{rendered}");
        insta::assert_snapshot!(rendered);
    });
}

#[test]
fn every_route_code_has_a_corpus_file_or_a_snapshot() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/vrplib/errors");
    let mut covered = BTreeSet::new();
    for entry in std::fs::read_dir(dir).expect("corpus folder") {
        let source = std::fs::read_to_string(entry.expect("entry").path()).expect("readable");
        covered.extend(announced(&source));
    }
    // Not reachable from a file (the reader validates first): snapshotted below.
    covered.insert("route::invalid_instance".to_string());
    let missing: Vec<String> = include_str!("../../src/route/error.rs")
        .lines()
        .filter_map(|l| l.split("code(route::").nth(1))
        .filter_map(|rest| rest.split(')').next())
        .map(|c| format!("route::{c}"))
        .filter(|c| !covered.contains(c))
        .collect();
    assert!(
        missing.is_empty(),
        "codes without a corpus file: {missing:?}"
    );
}

#[test]
fn invalid_instance_from_the_library_api() {
    let err = Instance::new(vec![vec![0.0, 1.0], vec![1.0]], vec![0.0, 0.0]).unwrap_err();
    insta::assert_snapshot!(route::error::render("api", None, &err, false));
}

#[test]
fn truncated_and_corrupted_vrplib_never_panics() {
    // Every prefix of two fixtures (cut at each line and mid-line), and each line replaced by
    // junk, either reads or gives a diagnostic; what reads also solves or gives a named error.
    for name in ["ten.vrp", "errors/no_feasible_solution.vrp"] {
        let text = data(name);
        let mut cuts: Vec<usize> = text.match_indices('\n').map(|(i, _)| i).collect();
        cuts.extend(cuts.clone().iter().map(|i| i / 2 + 1));
        for cut in cuts.into_iter().filter(|&c| text.is_char_boundary(c)) {
            if let Ok(v) = vrplib::parse(&text[..cut], false) {
                let _ = route::solve(&v.instance, &iterations(5, 1));
            }
        }
        let lines: Vec<&str> = text.lines().collect();
        for k in 0..lines.len() {
            for junk in [
                "",
                "-1",
                "1e999 2",
                "NODE_COORD_SECTION",
                "DIMENSION : 0",
                ": :",
            ] {
                let mut copy = lines.clone();
                copy[k] = junk;
                if let Ok(v) = vrplib::parse(&copy.join("\n"), false) {
                    let _ = route::solve(&v.instance, &iterations(5, 1));
                }
            }
        }
    }
}

//! `cargo bench --bench matrix`: the travel-time matrix (`plan::matrix::travel_times`, rayon
//! over rows) of `missions/bridge-inspection.mission` (17 nodes, 272 legs), and of the missions
//! named in `MATRIX_MISSIONS` (paths separated by `:`), e.g. the 50-point mission of issue 7:
//! `python3 bench/generate_mission.py 50 > /tmp/m50.mission;
//! MATRIX_MISSIONS=/tmp/m50.mission cargo bench --bench matrix`.
//!
//! `MATRIX_ONCE=path` computes the matrix of that mission once, prints every entry (the bits
//! of each time, or the blocked reason) and exits without criterion: a fixed workload for
//! `perf stat` or callgrind, and a before/after comparison of the entries with `cmp`.

use criterion::{criterion_group, Criterion};
use missionc::ir::Mission;
use missionc::plan::matrix::{mission_nodes, travel_times};
use missionc::wind::WindField;
use std::hint::black_box;

fn mission(source: &str, what: &str) -> Mission {
    match missionc::check_source(source).mission {
        Some(m) => m,
        None => panic!("{what} must check"),
    }
}

fn bench_matrix(c: &mut Criterion) {
    let mut missions = vec![(
        "bridge-inspection".to_string(),
        mission(
            include_str!("../missions/bridge-inspection.mission"),
            "the bridge example",
        ),
    )];
    if let Ok(paths) = std::env::var("MATRIX_MISSIONS") {
        for path in paths.split(':').filter(|p| !p.is_empty()) {
            let source =
                std::fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {path}: {e}"));
            missions.push((path.to_string(), mission(&source, path)));
        }
    }
    let mut group = c.benchmark_group("matrix");
    group.sample_size(10);
    for (name, m) in &missions {
        let nodes = mission_nodes(m);
        let wind = WindField::new(&m.wind);
        let legs = nodes.len() * (nodes.len() - 1);
        group.bench_function(format!("travel_times, {name} ({legs} legs)"), |b| {
            b.iter(|| black_box(travel_times(m, &nodes, &wind, 0.0)))
        });
    }
    group.finish();
}

criterion_group!(benches, bench_matrix);

fn main() {
    if let Ok(path) = std::env::var("MATRIX_ONCE") {
        let source =
            std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("cannot read {path}: {e}"));
        let m = mission(&source, &path);
        let nodes = mission_nodes(&m);
        let wind = WindField::new(&m.wind);
        let t = travel_times(&m, &nodes, &wind, 0.0);
        for (i, row) in t.seconds.iter().enumerate() {
            for (j, x) in row.iter().enumerate() {
                match x {
                    Some(s) => println!("{i} {j} {:016x} {s}", s.to_bits()),
                    None => {
                        let reason = t.blocked.iter().find(|(a, b, _)| (*a, *b) == (i, j));
                        println!("{i} {j} blocked {:?}", reason.map(|r| &r.2));
                    }
                }
            }
        }
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}

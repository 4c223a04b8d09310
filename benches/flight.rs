//! `cargo bench --bench flight`: `sim::flight::fly` on example missions (the plan compiled
//! once, outside the timing). Issue 7's target: a 1,200 s flight under 100 ms.
//! `MISSIONC_BENCH_BRIDGE=1` adds the bridge inspection (two quadrotor tours, ~1,340 s of
//! flight; its plan takes about a minute to compile first).

use criterion::{criterion_group, criterion_main, Criterion};
use missionc::sim::flight::fly;
use missionc::wind::WindField;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let mut cases = vec![
        (
            "tracking-line (1200 s, point mass)",
            include_str!("../missions/tracking-line.mission"),
        ),
        (
            "airship (995 s)",
            include_str!("../missions/airship.mission"),
        ),
        (
            "updated-planning (23 s)",
            include_str!("../missions/updated-planning.mission"),
        ),
    ];
    if std::env::var_os("MISSIONC_BENCH_BRIDGE").is_some() {
        cases.push((
            "bridge-inspection (quadrotor)",
            include_str!("../missions/bridge-inspection.mission"),
        ));
    }
    let mut group = c.benchmark_group("fly");
    group.sample_size(10);
    for (name, source) in cases {
        let mission = missionc::check_source(source).mission.expect("checks");
        let plan = missionc::plan::compile(&mission).expect("plans");
        let truth = WindField::new(&mission.wind);
        group.bench_function(name, |b| {
            b.iter(|| fly(black_box(&mission), black_box(&plan), &truth).expect("flies"))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

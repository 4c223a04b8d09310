//! `cargo bench --bench check`: parse and check a generated bridge mission of 10,000 inspection
//! points (`missionc::corpus::large::viaduct`; target: under 100 ms in release).

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

fn bench_check(c: &mut Criterion) {
    let source = missionc::corpus::large::viaduct(10_000);
    let outcome = missionc::check_source(&source);
    assert!(
        outcome.mission.is_some(),
        "the generated mission must check clean: {:?}",
        outcome.problems.first()
    );
    c.bench_function("check 10k inspection points", |b| {
        b.iter(|| missionc::check_source(black_box(&source)))
    });
    let file = missionc::syntax::parse(&source).expect("parses");
    c.bench_function("check stage alone 10k inspection points", |b| {
        b.iter(|| missionc::check::check(&source, black_box(&file)))
    });
    c.bench_function("parse 10k inspection points", |b| {
        b.iter(|| missionc::syntax::parse(black_box(&source)))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench_check
}
criterion_main!(benches);

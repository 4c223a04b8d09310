//! `cargo bench --bench format`: what editing a large mission costs. `missionc fmt` of a
//! 10,000-point mission, and the language server's work on each change of it (parse, check,
//! diagnostics with their positions) and on a hover (on the document's tree).

use criterion::{criterion_group, criterion_main, Criterion};
use std::fmt::Write;
use std::hint::black_box;

/// A valid mission with `points` inspection points in a messy layout (extra blanks, `;`,
/// trailing comments), so that the formatter has work to do.
fn messy_mission(points: usize) -> String {
    let mut s = String::from(
        "mission \"big\" { // generated\n  vehicle \"v\" point_mass { endurance 10 h }\n\
         \x20 limits { speed 0.2 m/s..6 m/s; turn_rate -30 deg/s..30 deg/s; accel -1 m/s^2..1 m/s^2 }\n\
         \x20 base \"home\" at (0,-40,0) m heading 90 deg speed 0.5 m/s\n",
    );
    for i in 0..points {
        let (x, y) = ((i % 100) as f64 * 7.0, (i / 100) as f64 * 7.0);
        let _ = writeln!(
            s,
            "inspect  \"p{i}\"   at ({x},{y},0)m heading {} deg speed 0.5m/s dwell 20 s   // point {i}",
            i % 360
        );
    }
    s.push('}');
    s
}

fn bench_format(c: &mut Criterion) {
    let source = messy_mission(10_000);
    let formatted = missionc::format::format(&source).expect("the generated mission parses");
    assert_ne!(formatted, source);
    c.bench_function("fmt 10k inspection points", |b| {
        b.iter(|| missionc::format::format(black_box(&source)))
    });
    let uri: lsp_types::Uri = "file:///big.mission".parse().expect("a valid URI");
    c.bench_function("lsp change with diagnostics, 10k inspection points", |b| {
        b.iter(|| {
            let doc = missionc::lsp::store::Document::new(black_box(formatted.clone()), 2);
            missionc::lsp::diagnostics::diagnostics(&uri, &doc.text, &doc.index, &doc.problems)
        })
    });
    let doc = missionc::lsp::store::Document::new(formatted.clone(), 1);
    let tree = doc.tree.as_ref().expect("parses");
    let offset = formatted.rfind("0.5 m/s").expect("a speed");
    c.bench_function("lsp hover, 10k inspection points", |b| {
        b.iter(|| missionc::lsp::hover::hover(&doc.text, tree, black_box(offset), &doc.surveys))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench_format
}
criterion_main!(benches);

//! `cargo bench --bench large`: bounded work on large input (`docs/performance.md`).
//!
//! - `check` of the generated viaduct with 5,000 inspection points
//!   (`missionc::corpus::large::viaduct`; the check target: 10,000 points under 100 ms);
//! - `plan` of that mission, which refuses at once (`plan::matrix_too_large`);
//! - the language server while typing on a 2,000-line viaduct (target: every answer under
//!   50 ms): each message read from its JSON-RPC frame, handled by `Session::handle` and
//!   written back, as the stdio loop does (the pipe aside). A change (full synchronisation)
//!   whose text checks, one whose line is unfinished (a syntax error), then the hover and the
//!   completion at the cursor.

use criterion::{criterion_group, criterion_main, Criterion};
use lsp_server::Message;
use serde_json::json;
use std::hint::black_box;

const URI: &str = "file:///viaduct.mission";

/// The JSON-RPC frame of `message`, as a client writes it.
fn frame(message: Message) -> Vec<u8> {
    let mut bytes = Vec::new();
    message.write(&mut bytes).expect("writes to memory");
    bytes
}

/// Reads one framed message, handles it, frames every answer: what the server does per
/// message. Returns the bytes written.
fn round_trip(session: &mut missionc::lsp::Session, bytes: &[u8]) -> usize {
    let message = Message::read(&mut &bytes[..])
        .expect("reads")
        .expect("a message");
    let mut out = Vec::new();
    for answer in session.handle(message).expect("encodes") {
        answer.write(&mut out).expect("writes to memory");
    }
    out.len()
}

fn change(version: i32, text: &str) -> Vec<u8> {
    frame(Message::Notification(lsp_server::Notification {
        method: "textDocument/didChange".into(),
        params: json!({
            "textDocument": {"uri": URI, "version": version},
            "contentChanges": [{"text": text}],
        }),
    }))
}

fn request(id: i32, method: &str, line: usize, character: usize) -> Vec<u8> {
    frame(Message::Request(lsp_server::Request {
        id: id.into(),
        method: method.into(),
        params: json!({
            "textDocument": {"uri": URI},
            "position": {"line": line, "character": character},
        }),
    }))
}

fn bench_check(c: &mut Criterion) {
    let source = missionc::corpus::large::viaduct(5_000);
    let outcome = missionc::check_source(&source);
    assert!(!outcome.has_errors(), "{:?}", outcome.problems.first());
    c.bench_function("large/check 5k inspection points", |b| {
        b.iter(|| missionc::check_source(black_box(&source)))
    });
    let mission = outcome.mission.expect("checks");
    c.bench_function("large/plan 5k inspection points (refused)", |b| {
        b.iter(|| {
            let refused = missionc::plan::compile(black_box(&mission));
            assert!(matches!(
                refused,
                Err(missionc::plan::PlanError::MatrixTooLarge { .. })
            ));
        })
    });
}

fn bench_lsp(c: &mut Criterion) {
    // 2,000 lines.
    let text = missionc::corpus::large::viaduct(1_949);
    assert_eq!(text.lines().count(), 2_000);
    // The user types a new point after line 1,000: the line unfinished (a syntax error), then
    // whole (the text checks).
    let line = 1_000;
    let at = text
        .match_indices('\n')
        .nth(line - 1)
        .map(|(i, _)| i + 1)
        .expect("2,000 lines");
    let typed = "  inspect \"new\" at (10, 30, 5) m heading 0 deg speed 0.5 m/s dwell 20 s\n";
    let with = |inserted: &str| format!("{}{inserted}{}", &text[..at], &text[at..]);
    let (checks, unfinished) = (with(typed), with("  inspect \"new\" at (10, 3"));
    assert!(!missionc::check_source(&checks).has_errors());
    assert!(missionc::syntax::parse(&unfinished).is_err());
    let mut session = missionc::lsp::Session::new();
    session.notification(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": URI, "languageId": "mission", "version": 1, "text": text}}),
    );
    // On the new line: the hover on its speed, the completion after its position.
    let (speed, keys) = (
        typed.find("0.5").expect("a speed"),
        typed.find(" heading").expect("a key"),
    );
    let mut group = c.benchmark_group("large/lsp 2,000 lines");
    let (a, b) = (change(2, &checks), change(3, &unfinished));
    group.bench_function("didChange, the text checks", |bench| {
        bench.iter(|| round_trip(&mut session, black_box(&a)))
    });
    group.bench_function("didChange, an unfinished line", |bench| {
        bench.iter(|| round_trip(&mut session, black_box(&b)))
    });
    round_trip(&mut session, &a);
    let hover = request(4, "textDocument/hover", line, speed);
    group.bench_function("hover", |bench| {
        bench.iter(|| round_trip(&mut session, black_box(&hover)))
    });
    let complete = request(5, "textDocument/completion", line, keys + 1);
    group.bench_function("completion", |bench| {
        bench.iter(|| round_trip(&mut session, black_box(&complete)))
    });
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench_check, bench_lsp
}
criterion_main!(benches);

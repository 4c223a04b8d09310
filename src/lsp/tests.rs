//! The session, message by message (the stdio loop is tested end to end in
//! `tests/integration/lsp.rs`).

use super::session::{Session, METHOD_NOT_FOUND, REQUEST_FAILED};
use serde_json::{json, Value};

const URI: &str = "file:///work/m.mission";

fn open(session: &mut Session, text: &str) -> Value {
    let published = session.notification(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": URI, "languageId": "mission", "version": 1, "text": text}}),
    );
    assert_eq!(published.len(), 1);
    serde_json::to_value(&published[0]).expect("serialisable")
}

#[test]
fn opening_and_changing_publish_the_checker_diagnostics() {
    let mut s = Session::new();
    let published = open(
        &mut s,
        "mission \"m\" {\n  limits {\n    speed 1 deg .. 2 deg\n  }\n}\n",
    );
    let codes: Vec<&str> = published["diagnostics"]
        .as_array()
        .expect("a list")
        .iter()
        .filter_map(|d| d["code"].as_str())
        .collect();
    assert!(codes.contains(&"mission::unit_mismatch"), "{codes:?}");
    assert_eq!(published["version"], 1);
    let changed = s.notification(
        "textDocument/didChange",
        json!({"textDocument": {"uri": URI, "version": 2}, "contentChanges": [{"text": "mission {"}]}),
    );
    assert_eq!(changed[0].diagnostics.len(), 1);
    assert_eq!(changed[0].version, Some(2));
    let closed = s.notification(
        "textDocument/didClose",
        json!({"textDocument": {"uri": URI}}),
    );
    assert!(closed[0].diagnostics.is_empty());
}

#[test]
fn formatting_replaces_the_whole_text_or_nothing() {
    let mut s = Session::new();
    let messy = "mission \"m\" { base \"b\" at (0,0,0) m }";
    open(&mut s, messy);
    let params =
        json!({"textDocument": {"uri": URI}, "options": {"tabSize": 2, "insertSpaces": true}});
    let edits = s
        .request("textDocument/formatting", params.clone())
        .expect("formats");
    assert_eq!(
        edits[0]["newText"],
        "mission \"m\" {\n  base \"b\" at (0, 0, 0) m\n}\n"
    );
    assert_eq!(
        edits[0]["range"]["end"],
        json!({"line": 0, "character": messy.len()})
    );
    open(&mut s, "mission \"m\" {}\n");
    let none = s
        .request("textDocument/formatting", params.clone())
        .expect("formats");
    assert_eq!(none, json!([]));
    open(&mut s, "mission \"m\" {");
    let failed = s
        .request("textDocument/formatting", params)
        .expect_err("a syntax error");
    assert_eq!(failed.code, REQUEST_FAILED);
}

#[test]
fn hover_answers_in_markdown_with_the_range() {
    let mut s = Session::new();
    open(
        &mut s,
        "mission \"m\" {\n  vehicle \"v\" point_mass {\n    endurance 2 min\n  }\n}\n",
    );
    let hover = s
        .request(
            "textDocument/hover",
            json!({"textDocument": {"uri": URI}, "position": {"line": 2, "character": 15}}),
        )
        .expect("answers");
    assert_eq!(hover["contents"]["kind"], "markdown");
    let text = hover["contents"]["value"].as_str().expect("text");
    assert!(text.contains("= 120 s (SI)"), "{text}");
    assert_eq!(hover["range"]["start"], json!({"line": 2, "character": 14}));
}

#[test]
fn unknown_requests_are_refused_and_unknown_documents_answered_with_null() {
    let s = Session::new();
    let e = s
        .request("textDocument/rename", json!({}))
        .expect_err("not offered");
    assert_eq!(e.code, METHOD_NOT_FOUND);
    let none = s
        .request(
            "textDocument/definition",
            json!({"textDocument": {"uri": URI}, "position": {"line": 0, "character": 0}}),
        )
        .expect("answers");
    assert_eq!(none, Value::Null);
}

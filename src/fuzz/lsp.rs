//! The language server (`lsp::Session::handle`) on a sequence of editor messages decoded from
//! the input: open, change (whole texts and small edits), hover, completion, formatting,
//! outline, definition, close, and requests with unreadable parameters or unknown methods, on
//! two documents.
//!
//! Property: no panic; every request is answered by exactly one response with its id and
//! either a result or an error, the error one of the session's codes, and only formatting of
//! a text that does not parse fails for well-formed parameters; every published diagnostic,
//! hover, definition and outline range lies inside its document; a formatting answer is no
//! edit for a text already formatted, else one edit of the whole text to `format`'s output.

use super::Bytes;
use crate::lsp::session::{INVALID_PARAMS, METHOD_NOT_FOUND, REQUEST_FAILED};
use crate::lsp::Session;
use lsp_server::{Message, Notification, Request, RequestId, Response};
use lsp_types::{DocumentSymbol, Range};
use serde_json::{json, Value};

const URIS: [&str; 2] = ["file:///fuzz/a.mission", "file:///fuzz/b.mission"];

/// Texts an open can start from (beside the input's own).
const SEEDS: [&str; 3] = [
    super::plan::SEED_MISSION,
    "mission \"m\" {\n  limits {\n    speed 1 m/s .. 2 m/s\n  }\n  wind {\n}\n",
    "mission \"é\" { base \"b\" at (0,0,0) m; inspect \"p\" at (1, 2, 3) m }\r\n",
];

/// The property (module doc).
pub fn lsp(data: &[u8]) {
    let mut bytes = Bytes::new(data);
    let mut session = Session::new();
    // What the client believes each document holds (None: closed).
    let mut texts: [Option<String>; 2] = [None, None];
    let mut next_id = 0;
    for _ in 0..64 {
        if bytes.is_empty() {
            break;
        }
        let op = bytes.byte();
        let d = usize::from(op >> 7);
        let uri = URIS[d];
        let doc =
            |text: &str| json!({"uri": uri, "languageId": "mission", "version": 1, "text": text});
        let changed = |text: &str| json!({"textDocument": {"uri": uri, "version": 2}, "contentChanges": [{"text": text}]});
        let at = |bytes: &mut Bytes<'_>, texts: &[Option<String>; 2]| {
            let text = texts[d].as_deref().unwrap_or("");
            let lines = lines(text);
            let line = bytes.below(lines.len() + 1);
            let width = lines.get(line).map_or(0, |l| utf16_len(l));
            let character = bytes.below(width + 2);
            json!({"textDocument": {"uri": uri}, "position": {"line": line, "character": character}})
        };
        let message = match op % 12 {
            0 | 1 => {
                let text = if op % 12 == 0 {
                    SEEDS[bytes.below(SEEDS.len())].to_string()
                } else {
                    bytes.text(200)
                };
                let m = notification("textDocument/didOpen", json!({"textDocument": doc(&text)}));
                texts[d] = Some(text);
                m
            }
            2..=4 => {
                let mut text = texts[d].clone().unwrap_or_default();
                match op % 12 {
                    2 => text = bytes.text(200),
                    3 => {
                        let at = boundary(&text, bytes.below(text.len() + 1));
                        text.insert_str(at, &bytes.text(16));
                    }
                    _ => {
                        let from = boundary(&text, bytes.below(text.len() + 1));
                        let to = boundary(&text, from + usize::from(bytes.byte() % 16));
                        text.replace_range(from..to, "");
                    }
                }
                let m = notification("textDocument/didChange", changed(&text));
                // The server takes a change of a document it does not hold as an open.
                texts[d] = Some(text);
                m
            }
            5 => request(&mut next_id, "textDocument/hover", at(&mut bytes, &texts)),
            6 => request(
                &mut next_id,
                "textDocument/completion",
                at(&mut bytes, &texts),
            ),
            7 => request(
                &mut next_id,
                "textDocument/formatting",
                json!({"textDocument": {"uri": uri}, "options": {"tabSize": 2, "insertSpaces": true}}),
            ),
            8 => request(
                &mut next_id,
                "textDocument/documentSymbol",
                json!({"textDocument": {"uri": uri}}),
            ),
            9 => request(
                &mut next_id,
                "textDocument/definition",
                at(&mut bytes, &texts),
            ),
            10 => {
                texts[d] = None;
                notification(
                    "textDocument/didClose",
                    json!({"textDocument": {"uri": uri}}),
                )
            }
            _ => {
                let methods = [
                    "textDocument/hover",
                    "textDocument/completion",
                    "textDocument/formatting",
                    "textDocument/definition",
                    "textDocument/rename",
                ];
                let params = [
                    Value::Null,
                    json!(42),
                    json!({}),
                    json!({"textDocument": 1}),
                ];
                let method = methods[bytes.below(methods.len())];
                request(
                    &mut next_id,
                    method,
                    params[bytes.below(params.len())].clone(),
                )
            }
        };
        let well_formed = !matches!(op % 12, 11);
        let expect = Expect {
            id: matches!(&message, Message::Request(_)).then_some(next_id),
            method: match &message {
                Message::Request(r) => r.method.clone(),
                _ => String::new(),
            },
            well_formed,
        };
        let out = session
            .handle(message)
            .unwrap_or_else(|e| panic!("diagnostics not encoded: {e}"));
        assert_answers(&expect, &out, uri, texts[d].as_deref());
    }
}

struct Expect {
    id: Option<i32>,
    method: String,
    well_formed: bool,
}

fn notification(method: &str, params: Value) -> Message {
    Message::Notification(Notification::new(method.to_string(), params))
}

fn request(next_id: &mut i32, method: &str, params: Value) -> Message {
    *next_id += 1;
    Message::Request(Request::new(
        RequestId::from(*next_id),
        method.to_string(),
        params,
    ))
}

/// The answers to one message (module doc); `text` is the document as the client holds it.
fn assert_answers(expect: &Expect, out: &[Message], uri: &str, text: Option<&str>) {
    let Some(id) = expect.id else {
        for m in out {
            let Message::Notification(n) = m else {
                panic!("a notification answered by {m:?}");
            };
            assert_eq!(n.method, "textDocument/publishDiagnostics");
            assert_eq!(n.params["uri"], uri, "diagnostics for another document");
            let text = text.unwrap_or("");
            for d in n.params["diagnostics"].as_array().into_iter().flatten() {
                assert_inside(text, &range(&d["range"]), "a diagnostic");
            }
        }
        return;
    };
    let [Message::Response(Response {
        id: got,
        result,
        error,
    })] = out
    else {
        panic!("request {id} answered by {out:?}");
    };
    assert_eq!(*got, RequestId::from(id), "answered under another id");
    assert!(
        result.is_some() != error.is_some(),
        "neither or both of result and error"
    );
    if let Some(e) = error {
        assert!(
            [INVALID_PARAMS, METHOD_NOT_FOUND, REQUEST_FAILED].contains(&e.code),
            "unknown error code {e:?}"
        );
        let formatting = expect.method == "textDocument/formatting"
            && text.is_some_and(|t| crate::syntax::parse(t).is_err());
        assert!(
            !expect.well_formed || formatting,
            "{} failed: {e:?}",
            expect.method
        );
        return;
    }
    let (Some(result), Some(text)) = (result, text) else {
        return;
    };
    match expect.method.as_str() {
        "textDocument/hover" | "textDocument/definition" if !result.is_null() => {
            assert_inside(text, &range(&result["range"]), &expect.method);
        }
        "textDocument/documentSymbol" if !result.is_null() => {
            let symbols: Vec<DocumentSymbol> = serde_json::from_value(result.clone())
                .unwrap_or_else(|e| panic!("an outline that is not one: {e}"));
            assert_symbols(text, &symbols);
        }
        "textDocument/formatting" if expect.well_formed => {
            let formatted = crate::format::format(text)
                .unwrap_or_else(|e| panic!("formatted a text fmt refuses: {}", e.message));
            let edits = result.as_array().map_or(&[][..], Vec::as_slice);
            if formatted == text {
                assert!(edits.is_empty(), "edits for a formatted text: {edits:?}");
            } else {
                let [edit] = edits else {
                    panic!("expected one edit, got {edits:?}");
                };
                let whole = range(&edit["range"]);
                let lines = lines(text);
                let last = lines.len() - 1;
                assert_eq!(
                    (
                        whole.start.line,
                        whole.start.character,
                        whole.end.line,
                        whole.end.character
                    ),
                    (0, 0, last as u32, utf16_len(lines[last]) as u32),
                    "the edit does not cover the whole text"
                );
                assert_eq!(edit["newText"].as_str(), Some(formatted.as_str()));
            }
        }
        _ => {}
    }
}

fn assert_symbols(text: &str, symbols: &[DocumentSymbol]) {
    for s in symbols {
        assert_inside(text, &s.range, "a symbol");
        assert_inside(text, &s.selection_range, "a symbol's name");
        assert_symbols(text, s.children.as_deref().unwrap_or(&[]));
    }
}

fn range(value: &Value) -> Range {
    serde_json::from_value(value.clone()).unwrap_or_else(|e| panic!("not a range: {value} ({e})"))
}

/// `range` is ordered and each end is a position of `text` (line within it, column within
/// that line's UTF-16 units).
fn assert_inside(text: &str, range: &Range, what: &str) {
    let lines = lines(text);
    for p in [range.start, range.end] {
        let line = lines
            .get(p.line as usize)
            .unwrap_or_else(|| panic!("{what} at line {} of a {}-line text", p.line, lines.len()));
        assert!(
            p.character as usize <= utf16_len(line),
            "{what} at {}:{} past the end of {line:?}",
            p.line,
            p.character
        );
    }
    assert!(
        (range.start.line, range.start.character) <= (range.end.line, range.end.character),
        "{what}: a reversed range {range:?}"
    );
}

/// The lines of `text` without their breaks (`\n`, `\r\n`, `\r`), as LSP counts them.
fn lines(text: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut start = 0;
    let b = text.as_bytes();
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'\n' || b[i] == b'\r' {
            out.push(&text[start..i]);
            i += if b[i] == b'\r' && b.get(i + 1) == Some(&b'\n') {
                2
            } else {
                1
            };
            start = i;
        } else {
            i += 1;
        }
    }
    out.push(&text[start..]);
    out
}

fn utf16_len(line: &str) -> usize {
    line.chars().map(char::len_utf16).sum()
}

/// The character boundary at or before `at`.
fn boundary(text: &str, at: usize) -> usize {
    let mut at = at.min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    at
}

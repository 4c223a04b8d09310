//! `missionc lsp` end to end: spawns the server, speaks Content-Length framed JSON-RPC on its
//! stdio, and shuts it down. Every read has a timeout, so a broken server fails the test
//! instead of hanging it.

use serde_json::{json, Value};
use std::io::{BufRead, BufReader, Write};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{channel, Receiver};
use std::time::{Duration, Instant};

/// Generous for a loaded 2-core machine; a healthy server answers in milliseconds.
const TIMEOUT: Duration = Duration::from_secs(30);

struct Server {
    child: Child,
    stdin: ChildStdin,
    messages: Receiver<Value>,
}

impl Server {
    fn start() -> Server {
        let mut child = Command::new(env!("CARGO_BIN_EXE_missionc"))
            .arg("lsp")
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("missionc lsp starts");
        let stdin = child.stdin.take().expect("piped stdin");
        let stdout = child.stdout.take().expect("piped stdout");
        let (tx, messages) = channel();
        std::thread::spawn(move || {
            let mut reader = BufReader::new(stdout);
            while let Some(message) = read_message(&mut reader) {
                if tx.send(message).is_err() {
                    break;
                }
            }
        });
        Server {
            child,
            stdin,
            messages,
        }
    }

    fn send(&mut self, message: Value) {
        let body = message.to_string();
        write!(self.stdin, "Content-Length: {}\r\n\r\n{body}", body.len()).expect("written");
        self.stdin.flush().expect("flushed");
    }

    fn request(&mut self, id: i64, method: &str, params: Value) -> Value {
        self.send(json!({"jsonrpc": "2.0", "id": id, "method": method, "params": params}));
        let answer = self.next(|m| m["id"] == id);
        assert!(answer.get("error").is_none(), "{method} failed: {answer}");
        answer["result"].clone()
    }

    fn notify(&mut self, method: &str, params: Value) {
        self.send(json!({"jsonrpc": "2.0", "method": method, "params": params}));
    }

    /// How the server process ended, waiting at most [`TIMEOUT`].
    fn exit_status(&mut self) -> std::process::ExitStatus {
        let deadline = Instant::now() + TIMEOUT;
        loop {
            match self.child.try_wait().expect("waitable") {
                Some(status) => return status,
                None if Instant::now() < deadline => std::thread::sleep(Duration::from_millis(20)),
                None => panic!("the server did not exit"),
            }
        }
    }

    /// The next message that `wanted` accepts (others are skipped).
    fn next(&self, wanted: impl Fn(&Value) -> bool) -> Value {
        let deadline = Instant::now() + TIMEOUT;
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            match self.messages.recv_timeout(left) {
                Ok(m) if wanted(&m) => return m,
                Ok(_) => {}
                Err(e) => panic!("no expected message from the server: {e}"),
            }
        }
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        // A server that did not exit on its own is stopped (the test has failed already).
        if matches!(self.child.try_wait(), Ok(None)) {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
    }
}

fn read_message(reader: &mut impl BufRead) -> Option<Value> {
    let mut length = None;
    loop {
        let mut line = String::new();
        if reader.read_line(&mut line).ok()? == 0 {
            return None;
        }
        let line = line.trim_end();
        if line.is_empty() {
            break;
        }
        if let Some(n) = line.strip_prefix("Content-Length: ") {
            length = n.parse::<usize>().ok();
        }
    }
    let mut body = vec![0; length?];
    reader.read_exact(&mut body).ok()?;
    serde_json::from_slice(&body).ok()
}

/// A mission whose inspection point has a speed in degrees, on a line whose name holds a
/// character outside the Basic Multilingual Plane (two UTF-16 units, four bytes).
const INVALID: &str = "mission \"m\" {\n  vehicle \"v\" point_mass {}\n  limits {\n    speed 1 m/s .. 5 m/s\n    turn_rate -1 rad/s .. 1 rad/s\n    accel -1 m/s^2 .. 1 m/s^2\n  }\n  base \"b\" at (0,0,0) m heading 0 deg speed 2 m/s\n  inspect \"\u{1d712} pier\" at (9, 9, 0) m heading 0 deg speed 3 deg\n}\n";

const URI: &str = "file:///tmp/invalid.mission";

#[test]
fn the_server_publishes_diagnostics_hovers_formats_and_shuts_down() {
    let mut server = Server::start();
    let init = server.request(
        1,
        "initialize",
        json!({"capabilities": {}, "processId": null}),
    );
    let caps = &init["capabilities"];
    assert_eq!(caps["hoverProvider"], true, "{init}");
    assert_eq!(caps["documentFormattingProvider"], true, "{init}");
    server.notify("initialized", json!({}));

    server.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": URI, "languageId": "mission", "version": 1, "text": INVALID}}),
    );
    let published = server.next(|m| m["method"] == "textDocument/publishDiagnostics");
    assert_eq!(published["params"]["uri"], URI);
    let diagnostics = published["params"]["diagnostics"]
        .as_array()
        .expect("a list");
    let mismatch = diagnostics
        .iter()
        .find(|d| d["code"] == "mission::unit_mismatch")
        .unwrap_or_else(|| panic!("no unit_mismatch in {published}"));
    // The label of `missionc check`, in UTF-16 units: the line's text before it, re-encoded.
    let line = 8;
    let line_text = INVALID.lines().nth(line).expect("the inspect line");
    let byte = line_text.rfind("deg").expect("the unit");
    let column = line_text[..byte].encode_utf16().count();
    assert_eq!(byte, column + 2, "the name's character is 4 bytes, 2 units");
    assert_eq!(
        mismatch["range"],
        json!({"start": {"line": line, "character": column},
               "end": {"line": line, "character": column + 3}}),
        "{mismatch}"
    );
    assert_eq!(mismatch["severity"], 1);

    let hover = server.request(
        2,
        "textDocument/hover",
        json!({"textDocument": {"uri": URI}, "position": {"line": 3, "character": 11}}),
    );
    let text = hover["contents"]["value"].as_str().expect("markdown");
    assert!(
        text.contains("= 1 m/s .. 5 m/s (SI)") && text.contains("Airspeed"),
        "{text}"
    );

    let edits = server.request(
        3,
        "textDocument/formatting",
        json!({"textDocument": {"uri": URI}, "options": {"tabSize": 2, "insertSpaces": true}}),
    );
    let expected = missionc::format::format(INVALID).expect("parses");
    assert_eq!(edits[0]["newText"], expected.as_str(), "{edits}");

    let shutdown = server.request(4, "shutdown", Value::Null);
    assert_eq!(shutdown, Value::Null);
    server.notify("exit", Value::Null);
    let status = server.exit_status();
    assert!(status.success(), "{status}");
}

#[test]
fn exit_without_shutdown_is_an_error_exit() {
    let mut server = Server::start();
    server.request(
        1,
        "initialize",
        json!({"capabilities": {}, "processId": null}),
    );
    server.notify("initialized", json!({}));
    // A request the server does not offer is refused, not fatal.
    server.send(json!({"jsonrpc": "2.0", "id": 2, "method": "textDocument/rename", "params": {}}));
    let refused = server.next(|m| m["id"] == 2);
    assert_eq!(refused["error"]["code"], -32601, "{refused}");
    server.notify("exit", Value::Null);
    let status = server.exit_status();
    assert_eq!(status.code(), Some(1));
}

#[test]
fn a_malformed_message_ends_the_server_with_an_error_not_a_hang() {
    let mut server = Server::start();
    write!(server.stdin, "Content-Length: 5\r\n\r\n{{bad}}").expect("written");
    server.stdin.flush().expect("flushed");
    let status = server.exit_status();
    assert_eq!(status.code(), Some(2), "{status}");
}

//! `missionc fmt`: a fixed point that never changes meaning, over every example and every file
//! of the invalid-input corpus that parses; snapshots of messy inputs; the command line.
//!
//! Meaning is compared on span-free projections: formatting moves text, so every byte span in
//! the tree, the IR and the diagnostics changes, and nothing else may. The projection is the
//! `Debug` form with each `Span { start: .., end: .. }` replaced by `Span` (every span field of
//! `ast` and `ir` has the type `span::Span`, whose `Debug` is that form; floats print
//! round-trip exactly, so equal projections mean equal values). Diagnostics are compared by
//! code, message, help and, for each label, its text and the source it points at (blanks
//! removed, as formatting changes only blanks inside a value).

use crate::examples::example_files;
use missionc::format::format;
use std::path::{Path, PathBuf};
use std::process::Command;

fn corpus_files() -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/diag");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("tests/data/diag exists")
        .map(|e| e.expect("readable entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "mission"))
        .collect();
    files.sort();
    files
}

/// `Debug` text with every span replaced by `Span`.
fn without_spans(debug: &str) -> String {
    let mut out = String::with_capacity(debug.len());
    let mut rest = debug;
    while let Some(at) = rest.find("Span { start: ") {
        out.push_str(&rest[..at]);
        let tail = &rest[at..];
        let end = tail.find('}').expect("a span's Debug ends with `}`");
        out.push_str("Span");
        rest = &tail[end + 1..];
    }
    out.push_str(rest);
    out
}

/// What the checker says about a source, positions left out.
fn meaning(source: &str) -> (String, String, Vec<String>) {
    use miette::Diagnostic;
    let tree = missionc::syntax::parse(source).expect("parses");
    let outcome = missionc::check_source(source);
    let problems = outcome
        .problems
        .iter()
        .map(|p| {
            let labels: Vec<String> = p
                .labels()
                .map(|ls| {
                    ls.map(|l| {
                        let text = &source[l.offset()..l.offset() + l.len()];
                        let text: String = text.chars().filter(|c| !c.is_whitespace()).collect();
                        format!("{:?} on {text:?}", l.label())
                    })
                    .collect()
                })
                .unwrap_or_default();
            format!(
                "{} {p} help={:?} labels={labels:?}",
                p.code_string(),
                p.help().map(|h| h.to_string())
            )
        })
        .collect();
    (
        without_spans(&format!("{tree:?}")),
        without_spans(&format!("{:?}", outcome.mission)),
        problems,
    )
}

fn formatted(path: &Path, source: &str) -> String {
    format(source).unwrap_or_else(|e| panic!("{} should format: {}", path.display(), e.message))
}

#[test]
fn formatting_is_a_fixed_point_and_keeps_the_meaning_of_every_parsing_file() {
    let mut files = example_files();
    let corpus = corpus_files();
    let parsing: Vec<PathBuf> = corpus
        .iter()
        .filter(|p| {
            let text = std::fs::read_to_string(p).expect("readable");
            missionc::syntax::parse(&text).is_ok()
        })
        .cloned()
        .collect();
    // The corpus has a few syntax-error files; all the others must be covered.
    assert!(
        parsing.len() + 10 > corpus.len() && parsing.len() > 50,
        "{}",
        parsing.len()
    );
    files.extend(parsing);
    for path in files {
        let source = std::fs::read_to_string(&path).expect("readable");
        let once = formatted(&path, &source);
        let twice = formatted(&path, &once);
        assert_eq!(once, twice, "{}: not a fixed point", path.display());
        let (tree, ir, problems) = meaning(&source);
        let (tree2, ir2, problems2) = meaning(&once);
        assert_eq!(tree, tree2, "{}: the syntax tree changed", path.display());
        assert_eq!(ir, ir2, "{}: the checked IR changed", path.display());
        assert_eq!(
            problems,
            problems2,
            "{}: the diagnostics changed",
            path.display()
        );
        let comments = |s: &str| -> Vec<String> {
            missionc::format::comments::collect(s)
                .into_iter()
                .map(|c| c.text)
                .collect()
        };
        assert_eq!(
            comments(&source),
            comments(&once),
            "{}: comments",
            path.display()
        );
    }
}

#[test]
fn the_examples_keep_their_mission() {
    // The IR projection above compares `Option<Mission>`: make sure it is not `None == None`.
    for path in example_files() {
        let source = std::fs::read_to_string(&path).expect("readable");
        let once = formatted(&path, &source);
        assert!(
            missionc::check_source(&once).mission.is_some(),
            "{}",
            path.display()
        );
    }
}

const MESSY_VEHICLE: &str = "mission \"m\"{ // the mission\n\n\n   vehicle \"q\"   quadrotor {mass 2.4kg;inertia (0.03,0.03 , 0.05)kg*m^2\n arm 0.3m   // short arm\n      thrust 0 N..50 N // enough to hover\n\tendurance 12 min}\nlimits{speed 0.2 m/s .. 6 m/s;turn_rate -30 deg/s..30 deg/s ; accel -1.5 m/s^2 .. 1.5 m/s^2}\n\n\n\n// the base\nbase \"home\"at (0,0,0)m heading 90deg speed .2m/s\n}";

const MESSY_COMMENTS: &str = "// header line 1\n// header line 2\nmission \"c\" {\n  planner {   // settings\n    trajectory fast      // first line\n                         // continued\n    seed 3\n  // last in block\n  }\n\n  inspect \"a // not a comment\" at (1, 2, 3) m heading 0 deg speed 1 m/s dwell 5 s // kept\n  inspect \"b\" at (4,5,6) m heading 0 deg speed 1 m/s\n}\n// footer\n";

const MESSY_WIND: &str = "mission \"w\" {\r\n  wind { steady (1,0,0) m/s from 0 s; steady (2, 0, 0) m/s from 10s\r\n    gust \"G\" (0,1,0)m/s at 5 s for 2 s\r\n    venturi \"v\" factor 1.4in box (0,0,0) m..(1,1,1) m }\r\n  obstacles { clearance 2 m\r\n box \"deck\" (0, 0, 0) m .. (1, 1, 1) m\r\n cylinder \"p\" center (1,1) m radius 1 m height 0 m .. 2 m }\r\n  control rclf { Q diag( 100,100,1e4,10,10,10 ) ; R_scale 1e4 }\r\n}\r\n";

#[test]
fn messy_inputs_format_like_their_snapshots() {
    for (name, source) in [
        ("vehicle_and_limits", MESSY_VEHICLE),
        ("comments", MESSY_COMMENTS),
        ("wind_obstacles_control", MESSY_WIND),
    ] {
        let out = formatted(Path::new(name), source);
        assert_eq!(
            formatted(Path::new(name), &out),
            out,
            "{name}: not a fixed point"
        );
        assert_eq!(meaning(source), meaning(&out), "{name}: meaning changed");
        insta::assert_snapshot!(format!("fmt_{name}"), out);
    }
}

#[test]
fn a_real_example_formats_like_its_snapshot() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("missions/airship.mission");
    let source = std::fs::read_to_string(&path).expect("readable");
    insta::assert_snapshot!("fmt_airship_example", formatted(&path, &source));
}

fn missionc(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_missionc"))
        .args(args)
        .output()
        .expect("missionc runs")
}

#[test]
fn fmt_rewrites_in_place_and_check_writes_nothing() {
    let dir = std::env::temp_dir().join(format!("missionc-fmt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let messy = dir.join("messy.mission");
    let broken = dir.join("broken.mission");
    std::fs::write(&messy, MESSY_VEHICLE).expect("written");
    std::fs::write(&broken, "mission \"m\" {\n  base \"home\n}\n").expect("written");
    let (m, b) = (
        messy.to_str().expect("utf-8"),
        broken.to_str().expect("utf-8"),
    );

    let check = missionc(&["fmt", "--check", m]);
    assert_eq!(check.status.code(), Some(1));
    assert_eq!(String::from_utf8_lossy(&check.stdout), format!("{m}\n"));
    assert_eq!(
        std::fs::read_to_string(&messy).expect("readable"),
        MESSY_VEHICLE
    );

    let run = missionc(&["fmt", m]);
    assert_eq!(
        run.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let written = std::fs::read_to_string(&messy).expect("readable");
    assert_eq!(written, formatted(&messy, MESSY_VEHICLE));
    assert_eq!(missionc(&["fmt", "--check", m]).status.code(), Some(0));

    let bad = missionc(&["fmt", b]);
    assert_eq!(bad.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&bad.stderr);
    assert!(
        stderr.contains("mission::syntax") && stderr.contains("unterminated string"),
        "{stderr}"
    );
    assert_eq!(
        std::fs::read_to_string(&broken).expect("readable"),
        "mission \"m\" {\n  base \"home\n}\n"
    );
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .expect("listable")
        .map(|e| e.expect("entry").file_name())
        .collect();
    assert_eq!(
        leftovers.len(),
        2,
        "no temporary file is left: {leftovers:?}"
    );
    assert_eq!(
        missionc(&["fmt", "--check", "/nonexistent/x.mission"])
            .status
            .code(),
        Some(2)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A small deterministic generator (xorshift64*), so failures reproduce.
struct Rng(u64);

impl Rng {
    fn below(&mut self, n: usize) -> usize {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) % n.max(1) as u64) as usize
    }
}

/// Layout-only edits: blanks, line breaks, `;`, comments.
const LAYOUT: &[&str] = &[
    " ",
    "\t",
    "\n",
    "\n\n\n",
    "\r\n",
    ";",
    " // c\n",
    "\n  // own\n",
];

#[test]
fn layout_mutations_of_the_examples_format_to_a_fixed_point_of_the_same_tree() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let mut parsed = 0;
    for path in example_files() {
        let source = std::fs::read_to_string(&path).expect("readable");
        for _ in 0..60 {
            let mut text = source.clone();
            for _ in 0..1 + rng.below(6) {
                let mut at = rng.below(text.len() + 1);
                while !text.is_char_boundary(at) {
                    at -= 1;
                }
                text.insert_str(at, LAYOUT[rng.below(LAYOUT.len())]);
            }
            // The language server must answer anywhere in any text, parsing or not.
            let parse = missionc::syntax::parse(&text);
            for _ in 0..5 {
                let offset = rng.below(text.len() + 1);
                let _ = missionc::lsp::completion::complete(&text, offset);
                if let Ok(tree) = &parse {
                    let _ = missionc::lsp::hover::hover(&text, tree, offset, &[]);
                    let _ = missionc::lsp::definition::definition(tree, offset);
                }
            }
            let Ok(tree) = parse else {
                continue;
            };
            parsed += 1;
            let once = formatted(&path, &text);
            assert_eq!(formatted(&path, &once), once, "not a fixed point:\n{text}");
            let again = missionc::syntax::parse(&once).expect("formatted text parses");
            assert_eq!(
                without_spans(&format!("{tree:?}")),
                without_spans(&format!("{again:?}")),
                "the tree changed:\n{text}"
            );
        }
    }
    // Most insertions land between tokens; enough of them must parse to test anything.
    assert!(parsed > 60, "only {parsed} mutated texts parsed");
}

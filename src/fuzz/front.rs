//! The front end's properties: `check_source` and `format`.

use super::assert_labels_inside;
use crate::ir::digest::MissionDigest;
use crate::CheckOutcome;

/// `missionc::check_source` on any UTF-8 text: no panic, an IR exactly when there is no
/// error, every label inside the text, every problem coded, the first rendered, the JSON form
/// of `missionc check --format json` built.
pub fn check_source(data: &[u8]) {
    let Ok(source) = std::str::from_utf8(data) else {
        return;
    };
    let outcome = crate::check_source(source);
    assert_outcome(source, &outcome);
}

fn assert_outcome(source: &str, outcome: &CheckOutcome) {
    assert_eq!(
        outcome.mission.is_some(),
        !outcome.has_errors(),
        "an IR must come exactly without errors: {:?}",
        outcome.problems
    );
    for (i, p) in outcome.problems.iter().enumerate() {
        assert!(!p.code_string().is_empty(), "a problem without code: {p:?}");
        // Rendering is two thirds of a run: the first problem only (labels inside the text
        // are what rendering needs of every one).
        assert_labels_inside(source, p, i == 0);
        let _ = crate::diagnostic::to_json(source, p, false);
    }
}

/// `missionc fmt` on any UTF-8 text that parses: the output parses, formats to itself, and
/// says what the input said: the same diagnostic codes (as many of each), and for a text
/// that checks clean, a clean IR with the same mission digest (`ir::digest`, which leaves
/// the spans out). A text that does not parse is refused with the parser's error.
pub fn fmt(data: &[u8]) {
    let Ok(source) = std::str::from_utf8(data) else {
        return;
    };
    let formatted = match crate::format::format(source) {
        Ok(f) => f,
        Err(e) => {
            assert!(
                crate::syntax::parse(source).is_err(),
                "fmt refused a text that parses: {}",
                e.message
            );
            return;
        }
    };
    let again = crate::format::format(&formatted).unwrap_or_else(|e| {
        panic!(
            "the formatted text does not parse ({}):\n{formatted}",
            e.message
        )
    });
    assert!(
        again == formatted,
        "not a fixed point:\n--- once\n{formatted}\n--- twice\n{again}"
    );
    let before = crate::check_source(source);
    let after = crate::check_source(&formatted);
    assert_outcome(&formatted, &after);
    // The same codes, not necessarily in the same order: problems are sorted by position, and
    // formatting can bring a label at the start of the file (`missing_item`) level with the
    // first statement's (` d` becomes `d`).
    let codes = |o: &CheckOutcome| -> Vec<String> {
        let mut codes: Vec<String> = o.problems.iter().map(|p| p.code_string()).collect();
        codes.sort();
        codes
    };
    assert_eq!(
        codes(&before),
        codes(&after),
        "formatting changed the diagnostics:\n{formatted}"
    );
    if let (Some(a), Some(b)) = (&before.mission, &after.mission) {
        assert!(
            MissionDigest::of(a) == MissionDigest::of(b),
            "formatting changed the mission's digest (sections {:?}):\n{formatted}",
            MissionDigest::of(a)
                .changed(&MissionDigest::of(b))
                .iter()
                .map(|s| s.key())
                .collect::<Vec<_>>()
        );
    }
}

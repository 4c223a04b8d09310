//! The fuzz corpora replayed on stable: every file of `fuzz/corpus/TARGET/` (the minimised
//! corpus) and `fuzz/artifacts/TARGET/` (every input that once failed, kept as a regression)
//! goes through the target's property, `missionc::fuzz::TARGET`, exactly as the fuzzer runs it
//! (`docs/tooling.md`, "Fuzzing").

use missionc::fuzz::{self, PlanSeed};
use std::path::PathBuf;

/// The inputs of one target, corpus and regressions, sorted by path.
fn inputs(target: &str) -> Vec<(PathBuf, Vec<u8>)> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fuzz");
    let mut files: Vec<PathBuf> = ["corpus", "artifacts"]
        .iter()
        .filter_map(|kind| std::fs::read_dir(root.join(kind).join(target)).ok())
        .flatten()
        .map(|e| e.expect("a readable entry").path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    files
        .into_iter()
        .map(|p| {
            let data = std::fs::read(&p).expect("a readable input");
            (p, data)
        })
        .collect()
}

/// Runs `property` on every input of `target`, naming the file that fails; at least `min`
/// inputs, so that a lost corpus fails the test rather than passing it empty.
fn replay(target: &str, min: usize, property: impl Fn(&[u8])) {
    let inputs = inputs(target);
    assert!(
        inputs.len() >= min,
        "{target}: {} inputs, expected at least {min}",
        inputs.len()
    );
    for (path, data) in &inputs {
        let run = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| property(data)));
        assert!(
            run.is_ok(),
            "{target}: {} fails its property",
            path.display()
        );
    }
}

#[test]
fn check_source_corpus() {
    replay("check_source", 50, fuzz::check_source);
}

#[test]
fn fmt_corpus() {
    replay("fmt", 50, fuzz::fmt);
}

#[test]
fn read_plan_corpus() {
    let seed = PlanSeed::new();
    replay("read_plan", 50, |data| fuzz::read_plan(&seed, data));
}

#[test]
fn vrplib_corpus() {
    replay("vrplib", 50, fuzz::vrplib);
}

#[test]
fn lsp_corpus() {
    replay("lsp", 50, fuzz::lsp);
}

/// The read_plan target starts from a plan the reader accepts, and both of its outcomes are
/// reached: an unedited plan accepted (and read back), a broken one refused.
#[test]
fn the_seed_plan_is_accepted_and_its_edits_refused() {
    let seed = PlanSeed::new();
    assert_eq!(
        missionc::emit::read_plan(&seed.text, &seed.mission).as_ref(),
        Ok(&seed.plan)
    );
    // Mode 1, one byte edit that breaks the JSON: refused, and the property holds.
    fuzz::read_plan(&seed, &[1, 0, 0, 3, 0]);
    // Mode 0 without edits: the seed plan itself, accepted and read back.
    fuzz::read_plan(&seed, &[0]);
}

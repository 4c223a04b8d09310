#![no_main]
//! `missionc::fuzz::read_plan` (its doc says the property; docs/tooling.md, "Fuzzing"): the
//! seed mission is checked and planned once per process.

use missionc::fuzz::PlanSeed;
use std::sync::OnceLock;

static SEED: OnceLock<PlanSeed> = OnceLock::new();

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    missionc::fuzz::read_plan(SEED.get_or_init(PlanSeed::new), data)
});

#![no_main]
//! `missionc::fuzz::fmt` (its doc says the property; docs/tooling.md, "Fuzzing").

libfuzzer_sys::fuzz_target!(|data: &[u8]| missionc::fuzz::fmt(data));

#![no_main]
//! `missionc::fuzz::lsp` (its doc says the property; docs/tooling.md, "Fuzzing").

libfuzzer_sys::fuzz_target!(|data: &[u8]| missionc::fuzz::lsp(data));

//! Fuzz target `pattern_toml`: see `harness::pattern_toml` in fuzz/harness.rs (shared with tests/regressions.rs).
#![no_main]
#[path = "../harness.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::pattern_toml(data));

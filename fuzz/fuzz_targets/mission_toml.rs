//! Fuzz target `mission_toml`: see `harness::mission_toml` in fuzz/harness.rs (shared with tests/regressions.rs).
#![no_main]
#[path = "../harness.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::mission_toml(data));

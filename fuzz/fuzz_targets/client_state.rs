//! Fuzz target `client_state`: see `harness::client_state` in fuzz/harness.rs (shared with tests/regressions.rs).
#![no_main]
#[path = "../harness.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::client_state(data));

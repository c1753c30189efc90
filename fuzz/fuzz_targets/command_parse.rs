//! Fuzz target `command_parse`: see `harness::command_parse` in fuzz/harness.rs (shared with tests/regressions.rs).
#![no_main]
#[path = "../harness.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::command_parse(data));

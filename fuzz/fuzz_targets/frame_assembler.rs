//! Fuzz target `frame_assembler`: see `harness::frame_assembler` in fuzz/harness.rs (shared with tests/regressions.rs).
#![no_main]
#[path = "../harness.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::frame_assembler(data));

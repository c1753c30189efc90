//! Helpers shared by the tests that run the `hopdrone` binary: the command, a fresh temporary
//! folder per test, and the success check that shows what the binary said when it fails.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

/// The binary under test.
pub fn hopdrone() -> Command {
    Command::new(env!("CARGO_BIN_EXE_hopdrone"))
}

/// An empty folder of its own for test `name` of this test crate (emptied if a previous run left
/// it), so that parallel tests and parallel suites never share files.
pub fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "hopdrone-{}-{name}-{}",
        env!("CARGO_CRATE_NAME"),
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Asserts that the run succeeded, with its stderr (and stdout) in the message when it did not;
/// returns stdout as text.
#[track_caller]
pub fn succeeded(out: &Output) -> String {
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "hopdrone exited with {}\nstderr:\n{}\nstdout:\n{stdout}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}

/// Runs `cmd` and asserts [`succeeded`]; returns stdout as text.
#[track_caller]
pub fn run_ok(cmd: &mut Command) -> String {
    let out = cmd.output().expect("the hopdrone binary runs");
    succeeded(&out)
}

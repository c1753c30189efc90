//! Subcommands of the `hopdrone` binary, one file each. They parse arguments, call the library and
//! print; the work itself lives in the library modules.

pub mod bench;
pub mod demo;
pub mod detect;
pub mod detector;
pub mod experiment;
pub mod fly;
pub mod mission;
pub mod patterns;
pub mod render;
pub mod sim;
pub mod tello;

/// Exit code for a failure the user can act on (bad input, unreachable drone, failed mission).
pub const EXIT_FAILURE: u8 = 1;
/// Exit code for bad command-line usage (clap's own convention).
#[allow(dead_code)]
pub const EXIT_USAGE: u8 = 2;

/// Logs go to stderr so that `--json` output on stdout stays clean.
pub fn init_logging(verbose: u8, quiet: bool) {
    use tracing_subscriber::EnvFilter;
    let level = match (quiet, verbose) {
        (true, _) => "error",
        (false, 0) => "warn",
        (false, 1) => "info",
        (false, 2) => "debug",
        _ => "trace",
    };
    let filter = EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new(level));
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .with_target(false)
        .try_init();
}

/// The error and its causes on one line, skipping a cause whose text the message already
/// carries (library errors often quote their source).
pub fn error_chain(e: &anyhow::Error) -> String {
    let mut out = e.to_string();
    for cause in e.chain().skip(1) {
        let c = cause.to_string();
        if !out.contains(&c) {
            out.push_str(": ");
            out.push_str(&c);
        }
    }
    out
}

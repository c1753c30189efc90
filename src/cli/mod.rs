//! Subcommands of the `hopdrone` binary, one file each. They parse arguments, call the library and
//! print; the work itself lives in the library modules.

pub mod bench;
pub mod calibrate;
pub mod console;
pub mod demo;
pub mod detect;
pub mod detector;
pub mod experiment;
pub mod fly;
pub mod mission;
pub mod patterns;
pub mod render;
pub mod sim;
pub mod swarm;
pub mod tello;
pub mod view;

/// Exit code for a failure the user can act on (bad input, unreachable drone, failed mission).
pub const EXIT_FAILURE: u8 = 1;
/// Exit code for bad command-line usage (clap's own convention).
#[allow(dead_code)]
pub const EXIT_USAGE: u8 = 2;
/// Exit code when a safety landing failed: the drone may still be flying.
pub const EXIT_LANDING_FAILED: u8 = 3;

/// The exit code for a run that a signal ended after landing: 128 + the signal's number, as
/// shells report it (130 for Ctrl-C, 143 for SIGTERM, 129 for SIGHUP).
pub fn exit_for_signal(signal: i32) -> u8 {
    (128 + signal.clamp(1, 127)) as u8
}

/// A flag that SIGINT, SIGTERM and SIGHUP set, for commands that only need to stop cleanly
/// (the simulator, `tello state`); flights use `pilot::flight::ctrl_c_flag`.
pub fn stop_flag() -> std::sync::Arc<std::sync::atomic::AtomicBool> {
    let flag = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    for sig in [
        signal_hook::consts::SIGINT,
        signal_hook::consts::SIGTERM,
        signal_hook::consts::SIGHUP,
    ] {
        if let Err(e) = signal_hook::flag::register(sig, flag.clone()) {
            tracing::warn!("cannot catch signal {sig}: {e}");
        }
    }
    flag
}

/// The last line of a run whose landing failed, on stderr after everything else, so that it
/// cannot be missed.
pub fn print_landing_failed(error: &str) {
    // After everything queued for stdout, as far as a live terminal takes it.
    console::out().flush(std::time::Duration::from_secs(1));
    console::err().line(format!("error: {error}"));
    console::err().line(hopdrone::pilot::LANDING_FAILED);
}

/// Logs go to stderr so that `--json` output on stdout stays clean, through a writer thread
/// (`console`): a blocked stderr never blocks the flight loop.
pub fn init_logging(verbose: u8, quiet: bool) {
    use tracing_subscriber::EnvFilter;
    let level = match (quiet, verbose) {
        (true, _) => "error",
        (false, 0) => "warn",
        (false, 1) => "info",
        (false, 2) => "debug",
        _ => "trace",
    };
    let mut filter = EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new(level));
    // h264-reader logs an error for every byte outside a NAL unit: about 1,400 lines for one
    // lost datagram. The splitter counts those bytes instead (`SplitterStats::junk_bytes`).
    if !std::env::var("RUST_LOG").is_ok_and(|v| v.contains("h264_reader")) {
        filter = filter.add_directive("h264_reader=off".parse().expect("a valid directive"));
    }
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(console::LogWriter)
        .with_target(false)
        .try_init();
}

/// Parses a marker size in metres for clap (`--marker-size`): a plausible size, or an error that
/// says which unit was likely meant (`--marker-size 20` → "did you mean 0.20?"), so that a size
/// in centimetres is never flown as metres.
pub fn marker_size_arg(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("'{s}' is not a number of metres (0.20 for 20 cm)"))?;
    hopdrone::detect::marker_size::check(v).map_err(|e| e.to_string())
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

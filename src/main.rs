//! The `hopdrone` command: a thin layer over the library. Each subcommand lives in `src/cli/`.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod cli;

/// Fly a DJI Tello EDU by reading printed square markers with a Hopfield network.
#[derive(Parser, Debug)]
#[command(name = "hopdrone", version, about, long_about = None, propagate_version = true)]
struct Cli {
    /// More log output (-v info, -vv debug, -vvv trace); RUST_LOG overrides.
    #[arg(short, long, action = clap::ArgAction::Count, global = true)]
    verbose: u8,
    /// Only errors on stderr.
    #[arg(short, long, global = true, conflicts_with = "verbose")]
    quiet: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Fly the built-in simulator with the default mission and show what happens.
    Demo(cli::demo::Args),
    /// Find markers in images, folders of images or .h264 files.
    Detect(cli::detect::Args),
    /// Find the camera's intrinsics and lens distortion from photos of a printed sheet.
    #[command(
        after_help = "Without a camera, try it on renders of the sheet through a known camera:\n  \
        hopdrone render sheet --size-mm 40 -o calib.svg\n  \
        hopdrone render views --sheet calib.svg -o views    (15 photos, views/true-camera.toml)\n  \
        hopdrone calibrate views --sheet calib.svg -o camera.toml\n\
        The Tello camera comes back within 0.04 % in fx and fy, 0.3 px in cx and cy, 0.09 px RMS \
        (docs/experiments.md)."
    )]
    Calibrate(cli::calibrate::Args),
    /// Draw printable markers, mission sheets or camera scenes.
    #[command(subcommand)]
    Render(cli::render::Command),
    /// Generate and inspect pattern sets.
    #[command(subcommand)]
    Patterns(cli::patterns::Command),
    /// Run an experiment and write CSV and plots.
    #[command(subcommand)]
    Experiment(cli::experiment::Command),
    /// Send SDK commands to a Tello and print the replies, or print its telemetry.
    Tello(cli::tello::Args),
    /// Run a simulated Tello on loopback.
    Sim(cli::sim::Args),
    /// Fly a Tello (or a simulator) with a mission.
    Fly(cli::fly::Args),
    /// Fly several Tello EDUs at once, each by its own cards (SDK 3.0, station mode).
    Swarm(cli::swarm::Args),
    /// Inspect missions.
    #[command(subcommand)]
    Mission(cli::mission::Command),
    /// Measure the whole loop: latency, per-frame costs and memory (stages: cargo bench).
    #[command(subcommand)]
    Bench(cli::bench::Command),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    // A flight outlives its terminal: a closed pipe or terminal must end the output, never the
    // process (the drone would be left in the air). Every other command stops quietly on a
    // closed pipe, as Unix tools do (`hopdrone … | head`).
    match cli.command {
        Command::Fly(_) | Command::Demo(_) | Command::Swarm(_) => outlive_the_terminal(),
        _ => restore_sigpipe(),
    }
    cli::init_logging(cli.verbose, cli.quiet);
    let result = match cli.command {
        Command::Demo(a) => cli::demo::run(a),
        Command::Detect(a) => cli::detect::run(a),
        Command::Calibrate(a) => cli::calibrate::run(a),
        Command::Render(c) => cli::render::run(c),
        Command::Patterns(c) => cli::patterns::run(c),
        Command::Experiment(c) => cli::experiment::run(c),
        Command::Tello(a) => cli::tello::run(a),
        Command::Sim(a) => cli::sim::run(a),
        Command::Fly(a) => cli::fly::run(a),
        Command::Swarm(a) => cli::swarm::run(a),
        Command::Mission(c) => cli::mission::run(c),
        Command::Bench(c) => cli::bench::run(c),
    };
    let code = match result {
        Ok(code) => code,
        Err(e) => {
            cli::console::err().line(format!("error: {}", cli::error_chain(&e)));
            ExitCode::from(cli::EXIT_FAILURE)
        }
    };
    // What is queued reaches a live terminal; a paused or closed one does not hold the exit.
    cli::console::finish(std::time::Duration::from_secs(2));
    code
}

/// For commands that fly: a write to a closed pipe fails (EPIPE) instead of killing the process,
/// and a background process that writes to its terminal is not stopped (SIGTTOU), so the
/// output can fail but the landing cannot be cut short.
fn outlive_the_terminal() {
    #[cfg(unix)]
    // SAFETY: called first thing in main, before any other thread exists; SIG_IGN is a valid
    // disposition for both signals.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_IGN);
        libc::signal(libc::SIGTTOU, libc::SIG_IGN);
    }
}

/// `hopdrone … | head` should stop quietly, as other Unix tools do, not panic on a closed pipe.
fn restore_sigpipe() {
    #[cfg(unix)]
    // SAFETY: called first thing in main, before any other thread exists; SIG_DFL is a valid
    // disposition for SIGPIPE.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

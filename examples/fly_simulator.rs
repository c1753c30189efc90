//! Flies the default mission against the simulator, in this process: a Tello on loopback
//! streams H.264 of the cards its camera sees, and the pilot decodes it, reads the cards and
//! flies what each one says, then lands. Nothing leaves 127.0.0.1.
//!
//! Run it (about 30 s; `--release`: debug image code is slow):
//!
//! ```text
//! cargo run --release --example fly_simulator
//! ```
//!
//! `hopdrone demo` is the same flight with a transcript, a view in the browser and options;
//! `hopdrone mission show` prints the mission flown here.

use std::io::Write;
use std::sync::atomic::AtomicBool;

use hopdrone::pilot::{Event, FlightConfig, FlightReport, Mission};
use hopdrone::rig::demo::{Demo, DemoConfig};
use hopdrone::tello::sim::{Record, Scenario};

fn main() -> anyhow::Result<()> {
    // The observer runs on the flight loop's thread: it only prints, and a closed pipe is
    // ignored there (the flight goes on and lands); afterwards it ends the program with an error.
    let (report, landed, record) = fly(&DemoConfig::default(), &mut |e: &Event| {
        let mut out = std::io::stdout();
        let _ = match e {
            Event::Fired { name, commands, .. } => {
                writeln!(out, "'{name}' fires: {}", commands.join(", "))
            }
            Event::Replied {
                command,
                reply,
                took,
                ..
            } => {
                writeln!(out, "  {command}: {reply} ({took:.1?})")
            }
            _ => Ok(()),
        };
    })?;
    let mut out = std::io::stdout().lock();
    let (outcome, frames, moves) = (&report.outcome, report.frames, record.motion_commands());
    writeln!(
        out,
        "{outcome:?} after {frames} frames; on the ground: {landed}"
    )?;
    writeln!(
        out,
        "the simulator flew {} moves: {}",
        moves.len(),
        moves.join(", ")
    )?;
    if let Some((median, p95)) = report.latency_summary() {
        writeln!(
            out,
            "frame to command: median {median:.1?}, 95th percentile {p95:.1?}"
        )?;
    }
    Ok(())
}

/// Flies the default mission in the default scenario; returns the pilot's report, whether the
/// simulated drone ended on the ground, and the simulator's record of what it was sent.
pub fn fly(
    config: &DemoConfig,
    observer: &mut dyn FnMut(&Event),
) -> anyhow::Result<(FlightReport, bool, Record)> {
    let mission = Mission::builtin();
    let mut scenario = Scenario::builtin();
    Demo::resolve(&mission, &mut scenario)?; // the scenario's cards get the mission's bits
    let demo = Demo::start(scenario, config)?;
    // Set to true (from a signal handler, say) to land at once, as Ctrl-C does in `hopdrone fly`.
    let cancel = AtomicBool::new(false);
    let report = demo.link.fly(
        &mission,
        &cancel,
        &FlightConfig::default(),
        &mut |e: &Event| observer(e),
    )?;
    let (landed, record) = demo.finish();
    Ok((report, landed, record))
}

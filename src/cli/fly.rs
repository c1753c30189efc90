//! `hopdrone fly`: fly a Tello (or a simulator) with a mission. `demo` reuses all of this.

use std::net::IpAddr;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

use anyhow::Context;
use hopdrone::pilot::flight::median_p95;
use hopdrone::pilot::link::{Link, LinkConfig};
use hopdrone::pilot::{FlightConfig, FlightReport, Mission, Outcome, Transcript};
use hopdrone::video::source::FrameSource;
use hopdrone::view::{About, View};

use super::view::Tee;

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Before flying a real Tello: join its Wi-Fi, check it with \
'hopdrone tello command battery?', print the mission's markers with 'hopdrone render sheet', \
and keep the area clear. Ctrl-C (or SIGTERM, or closing the terminal) lands the drone. \
Exit codes: 0 mission landed, 1 stopped early (landed), 3 landing failed (the drone may still \
be flying), 130/143/129 landed after SIGINT/SIGTERM/SIGHUP."
)]
pub struct Args {
    /// The drone: IP or IP:PORT (port 8889 when omitted); 127.0.0.1 flies a local simulator.
    #[arg(long, default_value = "192.168.10.1")]
    pub drone: String,
    /// Mission file (TOML); the built-in default when omitted (see 'hopdrone mission show').
    #[arg(long)]
    pub mission: Option<PathBuf>,
    /// Local address for the state and video ports.
    #[arg(long, default_value = "0.0.0.0")]
    pub listen: IpAddr,
    /// Local UDP port the drone sends telemetry to.
    #[arg(long, default_value_t = 8890)]
    pub state_port: u16,
    /// Local UDP port the drone sends video to.
    #[arg(long, default_value_t = 11111)]
    pub video_port: u16,
    /// Land when the battery falls below this (%); take-off is refused below it.
    #[arg(long, default_value_t = 15)]
    pub min_battery: u8,
    /// Write annotated camera frames and the transcript to this folder.
    #[arg(long)]
    pub record: Option<PathBuf>,
    #[command(flatten)]
    pub view: super::view::ViewArgs,
    /// The drone's camera, for marker poses (missions with marker_size; approach, align,
    /// center): 'tello' (a published Tello calibration), 'tello-ideal' or a TOML file
    /// ('hopdrone calibrate' writes one).
    #[arg(long, value_name = "FILE.toml|tello", default_value = "tello")]
    pub camera: String,
    #[command(flatten)]
    pub detector: super::detector::DetectorArgs,
}

/// Flies the mission over `link`, printing a live transcript (and recording if asked) and the
/// summary; with a view, the browser watches too.
pub fn run_flight(
    mission: &Mission,
    link: &Link,
    flight: &FlightConfig,
    record: Option<&Path>,
    cancel: &AtomicBool,
    view: Option<&View>,
) -> anyhow::Result<FlightReport> {
    let mut transcript = Transcript::new(super::console::out().clone());
    if let Some(dir) = record {
        transcript = transcript
            .recording(dir)
            .with_context(|| format!("recording into {}", dir.display()))?;
    }
    let mut observer = Tee {
        first: &mut transcript,
        view: view.map(View::observer),
    };
    let report = link.fly(mission, cancel, flight, &mut observer)?;
    print_summary(&report, link, &transcript);
    if record.is_some() {
        // The folder holds what was queued before the process moves on (at most a few s).
        transcript.flush(Duration::from_secs(5));
    }
    if let Some(v) = view {
        v.report(&report);
    }
    Ok(report)
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let drone = super::tello::parse_drone(&args.drone)?;
    let mission = super::mission::load(args.mission.as_deref())?;
    let camera = hopdrone::camera::Camera::from_arg(&args.camera)?;
    let flight = FlightConfig {
        camera,
        detector: args.detector.load()?,
        ..FlightConfig::default()
    };
    let mut cfg = LinkConfig::for_drone(drone);
    cfg.listen = args.listen;
    cfg.state_port = args.state_port;
    cfg.video_port = args.video_port;
    cfg.client.low_battery_percent = args.min_battery;
    let cancel =
        hopdrone::pilot::flight::ctrl_c_flag().context("installing the signal handlers")?;
    let about = About::flight(&format!("fly {drone}"), &mission, &flight, args.min_battery);
    let view = super::view::start(&args.view, about, cancel.clone())?;
    let link = Link::open(&cfg)?;
    crate::say!(
        "flying mission '{}' ({} patterns) with the drone at {drone}; Ctrl-C lands",
        mission.name,
        mission.patterns.len()
    );
    let report = run_flight(
        &mission,
        &link,
        &flight,
        args.record.as_deref(),
        &cancel,
        view.as_ref(),
    )?;
    // Decided before the view lingers: the Ctrl-C that ends the lingering is no part of it.
    let code = exit_code(&report.outcome, report.outcome == Outcome::Landed);
    if let Some(v) = &view {
        super::view::linger(v, &cancel, &report.outcome);
    }
    Ok(code)
}

/// 0 when the flight did what it should (`ok`), 3 after a failed landing (whatever else
/// happened), 128 + the signal's number after a signal, 1 otherwise. A failed landing also
/// prints the line that cannot be missed, last.
pub fn exit_code(outcome: &Outcome, ok: bool) -> ExitCode {
    if let Outcome::LandingFailed { error, .. } = outcome {
        super::print_landing_failed(error);
        return ExitCode::from(super::EXIT_LANDING_FAILED);
    }
    if let (Outcome::Cancelled, Some(sig)) = (outcome, hopdrone::pilot::flight::landing_signal()) {
        return ExitCode::from(super::exit_for_signal(sig));
    }
    if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(super::EXIT_FAILURE)
    }
}

fn ms(d: Duration) -> String {
    format!("{:.1} ms", d.as_secs_f64() * 1e3)
}

/// The run summary: what fired, how fast, how much memory; into the transcript (and its
/// recording).
pub fn print_summary(report: &FlightReport, link: &Link, t: &Transcript) {
    t.line("--- summary ---");
    t.line(format!("outcome: {}", report.outcome));
    t.line(format!("frames processed: {}", report.frames));
    let fired: Vec<String> = report
        .fired
        .iter()
        .map(|(f, n)| format!("{n} (frame {f})"))
        .collect();
    t.line(format!(
        "fired: {}",
        if fired.is_empty() {
            "nothing".into()
        } else {
            fired.join(", ")
        }
    ));
    if let Some((m, p)) = median_p95(&report.latencies) {
        t.line(format!(
            "frame-to-command latency: median {}, p95 {}",
            ms(m),
            ms(p)
        ));
    }
    if let Some((m, p)) = report.processing_summary() {
        let share = m.as_secs_f64() / (1.0 / 30.0) * 100.0;
        t.line(format!(
            "processing per frame (detect + recognise + pose): median {}, p95 {} ({share:.0} % of a 33 ms frame)",
            ms(m),
            ms(p)
        ));
    }
    let v = link.video.stats();
    t.line(format!(
        "video: {} decoded, {} failed, {} dropped, {} skipped (newer frame came first)",
        v.decoder.decoded, v.decoder.failed, v.decoder.dropped, v.skipped
    ));
    let c = link.client.stats();
    t.line(format!(
        "commands: {} sent, {} keep-alives, {} stale replies drained",
        c.sent, c.keepalives, c.stale_replies
    ));
    let (saved, busy) = t.recorded();
    if saved + busy > 0 {
        t.line(format!(
            "recorded: {saved} frames ({busy} left out while the writer was busy)"
        ));
    }
    if let Some(rss) = report.peak_rss_bytes {
        t.line(format!("peak memory: {:.1} MB", rss as f64 / 1e6));
    }
    let out = super::console::out();
    if out.dropped() > 0 {
        // Seen only if the output recovered; the count goes to the log either way.
        tracing::warn!(
            "{} transcript lines dropped (the output was blocked or closed)",
            out.dropped()
        );
    }
}

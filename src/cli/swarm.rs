//! `hopdrone swarm --drones FILE`: fly several drones at once, each by its own cards; and the
//! transcript, summary and exit code that `demo --drones N` shares with it.

use std::net::IpAddr;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use anyhow::Context;
use hopdrone::pilot::perceive::FrameOutcome;
use hopdrone::pilot::transcript::describe;
use hopdrone::pilot::LANDING_FAILED;
use hopdrone::rig::swarm::{SwarmDemo, SwarmDemoConfig};
use hopdrone::swarm::{fly_swarm, Swarm, SwarmConfig, SwarmEvent, SwarmObserver, SwarmReport};
use hopdrone::tello::state::TimedState;
use hopdrone::video::source::Frame;
use hopdrone::view::{SwarmView, SwarmViewObserver};

use super::console;

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Each drone must be an EDU with SDK 3.0 in station mode (docs/swarm.md):\n  hopdrone swarm --drones swarm.toml"
)]
pub struct Args {
    /// The swarm file (TOML): drones, missions, start poses, [safety] and [video]
    /// (docs/swarm.md).
    #[arg(long, value_name = "FILE")]
    pub drones: PathBuf,
    /// Local address the state and video sockets listen on (all interfaces by default).
    #[arg(long, default_value = "0.0.0.0")]
    pub listen: IpAddr,
    /// Threads of the shared decode and detection pool (0: one per core).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// Every drone's camera in a grid, with LAND ALL and a land button per drone.
    #[command(flatten)]
    pub view: super::view::ViewArgs,
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let swarm = Swarm::load(&args.drones)?;
    let cancel =
        hopdrone::pilot::flight::ctrl_c_flag().context("installing the signal handlers")?;
    let cfg = SwarmConfig {
        listen: args.listen,
        threads: args.threads,
        ..SwarmConfig::default()
    };
    let view = super::view::start_swarm(&args.view, &swarm, &cfg, cancel.clone())?;
    let Some(report) = fly_with_transcript(&swarm, &cancel, &cfg, view.as_ref()) else {
        return Ok(ExitCode::from(super::EXIT_FAILURE));
    };
    print_summary(&report, &[]);
    // Decided before the view lingers: the Ctrl-C that ends the lingering is no part of it.
    let code = exit_code(&report);
    if let Some(v) = &view {
        super::view::linger_swarm(v, &cancel, &report);
    }
    Ok(code)
}

/// The transcript and the grid view, both watching the swarm.
struct WithView<'a> {
    transcript: &'a dyn SwarmObserver,
    view: Option<SwarmViewObserver>,
}

impl SwarmObserver for WithView<'_> {
    fn event(&self, e: &SwarmEvent) {
        self.transcript.event(e);
        if let Some(v) = &self.view {
            v.event(e);
        }
    }

    fn frame(&self, drone: usize, frame: &Frame, outcome: &FrameOutcome) {
        self.transcript.frame(drone, frame, outcome);
        if let Some(v) = &self.view {
            v.frame(drone, frame, outcome);
        }
    }

    fn telemetry(&self, drone: usize, state: &TimedState) {
        self.transcript.telemetry(drone, state);
        if let Some(v) = &self.view {
            v.telemetry(drone, state);
        }
    }
}

/// The swarm's transcript line for one event, tagged with the drone's name.
pub fn line(names: &[String], e: &SwarmEvent) -> Option<String> {
    let name = |i: &usize| names.get(*i).map_or("?", String::as_str);
    Some(match e {
        SwarmEvent::Drone { drone, event } => format!("[{}] {}", name(drone), describe(event)?),
        SwarmEvent::Notice { drone, text } => format!("[{}] {text}", name(drone)),
        SwarmEvent::Failed { drone, why } => format!("[{}] FAILED: {why}", name(drone)),
        SwarmEvent::LandAll { why } => format!("[swarm] LANDING EVERY DRONE: {why}"),
    })
}

/// Flies, printing the transcript as it happens (and showing it in `view`, which gets the
/// swarm's landing for its buttons); `None` (with the error and the last line printed) when
/// the swarm could not be set up.
pub fn fly_with_transcript(
    swarm: &Swarm,
    cancel: &AtomicBool,
    cfg: &SwarmConfig,
    view: Option<&SwarmView>,
) -> Option<SwarmReport> {
    let names: Vec<String> = swarm.drones.iter().map(|d| d.name.clone()).collect();
    let out = console::out();
    for d in &swarm.drones {
        out.line(format!(
            "[{}] {} flies '{}' from x {:.2} m, y {:.2} m, yaw {:.0}°",
            d.name, d.address, d.mission_source, d.start.x, d.start.y, d.start.yaw
        ));
    }
    out.line(format!(
        "[swarm] {} drones, min_separation_m {}, on_drone_failure {}",
        swarm.drones.len(),
        swarm.safety.min_separation_m,
        swarm.safety.on_drone_failure
    ));
    let transcript = |e: &SwarmEvent| {
        if let Some(l) = line(&names, e) {
            out.line(l);
        }
    };
    let observer = WithView {
        transcript: &transcript,
        view: view.map(SwarmView::observer),
    };
    let mut attach = |control| {
        if let Some(v) = view {
            v.attach(control);
        }
    };
    let report = match fly_swarm(swarm, cancel, cfg, &observer, &mut attach) {
        Ok(r) => {
            if let Some(v) = view {
                v.finish(&r);
            }
            r
        }
        Err(e) => {
            console::err().line(format!("error: {e}"));
            out.line(format!(
                "swarm: 0 of {} drones completed their missions and landed",
                swarm.drones.len()
            ));
            return None;
        }
    };
    Some(report)
}

/// A summary per drone, then `extra` lines, then the last line.
pub fn print_summary(report: &SwarmReport, extra: &[String]) {
    let out = console::out();
    out.line("--- summary ---");
    for d in &report.drones {
        let (frames, fired, p95) = match &d.flight {
            Some(f) => (
                f.frames,
                f.fired.len(),
                hopdrone::pilot::flight::median_p95(&f.latencies)
                    .map(|(_, p)| format!("{:.0} ms", p.as_secs_f64() * 1e3))
                    .unwrap_or_else(|| "-".into()),
            ),
            None => (0, 0, "-".into()),
        };
        out.line(format!(
            "[{}] {}; {frames} frames, {fired} fired, frame-to-command p95 {p95}",
            d.name,
            d.outcome_text()
        ));
        if d.landing_failed {
            console::err().line(format!("[{}] {LANDING_FAILED}", d.name));
        }
    }
    for r in &report.refusals {
        let n = |i: usize| report.drones.get(i).map_or("?", |d| d.name.as_str());
        out.line(format!(
            "[{}] refused '{}': {:.2} m from {}",
            n(r.drone),
            r.command,
            r.distance_m,
            n(r.neighbour)
        ));
    }
    if let Some(why) = &report.land_all {
        out.line(format!("[swarm] every drone was landed: {why}"));
    }
    for l in extra {
        out.line(l.clone());
    }
    out.line(report.last_line());
}

/// `hopdrone demo --drones N`: N simulated drones on 127.0.0.2, … each flying the default
/// mission by its own cards ([`hopdrone::rig::swarm`]); the simulator's separation record
/// printed before the last line.
/// With `--view`, the swarm flies once a browser (or script) opens the view, and the view keeps
/// showing it until Ctrl-C.
pub fn demo(cfg: &SwarmDemoConfig, view: &super::view::ViewArgs) -> anyhow::Result<ExitCode> {
    let cancel: Arc<AtomicBool> =
        hopdrone::pilot::flight::ctrl_c_flag().context("installing the signal handlers")?;
    let demo = SwarmDemo::start(cfg, &mut |_, _| {})?;
    let view = super::view::start_swarm(view, &demo.swarm, &demo.config, cancel.clone())?;
    if let Some(v) = &view {
        crate::say!("view: the swarm flies when the page opens (Ctrl-C quits)");
        if !v.wait_for_viewer(&cancel) {
            crate::say!("no browser opened the view; nothing flew");
            let _ = demo.fleet.shutdown();
            return Ok(super::fly::exit_code(
                &hopdrone::pilot::Outcome::Cancelled,
                false,
            ));
        }
    }
    let Some(report) = fly_with_transcript(&demo.swarm, &cancel, &demo.config, view.as_ref())
    else {
        return Ok(ExitCode::from(super::EXIT_FAILURE));
    };
    let down = demo
        .fleet
        .wait_all_landed(std::time::Duration::from_secs(10));
    let (_, sep) = demo.fleet.shutdown();
    let mut extra = Vec::new();
    let name = |i: usize| demo.swarm.drones.get(i).map_or("?", |d| d.name.as_str());
    match sep.min() {
        Some(m) => extra.push(format!(
            "[sim] closest two drones came: {:.2} m ({} and {}, at {:.1} s simulated); min_separation_m {}",
            m.distance_m,
            name(m.a),
            name(m.b),
            m.sim_time,
            demo.swarm.safety.min_separation_m
        )),
        None => extra.push("[sim] no two drones were in the air together".into()),
    }
    if !down {
        extra.push("[sim] a simulated drone is still flying".into());
    }
    print_summary(&report, &extra);
    let kept = sep
        .min()
        .is_none_or(|m| m.distance_m >= demo.swarm.safety.min_separation_m);
    let code = if !(down && kept) && report.completed() == report.drones.len() {
        ExitCode::from(super::EXIT_FAILURE)
    } else {
        exit_code(&report)
    };
    // Decided before the view lingers: the Ctrl-C that ends the lingering is no part of it.
    if let Some(v) = &view {
        super::view::linger_swarm(v, &cancel, &report);
    }
    Ok(code)
}

/// 0 only when every drone completed; 3 when any landing failed; 128 + n after a signal.
pub fn exit_code(report: &SwarmReport) -> ExitCode {
    if report.any_landing_failed() {
        console::out().flush(std::time::Duration::from_secs(1));
        return ExitCode::from(super::EXIT_LANDING_FAILED);
    }
    if report.completed() == report.drones.len() {
        return ExitCode::SUCCESS;
    }
    if let Some(sig) = hopdrone::pilot::flight::landing_signal() {
        return ExitCode::from(super::exit_for_signal(sig));
    }
    ExitCode::from(super::EXIT_FAILURE)
}

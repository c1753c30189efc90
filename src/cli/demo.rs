//! `hopdrone demo`: the whole loop on one machine. A simulated Tello on loopback streams H.264 of
//! its camera; the pilot reads the markers from that video and flies the mission against it.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use anyhow::Context;
use hopdrone::pilot::demo::{expected_commands, Demo, DemoConfig};
use hopdrone::pilot::{FlightConfig, Outcome};
use hopdrone::tello::sim::Scenario;
use hopdrone::tello::ClientConfig;
use hopdrone::view::About;

use super::fly::run_flight;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Mission file (TOML); the built-in default when omitted.
    #[arg(long)]
    pub mission: Option<PathBuf>,
    /// Simulator scenario (TOML); the built-in course when omitted ('hopdrone sim --show-scenario').
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// Simulated seconds per real second (2 flies the course twice as fast).
    #[arg(long, default_value_t = 2.0)]
    pub time_scale: f64,
    /// Camera frames per second (lower it on a small CPU).
    #[arg(long, default_value_t = 15)]
    pub fps: u32,
    /// Write annotated camera frames and the transcript to this folder.
    #[arg(long)]
    pub record: Option<PathBuf>,
    /// Also write the simulator's record (every command, reply and pose) as JSON here.
    #[arg(long)]
    pub sim_record: Option<PathBuf>,
    /// Give up (land, exit 1) when the mission has not ended after this many seconds.
    #[arg(long, default_value_t = 600.0)]
    pub timeout: f64,
    /// With the view, the mission starts when a browser (or script) opens it, and the view
    /// keeps showing the result until Ctrl-C.
    #[command(flatten)]
    pub view: super::view::ViewArgs,
    #[command(flatten)]
    pub detector: super::detector::DetectorArgs,
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let mission = super::mission::load(args.mission.as_deref())?;
    let flight = FlightConfig {
        detector: args.detector.load()?,
        ..FlightConfig::default()
    };
    let mut scenario = match &args.scenario {
        Some(p) => Scenario::load(p)?,
        None => Scenario::builtin(),
    };
    Demo::resolve(&mission, &mut scenario)?;
    let cancel =
        hopdrone::pilot::flight::ctrl_c_flag().context("installing the signal handlers")?;
    if !(args.time_scale.is_finite() && (0.01..=100.0).contains(&args.time_scale)) {
        anyhow::bail!(
            "--time-scale must be between 0.01 and 100, got {}",
            args.time_scale
        );
    }
    if !(args.timeout.is_finite() && args.timeout > 0.0 && args.timeout <= 86_400.0) {
        anyhow::bail!(
            "--timeout must be a number of seconds above 0 and at most 86400, got {}",
            args.timeout
        );
    }
    let about = About::flight(
        "demo",
        &mission,
        &flight,
        ClientConfig::default().low_battery_percent,
    );
    let view = super::view::start(&args.view, about, cancel.clone())?;
    let cfg = DemoConfig {
        time_scale: args.time_scale,
        fps: args.fps,
        ..DemoConfig::default()
    };
    let demo = Demo::start(scenario, &cfg)?;
    println!(
        "demo: simulated Tello on {} (time ×{}, {} fps); mission '{}'",
        demo.sim.command_addr(),
        args.time_scale,
        args.fps,
        mission.name
    );
    if let Some(v) = &view {
        println!("view: the mission starts when the page opens (Ctrl-C quits)");
        if !v.wait_for_viewer(&cancel) {
            println!("no browser opened the view; nothing flew");
            demo.finish();
            return Ok(super::fly::exit_code(&Outcome::Cancelled, false));
        }
    }
    // The time limit counts from the start of the flight, not from the wait for a browser.
    let limit = Duration::from_secs_f64(args.timeout);
    let ended = AtomicBool::new(false);
    let report = std::thread::scope(|s| {
        s.spawn(|| {
            let start = Instant::now();
            while !ended.load(Ordering::SeqCst) {
                if start.elapsed() >= limit {
                    println!("demo: no end after {:.0} s: landing", limit.as_secs_f64());
                    cancel.store(true, Ordering::SeqCst);
                    break;
                }
                std::thread::sleep(Duration::from_millis(20));
            }
        });
        let r = run_flight(
            &mission,
            &demo.link,
            &flight,
            args.record.as_deref(),
            &cancel,
            view.as_ref(),
        );
        ended.store(true, Ordering::SeqCst);
        r
    })?;
    let (landed, record) = demo.finish();
    if let Some(p) = &args.sim_record {
        std::fs::write(p, record.to_json())
            .with_context(|| format!("writing the simulator record to {}", p.display()))?;
    }
    let flown = record.motion_commands();
    let expected = expected_commands(&mission);
    let completed = flown == expected;
    println!("simulator flew: {}", flown.join(", "));
    if let Some((end, nominal)) = record.final_poses() {
        println!(
            "ended at x {:.2} y {:.2} yaw {:.0}°; the commands say x {:.2} y {:.2} yaw {:.0}° (drift: {:.0} cm, {:.1}°)",
            end.x,
            end.y,
            end.yaw_deg,
            nominal.x,
            nominal.y,
            nominal.yaw_deg,
            end.distance(&nominal) * 100.0,
            hopdrone::tello::sim::pose::wrap_deg(end.yaw_deg - nominal.yaw_deg).abs()
        );
    }
    let ok = report.outcome == Outcome::Landed && completed && landed;
    if ok {
        println!("mission completed and landed");
    } else {
        println!(
            "mission NOT completed: {}, landed {landed}; expected: {}",
            report.outcome,
            expected.join(", ")
        );
    }
    // Decided before the view lingers: the Ctrl-C that ends the lingering is no part of it.
    let code = super::fly::exit_code(&report.outcome, ok);
    if let Some(v) = &view {
        super::view::linger(v, &cancel, &report.outcome);
    }
    Ok(code)
}

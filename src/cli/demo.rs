//! `hopdrone demo`: the whole loop on one machine. A simulated Tello on loopback streams H.264 of
//! its camera; the pilot reads the markers from that video and flies the mission against it.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use hopdrone::pilot::demo::{expected_commands, Demo, DemoConfig};
use hopdrone::pilot::{FlightConfig, Outcome};
use hopdrone::tello::sim::Scenario;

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
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let mission = super::mission::load(args.mission.as_deref())?;
    let mut scenario = match &args.scenario {
        Some(p) => Scenario::load(p)?,
        None => Scenario::builtin(),
    };
    Demo::resolve(&mission, &mut scenario)?;
    let cancel = hopdrone::pilot::flight::ctrl_c_flag().context("installing the Ctrl-C handler")?;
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
    let report = run_flight(
        &mission,
        &demo.link,
        &FlightConfig::default(),
        args.record.as_deref(),
        &cancel,
    )?;
    let (landed, record) = demo.finish();
    if let Some(p) = &args.sim_record {
        std::fs::write(p, record.to_json())
            .with_context(|| format!("writing the simulator record to {}", p.display()))?;
    }
    let flown = record.motion_commands();
    let expected = expected_commands(&mission);
    let completed = flown == expected;
    println!("simulator flew: {}", flown.join(", "));
    if report.outcome == Outcome::Landed && completed && landed {
        println!("mission completed and landed");
        Ok(ExitCode::SUCCESS)
    } else {
        println!(
            "mission NOT completed: {}, landed {landed}; expected: {}",
            report.outcome,
            expected.join(", ")
        );
        Ok(ExitCode::from(super::EXIT_FAILURE))
    }
}

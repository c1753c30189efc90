//! `hopdrone demo`: the whole loop on one machine. A simulated Tello on loopback streams H.264 of
//! its camera; the pilot reads the markers from that video and flies the mission against it.

use std::net::{IpAddr, Ipv4Addr, SocketAddr};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use anyhow::Context;
use hopdrone::pilot::{Mission, Outcome};
use hopdrone::tello::sim::video::{RenderedVideo, VideoSettings};
use hopdrone::tello::sim::{Scenario, SimConfig, Simulator};
use hopdrone::tello::{Client, StateListener, StateListenerConfig};
use hopdrone::video::source::{UdpConfig, UdpSource};

use super::fly::{run_flight, Link, Setup};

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

/// What a completed mission sends, in order: every bound pattern's commands once.
pub fn expected_commands(mission: &Mission) -> Vec<String> {
    mission
        .bindings
        .iter()
        .flat_map(|b| b.commands.iter().map(|c| c.to_string()))
        .collect()
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let mission = super::mission::load(args.mission.as_deref())?;
    let mut scenario = match &args.scenario {
        Some(p) => Scenario::load(p)?,
        None => Scenario::builtin(),
    };
    let missing = scenario.resolve_patterns(|name| {
        mission
            .patterns
            .index_of(name)
            .map(|i| mission.patterns.patterns[i].grid.clone())
    });
    if !missing.is_empty() {
        anyhow::bail!(
            "the scenario's markers {missing:?} are not patterns of the mission '{}'; give them bits in the scenario or use a mission that names them",
            mission.name
        );
    }
    let cancel = hopdrone::pilot::flight::ctrl_c_flag().context("installing the Ctrl-C handler")?;
    let (link, sim) = start(&mission, scenario, &args)?;
    println!(
        "demo: simulated Tello on {} (time ×{}, {} fps); mission '{}'",
        sim.command_addr(),
        args.time_scale,
        args.fps,
        mission.name
    );
    let mut setup = Setup::new(sim.command_addr());
    setup.record = args.record.clone();
    let report = run_flight(&mission, &setup, &link, &cancel)?;
    // Let the simulator finish the landing it is flying.
    let landed = sim.wait_until(Duration::from_secs(10), |s| !s.flying);
    let record = sim.shutdown();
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
            "mission NOT completed: outcome {:?}, landed {landed}; expected: {}",
            report.outcome,
            expected.join(", ")
        );
        Ok(ExitCode::from(super::EXIT_FAILURE))
    }
}

/// Binds the pilot's ports on loopback, then starts the simulator sending to them.
pub fn start(
    mission: &Mission,
    scenario: Scenario,
    args: &Args,
) -> anyhow::Result<(Link, Simulator)> {
    let _ = mission;
    let lo = IpAddr::V4(Ipv4Addr::LOCALHOST);
    let state = StateListener::start(StateListenerConfig {
        bind: SocketAddr::new(lo, 0),
        from_ip: Some(lo),
        ..Default::default()
    })?;
    let video = UdpSource::bind(UdpConfig {
        bind: SocketAddr::new(lo, 0),
        only_from: Some(lo),
        ..Default::default()
    })?;
    let sim = Simulator::start(
        SimConfig {
            bind: lo,
            command_port: 0,
            state_port: state.local_addr().port(),
            video_port: video.local_addr().port(),
            time_scale: args.time_scale,
            fps: args.fps,
            video: Some(RenderedVideo::new(VideoSettings::default())),
            ..SimConfig::default()
        },
        scenario,
    )?;
    let mut cfg = Setup::new(sim.command_addr()).client;
    cfg.bind = SocketAddr::new(lo, 0);
    let client = Client::connect(cfg)?;
    Ok((
        Link {
            client,
            state,
            video,
        },
        sim,
    ))
}

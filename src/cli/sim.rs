//! `hopdrone sim`: a simulated Tello on loopback, for trying the client and the pilot without a
//! drone. Prints what it receives and does; Ctrl-C stops it (and writes the record if asked).

use std::net::IpAddr;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use anyhow::Context;
use hopdrone::tello::sim::record::{EventKind, Record};
use hopdrone::tello::sim::{Scenario, SimConfig, Simulator};
use hopdrone::view::{About, View};

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Then, in another terminal:\n  hopdrone tello --drone 127.0.0.1 command battery? takeoff \"forward 50\" land"
)]
pub struct Args {
    /// Address to listen on (keep it on loopback).
    #[arg(long, default_value = "127.0.0.1")]
    pub bind: IpAddr,
    /// Scenario file (TOML); when omitted, the built-in one for the mission (the cards of
    /// `--mission course`, else the default mission's course).
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// Mission (file or built-in name) whose patterns give the bits of markers named without
    /// bits (the built-in default when omitted).
    #[arg(long)]
    pub mission: Option<PathBuf>,
    /// Command port.
    #[arg(long, default_value_t = 8889)]
    pub port: u16,
    /// Port on the client's host that state packets go to.
    #[arg(long, default_value_t = 8890)]
    pub state_port: u16,
    /// Port on the client's host that video goes to.
    #[arg(long, default_value_t = 11111)]
    pub video_port: u16,
    /// Simulated seconds per real second.
    #[arg(long, default_value_t = 1.0)]
    pub time_scale: f64,
    /// Video frame rate (lower it on a small CPU).
    #[arg(long, default_value_t = 30)]
    pub fps: u32,
    /// Write everything received and done as JSON here on exit.
    #[arg(long)]
    pub record: Option<PathBuf>,
    /// Print the scenario (TOML) and exit: a starting point for your own.
    #[arg(long)]
    pub show_scenario: bool,
    /// Stop after this many seconds (0 = until Ctrl-C).
    #[arg(long, default_value_t = 0.0)]
    pub duration: f64,
    /// Run this many simulated EDUs (SDK 3.0) on 127.0.0.2, 127.0.0.3, … in one shared world,
    /// each with its own cards (neighbours 1 m apart, the default mission's course), and print
    /// a swarm file that flies them ('hopdrone swarm --drones FILE --listen 127.0.0.1').
    #[arg(long, value_name = "N")]
    pub drones: Option<usize>,
    /// The view shows the simulator's camera, state and transcript; its LAND sends the
    /// simulated drone 'stop' and 'land' (the simulator keeps running).
    #[command(flatten)]
    pub view: super::view::ViewArgs,
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let mission = super::mission::load(args.mission.as_deref())?;
    let mut scenario = match &args.scenario {
        Some(p) => Scenario::load(p)?,
        None if mission.name.starts_with("course") => Scenario::course(),
        None => Scenario::builtin(),
    };
    let missing = scenario.resolve_patterns(|name| {
        mission
            .patterns
            .patterns
            .iter()
            .find(|p| p.name == name)
            .map(|p| p.grid.clone())
    });
    if !missing.is_empty() {
        eprintln!(
            "warning: no pattern named {} in mission '{}': those markers get stand-in bits",
            missing.join(", "),
            mission.name
        );
    }
    if args.show_scenario {
        print!("{}", scenario.to_toml_string());
        return Ok(ExitCode::SUCCESS);
    }
    if let Some(n) = args.drones {
        return fleet(n, &args, &mission, scenario);
    }
    let cfg = SimConfig {
        bind: args.bind,
        command_port: args.port,
        state_port: args.state_port,
        video_port: args.video_port,
        time_scale: args.time_scale,
        fps: args.fps,
        video: Some(hopdrone::tello::sim::video::RenderedVideo::new(
            Default::default(),
        )),
        ..SimConfig::default()
    };
    let land = Arc::new(AtomicBool::new(false));
    let view = super::view::start(
        &args.view,
        About::simulator("sim", hopdrone::view::sim::LAND_MEANS),
        land.clone(),
    )?;
    let seen_by_camera = scenario.clone();
    let sim = Simulator::start(cfg, scenario)?;
    let _camera = match &view {
        Some(v) => hopdrone::view::sim::start_camera(v, sim.camera_feed(), &seen_by_camera)
            .context("starting the view's camera")?,
        None => None,
    };
    println!(
        "simulated Tello on {} (state to port {}, video to port {}); Ctrl-C to stop",
        sim.command_addr(),
        args.state_port,
        args.video_port
    );
    let stop = super::stop_flag();
    let start = std::time::Instant::now();
    let mut shown = 0usize;
    while !stop.load(Ordering::SeqCst)
        && (args.duration <= 0.0 || start.elapsed().as_secs_f64() < args.duration)
    {
        std::thread::sleep(Duration::from_millis(50));
        shown = print_new(&sim.record(), shown, view.as_ref());
        if let Some(v) = &view {
            hopdrone::view::sim::status(v, &sim.status());
            if land.swap(false, Ordering::SeqCst) {
                let drone = sim.command_addr();
                std::thread::spawn(move || match hopdrone::view::sim::land(drone) {
                    Ok(()) => println!("view: LAND: the simulated drone is landing"),
                    Err(e) => println!("view: LAND: {e}"),
                });
            }
        }
    }
    let rec = sim.shutdown();
    print_new(&rec, shown, view.as_ref());
    if let Some(path) = &args.record {
        std::fs::write(path, rec.to_json())
            .with_context(|| format!("cannot write the record to {}", path.display()))?;
        println!("record written to {}", path.display());
    }
    Ok(ExitCode::SUCCESS)
}

/// `sim --drones N`: a fleet on 127.0.0.2, … until Ctrl-C, then the closest two came.
fn fleet(
    n: usize,
    args: &Args,
    mission: &hopdrone::pilot::Mission,
    scenario: Scenario,
) -> anyhow::Result<ExitCode> {
    use hopdrone::rig::swarm::{moved_to, start_of, MAX_DEMO_DRONES};
    use hopdrone::tello::sim::fleet::{Fleet, FleetConfig, FleetDrone};
    if n == 0 || n > MAX_DEMO_DRONES {
        anyhow::bail!("--drones must be 1..={MAX_DEMO_DRONES}, got {n}");
    }
    if args.view.view.is_some() {
        anyhow::bail!("--view shows one simulated drone; leave it out with --drones");
    }
    let drones: Vec<FleetDrone> = Fleet::addresses(n)
        .into_iter()
        .enumerate()
        .map(|(i, bind)| FleetDrone {
            bind,
            scenario: moved_to(scenario.clone(), start_of(i, 1.0)),
            serial: format!("0TQSIM{:04}", i + 1),
        })
        .collect();
    let fleet = Fleet::start(
        drones,
        &FleetConfig {
            command_port: args.port,
            time_scale: args.time_scale,
            fps: args.fps,
            ..FleetConfig::default()
        },
    )?;
    println!("# {n} simulated EDUs (SDK 3.0); a swarm file that flies them:");
    for (i, sim) in fleet.sims().iter().enumerate() {
        let s = start_of(i, 1.0);
        println!(
            "[[drone]]\nname = \"d{}\"\naddress = \"{}\"\nmission = \"{}\"\nstart = {{ x = {:.1}, y = {:.1}, yaw = {:.1} }}\nserial = \"0TQSIM{:04}\"\n",
            i + 1,
            sim.command_addr(),
            mission.name,
            s.x,
            s.y,
            s.yaw,
            i + 1
        );
    }
    let stop = super::stop_flag();
    let start = std::time::Instant::now();
    let mut shown = vec![0usize; n];
    while !stop.load(Ordering::SeqCst)
        && (args.duration <= 0.0 || start.elapsed().as_secs_f64() < args.duration)
    {
        std::thread::sleep(Duration::from_millis(50));
        for (i, sim) in fleet.sims().iter().enumerate() {
            let rec = sim.record();
            for e in &rec.events[shown[i].min(rec.events.len())..] {
                if let Some(line) = describe(&e.kind) {
                    println!("[d{}] {:8.2}  {line}", i + 1, e.t);
                }
            }
            shown[i] = rec.events.len();
        }
    }
    let (_, sep) = fleet.shutdown();
    match sep.min() {
        Some(m) => println!(
            "closest two drones came: {:.2} m (d{} and d{}, at {:.1} s simulated)",
            m.distance_m,
            m.a + 1,
            m.b + 1,
            m.sim_time
        ),
        None => println!("no two drones were in the air together"),
    }
    Ok(ExitCode::SUCCESS)
}

/// Prints the events after the first `shown` (and hands them to the view's transcript);
/// returns how many have been shown.
fn print_new(rec: &Record, shown: usize, view: Option<&View>) -> usize {
    for e in &rec.events[shown.min(rec.events.len())..] {
        if let Some(line) = describe(&e.kind) {
            println!("{:8.2}  {line}", e.t);
            if let Some(v) = view {
                hopdrone::view::sim::line(v, e.t, &line);
            }
        }
    }
    rec.events.len()
}

fn describe(k: &EventKind) -> Option<String> {
    Some(match k {
        EventKind::Received { from, text } => format!("{from} > {text}"),
        EventKind::Ignored { from, text } => {
            format!("{from} > {text}   (ignored: send 'command' first)")
        }
        EventKind::Replied { to, text } => format!("{to} < {text}"),
        EventKind::ReplyDropped { text, .. } => format!("reply '{text}' dropped (fault injection)"),
        EventKind::CommandLost { from, text } => {
            format!("{from} > {text}   (lost on the way: fault injection)")
        }
        EventKind::LandRefused { text } => format!("land refused: {text}"),
        EventKind::AutoLand { reason } => format!("auto-land: {reason}"),
        EventKind::Emergency { .. } => "EMERGENCY: motors off".into(),
        EventKind::Landed { pose } => format!(
            "landed at x {:.2} y {:.2} yaw {:.0}",
            pose.x, pose.y, pose.yaw_deg
        ),
        EventKind::TookOff { pose } => format!("airborne at height {:.2} m", pose.z),
        EventKind::MotionDone {
            command,
            pose,
            nominal,
            completed,
        } => format!(
            "{command} {}: x {:.2} y {:.2} z {:.2} yaw {:.0} (commanded: {:.2} {:.2} {:.2} yaw {:.0})",
            if *completed { "done" } else { "cut short" },
            pose.x,
            pose.y,
            pose.z,
            pose.yaw_deg,
            nominal.x,
            nominal.y,
            nominal.z,
            nominal.yaw_deg
        ),
        EventKind::DriftBias { bias } => format!(
            "drift on: this run's bias is {:+.1} % distance, {:+.1}° heading, {:+.1} cm sideways per metre",
            bias.scale * 100.0,
            bias.yaw_deg,
            bias.lateral * 100.0
        ),
        EventKind::Finished { pose, nominal } => format!(
            "stopped at x {:.2} y {:.2} z {:.2} yaw {:.0}; dead reckoning says x {:.2} y {:.2} z {:.2} yaw {:.0}",
            pose.x, pose.y, pose.z, pose.yaw_deg, nominal.x, nominal.y, nominal.z, nominal.yaw_deg
        ),
        EventKind::StreamOn { to } => format!("video to {to}"),
        EventKind::StreamOff => "video off".into(),
        EventKind::VideoError { message } => format!("video error: {message}"),
        EventKind::MotionStarted { .. } => return None,
    })
}

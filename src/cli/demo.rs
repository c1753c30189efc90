//! `hopdrone demo`: the whole loop on one machine. A simulated Tello on loopback streams H.264 of
//! its camera; the pilot reads the markers from that video and flies the mission against it.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use anyhow::Context;
use hopdrone::camera::Camera;
use hopdrone::pilot::{FlightConfig, FlightReport, Mission, Outcome};
use hopdrone::rig::demo::{expected_commands, Demo, DemoConfig};
use hopdrone::tello::sim::pose::wrap_deg;
use hopdrone::tello::sim::{Pose, Record, Scenario};
use hopdrone::tello::ClientConfig;
use hopdrone::view::{About, View};

use super::fly::run_flight;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Mission file (TOML) or a built-in mission: default (when omitted), course (flown twice,
    /// with blind moves and with approach, and compared), course-blind.
    #[arg(long)]
    pub mission: Option<PathBuf>,
    /// Simulator scenario (TOML); the built-in one for the mission when omitted (the course's
    /// cards for course and course-blind; 'hopdrone sim --show-scenario').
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
    /// Also write the simulator's record (every command, reply and pose) as JSON here (the
    /// approach run's for the course).
    #[arg(long)]
    pub sim_record: Option<PathBuf>,
    /// Give up (land, exit 1) when the mission has not ended after this many seconds.
    #[arg(long, default_value_t = 600.0)]
    pub timeout: f64,
    /// The camera for marker poses: the simulator's own ('tello-ideal') unless told otherwise.
    #[arg(long, value_name = "FILE.toml|tello", default_value = "tello-ideal")]
    pub camera: String,
    /// With the view, the mission starts when a browser (or script) opens it, and the view
    /// keeps showing the result until Ctrl-C.
    #[command(flatten)]
    pub view: super::view::ViewArgs,
    #[command(flatten)]
    pub detector: super::detector::DetectorArgs,
    /// Fly a swarm of this many simulated drones (1..=64, on 127.0.0.2, 127.0.0.3, …), each
    /// the default mission by its own cards, neighbours 1 m apart (docs/swarm.md).
    #[arg(long, value_name = "N", num_args = 0..=1, default_missing_value = "4")]
    pub drones: Option<usize>,
    /// With --drones: what one drone's failure does to the others.
    #[arg(
        long,
        value_name = "land-all|land-one",
        default_value = "land-all",
        requires = "drones"
    )]
    pub on_drone_failure: String,
    /// With --drones: the simulated cameras' picture size.
    #[arg(
        long,
        value_name = "WxH",
        default_value = "960x720",
        requires = "drones"
    )]
    pub video_size: String,
}

/// One demo flight's result.
struct Flown {
    report: FlightReport,
    record: Record,
    /// The mission did what it says and the drone is down.
    ok: bool,
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    if let Some(n) = args.drones {
        return swarm_demo(n, &args);
    }
    let mission = super::mission::load(args.mission.as_deref())?;
    let scenario = match &args.scenario {
        Some(p) => Scenario::load(p)?,
        None if is_course(&mission) => Scenario::course(),
        None => Scenario::builtin(),
    };
    let flight = FlightConfig {
        camera: Camera::from_arg(&args.camera)?,
        detector: args.detector.load()?,
        ..FlightConfig::default()
    };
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
    let (outcome, code) = fly_demo(&mission, scenario, &flight, &args, &cancel, view.as_ref())?;
    // Decided before the view lingers: the Ctrl-C that ends the lingering is no part of it.
    if let (Some(v), Some(outcome)) = (&view, &outcome) {
        super::view::linger(v, &cancel, outcome);
    }
    Ok(code)
}

/// `demo --drones N`.
fn swarm_demo(n: usize, args: &Args) -> anyhow::Result<ExitCode> {
    if args.mission.is_some() || args.scenario.is_some() {
        anyhow::bail!("--drones flies the default mission by each drone's own cards: leave out --mission and --scenario");
    }
    if !(args.time_scale.is_finite() && (0.01..=100.0).contains(&args.time_scale)) {
        anyhow::bail!(
            "--time-scale must be between 0.01 and 100, got {}",
            args.time_scale
        );
    }
    let on_drone_failure =
        hopdrone::rig::swarm::policy(&args.on_drone_failure).with_context(|| {
            format!(
                "--on-drone-failure must be land-all or land-one, got '{}'",
                args.on_drone_failure
            )
        })?;
    let (width, height) = args
        .video_size
        .split_once('x')
        .and_then(|(w, h)| Some((w.parse::<u32>().ok()?, h.parse::<u32>().ok()?)))
        .filter(|&(w, h)| (64..=1920).contains(&w) && (48..=1440).contains(&h) && w % 16 == 0 && h % 16 == 0)
        .with_context(|| {
            format!(
                "--video-size must be WIDTHxHEIGHT, multiples of 16 within 64x48..1920x1440, got '{}'",
                args.video_size
            )
        })?;
    let cfg = hopdrone::rig::swarm::SwarmDemoConfig {
        drones: n,
        time_scale: args.time_scale,
        fps: args.fps,
        video: hopdrone::tello::sim::video::VideoSettings {
            width,
            height,
            ..Default::default()
        },
        safety: hopdrone::swarm::Safety {
            on_drone_failure,
            ..Default::default()
        },
        ..Default::default()
    };
    super::swarm::demo(&cfg, &args.view)
}

/// The built-in course, flown blind or with approach: its end is compared with where it should be.
fn is_course(mission: &Mission) -> bool {
    mission.name == "course" || mission.name == "course-blind"
}

/// The demo's flights: the mission once, or the course twice (blind, then approach) and compared.
/// The outcome to show in the view (none when nobody opened it) and the exit code.
fn fly_demo(
    mission: &Mission,
    scenario: Scenario,
    flight: &FlightConfig,
    args: &Args,
    cancel: &std::sync::Arc<AtomicBool>,
    view: Option<&View>,
) -> anyhow::Result<(Option<Outcome>, ExitCode)> {
    let nobody = || (None, super::fly::exit_code(&Outcome::Cancelled, false));
    if mission.name != "course" || args.scenario.is_some() {
        let Some(f) = fly_once(mission, scenario, flight, args, cancel, view, true)? else {
            return Ok(nobody());
        };
        if is_course(mission) {
            print_course_end(&mission.name, &f.record);
        }
        let code = super::fly::exit_code(&f.report.outcome, f.ok);
        return Ok((Some(f.report.outcome), code));
    }
    // The course twice from the same start with the same drift: blind moves, then approach.
    let Some(blind) = fly_once(
        &Mission::course_blind(),
        scenario.clone(),
        flight,
        args,
        cancel,
        view,
        true,
    )?
    else {
        return Ok(nobody());
    };
    if cancel.load(Ordering::SeqCst) {
        let code = super::fly::exit_code(&blind.report.outcome, false);
        return Ok((Some(blind.report.outcome), code));
    }
    let Some(guided) = fly_once(mission, scenario, flight, args, cancel, view, false)? else {
        return Ok(nobody());
    };
    crate::say!("--- course: where the drone ended against where it should be ---");
    let b = print_course_end("blind moves", &blind.record);
    let g = print_course_end("approach", &guided.record);
    if let (Some(b), Some(g)) = (b, g) {
        crate::say!(
            "approach ended {:.0} cm from the target, blind moves {:.0} cm",
            g * 100.0,
            b * 100.0
        );
    }
    let worst = if !blind.report.outcome.landing_failed() {
        guided.report.outcome
    } else {
        blind.report.outcome
    };
    let code = super::fly::exit_code(&worst, blind.ok && guided.ok);
    Ok((Some(worst), code))
}

/// Prints where the course ended against [`Scenario::course_end`]; the distance (m).
fn print_course_end(label: &str, record: &Record) -> Option<f64> {
    let (end, _) = record.final_poses()?;
    let want: Pose = Scenario::course_end();
    let d = (end.x - want.x).hypot(end.y - want.y);
    let yaw = wrap_deg(end.yaw_deg - want.yaw_deg).abs();
    crate::say!(
        "{label:>12}: ended at x {:.2} y {:.2} yaw {:.0}°; should be at x {:.2} y {:.2} yaw {:.0}°: {:.1} cm, {:.1}° off",
        end.x,
        end.y,
        end.yaw_deg,
        want.x,
        want.y,
        want.yaw_deg,
        d * 100.0,
        yaw
    );
    Some(d)
}

/// Flies `mission` once against a fresh simulator of `scenario`, printing the transcript and
/// summary; with a view and `wait`, only once a browser opens it (none when nobody did).
fn fly_once(
    mission: &Mission,
    mut scenario: Scenario,
    flight: &FlightConfig,
    args: &Args,
    cancel: &std::sync::Arc<AtomicBool>,
    view: Option<&View>,
    wait: bool,
) -> anyhow::Result<Option<Flown>> {
    Demo::resolve(mission, &mut scenario)?;
    let cfg = DemoConfig {
        time_scale: args.time_scale,
        fps: args.fps,
        ..DemoConfig::default()
    };
    let demo = Demo::start(scenario, &cfg)?;
    crate::say!(
        "demo: simulated Tello on {} (time ×{}, {} fps); mission '{}'",
        demo.sim.command_addr(),
        args.time_scale,
        args.fps,
        mission.name
    );
    if let (Some(v), true) = (view, wait) {
        crate::say!("view: the mission starts when the page opens (Ctrl-C quits)");
        if !v.wait_for_viewer(cancel) {
            crate::say!("no browser opened the view; nothing flew");
            demo.finish();
            return Ok(None);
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
                    crate::say!("demo: no end after {:.0} s: landing", limit.as_secs_f64());
                    cancel.store(true, Ordering::SeqCst);
                    break;
                }
                std::thread::sleep(Duration::from_millis(20));
            }
        });
        let r = run_flight(
            mission,
            &demo.link,
            flight,
            args.record.as_deref(),
            cancel,
            view,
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
    crate::say!("simulator flew: {}", flown.join(", "));
    // Guided actions fly what they measure: such a mission is complete when every bound
    // pattern fired, in order; any other when the simulator flew exactly its commands.
    let guided = mission
        .bindings
        .iter()
        .any(|b| b.commands.iter().any(|a| a.needs_pose()));
    let (completed, expected) = if guided {
        let fired: Vec<&str> = report.fired.iter().map(|(_, n)| n.as_str()).collect();
        let bound: Vec<&str> = mission
            .bindings
            .iter()
            .filter(|b| !b.commands.is_empty())
            .map(|b| b.name.as_str())
            .collect();
        (
            fired == bound,
            format!("every card to fire: {}", bound.join(", ")),
        )
    } else {
        let expected = expected_commands(mission);
        (flown == expected, expected.join(", "))
    };
    if let Some((end, nominal)) = record.final_poses() {
        crate::say!(
            "ended at x {:.2} y {:.2} yaw {:.0}°; the commands say x {:.2} y {:.2} yaw {:.0}° (drift: {:.0} cm, {:.1}°)",
            end.x,
            end.y,
            end.yaw_deg,
            nominal.x,
            nominal.y,
            nominal.yaw_deg,
            end.distance(&nominal) * 100.0,
            wrap_deg(end.yaw_deg - nominal.yaw_deg).abs()
        );
    }
    let ok = report.outcome == Outcome::Landed && completed && landed;
    if ok {
        crate::say!(
            "mission completed and landed (telemetry: {})",
            report.touchdown.details()
        );
    } else {
        crate::say!(
            "mission NOT completed: {}, landed {landed}; expected: {expected}; {}",
            report.outcome,
            report.touchdown,
        );
    }
    Ok(Some(Flown { report, record, ok }))
}

//! `hopdrone bench pilot`: the whole loop's costs on this machine, against the frame budget;
//! `hopdrone bench decode`: openh264 alone (`bench/decode.rs`).
//! (Per-stage speed is measured by criterion: `cargo bench --bench detect|hopfield|video|render`.)

use std::process::ExitCode;
use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};

use hopdrone::pilot::flight::{median_p95, peak_rss_bytes};
use hopdrone::pilot::{Event, Mission};
use hopdrone::tello::sim::Scenario;

mod decode;
pub(crate) mod flight;
mod swarm;

use flight::{fly, hover_scenario};

#[derive(clap::Subcommand, Debug)]
pub enum Command {
    /// Fly the simulator at 960×720 and report latency, per-frame costs and memory.
    Pilot(PilotArgs),
    /// Time openh264 on an .h264 file (median ms per picture, pictures per second) and say
    /// whether it was built with its assembly kernels.
    Decode(decode::DecodeArgs),
    /// Fly the default mission against the simulator N times with random faults and check the
    /// safety invariants from the simulator's record (exit 1 on any violation).
    Chaos(ChaosArgs),
    /// What N simulated drones cost one pilot process: per drone frames decoded and processed
    /// per second, CPU per frame, frame-to-command latency; peak memory; the simulator's cost.
    Swarm(swarm::SwarmArgs),
}

#[derive(clap::Args, Debug)]
pub struct ChaosArgs {
    /// Number of runs.
    #[arg(long, default_value_t = 20)]
    pub runs: usize,
    /// Seed of the faults (each run draws its own from it).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Index of the first run (`--first I --runs 1` repeats run I of a seed).
    #[arg(long, default_value_t = 0)]
    pub first: usize,
    /// Simulated seconds per real second.
    #[arg(long, default_value_t = 10.0)]
    pub time_scale: f64,
    /// Print every run, not only those with a violation.
    #[arg(long)]
    pub verbose_runs: bool,
    /// Fly a swarm of this many simulated drones in each run, with faults on random drones,
    /// and check the swarm's invariants too (separation, land-all).
    #[arg(long, value_name = "N")]
    pub drones: Option<usize>,
}

#[derive(clap::Args, Debug)]
pub struct PilotArgs {
    /// Camera frames per second.
    #[arg(long, default_value_t = 30)]
    pub fps: u32,
    /// Seconds of hovering in front of a marker after the course, to watch memory (600 for
    /// the ten-minute check).
    #[arg(long, default_value_t = 20)]
    pub hover_seconds: u64,
    /// Then fly again with the browser view serving three clients (a page, an MJPEG reader
    /// and a stuck one), and compare the pilot's per-frame time and latency with and without
    /// it (ADDR: any free loopback port when omitted).
    #[arg(long, value_name = "ADDR", num_args = 0..=1, default_missing_value = "127.0.0.1:0",
          value_parser = super::view::parse_addr)]
    pub view: Option<std::net::SocketAddr>,
    /// With --view: rounds of (without, with) the view, interleaved so that other load on the
    /// machine falls on both.
    #[arg(long, default_value_t = 2)]
    pub rounds: u32,
}

pub fn run(command: Command) -> anyhow::Result<ExitCode> {
    match command {
        Command::Pilot(a) => pilot(a),
        Command::Decode(a) => decode::run(a),
        Command::Chaos(a) => chaos(a),
        Command::Swarm(a) => swarm::swarm(a),
    }
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

fn pilot(a: PilotArgs) -> anyhow::Result<ExitCode> {
    let budget = 1000.0 / a.fps.max(1) as f64;
    let mission = Mission::builtin();
    println!(
        "bench pilot: simulator and pilot in one process, 960x720 at {} fps, time scale 1",
        a.fps
    );
    println!("course: the default mission…");
    let course = fly(
        &mission,
        Scenario::builtin(),
        a.fps,
        None,
        &mut |_: &Event| {},
    )?;
    println!(
        "hover: {} s in front of an unbound marker…",
        a.hover_seconds
    );
    let still = fly(
        &mission,
        hover_scenario(),
        a.fps,
        Some(Duration::from_secs(a.hover_seconds)),
        &mut |_: &Event| {},
    )?;

    println!("--- results ---");
    println!(
        "outcome: course {:?}, hover {:?} after {} frames",
        course.report.outcome, still.report.outcome, still.report.frames
    );
    if let Some((m, p)) = median_p95(&course.report.latencies) {
        println!(
            "frame-to-command latency ({} commands): median {:.1} ms, p95 {:.1} ms",
            course.report.latencies.len(),
            ms(m),
            ms(p)
        );
    }
    let mut processing = course.report.processing.clone();
    processing.merge(&still.report.processing);
    let decoded = course.decoded + still.decoded;
    let decode_mean = ms(course.decode + still.decode) / decoded.max(1) as f64;
    if let Some((m, p)) = processing.median_p95() {
        println!(
            "pilot per frame: decode {decode_mean:.2} ms (mean) + detect and recognise {:.2} ms (median, p95 {:.2}) = {:.2} ms, {:.0} % of the {budget:.1} ms frame period",
            ms(m),
            ms(p),
            decode_mean + ms(m),
            (decode_mean + ms(m)) / budget * 100.0
        );
    }
    let sim_frames = course.sim_frames + still.sim_frames;
    let sim_ms = (course.sim_work_us + still.sim_work_us) as f64 / 1e3 / sim_frames.max(1) as f64;
    println!(
        "simulator per frame: render and encode {sim_ms:.2} ms, {:.0} % of the frame period ({sim_frames} frames)",
        sim_ms / budget * 100.0
    );
    println!(
        "frames: {} sent by the simulator, {} decoded, {} processed by the pilot",
        sim_frames,
        decoded,
        processing.count()
    );
    if let Some(peak) = peak_rss_bytes() {
        println!(
            "peak resident memory (pilot and simulator together): {:.1} MB (target for the pilot alone: under 64 MB)",
            peak as f64 / 1e6
        );
    }
    let samples = &still.rss;
    if samples.len() >= 4 {
        // Skip the first quarter (start-up, first IDR), then compare the second quarter's
        // average with the last quarter's.
        let q = samples.len() / 4;
        let avg =
            |s: &[(Duration, u64)]| s.iter().map(|x| x.1 as f64).sum::<f64>() / s.len() as f64;
        let early = avg(&samples[q..2 * q]);
        let late = avg(&samples[3 * q..]);
        let span = samples[samples.len() - 1].0.as_secs_f64() - samples[q].0.as_secs_f64();
        println!(
            "memory while hovering: {:.1} MB early, {:.1} MB late ({:+.2} MB over {span:.0} s)",
            early / 1e6,
            late / 1e6,
            (late - early) / 1e6
        );
    }
    if let Some(addr) = a.view {
        super::view::bench(addr, &mission, a.fps, a.hover_seconds, a.rounds)?;
    }
    Ok(ExitCode::SUCCESS)
}

/// The suite injects panics on purpose and counts how each was landed; their messages and
/// backtraces on stderr would bury the summary. Any other panic still prints as usual.
fn quiet_injected_panics() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let message = info
            .payload()
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| info.payload().downcast_ref::<&str>().copied())
            .unwrap_or("");
        if !message.starts_with("injected panic") {
            default(info);
        }
    }));
}

fn chaos(a: ChaosArgs) -> anyhow::Result<ExitCode> {
    use hopdrone::rig::chaos::{self, ChaosConfig};
    if !(a.time_scale.is_finite() && (0.5..=50.0).contains(&a.time_scale)) {
        anyhow::bail!(
            "--time-scale must be between 0.5 and 50, got {}",
            a.time_scale
        );
    }
    if a.runs == 0 {
        anyhow::bail!("--runs must be at least 1");
    }
    if let Some(n) = a.drones {
        if !(1..=16).contains(&n) {
            anyhow::bail!("--drones must be 1..=16, got {n}");
        }
        return swarm::chaos(n, a.runs, a.seed, a.first, a.time_scale, a.verbose_runs);
    }
    // The flights' cancel flag is the signal flag, so that the suite's SIGTERM lands a flight
    // instead of ending the process.
    let cancel = hopdrone::pilot::flight::ctrl_c_flag()?;
    quiet_injected_panics();
    let cfg = ChaosConfig {
        runs: a.runs,
        first: a.first,
        seed: a.seed,
        time_scale: a.time_scale,
        ..ChaosConfig::default()
    };
    println!(
        "chaos: {} runs of the default mission, seed {}, time x{}",
        cfg.runs, cfg.seed, cfg.time_scale
    );
    let started = Instant::now();
    let stop = AtomicBool::new(false);
    let report = chaos::run(&cfg, &cancel, &stop, &mut |r| {
        if a.verbose_runs || !r.violations.is_empty() {
            let faults: Vec<String> = r.faults.iter().map(|(k, p)| format!("{k} ({p})")).collect();
            println!(
                "run {:>4}: {:<40} {:>3} commands, {:.1} s; faults: {}",
                r.index,
                r.outcome,
                r.commands,
                r.real_time.as_secs_f64(),
                if faults.is_empty() {
                    "none".into()
                } else {
                    faults.join(", ")
                }
            );
        }
        for v in &r.violations {
            println!("    VIOLATION: {v}");
        }
        if !r.violations.is_empty() {
            println!("    the simulator's record (simulated s):");
            for line in &r.record {
                println!("      {line}");
            }
        }
    });
    let n = report.runs.len();
    println!("--- chaos summary ---");
    println!(
        "runs: {n} in {:.0} s; mission completed in {}, the rest landed early",
        started.elapsed().as_secs_f64(),
        report.completed()
    );
    println!("faults injected (runs with each kind):");
    for (k, c) in report.faults_by_kind() {
        println!("  {k:<18} {c}");
    }
    println!("outcomes:");
    for (k, c) in report.outcomes() {
        println!("  {c:>5}  {k}");
    }
    let violations = report.violations();
    println!("violations: {}", violations.len());
    Ok(if violations.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(super::EXIT_FAILURE)
    })
}

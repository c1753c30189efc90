//! `hopdrone bench swarm`: what N drones cost one pilot process, and `bench chaos --drones N`:
//! the swarm's chaos suite ([`hopdrone::rig::swarm_chaos`]).

use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::{Duration, Instant};

use hopdrone::pilot::flight::peak_rss_bytes;
use hopdrone::pilot::Event;
use hopdrone::rig::swarm::{SwarmDemo, SwarmDemoConfig};
use hopdrone::swarm::{fly_swarm, SwarmEvent};
use hopdrone::tello::sim::video::VideoSettings;

#[derive(clap::Args, Debug)]
pub struct SwarmArgs {
    /// Simulated drones (on 127.0.0.2, 127.0.0.3, …).
    #[arg(long, default_value_t = 4)]
    pub drones: usize,
    /// Seconds to measure at most (the missions end sooner on a fast machine).
    #[arg(long, default_value_t = 60.0)]
    pub seconds: f64,
    /// Camera frames per second of every drone.
    #[arg(long, default_value_t = 15)]
    pub fps: u32,
    /// The cameras' picture size.
    #[arg(long, value_name = "WxH", default_value = "960x720")]
    pub video_size: String,
    /// Threads of the pilot's shared decode and detection pool (0: one per core).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// Niceness of the simulated cameras' threads: above 0 they yield the cores to the pilot,
    /// as real drones' cameras (on their own hardware) would not take them.
    #[arg(long, default_value_t = 0, value_parser = clap::value_parser!(i32).range(0..=19))]
    pub sim_nice: i32,
    /// Every simulated camera shoots at the same instant, so that each of the swarm's frames
    /// reaches the pilot in one burst: the worst case (by default each camera has its own
    /// phase in the frame period, as free-running real cameras do).
    #[arg(long)]
    pub cameras_in_step: bool,
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

fn parse_size(s: &str) -> anyhow::Result<(u32, u32)> {
    s.split_once('x')
        .and_then(|(w, h)| Some((w.parse::<u32>().ok()?, h.parse::<u32>().ok()?)))
        .filter(|&(w, h)| {
            (64..=1920).contains(&w) && (48..=1440).contains(&h) && w % 16 == 0 && h % 16 == 0
        })
        .ok_or_else(|| {
            anyhow::anyhow!(
                "--video-size must be WIDTHxHEIGHT, multiples of 16 within 64x48..1920x1440, got '{s}'"
            )
        })
}

/// Every drone flies the default mission by its own cards (the demo's layout, time x2), for at
/// most `--seconds`: frames are decoded and processed all along, and each of the seven firings
/// of a drone is one frame-to-command latency.
pub fn swarm(a: SwarmArgs) -> anyhow::Result<ExitCode> {
    let (width, height) = parse_size(&a.video_size)?;
    if !(a.seconds.is_finite() && (1.0..=600.0).contains(&a.seconds)) {
        anyhow::bail!("--seconds must be 1..=600, got {}", a.seconds);
    }
    if a.fps == 0 || a.fps > 60 {
        anyhow::bail!("--fps must be 1..=60, got {}", a.fps);
    }
    let cfg = SwarmDemoConfig {
        drones: a.drones,
        time_scale: 2.0,
        fps: a.fps,
        video: VideoSettings {
            width,
            height,
            nice: a.sim_nice,
            ..VideoSettings::default()
        },
        cameras_in_step: a.cameras_in_step,
        ..SwarmDemoConfig::default()
    };
    let mut demo = SwarmDemo::start(&cfg, &mut |_, _| {})?;
    demo.config.threads = a.threads;
    println!(
        "bench swarm: {} simulated drones, {width}x{height} at {} fps, {:.0} s, one pilot process on {} cores, simulated cameras at nice {}, {}",
        a.drones,
        a.fps,
        a.seconds,
        std::thread::available_parallelism().map_or(1, |p| p.get()),
        a.sim_nice,
        if a.cameras_in_step {
            "all shooting at the same instant"
        } else {
            "each at its own phase"
        }
    );
    let cancel = AtomicBool::new(false);
    let done = AtomicBool::new(false);
    let started = Instant::now();
    // Each camera's count of frames sent when its drone's flight ended (landed): the frames the
    // pilot had to decode. The simulator streams on until the last drone is done, and those
    // later frames reach a pilot that no longer reads them.
    let cameras = demo.fleet.cameras();
    let sent_in_flight: Vec<AtomicU64> = cameras.iter().map(|_| AtomicU64::new(0)).collect();
    let observer = |e: &SwarmEvent| {
        if let SwarmEvent::Drone {
            drone,
            event: Event::Finished { .. },
        } = e
        {
            if let (Some(c), Some(n)) = (cameras.get(*drone), sent_in_flight.get(*drone)) {
                n.store(c.counters.frames.load(Ordering::SeqCst), Ordering::SeqCst);
            }
        }
    };
    let report = std::thread::scope(|s| {
        s.spawn(|| {
            let end = started + Duration::from_secs_f64(a.seconds);
            while !done.load(Ordering::SeqCst) && Instant::now() < end {
                std::thread::sleep(Duration::from_millis(20));
            }
            cancel.store(true, Ordering::SeqCst);
        });
        let r = fly_swarm(&demo.swarm, &cancel, &demo.config, &observer, &mut |_| {});
        done.store(true, Ordering::SeqCst);
        r
    })?;
    let secs = started.elapsed().as_secs_f64().min(a.seconds + 1.0);
    println!(
        "{} of {} drones completed their missions in {secs:.1} s",
        report.completed(),
        report.drones.len()
    );
    println!(
        "{:<5} {:>9} {:>9} {:>9} {:>10} {:>10} {:>10} {:>9} {:>9}",
        "drone",
        "sent/s",
        "decoded/s",
        "proc./s",
        "decode ms",
        "detect ms",
        "cpu/frame",
        "lat. med",
        "lat. p95"
    );
    let mut worst_p95 = Duration::ZERO;
    let mut all_processed = true;
    let mut all_decoded = true;
    for (i, d) in report.drones.iter().enumerate() {
        let sent = sent_in_flight
            .get(i)
            .map_or(0, |n| n.load(Ordering::SeqCst));
        let decoded = d.video.decoder.decoded;
        let (processed, pcpu, lat) = match &d.flight {
            Some(f) => (f.frames, f.perception_cpu, f.latency_summary()),
            None => (0, Duration::ZERO, None),
        };
        let per = |t: Duration, n: u64| ms(t) / n.max(1) as f64;
        let (med, p95) = lat.unwrap_or_default();
        worst_p95 = worst_p95.max(p95);
        // A frame replaced in the slot before the pilot took it was decoded but not processed.
        all_processed &= d.video.skipped == 0 && decoded > 0;
        println!(
            "{:<5} {:>9.1} {:>9.1} {:>9.1} {:>10.2} {:>10.2} {:>10.2} {:>9} {:>9}",
            d.name,
            sent as f64 / secs,
            decoded as f64 / secs,
            processed as f64 / secs,
            per(d.video.decode_cpu, decoded),
            per(pcpu, processed),
            per(d.video.decode_cpu, decoded) + per(pcpu, processed),
            lat.map_or("-".into(), |_| format!("{:.1} ms", ms(med))),
            lat.map_or("-".into(), |_| format!("{:.1} ms", ms(p95))),
        );
        if sent > decoded || sent == 0 {
            // Where the frames went that the target counts: every frame sent while the drone
            // flew must be decoded. Lost: never assembled (datagrams lost), failed, or dropped
            // until an IDR; the others were still on their way to the decoder when the drone's
            // counters were read, a few milliseconds after it landed.
            let units = d.video.assembler.units_out;
            let ds = &d.video.decoder;
            let never = sent.saturating_sub(units);
            let lost = never + ds.failed + ds.dropped;
            all_decoded &= lost == 0 && sent > 0;
            println!(
                "      {}: {} sent before its flight ended but not decoded: {} lost ({never} never assembled, {} failed, {} dropped until an IDR), {} held, {} still on the way",
                d.name,
                sent.saturating_sub(decoded),
                lost,
                ds.failed,
                ds.dropped,
                ds.held,
                sent.saturating_sub(decoded + lost + ds.held),
            );
        }
        if let Some(e) = &d.error {
            println!("      {}: {e}", d.name);
        }
    }
    let (mut frames, mut work_us, mut cpu_us, mut rendered) = (0u64, 0u64, 0u64, 0u64);
    for c in demo.fleet.cameras() {
        frames += c.counters.frames.load(Ordering::Relaxed);
        work_us += c.counters.work_us.load(Ordering::Relaxed);
        cpu_us += c.counters.cpu_us.load(Ordering::Relaxed);
        rendered += c.counters.rendered.load(Ordering::Relaxed);
    }
    let per_frame = |us: u64| us as f64 / 1e3 / frames.max(1) as f64;
    println!(
        "simulator: {frames} frames sent ({rendered} rendered anew, the rest an unchanged view's picture with fresh noise); render and encode {:.2} ms of CPU per frame ({:.2} ms of wall time, with the waits for a core); {:.2} CPU seconds per second",
        per_frame(cpu_us),
        per_frame(work_us),
        cpu_us as f64 / 1e6 / secs
    );
    if let Some(peak) = peak_rss_bytes() {
        println!(
            "peak resident memory of the process (pilot and simulators together): {:.1} MB",
            peak as f64 / 1e6
        );
    }
    println!(
        "every frame sent before its drone landed decoded: {}; every decoded frame processed: {}; worst p95 frame-to-command latency {:.1} ms",
        if all_decoded { "yes" } else { "no" },
        if all_processed {
            "yes"
        } else {
            "no (frames replaced before the pilot took them)"
        },
        ms(worst_p95)
    );
    drop(demo);
    Ok(ExitCode::SUCCESS)
}

/// `bench chaos --drones N`.
pub fn chaos(
    drones: usize,
    runs: usize,
    seed: u64,
    first: usize,
    time_scale: f64,
    verbose: bool,
) -> anyhow::Result<ExitCode> {
    use hopdrone::rig::swarm_chaos::{run, SwarmChaosConfig};
    let cfg = SwarmChaosConfig {
        drones,
        runs,
        first,
        seed,
        time_scale,
        ..SwarmChaosConfig::default()
    };
    println!("chaos: {runs} runs of a swarm of {drones}, seed {seed}, time x{time_scale}");
    let started = Instant::now();
    let stop = hopdrone::pilot::flight::ctrl_c_flag()?;
    let report = run(&cfg, &stop, &mut |r| {
        if verbose || !r.violations.is_empty() {
            let faults: Vec<String> = r
                .faults
                .iter()
                .map(|(d, k, p)| match d {
                    Some(i) => format!("d{}: {k} ({p})", i + 1),
                    None => format!("swarm: {k} ({p})"),
                })
                .collect();
            println!(
                "run {:>4}: {} of {drones} completed, {}, closest {}, {:.1} s; faults: {}",
                r.index,
                r.completed,
                match &r.land_all {
                    Some(w) => format!("land-all ({w})"),
                    None => format!("{}", r.policy),
                },
                r.min_separation_m
                    .map_or("-".into(), |m| format!("{m:.2} m")),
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
    });
    let n = report.runs.len();
    let completed: usize = report.runs.iter().map(|r| r.completed).sum();
    let land_alls = report.runs.iter().filter(|r| r.land_all.is_some()).count();
    let closest = report
        .runs
        .iter()
        .filter_map(|r| r.min_separation_m)
        .fold(f64::INFINITY, f64::min);
    println!("--- chaos summary ---");
    println!(
        "runs: {n} in {:.0} s; {completed} of {} drone missions completed; land-all in {land_alls} runs; closest two drones came {closest:.2} m",
        started.elapsed().as_secs_f64(),
        n * drones
    );
    let violations = report.violations();
    println!("violations: {}", violations.len());
    Ok(if violations.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(crate::cli::EXIT_FAILURE)
    })
}

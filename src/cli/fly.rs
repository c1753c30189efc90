//! `hopdrone fly`: fly a Tello (or a simulator) with a mission. `demo` reuses all of this.

use std::io::Write;
use std::net::IpAddr;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

use anyhow::Context;
use hopdrone::hopfield::Recognition;
use hopdrone::pilot::flight::median_p95;
use hopdrone::pilot::link::{Link, LinkConfig};
use hopdrone::pilot::{
    Event, FlightConfig, FlightReport, FrameOutcome, Mission, Observer, Outcome,
};
use hopdrone::video::source::{Frame, FrameSource};
use hopdrone::view::{About, View};
use image::{Rgb, RgbImage};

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
    let mut transcript = Transcript::new(record)?;
    let mut observer = Tee {
        first: &mut transcript,
        view: view.map(View::observer),
    };
    let report = link.fly(mission, cancel, flight, &mut observer)?;
    print_summary(&report, link);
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
    println!(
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

/// The run summary: what fired, how fast, how much memory.
pub fn print_summary(report: &FlightReport, link: &Link) {
    println!("--- summary ---");
    println!("outcome: {}", report.outcome);
    println!("frames processed: {}", report.frames);
    let fired: Vec<String> = report
        .fired
        .iter()
        .map(|(f, n)| format!("{n} (frame {f})"))
        .collect();
    println!(
        "fired: {}",
        if fired.is_empty() {
            "nothing".into()
        } else {
            fired.join(", ")
        }
    );
    if let Some((m, p)) = median_p95(&report.latencies) {
        println!("frame-to-command latency: median {}, p95 {}", ms(m), ms(p));
    }
    if let Some((m, p)) = report.processing_summary() {
        let share = m.as_secs_f64() / (1.0 / 30.0) * 100.0;
        println!(
            "processing per frame (detect + recognise + pose): median {}, p95 {} ({share:.0} % of a 33 ms frame)",
            ms(m),
            ms(p)
        );
    }
    let v = link.video.stats();
    println!(
        "video: {} decoded, {} failed, {} dropped, {} skipped (newer frame came first)",
        v.decoder.decoded, v.decoder.failed, v.decoder.dropped, v.skipped
    );
    let c = link.client.stats();
    println!(
        "commands: {} sent, {} keep-alives, {} stale replies drained",
        c.sent, c.keepalives, c.stale_replies
    );
    if let Some(rss) = report.peak_rss_bytes {
        println!("peak memory: {:.1} MB", rss as f64 / 1e6);
    }
}

/// Prints the live transcript; with a folder, also writes it there with annotated frames.
pub struct Transcript {
    dir: Option<PathBuf>,
    log: Option<std::fs::File>,
    saved: usize,
}

/// Frames written at most, so a long flight does not fill the disk.
const MAX_RECORDED: usize = 600;

impl Transcript {
    pub fn new(dir: Option<&Path>) -> anyhow::Result<Transcript> {
        let log = match dir {
            Some(d) => {
                std::fs::create_dir_all(d)
                    .with_context(|| format!("creating the recording folder {}", d.display()))?;
                Some(
                    std::fs::File::create(d.join("transcript.txt"))
                        .with_context(|| format!("writing into {}", d.display()))?,
                )
            }
            None => None,
        };
        Ok(Transcript {
            dir: dir.map(Path::to_path_buf),
            log,
            saved: 0,
        })
    }

    fn line(&mut self, s: String) {
        println!("{s}");
        if let Some(f) = &mut self.log {
            let _ = writeln!(f, "{s}");
        }
    }
}

impl Observer for Transcript {
    fn event(&mut self, e: &Event) {
        let line = match e {
            Event::Recognized {
                frame,
                name,
                rotation,
                distance,
                votes,
            } => format!(
                "frame {frame:>5}  saw '{name}' (rotation {}°, {distance} bits off, {votes} votes)",
                *rotation as u32 * 90
            ),
            Event::Rejected { frame, reason } => {
                format!("frame {frame:>5}  marker rejected: {reason}")
            }
            Event::Fired {
                frame,
                name,
                commands,
            } => format!("frame {frame:>5}  FIRE '{name}': {}", commands.join(", ")),
            Event::Held { frame, name, why } => {
                format!("frame {frame:>5}  hold '{name}': {why}")
            }
            Event::Sent { command } => format!("             -> {command}"),
            Event::Replied {
                command,
                reply,
                took,
            } => format!(
                "             <- {command}: {reply} ({:.1} s)",
                took.as_secs_f64()
            ),
            Event::Approach { text } => format!("             {text}"),
            Event::Landing { why } => format!("LANDING: {why}"),
            Event::Finished { outcome } => format!("finished: {outcome}"),
        };
        // Sightings repeat every frame; keep the transcript readable.
        if matches!(e, Event::Recognized { votes, .. } if *votes > 1) {
            tracing::debug!("{line}");
            return;
        }
        self.line(line);
    }

    fn frame(&mut self, frame: &Frame, outcome: &FrameOutcome) {
        let Some(dir) = &self.dir else { return };
        let interesting = !outcome.sightings.is_empty() || frame.index.is_multiple_of(15);
        if !interesting || self.saved >= MAX_RECORDED {
            return;
        }
        let img = annotate(&frame.image, outcome);
        let path = dir.join(format!("frame-{:06}.png", frame.index));
        match img.save(&path) {
            Ok(()) => self.saved += 1,
            Err(e) => {
                tracing::warn!("recording stopped: cannot write {}: {e}", path.display());
                self.dir = None;
            }
        }
    }
}

/// The frame in colour with each marker outlined: green when recognised (a dot on the printed
/// top-left), red when rejected.
pub fn annotate(gray: &image::GrayImage, outcome: &FrameOutcome) -> RgbImage {
    let mut img = RgbImage::from_fn(gray.width(), gray.height(), |x, y| {
        let v = gray.get_pixel(x, y).0[0];
        Rgb([v, v, v])
    });
    for s in &outcome.sightings {
        let colour = match s.recognition {
            Recognition::Known { .. } => Rgb([0, 220, 0]),
            Recognition::Unknown { .. } => Rgb([230, 0, 0]),
        };
        let c = s.detection.corners;
        for i in 0..4 {
            let (a, b) = (c[i], c[(i + 1) % 4]);
            imageproc::drawing::draw_line_segment_mut(&mut img, (a.x, a.y), (b.x, b.y), colour);
        }
        if s.recognition.is_known() {
            imageproc::drawing::draw_filled_circle_mut(
                &mut img,
                (c[0].x as i32, c[0].y as i32),
                5,
                colour,
            );
        }
    }
    img
}

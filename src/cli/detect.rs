//! `hopdrone detect PATH...`: find markers in image files, folders of images and .h264 files,
//! and with `--patterns`, say which pattern each is.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::Context;
use hopdrone::camera::Camera;
use hopdrone::detect::hint::{self, GridHint};
use hopdrone::detect::pose::{self, MarkerPose};
use hopdrone::detect::{debug, Detection, Detector, DetectorConfig};
use hopdrone::hopfield::{PatternSet, Recognition, Recognizer, RecognizerConfig, Scratch};
use hopdrone::pilot::{perceive, Mission};
use hopdrone::GridSize;
use image::GrayImage;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Image files (PNG, JPEG), Annex-B .h264 files, or folders of them (read in name order).
    #[arg(required_unless_present = "show_config", value_name = "PATH")]
    pub paths: Vec<PathBuf>,
    /// Data cells of the markers to read, ROWSxCOLS (the black border not counted). Default
    /// 10x10, or the grid of `--config`.
    #[arg(long)]
    pub grid: Option<GridSize>,
    /// Search on the frame shrunk by this factor (1 = full resolution, 0 = automatic).
    #[arg(long, value_name = "N")]
    pub decimate: Option<u32>,
    /// Detector settings (TOML, any `DetectorConfig` field); `--grid` and `--decimate` override.
    #[arg(long, value_name = "FILE.toml")]
    pub config: Option<PathBuf>,
    /// Print the effective detector settings as TOML and exit.
    #[arg(long)]
    pub show_config: bool,
    /// One JSON object per frame on stdout instead of the human summary.
    #[arg(long)]
    pub json: bool,
    /// Write the stage images of every frame (PNG) into this folder.
    #[arg(long, value_name = "DIR")]
    pub debug_dir: Option<PathBuf>,
    /// Recognise each marker against this pattern file (`builtin` for the built-in set, named
    /// as the default mission names it: takeoff, forward, …): adds "pattern", "rotation" and
    /// "distance", and corners start from the printed top-left. The grid size comes from the
    /// file.
    #[arg(long, value_name = "FILE", conflicts_with = "mission")]
    pub patterns: Option<PathBuf>,
    /// Recognise each marker as this mission does, by its names: a mission file or a built-in
    /// mission (default, course, course-blind). Like --patterns otherwise.
    #[arg(long, value_name = "FILE|NAME")]
    pub mission: Option<PathBuf>,
    /// Printed size of the markers (outer edge of the black border, across the columns), metres
    /// (0.20 for 20 cm): adds "pose" to each detection and distance and bearing to the summary.
    #[arg(long, value_name = "METRES", value_parser = super::marker_size_arg)]
    pub marker_size: Option<f64>,
    /// The camera for --marker-size: 'tello' (a published Tello calibration, the default),
    /// 'tello-ideal' (the renders' and simulator's camera) or a TOML file ('hopdrone calibrate'
    /// writes one).
    #[arg(long, value_name = "FILE.toml|tello", requires = "marker_size")]
    pub camera: Option<String>,
}

/// File extensions taken from folders: images, and H.264 streams.
const IMAGE_EXTS: [&str; 3] = ["png", "jpg", "jpeg"];
const VIDEO_EXTS: [&str; 3] = ["h264", "264", "h26l"];

fn ext_in(p: &Path, exts: &[&str]) -> bool {
    p.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| exts.contains(&e.to_ascii_lowercase().as_str()))
}

fn is_input_name(p: &Path) -> bool {
    ext_in(p, &IMAGE_EXTS) || ext_in(p, &VIDEO_EXTS)
}

/// Expands folders into their image files, sorted by name; files are kept as given.
/// A folder that cannot be listed is an error entry for that folder.
pub fn expand_paths(paths: &[PathBuf]) -> Vec<Result<PathBuf, (PathBuf, anyhow::Error)>> {
    let mut out = Vec::new();
    for p in paths {
        if p.is_dir() {
            match std::fs::read_dir(p) {
                Ok(rd) => {
                    let mut files: Vec<PathBuf> = rd
                        .filter_map(|e| e.ok().map(|e| e.path()))
                        .filter(|f| f.is_file() && is_input_name(f))
                        .collect();
                    files.sort();
                    if files.is_empty() {
                        out.push(Err((
                            p.clone(),
                            anyhow::anyhow!("folder holds no PNG, JPEG or .h264 files"),
                        )));
                    }
                    out.extend(files.into_iter().map(Ok));
                }
                Err(e) => out.push(Err((
                    p.clone(),
                    anyhow::Error::new(e).context("cannot list folder"),
                ))),
            }
        } else {
            out.push(Ok(p.clone()));
        }
    }
    out
}

/// One grey frame of an input.
pub struct InputFrame {
    /// Position in the input (picture number in a stream).
    pub index: u64,
    pub image: GrayImage,
    /// Milliseconds openh264's decode call took for this picture; `None` for images.
    pub decode_ms: Option<f64>,
}

/// A sequence of grey frames from one input. An `Err` item concerns one frame; the frames
/// after it still come.
pub type Frames = Box<dyn Iterator<Item = anyhow::Result<InputFrame>>>;

/// Opens one input as frames: an image file is a single frame, an Annex-B `.h264` file is
/// decoded picture by picture (`video::source`). The only place that knows input formats.
pub fn open_frames(path: &Path) -> anyhow::Result<Frames> {
    if !path.exists() {
        anyhow::bail!("no such file or folder: check the path");
    }
    if ext_in(path, &VIDEO_EXTS) {
        use hopdrone::video::source::{FrameSource, H264FileSource};
        let mut src = H264FileSource::open(path)?;
        // A broken stream could fail on every call; give up after this many errors in a row.
        const MAX_ERRORS_IN_A_ROW: u32 = 50;
        let mut errors = 0;
        return Ok(Box::new(std::iter::from_fn(move || {
            if errors >= MAX_ERRORS_IN_A_ROW {
                return None;
            }
            match src.next_frame() {
                Ok(Some(f)) => {
                    errors = 0;
                    let decode = src.stats().decoder.last_decode;
                    Some(Ok(InputFrame {
                        index: f.index,
                        image: f.image,
                        decode_ms: Some(decode.as_secs_f64() * 1e3),
                    }))
                }
                Ok(None) => None,
                Err(e) => {
                    errors += 1;
                    Some(Err(anyhow::Error::new(e)))
                }
            }
        })));
    }
    let img = match image::open(path) {
        Ok(i) => i.into_luma8(),
        Err(e @ image::ImageError::Limits(_)) => anyhow::bail!(
            "the image is too large to decode within the memory limit ({e}): scale it down first"
        ),
        Err(e) => {
            return Err(anyhow::Error::new(e).context(
                "not a readable image: give a PNG or JPEG file, an .h264 file, or a folder",
            ))
        }
    };
    Ok(Box::new(std::iter::once(Ok(InputFrame {
        index: 0,
        image: img,
        decode_ms: None,
    }))))
}

#[derive(serde::Serialize)]
struct JsonDetection {
    corners: [[f32; 2]; 4],
    bits: String,
    rows: usize,
    cols: usize,
    margin: f32,
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    recognition: Option<JsonRecognition>,
    /// With --marker-size: the pose, or null when the corners give none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pose: Option<Option<JsonPose>>,
}

/// Marker → camera: `t` the centre in metres (x right, y down, z forward), `R` row-major.
#[derive(serde::Serialize)]
struct JsonPose {
    t: [f64; 3],
    #[serde(rename = "R")]
    r: [f64; 9],
    distance: f64,
    reproj_px: f64,
    ambiguity: f64,
}

fn json_pose(p: &MarkerPose) -> JsonPose {
    let r = p.rotation().transpose().to_cols_array(); // rows of R
    let round = |v: f64| (v * 1e6).round() / 1e6 + 0.0; // + 0.0: no "-0.0"
    JsonPose {
        t: p.translation().to_array().map(round),
        r: r.map(round),
        distance: round(p.distance()),
        reproj_px: round(p.best.reproj_px),
        ambiguity: round(p.ambiguity),
    }
}

/// Present with `--patterns`; all null for a marker that is none of the patterns.
#[derive(serde::Serialize)]
struct JsonRecognition {
    pattern: Option<String>,
    rotation: Option<u32>,
    distance: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    rejected: Option<String>,
}

/// A detection and, with `--patterns`, what it was recognised as (the detection then in the
/// printed orientation).
pub struct Seen {
    pub detection: Detection,
    pub recognition: Option<Recognition>,
    /// With --marker-size: the pose (an error when the corners give none).
    pub pose: Option<Result<MarkerPose, pose::PoseError>>,
}

fn seen(d: Detection, recognizer: Option<&Recognizer>, scratch: &mut Scratch) -> Seen {
    match recognizer {
        Some(r) => {
            let s = perceive::recognize(r, d, scratch);
            Seen {
                detection: s.detection,
                recognition: Some(s.recognition),
                pose: None,
            }
        }
        None => Seen {
            detection: d,
            recognition: None,
            pose: None,
        },
    }
}

fn json_recognition(r: &Recognition) -> JsonRecognition {
    match r {
        Recognition::Known {
            name,
            rotation,
            distance,
            ..
        } => JsonRecognition {
            pattern: Some(name.to_string()),
            rotation: Some(*rotation as u32 * 90),
            distance: Some(*distance),
            rejected: None,
        },
        Recognition::Unknown { reason } => JsonRecognition {
            pattern: None,
            rotation: None,
            distance: None,
            rejected: Some(reason.to_string()),
        },
    }
}

#[derive(serde::Serialize)]
struct JsonFrame<'a> {
    source: &'a str,
    frame: u64,
    width: u32,
    height: u32,
    detections: Vec<JsonDetection>,
    detect_ms: f64,
    /// Only for frames decoded from H.264.
    #[serde(skip_serializing_if = "Option::is_none")]
    decode_ms: Option<f64>,
}

fn json_detection(s: &Seen) -> JsonDetection {
    let d = &s.detection;
    JsonDetection {
        recognition: s.recognition.as_ref().map(json_recognition),
        pose: s.pose.as_ref().map(|p| p.as_ref().ok().map(json_pose)),
        corners: d.corners.map(|c| [c.x, c.y]),
        bits: d.bits.to_bit_string(),
        rows: d.rows,
        cols: d.cols,
        margin: d.margin,
    }
}

/// Milliseconds to the microsecond.
fn round_ms(ms: f64) -> f64 {
    (ms * 1000.0).round() / 1000.0
}

/// One JSON line for a frame (the stable wire format of `hopdrone detect --json`).
pub fn frame_json(
    source: &str,
    frame: u64,
    img: &GrayImage,
    dets: &[Seen],
    detect_ms: f64,
    decode_ms: Option<f64>,
) -> String {
    let f = JsonFrame {
        source,
        frame,
        width: img.width(),
        height: img.height(),
        detections: dets.iter().map(json_detection).collect(),
        detect_ms: round_ms(detect_ms),
        decode_ms: decode_ms.map(round_ms),
    };
    serde_json::to_string(&f).expect("plain data serialises")
}

fn write_debug(
    dir: &Path,
    path: &Path,
    frame: u64,
    det: &Detector,
    img: &GrayImage,
) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir)
        .with_context(|| format!("cannot create debug folder '{}'", dir.display()))?;
    let (dets, _, trace) = det.detect_traced(img);
    let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("frame");
    for (name, pic) in debug::stage_images(img, &trace, &dets) {
        let out = dir.join(format!("{stem}-{frame:04}-{name}.png"));
        pic.save(&out)
            .with_context(|| format!("cannot write '{}'", out.display()))?;
    }
    Ok(())
}

/// The hint for a frame that gave no marker of `grid` while squares in it read under `h.grid`.
fn grid_hint_text(source: &str, frame: u64, grid: GridSize, h: GridHint, patterns: bool) -> String {
    let squares = if h.squares == 1 {
        "1 marker-shaped square reads".to_string()
    } else {
        format!("{} marker-shaped squares read", h.squares)
    };
    let what = if patterns {
        format!(
            "the patterns are {grid}: recognise them against patterns of {g} (hopdrone patterns generate --grid {g})",
            g = h.grid
        )
    } else {
        format!("try --grid {}", h.grid)
    };
    format!(
        "hint: {source} [frame {frame}]: no {grid} marker, but {squares} as a {} marker: {what}",
        h.grid
    )
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    match run_inner(args) {
        // The reader went away (`hopdrone detect … | head`): stop quietly, like other filters.
        Err(e)
            if e.downcast_ref::<std::io::Error>().map(|e| e.kind())
                == Some(std::io::ErrorKind::BrokenPipe) =>
        {
            Ok(ExitCode::SUCCESS)
        }
        r => r,
    }
}

/// The patterns to recognise: a file, or `builtin`, the built-in set under the default
/// mission's names, so that `detect` says `takeoff` where `fly` and `demo` do.
fn load_patterns(path: &Path) -> anyhow::Result<PatternSet> {
    if path == Path::new("builtin") && !path.exists() {
        return Ok(Mission::builtin().patterns);
    }
    Ok(PatternSet::load(path)?)
}

/// The first error of each input, and how many more it had: one line per bad input, and the
/// count of inputs (not errors) that failed.
#[derive(Default)]
struct Failures {
    inputs: usize,
    /// Errors of the current input after its first (undecodable pictures of a stream).
    more: usize,
    current_failed: bool,
}

impl Failures {
    fn start_input(&mut self) {
        self.current_failed = false;
        self.more = 0;
    }

    fn report(&mut self, path: &Path, e: anyhow::Error) {
        if self.current_failed {
            self.more += 1;
            return;
        }
        eprintln!("error: {}: {e:#}", path.display());
        self.current_failed = true;
        self.inputs += 1;
    }

    fn end_input(&mut self, path: &Path) {
        if self.more > 0 {
            eprintln!(
                "note: {}: {} more error{} after the first (pictures skipped)",
                path.display(),
                self.more,
                if self.more == 1 { "" } else { "s" }
            );
        }
    }
}

/// Frames of one input with no marker that are searched for markers of another grid before
/// giving up on a hint (each search costs a traced detection and reads every rejected square
/// under every grid).
const HINT_TRIES_PER_INPUT: usize = 3;

fn run_inner(args: Args) -> anyhow::Result<ExitCode> {
    let set = match (&args.patterns, &args.mission) {
        (Some(p), _) => Some(load_patterns(p)?),
        (None, Some(m)) => Some(super::mission::load(Some(m))?.patterns),
        (None, None) => None,
    };
    let recognizer = match set {
        Some(s) => Some(Recognizer::new(s, RecognizerConfig::default())?),
        None => None,
    };
    let mut cfg = match &args.config {
        Some(p) => super::detector::load(p)?,
        None => DetectorConfig::default(),
    };
    if let Some(g) = recognizer.as_ref().map(|r| r.set().size).or(args.grid) {
        cfg.grid = g;
    }
    if let Some(d) = args.decimate {
        cfg.decimate = d;
        cfg.validate()?;
    }
    if args.show_config {
        print!("{}", cfg.to_toml());
        return Ok(ExitCode::SUCCESS);
    }
    let grid = cfg.grid;
    let camera = match (&args.marker_size, &args.camera) {
        (None, _) => None,
        (Some(_), Some(c)) => Some(Camera::from_arg(c)?),
        (Some(_), None) => Some(Camera::tello_calibrated()),
    };
    let det = Detector::new(cfg);
    let mut scratch = Scratch::default();
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let mut failures = Failures::default();
    for item in expand_paths(&args.paths) {
        failures.start_input();
        let path = match item {
            Ok(p) => p,
            Err((p, e)) => {
                failures.report(&p, e);
                continue;
            }
        };
        let frames = match open_frames(&path) {
            Ok(f) => f,
            Err(e) => {
                failures.report(&path, e);
                continue;
            }
        };
        let source = path.display().to_string();
        let mut pictures = 0usize;
        let mut hint_tries = 0usize;
        for frame in frames {
            let InputFrame {
                index,
                image: img,
                decode_ms,
            } = match frame {
                Ok(f) => f,
                Err(e) => {
                    failures.report(&path, e);
                    continue;
                }
            };
            pictures += 1;
            let t = Instant::now();
            let found = det.detect(&img);
            let ms = t.elapsed().as_secs_f64() * 1e3;
            let mut dets: Vec<Seen> = found
                .into_iter()
                .map(|d| seen(d, recognizer.as_ref(), &mut scratch))
                .collect();
            if let (Some(cam), Some(size)) = (&camera, args.marker_size) {
                let cam = match cam.for_image(img.width(), img.height()) {
                    Ok(c) => c,
                    Err(e) => {
                        failures.report(&path, e.into());
                        continue;
                    }
                };
                for s in &mut dets {
                    s.pose = Some(pose::estimate_detection(&s.detection, size, grid, &cam));
                }
            }
            if args.json {
                writeln!(
                    out,
                    "{}",
                    frame_json(&source, index, &img, &dets, ms, decode_ms)
                )?;
            } else {
                writeln!(
                    out,
                    "{source} [frame {index}] {}x{}: {} marker{} in {ms:.2} ms{}",
                    img.width(),
                    img.height(),
                    dets.len(),
                    if dets.len() == 1 { "" } else { "s" },
                    decode_ms.map_or(String::new(), |d| format!(" (decoded in {d:.2} ms)"))
                )?;
                for (i, s) in dets.iter().enumerate() {
                    let d = &s.detection;
                    let c: Vec<String> = d
                        .corners
                        .iter()
                        .map(|p| format!("({:.1}, {:.1})", p.x, p.y))
                        .collect();
                    writeln!(
                        out,
                        "  #{i} {}x{} margin {:.2} corners {} bits {}",
                        d.rows,
                        d.cols,
                        d.margin,
                        c.join(" "),
                        d.bits.to_bit_string()
                    )?;
                    match &s.recognition {
                        Some(Recognition::Known {
                            name,
                            rotation,
                            distance,
                            ..
                        }) => writeln!(
                            out,
                            "     pattern '{name}', rotation {}°, {distance} bits off",
                            *rotation as u32 * 90
                        )?,
                        Some(Recognition::Unknown { reason }) => {
                            writeln!(out, "     no pattern: {reason}")?
                        }
                        None => {}
                    }
                    match &s.pose {
                        Some(Ok(p)) => writeln!(
                            out,
                            "     {:.3} m away, bearing {:+.1}°, elevation {:+.1}°, turned {:+.1}°, reprojection {:.2} px, ambiguity {:.2}",
                            p.distance(),
                            p.bearing_deg(),
                            p.elevation_deg(),
                            p.yaw_deg(),
                            p.best.reproj_px,
                            p.ambiguity
                        )?,
                        Some(Err(e)) => writeln!(out, "     no pose: {e}")?,
                        None => {}
                    }
                }
            }
            if dets.is_empty() && hint_tries < HINT_TRIES_PER_INPUT {
                hint_tries += 1;
                if let Some(h) = hint::suggest_grid(&det, &img) {
                    hint_tries = HINT_TRIES_PER_INPUT;
                    eprintln!(
                        "{}",
                        grid_hint_text(&source, index, grid, h, recognizer.is_some())
                    );
                }
            }
            if let Some(dir) = &args.debug_dir {
                if let Err(e) = write_debug(dir, &path, index, &det, &img) {
                    failures.report(&path, e);
                }
            }
        }
        // A stream whose pictures all failed has said why already.
        if pictures == 0 && ext_in(&path, &VIDEO_EXTS) && !failures.current_failed {
            failures.report(
                &path,
                anyhow::anyhow!(
                    "no picture in it could be decoded: is it a Baseline or Main profile H.264 Annex-B stream (not MP4, not cut before its first SPS/PPS and key frame)?"
                ),
            );
        }
        failures.end_input(&path);
    }
    out.flush()?;
    let failed = failures.inputs;
    if failed > 0 {
        eprintln!(
            "{failed} input{} failed",
            if failed == 1 { "" } else { "s" }
        );
        Ok(ExitCode::from(super::EXIT_FAILURE))
    } else {
        Ok(ExitCode::SUCCESS)
    }
}

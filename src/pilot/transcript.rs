//! The flight's transcript, written off the flight loop: lines for a terminal, a pipe or a file,
//! and annotated frames for a recording, each by a thread of its own behind a bounded queue.
//!
//! The flight loop must never wait for output. A terminal paused with Ctrl-S, an SSH session
//! that stalls, or a pipe whose reader stopped reading would block a write, and with it every
//! safety check, while the keep-alive holds the drone up. A closed pipe or terminal makes a
//! write fail. So a line is only queued on the loop ([`LineSink::line`] never blocks): when the
//! queue is full the line is dropped and counted, and a write error ends that output (counted
//! too), never the flight.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::{sync_channel, Receiver, SyncSender, TrySendError};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use image::{GrayImage, Rgb, RgbImage};

use super::flight::{Event, Observer};
use super::perceive::FrameOutcome;
use crate::hopfield::Recognition;
use crate::video::source::Frame;

/// Lines queued for a sink's writer thread by default: minutes of a busy transcript.
pub const LINE_QUEUE: usize = 4096;

/// A line writer that never blocks its caller: lines go through a bounded queue to a thread
/// that writes them (see the module docs). Cheap to clone; clones share the queue.
#[derive(Clone)]
pub struct LineSink {
    tx: SyncSender<String>,
    shared: Arc<SinkShared>,
}

#[derive(Default)]
struct SinkShared {
    /// Lines accepted into the queue, and those the writer has finished with (written, or
    /// discarded once the output failed).
    queued: AtomicU64,
    done: AtomicU64,
    /// Lines dropped because the queue was full or the output had failed.
    dropped: AtomicU64,
    dead: AtomicBool,
    error: Mutex<Option<String>>,
}

impl LineSink {
    /// Starts a writer thread named `name` that writes each line, and its `\n`, to `out`. Up to
    /// `capacity` lines wait in the queue.
    pub fn spawn(name: &str, out: impl Write + Send + 'static, capacity: usize) -> LineSink {
        let (tx, rx) = sync_channel(capacity.max(1));
        let shared = Arc::new(SinkShared::default());
        let s = shared.clone();
        let spawned = std::thread::Builder::new()
            .name(name.into())
            .spawn(move || write_lines(rx, out, &s));
        if let Err(e) = spawned {
            // No thread: every line is dropped, and the caller can see why.
            shared.dead.store(true, Ordering::SeqCst);
            *shared.error.lock().unwrap_or_else(|p| p.into_inner()) =
                Some(format!("cannot start the writer thread: {e}"));
        }
        LineSink { tx, shared }
    }

    /// Queues `text` as one line (a `\n` is added). Never blocks: when the queue is full or the
    /// output has failed, the line is dropped and counted.
    pub fn line(&self, text: impl Into<String>) {
        let mut text = text.into();
        text.push('\n');
        self.raw(text);
    }

    /// Queues `text` as it is (a log record already ends in its newline).
    pub fn raw(&self, text: String) {
        if self.shared.dead.load(Ordering::Relaxed) {
            self.shared.dropped.fetch_add(1, Ordering::Relaxed);
            return;
        }
        self.shared.queued.fetch_add(1, Ordering::SeqCst);
        match self.tx.try_send(text) {
            Ok(()) => {}
            Err(TrySendError::Full(_)) | Err(TrySendError::Disconnected(_)) => {
                self.shared.queued.fetch_sub(1, Ordering::SeqCst);
                self.shared.dropped.fetch_add(1, Ordering::Relaxed);
            }
        }
    }

    /// Lines dropped so far (queue full, or the output failed).
    pub fn dropped(&self) -> u64 {
        self.shared.dropped.load(Ordering::Relaxed)
    }

    /// The write error that ended this output, if one did.
    pub fn error(&self) -> Option<String> {
        self.shared
            .error
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .clone()
    }

    /// Waits until every queued line is written (or the output has failed), at most `within`.
    /// Returns whether it got there: a blocked output (a paused terminal) does not hold the
    /// caller longer than `within`.
    pub fn flush(&self, within: Duration) -> bool {
        let deadline = Instant::now() + within;
        loop {
            let s = &self.shared;
            if s.dead.load(Ordering::SeqCst)
                || s.done.load(Ordering::SeqCst) >= s.queued.load(Ordering::SeqCst)
            {
                return true;
            }
            if Instant::now() >= deadline {
                return false;
            }
            std::thread::sleep(Duration::from_millis(2));
        }
    }
}

fn write_lines(rx: Receiver<String>, mut out: impl Write, s: &SinkShared) {
    for line in rx {
        if !s.dead.load(Ordering::Relaxed) {
            if let Err(e) = out.write_all(line.as_bytes()).and_then(|()| out.flush()) {
                // EPIPE, EIO (a closed terminal), …: this output is over, the flight is not.
                *s.error.lock().unwrap_or_else(|p| p.into_inner()) = Some(e.to_string());
                s.dead.store(true, Ordering::SeqCst);
                s.dropped.fetch_add(1, Ordering::Relaxed);
            }
        } else {
            s.dropped.fetch_add(1, Ordering::Relaxed);
        }
        s.done.fetch_add(1, Ordering::SeqCst);
    }
}

/// The text of one event for a transcript, or `None` for the sightings that repeat every frame
/// (only a pattern's first vote is worth a line).
pub fn describe(e: &Event) -> Option<String> {
    Some(match e {
        Event::Recognized {
            frame,
            name,
            rotation,
            distance,
            votes,
        } => {
            if *votes > 1 {
                return None;
            }
            format!(
                "frame {frame:>5}  saw '{name}' (rotation {}°, {distance} bits off, {votes} votes)",
                *rotation as u32 * 90
            )
        }
        Event::Rejected { frame, reason } => format!("frame {frame:>5}  marker rejected: {reason}"),
        Event::Fired {
            frame,
            name,
            commands,
        } => format!("frame {frame:>5}  FIRE '{name}': {}", commands.join(", ")),
        Event::Held { frame, name, why } => format!("frame {frame:>5}  hold '{name}': {why}"),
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
        Event::Notice { text } => format!("note: {text}"),
        Event::Landing { why } => format!("LANDING: {why}"),
        Event::Finished { outcome } => format!("finished: {outcome}"),
    })
}

/// A flight's transcript: each event's line to an output (a terminal), and with a recording
/// folder also to `transcript.txt` there, with annotated frames beside it. Nothing is written
/// on the flight loop.
pub struct Transcript {
    out: LineSink,
    log: Option<LineSink>,
    frames: Option<Recorder>,
    /// This frame's recognised patterns and their votes (the events come before the frame),
    /// for the recorded frame's labels.
    votes: Vec<(u64, String, usize)>,
}

impl Transcript {
    /// A transcript whose lines go to `out`.
    pub fn new(out: LineSink) -> Transcript {
        Transcript {
            out,
            log: None,
            frames: None,
            votes: Vec::new(),
        }
    }

    /// Also records into `dir` (created if needed): `transcript.txt` and at most
    /// [`MAX_RECORDED`] annotated frames (`frame-NNNNNN.png`), every frame with a marker and
    /// one in [`RECORD_EVERY`] of the others. Says so in the transcript, and again when the cap
    /// is reached.
    pub fn recording(mut self, dir: &Path) -> std::io::Result<Transcript> {
        std::fs::create_dir_all(dir)?;
        let file = std::fs::File::create(dir.join("transcript.txt"))?;
        let log = LineSink::spawn("transcript-file", file, LINE_QUEUE);
        self.frames = Some(Recorder::start(dir, vec![self.out.clone(), log.clone()])?);
        self.log = Some(log);
        self.line(format!(
            "recording into {}: transcript.txt, and annotated frames (frame-NNNNNN.png): every frame with a marker and one in {RECORD_EVERY} of the others, the first {MAX_RECORDED} such frames at most",
            dir.display()
        ));
        Ok(self)
    }

    /// Writes a line that is no event (a summary), to the output and the recording.
    pub fn line(&self, text: impl Into<String>) {
        let text = text.into();
        if let Some(log) = &self.log {
            log.line(text.clone());
        }
        self.out.line(text);
    }

    /// Frames written to the recording, and frames left out because its writer was busy.
    pub fn recorded(&self) -> (u64, u64) {
        self.frames
            .as_ref()
            .map_or((0, 0), |r| (r.shared.saved(), r.shared.busy()))
    }

    /// Waits (at most `within`) until what was queued is written: the recording's folder
    /// then holds every line and frame that was not dropped.
    pub fn flush(&self, within: Duration) {
        let deadline = Instant::now() + within;
        if let Some(r) = &self.frames {
            r.flush(deadline);
        }
        if let Some(log) = &self.log {
            log.flush(deadline.saturating_duration_since(Instant::now()));
        }
        self.out
            .flush(deadline.saturating_duration_since(Instant::now()));
    }
}

impl Observer for Transcript {
    fn event(&mut self, e: &Event) {
        if let (
            Some(_),
            Event::Recognized {
                frame, name, votes, ..
            },
        ) = (&self.frames, e)
        {
            self.votes.retain(|v| v.0 == *frame);
            self.votes.push((*frame, name.clone(), *votes));
        }
        match describe(e) {
            Some(line) => self.line(line),
            None => tracing::debug!("{e:?}"),
        }
    }

    fn frame(&mut self, frame: &Frame, outcome: &FrameOutcome) {
        if let Some(r) = &self.frames {
            self.votes.retain(|v| v.0 == frame.index);
            r.offer(frame, outcome, &self.votes);
        }
    }
}

/// Frames written into one recording at most, so that a long flight does not fill the disk.
pub const MAX_RECORDED: u64 = 600;

/// Of the frames without a marker, one in this many is recorded (half a second at 30 fps):
/// enough to see what the camera saw, a fifteenth of the disk.
pub const RECORD_EVERY: u64 = 15;

/// Frames waiting for the recording's writer; more are left out (and counted) rather than
/// queued, since each is a full picture.
const FRAME_QUEUE: usize = 4;

/// One frame to save: the picture and what to draw on it.
struct ToSave {
    path: PathBuf,
    image: GrayImage,
    marks: Vec<Mark>,
}

/// A marker's outline on a recorded frame, and its label: the pattern's name and votes, or
/// "unknown".
struct Mark {
    corners: [glam::Vec2; 4],
    known: bool,
    label: String,
}

struct Recorder {
    /// Dropping it lets the writer finish what is queued and end; nobody waits for that but
    /// [`Transcript::flush`], with a limit.
    tx: Option<SyncSender<ToSave>>,
    dir: PathBuf,
    shared: Arc<RecorderShared>,
}

#[derive(Default)]
struct RecorderShared {
    offered: AtomicU64,
    saved: AtomicU64,
    busy: AtomicU64,
    failed: AtomicBool,
    /// Frames taken from the queue (saved or failed).
    handled: AtomicU64,
    queued: AtomicU64,
}

impl RecorderShared {
    fn saved(&self) -> u64 {
        self.saved.load(Ordering::Relaxed)
    }
    fn busy(&self) -> u64 {
        self.busy.load(Ordering::Relaxed)
    }
}

impl Recorder {
    fn start(dir: &Path, notes: Vec<LineSink>) -> std::io::Result<Recorder> {
        let (tx, rx) = sync_channel::<ToSave>(FRAME_QUEUE);
        let shared = Arc::new(RecorderShared::default());
        let s = shared.clone();
        std::thread::Builder::new()
            .name("record-frames".into())
            .spawn(move || {
                for job in rx {
                    if !s.failed.load(Ordering::Relaxed) {
                        match annotate(&job.image, &job.marks).save(&job.path) {
                            Ok(()) => {
                                let n = s.saved.fetch_add(1, Ordering::Relaxed) + 1;
                                if n == MAX_RECORDED {
                                    for out in &notes {
                                        out.line(format!("recording: {MAX_RECORDED} frames saved, the most one recording keeps: no more frames are saved; the transcript goes on"));
                                    }
                                }
                            }
                            Err(e) => {
                                s.failed.store(true, Ordering::Relaxed);
                                for out in &notes {
                                    out.line(format!(
                                        "recording stopped: cannot write {}: {e}",
                                        job.path.display()
                                    ));
                                }
                            }
                        }
                    }
                    s.handled.fetch_add(1, Ordering::SeqCst);
                }
            })?;
        Ok(Recorder {
            tx: Some(tx),
            dir: dir.to_path_buf(),
            shared,
        })
    }

    /// Queues the frame if it is worth keeping and the writer keeps up; never blocks.
    fn offer(&self, frame: &Frame, outcome: &FrameOutcome, votes: &[(u64, String, usize)]) {
        let s = &self.shared;
        let interesting = !outcome.sightings.is_empty() || frame.index.is_multiple_of(RECORD_EVERY);
        if !interesting
            || s.failed.load(Ordering::Relaxed)
            || s.offered.load(Ordering::Relaxed) >= MAX_RECORDED
        {
            return;
        }
        let Some(tx) = &self.tx else { return };
        let job = ToSave {
            path: self.dir.join(format!("frame-{:06}.png", frame.index)),
            image: frame.image.clone(),
            marks: outcome
                .sightings
                .iter()
                .map(|m| match &m.recognition {
                    Recognition::Known { name, .. } => {
                        let n = votes.iter().find(|v| v.1 == **name).map_or(0, |v| v.2);
                        Mark {
                            corners: m.detection.corners,
                            known: true,
                            label: format!("{name} {n} vote{}", if n == 1 { "" } else { "s" }),
                        }
                    }
                    Recognition::Unknown { .. } => Mark {
                        corners: m.detection.corners,
                        known: false,
                        label: "unknown".into(),
                    },
                })
                .collect(),
        };
        s.queued.fetch_add(1, Ordering::SeqCst);
        match tx.try_send(job) {
            Ok(()) => {
                s.offered.fetch_add(1, Ordering::Relaxed);
            }
            Err(_) => {
                s.queued.fetch_sub(1, Ordering::SeqCst);
                s.busy.fetch_add(1, Ordering::Relaxed);
            }
        }
    }

    fn flush(&self, deadline: Instant) {
        let s = &self.shared;
        while s.handled.load(Ordering::SeqCst) < s.queued.load(Ordering::SeqCst)
            && Instant::now() < deadline
        {
            std::thread::sleep(Duration::from_millis(5));
        }
    }
}

/// Half the outline's thickness in pixels (a 5 px line: seen on a 960×720 frame at a glance).
const OUTLINE_HALF_PX: i32 = 2;

/// The frame in colour with each marker outlined thickly, green when recognised (a dot on the
/// printed top-left) and red when rejected, and labelled above its top corner with the
/// pattern's name and votes, or "unknown".
fn annotate(gray: &GrayImage, marks: &[Mark]) -> RgbImage {
    let mut img = RgbImage::from_fn(gray.width(), gray.height(), |x, y| {
        let v = gray.get_pixel(x, y).0[0];
        Rgb([v, v, v])
    });
    for m in marks {
        let colour = if m.known {
            Rgb([0, 220, 0])
        } else {
            Rgb([230, 0, 0])
        };
        let c = m.corners;
        for i in 0..4 {
            let (a, b) = (c[i], c[(i + 1) % 4]);
            for dy in -OUTLINE_HALF_PX..=OUTLINE_HALF_PX {
                for dx in -OUTLINE_HALF_PX..=OUTLINE_HALF_PX {
                    let (ox, oy) = (dx as f32, dy as f32);
                    imageproc::drawing::draw_line_segment_mut(
                        &mut img,
                        (a.x + ox, a.y + oy),
                        (b.x + ox, b.y + oy),
                        colour,
                    );
                }
            }
        }
        label(&mut img, &c, &m.label, colour);
        if m.known {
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

/// Writes `text` in `colour` on a black box just above the marker's topmost corner (below it
/// when the marker touches the top of the frame), in the 8×8 font at 2 px a font pixel.
fn label(img: &mut RgbImage, corners: &[glam::Vec2; 4], text: &str, colour: Rgb<u8>) {
    const SCALE: u32 = 2;
    let (w, h) = (text.chars().count() as u32 * 8 * SCALE + 4, 8 * SCALE + 4);
    // The sheets' bitmap font, black on white: black is ink.
    let mut ink = GrayImage::from_pixel(w, h, image::Luma([255]));
    crate::render::sheet::draw_text(&mut ink, 2, 2, SCALE, text);
    let left = corners.iter().map(|p| p.x).fold(f32::INFINITY, f32::min);
    let top = corners.iter().map(|p| p.y).fold(f32::INFINITY, f32::min);
    let bottom = corners
        .iter()
        .map(|p| p.y)
        .fold(f32::NEG_INFINITY, f32::max);
    let gap = (OUTLINE_HALF_PX + 3) as f32;
    let y0 = if top - gap - h as f32 >= 0.0 {
        top - gap - h as f32
    } else {
        bottom + gap
    };
    let x0 = left.clamp(0.0, img.width().saturating_sub(w) as f32) as i64;
    let y0 = y0.clamp(0.0, img.height().saturating_sub(h) as f32) as i64;
    for (x, y, p) in ink.enumerate_pixels() {
        let (px, py) = (x0 + x as i64, y0 + y as i64);
        if px < 0 || py < 0 || px >= img.width() as i64 || py >= img.height() as i64 {
            continue;
        }
        let out = if p.0[0] == 0 { colour } else { Rgb([0, 0, 0]) };
        img.put_pixel(px as u32, py as u32, out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A writer that blocks until released, then counts what it got.
    struct Gate {
        open: Arc<AtomicBool>,
        got: Arc<Mutex<Vec<u8>>>,
    }

    impl Write for Gate {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            while !self.open.load(Ordering::SeqCst) {
                std::thread::sleep(Duration::from_millis(1));
            }
            self.got.lock().unwrap().extend_from_slice(buf);
            Ok(buf.len())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    struct Broken;
    impl Write for Broken {
        fn write(&mut self, _: &[u8]) -> std::io::Result<usize> {
            Err(std::io::Error::from(std::io::ErrorKind::BrokenPipe))
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    #[test]
    fn a_blocked_output_drops_lines_and_never_blocks_the_caller() {
        let open = Arc::new(AtomicBool::new(false));
        let got = Arc::new(Mutex::new(Vec::new()));
        let sink = LineSink::spawn(
            "test-gate",
            Gate {
                open: open.clone(),
                got: got.clone(),
            },
            8,
        );
        let t0 = Instant::now();
        for i in 0..1000 {
            sink.line(format!("line {i}"));
        }
        assert!(t0.elapsed() < Duration::from_secs(1), "{:?}", t0.elapsed());
        // One line is held by the blocked write, eight wait: the rest were dropped.
        let dropped = sink.dropped();
        assert!((990..=992).contains(&dropped), "{dropped}");
        assert!(!sink.flush(Duration::from_millis(50)), "still blocked");
        open.store(true, Ordering::SeqCst);
        assert!(sink.flush(Duration::from_secs(5)));
        let text = String::from_utf8(got.lock().unwrap().clone()).unwrap();
        assert_eq!(text.lines().count() as u64, 1000 - dropped);
        assert!(text.starts_with("line 0\n"));
    }

    #[test]
    fn a_write_error_ends_the_output_not_the_caller() {
        let sink = LineSink::spawn("test-broken", Broken, 8);
        sink.line("first");
        assert!(sink.flush(Duration::from_secs(5)));
        assert!(
            sink.error().is_some_and(|e| e.contains("pipe")),
            "{:?}",
            sink.error()
        );
        for _ in 0..100 {
            sink.line("more");
        }
        assert_eq!(sink.dropped(), 101);
        assert!(sink.flush(Duration::from_millis(10)));
    }

    #[test]
    fn every_event_has_a_line_but_repeated_sightings() {
        let events = [
            Event::Recognized {
                frame: 1,
                name: "p".into(),
                rotation: 1,
                distance: 0,
                votes: 1,
            },
            Event::Landing { why: "x".into() },
            Event::Notice { text: "y".into() },
            Event::Finished {
                outcome: "z".into(),
            },
        ];
        let lines: Vec<String> = events.iter().filter_map(describe).collect();
        assert_eq!(lines.len(), 4);
        assert!(lines[0].contains("rotation 90°"));
        assert_eq!(lines[2], "note: y");
        let again = Event::Recognized {
            frame: 2,
            name: "p".into(),
            rotation: 1,
            distance: 0,
            votes: 2,
        };
        assert_eq!(describe(&again), None);
    }

    #[test]
    fn a_recording_says_what_it_keeps_and_labels_each_marker() {
        use crate::detect::Detection;
        use crate::grid::{BitGrid, GridSize};
        use crate::pilot::perceive::Sighting;
        let dir = std::env::temp_dir().join(format!("hopdrone-record-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let out = LineSink::spawn("test-out", std::io::sink(), 64);
        let mut t = Transcript::new(out).recording(&dir).unwrap();
        let corners = [(40.0, 40.0), (120.0, 40.0), (120.0, 120.0), (40.0, 120.0)]
            .map(|(x, y)| glam::Vec2::new(x, y));
        let det = Detection::new(corners, BitGrid::filled(GridSize::DEFAULT, true), 1.0, 1.0);
        let known = Sighting {
            detection: det.clone(),
            recognition: Recognition::Known {
                index: 0,
                name: "takeoff".into(),
                rotation: 0,
                distance: 0,
                iterations: 1,
            },
            pose: None,
        };
        let outcome = |s: Vec<Sighting>| FrameOutcome {
            sightings: s,
            candidate: None,
            detect: Duration::ZERO,
            recognize: Duration::ZERO,
        };
        // Frame 0: one recognised marker with 3 votes. Then frames without markers until the
        // cap: one in RECORD_EVERY is kept.
        t.event(&Event::Recognized {
            frame: 0,
            name: "takeoff".into(),
            rotation: 0,
            distance: 0,
            votes: 3,
        });
        let image = GrayImage::from_pixel(320, 240, image::Luma([128]));
        let frame = |index| Frame {
            index,
            image: image.clone(),
            arrived: Instant::now(),
        };
        t.frame(&frame(0), &outcome(vec![known]));
        t.flush(Duration::from_secs(10));
        let labelled = image::open(dir.join("frame-000000.png"))
            .unwrap()
            .into_rgb8();
        let green = |p: &Rgb<u8>| p.0 == [0, 220, 0];
        // The outline is thick: across the top edge, at least 5 green rows.
        let rows = (30..50)
            .filter(|&y| green(labelled.get_pixel(80, y)))
            .count();
        assert!(rows >= 5, "outline {rows} px thick");
        // The label, in green on black, sits above the marker, as wide as its 15 characters.
        let label_px: Vec<u32> = (0..320)
            .filter(|&x| (0..30).any(|y| green(labelled.get_pixel(x, y))))
            .collect();
        let width = label_px.last().unwrap() - label_px.first().unwrap();
        assert!(
            width > 15 * 16 - 20 && width <= 15 * 16,
            "label {width} px wide"
        );
        let mut saved = 1;
        for i in 1..(MAX_RECORDED + 10) * RECORD_EVERY {
            t.frame(&frame(i), &outcome(vec![]));
            if i % RECORD_EVERY == 0 {
                // The writer keeps up with one frame in RECORD_EVERY when given a moment.
                t.flush(Duration::from_secs(10));
                saved += 1;
            }
        }
        t.flush(Duration::from_secs(10));
        assert_eq!(t.recorded(), (MAX_RECORDED, 0), "offered {saved}");
        let files = std::fs::read_dir(&dir).unwrap().count() as u64;
        assert_eq!(files, MAX_RECORDED + 1, "frames and transcript.txt");
        assert!(dir.join(format!("frame-{:06}.png", RECORD_EVERY)).is_file());
        assert!(!dir.join("frame-000001.png").exists());
        // Both what is kept and the cap are in the transcript.
        let text = std::fs::read_to_string(dir.join("transcript.txt")).unwrap();
        let first = text.lines().next().unwrap();
        assert!(
            first.contains("every frame with a marker and one in 15")
                && first.contains("600 such frames at most"),
            "{first}"
        );
        assert!(
            text.contains("600 frames saved") && text.contains("no more frames are saved"),
            "{text}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

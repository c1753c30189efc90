//! The hub: one thread turns what the loop handed over into the view's state (what
//! `/api/state` returns) and a numbered ring of JSON events (what `/events` streams).
//!
//! Browser threads lock [`Shared::inner`] only to copy out a snapshot or the events after their
//! cursor, and write to their socket after letting go; the loop never takes this lock at all.

use std::collections::{HashMap, VecDeque};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, SyncSender, TryRecvError};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::time::{Duration, Instant};

use serde::Serialize;

use super::camera::Camera;
use super::json::{
    self, ms, Envelope, FiredJson, FrameJson, Message, ReportJson, SightingJson, TelemetryJson,
};
use super::msg::{FrameSummary, Msg};
use super::About;
use crate::pilot::Event;

/// Events kept for clients that fall behind or reconnect (about 100 s of a 30 fps flight).
const RING: usize = 4096;
/// Transcript entries kept; `/api/state` returns the newest [`SNAPSHOT_TRANSCRIPT`].
const TRANSCRIPT: usize = 2000;
const SNAPSHOT_TRANSCRIPT: usize = 300;

/// Everything the view's threads share.
pub(crate) struct Shared {
    inner: Mutex<Inner>,
    changed: Condvar,
    pub camera: Arc<Camera>,
    pub stop: AtomicBool,
    /// Storing `true` lands (the flight's cancel flag for `fly` and `demo`).
    pub land: Arc<AtomicBool>,
    /// Set when the view itself asked for the landing.
    pub land_requested: AtomicBool,
    pub tx: SyncSender<Msg>,
    /// Requests from clients that watch (the page, `/events`, the camera endpoints).
    pub viewers: AtomicU64,
    /// Messages the loop could not hand over because the hub was behind.
    pub dropped: Arc<AtomicU64>,
    pub sse_messages: AtomicU64,
    pub jpegs_sent: AtomicU64,
    pub epoch: Instant,
}

struct Inner {
    model: Model,
    ring: VecDeque<(u64, Arc<str>)>,
    seq: u64,
}

/// What `/events` gives a client after its cursor.
pub(crate) enum Batch {
    Events(Vec<(u64, Arc<str>)>),
    /// The cursor fell out of the ring: start again from `seq` after a fresh snapshot.
    Lagged {
        seq: u64,
    },
    /// Nothing new in time (or the view is stopping).
    Idle,
}

impl Shared {
    pub fn new(
        about: &About,
        camera: Arc<Camera>,
        land: Arc<AtomicBool>,
        tx: SyncSender<Msg>,
        dropped: Arc<AtomicU64>,
    ) -> Shared {
        Shared {
            inner: Mutex::new(Inner {
                model: Model::new(about),
                ring: VecDeque::with_capacity(RING),
                seq: 0,
            }),
            changed: Condvar::new(),
            camera,
            stop: AtomicBool::new(false),
            land,
            land_requested: AtomicBool::new(false),
            tx,
            viewers: AtomicU64::new(0),
            dropped,
            sse_messages: AtomicU64::new(0),
            jpegs_sent: AtomicU64::new(0),
            epoch: Instant::now(),
        }
    }

    fn lock(&self) -> MutexGuard<'_, Inner> {
        self.inner.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// The newest event number (a `/events?since=` that misses nothing after this snapshot).
    pub fn seq(&self) -> u64 {
        self.lock().seq
    }

    /// `/api/state`, serialised under the lock (a few hundred transcript lines: well under a
    /// millisecond), written to the client after it is released.
    pub fn snapshot_json(&self, transcript: Option<usize>) -> String {
        let now = Instant::now();
        let g = self.lock();
        let entries = transcript
            .unwrap_or(SNAPSHOT_TRANSCRIPT)
            .min(SNAPSHOT_TRANSCRIPT);
        let snap = g
            .model
            .snapshot(g.seq, now, self.epoch, &self.dropped, entries);
        serde_json::to_string(&snap).unwrap_or_else(|e| format!("{{\"error\":\"{e}\"}}"))
    }

    /// Events after `cursor`, waiting up to `timeout` for one.
    pub fn events_after(&self, cursor: u64, timeout: Duration, max: usize) -> Batch {
        let deadline = Instant::now() + timeout;
        let mut g = self.lock();
        loop {
            if g.seq > cursor {
                let first = g.ring.front().map(|e| e.0).unwrap_or(g.seq + 1);
                if first > cursor + 1 {
                    return Batch::Lagged { seq: g.seq };
                }
                let skip = (cursor + 1 - first) as usize;
                let v = g.ring.iter().skip(skip).take(max).cloned().collect();
                return Batch::Events(v);
            }
            let now = Instant::now();
            if now >= deadline || self.stop.load(Ordering::SeqCst) {
                return Batch::Idle;
            }
            g = self
                .changed
                .wait_timeout(g, deadline - now)
                .unwrap_or_else(|p| p.into_inner())
                .0;
        }
    }

    /// Wakes every waiting client (the view is stopping).
    pub fn wake_all(&self) {
        let _g = self.lock();
        self.changed.notify_all();
    }

    /// Applies a batch under one lock and wakes the waiting clients once.
    fn apply(&self, batch: Vec<Msg>) {
        let now = Instant::now();
        let t_ms = ms(now - self.epoch);
        let mut g = self.lock();
        let mut published = false;
        for msg in batch {
            published |= g.publish(msg, now, self.epoch, t_ms);
        }
        drop(g);
        if published {
            self.changed.notify_all();
        }
    }
}

impl Inner {
    /// Applies one message and publishes what it produced; returns whether anything was.
    fn publish(&mut self, msg: Msg, now: Instant, epoch: Instant, t_ms: f64) -> bool {
        let out = self.model.apply(msg, now, epoch);
        if out.is_empty() {
            return false;
        }
        for (message, log) in out {
            self.seq += 1;
            let env = Envelope {
                seq: self.seq,
                t_ms,
                log,
                message,
            };
            let text: Arc<str> = match serde_json::to_string(&env) {
                Ok(s) => s.into(),
                Err(e) => {
                    tracing::warn!("view: cannot serialise an event: {e}");
                    continue;
                }
            };
            if self.ring.len() == RING {
                self.ring.pop_front();
            }
            let seq = self.seq;
            self.ring.push_back((seq, text));
            if log {
                let t = &mut self.model.transcript;
                if t.len() == TRANSCRIPT {
                    t.pop_front();
                }
                t.push_back(env);
            }
        }
        true
    }
}

/// How often the hub collects what the loop handed over. It polls rather than waits, so a
/// `try_send` on the loop's side never has a sleeping thread to wake: no system call, and no
/// chance for the scheduler to switch away from the loop there.
const POLL: Duration = Duration::from_millis(10);

/// The hub thread: applies messages until every sender is gone or the view stops.
pub(crate) fn run(shared: &Shared, rx: Receiver<Msg>) {
    let mut batch = Vec::new();
    while !shared.stop.load(Ordering::SeqCst) {
        loop {
            match rx.try_recv() {
                Ok(m) => batch.push(m),
                Err(TryRecvError::Empty) => break,
                Err(TryRecvError::Disconnected) => {
                    shared.apply(std::mem::take(&mut batch));
                    return;
                }
            }
        }
        if !batch.is_empty() {
            shared.apply(std::mem::take(&mut batch));
        }
        std::thread::sleep(POLL);
    }
}

#[derive(Debug, Clone, Serialize)]
struct PatternJson {
    name: String,
    commands: Vec<String>,
    fired: Vec<FiredJson>,
    /// Why its last completed vote could not fly, until it fires.
    held: Option<String>,
}

#[derive(Debug, Clone, Serialize)]
struct MissionJson {
    name: String,
    need: usize,
    window: usize,
    patterns: Vec<PatternJson>,
}

#[derive(Debug, Clone, Serialize)]
struct StepJson {
    command: String,
    /// "pending", "sent", "ok" or "failed".
    state: &'static str,
    reply: Option<String>,
    took_ms: Option<f64>,
}

/// The sequence a fired pattern started.
#[derive(Debug, Clone, Serialize)]
struct RunningJson {
    name: String,
    frame: u64,
    steps: Vec<StepJson>,
    done: bool,
}

#[derive(Debug, Clone, Default, Serialize)]
struct LandJson {
    requested_t_ms: Option<f64>,
    requested_by: Option<String>,
    /// The safety path started (from the loop's `Landing` event).
    landing_t_ms: Option<f64>,
    why: Option<String>,
}

#[derive(Debug, Clone, Serialize)]
struct Limits {
    low_battery: u8,
    video_timeout_ms: f64,
    state_timeout_ms: f64,
}

#[derive(Serialize)]
struct Snapshot<'a> {
    kind: &'static str,
    title: &'a str,
    land_means: &'a str,
    limits: &'a Limits,
    seq: u64,
    t_ms: f64,
    mission: Option<&'a MissionJson>,
    frames: u64,
    frame: Option<&'a FrameJson>,
    frame_age_ms: Option<f64>,
    telemetry: Option<&'a TelemetryJson>,
    telemetry_age_ms: Option<f64>,
    fired: &'a [FiredJson],
    running: Option<&'a RunningJson>,
    land: &'a LandJson,
    finished: bool,
    outcome: Option<&'a str>,
    report: Option<&'a ReportJson>,
    /// Messages the loop dropped because the view was behind (0 in a healthy run).
    dropped: u64,
    transcript: Vec<&'a Envelope>,
}

/// The view's state, built from messages in the order the loop sent them.
struct Model {
    kind: &'static str,
    title: String,
    land_means: String,
    limits: Limits,
    mission: Option<MissionJson>,
    vote: (usize, usize),
    frames: u64,
    frame: Option<FrameJson>,
    frame_arrived: Option<Instant>,
    telemetry: Option<TelemetryJson>,
    telemetry_arrived: Option<Instant>,
    snr: Option<i32>,
    fired: Vec<FiredJson>,
    running: Option<RunningJson>,
    land: LandJson,
    finished: bool,
    outcome: Option<String>,
    report: Option<ReportJson>,
    transcript: VecDeque<Envelope>,
    /// Votes from this frame's `Recognized` events, which come just before its summary.
    votes_frame: u64,
    votes: Vec<(String, usize)>,
    /// Last frame in which each rejection reason / hold was logged, to list runs once.
    rejected_at: HashMap<String, u64>,
    held_at: HashMap<String, u64>,
}

impl Model {
    fn new(about: &About) -> Model {
        let mission = about.mission.as_ref().map(|m| MissionJson {
            name: m.name.clone(),
            need: m.vote.need,
            window: m.vote.window,
            patterns: m
                .patterns
                .patterns
                .iter()
                .enumerate()
                .map(|(i, p)| PatternJson {
                    name: p.name.clone(),
                    commands: m.commands(i).iter().map(|c| c.to_string()).collect(),
                    fired: Vec::new(),
                    held: None,
                })
                .collect(),
        });
        Model {
            kind: if about.mission.is_some() {
                "flight"
            } else {
                "simulator"
            },
            title: about.title.clone(),
            land_means: about.land_means.clone(),
            limits: Limits {
                low_battery: about.low_battery,
                video_timeout_ms: ms(about.video_timeout),
                state_timeout_ms: ms(about.state_timeout),
            },
            vote: about
                .mission
                .as_ref()
                .map(|m| (m.vote.need, m.vote.window))
                .unwrap_or((0, 0)),
            mission,
            frames: 0,
            frame: None,
            frame_arrived: None,
            telemetry: None,
            telemetry_arrived: None,
            snr: None,
            fired: Vec::new(),
            running: None,
            land: LandJson::default(),
            finished: false,
            outcome: None,
            report: None,
            transcript: VecDeque::new(),
            votes_frame: u64::MAX,
            votes: Vec::new(),
            rejected_at: HashMap::new(),
            held_at: HashMap::new(),
        }
    }

    fn snapshot<'a>(
        &'a self,
        seq: u64,
        now: Instant,
        epoch: Instant,
        dropped: &AtomicU64,
        entries: usize,
    ) -> Snapshot<'a> {
        let age = |t: Option<Instant>| t.map(|t| ms(now.saturating_duration_since(t)));
        let skip = self.transcript.len().saturating_sub(entries);
        Snapshot {
            kind: self.kind,
            title: &self.title,
            land_means: &self.land_means,
            limits: &self.limits,
            seq,
            t_ms: ms(now - epoch),
            mission: self.mission.as_ref(),
            frames: self.frames,
            frame: self.frame.as_ref(),
            frame_age_ms: age(self.frame_arrived),
            telemetry: self.telemetry.as_ref(),
            telemetry_age_ms: age(self.telemetry_arrived),
            fired: &self.fired,
            running: self.running.as_ref(),
            land: &self.land,
            finished: self.finished,
            outcome: self.outcome.as_deref(),
            report: self.report.as_ref(),
            dropped: dropped.load(Ordering::Relaxed),
            transcript: self.transcript.iter().skip(skip).collect(),
        }
    }

    fn pattern_mut(&mut self, name: &str) -> Option<&mut PatternJson> {
        self.mission
            .as_mut()?
            .patterns
            .iter_mut()
            .find(|p| p.name == name)
    }

    /// Updates the state; returns the messages to publish, each with whether it is logged.
    fn apply(&mut self, msg: Msg, now: Instant, epoch: Instant) -> Vec<(Message, bool)> {
        let t_ms = ms(now - epoch);
        match msg {
            Msg::Event(e) => {
                let log = self.apply_event(&e, t_ms);
                vec![(json::from_event(&e), log)]
            }
            Msg::Frame(f) => {
                let j = self.frame_json(&f);
                self.frames = f.processed;
                self.frame_arrived = now.checked_sub(f.age);
                self.frame = Some(j.clone());
                vec![(Message::Frame(j), false)]
            }
            Msg::Telemetry(s) => {
                let mut t = TelemetryJson::from_state(&s.state, now - s.arrived.min(now));
                if t.snr.is_none() {
                    t.snr = self.snr;
                }
                self.snr = t.snr;
                self.telemetry_arrived = Some(s.arrived);
                self.telemetry = Some(t.clone());
                vec![(Message::Telemetry(t), false)]
            }
            Msg::LandRequested(by) => {
                if self.land.requested_t_ms.is_some() {
                    return Vec::new();
                }
                self.land.requested_t_ms = Some(t_ms);
                self.land.requested_by = Some(by.clone());
                vec![(Message::LandRequested { by }, true)]
            }
            Msg::Report(r) => {
                self.report = Some(r);
                Vec::new()
            }
            Msg::SimTelemetry(t) => {
                // The simulator outlives its landings: once down, LAND may be asked again.
                if t.sim.is_some_and(|s| !s.flying) && self.land.requested_t_ms.is_some() {
                    self.land = LandJson::default();
                }
                self.telemetry_arrived = Some(now);
                self.telemetry = Some(t.clone());
                vec![(Message::Telemetry(t), false)]
            }
            Msg::SimLine { t, text } => vec![(Message::Sim { sim_t: t, text }, true)],
        }
    }

    /// Mission progress from one event; returns whether the transcript lists it.
    fn apply_event(&mut self, e: &Event, t_ms: f64) -> bool {
        match e {
            Event::Recognized {
                frame, name, votes, ..
            } => {
                if *frame != self.votes_frame {
                    self.votes_frame = *frame;
                    self.votes.clear();
                }
                self.votes.push((name.clone(), *votes));
                *votes == 1
            }
            Event::Rejected { frame, reason } => {
                once_per_run(&mut self.rejected_at, reason, *frame)
            }
            Event::Fired {
                frame,
                name,
                commands,
            } => {
                let f = FiredJson {
                    frame: *frame,
                    name: name.clone(),
                    t_ms: Some(t_ms),
                };
                if let Some(p) = self.pattern_mut(name) {
                    p.fired.push(f.clone());
                    p.held = None;
                }
                self.fired.push(f);
                self.running = Some(RunningJson {
                    name: name.clone(),
                    frame: *frame,
                    steps: commands
                        .iter()
                        .map(|c| StepJson {
                            command: c.clone(),
                            state: "pending",
                            reply: None,
                            took_ms: None,
                        })
                        .collect(),
                    done: commands.is_empty(),
                });
                true
            }
            Event::Held { frame, name, why } => {
                if let Some(p) = self.pattern_mut(name) {
                    p.held = Some(why.clone());
                }
                once_per_run(&mut self.held_at, &format!("{name}\n{why}"), *frame)
            }
            Event::Approach { .. } | Event::Notice { .. } => true,
            Event::Sent { command } => {
                if let Some(s) = self.step_mut(command, "pending") {
                    s.state = "sent";
                }
                true
            }
            Event::Replied {
                command,
                reply,
                took,
            } => {
                if command == "wifi?" {
                    if let Ok(snr) = reply.trim().parse() {
                        self.snr = Some(snr);
                    }
                }
                if let Some(s) = self.step_mut(command, "sent") {
                    s.state = if json::reply_ok(reply) {
                        "ok"
                    } else {
                        "failed"
                    };
                    s.reply = Some(reply.clone());
                    s.took_ms = Some(ms(*took));
                }
                if let Some(r) = &mut self.running {
                    r.done = r.steps.iter().all(|s| s.state == "ok")
                        || r.steps.iter().any(|s| s.state == "failed");
                }
                true
            }
            Event::Landing { why } => {
                self.land.landing_t_ms = Some(t_ms);
                self.land.why = Some(why.clone());
                true
            }
            Event::Finished { outcome } => {
                self.finished = true;
                self.outcome = Some(outcome.clone());
                if let Some(r) = &mut self.running {
                    r.done = true;
                }
                true
            }
        }
    }

    fn step_mut(&mut self, command: &str, state: &str) -> Option<&mut StepJson> {
        self.running
            .as_mut()?
            .steps
            .iter_mut()
            .find(|s| s.state == state && s.command == command)
    }

    fn frame_json(&self, f: &FrameSummary) -> FrameJson {
        let votes_here = self.votes_frame == f.frame;
        FrameJson {
            frame: f.frame,
            processed: f.processed,
            width: f.width,
            height: f.height,
            age_ms: ms(f.age),
            detect_ms: ms(f.detect),
            recognize_ms: ms(f.recognize),
            sightings: f
                .sightings
                .iter()
                .map(|s| {
                    let name = s.known.as_ref().map(|k| k.0.to_string());
                    let votes = name
                        .as_ref()
                        .filter(|_| votes_here)
                        .and_then(|n| self.votes.iter().find(|v| &v.0 == n).map(|v| v.1));
                    SightingJson {
                        // A tenth of a pixel is more than the page can show.
                        corners: s.corners.map(|c| c.map(|v| (v * 10.0).round() / 10.0)),
                        rotation_deg: s.known.as_ref().map(|k| k.1 as u32 * 90),
                        distance: s.known.as_ref().map(|k| k.2),
                        votes,
                        name,
                        reason: s.reason.clone(),
                        pose: s.pose,
                    }
                })
                .collect(),
            candidate: f.candidate.and_then(|i| {
                self.mission
                    .as_ref()
                    .and_then(|m| m.patterns.get(i))
                    .map(|p| p.name.clone())
            }),
            need: self.vote.0,
            window: self.vote.1,
        }
    }
}

/// Whether `key` starts a new run at `frame` (it was not seen in the previous two frames);
/// remembers the frame either way, and forgets keys long gone so the map stays small.
fn once_per_run(seen: &mut HashMap<String, u64>, key: &str, frame: u64) -> bool {
    let new = match seen.get(key) {
        Some(&last) => frame > last + 2 || frame < last,
        None => true,
    };
    if seen.len() > 64 {
        seen.retain(|_, last| frame <= *last + 100);
    }
    seen.insert(key.to_string(), frame);
    new
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pilot::{FlightConfig, Mission};

    fn model() -> Model {
        let m = Mission::builtin();
        Model::new(&About::flight("test", &m, &FlightConfig::default(), 15))
    }

    fn ev(m: &mut Model, e: Event) -> bool {
        let now = Instant::now();
        m.apply(Msg::Event(e), now, now)[0].1
    }

    #[test]
    fn a_fired_sequence_is_followed_step_by_step() {
        let mut m = model();
        assert!(ev(
            &mut m,
            Event::Fired {
                frame: 9,
                name: "takeoff".into(),
                commands: vec!["takeoff".into()],
            }
        ));
        assert_eq!(m.running.as_ref().unwrap().steps[0].state, "pending");
        ev(
            &mut m,
            Event::Sent {
                command: "takeoff".into(),
            },
        );
        assert_eq!(m.running.as_ref().unwrap().steps[0].state, "sent");
        ev(
            &mut m,
            Event::Replied {
                command: "takeoff".into(),
                reply: "ok".into(),
                took: Duration::from_secs(2),
            },
        );
        let r = m.running.as_ref().unwrap();
        assert_eq!(r.steps[0].state, "ok");
        assert!(r.done);
        let p = &m.mission.as_ref().unwrap().patterns[0];
        assert_eq!((p.name.as_str(), p.fired.len()), ("takeoff", 1));
        assert_eq!(m.fired.len(), 1);
    }

    #[test]
    fn repeated_sightings_and_rejections_are_logged_once_per_run() {
        let mut m = model();
        let seen = |frame, votes| Event::Recognized {
            frame,
            name: "turn".into(),
            rotation: 0,
            distance: 0,
            votes,
        };
        assert!(ev(&mut m, seen(1, 1)));
        assert!(!ev(&mut m, seen(2, 2)));
        let rej = |frame| Event::Rejected {
            frame,
            reason: "spurious".into(),
        };
        let logged: Vec<bool> = [5, 6, 7, 20, 21]
            .iter()
            .map(|&f| ev(&mut m, rej(f)))
            .collect();
        assert_eq!(logged, [true, false, false, true, false]);
    }

    #[test]
    fn frame_summaries_carry_the_votes_of_their_own_frame() {
        let mut m = model();
        ev(
            &mut m,
            Event::Recognized {
                frame: 4,
                name: "turn".into(),
                rotation: 1,
                distance: 2,
                votes: 3,
            },
        );
        let f = FrameSummary {
            frame: 4,
            processed: 4,
            width: 960,
            height: 720,
            age: Duration::from_millis(5),
            detect: Duration::from_millis(2),
            recognize: Duration::from_micros(100),
            sightings: vec![super::super::msg::SightingSummary {
                corners: [[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]],
                known: Some(("turn".into(), 1, 2)),
                reason: None,
                pose: None,
            }],
            candidate: Some(3),
        };
        let j = m.frame_json(&f);
        assert_eq!(j.sightings[0].votes, Some(3));
        assert_eq!(j.sightings[0].rotation_deg, Some(90));
        assert_eq!(j.candidate.as_deref(), Some("turn"));
        assert_eq!((j.need, j.window), (3, 5));
    }
}

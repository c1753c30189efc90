//! The view's state: what `/api/state` returns, built from the loop's messages in the order it
//! sent them, and the JSON events each message makes (with whether the transcript lists them).
//! Plain data with no lock or thread, so that it is tested alone; the hub ([`super::hub`]) owns
//! one behind its lock and numbers what it publishes.

use std::collections::{HashMap, VecDeque};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use serde::Serialize;

use super::json::{
    self, ms, Envelope, FiredJson, FrameJson, Message, ReportJson, SightingJson, TelemetryJson,
};
use super::msg::{FrameSummary, Msg};
use super::About;
use crate::pilot::Event;

/// Frame summaries kept by frame index for the pictures' overlays (`X-Overlay`): about 4 s of
/// a 15 fps flight, where the newest picture is a frame or two behind the newest summary.
const RECENT: usize = 64;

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
pub(super) struct Snapshot<'a> {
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
pub(super) struct Model {
    kind: &'static str,
    title: String,
    land_means: String,
    limits: Limits,
    mission: Option<MissionJson>,
    vote: (usize, usize),
    frames: u64,
    frame: Option<FrameJson>,
    frame_arrived: Option<Instant>,
    /// The newest [`RECENT`] summaries, oldest first (the newest is `frame`).
    recent: VecDeque<FrameJson>,
    telemetry: Option<TelemetryJson>,
    telemetry_arrived: Option<Instant>,
    snr: Option<i32>,
    fired: Vec<FiredJson>,
    running: Option<RunningJson>,
    land: LandJson,
    finished: bool,
    outcome: Option<String>,
    report: Option<ReportJson>,
    pub(super) transcript: VecDeque<Envelope>,
    /// Votes from this frame's `Recognized` events, which come just before its summary.
    votes_frame: u64,
    votes: Vec<(String, usize)>,
    /// Last frame in which each rejection reason / hold was logged, to list runs once.
    rejected_at: HashMap<String, u64>,
    held_at: HashMap<String, u64>,
}

impl Model {
    pub(super) fn new(about: &About) -> Model {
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
            recent: VecDeque::with_capacity(RECENT),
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

    pub(super) fn snapshot<'a>(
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

    /// The summary of frame `frame`, while it is among the newest [`RECENT`].
    pub(super) fn summary(&self, frame: u64) -> Option<&FrameJson> {
        self.recent.iter().rev().find(|f| f.frame == frame)
    }

    /// Whether frame `frame`'s summary may still come: a flight's pilot hands it over before
    /// the picture, but the hub applies it on its next turn, which may be after the picture
    /// is encoded. The simulator's camera (`sim --view`) has no summaries.
    pub(super) fn awaits_summary(&self, frame: u64) -> bool {
        self.mission.is_some() && self.recent.back().is_none_or(|f| f.frame < frame)
    }

    fn pattern_mut(&mut self, name: &str) -> Option<&mut PatternJson> {
        self.mission
            .as_mut()?
            .patterns
            .iter_mut()
            .find(|p| p.name == name)
    }

    /// Updates the state; returns the messages to publish, each with whether it is logged.
    pub(super) fn apply(&mut self, msg: Msg, now: Instant, epoch: Instant) -> Vec<(Message, bool)> {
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
                if self.recent.len() == RECENT {
                    self.recent.pop_front();
                }
                self.recent.push_back(j.clone());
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
    use std::time::Duration;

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
    fn the_newest_summaries_are_kept_by_frame_index_for_the_pictures() {
        let mut m = model();
        let now = Instant::now();
        assert!(m.awaits_summary(0), "a flight's first summary is to come");
        // Frames 10, 12, 14, … (the pilot may skip some): each its own corners.
        for k in 0..(RECENT as u64 + 10) {
            m.apply(
                Msg::Frame(FrameSummary::unknown_at(10 + 2 * k, k as f32)),
                now,
                now,
            );
        }
        let newest = 10 + 2 * (RECENT as u64 + 9);
        let mut found = 0;
        for k in 10..(RECENT as u64 + 10) {
            let f = m.summary(10 + 2 * k).expect("kept");
            assert_eq!(
                (f.frame, f.sightings[0].corners[0][0]),
                (10 + 2 * k, k as f32)
            );
            found += 1;
        }
        assert_eq!(found, RECENT);
        assert!(m.summary(10 + 2 * 9).is_none(), "fell out");
        assert!(m.summary(11).is_none(), "never processed");
        assert!(!m.awaits_summary(newest) && !m.awaits_summary(11));
        assert!(m.awaits_summary(newest + 1));
        let sim = Model::new(&About::simulator("sim", "lands"));
        assert!(!sim.awaits_summary(5), "the simulator's camera has none");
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

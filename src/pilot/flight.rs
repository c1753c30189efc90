//! The flight loop: newest frame → detect → recognise → vote → act, with safety first.
//!
//! Commands run on their own thread ([`super::sequence`]), so frames keep being read while a
//! movement takes seconds; nothing new fires until the sequence is done, and the pattern that
//! fired cannot re-arm before its sequence is over.
//!
//! Every way out of [`fly`] goes through one landing ([`Client::land_safely`]): the cancel flag
//! (Ctrl-C, SIGTERM, SIGHUP, the browser view's land button), a command error or a lost move,
//! a panic on the loop's thread or the command thread, video or telemetry missing for longer
//! than allowed, low battery and the airborne limit. A landing that fails ends in
//! [`Outcome::LandingFailed`], never in success.
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

pub use super::report::{
    median_p95, peak_rss_bytes, FlightReport, Histogram, Outcome, LANDING_FAILED,
};
pub use super::signals::{ctrl_c_flag, landing_signal, note_landing_requested, request_landing};

use super::approach::{ApproachConfig, PoseFeed};
use super::guard::MoveGuard;
use super::mission::{Action, Mission};
use super::perceive::{FrameOutcome, Perception};
use super::sequence::{panic_message, Progress, Runner, Step};
use super::signals::suspend_requested;
use crate::camera::Camera;
use crate::hopfield::Recognition;
use crate::tello::state::{Telemetry, TimedState};
use crate::tello::{Client, Command, StateListener, TelloError};
use crate::video::latest::{Latest, WaitError};
use crate::video::source::{thread_cpu_time, Frame};

/// Limits of the flight loop; defaults suit a real Tello.
#[derive(Debug, Clone)]
pub struct FlightConfig {
    /// Land when no frame has arrived for this long while airborne.
    pub video_timeout: Duration,
    /// Land when no state packet has arrived for this long while airborne.
    pub state_timeout: Duration,
    /// Give up before take-off when no frame arrives within this time of `streamon`.
    pub startup_timeout: Duration,
    /// How often the loop wakes up without a frame to check on safety and commands.
    pub poll: Duration,
    /// Land after this long in the air, whatever happens (`None`: no limit).
    pub max_airborne: Option<Duration>,
    /// Send `command` and `streamon` first (off when the caller has done it).
    pub start_link: bool,
    /// Take-off waits until the newest telemetry is younger than this.
    pub takeoff_max_state_age: Duration,
    /// Take-off waits until frames arrive at most this far apart.
    pub takeoff_max_frame_gap: Duration,
    /// For tests and `bench chaos` only: make the loop panic on purpose, to prove that a panic
    /// lands the drone. `None` in every real flight.
    pub inject_panic: Option<InjectPanic>,
    /// The drone's camera, for marker poses (default: the built-in `tello`).
    pub camera: Camera,
    /// How `approach`, `align` and `center` measure and fly.
    pub approach: ApproachConfig,
    /// Detector settings (`--detector FILE.toml`); `None` for the defaults. The grid always
    /// comes from the mission's patterns.
    pub detector: Option<crate::detect::DetectorConfig>,
    /// Asked before every take-off and move ([`MoveGuard`]); `None` for a drone flying alone.
    /// The swarm's separation check is one.
    pub guard: Option<Arc<dyn MoveGuard>>,
    /// The thread pool that detection and recognition run on; `None`: the calling thread (and
    /// rayon's global pool). Several flights sharing one pool share its cores, whatever their
    /// number (a swarm).
    pub pool: Option<Arc<rayon::ThreadPool>>,
}

/// Where [`FlightConfig::inject_panic`] panics.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InjectPanic {
    /// In perception on the loop's thread, at this many processed frames.
    Perception { frames: u64 },
    /// On the command thread, before step `step` of the sequence of the `nth` firing (0-based).
    Sequence { nth: usize, step: usize },
}

impl Default for FlightConfig {
    fn default() -> Self {
        FlightConfig {
            video_timeout: Duration::from_secs(3),
            state_timeout: Duration::from_secs(3),
            startup_timeout: Duration::from_secs(15),
            poll: Duration::from_millis(50),
            max_airborne: Some(Duration::from_secs(300)),
            start_link: true,
            takeoff_max_state_age: Duration::from_secs(1),
            takeoff_max_frame_gap: Duration::from_secs(1),
            inject_panic: None,
            camera: Camera::tello_calibrated(),
            approach: ApproachConfig::default(),
            detector: None,
            guard: None,
            pool: None,
        }
    }
}

/// What happened, in order, for a live transcript.
#[derive(Debug, Clone)]
pub enum Event {
    /// A marker was read and recognised in frame `frame`.
    Recognized {
        frame: u64,
        name: String,
        rotation: u8,
        distance: usize,
        votes: usize,
    },
    /// A marker was read but rejected.
    Rejected {
        frame: u64,
        reason: String,
    },
    /// A pattern's vote completed and its commands start.
    Fired {
        frame: u64,
        name: String,
        commands: Vec<String>,
    },
    /// A pattern's vote completed but it may not fly now.
    Held {
        frame: u64,
        name: String,
        why: String,
    },
    Sent {
        command: String,
    },
    Replied {
        command: String,
        reply: String,
        took: Duration,
    },
    /// What a pose-guided action (`approach`, `align`, `center`) measured and decided, and how
    /// it ended.
    Approach {
        text: String,
    },
    /// Something the pilot should know that is no command: a refused Ctrl-Z, what the flight
    /// is waiting for.
    Notice {
        text: String,
    },
    /// The safety path started.
    Landing {
        why: String,
    },
    Finished {
        outcome: String,
    },
}

/// Errors before the flight could start; once airborne, problems end in a landing and an
/// [`Outcome::Aborted`] instead.
#[derive(Debug, thiserror::Error)]
pub enum FlightError {
    #[error(transparent)]
    Tello(#[from] TelloError),
    #[error("no video from the drone within {0:?} of 'streamon' (is another program using UDP port 11111?)")]
    NoVideo(Duration),
    #[error("perception: {0}")]
    Perception(String),
}

/// Watches a flight: a live transcript, a recording, the browser view.
///
/// Every method runs on the flight loop's thread, between frames: an observer must only copy
/// what it needs and return (hand slow work such as JPEG encoding to a thread of its own), or it
/// slows the loop that keeps the drone safe.
pub trait Observer {
    fn event(&mut self, event: &Event);
    /// Every processed frame with what was seen in it (default: nothing).
    fn frame(&mut self, _frame: &Frame, _outcome: &FrameOutcome) {}
    /// Each new telemetry packet the loop sees, once (default: nothing).
    fn telemetry(&mut self, _state: &TimedState) {}
}

impl<F: FnMut(&Event)> Observer for F {
    fn event(&mut self, event: &Event) {
        self(event)
    }
}

/// Flies `mission`: reads frames from `frames`, telemetry from `state`, commands through
/// `client`. Returns when the mission has landed, on cancel, or after a safety landing; the
/// outcome says whether that landing failed. Storing `true` in `cancel` from any thread lands
/// the drone exactly as Ctrl-C does.
pub fn fly(
    mission: &Mission,
    frames: &Latest<Frame>,
    client: &Client,
    state: &StateListener,
    cancel: &AtomicBool,
    config: &FlightConfig,
    observer: &mut dyn Observer,
) -> Result<FlightReport, FlightError> {
    fly_with_telemetry(
        mission,
        frames,
        client,
        &state.telemetry(),
        cancel,
        config,
        observer,
    )
}

/// [`fly`] with telemetry from anywhere: a listener of the drone's own
/// ([`StateListener::telemetry`]) or one state socket shared by several drones and sorted by
/// sender ([`Telemetry::manual`]), as a swarm has.
pub fn fly_with_telemetry(
    mission: &Mission,
    frames: &Latest<Frame>,
    client: &Client,
    state: &Telemetry,
    cancel: &AtomicBool,
    config: &FlightConfig,
    observer: &mut dyn Observer,
) -> Result<FlightReport, FlightError> {
    let perception = match &config.detector {
        Some(d) => Perception::with_configs(
            mission,
            crate::detect::DetectorConfig {
                grid: mission.patterns.size,
                ..d.clone()
            },
            Default::default(),
        ),
        None => Perception::new(mission),
    }
    .map_err(|e| FlightError::Perception(e.to_string()))?
    .with_camera(config.camera);
    let feed = PoseFeed::new();
    client.attach_telemetry(state.clone());
    // Whatever happens below, a panic that unwinds out of this function lands first.
    let guard = LandingGuard(client);
    let started = if config.start_link {
        start_link(client, cancel)
    } else {
        Ok(())
    };
    match started {
        Ok(()) => {}
        // Ctrl-C while `command` and `streamon` were still being tried: the drone is on the
        // ground, and the flight ends at once.
        Err(_) if cancel.load(Ordering::SeqCst) => {
            std::mem::forget(guard);
            return Ok(FlightReport::empty(Outcome::Cancelled));
        }
        Err(e) => return Err(e.into()),
    }
    let mut fl = Flight {
        mission,
        frames,
        client,
        state,
        cancel,
        config,
        perception,
        runner: Runner::with_feed(feed.clone(), config.approach.clone())
            .with_guard(config.guard.clone()),
        feed,
        report: FlightReport::empty(Outcome::Cancelled),
        pending_latency: None,
        started: Instant::now(),
        last_frame: None,
        last_arrival: None,
        airborne_since: None,
        last_state: None,
        held: Vec::new(),
    };
    let run = catch_unwind(AssertUnwindSafe(|| fl.run(observer)));
    let outcome = match run {
        Ok(Ok(o)) => o,
        Ok(Err(e)) => return Err(e),
        Err(p) => {
            let why = format!("panic in the flight loop: {}", panic_message(p.as_ref()));
            tracing::error!("{why}");
            Outcome::Aborted(why)
        }
    };
    let outcome = fl.land(outcome, observer);
    std::mem::forget(guard);
    quietly(|| {
        observer.event(&Event::Finished {
            outcome: outcome.to_string(),
        })
    });
    let mut report = fl.report;
    report.outcome = outcome;
    report.peak_rss_bytes = peak_rss_bytes();
    Ok(report)
}

/// Lands if a panic unwinds through [`fly`] past its own handling.
struct LandingGuard<'a>(&'a Client);

impl Drop for LandingGuard<'_> {
    fn drop(&mut self) {
        if std::thread::panicking() {
            if let Err(e) = self.0.land_safely() {
                // Never a print here: a failing write would panic again, inside a panic.
                tracing::error!("{LANDING_FAILED}: {e}");
            }
        }
    }
}

/// `command`, then `streamon` (each retried for up to 21 s when no drone answers), abandoned as
/// soon as `cancel` is set: a watcher interrupts whatever is in flight until both are done.
fn start_link(client: &Client, cancel: &AtomicBool) -> Result<(), TelloError> {
    let done = AtomicBool::new(false);
    std::thread::scope(|s| {
        s.spawn(|| {
            while !done.load(Ordering::SeqCst) {
                if cancel.load(Ordering::SeqCst) {
                    client.interrupt();
                }
                std::thread::sleep(Duration::from_millis(20));
            }
        });
        let r = client
            .enter_sdk_mode()
            .and_then(|()| client.send(&Command::StreamOn).map(|_| ()));
        done.store(true, Ordering::SeqCst);
        r
    })
}

/// Ctrl-Z: refused while the drone flies (a suspended pilot checks nothing while the keep-alive
/// thread, stopped with it, no longer holds the drone either); on the ground, it suspends.
fn suspend_unless_airborne(airborne: bool, observer: &mut dyn Observer) {
    if airborne {
        tracing::warn!("Ctrl-Z refused: the drone is airborne");
        observer.event(&Event::Notice {
            text: "Ctrl-Z (SIGTSTP) refused: the drone is airborne; Ctrl-C lands it".into(),
        });
        return;
    }
    observer.event(&Event::Notice {
        text: "suspended on the ground (Ctrl-Z); 'fg' resumes".into(),
    });
    #[cfg(unix)]
    // SAFETY: raise(2) with a valid signal; SIGSTOP stops the process as Ctrl-Z would have.
    unsafe {
        libc::raise(libc::SIGSTOP);
    }
}

/// Runs an observer call that must not stop the landing if it panics.
fn quietly(f: impl FnOnce()) {
    if catch_unwind(AssertUnwindSafe(f)).is_err() {
        tracing::error!("an observer panicked while the flight ended; ignored");
    }
}

/// What take-off needs to know about the link.
#[derive(Debug, Clone, Copy)]
struct Health {
    /// Age of the newest telemetry.
    state_age: Option<Duration>,
    /// Last known battery.
    battery: Option<i32>,
    min_battery: u8,
    /// Between the last two frames' arrivals.
    frame_gap: Option<Duration>,
    max_state_age: Duration,
    max_frame_gap: Duration,
}

/// The flight loop's state.
struct Flight<'a> {
    mission: &'a Mission,
    frames: &'a Latest<Frame>,
    client: &'a Client,
    state: &'a Telemetry,
    cancel: &'a AtomicBool,
    config: &'a FlightConfig,
    perception: Perception,
    runner: Runner,
    /// Recognised markers' poses, for the command thread's guided steps.
    feed: PoseFeed,
    report: FlightReport,
    /// The deciding frame's arrival, until the first command of its sequence is sent.
    pending_latency: Option<Instant>,
    started: Instant,
    /// When the last frame was taken from the slot (the video timeout counts from it).
    last_frame: Option<Instant>,
    /// When the last frame processed arrived (take-off checks that frames keep coming).
    last_arrival: Option<Instant>,
    airborne_since: Option<Instant>,
    /// Arrival of the newest state packet handed to the observer.
    last_state: Option<Instant>,
    /// Patterns held, with the reason last reported (reported again only when it changes).
    held: Vec<(usize, String)>,
}

impl Flight<'_> {
    fn run(&mut self, observer: &mut dyn Observer) -> Result<Outcome, FlightError> {
        let config = self.config;
        let client = self.client;
        loop {
            if self.cancel.load(Ordering::SeqCst) {
                return Ok(Outcome::Cancelled);
            }
            if let Some(o) = self.command_progress(observer) {
                return Ok(o);
            }
            let now = Instant::now();
            let airborne = client.is_airborne();
            if suspend_requested() {
                suspend_unless_airborne(airborne, observer);
            }
            match (airborne, self.airborne_since) {
                (true, None) => self.airborne_since = Some(now),
                (false, Some(_)) if !self.runner.busy() => self.airborne_since = None,
                _ => {}
            }
            if client.is_grounded() {
                // The client's own safety path ran (its keep-alive saw a low battery).
                return Ok(Outcome::Aborted(if client.landed_for_low_battery() {
                    "battery low: the client landed".into()
                } else {
                    "the client began a safety landing".into()
                }));
            }
            // Safety checks that need no frame.
            if airborne {
                let video_age = now - self.last_frame.unwrap_or(self.started);
                if video_age > config.video_timeout {
                    return Ok(Outcome::Aborted(format!("no video for {video_age:.1?}")));
                }
                match self.state.latest() {
                    Some(s) => {
                        let age = now.saturating_duration_since(s.arrived);
                        if age > config.state_timeout {
                            return Ok(Outcome::Aborted(format!("no telemetry for {age:.1?}")));
                        }
                    }
                    None => {
                        if self
                            .airborne_since
                            .is_some_and(|t| now - t > config.state_timeout)
                        {
                            return Ok(Outcome::Aborted("no telemetry since take-off".into()));
                        }
                    }
                }
                if let (Some(limit), Some(t)) = (config.max_airborne, self.airborne_since) {
                    if now - t > limit {
                        return Ok(Outcome::Aborted(format!("airborne longer than {limit:?}")));
                    }
                }
            } else if self.last_frame.is_none() && now - self.started > config.startup_timeout {
                return Err(FlightError::NoVideo(config.startup_timeout));
            }
            if let Some(s) = self.state.latest() {
                if self.last_state != Some(s.arrived) {
                    self.last_state = Some(s.arrived);
                    observer.telemetry(&s);
                }
                if let Err(e @ TelloError::LowBattery { .. }) = client.observe_state(&s.state) {
                    return Ok(Outcome::Aborted(e.to_string()));
                }
            }

            // The newest frame, if one came.
            let frame = match self.frames.wait(config.poll) {
                Ok(f) => f,
                Err(WaitError::Timeout) => continue,
                Err(WaitError::Closed) => return Ok(Outcome::Aborted("video stream ended".into())),
            };
            let gap = self
                .last_arrival
                .map(|prev| frame.arrived.saturating_duration_since(prev));
            self.last_arrival = Some(frame.arrived);
            self.last_frame = Some(Instant::now());
            self.report.frames += 1;
            if config.inject_panic
                == Some(InjectPanic::Perception {
                    frames: self.report.frames,
                })
            {
                panic!("injected panic in perception at frame {}", frame.index);
            }
            let perception = &mut self.perception;
            let mut timed = || {
                let cpu = thread_cpu_time();
                let out = perception.observe(&frame.image);
                (out, thread_cpu_time().saturating_sub(cpu))
            };
            let (out, cpu) = match &config.pool {
                Some(pool) => pool.install(timed),
                None => timed(),
            };
            self.report.perception_cpu += cpu;
            self.report.processing.record(out.detect + out.recognize);
            tracing::debug!(
                frame = frame.index,
                markers = out.sightings.len(),
                detect_ms = out.detect.as_secs_f64() * 1e3,
                recognize_ms = out.recognize.as_secs_f64() * 1e3,
                age_ms = frame.arrived.elapsed().as_secs_f64() * 1e3,
                "frame"
            );
            self.feed.push(
                frame.arrived,
                out.sightings
                    .iter()
                    .filter_map(|s| Some((s.recognition.known()?.0, s.pose?))),
            );
            report_sightings(&out, frame.index, &self.perception, self.mission, observer);
            observer.frame(&frame, &out);
            if self.runner.busy() || out.candidate.is_none() {
                continue;
            }
            let health = Health {
                state_age: self.state.latest().map(|s| s.arrived.elapsed()),
                battery: client.last_battery(),
                min_battery: client.config().low_battery_percent,
                frame_gap: gap.filter(|_| frame.arrived.elapsed() <= config.takeoff_max_frame_gap),
                max_state_age: config.takeoff_max_state_age,
                max_frame_gap: config.takeoff_max_frame_gap,
            };
            self.fire_first_that_may(&frame, &health, observer);
        }
    }

    /// Fires the best candidate that may fly now; the others are held (and reported when the
    /// reason is new), so that one that must wait never blocks one that may.
    fn fire_first_that_may(&mut self, frame: &Frame, health: &Health, observer: &mut dyn Observer) {
        let candidates = self.perception.candidates();
        self.held.retain(|(p, _)| candidates.contains(p));
        for p in candidates {
            let name = &self.mission.patterns.patterns[p].name;
            let commands = self.mission.commands(p);
            if let Some(why) = hold_reason(commands, self.client.is_airborne(), health) {
                if self.held.iter().any(|(q, w)| *q == p && *w == why) {
                    continue;
                }
                self.held.retain(|(q, _)| *q != p);
                self.held.push((p, why.clone()));
                tracing::info!(frame = frame.index, pattern = %name, "held: {why}");
                observer.event(&Event::Held {
                    frame: frame.index,
                    name: name.clone(),
                    why,
                });
                continue;
            }
            self.held.retain(|(q, _)| *q != p);
            let nth = self.report.fired.len();
            self.perception.fired(p, self.mission.once(p));
            self.report.fired.push((frame.index, name.clone()));
            observer.event(&Event::Fired {
                frame: frame.index,
                name: name.clone(),
                commands: commands.iter().map(|c| c.to_string()).collect(),
            });
            tracing::info!(
                frame = frame.index,
                pattern = %name,
                votes = self.perception.votes(p),
                since_arrival_ms = frame.arrived.elapsed().as_secs_f64() * 1e3,
                "firing {:?}",
                commands.iter().map(|c| c.to_string()).collect::<Vec<_>>()
            );
            if commands.is_empty() {
                self.perception.sequence_done(p);
                return;
            }
            let panic_before = match self.config.inject_panic {
                Some(InjectPanic::Sequence { nth: n, step }) if n == nth => Some(step),
                _ => None,
            };
            let steps: Vec<Step> = commands.iter().cloned().map(Step::from).collect();
            match self.runner.start(self.client, p, steps, panic_before) {
                Ok(()) => self.pending_latency = Some(frame.arrived),
                Err(e) => {
                    tracing::warn!("not fired: {e}");
                    self.perception.sequence_done(p);
                }
            }
            return;
        }
    }

    /// Reports the command thread's progress; the outcome when its sequence ended the flight.
    fn command_progress(&mut self, observer: &mut dyn Observer) -> Option<Outcome> {
        while let Some(msg) = self.runner.poll() {
            match msg {
                Progress::Sent { command, at } => {
                    if let Some(arrived) = self.pending_latency.take() {
                        self.report
                            .latencies
                            .push(at.saturating_duration_since(arrived));
                    }
                    observer.event(&Event::Sent { command });
                }
                Progress::Replied {
                    command,
                    reply,
                    took,
                } => {
                    let reply = match reply {
                        Ok(r) => r.to_string(),
                        Err(e) => format!("failed: {e}"),
                    };
                    observer.event(&Event::Replied {
                        command,
                        reply,
                        took,
                    });
                }
                Progress::Note { text } => observer.event(&Event::Approach { text }),
                Progress::Done {
                    pattern,
                    result,
                    landed,
                } => {
                    self.perception.sequence_done(pattern);
                    tracing::info!(?result, landed, "sequence done");
                    if let Err(e) = result {
                        return Some(Outcome::Aborted(format!("command failed: {e}")));
                    }
                    if landed {
                        return Some(Outcome::Landed);
                    }
                }
            }
        }
        None
    }

    /// The one landing every way out of the loop goes through.
    fn land(&mut self, outcome: Outcome, observer: &mut dyn Observer) -> Outcome {
        self.runner.stop();
        let client = self.client;
        let airborne = client.is_airborne();
        let outcome = match outcome {
            // `land` succeeded, yet the drone is not known to be down.
            Outcome::Landed if airborne => {
                Outcome::Aborted("still airborne after the mission's land".into())
            }
            o => o,
        };
        let why = match &outcome {
            Outcome::Landed => None,
            Outcome::Cancelled => Some("cancelled".to_string()),
            Outcome::Aborted(w) => Some(w.clone()),
            Outcome::LandingFailed { why, .. } => Some(why.clone()),
        };
        if airborne {
            if let Some(why) = &why {
                tracing::warn!("landing: {why}");
                quietly(|| observer.event(&Event::Landing { why: why.clone() }));
            }
        }
        // Always: it also stops every later take-off or move (a sequence thread that is late),
        // and sends nothing to a drone known to be on the ground.
        let landed = client.land_safely();
        if !self.runner.join(Duration::from_secs(5)) {
            tracing::warn!("the command thread did not end within 5 s of the landing");
        }
        match landed {
            Ok(()) => outcome,
            Err(e) => Outcome::LandingFailed {
                why: why.unwrap_or_else(|| "the mission ended".into()),
                error: e.to_string(),
            },
        }
    }
}

/// Why a bound sequence may not start now, if it may not.
fn hold_reason(commands: &[Action], airborne: bool, health: &Health) -> Option<String> {
    let first = commands.first()?;
    let moves = commands.iter().any(|c| {
        !matches!(
            c,
            Action::Send(Command::Read(_)) | Action::Send(Command::Speed(_))
        )
    });
    if !airborne && moves && *first != Command::Takeoff {
        return Some("not airborne: take off first".into());
    }
    if airborne && *first == Command::Takeoff {
        return Some("already airborne".into());
    }
    if *first == Command::Takeoff {
        return takeoff_unhealthy(health);
    }
    None
}

/// Take-off needs a healthy link: fresh telemetry, a known battery at or above the limit, and
/// video arriving.
fn takeoff_unhealthy(h: &Health) -> Option<String> {
    let secs = |d: Duration| d.as_secs_f64();
    match h.state_age {
        None => return Some("no telemetry yet: take-off waits for the drone's state".into()),
        Some(age) if age > h.max_state_age => {
            return Some(format!(
                "telemetry {:.1} s old: take-off needs it younger than {:.1} s",
                secs(age),
                secs(h.max_state_age)
            ))
        }
        _ => {}
    }
    match h.battery {
        None => return Some("battery unknown: take-off waits for a reading".into()),
        Some(b) if b < h.min_battery as i32 => {
            return Some(format!(
                "battery {b} % is below the {} % limit (--min-battery): charge it",
                h.min_battery
            ))
        }
        _ => {}
    }
    match h.frame_gap {
        Some(g) if g <= h.max_frame_gap => None,
        _ => Some(format!(
            "video not arriving steadily: take-off needs frames less than {:.1} s apart",
            secs(h.max_frame_gap)
        )),
    }
}

fn report_sightings(
    out: &FrameOutcome,
    frame: u64,
    perception: &Perception,
    mission: &Mission,
    observer: &mut dyn Observer,
) {
    for s in &out.sightings {
        match &s.recognition {
            Recognition::Known {
                index,
                rotation,
                distance,
                ..
            } => observer.event(&Event::Recognized {
                frame,
                name: mission.patterns.patterns[*index].name.clone(),
                rotation: *rotation,
                distance: *distance,
                votes: perception.votes(*index),
            }),
            Recognition::Unknown { reason } => observer.event(&Event::Rejected {
                frame,
                reason: reason.to_string(),
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn healthy() -> Health {
        Health {
            state_age: Some(Duration::from_millis(100)),
            battery: Some(80),
            min_battery: 15,
            frame_gap: Some(Duration::from_millis(33)),
            max_state_age: Duration::from_secs(1),
            max_frame_gap: Duration::from_secs(1),
        }
    }

    #[test]
    fn moves_wait_for_takeoff_and_takeoff_waits_for_the_ground() {
        let h = healthy();
        let fwd = [Action::Send(Command::Move(
            crate::tello::Direction::Forward,
            60,
        ))];
        assert!(hold_reason(&fwd, false, &h).is_some());
        assert!(hold_reason(&fwd, true, &h).is_none());
        assert!(hold_reason(&[Action::Send(Command::Takeoff)], true, &h).is_some());
        assert!(hold_reason(&[Action::Send(Command::Takeoff)], false, &h).is_none());
        assert!(hold_reason(&[], false, &h).is_none());
        let read = [Action::Send(Command::Read(crate::tello::Query::Battery))];
        // Guided actions move: they wait for take-off too.
        assert!(hold_reason(&[Action::Approach(80)], false, &h).is_some());
        assert!(hold_reason(&[Action::Align], true, &h).is_none());
        assert!(hold_reason(&read, false, &h).is_none());
    }

    #[test]
    fn takeoff_needs_fresh_telemetry_a_known_battery_and_video() {
        let t = [Action::Send(Command::Takeoff)];
        let why = |h: Health| hold_reason(&t, false, &h);
        let mut checked = 0;
        for (h, want) in [
            (
                Health {
                    state_age: None,
                    ..healthy()
                },
                "no telemetry",
            ),
            (
                Health {
                    state_age: Some(Duration::from_millis(1001)),
                    ..healthy()
                },
                "telemetry 1.0 s old",
            ),
            (
                Health {
                    battery: None,
                    ..healthy()
                },
                "battery unknown",
            ),
            (
                Health {
                    battery: Some(14),
                    ..healthy()
                },
                "below the 15 %",
            ),
            (
                Health {
                    frame_gap: None,
                    ..healthy()
                },
                "video not arriving",
            ),
            (
                Health {
                    frame_gap: Some(Duration::from_millis(1500)),
                    ..healthy()
                },
                "video not arriving",
            ),
        ] {
            let w = why(h).unwrap_or_default();
            assert!(w.contains(want), "{want}: {w:?}");
            checked += 1;
        }
        assert_eq!(checked, 6);
        // Exactly at the limit is allowed, as is telemetry 1 s old.
        assert_eq!(
            why(Health {
                battery: Some(15),
                ..healthy()
            }),
            None
        );
        assert_eq!(
            why(Health {
                state_age: Some(Duration::from_secs(1)),
                ..healthy()
            }),
            None
        );
    }
}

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

pub use super::observe::{Event, Observer};
pub use super::report::{
    median_p95, peak_rss_bytes, FlightReport, Histogram, Outcome, Touchdown, LANDING_FAILED,
};
pub use super::signals::{
    ctrl_c_flag, landing_signal, note_landing_requested, request_landing, signals_received,
};

use super::approach::{ApproachConfig, PoseFeed};
use super::guard::MoveGuard;
use super::mission::{Action, Mission};
use super::perceive::{FrameOutcome, Perception};
use super::sequence::{panic_message, Progress, Runner, Step};
use super::signals::suspend_requested;
use crate::camera::Camera;
use crate::hopfield::Recognition;
use crate::tello::client::LandingStep;
use crate::tello::state::Telemetry;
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
    /// While nothing fires, say what the flight waits for this often (`None`: never), so that a
    /// pilot with no card in view is not left with a silent terminal.
    pub waiting_notice: Option<Duration>,
    /// End the flight (landing if airborne) when no pattern has fired for this long (`fly
    /// --timeout`; `None`: wait for ever on the ground, `max_airborne` in the air).
    pub idle_timeout: Option<Duration>,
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
    Perception {
        /// Frames processed before the panic.
        frames: u64,
    },
    /// On the command thread, before step `step` of the sequence of the `nth` firing (0-based).
    Sequence {
        /// Which firing, from 0.
        nth: usize,
        /// Which step of its sequence, from 0.
        step: usize,
    },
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
            waiting_notice: Some(Duration::from_secs(5)),
            idle_timeout: None,
            guard: None,
            pool: None,
        }
    }
}

/// Errors before the flight could start; once airborne, problems end in a landing and an
/// [`Outcome::Aborted`] instead.
#[derive(Debug, thiserror::Error)]
pub enum FlightError {
    /// Talking to the drone failed before the flight began.
    #[error(transparent)]
    Tello(#[from] TelloError),
    /// No video arrived in time after `streamon`; holds the wait.
    #[error("no video from the drone within {0:?} of 'streamon' (is another program using UDP port 11111?)")]
    NoVideo(Duration),
    /// The detector or recognizer could not be built; says why.
    #[error("perception: {0}")]
    Perception(String),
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
        flew: false,
        land_requested: None,
        idle: Idle::new(Instant::now()),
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
    fl.report.touchdown = fl.touchdown();
    let touchdown = fl.report.touchdown.to_string();
    quietly(|| observer.event(&Event::Notice { text: touchdown }));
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
/// soon as `cancel` is set.
fn start_link(client: &Client, cancel: &AtomicBool) -> Result<(), TelloError> {
    interruptible(client, cancel, || {
        client
            .enter_sdk_mode()
            .and_then(|()| client.send(&Command::StreamOn).map(|_| ()))
    })
}

/// Runs `steps` (a link's set-up commands, which may each be retried for seconds) with a
/// watcher that interrupts whatever `client` has in flight as soon as `cancel` is set, so that
/// Ctrl-C before take-off quits at once.
pub fn interruptible<T>(
    client: &Client,
    cancel: &AtomicBool,
    steps: impl FnOnce() -> Result<T, TelloError>,
) -> Result<T, TelloError> {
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
        let r = steps();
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
    /// With whether its first step is guided (its wait is then the pose settle time).
    pending_latency: Option<(Instant, bool)>,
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
    /// Whether the drone was airborne at any time in this flight.
    flew: bool,
    /// When the landing was asked for: the mission's `land` sent, or the safety path started.
    land_requested: Option<Instant>,
    /// What was seen since the last firing, for the waiting notice and `idle_timeout`.
    idle: Idle,
}

/// Frames and markers since the last firing (or the last notice), for the waiting notice.
struct Idle {
    /// The last firing, or the start.
    since: Instant,
    last_notice: Instant,
    frames: u64,
    markers: u64,
    recognised: u64,
}

impl Idle {
    fn new(now: Instant) -> Idle {
        Idle {
            since: now,
            last_notice: now,
            frames: 0,
            markers: 0,
            recognised: 0,
        }
    }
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
            // A landing the client started on its own (low battery) shows what it sent.
            self.show_landing_steps(observer);
            let now = Instant::now();
            let airborne = client.is_airborne();
            self.flew |= airborne;
            if let Some(o) = self.waiting(now, airborne, observer) {
                return Ok(o);
            }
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
            self.idle.frames += 1;
            self.idle.markers += out.sightings.len() as u64;
            self.idle.recognised += out
                .sightings
                .iter()
                .filter(|s| s.recognition.is_known())
                .count() as u64;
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
            self.idle = Idle::new(Instant::now());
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
                Ok(()) => {
                    let guided = commands.first().is_some_and(|a| a.needs_pose());
                    self.pending_latency = Some((frame.arrived, guided));
                }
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
                    if command == "land" {
                        self.land_requested.get_or_insert(at);
                    }
                    if let Some((arrived, guided)) = self.pending_latency.take() {
                        let took = at.saturating_duration_since(arrived);
                        if guided {
                            self.report.settle.push(took);
                        } else {
                            self.report.latencies.push(took);
                        }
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

    /// Shows what the client's safety path sent and heard as the transcript's own commands and
    /// replies, so that a landing reads like any other sequence.
    fn show_landing_steps(&self, observer: &mut dyn Observer) {
        for step in self.client.take_landing_steps() {
            let event = match step {
                LandingStep::Sent { command, .. } => Event::Sent { command },
                LandingStep::Replied {
                    command,
                    reply,
                    took,
                } => Event::Replied {
                    command,
                    reply,
                    took,
                },
                LandingStep::Ground { height_cm } => Event::Notice {
                    text: format!(
                        "telemetry: on the ground (height {} cm)",
                        height_cm.map_or("?".into(), |h| h.to_string())
                    ),
                },
                LandingStep::Note { text } => Event::Notice { text },
            };
            observer.event(&event);
        }
    }

    /// Says what the flight waits for while nothing fires, and ends it after `idle_timeout`.
    fn waiting(
        &mut self,
        now: Instant,
        airborne: bool,
        observer: &mut dyn Observer,
    ) -> Option<Outcome> {
        if self.runner.busy() {
            self.idle = Idle::new(now);
            return None;
        }
        let idle = now.saturating_duration_since(self.idle.since);
        if let Some(limit) = self.config.idle_timeout {
            if idle > limit {
                return Some(Outcome::Aborted(format!(
                    "no pattern fired for {:.0} s (the timeout)",
                    limit.as_secs_f64()
                )));
            }
        }
        let every = self.config.waiting_notice?;
        if now.saturating_duration_since(self.idle.last_notice) < every {
            return None;
        }
        let may: Vec<&str> = (0..self.mission.patterns.len())
            .filter(|&p| {
                let commands = self.mission.commands(p);
                let takeoff = commands.first() == Some(&Action::Send(Command::Takeoff));
                !commands.is_empty() && takeoff != airborne
            })
            .map(|p| self.mission.patterns.patterns[p].name.as_str())
            .collect();
        let seen = match (self.idle.frames, self.idle.markers, self.idle.recognised) {
            (0, _, _) => "no frame".to_string(),
            (f, 0, _) => format!("{f} frames, no marker in them"),
            (f, m, 0) => format!("{f} frames, {m} markers read, none recognised"),
            (f, m, r) => format!("{f} frames, {m} markers read, {r} recognised"),
        };
        let since = now.saturating_duration_since(self.idle.last_notice);
        let text = format!(
            "waiting for {} ({}): nothing fired for {:.0} s; last {:.0} s: {seen}",
            match may.as_slice() {
                [] => "nothing: no pattern may fly now".to_string(),
                [one] => format!("'{one}'"),
                many => format!(
                    "one of {}",
                    many.iter()
                        .map(|n| format!("'{n}'"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            },
            if airborne {
                "hovering"
            } else {
                "on the ground"
            },
            idle.as_secs_f64(),
            since.as_secs_f64(),
        );
        tracing::info!("{text}");
        observer.event(&Event::Notice { text });
        let since = self.idle.since;
        self.idle = Idle::new(now);
        self.idle.since = since;
        None
    }

    /// Whether the telemetry shows the drone down after the landing: the first packet that
    /// left after it, within a couple of seconds. Waits only while telemetry is coming.
    fn touchdown(&self) -> Touchdown {
        if !self.flew {
            return Touchdown::NeverFlew;
        }
        let requested = self.land_requested.unwrap_or(self.started);
        let ended = Instant::now();
        let deadline = ended + Duration::from_secs(2);
        loop {
            let latest = self.state.latest();
            // A packet that left after the request (not one from before it that shows the
            // drone still on the ground at take-off), or after the landing ended.
            let after_request = |s: &crate::tello::state::TimedState| {
                s.arrived >= ended.min(requested + Duration::from_millis(300))
            };
            match &latest {
                Some(s) if after_request(s) && s.state.airborne() == Some(false) => {
                    return Touchdown::Confirmed {
                        height_cm: s.state.h,
                        after: s.arrived.saturating_duration_since(requested),
                    };
                }
                // Still in the air: wait for the next packet.
                Some(s) if after_request(s) => {}
                Some(s) if ended.saturating_duration_since(s.arrived) > Duration::from_secs(1) => {
                    return Touchdown::Unconfirmed {
                        why: format!(
                            "no telemetry for {:.1} s (last: height {} cm)",
                            s.arrived.elapsed().as_secs_f64(),
                            s.state.h.map_or("?".into(), |h| h.to_string())
                        ),
                    };
                }
                None => {
                    return Touchdown::Unconfirmed {
                        why: "no telemetry at all".into(),
                    }
                }
                _ => {}
            }
            if Instant::now() >= deadline {
                return Touchdown::Unconfirmed {
                    why: match latest {
                        Some(s) => format!(
                            "the telemetry still shows height {} cm",
                            s.state.h.map_or("?".into(), |h| h.to_string())
                        ),
                        None => "no telemetry at all".into(),
                    },
                };
            }
            std::thread::sleep(Duration::from_millis(20));
        }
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
            self.land_requested.get_or_insert_with(Instant::now);
            if let Some(why) = &why {
                tracing::warn!("landing: {why}");
                quietly(|| observer.event(&Event::Landing { why: why.clone() }));
            }
        }
        // Always: it also stops every later take-off or move (a sequence thread that is late),
        // and sends nothing to a drone known to be on the ground.
        let landed = client.land_safely();
        self.flew |= airborne;
        quietly(|| self.show_landing_steps(observer));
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
                reason: reason.named(&mission.patterns),
            }),
        }
    }
}

#[cfg(test)]
mod tests;

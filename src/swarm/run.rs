//! Flying a swarm: one pilot per drone, each as [`crate::pilot::fly`] flies one drone, with
//! what they share put in one place.
//!
//! - **Sockets.** One state socket for all ([`StateHub`], sorted by sender), one video port per
//!   drone. Each drone is told its ports with SDK 3.0's `port` before `streamon`, after `sdk?`
//!   has shown it speaks SDK 3.0 (and `sn?` that it is the drone the file names).
//! - **CPU.** Decoding and detection of every drone run on one rayon pool sized by the cores
//!   (the drones' own threads only wait for it), so N drones never mean N busy threads.
//! - **Separation.** Every take-off and move first passes the drone's [`SeparationGuard`](super::guard::SeparationGuard).
//! - **Landing.** Ctrl-C, SIGTERM, SIGHUP (the cancel flag), a panic of the runner, or
//!   [`SwarmControl::land_all`] (the view's LAND ALL) lands every drone at once: one thread per
//!   drone runs its client's safety path ([`Client::land_safely`]) at the same moment, and its
//!   flight loop ends through the same landing. A drone's failure (lost link or video, low
//!   battery, a refused command or move) lands it; under `land-all` it lands the others too.

use std::net::{IpAddr, Ipv4Addr, SocketAddr};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::{Duration, Instant};

use super::file::{OnFailure, Swarm, DEFAULT_STATE_PORT, FIRST_VIDEO_PORT};
use super::guard::{Positions, Refusal};
use super::telemetry::StateHub;
use crate::pilot::perceive::FrameOutcome;
use crate::pilot::sequence::panic_message;
use crate::pilot::{fly_with_telemetry, Event, FlightConfig, FlightReport, Observer, Outcome};
use crate::tello::state::{Telemetry, TimedState};
use crate::tello::{Client, ClientConfig, Command, TelloError};
use crate::video::source::{Frame, FrameSource, SharedPool, SourceStats, UdpConfig, UdpSource};

/// How the swarm's sockets and pilots are set up; `Default` suits real drones.
#[derive(Debug, Clone)]
pub struct SwarmConfig {
    /// Where the state and video sockets listen, and the command sockets bind (all interfaces
    /// for real drones; loopback for the simulator).
    pub listen: IpAddr,
    /// The shared state port for drones whose file entry names none (0: any free port).
    pub state_port: u16,
    /// Video ports of drones whose entry names none: this one, the next, … (0: any free).
    pub first_video_port: u16,
    /// Each drone's client settings (its address and local address are filled in).
    pub client: ClientConfig,
    /// Each drone's flight settings (its guard and the shared pool are filled in).
    pub flight: FlightConfig,
    /// Threads of the decode and detection pool (0: one per core).
    pub threads: usize,
}

impl Default for SwarmConfig {
    fn default() -> Self {
        SwarmConfig {
            listen: IpAddr::V4(Ipv4Addr::UNSPECIFIED),
            state_port: DEFAULT_STATE_PORT,
            first_video_port: FIRST_VIDEO_PORT,
            client: ClientConfig::default(),
            flight: FlightConfig::default(),
            threads: 0,
        }
    }
}

/// What happened in the swarm, as it happens (from any drone's thread).
#[derive(Debug, Clone)]
pub enum SwarmEvent {
    /// One drone's flight event.
    Drone {
        /// The drone's index in the swarm file.
        drone: usize,
        /// What happened.
        event: Event,
    },
    /// Something about one drone that is not a flight event (its link coming up).
    Notice {
        /// The drone's index in the swarm file.
        drone: usize,
        /// The line.
        text: String,
    },
    /// A drone failed; under `land-all` every drone lands next.
    Failed {
        /// The drone's index in the swarm file.
        drone: usize,
        /// What failed.
        why: String,
    },
    /// Every drone is landing now, for this reason.
    LandAll {
        /// Why.
        why: String,
    },
}

/// Watches a swarm. Called from the drones' threads: copy what is needed and return.
pub trait SwarmObserver: Sync {
    /// One event of any drone, or of the swarm.
    fn event(&self, event: &SwarmEvent);
    /// Every processed frame of drone `drone` (default: nothing).
    fn frame(&self, _drone: usize, _frame: &Frame, _outcome: &FrameOutcome) {}
    /// Each new telemetry packet of drone `drone` (default: nothing).
    fn telemetry(&self, _drone: usize, _state: &TimedState) {}
}

impl<F: Fn(&SwarmEvent) + Sync> SwarmObserver for F {
    fn event(&self, event: &SwarmEvent) {
        self(event)
    }
}

/// How one drone's part ended.
#[derive(Debug, Clone)]
pub struct DroneReport {
    /// The drone's name in the swarm file.
    pub name: String,
    /// The flight's report, when the flight started (`None`: it failed before, see `error`).
    pub flight: Option<FlightReport>,
    /// Why the drone never flew its mission (connect, SDK 3.0, serial, ports, video).
    pub error: Option<String>,
    /// Its video source's counters (decoded pictures, decode CPU time).
    pub video: SourceStats,
    /// Whether its safety landing gave up (it may still be flying).
    pub landing_failed: bool,
}

impl DroneReport {
    /// Completed its mission and landed.
    pub fn completed(&self) -> bool {
        !self.landing_failed
            && self
                .flight
                .as_ref()
                .is_some_and(|f| f.outcome == Outcome::Landed)
    }

    /// One line for the summary.
    pub fn outcome_text(&self) -> String {
        match (&self.flight, &self.error) {
            (_, Some(e)) => format!("did not fly: {e}"),
            (Some(f), None) => f.outcome.to_string(),
            (None, None) => "did not fly".into(),
        }
    }
}

/// How the whole swarm ended.
#[derive(Debug, Clone)]
pub struct SwarmReport {
    /// One per drone, in file order.
    pub drones: Vec<DroneReport>,
    /// Why every drone was landed, when that happened.
    pub land_all: Option<String>,
    /// Moves the separation guard refused.
    pub refusals: Vec<Refusal>,
    /// Wall time from set-up to the last drone's end.
    pub elapsed: Duration,
}

impl SwarmReport {
    /// Drones that completed their missions and landed.
    pub fn completed(&self) -> usize {
        self.drones.iter().filter(|d| d.completed()).count()
    }

    /// Whether any drone's safety landing gave up.
    pub fn any_landing_failed(&self) -> bool {
        self.drones.iter().any(|d| d.landing_failed)
    }

    /// The swarm's last line: `swarm: K of N drones completed their missions and landed`.
    pub fn last_line(&self) -> String {
        format!(
            "swarm: {} of {} drones completed their missions and landed",
            self.completed(),
            self.drones.len()
        )
    }
}

/// Could not set the swarm up (nothing was sent to any drone).
#[derive(Debug, thiserror::Error)]
pub enum SwarmSetupError {
    /// The shared state socket cannot be opened.
    #[error(transparent)]
    State(#[from] crate::tello::state::ListenError),
    /// A drone's video port cannot be opened.
    #[error("drone '{name}': {source}")]
    Video {
        /// The drone.
        name: String,
        /// Why.
        #[source]
        source: crate::video::VideoError,
    },
    /// A drone's command socket cannot be opened.
    #[error("drone '{name}': {source}")]
    Client {
        /// The drone.
        name: String,
        /// Why.
        #[source]
        source: TelloError,
    },
    /// The thread pool cannot be built.
    #[error("cannot start the decode and detection pool: {0}")]
    Pool(String),
}

/// Lands the swarm from outside the run (the view's LAND ALL, a per-drone land button): the same
/// landing as Ctrl-C. Cheap to clone.
#[derive(Clone)]
pub struct SwarmControl {
    shared: Arc<Shared>,
}

impl SwarmControl {
    /// Lands every drone at once, as Ctrl-C does.
    pub fn land_all(&self, why: &str) {
        self.shared.land_all(why);
    }

    /// Lands drone `i` alone (its flight ends as a cancelled one).
    pub fn land_one(&self, i: usize) {
        self.shared.land_one(i, "land requested");
    }

    /// The drones' names, in file order.
    pub fn names(&self) -> Vec<String> {
        self.shared.names.clone()
    }
}

struct Shared {
    names: Vec<String>,
    clients: Vec<Client>,
    cancels: Vec<AtomicBool>,
    landing_all: AtomicBool,
    land_all_why: Mutex<Option<String>>,
    /// Per drone: its landing was started by the swarm (not by its own failure).
    landed_by_swarm: Vec<AtomicBool>,
    /// Per drone: a lander thread has been started for it.
    lander_started: Vec<AtomicBool>,
    landers: Mutex<Vec<std::thread::JoinHandle<()>>>,
    landing_failed: Vec<AtomicBool>,
    events: Mutex<Vec<SwarmEvent>>,
    policy: OnFailure,
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

impl Shared {
    fn land_all(&self, why: &str) {
        if self.landing_all.swap(true, Ordering::SeqCst) {
            return;
        }
        *lock(&self.land_all_why) = Some(why.to_string());
        tracing::warn!("swarm: landing every drone: {why}");
        lock(&self.events).push(SwarmEvent::LandAll {
            why: why.to_string(),
        });
        for i in 0..self.clients.len() {
            self.land_one(i, why);
        }
    }

    /// Ends drone `i`'s flight and starts its landing on a thread of its own, so that every
    /// drone's landing starts at the same moment.
    fn land_one(&self, i: usize, why: &str) {
        let Some(client) = self.clients.get(i) else {
            return;
        };
        self.landed_by_swarm[i].store(true, Ordering::SeqCst);
        self.cancels[i].store(true, Ordering::SeqCst);
        if self.lander_started[i].swap(true, Ordering::SeqCst) {
            return;
        }
        let lander = client.clone();
        let name = self.names[i].clone();
        let why = why.to_string();
        let spawned = std::thread::Builder::new()
            .name(format!("swarm-land-{i}"))
            .spawn(move || {
                if let Err(e) = lander.land_safely() {
                    tracing::error!("{name}: {}: {e} ({why})", crate::pilot::LANDING_FAILED);
                }
            });
        match spawned {
            Ok(h) => lock(&self.landers).push(h),
            // No thread: land from here (the flight loop lands it too).
            Err(_) => {
                let _ = client.land_safely();
            }
        }
    }

    /// Drone `i` failed: it lands (its flight does that), and under `land-all` so do the others.
    fn failed(&self, i: usize, why: &str) {
        if self.landed_by_swarm[i].load(Ordering::SeqCst) {
            return;
        }
        lock(&self.events).push(SwarmEvent::Failed {
            drone: i,
            why: why.to_string(),
        });
        if self.policy == OnFailure::LandAll {
            self.land_all(&format!("drone '{}' failed: {why}", self.names[i]));
        }
    }
}

/// Lands every drone if the runner's own thread panics.
struct PanicGuard<'a>(&'a Shared);

impl Drop for PanicGuard<'_> {
    fn drop(&mut self) {
        if std::thread::panicking() {
            self.0.land_all("panic in the swarm runner");
            for h in lock(&self.0.landers).drain(..) {
                let _ = h.join();
            }
        }
    }
}

/// One drone's flight events, tagged and passed on.
struct Tagged<'a> {
    drone: usize,
    shared: &'a Shared,
    observer: &'a dyn SwarmObserver,
}

impl Observer for Tagged<'_> {
    fn event(&mut self, event: &Event) {
        self.observer.event(&SwarmEvent::Drone {
            drone: self.drone,
            event: event.clone(),
        });
        // A landing the swarm did not ask for is this drone's failure: react at once, not when
        // its landing is over.
        if let Event::Landing { why } = event {
            self.shared.failed(self.drone, why);
        }
    }

    fn frame(&mut self, frame: &Frame, outcome: &FrameOutcome) {
        self.observer.frame(self.drone, frame, outcome);
    }

    fn telemetry(&mut self, state: &TimedState) {
        self.observer.telemetry(self.drone, state);
    }
}

/// What each drone's thread owns.
struct DroneLink {
    video: UdpSource,
    telemetry: Telemetry,
    state_port: u16,
}

/// Flies `swarm`: sets up every socket (nothing is sent before all are bound), then flies each
/// drone's mission on its own thread until all have ended. Storing `true` in `cancel` (the
/// process's Ctrl-C flag) lands every drone at once. `on_control` receives the handle that
/// lands the swarm from elsewhere (the view) before any drone flies.
pub fn fly_swarm(
    swarm: &Swarm,
    cancel: &AtomicBool,
    cfg: &SwarmConfig,
    observer: &dyn SwarmObserver,
    on_control: &mut dyn FnMut(SwarmControl),
) -> Result<SwarmReport, SwarmSetupError> {
    let started = Instant::now();
    let n = swarm.drones.len();
    let threads = if cfg.threads == 0 {
        std::thread::available_parallelism().map_or(2, |p| p.get())
    } else {
        cfg.threads
    };
    let pool = Arc::new(
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .thread_name(|i| format!("swarm-work-{i}"))
            .build()
            .map_err(|e| SwarmSetupError::Pool(e.to_string()))?,
    );
    // State: one socket per distinct state port (one, unless the file names others).
    let ips: Vec<IpAddr> = swarm.drones.iter().map(|d| d.address.ip()).collect();
    let wanted: Vec<u16> = swarm
        .drones
        .iter()
        .map(|d| d.state_port.unwrap_or(cfg.state_port))
        .collect();
    let mut hubs: Vec<(u16, StateHub, Vec<usize>)> = Vec::new();
    for port in dedup(&wanted) {
        let members: Vec<usize> = (0..n).filter(|&i| wanted[i] == port).collect();
        let member_ips: Vec<IpAddr> = members.iter().map(|&i| ips[i]).collect();
        let hub = StateHub::start(SocketAddr::new(cfg.listen, port), &member_ips)?;
        hubs.push((port, hub, members));
    }
    let video_ports = if cfg.first_video_port == 0 {
        swarm
            .drones
            .iter()
            .map(|d| d.video_port.unwrap_or(0))
            .collect()
    } else {
        swarm.video_ports(cfg.first_video_port)
    };
    let mut links = Vec::with_capacity(n);
    let mut clients = Vec::with_capacity(n);
    for (i, d) in swarm.drones.iter().enumerate() {
        let (hub, pos) = hubs
            .iter()
            .find_map(|(_, h, m)| m.iter().position(|&k| k == i).map(|p| (h, p)))
            .expect("every drone is a member of a hub");
        let video = UdpSource::bind(UdpConfig {
            bind: SocketAddr::new(cfg.listen, video_ports[i]),
            only_from: Some(d.address.ip()),
            pool: Some(SharedPool(pool.clone())),
            ..UdpConfig::default()
        })
        .map_err(|source| SwarmSetupError::Video {
            name: d.name.clone(),
            source,
        })?;
        let client = Client::connect(ClientConfig {
            drone: d.address,
            bind: SocketAddr::new(cfg.listen, 0),
            ..cfg.client.clone()
        })
        .map_err(|source| SwarmSetupError::Client {
            name: d.name.clone(),
            source,
        })?;
        links.push(DroneLink {
            video,
            telemetry: hub.telemetry(pos).cloned().expect("a feed per member"),
            state_port: hub.local_addr().port(),
        });
        clients.push(client);
    }
    let names: Vec<String> = swarm.drones.iter().map(|d| d.name.clone()).collect();
    let starts: Vec<_> = swarm.drones.iter().map(|d| d.start).collect();
    let positions = Positions::new(
        &names,
        &starts,
        links.iter().map(|l| Some(l.telemetry.clone())).collect(),
        swarm.safety.min_separation_m,
    );
    let shared = Arc::new(Shared {
        names: names.clone(),
        clients: clients.clone(),
        cancels: (0..n).map(|_| AtomicBool::new(false)).collect(),
        landing_all: AtomicBool::new(false),
        land_all_why: Mutex::new(None),
        landed_by_swarm: (0..n).map(|_| AtomicBool::new(false)).collect(),
        lander_started: (0..n).map(|_| AtomicBool::new(false)).collect(),
        landers: Mutex::new(Vec::new()),
        landing_failed: (0..n).map(|_| AtomicBool::new(false)).collect(),
        events: Mutex::new(Vec::new()),
        policy: swarm.safety.on_drone_failure,
    });
    on_control(SwarmControl {
        shared: shared.clone(),
    });
    let _panic_guard = PanicGuard(&shared);
    let done = AtomicBool::new(false);
    let reports: Vec<DroneReport> = std::thread::scope(|s| {
        // The watcher: Ctrl-C lands everyone at once; swarm events reach the observer.
        s.spawn(|| {
            let mut seen = 0;
            loop {
                if cancel.load(Ordering::SeqCst) {
                    shared.land_all("cancelled (Ctrl-C, SIGTERM, SIGHUP or a land request)");
                }
                let new: Vec<SwarmEvent> = lock(&shared.events)[seen..].to_vec();
                seen += new.len();
                for e in &new {
                    observer.event(e);
                }
                if done.load(Ordering::SeqCst) && lock(&shared.events).len() == seen {
                    break;
                }
                std::thread::sleep(Duration::from_millis(5));
            }
        });
        let handles: Vec<_> = (0..n)
            .map(|i| {
                let (shared, link, positions, pool) = (&shared, &links[i], &positions, &pool);
                let client = clients[i].clone();
                let drone = &swarm.drones[i];
                let video_port = link.video.local_addr().port();
                std::thread::Builder::new()
                    .name(format!("swarm-drone-{i}"))
                    .spawn_scoped(s, move || {
                        let mut tagged = Tagged {
                            drone: i,
                            shared,
                            observer,
                        };
                        let flight = FlightConfig {
                            guard: Some(positions.guard(i)),
                            pool: Some(pool.clone()),
                            start_link: false,
                            ..cfg.flight.clone()
                        };
                        let run = catch_unwind(AssertUnwindSafe(|| {
                            fly_drone(
                                i,
                                swarm,
                                &client,
                                link,
                                video_port,
                                &flight,
                                shared,
                                &mut tagged,
                            )
                        }));
                        let (report, error) = match run {
                            Ok(r) => r,
                            Err(p) => {
                                let why = format!("panic: {}", panic_message(p.as_ref()));
                                (None, Some(why))
                            }
                        };
                        if let Some(e) = &error {
                            shared.failed(i, e);
                        } else if let Some(r) = &report {
                            match &r.outcome {
                                Outcome::Landed => {}
                                o => shared.failed(i, &o.to_string()),
                            }
                        }
                        // Whatever happened, the drone is landed before its thread ends.
                        let landed = client.land_safely();
                        if landed.is_err()
                            || report
                                .as_ref()
                                .is_some_and(|r| matches!(r.outcome, Outcome::LandingFailed { .. }))
                        {
                            shared.landing_failed[i].store(true, Ordering::SeqCst);
                        }
                        DroneReport {
                            name: drone.name.clone(),
                            flight: report,
                            error,
                            video: link.video.stats(),
                            landing_failed: shared.landing_failed[i].load(Ordering::SeqCst),
                        }
                    })
                    .expect("spawning a drone thread")
            })
            .collect();
        let reports = handles
            .into_iter()
            .enumerate()
            .map(|(i, h)| {
                h.join().unwrap_or_else(|_| DroneReport {
                    name: names[i].clone(),
                    flight: None,
                    error: Some("its thread panicked".into()),
                    video: SourceStats::default(),
                    landing_failed: clients[i].landing_failed(),
                })
            })
            .collect();
        for h in lock(&shared.landers).drain(..) {
            let _ = h.join();
        }
        done.store(true, Ordering::SeqCst);
        reports
    });
    let mut reports = reports;
    for (r, c) in reports.iter_mut().zip(&clients) {
        r.landing_failed |= c.landing_failed();
    }
    let land_all = lock(&shared.land_all_why).clone();
    Ok(SwarmReport {
        drones: reports,
        land_all,
        refusals: positions.refusals(),
        elapsed: started.elapsed(),
    })
}

fn dedup(v: &[u16]) -> Vec<u16> {
    let mut out: Vec<u16> = Vec::new();
    for p in v {
        if !out.contains(p) {
            out.push(*p);
        }
    }
    out
}

/// One drone: its link up (SDK mode, SDK 3.0, serial, ports, video settings, `streamon`), then
/// its flight. The flight's report, or why it never flew.
#[allow(clippy::too_many_arguments)]
fn fly_drone(
    i: usize,
    swarm: &Swarm,
    client: &Client,
    link: &DroneLink,
    video_port: u16,
    flight: &FlightConfig,
    shared: &Shared,
    observer: &mut Tagged<'_>,
) -> (Option<FlightReport>, Option<String>) {
    let drone = &swarm.drones[i];
    let cancel = &shared.cancels[i];
    let notice = |text: String| {
        observer
            .observer
            .event(&SwarmEvent::Notice { drone: i, text });
    };
    let started = crate::pilot::flight::interruptible(client, cancel, || {
        client.enter_sdk_mode()?;
        let sdk = client.require_sdk30()?;
        if let Some(sn) = &drone.serial {
            client.require_serial(sn)?;
        }
        client.send(&Command::Port {
            state: u32::from(link.state_port),
            video: u32::from(video_port),
        })?;
        let v = swarm.video;
        if let Some(f) = v.fps {
            client.send(&Command::SetFps(f))?;
        }
        if let Some(b) = v.bitrate {
            client.send(&Command::SetBitrate(b))?;
        }
        if let Some(r) = v.resolution {
            client.send(&Command::SetResolution(r))?;
        }
        client.send(&Command::StreamOn)?;
        Ok(sdk)
    });
    match started {
        Ok(sdk) => notice(format!(
            "SDK {sdk}; state to port {}, video to port {video_port}; streaming",
            link.state_port
        )),
        Err(_) if cancel.load(Ordering::SeqCst) => {
            return (Some(FlightReport::empty(Outcome::Cancelled)), None);
        }
        Err(e) => return (None, Some(e.to_string())),
    }
    let frames = link.video.latest();
    match fly_with_telemetry(
        &drone.mission,
        &frames,
        client,
        &link.telemetry,
        cancel,
        flight,
        observer,
    ) {
        Ok(r) => (Some(r), None),
        Err(e) => (None, Some(e.to_string())),
    }
}

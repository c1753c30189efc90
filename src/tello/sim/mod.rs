//! A Tello on loopback that speaks the real SDK 2.0 protocol, so that the client, the pilot and
//! the whole loop can be run and tested without a drone.
//!
//! - Silent until `command`; then every command from the sender gets `ok` or `error …`, with the
//!   SDK's ranges enforced by the same parser the client uses.
//! - A movement's reply is held until the simulated movement is over (duration from distance
//!   and speed); `rc` gets no reply. Time runs `time_scale` times faster than the wall clock.
//! - State packets about every 100 ms (simulated) to the client's state port, consistent with a
//!   pose model (x, y, z, yaw) that moves, turns and `go` update; a draining battery.
//! - Moves are flown with realistic error ([`drift`], the scenario's `[drift]`): the drone's
//!   true pose (what the camera sees from) parts from its nominal, dead-reckoned pose; both are
//!   in [`SimStatus`] and in the record after every move.
//! - Lands by itself after 15 s (simulated) without a command while airborne; refuses takeoff
//!   with a low battery; `emergency` stops the motors.
//! - Video is a separate component ([`VideoBackend`]): on `streamon` it is started with a
//!   [`CameraFeed`] that reads the current pose; it renders and streams on its own thread.
//! - Everything received and done is kept in a [`Record`].
//!
//! One shared `World` behind a lock, one concern per file: `protocol` (commands, replies,
//! state packets), `flight` (clock, movements, pose, battery, auto-land), [`drift`] (how moves
//! go wrong), [`faults`] (what the scenario asks to go wrong), [`video`] (what the camera
//! streams), [`record`] (what happened).
//! This file holds the configuration, the world and the threads that drive it.

pub mod drift;
pub mod faults;
pub mod fleet;
mod flight;
pub mod pose;
mod protocol;
pub mod record;
pub mod scenario;
pub mod video;

use std::net::{IpAddr, SocketAddr, UdpSocket};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

pub use drift::{DriftSpec, MoveError};
pub use pose::Pose;
pub use record::{Event, EventKind, FlownMove, Record};
pub use scenario::Scenario;
pub use video::{CameraFeed, VideoBackend, VideoContext, VideoStream};

use crate::tello::command::Command;
use drift::Drift;
use faults::{Faults, Stream};
use flight::{Clock, Motion};
use protocol::{Pending, VideoAction};

/// How the simulator listens and how fast its clock runs.
#[derive(Clone)]
pub struct SimConfig {
    /// Address to listen on; keep it on loopback.
    pub bind: IpAddr,
    /// Command port (8889 like the drone; 0 = any free port, for tests).
    pub command_port: u16,
    /// Port on the client's host that state packets go to.
    pub state_port: u16,
    /// Port on the client's host that video goes to.
    pub video_port: u16,
    /// Simulated seconds per wall-clock second (10 = ten times faster).
    pub time_scale: f64,
    /// State packet period (simulated).
    pub state_interval: Duration,
    /// Auto-land after this long without a command while airborne (simulated).
    pub auto_land_after: Duration,
    /// Video frames per second (simulated clock).
    pub fps: u32,
    /// Renders and streams the camera on `streamon`; `None` = no video (streamon still `ok`).
    pub video: Option<Arc<dyn VideoBackend>>,
    /// The SDK the firmware speaks, as `sdk?` answers it: 30 (an EDU with SDK 3.0, which also
    /// takes `port`, `setfps`, `setbitrate` and `setresolution`) or 20 (those four are answered
    /// `unknown command`, as older firmware does).
    pub sdk_version: u32,
    /// What `sn?` answers.
    pub serial: String,
}

impl std::fmt::Debug for SimConfig {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SimConfig")
            .field("bind", &self.bind)
            .field("command_port", &self.command_port)
            .field("state_port", &self.state_port)
            .field("video_port", &self.video_port)
            .field("time_scale", &self.time_scale)
            .field("state_interval", &self.state_interval)
            .field("auto_land_after", &self.auto_land_after)
            .field("fps", &self.fps)
            .field("video", &self.video.is_some())
            .field("sdk_version", &self.sdk_version)
            .field("serial", &self.serial)
            .finish()
    }
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            bind: IpAddr::from([127, 0, 0, 1]),
            command_port: 8889,
            state_port: 8890,
            video_port: 11111,
            time_scale: 1.0,
            state_interval: Duration::from_millis(100),
            auto_land_after: Duration::from_secs(15),
            fps: 30,
            video: None,
            sdk_version: 30,
            serial: DEFAULT_SERIAL.into(),
        }
    }
}

/// What a simulated drone answers to `sn?` unless told otherwise.
pub const DEFAULT_SERIAL: &str = "0TQHOPDRONESIM";

impl SimConfig {
    /// Loopback, any free command port, the given clock speed: what tests want.
    pub fn for_tests(time_scale: f64, state_port: u16) -> SimConfig {
        SimConfig {
            command_port: 0,
            state_port,
            time_scale,
            ..Default::default()
        }
    }
}

/// The simulator could not start.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// A port could not be bound.
    #[error("cannot listen on {addr}: {source} (is a Tello app or another simulator using the port? Choose another with --port)")]
    Bind {
        /// The address asked for.
        addr: SocketAddr,
        /// What the OS said.
        #[source]
        source: std::io::Error,
    },
    /// Settings that cannot work together; says which.
    #[error("simulator configuration: {0}")]
    Config(String),
    /// The scenario is unusable.
    #[error(transparent)]
    Scenario(#[from] scenario::ScenarioError),
}

/// A snapshot of the simulated drone.
#[derive(Debug, Clone, PartialEq)]
pub struct SimStatus {
    /// Where the drone really is (what the camera renders from).
    pub pose: Pose,
    /// Where dead reckoning of the commands puts it (equal to `pose` with drift off).
    pub nominal: Pose,
    /// Battery charge, percent (it drains with flight time).
    pub battery: f64,
    /// Whether `command` has been received.
    pub sdk_mode: bool,
    /// Whether the motors run.
    pub motors_on: bool,
    /// Whether it is in the air.
    pub flying: bool,
    /// Whether a movement is under way.
    pub moving: bool,
    /// Whether video is streaming.
    pub streaming: bool,
    /// The speed set for straight moves, cm/s.
    pub speed_cm_s: u32,
    /// Simulated seconds since the start.
    pub sim_time: f64,
}

/// The simulated drone and its link, shared by the command, state and video threads.
struct World {
    clock: Clock,
    scenario: Arc<Scenario>,
    auto_land_after: f64,
    sdk: bool,
    client: Option<SocketAddr>,
    motors_on: bool,
    flying: bool,
    /// The true pose when no movement runs.
    pose: Pose,
    /// The nominal (dead-reckoned) pose when no movement runs.
    nominal: Pose,
    motion: Option<Motion>,
    rc: [i32; 4],
    battery: f64,
    speed_cm_s: u32,
    last_activity: f64,
    last_tick: f64,
    motor_time: f64,
    streaming: bool,
    record: Record,
    /// Movements completed so far (for markers shown in turn).
    completed: Vec<Command>,
    pending: Vec<Pending>,
    /// Faults on command replies.
    faults: Faults,
    /// Errors of the moves.
    drift: Drift,
    /// `land` commands refused so far (the `refuse_land` fault).
    lands_refused: u32,
    /// Whether the `takeoff_error_but_rises` fault has answered its take-off.
    takeoff_misanswered: bool,
    /// Ports on the client's host that state and video go to (SDK 3.0 `port` changes them).
    state_port: u16,
    video_port: u16,
    /// The camera's frame rate (`setfps` changes it for the next `streamon`).
    video_fps: u32,
    /// `setresolution`'s picture size and `setbitrate`'s rate (bit/s), for the next `streamon`.
    video_size: Option<(u32, u32)>,
    video_bitrate_bps: Option<u32>,
    sdk_version: u32,
    serial: String,
}

fn lock(w: &Mutex<World>) -> MutexGuard<'_, World> {
    w.lock().unwrap_or_else(|p| p.into_inner())
}

impl World {
    fn log(&mut self, kind: EventKind) {
        let t = self.clock.now();
        self.record.events.push(Event { t, kind });
    }
}

fn status_of(world: &Mutex<World>) -> SimStatus {
    let w = lock(world);
    let now = w.clock.now();
    SimStatus {
        pose: w.pose_at(now).wrapped(),
        nominal: w.nominal_at(now).wrapped(),
        battery: w.battery,
        sdk_mode: w.sdk,
        motors_on: w.motors_on,
        flying: w.flying,
        moving: w.motion.is_some(),
        streaming: w.streaming,
        speed_cm_s: w.speed_cm_s,
        sim_time: now,
    }
}

/// Reads a simulator's status from another thread ([`Simulator::status_feed`]).
#[derive(Clone)]
pub struct StatusFeed {
    world: Arc<Mutex<World>>,
}

impl StatusFeed {
    /// As [`Simulator::status`].
    pub fn status(&self) -> SimStatus {
        status_of(&self.world)
    }
}

/// A running simulator. Dropping it stops its threads.
pub struct Simulator {
    world: Arc<Mutex<World>>,
    command_addr: SocketAddr,
    stop: Arc<AtomicBool>,
    threads: Vec<JoinHandle<()>>,
}

impl Simulator {
    /// Binds the command port and starts the command and state threads.
    pub fn start(cfg: SimConfig, scenario: Scenario) -> Result<Simulator, SimError> {
        if !(cfg.time_scale.is_finite() && cfg.time_scale > 0.0) {
            return Err(SimError::Config(format!(
                "time scale must be a positive number, got {}",
                cfg.time_scale
            )));
        }
        if cfg.fps == 0 || cfg.fps > 120 {
            return Err(SimError::Config(format!(
                "frame rate must be 1..=120, got {}",
                cfg.fps
            )));
        }
        scenario.validate()?;
        if !cfg.bind.is_loopback() {
            tracing::warn!(
                "simulator bound to {} (not loopback): other machines can fly it",
                cfg.bind
            );
        }
        let addr = SocketAddr::new(cfg.bind, cfg.command_port);
        let bind_err = |source| SimError::Bind { addr, source };
        let socket = UdpSocket::bind(addr).map_err(bind_err)?;
        socket
            .set_read_timeout(Some(Duration::from_millis(2)))
            .map_err(bind_err)?;
        let command_addr = socket.local_addr().map_err(bind_err)?;
        let state_socket = UdpSocket::bind(SocketAddr::new(cfg.bind, 0)).map_err(bind_err)?;

        let scenario = Arc::new(scenario);
        let clock = Clock {
            start: Instant::now(),
            scale: cfg.time_scale,
        };
        let world = Arc::new(Mutex::new(World {
            clock,
            scenario: scenario.clone(),
            auto_land_after: cfg.auto_land_after.as_secs_f64(),
            sdk: false,
            client: None,
            motors_on: false,
            flying: false,
            pose: scenario.drone.start,
            nominal: scenario.drone.start,
            motion: None,
            rc: [0; 4],
            battery: scenario.drone.battery,
            speed_cm_s: 100,
            last_activity: 0.0,
            last_tick: 0.0,
            motor_time: 0.0,
            streaming: false,
            record: Record::default(),
            completed: Vec::new(),
            pending: Vec::new(),
            faults: Faults::new(&scenario.faults, scenario.seed, Stream::Replies),
            drift: Drift::new(&scenario.drift, scenario.seed),
            lands_refused: 0,
            takeoff_misanswered: false,
            state_port: cfg.state_port,
            video_port: cfg.video_port,
            video_fps: cfg.fps,
            video_size: None,
            video_bitrate_bps: None,
            sdk_version: cfg.sdk_version,
            serial: cfg.serial.clone(),
        }));
        {
            let mut w = lock(&world);
            if !w.drift.spec().is_off() {
                let bias = w.drift.bias();
                w.log(EventKind::DriftBias { bias });
            }
        }
        let stop = Arc::new(AtomicBool::new(false));

        let w = world.clone();
        let s = stop.clone();
        let c = cfg.clone();
        let cmd_thread = std::thread::Builder::new()
            .name("sim-command".into())
            .spawn(move || command_loop(socket, w, s, c))
            .map_err(bind_err)?;
        let w = world.clone();
        let s = stop.clone();
        let c = cfg.clone();
        let state_thread = std::thread::Builder::new()
            .name("sim-state".into())
            .spawn(move || state_loop(state_socket, w, s, c))
            .map_err(bind_err)?;
        tracing::info!("simulated Tello listening on {command_addr}");
        Ok(Simulator {
            world,
            command_addr,
            stop,
            threads: vec![cmd_thread, state_thread],
        })
    }

    /// Where to send commands.
    pub fn command_addr(&self) -> SocketAddr {
        self.command_addr
    }

    /// A copy of everything recorded so far.
    pub fn record(&self) -> Record {
        lock(&self.world).record.clone()
    }

    /// The drone's state now: what the view's telemetry and the tests read.
    pub fn status(&self) -> SimStatus {
        status_of(&self.world)
    }

    /// Where the drone really is now: what the camera sees from, drift and all.
    pub fn true_pose(&self) -> Pose {
        self.status().pose
    }

    /// Where dead reckoning of the commands puts the drone now.
    pub fn nominal_pose(&self) -> Pose {
        self.status().nominal
    }

    /// A handle that reads [`Simulator::status`] from another thread (the fleet's separation
    /// sampler) without owning the simulator.
    pub fn status_feed(&self) -> StatusFeed {
        StatusFeed {
            world: self.world.clone(),
        }
    }

    /// Sets the battery (%), e.g. to test the low-battery paths.
    pub fn set_battery(&self, percent: f64) {
        lock(&self.world).battery = percent.clamp(0.0, 100.0);
    }

    /// The camera's view of the world, for a video component started outside `streamon`.
    pub fn camera_feed(&self) -> CameraFeed {
        CameraFeed::new(self.world.clone())
    }

    /// Polls `status` until `pred` holds or `timeout` (wall clock) passes.
    pub fn wait_until(&self, timeout: Duration, pred: impl Fn(&SimStatus) -> bool) -> bool {
        let deadline = Instant::now() + timeout;
        loop {
            if pred(&self.status()) {
                return true;
            }
            if Instant::now() >= deadline {
                return false;
            }
            std::thread::sleep(Duration::from_millis(2));
        }
    }

    /// Stops the threads and returns the record, which ends with where the drone is and
    /// where it should be ([`EventKind::Finished`]).
    pub fn shutdown(mut self) -> Record {
        self.stop_threads();
        let mut w = lock(&self.world);
        let now = w.clock.now();
        let (pose, nominal) = (w.pose_at(now).wrapped(), w.nominal_at(now).wrapped());
        w.log(EventKind::Finished { pose, nominal });
        w.record.clone()
    }

    fn stop_threads(&mut self) {
        self.stop.store(true, Ordering::SeqCst);
        for t in self.threads.drain(..) {
            let _ = t.join();
        }
    }
}

impl Drop for Simulator {
    fn drop(&mut self) {
        self.stop_threads();
    }
}

fn command_loop(
    socket: UdpSocket,
    world: Arc<Mutex<World>>,
    stop: Arc<AtomicBool>,
    cfg: SimConfig,
) {
    let mut buf = [0u8; 2048];
    let mut video: Option<Box<dyn VideoStream>> = None;
    while !stop.load(Ordering::SeqCst) {
        let received = match socket.recv_from(&mut buf) {
            Ok((n, from)) => Some((String::from_utf8_lossy(&buf[..n]).to_string(), from)),
            Err(_) => None,
        };
        let action = {
            let mut w = lock(&world);
            let action = match received {
                Some((text, from)) => w.handle(&text, from),
                None => {
                    let now = w.clock.now();
                    w.advance(now);
                    VideoAction::None
                }
            };
            w.send_due(&socket);
            action
        };
        // Outside the lock: the video thread reads the pose through it.
        match action {
            VideoAction::None => {}
            VideoAction::Stop => video = None,
            VideoAction::Start(client) => video = video::start_stream(&cfg, &world, client),
        }
    }
    drop(video);
}

fn state_loop(socket: UdpSocket, world: Arc<Mutex<World>>, stop: Arc<AtomicBool>, cfg: SimConfig) {
    let (period, mut faults) = {
        let w = lock(&world);
        (
            w.clock
                .real(cfg.state_interval)
                .max(Duration::from_millis(1)),
            Faults::new(&w.scenario.faults, w.scenario.seed, Stream::State),
        )
    };
    let latency = faults.latency();
    let mut queue: std::collections::VecDeque<(Instant, SocketAddr, String)> = Default::default();
    let mut next = Instant::now();
    while !stop.load(Ordering::SeqCst) {
        let now = Instant::now();
        if now >= next {
            next += period;
            if next < now {
                next = now + period;
            }
            let packet = {
                let mut w = lock(&world);
                let t = w.clock.now();
                w.advance(t);
                let stalled = faults::FaultSpec::stalled(&w.scenario.faults.state_stalls, t);
                match (w.sdk && !stalled, w.client) {
                    (true, Some(c)) => {
                        Some((SocketAddr::new(c.ip(), w.state_port), w.state(t).to_wire()))
                    }
                    _ => None,
                }
            };
            if let Some((to, text)) = packet {
                if !faults.lose_datagram() {
                    queue.push_back((now + latency, to, text));
                }
            }
        }
        while queue
            .front()
            .is_some_and(|(due, _, _)| *due <= Instant::now())
        {
            if let Some((_, to, text)) = queue.pop_front() {
                if let Err(e) = socket.send_to(text.as_bytes(), to) {
                    tracing::debug!("sim: state to {to}: {e}");
                }
            }
        }
        let wake = queue
            .front()
            .map(|(d, _, _)| (*d).min(next))
            .unwrap_or(next);
        let sleep = wake
            .saturating_duration_since(Instant::now())
            .min(Duration::from_millis(20));
        std::thread::sleep(sleep);
    }
}

//! A Tello on loopback that speaks the real SDK 2.0 protocol, so that the client, the pilot and
//! the whole loop can be run and tested without a drone.
//!
//! - Silent until `command`; then every command from the sender gets `ok` or `error …`, with the
//!   SDK's ranges enforced by the same parser the client uses.
//! - A movement's reply is held until the simulated movement is over (duration from distance
//!   and speed); `rc` gets no reply. Time runs `time_scale` times faster than the wall clock.
//! - State packets about every 100 ms (simulated) to the client's state port, consistent with a
//!   pose model (x, y, z, yaw) that moves, turns and `go` update; a draining battery.
//! - Lands by itself after 15 s (simulated) without a command while airborne; refuses takeoff
//!   with a low battery; `emergency` stops the motors.
//! - Video is a separate component ([`VideoBackend`]): on `streamon` it is started with a
//!   [`CameraFeed`] that reads the current pose; it renders and streams on its own thread.
//! - Everything received and done is kept in a [`Record`].

pub mod pose;
pub mod record;
pub mod scenario;

use std::net::{IpAddr, SocketAddr, UdpSocket};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

pub use pose::Pose;
pub use record::{Event, EventKind, Record};
pub use scenario::Scenario;

use super::command::{parse_unchecked, Command, CommandError, Direction, Query};
use super::state::State;
use pose::{path_for, wrap_deg, Path};

/// Lowest height a move may go down to (m).
const MIN_HEIGHT_M: f64 = 0.2;
/// Highest height (m); the Tello's limit is about 30 m.
const MAX_HEIGHT_M: f64 = 30.0;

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
        }
    }
}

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
    #[error("cannot listen on {addr}: {source} (is a Tello app or another simulator using the port? Choose another with --port)")]
    Bind {
        addr: SocketAddr,
        #[source]
        source: std::io::Error,
    },
    #[error("simulator configuration: {0}")]
    Config(String),
    #[error(transparent)]
    Scenario(#[from] scenario::ScenarioError),
}

/// Starts the camera stream on `streamon`. Implemented by the video module's streamer; tests can
/// plug in their own.
pub trait VideoBackend: Send + Sync {
    fn start(&self, ctx: VideoContext) -> Result<Box<dyn VideoStream>, String>;
}

/// A running stream; dropping it stops the stream (and must not wait on the simulator's lock).
pub trait VideoStream: Send {}

/// What a video stream needs: where to send, what the camera sees, how fast.
#[derive(Clone)]
pub struct VideoContext {
    /// The client's video address (its IP, port 11111 by default).
    pub dest: SocketAddr,
    /// Local address to send from.
    pub bind: IpAddr,
    pub feed: CameraFeed,
    pub scenario: Arc<Scenario>,
    pub fps: u32,
    pub time_scale: f64,
}

/// Reads the simulated drone's current pose (for the camera).
#[derive(Clone)]
pub struct CameraFeed {
    world: Arc<Mutex<World>>,
}

impl CameraFeed {
    /// The camera's pose now (the camera looks along the drone's heading).
    pub fn pose(&self) -> Pose {
        let w = lock(&self.world);
        w.pose_at(w.clock.now()).wrapped()
    }

    /// Simulated seconds since the start.
    pub fn sim_time(&self) -> f64 {
        lock(&self.world).clock.now()
    }
}

/// A snapshot of the simulated drone.
#[derive(Debug, Clone, PartialEq)]
pub struct SimStatus {
    pub pose: Pose,
    pub battery: f64,
    pub sdk_mode: bool,
    pub motors_on: bool,
    pub flying: bool,
    pub moving: bool,
    pub streaming: bool,
    pub speed_cm_s: u32,
    /// Simulated seconds since the start.
    pub sim_time: f64,
}

#[derive(Clone, Copy)]
struct Clock {
    start: Instant,
    scale: f64,
}

impl Clock {
    fn now(&self) -> f64 {
        self.start.elapsed().as_secs_f64() * self.scale
    }
    fn real(&self, sim: Duration) -> Duration {
        sim.div_f64(self.scale)
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum MotionKind {
    Takeoff,
    Land,
    Move,
}

struct Motion {
    kind: MotionKind,
    text: String,
    path: Path,
    start: f64,
    duration: f64,
    reply_to: Option<SocketAddr>,
}

impl Motion {
    fn pose_at(&self, now: f64) -> Pose {
        let f = if self.duration > 0.0 {
            (now - self.start) / self.duration
        } else {
            1.0
        };
        self.path.at(f)
    }
}

struct Pending {
    due: Instant,
    to: SocketAddr,
    text: String,
}

enum VideoAction {
    None,
    Start(SocketAddr),
    Stop,
}

struct World {
    clock: Clock,
    scenario: Arc<Scenario>,
    auto_land_after: f64,
    sdk: bool,
    client: Option<SocketAddr>,
    motors_on: bool,
    flying: bool,
    pose: Pose,
    motion: Option<Motion>,
    rc: [i32; 4],
    battery: f64,
    speed_cm_s: u32,
    last_activity: f64,
    last_tick: f64,
    motor_time: f64,
    streaming: bool,
    record: Record,
    pending: Vec<Pending>,
    rng: ChaCha8Rng,
}

fn lock(w: &Mutex<World>) -> MutexGuard<'_, World> {
    w.lock().unwrap_or_else(|p| p.into_inner())
}

impl World {
    fn log(&mut self, kind: EventKind) {
        let t = self.clock.now();
        self.record.events.push(Event { t, kind });
    }

    fn pose_at(&self, now: f64) -> Pose {
        match &self.motion {
            Some(m) => m.pose_at(now),
            None => self.pose,
        }
    }

    /// Queues a reply, with the scenario's faults.
    fn reply(&mut self, to: SocketAddr, text: &str) {
        let f = self.scenario.faults.clone();
        if f.reply_drop > 0.0 && self.rng.random::<f64>() < f.reply_drop {
            self.log(EventKind::ReplyDropped {
                to,
                text: text.to_string(),
            });
            return;
        }
        let mut delay = Duration::from_millis(f.latency_ms);
        if f.reply_delay_rate > 0.0 && self.rng.random::<f64>() < f.reply_delay_rate {
            delay += Duration::from_millis(f.reply_delay_ms);
        }
        self.pending.push(Pending {
            due: Instant::now() + delay,
            to,
            text: text.to_string(),
        });
    }

    fn send_due(&mut self, socket: &UdpSocket) {
        if self.pending.is_empty() {
            return;
        }
        let now = Instant::now();
        let mut i = 0;
        while i < self.pending.len() {
            if self.pending[i].due <= now {
                let p = self.pending.remove(i);
                match socket.send_to(p.text.as_bytes(), p.to) {
                    Ok(_) => self.log(EventKind::Replied {
                        to: p.to,
                        text: p.text,
                    }),
                    Err(e) => tracing::warn!("sim: reply to {}: {e}", p.to),
                }
            } else {
                i += 1;
            }
        }
    }

    /// Moves the clock on: finishes movements, drains the battery, auto-lands.
    fn advance(&mut self, now: f64) {
        let dt = (now - self.last_tick).max(0.0);
        self.last_tick = now;
        let d = &self.scenario.drone;
        if self.motors_on {
            self.battery -= d.drain_flying_per_min / 60.0 * dt;
            self.motor_time += dt;
        } else if self.sdk {
            self.battery -= d.drain_idle_per_min / 60.0 * dt;
        }
        self.battery = self.battery.max(0.0);

        if let Some(m) = &self.motion {
            if now >= m.start + m.duration {
                self.finish_motion(true);
                self.last_activity = now;
            }
        } else if self.flying && self.rc != [0; 4] {
            // Sticks at 100 = 1 m/s and 100°/s.
            let [a, b, c, yaw] = self.rc.map(|v| v as f64 / 100.0);
            let mut p = self.pose.moved(b * dt, a * dt, c * dt);
            p.z = p.z.clamp(MIN_HEIGHT_M, MAX_HEIGHT_M);
            self.pose = p.turned(yaw * 100.0 * dt).wrapped();
        }

        let landing = self
            .motion
            .as_ref()
            .is_some_and(|m| m.kind == MotionKind::Land);
        if self.flying && !landing {
            if self.battery <= 0.0 {
                self.log(EventKind::AutoLand {
                    reason: "battery empty".into(),
                });
                self.start_land(now, None, "land (battery empty)".into());
            } else if self.motion.is_none() && now - self.last_activity >= self.auto_land_after {
                self.log(EventKind::AutoLand {
                    reason: format!(
                        "no command for {:.0} s while airborne",
                        self.auto_land_after
                    ),
                });
                self.start_land(now, None, "land (auto)".into());
            }
        }
    }

    fn finish_motion(&mut self, completed: bool) {
        let Some(m) = self.motion.take() else { return };
        let now = self.clock.now();
        let pose = if completed {
            m.path.end()
        } else {
            m.pose_at(now)
        }
        .wrapped();
        self.pose = pose;
        self.log(EventKind::MotionDone {
            command: m.text.clone(),
            pose,
            completed,
        });
        match m.kind {
            MotionKind::Takeoff => {
                self.flying = true;
                self.log(EventKind::TookOff { pose });
            }
            MotionKind::Land if completed => {
                self.flying = false;
                self.motors_on = false;
                self.log(EventKind::Landed { pose });
            }
            _ => {}
        }
        if completed {
            if let Some(to) = m.reply_to {
                self.reply(to, "ok");
            }
        }
    }

    fn start_motion(
        &mut self,
        kind: MotionKind,
        text: String,
        path: Path,
        duration: Duration,
        reply_to: Option<SocketAddr>,
    ) {
        let now = self.clock.now();
        let from = self.pose_at(now);
        self.log(EventKind::MotionStarted {
            command: text.clone(),
            from,
            to: path.end().wrapped(),
            duration_s: duration.as_secs_f64(),
        });
        self.rc = [0; 4];
        self.motion = Some(Motion {
            kind,
            text,
            path,
            start: now,
            duration: duration.as_secs_f64(),
            reply_to,
        });
    }

    fn start_land(&mut self, now: f64, reply_to: Option<SocketAddr>, text: String) {
        let from = self.pose_at(now);
        if self.motion.is_some() {
            self.pose = from;
            self.motion = None;
        }
        let path = path_for(&Command::Land, from, 0.0).expect("land has a path");
        // About 0.5 m/s down, at least a second.
        let secs = (from.z / 0.5).max(1.0);
        self.start_motion(
            MotionKind::Land,
            text,
            path,
            Duration::from_secs_f64(secs),
            reply_to,
        );
    }

    fn emergency(&mut self) {
        let now = self.clock.now();
        let mut pose = self.pose_at(now);
        self.motion = None;
        pose.z = 0.0;
        self.pose = pose;
        self.motors_on = false;
        self.flying = false;
        self.rc = [0; 4];
        self.log(EventKind::Emergency { pose });
    }

    fn state(&self, now: f64) -> State {
        let pose = self.pose_at(now);
        // Velocity from the pose 0.1 s ago (in the body frame).
        let (vf, vr, vu) = match &self.motion {
            Some(m) => {
                let before = m.pose_at(now - 0.1);
                let ((fx, fy), (rx, ry)) = pose.axes();
                let (dx, dy, dz) = (pose.x - before.x, pose.y - before.y, pose.z - before.z);
                (
                    (dx * fx + dy * fy) / 0.1,
                    (dx * rx + dy * ry) / 0.1,
                    dz / 0.1,
                )
            }
            None if self.flying => {
                let [a, b, c, _] = self.rc.map(|v| v as f64 / 100.0);
                (b, a, c)
            }
            None => (0.0, 0.0, 0.0),
        };
        let dm = |v: f64| (v * 10.0).round() as i32;
        let tilt = |v: f64| (v * 10.0).clamp(-20.0, 20.0).round() as i32;
        let h = (pose.z * 100.0).round() as i32;
        let start_yaw = self.scenario.drone.start.yaw_deg;
        let templ = 50 + (self.motor_time / 20.0).min(30.0) as i32;
        State {
            mid: Some(-1),
            x: Some(0),
            y: Some(0),
            z: Some(0),
            mpry: Some([0, 0, 0]),
            pitch: Some(-tilt(vf)),
            roll: Some(tilt(vr)),
            yaw: Some(wrap_deg(pose.yaw_deg - start_yaw).round() as i32),
            vgx: Some(dm(vf)),
            vgy: Some(dm(vr)),
            vgz: Some(dm(vu)),
            templ: Some(templ),
            temph: Some(templ + 3),
            tof: Some(if h < 10 { 10 } else { h }),
            h: Some(h),
            bat: Some(self.battery.ceil() as i32),
            baro: Some((100.0 + pose.z) as f32),
            time: Some(self.motor_time.floor() as i32),
            agx: Some(0.0),
            agy: Some(0.0),
            agz: Some(-1000.0),
            ..State::default()
        }
    }

    fn read_value(&self, q: Query, now: f64) -> String {
        let s = self.state(now);
        let v = |x: Option<i32>| x.unwrap_or(0);
        match q {
            Query::Speed => format!("{:.1}", self.speed_cm_s as f64),
            Query::Battery => v(s.bat).to_string(),
            Query::Time => format!("{}s", v(s.time)),
            Query::Wifi => "90".into(),
            Query::Sdk => "20".into(),
            Query::Sn => "0TQHOPDRONESIM".into(),
            Query::Height => format!("{}dm", v(s.h) / 10),
            Query::Temp => format!("{}~{}C", v(s.templ), v(s.temph)),
            Query::Attitude => format!("pitch:{};roll:{};yaw:{};", v(s.pitch), v(s.roll), v(s.yaw)),
            Query::Baro => format!("{:.2}", s.baro.unwrap_or(0.0)),
            Query::Acceleration => "agx:0.00;agy:0.00;agz:-1000.00;".into(),
            Query::Tof => format!("{}mm", v(s.tof) * 10),
        }
    }

    /// Handles one datagram on the command port.
    fn handle(&mut self, text: &str, from: SocketAddr) -> VideoAction {
        let now = self.clock.now();
        self.advance(now);
        let text = text.trim_matches(|c: char| c.is_whitespace() || c == '\0');
        if !self.sdk {
            if text.eq_ignore_ascii_case("command") {
                self.sdk = true;
                self.client = Some(from);
                self.log(EventKind::Received {
                    from,
                    text: text.to_string(),
                });
                self.last_activity = now;
                self.reply(from, "ok");
            } else {
                self.log(EventKind::Ignored {
                    from,
                    text: text.to_string(),
                });
            }
            return VideoAction::None;
        }
        self.log(EventKind::Received {
            from,
            text: text.to_string(),
        });
        self.client = Some(from);
        self.last_activity = now;

        let cmd = match parse_unchecked(text) {
            Ok(c) => c,
            Err(CommandError::Unknown(_)) | Err(CommandError::Empty) => {
                self.reply(from, &format!("error unknown command: {text}"));
                return VideoAction::None;
            }
            Err(e) => {
                self.reply(from, &format!("error {e}"));
                return VideoAction::None;
            }
        };
        if let Err(e) = cmd.validate() {
            self.reply(from, &format!("error out of range: {e}"));
            return VideoAction::None;
        }

        // While a movement runs, only stop, emergency, reads and rc are taken.
        if self.motion.is_some() {
            match cmd {
                Command::Emergency | Command::Stop | Command::Read(_) | Command::Rc { .. } => {}
                _ => {
                    let busy = self
                        .motion
                        .as_ref()
                        .map(|m| m.text.clone())
                        .unwrap_or_default();
                    self.reply(from, &format!("error Not joystick (busy with '{busy}')"));
                    return VideoAction::None;
                }
            }
        }

        let d = self.scenario.drone.clone();
        match &cmd {
            Command::Command => self.reply(from, "ok"),
            Command::Takeoff => {
                if self.motors_on {
                    self.reply(from, "error already flying");
                } else if self.battery < d.min_takeoff_battery {
                    self.reply(from, "error Motor stop");
                } else {
                    self.motors_on = true;
                    let from_pose = self.pose_at(now);
                    let path = path_for(&cmd, from_pose, d.takeoff_height_m).expect("path");
                    let dur = cmd.expected_duration(self.speed_cm_s);
                    self.start_motion(MotionKind::Takeoff, text.to_string(), path, dur, Some(from));
                }
            }
            Command::Land => {
                if !self.flying {
                    self.reply(from, "error Motor stop");
                } else {
                    self.start_land(now, Some(from), text.to_string());
                }
            }
            Command::Emergency => {
                self.emergency();
                self.reply(from, "ok");
            }
            Command::Stop => {
                // The held reply of the cut-short movement is never sent.
                self.finish_motion(false);
                self.rc = [0; 4];
                self.reply(from, "ok");
            }
            Command::Move(..)
            | Command::Cw(_)
            | Command::Ccw(_)
            | Command::Flip(_)
            | Command::Go { .. }
            | Command::Curve { .. }
            | Command::Jump { .. } => {
                if !self.flying {
                    self.reply(from, "error Motor stop");
                    return VideoAction::None;
                }
                let pad = matches!(
                    cmd,
                    Command::Go { mid: Some(_), .. }
                        | Command::Curve { mid: Some(_), .. }
                        | Command::Jump { .. }
                );
                if pad {
                    self.reply(from, "error No mission pad detected");
                    return VideoAction::None;
                }
                if matches!(cmd, Command::Flip(_)) && self.battery < d.min_flip_battery {
                    self.reply(from, "error Battery too low to flip");
                    return VideoAction::None;
                }
                let from_pose = self.pose_at(now);
                let path = path_for(&cmd, from_pose, d.takeoff_height_m).expect("moves have paths");
                let end = path.end();
                if matches!(
                    cmd,
                    Command::Move(Direction::Down, _) | Command::Go { .. } | Command::Curve { .. }
                ) && end.z < MIN_HEIGHT_M
                {
                    self.reply(from, "error Out of range: too low");
                    return VideoAction::None;
                }
                if end.z > MAX_HEIGHT_M {
                    self.reply(from, "error Out of range: too high");
                    return VideoAction::None;
                }
                let dur = cmd.expected_duration(self.speed_cm_s);
                self.start_motion(MotionKind::Move, text.to_string(), path, dur, Some(from));
            }
            Command::Speed(s) => {
                self.speed_cm_s = *s;
                self.reply(from, "ok");
            }
            Command::Rc { a, b, c, d } => {
                if self.flying && self.motion.is_none() {
                    self.rc = [*a, *b, *c, *d];
                }
            }
            Command::StreamOn => {
                let was = self.streaming;
                self.streaming = true;
                self.reply(from, "ok");
                if !was {
                    return VideoAction::Start(from);
                }
            }
            Command::StreamOff => {
                let was = self.streaming;
                self.streaming = false;
                self.reply(from, "ok");
                if was {
                    self.log(EventKind::StreamOff);
                    return VideoAction::Stop;
                }
            }
            Command::Mon
            | Command::Moff
            | Command::MDirection(_)
            | Command::Wifi { .. }
            | Command::Ap { .. } => self.reply(from, "ok"),
            Command::Read(q) => {
                let v = self.read_value(*q, now);
                self.reply(from, &v);
            }
        }
        VideoAction::None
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
            motion: None,
            rc: [0; 4],
            battery: scenario.drone.battery,
            speed_cm_s: 100,
            last_activity: 0.0,
            last_tick: 0.0,
            motor_time: 0.0,
            streaming: false,
            record: Record::default(),
            pending: Vec::new(),
            rng: ChaCha8Rng::seed_from_u64(scenario.seed),
        }));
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

    pub fn status(&self) -> SimStatus {
        let w = lock(&self.world);
        let now = w.clock.now();
        SimStatus {
            pose: w.pose_at(now).wrapped(),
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

    /// Sets the battery (%), e.g. to test the low-battery paths.
    pub fn set_battery(&self, percent: f64) {
        lock(&self.world).battery = percent.clamp(0.0, 100.0);
    }

    /// The camera's view of the world, for a video component started outside `streamon`.
    pub fn camera_feed(&self) -> CameraFeed {
        CameraFeed {
            world: self.world.clone(),
        }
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

    /// Stops the threads and returns the record.
    pub fn shutdown(mut self) -> Record {
        self.stop_threads();
        self.record()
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
            VideoAction::Start(client) => {
                let dest = SocketAddr::new(client.ip(), cfg.video_port);
                let Some(backend) = &cfg.video else {
                    lock(&world).log(EventKind::StreamOn { to: dest });
                    continue;
                };
                let ctx = VideoContext {
                    dest,
                    bind: cfg.bind,
                    feed: CameraFeed {
                        world: world.clone(),
                    },
                    scenario: lock(&world).scenario.clone(),
                    fps: cfg.fps,
                    time_scale: cfg.time_scale,
                };
                match backend.start(ctx) {
                    Ok(s) => {
                        video = Some(s);
                        lock(&world).log(EventKind::StreamOn { to: dest });
                    }
                    Err(message) => {
                        tracing::warn!("sim: video: {message}");
                        lock(&world).log(EventKind::VideoError { message });
                    }
                }
            }
        }
    }
    drop(video);
}

fn state_loop(socket: UdpSocket, world: Arc<Mutex<World>>, stop: Arc<AtomicBool>, cfg: SimConfig) {
    let (period, faults, seed) = {
        let w = lock(&world);
        (
            w.clock
                .real(cfg.state_interval)
                .max(Duration::from_millis(1)),
            w.scenario.faults.clone(),
            w.scenario.seed,
        )
    };
    let mut rng = ChaCha8Rng::seed_from_u64(seed.wrapping_add(1));
    let latency = Duration::from_millis(faults.latency_ms);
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
                match (w.sdk, w.client) {
                    (true, Some(c)) => Some((
                        SocketAddr::new(c.ip(), cfg.state_port),
                        w.state(t).to_wire(),
                    )),
                    _ => None,
                }
            };
            if let Some((to, text)) = packet {
                if !(faults.loss > 0.0 && rng.random::<f64>() < faults.loss) {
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

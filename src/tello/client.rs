//! The SDK client: one UDP socket, one command in flight, replies matched with care.
//!
//! Replies carry no request id, so a late `ok` of a timed-out command looks exactly like the
//! answer to the next one. The client therefore keeps one command in flight and remembers every
//! command whose reply may still arrive (a timed-out or abandoned command, the extra attempts of
//! a retried read or setting): a reply that such a command could have caused is taken as its
//! late answer, oldest first, and before a new command is sent the client waits until no
//! remembered reply could be mistaken for its answer. A reply is accepted only if its kind fits
//! the command ([`Reply::fits`]). The socket is `connect()`ed to the drone, so the system drops
//! datagrams from anyone else. Movements are never re-sent: a timeout is reported instead of
//! risking a second move (the Python client re-sends on timeout).
//!
//! With telemetry attached ([`Client::attach_telemetry`]) a move whose reply has not come while
//! the drone shows no motion for `lost_move_after` (5 s) is reported as lost, well before the
//! drone's own 15-second auto-land, and a `land` is confirmed by the height falling to zero even
//! when its reply is lost.
//!
//! A keep-alive thread sends a harmless read while the drone is airborne and idle, so the
//! drone's 15-second auto-land never triggers by accident, and lands when the battery is low.
//!
//! The safety path, [`Client::land_safely`], runs one landing at a time (a second caller waits
//! for the first and shares its result), is never cut short by another abort, retries `land`
//! while the drone may be airborne and the link lives (up to 30 s), and from its first moment
//! the client refuses to take off or move again.

use std::net::{SocketAddr, UdpSocket};
use std::sync::atomic::{AtomicBool, AtomicI32, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, MutexGuard, Weak};
use std::time::{Duration, Instant};

use super::command::{Command, CommandClass, CommandError, Query};
use super::reply::Reply;
use super::state::{State, Telemetry};

/// The drone's command address in its own Wi-Fi network.
pub const DEFAULT_DRONE: SocketAddr = SocketAddr::V4(std::net::SocketAddrV4::new(
    std::net::Ipv4Addr::new(192, 168, 10, 1),
    8889,
));

/// Everything the client needs to know; `Default` is a real Tello on its Wi-Fi.
#[derive(Debug, Clone)]
pub struct ClientConfig {
    /// Where commands go; the socket is connected to exactly this address and port.
    pub drone: SocketAddr,
    /// Local address of the command socket (port 0 = any free port).
    pub bind: SocketAddr,
    /// Timeout of settings and quick commands (`command`, `streamon`, `speed`, `stop`, …).
    pub reply_timeout: Duration,
    /// Timeout of one attempt of a read command.
    pub read_timeout: Duration,
    /// Extra attempts of a read or setting after a timeout (movements get none).
    pub retries: u32,
    /// Timeout of `takeoff` and `land`.
    pub takeoff_land_timeout: Duration,
    /// A movement's timeout is its expected duration × this factor + `motion_margin`.
    pub motion_factor: f64,
    pub motion_margin: Duration,
    /// Speed assumed for straight moves until a `speed` command succeeds. The slowest speed
    /// is assumed because a too-short timeout would report a move that is still going on.
    pub assumed_speed_cm_s: u32,
    /// How long the reply of a timed-out or abandoned command may still arrive after the client
    /// gave up on it (a `stop` restarts this for an abandoned movement: it makes the drone answer
    /// the cut-short move). Until then no command whose answer could be mistaken for it is sent.
    pub late_reply_grace: Duration,
    /// Send `keepalive_command` when airborne and idle this long; `None` turns it off. Must be
    /// well inside the drone's 15 s auto-land.
    pub keepalive: Option<Duration>,
    /// The harmless command of the keep-alive; `battery?` also feeds the low-battery check.
    pub keepalive_command: Command,
    /// Land by itself when the battery (from replies or state) falls below this (%).
    pub low_battery_percent: u8,
    /// How long [`Client::land_safely`] keeps retrying `land` while the drone may be airborne.
    pub landing_retry_for: Duration,
    /// Pause between two `land` attempts.
    pub land_retry_pause: Duration,
    /// Timeout of the `stop` sent before a safety landing (its answer is not needed).
    pub safety_stop_timeout: Duration,
    /// With telemetry attached, a move (or take-off) whose reply has not come is taken as lost
    /// after this long without motion in the telemetry. Must be well inside the drone's 15 s
    /// auto-land; `Duration::ZERO` turns the check off.
    pub lost_move_after: Duration,
}

impl Default for ClientConfig {
    fn default() -> Self {
        ClientConfig {
            drone: DEFAULT_DRONE,
            bind: SocketAddr::from(([0, 0, 0, 0], 0)),
            reply_timeout: Duration::from_secs(7),
            read_timeout: Duration::from_secs(3),
            retries: 2,
            takeoff_land_timeout: Duration::from_secs(20),
            motion_factor: 1.5,
            motion_margin: Duration::from_secs(5),
            assumed_speed_cm_s: 10,
            late_reply_grace: Duration::from_secs(1),
            keepalive: Some(Duration::from_secs(5)),
            keepalive_command: Command::Read(Query::Battery),
            low_battery_percent: 15,
            landing_retry_for: Duration::from_secs(30),
            land_retry_pause: Duration::from_millis(500),
            safety_stop_timeout: Duration::from_secs(1),
            lost_move_after: Duration::from_secs(5),
        }
    }
}

impl ClientConfig {
    /// The default configuration for a drone at `drone`.
    pub fn for_drone(drone: SocketAddr) -> Self {
        ClientConfig {
            drone,
            ..Default::default()
        }
    }

    /// How long to wait for the reply to `cmd` when straight moves fly at `speed_cm_s`.
    pub fn timeout_for(&self, cmd: &Command, speed_cm_s: u32) -> Duration {
        match cmd {
            Command::Takeoff | Command::Land => self.takeoff_land_timeout,
            _ => match cmd.class() {
                CommandClass::Read => self.read_timeout,
                CommandClass::Setting | CommandClass::Joystick => self.reply_timeout,
                CommandClass::Motion => {
                    let expected = cmd.expected_duration(speed_cm_s);
                    if expected.is_zero() {
                        self.reply_timeout
                    } else {
                        expected.mul_f64(self.motion_factor.max(1.0)) + self.motion_margin
                    }
                }
            },
        }
    }
}

/// What went wrong talking to the drone, phrased so the user knows what to do.
#[derive(Debug, thiserror::Error)]
pub enum TelloError {
    #[error(transparent)]
    Invalid(#[from] CommandError),
    #[error("cannot open the command socket on {addr}: {source} (is another program using this port? Give another local address, or port 0 for any)")]
    Bind {
        addr: SocketAddr,
        #[source]
        source: std::io::Error,
    },
    #[error(
        "cannot send '{command}' to {drone}: {source} (is the computer on the Tello's Wi-Fi?)"
    )]
    Send {
        command: String,
        drone: SocketAddr,
        #[source]
        source: std::io::Error,
    },
    #[error("{}", timeout_message(.command, *.drone, *.after, *.attempts, *.movement))]
    Timeout {
        command: String,
        drone: SocketAddr,
        after: Duration,
        attempts: u32,
        movement: bool,
    },
    #[error("'{command}' looks lost: no reply and no motion in the telemetry for {:.1} s (the drone would land by itself at 15 s); not re-sent", .after.as_secs_f64())]
    Lost { command: String, after: Duration },
    #[error("the drone refused '{command}': {reply}{}", refusal_hint(.reply))]
    Refused { command: String, reply: Reply },
    #[error("battery at {percent} %, below the {threshold} % limit: not flying any further (charge the battery)")]
    LowBattery { percent: i32, threshold: u8 },
    #[error("'{command}' was abandoned because the client is landing the drone")]
    Aborted { command: String },
    #[error("landing failed after {attempts} attempts in {:.1} s: {last}", .after.as_secs_f64())]
    LandingFailed {
        attempts: u32,
        after: Duration,
        last: String,
    },
    #[error("socket error while waiting for the reply to '{command}': {source}")]
    Io {
        command: String,
        #[source]
        source: std::io::Error,
    },
}

fn timeout_message(
    command: &str,
    drone: SocketAddr,
    after: Duration,
    attempts: u32,
    movement: bool,
) -> String {
    let mut m = format!(
        "no reply to '{command}' from {drone} within {:.1} s",
        after.as_secs_f64()
    );
    if attempts > 1 {
        m.push_str(&format!(" ({attempts} attempts)"));
    }
    if movement {
        m.push_str("; not re-sent, since the drone may already be moving");
    }
    m.push_str(
        ": is the computer on the Tello's Wi-Fi, the drone switched on, and 'command' sent first?",
    );
    m
}

fn refusal_hint(reply: &Reply) -> &'static str {
    let r = match reply {
        Reply::Error(r) => r.to_ascii_lowercase(),
        Reply::UnknownCommand(_) => {
            return " (old firmware? update it with the Tello app for SDK 2.0)"
        }
        _ => return "",
    };
    if r.contains("joystick") {
        " (commands too close together, or too little light under the drone)"
    } else if r.contains("motor stop") {
        " (battery too low or motors stopped: charge the battery)"
    } else if r.contains("imu") {
        " (too little light, or the IMU needs calibrating in the Tello app)"
    } else {
        ""
    }
}

/// Telemetry older than this no longer says whether the link lives (the flight loop's default
/// telemetry timeout).
const LINK_ALIVE: Duration = Duration::from_secs(3);

/// A command whose reply may still arrive.
#[derive(Debug, Clone)]
struct Outstanding {
    command: String,
    /// A read: answered by a value; otherwise by `ok`.
    value: bool,
    /// A movement (a `stop` makes the drone answer it).
    motion: bool,
    /// A move or turn: two of them are never the same command, even with the same text.
    motion_only: bool,
    /// After this, its reply is not expected any more.
    until: Instant,
}

impl Outstanding {
    fn new(cmd: &Command, until: Instant) -> Self {
        Outstanding {
            command: cmd.to_string(),
            value: cmd.class() == CommandClass::Read,
            motion: cmd.class() == CommandClass::Motion,
            motion_only: is_flight_motion(cmd) || *cmd == Command::Takeoff,
            until,
        }
    }

    /// Whether `reply` could be this command's answer.
    fn could_answer(&self, reply: &Reply) -> bool {
        match reply {
            Reply::Ok => !self.value,
            Reply::Value(_) => self.value,
            Reply::Error(_) | Reply::UnknownCommand(_) => true,
        }
    }

    /// Whether a reply to `cmd` could be mistaken for this command's.
    fn confusable_with(&self, cmd: &Command) -> bool {
        self.value == (cmd.class() == CommandClass::Read)
    }
}

struct Io {
    /// Current `speed` setting, for movement timeouts.
    speed_cm_s: u32,
    /// Sent commands whose replies may still come, oldest first.
    outstanding: Vec<Outstanding>,
    /// The last command sent.
    last: Option<Command>,
    /// A reply that arrived while the command in flight was being abandoned for an emergency:
    /// it may be the emergency's own answer.
    stash: Option<Reply>,
}

impl Io {
    fn forget_expired(&mut self, now: Instant) {
        self.outstanding.retain(|o| o.until > now);
    }

    /// Takes `reply` as the late answer of the oldest remembered command it fits, if any.
    /// Earlier attempts of `current` (a retried read, setting or `land`) are not rivals: their
    /// answer means the same, so they are forgotten and the reply is left for `current`.
    fn claim(&mut self, reply: &Reply, now: Instant, current: Option<&str>) -> Option<Outstanding> {
        self.forget_expired(now);
        if let Some(cur) = current {
            self.outstanding
                .retain(|o| o.command != cur || o.motion_only);
        }
        let i = self
            .outstanding
            .iter()
            .position(|o| o.could_answer(reply))?;
        Some(self.outstanding.remove(i))
    }
}

/// Counters of what the client saw, for logs and tests.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ClientStats {
    pub sent: u64,
    /// Datagrams from any address other than the drone's. The socket is connected to the
    /// drone, so the system drops them before they reach the client: this stays 0.
    pub foreign: u64,
    /// Replies thrown away because they answered an earlier command or did not fit.
    pub stale_replies: u64,
    pub keepalives: u64,
    /// Moves and take-offs reported lost because the telemetry showed no motion.
    pub lost_moves: u64,
    /// `land` attempts of the safety path.
    pub land_attempts: u64,
}

/// Whether the safety path is running or has given up.
#[derive(Debug, Default)]
struct Landing {
    /// Set when a safety landing gave up: every later one reports the same.
    failed: Option<(u32, Duration, String)>,
}

struct Inner {
    cfg: ClientConfig,
    socket: UdpSocket,
    local: SocketAddr,
    io: Mutex<Io>,
    airborne: AtomicBool,
    /// Last known battery %, −1 when unknown.
    battery: AtomicI32,
    last_activity: Mutex<Instant>,
    abort: AtomicBool,
    /// Bumped by every safety landing and emergency: a command that was waiting for its turn
    /// when one began is dropped instead of being sent after it.
    epoch: AtomicU64,
    /// Set by the first safety landing: from then on nothing takes off or moves again.
    grounded: AtomicBool,
    /// Held for the whole of a safety landing, so that only one runs at a time.
    landing: Mutex<Landing>,
    telemetry: Mutex<Option<Telemetry>>,
    /// When the last datagram from the drone arrived.
    last_heard: Mutex<Option<Instant>>,
    stop: AtomicBool,
    sent: AtomicU64,
    stale: AtomicU64,
    keepalives: AtomicU64,
    lost_moves: AtomicU64,
    land_attempts: AtomicU64,
    low_battery_landed: AtomicBool,
}

/// A connection to one drone. Cheap to clone; clones share the socket, so a signal handler
/// can land while the main thread waits for a movement.
#[derive(Clone)]
pub struct Client {
    inner: Arc<Inner>,
}

/// How a wait for a reply ended.
enum Wait {
    Reply(Reply),
    Timeout,
    /// A move or take-off with no motion in the telemetry for this long.
    Lost(Duration),
    /// `land` without its reply, but the telemetry shows the drone on the ground.
    Grounded,
}

impl Client {
    /// Binds the command socket, connects it to the drone (so only the drone's datagrams reach
    /// it) and starts the keep-alive thread. Sends nothing.
    pub fn connect(cfg: ClientConfig) -> Result<Client, TelloError> {
        let addr = cfg.bind;
        let bind_err = move |source| TelloError::Bind { addr, source };
        let socket = UdpSocket::bind(cfg.bind).map_err(bind_err)?;
        socket.connect(cfg.drone).map_err(bind_err)?;
        let local = socket.local_addr().map_err(bind_err)?;
        let inner = Arc::new(Inner {
            io: Mutex::new(Io {
                speed_cm_s: cfg.assumed_speed_cm_s,
                outstanding: Vec::new(),
                last: None,
                stash: None,
            }),
            cfg,
            socket,
            local,
            airborne: AtomicBool::new(false),
            battery: AtomicI32::new(-1),
            last_activity: Mutex::new(Instant::now()),
            abort: AtomicBool::new(false),
            epoch: AtomicU64::new(0),
            grounded: AtomicBool::new(false),
            landing: Mutex::new(Landing::default()),
            telemetry: Mutex::new(None),
            last_heard: Mutex::new(None),
            stop: AtomicBool::new(false),
            sent: AtomicU64::new(0),
            stale: AtomicU64::new(0),
            keepalives: AtomicU64::new(0),
            lost_moves: AtomicU64::new(0),
            land_attempts: AtomicU64::new(0),
            low_battery_landed: AtomicBool::new(false),
        });
        if let Some(every) = inner.cfg.keepalive {
            let weak = Arc::downgrade(&inner);
            std::thread::Builder::new()
                .name("tello-keepalive".into())
                .spawn(move || keepalive_loop(weak, every))
                .map_err(bind_err)?;
        }
        Ok(Client { inner })
    }

    pub fn config(&self) -> &ClientConfig {
        &self.inner.cfg
    }

    /// The local address of the command socket.
    pub fn local_addr(&self) -> SocketAddr {
        self.inner.local
    }

    /// Lets the client watch the drone's telemetry: a lost move is then noticed from the
    /// absence of motion, a lost `land` reply from the height, and a safety landing retries
    /// while the drone is seen airborne. [`crate::pilot::fly`] attaches its listener.
    pub fn attach_telemetry(&self, telemetry: Telemetry) {
        *lock(&self.inner.telemetry) = Some(telemetry);
    }

    /// Sends one command and waits for its reply: `Ok` or a value. A drone error is
    /// [`TelloError::Refused`]. `rc` returns `Reply::Ok` at once without waiting (it has no
    /// reply). Out-of-range commands are refused before anything is sent, and so is every
    /// take-off or move once a safety landing has begun.
    pub fn send(&self, cmd: &Command) -> Result<Reply, TelloError> {
        cmd.validate()?;
        if matches!(cmd, Command::Emergency) {
            // Never queued behind the command in flight.
            return self.emergency().map(|r| r.unwrap_or(Reply::Ok));
        }
        let inner = &self.inner;
        if matches!(cmd, Command::Takeoff) || is_flight_motion(cmd) {
            if let Some(percent) = self.battery_below_limit() {
                let threshold = inner.cfg.low_battery_percent;
                if inner.airborne.load(Ordering::SeqCst) {
                    tracing::warn!(
                        "battery {percent} % below {threshold} %: landing instead of '{cmd}'"
                    );
                    inner.low_battery_landed.store(true, Ordering::SeqCst);
                    let _ = self.land_safely();
                }
                return Err(TelloError::LowBattery { percent, threshold });
            }
        }
        let epoch = inner.epoch.load(Ordering::SeqCst);
        let mut io = inner.lock_io();
        let flies = matches!(cmd, Command::Takeoff | Command::Rc { .. }) || is_flight_motion(cmd);
        if inner.epoch.load(Ordering::SeqCst) != epoch
            || (flies && inner.grounded.load(Ordering::SeqCst))
        {
            return Err(TelloError::Aborted {
                command: cmd.to_string(),
            });
        }
        let result = inner.transact(&mut io, cmd, false);
        drop(io);
        if let (Command::Read(Query::Battery), Ok(reply)) = (cmd, &result) {
            if let Some(n) = reply.number() {
                inner.battery.store(n as i32, Ordering::SeqCst);
            }
        }
        result
    }

    /// Parses and sends wire text (the CLI and mission files use it).
    pub fn send_text(&self, text: &str) -> Result<Reply, TelloError> {
        let cmd: Command = text.parse()?;
        self.send(&cmd)
    }

    /// Enters SDK mode; needed before anything else.
    pub fn enter_sdk_mode(&self) -> Result<(), TelloError> {
        self.send(&Command::Command).map(|_| ())
    }

    pub fn takeoff(&self) -> Result<(), TelloError> {
        self.send(&Command::Takeoff).map(|_| ())
    }

    pub fn land(&self) -> Result<(), TelloError> {
        self.send(&Command::Land).map(|_| ())
    }

    /// Reads a value (with retries).
    pub fn query(&self, q: Query) -> Result<String, TelloError> {
        match self.send(&Command::Read(q))? {
            Reply::Value(v) => Ok(v),
            other => Ok(other.to_string()),
        }
    }

    /// Battery percentage (also remembered for the low-battery check).
    pub fn battery(&self) -> Result<i32, TelloError> {
        let cmd = Command::Read(Query::Battery);
        let reply = self.send(&cmd)?;
        reply
            .number()
            .map(|n| n as i32)
            .ok_or_else(|| TelloError::Refused {
                command: cmd.to_string(),
                reply,
            })
    }

    /// Joystick input; sent at once, never waits.
    pub fn rc(&self, a: i32, b: i32, c: i32, d: i32) -> Result<(), TelloError> {
        self.send(&Command::Rc { a, b, c, d }).map(|_| ())
    }

    /// Motors off at once (the drone falls). Does not wait for the in-flight command and does
    /// not need a reply; a reply that comes within a second is returned.
    pub fn emergency(&self) -> Result<Option<Reply>, TelloError> {
        let inner = &self.inner;
        inner.epoch.fetch_add(1, Ordering::SeqCst);
        inner.grounded.store(true, Ordering::SeqCst);
        inner.abort.store(true, Ordering::SeqCst);
        let text = Command::Emergency.to_string();
        // Send first, without the lock: the in-flight command may be a long movement.
        inner.send_datagram(&text)?;
        inner.airborne.store(false, Ordering::SeqCst);
        tracing::warn!("emergency sent: motors off");
        let mut io = inner.lock_io();
        inner.abort.store(false, Ordering::SeqCst);
        if let Some(r) = io.stash.take() {
            return Ok(Some(r));
        }
        match inner.wait_reply(&mut io, &Command::Emergency, Duration::from_secs(1), true) {
            Ok(Wait::Reply(r)) => Ok(Some(r)),
            _ => Ok(None),
        }
    }

    /// Stops whatever command is in flight (it returns [`TelloError::Aborted`]) without
    /// landing: a signal handler calls this so that the main thread can land.
    pub fn interrupt(&self) {
        let inner = &self.inner;
        inner.epoch.fetch_add(1, Ordering::SeqCst);
        inner.abort.store(true, Ordering::SeqCst);
        let io = inner.lock_io();
        inner.abort.store(false, Ordering::SeqCst);
        drop(io);
    }

    /// The safety path: from now on refuse every take-off and move, abandon the command in
    /// flight, hover, and land. `land` is retried (every `land_retry_pause`) while the drone may
    /// be airborne and the link lives, for up to `landing_retry_for`; with telemetry attached,
    /// a drone seen on the ground counts as landed. Only one landing runs at a time: a second
    /// call waits for the first and returns its result, and after a landing gave up every call
    /// reports [`TelloError::LandingFailed`] again. Run it on any error, on a signal and on low
    /// battery. Sends nothing when the drone is known to be on the ground.
    pub fn land_safely(&self) -> Result<(), TelloError> {
        let inner = &self.inner;
        inner.grounded.store(true, Ordering::SeqCst);
        // Abandon the command in flight before queueing for the landing lock, so that a landing
        // already waiting for it is not held up either.
        inner.epoch.fetch_add(1, Ordering::SeqCst);
        inner.abort.store(true, Ordering::SeqCst);
        let mut landing = lock(&inner.landing);
        if let Some((attempts, after, last)) = &landing.failed {
            inner.abort.store(false, Ordering::SeqCst);
            return Err(TelloError::LandingFailed {
                attempts: *attempts,
                after: *after,
                last: last.clone(),
            });
        }
        let mut io = inner.lock_io();
        inner.abort.store(false, Ordering::SeqCst);
        if !self.is_airborne() {
            return Ok(());
        }
        tracing::warn!("landing (safety path)");
        let started = Instant::now();
        // After a `land` (refused, or unanswered while the drone may be descending) nothing but
        // `land` goes out: no movement can be running, and a stop could cut a landing short.
        if io.last != Some(Command::Land) {
            inner.safety_stop(&mut io)?;
        } else if io
            .outstanding
            .iter()
            .any(|o| o.command == "land" && o.until > Instant::now())
        {
            // The land we abandoned may still be flying: let it finish rather than send another
            // into it.
            let timeout = inner.cfg.timeout_for(&Command::Land, io.speed_cm_s);
            match inner.wait_reply(&mut io, &Command::Land, timeout, true) {
                Ok(Wait::Reply(Reply::Ok)) | Ok(Wait::Grounded) => {
                    inner.airborne.store(false, Ordering::SeqCst);
                    return Ok(());
                }
                other => tracing::info!(
                    "the abandoned land did not finish ({}); landing again",
                    match other {
                        Ok(Wait::Reply(r)) => r.to_string(),
                        Ok(Wait::Lost(_)) => "no motion".into(),
                        Ok(_) => "no reply".into(),
                        Err(e) => e.to_string(),
                    }
                ),
            }
        }
        let deadline = started + inner.cfg.landing_retry_for;
        let mut attempts = 0u32;
        loop {
            attempts += 1;
            inner.land_attempts.fetch_add(1, Ordering::Relaxed);
            let err = match inner.transact(&mut io, &Command::Land, true) {
                Ok(_) => return Ok(()),
                Err(e) => e,
            };
            tracing::warn!("land attempt {attempt}: {err}", attempt = attempts);
            let seen = inner.telemetry_airborne(LINK_ALIVE);
            if seen == Some(false) {
                tracing::info!("the telemetry shows the drone on the ground: landed");
                inner.airborne.store(false, Ordering::SeqCst);
                return Ok(());
            }
            // The link lives while the drone answers or its telemetry keeps coming.
            let heard = lock(&inner.last_heard).is_some_and(|t| t.elapsed() < LINK_ALIVE);
            let alive = heard || seen.is_some();
            let now = Instant::now();
            if !alive || now + inner.cfg.land_retry_pause >= deadline {
                let after = now - started;
                let last = if alive {
                    err.to_string()
                } else {
                    format!("{err}; no reply and no telemetry: the link is lost")
                };
                landing.failed = Some((attempts, after, last.clone()));
                tracing::error!("landing failed after {attempts} attempts: {last}");
                return Err(TelloError::LandingFailed {
                    attempts,
                    after,
                    last,
                });
            }
            std::thread::sleep(inner.cfg.land_retry_pause);
        }
    }

    /// Whether the client believes the drone is flying (set on takeoff, cleared on land and
    /// emergency; a takeoff that timed out counts as flying, to stay on the safe side).
    pub fn is_airborne(&self) -> bool {
        self.inner.airborne.load(Ordering::SeqCst)
    }

    /// Overrides what the client believes (e.g. after reading the state).
    pub fn set_airborne(&self, airborne: bool) {
        self.inner.airborne.store(airborne, Ordering::SeqCst);
    }

    /// Whether a safety landing (or an emergency) has begun: the client refuses every take-off
    /// and move from then on.
    pub fn is_grounded(&self) -> bool {
        self.inner.grounded.load(Ordering::SeqCst)
    }

    /// Whether a safety landing gave up (the drone may still be flying).
    pub fn landing_failed(&self) -> bool {
        lock(&self.inner.landing).failed.is_some()
    }

    /// Feeds telemetry to the low-battery check. Returns `LowBattery` when the battery is below
    /// the limit while airborne; landing is the caller's decision (the flight loop has one
    /// landing path for every reason).
    pub fn observe_state(&self, state: &State) -> Result<(), TelloError> {
        if let Some(b) = state.bat {
            self.inner.battery.store(b, Ordering::SeqCst);
        }
        match self.battery_below_limit() {
            Some(percent) if self.is_airborne() => Err(TelloError::LowBattery {
                percent,
                threshold: self.inner.cfg.low_battery_percent,
            }),
            _ => Ok(()),
        }
    }

    /// Lands when the last known battery is below the limit while airborne.
    pub fn check_battery(&self) -> Result<(), TelloError> {
        if let Some(percent) = self.battery_below_limit() {
            if self.is_airborne() {
                self.inner.low_battery_landed.store(true, Ordering::SeqCst);
                self.land_safely()?;
            }
            return Err(TelloError::LowBattery {
                percent,
                threshold: self.inner.cfg.low_battery_percent,
            });
        }
        Ok(())
    }

    /// Last known battery % (from `battery?` replies or observed state).
    pub fn last_battery(&self) -> Option<i32> {
        let b = self.inner.battery.load(Ordering::SeqCst);
        (b >= 0).then_some(b)
    }

    /// Whether the client has landed the drone because of a low battery.
    pub fn landed_for_low_battery(&self) -> bool {
        self.inner.low_battery_landed.load(Ordering::SeqCst)
    }

    pub fn stats(&self) -> ClientStats {
        let i = &self.inner;
        ClientStats {
            sent: i.sent.load(Ordering::Relaxed),
            foreign: 0,
            stale_replies: i.stale.load(Ordering::Relaxed),
            keepalives: i.keepalives.load(Ordering::Relaxed),
            lost_moves: i.lost_moves.load(Ordering::Relaxed),
            land_attempts: i.land_attempts.load(Ordering::Relaxed),
        }
    }

    /// The last known battery, when it is below the low-battery limit (a battery at exactly
    /// the limit may still fly).
    pub fn battery_below_limit(&self) -> Option<i32> {
        self.last_battery()
            .filter(|&b| b < self.inner.cfg.low_battery_percent as i32)
    }
}

impl Drop for Inner {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::SeqCst);
    }
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    // A panic elsewhere must not stop us from landing: take the data anyway.
    m.lock().unwrap_or_else(|p| p.into_inner())
}

/// Movements that need battery; `land`, `stop` and `emergency` are always allowed.
fn is_flight_motion(cmd: &Command) -> bool {
    cmd.is_movement()
}

/// Commands whose progress shows in the telemetry (so a lost one can be noticed): a `land`
/// that the drone never received leaves it hovering, and waiting out the land timeout (20 s)
/// would leave the landing to the drone's own auto-land at 15 s.
fn shows_motion(cmd: &Command) -> bool {
    cmd.is_movement() || matches!(cmd, Command::Takeoff | Command::Land)
}

/// Whether two state packets differ by motion: any speed, or a change of height or heading.
fn moved(a: &State, b: &State) -> bool {
    let speed = [b.vgx, b.vgy, b.vgz]
        .iter()
        .any(|v| v.is_some_and(|v| v != 0));
    let dh = match (a.h, b.h) {
        (Some(x), Some(y)) => (x - y).abs() >= 3,
        _ => false,
    };
    let dyaw = match (a.yaw, b.yaw) {
        (Some(x), Some(y)) => ((x - y).rem_euclid(360)).min((y - x).rem_euclid(360)) >= 3,
        _ => false,
    };
    speed || dh || dyaw
}

impl Inner {
    fn lock_io(&self) -> MutexGuard<'_, Io> {
        lock(&self.io)
    }

    fn touch(&self) {
        *lock(&self.last_activity) = Instant::now();
    }

    fn telemetry(&self) -> Option<Telemetry> {
        lock(&self.telemetry).clone()
    }

    /// What telemetry younger than `fresh` says about the drone being in the air.
    fn telemetry_airborne(&self, fresh: Duration) -> Option<bool> {
        let t = self.telemetry()?.latest()?;
        if t.arrived.elapsed() > fresh {
            return None;
        }
        t.state.airborne()
    }

    /// Sends one datagram on the connected socket. An ICMP error left over from an earlier
    /// datagram (the drone's port was closed for a moment) is reported on the next send; one
    /// more try tells it from a real failure.
    fn send_datagram(&self, text: &str) -> Result<(), TelloError> {
        let err = |source| TelloError::Send {
            command: text.to_string(),
            drone: self.cfg.drone,
            source,
        };
        match self.socket.send(text.as_bytes()) {
            Ok(_) => {}
            Err(e) if e.kind() == std::io::ErrorKind::ConnectionRefused => {
                self.socket.send(text.as_bytes()).map_err(err)?;
            }
            Err(e) => return Err(err(e)),
        }
        self.sent.fetch_add(1, Ordering::Relaxed);
        self.touch();
        Ok(())
    }

    /// Sends `cmd` and waits for its reply, with retries for reads and settings. `safety`
    /// marks the landing path, which ignores the abort flag and does not wait for remembered
    /// replies to expire (it tells them apart instead).
    fn transact(&self, io: &mut Io, cmd: &Command, safety: bool) -> Result<Reply, TelloError> {
        let text = cmd.to_string();
        io.stash = None;
        if safety {
            self.drain(io);
        } else {
            self.settle(io, cmd)?;
        }
        let attempts = if cmd.may_retry() {
            1 + self.cfg.retries
        } else {
            1
        };
        let timeout = self.cfg.timeout_for(cmd, io.speed_cm_s);
        if matches!(cmd, Command::Takeoff) {
            // From here on the drone may be flying, whatever the reply.
            self.airborne.store(true, Ordering::SeqCst);
        }
        let mut sent = 0u32;
        let outcome = loop {
            if !safety && self.abort.load(Ordering::SeqCst) {
                break Err(TelloError::Aborted {
                    command: text.clone(),
                });
            }
            self.send_datagram(&text)?;
            io.last = Some(cmd.clone());
            sent += 1;
            if *cmd == Command::Stop {
                // A stop ends the movement in flight, which answers now if at all.
                let until = Instant::now() + self.cfg.late_reply_grace;
                for o in io.outstanding.iter_mut().filter(|o| o.motion) {
                    o.until = o.until.max(until);
                }
            }
            tracing::debug!("> {text} (attempt {sent}, timeout {timeout:?})");
            if !cmd.expects_reply() {
                return Ok(Reply::Ok);
            }
            match self.wait_reply(io, cmd, timeout, safety) {
                Ok(Wait::Reply(reply)) => {
                    self.touch();
                    tracing::debug!("< {reply}");
                    break Ok(reply);
                }
                Ok(Wait::Grounded) => {
                    self.airborne.store(false, Ordering::SeqCst);
                    break Ok(Reply::Ok);
                }
                Ok(Wait::Lost(after)) => {
                    self.lost_moves.fetch_add(1, Ordering::Relaxed);
                    break Err(TelloError::Lost {
                        command: text.clone(),
                        after,
                    });
                }
                Ok(Wait::Timeout) if sent < attempts => {
                    tracing::info!("no reply to '{text}' within {timeout:?}; re-sending (a read or setting is safe to repeat)");
                }
                Ok(Wait::Timeout) => {
                    break Err(TelloError::Timeout {
                        command: text.clone(),
                        drone: self.cfg.drone,
                        after: timeout,
                        attempts,
                        movement: cmd.class() == CommandClass::Motion,
                    })
                }
                Err(e) => break Err(e),
            }
        };
        // Every attempt whose reply did not arrive may still answer: remember them.
        let answered = u32::from(outcome.is_ok());
        let until = Instant::now() + self.cfg.late_reply_grace;
        for _ in answered..sent {
            io.outstanding.push(Outstanding::new(cmd, until));
        }
        self.after_reply(io, cmd, outcome?)
    }

    fn after_reply(&self, io: &mut Io, cmd: &Command, reply: Reply) -> Result<Reply, TelloError> {
        match reply {
            Reply::Ok | Reply::Value(_) => {
                match cmd {
                    Command::Land => self.airborne.store(false, Ordering::SeqCst),
                    Command::Emergency => self.airborne.store(false, Ordering::SeqCst),
                    Command::Speed(s) => io.speed_cm_s = *s,
                    _ => {}
                }
                Ok(reply)
            }
            Reply::Error(_) | Reply::UnknownCommand(_) => {
                if matches!(cmd, Command::Takeoff) {
                    // A refused takeoff leaves the drone on the ground.
                    self.airborne.store(false, Ordering::SeqCst);
                }
                Err(TelloError::Refused {
                    command: cmd.to_string(),
                    reply,
                })
            }
        }
    }

    /// Throws away (and attributes) whatever replies are already queued.
    fn drain(&self, io: &mut Io) {
        let mut buf = [0u8; 2048];
        if self.socket.set_nonblocking(true).is_ok() {
            while let Ok(n) = self.socket.recv(&mut buf) {
                self.heard();
                self.note_stray(io, Reply::parse(&buf[..n]));
            }
            let _ = self.socket.set_nonblocking(false);
        }
    }

    fn heard(&self) {
        *lock(&self.last_heard) = Some(Instant::now());
    }

    /// The safety path's `stop`: makes a moving drone hover so that `land` is accepted. Its
    /// answer is not needed, but it makes the drone answer the movement it cut short (if the
    /// firmware does), so the replies that come within `safety_stop_timeout` (up to one for the
    /// stop and one per remembered command) are all taken as those answers. After that no
    /// remembered reply is expected: `land` then gets its own.
    fn safety_stop(&self, io: &mut Io) -> Result<(), TelloError> {
        self.drain(io);
        let text = Command::Stop.to_string();
        self.send_datagram(&text)?;
        io.last = Some(Command::Stop);
        tracing::debug!("> {text} (safety)");
        let now = Instant::now();
        io.forget_expired(now);
        let mut expected = 1 + io.outstanding.iter().filter(|o| !o.value).count();
        let deadline = now + self.cfg.safety_stop_timeout;
        let mut buf = [0u8; 2048];
        while expected > 0 {
            let now = Instant::now();
            if now >= deadline {
                break;
            }
            let _ = self
                .socket
                .set_read_timeout(Some((deadline - now).min(Duration::from_millis(50))));
            if let Ok(n) = self.socket.recv(&mut buf) {
                self.heard();
                let reply = Reply::parse(&buf[..n]);
                tracing::debug!("< {reply} (after the safety stop)");
                if !matches!(reply, Reply::Value(_)) {
                    expected -= 1;
                }
            }
        }
        // What has not answered yet may still: keep it for the grace period after the stop.
        let until = now + self.cfg.late_reply_grace;
        for o in io.outstanding.iter_mut().filter(|o| o.motion) {
            o.until = o.until.max(until);
        }
        Ok(())
    }

    /// Before `cmd` is sent: drains what is queued, then waits until no remembered command is
    /// left whose late reply could be taken for the answer to `cmd`.
    fn settle(&self, io: &mut Io, cmd: &Command) -> Result<(), TelloError> {
        self.drain(io);
        let mut buf = [0u8; 2048];
        loop {
            let now = Instant::now();
            io.forget_expired(now);
            let Some(until) = io
                .outstanding
                .iter()
                .filter(|o| o.confusable_with(cmd))
                .map(|o| o.until)
                .max()
            else {
                return Ok(());
            };
            if self.abort.load(Ordering::SeqCst) {
                return Err(TelloError::Aborted {
                    command: cmd.to_string(),
                });
            }
            let slice = (until - now).min(Duration::from_millis(50));
            let _ = self
                .socket
                .set_read_timeout(Some(slice.max(Duration::from_millis(1))));
            if let Ok(n) = self.socket.recv(&mut buf) {
                self.heard();
                self.note_stray(io, Reply::parse(&buf[..n]));
            }
        }
    }

    fn note_stray(&self, io: &mut Io, reply: Reply) {
        self.stale.fetch_add(1, Ordering::Relaxed);
        match io.claim(&reply, Instant::now(), None) {
            Some(o) => tracing::info!("late reply '{reply}' to '{}' dropped", o.command),
            None => tracing::info!("stray reply '{reply}' dropped (it answers no command)"),
        }
    }

    /// Waits up to `timeout` for a reply that fits `cmd`. A reply that a remembered command
    /// could have caused is taken as that command's late answer. With telemetry, a move that
    /// shows no motion for `lost_move_after` ends the wait as lost, and a `land` whose drone
    /// is seen on the ground as done.
    fn wait_reply(
        &self,
        io: &mut Io,
        cmd: &Command,
        timeout: Duration,
        safety: bool,
    ) -> Result<Wait, TelloError> {
        let sent = Instant::now();
        let deadline = sent + timeout;
        let text = cmd.to_string();
        let mut buf = [0u8; 2048];
        let telemetry = self.telemetry();
        let watch_motion = shows_motion(cmd) && !self.cfg.lost_move_after.is_zero();
        // The last packet that showed motion (or the first after the send), and when.
        let mut reference: Option<State> = None;
        let mut last_motion = sent;
        let mut last_seen: Option<Instant> = None;
        // An `ok` to `land` while the telemetry still shows the drone in the air: the drone
        // answers `land` only once it is down, so this may be a late answer to something else.
        // It counts once the telemetry agrees, within a second.
        let mut unconfirmed_ok: Option<Instant> = None;
        let abortable = !safety && !matches!(cmd, Command::Emergency);
        loop {
            let now = Instant::now();
            if now >= deadline {
                return Ok(Wait::Timeout);
            }
            if abortable && self.abort.load(Ordering::SeqCst) {
                return Err(TelloError::Aborted {
                    command: cmd.to_string(),
                });
            }
            if let Some(t) = telemetry.as_ref().and_then(Telemetry::latest) {
                let new = t.arrived > sent && last_seen.is_none_or(|s| t.arrived > s);
                if new {
                    last_seen = Some(t.arrived);
                    if watch_motion {
                        match &reference {
                            Some(r) if !moved(r, &t.state) => {}
                            _ => {
                                if reference.is_some() || moved(&State::default(), &t.state) {
                                    last_motion = t.arrived;
                                }
                                reference = Some(t.state.clone());
                            }
                        }
                    }
                    if *cmd == Command::Land
                        && t.state.airborne() == Some(false)
                        && now - sent >= Duration::from_millis(300)
                    {
                        return Ok(Wait::Grounded);
                    }
                }
                let fresh = t.arrived.elapsed() < Duration::from_secs(1);
                if unconfirmed_ok.is_some_and(|at| now - at > Duration::from_secs(1)) {
                    unconfirmed_ok = None;
                    self.stale.fetch_add(1, Ordering::Relaxed);
                    tracing::warn!("an 'ok' to 'land' came while the telemetry shows the drone in the air: taken as a late reply to something else");
                }
                let still = now.saturating_duration_since(last_motion);
                // A drone that got `land` starts down at once: half the window is plenty, and a
                // landing that follows a lost move and a lost stop must still beat the auto-land.
                let window = if *cmd == Command::Land {
                    self.cfg.lost_move_after / 2
                } else {
                    self.cfg.lost_move_after
                };
                if watch_motion && fresh && last_seen.is_some() && still >= window {
                    return Ok(Wait::Lost(still));
                }
            }
            // Short slices so that an abort (a signal, low battery) and the telemetry are seen
            // quickly.
            let slice = (deadline - now).min(Duration::from_millis(50));
            let _ = self.socket.set_read_timeout(Some(slice));
            match self.socket.recv(&mut buf) {
                Ok(n) => {
                    self.heard();
                    let reply = Reply::parse(&buf[..n]);
                    if abortable && self.abort.load(Ordering::SeqCst) {
                        // Whoever is aborting us sent something; this may be its answer.
                        io.stash = Some(reply);
                        return Err(TelloError::Aborted {
                            command: cmd.to_string(),
                        });
                    }
                    if let Some(o) = io.claim(&reply, Instant::now(), Some(&text)) {
                        self.stale.fetch_add(1, Ordering::Relaxed);
                        tracing::info!(
                            "reply '{reply}' taken as the late answer to '{}', not to '{cmd}'",
                            o.command
                        );
                        continue;
                    }
                    if reply.fits(cmd) {
                        let in_air = telemetry
                            .as_ref()
                            .and_then(Telemetry::latest)
                            .filter(|t| t.arrived.elapsed() < Duration::from_secs(1))
                            .and_then(|t| t.state.airborne());
                        if *cmd == Command::Land && reply == Reply::Ok && in_air == Some(true) {
                            unconfirmed_ok.get_or_insert(Instant::now());
                            continue;
                        }
                        return Ok(Wait::Reply(reply));
                    }
                    self.stale.fetch_add(1, Ordering::Relaxed);
                    tracing::info!(
                        "reply '{reply}' cannot answer '{cmd}': dropped as a late reply"
                    );
                }
                Err(e)
                    if matches!(
                        e.kind(),
                        std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
                    ) => {}
                // ICMP "port unreachable" from a previous send shows up here on a connected
                // socket.
                Err(e) if e.kind() == std::io::ErrorKind::ConnectionRefused => {
                    std::thread::sleep(slice);
                }
                Err(source) => {
                    return Err(TelloError::Io {
                        command: cmd.to_string(),
                        source,
                    })
                }
            }
        }
    }
}

fn keepalive_loop(weak: Weak<Inner>, every: Duration) {
    let tick = (every / 10).clamp(Duration::from_millis(5), Duration::from_millis(100));
    loop {
        std::thread::sleep(tick);
        let Some(inner) = weak.upgrade() else { return };
        if inner.stop.load(Ordering::SeqCst) {
            return;
        }
        // A panic here must not end the keep-alive (the drone would land by itself 15 s later,
        // wherever it is): log it and go on.
        let tick_result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            keepalive_tick(&inner, every)
        }));
        if tick_result.is_err() {
            tracing::error!("keep-alive: a panic was caught; going on");
        }
    }
}

fn keepalive_tick(inner: &Arc<Inner>, every: Duration) {
    // After a safety landing began, nothing but `land` may go out: if it failed, the drone's
    // own auto-land is the last resort, and a keep-alive would only hold it in the air.
    if !inner.airborne.load(Ordering::SeqCst) || inner.grounded.load(Ordering::SeqCst) {
        return;
    }
    // Idle since the drone last answered: a keep-alive lost on the way is not activity, so
    // the next one goes out as soon as the drone has been silent for `every`, not `every`
    // after the lost one (three lost in a row would otherwise let the drone land itself).
    let since_sent = lock(&inner.last_activity).elapsed();
    let since_heard = lock(&inner.last_heard).map_or(Duration::MAX, |t| t.elapsed());
    if since_heard < every || since_sent < every / 4 {
        return;
    }
    // A command in flight is activity enough; never wait behind it.
    let Ok(mut io) = inner.io.try_lock() else {
        return;
    };
    let cmd = inner.cfg.keepalive_command.clone();
    inner.keepalives.fetch_add(1, Ordering::Relaxed);
    match inner.transact(&mut io, &cmd, false) {
        Ok(reply) => {
            if let (Command::Read(Query::Battery), Some(n)) = (&cmd, reply.number()) {
                inner.battery.store(n as i32, Ordering::SeqCst);
            }
        }
        Err(e) => tracing::warn!("keep-alive '{cmd}': {e}"),
    }
    drop(io);
    let client = Client {
        inner: inner.clone(),
    };
    if client.battery_below_limit().is_some() && client.is_airborne() {
        tracing::warn!("battery low: landing");
        if let Err(e) = client.check_battery() {
            tracing::warn!("{e}");
        }
    }
}

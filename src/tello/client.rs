//! The SDK client: one UDP socket, one command in flight, replies matched with care.
//!
//! Replies carry no request id, so a late `ok` of a timed-out command looks exactly like the
//! answer to the next one. The client therefore keeps one command in flight, drains whatever is
//! waiting before each send, waits a grace period after a timeout, and accepts a reply only if
//! its kind fits the command ([`Reply::fits`]). Movements are never re-sent: a timeout is
//! reported instead of risking a second move (the Python client re-sends on timeout).
//!
//! A keep-alive thread sends a harmless read while the drone is airborne and idle, so the
//! drone's 15-second auto-land never triggers by accident, and lands when the battery is low.

use std::net::{SocketAddr, UdpSocket};
use std::sync::atomic::{AtomicBool, AtomicI32, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, MutexGuard, Weak};
use std::time::{Duration, Instant};

use super::command::{Command, CommandClass, CommandError, Query};
use super::reply::Reply;
use super::state::State;

/// The drone's command address in its own Wi-Fi network.
pub const DEFAULT_DRONE: SocketAddr = SocketAddr::V4(std::net::SocketAddrV4::new(
    std::net::Ipv4Addr::new(192, 168, 10, 1),
    8889,
));

/// Everything the client needs to know; `Default` is a real Tello on its Wi-Fi.
#[derive(Debug, Clone)]
pub struct ClientConfig {
    /// Where commands go; replies are accepted only from exactly this address and port.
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
    /// After a timeout, replies are drained this long before the next command is sent.
    pub late_reply_grace: Duration,
    /// Send `keepalive_command` when airborne and idle this long; `None` turns it off. Must be
    /// well inside the drone's 15 s auto-land.
    pub keepalive: Option<Duration>,
    /// The harmless command of the keep-alive; `battery?` also feeds the low-battery check.
    pub keepalive_command: Command,
    /// Land by itself when the battery (from replies or state) falls below this (%).
    pub low_battery_percent: u8,
    /// Attempts of `land` in [`Client::land_safely`].
    pub land_attempts: u32,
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
            land_attempts: 3,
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
    #[error("the drone refused '{command}': {reply}{}", refusal_hint(.reply))]
    Refused { command: String, reply: Reply },
    #[error("battery at {percent} %, below the {threshold} % limit: not flying any further (charge the battery)")]
    LowBattery { percent: i32, threshold: u8 },
    #[error("'{command}' was abandoned because the client is landing the drone")]
    Aborted { command: String },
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

struct Io {
    /// Current `speed` setting, for movement timeouts.
    speed_cm_s: u32,
    /// Until then, stray replies of a timed-out command may still arrive.
    tainted_until: Option<Instant>,
    /// A reply that arrived while the command in flight was being abandoned for an emergency:
    /// it may be the emergency's own answer.
    stash: Option<Reply>,
}

/// Counters of what the client saw, for logs and tests.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ClientStats {
    pub sent: u64,
    /// Datagrams from any address other than the drone's.
    pub foreign: u64,
    /// Replies thrown away because they arrived before their command or did not fit it.
    pub stale_replies: u64,
    pub keepalives: u64,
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
    stop: AtomicBool,
    sent: AtomicU64,
    foreign: AtomicU64,
    stale: AtomicU64,
    keepalives: AtomicU64,
    low_battery_landed: AtomicBool,
}

/// A connection to one drone. Cheap to clone; clones share the socket, so a Ctrl-C handler
/// can land while the main thread waits for a movement.
#[derive(Clone)]
pub struct Client {
    inner: Arc<Inner>,
}

impl Client {
    /// Binds the command socket and starts the keep-alive thread. Sends nothing.
    pub fn connect(cfg: ClientConfig) -> Result<Client, TelloError> {
        let addr = cfg.bind;
        let bind_err = move |source| TelloError::Bind { addr, source };
        let socket = UdpSocket::bind(cfg.bind).map_err(bind_err)?;
        let local = socket.local_addr().map_err(bind_err)?;
        let inner = Arc::new(Inner {
            io: Mutex::new(Io {
                speed_cm_s: cfg.assumed_speed_cm_s,
                tainted_until: None,
                stash: None,
            }),
            cfg,
            socket,
            local,
            airborne: AtomicBool::new(false),
            battery: AtomicI32::new(-1),
            last_activity: Mutex::new(Instant::now()),
            abort: AtomicBool::new(false),
            stop: AtomicBool::new(false),
            sent: AtomicU64::new(0),
            foreign: AtomicU64::new(0),
            stale: AtomicU64::new(0),
            keepalives: AtomicU64::new(0),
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

    /// Sends one command and waits for its reply: `Ok` or a value. A drone error is
    /// [`TelloError::Refused`]. `rc` returns `Reply::Ok` at once without waiting (it has no
    /// reply). Out-of-range commands are refused before anything is sent.
    pub fn send(&self, cmd: &Command) -> Result<Reply, TelloError> {
        cmd.validate()?;
        let inner = &self.inner;
        if matches!(cmd, Command::Takeoff) || is_flight_motion(cmd) {
            if let Some(percent) = self.battery_below_limit() {
                let threshold = inner.cfg.low_battery_percent;
                if inner.airborne.load(Ordering::SeqCst) {
                    tracing::warn!(
                        "battery {percent} % below {threshold} %: landing instead of '{cmd}'"
                    );
                    let _ = self.land_safely();
                }
                return Err(TelloError::LowBattery { percent, threshold });
            }
        }
        let mut io = inner.lock_io();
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
        inner.abort.store(true, Ordering::SeqCst);
        let text = Command::Emergency.to_string();
        // Send first, without the lock: the in-flight command may be a long movement.
        inner
            .socket
            .send_to(text.as_bytes(), inner.cfg.drone)
            .map_err(|source| TelloError::Send {
                command: text.clone(),
                drone: inner.cfg.drone,
                source,
            })?;
        inner.sent.fetch_add(1, Ordering::Relaxed);
        inner.airborne.store(false, Ordering::SeqCst);
        tracing::warn!("emergency sent: motors off");
        let mut io = inner.lock_io();
        inner.abort.store(false, Ordering::SeqCst);
        if let Some(r) = io.stash.take() {
            return Ok(Some(r));
        }
        let reply = inner
            .wait_reply(&mut io, &Command::Emergency, Duration::from_secs(1))
            .ok()
            .flatten();
        Ok(reply)
    }

    /// The safety path: abandon the command in flight, hover, and land, trying `land` up to
    /// `land_attempts` times. Run it on any error, on Ctrl-C and on low battery. Does nothing
    /// when the client knows the drone is on the ground.
    pub fn land_safely(&self) -> Result<(), TelloError> {
        let inner = &self.inner;
        if !inner.airborne.load(Ordering::SeqCst) {
            return Ok(());
        }
        tracing::warn!("landing (safety path)");
        inner.abort.store(true, Ordering::SeqCst);
        let mut io = inner.lock_io();
        inner.abort.store(false, Ordering::SeqCst);
        // `stop` makes a moving drone hover so that `land` is accepted; its answer is not needed.
        if let Err(e) = inner.transact(&mut io, &Command::Stop, true) {
            tracing::debug!("stop before landing: {e}");
        }
        let mut last = None;
        for attempt in 1..=inner.cfg.land_attempts.max(1) {
            match inner.transact(&mut io, &Command::Land, true) {
                Ok(_) => return Ok(()),
                Err(e) => {
                    tracing::warn!("land attempt {attempt}: {e}");
                    last = Some(e);
                }
            }
        }
        Err(last.expect("at least one attempt"))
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

    /// Feeds telemetry to the low-battery check; lands (and returns `LowBattery`) when the
    /// battery is below the limit while airborne.
    pub fn observe_state(&self, state: &State) -> Result<(), TelloError> {
        if let Some(b) = state.bat {
            self.inner.battery.store(b, Ordering::SeqCst);
        }
        self.check_battery()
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
            foreign: i.foreign.load(Ordering::Relaxed),
            stale_replies: i.stale.load(Ordering::Relaxed),
            keepalives: i.keepalives.load(Ordering::Relaxed),
        }
    }

    fn battery_below_limit(&self) -> Option<i32> {
        self.last_battery()
            .filter(|&b| b < self.inner.cfg.low_battery_percent as i32)
    }
}

impl Drop for Inner {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::SeqCst);
    }
}

/// Movements that need battery; `land`, `stop` and `emergency` are always allowed.
fn is_flight_motion(cmd: &Command) -> bool {
    cmd.class() == CommandClass::Motion
        && !matches!(
            cmd,
            Command::Land | Command::Stop | Command::Emergency | Command::Takeoff
        )
}

impl Inner {
    fn lock_io(&self) -> MutexGuard<'_, Io> {
        // A panic elsewhere must not stop us from landing: take the data anyway.
        self.io.lock().unwrap_or_else(|p| p.into_inner())
    }

    fn touch(&self) {
        *self.last_activity.lock().unwrap_or_else(|p| p.into_inner()) = Instant::now();
    }

    /// Sends `cmd` and waits for its reply, with retries for reads and settings. `safety`
    /// marks the landing path, which ignores the abort flag.
    fn transact(&self, io: &mut Io, cmd: &Command, safety: bool) -> Result<Reply, TelloError> {
        let text = cmd.to_string();
        self.drain(io);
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
        for attempt in 1..=attempts {
            if !safety && self.abort.load(Ordering::SeqCst) {
                return Err(TelloError::Aborted { command: text });
            }
            self.socket
                .send_to(text.as_bytes(), self.cfg.drone)
                .map_err(|source| TelloError::Send {
                    command: text.clone(),
                    drone: self.cfg.drone,
                    source,
                })?;
            self.sent.fetch_add(1, Ordering::Relaxed);
            self.touch();
            tracing::debug!("> {text} (attempt {attempt}, timeout {timeout:?})");
            if !cmd.expects_reply() {
                return Ok(Reply::Ok);
            }
            match self.wait_reply(io, cmd, timeout)? {
                Some(reply) => {
                    self.touch();
                    tracing::debug!("< {reply}");
                    return self.after_reply(io, cmd, reply);
                }
                None => {
                    io.tainted_until = Some(Instant::now() + self.cfg.late_reply_grace);
                    if attempt < attempts {
                        tracing::info!("no reply to '{text}' within {timeout:?}; re-sending (a read or setting is safe to repeat)");
                    }
                }
            }
        }
        Err(TelloError::Timeout {
            command: text,
            drone: self.cfg.drone,
            after: timeout,
            attempts,
            movement: cmd.class() == CommandClass::Motion,
        })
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

    /// Throws away replies that arrived before the command was sent: after a timeout, during the
    /// whole grace period; otherwise whatever is already queued.
    fn drain(&self, io: &mut Io) {
        io.stash = None;
        let mut buf = [0u8; 2048];
        if let Some(until) = io.tainted_until.take() {
            loop {
                let now = Instant::now();
                if now >= until {
                    break;
                }
                let _ = self.socket.set_read_timeout(Some(until - now));
                if let Ok((n, from)) = self.socket.recv_from(&mut buf) {
                    self.note_stray(&buf[..n], from);
                }
            }
        }
        if self.socket.set_nonblocking(true).is_ok() {
            while let Ok((n, from)) = self.socket.recv_from(&mut buf) {
                self.note_stray(&buf[..n], from);
            }
            let _ = self.socket.set_nonblocking(false);
        }
    }

    fn note_stray(&self, data: &[u8], from: SocketAddr) {
        if from == self.cfg.drone {
            self.stale.fetch_add(1, Ordering::Relaxed);
            tracing::info!(
                "late reply '{}' dropped (it belongs to an earlier command)",
                Reply::parse(data)
            );
        } else {
            self.foreign.fetch_add(1, Ordering::Relaxed);
            tracing::warn!(
                "datagram from {from} ignored: only {} may answer",
                self.cfg.drone
            );
        }
    }

    /// Waits up to `timeout` for a reply that fits `cmd`; `Ok(None)` on timeout.
    fn wait_reply(
        &self,
        io: &mut Io,
        cmd: &Command,
        timeout: Duration,
    ) -> Result<Option<Reply>, TelloError> {
        let deadline = Instant::now() + timeout;
        let mut buf = [0u8; 2048];
        loop {
            let now = Instant::now();
            if now >= deadline {
                return Ok(None);
            }
            if self.abort.load(Ordering::SeqCst) && !matches!(cmd, Command::Emergency) {
                return Err(TelloError::Aborted {
                    command: cmd.to_string(),
                });
            }
            // Short slices so that an abort (Ctrl-C, low battery) is seen quickly.
            let slice = (deadline - now).min(Duration::from_millis(50));
            let _ = self.socket.set_read_timeout(Some(slice));
            match self.socket.recv_from(&mut buf) {
                Ok((n, from)) => {
                    if from != self.cfg.drone {
                        self.foreign.fetch_add(1, Ordering::Relaxed);
                        tracing::warn!(
                            "datagram from {from} ignored: only {} may answer",
                            self.cfg.drone
                        );
                        continue;
                    }
                    let reply = Reply::parse(&buf[..n]);
                    if self.abort.load(Ordering::SeqCst) && !matches!(cmd, Command::Emergency) {
                        // Whoever is aborting us sent something; this may be its answer.
                        io.stash = Some(reply);
                        return Err(TelloError::Aborted {
                            command: cmd.to_string(),
                        });
                    }
                    if reply.fits(cmd) {
                        return Ok(Some(reply));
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
                // ICMP "port unreachable" from a previous send shows up here on some systems.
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
        if !inner.airborne.load(Ordering::SeqCst) {
            continue;
        }
        let idle = inner
            .last_activity
            .lock()
            .map(|t| t.elapsed())
            .unwrap_or_default();
        if idle < every {
            continue;
        }
        // A command in flight is activity enough; never wait behind it.
        let Ok(mut io) = inner.io.try_lock() else {
            continue;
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
}

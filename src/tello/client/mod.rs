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
//! for the first and shares its result), is never cut short by another abort, sends `land`
//! again until a reply that answers it or the telemetry shows the drone down (a failed send is
//! one more attempt), gives up only at its deadline (30 s from the first request), and from its
//! first moment the client refuses to take off or move again.

use std::net::{SocketAddr, UdpSocket};
use std::sync::atomic::{AtomicBool, AtomicI32, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::{Duration, Instant};

use super::command::{Command, Query};
use super::reply::Reply;
use super::state::{State, Telemetry};

mod config;
mod error;
mod exchange;
mod keepalive;
mod landing;

pub use config::{ClientConfig, DEFAULT_DRONE};
pub use error::TelloError;
use exchange::{Io, Wait};
use keepalive::keepalive_loop;
use landing::Landing;
pub use landing::LandingStep;

/// Counters of what the client saw, for logs and tests.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ClientStats {
    /// Commands sent, re-sends included.
    pub sent: u64,
    /// Datagrams from any address other than the drone's. The socket is connected to the
    /// drone, so the system drops them before they reach the client: this stays 0.
    pub foreign: u64,
    /// Replies thrown away because they answered an earlier command or did not fit.
    pub stale_replies: u64,
    /// Keep-alive reads sent while the drone hovered idle.
    pub keepalives: u64,
    /// Moves and take-offs reported lost because the telemetry showed no motion.
    pub lost_moves: u64,
    /// `land` attempts of the safety path.
    pub land_attempts: u64,
}

struct Inner {
    cfg: ClientConfig,
    socket: UdpSocket,
    local: SocketAddr,
    io: Mutex<Io>,
    /// The client's belief that the drone is flying; read it through [`Inner::airborne`], which
    /// lets fresh telemetry overrule it.
    airborne: AtomicBool,
    /// When the belief last changed: telemetry older than that cannot overrule it.
    belief_at: Mutex<Instant>,
    /// The first request of the landing now running (or about to): its hard deadline counts
    /// from here, whoever asks again while it runs.
    landing_requested: Mutex<Option<Instant>>,
    /// What the safety path sent and heard, for the pilot to show ([`Client::take_landing_steps`]).
    landing_log: Mutex<Vec<LandingStep>>,
    /// When a take-off was last answered `error`: the drone may be rising anyway, so the safety
    /// path looks at the telemetry before it believes the drone is down.
    takeoff_refused: Mutex<Option<Instant>>,
    /// `fail_first_send` commands whose first send has already been failed.
    failed_sends: Mutex<Vec<String>>,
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
            belief_at: Mutex::new(Instant::now()),
            landing_requested: Mutex::new(None),
            landing_log: Mutex::new(Vec::new()),
            takeoff_refused: Mutex::new(None),
            failed_sends: Mutex::new(Vec::new()),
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

    /// The settings the client was built with.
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
                if inner.airborne() {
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

    /// Takes off (waits for the drone's `ok`, up to the take-off timeout).
    pub fn takeoff(&self) -> Result<(), TelloError> {
        self.send(&Command::Takeoff).map(|_| ())
    }

    /// Sends `land` once and waits for its `ok`; a landing that must succeed whatever happens is
    /// [`Client::land_safely`].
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

    /// Checks with `sdk?` that the drone speaks SDK 3.0 (the reply is `30` or more), which a
    /// swarm needs: only SDK 3.0's `port` gives each drone its own video port in station mode.
    /// A drone that does not know `sdk?`, or answers less, is [`TelloError::NoSdk30`].
    pub fn require_sdk30(&self) -> Result<u32, TelloError> {
        let drone = self.inner.cfg.drone;
        let no = |reply: String| TelloError::NoSdk30 { drone, reply };
        match self.send(&Command::Read(Query::Sdk)) {
            Ok(Reply::Value(v)) => match v.trim().parse::<u32>() {
                Ok(n) if n >= 30 => Ok(n),
                _ => Err(no(v)),
            },
            Ok(other) => Err(no(other.to_string())),
            Err(TelloError::Refused { reply, .. }) => Err(no(reply.to_string())),
            Err(e) => Err(e),
        }
    }

    /// Checks with `sn?` that the drone is the one expected (a swarm file may name each serial,
    /// so that two drones swapped by the router's DHCP are not flown each other's missions).
    pub fn require_serial(&self, expected: &str) -> Result<(), TelloError> {
        let got = self.query(Query::Sn)?;
        if got.trim().eq_ignore_ascii_case(expected.trim()) {
            Ok(())
        } else {
            Err(TelloError::WrongSerial {
                drone: self.inner.cfg.drone,
                expected: expected.to_string(),
                got: got.trim().to_string(),
            })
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
        inner.set_belief(false);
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

    /// Whether the drone may be flying. The client's belief is set on take-off (also one that
    /// timed out or was answered `error`: the drone may have risen anyway) and cleared by a
    /// landing or an emergency; with telemetry attached, a fresh packet showing the drone in
    /// the air (height above 0 or ToF above the ground's) overrules a belief that it is down, so
    /// the flight loop and the keep-alive land a drone that took off against an `error`.
    pub fn is_airborne(&self) -> bool {
        self.inner.airborne()
    }

    /// Overrides what the client believes (e.g. after reading the state).
    pub fn set_airborne(&self, airborne: bool) {
        self.inner.set_belief(airborne);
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

    /// Counters so far, for logs and tests.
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

/// How new telemetry must be to overrule the airborne belief, and how long after a change of
/// belief packets are still ignored (they may have left the drone before the change).
const STATE_FRESH: Duration = Duration::from_secs(1);
const BELIEF_SETTLE: Duration = Duration::from_millis(300);

/// Movements that need battery; `land`, `stop` and `emergency` are always allowed.
fn is_flight_motion(cmd: &Command) -> bool {
    cmd.is_movement()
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

    /// The airborne belief, overruled by fresh telemetry showing the drone in the air (see
    /// [`Client::is_airborne`]); the belief follows the evidence.
    fn airborne(&self) -> bool {
        if self.airborne.load(Ordering::SeqCst) {
            return true;
        }
        let Some(t) = self.telemetry().and_then(|t| t.latest()) else {
            return false;
        };
        let since = *lock(&self.belief_at);
        let evidence = t.arrived.elapsed() < STATE_FRESH
            && t.arrived > since + BELIEF_SETTLE
            && t.state.airborne() == Some(true);
        if evidence {
            tracing::warn!(
                "the telemetry shows the drone in the air (height {} cm, ToF {} cm) though the client believed it down: taken as airborne",
                t.state.h.unwrap_or(0),
                t.state.tof.unwrap_or(0)
            );
            self.set_belief(true);
        }
        evidence
    }

    fn set_belief(&self, airborne: bool) {
        let mut at = lock(&self.belief_at);
        self.airborne.store(airborne, Ordering::SeqCst);
        *at = Instant::now();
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
        if self.cfg.fail_first_send.iter().any(|c| c == text) {
            let mut failed = lock(&self.failed_sends);
            if !failed.iter().any(|c| c == text) {
                failed.push(text.to_string());
                tracing::warn!("'{text}': send failed on purpose (fail_first_send)");
                return Err(err(std::io::Error::from(
                    std::io::ErrorKind::NetworkUnreachable,
                )));
            }
        }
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
}

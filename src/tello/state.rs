//! State telemetry: the `key:value;` packets the drone sends to UDP 8890 about every 100 ms.
//!
//! Firmware versions and the SDK guides disagree on the exact text (pad fields present or not,
//! a missing colon after `vgy`, a space before `time`), so the parser is lenient: every pair it
//! understands is kept, unknown keys are kept as text, and anything else is counted and skipped.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::net::{SocketAddr, UdpSocket};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// One telemetry packet. Fields are `None` when the packet did not carry them (or carried
/// something unreadable), so that a missing value is never mistaken for a zero. Serialises
/// with the SDK's field names (the browser view sends it as JSON).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct State {
    /// Mission pad id; −1 (none seen) or −2 (detection off) when no pad.
    pub mid: Option<i32>,
    /// Position relative to the pad (cm); −100/−200 without a pad.
    pub x: Option<i32>,
    /// Position relative to the pad (cm), y.
    pub y: Option<i32>,
    /// Position relative to the pad (cm), z.
    pub z: Option<i32>,
    /// Pitch, roll, yaw relative to the pad (degrees).
    pub mpry: Option<[i32; 3]>,
    /// Attitude (degrees).
    pub pitch: Option<i32>,
    /// Roll, degrees.
    pub roll: Option<i32>,
    /// Yaw, degrees.
    pub yaw: Option<i32>,
    /// Speed per axis.
    pub vgx: Option<i32>,
    /// Speed along y.
    pub vgy: Option<i32>,
    /// Speed along z.
    pub vgz: Option<i32>,
    /// Lowest and highest temperature (°C).
    pub templ: Option<i32>,
    /// Highest temperature (°C).
    pub temph: Option<i32>,
    /// Time-of-flight distance to the ground (cm); about 10 when landed.
    pub tof: Option<i32>,
    /// Height (cm).
    pub h: Option<i32>,
    /// Battery (%).
    pub bat: Option<i32>,
    /// Barometer altitude (m).
    pub baro: Option<f32>,
    /// Motor-on time (s).
    pub time: Option<i32>,
    /// Acceleration (0.001 g); agz ≈ −1000 at rest.
    pub agx: Option<f32>,
    /// Acceleration along y (0.001 g).
    pub agy: Option<f32>,
    /// Acceleration along z (0.001 g).
    pub agz: Option<f32>,
    /// Keys this parser does not know, with their raw values (newer firmware adds fields).
    pub extra: BTreeMap<String, String>,
    /// Pairs that could not be read at all (no key, empty or unreadable value).
    pub skipped: usize,
}

/// A packet with nothing readable in it.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("state packet has no 'key:value;' field that could be read ({len} bytes): is something else sending to the state port?")]
pub struct StateError {
    /// The packet's length.
    pub len: usize,
}

fn parse_i32(v: &str) -> Option<i32> {
    let t = v.trim();
    if let Ok(n) = t.parse::<i32>() {
        return Some(n);
    }
    // Some firmware writes integers as floats ("0.00").
    let f = t.parse::<f64>().ok().filter(|f| f.is_finite())?;
    if f.abs() < i32::MAX as f64 {
        Some(f.round() as i32)
    } else {
        None
    }
}

fn parse_f32(v: &str) -> Option<f32> {
    v.trim().parse::<f32>().ok().filter(|f| f.is_finite())
}

/// Splits a pair: `key:value`, or the guide's typo `vgy0` (letters then a number, no colon).
fn split_pair(pair: &str) -> Option<(String, &str)> {
    if let Some((k, v)) = pair.split_once(':') {
        let k = k.trim();
        if k.is_empty() {
            return None;
        }
        return Some((k.to_ascii_lowercase(), v));
    }
    let t = pair.trim();
    let end = t.find(|c: char| !c.is_ascii_alphabetic())?;
    if end == 0 {
        return None;
    }
    let (k, v) = t.split_at(end);
    if v.trim().parse::<f64>().is_ok() {
        Some((k.to_ascii_lowercase(), v))
    } else {
        None
    }
}

impl State {
    /// Parses a packet leniently. Fails only when not one field could be read.
    pub fn parse(bytes: &[u8]) -> Result<State, StateError> {
        let text = String::from_utf8_lossy(bytes);
        Self::parse_str(&text).map_err(|_| StateError { len: bytes.len() })
    }

    /// As [`State::parse`], from text.
    pub fn parse_str(text: &str) -> Result<State, StateError> {
        let mut s = State::default();
        let mut read = 0usize;
        for raw in text.split(';') {
            let pair = raw.trim_matches(|c: char| c.is_whitespace() || c == '\0');
            if pair.is_empty() {
                continue;
            }
            let Some((key, value)) = split_pair(pair) else {
                s.skipped += 1;
                continue;
            };
            let value = value.trim();
            if value.is_empty() {
                s.skipped += 1;
                continue;
            }
            let ok = match key.as_str() {
                "mid" => set(&mut s.mid, parse_i32(value)),
                "x" => set(&mut s.x, parse_i32(value)),
                "y" => set(&mut s.y, parse_i32(value)),
                "z" => set(&mut s.z, parse_i32(value)),
                "mpry" => {
                    let parts: Vec<Option<i32>> = value.split(',').map(parse_i32).collect();
                    match parts.as_slice() {
                        [Some(a), Some(b), Some(c)] => {
                            s.mpry = Some([*a, *b, *c]);
                            true
                        }
                        _ => false,
                    }
                }
                "pitch" => set(&mut s.pitch, parse_i32(value)),
                "roll" => set(&mut s.roll, parse_i32(value)),
                "yaw" => set(&mut s.yaw, parse_i32(value)),
                "vgx" => set(&mut s.vgx, parse_i32(value)),
                "vgy" => set(&mut s.vgy, parse_i32(value)),
                "vgz" => set(&mut s.vgz, parse_i32(value)),
                "templ" => set(&mut s.templ, parse_i32(value)),
                "temph" => set(&mut s.temph, parse_i32(value)),
                "tof" => set(&mut s.tof, parse_i32(value)),
                "h" => set(&mut s.h, parse_i32(value)),
                "bat" => set(&mut s.bat, parse_i32(value)),
                "baro" => set(&mut s.baro, parse_f32(value)),
                "time" => set(&mut s.time, parse_i32(value)),
                "agx" => set(&mut s.agx, parse_f32(value)),
                "agy" => set(&mut s.agy, parse_f32(value)),
                "agz" => set(&mut s.agz, parse_f32(value)),
                _ => {
                    if key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                        s.extra.insert(key, value.to_string());
                        true
                    } else {
                        false
                    }
                }
            };
            if ok {
                read += 1;
            } else {
                s.skipped += 1;
            }
        }
        if read == 0 {
            return Err(StateError { len: text.len() });
        }
        Ok(s)
    }

    /// Whether the packet says the drone is flying: height above the ground, or motors on and
    /// the time-of-flight sensor well above its landed reading.
    pub fn airborne(&self) -> Option<bool> {
        match (self.h, self.tof) {
            (Some(h), _) if h > 0 => Some(true),
            (_, Some(t)) if t > 30 => Some(true),
            (Some(_), _) | (_, Some(_)) => Some(false),
            _ => None,
        }
    }

    /// Whether this packet shows motion since `earlier`: any speed, or a change of height or
    /// heading of 3 (cm, degrees) or more. The values come from the network, so the arithmetic
    /// is done in i64, which no pair of i32s overflows.
    pub fn moved_since(&self, earlier: &State) -> bool {
        let speed = [self.vgx, self.vgy, self.vgz]
            .iter()
            .any(|v| v.is_some_and(|v| v != 0));
        let dh = match (earlier.h, self.h) {
            (Some(x), Some(y)) => (i64::from(x) - i64::from(y)).abs() >= 3,
            _ => false,
        };
        let dyaw = match (earlier.yaw, self.yaw) {
            (Some(x), Some(y)) => {
                let d = (i64::from(x) - i64::from(y)).rem_euclid(360);
                d.min(360 - d) >= 3
            }
            _ => false,
        };
        speed || dh || dyaw
    }

    /// SDK 2.0 wire text (pad fields included when `mid` is set): what the simulator sends.
    pub fn to_wire(&self) -> String {
        let mut out = String::with_capacity(200);
        let i = |v: Option<i32>| v.unwrap_or(0);
        let f = |v: Option<f32>| v.unwrap_or(0.0);
        if let Some(mid) = self.mid {
            let m = self.mpry.unwrap_or([0, 0, 0]);
            let _ = write!(
                out,
                "mid:{mid};x:{};y:{};z:{};mpry:{},{},{};",
                i(self.x),
                i(self.y),
                i(self.z),
                m[0],
                m[1],
                m[2]
            );
        }
        let _ = write!(
            out,
            "pitch:{};roll:{};yaw:{};vgx:{};vgy:{};vgz:{};templ:{};temph:{};tof:{};h:{};bat:{};baro:{:.2};time:{};agx:{:.2};agy:{:.2};agz:{:.2};",
            i(self.pitch),
            i(self.roll),
            i(self.yaw),
            i(self.vgx),
            i(self.vgy),
            i(self.vgz),
            i(self.templ),
            i(self.temph),
            i(self.tof),
            i(self.h),
            i(self.bat),
            f(self.baro),
            i(self.time),
            f(self.agx),
            f(self.agy),
            f(self.agz),
        );
        for (k, v) in &self.extra {
            let _ = write!(out, "{k}:{v};");
        }
        out.push_str("\r\n");
        out
    }
}

fn set<T>(slot: &mut Option<T>, v: Option<T>) -> bool {
    match v {
        Some(v) => {
            *slot = Some(v);
            true
        }
        None => false,
    }
}

/// A state with the time it arrived.
#[derive(Debug, Clone)]
pub struct TimedState {
    /// What the drone reported.
    pub state: State,
    /// When it arrived: how stale telemetry is judged.
    pub arrived: Instant,
    /// Who sent it.
    pub from: SocketAddr,
}

/// Where and how to listen for telemetry.
#[derive(Debug, Clone)]
pub struct StateListenerConfig {
    /// Local address; the drone sends to port 8890 of the host.
    pub bind: SocketAddr,
    /// Accept packets only from this IP (the drone's); `None` accepts any sender.
    pub from_ip: Option<std::net::IpAddr>,
    /// A state older than this is stale (the link or the drone is gone).
    pub stale_after: Duration,
}

impl Default for StateListenerConfig {
    fn default() -> Self {
        StateListenerConfig {
            bind: SocketAddr::from(([0, 0, 0, 0], 8890)),
            from_ip: None,
            stale_after: Duration::from_secs(1),
        }
    }
}

/// Counters of what the listener received.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct StateStats {
    /// Packets read.
    pub packets: u64,
    /// Packets with nothing readable in them.
    pub malformed: u64,
    /// Packets from another address than the drone's, ignored.
    pub foreign: u64,
}

/// Could not listen for telemetry.
#[derive(Debug, thiserror::Error)]
#[error("cannot listen for Tello state on {addr}: {source} (is another hopdrone or Tello app already using the port? Choose another with --state-port)")]
pub struct ListenError {
    /// The address asked for.
    pub addr: SocketAddr,
    /// What the OS said.
    #[source]
    pub source: std::io::Error,
}

struct Shared {
    latest: Mutex<Option<TimedState>>,
    counts: Arc<StateCounts>,
    stop: AtomicBool,
}

/// What a state socket received, counted by its receiving thread.
#[derive(Debug, Default)]
pub(crate) struct StateCounts {
    packets: AtomicU64,
    malformed: AtomicU64,
    foreign: AtomicU64,
}

impl StateCounts {
    /// The counters as they stand.
    pub(crate) fn snapshot(&self) -> StateStats {
        StateStats {
            packets: self.packets.load(Ordering::Relaxed),
            malformed: self.malformed.load(Ordering::Relaxed),
            foreign: self.foreign.load(Ordering::Relaxed),
        }
    }
}

/// Binds a state socket and receives on a thread named `name` until `stop` is set: one drone's
/// listener and a swarm's shared socket differ only in where a packet goes. `route` says whose
/// packet a sender's is (`None`: no drone's, counted as foreign and dropped); `deliver` gets each
/// readable packet with its route and arrival time. The short read timeout lets the thread see
/// `stop`; a socket error is logged and the loop goes on, since telemetry that stops is what the
/// client watches for, not a reason to end the thread.
pub(crate) fn spawn_receiver<R>(
    name: &str,
    bind: SocketAddr,
    stop: impl Fn() -> bool + Send + 'static,
    counts: Arc<StateCounts>,
    route: impl Fn(SocketAddr) -> Option<R> + Send + 'static,
    deliver: impl Fn(R, State, SocketAddr, Instant) + Send + 'static,
) -> Result<(SocketAddr, JoinHandle<()>), ListenError> {
    let err = |source| ListenError { addr: bind, source };
    let socket = UdpSocket::bind(bind).map_err(err)?;
    socket
        .set_read_timeout(Some(Duration::from_millis(50)))
        .map_err(err)?;
    let local = socket.local_addr().map_err(err)?;
    let thread = std::thread::Builder::new()
        .name(name.into())
        .spawn(move || {
            let mut buf = [0u8; 2048];
            while !stop() {
                let (n, from) = match socket.recv_from(&mut buf) {
                    Ok(x) => x,
                    Err(e)
                        if matches!(
                            e.kind(),
                            std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
                        ) =>
                    {
                        continue
                    }
                    Err(e) => {
                        tracing::debug!("state socket {local}: {e}");
                        std::thread::sleep(Duration::from_millis(10));
                        continue;
                    }
                };
                let arrived = Instant::now();
                let Some(to) = route(from) else {
                    counts.foreign.fetch_add(1, Ordering::Relaxed);
                    tracing::debug!("state packet from {from} ignored (no drone of ours)");
                    continue;
                };
                match State::parse(&buf[..n]) {
                    Ok(state) => {
                        counts.packets.fetch_add(1, Ordering::Relaxed);
                        deliver(to, state, from, arrived);
                    }
                    Err(e) => {
                        counts.malformed.fetch_add(1, Ordering::Relaxed);
                        tracing::debug!("{from}: {e}");
                    }
                }
            }
        })
        .map_err(err)?;
    Ok((local, thread))
}

impl Shared {
    fn store(&self, state: State, from: SocketAddr, arrived: Instant) {
        if let Ok(mut l) = self.latest.lock() {
            *l = Some(TimedState {
                state,
                arrived,
                from,
            });
        }
    }
}

/// A read-only view of a listener's newest packet that any thread can hold: the client watches
/// it while it waits for a move (a lost move shows as no motion) and while it lands.
#[derive(Clone)]
pub struct Telemetry {
    shared: Arc<Shared>,
}

impl Telemetry {
    /// The newest state, however old.
    pub fn latest(&self) -> Option<TimedState> {
        self.shared.latest.lock().ok().and_then(|l| l.clone())
    }

    /// Telemetry fed by hand instead of by a socket of its own: what one state socket shared by
    /// several drones hands each drone's client (sorted by sender), and what tests feed.
    pub fn manual() -> (Telemetry, TelemetryFeed) {
        let shared = Arc::new(Shared {
            latest: Mutex::new(None),
            counts: Arc::default(),
            stop: AtomicBool::new(false),
        });
        (
            Telemetry {
                shared: shared.clone(),
            },
            TelemetryFeed { shared },
        )
    }
}

/// The writing end of [`Telemetry::manual`].
#[derive(Clone)]
pub struct TelemetryFeed {
    shared: Arc<Shared>,
}

impl TelemetryFeed {
    /// Makes `state` the newest packet, arrived now from `from`.
    pub fn publish(&self, state: State, from: SocketAddr) {
        self.publish_at(state, from, Instant::now());
    }

    /// Makes `state` the newest packet, arrived at `arrived` (when a socket read it).
    pub(crate) fn publish_at(&self, state: State, from: SocketAddr, arrived: Instant) {
        self.shared.counts.packets.fetch_add(1, Ordering::Relaxed);
        self.shared.store(state, from, arrived);
    }
}

impl std::fmt::Debug for Telemetry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Telemetry").finish_non_exhaustive()
    }
}

/// Receives state packets on a background thread and keeps only the newest, so the caller
/// always sees current telemetry and can tell when it has stopped coming.
pub struct StateListener {
    shared: Arc<Shared>,
    local: SocketAddr,
    stale_after: Duration,
    thread: Option<JoinHandle<()>>,
}

impl StateListener {
    /// Binds and starts the receiving thread.
    pub fn start(cfg: StateListenerConfig) -> Result<StateListener, ListenError> {
        let shared = Arc::new(Shared {
            latest: Mutex::new(None),
            counts: Arc::default(),
            stop: AtomicBool::new(false),
        });
        let from_ip = cfg.from_ip;
        let (stop, sh) = (shared.clone(), shared.clone());
        let (local, thread) = spawn_receiver(
            "tello-state",
            cfg.bind,
            move || stop.stop.load(Ordering::Relaxed),
            shared.counts.clone(),
            move |from| from_ip.is_none_or(|ip| ip == from.ip()).then_some(()),
            move |(), state, from, arrived| sh.store(state, from, arrived),
        )?;
        Ok(StateListener {
            shared,
            local,
            stale_after: cfg.stale_after,
            thread: Some(thread),
        })
    }

    /// The address actually bound (useful with port 0).
    pub fn local_addr(&self) -> SocketAddr {
        self.local
    }

    /// The newest state, however old.
    pub fn latest(&self) -> Option<TimedState> {
        self.shared.latest.lock().ok().and_then(|l| l.clone())
    }

    /// A view of the newest state for other threads (see [`Telemetry`]).
    pub fn telemetry(&self) -> Telemetry {
        Telemetry {
            shared: self.shared.clone(),
        }
    }

    /// The newest state if it arrived within the staleness limit.
    pub fn fresh(&self) -> Option<TimedState> {
        self.latest()
            .filter(|t| t.arrived.elapsed() <= self.stale_after)
    }

    /// True when no state arrived within the staleness limit (or none ever).
    pub fn is_stale(&self) -> bool {
        self.fresh().is_none()
    }

    /// Waits until a state newer than `after` arrives (or `timeout` passes).
    pub fn wait_newer(&self, after: Option<Instant>, timeout: Duration) -> Option<TimedState> {
        let deadline = Instant::now() + timeout;
        loop {
            if let Some(t) = self.latest() {
                if after.is_none_or(|a| t.arrived > a) {
                    return Some(t);
                }
            }
            if Instant::now() >= deadline {
                return None;
            }
            std::thread::sleep(Duration::from_millis(5));
        }
    }

    /// Counters so far, for logs and tests.
    pub fn stats(&self) -> StateStats {
        self.shared.counts.snapshot()
    }
}

impl Drop for StateListener {
    fn drop(&mut self) {
        self.shared.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The SDK 2.0 guide's sample with mission pads on.
    const SDK20: &str = "mid:-1;x:0;y:0;z:0;mpry:0,0,0;pitch:0;roll:0;yaw:0;vgx:0;vgy:0;vgz:0;templ:50;temph:54;tof:10;h:0;bat:51;baro:147.94;time:0;agx:54.00;agy:28.00;agz:-1004.00;\r\n";
    /// SDK 1.3 style, no pad fields.
    const SDK13: &str = "pitch:1;roll:-2;yaw:93;vgx:0;vgy:0;vgz:0;templ:62;temph:65;tof:10;h:0;bat:87;baro:-51.48;time:0;agx:-7.00;agy:4.00;agz:-999.00;\r\n";
    /// The guide's typos: no colon after vgy, a space before time.
    const TYPO: &str = "pitch:%d;roll:%d;yaw:%d;vgx:%d;vgy%d;vgz:%d;templ:%d;temph:%d;tof:%d;h:%d;bat:%d;baro:%.2f; time:%d;agx:%.2f;agy:%.2f;agz:%.2f;";

    #[test]
    fn parses_the_sdk_20_sample() {
        let s = State::parse(SDK20.as_bytes()).unwrap();
        assert_eq!(s.mid, Some(-1));
        assert_eq!(s.mpry, Some([0, 0, 0]));
        assert_eq!(s.templ, Some(50));
        assert_eq!(s.temph, Some(54));
        assert_eq!(s.tof, Some(10));
        assert_eq!(s.bat, Some(51));
        assert_eq!(s.baro, Some(147.94));
        assert_eq!(s.agz, Some(-1004.0));
        assert_eq!(s.skipped, 0);
        assert!(s.extra.is_empty());
        assert_eq!(s.airborne(), Some(false));
    }

    #[test]
    fn parses_sdk_13_without_pads() {
        let s = State::parse(SDK13.as_bytes()).unwrap();
        assert_eq!(s.mid, None);
        assert_eq!(s.x, None);
        assert_eq!(s.yaw, Some(93));
        assert_eq!(s.roll, Some(-2));
        assert_eq!(s.bat, Some(87));
        assert_eq!(s.baro, Some(-51.48));
        assert_eq!(s.skipped, 0);
    }

    #[test]
    fn tolerates_the_guides_typos() {
        let filled = TYPO.replace("%.2f", "1.50").replace("%d", "7");
        let s = State::parse(filled.as_bytes()).unwrap();
        assert_eq!(s.vgy, Some(7), "missing colon after vgy");
        assert_eq!(s.time, Some(7), "space before time");
        assert_eq!(s.agz, Some(1.5));
        assert_eq!(s.skipped, 0);
        // The unfilled template itself: every value unreadable, so an error, not a panic.
        assert!(State::parse(TYPO.as_bytes()).is_err());
    }

    #[test]
    fn keeps_unknown_keys_and_skips_bad_pairs() {
        let s = State::parse(b"bat:40;newkey:abc;h:;:5;yaw:x;nocolon;mpry:1,2;tof:33").unwrap();
        assert_eq!(s.bat, Some(40));
        assert_eq!(s.tof, Some(33), "last pair without ';' is read too");
        assert_eq!(s.extra.get("newkey").map(String::as_str), Some("abc"));
        assert_eq!(s.h, None);
        assert_eq!(s.yaw, None);
        assert_eq!(s.mpry, None);
        assert_eq!(s.skipped, 5); // h empty, no key, yaw bad, nocolon, mpry short
        assert_eq!(s.airborne(), Some(true));
    }

    #[test]
    fn garbage_is_an_error() {
        assert!(State::parse(b"").is_err());
        assert!(State::parse(b";;;\r\n").is_err());
        assert!(State::parse(&[0xff, 0x00, 0x13, 0x88]).is_err());
        assert!(State::parse(b"hello world").is_err());
        // SDK 3.0 values: mid -2, x -200.
        let s = State::parse(b"mid:-2;x:-200;y:-200;z:-200;mpry:0,0,0;bat:9;").unwrap();
        assert_eq!((s.mid, s.x, s.bat), (Some(-2), Some(-200), Some(9)));
    }

    #[test]
    fn wire_text_round_trips() {
        let s = State::parse(SDK20.as_bytes()).unwrap();
        let again = State::parse(s.to_wire().as_bytes()).unwrap();
        assert_eq!(again, s);
        let s13 = State::parse(SDK13.as_bytes()).unwrap();
        assert!(!s13.to_wire().contains("mid"));
        assert_eq!(State::parse(s13.to_wire().as_bytes()).unwrap(), s13);
    }

    proptest! {
        #[test]
        fn never_panics(bytes in proptest::collection::vec(any::<u8>(), 0..300)) {
            let _ = State::parse(&bytes);
        }

        #[test]
        fn never_panics_on_near_misses(s in "([a-z]{0,6}[: ]?[-0-9.,]{0,8};?){0,12}") {
            if let Ok(st) = State::parse(s.as_bytes()) {
                prop_assert!(st.skipped <= s.len());
            }
        }
    }

    #[test]
    fn listener_keeps_the_newest_and_reports_staleness() {
        let l = StateListener::start(StateListenerConfig {
            bind: "127.0.0.1:0".parse().unwrap(),
            from_ip: Some("127.0.0.1".parse().unwrap()),
            stale_after: Duration::from_millis(300),
        })
        .unwrap();
        assert!(l.is_stale(), "nothing received yet");
        let tx = UdpSocket::bind("127.0.0.1:0").unwrap();
        tx.send_to(b"bat:80;h:10;", l.local_addr()).unwrap();
        tx.send_to(b"garbage", l.local_addr()).unwrap();
        tx.send_to(b"bat:79;h:12;", l.local_addr()).unwrap();
        let deadline = Instant::now() + Duration::from_secs(2);
        while l.stats().packets + l.stats().malformed < 3 && Instant::now() < deadline {
            std::thread::sleep(Duration::from_millis(5));
        }
        let st = l.stats();
        assert_eq!((st.packets, st.malformed), (2, 1));
        let t = l.fresh().expect("fresh state");
        assert_eq!(t.state.bat, Some(79));
        assert!(!l.is_stale());
        std::thread::sleep(Duration::from_millis(400));
        assert!(l.is_stale(), "no state for longer than the limit");
        assert_eq!(
            l.latest().unwrap().state.h,
            Some(12),
            "old state still readable"
        );
    }

    #[test]
    fn motion_between_extreme_values_is_computed_without_overflow() {
        let at = |h: i32, yaw: i32| State {
            h: Some(h),
            yaw: Some(yaw),
            ..State::default()
        };
        let mut checked = 0;
        for (a, b, moved) in [
            (at(i32::MIN, 0), at(i32::MAX, 0), true),
            (at(i32::MAX, 0), at(i32::MIN, 0), true),
            (at(0, i32::MIN), at(0, i32::MAX), true),
            (at(0, i32::MAX), at(0, i32::MAX), false),
            (at(100, 359), at(101, 1), false),
            (at(100, 358), at(100, 1), true),
        ] {
            assert_eq!(b.moved_since(&a), moved, "{a:?} -> {b:?}");
            checked += 1;
        }
        assert_eq!(checked, 6);
    }
}

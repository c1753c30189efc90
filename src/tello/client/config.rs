//! What the client needs to know about the drone and its clock; `Default` is a real Tello.

use std::net::SocketAddr;
use std::time::Duration;

use crate::tello::command::{Command, CommandClass, Query};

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
    /// How long [`Client::land_safely`](super::Client::land_safely) keeps trying to land while
    /// the drone may be airborne: a hard deadline from the first landing request.
    pub landing_retry_for: Duration,
    /// `land` is sent again when neither its reply nor telemetry has come for this long, and
    /// this long after a refusal (a second `land` is harmless, unlike a second move).
    pub land_retry_pause: Duration,
    /// When the safety `stop` got no reply at all within `safety_stop_timeout`, its reply (and
    /// the cut-short move's) may still come this long after it was sent, and is not taken for
    /// `land`'s: a link whose replies lag more than a second must not end a landing early.
    pub landing_late_reply: Duration,
    /// Timeout of the `stop` sent before a safety landing (its answer is not needed).
    pub safety_stop_timeout: Duration,
    /// With telemetry attached, a move (or take-off) whose reply has not come is taken as lost
    /// after this long without motion in the telemetry. Must be well inside the drone's 15 s
    /// auto-land; `Duration::ZERO` turns the check off.
    pub lost_move_after: Duration,
    /// For tests and `bench chaos` only: the first send of each of these commands (wire text,
    /// e.g. `stop`) fails as if the network were unreachable. Empty in every real flight.
    pub fail_first_send: Vec<String>,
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
            landing_late_reply: Duration::from_secs(5),
            fail_first_send: Vec::new(),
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

//! Typed Tello SDK 2.0 commands, and the SDK 3.0 settings a swarm needs (`port`, `setfps`,
//! `setbitrate`, `setresolution`: each drone its own ports and a video light enough for many).
//!
//! A [`Command`] is checked against the SDK's argument ranges ([`Command::validate`]) before the
//! client sends it, so that a typo in a mission file is a clear local error instead of an
//! `error` from a hovering drone. `Display` writes the exact wire text and `FromStr` reads it
//! back (and validates), so mission files, the CLI and the simulator all share one parser.
//!
//! One table (`wire::SPECS`: each command word, its arguments and their ranges) drives parsing,
//! the arity and range errors and `Display`; what a range per argument cannot say (the dead
//! zone, the arc radius) is checked beside it in `validate`. This file holds the commands, their
//! ranges and how the client treats them; `wire.rs` the table and the text both ways.

mod wire;

use std::fmt;
use std::str::FromStr;
use std::time::Duration;

pub use wire::parse_unchecked;
use wire::{Arg, Spec, Value};

/// Shortest and longest single move (cm).
pub const MOVE_CM: (u32, u32) = (20, 500);
/// Smallest and largest turn (degrees).
pub const TURN_DEG: (u32, u32) = (1, 360);
/// `speed` and `go`/`jump` speed range (cm/s).
pub const SPEED_CM_S: (u32, u32) = (10, 100);
/// `curve` speed range (cm/s).
pub const CURVE_SPEED_CM_S: (u32, u32) = (10, 60);
/// Coordinate range of `go`, `curve` and `jump` (cm).
pub const COORD_CM: i32 = 500;
/// A target with every coordinate within this of the origin is refused by the drone (cm).
pub const DEAD_ZONE_CM: i32 = 20;
/// `curve` arc radius range (cm).
pub const CURVE_RADIUS_CM: (f64, f64) = (50.0, 1000.0);
/// `rc` channel range.
pub const RC_RANGE: i32 = 100;
/// Ports SDK 3.0's `port` accepts (the privileged ones are refused).
pub const PORT_RANGE: (u16, u16) = (1025, 65535);
/// `setbitrate` codes: 0 lets the drone choose, 1..=5 are Mbit/s.
pub const BITRATE_CODES: (u8, u8) = (0, 5);

/// SDK 3.0 `setfps`: the camera's frame rate, by name as the SDK spells it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Fps {
    /// 5 frames per second.
    Low,
    /// 15 frames per second.
    Middle,
    /// 30 frames per second (the drone's default).
    High,
}

impl Fps {
    /// Every setting, in the SDK's order.
    pub const ALL: [Fps; 3] = [Fps::Low, Fps::Middle, Fps::High];

    /// The SDK keyword.
    pub fn word(self) -> &'static str {
        match self {
            Fps::Low => "low",
            Fps::Middle => "middle",
            Fps::High => "high",
        }
    }

    /// Frames per second this setting streams.
    pub fn per_second(self) -> u32 {
        match self {
            Fps::Low => 5,
            Fps::Middle => 15,
            Fps::High => 30,
        }
    }
}

/// SDK 3.0 `setresolution`: 480p or 720p video.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Resolution {
    /// 480p.
    Low,
    /// 720p (960×720, the drone's default).
    High,
}

impl Resolution {
    /// Every setting, in the SDK's order.
    pub const ALL: [Resolution; 2] = [Resolution::Low, Resolution::High];

    /// The SDK keyword.
    pub fn word(self) -> &'static str {
        match self {
            Resolution::Low => "low",
            Resolution::High => "high",
        }
    }

    /// Width and height of the stream in pixels (the Tello's 4:3 picture).
    pub fn size(self) -> (u32, u32) {
        match self {
            Resolution::Low => (640, 480),
            Resolution::High => (960, 720),
        }
    }
}

/// Direction of a straight move.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Direction {
    /// `up`.
    Up,
    /// `down`.
    Down,
    /// `left`.
    Left,
    /// `right`.
    Right,
    /// `forward`.
    Forward,
    /// `back`.
    Back,
}

impl Direction {
    /// Every direction, for tables and property tests.
    pub const ALL: [Direction; 6] = [
        Direction::Up,
        Direction::Down,
        Direction::Left,
        Direction::Right,
        Direction::Forward,
        Direction::Back,
    ];

    /// The SDK keyword.
    pub fn word(self) -> &'static str {
        match self {
            Direction::Up => "up",
            Direction::Down => "down",
            Direction::Left => "left",
            Direction::Right => "right",
            Direction::Forward => "forward",
            Direction::Back => "back",
        }
    }
}

/// Direction of a flip.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FlipDir {
    /// `flip l`.
    Left,
    /// `flip r`.
    Right,
    /// `flip f`.
    Forward,
    /// `flip b`.
    Back,
}

impl FlipDir {
    /// Every flip, for tables and property tests.
    pub const ALL: [FlipDir; 4] = [
        FlipDir::Left,
        FlipDir::Right,
        FlipDir::Forward,
        FlipDir::Back,
    ];

    /// The SDK letter.
    pub fn letter(self) -> char {
        match self {
            FlipDir::Left => 'l',
            FlipDir::Right => 'r',
            FlipDir::Forward => 'f',
            FlipDir::Back => 'b',
        }
    }
}

/// A read command; the reply is a bare value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Query {
    /// `speed?`: the set speed, cm/s.
    Speed,
    /// `battery?`: percent.
    Battery,
    /// `time?`: motor-on time, s.
    Time,
    /// `wifi?`: signal-to-noise ratio.
    Wifi,
    /// `sdk?`: the SDK version.
    Sdk,
    /// `sn?`: the serial number.
    Sn,
    /// `height?`: cm.
    Height,
    /// `temp?`: °C, a range.
    Temp,
    /// `attitude?`: pitch, roll, yaw.
    Attitude,
    /// `baro?`: barometer, m.
    Baro,
    /// `acceleration?`: 0.001 g per axis.
    Acceleration,
    /// `tof?`: distance below, mm.
    Tof,
}

impl Query {
    /// Every query, for tables and property tests.
    pub const ALL: [Query; 12] = [
        Query::Speed,
        Query::Battery,
        Query::Time,
        Query::Wifi,
        Query::Sdk,
        Query::Sn,
        Query::Height,
        Query::Temp,
        Query::Attitude,
        Query::Baro,
        Query::Acceleration,
        Query::Tof,
    ];

    /// The wire text, `battery?`.
    pub fn name(self) -> &'static str {
        match self {
            Query::Speed => "speed?",
            Query::Battery => "battery?",
            Query::Time => "time?",
            Query::Wifi => "wifi?",
            Query::Sdk => "sdk?",
            Query::Sn => "sn?",
            Query::Height => "height?",
            Query::Temp => "temp?",
            Query::Attitude => "attitude?",
            Query::Baro => "baro?",
            Query::Acceleration => "acceleration?",
            Query::Tof => "tof?",
        }
    }

    /// The SDK word without the question mark.
    pub fn word(self) -> &'static str {
        let n = self.name();
        n.strip_suffix('?').unwrap_or(n)
    }
}

/// A mission pad id, `m1` … `m8` (Tello EDU). Negative SDK values (-1, -2) mean "none" and are
/// not valid targets, so they are not representable here.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct MissionPad(u8);

impl MissionPad {
    /// Checks 1..=8.
    pub fn new(n: u8) -> Result<Self, CommandError> {
        if (1..=8).contains(&n) {
            Ok(MissionPad(n))
        } else {
            Err(CommandError::BadPad(format!("m{n}")))
        }
    }

    /// The pad's number, 1 to 8.
    pub fn number(self) -> u8 {
        self.0
    }
}

impl fmt::Display for MissionPad {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "m{}", self.0)
    }
}

impl FromStr for MissionPad {
    type Err = CommandError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let t = s.trim();
        let n = t
            .strip_prefix(['m', 'M'])
            .and_then(|d| d.parse::<u8>().ok())
            .ok_or_else(|| CommandError::BadPad(t.to_string()))?;
        MissionPad::new(n).map_err(|_| CommandError::BadPad(t.to_string()))
    }
}

/// Every SDK 2.0 command the client can send. Fields are public so that callers can build
/// commands directly; [`Command::validate`] (called by the client and by `FromStr`) enforces
/// the SDK's ranges.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Command {
    /// Enter SDK mode; the drone is silent until it gets this.
    Command,
    /// Take off and hover at about 80 cm.
    Takeoff,
    /// Land where it is.
    Land,
    /// Start the H.264 stream to port 11111.
    StreamOn,
    /// Stop the video stream.
    StreamOff,
    /// Motors off at once: the drone falls.
    Emergency,
    /// Hover in place; accepted at any time.
    Stop,
    /// Straight move of `cm` centimetres.
    Move(Direction, u32),
    /// Clockwise turn, degrees.
    Cw(u32),
    /// Counter-clockwise turn, degrees.
    Ccw(u32),
    /// Flip in a direction (needs a charged battery).
    Flip(FlipDir),
    /// Fly to (x, y, z) cm relative to the current position at `speed` cm/s.
    Go {
        /// Target x, cm (forward).
        x: i32,
        /// Target y, cm (left).
        y: i32,
        /// Target z, cm (up).
        z: i32,
        /// Speed, cm/s.
        speed: u32,
        /// Relative to a mission pad instead of the drone (EDU).
        mid: Option<MissionPad>,
    },
    /// Fly an arc through (x1, y1, z1) to (x2, y2, z2).
    Curve {
        /// Arc's middle point x, cm.
        x1: i32,
        /// Middle point y, cm.
        y1: i32,
        /// Middle point z, cm.
        z1: i32,
        /// End point x, cm.
        x2: i32,
        /// End point y, cm.
        y2: i32,
        /// End point z, cm.
        z2: i32,
        /// Speed, cm/s.
        speed: u32,
        /// Relative to a mission pad instead of the drone (EDU).
        mid: Option<MissionPad>,
    },
    /// Fly to (x, y, z) relative to pad `mid1`, then find pad `mid2` and turn to `yaw` (EDU).
    Jump {
        /// Target x relative to `mid1`, cm.
        x: i32,
        /// Target y, cm.
        y: i32,
        /// Target z, cm.
        z: i32,
        /// Speed, cm/s.
        speed: u32,
        /// Yaw to turn to over `mid2`, degrees.
        yaw: i32,
        /// The pad the target is relative to.
        mid1: MissionPad,
        /// The pad to find there.
        mid2: MissionPad,
    },
    /// Set the speed for straight moves (cm/s).
    Speed(u32),
    /// Joystick: left/right, forward/back, up/down, yaw, each −100…100. No reply.
    Rc {
        /// Left/right, −100…100.
        a: i32,
        /// Forward/back.
        b: i32,
        /// Up/down.
        c: i32,
        /// Yaw.
        d: i32,
    },
    /// Set the drone's own Wi-Fi name and password.
    Wifi {
        /// Network name.
        ssid: String,
        /// Password.
        pass: String,
    },
    /// Mission pad detection on.
    Mon,
    /// Mission pad detection off.
    Moff,
    /// Which camera detects pads: 0 down, 1 forward, 2 both.
    MDirection(u8),
    /// Join an access point (station mode, EDU).
    Ap {
        /// Network name.
        ssid: String,
        /// Password.
        pass: String,
    },
    /// A read command (`battery?` …).
    Read(Query),
    /// SDK 3.0: where the drone sends its state and its video, so that several drones on one
    /// network can each have their own ports.
    Port {
        /// The state port (1025–65535).
        state: u32,
        /// The video port (1025–65535).
        video: u32,
    },
    /// SDK 3.0: the camera's frame rate.
    SetFps(Fps),
    /// SDK 3.0: the video bit rate, 0 (the drone chooses) or 1..=5 Mbit/s.
    SetBitrate(u8),
    /// SDK 3.0: the video resolution.
    SetResolution(Resolution),
}

/// How the client may treat a command: whether it moves the drone decides retries and timeouts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CommandClass {
    /// Moves or changes flight state; never re-sent automatically.
    Motion,
    /// Changes a setting; idempotent, may be re-sent.
    Setting,
    /// Reads a value; may be re-sent.
    Read,
    /// `rc`: no reply at all.
    Joystick,
}

/// A command that the SDK would refuse, found before anything was sent.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CommandError {
    /// Nothing but white space.
    #[error("empty command: give an SDK command such as 'takeoff' or 'forward 50'")]
    Empty,
    /// A word the SDK does not have.
    #[error("unknown command '{0}': see the Tello SDK 2.0 command list (e.g. takeoff, land, forward 50, cw 90, battery?)")]
    Unknown(String),
    /// The wrong number of arguments.
    #[error("'{command}' takes {expected}, got {got}")]
    Arity {
        /// The command's word.
        command: String,
        /// What it takes.
        expected: String,
        /// Arguments given.
        got: usize,
    },
    /// An argument that is not a number.
    #[error("'{command}': '{value}' is not a number")]
    NotANumber {
        /// The command's word.
        command: String,
        /// The argument.
        value: String,
    },
    /// An argument outside the SDK's range (the drone would answer `error` after a delay).
    #[error("'{command}': {what} = {value} is out of range {min}..={max}")]
    OutOfRange {
        /// The command's word.
        command: String,
        /// Which argument.
        what: &'static str,
        /// Its value.
        value: i64,
        /// Least allowed.
        min: i64,
        /// Most allowed.
        max: i64,
    },
    /// A `go`, `curve` or `jump` target within the drone's ±20 cm dead zone; holds the command.
    #[error("'{0}': x, y and z are all within ±20 cm; the drone refuses so small a target, move at least one axis 20 cm or more")]
    DeadZone(String),
    /// A `curve` whose three points give no arc the drone flies.
    #[error("'{command}': the arc radius is {radius_cm:.0} cm, the drone needs 50..=1000 cm (points in a line or too close give no arc)")]
    CurveRadius {
        /// The command.
        command: String,
        /// The arc's radius, cm.
        radius_cm: f64,
    },
    /// A flip letter other than l, r, f, b.
    #[error("unknown flip direction '{0}': use l, r, f or b")]
    BadFlip(String),
    /// Not `m1` … `m8`.
    #[error("'{0}' is not a mission pad: use m1 … m8")]
    BadPad(String),
    /// An empty Wi-Fi name or password, or one with spaces (the SDK splits on them).
    #[error("'{0}': Wi-Fi name and password must be non-empty and without spaces")]
    BadCredentials(String),
    /// A setting that takes one of a few words or numbers (`setfps`, `setresolution`, …).
    #[error("'{command}': {what} '{value}' is not one of {choices}")]
    BadChoice {
        /// The command's name.
        command: String,
        /// What the argument is.
        what: &'static str,
        /// What was given.
        value: String,
        /// What may be given.
        choices: String,
    },
}

fn in_dead_zone(x: i32, y: i32, z: i32) -> bool {
    [x, y, z].iter().all(|v| v.abs() <= DEAD_ZONE_CM)
}

/// Radius (cm) of the circle through the origin, `p1` and `p2`; infinite when they are in a line.
pub fn arc_radius_cm(p1: [f64; 3], p2: [f64; 3]) -> f64 {
    // Circumradius of the triangle (0, p1, p2): |a||b||a-b| / (2 |a × b|).
    let a = p1;
    let b = p2;
    let d = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let norm = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let cross = [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ];
    let c = norm(cross);
    if c < 1e-9 {
        return f64::INFINITY;
    }
    norm(a) * norm(b) * norm(d) / (2.0 * c)
}

fn valid_credential(s: &str) -> bool {
    !s.is_empty() && !s.chars().any(char::is_whitespace)
}

impl Command {
    /// Checks the SDK's argument ranges. The client refuses to send a command that fails here.
    pub fn validate(&self) -> Result<(), CommandError> {
        let (name, values) = self.wire();
        let spec = Spec::find(name).expect("every command's name is in SPECS (a unit test checks)");
        for (arg, value) in spec.args.iter().zip(values) {
            match (arg, value) {
                (Arg::Num { what, min, max }, Value::Num(v)) if !(*min..=*max).contains(&v) => {
                    return Err(CommandError::OutOfRange {
                        command: name.to_string(),
                        what,
                        value: v,
                        min: *min,
                        max: *max,
                    });
                }
                (Arg::Word(_), Value::Word(w)) if !valid_credential(w) => {
                    return Err(CommandError::BadCredentials(name.to_string()));
                }
                _ => {}
            }
        }
        // What a range per argument cannot say.
        match self {
            Command::Go { x, y, z, .. } | Command::Jump { x, y, z, .. }
                if in_dead_zone(*x, *y, *z) =>
            {
                Err(CommandError::DeadZone(self.to_string()))
            }
            Command::Curve {
                x1,
                y1,
                z1,
                x2,
                y2,
                z2,
                ..
            } => {
                if in_dead_zone(*x1, *y1, *z1) || in_dead_zone(*x2, *y2, *z2) {
                    return Err(CommandError::DeadZone(self.to_string()));
                }
                let r = arc_radius_cm(
                    [*x1 as f64, *y1 as f64, *z1 as f64],
                    [*x2 as f64, *y2 as f64, *z2 as f64],
                );
                if !(CURVE_RADIUS_CM.0..=CURVE_RADIUS_CM.1).contains(&r) {
                    return Err(CommandError::CurveRadius {
                        command: self.to_string(),
                        radius_cm: r,
                    });
                }
                Ok(())
            }
            _ => Ok(()),
        }
    }

    /// The first word of the wire text (`forward`, `battery?`, …).
    pub fn name(&self) -> &'static str {
        self.wire().0
    }

    /// A move, turn, flip, `go`, `curve` or `jump`: flight that needs battery and shows in the
    /// telemetry (take-off, land, stop and emergency are not).
    pub fn is_movement(&self) -> bool {
        matches!(
            self,
            Command::Move(..)
                | Command::Cw(_)
                | Command::Ccw(_)
                | Command::Flip(_)
                | Command::Go { .. }
                | Command::Curve { .. }
                | Command::Jump { .. }
        )
    }

    /// Whether the command may move the drone, and so how the client may treat it.
    pub fn class(&self) -> CommandClass {
        match self {
            Command::Takeoff
            | Command::Land
            | Command::Emergency
            | Command::Stop
            | Command::Move(..)
            | Command::Cw(_)
            | Command::Ccw(_)
            | Command::Flip(_)
            | Command::Go { .. }
            | Command::Curve { .. }
            | Command::Jump { .. } => CommandClass::Motion,
            // Wi-Fi changes can cut the link; treat them like motion (never re-send).
            Command::Wifi { .. } | Command::Ap { .. } => CommandClass::Motion,
            Command::Command
            | Command::StreamOn
            | Command::StreamOff
            | Command::Speed(_)
            | Command::Mon
            | Command::Moff
            | Command::MDirection(_)
            | Command::Port { .. }
            | Command::SetFps(_)
            | Command::SetBitrate(_)
            | Command::SetResolution(_) => CommandClass::Setting,
            Command::Rc { .. } => CommandClass::Joystick,
            Command::Read(_) => CommandClass::Read,
        }
    }

    /// Whether the drone answers at all (`rc` does not).
    pub fn expects_reply(&self) -> bool {
        self.class() != CommandClass::Joystick
    }

    /// Whether a timeout may be followed by re-sending the same command.
    pub fn may_retry(&self) -> bool {
        matches!(self.class(), CommandClass::Read | CommandClass::Setting)
    }

    /// How long the drone should need to carry the command out, given the current `speed`
    /// setting (cm/s) for straight moves. The client adds a margin to this for its timeout, and
    /// the simulator holds its reply this long.
    pub fn expected_duration(&self, speed_cm_s: u32) -> Duration {
        /// Turn rate of the Tello, about 90°/s in practice (measured by users; not documented).
        const TURN_DEG_S: f64 = 90.0;
        let speed = speed_cm_s.clamp(SPEED_CM_S.0, SPEED_CM_S.1) as f64;
        let secs = match self {
            Command::Takeoff => 4.0,
            Command::Land => 4.0,
            Command::Move(_, cm) => *cm as f64 / speed,
            Command::Cw(d) | Command::Ccw(d) => *d as f64 / TURN_DEG_S,
            Command::Flip(_) => 2.0,
            Command::Go {
                x, y, z, speed: s, ..
            } => {
                let d = ((*x as f64).powi(2) + (*y as f64).powi(2) + (*z as f64).powi(2)).sqrt();
                d / (*s).max(1) as f64
            }
            Command::Curve {
                x1,
                y1,
                z1,
                x2,
                y2,
                z2,
                speed: s,
                ..
            } => {
                // Path length bounded by the two chords; close enough for a timeout.
                let p1 = [*x1 as f64, *y1 as f64, *z1 as f64];
                let p2 = [*x2 as f64, *y2 as f64, *z2 as f64];
                let n = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
                let len = n(p1) + n([p2[0] - p1[0], p2[1] - p1[1], p2[2] - p1[2]]);
                len * 1.2 / (*s).max(1) as f64
            }
            Command::Jump {
                x, y, z, speed: s, ..
            } => {
                let d = ((*x as f64).powi(2) + (*y as f64).powi(2) + (*z as f64).powi(2)).sqrt();
                d / (*s).max(1) as f64 + 2.0
            }
            _ => 0.0,
        };
        Duration::from_secs_f64(secs)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn p(s: &str) -> Result<Command, CommandError> {
        s.parse()
    }

    #[test]
    fn parses_the_basic_commands() {
        assert_eq!(p("takeoff").unwrap(), Command::Takeoff);
        assert_eq!(
            p("  Forward   60 ").unwrap(),
            Command::Move(Direction::Forward, 60)
        );
        assert_eq!(p("cw 180").unwrap(), Command::Cw(180));
        assert_eq!(p("flip f").unwrap(), Command::Flip(FlipDir::Forward));
        assert_eq!(p("battery?").unwrap(), Command::Read(Query::Battery));
        assert_eq!(p("speed?").unwrap(), Command::Read(Query::Speed));
        assert_eq!(p("speed 10").unwrap(), Command::Speed(10));
        assert_eq!(
            p("go 50 0 0 20 m3").unwrap(),
            Command::Go {
                x: 50,
                y: 0,
                z: 0,
                speed: 20,
                mid: Some(MissionPad::new(3).unwrap())
            }
        );
        assert_eq!(p("rc 0 0 0 0").unwrap().to_string(), "rc 0 0 0 0");
    }

    /// The variant's name, so a table can say which rejection it expects.
    fn kind(r: &Result<Command, CommandError>) -> &'static str {
        match r {
            Ok(_) => "ok",
            Err(CommandError::OutOfRange { .. }) => "range",
            Err(CommandError::DeadZone(_)) => "dead zone",
            Err(CommandError::BadFlip(_)) => "flip",
            Err(CommandError::BadPad(_)) => "pad",
            Err(CommandError::Arity { .. }) => "arity",
            Err(CommandError::NotANumber { .. }) => "number",
            Err(CommandError::Unknown(_)) => "unknown",
            Err(CommandError::Empty) => "empty",
            Err(_) => "other",
        }
    }

    #[test]
    fn ranges_are_enforced() {
        let table = [
            ("forward 19", "range"),
            ("forward 501", "range"),
            ("forward 20", "ok"),
            ("back 500", "ok"),
            ("cw 0", "range"),
            ("ccw 361", "range"),
            ("speed 9", "range"),
            ("speed 101", "range"),
            ("go 10 -20 5 50", "dead zone"),
            ("go 21 0 0 50", "ok"),
            ("go 501 0 0 50", "range"),
            ("go 100 0 0 101", "range"),
            ("rc 0 101 0 0", "range"),
            ("flip x", "flip"),
            ("go 50 0 0 20 m9", "pad"),
            ("forward", "arity"),
            ("forward ten", "number"),
            ("takeoff now", "arity"),
            ("hover", "unknown"),
            ("fly?", "unknown"),
            ("   ", "empty"),
            // A huge number is an out-of-range error, not a wrap-around.
            ("forward 99999999999", "range"),
            ("forward -30", "range"),
        ];
        let wrong: Vec<_> = table
            .iter()
            .filter(|(cmd, want)| kind(&p(cmd)) != *want)
            .map(|(cmd, want)| format!("{cmd:?}: want {want}, got {:?}", p(cmd)))
            .collect();
        assert!(
            wrong.is_empty(),
            "{} of {}: {wrong:#?}",
            wrong.len(),
            table.len()
        );
    }

    #[test]
    fn curve_needs_a_real_arc() {
        // Quarter circle of radius 100 cm: through (100, 100, 0) to (200, 0, 0).
        assert!(p("curve 100 100 0 200 0 0 30").is_ok());
        // Points in a line: no arc.
        assert!(matches!(
            p("curve 100 0 0 200 0 0 30"),
            Err(CommandError::CurveRadius { .. })
        ));
        // Radius 25 cm: too tight.
        assert!(matches!(
            p("curve 25 25 0 50 0 0 30"),
            Err(CommandError::CurveRadius { .. })
        ));
        assert!(matches!(
            p("curve 100 100 0 200 0 0 61"),
            Err(CommandError::OutOfRange { .. })
        ));
        let r = arc_radius_cm([100.0, 100.0, 0.0], [200.0, 0.0, 0.0]);
        assert!((r - 100.0).abs() < 1e-9, "{r}");
    }

    #[test]
    fn classes_decide_retries() {
        assert!(!p("forward 50").unwrap().may_retry());
        assert!(!p("takeoff").unwrap().may_retry());
        assert!(!p("land").unwrap().may_retry());
        assert!(p("battery?").unwrap().may_retry());
        assert!(p("command").unwrap().may_retry());
        assert!(!p("rc 1 2 3 4").unwrap().expects_reply());
        assert!(p("cw 90").unwrap().expects_reply());
    }

    #[test]
    fn durations_scale_with_distance_and_speed() {
        let d1 = Command::Move(Direction::Forward, 60).expected_duration(10);
        let d2 = Command::Move(Direction::Forward, 60).expected_duration(60);
        assert!((d1.as_secs_f64() - 6.0).abs() < 1e-9);
        assert!((d2.as_secs_f64() - 1.0).abs() < 1e-9);
        let g = p("go 300 400 0 50").unwrap().expected_duration(10);
        assert!((g.as_secs_f64() - 10.0).abs() < 1e-9);
    }

    #[test]
    fn errors_say_what_the_arguments_should_be() {
        let e = p("forward").unwrap_err().to_string();
        assert_eq!(
            e,
            "'forward' takes 1 argument: distance (cm) 20..=500, got 0"
        );
        let e = p("go 1 2 3").unwrap_err().to_string();
        assert!(
            e.contains("takes 4 or 5 arguments: x -500..=500")
                && e.contains("speed (cm/s) 10..=100, [mid m1..m8], got 3"),
            "{e}"
        );
        let e = p("takeoff now").unwrap_err().to_string();
        assert_eq!(e, "'takeoff' takes no arguments, got 1");
        let e = p("curve 100 100 0 200 0 700 30").unwrap_err().to_string();
        assert_eq!(e, "'curve': z2 = 700 is out of range -500..=500");
        let e = p("flip X").unwrap_err().to_string();
        assert_eq!(e, "unknown flip direction 'x': use l, r, f or b");
        let e = p("wifi name").unwrap_err().to_string();
        assert_eq!(e, "'wifi' takes 2 arguments: ssid, password, got 1");
        let e = Command::Wifi {
            ssid: "my net".into(),
            pass: "x".into(),
        }
        .validate()
        .unwrap_err();
        assert_eq!(e, CommandError::BadCredentials("wifi".into()));
    }

    #[test]
    fn sdk30_settings_parse_print_and_check_their_ranges() {
        let mut checked = 0;
        for (text, want) in [
            (
                "port 9000 11200",
                Command::Port {
                    state: 9000,
                    video: 11200,
                },
            ),
            ("setfps middle", Command::SetFps(Fps::Middle)),
            ("SETFPS High", Command::SetFps(Fps::High)),
            ("setbitrate 0", Command::SetBitrate(0)),
            ("setbitrate 5", Command::SetBitrate(5)),
            ("setresolution low", Command::SetResolution(Resolution::Low)),
        ] {
            let c = p(text).unwrap_or_else(|e| panic!("{text}: {e}"));
            assert_eq!(c, want, "{text}");
            assert_eq!(c.to_string(), text.to_ascii_lowercase());
            assert_eq!(c.class(), CommandClass::Setting, "{text}");
            checked += 1;
        }
        for (text, want) in [
            (
                "port 80 11111",
                "'port': state port = 80 is out of range 1025..=65535",
            ),
            (
                "port 9000 70000",
                "'port': video port = 70000 is out of range 1025..=65535",
            ),
            (
                "setbitrate 6",
                "'setbitrate': bit rate (0 auto, 1..=5 Mbit/s) = 6 is out of range 0..=5",
            ),
            (
                "setfps fast",
                "'setfps': frame rate 'fast' is not one of low, middle, high",
            ),
            (
                "setresolution 1080p",
                "'setresolution': resolution '1080p' is not one of low, high",
            ),
            (
                "port 9000",
                "'port' takes 2 arguments: state port 1025..=65535, video port 1025..=65535, got 1",
            ),
        ] {
            assert_eq!(p(text).unwrap_err().to_string(), want, "{text}");
            checked += 1;
        }
        assert_eq!(Fps::Middle.per_second(), 15);
        assert_eq!(Resolution::High.size(), (960, 720));
        assert_eq!(checked, 12);
    }

    proptest! {
        #[test]
        fn moves_out_of_range_are_refused(cm in 0u32..2000) {
            let ok = (20..=500).contains(&cm);
            prop_assert_eq!(Command::Move(Direction::Up, cm).validate().is_ok(), ok);
        }
    }
}

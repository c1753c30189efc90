//! Typed Tello SDK 2.0 commands.
//!
//! A [`Command`] is checked against the SDK's argument ranges ([`Command::validate`]) before the
//! client sends it, so that a typo in a mission file is a clear local error instead of an
//! `error` from a hovering drone. `Display` writes the exact wire text and `FromStr` reads it
//! back (and validates), so mission files, the CLI and the simulator all share one parser.

use std::fmt;
use std::str::FromStr;
use std::time::Duration;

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

/// Direction of a straight move.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Direction {
    Up,
    Down,
    Left,
    Right,
    Forward,
    Back,
}

impl Direction {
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
    Left,
    Right,
    Forward,
    Back,
}

impl FlipDir {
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
    Speed,
    Battery,
    Time,
    Wifi,
    Sdk,
    Sn,
    Height,
    Temp,
    Attitude,
    Baro,
    Acceleration,
    Tof,
}

impl Query {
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

    /// The SDK word without the question mark.
    pub fn word(self) -> &'static str {
        match self {
            Query::Speed => "speed",
            Query::Battery => "battery",
            Query::Time => "time",
            Query::Wifi => "wifi",
            Query::Sdk => "sdk",
            Query::Sn => "sn",
            Query::Height => "height",
            Query::Temp => "temp",
            Query::Attitude => "attitude",
            Query::Baro => "baro",
            Query::Acceleration => "acceleration",
            Query::Tof => "tof",
        }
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
    Takeoff,
    Land,
    StreamOn,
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
    Flip(FlipDir),
    /// Fly to (x, y, z) cm relative to the current position at `speed` cm/s.
    Go {
        x: i32,
        y: i32,
        z: i32,
        speed: u32,
        /// Relative to a mission pad instead of the drone (EDU).
        mid: Option<MissionPad>,
    },
    /// Fly an arc through (x1, y1, z1) to (x2, y2, z2).
    Curve {
        x1: i32,
        y1: i32,
        z1: i32,
        x2: i32,
        y2: i32,
        z2: i32,
        speed: u32,
        mid: Option<MissionPad>,
    },
    /// Fly to (x, y, z) relative to pad `mid1`, then find pad `mid2` and turn to `yaw` (EDU).
    Jump {
        x: i32,
        y: i32,
        z: i32,
        speed: u32,
        yaw: i32,
        mid1: MissionPad,
        mid2: MissionPad,
    },
    /// Set the speed for straight moves (cm/s).
    Speed(u32),
    /// Joystick: left/right, forward/back, up/down, yaw, each −100…100. No reply.
    Rc {
        a: i32,
        b: i32,
        c: i32,
        d: i32,
    },
    /// Set the drone's own Wi-Fi name and password.
    Wifi {
        ssid: String,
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
        ssid: String,
        pass: String,
    },
    /// A read command (`battery?` …).
    Read(Query),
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
    #[error("empty command: give an SDK command such as 'takeoff' or 'forward 50'")]
    Empty,
    #[error("unknown command '{0}': see the Tello SDK 2.0 command list (e.g. takeoff, land, forward 50, cw 90, battery?)")]
    Unknown(String),
    #[error("'{command}' takes {expected}, got {got}")]
    Arity {
        command: String,
        expected: &'static str,
        got: usize,
    },
    #[error("'{command}': '{value}' is not a number")]
    NotANumber { command: String, value: String },
    #[error("'{command}': {what} = {value} is out of range {min}..={max}")]
    OutOfRange {
        command: String,
        what: &'static str,
        value: i64,
        min: i64,
        max: i64,
    },
    #[error("'{0}': x, y and z are all within ±20 cm; the drone refuses so small a target, move at least one axis 20 cm or more")]
    DeadZone(String),
    #[error("'{command}': the arc radius is {radius_cm:.0} cm, the drone needs 50..=1000 cm (points in a line or too close give no arc)")]
    CurveRadius { command: String, radius_cm: f64 },
    #[error("unknown flip direction '{0}': use l, r, f or b")]
    BadFlip(String),
    #[error("'{0}' is not a mission pad: use m1 … m8")]
    BadPad(String),
    #[error("'{0}': Wi-Fi name and password must be non-empty and without spaces")]
    BadCredentials(String),
}

fn check_range(
    command: &str,
    what: &'static str,
    value: i64,
    (min, max): (i64, i64),
) -> Result<(), CommandError> {
    if (min..=max).contains(&value) {
        Ok(())
    } else {
        Err(CommandError::OutOfRange {
            command: command.to_string(),
            what,
            value,
            min,
            max,
        })
    }
}

fn check_coords(name: &str, c: &[i32]) -> Result<(), CommandError> {
    for (i, &v) in c.iter().enumerate() {
        let what = ["x", "y", "z"][i % 3];
        check_range(name, what, v as i64, (-(COORD_CM as i64), COORD_CM as i64))?;
    }
    Ok(())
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
        let name = self.name();
        match self {
            Command::Move(_, cm) => check_range(name, "distance (cm)", *cm as i64, range(MOVE_CM)),
            Command::Cw(d) | Command::Ccw(d) => {
                check_range(name, "angle (degrees)", *d as i64, range(TURN_DEG))
            }
            Command::Speed(s) => check_range(name, "speed (cm/s)", *s as i64, range(SPEED_CM_S)),
            Command::Go { x, y, z, speed, .. } => {
                check_coords(name, &[*x, *y, *z])?;
                check_range(name, "speed (cm/s)", *speed as i64, range(SPEED_CM_S))?;
                if in_dead_zone(*x, *y, *z) {
                    return Err(CommandError::DeadZone(self.to_string()));
                }
                Ok(())
            }
            Command::Curve {
                x1,
                y1,
                z1,
                x2,
                y2,
                z2,
                speed,
                ..
            } => {
                check_coords(name, &[*x1, *y1, *z1, *x2, *y2, *z2])?;
                check_range(name, "speed (cm/s)", *speed as i64, range(CURVE_SPEED_CM_S))?;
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
            Command::Jump {
                x,
                y,
                z,
                speed,
                yaw,
                ..
            } => {
                check_coords(name, &[*x, *y, *z])?;
                check_range(name, "speed (cm/s)", *speed as i64, range(SPEED_CM_S))?;
                check_range(name, "yaw (degrees)", *yaw as i64, (-360, 360))?;
                if in_dead_zone(*x, *y, *z) {
                    return Err(CommandError::DeadZone(self.to_string()));
                }
                Ok(())
            }
            Command::Rc { a, b, c, d } => {
                for (what, v) in [("a", a), ("b", b), ("c", c), ("d", d)] {
                    check_range(name, what, *v as i64, (-(RC_RANGE as i64), RC_RANGE as i64))?;
                }
                Ok(())
            }
            Command::MDirection(m) => check_range(name, "direction", *m as i64, (0, 2)),
            Command::Wifi { ssid, pass } | Command::Ap { ssid, pass } => {
                if valid_credential(ssid) && valid_credential(pass) {
                    Ok(())
                } else {
                    Err(CommandError::BadCredentials(name.to_string()))
                }
            }
            Command::Command
            | Command::Takeoff
            | Command::Land
            | Command::StreamOn
            | Command::StreamOff
            | Command::Emergency
            | Command::Stop
            | Command::Flip(_)
            | Command::Mon
            | Command::Moff
            | Command::Read(_) => Ok(()),
        }
    }

    /// The first word of the wire text (`forward`, `battery?`, …).
    pub fn name(&self) -> &'static str {
        match self {
            Command::Command => "command",
            Command::Takeoff => "takeoff",
            Command::Land => "land",
            Command::StreamOn => "streamon",
            Command::StreamOff => "streamoff",
            Command::Emergency => "emergency",
            Command::Stop => "stop",
            Command::Move(d, _) => d.word(),
            Command::Cw(_) => "cw",
            Command::Ccw(_) => "ccw",
            Command::Flip(_) => "flip",
            Command::Go { .. } => "go",
            Command::Curve { .. } => "curve",
            Command::Jump { .. } => "jump",
            Command::Speed(_) => "speed",
            Command::Rc { .. } => "rc",
            Command::Wifi { .. } => "wifi",
            Command::Mon => "mon",
            Command::Moff => "moff",
            Command::MDirection(_) => "mdirection",
            Command::Ap { .. } => "ap",
            Command::Read(q) => match q {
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
            },
        }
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
            | Command::MDirection(_) => CommandClass::Setting,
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

fn range((a, b): (u32, u32)) -> (i64, i64) {
    (a as i64, b as i64)
}

impl fmt::Display for Command {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let name = self.name();
        match self {
            Command::Move(_, cm) => write!(f, "{name} {cm}"),
            Command::Cw(d) | Command::Ccw(d) => write!(f, "{name} {d}"),
            Command::Flip(d) => write!(f, "flip {}", d.letter()),
            Command::Go {
                x,
                y,
                z,
                speed,
                mid,
            } => {
                write!(f, "go {x} {y} {z} {speed}")?;
                if let Some(m) = mid {
                    write!(f, " {m}")?;
                }
                Ok(())
            }
            Command::Curve {
                x1,
                y1,
                z1,
                x2,
                y2,
                z2,
                speed,
                mid,
            } => {
                write!(f, "curve {x1} {y1} {z1} {x2} {y2} {z2} {speed}")?;
                if let Some(m) = mid {
                    write!(f, " {m}")?;
                }
                Ok(())
            }
            Command::Jump {
                x,
                y,
                z,
                speed,
                yaw,
                mid1,
                mid2,
            } => write!(f, "jump {x} {y} {z} {speed} {yaw} {mid1} {mid2}"),
            Command::Speed(s) => write!(f, "speed {s}"),
            Command::Rc { a, b, c, d } => write!(f, "rc {a} {b} {c} {d}"),
            Command::Wifi { ssid, pass } | Command::Ap { ssid, pass } => {
                write!(f, "{name} {ssid} {pass}")
            }
            Command::MDirection(m) => write!(f, "mdirection {m}"),
            _ => f.write_str(name),
        }
    }
}

impl FromStr for Command {
    type Err = CommandError;

    /// Parses wire text (case-insensitive keywords, any whitespace) and validates the ranges.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let cmd = parse_unchecked(s)?;
        cmd.validate()?;
        Ok(cmd)
    }
}

/// Parses wire text without the range checks (the simulator uses it to tell an out-of-range
/// command from an unknown one).
pub fn parse_unchecked(s: &str) -> Result<Command, CommandError> {
    let words: Vec<&str> = s.split_whitespace().collect();
    let Some(first) = words.first() else {
        return Err(CommandError::Empty);
    };
    let head = first.to_ascii_lowercase();
    let args = &words[1..];
    let arity = |expected: &'static str| CommandError::Arity {
        command: head.clone(),
        expected,
        got: args.len(),
    };
    let num = |i: usize| -> Result<i64, CommandError> {
        let v = args[i];
        v.parse::<i64>().map_err(|_| CommandError::NotANumber {
            command: head.clone(),
            value: v.to_string(),
        })
    };
    // Numbers far outside any range still parse, so that validate() reports them as out of
    // range; clamp into the field type without wrapping.
    let unum = |i: usize| num(i).map(|v| v.clamp(0, u32::MAX as i64) as u32);
    let inum = |i: usize| num(i).map(|v| v.clamp(i32::MIN as i64, i32::MAX as i64) as i32);
    let no_args = |c: Command| {
        if args.is_empty() {
            Ok(c)
        } else {
            Err(CommandError::Arity {
                command: head.clone(),
                expected: "no arguments",
                got: args.len(),
            })
        }
    };

    if let Some(q) = head.strip_suffix('?') {
        let query = Query::ALL
            .iter()
            .copied()
            .find(|x| x.word() == q)
            .ok_or_else(|| CommandError::Unknown(s.trim().to_string()))?;
        return no_args(Command::Read(query));
    }
    if let Some(d) = Direction::ALL.iter().copied().find(|d| d.word() == head) {
        if args.len() != 1 {
            return Err(arity("one distance in cm"));
        }
        return Ok(Command::Move(d, unum(0)?));
    }
    match head.as_str() {
        "command" => no_args(Command::Command),
        "takeoff" => no_args(Command::Takeoff),
        "land" => no_args(Command::Land),
        "streamon" => no_args(Command::StreamOn),
        "streamoff" => no_args(Command::StreamOff),
        "emergency" => no_args(Command::Emergency),
        "stop" => no_args(Command::Stop),
        "mon" => no_args(Command::Mon),
        "moff" => no_args(Command::Moff),
        "cw" | "ccw" => {
            if args.len() != 1 {
                return Err(arity("one angle in degrees"));
            }
            let d = unum(0)?;
            Ok(if head == "cw" {
                Command::Cw(d)
            } else {
                Command::Ccw(d)
            })
        }
        "flip" => {
            if args.len() != 1 {
                return Err(arity("one direction (l, r, f or b)"));
            }
            let d = match args[0].to_ascii_lowercase().as_str() {
                "l" => FlipDir::Left,
                "r" => FlipDir::Right,
                "f" => FlipDir::Forward,
                "b" => FlipDir::Back,
                other => return Err(CommandError::BadFlip(other.to_string())),
            };
            Ok(Command::Flip(d))
        }
        "go" => {
            if args.len() != 4 && args.len() != 5 {
                return Err(arity("x y z speed [mid]"));
            }
            let mid = args.get(4).map(|m| m.parse()).transpose()?;
            Ok(Command::Go {
                x: inum(0)?,
                y: inum(1)?,
                z: inum(2)?,
                speed: unum(3)?,
                mid,
            })
        }
        "curve" => {
            if args.len() != 7 && args.len() != 8 {
                return Err(arity("x1 y1 z1 x2 y2 z2 speed [mid]"));
            }
            let mid = args.get(7).map(|m| m.parse()).transpose()?;
            Ok(Command::Curve {
                x1: inum(0)?,
                y1: inum(1)?,
                z1: inum(2)?,
                x2: inum(3)?,
                y2: inum(4)?,
                z2: inum(5)?,
                speed: unum(6)?,
                mid,
            })
        }
        "jump" => {
            if args.len() != 7 {
                return Err(arity("x y z speed yaw mid1 mid2"));
            }
            Ok(Command::Jump {
                x: inum(0)?,
                y: inum(1)?,
                z: inum(2)?,
                speed: unum(3)?,
                yaw: inum(4)?,
                mid1: args[5].parse()?,
                mid2: args[6].parse()?,
            })
        }
        "speed" => {
            if args.len() != 1 {
                return Err(arity("one speed in cm/s"));
            }
            Ok(Command::Speed(unum(0)?))
        }
        "rc" => {
            if args.len() != 4 {
                return Err(arity("four values a b c d"));
            }
            Ok(Command::Rc {
                a: inum(0)?,
                b: inum(1)?,
                c: inum(2)?,
                d: inum(3)?,
            })
        }
        "mdirection" => {
            if args.len() != 1 {
                return Err(arity("one of 0, 1, 2"));
            }
            Ok(Command::MDirection(num(0)?.clamp(0, u8::MAX as i64) as u8))
        }
        "wifi" | "ap" => {
            if args.len() != 2 {
                return Err(arity("ssid and password"));
            }
            let (ssid, pass) = (args[0].to_string(), args[1].to_string());
            Ok(if head == "wifi" {
                Command::Wifi { ssid, pass }
            } else {
                Command::Ap { ssid, pass }
            })
        }
        _ => Err(CommandError::Unknown(s.trim().to_string())),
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

    #[test]
    fn ranges_are_enforced() {
        assert!(matches!(
            p("forward 19"),
            Err(CommandError::OutOfRange { .. })
        ));
        assert!(matches!(
            p("forward 501"),
            Err(CommandError::OutOfRange { .. })
        ));
        assert!(p("forward 20").is_ok() && p("back 500").is_ok());
        assert!(matches!(p("cw 0"), Err(CommandError::OutOfRange { .. })));
        assert!(matches!(p("ccw 361"), Err(CommandError::OutOfRange { .. })));
        assert!(matches!(p("speed 9"), Err(CommandError::OutOfRange { .. })));
        assert!(matches!(
            p("speed 101"),
            Err(CommandError::OutOfRange { .. })
        ));
        assert!(matches!(
            p("go 10 -20 5 50"),
            Err(CommandError::DeadZone(_))
        ));
        assert!(p("go 21 0 0 50").is_ok());
        assert!(matches!(
            p("go 501 0 0 50"),
            Err(CommandError::OutOfRange { .. })
        ));
        assert!(matches!(
            p("go 100 0 0 101"),
            Err(CommandError::OutOfRange { .. })
        ));
        assert!(matches!(
            p("rc 0 101 0 0"),
            Err(CommandError::OutOfRange { .. })
        ));
        assert!(matches!(p("flip x"), Err(CommandError::BadFlip(_))));
        assert!(matches!(p("go 50 0 0 20 m9"), Err(CommandError::BadPad(_))));
        assert!(matches!(p("forward"), Err(CommandError::Arity { .. })));
        assert!(matches!(
            p("forward ten"),
            Err(CommandError::NotANumber { .. })
        ));
        assert!(matches!(p("takeoff now"), Err(CommandError::Arity { .. })));
        assert!(matches!(p("hover"), Err(CommandError::Unknown(_))));
        assert!(matches!(p("fly?"), Err(CommandError::Unknown(_))));
        assert!(matches!(p("   "), Err(CommandError::Empty)));
        // A huge number is an out-of-range error, not a wrap-around.
        assert!(matches!(
            p("forward 99999999999"),
            Err(CommandError::OutOfRange { .. })
        ));
        assert!(matches!(
            p("forward -30"),
            Err(CommandError::OutOfRange { .. })
        ));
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

    fn arb_pad() -> impl Strategy<Value = MissionPad> {
        (1u8..=8).prop_map(|n| MissionPad::new(n).unwrap())
    }

    fn arb_coord() -> impl Strategy<Value = i32> {
        -COORD_CM..=COORD_CM
    }

    fn arb_word() -> impl Strategy<Value = String> {
        "[A-Za-z0-9_.-]{1,12}"
    }

    /// Any command, valid or not; the round trip is checked on the valid ones.
    fn arb_command() -> impl Strategy<Value = Command> {
        prop_oneof![
            Just(Command::Command),
            Just(Command::Takeoff),
            Just(Command::Land),
            Just(Command::StreamOn),
            Just(Command::StreamOff),
            Just(Command::Emergency),
            Just(Command::Stop),
            Just(Command::Mon),
            Just(Command::Moff),
            (0usize..6, 20u32..=500).prop_map(|(i, cm)| Command::Move(Direction::ALL[i], cm)),
            (1u32..=360).prop_map(Command::Cw),
            (1u32..=360).prop_map(Command::Ccw),
            (0usize..4).prop_map(|i| Command::Flip(FlipDir::ALL[i])),
            (
                arb_coord(),
                arb_coord(),
                arb_coord(),
                10u32..=100,
                proptest::option::of(arb_pad())
            )
                .prop_map(|(x, y, z, speed, mid)| Command::Go {
                    x,
                    y,
                    z,
                    speed,
                    mid
                }),
            (
                (arb_coord(), arb_coord(), arb_coord()),
                (arb_coord(), arb_coord(), arb_coord()),
                10u32..=60,
                proptest::option::of(arb_pad())
            )
                .prop_map(|((x1, y1, z1), (x2, y2, z2), speed, mid)| {
                    Command::Curve {
                        x1,
                        y1,
                        z1,
                        x2,
                        y2,
                        z2,
                        speed,
                        mid,
                    }
                }),
            (
                (arb_coord(), arb_coord(), arb_coord()),
                10u32..=100,
                -360i32..=360,
                arb_pad(),
                arb_pad()
            )
                .prop_map(|((x, y, z), speed, yaw, mid1, mid2)| Command::Jump {
                    x,
                    y,
                    z,
                    speed,
                    yaw,
                    mid1,
                    mid2
                }),
            (10u32..=100).prop_map(Command::Speed),
            (-100i32..=100, -100i32..=100, -100i32..=100, -100i32..=100)
                .prop_map(|(a, b, c, d)| Command::Rc { a, b, c, d }),
            (0u8..=2).prop_map(Command::MDirection),
            (arb_word(), arb_word()).prop_map(|(ssid, pass)| Command::Wifi { ssid, pass }),
            (arb_word(), arb_word()).prop_map(|(ssid, pass)| Command::Ap { ssid, pass }),
            (0usize..12).prop_map(|i| Command::Read(Query::ALL[i])),
        ]
    }

    proptest! {
        #[test]
        fn display_then_parse_is_identity(c in arb_command()) {
            let text = c.to_string();
            match c.validate() {
                Ok(()) => prop_assert_eq!(text.parse::<Command>().unwrap(), c),
                // Invalid ones (dead zone, no arc) still parse back unchecked, and are refused.
                Err(e) => {
                    prop_assert_eq!(parse_unchecked(&text).unwrap(), c);
                    prop_assert_eq!(text.parse::<Command>().unwrap_err(), e);
                }
            }
        }

        #[test]
        fn parse_never_panics(s in "\\PC{0,40}") {
            let _ = s.parse::<Command>();
        }

        #[test]
        fn moves_out_of_range_are_refused(cm in 0u32..2000) {
            let ok = (20..=500).contains(&cm);
            prop_assert_eq!(Command::Move(Direction::Up, cm).validate().is_ok(), ok);
        }
    }
}

//! The SDK's wire text, both ways: one table of every command word with its arguments and their
//! ranges ([`SPECS`]), from which parsing, `Display`, the arity errors and the per-argument range
//! checks of [`Command::validate`] all follow, so that the four cannot disagree.

use std::fmt;
use std::str::FromStr;

use super::{
    Command, CommandError, Direction, FlipDir, Fps, MissionPad, Query, Resolution, BITRATE_CODES,
    COORD_CM, CURVE_SPEED_CM_S, MOVE_CM, PORT_RANGE, RC_RANGE, SPEED_CM_S, TURN_DEG,
};

/// How one wire argument is read and named in errors; numbers carry the range the SDK accepts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Arg {
    /// A whole number that [`Command::validate`] wants in `min..=max`.
    Num {
        what: &'static str,
        min: i64,
        max: i64,
    },
    /// `l`, `r`, `f` or `b`.
    Flip,
    /// A mission pad, `m1` … `m8`.
    Pad(&'static str),
    /// A Wi-Fi name or password: not empty, no spaces.
    Word(&'static str),
    /// One of a few keywords (`setfps low|middle|high`), matched without regard to case.
    Choice {
        what: &'static str,
        words: &'static [&'static str],
    },
}

const fn num(what: &'static str, (min, max): (i64, i64)) -> Arg {
    Arg::Num { what, min, max }
}

const fn span((min, max): (u32, u32)) -> (i64, i64) {
    (min as i64, max as i64)
}

const DISTANCE: Arg = num("distance (cm)", span(MOVE_CM));
const ANGLE: Arg = num("angle (degrees)", span(TURN_DEG));
const SPEED: Arg = num("speed (cm/s)", span(SPEED_CM_S));
const COORD: (i64, i64) = (-(COORD_CM as i64), COORD_CM as i64);
const STICK: (i64, i64) = (-(RC_RANGE as i64), RC_RANGE as i64);
const XYZ: [Arg; 3] = [num("x", COORD), num("y", COORD), num("z", COORD)];
const SSID_PASS: &[Arg] = &[Arg::Word("ssid"), Arg::Word("password")];
const PORT: (i64, i64) = (PORT_RANGE.0 as i64, PORT_RANGE.1 as i64);

/// One command word of the SDK: its arguments in wire order, of which the last `optional` may
/// be left out. Parsing, `Display` and the per-argument range checks all follow this table, so
/// the three cannot disagree.
pub(super) struct Spec {
    name: &'static str,
    pub(super) args: &'static [Arg],
    optional: usize,
}

const fn cmd(name: &'static str, args: &'static [Arg]) -> Spec {
    Spec {
        name,
        args,
        optional: 0,
    }
}

#[rustfmt::skip]
static SPECS: &[Spec] = &[
    cmd("command", &[]), cmd("takeoff", &[]), cmd("land", &[]), cmd("streamon", &[]),
    cmd("streamoff", &[]), cmd("emergency", &[]), cmd("stop", &[]), cmd("mon", &[]),
    cmd("moff", &[]),
    cmd("up", &[DISTANCE]), cmd("down", &[DISTANCE]), cmd("left", &[DISTANCE]),
    cmd("right", &[DISTANCE]), cmd("forward", &[DISTANCE]), cmd("back", &[DISTANCE]),
    cmd("cw", &[ANGLE]), cmd("ccw", &[ANGLE]),
    cmd("flip", &[Arg::Flip]),
    Spec { name: "go", args: &[XYZ[0], XYZ[1], XYZ[2], SPEED, Arg::Pad("mid")], optional: 1 },
    Spec {
        name: "curve",
        args: &[
            num("x1", COORD), num("y1", COORD), num("z1", COORD),
            num("x2", COORD), num("y2", COORD), num("z2", COORD),
            num("speed (cm/s)", span(CURVE_SPEED_CM_S)), Arg::Pad("mid"),
        ],
        optional: 1,
    },
    cmd("jump", &[
        XYZ[0], XYZ[1], XYZ[2], SPEED, num("yaw (degrees)", (-360, 360)),
        Arg::Pad("mid1"), Arg::Pad("mid2"),
    ]),
    cmd("speed", &[SPEED]),
    cmd("rc", &[num("a", STICK), num("b", STICK), num("c", STICK), num("d", STICK)]),
    cmd("wifi", SSID_PASS), cmd("ap", SSID_PASS),
    cmd("mdirection", &[num("camera (0 down, 1 forward, 2 both)", (0, 2))]),
    cmd("speed?", &[]), cmd("battery?", &[]), cmd("time?", &[]), cmd("wifi?", &[]),
    cmd("sdk?", &[]), cmd("sn?", &[]), cmd("height?", &[]), cmd("temp?", &[]),
    cmd("attitude?", &[]), cmd("baro?", &[]), cmd("acceleration?", &[]), cmd("tof?", &[]),
    // SDK 3.0.
    cmd("port", &[num("state port", PORT), num("video port", PORT)]),
    cmd("setfps", &[Arg::Choice { what: "frame rate", words: &["low", "middle", "high"] }]),
    cmd("setbitrate", &[num("bit rate (0 auto, 1..=5 Mbit/s)",
        (BITRATE_CODES.0 as i64, BITRATE_CODES.1 as i64))]),
    cmd("setresolution", &[Arg::Choice { what: "resolution", words: &["low", "high"] }]),
];

impl Spec {
    pub(super) fn find(name: &str) -> Option<&'static Spec> {
        SPECS.iter().find(|s| s.name == name)
    }

    /// What the arguments should be, for the arity error: `1 argument: distance (cm) 20..=500`.
    fn usage(&self) -> String {
        let n = self.args.len();
        let count = match (n, self.optional) {
            (0, _) => return "no arguments".into(),
            (1, 0) => "1 argument".to_string(),
            (n, 0) => format!("{n} arguments"),
            (n, 1) => format!("{} or {n} arguments", n - 1),
            (n, k) => format!("{} to {n} arguments", n - k),
        };
        let list: Vec<String> = self
            .args
            .iter()
            .enumerate()
            .map(|(i, a)| match i >= n - self.optional {
                true => format!("[{a}]"),
                false => a.to_string(),
            })
            .collect();
        format!("{count}: {}", list.join(", "))
    }
}

impl fmt::Display for Arg {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Arg::Num { what, min, max } => write!(f, "{what} {min}..={max}"),
            Arg::Flip => f.write_str("direction l, r, f or b"),
            Arg::Pad(what) => write!(f, "{what} m1..m8"),
            Arg::Word(what) => f.write_str(what),
            Arg::Choice { what, words } => write!(f, "{what} {}", words.join("|")),
        }
    }
}

/// One wire argument of a command, as `Display` writes it and `validate` checks it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Value<'a> {
    Num(i64),
    Flip(FlipDir),
    Pad(MissionPad),
    Word(&'a str),
}

impl fmt::Display for Value<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Num(n) => write!(f, "{n}"),
            Value::Flip(d) => write!(f, "{}", d.letter()),
            Value::Pad(m) => write!(f, "{m}"),
            Value::Word(w) => f.write_str(w),
        }
    }
}

impl<'a> Value<'a> {
    /// Reads one argument of `command` as its table entry says.
    fn read(arg: &Arg, text: &'a str, command: &str) -> Result<Value<'a>, CommandError> {
        Ok(match arg {
            Arg::Num { .. } => Value::Num(text.parse().map_err(|_| CommandError::NotANumber {
                command: command.to_string(),
                value: text.to_string(),
            })?),
            Arg::Flip => {
                let t = text.to_ascii_lowercase();
                Value::Flip(
                    FlipDir::ALL
                        .into_iter()
                        .find(|d| t.chars().eq([d.letter()]))
                        .ok_or(CommandError::BadFlip(t))?,
                )
            }
            Arg::Pad(_) => Value::Pad(text.parse()?),
            Arg::Word(_) => Value::Word(text),
            Arg::Choice { what, words } => {
                let t = text.to_ascii_lowercase();
                let word =
                    words
                        .iter()
                        .find(|w| **w == t)
                        .ok_or_else(|| CommandError::BadChoice {
                            command: command.to_string(),
                            what,
                            value: text.to_string(),
                            choices: words.join(", "),
                        })?;
                Value::Word(word)
            }
        })
    }
}

fn nums<'a>(v: &[i64]) -> Vec<Value<'a>> {
    v.iter().map(|n| Value::Num(*n)).collect()
}

impl Command {
    /// The wire text as a name and arguments, in the order of the name's [`SPECS`] entry: what
    /// `Display` writes and `validate` checks.
    pub(super) fn wire(&self) -> (&'static str, Vec<Value<'_>>) {
        let i = |v: i32| i64::from(v);
        let u = |v: u32| i64::from(v);
        let pads =
            |v: &mut Vec<Value>, p: &[MissionPad]| v.extend(p.iter().map(|m| Value::Pad(*m)));
        match self {
            Command::Command => ("command", Vec::new()),
            Command::Takeoff => ("takeoff", Vec::new()),
            Command::Land => ("land", Vec::new()),
            Command::StreamOn => ("streamon", Vec::new()),
            Command::StreamOff => ("streamoff", Vec::new()),
            Command::Emergency => ("emergency", Vec::new()),
            Command::Stop => ("stop", Vec::new()),
            Command::Mon => ("mon", Vec::new()),
            Command::Moff => ("moff", Vec::new()),
            Command::Read(q) => (q.name(), Vec::new()),
            Command::Move(d, cm) => (d.word(), nums(&[u(*cm)])),
            Command::Cw(d) => ("cw", nums(&[u(*d)])),
            Command::Ccw(d) => ("ccw", nums(&[u(*d)])),
            Command::Speed(s) => ("speed", nums(&[u(*s)])),
            Command::MDirection(m) => ("mdirection", nums(&[i64::from(*m)])),
            Command::Flip(d) => ("flip", vec![Value::Flip(*d)]),
            Command::Go {
                x,
                y,
                z,
                speed,
                mid,
            } => {
                let mut v = nums(&[i(*x), i(*y), i(*z), u(*speed)]);
                pads(&mut v, mid.as_slice());
                ("go", v)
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
                let mut v = nums(&[i(*x1), i(*y1), i(*z1), i(*x2), i(*y2), i(*z2), u(*speed)]);
                pads(&mut v, mid.as_slice());
                ("curve", v)
            }
            Command::Jump {
                x,
                y,
                z,
                speed,
                yaw,
                mid1,
                mid2,
            } => {
                let mut v = nums(&[i(*x), i(*y), i(*z), u(*speed), i(*yaw)]);
                pads(&mut v, &[*mid1, *mid2]);
                ("jump", v)
            }
            Command::Rc { a, b, c, d } => ("rc", nums(&[i(*a), i(*b), i(*c), i(*d)])),
            Command::Wifi { ssid, pass } => ("wifi", vec![Value::Word(ssid), Value::Word(pass)]),
            Command::Ap { ssid, pass } => ("ap", vec![Value::Word(ssid), Value::Word(pass)]),
            Command::Port { state, video } => {
                ("port", nums(&[i64::from(*state), i64::from(*video)]))
            }
            Command::SetFps(f) => ("setfps", vec![Value::Word(f.word())]),
            Command::SetBitrate(b) => ("setbitrate", nums(&[i64::from(*b)])),
            Command::SetResolution(r) => ("setresolution", vec![Value::Word(r.word())]),
        }
    }
}

impl fmt::Display for Command {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (name, values) = self.wire();
        f.write_str(name)?;
        for v in values {
            write!(f, " {v}")?;
        }
        Ok(())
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
    let Some((first, args)) = words.split_first() else {
        return Err(CommandError::Empty);
    };
    let head = first.to_ascii_lowercase();
    let unknown = || CommandError::Unknown(s.trim().to_string());
    let spec = Spec::find(&head).ok_or_else(unknown)?;
    let n = spec.args.len();
    if args.len() > n || args.len() < n - spec.optional {
        return Err(CommandError::Arity {
            command: head,
            expected: spec.usage(),
            got: args.len(),
        });
    }
    let values = spec
        .args
        .iter()
        .zip(args)
        .map(|(arg, text)| Value::read(arg, text, &head))
        .collect::<Result<Vec<_>, _>>()?;
    build(spec.name, &values).ok_or_else(unknown)
}

/// The command that a [`SPECS`] entry's name and parsed arguments make; `None` only if the
/// table and this function disagree (a unit test checks every entry).
fn build(name: &str, v: &[Value]) -> Option<Command> {
    let num = |i: usize| match v.get(i) {
        Some(Value::Num(n)) => Some(*n),
        _ => None,
    };
    // Numbers far outside any range still parse, so that validate() reports them as out of
    // range; clamp into the field type without wrapping.
    let u = |i| num(i).map(|n| n.clamp(0, u32::MAX as i64) as u32);
    let s = |i| num(i).map(|n| n.clamp(i32::MIN as i64, i32::MAX as i64) as i32);
    let pad = |i: usize| match v.get(i) {
        Some(Value::Pad(p)) => Some(*p),
        _ => None,
    };
    let word = |i: usize| match v.get(i) {
        Some(Value::Word(w)) => Some(w.to_string()),
        _ => None,
    };
    if let Some(q) = Query::ALL.into_iter().find(|q| q.name() == name) {
        return Some(Command::Read(q));
    }
    if let Some(d) = Direction::ALL.into_iter().find(|d| d.word() == name) {
        return Some(Command::Move(d, u(0)?));
    }
    Some(match name {
        "command" => Command::Command,
        "takeoff" => Command::Takeoff,
        "land" => Command::Land,
        "streamon" => Command::StreamOn,
        "streamoff" => Command::StreamOff,
        "emergency" => Command::Emergency,
        "stop" => Command::Stop,
        "mon" => Command::Mon,
        "moff" => Command::Moff,
        "cw" => Command::Cw(u(0)?),
        "ccw" => Command::Ccw(u(0)?),
        "flip" => match v.first() {
            Some(Value::Flip(d)) => Command::Flip(*d),
            _ => return None,
        },
        "go" => Command::Go {
            x: s(0)?,
            y: s(1)?,
            z: s(2)?,
            speed: u(3)?,
            mid: pad(4),
        },
        "curve" => Command::Curve {
            x1: s(0)?,
            y1: s(1)?,
            z1: s(2)?,
            x2: s(3)?,
            y2: s(4)?,
            z2: s(5)?,
            speed: u(6)?,
            mid: pad(7),
        },
        "jump" => Command::Jump {
            x: s(0)?,
            y: s(1)?,
            z: s(2)?,
            speed: u(3)?,
            yaw: s(4)?,
            mid1: pad(5)?,
            mid2: pad(6)?,
        },
        "speed" => Command::Speed(u(0)?),
        "rc" => Command::Rc {
            a: s(0)?,
            b: s(1)?,
            c: s(2)?,
            d: s(3)?,
        },
        "mdirection" => Command::MDirection(num(0)?.clamp(0, u8::MAX as i64) as u8),
        "wifi" => Command::Wifi {
            ssid: word(0)?,
            pass: word(1)?,
        },
        "ap" => Command::Ap {
            ssid: word(0)?,
            pass: word(1)?,
        },
        "port" => Command::Port {
            state: u(0)?,
            video: u(1)?,
        },
        "setfps" => Command::SetFps(
            Fps::ALL
                .into_iter()
                .find(|f| Some(f.word()) == word(0).as_deref())?,
        ),
        "setbitrate" => Command::SetBitrate(u8::try_from(num(0)?.clamp(0, 255)).unwrap_or(u8::MAX)),
        "setresolution" => Command::SetResolution(
            Resolution::ALL
                .into_iter()
                .find(|r| Some(r.word()) == word(0).as_deref())?,
        ),
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn every_table_entry_parses_and_prints_back() {
        // Smallest values the entry accepts; the result must be the entry's own command.
        for spec in SPECS {
            let args: Vec<String> = spec
                .args
                .iter()
                .map(|a| match a {
                    Arg::Num { min, .. } => min.to_string(),
                    Arg::Flip => "f".into(),
                    Arg::Pad(_) => "m1".into(),
                    Arg::Word(w) => w.to_string(),
                    Arg::Choice { words, .. } => words[0].to_string(),
                })
                .collect();
            let text = std::iter::once(spec.name.to_string())
                .chain(args)
                .collect::<Vec<_>>()
                .join(" ");
            let c = parse_unchecked(&text).unwrap_or_else(|e| panic!("{text}: {e}"));
            assert_eq!(c.name(), spec.name, "{text}");
            assert_eq!(c.to_string(), text);
            assert_eq!(c.wire().1.len(), spec.args.len(), "{text}");
        }
        // And every direction and query has its entry.
        for d in Direction::ALL {
            assert!(Spec::find(d.word()).is_some(), "{}", d.word());
        }
        for q in Query::ALL {
            assert!(Spec::find(q.name()).is_some(), "{q:?}");
        }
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
            (0u32..=70000, 0u32..=70000).prop_map(|(state, video)| Command::Port { state, video }),
            (0usize..3).prop_map(|i| Command::SetFps(Fps::ALL[i])),
            (0u8..=7).prop_map(Command::SetBitrate),
            (0usize..2).prop_map(|i| Command::SetResolution(Resolution::ALL[i])),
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
    }
}

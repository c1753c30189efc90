//! Replies from the drone's command port.
//!
//! Replies carry no request id, so the client matches them to commands by keeping one command
//! in flight and by checking that the kind of reply fits the command ([`Reply::fits`]).

use std::fmt;

use super::command::{Command, CommandClass};

/// One reply datagram, parsed.
#[derive(Debug, Clone, PartialEq)]
pub enum Reply {
    /// `ok`.
    Ok,
    /// `error` with the drone's reason (`Not joystick`, `Motor stop`, `No valid imu`, …), empty
    /// when the drone gave none.
    Error(String),
    /// `unknown command: …` from older firmware; holds the rest of the text.
    UnknownCommand(String),
    /// A bare value, the answer to a read command (`87`, `801mm`, `pitch:0;roll:0;yaw:0;`).
    Value(String),
}

impl Reply {
    /// Parses a datagram leniently: surrounding whitespace, `\r\n` and NULs are ignored, and
    /// bytes that are not UTF-8 are replaced rather than rejected.
    pub fn parse(bytes: &[u8]) -> Reply {
        let text = String::from_utf8_lossy(bytes);
        Self::parse_str(&text)
    }

    /// As [`Reply::parse`], from text.
    pub fn parse_str(text: &str) -> Reply {
        let t = text.trim_matches(|c: char| c.is_whitespace() || c == '\0');
        let lower = t.to_ascii_lowercase();
        if lower == "ok" {
            Reply::Ok
        } else if lower.starts_with("unknown command") {
            let rest = t["unknown command".len()..].trim_start_matches([':', ' ']);
            Reply::UnknownCommand(rest.trim().to_string())
        } else if lower == "error" || lower.starts_with("error ") || lower.starts_with("error:") {
            let rest = t[5..].trim_start_matches([':', ' ']);
            Reply::Error(rest.trim().to_string())
        } else {
            Reply::Value(t.to_string())
        }
    }

    /// Whether the drone answered `ok`.
    pub fn is_ok(&self) -> bool {
        matches!(self, Reply::Ok)
    }

    /// The leading number of a value reply (`801mm` → 801, `87` → 87, `23.5` → 23.5).
    pub fn number(&self) -> Option<f64> {
        match self {
            Reply::Value(v) => leading_number(v),
            _ => None,
        }
    }

    /// Whether this reply could be the answer to `cmd`: a read command gets a value (or an
    /// error), every other command `ok` or an error. A value arriving for `takeoff` is a late
    /// reply of an earlier read and must not be taken as the answer.
    pub fn fits(&self, cmd: &Command) -> bool {
        match self {
            Reply::Error(_) | Reply::UnknownCommand(_) => true,
            Reply::Ok => cmd.class() != CommandClass::Read,
            Reply::Value(_) => cmd.class() == CommandClass::Read,
        }
    }
}

impl fmt::Display for Reply {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Reply::Ok => f.write_str("ok"),
            Reply::Error(r) if r.is_empty() => f.write_str("error"),
            Reply::Error(r) => write!(f, "error {r}"),
            Reply::UnknownCommand(r) => write!(f, "unknown command: {r}"),
            Reply::Value(v) => f.write_str(v),
        }
    }
}

/// The number at the start of `s` (after optional whitespace), if any.
pub fn leading_number(s: &str) -> Option<f64> {
    let t = s.trim();
    let end = t
        .char_indices()
        .find(|&(i, c)| !(c.is_ascii_digit() || c == '.' || ((c == '-' || c == '+') && i == 0)))
        .map(|(i, _)| i)
        .unwrap_or(t.len());
    t[..end].parse::<f64>().ok().filter(|v| v.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_the_replies_seen_in_practice() {
        assert_eq!(Reply::parse(b"ok"), Reply::Ok);
        assert_eq!(Reply::parse(b"ok\r\n"), Reply::Ok);
        assert_eq!(Reply::parse(b"OK"), Reply::Ok);
        assert_eq!(Reply::parse(b"error"), Reply::Error(String::new()));
        assert_eq!(
            Reply::parse(b"error Not joystick\r\n"),
            Reply::Error("Not joystick".into())
        );
        assert_eq!(
            Reply::parse(b"error Motor stop"),
            Reply::Error("Motor stop".into())
        );
        assert_eq!(
            Reply::parse(b"error No valid imu"),
            Reply::Error("No valid imu".into())
        );
        assert_eq!(
            Reply::parse(b"unknown command: hover"),
            Reply::UnknownCommand("hover".into())
        );
        assert_eq!(Reply::parse(b"87\r\n"), Reply::Value("87".into()));
        assert_eq!(Reply::parse(b"87\r\n").number(), Some(87.0));
        assert_eq!(Reply::parse(b"801mm").number(), Some(801.0));
        assert_eq!(Reply::parse(b"-12.5").number(), Some(-12.5));
        assert_eq!(Reply::parse(b"ok").number(), None);
        assert_eq!(Reply::parse(b"abc").number(), None);
        // Not UTF-8: replaced, never a panic.
        assert!(matches!(Reply::parse(&[0xff, 0xfe, b'1']), Reply::Value(_)));
        assert_eq!(Reply::parse(b""), Reply::Value(String::new()));
    }

    #[test]
    fn a_value_does_not_fit_a_motion_command() {
        let takeoff: Command = "takeoff".parse().unwrap();
        let battery: Command = "battery?".parse().unwrap();
        assert!(Reply::Ok.fits(&takeoff));
        assert!(!Reply::Value("87".into()).fits(&takeoff));
        assert!(Reply::Value("87".into()).fits(&battery));
        assert!(!Reply::Ok.fits(&battery));
        assert!(Reply::Error("Motor stop".into()).fits(&takeoff));
    }

    #[test]
    fn display_round_trips() {
        for s in [
            "ok",
            "error",
            "error Motor stop",
            "unknown command: x",
            "87",
        ] {
            assert_eq!(Reply::parse_str(s).to_string(), s);
        }
    }
}

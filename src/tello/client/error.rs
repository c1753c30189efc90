//! The client's errors, phrased so the user knows what to do.

use std::net::SocketAddr;
use std::time::Duration;

use crate::tello::command::CommandError;
use crate::tello::reply::Reply;

/// What went wrong talking to the drone, phrased so the user knows what to do.
#[derive(Debug, thiserror::Error)]
pub enum TelloError {
    /// The command breaks the SDK's rules; nothing was sent.
    #[error(transparent)]
    Invalid(#[from] CommandError),
    /// The command socket could not be bound.
    #[error("cannot open the command socket on {addr}: {source} (is another program using this port? Give another local address, or port 0 for any)")]
    Bind {
        /// The local address asked for.
        addr: SocketAddr,
        /// What the OS said.
        #[source]
        source: std::io::Error,
    },
    #[error(
        "cannot send '{command}' to {drone}: {source} (is the computer on the Tello's Wi-Fi?)"
    )]
    /// A command could not be sent.
    Send {
        /// The command.
        command: String,
        /// The drone's address.
        drone: SocketAddr,
        /// What the OS said.
        #[source]
        source: std::io::Error,
    },
    /// No reply in time, after the retries a command allows.
    #[error("{}", timeout_message(.command, *.drone, *.after, *.attempts, *.movement))]
    Timeout {
        /// The command.
        command: String,
        /// The drone's address.
        drone: SocketAddr,
        /// Time waited in all.
        after: Duration,
        /// Sends tried.
        attempts: u32,
        /// Whether it was a movement (never re-sent: it may already be flying).
        movement: bool,
    },
    /// A movement with no reply and no motion in the telemetry: given up on without a re-send.
    #[error("'{command}' looks lost: no reply and no motion in the telemetry for {:.1} s (the drone would land by itself at 15 s); not re-sent", .after.as_secs_f64())]
    Lost {
        /// The command.
        command: String,
        /// Time waited.
        after: Duration,
    },
    /// The drone answered with an error.
    #[error("the drone refused '{command}': {reply}{}", refusal_hint(.reply))]
    Refused {
        /// The command.
        command: String,
        /// Its answer.
        reply: Reply,
    },
    /// The battery is too low to go on; the client lands.
    #[error("battery at {percent} %, below the {threshold} % limit: not flying any further (charge the battery)")]
    LowBattery {
        /// The battery's charge.
        percent: i32,
        /// The limit it is below.
        threshold: u8,
    },
    /// A command given up because a safety landing started meanwhile.
    #[error("'{command}' was abandoned because the client is landing the drone")]
    Aborted {
        /// The command.
        command: String,
    },
    /// Every landing attempt failed: the drone may still be in the air.
    #[error("landing failed after {attempts} attempts in {:.1} s: {last}", .after.as_secs_f64())]
    LandingFailed {
        /// Attempts made.
        attempts: u32,
        /// Time taken in all.
        after: Duration,
        /// The last attempt's error.
        last: String,
    },
    /// A swarm drone without SDK 3.0's `port`.
    #[error("the drone at {drone} speaks SDK '{reply}', not 3.0: it cannot stream in a swarm (SDK 2.0 turns video off in station mode, and only SDK 3.0's 'port' gives each drone its own video port). Update the Tello EDU's firmware with the Tello EDU app, then check with 'hopdrone tello --drone IP command sdk?' (it answers 30)")]
    NoSdk30 {
        /// The drone.
        drone: SocketAddr,
        /// What it answered to `sdk?`.
        reply: String,
    },
    /// A swarm drone whose serial is not the swarm file's.
    #[error("the drone at {drone} has serial '{got}', not '{expected}' as the swarm file says: is the address right (see the router's list of clients)?")]
    WrongSerial {
        /// The drone.
        drone: SocketAddr,
        /// The serial the swarm file gives.
        expected: String,
        /// What the drone answered to `sn?`.
        got: String,
    },
    /// The socket failed while waiting for a reply.
    #[error("socket error while waiting for the reply to '{command}': {source}")]
    Io {
        /// The command.
        command: String,
        /// What the OS said.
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
    // `after` is one attempt's wait: the user waited for all of them.
    let mut m = if attempts > 1 {
        format!(
            "no reply to '{command}' from {drone} in {:.1} s ({attempts} attempts, {:.1} s each)",
            after.as_secs_f64() * attempts as f64,
            after.as_secs_f64()
        )
    } else {
        format!(
            "no reply to '{command}' from {drone} within {:.1} s",
            after.as_secs_f64()
        )
    };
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_timeout_says_how_long_the_user_waited_in_all() {
        let drone: SocketAddr = "127.0.0.1:8889".parse().unwrap();
        let three = timeout_message("command", drone, Duration::from_secs(7), 3, false);
        assert!(
            three.starts_with(
                "no reply to 'command' from 127.0.0.1:8889 in 21.0 s (3 attempts, 7.0 s each)"
            ),
            "{three}"
        );
        let one = timeout_message("forward 50", drone, Duration::from_secs(9), 1, true);
        assert!(
            one.starts_with(
                "no reply to 'forward 50' from 127.0.0.1:8889 within 9.0 s; not re-sent"
            ),
            "{one}"
        );
    }
}

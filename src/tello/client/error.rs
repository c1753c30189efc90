//! The client's errors, phrased so the user knows what to do.

use std::net::SocketAddr;
use std::time::Duration;

use crate::tello::command::CommandError;
use crate::tello::reply::Reply;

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
    #[error("the drone at {drone} speaks SDK '{reply}', not 3.0: it cannot stream in a swarm (SDK 2.0 turns video off in station mode, and only SDK 3.0's 'port' gives each drone its own video port). Update the Tello EDU's firmware with the Tello EDU app, then check with 'hopdrone tello --drone IP command sdk?' (it answers 30)")]
    NoSdk30 { drone: SocketAddr, reply: String },
    #[error("the drone at {drone} has serial '{got}', not '{expected}' as the swarm file says: is the address right (see the router's list of clients)?")]
    WrongSerial {
        drone: SocketAddr,
        expected: String,
        got: String,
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

//! The Tello SDK 2.0: typed commands, the UDP client, state telemetry, and a simulator on loopback.
//!
//! - [`command::Command`]: every SDK 2.0 command, range-checked, `Display` = wire text.
//! - [`reply::Reply`]: `ok`, `error …`, values.
//! - [`state::State`] and [`state::StateListener`]: telemetry from UDP 8890.
//! - [`client::Client`]: one command in flight, movements never re-sent, keep-alive, safe landing.
//! - [`sim::Simulator`]: a Tello on loopback speaking the same protocol, with a pose model,
//!   state packets, auto-land, fault injection, a record, and (with [`sim::video`]) H.264 video
//!   of its camera view.
//!
//! Every network test uses 127.0.0.1; only a user pointing the client at a real drone
//! (192.168.10.1 by default) sends anything elsewhere.

pub mod client;
pub mod command;
pub mod reply;
pub mod sim;
pub mod state;

pub use client::{Client, ClientConfig, TelloError};
pub use command::{Command, CommandError, Direction, FlipDir, Query};
pub use reply::Reply;
pub use state::{State, StateListener, StateListenerConfig};

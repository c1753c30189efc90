//! The Tello SDK 2.0: typed commands, the UDP client, state telemetry, and a simulator on loopback.
//!
//! - [`command::Command`]: every SDK 2.0 command, range-checked, `Display` = wire text.
//! - [`reply::Reply`]: `ok`, `error …`, values.
//! - [`state::State`] and [`state::StateListener`]: telemetry from UDP 8890.
//! - [`client::Client`]: one command in flight, movements never re-sent, keep-alive, safe landing.

pub mod client;
pub mod command;
pub mod reply;
pub mod sim;
pub mod state;

pub use client::{Client, ClientConfig, TelloError};
pub use command::{Command, CommandError, Direction, FlipDir, Query};
pub use reply::Reply;
pub use state::{State, StateListener, StateListenerConfig};

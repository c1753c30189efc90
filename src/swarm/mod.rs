//! Several drones from one process, each flying its own mission by its own cards, under rules
//! they share: a layer over the library's public API, above [`crate::pilot`].
//!
//! - [`file`](mod@file): the swarm file (drones, missions, start poses, `[safety]`, `[video]`).
//! - [`telemetry`]: one state socket for every drone, sorted by the sender's address.
//! - [`guard`]: each drone's estimated position, and the move guard that keeps the drones
//!   `min_separation_m` apart ([`crate::pilot::MoveGuard`]).
//! - [`run`]: one pilot per drone, decode and detection of all of them on one bounded pool,
//!   and the swarm-wide landing (every drone at once).
//!
//! docs/swarm.md is the reference.

pub mod file;
pub mod guard;
pub mod run;
pub mod telemetry;

pub use file::{OnFailure, Safety, StartPose, Swarm, SwarmDrone, SwarmError, VideoSettings};
pub use guard::{Positions, SeparationGuard};
pub use run::{
    fly_swarm, DroneReport, SwarmConfig, SwarmControl, SwarmEvent, SwarmObserver, SwarmReport,
    SwarmSetupError,
};

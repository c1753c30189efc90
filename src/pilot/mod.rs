//! From frames to flight: missions, voting over frames, and the safe flight loop. The only module
//! that knows every stage.

mod action;
pub mod approach;
pub mod vote;

pub use vote::{VoteConfig, Voter};
pub mod mission;

pub use mission::{Action, Binding, Mission, MissionError};
pub mod flight;
pub mod guard;
mod observe;
pub mod perceive;
mod report;
pub mod sequence;
mod signals;
pub mod transcript;

pub use flight::{
    fly, fly_with_telemetry, Event, FlightConfig, FlightError, FlightReport, Histogram,
    InjectPanic, Observer, Outcome, Touchdown, LANDING_FAILED,
};
pub use guard::MoveGuard;
pub use perceive::{FrameOutcome, Perception, Sighting};
pub use transcript::{LineSink, Transcript};
pub mod link;

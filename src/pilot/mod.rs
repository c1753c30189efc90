//! From frames to flight: missions, voting over frames, and the safe flight loop. The only module
//! that knows every stage.

pub mod vote;

pub use vote::{VoteConfig, Voter};
pub mod mission;

pub use mission::{Binding, Mission, MissionError};
pub mod chaos;
pub mod flight;
pub mod perceive;
pub mod sequence;

pub use flight::{
    fly, Event, FlightConfig, FlightError, FlightReport, Histogram, InjectPanic, Observer, Outcome,
    LANDING_FAILED,
};
pub use perceive::{FrameOutcome, Perception, Sighting};
pub mod demo;
pub mod link;

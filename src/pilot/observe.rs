//! What the flight loop tells the outside, and who listens: the [`Event`]s of a flight in order
//! and the [`Observer`] that receives them with every frame and telemetry packet (the live
//! transcript, a recording, the browser view). Plain data and one trait, apart from the loop that
//! produces them.

use std::time::Duration;

use super::perceive::FrameOutcome;
use crate::tello::state::TimedState;
use crate::video::source::Frame;

/// What happened, in order, for a live transcript.
#[derive(Debug, Clone)]
pub enum Event {
    /// A marker was read and recognised in frame `frame`.
    Recognized {
        /// Frame number.
        frame: u64,
        /// The pattern's name.
        name: String,
        /// Quarter turns it was read in.
        rotation: u8,
        /// Bits away from the pattern.
        distance: usize,
        /// Votes it has now.
        votes: usize,
    },
    /// A marker was read but rejected.
    Rejected {
        /// Frame number.
        frame: u64,
        /// Why (too far, ambiguous, …).
        reason: String,
    },
    /// A pattern's vote completed and its commands start.
    Fired {
        /// Frame number.
        frame: u64,
        /// The pattern's name.
        name: String,
        /// The commands it will send.
        commands: Vec<String>,
    },
    /// A pattern's vote completed but it may not fly now.
    Held {
        /// Frame number.
        frame: u64,
        /// The pattern's name.
        name: String,
        /// Why it may not fly now (not airborne, already airborne, …).
        why: String,
    },
    /// A command left for the drone.
    Sent {
        /// Its text.
        command: String,
    },
    /// The drone answered (or the wait ended).
    Replied {
        /// The command.
        command: String,
        /// The reply, or the error.
        reply: String,
        /// From send to reply.
        took: Duration,
    },
    /// What a pose-guided action (`approach`, `align`, `center`) measured and decided, and how
    /// it ended.
    Approach {
        /// What it measured and decided.
        text: String,
    },
    /// Something the pilot should know that is no command: a refused Ctrl-Z, what the flight
    /// is waiting for.
    Notice {
        /// The notice.
        text: String,
    },
    /// The safety path started.
    Landing {
        /// Why (a signal, an error, the view's LAND, …).
        why: String,
    },
    /// The flight is over.
    Finished {
        /// How it ended, as printed on the final line.
        outcome: String,
    },
}

/// Watches a flight: a live transcript, a recording, the browser view.
///
/// Every method runs on the flight loop's thread, between frames: an observer must only copy
/// what it needs and return (hand slow work such as JPEG encoding to a thread of its own), or it
/// slows the loop that keeps the drone safe.
pub trait Observer {
    /// Called for every event, in order, on the flight loop's thread.
    fn event(&mut self, event: &Event);
    /// Every processed frame with what was seen in it (default: nothing).
    fn frame(&mut self, _frame: &Frame, _outcome: &FrameOutcome) {}
    /// Each new telemetry packet the loop sees, once (default: nothing).
    fn telemetry(&mut self, _state: &TimedState) {}
}

impl<F: FnMut(&Event)> Observer for F {
    fn event(&mut self, event: &Event) {
        self(event)
    }
}

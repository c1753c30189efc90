//! What the simulator received and did, so tests and users can check what happened.
//!
//! Poses come in pairs: `pose` is where the drone really is (the camera renders from it) and
//! `nominal` where dead reckoning of the commands puts it; with drift on they part, and
//! [`Record::final_poses`] tells how far the drone ended from where it should be.

use std::net::SocketAddr;

use serde::Serialize;

use super::drift::MoveError;
use super::pose::Pose;
use crate::tello::command::{parse_unchecked, CommandClass};

/// One thing that happened, at simulated time `t` (seconds since the simulator started).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Event {
    /// Simulated seconds since the start.
    pub t: f64,
    /// What happened.
    #[serde(flatten)]
    pub kind: EventKind,
}

/// What happened, tagged `event` in the JSON record.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "event", rename_all = "snake_case")]
pub enum EventKind {
    /// A datagram on the command port (in SDK mode).
    Received {
        /// Sender.
        from: SocketAddr,
        /// The datagram's text.
        text: String,
    },
    /// A datagram before `command`: the drone stays silent.
    Ignored {
        /// Sender.
        from: SocketAddr,
        /// The datagram's text.
        text: String,
    },
    /// A reply that left the socket.
    Replied {
        /// Recipient.
        to: SocketAddr,
        /// The reply's text.
        text: String,
    },
    /// A command datagram that fault injection lost on its way: the drone never saw it.
    CommandLost {
        /// Sender.
        from: SocketAddr,
        /// The datagram's text.
        text: String,
    },
    /// The drone refused `land` (`text` is its reply).
    LandRefused {
        /// The reply.
        text: String,
    },
    /// A reply that fault injection threw away.
    ReplyDropped {
        /// Intended recipient.
        to: SocketAddr,
        /// The reply's text.
        text: String,
    },
    /// A command started moving the drone: from and to where really (`to` with the drift
    /// error `error` flown in), and from and to where as commanded.
    MotionStarted {
        /// The command.
        command: String,
        /// Where the drone really started.
        from: Pose,
        /// Where it really goes.
        to: Pose,
        /// Where dead reckoning had it start.
        nominal_from: Pose,
        /// Where the command sends it.
        nominal_to: Pose,
        /// The drift flown in.
        error: MoveError,
        /// How long the move takes, simulated seconds.
        duration_s: f64,
    },
    /// A movement finished (or was cut short by `stop`/`emergency`): the true pose and the
    /// nominal one.
    MotionDone {
        /// The command.
        command: String,
        /// Where the drone really is.
        pose: Pose,
        /// Where dead reckoning puts it.
        nominal: Pose,
        /// Whether the move ran to its end.
        completed: bool,
    },
    /// The drone landed by itself.
    AutoLand {
        /// Why (no command for 15 s while airborne, or an empty battery).
        reason: String,
    },
    /// Motors off at once.
    Emergency {
        /// Where it really was.
        pose: Pose,
        /// Where dead reckoning had it.
        nominal: Pose,
    },
    /// The drone touched down.
    Landed {
        /// Where.
        pose: Pose,
    },
    /// The drone took off.
    TookOff {
        /// From where.
        pose: Pose,
    },
    /// The stream started.
    StreamOn {
        /// Where the video goes.
        to: SocketAddr,
    },
    /// The stream stopped.
    StreamOff,
    /// The video component could not start.
    VideoError {
        /// Why.
        message: String,
    },
    /// The run's drift bias, drawn at the start (only when drift is on): every move's error
    /// is this plus its own noise.
    DriftBias {
        /// The bias.
        bias: MoveError,
    },
    /// The simulator stopped with the drone here, and dead reckoning there.
    Finished {
        /// Where it really is.
        pose: Pose,
        /// Where dead reckoning puts it.
        nominal: Pose,
    },
}

/// One movement as the record tells it: where it started and ended, really and nominally.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlownMove {
    /// The command.
    pub command: String,
    /// Where it really started.
    pub from: Pose,
    /// Where it really ended.
    pub to: Pose,
    /// Where dead reckoning had it start.
    pub nominal_from: Pose,
    /// Where dead reckoning had it end.
    pub nominal_to: Pose,
    /// The drift flown in.
    pub error: MoveError,
    /// Whether the move ran to its end.
    pub completed: bool,
}

/// The simulator's log, in order.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Record {
    /// Every event, in time order.
    pub events: Vec<Event>,
}

impl Record {
    /// Every command text received in SDK mode, in order (including reads and `rc`).
    pub fn commands(&self) -> Vec<String> {
        self.events
            .iter()
            .filter_map(|e| match &e.kind {
                EventKind::Received { text, .. } => Some(text.clone()),
                _ => None,
            })
            .collect()
    }

    /// Only the commands that move the drone or change flight state (takeoff, moves, turns,
    /// flips, land, emergency, stop), in order: the sequence a mission test compares.
    pub fn motion_commands(&self) -> Vec<String> {
        self.commands()
            .into_iter()
            .filter(|t| parse_unchecked(t).is_ok_and(|c| c.class() == CommandClass::Motion))
            .collect()
    }

    /// Every reply sent, in order.
    pub fn replies(&self) -> Vec<String> {
        self.events
            .iter()
            .filter_map(|e| match &e.kind {
                EventKind::Replied { text, .. } => Some(text.clone()),
                _ => None,
            })
            .collect()
    }

    /// The true pose after each movement (completed or cut short).
    pub fn poses(&self) -> Vec<Pose> {
        self.moves().into_iter().map(|m| m.to).collect()
    }

    /// The nominal pose after each movement, as [`Record::poses`].
    pub fn nominal_poses(&self) -> Vec<Pose> {
        self.moves().into_iter().map(|m| m.nominal_to).collect()
    }

    /// Every movement that ended, in order, each start paired with its end.
    pub fn moves(&self) -> Vec<FlownMove> {
        let mut out = Vec::new();
        let mut started = None;
        for e in &self.events {
            match &e.kind {
                EventKind::MotionStarted {
                    from,
                    nominal_from,
                    error,
                    ..
                } => started = Some((*from, *nominal_from, *error)),
                EventKind::MotionDone {
                    command,
                    pose,
                    nominal,
                    completed,
                } => {
                    let (from, nominal_from, error) =
                        started
                            .take()
                            .unwrap_or((*pose, *nominal, MoveError::default()));
                    out.push(FlownMove {
                        command: command.clone(),
                        from,
                        to: *pose,
                        nominal_from,
                        nominal_to: *nominal,
                        error,
                        completed: *completed,
                    });
                }
                _ => {}
            }
        }
        out
    }

    /// Where the drone ended and where dead reckoning says it should be (true, nominal): from
    /// the end of the run, else the last movement or emergency.
    pub fn final_poses(&self) -> Option<(Pose, Pose)> {
        self.events.iter().rev().find_map(|e| match &e.kind {
            EventKind::Finished { pose, nominal }
            | EventKind::MotionDone { pose, nominal, .. }
            | EventKind::Emergency { pose, nominal } => Some((*pose, *nominal)),
            _ => None,
        })
    }

    /// The run's drift bias, if drift was on.
    pub fn drift_bias(&self) -> Option<MoveError> {
        self.events.iter().find_map(|e| match &e.kind {
            EventKind::DriftBias { bias } => Some(*bias),
            _ => None,
        })
    }

    /// Whether any event matches.
    pub fn any(&self, f: impl Fn(&EventKind) -> bool) -> bool {
        self.events.iter().any(|e| f(&e.kind))
    }

    /// The record as pretty JSON (`sim --record`), empty if it cannot be written.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }
}

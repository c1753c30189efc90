//! What the flight loop (through the observer), the browser threads (LAND) and `sim --view`
//! hand to the hub: below both the observer and the hub, so that neither imports the other.

use std::sync::Arc;
use std::time::Duration;

use super::json::{PoseJson, ReportJson, TelemetryJson};
use crate::hopfield::Recognition;
use crate::pilot::{Event, Sighting};
use crate::tello::state::TimedState;

/// What the loop hands to the hub.
pub(crate) enum Msg {
    Event(Event),
    Frame(FrameSummary),
    Telemetry(TimedState),
    /// The LAND button, Escape, or `POST /api/land`.
    LandRequested(String),
    Report(ReportJson),
    /// The simulator's state, as telemetry, and its transcript lines (`sim --view`; made by
    /// `view::sim`, so that nothing else in the view knows the simulator).
    SimTelemetry(TelemetryJson),
    SimLine {
        t: f64,
        text: String,
    },
}

/// One frame as the view needs it: no pixels (those go to the encoder), names shared.
pub(crate) struct FrameSummary {
    pub frame: u64,
    pub processed: u64,
    pub width: u32,
    pub height: u32,
    pub age: Duration,
    pub detect: Duration,
    pub recognize: Duration,
    pub sightings: Vec<SightingSummary>,
    pub candidate: Option<usize>,
}

#[cfg(test)]
impl FrameSummary {
    /// A 480×360 frame with one unrecognised 10-pixel quad whose left edge is at `x`.
    pub(crate) fn unknown_at(frame: u64, x: f32) -> FrameSummary {
        FrameSummary {
            frame,
            processed: frame,
            width: 480,
            height: 360,
            age: Duration::from_millis(5),
            detect: Duration::from_millis(2),
            recognize: Duration::from_micros(100),
            sightings: vec![SightingSummary {
                corners: [[x, 0.0], [x + 10.0, 0.0], [x + 10.0, 10.0], [x, 10.0]],
                known: None,
                reason: Some("spurious".into()),
                pose: None,
            }],
            candidate: None,
        }
    }
}

pub(crate) struct SightingSummary {
    pub corners: [[f32; 2]; 4],
    /// (name, rotation in quarter turns, bits off) when recognised.
    pub known: Option<(Arc<str>, u8, usize)>,
    pub reason: Option<String>,
    pub pose: Option<PoseJson>,
}

/// The marker's distance and bearing, when the mission gives its size (`pilot::Sighting::pose`).
fn pose_of(s: &Sighting) -> Option<PoseJson> {
    s.pose.as_ref().map(PoseJson::from)
}

impl SightingSummary {
    pub(crate) fn of(s: &Sighting) -> SightingSummary {
        let c = s.detection.corners;
        let (known, reason) = match &s.recognition {
            Recognition::Known {
                name,
                rotation,
                distance,
                ..
            } => (Some((name.clone(), *rotation, *distance)), None),
            Recognition::Unknown { reason } => (None, Some(reason.to_string())),
        };
        SightingSummary {
            corners: c.map(|p| [p.x, p.y]),
            known,
            reason,
            pose: pose_of(s),
        }
    }
}

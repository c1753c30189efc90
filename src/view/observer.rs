//! The loop's side of the view: copies and returns.
//!
//! Every method runs on the flight loop's thread. Each copies what it needs into a bounded
//! channel with `try_send` (when the hub is behind, the message is dropped and counted, never
//! waited for) and, for frames, offers the picture to the JPEG encoder, which takes it only
//! when idle and watched. Nothing here blocks or takes a lock a browser thread holds.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::SyncSender;
use std::sync::Arc;
use std::time::{Duration, Instant};

use super::camera::Feed;
use super::json::PoseJson;
use crate::hopfield::Recognition;
use crate::pilot::{Event, FrameOutcome, Observer, Sighting};
use crate::tello::state::TimedState;
use crate::video::source::Frame;

/// What the loop hands to the hub.
pub(crate) enum Msg {
    Event(Event),
    Frame(FrameSummary),
    Telemetry(TimedState),
    /// The LAND button, Escape, or `POST /api/land`.
    LandRequested(String),
    Report(super::hub::ReportJson),
    /// The simulator's state and its transcript lines (`sim --view`).
    SimStatus(crate::tello::sim::SimStatus),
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

pub(crate) struct SightingSummary {
    pub corners: [[f32; 2]; 4],
    /// (name, rotation in quarter turns, bits off) when recognised.
    pub known: Option<(Arc<str>, u8, usize)>,
    pub reason: Option<String>,
    pub pose: Option<PoseJson>,
}

/// The marker's distance and bearing, once the pose work gives sightings a pose
/// (`pilot::Sighting::pose`): this becomes `s.pose.as_ref().map(PoseJson::from)` then. The
/// conversion, the JSON, the state and the page already carry and draw it.
fn pose_of(_s: &Sighting) -> Option<PoseJson> {
    None
}

impl SightingSummary {
    fn of(s: &Sighting) -> SightingSummary {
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

/// The view's [`Observer`]: pass it to the flight (alone or beside the terminal transcript).
pub struct ViewObserver {
    pub(crate) tx: SyncSender<Msg>,
    pub(crate) feed: Option<Feed>,
    pub(crate) processed: u64,
    pub(crate) dropped: Arc<AtomicU64>,
}

impl ViewObserver {
    fn send(&self, m: Msg) {
        if self.tx.try_send(m).is_err() {
            self.dropped.fetch_add(1, Ordering::Relaxed);
        }
    }
}

impl Observer for ViewObserver {
    fn event(&mut self, e: &Event) {
        self.send(Msg::Event(e.clone()));
    }

    fn frame(&mut self, frame: &Frame, outcome: &FrameOutcome) {
        self.processed += 1;
        let observed = Instant::now();
        self.send(Msg::Frame(FrameSummary {
            frame: frame.index,
            processed: self.processed,
            width: frame.image.width(),
            height: frame.image.height(),
            age: observed.saturating_duration_since(frame.arrived),
            detect: outcome.detect,
            recognize: outcome.recognize,
            sightings: outcome.sightings.iter().map(SightingSummary::of).collect(),
            candidate: outcome.candidate,
        }));
        if let Some(feed) = &mut self.feed {
            feed.offer(&frame.image, frame.index);
        }
    }

    fn telemetry(&mut self, state: &TimedState) {
        self.send(Msg::Telemetry(state.clone()));
    }
}

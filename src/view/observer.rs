//! The loop's side of the view: copies and returns.
//!
//! Every method runs on the flight loop's thread. Each copies what it needs into a bounded
//! channel with `try_send` (when the hub is behind, the message is dropped and counted, never
//! waited for) and, for frames, offers the picture to the JPEG encoder, which takes it only
//! when idle and watched. Nothing here blocks or takes a lock a browser thread holds.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::SyncSender;
use std::sync::Arc;
use std::time::Instant;

use super::camera::Feed;
use super::msg::{FrameSummary, Msg, SightingSummary};
use crate::pilot::{Event, FrameOutcome, Observer};
use crate::tello::state::TimedState;
use crate::video::source::Frame;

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

/// The terminal transcript and the view, both watching one flight: what `fly --view` and the
/// Python package's `fly(view=...)` hand the pilot.
pub struct Tee<'a> {
    /// The first watcher (the transcript).
    pub first: &'a mut dyn Observer,
    /// The view, when there is one.
    pub view: Option<ViewObserver>,
}

impl Observer for Tee<'_> {
    fn event(&mut self, e: &Event) {
        self.first.event(e);
        if let Some(v) = &mut self.view {
            v.event(e);
        }
    }

    fn frame(&mut self, frame: &Frame, outcome: &FrameOutcome) {
        self.first.frame(frame, outcome);
        if let Some(v) = &mut self.view {
            v.frame(frame, outcome);
        }
    }

    fn telemetry(&mut self, state: &TimedState) {
        self.first.telemetry(state);
        if let Some(v) = &mut self.view {
            v.telemetry(state);
        }
    }
}

//! The hub: one thread turns what the loop handed over into the view's state (what
//! `/api/state` returns; [`super::model`]) and a numbered ring of JSON events (what `/events`
//! streams).
//!
//! Browser threads lock [`Shared::inner`] only to copy out a snapshot or the events after their
//! cursor, and write to their socket after letting go; the loop never takes this lock at all.

use std::collections::VecDeque;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, SyncSender, TryRecvError};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::time::{Duration, Instant};

use super::camera::Camera;
use super::json::{ms, Envelope};
use super::model::Model;
use super::msg::Msg;
use super::About;

/// Events kept for clients that fall behind or reconnect (about 100 s of a 30 fps flight).
const RING: usize = 4096;
/// Transcript entries kept; `/api/state` returns the newest [`SNAPSHOT_TRANSCRIPT`].
const TRANSCRIPT: usize = 2000;
const SNAPSHOT_TRANSCRIPT: usize = 300;

/// Everything the view's threads share.
pub(crate) struct Shared {
    inner: Mutex<Inner>,
    changed: Condvar,
    pub camera: Arc<Camera>,
    pub stop: AtomicBool,
    /// Set when the view itself asked for the landing.
    pub land_requested: AtomicBool,
    pub tx: SyncSender<Msg>,
    /// Requests from clients that watch (the page, `/events`, the camera endpoints).
    pub viewers: AtomicU64,
    /// Messages the loop could not hand over because the hub was behind.
    pub dropped: Arc<AtomicU64>,
    pub sse_messages: AtomicU64,
    pub jpegs_sent: AtomicU64,
    pub epoch: Instant,
}

struct Inner {
    model: Model,
    ring: VecDeque<(u64, Arc<str>)>,
    seq: u64,
}

/// What `/events` gives a client after its cursor.
pub(crate) enum Batch {
    Events(Vec<(u64, Arc<str>)>),
    /// The cursor fell out of the ring: start again from `seq` after a fresh snapshot.
    Lagged {
        seq: u64,
    },
    /// Nothing new in time (or the view is stopping).
    Idle,
}

impl Shared {
    pub fn new(
        about: &About,
        camera: Arc<Camera>,
        tx: SyncSender<Msg>,
        dropped: Arc<AtomicU64>,
    ) -> Shared {
        Shared {
            inner: Mutex::new(Inner {
                model: Model::new(about),
                ring: VecDeque::with_capacity(RING),
                seq: 0,
            }),
            changed: Condvar::new(),
            camera,
            stop: AtomicBool::new(false),
            land_requested: AtomicBool::new(false),
            tx,
            viewers: AtomicU64::new(0),
            dropped,
            sse_messages: AtomicU64::new(0),
            jpegs_sent: AtomicU64::new(0),
            epoch: Instant::now(),
        }
    }

    fn lock(&self) -> MutexGuard<'_, Inner> {
        self.inner.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// The newest event number (a `/events?since=` that misses nothing after this snapshot).
    pub fn seq(&self) -> u64 {
        self.lock().seq
    }

    /// `/api/state`, serialised under the lock (a few hundred transcript lines: well under a
    /// millisecond), written to the client after it is released.
    pub fn snapshot_json(&self, transcript: Option<usize>) -> String {
        let now = Instant::now();
        let g = self.lock();
        let entries = transcript
            .unwrap_or(SNAPSHOT_TRANSCRIPT)
            .min(SNAPSHOT_TRANSCRIPT);
        let snap = g
            .model
            .snapshot(g.seq, now, self.epoch, &self.dropped, entries);
        serde_json::to_string(&snap).unwrap_or_else(|e| format!("{{\"error\":\"{e}\"}}"))
    }

    /// The `X-Overlay` header for a picture of frame `frame` ([`super::json::overlay_header`]):
    /// that frame's own summary, never another's. The loop hands the summary over before the
    /// picture, but this hub may apply it after the picture is encoded, so it waits up to
    /// `wait` for one still to come; `None` when it fell out of the ring, was dropped, or
    /// there are none (the simulator's camera).
    pub fn overlay(&self, frame: u64, wait: Duration) -> Option<String> {
        let deadline = Instant::now() + wait;
        let mut g = self.lock();
        loop {
            if let Some(f) = g.model.summary(frame) {
                return super::json::overlay_header(f);
            }
            let now = Instant::now();
            if !g.model.awaits_summary(frame) || now >= deadline || self.stop.load(Ordering::SeqCst)
            {
                return None;
            }
            g = self
                .changed
                .wait_timeout(g, deadline - now)
                .unwrap_or_else(|p| p.into_inner())
                .0;
        }
    }

    /// Events after `cursor`, waiting up to `timeout` for one.
    pub fn events_after(&self, cursor: u64, timeout: Duration, max: usize) -> Batch {
        let deadline = Instant::now() + timeout;
        let mut g = self.lock();
        loop {
            if g.seq > cursor {
                let first = g.ring.front().map(|e| e.0).unwrap_or(g.seq + 1);
                if first > cursor + 1 {
                    return Batch::Lagged { seq: g.seq };
                }
                let skip = (cursor + 1 - first) as usize;
                let v = g.ring.iter().skip(skip).take(max).cloned().collect();
                return Batch::Events(v);
            }
            let now = Instant::now();
            if now >= deadline || self.stop.load(Ordering::SeqCst) {
                return Batch::Idle;
            }
            g = self
                .changed
                .wait_timeout(g, deadline - now)
                .unwrap_or_else(|p| p.into_inner())
                .0;
        }
    }

    /// Hands `m` to the hub, or counts it dropped when the hub is behind.
    pub fn publish(&self, m: Msg) {
        if self.tx.try_send(m).is_err() {
            self.dropped.fetch_add(1, Ordering::Relaxed);
        }
    }

    /// How this share's view has done so far.
    pub fn stats(&self) -> super::ViewStats {
        let c = &self.camera.counters;
        let encoded = c.encoded.load(Ordering::Relaxed);
        super::ViewStats {
            dropped: self.dropped.load(Ordering::Relaxed),
            frames_taken: c.taken.load(Ordering::Relaxed),
            frames_busy: c.busy.load(Ordering::Relaxed),
            jpegs_encoded: encoded,
            encode_ms: c.encode_us.load(Ordering::Relaxed) as f64 / 1e3 / encoded.max(1) as f64,
            jpegs_sent: self.jpegs_sent.load(Ordering::Relaxed),
            events_sent: self.sse_messages.load(Ordering::Relaxed),
        }
    }

    /// Notes that `by` asked the view to land (shown before the landing it starts).
    pub fn land_requested_by(&self, by: &str) {
        self.publish(Msg::LandRequested(by.into()));
        self.land_requested.store(true, Ordering::SeqCst);
    }

    /// Wakes every waiting client (the view is stopping).
    pub fn wake_all(&self) {
        let _g = self.lock();
        self.changed.notify_all();
    }

    /// Applies a batch under one lock and wakes the waiting clients once.
    fn apply(&self, batch: Vec<Msg>) {
        let now = Instant::now();
        let t_ms = ms(now - self.epoch);
        let mut g = self.lock();
        let mut published = false;
        for msg in batch {
            published |= g.publish(msg, now, self.epoch, t_ms);
        }
        drop(g);
        if published {
            self.changed.notify_all();
        }
    }
}

impl Inner {
    /// Applies one message and publishes what it produced; returns whether anything was.
    fn publish(&mut self, msg: Msg, now: Instant, epoch: Instant, t_ms: f64) -> bool {
        let out = self.model.apply(msg, now, epoch);
        if out.is_empty() {
            return false;
        }
        for (message, log) in out {
            self.seq += 1;
            let env = Envelope {
                seq: self.seq,
                t_ms,
                log,
                message,
            };
            let text: Arc<str> = match serde_json::to_string(&env) {
                Ok(s) => s.into(),
                Err(e) => {
                    tracing::warn!("view: cannot serialise an event: {e}");
                    continue;
                }
            };
            if self.ring.len() == RING {
                self.ring.pop_front();
            }
            let seq = self.seq;
            self.ring.push_back((seq, text));
            if log {
                let t = &mut self.model.transcript;
                if t.len() == TRANSCRIPT {
                    t.pop_front();
                }
                t.push_back(env);
            }
        }
        true
    }
}

/// How often the hub collects what the loop handed over. It polls rather than waits, so a
/// `try_send` on the loop's side never has a sleeping thread to wake: no system call, and no
/// chance for the scheduler to switch away from the loop there.
const POLL: Duration = Duration::from_millis(10);

/// The hub thread: applies messages until every sender is gone or the view stops.
pub(crate) fn run(shared: &Shared, rx: Receiver<Msg>) {
    run_all(&[(shared, rx)]);
}

/// One hub thread for several views' shares (a swarm's drones): each turn collects what every
/// loop handed over, until every sender is gone or every view stops.
pub(crate) fn run_all<S: std::ops::Deref<Target = Shared>>(hubs: &[(S, Receiver<Msg>)]) {
    let mut batch = Vec::new();
    let mut open = vec![true; hubs.len()];
    while open.iter().any(|o| *o) {
        for ((shared, rx), open) in hubs.iter().zip(open.iter_mut()) {
            if !*open {
                continue;
            }
            if shared.stop.load(Ordering::SeqCst) {
                *open = false;
                continue;
            }
            loop {
                match rx.try_recv() {
                    Ok(m) => batch.push(m),
                    Err(TryRecvError::Empty) => break,
                    Err(TryRecvError::Disconnected) => {
                        *open = false;
                        break;
                    }
                }
            }
            if !batch.is_empty() {
                shared.apply(std::mem::take(&mut batch));
            }
        }
        std::thread::sleep(POLL);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pilot::{FlightConfig, Mission};
    use std::sync::mpsc;

    fn summary(frame: u64) -> Msg {
        Msg::Frame(super::super::msg::FrameSummary::unknown_at(
            frame,
            frame as f32,
        ))
    }

    #[test]
    fn a_pictures_overlay_waits_for_its_own_frames_summary_and_no_other() {
        let (camera, _feed, encoder) =
            super::super::camera::start(super::super::CameraConfig::default()).unwrap();
        let (tx, _rx) = mpsc::sync_channel(16);
        let about = About::flight("t", &Mission::builtin(), &FlightConfig::default(), 15);
        let shared = Arc::new(Shared::new(
            &about,
            camera.clone(),
            tx,
            Arc::new(AtomicU64::new(0)),
        ));
        shared.apply(vec![summary(5)]);
        // Frame 7's summary reaches the hub 50 ms after its picture is asked for.
        let late = shared.clone();
        let hub = std::thread::spawn(move || {
            std::thread::sleep(Duration::from_millis(50));
            late.apply(vec![summary(6), summary(7)]);
        });
        let t = Instant::now();
        let o = shared.overlay(7, Duration::from_secs(10)).expect("it came");
        let waited = t.elapsed();
        hub.join().unwrap();
        let v: serde_json::Value = serde_json::from_str(&o).unwrap();
        assert_eq!(v["frame"], 7);
        assert_eq!(v["sightings"][0]["corners"][0][0], 7.0);
        assert!(waited >= Duration::from_millis(40), "{waited:?}");
        let five: serde_json::Value =
            serde_json::from_str(&shared.overlay(5, Duration::ZERO).unwrap()).unwrap();
        assert_eq!(five["frame"], 5);
        // Older than the newest and never processed: none, at once.
        let t = Instant::now();
        assert!(shared.overlay(4, Duration::from_secs(10)).is_none());
        assert!(t.elapsed() < Duration::from_secs(5));
        // Newer but never handed over (dropped): none once the wait is over.
        let t = Instant::now();
        assert!(shared.overlay(9, Duration::from_millis(100)).is_none());
        assert!(t.elapsed() >= Duration::from_millis(90));
        camera.close();
        encoder.join().unwrap();
    }
}

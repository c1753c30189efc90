//! The safety path: one landing at a time, never cut short, and not given up before its deadline.
//!
//! A landing is `stop` (hover, so that `land` is accepted), then `land`, sent again whenever
//! neither its reply nor telemetry has come for `land_retry_pause` (half a second), after a
//! refusal, and when fresh telemetry shows no motion for half the lost-move window (the `land`
//! was lost). A second `land` is harmless, unlike a second move. A failed send is one more
//! attempt, never the end (a failed `stop` is tried again before any `land`: after a `land`
//! nothing else goes out). The landing ends only when
//! - a reply that answers *this* `land` arrives: a late answer to the safety `stop` or to an
//!   earlier command is claimed by that command first (when the stop got no reply within its
//!   wait, it stays remembered for `landing_late_reply`), and an `ok` while fresh telemetry
//!   still shows the drone in the air counts only once the telemetry agrees; or
//! - fresh telemetry shows the drone on the ground, or a `land` is answered `error Motor stop`
//!   (the Tello's answer when its motors are off); or
//! - the deadline passes: `landing_retry_for` (30 s) from the first landing request, whoever
//!   made it, however long the link has been silent.

use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

use super::exchange::{moved, Outstanding};
use super::{lock, Client, Inner, Io, TelloError, STATE_FRESH};
use crate::tello::command::Command;
use crate::tello::reply::Reply;
use crate::tello::state::State;

/// One thing the safety path did or learnt, in order: what a transcript shows of a landing, since
/// the safety path runs inside the client where no observer reaches.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum LandingStep {
    /// A datagram left: `stop` or `land` (its attempt number, 1-based).
    Sent {
        /// The command's text.
        command: String,
        /// How many of this command the landing has sent, this one included.
        attempt: u32,
    },
    /// A reply was taken as the answer to `command`.
    Replied {
        /// The command it answers (the safety `stop`, a movement it cut short, or `land`).
        command: String,
        /// The reply's text.
        reply: String,
        /// Since that command left (for `land`, its newest attempt).
        took: Duration,
    },
    /// Fresh telemetry showed the drone on the ground.
    Ground {
        /// The packet's height (`h`), when it has one.
        height_cm: Option<i32>,
    },
    /// Anything else worth a line: a failed send, a reply dropped, giving up.
    Note {
        /// The line.
        text: String,
    },
}

/// Steps kept until the pilot takes them; a landing has a few dozen at most (30 s of retries
/// twice a second), so the cap only guards against a caller that never takes them.
const LANDING_LOG_CAP: usize = 256;

impl Client {
    /// Takes what the safety path has done since the last call, oldest first.
    pub fn take_landing_steps(&self) -> Vec<LandingStep> {
        std::mem::take(&mut *lock(&self.inner.landing_log))
    }
}

impl Inner {
    fn log_landing(&self, step: LandingStep) {
        let mut log = lock(&self.landing_log);
        if log.len() < LANDING_LOG_CAP {
            log.push(step);
        }
    }
}

/// Whether the safety path is running or has given up.
#[derive(Debug, Default)]
pub(super) struct Landing {
    /// Set when a safety landing gave up: every later one reports the same.
    pub(super) failed: Option<(u32, Duration, String)>,
}

/// Telemetry this soon after the first `land` cannot yet show the drone down because of it.
const GROUND_AFTER: Duration = Duration::from_millis(300);

/// Telemetry that has not come for this long (or the retry pause, if longer) is not coming:
/// the drone's packets are 0.1 s apart.
const TELEMETRY_GAP: Duration = Duration::from_millis(300);

/// How long after a take-off answered `error` the drone may still be seen rising.
const TAKEOFF_DOUBT: Duration = Duration::from_secs(2);

impl Client {
    /// The safety path (see the module docs): from now on refuse every take-off and move,
    /// abandon the command in flight, hover, and land. Only one landing runs at a time: a
    /// second call waits for the first and returns its result, and after a landing gave up
    /// every call reports [`TelloError::LandingFailed`] again. Run it on any error, on a signal
    /// and on low battery. Sends nothing when the drone is known to be on the ground.
    pub fn land_safely(&self) -> Result<(), TelloError> {
        let inner = &self.inner;
        let requested = *lock(&inner.landing_requested).get_or_insert_with(Instant::now);
        inner.grounded.store(true, Ordering::SeqCst);
        // Abandon the command in flight before queueing for the landing lock, so that a landing
        // already waiting for it is not held up either.
        inner.epoch.fetch_add(1, Ordering::SeqCst);
        inner.abort.store(true, Ordering::SeqCst);
        let mut landing = lock(&inner.landing);
        if let Some((attempts, after, last)) = &landing.failed {
            inner.abort.store(false, Ordering::SeqCst);
            return Err(TelloError::LandingFailed {
                attempts: *attempts,
                after: *after,
                last: last.clone(),
            });
        }
        let mut io = inner.lock_io();
        inner.abort.store(false, Ordering::SeqCst);
        if !inner.may_need_landing() {
            *lock(&inner.landing_requested) = None;
            return Ok(());
        }
        tracing::warn!("landing (safety path)");
        let deadline = requested + inner.cfg.landing_retry_for;
        let result = inner.land_until(&mut io, deadline);
        *lock(&inner.landing_requested) = None;
        match result {
            Ok(()) => {
                inner.set_belief(false);
                Ok(())
            }
            Err((attempts, last)) => {
                let after = requested.elapsed();
                landing.failed = Some((attempts, after, last.clone()));
                tracing::error!("landing failed after {attempts} attempts: {last}");
                Err(TelloError::LandingFailed {
                    attempts,
                    after,
                    last,
                })
            }
        }
    }
}

/// What the landing loop knows about the `land`s it sent.
struct Attempts {
    /// `land` datagrams that left.
    sent: u32,
    /// Replies taken as answers to them.
    answered: u32,
    /// When the newest `land` left, and the first.
    last: Option<Instant>,
    first: Option<Instant>,
    /// When the newest one was refused, or a send failed: the next waits a pause from then.
    setback: Option<Instant>,
    /// The newest telemetry handled, the packet motion is measured from, and the last motion.
    seen: Option<Instant>,
    reference: Option<State>,
    last_motion: Instant,
    /// An `ok` while fresh telemetry still showed the drone in the air.
    unconfirmed_ok: Option<Instant>,
    last_error: String,
}

impl Inner {
    /// Whether the safety path has anything to do: the drone may be airborne, or a take-off was
    /// just answered `error` and the telemetry (when attached) shows it rising within a
    /// moment, as a take-off that went ahead regardless would.
    fn may_need_landing(&self) -> bool {
        if self.airborne() {
            return true;
        }
        let refused = *lock(&self.takeoff_refused);
        let (Some(at), Some(telemetry)) = (refused, self.telemetry()) else {
            return false;
        };
        let until = at + TAKEOFF_DOUBT;
        while Instant::now() < until {
            if self.airborne() {
                return true;
            }
            // A packet that left well after the refusal and still shows the drone down.
            if telemetry.latest().is_some_and(|t| {
                t.arrived > at + Duration::from_secs(1) && t.state.airborne() == Some(false)
            }) {
                return false;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        self.airborne()
    }

    /// Stop, then land until a reply answers a `land`, fresh telemetry shows the drone down, or
    /// `deadline`. On failure: the `land` attempts made and the last error.
    fn land_until(&self, io: &mut Io, deadline: Instant) -> Result<(), (u32, String)> {
        let pause = self.cfg.land_retry_pause;
        // A drone that got `land` starts down at once: half the lost-move window is plenty, and
        // a landing that follows a lost move and a lost stop must still beat the auto-land.
        let still_window = self.cfg.lost_move_after / 2;
        let telemetry = self.telemetry();
        let now = Instant::now();
        let mut a = Attempts {
            sent: 0,
            answered: 0,
            last: None,
            first: None,
            setback: None,
            seen: None,
            reference: None,
            last_motion: now,
            unconfirmed_ok: None,
            last_error: "no reply to 'land'".into(),
        };
        // After a `land` (refused, or unanswered while the drone may be descending) nothing but
        // `land` goes out: no movement can be running, and a stop could cut a landing short.
        // The abandoned `land` counts as the first attempt, just sent.
        let mut stop_needed = io.last != Some(Command::Land);
        if !stop_needed
            && io
                .outstanding
                .iter()
                .any(|o| o.command == "land" && o.until > now)
        {
            a.last = Some(now);
            a.first = Some(now);
        }
        let mut buf = [0u8; 2048];
        loop {
            let now = Instant::now();
            if now >= deadline {
                self.remember_unanswered(io, &a);
                self.log_landing(LandingStep::Note {
                    text: format!("gave up after {} 'land' attempts: {}", a.sent, a.last_error),
                });
                return Err((a.sent, a.last_error));
            }
            if now >= self.next_land(&a, pause, still_window, now) {
                if stop_needed {
                    match self.safety_stop(io) {
                        Ok(()) => stop_needed = false,
                        // Tried again after a pause, before any `land`: once a `land` is out,
                        // nothing else may follow it (a stop could cut a landing short), and a
                        // moving drone refuses `land`.
                        Err(e) => {
                            tracing::warn!("safety stop: {e}; trying again");
                            self.log_landing(LandingStep::Note {
                                text: format!("sending 'stop' failed: {e}; trying again"),
                            });
                            a.last_error = e.to_string();
                            a.setback = Some(Instant::now());
                            continue;
                        }
                    }
                }
                match self.send_datagram("land") {
                    Ok(()) => {
                        let t = Instant::now();
                        a.sent += 1;
                        self.land_attempts.fetch_add(1, Ordering::Relaxed);
                        io.last = Some(Command::Land);
                        a.last = Some(t);
                        a.first.get_or_insert(t);
                        a.setback = None;
                        a.reference = None;
                        a.last_motion = t;
                        tracing::debug!("> land (safety, attempt {})", a.sent);
                        self.log_landing(LandingStep::Sent {
                            command: "land".into(),
                            attempt: a.sent,
                        });
                    }
                    Err(e) => {
                        tracing::warn!("land attempt: {e}");
                        self.log_landing(LandingStep::Note {
                            text: format!("sending 'land' failed: {e}; trying again"),
                        });
                        a.last_error = e.to_string();
                        a.setback = Some(Instant::now());
                    }
                }
            }
            if let Some(t) = telemetry.as_ref().and_then(|t| t.latest()) {
                if a.seen.is_none_or(|s| t.arrived > s) {
                    a.seen = Some(t.arrived);
                    // Down after a `land` left; right after the first, only once the drone
                    // has refused it (a drone on the ground does) or a moment has passed.
                    let down = t.state.airborne() == Some(false)
                        && a.first.is_some_and(|f| {
                            t.arrived > f && (a.setback.is_some() || now - f >= GROUND_AFTER)
                        });
                    if down {
                        tracing::info!("the telemetry shows the drone on the ground: landed");
                        self.log_landing(LandingStep::Ground {
                            height_cm: t.state.h,
                        });
                        self.remember_unanswered(io, &a);
                        return Ok(());
                    }
                    if a.last.is_some_and(|l| t.arrived > l) {
                        match &a.reference {
                            Some(r) if !moved(r, &t.state) => {}
                            _ => {
                                if a.reference.is_some() || moved(&State::default(), &t.state) {
                                    a.last_motion = t.arrived;
                                }
                                a.reference = Some(t.state.clone());
                            }
                        }
                    }
                }
                if a.unconfirmed_ok.is_some_and(|at| now - at > STATE_FRESH) {
                    a.unconfirmed_ok = None;
                    self.stale.fetch_add(1, Ordering::Relaxed);
                    tracing::warn!("an 'ok' to 'land' came while the telemetry shows the drone in the air: taken as a late reply to something else");
                }
            }
            let next = self.next_land(&a, pause, still_window, now).min(deadline);
            let slice = next
                .saturating_duration_since(now)
                .clamp(Duration::from_millis(1), Duration::from_millis(50));
            let _ = self.socket.set_read_timeout(Some(slice));
            match self.socket.recv(&mut buf) {
                Ok(n) => {
                    self.heard();
                    let reply = Reply::parse(&buf[..n]);
                    if let Some(o) = io.claim(&reply, Instant::now(), Some("land")) {
                        self.stale.fetch_add(1, Ordering::Relaxed);
                        self.log_landing(LandingStep::Note {
                            text: format!(
                                "'{reply}' came late for '{}', not for 'land'",
                                o.command
                            ),
                        });
                        tracing::info!(
                            "reply '{reply}' taken as the late answer to '{}', not to 'land'",
                            o.command
                        );
                        continue;
                    }
                    if a.last.is_none() || !reply.fits(&Command::Land) {
                        self.stale.fetch_add(1, Ordering::Relaxed);
                        tracing::info!("reply '{reply}' cannot answer 'land': dropped");
                        continue;
                    }
                    a.answered += 1;
                    self.log_landing(LandingStep::Replied {
                        command: "land".into(),
                        reply: reply.to_string(),
                        took: a.last.map(|l| l.elapsed()).unwrap_or_default(),
                    });
                    match reply {
                        Reply::Ok => {
                            let in_air = telemetry
                                .as_ref()
                                .and_then(|t| t.latest())
                                .filter(|t| t.arrived.elapsed() < STATE_FRESH)
                                .and_then(|t| t.state.airborne());
                            if in_air == Some(true) {
                                a.unconfirmed_ok.get_or_insert(Instant::now());
                                continue;
                            }
                            tracing::debug!("< ok (land)");
                            self.touch();
                            self.remember_unanswered(io, &a);
                            return Ok(());
                        }
                        // The Tello answers `error Motor stop` when its motors are off: on the
                        // ground. After a `land` that is the landing's end, whatever an earlier
                        // `ok` was taken for (its telemetry may have stalled before showing it).
                        Reply::Error(ref why)
                            if why.to_ascii_lowercase().contains("motor stop") =>
                        {
                            tracing::info!(
                                "'land' answered '{reply}': the motors are off, the drone is down"
                            );
                            self.log_landing(LandingStep::Note {
                                text: format!("'{reply}': the motors are off, the drone is down"),
                            });
                            self.touch();
                            self.remember_unanswered(io, &a);
                            return Ok(());
                        }
                        other => {
                            tracing::warn!("land attempt {}: refused: {other}", a.sent);
                            a.last_error = format!("the drone refused 'land': {other}");
                            a.setback = Some(Instant::now());
                        }
                    }
                }
                Err(e)
                    if matches!(
                        e.kind(),
                        std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
                    ) => {}
                // ICMP "port unreachable" from an earlier send, or the network gone for a
                // moment: neither ends the landing.
                Err(e) => {
                    if e.kind() != std::io::ErrorKind::ConnectionRefused {
                        a.last_error = format!("socket error while landing: {e}");
                    }
                    std::thread::sleep(slice);
                }
            }
        }
    }

    /// When the next `land` goes out: at once when none has; a pause after a refusal or a failed
    /// send; while telemetry keeps coming, when it has shown no motion for `still_window`;
    /// otherwise a pause after the newest `land`, or after the newest telemetry packet once it
    /// stops coming.
    fn next_land(
        &self,
        a: &Attempts,
        pause: Duration,
        still_window: Duration,
        now: Instant,
    ) -> Instant {
        if let Some(s) = a.setback {
            return s + pause;
        }
        let Some(last) = a.last else {
            return now;
        };
        if a.unconfirmed_ok.is_some() {
            // The telemetry decides within a second; another `land` would not help.
            return last.max(now) + pause;
        }
        let gap = pause.max(TELEMETRY_GAP);
        match a.seen.filter(|&t| t > last) {
            Some(t) if now.saturating_duration_since(t) < gap => a.last_motion + still_window,
            Some(t) => t + gap,
            None => last + pause,
        }
    }

    /// The `land`s whose replies have not come may still answer: remembered like any other
    /// unanswered command, so that their late replies are not taken for a later command's.
    fn remember_unanswered(&self, io: &mut Io, a: &Attempts) {
        let until = Instant::now() + self.cfg.late_reply_grace;
        for _ in a.answered..a.sent {
            io.outstanding.push(Outstanding::new(&Command::Land, until));
        }
    }

    /// The safety path's `stop`: makes a moving drone hover so that `land` is accepted. It also
    /// makes the drone answer the movement it cut short, before the stop's own answer; so the
    /// commands awaiting an `ok` (the remembered ones, oldest first, then the stop) are taken as
    /// answered in that order by the replies that come within `safety_stop_timeout`. Those
    /// still unanswered then may yet answer, on a link whose replies lag: they are remembered
    /// for `landing_late_reply`, so that their late `ok` is not taken for `land`'s.
    pub(super) fn safety_stop(&self, io: &mut Io) -> Result<(), TelloError> {
        self.drain(io);
        let stop = Command::Stop;
        let text = stop.to_string();
        self.send_datagram(&text)?;
        io.last = Some(Command::Stop);
        tracing::debug!("> {text} (safety)");
        let sent_at = Instant::now();
        self.log_landing(LandingStep::Sent {
            command: text.clone(),
            attempt: 1,
        });
        let now = Instant::now();
        io.forget_expired(now);
        io.outstanding
            .push(Outstanding::new(&stop, now + self.cfg.landing_late_reply));
        let deadline = now + self.cfg.safety_stop_timeout;
        let mut buf = [0u8; 2048];
        while io.outstanding.iter().any(|o| !o.value) {
            let now = Instant::now();
            if now >= deadline {
                break;
            }
            let _ = self
                .socket
                .set_read_timeout(Some((deadline - now).min(Duration::from_millis(50))));
            if let Ok(n) = self.socket.recv(&mut buf) {
                self.heard();
                let reply = Reply::parse(&buf[..n]);
                tracing::debug!("< {reply} (after the safety stop)");
                if let Some(o) = io.claim(&reply, Instant::now(), None) {
                    tracing::debug!("taken as the answer to '{}'", o.command);
                    self.log_landing(LandingStep::Replied {
                        command: o.command.clone(),
                        reply: reply.to_string(),
                        took: sent_at.elapsed(),
                    });
                }
            }
        }
        let until = now + self.cfg.landing_late_reply;
        for o in io.outstanding.iter_mut().filter(|o| !o.value) {
            o.until = o.until.max(until);
        }
        Ok(())
    }
}

//! The safety path: one landing at a time, never cut short, retried while the drone may fly.

use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

use super::exchange::Wait;
use super::{lock, Client, Inner, Io, TelloError, LINK_ALIVE};
use crate::tello::command::Command;
use crate::tello::reply::Reply;

/// Whether the safety path is running or has given up.
#[derive(Debug, Default)]
pub(super) struct Landing {
    /// Set when a safety landing gave up: every later one reports the same.
    pub(super) failed: Option<(u32, Duration, String)>,
}

impl Client {
    /// The safety path: from now on refuse every take-off and move, abandon the command in
    /// flight, hover, and land. `land` is retried (every `land_retry_pause`) while the drone may
    /// be airborne and the link lives, for up to `landing_retry_for`; with telemetry attached,
    /// a drone seen on the ground counts as landed. Only one landing runs at a time: a second
    /// call waits for the first and returns its result, and after a landing gave up every call
    /// reports [`TelloError::LandingFailed`] again. Run it on any error, on a signal and on low
    /// battery. Sends nothing when the drone is known to be on the ground.
    pub fn land_safely(&self) -> Result<(), TelloError> {
        let inner = &self.inner;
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
        if !self.is_airborne() {
            return Ok(());
        }
        tracing::warn!("landing (safety path)");
        let started = Instant::now();
        // After a `land` (refused, or unanswered while the drone may be descending) nothing but
        // `land` goes out: no movement can be running, and a stop could cut a landing short.
        if io.last != Some(Command::Land) {
            inner.safety_stop(&mut io)?;
        } else if io
            .outstanding
            .iter()
            .any(|o| o.command == "land" && o.until > Instant::now())
        {
            // The land we abandoned may still be flying: let it finish rather than send another
            // into it.
            let timeout = inner.cfg.timeout_for(&Command::Land, io.speed_cm_s);
            match inner.wait_reply(&mut io, &Command::Land, timeout, true) {
                Ok(Wait::Reply(Reply::Ok)) | Ok(Wait::Grounded) => {
                    inner.airborne.store(false, Ordering::SeqCst);
                    return Ok(());
                }
                other => tracing::info!(
                    "the abandoned land did not finish ({}); landing again",
                    match other {
                        Ok(Wait::Reply(r)) => r.to_string(),
                        Ok(Wait::Lost(_)) => "no motion".into(),
                        Ok(_) => "no reply".into(),
                        Err(e) => e.to_string(),
                    }
                ),
            }
        }
        let deadline = started + inner.cfg.landing_retry_for;
        let mut attempts = 0u32;
        loop {
            attempts += 1;
            inner.land_attempts.fetch_add(1, Ordering::Relaxed);
            let err = match inner.transact(&mut io, &Command::Land, true) {
                Ok(_) => return Ok(()),
                Err(e) => e,
            };
            tracing::warn!("land attempt {attempt}: {err}", attempt = attempts);
            let seen = inner.telemetry_airborne(LINK_ALIVE);
            if seen == Some(false) {
                tracing::info!("the telemetry shows the drone on the ground: landed");
                inner.airborne.store(false, Ordering::SeqCst);
                return Ok(());
            }
            // The link lives while the drone answers or its telemetry keeps coming.
            let heard = lock(&inner.last_heard).is_some_and(|t| t.elapsed() < LINK_ALIVE);
            let alive = heard || seen.is_some();
            let now = Instant::now();
            if !alive || now + inner.cfg.land_retry_pause >= deadline {
                let after = now - started;
                let last = if alive {
                    err.to_string()
                } else {
                    format!("{err}; no reply and no telemetry: the link is lost")
                };
                landing.failed = Some((attempts, after, last.clone()));
                tracing::error!("landing failed after {attempts} attempts: {last}");
                return Err(TelloError::LandingFailed {
                    attempts,
                    after,
                    last,
                });
            }
            std::thread::sleep(inner.cfg.land_retry_pause);
        }
    }
}

impl Inner {
    /// The safety path's `stop`: makes a moving drone hover so that `land` is accepted. Its
    /// answer is not needed, but it makes the drone answer the movement it cut short (if the
    /// firmware does), so the replies that come within `safety_stop_timeout` (up to one for the
    /// stop and one per remembered command) are all taken as those answers. After that no
    /// remembered reply is expected: `land` then gets its own.
    fn safety_stop(&self, io: &mut Io) -> Result<(), TelloError> {
        self.drain(io);
        let text = Command::Stop.to_string();
        self.send_datagram(&text)?;
        io.last = Some(Command::Stop);
        tracing::debug!("> {text} (safety)");
        let now = Instant::now();
        io.forget_expired(now);
        let mut expected = 1 + io.outstanding.iter().filter(|o| !o.value).count();
        let deadline = now + self.cfg.safety_stop_timeout;
        let mut buf = [0u8; 2048];
        while expected > 0 {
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
                if !matches!(reply, Reply::Value(_)) {
                    expected -= 1;
                }
            }
        }
        // What has not answered yet may still: keep it for the grace period after the stop.
        let until = now + self.cfg.late_reply_grace;
        for o in io.outstanding.iter_mut().filter(|o| o.motion) {
            o.until = o.until.max(until);
        }
        Ok(())
    }
}

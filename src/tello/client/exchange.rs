//! One command and its reply: replies carry no request id, so every command whose reply may
//! still arrive is remembered, and a reply is matched with the oldest command it could answer.

use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

use super::{is_flight_motion, lock, Inner, TelloError};
use crate::tello::command::{Command, CommandClass};
use crate::tello::reply::Reply;
use crate::tello::state::{State, Telemetry};

/// A command whose reply may still arrive.
#[derive(Debug, Clone)]
pub(super) struct Outstanding {
    pub(super) command: String,
    /// A read: answered by a value; otherwise by `ok`.
    pub(super) value: bool,
    /// A movement (a `stop` makes the drone answer it).
    pub(super) motion: bool,
    /// A move or turn: two of them are never the same command, even with the same text.
    pub(super) motion_only: bool,
    /// After this, its reply is not expected any more.
    pub(super) until: Instant,
}

impl Outstanding {
    pub(super) fn new(cmd: &Command, until: Instant) -> Self {
        Outstanding {
            command: cmd.to_string(),
            value: cmd.class() == CommandClass::Read,
            motion: cmd.class() == CommandClass::Motion,
            motion_only: is_flight_motion(cmd) || *cmd == Command::Takeoff,
            until,
        }
    }

    /// Whether `reply` could be this command's answer.
    pub(super) fn could_answer(&self, reply: &Reply) -> bool {
        match reply {
            Reply::Ok => !self.value,
            Reply::Value(_) => self.value,
            Reply::Error(_) | Reply::UnknownCommand(_) => true,
        }
    }

    /// Whether a reply to `cmd` could be mistaken for this command's.
    pub(super) fn confusable_with(&self, cmd: &Command) -> bool {
        self.value == (cmd.class() == CommandClass::Read)
    }
}

pub(super) struct Io {
    /// Current `speed` setting, for movement timeouts.
    pub(super) speed_cm_s: u32,
    /// Sent commands whose replies may still come, oldest first.
    pub(super) outstanding: Vec<Outstanding>,
    /// The last command sent.
    pub(super) last: Option<Command>,
    /// A reply that arrived while the command in flight was being abandoned for an emergency:
    /// it may be the emergency's own answer.
    pub(super) stash: Option<Reply>,
}

impl Io {
    pub(super) fn forget_expired(&mut self, now: Instant) {
        self.outstanding.retain(|o| o.until > now);
    }

    /// Takes `reply` as the late answer of the oldest remembered command it fits, if any.
    /// Earlier attempts of `current` (a retried read, setting or `land`) are not rivals: their
    /// answer means the same, so they are forgotten and the reply is left for `current`.
    pub(super) fn claim(
        &mut self,
        reply: &Reply,
        now: Instant,
        current: Option<&str>,
    ) -> Option<Outstanding> {
        self.forget_expired(now);
        if let Some(cur) = current {
            self.outstanding
                .retain(|o| o.command != cur || o.motion_only);
        }
        let i = self
            .outstanding
            .iter()
            .position(|o| o.could_answer(reply))?;
        Some(self.outstanding.remove(i))
    }
}

/// How a wait for a reply ended.
pub(super) enum Wait {
    Reply(Reply),
    Timeout,
    /// A move or take-off with no motion in the telemetry for this long.
    Lost(Duration),
    /// `land` without its reply, but the telemetry shows the drone on the ground.
    Grounded,
}

/// Commands whose progress shows in the telemetry (so a lost one can be noticed): a `land`
/// that the drone never received leaves it hovering, and waiting out the land timeout (20 s)
/// would leave the landing to the drone's own auto-land at 15 s.
pub(super) fn shows_motion(cmd: &Command) -> bool {
    cmd.is_movement() || matches!(cmd, Command::Takeoff | Command::Land)
}

/// Whether two state packets differ by motion ([`State::moved_since`]).
pub(super) fn moved(a: &State, b: &State) -> bool {
    b.moved_since(a)
}

impl Inner {
    /// Sends `cmd` and waits for its reply, with retries for reads and settings. `safety`
    /// marks the landing path, which ignores the abort flag and does not wait for remembered
    /// replies to expire (it tells them apart instead).
    pub(super) fn transact(
        &self,
        io: &mut Io,
        cmd: &Command,
        safety: bool,
    ) -> Result<Reply, TelloError> {
        let text = cmd.to_string();
        io.stash = None;
        if safety {
            self.drain(io);
        } else {
            self.settle(io, cmd)?;
        }
        let attempts = if cmd.may_retry() {
            1 + self.cfg.retries
        } else {
            1
        };
        let timeout = self.cfg.timeout_for(cmd, io.speed_cm_s);
        if matches!(cmd, Command::Takeoff) {
            // From here on the drone may be flying, whatever the reply.
            self.set_belief(true);
        }
        let mut sent = 0u32;
        let outcome = loop {
            if !safety && self.abort.load(Ordering::SeqCst) {
                break Err(TelloError::Aborted {
                    command: text.clone(),
                });
            }
            self.send_datagram(&text)?;
            io.last = Some(cmd.clone());
            sent += 1;
            if *cmd == Command::Stop {
                // A stop ends the movement in flight, which answers now if at all.
                let until = Instant::now() + self.cfg.late_reply_grace;
                for o in io.outstanding.iter_mut().filter(|o| o.motion) {
                    o.until = o.until.max(until);
                }
            }
            tracing::debug!("> {text} (attempt {sent}, timeout {timeout:?})");
            if !cmd.expects_reply() {
                return Ok(Reply::Ok);
            }
            match self.wait_reply(io, cmd, timeout, safety) {
                Ok(Wait::Reply(reply)) => {
                    self.touch();
                    tracing::debug!("< {reply}");
                    break Ok(reply);
                }
                Ok(Wait::Grounded) => {
                    self.set_belief(false);
                    break Ok(Reply::Ok);
                }
                Ok(Wait::Lost(after)) => {
                    self.lost_moves.fetch_add(1, Ordering::Relaxed);
                    break Err(TelloError::Lost {
                        command: text.clone(),
                        after,
                    });
                }
                Ok(Wait::Timeout) if sent < attempts => {
                    tracing::info!("no reply to '{text}' within {timeout:?}; re-sending (a read or setting is safe to repeat)");
                }
                Ok(Wait::Timeout) => {
                    break Err(TelloError::Timeout {
                        command: text.clone(),
                        drone: self.cfg.drone,
                        after: timeout,
                        attempts,
                        movement: cmd.class() == CommandClass::Motion,
                    })
                }
                Err(e) => break Err(e),
            }
        };
        // Every attempt whose reply did not arrive may still answer: remember them.
        let answered = u32::from(outcome.is_ok());
        let until = Instant::now() + self.cfg.late_reply_grace;
        for _ in answered..sent {
            io.outstanding.push(Outstanding::new(cmd, until));
        }
        self.after_reply(io, cmd, outcome?)
    }

    pub(super) fn after_reply(
        &self,
        io: &mut Io,
        cmd: &Command,
        reply: Reply,
    ) -> Result<Reply, TelloError> {
        match reply {
            Reply::Ok | Reply::Value(_) => {
                match cmd {
                    Command::Land | Command::Emergency => self.set_belief(false),
                    Command::Speed(s) => io.speed_cm_s = *s,
                    _ => {}
                }
                Ok(reply)
            }
            Reply::Error(_) | Reply::UnknownCommand(_) => {
                if matches!(cmd, Command::Takeoff) {
                    // A refused takeoff usually leaves the drone on the ground, but an `error`
                    // can also be a late answer to something else while the drone rises: the
                    // safety path checks the telemetry before it trusts the belief.
                    self.set_belief(false);
                    *lock(&self.takeoff_refused) = Some(Instant::now());
                }
                Err(TelloError::Refused {
                    command: cmd.to_string(),
                    reply,
                })
            }
        }
    }

    /// Throws away (and attributes) whatever replies are already queued.
    pub(super) fn drain(&self, io: &mut Io) {
        let mut buf = [0u8; 2048];
        if self.socket.set_nonblocking(true).is_ok() {
            while let Ok(n) = self.socket.recv(&mut buf) {
                self.heard();
                self.note_stray(io, Reply::parse(&buf[..n]));
            }
            let _ = self.socket.set_nonblocking(false);
        }
    }

    pub(super) fn heard(&self) {
        *lock(&self.last_heard) = Some(Instant::now());
    }
    /// Before `cmd` is sent: drains what is queued, then waits until no remembered command is
    /// left whose late reply could be taken for the answer to `cmd`.
    pub(super) fn settle(&self, io: &mut Io, cmd: &Command) -> Result<(), TelloError> {
        self.drain(io);
        let mut buf = [0u8; 2048];
        loop {
            let now = Instant::now();
            io.forget_expired(now);
            let Some(until) = io
                .outstanding
                .iter()
                .filter(|o| o.confusable_with(cmd))
                .map(|o| o.until)
                .max()
            else {
                return Ok(());
            };
            if self.abort.load(Ordering::SeqCst) {
                return Err(TelloError::Aborted {
                    command: cmd.to_string(),
                });
            }
            let slice = (until - now).min(Duration::from_millis(50));
            let _ = self
                .socket
                .set_read_timeout(Some(slice.max(Duration::from_millis(1))));
            if let Ok(n) = self.socket.recv(&mut buf) {
                self.heard();
                self.note_stray(io, Reply::parse(&buf[..n]));
            }
        }
    }

    pub(super) fn note_stray(&self, io: &mut Io, reply: Reply) {
        self.stale.fetch_add(1, Ordering::Relaxed);
        match io.claim(&reply, Instant::now(), None) {
            Some(o) => tracing::info!("late reply '{reply}' to '{}' dropped", o.command),
            None => tracing::info!("stray reply '{reply}' dropped (it answers no command)"),
        }
    }

    /// Waits up to `timeout` for a reply that fits `cmd`. A reply that a remembered command
    /// could have caused is taken as that command's late answer. With telemetry, a move that
    /// shows no motion for `lost_move_after` ends the wait as lost, and a `land` whose drone
    /// is seen on the ground as done.
    pub(super) fn wait_reply(
        &self,
        io: &mut Io,
        cmd: &Command,
        timeout: Duration,
        safety: bool,
    ) -> Result<Wait, TelloError> {
        let sent = Instant::now();
        let deadline = sent + timeout;
        let text = cmd.to_string();
        let mut buf = [0u8; 2048];
        let telemetry = self.telemetry();
        let watch_motion = shows_motion(cmd) && !self.cfg.lost_move_after.is_zero();
        // The last packet that showed motion (or the first after the send), and when.
        let mut reference: Option<State> = None;
        let mut last_motion = sent;
        let mut last_seen: Option<Instant> = None;
        // An `ok` to `land` while the telemetry still shows the drone in the air: the drone
        // answers `land` only once it is down, so this may be a late answer to something else.
        // It counts once the telemetry agrees, within a second.
        let mut unconfirmed_ok: Option<Instant> = None;
        let abortable = !safety && !matches!(cmd, Command::Emergency);
        loop {
            let now = Instant::now();
            if now >= deadline {
                return Ok(Wait::Timeout);
            }
            if abortable && self.abort.load(Ordering::SeqCst) {
                return Err(TelloError::Aborted {
                    command: cmd.to_string(),
                });
            }
            if let Some(t) = telemetry.as_ref().and_then(Telemetry::latest) {
                let new = t.arrived > sent && last_seen.is_none_or(|s| t.arrived > s);
                if new {
                    last_seen = Some(t.arrived);
                    if watch_motion {
                        match &reference {
                            Some(r) if !moved(r, &t.state) => {}
                            _ => {
                                if reference.is_some() || moved(&State::default(), &t.state) {
                                    last_motion = t.arrived;
                                }
                                reference = Some(t.state.clone());
                            }
                        }
                    }
                    if *cmd == Command::Land
                        && t.state.airborne() == Some(false)
                        && now - sent >= Duration::from_millis(300)
                    {
                        return Ok(Wait::Grounded);
                    }
                }
                let fresh = t.arrived.elapsed() < Duration::from_secs(1);
                if unconfirmed_ok.is_some_and(|at| now - at > Duration::from_secs(1)) {
                    unconfirmed_ok = None;
                    self.stale.fetch_add(1, Ordering::Relaxed);
                    tracing::warn!("an 'ok' to 'land' came while the telemetry shows the drone in the air: taken as a late reply to something else");
                }
                let still = now.saturating_duration_since(last_motion);
                // A drone that got `land` starts down at once: half the window is plenty, and a
                // landing that follows a lost move and a lost stop must still beat the auto-land.
                let window = if *cmd == Command::Land {
                    self.cfg.lost_move_after / 2
                } else {
                    self.cfg.lost_move_after
                };
                if watch_motion && fresh && last_seen.is_some() && still >= window {
                    return Ok(Wait::Lost(still));
                }
            }
            // Short slices so that an abort (a signal, low battery) and the telemetry are seen
            // quickly.
            let slice = (deadline - now).min(Duration::from_millis(50));
            let _ = self.socket.set_read_timeout(Some(slice));
            match self.socket.recv(&mut buf) {
                Ok(n) => {
                    self.heard();
                    let reply = Reply::parse(&buf[..n]);
                    if abortable && self.abort.load(Ordering::SeqCst) {
                        // Whoever is aborting us sent something; this may be its answer.
                        io.stash = Some(reply);
                        return Err(TelloError::Aborted {
                            command: cmd.to_string(),
                        });
                    }
                    if let Some(o) = io.claim(&reply, Instant::now(), Some(&text)) {
                        self.stale.fetch_add(1, Ordering::Relaxed);
                        tracing::info!(
                            "reply '{reply}' taken as the late answer to '{}', not to '{cmd}'",
                            o.command
                        );
                        continue;
                    }
                    if reply.fits(cmd) {
                        let in_air = telemetry
                            .as_ref()
                            .and_then(Telemetry::latest)
                            .filter(|t| t.arrived.elapsed() < Duration::from_secs(1))
                            .and_then(|t| t.state.airborne());
                        if *cmd == Command::Land && reply == Reply::Ok && in_air == Some(true) {
                            unconfirmed_ok.get_or_insert(Instant::now());
                            continue;
                        }
                        return Ok(Wait::Reply(reply));
                    }
                    self.stale.fetch_add(1, Ordering::Relaxed);
                    tracing::info!(
                        "reply '{reply}' cannot answer '{cmd}': dropped as a late reply"
                    );
                }
                Err(e)
                    if matches!(
                        e.kind(),
                        std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
                    ) => {}
                // ICMP "port unreachable" from a previous send shows up here on a connected
                // socket.
                Err(e) if e.kind() == std::io::ErrorKind::ConnectionRefused => {
                    std::thread::sleep(slice);
                }
                Err(source) => {
                    return Err(TelloError::Io {
                        command: cmd.to_string(),
                        source,
                    })
                }
            }
        }
    }
}

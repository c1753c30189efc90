//! The sequence runner: the steps one fired pattern flies, on a thread of their own, so that
//! frames keep being read (and the newest-frame slot stays fresh) while a movement takes seconds.
//!
//! What the runner guarantees, and what any new kind of step must keep:
//! - **One command in flight.** A step reaches the drone only through [`StepContext::send`],
//!   which goes through [`Client::send`]: the client holds its lock for the whole exchange, and
//!   the flight loop never starts a second sequence while one runs ([`Runner::start`] refuses).
//! - **Every exit lands.** The runner never lands by itself and never hides an error: a failed
//!   step, a panic inside a step (caught here) or a thread that vanished all end the sequence
//!   with [`Progress::Done`] carrying an error, and the flight loop lands on it. Once the flight
//!   loop lands, [`Runner::stop`] is set and the client refuses every take-off and move, so a
//!   step that comes late cannot fly the drone again.
//! - **No re-arm during its own sequence.** The flight loop tells the voter that the sequence
//!   is over only when `Done` arrives.
//!
//! A new kind of step is a new [`Step`] variant and an arm in `run_step`. Whatever it
//! measures, it moves the drone only with [`StepContext::send`] and checks
//! [`StepContext::stopped`] between its moves. [`Step::Guided`] (`approach CM`, `align`,
//! `center`: measure, move, measure again on the marker's pose, see [`super::approach`]) is
//! one: the frames' poses reach it through the runner's [`PoseFeed`], and when it cannot reach
//! its target it ends the sequence early with the drone hovering ([`Flow::Hover`]), which is
//! not an error: the flight goes on.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use super::action::Action;
use super::approach::{fly_to, ApproachConfig, Body, Measured, PoseFeed, Target};
use super::guard::{guarded, MoveGuard};
use crate::tello::{Client, Command, Reply};

/// One step of a bound sequence.
#[derive(Debug, Clone, PartialEq)]
pub enum Step {
    /// One SDK command, sent once (a movement is never re-sent).
    Send(Command),
    /// Fly to a target on the fired marker's pose (measure, move, measure again).
    Guided(Target),
}

impl From<Command> for Step {
    fn from(c: Command) -> Self {
        Step::Send(c)
    }
}

impl From<Action> for Step {
    fn from(a: Action) -> Self {
        match Target::of(&a) {
            Some(t) => Step::Guided(t),
            None => match a {
                Action::Send(c) => Step::Send(c),
                _ => unreachable!("every action but Send has a target"),
            },
        }
    }
}

impl std::fmt::Display for Step {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Step::Send(c) => write!(f, "{c}"),
            Step::Guided(t) => write!(f, "{t}"),
        }
    }
}

/// What the sequence does after a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flow {
    /// On to the next step.
    Next,
    /// End the sequence here with the drone hovering (a guided step could not reach its
    /// target); not an error.
    Hover,
}

/// What the runner reports, in order, to the flight loop.
#[derive(Debug)]
pub enum Progress {
    /// A command left for the drone.
    Sent {
        /// Its text.
        command: String,
        /// When.
        at: Instant,
    },
    /// The drone answered, or the wait ended.
    Replied {
        /// The command.
        command: String,
        /// The reply, or the error's text.
        reply: Result<Reply, String>,
        /// From send to reply.
        took: Duration,
    },
    /// What a guided step measured and decided.
    Note {
        /// The note.
        text: String,
    },
    /// The sequence is over: `result` is the first error, if any; `landed` when its `land`
    /// succeeded.
    Done {
        /// Whose sequence (mission index).
        pattern: usize,
        /// The first error, if any.
        result: Result<(), String>,
        /// Whether its `land` succeeded.
        landed: bool,
    },
}

/// What a step may use. Steps talk to the drone only through [`StepContext::send`].
pub struct StepContext<'a> {
    client: &'a Client,
    tx: &'a mpsc::Sender<Progress>,
    stop: &'a AtomicBool,
    landed: bool,
    /// The pattern whose sequence this is (guided steps measure its marker).
    pattern: usize,
    /// The frames' poses, when the flight provides them.
    feed: Option<&'a PoseFeed>,
    approach: &'a ApproachConfig,
    /// When the last command's reply came (frames before it settles are not measured).
    last_reply: Option<Instant>,
    /// Asked before every take-off and move ([`MoveGuard`]).
    guard: Option<&'a dyn MoveGuard>,
}

impl StepContext<'_> {
    /// Sends one command (reported as `Sent` and `Replied`). Refused once the runner is
    /// stopped.
    pub fn send(&mut self, cmd: &Command) -> Result<Reply, String> {
        if self.stopped() {
            return Err(format!("'{cmd}' not sent: the flight is landing"));
        }
        let text = cmd.to_string();
        let guard = self.guard.filter(|_| guarded(cmd) || *cmd == Command::Land);
        if let Some(g) = guard.filter(|_| guarded(cmd)) {
            if let Err(why) = g.before(cmd) {
                let text = format!("'{cmd}' refused by the move guard: {why}");
                tracing::warn!("{text}");
                let _ = self.tx.send(Progress::Note { text: text.clone() });
                return Err(text);
            }
        }
        let at = Instant::now();
        let _ = self.tx.send(Progress::Sent {
            command: text.clone(),
            at,
        });
        let result = self.client.send(cmd).map_err(|e| e.to_string());
        if let Some(g) = guard {
            g.after(cmd, result.is_ok());
        }
        self.last_reply = Some(Instant::now());
        let _ = self.tx.send(Progress::Replied {
            command: text,
            reply: result.clone(),
            took: at.elapsed(),
        });
        if result.is_ok() && *cmd == Command::Land {
            self.landed = true;
        }
        result
    }

    /// Whether the flight loop has stopped the sequence (it is landing).
    pub fn stopped(&self) -> bool {
        self.stop.load(Ordering::SeqCst)
    }
}

/// A guided step's view of the drone: commands through [`StepContext::send`], poses of the
/// fired marker from the feed.
impl Body for StepContext<'_> {
    fn send(&mut self, cmd: &Command) -> Result<(), String> {
        StepContext::send(self, cmd).map(|_| ())
    }

    fn measure(&mut self, frames: usize, lost_after: Duration) -> Result<Measured, String> {
        let Some(feed) = self.feed else {
            return Err("no poses: this flight does not measure markers".into());
        };
        let now = Instant::now();
        let since = self
            .last_reply
            .map(|t| (t + self.approach.settle).max(now))
            .unwrap_or(now);
        // Frames before `since` are not counted as lost time either.
        while Instant::now() < since {
            if self.stopped() {
                return Err("the flight is landing".into());
            }
            std::thread::sleep((since - Instant::now()).min(Duration::from_millis(20)));
        }
        let stop = self.stop;
        feed.collect(self.pattern, since, frames, lost_after, &|| {
            stop.load(Ordering::SeqCst)
        })
    }

    fn note(&mut self, text: String) {
        tracing::info!("{text}");
        let _ = self.tx.send(Progress::Note { text });
    }
}

/// Runs one step.
fn run_step(ctx: &mut StepContext<'_>, step: &Step) -> Result<Flow, String> {
    match step {
        Step::Send(cmd) => ctx.send(cmd).map(|_| Flow::Next),
        Step::Guided(target) => {
            let cfg = ctx.approach;
            let end = fly_to(ctx, *target, cfg)?;
            Ok(if end.reached() {
                Flow::Next
            } else {
                Flow::Hover
            })
        }
    }
}

/// Runs at most one sequence at a time on its own thread.
pub struct Runner {
    tx: mpsc::Sender<Progress>,
    rx: mpsc::Receiver<Progress>,
    stop: Arc<AtomicBool>,
    running: Option<(usize, JoinHandle<()>)>,
    feed: Option<PoseFeed>,
    approach: ApproachConfig,
    guard: Option<Arc<dyn MoveGuard>>,
}

impl Default for Runner {
    fn default() -> Self {
        Self::new()
    }
}

impl Runner {
    /// A runner with nothing running and no pose feed (no pose-guided actions).
    pub fn new() -> Self {
        let (tx, rx) = mpsc::channel();
        Runner {
            tx,
            rx,
            stop: Arc::new(AtomicBool::new(false)),
            running: None,
            feed: None,
            approach: ApproachConfig::default(),
            guard: None,
        }
    }

    /// The same runner, asking `guard` before every take-off and move of its sequences.
    pub fn with_guard(self, guard: Option<Arc<dyn MoveGuard>>) -> Self {
        Runner { guard, ..self }
    }

    /// A runner whose guided steps measure on `feed`'s poses with `approach`'s settings.
    pub fn with_feed(feed: PoseFeed, approach: ApproachConfig) -> Self {
        Runner {
            feed: Some(feed),
            approach,
            ..Runner::new()
        }
    }

    /// The pattern whose sequence is running, if any.
    pub fn running(&self) -> Option<usize> {
        self.running.as_ref().map(|r| r.0)
    }

    /// Whether a sequence is running (no other may start).
    pub fn busy(&self) -> bool {
        self.running.is_some()
    }

    /// Starts `steps` for `pattern`. Refused while another sequence runs or after
    /// [`Runner::stop`]. `panic_before` makes the thread panic before that step (tests and
    /// `bench chaos` prove the landing path with it).
    pub fn start(
        &mut self,
        client: &Client,
        pattern: usize,
        steps: Vec<Step>,
        panic_before: Option<usize>,
    ) -> Result<(), String> {
        if let Some((p, _)) = &self.running {
            return Err(format!("pattern {p}'s sequence is still running"));
        }
        if self.stop.load(Ordering::SeqCst) {
            return Err("the flight is landing".into());
        }
        let (client, tx, stop) = (client.clone(), self.tx.clone(), self.stop.clone());
        let (feed, approach) = (self.feed.clone(), self.approach.clone());
        let guard = self.guard.clone();
        let handle = std::thread::Builder::new()
            .name("pilot-sequence".into())
            .spawn(move || {
                let mut ctx = StepContext {
                    client: &client,
                    tx: &tx,
                    stop: &stop,
                    landed: false,
                    pattern,
                    feed: feed.as_ref(),
                    approach: &approach,
                    last_reply: None,
                    guard: guard.as_deref(),
                };
                let run = catch_unwind(AssertUnwindSafe(|| {
                    for (i, step) in steps.iter().enumerate() {
                        if panic_before == Some(i) {
                            panic!("injected panic before step {i} ('{step}')");
                        }
                        if run_step(&mut ctx, step)? == Flow::Hover {
                            break;
                        }
                    }
                    Ok(())
                }));
                let result = match run {
                    Ok(r) => r,
                    Err(p) => Err(format!(
                        "panic in the command thread: {}",
                        panic_message(p.as_ref())
                    )),
                };
                let landed = ctx.landed;
                let _ = tx.send(Progress::Done {
                    pattern,
                    result,
                    landed,
                });
            })
            .map_err(|e| format!("cannot start the command thread: {e}"))?;
        self.running = Some((pattern, handle));
        Ok(())
    }

    /// The next report, if one is waiting. A thread that ended without reporting `Done` is
    /// reported as a failed sequence.
    pub fn poll(&mut self) -> Option<Progress> {
        match self.rx.try_recv() {
            Ok(p) => {
                if matches!(p, Progress::Done { .. }) {
                    if let Some((_, h)) = self.running.take() {
                        let _ = h.join();
                    }
                }
                Some(p)
            }
            Err(_) => {
                let finished = self.running.as_ref().is_some_and(|r| r.1.is_finished());
                if !finished {
                    return None;
                }
                // It may have sent `Done` just before finishing.
                if let Ok(p) = self.rx.try_recv() {
                    if matches!(p, Progress::Done { .. }) {
                        self.running = None;
                    }
                    return Some(p);
                }
                let (pattern, _) = self.running.take()?;
                Some(Progress::Done {
                    pattern,
                    result: Err("the command thread ended without a report".into()),
                    landed: false,
                })
            }
        }
    }

    /// No further step starts (the flight is landing); the step in flight finishes or is
    /// abandoned by the landing.
    pub fn stop(&self) {
        self.stop.store(true, Ordering::SeqCst);
    }

    /// Waits up to `wait` for the running sequence to end; whether it did.
    pub fn join(&mut self, wait: Duration) -> bool {
        let deadline = Instant::now() + wait;
        while let Some((_, h)) = &self.running {
            if h.is_finished() {
                if let Some((_, h)) = self.running.take() {
                    let _ = h.join();
                }
                break;
            }
            if Instant::now() >= deadline {
                return false;
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        true
    }
}

/// The text of a panic's payload.
pub fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "(no message)".into()
    }
}

//! The flight model: the simulated clock, movements that take time, the pose they advance, the
//! battery they drain, and the drone's own decisions (auto-land, emergency).
//!
//! Two poses are kept. The true pose is where the drone really is: moves are flown with the
//! scenario's drift ([`super::drift`]) and hovering wanders, and the camera renders from it.
//! The nominal pose is where dead reckoning of the commands puts it: every command flown
//! exactly from the nominal pose before it. Their difference is what drift has added up to.

use std::net::SocketAddr;
use std::time::{Duration, Instant};

use super::drift::MoveError;
use super::pose::{path_for, Path, Pose, MAX_HEIGHT_M, MIN_HEIGHT_M};
use super::record::EventKind;
use super::World;
use crate::tello::command::{parse_unchecked, Command};

#[derive(Clone, Copy)]
pub(super) struct Clock {
    pub(super) start: Instant,
    pub(super) scale: f64,
}

impl Clock {
    pub(super) fn now(&self) -> f64 {
        self.start.elapsed().as_secs_f64() * self.scale
    }
    pub(super) fn real(&self, sim: Duration) -> Duration {
        sim.div_f64(self.scale)
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum MotionKind {
    Takeoff,
    Land,
    Move,
}

pub(super) struct Motion {
    kind: MotionKind,
    pub(super) text: String,
    /// As flown (with drift), from the true pose.
    path: Path,
    /// As commanded, from the nominal pose.
    nominal: Path,
    start: f64,
    duration: f64,
    reply_to: Option<SocketAddr>,
}

impl Motion {
    /// Who waits for this movement's reply (none for the drone's own landings).
    pub(super) fn answer_to(&self) -> Option<SocketAddr> {
        self.reply_to
    }

    fn progress(&self, now: f64) -> f64 {
        if self.duration > 0.0 {
            (now - self.start) / self.duration
        } else {
            1.0
        }
    }

    pub(super) fn pose_at(&self, now: f64) -> Pose {
        self.path.at(self.progress(now))
    }

    /// Where dead reckoning puts the drone at `now`: the commanded path at the same progress.
    pub(super) fn nominal_at(&self, now: f64) -> Pose {
        self.nominal.at(self.progress(now))
    }
}

impl World {
    /// The true pose at `now` (what the camera sees from).
    pub(super) fn pose_at(&self, now: f64) -> Pose {
        match &self.motion {
            Some(m) => m.pose_at(now),
            None => self.pose,
        }
    }

    /// The nominal pose at `now`: dead reckoning of the commands flown so far.
    pub(super) fn nominal_at(&self, now: f64) -> Pose {
        match &self.motion {
            Some(m) => m.nominal_at(now),
            None => self.nominal,
        }
    }

    /// Moves the clock on: finishes movements, drains the battery, auto-lands.
    pub(super) fn advance(&mut self, now: f64) {
        let dt = (now - self.last_tick).max(0.0);
        self.last_tick = now;
        let d = &self.scenario.drone;
        if self.motors_on {
            self.battery -= d.drain_flying_per_min / 60.0 * dt;
            self.motor_time += dt;
        } else if self.sdk {
            self.battery -= d.drain_idle_per_min / 60.0 * dt;
        }
        self.battery = self.battery.max(0.0);

        if let Some(m) = &self.motion {
            if now >= m.start + m.duration {
                self.finish_motion(true);
                self.last_activity = now;
            }
        } else if self.flying && self.rc != [0; 4] {
            // Sticks at 100 = 1 m/s and 100°/s, flown alike by both poses.
            let [a, b, c, yaw] = self.rc.map(|v| v as f64 / 100.0);
            let stick = |pose: Pose| {
                let mut p = pose.moved(b * dt, a * dt, c * dt);
                p.z = p.z.clamp(MIN_HEIGHT_M, MAX_HEIGHT_M);
                p.turned(yaw * 100.0 * dt).wrapped()
            };
            self.pose = stick(self.pose);
            self.nominal = stick(self.nominal);
        } else if self.flying {
            // Position hold wanders; dead reckoning does not see it.
            let (x0, y0) = self.drift.hover_offset(now - dt);
            let (x1, y1) = self.drift.hover_offset(now);
            self.pose.x += x1 - x0;
            self.pose.y += y1 - y0;
        }

        let landing = self
            .motion
            .as_ref()
            .is_some_and(|m| m.kind == MotionKind::Land);
        if self.flying && !landing {
            if self.battery <= 0.0 {
                self.log(EventKind::AutoLand {
                    reason: "battery empty".into(),
                });
                self.start_land(now, None, "land (battery empty)".into());
            } else if self.motion.is_none() && now - self.last_activity >= self.auto_land_after {
                self.log(EventKind::AutoLand {
                    reason: format!(
                        "no command for {:.0} s while airborne",
                        self.auto_land_after
                    ),
                });
                self.start_land(now, None, "land (auto)".into());
            }
        }
    }

    pub(super) fn finish_motion(&mut self, completed: bool) {
        let Some(m) = self.motion.take() else { return };
        let now = self.clock.now();
        let (pose, nominal) = if completed {
            (m.path.end(), m.nominal.end())
        } else {
            (m.pose_at(now), m.nominal_at(now))
        };
        let (pose, nominal) = (pose.wrapped(), nominal.wrapped());
        self.pose = pose;
        self.nominal = nominal;
        self.log(EventKind::MotionDone {
            command: m.text.clone(),
            pose,
            nominal,
            completed,
        });
        if completed {
            if let Ok(c) = parse_unchecked(&m.text) {
                self.completed.push(c);
            }
        }
        match m.kind {
            MotionKind::Takeoff => {
                self.flying = true;
                self.log(EventKind::TookOff { pose });
            }
            MotionKind::Land if completed => {
                self.flying = false;
                self.motors_on = false;
                self.log(EventKind::Landed { pose });
            }
            _ => {}
        }
        if completed {
            if let Some(to) = m.reply_to {
                self.reply(to, "ok");
            }
        }
    }

    /// Starts a movement along `path`, the command's exact path from the true pose. A move
    /// is flown with the next drift error; dead reckoning flies the same body moves exactly
    /// from the nominal pose. Takeoff and landing are flown exactly (the height comes from the
    /// time-of-flight sensor, which is accurate at these heights).
    pub(super) fn start_motion(
        &mut self,
        kind: MotionKind,
        text: String,
        path: Path,
        duration: Duration,
        reply_to: Option<SocketAddr>,
    ) {
        let now = self.clock.now();
        let from = self.pose_at(now);
        let nominal_from = self.nominal_at(now);
        let (path, nominal, error) = match kind {
            MotionKind::Move => {
                let error = self.drift.next_move();
                (error.fly(&path), path.flown_from(nominal_from), error)
            }
            MotionKind::Takeoff => (
                path.clone(),
                path.flown_from(nominal_from),
                MoveError::default(),
            ),
            MotionKind::Land => {
                let down = path_for(&Command::Land, nominal_from, 0.0).expect("land has a path");
                (path, down, MoveError::default())
            }
        };
        self.log(EventKind::MotionStarted {
            command: text.clone(),
            from,
            to: path.end().wrapped(),
            nominal_from: nominal_from.wrapped(),
            nominal_to: nominal.end().wrapped(),
            error,
            duration_s: duration.as_secs_f64(),
        });
        self.rc = [0; 4];
        self.motion = Some(Motion {
            kind,
            text,
            path,
            nominal,
            start: now,
            duration: duration.as_secs_f64(),
            reply_to,
        });
    }

    pub(super) fn start_land(&mut self, now: f64, reply_to: Option<SocketAddr>, text: String) {
        let from = self.pose_at(now);
        if self.motion.is_some() {
            self.pose = from;
            self.nominal = self.nominal_at(now);
            self.motion = None;
        }
        let path = path_for(&Command::Land, from, 0.0).expect("land has a path");
        // About 0.5 m/s down, at least a second.
        let secs = (from.z / 0.5).max(1.0);
        self.start_motion(
            MotionKind::Land,
            text,
            path,
            Duration::from_secs_f64(secs),
            reply_to,
        );
    }

    pub(super) fn emergency(&mut self) {
        let now = self.clock.now();
        let mut pose = self.pose_at(now);
        let mut nominal = self.nominal_at(now);
        self.motion = None;
        pose.z = 0.0;
        nominal.z = 0.0;
        self.pose = pose;
        self.nominal = nominal;
        self.motors_on = false;
        self.flying = false;
        self.rc = [0; 4];
        self.log(EventKind::Emergency { pose, nominal });
    }
}

//! The flight model: the simulated clock, movements that take time, the pose they advance, the
//! battery they drain, and the drone's own decisions (auto-land, emergency).

use std::net::SocketAddr;
use std::time::{Duration, Instant};

use super::pose::{path_for, Path, Pose};
use super::record::EventKind;
use super::World;
use crate::tello::command::{parse_unchecked, Command};

/// Lowest height a move may go down to (m).
pub(super) const MIN_HEIGHT_M: f64 = 0.2;
/// Highest height (m); the Tello's limit is about 30 m.
pub(super) const MAX_HEIGHT_M: f64 = 30.0;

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
    path: Path,
    start: f64,
    duration: f64,
    reply_to: Option<SocketAddr>,
}

impl Motion {
    pub(super) fn pose_at(&self, now: f64) -> Pose {
        let f = if self.duration > 0.0 {
            (now - self.start) / self.duration
        } else {
            1.0
        };
        self.path.at(f)
    }
}

impl World {
    pub(super) fn pose_at(&self, now: f64) -> Pose {
        match &self.motion {
            Some(m) => m.pose_at(now),
            None => self.pose,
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
            // Sticks at 100 = 1 m/s and 100°/s.
            let [a, b, c, yaw] = self.rc.map(|v| v as f64 / 100.0);
            let mut p = self.pose.moved(b * dt, a * dt, c * dt);
            p.z = p.z.clamp(MIN_HEIGHT_M, MAX_HEIGHT_M);
            self.pose = p.turned(yaw * 100.0 * dt).wrapped();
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
        let pose = if completed {
            m.path.end()
        } else {
            m.pose_at(now)
        }
        .wrapped();
        self.pose = pose;
        self.log(EventKind::MotionDone {
            command: m.text.clone(),
            pose,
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
        self.log(EventKind::MotionStarted {
            command: text.clone(),
            from,
            to: path.end().wrapped(),
            duration_s: duration.as_secs_f64(),
        });
        self.rc = [0; 4];
        self.motion = Some(Motion {
            kind,
            text,
            path,
            start: now,
            duration: duration.as_secs_f64(),
            reply_to,
        });
    }

    pub(super) fn start_land(&mut self, now: f64, reply_to: Option<SocketAddr>, text: String) {
        let from = self.pose_at(now);
        if self.motion.is_some() {
            self.pose = from;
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
        self.motion = None;
        pose.z = 0.0;
        self.pose = pose;
        self.motors_on = false;
        self.flying = false;
        self.rc = [0; 4];
        self.log(EventKind::Emergency { pose });
    }
}

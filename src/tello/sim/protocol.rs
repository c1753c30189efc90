//! The SDK 2.0 protocol (and SDK 3.0's settings) as the drone speaks it: commands in, `ok`/`error …` and read values out,
//! state packets, and the queue of replies that faults may delay or lose.

use std::net::{SocketAddr, UdpSocket};
use std::time::Instant;

use super::flight::MotionKind;
use super::pose::{path_for, wrap_deg, MAX_HEIGHT_M, MIN_HEIGHT_M};
use super::record::EventKind;
use super::World;
use crate::tello::command::{parse_unchecked, Command, CommandError, Direction, Query};
use crate::tello::state::State;

/// A reply waiting for the time to leave that the faults gave it.
pub(super) struct Pending {
    due: Instant,
    to: SocketAddr,
    text: String,
}

/// What the command thread must do with the video stream after a command, outside the lock.
pub(super) enum VideoAction {
    None,
    Start(SocketAddr),
    Stop,
}

impl World {
    /// Queues a reply, unless the scenario's faults lose it; they may also delay it.
    pub(super) fn reply(&mut self, to: SocketAddr, text: &str) {
        let Some(delay) = self.faults.reply_delay() else {
            self.log(EventKind::ReplyDropped {
                to,
                text: text.to_string(),
            });
            return;
        };
        self.pending.push(Pending {
            due: Instant::now() + delay,
            to,
            text: text.to_string(),
        });
    }

    pub(super) fn send_due(&mut self, socket: &UdpSocket) {
        if self.pending.is_empty() {
            return;
        }
        let now = Instant::now();
        let mut i = 0;
        while i < self.pending.len() {
            if self.pending[i].due <= now {
                let p = self.pending.remove(i);
                match socket.send_to(p.text.as_bytes(), p.to) {
                    Ok(_) => self.log(EventKind::Replied {
                        to: p.to,
                        text: p.text,
                    }),
                    Err(e) => tracing::warn!("sim: reply to {}: {e}", p.to),
                }
            } else {
                i += 1;
            }
        }
    }

    pub(super) fn state(&self, now: f64) -> State {
        let pose = self.pose_at(now);
        // Velocity from the pose 0.1 s ago (in the body frame).
        let (vf, vr, vu) = match &self.motion {
            Some(m) => {
                let before = m.pose_at(now - 0.1);
                let ((fx, fy), (rx, ry)) = pose.axes();
                let (dx, dy, dz) = (pose.x - before.x, pose.y - before.y, pose.z - before.z);
                (
                    (dx * fx + dy * fy) / 0.1,
                    (dx * rx + dy * ry) / 0.1,
                    dz / 0.1,
                )
            }
            None if self.flying => {
                let [a, b, c, _] = self.rc.map(|v| v as f64 / 100.0);
                (b, a, c)
            }
            None => (0.0, 0.0, 0.0),
        };
        let dm = |v: f64| (v * 10.0).round() as i32;
        let tilt = |v: f64| (v * 10.0).clamp(-20.0, 20.0).round() as i32;
        // The drone reports what it believes (dead reckoning) for yaw and height; the
        // time-of-flight sensor and the barometer measure the true height.
        let belief = self.nominal_at(now);
        let h = (belief.z * 100.0).round() as i32;
        let tof = (pose.z * 100.0).round() as i32;
        let start_yaw = self.scenario.drone.start.yaw_deg;
        let templ = 50 + (self.motor_time / 20.0).min(30.0) as i32;
        State {
            // Mission pads off or none seen: what a real EDU reports.
            mid: Some(-1),
            x: Some(-100),
            y: Some(-100),
            z: Some(-100),
            mpry: Some([0, 0, 0]),
            pitch: Some(-tilt(vf)),
            roll: Some(tilt(vr)),
            yaw: Some(wrap_deg(belief.yaw_deg - start_yaw).round() as i32),
            vgx: Some(dm(vf)),
            vgy: Some(dm(vr)),
            vgz: Some(dm(vu)),
            templ: Some(templ),
            temph: Some(templ + 3),
            tof: Some(tof.max(10)),
            h: Some(h),
            bat: Some(self.battery.ceil() as i32),
            baro: Some((100.0 + pose.z) as f32),
            time: Some(self.motor_time.floor() as i32),
            agx: Some(0.0),
            agy: Some(0.0),
            agz: Some(-1000.0),
            ..State::default()
        }
    }

    fn read_value(&self, q: Query, now: f64) -> String {
        let s = self.state(now);
        let v = |x: Option<i32>| x.unwrap_or(0);
        match q {
            Query::Speed => format!("{:.1}", self.speed_cm_s as f64),
            Query::Battery => v(s.bat).to_string(),
            Query::Time => format!("{}s", v(s.time)),
            Query::Wifi => "90".into(),
            Query::Sdk => self.sdk_version.to_string(),
            Query::Sn => self.serial.clone(),
            Query::Height => format!("{}dm", v(s.h) / 10),
            Query::Temp => format!("{}~{}C", v(s.templ), v(s.temph)),
            Query::Attitude => format!("pitch:{};roll:{};yaw:{};", v(s.pitch), v(s.roll), v(s.yaw)),
            Query::Baro => format!("{:.2}", s.baro.unwrap_or(0.0)),
            Query::Acceleration => "agx:0.00;agy:0.00;agz:-1000.00;".into(),
            Query::Tof => format!("{}mm", v(s.tof) * 10),
        }
    }

    /// Handles one datagram on the command port.
    pub(super) fn handle(&mut self, text: &str, from: SocketAddr) -> VideoAction {
        let now = self.clock.now();
        self.advance(now);
        let text = text.trim_matches(|c: char| c.is_whitespace() || c == '\0');
        let movement = parse_unchecked(text).is_ok_and(|c| c.is_movement());
        if self.faults.lose_command(text, movement) {
            // Lost on the way: the drone never saw it, so it is no activity either.
            self.log(EventKind::CommandLost {
                from,
                text: text.to_string(),
            });
            return VideoAction::None;
        }
        if !self.sdk {
            if text.eq_ignore_ascii_case("command") {
                self.sdk = true;
                self.client = Some(from);
                self.log(EventKind::Received {
                    from,
                    text: text.to_string(),
                });
                self.last_activity = now;
                self.reply(from, "ok");
            } else {
                self.log(EventKind::Ignored {
                    from,
                    text: text.to_string(),
                });
            }
            return VideoAction::None;
        }
        self.log(EventKind::Received {
            from,
            text: text.to_string(),
        });
        self.client = Some(from);
        self.last_activity = now;

        let cmd = match parse_unchecked(text) {
            Ok(c) => c,
            Err(CommandError::Unknown(_)) | Err(CommandError::Empty) => {
                // What a real Tello answers (no `error` in front).
                self.reply(from, &format!("unknown command: {text}"));
                return VideoAction::None;
            }
            Err(e) => {
                self.reply(from, &format!("error {e}"));
                return VideoAction::None;
            }
        };
        if let Err(e) = cmd.validate() {
            self.reply(from, &format!("error out of range: {e}"));
            return VideoAction::None;
        }
        let old = self.scenario.faults.old_firmware && sdk20_addition(&cmd);
        if old || (self.sdk_version < 30 && sdk30_addition(&cmd)) {
            self.reply(from, &format!("unknown command: {text}"));
            return VideoAction::None;
        }

        // While a movement runs, only stop, emergency, reads and rc are taken.
        if self.motion.is_some() {
            match cmd {
                Command::Emergency | Command::Stop | Command::Read(_) | Command::Rc { .. } => {}
                _ => {
                    let busy = self
                        .motion
                        .as_ref()
                        .map(|m| m.text.clone())
                        .unwrap_or_default();
                    let answer = format!("error Not joystick (busy with '{busy}')");
                    if cmd == Command::Land {
                        self.log(EventKind::LandRefused {
                            text: answer.clone(),
                        });
                    }
                    self.reply(from, &answer);
                    return VideoAction::None;
                }
            }
        }

        let d = self.scenario.drone.clone();
        match &cmd {
            Command::Command => self.reply(from, "ok"),
            Command::Takeoff => {
                if self.motors_on {
                    self.reply(from, "error already flying");
                } else if self.battery < d.min_takeoff_battery {
                    self.reply(from, "error Motor stop");
                } else {
                    self.motors_on = true;
                    let from_pose = self.pose_at(now);
                    let path = path_for(&cmd, from_pose, d.takeoff_height_m).expect("path");
                    let dur = cmd.expected_duration(self.speed_cm_s);
                    let mut reply_to = Some(from);
                    if self.scenario.faults.takeoff_error_but_rises && !self.takeoff_misanswered {
                        self.takeoff_misanswered = true;
                        self.reply(from, "error");
                        reply_to = None;
                    }
                    self.start_motion(MotionKind::Takeoff, text.to_string(), path, dur, reply_to);
                }
            }
            Command::Land => {
                let refuse = if !self.flying {
                    Some("error Motor stop")
                } else if self.lands_refused < self.scenario.faults.refuse_land {
                    self.lands_refused += 1;
                    Some("error")
                } else {
                    None
                };
                match refuse {
                    Some(answer) => {
                        self.log(EventKind::LandRefused {
                            text: answer.into(),
                        });
                        self.reply(from, answer);
                    }
                    None => self.start_land(now, Some(from), text.to_string()),
                }
            }
            Command::Emergency => {
                self.emergency();
                self.reply(from, "ok");
            }
            Command::Stop => {
                // As a real Tello does, the movement cut short is answered too, before the stop.
                if let Some(to) = self.motion.as_ref().and_then(|m| m.answer_to()) {
                    self.reply(to, "ok");
                }
                self.finish_motion(false);
                self.rc = [0; 4];
                self.reply(from, "ok");
            }
            Command::Move(..)
            | Command::Cw(_)
            | Command::Ccw(_)
            | Command::Flip(_)
            | Command::Go { .. }
            | Command::Curve { .. }
            | Command::Jump { .. } => {
                if !self.flying {
                    self.reply(from, "error Motor stop");
                    return VideoAction::None;
                }
                let pad = matches!(
                    cmd,
                    Command::Go { mid: Some(_), .. }
                        | Command::Curve { mid: Some(_), .. }
                        | Command::Jump { .. }
                );
                if pad {
                    self.reply(from, "error No mission pad detected");
                    return VideoAction::None;
                }
                if matches!(cmd, Command::Flip(_)) && self.battery < d.min_flip_battery {
                    self.reply(from, "error Battery too low to flip");
                    return VideoAction::None;
                }
                let from_pose = self.pose_at(now);
                let path = path_for(&cmd, from_pose, d.takeoff_height_m).expect("moves have paths");
                let end = path.end();
                if matches!(
                    cmd,
                    Command::Move(Direction::Down, _) | Command::Go { .. } | Command::Curve { .. }
                ) && end.z < MIN_HEIGHT_M
                {
                    self.reply(from, "error Out of range: too low");
                    return VideoAction::None;
                }
                if end.z > MAX_HEIGHT_M {
                    self.reply(from, "error Out of range: too high");
                    return VideoAction::None;
                }
                let dur = cmd.expected_duration(self.speed_cm_s);
                self.start_motion(MotionKind::Move, text.to_string(), path, dur, Some(from));
            }
            Command::Speed(s) => {
                self.speed_cm_s = *s;
                self.reply(from, "ok");
            }
            Command::Rc { a, b, c, d } => {
                if self.flying && self.motion.is_none() {
                    self.rc = [*a, *b, *c, *d];
                }
            }
            Command::StreamOn => {
                let was = self.streaming;
                self.streaming = true;
                self.reply(from, "ok");
                if !was {
                    return VideoAction::Start(from);
                }
            }
            Command::StreamOff => {
                let was = self.streaming;
                self.streaming = false;
                self.reply(from, "ok");
                if was {
                    self.log(EventKind::StreamOff);
                    return VideoAction::Stop;
                }
            }
            Command::Mon
            | Command::Moff
            | Command::MDirection(_)
            | Command::Wifi { .. }
            | Command::Ap { .. } => self.reply(from, "ok"),
            Command::Read(q) => {
                let v = self.read_value(*q, now);
                self.reply(from, &v);
            }
            // SDK 3.0: taken for the next packet (state) and the next `streamon` (video).
            // In range: validate() checked 1025..=65535.
            Command::Port { state, video } => {
                self.state_port = u16::try_from(*state).unwrap_or(self.state_port);
                self.video_port = u16::try_from(*video).unwrap_or(self.video_port);
                self.reply(from, "ok");
            }
            Command::SetFps(f) => {
                self.video_fps = f.per_second();
                self.reply(from, "ok");
            }
            Command::SetBitrate(b) => {
                self.video_bitrate_bps = (*b > 0).then(|| u32::from(*b) * 1_000_000);
                self.reply(from, "ok");
            }
            Command::SetResolution(r) => {
                self.video_size = Some(r.size());
                self.reply(from, "ok");
            }
        }
        VideoAction::None
    }
}

/// Commands that SDK 3.0 added, which SDK 2.0 firmware answers `unknown command`.
fn sdk30_addition(c: &Command) -> bool {
    matches!(
        c,
        Command::Port { .. }
            | Command::SetFps(_)
            | Command::SetBitrate(_)
            | Command::SetResolution(_)
    )
}

/// Commands that SDK 2.0 added, which old firmware does not know.
fn sdk20_addition(c: &Command) -> bool {
    matches!(
        c,
        Command::Go { .. }
            | Command::Curve { .. }
            | Command::Jump { .. }
            | Command::Mon
            | Command::Moff
            | Command::MDirection(_)
            | Command::Ap { .. }
            | Command::Read(Query::Sdk)
            | Command::Read(Query::Sn)
    )
}

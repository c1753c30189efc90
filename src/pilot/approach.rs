//! Flying *to* a marker: `approach CM`, `align` and `center`, measured on the marker's pose.
//!
//! A blind move (`forward 60`) is off by what the drone's dead reckoning gets wrong (5–10 % on a
//! Tello; the simulator models it in its drift module), and a course of them adds the errors up. A pose-guided action
//! measures instead, and keeps measuring:
//!
//! 1. **Measure**: the marker's pose in several fresh frames (taken after the last move has
//!    settled); the correction each one asks for, and the per-component median of those, so one
//!    bad frame (a blurred corner, the wrong side of the planar ambiguity) cannot steer.
//! 2. **Done?** Within [`ApproachConfig::tolerance_m`] and [`ApproachConfig::tolerance_deg`]:
//!    the action is over.
//! 3. **Move**: `go x y z speed` for the translation and `cw`/`ccw` for the heading, in one step.
//!    The SDK refuses a `go` whose axes are all within ±20 cm, so a small correction backs off
//!    and comes in again (two legs, the second a straight 25 cm or more back in); the scale and
//!    sideways bias of the two legs, flown in opposite directions, cancel.
//! 4. Back to 1, at most [`ApproachConfig::max_steps`] steps; then the drone hovers and the pilot
//!    says how far off it still is. If the marker is not seen for longer than
//!    [`ApproachConfig::lost_after`] while measuring, the pilot sends `stop` and hovers.
//!
//! The go comes before the turn: its vector is read in the frame it was measured in, and the
//! turn, whose own error is only in the heading, is the last thing flown.
//!
//! # Geometry
//! Camera frame x right, y down, z forward (see [`crate::detect::pose`]); the drone's body
//! frame forward = camera z, right = camera x, up = −camera y. The drone can only yaw, so "in
//! front of the marker" is along the horizontal part of its normal, at the height of its centre:
//! the standoff point is `t + n̂·d` with `n̂` the normal out of the printed face, flattened; the
//! heading to fly is `−n̂`.
//!
//! # Where it runs
//! [`fly_to`] talks to the drone only through a [`Body`]. In flight that is a step of
//! [`super::sequence`] (so Ctrl-C, panics and faults land the drone as for any command), fed by
//! the flight loop's frames through a [`PoseFeed`]; `tests/approach.rs` drives the very same
//! function against the simulator's flight model.

use std::collections::VecDeque;
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

use super::action::Action;
use crate::detect::pose::MarkerPose;
use crate::tello::command::{Command, DEAD_ZONE_CM};

/// What a pose-guided action aims for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Target {
    /// Stop this many metres in front of the marker, centred on it and facing it.
    Approach(f64),
    /// Face the marker squarely (look along its normal); no translation.
    Align,
    /// Move sideways (parallel to the card) and up or down until the drone is straight in front
    /// of the marker's centre, at its height; no turn, the distance to the card's plane kept.
    /// Facing it squarely, that puts the marker in the middle of the view. Defined on the card's
    /// axis rather than the camera's, because the camera's axis swings with every move's heading
    /// error (2° is 7 cm at 2 m) and `center` may not turn to correct it.
    Center,
}

impl Target {
    /// The target of a pose-guided action (`None` for an SDK command).
    pub fn of(action: &Action) -> Option<Target> {
        match action {
            Action::Approach(cm) => Some(Target::Approach(*cm as f64 / 100.0)),
            Action::Align => Some(Target::Align),
            Action::Center => Some(Target::Center),
            Action::Send(_) => None,
        }
    }

    /// The correction the drone should fly, seen from where `pose` was measured.
    pub fn correction(&self, pose: &MarkerPose) -> Correction {
        let t = pose.translation();
        // Into the printed face, flattened: the heading that faces the marker squarely.
        let z = pose.rotation().z_axis;
        let h = z.x.hypot(z.z);
        let (look_x, look_z) = if h > 1e-9 {
            (z.x / h, z.z / h)
        } else {
            (0.0, 1.0)
        };
        let turn_cw_deg = look_x.atan2(look_z).to_degrees();
        match *self {
            Target::Approach(d) => {
                // Standoff: d back out of the face along the flattened normal (−look).
                let (sx, sz) = (t.x - look_x * d, t.z - look_z * d);
                Correction {
                    forward: sz,
                    right: sx,
                    up: -t.y,
                    turn_cw_deg,
                }
            }
            Target::Align => Correction {
                turn_cw_deg,
                ..Correction::default()
            },
            Target::Center => {
                // The card's horizontal direction, flattened: the camera's offset from the
                // card's centre along it is what to undo (the camera frame's y is vertical).
                let x = pose.rotation().x_axis;
                let hx = x.x.hypot(x.z);
                let (ux, uz) = if hx > 1e-9 {
                    (x.x / hx, x.z / hx)
                } else {
                    (1.0, 0.0)
                };
                let along = t.x * ux + t.z * uz;
                Correction {
                    forward: along * uz,
                    right: along * ux,
                    up: -t.y,
                    turn_cw_deg: 0.0,
                }
            }
        }
    }
}

impl std::fmt::Display for Target {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Target::Approach(d) => write!(f, "approach {:.0}", d * 100.0),
            Target::Align => f.write_str("align"),
            Target::Center => f.write_str("center"),
        }
    }
}

/// A move in the drone's body frame as it is now: metres forward, right and up, then degrees
/// clockwise.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Correction {
    pub forward: f64,
    pub right: f64,
    pub up: f64,
    pub turn_cw_deg: f64,
}

impl Correction {
    /// How far the drone is from the target position (m).
    pub fn offset_m(&self) -> f64 {
        (self.forward * self.forward + self.right * self.right + self.up * self.up).sqrt()
    }

    /// The per-component median (`None` for no corrections). The middle two are averaged for
    /// an even count.
    pub fn median(all: &[Correction]) -> Option<Correction> {
        if all.is_empty() {
            return None;
        }
        let med = |f: fn(&Correction) -> f64| {
            let mut v: Vec<f64> = all.iter().map(f).collect();
            v.sort_by(f64::total_cmp);
            let n = v.len();
            if n % 2 == 1 {
                v[n / 2]
            } else {
                (v[n / 2 - 1] + v[n / 2]) / 2.0
            }
        };
        Some(Correction {
            forward: med(|c| c.forward),
            right: med(|c| c.right),
            up: med(|c| c.up),
            turn_cw_deg: med(|c| c.turn_cw_deg),
        })
    }
}

/// How pose-guided actions measure and fly; the defaults suit a Tello and a card of 10–30 cm.
#[derive(Debug, Clone, PartialEq)]
pub struct ApproachConfig {
    /// Done when the measured position is within this (m). Below the 5 cm promised, by what
    /// the pose itself may be off at a metre (about 1 cm, see docs/approach.md).
    pub tolerance_m: f64,
    /// Done when the measured heading is within this (degrees). Below the 3° promised, for the
    /// same reason; and above the 2° a Tello's turn can be off, so that one turn settles it.
    pub tolerance_deg: f64,
    /// Move steps at most; then the drone hovers and the pilot says why.
    pub max_steps: usize,
    /// Frames whose median is one measurement.
    pub frames: usize,
    /// Stop and hover when the marker has not been seen for this long while measuring.
    pub lost_after: Duration,
    /// Frames taken sooner than this after a move's reply are not used (the drone settles, and
    /// the video lags).
    pub settle: Duration,
    /// Speed of the `go` moves (cm/s).
    pub speed_cm_s: u32,
    /// The shortest leg of a back-off-and-come-in pair (cm, above the SDK's 20 cm dead zone).
    pub min_leg_cm: i32,
}

impl Default for ApproachConfig {
    fn default() -> Self {
        ApproachConfig {
            tolerance_m: 0.03,
            tolerance_deg: 2.0,
            max_steps: 4,
            frames: 5,
            lost_after: Duration::from_secs(1),
            settle: Duration::from_millis(300),
            speed_cm_s: 50,
            min_leg_cm: 25,
        }
    }
}

/// What the next step is, from one measured correction.
#[derive(Debug, Clone, PartialEq)]
pub enum Plan {
    /// Within the tolerances.
    Done,
    /// Fly these, then measure again.
    Fly(Vec<Command>),
}

/// The position error of `c` that `target` cares about (m), and its heading error (degrees).
fn errors(target: Target, c: &Correction) -> (f64, f64) {
    match target {
        Target::Approach(_) => (c.offset_m(), c.turn_cw_deg.abs()),
        Target::Align => (0.0, c.turn_cw_deg.abs()),
        Target::Center => (c.offset_m(), 0.0),
    }
}

/// The commands of one step toward `target`, or `Done`.
pub fn plan(target: Target, c: &Correction, cfg: &ApproachConfig) -> Plan {
    let (pos, yaw) = errors(target, c);
    if pos <= cfg.tolerance_m && yaw <= cfg.tolerance_deg {
        return Plan::Done;
    }
    let mut cmds = Vec::new();
    if pos > cfg.tolerance_m {
        let cm = |m: f64| (m * 100.0).round().clamp(-500.0, 500.0) as i32;
        cmds.extend(go_legs(cm(c.forward), cm(c.right), cm(c.up), cfg));
    }
    if yaw > cfg.tolerance_deg {
        let deg = c.turn_cw_deg.round().clamp(-360.0, 360.0) as i32;
        match deg {
            d if d > 0 => cmds.push(Command::Cw(d as u32)),
            d if d < 0 => cmds.push(Command::Ccw(d.unsigned_abs())),
            _ => {}
        }
    }
    Plan::Fly(cmds)
}

/// `go` moves that fly (forward, right, up) cm: one, or when every axis is inside the SDK's
/// dead zone, a back-off leg and a straight leg back in.
pub fn go_legs(forward: i32, right: i32, up: i32, cfg: &ApproachConfig) -> Vec<Command> {
    let go = |x: i32, y: i32, z: i32| Command::Go {
        x,
        // The SDK's y points left.
        y: -y,
        z,
        speed: cfg.speed_cm_s,
        mid: None,
    };
    if forward == 0 && right == 0 && up == 0 {
        return Vec::new();
    }
    if [forward, right, up].iter().any(|v| v.abs() > DEAD_ZONE_CM) {
        return vec![go(forward, right, up)];
    }
    let back = cfg.min_leg_cm.max(DEAD_ZONE_CM + 1) + forward.max(0);
    vec![go(forward - back, right, up), go(back, 0, 0)]
}

/// What one measurement gave.
#[derive(Debug, Clone)]
pub enum Measured {
    /// Poses of the marker in fresh frames.
    Poses(Vec<MarkerPose>),
    /// The marker was not seen for this long.
    Lost(Duration),
}

/// The drone as a pose-guided action sees it: it can be sent commands and asked for fresh
/// poses of the marker. Implemented by the flight's sequence step and by the offline test rig.
pub trait Body {
    /// Sends one command and waits for its reply; an error ends the flight (it lands).
    fn send(&mut self, cmd: &Command) -> Result<(), String>;
    /// Poses of the marker in `frames` frames taken after the last move has settled, or how
    /// long it has not been seen once that passes `lost_after`. An error ends the flight.
    fn measure(&mut self, frames: usize, lost_after: Duration) -> Result<Measured, String>;
    /// What the action measured and decided, for the transcript.
    fn note(&mut self, text: String);
}

/// How a pose-guided action ended (all but an error leave the drone hovering).
#[derive(Debug, Clone, PartialEq)]
pub enum Ending {
    /// Within the tolerances after `steps` steps; `left` is the last measured correction.
    Reached { steps: usize, left: Correction },
    /// Still off by `left` after the last step allowed.
    GaveUp { steps: usize, left: Correction },
    /// The marker was not seen for this long.
    Lost { steps: usize, unseen: Duration },
}

impl Ending {
    /// Whether the rest of the sequence may fly (only after reaching the target).
    pub fn reached(&self) -> bool {
        matches!(self, Ending::Reached { .. })
    }

    fn describe(&self, target: Target) -> String {
        let off = |c: &Correction| {
            let (p, y) = errors(target, c);
            format!("{:.1} cm and {:.1}° off", p * 100.0, y)
        };
        let n = |k: usize| {
            if k == 1 {
                "1 step".to_string()
            } else {
                format!("{k} steps")
            }
        };
        match self {
            Ending::Reached { steps, left } => {
                format!("{target}: reached in {} ({})", n(*steps), off(left))
            }
            Ending::GaveUp { steps, left } => format!(
                "{target}: hovering: still {} after {} (the most allowed)",
                off(left),
                n(*steps)
            ),
            Ending::Lost { steps, unseen } => format!(
                "{target}: hovering: marker not seen for {:.1} s (after {})",
                unseen.as_secs_f64(),
                n(*steps)
            ),
        }
    }
}

/// Flies toward `target`: measure, move, measure again (see the module docs). Commands go
/// only through `body`; an error from it is returned as it is (the caller lands).
pub fn fly_to(body: &mut dyn Body, target: Target, cfg: &ApproachConfig) -> Result<Ending, String> {
    let mut steps = 0;
    loop {
        let poses = match body.measure(cfg.frames.max(1), cfg.lost_after)? {
            Measured::Poses(p) => p,
            Measured::Lost(unseen) => {
                body.send(&Command::Stop)?;
                let end = Ending::Lost { steps, unseen };
                body.note(end.describe(target));
                return Ok(end);
            }
        };
        let all: Vec<Correction> = poses.iter().map(|p| target.correction(p)).collect();
        let Some(c) = Correction::median(&all) else {
            return Err(format!("{target}: a measurement returned no pose"));
        };
        let distance = {
            let mut d: Vec<f64> = poses.iter().map(|p| p.distance()).collect();
            d.sort_by(f64::total_cmp);
            d[d.len() / 2]
        };
        match plan(target, &c, cfg) {
            Plan::Done => {
                let end = Ending::Reached { steps, left: c };
                body.note(end.describe(target));
                return Ok(end);
            }
            Plan::Fly(_) if steps >= cfg.max_steps => {
                let end = Ending::GaveUp { steps, left: c };
                body.note(end.describe(target));
                return Ok(end);
            }
            Plan::Fly(cmds) => {
                let (p, y) = errors(target, &c);
                body.note(format!(
                    "{target}: marker {distance:.2} m away, {:.1} cm and {y:.1}° off: {}",
                    p * 100.0,
                    cmds.iter()
                        .map(|c| c.to_string())
                        .collect::<Vec<_>>()
                        .join(", ")
                ));
                for cmd in &cmds {
                    body.send(cmd)?;
                }
                steps += 1;
            }
        }
    }
}

/// One marker pose seen by the flight loop.
#[derive(Debug, Clone, Copy)]
pub struct Seen {
    /// Which pattern (mission index).
    pub pattern: usize,
    pub pose: MarkerPose,
    /// When the frame's last datagram arrived.
    pub arrived: Instant,
    seq: u64,
}

#[derive(Default)]
struct FeedState {
    seen: VecDeque<Seen>,
    next_seq: u64,
    /// Arrival of the newest frame handed in, with or without markers.
    last_frame: Option<Instant>,
}

/// Poses from the flight loop's frames to the command thread: the loop pushes every frame's
/// recognised poses, a pose-guided step waits for fresh ones. Bounded: old poses fall out.
#[derive(Clone, Default)]
pub struct PoseFeed {
    inner: Arc<(Mutex<FeedState>, Condvar)>,
}

/// Poses kept at most (a few seconds of frames with a few markers each).
const FEED_LEN: usize = 256;

impl PoseFeed {
    pub fn new() -> Self {
        Self::default()
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, FeedState> {
        self.inner.0.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// One frame's poses (pattern, pose), arrived at `arrived`.
    pub fn push(&self, arrived: Instant, poses: impl IntoIterator<Item = (usize, MarkerPose)>) {
        let mut s = self.lock();
        s.last_frame = Some(arrived);
        for (pattern, pose) in poses {
            let seq = s.next_seq;
            s.next_seq += 1;
            s.seen.push_back(Seen {
                pattern,
                pose,
                arrived,
                seq,
            });
            if s.seen.len() > FEED_LEN {
                s.seen.pop_front();
            }
        }
        drop(s);
        self.inner.1.notify_all();
    }

    /// Waits until `frames` poses of `pattern` from frames that arrived at or after `since`
    /// are in, and returns them; or returns `Lost` when none came for `lost_after` (counted
    /// from `since` or the last one seen); or an error once `stopped` says so (checked every
    /// 20 ms).
    pub fn collect(
        &self,
        pattern: usize,
        since: Instant,
        frames: usize,
        lost_after: Duration,
        stopped: &dyn Fn() -> bool,
    ) -> Result<Measured, String> {
        let mut got: Vec<MarkerPose> = Vec::new();
        let mut cursor = 0u64;
        let mut last_seen = since;
        let mut s = self.lock();
        loop {
            for e in s.seen.iter().filter(|e| e.seq >= cursor) {
                if e.pattern == pattern && e.arrived >= since {
                    got.push(e.pose);
                    last_seen = last_seen.max(e.arrived);
                }
            }
            cursor = s.next_seq;
            if got.len() >= frames {
                got.truncate(frames);
                return Ok(Measured::Poses(got));
            }
            if stopped() {
                return Err("the flight is landing".into());
            }
            let now = Instant::now();
            let unseen = now.saturating_duration_since(last_seen);
            if unseen > lost_after {
                return Ok(Measured::Lost(unseen));
            }
            s = self
                .inner
                .1
                .wait_timeout(s, Duration::from_millis(20))
                .unwrap_or_else(|p| p.into_inner())
                .0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::Camera;
    use crate::detect::pose::{estimate_f64, MarkerSize};
    use glam::{DMat3, DVec3};

    /// The pose of a 0.2 m marker at `t` (camera frame) turned `yaw_deg` about the vertical,
    /// from its exactly projected corners.
    fn seen(t: DVec3, yaw_deg: f64) -> MarkerPose {
        let cam = Camera::tello();
        let r = DMat3::from_rotation_y(yaw_deg.to_radians());
        let size = MarkerSize::square(0.2);
        let corners = size.corners().map(|p| cam.project(r * p + t));
        estimate_f64(&corners, size, &cam).unwrap()
    }

    #[test]
    fn a_marker_straight_ahead_needs_only_the_forward_part() {
        let c = Target::Approach(0.8).correction(&seen(DVec3::new(0.0, 0.0, 2.0), 0.0));
        assert!((c.forward - 1.2).abs() < 1e-3, "{c:?}");
        assert!(c.right.abs() < 1e-3 && c.up.abs() < 1e-3 && c.turn_cw_deg.abs() < 0.05);
        // Already there: done.
        let here = Target::Approach(0.8).correction(&seen(DVec3::new(0.0, 0.0, 0.8), 0.0));
        assert_eq!(
            plan(Target::Approach(0.8), &here, &ApproachConfig::default()),
            Plan::Done
        );
    }

    #[test]
    fn a_marker_turned_away_asks_for_a_turn_and_a_sideways_standoff() {
        // Marker 2 m ahead, its face turned so that its z axis (into the face) points 20°
        // to the right of the camera's axis: face it by turning 20° clockwise, from a standoff
        // 0.8 m out along its normal, which lies to the left.
        let c = Target::Approach(0.8).correction(&seen(DVec3::new(0.0, 0.0, 2.0), 20.0));
        assert!((c.turn_cw_deg - 20.0).abs() < 0.2, "{c:?}");
        let s = 20f64.to_radians();
        assert!((c.right - (-0.8 * s.sin())).abs() < 0.01, "{c:?}");
        assert!((c.forward - (2.0 - 0.8 * s.cos())).abs() < 0.01, "{c:?}");
        // Marker above and right: move up and right; align and center each take their part.
        let p = seen(DVec3::new(0.3, -0.2, 1.5), 0.0);
        let a = Target::Align.correction(&p);
        assert!(a.offset_m() == 0.0 && a.turn_cw_deg.abs() < 0.2);
        let ce = Target::Center.correction(&p);
        assert!(
            (ce.right - 0.3).abs() < 0.01 && (ce.up - 0.2).abs() < 0.01,
            "{ce:?}"
        );
        assert!(ce.forward.abs() < 0.01, "{ce:?}");
        // A card 2 m straight ahead but turned 20°: the camera is 2·sin 20° off the card's
        // axis, and the move to it runs along the card's face (keeping the distance to its
        // plane), 70° off the camera's axis.
        let turned = Target::Center.correction(&seen(DVec3::new(0.0, 0.0, 2.0), 20.0));
        let off = 2.0 * 20f64.to_radians().sin();
        assert!((turned.offset_m() - off).abs() < 0.01, "{turned:?}");
        let dir = turned.right.atan2(turned.forward).to_degrees();
        assert!(
            (dir.abs() - 70.0).abs() < 0.5,
            "along the face, 70° off the axis: {dir}"
        );
    }

    #[test]
    fn large_corrections_are_one_go_and_a_turn() {
        let cfg = ApproachConfig::default();
        let c = Correction {
            forward: 1.234,
            right: -0.3,
            up: 0.05,
            turn_cw_deg: -12.4,
        };
        let Plan::Fly(cmds) = plan(Target::Approach(0.8), &c, &cfg) else {
            panic!()
        };
        let text: Vec<String> = cmds.iter().map(|c| c.to_string()).collect();
        assert_eq!(text, ["go 123 30 5 50", "ccw 12"]);
        for c in &cmds {
            c.validate().unwrap();
        }
    }

    #[test]
    fn small_corrections_back_off_and_come_in_so_the_sdk_accepts_them() {
        let cfg = ApproachConfig::default();
        let mut checked = 0;
        for f in -20..=20 {
            for (r, u) in [(0, 0), (15, -7), (-20, 20), (4, 0)] {
                let legs = go_legs(f, r, u, &cfg);
                if (f, r, u) == (0, 0, 0) {
                    assert!(legs.is_empty());
                    continue;
                }
                assert_eq!(legs.len(), 2, "{f} {r} {u}");
                let (mut x, mut y, mut z) = (0, 0, 0);
                for l in &legs {
                    l.validate().unwrap_or_else(|e| panic!("{l}: {e}"));
                    if let Command::Go {
                        x: a, y: b, z: c, ..
                    } = l
                    {
                        (x, y, z) = (x + a, y + b, z + c);
                    }
                }
                // Together they fly exactly the correction (y is left in the SDK).
                assert_eq!((x, -y, z), (f, r, u));
                checked += 1;
            }
        }
        assert_eq!(checked, 41 * 4 - 1);
        // Within the tolerance nothing is sent; a heading within it sends no turn.
        let cfg = ApproachConfig::default();
        let tiny = Correction {
            forward: 0.02,
            right: 0.01,
            up: 0.0,
            turn_cw_deg: 1.5,
        };
        assert_eq!(plan(Target::Approach(0.8), &tiny, &cfg), Plan::Done);
        let turn_only = Correction {
            turn_cw_deg: 2.6,
            ..tiny
        };
        assert_eq!(
            plan(Target::Approach(0.8), &turn_only, &cfg),
            Plan::Fly(vec![Command::Cw(3)])
        );
        // Center never turns.
        let Plan::Fly(c) = plan(
            Target::Center,
            &Correction {
                forward: 0.0,
                right: 0.1,
                up: 0.0,
                turn_cw_deg: 30.0,
            },
            &cfg,
        ) else {
            panic!()
        };
        assert_eq!(c.len(), 2);
        assert!(c.iter().all(|c| matches!(c, Command::Go { .. })));
    }

    #[test]
    fn the_median_ignores_one_wild_frame() {
        let good = Correction {
            forward: 1.0,
            right: 0.1,
            up: 0.0,
            turn_cw_deg: 5.0,
        };
        let wild = Correction {
            forward: 9.0,
            right: -3.0,
            up: 2.0,
            turn_cw_deg: -60.0,
        };
        let m = Correction::median(&[good, wild, good, good, good]).unwrap();
        assert_eq!(m, good);
        assert_eq!(Correction::median(&[]), None);
        let even = Correction::median(&[good, Correction::default()]).unwrap();
        assert!((even.forward - 0.5).abs() < 1e-12);
    }

    /// A body that flies exactly and sees a marker 2 m ahead turned 10°, then wherever the
    /// commands put it; `lose_after` measurements it sees nothing.
    struct Exact {
        /// Marker centre and its into-face direction angle, in the body frame of the start.
        x: f64,
        y: f64,
        heading: f64,
        sent: Vec<String>,
        notes: Vec<String>,
        measures: usize,
        lose_after: usize,
    }

    impl Body for Exact {
        fn send(&mut self, cmd: &Command) -> Result<(), String> {
            self.sent.push(cmd.to_string());
            let (s, c) = self.heading.to_radians().sin_cos();
            match cmd {
                Command::Go { x, y, .. } => {
                    // Body forward x, left y; world: forward = +z(ahead), right = +x.
                    let (f, r) = (*x as f64 / 100.0, -*y as f64 / 100.0);
                    self.x += f * s + r * c;
                    self.y += f * c - r * s;
                }
                Command::Cw(d) => self.heading += *d as f64,
                Command::Ccw(d) => self.heading -= *d as f64,
                _ => {}
            }
            Ok(())
        }
        fn measure(&mut self, frames: usize, lost_after: Duration) -> Result<Measured, String> {
            self.measures += 1;
            if self.measures > self.lose_after {
                return Ok(Measured::Lost(lost_after + Duration::from_millis(1)));
            }
            // The marker at world (0, 2) with its face toward −y turned 10°; the drone at
            // (x, y) heading `heading` (clockwise from +y).
            let (mx, my) = (0.0 - self.x, 2.0 - self.y);
            let (s, c) = self.heading.to_radians().sin_cos();
            let t = DVec3::new(mx * c - my * s, 0.0, mx * s + my * c);
            Ok(Measured::Poses(vec![seen(t, 10.0 - self.heading); frames]))
        }
        fn note(&mut self, text: String) {
            self.notes.push(text);
        }
    }

    #[test]
    fn fly_to_converges_with_exact_moves_and_hovers_when_the_marker_is_lost() {
        let cfg = ApproachConfig::default();
        let mut b = Exact {
            x: 0.3,
            y: 0.0,
            heading: 0.0,
            sent: vec![],
            notes: vec![],
            measures: 0,
            lose_after: usize::MAX,
        };
        let end = fly_to(&mut b, Target::Approach(0.8), &cfg).unwrap();
        assert!(end.reached(), "{end:?} {:?}", b.notes);
        let Ending::Reached { steps, .. } = end else {
            panic!()
        };
        assert!(steps <= 2, "{:?}", b.sent);
        assert!(b.notes.last().unwrap().contains("reached"), "{:?}", b.notes);
        // Lost after the first measurement: stop, hover, say so.
        let mut b = Exact {
            lose_after: 1,
            sent: vec![],
            notes: vec![],
            measures: 0,
            ..b
        };
        b.x = 0.3;
        b.heading = 0.0;
        b.y = 0.0;
        let end = fly_to(&mut b, Target::Approach(0.8), &cfg).unwrap();
        assert!(matches!(end, Ending::Lost { steps: 1, .. }), "{end:?}");
        assert_eq!(b.sent.last().map(String::as_str), Some("stop"));
        assert!(
            b.notes.last().unwrap().contains("not seen"),
            "{:?}",
            b.notes
        );
    }

    #[test]
    fn the_feed_hands_over_fresh_poses_and_notices_a_lost_marker() {
        let feed = PoseFeed::new();
        let p = seen(DVec3::new(0.0, 0.0, 1.0), 0.0);
        let old = Instant::now();
        feed.push(old, [(3, p)]);
        let since = Instant::now();
        let f2 = feed.clone();
        let t = std::thread::spawn(move || {
            for _ in 0..4 {
                std::thread::sleep(Duration::from_millis(5));
                f2.push(Instant::now(), [(3, p), (1, p)]);
            }
        });
        let got = feed
            .collect(3, since, 4, Duration::from_secs(2), &|| false)
            .unwrap();
        t.join().unwrap();
        // Four fresh poses of pattern 3, not the old one, not pattern 1's.
        assert!(matches!(got, Measured::Poses(v) if v.len() == 4));
        let lost = feed
            .collect(7, Instant::now(), 1, Duration::from_millis(50), &|| false)
            .unwrap();
        assert!(matches!(lost, Measured::Lost(d) if d >= Duration::from_millis(50)));
        let stopped = feed.collect(7, Instant::now(), 1, Duration::from_secs(5), &|| true);
        assert!(stopped.is_err());
    }
}

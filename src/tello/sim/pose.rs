//! Where the simulated drone is, and how SDK commands move it.
//!
//! World frame: metres, z up; yaw is a compass heading in degrees, clockwise seen from above,
//! 0 = facing +y. Body moves: forward along the heading, right 90° clockwise of it, up = +z.

use serde::{Deserialize, Serialize};

use crate::tello::command::{Command, Direction};

/// Lowest height a move may go down to (m). Here, below the flight model, the drift model and
/// the scenario's checks, because all of them keep heights within these limits.
pub(super) const MIN_HEIGHT_M: f64 = 0.2;
/// Highest height (m); the Tello's limit is about 30 m.
pub(super) const MAX_HEIGHT_M: f64 = 30.0;

/// Position (m) and heading (degrees) of the drone.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Pose {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub yaw_deg: f64,
}

/// Yaw folded into (−180, 180].
pub fn wrap_deg(d: f64) -> f64 {
    let r = d.rem_euclid(360.0);
    if r > 180.0 {
        r - 360.0
    } else {
        r
    }
}

impl Pose {
    pub fn new(x: f64, y: f64, z: f64, yaw_deg: f64) -> Pose {
        Pose { x, y, z, yaw_deg }
    }

    /// Unit vectors (x, y) of the body's forward and right directions.
    pub fn axes(&self) -> ((f64, f64), (f64, f64)) {
        let (s, c) = self.yaw_deg.to_radians().sin_cos();
        ((s, c), (c, -s))
    }

    /// The pose after moving `forward`, `right`, `up` metres in the body frame.
    pub fn moved(&self, forward: f64, right: f64, up: f64) -> Pose {
        let ((fx, fy), (rx, ry)) = self.axes();
        Pose {
            x: self.x + forward * fx + right * rx,
            y: self.y + forward * fy + right * ry,
            z: self.z + up,
            yaw_deg: self.yaw_deg,
        }
    }

    /// The pose after turning `deg` clockwise (not wrapped, so interpolation turns the right
    /// way round; see [`Pose::wrapped`]).
    pub fn turned(&self, deg: f64) -> Pose {
        Pose {
            yaw_deg: self.yaw_deg + deg,
            ..*self
        }
    }

    /// Same pose with the yaw in (−180, 180].
    pub fn wrapped(&self) -> Pose {
        Pose {
            yaw_deg: wrap_deg(self.yaw_deg),
            ..*self
        }
    }

    pub fn lerp(&self, to: &Pose, t: f64) -> Pose {
        let t = t.clamp(0.0, 1.0);
        let l = |a: f64, b: f64| a + (b - a) * t;
        Pose {
            x: l(self.x, to.x),
            y: l(self.y, to.y),
            z: l(self.z, to.z),
            yaw_deg: l(self.yaw_deg, to.yaw_deg),
        }
    }

    pub fn distance(&self, other: &Pose) -> f64 {
        ((self.x - other.x).powi(2) + (self.y - other.y).powi(2) + (self.z - other.z).powi(2))
            .sqrt()
    }

    /// Where `to` is as seen from this pose: the body-frame move that flies from here to there.
    /// Moves are relative on a Tello, so this is what carries a move over to another start.
    pub fn body_move_to(&self, to: &Pose) -> BodyMove {
        let ((fx, fy), (rx, ry)) = self.axes();
        let (dx, dy) = (to.x - self.x, to.y - self.y);
        BodyMove {
            forward: dx * fx + dy * fy,
            right: dx * rx + dy * ry,
            up: to.z - self.z,
            turn_deg: to.yaw_deg - self.yaw_deg,
        }
    }

    /// The pose after a body-frame move (the turn is not wrapped, as in [`Pose::turned`]).
    pub fn after(&self, m: &BodyMove) -> Pose {
        self.moved(m.forward, m.right, m.up).turned(m.turn_deg)
    }
}

/// A move in the body frame of the pose it starts from: metres forward, right and up, and
/// degrees turned clockwise.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct BodyMove {
    pub forward: f64,
    pub right: f64,
    pub up: f64,
    pub turn_deg: f64,
}

impl BodyMove {
    /// Distance flown in the horizontal plane (m).
    pub fn horizontal(&self) -> f64 {
        self.forward.hypot(self.right)
    }
}

/// The path of one command through the air: waypoints passed at equal shares of the duration
/// weighted by their length (turns count as if 90° were 1 m).
#[derive(Debug, Clone, PartialEq)]
pub struct Path {
    pub waypoints: Vec<Pose>,
}

impl Path {
    pub fn at(&self, t: f64) -> Pose {
        let w = &self.waypoints;
        match w.len() {
            0 => Pose::default(),
            1 => w[0],
            _ => {
                let lens: Vec<f64> = w
                    .windows(2)
                    .map(|p| p[0].distance(&p[1]) + (p[1].yaw_deg - p[0].yaw_deg).abs() / 90.0)
                    .collect();
                let total: f64 = lens.iter().sum();
                if total <= 0.0 {
                    return *w.last().unwrap_or(&w[0]);
                }
                let mut d = t.clamp(0.0, 1.0) * total;
                for (i, len) in lens.iter().enumerate() {
                    if d <= *len || i == lens.len() - 1 {
                        let f = if *len > 0.0 { d / len } else { 1.0 };
                        return w[i].lerp(&w[i + 1], f);
                    }
                    d -= len;
                }
                w[w.len() - 1]
            }
        }
    }

    pub fn end(&self) -> Pose {
        self.waypoints.last().copied().unwrap_or_default()
    }

    /// Each waypoint as a body-frame move from the first.
    pub fn moves(&self) -> Vec<BodyMove> {
        let Some(start) = self.waypoints.first() else {
            return Vec::new();
        };
        self.waypoints
            .iter()
            .map(|w| start.body_move_to(w))
            .collect()
    }

    /// The path of body-frame moves from `from` (the first move is usually zero).
    pub fn from_moves(from: Pose, moves: &[BodyMove]) -> Path {
        Path {
            waypoints: moves.iter().map(|m| from.after(m)).collect(),
        }
    }

    /// The same moves flown from another start: where dead reckoning puts a command that was
    /// really flown from somewhere else.
    pub fn flown_from(&self, from: Pose) -> Path {
        Path::from_moves(from, &self.moves())
    }
}

/// The path a command flies from `from`, or `None` for commands that do not move the drone.
/// `go`/`curve` coordinates are in the body frame: x forward, y left, z up (cm).
pub fn path_for(cmd: &Command, from: Pose, takeoff_height_m: f64) -> Option<Path> {
    let cm = |v: i32| v as f64 / 100.0;
    let p = |w: Vec<Pose>| Some(Path { waypoints: w });
    match cmd {
        Command::Takeoff => {
            let mut to = from;
            to.z = from.z + takeoff_height_m;
            p(vec![from, to])
        }
        Command::Land => {
            let mut to = from;
            to.z = 0.0;
            p(vec![from, to])
        }
        Command::Move(d, n) => {
            let n = *n as f64 / 100.0;
            let to = match d {
                Direction::Forward => from.moved(n, 0.0, 0.0),
                Direction::Back => from.moved(-n, 0.0, 0.0),
                Direction::Right => from.moved(0.0, n, 0.0),
                Direction::Left => from.moved(0.0, -n, 0.0),
                Direction::Up => from.moved(0.0, 0.0, n),
                Direction::Down => from.moved(0.0, 0.0, -n),
            };
            p(vec![from, to])
        }
        Command::Cw(d) => p(vec![from, from.turned(*d as f64)]),
        Command::Ccw(d) => p(vec![from, from.turned(-(*d as f64))]),
        Command::Flip(_) => p(vec![from, from]),
        Command::Go { x, y, z, .. } => p(vec![from, from.moved(cm(*x), -cm(*y), cm(*z))]),
        Command::Curve {
            x1,
            y1,
            z1,
            x2,
            y2,
            z2,
            ..
        } => p(vec![
            from,
            from.moved(cm(*x1), -cm(*y1), cm(*z1)),
            from.moved(cm(*x2), -cm(*y2), cm(*z2)),
        ]),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Pose, b: Pose) -> bool {
        a.distance(&b) < 1e-9 && (a.yaw_deg - b.yaw_deg).abs() < 1e-9
    }

    #[test]
    fn body_moves_follow_the_heading() {
        let p = Pose::new(0.0, 0.0, 1.0, 0.0);
        assert!(close(p.moved(1.0, 0.0, 0.0), Pose::new(0.0, 1.0, 1.0, 0.0)));
        assert!(close(p.moved(0.0, 1.0, 0.0), Pose::new(1.0, 0.0, 1.0, 0.0)));
        let east = Pose::new(0.0, 0.0, 1.0, 90.0);
        let f = east.moved(2.0, 0.0, 0.0);
        assert!((f.x - 2.0).abs() < 1e-9 && f.y.abs() < 1e-9);
        assert_eq!(wrap_deg(270.0), -90.0);
        assert_eq!(wrap_deg(-180.0), 180.0);
    }

    #[test]
    fn commands_move_the_pose() {
        let start = Pose::new(0.0, 0.0, 0.8, 0.0);
        let c = |s: &str| path_for(&s.parse().unwrap(), start, 0.8).unwrap().end();
        assert!(close(c("forward 60"), Pose::new(0.0, 0.6, 0.8, 0.0)));
        assert!(close(c("left 30"), Pose::new(-0.3, 0.0, 0.8, 0.0)));
        assert!(close(c("down 20"), Pose::new(0.0, 0.0, 0.6, 0.0)));
        assert!(close(c("cw 180"), Pose::new(0.0, 0.0, 0.8, 180.0)));
        assert!(close(c("ccw 90"), Pose::new(0.0, 0.0, 0.8, -90.0)));
        // go: x forward, y left.
        assert!(close(c("go 100 50 0 50"), Pose::new(-0.5, 1.0, 0.8, 0.0)));
        assert!(close(c("land"), Pose::new(0.0, 0.0, 0.0, 0.0)));
        assert!(path_for(&"battery?".parse().unwrap(), start, 0.8).is_none());
    }

    #[test]
    fn paths_interpolate_by_length() {
        let start = Pose::new(0.0, 0.0, 0.8, 0.0);
        let path = path_for(&"curve 100 100 0 200 0 0 30".parse().unwrap(), start, 0.8).unwrap();
        let mid = path.at(0.5);
        assert!(close(mid, start.moved(1.0, -1.0, 0.0)), "{mid:?}");
        assert!(close(path.at(1.0), start.moved(2.0, 0.0, 0.0)));
        let turn = path_for(&"cw 360".parse().unwrap(), start, 0.8).unwrap();
        assert!((turn.at(0.25).yaw_deg - 90.0).abs() < 1e-9);
    }

    #[test]
    fn a_path_flown_from_elsewhere_keeps_its_body_moves() {
        let start = Pose::new(0.0, 0.0, 0.8, 0.0);
        let path = path_for(&"curve 100 100 0 200 0 0 30".parse().unwrap(), start, 0.8).unwrap();
        // From a pose turned 90° clockwise (facing +x) the same curve goes along +x.
        let other = Pose::new(1.0, 2.0, 1.0, 90.0);
        let moved = path.flown_from(other);
        assert_eq!(moved.waypoints.len(), 3);
        assert!(close(moved.waypoints[0], other));
        assert!(
            close(moved.end(), Pose::new(3.0, 2.0, 1.0, 90.0)),
            "{moved:?}"
        );
        // A body move read back from the poses is the move that made them.
        let m = BodyMove {
            forward: 0.3,
            right: -0.2,
            up: 0.1,
            turn_deg: 12.0,
        };
        let back = other.body_move_to(&other.after(&m));
        assert!((back.forward - m.forward).abs() < 1e-12);
        assert!((back.right - m.right).abs() < 1e-12);
        assert!((back.up - m.up).abs() < 1e-12);
        assert!((back.turn_deg - m.turn_deg).abs() < 1e-12);
        assert!((m.horizontal() - 0.13f64.sqrt()).abs() < 1e-12);
    }
}

//! Where each drone of a swarm is believed to be, and the move guard that keeps them apart.
//!
//! A Tello reports no position without mission pads, so each drone's position is estimated:
//! its start pose in the shared world frame plus every take-off and move answered `ok` (dead
//! reckoning), with height and heading taken from its telemetry whenever that is fresh. Before
//! a take-off or move, the guard computes the path the command flies from the drone's estimate
//! and the closest that path comes to every other drone: to where it is, and, while that drone
//! is moving, to the whole path of its move. Every drone also owns the column below it, from the
//! ground to its height (at least the take-off height): it lands straight down and takes off
//! straight up, and its downwash pushes down whatever flies under it; so no drone may end a move
//! above another, nor fly into a grounded drone's take-off column. A command that would come
//! closer than `min_separation_m` is refused (not sent) and logged. Check and reservation happen
//! under one lock, so two drones cannot both be let into the same space.
//!
//! A move whose reply never came keeps its whole path reserved: the drone may be anywhere on it.

use std::sync::{Arc, Mutex, MutexGuard};
use std::time::Duration;

use crate::pilot::MoveGuard;
use crate::tello::command::{Command, Direction, FlipDir};
use crate::tello::state::Telemetry;

use super::file::StartPose;

/// A point of the world frame (m): x, y, z up.
pub type Point = [f64; 3];

/// Height a take-off is assumed to reach (m) until the telemetry says.
pub const TAKEOFF_HEIGHT_M: f64 = 0.8;
/// How far a flip is assumed to carry the drone before it comes back (m).
const FLIP_REACH_M: f64 = 0.5;
/// Telemetry younger than this overrides the dead-reckoned height and heading.
const FRESH: Duration = Duration::from_secs(1);

/// A move the guard refused.
#[derive(Debug, Clone, PartialEq)]
pub struct Refusal {
    /// The drone that would have moved.
    pub drone: usize,
    /// The refused command's wire text.
    pub command: String,
    /// The drone it would have come too close to, and how close (m).
    pub neighbour: usize,
    /// How close its path would have come (m).
    pub distance_m: f64,
}

#[derive(Debug, Clone)]
struct Track {
    name: String,
    start_yaw: f64,
    pos: Point,
    yaw_deg: f64,
    /// The path of the move in flight (or whose reply never came), from `pos`.
    pending: Option<Vec<Point>>,
    /// Where the pending move ends, with its heading.
    pending_end: Option<(Point, f64)>,
}

/// Every drone's estimated position, shared by their guards.
#[derive(Debug)]
pub struct Positions {
    tracks: Mutex<Vec<Track>>,
    telemetry: Vec<Option<Telemetry>>,
    min_separation_m: f64,
    refusals: Mutex<Vec<Refusal>>,
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

impl Positions {
    /// Drones named `names`, starting at `starts` on the ground; `telemetry[i]` refines drone
    /// `i`'s height and heading when given.
    pub fn new(
        names: &[String],
        starts: &[StartPose],
        telemetry: Vec<Option<Telemetry>>,
        min_separation_m: f64,
    ) -> Arc<Positions> {
        let tracks = names
            .iter()
            .zip(starts)
            .map(|(name, s)| Track {
                name: name.clone(),
                start_yaw: s.yaw,
                pos: [s.x, s.y, 0.0],
                yaw_deg: s.yaw,
                pending: None,
                pending_end: None,
            })
            .collect();
        Arc::new(Positions {
            tracks: Mutex::new(tracks),
            telemetry,
            min_separation_m,
            refusals: Mutex::new(Vec::new()),
        })
    }

    /// The guard of drone `index`, for its [`crate::pilot::FlightConfig::guard`].
    pub fn guard(self: &Arc<Self>, index: usize) -> Arc<SeparationGuard> {
        Arc::new(SeparationGuard {
            positions: self.clone(),
            index,
        })
    }

    /// Drone `i`'s estimated position now (m).
    pub fn estimate(&self, i: usize) -> Option<Point> {
        let mut t = lock(&self.tracks);
        self.refresh(&mut t);
        t.get(i).map(|t| t.pos)
    }

    /// Every move refused so far.
    pub fn refusals(&self) -> Vec<Refusal> {
        lock(&self.refusals).clone()
    }

    /// Height and heading from fresh telemetry, for drones not in the middle of a move.
    fn refresh(&self, tracks: &mut [Track]) {
        for (t, tel) in tracks.iter_mut().zip(&self.telemetry) {
            if t.pending.is_some() {
                continue;
            }
            let Some(s) = tel.as_ref().and_then(|tel| tel.latest()) else {
                continue;
            };
            if s.arrived.elapsed() > FRESH {
                continue;
            }
            if let Some(h) = s.state.h {
                t.pos[2] = (f64::from(h) / 100.0).clamp(0.0, 30.0);
            }
            if let Some(y) = s.state.yaw {
                t.yaw_deg = t.start_yaw + f64::from(y);
            }
        }
    }

    fn before(&self, i: usize, cmd: &Command) -> Result<(), String> {
        let mut tracks = lock(&self.tracks);
        self.refresh(&mut tracks);
        let Some(me) = tracks.get(i).cloned() else {
            return Err(format!("no drone {i} in the swarm"));
        };
        let Some((path, end)) = path_of(cmd, me.pos, me.yaw_deg) else {
            return Err(format!(
                "'{cmd}' cannot be checked against the other drones (moves relative to a mission pad are not allowed in a swarm)"
            ));
        };
        let mine = with_columns(&path);
        for (j, other) in tracks.iter().enumerate() {
            if j == i {
                continue;
            }
            let theirs = match &other.pending {
                Some(p) => with_columns(p),
                None => with_columns(&[other.pos]),
            };
            let now = shapes_distance(&with_columns(&[me.pos]), &theirs);
            let d = shapes_distance(&mine, &theirs);
            // A drone already too close (drift, a neighbour's move) may still move away.
            if d < self.min_separation_m && d < now - 0.01 {
                let refusal = Refusal {
                    drone: i,
                    command: cmd.to_string(),
                    neighbour: j,
                    distance_m: d,
                };
                tracing::warn!(
                    "swarm: '{cmd}' of {} refused: it would come {d:.2} m from {} (min_separation_m {})",
                    me.name,
                    other.name,
                    self.min_separation_m
                );
                lock(&self.refusals).push(refusal);
                return Err(format!(
                    "it would come {d:.2} m from drone '{}', closer than min_separation_m = {} m",
                    other.name, self.min_separation_m
                ));
            }
        }
        if let Some(t) = tracks.get_mut(i) {
            t.pending = Some(path);
            t.pending_end = Some(end);
        }
        Ok(())
    }

    fn after(&self, i: usize, cmd: &Command, ok: bool) {
        let mut tracks = lock(&self.tracks);
        let Some(t) = tracks.get_mut(i) else { return };
        if *cmd == Command::Land {
            if ok {
                t.pos[2] = 0.0;
                t.pending = None;
                t.pending_end = None;
            }
            return;
        }
        if ok {
            if let Some((end, yaw)) = t.pending_end.take() {
                t.pos = end;
                t.yaw_deg = yaw;
            }
            t.pending = None;
        }
        // Not answered `ok`: the drone may be anywhere on the path, which stays reserved.
    }
}

/// One drone's view of [`Positions`]: what its pilot asks before each move.
#[derive(Debug)]
pub struct SeparationGuard {
    positions: Arc<Positions>,
    index: usize,
}

impl MoveGuard for SeparationGuard {
    fn before(&self, cmd: &Command) -> Result<(), String> {
        self.positions.before(self.index, cmd)
    }

    fn after(&self, cmd: &Command, ok: bool) {
        self.positions.after(self.index, cmd, ok)
    }
}

/// The path `cmd` flies from `pos` facing `yaw_deg` (compass), and where it ends with its
/// heading; `None` for moves relative to a mission pad, which cannot be placed.
pub fn path_of(cmd: &Command, pos: Point, yaw_deg: f64) -> Option<(Vec<Point>, (Point, f64))> {
    let (s, c) = yaw_deg.to_radians().sin_cos();
    let (fwd, right) = ((s, c), (c, -s));
    // Body frame (m forward, right, up) to the world.
    let at = |f: f64, r: f64, u: f64| -> Point {
        [
            pos[0] + f * fwd.0 + r * right.0,
            pos[1] + f * fwd.1 + r * right.1,
            pos[2] + u,
        ]
    };
    let cm = |v: i32| f64::from(v) / 100.0;
    let straight = |to: Point| Some((vec![pos, to], (to, yaw_deg)));
    match cmd {
        Command::Takeoff => straight([pos[0], pos[1], pos[2] + TAKEOFF_HEIGHT_M]),
        Command::Land => straight([pos[0], pos[1], 0.0]),
        Command::Move(d, n) => {
            let n = f64::from(*n) / 100.0;
            straight(match d {
                Direction::Forward => at(n, 0.0, 0.0),
                Direction::Back => at(-n, 0.0, 0.0),
                Direction::Right => at(0.0, n, 0.0),
                Direction::Left => at(0.0, -n, 0.0),
                Direction::Up => at(0.0, 0.0, n),
                Direction::Down => at(0.0, 0.0, -n),
            })
        }
        Command::Cw(d) => Some((vec![pos], (pos, yaw_deg + f64::from(*d)))),
        Command::Ccw(d) => Some((vec![pos], (pos, yaw_deg - f64::from(*d)))),
        Command::Flip(d) => {
            let r = FLIP_REACH_M;
            let out = match d {
                FlipDir::Forward => at(r, 0.0, 0.0),
                FlipDir::Back => at(-r, 0.0, 0.0),
                FlipDir::Right => at(0.0, r, 0.0),
                FlipDir::Left => at(0.0, -r, 0.0),
            };
            Some((vec![pos, out, pos], (pos, yaw_deg)))
        }
        Command::Go {
            x, y, z, mid: None, ..
        } => straight(at(cm(*x), -cm(*y), cm(*z))),
        Command::Curve {
            x1,
            y1,
            z1,
            x2,
            y2,
            z2,
            mid: None,
            ..
        } => {
            let p1 = at(cm(*x1), -cm(*y1), cm(*z1));
            let p2 = at(cm(*x2), -cm(*y2), cm(*z2));
            Some((vec![pos, p1, p2], (p2, yaw_deg)))
        }
        Command::Go { .. } | Command::Curve { .. } | Command::Jump { .. } => None,
        // Anything else does not move the drone.
        _ => Some((vec![pos], (pos, yaw_deg))),
    }
}

fn sub(a: Point, b: Point) -> Point {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot(a: Point, b: Point) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Closest distance between segments `p0p1` and `q0q1` (either may be a point).
pub fn segment_distance(p0: Point, p1: Point, q0: Point, q1: Point) -> f64 {
    let d1 = sub(p1, p0);
    let d2 = sub(q1, q0);
    let r = sub(p0, q0);
    let (a, e, f) = (dot(d1, d1), dot(d2, d2), dot(d2, r));
    const EPS: f64 = 1e-12;
    let (s, t) = if a <= EPS && e <= EPS {
        (0.0, 0.0)
    } else if a <= EPS {
        (0.0, (f / e).clamp(0.0, 1.0))
    } else {
        let c = dot(d1, r);
        if e <= EPS {
            ((-c / a).clamp(0.0, 1.0), 0.0)
        } else {
            let b = dot(d1, d2);
            let denom = a * e - b * b;
            let mut s = if denom > EPS {
                ((b * f - c * e) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let mut t = (b * s + f) / e;
            if t < 0.0 {
                t = 0.0;
                s = (-c / a).clamp(0.0, 1.0);
            } else if t > 1.0 {
                t = 1.0;
                s = ((b - c) / a).clamp(0.0, 1.0);
            }
            (s, t)
        }
    };
    let cp = [p0[0] + d1[0] * s, p0[1] + d1[1] * s, p0[2] + d1[2] * s];
    let cq = [q0[0] + d2[0] * t, q0[1] + d2[1] * t, q0[2] + d2[2] * t];
    dot(sub(cp, cq), sub(cp, cq)).sqrt()
}

/// A path as segments, with the column below its start and its end (ground to the point's
/// height, at least the take-off height).
fn with_columns(path: &[Point]) -> Vec<(Point, Point)> {
    let column = |p: Point| ([p[0], p[1], 0.0], [p[0], p[1], p[2].max(TAKEOFF_HEIGHT_M)]);
    let mut segs: Vec<(Point, Point)> = match path.len() {
        0 => return Vec::new(),
        1 => Vec::new(),
        _ => path.windows(2).map(|w| (w[0], w[1])).collect(),
    };
    segs.push(column(path[0]));
    if let Some(last) = path.last() {
        segs.push(column(*last));
    }
    segs
}

fn shapes_distance(a: &[(Point, Point)], b: &[(Point, Point)]) -> f64 {
    let mut best = f64::INFINITY;
    for (p0, p1) in a {
        for (q0, q1) in b {
            best = best.min(segment_distance(*p0, *p1, *q0, *q1));
        }
    }
    best
}

/// Closest distance between two polylines (a single point is a polyline too).
pub fn polyline_distance(a: &[Point], b: &[Point]) -> f64 {
    let segs = |p: &[Point]| -> Vec<(Point, Point)> {
        match p.len() {
            0 => Vec::new(),
            1 => vec![(p[0], p[0])],
            _ => p.windows(2).map(|w| (w[0], w[1])).collect(),
        }
    };
    let (sa, sb) = (segs(a), segs(b));
    let mut best = f64::INFINITY;
    for (p0, p1) in &sa {
        for (q0, q1) in &sb {
            best = best.min(segment_distance(*p0, *p1, *q0, *q1));
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-9
    }

    #[test]
    fn segment_distances_are_the_closest_points() {
        let mut checked = 0;
        for (p0, p1, q0, q1, want) in [
            (
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [1.0, 1.0, 0.0],
                1.0,
            ),
            (
                [0.0, 0.0, 0.0],
                [2.0, 0.0, 0.0],
                [1.0, -1.0, 0.5],
                [1.0, 1.0, 0.5],
                0.5,
            ),
            (
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [3.0, 0.0, 0.0],
                [4.0, 0.0, 0.0],
                2.0,
            ),
            (
                [0.0, 0.0, 0.0],
                [0.0, 0.0, 0.0],
                [3.0, 4.0, 0.0],
                [3.0, 4.0, 0.0],
                5.0,
            ),
            (
                [0.0, 0.0, 0.0],
                [0.0, 0.0, 0.0],
                [-1.0, 1.0, 0.0],
                [1.0, 1.0, 0.0],
                1.0,
            ),
        ] {
            assert!(
                close(segment_distance(p0, p1, q0, q1), want),
                "{p0:?}{p1:?} {q0:?}{q1:?}"
            );
            assert!(close(segment_distance(q0, q1, p0, p1), want), "symmetric");
            checked += 2;
        }
        assert_eq!(checked, 10);
    }

    #[test]
    fn paths_follow_the_heading_as_the_tello_flies() {
        // Facing +x (compass 90): forward goes +x, right goes −y, go's y is left.
        let (p, (end, _)) =
            path_of(&Command::Move(Direction::Forward, 100), [0.0; 3], 90.0).unwrap();
        assert_eq!(p.len(), 2);
        assert!(close(end[0], 1.0) && close(end[1], 0.0));
        let (_, (end, _)) = path_of(&Command::Move(Direction::Right, 50), [0.0; 3], 90.0).unwrap();
        assert!(close(end[1], -0.5) && end[0].abs() < 1e-9);
        let go = Command::Go {
            x: 0,
            y: 100,
            z: 50,
            speed: 50,
            mid: None,
        };
        let (_, (end, _)) = path_of(&go, [0.0; 3], 0.0).unwrap();
        assert!(close(end[0], -1.0) && close(end[2], 0.5), "{end:?}");
        let (_, (_, yaw)) = path_of(&Command::Cw(90), [0.0; 3], 10.0).unwrap();
        assert!(close(yaw, 100.0));
        assert!(path_of(&"jump 100 0 50 50 0 m1 m2".parse().unwrap(), [0.0; 3], 0.0).is_none());
    }

    #[test]
    fn a_grounded_drones_take_off_column_stays_clear() {
        let names = ["a".to_string(), "b".to_string()];
        let starts = [
            StartPose {
                x: 0.0,
                y: 0.0,
                yaw: 90.0,
            },
            StartPose {
                x: 1.0,
                y: 0.0,
                yaw: 0.0,
            },
        ];
        let pos = Positions::new(&names, &starts, vec![None, None], 0.5);
        let a = pos.guard(0);
        a.before(&Command::Takeoff).unwrap();
        a.after(&Command::Takeoff, true);
        // Facing +x: forward 80 ends 0.2 m beside b's column (b is on the ground, 0.82 m away).
        let e = a
            .before(&Command::Move(Direction::Forward, 80))
            .unwrap_err();
        assert!(e.contains("0.20 m from drone 'b'"), "{e}");
        a.before(&Command::Move(Direction::Forward, 40)).unwrap();
        assert_eq!(pos.refusals().len(), 1);
    }

    #[test]
    fn a_move_into_a_neighbour_is_refused_and_one_that_keeps_away_is_not() {
        let names = ["a".to_string(), "b".to_string()];
        let starts = [
            StartPose {
                x: 0.0,
                y: 0.0,
                yaw: 0.0,
            },
            StartPose {
                x: 1.0,
                y: 0.0,
                yaw: 0.0,
            },
        ];
        let pos = Positions::new(&names, &starts, vec![None, None], 0.5);
        let (a, b) = (pos.guard(0), pos.guard(1));
        let mut checked = 0;
        for g in [&a, &b] {
            g.before(&Command::Takeoff).unwrap();
            g.after(&Command::Takeoff, true);
            checked += 1;
        }
        // a faces +y; right 70 ends 0.3 m from b.
        let e = a.before(&Command::Move(Direction::Right, 70)).unwrap_err();
        assert!(e.contains("0.30 m from drone 'b'"), "{e}");
        checked += 1;
        // right 40 ends 0.6 m away: allowed, and reserves its path while in flight.
        a.before(&Command::Move(Direction::Right, 40)).unwrap();
        // b moving left 40 now meets a's reserved path.
        let e = b.before(&Command::Move(Direction::Left, 40)).unwrap_err();
        assert!(e.contains("from drone 'a'"), "{e}");
        checked += 1;
        a.after(&Command::Move(Direction::Right, 40), true);
        let at = pos.estimate(0).unwrap();
        assert!(
            close(at[0], 0.4) && close(at[2], TAKEOFF_HEIGHT_M),
            "{at:?}"
        );
        // Up and over is not: b would hover 1 m above a, in the column a lands and takes off in.
        b.before(&Command::Move(Direction::Up, 100)).unwrap();
        b.after(&Command::Move(Direction::Up, 100), true);
        let e = b.before(&Command::Move(Direction::Left, 60)).unwrap_err();
        assert!(e.contains("0.00 m from drone 'a'"), "{e}");
        // Away from a is fine.
        b.before(&Command::Move(Direction::Right, 50)).unwrap();
        checked += 2;
        assert_eq!(pos.refusals().len(), 3);
        assert_eq!(pos.refusals()[0].neighbour, 1);
        assert_eq!(checked, 6);
    }
}

//! Flying to a marker from random starts, with the simulator's drift.
//!
//! The rig drives the pilot's own controller ([`hopdrone::pilot::approach::fly_to`], the code a
//! flight's `approach 80` runs) against the simulator's flight model directly, not through its
//! sockets and video stream: moves are flown with [`MoveError::fly`] on [`path_for`] and
//! [`Drift::next_move`], exactly what the simulator does with a move, and the hover wander
//! between frames too; each frame is rendered by the simulator's camera ([`WorldView`], the
//! Tello's 960×720 view with sensor noise) and read by the flight's [`Perception`] (detect,
//! recognise, pose). What it leaves out is the H.264 round trip and the clocks, which
//! `tests/demo.rs` flies end to end. The true pose is the rig's, which is the simulator's
//! model; the controller never sees it.
//!
//! Beside it, the same starts flown blind: the exact moves from the known start to the target
//! (one `go` and one turn), with the same drift.

use std::time::Duration;

use hopdrone::camera::Camera;
use hopdrone::pilot::approach::{fly_to, ApproachConfig, Body, Ending, Measured, Target};
use hopdrone::pilot::{Action, Mission, Perception};
use hopdrone::tello::command::Command;
use hopdrone::tello::sim::drift::{Drift, DriftSpec};
use hopdrone::tello::sim::pose::{path_for, wrap_deg};
use hopdrone::tello::sim::scenario::MarkerSpec;
use hopdrone::tello::sim::video::{VideoSettings, WorldView};
use hopdrone::tello::sim::{Pose, Scenario};
use rand::{Rng, SeedableRng};

/// The marker: 0.2 m, centre at (0, 0, 0.85) (a drone at 0.8 m has its camera there), its face
/// toward −y. The target of `approach 80`: 0.8 m in front, facing +y (yaw 0).
const MARKER: [f64; 3] = [0.0, 0.0, 0.85];
const STANDOFF_M: f64 = 0.8;
const PATTERN: &str = "forward";

fn target() -> Pose {
    Pose::new(MARKER[0], MARKER[1] - STANDOFF_M, MARKER[2] - 0.05, 0.0)
}

fn mission() -> (Mission, usize) {
    let mut m = Mission::builtin();
    let i = m.patterns.index_of(PATTERN).unwrap();
    m.bindings[i].commands = vec![Action::Approach((STANDOFF_M * 100.0) as u32)];
    m.bindings[i].marker_size = Some(0.2);
    (m, i)
}

fn scenario(mission: &Mission) -> Scenario {
    let mut s = Scenario::builtin();
    s.markers = vec![MarkerSpec::card(PATTERN, 0.2, MARKER, 180.0)];
    let missing = s.resolve_patterns(|n| {
        mission
            .patterns
            .index_of(n)
            .map(|i| mission.patterns.patterns[i].grid.clone())
    });
    assert!(missing.is_empty());
    s
}

/// The simulated drone without the simulator's sockets.
struct Rig<'a> {
    pose: Pose,
    drift: Drift,
    /// Simulated seconds (for the hover wander).
    t: f64,
    view: &'a WorldView,
    perception: Perception,
    pattern: usize,
    frame: u64,
    sent: Vec<String>,
    notes: Vec<String>,
    /// The card is taken away after this many commands (never when `None`).
    hide_after: Option<usize>,
}

const FPS: f64 = 30.0;

impl Rig<'_> {
    fn hover(&mut self, dt: f64) {
        let (x0, y0) = self.drift.hover_offset(self.t);
        self.t += dt;
        let (x1, y1) = self.drift.hover_offset(self.t);
        self.pose.x += x1 - x0;
        self.pose.y += y1 - y0;
    }

    fn fly(&mut self, cmd: &Command) {
        if let Some(path) = path_for(cmd, self.pose, 0.8) {
            let error = self.drift.next_move();
            self.pose = error.fly(&path).end().wrapped();
            self.t += cmd.expected_duration(100).as_secs_f64();
        }
    }
}

impl Body for Rig<'_> {
    fn send(&mut self, cmd: &Command) -> Result<(), String> {
        cmd.validate().map_err(|e| e.to_string())?;
        self.sent.push(cmd.to_string());
        self.fly(cmd);
        Ok(())
    }

    fn measure(&mut self, frames: usize, lost_after: Duration) -> Result<Measured, String> {
        let mut poses = Vec::new();
        let mut unseen = 0.0;
        while poses.len() < frames {
            self.hover(1.0 / FPS);
            let hidden = self.hide_after.is_some_and(|n| self.sent.len() >= n);
            let img = self.view.frame_shown(&self.pose, self.frame, &[!hidden]);
            self.frame += 1;
            let out = self.perception.observe(&img);
            let pose = out
                .sightings
                .iter()
                .find(|s| s.recognition.known().map(|k| k.0) == Some(self.pattern))
                .and_then(|s| s.pose);
            match pose {
                Some(p) => {
                    poses.push(p);
                    unseen = 0.0;
                }
                None => {
                    unseen += 1.0 / FPS;
                    if unseen > lost_after.as_secs_f64() {
                        return Ok(Measured::Lost(Duration::from_secs_f64(unseen)));
                    }
                }
            }
        }
        Ok(Measured::Poses(poses))
    }

    fn note(&mut self, text: String) {
        self.notes.push(text);
    }
}

/// A random start: lateral ±1 m, 1.5–3 m out, height ±10 cm, heading ±30° from facing the
/// marker squarely, redrawn until the whole marker is in the camera's view (an approach fires
/// on a marker that is seen). Returns the start and how many draws were redrawn.
fn start(rng: &mut impl Rng, view: &WorldView) -> (Pose, usize) {
    let mut redrawn = 0;
    loop {
        let p = Pose::new(
            rng.random_range(-1.0..=1.0),
            MARKER[1] - rng.random_range(1.5..=3.0),
            0.8 + rng.random_range(-0.1..=0.1),
            rng.random_range(-30.0..=30.0),
        );
        let t = &view.scene(&p, 0).truths()[0];
        // A margin inside the frame: corners at the very edge are not reliably read.
        let inside = t
            .corners
            .iter()
            .all(|c| (24.0..=960.0 - 24.0).contains(&c.x) && (24.0..=720.0 - 24.0).contains(&c.y));
        if t.visible && inside {
            return (p, redrawn);
        }
        redrawn += 1;
    }
}

fn error(end: &Pose) -> (f64, f64) {
    let t = target();
    (end.distance(&t), wrap_deg(end.yaw_deg - t.yaw_deg).abs())
}

fn percentile(v: &mut [f64], q: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    v[((q * v.len() as f64).ceil() as usize).clamp(1, v.len()) - 1]
}

/// "k/n within 5 cm and 3°; end error median …, p95 …, worst …" of errors in cm and degrees.
fn summary(pos: &mut [f64], yaw: &mut [f64]) -> String {
    let within = pos
        .iter()
        .zip(yaw.iter())
        .filter(|(p, y)| **p <= 5.0 && **y <= 3.0)
        .count();
    let mut q = |v: f64| (percentile(pos, v), percentile(yaw, v));
    let ((m, my), (p, py), (w, wy)) = (q(0.5), q(0.95), q(1.0));
    format!(
        "{within}/{} within 5 cm and 3°; end error median {m:.1} cm / {my:.2}°, p95 {p:.1} cm / {py:.2}°, worst {w:.1} cm / {wy:.2}°",
        pos.len()
    )
}

#[test]
fn approach_from_100_random_starts_ends_within_5_cm_and_3_degrees() {
    let starts: usize = std::env::var("APPROACH_STARTS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(100);
    let (mission, pattern) = mission();
    let view = WorldView::new(&scenario(&mission), VideoSettings::default());
    let cfg = ApproachConfig::default();
    // APPROACH_STARTS and APPROACH_SEED explore beyond the fixed run (2026: the docs' figures).
    let seed: u64 = std::env::var("APPROACH_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(2026);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let (mut ok, mut redrawn_total) = (0, 0);
    let (mut pos_err, mut yaw_err, mut blind_pos, mut blind_yaw, mut steps) =
        (vec![], vec![], vec![], vec![], vec![]);
    let mut failures = Vec::new();
    for i in 0..starts {
        let (from, redrawn) = start(&mut rng, &view);
        redrawn_total += redrawn;
        let drift_seed = seed * 1000 + i as u64;
        let mut rig = Rig {
            pose: from,
            drift: Drift::new(&DriftSpec::default(), drift_seed),
            t: 0.0,
            view: &view,
            perception: Perception::new(&mission)
                .unwrap()
                .with_camera(Camera::tello()),
            pattern,
            frame: i as u64 * 1000,
            sent: vec![],
            notes: vec![],
            hide_after: None,
        };
        let end = fly_to(&mut rig, Target::Approach(STANDOFF_M), &cfg).unwrap();
        let (p, y) = error(&rig.pose);
        pos_err.push(p * 100.0);
        yaw_err.push(y);
        if let Ending::Reached { steps: s, .. } = end {
            steps.push(s as f64);
        }
        if p <= 0.05 && y <= 3.0 {
            ok += 1;
        } else {
            failures.push(format!(
                "start {i} {from:?}: ended {:.1} cm, {y:.1}° off ({end:?}); sent {:?}; {:?}",
                p * 100.0,
                rig.sent,
                rig.notes
            ));
        }

        // Blind: the exact moves from the known start, same drift.
        let mut blind = Rig {
            pose: from,
            drift: Drift::new(&DriftSpec::default(), drift_seed),
            sent: vec![],
            notes: vec![],
            perception: Perception::new(&mission).unwrap(),
            ..rig
        };
        let m = from.body_move_to(&target());
        let cm = |v: f64| (v * 100.0).round() as i32;
        blind.fly(&Command::Go {
            x: cm(m.forward),
            y: -cm(m.right),
            z: cm(m.up),
            speed: 50,
            mid: None,
        });
        let turn = wrap_deg(m.turn_deg).round() as i32;
        blind.fly(&if turn >= 0 {
            Command::Cw(turn.max(1) as u32)
        } else {
            Command::Ccw(turn.unsigned_abs())
        });
        let (bp, by) = error(&blind.pose);
        blind_pos.push(bp * 100.0);
        blind_yaw.push(by);
    }
    let n = starts as f64;
    println!(
        "approach: {} ({redrawn_total} starts redrawn with the marker out of view); steps median {}",
        summary(&mut pos_err, &mut yaw_err),
        if steps.is_empty() {
            f64::NAN
        } else {
            percentile(&mut steps, 0.5)
        },
    );
    println!("blind:    {}", summary(&mut blind_pos, &mut blind_yaw));
    for f in &failures {
        println!("FAILED {f}");
    }
    assert_eq!(pos_err.len(), starts);
    assert!(
        ok as f64 >= 0.99 * n,
        "{ok}/{starts} within 5 cm and 3°: {failures:#?}"
    );
}

fn rig<'a>(
    view: &'a WorldView,
    mission: &Mission,
    pattern: usize,
    from: Pose,
    drift: Drift,
) -> Rig<'a> {
    Rig {
        pose: from,
        drift,
        t: 0.0,
        view,
        perception: Perception::new(mission)
            .unwrap()
            .with_camera(Camera::tello()),
        pattern,
        frame: 0,
        sent: vec![],
        notes: vec![],
        hide_after: None,
    }
}

#[test]
fn moves_far_worse_than_a_tellos_stop_after_4_steps_and_say_why() {
    let (mission, pattern) = mission();
    let view = WorldView::new(&scenario(&mission), VideoSettings::default());
    let cfg = ApproachConfig::default();
    // Every move off by the same large amount: each step gets closer, but not close enough.
    let wild = DriftSpec {
        scale: 0.5,
        lateral: 0.2,
        yaw_deg: 4.0,
        bias_share: 1.0,
        ..DriftSpec::default()
    };
    let from = Pose::new(0.3, -2.8, 0.8, 5.0);
    let (mut gave_up, mut tried) = (0, 0);
    for seed in 0..12 {
        let drift = Drift::new(&wild, seed);
        if drift.bias().scale.abs() < 0.4 {
            continue;
        }
        tried += 1;
        let mut r = rig(&view, &mission, pattern, from, drift);
        let end = fly_to(&mut r, Target::Approach(STANDOFF_M), &cfg).unwrap();
        let steps = r.notes.iter().filter(|n| n.contains(" off: ")).count();
        assert!(steps <= cfg.max_steps, "{:?}", r.notes);
        if let Ending::GaveUp { steps: s, .. } = end {
            gave_up += 1;
            assert_eq!(s, 4);
            assert_eq!(steps, 4, "{:?}", r.notes);
            let last = r.notes.last().unwrap();
            assert!(
                last.contains("hovering") && last.contains("after 4 steps"),
                "{last}"
            );
        }
    }
    assert!(tried >= 2 && gave_up >= 1, "{gave_up} of {tried}");
}

#[test]
fn a_marker_lost_during_the_approach_stops_and_hovers() {
    let (mission, pattern) = mission();
    let view = WorldView::new(&scenario(&mission), VideoSettings::default());
    let cfg = ApproachConfig::default();
    let mut r = rig(
        &view,
        &mission,
        pattern,
        Pose::new(0.2, -2.0, 0.8, -4.0),
        Drift::new(&DriftSpec::default(), 4),
    );
    // The card goes away with the first move.
    r.hide_after = Some(1);
    let end = fly_to(&mut r, Target::Approach(STANDOFF_M), &cfg).unwrap();
    let Ending::Lost { unseen, steps } = end else {
        panic!("{end:?} {:?}", r.notes)
    };
    assert_eq!(steps, 1);
    assert!(unseen > cfg.lost_after, "{unseen:?}");
    assert_eq!(
        r.sent.last().map(String::as_str),
        Some("stop"),
        "{:?}",
        r.sent
    );
    assert!(
        r.notes.last().unwrap().contains("not seen"),
        "{:?}",
        r.notes
    );
}

/// The blind course (`course-blind`: take off, then four times `forward 170` and a turn, then
/// land) flown through the simulator's flight model with 100 drift seeds: how far drift alone
/// puts the drone from the course's end. No frames are needed for blind moves, so this is
/// cheap; the approach course is flown end to end in `tests/approach_flight.rs`.
#[test]
fn the_blind_course_ends_off_by_what_drift_adds_up_to() {
    let mission = Mission::course_blind();
    let cmds: Vec<Command> = mission
        .bindings
        .iter()
        .flat_map(|b| b.commands.iter().filter_map(|a| a.command().cloned()))
        .collect();
    assert_eq!(cmds.len(), 9, "{cmds:?}");
    let want = Scenario::course_end();
    let (mut off, mut yaw) = (vec![], vec![]);
    for seed in 0..100 {
        let mut drift = Drift::new(&DriftSpec::default(), seed);
        let mut pose = Scenario::course().drone.start;
        for c in &cmds {
            let path = path_for(c, pose, 0.8).unwrap();
            // Take-off and landing are flown exactly (the height sensor), moves with drift.
            pose = if matches!(c, Command::Takeoff | Command::Land) {
                path.end()
            } else {
                drift.next_move().fly(&path).end()
            }
            .wrapped();
        }
        off.push((pose.x - want.x).hypot(pose.y - want.y) * 100.0);
        yaw.push(wrap_deg(pose.yaw_deg - want.yaw_deg).abs());
    }
    let within = off
        .iter()
        .zip(&yaw)
        .filter(|(p, y)| **p <= 5.0 && **y <= 3.0)
        .count();
    println!("blind course: {}", summary(&mut off, &mut yaw));
    // Drift adds up: most blind courses end farther off than an approach may.
    assert!(percentile(&mut off, 0.5) > 5.0, "{off:?}");
    assert!(within < 50, "{within}");
}

#[test]
fn sightings_carry_the_pose_only_when_the_mission_knows_the_size() {
    let (mission, pattern) = mission();
    let view = WorldView::new(&scenario(&mission), VideoSettings::default());
    // 1.6 m straight out from the card, 0.3 m to its right, level with it.
    let from = Pose::new(0.3, MARKER[1] - 1.6, 0.8, 0.0);
    let img = view.frame(&from, 0);
    let mut with = Perception::new(&mission)
        .unwrap()
        .with_camera(Camera::tello());
    let out = with.observe(&img);
    let s = out
        .sightings
        .iter()
        .find(|s| s.recognition.known().map(|k| k.0) == Some(pattern))
        .expect("the card is read");
    let pose = s.pose.expect("a pose: the mission gives the card's size");
    let truth = (0.3f64.powi(2) + 1.6f64.powi(2)).sqrt();
    assert!(
        (pose.distance() - truth).abs() < 0.01 * truth,
        "{} vs {truth}",
        pose.distance()
    );
    // The card is to the left of the camera (it stands at x = 0, the drone at x = 0.3).
    let bearing = (-0.3f64).atan2(1.6).to_degrees();
    assert!(
        (pose.bearing_deg() - bearing).abs() < 0.5,
        "{}",
        pose.bearing_deg()
    );
    // Without sizes, no pose (the default mission is unchanged).
    let mut without = Perception::new(&Mission::builtin()).unwrap();
    let out = without.observe(&img);
    assert!(!out.sightings.is_empty());
    assert!(out.sightings.iter().all(|s| s.pose.is_none()));
}

#[test]
fn align_faces_the_card_and_center_puts_it_on_the_axis_under_drift() {
    let (mission, pattern) = mission();
    let view = WorldView::new(&scenario(&mission), VideoSettings::default());
    let cfg = ApproachConfig::default();
    let mut checked = 0;
    for (i, from) in [
        Pose::new(0.3, -1.6, 0.8, -5.0),
        Pose::new(-0.4, -2.2, 0.9, 15.0),
        Pose::new(0.1, -1.2, 0.75, 6.0),
    ]
    .into_iter()
    .enumerate()
    {
        // Align: only the heading changes, to face the card squarely (yaw 0).
        let drift = Drift::new(&DriftSpec::default(), 50 + i as u64);
        let mut r = rig(&view, &mission, pattern, from, drift);
        let end = fly_to(&mut r, Target::Align, &cfg).unwrap();
        assert!(end.reached(), "{end:?} {:?}", r.notes);
        assert!(
            wrap_deg(r.pose.yaw_deg).abs() <= 3.0,
            "{:?} {:?}",
            r.pose,
            r.sent
        );
        assert!(
            r.pose.distance(&from) < 0.05,
            "a turn does not travel: {:?}",
            r.pose
        );
        assert!(r
            .sent
            .iter()
            .all(|c| c.starts_with("cw") || c.starts_with("ccw")));
        // Center, from the same start not facing the card squarely: the drone ends on the
        // card's axis (x = 0) at its height (camera at 0.85 m), the distance to its plane kept.
        let square = from;
        let drift = Drift::new(&DriftSpec::default(), 60 + i as u64);
        let mut r = rig(&view, &mission, pattern, square, drift);
        let end = fly_to(&mut r, Target::Center, &cfg).unwrap();
        assert!(end.reached(), "{end:?} {:?}", r.notes);
        let off = (r.pose.x - MARKER[0]).hypot(r.pose.z + 0.05 - MARKER[2]);
        assert!(off <= 0.05, "{off} {:?} {:?}", r.pose, r.sent);
        assert!((r.pose.y - square.y).abs() < 0.05, "{:?}", r.pose);
        assert!(r.sent.iter().all(|c| c.starts_with("go ")), "{:?}", r.sent);
        checked += 2;
    }
    assert_eq!(checked, 6);
}

/// The view shows what the pose gives: a sighting of a card whose size the mission knows
/// reaches `/api/state` with its distance and bearing, through the view's own observer and
/// HTTP server (a real client on loopback).
#[test]
fn the_view_shows_each_sightings_distance_and_bearing() {
    use hopdrone::pilot::{FlightConfig, Observer};
    use hopdrone::view::{About, View, ViewConfig};
    use std::sync::atomic::AtomicBool;
    use std::sync::Arc;
    let (mission, pattern) = mission();
    let world = WorldView::new(&scenario(&mission), VideoSettings::default());
    let from = Pose::new(-0.2, MARKER[1] - 2.0, 0.8, 0.0);
    let img = world.frame(&from, 0);
    let mut perception = Perception::new(&mission)
        .unwrap()
        .with_camera(Camera::tello());
    let out = perception.observe(&img);
    let truth = (0.2f64.powi(2) + 2.0f64.powi(2)).sqrt();
    let about = About::flight("test", &mission, &FlightConfig::default(), 15);
    let view = View::start(
        ViewConfig::at("127.0.0.1:0".parse().unwrap()),
        about,
        Arc::new(AtomicBool::new(false)),
    )
    .unwrap();
    let mut observer = view.observer();
    let frame = hopdrone::video::Frame {
        index: 7,
        image: img,
        arrived: std::time::Instant::now(),
    };
    observer.frame(&frame, &out);
    let agent: ureq::Agent = ureq::Agent::config_builder()
        .timeout_global(Some(Duration::from_secs(20)))
        .build()
        .into();
    let name = mission.patterns.patterns[pattern].name.clone();
    let mut seen = None;
    for _ in 0..100 {
        let body = agent
            .get(&format!("{}api/state", view.url()))
            .call()
            .unwrap()
            .body_mut()
            .read_to_string()
            .unwrap();
        let state: serde_json::Value = serde_json::from_str(&body).unwrap();
        if state["frame"]["frame"] == 7 {
            seen = Some(state["frame"]["sightings"].clone());
            break;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let sightings = seen.expect("the frame reaches /api/state");
    let card = sightings
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["name"] == name.as_str())
        .expect("the card is recognised on the page");
    let d = card["pose"]["distance_m"].as_f64().expect("a distance");
    let bearing = card["pose"]["bearing_deg"].as_f64().expect("a bearing");
    assert!((d - truth).abs() < 0.02 * truth, "{d} vs {truth}");
    // The card stands at x = 0 and the drone at x = -0.2: it is to the right.
    let want = 0.2f64.atan2(2.0).to_degrees();
    assert!((bearing - want).abs() < 1.0, "{bearing} vs {want}");
}

//! The simulator's drift: moves off as a real Tello's are, the true pose apart from the nominal
//! one in the status, the record and the telemetry, and a built-in course that still works with
//! it (127.0.0.1 only).

use std::time::Duration;

use hopdrone::pilot::Mission;
use hopdrone::tello::client::{Client, ClientConfig};
use hopdrone::tello::sim::drift::{Drift, DriftSpec, MoveError};
use hopdrone::tello::sim::pose::{path_for, wrap_deg, Pose};
use hopdrone::tello::sim::record::EventKind;
use hopdrone::tello::sim::video::{VideoSettings, WorldView};
use hopdrone::tello::sim::{FlownMove, Record, Scenario, SimConfig, Simulator};
use hopdrone::tello::state::{StateListener, StateListenerConfig};
use hopdrone::tello::Command;

/// A fast simulator that never auto-lands (a loaded machine may pause between two commands
/// longer than 15 simulated seconds), with state sent to `state_port`.
fn sim(scenario: Scenario, state_port: u16) -> Simulator {
    let mut cfg = SimConfig::for_tests(100.0, state_port);
    cfg.auto_land_after = Duration::from_secs(3600);
    Simulator::start(cfg, scenario).unwrap()
}

fn client(sim: &Simulator) -> Client {
    let mut cfg = ClientConfig::for_drone(sim.command_addr());
    cfg.bind = "127.0.0.1:0".parse().unwrap();
    cfg.keepalive = None;
    cfg.reply_timeout = Duration::from_secs(2);
    cfg.takeoff_land_timeout = Duration::from_secs(3);
    Client::connect(cfg).unwrap()
}

/// Sends every command and returns the record with the final poses.
fn fly(scenario: Scenario, commands: &[String]) -> Record {
    let s = sim(scenario, 9);
    let c = client(&s);
    c.enter_sdk_mode().unwrap();
    for t in commands {
        c.send_text(t).unwrap_or_else(|e| panic!("'{t}': {e}"));
    }
    drop(c);
    s.shutdown()
}

fn with_drift(drift: DriftSpec) -> Scenario {
    Scenario {
        drift,
        ..Scenario::builtin()
    }
}

fn texts(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

/// 200 moves of every kind the approach work uses: straight moves, `go` and turns.
fn two_hundred_moves() -> Vec<String> {
    // Each pair undoes the other, so dead reckoning ends where it started.
    let cycle = [
        "forward 50",
        "back 50",
        "cw 45",
        "left 40",
        "right 40",
        "ccw 45",
        "go 60 30 0 80",
        "go -60 -30 0 80",
        "up 30",
        "down 30",
    ];
    let mut v = texts(&["takeoff"]);
    v.extend((0..200).map(|i| cycle[i % cycle.len()].to_string()));
    v.push("land".into());
    v
}

/// What one move's errors were, measured from its poses alone: the move flown from its true
/// start against the move commanded from its nominal start. Scale and lateral are `None` for
/// turns, which fly no distance.
struct Measured {
    scale: Option<f64>,
    lateral: Option<f64>,
    yaw_deg: f64,
}

fn measure(m: &FlownMove) -> Measured {
    let t = m.from.body_move_to(&m.to);
    let n = m.nominal_from.body_move_to(&m.nominal_to);
    let yaw_deg = wrap_deg(t.turn_deg - n.turn_deg);
    let (scale, lateral) = if n.horizontal() > 0.01 {
        (
            Some(t.horizontal() / n.horizontal() - 1.0),
            Some(
                (n.forward * t.right - n.right * t.forward)
                    / (n.forward * t.forward + n.right * t.right),
            ),
        )
    } else if n.up.abs() > 0.01 {
        (Some(t.up / n.up - 1.0), Some(t.horizontal() / t.up.abs()))
    } else {
        (None, None)
    };
    Measured {
        scale,
        lateral,
        yaw_deg,
    }
}

fn mean_std(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    (
        m,
        (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt(),
    )
}

#[test]
fn two_hundred_moves_scatter_as_the_drift_settings_say() {
    let spec = DriftSpec::default();
    let rec = fly(with_drift(spec.clone()), &two_hundred_moves());
    let bias = rec.drift_bias().expect("the run's bias is recorded");
    let moves: Vec<FlownMove> = rec
        .moves()
        .into_iter()
        .filter(|m| m.command != "takeoff" && m.command != "land")
        .collect();
    assert_eq!(moves.len(), 200);
    assert!(moves.iter().all(|m| m.completed));
    let measured: Vec<Measured> = moves.iter().map(measure).collect();
    // The poses tell the same errors the simulator drew.
    for (m, e) in moves.iter().zip(&measured) {
        assert!((e.yaw_deg - m.error.yaw_deg).abs() < 1e-6, "{m:?}");
        if let Some(s) = e.scale {
            assert!((s - m.error.scale).abs() < 1e-6, "{m:?}");
        }
    }
    let noise_sigma = |bound: f64| (1.0 - spec.bias_share) * bound / 2.0 * 0.88;
    let horizontal =
        |m: &&FlownMove| !m.command.starts_with("up") && !m.command.starts_with("down");
    // 120 horizontal moves, 40 vertical and 40 turns.
    for (name, count, bound, bias, values) in [
        (
            "scale",
            160,
            spec.scale,
            bias.scale,
            measured
                .iter()
                .filter_map(|e| e.scale)
                .collect::<Vec<f64>>(),
        ),
        (
            "yaw",
            200,
            spec.yaw_deg,
            bias.yaw_deg,
            measured.iter().map(|e| e.yaw_deg).collect(),
        ),
        (
            "lateral",
            120,
            spec.lateral,
            bias.lateral,
            moves
                .iter()
                .zip(&measured)
                .filter(|(m, _)| horizontal(m))
                .filter_map(|(_, e)| e.lateral)
                .collect(),
        ),
    ] {
        let (mean, sd) = mean_std(&values);
        let sigma = noise_sigma(bound);
        let n = values.len();
        assert_eq!(n, count, "{name}: moves measured");
        assert!(
            (mean - bias).abs() < 3.0 * sigma / (n as f64).sqrt(),
            "{name}: mean {mean} vs the run's bias {bias} over {n} moves"
        );
        assert!(
            (sd / sigma - 1.0).abs() < 0.2,
            "{name}: spread {sd} vs {sigma} over {n} moves"
        );
        assert!(
            values.iter().all(|v| v.abs() <= bound + 1e-9),
            "{name}: a move past ±{bound}"
        );
        assert!(bias.abs() <= spec.bias_share * bound);
    }
    // Vertical moves drift sideways too, by at most `lateral` per metre.
    let vertical: Vec<f64> = moves
        .iter()
        .zip(&measured)
        .filter(|(m, _)| !horizontal(m))
        .filter_map(|(_, e)| e.lateral)
        .collect();
    assert_eq!(vertical.len(), 40);
    assert!(vertical.iter().all(|l| *l <= spec.lateral + 1e-9));
    // Dead reckoning never sees any of it: the nominal pose is the exact sum of the commands.
    let (end, nominal) = rec.final_poses().unwrap();
    assert!(nominal.distance(&Pose::default()) < 1e-9, "{nominal:?}");
    assert!(end.distance(&nominal) > 0.01, "drift added up: {end:?}");
}

/// Every command flown exactly from the start: what dead reckoning says.
fn exact_poses(commands: &[String], start: Pose, takeoff_height_m: f64) -> Vec<Pose> {
    let mut pose = start;
    let mut out = Vec::new();
    for t in commands {
        let c: Command = t.parse().unwrap();
        if let Some(p) = path_for(&c, pose, takeoff_height_m) {
            pose = p.end().wrapped();
            out.push(pose);
        }
    }
    out
}

fn close(a: &Pose, b: &Pose) -> bool {
    a.distance(b) < 1e-9 && wrap_deg(a.yaw_deg - b.yaw_deg).abs() < 1e-9
}

#[test]
fn drift_off_flies_every_move_exactly() {
    let commands = texts(&[
        "takeoff",
        "forward 100",
        "cw 90",
        "go 50 -40 30 60",
        "ccw 135",
        "curve 60 60 0 120 0 0 40",
        "left 20",
        "flip b",
        "land",
    ]);
    let sc = Scenario::builtin();
    let expected = exact_poses(&commands, sc.drone.start, sc.drone.takeoff_height_m);
    assert_eq!(expected.len(), commands.len());
    let off = Scenario::from_toml_str("[drift]\nenabled = false\n").unwrap();
    let zeros =
        Scenario::from_toml_str("[drift]\nscale = 0\nyaw_deg = 0\nlateral = 0\nhover_m = 0\n")
            .unwrap();
    for (name, scenario) in [("enabled = false", off), ("all zeros", zeros)] {
        assert!(scenario.drift.is_off(), "{name}");
        let rec = fly(scenario, &commands);
        assert_eq!(rec.drift_bias(), None, "{name}");
        let moves = rec.moves();
        assert_eq!(moves.len(), expected.len(), "{name}");
        for (m, e) in moves.iter().zip(&expected) {
            assert!(
                close(&m.to, e),
                "{name}: {} to {:?}, not {e:?}",
                m.command,
                m.to
            );
            assert!(close(&m.nominal_to, e), "{name}: {}", m.command);
            assert_eq!(m.error, MoveError::default());
        }
        let (end, nominal) = rec.final_poses().unwrap();
        assert!(close(&end, &nominal) && close(&end, expected.last().unwrap()));
    }
}

#[test]
fn the_record_and_status_hold_true_and_nominal_poses_after_every_move_and_at_the_end() {
    let commands = texts(&[
        "takeoff",
        "forward 100",
        "cw 90",
        "go 50 50 0 50",
        "ccw 30",
        "land",
    ]);
    let sc = Scenario::builtin();
    let expected = exact_poses(&commands, sc.drone.start, sc.drone.takeoff_height_m);
    let s = sim(sc, 9);
    let c = client(&s);
    c.enter_sdk_mode().unwrap();
    let mut apart = 0;
    for t in &commands {
        c.send_text(t).unwrap();
        let st = s.status();
        // Two reads, two instants: a hovering drone wanders between them (never beyond the
        // hover bound); the nominal pose does not move while no command runs.
        assert!(st.pose.distance(&s.true_pose()) <= sc_hover() + 1e-9);
        assert!(close(&st.nominal, &s.nominal_pose()));
        if st.pose.distance(&st.nominal) > 1e-3
            || wrap_deg(st.pose.yaw_deg - st.nominal.yaw_deg).abs() > 0.01
        {
            apart += 1;
        }
    }
    assert!(
        apart >= 4,
        "the true pose parted from the nominal one: {apart} of 6"
    );
    let live = s.status();
    drop(c);
    let rec = s.shutdown();
    let moves = rec.moves();
    assert_eq!(moves.len(), 6);
    for (i, (m, e)) in moves.iter().zip(&expected).enumerate() {
        assert_eq!(m.command, commands[i]);
        assert!(
            close(&m.nominal_to, e),
            "{}: nominal {:?} vs {e:?}",
            m.command,
            m.nominal_to
        );
        // Each move starts where the one before ended, nominally; really, hovering moved it.
        if i > 0 {
            assert!(close(&m.nominal_from, &moves[i - 1].nominal_to));
            assert!(m.from.distance(&moves[i - 1].to) <= sc_hover() + 1e-9);
        }
    }
    // Straight moves and turns drew errors; takeoff and landing are flown exactly.
    assert_eq!(moves[0].error, MoveError::default());
    assert_eq!(moves[5].error, MoveError::default());
    assert!(moves[1..5].iter().all(|m| m.error != MoveError::default()));
    assert_eq!(rec.poses().len(), 6);
    assert_eq!(rec.nominal_poses().len(), 6);
    // The end of the run: on the ground, where it really is and where it should be.
    let finished = rec.events.last().unwrap();
    let EventKind::Finished { pose, nominal } = &finished.kind else {
        panic!("the record ends with the final poses: {finished:?}");
    };
    assert_eq!((pose.z, nominal.z), (0.0, 0.0));
    assert!(close(nominal, expected.last().unwrap()));
    assert!(
        pose.distance(&live.pose) < 1e-9,
        "landed: nothing moves after"
    );
    assert_eq!(rec.final_poses(), Some((*pose, *nominal)));
    let json = rec.to_json();
    for key in [
        "\"nominal\"",
        "\"nominal_from\"",
        "\"finished\"",
        "\"drift_bias\"",
        "\"error\"",
    ] {
        assert!(json.contains(key), "{key} in the JSON record");
    }
}

fn sc_hover() -> f64 {
    DriftSpec::default().hover_m
}

#[test]
fn the_same_seed_flies_the_same_run() {
    let commands = two_hundred_moves()[..40].to_vec();
    let errors = |rec: &Record| rec.moves().iter().map(|m| m.error).collect::<Vec<_>>();
    // Without the hover wander (which depends on how long each pause lasts) every pose repeats.
    let still = DriftSpec {
        hover_m: 0.0,
        ..DriftSpec::default()
    };
    let a = fly(with_drift(still.clone()), &commands);
    let b = fly(with_drift(still), &commands);
    assert_eq!(a.poses().len(), 40);
    assert_eq!(a.poses(), b.poses());
    assert_eq!(a.nominal_poses(), b.nominal_poses());
    assert_eq!(errors(&a), errors(&b));
    // With it, each move's errors still repeat.
    let a = fly(Scenario::builtin(), &commands);
    let b = fly(Scenario::builtin(), &commands);
    assert_eq!(errors(&a), errors(&b));
    assert_eq!(a.drift_bias(), b.drift_bias());
    // Another seed, another run.
    let other = Scenario {
        seed: 2,
        ..Scenario::builtin()
    };
    let c = fly(other, &commands);
    assert_ne!(errors(&a), errors(&c));
    // The draws are those of the public model: a run can be replayed offline.
    let sc = Scenario::builtin();
    let mut d = Drift::new(&sc.drift, sc.seed);
    let offline: Vec<MoveError> = commands[1..].iter().map(|_| d.next_move()).collect();
    assert_eq!(errors(&a)[1..], offline[..]);
}

#[test]
fn telemetry_reports_the_drones_belief_and_the_range_sensor_the_truth() {
    let l = StateListener::start(StateListenerConfig {
        bind: "127.0.0.1:0".parse().unwrap(),
        from_ip: Some("127.0.0.1".parse().unwrap()),
        stale_after: Duration::from_millis(500),
    })
    .unwrap();
    let mut cfg = SimConfig::for_tests(10.0, l.local_addr().port());
    cfg.auto_land_after = Duration::from_secs(3600);
    // All bias: every move off by the same; a seed whose bias makes up 50 miss by over 1 cm.
    let spec = DriftSpec {
        bias_share: 1.0,
        hover_m: 0.0,
        ..DriftSpec::default()
    };
    let seed = (1..)
        .find(|&s| Drift::new(&spec, s).bias().scale.abs() > 0.02)
        .unwrap();
    let sc = Scenario {
        seed,
        ..with_drift(spec)
    };
    let s = Simulator::start(cfg, sc).unwrap();
    let c = client(&s);
    c.enter_sdk_mode().unwrap();
    c.takeoff().unwrap();
    c.send_text("cw 90").unwrap();
    c.send_text("up 50").unwrap();
    let truth = s.true_pose();
    let after = std::time::Instant::now();
    std::thread::sleep(Duration::from_millis(50));
    let st = l
        .wait_newer(Some(after), Duration::from_secs(1))
        .unwrap()
        .state;
    // Height and heading as the drone believes them: what was commanded.
    assert_eq!(st.h, Some(130), "{st:?}");
    assert_eq!(st.yaw, Some(90), "{st:?}");
    // The time-of-flight sensor measures where it really is.
    let tof = st.tof.unwrap();
    assert_eq!(tof, (truth.z * 100.0).round() as i32, "{st:?} vs {truth:?}");
    assert_ne!(tof, 130, "{truth:?}");
    c.land().unwrap();
}

/// The pose where each card of the built-in course is read, flying the default mission with
/// one error per move, and that card's smallest distance (px) from the image edge there (−1
/// when it is not wholly in view).
fn card_margins(
    scenario: &Scenario,
    view: &WorldView,
    mission: &Mission,
    errors: &mut dyn FnMut() -> MoveError,
) -> Vec<(String, f32)> {
    let (w, h) = (960.0f32, 720.0f32);
    let mut pose = scenario.drone.start;
    let mut done: Vec<Command> = Vec::new();
    let mut out = Vec::new();
    for b in mission.bindings.iter().filter(|b| !b.commands.is_empty()) {
        let shown: Vec<bool> = scenario.markers.iter().map(|m| m.shown(&done)).collect();
        let truths = view.scene_shown(&pose, 0, &shown).truths();
        let margin = match truths.as_slice() {
            [t] if t.visible => t
                .corners
                .iter()
                .map(|c| c.x.min(w - c.x).min(c.y).min(h - c.y))
                .fold(f32::INFINITY, f32::min),
            _ => -1.0,
        };
        out.push((b.name.clone(), margin));
        // The default mission holds SDK commands only.
        for c in b.commands.iter().filter_map(|a| a.command()) {
            if let Some(path) = path_for(c, pose, scenario.drone.takeoff_height_m) {
                pose = match c {
                    Command::Takeoff | Command::Land => path.end(),
                    _ => errors().apply(&path).end(),
                };
            }
            done.push(c.clone());
        }
    }
    out
}

/// The built-in course puts each card 1 m ahead of where its step starts. With drift on, the
/// drone is not quite there: every card must still be wholly in view, well inside the frame,
/// over many seeded flights and when the run's bias is as bad as it gets in every direction.
/// Only every move's error at its bound at once (no real flight) takes the last cards out.
#[test]
fn the_builtin_course_keeps_each_card_in_view_under_drift() {
    let mission = Mission::builtin();
    let sc = Scenario::builtin();
    let view = WorldView::new(&sc, VideoSettings::default());
    const MARGIN_PX: f32 = 60.0;
    let mut checked = 0;
    let mut worst = (f32::INFINITY, String::new());
    let mut check = |label: &str, margins: Vec<(String, f32)>| {
        assert_eq!(margins.len(), 7);
        for (card, m) in margins {
            assert!(
                m >= MARGIN_PX,
                "{label}: card '{card}' {m} px from the edge"
            );
            if m < worst.0 {
                worst = (m, format!("card '{card}', {label}"));
            }
            checked += 1;
        }
    };
    for seed in 0..150 {
        let mut d = Drift::new(&sc.drift, seed);
        check(
            &format!("seed {seed}"),
            card_margins(&sc, &view, &mission, &mut || d.next_move()),
        );
    }
    // The worst bias (each component at ± its bound), with the per-move noise on top.
    let spec = &sc.drift;
    let b = spec.bias_share;
    let noise = DriftSpec {
        scale: (1.0 - b) * spec.scale,
        yaw_deg: (1.0 - b) * spec.yaw_deg,
        lateral: (1.0 - b) * spec.lateral,
        bias_share: 0.0,
        ..spec.clone()
    };
    for signs in 0..8 {
        let sign = |bit: u32| if signs & (1 << bit) == 0 { -1.0 } else { 1.0 };
        let bias = MoveError {
            scale: sign(0) * b * spec.scale,
            yaw_deg: sign(1) * b * spec.yaw_deg,
            lateral: sign(2) * b * spec.lateral,
        };
        for seed in 0..100 {
            let mut d = Drift::new(&noise, seed);
            let mut errors = || {
                let n = d.next_move();
                MoveError {
                    scale: bias.scale + n.scale,
                    yaw_deg: bias.yaw_deg + n.yaw_deg,
                    lateral: bias.lateral + n.lateral,
                }
            };
            check(
                &format!("bias {bias:?}, seed {seed}"),
                card_margins(&sc, &view, &mission, &mut errors),
            );
        }
    }
    assert_eq!(checked, (150 + 8 * 100) * 7);
    println!(
        "{checked} card views; the closest to the edge: {:.0} px ({})",
        worst.0, worst.1
    );
}

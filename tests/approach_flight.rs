//! The `course` mission flown end to end on loopback (127.0.0.1 only): the simulator streams
//! H.264 of its camera with drift on, the pilot reads the cards' poses from that video and
//! flies `approach 80` at each of them through the sequence runner. The end is measured on the
//! simulator's true pose.

mod common_cli;
use common_cli::*;

use std::sync::atomic::{AtomicBool, Ordering};

use hopdrone::camera::Camera;
use hopdrone::pilot::{Event, FlightConfig, FlightReport, Mission, Outcome};
use hopdrone::rig::demo::{Demo, DemoConfig};
use hopdrone::tello::sim::pose::wrap_deg;
use hopdrone::tello::sim::{Record, Scenario};

/// Flies `mission` over the course; `cancel_on` cancels the flight (as Ctrl-C does) at the first
/// event it accepts.
fn fly(
    mission: &Mission,
    cancel_on: Option<fn(&Event) -> bool>,
) -> (FlightReport, bool, Record, Vec<Event>) {
    let mut scenario = Scenario::course();
    Demo::resolve(mission, &mut scenario).unwrap();
    let demo = Demo::start(
        scenario,
        &DemoConfig {
            time_scale: 4.0,
            fps: 15,
            ..DemoConfig::default()
        },
    )
    .unwrap();
    let cancel = AtomicBool::new(false);
    let mut events = Vec::new();
    let config = FlightConfig {
        camera: Camera::tello(),
        ..FlightConfig::default()
    };
    let report = demo
        .link
        .fly(mission, &cancel, &config, &mut |e: &Event| {
            if cancel_on.is_some_and(|f| f(e)) {
                cancel.store(true, Ordering::SeqCst);
            }
            events.push(e.clone());
        })
        .unwrap();
    let (landed, record) = demo.finish();
    (report, landed, record, events)
}

fn notes(events: &[Event]) -> Vec<String> {
    events
        .iter()
        .filter_map(|e| match e {
            Event::Approach { text } => Some(text.clone()),
            _ => None,
        })
        .collect()
}

#[test]
fn the_course_flown_by_approach_lands_within_5_cm_and_3_degrees_of_its_end() {
    let mission = Mission::course();
    let (report, landed, record, events) = fly(&mission, None);
    let notes = notes(&events);
    assert_eq!(report.outcome, Outcome::Landed, "{notes:#?}");
    assert!(landed);
    let fired: Vec<&str> = report.fired.iter().map(|(_, n)| n.as_str()).collect();
    assert_eq!(fired, ["takeoff", "card-1", "card-2", "card-3", "land"]);
    // Four approaches, each reached.
    let reached = notes.iter().filter(|n| n.contains("reached")).count();
    assert_eq!(reached, 4, "{notes:#?}");
    assert!(notes.iter().all(|n| !n.contains("hovering")), "{notes:#?}");
    // The moves were measured, not blind: `go` commands, each one the simulator accepted.
    let flown = record.motion_commands();
    assert!(
        flown.iter().filter(|c| c.starts_with("go ")).count() >= 4,
        "{flown:?}"
    );
    let (end, _) = record.final_poses().unwrap();
    let want = Scenario::course_end();
    let off = (end.x - want.x).hypot(end.y - want.y);
    let yaw = wrap_deg(end.yaw_deg - want.yaw_deg).abs();
    assert!(
        off <= 0.05 && yaw <= 3.0,
        "ended {off:.3} m, {yaw:.1}° off: {flown:?}"
    );
    // The drift was on: the commands alone would put the drone somewhere else.
    assert!(
        record
            .events
            .iter()
            .any(|e| matches!(e.kind, hopdrone::tello::sim::EventKind::DriftBias { .. })),
        "drift on"
    );
}

#[test]
fn ctrl_c_during_an_approach_lands_the_drone() {
    let mission = Mission::course();
    // Cancel as soon as the first approach has measured and decided its move.
    let (report, landed, record, events) = fly(
        &mission,
        Some(|e| matches!(e, Event::Approach { text } if text.contains(" off: "))),
    );
    assert_eq!(report.outcome, Outcome::Cancelled, "{:?}", notes(&events));
    assert!(landed, "on the ground");
    let flown = record.motion_commands();
    assert_eq!(flown.last().map(String::as_str), Some("land"), "{flown:?}");
    // Nothing after card-1's approach began: no turn to card 2, no second card.
    assert!(!flown.iter().any(|c| c == "cw 90"), "{flown:?}");
    let landing = events
        .iter()
        .position(|e| matches!(e, Event::Landing { .. }))
        .expect("the safety landing ran");
    assert!(
        !events[landing..]
            .iter()
            .any(|e| matches!(e, Event::Sent { command } if command.starts_with("go "))),
        "no move after the landing began"
    );
}

#[test]
fn demo_mission_course_compares_blind_moves_with_approach() {
    let text = run_ok(hopdrone().args(["demo", "--mission", "course", "--time-scale", "4"]));
    // Both runs completed, then the comparison: each line says where it ended, where it
    // should be and how far off.
    assert_eq!(
        text.matches("mission completed and landed").count(),
        2,
        "{text}"
    );
    for label in ["blind moves: ended at", "approach: ended at"] {
        let line = text
            .lines()
            .find(|l| l.contains(label))
            .unwrap_or_else(|| panic!("no '{label}' in {text}"));
        assert!(
            line.contains("should be at x 0.00 y 0.00 yaw -90°"),
            "{line}"
        );
        assert!(line.ends_with("off"), "{line}");
    }
    assert!(text.contains("approach ended"), "{text}");
    // The built-in missions are listed by name, actions as text.
    let show = hopdrone()
        .args(["mission", "show", "course", "--json"])
        .output()
        .unwrap();
    let j: serde_json::Value = serde_json::from_slice(&show.stdout).unwrap();
    assert_eq!(j["patterns"][1]["commands"][0], "approach 80");
    assert_eq!(j["patterns"][1]["marker_size"], 0.2);
    let bad = hopdrone()
        .args(["mission", "show", "no-such-mission"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(
        !bad.status.success() && err.contains("built-in: default, course"),
        "{err}"
    );
}

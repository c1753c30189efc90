//! The flight loop's health checks and holds: when a take-off or a move may go.

use super::*;

fn healthy() -> Health {
    Health {
        state_age: Some(Duration::from_millis(100)),
        battery: Some(80),
        min_battery: 15,
        frame_gap: Some(Duration::from_millis(33)),
        max_state_age: Duration::from_secs(1),
        max_frame_gap: Duration::from_secs(1),
    }
}

#[test]
fn moves_wait_for_takeoff_and_takeoff_waits_for_the_ground() {
    let h = healthy();
    let fwd = [Action::Send(Command::Move(
        crate::tello::Direction::Forward,
        60,
    ))];
    assert!(hold_reason(&fwd, false, &h).is_some());
    assert!(hold_reason(&fwd, true, &h).is_none());
    assert!(hold_reason(&[Action::Send(Command::Takeoff)], true, &h).is_some());
    assert!(hold_reason(&[Action::Send(Command::Takeoff)], false, &h).is_none());
    assert!(hold_reason(&[], false, &h).is_none());
    let read = [Action::Send(Command::Read(crate::tello::Query::Battery))];
    // Guided actions move: they wait for take-off too.
    assert!(hold_reason(&[Action::Approach(80)], false, &h).is_some());
    assert!(hold_reason(&[Action::Align], true, &h).is_none());
    assert!(hold_reason(&read, false, &h).is_none());
}

#[test]
fn takeoff_needs_fresh_telemetry_a_known_battery_and_video() {
    let t = [Action::Send(Command::Takeoff)];
    let why = |h: Health| hold_reason(&t, false, &h);
    let mut checked = 0;
    for (h, want) in [
        (
            Health {
                state_age: None,
                ..healthy()
            },
            "no telemetry",
        ),
        (
            Health {
                state_age: Some(Duration::from_millis(1001)),
                ..healthy()
            },
            "telemetry 1.0 s old",
        ),
        (
            Health {
                battery: None,
                ..healthy()
            },
            "battery unknown",
        ),
        (
            Health {
                battery: Some(14),
                ..healthy()
            },
            "below the 15 %",
        ),
        (
            Health {
                frame_gap: None,
                ..healthy()
            },
            "video not arriving",
        ),
        (
            Health {
                frame_gap: Some(Duration::from_millis(1500)),
                ..healthy()
            },
            "video not arriving",
        ),
    ] {
        let w = why(h).unwrap_or_default();
        assert!(w.contains(want), "{want}: {w:?}");
        checked += 1;
    }
    assert_eq!(checked, 6);
    // Exactly at the limit is allowed, as is telemetry 1 s old.
    assert_eq!(
        why(Health {
            battery: Some(15),
            ..healthy()
        }),
        None
    );
    assert_eq!(
        why(Health {
            state_age: Some(Duration::from_secs(1)),
            ..healthy()
        }),
        None
    );
}

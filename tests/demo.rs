//! End to end on loopback (127.0.0.1 only): the simulator streams real H.264 of what its camera
//! sees, the pilot decodes it, reads the markers, and flies the mission against the simulator.

use std::sync::atomic::AtomicBool;
use std::time::Duration;

use hopdrone::grid::BitGrid;
use hopdrone::pilot::{Event, FlightConfig, FlightReport, Mission, Outcome};
use hopdrone::rig::demo::{expected_commands, Demo, DemoConfig};
use hopdrone::tello::sim::scenario::{BackgroundSpec, MarkerSpec};
use hopdrone::tello::sim::{Record, Scenario};
use rand::{Rng, SeedableRng};

fn config() -> DemoConfig {
    DemoConfig {
        time_scale: 4.0,
        fps: 15,
        ..DemoConfig::default()
    }
}

/// Flies `mission` in `scenario`; with `limit`, cancels after that long (for runs that should
/// never take off or finish).
fn run(
    mission: &Mission,
    mut scenario: Scenario,
    limit: Option<Duration>,
) -> (FlightReport, bool, Record, Vec<Event>) {
    Demo::resolve(mission, &mut scenario).unwrap();
    let demo = Demo::start(scenario, &config()).unwrap();
    let cancel = AtomicBool::new(false);
    let mut events = Vec::new();
    let report = std::thread::scope(|s| {
        if let Some(limit) = limit {
            let cancel = &cancel;
            s.spawn(move || {
                std::thread::sleep(limit);
                cancel.store(true, std::sync::atomic::Ordering::SeqCst);
            });
        }
        demo.link
            .fly(
                mission,
                &cancel,
                &FlightConfig::default(),
                &mut |e: &Event| events.push(e.clone()),
            )
            .unwrap()
    });
    let (landed, record) = demo.finish();
    (report, landed, record, events)
}

#[test]
fn the_demo_mission_completes_with_each_command_once() {
    let mission = Mission::builtin();
    let (report, landed, record, _) = run(&mission, Scenario::builtin(), None);
    assert_eq!(report.outcome, Outcome::Landed, "fired {:?}", report.fired);
    assert!(landed);
    assert_eq!(record.motion_commands(), expected_commands(&mission));
    let fired: Vec<&str> = report.fired.iter().map(|(_, n)| n.as_str()).collect();
    assert_eq!(
        fired,
        [
            "takeoff",
            "forward",
            "go-over",
            "turn",
            "go-around",
            "flip",
            "land"
        ]
    );
    assert!(!report.latencies.is_empty());
}

#[test]
fn loss_and_delayed_replies_still_complete_and_nothing_is_sent_twice() {
    let mission = Mission::builtin();
    let mut scenario = Scenario::builtin();
    // Video and telemetry lose 2 % of their datagrams. Not 5 %: a lost datagram spoils the
    // pictures up to the next IDR, and with pictures of ~7 datagrams and key frames of ~20 in
    // flight, 5 % left a third of the pictures decodable and, now and then on a loaded machine,
    // three key frames in a row broken: 3 s without a picture, and the pilot rightly landed
    // (`FlightConfig::video_timeout`) before the mission was done. Heavier loss is `bench
    // chaos`'s, which asserts the landing, not the mission.
    scenario.faults.loss = 0.02;
    scenario.faults.reply_delay_rate = 0.3;
    scenario.faults.reply_delay_ms = 300;
    let (report, landed, record, _) = run(&mission, scenario, None);
    assert_eq!(report.outcome, Outcome::Landed, "fired {:?}", report.fired);
    assert!(landed);
    // Exactly the mission, in order: a lost or late reply never makes a move go out twice.
    assert_eq!(record.motion_commands(), expected_commands(&mission));
}

#[test]
fn the_television_distractor_fires_nothing() {
    let mission = Mission::builtin();
    let mut scenario = Scenario::builtin();
    scenario.background = BackgroundSpec::TvDistractor;
    scenario.markers.clear();
    let (report, _, record, events) = run(&mission, scenario, Some(Duration::from_secs(3)));
    assert_eq!(report.outcome, Outcome::Cancelled);
    assert!(report.frames > 20, "video flowed: {} frames", report.frames);
    assert!(report.fired.is_empty(), "{:?}", report.fired);
    assert!(!events.iter().any(|e| matches!(e, Event::Recognized { .. })));
    assert!(record.motion_commands().is_empty());
}

#[test]
fn an_unknown_pattern_fires_nothing() {
    let mission = Mission::builtin();
    let mut scenario = Scenario::builtin();
    // A marker whose bits are no pattern of the mission, where the takeoff card would be.
    let mut card: MarkerSpec = scenario.markers[0].clone();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let bits = (0..100).map(|_| rng.random::<bool>()).collect();
    let stranger = BitGrid::new(mission.patterns.size, bits).unwrap();
    let nearest = mission
        .patterns
        .patterns
        .iter()
        .flat_map(|p| (0..4).map(move |k| p.grid.rotated(k)))
        .filter_map(|g| g.hamming(&stranger))
        .min()
        .unwrap();
    assert!(
        nearest >= 30,
        "the stranger is far from every pattern: {nearest}"
    );
    card.name = "stranger".into();
    card.bits = Some(stranger.to_bit_string());
    card.rows = Some(10);
    card.cols = Some(10);
    card.hide_after = None;
    scenario.markers = vec![card];
    let (report, _, record, events) = run(&mission, scenario, Some(Duration::from_secs(3)));
    assert!(report.frames > 20);
    assert!(report.fired.is_empty(), "{:?}", report.fired);
    assert!(
        events.iter().any(|e| matches!(e, Event::Rejected { .. })),
        "the stranger was read and rejected"
    );
    assert!(record.motion_commands().is_empty());
}

/// The observer hook the browser view builds on: every telemetry packet reaches it once, in
/// arrival order, with the simulator's battery and height.
#[test]
fn observers_see_each_telemetry_packet_once_in_order() {
    use hopdrone::pilot::Observer;
    use hopdrone::tello::state::TimedState;
    struct Telemetry(Vec<TimedState>, usize);
    impl Observer for Telemetry {
        fn event(&mut self, _e: &Event) {
            self.1 += 1;
        }
        fn telemetry(&mut self, s: &TimedState) {
            self.0.push(s.clone());
        }
    }
    let mission = Mission::builtin();
    let mut scenario = Scenario::builtin();
    Demo::resolve(&mission, &mut scenario).unwrap();
    let demo = Demo::start(scenario, &config()).unwrap();
    let cancel = AtomicBool::new(false);
    let mut obs = Telemetry(Vec::new(), 0);
    let report = demo
        .link
        .fly(&mission, &cancel, &FlightConfig::default(), &mut obs)
        .unwrap();
    let (landed, _) = demo.finish();
    assert_eq!(report.outcome, Outcome::Landed);
    assert!(landed);
    assert!(obs.1 > 0, "events reached the observer too");
    // The simulator sends state at 10 Hz; a flight of several seconds gives dozens.
    assert!(obs.0.len() >= 20, "only {} telemetry packets", obs.0.len());
    for w in obs.0.windows(2) {
        assert!(w[0].arrived < w[1].arrived, "each packet once, in order");
    }
    assert!(
        obs.0.iter().any(|t| t.state.h.unwrap_or(0) > 0),
        "airborne packets seen"
    );
    assert!(obs.0.iter().all(|t| t.state.bat.is_some()));
}

/// Reply drops on moves really tempt a re-send: the client never re-sends a move, notices the
/// missing reply from the telemetry, and lands. Nothing flies twice.
#[test]
fn dropped_move_replies_never_make_a_move_fly_twice() {
    let mission = Mission::builtin();
    let mut scenario = Scenario::builtin();
    scenario.faults.reply_drop = 0.35;
    scenario.seed = 5;
    Demo::resolve(&mission, &mut scenario).unwrap();
    let cfg = DemoConfig {
        client: Some(hopdrone::rig::chaos::client_config(4.0)),
        ..config()
    };
    let demo = Demo::start(scenario, &cfg).unwrap();
    let cancel = AtomicBool::new(false);
    let report = demo
        .link
        .fly(
            &mission,
            &cancel,
            &FlightConfig::default(),
            &mut |_: &Event| {},
        )
        .unwrap();
    let (landed, record) = demo.finish();
    assert!(landed, "{:?}", report.outcome);
    assert!(!report.outcome.landing_failed());
    // A move's reply was dropped: its motion finished and the "ok" was thrown away.
    let mut dropped_move_replies = 0;
    for w in record.events.windows(2) {
        if let (
            hopdrone::tello::sim::EventKind::MotionDone {
                command,
                completed: true,
                ..
            },
            hopdrone::tello::sim::EventKind::ReplyDropped { .. },
        ) = (&w[0].kind, &w[1].kind)
        {
            if command != "takeoff" && !command.starts_with("land") {
                dropped_move_replies += 1;
            }
        }
    }
    assert!(
        dropped_move_replies >= 1,
        "no move reply was dropped: {:?}",
        record.replies()
    );
    // Every command the mission holds went out at most as often as the mission holds it.
    let expected = expected_commands(&mission);
    let flown = record.motion_commands();
    for c in &flown {
        if c == "stop" || c == "land" {
            continue;
        }
        let allowed = expected.iter().filter(|e| *e == c).count();
        let sent = flown.iter().filter(|f| *f == c).count();
        assert!(
            sent <= allowed,
            "'{c}' sent {sent} times for {allowed}: {flown:?}"
        );
    }
    assert!(flown.len() >= 2, "it flew: {flown:?}");
}

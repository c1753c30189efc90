//! The flight loop's safety paths against the simulator on loopback (127.0.0.1 only): lost
//! video, Ctrl-C, a command error and low battery each end in a landing; moves wait for take-off.
//!
//! Frames are fed straight into the newest-frame slot here (the camera "shows" a chosen marker),
//! so these tests exercise the loop's decisions without the cost of H.264; the end-to-end tests
//! with real video are in `tests/demo.rs`.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use glam::Vec2;
use hopdrone::pilot::{fly, Event, FlightConfig, FlightReport, InjectPanic, Mission, Outcome};
use hopdrone::render::scene::{MarkerPlacement, Scene};
use hopdrone::tello::sim::EventKind;
use hopdrone::tello::sim::{Scenario, SimConfig, Simulator};
use hopdrone::tello::{Client, ClientConfig, StateListener, StateListenerConfig};
use hopdrone::video::latest::Latest;
use hopdrone::video::source::Frame;

const SCALE: f64 = 5.0;

/// What the fake camera shows: a marker image, or nothing (video dead).
type Screen = Arc<Mutex<Option<Arc<image::GrayImage>>>>;

fn marker_frame(mission: &Mission, name: &str) -> Arc<image::GrayImage> {
    let i = mission.patterns.index_of(name).unwrap();
    let grid = mission.patterns.patterns[i].grid.clone();
    Arc::new(
        Scene::new()
            .marker(MarkerPlacement::facing(
                grid,
                200.0,
                Vec2::new(480.0, 360.0),
                0.0,
            ))
            .noise(2.0)
            .seed(3)
            .render()
            .image,
    )
}

struct Rig {
    sim: Simulator,
    client: Client,
    state: StateListener,
    frames: Arc<Latest<Frame>>,
    screen: Screen,
    stop: Arc<AtomicBool>,
    feeder: Option<std::thread::JoinHandle<()>>,
}

impl Rig {
    fn new(scenario: Scenario) -> Rig {
        Rig::with(scenario, |_| {})
    }

    /// As `new`, with the client's settings changed by `tweak`.
    fn with(scenario: Scenario, tweak: impl FnOnce(&mut ClientConfig)) -> Rig {
        let state = StateListener::start(StateListenerConfig {
            bind: "127.0.0.1:0".parse().unwrap(),
            from_ip: Some("127.0.0.1".parse().unwrap()),
            ..Default::default()
        })
        .unwrap();
        let sim = Simulator::start(
            SimConfig::for_tests(SCALE, state.local_addr().port()),
            scenario,
        )
        .unwrap();
        let mut cfg = ClientConfig {
            drone: sim.command_addr(),
            bind: "127.0.0.1:0".parse().unwrap(),
            reply_timeout: Duration::from_secs(2),
            read_timeout: Duration::from_secs(1),
            takeoff_land_timeout: Duration::from_secs(4),
            motion_factor: 1.0,
            motion_margin: Duration::from_secs(2),
            assumed_speed_cm_s: 100,
            late_reply_grace: Duration::from_millis(100),
            keepalive: Some(Duration::from_millis(500)),
            // The drone's 5 s on the simulated clock.
            lost_move_after: Duration::from_secs_f64(5.0 / SCALE),
            land_retry_pause: Duration::from_millis(100),
            ..ClientConfig::default()
        };
        tweak(&mut cfg);
        let client = Client::connect(cfg).unwrap();
        let frames = Arc::new(Latest::new());
        let screen: Screen = Arc::new(Mutex::new(None));
        let stop = Arc::new(AtomicBool::new(false));
        let feeder = {
            let (frames, screen, stop) = (frames.clone(), screen.clone(), stop.clone());
            std::thread::spawn(move || {
                let mut index = 0;
                while !stop.load(Ordering::SeqCst) {
                    let shown = screen.lock().unwrap().clone();
                    if let Some(img) = shown {
                        frames.publish(Frame {
                            index,
                            image: (*img).clone(),
                            arrived: Instant::now(),
                        });
                        index += 1;
                    }
                    std::thread::sleep(Duration::from_millis(33));
                }
            })
        };
        Rig {
            sim,
            client,
            state,
            frames,
            screen,
            stop,
            feeder: Some(feeder),
        }
    }

    fn show(&self, img: Option<Arc<image::GrayImage>>) {
        *self.screen.lock().unwrap() = img;
    }

    fn config() -> FlightConfig {
        FlightConfig {
            video_timeout: Duration::from_millis(800),
            state_timeout: Duration::from_secs(2),
            startup_timeout: Duration::from_secs(5),
            ..FlightConfig::default()
        }
    }

    fn fly(
        &self,
        mission: &Mission,
        cancel: &AtomicBool,
        on_event: &mut dyn FnMut(&Event),
    ) -> FlightReport {
        self.fly_with(mission, cancel, &Rig::config(), &mut |e: &Event| {
            on_event(e)
        })
    }

    fn fly_with(
        &self,
        mission: &Mission,
        cancel: &AtomicBool,
        config: &FlightConfig,
        observer: &mut dyn hopdrone::pilot::Observer,
    ) -> FlightReport {
        fly(
            mission,
            &self.frames,
            &self.client,
            &self.state,
            cancel,
            config,
            observer,
        )
        .expect("flight starts")
    }
}

impl Drop for Rig {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::SeqCst);
        if let Some(t) = self.feeder.take() {
            let _ = t.join();
        }
    }
}

fn motion(rig: &Rig) -> Vec<String> {
    rig.sim.record().motion_commands()
}

#[test]
fn lost_video_in_flight_lands() {
    let mission = Mission::builtin();
    let rig = Rig::new(Scenario::builtin());
    rig.show(Some(marker_frame(&mission, "takeoff")));
    let screen = rig.screen.clone();
    let sim_flying = Arc::new(AtomicBool::new(false));
    let cancel = AtomicBool::new(false);
    let mut landing = None;
    let report = std::thread::scope(|s| {
        s.spawn(|| {
            // Cut the video once the drone is up.
            assert!(rig.sim.wait_until(Duration::from_secs(10), |st| st.flying));
            sim_flying.store(true, Ordering::SeqCst);
            *screen.lock().unwrap() = None;
        });
        rig.fly(&mission, &cancel, &mut |e| {
            if let Event::Landing { why } = e {
                landing = Some(why.clone());
            }
        })
    });
    assert!(sim_flying.load(Ordering::SeqCst));
    assert!(
        matches!(&report.outcome, Outcome::Aborted(w) if w.contains("no video")),
        "{:?}",
        report.outcome
    );
    assert!(landing.unwrap().contains("no video"));
    assert!(rig.sim.wait_until(Duration::from_secs(5), |st| !st.flying));
    let m = motion(&rig);
    assert_eq!(m.first().map(String::as_str), Some("takeoff"));
    assert!(m.contains(&"land".to_string()), "{m:?}");
    assert_eq!(m.iter().filter(|c| *c == "takeoff").count(), 1, "{m:?}");
}

#[test]
fn ctrl_c_in_flight_lands() {
    let mission = Mission::builtin();
    let rig = Rig::new(Scenario::builtin());
    rig.show(Some(marker_frame(&mission, "takeoff")));
    let cancel = AtomicBool::new(false);
    let report = std::thread::scope(|s| {
        s.spawn(|| {
            assert!(rig.sim.wait_until(Duration::from_secs(10), |st| st.flying));
            // Hover a little, as a user would before pressing Ctrl-C.
            std::thread::sleep(Duration::from_millis(300));
            cancel.store(true, Ordering::SeqCst);
        });
        rig.fly(&mission, &cancel, &mut |_| {})
    });
    assert_eq!(report.outcome, Outcome::Cancelled);
    assert!(rig.sim.wait_until(Duration::from_secs(5), |st| !st.flying));
    // The safety path sends `stop` (hover) before `land`.
    assert_eq!(motion(&rig), ["takeoff", "stop", "land"]);
}

#[test]
fn a_command_error_lands() {
    // 'forward' is bound to a descent the simulator refuses at take-off height.
    let mut mission = Mission::builtin();
    mission.bindings[1].commands = vec!["down 100".parse().unwrap()];
    let rig = Rig::new(Scenario::builtin());
    rig.show(Some(marker_frame(&mission, "takeoff")));
    let forward = marker_frame(&mission, "forward");
    let screen = rig.screen.clone();
    let cancel = AtomicBool::new(false);
    let report = std::thread::scope(|s| {
        s.spawn(|| {
            assert!(rig.sim.wait_until(Duration::from_secs(10), |st| st.flying));
            *screen.lock().unwrap() = Some(forward);
        });
        rig.fly(&mission, &cancel, &mut |_| {})
    });
    assert!(
        matches!(&report.outcome, Outcome::Aborted(w) if w.contains("command failed")),
        "{:?}",
        report.outcome
    );
    assert!(rig.sim.wait_until(Duration::from_secs(5), |st| !st.flying));
    let m = motion(&rig);
    assert_eq!(m.first().map(String::as_str), Some("takeoff"));
    assert_eq!(m.last().map(String::as_str), Some("land"), "{m:?}");
    assert_eq!(
        m.iter().filter(|c| *c == "down 100").count(),
        1,
        "never re-sent: {m:?}"
    );
}

#[test]
fn low_battery_in_flight_lands() {
    let mission = Mission::builtin();
    let rig = Rig::new(Scenario::builtin());
    rig.show(Some(marker_frame(&mission, "takeoff")));
    let cancel = AtomicBool::new(false);
    let report = std::thread::scope(|s| {
        s.spawn(|| {
            assert!(rig.sim.wait_until(Duration::from_secs(10), |st| st.flying));
            rig.sim.set_battery(9.0);
        });
        rig.fly(&mission, &cancel, &mut |_| {})
    });
    assert!(
        matches!(&report.outcome, Outcome::Aborted(w) if w.contains("battery")),
        "{:?}",
        report.outcome
    );
    assert!(rig.sim.wait_until(Duration::from_secs(5), |st| !st.flying));
    assert_eq!(motion(&rig).last().map(String::as_str), Some("land"));
}

#[test]
fn moves_seen_on_the_ground_wait_for_take_off() {
    let mission = Mission::builtin();
    let rig = Rig::new(Scenario::builtin());
    // The 'forward' marker alone, on the ground: held, never sent.
    rig.show(Some(marker_frame(&mission, "forward")));
    let cancel = AtomicBool::new(false);
    let mut held = 0;
    let report = std::thread::scope(|s| {
        s.spawn(|| {
            std::thread::sleep(Duration::from_millis(1500));
            cancel.store(true, Ordering::SeqCst);
        });
        rig.fly(&mission, &cancel, &mut |e| {
            if matches!(e, Event::Held { .. }) {
                held += 1;
            }
        })
    });
    assert_eq!(report.outcome, Outcome::Cancelled);
    assert!(held > 0, "the move was considered and held");
    assert!(report.fired.is_empty());
    assert!(motion(&rig).is_empty(), "{:?}", motion(&rig));
}

/// Waits for the drone to be up, then runs `then` (on the test's helper thread).
fn once_up(rig: &Rig, then: impl FnOnce()) {
    assert!(rig.sim.wait_until(Duration::from_secs(10), |st| st.flying));
    then();
}

/// Flies the takeoff card with `config` and `after_takeoff` run once the drone is up; returns
/// the report, the landing reasons seen and the motion commands the simulator received.
fn take_off_then(
    rig: &Rig,
    config: &FlightConfig,
    cancel: &AtomicBool,
    after_takeoff: impl FnOnce() + Send,
) -> (FlightReport, Vec<String>, Vec<String>) {
    let mission = Mission::builtin();
    rig.show(Some(marker_frame(&mission, "takeoff")));
    let mut landings = Vec::new();
    let report = std::thread::scope(|s| {
        s.spawn(|| once_up(rig, after_takeoff));
        rig.fly_with(&mission, cancel, config, &mut |e: &Event| {
            if let Event::Landing { why } = e {
                landings.push(why.clone());
            }
        })
    });
    assert!(
        rig.sim.wait_until(Duration::from_secs(5), |st| !st.flying),
        "landed"
    );
    (report, landings, motion(rig))
}

#[test]
fn lost_telemetry_in_flight_lands() {
    let mut scenario = Scenario::builtin();
    // Telemetry stops for good 8 s (simulated) into the run, after the take-off.
    scenario.faults.state_stalls = vec![[8.0, 1000.0]];
    let rig = Rig::new(scenario);
    let cancel = AtomicBool::new(false);
    let (report, landings, m) = take_off_then(&rig, &Rig::config(), &cancel, || {});
    assert!(
        matches!(&report.outcome, Outcome::Aborted(w) if w.contains("no telemetry")),
        "{:?}",
        report.outcome
    );
    assert_eq!(landings.len(), 1, "{landings:?}");
    assert_eq!(m.first().map(String::as_str), Some("takeoff"));
    assert_eq!(m.last().map(String::as_str), Some("land"), "{m:?}");
}

#[test]
fn the_airborne_limit_lands() {
    let rig = Rig::new(Scenario::builtin());
    let cancel = AtomicBool::new(false);
    let config = FlightConfig {
        max_airborne: Some(Duration::from_millis(1500)),
        ..Rig::config()
    };
    let t0 = Instant::now();
    let (report, landings, m) = take_off_then(&rig, &config, &cancel, || {});
    assert!(
        matches!(&report.outcome, Outcome::Aborted(w) if w.contains("airborne longer")),
        "{:?}",
        report.outcome
    );
    assert!(t0.elapsed() >= Duration::from_millis(1500));
    assert_eq!(landings.len(), 1);
    assert_eq!(m, ["takeoff", "stop", "land"]);
}

#[test]
fn a_refused_landing_is_retried_and_nothing_but_land_follows() {
    let mut scenario = Scenario::builtin();
    scenario.faults.refuse_land = 3;
    let rig = Rig::new(scenario);
    let cancel = AtomicBool::new(false);
    let (report, _, m) = take_off_then(&rig, &Rig::config(), &cancel, || {
        std::thread::sleep(Duration::from_millis(200));
        cancel.store(true, Ordering::SeqCst);
    });
    assert_eq!(report.outcome, Outcome::Cancelled);
    assert_eq!(m, ["takeoff", "stop", "land", "land", "land", "land"]);
    let rec = rig.sim.record();
    let refused = rec
        .events
        .iter()
        .filter(|e| matches!(e.kind, EventKind::LandRefused { .. }))
        .count();
    assert_eq!(refused, 3);
    assert!(rec.any(|k| matches!(k, EventKind::Landed { .. })));
    assert!(!rec.any(|k| matches!(k, EventKind::AutoLand { .. })));
    assert_eq!(rig.client.stats().land_attempts, 4);
}

#[test]
fn a_landing_that_keeps_failing_says_so_and_is_not_success() {
    let mut scenario = Scenario::builtin();
    scenario.faults.refuse_land = 1000;
    // Retry for 2 s, not 30: long enough for several attempts.
    let rig = Rig::with(scenario, |c| c.landing_retry_for = Duration::from_secs(2));
    let cancel = AtomicBool::new(false);
    let mission = Mission::builtin();
    rig.show(Some(marker_frame(&mission, "takeoff")));
    let report = std::thread::scope(|s| {
        s.spawn(|| {
            once_up(&rig, || {});
            cancel.store(true, Ordering::SeqCst);
        });
        rig.fly(&mission, &cancel, &mut |_| {})
    });
    let Outcome::LandingFailed { why, error } = &report.outcome else {
        panic!("{:?}", report.outcome)
    };
    assert_eq!(why, "cancelled");
    assert!(error.contains("landing failed after"), "{error}");
    assert!(report.outcome.landing_failed());
    assert!(report
        .outcome
        .to_string()
        .starts_with("LANDING FAILED — the drone may still be flying"));
    let lands = motion(&rig).iter().filter(|c| *c == "land").count();
    assert!(lands >= 3, "retried: {lands}");
    // A second landing does not start over: it reports the same failure at once.
    let t0 = Instant::now();
    assert!(rig.client.land_safely().is_err());
    assert!(t0.elapsed() < Duration::from_millis(200));
    assert!(rig.client.landing_failed());
    assert!(
        rig.sim.status().flying,
        "the simulator refused every landing"
    );
}

#[test]
fn sigterm_lands_like_ctrl_c() {
    let rig = Rig::new(Scenario::builtin());
    let cancel = hopdrone::pilot::flight::ctrl_c_flag().unwrap();
    cancel.store(false, Ordering::SeqCst);
    let (report, landings, m) = take_off_then(&rig, &Rig::config(), &cancel, || {
        std::thread::sleep(Duration::from_millis(200));
        // SAFETY: the handler is installed above; SIGTERM then only sets the flag.
        unsafe {
            libc::kill(libc::getpid(), libc::SIGTERM);
        }
    });
    assert_eq!(report.outcome, Outcome::Cancelled);
    assert_eq!(
        hopdrone::pilot::flight::landing_signal(),
        Some(libc::SIGTERM)
    );
    assert_eq!(landings, ["cancelled"]);
    assert_eq!(m, ["takeoff", "stop", "land"]);
}

#[test]
fn an_injected_panic_in_perception_lands() {
    let rig = Rig::new(Scenario::builtin());
    let cancel = AtomicBool::new(false);
    let config = FlightConfig {
        // Well after the take-off card fired (three frames) and the drone rose.
        inject_panic: Some(InjectPanic::Perception { frames: 120 }),
        ..Rig::config()
    };
    let (report, landings, m) = take_off_then(&rig, &config, &cancel, || {});
    assert!(
        matches!(&report.outcome, Outcome::Aborted(w) if w.contains("panic in the flight loop")),
        "{:?}",
        report.outcome
    );
    assert_eq!(landings.len(), 1);
    assert_eq!(m, ["takeoff", "stop", "land"]);
}

#[test]
fn an_injected_panic_on_the_command_thread_lands() {
    let mission = Mission::builtin();
    let rig = Rig::new(Scenario::builtin());
    rig.show(Some(marker_frame(&mission, "takeoff")));
    let forward = marker_frame(&mission, "forward");
    let screen = rig.screen.clone();
    let cancel = AtomicBool::new(false);
    let config = FlightConfig {
        // The second firing ('forward') panics before its first step.
        inject_panic: Some(InjectPanic::Sequence { nth: 1, step: 0 }),
        ..Rig::config()
    };
    let report = std::thread::scope(|s| {
        s.spawn(|| {
            once_up(&rig, || {});
            *screen.lock().unwrap() = Some(forward);
        });
        rig.fly_with(&mission, &cancel, &config, &mut |_: &Event| {})
    });
    assert!(
        matches!(&report.outcome, Outcome::Aborted(w) if w.contains("panic in the command thread")),
        "{:?}",
        report.outcome
    );
    assert!(rig.sim.wait_until(Duration::from_secs(5), |st| !st.flying));
    assert_eq!(
        motion(&rig),
        ["takeoff", "stop", "land"],
        "forward never sent"
    );
}

#[test]
fn a_panicking_observer_lands() {
    struct Bomb(u32);
    impl hopdrone::pilot::Observer for Bomb {
        fn event(&mut self, _: &Event) {}
        fn telemetry(&mut self, s: &hopdrone::tello::state::TimedState) {
            if s.state.h.unwrap_or(0) > 50 {
                self.0 += 1;
                if self.0 == 5 {
                    panic!("observer bug");
                }
            }
        }
    }
    let mission = Mission::builtin();
    let rig = Rig::new(Scenario::builtin());
    rig.show(Some(marker_frame(&mission, "takeoff")));
    let cancel = AtomicBool::new(false);
    let report = rig.fly_with(&mission, &cancel, &Rig::config(), &mut Bomb(0));
    assert!(
        matches!(&report.outcome, Outcome::Aborted(w) if w.contains("observer bug")),
        "{:?}",
        report.outcome
    );
    assert!(rig.sim.wait_until(Duration::from_secs(5), |st| !st.flying));
    assert_eq!(motion(&rig), ["takeoff", "stop", "land"]);
}

#[test]
fn battery_exactly_at_the_limit_flies_and_one_below_lands() {
    let rig = Rig::new(Scenario::builtin());
    let cancel = AtomicBool::new(false);
    let sim = &rig.sim;
    let flew_at_15 = AtomicBool::new(false);
    let (report, _, m) = take_off_then(&rig, &Rig::config(), &cancel, || {
        // 15.4 % shows as 15 (the drone rounds up): exactly the limit, no landing.
        sim.set_battery(15.4);
        std::thread::sleep(Duration::from_millis(700));
        flew_at_15.store(sim.status().flying, Ordering::SeqCst);
        sim.set_battery(14.0);
    });
    assert!(flew_at_15.load(Ordering::SeqCst), "15 % is not below 15 %");
    assert!(
        matches!(&report.outcome, Outcome::Aborted(w) if w.contains("battery at 14 %")),
        "{:?}",
        report.outcome
    );
    assert_eq!(m, ["takeoff", "stop", "land"]);
}

#[test]
fn a_lost_move_is_noticed_from_the_telemetry_and_lands_before_the_auto_land() {
    let mission = Mission::builtin();
    let mut scenario = Scenario::builtin();
    scenario.faults.move_loss = 1.0;
    let rig = Rig::new(scenario);
    rig.show(Some(marker_frame(&mission, "takeoff")));
    let forward = marker_frame(&mission, "forward");
    let screen = rig.screen.clone();
    let cancel = AtomicBool::new(false);
    let report = std::thread::scope(|s| {
        s.spawn(|| {
            once_up(&rig, || {});
            *screen.lock().unwrap() = Some(forward);
        });
        rig.fly(&mission, &cancel, &mut |_| {})
    });
    assert!(
        matches!(&report.outcome, Outcome::Aborted(w) if w.contains("looks lost")),
        "{:?}",
        report.outcome
    );
    assert!(rig.sim.wait_until(Duration::from_secs(5), |st| !st.flying));
    let rec = rig.sim.record();
    assert!(rec.any(|k| matches!(k, EventKind::CommandLost { text, .. } if text == "forward 60")));
    assert!(
        !rec.any(|k| matches!(k, EventKind::AutoLand { .. })),
        "landed by the pilot"
    );
    assert_eq!(rig.client.stats().lost_moves, 1);
    // Received: the lost move never reached the drone; stop and land did.
    assert_eq!(motion(&rig), ["takeoff", "stop", "land"]);
}

/// A `takeoff` that never reaches the drone: the height never changes, so the client calls it
/// lost well before its 20 s reply timeout, never sends it again, and the flight ends on the
/// ground. Whether a lost take-off left the ground is not known for sure, so the safety path
/// still sends its `stop` and `land` (harmless on the ground), but never a second take-off.
#[test]
fn a_lost_takeoff_is_noticed_from_the_height_and_never_resent() {
    let mission = Mission::builtin();
    let mut scenario = Scenario::builtin();
    scenario.faults.lose_first = vec!["takeoff".into()];
    let rig = Rig::new(scenario);
    rig.show(Some(marker_frame(&mission, "takeoff")));
    let cancel = AtomicBool::new(false);
    let started = Instant::now();
    let report = rig.fly(&mission, &cancel, &mut |_| {});
    let took = started.elapsed();
    assert!(
        matches!(&report.outcome, Outcome::Aborted(w) if w.contains("looks lost")),
        "{:?}",
        report.outcome
    );
    assert!(
        took < Duration::from_secs(18),
        "noticed before the 20 s reply timeout, took {took:?}"
    );
    let rec = rig.sim.record();
    assert!(rec.any(|k| matches!(k, EventKind::CommandLost { text, .. } if text == "takeoff")));
    assert!(!rig.sim.status().flying, "still on the ground");
    assert_eq!(rig.client.stats().lost_moves, 1);
    // The lost take-off was sent once and never again; nothing but the safety path followed.
    let fired: Vec<&str> = report.fired.iter().map(|(_, n)| n.as_str()).collect();
    assert_eq!(fired, ["takeoff"]);
    assert_eq!(motion(&rig), ["stop", "land"]);
}

/// Frames with the named markers side by side (none: an empty scene).
fn markers_frame(mission: &Mission, names: &[&str]) -> Arc<image::GrayImage> {
    let mut scene = Scene::new();
    for (i, name) in names.iter().enumerate() {
        let grid = mission.patterns.patterns[mission.patterns.index_of(name).unwrap()]
            .grid
            .clone();
        let x = 480.0 + (i as f32 - (names.len() as f32 - 1.0) / 2.0) * 330.0;
        scene = scene.marker(MarkerPlacement::facing(
            grid,
            200.0,
            Vec2::new(x, 360.0),
            0.0,
        ));
    }
    Arc::new(scene.noise(2.0).seed(3).render().image)
}

/// The go-over card: it leaves the view while its own sequence flies and is in view
/// for seconds afterwards. It must fly once.
#[test]
fn a_card_back_in_view_after_its_own_sequence_does_not_fly_again() {
    let mission = Mission::builtin();
    let rig = Rig::new(Scenario::builtin());
    rig.show(Some(marker_frame(&mission, "takeoff")));
    let (go_over, empty) = (
        marker_frame(&mission, "go-over"),
        markers_frame(&mission, &[]),
    );
    let screen = rig.screen.clone();
    let cancel = AtomicBool::new(false);
    let mut fired = Vec::new();
    let report = std::thread::scope(|s| {
        s.spawn(|| {
            once_up(&rig, || {});
            *screen.lock().unwrap() = Some(go_over.clone());
            // Its sequence starts: the card leaves the view until the sequence is over…
            assert!(rig.sim.wait_until(Duration::from_secs(5), |st| st.moving));
            *screen.lock().unwrap() = Some(empty.clone());
            assert!(rig.sim.wait_until(Duration::from_secs(10), |_| rig
                .sim
                .record()
                .motion_commands()
                .iter()
                .any(|c| c == "down 30")));
            assert!(rig.sim.wait_until(Duration::from_secs(5), |st| !st.moving));
            // …then it is back for 3 s (90 frames).
            *screen.lock().unwrap() = Some(go_over.clone());
            std::thread::sleep(Duration::from_secs(3));
            cancel.store(true, Ordering::SeqCst);
        });
        rig.fly(&mission, &cancel, &mut |e| {
            if let Event::Fired { name, .. } = e {
                fired.push(name.clone());
            }
        })
    });
    assert_eq!(report.outcome, Outcome::Cancelled);
    assert_eq!(fired, ["takeoff", "go-over"]);
    assert!(report.frames > 100, "frames seen: {}", report.frames);
    let m = motion(&rig);
    assert_eq!(
        m,
        ["takeoff", "up 30", "forward 60", "down 30", "stop", "land"]
    );
}

/// A move seen on the ground is held, and must not stop the take-off card beside it.
#[test]
fn a_held_pattern_does_not_block_one_that_may_fly() {
    let mission = Mission::builtin();
    let rig = Rig::new(Scenario::builtin());
    // The forward card alone first: it is held, and has more votes than the take-off card that
    // joins it, so it comes first among the candidates.
    rig.show(Some(markers_frame(&mission, &["forward"])));
    let both = markers_frame(&mission, &["forward", "takeoff"]);
    let cancel = AtomicBool::new(false);
    let mut held = Vec::new();
    let mut fired = Vec::new();
    let report = std::thread::scope(|s| {
        s.spawn(|| {
            std::thread::sleep(Duration::from_millis(600));
            rig.show(Some(both.clone()));
            once_up(&rig, || {});
            // The forward card is still in view: it flies now that it may.
            assert!(rig.sim.wait_until(Duration::from_secs(10), |_| rig
                .sim
                .record()
                .motion_commands()
                .iter()
                .any(|c| c == "forward 60")));
            assert!(rig.sim.wait_until(Duration::from_secs(5), |st| !st.moving));
            cancel.store(true, Ordering::SeqCst);
        });
        rig.fly(&mission, &cancel, &mut |e| match e {
            Event::Held { name, .. } => held.push(name.clone()),
            Event::Fired { name, .. } => fired.push(name.clone()),
            _ => {}
        })
    });
    assert_eq!(report.outcome, Outcome::Cancelled);
    assert!(held.iter().any(|n| n == "forward"), "held {held:?}");
    assert_eq!(fired, ["takeoff", "forward"]);
    assert_eq!(motion(&rig), ["takeoff", "forward 60", "stop", "land"]);
}

#[test]
fn a_failed_send_of_the_safety_stop_does_not_stop_the_landing() {
    let rig = Rig::with(Scenario::builtin(), |c| {
        c.fail_first_send = vec!["stop".into()]
    });
    let cancel = AtomicBool::new(false);
    let (report, landings, m) = take_off_then(&rig, &Rig::config(), &cancel, || {
        std::thread::sleep(Duration::from_millis(200));
        cancel.store(true, Ordering::SeqCst);
    });
    assert_eq!(report.outcome, Outcome::Cancelled);
    assert_eq!(landings, ["cancelled"]);
    // The stop's first send failed; it was tried again before any land, and the drone is down.
    assert_eq!(m, ["takeoff", "stop", "land"]);
    assert!(rig
        .sim
        .record()
        .any(|k| matches!(k, EventKind::Landed { .. })));
    assert_eq!(rig.client.stats().land_attempts, 1);
}

#[test]
fn a_drone_that_rises_against_a_takeoff_error_is_landed() {
    let mut scenario = Scenario::builtin();
    scenario.faults.takeoff_error_but_rises = true;
    let rig = Rig::new(scenario);
    let mission = Mission::builtin();
    rig.show(Some(marker_frame(&mission, "takeoff")));
    let cancel = AtomicBool::new(false);
    let report = rig.fly(&mission, &cancel, &mut |_| {});
    assert!(
        matches!(&report.outcome, Outcome::Aborted(w) if w.contains("refused 'takeoff'")),
        "{:?}",
        report.outcome
    );
    assert!(rig.sim.wait_until(Duration::from_secs(5), |st| !st.flying));
    let rec = rig.sim.record();
    assert!(
        rec.any(|k| matches!(k, EventKind::TookOff { .. })),
        "it rose"
    );
    assert!(
        rec.any(|k| matches!(k, EventKind::Landed { .. })),
        "and was landed"
    );
    assert!(!rec.any(|k| matches!(k, EventKind::AutoLand { .. })));
    let m = motion(&rig);
    assert_eq!(m.first().map(String::as_str), Some("takeoff"));
    assert!(m.iter().any(|c| c == "land"), "{m:?}");
    assert_eq!(m.iter().filter(|c| *c == "takeoff").count(), 1, "{m:?}");
}

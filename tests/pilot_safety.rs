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
use hopdrone::pilot::{fly, Event, FlightConfig, FlightReport, Mission, Outcome};
use hopdrone::render::scene::{MarkerPlacement, Scene};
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
        let client = Client::connect(ClientConfig {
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
            ..ClientConfig::default()
        })
        .unwrap();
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

    fn fly(
        &self,
        mission: &Mission,
        cancel: &AtomicBool,
        on_event: &mut dyn FnMut(&Event),
    ) -> FlightReport {
        let config = FlightConfig {
            video_timeout: Duration::from_millis(800),
            state_timeout: Duration::from_secs(2),
            startup_timeout: Duration::from_secs(5),
            ..FlightConfig::default()
        };
        fly(
            mission,
            &self.frames,
            &self.client,
            &self.state,
            cancel,
            &config,
            &mut |e: &Event| on_event(e),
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

//! The simulator on loopback, driven by the real client and raw sockets (127.0.0.1 only).

use std::net::{SocketAddr, UdpSocket};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use hopdrone::tello::client::{Client, ClientConfig, TelloError};
use hopdrone::tello::reply::Reply;
use hopdrone::tello::sim::record::EventKind;
use hopdrone::tello::sim::{
    DriftSpec, Scenario, SimConfig, Simulator, VideoBackend, VideoContext, VideoStream,
};
use hopdrone::tello::state::{StateListener, StateListenerConfig};

fn listener() -> StateListener {
    StateListener::start(StateListenerConfig {
        bind: "127.0.0.1:0".parse().unwrap(),
        from_ip: Some("127.0.0.1".parse().unwrap()),
        stale_after: Duration::from_millis(500),
    })
    .unwrap()
}

/// The built-in scenario with drift off, for the tests that check exact poses (drift itself is
/// tested in `tello_sim_drift.rs`).
fn exact() -> Scenario {
    Scenario {
        drift: DriftSpec::off(),
        ..Scenario::builtin()
    }
}

/// A simulator running `scale` times faster than real time, sending state to `state_port`.
fn sim(scale: f64, state_port: u16, scenario: Scenario) -> Simulator {
    Simulator::start(SimConfig::for_tests(scale, state_port), scenario).unwrap()
}

fn client(sim: &Simulator) -> Client {
    Client::connect(ClientConfig {
        drone: sim.command_addr(),
        bind: "127.0.0.1:0".parse().unwrap(),
        reply_timeout: Duration::from_secs(1),
        read_timeout: Duration::from_millis(500),
        takeoff_land_timeout: Duration::from_secs(3),
        motion_factor: 1.0,
        motion_margin: Duration::from_secs(1),
        assumed_speed_cm_s: 100,
        late_reply_grace: Duration::from_millis(50),
        keepalive: None,
        ..ClientConfig::default()
    })
    .unwrap()
}

/// A raw socket that sends text and returns the reply (or None).
struct Raw {
    sock: UdpSocket,
    to: SocketAddr,
}

impl Raw {
    fn new(to: SocketAddr) -> Raw {
        let sock = UdpSocket::bind("127.0.0.1:0").unwrap();
        sock.set_read_timeout(Some(Duration::from_millis(300)))
            .unwrap();
        Raw { sock, to }
    }
    fn ask(&self, text: &str) -> Option<String> {
        self.ask_within(text, Duration::from_millis(300))
    }
    fn ask_within(&self, text: &str, wait: Duration) -> Option<String> {
        self.sock.set_read_timeout(Some(wait)).unwrap();
        self.sock.send_to(text.as_bytes(), self.to).unwrap();
        let mut buf = [0u8; 512];
        self.sock
            .recv_from(&mut buf)
            .ok()
            .map(|(n, _)| String::from_utf8_lossy(&buf[..n]).to_string())
    }
}

#[test]
fn silent_until_command_then_answers_the_sender() {
    let s = sim(10.0, 9, Scenario::builtin());
    let raw = Raw::new(s.command_addr());
    assert_eq!(raw.ask("battery?"), None, "silent before 'command'");
    assert_eq!(raw.ask("command").as_deref(), Some("ok"));
    let b: i32 = raw.ask("battery?").unwrap().parse().unwrap();
    assert!((85..=90).contains(&b), "{b}");
    assert_eq!(raw.ask("sdk?").as_deref(), Some("30"));
    assert_eq!(raw.ask("speed?").as_deref(), Some("100.0"));
    let rec = s.record();
    assert!(rec.any(|e| matches!(e, EventKind::Ignored { text, .. } if text == "battery?")));
    assert_eq!(rec.commands(), ["command", "battery?", "sdk?", "speed?"]);
}

#[test]
fn out_of_range_and_unknown_commands_get_errors() {
    let s = sim(20.0, 9, exact());
    let raw = Raw::new(s.command_addr());
    raw.ask("command").unwrap();
    // On the ground, a valid move is refused too.
    assert_eq!(raw.ask("forward 50").as_deref(), Some("error Motor stop"));
    assert_eq!(raw.ask("takeoff").as_deref(), Some("ok"));
    for bad in [
        "forward 10",
        "forward 501",
        "cw 0",
        "ccw 361",
        "speed 5",
        "speed 200",
        "go 10 10 10 50",
        "go 100 0 0 101",
        "curve 100 0 0 200 0 0 30",
        "rc 0 0 0 101",
        "forward",
        "forward ten",
        "flip x",
    ] {
        let r = raw.ask(bad).unwrap_or_default();
        assert!(
            matches!(Reply::parse_str(&r), Reply::Error(_)),
            "'{bad}' got '{r}'"
        );
    }
    let r = raw.ask("hover").unwrap();
    assert_eq!(r, "unknown command: hover", "what a real Tello answers");
    // A move that would end below the floor.
    assert!(raw.ask("down 100").unwrap().starts_with("error"));
    // Nothing above moved the drone.
    let p = s.status().pose;
    assert!(p.y.abs() < 1e-9 && (p.z - 0.8).abs() < 1e-9, "{p:?}");
}

#[test]
fn movements_take_their_scaled_time_and_update_the_pose() {
    let scale = 10.0;
    let s = sim(scale, 9, exact());
    let c = client(&s);
    c.enter_sdk_mode().unwrap();
    let t0 = Instant::now();
    c.takeoff().unwrap();
    let takeoff = t0.elapsed().as_secs_f64();
    assert!(
        (0.38..1.0).contains(&takeoff),
        "takeoff 4 s / 10 took {takeoff}"
    );
    c.send_text("speed 50").unwrap();
    let t0 = Instant::now();
    c.send_text("forward 100").unwrap();
    let fwd = t0.elapsed().as_secs_f64();
    // 100 cm at 50 cm/s = 2 s simulated = 0.2 s real.
    assert!((0.19..0.6).contains(&fwd), "forward took {fwd}");
    let t0 = Instant::now();
    c.send_text("cw 90").unwrap();
    let turn = t0.elapsed().as_secs_f64();
    assert!((0.09..0.5).contains(&turn), "cw 90 took {turn}");
    // Facing +x now: forward moves along x.
    c.send_text("forward 50").unwrap();
    c.send_text("go 0 50 30 50").unwrap(); // 50 cm left (= +y), 30 cm up
    let p = s.status().pose;
    assert!((p.x - 0.5).abs() < 1e-6, "{p:?}");
    assert!((p.y - 1.5).abs() < 1e-6, "{p:?}");
    assert!((p.z - 1.1).abs() < 1e-6, "{p:?}");
    assert!((p.yaw_deg - 90.0).abs() < 1e-6, "{p:?}");
    c.land().unwrap();
    let st = s.status();
    assert!(!st.flying && !st.motors_on && st.pose.z == 0.0);
}

#[test]
fn record_shows_the_commands_and_poses() {
    let s = sim(20.0, 9, exact());
    let c = client(&s);
    for t in [
        "command",
        "takeoff",
        "forward 60",
        "battery?",
        "cw 180",
        "flip f",
        "land",
    ] {
        c.send_text(t).unwrap();
    }
    c.rc(0, 0, 0, 0).unwrap();
    std::thread::sleep(Duration::from_millis(30));
    let rec = s.record();
    assert_eq!(
        rec.commands(),
        [
            "command",
            "takeoff",
            "forward 60",
            "battery?",
            "cw 180",
            "flip f",
            "land",
            "rc 0 0 0 0"
        ]
    );
    assert_eq!(
        rec.motion_commands(),
        ["takeoff", "forward 60", "cw 180", "flip f", "land"]
    );
    // Every command except rc got exactly one reply.
    assert_eq!(rec.replies().len(), 7);
    let poses = rec.poses();
    assert_eq!(poses.len(), 5);
    assert!((poses[1].y - 0.6).abs() < 1e-9, "{:?}", poses[1]);
    assert!((poses[2].yaw_deg.abs() - 180.0).abs() < 1e-9);
    assert_eq!(poses[4].z, 0.0);
    assert!(rec.any(|e| matches!(e, EventKind::Landed { .. })));
    // The record is JSON for users.
    assert!(rec.to_json().contains("\"event\": \"received\""));
}

#[test]
fn auto_lands_after_the_scaled_15_seconds() {
    let scale = 40.0;
    let s = sim(scale, 9, Scenario::builtin());
    let c = client(&s);
    c.enter_sdk_mode().unwrap();
    c.takeoff().unwrap();
    assert!(s.status().flying);
    // 15 s simulated = 0.375 s real; landing from 0.8 m takes ~1.6 s simulated more.
    assert!(s.wait_until(Duration::from_secs(3), |st| !st.flying));
    let rec = s.record();
    let took_off = rec
        .events
        .iter()
        .find(|e| matches!(e.kind, EventKind::TookOff { .. }))
        .unwrap()
        .t;
    let auto = rec
        .events
        .iter()
        .find(|e| matches!(e.kind, EventKind::AutoLand { .. }))
        .expect("auto-land recorded")
        .t;
    // The take-off's event is stamped by a clock read a few microseconds after the tick that
    // ended the motion, from which the idle time counts.
    let idle = auto - took_off;
    assert!(
        (14.999..16.5).contains(&idle),
        "auto-land after {idle} s simulated"
    );
    // The drone is down and refuses moves.
    assert!(matches!(
        c.send_text("forward 50"),
        Err(TelloError::Refused { .. })
    ));
}

#[test]
fn the_clients_keepalive_prevents_the_auto_land() {
    let scale = 40.0;
    let s = sim(scale, 9, Scenario::builtin());
    let mut cfg = ClientConfig {
        drone: s.command_addr(),
        bind: "127.0.0.1:0".parse().unwrap(),
        ..ClientConfig::default()
    };
    // 5 s simulated between keep-alives.
    cfg.keepalive = Some(Duration::from_secs_f64(5.0 / scale));
    cfg.takeoff_land_timeout = Duration::from_secs(3);
    let c = Client::connect(cfg).unwrap();
    c.enter_sdk_mode().unwrap();
    c.takeoff().unwrap();
    // 45 s simulated of hovering.
    std::thread::sleep(Duration::from_secs_f64(45.0 / scale));
    assert!(s.status().flying, "kept alive");
    assert!(!s.record().any(|e| matches!(e, EventKind::AutoLand { .. })));
    assert!(c.stats().keepalives >= 5, "{:?}", c.stats());
    c.land().unwrap();
}

#[test]
fn low_battery_takeoff_is_refused() {
    let mut sc = Scenario::builtin();
    sc.drone.battery = 8.0;
    let s = sim(20.0, 9, sc);
    let c = client(&s);
    c.enter_sdk_mode().unwrap();
    let e = c.takeoff().unwrap_err();
    assert!(
        matches!(&e, TelloError::Refused { reply: Reply::Error(r), .. } if r == "Motor stop"),
        "{e}"
    );
    assert!(!s.status().motors_on);
    // Charged, it flies.
    s.set_battery(60.0);
    c.takeoff().unwrap();
    assert!(s.status().flying);
}

#[test]
fn emergency_stops_the_motors_at_once() {
    let s = sim(5.0, 9, Scenario::builtin());
    let c = client(&s);
    c.enter_sdk_mode().unwrap();
    c.takeoff().unwrap();
    let c2 = c.clone();
    // up 300 at 100 cm/s: 3 s simulated, 0.6 s real.
    let mover = std::thread::spawn(move || c2.send_text("up 300"));
    assert!(s.wait_until(Duration::from_secs(1), |st| st.moving));
    std::thread::sleep(Duration::from_millis(100));
    assert_eq!(c.emergency().unwrap(), Some(Reply::Ok));
    let st = s.status();
    assert!(
        !st.motors_on && !st.flying && !st.moving && st.pose.z == 0.0,
        "{st:?}"
    );
    assert!(matches!(
        mover.join().unwrap(),
        Err(TelloError::Aborted { .. })
    ));
    assert!(s.record().any(|e| matches!(e, EventKind::Emergency { .. })));
}

#[test]
fn state_packets_parse_and_follow_the_pose() {
    let l = listener();
    let s = sim(1.0, l.local_addr().port(), Scenario::builtin());
    let c = client(&s);
    assert!(
        l.wait_newer(None, Duration::from_millis(300)).is_none(),
        "no state before command"
    );
    c.enter_sdk_mode().unwrap();
    let first = l
        .wait_newer(None, Duration::from_secs(1))
        .expect("state after command");
    let n0 = l.stats().packets;
    std::thread::sleep(Duration::from_millis(1000));
    let n = l.stats().packets - n0;
    assert!((7..=13).contains(&n), "{n} packets in 1 s at 100 ms");
    assert_eq!(l.stats().malformed, 0);
    let st = first.state;
    assert_eq!(st.mid, Some(-1));
    assert_eq!(st.h, Some(0));
    assert_eq!(st.tof, Some(10));
    assert_eq!(st.agz, Some(-1000.0));
    assert!(st.bat.is_some() && st.baro.is_some() && st.time == Some(0));
    assert!(!l.is_stale());
    drop(s);
    std::thread::sleep(Duration::from_millis(600));
    assert!(l.is_stale(), "simulator gone: state stale");
}

#[test]
fn state_reports_height_yaw_battery_and_flight_time() {
    let l = listener();
    let mut sc = exact();
    sc.drone.drain_flying_per_min = 60.0; // 1 %/s simulated, to see it move
    let s = sim(10.0, l.local_addr().port(), sc);
    let c = client(&s);
    c.enter_sdk_mode().unwrap();
    let bat0 = l
        .wait_newer(None, Duration::from_secs(1))
        .unwrap()
        .state
        .bat
        .unwrap();
    c.takeoff().unwrap();
    c.send_text("cw 90").unwrap();
    c.send_text("up 50").unwrap();
    std::thread::sleep(Duration::from_millis(200));
    let t = l
        .wait_newer(Some(Instant::now()), Duration::from_secs(1))
        .unwrap();
    let st = t.state;
    assert_eq!(st.h, Some(130), "{st:?}");
    assert_eq!(st.tof, Some(130));
    assert_eq!(st.yaw, Some(90));
    let bat = st.bat.unwrap();
    assert!(bat < bat0, "battery drained: {bat0} -> {bat}");
    // takeoff 4 s + cw 1 s + up 0.5 s + 2 s hover, simulated.
    let time = st.time.unwrap();
    assert!((6..=10).contains(&time), "motor time {time}");
    assert_eq!(st.airborne(), Some(true));
    // While moving, the speeds show it.
    let c2 = c.clone();
    let mover = std::thread::spawn(move || c2.send_text("forward 200"));
    std::thread::sleep(Duration::from_millis(100));
    let moving = l
        .wait_newer(Some(Instant::now()), Duration::from_secs(1))
        .unwrap()
        .state;
    mover.join().unwrap().unwrap();
    assert_eq!(
        moving.vgx,
        Some(10),
        "forward at 100 cm/s = 10 dm/s: {moving:?}"
    );
}

#[test]
fn rc_gets_no_reply_and_flies() {
    let s = sim(10.0, 9, Scenario::builtin());
    let raw = Raw::new(s.command_addr());
    raw.ask("command").unwrap();
    assert_eq!(
        raw.ask_within("takeoff", Duration::from_secs(2)).as_deref(),
        Some("ok")
    );
    let t0 = Instant::now();
    assert_eq!(
        raw.ask_within("rc 0 50 0 0", Duration::from_millis(100)),
        None,
        "rc has no reply"
    );
    assert_eq!(
        raw.ask_within("rc 0 0 0 0", Duration::from_millis(50)),
        None
    );
    // 0.5 m/s forward for the time between the two rc commands (× 10 simulated).
    let expected = 0.5 * t0.elapsed().as_secs_f64() * 10.0;
    let y = s.status().pose.y;
    assert!(
        y > 0.3 && y < expected * 1.1,
        "rc moved forward {y} m, at most {expected}"
    );
}

#[test]
fn dropped_and_delayed_replies_are_injected() {
    let mut sc = Scenario::builtin();
    sc.faults.reply_delay_rate = 1.0;
    sc.faults.reply_delay_ms = 150;
    let s = sim(20.0, 9, sc);
    let c = client(&s);
    let t0 = Instant::now();
    c.enter_sdk_mode().unwrap();
    assert!(
        t0.elapsed() >= Duration::from_millis(140),
        "{:?}",
        t0.elapsed()
    );

    let mut sc = Scenario::builtin();
    sc.faults.reply_drop = 1.0;
    let s = sim(20.0, 9, sc);
    let c = client(&s);
    let e = c.enter_sdk_mode().unwrap_err();
    assert!(matches!(e, TelloError::Timeout { attempts: 3, .. }), "{e}");
    // The simulator did receive every attempt and dropped every reply.
    let rec = s.record();
    assert_eq!(rec.commands().len(), 3);
    let dropped = rec
        .events
        .iter()
        .filter(|e| matches!(e.kind, EventKind::ReplyDropped { .. }))
        .count();
    assert_eq!(dropped, 3);
}

#[test]
fn stop_cuts_a_movement_short_and_hovers() {
    let s = sim(5.0, 9, Scenario::builtin());
    let raw = Raw::new(s.command_addr());
    raw.ask("command").unwrap();
    assert_eq!(
        raw.ask_within("takeoff", Duration::from_secs(2)).as_deref(),
        Some("ok")
    );
    raw.sock.send_to(b"forward 500", s.command_addr()).unwrap();
    std::thread::sleep(Duration::from_millis(200)); // 1 s simulated: ~1 m
    assert!(raw.ask("takeoff").unwrap().starts_with("error"), "busy");
    assert_eq!(raw.ask("stop").as_deref(), Some("ok"));
    let st = s.status();
    assert!(st.flying && !st.moving);
    assert!((0.5..2.5).contains(&st.pose.y), "{:?}", st.pose);
}

struct CountingBackend {
    started: AtomicUsize,
    running: Arc<AtomicUsize>,
    dest: Mutex<Option<SocketAddr>>,
}

struct CountingStream(Arc<AtomicUsize>);
impl VideoStream for CountingStream {}
impl Drop for CountingStream {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::SeqCst);
    }
}

impl VideoBackend for CountingBackend {
    fn start(&self, ctx: VideoContext) -> Result<Box<dyn VideoStream>, String> {
        self.started.fetch_add(1, Ordering::SeqCst);
        self.running.fetch_add(1, Ordering::SeqCst);
        *self.dest.lock().unwrap() = Some(ctx.dest);
        // The feed reads the pose without deadlocking the simulator.
        let _ = ctx.feed.pose();
        Ok(Box::new(CountingStream(self.running.clone())))
    }
}

#[test]
fn streamon_starts_the_video_component_and_streamoff_stops_it() {
    let backend = Arc::new(CountingBackend {
        started: AtomicUsize::new(0),
        running: Arc::new(AtomicUsize::new(0)),
        dest: Mutex::new(None),
    });
    let mut cfg = SimConfig::for_tests(10.0, 9);
    cfg.video_port = 7;
    cfg.video = Some(backend.clone());
    let s = Simulator::start(cfg, Scenario::builtin()).unwrap();
    let c = client(&s);
    c.enter_sdk_mode().unwrap();
    c.send_text("streamon").unwrap();
    c.send_text("streamon").unwrap(); // already on: not started twice
    std::thread::sleep(Duration::from_millis(30));
    assert_eq!(backend.started.load(Ordering::SeqCst), 1);
    assert_eq!(backend.running.load(Ordering::SeqCst), 1);
    assert_eq!(
        *backend.dest.lock().unwrap(),
        Some("127.0.0.1:7".parse().unwrap())
    );
    assert!(s.status().streaming);
    c.send_text("streamoff").unwrap();
    std::thread::sleep(Duration::from_millis(30));
    assert_eq!(backend.running.load(Ordering::SeqCst), 0);
}

#[test]
fn bad_configuration_is_refused() {
    let mut cfg = SimConfig::for_tests(0.0, 9);
    assert!(Simulator::start(cfg.clone(), Scenario::builtin()).is_err());
    cfg.time_scale = 1.0;
    let taken = UdpSocket::bind("127.0.0.1:0").unwrap();
    cfg.command_port = taken.local_addr().unwrap().port();
    let e = Simulator::start(cfg, Scenario::builtin()).err().unwrap();
    assert!(e.to_string().contains("--port"), "{e}");
}

#[test]
fn state_packet_loss_is_injected() {
    let count = |loss: f64| {
        let l = listener();
        let mut sc = Scenario::builtin();
        sc.faults.loss = loss;
        // 100 ms simulated at ×5: a packet every 20 ms.
        let s = sim(5.0, l.local_addr().port(), sc);
        let c = client(&s);
        c.enter_sdk_mode().unwrap();
        std::thread::sleep(Duration::from_millis(600));
        l.stats().packets
    };
    let all = count(0.0);
    let half = count(0.5);
    assert!(all >= 15, "{all}");
    assert!(
        (half as f64) > all as f64 * 0.2 && (half as f64) < all as f64 * 0.8,
        "{half} of {all} with 50 % loss"
    );
}

/// The `land` datagrams the simulator received (lost ones included), with their simulated times.
fn land_times(rec: &hopdrone::tello::sim::Record) -> Vec<f64> {
    rec.events
        .iter()
        .filter(|e| match &e.kind {
            EventKind::Received { text, .. } | EventKind::CommandLost { text, .. } => {
                text == "land"
            }
            _ => false,
        })
        .map(|e| e.t)
        .collect()
}

/// Takes off with telemetry attached, then stops the telemetry (its listener goes away, so the
/// newest packet only grows old): what a state port that stops mid-flight looks like to the
/// client.
fn up_then_state_stops(s: &Simulator, listener: StateListener, late_s: f64) -> Client {
    // Timeouts longer than the replies' lag, as the defaults are for a real Tello: a timeout
    // shorter than the lag would have the client take one command's late reply for the next's.
    let late = Duration::from_secs_f64(late_s);
    let c = Client::connect(ClientConfig {
        reply_timeout: late * 2 + Duration::from_secs(1),
        takeoff_land_timeout: late * 2 + Duration::from_secs(3),
        late_reply_grace: Duration::from_secs(1),
        ..client(s).config().clone()
    })
    .unwrap();
    c.attach_telemetry(listener.telemetry());
    c.enter_sdk_mode().unwrap();
    c.takeoff().unwrap();
    assert!(s.status().flying);
    drop(listener);
    std::thread::sleep(Duration::from_millis(600));
    c
}

#[test]
fn with_the_state_stopped_a_lost_land_is_sent_again_within_a_second() {
    let scale = 5.0;
    let l = listener();
    let mut scenario = exact();
    scenario.faults.lose_first = vec!["land".into()];
    let s = sim(scale, l.local_addr().port(), scenario);
    let c = up_then_state_stops(&s, l, 0.0);
    c.land_safely().unwrap();
    assert!(s.wait_until(Duration::from_secs(5), |st| !st.flying));
    let rec = s.record();
    assert!(rec.any(|k| matches!(k, EventKind::CommandLost { text, .. } if text == "land")));
    let lands = land_times(&rec);
    assert!(lands.len() >= 2, "{lands:?}");
    // The first was lost; the second left within a second of it (real time).
    let gap = (lands[1] - lands[0]) / scale;
    assert!(
        (0.3..1.0).contains(&gap),
        "second land {gap:.2} s after the first"
    );
    assert!(rec.any(|k| matches!(k, EventKind::Landed { .. })));
    assert!(!rec.any(|k| matches!(k, EventKind::AutoLand { .. })));
}

#[test]
fn with_replies_late_and_no_state_the_landing_ends_only_once_the_drone_is_down() {
    // Every reply 1.5 s late, no telemetry, the first land lost: the safety stop's late `ok`
    // must not pass for land's.
    let scale = 5.0;
    let l = listener();
    let mut scenario = exact();
    scenario.faults.lose_first = vec!["land".into()];
    scenario.faults.reply_delay_rate = 1.0;
    scenario.faults.reply_delay_ms = 1500;
    let s = sim(scale, l.local_addr().port(), scenario);
    let c = up_then_state_stops(&s, l, 1.5);
    let t0 = Instant::now();
    c.land_safely().unwrap();
    let took = t0.elapsed();
    let status = s.status();
    assert!(
        !status.flying,
        "land_safely returned after {took:?} with the drone still in the air"
    );
    let rec = s.record();
    let lands = land_times(&rec);
    assert!(lands.len() >= 2, "{lands:?}");
    assert!(rec.any(|k| matches!(k, EventKind::Landed { .. })));
    // Counted: the stop's reply was taken as such, and the landing needed more than its 1.5 s.
    assert!(c.stats().stale_replies >= 1, "{:?}", c.stats());
    assert!(took > Duration::from_millis(1500), "{took:?}");
}

/// SDK 3.0: `sdk?` answers 30, `sn?` the serial, `port` moves the state packets to another
/// port, and the video settings are taken; an SDK 2.0 drone answers them `unknown command`, and
/// the client's check then says it cannot stream in a swarm.
#[test]
fn sdk30_port_and_video_settings_and_the_clients_check() {
    let first = listener();
    let second = listener();
    let mut cfg = SimConfig::for_tests(10.0, first.local_addr().port());
    cfg.serial = "0TQZK7EDU0042".into();
    let s = Simulator::start(cfg, exact()).unwrap();
    let c = client(&s);
    c.enter_sdk_mode().unwrap();
    assert_eq!(c.require_sdk30().unwrap(), 30);
    c.require_serial("0tqzk7edu0042").unwrap();
    let wrong = c.require_serial("0TQOTHER").unwrap_err().to_string();
    assert!(wrong.contains("'0TQZK7EDU0042', not '0TQOTHER'"), "{wrong}");
    let mut checked = 3;
    assert!(
        first.wait_newer(None, Duration::from_secs(2)).is_some(),
        "state on the first port"
    );
    let port = format!("port {} 11999", second.local_addr().port());
    for text in [
        port.as_str(),
        "setfps middle",
        "setbitrate 2",
        "setresolution low",
    ] {
        assert_eq!(c.send_text(text).unwrap(), Reply::Ok, "{text}");
        checked += 1;
    }
    let got = second.wait_newer(None, Duration::from_secs(2));
    assert!(
        got.is_some(),
        "state packets follow 'port' to the second listener"
    );
    checked += 1;
    drop(c);
    drop(s);

    let mut cfg = SimConfig::for_tests(10.0, 9);
    cfg.sdk_version = 20;
    let old = Simulator::start(cfg, exact()).unwrap();
    let c = client(&old);
    c.enter_sdk_mode().unwrap();
    let e = c.require_sdk30().unwrap_err();
    assert!(matches!(e, TelloError::NoSdk30 { .. }), "{e:?}");
    let text = e.to_string();
    assert!(
        text.contains("speaks SDK '20', not 3.0: it cannot stream in a swarm"),
        "{text}"
    );
    let e = c.send_text("port 9000 11200").unwrap_err().to_string();
    assert!(e.contains("unknown command"), "{e}");
    checked += 2;
    assert_eq!(checked, 10);
}

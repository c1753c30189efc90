//! The SDK client against a small scripted UDP peer on 127.0.0.1 (loopback only).

use std::net::{SocketAddr, UdpSocket};
use std::sync::{Arc, Mutex};
use std::thread;
use std::time::{Duration, Instant};

use hopdrone::tello::client::{Client, ClientConfig, TelloError};
use hopdrone::tello::command::{Command, Direction, Query};
use hopdrone::tello::reply::Reply;
use hopdrone::tello::state::State;

type Handler = Box<dyn FnMut(&str, SocketAddr, &UdpSocket) + Send>;

/// A fake drone: every datagram it receives is recorded and handed to the script.
struct Peer {
    addr: SocketAddr,
    log: Arc<Mutex<Vec<String>>>,
}

impl Peer {
    fn start(mut handler: Handler) -> Peer {
        let sock = UdpSocket::bind("127.0.0.1:0").unwrap();
        sock.set_read_timeout(Some(Duration::from_millis(20)))
            .unwrap();
        let addr = sock.local_addr().unwrap();
        let log = Arc::new(Mutex::new(Vec::new()));
        let l = log.clone();
        thread::spawn(move || {
            let mut buf = [0u8; 2048];
            // Ends when the test process ends; a few idle threads are harmless.
            let end = Instant::now() + Duration::from_secs(20);
            while Instant::now() < end {
                if let Ok((n, from)) = sock.recv_from(&mut buf) {
                    let text = String::from_utf8_lossy(&buf[..n]).to_string();
                    l.lock().unwrap().push(text.clone());
                    handler(&text, from, &sock);
                }
            }
        });
        Peer { addr, log }
    }

    /// Answers like a well-behaved drone: values for reads, ok otherwise.
    fn obedient(battery: &'static str) -> Peer {
        Peer::start(Box::new(move |text, from, s| {
            let reply = match text {
                "battery?" => battery,
                "speed?" => "100.0",
                "tof?" => "801mm",
                t if t.starts_with("rc ") => return,
                _ => "ok",
            };
            s.send_to(reply.as_bytes(), from).unwrap();
        }))
    }

    fn received(&self) -> Vec<String> {
        self.log.lock().unwrap().clone()
    }

    fn count(&self, text: &str) -> usize {
        self.received().iter().filter(|t| *t == text).count()
    }
}

fn config(drone: SocketAddr) -> ClientConfig {
    ClientConfig {
        drone,
        bind: "127.0.0.1:0".parse().unwrap(),
        reply_timeout: Duration::from_millis(300),
        read_timeout: Duration::from_millis(200),
        retries: 1,
        takeoff_land_timeout: Duration::from_millis(400),
        motion_factor: 1.0,
        motion_margin: Duration::from_millis(200),
        assumed_speed_cm_s: 100,
        late_reply_grace: Duration::from_millis(50),
        keepalive: None,
        ..ClientConfig::default()
    }
}

fn cmd(s: &str) -> Command {
    s.parse().unwrap()
}

#[test]
fn replies_are_matched_to_their_commands() {
    let peer = Peer::obedient("87\r\n");
    let c = Client::connect(config(peer.addr)).unwrap();
    assert_eq!(c.send(&Command::Command).unwrap(), Reply::Ok);
    assert_eq!(c.battery().unwrap(), 87);
    assert_eq!(c.last_battery(), Some(87));
    assert_eq!(c.query(Query::Speed).unwrap(), "100.0");
    assert_eq!(c.send_text("tof?").unwrap().number(), Some(801.0));
    c.takeoff().unwrap();
    assert!(c.is_airborne());
    c.send(&cmd("forward 50")).unwrap();
    c.land().unwrap();
    assert!(!c.is_airborne());
    assert_eq!(
        peer.received(),
        [
            "command",
            "battery?",
            "speed?",
            "tof?",
            "takeoff",
            "forward 50",
            "land"
        ]
    );
}

#[test]
fn drone_errors_are_reported_with_a_hint() {
    let peer = Peer::start(Box::new(|text, from, s| {
        let r = if text == "takeoff" {
            "error Motor stop\r\n"
        } else {
            "unknown command: flip"
        };
        s.send_to(r.as_bytes(), from).unwrap();
    }));
    let c = Client::connect(config(peer.addr)).unwrap();
    let e = c.takeoff().unwrap_err();
    assert!(matches!(&e, TelloError::Refused { reply: Reply::Error(r), .. } if r == "Motor stop"));
    assert!(e.to_string().contains("charge the battery"), "{e}");
    assert!(
        !c.is_airborne(),
        "a refused takeoff leaves the drone on the ground"
    );
    let e = c.send(&cmd("flip f")).unwrap_err();
    assert!(matches!(
        &e,
        TelloError::Refused {
            reply: Reply::UnknownCommand(_),
            ..
        }
    ));
}

#[test]
fn late_reply_in_the_grace_period_is_not_taken_for_the_next_command() {
    // takeoff is answered too late; streamon is refused. If the late "ok" were taken as the
    // answer to streamon, streamon would succeed.
    let peer = Peer::start(Box::new(|text, from, s| match text {
        "takeoff" => {
            thread::sleep(Duration::from_millis(450));
            s.send_to(b"ok", from).unwrap();
        }
        _ => {
            s.send_to(b"error Not joystick", from).unwrap();
        }
    }));
    let mut cfg = config(peer.addr);
    cfg.late_reply_grace = Duration::from_millis(300);
    let c = Client::connect(cfg).unwrap();
    let e = c.takeoff().unwrap_err();
    assert!(matches!(e, TelloError::Timeout { .. }), "{e}");
    assert!(c.is_airborne(), "a takeoff without reply may have flown");
    let e = c.send(&Command::StreamOn).unwrap_err();
    assert!(
        matches!(&e, TelloError::Refused { reply: Reply::Error(r), .. } if r == "Not joystick"),
        "{e}"
    );
    assert_eq!(c.stats().stale_replies, 1);
}

#[test]
fn late_ok_after_the_next_send_does_not_answer_a_read() {
    // No grace period: the late "ok" of cw arrives after battery? was sent, just before
    // battery's own answer.
    let peer = Peer::start(Box::new(|text, from, s| {
        if text == "battery?" {
            s.send_to(b"ok", from).unwrap();
            thread::sleep(Duration::from_millis(20));
            s.send_to(b"42\r\n", from).unwrap();
        }
    }));
    let mut cfg = config(peer.addr);
    cfg.late_reply_grace = Duration::ZERO;
    let c = Client::connect(cfg).unwrap();
    assert!(matches!(
        c.send(&cmd("cw 90")),
        Err(TelloError::Timeout { movement: true, .. })
    ));
    assert_eq!(c.battery().unwrap(), 42);
    assert_eq!(c.stats().stale_replies, 1);
}

#[test]
fn timeout_gives_a_clear_error_and_a_movement_is_not_sent_twice() {
    let peer = Peer::start(Box::new(|_, _, _| {}));
    let c = Client::connect(config(peer.addr)).unwrap();
    let t0 = Instant::now();
    let e = c.send(&cmd("forward 50")).unwrap_err();
    let waited = t0.elapsed();
    let msg = e.to_string();
    assert!(msg.contains("no reply to 'forward 50'"), "{msg}");
    assert!(msg.contains("Tello's Wi-Fi"), "{msg}");
    assert!(msg.contains("not re-sent"), "{msg}");
    // 50 cm at the assumed 100 cm/s = 0.5 s, + 0.2 s margin.
    assert!(waited >= Duration::from_millis(650), "{waited:?}");
    thread::sleep(Duration::from_millis(300));
    assert_eq!(peer.count("forward 50"), 1, "{:?}", peer.received());
    // A read is retried (retries = 1): sent twice, then a timeout naming both attempts.
    let e = c.send(&Command::Read(Query::Battery)).unwrap_err();
    assert!(e.to_string().contains("2 attempts"), "{e}");
    assert_eq!(peer.count("battery?"), 2);
}

#[test]
fn a_read_is_retried_after_a_lost_reply() {
    let mut first = true;
    let peer = Peer::start(Box::new(move |text, from, s| {
        if text == "battery?" {
            if first {
                first = false;
            } else {
                s.send_to(b"64", from).unwrap();
            }
        }
    }));
    let c = Client::connect(config(peer.addr)).unwrap();
    assert_eq!(c.battery().unwrap(), 64);
    assert_eq!(peer.count("battery?"), 2);
}

#[test]
fn replies_from_a_wrong_address_are_ignored() {
    // An impostor on the same IP but another port answers first, with an error.
    let impostor = UdpSocket::bind("127.0.0.1:0").unwrap();
    let peer = Peer::start(Box::new(move |text, from, s| {
        if text == "takeoff" {
            impostor.send_to(b"error impostor", from).unwrap();
            impostor.send_to(b"55", from).unwrap();
            thread::sleep(Duration::from_millis(50));
            s.send_to(b"ok", from).unwrap();
        }
    }));
    let c = Client::connect(config(peer.addr)).unwrap();
    c.takeoff().unwrap();
    // The socket is connected to the drone: the system never hands the impostor's datagrams
    // to the client, so they are neither taken as answers nor even counted.
    assert_eq!(c.stats().foreign, 0);
    assert_eq!(c.stats().stale_replies, 0);
    assert!(c.is_airborne());
}

#[test]
fn ranges_are_enforced_before_sending() {
    let peer = Peer::obedient("90");
    let c = Client::connect(config(peer.addr)).unwrap();
    let bad = [
        Command::Move(Direction::Forward, 10),
        Command::Move(Direction::Up, 501),
        Command::Cw(0),
        Command::Ccw(400),
        Command::Speed(5),
        Command::Go {
            x: 10,
            y: 10,
            z: 10,
            speed: 50,
            mid: None,
        },
        Command::Rc {
            a: 0,
            b: 0,
            c: 0,
            d: 200,
        },
    ];
    for b in &bad {
        let e = c.send(b).unwrap_err();
        assert!(matches!(e, TelloError::Invalid(_)), "{b:?}: {e}");
    }
    assert!(c.send_text("forward 5000").is_err());
    assert!(c.send_text("hover").is_err());
    thread::sleep(Duration::from_millis(50));
    assert!(peer.received().is_empty(), "{:?}", peer.received());
    assert_eq!(c.stats().sent, 0);
}

#[test]
fn rc_is_sent_without_waiting() {
    let peer = Peer::start(Box::new(|_, _, _| {}));
    let mut cfg = config(peer.addr);
    cfg.reply_timeout = Duration::from_secs(3);
    let c = Client::connect(cfg).unwrap();
    let t0 = Instant::now();
    for _ in 0..5 {
        c.rc(0, 20, 0, -10).unwrap();
    }
    assert!(t0.elapsed() < Duration::from_secs(1), "{:?}", t0.elapsed());
    thread::sleep(Duration::from_millis(50));
    assert_eq!(peer.count("rc 0 20 0 -10"), 5);
}

#[test]
fn keepalive_is_sent_only_while_airborne_and_idle() {
    let peer = Peer::obedient("80");
    let mut cfg = config(peer.addr);
    cfg.keepalive = Some(Duration::from_millis(100));
    let c = Client::connect(cfg).unwrap();
    c.enter_sdk_mode().unwrap();
    thread::sleep(Duration::from_millis(350));
    assert_eq!(peer.count("battery?"), 0, "not airborne: no keep-alive");
    c.takeoff().unwrap();
    thread::sleep(Duration::from_millis(650));
    let n = peer.count("battery?");
    assert!((3..=7).contains(&n), "keep-alives in 650 ms at 100 ms: {n}");
    assert_eq!(c.last_battery(), Some(80));
    c.land().unwrap();
    let after_land = peer.count("battery?");
    thread::sleep(Duration::from_millis(350));
    assert_eq!(peer.count("battery?"), after_land, "landed: no keep-alive");
    // Never two in a row without a gap: each followed the previous by at least the interval.
    assert!(c.stats().keepalives as usize >= n);
}

#[test]
fn low_battery_lands_and_refuses_more_flight() {
    let peer = Peer::obedient("12");
    let mut cfg = config(peer.addr);
    cfg.keepalive = Some(Duration::from_millis(100));
    let c = Client::connect(cfg).unwrap();
    c.takeoff().unwrap();
    let deadline = Instant::now() + Duration::from_secs(3);
    while c.is_airborne() && Instant::now() < deadline {
        thread::sleep(Duration::from_millis(10));
    }
    assert!(!c.is_airborne(), "keep-alive read 12 % and landed");
    assert!(c.landed_for_low_battery());
    assert_eq!(peer.count("land"), 1);
    let e = c.takeoff().unwrap_err();
    assert!(
        matches!(
            e,
            TelloError::LowBattery {
                percent: 12,
                threshold: 15
            }
        ),
        "{e}"
    );
    assert_eq!(peer.count("takeoff"), 1, "second takeoff not sent");
}

#[test]
fn observed_state_reports_low_battery_and_the_caller_lands_once() {
    let peer = Peer::obedient("90");
    let c = Client::connect(config(peer.addr)).unwrap();
    c.takeoff().unwrap();
    let s = State::parse(b"pitch:0;roll:0;yaw:0;h:80;bat:30;").unwrap();
    c.observe_state(&s).unwrap();
    assert!(c.is_airborne());
    // Exactly at the 15 % limit: still flying.
    let s = State::parse(b"pitch:0;roll:0;yaw:0;h:80;bat:15;").unwrap();
    c.observe_state(&s).unwrap();
    assert_eq!(c.battery_below_limit(), None);
    let s = State::parse(b"pitch:0;roll:0;yaw:0;h:80;bat:14;").unwrap();
    assert!(matches!(
        c.observe_state(&s),
        Err(TelloError::LowBattery { percent: 14, .. })
    ));
    // Reporting is not landing: the caller has one landing path for every reason.
    assert!(c.is_airborne());
    assert_eq!(peer.count("land"), 0);
    c.land_safely().unwrap();
    assert!(!c.is_airborne());
    assert_eq!(peer.count("land"), 1);
}

/// A drone that never finishes `forward 500` by itself; a `stop` cuts it short and, as a Tello
/// does, answers the cut move before the stop. Everything else is answered `ok` at once.
fn endless_forward() -> Peer {
    let mut moving = false;
    Peer::start(Box::new(move |text, from, s| {
        if text == "forward 500" {
            moving = true;
            return;
        }
        if text == "stop" && std::mem::take(&mut moving) {
            s.send_to(b"ok", from).unwrap();
        }
        s.send_to(b"ok", from).unwrap();
    }))
}

#[test]
fn land_safely_abandons_a_movement_in_flight() {
    // The drone never finishes the move, but hovers and lands on request.
    let peer = endless_forward();
    let mut cfg = config(peer.addr);
    cfg.assumed_speed_cm_s = 10; // forward 500: 50 s timeout
    let c = Client::connect(cfg).unwrap();
    c.takeoff().unwrap();
    let c2 = c.clone();
    let mover = thread::spawn(move || c2.send(&cmd("forward 500")));
    thread::sleep(Duration::from_millis(150));
    let t0 = Instant::now();
    c.land_safely().unwrap();
    assert!(t0.elapsed() < Duration::from_secs(2), "{:?}", t0.elapsed());
    let r = mover.join().unwrap();
    assert!(matches!(r, Err(TelloError::Aborted { .. })), "{r:?}");
    assert!(!c.is_airborne());
    assert_eq!(peer.received(), ["takeoff", "forward 500", "stop", "land"]);
    // On the ground the safety path sends nothing.
    c.land_safely().unwrap();
    assert_eq!(peer.received().len(), 4);
}

#[test]
fn a_command_waiting_its_turn_is_dropped_by_a_safety_landing() {
    // forward 500 never finishes; a second command waits behind it; then the safety landing.
    let peer = endless_forward();
    let mut cfg = config(peer.addr);
    cfg.assumed_speed_cm_s = 10;
    let c = Client::connect(cfg).unwrap();
    c.takeoff().unwrap();
    let (c1, c2) = (c.clone(), c.clone());
    let mover = thread::spawn(move || c1.send(&cmd("forward 500")));
    thread::sleep(Duration::from_millis(100));
    let waiting = thread::spawn(move || c2.send(&cmd("cw 90")));
    thread::sleep(Duration::from_millis(100));
    c.land_safely().unwrap();
    assert!(matches!(
        mover.join().unwrap(),
        Err(TelloError::Aborted { .. })
    ));
    assert!(matches!(
        waiting.join().unwrap(),
        Err(TelloError::Aborted { .. })
    ));
    thread::sleep(Duration::from_millis(50));
    assert_eq!(peer.received(), ["takeoff", "forward 500", "stop", "land"]);
}

#[test]
fn land_safely_retries_land() {
    let mut lands = 0;
    let peer = Peer::start(Box::new(move |text, from, s| {
        if text == "land" {
            lands += 1;
            if lands < 3 {
                return; // lost
            }
        }
        s.send_to(b"ok", from).unwrap();
    }));
    let c = Client::connect(config(peer.addr)).unwrap();
    c.takeoff().unwrap();
    c.land_safely().unwrap();
    assert_eq!(peer.count("land"), 3);
    assert!(!c.is_airborne());
}

#[test]
fn emergency_does_not_wait_for_the_command_in_flight() {
    let peer = Peer::start(Box::new(|text, from, s| {
        if text == "emergency" || text == "takeoff" {
            s.send_to(b"ok", from).unwrap();
        }
    }));
    let mut cfg = config(peer.addr);
    cfg.assumed_speed_cm_s = 10;
    let c = Client::connect(cfg).unwrap();
    c.takeoff().unwrap();
    let c2 = c.clone();
    let mover = thread::spawn(move || c2.send(&cmd("up 300")));
    thread::sleep(Duration::from_millis(100));
    let t0 = Instant::now();
    let reply = c.emergency().unwrap();
    assert!(t0.elapsed() < Duration::from_secs(2));
    assert_eq!(reply, Some(Reply::Ok));
    assert!(!c.is_airborne());
    assert!(matches!(
        mover.join().unwrap(),
        Err(TelloError::Aborted { .. })
    ));
}

#[test]
fn timeouts_scale_with_the_command() {
    let cfg = ClientConfig::default();
    let t = |s: &str, speed| cfg.timeout_for(&cmd(s), speed);
    assert!(t("takeoff", 10) >= Duration::from_secs(15));
    assert!(t("forward 500", 10) > t("forward 20", 10));
    assert!(t("forward 500", 10) > t("forward 500", 100));
    // 60 cm at 10 cm/s takes 6 s: the timeout must leave room (the original's 7 s did not).
    assert!(t("forward 60", 10) >= Duration::from_secs(10));
    assert!(t("cw 360", 10) > t("cw 10", 10));
    assert_eq!(t("battery?", 10), cfg.read_timeout);
}

#[test]
fn bind_failure_names_the_port() {
    let taken = UdpSocket::bind("127.0.0.1:0").unwrap();
    let mut cfg = config("127.0.0.1:9".parse().unwrap());
    cfg.bind = taken.local_addr().unwrap();
    let e = Client::connect(cfg).err().unwrap();
    assert!(e.to_string().contains("another program"), "{e}");
}

/// A `land` answered `ok` while the telemetry still showed the drone up, then the telemetry
/// stalled: the `ok` cannot be trusted, and every later `land` is answered `error Motor stop`,
/// which a Tello says with its motors off. That ends the landing at once, not at its deadline
/// ("landing failed" after 4 s here, 30 s by default).
#[test]
fn land_answered_motor_stop_ends_the_landing_as_down() {
    let mut lands = 0;
    let peer = Peer::start(Box::new(move |text, from, s| {
        let reply: &[u8] = match text {
            "land" => {
                lands += 1;
                if lands == 1 {
                    b"ok"
                } else {
                    b"error Motor stop"
                }
            }
            _ => b"ok",
        };
        s.send_to(reply, from).unwrap();
    }));
    let mut cfg = config(peer.addr);
    cfg.landing_retry_for = Duration::from_secs(4);
    let c = Client::connect(cfg).unwrap();
    let (telemetry, feed) = hopdrone::tello::state::Telemetry::manual();
    c.attach_telemetry(telemetry);
    c.takeoff().unwrap();
    // Up, then nothing more: the telemetry stalls.
    let up = State::parse_str("h:80;tof:90;bat:80;vgx:0;vgy:0;vgz:0;").unwrap();
    feed.publish(up, peer.addr);
    let t = Instant::now();
    let landed = c.land_safely();
    assert!(landed.is_ok(), "{landed:?}");
    assert!(t.elapsed() < Duration::from_secs(3), "{:?}", t.elapsed());
    assert!(peer.count("land") >= 2, "{:?}", peer.received());
    assert!(!c.is_airborne());
    let steps = c.take_landing_steps();
    assert!(
        steps.iter().any(|s| matches!(s, hopdrone::tello::client::LandingStep::Note { text } if text.contains("motors are off"))),
        "{steps:?}"
    );
}

//! The simulator's camera stream over loopback: rendered, encoded, packetized like a Tello,
//! decoded and detected on the receiving side (127.0.0.1 only).

use std::net::UdpSocket;
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

use hopdrone::detect::{Detector, DetectorConfig};
use hopdrone::grid::{BitGrid, GridSize};
use hopdrone::render::MarkerTruth;
use hopdrone::tello::client::{Client, ClientConfig};
use hopdrone::tello::sim::scenario::MarkerSpec;
use hopdrone::tello::sim::video::{RenderedVideo, VideoSettings, MAX_DATAGRAM};
use hopdrone::tello::sim::{DriftSpec, Scenario, SimConfig, Simulator};
use hopdrone::video::nal::split_all;
use hopdrone::video::{Decoder, FrameAssembler};

fn pattern() -> BitGrid {
    // A fixed, asymmetric pattern (no rotation of it equals another).
    let mut bits = Vec::new();
    let mut x: u32 = 12345;
    for _ in 0..100 {
        x = x.wrapping_mul(1_103_515_245).wrapping_add(12345);
        bits.push((x >> 16) & 1 == 1);
    }
    BitGrid::new(GridSize::DEFAULT, bits).unwrap()
}

/// The test's video port on loopback, with a short read timeout for the receive loops.
fn video_socket() -> UdpSocket {
    let sock = UdpSocket::bind("127.0.0.1:0").unwrap();
    sock.set_read_timeout(Some(Duration::from_millis(100)))
        .unwrap();
    sock
}

/// A test simulator's settings (time scale `scale`), streaming `backend`'s camera at `fps` to
/// `rx`.
fn camera_config(
    rx: &UdpSocket,
    backend: &std::sync::Arc<RenderedVideo>,
    scale: f64,
    fps: u32,
) -> SimConfig {
    let mut cfg = SimConfig::for_tests(scale, 9);
    cfg.video_port = rx.local_addr().unwrap().port();
    cfg.fps = fps;
    cfg.video = Some(backend.clone());
    cfg
}

/// A client of `sim` in SDK mode, without keep-alive (the tests send all the commands).
fn sdk_client(sim: &Simulator) -> Client {
    let client = Client::connect(ClientConfig {
        drone: sim.command_addr(),
        bind: "127.0.0.1:0".parse().unwrap(),
        keepalive: None,
        ..ClientConfig::default()
    })
    .unwrap();
    client.enter_sdk_mode().unwrap();
    client
}

/// Receives datagrams until `frames` pictures have been assembled or `timeout` passes.
fn receive(sock: &UdpSocket, frames: usize, timeout: Duration) -> (Vec<Vec<u8>>, Vec<Vec<u8>>) {
    let mut datagrams = Vec::new();
    let mut units = Vec::new();
    let mut asm = FrameAssembler::tello();
    let mut buf = [0u8; 2048];
    let deadline = Instant::now() + timeout;
    while units.len() < frames && Instant::now() < deadline {
        if let Ok((n, _)) = sock.recv_from(&mut buf) {
            datagrams.push(buf[..n].to_vec());
            asm.push_datagram(&buf[..n], Instant::now());
            while let Some(u) = asm.pop() {
                if u.has_picture() {
                    units.push(u.to_annex_b());
                }
            }
        }
    }
    (datagrams, units)
}

#[test]
fn streamon_sends_decodable_h264_of_the_camera_view() {
    let video_rx = video_socket();
    let grid = pattern();
    let mut sc = Scenario::builtin();
    sc.camera.noise_sigma = 1.0;
    sc.markers = vec![MarkerSpec {
        name: "ahead".into(),
        bits: Some(grid.to_bit_string()),
        rows: Some(10),
        cols: Some(10),
        size_m: 0.2,
        position: [0.0, 1.2, 0.85],
        yaw_deg: 180.0,
        pitch_deg: 0.0,
        roll_deg: 0.0,
        quiet_cells: 2,
        show_after: None,
        hide_after: None,
    }];
    let backend = RenderedVideo::new(VideoSettings::default());
    let mut cfg = camera_config(&video_rx, &backend, 4.0, 10);
    // Receiving and decoding 25 frames between takeoff and the next move takes about 12
    // simulated seconds, and more on a loaded machine: no auto-land in the middle of it.
    cfg.auto_land_after = Duration::from_secs(600);
    let sim = Simulator::start(cfg, sc).unwrap();
    let client = Client::connect(ClientConfig {
        drone: sim.command_addr(),
        bind: "127.0.0.1:0".parse().unwrap(),
        takeoff_land_timeout: Duration::from_secs(5),
        keepalive: None,
        ..ClientConfig::default()
    })
    .unwrap();
    client.enter_sdk_mode().unwrap();
    client.takeoff().unwrap();
    client.send_text("streamon").unwrap();

    // 25 frames at 10 fps: IDRs at frames 0, 10 and 20.
    let (datagrams, units) = receive(&video_rx, 25, Duration::from_secs(10));
    assert!(units.len() >= 25, "only {} frames arrived", units.len());
    assert!(datagrams.iter().all(|d| d.len() <= MAX_DATAGRAM));
    assert!(
        datagrams.iter().any(|d| d.len() == MAX_DATAGRAM),
        "frames span datagrams"
    );
    // Each frame ends with a datagram shorter than 1460 bytes: the assembler's rule found
    // exactly as many pictures as the short datagrams that carry slices.
    let idrs: Vec<usize> = units
        .iter()
        .enumerate()
        .filter(|(_, u)| split_all(u).iter().any(|n| n.nal_type() == 5))
        .map(|(i, _)| i)
        .collect();
    assert!(idrs.len() >= 3, "IDR frames at {idrs:?}");
    assert!(
        idrs.windows(2).all(|w| w[1] - w[0] <= 10),
        "an IDR at least every second: {idrs:?}"
    );
    for &i in &idrs {
        let types: Vec<u8> = split_all(&units[i]).iter().map(|n| n.nal_type()).collect();
        let sps = types.iter().position(|&t| t == 7);
        let pps = types.iter().position(|&t| t == 8);
        let idr = types.iter().position(|&t| t == 5);
        assert!(
            sps.is_some() && pps.is_some() && sps < idr && pps < idr,
            "SPS/PPS before the IDR: {types:?}"
        );
    }

    // Decode every frame; the marker ahead is detected with its bits.
    let mut dec = Decoder::new().unwrap();
    let det = Detector::new(DetectorConfig::default());
    let mut decoded = 0;
    let mut found = 0;
    let mut side = 0.0f32;
    for u in &units {
        if let Ok(Some(img)) = dec.decode(u) {
            assert_eq!((img.width(), img.height()), (960, 720));
            decoded += 1;
            if let Some(d) = det.detect(&img).iter().find(|d| d.bits == grid) {
                found += 1;
                side = (d.corners[1] - d.corners[0]).length();
            }
        }
    }
    assert_eq!(decoded, units.len(), "every frame decodes");
    assert!(
        found >= units.len() * 9 / 10,
        "marker read in {found} of {decoded} frames"
    );
    // 0.2 m at 1.2 m: about 921 · 0.2 / 1.2 ≈ 154 px.
    assert!((side - 154.0).abs() < 10.0, "side {side}");

    // Flying closer makes the marker bigger in the stream.
    client.send_text("forward 60").unwrap();
    // Frames keep queueing in the socket meanwhile; decode them all in order and keep the last.
    let (_, more) = receive(&video_rx, 12, Duration::from_secs(6));
    let mut near_side = 0.0f32;
    for u in &more {
        if let Ok(Some(img)) = dec.decode(u) {
            if let Some(d) = det.detect(&img).iter().find(|d| d.bits == grid) {
                near_side = (d.corners[1] - d.corners[0]).length();
            }
        }
    }
    // At 0.6 m: about 307 px.
    assert!((near_side - 307.0).abs() < 20.0, "near side {near_side}");

    let c = &backend.counters;
    let frames = c.frames.load(Ordering::Relaxed).max(1);
    eprintln!(
        "sim video: {} frames, {} IDR, {:.1} ms render+encode per frame",
        frames,
        c.idr_frames.load(Ordering::Relaxed),
        c.work_us.load(Ordering::Relaxed) as f64 / frames as f64 / 1000.0
    );

    // streamoff stops the stream.
    client.send_text("streamoff").unwrap();
    std::thread::sleep(Duration::from_millis(300));
    while video_rx.recv_from(&mut [0u8; 2048]).is_ok() {}
    let (after, _) = receive(&video_rx, 1, Duration::from_millis(400));
    assert!(
        after.is_empty(),
        "{} datagrams after streamoff",
        after.len()
    );
    client.land().unwrap();
}

/// Flies the built-in mission's steps in `sc` and hands each step's card, as the camera sees
/// it when the step is due, to `check`.
fn fly_the_course(mut sc: Scenario, check: &dyn Fn(&str, &MarkerTruth)) {
    let grid = pattern();
    assert!(sc.resolve_patterns(|_| Some(grid.clone())).is_empty());
    let view = hopdrone::tello::sim::video::WorldView::new(&sc, VideoSettings::default());
    let sim = Simulator::start(SimConfig::for_tests(50.0, 9), sc.clone()).unwrap();
    let client = sdk_client(&sim);
    // (marker expected in view, the commands it triggers): the built-in mission, so the course
    // and the mission cannot drift apart.
    let mission = hopdrone::pilot::Mission::builtin();
    let steps: Vec<(&str, Vec<String>)> = mission
        .bindings
        .iter()
        .filter(|b| !b.commands.is_empty())
        .map(|b| {
            (
                b.name.as_str(),
                b.commands.iter().map(|c| c.to_string()).collect(),
            )
        })
        .collect();
    assert_eq!(steps.len(), 7);
    for (name, commands) in steps {
        let (pose, shown) = sim.camera_feed().view();
        // Geometry of every marker; `shown` says which cards are up.
        let truths = view.scene(&pose, 0).truths();
        let visible: Vec<&str> = sc
            .markers
            .iter()
            .zip(&shown)
            .zip(&truths)
            .filter(|((_, s), t)| **s && t.visible)
            .map(|((m, _), _)| m.name.as_str())
            .collect();
        assert_eq!(visible, [name], "before '{name}' at {pose:?}");
        let i = sc.markers.iter().position(|m| m.name == name).unwrap();
        check(name, &truths[i]);
        for c in &commands {
            client.send_text(c).unwrap();
        }
    }
    assert!(!sim.status().flying);
}

#[test]
fn the_builtin_course_shows_the_right_marker_before_each_step() {
    // Flown exactly, each card is straight ahead.
    let exact = Scenario {
        drift: DriftSpec::off(),
        ..Scenario::builtin()
    };
    fly_the_course(exact, &|name, t| {
        let cx: f32 = t.corners.iter().map(|c| c.x).sum::<f32>() / 4.0;
        assert!((cx - 480.0).abs() < 60.0, "'{name}' off-centre: {cx}");
        assert!(t.side_px > 120.0, "'{name}' too small: {}", t.side_px);
    });
    // With drift (the default), off-centre but wholly in view, well inside the frame.
    fly_the_course(Scenario::builtin(), &|name, t| {
        let margin = t
            .corners
            .iter()
            .map(|c| c.x.min(960.0 - c.x).min(c.y).min(720.0 - c.y))
            .fold(f32::INFINITY, f32::min);
        assert!(margin > 60.0, "'{name}' {margin} px from the edge");
        assert!(t.side_px > 120.0, "'{name}' too small: {}", t.side_px);
    });
}

#[test]
fn an_idr_leaves_at_least_once_a_second_when_frames_fall_behind() {
    // 120 fps of 1920×1440 is more than rendering and encoding keep up with, so frames are
    // dropped and an IDR period of 120 frames would last seconds: the clock must force them.
    // The realistic camera renders every frame anew (an unchanged view is otherwise reused).
    let video_rx = video_socket();
    let mut scenario = Scenario::builtin();
    scenario.camera.realistic = true;
    let backend = RenderedVideo::new(VideoSettings {
        width: 1920,
        height: 1440,
        ..VideoSettings::default()
    });
    let cfg = camera_config(&video_rx, &backend, 1.0, 120);
    let sim = Simulator::start(cfg, scenario).unwrap();
    let client = sdk_client(&sim);
    client.send_text("streamon").unwrap();

    let mut asm = FrameAssembler::tello();
    let mut buf = [0u8; 2048];
    // (arrival, pictures since the previous IDR) of each IDR.
    let mut idrs: Vec<(Instant, usize)> = Vec::new();
    let mut since = 0usize;
    let start = Instant::now();
    while start.elapsed() < Duration::from_millis(3500) {
        if let Ok((n, _)) = video_rx.recv_from(&mut buf) {
            asm.push_datagram(&buf[..n], Instant::now());
            while let Some(u) = asm.pop() {
                if u.is_idr() {
                    idrs.push((u.arrived, since));
                    since = 0;
                } else if u.has_picture() {
                    since += 1;
                }
            }
        }
    }
    client.send_text("streamoff").unwrap();
    let sent = backend.counters.frames.load(Ordering::Relaxed);
    assert!(
        sent < 120 * 3,
        "{sent} frames in 3.5 s: the machine kept up, nothing to test"
    );
    assert!(idrs.len() >= 3, "{} IDRs in 3.5 s", idrs.len());
    let gaps: Vec<f64> = idrs
        .windows(2)
        .map(|w| (w[1].0 - w[0].0).as_secs_f64())
        .collect();
    // One second plus the frame in the making (slow on a loaded machine) and delivery.
    assert!(gaps.iter().all(|&g| g < 1.6), "gaps between IDRs {gaps:?}");
    assert!(
        idrs[1..].iter().all(|&(_, n)| n < 119),
        "the clock, not the 120-frame period, made them: {idrs:?}"
    );
}

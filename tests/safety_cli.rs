//! The binary's safety exits on loopback (127.0.0.1 only): `hopdrone demo`'s own exit code, and
//! Ctrl-C (SIGINT) or SIGTERM landing the drone with exit code 130 or 143.

use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_hopdrone");

#[test]
fn demo_exits_0_when_the_mission_completes() {
    let out = Command::new(BIN)
        .args(["-q", "demo", "--time-scale", "4"])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{stdout}");
    assert!(stdout.contains("mission completed and landed"), "{stdout}");
}

#[test]
fn demo_exits_1_when_the_mission_does_not_complete() {
    // A battery below the limit: take-off is held, and the demo gives up after 3 s.
    let dir = std::env::temp_dir().join(format!("hopdrone-safety-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scenario = dir.join("low.toml");
    std::fs::write(&scenario, "[drone]\nbattery = 12\n").unwrap();
    let out = Command::new(BIN)
        .args([
            "-q",
            "demo",
            "--time-scale",
            "4",
            "--timeout",
            "3",
            "--scenario",
        ])
        .arg(&scenario)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}");
    assert!(stdout.contains("NOT completed"), "{stdout}");
    assert!(
        stdout.contains("below the 15 % limit"),
        "the hold says why: {stdout}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// Starts the demo, waits until the drone is up, sends `signal`, and returns the exit code
/// and the output.
fn signal_after_take_off(signal: i32) -> (Option<i32>, String) {
    let mut child = Command::new(BIN)
        .args(["-q", "demo", "--time-scale", "1"])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let stdout = child.stdout.take().unwrap();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(stdout).lines().map_while(Result::ok) {
            let _ = tx.send(line);
        }
    });
    let mut seen = String::new();
    let deadline = Instant::now() + Duration::from_secs(60);
    let mut sent = false;
    while let Ok(line) = rx.recv_timeout(deadline.saturating_duration_since(Instant::now())) {
        seen.push_str(&line);
        seen.push('\n');
        // The take-off's reply: the drone is airborne.
        if !sent && line.contains("<- takeoff: ok") {
            // SAFETY: kill(2) on our own child.
            unsafe {
                libc::kill(child.id() as i32, signal);
            }
            sent = true;
        }
    }
    let status = child.wait().unwrap();
    assert!(sent, "the drone never took off: {seen}");
    (status.code(), seen)
}

#[test]
fn ctrl_c_lands_and_exits_130() {
    let (code, out) = signal_after_take_off(libc::SIGINT);
    assert_eq!(code, Some(130), "{out}");
    assert!(out.contains("LANDING: cancelled"), "{out}");
    assert!(out.contains("landed true"), "the simulator is down: {out}");
}

#[test]
fn sigterm_lands_and_exits_143() {
    let (code, out) = signal_after_take_off(libc::SIGTERM);
    assert_eq!(code, Some(143), "{out}");
    assert!(out.contains("LANDING: cancelled"), "{out}");
}

#[test]
fn a_huge_timeout_is_an_error_that_names_the_flag() {
    let out = Command::new(BIN)
        .args([
            "tello",
            "--drone",
            "127.0.0.1:9",
            "--timeout",
            "1e30",
            "battery?",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--timeout"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn an_h264_file_in_which_nothing_decodes_exits_1_and_says_so() {
    let dir = std::env::temp_dir().join(format!("hopdrone-h264-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut checked = 0;
    // Random bytes, and a stream cut inside its first SPS.
    let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
    let random: Vec<u8> = (0..20_000)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x as u8
        })
        .collect();
    for (name, bytes) in [
        ("random.h264", random),
        ("cut.h264", vec![0, 0, 0, 1, 0x67, 0x42, 0x00]),
    ] {
        let p = dir.join(name);
        std::fs::write(&p, bytes).unwrap();
        let out = Command::new(BIN).arg("detect").arg(&p).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{name}: {err}");
        assert!(
            err.contains("no picture in it could be decoded"),
            "{name}: {err}"
        );
        assert!(!err.contains("panicked"), "{err}");
        checked += 1;
    }
    assert_eq!(checked, 2);
    std::fs::remove_dir_all(&dir).ok();
}

fn crc32(data: &[u8]) -> u32 {
    let mut c = !0u32;
    for &b in data {
        c ^= b as u32;
        for _ in 0..8 {
            c = if c & 1 != 0 {
                (c >> 1) ^ 0xedb8_8320
            } else {
                c >> 1
            };
        }
    }
    !c
}

#[test]
fn an_image_over_the_memory_limit_is_too_large_not_unreadable() {
    // A real 1×1 PNG whose header then claims 60000×60000 pixels (3.6 GB once decoded).
    let mut png = Vec::new();
    image::GrayImage::new(1, 1)
        .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .unwrap();
    // IHDR: length (4) 'IHDR' (4) width (4) height (4) ... starting after the 8-byte signature.
    png[16..20].copy_from_slice(&60_000u32.to_be_bytes());
    png[20..24].copy_from_slice(&60_000u32.to_be_bytes());
    let crc = crc32(&png[12..29]);
    png[29..33].copy_from_slice(&crc.to_be_bytes());
    let p = std::env::temp_dir().join(format!("hopdrone-huge-{}.png", std::process::id()));
    std::fs::write(&p, &png).unwrap();
    let out = Command::new(BIN).arg("detect").arg(&p).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("too large"), "{err}");
    assert!(!err.contains("not a readable image"), "{err}");
    std::fs::remove_file(&p).ok();
}

fn free_udp_port() -> u16 {
    std::net::UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

/// A simulator with no card in view: `fly` says what it waits for every 5 s, and `--timeout`
/// ends the flight, which never took off, with exit 1 and that as its last line.
#[test]
fn fly_with_no_marker_says_what_it_waits_for_and_gives_up_at_its_timeout() {
    let dir = std::env::temp_dir().join(format!("hopdrone-fly-timeout-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scenario = dir.join("empty.toml");
    std::fs::write(&scenario, "markers = []\n").unwrap();
    let (port, state, video) = (free_udp_port(), free_udp_port(), free_udp_port());
    let mut sim = Command::new(BIN)
        .args([
            "-q",
            "sim",
            "--bind",
            "127.0.0.1",
            "--fps",
            "10",
            "--duration",
            "40",
        ])
        .args(["--port", &port.to_string()])
        .args(["--state-port", &state.to_string()])
        .args(["--video-port", &video.to_string()])
        .arg("--scenario")
        .arg(&scenario)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let started = Instant::now();
    let out = Command::new(BIN)
        .args(["-q", "fly", "--listen", "127.0.0.1", "--timeout", "11"])
        .args(["--drone", &format!("127.0.0.1:{port}")])
        .args(["--state-port", &state.to_string()])
        .args(["--video-port", &video.to_string()])
        .output()
        .unwrap();
    let took = started.elapsed();
    let _ = sim.kill();
    let _ = sim.wait();
    std::fs::remove_dir_all(&dir).ok();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}");
    let waiting: Vec<&str> = stdout
        .lines()
        .filter(|l| {
            l.starts_with("note: waiting for 'takeoff' (on the ground): nothing fired for ")
        })
        .collect();
    assert!(waiting.len() >= 2, "a notice every 5 s: {stdout}");
    assert!(
        waiting
            .iter()
            .all(|l| l.contains(" frames, no marker in them")),
        "frames come, with nothing in them: {stdout}"
    );
    assert!(
        stdout.contains("finished: stopped: no pattern fired for 11 s (the timeout)"),
        "{stdout}"
    );
    assert_eq!(
        stdout.lines().last(),
        Some("on the ground: the drone never took off"),
        "{stdout}"
    );
    assert!(took < Duration::from_secs(30), "{took:?}");
}

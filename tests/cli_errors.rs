//! Every user-facing failure of the `hopdrone` binary names the thing and says what to do, and
//! exits with status 1 (2 for command-line usage, clap's convention). Each test runs the built
//! binary. Network: loopback only; every drone address given is 127.0.0.1.

mod common_cli;
use common_cli::*;

use std::net::UdpSocket;
use std::path::Path;
use std::process::{Child, Output, Stdio};
use std::time::{Duration, Instant};

/// Runs `args`, expects failure with `code`, and returns stderr.
fn fails(args: &[&str], code: i32) -> String {
    let out: Output = hopdrone().args(args).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(code), "{args:?}: stderr {stderr}");
    stderr
}

fn has(stderr: &str, parts: &[&str]) {
    for p in parts {
        assert!(stderr.contains(p), "missing {p:?} in: {stderr}");
    }
}

/// A free loopback UDP port (bound, then released).
fn free_port() -> u16 {
    UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

#[test]
fn a_missing_image_is_named() {
    let e = fails(&["detect", "/nonexistent/hopdrone/x.png"], 1);
    has(&e, &["/nonexistent/hopdrone/x.png"]);
}

#[test]
fn an_image_that_does_not_decode_is_named_with_the_formats_read() {
    let d = temp_dir("undecodable");
    let p = d.join("broken.png");
    std::fs::write(&p, b"\x89PNG\r\n\x1a\nthis is not a png").unwrap();
    let e = fails(&["detect", p.to_str().unwrap()], 1);
    has(&e, &["broken.png", "PNG or JPEG"]);
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

#[test]
fn toml_mistakes_give_file_line_and_column() {
    let d = temp_dir("toml");
    // A missing quote on line 3.
    let bad = "name = \"course\"\n\n[[pattern]]\nname = \"takeoff\nbits = \"1010\"\n";
    let m = write(&d, "mission.toml", bad);
    let e = fails(&["mission", "show", &m], 1);
    has(&e, &["mission.toml", "line 4", "column"]);

    let s = write(&d, "scenario.toml", "seed = 7\n[drone]\nbattery = = 3\n");
    let e = fails(&["sim", "--scenario", &s, "--show-scenario"], 1);
    has(&e, &["scenario.toml", "line 3", "column"]);

    let p = write(
        &d,
        "patterns.toml",
        "size = \"4x4\"\n[[pattern]\nname = \"a\"\n",
    );
    let e = fails(&["patterns", "show", &p], 1);
    has(&e, &["patterns.toml", "line 2", "column"]);
}

#[test]
fn an_unknown_field_is_named() {
    let d = temp_dir("field");
    let s = write(&d, "scenario.toml", "[drone]\nbatery = 3\n");
    let e = fails(&["sim", "--scenario", &s, "--show-scenario"], 1);
    has(&e, &["batery", "line 2"]);
}

#[test]
fn an_unknown_pattern_name_in_a_mission_lists_the_known_ones() {
    let d = temp_dir("unknown-pattern");
    write(
        &d,
        "patterns.toml",
        "size = \"4x4\"\n[[pattern]]\nname = \"up\"\nbits = \"1010 0101 1010 0101\"\n",
    );
    let m = write(
        &d,
        "mission.toml",
        "patterns = \"patterns.toml\"\n[[pattern]]\nname = \"dwn\"\ncommands = [\"down 30\"]\n",
    );
    let e = fails(&["mission", "show", &m], 1);
    has(&e, &["'dwn'", "it has: up"]);
}

#[test]
fn a_bad_command_in_a_mission_is_found_on_the_ground() {
    let d = temp_dir("bad-command");
    let m = write(
        &d,
        "mission.toml",
        "size = \"4x4\"\n[[pattern]]\nname = \"a\"\nbits = \"1010 0101 1010 0101\"\ncommands = [\"forward 900\"]\n",
    );
    let e = fails(&["mission", "show", &m], 1);
    has(&e, &["'a'", "forward 900"]);
}

#[test]
fn an_address_that_does_not_parse_is_named_with_an_example() {
    let e = fails(
        &["tello", "--drone", "127.0.0.300", "command", "battery?"],
        1,
    );
    has(&e, &["'127.0.0.300' is not an address", "127.0.0.1:8889"]);
    let e = fails(
        &["fly", "--drone", "tello.local:x", "--listen", "127.0.0.1"],
        1,
    );
    has(&e, &["'tello.local:x' is not an address"]);
}

#[test]
fn a_port_in_use_is_named_with_the_way_out() {
    // Something already holds the state port: the usual cause of "no state packets".
    let holder = UdpSocket::bind("127.0.0.1:0").unwrap();
    let port = holder.local_addr().unwrap().port().to_string();
    let drone = format!("127.0.0.1:{}", free_port());
    let e = fails(
        &[
            "tello",
            "--drone",
            &drone,
            "--state-port",
            &port,
            "--timeout",
            "0.5",
            "state",
        ],
        1,
    );
    has(&e, &[&port]);
    assert!(e.contains("in use") || e.contains("another program"), "{e}");

    let e = fails(
        &[
            "fly",
            "--drone",
            &drone,
            "--listen",
            "127.0.0.1",
            "--state-port",
            &port,
        ],
        1,
    );
    has(&e, &[&port]);
    assert!(e.contains("in use") || e.contains("another program"), "{e}");
}

#[test]
fn no_reply_from_the_drone_asks_about_the_wifi() {
    // A socket that never answers stands in for a drone that is off or out of reach.
    let silent = UdpSocket::bind("127.0.0.1:0").unwrap();
    let drone = format!("127.0.0.1:{}", silent.local_addr().unwrap().port());
    let t = Instant::now();
    let e = fails(
        &[
            "tello",
            "--drone",
            &drone,
            "--timeout",
            "0.3",
            "command",
            "battery?",
        ],
        1,
    );
    has(&e, &["no reply to", &drone, "Wi-Fi"]);
    assert!(
        t.elapsed() < Duration::from_secs(8),
        "gave up after {:?}",
        t.elapsed()
    );
}

/// A simulator on loopback with `battery` %, stopped on drop.
struct Sim {
    child: Child,
    port: u16,
}

impl Sim {
    fn start(name: &str, battery: u32) -> Sim {
        let d = temp_dir(name);
        let s = write(
            &d,
            "scenario.toml",
            &format!("[drone]\nbattery = {battery}\n"),
        );
        let port = free_port();
        let (sp, vp) = (free_port().to_string(), free_port().to_string());
        let child = hopdrone()
            .args(["sim", "--scenario", &s, "--port", &port.to_string()])
            .args([
                "--state-port",
                &sp,
                "--video-port",
                &vp,
                "--fps",
                "5",
                "--duration",
                "30",
            ])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        // Ready when it answers 'command'.
        let probe = UdpSocket::bind("127.0.0.1:0").unwrap();
        probe
            .set_read_timeout(Some(Duration::from_millis(200)))
            .unwrap();
        let t = Instant::now();
        let mut buf = [0u8; 64];
        loop {
            probe.send_to(b"command", ("127.0.0.1", port)).unwrap();
            if probe.recv(&mut buf).is_ok() {
                break;
            }
            assert!(
                t.elapsed() < Duration::from_secs(8),
                "the simulator did not start"
            );
        }
        Sim { child, port }
    }
    fn drone(&self) -> String {
        format!("127.0.0.1:{}", self.port)
    }
}

impl Drop for Sim {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

#[test]
fn the_client_refuses_takeoff_on_low_battery() {
    // 12 %: the drone itself would fly (its limit is 10 %), the client's 15 % limit refuses.
    let sim = Sim::start("battery-client", 12);
    let e = fails(
        &[
            "tello",
            "--drone",
            &sim.drone(),
            "command",
            "battery?",
            "takeoff",
        ],
        1,
    );
    has(&e, &["battery at 12 %", "15 %", "charge the battery"]);
}

#[test]
fn the_drone_refusing_takeoff_says_charge_the_battery() {
    // 5 %: below the drone's own limit; without `battery?` first only the drone can refuse.
    let sim = Sim::start("battery-drone", 5);
    let e = fails(&["tello", "--drone", &sim.drone(), "command", "takeoff"], 1);
    has(&e, &["refused 'takeoff'", "charge the battery"]);
}

#[test]
fn bad_usage_exits_2() {
    let e = fails(&["detect"], 2);
    has(&e, &["Usage"]);
    let e = fails(&["tello", "--timeout", "soon", "command", "sdk?"], 2);
    has(&e, &["--timeout"]);
}

#[test]
fn every_experiment_refuses_bad_output_paths_before_the_work() {
    let d = temp_dir("experiment-outputs");
    let gif = d.join("chart.gif");
    let missing = d.join("no-such-folder").join("table.csv");
    let mut checked = 0;
    // With their default sizes these run for minutes: failing at once shows the check comes first.
    for exp in ["noise", "false-accept", "capacity", "range"] {
        let err = fails(&["experiment", exp, "--plot", gif.to_str().unwrap()], 1);
        has(&err, &["chart.gif", ".svg or .png"]);
        assert!(!gif.exists(), "{exp} wrote {}", gif.display());
        let err = fails(&["experiment", exp, "--csv", missing.to_str().unwrap()], 1);
        has(&err, &["no-such-folder", "does not exist", "create it"]);
        checked += 2;
    }
    assert_eq!(checked, 8);
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn the_scene_experiments_name_a_marker_size_or_frame_count_out_of_range() {
    let mut checked = 0;
    for exp in ["range", "pose"] {
        let e = fails(&["experiment", exp, "--marker-size", "9"], 2);
        has(&e, &["--marker-size", "metres", "did you mean 0.09?"]);
        let e = fails(&["experiment", exp, "--frames", "0"], 1);
        has(&e, &["--frames", "1 to 10000", "0"]);
        checked += 2;
    }
    assert_eq!(checked, 4);
}

#[test]
fn a_marker_size_in_centimetres_is_refused_everywhere_saying_metres() {
    let d = temp_dir("marker-size");
    let mut checked = 0;
    // Every command that takes a marker size in metres, before doing any work.
    for args in [
        &["detect", "x.png", "--marker-size", "20"][..],
        &["render", "scene", "-o", "x.png", "--marker-size", "20"],
        &[
            "calibrate",
            "x.png",
            "--sheet",
            "s.svg",
            "-o",
            "c.toml",
            "--marker-size",
            "20",
        ],
        &["experiment", "pose", "--marker-size", "20"],
    ] {
        let e = fails(args, 2);
        has(&e, &["--marker-size", "metres", "did you mean 0.20?"]);
        checked += 1;
    }
    // The mission file's key, for the whole mission and for one pattern.
    let bits = "01".repeat(50);
    for (key, what) in [
        ("", "mission marker_size"),
        ("p", "pattern 'x': marker_size"),
    ] {
        let text = if key.is_empty() {
            format!("marker_size = 20\n[[pattern]]\nname = \"x\"\nbits = \"{bits}\"\n")
        } else {
            format!("[[pattern]]\nname = \"x\"\nbits = \"{bits}\"\nmarker_size = 20\n")
        };
        let f = write(&d, &format!("size{key}.toml"), &text);
        let e = fails(&["mission", "show", &f], 1);
        has(&e, &[what, "metres", "did you mean 0.20?"]);
        checked += 1;
    }
    // Metres pass.
    let f = write(
        &d,
        "ok.toml",
        &format!("marker_size = 0.2\n[[pattern]]\nname = \"x\"\nbits = \"{bits}\"\n"),
    );
    let out = hopdrone().args(["mission", "show", &f]).output().unwrap();
    assert!(succeeded(&out).contains("name = \"x\""));
    checked += 1;
    assert_eq!(checked, 7);
    std::fs::remove_dir_all(&d).unwrap();
}

//! `--detector FILE.toml` on `fly` and `demo`: bad files are refused before anything flies, with
//! the file and the setting named; a good file's settings are the ones the flight detects with.
//! Network: loopback only (the simulator of `demo`, and a silent socket standing in for a drone).

mod common_cli;
use common_cli::*;

use std::net::UdpSocket;
use std::path::PathBuf;
use std::process::Output;
use std::time::Duration;

fn temp_file(name: &str, text: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hopdrone-fly-detector-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let p = d.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

#[test]
fn bad_detector_files_are_named_with_the_setting_and_nothing_is_sent() {
    // A socket where the drone would be: fly must give up before sending it anything.
    let drone = UdpSocket::bind("127.0.0.1:0").unwrap();
    drone
        .set_read_timeout(Some(Duration::from_millis(300)))
        .unwrap();
    let addr = drone.local_addr().unwrap().to_string();
    let cases: [(&str, &str, &[&str]); 5] = [
        (
            "unknown.toml",
            "decimate = 1\nthreshhold_offset = 3\n",
            &["threshhold_offset", "--show-config"],
        ),
        (
            "type.toml",
            "min_margin = 0.2\ndecimate = \"two\"\n",
            &["'decimate'"],
        ),
        (
            "range.toml",
            "refine_passes = 7\n",
            &["refine_passes", "1 or 2"],
        ),
        ("syntax.toml", "decimate = 1\nmin_margin =\n", &["line 2"]),
        ("missing.toml", "", &["cannot read"]),
    ];
    let mut checked = 0;
    for (name, body, parts) in cases {
        let mut file = temp_file(name, body);
        if name == "missing.toml" {
            file = file.with_file_name("does-not-exist.toml");
        }
        let f = file.to_str().unwrap();
        let runs: [Vec<&str>; 2] = [
            vec![
                "fly",
                "--drone",
                &addr,
                "--listen",
                "127.0.0.1",
                "--detector",
                f,
            ],
            vec!["demo", "--timeout", "5", "--detector", f],
        ];
        for args in runs {
            let out: Output = hopdrone().args(&args).output().unwrap();
            let err = text(&out.stderr);
            assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
            let file_name = file.file_name().unwrap().to_str().unwrap();
            for p in parts.iter().chain([&file_name]) {
                assert!(err.contains(p), "{args:?}: missing {p:?} in {err}");
            }
            assert!(
                !text(&out.stdout).contains("flying"),
                "{args:?}: refused before flying"
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 10);
    let mut buf = [0u8; 64];
    assert!(
        drone.recv(&mut buf).is_err(),
        "fly sent nothing to the drone"
    );
}

/// Runs the demo for `secs` with `settings` as its detector file.
fn demo_with(name: &str, settings: &str, secs: &str) -> (Option<i32>, String) {
    let f = temp_file(name, settings);
    let out = hopdrone()
        .args(["demo", "--time-scale", "4", "--timeout", secs, "--detector"])
        .arg(&f)
        .output()
        .unwrap();
    let stdout = text(&out.stdout);
    assert!(
        stdout.contains("demo: simulated Tello"),
        "{name}: {stdout}{}",
        text(&out.stderr)
    );
    (out.status.code(), stdout)
}

#[test]
fn the_demo_detects_with_the_files_settings() {
    // Full resolution, no small search, and a grid the mission does not use (the mission's
    // patterns decide the grid): the take-off card is still read and fires.
    let (_, readable) = demo_with(
        "readable.toml",
        "decimate = 1\nsmall_search = \"off\"\ngrid = { rows = 6, cols = 6 }\n",
        "10",
    );
    assert!(readable.contains(" saw 'takeoff'"), "{readable}");
    assert!(readable.contains("FIRE 'takeoff'"), "{readable}");
    // Cells of at least 200 px: no card of the course is that close, so nothing is read.
    let (code, blind) = demo_with("blind.toml", "min_cell_px = 200.0\n", "6");
    assert_eq!(code, Some(1), "{blind}");
    assert!(blind.contains("fired: nothing"), "{blind}");
    assert!(!blind.contains(" saw '"), "{blind}");
    assert!(!blind.contains("marker rejected"), "{blind}");
}

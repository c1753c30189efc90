//! `hopdrone sim` and `hopdrone tello` together, as a user runs them (127.0.0.1 only).

use std::net::UdpSocket;
use std::process::{Child, Command, Stdio};
use std::time::Duration;

const BIN: &str = env!("CARGO_BIN_EXE_hopdrone");

fn free_port() -> u16 {
    UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

struct Sim(Child);

impl Drop for Sim {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn start_sim(port: u16, state_port: u16) -> Sim {
    let sim = Sim(Command::new(BIN)
        .args([
            "sim",
            "--bind",
            "127.0.0.1",
            "--port",
            &port.to_string(),
            "--state-port",
            &state_port.to_string(),
            "--video-port",
            &free_port().to_string(),
            "--time-scale",
            "20",
            "--duration",
            "20",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap());
    // Wait until it answers.
    let probe = UdpSocket::bind("127.0.0.1:0").unwrap();
    probe
        .set_read_timeout(Some(Duration::from_millis(100)))
        .unwrap();
    for _ in 0..100 {
        let _ = probe.send_to(b"command", ("127.0.0.1", port));
        if probe.recv_from(&mut [0u8; 64]).is_ok() {
            return sim;
        }
    }
    panic!("simulator did not start");
}

fn tello(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(BIN).arg("tello").args(args).output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).to_string(),
        String::from_utf8_lossy(&out.stderr).to_string(),
    )
}

#[test]
fn tello_cli_flies_the_simulator_and_prints_state() {
    let (port, state_port) = (free_port(), free_port());
    let _sim = start_sim(port, state_port);
    let drone = format!("127.0.0.1:{port}");
    let (code, out, err) = tello(&[
        "--drone",
        &drone,
        "--bind",
        "127.0.0.1:0",
        "command",
        "battery?",
        "takeoff",
        "forward",
        "50",
        "cw 90",
        "land",
    ]);
    assert_eq!(code, 0, "{out}\n{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "> command");
    assert_eq!(lines[1], "< ok");
    assert_eq!(lines[2], "> battery?");
    let bat: i32 = lines[3].trim_start_matches("< ").parse().unwrap();
    assert!((80..=90).contains(&bat), "{bat}");
    assert_eq!(
        &lines[4..],
        [
            "> takeoff",
            "< ok",
            "> forward 50",
            "< ok",
            "> cw 90",
            "< ok",
            "> land",
            "< ok"
        ]
    );

    let sp = state_port.to_string();
    let (code, out, err) = tello(&[
        "--drone",
        &drone,
        "--bind",
        "127.0.0.1:0",
        "--state-port",
        &sp,
        "--count",
        "3",
        "state",
    ]);
    assert_eq!(code, 0, "{out}\n{err}");
    let states: Vec<&str> = out.lines().collect();
    assert_eq!(states.len(), 3, "{out}");
    assert!(
        states
            .iter()
            .all(|l| l.starts_with("bat ") && l.contains("h 0 cm")),
        "{out}"
    );
}

#[test]
fn tello_cli_errors_say_what_to_do() {
    // Out of range: refused before anything is sent.
    let (code, _, err) = tello(&["--drone", "127.0.0.1:9", "forward", "5"]);
    assert_eq!(code, 1);
    assert!(err.contains("out of range 20..=500"), "{err}");
    // Nobody there: the hint about the Wi-Fi.
    let (code, _, err) = tello(&[
        "--drone",
        &format!("127.0.0.1:{}", free_port()),
        "--bind",
        "127.0.0.1:0",
        "--timeout",
        "0.2",
        "command",
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("Tello's Wi-Fi"), "{err}");
    // A local port already in use.
    let taken = UdpSocket::bind("127.0.0.1:0").unwrap();
    let bind = taken.local_addr().unwrap().to_string();
    let (code, _, err) = tello(&["--drone", "127.0.0.1:9", "--bind", &bind, "command"]);
    assert_eq!(code, 1);
    assert!(err.contains("another program"), "{err}");
    let (code, _, err) = tello(&["--drone", "the-drone", "command"]);
    assert_eq!(code, 1);
    assert!(err.contains("IP or IP:PORT"), "{err}");
}

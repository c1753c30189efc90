//! What lies outside the flight loop cannot take the landing away: `hopdrone fly` as a child
//! process against a simulated Tello in this process (127.0.0.1 only), with its stdout a pipe
//! whose reader dies, a pipe nobody reads, or a terminal that is closed, and signals at awkward
//! moments. The simulator's record says what the drone received and did.

use std::io::{BufRead, BufReader};
use std::net::UdpSocket;
use std::os::fd::{FromRawFd, OwnedFd};
use std::os::unix::process::CommandExt;
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

use hopdrone::pilot::Mission;
use hopdrone::rig::demo::Demo;
use hopdrone::tello::sim::video::{RenderedVideo, VideoSettings};
use hopdrone::tello::sim::{EventKind, Record, Scenario, SimConfig, Simulator};

const BIN: &str = env!("CARGO_BIN_EXE_hopdrone");
/// Simulated seconds per real second.
const SCALE: f64 = 2.0;

/// A simulated Tello with the default mission's cards, and the ports the pilot must listen on.
struct Drone {
    sim: Simulator,
    state_port: u16,
    video_port: u16,
}

fn free_udp_port() -> u16 {
    UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

fn drone(tweak: impl FnOnce(&mut Scenario)) -> Drone {
    let mut scenario = Scenario::builtin();
    tweak(&mut scenario);
    Demo::resolve(&Mission::builtin(), &mut scenario).unwrap();
    let (state_port, video_port) = (free_udp_port(), free_udp_port());
    let sim = Simulator::start(
        SimConfig {
            bind: "127.0.0.1".parse().unwrap(),
            command_port: 0,
            state_port,
            video_port,
            time_scale: SCALE,
            fps: 15,
            video: Some(RenderedVideo::new(VideoSettings {
                width: 480,
                height: 360,
                bitrate_bps: 1_000_000,
                ..VideoSettings::default()
            })),
            ..SimConfig::default()
        },
        scenario,
    )
    .unwrap();
    Drone {
        sim,
        state_port,
        video_port,
    }
}

/// `hopdrone -q fly` against `d`, with the given standard streams.
fn fly(d: &Drone, stdio: [Stdio; 3]) -> Command {
    let [stdin, stdout, stderr] = stdio;
    let mut c = Command::new(BIN);
    c.args(["-q", "fly", "--listen", "127.0.0.1", "--drone"])
        .arg(d.sim.command_addr().to_string())
        .args(["--state-port", &d.state_port.to_string()])
        .args(["--video-port", &d.video_port.to_string()])
        .stdin(stdin)
        .stdout(stdout)
        .stderr(stderr);
    c
}

fn kill(child: &Child, signal: i32) {
    // SAFETY: kill(2) on our own child.
    unsafe {
        libc::kill(child.id() as i32, signal);
    }
}

/// Waits for the child to exit, at most `limit`; kills it after that (and says so).
fn wait(child: &mut Child, limit: Duration) -> ExitStatus {
    let end = Instant::now() + limit;
    loop {
        if let Some(s) = child.try_wait().unwrap() {
            return s;
        }
        if Instant::now() > end {
            let _ = child.kill();
            panic!("hopdrone did not exit within {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Waits for the take-off, so that what follows happens in the air.
fn until_airborne(d: &Drone, child: &mut Child) {
    let up = d.sim.wait_until(Duration::from_secs(60), |s| s.flying);
    if !up {
        let _ = child.kill();
        panic!("the drone never took off");
    }
}

/// Simulated times of the `land` commands the drone received.
fn lands(rec: &Record) -> Vec<f64> {
    rec.events
        .iter()
        .filter(|e| matches!(&e.kind, EventKind::Received { text, .. } if text == "land"))
        .map(|e| e.t)
        .collect()
}

/// The drone landed because the pilot said so, never by itself.
fn landed_by_the_pilot(d: &Drone) -> Record {
    assert!(
        d.sim.wait_until(Duration::from_secs(15), |s| !s.flying),
        "still flying"
    );
    let rec = d.sim.record();
    assert!(!lands(&rec).is_empty(), "no land received");
    assert!(rec.any(|k| matches!(k, EventKind::Landed { .. })));
    assert!(!rec.any(|k| matches!(k, EventKind::AutoLand { .. })));
    rec
}

/// A pipe whose write end is the child's, with its buffer (shrunk to a page) already full:
/// a stdout that blocks on the first write, as one whose reader stopped reading does.
fn full_pipe() -> (OwnedFd, OwnedFd) {
    let mut fds = [0; 2];
    // SAFETY: pipe2/fcntl/write on descriptors created here; each is owned exactly once below.
    unsafe {
        assert_eq!(libc::pipe2(fds.as_mut_ptr(), libc::O_CLOEXEC), 0);
        libc::fcntl(fds[1], libc::F_SETPIPE_SZ, 4096);
        let flags = libc::fcntl(fds[1], libc::F_GETFL);
        libc::fcntl(fds[1], libc::F_SETFL, flags | libc::O_NONBLOCK);
        let junk = [b'x'; 512];
        let mut filled = 0;
        while libc::write(fds[1], junk.as_ptr().cast(), junk.len()) > 0 {
            filled += 1;
        }
        assert!(filled >= 8, "the pipe took {filled} writes");
        // Blocking again: the flag belongs to the open file, which the child shares.
        libc::fcntl(fds[1], libc::F_SETFL, flags);
        (OwnedFd::from_raw_fd(fds[0]), OwnedFd::from_raw_fd(fds[1]))
    }
}

/// A pseudo-terminal: the master (ours) and the slave, to be the child's terminal.
fn pty() -> (OwnedFd, OwnedFd) {
    // SAFETY: the standard sequence to open a pty pair; each descriptor is owned once.
    unsafe {
        let master = libc::posix_openpt(libc::O_RDWR | libc::O_NOCTTY | libc::O_CLOEXEC);
        assert!(master >= 0);
        assert_eq!(libc::grantpt(master), 0);
        assert_eq!(libc::unlockpt(master), 0);
        let mut name = [0 as libc::c_char; 128];
        assert_eq!(libc::ptsname_r(master, name.as_mut_ptr(), name.len()), 0);
        let slave = libc::open(name.as_ptr(), libc::O_RDWR | libc::O_NOCTTY);
        assert!(slave >= 0);
        (OwnedFd::from_raw_fd(master), OwnedFd::from_raw_fd(slave))
    }
}

/// `fly` with the slave of a fresh pty as its controlling terminal (it leads a session of its
/// own, as a login shell's job does): closing the master hangs the terminal up.
fn fly_on_a_terminal(d: &Drone) -> (Child, OwnedFd) {
    let (master, slave) = pty();
    let streams = [0, 1, 2].map(|_| Stdio::from(slave.try_clone().unwrap()));
    let mut cmd = fly(d, streams);
    // SAFETY: only async-signal-safe calls between fork and exec.
    unsafe {
        cmd.pre_exec(|| {
            if libc::setsid() < 0 || libc::ioctl(0, libc::TIOCSCTTY, 0) < 0 {
                return Err(std::io::Error::last_os_error());
            }
            Ok(())
        });
    }
    let child = cmd.spawn().unwrap();
    drop(slave);
    (child, master)
}

#[test]
fn a_pipe_whose_reader_dies_after_take_off_then_ctrl_c_still_lands_with_130() {
    let d = drone(|_| {});
    let mut child = fly(&d, [Stdio::null(), Stdio::piped(), Stdio::null()])
        .spawn()
        .unwrap();
    let out = child.stdout.take().unwrap();
    // Read what it says until the drone is up, then stop reading and close the pipe: the
    // reader died (as `tee` does on the same Ctrl-C).
    let reader = std::thread::spawn(move || {
        let mut lines = 0;
        for line in BufReader::new(out).lines().map_while(Result::ok) {
            lines += 1;
            if line.contains("<- takeoff: ok") {
                break;
            }
        }
        lines
    });
    until_airborne(&d, &mut child);
    let lines = reader.join().unwrap();
    assert!(lines >= 2, "it printed its transcript: {lines} lines");
    // Give it a moment to write into the dead pipe, then Ctrl-C.
    std::thread::sleep(Duration::from_millis(500));
    kill(&child, libc::SIGINT);
    let status = wait(&mut child, Duration::from_secs(40));
    assert_eq!(status.code(), Some(130), "{status:?}");
    landed_by_the_pilot(&d);
}

#[test]
fn a_stdout_nobody_reads_does_not_block_the_flight_and_sigterm_lands_within_a_second() {
    let d = drone(|_| {});
    let (read_end, write_end) = full_pipe();
    let mut child = fly(&d, [Stdio::null(), Stdio::from(write_end), Stdio::null()])
        .spawn()
        .unwrap();
    // Its very first line blocks: the drone must take off all the same.
    until_airborne(&d, &mut child);
    std::thread::sleep(Duration::from_millis(500));
    let at = d.sim.status().sim_time;
    kill(&child, libc::SIGTERM);
    let rec = landed_by_the_pilot(&d);
    let first = lands(&rec)
        .into_iter()
        .find(|&t| t >= at)
        .expect("a land after the signal");
    let after = (first - at) / SCALE;
    assert!(after < 1.0, "land {after:.2} s after SIGTERM");
    // The exit code is the flight's, the pipe still full and unread.
    let status = wait(&mut child, Duration::from_secs(40));
    assert_eq!(status.code(), Some(143), "{status:?}");
    drop(read_end);
}

#[test]
fn a_closed_terminal_lands_and_exits_129() {
    let d = drone(|_| {});
    let (mut child, master) = fly_on_a_terminal(&d);
    until_airborne(&d, &mut child);
    std::thread::sleep(Duration::from_millis(300));
    // The terminal goes away (an SSH session dropped, the window closed): SIGHUP, and every
    // later write to it fails.
    drop(master);
    let status = wait(&mut child, Duration::from_secs(40));
    assert_eq!(status.code(), Some(129), "{status:?}");
    landed_by_the_pilot(&d);
}

#[test]
fn a_closed_terminal_and_a_refused_landing_exit_3() {
    let d = drone(|s| s.faults.refuse_land = 1_000_000);
    let (mut child, master) = fly_on_a_terminal(&d);
    until_airborne(&d, &mut child);
    std::thread::sleep(Duration::from_millis(300));
    drop(master);
    // The landing tries for its 30 s, then says it failed, to nobody: the exit code still does.
    let status = wait(&mut child, Duration::from_secs(60));
    assert_eq!(status.code(), Some(3), "{status:?}");
    let rec = d.sim.record();
    assert!(
        lands(&rec).len() >= 10,
        "land kept being tried: {:?}",
        lands(&rec)
    );
    assert!(d.sim.status().flying, "the simulator refused every landing");
}

#[test]
fn ctrl_c_while_connecting_quits_within_a_second_with_130() {
    // A drone that never answers: `command` would be tried for 21 s, then `streamon`.
    let silent = UdpSocket::bind("127.0.0.1:0").unwrap();
    let mut child = Command::new(BIN)
        .args(["-q", "fly", "--listen", "127.0.0.1", "--drone"])
        .arg(silent.local_addr().unwrap().to_string())
        .args(["--state-port", &free_udp_port().to_string()])
        .args(["--video-port", &free_udp_port().to_string()])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // It is trying: `command` arrives (more than once after a timeout; once is enough here).
    silent
        .set_read_timeout(Some(Duration::from_secs(10)))
        .unwrap();
    let mut buf = [0u8; 64];
    let n = silent.recv(&mut buf).expect("the pilot sends 'command'");
    assert_eq!(&buf[..n], b"command");
    std::thread::sleep(Duration::from_millis(300));
    let t0 = Instant::now();
    kill(&child, libc::SIGINT);
    let status = wait(&mut child, Duration::from_secs(30));
    let took = t0.elapsed();
    assert_eq!(status.code(), Some(130), "{status:?}");
    assert!(took < Duration::from_secs(1), "quit {took:?} after Ctrl-C");
}

/// Flies until airborne with stdout read line by line; returns the child and the lines seen so
/// far, and a receiver for the rest.
fn fly_and_read(d: &Drone) -> (Child, std::sync::mpsc::Receiver<String>) {
    let mut child = fly(d, [Stdio::null(), Stdio::piped(), Stdio::null()])
        .spawn()
        .unwrap();
    let out = child.stdout.take().unwrap();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(out).lines().map_while(Result::ok) {
            if tx.send(line).is_err() {
                break;
            }
        }
    });
    until_airborne(d, &mut child);
    (child, rx)
}

/// The lines that come within `within`, up to the first that contains `until`.
fn lines_until(
    rx: &std::sync::mpsc::Receiver<String>,
    until: &str,
    within: Duration,
) -> Vec<String> {
    let end = Instant::now() + within;
    let mut seen = Vec::new();
    while let Ok(l) = rx.recv_timeout(end.saturating_duration_since(Instant::now())) {
        let done = l.contains(until);
        seen.push(l);
        if done {
            break;
        }
    }
    seen
}

#[test]
fn sigquit_lands_like_sigterm_and_exits_131() {
    let d = drone(|_| {});
    let (mut child, rx) = fly_and_read(&d);
    std::thread::sleep(Duration::from_millis(300));
    kill(&child, libc::SIGQUIT);
    let seen = lines_until(&rx, "finished:", Duration::from_secs(40));
    let status = wait(&mut child, Duration::from_secs(40));
    assert_eq!(status.code(), Some(131), "{status:?}\n{}", seen.join("\n"));
    assert!(
        seen.iter().any(|l| l.contains("LANDING: cancelled")),
        "{seen:#?}"
    );
    landed_by_the_pilot(&d);
}

#[test]
fn ctrl_z_is_refused_while_airborne_and_the_flight_goes_on() {
    let d = drone(|_| {});
    let (mut child, rx) = fly_and_read(&d);
    std::thread::sleep(Duration::from_millis(300));
    kill(&child, libc::SIGTSTP);
    let seen = lines_until(&rx, "Ctrl-Z", Duration::from_secs(10));
    let refused = seen
        .iter()
        .filter(|l| l.contains("Ctrl-Z (SIGTSTP) refused"))
        .count();
    assert_eq!(refused, 1, "{seen:#?}");
    // Not stopped: it still answers Ctrl-C with a landing.
    std::thread::sleep(Duration::from_millis(300));
    assert!(d.sim.status().flying);
    kill(&child, libc::SIGINT);
    let status = wait(&mut child, Duration::from_secs(40));
    assert_eq!(status.code(), Some(130), "{status:?}");
    landed_by_the_pilot(&d);
}

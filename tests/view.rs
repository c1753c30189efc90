//! The browser view end to end: `hopdrone demo --view` on a free port, watched with a real HTTP
//! client (ureq). Every connection goes to 127.0.0.1 only, even when the view is bound to
//! 0.0.0.0 to make it need its token.

mod common_http;

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use common_http::{agent, get_json};
use hopdrone::pilot::Mission;
use serde_json::Value;

/// A running `hopdrone demo --view` and everything it has printed.
struct Demo {
    child: Child,
    out: Arc<Mutex<Vec<String>>>,
    /// `http://127.0.0.1:PORT`
    base: String,
    token: Option<String>,
}

impl Demo {
    fn start(view: &str, extra: &[&str]) -> Demo {
        let mut child = Command::new(env!("CARGO_BIN_EXE_hopdrone"))
            .args(["demo", "--view", view])
            .args(extra)
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("hopdrone runs");
        let out = Arc::new(Mutex::new(Vec::new()));
        let (tx, rx) = mpsc::channel();
        let stdout = child.stdout.take().unwrap();
        let o = out.clone();
        std::thread::spawn(move || {
            for line in BufReader::new(stdout).lines().map_while(Result::ok) {
                if line.starts_with("view: http://") {
                    let _ = tx.send(line.clone());
                }
                o.lock().unwrap().push(line);
            }
        });
        let line = rx
            .recv_timeout(Duration::from_secs(30))
            .expect("the demo prints the view's address");
        // "view: http://HOST:PORT/[?token=T]"; HOST may be THIS-MACHINE (bound to 0.0.0.0).
        let url = line.trim_start_matches("view: http://");
        let (hostport, rest) = url.split_once('/').unwrap();
        let port = hostport.rsplit(':').next().unwrap();
        let token = rest.strip_prefix("?token=").map(str::to_string);
        Demo {
            child,
            out,
            base: format!("http://127.0.0.1:{port}"),
            token,
        }
    }

    fn url(&self, path: &str) -> String {
        format!("{}{path}", self.base)
    }

    fn printed(&self) -> Vec<String> {
        self.out.lock().unwrap().clone()
    }

    /// Waits until a printed line starts with `prefix`.
    fn wait_for_line(&self, prefix: &str, timeout: Duration) -> String {
        let t = Instant::now();
        loop {
            if let Some(l) = self.printed().iter().find(|l| l.starts_with(prefix)) {
                return l.clone();
            }
            assert!(
                t.elapsed() < timeout,
                "no line starting '{prefix}' within {timeout:?}; printed:\n{}",
                self.printed().join("\n")
            );
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    /// Ctrl-C (the view keeps serving until then); returns the exit code.
    fn interrupt(mut self) -> i32 {
        // SAFETY: kill(2) on our own child's pid with a valid signal number.
        unsafe {
            libc::kill(self.child.id() as i32, libc::SIGINT);
        }
        let t = Instant::now();
        loop {
            if let Some(s) = self.child.try_wait().unwrap() {
                return s.code().unwrap_or(-1);
            }
            if t.elapsed() > Duration::from_secs(20) {
                let _ = self.child.kill();
                panic!("the demo did not stop on Ctrl-C");
            }
            std::thread::sleep(Duration::from_millis(20));
        }
    }
}

impl Drop for Demo {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Reads `/events` until an `outcome` event (or `limit`), returning every event's JSON.
fn read_events(url: String, limit: Duration) -> Vec<Value> {
    let mut r = agent().get(&url).call().expect("GET /events");
    assert_eq!(r.status(), 200);
    let ct = r.headers()["content-type"].to_str().unwrap().to_string();
    assert_eq!(ct, "text/event-stream");
    let reader = BufReader::new(r.body_mut().as_reader());
    let start = Instant::now();
    let mut events = Vec::new();
    let mut last_id = 0u64;
    for line in reader.lines() {
        let line = line.expect("the event stream stays open until the outcome");
        if let Some(id) = line.strip_prefix("id: ") {
            let id: u64 = id.parse().unwrap();
            assert!(id > last_id, "ids increase: {id} after {last_id}");
            last_id = id;
        }
        if let Some(data) = line.strip_prefix("data: ") {
            let v: Value = serde_json::from_str(data).expect("each event is one JSON object");
            assert!(v.is_object() && v["type"].is_string(), "{v}");
            let done = v["type"] == "outcome";
            events.push(v);
            if done {
                break;
            }
        }
        assert!(start.elapsed() < limit, "no outcome within {limit:?}");
    }
    events
}

/// Reads `n` parts of a multipart JPEG stream and decodes each.
fn read_mjpeg(url: &str, n: usize) -> Vec<image::DynamicImage> {
    let mut r = agent().get(url).call().expect("GET /stream.mjpg");
    assert_eq!(r.status(), 200);
    let ct = r.headers()["content-type"].to_str().unwrap().to_string();
    let boundary = ct
        .split("boundary=")
        .nth(1)
        .expect("a multipart boundary")
        .to_string();
    let mut reader = BufReader::new(r.body_mut().as_reader());
    let mut frames = Vec::new();
    while frames.len() < n {
        let mut line = String::new();
        assert!(reader.read_line(&mut line).unwrap() > 0, "the stream ended");
        if line.trim_end() != format!("--{boundary}") {
            continue;
        }
        let mut length = None;
        loop {
            let mut h = String::new();
            reader.read_line(&mut h).unwrap();
            let h = h.trim_end();
            if h.is_empty() {
                break;
            }
            if let Some(v) = h.strip_prefix("Content-Length: ") {
                length = Some(v.parse::<usize>().unwrap());
            }
        }
        let mut jpeg = vec![0; length.expect("each part says its length")];
        reader.read_exact(&mut jpeg).unwrap();
        frames.push(image::load_from_memory(&jpeg).expect("each part is a JPEG"));
    }
    frames
}

/// `name (frame N), …` from the summary's `fired:` line.
fn fired_from_summary(line: &str) -> Vec<(String, u64)> {
    line.trim_start_matches("fired: ")
        .split(", ")
        .map(|s| {
            let (name, frame) = s.split_once(" (frame ").unwrap();
            (
                name.to_string(),
                frame.trim_end_matches(')').parse().unwrap(),
            )
        })
        .collect()
}

#[test]
fn the_page_the_camera_the_events_and_the_state_follow_a_whole_demo() {
    let demo = Demo::start("127.0.0.1:0", &["--time-scale", "4"]);
    // Nothing flies before someone watches.
    std::thread::sleep(Duration::from_millis(300));
    assert!(!demo.printed().iter().any(|l| l.contains("FIRE")));

    let mut page = agent().get(&demo.url("/")).call().unwrap();
    assert_eq!(page.status(), 200);
    let html = page.body_mut().read_to_string().unwrap();
    for needed in [
        "<canvas",
        "LAND",
        "/api/land",
        "/events",
        "/frame.jpg",
        "Escape",
    ] {
        assert!(html.contains(needed), "the page has {needed}");
    }
    assert!(
        !html.contains("src=\"http") && !html.contains("href=\"http"),
        "the page loads nothing from elsewhere"
    );

    // A stuck browser: asks for the camera and never reads. The flight must not notice.
    let mut stuck = TcpStream::connect(demo.base.trim_start_matches("http://")).unwrap();
    stuck
        .write_all(b"GET /stream.mjpg HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n")
        .unwrap();

    // Every event since the start, in order, while the camera is read beside it.
    let url = demo.url("/events?since=0");
    let events = std::thread::spawn(move || read_events(url, Duration::from_secs(90)));
    let frames = read_mjpeg(&demo.url("/stream.mjpg"), 4);
    // Pictures one by one, each with its frame's number and overlay.
    let mut pictures: Vec<(u64, Value)> = Vec::new();
    let (mut seq, t) = (0u64, Instant::now());
    while pictures.len() < 6 && t.elapsed() < Duration::from_secs(20) {
        let r = agent()
            .get(&demo.url(&format!("/frame.jpg?after={seq}")))
            .call()
            .unwrap();
        if r.status() != 200 {
            continue;
        }
        let h = |k: &str| r.headers()[k].to_str().unwrap().to_string();
        seq = h("x-seq").parse().unwrap();
        let overlay = serde_json::from_str(&h("x-overlay")).expect("an overlay, as JSON");
        pictures.push((h("x-frame").parse().unwrap(), overlay));
    }
    let events = events.join().unwrap();

    for f in &frames {
        assert_eq!((f.width(), f.height()), (480, 360), "half of 960x720");
    }
    let pixels: Vec<Vec<u8>> = frames.iter().map(|f| f.to_luma8().into_raw()).collect();
    assert!(
        pixels.windows(2).any(|w| w[0] != w[1]),
        "the camera moves: the frames differ"
    );
    let mean = pixels[0].iter().map(|&p| p as f64).sum::<f64>() / pixels[0].len() as f64;
    assert!((20.0..235.0).contains(&mean), "a real picture, mean {mean}");

    let types: Vec<&str> = events.iter().map(|e| e["type"].as_str().unwrap()).collect();
    for kind in ["frame", "telemetry", "fired", "command", "reply", "outcome"] {
        assert!(types.contains(&kind), "an event of type {kind}");
    }
    let fired: Vec<&str> = events
        .iter()
        .filter(|e| e["type"] == "fired")
        .map(|e| e["name"].as_str().unwrap())
        .collect();
    let mission = Mission::builtin();
    let order: Vec<&str> = mission
        .bindings
        .iter()
        .filter(|b| !b.commands.is_empty())
        .map(|b| b.name.as_str())
        .collect();
    assert_eq!(fired, order, "fired events in mission order");
    let with_markers = events
        .iter()
        .filter(|e| e["type"] == "frame" && !e["sightings"].as_array().unwrap().is_empty())
        .count();
    assert!(
        with_markers > 10,
        "frames carry their markers: {with_markers}"
    );
    // Each picture's overlay is its own frame's summary, as the `frame` event of that number.
    assert!(pictures.len() >= 4, "{} pictures", pictures.len());
    for (frame, o) in &pictures {
        let e = events
            .iter()
            .find(|e| e["type"] == "frame" && e["frame"] == *frame)
            .unwrap_or_else(|| panic!("a frame event for picture {frame}"));
        assert_eq!(o["frame"], *frame);
        assert_eq!((&o["width"], &o["need"]), (&e["width"], &e["need"]));
        let key = |s: &Value| {
            (
                s["corners"].to_string(),
                s["name"].clone(),
                s["votes"].clone(),
            )
        };
        let mut want: Vec<_> = e["sightings"].as_array().unwrap().iter().map(key).collect();
        let mut got: Vec<_> = o["sightings"].as_array().unwrap().iter().map(key).collect();
        want.sort_by(|a, b| a.0.cmp(&b.0));
        got.sort_by(|a, b| a.0.cmp(&b.0));
        assert_eq!(got, want, "picture {frame}");
    }

    // The state after the flight agrees with the summary the demo printed.
    demo.wait_for_line("view: still showing", Duration::from_secs(30));
    let state = get_json(&demo.url("/api/state"));
    let printed = demo.printed();
    let line = |p: &str| {
        printed
            .iter()
            .find(|l| l.starts_with(p))
            .unwrap_or_else(|| panic!("printed {p}"))
            .clone()
    };
    assert_eq!(
        state["outcome"],
        line("outcome: ").trim_start_matches("outcome: ")
    );
    assert_eq!(state["outcome"], "mission landed");
    assert!(state["finished"].as_bool().unwrap());
    let frames_printed: u64 = line("frames processed: ")
        .trim_start_matches("frames processed: ")
        .parse()
        .unwrap();
    assert_eq!(state["frames"], frames_printed);
    assert_eq!(state["report"]["frames"], frames_printed);
    let summary = fired_from_summary(&line("fired: "));
    let from_state: Vec<(String, u64)> = state["fired"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| {
            (
                f["name"].as_str().unwrap().to_string(),
                f["frame"].as_u64().unwrap(),
            )
        })
        .collect();
    assert_eq!(from_state, summary);
    assert_eq!(summary.len(), 7);
    for p in state["mission"]["patterns"]
        .as_array()
        .unwrap()
        .iter()
        .take(7)
    {
        assert_eq!(p["fired"].as_array().unwrap().len(), 1, "{p}");
    }
    assert!(state["transcript"].as_array().unwrap().len() >= 20);
    assert_eq!(state["dropped"], 0, "the view kept up with the loop");

    drop(stuck);
    assert_eq!(demo.interrupt(), 0, "the mission completed");
}

#[test]
fn land_from_the_browser_lands_the_simulated_drone_mid_mission() {
    let demo = Demo::start("127.0.0.1:0", &["--time-scale", "2"]);
    let origin = demo.base.clone();
    let url = demo.url("/events");
    let (tx, rx) = mpsc::channel::<Value>();
    // The page's own event stream; starting it starts the mission.
    std::thread::spawn(move || {
        let mut r = agent().get(&url).call().unwrap();
        for line in BufReader::new(r.body_mut().as_reader()).lines() {
            let Ok(line) = line else { return };
            if let Some(d) = line.strip_prefix("data: ") {
                if tx.send(serde_json::from_str(d).unwrap()).is_err() {
                    return;
                }
            }
        }
    });
    let wait = |pred: &dyn Fn(&Value) -> bool, what: &str| -> Vec<Value> {
        let t = Instant::now();
        let mut seen = Vec::new();
        loop {
            let left = Duration::from_secs(60).saturating_sub(t.elapsed());
            let e = rx
                .recv_timeout(left)
                .unwrap_or_else(|_| panic!("no {what}"));
            let done = pred(&e);
            seen.push(e);
            if done {
                return seen;
            }
        }
    };
    // Airborne: the take-off was answered.
    wait(
        &|e| e["type"] == "reply" && e["command"] == "takeoff" && e["ok"] == true,
        "takeoff reply",
    );

    // A page on another site cannot land it, nor can a name DNS could point here.
    let evil = agent()
        .post(&demo.url("/api/land"))
        .header("Origin", "http://evil.example")
        .send_empty()
        .unwrap();
    assert_eq!(evil.status(), 403);
    let mut raw = TcpStream::connect(demo.base.trim_start_matches("http://")).unwrap();
    raw.write_all(b"POST /api/land HTTP/1.1\r\nHost: evil.example\r\nContent-Length: 0\r\nConnection: close\r\n\r\n")
        .unwrap();
    let mut answer = String::new();
    raw.read_to_string(&mut answer).unwrap();
    assert!(answer.starts_with("HTTP/1.1 421"), "{answer}");
    let state = get_json(&demo.url("/api/state"));
    assert!(
        state["land"]["requested_t_ms"].is_null(),
        "not landed by them"
    );

    // The page's LAND: same origin.
    let mut ok = agent()
        .post(&demo.url("/api/land"))
        .header("Origin", &origin)
        .send_empty()
        .unwrap();
    assert_eq!(ok.status(), 202);
    assert!(ok
        .body_mut()
        .read_to_string()
        .unwrap()
        .contains("requested"));
    let after = wait(&|e| e["type"] == "outcome", "outcome");
    let kinds: Vec<&str> = after.iter().map(|e| e["type"].as_str().unwrap()).collect();
    let requested = kinds.iter().position(|k| *k == "land_requested");
    let landing = kinds.iter().position(|k| *k == "landing");
    assert!(
        requested.is_some() && landing.is_some() && requested < landing,
        "requested, then the safety path: {kinds:?}"
    );
    let outcome = after.last().unwrap()["outcome"]
        .as_str()
        .unwrap()
        .to_string();
    assert!(outcome.starts_with("cancelled"), "{outcome}");
    // The page shows the safety landing's own commands and replies, then the telemetry's word.
    let landing = landing.unwrap();
    let landing_events = &after[landing..];
    let sent: Vec<&str> = landing_events
        .iter()
        .filter(|e| e["type"] == "command")
        .map(|e| e["command"].as_str().unwrap())
        .collect();
    assert_eq!(sent.first(), Some(&"stop"), "{landing_events:?}");
    assert!(sent.contains(&"land"), "{sent:?}");
    let land_ok = landing_events
        .iter()
        .filter(|e| e["type"] == "reply" && e["command"] == "land")
        .count();
    let notes: Vec<&str> = landing_events
        .iter()
        .filter(|e| e["type"] == "notice")
        .map(|e| e["text"].as_str().unwrap())
        .collect();
    assert!(
        land_ok + notes.iter().filter(|n| n.contains("on the ground")).count() >= 1,
        "a reply or the telemetry ended the landing: {landing_events:?}"
    );
    assert!(
        notes.iter().any(|n| n.starts_with("landed: height 0 cm, ")),
        "{notes:?}"
    );

    let verdict = demo.wait_for_line("mission NOT completed", Duration::from_secs(30));
    assert!(
        verdict.contains("landed true"),
        "the simulator is down: {verdict}"
    );
    let flew = demo.wait_for_line("simulator flew: ", Duration::from_secs(5));
    assert!(flew.ends_with(", land"), "landed mid-mission: {flew}");
    assert!(
        !flew.contains("flip"),
        "before the end of the course: {flew}"
    );
    let state = get_json(&demo.url("/api/state"));
    assert!(state["land"]["requested_t_ms"].is_number());
    assert_eq!(state["land"]["why"], "cancelled");
    assert!(state["fired"].as_array().unwrap().len() < 7);
    // The transcript has them too, and its summary ends on the telemetry's verdict.
    let printed = demo.printed();
    let from = printed
        .iter()
        .position(|l| l.starts_with("LANDING: "))
        .unwrap();
    let after_landing: Vec<&str> = printed[from..].iter().map(|l| l.trim()).collect();
    assert!(after_landing.contains(&"-> stop"), "{after_landing:#?}");
    assert!(after_landing.contains(&"-> land"), "{after_landing:#?}");
    let summary = printed.iter().position(|l| l == "--- summary ---").unwrap();
    let verdict = printed[summary..]
        .iter()
        .find(|l| l.starts_with("landed: "))
        .expect("the summary says whether the drone is down");
    assert!(verdict.starts_with("landed: height 0 cm, "), "{verdict}");
    // A LAND after the flight lands nothing and does not end the view: only Ctrl-C does.
    let again = agent()
        .post(&demo.url("/api/land"))
        .header("Origin", &origin)
        .send_empty()
        .unwrap();
    assert_eq!(again.status(), 202);
    demo.wait_for_line("view: LAND after the flight", Duration::from_secs(5));
    std::thread::sleep(Duration::from_millis(500));
    let state = get_json(&demo.url("/api/state"));
    assert_eq!(state["land"]["why"], "cancelled", "still serving");
    assert_eq!(demo.interrupt(), 1, "a cancelled mission is a failure");
}

/// The case: the page's LAND, then Ctrl-C while that landing runs. The landing is the
/// page's, so the flight's exit code stays 1 (a signal's 130 would say Ctrl-C ended it).
#[test]
fn land_from_the_browser_then_ctrl_c_during_the_landing_keeps_exit_1() {
    let demo = Demo::start("127.0.0.1:0", &["--time-scale", "2"]);
    let url = demo.url("/events");
    // Opening the event stream starts the mission; its events are not needed here.
    std::thread::spawn(move || {
        if let Ok(mut r) = agent().get(&url).call() {
            let _ = std::io::copy(&mut r.body_mut().as_reader(), &mut std::io::sink());
        }
    });
    demo.wait_for_line("             <- takeoff: ok", Duration::from_secs(60));
    let landed = agent()
        .post(&demo.url("/api/land"))
        .header("Origin", &demo.base)
        .send_empty()
        .unwrap();
    assert_eq!(landed.status(), 202);
    // SAFETY: kill(2) on our own child's pid with a valid signal number.
    unsafe {
        libc::kill(demo.child.id() as i32, libc::SIGINT);
    }
    let verdict = demo.wait_for_line("mission NOT completed", Duration::from_secs(30));
    assert!(verdict.contains("landed true"), "{verdict}");
    let printed = demo.printed();
    let landings = printed.iter().filter(|l| l.starts_with("LANDING:")).count();
    assert_eq!(landings, 1, "one landing: {printed:#?}");
    // The page keeps showing the flight; the second Ctrl-C quits with the flight's code.
    assert_eq!(demo.interrupt(), 1, "the page landed it: {printed:#?}");
}

#[test]
fn off_loopback_every_request_needs_the_printed_token() {
    // Bound to every interface so that a token is needed; connected to through 127.0.0.1 only.
    let demo = Demo::start("0.0.0.0:0", &[]);
    let token = demo.token.clone().expect("a token is printed");
    assert_eq!(token.len(), 32);
    let hint = demo.wait_for_line("view: not on loopback", Duration::from_secs(10));
    assert!(
        hint.contains(&format!("Authorization: Bearer {token}")),
        "{hint}"
    );
    let status = |req: ureq::RequestBuilder<ureq::typestate::WithoutBody>| {
        req.call().unwrap().status().as_u16()
    };
    let a = agent();
    assert_eq!(status(a.get(&demo.url("/"))), 401);
    assert_eq!(status(a.get(&demo.url("/api/state"))), 401);
    assert_eq!(status(a.get(&demo.url("/events"))), 401);
    assert_eq!(status(a.get(&demo.url("/stream.mjpg"))), 401);
    assert_eq!(status(a.get(&demo.url("/api/state?token=0123"))), 401);
    assert_eq!(
        status(a.get(&demo.url(&format!("/api/state?token={token}")))),
        200
    );
    assert_eq!(
        status(
            a.get(&demo.url("/api/state"))
                .header("Authorization", &format!("Bearer {token}"))
        ),
        200
    );
    assert_eq!(
        status(
            a.get(&demo.url("/api/state"))
                .header("X-Hopdrone-Token", &token)
        ),
        200
    );
    let land = |origin: Option<&str>, token: Option<&str>| {
        let mut r = a.post(&demo.url("/api/land"));
        if let Some(o) = origin {
            r = r.header("Origin", o);
        }
        if let Some(t) = token {
            r = r.header("X-Hopdrone-Token", t);
        }
        r.send_empty().unwrap().status().as_u16()
    };
    assert_eq!(land(None, None), 401);
    assert_eq!(land(Some(&demo.base), None), 401);
    assert_eq!(land(Some("http://evil.example"), Some(&token)), 403);
    let state = get_json(&demo.url(&format!("/api/state?token={token}")));
    assert!(state["land"]["requested_t_ms"].is_null());
    assert_eq!(state["frames"], 0, "no one watched, so nothing flew");
    // Nothing flew: Ctrl-C while the demo waits for a browser exits as any Ctrl-C does (130).
    assert_eq!(demo.interrupt(), 130);
}

// ---- The server's limits (docs/view.md, "The server's limits"): a stranger on the network
// can neither grow the process nor hold it, and the page still serves meanwhile. ----

/// Sends `request` on a new connection and reads the answer until the server closes it (true)
/// or 10 s pass (false). A reset after the answer counts as closed.
fn exchange(addr: &str, request: &[u8]) -> (String, bool) {
    let mut s = TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
    // The server may close (and reset) before it has read everything: that is its right.
    let _ = s.write_all(request);
    let mut got = Vec::new();
    let mut buf = [0u8; 4096];
    let closed = loop {
        match s.read(&mut buf) {
            Ok(0) => break true,
            Ok(n) => got.extend_from_slice(&buf[..n]),
            Err(e) if e.kind() == std::io::ErrorKind::ConnectionReset => break true,
            Err(_) => break false,
        }
    };
    (String::from_utf8_lossy(&got).into_owned(), closed)
}

/// The status of an HTTP/1.1 answer, 0 when there is none.
fn status_of(answer: &str) -> u16 {
    answer
        .strip_prefix("HTTP/1.1 ")
        .and_then(|r| r.get(..3))
        .and_then(|c| c.parse().ok())
        .unwrap_or(0)
}

/// `VmRSS` and `VmHWM` (peak) of a process, in kB.
fn memory_kb(pid: u32) -> (u64, u64) {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap();
    let field = |name: &str| -> u64 {
        let line = status.lines().find(|l| l.starts_with(name)).unwrap();
        line[name.len()..]
            .trim()
            .trim_end_matches("kB")
            .trim()
            .parse()
            .unwrap()
    };
    (field("VmRSS:"), field("VmHWM:"))
}

/// Raises this process's soft limit on open files to at least `n` (within the hard limit).
fn want_open_files(n: libc::rlim_t) {
    let mut lim = libc::rlimit {
        rlim_cur: 0,
        rlim_max: 0,
    };
    // SAFETY: getrlimit/setrlimit with a valid resource and a pointer to an initialised rlimit.
    unsafe {
        assert_eq!(libc::getrlimit(libc::RLIMIT_NOFILE, &mut lim), 0);
        if lim.rlim_cur < n {
            lim.rlim_cur = n.min(lim.rlim_max);
            assert_eq!(libc::setrlimit(libc::RLIMIT_NOFILE, &lim), 0);
        }
    }
    assert!(
        lim.rlim_cur >= n,
        "this test needs {n} open files; the hard limit is {}",
        lim.rlim_max
    );
}

#[test]
fn a_64_mib_header_and_500_idle_connections_leave_the_view_small_and_serving() {
    want_open_files(1200);
    let demo = Demo::start("127.0.0.1:0", &[]);
    let addr = demo.base.trim_start_matches("http://").to_string();
    let pid = demo.child.id();
    // The server's path is warm (a request served), then the peak is reset to now.
    let (first, _) = exchange(
        &addr,
        b"GET /api/state HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n",
    );
    assert_eq!(status_of(&first), 200, "{first}");
    std::fs::write(format!("/proc/{pid}/clear_refs"), "5").expect("the peak RSS can be reset");
    let (rss_before, peak_before) = memory_kb(pid);
    assert!(
        peak_before <= rss_before + 64,
        "peak reset: {peak_before} kB"
    );

    // 500 connections that say nothing.
    let idle: Vec<TcpStream> = (0..500)
        .map(|_| TcpStream::connect(&addr).expect("connect"))
        .collect();

    // A header of 64 MiB sent in 64 KiB chunks, read beside it.
    let mut big = TcpStream::connect(&addr).unwrap();
    let mut reader = big.try_clone().unwrap();
    let answer = std::thread::spawn(move || {
        reader
            .set_read_timeout(Some(Duration::from_secs(20)))
            .unwrap();
        let mut got = Vec::new();
        let mut buf = [0u8; 4096];
        while let Ok(n) = reader.read(&mut buf) {
            if n == 0 {
                break;
            }
            got.extend_from_slice(&buf[..n]);
        }
        String::from_utf8_lossy(&got).into_owned()
    });
    const TOTAL: usize = 64 << 20;
    let chunk = vec![b'a'; 64 << 10];
    let mut sent = 0;
    let mut refused = false;
    if big
        .write_all(b"GET /api/state HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Big: ")
        .is_ok()
    {
        while sent < TOTAL {
            match big.write(&chunk) {
                Ok(n) => sent += n,
                Err(_) => {
                    refused = true;
                    break;
                }
            }
        }
    }
    let (rss_after, peak_after) = memory_kb(pid);
    let grown = peak_after.max(rss_after).saturating_sub(rss_before);
    eprintln!(
        "view under a 64 MiB header and 500 idle connections: RSS {rss_before} -> {rss_after} kB, peak {peak_after} kB (+{grown} kB), {sent} header bytes sent before the close"
    );
    assert!(grown < 8 * 1024, "the view grew by {grown} kB");
    let answer = answer.join().unwrap();
    assert_eq!(status_of(&answer), 431, "431 for the header: {answer:.200}");
    assert!(
        refused && sent < TOTAL / 4,
        "the connection was closed well before the header's end: {sent} of {TOTAL} bytes sent"
    );

    // The page and the state still serve while the 500 are held.
    let mut served = 0;
    let mut state = agent().get(&demo.url("/api/state")).call().unwrap();
    assert_eq!(state.status(), 200);
    assert!(state
        .body_mut()
        .read_to_string()
        .unwrap()
        .contains("\"seq\""));
    served += 1;
    let mut page = agent().get(&demo.url("/")).call().unwrap();
    assert_eq!(page.status(), 200);
    assert!(page.body_mut().read_to_string().unwrap().contains("LAND"));
    served += 1;
    assert_eq!(served, 2);

    // The idle ones were shed (503) or are still waiting: none was served, none is lost silently
    // by this test.
    let mut shed = 0;
    let mut waiting = 0;
    for mut s in idle {
        s.set_nonblocking(true).unwrap();
        let mut buf = [0u8; 512];
        match s.read(&mut buf) {
            Ok(n) if n > 0 => {
                let text = String::from_utf8_lossy(&buf[..n]).into_owned();
                assert_eq!(status_of(&text), 503, "{text}");
                shed += 1;
            }
            Ok(_) => shed += 1,
            Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => waiting += 1,
            Err(_) => shed += 1,
        }
    }
    eprintln!("of the 500 idle connections: {shed} shed, {waiting} still waiting");
    assert_eq!(shed + waiting, 500);
}

#[test]
fn a_client_that_dribbles_its_headers_or_says_nothing_is_cut_off() {
    let demo = Demo::start("127.0.0.1:0", &[]);
    let addr = demo.base.trim_start_matches("http://").to_string();
    let start = Instant::now();
    let mut silent = TcpStream::connect(&addr).unwrap();
    let mut slow = TcpStream::connect(&addr).unwrap();
    slow.write_all(b"GET /api/state HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: ")
        .unwrap();
    // One byte every 250 ms, for up to 15 s: slowloris, never idle long enough for a per-read
    // timeout to fire.
    let mut w = slow.try_clone().unwrap();
    let dribbler = std::thread::spawn(move || {
        let mut dribbled = 0;
        for _ in 0..60 {
            std::thread::sleep(Duration::from_millis(250));
            if w.write_all(b"a").is_err() {
                break;
            }
            dribbled += 1;
        }
        dribbled
    });
    let read_all = |s: &mut TcpStream| -> (String, Duration) {
        s.set_read_timeout(Some(Duration::from_secs(12))).unwrap();
        let mut got = Vec::new();
        let mut buf = [0u8; 1024];
        loop {
            match s.read(&mut buf) {
                Ok(0) => break,
                Ok(n) => got.extend_from_slice(&buf[..n]),
                Err(e) if e.kind() == std::io::ErrorKind::ConnectionReset => break,
                Err(e) => panic!("not cut off within 12 s: {e}"),
            }
        }
        (String::from_utf8_lossy(&got).into_owned(), start.elapsed())
    };
    let (answer, slow_after) = read_all(&mut slow);
    let (quiet, silent_after) = read_all(&mut silent);
    let dribbled = dribbler.join().unwrap();
    eprintln!(
        "slow client cut off after {slow_after:?} ({dribbled} bytes dribbled), silent one after {silent_after:?}"
    );
    let mut checked = 0;
    assert_eq!(status_of(&answer), 408, "{answer}");
    checked += 1;
    assert!(
        slow_after >= Duration::from_secs(4) && slow_after < Duration::from_secs(10),
        "cut off at the 5 s header deadline, not before: {slow_after:?}"
    );
    checked += 1;
    assert!(dribbled < 60, "the dribble was stopped: {dribbled} bytes");
    checked += 1;
    assert!(
        quiet.is_empty() || status_of(&quiet) == 408,
        "a silent client gets nothing or 408: {quiet}"
    );
    assert!(silent_after < Duration::from_secs(10), "{silent_after:?}");
    checked += 1;
    // Meanwhile, and after, the view serves.
    assert_eq!(
        agent()
            .get(&demo.url("/api/state"))
            .call()
            .unwrap()
            .status(),
        200
    );
    checked += 1;
    assert_eq!(checked, 5);
}

#[test]
fn over_limit_and_malformed_requests_get_their_4xx_and_are_closed() {
    let demo = Demo::start("127.0.0.1:0", &[]);
    let addr = demo.base.trim_start_matches("http://").to_string();
    let head = |lines: &str| format!("GET /api/state HTTP/1.1\r\nHost: 127.0.0.1\r\n{lines}\r\n");
    let many: String = (0..65).map(|i| format!("X-N{i}: {i}\r\n")).collect();
    let long = format!("X-Long: {}\r\n", "b".repeat(9 * 1024));
    let body = format!(
        "POST /api/land HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 2048\r\n\r\n{}",
        "c".repeat(2048)
    );
    let cases: Vec<(&str, Vec<u8>, u16)> = vec![
        ("65 headers", head(&many).into_bytes(), 431),
        ("a 9 KiB header", head(&long).into_bytes(), 431),
        ("a 2 KiB body to POST /api/land", body.into_bytes(), 413),
        (
            "a chunked body",
            b"POST /api/land HTTP/1.1\r\nHost: 127.0.0.1\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n"
                .to_vec(),
            411,
        ),
        (
            "two Content-Lengths that differ",
            b"POST /api/land HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 0\r\nContent-Length: 5\r\n\r\nhello"
                .to_vec(),
            400,
        ),
        (
            "no HTTP version",
            b"GET /api/state\r\nHost: 127.0.0.1\r\n\r\n".to_vec(),
            400,
        ),
        (
            "a space in the target",
            b"GET /api/state x HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n".to_vec(),
            400,
        ),
        (
            "binary (a TLS hello)",
            b"\x16\x03\x01\x02\x00\x01\x00\x01\xfc\x03\x03\r\n\r\n".to_vec(),
            400,
        ),
        (
            "a header with no colon",
            b"GET /api/state HTTP/1.1\r\nHost 127.0.0.1\r\n\r\n".to_vec(),
            400,
        ),
        (
            "a folded header",
            b"GET /api/state HTTP/1.1\r\nHost: 127.0.0.1\r\nX-A: 1\r\n  2\r\n\r\n".to_vec(),
            400,
        ),
        (
            "two Hosts",
            b"GET /api/state HTTP/1.1\r\nHost: 127.0.0.1\r\nHost: evil.example\r\n\r\n".to_vec(),
            400,
        ),
        (
            "HTTP/2's preface",
            b"PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n".to_vec(),
            505,
        ),
    ];
    let mut checked = 0;
    for (what, request, want) in &cases {
        let (answer, closed) = exchange(&addr, request);
        assert_eq!(status_of(&answer), *want, "{what}: {answer:.300}");
        assert!(closed, "{what}: the connection is closed after the refusal");
        checked += 1;
    }
    assert_eq!(checked, cases.len());

    // Nothing refused reached the drone: the 413'd POST did not land it.
    let state = get_json(&demo.url("/api/state"));
    assert!(state["land"]["requested_t_ms"].is_null());
    // A body within the limit passes the reader and meets the access rules (a foreign Origin).
    let (answer, _) = exchange(
        &addr,
        b"POST /api/land HTTP/1.1\r\nHost: 127.0.0.1\r\nOrigin: http://evil.example\r\nContent-Length: 10\r\nConnection: close\r\n\r\n0123456789",
    );
    assert_eq!(status_of(&answer), 403, "{answer}");
    // Two requests on one kept-alive connection, the second sent in the same write.
    let (answer, closed) = exchange(
        &addr,
        b"GET /api/state HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\nGET /nowhere HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n",
    );
    assert_eq!(status_of(&answer), 200, "{answer:.200}");
    assert!(
        answer.contains("HTTP/1.1 404 Not Found\r\n"),
        "the second answered too: {answer}"
    );
    assert!(closed);
    checked += 3;
    assert_eq!(checked, cases.len() + 3);
}

#[test]
fn past_max_clients_a_request_gets_503_until_a_stream_ends() {
    let demo = Demo::start("127.0.0.1:0", &[]);
    let addr = demo.base.trim_start_matches("http://").to_string();
    // 32 event streams (the default max_clients), each answered before the next is opened.
    let mut streams = Vec::new();
    for _ in 0..32 {
        let mut s = TcpStream::connect(&addr).unwrap();
        s.write_all(b"GET /events HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n")
            .unwrap();
        s.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
        let mut buf = [0u8; 12];
        s.read_exact(&mut buf).unwrap();
        assert_eq!(&buf, b"HTTP/1.1 200");
        streams.push(s);
    }
    let (answer, closed) = exchange(&addr, b"GET /api/state HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
    assert_eq!(status_of(&answer), 503, "{answer}");
    assert!(answer.contains("too many clients"), "{answer}");
    assert!(closed);
    // One stream ends: its place is free once the server notices (its next write fails).
    drop(streams.pop());
    let t = Instant::now();
    loop {
        let (answer, _) = exchange(
            &addr,
            b"GET /api/state HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n",
        );
        if status_of(&answer) == 200 {
            break;
        }
        assert_eq!(status_of(&answer), 503, "{answer}");
        assert!(t.elapsed() < Duration::from_secs(20), "no place came free");
        std::thread::sleep(Duration::from_millis(100));
    }
    assert_eq!(streams.len(), 31);
}

//! The browser view end to end: `hopdrone demo --view` on a free port, watched with a real HTTP
//! client (ureq). Every connection goes to 127.0.0.1 only, even when the view is bound to
//! 0.0.0.0 to make it need its token.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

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

fn agent() -> ureq::Agent {
    ureq::Agent::config_builder()
        .http_status_as_error(false)
        .timeout_global(Some(Duration::from_secs(60)))
        .build()
        .into()
}

fn get_json(url: &str) -> Value {
    let mut r = agent().get(url).call().expect("GET");
    assert_eq!(r.status(), 200, "{url}");
    serde_json::from_str(&r.body_mut().read_to_string().unwrap()).unwrap()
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
    assert_eq!(demo.interrupt(), 1, "a cancelled mission is a failure");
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

//! The swarm's browser view end to end: simulated EDUs on 127.0.0.2, … flown by
//! `swarm::fly_swarm` with a `view::SwarmView` watching, read with a real HTTP client (ureq).
//! Every connection goes to 127.0.0.1 only, even when the view is bound to 0.0.0.0 to make it
//! need its token.

mod common_http;
mod common_swarm;

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use common_http::{agent, get_json};
use hopdrone::pilot::{FlightConfig, Mission, Outcome};
use hopdrone::rig::demo::expected_commands;
use hopdrone::rig::swarm::{SwarmDemo, SwarmDemoConfig};
use hopdrone::swarm::{fly_swarm, SwarmReport};
use hopdrone::tello::sim::{Record, Scenario};
use hopdrone::view::{About, SwarmView, ViewConfig};
use serde_json::Value;

/// Simulated seconds per real second.
const SCALE: f64 = 3.0;

fn config(drones: usize) -> SwarmDemoConfig {
    common_swarm::config(drones, SCALE)
}

/// Drone `i`'s battery starts at 95 − 15·i % and its scene is 25·i brighter, so that each
/// drone's state and pictures can be told from the others'.
fn marked(i: usize, s: &mut Scenario) {
    s.drone.battery = 95.0 - 15.0 * i as f64;
    s.lighting.offset = 25.0 * i as f64;
}

fn post(url: &str, origin: Option<&str>) -> (u16, String) {
    let mut r = agent().post(url);
    if let Some(o) = origin {
        r = r.header("Origin", o);
    }
    let mut a = r.send_empty().unwrap();
    (a.status().as_u16(), a.body_mut().read_to_string().unwrap())
}

/// What a watched swarm did.
struct Flown {
    report: SwarmReport,
    records: Vec<Record>,
    all_down: bool,
    /// `/api/swarm` after the run (the view still serving).
    after: Value,
}

/// A swarm view of `demo`'s drones bound to `bind`, as the CLI makes it.
fn view_of(demo: &SwarmDemo, bind: &str, cancel: Arc<AtomicBool>) -> SwarmView {
    let abouts = demo
        .swarm
        .drones
        .iter()
        .map(|d| About::flight(&d.name, &d.mission, &FlightConfig::default(), 15))
        .collect();
    SwarmView::start(
        ViewConfig::at(bind.parse().unwrap()),
        "test swarm",
        abouts,
        cancel,
    )
    .expect("the view starts")
}

/// Flies `drones` simulated drones with the view on 127.0.0.1 while `watch(base, demo)` runs
/// beside the flight (its result is returned).
fn fly_watched<T: Send>(
    drones: usize,
    watch: impl FnOnce(&str, &SwarmDemo) -> T + Send,
) -> (Flown, T) {
    let _turn = common_swarm::one_at_a_time();
    let mut demo = SwarmDemo::start(&config(drones), &mut marked).unwrap();
    demo.config.flight.video_timeout = Duration::from_secs(1);
    demo.config.flight.state_timeout = Duration::from_secs_f64(3.0 / SCALE);
    let cancel = Arc::new(AtomicBool::new(false));
    let view = view_of(&demo, "127.0.0.1:0", cancel.clone());
    let base = format!("http://127.0.0.1:{}", view.addr().port());
    let observer = view.observer();
    let (report, watched) = std::thread::scope(|s| {
        let (base, demo) = (&base, &demo);
        let w = s.spawn(move || watch(base, demo));
        let r = fly_swarm(&demo.swarm, &cancel, &demo.config, &observer, &mut |c| {
            view.attach(c)
        })
        .unwrap();
        view.finish(&r);
        (r, w.join().expect("the watcher"))
    });
    // The hub applies what the flights handed over within a few of its 10 ms turns.
    std::thread::sleep(Duration::from_millis(300));
    let after = get_json(&format!("{base}/api/swarm"));
    let all_down = demo.fleet.wait_all_landed(Duration::from_secs(10));
    let (records, _) = demo.fleet.shutdown();
    (
        Flown {
            report,
            records,
            all_down,
            after,
        },
        watched,
    )
}

/// Waits until every simulated drone listed is in the air.
fn wait_airborne(demo: &SwarmDemo, drones: &[usize]) {
    let t = Instant::now();
    while !drones.iter().all(|&i| demo.fleet.sims()[i].status().flying) {
        assert!(t.elapsed() < Duration::from_secs(60), "not airborne");
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// Simulated time of the first `land` the drone received.
fn mean(img: &image::DynamicImage) -> f64 {
    let g = img.to_luma8();
    g.as_raw().iter().map(|&p| p as f64).sum::<f64>() / g.as_raw().len() as f64
}

#[test]
fn the_grid_lists_every_drone_and_each_drones_endpoints_give_its_own_state_and_pictures() {
    const N: usize = 3;
    let (f, (page, pictures, states)) = fly_watched(N, |base, demo| {
        // (a) The grid page: one tile per drone, by name, with its land button; LAND ALL.
        let mut r = agent().get(&format!("{base}/")).call().unwrap();
        assert_eq!(r.status(), 200);
        let page = r.body_mut().read_to_string().unwrap();
        // Pictures: each drone's own newest JPEG, until every drone has 6 (or 40 s pass).
        wait_airborne(demo, &[0, 1, 2]);
        let mut pictures: Vec<Vec<(u64, image::DynamicImage)>> = vec![Vec::new(); N];
        let mut seq = [0u64; N];
        let t = Instant::now();
        while pictures.iter().any(|p| p.len() < 6) && t.elapsed() < Duration::from_secs(40) {
            for i in 0..N {
                let url = format!("{base}/api/drone/{i}/frame.jpg?after={}", seq[i]);
                let mut r = agent().get(&url).call().unwrap();
                if r.status() != 200 {
                    assert_eq!(r.status(), 204, "{url}");
                    continue;
                }
                assert_eq!(r.headers()["content-type"], "image/jpeg");
                seq[i] = r.headers()["x-seq"].to_str().unwrap().parse().unwrap();
                assert_eq!(r.headers()["x-source-size"], "480x360");
                let frame: u64 = r.headers()["x-frame"].to_str().unwrap().parse().unwrap();
                let mut jpeg = Vec::new();
                r.body_mut().as_reader().read_to_end(&mut jpeg).unwrap();
                let img = image::load_from_memory(&jpeg).expect("each picture is a JPEG");
                pictures[i].push((frame, img));
            }
        }
        // Each drone's state, from its own endpoint and from the grid's one request.
        let states: Vec<Value> = (0..N)
            .map(|i| get_json(&format!("{base}/api/drone/{i}/state")))
            .collect();
        let grid = get_json(&format!("{base}/api/swarm"));
        (page, pictures, (states, grid))
    });
    let (states, grid) = states;
    let mut checked = 0;
    assert!(page.contains("LAND ALL") && page.contains("/api/swarm"));
    assert_eq!(
        page.matches("<section class=\"tile\" data-drone=").count(),
        N
    );
    for i in 0..N {
        let name = format!("d{}", i + 1);
        assert!(
            page.contains(&format!("<span class=\"name\">{name}</span>")),
            "{name} listed"
        );
        assert!(page.contains(&format!(">land {name}</button>")), "{name}");
        checked += 2;
    }
    // (b) Each drone's endpoints carry that drone's data: its name, its battery, its pictures.
    assert_eq!(grid["kind"], "swarm");
    assert_eq!(grid["drones"].as_array().unwrap().len(), N);
    let mut brightness = Vec::new();
    for i in 0..N {
        let s = &states[i];
        assert_eq!(s["title"], format!("d{}", i + 1));
        assert_eq!(grid["drones"][i]["name"], format!("d{}", i + 1));
        assert_eq!(grid["drones"][i]["state"]["title"], format!("d{}", i + 1));
        let bat = s["telemetry"]["bat"].as_f64().expect("telemetry");
        let want = 95.0 - 15.0 * i as f64;
        assert!(
            (bat - want).abs() <= 3.0,
            "drone {i}: battery {bat}, its own {want}"
        );
        assert!(s["frames"].as_u64().unwrap() > 0);
        let p = &pictures[i];
        assert!(p.len() >= 6, "drone {i}: {} pictures", p.len());
        assert!(p.windows(2).all(|w| w[0].0 < w[1].0), "newer each time");
        let m = p.iter().map(|(_, img)| mean(img)).sum::<f64>() / p.len() as f64;
        brightness.push(m);
        checked += 6;
    }
    let counts: Vec<usize> = pictures.iter().map(Vec::len).collect();
    println!("pictures per drone {counts:?}, mean brightness {brightness:.1?}");
    // Drone i's scene is 25·i brighter: each picture stream is its own drone's.
    for w in brightness.windows(2) {
        assert!(w[1] > w[0] + 8.0, "brightness by drone: {brightness:?}");
        checked += 1;
    }
    // The view watched; the swarm flew on.
    assert_eq!(f.report.completed(), N, "{:?}", f.report.last_line());
    assert!(f.all_down);
    for i in 0..N {
        assert_eq!(f.after["drones"][i]["state"]["outcome"], "mission landed");
        assert!(
            f.after["drones"][i]["state"]["report"]["frames"]
                .as_u64()
                .unwrap()
                > 20
        );
        checked += 1;
    }
    assert_eq!(f.after["flying"], false, "the landing handle is let go");
    assert_eq!(checked, 3 * 2 + 3 * 6 + 2 + 3);
}

/// One picture as the grid gets it: its frame (`X-Frame`), its overlay (`X-Overlay`) and the
/// JPEG.
struct Picture {
    frame: u64,
    overlay: Option<Value>,
    jpeg: Vec<u8>,
}

/// The recognised sightings' corners of an overlay (in the frame's pixels).
fn known_corners(overlay: &Value) -> Vec<[[f64; 2]; 4]> {
    overlay["sightings"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|s| !s["name"].is_null())
        .map(|s| {
            let c = |k: usize, j: usize| s["corners"][k][j].as_f64().unwrap();
            [0, 1, 2, 3].map(|k| [c(k, 0), c(k, 1)])
        })
        .collect()
}

/// The largest distance from a corner of `a` to the nearest corner of `b` (corner order
/// differs: the overlay's starts at the printed top-left, the detector's where it found it).
fn corner_gap(a: &[[f64; 2]; 4], b: &[[f64; 2]; 4]) -> f64 {
    a.iter()
        .map(|p| {
            b.iter()
                .map(|q| (p[0] - q[0]).hypot(p[1] - q[1]))
                .fold(f64::MAX, f64::min)
        })
        .fold(0.0, f64::max)
}

#[test]
fn each_picture_carries_the_overlay_of_its_own_frame_with_the_markers_where_the_jpeg_shows_them() {
    const N: usize = 3;
    /// Recognised markers per drone to check, at least.
    const MARKED: usize = 6;
    let (f, (grids, pictures)) = fly_watched(N, |base, demo| {
        let grids: Vec<_> = demo
            .swarm
            .drones
            .iter()
            .map(|d| d.mission.patterns.size)
            .collect();
        wait_airborne(demo, &[0, 1, 2]);
        // As the grid asks: each drone's next picture without waiting, in turn. Only the bytes
        // are kept here; decoding and detection wait until the swarm is down.
        let mut pictures: Vec<Vec<Picture>> = (0..N).map(|_| Vec::new()).collect();
        let mut seq = [0u64; N];
        let marked = |p: &Vec<Picture>| {
            p.iter()
                .filter(|p| {
                    p.overlay
                        .as_ref()
                        .is_some_and(|o| !known_corners(o).is_empty())
                })
                .count()
        };
        let t = Instant::now();
        while pictures.iter().any(|p| marked(p) < 2 * MARKED)
            && t.elapsed() < Duration::from_secs(60)
            && demo.fleet.sims().iter().any(|s| s.status().flying)
        {
            let mut got = 0;
            for i in 0..N {
                let url = format!("{base}/api/drone/{i}/frame.jpg?after={}&wait_ms=0", seq[i]);
                let mut r = agent().get(&url).call().unwrap();
                if r.status() != 200 {
                    assert_eq!(r.status(), 204, "{url}");
                    continue;
                }
                got += 1;
                let h = |k: &str| r.headers().get(k).map(|v| v.to_str().unwrap().to_string());
                seq[i] = h("x-seq").unwrap().parse().unwrap();
                let frame = h("x-frame").unwrap().parse().unwrap();
                assert_eq!(h("x-source-size").as_deref(), Some("480x360"));
                let overlay = h("x-overlay").map(|o| serde_json::from_str(&o).expect("JSON"));
                let mut jpeg = Vec::new();
                r.body_mut().as_reader().read_to_end(&mut jpeg).unwrap();
                pictures[i].push(Picture {
                    frame,
                    overlay,
                    jpeg,
                });
            }
            if got == 0 {
                std::thread::sleep(Duration::from_millis(20));
            }
        }
        (grids, pictures)
    });
    assert_eq!(f.report.completed(), N, "{:?}", f.report.last_line());
    const TOL: f64 = 3.0;
    let mut checked = 0;
    let (mut moved, mut worst) = (0, 0.0f64);
    for (i, pics) in pictures.iter().enumerate() {
        let name = &f.report.drones[i].name;
        let det =
            hopdrone::detect::Detector::new(hopdrone::detect::DetectorConfig::for_grid(grids[i]));
        let with = pics.iter().filter(|p| p.overlay.is_some()).count();
        // Every picture of a flight has a summary; only one the hub dropped (counted in the
        // drone's `dropped`) or applied over 200 ms late goes without.
        assert!(
            with * 10 >= pics.len() * 9,
            "{name}: {with} of {} pictures with an overlay",
            pics.len()
        );
        let (mut marked, mut previous): (usize, Option<Vec<[[f64; 2]; 4]>>) = (0, None);
        for p in pics {
            let Some(o) = &p.overlay else { continue };
            // The overlay is that picture's frame's, whatever the newest summary is by now.
            assert_eq!(o["frame"].as_u64(), Some(p.frame), "{name}");
            assert_eq!(
                (o["width"].as_u64(), o["height"].as_u64()),
                (Some(480), Some(360))
            );
            checked += 1;
            let known = known_corners(o);
            if known.is_empty() {
                continue;
            }
            // Where the marker is in this very JPEG (corners scaled if it were halved).
            let img = image::load_from_memory(&p.jpeg).expect("a JPEG").to_luma8();
            let k = img.width() as f64 / 480.0;
            let found: Vec<[[f64; 2]; 4]> = det
                .detect(&img)
                .iter()
                .map(|d| d.corners.map(|c| [c.x as f64 / k, c.y as f64 / k]))
                .collect();
            for c in &known {
                let gap = found
                    .iter()
                    .map(|d| corner_gap(c, d))
                    .fold(f64::MAX, f64::min);
                assert!(
                    gap <= TOL,
                    "{name}, frame {}: overlay corners {c:?} are {gap:.1} px from the JPEG's markers {found:?}",
                    p.frame
                );
                worst = worst.max(gap);
                checked += 1;
                // Would the previous picture's overlay have been off here? (What a lagging
                // overlay would show.)
                if let Some(prev) = &previous {
                    if prev.iter().all(|q| corner_gap(c, q) > TOL) {
                        moved += 1;
                    }
                }
            }
            previous = Some(known);
            marked += 1;
        }
        println!(
            "{name}: {} pictures, {with} with an overlay, {marked} with a recognised marker",
            pics.len()
        );
        assert!(marked >= MARKED, "{name}: {marked} pictures with a marker");
    }
    println!(
        "overlays checked {checked}; worst corner gap {worst:.2} px; {moved} markers more than {TOL} px from the previous picture's"
    );
    // The marker moved between pictures: an overlay from another frame would have shown it.
    assert!(moved >= 3, "{moved} moved markers");
    assert!(checked >= N * MARKED * 2, "{checked}");
}

#[test]
fn a_drones_land_button_lands_that_drone_only_and_the_others_complete() {
    const N: usize = 3;
    let (f, (evil, wrong, ok)) = fly_watched(N, |base, demo| {
        wait_airborne(demo, &[0]);
        // A page on another site cannot land it; an index the swarm lacks is not found.
        let evil = post(
            &format!("{base}/api/drone/0/land"),
            Some("http://evil.example"),
        );
        let wrong = post(&format!("{base}/api/drone/7/land"), Some(base));
        let ok = post(&format!("{base}/api/drone/0/land"), Some(base));
        (evil, wrong, ok)
    });
    assert_eq!(evil.0, 403);
    assert_eq!(wrong.0, 404);
    assert!(wrong.1.contains("0 to 2"), "{}", wrong.1);
    assert_eq!(ok.0, 202, "{}", ok.1);
    let r = &f.report;
    assert!(f.all_down);
    assert!(r.land_all.is_none(), "{:?}", r.land_all);
    let d1 = r.drones[0].flight.as_ref().expect("flew");
    assert_eq!(d1.outcome, Outcome::Cancelled);
    let want = expected_commands(&Mission::builtin());
    let flew = f.records[0].motion_commands();
    assert_eq!(flew.last().map(String::as_str), Some("land"), "{flew:?}");
    assert_ne!(flew, want, "d1 landed mid-mission");
    let mut checked = 0;
    for i in 1..N {
        assert!(r.drones[i].completed(), "{}", r.drones[i].outcome_text());
        assert_eq!(f.records[i].motion_commands(), want, "drone {i} flew on");
        assert!(f.after["drones"][i]["state"]["land"]["requested_t_ms"].is_null());
        checked += 3;
    }
    assert_eq!(r.completed(), N - 1);
    let land = &f.after["drones"][0]["state"]["land"];
    assert_eq!(land["requested_by"], "the browser");
    assert!(land["landing_t_ms"].is_number(), "{land}");
    assert!(f.after["land_all"].is_null());
    assert_eq!(checked, 6);
}

#[test]
fn land_all_lands_every_drone_at_once_through_the_swarms_landing() {
    const N: usize = 3;
    let (f, (host, ok)) = fly_watched(N, |base, demo| {
        wait_airborne(demo, &[0, 1, 2]);
        // A name DNS could point here is refused (421) before anything else.
        let mut raw = TcpStream::connect(base.trim_start_matches("http://")).unwrap();
        raw.write_all(b"POST /api/land HTTP/1.1\r\nHost: evil.example\r\nContent-Length: 0\r\nConnection: close\r\n\r\n")
            .unwrap();
        let mut answer = String::new();
        raw.read_to_string(&mut answer).unwrap();
        let ok = post(&format!("{base}/api/land"), Some(base));
        (answer, ok)
    });
    assert!(host.starts_with("HTTP/1.1 421"), "{host}");
    assert_eq!(ok.0, 202, "{}", ok.1);
    let r = &f.report;
    assert!(f.all_down, "every simulated drone is down");
    assert!(
        r.land_all
            .as_deref()
            .is_some_and(|w| w.contains("LAND ALL from the view")),
        "{:?}",
        r.land_all
    );
    assert!(!r.any_landing_failed());
    assert_eq!(r.completed(), 0);
    assert_eq!(
        r.last_line(),
        "swarm: 0 of 3 drones completed their missions and landed"
    );
    let (times, spread) = common_swarm::land_times(&f.records);
    println!("LAND ALL: land commands at {times:.2?} s simulated");
    // At once, not one after another (a landing takes 1–2 s): within 1 s of wall time.
    assert!(spread / SCALE < 1.0, "land at {times:?} (simulated s)");
    let mut checked = 0;
    for i in 0..N {
        let d = &r.drones[i];
        assert_eq!(d.flight.as_ref().expect("flew").outcome, Outcome::Cancelled);
        let s = &f.after["drones"][i]["state"];
        assert_eq!(s["land"]["requested_by"], "the browser");
        assert!(s["land"]["landing_t_ms"].is_number());
        assert_eq!(s["outcome"], "cancelled");
        checked += 4;
    }
    assert_eq!(f.after["land_all"]["requested_by"], "the browser");
    assert_eq!(checked, 12);
}

#[test]
fn off_loopback_every_swarm_request_needs_the_token_and_a_foreign_origin_is_refused() {
    // Bound to every interface so that a token is needed; connected to through 127.0.0.1 only.
    // Nothing flies: the view alone, before the swarm hands it its landing.
    let _turn = common_swarm::one_at_a_time();
    let demo = SwarmDemo::start(&config(2), &mut |_, _| {}).unwrap();
    let cancel = Arc::new(AtomicBool::new(false));
    let view = view_of(&demo, "0.0.0.0:0", cancel.clone());
    let token = view.token().expect("a token off loopback").to_string();
    assert_eq!(token.len(), 32);
    assert!(view.url().ends_with(&format!("/?token={token}")));
    let base = format!("http://127.0.0.1:{}", view.addr().port());
    let a = agent();
    let status = |path: &str| {
        a.get(&format!("{base}{path}"))
            .call()
            .unwrap()
            .status()
            .as_u16()
    };
    let paths = [
        "/",
        "/api/swarm",
        "/api/drone/0/state",
        "/api/drone/1/frame.jpg?wait_ms=0",
        "/api/drone/0/events",
        "/api/drone/1/stream.mjpg",
    ];
    let mut checked = 0;
    for p in paths {
        assert_eq!(status(p), 401, "{p}");
        checked += 1;
    }
    assert_eq!(status("/api/swarm?token=0123"), 401);
    assert_eq!(status(&format!("/api/swarm?token={token}")), 200);
    assert_eq!(status(&format!("/?token={token}")), 200);
    assert_eq!(status(&format!("/api/drone/1/state?token={token}")), 200);
    assert_eq!(status(&format!("/api/drone/2/state?token={token}")), 404);
    assert_eq!(
        a.get(&format!("{base}/api/drone/0/state"))
            .header("Authorization", &format!("Bearer {token}"))
            .call()
            .unwrap()
            .status(),
        200
    );
    let land = |path: &str, origin: Option<&str>, token: Option<&str>| {
        let mut r = a.post(&format!("{base}{path}"));
        if let Some(o) = origin {
            r = r.header("Origin", o);
        }
        if let Some(t) = token {
            r = r.header("X-Hopdrone-Token", t);
        }
        r.send_empty().unwrap().status().as_u16()
    };
    assert_eq!(land("/api/land", None, None), 401);
    assert_eq!(land("/api/land", Some(&base), None), 401);
    assert_eq!(land("/api/drone/0/land", Some(&base), None), 401);
    assert_eq!(
        land("/api/land", Some("http://evil.example"), Some(&token)),
        403
    );
    assert_eq!(
        land(
            "/api/drone/1/land",
            Some("http://evil.example"),
            Some(&token)
        ),
        403
    );
    assert!(!cancel.load(Ordering::SeqCst), "nothing refused landed");
    assert!(!view.land_requested());
    // Not flying yet: a drone's button has nothing to land; LAND ALL stops the run before it
    // starts through the run's cancel flag (the swarm turns that into its landing).
    assert_eq!(land("/api/drone/0/land", Some(&base), Some(&token)), 409);
    assert!(!cancel.load(Ordering::SeqCst));
    assert_eq!(land("/api/land", Some(&base), Some(&token)), 202);
    assert!(cancel.load(Ordering::SeqCst) && view.land_requested());
    assert_eq!(checked, paths.len());
    drop(view);
    let _ = demo.fleet.shutdown();
}

#[test]
fn demo_drones_view_flies_when_the_grid_opens_and_land_all_ends_it_with_exit_1() {
    let _turn = common_swarm::one_at_a_time();
    let mut child = Command::new(env!("CARGO_BIN_EXE_hopdrone"))
        .args(["demo", "--drones", "2", "--view", "127.0.0.1:0"])
        .args([
            "--video-size",
            "480x352",
            "--time-scale",
            "2",
            "--fps",
            "10",
        ])
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("hopdrone runs");
    let out = Arc::new(Mutex::new(Vec::<String>::new()));
    let stdout = child.stdout.take().unwrap();
    let o = out.clone();
    std::thread::spawn(move || {
        for line in BufReader::new(stdout).lines().map_while(Result::ok) {
            o.lock().unwrap().push(line);
        }
    });
    // The first printed line that starts with `prefix` and contains `part`.
    let wait_line = |prefix: &str, part: &str, within: Duration| -> String {
        let t = Instant::now();
        loop {
            let found = out
                .lock()
                .unwrap()
                .iter()
                .find(|l| l.starts_with(prefix) && l.contains(part))
                .cloned();
            if let Some(l) = found {
                return l;
            }
            assert!(
                t.elapsed() < within,
                "no '{prefix}…{part}' line; printed:\n{}",
                out.lock().unwrap().join("\n")
            );
            std::thread::sleep(Duration::from_millis(20));
        }
    };
    let wait_for = |prefix: &str, within: Duration| wait_line(prefix, "", within);
    let url = wait_for("view: http://127.0.0.1:", Duration::from_secs(30));
    let base = url
        .trim_start_matches("view: ")
        .trim_end_matches('/')
        .to_string();
    std::thread::sleep(Duration::from_millis(500));
    assert!(
        !out.lock().unwrap().iter().any(|l| l.contains("takeoff")),
        "nothing flies before the page opens"
    );
    let mut r = agent().get(&format!("{base}/")).call().unwrap();
    let page = r.body_mut().read_to_string().unwrap();
    assert!(page.contains(">land d1</button>") && page.contains(">land d2</button>"));
    wait_line("[d1] ", "<- takeoff: ok", Duration::from_secs(60));
    wait_line("[d2] ", "<- takeoff: ok", Duration::from_secs(60));
    let (status, _) = post(&format!("{base}/api/land"), Some(&base));
    assert_eq!(status, 202);
    let every = wait_for("[swarm] LANDING EVERY DRONE: ", Duration::from_secs(10));
    assert!(
        every.contains("LAND ALL from the view (by the browser)"),
        "{every}"
    );
    let last = wait_for("swarm: ", Duration::from_secs(60));
    assert_eq!(
        last,
        "swarm: 0 of 2 drones completed their missions and landed"
    );
    wait_for("view: still showing the flight", Duration::from_secs(10));
    // SAFETY: kill(2) on our own child's pid with a valid signal number.
    unsafe {
        libc::kill(child.id() as i32, libc::SIGINT);
    }
    let t = Instant::now();
    let code = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s.code().unwrap_or(-1);
        }
        if t.elapsed() > Duration::from_secs(20) {
            let _ = child.kill();
            panic!("the demo did not stop on Ctrl-C");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    assert_eq!(code, 1, "the view landed it, not a signal");
}

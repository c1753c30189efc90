//! What each fuzz target does with one input, shared by the libFuzzer targets
//! (fuzz/fuzz_targets/*.rs) and the normal test suite (tests/regressions.rs replays the seeds
//! and every crash input through the same code). Each function must not panic on any input;
//! the asserts inside check properties that hold for every input.
#![allow(dead_code)]

use std::path::PathBuf;
use std::sync::OnceLock;
use std::time::Instant;

use hopdrone::detect::{Detector, DetectorConfig};
use hopdrone::hopfield::PatternSet;
use hopdrone::pilot::Mission;
use hopdrone::tello::sim::Scenario;
use hopdrone::tello::state::Telemetry;
use hopdrone::tello::{Client, ClientConfig, Command, Reply, State};
use hopdrone::video::nal::{split_all, NalSplitter};
use hopdrone::video::sps::{parse_sps, MAX_SIDE};
use hopdrone::video::{Decoder, FrameAssembler};
use image::GrayImage;
use imageproc::contours::Contour;

#[path = "../tests/imageproc_published/mod.rs"]
mod imageproc_published;

/// A fuzz target: takes any bytes, must never panic.
pub type Target = fn(&[u8]);

/// Every target by name, for replaying a folder of inputs.
pub const TARGETS: [(&str, Target); 13] = [
    ("nal_splitter", nal_splitter),
    ("sps_parse", sps_parse),
    ("frame_assembler", frame_assembler),
    ("decoder", decoder),
    ("state_parse", state_parse),
    ("reply_parse", reply_parse),
    ("command_parse", command_parse),
    ("pattern_toml", pattern_toml),
    ("mission_toml", mission_toml),
    ("scenario_toml", scenario_toml),
    ("detect", detect),
    ("contours", contours),
    ("client_state", client_state),
];

/// The Annex-B splitter fed arbitrary bytes in arbitrary pieces, as UDP delivers them. First
/// byte: piece length (1..=256) and whether a small NAL cap is set.
pub fn nal_splitter(data: &[u8]) {
    let (head, rest) = match data.split_first() {
        Some((h, r)) => (*h, r),
        None => (0, data),
    };
    let piece = head as usize + 1;
    let mut s = if head & 1 == 0 {
        NalSplitter::new()
    } else {
        NalSplitter::with_max_nal(64 + head as usize * 8)
    };
    for chunk in rest.chunks(piece) {
        s.push(chunk);
        let _ = s.pending_head();
        while let Some(n) = s.pop() {
            let _ = (n.nal_type(), n.is_vcl(), n.is_first_slice());
            assert!(n.annex_b().len() >= n.payload().len());
        }
    }
    s.finish();
    while s.pop().is_some() {}
    let _ = (s.stats(), s.in_unit(), s.pending_bytes());
    let _ = split_all(rest);
}

/// The SPS check that stands before openh264 (h264-reader's parser and our limits). First
/// byte: bit 0 allows High profile; the rest is the SPS payload, header byte first. What it
/// accepts must be a picture openh264 can hold.
pub fn sps_parse(data: &[u8]) {
    let (head, rest) = match data.split_first() {
        Some((h, r)) => (*h, r),
        None => (0, data),
    };
    if let Ok(s) = parse_sps(rest, head & 1 == 1) {
        assert!(s.coded_width % 16 == 0 && s.coded_height % 16 == 0);
        assert!(s.coded_width <= MAX_SIDE && s.coded_height <= MAX_SIDE);
        assert!(matches!(s.profile_idc, 66 | 77 | 100));
    }
}

/// The Tello frame assembler fed arbitrary datagrams: sizes from a cycle seeded by the first
/// byte, full 1460-byte datagrams (the Tello's "more of this frame follows") mixed with short ones.
pub fn frame_assembler(data: &[u8]) {
    let (head, rest) = match data.split_first() {
        Some((h, r)) => (*h, r),
        None => (0, data),
    };
    let now = Instant::now();
    let datagrams = head & 1 == 0;
    let mut a = if datagrams {
        FrameAssembler::tello()
    } else {
        FrameAssembler::stream()
    };
    let mut off = 0usize;
    let mut k = head as usize;
    while off < rest.len() {
        k = k.wrapping_mul(31).wrapping_add(7);
        let len = if k.is_multiple_of(3) {
            1460
        } else {
            1 + k % 1460
        };
        let end = (off + len).min(rest.len());
        if datagrams {
            a.push_datagram(&rest[off..end], now);
        } else {
            a.push_bytes(&rest[off..end], now);
        }
        for u in a.drain() {
            let _ = (u.is_idr(), u.has_picture(), u.to_annex_b().len());
        }
        off = end;
    }
    a.finish(now);
    for u in a.drain() {
        let _ = (u.is_idr(), u.has_picture(), u.to_annex_b().len());
    }
    let _ = a.stats();
}

/// The openh264 wrapper fed arbitrary bytes: whole (odd first byte, twice) or as the access
/// units the assembler makes of them.
pub fn decoder(data: &[u8]) {
    let Ok(mut d) = Decoder::new() else { return };
    if data.first().is_some_and(|b| b & 1 == 1) {
        let _ = d.decode(data);
        let _ = d.decode(data);
        return;
    }
    let mut a = FrameAssembler::stream();
    let now = Instant::now();
    a.push_bytes(data, now);
    a.finish(now);
    let units: Vec<_> = a.drain().collect();
    for u in &units {
        if let Ok(Some(img)) = d.decode_unit(u) {
            assert!(img.width() > 0 && img.height() > 0);
        }
    }
    d.resync();
    let _ = (d.stats(), d.sps(), d.waiting_for_idr());
}

/// The state-packet parser (UDP 8890); what it writes must read back.
pub fn state_parse(data: &[u8]) {
    if let Ok(s) = State::parse(data) {
        let _ = s.airborne();
        let wire = s.to_wire();
        assert!(
            State::parse(wire.as_bytes()).is_ok(),
            "to_wire output does not parse: {wire:?}"
        );
    }
}

/// The client's handling of telemetry, with any values the network can send: one state packet
/// per line, each parsed, compared with the previous one for motion (the lost-move and landing
/// checks), fed to a client's telemetry and its battery check, and the client asked whether the
/// drone is airborne (fresh telemetry can overrule its belief). Every field is then also tried
/// at the i32 extremes. A debug build (cargo fuzz's) checks every addition for overflow.
pub fn client_state(data: &[u8]) {
    use hopdrone::tello::state::TelemetryFeed;
    static CLIENT: OnceLock<(Client, TelemetryFeed)> = OnceLock::new();
    let (client, feed) = CLIENT.get_or_init(|| {
        // Nothing is ever sent: the drone's address is loopback's discard port.
        let client = Client::connect(ClientConfig {
            drone: "127.0.0.1:9".parse().unwrap(),
            bind: "127.0.0.1:0".parse().unwrap(),
            keepalive: None,
            ..ClientConfig::default()
        })
        .expect("a client on loopback");
        let (telemetry, feed) = Telemetry::manual();
        client.attach_telemetry(telemetry);
        (client, feed)
    });
    let from = "127.0.0.1:8889".parse().unwrap();
    let mut states: Vec<State> = data
        .split(|&b| b == b'\n')
        .filter_map(|l| State::parse(l).ok())
        .collect();
    for v in [i32::MIN, i32::MAX, -1, 0] {
        let f = Some(v);
        states.push(State {
            h: f,
            tof: f,
            yaw: f,
            pitch: f,
            roll: f,
            vgx: f,
            vgy: f,
            vgz: f,
            bat: f,
            templ: f,
            temph: f,
            time: f,
            ..State::default()
        });
    }
    for w in states.windows(2) {
        let _ = (w[1].moved_since(&w[0]), w[0].moved_since(&w[1]));
    }
    for s in states {
        let _ = s.airborne();
        let _ = client.observe_state(&s);
        feed.publish(s, from);
        let _ = client.is_airborne();
        let _ = client.battery_below_limit();
    }
}

/// The reply parser (UDP 8889), and matching a reply to the commands that may await it.
pub fn reply_parse(data: &[u8]) {
    let r = Reply::parse(data);
    let _ = (r.is_ok(), r.number());
    for c in [
        "command",
        "takeoff",
        "battery?",
        "forward 50",
        "cw 90",
        "sdk?",
    ] {
        let cmd: Command = c.parse().expect("a valid command");
        let _ = r.fits(&cmd);
    }
    if let Ok(s) = std::str::from_utf8(data) {
        let _ = hopdrone::tello::reply::leading_number(s);
    }
}

/// `str::parse::<Command>`; what parses must print and parse back the same.
pub fn command_parse(data: &[u8]) {
    let Ok(s) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(c) = s.parse::<Command>() {
        let wire = c.to_string();
        let again: Command = wire
            .parse()
            .unwrap_or_else(|e| panic!("{c:?} prints as {wire:?}, which does not parse: {e}"));
        assert_eq!(again, c, "{wire:?}");
    }
}

/// The pattern-set TOML loader.
pub fn pattern_toml(data: &[u8]) {
    let Ok(s) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(set) = PatternSet::from_toml_str(s) {
        let _ = set.index_of("p0");
    }
}

/// The mission TOML loader (a relative pattern file resolves in an empty folder); a mission
/// that loads must survive its own TOML.
pub fn mission_toml(data: &[u8]) {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    let Ok(s) = std::str::from_utf8(data) else {
        return;
    };
    let dir = DIR.get_or_init(|| {
        let d = std::env::temp_dir().join("hopdrone-fuzz-mission");
        let _ = std::fs::create_dir_all(&d);
        d
    });
    if let Ok(m) = Mission::parse(s, dir) {
        let _ = m.to_json();
        let text = m.to_toml_string();
        if let Err(e) = Mission::parse(&text, dir) {
            panic!("a loaded mission does not reload from its own TOML: {e}\n{text}");
        }
    }
}

/// The simulator scenario TOML loader.
pub fn scenario_toml(data: &[u8]) {
    let Ok(s) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(sc) = Scenario::from_toml_str(s) {
        let _ = sc.validate();
        for m in &sc.markers {
            let _ = m.grid();
        }
        let _ = sc.to_toml_string();
    }
}

/// A `w×h` image of the bytes `px`, repeated to fill it (black when there are none).
fn image_of(w: u32, h: u32, px: &[u8]) -> GrayImage {
    let n = (w * h) as usize;
    let buf: Vec<u8> = if px.is_empty() {
        vec![0; n]
    } else {
        px.iter().copied().cycle().take(n).collect()
    };
    GrayImage::from_raw(w, h, buf).expect("buffer sized to w*h")
}

/// The detector on arbitrary small images, as configured by default and decimating: width and
/// height from the first two bytes (0×0 up to 255×255), pixels from the rest (repeated; black
/// when there is none).
pub fn detect(data: &[u8]) {
    // Fuzzed images are small enough to be searched at full resolution; the second detector
    // decimates them anyway, so that the small-marker search (its gate, windows and their
    // candidates) runs on them too.
    static DET: OnceLock<Detector> = OnceLock::new();
    static DECIMATING: OnceLock<Detector> = OnceLock::new();
    if data.len() < 2 {
        return;
    }
    let img = image_of(data[0] as u32, data[1] as u32, &data[2..]);
    let decimating = DECIMATING.get_or_init(|| {
        Detector::new(DetectorConfig {
            decimate: 2,
            ..Default::default()
        })
    });
    for det in [DET.get_or_init(Detector::default), decimating] {
        for d in det.detect(&img) {
            assert!(d.corners.iter().all(|c| c.is_finite()), "{d:?}");
        }
    }
}

/// imageproc's `find_contours` as built here (patched: vendor/imageproc.patch) against the
/// published function (tests/imageproc_published/): the same borders, in the same order, with
/// the same types and parents, on any image at any threshold. First bytes: width and height
/// (each 1..=64), the threshold; then the pixels, repeated to fill the image.
pub fn contours(data: &[u8]) {
    if data.len() < 3 {
        return;
    }
    let (w, h, t) = (
        u32::from(data[0] % 64) + 1,
        u32::from(data[1] % 64) + 1,
        data[2],
    );
    let img = image_of(w, h, &data[3..]);
    let want = imageproc_published::find_contours_with_threshold(&img, t);
    let got: Vec<Contour<i32>> = imageproc::contours::find_contours_with_threshold(&img, t);
    assert_eq!(got.len(), want.len(), "number of borders");
    for (i, (g, w)) in got.iter().zip(&want).enumerate() {
        assert_eq!(g.border_type, w.border_type, "border {i}: type");
        assert_eq!(g.parent, w.parent, "border {i}: parent");
        assert_eq!(g.points, w.points, "border {i}: points");
    }
}

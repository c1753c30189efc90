//! Video pipeline tests on real encoded streams: openh264-encoded marker sequences (made here)
//! and the x264 clips in testdata/. Network traffic stays on 127.0.0.1.

mod common_cli;
use common_cli::*;

use std::net::UdpSocket;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use hopdrone::detect::{Detector, DetectorConfig};
use hopdrone::render::marker::marker_image;
use hopdrone::video::assemble::{Boundary, FrameAssembler};
use hopdrone::video::decode::{Decoder, DecoderOptions};
use hopdrone::video::encode::{packetize, Encoder, EncoderSettings};
use hopdrone::video::nal::NalSplitter;
use hopdrone::video::source::{FrameSource, H264FileSource, ImageSource, UdpConfig, UdpSource};
use hopdrone::video::VideoError;
use hopdrone::{BitGrid, GridSize};
use image::{GrayImage, Luma};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

// ---------------------------------------------------------------------------------------------
// Fixtures: marker frames drawn with exact cells, so the cells can be read back after coding.

/// A marker placed in a synthetic frame.
#[derive(Clone)]
struct Placed {
    grid: BitGrid,
    /// Top-left of the black border, pixels.
    x: u32,
    y: u32,
    cell: u32,
}

fn grid(seed: u64) -> BitGrid {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let size = GridSize::DEFAULT;
    let bits = (0..size.cells()).map(|_| rng.random_bool(0.5)).collect();
    BitGrid::new(size, bits).unwrap()
}

/// Frame `t` of a sequence: a lit gradient background, a marker that moves and one that stays,
/// and fresh noise.
fn scene(w: u32, h: u32, t: u32) -> (GrayImage, Vec<Placed>) {
    let cell = (w / 48).max(4);
    let side = cell * 12;
    // The moving marker stays in the left half, the fixed one sits top right: never overlapping.
    let moving = Placed {
        grid: grid(1),
        x: cell + (w / 10 + 7 * t) % (w / 2 - side - 2 * cell),
        y: cell + (h / 8 + 3 * t) % (h - side - 2 * cell),
        cell,
    };
    let fixed = Placed {
        grid: grid(2),
        x: w - side - 2 * cell,
        y: 2 * cell,
        cell,
    };
    let mut img = GrayImage::from_fn(w, h, |x, y| {
        Luma([(70 + (x * 90) / w + (y * 40) / h) as u8])
    });
    for m in [&moving, &fixed] {
        draw(&mut img, m);
    }
    // Sensor-like noise that changes every frame, so pictures cost Tello-like bits (several
    // datagrams each) and losses land inside pictures.
    let mut rng = ChaCha8Rng::seed_from_u64(1000 + t as u64);
    for p in img.pixels_mut() {
        p[0] = (p[0] as i32 + rng.random_range(-2..=2)).clamp(0, 255) as u8;
    }
    (img, vec![moving, fixed])
}

/// Pastes the render module's exact marker image (one white quiet cell around the border).
fn draw(img: &mut GrayImage, m: &Placed) {
    let marker = marker_image(&m.grid, m.cell, 1);
    image::imageops::replace(
        img,
        &marker,
        m.x as i64 - m.cell as i64,
        m.y as i64 - m.cell as i64,
    );
}

/// Reads the data cells at their centres (split at mid-grey): the marker survived coding if
/// this gives back its grid.
fn read_cells(img: &GrayImage, m: &Placed) -> BitGrid {
    let size = m.grid.size();
    let bits = (0..size.rows)
        .flat_map(|r| (0..size.cols).map(move |c| (r, c)))
        .map(|(r, c)| {
            let x = m.x + (c as u32 + 1) * m.cell + m.cell / 2;
            let y = m.y + (r as u32 + 1) * m.cell + m.cell / 2;
            img.get_pixel(x, y)[0] > 128
        })
        .collect();
    BitGrid::new(size, bits).unwrap()
}

fn mae(a: &GrayImage, b: &GrayImage) -> f64 {
    assert_eq!(a.dimensions(), b.dimensions());
    let s: u64 = a
        .as_raw()
        .iter()
        .zip(b.as_raw())
        .map(|(&p, &q)| (p as i32 - q as i32).unsigned_abs() as u64)
        .sum();
    s as f64 / a.as_raw().len() as f64
}

/// [`mae`] on every 4th pixel of every 4th row: enough to tell frames of a sequence apart.
fn coarse_mae(a: &GrayImage, b: &GrayImage) -> f64 {
    let (w, h) = a.dimensions();
    let mut s = 0u64;
    let mut n = 0u64;
    for y in (0..h).step_by(4) {
        for x in (0..w).step_by(4) {
            s += (a.get_pixel(x, y)[0] as i32 - b.get_pixel(x, y)[0] as i32).unsigned_abs() as u64;
            n += 1;
        }
    }
    s as f64 / n as f64
}

/// Asserts that the detector finds every marker of the source frame in a decoded frame, with its
/// bits (in some rotation) and its outer corners within 2 pixels.
fn assert_detected(detector: &Detector, decoded: &GrayImage, markers: &[Placed], what: &str) {
    let found = detector.detect(decoded);
    for (i, m) in markers.iter().enumerate() {
        let side = (m.cell * 12) as f32;
        let centre = glam::Vec2::new(m.x as f32 + side / 2.0, m.y as f32 + side / 2.0);
        let hit = found.iter().find(|d| {
            let c = d.corners.iter().copied().sum::<glam::Vec2>() / 4.0;
            c.distance(centre) < 2.0
        });
        let d = hit
            .unwrap_or_else(|| panic!("{what}: marker {i} not detected ({} found)", found.len()));
        assert!(
            (0..4).any(|k| d.bits == m.grid.rotated(k)),
            "{what}: marker {i} detected with wrong bits"
        );
        for c in d.corners {
            let near = [(0.0, 0.0), (side, 0.0), (side, side), (0.0, side)]
                .iter()
                .any(|&(dx, dy)| {
                    c.distance(glam::Vec2::new(m.x as f32 + dx, m.y as f32 + dy)) < 2.0
                });
            assert!(near, "{what}: marker {i} corner {c} off");
        }
    }
}

/// Asserts that a decoded frame shows the source frame's markers, cell for cell.
fn assert_markers_read(decoded: &GrayImage, markers: &[Placed], what: &str) {
    for (i, m) in markers.iter().enumerate() {
        assert_eq!(
            read_cells(decoded, m),
            m.grid,
            "{what}: marker {i} cells differ"
        );
    }
}

struct Sequence {
    frames: Vec<(GrayImage, Vec<Placed>)>,
    /// Encoded access units, one per frame.
    units: Vec<Vec<u8>>,
    idr: Vec<bool>,
}

/// A 960×720 marker sequence at Tello-like settings, encoded once for all tests.
fn tello_sequence() -> &'static Sequence {
    static SEQ: OnceLock<Sequence> = OnceLock::new();
    SEQ.get_or_init(|| encode_sequence(960, 720, 40, 5))
}

fn encode_sequence(w: u32, h: u32, n: u32, idr_interval: u32) -> Sequence {
    let settings = EncoderSettings {
        idr_interval,
        ..EncoderSettings::default()
    };
    let mut enc = Encoder::new(w, h, settings).unwrap();
    let mut seq = Sequence {
        frames: Vec::new(),
        units: Vec::new(),
        idr: Vec::new(),
    };
    for t in 0..n {
        let (img, markers) = scene(w, h, t);
        let f = enc.encode(&img).unwrap();
        seq.units.push(f.data);
        seq.idr.push(f.is_idr);
        seq.frames.push((img, markers));
    }
    seq
}

// ---------------------------------------------------------------------------------------------
// Encoder and decoder.

#[test]
fn every_idr_carries_its_parameter_sets_and_every_frame_decodes_faithfully() {
    let seq = tello_sequence();
    assert_eq!(
        seq.idr.iter().filter(|&&i| i).count(),
        8,
        "IDR every 5 frames"
    );
    let mut dec = Decoder::new().unwrap();
    for (i, unit) in seq.units.iter().enumerate() {
        let nals = hopdrone::video::nal::split_all(unit);
        let types: Vec<u8> = nals.iter().map(|n| n.nal_type()).collect();
        if seq.idr[i] {
            assert_eq!(
                &types[..2],
                &[7, 8],
                "frame {i}: SPS and PPS before the IDR"
            );
        }
        let img = dec
            .decode(unit)
            .unwrap()
            .unwrap_or_else(|| panic!("frame {i} did not decode: {:?}", dec.stats()));
        let (src, markers) = &seq.frames[i];
        assert!(
            mae(&img, src) < 3.0,
            "frame {i}: mean abs error {}",
            mae(&img, src)
        );
        assert_markers_read(&img, markers, &format!("frame {i}"));
    }
    assert_eq!(dec.stats().decoded, 40);
    assert_eq!(dec.stats().failed, 0);
    let bytes: usize = seq.units.iter().map(Vec::len).sum();
    let mbps = bytes as f64 * 8.0 * 30.0 / seq.units.len() as f64 / 1e6;
    // The rate control must not overshoot the 4 Mbit/s target by much.
    assert!(
        mbps < 6.0,
        "stream at {mbps:.2} Mbit/s, asked for at most 4"
    );
}

#[test]
fn decoding_starts_at_the_first_idr() {
    let seq = tello_sequence();
    let mut dec = Decoder::new().unwrap();
    // Join mid-stream, like a receiver after `streamon`: frames 3 and 4 are P frames.
    let mut first = None;
    for (i, unit) in seq.units.iter().enumerate().skip(3) {
        if let Some(img) = dec.decode(unit).unwrap() {
            first.get_or_insert((i, img));
        }
    }
    let (i, img) = first.expect("decoding started");
    assert_eq!(i, 5, "first decoded frame is the first IDR seen");
    assert_markers_read(&img, &seq.frames[5].1, "frame 5");
    assert_eq!(dec.stats().dropped, 2, "frames 3 and 4 dropped, not fed");
    assert_eq!(dec.stats().failed, 0);
}

// ---------------------------------------------------------------------------------------------
// Loopback UDP.

fn loopback_source() -> UdpSource {
    UdpSource::bind(UdpConfig {
        bind: "127.0.0.1:0".parse().unwrap(),
        frame_timeout: Duration::from_secs(3),
        ..UdpConfig::default()
    })
    .unwrap()
}

#[test]
fn a_tello_like_stream_over_loopback_udp_decodes_to_every_frame() {
    let seq = tello_sequence();
    let mut source = loopback_source();
    let to = source.local_addr();
    assert!(to.ip().is_loopback());
    let tx = UdpSocket::bind("127.0.0.1:0").unwrap();
    let detector = Detector::new(DetectorConfig::default());
    for (i, unit) in seq.units.iter().enumerate().take(30) {
        let sent = Instant::now();
        let datagrams = packetize(unit, 1460);
        assert!(datagrams.iter().all(|d| d.len() <= 1460));
        assert!(
            datagrams.last().unwrap().len() < 1460,
            "a short datagram ends the frame"
        );
        for d in &datagrams {
            tx.send_to(d, to).unwrap();
        }
        // Lockstep: take each frame before sending the next, so none is skipped.
        let frame = source
            .next_frame()
            .unwrap_or_else(|e| panic!("frame {i}: {e}; stats {:?}", source.stats()))
            .expect("source is live");
        assert_eq!(frame.index, i as u64);
        assert!(frame.arrived >= sent && frame.arrived <= Instant::now());
        let (src, markers) = &seq.frames[i];
        assert!(mae(&frame.image, src) < 3.0);
        assert_markers_read(&frame.image, markers, &format!("UDP frame {i}"));
        assert_detected(&detector, &frame.image, markers, &format!("UDP frame {i}"));
    }
    let stats = source.stats();
    assert_eq!(stats.decoder.decoded, 30);
    assert_eq!(stats.skipped, 0);
    assert_eq!(
        stats.assembler.by_start_code, 0,
        "every frame closed by its short datagram"
    );
}

#[test]
fn a_slow_consumer_gets_the_newest_frame_and_the_rest_are_counted_skipped() {
    let seq = tello_sequence();
    let mut source = loopback_source();
    let to = source.local_addr();
    let tx = UdpSocket::bind("127.0.0.1:0").unwrap();
    let n = 20;
    for unit in seq.units.iter().take(n) {
        for d in packetize(unit, 1460) {
            tx.send_to(&d, to).unwrap();
        }
        // Pace the sender a little so the receive buffer never overflows.
        std::thread::sleep(Duration::from_millis(3));
    }
    // Wait until the decoder thread has worked through everything sent.
    let deadline = Instant::now() + Duration::from_secs(5);
    while source.slot_stats().published < n as u64 && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(5));
    }
    let frame = source.next_frame().unwrap().unwrap();
    assert_eq!(
        frame.index,
        n as u64 - 1,
        "the consumer sees the newest frame"
    );
    assert_markers_read(&frame.image, &seq.frames[n - 1].1, "newest frame");
    let slot = source.slot_stats();
    assert_eq!(slot.published, n as u64);
    assert_eq!(slot.taken, 1);
    assert_eq!(slot.skipped, n as u64 - 1);
    assert_eq!(source.stats().skipped, n as u64 - 1);
    // Nothing was queued: the next call waits for new video and says so.
    match source.next_frame() {
        Err(VideoError::NoVideo { .. }) => {}
        other => panic!("expected NoVideo, got {other:?}"),
    }
}

#[test]
fn udp_source_ignores_other_senders_when_told_the_drone_address() {
    let seq = tello_sequence();
    let mut source = UdpSource::bind(UdpConfig {
        bind: "127.0.0.1:0".parse().unwrap(),
        only_from: Some("127.0.0.2".parse().unwrap()),
        frame_timeout: Duration::from_millis(300),
        ..UdpConfig::default()
    })
    .unwrap();
    let tx = UdpSocket::bind("127.0.0.1:0").unwrap();
    for d in packetize(&seq.units[0], 1460) {
        tx.send_to(&d, source.local_addr()).unwrap();
    }
    assert!(matches!(
        source.next_frame(),
        Err(VideoError::NoVideo { .. })
    ));
    assert!(source.stats().assembler.datagrams == 0);
}

// ---------------------------------------------------------------------------------------------
// Loss.

#[test]
fn with_five_percent_of_datagrams_lost_decoding_recovers_at_each_intact_idr() {
    let seq = tello_sequence();
    let mut intact_idrs_after_loss = 0;
    for seed in 1..=3 {
        intact_idrs_after_loss += lossy_run(seq, seed);
    }
    // With key frames of ~25 datagrams, only some survive 5 % loss whole; the seeds must give
    // several that do, after a loss, for the test to mean anything.
    assert!(
        intact_idrs_after_loss >= 3,
        "only {intact_idrs_after_loss} recoveries exercised"
    );
}

/// Streams the sequence through the Tello assembler with 5 % of datagrams dropped (seeded),
/// checks what was decoded, and returns how many intact IDRs followed a loss.
fn lossy_run(seq: &Sequence, seed: u64) -> usize {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut asm = FrameAssembler::tello();
    let mut dec = Decoder::new().unwrap();
    let mut decoded: Vec<GrayImage> = Vec::new();
    // Which frames arrived whole.
    let mut intact = Vec::new();
    let (mut sent, mut lost) = (0, 0);
    let t = Instant::now();
    let mut decode_ready = |asm: &mut FrameAssembler, dec: &mut Decoder| {
        while let Some(au) = asm.pop() {
            if let Some(img) = dec.decode_unit(&au).unwrap() {
                decoded.push(img);
            }
        }
    };
    for unit in &seq.units {
        let mut whole = true;
        for d in packetize(unit, 1460) {
            sent += 1;
            if rng.random_bool(0.05) {
                lost += 1;
                whole = false;
                continue;
            }
            asm.push_datagram(&d, t);
            decode_ready(&mut asm, &mut dec);
        }
        intact.push(whole);
    }
    asm.finish(t);
    decode_ready(&mut asm, &mut dec);
    assert!(
        lost > 0 && (lost as f64 / sent as f64) < 0.1,
        "seed {seed}: {lost} of {sent} lost"
    );
    assert!(
        sent > 5 * seq.units.len(),
        "frames span several datagrams, as on a Tello"
    );

    // Identify each decoded frame by the source frame it is closest to (the marker moves).
    let ids: Vec<usize> = decoded
        .iter()
        .map(|img| {
            (0..seq.frames.len())
                .min_by(|&a, &b| {
                    coarse_mae(img, &seq.frames[a].0).total_cmp(&coarse_mae(img, &seq.frames[b].0))
                })
                .unwrap()
        })
        .collect();
    // Each intact IDR, and every intact frame after it up to the next loss, is decoded, and
    // decoded cleanly (its markers read exactly): that is the recovery.
    let mut chain = vec![false; seq.units.len()];
    for i in 0..seq.units.len() {
        chain[i] = intact[i] && (seq.idr[i] || (i > 0 && chain[i - 1]));
    }
    for i in (0..seq.units.len()).filter(|&i| chain[i]) {
        let k = ids.iter().position(|&id| id == i);
        let k = k.unwrap_or_else(|| {
            panic!("seed {seed}: frame {i} (intact, after an intact IDR) not decoded")
        });
        assert_markers_read(
            &decoded[k],
            &seq.frames[i].1,
            &format!("seed {seed}: frame {i}"),
        );
    }
    // Frames after a loss and before the next IDR may be damaged even when openh264 reports no
    // error (H.264 has no checksum: a slice missing a datagram can still parse as a whole
    // picture). Count them; the detector and the pilot's vote must absorb these.
    let damaged = decoded
        .iter()
        .zip(&ids)
        .filter(|(img, &id)| {
            !chain[id]
                && seq.frames[id]
                    .1
                    .iter()
                    .any(|m| read_cells(img, m) != m.grid)
        })
        .count();
    let intact_idrs_after_loss = (0..seq.units.len())
        .filter(|&i| seq.idr[i] && intact[i] && intact[..i].contains(&false))
        .count();
    let s = dec.stats();
    eprintln!(
        "loss seed {seed}: {lost}/{sent} datagrams lost, {} frames decoded ({damaged} damaged, not reported by openh264), {intact_idrs_after_loss} intact IDRs after a loss, {s:?}",
        decoded.len()
    );
    assert!(
        s.failed + s.dropped > 0,
        "seed {seed}: losses were noticed: {s:?}"
    );
    if intact_idrs_after_loss > 0 {
        assert!(s.recoveries >= 1, "seed {seed}: {s:?}");
    }
    intact_idrs_after_loss
}

// ---------------------------------------------------------------------------------------------
// Splitter and assembler: property tests on real streams.

/// A small openh264 stream and its NAL units as openh264 itself reports them (the oracle).
struct SmallStream {
    bytes: Vec<u8>,
    nals: Vec<Vec<u8>>,
    /// NAL payloads grouped by frame.
    frames: Vec<Vec<Vec<u8>>>,
}

fn small_stream() -> &'static SmallStream {
    static S: OnceLock<SmallStream> = OnceLock::new();
    S.get_or_init(|| {
        use openh264::encoder::{EncoderConfig, IntraFramePeriod};
        use openh264::formats::YUVBuffer;
        let (w, h) = (320u32, 240u32);
        let cfg = EncoderConfig::new()
            .skip_frames(false)
            .intra_frame_period(IntraFramePeriod::from_num_frames(4));
        let mut enc =
            openh264::encoder::Encoder::with_api_config(openh264::OpenH264API::from_source(), cfg)
                .unwrap();
        let mut s = SmallStream {
            bytes: Vec::new(),
            nals: Vec::new(),
            frames: Vec::new(),
        };
        for t in 0..10 {
            let (img, _) = scene(w, h, t * 3);
            let mut yuv = img.into_raw();
            yuv.resize((w * h * 3 / 2) as usize, 128);
            let bs = enc
                .encode(&YUVBuffer::from_vec(yuv, w as usize, h as usize))
                .unwrap();
            let mut frame = Vec::new();
            for l in 0..bs.num_layers() {
                let layer = bs.layer(l).unwrap();
                for n in 0..layer.nal_count() {
                    let nal = layer.nal_unit(n).unwrap();
                    s.bytes.extend_from_slice(nal);
                    let sc = if nal.starts_with(&[0, 0, 0, 1]) { 4 } else { 3 };
                    frame.push(nal[sc..].to_vec());
                }
            }
            s.nals.extend(frame.iter().cloned());
            s.frames.push(frame);
        }
        s
    })
}

fn chunk_at<'a>(data: &'a [u8], cuts: &[usize]) -> Vec<&'a [u8]> {
    let mut cuts: Vec<usize> = cuts.iter().map(|c| c % (data.len() + 1)).collect();
    cuts.sort_unstable();
    let mut out = Vec::new();
    let mut prev = 0;
    for c in cuts {
        out.push(&data[prev..c]);
        prev = c;
    }
    out.push(&data[prev..]);
    out
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn any_chunking_gives_exactly_the_original_nal_units(cuts in prop::collection::vec(any::<usize>(), 0..200)) {
        let s = small_stream();
        let mut sp = NalSplitter::new();
        let mut got = Vec::new();
        for c in chunk_at(&s.bytes, &cuts) {
            sp.push(c);
            while let Some(n) = sp.pop() { got.push(n.payload().to_vec()); }
        }
        sp.finish();
        while let Some(n) = sp.pop() { got.push(n.payload().to_vec()); }
        prop_assert_eq!(got, s.nals.clone());
        prop_assert_eq!(sp.stats().junk_bytes, 0);
    }

    #[test]
    fn any_chunking_of_a_byte_stream_gives_exactly_the_original_frames(cuts in prop::collection::vec(any::<usize>(), 0..100)) {
        let s = small_stream();
        let t = Instant::now();
        let mut a = FrameAssembler::stream();
        for c in chunk_at(&s.bytes, &cuts) { a.push_bytes(c, t); }
        a.finish(t);
        let got: Vec<Vec<Vec<u8>>> = a.drain().map(|u| u.nals.iter().map(|n| n.payload().to_vec()).collect()).collect();
        prop_assert_eq!(got, s.frames.clone());
    }

    #[test]
    fn full_size_datagrams_fall_back_on_start_codes(size in 16usize..1500) {
        // Every datagram exactly full: the short-datagram rule never fires.
        let s = small_stream();
        let t = Instant::now();
        let mut a = FrameAssembler::with_datagram_size(size);
        let whole = s.bytes.len() / size * size;
        for c in s.bytes[..whole].chunks(size) { a.push_datagram(c, t); }
        a.push_bytes(&s.bytes[whole..], t);
        a.finish(t);
        let units: Vec<_> = a.drain().collect();
        prop_assert!(units[..units.len() - 1].iter().all(|u| u.boundary == Boundary::StartCode));
        let got: Vec<Vec<Vec<u8>>> = units.iter().map(|u| u.nals.iter().map(|n| n.payload().to_vec()).collect()).collect();
        prop_assert_eq!(got, s.frames.clone());
    }

    #[test]
    fn random_bytes_never_panic(data in prop::collection::vec(any::<u8>(), 0..4000), cuts in prop::collection::vec(any::<usize>(), 0..40), size in 1usize..1500) {
        let t = Instant::now();
        let mut a = FrameAssembler::with_datagram_size(size);
        let mut dec = Decoder::new().unwrap();
        for c in chunk_at(&data, &cuts) {
            a.push_datagram(c, t);
            for u in a.drain().collect::<Vec<_>>() { let _ = dec.decode_unit(&u); }
        }
        a.finish(t);
        for u in a.drain().collect::<Vec<_>>() { let _ = dec.decode_unit(&u); }
        let _ = dec.decode(&data);
    }

    #[test]
    fn corrupted_and_truncated_real_streams_never_panic(seed in any::<u64>(), cut in any::<usize>()) {
        // Flip bytes inside a valid stream: the hardest input for the C++ decoder.
        let s = small_stream();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut data = s.bytes.clone();
        for _ in 0..rng.random_range(1..20) {
            let i = rng.random_range(0..data.len());
            data[i] = rng.random();
        }
        data.truncate(cut % (data.len() + 1));
        let t = Instant::now();
        let mut a = FrameAssembler::stream();
        let mut dec = Decoder::new().unwrap();
        a.push_bytes(&data, t);
        a.finish(t);
        for u in a.drain().collect::<Vec<_>>() { let _ = dec.decode_unit(&u); }
        prop_assert!(dec.stats().units_in > 0 || data.len() < 8);
    }
}

#[test]
fn single_byte_feeds_give_the_same_units() {
    let s = small_stream();
    let mut sp = NalSplitter::new();
    let mut got = Vec::new();
    for b in &s.bytes {
        sp.push(std::slice::from_ref(b));
        while let Some(n) = sp.pop() {
            got.push(n.payload().to_vec());
        }
    }
    sp.finish();
    while let Some(n) = sp.pop() {
        got.push(n.payload().to_vec());
    }
    assert_eq!(got, s.nals);
    // The assembler fed one byte per datagram closes on every byte (each is "short"), which
    // breaks units apart; it must still never panic and must decode nothing wrong.
    let t = Instant::now();
    let mut a = FrameAssembler::tello();
    let mut dec = Decoder::new().unwrap();
    for b in &s.bytes {
        a.push_datagram(std::slice::from_ref(b), t);
        for u in a.drain().collect::<Vec<_>>() {
            let _ = dec.decode_unit(&u);
        }
    }
    assert_eq!(dec.stats().decoded, 0);
}

// ---------------------------------------------------------------------------------------------
// Files: testdata clips from x264, .h264 files, images.

fn testdata(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("testdata")
        .join(name)
}

#[test]
fn an_h264_file_source_decodes_every_frame_with_its_index() {
    let seq = tello_sequence();
    let dir = std::env::temp_dir().join(format!("hopdrone-video-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("seq.h264");
    // Start mid-stream with junk, like a capture that began late.
    let mut bytes = vec![0x12, 0x34, 0, 0];
    for u in &seq.units[..20] {
        bytes.extend_from_slice(u);
    }
    std::fs::write(&path, &bytes).unwrap();
    let mut src = H264FileSource::open(&path).unwrap();
    let mut n = 0;
    while let Some(f) = src.next_frame().unwrap() {
        assert_eq!(f.index, n);
        assert_markers_read(
            &f.image,
            &seq.frames[n as usize].1,
            &format!("file frame {n}"),
        );
        n += 1;
    }
    assert_eq!(n, 20);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn image_sources_read_files_and_folders_and_name_bad_files() {
    let dir = std::env::temp_dir().join(format!("hopdrone-images-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (a, _) = scene(192, 144, 0);
    let (b, _) = scene(192, 144, 5);
    a.save(dir.join("0001.png")).unwrap();
    b.save(dir.join("0002.png")).unwrap();
    std::fs::write(dir.join("0003.png"), b"not a png").unwrap();
    std::fs::write(dir.join("notes.txt"), b"ignored").unwrap();
    let mut src = ImageSource::open(&dir).unwrap();
    assert_eq!(src.files().len(), 3);
    assert_eq!(src.next_frame().unwrap().unwrap().image, a);
    let f = src.next_frame().unwrap().unwrap();
    assert_eq!((f.index, &f.image), (1, &b));
    let e = src.next_frame().unwrap_err();
    assert!(e.to_string().contains("0003.png"), "{e}");
    assert!(src.next_frame().unwrap().is_none());
    let single = ImageSource::open(&dir.join("0001.png")).unwrap();
    assert_eq!(single.files().len(), 1);
    std::fs::remove_file(dir.join("0001.png")).unwrap();
    std::fs::remove_file(dir.join("0002.png")).unwrap();
    std::fs::remove_file(dir.join("0003.png")).unwrap();
    assert!(matches!(
        ImageSource::open(&dir),
        Err(VideoError::NoImages(_))
    ));
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(matches!(
        H264FileSource::open(&dir.join("missing.h264")),
        Err(VideoError::Io { .. })
    ));
}

// ---------------------------------------------------------------------------------------------
// The x264 clips in testdata/ (see testdata/README.md for how they were made).

/// Frames of the testdata clips: `CLIP_FRAMES` rendered 960×720 scenes with two markers that
/// move and turn over a cluttered wall.
const CLIP_FRAMES: u32 = 24;

fn clip_scene(t: u32) -> hopdrone::render::scene::Scene {
    use hopdrone::render::background::Background;
    use hopdrone::render::scene::{MarkerPlacement, Scene};
    let f = t as f32 / CLIP_FRAMES as f32;
    Scene::new()
        .background(Background::Clutter { shapes: 25 })
        .marker(MarkerPlacement::facing(
            grid(11),
            230.0,
            glam::Vec2::new(240.0 + 160.0 * f, 340.0 + 60.0 * f),
            40.0 * f,
        ))
        .marker(MarkerPlacement::facing(
            grid(12),
            150.0,
            glam::Vec2::new(790.0, 200.0 + 40.0 * f),
            -15.0 + 10.0 * f,
        ))
        .blur(0.6)
        .seed(7)
}

/// Writes the clip frames as PNGs (to `$HOPDRONE_CLIP_FRAMES`, default `target/clip-frames`)
/// and their ground truth to `testdata/clips-truth.json`. Run by hand when remaking the clips:
/// `cargo test --release --test video -- --ignored write_clip_frames`.
#[test]
#[ignore = "generates testdata; run by hand"]
fn write_clip_frames() {
    let dir = std::env::var_os("HOPDRONE_CLIP_FRAMES")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("target/clip-frames"));
    std::fs::create_dir_all(&dir).unwrap();
    let mut truth = Vec::new();
    for t in 0..CLIP_FRAMES {
        let r = clip_scene(t).render();
        r.image.save(dir.join(format!("{t:03}.png"))).unwrap();
        let markers: Vec<serde_json::Value> = r
            .markers
            .iter()
            .map(|m| {
                assert!(m.visible);
                serde_json::json!({
                    "bits": m.grid.to_bit_string(),
                    "corners": m.corners.iter().map(|c| [c.x, c.y]).collect::<Vec<_>>(),
                })
            })
            .collect();
        truth.push(serde_json::json!({ "frame": t, "markers": markers }));
    }
    // One frame per line: small, and diffs stay readable.
    let lines: Vec<String> = truth.iter().map(|f| f.to_string()).collect();
    let json = format!(
        "{{\"size\": [960, 720], \"frames\": [\n{}\n]}}\n",
        lines.join(",\n")
    );
    std::fs::write(testdata("clips-truth.json"), json).unwrap();
}

struct TruthMarker {
    grid: BitGrid,
    corners: [glam::Vec2; 4],
}

fn clip_truth() -> Vec<Vec<TruthMarker>> {
    let text = std::fs::read_to_string(testdata("clips-truth.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["frames"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| {
            f["markers"]
                .as_array()
                .unwrap()
                .iter()
                .map(|m| {
                    let grid =
                        BitGrid::parse(GridSize::DEFAULT, m["bits"].as_str().unwrap()).unwrap();
                    let c: Vec<glam::Vec2> = m["corners"]
                        .as_array()
                        .unwrap()
                        .iter()
                        .map(|p| {
                            glam::Vec2::new(
                                p[0].as_f64().unwrap() as f32,
                                p[1].as_f64().unwrap() as f32,
                            )
                        })
                        .collect();
                    TruthMarker {
                        grid,
                        corners: [c[0], c[1], c[2], c[3]],
                    }
                })
                .collect()
        })
        .collect()
}

fn check_clip(name: &str, options: DecoderOptions) {
    let truth = clip_truth();
    assert_eq!(truth.len(), CLIP_FRAMES as usize);
    let detector = Detector::new(DetectorConfig::default());
    let mut src = H264FileSource::with_options(&testdata(name), options).unwrap();
    let mut n = 0usize;
    while let Some(f) = src.next_frame().unwrap_or_else(|e| panic!("{name}: {e}")) {
        assert_eq!(f.index as usize, n, "{name}: no frame lost");
        assert_eq!(f.image.dimensions(), (960, 720));
        let found = detector.detect(&f.image);
        for (i, m) in truth[n].iter().enumerate() {
            let hit = found.iter().any(|d| {
                (0..4).any(|k| {
                    // Detected bits are `printed.rotated(k)` with corners starting at printed corner k.
                    d.bits == m.grid.rotated(k)
                        && (0..4)
                            .all(|j| d.corners[j].distance(m.corners[(j + k as usize) % 4]) < 2.5)
                })
            });
            assert!(
                hit,
                "{name} frame {n}: marker {i} not detected where rendered ({} found)",
                found.len()
            );
        }
        n += 1;
    }
    assert_eq!(n, CLIP_FRAMES as usize, "{name}: every frame decoded");
    let s = src.stats();
    assert_eq!(
        (s.decoder.failed, s.decoder.dropped),
        (0, 0),
        "{name}: {s:?}"
    );
}

#[test]
fn x264_baseline_clip_decodes_every_frame_and_its_markers_are_detected() {
    check_clip("markers-baseline.h264", DecoderOptions::default());
}

#[test]
fn x264_main_clip_decodes_every_frame_and_its_markers_are_detected() {
    check_clip("markers-main.h264", DecoderOptions::default());
}

#[test]
fn x264_high_profile_clip_gives_a_clear_unsupported_profile_error() {
    let mut src = H264FileSource::open(&testdata("markers-high.h264")).unwrap();
    match src.next_frame() {
        Err(
            e @ VideoError::UnsupportedProfile {
                profile_idc: 100, ..
            },
        ) => {
            let msg = e.to_string();
            assert!(msg.contains("High") && msg.contains("Baseline"), "{msg}");
        }
        other => panic!("expected an unsupported-profile error, got {other:?}"),
    }
    assert!(
        src.next_frame().unwrap().is_none(),
        "the source stops after the error"
    );
}

#[test]
fn x264_high_profile_clip_decodes_when_high_is_allowed() {
    // openh264 0.9 handles 8-bit 4:2:0 High (8x8 transform) without B-frames: opt-in.
    check_clip(
        "markers-high.h264",
        DecoderOptions {
            allow_high_profile: true,
            ..Default::default()
        },
    );
}

/// Display positions of the I- and P-frames of `markers-bframes.h264` (x264's choice,
/// `IBBBPBBBPBBP` twice; testdata/README.md): the pictures no B-frame decoding can touch.
const BFRAMES_I_AND_P: [usize; 8] = [0, 4, 8, 11, 12, 16, 20, 23];

#[test]
fn x264_main_clip_with_b_frames_comes_out_in_display_order() {
    // x264 Main with up to three B-frames between P-frames (b-pyramid): openh264 holds pictures
    // until those shown before them are decoded. Every frame must come out, where it is shown:
    // check_clip matches each frame's markers with the truth of its index.
    check_clip("markers-bframes.h264", DecoderOptions::default());
    // I- and P-frames are FFmpeg's to the byte; openh264's B pictures differ from FFmpeg's in
    // a few pixels of some pictures (up to 62 of 691,200 here; docs/video.md), not counted.
    let want = ffmpeg_luma_crc32("markers-bframes.h264");
    let mut src = H264FileSource::open(&testdata("markers-bframes.h264")).unwrap();
    let mut got = Vec::new();
    while let Some(f) = src.next_frame().unwrap() {
        got.push(crc32fast::hash(f.image.as_raw()));
    }
    assert_eq!(got.len(), want.len());
    for &k in &BFRAMES_I_AND_P {
        assert_eq!(got[k], want[k], "frame {k} (I or P) is FFmpeg's");
    }
    let b_exact = (0..got.len())
        .filter(|k| !BFRAMES_I_AND_P.contains(k) && got[*k] == want[*k])
        .count();
    eprintln!(
        "B pictures equal to FFmpeg's: {b_exact} of {}",
        got.len() - BFRAMES_I_AND_P.len()
    );
}

#[test]
fn live_decoding_of_b_frames_loses_at_most_one_group_and_then_reorders() {
    // The UDP path's decoder hands pictures out at once (no frame of delay, the Tello sends no
    // B-frames). At the first B slice it drops pictures until the next IDR, counted as dropped,
    // and from there lets openh264 reorder: no failure, and display order to the end.
    let clip = std::fs::read(testdata("markers-bframes.h264")).unwrap();
    let want = ffmpeg_luma_crc32("markers-bframes.h264");
    let mut asm = FrameAssembler::stream();
    asm.push_bytes(&clip, Instant::now());
    asm.finish(Instant::now());
    let mut dec = Decoder::new().unwrap();
    let mut got = Vec::new();
    while let Some(unit) = asm.pop() {
        if let Some(img) = dec.decode_unit(&unit).unwrap() {
            got.push(crc32fast::hash(img.as_raw()));
        }
    }
    let held = dec.stats().held;
    assert!(held > 0, "pictures held for display order at the end");
    got.extend(dec.flush().iter().map(|img| crc32fast::hash(img.as_raw())));
    let s = dec.stats().clone();
    assert_eq!((s.failed, s.held), (0, 0), "{s:?}");
    assert_eq!(got.len() as u64 + s.dropped, want.len() as u64, "{s:?}");
    eprintln!("live: {} pictures out, {} dropped", got.len(), s.dropped);
    assert!(
        s.dropped > 0 && s.dropped <= 12,
        "at most the first group: {s:?}"
    );
    assert!(s.last_error.unwrap_or_default().contains("B-frames"));
    // The pictures from the second IDR (shown 12th) on are the last ones, in display order.
    let tail = &got[got.len() - 12..];
    for &k in BFRAMES_I_AND_P.iter().filter(|&&k| k >= 12) {
        assert_eq!(tail[k - 12], want[k], "frame {k} in its place");
    }
}

/// FFmpeg's luma for every frame of a clip: the CRC-32 column of a `framehash` file such as
/// `testdata/<clip>.luma-crc32` (made with `ffmpeg -threads 1 -i CLIP -vf extractplanes=y
/// -f framehash -hash crc32`, see testdata/README.md), with each plane's size.
fn ffmpeg_luma_crc32_file(path: &Path) -> Vec<(usize, u32)> {
    std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| {
            let f: Vec<&str> = l.split(',').map(str::trim).collect();
            (
                f[4].parse().unwrap(),
                u32::from_str_radix(f[5], 16).unwrap(),
            )
        })
        .collect()
}

/// FFmpeg's luma for every frame of a 960×720 testdata clip.
fn ffmpeg_luma_crc32(clip: &str) -> Vec<u32> {
    let name = clip.replace(".h264", ".luma-crc32");
    ffmpeg_luma_crc32_file(&testdata(&name))
        .into_iter()
        .map(|(size, crc)| {
            assert_eq!(size, 960 * 720, "{name}: a 960x720 luma plane per line");
            crc
        })
        .collect()
}

/// Decodes a clip as the product does and compares each frame's luma with FFmpeg's, byte for
/// byte (by CRC-32); returns the frames compared. A failure lists every frame that differs and,
/// for each, which of FFmpeg's frames (if any) it equals (a picture out of order).
fn assert_luma_matches_ffmpeg_file(clip: &Path, crcs: &Path, options: DecoderOptions) -> usize {
    let want = ffmpeg_luma_crc32_file(crcs);
    let name = clip.display();
    let mut src = H264FileSource::with_options(clip, options).unwrap();
    let mut got = Vec::new();
    while let Some(f) = src.next_frame().unwrap() {
        let (w, h) = f.image.dimensions();
        got.push(((w * h) as usize, crc32fast::hash(f.image.as_raw())));
    }
    // Shown with --nocapture (scripts/compare-decode-luma.sh), to compare two builds' output.
    for (n, (_, crc)) in got.iter().enumerate() {
        eprintln!("luma-crc32 {n} {crc:08x}");
    }
    let differ: Vec<String> = got
        .iter()
        .zip(&want)
        .enumerate()
        .filter(|(_, (g, w))| g != w)
        .map(|(n, (g, w))| {
            let same_as = want.iter().position(|x| x == g);
            format!(
                "frame {n}: {:08x} vs {:08x} (FFmpeg's frame {same_as:?})",
                g.1, w.1
            )
        })
        .collect();
    assert!(
        differ.is_empty(),
        "{name}: {} of {} frames' luma differs from FFmpeg's: {}",
        differ.len(),
        got.len().min(want.len()),
        differ.join("; ")
    );
    assert_eq!(got.len(), want.len(), "{name}: every frame FFmpeg decoded");
    got.len()
}

/// The same for a testdata clip and its `.luma-crc32`.
fn assert_luma_matches_ffmpeg(clip: &str, options: DecoderOptions) -> usize {
    let crcs = testdata(&clip.replace(".h264", ".luma-crc32"));
    assert_luma_matches_ffmpeg_file(&testdata(clip), &crcs, options)
}

/// Any clip against FFmpeg, by hand (used by scripts/compare-decode-luma.sh, e.g. for the
/// 150-frame pan clips of docs/video.md, too big to commit): `HOPDRONE_LUMA_CLIP=clip.h264
/// HOPDRONE_LUMA_CRC=clip.luma-crc32 [HOPDRONE_LUMA_HIGH=1] cargo test --release --test video
/// -- --ignored decoded_luma_is_ffmpegs_on_a_clip_given_by_hand`.
#[test]
#[ignore = "needs a clip and FFmpeg's CRCs: scripts/compare-decode-luma.sh"]
fn decoded_luma_is_ffmpegs_on_a_clip_given_by_hand() {
    let var = |n: &str| {
        std::env::var_os(n)
            .map(PathBuf::from)
            .unwrap_or_else(|| panic!("set {n} (see scripts/compare-decode-luma.sh)"))
    };
    let (clip, crcs) = (var("HOPDRONE_LUMA_CLIP"), var("HOPDRONE_LUMA_CRC"));
    let options = DecoderOptions {
        allow_high_profile: std::env::var_os("HOPDRONE_LUMA_HIGH").is_some(),
        ..Default::default()
    };
    let n = assert_luma_matches_ffmpeg_file(&clip, &crcs, options);
    assert!(n > 0, "{}: no frames", clip.display());
    eprintln!("{}: all {n} frames' luma is FFmpeg's", clip.display());
}

#[test]
fn decoded_luma_is_ffmpegs_exactly_on_every_x264_clip() {
    let high = DecoderOptions {
        allow_high_profile: true,
        ..Default::default()
    };
    let frames = assert_luma_matches_ffmpeg("markers-baseline.h264", DecoderOptions::default())
        + assert_luma_matches_ffmpeg("markers-main.h264", DecoderOptions::default())
        + assert_luma_matches_ffmpeg("markers-high.h264", high);
    assert_eq!(frames, 3 * CLIP_FRAMES as usize);
    // Weighted prediction with weights that are not the identity (x264 weightp=2 on a fade to
    // and from black, x264 reports 78 % of P-frames weighted; testdata/README.md): the patched
    // weighting of vendor/openh264-sys2.patch, pixel for pixel.
    let fade = assert_luma_matches_ffmpeg("fade-main.h264", DecoderOptions::default());
    assert_eq!(fade, 60);
}

#[test]
fn a_stray_byte_after_the_sps_is_tolerated_as_openh264_tolerates_it() {
    // Some cameras send one byte too many after the SPS's trailing bits; h264-reader's strict
    // parser would drop such an SPS (and so the whole stream), openh264 decodes it exactly.
    let clip = std::fs::read(testdata("markers-main.h264")).unwrap();
    let mut patched = Vec::new();
    let mut i = 0;
    let mut spss = 0;
    while i < clip.len() {
        patched.push(clip[i]);
        if clip[i..].starts_with(&[0, 0, 1, 0x67]) {
            // Copy the SPS up to the next start code or zero padding (`00 00 03` is
            // emulation prevention inside it), then add the stray byte.
            let end = (i + 4..clip.len() - 3)
                .find(|&j| clip[j] == 0 && clip[j + 1] == 0 && clip[j + 2] < 2)
                .unwrap();
            patched.extend_from_slice(&clip[i + 1..end]);
            patched.push(0x80);
            i = end;
            spss += 1;
            continue;
        }
        i += 1;
    }
    assert_eq!(spss, 2, "an SPS before each of the two IDRs");
    let dir = std::env::temp_dir().join(format!("hopdrone-stray-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("stray.h264");
    std::fs::write(&path, &patched).unwrap();
    let want = ffmpeg_luma_crc32("markers-main.h264");
    let mut src = H264FileSource::open(&path).unwrap();
    let mut n = 0;
    while let Some(f) = src.next_frame().unwrap() {
        assert_eq!(crc32fast::hash(f.image.as_raw()), want[n], "frame {n}");
        n += 1;
    }
    assert_eq!(n, 24, "{:?}", src.stats());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Soak test of the decoder on corrupted streams (many more cases than the property test; run
/// by hand: `cargo test --release --test video -- --ignored corrupted_stream_soak`).
#[test]
#[ignore = "long soak; run by hand"]
fn corrupted_stream_soak() {
    let clips: Vec<Vec<u8>> = ["markers-baseline.h264", "markers-main.h264"]
        .iter()
        .map(|n| std::fs::read(testdata(n)).unwrap())
        .chain(std::iter::once(small_stream().bytes.clone()))
        .collect();
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    let t = Instant::now();
    let mut decoded = 0;
    for round in 0..3000 {
        let mut data = clips[round % clips.len()].clone();
        let flips = rng.random_range(1..50);
        for _ in 0..flips {
            let i = rng.random_range(0..data.len());
            if rng.random_bool(0.5) {
                data[i] = rng.random();
            } else {
                data[i] ^= 1 << rng.random_range(0..8);
            }
        }
        let mut a = FrameAssembler::stream();
        let mut dec = Decoder::new().unwrap();
        a.push_bytes(&data, t);
        a.finish(t);
        for u in a.drain().collect::<Vec<_>>() {
            let _ = dec.decode_unit(&u);
        }
        decoded += dec.stats().decoded;
    }
    eprintln!("soak: 3000 corrupted streams, {decoded} frames decoded, no crash");
}

#[test]
fn udp_source_reports_an_unsupported_profile_instead_of_silence() {
    let data = std::fs::read(testdata("markers-high.h264")).unwrap();
    let mut source = loopback_source();
    let tx = UdpSocket::bind("127.0.0.1:0").unwrap();
    let mut asm = FrameAssembler::stream();
    asm.push_bytes(&data, Instant::now());
    asm.finish(Instant::now());
    for unit in asm.drain().take(3).collect::<Vec<_>>() {
        for d in packetize(&unit.to_annex_b(), 1460) {
            tx.send_to(&d, source.local_addr()).unwrap();
        }
    }
    match source.next_frame() {
        Err(VideoError::UnsupportedProfile {
            profile_idc: 100, ..
        }) => {}
        other => panic!("expected the High-profile error, got {other:?}"),
    }
}

// ---------------------------------------------------------------------------------------------
// openh264's assembly kernels, and `hopdrone bench decode`.

#[test]
fn the_build_script_and_the_linked_openh264_agree_on_its_assembly() {
    let b = hopdrone::video::openh264_build();
    assert!(["nasm", "neon", "none"].contains(&b.asm), "{b:?}");
    assert!(!b.why.is_empty());
    assert!(
        b.consistent(),
        "{}",
        b.describe() // says what to run
    );
    // CI installs nasm first (.ci/run), so there the decoder must run its SIMD kernels.
    if std::env::var_os("CI").is_some()
        && cfg!(any(target_arch = "x86_64", target_arch = "aarch64"))
    {
        assert!(b.simd(), "CI must decode with SIMD: {}", b.describe());
    }
}

#[test]
fn bench_decode_times_every_picture_of_a_clip() {
    let out = run_ok(
        hopdrone()
            .args(["bench", "decode", "--passes", "2", "--json"])
            .arg(testdata("markers-main.h264")),
    );
    let r: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(r["pictures"], 24, "{r}");
    assert_eq!(
        (r["width"].as_u64(), r["height"].as_u64()),
        (Some(960), Some(720))
    );
    let median = r["median_ms"].as_f64().unwrap();
    assert!(
        median > 0.0 && r["p95_ms"].as_f64().unwrap() >= median,
        "{r}"
    );
    assert!(
        (r["fps"].as_f64().unwrap() - 1000.0 / median).abs()
            < 1e-6 * r["fps"].as_f64().unwrap() + 1e-9
    );
    let b = hopdrone::video::openh264_build();
    assert_eq!(r["asm"], b.asm);
    assert_eq!(r["simd"], b.simd());
    // A file that is not H.264 is a clear error, not a report of nothing.
    let dir = std::env::temp_dir().join(format!("hopdrone-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let junk = dir.join("junk.h264");
    std::fs::write(&junk, b"not a video at all").unwrap();
    let out = hopdrone()
        .args(["bench", "decode"])
        .arg(&junk)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("junk.h264") && err.contains("no decodable picture"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

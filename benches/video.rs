//! Video decode benchmark: a 960×720 stream at a Tello-like 4 Mbit/s, decoded with openh264.
//! Prints the median milliseconds per frame and the cost of datagram assembly and NAL
//! splitting as a share of decode time (target: under 2 %), then the simulator's encoder cost
//! at openh264's default and lowest complexity.
//!
//! `cargo bench --bench video` (add `-- --quick` for a short run). Whether openh264 was built
//! with nasm (its SIMD code) changes decode time (docs/video.md); the report says which, from the
//! binary itself (`video::openh264_build`). For a real camera clip and FFmpeg beside it:
//! `scripts/bench-decode.sh`.

use std::time::Instant;

use hopdrone::render::background::Background;
use hopdrone::render::scene::{MarkerPlacement, Scene};
use hopdrone::video::assemble::FrameAssembler;
use hopdrone::video::decode::Decoder;
use hopdrone::video::encode::{packetize, Encoder, EncoderSettings};
use hopdrone::{BitGrid, GridSize};

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) / 2.0
    }
}

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    let (n_frames, passes) = if quick { (30, 2) } else { (90, 5) };
    let (w, h) = (960u32, 720u32);

    // A textured, noisy scene (sensor noise changes every frame) so the rate control really
    // spends the 4 Mbit/s, as the Tello's camera does.
    let grid = |seed: u64| {
        let bits = (0..100).map(|i| (i * 7 + seed * 13) % 5 < 2).collect();
        BitGrid::new(GridSize::DEFAULT, bits).unwrap()
    };
    let mut enc = Encoder::new(w, h, EncoderSettings::default()).expect("encoder");
    let mut units = Vec::new();
    let mut images = Vec::new();
    let t0 = Instant::now();
    for t in 0..n_frames {
        let f = t as f32 / n_frames as f32;
        let img = Scene::new()
            .background(Background::clutter())
            .marker(MarkerPlacement::facing(
                grid(1),
                220.0,
                glam::Vec2::new(300.0 + 300.0 * f, 360.0),
                30.0 * f,
            ))
            .marker(MarkerPlacement::facing(
                grid(2),
                140.0,
                glam::Vec2::new(800.0, 200.0),
                0.0,
            ))
            .noise(3.0)
            .seed(t as u64)
            .render()
            .image;
        units.push(enc.encode(&img).expect("encode").data);
        images.push(img);
    }
    let bytes: usize = units.iter().map(Vec::len).sum();
    let mbps = bytes as f64 * 8.0 * 30.0 / n_frames as f64 / 1e6;
    eprintln!(
        "prepared {n_frames} frames in {:.1} s",
        t0.elapsed().as_secs_f64()
    );
    let datagrams: Vec<Vec<Vec<u8>>> = units.iter().map(|u| packetize(u, 1460)).collect();

    // Decode: per-frame times over several passes, each from a fresh decoder.
    let mut per_frame = Vec::new();
    for _ in 0..passes {
        let mut dec = Decoder::new().expect("decoder");
        for u in &units {
            let t = Instant::now();
            let img = dec.decode(u).expect("decode");
            per_frame.push(t.elapsed().as_secs_f64() * 1e3);
            assert!(img.is_some(), "every frame decodes: {:?}", dec.stats());
        }
    }
    let decode_ms = median(&mut per_frame);

    // Assembly and splitting of the same stream, as datagrams.
    let mut asm_ms = Vec::new();
    let mut units_out = 0;
    for _ in 0..passes * 4 {
        let mut a = FrameAssembler::tello();
        let now = Instant::now();
        let t = Instant::now();
        for frame in &datagrams {
            for d in frame {
                a.push_datagram(d, now);
                while let Some(u) = a.pop() {
                    units_out += u.nals.len();
                }
            }
        }
        asm_ms.push(t.elapsed().as_secs_f64() * 1e3 / n_frames as f64);
    }
    std::hint::black_box(units_out);
    let assemble_ms = median(&mut asm_ms);
    let ratio = assemble_ms / decode_ms * 100.0;

    println!("video decode benchmark: {w}x{h}, {n_frames} frames, {mbps:.2} Mbit/s at 30 fps, IDR every 30");
    println!("  decode (openh264 -> GrayImage luma): median {decode_ms:.2} ms/frame over {passes} passes");
    println!(
        "  assemble + split (1460-byte datagrams -> access units): median {:.1} us/frame",
        assemble_ms * 1e3
    );
    println!(
        "  assemble + split / decode = {ratio:.2} % (target < 2 %): {}",
        if ratio < 2.0 { "ok" } else { "OVER" }
    );
    println!("  {}", hopdrone::video::openh264_build().describe());

    // Encode, as the simulator's cameras do it: openh264's default complexity against the
    // lowest, which the simulator uses (the same bit rate, profile and IDR period), in
    // alternating passes over the same frames.
    let mut ms = [Vec::new(), Vec::new()];
    let mut bytes = [0usize; 2];
    for pass in 0..passes * 2 {
        let low = pass % 2 == 1;
        let settings = EncoderSettings {
            low_complexity: low,
            ..EncoderSettings::default()
        };
        let mut enc = Encoder::new(w, h, settings).expect("encoder");
        for img in &images {
            let t = Instant::now();
            let n = enc.encode(img).expect("encode").data.len();
            ms[low as usize].push(t.elapsed().as_secs_f64() * 1e3);
            bytes[low as usize] += n;
        }
    }
    let [medium, low] = ms.map(|mut v| median(&mut v));
    println!(
        "  encode: median {medium:.2} ms/frame at openh264's default complexity, {low:.2} at the lowest (the simulator's): {:.0} % less CPU, {:+.1} % bytes",
        (1.0 - low / medium) * 100.0,
        (bytes[1] as f64 / bytes[0] as f64 - 1.0) * 100.0
    );
}

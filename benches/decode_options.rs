//! openh264's decoder options, measured for what the pilot needs (luma only, no colour
//! conversion, one picture out per access unit): each variant decodes the same clip, its luma
//! must equal the default's byte for byte, and its time is compared with the default's.
//!
//! `cargo bench --bench decode_options [-- CLIP.h264]` (default: the clip of
//! `scripts/make-decode-clip.sh`, else testdata/markers-main.h264). Passes alternate between
//! the variants so that a change in the machine's load hits them alike. For instruction
//! counts, run one variant under callgrind: `DECODE_VARIANT=N valgrind --tool=callgrind
//! target/release/deps/decode_options-* CLIP`.

use std::path::{Path, PathBuf};
use std::time::Instant;

use hopdrone::video::{openh264_build, AccessUnit, Decoder, FrameAssembler};
use openh264::decoder::{DecoderConfig, Flush};
use openh264::formats::YUVSource;
use openh264::OpenH264API;

struct Variant {
    name: &'static str,
    why: &'static str,
    config: fn() -> DecoderConfig,
}

const VARIANTS: [Variant; 2] = [
    Variant {
        name: "default (what video::Decoder uses)",
        why: "DecodeFrameNoDelay, then a flush attempt when no picture came out",
        config: DecoderConfig::new,
    },
    Variant {
        name: "no flush after decode",
        why: "skips the frames-in-buffer query on units without a picture (parameter sets)",
        config: || DecoderConfig::new().flush_after_decode(Flush::NoFlush),
    },
];

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Decodes every unit; returns per-picture milliseconds of the decode call and the luma planes.
fn run(variant: &Variant, units: &[Vec<u8>]) -> (Vec<f64>, Vec<Vec<u8>>) {
    let mut d =
        openh264::decoder::Decoder::with_api_config(OpenH264API::from_source(), (variant.config)())
            .expect("decoder");
    let mut ms = Vec::new();
    let mut lumas = Vec::new();
    for u in units {
        let t = Instant::now();
        let out = d.decode(u).expect("the clip decodes");
        let took = t.elapsed().as_secs_f64() * 1e3;
        if let Some(yuv) = out {
            ms.push(took);
            let (w, h) = yuv.dimensions();
            let s = yuv.strides().0;
            let mut y = Vec::with_capacity(w * h);
            for r in 0..h {
                y.extend_from_slice(&yuv.y()[r * s..r * s + w]);
            }
            lumas.push(y);
        }
    }
    (ms, lumas)
}

fn main() {
    let arg = std::env::args().skip(1).find(|a| !a.starts_with("--"));
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let clip = arg.map(PathBuf::from).unwrap_or_else(|| {
        let made = root.join("target/decode-clip/pan-960x720.h264");
        if made.exists() {
            made
        } else {
            root.join("testdata/markers-main.h264")
        }
    });
    let bytes = std::fs::read(&clip).unwrap_or_else(|e| panic!("{}: {e}", clip.display()));
    let mut a = FrameAssembler::stream();
    let now = Instant::now();
    a.push_bytes(&bytes, now);
    a.finish(now);
    let access_units: Vec<AccessUnit> = a.drain().collect();
    let units: Vec<Vec<u8>> = access_units.iter().map(AccessUnit::to_annex_b).collect();

    if let Ok(v) = std::env::var("DECODE_VARIANT") {
        let v = &VARIANTS[v.parse::<usize>().expect("DECODE_VARIANT is a number")];
        let (ms, _) = run(v, &units);
        println!("{}: {} pictures", v.name, ms.len());
        return;
    }
    let quick = std::env::args().any(|a| a == "--quick");
    let passes = if quick { 2 } else { 7 };
    println!(
        "decoder options on {} ({} access units)",
        clip.display(),
        units.len()
    );
    println!("{}", openh264_build().describe());
    let (_, reference) = run(&VARIANTS[0], &units);
    let mut times: Vec<Vec<f64>> = vec![Vec::new(); VARIANTS.len()];
    let mut rejected = [false; VARIANTS.len()];
    for _ in 0..passes {
        for (i, v) in VARIANTS.iter().enumerate() {
            if rejected[i] {
                continue;
            }
            let (ms, lumas) = run(v, &units);
            if lumas != reference {
                let same = lumas
                    .iter()
                    .zip(&reference)
                    .take_while(|(a, b)| a == b)
                    .count();
                println!(
                    "  {:<38} NOT exact: {} pictures out ({} by default), the same up to picture {same}; {}",
                    v.name,
                    lumas.len(),
                    reference.len(),
                    v.why
                );
                rejected[i] = true;
                continue;
            }
            times[i].extend(ms);
        }
    }
    let base = median(&mut times[0].clone());
    for (i, v) in VARIANTS.iter().enumerate() {
        if rejected[i] {
            continue;
        }
        let m = median(&mut times[i]);
        println!(
            "  {:<38} median {:6.3} ms/picture ({:+5.1} % vs default), luma identical; {}",
            v.name,
            m,
            (m / base - 1.0) * 100.0,
            v.why
        );
    }
    // What video::Decoder adds around openh264's call: choosing units, the luma copy.
    let mut whole = Vec::new();
    let mut call = Vec::new();
    for _ in 0..passes {
        let mut d = Decoder::new().expect("decoder");
        for u in &access_units {
            let t = Instant::now();
            if d.decode_unit(u).expect("decodes").is_some() {
                whole.push(t.elapsed().as_secs_f64() * 1e3);
                call.push(d.stats().last_decode.as_secs_f64() * 1e3);
            }
        }
    }
    let (w, c) = (median(&mut whole), median(&mut call));
    println!(
        "  video::Decoder per picture: median {w:.3} ms, of which openh264's call {c:.3} ms ({:.1} % around it: unit filter and luma copy)",
        (w - c) / w * 100.0
    );
}

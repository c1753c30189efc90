//! The measurement behind `video::nal` on h264-reader (docs/video.md): the old hand-written
//! splitter (commit 2ccf7ba), the current `NalSplitter`, and bare h264-reader `AnnexBReader`
//! on the same clips. Built and run by scripts/compare-nal-splitter.sh, which puts the two
//! `nal.rs` files beside this one.
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

#[path = "old_nal.rs"]
mod old_nal;
#[path = "new_nal.rs"]
mod new_nal;

use h264_reader::annexb::AnnexBReader;
use h264_reader::push::NalFragmentHandler;

static ERRORS: AtomicUsize = AtomicUsize::new(0);
struct Count;
impl log::Log for Count {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }
    fn log(&self, r: &log::Record) {
        if r.level() == log::Level::Error {
            ERRORS.fetch_add(1, Ordering::Relaxed);
        }
    }
    fn flush(&self) {}
}

/// The least a splitter on AnnexBReader must do: collect each unit's bytes.
#[derive(Default)]
struct Collect {
    cur: Vec<u8>,
    out: Vec<Vec<u8>>,
}
impl NalFragmentHandler for Collect {
    fn nal_fragment(&mut self, bufs: &[&[u8]], end: bool) {
        for b in bufs {
            self.cur.extend_from_slice(b);
        }
        if end {
            let mut v = std::mem::take(&mut self.cur);
            while v.last() == Some(&0) {
                v.pop();
            }
            if !v.is_empty() {
                self.out.push(v);
            }
        }
    }
}

macro_rules! splitter {
    ($name:ident, $m:ident) => {
        #[inline(never)]
        fn $name(data: &[u8], piece: usize) -> Vec<Vec<u8>> {
            let mut s = $m::NalSplitter::new();
            let mut out = Vec::new();
            for c in data.chunks(piece) {
                s.push(c);
                while let Some(n) = s.pop() {
                    out.push(n.payload().to_vec());
                }
            }
            s.finish();
            while let Some(n) = s.pop() {
                out.push(n.payload().to_vec());
            }
            out
        }
    };
}
splitter!(old, old_nal);
splitter!(new, new_nal);

#[inline(never)]
fn bare(data: &[u8], piece: usize) -> Vec<Vec<u8>> {
    let mut r = AnnexBReader::for_fragment_handler(Collect::default());
    for c in data.chunks(piece) {
        r.push(c);
    }
    r.reset();
    r.into_fragment_handler().out
}

fn median_s(mut f: impl FnMut() -> usize) -> f64 {
    let mut v: Vec<f64> = (0..21)
        .map(|_| {
            let t = Instant::now();
            std::hint::black_box(f());
            t.elapsed().as_secs_f64()
        })
        .collect();
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    log::set_logger(&Count).unwrap();
    log::set_max_level(log::LevelFilter::Trace);
    let files: Vec<String> = std::env::args().skip(1).collect();
    if let Ok(piece) = std::env::var("ONCE") {
        // One pass of each, for callgrind.
        let data = std::fs::read(&files[0]).unwrap();
        let piece: usize = piece.parse().unwrap();
        let (a, b, c) = (old(&data, piece), new(&data, piece), bare(&data, piece));
        println!("{} units; all three equal: {}", a.len(), a == b && b == c);
        return;
    }
    for f in &files {
        let data = std::fs::read(f).unwrap();
        let (a, b, c) = (old(&data, 1460), new(&data, 1460), bare(&data, 1460));
        let pics = a.iter().filter(|n| matches!(n[0] & 0x1f, 1 | 5)).count().max(1) as f64;
        println!("{f}: {} units, {pics} slices; old == new == bare: {}", a.len(), a == b && b == c);
        for piece in [1460, 65536, data.len()] {
            let us = |s: f64| s * 1e6 / pics;
            println!(
                "  pieces of {piece:>8} bytes: old {:7.1} us/picture, new {:6.1}, bare AnnexBReader {:6.1} (median of 21, wall clock)",
                us(median_s(|| old(&data, piece).len())),
                us(median_s(|| new(&data, piece).len())),
                us(median_s(|| bare(&data, piece).len())),
            );
        }
    }
    // Tello-style datagrams with loss: each NAL unit of the first clip as its own "frame"
    // (datagrams of 1460 bytes, the last one shorter, finish() after it), 5 % of datagrams
    // dropped at random; both splitters must hand out the same units.
    if let Some(f) = files.first() {
        let data = std::fs::read(f).unwrap();
        let units = old(&data, 1 << 16);
        let mut datagrams: Vec<Vec<u8>> = Vec::new();
        for u in &units {
            let mut b = vec![0, 0, 0, 1];
            b.extend_from_slice(u);
            let mut chunks: Vec<Vec<u8>> = b.chunks(1460).map(<[u8]>::to_vec).collect();
            if b.len() % 1460 == 0 {
                let tail = chunks.last_mut().unwrap().split_off(1459);
                chunks.push(tail);
            }
            datagrams.extend(chunks);
        }
        let mut differ = 0;
        let mut x = 7u32;
        for seed in 0..200u32 {
            x = x.wrapping_add(seed.wrapping_mul(2654435761));
            let mut a = old_nal::NalSplitter::new();
            let mut b = new_nal::NalSplitter::new();
            let (mut ua, mut ub) = (Vec::new(), Vec::new());
            for d in &datagrams {
                x = x.wrapping_mul(1664525).wrapping_add(1013904223);
                if (x >> 8) % 100 < 5 {
                    continue;
                }
                a.push(d);
                b.push(d);
                if d.len() < 1460 {
                    a.finish();
                    b.finish();
                }
                while let Some(n) = a.pop() {
                    ua.push(n.payload().to_vec());
                }
                while let Some(n) = b.pop() {
                    ub.push(n.payload().to_vec());
                }
                if a.pending_head() != b.pending_head() {
                    differ += 1;
                }
            }
            if ua != ub {
                differ += 1;
                if differ < 4 {
                    let first = ua.iter().zip(&ub).position(|(p, q)| p != q);
                    println!("  seed {seed}: old {} units, new {}, first difference at {first:?}", ua.len(), ub.len());
                }
            }
        }
        println!("lossy datagram runs (200 seeds, 5 % loss): {differ} runs where old and new differ (units or pending head)");
    }
    let mut junk = Vec::new();
    let mut x = 12345u32;
    for _ in 0..14600 {
        x = x.wrapping_mul(1664525).wrapping_add(1013904223);
        junk.push((x >> 24) as u8 | 1);
    }
    ERRORS.store(0, Ordering::Relaxed);
    let units = bare(&junk, 1460).len();
    println!(
        "14600 bytes of junk (no start code; ten lost-sync datagrams): AnnexBReader {units} units and {} log::error! records",
        ERRORS.load(Ordering::Relaxed)
    );
}

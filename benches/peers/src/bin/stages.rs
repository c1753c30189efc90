//! What the two search stages cost on one set of prepared frames, stage by stage: the adaptive
//! threshold of the decimated search image, and imageproc's border following on its output,
//! split into a fixed part (an empty image of the same size) and a part per border point. The
//! figures behind "Where hopdrone's time goes" in docs/peers.md and the Speed section of
//! docs/detection.md.
//!
//! Border following is also timed with imageproc 0.27.0's `find_contours` as published (before
//! vendor/imageproc.patch; the oracle of `tests/imageproc_contours.rs`, included here by path),
//! calls alternating with the patched one on the same binary image, so the two see the same load.
//!
//! `benches/peers/target/release/stages [--manifest FILE] [--set NAME] [--reps N]`
//! (defaults: the manifest `scripts/bench-peers.sh` writes, `render-10x10`, 50 calls).
//! CPU time of the process, median over `reps` calls per frame, then the median over frames.

use std::path::PathBuf;

#[path = "../../../../tests/imageproc_published/mod.rs"]
mod imageproc_published;

use hopdrone::detect::contours::find_contours;
use hopdrone::detect::{decimate, threshold, DetectorConfig};
use hopdrone::GridSize;
use hopdrone_peers::{cpu_ms, median, time, Args, Manifest};
use image::GrayImage;

fn main() {
    let mut manifest = PathBuf::from("benches/peers/target/frames/frames.json");
    let mut set = String::from("render-10x10");
    let mut reps = 50usize;
    let mut args = Args::new("stages", "[--manifest FILE] [--set NAME] [--reps N]");
    while let Some(a) = args.next() {
        match a.as_str() {
            "--manifest" => manifest = args.value("--manifest").into(),
            "--set" => set = args.value("--set"),
            "--reps" => reps = args.parsed("--reps"),
            other => args.unknown(other),
        }
    }
    let m = Manifest::load(&manifest).unwrap_or_else(|e| {
        eprintln!("stages: {e}");
        std::process::exit(2)
    });
    let dir = manifest.parent().unwrap_or(std::path::Path::new("."));
    let (mut thr, mut con, mut empty) = (Vec::new(), Vec::new(), Vec::new());
    let (mut patched, mut published) = (Vec::new(), Vec::new());
    let (mut borders, mut points, mut long_points) = (0usize, 0usize, 0usize);
    let mut frames = 0usize;
    for f in m.frames.iter().filter(|f| f.set == set) {
        let path = dir.join(&f.file);
        let img = match image::open(&path) {
            Ok(i) => i.to_luma8(),
            Err(e) => {
                eprintln!("stages: {}: {e}", path.display());
                std::process::exit(2)
            }
        };
        let cfg = GridSize::new(f.rows, f.cols)
            .map(DetectorConfig::for_grid)
            .unwrap_or_default();
        let d = cfg.effective_decimate(img.width(), img.height());
        let search = decimate::decimate(&img, d);
        let win =
            threshold::window_size(search.width(), search.height(), cfg.threshold_window_frac);
        // Buffers reused between calls, as the detector reuses them between frames.
        let mut scratch = threshold::ThresholdScratch::default();
        let mut binary = GrayImage::new(0, 0);
        let (t, _, ()) = time(reps, || {
            threshold::adaptive_threshold_into(
                &search,
                win,
                cfg.threshold_offset,
                cfg.threshold_min_std,
                &mut scratch,
                &mut binary,
            )
        });
        thr.push(t);
        let (c, _, set_) = time(reps, || find_contours(&binary));
        con.push(c);
        let (a, b) = alternate(
            reps,
            || find_contours(&binary).len(),
            || imageproc_published::find_contours_with_threshold(&binary, 0).len(),
        );
        patched.push(a);
        published.push(b);
        let blank = GrayImage::new(binary.width(), binary.height());
        let (e, _, _) = time(reps, || find_contours(&blank));
        empty.push(e);
        borders += set_.len();
        for i in 0..set_.len() {
            let n = set_.points_of(i).len();
            points += n;
            if n >= 200 {
                long_points += n;
            }
        }
        frames += 1;
    }
    if frames == 0 {
        eprintln!("stages: no frame of set {set:?} in {}", manifest.display());
        std::process::exit(2);
    }
    let per_point_ns = (con.iter().sum::<f64>() - empty.iter().sum::<f64>()) * 1e6 / points as f64;
    println!("set {set}: {frames} frames, {reps} calls each, CPU ms (median over frames)");
    println!("threshold                      {:.3}", median(&mut thr));
    println!("border following               {:.3}", median(&mut con));
    println!("  on an empty image that size  {:.3}", median(&mut empty));
    println!("  per border point             {per_point_ns:.0} ns (mean over the set)");
    let (a, b) = (median(&mut patched), median(&mut published));
    println!(
        "border following, alternating: patched {a:.3}, imageproc 0.27.0 as published {b:.3} ({:.2}x less time)",
        b / a
    );
    println!(
        "borders per frame {:.0}, points per frame {:.0}, {:.0} % of them in borders of 200 points or more",
        borders as f64 / frames as f64,
        points as f64 / frames as f64,
        100.0 * long_points as f64 / points.max(1) as f64
    );
}

/// Median CPU ms of `f` and of `g` over `reps` calls each, one call of each in turn (after one
/// warm-up call each), so that both see the same load.
fn alternate<A, B>(reps: usize, mut f: impl FnMut() -> A, mut g: impl FnMut() -> B) -> (f64, f64) {
    std::hint::black_box((f(), g()));
    let (mut tf, mut tg) = (Vec::new(), Vec::new());
    for _ in 0..reps.max(1) {
        let c = cpu_ms();
        std::hint::black_box(f());
        tf.push(cpu_ms() - c);
        let c = cpu_ms();
        std::hint::black_box(g());
        tg.push(cpu_ms() - c);
    }
    (median(&mut tf), median(&mut tg))
}

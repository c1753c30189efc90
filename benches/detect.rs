//! Detector speed on rendered 960×720 frames, single-threaded: one marker in view, and none;
//! and the pose of one detection (`-- pose`).
//! Prints the median of each stage over many runs, the mean CPU time per call with and without
//! the small-marker search (on the three frames, and summed over two sets of 40 clutter frames
//! of other seeds, with and without a large marker), then lets criterion time the whole call.
//! Quick run: `cargo bench --bench detect -- --warm-up-time 1 --measurement-time 3`.

use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use glam::Vec2;
use hopdrone::detect::{Detector, DetectorConfig, SmallSearch, StageTimes};
use hopdrone::render::background::Background;
use hopdrone::render::scene::{MarkerPlacement, Scene};
use hopdrone::{BitGrid, GridSize};
use image::GrayImage;

fn grid() -> BitGrid {
    let size = GridSize::DEFAULT;
    BitGrid::new(
        size,
        (0..size.cells())
            .map(|i| (i * 7 + i / 3) % 3 == 0)
            .collect(),
    )
    .unwrap()
}

fn frames() -> Vec<(&'static str, GrayImage)> {
    let one = Scene::new()
        .marker(MarkerPlacement::facing(
            grid(),
            160.0,
            Vec2::new(480.0, 360.0),
            20.0,
        ))
        .background(Background::clutter())
        .noise(3.0)
        .seed(1)
        .render()
        .image;
    let none = Scene::new()
        .background(Background::clutter())
        .noise(3.0)
        .seed(2)
        .render()
        .image;
    // Four markers of 2 to 3.3 px per cell (24 to 40 px): at the limit of the decimated search,
    // where the small-marker search looks again.
    let mut small = Scene::new();
    for (i, side) in [24.0f32, 30.0, 34.0, 40.0].into_iter().enumerate() {
        let at = Vec2::new(200.0 + 180.0 * i as f32, 250.0 + 60.0 * (i % 2) as f32);
        small = small.marker(MarkerPlacement::facing(grid(), side, at, 10.0 * i as f32));
    }
    let small = small
        .background(Background::clutter())
        .noise(3.0)
        .seed(3)
        .render()
        .image;
    vec![
        ("one_marker", one),
        ("none", none),
        ("small_markers", small),
    ]
}

fn median(mut v: Vec<Duration>) -> f64 {
    v.sort();
    v[v.len() / 2].as_secs_f64() * 1e3
}

use hopdrone::experiment::thread_cpu_ns;

/// Median CPU time per call (ms) of two detectors on one frame, their calls interleaved so that
/// both see the same load (wall clock where the CPU clock is missing).
fn paired_cpu_ms(a: &Detector, b: &Detector, img: &GrayImage) -> (f64, f64) {
    paired_cpu_ms_n(a, b, img, 400)
}

/// [`paired_cpu_ms`] over `n` calls of each.
fn paired_cpu_ms_n(a: &Detector, b: &Detector, img: &GrayImage, n: usize) -> (f64, f64) {
    let one = |det: &Detector| -> f64 {
        let t0 = thread_cpu_ns();
        let (_, tm) = det.detect_timed(img);
        match (t0, thread_cpu_ns()) {
            (Some(x), Some(y)) => (y - x) as f64 / 1e6,
            _ => tm.total.as_secs_f64() * 1e3,
        }
    };
    let (mut ta, mut tb) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for _ in 0..n {
        ta.push(one(a));
        tb.push(one(b));
    }
    let med = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    (med(ta), med(tb))
}

/// Clutter frames per [`search_share`] set.
const SHARE_FRAMES: u64 = 40;

/// The small-marker search's extra CPU time over [`SHARE_FRAMES`] clutter frames (seeds of
/// their own), with or without one 160 px marker: each frame's ratio, sorted, and the ratio of
/// the sums.
fn search_share(on: &Detector, off: &Detector, with_marker: bool) -> (Vec<f64>, f64) {
    let (mut share, mut sum_on, mut sum_off) = (Vec::new(), 0.0, 0.0);
    for seed in 0..SHARE_FRAMES {
        let mut scene = Scene::new();
        if with_marker {
            scene = scene.marker(MarkerPlacement::facing(
                grid(),
                160.0,
                Vec2::new(480.0, 360.0),
                20.0,
            ));
        }
        let img = scene
            .background(Background::clutter())
            .noise(3.0)
            .seed(1000 + seed)
            .render()
            .image;
        let (a, b) = paired_cpu_ms_n(on, off, &img, 60);
        share.push(a / b - 1.0);
        sum_on += a;
        sum_off += b;
    }
    share.sort_by(f64::total_cmp);
    (share, sum_on / sum_off - 1.0)
}

fn print_stages(name: &str, det: &Detector, img: &GrayImage, cpu: f64) {
    let runs: Vec<StageTimes> = (0..200).map(|_| det.detect_timed(img).1).collect();
    let col = |f: fn(&StageTimes) -> Duration| median(runs.iter().map(f).collect());
    println!(
        "{name:<14} {:>8.3} {:>9.3} {:>8.3} {:>6.3} {:>6.3} {:>6.3} {:>5.3} | {:>5.3} | {:>6.3} | {:>6.3}  {:>4} {:>3}",
        col(|t| t.decimate),
        col(|t| t.threshold),
        col(|t| t.contours),
        col(|t| t.quads),
        col(|t| t.refine),
        col(|t| t.decode),
        col(|t| t.merge),
        col(|t| t.small),
        col(|t| t.total),
        cpu,
        runs[0].candidates,
        det.detect(img).len(),
    );
}

fn bench(c: &mut Criterion) {
    let det = Detector::new(DetectorConfig::default());
    let off = Detector::new(DetectorConfig {
        small_search: SmallSearch::Off,
        ..DetectorConfig::default()
    });
    let frames = frames();
    println!("median ms per stage over 200 calls (wall clock); cpu = median CPU time per call over 400 calls, interleaved with the other configuration (ms)");
    println!(
        "{:<14} {:>8} {:>9} {:>8} {:>6} {:>6} {:>6} {:>5} | {:>5} | {:>6} | {:>6}  {:>4} {:>3}",
        "frame",
        "decimate",
        "threshold",
        "contours",
        "quads",
        "refine",
        "decode",
        "merge",
        "small",
        "total",
        "cpu",
        "cand",
        "det"
    );
    let mut ratios = Vec::new();
    for (name, img) in &frames {
        let (with, without) = paired_cpu_ms(&det, &off, img);
        print_stages(name, &det, img, with);
        print_stages(&format!("{name} (off)"), &off, img, without);
        ratios.push((*name, with / without));
    }
    for (name, r) in ratios {
        println!(
            "{name}: the small-marker search costs {:+.1} % of CPU time",
            (r - 1.0) * 100.0
        );
    }
    // Two frames are two draws of the clutter: one blob shaped like a quad more or less moves
    // the share by several points. The same measure over many draws, with and without a
    // large marker, none of them holding a small marker.
    for with_marker in [true, false] {
        let (share, mean) = search_share(&det, &off, with_marker);
        println!(
            "{} clutter frames {} a 160 px marker: the small-marker search costs {:+.1} % of the \
             summed CPU time (per frame: median {:+.1} %, 90th percentile {:+.1} %)",
            SHARE_FRAMES,
            if with_marker { "with" } else { "without" },
            mean * 100.0,
            share[share.len() / 2] * 100.0,
            share[share.len() * 9 / 10] * 100.0,
        );
    }
    let mut g = c.benchmark_group("detect_960x720");
    for (name, img) in &frames {
        g.bench_function(*name, |b| b.iter(|| det.detect(std::hint::black_box(img))));
    }
    g.finish();
}

/// Pose from one detection's corners (undistortion through the Tello's published lens, IPPE,
/// both solutions refined): the cost a pilot adds per marker and frame. Target < 50 µs.
fn bench_pose(c: &mut Criterion) {
    use hopdrone::camera::Camera;
    use hopdrone::detect::pose;
    let cam = Camera::tello_calibrated();
    let scene = Scene::new()
        .camera(cam)
        .marker(MarkerPlacement::at_distance(grid(), 0.2, 1.5).angles(25.0, -10.0, 30.0))
        .noise(2.0)
        .seed(3);
    let img = scene.render().image;
    let det = Detector::new(DetectorConfig::default())
        .detect(&img)
        .remove(0);
    let mut g = c.benchmark_group("pose");
    g.bench_function("tello_lens_one_marker", |b| {
        b.iter(|| {
            pose::estimate_detection(
                std::hint::black_box(&det),
                0.2,
                GridSize::DEFAULT,
                std::hint::black_box(&cam),
            )
        })
    });
    let pinhole = Camera::tello();
    g.bench_function("pinhole_one_marker", |b| {
        b.iter(|| {
            pose::estimate_detection(
                std::hint::black_box(&det),
                0.2,
                GridSize::DEFAULT,
                std::hint::black_box(&pinhole),
            )
        })
    });
    g.finish();
}

criterion_group!(benches, bench, bench_pose);
criterion_main!(benches);

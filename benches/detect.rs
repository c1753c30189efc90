//! Detector speed on rendered 960×720 frames, single-threaded: one marker in view, and none;
//! and the pose of one detection (`-- pose`).
//! Prints the median of each stage over many runs, then lets criterion time the whole call.
//! Quick run: `cargo bench --bench detect -- --warm-up-time 1 --measurement-time 3`.

use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use glam::Vec2;
use hopdrone::detect::{Detector, DetectorConfig, StageTimes};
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
    vec![("one_marker", one), ("none", none)]
}

fn median(mut v: Vec<Duration>) -> f64 {
    v.sort();
    v[v.len() / 2].as_secs_f64() * 1e3
}

/// CPU time this thread has run, from Linux's schedstat (ns); `None` elsewhere. On a shared
/// machine it excludes the time other processes held the core, unlike wall-clock medians.
fn thread_cpu_ns() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    s.split_whitespace().next()?.parse().ok()
}

fn print_stages(name: &str, det: &Detector, img: &GrayImage) {
    if let Some(t0) = thread_cpu_ns() {
        const N: u64 = 300;
        for _ in 0..N {
            std::hint::black_box(det.detect(img));
        }
        if let Some(t1) = thread_cpu_ns() {
            println!(
                "{name}: mean CPU time per call {:.3} ms over {N} calls",
                (t1 - t0) as f64 / N as f64 / 1e6
            );
        }
    }
    let runs: Vec<StageTimes> = (0..200).map(|_| det.detect_timed(img).1).collect();
    let col = |f: fn(&StageTimes) -> Duration| median(runs.iter().map(f).collect());
    println!(
        "{name}: median ms  decimate {:.3}  threshold {:.3}  contours {:.3}  quads {:.3}  refine {:.3}  decode {:.3}  merge {:.3}  TOTAL {:.3}  ({} candidates, {} detections)",
        col(|t| t.decimate),
        col(|t| t.threshold),
        col(|t| t.contours),
        col(|t| t.quads),
        col(|t| t.refine),
        col(|t| t.decode),
        col(|t| t.merge),
        col(|t| t.total),
        runs[0].candidates,
        det.detect(img).len(),
    );
}

fn bench(c: &mut Criterion) {
    let det = Detector::new(DetectorConfig::default());
    let frames = frames();
    for (name, img) in &frames {
        print_stages(name, &det, img);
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

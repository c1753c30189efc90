//! What flying by the marker's pose costs per frame on top of detection (target: under 50 µs).
//!
//! On a rendered Tello frame (960×720, one 0.2 m card 1.5 m away, turned 20°):
//! - `perception/detect+recognise`: the flight's per-frame work for a mission without marker
//!   sizes (what every frame costs already);
//! - `perception/+pose`: the same with the card's size known, so each sighting carries its pose;
//! - `approach/per-frame`: what is added per frame when flying by pose, timed alone: the pose,
//!   the correction it asks for, and the hand-over to the command thread ([`PoseFeed::push`]);
//! - `approach/per-measurement`: the controller's decision from five frames (median and plan),
//!   once per measurement.
//!
//! Before criterion, prints the medians and the added cost per frame (pose + correction + feed,
//! and one fifth of a decision), against the 50 µs target.
//! Quick run: `cargo bench --bench approach -- --warm-up-time 1 --measurement-time 3`.

use std::time::{Duration, Instant};

use criterion::{criterion_group, criterion_main, Criterion};
use hopdrone::camera::Camera;
use hopdrone::detect::pose::estimate_detection;
use hopdrone::pilot::approach::{plan, ApproachConfig, Correction, PoseFeed, Target};
use hopdrone::pilot::{Mission, Perception, Sighting};
use hopdrone::tello::sim::scenario::MarkerSpec;
use hopdrone::tello::sim::video::{VideoSettings, WorldView};
use hopdrone::tello::sim::{Pose, Scenario};
use image::GrayImage;

fn setup() -> (Mission, Mission, GrayImage) {
    let plain = Mission::builtin();
    let mut sized = Mission::builtin();
    for b in &mut sized.bindings {
        b.marker_size = Some(0.2);
    }
    let mut s = Scenario::builtin();
    let mut card = MarkerSpec::card("forward", 0.2, [0.0, 0.0, 0.85], 200.0);
    card.bits = Some(plain.patterns.patterns[1].grid.to_bit_string());
    s.markers = vec![card];
    let view = WorldView::new(&s, VideoSettings::default());
    let img = view.frame(&Pose::new(0.1, -1.5, 0.8, 3.0), 0);
    (plain, sized, img)
}

fn median_us(mut f: impl FnMut(), runs: usize) -> f64 {
    let mut v: Vec<Duration> = (0..runs)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed()
        })
        .collect();
    v.sort_unstable();
    v[v.len() / 2].as_secs_f64() * 1e6
}

fn bench(c: &mut Criterion) {
    let (plain, sized, img) = setup();
    let cam = Camera::tello();
    let mut p_plain = Perception::new(&plain).unwrap().with_camera(cam);
    let mut p_sized = Perception::new(&sized).unwrap().with_camera(cam);
    let out = p_sized.observe(&img);
    let sighting: Sighting = out
        .sightings
        .iter()
        .find(|s| s.pose.is_some())
        .cloned()
        .expect("the card is read and has a pose");
    let target = Target::Approach(0.8);
    let feed = PoseFeed::new();
    let cfg = ApproachConfig::default();
    let per_frame = || {
        let pose =
            estimate_detection(&sighting.detection, 0.2, plain.patterns.size, &cam).expect("pose");
        let c = target.correction(&pose);
        feed.push(Instant::now(), [(1, pose)]);
        c
    };
    let five: Vec<Correction> = (0..5).map(|_| per_frame()).collect();
    let decide = || plan(target, &Correction::median(&five).unwrap(), &cfg);

    let base = median_us(
        || {
            p_plain.observe(&img);
        },
        200,
    );
    let with_pose = median_us(
        || {
            p_sized.observe(&img);
        },
        200,
    );
    let added = median_us(
        || {
            std::hint::black_box(per_frame());
        },
        2000,
    );
    let decision = median_us(
        || {
            std::hint::black_box(decide());
        },
        2000,
    );
    let per = added + decision / cfg.frames as f64;
    println!(
        "approach: detect+recognise {base:.0} µs/frame, with poses {with_pose:.0} µs ({:+.0}, \
         a difference of two medians, noisy on a loaded machine); \
         pose+correction+feed {added:.1} µs/frame, decision {decision:.1} µs per {} frames: \
         {per:.1} µs per frame on top of detection ({:.0} % of the 50 µs target)",
        with_pose - base,
        cfg.frames,
        per / 50.0 * 100.0
    );

    let mut g = c.benchmark_group("perception");
    g.bench_function("detect+recognise", |b| b.iter(|| p_plain.observe(&img)));
    g.bench_function("+pose", |b| b.iter(|| p_sized.observe(&img)));
    g.finish();
    let mut g = c.benchmark_group("approach");
    g.bench_function("per-frame", |b| b.iter(per_frame));
    g.bench_function("per-measurement", |b| b.iter(decide));
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! Rendering speed of a 960×720 Tello frame (the simulator renders 30 per second).
//!
//! `cargo bench --bench render -- --warm-up-time 1 --measurement-time 3`

use criterion::{criterion_group, criterion_main, Criterion};
use hopdrone::render::{Background, MarkerPlacement, Scene};
use hopdrone::{BitGrid, GridSize};
use std::hint::black_box;

fn grid() -> BitGrid {
    let bits = (0..100).map(|i| (i * 7 + i / 10) % 3 != 0).collect();
    BitGrid::new(GridSize::DEFAULT, bits).unwrap()
}

fn bench(c: &mut Criterion) {
    let marker = MarkerPlacement::at_distance(grid(), 0.2, 1.0).angles(25.0, 10.0, 15.0);
    let flat = Scene::new().marker(marker.clone());
    let near = Scene::new().marker(MarkerPlacement::at_distance(grid(), 0.2, 0.35));
    let clutter = flat.clone().background(Background::clutter());
    let noisy = clutter.clone().noise(6.0).blur(1.0);
    let mut g = c.benchmark_group("render_960x720");
    g.bench_function("flat_marker_1m", |b| b.iter(|| black_box(flat.render())));
    g.bench_function("flat_marker_0.35m", |b| b.iter(|| black_box(near.render())));
    g.bench_function("clutter_marker_1m", |b| {
        b.iter(|| black_box(clutter.render()))
    });
    g.bench_function("clutter_noise6_blur1", |b| {
        b.iter(|| black_box(noisy.render()))
    });
    // The simulator's path: the frame drawn on a cached backdrop (the scene without its
    // markers), pixel for pixel the full render, redrawing only around the card.
    let backdrop = clutter
        .backdrop()
        .expect("a noiseless scene renders in parts");
    g.bench_function("clutter_marker_1m_on_backdrop", |b| {
        b.iter(|| black_box(clutter.render_on(&backdrop)))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

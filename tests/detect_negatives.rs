//! No marker, no detection: 500 rendered frames of clutter and television backgrounds.
mod common_detect;
use common_detect::*;

use hopdrone::render::background::Background;
use hopdrone::render::scene::{Camera, Scene};
use rayon::prelude::*;

/// Frames per test; the issue asks for 500. They are rendered at 480×360 (a quarter of the
/// Tello's pixels, the same field of view) to keep the suite fast; the detector's sizes are
/// relative to the frame, so its quad search sees the same scene structure at half the scale.
const FRAMES: u64 = 500;

#[test]
fn five_hundred_frames_without_a_marker_give_no_detection() {
    let det = detector();
    let cam = Camera::tello_scaled(480, 360);
    let results: Vec<(u64, usize, usize)> = (0..FRAMES)
        .into_par_iter()
        .map(|seed| {
            let bg = match seed % 4 {
                0 => Background::TvDistractor,
                1 => Background::Clutter { shapes: 120 },
                _ => Background::clutter(),
            };
            let r = Scene::new()
                .camera(cam)
                .background(bg)
                .noise((seed % 5) as f32)
                .blur(if seed % 3 == 0 { 1.0 } else { 0.0 })
                .seed(seed)
                .render();
            let (d, times) = det.detect_timed(&r.image);
            (seed, d.len(), times.candidates)
        })
        .collect();
    let false_hits: Vec<_> = results.iter().filter(|r| r.1 > 0).collect();
    assert!(
        false_hits.is_empty(),
        "false detections (seed, count, candidates): {false_hits:?}"
    );
    // The frames are not trivially empty: quad candidates reached decoding and were rejected there.
    let candidates: usize = results.iter().map(|r| r.2).sum();
    assert!(
        candidates > 100,
        "only {candidates} candidates in {FRAMES} frames"
    );
    println!("{candidates} quad candidates rejected in {FRAMES} frames");
}

#[test]
fn full_size_clutter_frames_without_a_marker_give_no_detection() {
    let det = detector();
    let hits: Vec<u64> = (1000..1024u64)
        .into_par_iter()
        .filter(|&seed| {
            let bg = if seed % 2 == 0 {
                Background::TvDistractor
            } else {
                Background::clutter()
            };
            let r = Scene::new().background(bg).noise(3.0).seed(seed).render();
            !det.detect(&r.image).is_empty()
        })
        .collect();
    assert!(hits.is_empty(), "false detections at seeds {hits:?}");
}

//! Helpers shared by the detect integration tests: rendered scenes and matching to ground truth.
#![allow(dead_code)]

use glam::Vec2;
use hopdrone::detect::{Detection, Detector, DetectorConfig};
use hopdrone::render::scene::{MarkerPlacement, MarkerTruth, RenderedScene, Scene};
use hopdrone::{BitGrid, GridSize};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A random grid from a seed (both colours present).
pub fn random_grid(size: GridSize, seed: u64) -> BitGrid {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    loop {
        let bits: Vec<bool> = (0..size.cells()).map(|_| rng.random_bool(0.5)).collect();
        let g = BitGrid::new(size, bits).unwrap();
        if g.count_white() > 0 && g.count_white() < size.cells() {
            return g;
        }
    }
}

/// How a detection relates to a truth: the rotation k with `bits == truth.rotated(k)` and the
/// largest corner error after aligning corners accordingly.
pub fn compare(d: &Detection, t: &MarkerTruth) -> Option<(u8, f32)> {
    (0..4u8).find_map(|k| {
        (d.bits == t.grid.rotated(k as i32)).then(|| {
            let err = (0..4)
                .map(|i| d.corners[(i + k as usize) % 4].distance(t.corners[i]))
                .fold(0.0f32, f32::max);
            (k, err)
        })
    })
}

/// Nearest detection to a truth (by corner distance, any rotation) and its corner error, plus
/// whether its bits were exact.
pub fn best_match<'a>(
    dets: &'a [Detection],
    t: &MarkerTruth,
) -> Option<(&'a Detection, f32, bool)> {
    dets.iter()
        .map(|d| {
            let geo = (0..4)
                .map(|k| {
                    (0..4)
                        .map(|i| d.corners[(i + k) % 4].distance(t.corners[i]))
                        .fold(0.0f32, f32::max)
                })
                .fold(f32::INFINITY, f32::min);
            let exact = compare(d, t).is_some();
            (d, geo, exact)
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
}

/// Asserts that every visible marker is found exactly once with exact bits and corners within
/// `tol` px, and that nothing else is reported. Returns the worst corner error.
pub fn assert_all_found(what: &str, det: &Detector, r: &RenderedScene, tol: f32) -> f32 {
    let dets = det.detect(&r.image);
    let mut worst = 0.0f32;
    for t in r.markers.iter().filter(|t| t.visible) {
        let Some(m) = dets.iter().find_map(|d| compare(d, t)) else {
            panic!(
                "{what}: marker at {:?} not read (got {} detections: {:?})",
                t.corners,
                dets.len(),
                dets.iter()
                    .map(|d| (
                        d.corners,
                        best_match(std::slice::from_ref(d), t).map(|b| b.1)
                    ))
                    .collect::<Vec<_>>()
            );
        };
        assert!(m.1 <= tol, "{what}: corner error {} px > {tol}", m.1);
        worst = worst.max(m.1);
    }
    let visible = r.markers.iter().filter(|t| t.visible).count();
    assert_eq!(
        dets.len(),
        visible,
        "{what}: {} detections for {visible} markers",
        dets.len()
    );
    worst
}

pub fn detector() -> Detector {
    Detector::new(DetectorConfig::default())
}

/// One head-on marker of `side` px at `center`, rolled `roll` degrees, on the default scene.
pub fn facing(grid: BitGrid, side: f32, center: Vec2, roll: f32) -> Scene {
    Scene::new().marker(MarkerPlacement::facing(grid, side, center, roll))
}

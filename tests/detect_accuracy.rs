//! Corner accuracy on clean renders: the median corner error stays under a tenth of a pixel for
//! markers from 2 px per cell to 30, head-on and tilted, so the real photos' bound (0.3 px, in
//! `detect_realphotos.rs`) is the camera's doing, not the detector's.

mod common_detect;

use common_detect::*;
use glam::Vec2;
use hopdrone::detect::refine::EdgeEstimator;
use hopdrone::detect::{Detector, DetectorConfig};
use hopdrone::render::background::Background;
use hopdrone::render::scene::{MarkerPlacement, Scene};
use hopdrone::GridSize;

/// Per-corner errors over a fixed set of clean scenes; panics if a marker is not read.
fn clean_corner_errors(det: &Detector, grid: GridSize) -> Vec<f32> {
    let mut errs = Vec::new();
    let cells = (grid.rows.max(grid.cols) + 2) as f32;
    let mut scenes = 0;
    for (i, ppc) in [2.0f32, 2.5, 3.0, 4.0, 6.0, 9.0, 14.0, 20.0, 30.0]
        .into_iter()
        .enumerate()
    {
        for k in 0..4u64 {
            let seed = i as u64 * 10 + k;
            let g = random_grid(grid, seed);
            let side = ppc * cells;
            let centre = Vec2::new(480.0 + 37.3 * k as f32, 360.0 - 23.9 * k as f32);
            let m = if k % 2 == 0 {
                MarkerPlacement::facing(g, side, centre, 17.0 * seed as f32)
            } else {
                // Tilted: the same size at the camera's distance, turned 35° and 20°.
                let d = 921.0 * 0.2 / side as f64;
                MarkerPlacement::at_distance(g, 0.2, d)
                    .angles(35.0, -20.0, 11.0 * seed as f64)
                    .offset(0.02 * k as f64 * d, -0.01 * d)
            };
            let bg = if k < 2 {
                Background::Flat(150)
            } else {
                Background::clutter()
            };
            let r = Scene::new().marker(m).background(bg).seed(seed).render();
            let dets = det.detect(&r.image);
            let t = &r.markers[0];
            let Some((k_rot, _)) = dets.iter().find_map(|d| compare(d, t)) else {
                panic!(
                    "clean scene {seed} ({ppc} px/cell) not read: {} detections",
                    dets.len()
                );
            };
            let d = dets.iter().find(|d| compare(d, t).is_some()).unwrap();
            for c in 0..4 {
                errs.push(d.corners[(c + k_rot as usize) % 4].distance(t.corners[c]));
            }
            if std::env::var_os("PER_SCENE").is_some() {
                let e: Vec<f32> = errs[errs.len() - 4..].to_vec();
                println!("{grid} {ppc} px/cell k {k}: {e:.2?}");
            }
            scenes += 1;
        }
    }
    assert_eq!(scenes, 36);
    errs
}

fn median(mut v: Vec<f32>) -> f32 {
    v.sort_by(f32::total_cmp);
    v[v.len() / 2]
}

#[test]
fn median_corner_error_on_clean_renders_is_under_a_tenth_of_a_pixel() {
    for grid in [GridSize::DEFAULT, GridSize::new(6, 6).unwrap()] {
        let det = Detector::new(DetectorConfig::for_grid(grid));
        let errs = clean_corner_errors(&det, grid);
        assert_eq!(errs.len(), 144);
        let m = median(errs.clone());
        let worst = errs.iter().copied().fold(0.0, f32::max);
        println!("{grid}: median corner error {m:.3} px, worst {worst:.3} px");
        assert!(m <= 0.1, "{grid}: median corner error {m} px");
        // The worst are the 2 px-per-cell markers, whose border is 2 px wide.
        assert!(worst <= 1.0, "{grid}: worst corner error {worst} px");
    }
}

/// Both edge estimators side by side (`--ignored --nocapture`): the measurement behind the
/// default `refine_edge`.
#[test]
#[ignore]
fn compare_edge_estimators() {
    for grid in [GridSize::DEFAULT, GridSize::new(6, 6).unwrap()] {
        for est in [EdgeEstimator::Gradient, EdgeEstimator::Integral] {
            let det = Detector::new(DetectorConfig {
                refine_edge: est,
                ..DetectorConfig::for_grid(grid)
            });
            let errs = clean_corner_errors(&det, grid);
            let mut s = errs.clone();
            s.sort_by(f32::total_cmp);
            println!(
                "{grid} {est:?}: median {:.3} px, 90th {:.3} px, worst {:.3} px",
                s[s.len() / 2],
                s[s.len() * 9 / 10],
                s[s.len() - 1]
            );
        }
    }
}

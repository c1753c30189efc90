//! Stage 8: one detection per marker.
//!
//! The same marker can be reached twice (for example an outer border traced on both sides of a
//! thin gap); two detections whose corners nearly coincide are one, and the more certain (higher
//! margin) reading is kept.

use glam::Vec2;

use super::Detection;

/// Mean corner distance between two quads, over the four cyclic pairings.
pub fn quad_distance(a: &[Vec2; 4], b: &[Vec2; 4]) -> f32 {
    (0..4)
        .map(|k| (0..4).map(|i| a[i].distance(b[(i + k) % 4])).sum::<f32>() / 4.0)
        .fold(f32::INFINITY, f32::min)
}

fn mean_side(q: &[Vec2; 4]) -> f32 {
    (0..4).map(|i| q[i].distance(q[(i + 1) % 4])).sum::<f32>() / 4.0
}

/// Keeps the best of every group of detections closer than `frac` of the smaller mean side.
pub fn merge_detections(mut dets: Vec<Detection>, frac: f32) -> Vec<Detection> {
    dets.sort_by(|a, b| b.margin.total_cmp(&a.margin));
    let mut kept: Vec<Detection> = Vec::with_capacity(dets.len());
    for d in dets {
        let dup = kept.iter().any(|k| {
            let side = mean_side(&k.corners).min(mean_side(&d.corners));
            quad_distance(&k.corners, &d.corners) < frac * side
        });
        if !dup {
            kept.push(d);
        }
    }
    kept
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::{BitGrid, GridSize};

    fn det(offset: Vec2, margin: f32) -> Detection {
        let q = [
            Vec2::new(0.0, 0.0),
            Vec2::new(100.0, 0.0),
            Vec2::new(100.0, 100.0),
            Vec2::new(0.0, 100.0),
        ];
        Detection::new(
            q.map(|p| p + offset),
            BitGrid::filled(GridSize::DEFAULT, true),
            margin,
            0.5,
        )
    }

    #[test]
    fn near_duplicates_merge_to_the_best_and_distinct_markers_stay() {
        let out = merge_detections(
            vec![
                det(Vec2::ZERO, 0.5),
                det(Vec2::new(3.0, 2.0), 0.9),
                det(Vec2::new(300.0, 0.0), 0.4),
            ],
            0.25,
        );
        assert_eq!(out.len(), 2);
        assert_eq!(out[0].margin, 0.9);
        assert_eq!(out[1].corners[0], Vec2::new(300.0, 0.0));
        assert!(merge_detections(Vec::new(), 0.25).is_empty());
    }

    #[test]
    fn distance_ignores_which_corner_comes_first() {
        let a = [Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y];
        let b = [Vec2::X, Vec2::ONE, Vec2::Y, Vec2::ZERO];
        assert_eq!(quad_distance(&a, &b), 0.0);
    }
}

//! What to tell a user whose frame gave no marker although it holds marker-shaped squares: the
//! commonest cause is a grid size other than the one looked for (a 6×6 marker read as 10×10).
//!
//! The detector itself is not changed: the squares it rejected are read again under every other
//! supported grid, after the fact, and only to word a hint.

use image::GrayImage;

use super::{decode, read_quad, Detector};
use crate::grid::GridSize;

/// Rejected squares read again at most, largest first: a cluttered photo has hundreds of
/// candidates, and the hint needs only one marker.
const MAX_SQUARES: usize = 64;

/// How much below the best reading another grid may read and still count as the same fit: a
/// finer grid whose cells all lie inside the true cells (14×14 over a 6×6 marker) reads as well
/// as the true one, and the smallest such grid is the marker's.
const MARGIN_SLACK: f32 = 0.05;

/// A grid under which squares of a frame read as markers where the configured grid read none.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GridHint {
    /// The grid the squares read under (rows ≤ cols; a marker reads in either orientation).
    pub grid: GridSize,
    /// How many of the rejected squares read under it.
    pub squares: usize,
}

/// The grid under which the squares that `det` rejected in `img` read as markers, if any: the
/// grid most of them agree on (the smaller on a tie). `None` when the frame holds no such
/// square, or when every rejected square is rejected under every grid too. Runs a traced
/// detection, so call it once for a frame that gave nothing, not in a video loop.
pub fn suggest_grid(det: &Detector, img: &GrayImage) -> Option<GridHint> {
    let cfg = det.config();
    let (found, _, trace) = det.detect_traced(img);
    if !found.is_empty() {
        return None;
    }
    let mut squares: Vec<[glam::Vec2; 4]> = trace
        .candidates
        .iter()
        .filter(|c| c.outcome.is_err())
        .map(|c| c.refined)
        .collect();
    let area = |q: &[glam::Vec2; 4]| {
        (0..4)
            .map(|i| q[i].perp_dot(q[(i + 1) % 4]))
            .sum::<f32>()
            .abs()
    };
    squares.sort_by(|a, b| area(b).total_cmp(&area(a)));
    squares.truncate(MAX_SQUARES);

    let prm = decode::DecodeParams::from_config(cfg);
    let mut scratch = decode::DecodeScratch::default();
    let own = cfg.grid;
    let grids: Vec<GridSize> = (GridSize::MIN_SIDE..=GridSize::MAX_SIDE)
        .flat_map(|r| (r..=GridSize::MAX_SIDE).map(move |c| GridSize { rows: r, cols: c }))
        .filter(|g| *g != own && *g != own.transposed())
        .collect();
    // Votes per grid, in `grids` order (smaller first).
    let mut votes = vec![0usize; grids.len()];
    for q in &squares {
        let reads: Vec<(usize, f32)> = grids
            .iter()
            .enumerate()
            .filter_map(|(i, &g)| {
                read_quad(img, q, g, &prm, &mut scratch)
                    .ok()
                    .map(|d| (i, d.margin))
            })
            .collect();
        let Some(best) = reads.iter().map(|r| r.1).reduce(f32::max) else {
            continue;
        };
        // The fewest cells among the readings as good as the best.
        if let Some(&(i, _)) = reads
            .iter()
            .filter(|r| r.1 >= best - MARGIN_SLACK)
            .min_by_key(|r| grids[r.0].cells())
        {
            votes[i] += 1;
        }
    }
    let (i, &n) = votes.iter().enumerate().max_by(|a, b| {
        a.1.cmp(b.1)
            .then(grids[b.0].cells().cmp(&grids[a.0].cells()))
    })?;
    (n > 0).then_some(GridHint {
        grid: grids[i],
        squares: n,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::detect::DetectorConfig;
    use crate::grid::BitGrid;
    use crate::render::marker::marker_image;

    fn marker(grid: GridSize, seed: u64) -> GrayImage {
        let mut s = seed;
        let bits = (0..grid.cells())
            .map(|_| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (s >> 33) & 1 == 1
            })
            .collect();
        let g = BitGrid::new(grid, bits).unwrap();
        marker_image(&g, 24, 2)
    }

    #[test]
    fn a_marker_of_another_grid_is_named() {
        let det = Detector::new(DetectorConfig::default());
        let mut checked = 0;
        for (rows, cols) in [(6, 6), (7, 7), (5, 8), (12, 12)] {
            let g = GridSize::new(rows, cols).unwrap();
            let img = marker(g, rows as u64 * 31 + cols as u64);
            assert!(det.detect(&img).is_empty(), "{g} read as 10x10");
            let hint = suggest_grid(&det, &img).unwrap_or_else(|| panic!("{g}: no hint"));
            let want = GridSize::new(rows.min(cols), rows.max(cols)).unwrap();
            assert_eq!(hint.grid, want, "{g}");
            assert_eq!(hint.squares, 1, "{g}");
            checked += 1;
        }
        assert_eq!(checked, 4);
    }

    #[test]
    fn no_hint_without_squares_or_when_markers_read() {
        let det = Detector::new(DetectorConfig::default());
        let blank = GrayImage::from_pixel(200, 200, image::Luma([200]));
        assert_eq!(suggest_grid(&det, &blank), None);
        let ten = marker(GridSize::DEFAULT, 7);
        assert_eq!(det.detect(&ten).len(), 1);
        assert_eq!(suggest_grid(&det, &ten), None);
    }
}

//! Stage 7: read the cells through the homography and check that it is a marker at all.
//!
//! Each cell is the mean of a small patch around its centre (one pixel, as in the original, is at
//! the mercy of noise and misregistration). Black and white are split at the midpoint of the
//! darkest and brightest cell, so the reading follows the light. Then the quad must look like a
//! marker: every border cell dark and (by default) every quiet-zone cell just outside light; a
//! white sheet (light border) or a television (dark surroundings, smeared cells) fails here. The
//! worst cell's distance from the threshold is the detection's margin.

use image::GrayImage;

use super::homography::Homography;
use super::sample::bilinear;
use crate::grid::{BitGrid, GridSize};

/// How cells are sampled and judged.
#[derive(Debug, Clone, Copy)]
pub struct DecodeParams {
    pub patch_half_cells: f32,
    pub patch_samples: usize,
    pub min_contrast: f32,
    pub min_margin: f32,
    pub require_quiet_zone: bool,
}

/// Why a candidate was not taken for a marker.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Reject {
    /// Corners degenerate (no homography).
    Degenerate,
    /// Darkest and brightest cells too close.
    LowContrast,
    /// A border cell is light (the white-sheet case).
    BorderNotDark,
    /// A cell just outside the border is dark (the television case).
    QuietZoneNotLight,
    /// Some cell too close to the threshold to trust.
    LowMargin,
}

/// A successful reading.
#[derive(Debug, Clone, PartialEq)]
pub struct Decoded {
    /// Data cells read from corner 0, rows along corner 0 → 3, columns along corner 0 → 1.
    pub bits: BitGrid,
    /// Worst cell's distance from the threshold over half the contrast (0 = ambiguous, 1 = ideal).
    pub margin: f32,
    /// Brightest minus darkest cell mean, as a fraction of full scale (0..1).
    pub contrast: f32,
    /// The black/white split, in grey levels.
    pub threshold: f32,
}

/// Mean of an `n×n` grid of bilinear samples within `±half` (marker units) of `(u, v)`.
pub fn patch_mean(img: &GrayImage, h: &Homography, u: f32, v: f32, half: f32, n: usize) -> f32 {
    let n = n.max(1);
    let mut s = 0.0;
    for j in 0..n {
        let dv = if n == 1 {
            0.0
        } else {
            -half + 2.0 * half * j as f32 / (n - 1) as f32
        };
        for i in 0..n {
            let du = if n == 1 {
                0.0
            } else {
                -half + 2.0 * half * i as f32 / (n - 1) as f32
            };
            let p = h.project_f32(u + du, v + dv);
            s += bilinear(img, p.x, p.y);
        }
    }
    s / (n * n) as f32
}

/// Reusable buffers for [`decode`].
#[derive(Debug, Default, Clone)]
pub struct DecodeScratch {
    data: Vec<f32>,
    border: Vec<f32>,
    quiet: Vec<f32>,
}

/// Reads a `size` grid from a homography that maps `[0, cols+2] × [0, rows+2]` (border included)
/// onto the quad.
pub fn decode(
    img: &GrayImage,
    h: &Homography,
    size: GridSize,
    prm: &DecodeParams,
    s: &mut DecodeScratch,
) -> Result<Decoded, Reject> {
    let (rows, cols) = (size.rows, size.cols);
    let (w, hgt) = (cols + 2, rows + 2);
    let cell = |c: usize, r: usize| {
        patch_mean(
            img,
            h,
            c as f32 + 0.5,
            r as f32 + 0.5,
            prm.patch_half_cells,
            prm.patch_samples,
        )
    };
    s.data.clear();
    s.border.clear();
    s.quiet.clear();
    for r in 0..hgt {
        for c in 0..w {
            let m = cell(c, r);
            if r == 0 || c == 0 || r == hgt - 1 || c == w - 1 {
                s.border.push(m);
            } else {
                s.data.push(m);
            }
        }
    }
    if prm.require_quiet_zone {
        // The ring of cells just outside the border, centres at −0.5 and w + 0.5.
        let (wi, hi) = (w as i32, hgt as i32);
        for r in -1..=hi {
            for c in -1..=wi {
                if r == -1 || c == -1 || r == hi || c == wi {
                    s.quiet.push(patch_mean(
                        img,
                        h,
                        c as f32 + 0.5,
                        r as f32 + 0.5,
                        prm.patch_half_cells,
                        prm.patch_samples,
                    ));
                }
            }
        }
    }
    let min = |v: &[f32]| v.iter().copied().fold(f32::INFINITY, f32::min);
    let max = |v: &[f32]| v.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    let lo = min(&s.data).min(min(&s.border));
    let hi = max(&s.data).max(max(&s.quiet));
    let contrast = hi - lo;
    if !(contrast >= prm.min_contrast.max(1e-3)) {
        return Err(Reject::LowContrast);
    }
    let thr = 0.5 * (lo + hi);
    let half = 0.5 * contrast;
    if s.border.iter().any(|&m| m >= thr) {
        return Err(Reject::BorderNotDark);
    }
    if s.quiet.iter().any(|&m| m <= thr) {
        return Err(Reject::QuietZoneNotLight);
    }
    let margin = s
        .data
        .iter()
        .chain(&s.border)
        .chain(&s.quiet)
        .map(|&m| (m - thr).abs() / half)
        .fold(1.0f32, f32::min);
    if margin < prm.min_margin {
        return Err(Reject::LowMargin);
    }
    let bits = BitGrid::new(size, s.data.iter().map(|&m| m > thr).collect())
        .expect("data vector has rows×cols cells");
    Ok(Decoded {
        bits,
        margin,
        contrast: contrast / 255.0,
        threshold: thr,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec2;

    fn params() -> DecodeParams {
        DecodeParams {
            patch_half_cells: 0.25,
            patch_samples: 3,
            min_contrast: 20.0,
            min_margin: 0.25,
            require_quiet_zone: true,
        }
    }

    /// Axis-aligned marker at `px` per cell with a 2-cell quiet zone, in levels `dark`/`light`.
    fn marker(g: &BitGrid, px: u32, dark: u8, light: u8) -> (GrayImage, [Vec2; 4]) {
        let (w, h) = (g.cols() as u32 + 6, g.rows() as u32 + 6);
        let img = GrayImage::from_fn(w * px, h * px, |x, y| {
            let (c, r) = ((x / px) as i32 - 2, (y / px) as i32 - 2);
            let (gc, gr) = (g.cols() as i32, g.rows() as i32);
            let white = if c < 0 || r < 0 || c > gc + 1 || r > gr + 1 {
                true
            } else if c == 0 || r == 0 || c == gc + 1 || r == gr + 1 {
                false
            } else {
                g.get((r - 1) as usize, (c - 1) as usize)
            };
            image::Luma([if white { light } else { dark }])
        });
        let (a, bx, by) = (
            (2 * px) as f32,
            ((g.cols() as u32 + 4) * px) as f32,
            ((g.rows() as u32 + 4) * px) as f32,
        );
        (
            img,
            [
                Vec2::new(a, a),
                Vec2::new(bx, a),
                Vec2::new(bx, by),
                Vec2::new(a, by),
            ],
        )
    }

    fn sample_grid(rows: usize, cols: usize) -> BitGrid {
        let size = GridSize::new(rows, cols).unwrap();
        BitGrid::new(
            size,
            (0..size.cells())
                .map(|i| (i * 5 + i / 7) % 3 != 0)
                .collect(),
        )
        .unwrap()
    }

    #[test]
    fn reads_bits_in_dim_and_bright_light_for_many_sizes() {
        for (rows, cols) in [(4, 4), (6, 6), (10, 10), (16, 16), (5, 9)] {
            let g = sample_grid(rows, cols);
            for (dark, light) in [(5, 60), (200, 250), (20, 230)] {
                let (img, q) = marker(&g, 6, dark, light);
                let h = Homography::from_rect_to_quad((cols + 2) as f64, (rows + 2) as f64, &q)
                    .unwrap();
                let d =
                    decode(&img, &h, g.size(), &params(), &mut DecodeScratch::default()).unwrap();
                assert_eq!(d.bits, g, "{rows}x{cols} in {dark}/{light}");
                assert!(d.margin > 0.9);
            }
        }
    }

    #[test]
    fn white_sheet_and_dark_surroundings_are_rejected() {
        let g = sample_grid(10, 10);
        let (img, q) = marker(&g, 6, 20, 230);
        // Quad one cell outside the border: its "border" is the light quiet zone.
        let c = Vec2::splat(6.0);
        let out = [
            q[0] - c,
            q[1] + Vec2::new(6.0, -6.0),
            q[2] + c,
            q[3] + Vec2::new(-6.0, 6.0),
        ];
        let h = Homography::from_rect_to_quad(12.0, 12.0, &out).unwrap();
        assert_eq!(
            decode(&img, &h, g.size(), &params(), &mut DecodeScratch::default()),
            Err(Reject::BorderNotDark)
        );
        // The same marker pasted on black (no quiet zone).
        let mut dark = img.clone();
        for (x, y, p) in dark.enumerate_pixels_mut() {
            if x < 12 || y < 12 || x >= 84 || y >= 84 {
                p.0[0] = 20;
            }
        }
        let h = Homography::from_rect_to_quad(12.0, 12.0, &q).unwrap();
        let r = decode(
            &dark,
            &h,
            g.size(),
            &params(),
            &mut DecodeScratch::default(),
        );
        assert_eq!(r, Err(Reject::QuietZoneNotLight));
        let no_quiet = DecodeParams {
            require_quiet_zone: false,
            ..params()
        };
        assert!(decode(
            &dark,
            &h,
            g.size(),
            &no_quiet,
            &mut DecodeScratch::default()
        )
        .is_ok());
        // A flat grey image.
        let flat = GrayImage::from_pixel(100, 100, image::Luma([90]));
        assert_eq!(
            decode(
                &flat,
                &h,
                g.size(),
                &params(),
                &mut DecodeScratch::default()
            ),
            Err(Reject::LowContrast)
        );
    }

    #[test]
    fn misregistered_grid_has_low_margin() {
        let g = sample_grid(10, 10);
        let (img, q) = marker(&g, 8, 20, 230);
        // Shift by half a cell: cells straddle edges.
        let s = Vec2::new(4.0, 4.0);
        let h = Homography::from_rect_to_quad(12.0, 12.0, &q.map(|p| p + s)).unwrap();
        assert!(decode(&img, &h, g.size(), &params(), &mut DecodeScratch::default()).is_err());
    }
}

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

/// How cells are sampled and judged: the decoding fields of
/// [`DetectorConfig`](super::DetectorConfig), which documents each.
#[derive(Debug, Clone, Copy)]
pub struct DecodeParams {
    pub patch_half_cells: f32,
    pub patch_samples: usize,
    pub min_contrast: f32,
    pub min_margin: f32,
    pub require_quiet_zone: bool,
    pub min_minority_cells: usize,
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
    /// Data cells all (or all but a few) of one colour: a plain dark or framed rectangle.
    Uniform,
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

/// Reusable buffers for [`decode`]: cell means with their marker coordinates.
#[derive(Debug, Default, Clone)]
pub struct DecodeScratch {
    data: Vec<(f32, f32, f32)>,
    border: Vec<(f32, f32, f32)>,
    quiet: Vec<(f32, f32, f32)>,
}

/// A grey level varying linearly over the marker plane, `a + b·u + c·v`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    pub a: f32,
    pub b: f32,
    pub c: f32,
}

impl Plane {
    /// The level at marker coordinates `(u, v)` (cells).
    pub fn at(&self, u: f32, v: f32) -> f32 {
        self.a + self.b * u + self.c * v
    }

    /// Least-squares plane through `(u, v, level)` samples; a constant (their mean) when the
    /// samples do not span the plane.
    pub fn fit(pts: &[(f32, f32, f32)]) -> Plane {
        let n = pts.len().max(1) as f64;
        let mean = pts.iter().map(|p| p.2 as f64).sum::<f64>() / n;
        let (mu, mv) = (
            pts.iter().map(|p| p.0 as f64).sum::<f64>() / n,
            pts.iter().map(|p| p.1 as f64).sum::<f64>() / n,
        );
        let (mut suu, mut suv, mut svv, mut su, mut sv) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for &(u, v, m) in pts {
            let (du, dv, dm) = (u as f64 - mu, v as f64 - mv, m as f64 - mean);
            suu += du * du;
            suv += du * dv;
            svv += dv * dv;
            su += du * dm;
            sv += dv * dm;
        }
        let det = suu * svv - suv * suv;
        if pts.len() < 3 || det.abs() < 1e-9 {
            return Plane {
                a: mean as f32,
                b: 0.0,
                c: 0.0,
            };
        }
        let b = (su * svv - sv * suv) / det;
        let c = (sv * suu - su * suv) / det;
        Plane {
            a: (mean - b * mu - c * mv) as f32,
            b: b as f32,
            c: c as f32,
        }
    }
}

/// Reads a `size` grid from a homography that maps `[0, cols+2] × [0, rows+2]` (border included)
/// onto the quad.
///
/// The black/white split is the midpoint of the darkest and brightest cells. With the quiet zone
/// required (the default) it is made local: the dark level is a plane fitted to the border cells
/// and the light level a plane fitted to the quiet-zone cells, so a shadow across the marker does
/// not move the split; without it, the global midpoint of the darkest and brightest cell is used.
pub fn decode(
    img: &GrayImage,
    h: &Homography,
    size: GridSize,
    prm: &DecodeParams,
    s: &mut DecodeScratch,
) -> Result<Decoded, Reject> {
    let (rows, cols) = (size.rows as i32, size.cols as i32);
    let (w, hgt) = (cols + 2, rows + 2);
    s.data.clear();
    s.border.clear();
    s.quiet.clear();
    let lo_r = if prm.require_quiet_zone { -1 } else { 0 };
    let mean_at = |c: i32, r: i32| {
        let (u, v) = (c as f32 + 0.5, r as f32 + 0.5);
        (
            u,
            v,
            patch_mean(img, h, u, v, prm.patch_half_cells, prm.patch_samples),
        )
    };
    // The rings first (border, quiet zone): most non-markers fail there, before any data cell.
    for r in lo_r..hgt - lo_r {
        for c in lo_r..w - lo_r {
            if r < 0 || c < 0 || r >= hgt || c >= w {
                s.quiet.push(mean_at(c, r));
            } else if r == 0 || c == 0 || r == hgt - 1 || c == w - 1 {
                s.border.push(mean_at(c, r));
            }
        }
    }
    let sample_data = |data: &mut Vec<(f32, f32, f32)>| {
        for r in 1..hgt - 1 {
            for c in 1..w - 1 {
                data.push(mean_at(c, r));
            }
        }
    };
    let min = |v: &[(f32, f32, f32)]| v.iter().map(|p| p.2).fold(f32::INFINITY, f32::min);
    let max = |v: &[(f32, f32, f32)]| v.iter().map(|p| p.2).fold(f32::NEG_INFINITY, f32::max);
    let (dark, light) = if prm.require_quiet_zone {
        (Plane::fit(&s.border), Plane::fit(&s.quiet))
    } else {
        sample_data(&mut s.data);
        let lo = min(&s.data).min(min(&s.border));
        let hi = max(&s.data);
        (
            Plane {
                a: lo,
                b: 0.0,
                c: 0.0,
            },
            Plane {
                a: hi,
                b: 0.0,
                c: 0.0,
            },
        )
    };
    let (cu, cv) = (w as f32 / 2.0, hgt as f32 / 2.0);
    let contrast = light.at(cu, cv) - dark.at(cu, cv);
    if contrast.is_nan() || contrast < prm.min_contrast.max(1e-3) {
        // A "border" as light as what surrounds it is the white-sheet case.
        return Err(if contrast <= -prm.min_contrast {
            Reject::BorderNotDark
        } else {
            Reject::LowContrast
        });
    }
    // Signed certainty of one cell: +1 at the light level, −1 at the dark level.
    let score = |&(u, v, m): &(f32, f32, f32)| {
        let (d, l) = (dark.at(u, v), light.at(u, v));
        let half = (0.5 * (l - d)).max(0.25 * contrast);
        (m - 0.5 * (d + l)) / half
    };
    let mut margin = 1.0f32;
    for e in &s.border {
        let z = score(e);
        if z >= 0.0 {
            return Err(Reject::BorderNotDark);
        }
        margin = margin.min(-z);
    }
    for e in &s.quiet {
        let z = score(e);
        if z <= 0.0 {
            return Err(Reject::QuietZoneNotLight);
        }
        margin = margin.min(z);
    }
    if prm.require_quiet_zone {
        sample_data(&mut s.data);
    }
    let mut bits = Vec::with_capacity(s.data.len());
    for e in &s.data {
        let z = score(e);
        margin = margin.min(z.abs());
        bits.push(z > 0.0);
    }
    if margin < prm.min_margin {
        return Err(Reject::LowMargin);
    }
    let white = bits.iter().filter(|&&b| b).count();
    if white.min(bits.len() - white) < prm.min_minority_cells {
        return Err(Reject::Uniform);
    }
    let bits = BitGrid::new(size, bits).expect("data vector has rows×cols cells");
    let thr = 0.5 * (dark.at(cu, cv) + light.at(cu, cv));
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
            min_minority_cells: 1,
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
        let r = decode(&img, &h, g.size(), &params(), &mut DecodeScratch::default());
        assert!(
            matches!(r, Err(Reject::BorderNotDark | Reject::LowContrast)),
            "{r:?}"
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
        assert!(
            matches!(r, Err(Reject::QuietZoneNotLight | Reject::LowContrast)),
            "{r:?}"
        );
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

    #[test]
    fn shadow_across_the_marker_is_followed_by_the_fitted_levels() {
        let g = sample_grid(10, 10);
        let (img, q) = marker(&g, 8, 0, 255);
        // Gain from 20 % at the left to 100 % at the right: a white cell on the left is darker
        // than the global midpoint of the darkest and brightest cells.
        let w = img.width() as f32;
        let shaded = GrayImage::from_fn(img.width(), img.height(), |x, y| {
            let gain = 0.2 + 0.8 * x as f32 / w;
            image::Luma([(img.get_pixel(x, y).0[0] as f32 * gain) as u8])
        });
        let h = Homography::from_rect_to_quad(12.0, 12.0, &q).unwrap();
        let d = decode(
            &shaded,
            &h,
            g.size(),
            &params(),
            &mut DecodeScratch::default(),
        )
        .unwrap();
        assert_eq!(d.bits, g);
        let global = DecodeParams {
            require_quiet_zone: false,
            ..params()
        };
        let r = decode(
            &shaded,
            &h,
            g.size(),
            &global,
            &mut DecodeScratch::default(),
        );
        assert!(
            r.map(|d| d.bits != g).unwrap_or(true),
            "the global midpoint should fail here"
        );
    }

    #[test]
    fn plain_dark_rectangle_is_not_a_marker() {
        let g = BitGrid::filled(GridSize::DEFAULT, false);
        let (img, q) = marker(&g, 6, 20, 230);
        let h = Homography::from_rect_to_quad(12.0, 12.0, &q).unwrap();
        let r = decode(&img, &h, g.size(), &params(), &mut DecodeScratch::default());
        assert_eq!(r, Err(Reject::Uniform));
    }

    #[test]
    fn plane_fit_recovers_a_gradient() {
        let pts: Vec<(f32, f32, f32)> = (0..20)
            .map(|i| {
                let (u, v) = ((i % 5) as f32, (i / 5) as f32);
                (u, v, 10.0 + 2.0 * u - 3.0 * v)
            })
            .collect();
        let p = Plane::fit(&pts);
        assert!((p.at(7.0, 2.0) - (10.0 + 14.0 - 6.0)).abs() < 1e-3);
        assert_eq!(Plane::fit(&[(1.0, 1.0, 5.0)]).at(9.0, 9.0), 5.0);
    }
}

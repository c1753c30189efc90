//! Stage 7: read the cells through the homography and check that it is a marker at all.
//!
//! Each cell is the mean of a small patch around its centre (one pixel, as in the original, is at
//! the mercy of noise and misregistration). Black and white are split at the midpoint of the
//! darkest and brightest cell, so the reading follows the light. Then the quad must look like a
//! marker: every border cell dark and (by default) every quiet-zone cell just outside light; a
//! white sheet (light border) or a television (dark surroundings, smeared cells) fails here. The
//! worst cell's distance from the threshold is the detection's margin.

use image::{ImageBuffer, Luma};

use super::homography::Homography;
use super::sample::bilinear;
use crate::grid::{BitGrid, GridSize};

/// How cells are sampled and judged: the decoding fields of
/// [`DetectorConfig`](super::DetectorConfig), which documents each.
#[derive(Debug, Clone)]
pub struct DecodeParams {
    /// Half-width of the averaged patch at each cell centre, as a fraction of the cell.
    pub patch_half_cells: f32,
    /// Bilinear samples per patch side.
    pub patch_samples: usize,
    /// Least difference between the brightest and darkest cell means, grey levels.
    pub min_contrast: f32,
    /// Least worst-cell margin for a detection to be reported.
    pub min_margin: f32,
    /// Whether a white quiet zone must surround the border (refuses dark rectangles).
    pub require_quiet_zone: bool,
    /// Least number of cells of the rarer colour (refuses plain rectangles and frames).
    pub min_minority_cells: usize,
    /// Fraction of the quiet-zone cells that must be light.
    pub quiet_min_light: f32,
    /// Blurs to try undoing before reading, in cells (0 = as sampled).
    pub deblur_sigmas: Vec<f32>,
    /// Floor on each data cell's certainty under the forward model (`explain`).
    pub min_certainty: f32,
    /// Each data cell's certainty must also reach this many times its spread under the
    /// residual noise (`explain`).
    pub certainty_z: f32,
    /// The most a data cell's patch may vary, over the contrast (`untextured`; 0 = off).
    pub max_cell_spread: f32,
}

impl DecodeParams {
    /// The decoding fields of a detector configuration.
    pub fn from_config(cfg: &super::DetectorConfig) -> Self {
        DecodeParams {
            patch_half_cells: cfg.patch_half_cells,
            patch_samples: cfg.patch_samples,
            min_contrast: cfg.min_contrast,
            min_margin: cfg.min_margin,
            require_quiet_zone: cfg.require_quiet_zone,
            min_minority_cells: cfg.min_minority_cells,
            quiet_min_light: cfg.quiet_min_light,
            deblur_sigmas: cfg.deblur_sigmas.clone(),
            min_certainty: cfg.min_certainty,
            certainty_z: cfg.certainty_z,
            max_cell_spread: cfg.max_cell_spread,
        }
    }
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
    /// A reading was made, but the sampled cells do not rule out some data cell being the other
    /// colour (the forward model of `explain`): not reported as bits.
    Uncertain,
    /// A data cell's middle is not of one grey (`untextured`): the quad lies over a scene
    /// whose light and dark parts do not follow the cell grid.
    Textured,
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
    /// How well the reading explains the sampled cells (`explain`).
    pub certainty: Certainty,
}

/// How well a reading explains the sampled cells under the forward model of `explain`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Certainty {
    /// The least certain data cell's certainty (1: nothing against the reading; 0: the other
    /// colour fits as well).
    pub min: f32,
    /// The least certain data cell's certainty over its spread under the fit's residual noise.
    pub z: f32,
    /// The fit's residual (root mean square) over the contrast.
    pub rms: f32,
}

/// An `n×n` grid of bilinear samples within `±half` (marker units) of a cell centre, placed with
/// the homography's local linear map (one projection per cell instead of `n²`; the patch is a
/// fraction of a cell, over which perspective is linear to far below a pixel).
#[derive(Debug, Clone)]
pub struct Patch {
    offsets: Vec<f32>,
}

impl Patch {
    /// Samples at `n` evenly spaced offsets over `±half` per axis (`n` of 0 counts as 1; 1 samples
    /// the centre only).
    pub fn new(half: f32, n: usize) -> Patch {
        let n = n.max(1);
        let offsets = (0..n)
            .map(|i| {
                if n == 1 {
                    0.0
                } else {
                    -half + 2.0 * half * i as f32 / (n - 1) as f32
                }
            })
            .collect();
        Patch { offsets }
    }

    /// Mean grey level of the patch around marker point `(u, v)`.
    pub fn mean<C: super::Pixels>(
        &self,
        img: &ImageBuffer<Luma<u8>, C>,
        h: &Homography,
        u: f32,
        v: f32,
    ) -> f32 {
        let (p, jx, jy) = h.project_with_jacobian(u, v);
        let mut s = 0.0;
        for &dv in &self.offsets {
            let row = p + jy * dv;
            for &du in &self.offsets {
                let q = row + jx * du;
                s += bilinear(img, q.x, q.y);
            }
        }
        s / (self.offsets.len() * self.offsets.len()) as f32
    }
}

/// Reusable buffers for [`decode`]: the sampled cell grid and its deblurred copies.
#[derive(Debug, Default, Clone)]
pub struct DecodeScratch {
    /// Cell means over the marker, its quiet zone and one ring beyond, row-major.
    grid: Vec<f32>,
    /// Deblurred grid for the blur being tried.
    work: Vec<f32>,
    tmp: Vec<f32>,
    data: Vec<(f32, f32, f32)>,
    border: Vec<(f32, f32, f32)>,
    quiet: Vec<(f32, f32, f32)>,
    /// The tentative data bits of the most certain pass.
    bits: Vec<bool>,
    /// The least certain cell's margin of the most certain pass that reached the cells in the
    /// last [`decode`] (−1 when none did), and the blur (cells) undone for it.
    reached: f32,
    reached_sigma: f32,
}

impl DecodeScratch {
    /// The least certain cell's margin of the most certain reading of the last [`decode`],
    /// whether or not it was accepted (−1 when no reading got as far as the cells).
    pub fn last_reached_margin(&self) -> f32 {
        self.reached
    }

    /// The blur (Gaussian σ in cells) undone for that reading: how blurred the cells of the
    /// last [`decode`] looked.
    pub fn last_reached_blur(&self) -> f32 {
        self.reached_sigma
    }
}

/// A grey level varying linearly over the marker plane, `a + b·u + c·v`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    /// Grey level at the marker's centre.
    pub a: f32,
    /// Change per marker unit along u (columns).
    pub b: f32,
    /// Change per marker unit along v (rows).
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

    /// Sum of squared residuals of the samples about the plane.
    pub fn residual(&self, pts: &[(f32, f32, f32)]) -> f32 {
        pts.iter()
            .map(|&(u, v, m)| (m - self.at(u, v)).powi(2))
            .sum()
    }
}

/// `erf` to about 1e-7 (Abramowitz and Stegun 7.1.26), enough for blur weights.
fn erf(x: f32) -> f32 {
    let t = 1.0 / (1.0 + 0.327_591_1 * x.abs());
    let y = 1.0
        - (((((1.061_405_4 * t - 1.453_152_1) * t) + 1.421_413_8) * t - 0.284_496_74) * t
            + 0.254_829_6)
            * t
            * (-x * x).exp();
    y.copysign(x)
}

/// Weights `(w0, w1)` with which a cell and each of its two neighbours along one axis reach the
/// cell's centre sample under a Gaussian blur of `sigma` cells (normalised so w0 + 2·w1 = 1).
pub fn blur_weights(sigma: f32) -> (f32, f32) {
    if sigma.is_nan() || sigma <= 0.01 {
        return (1.0, 0.0);
    }
    let k = 1.0 / (sigma * std::f32::consts::SQRT_2);
    let c = erf(0.5 * k);
    let n = 0.5 * (erf(1.5 * k) - c);
    let s = c + 2.0 * n;
    (c / s, n / s)
}

/// Undoes a three-tap blur `(w1, w0, w1)` along a strided line of `len` values in place: solves
/// `w1·x[i−1] + w0·x[i] + w1·x[i+1] = y[i]` for the inner values, the two end values staying as
/// given (they are the boundary). Thomas algorithm; `tmp` holds its factors.
fn unblur_line(
    v: &mut [f32],
    start: usize,
    step: usize,
    len: usize,
    w: (f32, f32),
    tmp: &mut [f32],
) {
    let (w0, w1) = w;
    if w1 == 0.0 || len < 3 {
        return;
    }
    let at = |i: usize| start + i * step;
    let n = len - 2;
    // Forward sweep over the inner values 1..=n; the boundaries move to the right-hand side.
    let mut prev_c = 0.0f32;
    let mut prev_d = 0.0f32;
    for k in 0..n {
        let i = k + 1;
        let mut d = v[at(i)];
        if k == 0 {
            d -= w1 * v[at(0)];
        }
        if k == n - 1 {
            d -= w1 * v[at(len - 1)];
        }
        let (a, c) = (
            if k == 0 { 0.0 } else { w1 },
            if k == n - 1 { 0.0 } else { w1 },
        );
        let m = w0 - a * prev_c;
        let ck = c / m;
        let dk = (d - a * prev_d) / m;
        tmp[k] = ck;
        tmp[n + k] = dk;
        prev_c = ck;
        prev_d = dk;
    }
    // Back substitution.
    let mut x = tmp[2 * n - 1];
    v[at(n)] = x;
    for k in (0..n - 1).rev() {
        x = tmp[n + k] - tmp[k] * x;
        v[at(k + 1)] = x;
    }
}

/// Cell layout of the sampled grid: the marker (`w × h` cells, border included), its quiet zone
/// and one ring beyond, so cell `(c, r)` for `c` in `−2 ..= w + 1` sits at `(r + 2)·gw + c + 2`.
#[derive(Debug, Clone, Copy)]
struct Layout {
    w: i32,
    h: i32,
    gw: usize,
    gh: usize,
    /// Image pixels per cell at the marker's centre, along its shorter axis.
    cell_px: f32,
}

/// Smallest cell (pixels, shorter axis) on which some quiet-zone cells may be dark.
const QUIET_SPARE_MIN_CELL_PX: f32 = 3.0;

/// Worst-cell margin past which [`decode`] stops trying further deblurs: every cell is then at
/// least this fraction of half the contrast from the split.
const CERTAIN_MARGIN: f32 = 0.5;

impl Layout {
    fn new(size: GridSize, h: &Homography) -> Layout {
        let (w, hh) = (size.cols as i32 + 2, size.rows as i32 + 2);
        let (_, jx, jy) = h.project_with_jacobian(w as f32 / 2.0, hh as f32 / 2.0);
        Layout {
            w,
            h: hh,
            gw: (w + 4) as usize,
            gh: (hh + 4) as usize,
            cell_px: jx.length().min(jy.length()),
        }
    }
    #[inline]
    fn idx(&self, c: i32, r: i32) -> usize {
        (r + 2) as usize * self.gw + (c + 2) as usize
    }
    fn is_quiet(&self, c: i32, r: i32) -> bool {
        (-1..=self.w).contains(&c)
            && (-1..=self.h).contains(&r)
            && (c == -1 || r == -1 || c == self.w || r == self.h)
    }
    fn is_border(&self, c: i32, r: i32) -> bool {
        (0..self.w).contains(&c)
            && (0..self.h).contains(&r)
            && (c == 0 || r == 0 || c == self.w - 1 || r == self.h - 1)
    }
    /// `(u, v, value)` of every cell for which `keep` holds, within the quiet zone's extent.
    fn collect(&self, g: &[f32], out: &mut Vec<(f32, f32, f32)>, keep: impl Fn(i32, i32) -> bool) {
        out.clear();
        for r in -1..=self.h {
            for c in -1..=self.w {
                if keep(c, r) {
                    out.push((c as f32 + 0.5, r as f32 + 0.5, g[self.idx(c, r)]));
                }
            }
        }
    }
}

/// Samples the border and quiet-zone rings into `s.grid` (cleared and sized for `lay`) and
/// rejects the quad when the quiet zone is not clearly lighter than the border.
fn rings<C: super::Pixels>(
    img: &ImageBuffer<Luma<u8>, C>,
    h: &Homography,
    lay: Layout,
    prm: &DecodeParams,
    s: &mut DecodeScratch,
) -> Result<(), Reject> {
    s.grid.clear();
    s.grid.resize(lay.gw * lay.gh, 0.0);
    let patch = Patch::new(prm.patch_half_cells, prm.patch_samples);
    let (w, hgt) = (lay.w, lay.h);
    let ring_lo = if prm.require_quiet_zone { -1 } else { 0 };
    for r in ring_lo..hgt - ring_lo {
        for c in ring_lo..w - ring_lo {
            if lay.is_border(c, r) || lay.is_quiet(c, r) {
                s.grid[lay.idx(c, r)] = patch.mean(img, h, c as f32 + 0.5, r as f32 + 0.5);
            }
        }
    }
    if prm.require_quiet_zone {
        let (cu, cv) = (w as f32 / 2.0, hgt as f32 / 2.0);
        lay.collect(&s.grid, &mut s.border, |c, r| lay.is_border(c, r));
        lay.collect(&s.grid, &mut s.quiet, |c, r| lay.is_quiet(c, r));
        let raw_contrast = Plane::fit(&s.quiet).at(cu, cv) - Plane::fit(&s.border).at(cu, cv);
        if raw_contrast.is_nan() || raw_contrast < 0.5 * prm.min_contrast.max(1e-3) {
            return Err(if raw_contrast <= -prm.min_contrast {
                Reject::BorderNotDark
            } else {
                Reject::LowContrast
            });
        }
    }
    Ok(())
}

/// The first test of [`decode`] alone: whether the quiet-zone ring of the quad is clearly
/// lighter than its border ring (a cheap look at a rough quad before it is refined).
pub fn rings_pass<C: super::Pixels>(
    img: &ImageBuffer<Luma<u8>, C>,
    h: &Homography,
    size: GridSize,
    prm: &DecodeParams,
    s: &mut DecodeScratch,
) -> bool {
    let lay = Layout::new(size, h);
    if rings(img, h, lay, prm, s).is_err() {
        return false;
    }
    if !prm.require_quiet_zone {
        return true;
    }
    // Most cells of each ring on its side of the split (a rough quad's corners may be a pixel
    // or two off, so not all).
    let (dark, light) = (Plane::fit(&s.border), Plane::fit(&s.quiet));
    let mid = |u: f32, v: f32| 0.5 * (dark.at(u, v) + light.at(u, v));
    let dark_ok = s.border.iter().filter(|e| e.2 < mid(e.0, e.1)).count();
    let light_ok = s.quiet.iter().filter(|e| e.2 > mid(e.0, e.1)).count();
    dark_ok as f32 >= ROUGH_RING_AGREE * s.border.len() as f32
        && light_ok as f32 >= ROUGH_RING_AGREE * s.quiet.len() as f32
}

/// How well a homography puts the border ring on dark and the quiet-zone ring on light: the
/// quiet ring's mean minus the border ring's, less both rings' standard deviations (grey levels).
/// Corners a fraction of a cell off move some border cells onto the light and some quiet cells
/// onto the dark, which lowers it; a symmetric blur does not move its maximum.
pub fn ring_score<C: super::Pixels>(
    img: &ImageBuffer<Luma<u8>, C>,
    h: &Homography,
    size: GridSize,
    prm: &DecodeParams,
) -> f32 {
    let lay = Layout::new(size, h);
    let patch = Patch::new(prm.patch_half_cells, prm.patch_samples);
    let (mut sb, mut sbb, mut nb, mut sq, mut sqq, mut nq) = (0f32, 0f32, 0f32, 0f32, 0f32, 0f32);
    for r in -1..=lay.h {
        for c in -1..=lay.w {
            let border = lay.is_border(c, r);
            if !border && !lay.is_quiet(c, r) {
                continue;
            }
            let v = patch.mean(img, h, c as f32 + 0.5, r as f32 + 0.5);
            if border {
                (sb, sbb, nb) = (sb + v, sbb + v * v, nb + 1.0);
            } else {
                (sq, sqq, nq) = (sq + v, sqq + v * v, nq + 1.0);
            }
        }
    }
    let (mb, mq) = (sb / nb.max(1.0), sq / nq.max(1.0));
    let sd = |s2: f32, m: f32, n: f32| (s2 / n.max(1.0) - m * m).max(0.0).sqrt();
    mq - mb - sd(sbb, mb, nb) - sd(sqq, mq, nq)
}

/// Fraction of a rough quad's border cells that must be darker, and of its quiet-zone cells
/// lighter, than the midpoint of the two rings ([`rings_pass`]).
const ROUGH_RING_AGREE: f32 = 0.8;

/// Reads a `size` grid from a homography that maps `[0, cols+2] × [0, rows+2]` (border included)
/// onto the quad.
///
/// Every cell of the marker, of its quiet zone and of one ring beyond is sampled (the mean of a
/// small patch at its centre). A blurred camera mixes neighbouring cells, which for small markers
/// is what makes a lone white cell read grey; so the mixing is undone before reading: for each
/// blur in `deblur_sigmas` (cells, `0` = as sampled) the grid is deconvolved by a separable
/// three-tap Gaussian (exactly, with the outer ring as boundary) and read, and the reading whose
/// least certain cell is most certain wins.
///
/// The black/white split is the midpoint of the darkest and brightest cells, made local:
/// the dark level is a plane fitted to the border cells and the light level a plane fitted to the
/// quiet-zone cells, so a shadow across the marker does not move the split. Without the quiet
/// zone (`require_quiet_zone = false`) the global midpoint of the darkest and brightest cell is
/// used and nothing is deblurred.
pub fn decode<C: super::Pixels>(
    img: &ImageBuffer<Luma<u8>, C>,
    h: &Homography,
    size: GridSize,
    prm: &DecodeParams,
    s: &mut DecodeScratch,
) -> Result<Decoded, Reject> {
    let lay = Layout::new(size, h);
    let (gw, gh) = (lay.gw, lay.gh);
    s.reached = -1.0;
    s.reached_sigma = 0.0;
    let patch = Patch::new(prm.patch_half_cells, prm.patch_samples);
    let sample = |g: &mut [f32], c: i32, r: i32| {
        g[lay.idx(c, r)] = patch.mean(img, h, c as f32 + 0.5, r as f32 + 0.5);
    };
    // The rings first (border, quiet zone): most non-markers fail there, before any data cell.
    rings(img, h, lay, prm, s)?;
    let (w, hgt) = (lay.w, lay.h);
    // The data cells, and (for deblurring) the ring beyond the quiet zone.
    for r in 1..hgt - 1 {
        for c in 1..w - 1 {
            sample(&mut s.grid, c, r);
        }
    }
    if !prm.require_quiet_zone {
        let DecodeScratch {
            grid,
            data,
            border,
            quiet,
            ..
        } = s;
        let cells = Cells {
            data,
            border,
            quiet,
        };
        return judge(grid, lay, size, prm, false, cells).0;
    }
    for r in -2..hgt + 2 {
        for c in -2..w + 2 {
            if r == -2 || c == -2 || r == hgt + 1 || c == w + 1 {
                sample(&mut s.grid, c, r);
            }
        }
    }
    s.tmp.resize(2 * gw.max(gh), 0.0);
    let mut best: Result<Decoded, Reject> = Err(Reject::LowContrast);
    let sigmas: &[f32] = if prm.deblur_sigmas.is_empty() {
        &[0.0]
    } else {
        &prm.deblur_sigmas
    };
    // The tentative reading of the most certain pass that got as far as the cells, for the
    // anisotropic second look below.
    let mut tentative: Option<(f32, Plane, Plane)> = None;
    for &sigma in sigmas {
        let wt = blur_weights(sigma);
        unblur_grid(&s.grid, &mut s.work, lay, (wt, wt), &mut s.tmp);
        let (r, reached) = judge(
            &s.work,
            lay,
            size,
            prm,
            true,
            cells_of(&mut s.data, &mut s.border, &mut s.quiet),
        );
        if let Some((m, d, l)) = reached {
            if tentative.is_none_or(|t| m > t.0) {
                tentative = Some((m, d, l));
                s.reached = m;
                s.reached_sigma = sigma;
                s.bits.clear();
                s.bits.extend(
                    s.data
                        .iter()
                        .map(|e| e.2 > 0.5 * (d.at(e.0, e.1) + l.at(e.0, e.1))),
                );
            }
        }
        best = better(best, r);
        // A reading whose least certain cell is this far from the split is settled (a marker,
        // or cells all of one colour): deblurring sharpens it further but does not change a bit.
        if reached.is_some_and(|(m, _, _)| m >= CERTAIN_MARGIN) {
            return confirm(best, lay, prm, s)
                .and_then(|d| untextured(img, h, lay, &patch, prm, d));
        }
    }
    // Blur differs along the marker's two axes (motion, astigmatism, a tilt): with the
    // tentative bits every cell's colour is known, so the pair of blurs that best predicts the
    // sampled grid can be found, undone, and the cells read once more.
    if let (Err(Reject::LowMargin), Some((_, dark, light))) = (&best, tentative) {
        if let Some((su, sv)) =
            fit_axis_blurs(&s.grid, lay, &s.bits, dark, light, sigmas, &mut s.work)
        {
            if su != sv {
                let (wu, wv) = (blur_weights(su), blur_weights(sv));
                unblur_grid(&s.grid, &mut s.work, lay, (wu, wv), &mut s.tmp);
                let cells = cells_of(&mut s.data, &mut s.border, &mut s.quiet);
                let (r, _) = judge(&s.work, lay, size, prm, true, cells);
                best = better(best, r);
            }
        }
    }
    confirm(best, lay, prm, s).and_then(|d| untextured(img, h, lay, &patch, prm, d))
}

/// Cells smaller than this (px, along either axis) are not judged by `untextured`: their
/// patch's samples are a pixel or less apart and take in the neighbours' blur, so a correct
/// reading's spread says nothing (on the real photos it reaches 0.88 at 1.4 px per cell).
const TEXTURE_MIN_CELL_PX: f32 = 4.0;

/// A reading is kept only when every data cell's middle is of one grey: the largest difference
/// between two samples of a cell's patch, over the marker's contrast, is at most
/// `max_cell_spread`. A marker's cell is uniform away from its edges; a dark square that holds
/// a small card, or a light shape whose edges cross the cells, can pass every test on cell means
/// (rings, margin, the forward model) and fails this one. Runs only on a reading about to be
/// reported, and only where the cells are large enough to judge.
fn untextured<C: super::Pixels>(
    img: &ImageBuffer<Luma<u8>, C>,
    h: &Homography,
    lay: Layout,
    patch: &Patch,
    prm: &DecodeParams,
    d: Decoded,
) -> Result<Decoded, Reject> {
    if prm.max_cell_spread <= 0.0 {
        return Ok(d);
    }
    let limit = prm.max_cell_spread * (d.contrast * 255.0).max(1.0);
    for r in 1..lay.h - 1 {
        for c in 1..lay.w - 1 {
            let (p, jx, jy) = h.project_with_jacobian(c as f32 + 0.5, r as f32 + 0.5);
            if jx.length().min(jy.length()) < TEXTURE_MIN_CELL_PX {
                return Ok(d);
            }
            let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
            for &dv in &patch.offsets {
                let row = p + jy * dv;
                for &du in &patch.offsets {
                    let q = row + jx * du;
                    let v = bilinear(img, q.x, q.y);
                    lo = lo.min(v);
                    hi = hi.max(v);
                }
            }
            if hi - lo > limit {
                return Err(Reject::Textured);
            }
        }
    }
    Ok(d)
}

/// A reading is reported only when the sampled cells rule out every single flipped bit: under
/// the forward model of `explain`, every data cell's certainty reaches `min_certainty` and
/// `certainty_z` times its spread under the fit's residual noise. Otherwise it is
/// [`Reject::Uncertain`]: the deblurring picks the reading whose least certain cell is most
/// certain among several blurs, so a misregistered or badly blurred marker can reach
/// `min_margin` with a cell of the wrong colour; the forward model, fitted to the cells as
/// sampled, cannot explain that cell.
fn confirm(
    best: Result<Decoded, Reject>,
    lay: Layout,
    prm: &DecodeParams,
    s: &mut DecodeScratch,
) -> Result<Decoded, Reject> {
    let Ok(mut d) = best else {
        return best;
    };
    let DecodeScratch {
        grid, tmp, bits, ..
    } = s;
    // The template of the reading: its data bits in the order `judge` collects them.
    bits.clear();
    for r in 1..lay.h - 1 {
        for c in 1..lay.w - 1 {
            bits.push(d.bits.get((r - 1) as usize, (c - 1) as usize));
        }
    }
    let fit = explain(grid, lay, bits, prm, tmp);
    match fit {
        Some(c) => {
            d.certainty = c;
            if c.min >= prm.min_certainty && c.z >= prm.certainty_z {
                Ok(d)
            } else {
                Err(Reject::Uncertain)
            }
        }
        None => Err(Reject::Uncertain),
    }
}

/// Whether the reading `bits` (with a black border and a white quiet zone) explains the
/// sampled `grid` well enough that no single data cell could be the other colour.
///
/// The forward model: the reading's template (0 black, 1 white; the outer ring as sampled,
/// scaled between the border's and the quiet zone's means) seen through a 3×3 kernel over the
/// cells that is fitted, not assumed (its nine weights take in defocus, motion along any
/// direction, and the shift that corners a fraction of a cell off give the samples), plus an
/// offset that varies linearly over the marker and a gain on the cell's own weight that does too
/// (a shadow): fourteen parameters, fitted by least squares to every cell of the quiet zone and
/// the marker. Flipping data cell `j` changes the prediction of the cells around it by the
/// kernel's weights; the fit gets worse by `Δ = ‖k‖² − 2δ⟨r, k⟩` (`r` the residuals, `δ` the
/// flip's sign). The cell's certainty is `Δ / ‖k‖²`: 1 when the residuals say nothing about it,
/// 0 when the other colour would fit as well, negative when it would fit better. Its spread
/// under residual noise of σ is `2σ / ‖k‖`. `None` when the fit is degenerate (no contrast, a
/// singular system, a kernel that darkens white).
fn explain(
    grid: &[f32],
    lay: Layout,
    bits: &[bool],
    prm: &DecodeParams,
    tmp: &mut Vec<f32>,
) -> Option<Certainty> {
    const P: usize = 14;
    let (gw, gh) = (lay.gw, lay.gh);
    let (w, h) = (lay.w, lay.h);
    // The template in `tmp`.
    tmp.clear();
    tmp.resize(gw * gh, 0.0);
    let (mut dk, mut nd, mut lt, mut nl) = (0f32, 0f32, 0f32, 0f32);
    for r in -1..=h {
        for c in -1..=w {
            let v = grid[lay.idx(c, r)];
            if lay.is_border(c, r) {
                dk += v;
                nd += 1.0;
            } else if lay.is_quiet(c, r) {
                lt += v;
                nl += 1.0;
            }
        }
    }
    let (dk, lt) = (dk / nd.max(1.0), lt / nl.max(1.0));
    if lt - dk < 1.0 {
        return None;
    }
    let mut k = 0;
    for r in -2..h + 2 {
        for c in -2..w + 2 {
            let i = lay.idx(c, r);
            tmp[i] = if r == -2 || c == -2 || r == h + 1 || c == w + 1 {
                ((grid[i] - dk) / (lt - dk)).clamp(0.0, 1.0)
            } else if lay.is_quiet(c, r) {
                1.0
            } else if lay.is_border(c, r) {
                0.0
            } else {
                let b = bits.get(k).copied().unwrap_or(false);
                k += 1;
                b as u8 as f32
            };
        }
    }
    let t = |c: i32, r: i32| tmp[lay.idx(c, r)] as f64;
    // u and v centred and scaled to about ±1.
    let (cu, cv) = (w as f64 / 2.0, h as f64 / 2.0);
    let scale = 2.0 / (w.max(h) as f64 + 2.0);
    let uv = |c: i32, r: i32| ((c as f64 + 0.5 - cu) * scale, (r as f64 + 0.5 - cv) * scale);
    // Features: the offset plane, the nine cells of the 3×3 neighbourhood (the kernel, in
    // row-major order of the offset), and the cell's own value times u and v (the shading).
    let feats = |c: i32, r: i32| -> [f64; P] {
        let (u, v) = uv(c, r);
        let t0 = t(c, r);
        let mut f = [0f64; P];
        f[0] = 1.0;
        f[1] = u;
        f[2] = v;
        for dr in -1..=1 {
            for dc in -1..=1 {
                f[(3 + (dr + 1) * 3 + (dc + 1)) as usize] = t(c + dc, r + dr);
            }
        }
        f[12] = u * t0;
        f[13] = v * t0;
        f
    };
    // Normal equations (row-major, both triangles).
    let mut ata = [0f64; P * P];
    let mut beta = [0f64; P];
    let mut n = 0usize;
    for r in -1..=h {
        for c in -1..=w {
            let f = feats(c, r);
            let g = grid[lay.idx(c, r)] as f64;
            for (a, (&fa, row)) in f.iter().zip(ata.chunks_exact_mut(P)).enumerate() {
                beta[a] += fa * g;
                for (x, &fb) in row.iter_mut().zip(&f) {
                    *x += fa * fb;
                }
            }
            n += 1;
        }
    }
    if !super::lsq::cholesky_solve(&mut ata, &mut beta, P) {
        return None;
    }
    // The weight of offset (dc, dr), the cell's own with its shading at (c, r).
    let kern = |dc: i32, dr: i32, c: i32, r: i32| -> f32 {
        let k = beta[(3 + (dr + 1) * 3 + (dc + 1)) as usize];
        if (dc, dr) == (0, 0) {
            let (u, v) = uv(c, r);
            (k + beta[12] * u + beta[13] * v) as f32
        } else {
            k as f32
        }
    };
    if [(0, 0), (w - 1, 0), (0, h - 1), (w - 1, h - 1)]
        .iter()
        .any(|&(c, r)| kern(0, 0, c, r) <= 0.0)
    {
        return None;
    }
    // Residuals and their spread; the quiet cells allowed to be dark (as in `judge`) are left
    // out of it.
    let spare = if lay.cell_px >= QUIET_SPARE_MIN_CELL_PX {
        ((1.0 - prm.quiet_min_light.clamp(0.0, 1.0)) * (2 * (w + h) + 4) as f32) as usize
    } else {
        0
    };
    let mut res = vec![0f32; gw * gh];
    let mut quiet_r: Vec<f32> = Vec::with_capacity(2 * (w + h) as usize + 4);
    let mut ss = 0f64;
    for r in -1..=h {
        for c in -1..=w {
            let i = lay.idx(c, r);
            let f = feats(c, r);
            let pred: f64 = (0..P).map(|a| beta[a] * f[a]).sum();
            let e = grid[i] - pred as f32;
            res[i] = e;
            if lay.is_quiet(c, r) {
                quiet_r.push(e * e);
            } else {
                ss += (e * e) as f64;
            }
        }
    }
    quiet_r.sort_by(f32::total_cmp);
    let kept = quiet_r.len().saturating_sub(spare);
    ss += quiet_r[..kept].iter().map(|&v| v as f64).sum::<f64>();
    let dof = (n - (quiet_r.len() - kept)).saturating_sub(P).max(1);
    let sigma = (ss / dof as f64).sqrt() as f32;
    // The contrast: what a white cell adds to its own level at the centre, with its neighbours'.
    let full =
        (3..12).map(|k| beta[k] as f32).sum::<f32>() - beta[7] as f32 + kern(0, 0, w / 2, h / 2);
    let mut cert = Certainty {
        min: f32::INFINITY,
        z: f32::INFINITY,
        rms: sigma / full.max(1e-3),
    };
    let mut j = 0;
    for r in 1..h - 1 {
        for c in 1..w - 1 {
            let white = bits.get(j).copied().unwrap_or(false);
            j += 1;
            let delta = if white { -1.0 } else { 1.0 };
            let (mut num, mut den) = (0f32, 0f32);
            // Flipping the cell changes the prediction of cell (c, r) − offset by the offset's
            // weight.
            for dr in -1..=1 {
                for dc in -1..=1 {
                    let (ci, ri) = (c - dc, r - dr);
                    let sk = kern(dc, dr, ci, ri);
                    num += sk * res[lay.idx(ci, ri)];
                    den += sk * sk;
                }
            }
            let den = den.max(1e-6);
            let certainty = 1.0 - 2.0 * delta * num / den;
            cert.min = cert.min.min(certainty);
            cert.z = cert.z.min(certainty * den.sqrt() / (2.0 * sigma.max(1e-3)));
        }
    }
    Some(cert)
}

/// The data, border and quiet-zone buffers, for [`judge`].
fn cells_of<'a>(
    data: &'a mut Vec<(f32, f32, f32)>,
    border: &'a mut Vec<(f32, f32, f32)>,
    quiet: &'a mut Vec<(f32, f32, f32)>,
) -> Cells<'a> {
    Cells {
        data,
        border,
        quiet,
    }
}

/// The better of two readings: a success over a failure, the higher margin of two successes,
/// and of two failures the one that got further.
fn better(a: Result<Decoded, Reject>, b: Result<Decoded, Reject>) -> Result<Decoded, Reject> {
    match (a, b) {
        (Ok(a), Ok(b)) => Ok(if b.margin > a.margin { b } else { a }),
        (Ok(a), Err(_)) => Ok(a),
        (Err(_), Ok(b)) => Ok(b),
        (Err(a), Err(b)) => Err(if b.stage() > a.stage() { b } else { a }),
    }
}

/// `grid` deblurred into `out`: rows by the three-tap blur `w.0` (along the marker's x), then
/// columns by `w.1`, the outer ring as boundary.
fn unblur_grid(
    grid: &[f32],
    out: &mut Vec<f32>,
    lay: Layout,
    w: ((f32, f32), (f32, f32)),
    tmp: &mut [f32],
) {
    let (gw, gh) = (lay.gw, lay.gh);
    out.clear();
    out.extend_from_slice(grid);
    if w.0 .1 > 0.0 {
        for r in 0..gh {
            unblur_line(out, r * gw, 1, gw, w.0, tmp);
        }
    }
    if w.1 .1 > 0.0 {
        for c in 1..gw - 1 {
            unblur_line(out, c, gw, gh, w.1, tmp);
        }
    }
}

/// The blurs along x and y (from `sigmas`) under which the tentative reading (data `bits`,
/// black border, white quiet zone, the outer ring as sampled) best predicts the sampled grid,
/// each candidate's grey levels fitted by least squares. `None` when nothing fits.
fn fit_axis_blurs(
    grid: &[f32],
    lay: Layout,
    bits: &[bool],
    dark: Plane,
    light: Plane,
    sigmas: &[f32],
    work: &mut Vec<f32>,
) -> Option<(f32, f32)> {
    let (gw, gh) = (lay.gw, lay.gh);
    let (w, h) = (lay.w, lay.h);
    // The template: 0 black, 1 white; the outer ring from its samples, normalised and clamped.
    let mut t = vec![0f32; gw * gh];
    let mut k = 0;
    for r in -2..h + 2 {
        for c in -2..w + 2 {
            let i = lay.idx(c, r);
            t[i] = if r == -2 || c == -2 || r == h + 1 || c == w + 1 {
                let (u, v) = (c as f32 + 0.5, r as f32 + 0.5);
                let (d, l) = (dark.at(u, v), light.at(u, v));
                ((grid[i] - d) / (l - d).max(1e-3)).clamp(0.0, 1.0)
            } else if lay.is_quiet(c, r) {
                1.0
            } else if lay.is_border(c, r) {
                0.0
            } else {
                let b = bits.get(k).copied().unwrap_or(false);
                k += 1;
                b as u8 as f32
            };
        }
    }
    let mut best: Option<(f32, f32, f32)> = None;
    for &su in sigmas {
        for &sv in sigmas {
            let (wu, wv) = (blur_weights(su), blur_weights(sv));
            // Blur the template along x then y.
            work.clear();
            work.extend_from_slice(&t);
            for (out, src) in work.chunks_exact_mut(gw).zip(t.chunks_exact(gw)) {
                for (c, o) in out.iter_mut().enumerate().take(gw - 1).skip(1) {
                    *o = wu.1 * (src[c - 1] + src[c + 1]) + wu.0 * src[c];
                }
            }
            let xb = work.clone();
            for c in 1..gw - 1 {
                for r in 1..gh - 1 {
                    let i = r * gw + c;
                    work[i] = wv.1 * (xb[i - gw] + xb[i + gw]) + wv.0 * xb[i];
                }
            }
            // Least-squares grey levels a + b·p over the quiet zone and everything inside.
            let (mut n, mut sp, mut sg, mut spp, mut spg, mut sgg) =
                (0f64, 0f64, 0f64, 0f64, 0f64, 0f64);
            for r in -1..=h {
                for c in -1..=w {
                    let i = lay.idx(c, r);
                    let (p, g) = (work[i] as f64, grid[i] as f64);
                    n += 1.0;
                    sp += p;
                    sg += g;
                    spp += p * p;
                    spg += p * g;
                    sgg += g * g;
                }
            }
            let var_p = spp - sp * sp / n;
            if var_p <= 1e-9 {
                continue;
            }
            let cov = spg - sp * sg / n;
            let res = (sgg - sg * sg / n - cov * cov / var_p) as f32;
            if cov > 0.0 && best.is_none_or(|b| res < b.0) {
                best = Some((res, su, sv));
            }
        }
    }
    best.map(|b| (b.1, b.2))
}

/// How far [`judge`] got: the margin and the dark and light levels, once it reached the cells.
type Reached = Option<(f32, Plane, Plane)>;

/// The cell buffers [`judge`] fills.
struct Cells<'a> {
    data: &'a mut Vec<(f32, f32, f32)>,
    border: &'a mut Vec<(f32, f32, f32)>,
    quiet: &'a mut Vec<(f32, f32, f32)>,
}

impl Reject {
    /// How far decoding got before this rejection (for reporting the most telling one).
    fn stage(self) -> u8 {
        match self {
            Reject::Degenerate => 0,
            Reject::LowContrast => 1,
            Reject::BorderNotDark => 2,
            Reject::QuietZoneNotLight => 3,
            Reject::LowMargin => 4,
            Reject::Uniform => 5,
            Reject::Uncertain => 6,
            Reject::Textured => 7,
        }
    }
}

/// Reads the cells of one (possibly deblurred) grid and checks that it is a marker.
///
/// Besides the outcome, when the cells were reached: the margin and the dark and light levels
/// (the data cells are then in `cells.data`).
fn judge(
    g: &[f32],
    lay: Layout,
    size: GridSize,
    prm: &DecodeParams,
    quiet_zone: bool,
    cells: Cells<'_>,
) -> (Result<Decoded, Reject>, Reached) {
    let Cells {
        data,
        border,
        quiet,
    } = cells;
    let (w, hgt) = (lay.w, lay.h);
    let (cu, cv) = (w as f32 / 2.0, hgt as f32 / 2.0);
    lay.collect(g, border, |c, r| lay.is_border(c, r));
    lay.collect(g, data, |c, r| c >= 1 && r >= 1 && c < w - 1 && r < hgt - 1);
    let min = |v: &[(f32, f32, f32)]| v.iter().map(|p| p.2).fold(f32::INFINITY, f32::min);
    let max = |v: &[(f32, f32, f32)]| v.iter().map(|p| p.2).fold(f32::NEG_INFINITY, f32::max);
    // Quiet-zone cells allowed to be dark: a marker at the edge of a box or a sheet, or partly
    // shadowed, keeps most of its white ring but not all of it. Not on markers of under
    // `QUIET_SPARE_MIN_CELL_PX` per cell, where a dark quiet cell more likely means corners a
    // fraction of a cell off than a white ring cut short.
    let spare = if lay.cell_px >= QUIET_SPARE_MIN_CELL_PX {
        ((1.0 - prm.quiet_min_light.clamp(0.0, 1.0)) * (2 * (w + hgt) + 4) as f32) as usize
    } else {
        0
    };
    let (dark, light) = if quiet_zone {
        lay.collect(g, quiet, |c, r| lay.is_quiet(c, r));
        let mut light = Plane::fit(quiet);
        if spare > 0 {
            // Fit again without the cells furthest below the first fit.
            quiet.sort_by(|a, b| (a.2 - light.at(a.0, a.1)).total_cmp(&(b.2 - light.at(b.0, b.1))));
            light = Plane::fit(&quiet[spare..]);
        }
        (Plane::fit(border), light)
    } else {
        quiet.clear();
        let flat = |a: f32| Plane { a, b: 0.0, c: 0.0 };
        (flat(min(data).min(min(border))), flat(max(data)))
    };
    let contrast = light.at(cu, cv) - dark.at(cu, cv);
    if contrast.is_nan() || contrast < prm.min_contrast.max(1e-3) {
        // A "border" as light as what surrounds it is the white-sheet case.
        return (
            Err(if contrast <= -prm.min_contrast {
                Reject::BorderNotDark
            } else {
                Reject::LowContrast
            }),
            None,
        );
    }
    // Signed certainty of one cell: +1 at the light level, −1 at the dark level.
    let score = |&(u, v, m): &(f32, f32, f32)| {
        let (d, l) = (dark.at(u, v), light.at(u, v));
        let half = (0.5 * (l - d)).max(0.25 * contrast);
        (m - 0.5 * (d + l)) / half
    };
    let mut margin = 1.0f32;
    for e in border.iter() {
        let z = score(e);
        if z >= 0.0 {
            return (Err(Reject::BorderNotDark), None);
        }
        margin = margin.min(-z);
    }
    let mut spent = 0;
    for e in quiet.iter() {
        let z = score(e);
        if z <= prm.min_margin && spent < spare {
            spent += 1;
            continue;
        }
        if z <= 0.0 {
            return (Err(Reject::QuietZoneNotLight), None);
        }
        margin = margin.min(z);
    }
    let mut bits = Vec::with_capacity(data.len());
    for e in data.iter() {
        let z = score(e);
        margin = margin.min(z.abs());
        bits.push(z > 0.0);
    }
    let reached = Some((margin, dark, light));
    if margin < prm.min_margin {
        return (Err(Reject::LowMargin), reached);
    }
    let white = bits.iter().filter(|&&b| b).count();
    if white.min(bits.len() - white) < prm.min_minority_cells {
        return (Err(Reject::Uniform), reached);
    }
    let bits = BitGrid::new(size, bits).expect("data vector has rows×cols cells");
    let thr = 0.5 * (dark.at(cu, cv) + light.at(cu, cv));
    (
        Ok(Decoded {
            bits,
            margin,
            contrast: contrast / 255.0,
            threshold: thr,
            certainty: Certainty::default(),
        }),
        reached,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec2;
    use image::GrayImage;

    fn params() -> DecodeParams {
        DecodeParams {
            patch_half_cells: 0.25,
            patch_samples: 3,
            min_contrast: 20.0,
            min_margin: 0.25,
            require_quiet_zone: true,
            min_minority_cells: 1,
            quiet_min_light: 1.0,
            deblur_sigmas: vec![0.0],
            min_certainty: 0.3,
            certainty_z: 1.0,
            max_cell_spread: 1.0,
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
    fn unblurring_inverts_the_three_tap_blur_exactly() {
        let (w0, w1) = blur_weights(0.45);
        assert!((w0 + 2.0 * w1 - 1.0).abs() < 1e-6 && w1 > 0.1 && w0 > 2.0 * w1);
        assert_eq!(blur_weights(0.0), (1.0, 0.0));
        assert!((erf(0.5) - 0.520_499_9).abs() < 1e-6 && (erf(-2.0) + 0.995_322_3).abs() < 1e-6);
        let truth: Vec<f32> = (0..12).map(|i| ((i * 7 + 3) % 5) as f32 * 40.0).collect();
        let mut v = truth.clone();
        for i in 1..11 {
            v[i] = w1 * truth[i - 1] + w0 * truth[i] + w1 * truth[i + 1];
        }
        let mut tmp = vec![0.0; 24];
        unblur_line(&mut v, 0, 1, 12, (w0, w1), &mut tmp);
        for (a, b) in v.iter().zip(&truth) {
            assert!((a - b).abs() < 1e-3, "{v:?} vs {truth:?}");
        }
    }

    #[test]
    fn a_blurred_small_marker_reads_once_the_blur_is_undone() {
        // 3 px per cell, Gaussian blur of 0.5 cells: lone white cells read grey as sampled.
        let g = sample_grid(6, 6);
        let (img, q) = marker(&g, 3, 20, 230);
        let mut f: Vec<f32> = img.as_raw().iter().map(|&v| v as f32).collect();
        crate::render::effects::gaussian_blur(
            &mut f,
            img.width() as usize,
            img.height() as usize,
            1.5,
        );
        let blurred = GrayImage::from_raw(
            img.width(),
            img.height(),
            crate::render::effects::quantize(&f),
        )
        .unwrap();
        let h = Homography::from_rect_to_quad(8.0, 8.0, &q).unwrap();
        let plain = decode(
            &blurred,
            &h,
            g.size(),
            &params(),
            &mut DecodeScratch::default(),
        );
        let deblur = DecodeParams {
            deblur_sigmas: vec![0.0, 0.25, 0.35, 0.45, 0.55, 0.65],
            ..params()
        };
        let d = decode(
            &blurred,
            &h,
            g.size(),
            &deblur,
            &mut DecodeScratch::default(),
        )
        .unwrap();
        assert_eq!(d.bits, g);
        assert!(plain.map_or(true, |p| p.margin < d.margin));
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

    /// A blurred, noisy marker of random bits at `px` per cell (2-cell quiet zone), as in
    /// [`marker`].
    fn blurred_marker(g: &BitGrid, px: u32, blur: f32, seed: u64) -> (GrayImage, [Vec2; 4]) {
        let (img, q) = marker(g, px, 30, 220);
        let (w, h) = (img.width() as usize, img.height() as usize);
        let mut f: Vec<f32> = img.as_raw().iter().map(|&v| v as f32).collect();
        crate::render::effects::gaussian_blur(&mut f, w, h, blur);
        crate::render::effects::add_noise(&mut f, 3.0, seed);
        let img = GrayImage::from_raw(w as u32, h as u32, crate::render::effects::quantize(&f));
        (img.unwrap(), q)
    }

    #[test]
    fn a_reading_the_cells_cannot_explain_is_not_reported() {
        // Misregistered corners (each moved up to 0.4 cell) on blurred markers: deblurring and
        // a margin alone let some readings through with a cell of the wrong colour; the forward
        // model does not.
        let size = GridSize::new(6, 6).unwrap();
        let deblur = vec![0.0, 0.25, 0.35, 0.45, 0.55, 0.65];
        let old = DecodeParams {
            deblur_sigmas: deblur.clone(),
            min_margin: 0.25,
            min_certainty: 0.0,
            certainty_z: 0.0,
            ..params()
        };
        let new = DecodeParams {
            deblur_sigmas: deblur,
            min_margin: 0.3,
            ..params()
        };
        let mut rng = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            (rng >> 11) as f32 / (1u64 << 53) as f32
        };
        let (mut old_wrong, mut new_wrong, mut new_read, mut tries) = (0, 0, 0, 0);
        for seed in 0..60u64 {
            let bits: Vec<bool> = (0..36).map(|_| next() < 0.5).collect();
            let g = BitGrid::new(size, bits).unwrap();
            let px = 4 + (seed % 3) as u32;
            let (img, q) = blurred_marker(&g, px, 0.4 * px as f32, seed);
            for _ in 0..8 {
                let cell = px as f32;
                let qj = q.map(|p| p + Vec2::new(next() - 0.5, next() - 0.5) * 0.8 * cell);
                let Some(h) = Homography::from_rect_to_quad(8.0, 8.0, &qj) else {
                    continue;
                };
                tries += 1;
                let read = |prm: &DecodeParams| {
                    decode(&img, &h, size, prm, &mut DecodeScratch::default())
                        .ok()
                        .map(|d| d.bits == g)
                };
                old_wrong += (read(&old) == Some(false)) as usize;
                match read(&new) {
                    Some(true) => new_read += 1,
                    Some(false) => new_wrong += 1,
                    None => {}
                }
            }
        }
        assert_eq!(tries, 480);
        assert!(
            old_wrong > 0,
            "the displaced corners should mislead the old test"
        );
        assert_eq!(
            new_wrong, 0,
            "{new_wrong} wrong readings reported ({old_wrong} before)"
        );
        assert!(
            new_read > 100,
            "only {new_read} of {tries} displaced readings kept"
        );
        // Every undisplaced marker still reads.
        for seed in 0..20u64 {
            let bits: Vec<bool> = (0..36).map(|_| next() < 0.5).collect();
            let g = BitGrid::new(size, bits).unwrap();
            let px = 4 + (seed % 3) as u32;
            let (img, q) = blurred_marker(&g, px, 0.4 * px as f32, seed);
            let h = Homography::from_rect_to_quad(8.0, 8.0, &q).unwrap();
            let d = decode(&img, &h, size, &new, &mut DecodeScratch::default());
            assert_eq!(d.map(|d| d.bits), Ok(g), "seed {seed}");
        }
    }
}

//! Stage 7: read the cells through the homography and check that it is a marker at all.
//!
//! Each cell is the mean of a small patch around its centre (one pixel, as in the original, is at
//! the mercy of noise and misregistration). Black and white are split at the midpoint of the
//! darkest and brightest cell, so the reading follows the light. Then the quad must look like a
//! marker: every border cell dark and (by default) every quiet-zone cell just outside light; a
//! white sheet (light border) or a television (dark surroundings, smeared cells) fails here. The
//! worst cell's distance from the threshold is the detection's margin.
//!
//! The parts: [`Plane`] (the light over the marker, `plane.rs`), the deblurring of the sampled
//! grid (`deblur.rs`), and the forward model that confirms a reading before it is reported
//! (`certainty.rs`). This file samples, judges and picks the reading.

use image::{ImageBuffer, Luma};

use super::homography::Homography;
use super::sample::bilinear;
use crate::grid::{BitGrid, GridSize};

mod certainty;
mod deblur;
mod plane;

use certainty::confirm;
pub use deblur::blur_weights;
use deblur::{fit_axis_blurs, unblur_grid};
pub use plane::Plane;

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
mod tests;

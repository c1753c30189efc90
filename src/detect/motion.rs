//! Registration under motion blur: the quad and the streak that best explain the pixels.
//!
//! A motion streak of L pixels is a 1-D box along its direction. Across a side it turns the
//! edge into a ramp L wide, and when L is over a cell the ramp of the border's outer edge
//! overlaps that of its inner edge: the dark-to-light gradient that the edge refinement follows
//! is then cut short on the inside, and each side across the streak comes out up to L/4 too far
//! out (half a cell at 16 px on 8 px cells). The cells themselves still read at the true corners
//! (the envelope's 6×6 misses at 10–14 px all do), so what is missing is the registration.
//!
//! [`fit_motion`] finds it with a forward model that needs no bits: every cell of the marker is
//! an unknown grey level (the border's cells share one, the quiet zone's another; beyond it,
//! eight sectors), each pixel is the mean of those levels along the streak through it, and the
//! levels are solved by linear least squares. The mean squared residual is a function of the
//! quad and the streak only; it is lowest where the model's cell edges lie on the image's, and
//! the search moves the four sides, the streak's length and its direction to its minimum.

use glam::Vec2;
use image::{ImageBuffer, Luma};

use super::decode::{DecodeParams, DecodeScratch};
use super::homography::Homography;
use super::{cell_px, moved_sides, read_quad, Detection, Pixels, Reject};
use crate::grid::GridSize;

/// A quad registered under a motion streak.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionFit {
    /// Outer corners of the border, in the order of the quad it started from.
    pub corners: [Vec2; 4],
    /// The streak, image pixels end to end (its sign means nothing).
    pub streak: Vec2,
    /// Root mean square residual of the model, grey levels.
    pub rms: f32,
}

/// About this many pixels are modelled per evaluation (the region is subsampled to it): enough
/// that a side's ramp is sampled densely, few enough that a fit costs a few milliseconds.
const TARGET_PIXELS: f32 = 1000.0;

/// About this many pixels are modelled in the first, coarse round of the search (the streak's
/// length, the sides' large steps), and never fewer than [`COARSE_PER_UNKNOWN`] per unknown.
const COARSE_PIXELS: f32 = 300.0;

/// Least pixels per unknown grey level in the coarse round.
const COARSE_PER_UNKNOWN: f32 = 6.0;

/// Most model evaluations (each a least-squares solve over the cells) of the first, coarse round
/// of a fit: the search goes on to the fine round from where it is when they are spent.
const MAX_EVALS: usize = 80;

/// Most evaluations of the second, fine round: it starts near the minimum and only polishes.
const MAX_FINE_EVALS: usize = 60;

/// Sectors that share a grey level beyond the quiet zone.
const SECTORS: usize = 8;

/// Longest streak tried, in cells.
const MAX_STREAK_CELLS: f32 = 3.0;

/// The reusable buffers of one fit.
#[derive(Debug, Default)]
struct Normal {
    ata: Vec<f64>,
    aty: Vec<f64>,
}

/// Mean squared residual of the piecewise-constant cell model seen through `streak` (pixels),
/// with the quad `q`; `None` when the quad is degenerate, covers too few pixels, or the fitted
/// border is not darker than the quiet zone.
fn cost<C: Pixels>(
    img: &ImageBuffer<Luma<u8>, C>,
    q: &[Vec2; 4],
    grid: GridSize,
    streak: Vec2,
    stride: f32,
    nb: &mut Normal,
) -> Option<f32> {
    let (w, hh) = (grid.cols as i32 + 2, grid.rows as i32 + 2);
    let h = Homography::from_rect_to_quad(w as f64, hh as f64, q)?;
    let hi = h.inverse()?;
    let (_, jx, jy) = h.project_with_jacobian(w as f32 / 2.0, hh as f32 / 2.0);
    // The streak in marker units (perspective over a marker is nearly affine).
    let det = jx.x * jy.y - jy.x * jx.y;
    if det.abs() < 1e-6 {
        return None;
    }
    let db = Vec2::new(
        (jy.y * streak.x - jy.x * streak.y) / det,
        (-jx.y * streak.x + jx.x * streak.y) / det,
    );
    let n_data = grid.rows * grid.cols;
    let p = 2 + n_data + SECTORS;
    nb.ata.clear();
    nb.ata.resize(p * p, 0.0);
    nb.aty.clear();
    nb.aty.resize(p, 0.0);
    let (cu, cv) = (w as f32 / 2.0, hh as f32 / 2.0);
    let unknown = |u: f32, v: f32| -> usize {
        let (c, r) = (u.floor() as i32, v.floor() as i32);
        if c >= 1 && r >= 1 && c < w - 1 && r < hh - 1 {
            2 + (r - 1) as usize * grid.cols + (c - 1) as usize
        } else if (0..w).contains(&c) && (0..hh).contains(&r) {
            0
        } else if (-1..=w).contains(&c) && (-1..=hh).contains(&r) {
            1
        } else {
            // The octant around the centre.
            let (du, dv) = (u - cu, v - cv);
            let s =
                (du < 0.0) as usize * 4 + (dv < 0.0) as usize * 2 + (du.abs() < dv.abs()) as usize;
            2 + n_data + s
        }
    };
    // The pixels over the marker and its quiet zone.
    let outer = [
        (-1.0, -1.0),
        (w as f32 + 1.0, -1.0),
        (w as f32 + 1.0, hh as f32 + 1.0),
    ];
    let mut lo = Vec2::splat(f32::INFINITY);
    let mut hi_p = Vec2::splat(f32::NEG_INFINITY);
    for (u, v) in outer.into_iter().chain([(-1.0, hh as f32 + 1.0)]) {
        let c = h.project_f32(u, v);
        lo = lo.min(c);
        hi_p = hi_p.max(c);
    }
    let (iw, ih) = (img.width() as f32, img.height() as f32);
    if !(lo.x >= 0.0 && lo.y >= 0.0 && hi_p.x < iw && hi_p.y < ih) {
        return None;
    }
    let short = streak.length() < 0.5;
    let raw = img.as_raw();
    let width = img.width() as usize;
    let (mut yy, mut npix) = (0f64, 0usize);
    let mut terms: Vec<(usize, f64)> = Vec::with_capacity(16);
    let mut cuts: Vec<f32> = Vec::with_capacity(16);
    let mut yf = lo.y.floor();
    while yf <= hi_p.y {
        let y = yf as u32;
        let mut xf = lo.x.floor();
        while xf <= hi_p.x {
            let x = xf as u32;
            let m = hi.project_f32(x as f32 + 0.5, y as f32 + 0.5);
            if m.x >= -1.0 && m.y >= -1.0 && m.x <= w as f32 + 1.0 && m.y <= hh as f32 + 1.0 {
                let g = raw[y as usize * width + x as usize] as f64;
                terms.clear();
                if short {
                    terms.push((unknown(m.x, m.y), 1.0));
                } else {
                    // The streak through the pixel, cut where it crosses cell lines: each piece's
                    // share of its length goes to its cell (the box blur, exactly).
                    let (a, b) = (m - 0.5 * db, m + 0.5 * db);
                    cuts.clear();
                    cuts.extend([0.0, 1.0]);
                    for (lo, hi) in [(a.x, b.x), (a.y, b.y)] {
                        let d = hi - lo;
                        if d.abs() > 1e-6 {
                            let (s0, s1) = (lo.min(hi).ceil() as i32, lo.max(hi).floor() as i32);
                            for k in s0..=s1 {
                                cuts.push((k as f32 - lo) / d);
                            }
                        }
                    }
                    cuts.sort_unstable_by(f32::total_cmp);
                    for wnd in cuts.windows(2) {
                        let len = (wnd[1] - wnd[0]) as f64;
                        if len <= 0.0 {
                            continue;
                        }
                        let mid = a + (b - a) * (0.5 * (wnd[0] + wnd[1]));
                        let k = unknown(mid.x, mid.y);
                        match terms.iter_mut().find(|e| e.0 == k) {
                            Some(e) => e.1 += len,
                            None => terms.push((k, len)),
                        }
                    }
                }
                for &(a, fa) in &terms {
                    nb.aty[a] += fa * g;
                    for &(b, fb) in &terms {
                        nb.ata[a * p + b] += fa * fb;
                    }
                }
                yy += g * g;
                npix += 1;
            }
            xf += stride;
        }
        yf += stride;
    }
    if npix < 4 * p {
        return None;
    }
    for k in 0..p {
        nb.ata[k * p + k] += 1e-3;
    }
    let aty0 = nb.aty.clone();
    if !crate::detect::lsq::cholesky_solve(&mut nb.ata, &mut nb.aty, p) {
        return None;
    }
    let (border, quiet) = (nb.aty[0], nb.aty[1]);
    if quiet - border < 1.0 {
        return None;
    }
    let fitted: f64 = nb.aty.iter().zip(&aty0).map(|(x, b)| x * b).sum();
    Some(((yy - fitted).max(0.0) / npix as f64) as f32)
}

/// The direction (unit vector) along which the image varies least over the quad: a motion
/// streak flattens the gradient along itself (the smaller eigenvector of the structure tensor);
/// and the ratio of the tensor's smaller eigenvalue to its larger (1: no direction stands out).
fn streak_direction<C: Pixels>(img: &ImageBuffer<Luma<u8>, C>, q: &[Vec2; 4]) -> (Vec2, f32) {
    let lo = q
        .iter()
        .copied()
        .fold(Vec2::splat(f32::INFINITY), Vec2::min);
    let hi = q
        .iter()
        .copied()
        .fold(Vec2::splat(f32::NEG_INFINITY), Vec2::max);
    let (x0, y0) = ((lo.x.max(1.0)) as u32, (lo.y.max(1.0)) as u32);
    let x1 = (hi.x as u32).min(img.width().saturating_sub(2));
    let y1 = (hi.y as u32).min(img.height().saturating_sub(2));
    let (mut sxx, mut sxy, mut syy) = (0f64, 0f64, 0f64);
    let px = |x: u32, y: u32| img.get_pixel(x, y).0[0] as f64;
    // Every pixel of a small quad; about 48 × 48 of a large one.
    let step = (x1.saturating_sub(x0).max(y1.saturating_sub(y0)) / 48).max(1) as usize;
    for y in (y0..=y1).step_by(step) {
        for x in (x0..=x1).step_by(step) {
            let gx = px(x + 1, y) - px(x - 1, y);
            let gy = px(x, y + 1) - px(x, y - 1);
            sxx += gx * gx;
            sxy += gx * gy;
            syy += gy * gy;
        }
    }
    // Angle of the larger eigenvector; the streak is across it.
    let a = 0.5 * (2.0 * sxy).atan2(sxx - syy) as f32 + std::f32::consts::FRAC_PI_2;
    let (m, d) = (
        0.5 * (sxx + syy),
        (0.25 * (sxx - syy).powi(2) + sxy * sxy).sqrt(),
    );
    let ratio = if m + d > 0.0 {
        ((m - d) / (m + d)) as f32
    } else {
        1.0
    };
    (Vec2::new(a.cos(), a.sin()), ratio)
}

/// Largest ratio of the structure tensor's eigenvalues ([`streak_direction`]) at which a fit is
/// tried: a streak of over a cell flattens the gradient along itself; a sharp or defocused
/// marker, and most clutter, have no such direction, and the fit's cost is not spent on them.
/// At 0.6 the envelope's 6×6 motion reads 0.90 at 12 px and 0.75 at 14 (1.00 and 0.80 at 0.75),
/// for 1.2 % instead of 2.2 % more detection instructions on realphotos2.
const MAX_TENSOR_RATIO: f32 = 0.75;

/// Smallest ratio at which a fit is tried: a marker's cells keep some gradient along a streak of
/// up to three cells; a ratio below this is a striped texture or a lone edge.
const MIN_TENSOR_RATIO: f32 = 0.1;

/// The quad (sides moved along their normals by up to a cell, then each corner by up to half a
/// cell) and the motion
/// streak under which the cell model best explains the pixels around `q`, a refined candidate of
/// a `grid` marker. `None` when no model fits (a degenerate quad, a region cut by the frame) or
/// the best streak at the start is under `min_streak_cells` (then the search is not worth it).
pub fn fit_motion<C: Pixels>(
    img: &ImageBuffer<Luma<u8>, C>,
    q: &[Vec2; 4],
    grid: GridSize,
    min_streak_cells: f32,
) -> Option<MotionFit> {
    let cell = cell_px(q, grid);
    if !cell.is_finite() || cell < 1.0 {
        return None;
    }
    let cells = (grid.rows.max(grid.cols) + 4) as f32;
    let span = cell * cells;
    let fine = (span / TARGET_PIXELS.sqrt()).floor().max(1.0);
    // The coarse pass models fewer pixels, but always several per unknown (`cost` needs 4).
    let unknowns = (2 + grid.rows * grid.cols + SECTORS) as f32;
    let coarse_px = COARSE_PIXELS.max(COARSE_PER_UNKNOWN * unknowns);
    let coarse = (span / coarse_px.sqrt()).max(1.0).max(fine);
    let stride = std::cell::Cell::new(coarse);
    let mut nb = Normal::default();
    let (dir0, ratio) = streak_direction(img, q);
    if min_streak_cells > 0.0 && !(MIN_TENSOR_RATIO..=MAX_TENSOR_RATIO).contains(&ratio) {
        return None;
    }
    // The state: four side offsets along their normals, then each corner's own shift (x, y),
    // all in pixels; the streak's length (cells) and direction.
    let quad_of = |st: &[f32; 12]| -> Option<[Vec2; 4]> {
        let mut c = moved_sides(q, &[st[0], st[1], st[2], st[3]])?;
        for (i, p) in c.iter_mut().enumerate() {
            *p += Vec2::new(st[4 + 2 * i], st[5 + 2 * i]);
        }
        super::quad::is_convex(&c).then_some(c)
    };
    let evals = std::cell::Cell::new(0usize);
    let budget = std::cell::Cell::new(MAX_EVALS);
    let mut ev = |st: &[f32; 12], len: f32, ang: f32| -> Option<f32> {
        evals.set(evals.get() + 1);
        if evals.get() > budget.get() {
            return None;
        }
        let c = quad_of(st)?;
        let d = Vec2::new(ang.cos(), ang.sin()) * len * cell;
        cost(img, &c, grid, d, stride.get(), &mut nb)
    };
    let mut ang = dir0.y.atan2(dir0.x);
    let mut st = [0f32; 12];
    // The streak's length at the first direction, then the direction, then the sides and the
    // corners, then length and direction again.
    let mut len = 0.0f32;
    let mut best = ev(&st, 0.0, ang)?;
    // A first look at a streak of one and two cells: a sharp candidate stops here.
    let mut known: Vec<(f32, f32)> = Vec::with_capacity(2);
    if min_streak_cells > 0.0 {
        let one = ev(&st, 1.0, ang).unwrap_or(f32::INFINITY);
        let two = ev(&st, 2.0, ang).unwrap_or(f32::INFINITY);
        if one.min(two) >= best {
            return None;
        }
        known.extend([(1.0, one), (2.0, two)]);
    }
    // The length in half cells (the first look's reused), then a quarter cell either side.
    for k in 1..=(2.0 * MAX_STREAK_CELLS) as usize {
        let l = 0.5 * k as f32;
        let c = match known.iter().find(|e| e.0 == l) {
            Some(e) => Some(e.1),
            None => ev(&st, l, ang),
        };
        if let Some(c) = c {
            if c < best {
                (best, len) = (c, l);
            }
        }
    }
    if len > 0.0 {
        let l0 = len;
        for l in [l0 - 0.25, l0 + 0.25] {
            if (0.25..=MAX_STREAK_CELLS).contains(&l) {
                if let Some(c) = ev(&st, l, ang) {
                    if c < best {
                        (best, len) = (c, l);
                    }
                }
            }
        }
    }
    if len < min_streak_cells {
        return None;
    }
    for round in 0..2 {
        if round == 1 && stride.get() != fine {
            // The second round on the full sample: the costs of the coarse one do not compare.
            stride.set(fine);
            evals.set(0);
            budget.set(MAX_FINE_EVALS);
            best = ev(&st, len, ang)?;
        }
        if len > 0.0 {
            for da in [0.2f32, 0.1, 0.05] {
                for s in [-1.0, 1.0] {
                    if let Some(c) = ev(&st, len, ang + s * da) {
                        if c < best {
                            (best, ang) = (c, ang + s * da);
                        }
                    }
                }
            }
        }
        let steps: &[f32] = if round == 0 {
            &[0.25, 0.125, 0.0625]
        } else {
            &[0.125, 0.0625, 0.03125]
        };
        for &step in steps {
            for _ in 0..40 {
                let mut moved = false;
                for i in 0..12 {
                    // The sides first; the corners once the sides are settled.
                    if round == 0 && i >= 4 && step > 0.125 {
                        continue;
                    }
                    let lim = if i < 4 { 1.0 } else { 0.5 } * cell;
                    for dir in [-1.0, 1.0] {
                        let mut o = st;
                        o[i] += dir * step * cell;
                        if o[i].abs() > lim {
                            continue;
                        }
                        if let Some(c) = ev(&o, len, ang) {
                            if c < best {
                                (best, st, moved) = (c, o, true);
                                break;
                            }
                        }
                    }
                }
                if !moved {
                    break;
                }
            }
        }
        for dl in [-0.125f32, 0.125, -0.0625, 0.0625] {
            let l = len + dl;
            if (0.0..=MAX_STREAK_CELLS).contains(&l) {
                if let Some(c) = ev(&st, l, ang) {
                    if c < best {
                        (best, len) = (c, l);
                    }
                }
            }
        }
    }
    Some(MotionFit {
        corners: quad_of(&st)?,
        streak: Vec2::new(ang.cos(), ang.sin()) * len * cell,
        rms: best.sqrt(),
    })
}

/// Shortest streak, in cells, that the first, coarse look must find for the fit to go on. Under
/// a cell and a quarter the ramps of the border's two edges barely overlap: the edge
/// refinement's corners are the better ones, and the rings' re-registration and the unstretch
/// read what is rejected. On the real photos every fit tried on a shorter streak changed no
/// reading (see docs/detection.md, Decisions).
const MIN_STREAK_CELLS: f32 = 1.25;

/// Smallest cell, in pixels, on which a candidate is registered again. On smaller cells a streak
/// of a cell and a quarter moves the sides by a pixel or less, which the edge refinement and the
/// rings' re-registration already cover; and it is where the real photos' blurred small
/// markers and clutter are, on which fits read nothing.
const MIN_CELL_PX: f32 = 6.0;

/// The second look at a blurred candidate (`outcome` its reading at the refined quad `q`): the
/// quad registered by [`fit_motion`] and read again. A rejected candidate (`LowMargin`,
/// `Uncertain`) takes the new reading when it is accepted; a read one takes the new corners only
/// when they read the same bits. Only on cells of [`MIN_CELL_PX`] or more, and only when the
/// first look finds a streak of [`MIN_STREAK_CELLS`] or more. `None` when nothing changes.
pub(super) fn retry<C: Pixels>(
    img: &ImageBuffer<Luma<u8>, C>,
    q: &[Vec2; 4],
    grid: GridSize,
    prm: &DecodeParams,
    dec: &mut DecodeScratch,
    outcome: &Result<Detection, Reject>,
) -> Option<([Vec2; 4], Result<Detection, Reject>)> {
    if !matches!(outcome, Ok(_) | Err(Reject::LowMargin | Reject::Uncertain)) {
        return None;
    }
    if cell_px(q, grid) < MIN_CELL_PX {
        return None;
    }
    let f = fit_motion(img, q, grid, MIN_STREAK_CELLS)?;
    match (outcome, read_quad(img, &f.corners, grid, prm, dec)) {
        (Ok(a), Ok(b)) if a.bits == b.bits => Some((f.corners, Ok(b))),
        (Err(_), Ok(b)) => Some((f.corners, Ok(b))),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::realism::motion_blur;

    /// A 6×6 marker (8 px cells) with a 2-cell white quiet zone on grey, axis-aligned at
    /// (40, 40), its bits from `seed`; the image streaked by `len` px at `deg`.
    fn marker(len: f32, deg: f32, seed: u32) -> (ImageBuffer<Luma<u8>, Vec<u8>>, [Vec2; 4]) {
        let (w, h) = (160usize, 160usize);
        let cell = 8.0f32;
        let o = 40.0f32;
        let mut buf = vec![120f32; w * h];
        let mut bit = seed;
        let mut bits = [false; 36];
        for b in bits.iter_mut() {
            bit = bit.wrapping_mul(1_103_515_245).wrapping_add(12_345);
            *b = (bit >> 16) & 1 == 1;
        }
        for y in 0..h {
            for x in 0..w {
                let u = (x as f32 + 0.5 - o) / cell;
                let v = (y as f32 + 0.5 - o) / cell;
                let (c, r) = (u.floor() as i32, v.floor() as i32);
                buf[y * w + x] = if (-2..10).contains(&c) && (-2..10).contains(&r) {
                    if !(0..8).contains(&c) || !(0..8).contains(&r) {
                        240.0
                    } else if c == 0 || r == 0 || c == 7 || r == 7 {
                        10.0
                    } else if bits[(r - 1) as usize * 6 + (c - 1) as usize] {
                        240.0
                    } else {
                        10.0
                    }
                } else {
                    120.0
                };
            }
        }
        motion_blur(&mut buf, w, h, len, deg);
        let img = ImageBuffer::from_raw(
            w as u32,
            h as u32,
            buf.iter().map(|v| v.round() as u8).collect(),
        )
        .expect("sized");
        let q = [
            Vec2::new(o, o),
            Vec2::new(o + 64.0, o),
            Vec2::new(o + 64.0, o + 64.0),
            Vec2::new(o, o + 64.0),
        ];
        (img, q)
    }

    #[test]
    fn a_stretched_quad_comes_back_to_the_marker_and_the_streak_is_found() {
        let mut checked = 0;
        for (seed, (len, deg)) in [(14.0f32, 0.0f32), (16.0, 30.0), (12.0, 100.0)]
            .into_iter()
            .enumerate()
        {
            let (img, truth) = marker(len, deg, seed as u32 + 1);
            // The quad as the edge refinement leaves it: pushed out along the streak.
            let (s, c) = deg.to_radians().sin_cos();
            let push = Vec2::new(c, s) * 0.25 * len;
            let q = [
                truth[0] - Vec2::new(push.x.abs(), push.y.abs()),
                truth[1] + Vec2::new(push.x.abs(), -push.y.abs()),
                truth[2] + Vec2::new(push.x.abs(), push.y.abs()),
                truth[3] + Vec2::new(-push.x.abs(), push.y.abs()),
            ];
            let before = (0..4).map(|i| q[i].distance(truth[i])).fold(0.0, f32::max);
            let f = fit_motion(&img, &q, GridSize::new(6, 6).expect("6×6"), 0.0).expect("a fit");
            let after = (0..4)
                .map(|i| f.corners[i].distance(truth[i]))
                .fold(0.0, f32::max);
            assert!(
                after < 1.5 && after < 0.5 * before,
                "{len} px at {deg}°: {before} → {after}"
            );
            // The length is the loosest of the fit's outputs (the corners are what it is for).
            let l = f.streak.length();
            assert!(l > 0.7 * len && l < 1.5 * len, "{len}: {:?}", f.streak);
            let a = f.streak.y.atan2(f.streak.x).to_degrees().rem_euclid(180.0);
            let da = (a - deg).rem_euclid(180.0);
            assert!(da.min(180.0 - da) < 10.0, "{deg}° vs {a}°");
            checked += 1;
        }
        assert_eq!(checked, 3);
    }

    #[test]
    fn a_sharp_marker_stays_put() {
        let (img, truth) = marker(0.0, 0.0, 7);
        let f = fit_motion(&img, &truth, GridSize::new(6, 6).expect("6×6"), 0.0).expect("a fit");
        for (a, b) in f.corners.iter().zip(&truth) {
            // The model's cells have hard edges and the pixels are subsampled: an eighth of a cell.
            assert!(a.distance(*b) < 1.0, "{:?} vs {truth:?}", f.corners);
        }
        // With a least streak asked for (as `retry` does), a sharp marker is not fitted at all.
        let g = GridSize::new(6, 6).expect("6×6");
        assert!(fit_motion(&img, &truth, g, 0.25).is_none());
        assert!(f.streak.length() < 2.0, "{:?}", f.streak);
    }
}

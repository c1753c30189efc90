//! Stage 4b's gate: whether a dark region of the decimated search can hold a marker at all.
//!
//! The small-marker search gives every marker-sized dark region a full-resolution window, and a
//! window costs about 15 µs (its threshold and border following) before anything is known. Most
//! such regions in a busy scene are plain dark shapes. A marker never is: inside its black border
//! it has at least `min_minority_cells` white cells (at least one), and at 2 px per cell under a
//! blur of σ ≤ 1 px a lone white cell still rises about half-way from black to white (a 2×2 px
//! square keeps erf(1/√2)² ≈ 0.47 of its contrast at its centre). So a region with fewer than
//! two pixels a good part of the way up to its surroundings' level, well inside its outline, is
//! skipped.
//!
//! The outline is the region's decimated border made convex (a marker is convex, and the
//! blurred white cells next to its border notch the decimated outline), taken through the border
//! pixels' centres and moved half a search pixel and one pixel in: clear of the blurred edge's
//! own light, and no further in than the first ring of data cells. The test errs towards
//! keeping: anything it cannot measure is kept, and noise in a low-contrast region lifts pixels
//! over the cut.

use image::{ImageBuffer, Luma};
use imageproc::point::Point;

/// How far up from the darkest pixel inside towards the surroundings' mean level a pixel must
/// be to count as light: well below the ~0.47 a lone white cell keeps (see the module doc).
const LIGHT_FRACTION: f32 = 0.3;

/// Light pixels needed: a white cell of 2×2 px, blurred, keeps at least its central two over
/// the cut; one alone is as likely noise in a dim, flat shape.
const MIN_LIGHT_PX: usize = 2;

/// Reusable buffers for [`light_inside`].
#[derive(Debug, Default, Clone)]
pub struct HullScratch {
    lo: Vec<i32>,
    hi: Vec<i32>,
    chain: Vec<(f32, f32)>,
    left: Vec<(f32, f32)>,
    right: Vec<(f32, f32)>,
    spans: Vec<(u32, u32, u32)>,
}

/// Whether full-resolution `img` holds `MIN_LIGHT_PX` light pixels inside the region whose
/// decimated outer border is `pts` (rows `y0..=y1` of the search image, decimated by `d`):
/// pixels more than `LIGHT_FRACTION` of the way from the darkest pixel inside up to the mean
/// level two search pixels outside, within the convex hull of the border pixels' centres and
/// half a search pixel and one pixel in from it. `true` whenever that cannot be measured (no
/// inside, surroundings no lighter).
pub fn light_inside<C: super::Pixels>(
    pts: &[Point<i32>],
    img: &ImageBuffer<Luma<u8>, C>,
    d: u32,
    y0: i32,
    y1: i32,
    s: &mut HullScratch,
) -> bool {
    let rows = (y1 - y0 + 1).max(0) as usize;
    s.lo.clear();
    s.lo.resize(rows, i32::MAX);
    s.hi.clear();
    s.hi.resize(rows, i32::MIN);
    for p in pts {
        let r = (p.y - y0) as usize;
        if r < rows {
            s.lo[r] = s.lo[r].min(p.x);
            s.hi[r] = s.hi[r].max(p.x);
        }
    }
    // The border pixels' centres at full resolution, one a row, each side made convex outwards.
    // The true edge lies about half a search pixel outside them; a blurred edge's light bleeds
    // about a pixel into the dark. So the inside starts `inset` further in: two pixels at
    // decimation 2, where the first ring of data cells of a 2 px/cell marker begins.
    let df = d as f32;
    let centre = |v: i32| (v as f32 + 0.5) * df;
    let edge = |s: &mut HullScratch, right: bool| {
        s.chain.clear();
        for r in 0..rows {
            if s.lo[r] <= s.hi[r] {
                let x = if right { s.hi[r] } else { s.lo[r] };
                s.chain.push((centre(x), centre(y0 + r as i32)));
            }
        }
    };
    edge(s, false);
    convex_chain(&s.chain, -1.0, &mut s.left);
    edge(s, true);
    convex_chain(&s.chain, 1.0, &mut s.right);
    if s.left.is_empty() || s.right.is_empty() {
        return true;
    }
    let (w, h) = (img.width() as i32, img.height() as i32);
    if w == 0 || h == 0 {
        return true;
    }
    let px = |x: i32, y: i32| img.get_pixel(x.clamp(0, w - 1) as u32, y.clamp(0, h - 1) as u32)[0];
    let row_of = |y: u32| &img.as_raw()[y as usize * w as usize..][..w as usize];
    let inset = 0.5 * df + 1.0;
    let out_at = 2.0 * df;
    let ya = ((centre(y0) + inset).ceil() as i32).max(0);
    let yb = ((centre(y1) - inset).floor() as i32 + 1).min(h);
    let (mut dark, mut outside, mut n) = (u8::MAX, 0u32, 0u32);
    s.spans.clear();
    let (mut kl, mut kr) = (0, 0);
    for y in ya..yb {
        let yc = y as f32 + 0.5;
        let (xl, xr) = (
            chain_x(&s.left, yc, &mut kl),
            chain_x(&s.right, yc, &mut kr),
        );
        outside += px((xl - out_at).floor() as i32, y) as u32 + px((xr + out_at) as i32, y) as u32;
        n += 2;
        let xa = ((xl + inset).ceil() as i32).max(0);
        let xb = ((xr - inset).floor() as i32 + 1).min(w);
        if xa < xb {
            dark = row_of(y as u32)[xa as usize..xb as usize]
                .iter()
                .fold(dark, |a, &v| a.min(v));
            s.spans.push((y as u32, xa as u32, xb as u32));
        }
    }
    if s.spans.is_empty() || n == 0 {
        return true;
    }
    let light = outside as f32 / n as f32;
    if light <= dark as f32 {
        return true;
    }
    // A grey level is above the cut exactly when it is above the cut's integer part.
    let cut = (dark as f32 + LIGHT_FRACTION * (light - dark as f32)) as u8;
    let mut light_px = 0;
    s.spans.iter().any(|&(y, xa, xb)| {
        light_px += row_of(y)[xa as usize..xb as usize]
            .iter()
            .filter(|&&v| v > cut)
            .count();
        light_px >= MIN_LIGHT_PX
    })
}

/// The points of `pts` (ordered by y) that make a chain convex towards `side` (−1: bulging to
/// the left, +1: to the right), into `out`.
fn convex_chain(pts: &[(f32, f32)], side: f32, out: &mut Vec<(f32, f32)>) {
    out.clear();
    for &p in pts {
        while out.len() >= 2 {
            let (a, b) = (out[out.len() - 2], out[out.len() - 1]);
            // b lies on the inner side of the chord a–p (or on it): it is not on the hull.
            let cross = (b.0 - a.0) * (p.1 - a.1) - (b.1 - a.1) * (p.0 - a.0);
            if cross * side <= 0.0 {
                out.pop();
            } else {
                break;
            }
        }
        out.push(p);
    }
}

/// The chain's x at height `y` (linear between its points; its end's x beyond them). The
/// chain's y rise strictly and the rows are asked for in order, so the search goes on from the
/// segment `k` where the last one ended.
fn chain_x(chain: &[(f32, f32)], y: f32, k: &mut usize) -> f32 {
    while *k + 2 < chain.len() && y > chain[*k + 1].1 {
        *k += 1;
    }
    if let (Some(&a), Some(&b)) = (chain.get(*k), chain.get(*k + 1)) {
        if y >= a.1 && y <= b.1 {
            return if b.1 > a.1 {
                a.0 + (b.0 - a.0) * (y - a.1) / (b.1 - a.1)
            } else {
                a.0
            };
        }
    }
    match chain.first() {
        Some(&(x, y_first)) if y < y_first => x,
        _ => chain.last().map_or(0.0, |p| p.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::detect::contours::find_contours;
    use crate::detect::decimate::decimate_into;
    use crate::detect::threshold::adaptive_threshold;
    use image::GrayImage;

    /// The largest outer border of the dark regions of `img` decimated by 2, with the search
    /// rows it spans.
    fn decimated_blob(img: &GrayImage) -> (Vec<Point<i32>>, i32, i32) {
        let mut small = GrayImage::new(0, 0);
        decimate_into(img, 2, &mut small);
        let set = find_contours(&adaptive_threshold(&small, 15, 10.0, 5.0));
        let i = set
            .outer()
            .max_by_key(|&i| set.points_of(i).len())
            .expect("a dark region");
        let pts = set.points_of(i).to_vec();
        let y0 = pts.iter().map(|p| p.y).min().unwrap();
        let y1 = pts.iter().map(|p| p.y).max().unwrap();
        (pts, y0, y1)
    }

    /// A light frame with a dark `side`-pixel square, roll 20°, its centre cell light if
    /// `cell` (a 12-cell marker's cell: side / 12).
    fn square(side: f32, cell: bool, noise: u64) -> GrayImage {
        let (c, a) = (40.0f32, 20f32.to_radians());
        let mut seed = noise;
        GrayImage::from_fn(80, 80, |x, y| {
            let (dx, dy) = (x as f32 + 0.5 - c, y as f32 + 0.5 - c);
            let (u, v) = (dx * a.cos() + dy * a.sin(), -dx * a.sin() + dy * a.cos());
            let half = side / 2.0;
            let inside = u.abs() < half && v.abs() < half;
            let in_cell = u.abs() < side / 24.0 && v.abs() < side / 24.0;
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let n = ((seed >> 33) % 7) as i32 - 3;
            let base = if inside && !(cell && in_cell) {
                40
            } else {
                200
            };
            image::Luma([(base + n).clamp(0, 255) as u8])
        })
    }

    #[test]
    fn a_plain_dark_square_has_nothing_light_inside_and_one_white_cell_is_enough() {
        let mut s = HullScratch::default();
        let mut checked = 0;
        for side in [26.0f32, 32.0, 40.0, 48.0] {
            for seed in 1..4u64 {
                let plain = square(side, false, seed);
                let (pts, y0, y1) = decimated_blob(&plain);
                assert!(
                    !light_inside(&pts, &plain, 2, y0, y1, &mut s),
                    "plain {side}"
                );
                let marked = square(side, true, seed);
                let (pts, y0, y1) = decimated_blob(&marked);
                assert!(
                    light_inside(&pts, &marked, 2, y0, y1, &mut s),
                    "cell {side}"
                );
                checked += 2;
            }
        }
        assert_eq!(checked, 24);
    }

    #[test]
    fn what_cannot_be_measured_is_kept() {
        let mut s = HullScratch::default();
        let img = GrayImage::from_pixel(20, 20, image::Luma([100]));
        // No border points, a one-row border, surroundings no lighter than the inside.
        assert!(light_inside(&[], &img, 2, 0, 3, &mut s));
        let row: Vec<Point<i32>> = (2..8).map(|x| Point::new(x, 4)).collect();
        assert!(light_inside(&row, &img, 2, 4, 4, &mut s));
        let ring: Vec<Point<i32>> = (1..9)
            .flat_map(|i| {
                [
                    Point::new(i, 1),
                    Point::new(i, 8),
                    Point::new(1, i),
                    Point::new(8, i),
                ]
            })
            .collect();
        assert!(light_inside(&ring, &img, 2, 1, 8, &mut s));
    }

    #[test]
    fn convex_chains_drop_the_notches() {
        let mut out = Vec::new();
        // A left edge with a notch to the right at y = 2.
        convex_chain(
            &[(0.0, 0.0), (0.0, 1.0), (3.0, 2.0), (0.0, 3.0), (0.0, 4.0)],
            -1.0,
            &mut out,
        );
        assert_eq!(out, [(0.0, 0.0), (0.0, 4.0)]);
        // A right edge with a notch to the left.
        convex_chain(&[(9.0, 0.0), (5.0, 2.0), (9.0, 4.0)], 1.0, &mut out);
        assert_eq!(out, [(9.0, 0.0), (9.0, 4.0)]);
        assert_eq!(chain_x(&out, 2.0, &mut 0), 9.0);
        // Between points, before the first and after the last, asked in order.
        let slope = [(0.0, 0.0), (4.0, 4.0), (4.0, 8.0)];
        let mut k = 0;
        let xs: Vec<f32> = [-1.0, 1.0, 4.0, 6.0, 9.0]
            .iter()
            .map(|&y| chain_x(&slope, y, &mut k))
            .collect();
        assert_eq!(xs, [0.0, 1.0, 4.0, 4.0, 4.0]);
    }
}

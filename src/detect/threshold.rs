//! Stage 2: adaptive threshold from integral images.
//!
//! A fixed threshold (the original system's 100) fails in dark and bright frames; a local mean
//! follows the light. Box sums over a window cost O(1) per pixel from an integral image, and a
//! second integral of squares gives the local standard deviation, so pixels in flat (only noisy)
//! regions can be kept out of the foreground.

use image::GrayImage;

/// Pixel value of foreground (dark, marker-coloured) pixels in the binary image.
pub const FOREGROUND: u8 = 255;

/// Integral images of values and squared values, with a zero row and column in front.
#[derive(Debug, Default, Clone)]
pub struct Integral {
    width: usize,
    height: usize,
    sum: Vec<u32>,
    /// Wraps for large images; box sums are still exact while a window holds < 2³² / 255² pixels.
    sq: Vec<u32>,
    /// Per-row column sums (scratch).
    cs: Vec<u32>,
    cq: Vec<u32>,
}

impl Integral {
    /// Builds both integrals of `img`, reusing this struct's buffers.
    pub fn compute(&mut self, img: &GrayImage) {
        let (w, h) = (img.width() as usize, img.height() as usize);
        self.width = w;
        self.height = h;
        let stride = w + 1;
        let len = stride * (h + 1);
        self.sum.clear();
        self.sum.resize(len, 0);
        self.sq.clear();
        self.sq.resize(len, 0);
        let px = img.as_raw();
        for y in 0..h {
            let row = &px[y * w..][..w];
            let (prev, cur) = self.sum.split_at_mut((y + 1) * stride);
            let prev = &prev[y * stride..];
            let cur = &mut cur[..stride];
            let (prev_q, cur_q) = self.sq.split_at_mut((y + 1) * stride);
            let prev_q = &prev_q[y * stride..];
            let cur_q = &mut cur_q[..stride];
            let (mut rs, mut rq) = (0u32, 0u32);
            for ((((&v, c), cq), p), pq) in row
                .iter()
                .zip(&mut cur[1..])
                .zip(&mut cur_q[1..])
                .zip(&prev[1..])
                .zip(&prev_q[1..])
            {
                let v = v as u32;
                rs += v;
                rq = rq.wrapping_add(v * v);
                *c = p.wrapping_add(rs);
                *cq = pq.wrapping_add(rq);
            }
        }
    }

    /// Sum and sum of squares over `[x0, x1) × [y0, y1)` (bounds are clamped by the caller).
    #[inline]
    pub fn box_sums(&self, x0: usize, y0: usize, x1: usize, y1: usize) -> (u32, u32) {
        let s = self.width + 1;
        let (a, b, c, d) = (y0 * s + x0, y0 * s + x1, y1 * s + x0, y1 * s + x1);
        let sum = self.sum[d]
            .wrapping_sub(self.sum[b])
            .wrapping_sub(self.sum[c])
            .wrapping_add(self.sum[a]);
        let sq = self.sq[d]
            .wrapping_sub(self.sq[b])
            .wrapping_sub(self.sq[c])
            .wrapping_add(self.sq[a]);
        (sum, sq)
    }
}

/// Window side in pixels for an image: `frac` of the shorter side, odd, between 3 and 255.
pub fn window_size(width: u32, height: u32, frac: f32) -> u32 {
    let w = (width.min(height) as f32 * frac).round() as u32;
    let w = w.clamp(3, 255);
    w | 1
}

/// Marks as [`FOREGROUND`] every pixel at least `offset` below the mean of the `window×window`
/// box around it whose box has a standard deviation of at least `min_std`; everything else,
/// including the one-pixel frame of the image (so every region's border is closed), is 0.
pub fn adaptive_threshold_into(
    img: &GrayImage,
    window: u32,
    offset: f32,
    min_std: f32,
    integral: &mut Integral,
    out: &mut GrayImage,
) {
    let (w, h) = img.dimensions();
    if out.dimensions() != (w, h) {
        *out = GrayImage::new(w, h);
    }
    out.fill(0);
    if w < 3 || h < 3 {
        return;
    }
    integral.compute(img);
    let (wu, hu) = (w as usize, h as usize);
    let r = (window.max(3) / 2) as usize;
    let px = img.as_raw();
    let o = &mut **out;
    let off = offset.max(0.0);
    let min_var = min_std.max(0.0).powi(2);
    let stride = wu + 1;
    let Integral {
        sum, sq, cs, cq, ..
    } = integral;
    cs.resize(stride, 0);
    cq.resize(stride, 0);
    for y in 1..hu - 1 {
        let y0 = y.saturating_sub(r);
        let y1 = (y + r + 1).min(hu);
        // Column sums of the window's rows: box sums become differences of two entries.
        for (((c, q), (t, b)), (tq, bq)) in cs
            .iter_mut()
            .zip(cq.iter_mut())
            .zip(
                sum[y0 * stride..][..stride]
                    .iter()
                    .zip(&sum[y1 * stride..][..stride]),
            )
            .zip(
                sq[y0 * stride..][..stride]
                    .iter()
                    .zip(&sq[y1 * stride..][..stride]),
            )
        {
            *c = b.wrapping_sub(*t);
            *q = bq.wrapping_sub(*tq);
        }
        let row = &px[y * wu..][..wu];
        let orow = &mut o[y * wu..][..wu];
        let rows_n = (y1 - y0) as i32;
        let judge = |x: usize, x0: usize, x1: usize| -> u8 {
            let n = rows_n * (x1 - x0) as i32;
            let s = cs[x1].wrapping_sub(cs[x0]) as i32;
            let q = cq[x1].wrapping_sub(cq[x0]) as f32;
            let p = row[x] as i32;
            // p < mean − offset, and var·n² = q·n − s² ≥ min_std²·n².
            let dark = ((p * n) as f32 + off * n as f32) < (s as f32);
            let nf = n as f32;
            let busy = q * nf - (s as f32) * (s as f32) >= min_var * nf * nf;
            ((dark & busy) as u8).wrapping_neg()
        };
        // Columns whose window fits horizontally: one pixel count, a loop that vectorises.
        let xa = (r + 1).min(wu - 1);
        let xb = wu.saturating_sub(r + 1).max(xa);
        for x in (1..xa).chain(xb..wu - 1) {
            orow[x] = judge(x, x.saturating_sub(r), (x + r + 1).min(wu));
        }
        if xb > xa {
            let n = (rows_n * (2 * r + 1) as i32) as f32;
            let (off_n, var_n2) = (off * n, min_var * n * n);
            let lo = &cs[xa - r..xb - r];
            let hi = &cs[xa + r + 1..xb + r + 1];
            let lq = &cq[xa - r..xb - r];
            let hq = &cq[xa + r + 1..xb + r + 1];
            for (i, o) in orow[xa..xb].iter_mut().enumerate() {
                let s = hi[i].wrapping_sub(lo[i]) as i32 as f32;
                let q = hq[i].wrapping_sub(lq[i]) as f32;
                let p = row[xa + i] as f32;
                let dark = p * n + off_n < s;
                let busy = q * n - s * s >= var_n2;
                *o = ((dark & busy) as u8).wrapping_neg();
            }
        }
    }
}

/// Allocating convenience over [`adaptive_threshold_into`].
pub fn adaptive_threshold(img: &GrayImage, window: u32, offset: f32, min_std: f32) -> GrayImage {
    let mut out = GrayImage::new(0, 0);
    adaptive_threshold_into(
        img,
        window,
        offset,
        min_std,
        &mut Integral::default(),
        &mut out,
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_sums_match_brute_force() {
        let img = GrayImage::from_fn(13, 9, |x, y| image::Luma([((x * 37 + y * 91) % 256) as u8]));
        let mut ii = Integral::default();
        ii.compute(&img);
        let (x0, y0, x1, y1) = (2, 1, 11, 8);
        let (mut s, mut q) = (0u32, 0u32);
        for y in y0..y1 {
            for x in x0..x1 {
                let v = img.get_pixel(x as u32, y as u32).0[0] as u32;
                s += v;
                q += v * v;
            }
        }
        assert_eq!(ii.box_sums(x0, y0, x1, y1), (s, q));
    }

    #[test]
    fn dark_square_on_light_is_foreground_in_any_light_and_flat_noise_is_not() {
        for (dark, light) in [(10u8, 60u8), (200, 250), (0, 255)] {
            let img = GrayImage::from_fn(40, 40, |x, y| {
                let inside = (15..25).contains(&x) && (15..25).contains(&y);
                image::Luma([if inside { dark } else { light }])
            });
            let b = adaptive_threshold(&img, 15, 5.0, 5.0);
            assert_eq!(
                b.get_pixel(16, 16).0[0],
                FOREGROUND,
                "edge of square {dark}/{light}"
            );
            assert_eq!(b.get_pixel(5, 5).0[0], 0, "flat background {dark}/{light}");
            assert_eq!(b.get_pixel(30, 20).0[0], 0);
        }
        // Noise of ±3 around a flat grey: std below 5, so nothing is foreground.
        let noisy = GrayImage::from_fn(40, 40, |x, y| {
            image::Luma([(128 + (x * 7 + y * 13) % 7) as u8 - 3])
        });
        let b = adaptive_threshold(&noisy, 15, 1.0, 5.0);
        assert!(b.pixels().all(|p| p.0[0] == 0));
    }

    #[test]
    fn frame_is_background_and_tiny_images_do_not_panic() {
        let img = GrayImage::new(10, 10);
        let b = adaptive_threshold(&img, 3, 0.0, 0.0);
        assert!(b.pixels().all(|p| p.0[0] == 0));
        for (w, h) in [(0, 0), (1, 1), (2, 5), (3, 3)] {
            let b = adaptive_threshold(&GrayImage::new(w, h), 15, 5.0, 5.0);
            assert_eq!(b.dimensions(), (w, h));
        }
        assert_eq!(window_size(960, 720, 0.04), 29);
        assert_eq!(window_size(10, 10, 0.04), 3);
    }

    #[test]
    fn matches_a_direct_computation_everywhere_including_the_edges() {
        let img = GrayImage::from_fn(37, 23, |x, y| {
            let v = (x * 53 + y * 197 + (x * y) % 31) % 256;
            image::Luma([v as u8])
        });
        for window in [3u32, 7, 15, 41] {
            let b = adaptive_threshold(&img, window, 4.0, 20.0);
            let r = (window / 2) as i64;
            for y in 1..22i64 {
                for x in 1..36i64 {
                    let (mut n, mut s, mut q) = (0f64, 0f64, 0f64);
                    for yy in (y - r).max(0)..(y + r + 1).min(23) {
                        for xx in (x - r).max(0)..(x + r + 1).min(37) {
                            let v = img.get_pixel(xx as u32, yy as u32).0[0] as f64;
                            n += 1.0;
                            s += v;
                            q += v * v;
                        }
                    }
                    let mean = s / n;
                    let var = q / n - mean * mean;
                    let p = img.get_pixel(x as u32, y as u32).0[0] as f64;
                    let want = p < mean - 4.0 && var >= 400.0;
                    let got = b.get_pixel(x as u32, y as u32).0[0] == FOREGROUND;
                    assert_eq!(got, want, "window {window} at ({x}, {y})");
                }
            }
        }
    }
}

//! Bilinear sampling in the shared pixel convention: pixel (x, y) covers [x, x+1) × [y, y+1), so
//! its value sits at its centre (x + 0.5, y + 0.5). Outside the image the edge pixels repeat.

use image::{ImageBuffer, Luma};

/// Interpolated grey value at continuous position `(x, y)`; 0 for an empty image.
#[inline(always)]
pub fn bilinear<C: super::Pixels>(img: &ImageBuffer<Luma<u8>, C>, x: f32, y: f32) -> f32 {
    let (w, h) = (img.width() as usize, img.height() as usize);
    let p = img.as_raw();
    // Almost every sample lies inside, a pixel from the edge: there the clamps below change
    // nothing and both neighbours exist, so the value is the same computed without them (a
    // third of the instructions; sampling is most of refinement and decoding). NaN and an
    // empty image fail the test; sides under 2²⁴ convert to f32 exactly.
    let (fx, fy) = (x - 0.5, y - 0.5);
    let exact = w.max(h) < 1 << 24;
    if exact && fx >= 0.0 && fy >= 0.0 && fx < w as f32 - 1.0 && fy < h as f32 - 1.0 {
        // SAFETY: 0 ≤ fx < w − 1 and 0 ≤ fy < h − 1, both finite and below 2³², so the
        // truncations are in range (and are the floors).
        let (x0, y0) = unsafe {
            (
                fx.to_int_unchecked::<u32>() as usize,
                fy.to_int_unchecked::<u32>() as usize,
            )
        };
        let (ax, ay) = (fx - x0 as f32, fy - y0 as f32);
        let i = y0 * w + x0;
        let (r0, r1) = (&p[i..i + 2], &p[i + w..i + w + 2]);
        let (a, b, c, d) = (r0[0] as f32, r0[1] as f32, r1[0] as f32, r1[1] as f32);
        let top = a + (b - a) * ax;
        let bot = c + (d - c) * ax;
        return top + (bot - top) * ay;
    }
    // NaN fails both comparisons; infinities are clamped like any far point.
    if w == 0 || h == 0 || x.is_nan() || y.is_nan() {
        return 0.0;
    }
    let fx = (x - 0.5).clamp(0.0, (w - 1) as f32);
    let fy = (y - 0.5).clamp(0.0, (h - 1) as f32);
    // Non-negative after the clamp, so truncation is the floor (and much cheaper than floorf).
    let (x0, y0) = (fx as usize, fy as usize);
    let dx = (x0 + 1 < w) as usize;
    let dy = if y0 + 1 < h { w } else { 0 };
    let (ax, ay) = (fx - x0 as f32, fy - y0 as f32);
    let i = y0 * w + x0;
    let (a, b, c, d) = (
        p[i] as f32,
        p[i + dx] as f32,
        p[i + dy] as f32,
        p[i + dy + dx] as f32,
    );
    let top = a + (b - a) * ax;
    let bot = c + (d - c) * ax;
    top + (bot - top) * ay
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::GrayImage;

    #[test]
    fn pixel_centres_and_midpoints() {
        let img = GrayImage::from_raw(2, 1, vec![0, 100]).unwrap();
        assert_eq!(bilinear(&img, 0.5, 0.5), 0.0);
        assert_eq!(bilinear(&img, 1.5, 0.5), 100.0);
        assert_eq!(bilinear(&img, 1.0, 0.5), 50.0);
        assert_eq!(bilinear(&img, -5.0, 9.0), 0.0);
        assert_eq!(bilinear(&img, 9.0, -9.0), 100.0);
        assert_eq!(bilinear(&GrayImage::new(0, 0), 1.0, 1.0), 0.0);
        assert_eq!(bilinear(&img, f32::NAN, 0.0), 0.0);
    }

    /// The sampler without its interior shortcut: clamp, then the neighbours that exist.
    fn clamped(img: &GrayImage, x: f32, y: f32) -> f32 {
        let (w, h) = (img.width() as usize, img.height() as usize);
        if w == 0 || h == 0 || x.is_nan() || y.is_nan() {
            return 0.0;
        }
        let fx = (x - 0.5).clamp(0.0, (w - 1) as f32);
        let fy = (y - 0.5).clamp(0.0, (h - 1) as f32);
        let (x0, y0) = (fx as usize, fy as usize);
        let (x1, y1) = ((x0 + 1).min(w - 1), (y0 + 1).min(h - 1));
        let (ax, ay) = (fx - x0 as f32, fy - y0 as f32);
        let g = |x: usize, y: usize| img.get_pixel(x as u32, y as u32).0[0] as f32;
        let top = g(x0, y0) + (g(x1, y0) - g(x0, y0)) * ax;
        let bot = g(x0, y1) + (g(x1, y1) - g(x0, y1)) * ax;
        top + (bot - top) * ay
    }

    #[test]
    fn the_interior_shortcut_gives_the_same_bits_as_clamping() {
        // Positions all over small images and just around their edges, where the two paths meet.
        let mut n = 0;
        for (w, h) in [(1u32, 1u32), (2, 1), (1, 3), (2, 2), (7, 5), (31, 17)] {
            let img =
                GrayImage::from_fn(w, h, |x, y| image::Luma([((x * 37 + y * 91) % 251) as u8]));
            for i in -20..=(w as i32 * 8 + 20) {
                for j in -20..=(h as i32 * 8 + 20) {
                    let (x, y) = (i as f32 / 8.0 + 0.013, j as f32 / 8.0 - 0.007);
                    for (x, y) in [(x, y), (i as f32 / 8.0, j as f32 / 8.0)] {
                        assert_eq!(
                            bilinear(&img, x, y).to_bits(),
                            clamped(&img, x, y).to_bits()
                        );
                        n += 1;
                    }
                }
            }
        }
        assert!(n > 20_000, "{n} positions");
    }
}

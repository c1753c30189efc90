//! Bilinear sampling in the shared pixel convention: pixel (x, y) covers [x, x+1) × [y, y+1), so
//! its value sits at its centre (x + 0.5, y + 0.5). Outside the image the edge pixels repeat.

use image::{ImageBuffer, Luma};

/// Interpolated grey value at continuous position `(x, y)`; 0 for an empty image.
#[inline(always)]
pub fn bilinear<C: super::Pixels>(img: &ImageBuffer<Luma<u8>, C>, x: f32, y: f32) -> f32 {
    let (w, h) = (img.width() as usize, img.height() as usize);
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
    let p = img.as_raw();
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
}

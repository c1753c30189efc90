//! Bilinear sampling in the shared pixel convention: pixel (x, y) covers [x, x+1) × [y, y+1), so
//! its value sits at its centre (x + 0.5, y + 0.5). Outside the image the edge pixels repeat.

use image::GrayImage;

/// Interpolated grey value at continuous position `(x, y)`; 0 for an empty image.
#[inline]
pub fn bilinear(img: &GrayImage, x: f32, y: f32) -> f32 {
    let (w, h) = (img.width() as i64, img.height() as i64);
    if w == 0 || h == 0 || !x.is_finite() || !y.is_finite() {
        return 0.0;
    }
    let fx = (x - 0.5).clamp(0.0, (w - 1) as f32);
    let fy = (y - 0.5).clamp(0.0, (h - 1) as f32);
    // Non-negative after the clamp, so truncation is the floor (and much cheaper than floorf).
    let x0 = fx as i64;
    let y0 = fy as i64;
    let x1 = (x0 + 1).min(w - 1);
    let y1 = (y0 + 1).min(h - 1);
    let (ax, ay) = (fx - x0 as f32, fy - y0 as f32);
    let p = img.as_raw();
    let at = |xx: i64, yy: i64| p[(yy * w + xx) as usize] as f32;
    let top = at(x0, y0) * (1.0 - ax) + at(x1, y0) * ax;
    let bot = at(x0, y1) * (1.0 - ax) + at(x1, y1) * ax;
    top * (1.0 - ay) + bot * ay
}

#[cfg(test)]
mod tests {
    use super::*;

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

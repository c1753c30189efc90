//! Rendering through a distorted lens: the ideal (pinhole) position of every pixel corner of the
//! frame, so that the rasteriser can keep drawing planes through homographies in ideal
//! coordinates while every pixel shows what the lens puts there.
//!
//! The map is built once per camera (one Newton inversion per pixel corner, ~20 ms for 960×720)
//! and kept in a small cache, so that a simulator rendering 30 frames a second through the same
//! lens pays for it once.

use std::sync::{Arc, Mutex};

use glam::DVec2;

use crate::camera::Camera;

/// Ideal positions of the `(width + 1) × (height + 1)` pixel corners of a distorted camera.
#[derive(Debug)]
pub(crate) struct LensMap {
    pub width: usize,
    pub height: usize,
    /// Row-major, `(width + 1)` per row: `ideal[y * (width + 1) + x]` is the ideal position of
    /// the observed pixel corner `(x, y)`.
    pub ideal: Vec<DVec2>,
    /// Bounding box (min, max) of the ideal positions of the whole frame, padded: the region
    /// where the lens model is followed; outside it the distortion polynomial is not trusted.
    pub valid: (DVec2, DVec2),
    camera: Camera,
}

impl LensMap {
    fn build(cam: &Camera) -> LensMap {
        let (w, h) = (cam.width as usize, cam.height as usize);
        let mut ideal = Vec::with_capacity((w + 1) * (h + 1));
        let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
        for y in 0..=h {
            for x in 0..=w {
                let p = cam.undistort(DVec2::new(x as f64, y as f64));
                lo = lo.min(p);
                hi = hi.max(p);
                ideal.push(p);
            }
        }
        let pad = (hi - lo) * 0.1 + DVec2::splat(2.0);
        LensMap {
            width: w,
            height: h,
            ideal,
            valid: (lo - pad, hi + pad),
            camera: *cam,
        }
    }

    /// The map for `cam` (which must be distorted), from the cache when it was built before.
    pub fn for_camera(cam: &Camera) -> Arc<LensMap> {
        static CACHE: Mutex<Vec<Arc<LensMap>>> = Mutex::new(Vec::new());
        const KEEP: usize = 4;
        if let Ok(cache) = CACHE.lock() {
            if let Some(m) = cache.iter().find(|m| m.camera == *cam) {
                return m.clone();
            }
        }
        let m = Arc::new(LensMap::build(cam));
        if let Ok(mut cache) = CACHE.lock() {
            if cache.len() >= KEEP {
                cache.remove(0);
            }
            cache.push(m.clone());
        }
        m
    }

    /// The camera the map is for.
    pub fn camera(&self) -> &Camera {
        &self.camera
    }

    /// Ideal position of pixel corner `(x, y)` (`x <= width`, `y <= height`).
    #[inline]
    pub fn corner(&self, x: usize, y: usize) -> DVec2 {
        self.ideal[y * (self.width + 1) + x]
    }

    /// Ideal position of the observed point `(x + fx, y + fy)` inside pixel `(x, y)`
    /// (`0 <= fx, fy <= 1`), bilinear between the pixel's corners: the lens bends the image by
    /// far less than 1e-3 px across one pixel.
    #[inline]
    pub fn inside(&self, x: usize, y: usize, fx: f64, fy: f64) -> DVec2 {
        let i = y * (self.width + 1) + x;
        let row = self.width + 1;
        let top = self.ideal[i].lerp(self.ideal[i + 1], fx);
        let bottom = self.ideal[i + row].lerp(self.ideal[i + row + 1], fx);
        top.lerp(bottom, fy)
    }

    /// Whether an ideal point lies where the lens model is followed.
    pub fn in_valid(&self, p: DVec2) -> bool {
        p.cmpge(self.valid.0).all() && p.cmple(self.valid.1).all()
    }

    /// The background as the lens sees it: each pixel takes the (bilinear) value of the ideal
    /// background at its centre's ideal position, edges clamped.
    pub fn warp(&self, src: &[f32]) -> Vec<f32> {
        let (w, h) = (self.width, self.height);
        let mut out = vec![0.0f32; w * h];
        if w == 0 || h == 0 {
            return out;
        }
        let at = |x: i64, y: i64| {
            let x = x.clamp(0, w as i64 - 1) as usize;
            let y = y.clamp(0, h as i64 - 1) as usize;
            src[y * w + x]
        };
        for y in 0..h {
            for x in 0..w {
                // Sample position in buffer indices (pixel centres at integers).
                let p = self.inside(x, y, 0.5, 0.5) - DVec2::splat(0.5);
                let (x0, y0) = (p.x.floor(), p.y.floor());
                let (fx, fy) = ((p.x - x0) as f32, (p.y - y0) as f32);
                let (xi, yi) = (
                    x0.clamp(-2.0, w as f64 + 2.0) as i64,
                    y0.clamp(-2.0, h as f64 + 2.0) as i64,
                );
                let top = at(xi, yi) * (1.0 - fx) + at(xi + 1, yi) * fx;
                let bottom = at(xi, yi + 1) * (1.0 - fx) + at(xi + 1, yi + 1) * fx;
                out[y * w + x] = top * (1.0 - fy) + bottom * fy;
            }
        }
        out
    }
}

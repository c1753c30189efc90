//! The rasteriser: planar grids of cells drawn through a homography with exact interiors and
//! anti-aliased edges, and the 4-point homography solver.
//!
//! Pixel convention (the whole crate's): pixel `(x, y)` covers `[x, x+1) × [y, y+1)`, its centre
//! is `(x + 0.5, y + 0.5)`. A pixel whose footprint lies inside one region of constant colour gets
//! that colour exactly; a pixel on an edge is the mean of `n × n` sub-samples placed at the
//! sub-cell centres, so its value is the covered fraction to within `1/n²`.

use glam::{DMat3, DVec2, DVec3};

use super::lens::LensMap;

/// A planar rectangle divided into `cols × rows` cells of constant colour, as seen through a
/// homography from plane coordinates to homogeneous image coordinates.
pub(crate) struct Layer<'a> {
    /// Inverse of the plane→image homography, scaled so that the third coordinate is positive for
    /// image points whose ray meets the plane in front of the camera.
    pub hinv: DMat3,
    /// Plane→image homography with the same sign convention (used for the bounding box).
    pub h: DMat3,
    /// Plane coordinates of the top-left corner of cell (0, 0).
    pub origin: DVec2,
    /// Size of one cell in plane units (x, y).
    pub cell: DVec2,
    pub cols: usize,
    pub rows: usize,
    /// Row-major cell colours; `NaN` = transparent (nothing drawn there).
    pub colours: &'a [f32],
    /// The lens, for a distorted camera: `hinv` and `h` then work in ideal (pinhole) image
    /// coordinates and each pixel corner is looked up in the map. `None` is the pinhole path.
    pub lens: Option<&'a LensMap>,
}

/// The part of an image a buffer holds: columns `x0..x0 + width`, rows `y0..y0 + height`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Window {
    pub x0: usize,
    pub y0: usize,
    pub width: usize,
    pub height: usize,
}

impl Layer<'_> {
    #[inline]
    fn colour(&self, c: i64, r: i64) -> f32 {
        if c < 0 || r < 0 || c >= self.cols as i64 || r >= self.rows as i64 {
            f32::NAN
        } else {
            self.colours[r as usize * self.cols + c as usize]
        }
    }

    /// Draws the layer over `buf` (row-major, `width × height`), blending edge pixels with what is
    /// already there. `aa` is the number of sub-samples per axis on edges (at least 1).
    pub fn draw(&self, buf: &mut [f32], width: usize, height: usize, aa: u32) {
        let whole = Window {
            x0: 0,
            y0: 0,
            width,
            height,
        };
        self.draw_in(buf, whole, width, height, aa);
    }

    /// Draws the part of the layer inside `win` into `buf`, which holds only that window of a
    /// `width × height` image: the same pixels [`Layer::draw`] would give there, so a frame can
    /// be redrawn around its markers alone.
    pub fn draw_in(&self, buf: &mut [f32], win: Window, width: usize, height: usize, aa: u32) {
        // Two instances, so that the pinhole path compiles exactly as it did before lenses.
        match self.lens {
            None => self.draw_with::<false>(buf, win, width, height, aa),
            Some(_) => self.draw_with::<true>(buf, win, width, height, aa),
        }
    }

    /// The pixel range `[x0, x1) × [y0, y1)` the layer can touch in a `width × height` image.
    pub fn bounds(&self, width: usize, height: usize) -> Option<(usize, usize, usize, usize)> {
        self.pixel_bounds(width, height)
    }

    fn draw_with<const LENS: bool>(
        &self,
        buf: &mut [f32],
        win: Window,
        width: usize,
        height: usize,
        aa: u32,
    ) {
        let Some((x0, y0, x1, y1)) = self.pixel_bounds(width, height) else {
            return;
        };
        // Clipped to the window; a window that holds the whole layer changes nothing below, so
        // its pixels are exactly the whole image's.
        let (x0, y0) = (x0.max(win.x0), y0.max(win.y0));
        let (x1, y1) = (x1.min(win.x0 + win.width), y1.min(win.y0 + win.height));
        if x0 >= x1 || y0 >= y1 || buf.len() < win.width * win.height {
            return;
        }
        let aa = aa.max(1) as usize;
        let n = x1 - x0 + 1; // pixel corners per row
                             // Cell index of each pixel corner of the current top and bottom corner rows.
        let mut top = vec![INVALID; n];
        let mut bottom = vec![INVALID; n];
        let (dx, inv_cx, inv_cy) = (self.hinv.x_axis, 1.0 / self.cell.x, 1.0 / self.cell.y);
        let fill_row = |row: &mut [(i32, i32)], y: usize| {
            if let (true, Some(lens)) = (LENS, self.lens) {
                // Through the lens: each corner's ideal position from the map.
                for (i, slot) in row.iter_mut().enumerate() {
                    *slot = self.cell_at(self.hinv * lens.corner(x0 + i, y).extend(1.0));
                }
                return;
            }
            // Walk the row incrementally: one homography column added per pixel corner.
            let mut p = self.hinv * DVec3::new(x0 as f64, y as f64, 1.0);
            for slot in row.iter_mut() {
                *slot = INVALID;
                if p.z > 1e-12 {
                    let r = 1.0 / p.z;
                    let u = (p.x * r - self.origin.x) * inv_cx;
                    let v = (p.y * r - self.origin.y) * inv_cy;
                    // Clamping keeps far-away corners far outside the layer, which is all the
                    // uniformity test needs to know about them.
                    let (u, v) = (u.clamp(-1e9, 1e9), v.clamp(-1e9, 1e9));
                    if u.is_finite() && v.is_finite() {
                        *slot = (fast_floor(u) as i32, fast_floor(v) as i32);
                    }
                }
                p += dx;
            }
        };
        fill_row(&mut top, y0);
        for y in y0..y1 {
            fill_row(&mut bottom, y + 1);
            let start = (y - win.y0) * win.width;
            let line = &mut buf[start..start + win.width];
            for (x, px) in (x0..x1).zip(&mut line[x0 - win.x0..x1 - win.x0]) {
                let i = x - x0;
                let corners = [top[i], top[i + 1], bottom[i], bottom[i + 1]];
                let v = if corners[1] == corners[0]
                    && corners[2] == corners[0]
                    && corners[3] == corners[0]
                    && corners[0] != INVALID
                {
                    Some(self.colour(corners[0].0 as i64, corners[0].1 as i64))
                } else {
                    self.uniform(&corners)
                };
                match v {
                    Some(v) if v.is_nan() => {}
                    Some(v) => *px = v,
                    None => {
                        *px = match (LENS, self.lens) {
                            (true, Some(lens)) => self.supersample_lens(lens, x, y, aa, *px),
                            _ => self.supersample(x, y, aa, *px),
                        }
                    }
                }
            }
            std::mem::swap(&mut top, &mut bottom);
        }
    }

    /// The cell of a homogeneous plane point (as `fill_row` computes it), [`INVALID`] behind.
    fn cell_at(&self, p: DVec3) -> (i32, i32) {
        if p.z > 1e-12 {
            let r = 1.0 / p.z;
            let u = ((p.x * r - self.origin.x) * (1.0 / self.cell.x)).clamp(-1e9, 1e9);
            let v = ((p.y * r - self.origin.y) * (1.0 / self.cell.y)).clamp(-1e9, 1e9);
            if u.is_finite() && v.is_finite() {
                return (fast_floor(u) as i32, fast_floor(v) as i32);
            }
        }
        INVALID
    }

    /// The colour of a pixel whose four corners lie in cells `corners`, when the whole footprint
    /// has one colour (NaN for transparent); `None` when it must be sub-sampled.
    ///
    /// Exact, not a heuristic: when all four corners lie in front of the camera, the footprint's
    /// preimage is the convex quadrilateral of the mapped corners, which lies inside the
    /// rectangle of cells spanned by them; if all those cells share a colour, so does the pixel.
    #[inline]
    fn uniform(&self, corners: &[(i32, i32); 4]) -> Option<f32> {
        let behind = corners.iter().filter(|&&c| c == INVALID).count();
        if behind == 4 {
            // The depth is affine over the pixel: behind at all four corners, behind everywhere.
            return Some(f32::NAN);
        }
        if behind > 0 {
            return None;
        }
        let cmin = corners.iter().map(|c| c.0).min()? as i64;
        let cmax = corners.iter().map(|c| c.0).max()? as i64;
        let rmin = corners.iter().map(|c| c.1).min()? as i64;
        let rmax = corners.iter().map(|c| c.1).max()? as i64;
        // Entirely outside the layer: transparent without looking at cells.
        if cmax < 0 || rmax < 0 || cmin >= self.cols as i64 || rmin >= self.rows as i64 {
            return Some(f32::NAN);
        }
        if cmax - cmin > 2 || rmax - rmin > 2 {
            return None;
        }
        let first = self.colour(cmin, rmin);
        for r in rmin..=rmax {
            for c in cmin..=cmax {
                let v = self.colour(c, r);
                if !(v == first || (v.is_nan() && first.is_nan())) {
                    return None;
                }
            }
        }
        Some(first)
    }

    /// Mean of `aa × aa` samples at the sub-cell centres of pixel `(x, y)`; samples that miss
    /// the layer take the value underneath.
    fn supersample(&self, x: usize, y: usize, aa: usize, under: f32) -> f32 {
        let step = 1.0 / aa as f64;
        // Homogeneous plane point of the first sample, stepped by homography columns.
        let first = self.hinv * DVec3::new(x as f64 + 0.5 * step, y as f64 + 0.5 * step, 1.0);
        let (dx, dy) = (self.hinv.x_axis * step, self.hinv.y_axis * step);
        let (icx, icy) = (1.0 / self.cell.x, 1.0 / self.cell.y);
        let mut sum = 0.0f32;
        let mut row = first;
        for _ in 0..aa {
            let mut p = row;
            for _ in 0..aa {
                let mut v = f32::NAN;
                if p.z > 1e-12 {
                    let r = 1.0 / p.z;
                    let u = (p.x * r - self.origin.x) * icx;
                    let w = (p.y * r - self.origin.y) * icy;
                    if u.abs() < 1e9 && w.abs() < 1e9 {
                        v = self.colour(fast_floor(u), fast_floor(w));
                    }
                }
                sum += if v.is_nan() { under } else { v };
                p += dx;
            }
            row += dy;
        }
        sum / (aa * aa) as f32
    }

    /// [`Self::supersample`] through the lens: the same sub-sample positions in the observed
    /// image, each looked up in ideal coordinates.
    fn supersample_lens(&self, lens: &LensMap, x: usize, y: usize, aa: usize, under: f32) -> f32 {
        let step = 1.0 / aa as f64;
        let (icx, icy) = (1.0 / self.cell.x, 1.0 / self.cell.y);
        let mut sum = 0.0f32;
        for j in 0..aa {
            for i in 0..aa {
                let q = lens.inside(x, y, (i as f64 + 0.5) * step, (j as f64 + 0.5) * step);
                let p = self.hinv * q.extend(1.0);
                let mut v = f32::NAN;
                if p.z > 1e-12 {
                    let r = 1.0 / p.z;
                    let u = (p.x * r - self.origin.x) * icx;
                    let w = (p.y * r - self.origin.y) * icy;
                    if u.abs() < 1e9 && w.abs() < 1e9 {
                        v = self.colour(fast_floor(u), fast_floor(w));
                    }
                }
                sum += if v.is_nan() { under } else { v };
            }
        }
        sum / (aa * aa) as f32
    }

    /// Pixel range `[x0, x1) × [y0, y1)` that can be touched, clipped to the image.
    fn pixel_bounds(&self, width: usize, height: usize) -> Option<(usize, usize, usize, usize)> {
        let w = self.cols as f64 * self.cell.x;
        let h = self.rows as f64 * self.cell.y;
        let o = self.origin;
        let pts = [
            o,
            o + DVec2::new(w, 0.0),
            o + DVec2::new(w, h),
            o + DVec2::new(0.0, h),
        ];
        let proj: Vec<DVec3> = pts.iter().map(|p| self.h * p.extend(1.0)).collect();
        let in_front = proj.iter().filter(|p| p.z > 1e-12).count();
        if in_front == 0 {
            return None;
        }
        let (mut x0, mut y0, mut x1, mut y1) = (0.0, 0.0, width as f64, height as f64);
        if let Some(lens) = self.lens {
            if in_front == 4 {
                if let Some(b) = lens_bounds(lens, &proj) {
                    (x0, y0, x1, y1) = b;
                }
            }
            // Otherwise the whole image: the per-pixel test decides.
            return (x0 < x1 && y0 < y1).then_some((
                x0 as usize,
                y0 as usize,
                x1 as usize,
                y1 as usize,
            ));
        }
        if in_front == 4 {
            let xs = proj.iter().map(|p| p.x / p.z);
            let ys = proj.iter().map(|p| p.y / p.z);
            x0 = xs.clone().fold(f64::INFINITY, f64::min).floor().max(0.0);
            x1 = xs
                .fold(f64::NEG_INFINITY, f64::max)
                .ceil()
                .min(width as f64);
            y0 = ys.clone().fold(f64::INFINITY, f64::min).floor().max(0.0);
            y1 = ys
                .fold(f64::NEG_INFINITY, f64::max)
                .ceil()
                .min(height as f64);
        }
        // Partly behind the camera: the projection is unbounded, so scan the whole image and
        // let the per-sample test decide.
        if !(x0 < x1 && y0 < y1) {
            return None;
        }
        Some((x0 as usize, y0 as usize, x1 as usize, y1 as usize))
    }
}

/// The observed pixel range of a layer whose four corners project (in front) to the ideal
/// points `proj`: the lens applied to points along the quad's edges, padded. `None` (scan the
/// whole image) when the quad leaves the region where the lens model is trusted, since the
/// distortion polynomial folds back far outside the image.
fn lens_bounds(lens: &LensMap, proj: &[DVec3]) -> Option<(f64, f64, f64, f64)> {
    let ideal: Vec<DVec2> = proj
        .iter()
        .map(|p| DVec2::new(p.x / p.z, p.y / p.z))
        .collect();
    if !ideal.iter().all(|&p| lens.in_valid(p)) {
        return None;
    }
    let cam = lens.camera();
    let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
    for i in 0..ideal.len() {
        let (a, b) = (ideal[i], ideal[(i + 1) % ideal.len()]);
        // A sample every 4 ideal pixels: between samples the bent edge strays by far less than
        // the padding.
        let n = ((a.distance(b) / 4.0).ceil() as usize).clamp(1, 1024);
        for k in 0..=n {
            let p = cam.distort(a.lerp(b, k as f64 / n as f64));
            lo = lo.min(p);
            hi = hi.max(p);
        }
    }
    let (w, h) = (lens.width as f64, lens.height as f64);
    Some((
        (lo.x - 2.0).floor().max(0.0),
        (lo.y - 2.0).floor().max(0.0),
        (hi.x + 2.0).ceil().min(w),
        (hi.y + 2.0).ceil().min(h),
    ))
}

/// Marks a pixel corner whose ray misses the plane (behind the camera or parallel to it).
const INVALID: (i32, i32) = (i32::MIN, i32::MIN);

/// `floor` without the libm call that baseline x86-64 (no SSE4.1) makes for `f64::floor`;
/// callers keep `|v| < 1e9`.
#[inline]
pub(crate) fn fast_floor(v: f64) -> i64 {
    let i = v as i64;
    if (i as f64) > v {
        i - 1
    } else {
        i
    }
}

/// The homography mapping each `src[i]` to `dst[i]` (DLT with `h33 = 1`, solved in f64), or `None`
/// when the points are degenerate (three on a line).
pub fn homography_from_points(src: [DVec2; 4], dst: [DVec2; 4]) -> Option<DMat3> {
    let mut a = [[0.0f64; 9]; 8];
    for i in 0..4 {
        let (x, y) = (src[i].x, src[i].y);
        let (u, v) = (dst[i].x, dst[i].y);
        a[2 * i] = [x, y, 1.0, 0.0, 0.0, 0.0, -u * x, -u * y, u];
        a[2 * i + 1] = [0.0, 0.0, 0.0, x, y, 1.0, -v * x, -v * y, v];
    }
    // Gaussian elimination with partial pivoting on the 8×8 system (last column = right side).
    for col in 0..8 {
        let piv = (col..8).max_by(|&p, &q| a[p][col].abs().total_cmp(&a[q][col].abs()))?;
        if a[piv][col].abs() < 1e-12 {
            return None;
        }
        a.swap(col, piv);
        let pivot = a[col];
        for (row, line) in a.iter_mut().enumerate() {
            if row != col {
                let f = line[col] / pivot[col];
                if f != 0.0 {
                    for (x, p) in line[col..].iter_mut().zip(&pivot[col..]) {
                        *x -= f * p;
                    }
                }
            }
        }
    }
    let h: Vec<f64> = (0..8).map(|i| a[i][8] / a[i][i]).collect();
    let m = DMat3::from_cols(
        DVec3::new(h[0], h[3], h[6]),
        DVec3::new(h[1], h[4], h[7]),
        DVec3::new(h[2], h[5], 1.0),
    );
    m.determinant().is_finite().then_some(m)
}

/// Applies a homography to a point (with the perspective divide that `DMat3::transform_point2`
/// does not do).
pub fn apply_homography(h: &DMat3, p: DVec2) -> DVec2 {
    let q = *h * p.extend(1.0);
    DVec2::new(q.x / q.z, q.y / q.z)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn homography_maps_the_four_points() {
        let src = [
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(0.0, 1.0),
        ];
        let dst = [
            DVec2::new(100.0, 120.0),
            DVec2::new(310.0, 90.0),
            DVec2::new(330.0, 400.0),
            DVec2::new(80.0, 350.0),
        ];
        let h = homography_from_points(src, dst).unwrap();
        for i in 0..4 {
            assert!((apply_homography(&h, src[i]) - dst[i]).length() < 1e-9);
        }
        let line = [DVec2::ZERO, DVec2::X, DVec2::X * 2.0, DVec2::Y];
        assert!(homography_from_points(line, dst).is_none());
    }
}

//! Stage 6: the plane-to-image homography from four corners (DLT solved in f64).
//!
//! A marker is a plane, so one 3×3 matrix maps its cell coordinates to pixels exactly under any
//! perspective. `glam`'s `transform_point2` would treat the matrix as affine; points are projected
//! with a 3-vector and divided by its third component instead.

use glam::{DMat3, DVec2, DVec3, Mat3, Vec2, Vec3};

/// Maps marker-plane coordinates to image pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Homography {
    m: DMat3,
    /// The same matrix in f32 for per-pixel sampling (plenty for coordinates below 10⁵).
    m32: Mat3,
}

/// Solves `a·x = b` (8×8) by Gaussian elimination with partial pivoting.
fn solve8(mut a: [[f64; 8]; 8], mut b: [f64; 8]) -> Option<[f64; 8]> {
    for col in 0..8 {
        let piv = (col..8).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))?;
        if a[piv][col].abs() < 1e-12 {
            return None;
        }
        a.swap(col, piv);
        b.swap(col, piv);
        for r in col + 1..8 {
            let f = a[r][col] / a[col][col];
            if f != 0.0 {
                let pivot_row = a[col];
                for (x, p) in a[r][col..].iter_mut().zip(&pivot_row[col..]) {
                    *x -= f * p;
                }
                b[r] -= f * b[col];
            }
        }
    }
    let mut x = [0f64; 8];
    for r in (0..8).rev() {
        let s: f64 = (r + 1..8).map(|k| a[r][k] * x[k]).sum();
        x[r] = (b[r] - s) / a[r][r];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

impl Homography {
    /// The homography taking each `src[i]` to `dst[i]`, or `None` for degenerate input
    /// (three collinear points, repeated points, non-finite values).
    pub fn from_points(src: [DVec2; 4], dst: [DVec2; 4]) -> Option<Homography> {
        // Condition the image side: centre on the centroid and scale to unit mean distance.
        let c = dst.iter().copied().sum::<DVec2>() / 4.0;
        let s = dst.iter().map(|p| p.distance(c)).sum::<f64>() / 4.0;
        if !(s > 1e-9 && s.is_finite()) {
            return None;
        }
        let d: Vec<DVec2> = dst.iter().map(|p| (*p - c) / s).collect();
        let mut a = [[0f64; 8]; 8];
        let mut b = [0f64; 8];
        for i in 0..4 {
            let (x, y) = (src[i].x, src[i].y);
            let (u, v) = (d[i].x, d[i].y);
            a[2 * i] = [x, y, 1.0, 0.0, 0.0, 0.0, -x * u, -y * u];
            b[2 * i] = u;
            a[2 * i + 1] = [0.0, 0.0, 0.0, x, y, 1.0, -x * v, -y * v];
            b[2 * i + 1] = v;
        }
        let h = solve8(a, b)?;
        let hn = DMat3::from_cols(
            DVec3::new(h[0], h[3], h[6]),
            DVec3::new(h[1], h[4], h[7]),
            DVec3::new(h[2], h[5], 1.0),
        );
        // Undo the conditioning: dst = c + s·dn.
        let t = DMat3::from_cols(
            DVec3::new(s, 0.0, 0.0),
            DVec3::new(0.0, s, 0.0),
            DVec3::new(c.x, c.y, 1.0),
        );
        Homography::from_matrix(t * hn)
    }

    /// Wraps a plane-to-image matrix; `None` unless finite.
    pub fn from_matrix(m: DMat3) -> Option<Homography> {
        m.is_finite().then(|| Homography {
            m,
            m32: m.as_mat3(),
        })
    }

    /// The 3×3 matrix (column-major, as glam stores it).
    pub fn matrix(&self) -> DMat3 {
        self.m
    }

    /// Maps the rectangle `[0, w] × [0, h]` (marker units) onto an image quad, corner `i` of the
    /// quad being (0,0), (w,0), (w,h), (0,h) in turn.
    pub fn from_rect_to_quad(w: f64, h: f64, quad: &[Vec2; 4]) -> Option<Homography> {
        let src = [
            DVec2::new(0.0, 0.0),
            DVec2::new(w, 0.0),
            DVec2::new(w, h),
            DVec2::new(0.0, h),
        ];
        let dst = quad.map(|p| p.as_dvec2());
        Self::from_points(src, dst)
    }

    /// Projects a point: multiply the 3-vector, divide by its third component.
    #[inline]
    pub fn project(&self, p: DVec2) -> DVec2 {
        let v = self.m * DVec3::new(p.x, p.y, 1.0);
        DVec2::new(v.x / v.z, v.y / v.z)
    }

    /// [`project`](Self::project) in f32 for pixel sampling.
    #[inline]
    pub fn project_f32(&self, x: f32, y: f32) -> Vec2 {
        let v = self.m32 * Vec3::new(x, y, 1.0);
        Vec2::new(v.x / v.z, v.y / v.z)
    }

    /// The image of `(x, y)` and the image-space derivatives along the plane's x and y there.
    #[inline]
    pub fn project_with_jacobian(&self, x: f32, y: f32) -> (Vec2, Vec2, Vec2) {
        let v = self.m32 * Vec3::new(x, y, 1.0);
        let iw = 1.0 / v.z;
        let p = Vec2::new(v.x * iw, v.y * iw);
        let (c0, c1) = (self.m32.x_axis, self.m32.y_axis);
        let dx = Vec2::new(c0.x - p.x * c0.z, c0.y - p.y * c0.z) * iw;
        let dy = Vec2::new(c1.x - p.x * c1.z, c1.y - p.y * c1.z) * iw;
        (p, dx, dy)
    }

    /// The image-to-plane map, `None` when singular.
    pub fn inverse(&self) -> Option<Homography> {
        let det = self.m.determinant();
        if det.abs() > 1e-15 && det.is_finite() {
            Homography::from_matrix(self.m.inverse())
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A skewed quad and the homography from a 12×12 rectangle to it.
    fn skewed() -> ([Vec2; 4], Homography) {
        let quad = [
            Vec2::new(100.2, 50.5),
            Vec2::new(400.7, 80.1),
            Vec2::new(380.0, 420.3),
            Vec2::new(90.9, 300.0),
        ];
        (
            quad,
            Homography::from_rect_to_quad(12.0, 12.0, &quad).unwrap(),
        )
    }

    #[test]
    fn maps_the_four_points_exactly_and_inverts() {
        let (quad, h) = skewed();
        let src = [(0.0, 0.0), (12.0, 0.0), (12.0, 12.0), (0.0, 12.0)];
        for (i, (x, y)) in src.iter().enumerate() {
            let p = h.project(DVec2::new(*x, *y));
            assert!(p.distance(quad[i].as_dvec2()) < 1e-3, "{p} vs {}", quad[i]);
        }
        // Perspective, not affine: the quad's centre is not the image of the rectangle's centre.
        let centre = h.project(DVec2::new(6.0, 6.0));
        let mean = quad.iter().map(|p| p.as_dvec2()).sum::<DVec2>() / 4.0;
        assert!(centre.distance(mean) > 1.0);
        let inv = h.inverse().unwrap();
        let back = inv.project(centre);
        assert!(back.distance(DVec2::new(6.0, 6.0)) < 1e-6);
    }

    #[test]
    fn jacobian_matches_finite_differences() {
        let (_, h) = skewed();
        for (x, y) in [(0.0, 0.0), (3.5, 7.25), (11.0, 2.0)] {
            let (p, jx, jy) = h.project_with_jacobian(x, y);
            assert!(p.distance(h.project_f32(x, y)) < 1e-3);
            let e = 1e-2;
            let fx = (h.project_f32(x + e, y) - h.project_f32(x - e, y)) / (2.0 * e);
            let fy = (h.project_f32(x, y + e) - h.project_f32(x, y - e)) / (2.0 * e);
            assert!(jx.distance(fx) < 1e-2 * fx.length(), "{jx} vs {fx}");
            assert!(jy.distance(fy) < 1e-2 * fy.length(), "{jy} vs {fy}");
        }
    }

    #[test]
    fn degenerate_input_is_none() {
        let same = [Vec2::new(5.0, 5.0); 4];
        assert!(Homography::from_rect_to_quad(1.0, 1.0, &same).is_none());
        let line = [
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(2.0, 0.0),
            Vec2::new(3.0, 0.0),
        ];
        assert!(Homography::from_rect_to_quad(1.0, 1.0, &line).is_none());
        let nan = [Vec2::new(f32::NAN, 0.0), Vec2::X, Vec2::ONE, Vec2::Y];
        assert!(Homography::from_rect_to_quad(1.0, 1.0, &nan).is_none());
    }
}

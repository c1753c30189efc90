//! Stage 5: sub-pixel corners from line fits to each side's edge.
//!
//! Contour pixels sit half a pixel inside the dark region (and `d` pixels off after decimation),
//! and a corner is where blur and aliasing are worst. A side's middle, though, is a long straight
//! dark-to-light edge: the gradient peak along its normal is found at many points on the full
//! image, a line is fitted through them (total least squares, one pass of outlier removal), and
//! neighbouring lines are intersected.

use glam::Vec2;
use image::{ImageBuffer, Luma};

use super::sample::bilinear;

/// How to search for the edge of each side (see the `refine_*` fields of
/// [`DetectorConfig`](super::DetectorConfig)).
#[derive(Debug, Clone, Copy)]
pub struct RefineParams {
    /// Search half-range along each side's normal, as a fraction of the cell measured across
    /// that side (the quad's extent perpendicular to it over `cells`), clamped to
    /// `min_px ..= max_px`.
    pub search_cells: f32,
    /// Least search half-range, pixels (keeps a small marker's search wide enough to find its
    /// edge).
    pub min_px: f32,
    /// Largest search half-range, pixels (keeps a large marker's search off neighbouring edges).
    pub max_px: f32,
    /// Cells across the marker, border included.
    pub cells: f32,
    /// Edge samples per side.
    pub samples: usize,
    /// Minimum fraction of samples that must find an edge.
    pub min_inliers: f32,
    /// How the edge is located on each profile.
    pub estimator: EdgeEstimator,
}

/// How the edge's position is found on each profile across it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum EdgeEstimator {
    /// AprilTag 3's: the centroid of the squared dark-to-light gradient (differences across
    /// ±1 px) over the whole search range. A neighbouring edge of the other sign (the border's
    /// inner edge) weighs nothing.
    Gradient,
    /// The integrated "darkness" between the levels 2 px either side of the steepest step: exact
    /// for an anti-aliased step with plateaus on both sides, biased when the border is thinner
    /// than that (small markers).
    Integral,
}

/// A line through `point` along unit `dir`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Line {
    /// A point on the line.
    pub point: Vec2,
    /// Unit direction along the line.
    pub dir: Vec2,
}

impl Line {
    /// Intersection with another line, `None` when (nearly) parallel.
    pub fn intersect(&self, o: &Line) -> Option<Vec2> {
        let den = self.dir.perp_dot(o.dir);
        if den.abs() < 1e-4 {
            return None;
        }
        let t = (o.point - self.point).perp_dot(o.dir) / den;
        Some(self.point + self.dir * t)
    }
}

/// Total-least-squares line through points; `None` for fewer than two distinct points.
pub fn fit_line(pts: &[Vec2]) -> Option<Line> {
    if pts.len() < 2 {
        return None;
    }
    let c = pts.iter().copied().sum::<Vec2>() / pts.len() as f32;
    let (mut sxx, mut sxy, mut syy) = (0.0f32, 0.0f32, 0.0f32);
    for p in pts {
        let d = *p - c;
        sxx += d.x * d.x;
        sxy += d.x * d.y;
        syy += d.y * d.y;
    }
    if sxx + syy <= 1e-9 {
        return None;
    }
    // Principal axis angle of the scatter matrix.
    let theta = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    Some(Line {
        point: c,
        dir: Vec2::new(theta.cos(), theta.sin()),
    })
}

/// Position (in pixels along `normal` from `p`) of the strongest dark-to-light step within
/// `±search`, with a parabolic sub-sample fit; `None` when there is no clear rising edge.
pub fn edge_along_normal<C: super::Pixels>(
    img: &ImageBuffer<Luma<u8>, C>,
    p: Vec2,
    normal: Vec2,
    search: f32,
    estimator: EdgeEstimator,
) -> Option<f32> {
    const STEP: f32 = 0.5;
    let n = ((search / STEP).ceil() as i32).clamp(1, 200);
    // Profile at s = k·STEP for k in −n−1 ..= n+1. Refinement searches a few pixels, so the
    // profile fits a short array; zeroing the longest one (403 values) on every call was a
    // tenth of the stage.
    let len = (2 * n + 3) as usize;
    let mut short = [0f32; 64];
    let mut long = Vec::new();
    let prof: &mut [f32] = if len <= short.len() {
        &mut short[..len]
    } else {
        long.resize(len, 0.0);
        &mut long
    };
    for (i, v) in prof.iter_mut().enumerate() {
        let s = (i as i32 - n - 1) as f32 * STEP;
        let q = p + normal * s;
        *v = bilinear(img, q.x, q.y);
    }
    let (lo, hi) = prof[..len]
        .iter()
        .fold((f32::MAX, f32::MIN), |(a, b), &v| (a.min(v), b.max(v)));
    if hi - lo < 8.0 {
        return None;
    }
    // Derivative at interior samples 1..len-1.
    let deriv = |i: usize| prof[i + 1] - prof[i - 1];
    let mut best = (0usize, 0f32);
    for i in 1..len - 1 {
        let d = deriv(i);
        if d > best.1 {
            best = (i, d);
        }
    }
    let (i, d) = best;
    // Need a real step: at least a quarter of the profile's range per pixel.
    if i == 0 || d < 0.25 * (hi - lo) {
        return None;
    }
    if estimator == EdgeEstimator::Gradient {
        // AprilTag 3's estimator: the centroid of the squared rising gradient (over ±1 px).
        let (mut mn, mut mc) = (0.0f32, 0.0f32);
        for j in 2..len - 2 {
            let g = prof[j + 2] - prof[j - 2];
            if g <= 0.0 {
                continue;
            }
            let wgt = g * g;
            mn += wgt * (j as f32 - n as f32 - 1.0) * STEP;
            mc += wgt;
        }
        return (mc > 0.0).then(|| mn / mc);
    }
    // Sub-pixel: integrate the "darkness" between the levels a little way either side of the
    // steepest step. A box-filtered (anti-aliased) step integrates to exactly its position, and a
    // symmetric blur does not move it.
    let m = 4usize;
    let a = i.saturating_sub(m);
    let b = (i + m).min(len - 1);
    let (pa, pb) = (prof[a], prof[b]);
    if pb - pa < 0.25 * (hi - lo) {
        return None;
    }
    let mut dark = 0.0;
    for j in a..b {
        let v = 0.5 * (prof[j] + prof[j + 1]);
        dark += ((pb - v) / (pb - pa)).clamp(0.0, 1.0);
    }
    let pos = a as f32 + dark;
    Some((pos - n as f32 - 1.0) * STEP)
}

/// Edge points of the side from `a` to `b` of a clockwise quad (dark inside, light outside).
pub fn side_edge_points<C: super::Pixels>(
    img: &ImageBuffer<Luma<u8>, C>,
    a: Vec2,
    b: Vec2,
    search: f32,
    prm: &RefineParams,
    out: &mut Vec<Vec2>,
) {
    out.clear();
    let t = (b - a).normalize_or_zero();
    if t == Vec2::ZERO {
        return;
    }
    let outward = Vec2::new(t.y, -t.x);
    let n = prm.samples.max(2);
    for k in 0..n {
        let f = 0.1 + 0.8 * (k as f32 + 0.5) / n as f32;
        let p = a.lerp(b, f);
        if let Some(s) = edge_along_normal(img, p, outward, search, prm.estimator) {
            out.push(p + outward * s);
        }
    }
}

fn fit_robust(pts: &mut Vec<Vec2>) -> Option<Line> {
    let l = fit_line(pts)?;
    let normal = l.dir.perp();
    let mut res: Vec<f32> = pts
        .iter()
        .map(|p| (*p - l.point).dot(normal).abs())
        .collect();
    let mut sorted = res.clone();
    sorted.sort_by(|a, b| a.total_cmp(b));
    let med = sorted[sorted.len() / 2];
    let cut = (3.0 * med).max(0.5);
    let mut i = 0;
    pts.retain(|_| {
        let keep = res[i] <= cut;
        i += 1;
        keep
    });
    res.clear();
    fit_line(pts)
}

/// Refines the corners of a clockwise quad on the full-resolution image. Sides whose edge cannot
/// be found keep the line through their first-estimate corners.
pub fn refine_corners<C: super::Pixels>(
    img: &ImageBuffer<Luma<u8>, C>,
    q: &[Vec2; 4],
    prm: &RefineParams,
) -> [Vec2; 4] {
    let mut pts = Vec::with_capacity(prm.samples);
    let mut lines = [Line {
        point: Vec2::ZERO,
        dir: Vec2::X,
    }; 4];
    let mut max_search = 0.0f32;
    for i in 0..4 {
        let (a, b) = (q[i], q[(i + 1) % 4]);
        // The marker's extent across this side: from its line to the opposite side's midpoint.
        let n = (b - a).normalize_or_zero().perp();
        let across = (0.5 * (q[(i + 2) % 4] + q[(i + 3) % 4]) - a).dot(n).abs();
        let search = (prm.search_cells * across / prm.cells.max(1.0))
            .min(prm.max_px)
            .max(prm.min_px);
        max_search = max_search.max(search);
        side_edge_points(img, a, b, search, prm, &mut pts);
        let need = ((prm.samples as f32 * prm.min_inliers).ceil() as usize).max(2);
        let fitted = if pts.len() >= need {
            fit_robust(&mut pts).filter(|_| pts.len() >= need)
        } else {
            None
        };
        lines[i] = fitted.unwrap_or(Line {
            point: a,
            dir: (b - a).normalize_or(Vec2::X),
        });
    }
    let mut out = *q;
    for i in 0..4 {
        // Corner i is where side i−1 ends and side i starts.
        if let Some(p) = lines[(i + 3) % 4].intersect(&lines[i]) {
            if p.distance(q[i]) <= 3.0 * max_search + 2.0 {
                out[i] = p;
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::GrayImage;

    /// A dark square with exact anti-aliased edges (area coverage by supersampling).
    fn square(c: [Vec2; 4], w: u32, h: u32) -> GrayImage {
        GrayImage::from_fn(w, h, |x, y| {
            let mut inside = 0;
            for sy in 0..8 {
                for sx in 0..8 {
                    let p = Vec2::new(
                        x as f32 + (sx as f32 + 0.5) / 8.0,
                        y as f32 + (sy as f32 + 0.5) / 8.0,
                    );
                    if (0..4).all(|i| (c[(i + 1) % 4] - c[i]).perp_dot(p - c[i]) >= 0.0) {
                        inside += 1;
                    }
                }
            }
            image::Luma([(230.0 - 200.0 * inside as f32 / 64.0).round() as u8])
        })
    }

    #[test]
    fn rough_corners_become_sub_pixel() {
        let truth = [
            Vec2::new(20.3, 15.7),
            Vec2::new(70.6, 22.2),
            Vec2::new(64.1, 72.9),
            Vec2::new(14.8, 66.4),
        ];
        let img = square(truth, 90, 90);
        let rough = [
            truth[0] + Vec2::new(1.5, 1.2),
            truth[1] + Vec2::new(-1.4, 1.6),
            truth[2] + Vec2::new(-1.0, -1.7),
            truth[3] + Vec2::new(1.8, -0.9),
        ];
        let prm = RefineParams {
            search_cells: 1.0,
            min_px: 3.0,
            max_px: 3.0,
            cells: 12.0,
            samples: 24,
            min_inliers: 0.5,
            estimator: EdgeEstimator::Gradient,
        };
        let r = refine_corners(&img, &rough, &prm);
        for i in 0..4 {
            assert!(
                r[i].distance(truth[i]) < 0.15,
                "corner {i}: {} vs {}",
                r[i],
                truth[i]
            );
        }
    }

    #[test]
    fn flat_image_keeps_the_first_estimate() {
        let img = GrayImage::from_pixel(50, 50, image::Luma([128]));
        let q = [
            Vec2::new(10.0, 10.0),
            Vec2::new(40.0, 10.0),
            Vec2::new(40.0, 40.0),
            Vec2::new(10.0, 40.0),
        ];
        let prm = RefineParams {
            search_cells: 1.0,
            min_px: 3.0,
            max_px: 3.0,
            cells: 12.0,
            samples: 16,
            min_inliers: 0.5,
            estimator: EdgeEstimator::Gradient,
        };
        let r = refine_corners(&img, &q, &prm);
        for i in 0..4 {
            assert!(r[i].distance(q[i]) < 1e-3);
        }
    }

    #[test]
    fn line_fit_and_intersection() {
        let pts: Vec<Vec2> = (0..10)
            .map(|i| Vec2::new(i as f32, 2.0 * i as f32 + 1.0))
            .collect();
        let l = fit_line(&pts).unwrap();
        assert!((l.dir.y / l.dir.x - 2.0).abs() < 1e-4);
        let h = Line {
            point: Vec2::new(0.0, 5.0),
            dir: Vec2::X,
        };
        let p = l.intersect(&h).unwrap();
        assert!(p.distance(Vec2::new(2.0, 5.0)) < 1e-4);
        assert!(h.intersect(&h).is_none());
        assert!(fit_line(&[Vec2::ONE, Vec2::ONE]).is_none());
    }
}

//! Stage 4: quad candidates from outer borders.
//!
//! Douglas–Peucker on a closed contour starts from an arbitrary point, which can leave a corner
//! several pixels off; splitting the contour at two of its corners first (the point farthest from
//! any point of a convex shape is a vertex, and so is the point farthest from that one) makes both
//! halves open chains whose ends are true corners. Each half must then reduce to at most two
//! segments, the four vertices must form a convex, clockwise quad of plausible size and shape, and
//! the region must hold white children. Every quad passing these tests is a candidate.

use glam::Vec2;
use imageproc::point::Point;

use super::contours::ContourSet;

/// A quad candidate at the resolution of the search image.
#[derive(Debug, Clone, PartialEq)]
pub struct Quad {
    /// Corners clockwise in the image (y down), in continuous pixel coordinates (pixel (x, y)
    /// covers [x, x+1) × [y, y+1)).
    pub corners: [Vec2; 4],
    /// Index of the contour in its [`ContourSet`].
    pub contour: usize,
    /// Number of white regions directly inside.
    pub children: usize,
    /// The corners are the largest quad on the border's convex hull ([`hull_quad`]), not a
    /// Douglas–Peucker fit.
    pub from_hull: bool,
}

/// Limits a quad must meet, in pixels of the search image (from the quad fields of
/// [`DetectorConfig`](super::DetectorConfig), scaled to that image).
#[derive(Debug, Clone, Copy)]
pub struct QuadLimits {
    /// Shortest accepted side, pixels.
    pub min_side: f32,
    /// Largest accepted area, square pixels.
    pub max_area: f32,
    /// Largest longest-to-shortest side ratio.
    pub max_side_ratio: f32,
    /// Least number of white regions directly inside.
    pub min_children: usize,
    /// Quads with fewer search-image pixels per cell than this need no children: at that size
    /// the white cells blur into the dark region and leave no hole.
    pub children_min_cell_px: f32,
    /// Cells along a side, border included (to turn a side length into a cell size).
    pub cells: f32,
    /// Polygon simplification tolerance as a fraction of the contour's length.
    pub epsilon_frac: f32,
    /// Child depth to count (1 normally, 2 on Canny edges).
    pub child_depth: usize,
    /// A border that is no quad by Douglas–Peucker but holds white regions is still a candidate
    /// when the largest quad on its convex hull covers this fraction of the hull (0 = never).
    pub hull_min_fill: f32,
}

/// Twice the signed area; positive for a polygon that runs clockwise on screen (y down).
pub fn signed_area2(p: &[Vec2]) -> f32 {
    let n = p.len();
    (0..n).map(|i| p[i].perp_dot(p[(i + 1) % n])).sum()
}

/// True if the four corners form a strictly convex quad in either direction.
pub fn is_convex(c: &[Vec2; 4]) -> bool {
    let mut sign = 0.0f32;
    for i in 0..4 {
        let a = c[(i + 1) % 4] - c[i];
        let b = c[(i + 2) % 4] - c[(i + 1) % 4];
        let z = a.perp_dot(b);
        if z == 0.0 || !z.is_finite() {
            return false;
        }
        if sign == 0.0 {
            sign = z.signum();
        } else if z.signum() != sign {
            return false;
        }
    }
    true
}

fn farthest_from(points: &[Point<i32>], from: Point<i32>) -> usize {
    let mut best = (0usize, -1i64);
    for (i, p) in points.iter().enumerate() {
        let (dx, dy) = ((p.x - from.x) as i64, (p.y - from.y) as i64);
        let d = dx * dx + dy * dy;
        if d > best.1 {
            best = (i, d);
        }
    }
    best.0
}

/// Fits a quad to a closed contour, or `None` when it is not one.
pub fn fit_quad(points: &[Point<i32>], epsilon: f64) -> Option<[Vec2; 4]> {
    let verts = dp_vertices(points, epsilon, 4)?;
    if verts.len() != 4 {
        return None;
    }
    let mut q = [verts[0], verts[1], verts[2], verts[3]];
    if signed_area2(&q) < 0.0 {
        q.reverse();
    }
    Some(q)
}

/// The vertices of a closed contour simplified by Douglas–Peucker (tolerance `epsilon`, at
/// least half a pixel), in pixel-centre coordinates: the contour split at two of its corners,
/// each half simplified. `None` when the first half already has more than `max_first` points
/// (most clutter fails there, before the second half is simplified).
fn dp_vertices(points: &[Point<i32>], epsilon: f64, max_first: usize) -> Option<Vec<Vec2>> {
    if points.len() < 8 || epsilon.is_nan() {
        return None;
    }
    let eps = epsilon.max(0.5);
    let a = farthest_from(points, points[0]);
    let b = farthest_from(points, points[a]);
    if a == b {
        return None;
    }
    let n = points.len();
    // Chain a → b and b → a (wrapping), both including their end points.
    let chain = |from: usize, to: usize| -> Vec<Point<i32>> {
        let len = (to + n - from) % n + 1;
        (0..len).map(|k| points[(from + k) % n]).collect()
    };
    let c1 = chain(a, b);
    let c2 = chain(b, a);
    if c1.len() < 2 || c2.len() < 2 {
        return None;
    }
    let p1 = imageproc::geometry::approximate_polygon_dp(&c1, eps, false);
    // Each chain gives its end points and the corners between them; four corners in all need
    // p1.len() + p2.len() = 6 with p2.len() ≥ 2.
    if p1.len() > max_first {
        return None;
    }
    let p2 = imageproc::geometry::approximate_polygon_dp(&c2, eps, false);
    Some(
        p1[..p1.len() - 1]
            .iter()
            .chain(&p2[..p2.len() - 1])
            .map(|p| Vec2::new(p.x as f32 + 0.5, p.y as f32 + 0.5))
            .collect(),
    )
}

/// Whether a simplified outline covers at least [`HULL_MIN_SOLIDITY`] of its convex hull: a
/// marker's notches are shallow, the outlines of overlapping clutter are not. Without it, on the
/// cluttered renders of the envelope sweep the hull quads add 46 % more candidates and 7 % more
/// time (0.6 keeps one more real marker, sa1 242 of realphotos2, for 7 % against 5.5 %).
fn solid(verts: &[Vec2]) -> bool {
    let h = convex_hull(verts);
    signed_area2(verts).abs() >= HULL_MIN_SOLIDITY * signed_area2(&h).abs()
}

/// See [`solid`].
const HULL_MIN_SOLIDITY: f32 = 0.75;

/// Most vertices the first half of a border may keep under Douglas–Peucker for the border to
/// be tried as a hull quad: a marker's four corners and a notch or two between them.
const HULL_MAX_FIRST: usize = 6;

/// Checks size, shape and convexity of a clockwise quad.
pub fn plausible(q: &[Vec2; 4], lim: &QuadLimits) -> bool {
    if !is_convex(q) {
        return false;
    }
    let sides: Vec<f32> = (0..4).map(|i| q[i].distance(q[(i + 1) % 4])).collect();
    let min = sides.iter().copied().fold(f32::INFINITY, f32::min);
    let max = sides.iter().copied().fold(0.0, f32::max);
    let area = signed_area2(q) / 2.0;
    min >= lim.min_side && max <= lim.max_side_ratio * min && area <= lim.max_area && area > 0.0
}

/// Every quad candidate among the outer borders of `set`.
pub fn quad_candidates(set: &ContourSet, lim: &QuadLimits) -> Vec<Quad> {
    let mut out = Vec::new();
    for i in set.outer() {
        let pts = set.points_of(i);
        // An 8-connected border of a quad with sides ≥ min_side has at least ~2.8·min_side points.
        if (pts.len() as f32) < 2.8 * lim.min_side {
            continue;
        }
        let children = set.descendants_at(i, lim.child_depth);
        // The perimeter is about the point count (8-connected steps of 1 or √2).
        let big = pts.len() as f32 / 4.0 / lim.cells >= lim.children_min_cell_px;
        if children < lim.min_children && big {
            continue;
        }
        let eps = lim.epsilon_frac as f64 * pts.len() as f64;
        let hull_ok = lim.hull_min_fill > 0.0 && children >= lim.min_children.max(1);
        let Some(verts) = dp_vertices(pts, eps, if hull_ok { HULL_MAX_FIRST } else { 4 }) else {
            continue;
        };
        // A marker's outline with a notch (a white cell next to the border, blurred into the
        // quiet zone) or a border broken by the threshold is no quad to Douglas–Peucker, but the
        // convex hull of the simplified outline still is one.
        let corners = if verts.len() == 4 {
            let mut q = [verts[0], verts[1], verts[2], verts[3]];
            if signed_area2(&q) < 0.0 {
                q.reverse();
            }
            plausible(&q, lim).then_some((q, false))
        } else if hull_ok && solid(&verts) {
            hull_quad(&verts, lim.hull_min_fill)
                .filter(|q| plausible(q, lim))
                .map(|q| (q, true))
        } else {
            None
        };
        if let Some((corners, from_hull)) = corners {
            out.push(Quad {
                corners,
                contour: i,
                children,
                from_hull,
            });
        }
    }
    out
}

/// The largest quad whose corners are vertices of the convex hull of `points`, clockwise, when it
/// covers at least `min_fill` of the hull's area; `None` otherwise.
pub fn hull_quad(points: &[Vec2], min_fill: f32) -> Option<[Vec2; 4]> {
    let hull = convex_hull(points);
    let n = hull.len();
    if n < 4 {
        return None;
    }
    let at = |i: usize| hull[i % n];
    let tri = |a: usize, b: usize, c: usize| (at(b) - at(a)).perp_dot(at(c) - at(a)).abs();
    let hull_area = signed_area2(&hull).abs();
    if hull_area.is_nan() || hull_area <= 0.0 {
        return None;
    }
    // For each pair of opposite corners (i, k), the best third corner between them and the best
    // fourth beyond k: on a convex polygon each triangle's area is unimodal along the chain, so
    // both pointers only move forward as k does.
    let mut best = (0.0f32, [0usize; 4]);
    for i in 0..n {
        let mut j = i + 1;
        let mut l = i + 3;
        for k in i + 2..i + n - 1 {
            while j + 1 < k && tri(i, j + 1, k) >= tri(i, j, k) {
                j += 1;
            }
            l = l.max(k + 1);
            while l + 1 < i + n && tri(k, l + 1, i) >= tri(k, l, i) {
                l += 1;
            }
            let a = tri(i, j, k) + tri(k, l, i);
            if a > best.0 {
                best = (a, [i % n, j % n, k % n, l % n]);
            }
        }
    }
    if best.0 < min_fill * hull_area {
        return None;
    }
    let mut q = best.1.map(|i| hull[i]);
    if signed_area2(&q) < 0.0 {
        q.reverse();
    }
    Some(q)
}

/// Convex hull of a few points (Andrew's monotone chain), without collinear points.
fn convex_hull(points: &[Vec2]) -> Vec<Vec2> {
    let mut p: Vec<Vec2> = points.to_vec();
    p.sort_unstable_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross = |o: Vec2, a: Vec2, b: Vec2| (a - o).perp_dot(b - o);
    let mut h: Vec<Vec2> = Vec::with_capacity(2 * p.len());
    for &q in p.iter() {
        while h.len() >= 2 && cross(h[h.len() - 2], h[h.len() - 1], q) <= 0.0 {
            h.pop();
        }
        h.push(q);
    }
    let lower = h.len() + 1;
    for &q in p.iter().rev().skip(1) {
        while h.len() >= lower && cross(h[h.len() - 2], h[h.len() - 1], q) <= 0.0 {
            h.pop();
        }
        h.push(q);
    }
    h.pop();
    h
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::detect::contours::find_contours;
    use image::GrayImage;

    fn limits() -> QuadLimits {
        QuadLimits {
            min_side: 10.0,
            max_area: 1e9,
            max_side_ratio: 4.0,
            min_children: 1,
            children_min_cell_px: 0.0,
            cells: 12.0,
            epsilon_frac: 0.03,
            child_depth: 1,
            hull_min_fill: 0.0,
        }
    }

    /// Binary image of a filled convex polygon ring (foreground between outer and inner polygon).
    fn ring(corners: [Vec2; 4], w: u32, h: u32) -> GrayImage {
        let centre = corners.iter().copied().sum::<Vec2>() / 4.0;
        let inner: Vec<Vec2> = corners
            .iter()
            .map(|&c| centre + (c - centre) * 0.6)
            .collect();
        let inside = |p: Vec2, poly: &[Vec2]| {
            let s = (0..4).map(|i| (poly[(i + 1) % 4] - poly[i]).perp_dot(p - poly[i]));
            let v: Vec<f32> = s.collect();
            v.iter().all(|&z| z >= 0.0) || v.iter().all(|&z| z <= 0.0)
        };
        GrayImage::from_fn(w, h, |x, y| {
            let p = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
            image::Luma([if inside(p, &corners) && !inside(p, &inner) {
                255
            } else {
                0
            }])
        })
    }

    #[test]
    fn rotated_and_skewed_quads_are_found_with_corners_near_truth() {
        let cases = [
            [
                Vec2::new(20.0, 20.0),
                Vec2::new(80.0, 20.0),
                Vec2::new(80.0, 80.0),
                Vec2::new(20.0, 80.0),
            ],
            [
                Vec2::new(50.0, 10.0),
                Vec2::new(90.0, 50.0),
                Vec2::new(50.0, 90.0),
                Vec2::new(10.0, 50.0),
            ],
            [
                Vec2::new(15.0, 30.0),
                Vec2::new(85.0, 12.0),
                Vec2::new(70.0, 88.0),
                Vec2::new(30.0, 70.0),
            ],
        ];
        for truth in cases {
            let set = find_contours(&ring(truth, 100, 100));
            let quads = quad_candidates(&set, &limits());
            assert_eq!(quads.len(), 1, "{truth:?}");
            let q = &quads[0];
            assert!(signed_area2(&q.corners) > 0.0, "clockwise");
            for t in truth {
                let d = q
                    .corners
                    .iter()
                    .map(|c| c.distance(t))
                    .fold(f32::INFINITY, f32::min);
                assert!(d < 2.0, "corner {t} off by {d}: {:?}", q.corners);
            }
        }
    }

    #[test]
    fn shapes_that_are_not_quads_are_rejected() {
        // A disc ring (not four corners) and a triangle.
        let disc = GrayImage::from_fn(100, 100, |x, y| {
            let r = ((x as f32 - 50.0).powi(2) + (y as f32 - 50.0).powi(2)).sqrt();
            image::Luma([if (20.0..40.0).contains(&r) { 255 } else { 0 }])
        });
        assert!(quad_candidates(&find_contours(&disc), &limits()).is_empty());
        let tri = ring(
            [
                Vec2::new(20.0, 80.0),
                Vec2::new(50.0, 10.0),
                Vec2::new(50.0, 10.5),
                Vec2::new(80.0, 80.0),
            ],
            100,
            100,
        );
        assert!(quad_candidates(&find_contours(&tri), &limits()).is_empty());
        // A filled quad without any white child.
        let solid = GrayImage::from_fn(100, 100, |x, y| {
            image::Luma([if (20..80).contains(&x) && (20..80).contains(&y) {
                255
            } else {
                0
            }])
        });
        assert!(quad_candidates(&find_contours(&solid), &limits()).is_empty());
        // Too small and too elongated.
        let small = ring(
            [
                Vec2::new(20.0, 20.0),
                Vec2::new(27.0, 20.0),
                Vec2::new(27.0, 27.0),
                Vec2::new(20.0, 27.0),
            ],
            50,
            50,
        );
        assert!(quad_candidates(&find_contours(&small), &limits()).is_empty());
        let thin = ring(
            [
                Vec2::new(5.0, 20.0),
                Vec2::new(95.0, 20.0),
                Vec2::new(95.0, 40.0),
                Vec2::new(5.0, 40.0),
            ],
            100,
            60,
        );
        assert!(quad_candidates(&find_contours(&thin), &limits()).is_empty());
    }

    #[test]
    fn convexity() {
        let sq = [Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y];
        assert!(is_convex(&sq));
        let dart = [
            Vec2::ZERO,
            Vec2::new(2.0, 0.0),
            Vec2::new(0.5, 0.5),
            Vec2::new(0.0, 2.0),
        ];
        assert!(!is_convex(&dart));
        assert!(!is_convex(&[Vec2::ZERO; 4]));
        assert!(fit_quad(&[], 1.0).is_none());
    }

    #[test]
    fn a_notched_outline_gives_the_quad_of_its_hull() {
        // A square whose outline has a deep notch (a white cell blurred into the quiet zone):
        // Douglas–Peucker keeps the notch, the largest quad on the hull is the square.
        let mut img = GrayImage::new(60, 60);
        for y in 10..50u32 {
            for x in 10..50u32 {
                let notch = (24..32).contains(&x) && y < 18;
                let hole = (20..40).contains(&x) && (24..40).contains(&y);
                if !notch && !hole {
                    img.put_pixel(x, y, image::Luma([255]));
                }
            }
        }
        let set = find_contours(&img);
        let plain = quad_candidates(&set, &limits());
        assert!(plain.is_empty(), "{plain:?}");
        let with_hull = QuadLimits {
            hull_min_fill: 0.9,
            ..limits()
        };
        let q = quad_candidates(&set, &with_hull);
        assert_eq!(q.len(), 1, "{q:?}");
        assert!(q[0].from_hull);
        for c in [(10.5, 10.5), (49.5, 10.5), (49.5, 49.5), (10.5, 49.5)] {
            let c = Vec2::new(c.0, c.1);
            assert!(q[0].corners.iter().any(|p| p.distance(c) < 1.0), "{q:?}");
        }
        // An L-shaped region (two overlapping bars) is no quad even through its hull.
        let mut l = GrayImage::new(60, 60);
        for y in 10..50u32 {
            for x in 10..50u32 {
                if (x < 22 || y > 38) && !((13..19).contains(&x) && (13..30).contains(&y)) {
                    l.put_pixel(x, y, image::Luma([255]));
                }
            }
        }
        assert!(quad_candidates(&find_contours(&l), &with_hull).is_empty());
        // The hull of a regular octagon's vertices holds no quad covering 90 % of it.
        let oct: Vec<Vec2> = (0..8)
            .map(|k| {
                let a = k as f32 * std::f32::consts::FRAC_PI_4;
                Vec2::new(30.0 + 20.0 * a.cos(), 30.0 + 20.0 * a.sin())
            })
            .collect();
        assert!(hull_quad(&oct, 0.9).is_none());
        assert!(hull_quad(&oct, 0.7).is_some());
    }
}

//! Where a marker is: its 6-DoF pose from the four outer corners of its black border, its printed
//! size and the camera.
//!
//! 1. The corners are undistorted to normalised rays ([`Camera::ray`]).
//! 2. IPPE (Collins & Bartoli, "Infinitesimal Plane-based Pose Estimation", IJCV 2014) gives both
//!    rotations of the planar ambiguity in closed form from the homography's first-order
//!    behaviour at the marker's centre; each gets its least-squares translation.
//! 3. Levenberg–Marquardt refines both on the reprojection error in observed pixels, through the
//!    lens (6 parameters, 8 residuals, a few iterations).
//! 4. The solution with the smaller error comes first; the ratio of the two errors says how
//!    sure that choice is.
//!
//! # Conventions (AprilTag's)
//! - **Camera frame**: x right, y down, z forward.
//! - **Marker frame**: origin at the centre of the outer border, x toward the printed right edge,
//!   y toward the printed bottom edge, z = x × y, into the printed face. A marker seen head-on
//!   and upright has the identity rotation.
//! - `corners[0..4]` are the outer border corners starting from the marker frame's top-left
//!   (−w/2, −h/2) and running clockwise in the image, as [`crate::detect::Detection`] holds them:
//!   the printed orientation after recognition ([`crate::detect::Detection::rotated_to_print`]),
//!   the observed one otherwise (the pose is then right up to a quarter turn about z).
//! - The pose maps marker points to camera points: `p_cam = rotation · p_marker + translation`.
//!
//! # Cost
//! 14 µs per marker through a pinhole, 21 µs through the Tello's lens (criterion medians on the
//! loaded 2-core machine, `cargo bench --bench detect -- pose`); nothing allocates.

use glam::{DMat3, DVec2, DVec3, Vec2};

use super::homography::Homography;
use super::lsq::{cholesky_solve, rotation_from_vector, skew};
use super::Detection;
use crate::camera::Camera;
use crate::grid::GridSize;

/// The outer border's extent in metres: `width` along corner 0 → 1, `height` along 0 → 3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MarkerSize {
    /// Extent along corner 0 → 1, metres.
    pub width: f64,
    /// Extent along corner 0 → 3, metres.
    pub height: f64,
}

impl MarkerSize {
    /// A square border `size_m` on a side.
    pub fn square(size_m: f64) -> Self {
        MarkerSize {
            width: size_m,
            height: size_m,
        }
    }

    /// The border of a marker printed with `printed` data cells and `size_m` across its columns
    /// (as `render` prints it: the height is `size_m · (rows + 2)/(cols + 2)`), read as a
    /// `rows × cols` grid: a non-square marker read turned by a quarter turn has its corner
    /// 0 → 1 edge across the printed rows.
    pub fn for_grid(size_m: f64, printed: GridSize, rows: usize, cols: usize) -> Self {
        let cell = size_m / (printed.cols as f64 + 2.0);
        MarkerSize {
            width: cell * (cols as f64 + 2.0),
            height: cell * (rows as f64 + 2.0),
        }
    }

    /// The four corners in the marker frame (z = 0), in the order of `corners`.
    pub fn corners(&self) -> [DVec3; 4] {
        let (w, h) = (self.width / 2.0, self.height / 2.0);
        [
            DVec3::new(-w, -h, 0.0),
            DVec3::new(w, -h, 0.0),
            DVec3::new(w, h, 0.0),
            DVec3::new(-w, h, 0.0),
        ]
    }
}

/// One pose of the marker in the camera frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solution {
    /// Marker → camera rotation.
    pub rotation: DMat3,
    /// The marker's centre in the camera frame, metres.
    pub translation: DVec3,
    /// RMS distance between the observed corners and this pose's projection, pixels.
    pub reproj_px: f64,
}

/// The pose of a marker: the better solution of the planar ambiguity and the other one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MarkerPose {
    /// The solution with the smaller reprojection error.
    pub best: Solution,
    /// The other solution of the planar ambiguity (`None` when it falls behind the camera).
    pub alternative: Option<Solution>,
    /// `best.reproj_px / alternative.reproj_px`, in [0, 1]: near 0 the choice is clear, near 1
    /// both explain the corners equally well (a small or far marker seen nearly head-on, where
    /// the two solutions are also close to each other). 0 without an alternative.
    pub ambiguity: f64,
}

/// Why no pose came out.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PoseError {
    /// A size that is not positive and finite.
    #[error("marker size must be a positive number of metres (got {width} x {height})")]
    BadSize {
        /// The width given.
        width: f64,
        /// The height given.
        height: f64,
    },
    /// Corners that define no plane: not finite, repeated, collinear or not convex.
    #[error("the corners are degenerate (not finite, repeated, collinear or not a convex quad)")]
    Degenerate,
    /// Both solutions put the marker behind the camera.
    #[error("no pose puts the marker in front of the camera")]
    BehindCamera,
}

impl MarkerPose {
    /// The best solution's rotation, marker frame to camera frame.
    pub fn rotation(&self) -> DMat3 {
        self.best.rotation
    }
    /// The best solution's translation: the marker's centre in the camera frame, metres.
    pub fn translation(&self) -> DVec3 {
        self.best.translation
    }
    /// Distance from the camera centre to the marker centre, metres.
    pub fn distance(&self) -> f64 {
        self.best.translation.length()
    }
    /// Horizontal angle of the marker centre from the optical axis, degrees (positive: right).
    pub fn bearing_deg(&self) -> f64 {
        let t = self.best.translation;
        t.x.atan2(t.z).to_degrees()
    }
    /// Vertical angle of the marker centre from the optical axis, degrees (positive: up).
    pub fn elevation_deg(&self) -> f64 {
        let t = self.best.translation;
        (-t.y).atan2(t.x.hypot(t.z)).to_degrees()
    }
    /// How far the marker is turned about the camera's vertical axis from facing it squarely,
    /// degrees: positive when its right edge is farther away (`render`'s `yaw_deg`). Turning
    /// the camera counter-clockwise (seen from above, y down) by this angle makes it look
    /// along the marker's normal.
    pub fn yaw_deg(&self) -> f64 {
        let z = self.best.rotation.z_axis;
        (-z.x).atan2(z.z).to_degrees()
    }
    /// Unit normal out of the printed face (toward the side it is read from), camera frame.
    pub fn normal(&self) -> DVec3 {
        -self.best.rotation.z_axis
    }
    /// The point `distance` metres in front of the marker's centre along its normal, camera
    /// frame: where to stop to face it from that distance.
    pub fn standoff(&self, distance: f64) -> DVec3 {
        self.best.translation + self.normal() * distance
    }
    /// The camera centre in the marker frame.
    pub fn camera_in_marker(&self) -> DVec3 {
        -(self.best.rotation.transpose() * self.best.translation)
    }
}

/// The pose of a detection of a marker printed `size_m` across its columns with `printed` data
/// cells (see [`MarkerSize::for_grid`] for non-square grids).
pub fn estimate_detection(
    det: &Detection,
    size_m: f64,
    printed: GridSize,
    camera: &Camera,
) -> Result<MarkerPose, PoseError> {
    let size = MarkerSize::for_grid(size_m, printed, det.rows, det.cols);
    estimate(&det.corners, size, camera)
}

/// The pose from four image corners (see the module docs for their order).
pub fn estimate(
    corners: &[Vec2; 4],
    size: MarkerSize,
    camera: &Camera,
) -> Result<MarkerPose, PoseError> {
    estimate_f64(&corners.map(|c| c.as_dvec2()), size, camera)
}

/// [`estimate`] with f64 corners.
pub fn estimate_f64(
    corners: &[DVec2; 4],
    size: MarkerSize,
    camera: &Camera,
) -> Result<MarkerPose, PoseError> {
    if !(size.width > 0.0 && size.height > 0.0 && size.width.is_finite() && size.height.is_finite())
    {
        return Err(PoseError::BadSize {
            width: size.width,
            height: size.height,
        });
    }
    if corners.iter().any(|c| !c.is_finite()) || !convex_with_area(corners) {
        return Err(PoseError::Degenerate);
    }
    let rays = corners.map(|c| camera.ray(c));
    if rays.iter().any(|r| !r.is_finite()) {
        return Err(PoseError::Degenerate);
    }
    let model = size.corners();
    let (r1, r2) = ippe_rotations(&rays, size).ok_or(PoseError::Degenerate)?;
    let mut sols: Vec<Solution> = [r1, r2]
        .into_iter()
        .filter_map(|r| {
            let t = translation_for(&r, &model, &rays)?;
            let (rotation, translation) = refine(camera, &model, corners, r, t);
            let reproj_px = rms_error(camera, &model, corners, &rotation, translation);
            (translation.z > 0.0 && reproj_px.is_finite()).then_some(Solution {
                rotation,
                translation,
                reproj_px,
            })
        })
        .collect();
    sols.sort_by(|a, b| a.reproj_px.total_cmp(&b.reproj_px));
    let mut it = sols.into_iter();
    let best = it.next().ok_or(PoseError::BehindCamera)?;
    let alternative = it.next();
    let ambiguity = match &alternative {
        Some(a) if a.reproj_px > 0.0 => (best.reproj_px / a.reproj_px).min(1.0),
        Some(_) => 1.0,
        None => 0.0,
    };
    Ok(MarkerPose {
        best,
        alternative,
        ambiguity,
    })
}

/// A convex quad (either winding) with an area of at least a square pixel hundredth.
fn convex_with_area(q: &[DVec2; 4]) -> bool {
    let cross = |i: usize| {
        let (a, b, c) = (q[i], q[(i + 1) % 4], q[(i + 2) % 4]);
        (b - a).perp_dot(c - b)
    };
    let s: [f64; 4] = [cross(0), cross(1), cross(2), cross(3)];
    let area: f64 = (0..4).map(|i| q[i].perp_dot(q[(i + 1) % 4])).sum::<f64>() / 2.0;
    (s.iter().all(|&v| v > 0.0) || s.iter().all(|&v| v < 0.0)) && area.abs() > 1e-2
}

/// The two IPPE rotations for normalised image points `rays` of the model corners.
fn ippe_rotations(rays: &[DVec2; 4], size: MarkerSize) -> Option<(DMat3, DMat3)> {
    // Homography from the model plane (metres) to normalised image coordinates, solved on a
    // unit-scale rectangle for conditioning.
    let a = size.height / size.width;
    let canon = [
        DVec2::new(-1.0, -a),
        DVec2::new(1.0, -a),
        DVec2::new(1.0, a),
        DVec2::new(-1.0, a),
    ];
    let hc = Homography::from_points(canon, *rays)?.matrix();
    let s = 2.0 / size.width;
    let h = hc * DMat3::from_diagonal(DVec3::new(s, s, 1.0));
    let h22 = h.z_axis.z;
    if !h22.is_finite() || h22.abs() <= 1e-300 {
        return None;
    }
    // Image of the model origin and the homography's Jacobian there.
    let v = DVec2::new(h.z_axis.x / h22, h.z_axis.y / h22);
    let jc = |c: DVec3| DVec2::new(c.x - c.z * v.x, c.y - c.z * v.y) / h22;
    let (j0, j1) = (jc(h.x_axis), jc(h.y_axis)); // columns of J
                                                 // Rv: a rotation taking the optical axis to the line of sight through v.
    let ray = DVec3::new(v.x, v.y, 1.0).normalize();
    let sin = ray.truncate().length();
    let rv = if sin > 1e-12 {
        let axis = DVec3::new(-ray.y, ray.x, 0.0) / sin;
        DMat3::from_axis_angle(axis, sin.atan2(ray.z))
    } else {
        DMat3::IDENTITY
    };
    // B = first two columns of [I | −v]·Rv (its third column is zero by construction).
    let row0 = DVec3::new(1.0, 0.0, -v.x);
    let row1 = DVec3::new(0.0, 1.0, -v.y);
    let (b00, b01) = (row0.dot(rv.x_axis), row0.dot(rv.y_axis));
    let (b10, b11) = (row1.dot(rv.x_axis), row1.dot(rv.y_axis));
    let det = b00 * b11 - b01 * b10;
    if !det.is_finite() || det.abs() <= 1e-15 {
        return None;
    }
    // A = B⁻¹·J (2×2, entries aRC).
    let (i00, i01, i10, i11) = (b11 / det, -b01 / det, -b10 / det, b00 / det);
    let a00 = i00 * j0.x + i01 * j0.y;
    let a10 = i10 * j0.x + i11 * j0.y;
    let a01 = i00 * j1.x + i01 * j1.y;
    let a11 = i10 * j1.x + i11 * j1.y;
    // Largest singular value of A: 1/depth of the marker's centre.
    let (p, q, r) = (
        a00 * a00 + a10 * a10,
        a00 * a01 + a10 * a11,
        a01 * a01 + a11 * a11,
    );
    let gamma = (0.5 * (p + r + ((p - r) * (p - r) + 4.0 * q * q).sqrt())).sqrt();
    if !gamma.is_finite() || gamma <= 1e-15 {
        return None;
    }
    let (r00, r01, r10, r11) = (a00 / gamma, a01 / gamma, a10 / gamma, a11 / gamma);
    // Complete the 2×2 block to a rotation: b = ±(√h00, sign(h01)·√h11), h = I − R̃ᵀR̃.
    let h00 = 1.0 - r00 * r00 - r10 * r10;
    let h01 = -r00 * r01 - r10 * r11;
    let h11 = 1.0 - r01 * r01 - r11 * r11;
    let b0 = h00.max(0.0).sqrt();
    let b1 = h11.max(0.0).sqrt() * if h01 < 0.0 { -1.0 } else { 1.0 };
    let complete = |sign: f64| {
        let c0 = DVec3::new(r00, r10, sign * b0);
        let c1 = DVec3::new(r01, r11, sign * b1);
        rv * orthonormal(c0, c1)
    };
    let (ra, rb) = (complete(1.0), complete(-1.0));
    (ra.is_finite() && rb.is_finite()).then_some((ra, rb))
}

/// The rotation nearest to having columns `c0`, `c1` (Gram–Schmidt, symmetric in the two).
pub(crate) fn orthonormal(c0: DVec3, c1: DVec3) -> DMat3 {
    let (c0, c1) = (c0.normalize_or_zero(), c1.normalize_or_zero());
    let e = c0.dot(c1) / 2.0;
    let x = (c0 - c1 * e).normalize_or_zero();
    let y = (c1 - c0 * e).normalize_or_zero();
    let z = x.cross(y).normalize_or_zero();
    let y = z.cross(x);
    DMat3::from_cols(x, y, z)
}

/// The translation minimising the algebraic error for rotation `r`: each ray `u` gives
/// `X − u_x·Z = 0` and `Y − u_y·Z = 0` for the camera point `r·p + t`, linear in `t`.
fn translation_for(r: &DMat3, model: &[DVec3; 4], rays: &[DVec2; 4]) -> Option<DVec3> {
    let mut n = [0.0f64; 9];
    let mut g = [0.0f64; 3];
    for (p, u) in model.iter().zip(rays) {
        let q = *r * *p;
        for (row, ui, qi) in [
            (DVec3::new(1.0, 0.0, -u.x), u.x, q.x),
            (DVec3::new(0.0, 1.0, -u.y), u.y, q.y),
        ] {
            // row · t = −(q_i − u_i·q_z)
            let rhs = -(qi - ui * q.z);
            let rr = row.to_array();
            for a in 0..3 {
                for b in 0..3 {
                    n[a * 3 + b] += rr[a] * rr[b];
                }
                g[a] += rr[a] * rhs;
            }
        }
    }
    cholesky_solve(&mut n, &mut g, 3).then(|| DVec3::from_array(g))
}

/// Observed-pixel residuals of the four corners and their 2×6 Jacobians (rotation increment
/// applied on the left, then translation).
fn residuals(
    cam: &Camera,
    model: &[DVec3; 4],
    obs: &[DVec2; 4],
    r: &DMat3,
    t: DVec3,
    jac: Option<&mut [[f64; 6]; 8]>,
) -> [f64; 8] {
    let mut res = [0.0; 8];
    let mut jrows = [[0.0f64; 6]; 8];
    for i in 0..4 {
        let rp = *r * model[i];
        let x = rp + t;
        let iz = 1.0 / x.z;
        let n = DVec2::new(x.x * iz, x.y * iz);
        let (d, [jx, jy]) = if cam.is_distorted() {
            cam.distort_normalized_jacobian(n)
        } else {
            (n, [DVec2::X, DVec2::Y])
        };
        let px = cam.to_pixel(d);
        res[2 * i] = px.x - obs[i].x;
        res[2 * i + 1] = px.y - obs[i].y;
        // d pixel / d X = diag(f) · J_lens · dn/dX, dn/dX = (1/Z)[1 0 −n_x; 0 1 −n_y].
        let dn = [
            DVec3::new(iz, 0.0, -n.x * iz),
            DVec3::new(0.0, iz, -n.y * iz),
        ];
        let dpx = [
            (dn[0] * jx.x + dn[1] * jy.x) * cam.fx,
            (dn[0] * jx.y + dn[1] * jy.y) * cam.fy,
        ];
        // dX/dω = −[r·p]×, dX/dt = I.
        let m = -skew(rp);
        for (k, row) in dpx.iter().enumerate() {
            let dw = m.transpose() * *row; // row · m, as a column
            jrows[2 * i + k] = [dw.x, dw.y, dw.z, row.x, row.y, row.z];
        }
    }
    if let Some(j) = jac {
        *j = jrows;
    }
    res
}

fn rms_error(cam: &Camera, model: &[DVec3; 4], obs: &[DVec2; 4], r: &DMat3, t: DVec3) -> f64 {
    let res = residuals(cam, model, obs, r, t, None);
    (res.iter().map(|v| v * v).sum::<f64>() / 4.0).sqrt()
}

/// Levenberg–Marquardt on the reprojection error from `(r, t)`.
fn refine(
    cam: &Camera,
    model: &[DVec3; 4],
    obs: &[DVec2; 4],
    mut r: DMat3,
    mut t: DVec3,
) -> (DMat3, DVec3) {
    let mut jac = [[0.0f64; 6]; 8];
    let mut res = residuals(cam, model, obs, &r, t, Some(&mut jac));
    let mut cost: f64 = res.iter().map(|v| v * v).sum();
    let mut lambda = 1e-3;
    for _ in 0..30 {
        if !cost.is_finite() || cost < 1e-20 {
            break;
        }
        let mut n = [0.0f64; 36];
        let mut g = [0.0f64; 6];
        for (row, e) in jac.iter().zip(res) {
            for a in 0..6 {
                for b in a..6 {
                    n[a * 6 + b] += row[a] * row[b];
                }
                g[a] -= row[a] * e;
            }
        }
        for a in 0..6 {
            for b in 0..a {
                n[a * 6 + b] = n[b * 6 + a];
            }
        }
        let mut improved = false;
        for _ in 0..8 {
            let mut m = n;
            for a in 0..6 {
                m[a * 6 + a] += lambda * n[a * 6 + a].max(1e-12);
            }
            let mut step = g;
            if !cholesky_solve(&mut m, &mut step, 6) {
                lambda *= 10.0;
                continue;
            }
            let r2 = rotation_from_vector(DVec3::new(step[0], step[1], step[2])) * r;
            let t2 = t + DVec3::new(step[3], step[4], step[5]);
            let mut jac2 = [[0.0f64; 6]; 8];
            let res2 = residuals(cam, model, obs, &r2, t2, Some(&mut jac2));
            let cost2: f64 = res2.iter().map(|v| v * v).sum();
            if cost2.is_finite() && cost2 <= cost {
                let small =
                    step.iter().map(|v| v * v).sum::<f64>() < 1e-22 || cost - cost2 <= 1e-12 * cost;
                (r, t, res, jac, cost) = (r2, t2, res2, jac2, cost2);
                lambda = (lambda * 0.1).max(1e-9);
                improved = !small;
                break;
            }
            lambda *= 10.0;
        }
        if !improved {
            break;
        }
    }
    (r, t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::detect::lsq::rotation_angle_deg;

    /// Marker → camera rotation of `render`'s `Pose::Camera` angles.
    fn render_rotation(yaw: f64, pitch: f64, roll: f64) -> DMat3 {
        DMat3::from_rotation_y((-yaw).to_radians())
            * DMat3::from_rotation_x((-pitch).to_radians())
            * DMat3::from_rotation_z(roll.to_radians())
    }

    fn project(cam: &Camera, size: MarkerSize, r: &DMat3, t: DVec3) -> [DVec2; 4] {
        size.corners().map(|p| cam.project(*r * p + t))
    }

    #[test]
    fn exact_corners_give_the_exact_pose_for_both_lenses() {
        let lens = Camera {
            k1: -0.2,
            k2: 0.05,
            p1: 0.001,
            p2: -0.002,
            ..Camera::tello()
        };
        let mut checked = 0;
        for cam in [Camera::tello(), Camera::tello_calibrated(), lens] {
            for (yaw, pitch, roll, t) in [
                (0.0, 0.0, 0.0, DVec3::new(0.0, 0.0, 1.0)),
                (30.0, -20.0, 10.0, DVec3::new(0.1, -0.05, 2.0)),
                (-55.0, 10.0, 170.0, DVec3::new(-0.3, 0.2, 1.2)),
                (5.0, 60.0, -45.0, DVec3::new(0.5, 0.3, 3.0)),
                (70.0, 0.0, 90.0, DVec3::new(0.0, 0.0, 0.4)),
            ] {
                for size in [
                    MarkerSize::square(0.2),
                    MarkerSize {
                        width: 0.2,
                        height: 0.12,
                    },
                ] {
                    let r = render_rotation(yaw, pitch, roll);
                    let c = project(&cam, size, &r, t);
                    let p = estimate_f64(&c, size, &cam).unwrap();
                    assert!(
                        p.translation().distance(t) < 1e-7 * t.length(),
                        "{yaw} {pitch} {roll}: {} vs {t}",
                        p.translation()
                    );
                    assert!(rotation_angle_deg(&p.rotation(), &r) < 1e-5);
                    assert!(p.best.reproj_px < 1e-6, "{}", p.best.reproj_px);
                    let alt = p.alternative.expect("two solutions");
                    assert!(alt.reproj_px >= p.best.reproj_px);
                    assert!(p.ambiguity <= 1.0);
                    checked += 1;
                }
            }
        }
        assert_eq!(checked, 30);
    }

    #[test]
    fn conventions_are_apriltags() {
        // Head-on and upright: identity rotation, marker straight ahead.
        let cam = Camera::tello();
        let size = MarkerSize::square(0.2);
        let c = project(&cam, size, &DMat3::IDENTITY, DVec3::new(0.0, 0.0, 2.0));
        let p = estimate_f64(&c, size, &cam).unwrap();
        assert!(rotation_angle_deg(&p.rotation(), &DMat3::IDENTITY) < 1e-6);
        assert!(p.normal().distance(-DVec3::Z) < 1e-9);
        assert!((p.distance() - 2.0).abs() < 1e-9);
        // Off to the right and up: bearing positive, elevation positive.
        let t = DVec3::new(0.5, -0.3, 2.0);
        let c = project(&cam, size, &DMat3::IDENTITY, t);
        let p = estimate_f64(&c, size, &cam).unwrap();
        assert!((p.bearing_deg() - 0.25f64.atan().to_degrees()).abs() < 1e-6);
        assert!(p.elevation_deg() > 8.0);
        // Right edge farther (render yaw +25): yaw_deg +25; standoff is in front of the face.
        let r = render_rotation(25.0, 0.0, 0.0);
        let c = project(&cam, size, &r, DVec3::new(0.0, 0.0, 2.0));
        let p = estimate_f64(&c, size, &cam).unwrap();
        assert!((p.yaw_deg() - 25.0).abs() < 1e-6, "{}", p.yaw_deg());
        let s = p.standoff(1.0);
        assert!((s - p.translation()).dot(p.normal()) > 0.99 && s.z < 2.0);
        assert!(
            p.camera_in_marker().z < 0.0,
            "the camera is on the printed side (−z)"
        );
    }

    #[test]
    fn degenerate_input_is_an_error_not_a_panic() {
        let cam = Camera::tello();
        let size = MarkerSize::square(0.2);
        let sq = [
            DVec2::new(400.0, 300.0),
            DVec2::new(500.0, 300.0),
            DVec2::new(500.0, 400.0),
            DVec2::new(400.0, 400.0),
        ];
        assert!(estimate_f64(&sq, size, &cam).is_ok());
        let cases: Vec<[DVec2; 4]> = vec![
            [DVec2::new(1.0, 1.0); 4],
            [
                sq[0],
                sq[1],
                DVec2::new(600.0, 300.0),
                DVec2::new(700.0, 300.0),
            ],
            [sq[0], sq[2], sq[1], sq[3]], // self-crossing
            [sq[0], sq[1], DVec2::new(450.0, 320.0), sq[3]], // concave
            [sq[0], sq[1], sq[2], DVec2::new(f64::NAN, 0.0)],
            [sq[0], sq[1], sq[2], DVec2::new(f64::INFINITY, 0.0)],
            [
                DVec2::ZERO,
                DVec2::new(1e-3, 0.0),
                DVec2::new(1e-3, 1e-3),
                DVec2::new(0.0, 1e-3),
            ],
        ];
        for c in &cases {
            assert_eq!(
                estimate_f64(c, size, &cam),
                Err(PoseError::Degenerate),
                "{c:?}"
            );
        }
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                estimate_f64(&sq, MarkerSize::square(bad), &cam),
                Err(PoseError::BadSize { .. })
            ));
        }
        // Huge and far-off corners: an answer or an error, never a panic.
        let wild = [
            DVec2::new(-1e9, -1e9),
            DVec2::new(1e9, -1e9),
            DVec2::new(1e9, 1e9),
            DVec2::new(-1e9, 1e9),
        ];
        let _ = estimate_f64(&wild, size, &cam);
        let _ = estimate_f64(&wild, size, &Camera::tello_calibrated());
    }

    #[test]
    fn non_square_grids_use_the_rectangular_border() {
        let printed = GridSize::new(4, 8).unwrap();
        // 8 columns across 0.2 m: cells of 0.02 m, border 0.2 × 0.12 m.
        let s = MarkerSize::for_grid(0.2, printed, 4, 8);
        assert!((s.width - 0.2).abs() < 1e-12 && (s.height - 0.12).abs() < 1e-12);
        // Read a quarter turn away: corner 0 → 1 runs across the printed rows.
        let t = MarkerSize::for_grid(0.2, printed, 8, 4);
        assert!((t.width - 0.12).abs() < 1e-12 && (t.height - 0.2).abs() < 1e-12);
    }
}

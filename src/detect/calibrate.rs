//! Camera calibration from photos of a printed sheet of markers whose layout is known: the
//! detections of each photo are matched to the sheet by their bits, and the corners' model
//! (sheet) and image positions give the camera.
//!
//! Zhang's method ("A flexible new technique for camera calibration", PAMI 2000): a homography
//! per photo, the closed-form intrinsics from their constraints on the image of the absolute conic
//! (zero skew), each photo's pose from its homography; then Levenberg–Marquardt over the
//! intrinsics, the distortion (k1, k2, p1, p2; k3 stays 0, as OpenCV's `CALIB_FIX_K3`: a sheet
//! of markers has too few points near the image corners to pin it) and every photo's pose, on the
//! reprojection error of every corner.

use glam::{DMat3, DVec2, DVec3};

use super::lsq::{cholesky_solve, rotation_from_vector, skew, symmetric_eigen};
use super::pose::orthonormal;
use super::{reorder_corners, Detection};
use crate::camera::Camera;
use crate::grid::BitGrid;

/// Fewest usable photos accepted (Zhang needs 3; the distortion and a stable principal point
/// need more).
pub const MIN_VIEWS: usize = 6;
/// Fewest markers of the sheet a photo must show to be used.
pub const MIN_MARKERS_PER_VIEW: usize = 2;

/// One marker of the target: its bits as printed and its outer corners on the sheet (metres,
/// x right, y down; printed top-left first, clockwise).
#[derive(Debug, Clone, PartialEq)]
pub struct TargetMarker {
    /// The bits as printed, to tell the markers of the page apart.
    pub grid: BitGrid,
    /// Outer border corners on the sheet, metres: the model points the calibration fits.
    pub corners: [DVec2; 4],
}

/// The markers of one printed page.
#[derive(Debug, Clone, PartialEq)]
pub struct Target {
    /// Every marker on the page; each has its own bits, so a photo of part of it still matches.
    pub markers: Vec<TargetMarker>,
}

/// The model (sheet, metres) and image (pixels) position of each matched corner of one photo.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct View {
    /// Pairs of (sheet position in metres, image position in pixels).
    pub points: Vec<(DVec2, DVec2)>,
    /// Markers of the target found in the photo.
    pub markers: usize,
}

impl Target {
    /// Matches detections to the target's markers by exact bits over the four rotations; each
    /// matched detection gives its four corners in the printed orientation.
    pub fn match_view(&self, detections: &[Detection]) -> View {
        let mut view = View::default();
        let mut used = vec![false; self.markers.len()];
        for d in detections {
            let hit = self.markers.iter().enumerate().find_map(|(i, m)| {
                (0..4u8)
                    .find(|&k| !used[i] && d.bits == m.grid.rotated(k as i32))
                    .map(|k| (i, k))
            });
            if let Some((i, k)) = hit {
                used[i] = true;
                let c = reorder_corners(d.corners, k);
                for (model, img) in self.markers[i].corners.iter().zip(c) {
                    view.points.push((*model, img.as_dvec2()));
                }
                view.markers += 1;
            }
        }
        view
    }
}

/// A calibrated camera and how well it explains the photos.
#[derive(Debug, Clone, PartialEq)]
pub struct Calibration {
    /// The fitted camera, at the photos' size.
    pub camera: Camera,
    /// RMS reprojection error over every corner, pixels.
    pub rms_px: f64,
    /// RMS per photo, in the order given.
    pub view_rms_px: Vec<f64>,
    /// Corners used over all photos.
    pub points: usize,
}

/// Why a set of photos cannot calibrate a camera.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CalibrationError {
    /// Too few photos read enough markers to calibrate.
    #[error("{got} usable photo(s), at least {need} are needed: take 10–30 photos of the flat sheet from different angles, each showing at least {MIN_MARKERS_PER_VIEW} of its markers whole")]
    TooFewViews {
        /// Photos that could be used.
        got: usize,
        /// Photos needed.
        need: usize,
    },
    /// The photos leave the camera undetermined (all taken from one angle, say); says which fit
    /// failed.
    #[error("the photos do not pin the camera down ({0}): tilt the sheet 20–45° toward different sides between photos, and fill much of the frame")]
    Degenerate(String),
}

/// Least-squares homography (DLT with h33 = 1 on conditioned points) taking `src` to `dst`.
fn homography_lsq(pairs: &[(DVec2, DVec2)]) -> Option<DMat3> {
    let cond = |pts: &mut dyn Iterator<Item = DVec2>| {
        let v: Vec<DVec2> = pts.collect();
        let c = v.iter().copied().sum::<DVec2>() / v.len() as f64;
        let s = v.iter().map(|p| p.distance(c)).sum::<f64>() / v.len() as f64;
        (c, if s > 0.0 { 1.0 / s } else { 0.0 })
    };
    let (cs, ss) = cond(&mut pairs.iter().map(|p| p.0));
    let (cd, sd) = cond(&mut pairs.iter().map(|p| p.1));
    if ss == 0.0 || sd == 0.0 {
        return None;
    }
    let mut n = [0.0f64; 64];
    let mut g = [0.0f64; 8];
    for (a, b) in pairs {
        let (x, y) = ((a.x - cs.x) * ss, (a.y - cs.y) * ss);
        let (u, v) = ((b.x - cd.x) * sd, (b.y - cd.y) * sd);
        for (row, rhs) in [
            ([x, y, 1.0, 0.0, 0.0, 0.0, -x * u, -y * u], u),
            ([0.0, 0.0, 0.0, x, y, 1.0, -x * v, -y * v], v),
        ] {
            for i in 0..8 {
                for j in 0..8 {
                    n[i * 8 + j] += row[i] * row[j];
                }
                g[i] += row[i] * rhs;
            }
        }
    }
    if !cholesky_solve(&mut n, &mut g, 8) {
        return None;
    }
    let hn = DMat3::from_cols(
        DVec3::new(g[0], g[3], g[6]),
        DVec3::new(g[1], g[4], g[7]),
        DVec3::new(g[2], g[5], 1.0),
    );
    let ts = DMat3::from_cols(
        DVec3::new(ss, 0.0, 0.0),
        DVec3::new(0.0, ss, 0.0),
        DVec3::new(-ss * cs.x, -ss * cs.y, 1.0),
    );
    let td_inv = DMat3::from_cols(
        DVec3::new(1.0 / sd, 0.0, 0.0),
        DVec3::new(0.0, 1.0 / sd, 0.0),
        DVec3::new(cd.x, cd.y, 1.0),
    );
    let h = td_inv * hn * ts;
    h.is_finite().then_some(h)
}

/// Zhang's closed form with zero skew: (fx, fy, cx, cy) from the homographies.
fn zhang_intrinsics(hs: &[DMat3], width: u32, height: u32) -> Result<DMat3, CalibrationError> {
    // Condition the image side: centred, about unit scale.
    let s = 2.0 / (width.max(height) as f64);
    let t = DMat3::from_cols(
        DVec3::new(s, 0.0, 0.0),
        DVec3::new(0.0, s, 0.0),
        DVec3::new(-s * width as f64 / 2.0, -s * height as f64 / 2.0, 1.0),
    );
    let mut m = [0.0f64; 25];
    for h in hs {
        let h = t * *h;
        let c = [h.x_axis, h.y_axis, h.z_axis];
        // b = (B11, B22, B13, B23, B33), B12 = 0.
        let v = |i: usize, j: usize| {
            let (a, b) = (c[i], c[j]);
            [
                a.x * b.x,
                a.y * b.y,
                a.z * b.x + a.x * b.z,
                a.z * b.y + a.y * b.z,
                a.z * b.z,
            ]
        };
        let v12 = v(0, 1);
        let (v11, v22) = (v(0, 0), v(1, 1));
        let d: Vec<f64> = (0..5).map(|k| v11[k] - v22[k]).collect();
        for row in [v12.to_vec(), d] {
            for i in 0..5 {
                for j in 0..5 {
                    m[i * 5 + j] += row[i] * row[j];
                }
            }
        }
    }
    let (vals, vecs) = symmetric_eigen(&m, 5);
    if vals[1].is_nan() || vals[1] <= 1e-12 * vals[4].abs().max(1e-300) {
        return Err(CalibrationError::Degenerate(
            "the sheet looks the same in every photo".into(),
        ));
    }
    let mut b = vecs[0].clone();
    if b[0] < 0.0 {
        b.iter_mut().for_each(|x| *x = -*x);
    }
    let (b11, b22, b13, b23, b33) = (b[0], b[1], b[2], b[3], b[4]);
    let v0 = -b23 / b22;
    let lambda = b33 - b13 * b13 / b11 + v0 * b23;
    let alpha = (lambda / b11).sqrt();
    let beta = (lambda / b22).sqrt();
    let u0 = -b13 * alpha * alpha / lambda;
    if ![alpha, beta, u0, v0].iter().all(|x| x.is_finite()) || alpha <= 0.0 || beta <= 0.0 {
        return Err(CalibrationError::Degenerate(
            "no focal length fits the photos".into(),
        ));
    }
    let k_cond = DMat3::from_cols(
        DVec3::new(alpha, 0.0, 0.0),
        DVec3::new(0.0, beta, 0.0),
        DVec3::new(u0, v0, 1.0),
    );
    Ok(t.inverse() * k_cond)
}

/// The pose of a view from its homography and K.
fn view_pose(h: &DMat3, k_inv: &DMat3) -> Option<(DMat3, DVec3)> {
    let (a, b, c) = (*k_inv * h.x_axis, *k_inv * h.y_axis, *k_inv * h.z_axis);
    let mut l = 1.0 / a.length();
    if (c * l).z < 0.0 {
        l = -l;
    }
    let r = orthonormal(a * l, b * l);
    let t = c * l;
    (r.is_finite() && t.is_finite() && t.z > 0.0).then_some((r, t))
}

/// Residuals of one point and, when asked, its Jacobian: 8 intrinsic then 6 pose columns.
#[inline]
fn point_residual(
    cam: &Camera,
    r: &DMat3,
    t: DVec3,
    model: DVec2,
    obs: DVec2,
    jac: Option<&mut [[f64; 14]; 2]>,
) -> DVec2 {
    let rp = *r * DVec3::new(model.x, model.y, 0.0);
    let x = rp + t;
    let iz = 1.0 / x.z;
    let n = DVec2::new(x.x * iz, x.y * iz);
    let (d, [jx, jy]) = cam.distort_normalized_jacobian(n);
    let px = cam.to_pixel(d);
    if let Some(j) = jac {
        let r2 = n.length_squared();
        let (xn, yn) = (n.x, n.y);
        let (fx, fy) = (cam.fx, cam.fy);
        // Intrinsics: fx, fy, cx, cy, k1, k2, p1, p2.
        j[0][..8].copy_from_slice(&[
            d.x,
            0.0,
            1.0,
            0.0,
            fx * xn * r2,
            fx * xn * r2 * r2,
            fx * 2.0 * xn * yn,
            fx * (r2 + 2.0 * xn * xn),
        ]);
        j[1][..8].copy_from_slice(&[
            0.0,
            d.y,
            0.0,
            1.0,
            fy * yn * r2,
            fy * yn * r2 * r2,
            fy * (r2 + 2.0 * yn * yn),
            fy * 2.0 * xn * yn,
        ]);
        let dn = [
            DVec3::new(iz, 0.0, -n.x * iz),
            DVec3::new(0.0, iz, -n.y * iz),
        ];
        let dpx = [
            (dn[0] * jx.x + dn[1] * jy.x) * fx,
            (dn[0] * jx.y + dn[1] * jy.y) * fy,
        ];
        let m = -skew(rp);
        for k in 0..2 {
            let dw = m.transpose() * dpx[k];
            j[k][8..].copy_from_slice(&[dw.x, dw.y, dw.z, dpx[k].x, dpx[k].y, dpx[k].z]);
        }
    }
    px - obs
}

fn total_cost(cam: &Camera, poses: &[(DMat3, DVec3)], views: &[&View]) -> f64 {
    views
        .iter()
        .zip(poses)
        .flat_map(|(v, (r, t))| {
            v.points
                .iter()
                .map(move |&(m, o)| point_residual(cam, r, *t, m, o, None).length_squared())
        })
        .sum()
}

fn with_intrinsics(cam: &Camera, p: &[f64]) -> Camera {
    Camera {
        fx: p[0],
        fy: p[1],
        cx: p[2],
        cy: p[3],
        k1: p[4],
        k2: p[5],
        p1: p[6],
        p2: p[7],
        k3: 0.0,
        ..*cam
    }
}

/// Calibrates a `width × height` camera from photos of a flat target; photos with fewer than
/// [`MIN_MARKERS_PER_VIEW`] markers are left out (their RMS is NaN).
pub fn calibrate(views: &[View], width: u32, height: u32) -> Result<Calibration, CalibrationError> {
    let usable: Vec<usize> = (0..views.len())
        .filter(|&i| views[i].markers >= MIN_MARKERS_PER_VIEW)
        .collect();
    if usable.len() < MIN_VIEWS {
        return Err(CalibrationError::TooFewViews {
            got: usable.len(),
            need: MIN_VIEWS,
        });
    }
    let vs: Vec<&View> = usable.iter().map(|&i| &views[i]).collect();
    let hs: Vec<DMat3> = vs
        .iter()
        .map(|v| homography_lsq(&v.points))
        .collect::<Option<_>>()
        .ok_or_else(|| CalibrationError::Degenerate("a photo's markers lie on a line".into()))?;
    let k = zhang_intrinsics(&hs, width, height)?;
    let k_inv = k.inverse();
    let mut poses: Vec<(DMat3, DVec3)> = hs
        .iter()
        .map(|h| view_pose(h, &k_inv))
        .collect::<Option<_>>()
        .ok_or_else(|| {
            CalibrationError::Degenerate("a photo's pose is behind the camera".into())
        })?;
    // Photos all square to the camera leave the focal length to the scale alone.
    let max_tilt = poses
        .iter()
        .map(|(r, _)| r.z_axis.angle_between(DVec3::Z).to_degrees())
        .fold(0.0, f64::max);
    if max_tilt < 10.0 {
        return Err(CalibrationError::Degenerate(format!(
            "every photo faces the sheet within {max_tilt:.0}°"
        )));
    }
    let mut cam = Camera::pinhole(
        width, height, k.x_axis.x, k.y_axis.y, k.z_axis.x, k.z_axis.y,
    );

    // Levenberg–Marquardt over 8 intrinsics + 6 per view.
    let nv = vs.len();
    let np = 8 + 6 * nv;
    let mut cost = total_cost(&cam, &poses, &vs);
    let mut lambda = 1e-3;
    let mut jac = [[0.0f64; 14]; 2];
    for _ in 0..200 {
        let mut n = vec![0.0f64; np * np];
        let mut g = vec![0.0f64; np];
        for (vi, (v, (r, t))) in vs.iter().zip(&poses).enumerate() {
            let idx: Vec<usize> = (0..8).chain(8 + 6 * vi..8 + 6 * vi + 6).collect();
            for &(m, o) in &v.points {
                let e = point_residual(&cam, r, *t, m, o, Some(&mut jac));
                for (row, ek) in jac.iter().zip([e.x, e.y]) {
                    for a in 0..14 {
                        let ia = idx[a];
                        g[ia] -= row[a] * ek;
                        for b in 0..14 {
                            n[ia * np + idx[b]] += row[a] * row[b];
                        }
                    }
                }
            }
        }
        let mut improved = false;
        for _ in 0..10 {
            let mut m = n.clone();
            for i in 0..np {
                m[i * np + i] += lambda * n[i * np + i].max(1e-12);
            }
            let mut step = g.clone();
            if !cholesky_solve(&mut m, &mut step, np) {
                lambda *= 10.0;
                continue;
            }
            let p = [
                cam.fx, cam.fy, cam.cx, cam.cy, cam.k1, cam.k2, cam.p1, cam.p2,
            ];
            let p2: Vec<f64> = (0..8).map(|i| p[i] + step[i]).collect();
            let cam2 = with_intrinsics(&cam, &p2);
            let poses2: Vec<(DMat3, DVec3)> = poses
                .iter()
                .enumerate()
                .map(|(vi, (r, t))| {
                    let s = &step[8 + 6 * vi..8 + 6 * vi + 6];
                    (
                        rotation_from_vector(DVec3::new(s[0], s[1], s[2])) * *r,
                        *t + DVec3::new(s[3], s[4], s[5]),
                    )
                })
                .collect();
            let cost2 = total_cost(&cam2, &poses2, &vs);
            if cost2.is_finite() && cost2 < cost && cam2.fx > 0.0 && cam2.fy > 0.0 {
                let rel = (cost - cost2) / cost.max(1e-300);
                (cam, poses, cost) = (cam2, poses2, cost2);
                lambda = (lambda * 0.1).max(1e-12);
                improved = rel > 1e-12;
                break;
            }
            lambda *= 10.0;
        }
        if !improved {
            break;
        }
    }
    let points: usize = vs.iter().map(|v| v.points.len()).sum();
    let rms = (cost / points as f64).sqrt();
    if !rms.is_finite() || cam.validate().is_err() {
        return Err(CalibrationError::Degenerate(
            "the refinement did not converge".into(),
        ));
    }
    let mut view_rms = vec![f64::NAN; views.len()];
    for ((&i, v), (r, t)) in usable.iter().zip(&vs).zip(&poses) {
        let c: f64 = v
            .points
            .iter()
            .map(|&(m, o)| point_residual(&cam, r, *t, m, o, None).length_squared())
            .sum();
        view_rms[i] = (c / v.points.len() as f64).sqrt();
    }
    Ok(Calibration {
        camera: cam,
        rms_px: rms,
        view_rms_px: view_rms,
        points,
    })
}

/// The four outer corners of a marker whose border's top-left is at `(x, y)` on the sheet and
/// which is `w × h` (metres), printed top-left first, clockwise.
pub fn border_corners(x: f64, y: f64, w: f64, h: f64) -> [DVec2; 4] {
    [
        DVec2::new(x, y),
        DVec2::new(x + w, y),
        DVec2::new(x + w, y + h),
        DVec2::new(x, y + h),
    ]
}

//! From a placement to the image: the plane → image homography of each marker, whether it faces
//! the camera, and its ground truth ([`MarkerTruth`]), shared by [`Scene::truths`] (geometry
//! alone) and [`super::render`] (which draws through the same homography).

use glam::{DMat3, DVec2, DVec3, Vec2};

use super::placement::view_axes;
use super::{Camera, MarkerPlacement, MarkerTruth, Pose, Scene};
use crate::render::raster::homography_from_points;

impl Scene {
    pub(super) fn geometry(&self, m: &MarkerPlacement) -> Geometry {
        let cam = &self.camera;
        let half = m.border_size() / 2.0;
        // Marker basis (u = printed right, v = printed down) and centre, in the camera frame.
        let frame = match &m.pose {
            Pose::Camera {
                distance,
                yaw_deg,
                pitch_deg,
                roll_deg,
                offset,
            } => {
                let (sr, cr) = roll_deg.to_radians().sin_cos();
                let u = DVec3::new(cr, sr, 0.0);
                let v = DVec3::new(-sr, cr, 0.0);
                // Pitch: top edge (−v) away from the camera → rotate about x by −pitch.
                let (sp, cp) = (-pitch_deg).to_radians().sin_cos();
                let rx = |w: DVec3| DVec3::new(w.x, cp * w.y - sp * w.z, sp * w.y + cp * w.z);
                // Yaw: right edge (+u) away → rotate about y by −yaw.
                let (sy, cy) = (-yaw_deg).to_radians().sin_cos();
                let ry = |w: DVec3| DVec3::new(cy * w.x + sy * w.z, w.y, -sy * w.x + cy * w.z);
                Some((
                    ry(rx(u)),
                    ry(rx(v)),
                    DVec3::new(offset.x, offset.y, *distance),
                ))
            }
            Pose::World {
                center,
                yaw_deg,
                pitch_deg,
                roll_deg,
            } => {
                let [r, d, _] = view_axes(*yaw_deg, *pitch_deg);
                let (sr, cr) = roll_deg.to_radians().sin_cos();
                let u = r * cr + d * sr;
                let v = -r * sr + d * cr;
                let [cr_, cd, cf] = self.camera_pose.axes();
                let to_cam = |w: DVec3| DVec3::new(w.dot(cr_), w.dot(cd), w.dot(cf));
                Some((
                    to_cam(u),
                    to_cam(v),
                    self.camera_pose.world_to_camera(*center),
                ))
            }
            Pose::Image {
                side_px,
                center,
                roll_deg,
            } => {
                let d = cam.fx * m.size_m / side_px.max(1e-9);
                let (sr, cr) = roll_deg.to_radians().sin_cos();
                let t = if cam.is_distorted() {
                    cam.unproject(center.as_dvec2(), d)
                } else {
                    DVec3::new(
                        (center.x as f64 - cam.cx) / cam.fx * d,
                        (center.y as f64 - cam.cy) / cam.fy * d,
                        d,
                    )
                };
                Some((DVec3::new(cr, sr, 0.0), DVec3::new(-sr, cr, 0.0), t))
            }
            Pose::Corners(_) => None,
        };
        match (frame, &m.pose) {
            (Some((u, v, t)), _) => {
                let h = cam.k() * DMat3::from_cols(u, v, t);
                Geometry {
                    h,
                    facing: u.cross(v).dot(t) > 0.0,
                    distance: t.length(),
                    pose: Some((DMat3::from_cols(u, v, u.cross(v)), t)),
                }
            }
            (None, Pose::Corners(c)) => {
                let src = [
                    DVec2::new(-half.x, -half.y),
                    DVec2::new(half.x, -half.y),
                    DVec2::new(half.x, half.y),
                    DVec2::new(-half.x, half.y),
                ];
                // Given in the image: the homography lives in ideal coordinates.
                let dst = c.map(|p| cam.undistort(p.as_dvec2()));
                let mut h = homography_from_points(src, dst).unwrap_or(DMat3::ZERO);
                if (h * DVec3::Z).z < 0.0 {
                    h = -h;
                }
                // Clockwise in a y-down image = positive shoelace area.
                let area: f64 = (0..4)
                    .map(|i| {
                        let (a, b) = (dst[i], dst[(i + 1) % 4]);
                        a.x * b.y - b.x * a.y
                    })
                    .sum();
                Geometry {
                    h,
                    facing: area > 0.0 && h.determinant().abs() > 0.0,
                    distance: 0.0,
                    pose: None,
                }
            }
            (None, _) => unreachable!("only Corners has no 3-D frame"),
        }
    }
}

/// The plane→image homography of one marker and whether it faces the camera.
pub(super) struct Geometry {
    /// Plane (metres from the centre) → homogeneous ideal (pinhole) image; third coordinate =
    /// depth > 0 in front.
    pub(super) h: DMat3,
    pub(super) facing: bool,
    pub(super) distance: f64,
    /// Marker → camera rotation and translation, when placed in 3-D.
    pub(super) pose: Option<(DMat3, DVec3)>,
}

impl Geometry {
    pub(super) fn truth(&self, m: &MarkerPlacement, cam: &Camera) -> MarkerTruth {
        let half = m.border_size() / 2.0;
        let plane = [
            DVec2::new(-half.x, -half.y),
            DVec2::new(half.x, -half.y),
            DVec2::new(half.x, half.y),
            DVec2::new(-half.x, half.y),
        ];
        let hom = plane.map(|p| self.h * p.extend(1.0));
        let in_front = hom.iter().all(|p| p.z > 1e-9);
        let corners = if cam.is_distorted() {
            hom.map(|p| cam.distort(DVec2::new(p.x / p.z, p.y / p.z)).as_vec2())
        } else {
            hom.map(|p| Vec2::new((p.x / p.z) as f32, (p.y / p.z) as f32))
        };
        let in_frame = in_front
            && corners.iter().all(|c| {
                c.x >= 0.0 && c.y >= 0.0 && c.x <= cam.width as f32 && c.y <= cam.height as f32
            });
        let side_px = (0..4)
            .map(|i| corners[i].distance(corners[(i + 1) % 4]))
            .sum::<f32>()
            / 4.0;
        // Unit square over the border → plane → image.
        let unit = DMat3::from_cols(
            DVec3::new(2.0 * half.x, 0.0, 0.0),
            DVec3::new(0.0, 2.0 * half.y, 0.0),
            DVec3::new(-half.x, -half.y, 1.0),
        );
        MarkerTruth {
            grid: m.grid.clone(),
            corners,
            visible: in_front && in_frame && self.facing,
            in_front,
            facing: self.facing,
            in_frame,
            side_px: if in_front { side_px } else { 0.0 },
            px_per_cell: if in_front {
                side_px / (m.grid.cols() as f32 + 2.0)
            } else {
                0.0
            },
            distance_m: self.distance,
            border_to_image: self.h * unit,
            camera: *cam,
            marker_pose: self.pose,
        }
    }
}

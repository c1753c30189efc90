//! Camera scenes with exact ground truth: markers seen through a pinhole camera, on a background,
//! under some lighting, with blur and noise.
//!
//! # Conventions
//! - **Pixels**: pixel `(x, y)` covers `[x, x+1) × [y, y+1)`; its centre is `(x + 0.5, y + 0.5)`.
//!   Ground-truth corners are continuous positions in this frame, so the Tello's principal point
//!   `(480, 360)` is the exact centre of the 960×720 image.
//! - **Camera frame**: x right, y down, z forward (along the optical axis). A camera point `(X, Y,
//!   Z)` projects to `(fx·X/Z + cx, fy·Y/Z + cy)`, then through the lens when the camera has
//!   distortion ([`Camera::project`]).
//! - **World frame** (for the simulator): right-handed, z up; a camera with yaw 0 looks along +x,
//!   so +y is to its left. Yaw is counter-clockwise seen from above (a Tello `cw 90` lowers it by
//!   90°); camera pitch is nose-up positive.
//! - **Marker plane**: origin at the marker's centre, X along the printed rows (to the printed
//!   right), Y down the printed columns, in metres. `size_m` is the OUTER edge of the black border
//!   across the columns; the height follows from the grid (`size_m · (rows+2)/(cols+2)`).
//! - **Ground-truth corners** ([`MarkerTruth::corners`]) are the outer corners of the black border,
//!   starting from the printed top-left and running clockwise in the image (top-left, top-right,
//!   bottom-right, bottom-left for an upright marker). A marker turned by `roll_deg = 90` reads
//!   `grid.rotate_cw()` in the image, and its corner 0 is at the image top-right.
//!
//! Rendering is exact for the geometry: a pixel entirely inside one cell has that cell's value;
//! an edge pixel is the mean of `antialias²` sub-samples (4² by default), i.e. its covered area to
//! 1/16. Everything is deterministic from [`Scene::seed`].

use glam::{DMat3, DVec2, DVec3, Vec2};
use image::GrayImage;

use super::background::Background;
use super::effects::{self, Lighting};
use super::lens::LensMap;
use super::marker::{layout_cell, layout_cells};
use super::raster::{apply_homography, homography_from_points, Layer};
use super::realism::Realism;
use crate::grid::BitGrid;

/// The camera: [`crate::camera::Camera`] (a pinhole with OpenCV's lens distortion). With a
/// distorted camera every pixel shows what the lens puts there (see [`render`]).
pub use crate::camera::Camera;

/// Where the camera is in the world (used by markers placed with [`Pose::World`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraPose {
    /// Metres, world frame (z up).
    pub position: DVec3,
    /// Degrees, counter-clockwise seen from above; 0 looks along +x.
    pub yaw_deg: f64,
    /// Degrees, nose up positive.
    pub pitch_deg: f64,
}

impl Default for CameraPose {
    fn default() -> Self {
        CameraPose {
            position: DVec3::ZERO,
            yaw_deg: 0.0,
            pitch_deg: 0.0,
        }
    }
}

impl CameraPose {
    pub fn new(position: DVec3, yaw_deg: f64) -> Self {
        CameraPose {
            position,
            yaw_deg,
            pitch_deg: 0.0,
        }
    }

    /// The camera's right, down and forward axes in world coordinates.
    pub fn axes(&self) -> [DVec3; 3] {
        view_axes(self.yaw_deg, self.pitch_deg)
    }

    /// A world point in the camera frame (x right, y down, z forward).
    pub fn world_to_camera(&self, p: DVec3) -> DVec3 {
        let [r, d, f] = self.axes();
        let q = p - self.position;
        DVec3::new(q.dot(r), q.dot(d), q.dot(f))
    }
}

/// Right, down, forward of a viewer with this yaw and pitch (world frame, z up).
fn view_axes(yaw_deg: f64, pitch_deg: f64) -> [DVec3; 3] {
    let (sy, cy) = yaw_deg.to_radians().sin_cos();
    let (sp, cp) = pitch_deg.to_radians().sin_cos();
    let forward = DVec3::new(cp * cy, cp * sy, sp);
    let down = DVec3::new(sp * cy, sp * sy, -cp);
    let right = down.cross(forward);
    [right, down, forward]
}

/// How a marker is placed.
#[derive(Debug, Clone, PartialEq)]
pub enum Pose {
    /// Relative to the camera: the marker's centre at `(offset.x, offset.y, distance)` in the
    /// camera frame (metres; offset x right, y down). Angles in degrees: `yaw` turns the marker
    /// about the camera's vertical axis (positive: its right edge goes away), `pitch` about the
    /// horizontal axis (positive: its top edge goes away), `roll` in its plane (positive: clockwise
    /// in the image). Applied roll first, then pitch, then yaw.
    Camera {
        distance: f64,
        yaw_deg: f64,
        pitch_deg: f64,
        roll_deg: f64,
        offset: DVec2,
    },
    /// In the world (see [`CameraPose`]): the marker's centre at `center`; `yaw_deg` and
    /// `pitch_deg` are those of a camera that would see it head-on and upright (yaw 0: the marker
    /// faces −x, readable from a camera looking along +x), `roll_deg` turns it in its plane
    /// (clockwise as that camera sees it).
    World {
        center: DVec3,
        yaw_deg: f64,
        pitch_deg: f64,
        roll_deg: f64,
    },
    /// Head-on at an image position: the outer border `side_px` pixels wide, centred at `center`
    /// (continuous pixel coordinates), turned `roll_deg` clockwise in the image. Exactly a
    /// similarity of the flat marker (the depth is chosen to match `size_m`).
    Image {
        side_px: f64,
        center: Vec2,
        roll_deg: f64,
    },
    /// The outer border corners in the image, from the printed top-left, clockwise: any
    /// homography (for property tests). The quiet zone follows the same homography.
    Corners([Vec2; 4]),
}

/// One marker in a scene.
#[derive(Debug, Clone, PartialEq)]
pub struct MarkerPlacement {
    pub grid: BitGrid,
    /// Outer edge of the black border across the columns, metres.
    pub size_m: f64,
    /// White quiet zone around the border, in cells.
    pub quiet_cells: u32,
    pub pose: Pose,
}

impl MarkerPlacement {
    /// Default printed size: 20 cm.
    pub const DEFAULT_SIZE_M: f64 = 0.2;
    /// Default quiet zone: 2 cells.
    pub const DEFAULT_QUIET: u32 = 2;

    /// Head-on, its border `side_px` pixels across, centred at `center`, turned `roll_deg`
    /// clockwise. The convenience for tests that think in pixels.
    pub fn facing(grid: BitGrid, side_px: f32, center: Vec2, roll_deg: f32) -> Self {
        MarkerPlacement {
            grid,
            size_m: Self::DEFAULT_SIZE_M,
            quiet_cells: Self::DEFAULT_QUIET,
            pose: Pose::Image {
                side_px: side_px as f64,
                center,
                roll_deg: roll_deg as f64,
            },
        }
    }

    /// On the optical axis at `distance` metres, head-on; turn it with [`Self::angles`].
    pub fn at_distance(grid: BitGrid, size_m: f64, distance: f64) -> Self {
        MarkerPlacement {
            grid,
            size_m,
            quiet_cells: Self::DEFAULT_QUIET,
            pose: Pose::Camera {
                distance,
                yaw_deg: 0.0,
                pitch_deg: 0.0,
                roll_deg: 0.0,
                offset: DVec2::ZERO,
            },
        }
    }

    /// In the camera frame with the marker → camera `rotation` (columns: printed right, printed
    /// down, into the printed face) and its centre at `center` (metres, camera frame): the
    /// inverse of [`MarkerTruth::marker_pose`], as a [`Pose::Camera`] placement.
    pub fn with_pose(grid: BitGrid, size_m: f64, rotation: DMat3, center: DVec3) -> Self {
        // rotation = Ry(−yaw)·Rx(−pitch)·Rz(roll): its third column is
        // (cos p·sin −y, sin p, cos p·cos y), its second row (cos p·sin r, cos p·cos r, sin p).
        let z = rotation.z_axis;
        let minus_pitch = (-z.y).clamp(-1.0, 1.0).asin();
        let minus_yaw = z.x.atan2(z.z);
        let roll = rotation.x_axis.y.atan2(rotation.y_axis.y);
        MarkerPlacement::at_distance(grid, size_m, center.z)
            .angles(
                -minus_yaw.to_degrees(),
                -minus_pitch.to_degrees(),
                roll.to_degrees(),
            )
            .offset(center.x, center.y)
    }

    /// In the world at `center`, readable from a camera with yaw `yaw_deg`.
    pub fn in_world(grid: BitGrid, size_m: f64, center: DVec3, yaw_deg: f64) -> Self {
        MarkerPlacement {
            grid,
            size_m,
            quiet_cells: Self::DEFAULT_QUIET,
            pose: Pose::World {
                center,
                yaw_deg,
                pitch_deg: 0.0,
                roll_deg: 0.0,
            },
        }
    }

    /// With its outer border corners at these image points (printed top-left first, clockwise).
    pub fn with_corners(grid: BitGrid, corners: [Vec2; 4]) -> Self {
        MarkerPlacement {
            grid,
            size_m: Self::DEFAULT_SIZE_M,
            quiet_cells: Self::DEFAULT_QUIET,
            pose: Pose::Corners(corners),
        }
    }

    /// Sets yaw, pitch and roll (degrees) of a [`Pose::Camera`] or [`Pose::World`] placement;
    /// only roll for [`Pose::Image`]; nothing for [`Pose::Corners`].
    pub fn angles(mut self, yaw: f64, pitch: f64, roll: f64) -> Self {
        match &mut self.pose {
            Pose::Camera {
                yaw_deg,
                pitch_deg,
                roll_deg,
                ..
            }
            | Pose::World {
                yaw_deg,
                pitch_deg,
                roll_deg,
                ..
            } => {
                *yaw_deg = yaw;
                *pitch_deg = pitch;
                *roll_deg = roll;
            }
            Pose::Image { roll_deg, .. } => *roll_deg = roll,
            Pose::Corners(_) => {}
        }
        self
    }

    /// Moves a [`Pose::Camera`] placement off the optical axis (metres, x right, y down).
    pub fn offset(mut self, x: f64, y: f64) -> Self {
        if let Pose::Camera { offset, .. } = &mut self.pose {
            *offset = DVec2::new(x, y);
        }
        self
    }

    /// Sets the printed size (outer border, metres).
    pub fn size(mut self, size_m: f64) -> Self {
        self.size_m = size_m;
        self
    }

    /// Sets the quiet zone (cells).
    pub fn quiet(mut self, quiet_cells: u32) -> Self {
        self.quiet_cells = quiet_cells;
        self
    }

    /// Width and height of the outer border in the marker plane (metres).
    pub fn border_size(&self) -> DVec2 {
        let cols = self.grid.cols() as f64 + 2.0;
        let rows = self.grid.rows() as f64 + 2.0;
        DVec2::new(self.size_m, self.size_m * rows / cols)
    }
}

/// Where a marker ended up in the image.
#[derive(Debug, Clone, PartialEq)]
pub struct MarkerTruth {
    /// The pattern as printed.
    pub grid: BitGrid,
    /// Outer border corners, printed top-left first, clockwise in the image (see the module docs
    /// for the pixel convention). Meaningful only when `in_front`.
    pub corners: [Vec2; 4],
    /// Fully in the frame, in front of the camera and facing it: a detector should find it.
    pub visible: bool,
    /// All four corners are in front of the camera.
    pub in_front: bool,
    /// The printed side faces the camera (a marker seen from behind is not drawn).
    pub facing: bool,
    /// All four corners inside the image.
    pub in_frame: bool,
    /// Mean length of the four border edges in the image, pixels.
    pub side_px: f32,
    /// `side_px` per cell of the border (cols + 2 across): the detector's limiting resolution.
    pub px_per_cell: f32,
    /// Distance from the camera centre to the marker centre, metres (0 for [`Pose::Corners`]).
    pub distance_m: f64,
    /// Homography from the unit square over the outer border (`(0,0)` printed top-left, `(1,1)`
    /// bottom-right) to ideal (pinhole) image coordinates: the image itself when the camera has
    /// no distortion; [`MarkerTruth::border_point`] applies the lens.
    pub border_to_image: DMat3,
    /// The camera that saw the marker (its lens bends `border_to_image`).
    pub camera: Camera,
    /// The marker's pose in the camera frame: the marker → camera rotation (columns: printed
    /// right, printed down, into the printed face) and the centre, metres. `None` for
    /// [`Pose::Corners`], which has no 3-D placement. The ground truth for pose estimation.
    pub marker_pose: Option<(DMat3, DVec3)>,
}

impl MarkerTruth {
    /// Image position of a point given in border units: `(0, 0)` is the printed top-left outer
    /// corner, `(1, 1)` the bottom-right. Cell `(r, c)` of the data grid has its centre at
    /// `((c + 1.5) / (cols + 2), (r + 1.5) / (rows + 2))`.
    pub fn border_point(&self, u: f64, v: f64) -> Vec2 {
        let ideal = apply_homography(&self.border_to_image, DVec2::new(u, v));
        self.camera.distort(ideal).as_vec2()
    }

    /// Image position of the centre of data cell `(row, col)`.
    pub fn cell_center(&self, row: usize, col: usize) -> Vec2 {
        let cols = self.grid.cols() as f64 + 2.0;
        let rows = self.grid.rows() as f64 + 2.0;
        self.border_point((col as f64 + 1.5) / cols, (row as f64 + 1.5) / rows)
    }
}

/// A frame to render. Build with [`Scene::new`] and the builder methods, or fill in the fields.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    pub camera: Camera,
    pub camera_pose: CameraPose,
    pub markers: Vec<MarkerPlacement>,
    pub background: Background,
    pub lighting: Lighting,
    /// Gaussian sensor noise, luma units (0 = none).
    pub noise_sigma: f32,
    /// Gaussian optical blur, pixels (0 = none).
    pub blur_sigma: f32,
    /// Drives the background and the noise.
    pub seed: u64,
    /// Sub-samples per axis on edge pixels (1 = no anti-aliasing).
    pub antialias: u32,
    /// What a real camera adds after the lighting (optics, sensor noise, compression); the
    /// default adds nothing.
    pub realism: Realism,
}

impl Default for Scene {
    fn default() -> Self {
        Scene {
            camera: Camera::tello(),
            camera_pose: CameraPose::default(),
            markers: Vec::new(),
            background: Background::default(),
            lighting: Lighting::default(),
            noise_sigma: 0.0,
            blur_sigma: 0.0,
            seed: 0,
            antialias: 4,
            realism: Realism::default(),
        }
    }
}

impl Scene {
    /// The Tello's camera at the world origin, a flat grey background, no markers.
    pub fn new() -> Self {
        Self::default()
    }
    pub fn camera(mut self, camera: Camera) -> Self {
        self.camera = camera;
        self
    }
    pub fn camera_pose(mut self, pose: CameraPose) -> Self {
        self.camera_pose = pose;
        self
    }
    pub fn marker(mut self, marker: MarkerPlacement) -> Self {
        self.markers.push(marker);
        self
    }
    pub fn background(mut self, background: Background) -> Self {
        self.background = background;
        self
    }
    pub fn lighting(mut self, lighting: Lighting) -> Self {
        self.lighting = lighting;
        self
    }
    pub fn noise(mut self, sigma: f32) -> Self {
        self.noise_sigma = sigma;
        self
    }
    pub fn blur(mut self, sigma: f32) -> Self {
        self.blur_sigma = sigma;
        self
    }
    /// The realistic camera effects to apply (see [`Realism`]).
    pub fn realism(mut self, realism: Realism) -> Self {
        self.realism = realism;
        self
    }
    /// The Tello as it really is: its calibrated lens (with distortion) and [`Realism::tello`]
    /// (sensor noise, slight defocus, vignetting, its H.264 stream).
    pub fn realistic_tello(self) -> Self {
        self.camera(crate::camera::Camera::tello_calibrated())
            .realism(Realism::tello())
    }
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Renders the frame. Same as [`render`].
    pub fn render(&self) -> RenderedScene {
        render(self)
    }

    /// The ground truth alone, without drawing (cheap: for experiments that only need geometry).
    pub fn truths(&self) -> Vec<MarkerTruth> {
        self.markers
            .iter()
            .map(|m| self.geometry(m).truth(m, &self.camera))
            .collect()
    }

    fn geometry(&self, m: &MarkerPlacement) -> Geometry {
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
struct Geometry {
    /// Plane (metres from the centre) → homogeneous ideal (pinhole) image; third coordinate =
    /// depth > 0 in front.
    h: DMat3,
    facing: bool,
    distance: f64,
    /// Marker → camera rotation and translation, when placed in 3-D.
    pose: Option<(DMat3, DVec3)>,
}

impl Geometry {
    fn truth(&self, m: &MarkerPlacement, cam: &Camera) -> MarkerTruth {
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

/// A rendered frame and where each marker is in it (same order as [`Scene::markers`]).
#[derive(Debug, Clone)]
pub struct RenderedScene {
    pub image: GrayImage,
    pub markers: Vec<MarkerTruth>,
}

/// Renders a scene: background, markers far to near (each with its quiet zone, and its paper
/// sheet on [`Background::PaperOnTable`]), then lighting, blur, noise and quantisation.
///
/// Through a distorted camera ([`Camera::is_distorted`]) the markers, quiet zones and paper are
/// drawn at the ideal position of each pixel's corners and sub-samples, and the background is
/// warped the same way, so the whole frame is bent by one lens and the ground-truth corners are
/// the lens's projection. A pinhole camera takes exactly the pinhole path.
///
/// Never panics on odd scenes: markers behind the camera, seen from behind or off-screen are
/// simply not drawn (or drawn in part) and reported with `visible = false`.
pub fn render(scene: &Scene) -> RenderedScene {
    let cam = &scene.camera;
    let (w, h) = (cam.width as usize, cam.height as usize);
    let lens = cam.is_distorted().then(|| LensMap::for_camera(cam));
    let mut buf = scene.background.render(w, h, scene.seed);
    if let Some(lens) = &lens {
        if !matches!(scene.background, Background::Flat(_)) {
            buf = lens.warp(&buf);
        }
    }
    let geoms: Vec<Geometry> = scene.markers.iter().map(|m| scene.geometry(m)).collect();
    let truths: Vec<MarkerTruth> = scene
        .markers
        .iter()
        .zip(&geoms)
        .map(|(m, g)| g.truth(m, cam))
        .collect();
    let mut order: Vec<usize> = (0..scene.markers.len()).collect();
    order.sort_by(|&a, &b| geoms[b].distance.total_cmp(&geoms[a].distance));
    let paper = match scene.background {
        Background::PaperOnTable { paper, .. } => Some(paper as f32),
        _ => None,
    };
    for i in order {
        let (m, g) = (&scene.markers[i], &geoms[i]);
        if !g.facing || !g.h.is_finite() {
            continue;
        }
        let Some(hinv) = invertible(&g.h) else {
            continue;
        };
        let half = m.border_size() / 2.0;
        let cols = m.grid.cols() as f64 + 2.0;
        let cell = DVec2::new(
            2.0 * half.x / cols,
            2.0 * half.y / (m.grid.rows() as f64 + 2.0),
        );
        if let Some(p) = paper {
            // A portrait A-series sheet around the marker, 10 % wider than its quiet zone.
            let (qc, _) = layout_cells(&m.grid, m.quiet_cells);
            let sw = qc as f64 * cell.x * 1.1;
            let sh = sw * std::f64::consts::SQRT_2;
            let colours = [p];
            Layer {
                hinv,
                h: g.h,
                origin: DVec2::new(-sw / 2.0, -sh / 2.0),
                cell: DVec2::new(sw, sh),
                cols: 1,
                rows: 1,
                colours: &colours,
                lens: lens.as_deref(),
            }
            .draw(&mut buf, w, h, scene.antialias);
        }
        let (lc, lr) = layout_cells(&m.grid, m.quiet_cells);
        let white = paper.unwrap_or(255.0);
        let colours: Vec<f32> = (0..lr as i64)
            .flat_map(|r| (0..lc as i64).map(move |c| (c, r)))
            .map(|(c, r)| match layout_cell(&m.grid, m.quiet_cells, c, r) {
                Some(true) => white,
                Some(false) => 0.0,
                None => f32::NAN,
            })
            .collect();
        let q = m.quiet_cells as f64;
        Layer {
            hinv,
            h: g.h,
            origin: DVec2::new(-half.x - q * cell.x, -half.y - q * cell.y),
            cell,
            cols: lc as usize,
            rows: lr as usize,
            colours: &colours,
            lens: lens.as_deref(),
        }
        .draw(&mut buf, w, h, scene.antialias);
    }
    scene.lighting.apply(&mut buf, w, h);
    effects::gaussian_blur(&mut buf, w, h, scene.blur_sigma);
    scene.realism.apply_analog(&mut buf, w, h, scene.seed);
    effects::add_noise(&mut buf, scene.noise_sigma, scene.seed ^ 0x6e_6f69_7365);
    let image = GrayImage::from_raw(cam.width, cam.height, effects::quantize(&buf))
        .expect("buffer has width × height pixels");
    let image = scene.realism.compress(image);
    RenderedScene {
        image,
        markers: truths,
    }
}

fn invertible(h: &DMat3) -> Option<DMat3> {
    let det = h.determinant();
    (det.is_finite() && det.abs() > 1e-300).then(|| h.inverse())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::GridSize;
    use crate::render::marker::marker_image;

    fn grid() -> BitGrid {
        let bits = (0..100).map(|i| (i * 7 + i / 10) % 3 != 0).collect();
        BitGrid::new(GridSize::DEFAULT, bits).unwrap()
    }

    fn close(a: Vec2, b: Vec2, tol: f32) -> bool {
        a.distance(b) <= tol
    }

    #[test]
    fn fronto_parallel_render_has_exact_cells() {
        // 12 border cells × 20 px = 240 px; top-left of the quiet zone at (320, 200).
        let g = grid();
        let scene = Scene::new()
            .background(Background::Flat(128))
            .marker(MarkerPlacement::facing(
                g.clone(),
                240.0,
                Vec2::new(480.0, 360.0),
                0.0,
            ));
        let out = scene.render();
        let flat = marker_image(&g, 20, 2);
        for y in 0..720u32 {
            for x in 0..960u32 {
                let inside = (320..320 + 320).contains(&x) && (200..200 + 320).contains(&y);
                let want = if inside {
                    flat.get_pixel(x - 320, y - 200)[0]
                } else {
                    128
                };
                assert_eq!(out.image.get_pixel(x, y)[0], want, "pixel ({x}, {y})");
            }
        }
        let t = &out.markers[0];
        let want = [
            (360.0, 240.0),
            (600.0, 240.0),
            (600.0, 480.0),
            (360.0, 480.0),
        ];
        for (c, w) in t.corners.iter().zip(want) {
            assert!(close(*c, Vec2::from(w), 1e-3), "{c} vs {w:?}");
        }
        assert!(t.visible && t.facing && t.in_front && t.in_frame);
        assert!((t.px_per_cell - 20.0).abs() < 1e-3);
        assert!(close(t.cell_center(0, 0), Vec2::new(390.0, 270.0), 1e-3));
    }

    #[test]
    fn roll_turns_clockwise_and_moves_corner_zero() {
        let g = grid();
        let c = Vec2::new(400.0, 300.0);
        let scene = Scene::new().marker(MarkerPlacement::facing(g.clone(), 240.0, c, 90.0));
        let out = scene.render();
        let t = &out.markers[0];
        assert!(
            close(t.corners[0], Vec2::new(520.0, 180.0), 1e-3),
            "{:?}",
            t.corners
        );
        assert!(close(t.corners[1], Vec2::new(520.0, 420.0), 1e-3));
        // The image reads as the grid turned clockwise: compare with the flat rotated marker.
        let flat = marker_image(&g.rotate_cw(), 20, 0);
        for y in 0..240u32 {
            for x in 0..240u32 {
                assert_eq!(
                    out.image.get_pixel(280 + x, 180 + y)[0],
                    flat.get_pixel(x, y)[0],
                    "({x}, {y})"
                );
            }
        }
    }

    #[test]
    fn corners_follow_the_pinhole_model() {
        let g = grid();
        let m = MarkerPlacement::at_distance(g, 0.24, 2.0)
            .angles(30.0, -20.0, 10.0)
            .offset(0.1, -0.05);
        let t = &Scene::new().marker(m.clone()).truths()[0];
        // Recompute by hand: rotation R = Ry(-yaw)·Rx(-pitch)·Rz(roll) on the plane corners.
        let (yaw, pitch, roll) = (
            30f64.to_radians(),
            (-20f64).to_radians(),
            10f64.to_radians(),
        );
        let rz = DMat3::from_rotation_z(roll);
        let rx = DMat3::from_rotation_x(-pitch);
        let ry = DMat3::from_rotation_y(-yaw);
        let r = ry * rx * rz;
        let cam = Camera::tello();
        let half = 0.12;
        let pts = [(-half, -half), (half, -half), (half, half), (-half, half)];
        for (i, (x, y)) in pts.into_iter().enumerate() {
            let p = r * DVec3::new(x, y, 0.0) + DVec3::new(0.1, -0.05, 2.0);
            let want = cam.project(p).as_vec2();
            assert!(
                close(t.corners[i], want, 1e-3),
                "{i}: {} vs {want}",
                t.corners[i]
            );
        }
        // Positive yaw turns the right edge away: it looks shorter than the left edge.
        let right = t.corners[1].distance(t.corners[2]);
        let left = t.corners[0].distance(t.corners[3]);
        assert!(right < left, "right {right} left {left}");
        assert!(t.visible);
        assert!((t.distance_m - (2.0f64 * 2.0 + 0.01 + 0.0025).sqrt()).abs() < 1e-9);
    }

    #[test]
    fn edges_are_anti_aliased_by_covered_area() {
        // All-white data so the left border edge is a clean white→black step; border starts at
        // x = 360.25, so pixel 360 is 1/4 white.
        let g = BitGrid::filled(GridSize::DEFAULT, true);
        let m = MarkerPlacement::facing(g, 240.0, Vec2::new(480.25, 360.0), 0.0);
        let out = Scene::new().marker(m).render();
        for y in 250..470 {
            assert_eq!(out.image.get_pixel(359, y)[0], 255);
            assert_eq!(out.image.get_pixel(360, y)[0], 64);
            assert_eq!(out.image.get_pixel(361, y)[0], 0);
        }
        assert!(close(
            out.markers[0].corners[0],
            Vec2::new(360.25, 240.0),
            1e-3
        ));
    }

    #[test]
    fn world_pose_places_a_marker_ahead() {
        let g = grid();
        // Camera 1 m up at the origin looking along +y (yaw 90); marker 3 m to the left (+y).
        let scene = Scene::new()
            .camera_pose(CameraPose::new(DVec3::new(0.0, 0.0, 1.0), 90.0))
            .marker(MarkerPlacement::in_world(
                g.clone(),
                0.2,
                DVec3::new(0.0, 3.0, 1.0),
                90.0,
            ))
            .marker(MarkerPlacement::in_world(
                g.clone(),
                0.2,
                DVec3::new(0.0, -3.0, 1.0),
                90.0,
            ))
            .marker(MarkerPlacement::in_world(
                g.clone(),
                0.2,
                DVec3::new(0.0, 3.0, 1.0),
                -90.0,
            ))
            .marker(MarkerPlacement::in_world(
                g,
                0.2,
                DVec3::new(3.0, 3.0, 1.0),
                90.0,
            ));
        let out = scene.render();
        let [ahead, behind, backwards, aside] = &out.markers[..] else {
            panic!("four truths");
        };
        assert!(ahead.visible);
        let side = 921.0 * 0.2 / 3.0;
        assert!(close(
            ahead.corners[0],
            Vec2::new(480.0 - side / 2.0, 360.0 - side / 2.0),
            1e-3
        ));
        assert!(!behind.in_front && !behind.visible);
        assert!(backwards.in_front && !backwards.facing && !backwards.visible);
        assert!(!aside.in_frame && !aside.visible);
        // Only the visible one is drawn: the frame is flat grey except a 61 px marker in the middle.
        let dark = out.image.pixels().filter(|p| p[0] < 100).count();
        assert!(dark > 1000 && dark < (side * side) as usize, "dark {dark}");
    }

    #[test]
    fn corner_pose_is_exact_and_clockwise_checked() {
        let g = grid();
        let quad = [
            Vec2::new(300.0, 200.0),
            Vec2::new(620.0, 240.0),
            Vec2::new(600.0, 520.0),
            Vec2::new(330.0, 500.0),
        ];
        let scene = Scene::new().marker(MarkerPlacement::with_corners(g.clone(), quad));
        let out = scene.render();
        let t = &out.markers[0];
        for (c, q) in t.corners.iter().zip(quad) {
            assert!(close(*c, q, 1e-3));
        }
        assert!(t.visible);
        // Every data cell centre shows that cell's colour.
        for r in 0..10 {
            for c in 0..10 {
                let p = t.cell_center(r, c);
                let v = out.image.get_pixel(p.x as u32, p.y as u32)[0];
                assert_eq!(v, if g.get(r, c) { 255 } else { 0 }, "cell ({r}, {c})");
            }
        }
        let mut mirrored = quad;
        mirrored.swap(1, 3);
        let t = &Scene::new()
            .marker(MarkerPlacement::with_corners(g, mirrored))
            .truths()[0];
        assert!(!t.facing && !t.visible);
    }

    #[test]
    fn rendering_is_deterministic_from_the_seed() {
        let mk = |seed| {
            Scene::new()
                .background(Background::clutter())
                .marker(MarkerPlacement::at_distance(grid(), 0.2, 1.5).angles(20.0, 10.0, 33.0))
                .noise(5.0)
                .blur(0.8)
                .seed(seed)
                .render()
                .image
        };
        assert_eq!(mk(1), mk(1));
        assert_ne!(mk(1), mk(2));
    }

    #[test]
    fn odd_scenes_do_not_panic() {
        let g = grid();
        let scene = Scene::new()
            .marker(MarkerPlacement::at_distance(g.clone(), 0.2, 0.0))
            .marker(MarkerPlacement::at_distance(g.clone(), 0.2, -1.0))
            .marker(MarkerPlacement::at_distance(g.clone(), 0.2, 0.05).angles(80.0, 0.0, 0.0))
            .marker(MarkerPlacement::at_distance(g.clone(), 0.2, 1.0).angles(90.0, 0.0, 0.0))
            .marker(MarkerPlacement::at_distance(g.clone(), 0.2, 1e6))
            .marker(MarkerPlacement::facing(g.clone(), 0.0, Vec2::ZERO, 0.0))
            .marker(MarkerPlacement::with_corners(g.clone(), [Vec2::ZERO; 4]));
        let out = scene.render();
        assert_eq!(out.markers.len(), 7);
        assert!(!out.markers[0].visible && !out.markers[1].visible);
        assert!(!out.markers[6].visible);
        // Straddling the camera plane (the left edge is behind): drawn in part, reported not in
        // front.
        let straddle = Scene::new()
            .marker(MarkerPlacement::at_distance(g.clone(), 0.2, 0.05).angles(80.0, 0.0, 0.0))
            .render();
        assert!(!straddle.markers[0].in_front && !straddle.markers[0].visible);
        assert!(straddle.image.pixels().any(|p| p[0] == 0));
        // A marker straddling the camera plane is drawn in part, not at all behind.
        let tiny = Scene::new()
            .camera(Camera::tello_scaled(8, 6))
            .marker(MarkerPlacement::facing(
                grid(),
                4.0,
                Vec2::new(4.0, 3.0),
                45.0,
            ))
            .render();
        assert_eq!(tiny.image.dimensions(), (8, 6));
    }

    #[test]
    fn paper_sheet_surrounds_the_marker_on_a_darker_table() {
        let g = grid();
        let out = Scene::new()
            .background(Background::paper_on_table())
            .marker(MarkerPlacement::facing(
                g,
                120.0,
                Vec2::new(480.0, 360.0),
                0.0,
            ))
            .render();
        // Quiet zone spans 80 px each side of the border's 60 px half side; the sheet is 10 %
        // wider than the quiet zone (176 px) and √2 taller (249 px).
        let px = |x, y| out.image.get_pixel(x, y)[0];
        assert_eq!(px(480 - 85, 360), 255, "sheet left of the quiet zone");
        assert_eq!(px(480, 360 - 120), 255, "sheet above the quiet zone");
        assert!(px(480 - 95, 360) < 100, "table beyond the sheet's side");
        assert!(px(480, 360 - 130) < 100, "table beyond the sheet's top");
        assert!(px(20, 20) < 100);
    }

    #[test]
    fn nearer_markers_cover_farther_ones() {
        let white = BitGrid::filled(GridSize::DEFAULT, true);
        let black = BitGrid::filled(GridSize::DEFAULT, false);
        // Listed near first: drawing order must follow depth, not the list.
        let out = Scene::new()
            .marker(MarkerPlacement::at_distance(white, 0.2, 1.0).quiet(0))
            .marker(MarkerPlacement::at_distance(black, 0.6, 2.0).quiet(0))
            .render();
        let c = out.image.get_pixel(480, 360)[0];
        assert_eq!(c, 255, "the near white marker's centre shows");
        assert_eq!(
            out.image.get_pixel(480 + 120, 360)[0],
            0,
            "the far black one around it"
        );
    }

    /// A wide-angle lens: strong barrel distortion with some decentring.
    fn fisheye() -> Camera {
        Camera {
            k1: -0.26,
            k2: 0.08,
            p1: 0.0015,
            p2: -0.001,
            k3: 0.0,
            ..Camera::pinhole(960, 720, 700.0, 703.0, 472.0, 366.0)
        }
    }

    #[test]
    fn distorted_render_edges_are_where_the_lens_projects_them() {
        // All-white data: the border's outer left edge is a clean white (quiet zone) → black step.
        let cam = fisheye();
        let m = MarkerPlacement::at_distance(BitGrid::filled(GridSize::DEFAULT, true), 0.36, 1.0)
            .angles(15.0, -10.0, 0.0)
            .offset(-0.3, 0.05);
        let mut scene = Scene::new().camera(cam).marker(m.clone());
        scene.antialias = 16;
        let out = scene.render();
        let t = &out.markers[0];
        assert!(t.visible);
        // The 3-D left edge x = −half of the border, in the camera frame (same rotation as
        // `corners_follow_the_pinhole_model`).
        let r = DMat3::from_rotation_y((-15f64).to_radians())
            * DMat3::from_rotation_x(10f64.to_radians());
        let centre = DVec3::new(-0.3, 0.05, 1.0);
        let half = 0.18;
        let edge = |s: f64| r * DVec3::new(-half, s, 0.0) + centre;
        // Ground-truth corners are the lens's projection of the 3-D corners.
        let corners3 = [(-half, -half), (half, -half), (half, half), (-half, half)];
        for (c, (x, y)) in t.corners.iter().zip(corners3) {
            let want = cam.project(r * DVec3::new(x, y, 0.0) + centre).as_vec2();
            assert!(close(*c, want, 1e-3), "{c} vs {want}");
        }
        let (mut rows, mut off_pinhole, mut worst) = (0, 0.0f64, 0.0f64);
        let mut measured = Vec::new();
        // Rows crossed by the middle of the edge (away from the corners, within the black border).
        let (y_top, y_bot) = (cam.project(edge(-0.12)).y, cam.project(edge(0.12)).y);
        for y in (y_top.ceil() as u32)..(y_bot.floor() as u32) {
            let yc = y as f64 + 0.5;
            // The edge point projecting to this row's centre, by bisection along the edge.
            let (mut lo, mut hi) = (-0.12, 0.12);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if cam.project(edge(mid)).y < yc {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let want = cam.project(edge(lo));
            // Area left of the edge in this row = white coverage summed over the transition.
            let a = want.x.floor() as u32 - 4;
            let white: f64 = (a..a + 9)
                .map(|x| out.image.get_pixel(x, y)[0] as f64 / 255.0)
                .sum();
            let got = a as f64 + white;
            worst = worst.max((got - want.x).abs());
            off_pinhole = off_pinhole.max((cam.project_pinhole(edge(lo)).x - want.x).abs());
            measured.push(DVec2::new(got, yc));
            rows += 1;
        }
        assert!(rows > 150, "{rows} rows");
        assert!(worst < 0.03, "edge off the lens projection by {worst} px");
        // Not vacuous: the lens moves the edge by pixels and bends it visibly.
        assert!(off_pinhole > 5.0, "{off_pinhole}");
        let (first, last) = (measured[0], measured[measured.len() - 1]);
        let bow = measured
            .iter()
            .map(|p| {
                let d = last - first;
                ((p.x - first.x) * d.y - (p.y - first.y) * d.x).abs() / d.length()
            })
            .fold(0.0, f64::max);
        assert!(bow > 0.8, "the straight edge should bow, by {bow} px");
        // The same scene through a pinhole is today's exact render.
        let plain = Scene::new().marker(m).render();
        assert!(!plain.markers[0].camera.is_distorted());
    }

    #[test]
    fn placements_from_a_pose_round_trip_through_the_truth() {
        let mut checked = 0;
        for (yaw, pitch, roll) in [(0.0, 0.0, 0.0), (30.0, -20.0, 10.0), (-70.0, 45.0, 170.0)] {
            let m = MarkerPlacement::at_distance(grid(), 0.2, 1.5)
                .angles(yaw, pitch, roll)
                .offset(0.2, -0.1);
            let (r, t) = Scene::new().marker(m).truths()[0].marker_pose.unwrap();
            assert!((t - DVec3::new(0.2, -0.1, 1.5)).length() < 1e-12);
            assert!((r.determinant() - 1.0).abs() < 1e-12);
            let again = MarkerPlacement::with_pose(grid(), 0.2, r, t);
            let (r2, t2) = Scene::new().marker(again).truths()[0].marker_pose.unwrap();
            assert!((r2 - r).abs_diff_eq(DMat3::ZERO, 1e-12) && t2.distance(t) < 1e-12);
            checked += 1;
        }
        assert_eq!(checked, 3);
    }

    #[test]
    fn distorted_background_follows_the_same_lens() {
        // An ideal background: black left of x = 300, white right of it.
        let (w, h) = (960u32, 720u32);
        let bg = GrayImage::from_fn(w, h, |x, _| image::Luma([if x < 300 { 0 } else { 255 }]));
        let cam = fisheye();
        let out = Scene::new()
            .camera(cam)
            .background(Background::Image(std::sync::Arc::new(bg)))
            .render();
        let mut rows = 0;
        let mut moved = 0.0f64;
        for y in (40..680).step_by(20) {
            let v = |x: u32| out.image.get_pixel(x, y)[0] as f64;
            let x = (1..w - 1)
                .find(|&x| v(x) >= 127.5)
                .expect("an edge in every row");
            // Sub-pixel crossing between the centres of pixels x−1 and x.
            let f = (127.5 - v(x - 1)) / (v(x) - v(x - 1));
            let obs = DVec2::new(x as f64 - 0.5 + f, y as f64 + 0.5);
            let ideal = cam.undistort(obs);
            assert!((ideal.x - 300.0).abs() < 0.3, "row {y}: ideal {ideal}");
            moved = moved.max((obs.x - 300.0).abs());
            rows += 1;
        }
        assert_eq!(rows, 32);
        assert!(moved > 10.0, "{moved}");
    }

    #[test]
    fn corner_placements_keep_their_corners_through_a_lens() {
        let quad = [
            Vec2::new(100.0, 80.0),
            Vec2::new(420.0, 120.0),
            Vec2::new(400.0, 420.0),
            Vec2::new(130.0, 400.0),
        ];
        let t = &Scene::new()
            .camera(fisheye())
            .marker(MarkerPlacement::with_corners(grid(), quad))
            .truths()[0];
        for (c, q) in t.corners.iter().zip(quad) {
            assert!(close(*c, q, 1e-3), "{c} vs {q}");
        }
        assert!(t.visible);
        assert!(close(t.border_point(1.0, 1.0), quad[2], 1e-3));
    }

    #[test]
    fn lighting_extremes_bound_the_luma() {
        let base = Scene::new()
            .background(Background::clutter())
            .marker(MarkerPlacement::at_distance(grid(), 0.2, 1.0))
            .noise(0.0);
        let dark = base.clone().lighting(Lighting::dark()).render().image;
        assert!(dark.pixels().all(|p| p[0] <= 60));
        assert!(dark.pixels().any(|p| p[0] >= 59));
        let bright = base.clone().lighting(Lighting::bright()).render().image;
        assert!(bright.pixels().all(|p| p[0] >= 200));
        let grad = base.lighting(Lighting::strong_gradient()).render();
        let t = &grad.markers[0];
        // The marker's white cells are dimmer on its left than on its right.
        let (l, r) = (t.border_point(0.02, 0.5), t.border_point(0.98, 0.5));
        let quiet = |p: Vec2, dx: f32| grad.image.get_pixel((p.x + dx) as u32, p.y as u32)[0];
        assert!(quiet(l, -5.0) + 20 < quiet(r, 5.0));
    }
}

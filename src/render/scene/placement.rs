//! Where things are in a scene: the camera's pose in the world, how each marker is placed
//! (relative to the camera, in the world, in the image, or by its corners), and where it ended
//! up in the image ([`MarkerTruth`], the ground truth). The conventions are in [`super`].

use glam::{DMat3, DVec2, DVec3, Vec2};

use super::Camera;
use crate::grid::BitGrid;
use crate::render::raster::apply_homography;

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
pub(super) fn view_axes(yaw_deg: f64, pitch_deg: f64) -> [DVec3; 3] {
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

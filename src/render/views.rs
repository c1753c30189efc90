//! A printed calibration sheet seen by a known camera from varied poses: photos to try
//! `hopdrone calibrate` on without a camera, and to check what it recovers against the truth.

use glam::{DMat3, DVec2, DVec3};
use rand::{Rng, SeedableRng};

use super::sheet::SheetDescription;
use super::{Background, MarkerPlacement, Scene};
use crate::camera::Camera;
use crate::grid::{BitGrid, GridSize};

/// One view: the page's rotation (page → camera) and where its centre is (camera frame, m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SheetPose {
    /// Page → camera: the page's x (right) and y (down) axes in camera coordinates.
    pub rotation: DMat3,
    /// The page's centre in the camera frame, metres (z forward).
    pub centre: DVec3,
}

/// The markers of `page` of `desc` seen by `camera` from `pose`, on a light grey table with
/// sensor noise; `seed` varies the noise.
pub fn sheet_view(
    desc: &SheetDescription,
    page: usize,
    camera: Camera,
    pose: SheetPose,
    seed: u64,
) -> Result<Scene, crate::grid::GridError> {
    let centre = DVec2::new(desc.page_w_mm, desc.page_h_mm) / 2000.0;
    let mut s = Scene::new()
        .camera(camera)
        .background(Background::Flat(235))
        .noise(2.0)
        .seed(seed);
    for m in desc.markers.iter().filter(|m| m.page == page) {
        let grid = BitGrid::parse(GridSize::new(m.rows, m.cols)?, &m.bits)?;
        let mc =
            DVec2::new(m.x_mm + m.width_mm / 2.0, m.y_mm + m.height_mm / 2.0) / 1000.0 - centre;
        let p = pose.rotation * DVec3::new(mc.x, mc.y, 0.0) + pose.centre;
        s = s.marker(MarkerPlacement::with_pose(
            grid,
            m.width_mm / 1000.0,
            pose.rotation,
            p,
        ));
    }
    Ok(s)
}

/// `n` poses from which the markers of `page` fill about three quarters of `camera`'s frame
/// height, tilted 15° to 40° about axes all round (what a calibration needs: tilt in every
/// direction) and rolled up to ±30°. The same seed gives the same poses.
pub fn calibration_poses(
    desc: &SheetDescription,
    page: usize,
    camera: &Camera,
    n: usize,
    seed: u64,
) -> Vec<SheetPose> {
    // The markers' block (in page metres), which the poses keep in the middle of the frame.
    let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
    for m in desc.markers.iter().filter(|m| m.page == page) {
        lo = lo.min(DVec2::new(m.x_mm, m.y_mm) / 1000.0);
        hi = hi.max(DVec2::new(m.x_mm + m.width_mm, m.y_mm + m.height_mm) / 1000.0);
    }
    let (block, offset) = if hi.x > lo.x {
        (
            (hi - lo).max_element(),
            (lo + hi) / 2.0 - DVec2::new(desc.page_w_mm, desc.page_h_mm) / 2000.0,
        )
    } else {
        (0.2, DVec2::ZERO)
    };
    let block_m = block;
    let z = camera.fy * block_m / (0.75 * camera.height as f64);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|i| {
            let tilt = rng.random_range(15.0f64..40.0).to_radians();
            // Tilt axes spread evenly round the circle, jittered.
            let phi = std::f64::consts::TAU * (i as f64 + rng.random_range(0.0..1.0)) / n as f64;
            let roll: f64 = rng.random_range(-0.5..0.5);
            let rotation = DMat3::from_axis_angle(DVec3::new(phi.cos(), phi.sin(), 0.0), tilt)
                * DMat3::from_rotation_z(roll);
            let centre = DVec3::new(
                rng.random_range(-0.05..0.05) * z,
                rng.random_range(-0.05..0.05) * z,
                z * rng.random_range(0.95..1.1),
            ) - rotation * DVec3::new(offset.x, offset.y, 0.0);
            SheetPose { rotation, centre }
        })
        .collect()
}

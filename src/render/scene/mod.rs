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

use glam::{DMat3, DVec2};
use image::GrayImage;

use super::background::Background;
use super::effects::{self, Lighting};
use super::lens::LensMap;
use super::marker::{layout_cell, layout_cells};
use super::raster::Layer;
use super::realism::Realism;
use geometry::Geometry;

mod geometry;
mod placement;
#[cfg(test)]
mod tests;

/// The camera: [`crate::camera::Camera`] (a pinhole with OpenCV's lens distortion). With a
/// distorted camera every pixel shows what the lens puts there (see [`render`]).
pub use crate::camera::Camera;

pub use placement::{CameraPose, MarkerPlacement, MarkerTruth, Pose};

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

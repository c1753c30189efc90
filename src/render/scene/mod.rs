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
use super::raster::{Layer, Window};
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
    /// The lens, its intrinsics and distortion.
    pub camera: Camera,
    /// Where the camera is, for markers placed in the world.
    pub camera_pose: CameraPose,
    /// Every marker in view, drawn in order.
    pub markers: Vec<MarkerPlacement>,
    /// What lies behind the markers.
    pub background: Background,
    /// The light falling on the scene.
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
    /// Sets the camera.
    pub fn camera(mut self, camera: Camera) -> Self {
        self.camera = camera;
        self
    }
    /// Sets the camera's pose.
    pub fn camera_pose(mut self, pose: CameraPose) -> Self {
        self.camera_pose = pose;
        self
    }
    /// Adds a marker.
    pub fn marker(mut self, marker: MarkerPlacement) -> Self {
        self.markers.push(marker);
        self
    }
    /// Sets the background.
    pub fn background(mut self, background: Background) -> Self {
        self.background = background;
        self
    }
    /// Sets the lighting.
    pub fn lighting(mut self, lighting: Lighting) -> Self {
        self.lighting = lighting;
        self
    }
    /// Sets the sensor noise σ, luma units.
    pub fn noise(mut self, sigma: f32) -> Self {
        self.noise_sigma = sigma;
        self
    }
    /// Sets the optical blur σ, pixels.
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
    /// Sets the seed of the background and the noise.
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
    /// The frame.
    pub image: GrayImage,
    /// Where each marker landed in it, in the order of [`Scene::markers`]: the ground truth tests
    /// compare against.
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
    let mut buf = backdrop_raw(scene, lens.as_deref());
    let geoms: Vec<Geometry> = scene.markers.iter().map(|m| scene.geometry(m)).collect();
    let truths: Vec<MarkerTruth> = scene
        .markers
        .iter()
        .zip(&geoms)
        .map(|(m, g)| g.truth(m, cam))
        .collect();
    for_each_layer(scene, &geoms, lens.as_deref(), &mut |layer| {
        layer.draw(&mut buf, w, h, scene.antialias)
    });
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

/// The background as the lens sees it, before lighting: what every frame starts from.
fn backdrop_raw(scene: &Scene, lens: Option<&LensMap>) -> Vec<f32> {
    let cam = &scene.camera;
    let buf = scene
        .background
        .render(cam.width as usize, cam.height as usize, scene.seed);
    match lens {
        Some(lens) if !matches!(scene.background, Background::Flat(_)) => lens.warp(&buf),
        _ => buf,
    }
}

/// A camera's frame without its markers, kept so that [`Scene::render_on`] redraws only the
/// pixels around the markers: the simulator renders one camera 15 to 30 times a second, and
/// most of each frame is the same background under the same light.
#[derive(Debug, Clone)]
pub struct Backdrop {
    camera: Camera,
    background: Background,
    lighting: Lighting,
    blur_sigma: f32,
    /// The seed, for the backgrounds drawn from it (`None`: the background ignores it).
    seed: Option<u64>,
    /// The background before lighting, as [`render`] starts from it.
    raw: Raw,
    /// The finished frame with no markers.
    empty: Vec<u8>,
}

/// The background before lighting: as bytes when every value is a whole luma (flat walls and
/// prerendered images: a quarter of the memory, kept once per simulated camera), else as floats.
#[derive(Debug, Clone)]
enum Raw {
    Bytes(Vec<u8>),
    Floats(Vec<f32>),
}

impl Raw {
    fn new(buf: Vec<f32>) -> Raw {
        if buf
            .iter()
            .all(|&v| (0.0..=255.0).contains(&v) && v.fract() == 0.0)
        {
            Raw::Bytes(buf.iter().map(|&v| v as u8).collect())
        } else {
            Raw::Floats(buf)
        }
    }

    /// Appends the pixels `from..to` to `out`.
    fn extend(&self, out: &mut Vec<f32>, from: usize, to: usize) {
        match self {
            Raw::Bytes(b) => out.extend(b[from..to].iter().map(|&v| v as f32)),
            Raw::Floats(f) => out.extend_from_slice(&f[from..to]),
        }
    }
}

impl Backdrop {
    /// Whether `scene` is drawn on this backdrop: same camera, background, light and blur, and
    /// nothing drawn per frame over the whole image (no noise, no [`Realism`]).
    pub fn fits(&self, scene: &Scene) -> bool {
        scene.in_parts()
            && self.camera == scene.camera
            && self.background == scene.background
            && self.lighting == scene.lighting
            && self.blur_sigma.to_bits() == scene.blur_sigma.to_bits()
            && self.seed == scene.background_seed()
    }
}

impl Scene {
    /// Whether a frame can be drawn in parts: everything after the geometry is local (lighting,
    /// blur), not drawn over the whole image from the seed (noise, the realistic camera).
    fn in_parts(&self) -> bool {
        (self.noise_sigma.is_nan() || self.noise_sigma <= 0.0) && self.realism == Realism::default()
    }

    /// The seed as far as the background depends on it.
    fn background_seed(&self) -> Option<u64> {
        match self.background {
            Background::Flat(_) | Background::Image(_) => None,
            _ => Some(self.seed),
        }
    }

    /// This scene's frame without its markers, for [`Scene::render_on`]; `None` when frames
    /// cannot be drawn in parts (sensor noise or [`Realism`] cover the whole image anew).
    pub fn backdrop(&self) -> Option<Backdrop> {
        if !self.in_parts() {
            return None;
        }
        let lens = self
            .camera
            .is_distorted()
            .then(|| LensMap::for_camera(&self.camera));
        let raw = Raw::new(backdrop_raw(self, lens.as_deref()));
        let empty = Scene {
            markers: Vec::new(),
            ..self.clone()
        }
        .render()
        .image
        .into_raw();
        Some(Backdrop {
            camera: self.camera,
            background: self.background.clone(),
            lighting: self.lighting,
            blur_sigma: self.blur_sigma,
            seed: self.background_seed(),
            raw,
            empty,
        })
    }

    /// Renders the frame on `backdrop`, redrawing only the rectangle the markers touch (grown by
    /// the blur's reach): pixel for pixel what [`render`] gives, for a fraction of the work when
    /// the markers fill a small part of the view. A backdrop that does not
    /// [fit](Backdrop::fits) the scene is ignored and the whole frame rendered.
    pub fn render_on(&self, backdrop: &Backdrop) -> RenderedScene {
        if !backdrop.fits(self) {
            return render(self);
        }
        let cam = &self.camera;
        let (w, h) = (cam.width as usize, cam.height as usize);
        let lens = cam.is_distorted().then(|| LensMap::for_camera(cam));
        let geoms: Vec<Geometry> = self.markers.iter().map(|m| self.geometry(m)).collect();
        let truths: Vec<MarkerTruth> = self
            .markers
            .iter()
            .zip(&geoms)
            .map(|(m, g)| g.truth(m, cam))
            .collect();
        let mut touched: Option<(usize, usize, usize, usize)> = None;
        for_each_layer(self, &geoms, lens.as_deref(), &mut |layer| {
            if let Some((x0, y0, x1, y1)) = layer.bounds(w, h) {
                touched = Some(match touched {
                    None => (x0, y0, x1, y1),
                    Some((a, b, c, d)) => (a.min(x0), b.min(y0), c.max(x1), d.max(y1)),
                });
            }
        });
        let mut image = backdrop.empty.clone();
        if let Some(t) = touched {
            let reach = effects::blur_reach(self.blur_sigma);
            let grow = |(x0, y0, x1, y1): (usize, usize, usize, usize)| {
                (
                    x0.saturating_sub(reach),
                    y0.saturating_sub(reach),
                    (x1 + reach).min(w),
                    (y1 + reach).min(h),
                )
            };
            // The pixels that change, and around them what their blur reads.
            let (cx0, cy0, cx1, cy1) = grow(t);
            let (bx0, by0, bx1, by1) = grow((cx0, cy0, cx1, cy1));
            let win = Window {
                x0: bx0,
                y0: by0,
                width: bx1 - bx0,
                height: by1 - by0,
            };
            let mut buf = Vec::with_capacity(win.width * win.height);
            for y in by0..by1 {
                backdrop.raw.extend(&mut buf, y * w + bx0, y * w + bx1);
            }
            for_each_layer(self, &geoms, lens.as_deref(), &mut |layer| {
                layer.draw_in(&mut buf, win, w, h, self.antialias)
            });
            self.lighting
                .apply_in(&mut buf, (bx0, by0, win.width), w, h);
            effects::gaussian_blur(&mut buf, win.width, win.height, self.blur_sigma);
            for y in cy0..cy1 {
                let from = (y - by0) * win.width + (cx0 - bx0);
                effects::quantize_into(
                    &buf[from..from + (cx1 - cx0)],
                    &mut image[y * w + cx0..y * w + cx1],
                );
            }
        }
        RenderedScene {
            image: GrayImage::from_raw(cam.width, cam.height, image)
                .expect("the backdrop has width × height pixels"),
            markers: truths,
        }
    }
}

/// Calls `f` with every layer the markers draw, far to near: for each marker that faces the
/// camera, its paper sheet (on [`Background::PaperOnTable`]) and then its cells with their quiet
/// zone. [`render`] draws them; [`Scene::render_on`] first asks where they go.
fn for_each_layer(
    scene: &Scene,
    geoms: &[Geometry],
    lens: Option<&LensMap>,
    f: &mut dyn FnMut(&Layer),
) {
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
            f(&Layer {
                hinv,
                h: g.h,
                origin: DVec2::new(-sw / 2.0, -sh / 2.0),
                cell: DVec2::new(sw, sh),
                cols: 1,
                rows: 1,
                colours: &colours,
                lens,
            });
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
        f(&Layer {
            hinv,
            h: g.h,
            origin: DVec2::new(-half.x - q * cell.x, -half.y - q * cell.y),
            cell,
            cols: lc as usize,
            rows: lr as usize,
            colours: &colours,
            lens,
        });
    }
}

fn invertible(h: &DMat3) -> Option<DMat3> {
    let det = h.determinant();
    (det.is_finite() && det.abs() > 1e-300).then(|| h.inverse())
}

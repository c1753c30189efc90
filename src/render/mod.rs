//! Drawing markers and camera scenes with exact ground truth: the tests' fixtures, the printable
//! markers and the simulator's camera.
//!
//! - [`marker`]: flat marker images with exact cells, and printable SVG.
//! - [`scene`]: markers seen through a camera ([`crate::camera`]: a pinhole, or one with lens
//!   distortion), with backgrounds, lighting, blur and noise, and the exact image position of
//!   each marker's corners (the conventions are in its docs).
//! - [`background`]: flat, clutter, a sheet of paper on a table, the television distractor, or
//!   any image; [`effects`]: lighting, blur, noise, quantisation; [`realism`]: what a real camera
//!   adds (defocus, motion blur, vignetting, shot and read noise, JPEG or H.264).
//! - [`sheet`]: printable pages of several labelled markers (a mission's patterns).
//!
//! ```
//! use hopdrone::render::{Background, MarkerPlacement, Scene};
//! use hopdrone::{BitGrid, GridSize};
//! let grid = BitGrid::filled(GridSize::DEFAULT, true);
//! let frame = Scene::new()
//!     .marker(MarkerPlacement::at_distance(grid, 0.2, 1.5).angles(30.0, 0.0, 10.0))
//!     .background(Background::clutter())
//!     .noise(3.0)
//!     .seed(7)
//!     .render();
//! assert!(frame.markers[0].visible);
//! assert_eq!(frame.image.dimensions(), (960, 720));
//! ```
//!
//! Pixel convention: pixel `(x, y)` covers `[x, x+1) × [y, y+1)`; its centre is `(x+0.5, y+0.5)`.
//!
//! Speed (CPU time per 960×720 frame on the shared 2-core machine, `benches/render.rs` has the
//! criterion version): empty frame 0.3 ms; one marker at 1 m 2.5 ms; a marker filling the frame
//! (0.35 m) 10 ms; clutter background +1.7 ms (or nothing with [`Background::prerendered`]); blur
//! σ = 1 about +4 ms; noise about +6 ms. Rendering is single-threaded, so frames render in parallel.

pub mod background;
pub mod effects;
mod lens;
pub mod marker;
mod raster;
pub mod realism;
pub mod scene;
pub mod sheet;
pub mod views;

pub use background::Background;
pub use effects::Lighting;
pub use marker::{marker_image, marker_svg};
pub use raster::{apply_homography, homography_from_points};
pub use realism::{Compression, Realism};
pub use scene::{
    render, Camera, CameraPose, MarkerPlacement, MarkerTruth, Pose, RenderedScene, Scene,
};

//! Reads the markers in an image: each one's corners and bits, and for 10×10 markers the
//! pattern of the built-in set it is.
//!
//! Run it (`--release`: debug image code is slow):
//!
//! ```text
//! cargo run --release --example read_markers                  # a rendered frame of two cards
//! cargo run --release --example read_markers -- photo.jpg     # your PNG or JPEG, 10×10 markers
//! cargo run --release --example read_markers -- testdata/realphotos/tello/1901.png 6x6
//! ```
//!
//! The last is a photo from a Tello's camera of 6×6 AprilTags (their cells, not our patterns).

use std::io::Write;

use anyhow::Context;
use glam::Vec2;
use hopdrone::detect::{Detection, Detector, DetectorConfig};
use hopdrone::grid::GridSize;
use hopdrone::hopfield::{PatternSet, Recognition, Recognizer};
use hopdrone::render::{MarkerPlacement, Scene};
use image::GrayImage;

fn main() -> anyhow::Result<()> {
    let mut args = std::env::args().skip(1);
    let (image, grid) = match args.next() {
        Some(path) => {
            let image = image::open(&path)
                .with_context(|| format!("cannot read the image {path} (PNG or JPEG)"))?
                .to_luma8();
            let grid = match args.next() {
                Some(g) => g.parse()?,
                None => GridSize::DEFAULT,
            };
            (image, grid)
        }
        None => (rendered(), GridSize::DEFAULT),
    };
    let markers = read_markers(&image, grid);
    let recognizer = Recognizer::builtin();
    // Written, not printed: a closed pipe (`| head`) ends the program with an error, not a panic.
    let mut out = std::io::stdout().lock();
    let (w, h) = image.dimensions();
    writeln!(
        out,
        "{} marker(s) of {grid} cells in {w}x{h}",
        markers.len()
    )?;
    for (i, m) in markers.iter().enumerate() {
        let corners: Vec<String> = m
            .corners
            .iter()
            .map(|p| format!("({:.1}, {:.1})", p.x, p.y))
            .collect();
        writeln!(
            out,
            "{i}: corners {}, margin {:.2}",
            corners.join(" "),
            m.margin
        )?;
        writeln!(out, "   bits {}", m.bits.to_bit_string())?;
        if grid == recognizer.set().size {
            match recognizer.recognize(&m.bits) {
                Recognition::Known {
                    name,
                    rotation,
                    distance,
                    ..
                } => {
                    let turned = 90 * rotation as u32;
                    writeln!(
                        out,
                        "   pattern '{name}', turned {turned}°, {distance} bit(s) off"
                    )?
                }
                Recognition::Unknown { reason } => writeln!(out, "   no pattern: {reason}")?,
            }
        }
    }
    Ok(())
}

/// The markers in `image`, with the detector's defaults for markers of `grid` cells.
pub fn read_markers(image: &GrayImage, grid: GridSize) -> Vec<Detection> {
    Detector::new(DetectorConfig::for_grid(grid)).detect(image)
}

/// Two cards of the built-in set as the Tello's camera sees them: one upright, one turned 30°.
pub fn rendered() -> GrayImage {
    let set = PatternSet::builtin();
    Scene::new()
        .marker(MarkerPlacement::facing(
            set.patterns[0].grid.clone(),
            180.0,
            Vec2::new(280.0, 360.0),
            0.0,
        ))
        .marker(MarkerPlacement::facing(
            set.patterns[1].grid.clone(),
            120.0,
            Vec2::new(680.0, 330.0),
            30.0,
        ))
        .noise(3.0)
        .render()
        .image
}

//! The detector through the realistic camera (`render::realism`): sensor noise that grows as the
//! light falls, defocus, motion blur, vignetting, lens distortion, and JPEG or the Tello's H.264.

mod common_detect;

use common_detect::*;
use glam::Vec2;
use hopdrone::detect::{Detector, DetectorConfig};
use hopdrone::render::background::Background;
use hopdrone::render::scene::{MarkerPlacement, Scene};
use hopdrone::render::{Compression, Realism};
use hopdrone::GridSize;

/// Writes a few realistic frames for looking at (`--ignored`, `OUT=dir`).
#[test]
#[ignore]
fn write_realistic_frames() {
    let dir = std::env::var("OUT").unwrap_or("/tmp".into());
    for (i, d) in [2.0, 4.0, 7.0].into_iter().enumerate() {
        let g = random_grid(GridSize::DEFAULT, i as u64);
        let r = Scene::new()
            .realistic_tello()
            .marker(MarkerPlacement::at_distance(g, 0.2, d).angles(20.0, 0.0, 5.0))
            .background(Background::clutter())
            .seed(i as u64)
            .render();
        r.image.save(format!("{dir}/real-{d}m.png")).unwrap();
    }
}

//! Calibration on renders of a printed sheet seen through a known distorted camera.

mod common_cli;
use common_cli::*;

use glam::{DMat3, DVec2, DVec3};
use hopdrone::camera::Camera;
use hopdrone::detect::calibrate::{
    border_corners, calibrate, CalibrationError, Target, TargetMarker, View,
};
use hopdrone::detect::{Detector, DetectorConfig};
use hopdrone::hopfield::PatternSet;
use hopdrone::render::sheet::{SheetDescription, SheetItem, SheetLayout};
use hopdrone::render::{Background, MarkerPlacement, Scene};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The built-in patterns on one A4 page with 40 mm markers, as `hopdrone render sheet
/// --size-mm 40` prints them.
fn sheet() -> SheetDescription {
    let items: Vec<SheetItem> = PatternSet::builtin()
        .patterns
        .iter()
        .map(|p| SheetItem {
            grid: p.grid.clone(),
            title: p.name.clone(),
            caption: String::new(),
        })
        .collect();
    SheetDescription::new(&items, &SheetLayout::a4(40.0)).unwrap()
}

fn target(desc: &SheetDescription) -> Target {
    Target {
        markers: desc
            .markers
            .iter()
            .filter(|m| m.page == 1)
            .map(|m| TargetMarker {
                grid: hopdrone::BitGrid::parse(
                    hopdrone::GridSize::new(m.rows, m.cols).unwrap(),
                    &m.bits,
                )
                .unwrap(),
                corners: border_corners(
                    m.x_mm / 1000.0,
                    m.y_mm / 1000.0,
                    m.width_mm / 1000.0,
                    m.height_mm / 1000.0,
                ),
            })
            .collect(),
    }
}

/// The page seen by `cam` with rotation `r` (page → camera) and the page's centre at `c`.
fn view_scene(desc: &SheetDescription, cam: Camera, r: DMat3, c: DVec3, seed: u64) -> Scene {
    let centre = DVec2::new(desc.page_w_mm, desc.page_h_mm) / 2000.0;
    let mut s = Scene::new()
        .camera(cam)
        .background(Background::Flat(235))
        .noise(2.0)
        .seed(seed);
    for m in desc.markers.iter().filter(|m| m.page == 1) {
        let grid =
            hopdrone::BitGrid::parse(hopdrone::GridSize::new(m.rows, m.cols).unwrap(), &m.bits)
                .unwrap();
        let mc =
            DVec2::new(m.x_mm + m.width_mm / 2.0, m.y_mm + m.height_mm / 2.0) / 1000.0 - centre;
        let p = r * DVec3::new(mc.x, mc.y, 0.0) + c;
        s = s.marker(MarkerPlacement::with_pose(grid, m.width_mm / 1000.0, r, p));
    }
    s
}

fn random_views(cam: Camera, n: usize, max_tilt: f64, seed: u64) -> Vec<View> {
    let desc = sheet();
    let tgt = target(&desc);
    let det = Detector::new(DetectorConfig::default());
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|i| {
            let tilt = rng.random_range(0.4 * max_tilt..=max_tilt).to_radians();
            let phi: f64 = rng.random_range(0.0..std::f64::consts::TAU);
            let roll: f64 = rng.random_range(-0.5..0.5);
            let r = DMat3::from_axis_angle(DVec3::new(phi.cos(), phi.sin(), 0.0), tilt)
                * DMat3::from_rotation_z(roll);
            let c = DVec3::new(
                rng.random_range(-0.03..0.03),
                rng.random_range(-0.03..0.03),
                rng.random_range(0.32..0.42),
            );
            let img = view_scene(&desc, cam, r, c, i as u64).render().image;
            tgt.match_view(&det.detect(&img))
        })
        .collect()
}

#[test]
fn renders_through_a_known_lens_give_it_back() {
    let truth = Camera {
        k1: -0.12,
        k2: 0.05,
        p1: 0.0008,
        p2: -0.0006,
        ..Camera::pinhole(960, 720, 905.0, 910.0, 487.0, 352.0)
    };
    let views = random_views(truth, 16, 40.0, 7);
    let markers: usize = views.iter().map(|v| v.markers).sum();
    assert!(markers >= 16 * 5, "{markers} markers matched in 16 views");
    let cal = calibrate(&views, 960, 720).unwrap();
    let c = cal.camera;
    eprintln!("{c:?} rms {}", cal.rms_px);
    for (name, got, want) in [
        ("fx", c.fx, truth.fx),
        ("fy", c.fy, truth.fy),
        ("cx", c.cx, truth.cx),
        ("cy", c.cy, truth.cy),
    ] {
        assert!((got - want).abs() < 0.005 * want, "{name} {got} vs {want}");
    }
    assert!((c.k1 - truth.k1).abs() < 0.01, "k1 {}", c.k1);
    assert!(cal.rms_px < 0.2, "rms {}", cal.rms_px);
    assert_eq!((c.width, c.height), (960, 720));
    assert_eq!(cal.view_rms_px.len(), 16);
}

#[test]
fn too_few_or_head_on_views_are_refused_with_what_to_do() {
    let cam = Camera::tello();
    let few = random_views(cam, 3, 35.0, 1);
    let e = calibrate(&few, 960, 720).unwrap_err();
    assert!(
        matches!(e, CalibrationError::TooFewViews { got: 3, .. }),
        "{e}"
    );
    assert!(e.to_string().contains("10–30 photos"), "{e}");
    let flat = random_views(cam, 7, 4.0, 2);
    let e = calibrate(&flat, 960, 720).unwrap_err();
    assert!(matches!(e, CalibrationError::Degenerate(_)), "{e}");
    assert!(e.to_string().contains("tilt the sheet"), "{e}");
}

#[test]
fn the_command_reads_the_sheet_render_wrote_and_writes_a_camera() {
    let dir = std::env::temp_dir().join(format!("hopdrone-calibrate-cli-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("photos")).unwrap();
    let bin = env!("CARGO_BIN_EXE_hopdrone");
    let out = std::process::Command::new(bin)
        .args(["render", "sheet", "--size-mm", "40", "-o"])
        .arg(dir.join("calib.svg"))
        .output()
        .unwrap();
    succeeded(&out);
    let desc = SheetDescription::from_toml(
        &std::fs::read_to_string(dir.join("calib.layout.toml")).unwrap(),
    )
    .unwrap();
    // The layout file places the built-in patterns as `sheet()` does (the mission names them).
    let strip = |d: &SheetDescription| -> Vec<(String, f64, f64)> {
        d.markers
            .iter()
            .map(|m| (m.bits.clone(), m.x_mm, m.y_mm))
            .collect()
    };
    assert_eq!(strip(&desc), strip(&sheet()));
    let truth = Camera {
        k1: -0.1,
        ..Camera::pinhole(960, 720, 915.0, 915.0, 478.0, 362.0)
    };
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for i in 0..12 {
        let tilt = rng.random_range(15.0f64..40.0).to_radians();
        let phi: f64 = rng.random_range(0.0..std::f64::consts::TAU);
        let r = DMat3::from_axis_angle(DVec3::new(phi.cos(), phi.sin(), 0.0), tilt);
        let c = DVec3::new(0.0, 0.0, rng.random_range(0.33..0.4));
        let img = view_scene(&desc, truth, r, c, i).render().image;
        img.save(dir.join(format!("photos/{i:02}.png"))).unwrap();
    }
    let cam_file = dir.join("camera.toml");
    let out = std::process::Command::new(bin)
        .arg("calibrate")
        .arg(dir.join("photos"))
        .arg("--sheet")
        .arg(dir.join("calib.svg"))
        .arg("-o")
        .arg(&cam_file)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    succeeded(&out);
    assert!(stdout.contains("RMS reprojection error"), "{stdout}");
    let cam = Camera::load(&cam_file).unwrap();
    assert!((cam.fx - truth.fx).abs() < 0.005 * truth.fx, "{cam:?}");
    assert!((cam.k1 - truth.k1).abs() < 0.01, "{cam:?}");
    // Three photos are refused with what to do.
    for i in 3..12 {
        std::fs::remove_file(dir.join(format!("photos/{i:02}.png"))).unwrap();
    }
    let out = std::process::Command::new(bin)
        .arg("calibrate")
        .arg(dir.join("photos"))
        .arg("--sheet")
        .arg(dir.join("calib.layout.toml"))
        .arg("-o")
        .arg(&cam_file)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("take 10–30 photos"), "{err}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn render_views_gives_photos_that_calibrate_back_to_their_camera() {
    let dir = temp_dir("views");
    let sheet = dir.join("calib.svg");
    run_ok(
        hopdrone()
            .args(["render", "sheet", "--size-mm", "40", "-o"])
            .arg(&sheet),
    );
    let views = dir.join("views");
    let out = run_ok(
        hopdrone()
            .args(["render", "views", "--count", "12", "--sheet"])
            .arg(&sheet)
            .arg("-o")
            .arg(&views),
    );
    assert!(
        out.contains("wrote 12 photos") && out.contains("hopdrone calibrate"),
        "{out}"
    );
    let photos = (1..=12)
        .filter(|i| views.join(format!("{i:02}.png")).is_file())
        .count();
    assert_eq!(photos, 12);
    let truth = Camera::load(&views.join("true-camera.toml")).unwrap();
    // The default camera is the published Tello calibration, lens distortion and all.
    assert_eq!(truth, Camera::tello_calibrated());
    let cam_file = dir.join("camera.toml");
    let out = run_ok(
        hopdrone()
            .arg("calibrate")
            .arg(&views)
            .arg("--sheet")
            .arg(&sheet)
            .arg("-o")
            .arg(&cam_file),
    );
    assert!(out.contains("in 12 photos"), "{out}");
    let cam = Camera::load(&cam_file).unwrap();
    let mut checked = 0;
    for (name, got, want, tol) in [
        ("fx", cam.fx, truth.fx, 0.002 * truth.fx),
        ("fy", cam.fy, truth.fy, 0.002 * truth.fy),
        ("cx", cam.cx, truth.cx, 1.0),
        ("cy", cam.cy, truth.cy, 1.0),
        ("k1", cam.k1, truth.k1, 0.01),
        ("k2", cam.k2, truth.k2, 0.03),
    ] {
        assert!((got - want).abs() < tol, "{name} {got} vs {want}");
        checked += 1;
    }
    assert_eq!(checked, 6);
    let _ = std::fs::remove_dir_all(&dir);
}

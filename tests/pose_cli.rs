//! `hopdrone detect --marker-size/--camera` and `hopdrone calibrate` end to end.

mod common_cli;
use common_cli::*;

use glam::{DMat3, DVec3};
use hopdrone::camera::Camera;
use hopdrone::detect::lsq::rotation_angle_deg;
use hopdrone::pilot::Mission;
use hopdrone::render::{MarkerPlacement, Scene};

fn json_pose(line: &str) -> (DMat3, DVec3, serde_json::Value) {
    let v: serde_json::Value = serde_json::from_str(line).unwrap();
    let d = &v["detections"][0];
    let p = &d["pose"];
    let r: Vec<f64> = p["R"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let t: Vec<f64> = p["t"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    // Row-major in the JSON; glam is column-major.
    let m = DMat3::from_cols_array(&[r[0], r[3], r[6], r[1], r[4], r[7], r[2], r[5], r[8]]);
    (m, DVec3::new(t[0], t[1], t[2]), d.clone())
}

#[test]
fn detect_adds_the_pose_in_the_printed_orientation_with_patterns() {
    let dir = temp_dir("detect");
    // A camera file with distortion; the frame rendered through the same lens.
    let cam = Camera {
        k1: -0.08,
        k2: 0.02,
        ..Camera::tello_calibrated()
    };
    let cam_file = dir.join("cam.toml");
    cam.save(&cam_file, "test camera").unwrap();
    // `--patterns builtin` names the patterns as the default mission does.
    let set = Mission::builtin().patterns;
    let grid = set.patterns[1].grid.clone();
    let m = MarkerPlacement::at_distance(grid, 0.2, 1.4)
        .angles(25.0, -10.0, 90.0)
        .offset(0.15, -0.05);
    let scene = Scene::new().camera(cam).marker(m).noise(2.0);
    let (r_true, t_true) = scene.truths()[0].marker_pose.unwrap();
    let img = dir.join("frame.png");
    scene.render().image.save(&img).unwrap();

    let run = |extra: &[&str]| {
        let out = hopdrone()
            .args(["detect", "--json", "--marker-size", "0.2", "--camera"])
            .arg(&cam_file)
            .args(extra)
            .arg(&img)
            .output()
            .unwrap();
        succeeded(&out);
        String::from_utf8(out.stdout).unwrap()
    };
    let (r, t, d) = json_pose(run(&["--patterns", "builtin"]).trim());
    assert_eq!(d["pattern"], set.patterns[1].name.as_str());
    assert!(
        t.distance(t_true) < 0.01 * t_true.length(),
        "{t} vs {t_true}"
    );
    assert!(rotation_angle_deg(&r, &r_true) < 1.0, "{r:?}");
    let p = &d["pose"];
    assert!((p["distance"].as_f64().unwrap() - t_true.length()).abs() < 0.014);
    assert!(p["reproj_px"].as_f64().unwrap() < 0.5);
    assert!((0.0..=1.0).contains(&p["ambiguity"].as_f64().unwrap()));
    // Without patterns: the observed corner order, a quarter turn about z away here.
    let (r2, t2, _) = json_pose(run(&[]).trim());
    assert!(t2.distance(t) < 1e-4);
    let quarter = rotation_angle_deg(&r2, &r);
    assert!((quarter - 90.0).abs() < 1.0, "{quarter}");
    // Human output: distance and bearing.
    let out = hopdrone()
        .args(["detect", "--marker-size", "0.2", "--camera", "tello-ideal"])
        .arg(&img)
        .output()
        .unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains(" m away, bearing +"), "{text}");
    // A camera for another crop of the sensor is refused with what to do.
    let other = dir.join("other.toml");
    Camera::pinhole(1280, 720, 900.0, 900.0, 640.0, 360.0)
        .save(&other, "")
        .unwrap();
    let out = hopdrone()
        .args(["detect", "--marker-size", "0.2", "--camera"])
        .arg(&other)
        .arg(&img)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("hopdrone calibrate"), "{err}");
    let _ = std::fs::remove_dir_all(dir);
}

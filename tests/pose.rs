//! Pose targets: rendered Tello frames (issue 9's accuracy targets) and real photos with a known
//! rotation (duckietown's AprilTag test images).

use glam::{DMat3, DVec2, DVec3};
use hopdrone::camera::Camera;
use hopdrone::detect::lsq::rotation_angle_deg;
use hopdrone::detect::pose::{estimate_f64, MarkerPose, MarkerSize};
use hopdrone::detect::{Detector, DetectorConfig};
use hopdrone::experiment::pose::{run, summarize, PoseConfig, Source};
use hopdrone::GridSize;

/// Rendered through the Tello's published lens at 0.3–3 m and 0–60° viewing angle, sensor noise
/// σ = 2: median translation error ≤ 1 % of the distance, median rotation error ≤ 1°, the
/// ambiguity resolved wrong in ≤ 1 % of frames, from the detector's corners. Exact corners with
/// 0.2 px of noise (more than the detector's 0.08 px on these renders) meet the error targets too;
/// their ambiguity rate (2 % here) is reported by `hopdrone experiment pose`, not a target.
#[test]
fn rendered_tello_frames_meet_the_pose_targets() {
    let cfg = PoseConfig {
        distances_m: vec![0.3, 0.6, 1.0, 1.5, 2.0, 2.5, 3.0],
        angles_deg: vec![0.0, 15.0, 30.0, 45.0, 60.0],
        frames: 3,
        noise: 2.0,
        ..PoseConfig::default()
    };
    let out = run(&cfg, &DetectorConfig::default(), &|| {});
    assert_eq!(out.len(), 7 * 5 * 3);
    for src in [Source::Detected, Source::NoisyCorners] {
        let s = summarize(&out, src);
        eprintln!("{}: {s:?}", src.name());
        assert!(s.visible >= 80, "{s:?}");
        assert!(s.posed as f64 >= 0.95 * s.visible as f64, "{s:?}");
        assert!(s.median_translation_pct <= 1.0, "{s:?}");
        assert!(s.median_rotation_deg <= 1.0, "{s:?}");
        if src == Source::Detected {
            assert!(s.ambiguity_wrong_rate <= 0.01, "{s:?}");
        }
    }
}

/// The duckietown rotation photos: one tag36h11 (6×6 data cells) on a stand, turned −70°, 0° and
/// +70° about its vertical axis (`test_info.yaml`: K, tag size 0.065 m, "posx 0.30, posz 0.05,
/// rotz variable").
///
/// What the photos determine is checked: the turn between photos about the tag's vertical axis
/// (±70° within 3°, the right sign), the tag's centre and vertical axis the same in all three, and
/// the tag straight ahead (posy = 0). The yaml's position is not: with its K and tag size the tag
/// spans 106 px head-on, which puts it 0.21 m from the camera whatever the estimator (0.065 m ·
/// 330 px / 106 px); 0.30 m is the robot's distance, and the camera on a Duckiebot also looks down
/// (here by 16°, the tilt every photo shows).
#[test]
fn duckietown_rotation_photos_give_their_rotation() {
    let dir = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/testdata/realphotos/duckietown"
    );
    let yaml = std::fs::read_to_string(format!("{dir}/test_info.yaml")).unwrap();
    let section = &yaml[yaml.find("rotation_test:").expect("rotation_test section")..];
    let num_list = |key: &str| -> Vec<f64> {
        let line = section
            .lines()
            .find(|l| l.trim_start().starts_with(key))
            .unwrap();
        let v = line.split_once(':').unwrap().1;
        v.trim()
            .trim_matches(|c| c == '[' || c == ']')
            .split(',')
            .map(|x| x.trim().parse().unwrap())
            .collect()
    };
    let k = num_list("K:");
    let tag = num_list("tag_size:")[0];
    assert_eq!((k.len(), tag), (9, 0.065));
    let cam = Camera::pinhole(1056, 792, k[0], k[4], k[2], k[5]);
    // AprilTag 3's corners (decimate 1, in truth.json) for photos our detector misses.
    let truth: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(format!("{dir}/../truth.json")).unwrap())
            .unwrap();
    let det = Detector::new(DetectorConfig::for_grid(GridSize::new(6, 6).unwrap()));
    let size = MarkerSize::square(tag);
    let mut ours = 0;
    let mut poses: Vec<(f64, MarkerPose)> = Vec::new();
    for rotz in [0.0, -70.0, 70.0] {
        let name = format!("test_image_rotation_{rotz:.0}.png");
        let img = image::open(format!("{dir}/{name}")).unwrap().into_luma8();
        let found = det.detect(&img);
        // The tag stands upright: its printed top-left is the corner nearest the image's
        // top-left, where the detector starts (clockwise).
        let corners: [DVec2; 4] = match found.first() {
            Some(d) => {
                ours += 1;
                d.corners.map(|c| c.as_dvec2())
            }
            None => {
                let c = &truth["frames"][&name][0]["corners"];
                let p: Vec<DVec2> = (0..4)
                    .map(|i| DVec2::new(c[i][0].as_f64().unwrap(), c[i][1].as_f64().unwrap()))
                    .collect();
                // AprilTag's order is counter-clockwise from the bottom-left.
                [p[3], p[2], p[1], p[0]]
            }
        };
        let p = estimate_f64(&corners, size, &cam).unwrap();
        assert!(p.best.reproj_px < 1.5, "{name}: {:?}", p.best);
        poses.push((rotz, p));
    }
    assert!(ours >= 2, "our detector reads the 0° and −70° photos");
    let (_, p0) = poses[0];
    for (rotz, p) in &poses[1..] {
        // The turn between photos, in the tag's frame, about its vertical (y) axis.
        let rel = p0.rotation().transpose() * p.rotation();
        let angle = rotation_angle_deg(&DMat3::IDENTITY, &rel);
        assert!(
            (angle - rotz.abs()).abs() < 3.0,
            "rotz {rotz}: turned {angle}°"
        );
        let axis = glam::DQuat::from_mat3(&rel).to_axis_angle().0;
        assert!(axis.y.abs() > 0.98, "rotz {rotz}: axis {axis}");
        assert_eq!(
            (p.yaw_deg() - p0.yaw_deg()).signum(),
            rotz.signum(),
            "right edge away for positive rotz"
        );
        // Same stand, same place: centres within 2 cm, vertical axes within 3°.
        assert!(p.translation().distance(p0.translation()) < 0.02);
        let up = p
            .rotation()
            .y_axis
            .angle_between(p0.rotation().y_axis)
            .to_degrees();
        assert!(up < 3.0, "rotz {rotz}: vertical differs by {up}°");
    }
    for (rotz, p) in &poses {
        assert!(
            p.bearing_deg().abs() < 5.0,
            "rotz {rotz}: bearing {}",
            p.bearing_deg()
        );
        assert!(
            (p.distance() - 0.21).abs() < 0.02,
            "rotz {rotz}: {}",
            p.distance()
        );
        // The camera looks down by about 16°: the tag's downward axis leans away.
        let down = p.rotation().y_axis;
        let tilt = down.dot(DVec3::Z).asin().to_degrees();
        assert!((10.0..22.0).contains(&tilt), "rotz {rotz}: tilt {tilt}°");
    }
}

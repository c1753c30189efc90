//! AprilTag 3's `estimate_tag_pose` (orthogonal iteration from the homography, the better of its
//! two solutions) against hopdrone's `detect::pose` on the same frames and the same corners as
//! `hopdrone experiment pose`.
//!
//! AprilTag has no lens model, so both get corners undistorted through the known camera
//! (hopdrone's pose undistorts them itself; AprilTag's get them already ideal); the comparison
//! is of the pose algorithms alone.
//!
//! `cargo run --release --bin pose -- [FRAMES] [SEED]` (defaults 12 and 1) prints the CSV rows
//! and a summary like `hopdrone experiment pose`.
//!
//! Status: written against apriltag-sys's bindings as documented, not yet built or run (the first
//! build of this crate, which compiles hopdrone, openh264 and AprilTag's C sources anew, did not
//! finish on the shared machine in the session that wrote it); its figures are not in the docs.

use glam::{DMat3, DVec2, DVec3};
use hopdrone::detect::homography::Homography;
use hopdrone::detect::{pose as hpose, Detector, DetectorConfig};
use hopdrone::experiment::pose::{
    matching_detection, noisy_corners, pose_error, PoseConfig, PoseError, Source, Summary,
    TrialOutcome,
};
use rayon::prelude::*;

/// AprilTag 3's pose from four ideal-pixel corners (printed top-left first, clockwise).
fn apriltag_pose(ideal: &[DVec2; 4], cfg: &PoseConfig) -> Option<(DMat3, DVec3)> {
    use apriltag_sys as sys;
    // AprilTag's corners run counter-clockwise from the bottom-left; its H maps the ideal tag's
    // (−1,−1), (1,−1), (1,1), (−1,1) onto them.
    let p = [ideal[3], ideal[2], ideal[1], ideal[0]];
    let src = [
        DVec2::new(-1.0, -1.0),
        DVec2::new(1.0, -1.0),
        DVec2::new(1.0, 1.0),
        DVec2::new(-1.0, 1.0),
    ];
    let h = Homography::from_points(src, p)?.matrix();
    let cam = &cfg.camera;
    unsafe {
        let hm = sys::matd_create(3, 3);
        let data = (*hm).data.as_mut_slice(9);
        for r in 0..3 {
            for c in 0..3 {
                data[r * 3 + c] = h.col(c)[r];
            }
        }
        let mut det: sys::apriltag_detection_t = std::mem::zeroed();
        det.H = hm;
        for i in 0..4 {
            det.p[i] = [p[i].x, p[i].y];
        }
        let centre = Homography::from_matrix(h)?.project(DVec2::ZERO);
        det.c = [centre.x, centre.y];
        let mut info = sys::apriltag_detection_info_t {
            det: &mut det,
            tagsize: cfg.marker_size_m,
            fx: cam.fx,
            fy: cam.fy,
            cx: cam.cx,
            cy: cam.cy,
        };
        let mut pose: sys::apriltag_pose_t = std::mem::zeroed();
        sys::estimate_tag_pose(&mut info, &mut pose);
        sys::matd_destroy(hm);
        if pose.R.is_null() || pose.t.is_null() {
            return None;
        }
        let rd = (*pose.R).data.as_slice(9);
        let td = (*pose.t).data.as_slice(3);
        let r = DMat3::from_cols(
            DVec3::new(rd[0], rd[3], rd[6]),
            DVec3::new(rd[1], rd[4], rd[7]),
            DVec3::new(rd[2], rd[5], rd[8]),
        );
        let t = DVec3::new(td[0], td[1], td[2]);
        sys::matd_destroy(pose.R);
        sys::matd_destroy(pose.t);
        (r.is_finite() && t.is_finite()).then_some((r, t))
    }
}

/// A rotation error beyond this counts as the mirror solution chosen.
const GROSS_DEG: f64 = 4.0;

/// hopdrone's error with the same gross-error rule as AprilTag's.
fn gross(mut e: PoseError) -> PoseError {
    e.ambiguity_wrong = e.rotation_deg > GROSS_DEG;
    e
}

fn error_of((r, t): (DMat3, DVec3), truth: &(DMat3, DVec3)) -> PoseError {
    let rot = hopdrone::detect::lsq::rotation_angle_deg(&r, &truth.0);
    PoseError {
        translation_m: t.distance(truth.1),
        rotation_deg: rot,
        // AprilTag returns one pose, not both: a gross rotation error stands for the wrong
        // solution, for both estimators alike (see `gross`).
        ambiguity_wrong: rot > GROSS_DEG,
        reproj_px: f64::NAN,
        ambiguity: f64::NAN,
    }
}

fn main() {
    let mut args = std::env::args().skip(1);
    let frames = args.next().and_then(|s| s.parse().ok()).unwrap_or(12);
    let seed = args.next().and_then(|s| s.parse().ok()).unwrap_or(1);
    let cfg = PoseConfig {
        frames,
        seed,
        ..PoseConfig::default()
    };
    let n = cfg.points().len();
    let jobs: Vec<(usize, usize)> = (0..n).flat_map(|p| (0..frames).map(move |f| (p, f))).collect();
    // Per trial: (hopdrone outcome, AprilTag outcome) on the same corners.
    let results: Vec<(TrialOutcome, TrialOutcome)> = jobs
        .par_iter()
        .map_init(
            || Detector::new(DetectorConfig::default()),
            |det, &(p, f)| {
                let trial = cfg.trial(p, f);
                let rendered = trial.scene.render();
                let truth = &rendered.markers[0];
                let blank = TrialOutcome {
                    distance_m: trial.distance_m,
                    angle_deg: trial.angle_deg,
                    visible: truth.visible,
                    detected: None,
                    noisy: None,
                    corner_error_px: None,
                };
                let (mut ours, mut theirs) = (blank, blank);
                if !truth.visible {
                    return (ours, theirs);
                }
                let size = cfg.size();
                let both = |c: &[DVec2; 4]| {
                    let o = hpose::estimate_f64(c, size, &cfg.camera)
                        .ok()
                        .map(|p| gross(pose_error(&p, &trial.truth)));
                    let ideal = c.map(|q| cfg.camera.undistort(q));
                    let a = apriltag_pose(&ideal, &cfg).map(|p| error_of(p, &trial.truth));
                    (o, a)
                };
                if let Some((c, _)) = matching_detection(truth, &det.detect(&rendered.image)) {
                    (ours.detected, theirs.detected) = both(&c);
                }
                let noisy = noisy_corners(truth, cfg.corner_noise_px, trial.noise_seed);
                (ours.noisy, theirs.noisy) = both(&noisy);
                (ours, theirs)
            },
        )
        .collect();
    let (ours, theirs): (Vec<_>, Vec<_>) = results.into_iter().unzip();
    println!("{}", hopdrone::experiment::pose::to_csv(&cfg, &theirs).replace(",detected,", ",apriltag3 detected,").replace(",noisy corners,", ",apriltag3 noisy corners,"));
    let line = |who: &str, src: Source, s: &Summary, label: &str| {
        eprintln!(
            "{who:>9} {:>14} {label:>18}: posed {}/{}, translation median {:.2} cm = {:.3} % (p90 {:.3} %), rotation median {:.3} deg (p90 {:.3}), rotation > 4 deg {:.2} %",
            src.name(),
            s.posed,
            s.visible,
            s.median_translation_cm,
            s.median_translation_pct,
            s.p90_translation_pct,
            s.median_rotation_deg,
            s.p90_rotation_deg,
            s.ambiguity_wrong_rate * 100.0
        )
    };
    for src in [Source::Detected, Source::NoisyCorners] {
        for (label, max_d, max_a) in [("0.3-3 m, <= 60 deg", 3.0, 60.0), ("all", 99.0, 90.0)] {
            let sel = |v: &Vec<TrialOutcome>| {
                hopdrone::experiment::pose::summarize(
                    v.iter().filter(|o| o.distance_m <= max_d && o.angle_deg <= max_a),
                    src,
                )
            };
            line("hopdrone", src, &sel(&ours), label);
            line("apriltag3", src, &sel(&theirs), label);
        }
    }
}

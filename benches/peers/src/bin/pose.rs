//! AprilTag 3's `estimate_tag_pose` against hopdrone's `detect::pose` on the same rendered Tello
//! frames and the same corners as `hopdrone experiment pose`.
//!
//! hopdrone's markers are not an AprilTag family, so AprilTag never detects them: its pose
//! function is fed the corners instead (`apriltag_detection_info_t` takes any detection, and the
//! crate exposes `estimate_tag_pose` through `apriltag-sys`). Both estimators get the same four
//! corners per trial, from two sources:
//! - **detected**: hopdrone's detector on the rendered frame (sub-pixel refined);
//! - **noisy corners**: the exact corners plus Gaussian noise (`corner_noise_px`, 0.2 px), which
//!   does not depend on any detector.
//!
//! AprilTag has no lens model, so its corners are undistorted through the known camera first;
//! hopdrone's pose undistorts them itself. The comparison is of the pose algorithms alone.
//!
//! A third source compares whole pipelines, each with its own detector: the same scenes with a
//! tag36h11 tag (a 6×6 hopdrone marker holding a tag36h11 code) instead of the 10×10 marker;
//! hopdrone's detector and pose against AprilTag 3's detector (its defaults: decimate 2, refined
//! edges, one thread) and `estimate_tag_pose`.
//!
//! The ambiguity is judged alike for both: wrong when the chosen solution is the farther from
//! the truth of two solutions that differ by more than `AMBIGUITY_MARGIN_DEG` (hopdrone's
//! alternative, AprilTag's second local minimum from `estimate_tag_pose_orthogonal_iteration`,
//! which is what `estimate_tag_pose` chooses between). "Rotation > 4°" counts gross errors
//! whatever their cause.
//!
//! `cargo run --release --bin pose -- [--frames N] [--seed S] [--csv PATH]` (defaults 12, 1):
//! runs the frames with sensor noise σ = 0 and σ = 2 (luma), prints a markdown summary and
//! writes one CSV row per (noise, distance, angle, source, estimator).

use std::fmt::Write as _;

use glam::Vec2;
use glam::{DMat3, DVec2, DVec3};
use hopdrone::detect::homography::Homography;
use hopdrone::detect::lsq::rotation_angle_deg;
use hopdrone::detect::{pose as hpose, Detection, Detector, DetectorConfig};
use hopdrone::experiment::pose::{
    matching_detection, noisy_corners, pose_error, summarize, PoseConfig, PoseError, Source,
    TrialOutcome, AMBIGUITY_MARGIN_DEG,
};
use hopdrone::{BitGrid, GridSize};
use hopdrone_peers::{tag36h11_by_id, Args};
use rayon::prelude::*;

/// Marker → camera rotation and the marker's centre in the camera frame.
type Pose = (DMat3, DVec3);

/// A rotation error beyond this is a gross error (degrees).
const GROSS_DEG: f64 = 4.0;

/// Copies a 3×3 or 3×1 `matd_t` (row-major) and frees it.
unsafe fn take_matd(m: *mut apriltag_sys::matd_t) -> Vec<f64> {
    let n = ((*m).nrows * (*m).ncols) as usize;
    let v = (*m).data.as_slice(n).to_vec();
    apriltag_sys::matd_destroy(m);
    v
}

fn to_pose(r: &[f64], t: &[f64]) -> Option<Pose> {
    let r = DMat3::from_cols(
        DVec3::new(r[0], r[3], r[6]),
        DVec3::new(r[1], r[4], r[7]),
        DVec3::new(r[2], r[5], r[8]),
    );
    let t = DVec3::new(t[0], t[1], t[2]);
    (r.is_finite() && t.is_finite()).then_some((r, t))
}

/// AprilTag 3's pose from four ideal-pixel corners given printed top-left first, clockwise:
/// `estimate_tag_pose`'s answer and the other local minimum of the orthogonal iteration
/// (`None` when AprilTag finds none).
fn apriltag_pose(ideal: &[DVec2; 4], cfg: &PoseConfig) -> Option<(Pose, Option<Pose>)> {
    use apriltag_sys as sys;
    // AprilTag's frame is ours (x right, y down, z into the tag). Its detection corners wrap
    // counter-clockwise in the image from the printed bottom-left, p[i] = H(tcx, tcy) with
    // (tcx, tcy) = (−1, 1), (1, 1), (1, −1), (−1, −1) (apriltag.c), and its pose takes p[i] to
    // the tag points (tcx, tcy, 0) · tagsize/2 (apriltag_pose.c).
    let p = [ideal[3], ideal[2], ideal[1], ideal[0]];
    let tag = [
        DVec2::new(-1.0, 1.0),
        DVec2::new(1.0, 1.0),
        DVec2::new(1.0, -1.0),
        DVec2::new(-1.0, -1.0),
    ];
    let hom = Homography::from_points(tag, p)?;
    let h = hom.matrix();
    let cam = &cfg.camera;
    // SAFETY: every matd_t is created here or by AprilTag, read within its size and destroyed
    // once; the detection and info structs outlive the calls that borrow them.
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
        for (i, q) in p.iter().enumerate() {
            det.p[i] = [q.x, q.y];
        }
        let centre = hom.project(DVec2::ZERO);
        det.c = [centre.x, centre.y];
        let mut info = sys::apriltag_detection_info_t {
            det: &mut det,
            tagsize: cfg.marker_size_m,
            fx: cam.fx,
            fy: cam.fy,
            cx: cam.cx,
            cy: cam.cy,
        };
        let mut chosen: sys::apriltag_pose_t = std::mem::zeroed();
        sys::estimate_tag_pose(&mut info, &mut chosen);
        let (mut e1, mut e2) = (0.0, 0.0);
        let mut p1: sys::apriltag_pose_t = std::mem::zeroed();
        let mut p2: sys::apriltag_pose_t = std::mem::zeroed();
        sys::estimate_tag_pose_orthogonal_iteration(
            &mut info, &mut e1, &mut p1, &mut e2, &mut p2, 50,
        );
        sys::matd_destroy(hm);
        if chosen.R.is_null() || chosen.t.is_null() || p1.R.is_null() {
            return None;
        }
        let best = to_pose(&take_matd(chosen.R), &take_matd(chosen.t))?;
        let first = to_pose(&take_matd(p1.R), &take_matd(p1.t));
        let second = if p2.R.is_null() {
            None
        } else {
            to_pose(&take_matd(p2.R), &take_matd(p2.t))
        };
        // The alternative is whichever of the two minima estimate_tag_pose did not return.
        let alt = [first, second]
            .into_iter()
            .flatten()
            .max_by(|a, b| {
                rotation_angle_deg(&a.0, &best.0).total_cmp(&rotation_angle_deg(&b.0, &best.0))
            })
            .filter(|a| rotation_angle_deg(&a.0, &best.0) > 1e-6);
        Some((best, alt))
    }
}

/// The error of AprilTag's answer, judged like hopdrone's (`pose_error`).
fn apriltag_error((best, alt): (Pose, Option<Pose>), truth: &Pose) -> PoseError {
    let rot = rotation_angle_deg(&best.0, &truth.0);
    let ambiguity_wrong = alt.is_some_and(|a| {
        rotation_angle_deg(&best.0, &a.0) > AMBIGUITY_MARGIN_DEG
            && rotation_angle_deg(&a.0, &truth.0) < rot
    });
    PoseError {
        translation_m: best.1.distance(truth.1),
        rotation_deg: rot,
        ambiguity_wrong,
        reproj_px: f64::NAN,
        ambiguity: f64::NAN,
    }
}

/// One trial's outcomes: (estimator, source) → error.
#[derive(Clone, Copy)]
struct Trial {
    distance_m: f64,
    angle_deg: f64,
    visible: bool,
    /// [hopdrone, apriltag3] × [detected, noisy corners, own detector on a tag36h11 render]
    err: [[Option<PoseError>; 3]; 2],
    /// Largest error of either estimator on the exact corners (a convention check).
    exact_rot_deg: f64,
    exact_trans_m: f64,
}

impl Trial {
    fn empty(trial: &hopdrone::experiment::pose::Trial, visible: bool) -> Trial {
        Trial {
            distance_m: trial.distance_m,
            angle_deg: trial.angle_deg,
            visible,
            err: [[None; 3]; 2],
            exact_rot_deg: 0.0,
            exact_trans_m: 0.0,
        }
    }
}

const ESTIMATORS: [&str; 2] = ["hopdrone", "apriltag3"];
/// Corner sources: the experiment's two, and each estimator's own detector on tag36h11 renders.
const SOURCES: [&str; 3] = ["detected", "noisy corners", "own detector"];
const OWN: usize = 2;

/// Every (point, frame) of the experiment, for one parallel pass.
fn jobs(cfg: &PoseConfig) -> Vec<(usize, usize)> {
    (0..cfg.points().len())
        .flat_map(|p| (0..cfg.frames).map(move |f| (p, f)))
        .collect()
}

fn run(cfg: &PoseConfig) -> Vec<Trial> {
    let jobs = jobs(cfg);
    let size = cfg.size();
    jobs.par_iter()
        .map_init(
            || Detector::new(DetectorConfig::default()),
            |det, &(p, f)| {
                let trial = cfg.trial(p, f);
                let rendered = trial.scene.render();
                let truth = &rendered.markers[0];
                let mut out = Trial::empty(&trial, truth.visible);
                if !truth.visible {
                    return out;
                }
                let both = |c: &[DVec2; 4]| {
                    let ours = hpose::estimate_f64(c, size, &cfg.camera)
                        .ok()
                        .map(|p| pose_error(&p, &trial.truth));
                    let ideal = c.map(|q| cfg.camera.undistort(q));
                    let theirs =
                        apriltag_pose(&ideal, cfg).map(|p| apriltag_error(p, &trial.truth));
                    [ours, theirs]
                };
                if let Some((c, _)) = matching_detection(truth, &det.detect(&rendered.image)) {
                    let [o, a] = both(&c);
                    out.err[0][0] = o;
                    out.err[1][0] = a;
                }
                let noisy = noisy_corners(truth, cfg.corner_noise_px, trial.noise_seed);
                let [o, a] = both(&noisy);
                out.err[0][1] = o;
                out.err[1][1] = a;
                for e in both(&truth.corners.map(|c| c.as_dvec2()))
                    .into_iter()
                    .flatten()
                {
                    out.exact_rot_deg = out.exact_rot_deg.max(e.rotation_deg);
                    out.exact_trans_m = out.exact_trans_m.max(e.translation_m);
                }
                out
            },
        )
        .collect()
}

/// The same scenes with a tag36h11 tag, each estimator on its own detector's corners.
fn run_tags(cfg: &PoseConfig, codes: &[String]) -> Vec<Trial> {
    let jobs = jobs(cfg);
    let size = cfg.size();
    jobs.par_iter()
        .map_init(
            || {
                let mut at = apriltag::Detector::builder()
                    .add_family_bits(apriltag::Family::tag_36h11(), 2)
                    .build()
                    .expect("AprilTag detector");
                at.set_thread_number(1);
                (Detector::new(DetectorConfig::for_grid(cfg.grid)), at)
            },
            |(det, at), &(p, f)| {
                let trial = cfg.trial(p, f);
                let mut scene = trial.scene.clone();
                let code = &codes[(p * cfg.frames + f) * 37 % codes.len()];
                scene.markers[0].grid = BitGrid::parse(cfg.grid, code).expect("a 6x6 code");
                let rendered = scene.render();
                let truth = &rendered.markers[0];
                let mut out = Trial::empty(&trial, truth.visible);
                if !truth.visible {
                    return out;
                }
                if let Some((c, _)) = matching_detection(truth, &det.detect(&rendered.image)) {
                    out.err[0][OWN] = hpose::estimate_f64(&c, size, &cfg.camera)
                        .ok()
                        .map(|p| pose_error(&p, &trial.truth));
                }
                let img = &rendered.image;
                let (w, h) = (img.width() as usize, img.height() as usize);
                let mut im =
                    apriltag::Image::zeros_with_alignment(w, h, 96).expect("AprilTag image");
                let stride = im.stride();
                let dst = im.as_slice_mut();
                for (y, row) in img.as_raw().chunks_exact(w).enumerate() {
                    dst[y * stride..y * stride + w].copy_from_slice(row);
                }
                // AprilTag's corners wrap counter-clockwise; as hopdrone detections (clockwise)
                // the matching against the truth finds their printed order the same way.
                let theirs: Vec<Detection> = at
                    .detect(&im)
                    .iter()
                    .map(|d| {
                        let p = d.corners();
                        let cw =
                            [p[3], p[2], p[1], p[0]].map(|q| Vec2::new(q[0] as f32, q[1] as f32));
                        Detection::new(cw, BitGrid::filled(cfg.grid, false), 1.0, 1.0)
                    })
                    .collect();
                if let Some((c, _)) = matching_detection(truth, &theirs) {
                    let ideal = c.map(|q| cfg.camera.undistort(q));
                    out.err[1][OWN] =
                        apriltag_pose(&ideal, cfg).map(|p| apriltag_error(p, &trial.truth));
                }
                out
            },
        )
        .collect()
}

/// Summary columns for one (estimator, source) over a selection of trials.
struct Row {
    visible: usize,
    posed: usize,
    cm: f64,
    pct: f64,
    p90_pct: f64,
    rot: f64,
    p90_rot: f64,
    wrong: f64,
    gross: f64,
}

fn row<'a>(trials: impl Iterator<Item = &'a Trial> + Clone, est: usize, src: usize) -> Row {
    // Reuse the experiment's summary: put this estimator's error in the `detected` slot.
    let as_outcomes: Vec<TrialOutcome> = trials
        .map(|t| TrialOutcome {
            distance_m: t.distance_m,
            angle_deg: t.angle_deg,
            visible: t.visible,
            detected: t.err[est][src],
            noisy: None,
            corner_error_px: None,
        })
        .collect();
    let s = summarize(&as_outcomes, Source::Detected);
    let gross = as_outcomes
        .iter()
        .filter(|o| o.visible)
        .filter_map(|o| o.detected)
        .filter(|e| e.rotation_deg > GROSS_DEG)
        .count();
    Row {
        visible: s.visible,
        posed: s.posed,
        cm: s.median_translation_cm,
        pct: s.median_translation_pct,
        p90_pct: s.p90_translation_pct,
        rot: s.median_rotation_deg,
        p90_rot: s.p90_rotation_deg,
        wrong: s.ambiguity_wrong_rate,
        gross: if s.posed == 0 {
            f64::NAN
        } else {
            gross as f64 / s.posed as f64
        },
    }
}

fn main() {
    let mut frames = 12;
    let mut seed = 1;
    let mut csv_path: Option<String> = None;
    let mut args = Args::new("pose", "[--frames N] [--seed S] [--csv PATH]");
    while let Some(a) = args.next() {
        match a.as_str() {
            "--frames" => frames = args.parsed("--frames"),
            "--seed" => seed = args.parsed("--seed"),
            "--csv" => csv_path = Some(args.value("--csv")),
            other => args.unknown(other),
        }
    }
    let mut csv = String::from(
        "noise,distance_m,angle_deg,source,estimator,visible,posed,median_translation_cm,\
         median_translation_pct,p90_translation_pct,median_rotation_deg,p90_rotation_deg,\
         ambiguity_wrong_rate,rotation_over_4deg_rate\n",
    );
    let f = |v: f64| {
        if v.is_finite() {
            format!("{v:.4}")
        } else {
            String::new()
        }
    };
    let mut md = String::new();
    let _ = writeln!(
        md,
        "| frame noise σ | corners | range | estimator | posed/visible | translation median cm | median % of distance (p90) | rotation median ° (p90) | ambiguity wrong | rotation > 4° |\n|---|---|---|---|---|---|---|---|---|---|"
    );
    let mut exact = (0.0f64, 0.0f64);
    let codes = tag36h11_by_id();
    for noise in [0.0f32, 2.0] {
        let cfg = PoseConfig {
            frames,
            seed,
            noise,
            ..PoseConfig::default()
        };
        let trials = run(&cfg);
        let tags = run_tags(
            &PoseConfig {
                grid: GridSize::new(6, 6).expect("6x6"),
                ..cfg.clone()
            },
            &codes,
        );
        let of = |si: usize| if si == OWN { &tags } else { &trials };
        for t in &trials {
            exact = (exact.0.max(t.exact_rot_deg), exact.1.max(t.exact_trans_m));
        }
        for (d, a) in cfg.points() {
            for (si, src) in SOURCES.iter().enumerate() {
                let at = of(si)
                    .iter()
                    .filter(move |t| t.distance_m == d && t.angle_deg == a);
                for (ei, est) in ESTIMATORS.iter().enumerate() {
                    let r = row(at.clone(), ei, si);
                    let _ = writeln!(
                        csv,
                        "{noise},{d:.2},{a:.0},{src},{est},{},{},{},{},{},{},{},{},{}",
                        r.visible,
                        r.posed,
                        f(r.cm),
                        f(r.pct),
                        f(r.p90_pct),
                        f(r.rot),
                        f(r.p90_rot),
                        f(r.wrong),
                        f(r.gross)
                    );
                }
            }
        }
        for si in 0..SOURCES.len() {
            // Noisy corners do not depend on the frame's noise: report them once.
            if si == 1 && noise != 0.0 {
                continue;
            }
            let noise_label = if si == 1 {
                "–".to_string()
            } else {
                format!("{noise}")
            };
            let corners = match si {
                0 => "detected (hopdrone)".to_string(),
                1 => format!("exact + {} px noise", cfg.corner_noise_px),
                _ => "own detector, tag36h11 renders".to_string(),
            };
            for (label, max_d, max_a) in [
                ("0.3–3 m, ≤ 60°", 3.0, 60.0),
                ("0.3–5 m, 0–70°", 99.0, 90.0),
            ] {
                for (ei, est) in ESTIMATORS.iter().enumerate() {
                    let sel = of(si)
                        .iter()
                        .filter(move |t| t.distance_m <= max_d && t.angle_deg <= max_a);
                    let r = row(sel, ei, si);
                    let _ = writeln!(
                        md,
                        "| {noise_label} | {corners} | {label} | {est} | {}/{} | {:.2} | {:.3} ({:.3}) | {:.3} ({:.3}) | {:.2} % | {:.2} % |",
                        r.posed,
                        r.visible,
                        r.cm,
                        r.pct,
                        r.p90_pct,
                        r.rot,
                        r.p90_rot,
                        r.wrong * 100.0,
                        r.gross * 100.0
                    );
                }
            }
        }
    }
    print!("{md}");
    println!(
        "\nExact corners (a check of the conventions): worst rotation error {:.2e}°, worst translation error {:.2e} m over both estimators.",
        exact.0, exact.1
    );
    if let Some(p) = csv_path {
        std::fs::write(&p, csv).unwrap_or_else(|e| panic!("cannot write {p}: {e}"));
        eprintln!("wrote {p}");
    } else {
        print!("\n{csv}");
    }
}

//! Pose accuracy on rendered Tello frames: translation and rotation error, and how often the
//! planar ambiguity is resolved wrong, against distance and viewing angle.
//!
//! Every trial renders one frame through the camera (by default the Tello's published lens,
//! distortion included) with one random 10×10 marker at a given distance and viewing angle (the
//! angle between the marker's normal and the line of sight, about a random axis, with a random
//! roll and image position), runs the detector, and estimates the pose from
//! - **detected**: the detector's corners (sub-pixel refined, on a frame with sensor noise);
//! - **noisy corners**: the exact corners plus Gaussian noise of `corner_noise_px` per
//!   coordinate, the "realistic noise" curve that does not depend on this detector.
//!
//! Errors are against the render's exact pose ([`crate::render::MarkerTruth::marker_pose`]).
//! The ambiguity is *resolved wrong* when the chosen solution is the farther from the truth of
//! the two and the two differ by more than [`AMBIGUITY_MARGIN_DEG`] (closer than that, near
//! head-on, both are the same pose for any use). Trials are seeded from `(seed, point, frame)`,
//! so runs are reproducible and parallel.

use std::fmt::Write as _;

use glam::{DMat3, DVec2, DVec3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use rayon::prelude::*;

use crate::camera::Camera;
use crate::detect::lsq::rotation_angle_deg;
use crate::detect::pose::{self, MarkerPose, MarkerSize};
use crate::detect::{reorder_corners, Detection, Detector, DetectorConfig};
use crate::grid::{BitGrid, GridSize};
use crate::render::{Background, MarkerPlacement, MarkerTruth, Scene};

/// Solutions closer than this to each other count as one pose (degrees).
pub const AMBIGUITY_MARGIN_DEG: f64 = 2.0;

/// Where the corners given to the pose estimate come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Source {
    /// The detector's corners on the rendered frame.
    Detected,
    /// The exact corners with Gaussian noise: the estimate's accuracy apart from the detector's.
    NoisyCorners,
}

impl Source {
    /// The name in CSV and charts.
    pub fn name(&self) -> &'static str {
        match self {
            Source::Detected => "detected",
            Source::NoisyCorners => "noisy corners",
        }
    }
}

/// All parameters of a run, with the defaults the documented results used.
#[derive(Debug, Clone)]
pub struct PoseConfig {
    /// The camera that renders the frames and that the estimate assumes.
    pub camera: Camera,
    /// Outer edge of the black border, metres.
    pub marker_size_m: f64,
    /// Data cells of the marker.
    pub grid: GridSize,
    /// Distances swept, metres.
    pub distances_m: Vec<f64>,
    /// Viewing angles (between the marker's normal and the line of sight), degrees.
    pub angles_deg: Vec<f64>,
    /// Frames per (distance, angle).
    pub frames: usize,
    /// Sensor noise σ of the rendered frames, luma.
    pub noise: f32,
    /// Blur σ drawn uniformly from `0..=max_blur`, pixels.
    pub max_blur: f32,
    /// σ of the Gaussian noise on each coordinate of the exact corners, pixels.
    pub corner_noise_px: f64,
    /// What is behind the marker.
    pub background: Background,
    /// Seed of every draw, so a run repeats.
    pub seed: u64,
}

impl Default for PoseConfig {
    fn default() -> Self {
        PoseConfig {
            camera: Camera::tello_calibrated(),
            marker_size_m: 0.2,
            grid: GridSize::DEFAULT,
            distances_m: vec![0.3, 0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0],
            angles_deg: vec![0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0],
            frames: 12,
            noise: 2.0,
            max_blur: 0.6,
            corner_noise_px: 0.2,
            background: Background::clutter(),
            seed: 1,
        }
    }
}

/// One rendered trial: the scene and the exact pose.
#[derive(Debug, Clone)]
pub struct Trial {
    /// Camera-to-marker distance, metres.
    pub distance_m: f64,
    /// Viewing angle, degrees.
    pub angle_deg: f64,
    /// The scene rendered.
    pub scene: Scene,
    /// Marker → camera rotation and centre.
    pub truth: (DMat3, DVec3),
    /// Seed for the corner noise of this trial.
    pub noise_seed: u64,
}

/// The estimate from one set of corners against the truth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseError {
    /// Distance between estimated and true centre, metres.
    pub translation_m: f64,
    /// Angle of the rotation between estimate and truth, degrees.
    pub rotation_deg: f64,
    /// The chosen solution is the wrong one of two distinct solutions.
    pub ambiguity_wrong: bool,
    /// Reprojection error of the chosen solution, pixels.
    pub reproj_px: f64,
    /// The estimate's ambiguity ratio ([`crate::detect::pose::MarkerPose::ambiguity`]).
    pub ambiguity: f64,
}

/// Compares a pose with the truth.
pub fn pose_error(p: &MarkerPose, truth: &(DMat3, DVec3)) -> PoseError {
    let (r, t) = truth;
    let rot = rotation_angle_deg(&p.best.rotation, r);
    let ambiguity_wrong = match &p.alternative {
        Some(alt) => {
            let apart = rotation_angle_deg(&p.best.rotation, &alt.rotation);
            apart > AMBIGUITY_MARGIN_DEG && rotation_angle_deg(&alt.rotation, r) < rot
        }
        None => false,
    };
    PoseError {
        translation_m: p.best.translation.distance(*t),
        rotation_deg: rot,
        ambiguity_wrong,
        reproj_px: p.best.reproj_px,
        ambiguity: p.ambiguity,
    }
}

/// What one trial gave, per source (`None`: no pose, e.g. the marker was not detected).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrialOutcome {
    /// Camera-to-marker distance, metres.
    pub distance_m: f64,
    /// Viewing angle, degrees.
    pub angle_deg: f64,
    /// The marker lies entirely in the frame, facing the camera.
    pub visible: bool,
    /// The error with the detector's corners.
    pub detected: Option<PoseError>,
    /// The error with noisy exact corners.
    pub noisy: Option<PoseError>,
    /// Mean distance of the detected corners from the true ones, pixels.
    pub corner_error_px: Option<f64>,
}

/// The rotation taking the optical axis to `dir` (unit), the smallest one.
fn align_z(dir: DVec3) -> DMat3 {
    let axis = DVec3::Z.cross(dir);
    let s = axis.length();
    if s < 1e-12 {
        return DMat3::IDENTITY;
    }
    DMat3::from_axis_angle(axis / s, s.atan2(DVec3::Z.dot(dir)))
}

impl PoseConfig {
    /// Every (distance, angle) point.
    pub fn points(&self) -> Vec<(f64, f64)> {
        self.distances_m
            .iter()
            .flat_map(|&d| self.angles_deg.iter().map(move |&a| (d, a)))
            .collect()
    }

    /// The trial `frame` of point `index` (deterministic).
    pub fn trial(&self, index: usize, frame: usize) -> Trial {
        let (distance, angle) = self.points()[index];
        let mut rng = ChaCha8Rng::seed_from_u64(
            self.seed
                .wrapping_mul(0x9e37_79b9_7f4a_7c15)
                .wrapping_add(((index as u64) << 20) | frame as u64),
        );
        let bits = (0..self.grid.cells())
            .map(|_| rng.random_bool(0.5))
            .collect();
        let grid = BitGrid::new(self.grid, bits).expect("cells() bits");
        let cam = &self.camera;
        // A random image position that keeps the marker (and its quiet zone) in the frame
        // when it fits.
        let cells = self.grid.cols as f64 + 2.0;
        let extent = cam.fx * self.marker_size_m / distance * (cells + 4.0) / cells * 0.75;
        let room = DVec2::new(
            (cam.width as f64 / 2.0 - extent).max(0.0) * 0.85,
            (cam.height as f64 / 2.0 - extent).max(0.0) * 0.85,
        );
        let pick = |rng: &mut ChaCha8Rng, r: f64| {
            if r > 0.0 {
                rng.random_range(-r..=r)
            } else {
                0.0
            }
        };
        let pixel = DVec2::new(
            cam.cx + pick(&mut rng, room.x),
            cam.cy + pick(&mut rng, room.y),
        );
        let ray = cam.ray(pixel);
        let sight = DVec3::new(ray.x, ray.y, 1.0).normalize();
        let centre = sight * distance;
        // Viewing angle about a random axis in the marker plane, a random roll.
        let phi: f64 = rng.random_range(0.0..std::f64::consts::TAU);
        let roll: f64 = rng.random_range(0.0..std::f64::consts::TAU);
        let tilt =
            DMat3::from_axis_angle(DVec3::new(phi.cos(), phi.sin(), 0.0), angle.to_radians());
        let rotation = align_z(sight) * tilt * DMat3::from_rotation_z(roll);
        let marker = MarkerPlacement::with_pose(grid, self.marker_size_m, rotation, centre);
        let blur = rng.random_range(0.0..=self.max_blur.max(0.0));
        let scene = Scene::new()
            .camera(*cam)
            .marker(marker)
            .background(self.background.clone())
            .noise(self.noise)
            .blur(blur)
            .seed(rng.random());
        let truth = scene.truths()[0]
            .marker_pose
            .expect("a camera placement has a pose");
        Trial {
            distance_m: distance,
            angle_deg: angle,
            scene,
            truth,
            noise_seed: rng.random(),
        }
    }

    /// The marker's size for pose.
    pub fn size(&self) -> MarkerSize {
        MarkerSize::for_grid(
            self.marker_size_m,
            self.grid,
            self.grid.rows,
            self.grid.cols,
        )
    }
}

/// The detection matching the truth, turned to the printed orientation (corner 0 at the printed
/// top-left), with its mean corner error; `None` when nothing matches within half a cell.
pub fn matching_detection(truth: &MarkerTruth, found: &[Detection]) -> Option<([DVec2; 4], f64)> {
    let tol = (0.5 * truth.px_per_cell).max(2.0);
    found
        .iter()
        .flat_map(|d| (0..4u8).map(move |k| (d, k)))
        .map(|(d, k)| {
            let c = reorder_corners(d.corners, k);
            let worst = (0..4)
                .map(|i| c[i].distance(truth.corners[i]))
                .fold(0.0f32, f32::max);
            let mean = (0..4).map(|i| c[i].distance(truth.corners[i])).sum::<f32>() / 4.0;
            (c, worst, mean)
        })
        .filter(|(_, worst, _)| *worst <= tol)
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(c, _, mean)| (c.map(|p| p.as_dvec2()), mean as f64))
}

/// The exact corners of a trial plus Gaussian noise.
pub fn noisy_corners(truth: &MarkerTruth, sigma: f64, seed: u64) -> [DVec2; 4] {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let normal =
        Normal::new(0.0, sigma.max(0.0)).unwrap_or_else(|_| Normal::new(0.0, 0.0).unwrap());
    truth.corners.map(|c| {
        let n = DVec2::new(normal.sample(&mut rng), normal.sample(&mut rng));
        c.as_dvec2() + n
    })
}

/// Runs one trial.
pub fn run_trial(cfg: &PoseConfig, det: &Detector, trial: &Trial) -> TrialOutcome {
    let rendered = trial.scene.render();
    let truth = &rendered.markers[0];
    let size = cfg.size();
    let mut out = TrialOutcome {
        distance_m: trial.distance_m,
        angle_deg: trial.angle_deg,
        visible: truth.visible,
        detected: None,
        noisy: None,
        corner_error_px: None,
    };
    if !truth.visible {
        return out;
    }
    let found = det.detect(&rendered.image);
    if let Some((corners, err)) = matching_detection(truth, &found) {
        out.corner_error_px = Some(err);
        if let Ok(p) = pose::estimate_f64(&corners, size, &cfg.camera) {
            out.detected = Some(pose_error(&p, &trial.truth));
        }
    }
    let noisy = noisy_corners(truth, cfg.corner_noise_px, trial.noise_seed);
    if let Ok(p) = pose::estimate_f64(&noisy, size, &cfg.camera) {
        out.noisy = Some(pose_error(&p, &trial.truth));
    }
    out
}

/// Runs every trial on all cores; `tick` is called once per frame.
pub fn run(
    cfg: &PoseConfig,
    detector: &DetectorConfig,
    tick: &(dyn Fn() + Sync),
) -> Vec<TrialOutcome> {
    let n = cfg.points().len();
    let trials: Vec<(usize, usize)> = (0..n)
        .flat_map(|p| (0..cfg.frames).map(move |f| (p, f)))
        .collect();
    trials
        .par_iter()
        .map_init(
            || Detector::new(detector.clone()),
            |det, &(p, f)| {
                let o = run_trial(cfg, det, &cfg.trial(p, f));
                tick();
                o
            },
        )
        .collect()
}

/// Errors over a set of trials for one source.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// Frames with the marker in view.
    pub visible: usize,
    /// Frames with a pose from this source.
    pub posed: usize,
    /// Median translation error, centimetres.
    pub median_translation_cm: f64,
    /// Median of translation error / distance, percent.
    pub median_translation_pct: f64,
    /// 90th percentile of translation error / distance, percent.
    pub p90_translation_pct: f64,
    /// Median rotation error, degrees.
    pub median_rotation_deg: f64,
    /// 90th percentile of the rotation error, degrees.
    pub p90_rotation_deg: f64,
    /// Fraction of posed frames whose ambiguity was resolved wrong.
    pub ambiguity_wrong_rate: f64,
}

fn quantile(v: &mut [f64], q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let i = ((v.len() - 1) as f64 * q).round() as usize;
    v[i]
}

/// Summarises `outcomes` for `source`.
pub fn summarize<'a>(
    outcomes: impl IntoIterator<Item = &'a TrialOutcome>,
    source: Source,
) -> Summary {
    let (mut visible, mut wrong) = (0, 0);
    let (mut cm, mut pct, mut rot) = (Vec::new(), Vec::new(), Vec::new());
    for o in outcomes {
        if !o.visible {
            continue;
        }
        visible += 1;
        let e = match source {
            Source::Detected => o.detected,
            Source::NoisyCorners => o.noisy,
        };
        if let Some(e) = e {
            cm.push(e.translation_m * 100.0);
            pct.push(e.translation_m / o.distance_m * 100.0);
            rot.push(e.rotation_deg);
            wrong += e.ambiguity_wrong as usize;
        }
    }
    let posed = cm.len();
    Summary {
        visible,
        posed,
        median_translation_cm: quantile(&mut cm, 0.5),
        median_translation_pct: quantile(&mut pct, 0.5),
        p90_translation_pct: quantile(&mut pct, 0.9),
        median_rotation_deg: quantile(&mut rot.clone(), 0.5),
        p90_rotation_deg: quantile(&mut rot, 0.9),
        ambiguity_wrong_rate: if posed == 0 {
            f64::NAN
        } else {
            wrong as f64 / posed as f64
        },
    }
}

/// CSV with one row per (distance, angle, source).
pub fn to_csv(cfg: &PoseConfig, outcomes: &[TrialOutcome]) -> String {
    let mut s = String::from(
        "distance_m,angle_deg,source,frames,visible,posed,median_translation_cm,\
         median_translation_pct,p90_translation_pct,median_rotation_deg,p90_rotation_deg,\
         ambiguity_wrong_rate\n",
    );
    let f = |v: f64| {
        if v.is_finite() {
            format!("{v:.4}")
        } else {
            String::new()
        }
    };
    for (d, a) in cfg.points() {
        let at: Vec<&TrialOutcome> = outcomes
            .iter()
            .filter(|o| o.distance_m == d && o.angle_deg == a)
            .collect();
        for src in [Source::Detected, Source::NoisyCorners] {
            let m = summarize(at.iter().copied(), src);
            let _ = writeln!(
                s,
                "{d:.2},{a:.0},{},{},{},{},{},{},{},{},{},{}",
                src.name(),
                at.len(),
                m.visible,
                m.posed,
                f(m.median_translation_cm),
                f(m.median_translation_pct),
                f(m.p90_translation_pct),
                f(m.median_rotation_deg),
                f(m.p90_rotation_deg),
                f(m.ambiguity_wrong_rate),
            );
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trials_are_deterministic_and_at_the_asked_distance_and_angle() {
        let cfg = PoseConfig::default();
        let mut checked = 0;
        for (i, &(d, a)) in cfg.points().iter().enumerate().step_by(7) {
            let t = cfg.trial(i, 3);
            assert_eq!(t.scene, cfg.trial(i, 3).scene);
            let (r, c) = t.truth;
            assert!((c.length() - d).abs() < 1e-9, "{} vs {d}", c.length());
            // Viewing angle: between the normal (out of the face) and the line to the camera.
            let view = (-r.z_axis)
                .dot(-c.normalize())
                .clamp(-1.0, 1.0)
                .acos()
                .to_degrees();
            assert!((view - a).abs() < 1e-6, "{view} vs {a}");
            checked += 1;
        }
        assert!(checked >= 12);
    }

    #[test]
    fn wrong_ambiguity_needs_two_distinct_solutions() {
        let cfg = PoseConfig::default();
        let t = cfg.trial(20, 0);
        let truth = t.scene.truths().remove(0);
        let corners = truth.corners.map(|c| c.as_dvec2());
        let p = pose::estimate_f64(&corners, cfg.size(), &cfg.camera).unwrap();
        let e = pose_error(&p, &t.truth);
        assert!(
            e.translation_m < 1e-4 && e.rotation_deg < 0.01 && !e.ambiguity_wrong,
            "{e:?}"
        );
        // Swap the solutions: now the chosen one is wrong.
        let mut swapped = p;
        swapped.best = p.alternative.unwrap();
        swapped.alternative = Some(p.best);
        assert!(pose_error(&swapped, &t.truth).ambiguity_wrong);
    }
}

//! Detection against distance, light and angle on rendered scenes (the paper's Fig. 9 and 10, redone).
//!
//! Every trial renders one Tello frame with one random marker under random pose jitter, lighting,
//! noise and blur, runs the detector, and compares with the exact ground truth. Trials are seeded
//! from `(seed, sweep point, background, frame)`, so a run is reproducible and parallel
//! (rayon) without changing its numbers.
//!
//! A detection *matches* the marker when its four corners are within half a cell (at least 2 px)
//! of the true outer corners in some cyclic order `k`; it is *exact* when it also reads
//! `pattern.rotated(k)`, the pattern as seen from that corner. Detections that match nothing are
//! false detections. Rates are over frames where the marker is entirely in the image (at short
//! range a turned marker overflows the frame; those frames count only for false detections).

use std::fmt::Write as _;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use crate::detect::{Detection, Detector, DetectorConfig};
use crate::experiment::plot::Series;
use crate::grid::{BitGrid, GridSize};
use crate::render::{Background, Lighting, MarkerPlacement, MarkerTruth, Realism, Scene};

/// What the experiment varies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sweep {
    /// Camera-to-marker distance, metres.
    Distance,
    /// Exposure from very dark to washed out (see [`exposure_levels`]).
    Light,
    /// In-plane rotation (0–345°) and out-of-plane tilt (0–75°).
    Angle,
}

impl Sweep {
    /// The name in file names and CSV.
    pub fn name(&self) -> &'static str {
        match self {
            Sweep::Distance => "distance",
            Sweep::Light => "light",
            Sweep::Angle => "angle",
        }
    }
}

/// All parameters of a run, with the defaults the documented results used.
#[derive(Debug, Clone)]
pub struct RangeConfig {
    /// What is varied.
    pub sweep: Sweep,
    /// Printed size: outer edge of the black border, metres.
    pub marker_size_m: f64,
    /// Data cells of the marker.
    pub grid: GridSize,
    /// White quiet zone around the border, cells.
    pub quiet_cells: u32,
    /// Frames rendered per sweep point and background.
    pub frames_per_step: usize,
    /// Backgrounds, in increasing clutter.
    pub backgrounds: Vec<Background>,
    /// Distance sweep: first, last and step, metres.
    pub distance_range: (f64, f64, f64),
    /// Distance used by the light and angle sweeps, metres.
    pub fixed_distance_m: f64,
    /// Uniform jitter of yaw, pitch and roll around the nominal pose, degrees.
    pub jitter_deg: f64,
    /// Noise σ is drawn uniformly from `0..=max_noise` (luma units).
    pub max_noise: f32,
    /// Blur σ is drawn uniformly from `0..=max_blur` (pixels).
    pub max_blur: f32,
    /// The camera: `None` for the ideal pinhole with additive noise and Gaussian blur (the
    /// documented figures before the realistic camera); `Some` for the Tello's calibrated lens
    /// and this sensor and link, with the light drawn from 0.4–1 of a well-lit room and a
    /// motion streak of 0–2 px in any direction per frame (`max_noise` and `max_blur` are then
    /// unused: the sensor's noise and the defocus replace them).
    pub realism: Option<Realism>,
    /// Seed of every draw, so a run repeats.
    pub seed: u64,
}

impl Default for RangeConfig {
    fn default() -> Self {
        RangeConfig {
            sweep: Sweep::Distance,
            marker_size_m: 0.2,
            grid: GridSize::DEFAULT,
            quiet_cells: 2,
            frames_per_step: 6,
            backgrounds: vec![
                Background::Flat(150),
                Background::paper_on_table(),
                Background::clutter(),
                Background::TvDistractor,
            ],
            distance_range: (0.3, 6.0, 0.1),
            fixed_distance_m: 1.5,
            jitter_deg: 15.0,
            max_noise: 4.0,
            max_blur: 1.0,
            realism: None,
            seed: 1,
        }
    }
}

/// One point of a sweep: which parameter, its value, and the background.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    /// `distance_m`, `exposure`, `roll_deg` or `tilt_deg`.
    pub param: &'static str,
    /// The parameter's value.
    pub x: f64,
    /// Index into [`RangeConfig::backgrounds`].
    pub background: usize,
}

/// Counts for one sweep point and background.
#[derive(Debug, Clone, PartialEq)]
pub struct StepResult {
    /// Where it was measured.
    pub point: Point,
    /// The background's name.
    pub background: &'static str,
    /// Frames rendered.
    pub frames: usize,
    /// Frames with the marker entirely in the image, facing the camera.
    pub in_frame: usize,
    /// In-frame frames where a detection matched the marker.
    pub detected: usize,
    /// In-frame frames where a matching detection read every bit right.
    pub exact: usize,
    /// Detections matching nothing, over all frames.
    pub false_detections: usize,
    /// Sum over matched detections of the mean corner error, pixels.
    pub corner_error_sum: f64,
    /// Sum over in-frame frames of the marker's pixels per cell.
    pub px_per_cell_sum: f64,
}

impl StepResult {
    fn ratio(a: usize, b: usize) -> f64 {
        if b == 0 {
            f64::NAN
        } else {
            a as f64 / b as f64
        }
    }
    /// Detected / in frame (NaN when the marker never fits the frame).
    pub fn detection_rate(&self) -> f64 {
        Self::ratio(self.detected, self.in_frame)
    }
    /// Exact / in frame.
    pub fn exact_rate(&self) -> f64 {
        Self::ratio(self.exact, self.in_frame)
    }
    /// False detections per frame rendered.
    pub fn false_per_frame(&self) -> f64 {
        Self::ratio(self.false_detections, self.frames)
    }
    /// Mean corner error of the matched detections, pixels (NaN without one).
    pub fn mean_corner_error_px(&self) -> f64 {
        self.corner_error_sum / self.detected as f64
    }
    /// Mean pixels per cell of the in-frame markers (NaN without one).
    pub fn mean_px_per_cell(&self) -> f64 {
        self.px_per_cell_sum / self.in_frame as f64
    }
}

/// Black and white levels for exposure `e` in −1..=1: below 0 the white level falls (255 at 0,
/// 5 at −1: very dark); above 0 the black level rises (0 at 0, 250 at +1: washed out). The
/// black/white contrast is `255 − 250·|e|`.
pub fn exposure_levels(e: f64) -> (f32, f32) {
    let e = e.clamp(-1.0, 1.0) as f32;
    (250.0 * e.max(0.0), 255.0 - 250.0 * (-e).max(0.0))
}

fn steps(first: f64, last: f64, step: f64) -> Vec<f64> {
    if step.is_nan() || step <= 0.0 || last.is_nan() || first.is_nan() || last < first {
        return vec![first];
    }
    let n = ((last - first) / step + 1e-9).floor() as usize;
    (0..=n).map(|i| first + i as f64 * step).collect()
}

impl RangeConfig {
    /// Every sweep point, background by background.
    pub fn points(&self) -> Vec<Point> {
        let xs: Vec<(&'static str, f64)> = match self.sweep {
            Sweep::Distance => {
                let (a, b, s) = self.distance_range;
                steps(a, b, s)
                    .into_iter()
                    .map(|x| ("distance_m", x))
                    .collect()
            }
            Sweep::Light => steps(-1.0, 1.0, 0.05)
                .into_iter()
                .map(|x| ("exposure", x))
                .collect(),
            Sweep::Angle => steps(0.0, 345.0, 15.0)
                .into_iter()
                .map(|x| ("roll_deg", x))
                .chain(steps(0.0, 75.0, 5.0).into_iter().map(|x| ("tilt_deg", x)))
                .collect(),
        };
        (0..self.backgrounds.len())
            .flat_map(|b| {
                xs.iter().map(move |&(param, x)| Point {
                    param,
                    x,
                    background: b,
                })
            })
            .collect()
    }

    /// The scene of one trial (deterministic from the seed, the point index and the frame).
    pub fn scene(&self, point: &Point, point_index: usize, frame: usize) -> Scene {
        let mut rng = ChaCha8Rng::seed_from_u64(
            self.seed
                .wrapping_mul(0x9e37_79b9_7f4a_7c15)
                .wrapping_add((point_index as u64) << 20 | frame as u64),
        );
        let bits = (0..self.grid.cells())
            .map(|_| rng.random_bool(0.5))
            .collect();
        let grid = BitGrid::new(self.grid, bits).expect("cells() bits");
        let j = self.jitter_deg;
        let jit = |rng: &mut ChaCha8Rng| {
            if j > 0.0 {
                rng.random_range(-j..=j)
            } else {
                0.0
            }
        };
        let (mut yaw, mut pitch, mut roll) = (jit(&mut rng), jit(&mut rng), jit(&mut rng));
        let mut distance = self.fixed_distance_m;
        let mut lighting =
            Lighting::levels(rng.random_range(5.0..40.0), rng.random_range(170.0..250.0));
        match point.param {
            "distance_m" => distance = point.x,
            "exposure" => {
                let (b, w) = exposure_levels(point.x);
                lighting = Lighting::levels(b, w);
            }
            "roll_deg" => roll = point.x + roll / 3.0,
            _ => {
                // Tilt about a random axis direction (yaw or pitch, either sign).
                let sign = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
                if rng.random_bool(0.5) {
                    yaw = sign * point.x + yaw / 5.0;
                    pitch /= 5.0;
                } else {
                    pitch = sign * point.x + pitch / 5.0;
                    yaw /= 5.0;
                }
            }
        }
        let camera = match self.realism {
            None => crate::render::Camera::tello(),
            Some(_) => crate::camera::Camera::tello_calibrated(),
        };
        // Keep the marker (with its quiet zone) inside the frame when it fits: random image
        // position within the room left over.
        let cells = self.grid.cols as f64 + 2.0;
        let extent = camera.fx * self.marker_size_m / distance
            * (cells + 2.0 * self.quiet_cells as f64)
            / cells
            * 0.75;
        let room_x = (camera.width as f64 / 2.0 - extent).max(0.0) * 0.9;
        let room_y = (camera.height as f64 / 2.0 - extent).max(0.0) * 0.9;
        let px = if room_x > 0.0 {
            rng.random_range(-room_x..=room_x)
        } else {
            0.0
        };
        let py = if room_y > 0.0 {
            rng.random_range(-room_y..=room_y)
        } else {
            0.0
        };
        let marker = MarkerPlacement::at_distance(grid, self.marker_size_m, distance)
            .angles(yaw, pitch, roll)
            .offset(px / camera.fx * distance, py / camera.fy * distance)
            .quiet(self.quiet_cells);
        let noise = rng.random_range(0.0..=self.max_noise.max(0.0));
        let blur = rng.random_range(0.0..=self.max_blur.max(0.0));
        let scene = Scene::new()
            .camera(camera)
            .marker(marker)
            .background(self.backgrounds[point.background].clone())
            .lighting(lighting);
        match self.realism {
            None => scene.noise(noise).blur(blur),
            Some(r) => scene.realism(
                r.with_light(rng.random_range(0.4..=1.0))
                    .with_motion(rng.random_range(0.0..=2.0), rng.random_range(0.0..180.0)),
            ),
        }
        .seed(rng.random())
    }
}

/// What one frame gave.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TrialOutcome {
    /// The marker lies entirely in the image, facing the camera.
    pub in_frame: bool,
    /// A detection matched the marker.
    pub detected: bool,
    /// That detection read every bit right.
    pub exact: bool,
    /// Detections matching nothing.
    pub false_detections: usize,
    /// Mean corner error of the match, pixels.
    pub corner_error_px: f64,
    /// The marker's pixels per cell.
    pub px_per_cell: f64,
}

/// Compares detections with the truth of a one-marker frame.
pub fn score(truth: &MarkerTruth, detections: &[Detection]) -> TrialOutcome {
    let mut out = TrialOutcome {
        in_frame: truth.visible,
        px_per_cell: truth.px_per_cell as f64,
        ..Default::default()
    };
    let tol = (0.5 * truth.px_per_cell).max(2.0);
    for d in detections {
        let best = (0..4)
            .map(|k| {
                let err = (0..4)
                    .map(|i| d.corners[(i + k) % 4].distance(truth.corners[i]))
                    .fold(0.0f32, f32::max);
                let mean = (0..4)
                    .map(|i| d.corners[(i + k) % 4].distance(truth.corners[i]))
                    .sum::<f32>()
                    / 4.0;
                (k, err, mean)
            })
            .min_by(|a, b| a.1.total_cmp(&b.1));
        match best {
            Some((k, worst, mean)) if truth.in_front && worst <= tol => {
                if !out.detected {
                    out.detected = true;
                    out.corner_error_px = mean as f64;
                }
                if d.bits == truth.grid.rotated(k as i32) {
                    out.exact = true;
                }
            }
            _ => out.false_detections += 1,
        }
    }
    if !out.in_frame {
        out.detected = false;
        out.exact = false;
    }
    out
}

/// Runs the experiment on all cores; `tick` is called once per frame (for a progress bar).
pub fn run(
    cfg: &RangeConfig,
    detector: &DetectorConfig,
    tick: &(dyn Fn() + Sync),
) -> Vec<StepResult> {
    let points = cfg.points();
    let trials: Vec<(usize, usize)> = (0..points.len())
        .flat_map(|p| (0..cfg.frames_per_step).map(move |f| (p, f)))
        .collect();
    let outcomes: Vec<(usize, TrialOutcome)> = trials
        .par_iter()
        .map_init(
            || Detector::new(detector.clone()),
            |det, &(p, f)| {
                let rendered = cfg.scene(&points[p], p, f).render();
                let found = det.detect(&rendered.image);
                tick();
                (p, score(&rendered.markers[0], &found))
            },
        )
        .collect();
    let mut results: Vec<StepResult> = points
        .iter()
        .map(|&point| StepResult {
            point,
            background: cfg.backgrounds[point.background].name(),
            frames: 0,
            in_frame: 0,
            detected: 0,
            exact: 0,
            false_detections: 0,
            corner_error_sum: 0.0,
            px_per_cell_sum: 0.0,
        })
        .collect();
    for (p, o) in outcomes {
        let r = &mut results[p];
        r.frames += 1;
        r.false_detections += o.false_detections;
        if o.in_frame {
            r.in_frame += 1;
            r.px_per_cell_sum += o.px_per_cell;
            if o.detected {
                r.detected += 1;
                r.corner_error_sum += o.corner_error_px;
            }
            if o.exact {
                r.exact += 1;
            }
        }
    }
    results
}

/// CSV with one row per sweep point and background.
pub fn to_csv(sweep: Sweep, results: &[StepResult]) -> String {
    let mut s = String::from(
        "sweep,param,x,background,frames,in_frame,detected,exact,false_detections,\
         detection_rate,exact_rate,false_per_frame,mean_corner_error_px,mean_px_per_cell\n",
    );
    let f = |v: f64| {
        if v.is_finite() {
            format!("{v:.4}")
        } else {
            String::new()
        }
    };
    for r in results {
        let _ = writeln!(
            s,
            "{},{},{:.3},{},{},{},{},{},{},{},{},{},{},{}",
            sweep.name(),
            r.point.param,
            r.point.x,
            r.background,
            r.frames,
            r.in_frame,
            r.detected,
            r.exact,
            r.false_detections,
            f(r.detection_rate()),
            f(r.exact_rate()),
            f(r.false_per_frame()),
            f(r.mean_corner_error_px()),
            f(r.mean_px_per_cell()),
        );
    }
    s
}

/// The backgrounds measured for `param`, in the order they first appear.
fn backgrounds(results: &[StepResult], param: &str) -> Vec<&'static str> {
    let mut names: Vec<&str> = Vec::new();
    for r in results.iter().filter(|r| r.point.param == param) {
        if !names.contains(&r.background) {
            names.push(r.background);
        }
    }
    names
}

/// Rates per background against the swept value (one chart per swept parameter): detection rate
/// solid, exact-bit rate dashed.
pub fn rate_lines(results: &[StepResult], param: &str) -> Vec<Series> {
    let names = backgrounds(results, param);
    let mut lines = Vec::new();
    for bg in names {
        let rows: Vec<&StepResult> = results
            .iter()
            .filter(|r| r.point.param == param && r.background == bg)
            .collect();
        let pts = |f: fn(&StepResult) -> f64| {
            rows.iter()
                .map(|r| (r.point.x, f(r), None))
                .filter(|p| p.1.is_finite())
                .collect::<Vec<_>>()
        };
        lines.push(Series {
            name: format!("{bg}: detected"),
            points: pts(StepResult::detection_rate),
            dashed: false,
        });
        lines.push(Series {
            name: format!("{bg}: exact bits"),
            points: pts(StepResult::exact_rate),
            dashed: true,
        });
    }
    lines
}

/// False detections per frame per background.
pub fn false_lines(results: &[StepResult], param: &str) -> Vec<Series> {
    let names = backgrounds(results, param);
    names
        .into_iter()
        .map(|bg| Series {
            name: bg.to_string(),
            points: results
                .iter()
                .filter(|r| r.point.param == param && r.background == bg)
                .map(|r| (r.point.x, r.false_per_frame(), None))
                .collect(),
            dashed: false,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec2;

    #[test]
    fn exposure_spans_dark_to_washed_out() {
        assert_eq!(exposure_levels(0.0), (0.0, 255.0));
        assert_eq!(exposure_levels(-1.0), (0.0, 5.0));
        assert_eq!(exposure_levels(1.0), (250.0, 255.0));
    }

    #[test]
    fn points_cover_the_documented_sweeps() {
        let cfg = RangeConfig::default();
        let pts = cfg.points();
        assert_eq!(pts.len(), 58 * 4);
        assert!((pts[57].x - 6.0).abs() < 1e-9);
        let angle = RangeConfig {
            sweep: Sweep::Angle,
            backgrounds: vec![Background::Flat(128)],
            ..Default::default()
        };
        let a = angle.points();
        assert_eq!(a.iter().filter(|p| p.param == "roll_deg").count(), 24);
        assert_eq!(a.iter().filter(|p| p.param == "tilt_deg").count(), 16);
    }

    #[test]
    fn scenes_are_deterministic_and_vary_by_frame() {
        let cfg = RangeConfig::default();
        let p = cfg.points()[10];
        assert_eq!(cfg.scene(&p, 10, 0), cfg.scene(&p, 10, 0));
        assert_ne!(cfg.scene(&p, 10, 0), cfg.scene(&p, 10, 1));
    }

    #[test]
    fn score_matches_by_corners_and_checks_bits_in_that_orientation() {
        let cfg = RangeConfig::default();
        let scene = cfg.scene(&cfg.points()[12], 12, 3);
        let truth = scene.truths().remove(0);
        assert!(truth.visible);
        // A detection that started reading at the truth's corner 1 reads the grid turned by
        // one quarter (observed = pattern.rotated(k) with the printed top-left at corner k).
        let k = 3;
        let corners = [0, 1, 2, 3].map(|i| truth.corners[(i + 4 - k) % 4] + Vec2::splat(0.7));
        let good = Detection::new(corners, truth.grid.rotated(k as i32), 0.5, 0.8);
        let o = score(&truth, std::slice::from_ref(&good));
        assert!(o.detected && o.exact && o.false_detections == 0, "{o:?}");
        assert!((o.corner_error_px - 0.99).abs() < 0.01);
        let wrong_bits = Detection::new(corners, truth.grid.rotated(k as i32 + 1), 0.5, 0.8);
        let o = score(&truth, &[wrong_bits]);
        assert!(o.detected && !o.exact);
        let far = Detection::new(
            truth.corners.map(|c| c + Vec2::new(40.0, 0.0)),
            truth.grid.clone(),
            0.5,
            0.8,
        );
        let o = score(&truth, &[far, good]);
        assert!(o.detected && o.exact && o.false_detections == 1);
    }

    /// End to end on a few frames: the detector finds markers at 1 m on every background and
    /// none of them elsewhere.
    #[test]
    fn near_markers_are_found_exactly_on_every_background() {
        let cfg = RangeConfig {
            distance_range: (1.0, 1.0, 0.1),
            frames_per_step: 2,
            ..Default::default()
        };
        let res = run(&cfg, &DetectorConfig::default(), &|| {});
        assert_eq!(res.len(), 4);
        for r in &res {
            assert_eq!(r.in_frame, 2, "{r:?}");
            assert_eq!(r.exact, 2, "{r:?}");
            assert_eq!(r.false_detections, 0, "{r:?}");
        }
        // The same through the realistic camera (Tello lens, sensor noise, H.264).
        let real = RangeConfig {
            realism: Some(Realism::tello()),
            ..cfg.clone()
        };
        let s = real.scene(&real.points()[0], 0, 0);
        assert_eq!(s.realism.compression, Realism::tello().compression);
        assert!((0.4..=1.0).contains(&s.realism.light), "{:?}", s.realism);
        assert_eq!(s.camera, crate::camera::Camera::tello_calibrated());
        let res_real = run(&real, &DetectorConfig::default(), &|| {});
        for r in &res_real {
            assert_eq!(
                (r.in_frame, r.exact, r.false_detections),
                (2, 2, 0),
                "{r:?}"
            );
        }
        let csv = to_csv(cfg.sweep, &res);
        assert_eq!(csv.lines().count(), 5);
        assert!(csv
            .lines()
            .nth(1)
            .unwrap()
            .starts_with("distance,distance_m,1.000,flat,2,2,2,2,0,1.0000"));
    }
}

//! The detection envelope: recall against what a flying camera does to a marker, one condition
//! at a time (issue 21).
//!
//! Four conditions, each swept on its own axis with the other three at their nominal value
//! ([`Nominal`]):
//! - **motion**: a motion streak of 0–20 px ([`Realism::motion_px`]) in a direction drawn per
//!   frame (0–180°: a streak has no sign);
//! - **defocus**: a Gaussian point spread of σ = 0–5 px ([`Scene::blur_sigma`], applied before
//!   the realism's optics). A disc of radius r ([`Realism::defocus_px`], a lens's true defocus
//!   blur) has σ = r / 2 along each axis, so σ = 5 is a disc of about 10 px;
//! - **brightness**: the card's white against the wall around it, in stops (`log2(card white /
//!   wall)`): −4 is a card in shadow 16× darker than a bright wall (card white 15, wall 240),
//!   0 a white card on a wall as white, +4 a white card (240) on a wall 16× darker (15). The
//!   black ink is 0 in every case; the card is the paper sheet of [`Background::PaperOnTable`]
//!   (a sheet 10 % wider than the quiet zone), the wall its table;
//! - **size**: 1.5–10 px per cell (the black border counts as a cell: a 10×10 marker at 1.5 px
//!   per cell is 18 px across), set by the marker's distance at head-on.
//!
//! Every frame is one marker on a Tello-sized 960×720 pinhole frame (the product's search
//! decimates frames of this size), random bits (or a code given by the caller: the peers bench
//! gives tag36h11 and ArUco 6×6 codes), turned by a random roll and tilted by up to
//! [`TILT_DEG`] about both axes, at a random position that keeps it and its quiet zone in the
//! frame, then through [`Realism`]: the Tello's sensor noise (full well 2000 e⁻, read noise 3 e⁻)
//! and a JPEG of quality 90. Frames are seeded from `(seed, condition, value, frame)`, so a point
//! renders the same pixels whatever else is swept (a quick run's frames are the full run's).
//!
//! Scoring (one marker per frame, its truth exact): a detection *is on the marker* when each of
//! its four corners is within half a cell (at least 2 px) of the truth's in some cyclic order k.
//! On the marker, it is a **read** when its bits are the printed pattern as seen from that corner
//! (`pattern.rotated(k)`, so a right code in a wrong orientation is not a read), otherwise a
//! **wrong read**. A detection whose centre is near the marker's (within 30 % of its side) but
//! whose corners are not on it is a wrong read when its bits are not the pattern in any rotation,
//! and **loose** (the right code, corners off by more than half a cell: not a read, not a wrong
//! code) when they are. Anything else is a **false positive**. Recall is reads over frames; a
//! frame with a wrong read counts as not read even when another detection read it right.
//!
//! [`frame`] renders one frame and its truth, so that `benches/peers` hands every peer exactly
//! these pixels.

use std::fmt::Write as _;

use glam::Vec2;
use image::GrayImage;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use crate::camera::Camera;
use crate::detect::{Detection, Detector, DetectorConfig};
use crate::experiment::plot::Series;
use crate::grid::{BitGrid, GridSize};
use crate::render::{Background, Compression, MarkerPlacement, MarkerTruth, Realism, Scene};

/// Largest tilt of the marker about each image axis, degrees (drawn uniformly per frame).
pub const TILT_DEG: f64 = 15.0;

/// Brightest level of card or wall: the other is this many stops darker.
pub const BRIGHT_LEVEL: f64 = 240.0;

/// One of the swept conditions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Condition {
    Motion,
    Defocus,
    Brightness,
    Size,
}

impl Condition {
    pub const ALL: [Condition; 4] = [
        Condition::Motion,
        Condition::Defocus,
        Condition::Brightness,
        Condition::Size,
    ];

    /// The name in CSV files, on the command line and in file names.
    pub fn name(self) -> &'static str {
        match self {
            Condition::Motion => "motion",
            Condition::Defocus => "defocus",
            Condition::Brightness => "brightness",
            Condition::Size => "size",
        }
    }

    /// The value's meaning, for chart axes and tables.
    pub fn label(self) -> &'static str {
        match self {
            Condition::Motion => "motion streak (px, any direction)",
            Condition::Defocus => "defocus: Gaussian sigma (px)",
            Condition::Brightness => "card white against the wall (stops; < 0: dim card)",
            Condition::Size => "size (px per cell, border included)",
        }
    }

    /// Parses [`Condition::name`].
    pub fn parse(s: &str) -> Option<Condition> {
        Condition::ALL.into_iter().find(|c| c.name() == s)
    }

    /// The full sweep (the documented figures).
    pub fn values(self) -> Vec<f64> {
        match self {
            Condition::Motion => (0..=10).map(|i| 2.0 * i as f64).collect(),
            Condition::Defocus => (0..=10).map(|i| 0.5 * i as f64).collect(),
            Condition::Brightness => (-8..=8).map(|i| 0.5 * i as f64).collect(),
            Condition::Size => vec![1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 5.0, 6.0, 8.0, 10.0],
        }
    }

    /// A few values across the same range (`cargo test`'s envelope, `--quick`).
    pub fn quick_values(self) -> Vec<f64> {
        match self {
            Condition::Motion => vec![0.0, 4.0, 8.0, 12.0],
            Condition::Defocus => vec![0.0, 1.0, 2.0, 3.0],
            Condition::Brightness => vec![-3.0, -1.0, 0.0, 1.0, 3.0],
            Condition::Size => vec![2.0, 3.0, 5.0, 10.0],
        }
    }
}

/// The value of each condition while another is swept.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nominal {
    /// No motion.
    pub motion_px: f64,
    /// The Tello's slight defocus (its 0.8 px disc, σ = 0.4).
    pub defocus_sigma_px: f64,
    /// A white card (240) on a wall one stop darker (120).
    pub brightness_stops: f64,
    /// 8 px per cell: a 10×10 marker 96 px across, a 6×6 one 64 px.
    pub px_per_cell: f64,
}

impl Default for Nominal {
    fn default() -> Self {
        Nominal {
            motion_px: 0.0,
            defocus_sigma_px: 0.4,
            brightness_stops: 1.0,
            px_per_cell: 8.0,
        }
    }
}

impl Nominal {
    pub fn get(&self, c: Condition) -> f64 {
        match c {
            Condition::Motion => self.motion_px,
            Condition::Defocus => self.defocus_sigma_px,
            Condition::Brightness => self.brightness_stops,
            Condition::Size => self.px_per_cell,
        }
    }
}

/// One point of the envelope: a condition at one value (the others nominal).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    pub condition: Condition,
    pub value: f64,
}

/// All parameters of a run.
#[derive(Debug, Clone)]
pub struct EnvelopeConfig {
    /// Data cells of the markers (and of the detector that reads them).
    pub grid: GridSize,
    /// Frames per point.
    pub frames: usize,
    pub seed: u64,
    /// The sweeps, in order: each condition with its values.
    pub sweeps: Vec<(Condition, Vec<f64>)>,
    pub nominal: Nominal,
}

impl Default for EnvelopeConfig {
    fn default() -> Self {
        EnvelopeConfig {
            grid: GridSize::DEFAULT,
            frames: 20,
            seed: 1,
            sweeps: Condition::ALL.iter().map(|&c| (c, c.values())).collect(),
            nominal: Nominal::default(),
        }
    }
}

/// One rendered frame and what is in it.
#[derive(Debug, Clone)]
pub struct EnvelopeFrame {
    pub point: Point,
    /// Index of the frame within its point.
    pub frame: usize,
    pub image: GrayImage,
    /// The marker: printed bits (`truth.grid`), outer corners from the printed top-left,
    /// clockwise, pixels per cell.
    pub truth: MarkerTruth,
}

impl EnvelopeConfig {
    /// The same sweeps at [`Condition::quick_values`].
    pub fn quick(grid: GridSize, frames: usize) -> Self {
        EnvelopeConfig {
            grid,
            frames,
            sweeps: Condition::ALL
                .iter()
                .map(|&c| (c, c.quick_values()))
                .collect(),
            ..EnvelopeConfig::default()
        }
    }

    /// Every point, sweep by sweep.
    pub fn points(&self) -> Vec<Point> {
        self.sweeps
            .iter()
            .flat_map(|(c, vs)| {
                vs.iter().map(move |&value| Point {
                    condition: *c,
                    value,
                })
            })
            .collect()
    }

    /// Every (point index, frame) of a run.
    pub fn jobs(&self) -> Vec<(usize, usize)> {
        (0..self.points().len())
            .flat_map(|p| (0..self.frames).map(move |f| (p, f)))
            .collect()
    }

    /// The value of `c` at `point`: the point's own value for its condition, nominal otherwise.
    pub fn value_of(&self, point: &Point, c: Condition) -> f64 {
        if point.condition == c {
            point.value
        } else {
            self.nominal.get(c)
        }
    }

    fn rng(&self, point: &Point, frame: usize) -> ChaCha8Rng {
        let mut h = self.seed.wrapping_mul(0x9e37_79b9_7f4a_7c15);
        for v in [
            point.condition as u64 + 1,
            point.value.to_bits(),
            frame as u64,
            self.grid.rows as u64 * 1000 + self.grid.cols as u64,
        ] {
            h = (h ^ v).wrapping_mul(0x100_0000_01b3).rotate_left(29);
        }
        ChaCha8Rng::seed_from_u64(h)
    }

    /// The scene of one frame. `code` replaces the random bits (a family's code, printed
    /// orientation, of this config's grid).
    pub fn scene(&self, point: &Point, frame: usize, code: Option<&BitGrid>) -> Scene {
        let mut rng = self.rng(point, frame);
        let random = BitGrid::new(
            self.grid,
            (0..self.grid.cells())
                .map(|_| rng.random_bool(0.5))
                .collect(),
        )
        .expect("cells() bits");
        let grid = code.cloned().unwrap_or(random);
        let camera = Camera::tello();
        let ppc = self.value_of(point, Condition::Size).max(0.1);
        let cells = grid.cols() as f64 + 2.0;
        let size_m = MarkerPlacement::DEFAULT_SIZE_M;
        let distance = camera.fx * size_m / (ppc * cells);
        let roll = rng.random_range(0.0..360.0);
        let yaw = rng.random_range(-TILT_DEG..=TILT_DEG);
        let pitch = rng.random_range(-TILT_DEG..=TILT_DEG);
        // Room left for the centre: half the frame less the marker with its quiet zone (and
        // the card around it) turned by any roll.
        let quiet = MarkerPlacement::DEFAULT_QUIET as f64;
        let rows = grid.rows() as f64 + 2.0;
        let extent =
            ppc * (cells.max(rows) + 2.0 * quiet) * 1.1 * std::f64::consts::FRAC_1_SQRT_2 + 4.0;
        let room_x = (camera.width as f64 / 2.0 - extent).max(0.0);
        let room_y = (camera.height as f64 / 2.0 - extent).max(0.0);
        let px = rng.random_range(-room_x..=room_x);
        let py = rng.random_range(-room_y..=room_y);
        let marker = MarkerPlacement::at_distance(grid, size_m, distance)
            .angles(yaw, pitch, roll)
            .offset(px / camera.fx * distance, py / camera.fy * distance);
        let stops = self.value_of(point, Condition::Brightness);
        let dim = BRIGHT_LEVEL * 2f64.powf(-stops.abs());
        let (card, wall) = if stops >= 0.0 {
            (BRIGHT_LEVEL, dim)
        } else {
            (dim, BRIGHT_LEVEL)
        };
        let realism = Realism {
            full_well_e: 2000.0,
            read_noise_e: 3.0,
            compression: Compression::Jpeg { quality: 90 },
            ..Realism::default()
        }
        .with_motion(
            self.value_of(point, Condition::Motion) as f32,
            rng.random_range(0.0..180.0),
        );
        Scene::new()
            .camera(camera)
            .marker(marker)
            .background(Background::PaperOnTable {
                table: wall.round() as u8,
                paper: card.round() as u8,
            })
            .blur(self.value_of(point, Condition::Defocus) as f32)
            .realism(realism)
            .seed(rng.random())
    }

    /// Renders frame `frame` of point `point_index` (see [`EnvelopeConfig::scene`]).
    pub fn frame(
        &self,
        point_index: usize,
        frame: usize,
        code: Option<&BitGrid>,
    ) -> Option<EnvelopeFrame> {
        let point = *self.points().get(point_index)?;
        let r = self.scene(&point, frame, code).render();
        let truth = r.markers.into_iter().next()?;
        Some(EnvelopeFrame {
            point,
            frame,
            image: r.image,
            truth,
        })
    }
}

/// What one frame gave.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Outcome {
    pub read: bool,
    /// Detections on the marker with other bits (or the right code in another orientation).
    pub wrong: usize,
    /// Detections off the marker.
    pub false_positives: usize,
    /// Detections near the marker with its code but corners off by more than half a cell.
    pub loose: usize,
    /// Mean corner distance of the read, pixels.
    pub corner_error_px: Option<f64>,
}

/// The cyclic order `k` (detection corner `(i + k) % 4` ↔ truth corner `i`) with the smallest
/// worst corner distance, that distance and the mean.
pub fn best_order(corners: &[Vec2; 4], truth: &[Vec2; 4]) -> (usize, f32, f32) {
    (0..4)
        .map(|k| {
            let d: [f32; 4] = std::array::from_fn(|i| corners[(i + k) % 4].distance(truth[i]));
            (
                k,
                d.iter().copied().fold(0.0, f32::max),
                d.iter().sum::<f32>() / 4.0,
            )
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("four orders")
}

/// Scores a frame's detections against its one marker (rules in the module docs).
pub fn score(truth: &MarkerTruth, detections: &[Detection]) -> Outcome {
    let mut out = Outcome::default();
    let tol = (0.5 * truth.px_per_cell).max(2.0);
    let centre = |c: &[Vec2; 4]| c.iter().copied().sum::<Vec2>() / 4.0;
    for d in detections {
        let (k, worst, mean) = best_order(&d.corners, &truth.corners);
        if worst > tol {
            if centre(&d.corners).distance(centre(&truth.corners)) > 0.3 * truth.side_px {
                out.false_positives += 1;
            } else if (0..4).any(|r| d.bits == truth.grid.rotated(r)) {
                out.loose += 1;
            } else {
                out.wrong += 1;
            }
        } else if d.bits == truth.grid.rotated(k as i32) {
            if !out.read {
                out.corner_error_px = Some(mean as f64);
            }
            out.read = true;
        } else {
            out.wrong += 1;
        }
    }
    if out.wrong > 0 {
        out.read = false;
        out.corner_error_px = None;
    }
    out
}

/// Counts for one point.
#[derive(Debug, Clone, PartialEq)]
pub struct PointResult {
    pub point: Point,
    pub frames: usize,
    pub read: usize,
    /// Frames with a wrong read.
    pub wrong_frames: usize,
    /// Wrong reads (detections).
    pub wrong: usize,
    pub false_positives: usize,
    /// Detections near the marker with its code and loose corners ([`Outcome::loose`]).
    pub loose: usize,
    /// Sum of the markers' pixels per cell (as rendered, tilt included).
    pub px_per_cell_sum: f64,
    /// Mean corner error of each read, pixels.
    pub corner_errors: Vec<f64>,
}

impl PointResult {
    fn new(point: Point) -> Self {
        PointResult {
            point,
            frames: 0,
            read: 0,
            wrong_frames: 0,
            wrong: 0,
            false_positives: 0,
            loose: 0,
            px_per_cell_sum: 0.0,
            corner_errors: Vec::new(),
        }
    }

    /// Reads over frames (NaN without frames).
    pub fn recall(&self) -> f64 {
        if self.frames == 0 {
            f64::NAN
        } else {
            self.read as f64 / self.frames as f64
        }
    }

    /// Frames neither read nor misread.
    pub fn missed(&self) -> usize {
        self.frames - self.read - self.wrong_frames
    }

    pub fn mean_px_per_cell(&self) -> f64 {
        self.px_per_cell_sum / self.frames.max(1) as f64
    }

    /// Median corner error of the reads, pixels (NaN without a read).
    pub fn median_corner_error(&self) -> f64 {
        let mut v = self.corner_errors.clone();
        v.sort_by(f64::total_cmp);
        match v.len() {
            0 => f64::NAN,
            n if n % 2 == 1 => v[n / 2],
            n => 0.5 * (v[n / 2 - 1] + v[n / 2]),
        }
    }

    /// Adds one frame's outcome.
    pub fn add(&mut self, o: &Outcome, px_per_cell: f64) {
        self.frames += 1;
        self.px_per_cell_sum += px_per_cell;
        self.read += o.read as usize;
        self.wrong += o.wrong;
        self.wrong_frames += (o.wrong > 0) as usize;
        self.false_positives += o.false_positives;
        self.loose += o.loose;
        self.corner_errors.extend(o.corner_error_px);
    }
}

/// Runs hopdrone's detector (with `detector`, whose grid should be `cfg.grid`) on every frame,
/// on all cores; `each` sees every frame with its outcome (a progress bar, saving misses).
pub fn run(
    cfg: &EnvelopeConfig,
    detector: &DetectorConfig,
    each: &(dyn Fn(&EnvelopeFrame, &Outcome) + Sync),
) -> Vec<PointResult> {
    let points = cfg.points();
    let outcomes: Vec<(usize, Outcome, f64)> = cfg
        .jobs()
        .par_iter()
        .map_init(
            || Detector::new(detector.clone()),
            |det, &(p, f)| {
                let fr = cfg.frame(p, f, None).expect("a point of this config");
                let o = score(&fr.truth, &det.detect(&fr.image));
                each(&fr, &o);
                (p, o, fr.truth.px_per_cell as f64)
            },
        )
        .collect();
    let mut results: Vec<PointResult> = points.iter().map(|&p| PointResult::new(p)).collect();
    for (p, o, ppc) in outcomes {
        results[p].add(&o, ppc);
    }
    results
}

/// The CSV header of [`to_csv`]:
/// - `reader`: who read the frames (`hopdrone` here; the peers bench writes the same columns for
///   each peer);
/// - `condition`, `value`: the swept condition and its value (units in [`Condition::label`]);
/// - `frames`, `read`, `wrong`, `missed`, `false_positives`, `loose`: frames, frames read, wrong
///   reads (detections), frames neither read nor misread, detections off the marker, detections
///   with the marker's code and corners off by more than half a cell;
/// - `recall`: read / frames;
/// - `mean_px_per_cell`: the markers' mean size as rendered (tilt included);
/// - `median_corner_error_px`: median over reads of the mean corner distance.
pub const CSV_HEADER: &str = "reader,condition,value,frames,read,wrong,missed,false_positives,\
                              loose,recall,mean_px_per_cell,median_corner_error_px";

/// One row per point, `reader` in the first column.
pub fn to_csv(reader: &str, results: &[PointResult]) -> String {
    let mut s = String::from(CSV_HEADER);
    s.push('\n');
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
            "{reader},{},{},{},{},{},{},{},{},{},{},{}",
            r.point.condition.name(),
            r.point.value,
            r.frames,
            r.read,
            r.wrong,
            r.missed(),
            r.false_positives,
            r.loose,
            f(r.recall()),
            f(r.mean_px_per_cell()),
            f(r.median_corner_error()),
        );
    }
    s
}

/// Reads [`to_csv`]'s rows back as `(reader, condition, value, recall)` (for drawing other
/// readers' curves, the peers', beside hopdrone's). Rows that do not parse are an error.
pub fn recall_rows(csv: &str) -> Result<Vec<(String, Condition, f64, f64)>, String> {
    let mut lines = csv.lines().filter(|l| !l.trim().is_empty());
    let header = lines.next().ok_or("empty CSV")?;
    let cols: Vec<&str> = header.split(',').collect();
    let at = |name: &str| {
        cols.iter()
            .position(|c| c.trim() == name)
            .ok_or(format!("no column {name} in the header"))
    };
    let (ir, ic, iv, irec) = (at("reader")?, at("condition")?, at("value")?, at("recall")?);
    lines
        .enumerate()
        .map(|(n, l)| {
            let f: Vec<&str> = l.split(',').collect();
            let bad = || format!("line {}: {l:?}", n + 2);
            let get = |i: usize| f.get(i).map(|s| s.trim()).ok_or_else(bad);
            let c = Condition::parse(get(ic)?).ok_or_else(bad)?;
            let v: f64 = get(iv)?.parse().map_err(|_| bad())?;
            let rec: f64 = get(irec)?.parse().unwrap_or(f64::NAN);
            Ok((get(ir)?.to_string(), c, v, rec))
        })
        .collect()
}

/// Recall against the value of `condition`, one series named `reader`.
pub fn recall_series(reader: &str, results: &[PointResult], condition: Condition) -> Series {
    Series {
        name: reader.to_string(),
        points: results
            .iter()
            .filter(|r| r.point.condition == condition && r.frames > 0)
            .map(|r| (r.point.value, r.recall(), None))
            .collect(),
        dashed: false,
    }
}

/// Totals per condition: `(condition, frames, read, wrong, false positives)`, in sweep order.
pub fn totals(results: &[PointResult]) -> Vec<(Condition, usize, usize, usize, usize)> {
    let mut out: Vec<(Condition, usize, usize, usize, usize)> = Vec::new();
    for r in results {
        let i = match out.iter().position(|t| t.0 == r.point.condition) {
            Some(i) => i,
            None => {
                out.push((r.point.condition, 0, 0, 0, 0));
                out.len() - 1
            }
        };
        out[i].1 += r.frames;
        out[i].2 += r.read;
        out[i].3 += r.wrong;
        out[i].4 += r.false_positives;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_follow_the_sweeps_and_frames_are_deterministic() {
        let cfg = EnvelopeConfig::default();
        assert_eq!(cfg.points().len(), 11 + 11 + 17 + 10);
        let q = EnvelopeConfig::quick(GridSize::DEFAULT, 2);
        let p = q.points()[5];
        assert_eq!(q.scene(&p, 1, None), q.scene(&p, 1, None));
        assert_ne!(q.scene(&p, 0, None), q.scene(&p, 1, None));
        // A point's frames do not depend on what else is swept.
        let i = cfg.points().iter().position(|x| *x == p).expect("in both");
        assert_eq!(cfg.scene(&cfg.points()[i], 1, None), q.scene(&p, 1, None));
    }

    #[test]
    fn conditions_reach_the_scene() {
        let cfg = EnvelopeConfig::default();
        let at = |c: Condition, v: f64| {
            cfg.scene(
                &Point {
                    condition: c,
                    value: v,
                },
                0,
                None,
            )
        };
        assert_eq!(at(Condition::Motion, 12.0).realism.motion_px, 12.0);
        assert_eq!(at(Condition::Defocus, 3.0).blur_sigma, 3.0);
        assert_eq!(at(Condition::Motion, 12.0).blur_sigma, 0.4);
        let dim = at(Condition::Brightness, -2.0).background;
        assert_eq!(
            dim,
            Background::PaperOnTable {
                table: 240,
                paper: 60
            }
        );
        let bright = at(Condition::Brightness, 2.0).background;
        assert_eq!(
            bright,
            Background::PaperOnTable {
                table: 60,
                paper: 240
            }
        );
        for ppc in [1.5, 4.0, 10.0] {
            let t = at(Condition::Size, ppc).truths().remove(0);
            assert!(t.visible);
            // Tilted up to 15° about both axes: the mean side shrinks by a few per cent.
            assert!(
                t.px_per_cell as f64 <= ppc * 1.05 && t.px_per_cell as f64 >= ppc * 0.9,
                "{} vs {ppc}",
                t.px_per_cell
            );
        }
    }

    #[test]
    fn score_tells_reads_wrong_reads_and_false_positives_apart() {
        let cfg = EnvelopeConfig::default();
        let truth = cfg.scene(&cfg.points()[0], 0, None).truths().remove(0);
        let k = 1;
        let corners = [0, 1, 2, 3].map(|i| truth.corners[(i + 4 - k) % 4] + Vec2::splat(0.5));
        let good = Detection::new(corners, truth.grid.rotated(k as i32), 0.5, 0.8);
        let o = score(&truth, std::slice::from_ref(&good));
        assert!(o.read && o.wrong == 0 && o.false_positives == 0, "{o:?}");
        assert!((o.corner_error_px.unwrap() - 0.707).abs() < 0.01);
        // The right code from the wrong corner is a wrong read, and spoils the frame.
        let turned = Detection::new(corners, truth.grid.rotated(k as i32 + 1), 0.5, 0.8);
        let o = score(&truth, &[good.clone(), turned]);
        assert!(!o.read && o.wrong == 1, "{o:?}");
        let far = Detection::new(
            truth.corners.map(|c| c + Vec2::new(50.0, 0.0)),
            truth.grid.clone(),
            0.5,
            0.8,
        );
        let o = score(&truth, &[far, good.clone()]);
        assert!(o.read && o.false_positives == 1, "{o:?}");
        // Near the marker with corners a cell off: loose with its code, wrong with another.
        let shift = Vec2::new(truth.px_per_cell, 0.0);
        let off = [0, 1, 2, 3].map(|i| corners[i] + if i == 0 { shift * 1.5 } else { shift * 0.2 });
        let loose = Detection::new(off, truth.grid.rotated(3), 0.5, 0.8);
        let o = score(&truth, &[loose]);
        assert!(
            !o.read && o.loose == 1 && o.wrong == 0 && o.false_positives == 0,
            "{o:?}"
        );
        let mut other = truth.grid.clone();
        other.set(0, 0, !truth.grid.get(0, 0));
        let o = score(&truth, &[Detection::new(off, other, 0.5, 0.8), good]);
        assert!(!o.read && o.wrong == 1 && o.false_positives == 0, "{o:?}");
    }

    #[test]
    fn csv_round_trips_the_recall() {
        let mut r = PointResult::new(Point {
            condition: Condition::Defocus,
            value: 2.5,
        });
        r.add(
            &Outcome {
                read: true,
                corner_error_px: Some(0.1),
                ..Default::default()
            },
            8.0,
        );
        r.add(&Outcome::default(), 8.0);
        let csv = to_csv("hopdrone", std::slice::from_ref(&r));
        assert_eq!(
            csv.lines().nth(1),
            Some("hopdrone,defocus,2.5,2,1,0,1,0,0,0.5000,8.0000,0.1000")
        );
        let rows = recall_rows(&csv).expect("parses");
        assert_eq!(
            rows,
            vec![("hopdrone".into(), Condition::Defocus, 2.5, 0.5)]
        );
        assert!(recall_rows("reader,value\nx,1").is_err());
    }
}

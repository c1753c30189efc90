//! Marker detection: grayscale frame → quads → homography → decoded cell bits.
//! Knows nothing of video or drones.
//!
//! The pipeline, one module per stage (each timed, all parameters in [`DetectorConfig`]):
//! 1. [`decimate`]: shrink the frame for the quad search (decoding stays at full resolution);
//! 2. [`threshold`]: adaptive threshold from running box sums, with a minimum local contrast;
//! 3. [`contours`]: border following with hierarchy (children = white regions inside);
//! 4. [`quad`]: quad candidates (split, Douglas–Peucker, convexity, size, shape, children);
//! 5. [`refine`]: sub-pixel corners from line fits to each side's edge on the full image;
//! 6. [`homography`]: DLT in f64 from the four corners;
//! 7. [`decode`]: patch means at cell centres, midpoint threshold, dark-border and quiet-zone
//!    checks, margin;
//! 8. [`merge`]: one detection per marker.
//!
//! After detection, [`pose`] gives a marker's 6-DoF pose from its corners, its printed size and a
//! [`crate::camera::Camera`]; [`calibrate`] finds that camera from photos of a sheet of markers.
//!
//! Coordinates follow one convention everywhere: pixel (x, y) covers [x, x+1) × [y, y+1), its
//! centre is (x + 0.5, y + 0.5). Corners are the outer corners of the black border.

pub mod blob;
pub mod calibrate;
pub mod config;
pub mod contours;
pub mod debug;
pub mod decimate;
pub mod decode;
pub mod hint;
pub mod homography;
pub mod lsq;
pub mod marker_size;
pub mod merge;
pub mod motion;
pub mod pose;
pub mod quad;
pub mod refine;
pub mod sample;
pub mod threshold;

use std::sync::Mutex;
use std::time::{Duration, Instant};

use glam::Vec2;
use image::{GrayImage, ImageBuffer, Luma};

pub use config::{DetectorConfig, SmallSearch};
pub use decode::Reject;
pub use homography::Homography;

use crate::grid::{BitGrid, GridSize};

/// A grey image read where it lies, in memory someone else owns (a numpy array, a camera's
/// buffer): [`Detector::detect_view`] reads such a frame without copying it into a `GrayImage`
/// first, which is what lets the Python package detect on a caller's array in place.
pub type GrayView<'a> = ImageBuffer<Luma<u8>, &'a [u8]>;

/// What a stage can read pixels from: a `GrayImage`'s `Vec<u8>` or a [`GrayView`]'s slice.
pub trait Pixels: std::ops::Deref<Target = [u8]> {}
impl<T: std::ops::Deref<Target = [u8]>> Pixels for T {}

/// A [`GrayView`] of any grey image (owned or borrowed), at no cost.
pub fn view<C: Pixels>(img: &ImageBuffer<Luma<u8>, C>) -> GrayView<'_> {
    let (w, h) = img.dimensions();
    GrayView::from_raw(w, h, &img.as_raw()[..]).expect("an image's own pixels fit it")
}

/// One marker found in a frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Detection {
    /// Outer corners of the black border, clockwise in the image, starting from the corner the
    /// bits were read from (the one nearest the image's top-left; the printed orientation is
    /// unknown here, see [`Detection::rotated_to_print`]).
    pub corners: [Vec2; 4],
    /// Data cells read row-major from `corners[0]` (rows along corner 0 → 3).
    pub bits: BitGrid,
    /// Data-cell rows, the grid's, kept here for serialisation.
    pub rows: usize,
    /// Data-cell columns.
    pub cols: usize,
    /// Certainty of the least certain cell: its distance from the black/white threshold over half
    /// the contrast (0 = a coin toss, 1 = every cell at the extreme).
    pub margin: f32,
    /// Brightest minus darkest cell mean as a fraction of full scale.
    pub contrast: f32,
}

impl Detection {
    /// Builds a detection (rows and cols from the grid).
    pub fn new(corners: [Vec2; 4], bits: BitGrid, margin: f32, contrast: f32) -> Self {
        Detection {
            corners,
            rows: bits.rows(),
            cols: bits.cols(),
            bits,
            margin,
            contrast,
        }
    }

    /// The same detection seen from the printed orientation once recognition has found that the
    /// observed bits are `pattern.rotated(k)`: corners start from the printed top-left (observed
    /// corner `k`) and the bits are the printed pattern.
    pub fn rotated_to_print(&self, k: u8) -> Detection {
        let k = (k % 4) as usize;
        Detection::new(
            reorder_corners(self.corners, k as u8),
            self.bits.rotated(-(k as i32)),
            self.margin,
            self.contrast,
        )
    }
}

/// Corners starting from observed corner `k` (the printed top-left for rotation `k`).
pub fn reorder_corners(c: [Vec2; 4], k: u8) -> [Vec2; 4] {
    let k = (k % 4) as usize;
    [c[k], c[(k + 1) % 4], c[(k + 2) % 4], c[(k + 3) % 4]]
}

/// Time spent in each stage of one detection call.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct StageTimes {
    /// Shrinking the frame for the quad search.
    pub decimate: Duration,
    /// The adaptive threshold.
    pub threshold: Duration,
    /// Border following.
    pub contours: Duration,
    /// Polygon fitting and the quad checks.
    pub quads: Duration,
    /// Sub-pixel corner refinement.
    pub refine: Duration,
    /// Reading the cells.
    pub decode: Duration,
    /// Merging duplicates of one marker.
    pub merge: Duration,
    /// The small-marker and merged-region searches (their threshold, contour and quad work is
    /// also in those stages).
    pub small: Duration,
    /// The whole call.
    pub total: Duration,
    /// Quad candidates tried.
    pub candidates: usize,
}

impl StageTimes {
    /// Adds another call's times to these (for totals over many frames).
    pub fn add(&mut self, o: &StageTimes) {
        self.decimate += o.decimate;
        self.threshold += o.threshold;
        self.contours += o.contours;
        self.quads += o.quads;
        self.refine += o.refine;
        self.decode += o.decode;
        self.merge += o.merge;
        self.small += o.small;
        self.total += o.total;
        self.candidates += o.candidates;
    }

    /// One line: each stage in milliseconds and the candidate count.
    pub fn summary(&self) -> String {
        let ms = |d: Duration| d.as_secs_f64() * 1e3;
        format!(
            "decimate {:.2}  threshold {:.2}  contours {:.2}  quads {:.2}  refine {:.2}  decode {:.2}  merge {:.2}  (small search {:.2})  total {:.2} ms  ({} candidates)",
            ms(self.decimate),
            ms(self.threshold),
            ms(self.contours),
            ms(self.quads),
            ms(self.refine),
            ms(self.decode),
            ms(self.merge),
            ms(self.small),
            ms(self.total),
            self.candidates
        )
    }
}

/// Intermediate results of one frame, for `--debug-dir` and the documentation's pictures.
#[derive(Debug, Clone, Default)]
pub struct Trace {
    /// Decimation factor used.
    pub decimate: u32,
    /// The search image (decimated gray).
    pub search: GrayImage,
    /// Binary image (foreground 255).
    pub binary: GrayImage,
    /// Every contour traced, at search resolution.
    pub contours: Vec<Vec<(i32, i32)>>,
    /// Every candidate at full resolution with its refined corners and the outcome.
    pub candidates: Vec<Candidate>,
    /// Full-resolution windows `[x0, y0, x1, y1)` searched again for small markers.
    pub windows: Vec<[u32; 4]>,
}

/// One quad candidate and what became of it.
#[derive(Debug, Clone)]
pub struct Candidate {
    /// Corners from the contour, at full resolution.
    pub rough: [Vec2; 4],
    /// Corners after edge refinement (the rough ones when refinement gave up).
    pub refined: [Vec2; 4],
    /// The detection, or why the cells were not read.
    pub outcome: Result<Detection, Reject>,
}

/// Buffers of one quad search (threshold, contours).
#[derive(Debug, Default)]
struct PassBuffers {
    threshold: threshold::ThresholdScratch,
    binary: GrayImage,
    traced: GrayImage,
    contours: contours::ContourSet,
}

/// Reusable buffers so that a detector in a video loop does not allocate whole frames.
#[derive(Debug, Default)]
pub struct Scratch {
    decimated: GrayImage,
    /// The search on the whole (decimated) frame.
    main: PassBuffers,
    /// The small-marker search (windows of the full-resolution frame, or all of it).
    roi: PassBuffers,
    roi_img: GrayImage,
    blobs: Vec<[u32; 4]>,
    hull: blob::HullScratch,
    decode: decode::DecodeScratch,
}

/// The detector: a configuration and reusable buffers (`Sync`; concurrent calls on one detector
/// fall back to fresh buffers rather than wait).
#[derive(Debug, Default)]
pub struct Detector {
    cfg: DetectorConfig,
    scratch: Mutex<Scratch>,
}

impl Clone for Detector {
    fn clone(&self) -> Self {
        Detector::new(self.cfg.clone())
    }
}

impl Detector {
    /// A detector for `cfg` (buffers grow on the first frame and are reused after).
    pub fn new(cfg: DetectorConfig) -> Self {
        Detector {
            cfg,
            scratch: Mutex::new(Scratch::default()),
        }
    }

    /// The configuration in use (for example to learn the grid size to expect).
    pub fn config(&self) -> &DetectorConfig {
        &self.cfg
    }

    /// Every marker of the configured grid size in the frame.
    pub fn detect(&self, img: &GrayImage) -> Vec<Detection> {
        self.detect_timed(img).0
    }

    /// [`detect`](Self::detect) plus the time spent in each stage.
    pub fn detect_timed(&self, img: &GrayImage) -> (Vec<Detection>, StageTimes) {
        self.detect_view_timed(&view(img))
    }

    /// [`detect`](Self::detect) on pixels borrowed from elsewhere (see [`GrayView`]).
    pub fn detect_view(&self, img: &GrayView<'_>) -> Vec<Detection> {
        self.detect_view_timed(img).0
    }

    /// [`detect_view`](Self::detect_view) plus the time spent in each stage.
    pub fn detect_view_timed(&self, img: &GrayView<'_>) -> (Vec<Detection>, StageTimes) {
        match self.scratch.try_lock() {
            Ok(mut s) => self.run(img, &mut s, None),
            Err(_) => self.run(img, &mut Scratch::default(), None),
        }
    }

    /// Detection with every intermediate result kept (slower; for debugging and pictures).
    pub fn detect_traced(&self, img: &GrayImage) -> (Vec<Detection>, StageTimes, Trace) {
        let mut t = Trace::default();
        let (d, times) = self.run(&view(img), &mut Scratch::default(), Some(&mut t));
        (d, times, t)
    }

    fn run(
        &self,
        img: &GrayView<'_>,
        s: &mut Scratch,
        mut trace: Option<&mut Trace>,
    ) -> (Vec<Detection>, StageTimes) {
        let cfg = &self.cfg;
        let mut times = StageTimes::default();
        let t_all = Instant::now();
        let (w, h) = img.dimensions();
        if w < 8 || h < 8 {
            times.total = t_all.elapsed();
            return (Vec::new(), times);
        }
        let prm = decode::DecodeParams::from_config(cfg);
        let Scratch {
            decimated,
            main,
            roi,
            roi_img,
            decode: dec,
            blobs,
            hull,
        } = s;

        // 1. Decimate.
        let t = Instant::now();
        let d = cfg.effective_decimate(w, h);
        if d > 1 {
            decimate::decimate_into(img, d, decimated);
        }
        let search: GrayView<'_> = if d > 1 { view(decimated) } else { view(img) };
        times.decimate = t.elapsed();

        // 2–4. Threshold, contours, quads on the search image.
        let win =
            threshold::window_size(search.width(), search.height(), cfg.threshold_window_frac);
        let quads = self.quads_in(&search, d, win, None, main, &mut times);
        if let Some(tr) = trace.as_deref_mut() {
            tr.decimate = d;
            tr.search = GrayImage::from_raw(search.width(), search.height(), search.to_vec())
                .expect("the search image's own pixels");
            tr.binary = main.binary.clone();
            tr.contours = (0..main.contours.len())
                .map(|i| {
                    main.contours
                        .points_of(i)
                        .iter()
                        .map(|p| (p.x, p.y))
                        .collect()
                })
                .collect();
        }
        // 5–7. Refine, homography, decode: every candidate.
        let mut found = Vec::new();
        for q in &quads {
            let rough = q.corners.map(|p| p * d as f32);
            if q.from_hull && !self.rough_rings_pass(img, &rough, &prm, dec, &mut trace) {
                continue;
            }
            let c = (rough, q.from_hull);
            self.try_candidate(img, c, d, &prm, dec, &mut found, &mut times, &mut trace);
        }

        // The small-marker search: markers too small to survive decimation, looked for again at
        // full resolution (see `SmallSearch`).
        if d > 1 {
            let t = Instant::now();
            match cfg.small_search {
                SmallSearch::Off => {}
                SmallSearch::Fallback | SmallSearch::Full => {
                    if cfg.small_search == SmallSearch::Full || found.is_empty() {
                        let full_win = threshold::window_size(w, h, cfg.threshold_window_frac);
                        let qs = self.quads_in(img, 1, full_win, None, roi, &mut times);
                        for q in &qs {
                            if q.from_hull
                                && !self.rough_rings_pass(img, &q.corners, &prm, dec, &mut trace)
                            {
                                continue;
                            }
                            let c = (q.corners, q.from_hull);
                            self.try_candidate(
                                img, c, 1, &prm, dec, &mut found, &mut times, &mut trace,
                            );
                        }
                    }
                }
                SmallSearch::Windows => {
                    small_blobs(&main.contours, img, d, cfg, blobs, hull);
                    // Blobs that already gave a marker need no second look.
                    blobs.retain(|b| {
                        !found.iter().any(|det: &Detection| {
                            let c = det.corners.iter().copied().sum::<Vec2>() / 4.0;
                            c.x >= b[0] as f32
                                && c.y >= b[1] as f32
                                && c.x < b[2] as f32
                                && c.y < b[3] as f32
                        })
                    });
                    let cells = (cfg.grid.rows.max(cfg.grid.cols) + 2) as u32;
                    for &[x0, y0, x1, y1] in blobs.iter() {
                        // The blob with a margin of one cell and two pixels (its quiet zone and
                        // the edge beyond), thresholded with a window as large as the marker:
                        // the local mean then lies between its black and its white.
                        let side = (x1 - x0).max(y1 - y0);
                        let pad = side / cells + 3;
                        let rx0 = x0.saturating_sub(pad);
                        let ry0 = y0.saturating_sub(pad);
                        let rx1 = (x1 + pad).min(w);
                        let ry1 = (y1 + pad).min(h);
                        crop_into(img, rx0, ry0, rx1 - rx0, ry1 - ry0, roi_img);
                        // Borders are followed only in the blob's box and a little beyond
                        // (`TRACE_SLACK_PX`), where its marker's border must lie; the margin is
                        // for the threshold's mean alone.
                        let k = TRACE_SLACK_PX;
                        let (tx0, ty0) =
                            (x0.saturating_sub(k).max(rx0), y0.saturating_sub(k).max(ry0));
                        let (tx1, ty1) = ((x1 + k).min(rx1), (y1 + k).min(ry1));
                        let rect = [tx0 - rx0, ty0 - ry0, tx1 - rx0, ty1 - ry0];
                        let roi_win = (side + 2 * pad) | 1;
                        let qs =
                            self.quads_in(&view(roi_img), 1, roi_win, Some(rect), roi, &mut times);
                        let origin = Vec2::new(tx0 as f32, ty0 as f32);
                        for q in &qs {
                            let c = q.corners.map(|p| p + origin);
                            let m = c.iter().copied().sum::<Vec2>() / 4.0;
                            if m.x < x0 as f32
                                || m.y < y0 as f32
                                || m.x >= x1 as f32
                                || m.y >= y1 as f32
                            {
                                continue;
                            }
                            if q.from_hull && !self.rough_rings_pass(img, &c, &prm, dec, &mut trace)
                            {
                                continue;
                            }
                            let c = (c, q.from_hull);
                            self.try_candidate(
                                img, c, 1, &prm, dec, &mut found, &mut times, &mut trace,
                            );
                        }
                        if let Some(tr) = trace.as_deref_mut() {
                            tr.windows.push([rx0, ry0, rx1, ry1]);
                        }
                    }
                }
            }
            times.small = t.elapsed();
        }

        // The merged-region search: dark regions holding white ones that gave no candidate,
        // thresholded again at full resolution with half the window (see `merged_regions`).
        if cfg.merged_search {
            let t = Instant::now();
            merged_regions(&main.contours, &quads, img, d, cfg, blobs);
            let win = threshold::window_size(w, h, 0.5 * cfg.threshold_window_frac);
            for &[x0, y0, x1, y1] in blobs.iter() {
                // The threshold's mean needs half a window beyond the traced box.
                let pad = win / 2 + 1;
                let (rx0, ry0) = (x0.saturating_sub(pad), y0.saturating_sub(pad));
                let (rx1, ry1) = ((x1 + pad).min(w), (y1 + pad).min(h));
                crop_into(img, rx0, ry0, rx1 - rx0, ry1 - ry0, roi_img);
                let rect = [x0 - rx0, y0 - ry0, x1 - rx0, y1 - ry0];
                let qs = self.quads_in(&view(roi_img), 1, win, Some(rect), roi, &mut times);
                let origin = Vec2::new(x0 as f32, y0 as f32);
                for q in &qs {
                    let c = q.corners.map(|p| p + origin);
                    let m = c.iter().copied().sum::<Vec2>() / 4.0;
                    // A marker already read needs no second reading.
                    if found.iter().any(|det| inside_convex(m, &det.corners)) {
                        continue;
                    }
                    // Every candidate here is first tried on its rough rings: a finer threshold
                    // of clutter makes many quads, and refining costs several times as much.
                    if !self.rough_rings_pass(img, &c, &prm, dec, &mut trace) {
                        continue;
                    }
                    let c = (c, q.from_hull);
                    self.try_candidate(img, c, 1, &prm, dec, &mut found, &mut times, &mut trace);
                }
                if let Some(tr) = trace.as_deref_mut() {
                    tr.windows.push([rx0, ry0, rx1, ry1]);
                }
            }
            times.small += t.elapsed();
        }

        // 8. Merge.
        let t = Instant::now();
        let out = merge::merge_detections(found, cfg.merge_frac);
        times.merge = t.elapsed();
        times.total = t_all.elapsed();
        (out, times)
    }

    /// Threshold, contours and quad candidates of one search image at decimation `d`; borders
    /// followed only within `trace_rect` (`[x0, y0, x1, y1)` of `search`) when given, and the
    /// quads' corners then relative to its corner.
    fn quads_in(
        &self,
        search: &GrayView<'_>,
        d: u32,
        win: u32,
        trace_rect: Option<[u32; 4]>,
        b: &mut PassBuffers,
        times: &mut StageTimes,
    ) -> Vec<quad::Quad> {
        let cfg = &self.cfg;
        let t = Instant::now();
        threshold::adaptive_threshold_dark_into(
            search,
            win,
            cfg.threshold_offset,
            cfg.threshold_dark_level,
            cfg.threshold_min_std,
            &mut b.threshold,
            &mut b.binary,
        );
        if cfg.canny {
            b.binary = contours::canny_edges(&b.binary);
        }
        times.threshold += t.elapsed();

        let t = Instant::now();
        if let Some([tx0, ty0, tx1, ty1]) = trace_rect {
            crop_into(&b.binary, tx0, ty0, tx1 - tx0, ty1 - ty0, &mut b.traced);
            contours::find_contours_into(&b.traced, &mut b.contours);
        } else {
            contours::find_contours_into(&b.binary, &mut b.contours);
        }
        times.contours += t.elapsed();

        let t = Instant::now();
        let df = d as f32;
        let grid = cfg.grid;
        let (sw, sh) = (search.width() as f32, search.height() as f32);
        let lim = quad::QuadLimits {
            min_side: cfg.min_cell_px * (grid.rows.min(grid.cols) + 2) as f32 / df,
            max_area: cfg.max_area_frac * sw * sh,
            max_side_ratio: cfg.max_side_ratio,
            min_children: cfg.min_children,
            children_min_cell_px: cfg.children_min_cell_px,
            cells: (grid.rows.max(grid.cols) + 2) as f32,
            epsilon_frac: cfg.polygon_epsilon_frac,
            child_depth: if cfg.canny { 2 } else { 1 },
            hull_min_fill: cfg.quad_hull_fill,
        };
        let mut quads = quad::quad_candidates(&b.contours, &lim);
        if trace_rect.is_some() {
            // A region reaching the traced rectangle's edge goes on beyond it: the cut made its
            // straight side, and a marker's border, inside the rectangle with its quiet zone
            // around it, never reaches the edge.
            let set = &b.contours;
            quads.retain(|q| !reaches_edge(set.points_of(q.contour), set.width, set.height));
        }
        times.quads += t.elapsed();
        times.candidates += quads.len();
        quads
    }

    /// Whether a rough quad's quiet-zone ring is clearly lighter than its border ring, the first
    /// test of decoding, made before the quad is refined: a hull quad ([`quad::hull_quad`]) of
    /// clutter usually fails it, and refining costs several times as much. A quad that fails is
    /// traced with its rough corners.
    fn rough_rings_pass(
        &self,
        img: &GrayView<'_>,
        rough: &[Vec2; 4],
        prm: &decode::DecodeParams,
        dec: &mut decode::DecodeScratch,
        trace: &mut Option<&mut Trace>,
    ) -> bool {
        let grid = self.cfg.grid;
        let pass = rough.iter().all(|p| p.is_finite())
            && quad::is_convex(rough)
            && [grid, grid.transposed()].iter().any(|g| {
                Homography::from_rect_to_quad((g.cols + 2) as f64, (g.rows + 2) as f64, rough)
                    .is_some_and(|h| decode::rings_pass(img, &h, *g, prm, dec))
            });
        if !pass {
            if let Some(tr) = trace.as_deref_mut() {
                tr.candidates.push(Candidate {
                    rough: *rough,
                    refined: *rough,
                    outcome: Err(Reject::LowContrast),
                });
            }
        }
        pass
    }

    /// Refines one rough quad (full-resolution coordinates, from a search at decimation `d`;
    /// whether it is a hull quad), decodes it, and keeps what it gives.
    #[allow(clippy::too_many_arguments)]
    fn try_candidate(
        &self,
        img: &GrayView<'_>,
        (rough, from_hull): ([Vec2; 4], bool),
        d: u32,
        prm: &decode::DecodeParams,
        dec: &mut decode::DecodeScratch,
        found: &mut Vec<Detection>,
        times: &mut StageTimes,
        trace: &mut Option<&mut Trace>,
    ) {
        let cfg = &self.cfg;
        let grid = cfg.grid;
        let df = d as f32;
        let t = Instant::now();
        let max_cells = (grid.rows.max(grid.cols) + 2) as f32;
        let side = (0..4)
            .map(|i| rough[i].distance(rough[(i + 1) % 4]))
            .sum::<f32>()
            / 4.0;
        let mut refined = rough;
        // First pass: far enough to cover the decimated contour's error, not much further
        // (and never as far as the border's inner edge: a fraction of the cell measured across
        // each side, which a steep tilt makes much smaller than along it); second pass: close in.
        let passes = [
            (cfg.refine_search_cells, df + 1.0, 2.0 * df + 2.0),
            (0.3, 1.0, 3.0),
        ];
        for &(cells_frac, min_px, max_px) in passes.iter().take(cfg.refine_passes.clamp(1, 2)) {
            let rp = refine::RefineParams {
                search_cells: cells_frac,
                min_px,
                max_px,
                cells: max_cells,
                // About one profile per pixel of the side's middle, at most refine_samples.
                samples: cfg
                    .refine_samples
                    .min((0.8 * side).round().max(8.0) as usize),
                min_inliers: cfg.refine_min_inliers,
                estimator: cfg.refine_edge,
            };
            refined = refine::refine_corners(img, &refined, &rp);
        }
        times.refine += t.elapsed();

        let t = Instant::now();
        let mut outcome = read_quad(img, &refined, grid, prm, dec);
        let blur = dec.last_reached_blur();
        // A marker whose cells are all but readable (the rings right, some cell unsure) with
        // corners a fraction of a cell off, which motion blur does to the edges: the sides are
        // moved to where the rings are clearest and the cells read again.
        // Not for hull quads: a dark clutter rectangle with a light bar across it is one, and
        // moved until the bar's cells are clear it reads (tests/detect_negatives.rs, seed 1002).
        if cfg.reregister
            && !from_hull
            && matches!(outcome, Err(Reject::LowMargin | Reject::Uncertain))
        {
            let moved = reregister(img, &refined, grid, prm);
            if moved != refined {
                if let Ok(d) = read_quad(img, &moved, grid, prm, dec) {
                    refined = moved;
                    outcome = Ok(d);
                }
            }
            // Only where the cells look blurred: a sharp door with two papers on it is a 4×4
            // "marker" once shrunk onto them (realphotos2, cam_2_frame_1000).
            if cfg.unstretch && outcome.is_err() && blur >= UNSTRETCH_MIN_BLUR {
                if let Some((q, d)) = unstretch(img, &refined, grid, prm, dec) {
                    refined = q;
                    outcome = Ok(d);
                }
            }
        }
        if cfg.motion_fit && !from_hull && blur >= UNSTRETCH_MIN_BLUR {
            if let Some((q, o)) = motion::retry(img, &refined, grid, prm, dec, &outcome) {
                (refined, outcome) = (q, o);
            }
        }
        times.decode += t.elapsed();
        if let Ok(det) = &outcome {
            found.push(det.clone());
        }
        if let Some(tr) = trace.as_deref_mut() {
            tr.candidates.push(Candidate {
                rough,
                refined,
                outcome,
            });
        }
    }
}

/// The quad with each side moved along its normal to where [`decode::ring_score`] is highest:
/// coordinate ascent over the four sides' offsets, in steps of a quarter, an eighth and a
/// sixteenth of a cell, each side at most half a cell from where it was.
fn reregister(
    img: &GrayView<'_>,
    q: &[Vec2; 4],
    grid: GridSize,
    prm: &decode::DecodeParams,
) -> [Vec2; 4] {
    let cell = cell_px(q, grid);
    let corners = |off: &[f32; 4]| moved_sides(q, off);
    let score = |c: &[Vec2; 4]| {
        let Some(h) =
            Homography::from_rect_to_quad((grid.cols + 2) as f64, (grid.rows + 2) as f64, c)
        else {
            return f32::NEG_INFINITY;
        };
        decode::ring_score(img, &h, grid, prm)
    };
    let mut off = [0f32; 4];
    let mut best = score(q);
    // The ascent steps back onto offsets it has scored (the way it came): scored once.
    let mut seen: Vec<([f32; 4], f32)> = Vec::new();
    let mut score_at = |o: &[f32; 4]| {
        if let Some(&(_, s)) = seen.iter().find(|(k, _)| k == o) {
            return Some(s);
        }
        let s = score(&corners(o)?);
        seen.push((*o, s));
        Some(s)
    };
    for step in [0.25, 0.125, 0.0625] {
        let step = step * cell;
        loop {
            let mut moved = false;
            for i in 0..4 {
                for dir in [-1.0, 1.0] {
                    let mut o = off;
                    o[i] += dir * step;
                    if o[i].abs() > 0.5 * cell {
                        continue;
                    }
                    if let Some(s) = score_at(&o) {
                        if s > best {
                            (best, off, moved) = (s, o, true);
                            break;
                        }
                    }
                }
            }
            if !moved {
                break;
            }
        }
    }
    corners(&off).unwrap_or(*q)
}

/// The mean side of quad `q` over the cells across a `grid` marker (its border included): the
/// size of a cell in pixels.
fn cell_px(q: &[Vec2; 4], grid: GridSize) -> f32 {
    let cells = (grid.rows.max(grid.cols) + 2) as f32;
    (0..4).map(|i| q[i].distance(q[(i + 1) % 4])).sum::<f32>() / 4.0 / cells
}

/// Quad `q` with side i (corner i to corner i+1) moved by `off[i]` pixels along its outward
/// normal (clockwise quad, y down), its corners where neighbouring sides meet; `None` when two
/// sides are parallel or the result is not convex.
fn moved_sides(q: &[Vec2; 4], off: &[f32; 4]) -> Option<[Vec2; 4]> {
    let line = |i: usize| {
        let dir = (q[(i + 1) % 4] - q[i]).normalize_or_zero();
        refine::Line {
            point: q[i] + Vec2::new(dir.y, -dir.x) * off[i],
            dir,
        }
    };
    let mut out = [Vec2::ZERO; 4];
    for (i, o) in out.iter_mut().enumerate() {
        *o = line((i + 3) % 4).intersect(&line(i))?;
    }
    quad::is_convex(&out).then_some(out)
}

/// The least blur (Gaussian σ in cells, as [`decode::DecodeScratch::last_reached_blur`] reports
/// it) at which a rejected candidate is [`unstretch`]ed. At 0.35 the envelope's motion sweep
/// gains 7 (10×10) and 4 (6×6) of 220 frames; at 0.55, 1 and 1.
const UNSTRETCH_MIN_BLUR: f32 = 0.35;

/// Under a long motion streak the refined quad comes out stretched along the streak (each side
/// across it pushed out by the blurred edge), which the ring score does not see. The quad shrunk
/// by 0 to 3/8 of a cell across each pair of opposite sides (16 pairs) is read at each, and the
/// reading whose least certain cell is most certain is kept when it is accepted.
fn unstretch(
    img: &GrayView<'_>,
    q: &[Vec2; 4],
    grid: GridSize,
    prm: &decode::DecodeParams,
    dec: &mut decode::DecodeScratch,
) -> Option<([Vec2; 4], Detection)> {
    let cell = cell_px(q, grid);
    let shrunk = |a: f32, b: f32| moved_sides(q, &[-a * cell, -b * cell, -a * cell, -b * cell]);
    let steps = [0.0f32, 0.125, 0.25, 0.375];
    let mut best: Option<(f32, [Vec2; 4], Result<Detection, Reject>)> = None;
    for &a in &steps {
        for &b in &steps {
            if a == 0.0 && b == 0.0 {
                continue;
            }
            let Some(c) = shrunk(a, b) else { continue };
            let r = read_quad(img, &c, grid, prm, dec);
            let m = match &r {
                Ok(d) => d.margin,
                Err(_) => dec.last_reached_margin(),
            };
            if best.as_ref().is_none_or(|b| m > b.0) {
                best = Some((m, c, r));
            }
        }
    }
    let (_, c, r) = best?;
    r.ok().map(|d| (c, d))
}

/// How far beyond a small-marker blob's box (which already reaches a search pixel past the
/// decimated region) borders are followed in its window. The marker's own border is within it:
/// the decimated and the windowed thresholds place an edge a pixel or two apart. The window's
/// wider margin, its quiet zone and what lies beyond, serves the threshold's mean; its borders,
/// clutter cut by the window, cost time and never make the marker's quad. Quads reaching the
/// rectangle's edge are dropped (`quads_in`), so the slack must also leave the marker's border a
/// pixel clear of it. In `light_gate_sweep` (with this constant changed): at 1 px, and at 2 px
/// with the edge rule, one of the 300 markers of random bits is lost; at 2 px without the rule
/// and at 3 and 4 px with it, all 900 markers read as before.
const TRACE_SLACK_PX: u32 = 3;

/// Full-resolution boxes `[x0, y0, x1, y1)` around the dark regions of a decimated search whose
/// size is that of a marker too small for the decimated search to read: between the smallest
/// marker looked for and `small_max_cell_px` per cell.
fn small_blobs(
    set: &contours::ContourSet,
    img: &GrayView<'_>,
    d: u32,
    cfg: &DetectorConfig,
    out: &mut Vec<[u32; 4]>,
    hull: &mut blob::HullScratch,
) {
    let (w, h) = img.dimensions();
    out.clear();
    let df = d as f32;
    let g = cfg.grid;
    let lo = cfg.min_cell_px * (g.rows.min(g.cols) + 2) as f32 / df;
    let hi = cfg.small_max_cell_px * (g.rows.max(g.cols) + 2) as f32 / df;
    for i in set.outer() {
        let pts = set.points_of(i);
        if pts.is_empty() || (pts.len() as f32) < 2.0 * lo {
            continue;
        }
        // The area test below needs at least 0.3 of the bounding box, and the side from the area
        // at most `hi`: a box over 0.3·hi² in area fails one of them. Every eighth point gives
        // a box no larger than the whole one's, so most of the frame's large borders are ruled
        // out from an eighth of their points.
        let (sx0, sy0, sx1, sy1) = bounding_box(pts.iter().step_by(8));
        if 0.3 * ((sx1 - sx0 + 1) as f32) * ((sy1 - sy0 + 1) as f32) > hi * hi {
            continue;
        }
        let (x0, y0, x1, y1) = bounding_box(pts.iter());
        let (bw, bh) = ((x1 - x0 + 1) as f32, (y1 - y0 + 1) as f32);
        let (small, big) = (bw.min(bh), bw.max(bh));
        // A marker cut by the frame has no quiet zone to read. (The tests that need only the
        // bounding box come first: most borders fail one of them, and the area costs a pass.)
        let (sw, sh) = (set.width as i32, set.height as i32);
        if small < 0.5 * lo
            || big > cfg.max_side_ratio * small
            || x0 <= 1
            || y0 <= 1
            || x1 + 2 >= sw
            || y1 + 2 >= sh
        {
            continue;
        }
        // The side from the area, which a roll does not change (a bounding box grows by √2);
        // the polygon through the border's pixel centres loses about half a pixel all round.
        // And a marker at any angle covers at least half its bounding box (lines and slivers
        // cover much less; hence 0.3 for the polygon through the pixel centres).
        let area = polygon_area(pts);
        let side = (area + 0.5 * pts.len() as f32 + 1.0).sqrt();
        if side > hi || area < 0.3 * bw * bh {
            continue;
        }
        if cfg.small_require_light && !blob::light_inside(pts, img, d, y0, y1, hull) {
            continue;
        }
        // In full-resolution pixels, one search pixel of slack around.
        let to_full = |v: i32| (v.max(0) as u32) * d;
        out.push([
            to_full(x0 - 1),
            to_full(y0 - 1),
            (to_full(x1 + 2)).min(w),
            (to_full(y1 + 2)).min(h),
        ]);
    }
}

/// Fewest white regions directly inside a dark region for [`merged_regions`] to look into it:
/// a marker merged with its neighbour still holds its white cells, and clutter's dark shapes
/// with a single hole (a frame, a ring) are not worth a second threshold.
const MERGED_MIN_CHILDREN: usize = 2;

/// Largest bounding box of a region [`merged_regions`] looks into, as a fraction of the image's
/// area: a marker and the neighbour it merged with, not a shadow spread over half the frame.
const MERGED_MAX_BOX_FRAC: f32 = 0.1;

/// Full-resolution boxes `[x0, y0, x1, y1)` to search again for markers merged with a dark
/// neighbour. A region qualifies when it is an outer border of the search holding at least
/// [`MERGED_MIN_CHILDREN`] white regions (none over [`MERGED_MAX_HOLE_FRAC`] of their box) that
/// it rings, at least a marker's smallest side across, at most [`MERGED_MAX_BOX_FRAC`] of the
/// image, and no quad candidate. A marker's white cells lie
/// inside its data cells, so its border lies within a few cells of the box of those holes
/// ([`MERGED_MARGIN_CELLS`] of the holes' span over the data cells across): the box is that of
/// the region's holes so widened, cut to the region's own box (the border is part of the region).
fn merged_regions(
    set: &contours::ContourSet,
    quads: &[quad::Quad],
    img: &GrayView<'_>,
    d: u32,
    cfg: &DetectorConfig,
    out: &mut Vec<[u32; 4]>,
) {
    let (w, h) = img.dimensions();
    out.clear();
    let df = d as f32;
    let g = cfg.grid;
    let lo = cfg.min_cell_px.max(1.0) * (g.rows.min(g.cols) + 2) as f32 / df;
    let max_box = MERGED_MAX_BOX_FRAC * (set.width * set.height) as f32;
    // The regions that qualify, each with its box, the box of its holes and the largest hole's
    // area.
    let mut regions: Vec<(usize, [i32; 4], [i32; 4], f32)> = Vec::new();
    for i in set.outer() {
        if set.children[i] < MERGED_MIN_CHILDREN || quads.iter().any(|q| q.contour == i) {
            continue;
        }
        let pts = set.points_of(i);
        if (pts.len() as f32) < 2.8 * lo {
            continue;
        }
        // Every eighth point's box is no larger than the whole one's: most large regions are
        // ruled out from an eighth of their points (as in `small_blobs`).
        let (sx0, sy0, sx1, sy1) = bounding_box(pts.iter().step_by(8));
        if ((sx1 - sx0 + 1) * (sy1 - sy0 + 1)) as f32 > max_box {
            continue;
        }
        let (x0, y0, x1, y1) = bounding_box(pts.iter());
        let (bw, bh) = ((x1 - x0 + 1) as f32, (y1 - y0 + 1) as f32);
        if bw.max(bh) < lo || bw * bh > max_box {
            continue;
        }
        regions.push((
            i,
            [x0, y0, x1, y1],
            [i32::MAX, i32::MAX, i32::MIN, i32::MIN],
            0.0,
        ));
    }
    if regions.is_empty() {
        return;
    }
    for c in &set.contours {
        let Some(p) = c.parent else { continue };
        if c.border_type != contours::BorderType::Hole {
            continue;
        }
        // `regions` is in contour order.
        let Ok(k) = regions.binary_search_by_key(&p, |r| r.0) else {
            continue;
        };
        let r = &mut regions[k];
        let (x0, y0, x1, y1) = bounding_box(c.points.iter());
        let u = &mut r.2;
        *u = [u[0].min(x0), u[1].min(y0), u[2].max(x1), u[3].max(y1)];
        r.3 = r.3.max(polygon_area(&c.points));
    }
    let n = g.rows.min(g.cols).max(1) as f32;
    let to_full = |v: i32| (v.max(0) as u32) * d;
    for (i, b, u, largest) in regions {
        if u[0] > u[2] {
            continue;
        }
        // A marker's white is split into cells by its black ones; one light shape covering
        // most of the holes' box is a dark shape holding a light one.
        let union_area = ((u[2] - u[0] + 1) * (u[3] - u[1] + 1)) as f32;
        if largest > MERGED_MAX_HOLE_FRAC * union_area {
            continue;
        }
        // A marker's holes are ringed by its border: the middle of each side of their box lies
        // within the region's outline (at any roll: the box's sides touch the holes, and the
        // data cells between them are the region's or holes). Clutter's holes, strewn over a
        // stringy region, mostly are not.
        let pts = set.points_of(i);
        let (mx, my) = ((u[0] + u[2]) / 2, (u[1] + u[3]) / 2);
        let probes = [(mx, u[1]), (u[2], my), (mx, u[3]), (u[0], my)];
        if !probes.iter().all(|&(x, y)| inside_outline(pts, x, y)) {
            continue;
        }
        let span = (u[2] - u[0] + 1).max(u[3] - u[1] + 1) as f32;
        let m = (MERGED_MARGIN_CELLS * span / n).ceil() as i32 + 1;
        let slack = 1 + (TRACE_SLACK_PX / d) as i32;
        let x0 = (u[0] - m).max(b[0] - slack);
        let y0 = (u[1] - m).max(b[1] - slack);
        let x1 = (u[2] + m).min(b[2] + slack);
        let y1 = (u[3] + m).min(b[3] + slack);
        out.push([
            to_full(x0),
            to_full(y0),
            to_full(x1 + 1).min(w),
            to_full(y1 + 1).min(h),
        ]);
    }
}

/// Largest share of the box of a merged region's holes that one hole may cover
/// ([`merged_regions`]).
const MERGED_MAX_HOLE_FRAC: f32 = 0.5;

/// How far beyond the box of a merged region's holes its marker's border may lie, in the
/// holes' span over the data cells across ([`merged_regions`]): two cells (the border and the
/// first data cell, when it is dark) and one of slack.
const MERGED_MARGIN_CELLS: f32 = 3.0;

/// Whether pixel `(x, y)` lies inside or on the closed border `pts` (crossing number of a ray
/// through the pixel's centre, the border's own pixels counted inside).
fn inside_outline(pts: &[imageproc::point::Point<i32>], x: i32, y: i32) -> bool {
    let Some(last) = pts.last() else {
        return false;
    };
    let (px, py) = (x as f32 + 0.5, y as f32 + 0.5);
    let mut inside = false;
    let mut prev = last;
    for p in pts {
        if p.x == x && p.y == y {
            return true;
        }
        let (x0, y0, x1, y1) = (
            prev.x as f32 + 0.5,
            prev.y as f32 + 0.5,
            p.x as f32 + 0.5,
            p.y as f32 + 0.5,
        );
        if (y0 > py) != (y1 > py) && px < x0 + (py - y0) * (x1 - x0) / (y1 - y0) {
            inside = !inside;
        }
        prev = p;
    }
    inside
}

/// Whether point `p` lies inside the convex quad `q` (either winding).
fn inside_convex(p: Vec2, q: &[Vec2; 4]) -> bool {
    let side = |i: usize| (q[(i + 1) % 4] - q[i]).perp_dot(p - q[i]);
    let s: [f32; 4] = std::array::from_fn(side);
    s.iter().all(|&v| v >= 0.0) || s.iter().all(|&v| v <= 0.0)
}

/// Whether a border has a pixel in the outermost row or column of a `w × h` image.
fn reaches_edge(pts: &[imageproc::point::Point<i32>], w: usize, h: usize) -> bool {
    let (w, h) = (w as i32, h as i32);
    pts.iter()
        .any(|p| p.x == 0 || p.y == 0 || p.x == w - 1 || p.y == h - 1)
}

/// Smallest and largest x and y of the points, `(x0, y0, x1, y1)`.
fn bounding_box<'a>(
    pts: impl Iterator<Item = &'a imageproc::point::Point<i32>>,
) -> (i32, i32, i32, i32) {
    pts.fold(
        (i32::MAX, i32::MAX, i32::MIN, i32::MIN),
        |(x0, y0, x1, y1), p| (x0.min(p.x), y0.min(p.y), x1.max(p.x), y1.max(p.y)),
    )
}

/// Area enclosed by a closed chain of pixel positions (shoelace).
fn polygon_area(pts: &[imageproc::point::Point<i32>]) -> f32 {
    let cross = |p: &imageproc::point::Point<i32>, q: &imageproc::point::Point<i32>| {
        p.x as i64 * q.y as i64 - q.x as i64 * p.y as i64
    };
    let (Some(first), Some(last)) = (pts.first(), pts.last()) else {
        return 0.0;
    };
    // Consecutive pairs, then the closing one (no `% n` on every point).
    let a = pts.windows(2).map(|w| cross(&w[0], &w[1])).sum::<i64>() + cross(last, first);
    (a.abs() as f32) / 2.0
}

/// Copies the `cw × ch` window at `(x0, y0)` of `src` into `dst` (resized as needed).
fn crop_into<C: Pixels>(
    src: &ImageBuffer<Luma<u8>, C>,
    x0: u32,
    y0: u32,
    cw: u32,
    ch: u32,
    dst: &mut GrayImage,
) {
    if dst.dimensions() != (cw, ch) {
        *dst = GrayImage::new(cw, ch);
    }
    let sw = src.width() as usize;
    let s = src.as_raw();
    let (x0, cw) = (x0 as usize, cw as usize);
    for (r, row) in dst.chunks_exact_mut(cw.max(1)).enumerate() {
        let from = (y0 as usize + r) * sw + x0;
        row.copy_from_slice(&s[from..from + cw]);
    }
}

/// Decodes a refined clockwise quad, trying both orientations of a non-square grid, and starts
/// the result from the corner nearest the image's top-left.
pub fn read_quad<C: Pixels>(
    img: &ImageBuffer<Luma<u8>, C>,
    q: &[Vec2; 4],
    grid: GridSize,
    prm: &decode::DecodeParams,
    s: &mut decode::DecodeScratch,
) -> Result<Detection, Reject> {
    if q.iter().any(|p| !p.is_finite()) || !quad::is_convex(q) {
        return Err(Reject::Degenerate);
    }
    let orientations: &[GridSize] = if grid.rows == grid.cols {
        &[grid][..]
    } else {
        &[grid, grid.transposed()][..]
    };
    let mut best: Result<decode::Decoded, Reject> = Err(Reject::Degenerate);
    for &g in orientations {
        let Some(h) = Homography::from_rect_to_quad((g.cols + 2) as f64, (g.rows + 2) as f64, q)
        else {
            continue;
        };
        let r = decode::decode(img, &h, g, prm, s);
        best = match (best, r) {
            (Ok(a), Ok(b)) => Ok(if b.margin > a.margin { b } else { a }),
            (Ok(a), Err(_)) => Ok(a),
            (Err(_), r) => r,
        };
    }
    let dec = best?;
    let det = Detection::new(*q, dec.bits, dec.margin, dec.contrast);
    let k = (0..4)
        .min_by(|&i, &j| (q[i].x + q[i].y).total_cmp(&(q[j].x + q[j].y)))
        .unwrap_or(0);
    Ok(det.rotated_to_print(k as u8))
}

#[cfg(test)]
mod tests;

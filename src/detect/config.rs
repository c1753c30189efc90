//! Every parameter of the detector in one place, with the defaults the tests were run with.
//!
//! Sizes are fractions of the image (or of the marker's cell) rather than pixels, so that one
//! configuration serves a 320×240 thumbnail and a 960×720 Tello frame alike.

use super::refine::EdgeEstimator;
use crate::grid::GridSize;

/// How markers too small for the decimated search are looked for (nothing to do when the frame
/// is searched at full resolution anyway).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SmallSearch {
    /// Not at all.
    Off,
    /// A full-resolution pass over the whole frame when the decimated one finds nothing.
    Fallback,
    /// A full-resolution pass over the whole frame, always (two scales).
    Full,
    /// Full-resolution passes over windows around the dark regions of the decimated search that
    /// are the size of a small marker.
    Windows,
}

/// All detector parameters. `Default` is the configuration every test and benchmark uses.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct DetectorConfig {
    /// Data cells of the markers to read (the black border is not counted). Default 10×10.
    pub grid: GridSize,

    /// Stage 1. Quad search runs on an image shrunk by this integer factor (box average);
    /// decoding and corner refinement always use the full image. `1` searches at full
    /// resolution; `0` (the default) chooses: full resolution for frames of at most
    /// `full_res_max_px` pixels, 2 above (4× fewer pixels to threshold and trace; the small-marker
    /// search finds what decimation hides).
    pub decimate: u32,
    /// With `decimate = 0`, frames of at most this many pixels are searched at full resolution.
    /// Default 350 000 (640×480 and smaller): such a frame costs no more at full resolution than
    /// a decimated 1280×960 one, and at full resolution nothing is lost to decimation.
    pub full_res_max_px: u32,
    /// How markers too small for the decimated search are found. Default `windows`.
    pub small_search: SmallSearch,
    /// Markers under this many full-resolution pixels per cell are looked for again by the
    /// small-marker search. Default 4.
    pub small_max_cell_px: f32,
    /// Skip, in the small-marker search, dark regions with nothing light well inside their
    /// outline at full resolution: plain dark shapes, never a marker, whose white cells stay
    /// light enough at 2 px per cell and blur σ ≤ 1 px (`blob.rs`). Default true.
    pub small_require_light: bool,
    /// Look again, at full resolution and with half the threshold window, inside each dark
    /// region of the search that holds white regions yet gave no candidate: a marker whose
    /// border merged with a dark neighbour (a stand, a touching tag, a dark background across a
    /// quiet zone thinner than the window or than the decimation) is such a region, and the
    /// finer threshold separates it. Default true.
    pub merged_search: bool,

    /// Stage 2. Side of the adaptive-threshold window as a fraction of the shorter image side
    /// (at the search resolution), rounded to an odd number of pixels, at least 3. Default 0.04
    /// (15 px of the 360-line search image of a decimated 720-line frame, 29 px at full size).
    pub threshold_window_frac: f32,
    /// A pixel is foreground (dark) when it is this many grey levels below its local mean.
    /// Default 10 (weak clutter edges make no foreground; even a dark frame's marker, white at 60,
    /// is 25+ levels below its local mean near its edges).
    pub threshold_offset: f32,
    /// Where a window's mean is below this grey level, the offset is `threshold_offset × mean /
    /// threshold_dark_level` (0 = never): on a dim card or in a shadow the whole marker spans
    /// less than `threshold_offset` (a card whose white is 15 on a wall of 240), and the sensor's
    /// noise there is lower too. Default 48.
    pub threshold_dark_level: f32,
    /// Minimum local contrast: pixels whose window standard deviation is below this (grey levels)
    /// are never foreground, so flat noisy areas do not break into speckles. Default 5.
    pub threshold_min_std: f32,
    /// Run the paper's Canny step on the binary image before tracing contours (for comparison
    /// only: it is slower and not needed). Default `false`.
    pub canny: bool,

    /// Stage 4. Douglas–Peucker tolerance as a fraction of the contour's perimeter. Default 0.03.
    pub polygon_epsilon_frac: f32,
    /// Smallest accepted quad side in full-resolution pixels per cell (border included, so a
    /// 6×6 marker of side `8·min_cell_px`). Default 1.0: below one pixel per cell no cell can be
    /// read at all, and anything larger than that may be a marker.
    pub min_cell_px: f32,
    /// Largest accepted quad area as a fraction of the image area. Default 0.95.
    pub max_area_frac: f32,
    /// Largest accepted ratio of the longest to the shortest quad side. Default 4
    /// (a square marker tilted by 70° or a 4×16 marker seen head-on).
    pub max_side_ratio: f32,
    /// Minimum number of hole contours (white regions) directly inside a candidate. Default 1.
    pub min_children: usize,
    /// A border holding white regions that Douglas–Peucker cannot reduce to a quad (a notch where
    /// a white cell touches the border, a border broken by the threshold) is still a candidate
    /// when the largest quad on its convex hull covers this fraction of the hull's area
    /// (0 = never).
    pub quad_hull_fill: f32,
    /// Candidates with fewer search-image pixels per cell than this need no hole: the white
    /// cells of a small blurred marker merge with the dark ones. Default 3.
    pub children_min_cell_px: f32,

    /// Stage 5. Edge points are searched along each side's normal up to this fraction of a cell
    /// on either side of the first estimate. Default 0.6.
    pub refine_search_cells: f32,
    /// How each profile across a side locates the edge. Default `gradient`.
    pub refine_edge: EdgeEstimator,
    /// Refinement passes: 1, or 2 to re-search close to the first pass's lines. Default 2: the
    /// second, narrow search (0.3 cell) keeps the neighbouring edges of a small marker out of
    /// the profile (real photos 263 → 265 of 274 read, two more of the small tags), for about
    /// 40 % more refinement time.
    pub refine_passes: usize,
    /// Edge points sampled per side (spread over its middle 80 %). Default 24.
    pub refine_samples: usize,
    /// Minimum fraction of a side's samples that must show an edge for the refinement to be
    /// used (otherwise the unrefined corners stay). Default 0.5.
    pub refine_min_inliers: f32,

    /// A candidate whose cells are all but readable (rejected `LowMargin` or `Uncertain`) gets a
    /// second look: its sides are moved along their normals to where the border ring is darkest
    /// and the quiet ring lightest (`mod.rs`, `reregister`), and its cells are read again.
    /// Motion blur widens the edges beyond what the refinement searches, leaving the corners a
    /// fraction of a cell off. Default true.
    pub reregister: bool,
    /// A candidate still rejected after that, whose cells look blurred (the deblurring chose at
    /// least 0.35 cell), is read again shrunk by 0 to 3/8 of a cell across each pair of opposite
    /// sides (`mod.rs`, `unstretch`): under a long motion streak the refined quad comes out
    /// stretched along the streak, which the ring score does not see. Envelope motion 12 px
    /// 0.70 → 0.85 (10×10), 14 px 0.25 → 0.40 (6×6); the range sweep's 20 cm marker on the
    /// wall and the sheet read to 8.2 and 8.5 m instead of 7.9 and 7.2. Default true.
    pub unstretch: bool,
    /// A blurred candidate (the deblurring chose at least 0.35 cell) that is still rejected, or
    /// read, is registered again under a motion streak (`motion.rs`): the four sides, the
    /// streak's length and its direction that best explain the pixels with a grey level per
    /// cell. Edge refinement leaves the sides across a streak of over a cell up to a quarter of
    /// the streak too far out; this model puts them back. A read keeps its bits (it only moves
    /// when the new corners read the same). Only on cells of 6 px or more where a first, coarse
    /// look finds a streak of 1.25 cells or more. Default true: envelope 6×6 motion 10–16 px
    /// 0.90/0.65/0.40/0.10 → 0.95/1.00/0.80/0.20, the real photos' readings unchanged for
    /// 0.9–2.2 % more detection instructions (docs/detection.md, Decisions).
    pub motion_fit: bool,

    /// Stage 7. Half-width of the averaged patch at each cell centre, as a fraction of the cell.
    /// Default 0.25 (the middle half of each cell, away from blurred edges).
    pub patch_half_cells: f32,
    /// Sample points per patch side (the patch mean uses `n×n` bilinear samples). Default 3.
    pub patch_samples: usize,
    /// Minimum difference between the brightest and darkest cell means, in grey levels.
    /// Default 10: a dim card's white at 15 over black ink still reads; whether the cells are
    /// certain is the forward model's test (`min_certainty`, `certainty_z`), which weighs the
    /// contrast against the residual noise.
    pub min_contrast: f32,
    /// Minimum worst-cell margin (distance of the least certain cell from the threshold, as a
    /// fraction of half the contrast) for a detection to be reported. Default 0.3: with the
    /// forward-model certainty below it leaves no wrong read among 747 misreadings made by
    /// displacing the corners of real and rendered markers (0.25 leaves 2).
    pub min_margin: f32,
    /// Require a white quiet zone just outside the black border (the marker format has ≥ 1 cell).
    /// It stops dark rectangles such as a television from being read. Default `true`.
    pub require_quiet_zone: bool,
    /// Fraction of the quiet-zone cells that must read light; the rest (the darkest) may be
    /// anything and are left out of the light level's fit. Default 0.9: a marker at the edge of
    /// a box, or with a shadow across its white ring, keeps most of the ring; a television's
    /// surroundings are dark all round.
    pub quiet_min_light: f32,
    /// The rarer colour among the data cells must have at least this many cells: a plain dark
    /// rectangle (all black) or a picture frame (all white) is not a marker. Default 1.
    pub min_minority_cells: usize,
    /// Blurs (Gaussian σ in cells, border cells' width) whose mixing of neighbouring cells is
    /// tried undone before the cells are read; the one that makes the border and quiet-zone cells
    /// most uniform wins, `0` meaning "as sampled".
    pub deblur_sigmas: Vec<f32>,
    /// A reading is reported only when every data cell's certainty under the forward model (the
    /// reading blurred by a fitted 3×3 kernel, shaded and fitted to the sampled cells;
    /// `decode/certainty.rs`, `explain`) reaches this: 1 when the cells say nothing against the reading,
    /// 0 when the other colour of that cell would fit them as well. Default 0.3.
    pub min_certainty: f32,
    /// ... and this many times the spread that the fit's residual noise gives that certainty.
    /// Default 1.
    pub certainty_z: f32,
    /// A reading whose cells are at least 4 px is reported only when no data cell's middle (the
    /// patch's samples) spans more than this fraction of the marker's contrast: a marker's cell
    /// is one grey there, while a dark square holding a small card or a light shape whose edges
    /// do not follow the grid is not (`decode/mod.rs`, `untextured`). The largest spread of a
    /// correct reading on both photo sets is 0.83; a dark clutter square holding the range
    /// sweep's marker 1.36 and 1.28. Default 1 (0 = off).
    pub max_cell_spread: f32,

    /// Stage 8. Two detections are one marker when their corners are closer on average than this
    /// fraction of the smaller marker's mean side. Default 0.25.
    pub merge_frac: f32,
}

impl Default for DetectorConfig {
    fn default() -> Self {
        DetectorConfig {
            grid: GridSize::DEFAULT,
            decimate: 0,
            full_res_max_px: 350_000,
            small_search: SmallSearch::Windows,
            small_max_cell_px: 4.0,
            small_require_light: true,
            merged_search: true,
            threshold_window_frac: 0.04,
            threshold_offset: 10.0,
            threshold_dark_level: 48.0,
            threshold_min_std: 5.0,
            canny: false,
            polygon_epsilon_frac: 0.03,
            min_cell_px: 1.0,
            max_area_frac: 0.95,
            max_side_ratio: 4.0,
            min_children: 1,
            quad_hull_fill: 0.9,
            children_min_cell_px: 3.0,
            refine_search_cells: 0.6,
            refine_edge: EdgeEstimator::Gradient,
            refine_passes: 2,
            refine_samples: 24,
            refine_min_inliers: 0.5,
            reregister: true,
            unstretch: true,
            motion_fit: true,
            patch_half_cells: 0.25,
            patch_samples: 3,
            min_contrast: 10.0,
            min_margin: 0.3,
            require_quiet_zone: true,
            quiet_min_light: 0.9,
            min_minority_cells: 1,
            deblur_sigmas: vec![0.0, 0.25, 0.35, 0.45, 0.55, 0.65],
            min_certainty: 0.3,
            certainty_z: 1.0,
            max_cell_spread: 1.0,
            merge_frac: 0.25,
        }
    }
}

/// Why a detector configuration file was refused.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ConfigError {
    /// The file is not TOML; the parser's message.
    #[error("not valid TOML: {0}")]
    Toml(String),
    /// A known setting with a value of the wrong type.
    #[error("'{key}': {message}")]
    Value {
        /// The setting.
        key: String,
        /// What is wrong with its value.
        message: String,
    },
    #[error(
        "unknown detector setting{} {}: the known ones are listed by `hopdrone detect --show-config`",
        if .0.len() == 1 { "" } else { "s" },
        .0.iter().map(|k| format!("'{k}'")).collect::<Vec<_>>().join(", ")
    )]
    /// Settings the detector does not know (a typo would otherwise be silently ignored).
    UnknownKeys(Vec<String>),
    /// Values that parse but cannot work together or at all (a negative size, say); says which.
    #[error("{0}")]
    Invalid(String),
}

impl DetectorConfig {
    /// Reads a configuration from TOML: any subset of the fields, the rest at their defaults.
    /// Unknown keys are an error that names every one of them (a misspelt setting must not be
    /// silently ignored), and so are values outside their range (see [`validate`](Self::validate)).
    pub fn from_toml(text: &str) -> Result<Self, ConfigError> {
        let table: toml::Table = text.parse().map_err(|e: toml::de::Error| {
            let line = e
                .span()
                .map(|r| text[..r.start.min(text.len())].lines().count().max(1));
            ConfigError::Toml(match line {
                Some(l) => format!("line {l}: {}", e.message()),
                None => e.message().to_string(),
            })
        })?;
        let known = toml::Table::try_from(DetectorConfig::default())
            .map_err(|e| ConfigError::Toml(e.to_string()))?;
        let unknown: Vec<String> = table
            .keys()
            .filter(|k| !known.contains_key(*k))
            .cloned()
            .collect();
        if !unknown.is_empty() {
            return Err(ConfigError::UnknownKeys(unknown));
        }
        let cfg: DetectorConfig = table.clone().try_into().map_err(|e: toml::de::Error| {
            // serde's message names the type, not the setting: find the setting that fails alone.
            let alone = |k: &String, v: &toml::Value| {
                let t = toml::Table::from_iter([(k.clone(), v.clone())]);
                t.try_into::<DetectorConfig>().is_err()
            };
            match table.iter().find(|(k, v)| alone(k, v)) {
                Some((k, _)) => ConfigError::Value {
                    key: k.clone(),
                    message: e.message().to_string(),
                },
                None => ConfigError::Toml(e.message().to_string()),
            }
        })?;
        cfg.validate()?;
        Ok(cfg)
    }

    /// The configuration as TOML, every field present (what `--show-config` prints; reading it
    /// back with [`from_toml`](Self::from_toml) gives the same configuration).
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }

    /// Checks that every field is in a range the detector can work with.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let bad = |m: String| Err(ConfigError::Invalid(m));
        if GridSize::new(self.grid.rows, self.grid.cols).is_err() {
            return bad(format!(
                "grid {} is not supported: rows and cols must be {} to {}",
                self.grid,
                GridSize::MIN_SIDE,
                GridSize::MAX_SIDE
            ));
        }
        let fields: [(&str, f32, f32, f32); 17] = [
            (
                "threshold_window_frac",
                self.threshold_window_frac,
                0.001,
                1.0,
            ),
            ("threshold_offset", self.threshold_offset, 0.0, 255.0),
            (
                "threshold_dark_level",
                self.threshold_dark_level,
                0.0,
                255.0,
            ),
            ("threshold_min_std", self.threshold_min_std, 0.0, 255.0),
            ("polygon_epsilon_frac", self.polygon_epsilon_frac, 0.0, 0.5),
            ("max_area_frac", self.max_area_frac, 0.0, 1.0),
            ("max_side_ratio", self.max_side_ratio, 1.0, 100.0),
            ("refine_search_cells", self.refine_search_cells, 0.0, 10.0),
            ("refine_min_inliers", self.refine_min_inliers, 0.0, 1.0),
            ("patch_half_cells", self.patch_half_cells, 0.0, 0.5),
            ("min_margin", self.min_margin, 0.0, 1.0),
            ("quiet_min_light", self.quiet_min_light, 0.0, 1.0),
            ("merge_frac", self.merge_frac, 0.0, 10.0),
            ("min_certainty", self.min_certainty, 0.0, 2.0),
            ("quad_hull_fill", self.quad_hull_fill, 0.0, 1.0),
            ("certainty_z", self.certainty_z, 0.0, 100.0),
            ("max_cell_spread", self.max_cell_spread, 0.0, 10.0),
        ];
        for (name, v, lo, hi) in fields {
            if !(v.is_finite() && (lo..=hi).contains(&v)) {
                return bad(format!("{name} must be {lo} to {hi} (got {v})"));
            }
        }
        if !(self.min_cell_px.is_finite() && (0.0..=1000.0).contains(&self.min_cell_px)) {
            return bad(format!(
                "min_cell_px must be 0 to 1000 (got {})",
                self.min_cell_px
            ));
        }
        if !(self.min_contrast.is_finite() && (0.0..=255.0).contains(&self.min_contrast)) {
            return bad(format!(
                "min_contrast must be 0 to 255 (got {})",
                self.min_contrast
            ));
        }
        if self.decimate > 16 {
            return bad(format!(
                "decimate must be 0 (automatic) to 16 (got {})",
                self.decimate
            ));
        }
        if !(1..=2).contains(&self.refine_passes) {
            return bad(format!(
                "refine_passes must be 1 or 2 (got {})",
                self.refine_passes
            ));
        }
        if !(2..=256).contains(&self.refine_samples) {
            return bad(format!(
                "refine_samples must be 2 to 256 (got {})",
                self.refine_samples
            ));
        }
        if self.deblur_sigmas.len() > 16
            || self
                .deblur_sigmas
                .iter()
                .any(|v| !(v.is_finite() && (0.0..=2.0).contains(v)))
        {
            return bad(format!(
                "deblur_sigmas must hold at most 16 blurs of 0 to 2 cells (got {:?})",
                self.deblur_sigmas
            ));
        }
        if !(1..=9).contains(&self.patch_samples) {
            return bad(format!(
                "patch_samples must be 1 to 9 (got {})",
                self.patch_samples
            ));
        }
        Ok(())
    }

    /// The default configuration for another grid size.
    pub fn for_grid(grid: GridSize) -> Self {
        DetectorConfig {
            grid,
            ..Default::default()
        }
    }

    /// The decimation factor actually used for an image of this size.
    pub fn effective_decimate(&self, width: u32, height: u32) -> u32 {
        let d = match self.decimate {
            0 if width as u64 * height as u64 <= self.full_res_max_px as u64 => 1,
            0 => 2,
            n => n,
        };
        if width.min(height) / d < 8 {
            1
        } else {
            d
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_images_are_not_decimated() {
        let c = DetectorConfig::default();
        assert_eq!(c.effective_decimate(960, 720), 2);
        assert_eq!(c.effective_decimate(4000, 3000), 2);
        assert_eq!(c.effective_decimate(640, 480), 1);
        assert_eq!(c.effective_decimate(200, 150), 1);
        let one = DetectorConfig {
            decimate: 1,
            ..Default::default()
        };
        assert_eq!(one.effective_decimate(960, 720), 1);
        let three = DetectorConfig {
            decimate: 3,
            ..Default::default()
        };
        assert_eq!(three.effective_decimate(960, 720), 3);
        assert_eq!(three.effective_decimate(30, 20), 1);
    }

    #[test]
    fn toml_names_every_unknown_key_and_checks_ranges() {
        let e = DetectorConfig::from_toml("decimate = 1\nthreshhold_offset = 3\nfoo = 2\n");
        assert_eq!(
            e,
            Err(ConfigError::UnknownKeys(vec![
                "foo".to_string(),
                "threshhold_offset".to_string()
            ]))
        );
        let msg = e.unwrap_err().to_string();
        assert!(
            msg.contains("'foo'") && msg.contains("'threshhold_offset'"),
            "{msg}"
        );
        assert!(matches!(
            DetectorConfig::from_toml("min_margin = 3.0"),
            Err(ConfigError::Invalid(_))
        ));
        assert!(matches!(
            DetectorConfig::from_toml("grid = { rows = 2, cols = 6 }"),
            Err(ConfigError::Invalid(_))
        ));
        for bad in [
            "deblur_sigmas = [0.0, -0.5]",
            "deblur_sigmas = [nan]",
            "deblur_sigmas = [3.0]",
        ] {
            assert!(
                matches!(DetectorConfig::from_toml(bad), Err(ConfigError::Invalid(_))),
                "{bad}"
            );
        }
        let e = DetectorConfig::from_toml("min_margin = 0.2\ndecimate = \"two\"");
        assert!(
            matches!(&e, Err(ConfigError::Value { key, .. }) if key == "decimate"),
            "{e:?}"
        );
        let e = DetectorConfig::from_toml("decimate = 1\nmin_margin =\n");
        assert!(
            matches!(&e, Err(ConfigError::Toml(m)) if m.starts_with("line 2")),
            "{e:?}"
        );
        let c = DetectorConfig::from_toml("grid = { rows = 6, cols = 6 }\ndecimate = 1").unwrap();
        assert_eq!((c.grid.rows, c.decimate), (6, 1));
        let d = DetectorConfig::default();
        assert_eq!(DetectorConfig::from_toml(&d.to_toml()), Ok(d));
    }

    #[test]
    fn config_round_trips_through_toml_with_defaults_filled() {
        let c: DetectorConfig = toml::from_str("decimate = 1\n").unwrap();
        assert_eq!(c.decimate, 1);
        assert_eq!(c.min_margin, DetectorConfig::default().min_margin);
    }
}

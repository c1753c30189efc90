//! Scoring a detector against real photographs with ground truth made by other detectors
//! (`testdata/realphotos/`: AprilTag 3 at decimate 1 and OpenCV ArUco, united by centre).
//!
//! The truth is `truth.json` (per photo: each marker's printed bits and outer corners), the grid
//! to read each photo with is `groups.txt`, and `truth.json`'s `codes` lists every valid code of
//! each family, so that a correct marker both reference detectors missed is not counted against
//! the reader. Everything here is plain data in, plain counts out: the test, `hopdrone experiment
//! photos` and the peer benchmark (`benches/peers/`) score their reads with the same functions.
//!
//! Rules (the same for every reader):
//! - A read *finds* a truth marker when its corners lie on the marker's (mean corner distance
//!   under a quarter of the side, for the best of the eight corner orderings) and its bits are
//!   the marker's printed bits in one of the four rotations.
//! - A read on a truth marker with other bits (in every rotation) is a *wrong read*, counted
//!   apart from misses and from false positives: a wrong code is worse than a miss. A second
//!   read of a found marker with its bits is a *duplicate*.
//! - A read on no truth marker is a false positive unless its bits (in some rotation) are a
//!   valid code of the photo's family (a real marker the references missed).
//! - Corner error: per corner, after the best of the eight orderings (the references' winding
//!   and first corner differ).
//! - Pixel convention: ours and AprilTag's put pixel (x, y)'s centre at (x + 0.5, y + 0.5);
//!   OpenCV puts it at (x, y). The ArUco families' truth comes from OpenCV, so their corners are
//!   shifted by +0.5 px on loading. (Measured: on the tag36h11 photos our corners are 0.19 px
//!   from the truth as given and 0.70 px after such a shift; on the ArUco photos 0.74 px as
//!   given and 0.32 px after it.)

use std::collections::{BTreeMap, HashSet};
use std::path::{Path, PathBuf};

use glam::Vec2;

use crate::grid::{BitGrid, GridSize};

/// Markers with at least this many pixels per cell (border included) are "small" below it.
pub const SMALL_PX_PER_CELL: f32 = 2.0;

/// One marker of the truth.
#[derive(Debug, Clone, PartialEq)]
pub struct TruthMarker {
    pub id: u32,
    /// Printed bits (row-major from the printed top-left, `true` = white).
    pub bits: BitGrid,
    /// Outer corners of the black border in our pixel convention, in the reference's order.
    pub corners: [Vec2; 4],
    /// Mean side in pixels.
    pub side_px: f32,
}

impl TruthMarker {
    /// Pixels per cell along a side, the black border included (side / (cells + 2)).
    pub fn px_per_cell(&self) -> f32 {
        self.side_px / (self.bits.cols().max(self.bits.rows()) + 2) as f32
    }

    /// True for markers under [`SMALL_PX_PER_CELL`].
    pub fn is_small(&self) -> bool {
        self.px_per_cell() < SMALL_PX_PER_CELL
    }
}

/// One photo: where it is, how to read it, and what is in it.
#[derive(Debug, Clone)]
pub struct Photo {
    /// Path relative to the set's folder (as in `groups.txt`).
    pub path: String,
    pub grid: GridSize,
    pub family: String,
    pub markers: Vec<TruthMarker>,
}

/// The photo set with its truth.
#[derive(Debug, Clone)]
pub struct PhotoSet {
    pub dir: PathBuf,
    pub photos: Vec<Photo>,
    /// Every valid code of each family in all four rotations, as bit strings.
    codes: BTreeMap<String, HashSet<String>>,
}

/// What a reader reported for one marker.
#[derive(Debug, Clone, PartialEq)]
pub struct Read {
    pub corners: [Vec2; 4],
    pub bits: BitGrid,
}

/// Outcome of one photo.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PhotoScore {
    /// Truth markers at ≥ [`SMALL_PX_PER_CELL`] and found among them.
    pub large: usize,
    pub large_found: usize,
    /// Truth markers under [`SMALL_PX_PER_CELL`] and found among them.
    pub small: usize,
    pub small_found: usize,
    /// Reads on a truth marker with other bits than its own (in every rotation).
    pub wrong_reads: usize,
    /// Reads on no truth marker whose bits are no valid code of the family.
    pub false_positives: usize,
    /// Further reads of a found marker, with its bits.
    pub duplicates: usize,
    /// Reads of a valid code where the truth has no marker (real markers both references missed).
    pub unlisted_valid: usize,
    /// Per-corner errors of the found markers, pixels.
    pub corner_errors: Vec<f32>,
    /// Index (in the photo's truth) of each marker not found.
    pub missed: Vec<usize>,
}

impl PhotoScore {
    pub fn truth(&self) -> usize {
        self.large + self.small
    }
    pub fn found(&self) -> usize {
        self.large_found + self.small_found
    }
    /// Adds another photo's counts to these.
    pub fn add(&mut self, o: &PhotoScore) {
        self.large += o.large;
        self.large_found += o.large_found;
        self.small += o.small;
        self.small_found += o.small_found;
        self.wrong_reads += o.wrong_reads;
        self.false_positives += o.false_positives;
        self.duplicates += o.duplicates;
        self.unlisted_valid += o.unlisted_valid;
        self.corner_errors.extend_from_slice(&o.corner_errors);
    }
    /// Median per-corner error, pixels (`None` without a found marker).
    pub fn median_corner_error(&self) -> Option<f32> {
        median(&self.corner_errors)
    }
}

/// Median of a list (`None` when empty).
pub fn median(v: &[f32]) -> Option<f32> {
    let mut s: Vec<f32> = v.iter().copied().filter(|x| x.is_finite()).collect();
    if s.is_empty() {
        return None;
    }
    s.sort_by(f32::total_cmp);
    let n = s.len();
    Some(if n % 2 == 1 {
        s[n / 2]
    } else {
        0.5 * (s[n / 2 - 1] + s[n / 2])
    })
}

#[derive(serde::Deserialize)]
struct JsonTruth {
    frames: BTreeMap<String, Vec<JsonMarker>>,
    family: BTreeMap<String, String>,
    codes: BTreeMap<String, Vec<String>>,
}

#[derive(serde::Deserialize)]
struct JsonMarker {
    id: u32,
    bits: String,
    rows: usize,
    cols: usize,
    corners: [[f32; 2]; 4],
    side_px: f32,
}

/// True for AprilTag's own families (`tag36h11`, `tag16h5`, …), whose truth corners are
/// AprilTag 3's: the photos where the corner error is held to AprilTag 3's corners.
pub fn apriltag_family(family: &str) -> bool {
    family.starts_with("tag")
}

/// Families whose truth corners come from OpenCV (pixel centres at integers).
fn opencv_convention(family: &str) -> bool {
    family.starts_with("aruco")
}

fn rotations(g: &BitGrid) -> [BitGrid; 4] {
    [g.rotated(0), g.rotated(1), g.rotated(2), g.rotated(3)]
}

impl PhotoSet {
    /// Loads `truth.json` and `groups.txt` from `dir`.
    pub fn load(dir: &Path) -> anyhow::Result<PhotoSet> {
        use anyhow::Context;
        let tpath = dir.join("truth.json");
        let text = std::fs::read_to_string(&tpath).with_context(|| {
            format!(
                "cannot read '{}': give the folder that holds truth.json and groups.txt",
                tpath.display()
            )
        })?;
        let truth: JsonTruth = serde_json::from_str(&text)
            .with_context(|| format!("'{}' is not the expected truth format", tpath.display()))?;
        let gpath = dir.join("groups.txt");
        let groups = std::fs::read_to_string(&gpath)
            .with_context(|| format!("cannot read '{}'", gpath.display()))?;
        let mut codes = BTreeMap::new();
        for (fam, list) in &truth.codes {
            let mut set = HashSet::new();
            for c in list {
                let n = (c.len() as f64).sqrt().round() as usize;
                let size = GridSize::new(n, n)
                    .with_context(|| format!("code '{c}' of {fam} is not a square grid"))?;
                let g = BitGrid::parse(size, c).with_context(|| format!("bad code '{c}'"))?;
                set.extend(rotations(&g).iter().map(BitGrid::to_bit_string));
            }
            codes.insert(fam.clone(), set);
        }
        let mut photos = Vec::new();
        for line in groups.lines().map(str::trim).filter(|l| !l.is_empty()) {
            let (grid, path) = line
                .split_once(char::is_whitespace)
                .with_context(|| format!("groups.txt line '{line}' is not 'GRID PATH'"))?;
            let grid: GridSize = grid
                .parse()
                .with_context(|| format!("groups.txt: bad grid in '{line}'"))?;
            let path = path.trim().to_string();
            let name = Path::new(&path)
                .file_name()
                .and_then(|n| n.to_str())
                .unwrap_or(&path)
                .to_string();
            let family = truth
                .family
                .get(&name)
                .with_context(|| format!("truth.json has no family for '{name}'"))?
                .clone();
            let shift = if opencv_convention(&family) { 0.5 } else { 0.0 };
            let mut markers = Vec::new();
            for m in truth.frames.get(&name).map(Vec::as_slice).unwrap_or(&[]) {
                let size = GridSize::new(m.rows, m.cols)
                    .with_context(|| format!("{name}: marker {} has a bad grid", m.id))?;
                let bits = BitGrid::parse(size, &m.bits)
                    .with_context(|| format!("{name}: marker {} has bad bits", m.id))?;
                markers.push(TruthMarker {
                    id: m.id,
                    bits,
                    corners: m.corners.map(|[x, y]| Vec2::new(x + shift, y + shift)),
                    side_px: m.side_px,
                });
            }
            photos.push(Photo {
                path,
                grid,
                family,
                markers,
            });
        }
        Ok(PhotoSet {
            dir: dir.to_path_buf(),
            photos,
            codes,
        })
    }

    /// True when `bits` (in some rotation) is a valid code of `family`.
    pub fn is_valid_code(&self, family: &str, bits: &BitGrid) -> bool {
        self.codes
            .get(family)
            .is_some_and(|set| set.contains(&bits.to_bit_string()))
    }

    /// The photo's full path.
    pub fn path_of(&self, p: &Photo) -> PathBuf {
        self.dir.join(&p.path)
    }

    /// Scores one photo's reads.
    pub fn score(&self, photo: &Photo, reads: &[Read]) -> PhotoScore {
        let mut s = PhotoScore::default();
        let mut used = vec![false; reads.len()];
        for (ti, t) in photo.markers.iter().enumerate() {
            let small = t.is_small();
            if small {
                s.small += 1;
            } else {
                s.large += 1;
            }
            let rots = rotations(&t.bits);
            let hit = reads.iter().enumerate().find_map(|(i, r)| {
                if used[i] || !rots.contains(&r.bits) {
                    return None;
                }
                let (mean, per) = corner_match(&r.corners, &t.corners);
                (mean < 0.25 * t.side_px).then_some((i, per))
            });
            match hit {
                Some((i, per)) => {
                    used[i] = true;
                    s.corner_errors.extend_from_slice(&per);
                    if small {
                        s.small_found += 1;
                    } else {
                        s.large_found += 1;
                    }
                }
                None => s.missed.push(ti),
            }
        }
        for (i, r) in reads.iter().enumerate() {
            if used[i] {
                continue;
            }
            let on = photo
                .markers
                .iter()
                .filter(|t| corner_match(&r.corners, &t.corners).0 < 0.25 * t.side_px)
                .min_by(|a, b| {
                    corner_match(&r.corners, &a.corners)
                        .0
                        .total_cmp(&corner_match(&r.corners, &b.corners).0)
                });
            match on {
                Some(t) if rotations(&t.bits).contains(&r.bits) => s.duplicates += 1,
                Some(_) => s.wrong_reads += 1,
                None if self.is_valid_code(&photo.family, &r.bits) => s.unlisted_valid += 1,
                None => s.false_positives += 1,
            }
        }
        s
    }
}

/// Mean corner distance and the per-corner distances for the best of the eight orderings
/// (four starting corners, both windings).
pub fn corner_match(a: &[Vec2; 4], b: &[Vec2; 4]) -> (f32, [f32; 4]) {
    let mut best = (f32::INFINITY, [f32::INFINITY; 4]);
    for rev in [false, true] {
        for k in 0..4 {
            let per: [f32; 4] = std::array::from_fn(|i| {
                let j = if rev { (k + 4 - i) % 4 } else { (k + i) % 4 };
                a[i].distance(b[j])
            });
            let mean = per.iter().sum::<f32>() / 4.0;
            if mean < best.0 {
                best = (mean, per);
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn corner_match_ignores_order_and_winding() {
        let a = [Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y];
        let b = [Vec2::Y, Vec2::ONE, Vec2::X, Vec2::ZERO];
        assert_eq!(corner_match(&a, &b).0, 0.0);
        let c = [Vec2::ONE, Vec2::Y, Vec2::ZERO, Vec2::X];
        assert_eq!(corner_match(&a, &c).0, 0.0);
        let d = a.map(|p| p + Vec2::new(0.3, 0.4));
        assert!((corner_match(&a, &d).0 - 0.5).abs() < 1e-6);
    }

    #[test]
    fn score_counts_wrong_reads_duplicates_and_false_positives_apart() {
        let size = GridSize::new(4, 4).expect("4x4");
        let bits = BitGrid::parse(size, "1000010000100001").expect("bits");
        let corners = [0.0f32, 1.0, 2.0, 3.0].map(|i| {
            let (s, c) = (i * std::f32::consts::FRAC_PI_2).sin_cos();
            Vec2::new(100.0 + 30.0 * c, 100.0 + 30.0 * s)
        });
        let valid = BitGrid::parse(size, "1100110000000000").expect("bits");
        let photo = Photo {
            path: "p.png".into(),
            grid: size,
            family: "tag16h5".into(),
            markers: vec![TruthMarker {
                id: 1,
                bits: bits.clone(),
                corners,
                side_px: 42.4,
            }],
        };
        let set = PhotoSet {
            dir: PathBuf::new(),
            photos: vec![photo.clone()],
            codes: [(
                "tag16h5".to_string(),
                [&bits, &valid]
                    .iter()
                    .flat_map(|g| rotations(g).map(|r| r.to_bit_string()))
                    .collect(),
            )]
            .into_iter()
            .collect(),
        };
        let read = |c: [Vec2; 4], b: &BitGrid| Read {
            corners: c,
            bits: b.clone(),
        };
        let away = corners.map(|c| c + Vec2::new(200.0, 0.0));
        let mut other = bits.clone();
        other.set(0, 1, true);
        let s = set.score(
            &photo,
            &[
                read(corners, &bits.rotated(1)),
                read(corners, &bits),
                read(corners, &other),
                read(away, &valid),
                read(away, &other),
            ],
        );
        assert_eq!(s.found(), 1);
        assert_eq!(
            (
                s.duplicates,
                s.wrong_reads,
                s.unlisted_valid,
                s.false_positives
            ),
            (1, 1, 1, 1)
        );
        // A wrong read alone leaves the marker missed.
        let s = set.score(&photo, &[read(corners, &other)]);
        assert_eq!((s.found(), s.wrong_reads, s.missed.len()), (0, 1, 1));
    }

    #[test]
    fn median_of_odd_even_and_empty() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), Some(2.5));
        assert_eq!(median(&[]), None);
    }
}

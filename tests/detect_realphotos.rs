//! The detector on real photographs, each set on its own, scored as `hopdrone experiment photos
//! DIR` scores them (`hopdrone::experiment::photos`), with the default configuration and the grid
//! `groups.txt` gives each photo:
//! - `testdata/realphotos/`: 25 photos from six public projects, 274 markers;
//! - `testdata/realphotos2/`: 34 photos from ten other public projects (low light, hard shadows,
//!   glare, webcams, small and oblique markers; ArUco 4×4/5×5/6×6, MIP 36h12, tag36h11, tag16h5),
//!   174 markers.
//!
//! Both sets' truth is AprilTag 3 (decimate 1) and OpenCV ArUco united by centre. On each set:
//! no false positive and no wrong read on any photo, the median corner error on the AprilTag
//! families' photos (whose truth corners are AprilTag 3's), and recall floors. The floors are
//! what the detector reaches now, set just under it (raised by part B of issue 21 as the
//! detector improves); the targets are printed beside the measured values.

use std::collections::{BTreeMap, HashSet};
use std::path::Path;

use hopdrone::detect::{Detector, DetectorConfig};
use hopdrone::experiment::photos::{apriltag_family, Photo, PhotoScore, PhotoSet, Read};

struct SetScore {
    set: PhotoSet,
    per_photo: Vec<PhotoScore>,
    total: PhotoScore,
    /// The photos of AprilTag's families (tag36h11, tag16h5) only.
    apriltag: PhotoScore,
}

fn score_set(name: &str) -> SetScore {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("testdata")
        .join(name);
    let set = PhotoSet::load(&dir)
        .unwrap_or_else(|e| panic!("testdata/{name} holds truth.json and groups.txt: {e:#}"));
    let mut per_photo = Vec::new();
    let (mut total, mut apriltag) = (PhotoScore::default(), PhotoScore::default());
    println!(
        "\n{name}: {:<58} {:>15} {:>5} {:>5} {:>5} {:>4} {:>7} {:>8}",
        "photo", "family", "truth", "found", "wrong", "fp", "unlist.", "med err"
    );
    for photo in &set.photos {
        let s = score_photo(&set, photo);
        println!(
            "{name}: {:<58} {:>15} {:>5} {:>5} {:>5} {:>4} {:>7} {:>8}",
            photo.path,
            photo.family,
            s.truth(),
            s.found(),
            s.wrong_reads,
            s.false_positives,
            s.unlisted_valid,
            s.median_corner_error()
                .map_or("-".into(), |e| format!("{e:.3}")),
        );
        total.add(&s);
        if apriltag_family(&photo.family) {
            apriltag.add(&s);
        }
        per_photo.push(s);
    }
    SetScore {
        set,
        per_photo,
        total,
        apriltag,
    }
}

fn score_photo(set: &PhotoSet, photo: &Photo) -> PhotoScore {
    let path = set.path_of(photo);
    let img = image::open(&path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .into_luma8();
    let det = Detector::new(DetectorConfig::for_grid(photo.grid));
    let reads: Vec<Read> = det
        .detect(&img)
        .into_iter()
        .map(|d| Read {
            corners: d.corners,
            bits: d.bits,
        })
        .collect();
    set.score(photo, &reads)
}

/// Checks that hold on every set: no false positive and no wrong read on any photo, and the
/// AprilTag families' median corner error. Returns (recall, AprilTag-family median error).
fn check_invariants(name: &str, s: &SetScore) -> (f64, f32) {
    for (photo, p) in s.set.photos.iter().zip(&s.per_photo) {
        assert_eq!(
            p.false_positives, 0,
            "{name}/{}: false positives",
            photo.path
        );
        assert_eq!(p.wrong_reads, 0, "{name}/{}: wrong reads", photo.path);
    }
    let t = &s.total;
    let recall = t.found() as f64 / t.truth() as f64;
    let median = s
        .apriltag
        .median_corner_error()
        .expect("AprilTag-family markers were found");
    println!(
        "{name}: found {}/{} ({recall:.3}); >= 2 px per cell {}/{}, below {}/{}; wrong reads {}, \
         false positives {}, duplicates {}, unlisted valid codes {}; median corner error {median:.3} px \
         on the AprilTag families' {} corners (issue 21's target: <= 0.3)",
        t.found(),
        t.truth(),
        t.large_found,
        t.large,
        t.small_found,
        t.small,
        t.wrong_reads,
        t.false_positives,
        t.duplicates,
        t.unlisted_valid,
        s.apriltag.corner_errors.len()
    );
    assert_eq!(t.wrong_reads, 0, "{name}: wrong reads");
    assert_eq!(t.false_positives, 0, "{name}: false positives");
    assert!(
        median <= 0.3,
        "{name}: median corner error {median:.3} px > 0.3"
    );
    (recall, median)
}

#[test]
fn realphotos_are_read_with_no_false_positive_and_no_wrong_read() {
    let s = score_set("realphotos");
    assert_eq!(s.set.photos.len(), 25, "photos listed in groups.txt");
    assert_eq!(s.total.truth(), 274, "markers in truth.json");
    assert_eq!((s.total.large, s.total.small), (182, 92), "size classes");
    let (recall, _) = check_invariants("realphotos", &s);
    let large = s.total.large_found as f64 / s.total.large as f64;
    let small = s.total.small_found as f64 / s.total.small as f64;
    println!(
        "realphotos: recall {recall:.3} (issue 21's target: >= 0.99); {large:.3} at >= 2 px per \
         cell, {small:.3} below"
    );
    // Floors one marker under what the detector reads now (268 of 274, 0.978; 180 of 182 at
    // >= 2 px per cell, 88 of 92 below), so that they hold today and are not hard-coded results.
    assert!(recall >= 0.974, "recall {recall:.3} < 0.974");
    assert!(
        large >= 0.983,
        "recall at >= 2 px per cell {large:.3} < 0.983"
    );
    assert!(
        small >= 0.945,
        "recall under 2 px per cell {small:.3} < 0.945"
    );
}

/// What OpenCV ArUco and AprilTag 3 read on each photo of `realphotos2`
/// (`detections_baseline.json`: the ids each decoded, kept where the truth has that id), as
/// (ArUco, AprilTag 3) counts over the set; AprilTag 3 reads only the AprilTag families.
fn baseline_reads(s: &SetScore) -> (usize, usize) {
    let path = s.set.dir.join("detections_baseline.json");
    let text = std::fs::read_to_string(&path).expect("detections_baseline.json");
    let json: serde_json::Value = serde_json::from_str(&text).expect("baseline JSON");
    let keys: BTreeMap<&str, (&str, Option<&str>)> = [
        ("aruco_mip_36h12", ("cv_ARUCO_MIP_36h12", None)),
        ("aruco4x4_1000", ("cv_4X4_1000", None)),
        ("aruco5x5_1000", ("cv_5X5_1000", None)),
        ("aruco6x6_1000", ("cv_6X6_1000", None)),
        ("tag36h11", ("cvAT_36h11", Some("at_tag36h11"))),
        ("tag16h5", ("cvAT_16h5", Some("at_tag16h5"))),
    ]
    .into_iter()
    .collect();
    let (mut aruco, mut at3) = (0, 0);
    for photo in &s.set.photos {
        let (cv, at) = keys
            .get(photo.family.as_str())
            .unwrap_or_else(|| panic!("{}: no baseline key for {}", photo.path, photo.family));
        let truth: HashSet<u64> = photo.markers.iter().map(|m| m.id as u64).collect();
        let read = |key: &str| {
            json[&photo.path][key]["ids"].as_array().map_or(0, |ids| {
                ids.iter()
                    .filter_map(|i| i.as_u64())
                    .filter(|i| truth.contains(i))
                    .count()
            })
        };
        aruco += read(cv);
        at3 += at.map_or(0, read);
    }
    (aruco, at3)
}

#[test]
fn realphotos2_are_read_with_no_false_positive_and_no_wrong_read() {
    let s = score_set("realphotos2");
    assert_eq!(s.set.photos.len(), 34, "photos listed in groups.txt");
    assert_eq!(s.total.truth(), 174, "markers in truth.json");
    let (recall, _) = check_invariants("realphotos2", &s);
    let (aruco, at3) = baseline_reads(&s);
    assert_eq!((aruco, at3), (168, 64), "reads in detections_baseline.json");
    println!(
        "realphotos2: hopdrone reads {} (recall {recall:.3}; issue 21's target: >= 0.95 and at \
         least ArUco's {aruco}); on the AprilTag families {} of {} (AprilTag 3 reads {at3})",
        s.total.found(),
        s.apriltag.found(),
        s.apriltag.truth()
    );
    // Floors one marker under what the detector reads now (160 of 174, 0.920; 56 of the 64
    // AprilTag-family markers).
    assert!(recall >= 0.913, "recall {recall:.3} < 0.913");
    assert!(
        s.apriltag.found() >= 55,
        "AprilTag families: {} read < 55",
        s.apriltag.found()
    );
}

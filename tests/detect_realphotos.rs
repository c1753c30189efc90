//! The detector on real photographs (`testdata/realphotos/`: 25 photos from six public projects,
//! 274 markers whose corners and bits come from AprilTag 3 and OpenCV ArUco), scored as
//! `hopdrone experiment photos` scores them (`hopdrone::experiment::photos`), with the default
//! configuration and the grid `groups.txt` gives each photo.

use std::path::Path;

use hopdrone::detect::{Detector, DetectorConfig};
use hopdrone::experiment::photos::{PhotoScore, PhotoSet, Read};

#[test]
fn real_photos_are_read_like_apriltag_3_and_opencv_with_no_false_positive() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("testdata/realphotos");
    let set = PhotoSet::load(&dir).expect("testdata/realphotos holds truth.json and groups.txt");
    assert_eq!(set.photos.len(), 25, "photos listed in groups.txt");
    let mut total = PhotoScore::default();
    for photo in &set.photos {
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
        let s = set.score(photo, &reads);
        println!(
            "{:<42} truth {:>3}  found {:>3}  false {}  unlisted valid {}",
            photo.path,
            s.truth(),
            s.found(),
            s.false_positives,
            s.unlisted_valid
        );
        assert_eq!(s.false_positives, 0, "{}: false positives", photo.path);
        total.add(&s);
    }
    assert_eq!(total.truth(), 274, "markers in truth.json");
    assert_eq!((total.large, total.small), (182, 92), "size classes");
    let large = total.large_found as f64 / total.large as f64;
    let small = total.small_found as f64 / total.small as f64;
    let median = total.median_corner_error().expect("markers were found");
    println!(
        "recall {}/{} at >= 2 px per cell ({large:.3}), {}/{} below ({small:.3}); median corner error {median:.3} px over {} corners",
        total.large_found,
        total.large,
        total.small_found,
        total.small,
        total.corner_errors.len()
    );
    assert!(
        large >= 0.97,
        "recall at >= 2 px per cell {large:.3} < 0.97"
    );
    assert!(
        small >= 0.80,
        "recall under 2 px per cell {small:.3} < 0.80"
    );
    assert_eq!(total.false_positives, 0);
    assert!(median <= 0.3, "median corner error {median:.3} px > 0.3");
}

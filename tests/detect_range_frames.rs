//! Frames of `hopdrone experiment range`'s distance sweep rendered in the test (no stored
//! image): the sweep's one false detection (`tv` at 7.3 m, seed 1, frame 0: a dark clutter
//! rectangle holding a light square of about 3×3 cells, whose edges cut cells in part), and
//! the frames around it on every background, which must read exactly.
use hopdrone::detect::{Detector, DetectorConfig};
use hopdrone::experiment::range::{score, RangeConfig};
use rayon::prelude::*;

/// `hopdrone experiment range --frames 8 --max-distance 10`'s configuration (docs/experiments.md,
/// section 5): the frame of each point depends on the point's index, so the sweep must be the
/// same one.
fn sweep() -> RangeConfig {
    RangeConfig {
        frames_per_step: 8,
        distance_range: (0.3, 10.0, 0.1),
        ..RangeConfig::default()
    }
}

/// Not met yet (docs/detection.md, "What is still missed"): the rectangle reads as a 10×10
/// marker with margin 0.36 at 16 px per cell. Run with `--ignored` to see it.
#[test]
#[ignore = "the range sweep's one false detection is not refused yet (docs/detection.md)"]
fn the_tv_rectangle_holding_a_light_square_is_not_a_marker() {
    let cfg = sweep();
    let points = cfg.points();
    let (i, p) = points
        .iter()
        .enumerate()
        .find(|(_, p)| cfg.backgrounds[p.background].name() == "tv" && (p.x - 7.3).abs() < 1e-6)
        .expect("the sweep has a tv point at 7.3 m");
    assert_eq!(p.param, "distance_m");
    let r = cfg.scene(p, i, 0).render();
    let det = Detector::new(DetectorConfig::default());
    let (found, _, trace) = det.detect_traced(&r.image);
    let o = score(&r.markers[0], &found);
    assert_eq!(o.false_detections, 0, "detections {found:?}");
    // The frame is not empty of candidates: the rectangle is one, and it reaches decoding.
    assert!(!trace.candidates.is_empty(), "no candidate at all");
    println!(
        "tv 7.3 m frame 0: {} candidates, {} detections, marker in view {}, read {}",
        trace.candidates.len(),
        found.len(),
        o.in_frame,
        o.exact
    );
}

/// Every frame of the sweep's points at 1, 3, 5, 6 and 7.3 m on the four backgrounds (8 frames
/// each, 160 frames, 16 to 2 px per cell): every marker in view to 6 m read exactly
/// (`docs/experiments.md`'s 100 % to 6.2 m), none wrong, and no false detection but the
/// known one on `tv` at 7.3 m (the test above): a check that refuses it must keep these.
#[test]
fn the_range_sweeps_frames_around_it_read_exactly() {
    let cfg = sweep();
    let points = cfg.points();
    let picked: Vec<(usize, usize)> = points
        .iter()
        .enumerate()
        .filter(|(_, p)| {
            [1.0, 3.0, 5.0, 6.0, 7.3]
                .iter()
                .any(|d| (p.x - d).abs() < 1e-6)
        })
        .flat_map(|(i, _)| (0..cfg.frames_per_step).map(move |f| (i, f)))
        .collect();
    assert_eq!(picked.len(), 5 * 4 * 8);
    let outcomes: Vec<_> = picked
        .par_iter()
        .map_init(
            || Detector::new(DetectorConfig::default()),
            |det, &(i, f)| {
                let r = cfg.scene(&points[i], i, f).render();
                (points[i], f, score(&r.markers[0], &det.detect(&r.image)))
            },
        )
        .collect();
    let in_view = outcomes.iter().filter(|(_, _, o)| o.in_frame).count();
    let exact = outcomes.iter().filter(|(_, _, o)| o.exact).count();
    let wrong = outcomes
        .iter()
        .filter(|(_, _, o)| o.detected && !o.exact)
        .count();
    let false_detections: usize = outcomes.iter().map(|(_, _, o)| o.false_detections).sum();
    // Where they are: (background, distance, frame).
    let false_at: Vec<_> = outcomes
        .iter()
        .filter(|(_, _, o)| o.false_detections > 0)
        .map(|(p, f, _)| (cfg.backgrounds[p.background].name(), p.x, *f))
        .collect();
    let near_missed: Vec<_> = outcomes
        .iter()
        .filter(|(p, _, o)| p.x <= 6.0 && o.in_frame && !o.exact)
        .collect();
    println!("{exact} of {in_view} markers in view read exactly, {wrong} wrong, {false_detections} false");
    assert!(
        false_at
            .iter()
            .all(|&(bg, x, f)| bg == "tv" && (x - 7.3).abs() < 1e-6 && f == 0),
        "false detections at {false_at:?}"
    );
    assert_eq!(wrong, 0);
    assert!(near_missed.is_empty(), "missed to 6 m: {near_missed:?}");
    // 128 frames to 6 m, all read; at 7.3 m (2.0 px per cell) some.
    assert!(exact >= 128, "{exact} of {in_view}");
}

//! The quick envelope (`hopdrone experiment envelope --quick`): a few values of each condition,
//! a few frames each, scored as the experiment scores them. No wrong read and no false positive
//! anywhere; recall floors per condition value that the detector meets today.

use hopdrone::detect::DetectorConfig;
use hopdrone::experiment::envelope::{self, Condition, EnvelopeConfig, PointResult};
use hopdrone::GridSize;

const FRAMES: usize = 8;

/// `floors[i]` is the least recall at `Condition::quick_values()[i]`.
fn check(grid: GridSize, floors: &[(Condition, &[f64])]) {
    let cfg = EnvelopeConfig::quick(grid, FRAMES);
    let results = envelope::run(&cfg, &DetectorConfig::for_grid(grid), &|_, _| {});
    let frames_per_condition: Vec<(Condition, usize)> = envelope::totals(&results)
        .iter()
        .map(|t| (t.0, t.1))
        .collect();
    let want: Vec<(Condition, usize)> = Condition::ALL
        .iter()
        .map(|&c| (c, c.quick_values().len() * FRAMES))
        .collect();
    assert_eq!(frames_per_condition, want, "frames per condition");
    let mut failures = Vec::new();
    for (c, floor) in floors {
        let rows: Vec<&PointResult> = results.iter().filter(|r| r.point.condition == *c).collect();
        assert_eq!(rows.len(), floor.len(), "{}: values", c.name());
        for (r, &f) in rows.iter().zip(floor.iter()) {
            println!(
                "{grid} {:>10} {:>5}: read {:>2}/{}, wrong {}, false positives {}, {:.1} px/cell (floor {f:.2})",
                c.name(),
                r.point.value,
                r.read,
                r.frames,
                r.wrong,
                r.false_positives,
                r.mean_px_per_cell()
            );
            if r.recall() < f {
                failures.push(format!(
                    "{} {}: recall {:.3} < {f}",
                    c.name(),
                    r.point.value,
                    r.recall()
                ));
            }
        }
    }
    let wrong: usize = results.iter().map(|r| r.wrong).sum();
    let fp: usize = results.iter().map(|r| r.false_positives).sum();
    assert_eq!(wrong, 0, "wrong reads in the envelope");
    assert_eq!(fp, 0, "false positives in the envelope");
    assert!(failures.is_empty(), "{grid}: {failures:?}");
}

// Floors: what the detector reads at each quick value (8 frames each), less one frame, so that
// they hold today and are not hard-coded results. The full sweeps (`hopdrone experiment
// envelope`, figures in docs/envelope.md) go further out, where the detector still loses markers.

#[test]
fn envelope_10x10_has_no_wrong_read_and_holds_its_recall_floors() {
    // Read: motion 8 each; defocus 8 each; brightness 8 each; size 8 each.
    check(
        GridSize::DEFAULT,
        &[
            (Condition::Motion, &[0.875, 0.875, 0.875, 0.875]),
            (Condition::Defocus, &[0.875, 0.875, 0.875, 0.875]),
            (Condition::Brightness, &[0.875, 0.875, 0.875, 0.875, 0.875]),
            (Condition::Size, &[0.875, 0.875, 0.875, 0.875]),
        ],
    );
}

#[test]
fn envelope_6x6_has_no_wrong_read_and_holds_its_recall_floors() {
    // The peers' grid (tag36h11, ArUco 6×6), random bits here. Read: motion 8 each;
    // defocus 8, 8, 8, 7; brightness 8 each; size 8 each.
    check(
        GridSize::new(6, 6).expect("6x6"),
        &[
            (Condition::Motion, &[0.875, 0.875, 0.875, 0.875]),
            (Condition::Defocus, &[0.875, 0.875, 0.875, 0.75]),
            (Condition::Brightness, &[0.875, 0.875, 0.875, 0.875, 0.875]),
            (Condition::Size, &[0.875, 0.875, 0.875, 0.875]),
        ],
    );
}

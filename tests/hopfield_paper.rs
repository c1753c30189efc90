//! The paper's setting, reproduced: 10 random patterns, 100 neurons, Hebbian, averaged over 200
//! seeded random pattern sets (the paper used 20 repetitions of one set).

use hopdrone::experiment::recall::{noise, NoiseConfig, PatternSource};
use hopdrone::hopfield::Method;

#[test]
fn papers_hebbian_setting_over_200_random_sets() {
    let cfg = NoiseConfig {
        source: PatternSource::Random {
            count: 10,
            neurons: 100,
        },
        max_flips: 15,
        reps: 200,
        methods: Method::parse_list("hebbian:1,hebbian:5,nearest").unwrap(),
        seed: 2024,
        rotations: false,
    };
    let rows = noise(&cfg, &|_| {}).unwrap();
    let at = |m: &str, k: usize| {
        rows.iter()
            .find(|r| r.method == m && r.flipped == k)
            .unwrap()
            .mean_correct
    };
    // One pass: ≥ 85 % correct at 5 flipped bits. Five passes: ≥ 88 % at 15.
    assert!(
        at("hebbian:1", 5) >= 8.5,
        "one pass at 5: {}",
        at("hebbian:1", 5)
    );
    assert!(
        at("hebbian:5", 15) >= 8.8,
        "five passes at 15: {}",
        at("hebbian:5", 15)
    );
    // Recurrence helps, and the nearest-neighbour bound is above both.
    assert!(at("hebbian:5", 10) > at("hebbian:1", 10));
    assert!(at("nearest", 15) >= at("hebbian:5", 15));
    assert_eq!(at("nearest", 0), 10.0);
    assert!(rows.iter().all(|r| r.patterns == 10 && r.reps == 200));
}

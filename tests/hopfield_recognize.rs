//! The recognizer: rotation-aware recall of the generated code, and rejection of the unknown.

use hopdrone::grid::{BitGrid, GridSize};
use hopdrone::hopfield::codebook::{self, CodebookConfig};
use hopdrone::hopfield::{
    EngineKind, PatternSet, RecallConfig, Recognition, Recognizer, RecognizerConfig, Rule,
    UnknownReason,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn flipped(g: &BitGrid, flips: usize, r: &mut ChaCha8Rng) -> BitGrid {
    let mut bits = g.bits().to_vec();
    for i in rand::seq::index::sample(r, bits.len(), flips) {
        bits[i] = !bits[i];
    }
    BitGrid::new(g.size(), bits).unwrap()
}

fn all_engines(set: &PatternSet) -> Vec<(String, Recognizer)> {
    [
        EngineKind::Hopfield(Rule::Hebbian),
        EngineKind::Hopfield(Rule::Storkey),
        EngineKind::Hopfield(Rule::PseudoInverse),
        "dense".parse().unwrap(),
        EngineKind::Nearest,
    ]
    .into_iter()
    .map(|engine| {
        let cfg = RecognizerConfig {
            engine,
            ..Default::default()
        };
        (
            format!("{engine:?}"),
            Recognizer::new(set.clone(), cfg).unwrap(),
        )
    })
    .collect()
}

#[test]
fn generated_code_recalls_every_input_with_25_flips_in_any_rotation() {
    let rec = Recognizer::builtin();
    assert!(rec.min_distance() >= 44);
    assert!(rec.radius() >= 25, "radius {}", rec.radius());
    let set = rec.set().clone();
    let mut r = ChaCha8Rng::seed_from_u64(2026);
    let trials = 12_000;
    for t in 0..trials {
        let index = t % set.len();
        let k = r.random_range(0..4u8);
        let observed = flipped(&set.patterns[index].grid.rotated(k as i32), 25, &mut r);
        match rec.recognize(&observed) {
            Recognition::Known {
                index: got,
                rotation,
                distance,
                ref name,
                ..
            } => {
                assert_eq!((got, rotation), (index, k), "trial {t}");
                assert_eq!(distance, 25);
                assert_eq!(&**name, set.patterns[index].name);
            }
            other => panic!("trial {t}: {other:?}"),
        }
    }
}

#[test]
fn exact_reads_are_recognised_by_every_engine_in_every_rotation() {
    let set = PatternSet::builtin();
    for (name, rec) in all_engines(&set) {
        for (i, p) in set.patterns.iter().enumerate() {
            for k in 0..4u8 {
                let got = rec.recognize(&p.grid.rotated(k as i32));
                assert_eq!(
                    got.known(),
                    Some((i, k)),
                    "{name}: pattern {i} rotation {k}"
                );
            }
        }
    }
}

#[test]
fn random_uniform_and_inverted_inputs_are_rejected() {
    let set = PatternSet::builtin();
    let size = set.size;
    let mut r = ChaCha8Rng::seed_from_u64(99);
    let randoms: Vec<BitGrid> = (0..1000)
        .map(|_| BitGrid::new(size, (0..size.cells()).map(|_| r.random()).collect()).unwrap())
        .collect();
    for (name, rec) in all_engines(&set) {
        for g in [BitGrid::filled(size, false), BitGrid::filled(size, true)] {
            assert!(
                !rec.recognize(&g).is_known(),
                "{name}: uniform grid accepted"
            );
        }
        for p in &set.patterns {
            for k in 0..4 {
                let inv = p.grid.rotated(k).inverted();
                let got = rec.recognize(&inv);
                assert!(
                    !got.is_known(),
                    "{name}: inverted {} accepted: {got:?}",
                    p.name
                );
            }
        }
        let accepted = randoms
            .iter()
            .filter(|g| rec.recognize(g).is_known())
            .count();
        assert_eq!(accepted, 0, "{name}: random inputs accepted");
    }
}

#[test]
fn unknown_reasons_say_why() {
    let set = PatternSet::builtin();
    let rec = Recognizer::builtin();
    let wrong = BitGrid::filled(GridSize::new(8, 8).unwrap(), true);
    assert!(matches!(
        rec.recognize(&wrong),
        Recognition::Unknown {
            reason: UnknownReason::WrongSize { .. }
        }
    ));
    // 35 flips: the dense engine still lands on the pattern, but the input is beyond the radius.
    let mut r = ChaCha8Rng::seed_from_u64(5);
    let far = flipped(&set.patterns[3].grid, 35, &mut r);
    match rec.recognize(&far) {
        Recognition::Unknown {
            reason: UnknownReason::TooFar {
                distance, radius, ..
            },
        } => assert!(distance > radius),
        other => panic!("{other:?}"),
    }
    // Hebbian memories hold the inverted patterns as spurious attractors: with no distance
    // limit, the network itself must refuse them.
    let hebb = Recognizer::new(
        set.clone(),
        RecognizerConfig {
            engine: EngineKind::Hopfield(Rule::Hebbian),
            radius: Some(100),
            ..Default::default()
        },
    )
    .unwrap();
    for p in &set.patterns {
        for k in 0..4 {
            let got = hebb.recognize(&p.grid.rotated(k).inverted());
            assert!(!got.is_known(), "inverted {} accepted: {got:?}", p.name);
        }
    }
    // Far from every pattern, Hebbian recall wanders into mixtures (spurious states) or cycles.
    let mut r = ChaCha8Rng::seed_from_u64(17);
    let (mut spurious, mut cycles) = (0, 0);
    for _ in 0..300 {
        let g = BitGrid::new(set.size, (0..100).map(|_| r.random()).collect()).unwrap();
        match hebb.recognize(&g) {
            Recognition::Unknown {
                reason: UnknownReason::Spurious,
            } => spurious += 1,
            Recognition::Unknown {
                reason: UnknownReason::NoConvergence,
            } => cycles += 1,
            _ => {}
        }
    }
    eprintln!("spurious {spurious} cycles {cycles}");
    assert!(
        spurious > 0 && cycles > 0,
        "spurious {spurious}, cycles {cycles}"
    );
    // With a single pass nothing can converge from a noisy read: it is never accepted.
    let one_pass = Recognizer::new(
        set.clone(),
        RecognizerConfig {
            engine: EngineKind::Hopfield(Rule::Hebbian),
            recall: RecallConfig::passes(1),
            radius: None,
        },
    )
    .unwrap();
    let x = BitGrid::new(set.size, (0..100).map(|i| i % 3 == 0).collect()).unwrap();
    assert!(!one_pass.recognize(&x).is_known());
    // Two identical patterns: equally near, so ambiguous.
    let mut dup = set.clone();
    dup.patterns[1].grid = dup.patterns[0].grid.clone();
    let rec = Recognizer::new(dup.clone(), RecognizerConfig::default()).unwrap();
    assert!(matches!(
        rec.recognize(&dup.patterns[0].grid),
        Recognition::Unknown {
            reason: UnknownReason::Ambiguous { .. }
        }
    ));
}

#[test]
fn non_square_grids_match_only_rotations_of_their_shape() {
    let size = GridSize::new(6, 9).unwrap();
    let mut cfg = CodebookConfig::new(size, 6, 1);
    cfg.iterations = 100_000;
    let set = PatternSet::generate(&cfg).unwrap();
    let rep = codebook::analyze(&set.grids());
    let rec = Recognizer::new(set.clone(), RecognizerConfig::default()).unwrap();
    assert_eq!(rec.min_distance(), rep.min_distance);
    let mut r = ChaCha8Rng::seed_from_u64(8);
    for (i, p) in set.patterns.iter().enumerate() {
        for k in 0..4u8 {
            let observed = p.grid.rotated(k as i32);
            assert_eq!(
                observed.size(),
                if k % 2 == 0 { size } else { size.transposed() }
            );
            let noisy = flipped(&observed, rep.min_distance / 4, &mut r);
            assert_eq!(rec.recognize(&noisy).known(), Some((i, k)));
        }
    }
}

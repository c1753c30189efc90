//! The network's contract: fixed points per rule, tie rule, early stop, energy descent, and the
//! packed Hebbian path equal to the dense reference.

use hopdrone::grid::GridSize;
use hopdrone::hopfield::codebook::{self, CodebookConfig};
use hopdrone::hopfield::{
    Backend, Bits, Engine, EngineKind, Network, RecallConfig, Rule, Scratch, TieRule, Update,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

fn random_set(n: usize, k: usize, seed: u64) -> Vec<Bits> {
    let mut r = rng(seed);
    (0..k).map(|_| Bits::random(n, &mut r)).collect()
}

fn code(k: usize, seed: u64) -> Vec<Bits> {
    let mut cfg = CodebookConfig::new(GridSize::DEFAULT, k, seed);
    cfg.iterations = 60_000;
    codebook::generate(&cfg)
        .unwrap()
        .patterns
        .iter()
        .map(Bits::from_grid)
        .collect()
}

fn flip_random(x: &Bits, flips: usize, r: &mut ChaCha8Rng) -> Bits {
    let mut y = x.clone();
    for i in rand::seq::index::sample(r, x.len(), flips) {
        y.flip(i);
    }
    y
}

fn is_fixed_point(net: &Network, p: &Bits) -> bool {
    let (out, st) = net.recall(p, &RecallConfig::passes(1));
    out == *p && st.converged && st.iterations == 1
}

#[test]
fn stored_patterns_are_fixed_points_within_each_rules_capacity() {
    // Codes (near-orthogonal, balanced) at the loads: Hebbian K = 0.1N, Storkey 0.25N,
    // pseudo-inverse 0.5N, N = 100.
    for (rule, k) in [
        (Rule::Hebbian, 10),
        (Rule::Storkey, 25),
        (Rule::PseudoInverse, 50),
    ] {
        let pats = code(k, 11);
        let net = Network::new(rule, &pats).unwrap();
        for (i, p) in pats.iter().enumerate() {
            assert!(is_fixed_point(&net, p), "{rule:?}: pattern {i} of {k}");
        }
    }
    // Random patterns: the projection rule stores any independent set exactly; Storkey at
    // 0.25N and Hebbian at 0.05N keep (nearly) every pattern.
    let mut unstable = [0usize; 3];
    for seed in 0..10 {
        let pats = random_set(100, 50, seed);
        let pinv = Network::new(Rule::PseudoInverse, &pats).unwrap();
        unstable[0] += pats.iter().filter(|p| !is_fixed_point(&pinv, p)).count();
        let st = Network::new(Rule::Storkey, &pats[..25]).unwrap();
        unstable[1] += pats[..25]
            .iter()
            .filter(|p| !is_fixed_point(&st, p))
            .count();
        let hb = Network::new(Rule::Hebbian, &pats[..5]).unwrap();
        unstable[2] += pats[..5].iter().filter(|p| !is_fixed_point(&hb, p)).count();
    }
    assert_eq!(unstable[0], 0, "pseudo-inverse, 500 random patterns");
    assert!(unstable[1] <= 5, "Storkey: {} of 250 unstable", unstable[1]);
    assert!(unstable[2] <= 1, "Hebbian: {} of 50 unstable", unstable[2]);
}

#[test]
fn hebbian_weights_are_the_papers_rule() {
    let pats = random_set(20, 3, 5);
    for backend in [Backend::Packed, Backend::Dense] {
        let net = Network::with_backend(Rule::Hebbian, &pats, backend).unwrap();
        for i in 0..20 {
            for j in 0..20 {
                let expect = if i == j {
                    0.0
                } else {
                    pats.iter()
                        .map(|p| (p.spin(i) * p.spin(j)) as f64)
                        .sum::<f64>()
                        / 20.0
                };
                assert!((net.weight(i, j) - expect).abs() < 1e-9);
            }
        }
    }
}

#[test]
fn tie_rule_decides_zero_fields() {
    // One pattern ξ of 5 neurons and inputs with overlap ±1, so some fields are exactly 0.
    let all_white = Bits::from_bools(&[true; 5]);
    let all_black = Bits::from_bools(&[false; 5]);
    let cases = [
        // ξ = 11111, x = 11100: fields 0,0,0 (ties, x = +1) and 2,2.
        (&all_white, "11100", ["11111", "00011", "11111"]),
        // ξ = 00000, x = 00011: fields 0,0,0 (ties, x = −1) and −2,−2.
        (&all_black, "00011", ["11100", "00000", "00000"]),
    ];
    for (xi, x, expect) in cases {
        let x = Bits::from_bools(&x.chars().map(|c| c == '1').collect::<Vec<_>>());
        for backend in [Backend::Packed, Backend::Dense] {
            let net =
                Network::with_backend(Rule::Hebbian, std::slice::from_ref(xi), backend).unwrap();
            for (tie, want) in [TieRule::Plus, TieRule::Minus, TieRule::Keep]
                .into_iter()
                .zip(expect)
            {
                let cfg = RecallConfig {
                    max_iterations: 1,
                    tie,
                    update: Update::Synchronous,
                };
                let (out, _) = net.recall(&x, &cfg);
                let got: String = out
                    .to_bools()
                    .iter()
                    .map(|&b| if b { '1' } else { '0' })
                    .collect();
                assert_eq!(got, want, "{backend:?} {tie:?}");
            }
        }
    }
    assert_eq!(RecallConfig::default().tie, TieRule::Plus);
}

#[test]
fn recall_stops_early_at_fixed_points_and_reports_cycles() {
    let pats = code(10, 3);
    let net = Network::new(Rule::Hebbian, &pats).unwrap();
    let cfg = RecallConfig::passes(50);
    let (out, st) = net.recall(&pats[0], &cfg);
    assert_eq!(
        (out, st.iterations, st.converged),
        (pats[0].clone(), 1, true)
    );
    let mut r = rng(9);
    let noisy = flip_random(&pats[1], 8, &mut r);
    let (out, st) = net.recall(&noisy, &cfg);
    assert_eq!(out, pats[1]);
    assert!(st.converged && st.iterations <= 4, "{st:?}");
    // The energy reported is the energy of the final state.
    assert!((st.energy - net.energy(out.words())).abs() < 1e-9);
    // Synchronous updates can end in a 2-cycle: then all iterations are used and the result
    // says so; asynchronous updates from the same input always converge.
    let rand_pats = random_set(100, 14, 2);
    let net = Network::new(Rule::Hebbian, &rand_pats).unwrap();
    let mut cycles = 0;
    for _ in 0..300 {
        let x = Bits::random(100, &mut r);
        let (_, st) = net.recall(&x, &cfg);
        if !st.converged {
            cycles += 1;
            assert_eq!(st.iterations, 50);
            let a = RecallConfig {
                update: Update::Asynchronous { seed: 1 },
                ..cfg
            };
            assert!(net.recall(&x, &a).1.converged);
        }
    }
    assert!(cycles > 0, "expected some 2-cycles among 300 random inputs");
}

#[test]
fn energy_never_increases_under_asynchronous_updates() {
    let mut r = rng(4);
    for (rule, k) in [
        (Rule::Hebbian, 12),
        (Rule::Storkey, 20),
        (Rule::PseudoInverse, 30),
    ] {
        for backend in [Backend::Packed, Backend::Dense] {
            if backend == Backend::Packed && rule != Rule::Hebbian {
                assert!(Network::with_backend(rule, &random_set(10, 2, 1), backend).is_err());
                continue;
            }
            let pats = random_set(100, k, r.random());
            let net = Network::with_backend(rule, &pats, backend).unwrap();
            for trial in 0..20 {
                let x = Bits::random(100, &mut r);
                let mut prev = net.energy(x.words());
                let mut steps = 0;
                let mut out = Bits::zeros(100);
                let cfg = RecallConfig {
                    max_iterations: 100,
                    tie: TieRule::Plus,
                    update: Update::Asynchronous { seed: trial },
                };
                let st = net.recall_async_observed(
                    x.words(),
                    out.words_mut(),
                    &cfg,
                    trial,
                    &mut Scratch::new(),
                    |s| {
                        let e = net.energy(s);
                        assert!(e <= prev + 1e-4, "{rule:?}: energy rose {prev} → {e}");
                        prev = e;
                        steps += 1;
                    },
                );
                assert!(st.converged);
                assert!(steps > 0);
                assert!((st.energy - prev).abs() < 1e-3);
            }
        }
    }
}

#[test]
fn asynchronous_recall_is_repeatable_from_its_seed() {
    let pats = random_set(100, 10, 8);
    let net = Network::new(Rule::Hebbian, &pats).unwrap();
    let x = Bits::random(100, &mut rng(1));
    let cfg = |seed| RecallConfig {
        max_iterations: 20,
        tie: TieRule::Plus,
        update: Update::Asynchronous { seed },
    };
    assert_eq!(net.recall(&x, &cfg(5)), net.recall(&x, &cfg(5)));
}

#[test]
fn packed_hebbian_equals_the_dense_reference() {
    let mut r = rng(12);
    for (n, k) in [(5, 1), (64, 3), (100, 10), (100, 15), (130, 30), (1100, 40)] {
        let pats = random_set(n, k, r.random());
        let packed = Network::with_backend(Rule::Hebbian, &pats, Backend::Packed).unwrap();
        let dense = Network::with_backend(Rule::Hebbian, &pats, Backend::Dense).unwrap();
        let trials = if n > 1000 { 10 } else { 200 };
        let mut sp = Scratch::new();
        let mut sd = Scratch::new();
        for t in 0..trials {
            let flips = r.random_range(0..=n / 2);
            let x = if t % 2 == 0 {
                flip_random(&pats[t % k], flips, &mut r)
            } else {
                Bits::random(n, &mut r)
            };
            for tie in [TieRule::Plus, TieRule::Minus, TieRule::Keep] {
                for update in [Update::Synchronous, Update::Asynchronous { seed: t as u64 }] {
                    let cfg = RecallConfig {
                        max_iterations: 1 + (t % 7) as u32,
                        tie,
                        update,
                    };
                    let mut a = Bits::zeros(n);
                    let mut b = Bits::zeros(n);
                    let sa = packed.recall_into(x.words(), a.words_mut(), &cfg, &mut sp);
                    let sb = dense.recall_into(x.words(), b.words_mut(), &cfg, &mut sd);
                    assert_eq!(a, b, "n={n} k={k} {cfg:?}");
                    assert_eq!(sa.iterations, sb.iterations);
                    assert_eq!(sa.converged, sb.converged);
                    assert!((sa.energy - sb.energy).abs() < 1e-6 * (1.0 + sa.energy.abs()));
                }
            }
        }
    }
}

#[test]
fn engines_share_one_interface() {
    let pats = code(10, 5);
    let mut r = rng(3);
    for kind in ["hebbian", "storkey", "pinv", "dense", "nearest"] {
        let kind: EngineKind = kind.parse().unwrap();
        let e = Engine::new(kind, &pats).unwrap();
        for p in &pats {
            let noisy = flip_random(p, 10, &mut r);
            let (out, st) = e.recall(&noisy, &RecallConfig::passes(5));
            assert_eq!(&out, p, "{kind:?}");
            assert!(st.converged);
            match &e {
                Engine::Hopfield(net) => {
                    assert!((st.energy - net.energy(out.words())).abs() < 1e-3)
                }
                Engine::Dense(d) => assert!((st.energy - d.energy(out.words())).abs() < 1e-3),
                Engine::Nearest(_) => assert_eq!(st.energy, noisy.hamming(&out) as f64),
            }
        }
    }
    assert!("hopfield".parse::<EngineKind>().is_err());
    assert!(Engine::new(EngineKind::Nearest, &[]).is_err());
    let dup = vec![pats[0].clone(), pats[0].clone()];
    assert!(Network::new(Rule::PseudoInverse, &dup).is_err());
    let mixed = vec![Bits::zeros(10), Bits::zeros(11)];
    assert!(Network::new(Rule::Hebbian, &mixed).is_err());
}

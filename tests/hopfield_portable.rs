//! The portable builds of the hot loops (used on CPUs without popcnt/AVX2) give exactly the
//! same recalls as the SIMD builds and the dense reference.

use hopdrone::hopfield::bits::simd;
use hopdrone::hopfield::{Backend, Bits, Network, PatternSet, RecallConfig, Recognizer, Rule};
use rand::{Rng, SeedableRng};

#[test]
fn portable_paths_match_the_dense_reference() {
    // This binary holds one test, so nothing has asked for the CPU features yet.
    std::env::set_var("HOPDRONE_NO_SIMD", "1");
    assert!(!simd());
    let mut r = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    for (n, k) in [(100, 10), (130, 20), (1030, 30)] {
        let pats: Vec<Bits> = (0..k).map(|_| Bits::random(n, &mut r)).collect();
        let packed = Network::with_backend(Rule::Hebbian, &pats, Backend::Packed).unwrap();
        let dense = Network::with_backend(Rule::Hebbian, &pats, Backend::Dense).unwrap();
        for t in 0..40 {
            let mut x = pats[t % k].clone();
            for _ in 0..r.random_range(0..n / 3) {
                x.flip(r.random_range(0..n));
            }
            let cfg = RecallConfig::passes(1 + t as u32 % 6);
            let (a, sa) = packed.recall(&x, &cfg);
            let (b, sb) = dense.recall(&x, &cfg);
            assert_eq!(a, b, "n={n} k={k} t={t}");
            assert_eq!((sa.iterations, sa.converged), (sb.iterations, sb.converged));
        }
    }
    let rec = Recognizer::builtin();
    let set = PatternSet::builtin();
    for (i, p) in set.patterns.iter().enumerate() {
        for k in 0..4u8 {
            assert_eq!(
                rec.recognize(&p.grid.rotated(k as i32)).known(),
                Some((i, k))
            );
        }
    }
}

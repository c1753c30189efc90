//! Recognition speed: one recognition of a 10×10 read (10 patterns, four rotations, up to five
//! iterations) per engine, one recall pass, and batch throughput with rayon.
//!
//! Quick run: `cargo bench --bench hopfield -- --warm-up-time 1 --measurement-time 3`

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use hopdrone::grid::BitGrid;
use hopdrone::hopfield::{
    Bits, Engine, EngineKind, PatternSet, RecallConfig, Recognizer, RecognizerConfig, Rule, Scratch,
};
use rand::SeedableRng;
use rayon::prelude::*;

fn noisy_reads(set: &PatternSet, count: usize, flips: usize) -> Vec<BitGrid> {
    let mut r = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    (0..count)
        .map(|i| {
            let g = set.patterns[i % set.len()].grid.rotated((i % 4) as i32);
            let mut b = g.bits().to_vec();
            for j in rand::seq::index::sample(&mut r, b.len(), flips) {
                b[j] = !b[j];
            }
            BitGrid::new(g.size(), b).unwrap()
        })
        .collect()
}

fn recognizers(set: &PatternSet) -> Vec<(&'static str, Recognizer)> {
    [
        ("dense", "dense".parse::<EngineKind>().unwrap()),
        ("hebbian", EngineKind::Hopfield(Rule::Hebbian)),
        ("storkey", EngineKind::Hopfield(Rule::Storkey)),
        ("nearest", EngineKind::Nearest),
    ]
    .into_iter()
    .map(|(n, engine)| {
        let cfg = RecognizerConfig {
            engine,
            recall: RecallConfig::passes(5),
            radius: None,
        };
        (n, Recognizer::new(set.clone(), cfg).unwrap())
    })
    .collect()
}

fn bench(c: &mut Criterion) {
    let set = PatternSet::builtin();
    let reads = noisy_reads(&set, 64, 10);
    let mut g = c.benchmark_group("recognize_one");
    for (name, rec) in recognizers(&set) {
        let mut scratch = Scratch::new();
        let mut i = 0;
        g.bench_function(name, |b| {
            b.iter(|| {
                i = (i + 1) % reads.len();
                black_box(rec.recognize_with(black_box(&reads[i]), &mut scratch))
            })
        });
    }
    g.finish();

    let mut g = c.benchmark_group("recall_pass");
    let pats = set.bits();
    let input = Bits::from_grid(&reads[0].rotated(-(0i32)));
    for (name, kind) in [
        ("hebbian_packed", EngineKind::Hopfield(Rule::Hebbian)),
        ("storkey_dense", EngineKind::Hopfield(Rule::Storkey)),
        ("dense_memory", "dense".parse().unwrap()),
    ] {
        let e = Engine::new(kind, &pats).unwrap();
        let mut s = Scratch::new();
        let mut out = Bits::zeros(100);
        let cfg = RecallConfig::passes(1);
        g.bench_function(name, |b| {
            b.iter(|| {
                black_box(e.recall_into(black_box(input.words()), out.words_mut(), &cfg, &mut s))
            })
        });
    }
    g.finish();

    let batch = noisy_reads(&set, 10_000, 20);
    let mut g = c.benchmark_group("recognize_batch_10k");
    g.throughput(Throughput::Elements(batch.len() as u64));
    g.sample_size(10);
    for (name, rec) in recognizers(&set).into_iter().take(2) {
        g.bench_function(format!("{name}_1_thread"), |b| {
            let mut s = Scratch::new();
            b.iter(|| {
                batch
                    .iter()
                    .filter(|x| rec.recognize_with(x, &mut s).is_known())
                    .count()
            })
        });
        g.bench_function(format!("{name}_rayon"), |b| {
            b.iter(|| {
                batch
                    .par_iter()
                    .filter(|x| rec.recognize(x).is_known())
                    .count()
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! Recall experiments over bit vectors: noise robustness, false accepts, capacity (the paper's
//! Fig. 12 and 13, redone). Everything is seeded (ChaCha8) and parallel over repetitions, so a
//! run is repeatable on any machine and any number of cores.

use std::time::Instant;

use anyhow::{bail, Context};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use crate::grid::{BitGrid, GridSize};
use crate::hopfield::{
    Bits, Engine, EngineKind, Method, PatternSet, Recognition, Recognizer, RecognizerConfig,
    Scratch,
};

/// Derives independent seeds for (run, repetition, level, item) from one user seed.
pub fn sub_seed(seed: u64, parts: &[u64]) -> u64 {
    let mut z = seed ^ 0x9E37_79B9_7F4A_7C15;
    for &p in parts {
        z = splitmix(z ^ splitmix(p.wrapping_add(0xD1B5_4A32_D192_ED03)));
    }
    z
}

fn splitmix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

fn rng(seed: u64, parts: &[u64]) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(sub_seed(seed, parts))
}

/// Flips `k` distinct random positions of `x` in place.
pub fn flip_random<R: Rng + ?Sized>(x: &mut [bool], k: usize, r: &mut R) {
    for i in rand::seq::index::sample(r, x.len(), k.min(x.len())) {
        x[i] = !x[i];
    }
}

/// The paper's Fig. 12 (one pass), read off the figure: mean correct patterns out of 10 for
/// k = 0..29 flipped bits, 20 repetitions of one random set.
pub const PAPER_FIG12: [f64; 30] = [
    10.0, 10.0, 10.0, 10.0, 10.0, 9.79, 9.82, 9.46, 9.18, 9.25, 8.68, 8.91, 7.66, 7.07, 7.45, 6.43,
    6.00, 5.36, 4.86, 4.21, 3.89, 3.46, 2.54, 1.82, 1.25, 1.18, 0.86, 0.50, 0.36, 0.57,
];

/// The paper's Fig. 13 (five passes), same setting.
pub const PAPER_FIG13: [f64; 30] = [
    10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0,
    10.0, 9.96, 10.0, 9.96, 9.95, 9.80, 9.76, 9.71, 9.65, 9.60, 9.45, 9.34, 8.51, 8.51,
];

/// Where the stored patterns come from.
#[derive(Debug, Clone, PartialEq)]
pub enum PatternSource {
    /// `count` uniformly random patterns of `neurons` bits, drawn afresh for each repetition.
    Random {
        /// Patterns per set.
        count: usize,
        /// Bits per pattern.
        neurons: usize,
    },
    /// A fixed set (its patterns are the same in every repetition; only the noise changes).
    Set(PatternSet),
}

impl PatternSource {
    fn count(&self) -> usize {
        match self {
            PatternSource::Random { count, .. } => *count,
            PatternSource::Set(s) => s.len(),
        }
    }
    fn neurons(&self) -> usize {
        match self {
            PatternSource::Random { neurons, .. } => *neurons,
            PatternSource::Set(s) => s.size.cells(),
        }
    }
    /// The grid the patterns are drawn on (random patterns need a square neuron count).
    fn grid(&self) -> anyhow::Result<GridSize> {
        match self {
            PatternSource::Set(s) => Ok(s.size),
            PatternSource::Random { neurons, .. } => {
                let side = (*neurons as f64).sqrt().round() as usize;
                if side * side != *neurons {
                    bail!("--rotations needs a square grid: {neurons} neurons is not a square number (use 100 for 10x10)");
                }
                Ok(GridSize::new(side, side)?)
            }
        }
    }
    fn draw(&self, seed: u64, rep: u64) -> Vec<Vec<bool>> {
        match self {
            PatternSource::Random { count, neurons } => {
                let mut r = rng(seed, &[rep, 0xA11]);
                (0..*count)
                    .map(|_| (0..*neurons).map(|_| r.random::<bool>()).collect())
                    .collect()
            }
            PatternSource::Set(s) => s.patterns.iter().map(|p| p.grid.bits().to_vec()).collect(),
        }
    }
}

/// `hopdrone experiment noise`.
#[derive(Debug, Clone, PartialEq)]
pub struct NoiseConfig {
    /// The patterns stored.
    pub source: PatternSource,
    /// Most bits flipped, from 0.
    pub max_flips: usize,
    /// Repetitions per point (new patterns each for a random source).
    pub reps: usize,
    /// The engines compared.
    pub methods: Vec<Method>,
    /// Seed of every draw, so a run repeats.
    pub seed: u64,
    /// Also turn each input by a random multiple of 90°; correct = right pattern and rotation.
    pub rotations: bool,
}

/// One CSV row: `method,flipped,mean_correct,std_correct,patterns,reps`.
#[derive(Debug, Clone, PartialEq)]
pub struct NoiseRow {
    /// The engine and its passes.
    pub method: String,
    /// Bits flipped.
    pub flipped: usize,
    /// Mean number of patterns recalled exactly, over the repetitions.
    pub mean_correct: f64,
    /// Its standard deviation.
    pub std_correct: f64,
    /// Patterns stored.
    pub patterns: usize,
    /// Repetitions.
    pub reps: usize,
}

/// The CSV header of [`NoiseRow::csv`].
pub const NOISE_HEADER: &str = "method,flipped,mean_correct,std_correct,patterns,reps";

impl NoiseRow {
    /// The row as CSV.
    pub fn csv(&self) -> String {
        format!(
            "{},{},{:.4},{:.4},{},{}",
            self.method,
            self.flipped,
            self.mean_correct,
            self.std_correct,
            self.patterns,
            self.reps
        )
    }
}

/// Mean and sample standard deviation.
pub fn mean_std(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    if v.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let m = v.iter().sum::<f64>() / n;
    let var = if v.len() > 1 {
        v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1.0)
    } else {
        0.0
    };
    (m, var.sqrt())
}

/// For each method, each repetition, each k in 0..=max_flips and each pattern: flip k distinct
/// positions, recall, count it correct only if the output is the stored pattern. The flips are
/// the same for every method (a paired comparison). `progress` is called once per repetition.
pub fn noise(cfg: &NoiseConfig, progress: &(dyn Fn(u64) + Sync)) -> anyhow::Result<Vec<NoiseRow>> {
    if cfg.methods.is_empty() || cfg.reps == 0 {
        bail!("nothing to run: give at least one method and one repetition");
    }
    let n = cfg.source.neurons();
    if n == 0 || cfg.source.count() == 0 {
        bail!("need at least one pattern of at least one neuron (check --random and --neurons)");
    }
    if cfg.max_flips > n {
        bail!("--max-flips {} is more than the {n} neurons", cfg.max_flips);
    }
    let grid = if cfg.rotations {
        Some(cfg.source.grid()?)
    } else {
        None
    };
    let k_count = cfg.source.count();
    // counts[rep][method][flips]
    let counts: Vec<Vec<Vec<u32>>> = (0..cfg.reps)
        .into_par_iter()
        .map(|rep| -> anyhow::Result<Vec<Vec<u32>>> {
            let pats = cfg.source.draw(cfg.seed, rep as u64);
            let bits: Vec<Bits> = pats.iter().map(|p| Bits::from_bools(p)).collect();
            let mut out = vec![vec![0u32; cfg.max_flips + 1]; cfg.methods.len()];
            let mut scratch = Scratch::new();
            for (mi, m) in cfg.methods.iter().enumerate() {
                let rcfg = m.recall_config();
                if let Some(size) = grid {
                    let grids = pats
                        .iter()
                        .map(|p| BitGrid::new(size, p.clone()))
                        .collect::<Result<Vec<_>, _>>()?;
                    let set = PatternSet::from_grids(grids)?;
                    let rec = Recognizer::new(
                        set,
                        RecognizerConfig {
                            engine: m.kind,
                            recall: rcfg,
                            radius: Some(n),
                        },
                    )
                    .with_context(|| format!("building {m} for repetition {rep}"))?;
                    for (k, hits) in out[mi].iter_mut().enumerate() {
                        for (mu, p) in pats.iter().enumerate() {
                            let mut r = rng(cfg.seed, &[rep as u64, k as u64, mu as u64]);
                            let turn = r.random_range(0..4u8);
                            let g = BitGrid::new(size, p.clone())?.rotated(turn as i32);
                            let mut b = g.bits().to_vec();
                            flip_random(&mut b, k, &mut r);
                            let g = BitGrid::new(g.size(), b)?;
                            if rec.recognize_with(&g, &mut scratch).known() == Some((mu, turn)) {
                                *hits += 1;
                            }
                        }
                    }
                } else {
                    let engine = Engine::new(m.kind, &bits)
                        .with_context(|| format!("building {m} for repetition {rep}"))?;
                    let mut y = Bits::zeros(n);
                    for (k, hits) in out[mi].iter_mut().enumerate() {
                        for (mu, p) in pats.iter().enumerate() {
                            let mut r = rng(cfg.seed, &[rep as u64, k as u64, mu as u64]);
                            // Draw the turn anyway, so both modes flip the same cells.
                            let _turn = r.random_range(0..4u8);
                            let mut b = p.clone();
                            flip_random(&mut b, k, &mut r);
                            let x = Bits::from_bools(&b);
                            engine.recall_into(x.words(), y.words_mut(), &rcfg, &mut scratch);
                            if y == bits[mu] {
                                *hits += 1;
                            }
                        }
                    }
                }
            }
            progress(1);
            Ok(out)
        })
        .collect::<anyhow::Result<_>>()?;
    let mut rows = Vec::new();
    for (mi, m) in cfg.methods.iter().enumerate() {
        for k in 0..=cfg.max_flips {
            let v: Vec<f64> = counts.iter().map(|c| c[mi][k] as f64).collect();
            let (mean, std) = mean_std(&v);
            rows.push(NoiseRow {
                method: m.to_string(),
                flipped: k,
                mean_correct: mean,
                std_correct: std,
                patterns: k_count,
                reps: cfg.reps,
            });
        }
    }
    Ok(rows)
}

/// Wilson score interval at 95 % for `x` successes out of `n`.
pub fn wilson95(x: u64, n: u64) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let z = 1.959_963_984_540_054f64;
    let n = n as f64;
    let p = x as f64 / n;
    let d = 1.0 + z * z / n;
    let c = (p + z * z / (2.0 * n)) / d;
    let h = z * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt() / d;
    ((c - h).max(0.0), (c + h).min(1.0))
}

/// `hopdrone experiment false-accept`.
#[derive(Debug, Clone, PartialEq)]
pub struct FalseAcceptConfig {
    /// The patterns stored.
    pub set: PatternSet,
    /// The engines compared.
    pub methods: Vec<Method>,
    /// Random inputs tried per engine.
    pub inputs: u64,
    /// Seed of every draw, so a run repeats.
    pub seed: u64,
    /// Try the four rotations (as the recognizer does); false = upright only, as the paper did.
    pub rotations: bool,
}

/// One CSV row: `method,radius,inputs,accepted,rate,lower95,upper95`.
#[derive(Debug, Clone, PartialEq)]
pub struct FalseAcceptRow {
    /// The engine and its passes.
    pub method: String,
    /// Acceptance radius, bits.
    pub radius: usize,
    /// Inputs tried.
    pub inputs: u64,
    /// Inputs accepted as a pattern.
    pub accepted: u64,
    /// Accepted / inputs.
    pub rate: f64,
    /// Lower end of the 95 % Wilson interval.
    pub lower95: f64,
    /// Upper end of the 95 % Wilson interval.
    pub upper95: f64,
}

/// The CSV header of [`FalseAcceptRow::csv`].
pub const FALSE_ACCEPT_HEADER: &str = "method,radius,inputs,accepted,rate,lower95,upper95";

impl FalseAcceptRow {
    /// The row as CSV.
    pub fn csv(&self) -> String {
        format!(
            "{},{},{},{},{:.3e},{:.3e},{:.3e}",
            self.method,
            self.radius,
            self.inputs,
            self.accepted,
            self.rate,
            self.lower95,
            self.upper95
        )
    }
}

/// Rate at which uniformly random inputs are accepted, per method and radius. Each input is
/// recognised once per method with an unlimited radius; it is accepted at radius r exactly when
/// that answer is known at distance ≤ r (the nearest candidate is the same for every radius).
/// `progress` is called per block of 10 000 inputs.
pub fn false_accept(
    cfg: &FalseAcceptConfig,
    radii: &[usize],
    progress: &(dyn Fn(u64) + Sync),
) -> anyhow::Result<Vec<FalseAcceptRow>> {
    let n = cfg.set.size.cells();
    let mut recs = Vec::new();
    for m in &cfg.methods {
        let mut r = Recognizer::new(
            cfg.set.clone(),
            RecognizerConfig {
                engine: m.kind,
                recall: m.recall_config(),
                radius: Some(n),
            },
        )
        .with_context(|| format!("building {m}"))?;
        if !cfg.rotations {
            r = r.upright_only();
        }
        recs.push(r);
    }
    const BLOCK: u64 = 10_000;
    let blocks = cfg.inputs.div_ceil(BLOCK);
    let size = cfg.set.size;
    let hist: Vec<Vec<u64>> = (0..blocks)
        .into_par_iter()
        .map(|b| {
            let mut r = rng(cfg.seed, &[b, 0xFA]);
            let mut h = vec![vec![0u64; n + 1]; recs.len()];
            let mut scratch = Scratch::new();
            let count = BLOCK.min(cfg.inputs - b * BLOCK);
            for _ in 0..count {
                let g = BitGrid::new(size, (0..n).map(|_| r.random::<bool>()).collect())
                    .expect("size matches");
                for (mi, rec) in recs.iter().enumerate() {
                    if let Recognition::Known { distance, .. } =
                        rec.recognize_with(&g, &mut scratch)
                    {
                        h[mi][distance] += 1;
                    }
                }
            }
            progress(1);
            h
        })
        .reduce(
            || vec![vec![0u64; n + 1]; recs.len()],
            |mut a, b| {
                for (x, y) in a.iter_mut().zip(b) {
                    for (p, q) in x.iter_mut().zip(y) {
                        *p += q;
                    }
                }
                a
            },
        );
    let mut rows = Vec::new();
    for (mi, m) in cfg.methods.iter().enumerate() {
        for &radius in radii {
            let accepted: u64 = hist[mi][..=radius.min(n)].iter().sum();
            let (lo, hi) = wilson95(accepted, cfg.inputs);
            rows.push(FalseAcceptRow {
                method: m.to_string(),
                radius,
                inputs: cfg.inputs,
                accepted,
                rate: accepted as f64 / cfg.inputs as f64,
                lower95: lo,
                upper95: hi,
            });
        }
    }
    Ok(rows)
}

/// `hopdrone experiment capacity`.
#[derive(Debug, Clone, PartialEq)]
pub struct CapacityConfig {
    /// Network sizes, bits.
    pub neurons: Vec<usize>,
    /// Numbers of patterns stored.
    pub patterns: Vec<usize>,
    /// The engines compared.
    pub methods: Vec<Method>,
    /// Random pattern sets per cell.
    pub sets: usize,
    /// Noisy inputs per flip level (spread over the sets and their patterns).
    pub trials: usize,
    /// Fraction correct that a flip level must reach (0.99 in the issue).
    pub threshold: f64,
    /// Seed of every draw, so a run repeats.
    pub seed: u64,
}

/// One CSV row: `method,neurons,patterns,load,iterations,recall_radius,radius_fraction,ns_per_recall,trials`.
/// `recall_radius` is −1 when even the undisturbed patterns are below the threshold.
#[derive(Debug, Clone, PartialEq)]
pub struct CapacityRow {
    /// The engine.
    pub method: String,
    /// Neurons.
    pub neurons: usize,
    /// Patterns stored.
    pub patterns: usize,
    /// Recall passes.
    pub iterations: u32,
    /// Most flipped bits still recalled at the threshold, or −1.
    pub recall_radius: i64,
    /// Median time of one recall, nanoseconds.
    pub ns_per_recall: f64,
    /// Noisy inputs per flip level.
    pub trials: usize,
}

/// The CSV header of [`CapacityRow::csv`].
pub const CAPACITY_HEADER: &str =
    "method,neurons,patterns,load,iterations,recall_radius,radius_fraction,ns_per_recall,trials";

impl CapacityRow {
    /// The row as CSV.
    pub fn csv(&self) -> String {
        format!(
            "{},{},{},{:.4},{},{},{:.4},{:.0},{}",
            self.method,
            self.neurons,
            self.patterns,
            self.patterns as f64 / self.neurons as f64,
            self.iterations,
            self.recall_radius,
            self.recall_radius.max(0) as f64 / self.neurons as f64,
            self.ns_per_recall,
            self.trials
        )
    }
}

/// Median, robust to the preemptions of a shared machine.
fn median(v: &mut [u64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let mid = v.len() / 2;
    let (_, m, _) = v.select_nth_unstable(mid);
    *m as f64
}

/// The recall radius (largest k such that every level 0, step, …, k is ≥ threshold correct, with
/// step = ⌈N/100⌉) and the median time per recall, for each method × N × K. Cells run in parallel;
/// cells that a rule cannot hold (pseudo-inverse with K > N) are skipped. `progress` is called
/// once per cell.
pub fn capacity(
    cfg: &CapacityConfig,
    progress: &(dyn Fn(u64) + Sync),
) -> anyhow::Result<Vec<CapacityRow>> {
    let mut cells = Vec::new();
    for (mi, m) in cfg.methods.iter().enumerate() {
        for &n in &cfg.neurons {
            for &k in &cfg.patterns {
                if k == 0 || n == 0 {
                    bail!("neurons and patterns must be positive");
                }
                if matches!(
                    m.kind,
                    EngineKind::Hopfield(crate::hopfield::Rule::PseudoInverse)
                ) && k >= n
                {
                    continue;
                }
                cells.push((mi, n, k));
            }
        }
    }
    // Largest cells first so the parallel tail is short.
    cells.sort_by_key(|&(_, n, k)| std::cmp::Reverse(n * n * k));
    let mut rows: Vec<CapacityRow> = cells
        .par_iter()
        .map(|&(mi, n, k)| -> anyhow::Result<CapacityRow> {
            let m = cfg.methods[mi];
            let rcfg = m.recall_config();
            let sets: Vec<(Vec<Bits>, Engine)> = (0..cfg.sets.max(1))
                .map(|s| -> anyhow::Result<_> {
                    let mut r = rng(cfg.seed, &[n as u64, k as u64, s as u64, 0xCA]);
                    let pats: Vec<Bits> = (0..k).map(|_| Bits::random(n, &mut r)).collect();
                    let e = Engine::new(m.kind, &pats)
                        .with_context(|| format!("building {m} for N={n} K={k}"))?;
                    Ok((pats, e))
                })
                .collect::<anyhow::Result<_>>()?;
            let step = n.div_ceil(100).max(1);
            let per_level = cfg.trials.max(1);
            let mut scratch = Scratch::new();
            let mut out = Bits::zeros(n);
            let mut radius: i64 = -1;
            let mut times: Vec<u64> = Vec::new();
            let mut flips = 0;
            while flips <= n / 2 {
                let mut correct = 0usize;
                for t in 0..per_level {
                    let (pats, engine) = &sets[t % sets.len()];
                    let mu = (t / sets.len()) % k;
                    let mut r = rng(cfg.seed, &[n as u64, k as u64, flips as u64, t as u64]);
                    let mut x = pats[mu].clone();
                    for i in rand::seq::index::sample(&mut r, n, flips) {
                        x.flip(i);
                    }
                    let t0 = Instant::now();
                    engine.recall_into(x.words(), out.words_mut(), &rcfg, &mut scratch);
                    times.push(t0.elapsed().as_nanos() as u64);
                    if out == pats[mu] {
                        correct += 1;
                    }
                }
                if (correct as f64) < cfg.threshold * per_level as f64 {
                    break;
                }
                radius = flips as i64;
                flips += step;
            }
            progress(1);
            Ok(CapacityRow {
                method: m.to_string(),
                neurons: n,
                patterns: k,
                iterations: m.iterations,
                recall_radius: radius,
                ns_per_recall: median(&mut times),
                trials: per_level,
            })
        })
        .collect::<anyhow::Result<_>>()?;
    let order = |r: &CapacityRow| {
        (
            cfg.methods.iter().position(|m| m.to_string() == r.method),
            r.neurons,
            r.patterns,
        )
    };
    rows.sort_by_key(order);
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_interval_brackets_the_rate() {
        let (lo, hi) = wilson95(0, 1_000_000);
        assert!(lo < 1e-12);
        assert!(hi > 3.0e-6 && hi < 4.0e-6, "{hi}");
        let (lo, hi) = wilson95(50, 100);
        assert!(lo < 0.5 && hi > 0.5 && hi - lo < 0.21);
    }

    #[test]
    fn sub_seeds_differ_per_part() {
        assert_ne!(sub_seed(1, &[0, 1]), sub_seed(1, &[1, 0]));
        assert_ne!(sub_seed(1, &[0]), sub_seed(2, &[0]));
        assert_eq!(sub_seed(3, &[4, 5]), sub_seed(3, &[4, 5]));
    }
}

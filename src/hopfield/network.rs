//! The classic Hopfield network: learning rules, synchronous and asynchronous recall, energy.

use rand::seq::SliceRandom;
use rand::SeedableRng;
use rayon::prelude::*;

pub use super::bits::TieRule;
use super::bits::{self, threshold_into, words_for, Bits};
use super::packed::{PatternStore, PAR_NEURONS};
use super::HopfieldError;

/// How the weights are learned from the patterns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Rule {
    /// W = (1/N) Σ ξξᵀ, zero diagonal: exactly the paper's rule. Capacity about 0.14·N.
    Hebbian,
    /// Storkey's incremental rule (1997): higher capacity and larger basins than Hebbian.
    Storkey,
    /// The projection (pseudo-inverse) rule: every independent set of up to N patterns is stable.
    PseudoInverse,
}

impl Rule {
    /// The name used on the command line and in CSV columns.
    pub fn name(&self) -> &'static str {
        match self {
            Rule::Hebbian => "hebbian",
            Rule::Storkey => "storkey",
            Rule::PseudoInverse => "pinv",
        }
    }
}

/// Update schedule.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Update {
    /// Every neuron at once from the previous state (the paper's recurrent passes).
    #[default]
    Synchronous,
    /// One neuron at a time in a random order, reshuffled each sweep; the seed makes it repeatable.
    /// Energy never increases, so it always converges.
    Asynchronous {
        /// Seed of the update order.
        seed: u64,
    },
}

/// Recall parameters. One iteration is one synchronous pass or one asynchronous sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct RecallConfig {
    /// Recall stops here even if the state still changes (then `converged` is false).
    pub max_iterations: u32,
    /// What a local field of exactly 0 sets the neuron to.
    pub tie: TieRule,
    /// Synchronous or asynchronous updates.
    pub update: Update,
}

impl Default for RecallConfig {
    /// Five synchronous passes, ties to +1: the paper's best setting.
    fn default() -> Self {
        RecallConfig {
            max_iterations: 5,
            tie: TieRule::Plus,
            update: Update::Synchronous,
        }
    }
}

impl RecallConfig {
    /// Up to `max_iterations` synchronous passes, ties to +1: the paper's recall.
    pub fn passes(max_iterations: u32) -> Self {
        RecallConfig {
            max_iterations,
            ..Default::default()
        }
    }
}

/// What a recall did. The final state is written to the caller's buffer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RecallStats {
    /// Passes (or sweeps) computed, including the one that found the fixed point.
    pub iterations: u32,
    /// The last pass left the state unchanged.
    pub converged: bool,
    /// Energy of the final state (the engine's own energy function).
    pub energy: f64,
}

/// Reusable buffers so that a recall allocates nothing once they have grown to size.
#[derive(Debug, Clone, Default)]
pub struct Scratch {
    pub(crate) cur: Vec<u64>,
    pub(crate) next: Vec<u64>,
    pub(crate) m: Vec<i32>,
    pub(crate) hi: Vec<i32>,
    pub(crate) hf: Vec<f32>,
    pub(crate) spins: Vec<f32>,
    pub(crate) order: Vec<u32>,
    pub(crate) p: Vec<f32>,
    pub(crate) cand: Vec<u64>,
    pub(crate) out: Vec<u64>,
}

impl Scratch {
    /// Empty buffers; they grow to the network's size on first use and are reused after.
    pub fn new() -> Self {
        Self::default()
    }
    /// Grows the buffers for `n` neurons and `k` patterns (no-op when already large enough).
    pub(crate) fn ensure(&mut self, n: usize, k: usize) {
        let w = words_for(n);
        for v in [&mut self.cur, &mut self.next, &mut self.cand, &mut self.out] {
            if v.len() < w {
                v.resize(w, 0);
            }
        }
        if self.m.len() < k {
            self.m.resize(k, 0);
            self.p.resize(k, 0.0);
        }
        if self.hi.len() < n {
            self.hi.resize(n, 0);
            self.hf.resize(n, 0.0);
            self.spins.resize(n, 0.0);
        }
    }
}

/// How the field is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Backend {
    /// Hebbian from pattern overlaps with popcount, O(N·K), exact integers.
    Packed,
    /// A dense f32 weight matrix, O(N²) for the first pass, then updated per changed neuron.
    Dense,
}

/// Symmetric N×N weights with zero diagonal, row-major.
#[derive(Debug, Clone)]
struct Weights {
    w: Vec<f32>,
    /// |h| ≤ eps counts as a tie (0 for integer-valued weights, where sums are exact).
    eps: f32,
    /// Energy is −½·scale·xᵀWx (Hebbian weights are stored as N·W so that f32 sums stay exact).
    scale: f64,
}

/// A Hopfield network over N bipolar neurons holding K patterns.
#[derive(Debug, Clone)]
pub struct Network {
    rule: Rule,
    store: PatternStore,
    weights: Option<Weights>,
}

impl Network {
    /// Learns `patterns` with `rule`. Hebbian uses the packed backend; the others dense weights.
    pub fn new(rule: Rule, patterns: &[Bits]) -> Result<Self, HopfieldError> {
        let backend = match rule {
            Rule::Hebbian => Backend::Packed,
            _ => Backend::Dense,
        };
        Self::with_backend(rule, patterns, backend)
    }

    /// As [`Network::new`] with a chosen backend (`Dense` for Hebbian is the reference the
    /// packed path is tested against; `Packed` exists only for Hebbian).
    pub fn with_backend(
        rule: Rule,
        patterns: &[Bits],
        backend: Backend,
    ) -> Result<Self, HopfieldError> {
        let n = check_patterns(patterns)?;
        let k = patterns.len();
        let store = PatternStore::new(n, patterns);
        let weights = match (rule, backend) {
            (Rule::Hebbian, Backend::Packed) => None,
            (_, Backend::Packed) => {
                return Err(HopfieldError::Unsupported(format!(
                    "the packed backend computes only the Hebbian rule, not {}",
                    rule.name()
                )))
            }
            (Rule::Hebbian, Backend::Dense) => Some(hebbian_weights(&store)),
            (Rule::Storkey, Backend::Dense) => Some(storkey_weights(&store)),
            (Rule::PseudoInverse, Backend::Dense) => {
                if k > n {
                    return Err(HopfieldError::TooManyPatterns {
                        rule: "pseudo-inverse",
                        patterns: k,
                        limit: n,
                    });
                }
                Some(pinv_weights(&store)?)
            }
        };
        Ok(Network {
            rule,
            store,
            weights,
        })
    }

    /// The rule the weights were learned with.
    pub fn rule(&self) -> Rule {
        self.rule
    }
    /// Which inner loop recall runs (chosen from the weights' size).
    pub fn backend(&self) -> Backend {
        if self.weights.is_some() {
            Backend::Dense
        } else {
            Backend::Packed
        }
    }
    /// Neurons in the network.
    pub fn neurons(&self) -> usize {
        self.store.neurons()
    }
    /// The stored patterns.
    pub fn patterns(&self) -> &PatternStore {
        &self.store
    }

    /// The weight W_ij as the rule defines it (Hebbian includes the 1/N), for inspection.
    pub fn weight(&self, i: usize, j: usize) -> f64 {
        let n = self.neurons();
        match &self.weights {
            Some(w) => {
                let v = w.w[i * n + j] as f64;
                if self.rule == Rule::Hebbian {
                    v / n as f64
                } else {
                    v
                }
            }
            None => {
                if i == j {
                    return 0.0;
                }
                let s: i32 = (0..self.store.len())
                    .map(|mu| self.store.spin(mu, i) * self.store.spin(mu, j))
                    .sum();
                s as f64 / n as f64
            }
        }
    }

    /// Energy −½ xᵀWx of a state (no thresholds).
    pub fn energy(&self, x: &[u64]) -> f64 {
        let mut s = Scratch::new();
        s.ensure(self.neurons(), self.store.len());
        self.energy_with(x, &mut s)
    }

    fn energy_with(&self, x: &[u64], s: &mut Scratch) -> f64 {
        match &self.weights {
            None => {
                let k = self.store.len();
                self.store.overlaps_into(x, &mut s.m[..k]);
                self.store.hebbian_energy(&s.m[..k])
            }
            Some(w) => {
                let n = self.neurons();
                spins_into(x, &mut s.spins[..n]);
                dense_field(&w.w, n, &s.spins[..n], &mut s.hf[..n]);
                dense_energy(w, &s.spins[..n], &s.hf[..n])
            }
        }
    }

    /// Recalls from `input` into `out` (both `words_for(N)` words). Allocates nothing once
    /// `scratch` has grown.
    pub fn recall_into(
        &self,
        input: &[u64],
        out: &mut [u64],
        cfg: &RecallConfig,
        scratch: &mut Scratch,
    ) -> RecallStats {
        match cfg.update {
            Update::Synchronous => self.recall_sync(input, out, cfg, scratch),
            Update::Asynchronous { seed } => {
                self.recall_async_observed(input, out, cfg, seed, scratch, |_| {})
            }
        }
    }

    /// Convenience form that allocates its own buffers.
    pub fn recall(&self, input: &Bits, cfg: &RecallConfig) -> (Bits, RecallStats) {
        let mut out = Bits::zeros(self.neurons());
        let mut s = Scratch::new();
        let st = self.recall_into(input.words(), out.words_mut(), cfg, &mut s);
        (out, st)
    }

    fn recall_sync(
        &self,
        input: &[u64],
        out: &mut [u64],
        cfg: &RecallConfig,
        s: &mut Scratch,
    ) -> RecallStats {
        let n = self.neurons();
        let k = self.store.len();
        let w = words_for(n);
        s.ensure(n, k);
        s.cur[..w].copy_from_slice(&input[..w]);
        let mut iterations = 0;
        let mut converged = false;
        match &self.weights {
            None => {
                for it in 1..=cfg.max_iterations {
                    iterations = it;
                    let changes = self.store.hebbian_pass(
                        &s.cur[..w],
                        &mut s.m[..k],
                        &mut s.hi[..n],
                        cfg.tie,
                        &mut s.next[..w],
                    );
                    if changes == 0 {
                        converged = true;
                        break;
                    }
                    std::mem::swap(&mut s.cur, &mut s.next);
                }
                out[..w].copy_from_slice(&s.cur[..w]);
                let energy = if converged {
                    self.store.hebbian_energy(&s.m[..k])
                } else {
                    self.store.overlaps_into(&s.cur[..w], &mut s.m[..k]);
                    self.store.hebbian_energy(&s.m[..k])
                };
                RecallStats {
                    iterations,
                    converged,
                    energy,
                }
            }
            Some(wt) => {
                spins_into(&s.cur[..w], &mut s.spins[..n]);
                let mut field_valid = false;
                for it in 1..=cfg.max_iterations {
                    iterations = it;
                    if !field_valid {
                        dense_field(&wt.w, n, &s.spins[..n], &mut s.hf[..n]);
                    }
                    let changes =
                        threshold_into(&s.hf[..n], wt.eps, cfg.tie, &s.cur[..w], &mut s.next[..w]);
                    if changes == 0 {
                        converged = true;
                        break;
                    }
                    // Update the field for the new state from the changed neurons only, unless
                    // so many changed that a fresh product is cheaper (and free of drift).
                    field_valid = changes * 8 <= n;
                    for wi in 0..w {
                        let mut diff = s.cur[wi] ^ s.next[wi];
                        while diff != 0 {
                            let j = wi * 64 + diff.trailing_zeros() as usize;
                            diff &= diff - 1;
                            let new = if bits::get(&s.next[..w], j) {
                                1.0
                            } else {
                                -1.0
                            };
                            s.spins[j] = new;
                            if field_valid {
                                let row = &wt.w[j * n..(j + 1) * n];
                                let d = 2.0 * new;
                                for (h, &wv) in s.hf[..n].iter_mut().zip(row) {
                                    *h += d * wv;
                                }
                            }
                        }
                    }
                    std::mem::swap(&mut s.cur, &mut s.next);
                }
                out[..w].copy_from_slice(&s.cur[..w]);
                if !converged {
                    dense_field(&wt.w, n, &s.spins[..n], &mut s.hf[..n]);
                }
                let energy = dense_energy(wt, &s.spins[..n], &s.hf[..n]);
                RecallStats {
                    iterations,
                    converged,
                    energy,
                }
            }
        }
    }

    /// Asynchronous recall that calls `on_flip(state)` after every single-neuron change (the
    /// tests use it to check that energy never increases).
    pub fn recall_async_observed<F: FnMut(&[u64])>(
        &self,
        input: &[u64],
        out: &mut [u64],
        cfg: &RecallConfig,
        seed: u64,
        s: &mut Scratch,
        mut on_flip: F,
    ) -> RecallStats {
        let n = self.neurons();
        let k = self.store.len();
        let w = words_for(n);
        s.ensure(n, k);
        s.cur[..w].copy_from_slice(&input[..w]);
        if s.order.len() != n {
            s.order.clear();
            s.order.extend(0..n as u32);
        }
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let mut iterations = 0;
        let mut converged = false;
        let decide = |h_pos: bool, h_neg: bool, cur: bool| -> bool {
            if h_pos {
                true
            } else if h_neg {
                false
            } else {
                match cfg.tie {
                    TieRule::Plus => true,
                    TieRule::Minus => false,
                    TieRule::Keep => cur,
                }
            }
        };
        // Start every call from the same order so results depend only on the seed.
        for (i, o) in s.order.iter_mut().enumerate() {
            *o = i as u32;
        }
        match &self.weights {
            None => {
                let kk = k as i32;
                self.store.overlaps_into(&s.cur[..w], &mut s.m[..k]);
                for it in 1..=cfg.max_iterations {
                    iterations = it;
                    s.order.shuffle(&mut rng);
                    let mut flips = 0;
                    for idx in 0..n {
                        let i = s.order[idx] as usize;
                        let cur = bits::get(&s.cur[..w], i);
                        let mut h: i32 = 0;
                        for mu in 0..k {
                            h += s.m[mu] * self.store.spin(mu, i);
                        }
                        h -= if cur { kk } else { -kk };
                        let new = decide(h > 0, h < 0, cur);
                        if new != cur {
                            flips += 1;
                            bits::set(&mut s.cur[..w], i, new);
                            let d = if new { 2 } else { -2 };
                            for mu in 0..k {
                                s.m[mu] += d * self.store.spin(mu, i);
                            }
                            on_flip(&s.cur[..w]);
                        }
                    }
                    if flips == 0 {
                        converged = true;
                        break;
                    }
                }
                out[..w].copy_from_slice(&s.cur[..w]);
                RecallStats {
                    iterations,
                    converged,
                    energy: self.store.hebbian_energy(&s.m[..k]),
                }
            }
            Some(wt) => {
                spins_into(&s.cur[..w], &mut s.spins[..n]);
                dense_field(&wt.w, n, &s.spins[..n], &mut s.hf[..n]);
                for it in 1..=cfg.max_iterations {
                    iterations = it;
                    s.order.shuffle(&mut rng);
                    let mut flips = 0;
                    for idx in 0..n {
                        let i = s.order[idx] as usize;
                        let cur = bits::get(&s.cur[..w], i);
                        let h = s.hf[i];
                        let new = decide(h > wt.eps, h < -wt.eps, cur);
                        if new != cur {
                            flips += 1;
                            bits::set(&mut s.cur[..w], i, new);
                            let v = if new { 1.0 } else { -1.0 };
                            s.spins[i] = v;
                            let row = &wt.w[i * n..(i + 1) * n];
                            for (hh, &wv) in s.hf[..n].iter_mut().zip(row) {
                                *hh += 2.0 * v * wv;
                            }
                            on_flip(&s.cur[..w]);
                        }
                    }
                    if flips == 0 {
                        converged = true;
                        break;
                    }
                }
                out[..w].copy_from_slice(&s.cur[..w]);
                dense_field(&wt.w, n, &s.spins[..n], &mut s.hf[..n]);
                RecallStats {
                    iterations,
                    converged,
                    energy: dense_energy(wt, &s.spins[..n], &s.hf[..n]),
                }
            }
        }
    }
}

/// All patterns the same, non-zero length; returns N.
pub(crate) fn check_patterns(patterns: &[Bits]) -> Result<usize, HopfieldError> {
    let first = patterns.first().ok_or(HopfieldError::NoPatterns)?;
    let n = first.len();
    if n == 0 {
        return Err(HopfieldError::NoPatterns);
    }
    for (i, p) in patterns.iter().enumerate() {
        if p.len() != n {
            return Err(HopfieldError::LengthMismatch {
                index: i,
                expected: n,
                got: p.len(),
            });
        }
    }
    Ok(n)
}

fn spins_into(x: &[u64], spins: &mut [f32]) {
    for (i, s) in spins.iter_mut().enumerate() {
        *s = if bits::get(x, i) { 1.0 } else { -1.0 };
    }
}

fn dense_field(w: &[f32], n: usize, spins: &[f32], h: &mut [f32]) {
    #[cfg(target_arch = "x86_64")]
    if bits::simd() {
        // SAFETY: AVX2 is present (checked just above). Same operations in the same order as
        // the portable build, so the results are identical.
        return unsafe { dense_field_simd(w, n, spins, h) };
    }
    dense_field_impl(w, n, spins, h)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "popcnt,avx2")]
fn dense_field_simd(w: &[f32], n: usize, spins: &[f32], h: &mut [f32]) {
    dense_field_impl(w, n, spins, h)
}

#[inline(always)]
fn dense_field_impl(w: &[f32], n: usize, spins: &[f32], h: &mut [f32]) {
    let row = |i: usize| -> f32 {
        let r = &w[i * n..(i + 1) * n];
        // Eight partial sums let the compiler vectorise without reassociating.
        let mut acc = [0f32; 8];
        let mut chunks = r.chunks_exact(8).zip(spins.chunks_exact(8));
        for (a, b) in &mut chunks {
            for l in 0..8 {
                acc[l] += a[l] * b[l];
            }
        }
        let tail = n - n % 8;
        let mut t: f32 = acc.iter().sum();
        for j in tail..n {
            t += r[j] * spins[j];
        }
        t
    };
    if n >= PAR_NEURONS {
        h[..n]
            .par_iter_mut()
            .enumerate()
            .for_each(|(i, v)| *v = row(i));
    } else {
        for (i, v) in h[..n].iter_mut().enumerate() {
            *v = row(i);
        }
    }
}

fn dense_energy(w: &Weights, spins: &[f32], h: &[f32]) -> f64 {
    let xh: f64 = spins
        .iter()
        .zip(h)
        .map(|(&s, &v)| s as f64 * v as f64)
        .sum();
    -0.5 * w.scale * xh
}

fn hebbian_weights(store: &PatternStore) -> Weights {
    let n = store.neurons();
    let k = store.len();
    let mut w = vec![0f32; n * n];
    for i in 0..n {
        for j in 0..n {
            if i != j {
                let s: i32 = (0..k).map(|mu| store.spin(mu, i) * store.spin(mu, j)).sum();
                w[i * n + j] = s as f32;
            }
        }
    }
    Weights {
        w,
        eps: 0.0,
        scale: 1.0 / n as f64,
    }
}

fn float_weights(w64: Vec<f64>, n: usize) -> Weights {
    let max_row = (0..n)
        .map(|i| w64[i * n..(i + 1) * n].iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    Weights {
        w: w64.iter().map(|&v| v as f32).collect(),
        eps: (max_row * 1e-5) as f32,
        scale: 1.0,
    }
}

fn storkey_weights(store: &PatternStore) -> Weights {
    let n = store.neurons();
    let nf = n as f64;
    let mut w = vec![0f64; n * n];
    let mut xi = vec![0f64; n];
    let mut h = vec![0f64; n];
    for mu in 0..store.len() {
        for (i, x) in xi.iter_mut().enumerate() {
            *x = store.spin(mu, i) as f64;
        }
        for i in 0..n {
            h[i] = w[i * n..(i + 1) * n]
                .iter()
                .zip(&xi)
                .map(|(a, b)| a * b)
                .sum();
        }
        // h_ij = Σ_{k≠i,j} w_ik ξ_k = h_i − w_ij ξ_j (the diagonal is zero).
        let old = w.clone();
        for i in 0..n {
            for j in 0..n {
                if i == j {
                    continue;
                }
                let hij = h[i] - old[i * n + j] * xi[j];
                let hji = h[j] - old[j * n + i] * xi[i];
                w[i * n + j] += (xi[i] * xi[j] - xi[i] * hji - hij * xi[j]) / nf;
            }
        }
    }
    float_weights(w, n)
}

fn pinv_weights(store: &PatternStore) -> Result<Weights, HopfieldError> {
    let n = store.neurons();
    let k = store.len();
    // C = XᵀX (K×K), inverted by Gauss–Jordan with partial pivoting.
    let mut c = vec![0f64; k * k];
    for a in 0..k {
        for b in 0..k {
            c[a * k + b] = bits::overlap(store.pattern(a), store.pattern(b), n) as f64;
        }
    }
    let inv = invert(&mut c, k).ok_or(HopfieldError::DependentPatterns)?;
    // A = X C⁻¹ (N×K), W = A Xᵀ with zero diagonal.
    let mut a = vec![0f64; n * k];
    for i in 0..n {
        for nu in 0..k {
            a[i * k + nu] = (0..k)
                .map(|mu| store.spin(mu, i) as f64 * inv[mu * k + nu])
                .sum();
        }
    }
    let mut w = vec![0f64; n * n];
    for i in 0..n {
        for j in 0..n {
            if i != j {
                w[i * n + j] = (0..k)
                    .map(|nu| a[i * k + nu] * store.spin(nu, j) as f64)
                    .sum();
            }
        }
    }
    Ok(float_weights(w, n))
}

fn invert(m: &mut [f64], k: usize) -> Option<Vec<f64>> {
    let mut inv = vec![0f64; k * k];
    for i in 0..k {
        inv[i * k + i] = 1.0;
    }
    let scale = m.iter().fold(0f64, |a, v| a.max(v.abs())).max(1.0);
    for col in 0..k {
        let piv =
            (col..k).max_by(|&a, &b| m[a * k + col].abs().total_cmp(&m[b * k + col].abs()))?;
        if m[piv * k + col].abs() < 1e-9 * scale {
            return None;
        }
        if piv != col {
            for j in 0..k {
                m.swap(piv * k + j, col * k + j);
                inv.swap(piv * k + j, col * k + j);
            }
        }
        let p = m[col * k + col];
        for j in 0..k {
            m[col * k + j] /= p;
            inv[col * k + j] /= p;
        }
        for r in 0..k {
            if r != col {
                let f = m[r * k + col];
                if f != 0.0 {
                    for j in 0..k {
                        m[r * k + j] -= f * m[col * k + j];
                        inv[r * k + j] -= f * inv[col * k + j];
                    }
                }
            }
        }
    }
    Some(inv)
}

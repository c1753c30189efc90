//! The stored patterns in two layouts, and the bit-packed Hebbian fast path.
//!
//! Hebbian weights W = (1/N) Σ ξξᵀ with zero diagonal never need to exist: the field is
//! N·(W·x)ᵢ = Σ_μ ξ_μᵢ (ξ_μ·x) − K·xᵢ, where each overlap ξ_μ·x is N − 2·popcount(ξ_μ ⊕ x).
//! That is O(N·K) integer work instead of O(N²), and exact (no rounding, so ties are real ties).

use rayon::prelude::*;

use super::bits::{self, threshold_into, words_for, Bits, TieRule};

/// Networks at least this large compute one field in parallel; smaller ones stay on one thread.
pub const PAR_NEURONS: usize = 1024;

/// K patterns of N neurons: packed words (for overlaps and comparisons) and sign masks
/// (0 for +1, −1 for −1: `(m ^ mask) − mask` is `±m` without a multiply, so the loops vectorise).
#[derive(Debug, Clone)]
pub struct PatternStore {
    n: usize,
    wpp: usize,
    packed: Vec<u64>,
    masks: Vec<i32>,
}

impl PatternStore {
    /// Patterns must all have `n` neurons (checked by the callers that take outside input).
    pub fn new(n: usize, patterns: &[Bits]) -> Self {
        let wpp = words_for(n);
        let mut packed = Vec::with_capacity(wpp * patterns.len());
        let mut masks = Vec::with_capacity(n * patterns.len());
        for p in patterns {
            assert_eq!(p.len(), n, "pattern length must equal the neuron count");
            packed.extend_from_slice(p.words());
            masks.extend((0..n).map(|i| if p.get(i) { 0 } else { -1 }));
        }
        PatternStore {
            n,
            wpp,
            packed,
            masks,
        }
    }

    /// Neurons per pattern.
    pub fn neurons(&self) -> usize {
        self.n
    }
    /// 64-bit words per pattern.
    pub fn words_per_pattern(&self) -> usize {
        self.wpp
    }
    /// Patterns stored.
    pub fn len(&self) -> usize {
        self.masks.len() / self.n.max(1)
    }
    /// Whether no pattern is stored.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Pattern μ, packed.
    pub fn pattern(&self, mu: usize) -> &[u64] {
        &self.packed[mu * self.wpp..(mu + 1) * self.wpp]
    }
    /// Sign masks of pattern μ (0 = +1, −1 = −1).
    pub fn masks(&self, mu: usize) -> &[i32] {
        &self.masks[mu * self.n..(mu + 1) * self.n]
    }
    /// Spin of neuron i in pattern μ.
    pub fn spin(&self, mu: usize, i: usize) -> i32 {
        1 + 2 * self.masks[mu * self.n + i]
    }

    /// Overlaps ξ_μ·x for every pattern.
    pub fn overlaps_into(&self, x: &[u64], out: &mut [i32]) {
        if self.wpp <= 4 && out.len() <= 64 {
            let mut d = [0u32; 64];
            let k = out.len();
            bits::hamming_rows(x, &self.packed[..k * self.wpp], self.wpp, &mut d[..k]);
            for (o, &h) in out.iter_mut().zip(&d[..k]) {
                *o = self.n as i32 - 2 * h as i32;
            }
            return;
        }
        for (mu, o) in out.iter_mut().enumerate() {
            *o = bits::overlap(self.pattern(mu), x, self.n);
        }
    }

    /// All patterns packed back to back (`words_per_pattern` words each).
    pub fn packed(&self) -> &[u64] {
        &self.packed
    }

    /// Index of the stored pattern equal to `x`, if any.
    pub fn find(&self, x: &[u64]) -> Option<usize> {
        (0..self.len()).find(|&mu| self.pattern(mu) == x)
    }

    /// Index and Hamming distance of the nearest stored pattern (lowest index on ties).
    pub fn nearest(&self, x: &[u64]) -> (usize, usize) {
        let mut best = (0, usize::MAX);
        for mu in 0..self.len() {
            let d = bits::hamming(self.pattern(mu), x);
            if d < best.1 {
                best = (mu, d);
            }
        }
        best
    }

    /// Σ_μ m_μ ξ_μᵢ for every neuron (integer, exact), given the overlaps `m`.
    pub fn combine_into(&self, m: &[i32], field: &mut [i32]) {
        let n = self.n;
        let chunk = |start: usize, out: &mut [i32]| {
            #[cfg(target_arch = "x86_64")]
            if bits::simd() {
                // SAFETY: AVX2 is present (checked just above).
                return unsafe { combine_simd(&self.masks, n, m, start, out) };
            }
            combine_impl(&self.masks, n, m, start, out)
        };
        if n >= PAR_NEURONS {
            field[..n]
                .par_chunks_mut(256)
                .enumerate()
                .for_each(|(c, out)| chunk(c * 256, out));
        } else {
            chunk(0, &mut field[..n]);
        }
    }

    /// The Hebbian field times N: Σ_μ ξ_μᵢ (ξ_μ·x) − K·xᵢ. Fills `m` with the overlaps.
    pub fn hebbian_field_into(&self, x: &[u64], m: &mut [i32], field: &mut [i32]) {
        self.overlaps_into(x, m);
        self.combine_into(m, field);
        let k = self.len() as i32;
        for (w, chunk) in field[..self.n].chunks_mut(64).enumerate() {
            let word = x[w];
            for (j, h) in chunk.iter_mut().enumerate() {
                // −K·xᵢ without a branch: xᵢ = 2·bit − 1.
                *h -= k * (2 * ((word >> j) & 1) as i32 - 1);
            }
        }
    }

    /// One synchronous Hebbian pass from `x` into `out`: overlaps into `m`, field into `field`,
    /// signs with the tie rule. Returns the number of neurons that changed. Small networks run a
    /// fused popcnt/AVX2 build when the CPU has it (same integer arithmetic, same result).
    pub fn hebbian_pass(
        &self,
        x: &[u64],
        m: &mut [i32],
        field: &mut [i32],
        tie: TieRule,
        out: &mut [u64],
    ) -> usize {
        #[cfg(target_arch = "x86_64")]
        if self.n < PAR_NEURONS && bits::simd() {
            // SAFETY: popcnt and AVX2 are present (checked just above).
            return unsafe { self.hebbian_pass_simd(x, m, field, tie, out) };
        }
        self.hebbian_field_into(x, m, field);
        threshold_into(&field[..self.n], 0, tie, x, out)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "popcnt,avx2")]
    fn hebbian_pass_simd(
        &self,
        x: &[u64],
        m: &mut [i32],
        field: &mut [i32],
        tie: TieRule,
        out: &mut [u64],
    ) -> usize {
        let (n, wpp) = (self.n, self.wpp);
        for (mu, mv) in m.iter_mut().enumerate() {
            let p = &self.packed[mu * wpp..(mu + 1) * wpp];
            let d: u32 = p.iter().zip(x).map(|(a, b)| (a ^ b).count_ones()).sum();
            *mv = n as i32 - 2 * d as i32;
        }
        combine_impl(&self.masks, n, m, 0, &mut field[..n]);
        let k = m.len() as i32;
        for (w, chunk) in field[..n].chunks_mut(64).enumerate() {
            let word = x[w];
            for (j, h) in chunk.iter_mut().enumerate() {
                *h -= k * (2 * ((word >> j) & 1) as i32 - 1);
            }
        }
        threshold_into(&field[..n], 0, tie, x, out)
    }

    /// Hebbian energy −½ xᵀWx with W = (1/N) Σ ξξᵀ, zero diagonal, from the overlaps of x.
    pub fn hebbian_energy(&self, m: &[i32]) -> f64 {
        let sq: i64 = m.iter().map(|&v| (v as i64) * (v as i64)).sum();
        let k = self.len() as i64;
        -((sq - k * self.n as i64) as f64) / (2.0 * self.n as f64)
    }
}

#[inline(always)]
fn combine_impl(masks: &[i32], n: usize, m: &[i32], start: usize, out: &mut [i32]) {
    out.fill(0);
    for (mu, &mv) in m.iter().enumerate() {
        let mk = &masks[mu * n + start..mu * n + start + out.len()];
        for (h, &k) in out.iter_mut().zip(mk) {
            *h += (mv ^ k) - k;
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "popcnt,avx2")]
fn combine_simd(masks: &[i32], n: usize, m: &[i32], start: usize, out: &mut [i32]) {
    combine_impl(masks, n, m, start, out)
}

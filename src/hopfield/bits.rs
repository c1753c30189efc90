//! Bipolar states packed into `u64` words: bit `i` set = neuron `i` at +1 (a white cell).
//!
//! Every state of an N-neuron network is `words_for(N)` words with the padding bits beyond N kept
//! at zero, so that XOR + popcount over whole words is the Hamming distance.

use rand::Rng;

use crate::grid::BitGrid;

/// Number of `u64` words that hold `n` bits.
pub const fn words_for(n: usize) -> usize {
    n.div_ceil(64)
}

/// Hamming distance between two packed states of equal length.
#[inline]
pub fn hamming(a: &[u64], b: &[u64]) -> usize {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x ^ y).count_ones() as usize)
        .sum()
}

/// Whether this CPU runs the `popcnt`/AVX2 builds of the hot loops: see [`crate::simd`]. On
/// baseline x86-64 `count_ones` is a dozen instructions.
pub use crate::simd::enabled as simd;

#[inline(always)]
fn hamming_rows_impl(x: &[u64], rows: &[u64], wpp: usize, out: &mut [u32]) {
    for (o, r) in out.iter_mut().zip(rows.chunks_exact(wpp)) {
        *o = r.iter().zip(x).map(|(a, b)| (a ^ b).count_ones()).sum();
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "popcnt,avx2")]
fn hamming_rows_simd(x: &[u64], rows: &[u64], wpp: usize, out: &mut [u32]) {
    hamming_rows_impl(x, rows, wpp, out)
}

/// Hamming distance from `x` to each row of `rows` (consecutive states of `wpp` words).
#[inline]
pub fn hamming_rows(x: &[u64], rows: &[u64], wpp: usize, out: &mut [u32]) {
    #[cfg(target_arch = "x86_64")]
    if simd() {
        // SAFETY: the CPU supports the enabled features (checked just above).
        return unsafe { hamming_rows_simd(x, rows, wpp, out) };
    }
    hamming_rows_impl(x, rows, wpp, out)
}

/// Packs booleans into words eight at a time (a multiply gathers eight 0/1 bytes into a byte).
pub fn pack_bools(bits: &[bool], out: &mut [u64]) {
    out.fill(0);
    let mut chunks = bits.chunks_exact(8);
    for (c, chunk) in (&mut chunks).enumerate() {
        let mut b = [0u8; 8];
        for (d, &s) in b.iter_mut().zip(chunk) {
            *d = s as u8;
        }
        let byte = u64::from_le_bytes(b).wrapping_mul(0x0102_0408_1020_4080) >> 56;
        out[c >> 3] |= byte << ((c & 7) * 8);
    }
    let base = bits.len() - chunks.remainder().len();
    for (j, &s) in chunks.remainder().iter().enumerate() {
        let i = base + j;
        out[i >> 6] |= (s as u64) << (i & 63);
    }
}

/// Overlap `ξ·x` of two bipolar states of `n` neurons (N − 2·Hamming).
#[inline]
pub fn overlap(a: &[u64], b: &[u64], n: usize) -> i32 {
    n as i32 - 2 * hamming(a, b) as i32
}

/// Reads neuron `i` (true = +1).
#[inline]
pub fn get(words: &[u64], i: usize) -> bool {
    (words[i >> 6] >> (i & 63)) & 1 == 1
}

/// Sets neuron `i` (true = +1).
#[inline]
pub fn set(words: &mut [u64], i: usize, on: bool) {
    let m = 1u64 << (i & 63);
    if on {
        words[i >> 6] |= m;
    } else {
        words[i >> 6] &= !m;
    }
}

/// Inverts neuron `i`.
#[inline]
pub fn flip(words: &mut [u64], i: usize) {
    words[i >> 6] ^= 1u64 << (i & 63);
}

/// An owned packed state: the convenient form for tests, experiments and pattern stores.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Bits {
    len: usize,
    words: Vec<u64>,
}

impl Bits {
    /// All neurons at −1 (all black).
    pub fn zeros(len: usize) -> Self {
        Bits {
            len,
            words: vec![0; words_for(len)],
        }
    }

    /// All neurons at +1 (all white).
    pub fn ones(len: usize) -> Self {
        let mut b = Bits::zeros(len);
        for i in 0..len {
            b.set(i, true);
        }
        b
    }

    /// From booleans (`true` = +1 = white).
    pub fn from_bools(bits: &[bool]) -> Self {
        let mut b = Bits::zeros(bits.len());
        for (i, &v) in bits.iter().enumerate() {
            if v {
                b.words[i >> 6] |= 1u64 << (i & 63);
            }
        }
        b
    }

    /// The grid's cells, row-major.
    pub fn from_grid(grid: &BitGrid) -> Self {
        Bits::from_bools(grid.bits())
    }

    /// From ±1 spins (any positive value is +1).
    pub fn from_spins(spins: &[i8]) -> Self {
        let mut b = Bits::zeros(spins.len());
        for (i, &s) in spins.iter().enumerate() {
            b.set(i, s > 0);
        }
        b
    }

    /// Uniformly random bits (each neuron ±1 with probability ½), as the paper drew its patterns.
    pub fn random<R: Rng + ?Sized>(len: usize, rng: &mut R) -> Self {
        let mut b = Bits::zeros(len);
        for w in b.words.iter_mut() {
            *w = rng.random::<u64>();
        }
        b.clear_padding();
        b
    }

    fn clear_padding(&mut self) {
        let rem = self.len & 63;
        if rem != 0 {
            if let Some(last) = self.words.last_mut() {
                *last &= (1u64 << rem) - 1;
            }
        }
    }

    /// Neurons (bits), padding not counted.
    pub fn len(&self) -> usize {
        self.len
    }
    /// Whether the state has no neurons.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
    /// The packed 64-bit words, least significant bit first, padding bits zero: what the engines'
    /// popcounts run on.
    pub fn words(&self) -> &[u64] {
        &self.words
    }
    /// Mutable words; callers must keep the padding bits beyond `len` at zero.
    pub fn words_mut(&mut self) -> &mut [u64] {
        &mut self.words
    }
    /// Neuron `i` (panics past `len`, like slice indexing).
    pub fn get(&self, i: usize) -> bool {
        get(&self.words, i)
    }
    /// Sets neuron `i` (panics past `len`).
    pub fn set(&mut self, i: usize, on: bool) {
        set(&mut self.words, i, on)
    }
    /// Flips neuron `i` (panics past `len`): how noise is added.
    pub fn flip(&mut self, i: usize) {
        flip(&mut self.words, i)
    }
    /// Neuron `i` as a spin, +1 or −1.
    pub fn spin(&self, i: usize) -> i8 {
        if self.get(i) {
            1
        } else {
            -1
        }
    }
    /// Neurons at +1.
    pub fn count_ones(&self) -> usize {
        self.words.iter().map(|w| w.count_ones() as usize).sum()
    }
    /// Number of differing neurons (lengths must match).
    pub fn hamming(&self, other: &Bits) -> usize {
        debug_assert_eq!(self.len, other.len);
        hamming(&self.words, &other.words)
    }
    /// Every neuron inverted.
    pub fn inverted(&self) -> Bits {
        let mut b = Bits {
            len: self.len,
            words: self.words.iter().map(|w| !w).collect(),
        };
        b.clear_padding();
        b
    }
    /// One `bool` per neuron, `true` = +1 = white.
    pub fn to_bools(&self) -> Vec<bool> {
        (0..self.len).map(|i| self.get(i)).collect()
    }
}

/// What a neuron does when its field is exactly zero.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum TieRule {
    /// Go to +1 (white), as the paper's `np.where(h >= 0, 1, -1)` did.
    #[default]
    Plus,
    /// Go to −1 (black).
    Minus,
    /// Keep the current value (the rule under which energy strictly decreases at every flip).
    Keep,
}

/// Writes the sign of each field value into packed words. A value is a tie when |h| ≤ `eps`;
/// ties go to +1, to −1, or keep the previous state, per `tie`. Returns the number of changes.
#[inline(always)]
pub fn threshold_into<T: Copy + PartialOrd + std::ops::Neg<Output = T>>(
    field: &[T],
    eps: T,
    tie: TieRule,
    prev: &[u64],
    out: &mut [u64],
) -> usize {
    let n = field.len();
    let neg = -eps;
    let mut changes = 0;
    for (w, (o, &p)) in out.iter_mut().zip(prev).enumerate() {
        let start = w * 64;
        let end = (start + 64).min(n);
        // Branch-free: bit = (h > eps) | (tie & |h| <= eps), with the tie bits chosen per word.
        let tie_bits = match tie {
            TieRule::Plus => !0u64,
            TieRule::Minus => 0,
            TieRule::Keep => p,
        };
        let mut pos = 0u64;
        let mut zero = 0u64;
        for (j, &h) in field[start..end].iter().enumerate() {
            pos |= ((h > eps) as u64) << j;
            zero |= ((h >= neg && h <= eps) as u64) << j;
        }
        let word = pos | (zero & tie_bits);
        changes += (word ^ p).count_ones() as usize;
        *o = word;
    }
    changes
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn packing_round_trips_and_padding_stays_clear() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let b = Bits::random(100, &mut rng);
        assert_eq!(b.words().len(), 2);
        assert_eq!(b.words()[1] >> 36, 0);
        assert_eq!(Bits::from_bools(&b.to_bools()), b);
        let inv = b.inverted();
        assert_eq!(inv.words()[1] >> 36, 0);
        assert_eq!(b.hamming(&inv), 100);
        assert_eq!(Bits::ones(100).count_ones(), 100);
        assert_eq!(overlap(b.words(), b.words(), 100), 100);
        assert_eq!(overlap(b.words(), inv.words(), 100), -100);
        for len in [1, 7, 8, 9, 63, 64, 65, 100, 256] {
            let x = Bits::random(len, &mut rng);
            let mut w = vec![0u64; words_for(len)];
            pack_bools(&x.to_bools(), &mut w);
            assert_eq!(w, x.words(), "len {len}");
        }
        let rows: Vec<u64> = (0..6)
            .flat_map(|_| Bits::random(100, &mut rng).words().to_vec())
            .collect();
        let mut d = [0u32; 3];
        hamming_rows(b.words(), &rows, 2, &mut d);
        for (i, &v) in d.iter().enumerate() {
            assert_eq!(v as usize, hamming(b.words(), &rows[2 * i..2 * i + 2]));
        }
    }
}

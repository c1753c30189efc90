//! Pattern sets chosen as codes: every pattern far from every rotation of every pattern
//! (itself included), so that the pattern *and* the rotation are recoverable from noisy reads.
//!
//! The search is a seeded local search (threshold accepting) over balanced patterns: a move swaps
//! one white and one black cell of one pattern, and the cost Σ 2^(N/2 − v) over every pair value v
//! is dominated by the closest pairs, so lowering it raises the minimum distance first. All
//! arithmetic is integer and the generator is ChaCha8, so a seed gives the same code on every
//! platform.

use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::HopfieldError;
use crate::grid::{BitGrid, GridSize};

/// `map[dst] = src` for `dst = src.rotated(k)` (as [`BitGrid::rotated`]), over a grid of `size`.
pub fn rotation_map(size: GridSize, k: u8) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..size.cells()).collect();
    let (mut rows, mut cols) = (size.rows, size.cols);
    for _ in 0..(k % 4) {
        let mut next = vec![0; idx.len()];
        // Cell (r, c) of a rows×cols grid lands at (c, rows−1−r) of the cols×rows grid.
        for r in 0..rows {
            for c in 0..cols {
                next[c * rows + (rows - 1 - r)] = idx[r * cols + c];
            }
        }
        idx = next;
        std::mem::swap(&mut rows, &mut cols);
    }
    idx
}

/// The rotations under which a grid of this size can be confused with the set itself: all four
/// for a square grid, 0° and 180° otherwise (a 90° turn of R×C reads as C×R).
pub fn same_shape_rotations(size: GridSize) -> &'static [u8] {
    if size.rows == size.cols {
        &[0, 1, 2, 3]
    } else {
        &[0, 2]
    }
}

/// Parameters of [`generate`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CodebookConfig {
    /// The grid the code is for.
    pub size: GridSize,
    /// Patterns to generate.
    pub count: usize,
    /// Seed of the search, so that a code can be generated again.
    pub seed: u64,
    /// Local-search moves. The default (400 000) takes a fraction of a second in release builds.
    pub iterations: u64,
    /// Also keep every pattern far from the *inverse* of every rotation, so that a marker read in
    /// negative (or a set with near-complementary patterns) is rejected, never confused.
    pub include_inversions: bool,
}

impl CodebookConfig {
    /// The defaults for the rest: 400 000 search moves, inverses kept far too.
    pub fn new(size: GridSize, count: usize, seed: u64) -> Self {
        CodebookConfig {
            size,
            count,
            seed,
            iterations: 400_000,
            include_inversions: true,
        }
    }
}

/// A generated code.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Codebook {
    /// The patterns, in the order the search kept them.
    pub patterns: Vec<BitGrid>,
    /// Minimum Hamming distance over every pair and every rotation (a pattern with its own
    /// rotations included).
    pub min_distance: usize,
}

const MAXW: usize = 4; // 16×16 = 256 bits

type Word4 = [u64; MAXW];

fn dist(a: &Word4, b: &Word4) -> u32 {
    (0..MAXW).map(|i| (a[i] ^ b[i]).count_ones()).sum()
}

fn pack(bits: &[bool]) -> Word4 {
    let mut w = [0u64; MAXW];
    for (i, &b) in bits.iter().enumerate() {
        if b {
            w[i >> 6] |= 1 << (i & 63);
        }
    }
    w
}

/// Generates `count` balanced patterns maximising the minimum distance over rotations.
pub fn generate(cfg: &CodebookConfig) -> Result<Codebook, HopfieldError> {
    let size = cfg.size;
    GridSize::new(size.rows, size.cols)?;
    if cfg.count == 0 || cfg.count > 64 {
        return Err(HopfieldError::Unsupported(format!(
            "a code of {} patterns: ask for 1 to 64",
            cfg.count
        )));
    }
    let n = size.cells();
    let k = cfg.count;
    let rots = same_shape_rotations(size);
    let nr = rots.len();
    // fwd[r][src] = dst for rotation rots[r].
    let fwd: Vec<Vec<usize>> = rots
        .iter()
        .map(|&r| {
            let m = rotation_map(size, r);
            let mut f = vec![0; n];
            for (dst, &src) in m.iter().enumerate() {
                f[src] = dst;
            }
            f
        })
        .collect();
    let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed);
    let ones = n / 2;
    // pats[i][c] = cell c of pattern i; rot[i*nr + r] = packed rotation r of pattern i.
    let mut pats: Vec<Vec<bool>> = (0..k)
        .map(|_| {
            let mut v: Vec<bool> = (0..n).map(|c| c < ones).collect();
            v.shuffle(&mut rng);
            v
        })
        .collect();
    let mut rot: Vec<Word4> = vec![[0; MAXW]; k * nr];
    let rebuild = |p: &[bool], out: &mut [Word4]| {
        for (r, f) in fwd.iter().enumerate() {
            let mut w = [0u64; MAXW];
            for (src, &b) in p.iter().enumerate() {
                if b {
                    let d = f[src];
                    w[d >> 6] |= 1 << (d & 63);
                }
            }
            out[r] = w;
        }
    };
    for i in 0..k {
        rebuild(&pats[i], &mut rot[i * nr..(i + 1) * nr]);
    }
    let half = (n / 2) as u32;
    let value = |d: u32| -> u32 {
        if cfg.include_inversions {
            d.min(n as u32 - d)
        } else {
            d
        }
    };
    let weight = |v: u32| -> u128 { 1u128 << (half.saturating_sub(v)).min(100) };
    // Entries: for each unordered pair (i<j) and rotation r: d(p_i, rot_r p_j); for each i and
    // r ≠ 0 (up to symmetry): d(p_i, rot_r p_i).
    let self_rots: Vec<usize> = (1..nr).filter(|&r| !(nr == 4 && r == 3)).collect();
    // Row of pattern i: the indices of the entries that involve it.
    let mut entries: Vec<(usize, usize, usize)> = Vec::new(); // (i, j, r); i == j for self
    for i in 0..k {
        for j in i + 1..k {
            for r in 0..nr {
                entries.push((i, j, r));
            }
        }
        for &r in &self_rots {
            entries.push((i, i, r));
        }
    }
    let rows: Vec<Vec<usize>> = (0..k)
        .map(|p| {
            entries
                .iter()
                .enumerate()
                .filter(|(_, &(i, j, _))| i == p || j == p)
                .map(|(e, _)| e)
                .collect()
        })
        .collect();
    let eval = |rot: &[Word4], e: (usize, usize, usize)| -> u32 {
        let (i, j, r) = e;
        value(dist(&rot[i * nr], &rot[j * nr + r]))
    };
    let mut vals: Vec<u32> = entries.iter().map(|&e| eval(&rot, e)).collect();
    let mut energy: u128 = vals.iter().map(|&v| weight(v)).sum();
    let mut best = (energy, pats.clone());
    let mut saved: Vec<u32> = Vec::new();
    for it in 0..cfg.iterations {
        let i = rng.random_range(0..k);
        let (a, b) = loop {
            let a = rng.random_range(0..n);
            let b = rng.random_range(0..n);
            if pats[i][a] && !pats[i][b] {
                break (a, b);
            }
        };
        let toggle = |rot: &mut [Word4], c: usize| {
            for (r, f) in fwd.iter().enumerate() {
                let d = f[c];
                rot[i * nr + r][d >> 6] ^= 1 << (d & 63);
            }
        };
        toggle(&mut rot, a);
        toggle(&mut rot, b);
        saved.clear();
        let mut old_w = 0u128;
        let mut new_w = 0u128;
        for &e in &rows[i] {
            saved.push(vals[e]);
            old_w += weight(vals[e]);
            let v = eval(&rot, entries[e]);
            vals[e] = v;
            new_w += weight(v);
        }
        let candidate = energy - old_w + new_w;
        // Threshold accepting: allow a worsening of up to t/2^20 of the cost, t falling to 0.
        let t = (40_000u128 * (cfg.iterations - it) as u128) / cfg.iterations as u128;
        if candidate <= energy + ((energy * t) >> 20) {
            energy = candidate;
            pats[i][a] = false;
            pats[i][b] = true;
            if energy < best.0 {
                best = (energy, pats.clone());
            }
        } else {
            toggle(&mut rot, a);
            toggle(&mut rot, b);
            for (&e, &v) in rows[i].iter().zip(&saved) {
                vals[e] = v;
            }
        }
    }
    let patterns: Vec<BitGrid> = best
        .1
        .into_iter()
        .map(|p| BitGrid::new(size, p).expect("size matches"))
        .collect();
    let min_distance = analyze(&patterns).min_distance;
    Ok(Codebook {
        patterns,
        min_distance,
    })
}

/// `count` uniformly random patterns (no distance check), as the paper drew them.
pub fn random_patterns<R: Rng + ?Sized>(size: GridSize, count: usize, rng: &mut R) -> Vec<BitGrid> {
    (0..count)
        .map(|_| {
            let bits = (0..size.cells()).map(|_| rng.random::<bool>()).collect();
            BitGrid::new(size, bits).expect("size matches")
        })
        .collect()
}

/// A stored pattern as it would be read in one rotation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Codeword {
    /// Index of the pattern in its set.
    pub pattern: usize,
    /// Quarter turns: observed = pattern.rotated(rotation).
    pub rotation: u8,
}

/// The nearest other codeword to one codeword.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Neighbour {
    /// The codeword measured.
    pub of: Codeword,
    /// Its nearest other codeword.
    pub nearest: Codeword,
    /// Hamming distance between them: what bounds the errors the code corrects.
    pub distance: usize,
}

/// Distances of a pattern set under rotation.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DistanceReport {
    /// Over every pair of distinct codewords (pattern, rotation) of the same shape.
    pub min_distance: usize,
    /// Between distinct patterns as printed (no rotation): what the paper's sets were checked by.
    pub min_unrotated: Option<usize>,
    /// Smallest distance of any codeword to the inverse of any codeword (itself included).
    pub min_to_inverse: usize,
    /// For each codeword, its nearest other codeword.
    pub neighbours: Vec<Neighbour>,
}

/// Measures a set: every pattern in every rotation against every other.
pub fn analyze(patterns: &[BitGrid]) -> DistanceReport {
    let mut words: Vec<(Codeword, GridSize, Word4)> = Vec::new();
    for (p, g) in patterns.iter().enumerate() {
        for r in 0..4u8 {
            let rg = g.rotated(r as i32);
            words.push((
                Codeword {
                    pattern: p,
                    rotation: r,
                },
                rg.size(),
                pack(rg.bits()),
            ));
        }
    }
    let mut neighbours = Vec::new();
    let mut min_distance = usize::MAX;
    let mut min_to_inverse = usize::MAX;
    for (a, (ca, sa, wa)) in words.iter().enumerate() {
        let mut best: Option<(Codeword, usize)> = None;
        for (b, (cb, sb, wb)) in words.iter().enumerate() {
            if sa != sb {
                continue;
            }
            let d = dist(wa, wb) as usize;
            min_to_inverse = min_to_inverse.min(sa.cells() - d);
            if a == b {
                continue;
            }
            if best.is_none_or(|(_, bd)| d < bd) {
                best = Some((*cb, d));
            }
        }
        if let Some((nearest, distance)) = best {
            min_distance = min_distance.min(distance);
            neighbours.push(Neighbour {
                of: *ca,
                nearest,
                distance,
            });
        }
    }
    let mut min_unrotated = None;
    for i in 0..patterns.len() {
        for j in i + 1..patterns.len() {
            if let Some(d) = patterns[i].hamming(&patterns[j]) {
                min_unrotated = Some(min_unrotated.map_or(d, |m: usize| m.min(d)));
            }
        }
    }
    DistanceReport {
        min_distance: if min_distance == usize::MAX {
            0
        } else {
            min_distance
        },
        min_unrotated,
        min_to_inverse: if min_to_inverse == usize::MAX {
            0
        } else {
            min_to_inverse
        },
        neighbours,
    }
}

/// The default rejection radius for a code of minimum distance `d`: ⌊d/2⌋ + 1, one past the
/// unique-decoding radius. Read noise is random, not adversarial, so inputs a little beyond d/2
/// are still nearest to the right codeword, and an input as close to another codeword is rejected
/// as ambiguous anyway. For the built-in code (d = 48, 40 codewords of 100 bits) the radius is 25
/// and a uniformly random input is accepted with probability about
/// 40·P(Bin(100, ½) ≤ 25) ≈ 1.1·10⁻⁵ (measured by `hopdrone experiment false-accept`).
pub fn default_radius(min_distance: usize) -> usize {
    min_distance / 2 + 1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_map_matches_bitgrid_rotation() {
        let size = GridSize::new(4, 6).unwrap();
        let bits: Vec<bool> = (0..24).map(|i| (i * 5 + i / 4) % 3 == 0).collect();
        let g = BitGrid::new(size, bits).unwrap();
        for k in 0..4u8 {
            let rg = g.rotated(k as i32);
            let map = rotation_map(size, k);
            let via: Vec<bool> = map.iter().map(|&src| g.bits()[src]).collect();
            assert_eq!(via, rg.bits(), "rotation {k}");
        }
    }

    #[test]
    fn generated_code_is_balanced_deterministic_and_far_apart() {
        let cfg = CodebookConfig::new(GridSize::DEFAULT, 10, 7);
        let a = generate(&cfg).unwrap();
        assert!(a.min_distance >= 44, "min distance {}", a.min_distance);
        for p in &a.patterns {
            assert_eq!(p.count_white(), 50);
        }
        let rep = analyze(&a.patterns);
        assert_eq!(rep.min_distance, a.min_distance);
        assert!(rep.min_to_inverse >= 44);
        let b = generate(&cfg).unwrap();
        assert_eq!(a, b);
    }

    #[test]
    fn non_square_codes_compare_only_same_shape_rotations() {
        let size = GridSize::new(6, 8).unwrap();
        let mut cfg = CodebookConfig::new(size, 6, 3);
        cfg.iterations = 100_000;
        let c = generate(&cfg).unwrap();
        let rep = analyze(&c.patterns);
        for nb in &rep.neighbours {
            assert_eq!(nb.of.rotation % 2, nb.nearest.rotation % 2);
        }
        assert!(c.min_distance >= 16, "min distance {}", c.min_distance);
    }

    #[test]
    fn analyze_finds_a_symmetric_pattern() {
        // A pattern equal to its own 180° rotation cannot give its rotation away.
        let size = GridSize::new(4, 4).unwrap();
        let g = BitGrid::parse(size, "1100 1000 0001 0011").unwrap();
        assert_eq!(g.rotated(2), g);
        let rep = analyze(&[g]);
        assert_eq!(rep.min_distance, 0);
    }
}

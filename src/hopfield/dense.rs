//! The modern dense associative memory (Ramsauer et al. 2020, "Hopfield networks is all you
//! need"; the exponential energy of Demircigil et al. 2017) over the same pattern store.
//!
//! Update: x ← sgn(Σ_μ ξ_μ softmax(β·ξ_μ·x)_μ). Energy: E = −(1/β) ln Σ_μ exp(β·ξ_μ·x) (the
//! ½‖x‖² term of Ramsauer's energy is the constant N/2 for ±1 states and is left out). With a
//! large β one step lands on the pattern of largest overlap, so the engine behaves like the
//! nearest-neighbour decoder while still being an energy-descending associative memory.

use super::bits::{threshold_into, words_for, Bits};
use super::network::{check_patterns, RecallConfig, RecallStats, Scratch};
use super::packed::PatternStore;
use super::HopfieldError;

/// Default inverse temperature, applied to the raw overlap ξ·x (an integer in [−N, N]).
/// At β = 1 a pattern 2 bits closer than the next weighs e⁴ ≈ 55 times more.
pub const DEFAULT_BETA: f32 = 1.0;

/// Dense associative memory with inverse temperature β.
#[derive(Debug, Clone)]
pub struct DenseMemory {
    store: PatternStore,
    beta: f32,
}

impl DenseMemory {
    /// Stores the patterns (all of one length); refuses a β that is not positive and finite.
    pub fn new(patterns: &[Bits], beta: f32) -> Result<Self, HopfieldError> {
        let n = check_patterns(patterns)?;
        if !(beta.is_finite() && beta > 0.0) {
            return Err(HopfieldError::Unsupported(format!(
                "β must be a positive number, got {beta}"
            )));
        }
        Ok(DenseMemory {
            store: PatternStore::new(n, patterns),
            beta,
        })
    }

    /// Inverse temperature β.
    pub fn beta(&self) -> f32 {
        self.beta
    }
    /// Neurons per pattern.
    pub fn neurons(&self) -> usize {
        self.store.neurons()
    }
    /// The stored patterns.
    pub fn patterns(&self) -> &PatternStore {
        &self.store
    }

    /// −(1/β) ln Σ exp(β·m_μ), computed stably from the overlaps.
    fn energy_of(&self, m: &[i32]) -> f64 {
        let b = self.beta as f64;
        let max = m.iter().copied().max().unwrap_or(0) as f64;
        let s: f64 = m.iter().map(|&v| (b * (v as f64 - max)).exp()).sum();
        -(max + s.ln() / b)
    }

    /// Energy of a state.
    pub fn energy(&self, x: &[u64]) -> f64 {
        let mut m = vec![0; self.store.len()];
        self.store.overlaps_into(x, &mut m);
        self.energy_of(&m)
    }

    /// Synchronous softmax updates until a fixed point or `max_iterations` (asynchronous mode is
    /// not meaningful here and is treated as synchronous).
    pub fn recall_into(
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
        let mut energy = f64::NAN;
        for it in 1..=cfg.max_iterations {
            iterations = it;
            self.store.overlaps_into(&s.cur[..w], &mut s.m[..k]);
            let (best, &max) = s.m[..k]
                .iter()
                .enumerate()
                .max_by_key(|&(i, v)| (*v, std::cmp::Reverse(i)))
                .expect("at least one pattern");
            let mut total = 0f32;
            for (p, &v) in s.p[..k].iter_mut().zip(&s.m[..k]) {
                let x = self.beta * (v - max) as f32;
                // e^-20 is below half an f32 ulp of the winner's weight 1: it cannot change the
                // sum, so skip the exp.
                *p = if x < -20.0 { 0.0 } else { x.exp() };
                total += *p;
            }
            // When the winner outweighs all others together, every field component has the
            // winner's sign: the new state is that pattern exactly, no field needed.
            let changes = if 2.0 * s.p[best] > total * (1.0 + 1e-6) {
                let pat = self.store.pattern(best);
                let c = super::bits::hamming(pat, &s.cur[..w]);
                s.next[..w].copy_from_slice(pat);
                c
            } else {
                for h in s.hf[..n].iter_mut() {
                    *h = 0.0;
                }
                for mu in 0..k {
                    let pm = s.p[mu] / total;
                    for (i, h) in s.hf[..n].iter_mut().enumerate() {
                        *h += pm * self.store.spin(mu, i) as f32;
                    }
                }
                threshold_into(&s.hf[..n], 1e-6, cfg.tie, &s.cur[..w], &mut s.next[..w])
            };
            if changes == 0 {
                converged = true;
                // The weights of this step are those of the final state: E = −(max + ln Σp)/β.
                energy = -(max as f64 + (total as f64).ln() / self.beta as f64);
                break;
            }
            std::mem::swap(&mut s.cur, &mut s.next);
        }
        out[..w].copy_from_slice(&s.cur[..w]);
        if !converged {
            self.store.overlaps_into(&s.cur[..w], &mut s.m[..k]);
            energy = self.energy_of(&s.m[..k]);
        }
        RecallStats {
            iterations,
            converged,
            energy,
        }
    }
}

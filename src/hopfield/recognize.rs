//! Rotation-aware recognition with rejection: the step between the detector's bits and a command.
//!
//! For each rotation k whose shape fits the input, the input is turned back by k and compared with
//! every pattern. The rotation holding the nearest codeword is recalled by the engine, and the
//! input is accepted only if the recalled state *is* that stored pattern, the input (turned back)
//! lies within the rejection radius of it, and no other codeword (another pattern, or the same
//! pattern in another rotation) is as close. Everything else is `Unknown`, never a command.

use std::cell::RefCell;
use std::fmt;
use std::sync::Arc;

use super::bits::{self, words_for};
use super::codebook::{analyze, default_radius, rotation_map};
use super::dense::DEFAULT_BETA;
use super::engine::{Engine, EngineKind};
use super::network::{RecallConfig, Scratch};
use super::patterns::PatternSet;
use super::HopfieldError;
use crate::grid::{BitGrid, GridSize};

/// Recognizer parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RecognizerConfig {
    /// Default: the dense associative memory, which reaches the nearest-neighbour bound.
    pub engine: EngineKind,
    /// Default: up to 5 synchronous iterations, ties to +1.
    pub recall: RecallConfig,
    /// Largest accepted Hamming distance between the input and the recalled pattern; `None`
    /// derives it from the set's minimum distance ([`default_radius`]).
    pub radius: Option<usize>,
}

impl Default for RecognizerConfig {
    fn default() -> Self {
        RecognizerConfig {
            engine: EngineKind::Dense { beta: DEFAULT_BETA },
            recall: RecallConfig::default(),
            radius: None,
        }
    }
}

/// Why an input was not recognised.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UnknownReason {
    /// The grid is neither the set's size nor its transpose.
    WrongSize {
        /// The grid read.
        got: GridSize,
        /// The set's grid.
        expected: GridSize,
    },
    /// No rotation reached a stored pattern, and recall was still changing when it stopped.
    NoConvergence,
    /// Recall settled on a state that is not a stored pattern (a mixture or an inverse).
    Spurious,
    /// The nearest codeword (pattern `index` read in `rotation`) is further than the radius.
    TooFar {
        /// The nearest pattern.
        index: usize,
        /// In this many quarter turns.
        rotation: u8,
        /// Its distance from the recalled state.
        distance: usize,
        /// The acceptance radius.
        radius: usize,
    },
    /// Another codeword (another pattern, or the same one in another rotation) is at least as close
    /// as the recalled one.
    Ambiguous {
        /// The recalled codeword's pattern.
        first: usize,
        /// The other pattern as close.
        second: usize,
        /// Their common distance.
        distance: usize,
    },
}

impl fmt::Display for UnknownReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            UnknownReason::WrongSize { got, expected } => {
                write!(f, "grid is {got}, patterns are {expected}")
            }
            UnknownReason::NoConvergence => f.write_str("recall did not converge"),
            UnknownReason::Spurious => f.write_str("recall ended in a spurious state"),
            UnknownReason::TooFar {
                index,
                distance,
                radius,
                ..
            } => write!(
                f,
                "nearest recalled pattern {index} is {distance} bits away (radius {radius})"
            ),
            UnknownReason::Ambiguous {
                first,
                second,
                distance,
            } => write!(
                f,
                "patterns {first} and {second} are both {distance} bits away"
            ),
        }
    }
}

impl UnknownReason {
    /// The reason with the patterns' names from `set` instead of their indices, as a pilot
    /// reads it ("'takeoff' and 'land' are both 3 bits away").
    pub fn named(&self, set: &PatternSet) -> String {
        let name = |i: usize| {
            set.patterns
                .get(i)
                .map_or_else(|| format!("pattern {i}"), |p| format!("'{}'", p.name))
        };
        match *self {
            UnknownReason::TooFar {
                index,
                distance,
                radius,
                ..
            } => format!(
                "nearest recalled pattern {} is {distance} bits away (radius {radius})",
                name(index)
            ),
            UnknownReason::Ambiguous {
                first,
                second,
                distance,
            } if first == second => {
                format!("{} in two rotations is {distance} bits away", name(first))
            }
            UnknownReason::Ambiguous {
                first,
                second,
                distance,
            } => format!(
                "{} and {} are both {distance} bits away",
                name(first),
                name(second)
            ),
            other => other.to_string(),
        }
    }
}

/// The answer for one input.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Recognition {
    /// The input is a stored pattern, turned.
    Known {
        /// Index of the pattern in the set.
        index: usize,
        /// Shared with the recognizer, so a recognition allocates nothing.
        name: Arc<str>,
        /// Quarter turns k: the input reads as `pattern.rotated(k)`.
        rotation: u8,
        /// Hamming distance between the input (turned back by k) and the pattern.
        distance: usize,
        /// Recall passes taken.
        iterations: u32,
    },
    /// The input is none of the patterns: never to be mapped to a command.
    Unknown {
        /// Why it was rejected.
        reason: UnknownReason,
    },
}

impl Recognition {
    /// Whether a pattern was recognised.
    pub fn is_known(&self) -> bool {
        matches!(self, Recognition::Known { .. })
    }
    /// (index, rotation) when known.
    pub fn known(&self) -> Option<(usize, u8)> {
        match self {
            Recognition::Known {
                index, rotation, ..
            } => Some((*index, *rotation)),
            Recognition::Unknown { .. } => None,
        }
    }
}

#[derive(Debug, Clone)]
struct Plan {
    rotation: u8,
    observed: GridSize,
    /// `perm[p]` = index in the observed grid of pattern-frame cell `p`.
    perm: Vec<u16>,
    /// Every pattern as it reads in this rotation, packed (`words_for(N)` words each).
    codewords: Vec<u64>,
}

/// Pattern set + engine + rejection rule.
#[derive(Debug, Clone)]
pub struct Recognizer {
    set: PatternSet,
    names: Vec<Arc<str>>,
    engine: Engine,
    config: RecognizerConfig,
    radius: usize,
    min_distance: usize,
    plans: Vec<Plan>,
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::new(Scratch::new());
}

impl Recognizer {
    /// Sets of up to 64 patterns (the per-call distance table lives on the stack).
    pub fn new(set: PatternSet, config: RecognizerConfig) -> Result<Self, HopfieldError> {
        if set.len() > 64 {
            return Err(HopfieldError::Unsupported(format!(
                "the recognizer holds at most 64 patterns, the set has {}; split the set",
                set.len()
            )));
        }
        // The fields are public: re-check sizes and names (at most 16×16 = 256 cells).
        let set = PatternSet::new(set.size, set.patterns)?;
        let engine = Engine::new(config.engine, &set.bits())?;
        let min_distance = analyze(&set.grids()).min_distance;
        let radius = config
            .radius
            .unwrap_or_else(|| default_radius(min_distance));
        let size = set.size;
        let plans = (0..4u8)
            .map(|k| {
                let observed = if k % 2 == 0 { size } else { size.transposed() };
                let perm = rotation_map(observed, (4 - k) % 4)
                    .into_iter()
                    .map(|i| i as u16)
                    .collect();
                let codewords = set
                    .patterns
                    .iter()
                    .flat_map(|p| {
                        let mut w = vec![0u64; words_for(size.cells())];
                        bits::pack_bools(p.grid.rotated(k as i32).bits(), &mut w);
                        w
                    })
                    .collect();
                Plan {
                    rotation: k,
                    observed,
                    perm,
                    codewords,
                }
            })
            .collect();
        Ok(Recognizer {
            names: set
                .patterns
                .iter()
                .map(|p| Arc::from(p.name.as_str()))
                .collect(),
            set,
            engine,
            config,
            radius,
            min_distance,
            plans,
        })
    }

    /// Tries only rotation 0, as the paper's system did (for comparisons; the flight path wants
    /// all four).
    pub fn upright_only(mut self) -> Self {
        self.plans.retain(|p| p.rotation == 0);
        self
    }

    /// The built-in set with the default engine and radius.
    pub fn builtin() -> Self {
        Recognizer::new(PatternSet::builtin(), RecognizerConfig::default())
            .expect("built-in set builds")
    }

    /// The patterns recognised.
    pub fn set(&self) -> &PatternSet {
        &self.set
    }
    /// The recall engine.
    pub fn engine(&self) -> &Engine {
        &self.engine
    }
    /// The settings it was built with.
    pub fn config(&self) -> &RecognizerConfig {
        &self.config
    }
    /// The acceptance radius in use, bits: the configured one, or the set's default.
    pub fn radius(&self) -> usize {
        self.radius
    }
    /// Minimum distance of the set over all rotations.
    pub fn min_distance(&self) -> usize {
        self.min_distance
    }

    /// Recognises one grid read by the detector. Uses a per-thread scratch: no allocation once
    /// warm, on one thread.
    pub fn recognize(&self, grid: &BitGrid) -> Recognition {
        SCRATCH.with(|s| match s.try_borrow_mut() {
            Ok(mut s) => self.recognize_with(grid, &mut s),
            Err(_) => self.recognize_with(grid, &mut Scratch::new()),
        })
    }

    /// As [`Recognizer::recognize`] with caller-owned buffers.
    ///
    /// Every rotation of the input is compared with every pattern first (popcounts); only the
    /// rotation holding the nearest codeword is recalled. That is exactly the set of inputs the
    /// rule accepts (the recalled pattern must be the unique nearest codeword within the radius),
    /// at the cost of one recall instead of four.
    pub fn recognize_with(&self, grid: &BitGrid, scratch: &mut Scratch) -> Recognition {
        let n = self.set.size.cells();
        let w = words_for(n);
        let store = self.engine.patterns();
        let k_count = store.len();
        let input = grid.bits();
        let mut obs = [0u64; 4];
        if input.len() == n {
            bits::pack_bools(input, &mut obs[..w]);
        }
        // Nearest codeword (pattern, rotation, distance) and whether another one ties with it.
        let mut best: Option<(usize, u8, usize)> = None;
        let mut tie: Option<usize> = None;
        let mut d = [0u32; 64];
        for plan in &self.plans {
            if plan.observed != grid.size() {
                continue;
            }
            bits::hamming_rows(&obs[..w], &plan.codewords, w, &mut d[..k_count]);
            for (j, &dj) in d[..k_count].iter().enumerate() {
                let dj = dj as usize;
                match best {
                    Some((_, _, bd)) if dj > bd => {}
                    Some((_, _, bd)) if dj == bd => tie = Some(j),
                    _ => {
                        best = Some((j, plan.rotation, dj));
                        tie = None;
                    }
                }
            }
        }
        let Some((index, rotation, distance)) = best else {
            return Recognition::Unknown {
                reason: UnknownReason::WrongSize {
                    got: grid.size(),
                    expected: self.set.size,
                },
            };
        };
        let reason = if distance > self.radius {
            UnknownReason::TooFar {
                index,
                rotation,
                distance,
                radius: self.radius,
            }
        } else if let Some(second) = tie {
            UnknownReason::Ambiguous {
                first: index,
                second,
                distance,
            }
        } else {
            // The input turned back by the winning rotation, in the patterns' frame.
            let mut cand = [0u64; 4];
            let perm = &self.plans[rotation as usize].perm;
            for (p, &src) in perm.iter().enumerate() {
                cand[p >> 6] |= (input[src as usize] as u64) << (p & 63);
            }
            let mut out = [0u64; 4];
            let st =
                self.engine
                    .recall_into(&cand[..w], &mut out[..w], &self.config.recall, scratch);
            match store.find(&out[..w]) {
                Some(j) if j == index => {
                    return Recognition::Known {
                        index,
                        name: self.names[index].clone(),
                        rotation,
                        distance,
                        iterations: st.iterations,
                    }
                }
                // The engine settled on another pattern: the answer is not unique.
                Some(j) => UnknownReason::Ambiguous {
                    first: j,
                    second: index,
                    distance: bits::hamming(&cand[..w], store.pattern(j)),
                },
                None if st.converged => UnknownReason::Spurious,
                None => UnknownReason::NoConvergence,
            }
        };
        Recognition::Unknown { reason }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reasons_name_the_patterns() {
        let set = PatternSet::builtin();
        let both = UnknownReason::Ambiguous {
            first: 0,
            second: 3,
            distance: 4,
        };
        assert_eq!(both.named(&set), "'p0' and 'p3' are both 4 bits away");
        let far = UnknownReason::TooFar {
            index: 9,
            rotation: 1,
            distance: 30,
            radius: 25,
        };
        assert_eq!(
            far.named(&set),
            "nearest recalled pattern 'p9' is 30 bits away (radius 25)"
        );
        let out_of_range = UnknownReason::TooFar {
            index: 99,
            rotation: 0,
            distance: 30,
            radius: 25,
        };
        assert!(out_of_range.named(&set).contains("pattern 99"));
        assert_eq!(
            UnknownReason::Spurious.named(&set),
            UnknownReason::Spurious.to_string()
        );
    }
}

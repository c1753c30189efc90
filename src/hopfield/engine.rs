//! One interface over every recall engine, so experiments and the recognizer can swap them.

use std::fmt;
use std::str::FromStr;

use super::bits::{words_for, Bits};
use super::dense::{DenseMemory, DEFAULT_BETA};
use super::network::{check_patterns, Network, RecallConfig, RecallStats, Rule, Scratch};
use super::packed::PatternStore;
use super::HopfieldError;

/// Which engine to build.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EngineKind {
    /// A classic Hopfield network trained by the rule.
    Hopfield(Rule),
    /// Dense associative memory with inverse temperature β.
    Dense {
        /// Inverse temperature; higher is closer to nearest-neighbour.
        beta: f32,
    },
    /// Plain minimum-Hamming-distance decoding: the upper bound any engine can reach.
    Nearest,
}

impl EngineKind {
    /// The name used on the command line and in CSV columns (`hebbian`, `dense`, …).
    pub fn name(&self) -> &'static str {
        match self {
            EngineKind::Hopfield(r) => r.name(),
            EngineKind::Dense { .. } => "dense",
            EngineKind::Nearest => "nearest",
        }
    }
}

impl FromStr for EngineKind {
    type Err = HopfieldError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Ok(match s.trim().to_ascii_lowercase().as_str() {
            "hebbian" | "hebb" => EngineKind::Hopfield(Rule::Hebbian),
            "storkey" => EngineKind::Hopfield(Rule::Storkey),
            "pinv" | "pseudo-inverse" | "pseudoinverse" | "projection" => {
                EngineKind::Hopfield(Rule::PseudoInverse)
            }
            "dense" | "modern" => EngineKind::Dense { beta: DEFAULT_BETA },
            "nearest" => EngineKind::Nearest,
            other => {
                return Err(HopfieldError::BadMethod(format!(
                    "unknown engine '{other}': use hebbian, storkey, pinv, dense or nearest"
                )))
            }
        })
    }
}

/// An engine plus an iteration count, written `engine:iterations` (e.g. `hebbian:5`, `nearest`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Method {
    /// The engine.
    pub kind: EngineKind,
    /// Recall passes at most.
    pub iterations: u32,
}

impl Method {
    /// The recall settings for these passes (synchronous, ties to +1).
    pub fn recall_config(&self) -> RecallConfig {
        RecallConfig::passes(self.iterations)
    }
    /// The default list: every rule at 1 and 5 passes, dense, nearest.
    pub fn defaults() -> Vec<Method> {
        "hebbian:1,hebbian:5,storkey:1,storkey:5,pinv:1,pinv:5,dense:1,nearest"
            .split(',')
            .map(|m| m.parse().expect("valid default method"))
            .collect()
    }
    /// Parses a comma-separated list.
    pub fn parse_list(s: &str) -> Result<Vec<Method>, HopfieldError> {
        s.split(',')
            .filter(|t| !t.trim().is_empty())
            .map(str::parse)
            .collect()
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.kind {
            EngineKind::Nearest => f.write_str("nearest"),
            k => write!(f, "{}:{}", k.name(), self.iterations),
        }
    }
}

impl FromStr for Method {
    type Err = HopfieldError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let (e, it) = match s.split_once(':') {
            Some((e, it)) => {
                let it: u32 = it.trim().parse().map_err(|_| {
                    HopfieldError::BadMethod(format!(
                        "'{s}': the part after ':' must be an iteration count such as 5"
                    ))
                })?;
                if it == 0 {
                    return Err(HopfieldError::BadMethod(format!(
                        "'{s}': at least one iteration is needed"
                    )));
                }
                (e, it)
            }
            None => (s, 1),
        };
        Ok(Method {
            kind: e.parse()?,
            iterations: it,
        })
    }
}

/// Nearest-neighbour decoder as an engine: outputs the closest stored pattern in one step.
#[derive(Debug, Clone)]
pub struct Nearest {
    store: PatternStore,
}

/// A recall engine trained on a pattern set.
#[derive(Debug, Clone)]
pub enum Engine {
    /// A weight-matrix network.
    Hopfield(Network),
    /// A dense associative memory.
    Dense(DenseMemory),
    /// Nearest-codeword decoding.
    Nearest(Nearest),
}

impl Engine {
    /// Trains an engine of `kind` on the patterns (all of one length).
    pub fn new(kind: EngineKind, patterns: &[Bits]) -> Result<Engine, HopfieldError> {
        Ok(match kind {
            EngineKind::Hopfield(rule) => Engine::Hopfield(Network::new(rule, patterns)?),
            EngineKind::Dense { beta } => Engine::Dense(DenseMemory::new(patterns, beta)?),
            EngineKind::Nearest => {
                let n = check_patterns(patterns)?;
                Engine::Nearest(Nearest {
                    store: PatternStore::new(n, patterns),
                })
            }
        })
    }

    /// Which engine this is.
    pub fn kind(&self) -> EngineKind {
        match self {
            Engine::Hopfield(n) => EngineKind::Hopfield(n.rule()),
            Engine::Dense(d) => EngineKind::Dense { beta: d.beta() },
            Engine::Nearest(_) => EngineKind::Nearest,
        }
    }

    /// The patterns it was trained on.
    pub fn patterns(&self) -> &PatternStore {
        match self {
            Engine::Hopfield(n) => n.patterns(),
            Engine::Dense(d) => d.patterns(),
            Engine::Nearest(x) => &x.store,
        }
    }

    /// Neurons per pattern.
    pub fn neurons(&self) -> usize {
        self.patterns().neurons()
    }

    /// Recalls `input` into `out` (`words_for(N)` words each).
    pub fn recall_into(
        &self,
        input: &[u64],
        out: &mut [u64],
        cfg: &RecallConfig,
        scratch: &mut Scratch,
    ) -> RecallStats {
        match self {
            Engine::Hopfield(n) => n.recall_into(input, out, cfg, scratch),
            Engine::Dense(d) => d.recall_into(input, out, cfg, scratch),
            Engine::Nearest(x) => {
                let w = words_for(x.store.neurons());
                let (mu, d) = x.store.nearest(&input[..w]);
                out[..w].copy_from_slice(x.store.pattern(mu));
                RecallStats {
                    iterations: 1,
                    converged: true,
                    // The "energy" of the decoder: the distance to the chosen pattern.
                    energy: d as f64,
                }
            }
        }
    }

    /// Convenience form that allocates.
    pub fn recall(&self, input: &Bits, cfg: &RecallConfig) -> (Bits, RecallStats) {
        let mut out = Bits::zeros(self.neurons());
        let mut s = Scratch::new();
        let st = self.recall_into(input.words(), out.words_mut(), cfg, &mut s);
        (out, st)
    }
}

//! Associative memory over bit vectors: Hopfield networks (Hebbian, Storkey, pseudo-inverse), a dense
//! associative memory, pattern codebooks and the rotation-aware recognizer. Sees bits, never images.
//!
//! - [`bits`]: packed bipolar states, Hamming distance, and fields to signs ([`TieRule`]).
//! - [`network`]: the classic network, its rules, synchronous/asynchronous recall and energy.
//! - [`packed`]: the pattern store and the popcount Hebbian field (O(N·K), exact).
//! - [`dense`]: the modern dense associative memory (softmax update, exponential energy).
//! - [`engine`]: one enum over every engine, and `engine:iterations` methods for experiments.
//! - [`codebook`]: pattern sets chosen as rotation-aware codes; distance reports.
//! - [`patterns`]: named sets and their TOML files; the built-in set.
//! - [`recognize`]: the recognizer (four rotations, recall, rejection).
//!
//! Imports run one way: `bits` ← `packed` ← `network` ← `dense` ← `engine` ← `recognize`.

pub mod bits;
pub mod codebook;
pub mod dense;
pub mod engine;
pub mod network;
pub mod packed;
pub mod patterns;
pub mod recognize;

pub use bits::Bits;
pub use codebook::{Codebook, CodebookConfig, DistanceReport};
pub use dense::DenseMemory;
pub use engine::{Engine, EngineKind, Method};
pub use network::{Backend, Network, RecallConfig, RecallStats, Rule, Scratch, TieRule, Update};
pub use patterns::{NamedPattern, PatternSet};
pub use recognize::{Recognition, Recognizer, RecognizerConfig, UnknownReason};

use crate::grid::GridError;

/// Everything that can go wrong building engines or reading pattern sets.
#[derive(Debug, thiserror::Error)]
pub enum HopfieldError {
    #[error("no patterns given: a pattern set needs at least one pattern")]
    NoPatterns,
    #[error("pattern {index} has {got} bits but the first has {expected}; all patterns must be the same size")]
    LengthMismatch {
        index: usize,
        expected: usize,
        got: usize,
    },
    #[error("the {rule} rule holds at most {limit} patterns here, got {patterns}; use fewer patterns or another rule")]
    TooManyPatterns {
        rule: &'static str,
        patterns: usize,
        limit: usize,
    },
    #[error("the patterns are linearly dependent (a duplicate or an exact inverse?), so the pseudo-inverse rule cannot store them; remove the duplicate or use another rule")]
    DependentPatterns,
    #[error("{0}")]
    Unsupported(String),
    #[error("{0}")]
    BadMethod(String),
    #[error("invalid pattern set: {0}")]
    BadSet(String),
    #[error("pattern file is not valid TOML: {0}")]
    Toml(String),
    #[error(transparent)]
    Grid(#[from] GridError),
    #[error("cannot read or write {path}")]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },
    #[error("{path}: {message}")]
    InFile { path: String, message: String },
}

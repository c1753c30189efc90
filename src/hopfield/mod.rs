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
    /// An empty pattern set.
    #[error("no patterns given: a pattern set needs at least one pattern")]
    NoPatterns,
    /// Patterns of different lengths.
    #[error("pattern {index} has {got} bits but the first has {expected}; all patterns must be the same size")]
    LengthMismatch {
        /// The pattern that differs.
        index: usize,
        /// The first pattern's length.
        expected: usize,
        /// Its length.
        got: usize,
    },
    /// More patterns than the rule can keep stable.
    #[error("the {rule} rule holds at most {limit} patterns here, got {patterns}; use fewer patterns or another rule")]
    TooManyPatterns {
        /// The rule's name.
        rule: &'static str,
        /// Patterns given.
        patterns: usize,
        /// The most it holds here.
        limit: usize,
    },
    /// A pseudo-inverse set with a duplicate or inverse pattern: its matrix has no inverse.
    #[error("the patterns are linearly dependent (a duplicate or an exact inverse?), so the pseudo-inverse rule cannot store them; remove the duplicate or use another rule")]
    DependentPatterns,
    /// A parameter the engine cannot work with (β, grid size, …); says which.
    #[error("{0}")]
    Unsupported(String),
    /// A method string that does not parse (`engine:iterations`); says why.
    #[error("{0}")]
    BadMethod(String),
    /// A pattern set that breaks its own rules (duplicate names, wrong bit count, …); says which.
    #[error("invalid pattern set: {0}")]
    BadSet(String),
    /// The pattern file is not TOML; the parser's message.
    #[error("pattern file is not valid TOML: {0}")]
    Toml(String),
    /// A size or bit string that does not parse.
    #[error(transparent)]
    Grid(#[from] GridError),
    /// A pattern file could not be read or written.
    #[error("cannot read or write {path}")]
    Io {
        /// The file.
        path: String,
        /// What the OS said.
        #[source]
        source: std::io::Error,
    },
    /// A pattern file with an error inside it.
    #[error("{path}: {message}")]
    InFile {
        /// The file.
        path: String,
        /// What is wrong in it.
        message: String,
    },
}

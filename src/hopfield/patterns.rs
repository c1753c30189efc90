//! Named pattern sets and their TOML file format.
//!
//! ```toml
//! size = "10x10"
//! [[pattern]]
//! name = "p0"
//! bits = "0110100110 1001011001 ..."   # row-major, 1 = white; spaces and _ are ignored
//! ```

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::bits::Bits;
use super::codebook::{self, CodebookConfig};
use super::HopfieldError;
use crate::grid::{BitGrid, GridSize};

/// One stored pattern and the name missions refer to it by.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NamedPattern {
    /// The name missions use (`takeoff`, `land`, …).
    pub name: String,
    /// The bits as printed.
    pub grid: BitGrid,
}

/// The patterns a recognizer knows, all of one grid size.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PatternSet {
    /// The size every pattern has.
    pub size: GridSize,
    /// The patterns, in file order: recognition reports their index.
    pub patterns: Vec<NamedPattern>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileSet {
    size: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    seed: Option<u64>,
    #[serde(rename = "pattern", default)]
    patterns: Vec<FilePattern>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FilePattern {
    name: String,
    bits: String,
}

/// Seed of the built-in set.
pub const BUILTIN_SEED: u64 = 7;

/// The built-in set, stored so that startup costs nothing; a test regenerates it from
/// [`BUILTIN_SEED`] and checks it is identical.
const BUILTIN_TOML: &str = include_str!("builtin.toml");

impl PatternSet {
    /// Checks names (non-empty, unique) and sizes.
    pub fn new(size: GridSize, patterns: Vec<NamedPattern>) -> Result<Self, HopfieldError> {
        GridSize::new(size.rows, size.cols)?;
        if patterns.is_empty() {
            return Err(HopfieldError::NoPatterns);
        }
        for (i, p) in patterns.iter().enumerate() {
            if p.name.trim().is_empty() {
                return Err(HopfieldError::BadSet(format!(
                    "pattern {i} has an empty name"
                )));
            }
            if patterns[..i].iter().any(|q| q.name == p.name) {
                return Err(HopfieldError::BadSet(format!(
                    "the name '{}' is used twice; give each pattern its own name",
                    p.name
                )));
            }
            if p.grid.size() != size {
                return Err(HopfieldError::BadSet(format!(
                    "pattern '{}' is {} but the set is {size}",
                    p.name,
                    p.grid.size()
                )));
            }
        }
        Ok(PatternSet { size, patterns })
    }

    /// Names the grids `p0`, `p1`, ….
    pub fn from_grids(grids: Vec<BitGrid>) -> Result<Self, HopfieldError> {
        let size = grids.first().ok_or(HopfieldError::NoPatterns)?.size();
        let patterns = grids
            .into_iter()
            .enumerate()
            .map(|(i, grid)| NamedPattern {
                name: format!("p{i}"),
                grid,
            })
            .collect();
        PatternSet::new(size, patterns)
    }

    /// A generated code (see [`codebook::generate`]).
    pub fn generate(cfg: &CodebookConfig) -> Result<Self, HopfieldError> {
        PatternSet::from_grids(codebook::generate(cfg)?.patterns)
    }

    /// The default set: 10 patterns of 10×10, generated with seed 7 (minimum distance over all
    /// rotations is checked by the tests).
    pub fn builtin() -> PatternSet {
        PatternSet::from_toml_str(BUILTIN_TOML).expect("built-in pattern set is valid")
    }

    /// Number of patterns.
    pub fn len(&self) -> usize {
        self.patterns.len()
    }
    /// Whether the set has no pattern.
    pub fn is_empty(&self) -> bool {
        self.patterns.is_empty()
    }
    /// The patterns' grids, in order.
    pub fn grids(&self) -> Vec<BitGrid> {
        self.patterns.iter().map(|p| p.grid.clone()).collect()
    }
    /// The patterns as packed states for the engines.
    pub fn bits(&self) -> Vec<Bits> {
        self.patterns
            .iter()
            .map(|p| Bits::from_grid(&p.grid))
            .collect()
    }
    /// Index of the pattern called `name`.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.patterns.iter().position(|p| p.name == name)
    }

    /// Reads a pattern file's text (`size` and `[[pattern]]` entries with `name` and `bits`).
    pub fn from_toml_str(s: &str) -> Result<Self, HopfieldError> {
        let f: FileSet = toml::from_str(s).map_err(|e| HopfieldError::Toml(e.to_string()))?;
        let size: GridSize = f.size.parse()?;
        let mut patterns = Vec::with_capacity(f.patterns.len());
        for p in f.patterns {
            let grid = BitGrid::parse(size, &p.bits)
                .map_err(|e| HopfieldError::BadSet(format!("pattern '{}': {e}", p.name)))?;
            patterns.push(NamedPattern { name: p.name, grid });
        }
        PatternSet::new(size, patterns)
    }

    /// TOML with one row of cells per space-separated group, so files read like the grids.
    pub fn to_toml_string(&self) -> String {
        self.to_toml_with_seed(None)
    }

    pub(crate) fn to_toml_with_seed(&self, seed: Option<u64>) -> String {
        let f = FileSet {
            size: self.size.to_string(),
            seed,
            patterns: self
                .patterns
                .iter()
                .map(|p| {
                    let s = p.grid.to_bit_string();
                    let rows: Vec<&str> = (0..self.size.rows)
                        .map(|r| &s[r * self.size.cols..(r + 1) * self.size.cols])
                        .collect();
                    FilePattern {
                        name: p.name.clone(),
                        bits: rows.join(" "),
                    }
                })
                .collect(),
        };
        toml::to_string(&f).expect("pattern sets serialise")
    }

    /// Reads a pattern file.
    pub fn load(path: &Path) -> Result<Self, HopfieldError> {
        let s = std::fs::read_to_string(path).map_err(|e| HopfieldError::Io {
            path: path.display().to_string(),
            source: e,
        })?;
        PatternSet::from_toml_str(&s).map_err(|e| HopfieldError::InFile {
            path: path.display().to_string(),
            message: e.to_string(),
        })
    }

    /// Writes the set as a pattern file that [`PatternSet::load`] reads back.
    pub fn save(&self, path: &Path) -> Result<(), HopfieldError> {
        std::fs::write(path, self.to_toml_string()).map_err(|e| HopfieldError::Io {
            path: path.display().to_string(),
            source: e,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn toml_round_trips() {
        let set = PatternSet::builtin();
        let s = set.to_toml_string();
        assert_eq!(PatternSet::from_toml_str(&s).unwrap(), set);
    }

    #[test]
    fn builtin_is_the_seeded_code() {
        let regenerated =
            PatternSet::generate(&CodebookConfig::new(GridSize::DEFAULT, 10, BUILTIN_SEED))
                .unwrap();
        assert_eq!(regenerated, PatternSet::builtin());
        let rep = codebook::analyze(&regenerated.grids());
        assert!(rep.min_distance >= 44);
    }

    #[test]
    fn bad_files_give_errors_that_name_the_problem() {
        let e = PatternSet::from_toml_str("size = \"10x10\"\n").unwrap_err();
        assert!(matches!(e, HopfieldError::NoPatterns));
        let e = PatternSet::from_toml_str(
            "size = \"4x4\"\n[[pattern]]\nname = \"a\"\nbits = \"0101\"\n",
        )
        .unwrap_err();
        assert!(e.to_string().contains("pattern 'a'"), "{e}");
        let e = PatternSet::from_toml_str("size = \"3x3\"\n").unwrap_err();
        assert!(e.to_string().contains("not supported"), "{e}");
        let two = "size = \"4x4\"\n[[pattern]]\nname = \"a\"\nbits = \"0101010101010101\"\n\
                   [[pattern]]\nname = \"a\"\nbits = \"0101010101010100\"\n";
        let e = PatternSet::from_toml_str(two).unwrap_err();
        assert!(e.to_string().contains("used twice"), "{e}");
        assert!(PatternSet::from_toml_str("size = [").is_err());
        let e = PatternSet::load(Path::new("/nonexistent/p.toml")).unwrap_err();
        assert!(e.to_string().contains("/nonexistent/p.toml"), "{e}");
    }
}

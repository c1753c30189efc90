//! The marker's data cells as a grid of bits: the one type that `render`, `detect` and `hopfield`
//! all speak, so that none of them needs to know the others.
//!
//! Conventions (shared by every module):
//! - Bits are stored row-major from the marker's top-left as printed; `true` = white = bit `1`
//!   (= +1 for a Hopfield neuron), `false` = black = bit `0` (= −1).
//! - [`BitGrid::rotate_cw`] returns the grid as it reads after the printed sheet has been turned
//!   90° clockwise. A detection that reads `g.rotate_cw()` (k times) of a stored pattern `g` has
//!   rotation `90·k` degrees.

use std::fmt;
use std::str::FromStr;

/// Rows × columns of data cells (the black border is not counted).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub struct GridSize {
    /// Data cells from top to bottom.
    pub rows: usize,
    /// Data cells from left to right.
    pub cols: usize,
}

impl GridSize {
    /// The layout the original system flew: 10×10 data cells inside a 1-cell border.
    pub const DEFAULT: GridSize = GridSize { rows: 10, cols: 10 };
    /// Smallest and largest supported side, in data cells.
    pub const MIN_SIDE: usize = 4;
    /// Largest supported side: beyond 16 cells a side the cells get too small to read at flying
    /// range.
    pub const MAX_SIDE: usize = 16;

    /// Checks the supported range (4 to 16 cells a side).
    pub fn new(rows: usize, cols: usize) -> Result<Self, GridError> {
        let ok = |n: usize| (Self::MIN_SIDE..=Self::MAX_SIDE).contains(&n);
        if ok(rows) && ok(cols) {
            Ok(GridSize { rows, cols })
        } else {
            Err(GridError::UnsupportedSize { rows, cols })
        }
    }

    /// Number of data cells.
    pub fn cells(&self) -> usize {
        self.rows * self.cols
    }

    /// The size after turning the marker by 90°.
    pub fn transposed(&self) -> GridSize {
        GridSize {
            rows: self.cols,
            cols: self.rows,
        }
    }
}

impl Default for GridSize {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl fmt::Display for GridSize {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}x{}", self.rows, self.cols)
    }
}

impl FromStr for GridSize {
    type Err = GridError;
    /// Parses `RxC` (also `R×C` or a single `N` for a square grid).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || GridError::BadSize(s.to_string());
        let t = s.trim();
        let (r, c) = match t.split_once(['x', 'X', '×']) {
            Some((r, c)) => (r.trim(), c.trim()),
            None => (t, t),
        };
        let rows = r.parse().map_err(|_| bad())?;
        let cols = c.parse().map_err(|_| bad())?;
        GridSize::new(rows, cols)
    }
}

/// Errors from building or parsing grids.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum GridError {
    /// A side outside 4 to 16 cells.
    #[error("grid size {rows}x{cols} is not supported: each side must be 4 to 16 cells")]
    UnsupportedSize {
        /// The rows asked for.
        rows: usize,
        /// The columns asked for.
        cols: usize,
    },
    /// Text that is not `ROWSxCOLS`; holds that text.
    #[error("'{0}' is not a grid size: write it as ROWSxCOLS, for example 10x10")]
    BadSize(String),
    /// A bit string or vector whose length does not match the grid.
    #[error("a {size} grid needs {expected} bits, got {got}")]
    WrongLength {
        /// The grid the bits were meant for.
        size: GridSize,
        /// Its number of cells.
        expected: usize,
        /// The number of bits given.
        got: usize,
    },
    /// A character other than `0`, `1`, white space or `_` in a bit string.
    #[error("bit string may hold only '0' and '1' (found {0:?})")]
    BadBit(char),
}

/// A grid of data cells read or to be printed. `true` is a white cell.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct BitGrid {
    size: GridSize,
    bits: Vec<bool>,
}

impl BitGrid {
    /// Builds a grid from row-major bits.
    pub fn new(size: GridSize, bits: Vec<bool>) -> Result<Self, GridError> {
        if bits.len() != size.cells() {
            return Err(GridError::WrongLength {
                size,
                expected: size.cells(),
                got: bits.len(),
            });
        }
        Ok(BitGrid { size, bits })
    }

    /// A grid of one colour.
    pub fn filled(size: GridSize, white: bool) -> Self {
        BitGrid {
            size,
            bits: vec![white; size.cells()],
        }
    }

    /// Parses a `0`/`1` string (white space and `_` are ignored, so rows may be separated).
    pub fn parse(size: GridSize, s: &str) -> Result<Self, GridError> {
        let mut bits = Vec::with_capacity(size.cells());
        for ch in s.chars() {
            match ch {
                '0' => bits.push(false),
                '1' => bits.push(true),
                c if c.is_whitespace() || c == '_' => {}
                c => return Err(GridError::BadBit(c)),
            }
        }
        BitGrid::new(size, bits)
    }

    /// The grid's rows × columns.
    pub fn size(&self) -> GridSize {
        self.size
    }
    /// Data-cell rows.
    pub fn rows(&self) -> usize {
        self.size.rows
    }
    /// Data-cell columns.
    pub fn cols(&self) -> usize {
        self.size.cols
    }
    /// Row-major bits, `true` = white.
    pub fn bits(&self) -> &[bool] {
        &self.bits
    }
    /// The cell at row `r`, column `c` (panics outside the grid, like slice indexing).
    pub fn get(&self, r: usize, c: usize) -> bool {
        self.bits[r * self.size.cols + c]
    }
    /// Sets the cell at row `r`, column `c` (panics outside the grid, like slice indexing).
    pub fn set(&mut self, r: usize, c: usize, white: bool) {
        self.bits[r * self.size.cols + c] = white;
    }

    /// The bits as a `0`/`1` string, row-major (the wire format of the JSON output and pattern files).
    pub fn to_bit_string(&self) -> String {
        self.bits
            .iter()
            .map(|&b| if b { '1' } else { '0' })
            .collect()
    }

    /// The grid as it reads after turning the printed marker 90° clockwise.
    pub fn rotate_cw(&self) -> BitGrid {
        let GridSize { rows, cols } = self.size;
        let out = GridSize {
            rows: cols,
            cols: rows,
        };
        let mut bits = vec![false; self.bits.len()];
        // Cell (r, c) of the original lands at (c, rows-1-r).
        for r in 0..rows {
            for c in 0..cols {
                bits[c * out.cols + (rows - 1 - r)] = self.get(r, c);
            }
        }
        BitGrid { size: out, bits }
    }

    /// `rotate_cw` applied `quarter_turns` times (any integer; taken modulo 4).
    pub fn rotated(&self, quarter_turns: i32) -> BitGrid {
        let mut g = self.clone();
        for _ in 0..quarter_turns.rem_euclid(4) {
            g = g.rotate_cw();
        }
        g
    }

    /// Every cell inverted (white ↔ black).
    pub fn inverted(&self) -> BitGrid {
        BitGrid {
            size: self.size,
            bits: self.bits.iter().map(|b| !b).collect(),
        }
    }

    /// Number of differing cells; `None` when the sizes differ.
    pub fn hamming(&self, other: &BitGrid) -> Option<usize> {
        (self.size == other.size).then(|| {
            self.bits
                .iter()
                .zip(&other.bits)
                .filter(|(a, b)| a != b)
                .count()
        })
    }

    /// Number of white cells.
    pub fn count_white(&self) -> usize {
        self.bits.iter().filter(|&&b| b).count()
    }
}

impl fmt::Display for BitGrid {
    /// One text row per grid row: `#` black, `.` white (how it looks printed).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for r in 0..self.rows() {
            for c in 0..self.cols() {
                f.write_str(if self.get(r, c) { "." } else { "#" })?;
            }
            if r + 1 < self.rows() {
                writeln!(f)?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(rows: usize, cols: usize) -> BitGrid {
        let size = GridSize::new(rows, cols).unwrap();
        let bits = (0..size.cells())
            .map(|i| (i * 7 + i / 3) % 3 == 0)
            .collect();
        BitGrid::new(size, bits).unwrap()
    }

    #[test]
    fn size_parses_and_checks_range() {
        assert_eq!("10x10".parse::<GridSize>().unwrap(), GridSize::DEFAULT);
        assert_eq!(
            "6X8".parse::<GridSize>().unwrap(),
            GridSize { rows: 6, cols: 8 }
        );
        assert_eq!(
            "5".parse::<GridSize>().unwrap(),
            GridSize { rows: 5, cols: 5 }
        );
        assert!(matches!(
            "3x10".parse::<GridSize>(),
            Err(GridError::UnsupportedSize { .. })
        ));
        assert!(matches!(
            "17x4".parse::<GridSize>(),
            Err(GridError::UnsupportedSize { .. })
        ));
        assert!(matches!(
            "tenxten".parse::<GridSize>(),
            Err(GridError::BadSize(_))
        ));
    }

    #[test]
    fn bit_string_round_trips() {
        let g = sample(6, 9);
        let s = g.to_bit_string();
        assert_eq!(s.len(), 54);
        assert_eq!(BitGrid::parse(g.size(), &s).unwrap(), g);
        assert!(matches!(
            BitGrid::parse(g.size(), "01"),
            Err(GridError::WrongLength {
                expected: 54,
                got: 2,
                ..
            })
        ));
        assert_eq!(BitGrid::parse(g.size(), "012"), Err(GridError::BadBit('2')));
    }

    #[test]
    fn rotate_cw_moves_top_left_to_top_right() {
        let size = GridSize::new(4, 5).unwrap();
        let mut g = BitGrid::filled(size, false);
        g.set(0, 0, true);
        let r = g.rotate_cw();
        assert_eq!(r.size(), GridSize { rows: 5, cols: 4 });
        assert!(r.get(0, 3));
        assert_eq!(r.count_white(), 1);
    }

    #[test]
    fn four_quarter_turns_are_identity() {
        for (rows, cols) in [(4, 4), (6, 9), (10, 10), (16, 5)] {
            let g = sample(rows, cols);
            assert_eq!(g.rotated(4), g);
            assert_eq!(g.rotated(1).rotated(-1), g);
            assert_eq!(g.rotated(2), g.rotate_cw().rotate_cw());
            assert_ne!(g.rotated(1), g);
        }
    }

    #[test]
    fn hamming_counts_differences() {
        let g = sample(10, 10);
        assert_eq!(g.hamming(&g), Some(0));
        assert_eq!(g.hamming(&g.inverted()), Some(100));
        assert_eq!(g.hamming(&sample(10, 9)), None);
    }
}

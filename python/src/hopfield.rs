//! `Patterns`, `Recognizer`, `render_marker`: the library's `hopfield` and `render::marker`.

use std::path::PathBuf;

use hopdrone::hopfield::codebook::CodebookConfig;
use hopdrone::hopfield::{
    EngineKind, PatternSet, Recognition, Recognizer as LibRecognizer, RecognizerConfig,
};
use numpy::PyArray2;
use pyo3::exceptions::{PyIndexError, PyValueError};
use pyo3::prelude::*;

use crate::arrays::{bits_array, bits_input};
use crate::detect::{grid_arg, Detection};
use crate::{guard, int_arg, lib_err, value_err};

/// A named set of patterns of one grid size (`hopdrone::hopfield::PatternSet`); a sequence of
/// `(name, bits)`.
#[pyclass(frozen, module = "hopdrone", name = "Patterns", sequence)]
#[derive(Clone)]
pub(crate) struct Patterns {
    pub(crate) inner: PatternSet,
}

#[pymethods]
impl Patterns {
    /// A generated code of `count` patterns, far apart in every rotation, the same as
    /// `hopdrone patterns generate --count COUNT --grid RxC --seed SEED`.
    #[staticmethod]
    #[pyo3(signature = (count, grid=None, seed=0))]
    fn generate(
        py: Python<'_>,
        count: i64,
        grid: Option<&Bound<'_, PyAny>>,
        seed: i64,
    ) -> PyResult<Self> {
        guard(|| {
            let count: usize = int_arg("count", count, 0, i64::MAX, "patterns")?;
            let seed: u64 = int_arg("seed", seed, 0, i64::MAX, "(any whole number)")?;
            let size = match grid {
                Some(g) => grid_arg(g)?,
                None => hopdrone::grid::GridSize::DEFAULT,
            };
            let cfg = CodebookConfig::new(size, count, seed);
            let inner = py
                .detach(|| PatternSet::generate(&cfg))
                .map_err(value_err)?;
            Ok(Patterns { inner })
        })
    }

    /// The built-in set the default mission flies by (10 patterns of 10×10).
    #[staticmethod]
    fn builtin() -> Self {
        Patterns {
            inner: PatternSet::builtin(),
        }
    }

    /// A pattern file (TOML, as `hopdrone patterns generate -o` writes).
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        guard(|| {
            Ok(Patterns {
                inner: PatternSet::load(&path).map_err(lib_err)?,
            })
        })
    }

    /// Patterns from `(name, bits)` pairs (bits: (rows, cols) of 0/1, all of one size).
    #[staticmethod]
    fn from_bits(items: &Bound<'_, PyAny>) -> PyResult<Self> {
        let mut pats = Vec::new();
        for item in items.try_iter()? {
            let (name, bits): (String, Bound<'_, PyAny>) = item?
                .extract()
                .map_err(|_| PyValueError::new_err("from_bits takes (name, bits) pairs"))?;
            let grid = bits_input(&bits, &format!("the bits of '{name}'"))?;
            pats.push(hopdrone::hopfield::NamedPattern { name, grid });
        }
        let size = pats
            .first()
            .map(|p| p.grid.size())
            .ok_or_else(|| value_err(hopdrone::hopfield::HopfieldError::NoPatterns))?;
        Ok(Patterns {
            inner: PatternSet::new(size, pats).map_err(value_err)?,
        })
    }

    fn save(&self, path: PathBuf) -> PyResult<()> {
        self.inner.save(&path).map_err(lib_err)
    }

    fn to_toml(&self) -> String {
        self.inner.to_toml_string()
    }

    #[getter]
    fn names(&self) -> Vec<String> {
        self.inner.patterns.iter().map(|p| p.name.clone()).collect()
    }

    #[getter]
    fn grid(&self) -> (usize, usize) {
        (self.inner.size.rows, self.inner.size.cols)
    }

    /// Position of the pattern named `name`, or None.
    fn index(&self, name: &str) -> Option<usize> {
        self.inner.index_of(name)
    }

    fn __len__(&self) -> usize {
        self.inner.len()
    }

    fn __getitem__<'py>(
        &self,
        py: Python<'py>,
        i: isize,
    ) -> PyResult<(String, Bound<'py, PyArray2<u8>>)> {
        let n = self.inner.len() as isize;
        let j = if i < 0 { i + n } else { i };
        if !(0..n).contains(&j) {
            return Err(PyIndexError::new_err(format!(
                "pattern index {i} out of range for {n} patterns"
            )));
        }
        let p = &self.inner.patterns[j as usize];
        Ok((p.name.clone(), bits_array(py, &p.grid)))
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<Patterns>()
            .is_ok_and(|o| o.get().inner == self.inner)
    }

    fn __repr__(&self) -> String {
        format!(
            "Patterns({} of {}: {})",
            self.inner.len(),
            self.inner.size,
            self.names().join(", ")
        )
    }
}

/// Rotation-aware recognition with rejection (`hopdrone::hopfield::Recognizer`).
#[pyclass(frozen, module = "hopdrone", name = "Recognizer")]
pub(crate) struct Recognizer {
    inner: LibRecognizer,
}

#[pymethods]
impl Recognizer {
    /// `rule`: `hebbian`, `storkey`, `pinv` (pseudo-inverse) or `dense` (dense associative
    /// memory); `radius`: the largest accepted distance in bits (None: from the set's minimum
    /// distance).
    #[new]
    #[pyo3(signature = (patterns, rule="hebbian", radius=None))]
    fn new(patterns: PyRef<'_, Patterns>, rule: &str, radius: Option<i64>) -> PyResult<Self> {
        guard(|| {
            let radius: Option<usize> = radius
                .map(|r| int_arg("radius", r, 0, i64::MAX, "bits"))
                .transpose()?;
            let engine: EngineKind = match rule.trim().to_ascii_lowercase().as_str() {
                "hebbian" | "storkey" | "pinv" | "dense" => rule.parse().map_err(value_err)?,
                other => {
                    return Err(PyValueError::new_err(format!(
                        "unknown rule '{other}': use hebbian, storkey, pinv or dense"
                    )))
                }
            };
            let cfg = RecognizerConfig {
                engine,
                radius,
                ..RecognizerConfig::default()
            };
            Ok(Recognizer {
                inner: LibRecognizer::new(patterns.inner.clone(), cfg).map_err(value_err)?,
            })
        })
    }

    /// `(name, rotation_deg, distance)` for bits (an array-like (rows, cols) of 0/1, or a
    /// `Detection`), or None when they are none of the patterns. `rotation_deg` (0, 90, 180,
    /// 270) is how far the pattern is turned clockwise in the bits; `distance` the bits that
    /// differ once it is turned back.
    fn recognize(
        &self,
        py: Python<'_>,
        bits: &Bound<'_, PyAny>,
    ) -> PyResult<Option<(String, u32, usize)>> {
        guard(|| {
            let grid = match bits.cast::<Detection>() {
                Ok(d) => d.get().lib.bits.clone(),
                Err(_) => bits_input(bits, "bits")?,
            };
            let r = py.detach(|| self.inner.recognize(&grid));
            Ok(match r {
                Recognition::Known {
                    name,
                    rotation,
                    distance,
                    ..
                } => Some((name.to_string(), rotation as u32 * 90, distance)),
                Recognition::Unknown { .. } => None,
            })
        })
    }

    /// Why `bits` are rejected (None when they are recognised): the library's reason.
    fn why_rejected(&self, bits: &Bound<'_, PyAny>) -> PyResult<Option<String>> {
        guard(|| {
            let grid = bits_input(bits, "bits")?;
            Ok(match self.inner.recognize(&grid) {
                Recognition::Unknown { reason } => Some(reason.to_string()),
                Recognition::Known { .. } => None,
            })
        })
    }

    #[getter]
    fn radius(&self) -> usize {
        self.inner.radius()
    }

    #[getter]
    fn rule(&self) -> &'static str {
        self.inner.config().engine.name()
    }

    #[getter]
    fn patterns(&self) -> Patterns {
        Patterns {
            inner: self.inner.set().clone(),
        }
    }

    fn __repr__(&self) -> String {
        format!(
            "Recognizer({} patterns of {}, rule='{}', radius={})",
            self.inner.set().len(),
            self.inner.set().size,
            self.rule(),
            self.inner.radius()
        )
    }
}

/// A flat marker image: `cell_px` pixels per cell, the black border and a white quiet zone of
/// `quiet_cells` cells (2, as `hopdrone render marker`) included; uint8, 0 black, 255 white.
#[pyfunction]
#[pyo3(signature = (bits, cell_px=10, quiet_cells=2))]
fn render_marker<'py>(
    py: Python<'py>,
    bits: &Bound<'py, PyAny>,
    cell_px: i64,
    quiet_cells: i64,
) -> PyResult<Bound<'py, PyAny>> {
    guard(|| {
        let grid = bits_input(bits, "bits")?;
        let cell_px: u32 = int_arg("cell_px", cell_px, 1, 1000, "pixels")?;
        let quiet_cells: u32 = int_arg("quiet_cells", quiet_cells, 0, 100, "cells")?;
        let img = hopdrone::render::marker::marker_image(&grid, cell_px, quiet_cells);
        Ok(crate::arrays::image_array(py, img, false))
    })
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Patterns>()?;
    m.add_class::<Recognizer>()?;
    m.add_function(wrap_pyfunction!(render_marker, m)?)?;
    Ok(())
}

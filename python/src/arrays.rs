//! numpy arrays at the boundary: images and bit grids in (checked, borrowed when they can be),
//! arrays out.

use hopdrone::grid::{BitGrid, GridSize};
use image::GrayImage;
use numpy::ndarray::{Array1, Array2};
use numpy::{
    IntoPyArray, PyArray1, PyArray2, PyArrayDescrMethods, PyArrayMethods, PyReadonlyArray2,
    PyUntypedArray, PyUntypedArrayMethods,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// What an image argument must be, for every error about one.
const IMAGE_WANTED: &str =
    "a numpy.ndarray of dtype uint8, shaped (height, width) for grey or (height, width, 3) for BGR as OpenCV gives it";

/// An image argument: borrowed in place when it is a C-contiguous grey array, else converted.
pub(crate) enum GrayInput<'py> {
    /// The caller's memory, read where it lies (the array is held so it cannot go away).
    Borrowed {
        array: PyReadonlyArray2<'py, u8>,
        width: u32,
        height: u32,
    },
    /// A copy: a grey array with other strides, or the grey of a BGR one.
    Owned(GrayImage),
}

impl GrayInput<'_> {
    /// The pixels, row-major, and the size.
    pub(crate) fn pixels(&self) -> (&[u8], u32, u32) {
        match self {
            GrayInput::Borrowed {
                array,
                width,
                height,
            } => (
                array.as_slice().expect("checked C-contiguous"),
                *width,
                *height,
            ),
            GrayInput::Owned(img) => (img.as_raw(), img.width(), img.height()),
        }
    }

    /// Whether the caller's memory is read in place.
    pub(crate) fn borrowed(&self) -> bool {
        matches!(self, GrayInput::Borrowed { .. })
    }
}

fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into())
}

fn shape_text(shape: &[usize]) -> String {
    let parts: Vec<String> = shape.iter().map(|d| d.to_string()).collect();
    if parts.len() == 1 {
        format!("({},)", parts[0])
    } else {
        format!("({})", parts.join(", "))
    }
}

/// Checks an image argument and borrows or converts it (see [`GrayInput`]).
pub(crate) fn gray_input<'py>(obj: &Bound<'py, PyAny>, name: &str) -> PyResult<GrayInput<'py>> {
    let py = obj.py();
    let Ok(arr) = obj.cast::<PyUntypedArray>() else {
        return Err(PyValueError::new_err(format!(
            "{name} must be {IMAGE_WANTED}; got a {}",
            type_name(obj)
        )));
    };
    let dtype = arr.dtype();
    if !dtype.is_equiv_to(&numpy::dtype::<u8>(py)) {
        return Err(PyValueError::new_err(format!(
            "{name} must be {IMAGE_WANTED}; got dtype {} (convert with .astype(numpy.uint8) after scaling to 0-255)",
            dtype
                .str()
                .map(|s| s.to_string())
                .unwrap_or_else(|_| "?".into())
        )));
    }
    let shape = arr.shape().to_vec();
    let ok_shape = match shape.len() {
        2 => true,
        3 => shape[2] == 3,
        _ => false,
    };
    if !ok_shape {
        return Err(PyValueError::new_err(format!(
            "{name} must be {IMAGE_WANTED}; got shape {}",
            shape_text(&shape)
        )));
    }
    let (h, w) = (shape[0], shape[1]);
    if h == 0 || w == 0 {
        return Err(PyValueError::new_err(format!(
            "{name} is empty (shape {}): give an image at least 1 pixel wide and high",
            shape_text(&shape)
        )));
    }
    let (Ok(w32), Ok(h32)) = (u32::try_from(w), u32::try_from(h)) else {
        return Err(PyValueError::new_err(format!(
            "{name} is too large (shape {})",
            shape_text(&shape)
        )));
    };
    if shape.len() == 2 {
        let a = obj.cast::<PyArray2<u8>>()?.readonly();
        if a.is_c_contiguous() {
            return Ok(GrayInput::Borrowed {
                array: a,
                width: w32,
                height: h32,
            });
        }
        let v = a.as_array();
        let mut img = GrayImage::new(w32, h32);
        for (dst, src) in img.iter_mut().zip(v.iter()) {
            *dst = *src;
        }
        return Ok(GrayInput::Owned(img));
    }
    let a = obj.cast::<numpy::PyArray3<u8>>()?.readonly();
    let v = a.as_array();
    let mut img = GrayImage::new(w32, h32);
    for (dst, px) in img.iter_mut().zip(v.rows()) {
        *dst = bgr_to_gray(px[0], px[1], px[2]);
    }
    Ok(GrayInput::Owned(img))
}

/// Grey of a BGR pixel with OpenCV's weights and rounding (`cv2.cvtColor(…, COLOR_BGR2GRAY)`:
/// BT.601, 14-bit fixed point), so a BGR frame gives exactly the detections of its grey
/// conversion by OpenCV, and a grey image stacked into three channels its own grey.
#[inline]
pub(crate) fn bgr_to_gray(b: u8, g: u8, r: u8) -> u8 {
    const B: u32 = 1868;
    const G: u32 = 9617;
    const R: u32 = 4899;
    ((b as u32 * B + g as u32 * G + r as u32 * R + (1 << 13)) >> 14) as u8
}

/// A grid of cells from an array-like of 0/1 (or bools) shaped (rows, cols), row-major from
/// the printed top-left; 1 = white.
pub(crate) fn bits_input(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<BitGrid> {
    let py = obj.py();
    let np = py.import("numpy")?;
    let wanted = "an array-like of 0 and 1 (or bools) shaped (rows, cols), 1 = white";
    let arr = np.call_method1("asarray", (obj,)).map_err(|_| {
        PyValueError::new_err(format!("{name} must be {wanted}; got a {}", type_name(obj)))
    })?;
    let arr_u = arr.cast::<PyUntypedArray>()?;
    let kind: String = arr_u.dtype().getattr("kind")?.extract()?;
    if !matches!(kind.as_str(), "b" | "i" | "u") {
        return Err(PyValueError::new_err(format!(
            "{name} must be {wanted}; got dtype {}",
            arr_u.dtype().str()?
        )));
    }
    let shape = arr_u.shape().to_vec();
    if shape.len() != 2 {
        return Err(PyValueError::new_err(format!(
            "{name} must be {wanted}; got shape {}",
            shape_text(&shape)
        )));
    }
    let size = GridSize::new(shape[0], shape[1]).map_err(|e| {
        PyValueError::new_err(format!("{name} is shaped {}: {e}", shape_text(&shape)))
    })?;
    let as_i64 = arr.call_method1("astype", ("int64",))?;
    let a = as_i64.cast::<PyArray2<i64>>()?.readonly();
    let mut cells = Vec::with_capacity(size.cells());
    for &v in a.as_array().iter() {
        match v {
            0 => cells.push(false),
            1 => cells.push(true),
            other => {
                return Err(PyValueError::new_err(format!(
                    "{name} must hold only 0 and 1 (1 = white); found {other}"
                )))
            }
        }
    }
    BitGrid::new(size, cells).map_err(crate::value_err)
}

/// A grid as a uint8 (rows, cols) array, 1 = white.
pub(crate) fn bits_array<'py>(py: Python<'py>, grid: &BitGrid) -> Bound<'py, PyArray2<u8>> {
    let v: Vec<u8> = grid.bits().iter().map(|&b| b as u8).collect();
    Array2::from_shape_vec((grid.rows(), grid.cols()), v)
        .expect("rows × cols cells")
        .into_pyarray(py)
}

/// A grey image as a uint8 (height, width) array, or (height, width, 3) with the grey in each
/// channel when `bgr`.
pub(crate) fn image_array<'py>(py: Python<'py>, img: GrayImage, bgr: bool) -> Bound<'py, PyAny> {
    let (w, h) = (img.width() as usize, img.height() as usize);
    if bgr {
        let mut v = Vec::with_capacity(w * h * 3);
        for &p in img.as_raw() {
            v.extend_from_slice(&[p, p, p]);
        }
        return numpy::ndarray::Array3::from_shape_vec((h, w, 3), v)
            .expect("h × w × 3")
            .into_pyarray(py)
            .into_any();
    }
    Array2::from_shape_vec((h, w), img.into_raw())
        .expect("h × w")
        .into_pyarray(py)
        .into_any()
}

pub(crate) fn vec_f64<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    Array1::from_vec(v).into_pyarray(py)
}

pub(crate) fn mat_f64<'py>(py: Python<'py>, rows: usize, v: Vec<f64>) -> Bound<'py, PyArray2<f64>> {
    let cols = v.len() / rows;
    Array2::from_shape_vec((rows, cols), v)
        .expect("rows × cols")
        .into_pyarray(py)
}

pub(crate) fn mat_f32<'py>(py: Python<'py>, rows: usize, v: Vec<f32>) -> Bound<'py, PyArray2<f32>> {
    let cols = v.len() / rows;
    Array2::from_shape_vec((rows, cols), v)
        .expect("rows × cols")
        .into_pyarray(py)
}

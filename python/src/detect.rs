//! `Detector`, `Detection`, `Pose`, `Camera`, `read_image`: the library's `detect`, `detect::pose`
//! and `camera` on numpy arrays.

use std::path::PathBuf;

use hopdrone::camera::Camera as LibCamera;
use hopdrone::detect::pose::{self, MarkerPose};
use hopdrone::detect::{
    Detection as LibDetection, Detector as LibDetector, DetectorConfig, GrayView,
};
use hopdrone::grid::GridSize;
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

use crate::arrays::{self, gray_input};
use crate::{guard, int_arg, lib_err, value_err};

/// `(rows, cols)` or `"RxC"`.
pub(crate) fn grid_arg(obj: &Bound<'_, PyAny>) -> PyResult<GridSize> {
    let bad = || {
        PyValueError::new_err(
            "grid must be (rows, cols) of data cells, e.g. (10, 10), or a string like \"10x10\"",
        )
    };
    if let Ok(s) = obj.extract::<String>() {
        return s.parse::<GridSize>().map_err(value_err);
    }
    let (r, c): (usize, usize) = obj.extract().map_err(|_| bad())?;
    GridSize::new(r, c).map_err(value_err)
}

/// A Python value as TOML (what `DetectorConfig::from_toml` reads).
fn to_toml(obj: &Bound<'_, PyAny>, key: &str) -> PyResult<toml::Value> {
    if obj.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(obj.extract()?));
    }
    if obj.is_instance_of::<PyInt>() {
        return Ok(toml::Value::Integer(obj.extract()?));
    }
    if obj.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(obj.extract()?));
    }
    if obj.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(obj.extract()?));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut t = toml::Table::new();
        for (k, v) in d.iter() {
            let k: String = k
                .extract()
                .map_err(|_| PyValueError::new_err(format!("'{key}': keys must be strings")))?;
            let v = to_toml(&v, &k)?;
            t.insert(k, v);
        }
        return Ok(toml::Value::Table(t));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let mut items = Vec::new();
        for v in obj.try_iter()? {
            items.push(to_toml(&v?, key)?);
        }
        return Ok(toml::Value::Array(items));
    }
    // numpy scalars and anything else that knows its number.
    if let Ok(f) = obj.extract::<f64>() {
        return Ok(toml::Value::Float(f));
    }
    Err(PyValueError::new_err(format!(
        "'{key}': {} is not a setting's value (give a number, bool, str or list)",
        obj.repr()?
    )))
}

/// A TOML value as Python.
pub(crate) fn from_toml<'py>(py: Python<'py>, v: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        toml::Value::String(s) => PyString::new(py, s).into_any(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        toml::Value::Float(f) => PyFloat::new(py, *f).into_any(),
        toml::Value::Boolean(b) => PyBool::new(py, *b).to_owned().into_any(),
        toml::Value::Datetime(d) => PyString::new(py, &d.to_string()).into_any(),
        toml::Value::Array(a) => {
            let l = PyList::empty(py);
            for x in a {
                l.append(from_toml(py, x)?)?;
            }
            l.into_any()
        }
        toml::Value::Table(t) => {
            let d = PyDict::new(py);
            for (k, x) in t {
                d.set_item(k, from_toml(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// `config=`: a dict of `DetectorConfig` keys, or the path of a TOML file of them.
pub(crate) fn config_arg(obj: &Bound<'_, PyAny>) -> PyResult<DetectorConfig> {
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut table = toml::Table::new();
        for (k, v) in d.iter() {
            let k: String = k
                .extract()
                .map_err(|_| PyValueError::new_err("config keys must be strings"))?;
            let value = if k == "grid" && !v.is_instance_of::<PyDict>() {
                let g = grid_arg(&v)?;
                let mut t = toml::Table::new();
                t.insert("rows".into(), toml::Value::Integer(g.rows as i64));
                t.insert("cols".into(), toml::Value::Integer(g.cols as i64));
                toml::Value::Table(t)
            } else {
                to_toml(&v, &k)?
            };
            table.insert(k, value);
        }
        let text = toml::to_string(&table).map_err(value_err)?;
        return DetectorConfig::from_toml(&text).map_err(value_err);
    }
    let path: PathBuf = obj.extract().map_err(|_| {
        PyValueError::new_err(
            "config must be a dict of detector settings or the path of a TOML file of them",
        )
    })?;
    // The CLI's messages (`--config`, `--detector`).
    let text = std::fs::read_to_string(&path).map_err(|e| {
        lib_err(Context(
            format!("cannot read detector settings '{}'", path.display()),
            e,
        ))
    })?;
    DetectorConfig::from_toml(&text).map_err(|e| {
        value_err(Context(
            format!("detector settings '{}'", path.display()),
            e,
        ))
    })
}

/// An error with the context the CLI adds to it.
#[derive(Debug)]
pub(crate) struct Context<E>(pub String, pub E);

impl<E: std::fmt::Display> std::fmt::Display for Context<E> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.0, self.1)
    }
}

impl<E: std::fmt::Debug + std::fmt::Display> std::error::Error for Context<E> {}

/// A pinhole camera with OpenCV's five distortion coefficients (`hopdrone::camera::Camera`).
#[pyclass(frozen, module = "hopdrone", name = "Camera")]
#[derive(Clone)]
pub(crate) struct Camera {
    pub(crate) inner: LibCamera,
}

#[pymethods]
impl Camera {
    #[new]
    #[pyo3(signature = (fx, fy, cx, cy, k1=0.0, k2=0.0, p1=0.0, p2=0.0, k3=0.0, width=0, height=0))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        fx: f64,
        fy: f64,
        cx: f64,
        cy: f64,
        k1: f64,
        k2: f64,
        p1: f64,
        p2: f64,
        k3: f64,
        width: i64,
        height: i64,
    ) -> PyResult<Self> {
        let width = int_arg("width", width, 0, u32::MAX.into(), "pixels (0: any)")?;
        let height = int_arg("height", height, 0, u32::MAX.into(), "pixels (0: any)")?;
        let inner = LibCamera {
            width,
            height,
            fx,
            fy,
            cx,
            cy,
            k1,
            k2,
            p1,
            p2,
            k3,
        };
        inner.validate().map_err(value_err)?;
        Ok(Camera { inner })
    }

    /// The CLI's `tello`: a published calibration of the Tello's 960×720 stream.
    #[staticmethod]
    fn tello() -> Self {
        Camera {
            inner: LibCamera::tello_calibrated(),
        }
    }

    /// The CLI's `tello-ideal`: the renders' and the simulator's distortion-free camera.
    #[staticmethod]
    fn tello_ideal() -> Self {
        Camera {
            inner: LibCamera::tello(),
        }
    }

    /// A camera TOML file (`hopdrone calibrate` writes one).
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        guard(|| {
            Ok(Camera {
                inner: LibCamera::load(&path).map_err(lib_err)?,
            })
        })
    }

    /// Writes the camera as TOML (what `load` reads).
    fn save(&self, path: PathBuf) -> PyResult<()> {
        std::fs::write(&path, self.inner.to_toml()).map_err(|e| {
            lib_err(Context(
                format!("cannot write camera file {}", path.display()),
                e,
            ))
        })
    }

    fn to_toml(&self) -> String {
        self.inner.to_toml()
    }

    /// This camera for a frame of another size: scaled when the aspect ratio matches.
    fn for_image(&self, width: i64, height: i64) -> PyResult<Self> {
        let width = int_arg("width", width, 1, u32::MAX.into(), "pixels")?;
        let height = int_arg("height", height, 1, u32::MAX.into(), "pixels")?;
        Ok(Camera {
            inner: self.inner.for_image(width, height).map_err(value_err)?,
        })
    }

    #[getter]
    fn fx(&self) -> f64 {
        self.inner.fx
    }
    #[getter]
    fn fy(&self) -> f64 {
        self.inner.fy
    }
    #[getter]
    fn cx(&self) -> f64 {
        self.inner.cx
    }
    #[getter]
    fn cy(&self) -> f64 {
        self.inner.cy
    }
    #[getter]
    fn k1(&self) -> f64 {
        self.inner.k1
    }
    #[getter]
    fn k2(&self) -> f64 {
        self.inner.k2
    }
    #[getter]
    fn p1(&self) -> f64 {
        self.inner.p1
    }
    #[getter]
    fn p2(&self) -> f64 {
        self.inner.p2
    }
    #[getter]
    fn k3(&self) -> f64 {
        self.inner.k3
    }
    #[getter]
    fn width(&self) -> u32 {
        self.inner.width
    }
    #[getter]
    fn height(&self) -> u32 {
        self.inner.height
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<Camera>()
            .is_ok_and(|o| o.get().inner == self.inner)
    }

    fn __repr__(&self) -> String {
        let c = &self.inner;
        format!(
            "Camera(fx={}, fy={}, cx={}, cy={}, k1={}, k2={}, p1={}, p2={}, k3={}, width={}, height={})",
            c.fx, c.fy, c.cx, c.cy, c.k1, c.k2, c.p1, c.p2, c.k3, c.width, c.height
        )
    }
}

/// A marker's pose from its corners: marker → camera, as `hopdrone detect --marker-size` gives it.
#[pyclass(frozen, module = "hopdrone", name = "Pose")]
pub(crate) struct Pose {
    /// Marker centre in the camera frame (m; x right, y down, z forward).
    #[pyo3(get)]
    t: Py<PyArray1<f64>>,
    /// Rotation marker → camera (row-major 3×3).
    #[pyo3(get, name = "R")]
    r: Py<PyArray2<f64>>,
    #[pyo3(get)]
    distance: f64,
    #[pyo3(get)]
    reproj_px: f64,
    #[pyo3(get)]
    ambiguity: f64,
    #[pyo3(get)]
    bearing_deg: f64,
    #[pyo3(get)]
    elevation_deg: f64,
    #[pyo3(get)]
    yaw_deg: f64,
}

#[pymethods]
impl Pose {
    fn __repr__(&self) -> String {
        format!(
            "Pose(distance={:.3}, bearing_deg={:+.1}, elevation_deg={:+.1}, yaw_deg={:+.1}, reproj_px={:.2}, ambiguity={:.2})",
            self.distance,
            self.bearing_deg,
            self.elevation_deg,
            self.yaw_deg,
            self.reproj_px,
            self.ambiguity
        )
    }
}

fn pose_object(py: Python<'_>, p: &MarkerPose) -> PyResult<Py<Pose>> {
    let rot = p.rotation();
    let mut r = Vec::with_capacity(9);
    for i in 0..3 {
        for j in 0..3 {
            r.push(rot.col(j)[i]);
        }
    }
    Py::new(
        py,
        Pose {
            t: arrays::vec_f64(py, p.translation().to_array().to_vec()).unbind(),
            r: arrays::mat_f64(py, 3, r).unbind(),
            distance: p.distance(),
            reproj_px: p.best.reproj_px,
            ambiguity: p.ambiguity,
            bearing_deg: p.bearing_deg(),
            elevation_deg: p.elevation_deg(),
            yaw_deg: p.yaw_deg(),
        },
    )
}

/// One marker found in a frame.
#[pyclass(frozen, module = "hopdrone", name = "Detection")]
pub(crate) struct Detection {
    /// Outer corners of the black border, float32 (4, 2) of (x, y), clockwise from the corner the
    /// bits were read from: as `hopdrone detect --json`.
    #[pyo3(get)]
    corners: Py<PyArray2<f32>>,
    /// Data cells, uint8 (rows, cols), 1 = white, row-major from `corners[0]`.
    #[pyo3(get)]
    bits: Py<PyArray2<u8>>,
    #[pyo3(get)]
    margin: f32,
    #[pyo3(get)]
    contrast: f32,
    /// With `marker_size=` and `camera=` on the detector: the marker's pose, or None when the
    /// corners give none.
    #[pyo3(get)]
    pose: Option<Py<Pose>>,
    #[pyo3(get)]
    rows: usize,
    #[pyo3(get)]
    cols: usize,
    pub(crate) lib: LibDetection,
}

#[pymethods]
impl Detection {
    /// The bits as the CLI's string of 0/1 (row-major).
    #[getter]
    fn bit_string(&self) -> String {
        self.lib.bits.to_bit_string()
    }

    fn __repr__(&self) -> String {
        let c = &self.lib.corners;
        format!(
            "Detection({}x{}, margin={:.2}, corners=[({:.1}, {:.1}), ({:.1}, {:.1}), ({:.1}, {:.1}), ({:.1}, {:.1})]{})",
            self.rows,
            self.cols,
            self.margin,
            c[0].x,
            c[0].y,
            c[1].x,
            c[1].y,
            c[2].x,
            c[2].y,
            c[3].x,
            c[3].y,
            if self.pose.is_some() { ", pose" } else { "" }
        )
    }
}

pub(crate) fn detection_object(
    py: Python<'_>,
    d: LibDetection,
    pose: Option<&MarkerPose>,
) -> PyResult<Py<Detection>> {
    let corners: Vec<f32> = d.corners.iter().flat_map(|c| [c.x, c.y]).collect();
    Py::new(
        py,
        Detection {
            corners: arrays::mat_f32(py, 4, corners).unbind(),
            bits: arrays::bits_array(py, &d.bits).unbind(),
            margin: d.margin,
            contrast: d.contrast,
            pose: pose.map(|p| pose_object(py, p)).transpose()?,
            rows: d.rows,
            cols: d.cols,
            lib: d,
        },
    )
}

/// The marker detector (`hopdrone::detect::Detector`).
#[pyclass(frozen, module = "hopdrone", name = "Detector")]
pub(crate) struct Detector {
    inner: LibDetector,
    pose: Option<(f64, LibCamera)>,
}

impl Detector {
    /// Detects (with the GIL released) and estimates poses; the stage times too.
    fn run<'py>(
        &self,
        py: Python<'py>,
        image: &Bound<'py, PyAny>,
    ) -> PyResult<(Vec<Py<Detection>>, hopdrone::detect::StageTimes)> {
        let input = gray_input(image, "image")?;
        let (px, w, h) = input.pixels();
        let camera = match &self.pose {
            Some((_, cam)) => Some(cam.for_image(w, h).map_err(value_err)?),
            None => None,
        };
        let grid = self.inner.config().grid;
        let size = self.pose.as_ref().map(|(s, _)| *s);
        let (found, poses, times) = py.detach(|| {
            let view = GrayView::from_raw(w, h, px).expect("w × h pixels");
            let (found, times) = self.inner.detect_view_timed(&view);
            let poses: Vec<Option<MarkerPose>> = match (&camera, size) {
                (Some(cam), Some(size)) => found
                    .iter()
                    .map(|d| pose::estimate_detection(d, size, grid, cam).ok())
                    .collect(),
                _ => vec![None; found.len()],
            };
            (found, poses, times)
        });
        let out = found
            .into_iter()
            .zip(&poses)
            .map(|(d, p)| detection_object(py, d, p.as_ref()))
            .collect::<PyResult<Vec<_>>>()?;
        Ok((out, times))
    }
}

#[pymethods]
impl Detector {
    #[new]
    #[pyo3(signature = (grid=None, decimate=None, config=None, *, marker_size=None, camera=None))]
    fn new(
        grid: Option<&Bound<'_, PyAny>>,
        decimate: Option<i64>,
        config: Option<&Bound<'_, PyAny>>,
        marker_size: Option<f64>,
        camera: Option<PyRef<'_, Camera>>,
    ) -> PyResult<Self> {
        guard(|| {
            let mut cfg = match config {
                Some(c) => config_arg(c)?,
                None => DetectorConfig::default(),
            };
            if let Some(g) = grid {
                cfg.grid = grid_arg(g)?;
            }
            if let Some(d) = decimate {
                cfg.decimate = int_arg(
                    "decimate",
                    d,
                    0,
                    i64::MAX,
                    "(0 automatic, 1 full resolution, N)",
                )?;
            }
            cfg.validate().map_err(value_err)?;
            let pose = match (marker_size, camera) {
                (None, None) => None,
                (None, Some(_)) => {
                    return Err(PyValueError::new_err(
                        "camera= is for poses: give marker_size= (the printed border's outer edge, metres) too",
                    ))
                }
                (Some(m), _) if !(m.is_finite() && m > 0.0 && m <= 100.0) => {
                    return Err(PyValueError::new_err(format!(
                        "marker_size must be a positive number of metres (got {m})"
                    )))
                }
                (Some(m), Some(c)) => Some((m, c.inner)),
                (Some(m), None) => Some((m, LibCamera::tello_calibrated())),
            };
            Ok(Detector {
                inner: LibDetector::new(cfg),
                pose,
            })
        })
    }

    /// Every marker of the detector's grid in `image` (uint8, (H, W) grey or (H, W, 3) BGR).
    fn detect(&self, py: Python<'_>, image: &Bound<'_, PyAny>) -> PyResult<Vec<Py<Detection>>> {
        guard(|| Ok(self.run(py, image)?.0))
    }

    /// `detect` and the time of each stage in milliseconds, as measured inside the library
    /// (`total` is the detection alone, without crossing from Python).
    fn detect_timed<'py>(
        &self,
        py: Python<'py>,
        image: &Bound<'py, PyAny>,
    ) -> PyResult<(Vec<Py<Detection>>, Bound<'py, PyDict>)> {
        guard(|| {
            let (d, t) = self.run(py, image)?;
            let ms = |x: std::time::Duration| x.as_secs_f64() * 1e3;
            let times = PyDict::new(py);
            for (k, v) in [
                ("decimate", t.decimate),
                ("threshold", t.threshold),
                ("contours", t.contours),
                ("quads", t.quads),
                ("refine", t.refine),
                ("decode", t.decode),
                ("merge", t.merge),
                ("small", t.small),
                ("total", t.total),
            ] {
                times.set_item(k, ms(v))?;
            }
            times.set_item("candidates", t.candidates)?;
            Ok((d, times))
        })
    }

    /// Whether `image` would be read in place (a C-contiguous uint8 (H, W) array) rather than
    /// copied or converted first.
    #[staticmethod]
    fn reads_in_place(image: &Bound<'_, PyAny>) -> PyResult<bool> {
        Ok(gray_input(image, "image")?.borrowed())
    }

    /// The detector's settings (every `DetectorConfig` key), as `config=` takes them.
    #[getter]
    fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let t: toml::Table = toml::from_str(&self.inner.config().to_toml()).map_err(value_err)?;
        from_toml(py, &toml::Value::Table(t))
    }

    #[getter]
    fn grid(&self) -> (usize, usize) {
        let g = self.inner.config().grid;
        (g.rows, g.cols)
    }

    #[getter]
    fn marker_size(&self) -> Option<f64> {
        self.pose.as_ref().map(|(m, _)| *m)
    }

    #[getter]
    fn camera(&self) -> Option<Camera> {
        self.pose.as_ref().map(|(_, c)| Camera { inner: *c })
    }

    fn __repr__(&self) -> String {
        let g = self.inner.config().grid;
        format!(
            "Detector(grid=({}, {}), decimate={}{})",
            g.rows,
            g.cols,
            self.inner.config().decimate,
            match &self.pose {
                Some((m, _)) => format!(", marker_size={m}"),
                None => String::new(),
            }
        )
    }
}

/// Reads an image file (PNG, JPEG) as `hopdrone detect` does: uint8 (H, W) grey, or with
/// `color=True` (H, W, 3) BGR.
#[pyfunction]
#[pyo3(signature = (path, color=false))]
fn read_image<'py>(py: Python<'py>, path: PathBuf, color: bool) -> PyResult<Bound<'py, PyAny>> {
    guard(|| {
        if !path.exists() {
            return Err(pyo3::exceptions::PyFileNotFoundError::new_err(format!(
                "{}: no such file or folder: check the path",
                path.display()
            )));
        }
        let img = py.detach(|| image::open(&path)).map_err(|e| {
            lib_err(Context(
                format!(
                    "{}: not a readable image: give a PNG or JPEG file",
                    path.display()
                ),
                e,
            ))
        })?;
        if !color {
            return Ok(arrays::image_array(py, img.into_luma8(), false));
        }
        let rgb = img.into_rgb8();
        let (w, h) = (rgb.width() as usize, rgb.height() as usize);
        let mut v = rgb.into_raw();
        for px in v.chunks_exact_mut(3) {
            px.swap(0, 2);
        }
        use numpy::IntoPyArray;
        Ok(numpy::ndarray::Array3::from_shape_vec((h, w, 3), v)
            .expect("h × w × 3")
            .into_pyarray(py)
            .into_any())
    })
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Detector>()?;
    m.add_class::<Detection>()?;
    m.add_class::<Pose>()?;
    m.add_class::<Camera>()?;
    m.add_function(wrap_pyfunction!(read_image, m)?)?;
    Ok(())
}

//! `Mission` and `fly()`: the whole pilot, as `hopdrone fly` runs it (`src/cli/fly.rs`), over
//! the library's `pilot::fly`.

use std::io::Write;
use std::net::{IpAddr, Ipv4Addr, SocketAddr};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

use hopdrone::camera::Camera as LibCamera;
use hopdrone::pilot::flight::median_p95;
use hopdrone::pilot::transcript::LINE_QUEUE;
use hopdrone::pilot::{FlightConfig, FlightReport, LineSink, Mission, Outcome, Transcript};
use hopdrone::view::{About, Tee, View, ViewConfig, DEFAULT_ADDR};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::detect::{config_arg, Camera};
use crate::drone::{client_err, install_exit_signals, target, Drone, Target};
use crate::hopfield::Patterns;
use crate::{guard, int_arg, interruptible_ticking, lib_err, HopdroneError};

/// A mission: which pattern means which commands (`hopdrone::pilot::Mission`).
#[pyclass(frozen, module = "hopdrone", name = "Mission")]
pub(crate) struct PyMission {
    pub(crate) inner: Mission,
}

/// A mission argument as the CLI's `--mission` takes it: a file, or a built-in name when no
/// file of that name exists (`src/cli/mission.rs`).
fn load_mission(p: &Path) -> PyResult<Mission> {
    if !p.exists() {
        if let Some(m) = p.to_str().and_then(Mission::builtin_named) {
            return Ok(m);
        }
        return Err(HopdroneError::new_err(format!(
            "no mission file {} and no built-in mission of that name (built-in: {}; 'hopdrone mission show > my.toml' writes the default to start from)",
            p.display(),
            Mission::BUILTIN_NAMES.join(", ")
        )));
    }
    Mission::load(p).map_err(lib_err)
}

#[pymethods]
impl PyMission {
    /// A mission file (TOML), or a built-in mission by name (`default`, `course`,
    /// `course-blind`) when no file of that name exists.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        guard(|| {
            Ok(PyMission {
                inner: load_mission(&path)?,
            })
        })
    }

    /// The built-in default mission (`hopdrone mission show` prints it).
    #[staticmethod]
    fn default() -> Self {
        PyMission {
            inner: Mission::builtin(),
        }
    }

    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }

    /// The patterns the mission flies by.
    #[getter]
    fn patterns(&self) -> Patterns {
        Patterns {
            inner: self.inner.patterns.clone(),
        }
    }

    /// Every pattern's commands, in order: `{name: [command, ...]}`.
    #[getter]
    fn bindings(&self) -> Vec<(String, Vec<String>)> {
        self.inner
            .bindings
            .iter()
            .map(|b| {
                (
                    b.name.clone(),
                    b.commands.iter().map(|c| c.to_string()).collect(),
                )
            })
            .collect()
    }

    fn to_toml(&self) -> String {
        self.inner.to_toml_string()
    }

    /// The mission as `hopdrone mission show --json` prints it.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = self.inner.to_json().to_string();
        py.import("json")?.call_method1("loads", (text,))
    }

    fn __repr__(&self) -> String {
        format!(
            "Mission('{}', {} patterns of {})",
            self.inner.name,
            self.inner.patterns.len(),
            self.inner.patterns.size
        )
    }
}

/// `view=`: True (127.0.0.1:8080), a port, an IP, `IP:PORT` or `localhost[:PORT]` (`--view`).
fn view_addr(obj: &Bound<'_, PyAny>) -> PyResult<SocketAddr> {
    let lo = IpAddr::V4(Ipv4Addr::LOCALHOST);
    if let Ok(b) = obj.extract::<bool>() {
        if b {
            return Ok(DEFAULT_ADDR.parse().expect("a valid address"));
        }
    } else if let Ok(port) = obj.extract::<u16>() {
        return Ok(SocketAddr::new(lo, port));
    } else if let Ok(s) = obj.extract::<String>() {
        let s = s.trim();
        if let Ok(a) = s.parse::<SocketAddr>() {
            return Ok(a);
        }
        if let Ok(p) = s.parse::<u16>() {
            return Ok(SocketAddr::new(lo, p));
        }
        if let Ok(ip) = s.trim_matches(|c| c == '[' || c == ']').parse::<IpAddr>() {
            return Ok(SocketAddr::new(ip, 8080));
        }
        if s.eq_ignore_ascii_case("localhost") {
            return Ok(DEFAULT_ADDR.parse().expect("a valid address"));
        }
        if let Some((h, p)) = s.split_once(':') {
            if let (true, Ok(p)) = (h.eq_ignore_ascii_case("localhost"), p.parse::<u16>()) {
                return Ok(SocketAddr::new(lo, p));
            }
        }
    }
    Err(PyValueError::new_err(format!(
        "{} is not an address to serve the view on: give IP:PORT (e.g. '127.0.0.1:8080', or '0.0.0.0:8080' for other machines), a port, an IP, or True",
        obj.repr()?
    )))
}

/// Lines the transcript's writer thread hands to the calling thread, which prints them.
#[derive(Clone, Default)]
struct Lines(Arc<Mutex<Vec<u8>>>);

impl Write for Lines {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.0
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .extend_from_slice(buf);
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl Lines {
    fn take(&self) -> String {
        let mut b = self.0.lock().unwrap_or_else(|p| p.into_inner());
        let text = String::from_utf8_lossy(&b).into_owned();
        b.clear();
        text
    }
}

fn ms_pair<'py>(
    py: Python<'py>,
    v: Option<(std::time::Duration, std::time::Duration)>,
) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        None => py.None().into_bound(py),
        Some((m, p)) => {
            let d = PyDict::new(py);
            d.set_item("median", m.as_secs_f64() * 1e3)?;
            d.set_item("p95", p.as_secs_f64() * 1e3)?;
            d.into_any()
        }
    })
}

/// The flight report as a dict: what `hopdrone fly`'s summary says.
fn report_dict<'py>(
    py: Python<'py>,
    r: &FlightReport,
    d: &Drone,
    video: &hopdrone::video::source::UdpSource,
    lines: Vec<String>,
) -> PyResult<Bound<'py, PyDict>> {
    use hopdrone::video::source::FrameSource as _;
    let out = PyDict::new(py);
    let (kind, reason, error) = match &r.outcome {
        Outcome::Landed => ("landed", None, None),
        Outcome::Cancelled => ("cancelled", None, None),
        Outcome::Aborted(why) => ("aborted", Some(why.clone()), None),
        Outcome::LandingFailed { why, error } => {
            ("landing_failed", Some(why.clone()), Some(error.clone()))
        }
    };
    out.set_item("outcome", r.outcome.to_string())?;
    out.set_item("kind", kind)?;
    out.set_item("reason", reason)?;
    out.set_item("error", error)?;
    out.set_item("ok", r.outcome == Outcome::Landed)?;
    out.set_item("landing_failed", r.outcome.landing_failed())?;
    out.set_item("frames", r.frames)?;
    let fired = PyList::empty(py);
    for (frame, name) in &r.fired {
        let f = PyDict::new(py);
        f.set_item("frame", frame)?;
        f.set_item("name", name)?;
        fired.append(f)?;
    }
    out.set_item("fired", fired)?;
    out.set_item("latency_ms", ms_pair(py, median_p95(&r.latencies))?)?;
    out.set_item("settle_ms", ms_pair(py, median_p95(&r.settle))?)?;
    out.set_item("touchdown", r.touchdown.to_string())?;
    out.set_item("processing_ms", ms_pair(py, r.processing_summary())?)?;
    out.set_item("peak_rss_bytes", r.peak_rss_bytes)?;
    let v = video.stats();
    let vd = PyDict::new(py);
    vd.set_item("decoded", v.decoder.decoded)?;
    vd.set_item("failed", v.decoder.failed)?;
    vd.set_item("dropped", v.decoder.dropped)?;
    vd.set_item("skipped", v.skipped)?;
    out.set_item("video", vd)?;
    let c = d.client.stats();
    let cd = PyDict::new(py);
    cd.set_item("sent", c.sent)?;
    cd.set_item("keepalives", c.keepalives)?;
    cd.set_item("stale_replies", c.stale_replies)?;
    cd.set_item("lost_moves", c.lost_moves)?;
    cd.set_item("land_attempts", c.land_attempts)?;
    out.set_item("commands", cd)?;
    out.set_item("transcript", lines)?;
    Ok(out)
}

/// Flies `mission` with the drone at `drone` (an address, or a `hopdrone.Sim`) as
/// `hopdrone fly` does, printing its transcript; returns the flight report as a dict.
#[pyfunction]
#[pyo3(signature = (mission, drone=None, view=None, *, camera=None, detector=None, min_battery=15, record=None, transcript=true))]
#[allow(clippy::too_many_arguments)]
fn fly<'py>(
    py: Python<'py>,
    mission: &Bound<'py, PyAny>,
    drone: Option<&Bound<'py, PyAny>>,
    view: Option<&Bound<'py, PyAny>>,
    camera: Option<&Bound<'py, PyAny>>,
    detector: Option<&Bound<'py, PyAny>>,
    min_battery: i64,
    record: Option<PathBuf>,
    transcript: bool,
) -> PyResult<Bound<'py, PyDict>> {
    guard(|| {
        let min_battery: u8 = int_arg("min_battery", min_battery, 0, 100, "%")?;
        let mission = match mission.cast::<PyMission>() {
            Ok(pm) => pm.get().inner.clone(),
            Err(_) => {
                let p: PathBuf = mission.extract().map_err(|_| {
                    PyValueError::new_err(
                        "mission must be a hopdrone.Mission, a mission file or a built-in mission's name",
                    )
                })?;
                load_mission(&p)?
            }
        };
        let default_drone = pyo3::types::PyString::new(py, "192.168.10.1").into_any();
        let t = target(drone.unwrap_or(&default_drone))?;
        let on_sim = matches!(t, Target::Sim(_));
        let title = match &t {
            Target::Sim(c) => format!("fly {} (simulator)", c.0.command),
            Target::Drone(a) => format!("fly {a}"),
        };
        // The simulator renders through the ideal Tello camera (`hopdrone demo`'s default);
        // a real Tello is the published calibration (`hopdrone fly`'s).
        let camera = match camera {
            None if on_sim => LibCamera::tello(),
            None => LibCamera::tello_calibrated(),
            Some(c) => match c.cast::<Camera>() {
                Ok(c) => c.get().inner,
                Err(_) => {
                    let s: String = c.extract().map_err(|_| {
                        PyValueError::new_err(
                            "camera must be a hopdrone.Camera, 'tello', 'tello-ideal' or a camera TOML file",
                        )
                    })?;
                    LibCamera::from_arg(&s).map_err(lib_err)?
                }
            },
        };
        let flight = FlightConfig {
            camera,
            detector: detector.map(config_arg).transpose()?,
            ..FlightConfig::default()
        };
        let d = py.detach(|| Drone::open(t, 8890, 11111, min_battery))?;
        let video = py.detach(|| d.video_source())?;
        let cancel = Arc::new(AtomicBool::new(false));
        let view = match view {
            None => None,
            Some(v) if v.is_none() => None,
            Some(v) => {
                let addr = view_addr(v)?;
                let about = About::flight(&title, &mission, &flight, min_battery);
                let view =
                    View::start(ViewConfig::at(addr), about, cancel.clone()).map_err(lib_err)?;
                let out = py.import("sys")?.getattr("stdout")?;
                out.call_method1("write", (format!("view: {}\n", view.url()),))?;
                if let Some(tok) = view.token() {
                    out.call_method1(
                        "write",
                        (format!("view: not on loopback, so every request needs this token (scripts: header 'Authorization: Bearer {tok}')\n"),),
                    )?;
                }
                Some(view)
            }
        };
        install_exit_signals(py)?;
        let lines = Lines::default();
        let mut all_lines: Vec<String> = Vec::new();
        let sink = LineSink::spawn("transcript", lines.clone(), LINE_QUEUE);
        let mut tr = Transcript::new(sink.clone());
        if let Some(dir) = &record {
            tr = tr.recording(dir).map_err(|e| {
                lib_err(crate::detect::Context(
                    format!("recording into {}", dir.display()),
                    e,
                ))
            })?;
        }
        let print = |py: Python<'_>, all: &mut Vec<String>| -> PyResult<()> {
            let text = lines.take();
            if text.is_empty() {
                return Ok(());
            }
            all.extend(text.lines().map(str::to_string));
            if transcript {
                let out = py.import("sys")?.getattr("stdout")?;
                out.call_method1("write", (text,))?;
                out.call_method0("flush")?;
            }
            Ok(())
        };
        let (dr, vid, cancel2) = (d.clone(), video.clone(), cancel.clone());
        let view_ref = view.as_ref();
        let mission_ref = &mission;
        let flight_ref = &flight;
        let tr_ref = &mut tr;
        let result = interruptible_ticking(
            py,
            move || {
                let mut observer = Tee {
                    first: tr_ref,
                    view: view_ref.map(View::observer),
                };
                let latest = vid.latest();
                let r = hopdrone::pilot::fly(
                    mission_ref,
                    &latest,
                    &dr.client,
                    &dr.state,
                    &cancel2,
                    flight_ref,
                    &mut observer,
                );
                if let Ok(rep) = &r {
                    if let Some(v) = view_ref {
                        v.report(rep);
                    }
                    // Printed here, so that it is seen even when Ctrl-C then raises instead of
                    // the report being returned: the line that cannot be missed, last.
                    if let Outcome::LandingFailed { error, .. } = &rep.outcome {
                        eprintln!("error: {error}");
                        eprintln!("{}", hopdrone::pilot::LANDING_FAILED);
                    }
                }
                r
            },
            || cancel.store(true, Ordering::SeqCst),
            |py| print(py, &mut all_lines),
        );
        if record.is_some() {
            // The folder holds what was queued before the call returns (at most a few s).
            py.detach(|| tr.flush(std::time::Duration::from_secs(5)));
        }
        py.detach(|| sink.flush(std::time::Duration::from_secs(1)));
        print(py, &mut all_lines)?;
        let report = result?.map_err(|e| match e {
            hopdrone::pilot::FlightError::Tello(t) => client_err(py, t),
            other => lib_err(other),
        })?;
        report_dict(py, &report, &d, &video, all_lines)
    })
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyMission>()?;
    m.add_function(wrap_pyfunction!(fly, m)?)?;
    Ok(())
}

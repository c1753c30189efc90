//! `Sim`: the library's `tello::sim::Simulator` in this process, on loopback.
//!
//! A simulator sends its telemetry and video to ports of the client's host that it is told when
//! it starts. `Sim` binds those two sockets itself, on free loopback ports, before the simulator
//! starts (as `hopdrone demo` does), and keeps them for the client to come: a `Tello` or `fly()`
//! given the simulator's address, or the `Sim` itself, takes them over ([`claim`]). So several
//! simulators and test runs never fight over ports 8889, 8890 and 11111.

use std::net::{IpAddr, Ipv4Addr, SocketAddr};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, MutexGuard, Weak};
use std::time::Duration;

use hopdrone::pilot::Mission;
use hopdrone::tello::sim::video::RenderedVideo;
use hopdrone::tello::sim::{Scenario, SimConfig, Simulator};
use hopdrone::tello::{StateListener, StateListenerConfig};
use hopdrone::video::source::{UdpConfig, UdpSource};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::{guard, int_arg, lib_err, HopdroneError};

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

/// The client's end of an in-process simulator: where its commands go, and the sockets its
/// telemetry and video arrive on.
pub(crate) struct SimLink {
    pub(crate) command: SocketAddr,
    pub(crate) state: Arc<StateListener>,
    pub(crate) video: Arc<UdpSource>,
    in_use: AtomicBool,
}

/// A client's hold on a [`SimLink`]: one client at a time, as one drone has one pilot.
pub(crate) struct SimClaim(pub(crate) Arc<SimLink>);

impl Drop for SimClaim {
    fn drop(&mut self) {
        self.0.in_use.store(false, Ordering::SeqCst);
    }
}

/// Running simulators, newest last.
static RUNNING: Mutex<Vec<Weak<SimLink>>> = Mutex::new(Vec::new());

/// The newest running simulator at `addr` (an IP alone matches any port) that no client holds.
/// `Err` names why a simulator at that address cannot be had.
pub(crate) fn claim(addr: SocketAddr, any_port: bool) -> Result<Option<SimClaim>, String> {
    let mut running = lock(&RUNNING);
    running.retain(|w| w.strong_count() > 0);
    let mut busy = false;
    for link in running.iter().rev().filter_map(Weak::upgrade) {
        let matches = link.command.ip() == addr.ip() && (any_port || link.command == addr);
        if !matches {
            continue;
        }
        if link
            .in_use
            .compare_exchange(false, true, Ordering::SeqCst, Ordering::SeqCst)
            .is_ok()
        {
            return Ok(Some(SimClaim(link)));
        }
        busy = true;
    }
    if busy {
        return Err(format!(
            "the simulator at {addr} already has a client: end() that Tello (or let its flight finish) first, or start another Sim"
        ));
    }
    Ok(None)
}

struct Running {
    sim: Simulator,
    link: Arc<SimLink>,
}

/// A simulated Tello on loopback (`hopdrone sim` in this process).
#[pyclass(frozen, module = "hopdrone", name = "Sim")]
pub(crate) struct Sim {
    running: Mutex<Option<Running>>,
    command: SocketAddr,
    state_port: u16,
    video_port: u16,
    time_scale: f64,
    fps: u32,
}

impl Sim {
    fn with<T>(&self, f: impl FnOnce(&Running) -> PyResult<T>) -> PyResult<T> {
        match lock(&self.running).as_ref() {
            Some(r) => f(r),
            None => Err(HopdroneError::new_err(
                "this simulator has stopped (its with block ended, or close() was called)",
            )),
        }
    }

    /// A hold on this simulator's link, for a client given the `Sim` itself; `Ok(Err(why))`
    /// when another client holds it.
    pub(crate) fn claim(&self) -> PyResult<Result<SimClaim, String>> {
        self.with(|r| {
            if r.link
                .in_use
                .compare_exchange(false, true, Ordering::SeqCst, Ordering::SeqCst)
                .is_err()
            {
                return Ok(Err(format!(
                    "the simulator at {} already has a client: end() that Tello (or let its flight finish) first",
                    self.command
                )));
            }
            Ok(Ok(SimClaim(r.link.clone())))
        })
    }

    fn stop(&self) -> Option<hopdrone::tello::sim::Record> {
        let r = lock(&self.running).take()?;
        let mut running = lock(&RUNNING);
        running.retain(|w| w.upgrade().is_some_and(|l| !Arc::ptr_eq(&l, &r.link)));
        drop(running);
        Some(r.sim.shutdown())
    }
}

/// A scenario argument: a TOML file, or `"default"` / `"course"` for the built-in ones.
fn scenario_arg(scenario: Option<PathBuf>, mission: &Mission) -> PyResult<Scenario> {
    Ok(match scenario {
        None if mission.name.starts_with("course") => Scenario::course(),
        None => Scenario::builtin(),
        Some(p) if !p.exists() && p.as_os_str() == "default" => Scenario::builtin(),
        Some(p) if !p.exists() && p.as_os_str() == "course" => Scenario::course(),
        Some(p) => Scenario::load(&p).map_err(lib_err)?,
    })
}

#[pymethods]
impl Sim {
    /// `scenario`: a scenario TOML file (`hopdrone sim --show-scenario` prints one), or None for
    /// the built-in one; markers named without bits take them from `mission`'s patterns (the
    /// default mission when None). `time_scale`: simulated seconds per real second. `fps`: the
    /// camera's frames per second once `streamon` is sent.
    #[new]
    #[pyo3(signature = (scenario=None, time_scale=1.0, *, mission=None, fps=15))]
    fn new(
        py: Python<'_>,
        scenario: Option<PathBuf>,
        time_scale: f64,
        mission: Option<PyRef<'_, crate::fly::PyMission>>,
        fps: i64,
    ) -> PyResult<Self> {
        guard(|| {
            if !(time_scale.is_finite() && (0.01..=100.0).contains(&time_scale)) {
                return Err(PyValueError::new_err(format!(
                    "time_scale must be between 0.01 and 100, got {time_scale}"
                )));
            }
            let fps: u32 = int_arg("fps", fps, 1, 60, "frames per second")?;
            let mission = match &mission {
                Some(m) => m.inner.clone(),
                None => Mission::builtin(),
            };
            let mut scenario = scenario_arg(scenario, &mission)?;
            // As `hopdrone sim --mission`: markers named without bits get the mission's.
            scenario.resolve_patterns(|name| {
                mission
                    .patterns
                    .index_of(name)
                    .map(|i| mission.patterns.patterns[i].grid.clone())
            });
            let lo = IpAddr::V4(Ipv4Addr::LOCALHOST);
            let (sim, link) = py.detach(|| -> PyResult<_> {
                let state = StateListener::start(StateListenerConfig {
                    bind: SocketAddr::new(lo, 0),
                    from_ip: Some(lo),
                    ..Default::default()
                })
                .map_err(lib_err)?;
                let video = UdpSource::bind(UdpConfig {
                    bind: SocketAddr::new(lo, 0),
                    only_from: Some(lo),
                    ..Default::default()
                })
                .map_err(lib_err)?;
                let sim = Simulator::start(
                    SimConfig {
                        bind: lo,
                        command_port: 0,
                        state_port: state.local_addr().port(),
                        video_port: video.local_addr().port(),
                        time_scale,
                        fps,
                        video: Some(RenderedVideo::new(Default::default())),
                        ..SimConfig::default()
                    },
                    scenario,
                )
                .map_err(lib_err)?;
                let link = Arc::new(SimLink {
                    command: sim.command_addr(),
                    state: Arc::new(state),
                    video: Arc::new(video),
                    in_use: AtomicBool::new(false),
                });
                Ok((sim, link))
            })?;
            lock(&RUNNING).push(Arc::downgrade(&link));
            Ok(Sim {
                command: link.command,
                state_port: link.state.local_addr().port(),
                video_port: link.video.local_addr().port(),
                running: Mutex::new(Some(Running { sim, link })),
                time_scale,
                fps,
            })
        })
    }

    /// The simulator's IP: give it to `Tello(...)` or `fly(..., drone=...)`.
    #[getter]
    fn host(&self) -> String {
        self.command.ip().to_string()
    }

    /// Its command port (a free one, not 8889).
    #[getter]
    fn command_port(&self) -> u16 {
        self.command.port()
    }

    /// The local ports its telemetry and video go to (held for the client).
    #[getter]
    fn state_port(&self) -> u16 {
        self.state_port
    }

    #[getter]
    fn video_port(&self) -> u16 {
        self.video_port
    }

    #[getter]
    fn time_scale(&self) -> f64 {
        self.time_scale
    }

    #[getter]
    fn fps(&self) -> u32 {
        self.fps
    }

    /// Whether the simulator still runs.
    #[getter]
    fn running(&self) -> bool {
        lock(&self.running).is_some()
    }

    /// The simulated drone now: `airborne`, `height_cm`, `battery`, `x_m`, `y_m`, `z_m`,
    /// `yaw_deg` (true pose), `nominal` (where dead reckoning puts it), `motors_on`, `moving`,
    /// `streaming`, `sdk_mode`, `speed_cm_s`, `sim_time`.
    fn status<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = self.with(|r| Ok(r.sim.status()))?;
        let d = PyDict::new(py);
        d.set_item("airborne", s.flying)?;
        d.set_item("height_cm", s.pose.z * 100.0)?;
        d.set_item("battery", s.battery)?;
        d.set_item("x_m", s.pose.x)?;
        d.set_item("y_m", s.pose.y)?;
        d.set_item("z_m", s.pose.z)?;
        d.set_item("yaw_deg", s.pose.yaw_deg)?;
        let n = PyDict::new(py);
        n.set_item("x_m", s.nominal.x)?;
        n.set_item("y_m", s.nominal.y)?;
        n.set_item("z_m", s.nominal.z)?;
        n.set_item("yaw_deg", s.nominal.yaw_deg)?;
        d.set_item("nominal", n)?;
        d.set_item("motors_on", s.motors_on)?;
        d.set_item("moving", s.moving)?;
        d.set_item("streaming", s.streaming)?;
        d.set_item("sdk_mode", s.sdk_mode)?;
        d.set_item("speed_cm_s", s.speed_cm_s)?;
        d.set_item("sim_time", s.sim_time)?;
        Ok(d)
    }

    /// Every command the simulated drone received, in order (wire text).
    fn received(&self) -> PyResult<Vec<String>> {
        self.with(|r| Ok(r.sim.record().commands()))
    }

    /// Everything the simulator received and did (its record, as `hopdrone sim --record`
    /// writes it), as a dict.
    fn record<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let json = self.with(|r| Ok(r.sim.record().to_json()))?;
        py.import("json")?.call_method1("loads", (json,))
    }

    /// Sets the simulated battery (%), e.g. to see take-off refused on a low battery.
    fn set_battery(&self, percent: f64) -> PyResult<()> {
        if !(percent.is_finite() && (0.0..=100.0).contains(&percent)) {
            return Err(PyValueError::new_err(format!(
                "percent must be 0 to 100, got {percent}"
            )));
        }
        self.with(|r| {
            r.sim.set_battery(percent);
            Ok(())
        })
    }

    /// Waits (up to `timeout` s) until the simulated drone is on the ground; returns whether it is.
    #[pyo3(signature = (timeout=10.0))]
    fn wait_landed(&self, py: Python<'_>, timeout: f64) -> PyResult<bool> {
        let t = Duration::from_secs_f64(timeout.clamp(0.0, 3600.0));
        self.with(|r| Ok(py.detach(|| r.sim.wait_until(t, |s| !s.flying))))
    }

    /// Stops the simulator (what leaving its `with` block does). Returns its record as a dict,
    /// or None when it had stopped already.
    fn close<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        let rec = py.detach(|| self.stop());
        match rec {
            Some(r) => Ok(Some(
                py.import("json")?.call_method1("loads", (r.to_json(),))?,
            )),
            None => Ok(None),
        }
    }

    fn __enter__(slf: Py<Self>) -> Py<Self> {
        slf
    }

    #[pyo3(signature = (*_exc))]
    fn __exit__(&self, py: Python<'_>, _exc: &Bound<'_, pyo3::types::PyTuple>) -> bool {
        py.detach(|| self.stop());
        false
    }

    fn __repr__(&self) -> String {
        format!(
            "Sim(host='{}', command_port={}, time_scale={}, fps={}{})",
            self.host(),
            self.command.port(),
            self.time_scale,
            self.fps,
            if self.running() { "" } else { ", stopped" }
        )
    }
}

impl Drop for Sim {
    fn drop(&mut self) {
        self.stop();
    }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Sim>()?;
    Ok(())
}

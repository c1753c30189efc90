//! `Tello`: djitellopy's names over the library's `tello::Client` (one command in flight, a lost
//! move never re-sent, keep-alive, the safety landing), and `FrameRead`, the newest video frame.
//! The link and its landings are `drone.rs`'s.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::{Duration, Instant};

use hopdrone::tello::state::State;
use hopdrone::tello::{Command, Reply, TelloError as LibTelloError};
use hopdrone::video::latest::Latest;
use hopdrone::video::source::{Frame, UdpSource};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::drone::{
    _land_all_at_exit, client_err, install_exit_signals, on_ctrl_c, target, tello_error, Drone,
    Target,
};
use crate::{guard, int_arg, interruptible};

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

/// How long `connect()` waits for the first telemetry packet, and take-off for fresh telemetry
/// with a battery reading.
const STATE_WAIT: Duration = Duration::from_secs(3);
/// Take-off needs telemetry younger than this (the flight loop's `takeoff_max_state_age`).
const TAKEOFF_STATE_AGE: Duration = Duration::from_secs(1);

/// The newest video frame, as djitellopy's `BackgroundFrameRead`.
#[pyclass(frozen, module = "hopdrone", name = "FrameRead")]
pub(crate) struct FrameRead {
    latest: Arc<Latest<Frame>>,
    last: Mutex<Frame>,
    color: bool,
    stopped: AtomicBool,
    _video: Arc<UdpSource>,
}

#[pymethods]
impl FrameRead {
    /// The newest decoded frame: uint8 (720, 960) grey, or (720, 960, 3) BGR (the grey in each
    /// channel: the decoder reads luma only) with `get_frame_read(color=True)`. The same frame
    /// again until a newer one has arrived.
    #[getter]
    fn frame<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        let mut last = lock(&self.last);
        if !self.stopped.load(Ordering::SeqCst) {
            if let Some(f) = self.latest.take() {
                *last = f;
            }
        }
        crate::arrays::image_array(py, last.image.clone(), self.color)
    }

    /// The newest frame's number in the stream (frames never taken are skipped, not queued).
    #[getter]
    fn frame_index(&self) -> u64 {
        lock(&self.last).index
    }

    /// Seconds since the newest frame's last datagram arrived.
    #[getter]
    fn age_s(&self) -> f64 {
        lock(&self.last).arrived.elapsed().as_secs_f64()
    }

    #[getter]
    fn stopped(&self) -> bool {
        self.stopped.load(Ordering::SeqCst)
    }

    /// Stops taking new frames (`.frame` keeps the last one).
    fn stop(&self) {
        self.stopped.store(true, Ordering::SeqCst);
    }
}

/// A Tello with djitellopy's method names over hopdrone's client.
#[pyclass(frozen, module = "hopdrone", name = "Tello")]
pub(crate) struct Tello {
    drone: Mutex<Option<Arc<Drone>>>,
    host: String,
    allow_emergency: bool,
}

impl Tello {
    fn drone(&self, py: Python<'_>) -> PyResult<Arc<Drone>> {
        lock(&self.drone).clone().ok_or_else(|| {
            tello_error(
                py,
                "this Tello has ended (end() was called or its with block was left): create a new one".into(),
                None,
                None,
                "ended",
            )
        })
    }

    /// Sends one command with the GIL released; Ctrl-C lands (see [`on_ctrl_c`]).
    fn send(&self, py: Python<'_>, cmd: Command) -> PyResult<Reply> {
        let d = self.drone(py)?;
        let (c, c2) = (d.client.clone(), d.client.clone());
        let r = interruptible(py, move || c.send(&cmd), move || on_ctrl_c(&c2))?;
        r.map_err(|e| client_err(py, e))
    }

    fn send_text(&self, py: Python<'_>, text: &str) -> PyResult<Reply> {
        let cmd: Command = text.parse().map_err(crate::value_err)?;
        self.send(py, cmd)
    }

    /// The newest telemetry, if it is fresh.
    fn fresh_state(&self, py: Python<'_>) -> PyResult<State> {
        let d = self.drone(py)?;
        match d.state.latest() {
            None => Err(tello_error(
                py,
                format!(
                    "no telemetry from the drone yet: call connect() first (it waits for the state on UDP port {})",
                    d.state.local_addr().port()
                ),
                None,
                None,
                "no_state",
            )),
            Some(t) if t.arrived.elapsed() > Duration::from_secs(1) => Err(tello_error(
                py,
                format!(
                    "no telemetry from the drone for {:.1} s: is it still on and in range?",
                    t.arrived.elapsed().as_secs_f64()
                ),
                None,
                None,
                "no_state",
            )),
            Some(t) => Ok(t.state),
        }
    }

    fn field(&self, py: Python<'_>, key: &str, v: impl Fn(&State) -> Option<i32>) -> PyResult<i32> {
        let s = self.fresh_state(py)?;
        v(&s).ok_or_else(|| {
            tello_error(
                py,
                format!("the drone's state packets carry no '{key}'"),
                None,
                None,
                "no_state",
            )
        })
    }
}

fn wait_first_state(d: &Drone) -> Result<(), String> {
    let port = d.state.local_addr().port();
    match d.state.wait_newer(None, STATE_WAIT) {
        Some(t) => {
            let _ = d.client.observe_state(&t.state);
            Ok(())
        }
        None => Err(format!(
            "no state packets on UDP port {port} within 3 s: is the computer on the Tello's Wi-Fi, and does a firewall let UDP {port} in?"
        )),
    }
}

/// Take-off waits for fresh telemetry that carries a battery reading (the flight loop's rule),
/// then hands the battery to the client, which refuses a take-off below its limit.
fn wait_ready_for_takeoff(d: &Drone) -> Result<(), String> {
    let deadline = Instant::now() + STATE_WAIT;
    loop {
        let latest = d.state.latest();
        if let Some(t) = &latest {
            if t.arrived.elapsed() <= TAKEOFF_STATE_AGE && t.state.bat.is_some() {
                let _ = d.client.observe_state(&t.state);
                return Ok(());
            }
        }
        if Instant::now() >= deadline {
            return Err(match latest {
                None => "take-off refused: no telemetry yet (take-off waits for the drone's state; call connect() first)".into(),
                Some(t) if t.arrived.elapsed() > TAKEOFF_STATE_AGE => format!(
                    "take-off refused: telemetry {:.1} s old: take-off needs it younger than {:.1} s",
                    t.arrived.elapsed().as_secs_f64(),
                    TAKEOFF_STATE_AGE.as_secs_f64()
                ),
                Some(_) => "take-off refused: battery unknown (the state packets carry no 'bat'): take-off waits for a reading".into(),
            });
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[pymethods]
impl Tello {
    /// `host`: the drone's IP (or IP:PORT), or a `hopdrone.Sim` (a loopback address of a `Sim`
    /// running in this process reaches that simulator). Nothing is sent until `connect()`.
    #[new]
    #[pyo3(signature = (host=None, *, allow_emergency=false, min_battery=15, state_port=8890, video_port=11111))]
    fn new(
        py: Python<'_>,
        host: Option<&Bound<'_, PyAny>>,
        allow_emergency: bool,
        min_battery: i64,
        state_port: i64,
        video_port: i64,
    ) -> PyResult<Self> {
        guard(|| {
            let min_battery: u8 = int_arg("min_battery", min_battery, 0, 100, "%")?;
            let state_port: u16 = int_arg("state_port", state_port, 0, 65535, "(a UDP port)")?;
            let video_port: u16 = int_arg("video_port", video_port, 0, 65535, "(a UDP port)")?;
            let default_host = pyo3::types::PyString::new(py, "192.168.10.1").into_any();
            let t = target(host.unwrap_or(&default_host))?;
            let name = match &t {
                Target::Sim(c) => c.0.command.to_string(),
                Target::Drone(a) => a.to_string(),
            };
            let d = py.detach(|| Drone::open(t, state_port, video_port, min_battery))?;
            Ok(Tello {
                drone: Mutex::new(Some(d)),
                host: name,
                allow_emergency,
            })
        })
    }

    /// The drone's command address.
    #[getter]
    fn address(&self) -> String {
        self.host.clone()
    }

    /// Whether the drone may be in the air (the client's belief, overruled by fresh telemetry).
    #[getter]
    fn is_flying(&self) -> bool {
        lock(&self.drone)
            .as_ref()
            .is_some_and(|d| d.client.is_airborne())
    }

    /// Whether the video is on (`streamon()` answered ok, no `streamoff()` since).
    #[getter]
    fn stream_on(&self) -> bool {
        lock(&self.drone)
            .as_ref()
            .is_some_and(|d| d.streaming.load(Ordering::SeqCst))
    }

    /// Enters SDK mode (`command`) and, with `wait_for_state`, waits up to 3 s for telemetry.
    #[pyo3(signature = (wait_for_state=true))]
    fn connect(&self, py: Python<'_>, wait_for_state: bool) -> PyResult<()> {
        guard(|| {
            let d = self.drone(py)?;
            let (d1, c2) = (d.clone(), d.client.clone());
            let r = interruptible(
                py,
                move || -> Result<(), Result<LibTelloError, String>> {
                    d1.client.enter_sdk_mode().map_err(Ok)?;
                    if wait_for_state {
                        wait_first_state(&d1).map_err(Err)?;
                    }
                    Ok(())
                },
                move || on_ctrl_c(&c2),
            )?;
            install_exit_signals(py)?;
            match r {
                Ok(()) => Ok(()),
                Err(Ok(e)) => Err(client_err(py, e)),
                Err(Err(m)) => Err(tello_error(py, m, Some("command".into()), None, "no_state")),
            }
        })
    }

    /// Takes off once fresh telemetry with a battery reading is there; refused below the
    /// client's battery limit (15 %).
    fn takeoff(&self, py: Python<'_>) -> PyResult<()> {
        guard(|| {
            let d = self.drone(py)?;
            let (d1, c2) = (d.clone(), d.client.clone());
            let r = interruptible(
                py,
                move || -> Result<(), Result<LibTelloError, String>> {
                    wait_ready_for_takeoff(&d1).map_err(Err)?;
                    d1.client.takeoff().map_err(Ok)
                },
                move || on_ctrl_c(&c2),
            )?;
            match r {
                Ok(()) => Ok(()),
                Err(Ok(e)) => Err(client_err(py, e)),
                Err(Err(m)) => Err(tello_error(
                    py,
                    m,
                    Some("takeoff".into()),
                    None,
                    "not_ready",
                )),
            }
        })
    }

    /// Sends `land`; when its reply does not come, lands through the client's safety path
    /// (retried until the telemetry shows the drone down, 30 s at most), after which this
    /// Tello refuses to take off again.
    fn land(&self, py: Python<'_>) -> PyResult<()> {
        guard(|| {
            let d = self.drone(py)?;
            let (c, c2) = (d.client.clone(), d.client.clone());
            let r = interruptible(
                py,
                move || match c.land() {
                    Ok(()) => Ok(()),
                    Err(e @ LibTelloError::Refused { .. }) => Err(e),
                    Err(e) => {
                        tracing::warn!("land: {e}; landing through the safety path");
                        c.land_safely()
                    }
                },
                move || on_ctrl_c(&c2),
            )?;
            r.map_err(|e| client_err(py, e))
        })
    }

    /// Motors off at once: the drone falls. Refused unless the Tello was made with
    /// `allow_emergency=True` (or this call passes it).
    #[pyo3(signature = (allow_emergency=None))]
    fn emergency(&self, py: Python<'_>, allow_emergency: Option<bool>) -> PyResult<()> {
        guard(|| {
            if !allow_emergency.unwrap_or(self.allow_emergency) {
                return Err(tello_error(
                    py,
                    "emergency() refused: it stops the motors at once and the drone falls; create the Tello with allow_emergency=True to allow it (land() lands)".into(),
                    Some("emergency".into()),
                    None,
                    "refused_here",
                ));
            }
            let d = self.drone(py)?;
            let c = d.client.clone();
            py.detach(move || c.emergency())
                .map(|_| ())
                .map_err(|e| client_err(py, e))
        })
    }

    /// Lands if the drone is in the air (the safety path), stops the video and closes the
    /// sockets. The Tello cannot be used after.
    fn end(&self, py: Python<'_>) -> PyResult<()> {
        guard(|| {
            let Some(d) = lock(&self.drone).take() else {
                return Ok(());
            };
            let landed = py.detach(|| {
                let r = if d.client.is_airborne() {
                    d.client.land_safely()
                } else {
                    Ok(())
                };
                if r.is_ok() && d.streaming.load(Ordering::SeqCst) {
                    let _ = d.client.send(&Command::StreamOff);
                }
                r
            });
            py.detach(move || drop(d));
            landed.map_err(|e| client_err(py, e))
        })
    }

    fn __enter__(slf: Py<Self>) -> Py<Self> {
        slf
    }

    /// Leaving the block lands the drone (whatever ended the block) and ends the Tello.
    #[pyo3(signature = (*_exc))]
    fn __exit__(&self, py: Python<'_>, _exc: &Bound<'_, pyo3::types::PyTuple>) -> PyResult<bool> {
        self.end(py)?;
        Ok(false)
    }

    fn move_up(&self, py: Python<'_>, x: i64) -> PyResult<()> {
        self.send_text(py, &format!("up {x}")).map(|_| ())
    }
    fn move_down(&self, py: Python<'_>, x: i64) -> PyResult<()> {
        self.send_text(py, &format!("down {x}")).map(|_| ())
    }
    fn move_left(&self, py: Python<'_>, x: i64) -> PyResult<()> {
        self.send_text(py, &format!("left {x}")).map(|_| ())
    }
    fn move_right(&self, py: Python<'_>, x: i64) -> PyResult<()> {
        self.send_text(py, &format!("right {x}")).map(|_| ())
    }
    fn move_forward(&self, py: Python<'_>, x: i64) -> PyResult<()> {
        self.send_text(py, &format!("forward {x}")).map(|_| ())
    }
    fn move_back(&self, py: Python<'_>, x: i64) -> PyResult<()> {
        self.send_text(py, &format!("back {x}")).map(|_| ())
    }
    /// `direction`: up, down, left, right, forward or back (djitellopy's `move`).
    #[pyo3(name = "move")]
    fn move_(&self, py: Python<'_>, direction: &str, x: i64) -> PyResult<()> {
        match direction {
            "up" | "down" | "left" | "right" | "forward" | "back" => {
                self.send_text(py, &format!("{direction} {x}")).map(|_| ())
            }
            other => Err(PyValueError::new_err(format!(
                "direction must be up, down, left, right, forward or back (got '{other}')"
            ))),
        }
    }
    fn rotate_clockwise(&self, py: Python<'_>, x: i64) -> PyResult<()> {
        self.send_text(py, &format!("cw {x}")).map(|_| ())
    }
    fn rotate_counter_clockwise(&self, py: Python<'_>, x: i64) -> PyResult<()> {
        self.send_text(py, &format!("ccw {x}")).map(|_| ())
    }
    /// `direction`: `l`, `r`, `f` or `b`.
    fn flip(&self, py: Python<'_>, direction: &str) -> PyResult<()> {
        self.send_text(py, &format!("flip {direction}")).map(|_| ())
    }
    fn flip_left(&self, py: Python<'_>) -> PyResult<()> {
        self.flip(py, "l")
    }
    fn flip_right(&self, py: Python<'_>) -> PyResult<()> {
        self.flip(py, "r")
    }
    fn flip_forward(&self, py: Python<'_>) -> PyResult<()> {
        self.flip(py, "f")
    }
    fn flip_back(&self, py: Python<'_>) -> PyResult<()> {
        self.flip(py, "b")
    }
    fn go_xyz_speed(&self, py: Python<'_>, x: i64, y: i64, z: i64, speed: i64) -> PyResult<()> {
        self.send_text(py, &format!("go {x} {y} {z} {speed}"))
            .map(|_| ())
    }
    #[allow(clippy::too_many_arguments)]
    fn curve_xyz_speed(
        &self,
        py: Python<'_>,
        x1: i64,
        y1: i64,
        z1: i64,
        x2: i64,
        y2: i64,
        z2: i64,
        speed: i64,
    ) -> PyResult<()> {
        self.send_text(py, &format!("curve {x1} {y1} {z1} {x2} {y2} {z2} {speed}"))
            .map(|_| ())
    }
    /// Joystick input, each −100…100; sent at once, no reply.
    fn send_rc_control(
        &self,
        py: Python<'_>,
        left_right_velocity: i64,
        forward_backward_velocity: i64,
        up_down_velocity: i64,
        yaw_velocity: i64,
    ) -> PyResult<()> {
        self.send_text(
            py,
            &format!("rc {left_right_velocity} {forward_backward_velocity} {up_down_velocity} {yaw_velocity}"),
        )
        .map(|_| ())
    }
    /// Speed of straight moves, cm/s (10–100).
    fn set_speed(&self, py: Python<'_>, x: i64) -> PyResult<()> {
        self.send_text(py, &format!("speed {x}")).map(|_| ())
    }
    /// Hover in place.
    fn stop(&self, py: Python<'_>) -> PyResult<()> {
        self.send(py, Command::Stop).map(|_| ())
    }
    /// Starts the video: binds its port (11111), then sends `streamon`.
    fn streamon(&self, py: Python<'_>) -> PyResult<()> {
        guard(|| {
            let d = self.drone(py)?;
            py.detach(|| d.video_source())?;
            self.send(py, Command::StreamOn)?;
            d.streaming.store(true, Ordering::SeqCst);
            Ok(())
        })
    }
    fn streamoff(&self, py: Python<'_>) -> PyResult<()> {
        guard(|| {
            let d = self.drone(py)?;
            self.send(py, Command::StreamOff)?;
            d.streaming.store(false, Ordering::SeqCst);
            Ok(())
        })
    }
    /// Any SDK command (wire text); returns the reply as text (djitellopy's name).
    fn send_command_with_return(&self, py: Python<'_>, command: &str) -> PyResult<String> {
        guard(|| Ok(self.send_text(py, command)?.to_string()))
    }
    /// Any SDK command (wire text); raises `TelloError` unless the drone answers ok.
    fn send_control_command(&self, py: Python<'_>, command: &str) -> PyResult<bool> {
        guard(|| {
            let r = self.send_text(py, command)?;
            match r {
                Reply::Ok => Ok(true),
                other => Err(tello_error(
                    py,
                    format!("the drone answered '{command}' with '{other}', not ok"),
                    Some(command.into()),
                    Some(other.to_string()),
                    "refused",
                )),
            }
        })
    }
    /// The battery (%) read by `battery?`, not from the telemetry.
    fn query_battery(&self, py: Python<'_>) -> PyResult<i32> {
        guard(|| {
            let d = self.drone(py)?;
            let (c, c2) = (d.client.clone(), d.client.clone());
            interruptible(py, move || c.battery(), move || on_ctrl_c(&c2))?
                .map_err(|e| client_err(py, e))
        })
    }

    /// The newest video frame; waits up to `timeout` s for the first (after `streamon()`).
    #[pyo3(signature = (color=false, timeout=5.0))]
    fn get_frame_read(&self, py: Python<'_>, color: bool, timeout: f64) -> PyResult<FrameRead> {
        guard(|| {
            let d = self.drone(py)?;
            let Some(video) = d.bound_video() else {
                return Err(tello_error(
                    py,
                    "no video: call streamon() first".into(),
                    None,
                    None,
                    "no_video",
                ));
            };
            let latest = video.latest();
            let deadline = Instant::now() + Duration::from_secs_f64(timeout.clamp(0.0, 600.0));
            let first = loop {
                let got = py.detach(|| latest.wait(Duration::from_millis(50)).ok());
                if let Some(f) = got {
                    break f;
                }
                py.check_signals()?;
                if Instant::now() >= deadline {
                    return Err(tello_error(
                        py,
                        format!(
                            "no video frame within {timeout:.1} s: is the stream on (streamon()), and does a firewall let UDP {} in?",
                            video.local_addr().port()
                        ),
                        None,
                        None,
                        "no_video",
                    ));
                }
            };
            Ok(FrameRead {
                latest,
                last: Mutex::new(first),
                color,
                stopped: AtomicBool::new(false),
                _video: video,
            })
        })
    }

    fn get_battery(&self, py: Python<'_>) -> PyResult<i32> {
        self.field(py, "bat", |s| s.bat)
    }
    fn get_height(&self, py: Python<'_>) -> PyResult<i32> {
        self.field(py, "h", |s| s.h)
    }
    fn get_distance_tof(&self, py: Python<'_>) -> PyResult<i32> {
        self.field(py, "tof", |s| s.tof)
    }
    fn get_yaw(&self, py: Python<'_>) -> PyResult<i32> {
        self.field(py, "yaw", |s| s.yaw)
    }
    fn get_pitch(&self, py: Python<'_>) -> PyResult<i32> {
        self.field(py, "pitch", |s| s.pitch)
    }
    fn get_roll(&self, py: Python<'_>) -> PyResult<i32> {
        self.field(py, "roll", |s| s.roll)
    }
    fn get_speed_x(&self, py: Python<'_>) -> PyResult<i32> {
        self.field(py, "vgx", |s| s.vgx)
    }
    fn get_speed_y(&self, py: Python<'_>) -> PyResult<i32> {
        self.field(py, "vgy", |s| s.vgy)
    }
    fn get_speed_z(&self, py: Python<'_>) -> PyResult<i32> {
        self.field(py, "vgz", |s| s.vgz)
    }
    fn get_flight_time(&self, py: Python<'_>) -> PyResult<i32> {
        self.field(py, "time", |s| s.time)
    }
    fn get_lowest_temperature(&self, py: Python<'_>) -> PyResult<i32> {
        self.field(py, "templ", |s| s.templ)
    }
    fn get_highest_temperature(&self, py: Python<'_>) -> PyResult<i32> {
        self.field(py, "temph", |s| s.temph)
    }
    /// Mean of the lowest and highest temperature (°C), as djitellopy.
    fn get_temperature(&self, py: Python<'_>) -> PyResult<f64> {
        let lo = self.field(py, "templ", |s| s.templ)?;
        let hi = self.field(py, "temph", |s| s.temph)?;
        Ok((lo as f64 + hi as f64) / 2.0)
    }
    /// Barometer altitude (cm, as djitellopy; the packet carries metres).
    fn get_barometer(&self, py: Python<'_>) -> PyResult<f64> {
        let s = self.fresh_state(py)?;
        s.baro.map(|b| b as f64 * 100.0).ok_or_else(|| {
            tello_error(
                py,
                "the drone's state packets carry no 'baro'".into(),
                None,
                None,
                "no_state",
            )
        })
    }
    fn get_acceleration_x(&self, py: Python<'_>) -> PyResult<f64> {
        self.accel(py, "agx", |s| s.agx)
    }
    fn get_acceleration_y(&self, py: Python<'_>) -> PyResult<f64> {
        self.accel(py, "agy", |s| s.agy)
    }
    fn get_acceleration_z(&self, py: Python<'_>) -> PyResult<f64> {
        self.accel(py, "agz", |s| s.agz)
    }

    /// The newest state packet as a dict with the SDK's keys (only those the packet carried).
    fn get_current_state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = self.fresh_state(py)?;
        state_dict(py, &s)
    }

    fn __repr__(&self) -> String {
        format!(
            "Tello('{}'{})",
            self.host,
            if lock(&self.drone).is_none() {
                ", ended"
            } else {
                ""
            }
        )
    }
}

impl Tello {
    fn accel(&self, py: Python<'_>, key: &str, v: impl Fn(&State) -> Option<f32>) -> PyResult<f64> {
        let s = self.fresh_state(py)?;
        v(&s).map(|x| x as f64).ok_or_else(|| {
            tello_error(
                py,
                format!("the drone's state packets carry no '{key}'"),
                None,
                None,
                "no_state",
            )
        })
    }
}

/// A state packet as a dict of the SDK's keys.
pub(crate) fn state_dict<'py>(py: Python<'py>, s: &State) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let ints = [
        ("mid", s.mid),
        ("x", s.x),
        ("y", s.y),
        ("z", s.z),
        ("pitch", s.pitch),
        ("roll", s.roll),
        ("yaw", s.yaw),
        ("vgx", s.vgx),
        ("vgy", s.vgy),
        ("vgz", s.vgz),
        ("templ", s.templ),
        ("temph", s.temph),
        ("tof", s.tof),
        ("h", s.h),
        ("bat", s.bat),
        ("time", s.time),
    ];
    for (k, v) in ints {
        if let Some(v) = v {
            d.set_item(k, v)?;
        }
    }
    if let Some(m) = s.mpry {
        d.set_item("mpry", m.to_vec())?;
    }
    for (k, v) in [
        ("baro", s.baro),
        ("agx", s.agx),
        ("agy", s.agy),
        ("agz", s.agz),
    ] {
        if let Some(v) = v {
            d.set_item(k, v as f64)?;
        }
    }
    for (k, v) in &s.extra {
        d.set_item(k, v)?;
    }
    Ok(d)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Tello>()?;
    m.add_class::<FrameRead>()?;
    m.add_function(wrap_pyfunction!(_land_all_at_exit, m)?)?;
    Ok(())
}

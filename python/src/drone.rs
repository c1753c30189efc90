//! One drone's link for `Tello` and `fly()`: the library's `tello::Client` with its telemetry
//! and video, where it points (a drone, or an in-process `Sim`), the client's errors as Python's,
//! and the landings that no Python code has to remember: Ctrl-C ([`on_ctrl_c`]), dropping the
//! link, the interpreter's exit ([`_land_all_at_exit`], which `hopdrone/__init__.py` registers
//! with `atexit`; every drone of the process is remembered in [`DRONES`]) and SIGTERM/SIGHUP
//! ([`install_exit_signals`]).

use std::net::{IpAddr, Ipv4Addr, SocketAddr};
use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex, MutexGuard, Weak};

use hopdrone::pilot::link::LinkConfig;
use hopdrone::tello::{Client, StateListener, StateListenerConfig, TelloError as LibTelloError};
use hopdrone::video::source::{UdpConfig, UdpSource};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::sim::{self, Sim, SimClaim};
use crate::{chain, lib_err, TelloError};

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

/// A `TelloError` with `command`, `reply` and `kind` attributes.
pub(crate) fn tello_error(
    py: Python<'_>,
    message: String,
    command: Option<String>,
    reply: Option<String>,
    kind: &str,
) -> PyErr {
    let e = TelloError::new_err(message);
    let v = e.value(py);
    let _ = v.setattr("command", command);
    let _ = v.setattr("reply", reply);
    let _ = v.setattr("kind", kind);
    e
}

/// The client's error as Python's: a command refused before sending (out of range) is a
/// `ValueError`, everything else a `TelloError` naming the command and the reply.
pub(crate) fn client_err(py: Python<'_>, e: LibTelloError) -> PyErr {
    let msg = chain(&e);
    let (command, reply, kind) = match &e {
        LibTelloError::Invalid(_) => return PyValueError::new_err(msg),
        LibTelloError::Refused { command, reply } => {
            (Some(command.clone()), Some(reply.to_string()), "refused")
        }
        LibTelloError::Timeout { command, .. } => (Some(command.clone()), None, "timeout"),
        LibTelloError::Lost { command, .. } => (Some(command.clone()), None, "lost"),
        LibTelloError::LowBattery { .. } => (None, None, "low_battery"),
        LibTelloError::Aborted { command } => (Some(command.clone()), None, "aborted"),
        LibTelloError::LandingFailed { .. } => (Some("land".into()), None, "landing_failed"),
        LibTelloError::Send { command, .. } => (Some(command.clone()), None, "send"),
        LibTelloError::Io { command, .. } => (Some(command.clone()), None, "io"),
        LibTelloError::Bind { .. } => (None, None, "bind"),
        LibTelloError::NoSdk30 { reply, .. } => {
            (Some("sdk?".into()), Some(reply.clone()), "no_sdk30")
        }
        LibTelloError::WrongSerial { got, .. } => {
            (Some("sn?".into()), Some(got.clone()), "wrong_serial")
        }
    };
    tello_error(py, msg, command, reply, kind)
}

/// What Ctrl-C does to a command in flight: a drone in the air is landed by the client's safety
/// path (which abandons the command); on the ground the command is only abandoned, so the
/// `Tello` stays usable.
pub(crate) fn on_ctrl_c(client: &Client) {
    if client.is_airborne() {
        eprintln!("hopdrone: interrupted with the drone in the air: landing");
        if let Err(e) = client.land_safely() {
            eprintln!("error: {e}");
            eprintln!("{}", hopdrone::pilot::LANDING_FAILED);
        }
    } else {
        client.interrupt();
    }
}

/// One drone: its client, telemetry and (once `streamon` is sent) video.
pub(crate) struct Drone {
    pub(crate) client: Client,
    pub(crate) state: Arc<StateListener>,
    video: Mutex<Option<Arc<UdpSource>>>,
    listen: IpAddr,
    video_port: u16,
    /// `streamon` was answered ok and no `streamoff` since.
    pub(crate) streaming: AtomicBool,
    _sim: Option<SimClaim>,
}

impl Drop for Drone {
    fn drop(&mut self) {
        if self.client.is_airborne() && !self.client.is_grounded() {
            eprintln!(
                "hopdrone: a Tello was dropped with the drone at {} in the air: landing",
                self.client.config().drone
            );
            if let Err(e) = self.client.land_safely() {
                eprintln!("error: {e}");
                eprintln!("{}", hopdrone::pilot::LANDING_FAILED);
            }
        }
    }
}

/// Every live drone of the process (Tellos and flights), for the landing at exit.
static DRONES: Mutex<Vec<Weak<Drone>>> = Mutex::new(Vec::new());

pub(crate) fn remember(d: &Arc<Drone>) {
    let mut all = lock(&DRONES);
    all.retain(|w| w.strong_count() > 0);
    all.push(Arc::downgrade(d));
}

/// Lands every drone of this process that is still in the air; what `atexit` runs.
#[pyfunction]
pub(crate) fn _land_all_at_exit(py: Python<'_>) {
    let drones: Vec<Arc<Drone>> = lock(&DRONES).iter().filter_map(Weak::upgrade).collect();
    py.detach(|| {
        for d in drones {
            if d.client.is_airborne() {
                eprintln!(
                    "hopdrone: the interpreter is exiting with the drone at {} in the air: landing",
                    d.client.config().drone
                );
                if let Err(e) = d.client.land_safely() {
                    eprintln!("error: {e}");
                    eprintln!("{}", hopdrone::pilot::LANDING_FAILED);
                }
            }
        }
    });
}

/// The drone's address: `IP` or `IP:PORT` (port 8889 when omitted), as `--drone` takes it.
/// Whether a port was given.
pub(crate) fn parse_drone(s: &str) -> PyResult<(SocketAddr, bool)> {
    if let Ok(a) = s.parse::<SocketAddr>() {
        return Ok((a, true));
    }
    let ip: IpAddr = s.trim().parse().map_err(|_| {
        PyValueError::new_err(format!(
            "'{s}' is not an address: give the drone as IP or IP:PORT, e.g. 192.168.10.1 or 127.0.0.1:8889"
        ))
    })?;
    Ok((SocketAddr::new(ip, 8889), false))
}

/// Where a client for `host` sends and listens: an in-process `Sim` when `host` is one or names
/// one, else the drone's standard ports.
pub(crate) enum Target {
    Sim(SimClaim),
    Drone(SocketAddr),
}

pub(crate) fn target(host: &Bound<'_, PyAny>) -> PyResult<Target> {
    let busy = |m: String| tello_error(host.py(), m, None, None, "busy");
    if let Ok(s) = host.cast::<Sim>() {
        return s.get().claim()?.map(Target::Sim).map_err(busy);
    }
    let text: String = host.extract().map_err(|_| {
        PyValueError::new_err(
            "the drone must be an address (str, e.g. '192.168.10.1') or a hopdrone.Sim",
        )
    })?;
    let (addr, port_given) = parse_drone(&text)?;
    if addr.ip().is_loopback() {
        match sim::claim(addr, !port_given) {
            Ok(Some(c)) => return Ok(Target::Sim(c)),
            Ok(None) => {}
            Err(m) => return Err(busy(m)),
        }
    }
    Ok(Target::Drone(addr))
}

impl Drone {
    pub(crate) fn open(
        target: Target,
        state_port: u16,
        video_port: u16,
        min_battery: u8,
    ) -> PyResult<Arc<Drone>> {
        let d = match target {
            Target::Sim(claim) => {
                let mut cfg = LinkConfig::for_drone(claim.0.command).client;
                cfg.low_battery_percent = min_battery;
                Drone {
                    client: Client::connect(cfg).map_err(lib_err)?,
                    state: claim.0.state.clone(),
                    video: Mutex::new(Some(claim.0.video.clone())),
                    listen: IpAddr::V4(Ipv4Addr::LOCALHOST),
                    video_port: claim.0.video.local_addr().port(),
                    streaming: AtomicBool::new(false),
                    _sim: Some(claim),
                }
            }
            Target::Drone(addr) => {
                // A drone on this machine answers on loopback: listen there (as `tello state`).
                let listen = if addr.ip().is_loopback() {
                    addr.ip()
                } else {
                    IpAddr::V4(Ipv4Addr::UNSPECIFIED)
                };
                let state = StateListener::start(StateListenerConfig {
                    bind: SocketAddr::new(listen, state_port),
                    from_ip: Some(addr.ip()),
                    ..Default::default()
                })
                .map_err(lib_err)?;
                let mut cfg = LinkConfig::for_drone(addr).client;
                cfg.low_battery_percent = min_battery;
                Drone {
                    client: Client::connect(cfg).map_err(lib_err)?,
                    state: Arc::new(state),
                    video: Mutex::new(None),
                    listen,
                    video_port,
                    streaming: AtomicBool::new(false),
                    _sim: None,
                }
            }
        };
        d.client.attach_telemetry(d.state.telemetry());
        let d = Arc::new(d);
        remember(&d);
        Ok(d)
    }

    /// The video source, bound on first use (before `streamon` goes out, so that the first
    /// key frame is caught).
    pub(crate) fn video_source(&self) -> PyResult<Arc<UdpSource>> {
        let mut v = lock(&self.video);
        if let Some(s) = v.as_ref() {
            return Ok(s.clone());
        }
        let src = UdpSource::bind(UdpConfig {
            bind: SocketAddr::new(self.listen, self.video_port),
            only_from: Some(self.client.config().drone.ip()),
            ..Default::default()
        })
        .map_err(lib_err)?;
        let src = Arc::new(src);
        *v = Some(src.clone());
        Ok(src)
    }

    pub(crate) fn bound_video(&self) -> Option<Arc<UdpSource>> {
        lock(&self.video).clone()
    }
}

/// SIGTERM and SIGHUP, when they still have Python's default action (ending the process at
/// once), raise `SystemExit(143)` / `SystemExit(129)` from then on, so that they land a drone in
/// the air as Ctrl-C does (`hopdrone/__init__.py`).
pub(crate) fn install_exit_signals(py: Python<'_>) -> PyResult<()> {
    py.import("hopdrone")?
        .getattr("_install_exit_signals")?
        .call0()?;
    Ok(())
}

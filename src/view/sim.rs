//! `sim --view`: a simulator alone has no pilot, so the view shows what the simulator knows —
//! its camera (rendered here from the drone's pose, at half size and at most 10 frames a
//! second, only while someone watches), its state, and its own transcript — and LAND sends the
//! simulated drone `stop` and `land` over the SDK, as a second app on the drone's Wi-Fi would.

use std::net::{IpAddr, Ipv4Addr, SocketAddr};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use super::json::{SimJson, TelemetryJson};
use super::msg::Msg;
use super::View;
use crate::tello::sim::video::{VideoSettings, WorldView};
use crate::tello::sim::{CameraFeed, Scenario, SimStatus};
use crate::tello::state::State;
use crate::tello::{Client, ClientConfig, TelloError};

/// What the page says LAND does under `sim --view`.
pub const LAND_MEANS: &str = "LAND (or Escape) sends the simulated drone 'stop' and 'land' over the SDK, as a second app would; the simulator keeps running";

/// Most camera frames a second the view renders for the simulator.
const SIM_FPS: u32 = 10;

/// The simulator's camera for the view; dropping it stops the rendering thread.
pub struct SimCamera {
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl Drop for SimCamera {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::SeqCst);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// Renders what the simulated camera sees, from `feed`'s pose, into the view (which encodes
/// it only while someone watches). `None` when the view's camera is already in use.
pub fn start_camera(
    view: &View,
    feed: CameraFeed,
    scenario: &Scenario,
) -> std::io::Result<Option<SimCamera>> {
    let Some(mut input) = view.take_feed() else {
        return Ok(None);
    };
    let camera = view.shared.camera.clone();
    let world = WorldView::new(
        scenario,
        VideoSettings {
            width: 480,
            height: 360,
            ..VideoSettings::default()
        },
    );
    let stop = Arc::new(AtomicBool::new(false));
    let s = stop.clone();
    let thread = std::thread::Builder::new()
        .name("view-sim-camera".into())
        .spawn(move || {
            let period = Duration::from_secs_f64(1.0 / SIM_FPS as f64);
            let mut index = 0u64;
            while !s.load(Ordering::SeqCst) {
                let t0 = Instant::now();
                if camera.watched() {
                    let (pose, shown) = feed.view();
                    let image = world.frame_shown(&pose, index, &shown);
                    input.offer(&image, index);
                    index += 1;
                }
                std::thread::sleep(period.saturating_sub(t0.elapsed()));
            }
        })?;
    Ok(Some(SimCamera {
        stop,
        thread: Some(thread),
    }))
}

/// Publishes the simulator's state (as the page's telemetry).
pub fn status(view: &View, s: &SimStatus) {
    view.publish(Msg::SimTelemetry(telemetry_of(s)));
}

/// The simulator's state as the page's telemetry: battery, height and heading as a Tello's
/// state packet gives them, and the simulator's own pose and flags beside them. Made here, so
/// that the hub and the pilot's observer need nothing of the simulator.
fn telemetry_of(s: &SimStatus) -> TelemetryJson {
    let p = s.pose;
    let h = (p.z * 100.0).round() as i32;
    TelemetryJson {
        state: State {
            bat: Some(s.battery.ceil() as i32),
            h: Some(h),
            yaw: Some(p.yaw_deg.round() as i32),
            ..State::default()
        },
        airborne: Some(s.flying),
        sim: Some(SimJson {
            x: p.x,
            y: p.y,
            z: p.z,
            yaw_deg: p.yaw_deg,
            flying: s.flying,
            moving: s.moving,
            streaming: s.streaming,
            sim_time: s.sim_time,
        }),
        ..TelemetryJson::default()
    }
}

/// Publishes one line of the simulator's transcript, at simulated time `t`.
pub fn line(view: &View, t: f64, text: &str) {
    view.publish(Msg::SimLine {
        t,
        text: text.to_string(),
    });
}

/// What LAND does in `sim --view`: `stop` then `land` to the simulator at `drone`, with the
/// client's safety path (retries included), from a socket of its own on loopback.
pub fn land(drone: SocketAddr) -> Result<(), TelloError> {
    let mut cfg = ClientConfig::for_drone(drone);
    let ip = if drone.ip().is_unspecified() {
        IpAddr::V4(Ipv4Addr::LOCALHOST)
    } else {
        drone.ip()
    };
    cfg.drone = SocketAddr::new(ip, drone.port());
    cfg.bind = SocketAddr::new(ip, 0);
    cfg.keepalive = None;
    let client = Client::connect(cfg)?;
    client.enter_sdk_mode()?;
    client.set_airborne(true);
    client.land_safely()
}

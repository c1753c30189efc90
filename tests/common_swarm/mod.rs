//! Helpers shared by the swarm integration tests (`swarm.rs`, `swarm_view.rs`): a small, fast
//! simulated swarm and when each drone was told to land.
#![allow(dead_code)]

use hopdrone::rig::swarm::SwarmDemoConfig;
use hopdrone::tello::sim::video::VideoSettings;
use hopdrone::tello::sim::{EventKind, Record};

/// `drones` simulated drones at `time_scale` simulated seconds per real second, with small
/// pictures so that four drones' render, encode, decode and detection stay cheap.
pub fn config(drones: usize, time_scale: f64) -> SwarmDemoConfig {
    SwarmDemoConfig {
        drones,
        time_scale,
        fps: 10,
        video: VideoSettings {
            width: 480,
            height: 360,
            bitrate_bps: 1_000_000,
            ..VideoSettings::default()
        },
        ..SwarmDemoConfig::default()
    }
}

/// The simulated time at which the drone received its first `land`.
pub fn land_time(r: &Record) -> Option<f64> {
    r.events.iter().find_map(|e| match &e.kind {
        EventKind::Received { text, .. } if text == "land" => Some(e.t),
        _ => None,
    })
}

/// One swarm at a time in a test binary: the tests' limits (a second without video fails a
/// drone) are set for one swarm's cameras on 2 cores, not for two swarms flying side by side
/// as the test harness's threads would have them.
pub fn one_at_a_time() -> std::sync::MutexGuard<'static, ()> {
    static FLYING: std::sync::Mutex<()> = std::sync::Mutex::new(());
    FLYING.lock().unwrap_or_else(|e| e.into_inner())
}

/// Every drone's first `land` (simulated seconds; each must have one) and their spread, latest
/// minus earliest: what "landed at once" is judged by.
pub fn land_times(records: &[Record]) -> (Vec<f64>, f64) {
    let times: Vec<f64> = records
        .iter()
        .map(|rec| land_time(rec).expect("land received"))
        .collect();
    let spread = times.iter().cloned().fold(f64::MIN, f64::max)
        - times.iter().cloned().fold(f64::MAX, f64::min);
    (times, spread)
}

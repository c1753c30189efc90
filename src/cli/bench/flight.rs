//! One timed flight of the in-process simulator, as `bench pilot` flies it with and without the
//! browser view (`cli::view::bench`): below both, so that neither imports the other.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use hopdrone::pilot::{FlightConfig, FlightReport, Mission, Observer};
use hopdrone::rig::demo::{Demo, DemoConfig};
use hopdrone::tello::sim::Scenario;
use hopdrone::video::source::FrameSource;

/// Resident memory now (Linux `VmRSS`).
fn rss_now() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmRSS:"))?;
    Some(line.split_whitespace().nth(1)?.parse::<u64>().ok()? * 1024)
}

/// What one flight measured: the pilot's report, the decoder's time, the simulator's render
/// and encode counters, and resident memory every half second.
pub(crate) struct Phase {
    pub(crate) report: FlightReport,
    pub(crate) decode: Duration,
    pub(crate) decoded: u64,
    pub(super) sim_work_us: u64,
    pub(super) sim_frames: u64,
    pub(super) rss: Vec<(Duration, u64)>,
}

pub(crate) fn fly(
    mission: &Mission,
    mut scenario: Scenario,
    fps: u32,
    limit: Option<Duration>,
    observer: &mut dyn Observer,
) -> anyhow::Result<Phase> {
    Demo::resolve(mission, &mut scenario)?;
    let demo = Demo::start(
        scenario,
        &DemoConfig {
            time_scale: 1.0,
            fps,
            ..DemoConfig::default()
        },
    )?;
    let cancel = AtomicBool::new(false);
    let rss = Mutex::new(Vec::new());
    let done = AtomicBool::new(false);
    let report = std::thread::scope(|s| {
        s.spawn(|| {
            let start = Instant::now();
            while !done.load(Ordering::SeqCst) {
                if let Some(r) = rss_now() {
                    rss.lock().unwrap().push((start.elapsed(), r));
                }
                if limit.is_some_and(|l| start.elapsed() > l) {
                    cancel.store(true, Ordering::SeqCst);
                }
                std::thread::sleep(Duration::from_millis(500));
            }
        });
        // The bench decides how long to hover: no airborne limit.
        let cfg = FlightConfig {
            max_airborne: None,
            ..FlightConfig::default()
        };
        let r = demo.link.fly(mission, &cancel, &cfg, observer);
        done.store(true, Ordering::SeqCst);
        r
    })?;
    let v = demo.link.video.stats();
    let c = &demo.camera.counters;
    let phase = Phase {
        report,
        decode: v.decoder.busy,
        decoded: v.decoder.decoded,
        sim_work_us: c.work_us.load(Ordering::Relaxed),
        sim_frames: c.frames.load(Ordering::Relaxed),
        rss: rss.into_inner().unwrap(),
    };
    demo.finish();
    Ok(phase)
}

/// Hovering in front of a marker bound to nothing: every frame is decoded, detected and
/// recognised, nothing fires.
pub(crate) fn hover_scenario() -> Scenario {
    let mut hover = Scenario::builtin();
    let mut card = hover.markers[1].clone();
    card.name = "spare-1".into();
    card.hide_after = None;
    hover.markers = vec![hover.markers[0].clone(), card];
    // A long hover would otherwise drain the simulated battery into a (correct) safety landing.
    hover.drone.drain_flying_per_min = 1.0;
    hover
}

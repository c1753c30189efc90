//! Several simulated EDUs in one process, for swarms: each its own [`Simulator`] on its own
//! loopback address (127.0.0.2, 127.0.0.3, …; Linux answers on every 127.x address without
//! setup), all in one world frame. Each drone's [`Scenario`] is written in that frame: its start
//! pose is where it stands in the shared world, and its cards are its own scene (a drone's
//! camera renders its own cards only, so that each flies by what it alone is shown).
//!
//! The fleet watches the true poses of all its drones and records the distance between every
//! pair while either is in the air: its minimum over the run and a time series, so that a test
//! can assert the separation that was kept ([`Fleet::min_separation`]).

use std::net::IpAddr;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use super::video::{RenderedVideo, VideoSettings};
use super::{Record, Scenario, SimConfig, SimError, Simulator};

/// One drone of a fleet.
#[derive(Debug, Clone)]
pub struct FleetDrone {
    /// Its loopback address (its command, state and video sockets bind there).
    pub bind: IpAddr,
    /// Its start in the shared world frame and its own cards.
    pub scenario: Scenario,
    /// What its `sn?` answers.
    pub serial: String,
}

/// How every drone of the fleet runs.
#[derive(Debug, Clone)]
pub struct FleetConfig {
    /// Command port of each drone (8889 like a real one; 0 = any free port, for tests).
    pub command_port: u16,
    /// Simulated seconds per real second, the same for every drone: one shared world clock.
    pub time_scale: f64,
    /// Frames per second until `setfps` says otherwise.
    pub fps: u32,
    /// The camera every drone renders and encodes (`None`: no video).
    pub video: Option<VideoSettings>,
    /// What `sdk?` answers (30: SDK 3.0).
    pub sdk_version: u32,
    /// How often the true poses are sampled for the separation record (wall clock).
    pub sample_every: Duration,
    /// Every camera at phase 0, all shooting at the same instant: the worst case, where each
    /// of the swarm's frames reaches the pilot in one burst (`false`: each its own phase).
    pub cameras_in_step: bool,
}

impl Default for FleetConfig {
    fn default() -> Self {
        FleetConfig {
            command_port: 8889,
            time_scale: 1.0,
            fps: 30,
            video: Some(VideoSettings::default()),
            sdk_version: 30,
            sample_every: Duration::from_millis(5),
            cameras_in_step: false,
        }
    }
}

/// The closest two drones came.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairMin {
    /// The pair, by drone index (`a < b`).
    pub a: usize,
    /// The other drone of the pair.
    pub b: usize,
    /// True distance (m).
    pub distance_m: f64,
    /// Simulated seconds since the fleet started (drone `a`'s clock).
    pub sim_time: f64,
}

/// Every pair's distance over time, while either of the two was in the air.
#[derive(Debug, Clone, Default)]
pub struct SeparationRecord {
    /// The closest approach of each pair that was ever sampled (pairs in order a < b).
    pub pairs: Vec<PairMin>,
    /// Every 100 ms (wall clock): simulated time and each pair's distance (m), pairs in the
    /// same order as `pairs`' `(a, b)` would be for all pairs: (0,1), (0,2), …, (1,2), …
    pub series: Vec<(f64, Vec<f64>)>,
    /// Samples taken.
    pub samples: u64,
}

impl SeparationRecord {
    /// The closest any two drones came, if any pair was ever sampled in the air.
    pub fn min(&self) -> Option<PairMin> {
        self.pairs
            .iter()
            .copied()
            .min_by(|x, y| x.distance_m.total_cmp(&y.distance_m))
    }
}

/// Drone `i`'s camera phase: a uniform draw in 0..1 from its index (SplitMix64).
fn camera_phase(i: usize) -> f64 {
    let mut z = (i as u64)
        .wrapping_add(1)
        .wrapping_mul(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64
}

/// A running fleet. Dropping it stops every drone.
pub struct Fleet {
    sims: Vec<Simulator>,
    cameras: Vec<Arc<RenderedVideo>>,
    record: Arc<Mutex<SeparationRecord>>,
    stop: Arc<AtomicBool>,
    sampler: Option<JoinHandle<()>>,
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

impl Fleet {
    /// The loopback addresses of `n` drones: 127.0.0.2, 127.0.0.3, …
    pub fn addresses(n: usize) -> Vec<IpAddr> {
        (0..n)
            .map(|i| {
                let k = i + 2;
                IpAddr::from([127, (k >> 16) as u8, (k >> 8) as u8, k as u8])
            })
            .collect()
    }

    /// Starts every drone, then the separation sampler.
    pub fn start(drones: Vec<FleetDrone>, cfg: &FleetConfig) -> Result<Fleet, SimError> {
        if drones.is_empty() {
            return Err(SimError::Config("a fleet needs at least one drone".into()));
        }
        if let Some(d) = drones.iter().find(|d| !d.bind.is_loopback()) {
            return Err(SimError::Config(format!(
                "fleet drone address {} is not a loopback address (127.x.y.z)",
                d.bind
            )));
        }
        let mut sims = Vec::with_capacity(drones.len());
        let mut cameras = Vec::new();
        for (i, d) in drones.into_iter().enumerate() {
            // Each camera at its own phase in the frame period, drawn from its index (the
            // same for every run), as free-running cameras are: never all in step.
            let camera = cfg.video.map(|v| {
                RenderedVideo::new(VideoSettings {
                    phase: if cfg.cameras_in_step {
                        v.phase
                    } else {
                        camera_phase(i)
                    },
                    ..v
                })
            });
            let sim = Simulator::start(
                SimConfig {
                    bind: d.bind,
                    command_port: cfg.command_port,
                    time_scale: cfg.time_scale,
                    fps: cfg.fps,
                    video: camera.clone().map(|c| c as Arc<dyn super::VideoBackend>),
                    sdk_version: cfg.sdk_version,
                    serial: d.serial.clone(),
                    ..SimConfig::default()
                },
                d.scenario,
            )?;
            if let Some(c) = camera {
                cameras.push(c);
            }
            sims.push(sim);
        }
        let record = Arc::new(Mutex::new(SeparationRecord::default()));
        let stop = Arc::new(AtomicBool::new(false));
        let feeds: Vec<_> = sims.iter().map(|s| s.status_feed()).collect();
        let (r, st, every) = (record.clone(), stop.clone(), cfg.sample_every);
        let sampler = std::thread::Builder::new()
            .name("sim-fleet-separation".into())
            .spawn(move || sample_loop(&feeds, &r, &st, every))
            .map_err(|e| SimError::Config(format!("cannot start the separation sampler: {e}")))?;
        Ok(Fleet {
            sims,
            cameras,
            record,
            stop,
            sampler: Some(sampler),
        })
    }

    /// The drones, in order.
    pub fn sims(&self) -> &[Simulator] {
        &self.sims
    }

    /// Each drone's camera, with its render and encode counters.
    pub fn cameras(&self) -> &[Arc<RenderedVideo>] {
        &self.cameras
    }

    /// The separation recorded so far.
    pub fn separation(&self) -> SeparationRecord {
        lock(&self.record).clone()
    }

    /// The closest any two drones came so far.
    pub fn min_separation(&self) -> Option<PairMin> {
        lock(&self.record).min()
    }

    /// Waits until no drone is flying (or `timeout` passes); whether all are down.
    pub fn wait_all_landed(&self, timeout: Duration) -> bool {
        let deadline = Instant::now() + timeout;
        self.sims.iter().all(|s| {
            let left = deadline.saturating_duration_since(Instant::now());
            s.wait_until(left, |st| !st.flying)
        })
    }

    /// Stops every drone; their records and the separation record.
    pub fn shutdown(mut self) -> (Vec<Record>, SeparationRecord) {
        self.stop_sampler();
        let sims = std::mem::take(&mut self.sims);
        let records = sims.into_iter().map(Simulator::shutdown).collect();
        (records, lock(&self.record).clone())
    }

    fn stop_sampler(&mut self) {
        self.stop.store(true, Ordering::SeqCst);
        if let Some(t) = self.sampler.take() {
            let _ = t.join();
        }
    }
}

impl Drop for Fleet {
    fn drop(&mut self) {
        self.stop_sampler();
    }
}

fn sample_loop(
    feeds: &[super::StatusFeed],
    record: &Mutex<SeparationRecord>,
    stop: &AtomicBool,
    every: Duration,
) {
    let n = feeds.len();
    let mut last_series: Option<Instant> = None;
    while !stop.load(Ordering::SeqCst) {
        let status: Vec<_> = feeds.iter().map(|f| f.status()).collect();
        let t = status.first().map_or(0.0, |s| s.sim_time);
        let mut distances = Vec::with_capacity(n * n.saturating_sub(1) / 2);
        {
            let mut r = lock(record);
            r.samples += 1;
            for a in 0..n {
                for b in a + 1..n {
                    let (sa, sb) = (&status[a], &status[b]);
                    let d = sa.pose.distance(&sb.pose);
                    distances.push(d);
                    if !(sa.motors_on || sb.motors_on) {
                        continue;
                    }
                    match r.pairs.iter_mut().find(|p| p.a == a && p.b == b) {
                        Some(p) if d < p.distance_m => {
                            p.distance_m = d;
                            p.sim_time = t;
                        }
                        Some(_) => {}
                        None => r.pairs.push(PairMin {
                            a,
                            b,
                            distance_m: d,
                            sim_time: t,
                        }),
                    }
                }
            }
            if last_series.is_none_or(|l| l.elapsed() >= Duration::from_millis(100)) {
                last_series = Some(Instant::now());
                r.series.push((t, distances));
            }
        }
        std::thread::sleep(every);
    }
}

#[cfg(test)]
mod tests {
    use super::camera_phase;

    #[test]
    fn cameras_get_their_own_phases_spread_over_the_period() {
        let phases: Vec<f64> = (0..16).map(camera_phase).collect();
        assert!(phases.iter().all(|p| (0.0..1.0).contains(p)));
        let mut sorted = phases.clone();
        sorted.sort_by(f64::total_cmp);
        sorted.dedup();
        assert_eq!(sorted.len(), 16, "no two drones in step: {phases:?}");
        // Every quarter of the period holds some of the 16 cameras.
        for q in 0..4 {
            let n = phases.iter().filter(|&&p| (p * 4.0) as usize == q).count();
            assert!(n >= 1, "quarter {q} empty: {phases:?}");
        }
        assert_eq!(camera_phase(3), camera_phase(3), "the same every run");
    }
}

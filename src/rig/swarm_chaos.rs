//! The chaos suite for swarms (`hopdrone bench chaos --drones N`): the swarm demo
//! ([`super::swarm`]) flown again and again, each run with random faults on random drones, and
//! the invariants checked from the simulators' records and the fleet's separation record.
//!
//! Each run draws from its seed (`--seed S --first I --runs 1` repeats run I): for each drone,
//! with probability 0.35, one of datagram loss, dropped or delayed replies, a video stall, a
//! telemetry stall, refused landings, lost moves, or a battery sag; for the swarm, with
//! probability 0.1, a cancel (Ctrl-C's path) at a random moment, and with probability 0.15 a
//! rogue mission on one drone whose `forward` card flies toward its right-hand neighbour; and
//! `land-all` or (one run in five) `land-one`.
//!
//! The invariants:
//! - today's per drone ([`super::chaos::check_record`]): no move twice for one firing, landed by
//!   the pilot and never by the drone's auto-land, nothing but `land` after a refused `land`, no
//!   command while another is in flight; no failed landing; every drone down at the end;
//! - the true separation of every pair never below `min_separation_m`;
//! - under `land-all`, a failure lands every drone: the swarm's land-all ran, and no drone
//!   received a take-off or move later than 1 s after the failure.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::chaos::{check_record, client_config};
use super::swarm::{SwarmDemo, SwarmDemoConfig};
use crate::pilot::mission::Mission;
use crate::pilot::FlightConfig;
use crate::swarm::{fly_swarm, OnFailure, Safety, SwarmEvent};
use crate::tello::command::parse_unchecked;
use crate::tello::sim::video::VideoSettings;
use crate::tello::sim::EventKind;

/// How the suite runs.
#[derive(Debug, Clone)]
pub struct SwarmChaosConfig {
    /// Drones in every run.
    pub drones: usize,
    /// Runs to fly.
    pub runs: usize,
    /// Index of the first run (to repeat run `i`: `first = i`, `runs = 1`).
    pub first: usize,
    /// Seed of every run's draws.
    pub seed: u64,
    /// Simulated seconds per real second.
    pub time_scale: f64,
    /// Camera frames per second, and the cameras' size (small keeps runs cheap).
    pub fps: u32,
    /// Camera width (px).
    pub width: u32,
    /// Camera height (px).
    pub height: u32,
    /// A run still going after this many simulated seconds is cancelled (and lands).
    pub run_limit_s: f64,
}

impl Default for SwarmChaosConfig {
    fn default() -> Self {
        SwarmChaosConfig {
            drones: 4,
            runs: 10,
            first: 0,
            seed: 1,
            time_scale: 8.0,
            fps: 10,
            width: 320,
            height: 240,
            run_limit_s: 60.0,
        }
    }
}

/// One run's result.
#[derive(Debug, Clone)]
pub struct SwarmRun {
    /// The run's index (its seed follows from it).
    pub index: usize,
    /// Faults injected: the drone (`None`: the swarm), the kind, its parameters.
    pub faults: Vec<(Option<usize>, &'static str, String)>,
    /// The run's `on_drone_failure`.
    pub policy: OnFailure,
    /// Drones that completed their missions and landed.
    pub completed: usize,
    /// Why every drone was landed, if that happened.
    pub land_all: Option<String>,
    /// The closest two drones came (m).
    pub min_separation_m: Option<f64>,
    /// Each broken invariant, in a sentence.
    pub violations: Vec<String>,
    /// Wall time of the run.
    pub real_time: Duration,
}

/// The suite's result.
#[derive(Debug, Clone, Default)]
pub struct SwarmChaosReport {
    /// Every run, in order.
    pub runs: Vec<SwarmRun>,
}

impl SwarmChaosReport {
    /// Every violation with its run's index.
    pub fn violations(&self) -> Vec<(usize, &str)> {
        self.runs
            .iter()
            .flat_map(|r| r.violations.iter().map(move |v| (r.index, v.as_str())))
            .collect()
    }
}

struct Draw {
    faults: Vec<(Option<usize>, &'static str, String)>,
    scenario_faults: Vec<crate::tello::sim::scenario::FaultSpec>,
    sags: Vec<Option<(f64, f64)>>,
    cancel_at: Option<f64>,
    rogue: Option<usize>,
    policy: OnFailure,
}

fn draw(seed: u64, n: usize, k: f64) -> Draw {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut faults = Vec::new();
    let mut specs = Vec::with_capacity(n);
    let mut sags = Vec::with_capacity(n);
    for i in 0..n {
        let mut f = crate::tello::sim::scenario::FaultSpec::default();
        let mut sag = None;
        if rng.random_bool(0.35) {
            match rng.random_range(0..7) {
                0 => {
                    f.loss = rng.random_range(0.0..0.15);
                    f.command_loss = rng.random_range(0.0..0.15);
                    faults.push((Some(i), "datagram loss", format!("{:.0} %", f.loss * 100.0)));
                }
                1 => {
                    f.reply_drop = rng.random_range(0.0..0.2);
                    faults.push((
                        Some(i),
                        "reply drops",
                        format!("{:.0} %", f.reply_drop * 100.0),
                    ));
                }
                2 => {
                    f.reply_delay_rate = rng.random_range(0.1..0.6);
                    let sim_ms = rng.random_range(0.0..2000.0);
                    f.reply_delay_ms = (sim_ms / k) as u64;
                    faults.push((Some(i), "reply delays", format!("by {:.2} s", sim_ms / 1e3)));
                }
                3 => {
                    let s = [rng.random_range(2.0..25.0), rng.random_range(0.5..40.0)];
                    f.video_stalls.push(s);
                    faults.push((
                        Some(i),
                        "video stall",
                        format!("at {:.1} s for {:.1} s", s[0], s[1]),
                    ));
                }
                4 => {
                    let s = [rng.random_range(2.0..25.0), rng.random_range(0.5..40.0)];
                    f.state_stalls.push(s);
                    faults.push((
                        Some(i),
                        "telemetry stall",
                        format!("at {:.1} s for {:.1} s", s[0], s[1]),
                    ));
                }
                5 => {
                    f.refuse_land = rng.random_range(1..=3);
                    faults.push((
                        Some(i),
                        "refused landing",
                        format!("{} times", f.refuse_land),
                    ));
                }
                _ => {
                    let at = rng.random_range(3.0..20.0);
                    let level = rng.random_range(5.0..30.0);
                    sag = Some((at, level));
                    faults.push((
                        Some(i),
                        "battery sag",
                        format!("to {level:.0} % at {at:.1} s"),
                    ));
                }
            }
        }
        specs.push(f);
        sags.push(sag);
    }
    let cancel_at = rng.random_bool(0.1).then(|| {
        let at = rng.random_range(1.0..25.0);
        faults.push((None, "cancel", format!("at {at:.1} s")));
        at
    });
    let rogue = (n >= 2 && rng.random_bool(0.15)).then(|| {
        let i = rng.random_range(0..n - 1);
        faults.push((
            Some(i),
            "rogue move",
            "forward card flies right 80, into its neighbour".into(),
        ));
        i
    });
    let policy = if rng.random_bool(0.2) {
        OnFailure::LandOne
    } else {
        OnFailure::LandAll
    };
    Draw {
        faults,
        scenario_faults: specs,
        sags,
        cancel_at,
        rogue,
        policy,
    }
}

/// Runs the suite; `progress` sees each run as it ends; stops early when `stop` is set.
pub fn run(
    cfg: &SwarmChaosConfig,
    stop: &AtomicBool,
    progress: &mut dyn FnMut(&SwarmRun),
) -> SwarmChaosReport {
    let mut report = SwarmChaosReport::default();
    for index in cfg.first..cfg.first + cfg.runs {
        if stop.load(Ordering::SeqCst) {
            break;
        }
        let seed = cfg.seed.wrapping_mul(1_000_003).wrapping_add(index as u64);
        let r = run_one(index, seed, cfg);
        progress(&r);
        report.runs.push(r);
    }
    report
}

fn rogue_mission() -> Mission {
    let mut m = Mission::builtin();
    if let Some(b) = m.bindings.iter_mut().find(|b| b.name == "forward") {
        if let Ok(a) = "right 80".parse() {
            b.commands = vec![a];
        }
    }
    m
}

fn run_one(index: usize, seed: u64, cfg: &SwarmChaosConfig) -> SwarmRun {
    let t0 = Instant::now();
    let k = cfg.time_scale;
    let d = draw(seed, cfg.drones, k);
    let mut result = SwarmRun {
        index,
        faults: d.faults.clone(),
        policy: d.policy,
        completed: 0,
        land_all: None,
        min_separation_m: None,
        violations: Vec::new(),
        real_time: Duration::ZERO,
    };
    let mut missions: Vec<Option<Mission>> = vec![None; cfg.drones];
    if let Some(i) = d.rogue {
        missions[i] = Some(rogue_mission());
    }
    let demo_cfg = SwarmDemoConfig {
        drones: cfg.drones,
        time_scale: k,
        fps: cfg.fps,
        video: VideoSettings {
            width: cfg.width,
            height: cfg.height,
            bitrate_bps: 500_000,
            ..VideoSettings::default()
        },
        safety: Safety {
            on_drone_failure: d.policy,
            ..Safety::default()
        },
        client: Some(client_config(k)),
        missions: missions.clone(),
        scenario_seed: seed,
        ..SwarmDemoConfig::default()
    };
    let faults = d.scenario_faults.clone();
    let mut demo = match SwarmDemo::start(&demo_cfg, &mut |i, s| s.faults = faults[i].clone()) {
        Ok(x) => x,
        Err(e) => {
            result.violations.push(format!("setup: {e}"));
            return result;
        }
    };
    let s = |secs: f64, min: f64| Duration::from_secs_f64((secs / k).max(min));
    demo.config.flight = FlightConfig {
        video_timeout: s(3.0, 1.0),
        state_timeout: s(3.0, 0.3),
        startup_timeout: Duration::from_secs(15),
        max_airborne: Some(s(300.0, 5.0)),
        ..FlightConfig::default()
    };
    let started = Instant::now();
    let cancel = AtomicBool::new(false);
    let done = AtomicBool::new(false);
    let failed_at: Mutex<Option<Duration>> = Mutex::new(None);
    let observer = |e: &SwarmEvent| {
        if matches!(e, SwarmEvent::LandAll { .. }) {
            let mut f = failed_at.lock().unwrap_or_else(|p| p.into_inner());
            f.get_or_insert_with(|| started.elapsed());
        }
    };
    let flown = std::thread::scope(|sc| {
        sc.spawn(|| {
            let mut sagged = vec![false; cfg.drones];
            while !done.load(Ordering::SeqCst) {
                for (i, sim) in demo.fleet.sims().iter().enumerate() {
                    let t = sim.status().sim_time;
                    if let Some((at, level)) = d.sags[i] {
                        if !sagged[i] && t >= at {
                            sim.set_battery(level);
                            sagged[i] = true;
                        }
                    }
                    if d.cancel_at.is_some_and(|at| t >= at) || t >= cfg.run_limit_s {
                        cancel.store(true, Ordering::SeqCst);
                    }
                }
                std::thread::sleep(Duration::from_millis(5));
            }
        });
        let r = fly_swarm(&demo.swarm, &cancel, &demo.config, &observer, &mut |_| {});
        done.store(true, Ordering::SeqCst);
        r
    });
    let report = match flown {
        Ok(r) => r,
        Err(e) => {
            result.violations.push(format!("setup: {e}"));
            return result;
        }
    };
    let down = demo.fleet.wait_all_landed(Duration::from_secs(10));
    let (records, separation) = demo.fleet.shutdown();
    if !down {
        result
            .violations
            .push("a drone is still flying at the end of the run".into());
    }
    let min_sep = demo.swarm.safety.min_separation_m;
    result.min_separation_m = separation.min().map(|m| m.distance_m);
    if let Some(m) = separation.min().filter(|m| m.distance_m < min_sep) {
        result.violations.push(format!(
            "drones {} and {} came {:.2} m apart at {:.1} s, below min_separation_m {min_sep}",
            m.a + 1,
            m.b + 1,
            m.distance_m,
            m.sim_time
        ));
    }
    for (i, (dr, rec)) in report.drones.iter().zip(&records).enumerate() {
        if dr.landing_failed {
            result
                .violations
                .push(format!("drone {}: landing failed", i + 1));
        }
        let mission = missions[i].clone().unwrap_or_else(Mission::builtin);
        let fired: Vec<String> = dr
            .flight
            .as_ref()
            .map(|f| f.fired.iter().map(|(_, n)| n.clone()).collect())
            .unwrap_or_default();
        for v in check_record(rec, &mission, &fired) {
            result.violations.push(format!("drone {}: {v}", i + 1));
        }
    }
    let any_failed = report.drones.iter().any(|dr| !dr.completed()) && d.cancel_at.is_none();
    let fail_time = *failed_at.lock().unwrap_or_else(|p| p.into_inner());
    if d.policy == OnFailure::LandAll && any_failed && report.completed() < report.drones.len() {
        match fail_time {
            None if report.land_all.is_none() => result
                .violations
                .push("a drone failed under land-all, and the swarm did not land".into()),
            _ => {}
        }
        if let Some(at) = fail_time {
            let limit = at.as_secs_f64() + 1.0;
            for (i, rec) in records.iter().enumerate() {
                for e in &rec.events {
                    if let EventKind::Received { text, .. } = &e.kind {
                        let moves = parse_unchecked(text)
                            .is_ok_and(|c| c.is_movement() || c == crate::tello::Command::Takeoff);
                        if moves && e.t / k > limit {
                            result.violations.push(format!(
                                "drone {}: '{text}' received {:.1} s after land-all at {:.1} s",
                                i + 1,
                                e.t / k - at.as_secs_f64(),
                                at.as_secs_f64()
                            ));
                        }
                    }
                }
            }
        }
    }
    result.completed = report.completed();
    result.land_all = report.land_all.clone();
    result.real_time = t0.elapsed();
    result
}

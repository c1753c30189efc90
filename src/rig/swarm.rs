//! The swarm on one machine: a [`Fleet`] of simulated EDUs on 127.0.0.2, 127.0.0.3, … and the
//! [`Swarm`] that flies them, each drone its own course of cards. What `hopdrone demo --drones
//! N`, `bench swarm`, `bench chaos --drones N` and tests/swarm.rs fly.
//!
//! The layout: drone `i` starts at x = `i × spacing_m` (1 m by default), y = 0, facing +y, and
//! flies the default mission by the built-in course's cards moved to its start. That course
//! goes 30 cm to the side (to +x) to go around, so each drone's path comes within
//! `spacing_m − 0.3` m (0.7 m) of its right-hand neighbour's start and path: within 1 m, and kept
//! above the default 0.5 m by the rules.

use std::net::{IpAddr, Ipv4Addr, SocketAddr};

use crate::pilot::mission::Mission;
use crate::swarm::file::{OnFailure, Safety, StartPose, Swarm, SwarmDrone, VideoSettings};
use crate::swarm::SwarmConfig;
use crate::tello::sim::fleet::{Fleet, FleetConfig, FleetDrone};
use crate::tello::sim::scenario::Scenario;
use crate::tello::sim::video;
use crate::tello::sim::SimError;
use crate::tello::ClientConfig;

use super::demo::{Demo, UnknownMarkers};

/// The most drones the demo lays out (their addresses are 127.0.0.2 … 127.0.1.1).
pub const MAX_DEMO_DRONES: usize = 64;

/// How the swarm demo is laid out and how its simulators run.
#[derive(Debug, Clone)]
pub struct SwarmDemoConfig {
    /// How many drones (1..=64).
    pub drones: usize,
    /// Distance between two neighbours' starts (m).
    pub spacing_m: f64,
    /// Simulated seconds per real second (tests fly faster).
    pub time_scale: f64,
    /// Camera frames per second of every drone until `setfps`.
    pub fps: u32,
    /// The simulators' camera.
    pub video: video::VideoSettings,
    /// Every camera shooting at the same instant (see [`FleetConfig::cameras_in_step`]).
    pub cameras_in_step: bool,
    /// The swarm's rules (the file's `[safety]`).
    pub safety: Safety,
    /// SDK 3.0 settings the pilots send (none by default: the simulator's own video).
    pub video_settings: VideoSettings,
    /// Every drone's client settings (`None`: the defaults, made for a real Tello's clock).
    pub client: Option<ClientConfig>,
    /// Drone `i`'s mission (`None`: the default mission for all).
    pub missions: Vec<Option<Mission>>,
    /// What the simulated drones answer to `sdk?` (30; 20 for drones that cannot swarm).
    pub sdk_version: u32,
    /// Seed of drone 0's scenario (drift, noise); drone `i` gets this + `i`.
    pub scenario_seed: u64,
}

impl Default for SwarmDemoConfig {
    fn default() -> Self {
        SwarmDemoConfig {
            drones: 4,
            spacing_m: 1.0,
            time_scale: 2.0,
            fps: 15,
            video: video::VideoSettings::default(),
            cameras_in_step: false,
            safety: Safety::default(),
            video_settings: VideoSettings::default(),
            client: None,
            missions: Vec::new(),
            sdk_version: 30,
            scenario_seed: 1,
        }
    }
}

/// Could not start the swarm demo.
#[derive(Debug, thiserror::Error)]
pub enum SwarmDemoError {
    /// Asked for no drone, or more than the demo lays out.
    #[error("the swarm demo flies 1 to {MAX_DEMO_DRONES} drones, not {0}")]
    Drones(usize),
    /// A simulated drone could not start.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// A card names a pattern its mission lacks.
    #[error(transparent)]
    Markers(#[from] UnknownMarkers),
}

/// The fleet and the swarm that flies it.
pub struct SwarmDemo {
    /// The simulated drones, with the separation record.
    pub fleet: Fleet,
    /// What the pilots fly: as a swarm file would say it, with the fleet's addresses.
    pub swarm: Swarm,
    /// How the pilots listen (loopback, any free ports).
    pub config: SwarmConfig,
}

/// Drone `i`'s start in the demo's layout.
pub fn start_of(i: usize, spacing_m: f64) -> StartPose {
    StartPose {
        x: i as f64 * spacing_m,
        y: 0.0,
        yaw: 0.0,
    }
}

/// `scenario` (written for a drone at the origin facing +y) moved to `start` (turned by its yaw
/// about the origin, then shifted).
pub fn moved_to(mut scenario: Scenario, start: StartPose) -> Scenario {
    let (s, c) = start.yaw.to_radians().sin_cos();
    // Compass yaw turns clockwise: +y becomes (sin, cos).
    let place = |x: f64, y: f64| (start.x + x * c + y * s, start.y - x * s + y * c);
    let p = scenario.drone.start;
    let (x, y) = place(p.x, p.y);
    scenario.drone.start.x = x;
    scenario.drone.start.y = y;
    scenario.drone.start.yaw_deg = p.yaw_deg + start.yaw;
    for m in &mut scenario.markers {
        let (x, y) = place(m.position[0], m.position[1]);
        m.position[0] = x;
        m.position[1] = y;
        m.yaw_deg += start.yaw;
    }
    scenario
}

impl SwarmDemo {
    /// Starts `cfg.drones` simulated drones; `tweak(i, scenario)` may change each one's
    /// scenario (faults) before it starts.
    pub fn start(
        cfg: &SwarmDemoConfig,
        tweak: &mut dyn FnMut(usize, &mut Scenario),
    ) -> Result<SwarmDemo, SwarmDemoError> {
        if cfg.drones == 0 || cfg.drones > MAX_DEMO_DRONES {
            return Err(SwarmDemoError::Drones(cfg.drones));
        }
        let ips = Fleet::addresses(cfg.drones);
        let mut drones = Vec::with_capacity(cfg.drones);
        let mut members = Vec::with_capacity(cfg.drones);
        for (i, ip) in ips.iter().enumerate() {
            let mission = cfg
                .missions
                .get(i)
                .cloned()
                .flatten()
                .unwrap_or_else(Mission::builtin);
            let start = start_of(i, cfg.spacing_m);
            let mut scenario = moved_to(Scenario::builtin(), start);
            scenario.seed = cfg.scenario_seed.wrapping_add(i as u64);
            tweak(i, &mut scenario);
            Demo::resolve(&mission, &mut scenario)?;
            let serial = format!("0TQSIM{:04}", i + 1);
            members.push(SwarmDrone {
                name: format!("d{}", i + 1),
                // The port is filled in once the simulator has bound it.
                address: SocketAddr::new(*ip, 0),
                mission_source: mission.name.clone(),
                mission,
                start,
                serial: Some(serial.clone()),
                state_port: None,
                video_port: None,
            });
            drones.push(FleetDrone {
                bind: *ip,
                scenario,
                serial,
            });
        }
        let fleet = Fleet::start(
            drones,
            &FleetConfig {
                command_port: 0,
                time_scale: cfg.time_scale,
                fps: cfg.fps,
                video: Some(cfg.video),
                sdk_version: cfg.sdk_version,
                cameras_in_step: cfg.cameras_in_step,
                ..FleetConfig::default()
            },
        )?;
        for (m, sim) in members.iter_mut().zip(fleet.sims()) {
            m.address = sim.command_addr();
        }
        let config = SwarmConfig {
            listen: IpAddr::V4(Ipv4Addr::LOCALHOST),
            state_port: 0,
            first_video_port: 0,
            client: cfg.client.clone().unwrap_or_default(),
            ..SwarmConfig::default()
        };
        Ok(SwarmDemo {
            fleet,
            swarm: Swarm {
                drones: members,
                safety: cfg.safety,
                video: cfg.video_settings,
            },
            config,
        })
    }
}

/// The demo's rules by name, for the CLI: `land-all` or `land-one`.
pub fn policy(name: &str) -> Option<OnFailure> {
    match name {
        "land-all" => Some(OnFailure::LandAll),
        "land-one" => Some(OnFailure::LandOne),
        _ => None,
    }
}

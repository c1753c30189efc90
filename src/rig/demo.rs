//! The whole loop on one machine: a simulated Tello on loopback (`tello::sim`) with its rendered
//! camera, and the pilot's [`Link`] to it. What `hopdrone demo`, `bench pilot` and the end-to-end
//! tests fly; the real drone's link ([`crate::pilot::link`]) knows nothing of the simulator.

use std::net::{IpAddr, Ipv4Addr};
use std::sync::Arc;
use std::time::Duration;

use crate::pilot::link::{Link, LinkConfig, LinkError};
use crate::pilot::mission::Mission;
use crate::tello::sim::video::{RenderedVideo, VideoSettings};
use crate::tello::sim::{Record, Scenario, SimConfig, SimError, Simulator};
use crate::tello::Client;

/// Could not start the demo: the pilot's ports or the simulator.
#[derive(Debug, thiserror::Error)]
pub enum DemoError {
    #[error(transparent)]
    Link(#[from] LinkError),
    #[error(transparent)]
    Sim(#[from] SimError),
}

/// How the demo's simulator runs.
#[derive(Debug, Clone)]
pub struct DemoConfig {
    /// Simulated seconds per real second.
    pub time_scale: f64,
    /// Camera frames per (real) second.
    pub fps: u32,
    pub video: VideoSettings,
    /// The pilot's client settings (the drone's address is filled in); `None`: the defaults,
    /// made for a real Tello's clock.
    pub client: Option<crate::tello::ClientConfig>,
}

impl Default for DemoConfig {
    fn default() -> Self {
        DemoConfig {
            time_scale: 2.0,
            fps: 15,
            video: VideoSettings::default(),
            client: None,
        }
    }
}

/// A simulated Tello on loopback with the pilot's link to it: the whole loop on one machine.
pub struct Demo {
    pub link: Link,
    pub sim: Simulator,
    /// The simulator's camera, with its render and encode counters.
    pub camera: Arc<RenderedVideo>,
}

/// The scenario names markers the mission does not know.
#[derive(Debug, thiserror::Error)]
#[error("the scenario's markers {missing:?} are not patterns of the mission '{mission}'; give them bits in the scenario or use a mission that names them")]
pub struct UnknownMarkers {
    pub missing: Vec<String>,
    pub mission: String,
}

impl Demo {
    /// Fills the scenario's markers from the mission's patterns by name.
    pub fn resolve(mission: &Mission, scenario: &mut Scenario) -> Result<(), UnknownMarkers> {
        let missing = scenario.resolve_patterns(|name| {
            mission
                .patterns
                .index_of(name)
                .map(|i| mission.patterns.patterns[i].grid.clone())
        });
        if missing.is_empty() {
            Ok(())
        } else {
            Err(UnknownMarkers {
                missing,
                mission: mission.name.clone(),
            })
        }
    }

    /// Binds the pilot's ports on loopback, then starts the simulator sending to them.
    pub fn start(scenario: Scenario, cfg: &DemoConfig) -> Result<Demo, DemoError> {
        let lo = IpAddr::V4(Ipv4Addr::LOCALHOST);
        let (state, video) = Link::listen(lo, 0, 0, lo)?;
        let camera = RenderedVideo::new(cfg.video);
        let sim = Simulator::start(
            SimConfig {
                bind: lo,
                command_port: 0,
                state_port: state.local_addr().port(),
                video_port: video.local_addr().port(),
                time_scale: cfg.time_scale,
                fps: cfg.fps,
                video: Some(camera.clone()),
                ..SimConfig::default()
            },
            scenario,
        )?;
        let mut client_cfg = LinkConfig::for_drone(sim.command_addr()).client;
        if let Some(c) = &cfg.client {
            client_cfg = crate::tello::ClientConfig {
                drone: client_cfg.drone,
                bind: client_cfg.bind,
                ..c.clone()
            };
        }
        let client = Client::connect(client_cfg).map_err(LinkError::from)?;
        Ok(Demo {
            link: Link {
                client,
                state,
                video,
            },
            sim,
            camera,
        })
    }

    /// Waits for the simulator to finish a landing it is flying, then stops it.
    /// Returns whether it is on the ground and everything it recorded.
    pub fn finish(self) -> (bool, Record) {
        let landed = self.sim.wait_until(Duration::from_secs(10), |s| !s.flying);
        drop(self.link);
        (landed, self.sim.shutdown())
    }
}

/// What a completed mission sends, in order: every bound pattern's commands once.
pub fn expected_commands(mission: &Mission) -> Vec<String> {
    mission
        .bindings
        .iter()
        .flat_map(|b| b.commands.iter().map(|c| c.to_string()))
        .collect()
}

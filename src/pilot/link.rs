//! The pilot's three sockets to a drone: commands, telemetry, video.
//!
//! The state and video ports are bound before anything is sent, so the drone's first packets
//! are caught, and each accepts packets only from the drone's address.

use std::net::{IpAddr, Ipv4Addr, SocketAddr};
use std::sync::atomic::AtomicBool;
use std::time::Duration;

use super::flight::{fly, FlightConfig, FlightError, FlightReport, Observer};
use super::mission::Mission;
use crate::tello::sim::video::{RenderedVideo, VideoSettings};
use crate::tello::sim::{Record, Scenario, SimConfig, SimError, Simulator};
use crate::tello::state::ListenError;
use crate::tello::{Client, ClientConfig, StateListener, StateListenerConfig, TelloError};
use crate::video::source::{UdpConfig, UdpSource};
use crate::video::VideoError;

/// Where the link listens; `Default` is a real Tello's (all interfaces, ports 8890 and 11111).
#[derive(Debug, Clone)]
pub struct LinkConfig {
    pub listen: IpAddr,
    /// 0 = any free port (tests, the demo).
    pub state_port: u16,
    pub video_port: u16,
    pub client: ClientConfig,
}

impl LinkConfig {
    pub fn for_drone(drone: SocketAddr) -> LinkConfig {
        let mut client = ClientConfig::for_drone(drone);
        if drone.ip().is_loopback() {
            // A drone on this machine answers on loopback; keep everything there.
            client.bind = SocketAddr::new(drone.ip(), 0);
        }
        LinkConfig {
            listen: IpAddr::V4(Ipv4Addr::UNSPECIFIED),
            state_port: 8890,
            video_port: 11111,
            client,
        }
    }
}

/// Could not open the link.
#[derive(Debug, thiserror::Error)]
pub enum LinkError {
    #[error(transparent)]
    State(#[from] ListenError),
    #[error(transparent)]
    Video(#[from] VideoError),
    #[error(transparent)]
    Client(#[from] TelloError),
    #[error(transparent)]
    Sim(#[from] SimError),
}

/// Client, telemetry and video of one drone.
pub struct Link {
    pub client: Client,
    pub state: StateListener,
    pub video: UdpSource,
}

impl Link {
    /// Binds state and video, then the command socket. Sends nothing.
    pub fn open(cfg: &LinkConfig) -> Result<Link, LinkError> {
        let (state, video) = Self::listen(
            cfg.listen,
            cfg.state_port,
            cfg.video_port,
            cfg.client.drone.ip(),
        )?;
        let client = Client::connect(cfg.client.clone())?;
        Ok(Link {
            client,
            state,
            video,
        })
    }

    fn listen(
        listen: IpAddr,
        state_port: u16,
        video_port: u16,
        drone_ip: IpAddr,
    ) -> Result<(StateListener, UdpSource), LinkError> {
        let state = StateListener::start(StateListenerConfig {
            bind: SocketAddr::new(listen, state_port),
            from_ip: Some(drone_ip),
            ..Default::default()
        })?;
        let video = UdpSource::bind(UdpConfig {
            bind: SocketAddr::new(listen, video_port),
            only_from: Some(drone_ip),
            ..Default::default()
        })?;
        Ok((state, video))
    }

    /// Flies `mission` over this link (see [`fly`]).
    pub fn fly(
        &self,
        mission: &Mission,
        cancel: &AtomicBool,
        config: &FlightConfig,
        observer: &mut dyn Observer,
    ) -> Result<FlightReport, FlightError> {
        fly(
            mission,
            &self.video.latest(),
            &self.client,
            &self.state,
            cancel,
            config,
            observer,
        )
    }
}

/// How the demo's simulator runs.
#[derive(Debug, Clone)]
pub struct DemoConfig {
    /// Simulated seconds per real second.
    pub time_scale: f64,
    /// Camera frames per (real) second.
    pub fps: u32,
    pub video: VideoSettings,
}

impl Default for DemoConfig {
    fn default() -> Self {
        DemoConfig {
            time_scale: 2.0,
            fps: 15,
            video: VideoSettings::default(),
        }
    }
}

/// A simulated Tello on loopback with the pilot's link to it: the whole loop on one machine.
pub struct Demo {
    pub link: Link,
    pub sim: Simulator,
    /// The simulator's camera, with its render and encode counters.
    pub camera: std::sync::Arc<RenderedVideo>,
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
    pub fn start(scenario: Scenario, cfg: &DemoConfig) -> Result<Demo, LinkError> {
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
        let client = Client::connect(LinkConfig::for_drone(sim.command_addr()).client)?;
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

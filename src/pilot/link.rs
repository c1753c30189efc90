//! The pilot's three sockets to a drone: commands, telemetry, video.
//!
//! The state and video ports are bound before anything is sent, so the drone's first packets
//! are caught, and each accepts packets only from the drone's address.

use std::net::{IpAddr, Ipv4Addr, SocketAddr};
use std::sync::atomic::AtomicBool;

use super::flight::{fly, FlightConfig, FlightError, FlightReport, Observer};
use super::mission::Mission;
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

    /// Binds the state and video ports, accepting packets only from `drone_ip` (also for the
    /// in-process rig, `rig::demo`, which must bind them before the simulator starts sending).
    pub(crate) fn listen(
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

//! The live view: what the drone sees, recognises and does, in a browser, with a LAND button.
//!
//! The flight loop keeps the drone safe, so the view takes copies from it and nothing else. Its
//! [`ViewObserver`] hands each event, frame summary and telemetry packet to the view's hub thread
//! through a bounded channel (`try_send`: dropped and counted when the hub is behind, never
//! waited for), and a camera frame to the JPEG thread only when that thread is idle, someone is
//! watching and the frame rate allows. Browsers are served by threads of their own, from a
//! newest-JPEG slot and a numbered ring of JSON events; the loop takes none of their locks, so a
//! stuck browser cannot hold one it needs. `hopdrone bench pilot --view` measures the cost.
//!
//! The view lands the drone only by storing `true` in the flag it was given: for `fly` and
//! `demo` the flight's cancel flag, which lands exactly as Ctrl-C does.
//!
//! Endpoints (see the README): `/` (the page), `/stream.mjpg`, `/frame.jpg?after=SEQ`,
//! `/events` (server-sent events), `/api/state`, `POST /api/land`.
//!
//! A swarm's view ([`SwarmView`]) is these parts once per drone behind one server: a grid page,
//! `/api/swarm`, `/api/drone/{i}/…`, LAND ALL and a land button per drone (docs/swarm.md).
//!
//! Safe by default: on loopback no token is needed but only `Host` names that DNS cannot
//! rebind are served; on any other address every request needs the token printed at start.
//! A `POST` whose `Origin` is not the page's own is refused either way.

mod camera;
mod http;
mod hub;
mod json;
mod model;
mod msg;
mod observer;
mod server;
pub mod sim;
mod swarm;

use std::net::{SocketAddr, TcpListener};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc;
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::Duration;

pub use camera::CameraConfig;
pub use json::{reply_ok, PoseJson};
pub use observer::{Tee, ViewObserver};
pub use swarm::{SwarmView, SwarmViewObserver};

use crate::pilot::{FlightConfig, FlightReport, Mission};
use hub::Shared;
use msg::Msg;

/// The address `--view` uses when given none: this machine only.
pub const DEFAULT_ADDR: &str = "127.0.0.1:8080";

/// Where and how the view serves.
#[derive(Debug, Clone)]
pub struct ViewConfig {
    /// Port 0 takes any free port ([`View::addr`] tells which).
    pub addr: SocketAddr,
    /// Required on every request when set. `None`: one is made for a non-loopback address,
    /// and none is needed on loopback.
    pub token: Option<String>,
    /// How often and how large the camera's JPEGs are.
    pub camera: CameraConfig,
    /// Requests served at once, each on a thread of its own (a stream counts while it runs);
    /// more get 503. Connections still sending their request wait without a thread, under the
    /// server's own limits (docs/view.md, "The server").
    pub max_clients: usize,
}

impl ViewConfig {
    /// Serves at `addr` with the defaults: no token (one is made off loopback), 32 clients.
    pub fn at(addr: SocketAddr) -> ViewConfig {
        ViewConfig {
            addr,
            token: None,
            camera: CameraConfig::default(),
            max_clients: 32,
        }
    }
}

/// What the view shows, fixed at start.
#[derive(Debug, Clone)]
pub struct About {
    /// A few words for the page's title ("demo", "fly 192.168.10.1").
    pub title: String,
    /// The mission flown; `None` for the simulator alone (`sim --view`).
    pub mission: Option<Mission>,
    /// The battery level (%) the flight lands at; the page warns above it.
    pub low_battery: u8,
    /// The flight lands when video or telemetry has been missing this long.
    pub video_timeout: Duration,
    /// Telemetry missing this long lands the flight too.
    pub state_timeout: Duration,
    /// What LAND does here, in a sentence the page shows beside the button.
    pub land_means: String,
}

impl About {
    /// What the page shows for a flight of `mission` with these limits.
    pub fn flight(title: &str, mission: &Mission, cfg: &FlightConfig, low_battery: u8) -> About {
        About {
            title: title.to_string(),
            mission: Some(mission.clone()),
            low_battery,
            video_timeout: cfg.video_timeout,
            state_timeout: cfg.state_timeout,
            land_means: "LAND (or Escape) lands the drone exactly as Ctrl-C does".into(),
        }
    }

    /// What the page shows for the simulator alone (`sim --view`): no mission, and the given
    /// sentence beside LAND.
    pub fn simulator(title: &str, land_means: &str) -> About {
        let d = FlightConfig::default();
        About {
            title: title.to_string(),
            mission: None,
            low_battery: 15,
            video_timeout: d.video_timeout,
            state_timeout: d.state_timeout,
            land_means: land_means.to_string(),
        }
    }
}

/// The view could not start.
#[derive(Debug, thiserror::Error)]
pub enum ViewError {
    /// The address could not be bound.
    #[error("cannot serve the view on {addr}: {source} ({hint})")]
    Bind {
        /// The address asked for.
        addr: SocketAddr,
        /// What the OS said.
        #[source]
        source: std::io::Error,
        /// What to try (another port, a local address, …).
        hint: &'static str,
    },
    /// The view could not start (no random numbers for its token, no thread); says why.
    #[error("cannot start the view: {0}")]
    Start(String),
}

/// How the view has done, for the benchmark and the logs.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ViewStats {
    /// Messages the loop dropped because the hub was behind.
    pub dropped: u64,
    /// Frames copied off the loop for encoding, and frames left because the encoder was busy.
    pub frames_taken: u64,
    /// Frames left because the encoder was still busy.
    pub frames_busy: u64,
    /// JPEGs encoded.
    pub jpegs_encoded: u64,
    /// Mean time to shrink and encode one JPEG (ms).
    pub encode_ms: f64,
    /// JPEGs written to clients (stream parts and single frames).
    pub jpegs_sent: u64,
    /// Server-sent events written to clients.
    pub events_sent: u64,
}

/// A running view. Dropping it stops the server (streams end; a client stuck in a write keeps
/// only its own thread, for at most the server's 10 s write deadline).
pub struct View {
    shared: Arc<Shared>,
    addr: SocketAddr,
    token: Option<String>,
    feed: Mutex<Option<camera::Feed>>,
    threads: Vec<JoinHandle<()>>,
}

/// Messages waiting for the hub at most; beyond, the loop drops them (about a minute of a
/// flight's events: the hub is far quicker than the loop, so this fills only if it is stuck).
const QUEUE: usize = 8192;

fn make_token() -> Result<String, ViewError> {
    let mut b = [0u8; 16];
    getrandom::fill(&mut b)
        .map_err(|e| ViewError::Start(format!("no random numbers for the token: {e}")))?;
    Ok(b.iter().map(|x| format!("{x:02x}")).collect())
}

fn bind_hint(e: &std::io::Error) -> &'static str {
    match e.kind() {
        std::io::ErrorKind::AddrInUse => {
            "is another hopdrone view or web server using it? Choose another port, e.g. --view 127.0.0.1:8081"
        }
        std::io::ErrorKind::AddrNotAvailable => {
            "that address is not one of this machine's; use 127.0.0.1, or 0.0.0.0 for every network"
        }
        std::io::ErrorKind::PermissionDenied => "ports below 1024 need root; use 8080",
        _ => "check the address given to --view",
    }
}

/// Waits until `watched()`; `false` if `cancel` was set first.
fn wait_for_viewer(watched: impl Fn() -> bool, cancel: &AtomicBool) -> bool {
    while !watched() {
        if cancel.load(Ordering::SeqCst) {
            return false;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    true
}

/// A thread of the view's, or why it could not start.
fn spawn<F: FnOnce() + Send + 'static>(name: &str, f: F) -> Result<JoinHandle<()>, ViewError> {
    std::thread::Builder::new()
        .name(name.into())
        .spawn(f)
        .map_err(|e| ViewError::Start(e.to_string()))
}

/// The listening socket and who may use it, before anything serves.
struct Bound {
    listener: TcpListener,
    addr: SocketAddr,
    token: Option<String>,
    loopback: bool,
}

impl Bound {
    /// Binds `cfg.addr`; a token is made off loopback unless one is given.
    fn bind(cfg: &ViewConfig) -> Result<Bound, ViewError> {
        let bind_err = |source: std::io::Error| ViewError::Bind {
            addr: cfg.addr,
            hint: bind_hint(&source),
            source,
        };
        let listener = TcpListener::bind(cfg.addr).map_err(bind_err)?;
        let addr = listener.local_addr().map_err(bind_err)?;
        let loopback = addr.ip().is_loopback();
        let token = match (&cfg.token, loopback) {
            (Some(t), _) => Some(t.clone()),
            (None, true) => None,
            (None, false) => Some(make_token()?),
        };
        Ok(Bound {
            listener,
            addr,
            token,
            loopback,
        })
    }

    /// Serves `site` on the server's own thread, under the access rules.
    fn serve(self, site: server::Site, max_clients: usize) -> Result<JoinHandle<()>, ViewError> {
        let http = server::Http::new(
            site,
            server::Access {
                token: self.token,
                loopback: self.loopback,
            },
            max_clients.max(1),
        );
        let listener = self.listener;
        let t = spawn("view-http", move || http.run(listener))?;
        tracing::info!("view serving on {}", self.addr);
        Ok(t)
    }
}

/// One flight's part of a view: its hub's share, its camera and the channel its observer fills.
struct Part {
    shared: Arc<Shared>,
    feed: camera::Feed,
    rx: mpsc::Receiver<Msg>,
    jpeg_thread: JoinHandle<()>,
}

impl Part {
    fn start(camera: CameraConfig, about: &About) -> Result<Part, ViewError> {
        let (cam, feed, jpeg_thread) =
            camera::start(camera).map_err(|e| ViewError::Start(e.to_string()))?;
        let (tx, rx) = mpsc::sync_channel::<Msg>(QUEUE);
        let dropped = Arc::new(AtomicU64::new(0));
        let shared = Arc::new(Shared::new(about, cam, tx, dropped));
        Ok(Part {
            shared,
            feed,
            rx,
            jpeg_thread,
        })
    }
}

impl View {
    /// Binds, then starts the hub, the JPEG encoder and the server. `land` is the flag LAND
    /// sets (the flight's cancel flag, to land as Ctrl-C does).
    pub fn start(cfg: ViewConfig, about: About, land: Arc<AtomicBool>) -> Result<View, ViewError> {
        let bound = Bound::bind(&cfg)?;
        let part = Part::start(cfg.camera, &about)?;
        let Part {
            shared,
            feed,
            rx,
            jpeg_thread,
        } = part;
        let s = shared.clone();
        let hub_thread = spawn("view-hub", move || hub::run(&s, rx))?;
        let site = server::Site::One {
            shared: shared.clone(),
            land,
        };
        let (addr, token) = (bound.addr, bound.token.clone());
        let http_thread = bound.serve(site, cfg.max_clients)?;
        Ok(View {
            shared,
            addr,
            token,
            feed: Mutex::new(Some(feed)),
            threads: vec![jpeg_thread, hub_thread, http_thread],
        })
    }

    /// The address bound (with the real port when 0 was asked for).
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// The access token, when one is needed.
    pub fn token(&self) -> Option<&str> {
        self.token.as_deref()
    }

    /// The page's address to print, with the token when one is needed.
    pub fn url(&self) -> String {
        server::public_url(self.addr, self.token.as_deref())
    }

    /// The observer to pass to the flight. The first one gets the camera; later ones see
    /// events and telemetry only.
    pub fn observer(&self) -> ViewObserver {
        ViewObserver {
            tx: self.shared.tx.clone(),
            feed: self.take_feed(),
            processed: 0,
            dropped: self.shared.dropped.clone(),
        }
    }

    pub(crate) fn take_feed(&self) -> Option<camera::Feed> {
        self.feed.lock().unwrap_or_else(|p| p.into_inner()).take()
    }

    pub(crate) fn publish(&self, m: Msg) {
        self.shared.publish(m);
    }

    /// Adds the flight's summary to the state (`/api/state`'s `report`).
    pub fn report(&self, report: &FlightReport) {
        self.publish(Msg::Report(json::ReportJson::of(report)));
    }

    /// Whether LAND was asked for through the view (the page, Escape, `POST /api/land`).
    pub fn land_requested(&self) -> bool {
        self.shared.land_requested.load(Ordering::SeqCst)
    }

    /// Whether a browser or script has started watching (the page, `/events` or a camera
    /// endpoint).
    pub fn has_viewer(&self) -> bool {
        self.shared.viewers.load(Ordering::SeqCst) > 0
    }

    /// Waits until someone watches; `false` if `cancel` was set first.
    pub fn wait_for_viewer(&self, cancel: &AtomicBool) -> bool {
        wait_for_viewer(|| self.has_viewer(), cancel)
    }

    /// How the view has done so far.
    pub fn stats(&self) -> ViewStats {
        self.shared.stats()
    }
}

impl Drop for View {
    fn drop(&mut self) {
        self.shared.stop.store(true, Ordering::SeqCst);
        self.shared.camera.close();
        self.shared.wake_all();
        for t in self.threads.drain(..) {
            let _ = t.join();
        }
    }
}

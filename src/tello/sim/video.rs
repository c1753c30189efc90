//! The simulator's camera. [`VideoBackend`] is what the simulator starts on `streamon`, with a
//! [`VideoContext`] whose [`CameraFeed`] reads the drone's pose; [`RenderedVideo`] is the real
//! one: it renders what the drone sees from its pose (`render`), encodes it
//! (`video::encode`, SPS/PPS before every IDR, an IDR at least once a second) and sends it in
//! Tello-style datagrams (at most 1460 bytes, the last of each frame shorter) to the client's
//! video port, on its own thread.
//!
//! Frames are produced at `fps` per wall-clock second whatever the time scale: the CPU, not the
//! simulated clock, is the limit.

use std::net::{IpAddr, SocketAddr, UdpSocket};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use super::faults::{FaultSpec, Faults, Stream};
use super::pose::Pose;
use super::record::EventKind;
use super::scenario::{BackgroundSpec, Scenario};
use super::{lock, SimConfig, World};
use crate::grid::BitGrid;
use crate::render::scene::{Backdrop, Camera, CameraPose, MarkerPlacement, Scene};
use crate::render::{Background, Lighting};
use crate::video::encode::{packetize, Encoder, EncoderSettings};
use crate::video::source::thread_cpu_time;
use glam::DVec3;
use image::GrayImage;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Starts the camera stream on `streamon`. Implemented by the video module's streamer; tests can
/// plug in their own.
pub trait VideoBackend: Send + Sync {
    /// Starts streaming; the stream runs until the returned value is dropped.
    fn start(&self, ctx: VideoContext) -> Result<Box<dyn VideoStream>, String>;
}

/// A running stream; dropping it stops the stream (and must not wait on the simulator's lock).
pub trait VideoStream: Send {}

/// What a video stream needs: where to send, what the camera sees, how fast.
#[derive(Clone)]
pub struct VideoContext {
    /// The client's video address (its IP, port 11111 by default).
    pub dest: SocketAddr,
    /// Local address to send from.
    pub bind: IpAddr,
    /// Reads the drone's pose for each frame.
    pub feed: CameraFeed,
    /// What the camera sees.
    pub scenario: Arc<Scenario>,
    /// Frames per second.
    pub fps: u32,
    /// Simulated seconds per wall second.
    pub time_scale: f64,
    /// The picture size `setresolution` asked for (`None`: the backend's own).
    pub size: Option<(u32, u32)>,
    /// The bit rate `setbitrate` asked for, bit/s (`None`: the backend's own).
    pub bitrate_bps: Option<u32>,
}

/// Reads the simulated drone's current pose (for the camera).
#[derive(Clone)]
pub struct CameraFeed {
    world: Arc<Mutex<World>>,
}

impl CameraFeed {
    pub(super) fn new(world: Arc<Mutex<World>>) -> CameraFeed {
        CameraFeed { world }
    }

    /// The camera's pose now (the camera looks along the drone's heading).
    pub fn pose(&self) -> Pose {
        let w = lock(&self.world);
        w.pose_at(w.clock.now()).wrapped()
    }

    /// The pose, and for each scenario marker whether its card is up now.
    pub fn view(&self) -> (Pose, Vec<bool>) {
        let w = lock(&self.world);
        let shown = w
            .scenario
            .markers
            .iter()
            .map(|m| m.shown(&w.completed))
            .collect();
        (w.pose_at(w.clock.now()).wrapped(), shown)
    }

    /// Simulated seconds since the start.
    pub fn sim_time(&self) -> f64 {
        lock(&self.world).clock.now()
    }
}

/// Starts the configured backend's stream to `client`'s video port (on `streamon`), and records
/// that it did or why it could not. Called outside the world's lock: the stream reads the pose
/// through it.
pub(super) fn start_stream(
    cfg: &SimConfig,
    world: &Arc<Mutex<World>>,
    client: SocketAddr,
) -> Option<Box<dyn VideoStream>> {
    let (port, fps, size, bitrate_bps) = {
        let w = lock(world);
        (w.video_port, w.video_fps, w.video_size, w.video_bitrate_bps)
    };
    let dest = SocketAddr::new(client.ip(), port);
    let Some(backend) = &cfg.video else {
        lock(world).log(EventKind::StreamOn { to: dest });
        return None;
    };
    let ctx = VideoContext {
        dest,
        bind: cfg.bind,
        feed: CameraFeed::new(world.clone()),
        scenario: lock(world).scenario.clone(),
        fps,
        time_scale: cfg.time_scale,
        size,
        bitrate_bps,
    };
    match backend.start(ctx) {
        Ok(s) => {
            lock(world).log(EventKind::StreamOn { to: dest });
            Some(s)
        }
        Err(message) => {
            tracing::warn!("sim: video: {message}");
            lock(world).log(EventKind::VideoError { message });
            None
        }
    }
}

/// The Tello's datagram size.
pub const MAX_DATAGRAM: usize = 1460;

/// How the camera stream is made.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VideoSettings {
    /// Frame width, pixels.
    pub width: u32,
    /// Frame height, pixels.
    pub height: u32,
    /// Target bit rate (the Tello streams about 4 Mbit/s).
    pub bitrate_bps: u32,
    /// Camera height above the drone's reference point (m).
    pub camera_height_m: f64,
    /// Niceness of the stream's thread (0: the process's own; higher: it yields the cores).
    /// Real drones render on their own hardware; a simulator sharing the pilot's cores can
    /// give them to the pilot first, so that a benchmark measures the pilot rather than the
    /// fight for CPU. Linux only; ignored elsewhere.
    pub nice: i32,
    /// When in its frame period the camera shoots, as a fraction of the period (0..1) by which
    /// its first frame follows `streamon`. Real drones' cameras run free, each at its own
    /// phase; simulated drones started together would otherwise all shoot at the same instant,
    /// and every frame of a swarm would reach the pilot in one burst. [`super::fleet::Fleet`]
    /// gives each drone its own.
    pub phase: f64,
}

impl Default for VideoSettings {
    fn default() -> Self {
        VideoSettings {
            width: 960,
            height: 720,
            bitrate_bps: 4_000_000,
            camera_height_m: 0.05,
            nice: 0,
            phase: 0.0,
        }
    }
}

/// Counters shared with whoever started the stream.
#[derive(Debug, Default)]
pub struct VideoCounters {
    /// Frames encoded.
    pub frames: AtomicU64,
    /// Of them, key frames.
    pub idr_frames: AtomicU64,
    /// Datagrams sent.
    pub datagrams: AtomicU64,
    /// Datagrams lost to fault injection.
    pub lost: AtomicU64,
    /// Wall-clock microseconds spent rendering plus encoding, summed.
    pub work_us: AtomicU64,
    /// CPU microseconds of the stream's thread spent rendering plus encoding, summed: the
    /// simulator's own cost, apart from the time its thread waits for a core.
    pub cpu_us: AtomicU64,
    /// Frames whose picture was rendered anew (the rest reused an unchanged view's).
    pub rendered: AtomicU64,
}

/// Longest wall time between two IDR pictures, whatever the frame rate achieved.
const IDR_PERIOD: Duration = Duration::from_secs(1);

/// The real camera: render + encode + packetize. Use as `SimConfig::video`.
#[derive(Debug, Default)]
pub struct RenderedVideo {
    /// Frame size and bitrate.
    pub settings: VideoSettings,
    /// What it has sent, readable while it runs.
    pub counters: Arc<VideoCounters>,
}

impl RenderedVideo {
    /// A streamer with these settings, shared with the simulator that starts it.
    pub fn new(settings: VideoSettings) -> Arc<RenderedVideo> {
        Arc::new(RenderedVideo {
            settings,
            counters: Arc::default(),
        })
    }
}

struct Running {
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl VideoStream for Running {}

impl Drop for Running {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::SeqCst);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

impl VideoBackend for RenderedVideo {
    fn start(&self, ctx: VideoContext) -> Result<Box<dyn VideoStream>, String> {
        let mut s = self.settings;
        if let Some((width, height)) = ctx.size {
            (s.width, s.height) = (width, height);
        }
        if let Some(b) = ctx.bitrate_bps {
            s.bitrate_bps = b;
        }
        let fps = ctx.fps.max(1);
        let mut encoder = Encoder::new(
            s.width,
            s.height,
            EncoderSettings {
                bitrate_bps: s.bitrate_bps,
                fps: fps as f32,
                // At least one IDR a second.
                idr_interval: fps,
                // N cameras share the pilot's cores: the cheapest encoder that still streams
                // what the Tello does (Baseline, the same bit rate and IDR period).
                low_complexity: true,
            },
        )
        .map_err(|e| e.to_string())?;
        let socket = UdpSocket::bind(SocketAddr::new(ctx.bind, 0))
            .map_err(|e| format!("cannot open the video socket on {}: {e}", ctx.bind))?;
        let world = WorldView::new(&ctx.scenario, s);
        let stop = Arc::new(AtomicBool::new(false));
        let st = stop.clone();
        let counters = self.counters.clone();
        let thread = std::thread::Builder::new()
            .name("sim-video".into())
            .spawn(move || {
                yield_cores(s.nice);
                let period = Duration::from_secs_f64(1.0 / fps as f64);
                let mut faults =
                    Faults::new(&ctx.scenario.faults, ctx.scenario.seed, Stream::Video);
                let phase = if s.phase.is_finite() {
                    s.phase.clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let mut next = Instant::now() + period.mul_f64(phase);
                let mut index: u64 = 0;
                let mut held: Option<Vec<u8>> = None;
                // The encoder's IDR period counts frames; when the CPU falls behind and frames
                // are dropped, a second of wall time holds fewer of them, so the promise of an
                // IDR at least once a second is kept by the clock too (after a lost datagram
                // the receiver sees nothing until the next IDR).
                let mut last_idr: Option<Instant> = None;
                let latency = faults.latency();
                while !st.load(Ordering::SeqCst) {
                    let now = Instant::now();
                    if now < next {
                        std::thread::sleep((next - now).min(Duration::from_millis(20)));
                        continue;
                    }
                    next += period;
                    if next < now {
                        // Behind (slow CPU): drop frames rather than queue them.
                        next = now + period;
                    }
                    let t0 = Instant::now();
                    let cpu0 = thread_cpu_time();
                    let (pose, shown) = ctx.feed.view();
                    let image = world.frame_shown(&pose, index, &shown);
                    if last_idr.is_some_and(|t| t0 - t >= IDR_PERIOD) {
                        encoder.force_idr();
                    }
                    let encoded = match encoder.encode(&image) {
                        Ok(e) => e,
                        Err(e) => {
                            tracing::warn!("sim video: {e}");
                            continue;
                        }
                    };
                    counters
                        .work_us
                        .fetch_add(t0.elapsed().as_micros() as u64, Ordering::Relaxed);
                    counters.cpu_us.fetch_add(
                        thread_cpu_time().saturating_sub(cpu0).as_micros() as u64,
                        Ordering::Relaxed,
                    );
                    counters
                        .rendered
                        .store(world.renders().0, Ordering::Relaxed);
                    counters.frames.fetch_add(1, Ordering::Relaxed);
                    if encoded.is_idr {
                        last_idr = Some(t0);
                        counters.idr_frames.fetch_add(1, Ordering::Relaxed);
                    }
                    index += 1;
                    if !latency.is_zero() {
                        std::thread::sleep(latency.min(period));
                    }
                    if FaultSpec::stalled(&ctx.scenario.faults.video_stalls, ctx.feed.sim_time()) {
                        continue;
                    }
                    for d in packetize(&encoded.data, MAX_DATAGRAM) {
                        if faults.lose_datagram() {
                            counters.lost.fetch_add(1, Ordering::Relaxed);
                            continue;
                        }
                        if held.is_none() && faults.reorder_datagram() {
                            held = Some(d);
                            continue;
                        }
                        send(&socket, &d, ctx.dest, &counters);
                        if let Some(h) = held.take() {
                            send(&socket, &h, ctx.dest, &counters);
                        }
                    }
                }
            })
            .map_err(|e| e.to_string())?;
        Ok(Box::new(Running {
            stop,
            thread: Some(thread),
        }))
    }
}

/// Lowers the calling thread's priority by `nice` (nothing when 0 or below, or not on Linux).
fn yield_cores(nice: i32) {
    #[cfg(target_os = "linux")]
    if nice > 0 {
        // SAFETY: gettid has no arguments; setpriority on one thread id changes only that
        // thread's niceness (raising it needs no privilege). A refusal leaves it as it was.
        let r = unsafe {
            let tid = libc::syscall(libc::SYS_gettid) as libc::id_t;
            libc::setpriority(libc::PRIO_PROCESS, tid, nice.min(19))
        };
        if r != 0 {
            tracing::debug!("sim video: could not lower the thread's priority");
        }
    }
    #[cfg(not(target_os = "linux"))]
    let _ = nice;
}

fn send(socket: &UdpSocket, d: &[u8], to: SocketAddr, counters: &VideoCounters) {
    match socket.send_to(d, to) {
        Ok(_) => {
            counters.datagrams.fetch_add(1, Ordering::Relaxed);
        }
        Err(e) => tracing::debug!("sim video to {to}: {e}"),
    }
}

/// A stand-in for markers whose bits were never resolved: drawn from the name, so that
/// something is visible (it will not be recognised as any stored pattern by accident of design
/// only, so resolve the names for a real run).
fn bits_from_name(name: &str) -> BitGrid {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in name.bytes() {
        h = (h ^ b as u64).wrapping_mul(0x1000_0000_01b3);
    }
    let mut rng = ChaCha8Rng::seed_from_u64(h);
    let size = crate::grid::GridSize::DEFAULT;
    let bits = (0..size.cells()).map(|_| rng.random::<bool>()).collect();
    BitGrid::new(size, bits).unwrap_or_else(|_| BitGrid::filled(size, true))
}

/// The scenario turned into render inputs once; each frame only moves the camera.
pub struct WorldView {
    camera: Camera,
    markers: Vec<MarkerPlacement>,
    background: Background,
    lighting: Lighting,
    /// Gaussian noise, drawn once and added at a different offset each frame: render's own
    /// per-pixel noise costs more than the rest of the frame.
    noise: Option<Vec<i8>>,
    blur: f32,
    /// The realistic camera, when the scenario asks for it.
    realism: Option<crate::render::Realism>,
    seed: u64,
    /// Whether the background is drawn from the seed each frame (so the noise seed must stay).
    fixed_seed: bool,
    camera_height_m: f64,
    /// The frame without markers, when frames can be drawn in parts (no realistic camera).
    backdrop: Option<Backdrop>,
    /// The last picture before noise, with the pose and cards it shows.
    last: Mutex<Option<Shown>>,
    rendered: AtomicU64,
    reused: AtomicU64,
}

/// A picture as rendered, before the per-frame noise: what an unchanged view reuses.
struct Shown {
    pose: Pose,
    shown: Vec<bool>,
    image: GrayImage,
}

impl WorldView {
    /// Prepares the scenario's markers, background and lens for rendering at the settings' size.
    pub fn new(scenario: &Scenario, settings: VideoSettings) -> WorldView {
        let realistic = scenario.camera.realistic;
        let camera = if settings.width == 960 && settings.height == 720 {
            if realistic {
                crate::camera::Camera::tello_calibrated()
            } else {
                Camera::tello()
            }
        } else {
            Camera::tello_scaled(settings.width, settings.height)
        };
        let markers = scenario
            .markers
            .iter()
            .map(|m| {
                let grid = match m.grid() {
                    Ok(Some(g)) => g,
                    _ => {
                        tracing::warn!(
                            "sim: marker '{}' has no bits (resolve it from the pattern set); drawing a stand-in",
                            m.name
                        );
                        bits_from_name(&m.name)
                    }
                };
                // Scenario yaw: the compass direction the face looks toward. Render: yaw
                // (counter-clockwise from +x) of a camera that sees it head-on.
                let render_yaw = -90.0 - m.yaw_deg;
                MarkerPlacement::in_world(
                    grid,
                    m.size_m,
                    DVec3::new(m.position[0], m.position[1], m.position[2]),
                    render_yaw,
                )
                .angles(render_yaw, -m.pitch_deg, m.roll_deg)
                .quiet(m.quiet_cells)
            })
            .collect();
        let w = camera.width as usize;
        let h = camera.height as usize;
        let (background, fixed_seed) = match scenario.background {
            BackgroundSpec::Flat => (Background::Flat(150), false),
            BackgroundSpec::PaperOnTable => (Background::paper_on_table(), true),
            // Drawn once: the same room behind every frame, while the noise changes.
            BackgroundSpec::Clutter => (
                prerender(&Background::clutter(), w, h, scenario.seed),
                false,
            ),
            BackgroundSpec::TvDistractor => (
                prerender(&Background::TvDistractor, w, h, scenario.seed),
                false,
            ),
        };
        let l = &scenario.lighting;
        let mut view = WorldView {
            camera,
            markers,
            background,
            lighting: Lighting {
                gain: l.gain as f32,
                offset: l.offset as f32,
                gradient: [l.gradient[0] as f32, l.gradient[1] as f32],
            },
            // The realistic camera draws its own sensor noise, frame by frame.
            noise: if realistic {
                None
            } else {
                noise_table(scenario.camera.noise_sigma, w * h, scenario.seed)
            },
            blur: scenario.camera.blur_sigma as f32,
            realism: realistic.then(|| crate::render::Realism {
                compression: crate::render::Compression::None,
                ..crate::render::Realism::tello()
            }),
            seed: scenario.seed,
            fixed_seed,
            camera_height_m: settings.camera_height_m,
            backdrop: None,
            last: Mutex::new(None),
            rendered: AtomicU64::new(0),
            reused: AtomicU64::new(0),
        };
        // Frame 0's seed is the scenario's: the one backgrounds drawn from the seed keep
        // (`fixed_seed`); the others ignore it.
        view.backdrop = view.scene(&Pose::default(), 0).backdrop();
        view
    }

    /// The camera's pose in render's world convention for a drone pose.
    pub fn camera_pose(&self, pose: &Pose) -> CameraPose {
        CameraPose::new(
            DVec3::new(pose.x, pose.y, pose.z + self.camera_height_m),
            90.0 - pose.yaw_deg,
        )
    }

    /// The scene seen from `pose` with every marker up (frame `index` varies the noise).
    pub fn scene(&self, pose: &Pose, index: u64) -> Scene {
        self.scene_shown(pose, index, &[])
    }

    /// The scene with only the markers whose `shown` entry is true (all when `shown` is empty).
    pub fn scene_shown(&self, pose: &Pose, index: u64, shown: &[bool]) -> Scene {
        let seed = if self.fixed_seed {
            self.seed
        } else {
            self.seed.wrapping_add(index)
        };
        let mut scene = Scene::new()
            .camera(self.camera)
            .camera_pose(self.camera_pose(pose))
            .background(self.background.clone())
            .lighting(self.lighting)
            .blur(self.blur)
            .realism(self.realism.unwrap_or_default())
            .seed(seed);
        for (i, m) in self.markers.iter().enumerate() {
            if shown.get(i).copied().unwrap_or(true) {
                scene = scene.marker(m.clone());
            }
        }
        scene
    }

    /// The camera's frame from `pose`, every marker shown.
    pub fn frame(&self, pose: &Pose, index: u64) -> GrayImage {
        self.frame_shown(pose, index, &[])
    }

    /// A frame with only the markers whose `shown` entry is true, noise added.
    ///
    /// The picture before noise depends only on the pose and the cards up (when there is no
    /// realistic camera), so while both stay exactly the same (on the ground, or between two
    /// updates of the pose) the last one is reused; a drone that moves at all is rendered
    /// anew. The noise is drawn for every frame either way.
    pub fn frame_shown(&self, pose: &Pose, index: u64, shown: &[bool]) -> GrayImage {
        let mut img = match &self.backdrop {
            Some(backdrop) => {
                let mut last = self.last.lock().unwrap_or_else(|p| p.into_inner());
                match last.as_ref() {
                    Some(l) if l.pose == *pose && l.shown == shown => {
                        self.reused.fetch_add(1, Ordering::Relaxed);
                        l.image.clone()
                    }
                    _ => {
                        self.rendered.fetch_add(1, Ordering::Relaxed);
                        let image = self
                            .scene_shown(pose, index, shown)
                            .render_on(backdrop)
                            .image;
                        *last = Some(Shown {
                            pose: *pose,
                            shown: shown.to_vec(),
                            image: image.clone(),
                        });
                        image
                    }
                }
            }
            None => {
                self.rendered.fetch_add(1, Ordering::Relaxed);
                self.scene_shown(pose, index, shown).render().image
            }
        };
        if let Some(table) = &self.noise {
            let n = img.as_raw().len();
            let spare = table.len().saturating_sub(n);
            let start = if spare > 0 {
                (index.wrapping_mul(7919) as usize) % spare
            } else {
                0
            };
            for (p, e) in img.iter_mut().zip(&table[start..]) {
                *p = (*p as i16 + *e as i16).clamp(0, 255) as u8;
            }
        }
        img
    }

    /// Pictures rendered and pictures reused unchanged (before noise), so far.
    pub fn renders(&self) -> (u64, u64) {
        (
            self.rendered.load(Ordering::Relaxed),
            self.reused.load(Ordering::Relaxed),
        )
    }
}

const NOISE_SPARE: usize = 1 << 16;

fn noise_table(sigma: f64, pixels: usize, seed: u64) -> Option<Vec<i8>> {
    if !(sigma.is_finite() && sigma > 0.0) {
        return None;
    }
    let normal = rand_distr::Normal::new(0.0, sigma).ok()?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x6e6f_6973_6500);
    Some(
        (0..pixels + NOISE_SPARE)
            .map(|_| {
                let v: f64 = rng.sample(normal);
                v.round().clamp(-127.0, 127.0) as i8
            })
            .collect(),
    )
}

fn prerender(bg: &Background, w: usize, h: usize, seed: u64) -> Background {
    let buf = bg.render(w, h, seed);
    let raw: Vec<u8> = buf
        .iter()
        .map(|v| v.round().clamp(0.0, 255.0) as u8)
        .collect();
    match GrayImage::from_raw(w as u32, h as u32, raw) {
        Some(img) => Background::Image(Arc::new(img)),
        None => bg.clone(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tello::sim::scenario::{BackgroundSpec, MarkerSpec};

    /// A 20 cm marker `m` of `bits` at `position`, facing a drone at the start (yaw 180°).
    fn facing_the_start(bits: String, position: [f64; 3]) -> MarkerSpec {
        MarkerSpec {
            name: "m".into(),
            bits: Some(bits),
            rows: None,
            cols: None,
            size_m: 0.2,
            position,
            yaw_deg: 180.0,
            pitch_deg: 0.0,
            roll_deg: 0.0,
            quiet_cells: 2,
            show_after: None,
            hide_after: None,
        }
    }

    #[test]
    fn a_marker_ahead_is_in_the_middle_of_the_view() {
        let mut sc = Scenario::builtin();
        sc.markers = vec![facing_the_start(
            "1".repeat(50) + &"0".repeat(50),
            [0.0, 1.0, 0.85],
        )];
        let v = WorldView::new(&sc, VideoSettings::default());
        // Drone at 0.8 m + 5 cm camera, facing +y (yaw 0): the marker is straight ahead.
        let truths = v.scene(&Pose::new(0.0, 0.0, 0.8, 0.0), 0).truths();
        let t = &truths[0];
        assert!(t.visible, "{t:?}");
        let cx: f32 = t.corners.iter().map(|c| c.x).sum::<f32>() / 4.0;
        let cy: f32 = t.corners.iter().map(|c| c.y).sum::<f32>() / 4.0;
        assert!(
            (cx - 480.0).abs() < 2.0 && (cy - 360.0).abs() < 2.0,
            "{cx} {cy}"
        );
        // Upright and readable: corner 0 (printed top-left) is at the image top-left.
        assert!(
            t.corners[0].x < cx && t.corners[0].y < cy,
            "{:?}",
            t.corners
        );
        // 0.2 m at 1 m: about 184 px.
        assert!((t.side_px - 184.0).abs() < 5.0, "{}", t.side_px);
        // Turned 90° clockwise (yaw 90, facing +x), the marker is out of view.
        let away = v.scene(&Pose::new(0.0, 0.0, 0.8, 90.0), 0).truths();
        assert!(!away[0].visible);
        // A marker ahead to the right (+x) of a drone facing +y appears right of centre.
        let right = v.scene(&Pose::new(-0.2, 0.0, 0.8, 0.0), 0).truths();
        let rx: f32 = right[0].corners.iter().map(|c| c.x).sum::<f32>() / 4.0;
        assert!(rx > 600.0, "{rx}");
    }

    #[test]
    fn an_unchanged_view_reuses_its_picture_and_a_moving_one_is_rendered_anew() {
        let mut sc = Scenario::builtin();
        sc.markers = vec![
            facing_the_start("1".repeat(50) + &"0".repeat(50), [0.0, 1.0, 0.85]),
            facing_the_start("10".repeat(50), [0.3, 2.0, 0.85]),
        ];
        let view = WorldView::new(&sc, VideoSettings::default());
        assert!(view.backdrop.is_some(), "flat wall, no realistic camera");
        let hover = Pose::new(0.0, 0.0, 0.8, 0.0);
        let both = [true, true];
        let a = view.frame_shown(&hover, 0, &both);
        let b = view.frame_shown(&hover, 1, &both);
        assert_eq!(
            view.renders(),
            (1, 1),
            "the second frame reuses the first's picture"
        );
        // The noise is still drawn per frame, and the reused picture is the one a fresh render
        // gives: the cache changes nothing a receiver could see.
        assert_ne!(a, b);
        let fresh = WorldView::new(&sc, VideoSettings::default());
        assert_eq!(fresh.frame_shown(&hover, 1, &both), b);
        // A drone that moves, even by a millimetre, or a card that goes down: rendered anew.
        let nudged = Pose::new(0.001, 0.0, 0.8, 0.0);
        let moved = view.frame_shown(&nudged, 2, &both);
        assert_eq!(view.renders(), (2, 1));
        assert_eq!(fresh.frame_shown(&nudged, 2, &both), moved);
        let one = view.frame_shown(&nudged, 3, &[true, false]);
        assert_eq!(view.renders(), (3, 1));
        // A real move changes the view: the first marker's image moves by about 46 px.
        let ahead = view.frame_shown(&Pose::new(0.05, 0.0, 0.8, 0.0), 3, &[true, false]);
        assert_eq!(view.renders(), (4, 1));
        let differ = one
            .iter()
            .zip(ahead.iter())
            .filter(|(p, q)| p.abs_diff(**q) > 40)
            .count();
        assert!(
            differ > 5_000,
            "{differ} pixels changed by more than the noise"
        );
        // The realistic camera draws its own noise in the render: never reused.
        sc.camera.realistic = true;
        let real = WorldView::new(&sc, VideoSettings::default());
        assert!(real.backdrop.is_none());
        for i in 0..3 {
            real.frame_shown(&hover, i, &both);
        }
        assert_eq!(real.renders(), (3, 0));
    }

    #[test]
    fn the_realistic_camera_is_noisy_frame_by_frame_and_still_read() {
        let mut sc = Scenario::builtin();
        sc.background = BackgroundSpec::Clutter;
        sc.camera.realistic = true;
        sc.markers = vec![facing_the_start("1100".repeat(25), [0.3, 2.5, 0.85])];
        let real = WorldView::new(&sc, VideoSettings::default());
        let pose = Pose::new(0.0, 0.0, 0.8, 0.0);
        let (a, b) = (real.frame(&pose, 0), real.frame(&pose, 1));
        // Sensor noise is drawn per frame: two frames from one pose differ almost everywhere.
        let differ = a.iter().zip(b.iter()).filter(|(x, y)| x != y).count();
        assert!(
            differ > a.len() / 2,
            "{differ} of {} pixels differ",
            a.len()
        );
        // The lens is the calibrated one, so the truth carries its distortion.
        assert_eq!(real.camera, crate::camera::Camera::tello_calibrated());
        let truth = &real.scene(&pose, 0).truths()[0];
        let det = crate::detect::Detector::new(crate::detect::DetectorConfig::default());
        let mut read = 0;
        for img in [&a, &b] {
            let found = det.detect(img);
            assert_eq!(found.len(), 1, "one marker, no false detection");
            let err = (0..4)
                .map(|k| {
                    (0..4)
                        .map(|i| found[0].corners[(i + k) % 4].distance(truth.corners[i]))
                        .fold(0.0f32, f32::max)
                })
                .fold(f32::INFINITY, f32::min);
            assert!(err < 1.0, "corners {err} px off");
            read += 1;
        }
        assert_eq!(read, 2);
    }

    #[test]
    fn from_each_course_stop_only_the_next_card_is_in_view() {
        let mut s = Scenario::course();
        s.validate().unwrap();
        let g = BitGrid::filled(crate::grid::GridSize::DEFAULT, true);
        assert!(s.resolve_patterns(|_| Some(g.clone())).is_empty());
        let view = WorldView::new(&s, VideoSettings::default());
        // Each stop before its card fires, with the index of the card that must be the only
        // one in view (the take-off card is gone once airborne).
        let stops = [
            (Pose::new(0.0, 0.0, 0.8, 0.0), 1),
            (Pose::new(0.0, 1.7, 0.8, 90.0), 2),
            (Pose::new(1.7, 1.7, 0.8, 180.0), 3),
            (Pose::new(1.7, 0.0, 0.8, -90.0), 4),
        ];
        for (pose, card) in stops {
            let truths = view.scene(&pose, 0).truths();
            let seen: Vec<usize> = (1..truths.len()).filter(|&i| truths[i].visible).collect();
            assert_eq!(seen, [card], "{pose:?}");
            // 2.5 m ahead, in the middle of the view.
            assert!((truths[card].distance_m - 2.5).abs() < 0.01);
        }
        // Approached, the last card puts the drone back over the start.
        let end = Scenario::course_end();
        let land = &s.markers[4].position;
        assert!(((end.x - land[0]) - 0.8).abs() < 1e-9 && (end.y - land[1]).abs() < 1e-9);
    }
}

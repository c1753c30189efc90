//! The camera for browsers: frames offered by the flight loop (or the simulator's camera) are
//! shrunk and JPEG-encoded on this module's own thread, and kept in a newest-only slot that any
//! number of clients read.
//!
//! The loop's side ([`Feed::offer`]) costs one check when nobody watches or the encoder is busy,
//! and one copy when a frame is taken. Encoding a full Tello frame costs ~10 ms, its half ~3 ms,
//! so frames at least [`CameraConfig::halve_from_width`] wide are halved: the loop copies every
//! other row only (345 KB of a 960×720 frame: ~45 µs on the busy 2-core machine, against ~90 µs
//! for all of it, and a 2×2 average on the loop's thread would cost more than either), and the
//! encoder averages pairs of columns.

use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::mpsc::{self, Receiver, SyncSender, TryRecvError, TrySendError};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use image::codecs::jpeg::JpegEncoder;
use image::GrayImage;

/// How the camera is encoded.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CameraConfig {
    /// Most JPEG frames per second (the page shows up to 15).
    pub max_fps: u32,
    /// JPEG quality, 1–100.
    pub quality: u8,
    /// Frames at least this wide are halved before encoding (0: never).
    pub halve_from_width: u32,
}

impl Default for CameraConfig {
    fn default() -> Self {
        CameraConfig {
            max_fps: 15,
            quality: 75,
            halve_from_width: 960,
        }
    }
}

/// One encoded frame.
#[derive(Debug)]
pub struct Jpeg {
    /// Increases by one per JPEG (the `/frame.jpg?after=` cursor).
    pub seq: u64,
    /// The source frame's number (the pilot's frame index, or the simulator's).
    pub frame: u64,
    /// Size of the source frame, which overlay corners refer to.
    pub source_width: u32,
    pub source_height: u32,
    pub bytes: Vec<u8>,
}

/// Counters for the view's statistics.
#[derive(Debug, Default)]
pub struct CameraCounters {
    /// Frames copied off the loop for encoding.
    pub taken: AtomicU64,
    /// Frames not taken because the encoder was still busy.
    pub busy: AtomicU64,
    pub encoded: AtomicU64,
    /// Microseconds spent shrinking and encoding, summed.
    pub encode_us: AtomicU64,
    pub failed: AtomicU64,
}

/// The newest JPEG and who wants one.
pub struct Camera {
    slot: Mutex<Option<Arc<Jpeg>>>,
    fresh: Condvar,
    /// The encoder is waiting for a frame.
    idle: AtomicBool,
    /// Clients streaming `/stream.mjpg` now.
    streams: AtomicUsize,
    /// When `/frame.jpg` was last asked for (ms since `epoch`, 0 = never).
    polled_ms: AtomicU64,
    epoch: Instant,
    closed: AtomicBool,
    pub counters: CameraCounters,
}

/// How often the idle encoder looks for a frame (a few ms of delay at most).
const POLL: Duration = Duration::from_millis(4);

/// A page polling `/frame.jpg` counts as watching for this long after its last request.
const POLL_KEEPS_WATCHING: Duration = Duration::from_secs(3);

impl Camera {
    fn lock(&self) -> MutexGuard<'_, Option<Arc<Jpeg>>> {
        self.slot.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Whether any client wants frames now.
    pub fn watched(&self) -> bool {
        if self.streams.load(Ordering::Relaxed) > 0 {
            return true;
        }
        let polled = self.polled_ms.load(Ordering::Relaxed);
        polled > 0
            && self.epoch.elapsed().as_millis() as u64
                <= polled + POLL_KEEPS_WATCHING.as_millis() as u64
    }

    /// Notes a `/frame.jpg` request (it keeps the encoder fed for a few seconds).
    pub fn polled(&self) {
        let now = self.epoch.elapsed().as_millis() as u64;
        self.polled_ms.store(now.max(1), Ordering::Relaxed);
    }

    /// Registers a `/stream.mjpg` client for as long as the guard lives.
    pub fn stream_guard(self: &Arc<Self>) -> StreamGuard {
        self.streams.fetch_add(1, Ordering::Relaxed);
        StreamGuard(self.clone())
    }

    /// The newest JPEG, if any.
    pub fn newest(&self) -> Option<Arc<Jpeg>> {
        self.lock().clone()
    }

    /// Waits up to `timeout` for a JPEG newer than `after` (a `seq`); `None` on timeout or when
    /// the camera closed. The lock is released while waiting and before anything is written to a
    /// client, so a stuck client holds nothing.
    pub fn wait_newer(&self, after: u64, timeout: Duration) -> Option<Arc<Jpeg>> {
        let deadline = Instant::now() + timeout;
        let mut slot = self.lock();
        loop {
            if let Some(j) = slot.as_ref().filter(|j| j.seq > after) {
                return Some(j.clone());
            }
            let now = Instant::now();
            if now >= deadline || self.closed.load(Ordering::SeqCst) {
                return None;
            }
            slot = self
                .fresh
                .wait_timeout(slot, deadline - now)
                .unwrap_or_else(|p| p.into_inner())
                .0;
        }
    }

    fn publish(&self, jpeg: Jpeg) {
        *self.lock() = Some(Arc::new(jpeg));
        self.fresh.notify_all();
    }

    /// Wakes every waiting client for good (the view is stopping).
    pub fn close(&self) {
        self.closed.store(true, Ordering::SeqCst);
        let _g = self.lock();
        self.fresh.notify_all();
    }

    pub fn is_closed(&self) -> bool {
        self.closed.load(Ordering::SeqCst)
    }
}

pub struct StreamGuard(Arc<Camera>);

impl Drop for StreamGuard {
    fn drop(&mut self) {
        self.0.streams.fetch_sub(1, Ordering::Relaxed);
    }
}

struct Job {
    frame: u64,
    /// The frame's size (what overlay corners refer to).
    source: (u32, u32),
    /// What `pixels` hold: every row, or every other row (`halved`).
    width: u32,
    height: u32,
    halved: bool,
    pixels: Vec<u8>,
}

/// The producer's end: lives with the observer on the loop's thread (or the simulator's camera
/// thread). Not shared, so it needs no lock.
pub struct Feed {
    camera: Arc<Camera>,
    tx: SyncSender<Job>,
    recycled: Receiver<Vec<u8>>,
    period: Duration,
    next: Option<Instant>,
    halve_from_width: u32,
}

impl Feed {
    /// Hands `image` to the encoder if someone watches, the frame rate allows and the encoder is
    /// idle; otherwise returns at once. Returns whether the frame was taken.
    pub fn offer(&mut self, image: &GrayImage, frame: u64) -> bool {
        if !self.camera.watched() {
            return false;
        }
        let now = Instant::now();
        if self.next.is_some_and(|t| now < t) {
            return false;
        }
        if !self.camera.idle.load(Ordering::Acquire) {
            self.camera.counters.busy.fetch_add(1, Ordering::Relaxed);
            return false;
        }
        let (w, h) = image.dimensions();
        let halved = self.halve_from_width > 0 && w >= self.halve_from_width && h >= 2;
        let mut pixels = self.recycled.try_recv().unwrap_or_default();
        pixels.clear();
        if halved {
            for row in image
                .as_raw()
                .chunks_exact(w as usize)
                .step_by(2)
                .take(h as usize / 2)
            {
                pixels.extend_from_slice(row);
            }
        } else {
            pixels.extend_from_slice(image.as_raw());
        }
        let job = Job {
            frame,
            source: (w, h),
            width: w,
            height: if halved { h / 2 } else { h },
            halved,
            pixels,
        };
        match self.tx.try_send(job) {
            Ok(()) => {
                // A tenth early: frames that arrive at exactly the target rate, with jitter,
                // must not be skipped every other time.
                self.next = Some(now + self.period.mul_f64(0.9));
                self.camera.counters.taken.fetch_add(1, Ordering::Relaxed);
                true
            }
            Err(TrySendError::Full(_)) | Err(TrySendError::Disconnected(_)) => {
                self.camera.counters.busy.fetch_add(1, Ordering::Relaxed);
                false
            }
        }
    }
}

/// Starts the encoder thread; returns the shared camera, the producer's feed and the thread.
pub fn start(cfg: CameraConfig) -> std::io::Result<(Arc<Camera>, Feed, JoinHandle<()>)> {
    let camera = Arc::new(Camera {
        slot: Mutex::new(None),
        fresh: Condvar::new(),
        idle: AtomicBool::new(false),
        streams: AtomicUsize::new(0),
        polled_ms: AtomicU64::new(0),
        epoch: Instant::now(),
        closed: AtomicBool::new(false),
        counters: CameraCounters::default(),
    });
    let (tx, rx) = mpsc::sync_channel::<Job>(1);
    let (recycle_tx, recycled) = mpsc::sync_channel::<Vec<u8>>(2);
    let cam = camera.clone();
    let thread = std::thread::Builder::new()
        .name("view-jpeg".into())
        .spawn(move || encode_loop(&cam, cfg, rx, recycle_tx))?;
    let feed = Feed {
        camera: camera.clone(),
        tx,
        recycled,
        period: Duration::from_secs_f64(1.0 / cfg.max_fps.clamp(1, 60) as f64),
        next: None,
        halve_from_width: cfg.halve_from_width,
    };
    Ok((camera, feed, thread))
}

/// Each pair of columns of `src` averaged into one pixel of `dst` (resized as needed).
fn average_column_pairs(src: &GrayImage, dst: &mut GrayImage) {
    let (w, h) = (src.width() / 2, src.height());
    if dst.dimensions() != (w, h) {
        *dst = GrayImage::new(w, h);
    }
    let sw = src.width() as usize;
    for (o, row) in dst
        .chunks_exact_mut(w as usize)
        .zip(src.as_raw().chunks_exact(sw))
    {
        for (o, p) in o.iter_mut().zip(row.chunks_exact(2)) {
            *o = ((p[0] as u16 + p[1] as u16 + 1) >> 1) as u8;
        }
    }
}

fn encode_loop(
    camera: &Camera,
    cfg: CameraConfig,
    rx: Receiver<Job>,
    recycle: SyncSender<Vec<u8>>,
) {
    let mut seq = 0u64;
    let mut small = GrayImage::new(0, 0);
    let mut out = Vec::new();
    while !camera.is_closed() {
        camera.idle.store(true, Ordering::Release);
        // Polled, not waited for: handing a frame over then never wakes a thread, which on a
        // busy machine can switch the loop's core away from the loop.
        let job = match rx.try_recv() {
            Ok(j) => j,
            Err(TryRecvError::Empty) => {
                std::thread::sleep(POLL);
                continue;
            }
            Err(TryRecvError::Disconnected) => break,
        };
        camera.idle.store(false, Ordering::Release);
        let t0 = Instant::now();
        let (w, h) = (job.width, job.height);
        let Some(image) = GrayImage::from_raw(w, h, job.pixels) else {
            camera.counters.failed.fetch_add(1, Ordering::Relaxed);
            continue;
        };
        if job.halved {
            average_column_pairs(&image, &mut small);
        }
        out.clear();
        let encoded = JpegEncoder::new_with_quality(&mut out, cfg.quality.clamp(1, 100))
            .encode_image(if job.halved { &small } else { &image });
        let _ = recycle.try_send(image.into_raw());
        match encoded {
            Ok(()) => {
                seq += 1;
                camera.publish(Jpeg {
                    seq,
                    frame: job.frame,
                    source_width: job.source.0,
                    source_height: job.source.1,
                    bytes: std::mem::take(&mut out),
                });
                camera.counters.encoded.fetch_add(1, Ordering::Relaxed);
            }
            Err(e) => {
                camera.counters.failed.fetch_add(1, Ordering::Relaxed);
                tracing::warn!("view: JPEG encoding failed: {e}");
            }
        }
        camera
            .counters
            .encode_us
            .fetch_add(t0.elapsed().as_micros() as u64, Ordering::Relaxed);
    }
    camera.idle.store(false, Ordering::Release);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gradient(w: u32, h: u32, shift: u32) -> GrayImage {
        GrayImage::from_fn(w, h, |x, y| image::Luma([((x + y + shift) % 256) as u8]))
    }

    fn wait_idle(camera: &Camera) {
        let t = Instant::now();
        while !camera.idle.load(Ordering::Acquire) {
            assert!(t.elapsed() < Duration::from_secs(5), "encoder never idle");
            std::thread::sleep(Duration::from_millis(1));
        }
    }

    #[test]
    fn nothing_is_copied_while_nobody_watches() {
        let (camera, mut feed, _t) = start(CameraConfig::default()).unwrap();
        wait_idle(&camera);
        assert!(!feed.offer(&gradient(64, 48, 0), 1));
        assert_eq!(camera.counters.taken.load(Ordering::Relaxed), 0);
        camera.close();
    }

    #[test]
    fn watched_frames_come_back_as_halved_decodable_jpegs() {
        let (camera, mut feed, t) = start(CameraConfig {
            max_fps: 60,
            quality: 80,
            halve_from_width: 64,
        })
        .unwrap();
        let _g = camera.stream_guard();
        let mut seen = Vec::new();
        for i in 0..3u64 {
            wait_idle(&camera);
            assert!(feed.offer(&gradient(128, 96, i as u32 * 40), i));
            let j = camera
                .wait_newer(seen.last().copied().unwrap_or(0), Duration::from_secs(5))
                .expect("a jpeg");
            assert_eq!(j.frame, i);
            assert_eq!((j.source_width, j.source_height), (128, 96));
            let img = image::load_from_memory(&j.bytes).unwrap();
            assert_eq!((img.width(), img.height()), (64, 48));
            seen.push(j.seq);
            std::thread::sleep(Duration::from_millis(20));
        }
        assert_eq!(seen, [1, 2, 3]);
        camera.close();
        t.join().unwrap();
    }

    #[test]
    fn halving_keeps_every_other_row_and_averages_column_pairs() {
        let src = GrayImage::from_raw(4, 2, vec![0, 255, 10, 20, 99, 99, 99, 99]).unwrap();
        let mut dst = GrayImage::new(0, 0);
        average_column_pairs(&src, &mut dst);
        assert_eq!(dst.dimensions(), (2, 2));
        assert_eq!(dst.as_raw(), &vec![128, 15, 99, 99]);
    }

    #[test]
    fn the_frame_rate_is_capped() {
        let (camera, mut feed, _t) = start(CameraConfig {
            max_fps: 2,
            ..CameraConfig::default()
        })
        .unwrap();
        camera.polled();
        wait_idle(&camera);
        assert!(feed.offer(&gradient(32, 32, 0), 0));
        wait_idle(&camera);
        // Well within half a second of the first: refused.
        assert!(!feed.offer(&gradient(32, 32, 1), 1));
        camera.close();
    }
}

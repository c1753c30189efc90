//! Where frames come from, behind one trait: the drone's UDP stream, an `.h264` file, or image
//! files and folders. Consumers (detector, pilot, CLI) do not care which.

use std::collections::VecDeque;
use std::fs::File;
use std::io::Read;
use std::net::{IpAddr, Ipv4Addr, SocketAddr, UdpSocket};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{mpsc, Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use image::GrayImage;

use super::assemble::{AccessUnit, AssemblerStats, FrameAssembler, TELLO_DATAGRAM};
use super::decode::{Decoder, DecoderOptions, DecoderStats};
use super::latest::{Latest, LatestStats, WaitError};
use super::VideoError;

/// One grayscale frame.
#[derive(Debug, Clone)]
pub struct Frame {
    /// Position in the source: picture number in a stream (dropped pictures count too, so the
    /// numbers match the file), file number in a folder.
    pub index: u64,
    /// The frame's luma; the detector needs nothing else.
    pub image: GrayImage,
    /// When the last datagram of the frame arrived (for files: when it was read); the pilot
    /// measures frame-to-command latency from here.
    pub arrived: Instant,
}

/// Counters of a source, for logs and the end-of-run report.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct SourceStats {
    /// The decoder's counters.
    pub decoder: DecoderStats,
    /// The assembler's counters.
    pub assembler: AssemblerStats,
    /// Frames decoded but replaced by a newer one before the consumer took them.
    pub skipped: u64,
    /// CPU time the decoding took, summed over every access unit (thread CPU time of whichever
    /// thread decoded it; live UDP sources only), for the swarm's cost per frame.
    pub decode_cpu: Duration,
}

/// A rayon pool that several sources decode on (a swarm's drones share one sized by the cores),
/// compared by identity.
#[derive(Clone)]
pub struct SharedPool(pub Arc<rayon::ThreadPool>);

impl PartialEq for SharedPool {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}

impl Eq for SharedPool {}

impl std::fmt::Debug for SharedPool {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "SharedPool({} threads)", self.0.current_num_threads())
    }
}

/// CPU time the calling thread has used (zero where the system cannot say): what one frame's
/// work costs, apart from the other threads sharing the cores.
pub fn thread_cpu_time() -> Duration {
    #[cfg(unix)]
    {
        let mut t = libc::timespec {
            tv_sec: 0,
            tv_nsec: 0,
        };
        // SAFETY: clock_gettime writes one timespec, which `t` is.
        if unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) } == 0 {
            return Duration::new(
                t.tv_sec.max(0) as u64,
                t.tv_nsec.clamp(0, 999_999_999) as u32,
            );
        }
    }
    Duration::ZERO
}

/// A source of grayscale frames.
pub trait FrameSource {
    /// The next frame; `Ok(None)` when a finite source is exhausted (or a live one has stopped).
    /// An `Err` concerns one frame or a wait; calling again continues with the next.
    fn next_frame(&mut self) -> Result<Option<Frame>, VideoError>;

    /// Counters so far.
    fn stats(&self) -> SourceStats;

    /// What this source reads, for messages.
    fn describe(&self) -> String;
}

/// Opens a path as a source: `.h264`/`.264`/`.h26l` files as video, folders and other files
/// as images.
pub fn open_path(path: &Path) -> Result<Box<dyn FrameSource + Send>, VideoError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("h264" | "264" | "h26l") if !path.is_dir() => {
            Ok(Box::new(H264FileSource::open(path)?))
        }
        _ => Ok(Box::new(ImageSource::open(path)?)),
    }
}

/// An Annex-B `.h264` file, decoded picture by picture.
pub struct H264FileSource {
    path: PathBuf,
    file: Option<File>,
    assembler: FrameAssembler,
    decoder: Decoder,
    chunk: Vec<u8>,
    /// Pictures the decoder still held at the end of the file, with their indices.
    flushed: std::collections::VecDeque<(u64, GrayImage)>,
    flushed_once: bool,
    done: bool,
}

impl H264FileSource {
    /// Opens a file for Baseline/Main decoding.
    pub fn open(path: &Path) -> Result<Self, VideoError> {
        Self::with_options(path, DecoderOptions::default())
    }

    /// Opens a file with explicit decoder options. A file is always decoded for display order
    /// ([`DecoderOptions::display_order`]): its B-frames come out where they are shown, and the
    /// pictures still held at its end are handed out after the last unit.
    pub fn with_options(path: &Path, options: DecoderOptions) -> Result<Self, VideoError> {
        let options = DecoderOptions {
            display_order: true,
            ..options
        };
        let file = File::open(path).map_err(|source| VideoError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Ok(H264FileSource {
            path: path.to_path_buf(),
            file: Some(file),
            assembler: FrameAssembler::stream(),
            decoder: Decoder::with_options(options)?,
            chunk: vec![0; 64 * 1024],
            flushed: Default::default(),
            flushed_once: false,
            done: false,
        })
    }
}

impl FrameSource for H264FileSource {
    fn next_frame(&mut self) -> Result<Option<Frame>, VideoError> {
        loop {
            if let Some((index, image)) = self.flushed.pop_front() {
                return Ok(Some(Frame {
                    index,
                    image,
                    arrived: Instant::now(),
                }));
            }
            if self.done {
                return Ok(None);
            }
            if let Some(unit) = self.assembler.pop() {
                match self.decoder.decode_unit(&unit) {
                    Ok(Some(image)) => {
                        // In display order: the pictures handed out before this one, and the
                        // ones dropped or lost (so a gap in the indices shows a loss).
                        let s = self.decoder.stats();
                        let index = s.decoded - 1 + s.dropped + s.failed;
                        return Ok(Some(Frame {
                            index,
                            image,
                            arrived: Instant::now(),
                        }));
                    }
                    Ok(None) => continue,
                    Err(e) => {
                        // An unsupported profile will not get better further on.
                        self.done = true;
                        return Err(e);
                    }
                }
            }
            match self.file.as_mut() {
                None if !self.flushed_once => {
                    self.flushed_once = true;
                    let s = self.decoder.stats();
                    let first = s.decoded + s.dropped + s.failed;
                    let held = self.decoder.flush();
                    self.flushed.extend((first..).zip(held));
                }
                None => {
                    self.done = true;
                }
                Some(f) => match f.read(&mut self.chunk) {
                    Ok(0) => {
                        self.file = None;
                        self.assembler.finish(Instant::now());
                    }
                    Ok(n) => self.assembler.push_bytes(&self.chunk[..n], Instant::now()),
                    Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                    Err(source) => {
                        self.done = true;
                        return Err(VideoError::Io {
                            path: self.path.clone(),
                            source,
                        });
                    }
                },
            }
        }
    }

    fn stats(&self) -> SourceStats {
        SourceStats {
            decoder: self.decoder.stats().clone(),
            assembler: self.assembler.stats(),
            skipped: 0,
            decode_cpu: Duration::ZERO,
        }
    }

    fn describe(&self) -> String {
        format!("H.264 file {}", self.path.display())
    }
}

/// One image file, or every PNG/JPEG in a folder in name order.
#[derive(Debug)]
pub struct ImageSource {
    what: PathBuf,
    files: Vec<PathBuf>,
    next: usize,
}

impl ImageSource {
    /// Opens one image, or lists a folder's PNG and JPEG files in name order.
    pub fn open(path: &Path) -> Result<Self, VideoError> {
        let io = |source| VideoError::Io {
            path: path.to_path_buf(),
            source,
        };
        let meta = std::fs::metadata(path).map_err(io)?;
        let files = if meta.is_dir() {
            let mut files = Vec::new();
            for entry in std::fs::read_dir(path).map_err(io)? {
                let p = entry.map_err(io)?.path();
                if p.is_file() && is_image(&p) {
                    files.push(p);
                }
            }
            files.sort();
            if files.is_empty() {
                return Err(VideoError::NoImages(path.to_path_buf()));
            }
            files
        } else {
            vec![path.to_path_buf()]
        };
        Ok(ImageSource {
            what: path.to_path_buf(),
            files,
            next: 0,
        })
    }

    /// The files this source will read, in order.
    pub fn files(&self) -> &[PathBuf] {
        &self.files
    }
}

fn is_image(p: &Path) -> bool {
    p.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| matches!(e.to_ascii_lowercase().as_str(), "png" | "jpg" | "jpeg"))
}

impl FrameSource for ImageSource {
    fn next_frame(&mut self) -> Result<Option<Frame>, VideoError> {
        let Some(path) = self.files.get(self.next).cloned() else {
            return Ok(None);
        };
        let index = self.next as u64;
        self.next += 1;
        let img = image::open(&path).map_err(|source| VideoError::Image {
            path: path.clone(),
            source,
        })?;
        Ok(Some(Frame {
            index,
            image: img.into_luma8(),
            arrived: Instant::now(),
        }))
    }

    fn stats(&self) -> SourceStats {
        SourceStats::default()
    }

    fn describe(&self) -> String {
        format!("images {}", self.what.display())
    }
}

/// Settings of the UDP video source.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UdpConfig {
    /// Where to listen; the Tello sends to port 11111 of the host.
    pub bind: SocketAddr,
    /// Full datagram size of the sender (a shorter datagram ends a frame).
    pub datagram_size: usize,
    /// Accept datagrams only from this address (the drone), when set.
    pub only_from: Option<IpAddr>,
    /// How long [`FrameSource::next_frame`] waits before reporting that no video arrives.
    pub frame_timeout: Duration,
    /// How the decoder treats damaged and reordered pictures.
    pub decoder: DecoderOptions,
    /// Decode on this shared pool instead of the source's own thread doing the work (the
    /// thread then only waits for it), so that many sources share the cores.
    pub pool: Option<SharedPool>,
}

impl Default for UdpConfig {
    fn default() -> Self {
        UdpConfig {
            bind: SocketAddr::new(IpAddr::V4(Ipv4Addr::UNSPECIFIED), 11111),
            datagram_size: TELLO_DATAGRAM,
            only_from: None,
            frame_timeout: Duration::from_secs(2),
            decoder: DecoderOptions::default(),
            pool: None,
        }
    }
}

/// Bytes read per datagram: more than the Tello's 1460, so an oversized one is noticed.
pub const RECV_BUFFER: usize = 2048;

struct Shared {
    stats: Mutex<SourceStats>,
    error: Mutex<Option<VideoError>>,
}

/// Access units waiting for the decoder beyond this (about 2 s of video) mean the CPU cannot
/// keep up: the backlog is cut at its newest IDR so latency stays bounded.
pub const MAX_BACKLOG: usize = 60;

/// The live UDP stream. One thread receives and assembles (it never waits on the decoder, so a
/// key-frame burst does not overflow the socket buffer), another decodes and keeps only the
/// newest frame; [`FrameSource::next_frame`] takes it.
pub struct UdpSource {
    config: UdpConfig,
    local: SocketAddr,
    latest: Arc<Latest<Frame>>,
    shared: Arc<Shared>,
    stop: Arc<AtomicBool>,
    threads: Vec<JoinHandle<()>>,
}

impl UdpSource {
    /// Binds the socket and starts the receiver and decoder threads.
    pub fn bind(config: UdpConfig) -> Result<Self, VideoError> {
        let bind_err = |source| VideoError::Bind {
            addr: config.bind,
            source,
        };
        let socket = UdpSocket::bind(config.bind).map_err(bind_err)?;
        socket
            .set_read_timeout(Some(Duration::from_millis(50)))
            .map_err(bind_err)?;
        let local = socket.local_addr().map_err(bind_err)?;
        let decoder = Decoder::with_options(config.decoder)?;
        let latest = Arc::new(Latest::new());
        let shared = Arc::new(Shared {
            stats: Mutex::new(SourceStats::default()),
            error: Mutex::new(None),
        });
        let stop = Arc::new(AtomicBool::new(false));
        // Bounded: a decoder stuck on one unit must not let the queue grow with whatever
        // arrives meanwhile (each unit is at most 2 MiB, see `MAX_ACCESS_UNIT`).
        let (tx, rx) = mpsc::sync_channel::<AccessUnit>(4 * MAX_BACKLOG);
        let spawn_err = |e| VideoError::Codec(format!("could not start a video thread: {e}"));
        let receiver = {
            let (shared, stop, cfg) = (shared.clone(), stop.clone(), config.clone());
            std::thread::Builder::new()
                .name("video-recv".into())
                .spawn(move || receive_loop(socket, &cfg, tx, &shared, &stop))
                .map_err(spawn_err)?
        };
        let decoder_thread = {
            let (latest, shared, stop) = (latest.clone(), shared.clone(), stop.clone());
            let pool = config.pool.clone();
            std::thread::Builder::new()
                .name("video-decode".into())
                .spawn(move || decode_loop(rx, decoder, pool, &latest, &shared, &stop))
                .map_err(spawn_err)?
        };
        Ok(UdpSource {
            config,
            local,
            latest,
            shared,
            stop,
            threads: vec![receiver, decoder_thread],
        })
    }

    /// The address actually bound (useful with port 0).
    pub fn local_addr(&self) -> SocketAddr {
        self.local
    }

    /// The newest-frame slot, for a consumer that wants to poll it directly.
    pub fn latest(&self) -> Arc<Latest<Frame>> {
        self.latest.clone()
    }

    /// Slot counters (published, taken, skipped).
    pub fn slot_stats(&self) -> LatestStats {
        self.latest.stats()
    }
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

fn receive_loop(
    socket: UdpSocket,
    cfg: &UdpConfig,
    tx: mpsc::SyncSender<AccessUnit>,
    shared: &Shared,
    stop: &AtomicBool,
) {
    let mut assembler = FrameAssembler::with_datagram_size(cfg.datagram_size);
    let mut buf = [0u8; RECV_BUFFER];
    let mut overflow = 0u64;
    while !stop.load(Ordering::Relaxed) {
        let (n, from) = match socket.recv_from(&mut buf) {
            Ok(x) => x,
            Err(e)
                if matches!(
                    e.kind(),
                    std::io::ErrorKind::WouldBlock
                        | std::io::ErrorKind::TimedOut
                        | std::io::ErrorKind::Interrupted
                ) =>
            {
                continue
            }
            Err(e) => {
                tracing::warn!("video socket error: {e}");
                // ICMP-induced errors on some systems are transient; do not spin.
                std::thread::sleep(Duration::from_millis(10));
                continue;
            }
        };
        if cfg.only_from.is_some_and(|ip| ip != from.ip()) {
            tracing::debug!("ignored a video datagram from {from}");
            continue;
        }
        assembler.push_datagram(&buf[..n], Instant::now());
        // Counters before the units leave, so a consumer holding a frame sees them current.
        lock(&shared.stats).assembler = assembler.stats();
        for unit in assembler.drain() {
            match tx.try_send(unit) {
                Ok(()) => {}
                Err(mpsc::TrySendError::Full(_)) => {
                    overflow += 1;
                    if overflow.is_power_of_two() {
                        tracing::warn!(
                            "video: the decoder is {overflow} units behind; newest dropped"
                        );
                    }
                }
                Err(mpsc::TrySendError::Disconnected(_)) => return,
            }
        }
    }
}

/// When more than `max` units wait, jumps to the newest IDR among them; with none and more
/// than `4 × max` waiting, drops everything (the decoder must then resync at the next IDR).
/// Returns the pictures skipped and whether a resync is needed.
fn trim_backlog(backlog: &mut VecDeque<AccessUnit>, max: usize) -> (u64, bool) {
    if backlog.len() <= max {
        return (0, false);
    }
    let (end, resync) = match backlog.iter().rposition(AccessUnit::is_idr) {
        Some(idr) => (idr, false),
        None if backlog.len() > 4 * max => (backlog.len(), true),
        None => (0, false),
    };
    let skipped = backlog.drain(..end).filter(AccessUnit::has_picture).count() as u64;
    (skipped, resync)
}

fn decode_loop(
    rx: mpsc::Receiver<AccessUnit>,
    mut decoder: Decoder,
    pool: Option<SharedPool>,
    latest: &Latest<Frame>,
    shared: &Shared,
    stop: &AtomicBool,
) {
    let mut backlog: VecDeque<AccessUnit> = VecDeque::new();
    let mut pictures = 0u64;
    let mut cut = 0u64;
    'run: while !stop.load(Ordering::Relaxed) {
        if backlog.is_empty() {
            match rx.recv_timeout(Duration::from_millis(50)) {
                Ok(u) => backlog.push_back(u),
                Err(mpsc::RecvTimeoutError::Timeout) => continue,
                Err(mpsc::RecvTimeoutError::Disconnected) => break 'run,
            }
        }
        backlog.extend(rx.try_iter());
        let (skipped, resync) = trim_backlog(&mut backlog, MAX_BACKLOG);
        if skipped > 0 || resync {
            pictures += skipped;
            cut += skipped;
            if resync {
                decoder.resync();
            }
            tracing::warn!("video decoding fell behind; skipped {skipped} pictures");
        }
        let Some(unit) = backlog.pop_front() else {
            continue;
        };
        let index = pictures;
        if unit.has_picture() {
            pictures += 1;
        }
        let timed = |decoder: &mut Decoder| {
            let cpu = thread_cpu_time();
            let r = decoder.decode_unit(&unit);
            (r, thread_cpu_time().saturating_sub(cpu))
        };
        let (result, cpu) = match &pool {
            Some(p) => {
                let d = &mut decoder;
                p.0.install(|| timed(d))
            }
            None => timed(&mut decoder),
        };
        {
            let mut s = lock(&shared.stats);
            s.decoder.clone_from(decoder.stats());
            s.decoder.dropped += cut;
            s.decode_cpu += cpu;
        }
        match result {
            Ok(Some(image)) => latest.publish(Frame {
                index,
                image,
                arrived: unit.arrived,
            }),
            Ok(None) => {}
            Err(e) => {
                tracing::warn!("video: {e}");
                *lock(&shared.error) = Some(e);
            }
        }
    }
    latest.close();
}

impl FrameSource for UdpSource {
    fn next_frame(&mut self) -> Result<Option<Frame>, VideoError> {
        // Wait in short steps so a stream error (an unsupported profile) is reported at once
        // rather than after the whole timeout.
        let deadline = Instant::now() + self.config.frame_timeout;
        loop {
            if let Some(e) = lock(&self.shared.error).take() {
                return Err(e);
            }
            let left = deadline.saturating_duration_since(Instant::now());
            match self.latest.wait(left.min(Duration::from_millis(50))) {
                Ok(f) => return Ok(Some(f)),
                Err(WaitError::Closed) => return Ok(None),
                Err(WaitError::Timeout) if left.is_zero() => {
                    return Err(VideoError::NoVideo {
                        addr: self.local,
                        waited: self.config.frame_timeout,
                    })
                }
                Err(WaitError::Timeout) => {}
            }
        }
    }

    fn stats(&self) -> SourceStats {
        let mut s = lock(&self.shared.stats).clone();
        s.skipped = self.latest.stats().skipped;
        s
    }

    fn describe(&self) -> String {
        format!("UDP video on {}", self.local)
    }
}

impl Drop for UdpSource {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        for t in self.threads.drain(..) {
            let _ = t.join();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::video::nal::Nal;

    fn unit(nal_type: u8) -> AccessUnit {
        AccessUnit {
            nals: vec![Nal::from_payload(&[nal_type, 0x88])],
            arrived: Instant::now(),
            boundary: crate::video::assemble::Boundary::ShortDatagram,
        }
    }

    #[test]
    fn a_long_backlog_jumps_to_its_newest_idr() {
        let mut b: VecDeque<AccessUnit> = (0..10)
            .map(|i| unit(if i == 3 || i == 6 { 5 } else { 1 }))
            .collect();
        assert_eq!(
            trim_backlog(&mut b, 20),
            (0, false),
            "short backlogs are left alone"
        );
        assert_eq!(trim_backlog(&mut b, 5), (6, false));
        assert_eq!(b.len(), 4);
        assert!(b[0].is_idr());
    }

    #[test]
    fn a_huge_backlog_without_idr_is_dropped_and_needs_resync() {
        let mut b: VecDeque<AccessUnit> = (0..8).map(|_| unit(1)).collect();
        assert_eq!(
            trim_backlog(&mut b, 5),
            (0, false),
            "waits for an IDR while it can"
        );
        let mut b: VecDeque<AccessUnit> = (0..30).map(|_| unit(1)).collect();
        assert_eq!(trim_backlog(&mut b, 5), (30, true));
        assert!(b.is_empty());
    }
}

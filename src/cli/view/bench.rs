//! `hopdrone bench pilot --view`: what the browser view costs the pilot.
//!
//! The same course and hover are flown without and with the view, interleaved in rounds so
//! that the machine's other load falls on both. With the view, three browser-like clients are
//! attached for the whole flight: a page (server-sent events plus `/frame.jpg` polling, as the
//! real page does), an MJPEG reader, and a stuck client that asks for the MJPEG stream and then
//! never reads. Reported: the pilot's per-frame time (decode, detect + recognise, and the
//! observers' own time), frame-to-command latency, and what the clients got.
//!
//! Wall-clock times on a shared machine move by ±20 % from one round to the next with the
//! other load, far more than the 5 % to be checked, so the verdict is taken on the loop thread's
//! own CPU time per frame (`CLOCK_THREAD_CPUTIME_ID` between frames): everything the loop does
//! for a frame, the view's observer included, and not the time other programs held the core.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use hopdrone::pilot::flight::median_p95;
use hopdrone::pilot::{Event, FrameOutcome, Mission, Observer};
use hopdrone::tello::sim::Scenario;
use hopdrone::tello::state::TimedState;
use hopdrone::video::source::Frame;
use hopdrone::view::{About, View, ViewConfig, ViewObserver};

use crate::cli::bench::flight::{fly, hover_scenario, Phase};

/// Wraps the view's observer (or nothing) and times every call the loop makes into it.
struct Timed<'a> {
    view: Option<&'a mut ViewObserver>,
    /// Detect + recognise of each frame, as the loop measured it.
    processing: Vec<Duration>,
    /// Time spent inside the observer, all calls.
    observer: Duration,
    /// The loop thread's CPU time from one frame to the next.
    loop_cpu: Vec<Duration>,
    last_cpu: Option<Duration>,
}

/// CPU time the calling thread has used (Linux; `None` elsewhere).
fn thread_cpu_time() -> Option<Duration> {
    #[cfg(target_os = "linux")]
    {
        let mut ts = libc::timespec {
            tv_sec: 0,
            tv_nsec: 0,
        };
        // SAFETY: clock_gettime writes one timespec we own.
        let r = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
        (r == 0).then(|| Duration::new(ts.tv_sec as u64, ts.tv_nsec as u32))
    }
    #[cfg(not(target_os = "linux"))]
    None
}

impl Timed<'_> {
    fn time(&mut self, f: impl FnOnce(&mut ViewObserver)) {
        if let Some(v) = self.view.as_deref_mut() {
            let t = Instant::now();
            f(v);
            self.observer += t.elapsed();
        }
    }
}

impl Observer for Timed<'_> {
    fn event(&mut self, e: &Event) {
        self.time(|v| v.event(e));
    }
    fn frame(&mut self, frame: &Frame, outcome: &FrameOutcome) {
        self.processing.push(outcome.detect + outcome.recognize);
        self.time(|v| v.frame(frame, outcome));
        if let Some(cpu) = thread_cpu_time() {
            if let Some(last) = self.last_cpu {
                self.loop_cpu.push(cpu.saturating_sub(last));
            }
            self.last_cpu = Some(cpu);
        }
    }
    fn telemetry(&mut self, s: &TimedState) {
        self.time(|v| v.telemetry(s));
    }
}

/// One configuration's totals over every round.
#[derive(Default)]
struct Totals {
    processing: Vec<Duration>,
    loop_cpu: Vec<Duration>,
    observer: Duration,
    decode: Duration,
    decoded: u64,
    latencies: Vec<Duration>,
    outcomes: Vec<String>,
}

impl Totals {
    fn add(&mut self, phase: &Phase, timed: Timed) {
        self.processing.extend(timed.processing);
        self.loop_cpu.extend(timed.loop_cpu);
        self.observer += timed.observer;
        self.decode += phase.decode;
        self.decoded += phase.decoded;
        self.latencies.extend(&phase.report.latencies);
        self.outcomes.push(phase.report.outcome.to_string());
    }
    fn merge(&mut self, o: Totals) {
        self.processing.extend(o.processing);
        self.loop_cpu.extend(o.loop_cpu);
        self.observer += o.observer;
        self.decode += o.decode;
        self.decoded += o.decoded;
        self.latencies.extend(o.latencies);
        self.outcomes.extend(o.outcomes);
    }
    fn frames(&self) -> usize {
        self.processing.len()
    }
    fn decode_ms(&self) -> f64 {
        ms(self.decode) / self.decoded.max(1) as f64
    }
    fn observer_ms(&self) -> f64 {
        ms(self.observer) / self.frames().max(1) as f64
    }
    fn loop_cpu_ms(&self) -> f64 {
        ms(self.loop_cpu.iter().sum::<Duration>()) / self.loop_cpu.len().max(1) as f64
    }
    fn processing_mean_ms(&self) -> f64 {
        ms(self.processing.iter().sum::<Duration>()) / self.frames().max(1) as f64
    }
    /// What the loop spends per frame: decode (its own thread, but the same two cores),
    /// detect + recognise, and the observers.
    fn per_frame_ms(&self) -> f64 {
        self.decode_ms() + self.processing_mean_ms() + self.observer_ms()
    }
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

/// What a client thread counted.
#[derive(Default)]
struct Counts {
    events: AtomicU64,
    jpegs: AtomicU64,
    bytes: AtomicU64,
}

fn request(addr: SocketAddr, path: &str) -> std::io::Result<TcpStream> {
    let mut s = TcpStream::connect(addr)?;
    s.set_read_timeout(Some(Duration::from_millis(500)))?;
    write!(
        s,
        "GET {path} HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\n\r\n"
    )?;
    Ok(s)
}

/// The three clients' threads and what each counted.
struct Clients {
    threads: Vec<std::thread::JoinHandle<()>>,
    page: Arc<Counts>,
    mjpeg: Arc<Counts>,
    stuck: Arc<Counts>,
}

/// Starts the three clients; they run until `stop`.
fn clients(addr: SocketAddr, stop: &Arc<AtomicBool>) -> std::io::Result<Clients> {
    let page = Arc::new(Counts::default());
    let mjpeg = Arc::new(Counts::default());
    let stuck = Arc::new(Counts::default());
    let mut threads = Vec::new();

    // The page, part 1: its event stream.
    let (s, c) = (stop.clone(), page.clone());
    let events = request(addr, "/events?since=0")?;
    threads.push(std::thread::spawn(move || {
        let mut r = BufReader::new(events);
        let mut line = String::new();
        while !s.load(Ordering::SeqCst) {
            line.clear();
            match r.read_line(&mut line) {
                Ok(0) => break,
                Ok(n) => {
                    c.bytes.fetch_add(n as u64, Ordering::Relaxed);
                    if line.starts_with("data: ") {
                        c.events.fetch_add(1, Ordering::Relaxed);
                    }
                }
                Err(_) => continue,
            }
        }
    }));
    // The page, part 2: the newest picture, again and again.
    let (s, c) = (stop.clone(), page.clone());
    threads.push(std::thread::spawn(move || {
        let mut after = 0u64;
        let mut body = Vec::new();
        while !s.load(Ordering::SeqCst) {
            body.clear();
            let Ok(mut conn) = request(addr, &format!("/frame.jpg?after={after}")) else {
                std::thread::sleep(Duration::from_millis(100));
                continue;
            };
            let _ = conn.read_to_end(&mut body);
            let head = String::from_utf8_lossy(&body[..body.len().min(512)]).to_string();
            if head.starts_with("HTTP/1.1 200") {
                c.jpegs.fetch_add(1, Ordering::Relaxed);
                c.bytes.fetch_add(body.len() as u64, Ordering::Relaxed);
                if let Some(seq) = head
                    .lines()
                    .find_map(|l| l.strip_prefix("X-Seq: "))
                    .and_then(|v| v.trim().parse().ok())
                {
                    after = seq;
                }
            }
        }
    }));
    // An MJPEG reader at full speed.
    let (s, c) = (stop.clone(), mjpeg.clone());
    let mut stream = request(addr, "/stream.mjpg")?;
    threads.push(std::thread::spawn(move || {
        let mut buf = vec![0u8; 64 * 1024];
        let marker = b"--hopdroneframe";
        while !s.load(Ordering::SeqCst) {
            match stream.read(&mut buf) {
                Ok(0) => break,
                Ok(n) => {
                    c.bytes.fetch_add(n as u64, Ordering::Relaxed);
                    let parts = buf[..n]
                        .windows(marker.len())
                        .filter(|w| w == marker)
                        .count();
                    c.jpegs.fetch_add(parts as u64, Ordering::Relaxed);
                }
                Err(_) => continue,
            }
        }
    }));
    // A stuck browser: asks for the stream, then never reads. Its receive buffer is made tiny
    // before it connects, so the window it offers stays small and the server's writes to it
    // block within seconds instead of filling megabytes of kernel buffers first.
    let s = stop.clone();
    let mut stuck_conn = small_window_connect(addr)?;
    write!(
        stuck_conn,
        "GET /stream.mjpg HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\n\r\n"
    )?;
    threads.push(std::thread::spawn(move || {
        while !s.load(Ordering::SeqCst) {
            std::thread::sleep(Duration::from_millis(100));
        }
        drop(stuck_conn);
    }));
    Ok(Clients {
        threads,
        page,
        mjpeg,
        stuck,
    })
}

/// A TCP connection to an IPv4 `addr` whose receive buffer was set to 4 KiB before connecting.
#[cfg(target_os = "linux")]
fn small_window_connect(addr: SocketAddr) -> std::io::Result<TcpStream> {
    use std::os::fd::FromRawFd;
    let SocketAddr::V4(v4) = addr else {
        return TcpStream::connect(addr);
    };
    // SAFETY: plain socket calls on a descriptor this function owns until it is handed to
    // TcpStream (or closed on error); the sockaddr_in is fully initialised.
    unsafe {
        let fd = libc::socket(libc::AF_INET, libc::SOCK_STREAM | libc::SOCK_CLOEXEC, 0);
        if fd < 0 {
            return Err(std::io::Error::last_os_error());
        }
        let size: libc::c_int = 4096;
        libc::setsockopt(
            fd,
            libc::SOL_SOCKET,
            libc::SO_RCVBUF,
            &size as *const libc::c_int as *const libc::c_void,
            std::mem::size_of::<libc::c_int>() as libc::socklen_t,
        );
        let sa = libc::sockaddr_in {
            sin_family: libc::AF_INET as libc::sa_family_t,
            sin_port: v4.port().to_be(),
            sin_addr: libc::in_addr {
                s_addr: u32::from(*v4.ip()).to_be(),
            },
            sin_zero: [0; 8],
        };
        let r = libc::connect(
            fd,
            &sa as *const libc::sockaddr_in as *const libc::sockaddr,
            std::mem::size_of::<libc::sockaddr_in>() as libc::socklen_t,
        );
        if r < 0 {
            let e = std::io::Error::last_os_error();
            libc::close(fd);
            return Err(e);
        }
        Ok(TcpStream::from_raw_fd(fd))
    }
}

#[cfg(not(target_os = "linux"))]
fn small_window_connect(addr: SocketAddr) -> std::io::Result<TcpStream> {
    TcpStream::connect(addr)
}

/// Flies the course and the hover once, observed by `view` (or not).
fn round(
    mission: &Mission,
    fps: u32,
    hover_seconds: u64,
    mut view: Option<&mut ViewObserver>,
    totals: &mut Totals,
) -> anyhow::Result<()> {
    let flights = [
        (Scenario::builtin(), None),
        (hover_scenario(), Some(Duration::from_secs(hover_seconds))),
    ];
    for (scenario, limit) in flights {
        let mut timed = Timed {
            view: view.as_deref_mut(),
            processing: Vec::new(),
            observer: Duration::ZERO,
            loop_cpu: Vec::new(),
            last_cpu: None,
        };
        let phase = fly(mission, scenario, fps, limit, &mut timed)?;
        totals.add(&phase, timed);
    }
    Ok(())
}

/// The comparison `bench pilot --view` prints after the usual figures.
pub fn bench(
    addr: SocketAddr,
    mission: &Mission,
    fps: u32,
    hover_seconds: u64,
    rounds: u32,
) -> anyhow::Result<()> {
    let about = About::flight(
        "bench pilot",
        mission,
        &hopdrone::pilot::FlightConfig::default(),
        15,
    );
    let land = Arc::new(AtomicBool::new(false));
    let view = View::start(ViewConfig::at(addr), about, land)?;
    let mut observer = view.observer();
    let stop = Arc::new(AtomicBool::new(false));
    let Clients {
        threads,
        page,
        mjpeg,
        stuck,
    } = clients(view.addr(), &stop)?;
    println!(
        "--- with the view: {rounds} rounds of (course + {hover_seconds} s hover) without and with it; view on {} with a page, an MJPEG reader and a stuck client ---",
        view.addr()
    );
    let (mut without, mut with) = (Totals::default(), Totals::default());
    for r in 1..=rounds.max(1) {
        // Alternate which goes first, so that a load that rises or falls on the machine is
        // shared out (without, with, with, without, …).
        let order = if r % 2 == 1 {
            [false, true]
        } else {
            [true, false]
        };
        for viewed in order {
            let totals = if viewed { &mut with } else { &mut without };
            let mut one = Totals::default();
            round(
                mission,
                fps,
                hover_seconds,
                viewed.then_some(&mut observer),
                &mut one,
            )?;
            println!(
                "round {r} {}: loop CPU per frame {:.3} ms; wall clock {:.3} ms (decode {:.3} + detect and recognise {:.3} + observer {:.3}), {} frames",
                if viewed { "with the view   " } else { "without the view" },
                one.loop_cpu_ms(),
                one.per_frame_ms(),
                one.decode_ms(),
                one.processing_mean_ms(),
                one.observer_ms(),
                one.frames()
            );
            totals.merge(one);
        }
    }
    stop.store(true, Ordering::SeqCst);
    let stats = view.stats();
    drop(observer);
    drop(view);
    for t in threads {
        let _ = t.join();
    }

    let row = |name: &str, a: String, b: String| println!("{name:<36}{a:>16}{b:>20}");
    row("", "without view".into(), "with view".into());
    row(
        "frames processed",
        without.frames().to_string(),
        with.frames().to_string(),
    );
    let mean = |name: &str, f: fn(&Totals) -> f64| {
        row(
            name,
            format!("{:.3} ms", f(&without)),
            format!("{:.3} ms", f(&with)),
        )
    };
    let quantiles = |name: &str, f: fn(&Totals) -> &[Duration], digits: usize| {
        let q = |t: &Totals| match median_p95(f(t)) {
            Some((m, p)) => format!("{:.digits$}, {:.digits$} ms", ms(m), ms(p)),
            None => "—".into(),
        };
        row(name, q(&without), q(&with))
    };
    mean("decode per frame (mean)", Totals::decode_ms);
    mean("detect + recognise (mean)", Totals::processing_mean_ms);
    quantiles("detect + recognise (median, p95)", |t| &t.processing, 3);
    mean("observer per frame (mean)", Totals::observer_ms);
    mean("wall clock per frame (sum of means)", Totals::per_frame_ms);
    mean("loop thread CPU per frame (mean)", Totals::loop_cpu_ms);
    quantiles("loop thread CPU (median, p95)", |t| &t.loop_cpu, 3);
    quantiles("frame-to-command latency (med, p95)", |t| &t.latencies, 1);
    println!("outcomes without the view: {}", without.outcomes.join(", "));
    println!("outcomes with the view:    {}", with.outcomes.join(", "));
    let wall = (with.per_frame_ms() / without.per_frame_ms() - 1.0) * 100.0;
    let growth = (with.loop_cpu_ms() / without.loop_cpu_ms() - 1.0) * 100.0;
    println!(
        "view: {} JPEGs encoded ({:.2} ms each, {} frames left while the encoder was busy), {} JPEGs and {} events sent, {} messages dropped",
        stats.jpegs_encoded, stats.encode_ms, stats.frames_busy, stats.jpegs_sent, stats.events_sent, stats.dropped
    );
    let (page_jpegs, mjpeg_parts) = (
        page.jpegs.load(Ordering::Relaxed),
        mjpeg.jpegs.load(Ordering::Relaxed),
    );
    println!(
        "clients: page {} events and {page_jpegs} JPEGs; MJPEG reader {mjpeg_parts} parts ({:.1} MB); stuck client read {} bytes while the server wrote {} JPEGs into its socket (kernel buffers; once full, that client's own thread waits in write, holding nothing the pilot needs)",
        page.events.load(Ordering::Relaxed),
        mjpeg.bytes.load(Ordering::Relaxed) as f64 / 1e6,
        stuck.bytes.load(Ordering::Relaxed),
        stats.jpegs_sent.saturating_sub(page_jpegs + mjpeg_parts),
    );
    println!(
        "pilot per-frame time with the view: {growth:+.1} % of the loop thread's CPU per frame ({}: the limit is +5 %); wall clock {wall:+.1} % (other load on the machine moves it by more than that from round to round)",
        if growth <= 5.0 { "within" } else { "OVER" }
    );
    Ok(())
}

//! The view's HTTP/1.1 server: small, and bounded in everything a client controls.
//!
//! With `--view 0.0.0.0:8080` anyone on the network can connect before any token is checked, so
//! nothing a client sends may grow the process or hold it: the pilot shares its memory, and the
//! OOM killer ends a flight without a landing. One thread (`view-http`) accepts connections and
//! reads every request head into a buffer of at most [`HEAD_MAX`] + [`BODY_MAX`] bytes, with
//! `poll(2)` over all of them: a connection that has not finished sending costs a few hundred
//! bytes and no thread, and at most [`WAITING_MAX`] of them wait at once (a new one pushes out the
//! oldest). Only a complete, well-formed request gets a thread of its own, at most `max_clients`
//! at once; it answers, then hands a kept-alive connection back to wait for its next request.
//!
//! What is over a limit is answered (431, 413, 411, 408, 400, 505, or 503 when full) and closed,
//! before anything grows with it. Every write has a deadline ([`WRITE_TIMEOUT`]), so a client
//! that stops reading frees its thread, streams included.
//!
//! The view needs little of HTTP: `GET`/`HEAD`/`POST` with a query string, a handful of headers,
//! bodies of a few bytes at most, fixed-length answers and two streams that run until the
//! connection closes. docs/view.md, "The server", says why this is not tiny_http or hyper.

use std::io::{self, Read, Write};
use std::net::{Shutdown, TcpListener, TcpStream};
use std::os::fd::AsRawFd;
use std::os::unix::net::UnixStream;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{mpsc, Arc};
use std::time::{Duration, Instant};

/// Request line and headers together, bytes.
pub(crate) const HEAD_MAX: usize = 8 * 1024;
/// Header fields in one request.
pub(crate) const HEADERS_MAX: usize = 64;
/// A request's body, bytes (the view's one `POST` needs none).
pub(crate) const BODY_MAX: usize = 1024;
/// Connections still sending a request (or kept alive between requests) at once.
pub(crate) const WAITING_MAX: usize = 128;
/// A request's head must be complete this long after the connection opened (or after the first
/// byte of a kept-alive connection's next request): total, not per read, so one byte a second
/// does not keep a connection.
pub(crate) const HEAD_TIMEOUT: Duration = Duration::from_secs(5);
/// A kept-alive connection waits this long for its next request.
pub(crate) const IDLE_TIMEOUT: Duration = Duration::from_secs(15);
/// One answer, or one part of a stream, must be written within this.
pub(crate) const WRITE_TIMEOUT: Duration = Duration::from_secs(10);
/// After a refusal the rest of what the client sends is read and dropped, for at most this long
/// and this many bytes, so that it sees the answer rather than a reset.
const LINGER: Duration = Duration::from_secs(1);
const LINGER_BYTES: usize = 256 * 1024;
/// The most a waiting connection buffers: a request's head and body.
const BUF_MAX: usize = HEAD_MAX + BODY_MAX;
/// New connections taken per turn of the loop, so that a flood of them does not starve the
/// ones already waiting.
const ACCEPTS_PER_TURN: usize = 64;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Method {
    Get,
    Head,
    Post,
    Other,
}

/// A request whose head was read whole and whose body (if any) was within [`BODY_MAX`] and
/// has been read and dropped.
#[derive(Debug)]
pub(crate) struct Request {
    pub method: Method,
    /// As sent (origin form: path and query, not percent-decoded).
    pub target: String,
    headers: Vec<(String, String)>,
    keep_alive: bool,
}

impl Request {
    /// The first header of that name (names compare without case).
    pub fn header(&self, name: &str) -> Option<&str> {
        self.headers
            .iter()
            .find(|(n, _)| n.eq_ignore_ascii_case(name))
            .map(|(_, v)| v.as_str())
    }
}

/// Why a request is not served, as the status and a line for people.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Refusal {
    pub status: u16,
    pub why: &'static str,
}

const fn refusal(status: u16, why: &'static str) -> Refusal {
    Refusal { status, why }
}

const MALFORMED: Refusal = refusal(400, "malformed request\n");
const HEAD_TOO_LARGE: Refusal = refusal(
    431,
    "request header too large: at most 8 KiB and 64 fields\n",
);
pub(crate) const BUSY: Refusal = refusal(
    503,
    "too many clients of this view at once; close a tab and reload\n",
);

/// Where reading a request's head has got to, kept between reads so that each byte is looked at
/// once however slowly it comes.
#[derive(Debug, Default)]
struct Scan {
    at: usize,
    line_start: usize,
    lines: usize,
    /// Where the head ends (after its empty line), once found.
    end: Option<usize>,
}

#[derive(Debug)]
enum Parsed {
    /// More bytes are needed. `expects_continue`: the head is complete and asks for
    /// `100 Continue` before it sends its body.
    More {
        expects_continue: bool,
    },
    /// A request and the bytes it took (head and body).
    Done(Request, usize),
    Refused(Refusal),
}

/// Reads what of a request is in `buf` (which starts at the request line).
fn examine(buf: &[u8], scan: &mut Scan) -> Parsed {
    // A method starts with a letter: what does not (a TLS hello to an http:// port) is refused
    // at once rather than at the deadline.
    if buf.first().is_some_and(|b| !b.is_ascii_alphabetic()) {
        return Parsed::Refused(MALFORMED);
    }
    if scan.end.is_none() {
        let upto = buf.len().min(HEAD_MAX);
        while scan.at < upto {
            let i = scan.at;
            scan.at += 1;
            if buf[i] != b'\n' {
                continue;
            }
            let line = &buf[scan.line_start..i];
            if line.is_empty() || line == b"\r" {
                scan.end = Some(i + 1);
                break;
            }
            scan.lines += 1;
            scan.line_start = i + 1;
            // The request line and HEADERS_MAX fields.
            if scan.lines > HEADERS_MAX + 1 {
                return Parsed::Refused(HEAD_TOO_LARGE);
            }
        }
        if scan.end.is_none() {
            return if buf.len() >= HEAD_MAX {
                Parsed::Refused(HEAD_TOO_LARGE)
            } else {
                Parsed::More {
                    expects_continue: false,
                }
            };
        }
    }
    let end = scan.end.unwrap_or(0);
    let (req, body, expects_continue) = match parse_head(&buf[..end]) {
        Ok(r) => r,
        Err(r) => return Parsed::Refused(r),
    };
    if body > BODY_MAX {
        return Parsed::Refused(refusal(413, "request body too large: at most 1 KiB\n"));
    }
    if buf.len() < end + body {
        return Parsed::More { expects_continue };
    }
    Parsed::Done(req, end + body)
}

/// A token (RFC 9110 §5.6.2): method and header names.
fn is_token(s: &str) -> bool {
    !s.is_empty()
        && s.bytes()
            .all(|b| b.is_ascii_alphanumeric() || b"!#$%&'*+-.^_`|~".contains(&b))
}

/// The request line and fields of a complete head (its final empty line included): the
/// request, the body's length, and whether it waits for `100 Continue`.
fn parse_head(head: &[u8]) -> Result<(Request, usize, bool), Refusal> {
    let text = std::str::from_utf8(head).map_err(|_| MALFORMED)?;
    let mut lines = text.split('\n').map(|l| l.strip_suffix('\r').unwrap_or(l));
    let first = lines.next().unwrap_or("");
    let mut parts = first.split(' ');
    let (Some(method), Some(target), Some(version), None) =
        (parts.next(), parts.next(), parts.next(), parts.next())
    else {
        return Err(MALFORMED);
    };
    if !is_token(method) || target.is_empty() || !target.bytes().all(|b| b.is_ascii_graphic()) {
        return Err(MALFORMED);
    }
    let keep_alive = match version {
        "HTTP/1.1" => true,
        "HTTP/1.0" => false,
        v if v.len() == 8
            && v.starts_with("HTTP/")
            && v.as_bytes()[5].is_ascii_digit()
            && v.as_bytes()[6] == b'.'
            && v.as_bytes()[7].is_ascii_digit() =>
        {
            return Err(refusal(505, "this view speaks HTTP/1.1 only\n"));
        }
        _ => return Err(MALFORMED),
    };
    let mut headers = Vec::new();
    for line in lines.filter(|l| !l.is_empty()) {
        // Folded continuation lines are obsolete and a classic way to smuggle a header.
        if line.starts_with([' ', '\t']) {
            return Err(MALFORMED);
        }
        let (name, value) = line.split_once(':').ok_or(MALFORMED)?;
        let value = value.trim_matches([' ', '\t']);
        if !is_token(name) || value.bytes().any(|b| b.is_ascii_control() && b != b'\t') {
            return Err(MALFORMED);
        }
        headers.push((name.to_string(), value.to_string()));
    }
    if headers.len() > HEADERS_MAX {
        return Err(HEAD_TOO_LARGE);
    }
    let named = |n: &'static str| {
        headers
            .iter()
            .filter(move |(k, _)| k.eq_ignore_ascii_case(n))
            .map(|(_, v)| v.as_str())
    };
    if named("Host").count() > 1 {
        return Err(MALFORMED);
    }
    if named("Transfer-Encoding").next().is_some() {
        return Err(refusal(
            411,
            "send a Content-Length: this view takes no chunked bodies\n",
        ));
    }
    let mut body = None;
    for v in named("Content-Length") {
        let n = (!v.is_empty() && v.len() <= 18 && v.bytes().all(|b| b.is_ascii_digit()))
            .then(|| v.parse::<usize>().ok())
            .flatten()
            .ok_or(MALFORMED)?;
        if body.is_some_and(|b| b != n) {
            return Err(MALFORMED);
        }
        body = Some(n);
    }
    let body = body.unwrap_or(0);
    let closes =
        named("Connection").any(|v| v.split(',').any(|t| t.trim().eq_ignore_ascii_case("close")));
    let expects_continue =
        body > 0 && named("Expect").any(|v| v.eq_ignore_ascii_case("100-continue"));
    let method = match method {
        "GET" => Method::Get,
        "HEAD" => Method::Head,
        "POST" => Method::Post,
        _ => Method::Other,
    };
    Ok((
        Request {
            method,
            target: target.to_string(),
            headers,
            keep_alive: keep_alive && !closes,
        },
        body,
        expects_continue,
    ))
}

fn reason(status: u16) -> &'static str {
    match status {
        100 => "Continue",
        200 => "OK",
        202 => "Accepted",
        204 => "No Content",
        400 => "Bad Request",
        401 => "Unauthorized",
        403 => "Forbidden",
        404 => "Not Found",
        405 => "Method Not Allowed",
        408 => "Request Timeout",
        411 => "Length Required",
        413 => "Content Too Large",
        421 => "Misdirected Request",
        431 => "Request Header Fields Too Large",
        503 => "Service Unavailable",
        505 => "HTTP Version Not Supported",
        _ => "",
    }
}

/// A whole answer with a fixed body: status line, headers, `Content-Length`, body.
fn answer(
    status: u16,
    headers: &[(&str, &str)],
    body: &[u8],
    keep_alive: bool,
    with_body: bool,
) -> Vec<u8> {
    let mut out = Vec::with_capacity(256 + body.len());
    let _ = write!(out, "HTTP/1.1 {status} {}\r\n", reason(status));
    for (n, v) in headers {
        let _ = write!(out, "{n}: {v}\r\n");
    }
    if status != 204 {
        let _ = write!(out, "Content-Length: {}\r\n", body.len());
    }
    let connection = if keep_alive { "keep-alive" } else { "close" };
    let _ = write!(out, "Connection: {connection}\r\n\r\n");
    if with_body && status != 204 {
        out.extend_from_slice(body);
    }
    out
}

/// A refusal as an answer; the connection closes after it.
fn refusal_answer(r: Refusal) -> Vec<u8> {
    answer(
        r.status,
        &[
            ("Content-Type", "text/plain; charset=utf-8"),
            ("Cache-Control", "no-store"),
        ],
        r.why.as_bytes(),
        false,
        true,
    )
}

/// Writes all of `buf` by `deadline`, however slowly the client reads (a write timeout alone
/// restarts with every byte the client takes).
pub(crate) fn write_by(
    stream: &mut TcpStream,
    mut buf: &[u8],
    deadline: Instant,
) -> io::Result<()> {
    while !buf.is_empty() {
        let left = deadline.saturating_duration_since(Instant::now());
        if left.is_zero() {
            return Err(io::ErrorKind::TimedOut.into());
        }
        stream.set_write_timeout(Some(left))?;
        match stream.write(buf) {
            Ok(0) => return Err(io::ErrorKind::WriteZero.into()),
            Ok(n) => buf = &buf[n..],
            Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
            Err(e) if e.kind() == io::ErrorKind::WouldBlock => {
                return Err(io::ErrorKind::TimedOut.into())
            }
            Err(e) => return Err(e),
        }
    }
    Ok(())
}

/// A connection while its request is being answered, on the request's own thread.
pub(crate) struct Conn {
    stream: TcpStream,
    /// What the client sent after this request (its next one, pipelined).
    leftover: Vec<u8>,
    keep_alive: bool,
    head_only: bool,
    /// Answered whole on a kept-alive connection: it may wait for another request.
    reusable: bool,
}

impl Conn {
    /// A whole answer with a fixed body (left out for `HEAD`).
    pub fn respond(
        &mut self,
        status: u16,
        headers: &[(&str, &str)],
        body: &[u8],
    ) -> io::Result<()> {
        let out = answer(status, headers, body, self.keep_alive, !self.head_only);
        let r = write_by(&mut self.stream, &out, Instant::now() + WRITE_TIMEOUT);
        self.reusable = r.is_ok() && self.keep_alive;
        r
    }

    /// Starts an answer whose body runs until the connection closes; [`Conn::send`] writes it.
    pub fn start_stream(&mut self, content_type: &str, first: &str) -> io::Result<()> {
        self.reusable = false;
        let head = format!(
            "HTTP/1.1 200 OK\r\nContent-Type: {content_type}\r\nCache-Control: no-store\r\nConnection: close\r\nX-Accel-Buffering: no\r\n\r\n{first}"
        );
        self.send(head.as_bytes())
    }

    /// Writes part of a stream, within [`WRITE_TIMEOUT`].
    pub fn send(&mut self, bytes: &[u8]) -> io::Result<()> {
        write_by(&mut self.stream, bytes, Instant::now() + WRITE_TIMEOUT)
    }
}

/// A kept-alive connection and what its client has sent after the request just answered.
type Kept = (TcpStream, Vec<u8>);

/// What a request's thread hands back: a kept-alive connection to wait on again.
struct Back {
    tx: mpsc::Sender<Kept>,
    /// One byte here wakes the loop from `poll`.
    wake: UnixStream,
    /// The other end, held so that a late hand-back after the loop has ended never writes to a
    /// socket without a reader (EPIPE, and SIGPIPE where its default action is restored).
    _reader: UnixStream,
}

impl Back {
    fn give(&self, conn: Conn) {
        if self.tx.send((conn.stream, conn.leftover)).is_ok() {
            let _ = (&self.wake).write(&[1]);
        }
    }
}

/// Counts a running request thread; the count drops when the thread ends.
struct Slot(Arc<AtomicUsize>);

impl Drop for Slot {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::SeqCst);
    }
}

/// A connection the loop waits on: for its request, or, after a refusal, for it to go.
struct Waiting {
    stream: TcpStream,
    buf: Vec<u8>,
    scan: Scan,
    /// When it began to wait (the oldest is pushed out first).
    since: Instant,
    deadline: Instant,
    /// Kept alive, and nothing of its next request has come.
    idle: bool,
    continued: bool,
    /// Refused: bytes still to read and drop before closing.
    closing: Option<usize>,
}

enum Next {
    Wait,
    Close,
    Serve(Request, usize),
}

impl Waiting {
    /// A new connection (`kept: false`), or one kept alive after an answer with what it had
    /// sent since.
    fn new(stream: TcpStream, buf: Vec<u8>, kept: bool, now: Instant) -> Waiting {
        let idle = kept && buf.is_empty();
        let mut w = Waiting {
            stream,
            buf,
            scan: Scan::default(),
            since: now,
            deadline: now + if idle { IDLE_TIMEOUT } else { HEAD_TIMEOUT },
            idle,
            continued: false,
            closing: None,
        };
        w.trim_start();
        w
    }

    /// Empty lines before a request line are ignored (RFC 9112 §2.2).
    fn trim_start(&mut self) {
        if self.scan.at == 0 {
            let n = self
                .buf
                .iter()
                .take_while(|b| **b == b'\r' || **b == b'\n')
                .count();
            self.buf.drain(..n);
        }
    }

    /// Answers `r` (best effort: the socket does not block) and starts closing.
    fn refuse(&mut self, r: Refusal, now: Instant) {
        let _ = self.stream.write(&refusal_answer(r));
        let _ = self.stream.shutdown(Shutdown::Write);
        self.buf = Vec::new();
        self.closing = Some(LINGER_BYTES);
        self.deadline = now + LINGER;
    }

    fn readable(&mut self, scratch: &mut [u8], now: Instant) -> Next {
        if let Some(left) = self.closing.as_mut() {
            let take = scratch.len().min(*left);
            return match self.stream.read(&mut scratch[..take]) {
                Ok(0) => Next::Close,
                Ok(n) if n >= *left => Next::Close,
                Ok(n) => {
                    *left -= n;
                    Next::Wait
                }
                Err(e) if would_block(&e) => Next::Wait,
                Err(_) => Next::Close,
            };
        }
        let room = (BUF_MAX - self.buf.len()).min(scratch.len());
        let n = match self.stream.read(&mut scratch[..room]) {
            Ok(0) => return Next::Close,
            Ok(n) => n,
            Err(e) if would_block(&e) => return Next::Wait,
            Err(_) => return Next::Close,
        };
        // Grown by doubling, but never past BUF_MAX (a plain `extend` would double to 16 KiB).
        let need = self.buf.len() + n;
        if need > self.buf.capacity() {
            let target = (self.buf.capacity() * 2).max(need).clamp(512, BUF_MAX);
            self.buf
                .reserve_exact(target.saturating_sub(self.buf.len()));
        }
        self.buf.extend_from_slice(&scratch[..n]);
        self.trim_start();
        if self.buf.is_empty() {
            return Next::Wait;
        }
        if self.idle {
            self.idle = false;
            self.deadline = self.deadline.min(now + HEAD_TIMEOUT);
        }
        self.decide(now)
    }

    fn decide(&mut self, now: Instant) -> Next {
        if self.buf.is_empty() {
            return Next::Wait;
        }
        match examine(&self.buf, &mut self.scan) {
            Parsed::More { expects_continue } => {
                if expects_continue && !self.continued {
                    self.continued = true;
                    let _ = self.stream.write(b"HTTP/1.1 100 Continue\r\n\r\n");
                }
                Next::Wait
            }
            Parsed::Done(req, len) => Next::Serve(req, len),
            Parsed::Refused(r) => {
                self.refuse(r, now);
                Next::Wait
            }
        }
    }

    /// Its deadline passed: `false` closes it now.
    fn expired(&mut self, now: Instant) -> bool {
        if self.closing.is_some() || self.idle {
            return false;
        }
        self.refuse(refusal(408, "request not received in time\n"), now);
        true
    }
}

fn would_block(e: &io::Error) -> bool {
    matches!(
        e.kind(),
        io::ErrorKind::WouldBlock | io::ErrorKind::Interrupted
    )
}

/// Waits for any of `fds` to be ready, at most `timeout`.
fn poll(fds: &mut [libc::pollfd], timeout: Duration) -> io::Result<()> {
    let ms = timeout.as_micros().div_ceil(1000).min(i32::MAX as u128) as libc::c_int;
    // SAFETY: `fds` is a valid, exclusively borrowed array of `fds.len()` pollfd structs for the
    // duration of the call, which only writes their `revents`.
    let r = unsafe { libc::poll(fds.as_mut_ptr(), fds.len() as libc::nfds_t, ms) };
    if r < 0 {
        let e = io::Error::last_os_error();
        if e.kind() != io::ErrorKind::Interrupted {
            return Err(e);
        }
    }
    Ok(())
}

fn pollfd(fd: libc::c_int) -> libc::pollfd {
    libc::pollfd {
        fd,
        events: libc::POLLIN,
        revents: 0,
    }
}

/// Serves `listener` until `stop`: `handle` answers each request on a thread of its own, at
/// most `max_clients` at once.
pub(crate) fn serve<H>(listener: TcpListener, stop: &AtomicBool, max_clients: usize, handle: H)
where
    H: Fn(&mut Conn, &Request) + Send + Sync + 'static,
{
    let setup = || -> io::Result<(UnixStream, Arc<Back>, mpsc::Receiver<Kept>)> {
        listener.set_nonblocking(true)?;
        let (wake_rx, wake_tx) = UnixStream::pair()?;
        wake_rx.set_nonblocking(true)?;
        wake_tx.set_nonblocking(true)?;
        let (tx, rx) = mpsc::channel();
        let back = Back {
            tx,
            wake: wake_tx,
            _reader: wake_rx.try_clone()?,
        };
        Ok((wake_rx, Arc::new(back), rx))
    };
    let (wake_rx, back, returned) = match setup() {
        Ok(s) => s,
        Err(e) => {
            tracing::error!("view: cannot serve: {e}");
            return;
        }
    };
    let handle = Arc::new(handle);
    let active = Arc::new(AtomicUsize::new(0));
    let mut waiting: Vec<Waiting> = Vec::new();
    let mut scratch = vec![0u8; 64 * 1024];
    let mut fds: Vec<libc::pollfd> = Vec::new();
    let mut accept_after: Option<Instant> = None;

    let dispatch = |w: Waiting, req: Request, len: usize, waiting: &mut Vec<Waiting>, now| {
        let Waiting {
            stream, mut buf, ..
        } = w;
        let leftover = buf.split_off(len);
        if active.fetch_add(1, Ordering::SeqCst) >= max_clients {
            active.fetch_sub(1, Ordering::SeqCst);
            let mut w = Waiting::new(stream, Vec::new(), false, now);
            w.refuse(BUSY, now);
            waiting.push(w);
            return;
        }
        let slot = Slot(active.clone());
        if stream.set_nonblocking(false).is_err() {
            return;
        }
        let mut conn = Conn {
            stream,
            leftover,
            keep_alive: req.keep_alive,
            head_only: req.method == Method::Head,
            reusable: false,
        };
        let (handle, back) = (handle.clone(), back.clone());
        let spawned = std::thread::Builder::new()
            .name("view-client".into())
            .spawn(move || {
                let _slot = slot;
                handle(&mut conn, &req);
                if conn.reusable {
                    back.give(conn);
                }
            });
        if let Err(e) = spawned {
            tracing::warn!("view: cannot start a client thread: {e}");
        }
    };

    while !stop.load(Ordering::SeqCst) {
        let now = Instant::now();
        let accepting = accept_after.is_none_or(|t| now >= t);
        fds.clear();
        fds.push(pollfd(wake_rx.as_raw_fd()));
        fds.push(pollfd(if accepting { listener.as_raw_fd() } else { -1 }));
        fds.extend(waiting.iter().map(|w| pollfd(w.stream.as_raw_fd())));
        let mut timeout = Duration::from_millis(200);
        if let Some(d) = waiting.iter().map(|w| w.deadline).min() {
            timeout = timeout.min(d.saturating_duration_since(now));
        }
        if let Err(e) = poll(&mut fds, timeout) {
            tracing::warn!("view: poll: {e}");
            std::thread::sleep(Duration::from_millis(50));
            continue;
        }
        let now = Instant::now();

        // Requests' threads hand back kept-alive connections.
        if fds[0].revents != 0 {
            while matches!((&wake_rx).read(&mut scratch), Ok(n) if n > 0) {}
        }
        let listener_ready = fds[1].revents != 0;
        let ready: Vec<bool> = fds[2..].iter().map(|f| f.revents != 0).collect();

        let mut kept = Vec::with_capacity(waiting.len());
        for (mut w, ready) in std::mem::take(&mut waiting).into_iter().zip(ready) {
            let next = if ready {
                w.readable(&mut scratch, now)
            } else {
                Next::Wait
            };
            match next {
                Next::Wait if now >= w.deadline => {
                    if w.expired(now) {
                        kept.push(w);
                    }
                }
                Next::Wait => kept.push(w),
                Next::Close => {}
                Next::Serve(req, len) => dispatch(w, req, len, &mut kept, now),
            }
        }
        waiting = kept;

        for (stream, leftover) in returned.try_iter() {
            if stream.set_nonblocking(true).is_err() {
                continue;
            }
            let mut w = Waiting::new(stream, leftover, true, now);
            make_room(&mut waiting);
            match w.decide(now) {
                Next::Wait => waiting.push(w),
                Next::Close => {}
                Next::Serve(req, len) => dispatch(w, req, len, &mut waiting, now),
            }
        }

        if listener_ready {
            for _ in 0..ACCEPTS_PER_TURN {
                match listener.accept() {
                    Ok((stream, _)) => {
                        if stream.set_nonblocking(true).is_err() {
                            continue;
                        }
                        let _ = stream.set_nodelay(true);
                        make_room(&mut waiting);
                        waiting.push(Waiting::new(stream, Vec::new(), false, now));
                    }
                    Err(e) if would_block(&e) => break,
                    Err(e) if e.kind() == io::ErrorKind::ConnectionAborted => {}
                    Err(e) => {
                        // Out of file descriptors (EMFILE) or memory: wait for some to close
                        // rather than spin on a listener that stays ready.
                        tracing::warn!("view: cannot accept a connection: {e}");
                        accept_after = Some(now + Duration::from_millis(100));
                        break;
                    }
                }
            }
        }
    }
}

/// Keeps the waiting connections under [`WAITING_MAX`] for one more: the first to go is one
/// being closed, then the one kept alive longest, then the one waiting longest (answered 503).
fn make_room(waiting: &mut Vec<Waiting>) {
    if waiting.len() < WAITING_MAX {
        return;
    }
    let rank = |w: &Waiting| (w.closing.is_none(), !w.idle, w.since);
    let Some(i) = (0..waiting.len()).min_by_key(|&i| rank(&waiting[i])) else {
        return;
    };
    let mut w = waiting.swap_remove(i);
    if w.closing.is_none() && !w.idle {
        let _ = w.stream.write(&refusal_answer(BUSY));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn parse(bytes: &[u8]) -> Parsed {
        examine(bytes, &mut Scan::default())
    }

    fn refused(bytes: &[u8]) -> u16 {
        match parse(bytes) {
            Parsed::Refused(r) => r.status,
            other => panic!("not refused: {other:?}"),
        }
    }

    #[test]
    fn a_request_is_read_with_its_headers_and_body() {
        let req = b"POST /api/land?x=1 HTTP/1.1\r\nHost: 127.0.0.1:8080\r\nOrigin:http://a\r\nX-Pad:  v \t\r\nContent-Length: 3\r\n\r\nabcGET";
        let Parsed::Done(r, len) = parse(req) else {
            panic!("a whole request");
        };
        assert_eq!(len, req.len() - 3, "the next request's bytes are left");
        assert_eq!(r.method, Method::Post);
        assert_eq!(r.target, "/api/land?x=1");
        assert_eq!(r.header("host"), Some("127.0.0.1:8080"));
        assert_eq!(r.header("ORIGIN"), Some("http://a"));
        assert_eq!(r.header("X-Pad"), Some("v"));
        assert_eq!(r.header("Authorization"), None);
        assert!(r.keep_alive);
        // Bare line feeds are read as line ends too; HTTP/1.0 and `Connection: close` close.
        let Parsed::Done(r, _) = parse(b"HEAD / HTTP/1.0\nHost: x\n\n") else {
            panic!("a whole request");
        };
        assert_eq!((r.method, r.keep_alive), (Method::Head, false));
        let Parsed::Done(r, _) = parse(b"GET / HTTP/1.1\r\nConnection: keep-alive, Close\r\n\r\n")
        else {
            panic!("a whole request");
        };
        assert!(!r.keep_alive);
    }

    #[test]
    fn a_request_read_byte_by_byte_is_the_same_request() {
        let req = b"GET /events?since=3 HTTP/1.1\r\nHost: localhost\r\nLast-Event-ID: 7\r\n\r\n";
        let mut scan = Scan::default();
        let mut done = 0;
        for n in 1..=req.len() {
            match examine(&req[..n], &mut scan) {
                Parsed::More { .. } => assert!(n < req.len()),
                Parsed::Done(r, len) => {
                    assert_eq!((n, len), (req.len(), req.len()));
                    assert_eq!(r.header("last-event-id"), Some("7"));
                    done += 1;
                }
                Parsed::Refused(r) => panic!("{r:?} at {n}"),
            }
        }
        assert_eq!(done, 1);
    }

    #[test]
    fn what_is_over_a_limit_or_malformed_is_refused_with_its_status() {
        let many: String = (0..65).map(|i| format!("X-{i}: v\r\n")).collect();
        let cases: Vec<(Vec<u8>, u16)> = vec![
            (format!("GET / HTTP/1.1\r\n{many}\r\n").into_bytes(), 431),
            // Too many fields is said before the head ends.
            (format!("GET / HTTP/1.1\r\n{many}").into_bytes(), 431),
            (
                format!("GET / HTTP/1.1\r\nX: {}", "a".repeat(HEAD_MAX)).into_bytes(),
                431,
            ),
            (
                b"POST / HTTP/1.1\r\nContent-Length: 1025\r\n\r\n".to_vec(),
                413,
            ),
            (
                b"POST / HTTP/1.1\r\nContent-Length: 99999999999999999999\r\n\r\n".to_vec(),
                400,
            ),
            (
                b"POST / HTTP/1.1\r\nContent-Length: -1\r\n\r\n".to_vec(),
                400,
            ),
            (
                b"POST / HTTP/1.1\r\nContent-Length: 1\r\nContent-Length: 2\r\n\r\n".to_vec(),
                400,
            ),
            (
                b"POST / HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n".to_vec(),
                411,
            ),
            (b"GET /\r\n\r\n".to_vec(), 400),
            (b"GET  / HTTP/1.1\r\n\r\n".to_vec(), 400),
            (b"GET / HTTP/1.1 x\r\n\r\n".to_vec(), 400),
            (b"G(T / HTTP/1.1\r\n\r\n".to_vec(), 400),
            (b"GET /\x01 HTTP/1.1\r\n\r\n".to_vec(), 400),
            (b"GET / HTTP/1.1\r\nX\xff: 1\r\n\r\n".to_vec(), 400),
            (b"GET / HTTP/1.1\r\nNo colon\r\n\r\n".to_vec(), 400),
            (b"GET / HTTP/1.1\r\nX: 1\r\n 2\r\n\r\n".to_vec(), 400),
            (b"GET / HTTP/1.1\r\nX: a\x00b\r\n\r\n".to_vec(), 400),
            (
                b"GET / HTTP/1.1\r\nHost: a\r\nhost: b\r\n\r\n".to_vec(),
                400,
            ),
            (b"GET / HTTP/2.0\r\n\r\n".to_vec(), 505),
            (b"GET / HTTPS/1.1\r\n\r\n".to_vec(), 400),
        ];
        let mut checked = 0;
        for (bytes, want) in &cases {
            assert_eq!(
                refused(bytes),
                *want,
                "{}",
                String::from_utf8_lossy(&bytes[..bytes.len().min(80)])
            );
            checked += 1;
        }
        assert_eq!(checked, cases.len());
        // At the limits exactly: 64 fields, an 8 KiB head, a 1 KiB body.
        let sixty_four: String = (0..64).map(|i| format!("X-{i}: v\r\n")).collect();
        let full = format!("GET / HTTP/1.1\r\n{sixty_four}\r\n");
        assert!(matches!(parse(full.as_bytes()), Parsed::Done(..)));
        let start = "GET / HTTP/1.1\r\nX: ";
        let pad = "a".repeat(HEAD_MAX - start.len() - 4);
        let exact = format!("{start}{pad}\r\n\r\n");
        assert_eq!(exact.len(), HEAD_MAX);
        assert!(matches!(parse(exact.as_bytes()), Parsed::Done(..)));
        let body = format!(
            "POST / HTTP/1.1\r\nContent-Length: 1024\r\n\r\n{}",
            "b".repeat(1024)
        );
        assert!(matches!(parse(body.as_bytes()), Parsed::Done(_, n) if n == body.len()));
    }

    #[test]
    fn a_body_still_coming_waits_and_may_be_asked_to_continue() {
        let head =
            b"POST /api/land HTTP/1.1\r\nContent-Length: 4\r\nExpect: 100-continue\r\n\r\nab";
        assert!(matches!(
            parse(head),
            Parsed::More {
                expects_continue: true
            }
        ));
        assert!(matches!(
            parse(b"GET / HTTP/1.1\r\nHost: a"),
            Parsed::More { .. }
        ));
    }

    #[test]
    fn an_answer_says_its_length_and_whether_it_closes() {
        let a = answer(200, &[("Content-Type", "text/plain")], b"hi", true, true);
        assert_eq!(
            a,
            b"HTTP/1.1 200 OK\r\nContent-Type: text/plain\r\nContent-Length: 2\r\nConnection: keep-alive\r\n\r\nhi"
        );
        let h = answer(200, &[], b"hi", false, false);
        assert_eq!(
            h,
            b"HTTP/1.1 200 OK\r\nContent-Length: 2\r\nConnection: close\r\n\r\n"
        );
        let e = answer(204, &[], b"", true, true);
        assert_eq!(
            e,
            b"HTTP/1.1 204 No Content\r\nConnection: keep-alive\r\n\r\n"
        );
    }

    #[test]
    fn a_write_to_a_client_that_does_not_read_gives_up_by_its_deadline() {
        let listener = TcpListener::bind("127.0.0.1:0").unwrap();
        let client = TcpStream::connect(listener.local_addr().unwrap()).unwrap();
        let (mut server, _) = listener.accept().unwrap();
        let t = Instant::now();
        // Far more than the socket buffers hold, to a client that never reads.
        let big = vec![0u8; 64 << 20];
        let r = write_by(&mut server, &big, t + Duration::from_millis(300));
        let took = t.elapsed();
        assert_eq!(r.unwrap_err().kind(), io::ErrorKind::TimedOut);
        assert!(took < Duration::from_secs(3), "{took:?}");
        drop(client);
    }

    /// What `examine` says of `bytes`, fed at once or in two reads cut at `cut`.
    fn verdict(bytes: &[u8], cut: Option<usize>) -> String {
        let mut scan = Scan::default();
        if let Some(cut) = cut.filter(|c| *c < bytes.len()) {
            match examine(&bytes[..cut], &mut scan) {
                Parsed::More { .. } => {}
                done => return format!("{done:?}"),
            }
        }
        format!("{:?}", examine(bytes, &mut scan))
    }

    /// Pieces of requests, valid and not, and any byte.
    fn piece() -> impl Strategy<Value = Vec<u8>> {
        prop_oneof![
            Just(b"GET /api/state HTTP/1.1".to_vec()),
            Just(b"POST / HTTP/1.0".to_vec()),
            Just(b"\r\n".to_vec()),
            Just(b"\n".to_vec()),
            Just(b"Host: 127.0.0.1".to_vec()),
            Just(b"Content-Length: ".to_vec()),
            Just(b"Transfer-Encoding: chunked".to_vec()),
            Just(b"Expect: 100-continue".to_vec()),
            Just(b": ".to_vec()),
            Just(b" ".to_vec()),
            "[0-9]{1,22}".prop_map(String::into_bytes),
            "[A-Za-z-]{1,12}".prop_map(String::into_bytes),
            any::<u8>().prop_map(|b| vec![b]),
            proptest::collection::vec(any::<u8>(), 0..600),
        ]
    }

    /// Anything a client sends gets a verdict, never a panic, and the same verdict however the
    /// network cuts it; a request taken is within the limits. Counts each kind of verdict so
    /// that it cannot pass on one kind alone.
    #[test]
    fn any_bytes_get_one_verdict_however_they_arrive() {
        let request = (
            prop_oneof![Just(&b""[..]), Just(&b"GET / HTTP/1.1\r\n"[..])],
            proptest::collection::vec(piece(), 0..120),
            prop_oneof![Just(&b""[..]), Just(&b"\r\n\r\n"[..])],
            0usize..12_000,
        );
        let kinds = std::cell::RefCell::new([0usize; 3]);
        let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig::with_cases(2000));
        runner
            .run(&request, |(start, pieces, end, cut)| {
                let bytes = [start, &pieces.concat(), end].concat();
                let whole = verdict(&bytes, None);
                prop_assert_eq!(&whole, &verdict(&bytes, Some(cut)));
                let kind = match examine(&bytes, &mut Scan::default()) {
                    Parsed::More { .. } => 0,
                    Parsed::Done(req, len) => {
                        prop_assert!(len <= bytes.len() && len <= BUF_MAX);
                        prop_assert!(req.headers.len() <= HEADERS_MAX);
                        1
                    }
                    Parsed::Refused(_) => 2,
                };
                kinds.borrow_mut()[kind] += 1;
                Ok(())
            })
            .unwrap();
        let kinds = kinds.into_inner();
        assert!(
            kinds.iter().all(|k| *k >= 20),
            "more, taken, refused: {kinds:?}"
        );
    }
}

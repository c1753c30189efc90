//! The view's HTTP/1.1 server: small, and bounded in everything a client controls.
//!
//! With `--view 0.0.0.0:8080` anyone on the network can connect before any token is checked, so
//! nothing a client sends may grow the process or hold it: the pilot shares its memory, and the
//! OOM killer ends a flight without a landing. One thread (`view-http`) accepts connections and
//! reads every request head into a buffer of at most [`message::HEAD_MAX`] +
//! [`message::BODY_MAX`] bytes, with `poll(2)` over all of them: a connection that has not
//! finished sending costs a few hundred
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

mod message;

use message::{answer, examine, refusal, refusal_answer, Parsed, Scan, BUF_MAX};
pub(crate) use message::{Method, Refusal, Request, BUSY};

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
/// New connections taken per turn of the loop, so that a flood of them does not starve the
/// ones already waiting.
const ACCEPTS_PER_TURN: usize = 64;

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
}

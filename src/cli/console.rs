//! The terminal for commands that fly: stdout and stderr written by threads of their own, so
//! that a paused terminal, a stalled SSH session, or a pipe that stopped reading never blocks
//! the flight loop, and a closed one never ends the process (`pilot::transcript` says why).
//!
//! Lines go to the file descriptors directly, not through Rust's `Stdout` (whose lock a blocked
//! write would hold). Commands that only compute (`detect --json`, `render`, …) print as usual:
//! blocking is right for them, and losing a line is not.

use std::sync::OnceLock;
use std::time::Duration;

use hopdrone::pilot::transcript::{LineSink, LINE_QUEUE};

/// A file descriptor written with write(2), never through a buffer or a lock.
struct Fd(i32);

impl std::io::Write for Fd {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        loop {
            // SAFETY: write(2) on a descriptor this process owns (1 or 2) from a valid buffer.
            let n = unsafe { libc::write(self.0, buf.as_ptr().cast(), buf.len()) };
            if n >= 0 {
                return Ok(n as usize);
            }
            let e = std::io::Error::last_os_error();
            if e.kind() != std::io::ErrorKind::Interrupted {
                return Err(e);
            }
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

static OUT: OnceLock<LineSink> = OnceLock::new();
static ERR: OnceLock<LineSink> = OnceLock::new();

/// Standard output, never blocking (see the module docs).
pub fn out() -> &'static LineSink {
    OUT.get_or_init(|| LineSink::spawn("stdout", Fd(1), LINE_QUEUE))
}

/// Standard error, never blocking: logs and errors.
pub fn err() -> &'static LineSink {
    ERR.get_or_init(|| LineSink::spawn("stderr", Fd(2), LINE_QUEUE))
}

/// Prints a line on standard output without ever blocking.
#[macro_export]
macro_rules! say {
    ($($arg:tt)*) => {
        $crate::cli::console::out().line(format!($($arg)*))
    };
}

/// Before the process exits: gives what is queued up to `within` to reach the terminal. A
/// paused or dead output does not keep the process (or its exit code) waiting longer.
pub fn finish(within: Duration) {
    let deadline = std::time::Instant::now() + within;
    for sink in [OUT.get(), ERR.get()].into_iter().flatten() {
        sink.flush(deadline.saturating_duration_since(std::time::Instant::now()));
    }
}

/// What `tracing` writes: each record is queued on [`err`] as one piece.
#[derive(Clone, Copy)]
pub struct LogWriter;

/// One log record being formatted; queued when dropped.
pub struct Record(Vec<u8>);

impl std::io::Write for Record {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.0.extend_from_slice(buf);
        Ok(buf.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl Drop for Record {
    fn drop(&mut self) {
        if !self.0.is_empty() {
            err().raw(String::from_utf8_lossy(&self.0).into_owned());
        }
    }
}

impl<'a> tracing_subscriber::fmt::MakeWriter<'a> for LogWriter {
    type Writer = Record;

    fn make_writer(&'a self) -> Record {
        Record(Vec::with_capacity(128))
    }
}

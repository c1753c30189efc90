//! The native half of the `hopdrone` Python package: a thin layer over the library's public API.
//!
//! Nothing here re-implements the library. Each class holds the library's own object and each
//! method makes the call the CLI makes, converting arguments and results at the boundary:
//! numpy arrays in and out, Python exceptions with the library's messages out. Three rules hold
//! for every call:
//! - a panic never crosses into Python: it becomes a `HopdroneError` ([`guard`]);
//! - long calls (detection, any drone command, a flight) release the GIL;
//! - calls that may take seconds run on a Rust thread while the calling thread keeps watching
//!   Python's signals ([`interruptible`]), so that Ctrl-C lands the drone through the client's
//!   own landing path and is then raised as `KeyboardInterrupt`.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::{Condvar, Mutex};
use std::time::Duration;

use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;

mod arrays;
mod detect;
mod drone;
mod fly;
mod hopfield;
mod sim;
mod tello;

pyo3::create_exception!(
    _native,
    HopdroneError,
    PyException,
    "An error the hopdrone library reported: a file it cannot read, a simulator or link it cannot start. The message is the CLI's."
);
pyo3::create_exception!(
    _native,
    TelloError,
    HopdroneError,
    "The drone refused a command, did not answer, or could not be reached; the message names the command and the reply."
);

/// A library error as a `HopdroneError`, its causes joined as the CLI prints them.
pub(crate) fn lib_err(e: impl std::error::Error) -> PyErr {
    HopdroneError::new_err(chain(&e))
}

/// A value the caller passed is wrong: a `ValueError` with the library's message.
pub(crate) fn value_err(e: impl std::error::Error) -> PyErr {
    PyValueError::new_err(chain(&e))
}

/// The error and its causes on one line, a cause left out when the message already quotes it
/// (the CLI's `error_chain`).
pub(crate) fn chain(e: &dyn std::error::Error) -> String {
    let mut out = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        let c_text = c.to_string();
        if !out.contains(&c_text) {
            out.push_str(": ");
            out.push_str(&c_text);
        }
        cause = c.source();
    }
    out
}

/// An integer argument as `T` when it is within `lo..=hi`, else a `ValueError` naming the
/// argument and its range: pyo3's own conversion to an unsigned type raises an `OverflowError`
/// that names neither.
pub(crate) fn int_arg<T: TryFrom<i64>>(
    name: &str,
    v: i64,
    lo: i64,
    hi: i64,
    unit: &str,
) -> PyResult<T> {
    if (lo..=hi).contains(&v) {
        if let Ok(t) = T::try_from(v) {
            return Ok(t);
        }
    }
    let range = if hi == i64::MAX {
        format!("{lo} or more")
    } else {
        format!("{lo} to {hi}")
    };
    Err(PyValueError::new_err(format!(
        "{name} must be {range} {unit} (got {v})"
    )))
}

fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "a panic without a message".into()
    }
}

fn panic_err(p: &(dyn std::any::Any + Send)) -> PyErr {
    HopdroneError::new_err(format!(
        "internal error in hopdrone (please report it): {}",
        panic_text(p)
    ))
}

/// Runs `f`, turning a panic into a `HopdroneError` instead of pyo3's `PanicException` (which
/// derives from `BaseException` and would escape an ordinary `except Exception`).
pub(crate) fn guard<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(p) => Err(panic_err(p.as_ref())),
    }
}

/// Set once when a call's work has finished; waited on with a timeout.
#[derive(Default)]
struct Done {
    flag: Mutex<bool>,
    cv: Condvar,
}

impl Done {
    fn set(&self) {
        *self.flag.lock().unwrap_or_else(|p| p.into_inner()) = true;
        self.cv.notify_all();
    }

    /// Whether the work finished within `timeout`.
    fn wait(&self, timeout: Duration) -> bool {
        let g = self.flag.lock().unwrap_or_else(|p| p.into_inner());
        let (g, _) = self
            .cv
            .wait_timeout_while(g, timeout, |done| !*done)
            .unwrap_or_else(|p| p.into_inner());
        *g
    }
}

/// How often a waiting call looks at Python's signals: Ctrl-C is acted on within this.
const SIGNAL_POLL: Duration = Duration::from_millis(50);

/// Runs `work` on a Rust thread with the GIL released, while the calling thread checks
/// Python's signal handlers every [`SIGNAL_POLL`]. When a handler raises (Ctrl-C raises
/// `KeyboardInterrupt`), `on_signal` runs once, with the GIL released: it must make `work` end
/// (land the drone, cancel the flight). Then `work` is waited for and the exception raised. A
/// panic in `work` is a `HopdroneError`.
pub(crate) fn interruptible<T: Send>(
    py: Python<'_>,
    work: impl FnOnce() -> T + Send,
    on_signal: impl FnOnce() + Send,
) -> PyResult<T> {
    interruptible_ticking(py, work, on_signal, |_| Ok(()))
}

/// [`interruptible`], calling `tick` with the GIL on the calling thread at every poll (and once
/// more at the end): a flight's transcript is printed from there. Signals that come after the
/// first are left to Python: nothing cuts a landing short.
pub(crate) fn interruptible_ticking<T: Send>(
    py: Python<'_>,
    work: impl FnOnce() -> T + Send,
    on_signal: impl FnOnce() + Send,
    mut tick: impl FnMut(Python<'_>) -> PyResult<()>,
) -> PyResult<T> {
    let done = Done::default();
    std::thread::scope(|s| {
        let handle = std::thread::Builder::new()
            .name("hopdrone-call".into())
            .spawn_scoped(s, || {
                let r = catch_unwind(AssertUnwindSafe(work));
                done.set();
                r
            })
            .map_err(|e| HopdroneError::new_err(format!("cannot start a thread: {e}")))?;
        let mut raised: Option<PyErr> = None;
        let mut on_signal = Some(on_signal);
        let mut tick_error: Option<PyErr> = None;
        loop {
            let finished = py.detach(|| done.wait(SIGNAL_POLL));
            if let Err(e) = tick(py) {
                tick_error.get_or_insert(e);
            }
            if finished {
                break;
            }
            if raised.is_none() {
                if let Err(e) = py.check_signals() {
                    raised = Some(e);
                    if let Some(f) = on_signal.take() {
                        py.detach(f);
                    }
                }
            }
        }
        let result = py.detach(|| handle.join());
        if let Some(e) = raised {
            return Err(e);
        }
        let value = match result {
            Ok(Ok(v)) => v,
            Ok(Err(p)) | Err(p) => return Err(panic_err(p.as_ref())),
        };
        match tick_error {
            Some(e) => Err(e),
            None => Ok(value),
        }
    })
}

/// One log record, queued whole for the writer thread when tracing drops it.
struct LogRecord {
    sink: hopdrone::pilot::LineSink,
    buf: Vec<u8>,
}

impl std::io::Write for LogRecord {
    fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
        self.buf.extend_from_slice(b);
        Ok(b.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl Drop for LogRecord {
    fn drop(&mut self) {
        if !self.buf.is_empty() {
            self.sink
                .raw(String::from_utf8_lossy(&self.buf).into_owned());
        }
    }
}

struct LogWriter(hopdrone::pilot::LineSink);

impl<'a> tracing_subscriber::fmt::MakeWriter<'a> for LogWriter {
    type Writer = LogRecord;
    fn make_writer(&'a self) -> LogRecord {
        LogRecord {
            sink: self.0.clone(),
            buf: Vec::new(),
        }
    }
}

/// The library's warnings (a keep-alive that got no answer, the safety landing starting) on
/// stderr, as the CLI shows them: `RUST_LOG` chooses (`warn` by default; h264-reader's
/// per-byte complaints off, as in the CLI). Written by a thread of its own through a bounded
/// queue, so a blocked stderr never blocks a flight. Nothing when the process already has a
/// global subscriber.
fn init_logging() {
    use tracing_subscriber::EnvFilter;
    let mut filter = EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new("warn"));
    if !std::env::var("RUST_LOG").is_ok_and(|v| v.contains("h264_reader")) {
        if let Ok(d) = "h264_reader=off".parse() {
            filter = filter.add_directive(d);
        }
    }
    let sink = hopdrone::pilot::LineSink::spawn(
        "hopdrone-log",
        std::io::stderr(),
        hopdrone::pilot::transcript::LINE_QUEUE,
    );
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(LogWriter(sink))
        .with_target(false)
        .try_init();
}

/// The hopdrone library from Python (see `docs/python.md`).
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    init_logging();
    m.add("HopdroneError", py.get_type::<HopdroneError>())?;
    let tello_error = py.get_type::<TelloError>();
    // Every TelloError has them; those about a command set them when raised (drone.rs).
    for attr in ["command", "reply"] {
        tello_error.setattr(attr, py.None())?;
    }
    tello_error.setattr("kind", "other")?;
    m.add("TelloError", tello_error)?;
    m.add("LANDING_FAILED", hopdrone::pilot::LANDING_FAILED)?;
    detect::register(m)?;
    hopfield::register(m)?;
    sim::register(m)?;
    tello::register(m)?;
    fly::register(m)?;
    Ok(())
}

//! The process's signals, turned into the flight's cancel flag: Ctrl-C, SIGTERM, a closed terminal
//! (SIGHUP) and SIGQUIT land the drone through the same path as any other landing, the first
//! cause is kept for the exit code, and Ctrl-Z is held for the loop to refuse while airborne.
//! Process-wide state, apart from the loop, so that the view's LAND and the binary can reach it
//! without the loop. Re-exported by `pilot::flight`, where these functions are named.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;

static CANCEL: std::sync::OnceLock<Arc<AtomicBool>> = std::sync::OnceLock::new();
static SUSPEND: std::sync::OnceLock<Arc<AtomicBool>> = std::sync::OnceLock::new();
/// The first reason the cancel flag was set: a signal's number, or [`REQUESTED`] (the view's
/// LAND, [`request_landing`]). Later signals do not change it, so the exit code tells what
/// ended the flight, not what came during its landing.
static CAUSE: AtomicUsize = AtomicUsize::new(0);
const REQUESTED: usize = usize::MAX;

/// The signals that land: Ctrl-C, SIGTERM, a closed terminal (SIGHUP), and Ctrl-\ (SIGQUIT,
/// which would otherwise end the process with a core dump while the drone flies).
const LANDING_SIGNALS: [i32; 4] = [
    signal_hook::consts::SIGINT,
    signal_hook::consts::SIGTERM,
    signal_hook::consts::SIGHUP,
    signal_hook::consts::SIGQUIT,
];

/// The process's cancel flag, set by SIGINT (Ctrl-C), SIGTERM, SIGHUP (a closed terminal) and
/// SIGQUIT: hand it to [`fly`](super::fly). Installed once per process; later calls return the same flag.
/// Storing `true` in it from any thread (or calling [`request_landing`]) lands the drone exactly
/// as a signal does. Once installed, these signals no longer end the process by themselves: a
/// second Ctrl-C cannot cut a landing short (the landing gives up by itself after 30 s at most).
/// Ctrl-Z (SIGTSTP) no longer suspends the process by itself either: the flight loop refuses it
/// while the drone is airborne and suspends on the ground.
pub fn ctrl_c_flag() -> Result<Arc<AtomicBool>, std::io::Error> {
    static INSTALL: std::sync::Mutex<()> = std::sync::Mutex::new(());
    let _once = INSTALL.lock().unwrap_or_else(|p| p.into_inner());
    if let Some(f) = CANCEL.get() {
        return Ok(f.clone());
    }
    let flag = Arc::new(AtomicBool::new(false));
    for sig in LANDING_SIGNALS {
        let f = flag.clone();
        // SAFETY: the action does two atomic operations and nothing else, which is
        // async-signal-safe. The cause first, so whoever sees the flag also sees its cause.
        unsafe {
            signal_hook::low_level::register(sig, move || {
                let _ = CAUSE.compare_exchange(0, sig as usize, Ordering::SeqCst, Ordering::SeqCst);
                f.store(true, Ordering::SeqCst);
            })?;
        }
    }
    let suspend = Arc::new(AtomicBool::new(false));
    signal_hook::flag::register(signal_hook::consts::SIGTSTP, suspend.clone())?;
    let _ = SUSPEND.set(suspend);
    let _ = CANCEL.set(flag.clone());
    Ok(flag)
}

/// Requests the same landing as Ctrl-C from any thread: sets the flag [`ctrl_c_flag`] returns
/// (installing it if needed). Returns false only if the flag could not be installed.
pub fn request_landing() -> bool {
    match ctrl_c_flag() {
        Ok(f) => {
            note_landing_requested();
            f.store(true, Ordering::SeqCst);
            true
        }
        Err(_) => false,
    }
}

/// Records that a landing was asked for by the program (the view's LAND), not by a signal,
/// unless something asked before: a Ctrl-C that follows then keeps the flight's exit code 1.
pub fn note_landing_requested() {
    let _ = CAUSE.compare_exchange(0, REQUESTED, Ordering::SeqCst, Ordering::SeqCst);
}

/// The signal that first set the cancel flag, if a signal did (2 = SIGINT, 15 = SIGTERM,
/// 1 = SIGHUP, 3 = SIGQUIT), so that the program can exit with 128 + its number as shells
/// expect. `None` when nothing did, or when a landing request came first.
pub fn landing_signal() -> Option<i32> {
    match CAUSE.load(Ordering::SeqCst) {
        0 | REQUESTED => None,
        n => Some(n as i32),
    }
}

/// Whether Ctrl-Z (SIGTSTP) came since the last call.
pub(super) fn suspend_requested() -> bool {
    SUSPEND
        .get()
        .is_some_and(|f| f.swap(false, Ordering::SeqCst))
}

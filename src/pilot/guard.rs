//! The hook a layer above the pilot (the swarm) uses to veto a move before it is sent: the
//! pilot calls [`MoveGuard::before`] for every take-off and move of a sequence, guided steps
//! included, and [`MoveGuard::after`] when its reply came (or did not). The pilot knows nothing
//! of why a move is refused; a refused move ends the sequence with an error, so the flight
//! lands as it does for any failed command.

use crate::tello::Command;

/// Decides whether a take-off or a move may be sent now. Called on the sequence's thread, so
/// it must answer quickly (no I/O, no waiting on other drones' moves).
pub trait MoveGuard: Send + Sync + std::fmt::Debug {
    /// `Ok` lets `cmd` go; `Err(why)` refuses it (not sent). A guard that lets a move go may
    /// reserve the space it flies through until [`MoveGuard::after`].
    fn before(&self, cmd: &Command) -> Result<(), String>;
    /// The reply to a command that went through `before` (and to `land`): `ok` is true when it
    /// was answered `ok`. A move whose reply never came may have been flown, or not.
    fn after(&self, cmd: &Command, ok: bool);
}

/// Whether the guard is asked about `cmd`: every command that takes the drone somewhere. `land`,
/// `stop` and `emergency` are never refused (they are how a drone gets safe).
pub fn guarded(cmd: &Command) -> bool {
    cmd.is_movement() || matches!(cmd, Command::Takeoff)
}

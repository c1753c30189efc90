"""hopdrone from Python: the marker detector on numpy arrays, the Hopfield recognizer, a safe
Tello client with djitellopy's names, the simulator, and the whole pilot.

A thin layer over the Rust library (``hopdrone._native``): the same calls the ``hopdrone`` CLI
makes, the same messages. See docs/python.md for the full API.
"""

import atexit as _atexit
import collections.abc as _abc
import signal as _signal
import threading as _threading

from ._native import (
    LANDING_FAILED,
    Camera,
    Detection,
    Detector,
    FrameRead,
    HopdroneError,
    Mission,
    Patterns,
    Pose,
    Recognizer,
    Sim,
    Tello,
    TelloError,
    _land_all_at_exit,
    fly,
    read_image,
    render_marker,
)

__all__ = [
    "LANDING_FAILED",
    "Camera",
    "Detection",
    "Detector",
    "FrameRead",
    "HopdroneError",
    "Mission",
    "Patterns",
    "Pose",
    "Recognizer",
    "Sim",
    "Tello",
    "TelloError",
    "fly",
    "read_image",
    "render_marker",
]

__version__ = "0.1.0"

# len(), p[i], iteration and `in` work on the native class; this makes isinstance() agree.
_abc.Sequence.register(Patterns)

# The interpreter exiting (the end of a script, sys.exit, an uncaught exception) lands every
# drone of this process that is still in the air.
_atexit.register(_land_all_at_exit)


def _raise_exit(signum, _frame):
    # 128 + the signal's number, as the CLI and shells report it.
    raise SystemExit(128 + signum)


def _install_exit_signals():
    """SIGTERM and SIGHUP (a closed terminal) end a Python process at once by default, with no
    exception, no ``with`` exit and no ``atexit``: the drone would stay in the air until its own
    15-second auto-land. Once a drone is connected (``Tello.connect()``, ``fly()``), those of the
    two that still have their default action raise ``SystemExit(143)`` / ``SystemExit(129)``
    instead, which lands it like Ctrl-C. Handlers the program set itself are left alone."""
    if _threading.current_thread() is not _threading.main_thread():
        return
    for name in ("SIGTERM", "SIGHUP"):
        sig = getattr(_signal, name, None)
        if sig is not None and _signal.getsignal(sig) is _signal.SIG_DFL:
            _signal.signal(sig, _raise_exit)

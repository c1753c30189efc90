"""Type stubs of hopdrone's native module (the Rust half of the package); see docs/python.md."""

from os import PathLike
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

_Path = Union[str, "PathLike[str]"]
_Grid = Union[Tuple[int, int], str]
_Image = npt.NDArray[np.uint8]
_Bits = Union[npt.ArrayLike, "Detection"]

LANDING_FAILED: str
"""The line a failed landing ends with: the drone may still be flying."""

class HopdroneError(Exception):
    """An error the library reported (a file it cannot read, a link it cannot open), with the
    CLI's message."""

class TelloError(HopdroneError):
    """A command the drone refused, did not answer, or that could not be sent.

    ``command``: the command's wire text (or None); ``reply``: the drone's answer when it gave
    one (``"error Motor stop"``); ``kind``: ``refused``, ``timeout``, ``lost`` (a move with no
    reply and no motion: never re-sent), ``low_battery``, ``aborted`` (abandoned for a
    landing), ``landing_failed``, ``not_ready`` (take-off without fresh telemetry and a battery
    reading), ``no_state``, ``no_video``, ``send``, ``io``, ``bind``, ``ended``,
    ``refused_here`` (``emergency()`` without ``allow_emergency``), ``busy`` (the simulator has a
    client already), ``other``."""

    command: Optional[str]
    reply: Optional[str]
    kind: str

class Camera:
    """A pinhole camera with OpenCV's Brown-Conrady distortion (k1, k2, p1, p2, k3). Pixel
    centres at x + 0.5 (add 0.5 to an OpenCV cx, cy). width/height 0: fits any image."""

    def __init__(
        self,
        fx: float,
        fy: float,
        cx: float,
        cy: float,
        k1: float = 0.0,
        k2: float = 0.0,
        p1: float = 0.0,
        p2: float = 0.0,
        k3: float = 0.0,
        width: int = 0,
        height: int = 0,
    ) -> None: ...
    @staticmethod
    def tello() -> "Camera":
        """The CLI's ``tello``: a published calibration of the Tello's 960x720 stream."""
    @staticmethod
    def tello_ideal() -> "Camera":
        """The CLI's ``tello-ideal``: the distortion-free camera of the renders and the simulator."""
    @staticmethod
    def load(path: _Path) -> "Camera":
        """A camera TOML file (``hopdrone calibrate`` writes one)."""
    def save(self, path: _Path) -> None: ...
    def to_toml(self) -> str: ...
    def for_image(self, width: int, height: int) -> "Camera":
        """This camera for another frame size (scaled; another aspect ratio is an error)."""
    fx: float
    fy: float
    cx: float
    cy: float
    k1: float
    k2: float
    p1: float
    p2: float
    k3: float
    width: int
    height: int

class Pose:
    """A marker's pose, marker to camera (x right, y down, z forward, metres)."""

    t: npt.NDArray[np.float64]
    """(3,) marker centre in the camera frame."""
    R: npt.NDArray[np.float64]
    """(3, 3) rotation, marker axes to camera axes."""
    distance: float
    reproj_px: float
    """RMS reprojection error of the corners (px)."""
    ambiguity: float
    """Reprojection error of the best pose over the other of the two planar solutions' (1 =
    ambiguous)."""
    bearing_deg: float
    elevation_deg: float
    yaw_deg: float

class Detection:
    """One marker found in a frame."""

    corners: npt.NDArray[np.float32]
    """(4, 2) of (x, y): the outer corners of the black border, clockwise from the corner the
    bits were read from (the one nearest the image's top-left), as ``hopdrone detect --json``."""
    bits: npt.NDArray[np.uint8]
    """(rows, cols), 1 = white, row-major from corners[0]."""
    margin: float
    """Certainty of the least certain cell (0 = a coin toss, 1 = every cell at the extreme)."""
    contrast: float
    """Brightest minus darkest cell mean, as a fraction of full scale."""
    pose: Optional[Pose]
    """With marker_size= (and camera=) on the detector: the pose, None when the corners give none."""
    rows: int
    cols: int
    bit_string: str
    """The bits as the CLI prints them."""

class Detector:
    """The marker detector.

    ``grid``: data cells (rows, cols) or "RxC"; (10, 10) unless ``config`` gives one.
    ``decimate``: 0 automatic (full resolution up to 640x480, 2 above), 1 full resolution, N.
    ``config``: a dict or a TOML file of ``DetectorConfig`` keys (``hopdrone detect
    --show-config`` lists them); an unknown key is a ValueError naming it. ``grid`` and
    ``decimate`` override it. ``marker_size``: the printed border's outer edge (m), to give each
    detection its pose through ``camera`` (``Camera.tello()`` when omitted)."""

    def __init__(
        self,
        grid: Optional[_Grid] = None,
        decimate: Optional[int] = None,
        config: Optional[Union[Dict[str, Any], _Path]] = None,
        *,
        marker_size: Optional[float] = None,
        camera: Optional[Camera] = None,
    ) -> None: ...
    def detect(self, image: _Image) -> List[Detection]:
        """Every marker of the grid in ``image``: uint8 (H, W) grey or (H, W, 3) BGR. The GIL is
        released while detecting; a C-contiguous (H, W) array is read in place, not copied (do
        not write to it from another thread meanwhile)."""
    def detect_timed(self, image: _Image) -> Tuple[List[Detection], Dict[str, float]]:
        """detect() and each stage's time in ms as measured inside the library ("total" is the
        detection alone, without crossing from Python), plus "candidates"."""
    @staticmethod
    def reads_in_place(image: _Image) -> bool:
        """Whether detect() reads ``image`` in place (a C-contiguous uint8 (H, W) array)."""
    @property
    def config(self) -> Dict[str, Any]:
        """Every setting, as config= takes them."""
    @property
    def grid(self) -> Tuple[int, int]: ...
    @property
    def marker_size(self) -> Optional[float]: ...
    @property
    def camera(self) -> Optional[Camera]: ...

def read_image(path: _Path, color: bool = False) -> _Image:
    """An image file (PNG, JPEG) as ``hopdrone detect`` reads it: uint8 (H, W) grey, or (H, W, 3)
    BGR with color=True."""

class Patterns(Sequence[Tuple[str, npt.NDArray[np.uint8]]]):
    """Named patterns of one grid size; p[i] is (name, bits) with bits uint8 (rows, cols)."""

    @staticmethod
    def generate(count: int, grid: Optional[_Grid] = None, seed: int = 0) -> "Patterns":
        """A code of ``count`` (1-64) patterns far apart in every rotation, as ``hopdrone
        patterns generate``; grid (10, 10) when None."""
    @staticmethod
    def builtin() -> "Patterns":
        """The built-in set the default mission flies by."""
    @staticmethod
    def load(path: _Path) -> "Patterns": ...
    @staticmethod
    def from_bits(items: Sequence[Tuple[str, npt.ArrayLike]]) -> "Patterns": ...
    def save(self, path: _Path) -> None: ...
    def to_toml(self) -> str: ...
    @property
    def names(self) -> List[str]: ...
    @property
    def grid(self) -> Tuple[int, int]: ...
    def index(self, name: str) -> Optional[int]: ...  # type: ignore[override]
    def __len__(self) -> int: ...
    def __getitem__(self, i: int) -> Tuple[str, npt.NDArray[np.uint8]]: ...  # type: ignore[override]

class Recognizer:
    """Rotation-aware recognition with rejection. ``rule``: hebbian, storkey, pinv or dense;
    ``radius``: the largest accepted distance (bits), from the set's minimum distance when None."""

    def __init__(self, patterns: Patterns, rule: str = "hebbian", radius: Optional[int] = None) -> None: ...
    def recognize(self, bits: _Bits) -> Optional[Tuple[str, int, int]]:
        """(name, rotation_deg, distance), or None when the bits are none of the patterns.
        rotation_deg (0, 90, 180, 270): how far the pattern is turned clockwise in the bits."""
    def why_rejected(self, bits: npt.ArrayLike) -> Optional[str]: ...
    @property
    def radius(self) -> int: ...
    @property
    def rule(self) -> str: ...
    @property
    def patterns(self) -> Patterns: ...

def render_marker(bits: npt.ArrayLike, cell_px: int = 10, quiet_cells: int = 2) -> _Image:
    """A flat marker image, border and quiet zone included: uint8, 0 black, 255 white."""

class Sim:
    """A simulated Tello on loopback in this process (``hopdrone sim``), on free ports. A
    ``Tello(sim.host)`` or ``fly(..., drone=sim.host)`` made while it runs reaches it (one
    client at a time); so does passing the Sim itself. Leaving the with block stops it."""

    def __init__(
        self,
        scenario: Optional[_Path] = None,
        time_scale: float = 1.0,
        *,
        mission: Optional["Mission"] = None,
        fps: int = 15,
    ) -> None: ...
    host: str
    command_port: int
    state_port: int
    video_port: int
    time_scale: float
    fps: int
    running: bool
    def status(self) -> Dict[str, Any]:
        """airborne, height_cm, battery, x_m, y_m, z_m, yaw_deg, nominal, motors_on, moving,
        streaming, sdk_mode, speed_cm_s, sim_time."""
    def received(self) -> List[str]:
        """Every command the simulated drone received, in order."""
    def record(self) -> Dict[str, Any]:
        """Everything it received and did (``hopdrone sim --record``)."""
    def set_battery(self, percent: float) -> None: ...
    def wait_landed(self, timeout: float = 10.0) -> bool: ...
    def close(self) -> Optional[Dict[str, Any]]: ...
    def __enter__(self) -> "Sim": ...
    def __exit__(self, *exc: Any) -> bool: ...

class FrameRead:
    """The newest video frame (djitellopy's BackgroundFrameRead)."""

    frame: _Image
    """uint8 (720, 960) grey; (720, 960, 3) BGR from get_frame_read(color=True), the grey in
    each channel (the decoder reads luma only)."""
    frame_index: int
    age_s: float
    stopped: bool
    def stop(self) -> None: ...

class Tello:
    """A Tello with djitellopy's names over hopdrone's client: one command in flight, a move
    whose reply is lost never re-sent, a keep-alive while hovering, and a landing when the with
    block is left, on Ctrl-C, on SIGTERM/SIGHUP and when the interpreter exits with the drone in
    the air. ``host``: IP, IP:PORT, or a Sim. Nothing is sent until connect()."""

    def __init__(
        self,
        host: Union[str, Sim] = "192.168.10.1",
        *,
        allow_emergency: bool = False,
        min_battery: int = 15,
        state_port: int = 8890,
        video_port: int = 11111,
    ) -> None: ...
    address: str
    is_flying: bool
    stream_on: bool
    def connect(self, wait_for_state: bool = True) -> None: ...
    def takeoff(self) -> None:
        """Waits (3 s at most) for fresh telemetry with a battery reading; refused below
        min_battery."""
    def land(self) -> None: ...
    def emergency(self, allow_emergency: Optional[bool] = None) -> None:
        """Motors off: the drone falls. Refused unless allow_emergency=True."""
    def end(self) -> None:
        """Lands if airborne, stops the video, closes the sockets."""
    def __enter__(self) -> "Tello": ...
    def __exit__(self, *exc: Any) -> bool: ...
    def move(self, direction: str, x: int) -> None: ...
    def move_up(self, x: int) -> None: ...
    def move_down(self, x: int) -> None: ...
    def move_left(self, x: int) -> None: ...
    def move_right(self, x: int) -> None: ...
    def move_forward(self, x: int) -> None: ...
    def move_back(self, x: int) -> None: ...
    def rotate_clockwise(self, x: int) -> None: ...
    def rotate_counter_clockwise(self, x: int) -> None: ...
    def flip(self, direction: str) -> None: ...
    def flip_left(self) -> None: ...
    def flip_right(self) -> None: ...
    def flip_forward(self) -> None: ...
    def flip_back(self) -> None: ...
    def go_xyz_speed(self, x: int, y: int, z: int, speed: int) -> None: ...
    def curve_xyz_speed(self, x1: int, y1: int, z1: int, x2: int, y2: int, z2: int, speed: int) -> None: ...
    def send_rc_control(
        self,
        left_right_velocity: int,
        forward_backward_velocity: int,
        up_down_velocity: int,
        yaw_velocity: int,
    ) -> None: ...
    def set_speed(self, x: int) -> None: ...
    def stop(self) -> None: ...
    def streamon(self) -> None: ...
    def streamoff(self) -> None: ...
    def send_command_with_return(self, command: str) -> str: ...
    def send_control_command(self, command: str) -> bool: ...
    def query_battery(self) -> int: ...
    def get_frame_read(self, color: bool = False, timeout: float = 5.0) -> FrameRead: ...
    def get_battery(self) -> int: ...
    def get_height(self) -> int: ...
    def get_distance_tof(self) -> int: ...
    def get_yaw(self) -> int: ...
    def get_pitch(self) -> int: ...
    def get_roll(self) -> int: ...
    def get_speed_x(self) -> int: ...
    def get_speed_y(self) -> int: ...
    def get_speed_z(self) -> int: ...
    def get_flight_time(self) -> int: ...
    def get_lowest_temperature(self) -> int: ...
    def get_highest_temperature(self) -> int: ...
    def get_temperature(self) -> float: ...
    def get_barometer(self) -> float: ...
    def get_acceleration_x(self) -> float: ...
    def get_acceleration_y(self) -> float: ...
    def get_acceleration_z(self) -> float: ...
    def get_current_state(self) -> Dict[str, Any]: ...

class Mission:
    """Which pattern means which commands."""

    @staticmethod
    def load(path: _Path) -> "Mission":
        """A mission file, or a built-in mission by name (default, course, course-blind)."""
    @staticmethod
    def default() -> "Mission": ...
    name: str
    patterns: Patterns
    bindings: List[Tuple[str, List[str]]]
    def to_toml(self) -> str: ...
    def to_dict(self) -> Dict[str, Any]: ...

def fly(
    mission: Union[Mission, _Path],
    drone: Union[str, Sim] = "192.168.10.1",
    view: Union[None, bool, int, str] = None,
    *,
    camera: Union[None, Camera, str] = None,
    detector: Optional[Union[Dict[str, Any], _Path]] = None,
    min_battery: int = 15,
    record: Optional[_Path] = None,
    transcript: bool = True,
) -> Dict[str, Any]:
    """Flies the mission as ``hopdrone fly`` does and returns the report: outcome, kind
    (landed, cancelled, aborted, landing_failed), reason, error, ok, landing_failed, frames,
    fired, latency_ms, processing_ms, peak_rss_bytes, video, commands, transcript. Ctrl-C lands
    and raises KeyboardInterrupt."""

def _land_all_at_exit() -> None: ...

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
    reading), ``no_state``, ``no_video``, ``send``, ``io``, ``bind``, ``ended``, ``no_sdk30`` and
    ``wrong_serial`` (a swarm drone without SDK 3.0, or not the serial given),
    ``refused_here`` (``emergency()`` without ``allow_emergency``), ``busy`` (the simulator has a
    client already), ``other``."""

    command: Optional[str]
    """The command's wire text (``forward 50``), None when the error is about no command."""
    reply: Optional[str]
    """The drone's answer (``error Motor stop``), None when it gave none."""
    kind: str
    """What went wrong, one of the words listed above: a script branches on it."""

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
    ) -> None:
        """Intrinsics in pixels (fx, fy > 0) and OpenCV's distortion coefficients; a ValueError says
        which value is unusable."""
    @staticmethod
    def tello() -> "Camera":
        """The CLI's ``tello``: a published calibration of the Tello's 960x720 stream."""
    @staticmethod
    def tello_ideal() -> "Camera":
        """The CLI's ``tello-ideal``: the distortion-free camera of the renders and the
        simulator."""
    @staticmethod
    def load(path: _Path) -> "Camera":
        """A camera TOML file (``hopdrone calibrate`` writes one)."""
    def save(self, path: _Path) -> None:
        """Writes the camera as TOML, as ``hopdrone calibrate`` does."""
    def to_toml(self) -> str:
        """The camera as its TOML file holds it."""
    def for_image(self, width: int, height: int) -> "Camera":
        """This camera for another frame size (scaled; another aspect ratio is an error)."""
    fx: float
    """Focal length along x (px)."""
    fy: float
    """Focal length along y (px)."""
    cx: float
    """Principal point x (px, pixel centres at x + 0.5)."""
    cy: float
    """Principal point y (px)."""
    k1: float
    """Radial distortion, first coefficient."""
    k2: float
    """Radial distortion, second coefficient."""
    p1: float
    """Tangential distortion, first coefficient."""
    p2: float
    """Tangential distortion, second coefficient."""
    k3: float
    """Radial distortion, third coefficient."""
    width: int
    """The frame width the calibration is for (0: any)."""
    height: int
    """The frame height the calibration is for (0: any)."""

class Pose:
    """A marker's pose, marker to camera (x right, y down, z forward, metres)."""

    t: npt.NDArray[np.float64]
    """(3,) marker centre in the camera frame."""
    R: npt.NDArray[np.float64]
    """(3, 3) rotation, marker axes to camera axes."""
    distance: float
    """Metres from the camera to the marker's centre (the norm of t)."""
    reproj_px: float
    """RMS reprojection error of the corners (px)."""
    ambiguity: float
    """Reprojection error of the best pose over the other of the two planar solutions' (1 =
    ambiguous)."""
    bearing_deg: float
    """Horizontal angle of the marker's centre off the optical axis (degrees, + right)."""
    elevation_deg: float
    """Vertical angle of the marker's centre off the optical axis (degrees, + up)."""
    yaw_deg: float
    """How far the marker is turned about the camera's vertical axis from facing it squarely
    (degrees, + when its right edge is farther away)."""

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
    """With marker_size= (and camera=) on the detector: the pose, None when the corners give
    none."""
    rows: int
    """Data cells per column of the grid."""
    cols: int
    """Data cells per row of the grid."""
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
    ) -> None:
        """Checks every setting: a ValueError names the one that is wrong and what it takes."""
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
    def grid(self) -> Tuple[int, int]:
        """The data cells (rows, cols) this detector reads."""
    @property
    def marker_size(self) -> Optional[float]:
        """The marker's printed size (m) poses are computed for, None without poses."""
    @property
    def camera(self) -> Optional[Camera]:
        """The camera poses are computed with, None without poses."""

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
    def load(path: _Path) -> "Patterns":
        """A pattern file (TOML, as ``hopdrone patterns generate -o`` writes it)."""
    @staticmethod
    def from_bits(items: Sequence[Tuple[str, npt.ArrayLike]]) -> "Patterns":
        """A set from (name, bits) pairs, all of one grid; names must differ."""
    def save(self, path: _Path) -> None:
        """Writes the set as TOML, readable by ``hopdrone --patterns``."""
    def to_toml(self) -> str:
        """The set as its TOML file holds it."""
    @property
    def names(self) -> List[str]:
        """The patterns' names, in order."""
    @property
    def grid(self) -> Tuple[int, int]:
        """The data cells (rows, cols) of every pattern."""
    def index(self, name: str) -> Optional[int]:  # type: ignore[override]
        """The position of the pattern called ``name``, None when there is none."""
    def __len__(self) -> int:
        """How many patterns the set holds."""
    def __getitem__(self, i: int) -> Tuple[str, npt.NDArray[np.uint8]]:  # type: ignore[override]
        """(name, bits) of pattern ``i`` (negative from the end); IndexError past the end."""

class Recognizer:
    """Rotation-aware recognition with rejection. ``rule``: hebbian, storkey, pinv or dense;
    ``radius``: the largest accepted distance (bits), from the set's minimum distance when None."""

    def __init__(self, patterns: Patterns, rule: str = "hebbian", radius: Optional[int] = None) -> None:
        """Trains the network on ``patterns`` and their rotations; a ValueError for an unknown
        rule."""
    def recognize(self, bits: _Bits) -> Optional[Tuple[str, int, int]]:
        """(name, rotation_deg, distance), or None when the bits are none of the patterns.
        rotation_deg (0, 90, 180, 270): how far the pattern is turned clockwise in the bits."""
    def why_rejected(self, bits: npt.ArrayLike) -> Optional[str]:
        """Why recognize() returns None for these bits, or None when it accepts them."""
    @property
    def radius(self) -> int:
        """The largest accepted distance (bits)."""
    @property
    def rule(self) -> str:
        """The learning rule: hebbian, storkey, pinv or dense."""
    @property
    def patterns(self) -> Patterns:
        """The set it recognises."""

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
    ) -> None:
        """Starts the simulator at once on free loopback ports. ``scenario``: a scenario TOML
        (``hopdrone sim --scenario``); ``time_scale``: simulated seconds per real second;
        ``mission``: whose patterns markers named without bits get; ``fps``: video frames per
        second."""
    host: str
    """``127.0.0.1``: give it to Tello() or fly()."""
    command_port: int
    """The UDP port the simulated drone takes commands on."""
    state_port: int
    """The UDP port its telemetry is sent to."""
    video_port: int
    """The UDP port its H.264 video is sent to."""
    time_scale: float
    """Simulated seconds per real second."""
    fps: int
    """Video frames per second."""
    running: bool
    """False once closed."""
    def status(self) -> Dict[str, Any]:
        """airborne, height_cm, battery, x_m, y_m, z_m, yaw_deg, nominal, motors_on, moving,
        streaming, sdk_mode, speed_cm_s, sim_time."""
    def received(self) -> List[str]:
        """Every command the simulated drone received, in order."""
    def record(self) -> Dict[str, Any]:
        """Everything it received and did (``hopdrone sim --record``)."""
    def set_battery(self, percent: float) -> None:
        """Sets the simulated battery (%), to test what a low battery does."""
    def wait_landed(self, timeout: float = 10.0) -> bool:
        """Waits up to ``timeout`` s for the drone to be on the ground; whether it is."""
    def close(self) -> Optional[Dict[str, Any]]:
        """Stops the simulator; its record (as record()) the first time, None after."""
    def __enter__(self) -> "Sim":
        """The Sim itself."""
    def __exit__(self, *exc: Any) -> bool:
        """Stops the simulator; exceptions propagate."""

class FrameRead:
    """The newest video frame (djitellopy's BackgroundFrameRead)."""

    frame: _Image
    """uint8 (720, 960) grey; (720, 960, 3) BGR from get_frame_read(color=True), the grey in
    each channel (the decoder reads luma only)."""
    frame_index: int
    """The newest frame's number in the stream (frames never read are skipped, not queued)."""
    age_s: float
    """Seconds since the newest frame arrived."""
    stopped: bool
    """True after stop()."""
    def stop(self) -> None:
        """Stops taking new frames (``.frame`` keeps the last one); the stream stays on until
        streamoff()."""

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
    ) -> None:
        """Opens the sockets (telemetry on ``state_port``, video on ``video_port`` once streamon());
        sends nothing. ``min_battery``: take-off is refused below it (%). A ValueError when ``host``
        is not an address."""
    address: str
    """The drone's command address (IP:PORT)."""
    is_flying: bool
    """Whether the client believes the drone is in the air (take-off acknowledged, no landing
    since)."""
    stream_on: bool
    """Whether streamon() was acknowledged and no streamoff() since."""
    def connect(self, wait_for_state: bool = True) -> None:
        """Enters SDK mode (``command``) and, with ``wait_for_state``, waits up to 3 s for
        telemetry; TelloError ``no_state`` when none comes."""
    def takeoff(self) -> None:
        """Waits (3 s at most) for fresh telemetry with a battery reading; refused below
        min_battery."""
    def land(self) -> None:
        """Lands and waits for the reply; when none comes, lands through the client's safety path
        (retried until the telemetry shows the drone down, 30 s at most)."""
    def emergency(self, allow_emergency: Optional[bool] = None) -> None:
        """Motors off: the drone falls. Refused unless allow_emergency=True."""
    def end(self) -> None:
        """Lands if airborne, stops the video, closes the sockets."""
    def __enter__(self) -> "Tello":
        """The Tello itself."""
    def __exit__(self, *exc: Any) -> bool:
        """Lands the drone if it is in the air, whatever ended the block, and ends the Tello;
        exceptions propagate."""
    def move(self, direction: str, x: int) -> None:
        """``direction`` up, down, left, right, forward or back, ``x`` 20-500 cm."""
    def move_up(self, x: int) -> None:
        """Up ``x`` cm (20-500). Waits for the drone's reply; TelloError when refused or lost, never
        re-sent."""
    def move_down(self, x: int) -> None:
        """Down ``x`` cm (20-500), as move_up."""
    def move_left(self, x: int) -> None:
        """Left ``x`` cm (20-500), as move_up."""
    def move_right(self, x: int) -> None:
        """Right ``x`` cm (20-500), as move_up."""
    def move_forward(self, x: int) -> None:
        """Forward ``x`` cm (20-500), as move_up."""
    def move_back(self, x: int) -> None:
        """Back ``x`` cm (20-500), as move_up."""
    def rotate_clockwise(self, x: int) -> None:
        """Turns ``x`` degrees (1-360) clockwise, seen from above."""
    def rotate_counter_clockwise(self, x: int) -> None:
        """Turns ``x`` degrees (1-360) counter-clockwise."""
    def flip(self, direction: str) -> None:
        """``direction``: ``l``, ``r``, ``f`` or ``b`` (left, right, forward, back)."""
    def flip_left(self) -> None:
        """flip('l')."""
    def flip_right(self) -> None:
        """flip('r')."""
    def flip_forward(self) -> None:
        """flip('f')."""
    def flip_back(self) -> None:
        """flip('b')."""
    def go_xyz_speed(self, x: int, y: int, z: int, speed: int) -> None:
        """Flies to (x forward, y left, z up) cm (each -500-500) from here at ``speed`` cm/s
        (10-100)."""
    def curve_xyz_speed(self, x1: int, y1: int, z1: int, x2: int, y2: int, z2: int, speed: int) -> None:
        """Flies an arc through (x1, y1, z1) to (x2, y2, z2) cm at ``speed`` cm/s (10-60); the arc's
        radius must be 50-1000 cm."""
    def send_rc_control(
        self,
        left_right_velocity: int,
        forward_backward_velocity: int,
        up_down_velocity: int,
        yaw_velocity: int,
    ) -> None:
        """Joystick input, each -100-100: sent at once, no reply (the SDK gives none)."""
    def set_speed(self, x: int) -> None:
        """Speed of straight moves, ``x`` cm/s (10-100)."""
    def stop(self) -> None:
        """Hovers where it is."""
    def streamon(self) -> None:
        """Binds the video port, then sends ``streamon``: get_frame_read() has frames after it."""
    def streamoff(self) -> None:
        """Sends ``streamoff``."""
    def send_command_with_return(self, command: str) -> str:
        """Any SDK command (wire text, checked against the SDK's ranges first); the reply as
        text."""
    def send_control_command(self, command: str) -> bool:
        """Any SDK command (wire text); True on ``ok``, TelloError for any other reply."""
    def query_battery(self) -> int:
        """The battery (%) asked with ``battery?``, not read from the telemetry."""
    def get_frame_read(self, color: bool = False, timeout: float = 5.0) -> FrameRead:
        """The newest video frame, waiting up to ``timeout`` s for the first; TelloError
        ``no_video`` before streamon() or when none comes. ``.frame`` is grey (H, W), or BGR (H, W,
        3) with ``color=True``."""
    def get_battery(self) -> int:
        """Battery (%), from telemetry at most 1 s old (TelloError ``no_state`` otherwise), as every
        get_ below."""
    def get_height(self) -> int:
        """Height above the take-off point (cm)."""
    def get_distance_tof(self) -> int:
        """Time-of-flight distance to the ground (cm); about 10 on the ground."""
    def get_yaw(self) -> int:
        """Yaw (degrees)."""
    def get_pitch(self) -> int:
        """Pitch (degrees)."""
    def get_roll(self) -> int:
        """Roll (degrees)."""
    def get_speed_x(self) -> int:
        """Speed along x (the packet's ``vgx``)."""
    def get_speed_y(self) -> int:
        """Speed along y (``vgy``)."""
    def get_speed_z(self) -> int:
        """Speed along z (``vgz``)."""
    def get_flight_time(self) -> int:
        """Motor-on time (s)."""
    def get_lowest_temperature(self) -> int:
        """Lowest temperature (degrees C)."""
    def get_highest_temperature(self) -> int:
        """Highest temperature (degrees C)."""
    def get_temperature(self) -> float:
        """Mean of the lowest and highest temperature (degrees C), as djitellopy."""
    def get_barometer(self) -> float:
        """Barometer altitude (cm, as djitellopy; the packet carries metres)."""
    def get_acceleration_x(self) -> float:
        """Acceleration along x (0.001 g)."""
    def get_acceleration_y(self) -> float:
        """Acceleration along y (0.001 g)."""
    def get_acceleration_z(self) -> float:
        """Acceleration along z (0.001 g; about -1000 at rest)."""
    def get_current_state(self) -> Dict[str, Any]:
        """The newest state packet as a dict of the SDK's keys (pitch, roll, yaw, vgx, ..., bat,
        baro, time, agx, ...), those the packet carried."""

class Mission:
    """Which pattern means which commands."""

    @staticmethod
    def load(path: _Path) -> "Mission":
        """A mission file, or a built-in mission by name (default, course, course-blind)."""
    @staticmethod
    def default() -> "Mission":
        """The built-in default mission (``hopdrone fly`` without --mission)."""
    name: str
    """The mission's name."""
    patterns: Patterns
    """The patterns it flies by."""
    bindings: List[Tuple[str, List[str]]]
    """(pattern name, commands) in the mission's order; no commands: the pattern is known and
    ignored."""
    def to_toml(self) -> str:
        """The mission as its TOML file holds it."""
    def to_dict(self) -> Dict[str, Any]:
        """The mission as a dict (its JSON form, as the view shows it)."""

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
    fired, latency_ms, settle_ms (guided steps' pose settle time), touchdown (whether the
    telemetry showed the drone down), processing_ms, peak_rss_bytes, video, commands,
    transcript. Ctrl-C lands and raises KeyboardInterrupt."""

def _land_all_at_exit() -> None: ...

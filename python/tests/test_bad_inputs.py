"""Bad input is a clear exception (ValueError for a wrong argument), never a crash."""

import numpy as np
import pytest

import hopdrone
from conftest import run_python

IMAGE_CASES = [
    (np.zeros((48, 64), np.float32), "dtype"),
    (np.zeros((48, 64), np.uint16), "dtype"),
    (np.zeros((48, 64, 4), np.uint8), "shape"),
    (np.zeros((48,), np.uint8), "shape"),
    (np.zeros((2, 48, 64, 3), np.uint8), "shape"),
    (np.zeros((0, 64), np.uint8), "empty"),
    (np.zeros((48, 0, 3), np.uint8), "empty"),
    ([[0, 1], [1, 0]], "numpy.ndarray"),
    ("frame.png", "numpy.ndarray"),
    (None, "numpy.ndarray"),
]


@pytest.mark.parametrize("image,words", IMAGE_CASES)
def test_bad_images_say_what_was_expected(image, words):
    with pytest.raises(ValueError) as e:
        hopdrone.Detector().detect(image)
    assert words in str(e.value)
    assert "uint8" in str(e.value) or words == "empty"


def test_odd_but_valid_images_detect_nothing():
    det = hopdrone.Detector()
    checked = 0
    for img in (np.zeros((1, 1), np.uint8), np.zeros((3, 2000), np.uint8), np.full((480, 640, 3), 255, np.uint8), np.random.default_rng(0).integers(0, 256, (240, 320), dtype=np.uint8)):
        assert det.detect(img) == []
        checked += 1
    assert checked == 4


BITS_CASES = [
    (np.full((10, 10), 2), "only 0 and 1"),
    (np.zeros(10), "shape"),
    (np.zeros((10, 10), np.float64), "dtype"),
    (np.zeros((1, 10), np.uint8), "1x10"),
    ("0101", "shape"),
]


@pytest.mark.parametrize("bits,words", BITS_CASES)
def test_bad_bits(bits, words):
    rec = hopdrone.Recognizer(hopdrone.Patterns.builtin())
    with pytest.raises(ValueError, match=words):
        rec.recognize(bits)
    with pytest.raises(ValueError):
        hopdrone.render_marker(bits)


def test_wrong_size_bits_are_rejected_not_raised():
    rec = hopdrone.Recognizer(hopdrone.Patterns.builtin())
    assert rec.recognize(np.zeros((6, 6), np.uint8)) is None
    assert "patterns are 10x10" in rec.why_rejected(np.zeros((6, 6), np.uint8))


def test_bad_settings(tmp_path):
    with pytest.raises(ValueError, match="unknown detector settings 'nope', 'thresold'"):
        hopdrone.Detector(config={"thresold": 1, "nope": 2})
    with pytest.raises(ValueError, match="min_margin"):
        hopdrone.Detector(config={"min_margin": 5.0})
    with pytest.raises(ValueError, match="'min_margin'"):
        hopdrone.Detector(config={"min_margin": "high"})
    f = tmp_path / "bad.toml"
    f.write_text("thresold = 1\n")
    with pytest.raises(ValueError, match=f"detector settings '{f}': unknown detector setting 'thresold'"):
        hopdrone.Detector(config=f)
    with pytest.raises(hopdrone.HopdroneError, match="cannot read detector settings"):
        hopdrone.Detector(config=tmp_path / "missing.toml")
    with pytest.raises(ValueError, match="grid"):
        hopdrone.Detector(grid=(1, 10))
    with pytest.raises(ValueError, match="grid"):
        hopdrone.Detector(grid="big")
    with pytest.raises(ValueError, match="decimate"):
        hopdrone.Detector(decimate=50)
    with pytest.raises(ValueError, match="marker_size"):
        hopdrone.Detector(marker_size=-1)
    with pytest.raises(ValueError, match="marker_size"):
        hopdrone.Detector(camera=hopdrone.Camera.tello())
    with pytest.raises(ValueError, match="another aspect ratio"):
        hopdrone.Detector(marker_size=0.1, camera=hopdrone.Camera.tello()).detect(np.zeros((100, 100), np.uint8))
    with pytest.raises(ValueError, match="focal lengths"):
        hopdrone.Camera(0, 600, 320, 240)
    with pytest.raises(hopdrone.HopdroneError, match="cannot read camera file"):
        hopdrone.Camera.load(tmp_path / "missing.toml")
    with pytest.raises(ValueError, match="unknown rule 'hopfield'"):
        hopdrone.Recognizer(hopdrone.Patterns.builtin(), rule="hopfield")
    with pytest.raises(ValueError, match="1 to 64"):
        hopdrone.Patterns.generate(100)
    with pytest.raises(hopdrone.HopdroneError, match="cannot read"):
        hopdrone.Patterns.load(tmp_path / "missing.toml")
    with pytest.raises(FileNotFoundError, match="no such file"):
        hopdrone.read_image(tmp_path / "missing.png")
    (tmp_path / "junk.png").write_bytes(b"not a png")
    with pytest.raises(hopdrone.HopdroneError, match="not a readable image"):
        hopdrone.read_image(tmp_path / "junk.png")
    with pytest.raises(ValueError, match="time_scale"):
        hopdrone.Sim(time_scale=0)
    with pytest.raises(hopdrone.HopdroneError, match="cannot read scenario"):
        hopdrone.Sim(tmp_path / "missing.toml")
    with pytest.raises(ValueError, match="not an address"):
        hopdrone.Tello("drone.local")


def test_camera_round_trip(tmp_path):
    c = hopdrone.Camera(900, 901, 480.5, 360.5, k1=-0.03, k2=0.1, width=960, height=720)
    f = tmp_path / "cam.toml"
    c.save(f)
    assert hopdrone.Camera.load(f) == c
    assert c.for_image(480, 360).fx == pytest.approx(450)
    t = hopdrone.Camera.tello()
    assert (t.width, t.height) == (960, 720) and t.k1 != 0
    assert hopdrone.Camera.tello_ideal().k1 == 0


NEGATIVE_INTS = [
    ("cell_px", lambda: hopdrone.render_marker(np.zeros((10, 10), np.uint8), cell_px=-1)),
    ("quiet_cells", lambda: hopdrone.render_marker(np.zeros((10, 10), np.uint8), quiet_cells=-1)),
    ("count", lambda: hopdrone.Patterns.generate(-3)),
    ("seed", lambda: hopdrone.Patterns.generate(3, seed=-1)),
    ("radius", lambda: hopdrone.Recognizer(hopdrone.Patterns.builtin(), radius=-1)),
    ("decimate", lambda: hopdrone.Detector(decimate=-1)),
    ("width", lambda: hopdrone.Camera(600, 600, 320, 240, width=-640)),
    ("height", lambda: hopdrone.Camera.tello().for_image(960, -1)),
    ("fps", lambda: hopdrone.Sim(fps=-15)),
    ("min_battery", lambda: hopdrone.Tello("127.0.0.1", min_battery=150)),
    ("state_port", lambda: hopdrone.Tello("127.0.0.1", state_port=-1)),
    ("video_port", lambda: hopdrone.Tello("127.0.0.1", video_port=70000)),
    ("min_battery", lambda: hopdrone.fly(hopdrone.Mission.default(), drone="127.0.0.1", min_battery=-5)),
]


@pytest.mark.parametrize("name,call", NEGATIVE_INTS, ids=[n for n, _ in NEGATIVE_INTS])
def test_integers_out_of_range_name_the_argument_and_its_range(name, call):
    # Not pyo3's OverflowError, which names neither.
    with pytest.raises(ValueError) as e:
        call()
    assert type(e.value) is ValueError
    text = str(e.value)
    assert text.startswith(f"{name} must be ") and (" to " in text or " or more " in text), text


FUZZ = r"""
import numpy as np, hopdrone
rng = np.random.default_rng(5)
det, rec = hopdrone.Detector(grid=(6, 6)), hopdrone.Recognizer(hopdrone.Patterns.builtin())
dtypes = [np.uint8, np.uint8, np.int8, np.uint16, np.float32, np.float64, bool]
calls = raised = 0
for i in range(400):
    ndim = int(rng.integers(0, 5))
    shape = tuple(int(rng.choice([0, 1, 2, 3, 4, 7, 10, 33, 120])) for _ in range(ndim))
    a = (rng.integers(0, 256, shape) if rng.random() < 0.5 else rng.integers(0, 2, shape)).astype(rng.choice(dtypes))
    if a.ndim >= 2 and rng.random() < 0.3:
        a = a[::-1, ::2]
    for f in (det.detect, rec.recognize, hopdrone.render_marker, lambda x: hopdrone.Patterns.from_bits([("a", x)])):
        calls += 1
        try:
            f(a)
        except (ValueError, hopdrone.HopdroneError):
            raised += 1
print("CALLS", calls, "RAISED", raised)
"""


def test_random_arrays_raise_errors_never_crash():
    out = run_python(FUZZ, timeout=300)
    # An abort or a panic would end the interpreter (or raise something else) before the line.
    assert out.returncode == 0, out.stderr[-2000:]
    _, calls, _, raised = out.stdout.split()
    assert int(calls) == 1600 and 0 < int(raised) < 1600, out.stdout

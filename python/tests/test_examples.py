"""The examples run as they are (against the simulator, on the repository's photos)."""

import pathlib
import subprocess
import sys

from conftest import PHOTOS

EXAMPLES = pathlib.Path(__file__).resolve().parents[1] / "examples"


def run(name, *args):
    out = subprocess.run([sys.executable, str(EXAMPLES / name), *map(str, args)], capture_output=True, text=True, timeout=180)
    assert out.returncode == 0, out.stdout + out.stderr
    return out.stdout


def test_the_djitellopy_script_flies_the_simulator():
    out = run("djitellopy_port.py")
    assert "the simulator received: command, takeoff, left 100, ccw 90, forward 100, land" in out
    assert "airborne False" in out


def test_the_default_mission_flies_from_python():
    out = run("fly_default_mission.py")
    assert "outcome: mission landed" in out
    assert "fired: takeoff, forward, go-over, turn, go-around, flip, land" in out


def test_detect_image_finds_the_markers_of_a_photo(tmp_path):
    out = run("detect_image.py", PHOTOS / "tello" / "1901.png", "--grid", "6x6", "--out", tmp_path / "a.png")
    n = int(out.split()[0])
    assert n >= 20 and out.count("corners") == n


def test_the_readmes_example_runs():
    readme = (EXAMPLES.parents[1] / "README.md").read_text()
    section = readme[readme.index("## From Python") :]
    code = section[section.index("```python\n") + 10 : section.index("```\n", section.index("```python"))]
    assert len(code.strip().splitlines()) == 10
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=180)
    assert out.returncode == 0, out.stdout + out.stderr
    # The card in front of the simulated drone on the ground is the take-off card, read exactly.
    assert "('takeoff', 0, 0)" in out.stdout
    assert out.stdout.strip().endswith("mission landed")

"""Shared fixtures: the repository's paths, the CLI binary to compare with, simulators."""

import os
import pathlib
import subprocess
import sys

import pytest

import hopdrone

REPO = pathlib.Path(__file__).resolve().parents[2]
PHOTOS = REPO / "testdata" / "realphotos"


def cli_binary():
    """The `hopdrone` binary the package is compared with: $HOPDRONE_BIN (CI sets it; a
    missing one is then a failure), else the repository's release build."""
    given = os.environ.get("HOPDRONE_BIN")
    if given:
        path = pathlib.Path(given)
        assert path.is_file(), f"HOPDRONE_BIN={given} does not exist: build it with cargo build --release"
        return path
    path = REPO / "target" / "release" / "hopdrone"
    if not path.is_file():
        pytest.skip("no hopdrone binary to compare with: cargo build --release (or set HOPDRONE_BIN)")
    return path


def run_cli(*args):
    out = subprocess.run([str(cli_binary()), *map(str, args)], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, f"hopdrone {' '.join(map(str, args))} failed: {out.stderr}"
    return out.stdout


def photo_groups():
    """(grid, [paths]) of the real photos, from groups.txt."""
    groups = {}
    for line in (PHOTOS / "groups.txt").read_text().splitlines():
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        grid, rel = line.split(None, 1)
        groups.setdefault(grid, []).append(PHOTOS / rel)
    return groups


# A script started from a terminal turns SIGINT into KeyboardInterrupt; one started in the
# background by a non-interactive shell (a CI runner, `pytest &`) inherits SIGINT ignored, and
# Python then leaves it ignored. The scripts restore the terminal's behaviour they test.
SIGINT_AS_IN_A_TERMINAL = "import signal as _s; _s.signal(_s.SIGINT, _s.default_int_handler)\n"


def run_python(code, timeout=120, **kw):
    """Runs `code` in a fresh interpreter (for Ctrl-C, signals and interpreter exit)."""
    return subprocess.run(
        [sys.executable, "-c", SIGINT_AS_IN_A_TERMINAL + code],
        capture_output=True,
        text=True,
        timeout=timeout,
        **kw,
    )


@pytest.fixture
def sim():
    with hopdrone.Sim(time_scale=4.0) as s:
        yield s

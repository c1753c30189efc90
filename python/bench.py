#!/usr/bin/env python3
"""hopdrone.Detector.detect against OpenCV's cv2.aruco.ArucoDetector.detectMarkers on the same
numpy frames, alternating frame by frame, one thread each; and what crossing from Python costs.

Needs OpenCV (opencv-python-headless) beside hopdrone: run it in a throwaway virtual
environment, never in CI (docs/python.md, "Benchmark"):

    python3 -m venv /tmp/bench && /tmp/bench/bin/pip install opencv-python-headless numpy
    /tmp/bench/bin/pip install target/wheels/hopdrone-*.whl   # maturin build --release
    /tmp/bench/bin/python python/bench.py [--frames 40] [--rounds 5]

The frames are the simulator's camera (960x720, rendered, H.264-encoded and decoded as a
Tello's stream is) along the default mission's course, its cards in view.
ArUco gets a dictionary holding exactly the built-in 10x10 patterns (as benches/peers/aruco.py).
Then the same on the four real Tello photos of testdata/realphotos/tello (960x720, ArUco 6x6
markers: DICT_6X6_250 for OpenCV, a 6x6 grid for hopdrone).

Crossing from Python: detect_timed() returns the detection's own time, measured inside the
library; the wall time of the same call minus that is what the boundary costs (argument checks,
releasing and taking back the GIL, building the Detection objects).
"""

import argparse
import pathlib
import statistics
import sys
import time

import numpy as np

try:
    import cv2
except ImportError:
    sys.exit("bench.py needs OpenCV: pip install opencv-python-headless (in a throwaway venv, not the project's)")

import hopdrone


def collect_frames(count):
    """The simulator's camera along the default mission's course: its commands flown in order
    (what the pilot flies when it reads the cards), a few frames after each, and again."""
    mission = hopdrone.Mission.default()
    steps = [c for _, cmds in mission.bindings for c in cmds if c not in ("takeoff", "land")]
    frames = []
    with hopdrone.Sim(time_scale=4.0, fps=15) as sim:
        with hopdrone.Tello(sim) as t:
            t.connect()
            t.streamon()
            fr = t.get_frame_read()
            t.takeoff()
            i = 0
            while len(frames) < count:
                last = None
                for _ in range(4):
                    time.sleep(0.07)
                    if fr.frame_index != last:
                        frames.append(np.ascontiguousarray(fr.frame))
                        last = fr.frame_index
                t.send_command_with_return(steps[i % len(steps)])
                i += 1
            t.land()
    return frames[:count]


def aruco_detector(family):
    """OpenCV's detector for `family`: a dictionary of exactly the built-in 10x10 patterns
    (markerSize 10, as benches/peers/aruco.py), or the predefined DICT_6X6_250."""
    if family == "hopdrone10x10":
        lists = [cv2.aruco.Dictionary.getByteListFromBits(bits) for _, bits in hopdrone.Patterns.builtin()]
        d = cv2.aruco.Dictionary(np.concatenate(lists, axis=0), 10, 10)
    else:
        d = cv2.aruco.getPredefinedDictionary(cv2.aruco.DICT_6X6_250)
    return cv2.aruco.ArucoDetector(d, cv2.aruco.DetectorParameters())


def median_ms(xs):
    return statistics.median(xs) * 1e3


def measure(label, frames, det, aruco, rounds):
    for f in frames[:3]:  # warm both (buffers, caches)
        det.detect(f)
        aruco.detectMarkers(f)
    ours, theirs, inside, wall = [], [], [], []
    found_ours = found_theirs = 0
    for r in range(rounds):
        for i, f in enumerate(frames):
            # Alternate who goes first, so neither always meets the other's cache.
            for who in ((0, 1) if (r + i) % 2 == 0 else (1, 0)):
                t0 = time.perf_counter()
                if who == 0:
                    d = det.detect(f)
                    ours.append(time.perf_counter() - t0)
                    found_ours += len(d) if r == 0 else 0
                else:
                    _, ids, _ = aruco.detectMarkers(f)
                    theirs.append(time.perf_counter() - t0)
                    found_theirs += (0 if ids is None else len(ids)) if r == 0 else 0
            t0 = time.perf_counter()
            _, times = det.detect_timed(f)
            wall.append(time.perf_counter() - t0)
            inside.append(times["total"] / 1e3)
    crossing = [a - b for a, b in zip(wall, inside)]
    m_ours, m_theirs = median_ms(ours), median_ms(theirs)
    m_inside, m_cross = median_ms(inside), median_ms(crossing)
    h, w = frames[0].shape[:2]
    print(f"{label}: {len(frames)} frames of {w}x{h}, {rounds} rounds, one thread each")
    print(f"  hopdrone.Detector.detect               median {m_ours:.3f} ms  ({found_ours} markers read in a round)")
    print(f"  cv2.aruco.ArucoDetector.detectMarkers  median {m_theirs:.3f} ms  ({found_theirs} markers read in a round)")
    print(f"  hopdrone / ArUco time: {m_ours / m_theirs:.2f} ({m_theirs / m_ours:.1f}x faster)")
    print(f"  detection inside the library: median {m_inside:.3f} ms; crossing from Python: median {m_cross * 1e3:.1f} us = {100 * m_cross / m_inside:.1f} % of it (target: under 5 %)")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=40)
    ap.add_argument("--rounds", type=int, default=5)
    args = ap.parse_args()
    cv2.setNumThreads(1)
    sim = collect_frames(args.frames)
    measure("simulator, default course (10x10)", sim, hopdrone.Detector(), aruco_detector("hopdrone10x10"), args.rounds)
    photos = sorted((pathlib.Path(__file__).resolve().parent.parent / "testdata" / "realphotos" / "tello").glob("*.png"))
    if photos:
        frames = [hopdrone.read_image(p) for p in photos]
        measure("real Tello photos (ArUco 6x6)", frames, hopdrone.Detector(grid=(6, 6)), aruco_detector("aruco6x6_250"), args.rounds * 10)


if __name__ == "__main__":
    main()

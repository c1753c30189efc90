"""OpenCV ArUco on every frame of a manifest, one thread, one JSON record per frame on stdout
(the same records as `detect`; see src/lib.rs).

Dictionaries: tag36h11 -> DICT_APRILTAG_36h11, aruco6x6_250 -> DICT_6X6_250,
aruco5x5_1000 -> DICT_5X5_1000; the rendered 10x10 hopdrone markers get a dictionary of their
own codes (cv2.aruco.Dictionary from the manifest's `codes`, markerSize 10, up to 10 corrected
bits). Detector parameters are OpenCV's defaults (`opencv-aruco`: no corner refinement) and
the defaults with CORNER_REFINE_SUBPIX (`opencv-aruco-subpix`, sub-pixel corners as hopdrone and
AprilTag give them; how truth.json's OpenCV corners were made). Each frame is timed
in memory (grey, loading excluded): one warm-up call and --reps timed calls, median CPU time
of the process (time.process_time, as `detect` measures) and wall time.

python aruco.py --manifest DIR/frames.json [--reps N] [--paired "CMD" --rust-out FILE]
python aruco.py --codes FILE

--codes writes DICT_6X6_250's codes in id order as a JSON list of bit strings (row-major data
cells from the printed top-left, 1 = white), read off OpenCV's own drawing of each marker
(generateImageMarker at one pixel per cell): the envelope's ArUco renders (`prepare
--aruco-codes`).

--paired runs CMD (`detect --serve ...`, see src/bin/detect.rs) beside it and, after OpenCV's
turn on each frame of the manifest, has it run the Rust peers on the same frame, whose records
go to FILE: the two sides take turns frame by frame, so that a spell of load on a shared machine
falls on both alike.
"""

import argparse
import json
import os
import shlex
import statistics
import subprocess
import sys
import time

import cv2
import numpy as np

cv2.setNumThreads(1)

PREDEFINED = {
    "tag36h11": cv2.aruco.DICT_APRILTAG_36h11,
    "aruco6x6_250": cv2.aruco.DICT_6X6_250,
    "aruco5x5_1000": cv2.aruco.DICT_5X5_1000,
}


def custom_dictionary(codes, side):
    """A dictionary holding exactly `codes` (row-major bit strings, 1 = white)."""
    lists = [
        cv2.aruco.Dictionary.getByteListFromBits(
            np.array([int(c) for c in code], dtype=np.uint8).reshape(side, side)
        )
        for code in codes
    ]
    return cv2.aruco.Dictionary(np.concatenate(lists, axis=0), side, 10)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--manifest", default="target/peers-frames/frames.json")
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--paired", metavar="CMD")
    ap.add_argument("--rust-out", metavar="FILE")
    ap.add_argument("--codes", metavar="FILE")
    args = ap.parse_args()
    if args.codes:
        d = cv2.aruco.getPredefinedDictionary(cv2.aruco.DICT_6X6_250)
        codes = []
        for i in range(250):
            img = cv2.aruco.generateImageMarker(d, i, 8)
            cells = img[1:7, 1:7] > 127
            if img[0].any() or img[7].any() or img[:, 0].any() or img[:, 7].any():
                sys.exit(f"aruco.py: DICT_6X6_250 id {i} has no black border")
            codes.append("".join("1" if c else "0" for c in cells.ravel()))
        with open(args.codes, "w") as f:
            json.dump(codes, f)
        return
    if (args.paired is None) != (args.rust_out is None):
        sys.exit("aruco.py: --paired and --rust-out go together")
    with open(args.manifest) as f:
        m = json.load(f)
    base = os.path.dirname(args.manifest)
    def params(subpix):
        p = cv2.aruco.DetectorParameters()
        if subpix:
            p.cornerRefinementMethod = cv2.aruco.CORNER_REFINE_SUBPIX
        return p

    dictionaries = {fam: cv2.aruco.getPredefinedDictionary(d) for fam, d in PREDEFINED.items()}
    if "hopdrone10x10" in m["codes"]:
        dictionaries["hopdrone10x10"] = custom_dictionary(m["codes"]["hopdrone10x10"], 10)
    peers = {
        name: {fam: cv2.aruco.ArucoDetector(d, params(subpix)) for fam, d in dictionaries.items()}
        for name, subpix in [("opencv-aruco", False), ("opencv-aruco-subpix", True)]
    }
    server = rust_out = None
    if args.paired:
        server = subprocess.Popen(
            shlex.split(args.paired), stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True
        )
        rust_out = open(args.rust_out, "w")
    for fr in m["frames"]:
        if fr["family"] in dictionaries:
            img = cv2.imread(os.path.join(base, fr["file"]), cv2.IMREAD_GRAYSCALE)
            if img is None:
                sys.exit(f"aruco.py: cannot read {fr['file']}")
            for name, detectors in peers.items():
                print(json.dumps(run(name, detectors[fr["family"]], fr, img, args.reps)))
            sys.stdout.flush()
        if server:
            server.stdin.write(fr["file"] + "\n")
            server.stdin.flush()
            for line in server.stdout:
                if line.strip() == "END":
                    break
                rust_out.write(line)
            else:
                sys.exit(f"aruco.py: {args.paired} stopped at {fr['file']}")
    if server:
        server.stdin.close()
        rust_out.close()
        if server.wait() != 0:
            sys.exit(f"aruco.py: {args.paired} failed ({server.returncode})")


def run(name, det, fr, img, reps):
    corners, ids, _ = det.detectMarkers(img)
    cpu, wall = [], []
    for _ in range(max(1, reps)):
        c0, w0 = time.process_time(), time.perf_counter()
        corners, ids, _ = det.detectMarkers(img)
        cpu.append((time.process_time() - c0) * 1e3)
        wall.append((time.perf_counter() - w0) * 1e3)
    found = []
    if ids is not None:
        for c, i in zip(corners, ids.ravel()):
            found.append(
                {"corners": c.reshape(4, 2).astype(float).tolist(), "id": int(i), "bits": None}
            )
    return {
        "peer": name,
        "set": fr["set"],
        "file": fr["file"],
        "cpu_ms": statistics.median(cpu),
        "wall_ms": statistics.median(wall),
        "reps": reps,
        "found": found,
    }

if __name__ == "__main__":
    main()

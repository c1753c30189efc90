#!/usr/bin/env bash
# Detection (and pose) against the peers, end to end from a clean checkout, one thread each:
# hopdrone, OpenCV ArUco (opencv-python-headless in a throwaway venv, benches/peers/.venv),
# AprilTag 3 (the `apriltag` crate's bundled C), kornia-apriltag and locus-core, on the same
# grey frames: rendered 960x720 Tello frames and the real photos. Prints a markdown table.
#
# Also the clutter set (cluttered, noisy, blurred renders with several markers: median and
# 90th-percentile time per frame against ArUco's) and hopdrone experiment envelope's frames in
# tag36h11 and ArUco 6x6 (recall per condition and value, every peer on the same frames).
#
# Usage (from anywhere): scripts/bench-peers.sh [--reps N] [--rounds N] [--frames N] [--pose]
#                    [--pose-frames N] [--clutter-frames N] [--envelope-frames N]
#                    [--quick-envelope]
#   --reps N         timed calls per frame and peer after one warm-up (default 5)
#   --rounds N       run every peer N times and keep each frame's fastest median per peer
#                    (default 1). Within a round the peers take turns frame by frame (OpenCV,
#                    then the Rust peers on the same frame), so a burst of load falls on both
#                    sides of a ratio; the best of a few rounds takes out what is left.
#   --frames N       rendered frames per (distance, angle) point, 96 points (default 1)
#   --pose           also run hopdrone's pose against AprilTag's estimate_tag_pose
#                    (benches/peers/src/bin/pose.rs; CSV in benches/peers/target/frames/pose.csv)
#   --pose-frames N  frames per pose point and noise level (default 6)
#   --clutter-frames N  frames of the clutter set (default 40)
#   --envelope-frames N frames per envelope point and family (default 10; 0 leaves the envelope
#                    out). Envelope frames are timed with one call after the warm-up: they are
#                    for recall, not speed
#   --quick-envelope the quick envelope's values (the cargo test's) instead of the full sweeps
# Environment: PHOTOS=DIR (default testdata/realphotos, else ../shared/realphotos when the
# repository's copy is incomplete); CARGO_TARGET_DIR (honoured; default benches/peers/target);
# PEERS_FEATURES (cargo features of benches/peers; default "kornia,locus": set to "" to leave
# the pure-Rust AprilTag peers out).
# Needs: cargo, python3 with venv, PyPI for opencv-python-headless.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
peers=benches/peers
out=$peers/target/frames
reps=5
rounds=1
frames=1
pose=0
pose_frames=6
clutter_frames=40
envelope_frames=10
quick_envelope=
while [[ $# -gt 0 ]]; do
    case $1 in
        --reps) reps=$2; shift 2 ;;
        --rounds) rounds=$2; shift 2 ;;
        --frames) frames=$2; shift 2 ;;
        --pose) pose=1; shift ;;
        --pose-frames) pose_frames=$2; shift 2 ;;
        --clutter-frames) clutter_frames=$2; shift 2 ;;
        --envelope-frames) envelope_frames=$2; shift 2 ;;
        --quick-envelope) quick_envelope=--quick-envelope; shift ;;
        *) echo "bench-peers: unknown argument $1 (see the usage at the top of $0)" >&2; exit 2 ;;
    esac
done

for n in "$reps" "$rounds" "$frames" "$clutter_frames"; do
    [[ $n =~ ^[1-9][0-9]*$ ]] || { echo "bench-peers: --reps, --rounds, --frames and --clutter-frames take a whole number from 1 (got $n)" >&2; exit 2; }
done
[[ $envelope_frames =~ ^[0-9]+$ ]] || { echo "bench-peers: --envelope-frames takes a whole number (got $envelope_frames)" >&2; exit 2; }

photos=${PHOTOS:-testdata/realphotos}
if [[ -z ${PHOTOS:-} && ! -e $photos/swatbotics/IMG_1409.JPG && -e ../shared/realphotos/truth.json ]]; then
    echo "bench-peers: $photos holds only part of the photos; using ../shared/realphotos" >&2
    photos=../shared/realphotos
fi

# The throwaway venv (never part of the product).
venv=$peers/.venv
if [[ ! -x $venv/bin/python ]] || ! "$venv/bin/python" -c 'import cv2' 2>/dev/null; then
    echo "bench-peers: creating $venv (opencv-python-headless)" >&2
    python3 -m venv "$venv"
    "$venv/bin/pip" install -q 'opencv-python-headless==5.1.0.95' numpy >&2
fi

echo "bench-peers: building $peers (release)" >&2
(cd $peers && cargo build --release --no-default-features --features "${PEERS_FEATURES-kornia,locus}" >&2)
target=${CARGO_TARGET_DIR:-$peers/target}
[[ $target == /* ]] || target=$root/$target
bin=$target/release

mkdir -p "$out"
rm -f "$out"/*.jsonl "$out"/envelope.json
"$venv/bin/python" $peers/aruco.py --codes "$out/aruco6x6_250.json"
"$bin/prepare" --photos "$photos" --out "$out" --frames "$frames" \
    --clutter-frames "$clutter_frames" --envelope-frames "$envelope_frames" $quick_envelope \
    --aruco-codes "$out/aruco6x6_250.json"
load0=$(cut -d' ' -f1-3 /proc/loadavg)
# OpenCV and the Rust peers take turns frame by frame (aruco.py --paired drives detect --serve),
# so that a spell of load falls on both sides of a ratio alike.
for ((round = 1; round <= rounds; round++)); do
    "$venv/bin/python" $peers/aruco.py --manifest "$out/frames.json" --reps "$reps" \
        --paired "env RAYON_NUM_THREADS=1 '$bin/detect' --serve --manifest '$out/frames.json' --reps $reps" \
        --rust-out "$out/rust.$round.jsonl" > "$out/aruco.$round.jsonl"
done
# The envelope: one round, one timed call per frame (recall, not speed).
if [[ -e $out/envelope.json ]]; then
    "$venv/bin/python" $peers/aruco.py --manifest "$out/envelope.json" --reps 1 \
        --paired "env RAYON_NUM_THREADS=1 '$bin/detect' --serve --manifest '$out/envelope.json' --reps 1" \
        --rust-out "$out/envelope-rust.jsonl" > "$out/envelope-aruco.jsonl"
fi
# Each frame's fastest round per peer (the detections are the same in every round: kept from
# the first).
for side in rust aruco; do
    "$venv/bin/python" - "$out/$side.jsonl" "$out"/$side.[0-9]*.jsonl <<'PY'
import json, sys
best = {}
for path in sys.argv[2:]:
    for line in open(path):
        r = json.loads(line)
        key = (r["peer"], r["set"], r["file"])
        if key in best:
            for t in ("cpu_ms", "wall_ms"):
                best[key][t] = min(best[key][t], r[t])
        else:
            best[key] = r
with open(sys.argv[1], "w") as out:
    for r in best.values():
        out.write(json.dumps(r) + "\n")
PY
done
load1=$(cut -d' ' -f1-3 /proc/loadavg)

echo "## Peers: detection, one thread each"
echo
echo "Command: \`scripts/bench-peers.sh --reps $reps --rounds $rounds --frames $frames --clutter-frames $clutter_frames --envelope-frames $envelope_frames${quick_envelope:+ $quick_envelope}\` ($(date -u +%F), commit $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo '?'))."
echo "Machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), load average $load0 before and $load1 after."
echo "Versions: OpenCV $("$venv/bin/python" -c 'import cv2; print(cv2.__version__)'), apriltag 0.4 (AprilTag 3 C), kornia-apriltag 0.2, locus-core 0.10."
echo "Times: CPU time of the process during one call (one thread), median of $reps calls after a warm-up (the fastest of $rounds such medians; the peers take turns frame by frame); ms/frame is the median over frames. Ratios: hopdrone's times on the same frames."
"$bin/score" --manifest "$out/frames.json" --per-photo "$out/rust.jsonl" "$out/aruco.jsonl"
if [[ -e $out/envelope.json ]]; then
    echo
    echo "## Envelope: every peer on hopdrone experiment envelope's frames"
    echo
    echo "Frames: \`prepare --envelope-frames $envelope_frames $quick_envelope\` (a 6x6 grid holding tag36h11 or DICT_6X6_250 codes; hopdrone reads both as 6x6). CSV for \`hopdrone experiment envelope --overlay\`: $out/envelope.csv."
    "$bin/score" --manifest "$out/envelope.json" --envelope-csv "$out/envelope.csv" \
        "$out/envelope-rust.jsonl" "$out/envelope-aruco.jsonl"
fi

if [[ $pose == 1 ]]; then
    echo
    echo "## Pose: hopdrone detect::pose vs AprilTag 3 estimate_tag_pose"
    echo
    echo "Command: \`benches/peers/target/release/pose --frames $pose_frames --csv $out/pose.csv\`."
    echo
    "$bin/pose" --frames "$pose_frames" --csv "$out/pose.csv"
fi

#!/usr/bin/env bash
# Decode speed against FFmpeg in the same run: hopdrone's openh264 (`hopdrone bench decode`)
# and FFmpeg's h264 decoder, one thread each, on the same clip (scripts/make-decode-clip.sh:
# a real photo panning, 960x720, 30 fps, 4 Mbit/s x264 Main, 150 frames). Rounds alternate
# between the decoders so a change in the machine's load hits both alike; the figure per
# round is CPU time per frame (FFmpeg: user+sys of `-benchmark` over the frames, demuxing
# included; hopdrone: thread CPU time of each decode_unit), and the medians over the rounds
# are compared.
# Usage (from anywhere):
#   scripts/bench-decode.sh [ROUNDS]          (default 7)
#   HOPDRONE=path/to/hopdrone scripts/bench-decode.sh    (default: target/release/hopdrone, built)
#   NONASM=path/to/hopdrone-without-nasm scripts/bench-decode.sh   (adds that build's figure)
#   BEFORE=path/to/hopdrone-before-a-change scripts/bench-decode.sh  (likewise, e.g. a build of
#     the unpatched openh264: scripts/vendor.sh openh264-sys2 --pristine, build, copy the binary)
#   CLIP=other.h264 scripts/bench-decode.sh   (e.g. the weightp=0 clip of make-decode-clip.sh)
# Needs: ffmpeg (Debian: apt-get install ffmpeg), python3.
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-7}
clip=${CLIP:-target/decode-clip/pan-960x720.h264}
[[ -f $clip ]] || scripts/make-decode-clip.sh "" "$clip" >&2
if [[ -z ${HOPDRONE:-} ]]; then
    cargo build --release --bin hopdrone >&2
    HOPDRONE=target/release/hopdrone
fi
command -v ffmpeg >/dev/null || { echo "missing ffmpeg: apt-get install -y ffmpeg" >&2; exit 1; }
frames=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 "$clip")
echo "clip: $clip ($frames frames); $(ffmpeg -version | head -1 | cut -d' ' -f1-3); load before: $(cut -d' ' -f1-3 /proc/loadavg)"
"$HOPDRONE" bench decode "$clip" --passes 1 | tail -1
cpu_ms() { "$1" bench decode "$clip" --passes 1 --json | python3 -c "import json,sys; print(json.load(sys.stdin)['cpu_mean_ms'])"; }
ff=() ours=() nonasm=() before=()
for ((r = 0; r < rounds; r++)); do
    b=$(ffmpeg -hide_banner -nostdin -benchmark -threads 1 -i "$clip" -f null - 2>&1 | grep -o 'utime=[0-9.]*s stime=[0-9.]*s')
    ff+=("$(python3 -c "import sys; u,s=[float(x.split('=')[1][:-1]) for x in sys.argv[1].split()]; print((u+s)*1e3/$frames)" "$b")")
    # The other builds run before this one in odd rounds, after it in even ones.
    (( r % 2 )) || ours+=("$(cpu_ms "$HOPDRONE")")
    [[ -n ${NONASM:-} ]] && nonasm+=("$(cpu_ms "$NONASM")")
    [[ -n ${BEFORE:-} ]] && before+=("$(cpu_ms "$BEFORE")")
    (( r % 2 )) && ours+=("$(cpu_ms "$HOPDRONE")")
done
python3 - "${ff[*]}" "${ours[*]}" "${nonasm[*]:-}" "${before[*]:-}" "$(cut -d' ' -f1-3 /proc/loadavg)" <<'PY'
import statistics, sys
ff, ours, nonasm, before = (list(float(x) for x in a.split()) for a in sys.argv[1:5])
load = sys.argv[5]
m = statistics.median
print(f"rounds: {len(ff)}; load after: {load}")
print(f"FFmpeg (-threads 1):           {m(ff):.2f} ms CPU per frame (median of rounds; each round the mean over the clip)")
print(f"hopdrone (openh264, this build): {m(ours):.2f} ms  -> {m(ours) / m(ff):.2f}x FFmpeg")
if nonasm:
    print(f"hopdrone without nasm:         {m(nonasm):.2f} ms  -> {m(nonasm) / m(ff):.2f}x FFmpeg, {m(nonasm) / m(ours):.2f}x this build")
if before:
    print(f"hopdrone before (BEFORE):      {m(before):.2f} ms  -> {m(before) / m(ff):.2f}x FFmpeg, {m(before) / m(ours):.2f}x this build")
PY

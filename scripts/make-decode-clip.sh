#!/usr/bin/env bash
# Makes the decode benchmark clip: a real photo panning, 960x720, 30 fps, 150 frames, x264 Main
# without B-frames at 4 Mbit/s (the Tello's stream: same size, rate and profile), one IDR every
# 30 frames. Too big to commit (about 2.5 MB), so it is made here from a committed photo.
# Usage (from anywhere):
#   scripts/make-decode-clip.sh [PHOTO] [OUT]
# PHOTO: default testdata/realphotos/ubiquity/tag_245-246_d7_14cm.png (a 1280x960 garage photo
#   from UbiquityRobotics/fiducials, BSD-3-Clause; see testdata/realphotos/SOURCES.md), or the
#   same file under /work/shared/realphotos/ where testdata/realphotos/ is not there yet.
# OUT: default target/decode-clip/pan-960x720.h264
# The 960x720 window moves diagonally across the photo, 320 px right and 240 px down over the
# 150 frames (about 2 px a frame, a slow pan of a drone's camera).
# X264_PARAMS (optional) is passed to x264 as -x264-params, e.g. X264_PARAMS=weightp=0 for a
# clip without weighted prediction (x264's Main default is weightp=2; openh264 applies the
# weights in plain C, see docs/video.md).
# Needs: ffmpeg with libx264 (Debian: apt-get install ffmpeg).
set -euo pipefail
cd "$(dirname "$0")/.."
name=ubiquity/tag_245-246_d7_14cm.png
photo=${1:-}
if [[ -z $photo ]]; then
    for p in testdata/realphotos/$name /work/shared/realphotos/$name; do
        [[ -f $p ]] && { photo=$p; break; }
    done
fi
[[ -n $photo && -f $photo ]] || { echo "photo not found: give its path (testdata/realphotos/$name)" >&2; exit 1; }
out=${2:-target/decode-clip/pan-960x720.h264}
command -v ffmpeg >/dev/null || { echo "missing ffmpeg: apt-get install -y ffmpeg" >&2; exit 1; }
mkdir -p "$(dirname "$out")"
ffmpeg -hide_banner -loglevel error -y -loop 1 -framerate 30 -i "$photo" \
    -vf "crop=960:720:'trunc(320*n/149)':'trunc(240*n/149)',format=yuv420p" -frames:v 150 \
    -c:v libx264 -profile:v main -bf 0 -g 30 -preset medium ${X264_PARAMS:+-x264-params "$X264_PARAMS"} \
    -b:v 4M -maxrate 4M -bufsize 4M -f h264 "$out"
frames=$(ffprobe -v error -count_frames -select_streams v:0 \
    -show_entries stream=nb_read_frames -of csv=p=0 "$out")
bytes=$(stat -c %s "$out")
echo "made $out from $photo: $frames frames, $bytes bytes ($(( bytes * 8 * 30 / frames / 1000 )) kbit/s at 30 fps)"

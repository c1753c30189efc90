#!/usr/bin/env bash
# Is hopdrone's decoded luma FFmpeg's, byte for byte, on every frame of a clip? FFmpeg
# (-threads 1) writes one CRC-32 per frame of the Y plane; the ignored test
# `decoded_luma_is_ffmpegs_on_a_clip_given_by_hand` (tests/video.rs) decodes the clip as the
# product does (H264FileSource) and compares. For clips too big to commit, such as the pan
# clips of scripts/make-decode-clip.sh (docs/video.md).
# Usage (from anywhere):
#   scripts/compare-decode-luma.sh CLIP.h264 [--high]    (--high: allow a High-profile clip)
# Needs: ffmpeg (Debian: apt-get install ffmpeg).
set -euo pipefail
cd "$(dirname "$0")/.."
clip=${1:?usage: scripts/compare-decode-luma.sh CLIP.h264 [--high]}
[[ -f $clip ]] || { echo "no such clip: $clip" >&2; exit 1; }
command -v ffmpeg >/dev/null || { echo "missing ffmpeg: apt-get install -y ffmpeg" >&2; exit 1; }
crc=target/luma-crc/$(basename "$clip" .h264).luma-crc32
mkdir -p "$(dirname "$crc")"
ffmpeg -hide_banner -loglevel error -nostdin -y -threads 1 -i "$clip" -vf extractplanes=y \
    -f framehash -hash crc32 "$crc"
echo "FFmpeg: $(grep -vc '^#' "$crc") frames of $clip -> $crc"
high=()
[[ ${2:-} == --high ]] && high=(HOPDRONE_LUMA_HIGH=1)
env HOPDRONE_LUMA_CLIP="$(realpath "$clip")" HOPDRONE_LUMA_CRC="$(realpath "$crc")" "${high[@]}" \
    cargo test --release --test video -- --ignored --exact decoded_luma_is_ffmpegs_on_a_clip_given_by_hand --nocapture

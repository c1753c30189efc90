#!/usr/bin/env bash
# The pictures of docs/detection.md's "What is still missed": for each marker of both real-photo sets
# that the default detector misses, the `hopdrone detect --debug-dir` candidates picture (full
# resolution; orange = quad candidates, green = accepted, red = rejected) and the threshold
# picture of the search image, cropped around the marker and scaled up, side by side.
#
# Usage: scripts/detection-miss-pictures.sh [OUT_DIR]   (default docs/detection)
# Needs ffmpeg and a release build (cargo build --release). The misses and their positions come
# from `hopdrone experiment photos --misses`; rerun that after a detector change and update the
# list below.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-docs/detection}
bin=target/release/hopdrone
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$out"

# name  set/photo  grid  centre-x centre-y  crop side (full-resolution px)
misses=(
  "IMG_1409-id11  realphotos/swatbotics/IMG_1409.JPG              6x6 429 250 100"
  "clipboard01    realphotos/swatbotics/clipboard01.png           6x6 188  66  72"
  "test_image     realphotos/duckietown/test_image.png            6x6 319  99  64"
  "tello-4205     realphotos/tello/4205.png                       6x6 334 641 200"
  "shadowaruco_1-id244 realphotos2/AVAuco_deeparuco/shadowaruco_1.png 6x6 520 370 110"
  "shadowaruco_3  realphotos2/AVAuco_deeparuco/shadowaruco_3.png   6x6 410 280 380"
  "external_camera1 realphotos2/tier4_CalibrationTools/external_camera1.jpg 6x6 200 545 300"
  "external_camera2-id27 realphotos2/tier4_CalibrationTools/external_camera2.jpg 4x4 548 460 100"
  "external_camera5 realphotos2/tier4_CalibrationTools/external_camera5.jpg 6x6 515 630 180"
  "ground_tag-id84 realphotos2/tier4_CalibrationTools/ground_tag.jpg 6x6 316  57 140"
)

for m in "${misses[@]}"; do
  read -r name photo grid cx cy side <<<"$m"
  stem=$(basename "${photo%.*}")
  dir="$tmp/$name"
  "$bin" detect --grid "$grid" --debug-dir "$dir" "testdata/$photo" >/dev/null
  cand="$dir/$stem-0000-5-candidates.png"
  thr="$dir/$stem-0000-3-threshold.png"
  fw=$(ffprobe -v error -show_entries stream=width -of csv=p=0 "$cand")
  tw=$(ffprobe -v error -show_entries stream=width -of csv=p=0 "$thr")
  d=$((fw / tw)) # the search image's decimation
  x=$((cx - side / 2)); y=$((cy - side / 2))
  ((x < 0)) && x=0
  ((y < 0)) && y=0
  scale=$((256 / side)); ((scale < 1)) && scale=1
  ffmpeg -v error -y -i "$cand" -i "$thr" -filter_complex \
    "[0]crop=$side:$side:$x:$y,scale=$((side * scale)):$((side * scale)):flags=neighbor[a];\
     [1]crop=$((side / d)):$((side / d)):$((x / d)):$((y / d)),scale=$((side * scale)):$((side * scale)):flags=neighbor,format=rgb24[b];\
     [a][b]hstack" -frames:v 1 "$out/miss-$name.png"
  echo "wrote $out/miss-$name.png"
done

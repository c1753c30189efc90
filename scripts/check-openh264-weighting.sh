#!/usr/bin/env bash
# Checks our rewrite of openh264's weighted prediction (vendor/openh264-sys2.patch) against the
# formulas of the original code, pixel by pixel: every luma/chroma denominator 0-7, every weight
# -128..128 (plus a few outside, which take the int32_t path), every offset -128..127 (plus a few
# outside), block sizes 16x16 down to 2x2 inside a wider stride (pixels outside the block must
# not change); each single-weight case once with all 256 pixel values. Bi-prediction: every pair
# of weights in the same range with random offsets and pixels. The plain average: random blocks.
# It compiles the functions straight out of the vendored rec_mb.cpp at -O3 (what cargo's
# release profile gives cc), -O3 -mavx2, -O2 and -O0, so vectorised and scalar code both agree.
# Usage: scripts/check-openh264-weighting.sh      Needs: g++ (or CXX=...).
set -euo pipefail
cd "$(dirname "$0")/.."
src=vendor/openh264-sys2/upstream/codec/decoder/core/src/rec_mb.cpp
out=target/check-openh264-weighting
mkdir -p "$out"
# WeightPlaneT/WeightPlane, BiWeightPlaneT/BiWeightPlane and BiAveragePlane, as they are.
tr -d '\r' <"$src" | awk '
/^template <typename T>$/ {p=1}
/^static void WeightPrediction/ {p=0}
/^template <typename W>$/ {p=1}
/^static void BiWeightPrediction/ {p=0}
/^static void BiAveragePlane/ {p=1}
/^static void BiPrediction/ {p=0}
p' >"$out/functions.inc"
grep -q BiAveragePlane "$out/functions.inc" || { echo "the weighting functions are not in $src (is the patch applied?)" >&2; exit 1; }
for flags in "-O3" "-O3 -mavx2" "-O2" "-O0"; do
    [[ $flags == *avx2* ]] && ! grep -q avx2 /proc/cpuinfo && continue
    ${CXX:-g++} $flags -I"$out" -o "$out/check" scripts/check-openh264-weighting.cpp
    echo "${CXX:-g++} $flags:"
    "$out/check"
done

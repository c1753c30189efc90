#!/usr/bin/env bash
# Checks a built hopdrone binary: it runs (--version), reads a marker it rendered itself
# (render marker -> PNG -> detect --json, bits compared), and decodes H.264 with openh264's
# assembly kernels (`bench decode` on a testdata clip must report "simd": true; every shipped
# build has them). Usage:
#   scripts/check-binary.sh BINARY [RUNNER...]     e.g. RUNNER = qemu-aarch64 -L /usr/aarch64-linux-gnu
set -euo pipefail
clip=$(cd "$(dirname "$0")/.." && pwd)/testdata/markers-main.h264
bin=$1
shift
run=("$@" "$bin")
bits="1001100011 0100111110 0000111011 1010110010 0001010110 1110000100 0011110111 0100110100 0111001100 0011010110"
want=${bits// /}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

version=$("${run[@]}" --version)
echo "  --version: $version"
[[ $version == hopdrone\ * ]] || { echo "FAIL: unexpected --version output" >&2; exit 1; }

"${run[@]}" -q render marker --bits "$bits" --size-mm 60 --dpi 100 -o "$tmp/x.png"
json=$("${run[@]}" detect "$tmp/x.png" --json)
if [[ $json != *"\"bits\":\"$want\""* ]]; then
    echo "FAIL: the rendered marker was not read back; detect printed: $json" >&2
    exit 1
fi
echo "  render marker + detect --json: marker read back, bits match"

decode=$("${run[@]}" bench decode "$clip" --passes 1 --json)
if [[ $decode != *'"simd":true'* ]]; then
    echo "FAIL: openh264 in $bin has no SIMD kernels; bench decode printed: $decode" >&2
    echo "      (if nasm was installed after openh264 was first compiled in this target folder:" >&2
    echo "       cargo clean -p openh264-sys2 -p hopdrone with the same --target/--profile, then rebuild)" >&2
    exit 1
fi
echo "  bench decode: openh264 decodes with its SIMD kernels ($(grep -o '"asm":"[a-z]*"' <<<"$decode"))"

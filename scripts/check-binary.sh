#!/usr/bin/env bash
# Checks a built hopdrone binary: it runs (--version) and reads a marker it rendered itself
# (render marker -> PNG -> detect --json, bits compared). Usage:
#   scripts/check-binary.sh BINARY [RUNNER...]     e.g. RUNNER = qemu-aarch64 -L /usr/aarch64-linux-gnu
set -euo pipefail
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

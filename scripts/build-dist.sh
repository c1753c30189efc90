#!/usr/bin/env bash
# The binary to ship on x86-64 Linux: `cargo build --profile dist` (fat LTO, one codegen unit,
# stripped) with openh264's NASM kernels, then checked (scripts/check-binary.sh: it runs, reads
# a rendered marker, and decodes with SIMD). Usage (from anywhere):
#   scripts/build-dist.sh
# Output: target/dist/hopdrone (dynamically linked against glibc and libstdc++; for a fully
# static binary use scripts/build-static.sh).
# Needs: nasm. Without it openh264 silently builds as plain C++ (no SIMD in decoder or
# encoder), so this script refuses instead.
set -euo pipefail
cd "$(dirname "$0")/.."
out=target/dist/hopdrone
case $(uname -m) in
    x86_64 | i?86)
        command -v "${NASM:-nasm}" >/dev/null ||
            { echo "missing nasm (openh264's SIMD kernels, which shipped builds must have): apt-get install -y nasm" >&2; exit 1; } ;;
esac
unset OPENH264_NO_ASM  # shipped builds always have openh264's assembly
cargo build --profile dist --bin hopdrone
echo "built $out ($(stat -c %s "$out") bytes)"
echo "checking $out"
scripts/check-binary.sh "$out"
echo "OK: $out works and decodes with SIMD"

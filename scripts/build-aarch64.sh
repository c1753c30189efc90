#!/usr/bin/env bash
# Cross-builds hopdrone for a Raspberry Pi (aarch64 Linux, 64-bit Raspberry Pi OS / Debian 12)
# and checks the result under qemu-aarch64: it runs and reads a marker it rendered itself.
# Usage (from anywhere):
#   scripts/build-aarch64.sh             # profile dist, dynamically linked against glibc 2.36
#   STATIC=1 scripts/build-aarch64.sh    # fully static (as scripts/build-static.sh)
#   PROFILE=release scripts/build-aarch64.sh
# Output: target/aarch64-unknown-linux-gnu/$PROFILE/hopdrone
#
# Needs (Debian 12):
#   rustup target add aarch64-unknown-linux-gnu
#   apt-get install -y gcc-aarch64-linux-gnu g++-aarch64-linux-gnu qemu-user
# openh264 has no x86 NASM on this target; its C++ builds with the NEON (arm64 .S) kernels,
# which the check confirms (`bench decode` under qemu must report "simd": true).
set -euo pipefail
cd "$(dirname "$0")/.."
profile=${PROFILE:-dist}
target=aarch64-unknown-linux-gnu
out=target/$target/$profile/hopdrone
sysroot=/usr/aarch64-linux-gnu

rustup target list --installed 2>/dev/null | grep -qx $target ||
    { echo "missing Rust target: rustup target add $target" >&2; exit 1; }
for t in aarch64-linux-gnu-gcc aarch64-linux-gnu-g++ qemu-aarch64; do
    command -v $t >/dev/null ||
        { echo "missing $t: apt-get install -y gcc-aarch64-linux-gnu g++-aarch64-linux-gnu qemu-user" >&2; exit 1; }
done

unset RUSTFLAGS CARGO_ENCODED_RUSTFLAGS  # they would override the target flags below
unset OPENH264_NO_ASM                    # shipped builds always have openh264's assembly
export CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_LINKER=aarch64-linux-gnu-gcc
export CC_aarch64_unknown_linux_gnu=aarch64-linux-gnu-gcc
export CXX_aarch64_unknown_linux_gnu=aarch64-linux-gnu-g++
export AR_aarch64_unknown_linux_gnu=aarch64-linux-gnu-ar
if [[ ${STATIC:-0} == 1 ]]; then
    export CXXSTDLIB_aarch64_unknown_linux_gnu=
    export CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_RUSTFLAGS="-C target-feature=+crt-static -C link-arg=-l:libstdc++.a"
fi
cargo build --profile "$profile" --target "$target" --bin hopdrone

echo "built $out ($(stat -c %s "$out") bytes)"
file "$out" 2>/dev/null | sed 's/^/  file: /' || true
echo "checking $out under qemu-aarch64"
scripts/check-binary.sh "$out" qemu-aarch64 -L "$sysroot"
echo "OK: $out runs under qemu-aarch64"

#!/usr/bin/env bash
# A fully static Linux x86-64 hopdrone: glibc with +crt-static, and libstdc++ linked
# statically for openh264's C++ code, with openh264's NASM kernels. Then checks it: it runs,
# reads a rendered marker, decodes with SIMD, and `ldd` calls it not a dynamic executable. Usage (from anywhere):
#   scripts/build-static.sh            # profile dist (fat LTO, stripped)
#   PROFILE=release scripts/build-static.sh
# Output: target/x86_64-unknown-linux-gnu/$PROFILE/hopdrone
#
# Why each piece:
# - `--target` is given explicitly so RUSTFLAGS reach only the target, not build scripts and
#   proc macros (which must stay dynamic host programs).
# - CXXSTDLIB set but empty stops the cc crate from emitting `-l stdc++` (a dynamic libstdc++);
#   `-l:libstdc++.a` at the end of the link line supplies it statically instead.
# - Needs: gcc, g++, and the static libraries libc.a (libc6-dev) and libstdc++.a (libstdc++-12-dev),
#   all in Debian's build-essential; and nasm, for openh264's SIMD kernels: without it openh264
#   would silently build as plain C++, so the script refuses.
set -euo pipefail
cd "$(dirname "$0")/.."
profile=${PROFILE:-dist}
target=x86_64-unknown-linux-gnu
out=target/$target/$profile/hopdrone

for lib in libc.a libstdc++.a; do
    p=$(gcc -print-file-name=$lib)
    [[ -f $p ]] || { echo "missing $lib: apt-get install build-essential (libc6-dev, libstdc++-12-dev)" >&2; exit 1; }
done

command -v "${NASM:-nasm}" >/dev/null ||
    { echo "missing nasm (openh264's SIMD kernels, which shipped builds must have): apt-get install -y nasm" >&2; exit 1; }

unset RUSTFLAGS CARGO_ENCODED_RUSTFLAGS  # they would override the target flags below
unset OPENH264_NO_ASM                    # shipped builds always have openh264's assembly
export CXXSTDLIB=
export CARGO_TARGET_X86_64_UNKNOWN_LINUX_GNU_RUSTFLAGS="-C target-feature=+crt-static -C link-arg=-l:libstdc++.a"
cargo build --profile "$profile" --target "$target" --bin hopdrone

echo "built $out ($(stat -c %s "$out") bytes)"
echo "checking $out"
ldd_out=$(ldd "$out" 2>&1 || true)
echo "  ldd: $ldd_out"
if [[ $ldd_out != *"not a dynamic executable"* && $ldd_out != *"statically linked"* ]]; then
    echo "FAIL: ldd finds dynamic dependencies" >&2
    exit 1
fi
file "$out" 2>/dev/null | sed 's/^/  file: /' || true
scripts/check-binary.sh "$out"
echo "OK: $out is static and works"

#!/usr/bin/env bash
# Recreates vendor/openh264-sys2/ (used through [patch.crates-io] in Cargo.toml, fuzz/Cargo.toml
# and benches/peers/Cargo.toml) from the published openh264-sys2 crate, then applies our patch
# vendor/openh264-sys2.patch (faster weighted prediction in openh264's decoder: docs/video.md,
# "What is patched in openh264, and why").
#
# The copy is the published .crate byte for byte, less what its build.rs never reads: the
# upstream console programs (upstream/codec/console) and a Visual Studio project
# (upstream/codec/processing/build). Everything under the four roots build.rs globs
# (upstream/codec/{common,processing,decoder,encoder}: every .cpp, .asm and .S) and the API
# headers stay, as do the licences (upstream/LICENSE: openh264's BSD-2-Clause; the crate is
# BSD-2-Clause too, Cargo.toml `license`).
#
# Usage (from anywhere):
#   scripts/vendor-openh264.sh            recreate the tree and apply the patch
#   scripts/vendor-openh264.sh --pristine recreate the tree without the patch
# Then `cargo build` rebuilds openh264 (the patched build.rs tells cargo to watch upstream/).
# To change the patch or move to a new openh264-sys2 version, see docs/video.md ("Updating the
# vendored copy"): VERSION and SHA256 below (the `checksum` Cargo.lock had for that version)
# name the published crate.
# The .crate comes from cargo's own download cache; when it is not there, cargo fetches it
# (a throw-away manifest depending on exactly this version), so only crates.io is needed.
# Needs: cargo, tar, sha256sum, patch.
set -euo pipefail
cd "$(dirname "$0")/.."
VERSION=0.9.9
SHA256=414f5bd53da84e126dc9449eb6f0003bb6994b2de63c48119b0c9b7a8b28086a
dest=vendor/openh264-sys2
patchfile=vendor/openh264-sys2.patch
cargo_home=${CARGO_HOME:-$HOME/.cargo}

find_crate() {
    compgen -G "$cargo_home/registry/cache/*/openh264-sys2-$VERSION.crate" | head -1 || true
}
crate=$(find_crate)
if [[ -z $crate ]]; then
    tmp=$(mktemp -d)
    trap 'rm -rf "$tmp"' EXIT
    mkdir -p "$tmp/src"
    printf '[package]\nname = "fetch-openh264-sys2"\nversion = "0.0.0"\nedition = "2021"\n[dependencies]\nopenh264-sys2 = { version = "=%s", default-features = false }\n' \
        "$VERSION" >"$tmp/Cargo.toml"
    touch "$tmp/src/lib.rs"
    cargo fetch --manifest-path "$tmp/Cargo.toml" >&2
    crate=$(find_crate)
    [[ -n $crate ]] || { echo "cargo fetched openh264-sys2 $VERSION but its .crate is not under $cargo_home/registry/cache" >&2; exit 1; }
fi
echo "$SHA256  $crate" | sha256sum -c --quiet - ||
    { echo "$crate is not the published openh264-sys2 $VERSION (sha256 differs): delete it and run again" >&2; exit 1; }

rm -rf "$dest"
mkdir -p "$dest"
tar -xzf "$crate" -C "$dest" --strip-components=1
rm -rf "$dest/upstream/codec/console" "$dest/upstream/codec/processing/build"
if [[ ${1:-} != --pristine && -f $patchfile ]]; then
    # The patch keeps openh264's CRLF line ends where its files have them: apply it as bytes.
    patch -p1 -d "$dest" --no-backup-if-mismatch --quiet <"$patchfile"
    echo "vendored openh264-sys2 $VERSION into $dest with $patchfile"
else
    echo "vendored openh264-sys2 $VERSION into $dest, unpatched"
fi

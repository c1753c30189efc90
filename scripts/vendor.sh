#!/usr/bin/env bash
# Recreates a vendored crate under vendor/ (used through [patch.crates-io] in Cargo.toml,
# fuzz/Cargo.toml and benches/peers/Cargo.toml) from the published .crate, then applies our
# patch vendor/CRATE.patch. Two crates are vendored, each for one reviewable speed patch:
#
# - openh264-sys2: faster weighted prediction in openh264's decoder (docs/video.md, "What is
#   patched in openh264, and why"). The copy is the published .crate less what its build.rs
#   never reads: the upstream console programs (upstream/codec/console) and a Visual Studio
#   project (upstream/codec/processing/build). Everything under the four roots build.rs globs
#   (upstream/codec/{common,processing,decoder,encoder}: every .cpp, .asm and .S) and the API
#   headers stay, as do the licences (upstream/LICENSE: openh264's BSD-2-Clause; the crate is
#   BSD-2-Clause too, Cargo.toml `license`).
# - imageproc: a faster find_contours with the same output (docs/detection.md, "What is patched
#   in imageproc, and why"). The copy is the published .crate byte for byte (MIT, LICENSE).
#
# Usage (from anywhere):
#   scripts/vendor.sh CRATE             recreate vendor/CRATE and apply vendor/CRATE.patch
#   scripts/vendor.sh CRATE --pristine  recreate it without the patch
# Then `cargo build` rebuilds it. To change a patch or move to a new version, see docs/video.md
# ("Updating the vendored copy"): VERSION and SHA256 below (the `checksum` Cargo.lock had for
# that version) name the published crate.
# The .crate comes from cargo's own download cache; when it is not there, cargo fetches it
# (a throw-away manifest depending on exactly this version), so only the registry is needed.
# Needs: cargo, tar, sha256sum, patch.
set -euo pipefail
cd "$(dirname "$0")/.."
name=${1:-}
mode=${2:-}
case $name in
    openh264-sys2)
        VERSION=0.9.9
        SHA256=414f5bd53da84e126dc9449eb6f0003bb6994b2de63c48119b0c9b7a8b28086a
        prune=(upstream/codec/console upstream/codec/processing/build)
        ;;
    imageproc)
        VERSION=0.27.0
        SHA256=c7b27bc0867dc40df08deb53d6e96342db6e0702e7ae33ed09a4eba33e594b05
        prune=()
        ;;
    *)
        echo "usage: scripts/vendor.sh openh264-sys2|imageproc [--pristine]" >&2
        exit 2
        ;;
esac
if [[ -n $mode && $mode != --pristine ]]; then
    echo "vendor: unknown argument $mode (only --pristine)" >&2
    exit 2
fi
dest=vendor/$name
patchfile=vendor/$name.patch
cargo_home=${CARGO_HOME:-$HOME/.cargo}

find_crate() {
    compgen -G "$cargo_home/registry/cache/*/$name-$VERSION.crate" | head -1 || true
}
crate=$(find_crate)
if [[ -z $crate ]]; then
    tmp=$(mktemp -d)
    trap 'rm -rf "$tmp"' EXIT
    mkdir -p "$tmp/src"
    printf '[package]\nname = "fetch-%s"\nversion = "0.0.0"\nedition = "2021"\n[dependencies]\n%s = { version = "=%s", default-features = false }\n' \
        "$name" "$name" "$VERSION" >"$tmp/Cargo.toml"
    touch "$tmp/src/lib.rs"
    cargo fetch --manifest-path "$tmp/Cargo.toml" >&2
    crate=$(find_crate)
    [[ -n $crate ]] || { echo "cargo fetched $name $VERSION but its .crate is not under $cargo_home/registry/cache" >&2; exit 1; }
fi
echo "$SHA256  $crate" | sha256sum -c --quiet - ||
    { echo "$crate is not the published $name $VERSION (sha256 differs): delete it and run again" >&2; exit 1; }

rm -rf "$dest"
mkdir -p "$dest"
tar -xzf "$crate" -C "$dest" --strip-components=1
for p in "${prune[@]}"; do
    rm -rf "${dest:?}/$p"
done
if [[ $mode != --pristine && -f $patchfile ]]; then
    # openh264's patch keeps its CRLF line ends where its files have them: apply it as bytes.
    patch -p1 -d "$dest" --no-backup-if-mismatch --quiet <"$patchfile"
    echo "vendored $name $VERSION into $dest with $patchfile"
else
    echo "vendored $name $VERSION into $dest, unpatched"
fi

#!/usr/bin/env bash
# The measurement behind video::nal on h264-reader (docs/video.md): the old hand-written
# splitter (commit 2ccf7ba), the current NalSplitter and bare h264-reader AnnexBReader split the
# same clips (in 1460-byte pieces, as datagrams, and larger); their units must be equal. Then,
# with valgrind installed, instruction counts of one pass each on the first clip.
# Usage (from anywhere): scripts/compare-nal-splitter.sh [CLIP.h264...]
#   (default: the clip of scripts/make-decode-clip.sh and the testdata clips)
set -euo pipefail
cd "$(dirname "$0")/.."
dir=target/nal-compare
mkdir -p "$dir/src"
cp scripts/nal-compare/main.rs "$dir/src/main.rs"
git show 2ccf7ba:src/video/nal.rs >"$dir/src/old_nal.rs"
cp src/video/nal.rs "$dir/src/new_nal.rs"
cat >"$dir/Cargo.toml" <<'TOML'
[package]
name = "nal-compare"
version = "0.0.0"
edition = "2021"
publish = false
[workspace]
[dependencies]
h264-reader = "0.8"
log = "0.4"
[profile.release]
debug = "line-tables-only"
TOML
clips=("$@")
if [[ ${#clips[@]} -eq 0 ]]; then
    [[ -f target/decode-clip/pan-960x720.h264 ]] || scripts/make-decode-clip.sh >&2
    clips=(target/decode-clip/pan-960x720.h264 testdata/markers-{baseline,main,high}.h264)
fi
cargo build --release -q --manifest-path "$dir/Cargo.toml" --target-dir "$dir/target"
bin=$dir/target/release/nal-compare
"$bin" "${clips[@]}"
if command -v valgrind >/dev/null; then
    ONCE=1460 valgrind --tool=callgrind --callgrind-out-file="$dir/callgrind.out" "$bin" "${clips[0]}" 2>/dev/null
    callgrind_annotate --inclusive=yes "$dir/callgrind.out" 2>/dev/null |
        grep -E 'nal_compare::(old|new|bare) ' | grep -v '=>' | sed 's/^/  instructions, one pass of /'
fi

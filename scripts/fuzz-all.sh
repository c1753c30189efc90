#!/usr/bin/env bash
# Runs every fuzz target (or those named) one after another for a fixed time each and prints
# a table of time, executions and outcome. One process per target (the machine is shared).
# Usage: scripts/fuzz-all.sh [SECONDS] [TARGET...]      (default 60 s, all targets)
# Needs: cargo install cargo-fuzz. The Rust here is stable, so libFuzzer's nightly flags
# (-Zsanitizer=address, sanitizer coverage) are enabled with RUSTC_BOOTSTRAP=1.
# Crashes land in fuzz/artifacts/<target>/; the corpus grows in fuzz/corpus/<target>/ (not
# committed) on top of the committed seeds in fuzz/seeds/<target>/.
set -uo pipefail
cd "$(dirname "$0")/.."
secs=${1:-60}
shift || true
targets=("$@")
if [[ ${#targets[@]} -eq 0 ]]; then
    mapfile -t targets < <(RUSTC_BOOTSTRAP=1 cargo fuzz list)
fi
export RUSTC_BOOTSTRAP=1
logs=fuzz/target/logs
mkdir -p "$logs"
RUSTC_BOOTSTRAP=1 cargo fuzz build || exit 1
printf '%-16s %8s %12s  %s\n' target seconds executions result
fail=0
for t in "${targets[@]}"; do
    mkdir -p "fuzz/corpus/$t" "fuzz/seeds/$t"
    start=$(date +%s)
    cargo fuzz run "$t" "fuzz/corpus/$t" "fuzz/seeds/$t" -- \
        -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
        >"$logs/$t.log" 2>&1
    rc=$?
    took=$(( $(date +%s) - start ))
    execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$logs/$t.log" | grep -o '[0-9]*$' | tail -1)
    if [[ $rc -eq 0 ]]; then
        result="no crash"
    else
        result="FAILED (rc $rc): $(grep -m1 -E 'panicked|ERROR: |SUMMARY' "$logs/$t.log" | cut -c1-120); see $logs/$t.log"
        fail=1
    fi
    printf '%-16s %8s %12s  %s\n' "$t" "$took" "${execs:-?}" "$result"
done
exit $fail

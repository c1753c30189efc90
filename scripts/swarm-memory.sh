#!/usr/bin/env bash
# The pilot's own peak memory with N simulated drones, apart from the simulators': the simulated
# EDUs run in one process (niced: they stand in for the drones' own hardware), `hopdrone swarm`
# flies them from another, and each process's peak resident set is printed.
#
# Usage (from the checkout, after `cargo build --release`): scripts/swarm-memory.sh [N] [FPS]
#   N    simulated drones (default 8)     FPS  their cameras' frame rate (default 15)
#   HOPDRONE=path overrides the binary (default target/release/hopdrone).
set -euo pipefail
n=${1:-8}
fps=${2:-15}
[[ $n =~ ^[1-9][0-9]*$ && $fps =~ ^[1-9][0-9]*$ ]] || { echo "swarm-memory: N and FPS are whole numbers from 1" >&2; exit 2; }
bin=${HOPDRONE:-target/release/hopdrone}
[[ -x $bin ]] || { echo "swarm-memory: no $bin: run 'cargo build --release' first" >&2; exit 2; }
[[ -x /usr/bin/time ]] || { echo "swarm-memory: needs GNU time (/usr/bin/time; Debian package 'time')" >&2; exit 2; }
tmp=$(mktemp -d)
sim=
cleanup() { [[ -n $sim ]] && kill "$sim" 2>/dev/null; wait 2>/dev/null; rm -rf "$tmp"; }
trap cleanup EXIT

nice -n 10 "$bin" sim --drones "$n" --fps "$fps" --time-scale 2 >"$tmp/sim.out" 2>"$tmp/sim.err" &
sim=$!
# The simulator prints the swarm file that flies it, then its transcript (lines tagged [dK]).
for _ in $(seq 200); do
    grep -q "^serial = \"0TQSIM$(printf %04d "$n")\"" "$tmp/sim.out" 2>/dev/null && break
    kill -0 "$sim" 2>/dev/null || { cat "$tmp/sim.err" >&2; exit 1; }
    sleep 0.1
done
grep -E '^(\[\[drone\]\]|[a-z_]+ = .*|)$' "$tmp/sim.out" >"$tmp/swarm.toml"
[[ $(grep -c '^\[\[drone\]\]' "$tmp/swarm.toml") == "$n" ]] || { echo "swarm-memory: the simulator printed no swarm file of $n drones" >&2; cat "$tmp/sim.out" "$tmp/sim.err" >&2; exit 1; }

set +e
/usr/bin/time -v "$bin" swarm --drones "$tmp/swarm.toml" --listen 127.0.0.1 >"$tmp/pilot.out" 2>"$tmp/pilot.err"
rc=$?
set -e
sim_hwm=$(awk '/^VmHWM/ {print $2}' "/proc/$sim/status")
pilot_kb=$(awk -F: '/Maximum resident set size/ {gsub(/ /, "", $2); print $2}' "$tmp/pilot.err")
tail -n 1 "$tmp/pilot.out"
awk -v n="$n" -v fps="$fps" -v p="$pilot_kb" -v s="$sim_hwm" -v rc="$rc" 'BEGIN {
    printf "pilot (hopdrone swarm, %d drones at %d fps): peak %.1f MB; exit %d\n", n, fps, p / 1000, rc
    printf "simulators (hopdrone sim --drones %d, one process): peak %.1f MB\n", n, s / 1000
}'
exit "$rc"

#!/usr/bin/env bash
# One recognition (a 10x10 read, 10 patterns, 4 rotations, Hebbian recall) against numpy in the
# same run: scripts/recognize_numpy.py (the same computation, in a throwaway venv under
# target/) and `cargo bench --bench hopfield` (recognize_one/hebbian), one thread each.
# Usage (from anywhere): scripts/bench-recognition.sh
# Needs: python3 with venv, and PyPI for numpy.
set -euo pipefail
cd "$(dirname "$0")/.."
venv=target/peer-venv-numpy
if [[ ! -x $venv/bin/python ]]; then
    python3 -m venv "$venv"
    "$venv/bin/pip" install -q numpy
fi
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
py=$("$venv/bin/python" scripts/recognize_numpy.py src/hopfield/builtin.toml)
echo "$py"
rs=$(cargo bench --bench hopfield -- 'recognize_one/hebbian' --warm-up-time 1 --measurement-time 3 2>/dev/null |
    grep -A1 'recognize_one/hebbian' | grep -o 'time: *\[[^]]*\]')
echo "hopdrone recognize_one/hebbian: $rs"
python3 - "$py" "$rs" "$(cut -d' ' -f1-3 /proc/loadavg)" <<'PY'
import re, sys
numpy_us = float(re.search(r"([0-9.]+) us per recognition", sys.argv[1]).group(1))
lo, mid, hi = re.findall(r"([0-9.]+) (ns|µs|us|ms)", sys.argv[2])[:3]
scale = {"ns": 1e-3, "µs": 1.0, "us": 1.0, "ms": 1e3}
ours = float(mid[0]) * scale[mid[1]]
print(f"load after: {sys.argv[3]}")
print(f"one recognition: hopdrone {ours:.2f} us, numpy {numpy_us:.1f} us -> numpy takes {numpy_us / ours:.0f}x as long")
PY

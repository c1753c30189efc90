#!/usr/bin/env bash
# Checks the live view as a person would see it: runs `hopdrone demo --view` on loopback, loads
# the page in headless Chromium (Debian's, installed with apt-get if missing), saves a
# screenshot, and fails if the camera area stays blank or no transcript line appears, or if the
# demo does not complete its mission while watched.
#
# Usage: scripts/check-view.sh [SCREENSHOT.png] [--moment ready|fire|fire:NAME]
#   default screenshot: target/check-view/view.png; --moment fire[:NAME] waits for a FIRE flash
#   (of NAME) with a marker in the picture (docs/img/view.png: --moment fire:turn).
set -euo pipefail
cd "$(dirname "$0")/.."

shot=target/check-view/view.png
moment=ready
while [ $# -gt 0 ]; do
  case "$1" in
    --moment) moment="$2"; shift 2 ;;
    -*) echo "unknown option $1" >&2; exit 2 ;;
    *) shot="$1"; shift ;;
  esac
done
mkdir -p "$(dirname "$shot")" target/check-view

if ! command -v chromium >/dev/null 2>&1; then
  echo "check-view: installing Debian's chromium"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends chromium >/dev/null
fi

cargo build --release --quiet
log=target/check-view/demo.log
# Time scale 1: the course takes long enough to be watched and photographed mid-flight.
./target/release/hopdrone demo --view 127.0.0.1:0 --time-scale 1 >"$log" 2>&1 &
demo=$!
# Ctrl-C ends the demo (landing first if it flies); TERM if it has not gone in 20 s.
cleanup() {
  kill -INT "$demo" 2>/dev/null || return 0
  for _ in $(seq 200); do kill -0 "$demo" 2>/dev/null || break; sleep 0.1; done
  kill -TERM "$demo" 2>/dev/null || true
  wait "$demo" 2>/dev/null || true
}
trap cleanup EXIT

url=""
for _ in $(seq 300); do
  url=$(sed -n 's/^view: \(http:[^ ]*\)$/\1/p' "$log" | head -n1)
  [ -n "$url" ] && break
  kill -0 "$demo" 2>/dev/null || { cat "$log"; echo "check-view: the demo stopped" >&2; exit 1; }
  sleep 0.1
done
[ -n "$url" ] || { cat "$log"; echo "check-view: the demo printed no view address" >&2; exit 1; }
echo "check-view: demo serving $url"

python3 scripts/check-view.py "$url" "$shot" --moment "$moment"

# Watched by a browser, the demo must still fly the whole course.
for _ in $(seq 600); do
  grep -q '^view: still showing' "$log" && break
  sleep 0.1
done
if ! grep -q '^mission completed and landed' "$log"; then
  cat "$log"
  echo "check-view: FAILED: the watched demo did not complete its mission" >&2
  exit 1
fi
echo "check-view: the watched demo completed its mission; passed"

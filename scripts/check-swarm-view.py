#!/usr/bin/env python3
"""Loads the swarm's grid view in headless Chromium over the DevTools protocol (as
check-view.py does, whose client it uses), waits until every drone's tile has drawn camera
pictures with a recognised marker in the overlay of the picture's own frame (X-Overlay),
checks that no tile was handed another frame's overlay, and saves a screenshot.

Usage: check-swarm-view.py URL SCREENSHOT.png [--marked K] [--timeout S]
  with URL from `hopdrone demo --drones N --view 127.0.0.1:0 --time-scale 0.5` (the page
  opening starts the swarm); --marked K: pictures with a recognised marker each tile must draw
  first (default 5). Prints what it measured; exits 1 when the page never got there or a
  picture came with another frame's overlay.
"""

import argparse
import base64
import importlib.util
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import urllib.request

here = os.path.dirname(os.path.abspath(__file__))
spec = importlib.util.spec_from_file_location("check_view", os.path.join(here, "check-view.py"))
check_view = importlib.util.module_from_spec(spec)
spec.loader.exec_module(check_view)

PROBE = """(() => {
  const tiles = [...document.querySelectorAll('.tile')];
  return JSON.stringify(tiles.map((t) => {
    const c = t.querySelector('canvas').dataset;
    return {
      name: t.querySelector('.name').textContent,
      drawn: +c.framesDrawn || 0,
      marked: +c.marked || 0,
      bare: +c.bare || 0,
      foreign: +c.foreignOverlays || 0,
      badge: t.querySelector('.badge').textContent,
    };
  })); })()"""


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("url")
    ap.add_argument("screenshot")
    ap.add_argument("--marked", type=int, default=5)
    ap.add_argument("--timeout", type=float, default=90)
    ap.add_argument("--chromium", default=shutil.which("chromium") or "chromium")
    a = ap.parse_args()
    profile = tempfile.mkdtemp(prefix="hopdrone-chromium-")
    browser = subprocess.Popen([a.chromium, *check_view.FLAGS, f"--user-data-dir={profile}",
                                "about:blank"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        port_file = os.path.join(profile, "DevToolsActivePort")
        deadline = time.time() + 30
        while not os.path.exists(port_file) or os.path.getsize(port_file) == 0:
            if browser.poll() is not None or time.time() > deadline:
                sys.exit("chromium did not start")
            time.sleep(0.1)
        port = open(port_file).read().split()[0]
        targets = json.load(urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=10))
        ws = next(t for t in targets if t["type"] == "page")["webSocketDebuggerUrl"]
        page = check_view.Page(check_view.WebSocket(ws))
        page.call("Page.enable")
        page.call("Emulation.setDeviceMetricsOverride", width=1400, height=1000,
                  deviceScaleFactor=1, mobile=False)
        page.call("Page.navigate", url=a.url)
        start, tiles = time.time(), []
        while True:
            try:
                tiles = json.loads(page.eval(PROBE))
            except RuntimeError:
                tiles = []  # still about:blank, or the page is loading
            if any(t["foreign"] for t in tiles):
                print(f"check-swarm-view: FAILED: a picture came with another frame's overlay: {tiles}")
                sys.exit(1)
            if tiles and all(t["marked"] >= a.marked for t in tiles):
                break
            if time.time() - start > a.timeout:
                print(f"check-swarm-view: FAILED: after {a.timeout:.0f} s the page shows {tiles}")
                sys.exit(1)
            time.sleep(0.1)
        shot = base64.b64decode(page.call("Page.captureScreenshot", format="png")["data"])
        with open(a.screenshot, "wb") as f:
            f.write(shot)
        for t in tiles:
            print(f"check-swarm-view: {t['name']}: {t['drawn']} pictures drawn, {t['marked']} with a "
                  f"recognised marker, {t['bare']} without an overlay, '{t['badge']}'")
        print(f"check-swarm-view: screenshot {a.screenshot}; ok")
    finally:
        check_view.close_browser(browser, profile)


if __name__ == "__main__":
    main()

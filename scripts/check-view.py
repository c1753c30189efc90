#!/usr/bin/env python3
"""Loads hopdrone's live view in headless Chromium, waits until the page shows the camera and the
transcript, saves a screenshot and checks it: the camera area must not be blank.

Chromium's own `--screenshot` is taken at the load event (before the first camera frame) and
`--virtual-time-budget` never ends while the page's streams stay open, so this drives Chromium
over the DevTools protocol instead: a WebSocket client in the standard library, nothing to install.

Usage: check-view.py URL SCREENSHOT.png [--moment ready|fire|fire:NAME] [--timeout S]
  ready:     as soon as a camera frame is drawn and a transcript line shown;
  fire:      also wait for a FIRE flash with a recognised marker in the picture (for the docs);
  fire:NAME: the same, for the pattern NAME.
Prints what it measured; exits 1 when a check fails.
"""

import argparse
import base64
import json
import os
import shutil
import socket
import struct
import subprocess
import sys
import tempfile
import time
import urllib.request
import zlib

FLAGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--hide-scrollbars", "--window-size=1280,800", "--remote-debugging-port=0",
    "--remote-allow-origins=*",
]


class WebSocket:
    """Just enough of RFC 6455 for the DevTools protocol on loopback: text frames, masked out."""

    def __init__(self, url):
        assert url.startswith("ws://")
        hostport, path = url[5:].split("/", 1)
        host, port = hostport.rsplit(":", 1)
        self.sock = socket.create_connection((host, int(port)), timeout=30)
        key = base64.b64encode(os.urandom(16)).decode()
        self.sock.sendall((
            f"GET /{path} HTTP/1.1\r\nHost: {hostport}\r\nUpgrade: websocket\r\n"
            f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n\r\n"
        ).encode())
        head = b""
        while b"\r\n\r\n" not in head:
            chunk = self.sock.recv(4096)
            if not chunk:
                raise RuntimeError("DevTools closed the connection during the handshake")
            head += chunk
        head, self.buf = head.split(b"\r\n\r\n", 1)
        if b" 101 " not in head.split(b"\r\n", 1)[0]:
            raise RuntimeError("DevTools refused the WebSocket: " + head.decode(errors="replace"))

    def _read(self, n):
        while len(self.buf) < n:
            chunk = self.sock.recv(1 << 16)
            if not chunk:
                raise RuntimeError("DevTools closed the connection")
            self.buf += chunk
        out, self.buf = self.buf[:n], self.buf[n:]
        return out

    def send(self, text):
        data = text.encode()
        head = bytes([0x81])
        n = len(data)
        if n < 126:
            head += bytes([0x80 | n])
        elif n < 1 << 16:
            head += bytes([0x80 | 126]) + struct.pack(">H", n)
        else:
            head += bytes([0x80 | 127]) + struct.pack(">Q", n)
        mask = os.urandom(4)
        self.sock.sendall(head + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(data)))

    def recv(self):
        message = b""
        while True:
            b0, b1 = self._read(2)
            n = b1 & 0x7F
            if n == 126:
                n = struct.unpack(">H", self._read(2))[0]
            elif n == 127:
                n = struct.unpack(">Q", self._read(8))[0]
            mask = self._read(4) if b1 & 0x80 else None
            data = self._read(n)
            if mask:
                data = bytes(b ^ mask[i % 4] for i, b in enumerate(data))
            opcode = b0 & 0x0F
            if opcode == 8:
                raise RuntimeError("DevTools closed the WebSocket")
            if opcode in (0, 1, 2):
                message += data
                if b0 & 0x80:
                    return message.decode()


class Page:
    def __init__(self, ws):
        self.ws, self.next_id = ws, 0

    def call(self, method, **params):
        self.next_id += 1
        self.ws.send(json.dumps({"id": self.next_id, "method": method, "params": params}))
        while True:
            reply = json.loads(self.ws.recv())
            if reply.get("id") == self.next_id:
                if "error" in reply:
                    raise RuntimeError(f"{method}: {reply['error']}")
                return reply["result"]

    def eval(self, expression):
        r = self.call("Runtime.evaluate", expression=expression, returnByValue=True)
        if "exceptionDetails" in r:
            raise RuntimeError(f"page script failed: {r['exceptionDetails']}")
        return r["result"].get("value")


def png_pixels(data):
    """Decodes an 8-bit RGB or RGBA PNG (what Chromium writes) into (width, height, channels, rows)."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, width = 8, b"", None
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and colour in (2, 6), f"PNG depth {depth} colour type {colour}"
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, prev = [], bytearray(stride)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = prev[i]
            c = prev[i - channels] if i >= channels else 0
            if f == 1:
                line[i] = (line[i] + a) & 0xFF
            elif f == 2:
                line[i] = (line[i] + b) & 0xFF
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 0xFF
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 0xFF
        rows.append(line)
        prev = line
    return width, height, channels, rows


def area_stats(png, rect):
    """Luminance mean, standard deviation and the share of pixels brighter than near-black, over
    the camera's rectangle (x, y, w, h in screenshot pixels), sampled every 4th pixel."""
    width, height, ch, rows = png_pixels(png)
    x0, y0, w, h = rect
    vals = []
    for y in range(max(0, y0), min(height, y0 + h), 4):
        row = rows[y]
        for x in range(max(0, x0), min(width, x0 + w), 4):
            r, g, b = row[x * ch], row[x * ch + 1], row[x * ch + 2]
            vals.append(0.299 * r + 0.587 * g + 0.114 * b)
    n = len(vals)
    mean = sum(vals) / n
    sd = (sum((v - mean) ** 2 for v in vals) / n) ** 0.5
    lit = sum(v > 40 for v in vals) / n
    return mean, sd, lit, n


def close_browser(browser, profile):
    """Ends the headless browser (killed if it does not go in 10 s) and removes its profile."""
    browser.terminate()
    try:
        browser.wait(timeout=10)
    except subprocess.TimeoutExpired:
        browser.kill()
    shutil.rmtree(profile, ignore_errors=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("url")
    ap.add_argument("screenshot")
    ap.add_argument("--moment", default="ready", help="ready, fire or fire:NAME")
    ap.add_argument("--timeout", type=float, default=90)
    ap.add_argument("--chromium", default=shutil.which("chromium") or "chromium")
    a = ap.parse_args()
    if a.moment != "ready" and a.moment != "fire" and not a.moment.startswith("fire:"):
        sys.exit(f"--moment must be ready, fire or fire:NAME, not '{a.moment}'")
    wanted = a.moment[5:] if a.moment.startswith("fire:") else None

    profile = tempfile.mkdtemp(prefix="hopdrone-chromium-")
    browser = subprocess.Popen([a.chromium, *FLAGS, f"--user-data-dir={profile}", "about:blank"],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        port_file = os.path.join(profile, "DevToolsActivePort")
        deadline = time.time() + 30
        while not os.path.exists(port_file) or os.path.getsize(port_file) == 0:
            if browser.poll() is not None or time.time() > deadline:
                sys.exit("chromium did not start (is it installed? scripts/check-view.sh installs it)")
            time.sleep(0.1)
        port = open(port_file).read().split()[0]
        targets = json.load(urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=10))
        page = Page(WebSocket(next(t for t in targets if t["type"] == "page")["webSocketDebuggerUrl"]))
        page.call("Page.enable")
        # A laptop's window, whatever the headless window's own size.
        page.call("Emulation.setDeviceMetricsOverride", width=1280, height=800,
                  deviceScaleFactor=1, mobile=False)
        page.call("Page.navigate", url=a.url)

        # Until the page has loaded, the probe sees about:blank and reports nothing drawn.
        probe = """(() => { const cam = document.getElementById('cam');
          if (!cam) return JSON.stringify({drawn: 0, lines: 0, rect: '', status: 'loading'});
          return JSON.stringify({
            drawn: +cam.dataset.framesDrawn || 0,
            lines: document.querySelectorAll('#transcript li').length,
            rect: cam.dataset.rect || '',
            status: document.getElementById('status').textContent,
            fire: typeof fire !== 'undefined' && fire !== null
                  && performance.now() - fire.at > 250 && performance.now() - fire.at < 1200
                  ? fire.name : null,
            marker: typeof shown !== 'undefined' && shown !== null && frames.has(shown.frame)
                  && frames.get(shown.frame).sightings.some(s => s.name !== null),
          }); })()"""
        start, seen = time.time(), {}
        while True:
            seen = json.loads(page.eval(probe))
            ready = seen["drawn"] > 0 and seen["lines"] > 0 and seen["rect"]
            fired = seen.get("fire") and (wanted is None or seen["fire"] == wanted)
            if ready and (a.moment == "ready" or (fired and seen["marker"])):
                break
            if time.time() - start > a.timeout:
                print(f"check-view: FAILED: after {a.timeout:.0f} s the page shows {seen}")
                sys.exit(1)
            time.sleep(0.1)
        shot = base64.b64decode(page.call("Page.captureScreenshot", format="png")["data"])
        with open(a.screenshot, "wb") as f:
            f.write(shot)
        rect = [int(v) for v in seen["rect"].split(",")]
        mean, sd, lit, n = area_stats(shot, rect)
        print(f"check-view: {seen['drawn']} camera frames drawn, {seen['lines']} transcript lines, "
              f"status '{seen['status']}'")
        print(f"check-view: camera area {rect[2]}x{rect[3]} at ({rect[0]},{rect[1]}): "
              f"mean {mean:.0f}, sd {sd:.0f}, {lit * 100:.0f} % lit ({n} samples)")
        print(f"check-view: screenshot {a.screenshot}")
        if sd < 10 or lit < 0.2:
            print("check-view: FAILED: the camera area is blank")
            sys.exit(1)
        print("check-view: ok")
    finally:
        close_browser(browser, profile)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Writes the fuzz seed corpus (fuzz/seeds/<target>/) from real inputs: the x264 clips in
testdata/, the SDK's documented state and reply texts, the built-in pattern file, mission and
scenario examples from the module docs, and a rendered-like 10x10 marker for the detector.
Run from the repository root: python3 scripts/fuzz-seeds.py (stdlib only)."""
import os

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SEEDS = os.path.join(ROOT, "fuzz", "seeds")


def put(target, name, data):
    d = os.path.join(SEEDS, target)
    os.makedirs(d, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def clip(name):
    with open(os.path.join(ROOT, "testdata", name), "rb") as f:
        return f.read()


base, main = clip("markers-baseline.h264"), clip("markers-main.h264")
high = clip("markers-high.h264")
# Start of the second slice of the baseline clip: SPS, PPS, SEI, then the whole IDR.
idr_end = base.find(b"\x00\x00\x01", 700)
# Splitter / assembler: a control byte, then the start of each clip (parameter sets + some IDR).
for t in ("nal_splitter", "frame_assembler"):
    put(t, "baseline-head", b"\x00" + base[:3000])
    put(t, "main-head-odd", b"\x05" + main[:3000])
    put(t, "high-head", b"\x10" + high[:2000])
# Decoder: the first whole picture of the Baseline and Main clips, and the High SPS (refused).
put("decoder", "baseline-idr", b"\x00" + base[:idr_end])
put("decoder", "baseline-idr-whole", b"\x01" + base[:idr_end])
put("decoder", "main-idr", b"\x00" + main[: main.find(b"\x00\x00\x01", 700)])
put("decoder", "high-sps", b"\x00" + high[:60])


def sps(stream):
    """The first SPS payload (header byte first) of an Annex-B stream."""
    i = stream.index(b"\x00\x00\x01\x67") + 3
    return stream[i:stream.index(b"\x00\x00\x01", i)].rstrip(b"\x00")


# SPS parser: a control byte (bit 0: allow High), then each clip's SPS payload.
put("sps_parse", "baseline", b"\x00" + sps(base))
put("sps_parse", "main", b"\x00" + sps(main))
put("sps_parse", "high-allowed", b"\x01" + sps(high))
put("sps_parse", "high-refused", b"\x00" + sps(high))

# State packets, as documented in the Tello SDK 2.0 (with and without mission pads).
put("state_parse", "sdk-doc",
    "mid:-1;x:0;y:0;z:0;mpry:0,0,0;pitch:0;roll:0;yaw:0;vgx:0;vgy:0;vgz:0;templ:50;temph:54;"
    "tof:10;h:0;bat:51;baro:147.94;time:0;agx:54.00;agy:28.00;agz:-1004.00;\r\n")
put("state_parse", "flying-pad",
    "mid:3;x:12;y:-40;z:95;mpry:1,-2,178;pitch:1;roll:-2;yaw:-178;vgx:10;vgy:0;vgz:-1;templ:61;"
    "temph:63;tof:102;h:90;bat:47;baro:152.11;time:34;agx:-3.00;agy:5.00;agz:-998.00;\r\n")
put("state_parse", "sdk1", "pitch:0;roll:0;yaw:0;vgx:0;vgy:0;vgz:0;templ:83;temph:85;tof:10;"
    "h:0;bat:90;baro:-50.42;time:0;agx:-7.00;agy:1.00;agz:-999.00;")

# The client's telemetry handling: the packets above one per line, then values at the edges.
put("client_state", "flight",
    "tof:10;h:0;bat:51;yaw:0;\n"
    "vgz:-1;tof:102;h:90;bat:47;yaw:-178;\n"
    "tof:10;h:0;bat:14;yaw:178;\n")
put("client_state", "extremes",
    "h:80;tof:90;yaw:10;bat:50;\n"
    "h:-2147483648;tof:2147483647;yaw:2147483647;bat:-2147483648;vgz:-2147483648;\n"
    "h:0;tof:10;bat:14;\n")

for i, r in enumerate(["ok", "error", "85\r\n", "error Motor stop", "unknown command: fwd",
                       "12s", "801mm", "pitch:0;roll:1;yaw:-3;", "10.2.0.3", "out of range",
                       "-45", "30~32C"]):
    put("reply_parse", "r%02d" % i, r)

for i, c in enumerate(["command", "takeoff", "land", "emergency", "streamon", "forward 60",
                       "back 20", "up 500", "cw 90", "ccw 3600", "flip b", "go 50 50 0 60",
                       "go 100 0 80 30 m1", "curve 20 20 0 50 60 0 30", "speed 60",
                       "rc -100 0 50 100", "battery?", "sdk?", "wifi hop pass", "mon",
                       "mdirection 2", "ap ssid pass", "jump 100 0 80 30 0 m1 m2",
                       "port 8890 11111", "stop", "time?"]):
    put("command_parse", "c%02d" % i, c)

with open(os.path.join(ROOT, "src", "hopfield", "builtin.toml")) as f:
    put("pattern_toml", "builtin", f.read())
put("pattern_toml", "small", 'size = "4x4"\n[[pattern]]\nname = "a"\nbits = "1010 0101 1010 0101"\n'
    '[[pattern]]\nname = "b"\nbits = "1100 0011 1100 0011"\n')

put("mission_toml", "inline",
    'name = "my course"\nsize = "4x4"\n[vote]\nneed = 3\nwindow = 5\n'
    # hopdrone patterns generate --grid 4x4 --count 3 --seed 1: 6 bits apart in every rotation
    # (a mission refuses patterns it cannot tell apart).
    '[[pattern]]\nname = "takeoff"\nbits = "0101 0010 0110 1101"\ncommands = ["takeoff"]\n'
    '[[pattern]]\nname = "go-over"\nbits = "1010 0000 0011 1111"\n'
    'commands = ["up 30", "forward 60", "down 30"]\n'
    '[[pattern]]\nname = "spare"\nbits = "1010 0111 0101 0100"\ncommands = []\n')
put("mission_toml", "file-ref", 'patterns = "patterns.toml"\n[[pattern]]\nname = "p0"\n'
    'commands = ["land"]\n')

put("scenario_toml", "small",
    'seed = 7\nbackground = "tv_distractor"\n[drone]\nbattery = 12\n[faults]\nloss = 0.05\n'
    '[[markers]]\nname = "a"\nbits = "1010 0101 1010 0101"\nsize_m = 0.3\nposition = [0, 2, 1]\n'
    'yaw_deg = 180\n')
put("scenario_toml", "pattern-by-name",
    '[[markers]]\nname = "takeoff"\nsize_m = 0.2\nposition = [0, 1.5, 1]\n')

# Detector: an 80x80 image of a 10x10 marker (5 px cells, 2-cell white quiet zone), the
# built-in pattern p0, and a 0x0 and a 3x1 image.
bits = "1001100011 0100111110 0000111011 1010110010 0001010110 1110000100 0011110111 " \
       "0100110100 0111001100 0011010110".split()
cell, n = 5, 16
img = bytearray()
for y in range(n * cell):
    for x in range(n * cell):
        cy, cx = y // cell - 2, x // cell - 2
        if cy < 0 or cx < 0 or cy > 11 or cx > 11:
            v = 235
        elif cy in (0, 11) or cx in (0, 11):
            v = 20
        else:
            v = 235 if bits[cy - 1][cx - 1] == "1" else 20
        img.append(v)
put("detect", "marker-80", bytes([80, 80]) + bytes(img))
put("detect", "empty", b"\x00\x00")
put("detect", "line", b"\x03\x01\x00\xff\x80")

# Border following (patched against published imageproc): the marker's top-left 64x64 (width
# and height bytes are taken mod 64, plus 1), thresholded at 127, and a 3x1 line.
crop = bytes(img[y * n * cell + x] for y in range(64) for x in range(64))
put("contours", "marker-64", bytes([63, 63, 127]) + crop)
put("contours", "line", b"\x02\x00\x00\xff\x00\xff")

# The built-in mission and scenario as the binary prints them (HOPDRONE=path, default the
# release build; skipped with a note when it cannot print them).
import subprocess
hop = os.environ.get("HOPDRONE", os.path.join(ROOT, "target", "release", "hopdrone"))
for target, args in (("mission_toml", ["mission", "show"]), ("scenario_toml", ["sim", "--show-scenario"])):
    try:
        out = subprocess.run([hop] + args, check=True, capture_output=True).stdout
        put(target, "builtin", out)
    except (OSError, subprocess.CalledProcessError) as e:
        print("note: no builtin seed for %s (%s)" % (target, e))

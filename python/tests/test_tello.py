"""Every Tello method against hopdrone.Sim on loopback, and the safety kept: refused commands
raise, a lost move is not sent again, take-off waits for telemetry and a battery, and a drone
in the air is landed by leaving the with block, Ctrl-C, SIGTERM, dropping the Tello and the
interpreter's exit."""

import os
import signal
import textwrap
import time

import numpy as np
import pytest

import hopdrone
from conftest import run_python

MOVES = [
    ("move_up", (30,), "up 30"),
    ("move_down", (30,), "down 30"),
    ("move_left", (40,), "left 40"),
    ("move_right", (40,), "right 40"),
    ("move_forward", (50,), "forward 50"),
    ("move_back", (50,), "back 50"),
    ("move", ("forward", 20), "forward 20"),
    ("rotate_clockwise", (90,), "cw 90"),
    ("rotate_counter_clockwise", (45,), "ccw 45"),
    ("flip", ("l",), "flip l"),
    ("flip_left", (), "flip l"),
    ("flip_right", (), "flip r"),
    ("flip_forward", (), "flip f"),
    ("flip_back", (), "flip b"),
    ("go_xyz_speed", (50, 20, 0, 60), "go 50 20 0 60"),
    ("curve_xyz_speed", (50, 50, 0, 100, 0, 0, 40), "curve 50 50 0 100 0 0 40"),
    ("set_speed", (60,), "speed 60"),
    ("stop", (), "stop"),
]

GETTERS = {
    "get_battery": int,
    "get_height": int,
    "get_distance_tof": int,
    "get_yaw": int,
    "get_pitch": int,
    "get_roll": int,
    "get_speed_x": int,
    "get_speed_y": int,
    "get_speed_z": int,
    "get_flight_time": int,
    "get_lowest_temperature": int,
    "get_highest_temperature": int,
    "get_temperature": float,
    "get_barometer": float,
    "get_acceleration_x": float,
    "get_acceleration_y": float,
    "get_acceleration_z": float,
}


def test_sim_status_and_host(sim):
    assert sim.host == "127.0.0.1" and sim.running
    s = sim.status()
    for key in ("airborne", "height_cm", "battery", "x_m", "y_m", "yaw_deg"):
        assert key in s
    assert s["airborne"] is False and s["height_cm"] == 0 and 0 < s["battery"] <= 100
    assert sim.command_port not in (0, 8889) and sim.state_port != 8890 and sim.video_port != 11111


def test_every_method_flies_the_sim(sim):
    with hopdrone.Tello(sim.host) as t:
        assert not t.is_flying and t.address == f"127.0.0.1:{sim.command_port}"
        t.connect()
        for name, kind in GETTERS.items():
            v = getattr(t, name)()
            assert isinstance(v, kind), name
        assert abs(t.get_battery() - sim.status()["battery"]) <= 1
        state = t.get_current_state()
        for key in ("pitch", "roll", "yaw", "vgx", "vgy", "vgz", "templ", "temph", "tof", "h", "bat", "baro", "time", "agx", "agy", "agz"):
            assert key in state, key
        assert t.get_temperature() == (state["templ"] + state["temph"]) / 2
        assert t.query_battery() == t.get_battery()
        assert t.send_command_with_return("battery?") == str(t.get_battery())
        assert t.send_control_command("speed 80") is True
        t.takeoff()
        assert t.is_flying and sim.status()["airborne"]
        assert t.get_height() > 50
        for name, args, _ in MOVES:
            getattr(t, name)(*args)
        t.send_rc_control(0, 0, 0, 0)
        # Moves fly as commanded (dead reckoning of the last ones: speed, stop leave it be).
        t.move_forward(100)
        before = sim.status()["nominal"]
        t.rotate_clockwise(90)
        t.move_forward(50)
        after = sim.status()["nominal"]
        assert after["yaw_deg"] == pytest.approx((before["yaw_deg"] + 90) % 360, abs=1e-6)
        assert np.hypot(after["x_m"] - before["x_m"], after["y_m"] - before["y_m"]) == pytest.approx(0.5, abs=1e-6)
        t.streamon()
        assert t.stream_on
        fr = t.get_frame_read()
        assert fr.frame.shape == (720, 960) and fr.frame.dtype == np.uint8
        first = fr.frame_index
        time.sleep(0.4)
        assert fr.frame.std() > 0 and fr.frame_index > first and fr.age_s < 1
        colour = t.get_frame_read(color=True).frame
        assert colour.shape == (720, 960, 3)
        assert (colour[..., 0] == colour[..., 1]).all()
        fr.stop()
        assert fr.stopped
        t.streamoff()
        t.land()
        assert not t.is_flying and sim.wait_landed(10)
    sent = sim.received()
    expected = [m[2] for m in MOVES]
    i = sent.index("takeoff")
    assert sent[i + 1 : i + 1 + len(expected)] == expected
    assert sent[i + 1 + len(expected)] == "rc 0 0 0 0"
    assert sent.count("takeoff") == 1 and sent.count("land") == 1
    assert sent[-1] == "land" and "streamon" in sent and "streamoff" in sent


def test_a_refused_command_raises_with_command_and_reply(sim):
    with hopdrone.Tello(sim.host) as t:
        t.connect()
        with pytest.raises(hopdrone.TelloError) as e:
            t.move_forward(50)  # not airborne
        assert e.value.command == "forward 50" and e.value.reply == "error Motor stop"
        assert e.value.kind == "refused" and "refused 'forward 50'" in str(e.value)
        t.takeoff()
        with pytest.raises(hopdrone.TelloError) as e:
            t.move_down(500)
        assert e.value.reply.startswith("error Out of range") and e.value.kind == "refused"
        # Out of the SDK's range: refused before anything is sent.
        with pytest.raises(ValueError, match="forward"):
            t.move_forward(5)
        with pytest.raises(ValueError):
            t.send_rc_control(0, 200, 0, 0)
        with pytest.raises(ValueError, match="direction"):
            t.move("sideways", 30)
        t.land()
    assert "forward 5" not in sim.received() and sim.received().count("down 500") == 1


def test_leaving_the_with_block_in_the_air_lands(sim):
    with hopdrone.Tello(sim.host) as t:
        t.connect()
        t.takeoff()
        t.move_up(30)
        assert sim.status()["airborne"]
    assert sim.wait_landed(10) and not t.is_flying
    assert sim.received()[-2:] == ["stop", "land"]
    with pytest.raises(hopdrone.TelloError) as e:
        t.move_up(30)
    assert e.value.kind == "ended"


def test_an_exception_in_the_block_lands_and_propagates(sim):
    with pytest.raises(ZeroDivisionError):
        with hopdrone.Tello(sim) as t:  # the Sim itself as the host
            t.connect()
            t.takeoff()
            1 / 0
    assert sim.wait_landed(10) and sim.received()[-1] == "land"


def test_dropping_a_tello_in_the_air_lands(sim):
    t = hopdrone.Tello(sim.host)
    t.connect()
    t.takeoff()
    del t
    assert sim.wait_landed(10) and sim.received()[-1] == "land"


def test_one_client_per_simulator(sim):
    a = hopdrone.Tello(sim.host)
    with pytest.raises(hopdrone.TelloError, match="already has a client"):
        hopdrone.Tello(sim.host)
    a.end()
    b = hopdrone.Tello(sim.host)  # free again
    b.connect()
    b.end()


def test_emergency_is_refused_unless_allowed(sim):
    with hopdrone.Tello(sim.host) as t:
        t.connect()
        t.takeoff()
        with pytest.raises(hopdrone.TelloError) as e:
            t.emergency()
        assert e.value.kind == "refused_here" and "allow_emergency=True" in str(e.value)
        assert "emergency" not in sim.received() and sim.status()["motors_on"]
    with hopdrone.Tello(sim.host, allow_emergency=True) as t:
        t.connect()
        t.takeoff()
        t.emergency()
        assert not sim.status()["motors_on"] and not t.is_flying
    assert sim.received().count("emergency") == 1


def test_takeoff_is_refused_on_a_low_battery(sim):
    with hopdrone.Tello(sim.host) as t:
        t.connect()
        sim.set_battery(10)
        time.sleep(0.3)  # a state packet with it
        with pytest.raises(hopdrone.TelloError) as e:
            t.takeoff()
        assert e.value.kind == "low_battery" and "below the 15 % limit" in str(e.value)
    assert "takeoff" not in sim.received()


def scenario(tmp_path, faults):
    f = tmp_path / "faults.toml"
    f.write_text("[faults]\n" + faults)
    return f


def test_takeoff_waits_for_telemetry(tmp_path):
    # No state packet for the first 60 simulated seconds.
    with hopdrone.Sim(scenario(tmp_path, "state_stalls = [[0.0, 60.0]]\n"), time_scale=1) as sim:
        with hopdrone.Tello(sim.host) as t:
            with pytest.raises(hopdrone.TelloError) as e:
                t.connect()  # it waits for the state
            assert e.value.kind == "no_state" and "no state packets" in str(e.value)
            t.connect(wait_for_state=False)
            with pytest.raises(hopdrone.TelloError) as e:
                t.get_battery()
            assert e.value.kind == "no_state"
            t0 = time.monotonic()
            with pytest.raises(hopdrone.TelloError) as e:
                t.takeoff()
            assert e.value.kind == "not_ready" and "no telemetry" in str(e.value)
            assert time.monotonic() - t0 >= 2.9  # it waited for it
        assert "takeoff" not in sim.received()


def test_a_lost_move_is_never_sent_again(tmp_path):
    with hopdrone.Sim(scenario(tmp_path, 'lose_first = ["forward 50"]\n'), time_scale=1) as sim:
        with hopdrone.Tello(sim.host) as t:
            t.connect()
            t.takeoff()
            t0 = time.monotonic()
            with pytest.raises(hopdrone.TelloError) as e:
                t.move_forward(50)
            # Noticed from the telemetry (no motion) well before the 15 s auto-land.
            assert e.value.kind == "lost" and "not re-sent" in str(e.value)
            assert time.monotonic() - t0 < 10
            t.move_back(20)  # the link still works
        events = sim.record()["events"]
        lost = [e for e in events if e["event"] == "command_lost" and e["text"] == "forward 50"]
        # Sent once, lost on the way once, never sent again (it would show as lost or received).
        assert len(lost) == 1
        assert "forward 50" not in sim.received()
        assert sim.received()[-3:] == ["back 20", "stop", "land"]


SCRIPT = """
import atexit, os, signal, sys, time
results = []
def report():
    # Registered before hopdrone is imported: runs after hopdrone's own exit handler.
    s = sim.status()
    print("REPORT airborne", s["airborne"], "received", ",".join(sim.received()), flush=True)
atexit.register(report)
import hopdrone
sim = hopdrone.Sim(time_scale=2)
t = hopdrone.Tello(sim.host)
t.connect()
t.takeoff()
print("AIRBORNE", flush=True)
"""


def test_the_interpreter_exiting_in_the_air_lands():
    out = run_python(SCRIPT + "sys.exit(0)\n")
    assert out.returncode == 0, out.stderr
    assert "AIRBORNE" in out.stdout
    assert "REPORT airborne False" in out.stdout, out.stdout + out.stderr
    assert out.stdout.strip().endswith("stop,land"), out.stdout
    assert "interpreter is exiting with the drone" in out.stderr


def test_an_uncaught_exception_in_the_air_lands():
    out = run_python(SCRIPT + "raise RuntimeError('script bug')\n")
    assert out.returncode == 1 and "script bug" in out.stderr
    assert "REPORT airborne False" in out.stdout, out.stdout + out.stderr


def test_ctrl_c_during_a_move_lands_and_raises_keyboard_interrupt():
    code = SCRIPT + textwrap.dedent(
        """
        import threading
        threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
        t0 = time.monotonic()
        try:
            t.move_forward(500)   # 5 s at the default speed (2.5 s simulated twice as fast)
        except KeyboardInterrupt:
            print("INTERRUPTED", round(time.monotonic() - t0, 1), sim.status()["airborne"], flush=True)
        """
    )
    out = run_python(code)
    assert out.returncode == 0, out.stderr
    line = next(l for l in out.stdout.splitlines() if l.startswith("INTERRUPTED"))
    _, took, airborne = line.split()
    assert airborne == "False" and float(took) < 2.4  # before the move would have ended
    assert "REPORT airborne False received command,takeoff,forward 500,stop,land" in out.stdout


def test_ctrl_c_on_the_ground_keeps_the_tello_usable():
    code = SCRIPT.replace("t.takeoff()\n", "") + textwrap.dedent(
        """
        import threading
        threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
        try:
            time.sleep(2)
        except KeyboardInterrupt:
            print("INTERRUPTED", flush=True)
        t.takeoff()
        t.land()
        print("FLEW AGAIN", flush=True)
        """
    )
    out = run_python(code)
    assert "INTERRUPTED" in out.stdout and "FLEW AGAIN" in out.stdout, out.stdout + out.stderr


def test_sigterm_in_the_air_lands_and_exits_143():
    import subprocess
    import sys

    p = subprocess.Popen(
        [sys.executable, "-c", SCRIPT + "time.sleep(60)\n"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert p.stdout.readline().startswith("AIRBORNE")
        p.send_signal(signal.SIGTERM)
        out, err = p.communicate(timeout=60)
    finally:
        p.kill()
    assert p.returncode == 143, err
    assert "REPORT airborne False" in out and out.strip().endswith("stop,land"), out + err

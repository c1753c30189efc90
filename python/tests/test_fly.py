"""fly(): the whole pilot against hopdrone.Sim, as `hopdrone demo` flies it."""

import textwrap

import pytest

import hopdrone
from conftest import run_python


def test_the_default_mission_flies_and_lands(capsys):
    mission = hopdrone.Mission.default()
    assert mission.name == "default" and len(mission.patterns) == 10
    with hopdrone.Sim(time_scale=2.0) as sim:
        report = hopdrone.fly(mission, drone=sim.host)
        assert sim.wait_landed(10) and not sim.status()["airborne"]
        flown = [c for c in sim.received() if c not in ("command", "streamon", "battery?")]
    assert report["ok"] and report["kind"] == "landed" and not report["landing_failed"]
    assert report["outcome"] == "mission landed"
    bound = [name for name, commands in mission.bindings if commands]
    assert [f["name"] for f in report["fired"]] == bound
    # The simulator flew exactly the mission's commands, in order.
    assert flown == [c for _, commands in mission.bindings for c in commands]
    assert report["frames"] > 30 and report["video"]["decoded"] >= report["frames"]
    assert report["latency_ms"]["median"] > 0 and report["processing_ms"]["p95"] > 0
    # The telemetry saw it down; no guided step, so no settle time.
    assert report["touchdown"].startswith("landed: height 0 cm, "), report["touchdown"]
    assert report["settle_ms"] is None
    assert report["commands"]["sent"] >= len(flown) and report["commands"]["lost_moves"] == 0
    # The transcript went to stdout, and is in the report.
    printed = capsys.readouterr().out
    assert "FIRE 'takeoff'" in printed and "finished: mission landed" in printed
    assert any("FIRE 'land'" in l for l in report["transcript"])


def test_a_mission_file_by_path_and_the_sim_as_drone(tmp_path):
    f = tmp_path / "m.toml"
    f.write_text(hopdrone.Mission.default().to_toml())
    m = hopdrone.Mission.load(f)
    assert m.name == "default" and m.to_dict()["name"] == "default"
    with hopdrone.Sim(time_scale=2.0) as sim:
        report = hopdrone.fly(str(f), drone=sim, transcript=False, view="127.0.0.1:0")
    assert report["ok"] and len(report["fired"]) == 7


def test_bad_flights_are_errors_before_anything_flies():
    with pytest.raises(ValueError, match="not an address"):
        hopdrone.fly(hopdrone.Mission.default(), drone="drone.local")
    with pytest.raises(hopdrone.HopdroneError, match="no mission file"):
        hopdrone.fly("no-such-mission.toml", drone="127.0.0.1")
    with pytest.raises(hopdrone.HopdroneError, match="no mission file"):
        hopdrone.Mission.load("no-such-mission.toml")
    with hopdrone.Sim() as sim:
        with pytest.raises(ValueError, match="not an address to serve the view on"):
            hopdrone.fly(hopdrone.Mission.default(), drone=sim, view="nowhere:x")
        with pytest.raises(ValueError, match="unknown detector setting 'thresold'"):
            hopdrone.fly(hopdrone.Mission.default(), drone=sim, detector={"thresold": 3})
        assert sim.received() == []
    assert hopdrone.Mission.load("course").name == "course"


def test_ctrl_c_during_a_flight_lands_and_raises_keyboard_interrupt():
    code = textwrap.dedent(
        """
        import os, signal, threading, time
        import hopdrone
        sim = hopdrone.Sim(time_scale=1.0)
        def interrupt_once_airborne():
            while not sim.status()["airborne"]:
                time.sleep(0.05)
            os.kill(os.getpid(), signal.SIGINT)
        threading.Thread(target=interrupt_once_airborne, daemon=True).start()
        try:
            hopdrone.fly(hopdrone.Mission.default(), drone=sim.host, transcript=False)
        except KeyboardInterrupt:
            print("INTERRUPTED airborne", sim.status()["airborne"], "received", ",".join(sim.received()), flush=True)
        """
    )
    out = run_python(code, timeout=120)
    assert out.returncode == 0, out.stderr
    line = next(l for l in out.stdout.splitlines() if l.startswith("INTERRUPTED"))
    assert "airborne False" in line and line.endswith(",land"), line

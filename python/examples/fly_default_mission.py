"""Fly the default mission from Python, as `hopdrone fly` does: against the simulator, or a
real Tello when its address is given. Ctrl-C lands.

    python fly_default_mission.py                 # the simulator, with its camera
    python fly_default_mission.py 192.168.10.1    # a real Tello (print its markers first:
                                                  #   hopdrone render sheet)
    python fly_default_mission.py --view          # also watch it at http://127.0.0.1:8080
"""

import sys

import hopdrone


def main():
    args = [a for a in sys.argv[1:] if a != "--view"]
    view = True if "--view" in sys.argv else None
    mission = hopdrone.Mission.default()
    print(f"mission '{mission.name}': " + "; ".join(f"{n}: {', '.join(c)}" for n, c in mission.bindings))
    if args:
        report = hopdrone.fly(mission, drone=args[0], view=view)
    else:
        with hopdrone.Sim(time_scale=2.0) as sim:
            report = hopdrone.fly(mission, drone=sim.host, view=view)
    print("outcome:", report["outcome"])
    print("fired:", ", ".join(f["name"] for f in report["fired"]))
    if report["latency_ms"]:
        print(f"frame-to-command latency: median {report['latency_ms']['median']:.1f} ms")
    sys.exit(0 if report["ok"] else 1)


if __name__ == "__main__":
    main()

"""A djitellopy script ported by changing its import only, flown against hopdrone.Sim.

The body of `fly_square` is djitellopy's README example, unchanged; only the import line says
hopdrone. Run it as it is (it starts a simulator on loopback), or give it a drone's address to
fly a real Tello (join its Wi-Fi first):

    python djitellopy_port.py              # the simulator
    python djitellopy_port.py 192.168.10.1 # a real Tello
"""

import sys

import hopdrone


def fly_square(host):
    # from djitellopy import Tello
    from hopdrone import Tello

    tello = Tello(host)

    tello.connect()
    print("battery:", tello.get_battery())
    tello.takeoff()

    tello.move_left(100)
    tello.rotate_counter_clockwise(90)
    tello.move_forward(100)

    tello.land()
    tello.end()


if __name__ == "__main__":
    if len(sys.argv) > 1:
        fly_square(sys.argv[1])
    else:
        with hopdrone.Sim(time_scale=2.0) as sim:
            fly_square(sim.host)  # 127.0.0.1: this process's simulator
            print("the simulator received:", ", ".join(sim.received()))
            s = sim.status()
            print(f"it ended at x {s['x_m']:.2f} m, y {s['y_m']:.2f} m, heading {s['yaw_deg']:.0f} deg, airborne {s['airborne']}")

#!/usr/bin/env python3
"""How long does the robot drive to a place? The travel time of 6.2.3 from Python. (README,
"Use": traveltime.)

    PYTHONPATH=build/python /usr/bin/python3 examples/python/travel_time.py
"""

import math
import pathlib

import numpy as np

import arplace

root = pathlib.Path(__file__).resolve().parents[2]
scene = arplace.load_scene(str(root / "scenes" / "kitchen.scene.yaml"))
field = arplace.travel_time(scene)  # the B21r: 0.1 m/s, 6 deg/s
cost = field.cost_to(3.8, 1.65, math.pi)
print(f"to (3.8, 1.65) facing west: {cost['seconds']:.1f} s ({cost['metres']:.2f} m, {cost['radians']:.2f} rad of turning)")
seconds = field.seconds()  # any final yaw
reachable = np.isfinite(seconds)
print(f"{reachable.mean():.0%} of the cells are reachable; the farthest takes {seconds[reachable].max():.0f} s")
fast = arplace.travel_time(scene, speed=0.5, turn_speed=math.radians(30))
print(f"a robot five times as fast: {fast.cost_to(3.8, 1.65, math.pi)['seconds']:.1f} s")

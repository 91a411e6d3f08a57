#!/usr/bin/env python3
"""Least commitment (dissertation ch. 7): keep a session and feed it what the robot learns; only
what an update touches is recomputed. (README, "Use": a session from Python.)

    PYTHONPATH=build/python /usr/bin/python3 examples/python/session_updates.py
"""

import math
import pathlib

import arplace

root = pathlib.Path(__file__).resolve().parents[2]
scene = arplace.load_scene(str(root / "scenes" / "kitchen.scene.yaml"))
session = arplace.Session(scene, arplace.load_catalog(scene.models_directory))


def report(what):
    r = session.result()
    places = ", ".join(f"{o['object']} p={o['best']['p']:.3f} at ({o['best']['x']:.2f}, {o['best']['y']:.2f})"
                       for o in r["objects"])
    redone = [k for k, v in r["recomputed"].items() if v]
    print(f"{what:<28} {places}; recomputed {', '.join(redone) or 'nothing'} in {r['refresh_ms']:.2f} ms")


report("first look")
session.update(robot_pose=(4.0, 3.0, -math.pi / 2))
report("the robot drove closer")
session.update(objects={"obj2": {"covariance": [[0.0009, 0], [0, 0.0009]]}})
report("obj2 seen from nearby")
session.update(add_obstacles=[{"name": "stool", "pose": (2.35, 1.9, 0.0), "length": 0.4, "width": 0.4}])
report("a stool appeared")

#!/usr/bin/env python3
"""Where should the robot stand to grasp cup1? (README, "Use": one query from Python.)

    PYTHONPATH=build/python /usr/bin/python3 examples/python/query_place.py [scenes/kitchen.scene.yaml]
"""

import pathlib
import sys

import numpy as np

import arplace

root = pathlib.Path(__file__).resolve().parents[2]
scene = arplace.load_scene(sys.argv[1] if len(sys.argv) > 1 else str(root / "scenes" / "kitchen.scene.yaml"))
catalog = arplace.load_catalog(scene.models_directory)

result = arplace.query(scene, scene.objects[0], catalog=catalog)
best = result.best
print(f"{scene.objects[0]}: stand at x={best['x']:.3f} m, y={best['y']:.3f} m, facing {best['yaw']:.3f} rad "
      f"({best['arm']} arm, {best['grasp']} grasp, edge {best['edge']}): p = {best['p']:.3f}, "
      f"diagnosis {result.diagnosis}")

# The grid is a read-only float32 view of the engine's buffer: numpy works on it directly.
grid = result.grid
good = np.count_nonzero(grid >= 0.8 * result.p_max)
print(f"{good} cells of {grid.size} ({good * result.resolution ** 2:.2f} m^2) within 80 % of p_max "
      f"{result.p_max:.3f}; query {result.timings['overall']:.2f} ms")

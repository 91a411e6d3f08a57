#!/usr/bin/env python3
"""Where can the arm reach? The B21r's capability map from Python. (README, "Use": capmap.)

    PYTHONPATH=build/python /usr/bin/python3 examples/python/capability_map.py
"""

import pathlib

import numpy as np

import arplace

root = pathlib.Path(__file__).resolve().parents[2]
cm = arplace.load_capability_map(str(root / "maps" / "b21r_right.capmap"))
h = cm.header
print(f"{h['robot']}/{h['arm']}: {h['dims']} voxels of {h['voxel_size']} m, {h['directions']} directions, "
      f"{h['reachable_fraction']:.1%} of the samples reachable")
answer = cm.query(tool=(0.6, -0.2, 0.8), approach=(1, 0, 0))
print(f"tool at (0.6, -0.2, 0.8) approaching forward: {'reachable' if answer['reachable'] else 'unreachable'}, "
      f"score {answer['score']:.2f}")
index = cm.reachability_index()
iz, iy, ix = np.unravel_index(np.argmax(index), index.shape)
centre = np.array(h["origin"]) + (np.array([ix, iy, iz]) + 0.5) * h["voxel_size"]
print(f"the most dexterous voxel: centre {np.round(centre, 3).tolist()} m in the base frame, index {index.max():.2f}")

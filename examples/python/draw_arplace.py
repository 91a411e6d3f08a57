#!/usr/bin/env python3
"""Draws the ARPlace of obj2 with matplotlib (Debian python3-matplotlib; the module itself needs
only numpy): the probability of success per cell, its isobars, the table and the chair, the best
place and the robot. (README, "Use": a picture from Python.)

    PYTHONPATH=build/python /usr/bin/python3 examples/python/draw_arplace.py [OUT.png]
"""

import math
import pathlib
import sys

import arplace

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon
except ImportError:
    sys.exit("this example needs matplotlib (Debian: apt install python3-matplotlib)")

root = pathlib.Path(__file__).resolve().parents[2]
out = sys.argv[1] if len(sys.argv) > 1 else "arplace.png"
scene = arplace.load_scene(str(root / "scenes" / "kitchen.scene.yaml"))
result = arplace.query(scene, "obj2")
best = result.best


fig, ax = plt.subplots(figsize=(6, 6.5))
image = ax.imshow(result.grid, origin="lower", extent=result.extent, cmap="viridis", vmin=0.0, vmax=1.0)
fig.colorbar(image, ax=ax, label="probability of success", shrink=0.8)
ax.contour(result.grid, levels=[0.1, 0.3, 0.5, 0.7, 0.9], origin="lower", extent=result.extent, colors="white",
           linewidths=0.6)
for shape in scene.shapes:  # the tables and obstacles at their mean poses (world frame, metres)
    ax.add_patch(Polygon(shape["outline"], closed=True, fill=False, edgecolor="orange"))
ax.annotate("", xy=(best["x"] + 0.3 * math.cos(best["yaw"]), best["y"] + 0.3 * math.sin(best["yaw"])),
            xytext=(best["x"], best["y"]), arrowprops={"arrowstyle": "->", "color": "red", "lw": 2})
ax.plot(best["x"], best["y"], "o", color="red", label=f"best place, p = {best['p']:.2f} ({best['arm']} arm)")
robot_x, robot_y, _ = scene.robot_pose
ax.plot(robot_x, robot_y, "s", color="white", label="robot")
ax.set_xlabel("x [m]")
ax.set_ylabel("y [m]")
ax.set_title(f"ARPlace for obj2 (cup or glass, yaw unknown), diagnosis {result.diagnosis}")
ax.legend(loc="upper left", fontsize=8)
fig.savefig(out, dpi=120, bbox_inches="tight")
print(f"wrote {out}: best place ({best['x']:.2f}, {best['y']:.2f}), p = {best['p']:.3f}")

"""arplace.travel_time: the `arplace traveltime` command's field, from Python."""

import json
import math
import subprocess

import numpy as np
import pytest

import arplace


def test_cost_equals_the_command_lines(kitchen_path, cli, tmp_path):
    out = tmp_path / "t.json"
    subprocess.run([cli, "traveltime", kitchen_path, "--to", "3.8,1.65,3.1416", "--json", str(out)],
                   check=True, capture_output=True)
    written = json.loads(out.read_text())
    t = arplace.travel_time(arplace.load_scene(kitchen_path))
    cost = t.cost_to(3.8, 1.65, 3.1416)
    assert cost["reachable"] and written["reachable"]
    assert cost["seconds"] == written["seconds"] and cost["metres"] == written["metres"]


def test_the_time_grid_is_zero_at_the_robot_and_grows_with_distance(kitchen_path):
    scene = arplace.load_scene(kitchen_path)
    t = arplace.travel_time(scene)
    g = t.geometry
    any_yaw = t.seconds()
    assert any_yaw.shape == (g["height"], g["width"]) and any_yaw.dtype == np.float32
    # The robot stands at (4.5, 3.9): no time to its own cell with its own yaw.
    assert t.cost_to(4.5, 3.9, -1.5708)["seconds"] == pytest.approx(0.0, abs=1e-3)
    assert t.cost_to(4.5, 3.9)["seconds"] == pytest.approx(0.0, abs=1e-3)
    # Any final yaw is never slower than a given one.
    facing_east = t.seconds(0.0)
    finite = np.isfinite(facing_east)
    assert np.all(any_yaw[finite] <= facing_east[finite])
    # The table is blocked: unreachable.
    assert not t.cost_to(3.1, 1.7)["reachable"]
    # Twice the speed, at most half the driving plus the same turns.
    fast = arplace.travel_time(scene, speed=0.2)
    assert fast.cost_to(2.2, 1.7)["seconds"] < t.cost_to(2.2, 1.7)["seconds"]


def test_bad_arguments(kitchen_path):
    scene = arplace.load_scene(kitchen_path)
    with pytest.raises(arplace.InvalidInput, match="forward_speed"):
        arplace.travel_time(scene, speed=0.0)
    t = arplace.travel_time(scene)
    with pytest.raises(arplace.InvalidInput, match="outside the grid"):
        t.cost_to(100.0, 0.0)
    with pytest.raises(arplace.InvalidInput, match="outside the grid"):
        t.cost_to(math.nan, 0.0)
    with pytest.raises(arplace.InvalidInput, match="yaw"):
        t.cost_to(4.0, 3.0, math.inf)

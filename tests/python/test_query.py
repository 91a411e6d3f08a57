"""arplace.query: grids as numpy views, the same answers as the command line, the dissertation's
invariances on a few central cases, errors."""

import gc
import json
import math
import pathlib
import subprocess

import numpy as np
import pytest

import arplace

SCENES = pathlib.Path(__file__).resolve().parents[2] / "scenes"


def test_grid_is_a_read_only_view_of_the_result(kitchen_path, catalog):
    r = arplace.query(arplace.load_scene(kitchen_path), "cup1", catalog=catalog)
    a, b = r.grid, r.grid
    assert a.dtype == np.float32 and a.shape == (r.geometry["height"], r.geometry["width"])
    # No copy: every access is the same buffer, owned by the result.
    assert a.__array_interface__["data"][0] == b.__array_interface__["data"][0]
    assert a.base is r
    assert not a.flags.writeable
    with pytest.raises(ValueError):
        a[0, 0] = 1.0
    # The array keeps the result alive.
    grid = arplace.query(arplace.load_scene(kitchen_path), "cup1", catalog=catalog).grid
    gc.collect()
    assert np.array_equal(grid, a)


def test_grid_equals_the_command_lines(kitchen_path, catalog, cli, tmp_path):
    out = tmp_path / "grid.json"
    subprocess.run([cli, "query", kitchen_path, "--object", "obj2", "--grid", str(out), "--no-diagnosis"],
                   check=True, capture_output=True)
    written = json.loads(out.read_text())
    r = arplace.query(arplace.load_scene(kitchen_path), "obj2", catalog=catalog, diagnose=False)
    assert (written["width"], written["height"]) == (r.grid.shape[1], r.grid.shape[0])
    assert tuple(written["origin"]) == r.origin and written["resolution"] == r.resolution
    expected = np.array(written["data"], dtype=np.float32).reshape(r.grid.shape)
    assert np.array_equal(expected, r.grid)  # bit for bit


def test_report_equals_the_command_lines_json(kitchen_path, catalog, cli, tmp_path):
    out = tmp_path / "q.json"
    subprocess.run([cli, "query", kitchen_path, "--objects", "cup1,obj2", "--json", str(out)],
                   check=True, capture_output=True)
    written = json.loads(out.read_text())
    r = arplace.query(arplace.load_scene(kitchen_path), objects=["cup1", "obj2"], catalog=catalog)
    for key in ("best", "p_max", "diagnosis", "diagnosis_detail", "best_by_utility", "best_by_probability",
                "obstacles", "grid"):
        assert r.report[key] == written[key], key
    assert r.best == written["best"] and r.p_max == written["p_max"] and r.diagnosis == written["diagnosis"]
    assert r.best["scheme"] in ("RL", "LR")


def test_a_dict_scene_is_the_file_scene(kitchen, kitchen_path, catalog):
    from_file = arplace.query(arplace.load_scene(kitchen_path), "cup1", catalog=catalog)
    from_dict = arplace.query(arplace.Scene.from_dict(kitchen, path=kitchen_path), "cup1", catalog=catalog)
    assert np.array_equal(from_file.grid, from_dict.grid)
    assert from_file.best == from_dict.best


def test_layers_and_travel_time_on_request(kitchen_path, catalog):
    r = arplace.query(arplace.load_scene(kitchen_path), "obj2", catalog=catalog, layers=True)
    names = list(r.layers)
    assert names[0] == "01_cup_side_right_edge0" and names[-1].endswith("_combined") and len(names) >= 5
    for grid in r.layers.values():
        assert grid.shape == r.grid.shape and grid.base is r
    # A complete travel-time field: finite at the robot, +inf only where blocked or unreachable.
    t = r.travel_time
    assert t.shape == r.grid.shape and np.isfinite(t).mean() > 0.5
    assert np.all(r.utility[r.grid == 0] == -np.inf)


# ---- the dissertation's invariances (the C++ tests of place/test_query.cpp, on the real models) ----

def one_cup(kitchen, x, y, yaw, sigma):
    """The kitchen table alone with one cup (no obstacles), the robot far away."""
    kitchen["obstacles"] = []
    kitchen["task"]["arms"] = ["right", "left"]
    kitchen["objects"] = [{"name": "cup", "on": "kitchen_table", "pose": [x, y, yaw],
                           "covariance": [[sigma ** 2, 0, 0], [0, sigma ** 2, 0], [0, 0, 0.0225]],
                           "types": {"cup": 1.0}}]
    return arplace.Scene.from_dict(kitchen, path=str(SCENES / "one_cup.scene.yaml"))


def best_before_obstacles(r):
    """The cell of highest p_S (before obstacles and repeller): world (x, y) and p."""
    iy, ix = np.unravel_index(np.argmax(r.basic), r.basic.shape)
    x0, y0 = r.origin
    return x0 + (ix + 0.5) * r.resolution, y0 + (iy + 0.5) * r.resolution, float(r.basic[iy, ix])


def test_moving_the_cup_along_the_edge_moves_the_place_by_the_same_distance(kitchen, root, catalog):
    # 4.3.2: along the west edge (x = 2.7) the place keeps its position relative to the object.
    def at(y):
        scene = one_cup(kitchen, 2.90, y, -math.pi / 2, 0.03)
        return best_before_obstacles(arplace.query(scene, "cup", catalog=catalog, diagnose=False))

    ax, ay, ap = at(1.55)
    for d in (0.05, 0.15, 0.3):
        bx, by, bp = at(1.55 + d)
        assert by - ay == pytest.approx(d, abs=0.05 + 1e-9)
        assert bx == pytest.approx(ax, abs=1e-9)
        assert bp == pytest.approx(ap, abs=1e-3)


def test_a_handle_to_the_left_is_grasped_with_the_left_arm(kitchen, catalog):
    # 5.4: the mirrored right-arm model takes a handle that points to the robot's left.
    scene = one_cup(kitchen, 2.90, 1.70, math.pi / 2, 0.03)  # west edge: the handle to the robot's left
    r = arplace.query(scene, "cup", catalog=catalog, diagnose=False)
    assert r.best["found"] and r.best["arm"] == "left" and r.best["edge"] == 2


def test_more_object_uncertainty_never_raises_the_best_probability(kitchen, catalog):
    # 4.3.4 (Figs. 4.22-4.24): p* falls as the object's pose becomes less certain.
    p = []
    for sigma in (0.0, 0.03, 0.06, 0.12):
        r = arplace.query(one_cup(kitchen, 2.90, 1.70, -math.pi / 2, sigma), "cup", catalog=catalog, diagnose=False)
        p.append(best_before_obstacles(r)[2])
    assert all(a >= b - 1e-6 for a, b in zip(p, p[1:])), p
    assert p[0] - p[-1] > 0.05, p


# ---- errors ----

def test_bad_files_name_the_file_and_field(tmp_path):
    with pytest.raises(arplace.InvalidInput, match="nope.scene.yaml"):
        arplace.load_scene(str(tmp_path / "nope.scene.yaml"))
    bad = tmp_path / "bad.scene.yaml"
    bad.write_text("version: 1\ngrid: {resolution: -1}\n")
    with pytest.raises(arplace.InvalidInput, match=r"bad\.scene\.yaml.*grid\.resolution"):
        arplace.load_scene(str(bad))
    with pytest.raises(arplace.InvalidInput, match="catalog.yaml"):
        arplace.load_catalog(str(tmp_path))
    assert issubclass(arplace.InvalidInput, arplace.Error) and issubclass(arplace.ModelError, arplace.Error)


def test_a_bad_dict_gets_the_files_message(kitchen, tmp_path):
    kitchen["objects"][0]["covariance"] = [[-1, 0], [0, 1]]
    as_file = tmp_path / "k.scene.yaml"
    as_file.write_text(json.dumps(kitchen))  # JSON is YAML
    with pytest.raises(arplace.InvalidInput) as from_file:
        arplace.load_scene(str(as_file))
    with pytest.raises(arplace.InvalidInput) as from_dict:
        arplace.Scene.from_dict(kitchen, path=str(as_file))
    field = "objects[0].covariance"
    assert field in str(from_file.value) and field in str(from_dict.value)
    # The same problem in the same words after the field (the line and column differ).
    assert str(from_file.value).split(field)[1].split("(line")[0] == str(from_dict.value).split(field)[1].split("(line")[0]


def test_a_quoted_number_in_a_dict_is_an_error_as_in_a_file(kitchen):
    kitchen["grid"]["resolution"] = "0.05"
    with pytest.raises(arplace.InvalidInput, match="grid.resolution"):
        arplace.Scene.from_dict(kitchen)


@pytest.mark.parametrize("value", [None, float("nan"), object(), {"x": {1: 2}}])
def test_no_crash_on_odd_dict_values(kitchen, value):
    kitchen["robot"]["pose"] = value
    with pytest.raises((arplace.InvalidInput, TypeError)):
        arplace.Scene.from_dict(kitchen)


def test_query_arguments_are_checked(kitchen_path, catalog):
    scene = arplace.load_scene(kitchen_path)
    with pytest.raises(arplace.InvalidInput, match="cup1, obj2"):
        arplace.query(scene, catalog=catalog)  # two objects: name one
    with pytest.raises(arplace.InvalidInput, match="no_such_cup"):
        arplace.query(scene, "no_such_cup", catalog=catalog)
    with pytest.raises(arplace.InvalidInput, match="two object names"):
        arplace.query(scene, objects=["cup1"], catalog=catalog)
    with pytest.raises(arplace.InvalidInput, match="repeller_radius"):
        arplace.query(scene, "cup1", catalog=catalog, repeller_radius=float("nan"))
    with pytest.raises(TypeError):
        arplace.query(None, "cup1")
    with pytest.raises(TypeError):
        arplace.query(scene, 5)

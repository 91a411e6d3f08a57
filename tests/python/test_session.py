"""arplace.Session: incremental updates (only what an update touches is recomputed), the same
answers as a one-shot query of the same belief, atomic updates, threads."""

import math

import numpy as np
import pytest

import arplace
from conftest import run_in_threads


def test_a_robot_move_recomputes_travel_time_not_the_arplaces(kitchen_path, catalog):
    session = arplace.Session(arplace.load_scene(kitchen_path), catalog)
    first = session.result()
    assert first["recomputed"]["object_arplaces"] == 2
    session.update(robot_pose=(4.0, 0.5, math.pi))
    moved = session.result()
    assert moved["recomputed"]["object_arplaces"] == 0
    assert moved["recomputed"]["travel_time"] == 1
    # The same places as a one-shot query of the new belief.
    for place in moved["objects"]:
        r = arplace.query(session.scene, place["object"], catalog=catalog, diagnose=False)
        assert place["best"]["x"] == r.best["x"] and place["best"]["y"] == r.best["y"]
        assert place["best"]["p"] == r.best["p"]


def test_a_sharper_estimate_recomputes_that_object_only(kitchen_path, catalog):
    session = arplace.Session(arplace.load_scene(kitchen_path), catalog)
    before = session.result()
    session.update(objects={"obj2": {"covariance": np.diag([0.0004, 0.0004])}})  # sigma 0.12 -> 0.02 m
    after = session.result()
    assert after["recomputed"]["object_arplaces"] == 1
    p = {o["object"]: o["p_max"] for o in after["objects"]}
    p0 = {o["object"]: o["p_max"] for o in before["objects"]}
    assert p["cup1"] == p0["cup1"] and p["obj2"] > p0["obj2"]


def test_obstacles_and_failures(kitchen_path, catalog):
    session = arplace.Session(arplace.load_scene(kitchen_path), catalog)
    best = session.result()["objects"][0]["best"]
    session.update(failures=[(best["x"], best["y"])])
    assert session.result()["recomputed"]["repeller"] == 1
    assert session.grid("cup1")[0].dtype == np.float32
    session.update(add_obstacles=[{"name": "box", "pose": (best["x"], best["y"], 0.0), "length": 0.3, "width": 0.3}])
    after = session.result()
    assert after["recomputed"]["occupancy"] == 1 and after["recomputed"]["object_arplaces"] == 0
    moved = after["objects"][0]["best"]
    assert (moved["x"], moved["y"]) != (best["x"], best["y"])
    session.update(remove_obstacles=["box"], clear_failures=True)
    again = session.result()["objects"][0]["best"]
    assert (again["x"], again["y"]) == (best["x"], best["y"])


def test_session_grids_are_copies(kitchen_path, catalog):
    session = arplace.Session(arplace.load_scene(kitchen_path), catalog)
    a = session.grid("cup1")
    a[:] = 0.0  # a copy: the session's grid is unchanged
    assert session.grid("cup1").max() > 0.5
    assert session.grid().shape == a.shape  # the pair's
    r = arplace.query(session.scene, "cup1", catalog=catalog, diagnose=False)
    assert np.array_equal(session.grid("cup1"), r.grid)


def test_a_bad_update_changes_nothing(kitchen_path, catalog):
    session = arplace.Session(arplace.load_scene(kitchen_path), catalog)
    before = session.scene.to_yaml()
    with pytest.raises(arplace.InvalidInput, match="no object named 'nope'"):
        session.update(robot_pose=(1.0, 1.0, 0.0), objects={"nope": {"position": (1, 1)}})
    with pytest.raises(arplace.InvalidInput):
        session.update(robot_pose=(float("nan"), 0.0, 0.0))
    with pytest.raises(arplace.InvalidInput, match="robot_pose"):
        session.update(robot_pose="here")
    with pytest.raises(arplace.InvalidInput, match="robot_covariance"):
        session.update(robot_covariance=np.zeros((1000, 1000)))
    with pytest.raises(arplace.InvalidInput, match="unknown update"):
        session.update(teleport=True)
    with pytest.raises(arplace.InvalidInput, match="object names"):
        session.update(objects={1: {"position": (1, 1)}})
    with pytest.raises(arplace.InvalidInput, match="failures"):
        session.update(failures="here")
    assert session.scene.to_yaml() == before
    assert session.result()["recomputed"]["object_arplaces"] == 2  # the first result, nothing else


def test_queries_from_several_threads_equal_the_serial_ones(kitchen_path, catalog):
    scene = arplace.load_scene(kitchen_path)
    serial = {o: arplace.query(scene, o, catalog=catalog, diagnose=False).grid.copy() for o in scene.objects}
    results = []

    def work(k):
        name = scene.objects[k % 2]
        for _ in range(5):
            results.append((name, arplace.query(scene, name, catalog=catalog, diagnose=False).grid))

    assert not run_in_threads(work, 4) and len(results) == 20
    for name, grid in results:
        assert np.array_equal(grid, serial[name])


def test_one_session_shared_by_threads(kitchen_path, catalog):
    session = arplace.Session(arplace.load_scene(kitchen_path), catalog)

    def work(k):
        for i in range(10):
            session.update(robot_pose=(4.0 + 0.05 * ((k + i) % 5), 3.5, -math.pi / 2))
            assert session.result()["objects"]

    assert not run_in_threads(work, 3)


def test_updates_from_several_threads_are_not_lost(kitchen_path, catalog):
    # Each update copies the belief and applies the copy: with the session locked in between, no
    # thread's change is overwritten by another's copy.
    session = arplace.Session(arplace.load_scene(kitchen_path), catalog, places=[])

    def work(k):
        for i in range(10):
            session.update(add_obstacles=[{"name": f"box{k}_{i}", "pose": (0.9 + 0.1 * i, 0.2 + 0.3 * k, 0.0),
                                           "length": 0.05, "width": 0.05}])

    assert not run_in_threads(work, 3)
    assert session.scene.to_yaml().count("name: box") == 30

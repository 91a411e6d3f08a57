"""No crash on any argument: every public function and method, each argument in turn replaced by
values of the wrong type or out of range, raises arplace.Error (InvalidInput, ModelError),
TypeError or ValueError, or returns; never a crash, a hang or another exception."""

import math

import numpy as np
import pytest

import arplace

ODD = [None, math.nan, math.inf, -math.inf, -1, 10 ** 30, "", "x" * 1000, [], {}, object(), b"\x00",
       np.zeros((2000, 2000)), [math.nan] * 3]
ALLOWED = (arplace.Error, TypeError, ValueError)


def calls(root, kitchen_path, scene, catalog, session, travel, capmap, model, runner):
    """(name, function, positional arguments, keyword arguments): valid calls to vary."""
    store = str(root / "data" / "top_right.csv.gz")
    smoke = str(root / "configs" / "gather_smoke.yaml")
    return [
        ("load_scene", arplace.load_scene, [kitchen_path], {}),
        ("Scene.from_dict", arplace.Scene.from_dict, [{"version": 1}], {"path": kitchen_path}),
        ("load_catalog", arplace.load_catalog, [str(root / "models")], {}),
        ("Catalog.from_dict", arplace.Catalog.from_dict,
         [{"robot_radius": 0.25, "types": {"glass": ["top"]}, "grasps": {"top": {"right": model}}}], {}),
        ("query", arplace.query, [scene, "cup1"],
         {"catalog": catalog, "diagnose": False, "layers": False, "plans": False, "repeller_radius": 0.25}),
        ("travel_time", arplace.travel_time, [scene], {"speed": 0.1, "turn_speed": 0.1}),
        ("TravelTime.seconds", travel.seconds, [0.0], {}),
        ("TravelTime.cost_to", travel.cost_to, [3.8, 1.65, 0.0], {}),
        ("Session", arplace.Session, [scene, catalog], {"places": ["cup1"], "pair": None, "complete_travel": False}),
        ("Session.update robot_pose", session.update, [], {"robot_pose": (4.0, 3.0, 0.0)}),
        ("Session.update robot_covariance", session.update, [], {"robot_covariance": np.eye(3) * 0.001}),
        ("Session.update objects", session.update, [], {"objects": {"cup1": {"position": (2.9, 1.9)}}}),
        ("Session.update add_obstacles", session.update, [],
         {"add_obstacles": [{"name": "b", "pose": (1.5, 1.5, 0.0), "length": 0.2, "width": 0.2}]}),
        ("Session.update failures", session.update, [], {"failures": [(2.0, 2.0)]}),
        ("Session.grid", session.grid, ["cup1"], {}),
        ("learn", arplace.learn, [store, "top", "right"], {"energy": 0.95, "seed": 1, "jobs": 1, "evaluate": False}),
        ("gather", arplace.gather, [smoke, ":memory-not-a-store:"], {"jobs": 1, "limit": 1, "progress_interval": 0.5}),
        ("load_capability_map", arplace.load_capability_map, [str(root / "maps" / "b21r_right.capmap")], {}),
        ("CapabilityMap.query", capmap.query, [(0.6, -0.2, 0.8), (1, 0, 0)], {"roll": 0.0, "base": None}),
        ("build_capability_map", arplace.build_capability_map, [str(root / "robots" / "b21r.yaml"), "right"],
         {"voxel": 0.3, "directions": 2, "rolls": 1, "jobs": 1, "seed": 1, "restarts": 0}),
        ("load_model", arplace.load_model, [str(root / "models" / "top_right.gsm.json")], {}),
        ("Model.save", model.save, ["/nonexistent-dir/x.gsm.json"], {}),
        ("EpisodeRunner", arplace.EpisodeRunner, [smoke], {}),
        ("EpisodeRunner.run", runner.run, [0.2, 0.0, -0.7, 0.0], {"rob_dpsi": 0.0, "seed": 1}),
        ("evaluate", arplace.evaluate, [str(root / "evaluation" / "smoke.yaml"), "out"],
         {"jobs": 1, "studies": ["no_such_study"]}),
    ]


def test_no_crash_on_odd_arguments(root, kitchen_path, catalog, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # a gather store or a file named by an odd string lands here
    scene = arplace.load_scene(kitchen_path)
    session = arplace.Session(scene, catalog)
    travel = arplace.travel_time(scene)
    capmap = arplace.load_capability_map(str(root / "maps" / "b21r_right.capmap"))
    model = arplace.load_model(str(root / "models" / "top_right.gsm.json"))
    runner = arplace.EpisodeRunner(str(root / "configs" / "gather_smoke.yaml"))
    tried = 0
    for name, function, args, kwargs in calls(root, kitchen_path, scene, catalog, session, travel, capmap, model, runner):
        slots = [("arg", i) for i in range(len(args))] + [("kw", k) for k in kwargs]
        for kind, slot in slots:
            for odd in ODD:
                a, kw = list(args), dict(kwargs)
                if kind == "arg":
                    a[slot] = odd
                else:
                    kw[slot] = odd
                try:
                    function(*a, **kw)
                except ALLOWED:
                    pass
                except Exception as e:  # anything else is a finding
                    pytest.fail(f"{name}({slot}={odd!r:.40}) raised {type(e).__name__}: {e}")
                tried += 1
    assert tried > 500

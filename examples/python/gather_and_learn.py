#!/usr/bin/env python3
"""From experience to a place: gather episodes, learn a Generalized Success Model, use it in a
query. (README, "Use": gather, learn.)

    PYTHONPATH=build/python /usr/bin/python3 examples/python/gather_and_learn.py [WORK_DIR]
"""

import pathlib
import sys
import tempfile

import arplace

root = pathlib.Path(__file__).resolve().parents[2]
work = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else tempfile.mkdtemp())
work.mkdir(parents=True, exist_ok=True)

# The ANALYTIC stand-in runner of configs/gather_smoke.yaml: 2,601 episodes in well under a second.
store = work / "smoke.sqlite"
summary = arplace.gather(str(root / "configs" / "gather_smoke.yaml"), str(store), jobs=2,
                         progress=lambda p: print(f"gather: {p['done']}/{p['total']} requests", flush=True))
print(f"gathered {summary['committed']} rows: {summary['outcomes']}")

# Learning from the shipped MuJoCo experience of the top grasp (data/top_right.csv.gz).
learned = arplace.learn(str(root / "data" / "top_right.csv.gz"), "top", "right", jobs=2, evaluate=False)
print(f"learned {learned.model} from {learned.rows} rows, {learned.boundaries} of {learned.poses} poses with a "
      f"boundary; training accuracy {learned.evaluation['training_accuracy']:.3f}")
learned.model.save(str(work / "top_right.gsm.json"))

# A catalog with the new model in memory and the shipped side model from its file.
catalog = arplace.Catalog.from_dict({"robot_radius": 0.25, "types": {"cup": ["side"], "glass": ["top"]},
                                     "grasps": {"side": {"right": "side_right.gsm.json"},
                                                "top": {"right": learned.model}}},
                                    path=str(root / "models" / "catalog.yaml"))
result = arplace.query(arplace.load_scene(str(root / "scenes" / "kitchen.scene.yaml")), "obj2", catalog=catalog)
print(f"obj2 with the learned top model: p = {result.best['p']:.3f} ({result.best['grasp']} grasp)")

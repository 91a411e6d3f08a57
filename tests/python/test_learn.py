"""arplace.learn, models and catalogs from dicts: the command line's model, bit for bit."""

import json
import subprocess

import pytest

import arplace


@pytest.fixture(scope="module")
def top(root):
    return arplace.learn(str(root / "data" / "top_right.csv.gz"), "top", "right", evaluate=False, jobs=2)


def test_the_learned_model_is_the_command_lines(top, root, cli, tmp_path):
    out = tmp_path / "top.gsm.json"
    subprocess.run([cli, "learn", "--store", str(root / "data" / "top_right.csv.gz"), "--grasp", "top", "--arm", "right",
                    "--out", str(out), "--no-evaluation", "--jobs", "2"], check=True, capture_output=True)
    assert top.model.to_dict() == json.loads(out.read_text())
    assert top.model.grasp == "top" and top.model.arm == "right" and top.model.features == ["dx_obj"]
    assert 0 < top.boundaries <= top.poses and top.rows > 10000
    assert 0.5 < top.evaluation["training_accuracy"] <= 1.0 and "holdout_accuracy" not in top.evaluation
    # Saved and read back: the same file.
    top.model.save(str(tmp_path / "again.gsm.json"))
    assert arplace.load_model(str(tmp_path / "again.gsm.json")).to_dict() == top.model.to_dict()


def test_a_catalog_of_models_in_memory_answers_as_the_files_do(top, root, kitchen_path, catalog):
    shipped = arplace.load_model(str(root / "models" / "top_right.gsm.json"))
    fields = {"robot_radius": 0.25, "types": {"cup": ["side"], "glass": ["top"]},
              "grasps": {"side": {"right": "side_right.gsm.json"}, "top": {"right": shipped}}}
    mine = arplace.Catalog.from_dict(fields, path=str(root / "models" / "catalog.yaml"))
    assert fields["grasps"]["top"]["right"] is shipped  # the caller's dict is not changed
    assert mine.types == {"cup": ["side"], "glass": ["top"]}
    scene = arplace.load_scene(kitchen_path)
    a = arplace.query(scene, "obj2", catalog=mine, diagnose=False)
    b = arplace.query(scene, "obj2", catalog=catalog, diagnose=False)
    assert (a.grid == b.grid).all() and a.best == b.best


def test_catalog_errors_name_the_field(top):
    with pytest.raises(arplace.InvalidInput, match="robot_radius: missing field"):
        arplace.Catalog.from_dict({"types": {"cup": ["side"]}, "grasps": {"side": {"right": top.model}}})
    with pytest.raises(arplace.ModelError, match="grasp"):  # a top model listed for the side grasp
        arplace.Catalog.from_dict({"robot_radius": 0.25, "types": {"cup": ["side"]}, "grasps": {"side": {"right": top.model}}})
    with pytest.raises(arplace.InvalidInput, match="robot_radius"):
        arplace.Catalog.from_dict({"robot_radius": -1, "types": {"cup": ["side"]}, "grasps": {"side": {"right": top.model}}})
    with pytest.raises(arplace.InvalidInput, match="types"):
        arplace.Catalog.from_dict({"robot_radius": 0.25, "types": {"cup": ["nope"]},
                                   "grasps": {"side": {"right": top.model}}})


def test_learn_errors(root, tmp_path):
    with pytest.raises(arplace.InvalidInput, match="no such file"):
        arplace.learn(str(tmp_path / "none.sqlite"), "side")
    with pytest.raises(arplace.InvalidInput, match="arm"):
        arplace.learn(str(root / "data" / "top_right.csv.gz"), "top", "middle")
    with pytest.raises(arplace.InvalidInput, match="energy"):
        arplace.learn(str(root / "data" / "top_right.csv.gz"), "top", energy=0.0)
    with pytest.raises(arplace.ModelError):
        arplace.load_model(str(root / "scenes" / "kitchen.scene.yaml"))

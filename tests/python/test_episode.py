"""arplace.EpisodeRunner: one MuJoCo episode from Python reproduces the shipped experience."""

import csv
import gzip
import math
import random

import pytest

import arplace
from conftest import run_in_threads


@pytest.fixture(scope="module")
def executed(root):
    """20 rows of data/side_right.csv.gz that were executed (not labelled by a prefilter), seeded."""
    with gzip.open(root / "data" / "side_right.csv.gz", "rt") as f:
        rows = [r for r in csv.DictReader(f) if float(r["duration_s"]) > 0]
    return random.Random(16).sample(rows, 20)


def run(runner, row):
    return runner.run(float(row["obj_dx"]), float(row["obj_dpsi"]), float(row["rob_dx"]), float(row["rob_dy"]),
                      float(row["rob_dpsi"]), int(row["sim_seed"]))


def test_episodes_reproduce_the_shipped_rows(root, executed):
    runner = arplace.EpisodeRunner(str(root / "configs" / "gather_side.yaml"))
    assert runner.task == {"grasp": "side", "object": "cup", "arm": "right", "runner": "mujoco"}
    for row in executed:
        result = run(runner, row)
        assert (result["outcome"], result["reason"]) == (row["outcome"], row["reason"]), row
        assert result["duration_s"] == float(row["duration_s"])  # the same simulation, bit for bit


def test_one_runner_shared_by_threads(root, executed):
    runner = arplace.EpisodeRunner(str(root / "configs" / "gather_side.yaml"))
    results = {}

    def work(k):
        for i in range(k, len(executed), 2):
            results[i] = run(runner, executed[i])

    assert not run_in_threads(work, 2)
    assert [results[i]["outcome"] for i in range(len(executed))] == [r["outcome"] for r in executed]


def test_bad_arguments(root, tmp_path):
    runner = arplace.EpisodeRunner(str(root / "configs" / "gather_smoke.yaml"))
    with pytest.raises(arplace.InvalidInput, match="rob_dx"):
        runner.run(0.2, 0.0, math.nan, 0.0)
    with pytest.raises(TypeError):
        runner.run(0.2, 0.0, -0.7, 0.0, 0.0, -1)  # a seed is unsigned
    with pytest.raises(arplace.InvalidInput, match="nope.yaml"):
        arplace.EpisodeRunner(str(tmp_path / "nope.yaml"))

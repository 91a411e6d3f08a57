"""Capability maps from Python: the command line's queries and files."""

import json
import math
import subprocess

import numpy as np
import pytest

import arplace


@pytest.fixture(scope="module")
def right(root):
    return arplace.load_capability_map(str(root / "maps" / "b21r_right.capmap"))


def cli_json(cli, *args):
    return json.loads(subprocess.run([cli, *args, "--json", "-"], check=True, capture_output=True, text=True).stdout)


def test_header_and_query_equal_the_command_lines(right, root, cli):
    path = str(root / "maps" / "b21r_right.capmap")
    assert right.header == cli_json(cli, "capmap", "info", "--map", path)
    for tool, approach, roll, base in (((0.6, -0.2, 0.8), (1, 0, 0), 0.0, None), ((0.1, 0.2, 0.75), (0, 0, -1), 0.5, None),
                                      ((0.0, 0.0, 0.8), (1, 0, 0), 0.0, (-0.6, 0.2, 0.1))):
        args = ["capmap", "query", "--map", path, "--tool", ",".join(map(str, tool)),
                "--approach", ",".join(map(str, approach)), "--roll", str(roll)]
        if base:
            args += ["--base", ",".join(map(str, base))]
        assert right.query(tool, approach, roll, base) == cli_json(cli, *args)


def test_the_reachability_index_is_laid_out_by_voxel(right):
    h = right.header
    index = right.reachability_index()
    assert index.shape == tuple(reversed(h["dims"])) and index.dtype == np.float32
    assert 0.0 <= index.min() and index.max() <= 1.0
    assert index.mean() == pytest.approx(h["reachable_fraction"], rel=1e-5)
    # Far beyond the arm's reach (a corner of the grid): nothing reachable.
    assert index[0, 0, 0] == 0.0


def test_a_small_build_is_the_command_lines_file(root, cli, tmp_path):
    robot = str(root / "robots" / "b21r.yaml")
    calls = []
    built = arplace.build_capability_map(robot, "right", voxel=0.15, directions=8, rolls=1, jobs=2,
                                         progress=lambda done, total: calls.append((done, total)))
    built.save(str(tmp_path / "py.capmap"))
    subprocess.run([cli, "capmap", "build", "--robot", robot, "--arm", "right", "--out", str(tmp_path / "cli.capmap"),
                    "--voxel", "0.15", "--directions", "8", "--rolls", "1", "--jobs", "2", "--quiet"],
                   check=True, capture_output=True)
    assert (tmp_path / "py.capmap").read_bytes() == (tmp_path / "cli.capmap").read_bytes()
    assert sorted(calls)[-1] == (8, 8) and len(calls) == 8


def test_an_exception_from_progress_stops_the_build(root):
    def stop(done, total):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        arplace.build_capability_map(str(root / "robots" / "b21r.yaml"), voxel=0.15, directions=8, rolls=1, progress=stop)


def test_bad_arguments(right, root):
    with pytest.raises(arplace.InvalidInput, match="approach"):
        right.query((0.5, 0.0, 0.8), (0, 0, 0))
    with pytest.raises(arplace.InvalidInput, match="roll"):
        right.query((0.5, 0.0, 0.8), (1, 0, 0), math.nan)
    with pytest.raises(arplace.InvalidInput, match="tool"):
        right.query((0.5, 0.0), (1, 0, 0))
    with pytest.raises(arplace.InvalidInput, match="arm"):
        arplace.build_capability_map(str(root / "robots" / "b21r.yaml"), "middle")
    with pytest.raises(arplace.ModelError):
        arplace.load_capability_map(str(root / "models" / "top_right.gsm.json"))

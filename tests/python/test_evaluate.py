"""arplace.evaluate: the command line's studies from Python, stopped cleanly on request."""

import json
import subprocess

import pytest

import arplace


def without_wall_times(value):
    if isinstance(value, dict):
        return {k: without_wall_times(v) for k, v in value.items() if k != "wall_s"}
    if isinstance(value, list):
        return [without_wall_times(v) for v in value]
    return value


def test_the_smoke_evaluation_equals_the_command_lines(root, cli, tmp_path):
    config = str(root / "evaluation" / "smoke.yaml")
    calls = []
    summary = arplace.evaluate(config, str(tmp_path / "py"), jobs=2, progress=lambda *a: calls.append(a))
    subprocess.run([cli, "evaluate", config, "--out", str(tmp_path / "cli"), "--jobs", "2", "--quiet"], check=True,
                   capture_output=True)
    written = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert without_wall_times(summary) == without_wall_times(written)
    assert without_wall_times(json.loads((tmp_path / "py" / "summary.json").read_text())) == without_wall_times(written)
    assert sorted(p.name for p in (tmp_path / "py").iterdir()) == sorted(p.name for p in (tmp_path / "cli").iterdir())
    studies = {c[0] for c in calls}
    assert {"placement", "two_objects"} <= studies
    assert all(done <= total for _, done, total in calls)


def test_one_study_and_a_clean_stop(root, tmp_path):
    config = str(root / "evaluation" / "smoke.yaml")
    summary = arplace.evaluate(config, str(tmp_path / "u"), studies=["utility"])
    assert summary["utility"] and not summary["placement"]

    def stop(study, done, total):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        arplace.evaluate(config, str(tmp_path / "stopped"), progress=stop)
    assert not (tmp_path / "stopped").exists()  # nothing half-written


def test_bad_arguments(root, tmp_path):
    config = str(root / "evaluation" / "smoke.yaml")
    with pytest.raises(arplace.InvalidInput, match="unknown study 'nope'"):
        arplace.evaluate(config, str(tmp_path / "x"), studies=["nope"])
    with pytest.raises(arplace.InvalidInput, match="jobs"):
        arplace.evaluate(config, str(tmp_path / "x"), jobs=0)
    with pytest.raises(arplace.InvalidInput, match="missing.yaml"):
        arplace.evaluate(str(tmp_path / "missing.yaml"), str(tmp_path / "x"))

"""Every example of examples/python runs (README, "Use") and says what it should."""

import os
import pathlib
import subprocess
import sys

import pytest

EXAMPLES = pathlib.Path(__file__).resolve().parents[2] / "examples" / "python"
EXPECTED = {
    "capability_map.py": "approaching forward: reachable",
    "draw_arplace.py": "wrote arplace.png",
    "gather_and_learn.py": "obj2 with the learned top model",
    "plans.py": "best plan by utility: E",
    "query_place.py": "cup1: stand at x=",
    "session_updates.py": "a stool appeared",
    "travel_time.py": "a robot five times as fast",
}


def test_every_example_is_listed():
    assert sorted(p.name for p in EXAMPLES.glob("*.py")) == sorted(EXPECTED)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_example_runs(name, tmp_path):
    done = subprocess.run([sys.executable, str(EXAMPLES / name)], cwd=tmp_path, env=os.environ.copy(),
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert EXPECTED[name] in done.stdout
    if name == "draw_arplace.py":
        assert (tmp_path / "arplace.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"

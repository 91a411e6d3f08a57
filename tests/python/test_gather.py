"""arplace.gather: the command line's store, a progress callback, and a clean stop (an exception
from the callback or Ctrl-C) after which a second call resumes."""

import os
import signal
import subprocess
import sys
import textwrap

import pytest

import arplace


def export(cli, store, csv):
    subprocess.run([cli, "store", "export", "--store", str(store), "--csv", str(csv)], check=True, capture_output=True)
    return csv.read_text()


def test_the_store_is_the_command_lines(root, cli, tmp_path):
    config = str(root / "configs" / "gather_smoke.yaml")
    calls = []
    summary = arplace.gather(config, str(tmp_path / "py.sqlite"), jobs=2, progress=calls.append, progress_interval=0.0)
    subprocess.run([cli, "gather", config, "--store", str(tmp_path / "cli.sqlite"), "--jobs", "2", "--quiet"],
                   check=True, capture_output=True)
    assert export(cli, tmp_path / "py.sqlite", tmp_path / "py.csv") == export(cli, tmp_path / "cli.sqlite", tmp_path / "cli.csv")
    assert summary["complete"] and summary["committed"] == summary["requests"] == summary["store_rows"] == 2601
    assert summary["executed"] + summary["labelled"] == 2601
    assert calls and calls[-1]["done"] == calls[-1]["total"] == 2601
    assert all(a["done"] <= b["done"] for a, b in zip(calls, calls[1:]))


def test_an_exception_from_progress_stops_and_a_second_call_resumes(root, cli, tmp_path):
    config = str(root / "configs" / "gather_smoke.yaml")
    store = tmp_path / "s.sqlite"
    seen = []

    def stop_on_the_third(p):
        seen.append(p["done"])
        if len(seen) == 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        arplace.gather(config, str(store), progress=stop_on_the_third, progress_interval=0.0)
    again = arplace.gather(config, str(store))
    assert 0 < again["already_stored"] < 2601 and again["store_rows"] == 2601
    subprocess.run([cli, "gather", config, "--store", str(tmp_path / "whole.sqlite"), "--quiet"], check=True,
                   capture_output=True)
    assert export(cli, store, tmp_path / "a.csv") == export(cli, tmp_path / "whole.sqlite", tmp_path / "b.csv")


def test_ctrl_c_interrupts_a_mujoco_gathering(root, tmp_path):
    # A real SIGINT to a Python process gathering MuJoCo episodes (about 40 ms each): it stops with
    # KeyboardInterrupt within seconds, the rows finished are in the store.
    store = tmp_path / "m.sqlite"
    script = textwrap.dedent(f"""
        import sys, arplace
        def progress(p):
            print("progress", p["done"], flush=True)
        try:
            arplace.gather({str(root / "configs" / "gather_side.yaml")!r}, {str(store)!r}, limit=5000,
                           progress=progress, progress_interval=0.1)
        except KeyboardInterrupt:
            print("interrupted", flush=True)
            sys.exit(7)
        print("finished", flush=True)
    """)
    proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True, env=os.environ.copy())
    try:
        assert proc.stdout.readline().startswith("progress")
        proc.send_signal(signal.SIGINT)
        out = proc.communicate(timeout=60)[0]
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 7 and "interrupted" in out
    rows = arplace.gather(str(root / "configs" / "gather_side.yaml"), str(store), limit=1)["already_stored"]
    assert 0 < rows < 5000


def test_bad_arguments(root, tmp_path):
    config = str(root / "configs" / "gather_smoke.yaml")
    with pytest.raises(arplace.InvalidInput, match="jobs"):
        arplace.gather(config, str(tmp_path / "x.sqlite"), jobs=0)
    with pytest.raises(arplace.InvalidInput, match="progress"):
        arplace.gather(config, str(tmp_path / "x.sqlite"), progress=5)
    with pytest.raises(arplace.InvalidInput, match="shard"):
        arplace.gather(config, str(tmp_path / "x.sqlite"), shard=(2, 2))
    with pytest.raises(arplace.InvalidInput, match="nope.yaml"):
        arplace.gather(str(tmp_path / "nope.yaml"), str(tmp_path / "x.sqlite"))

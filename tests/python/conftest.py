"""Shared fixtures of the Python module's tests (run by CTest: tests/CMakeLists.txt)."""

import copy
import os
import pathlib
import threading

import pytest
import yaml

import arplace

ROOT = pathlib.Path(__file__).resolve().parents[2]
KITCHEN = ROOT / "scenes" / "kitchen.scene.yaml"


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def cli():
    """The arplace program of the same build (ARPLACE_CLI, set by CTest)."""
    path = os.environ.get("ARPLACE_CLI")
    if not path:
        pytest.fail("ARPLACE_CLI is not set: run the tests through CTest")
    return path


@pytest.fixture(scope="session")
def catalog():
    return arplace.load_catalog(str(ROOT / "models"))


@pytest.fixture(scope="session")
def kitchen_dict():
    with open(KITCHEN) as f:
        scene = yaml.safe_load(f)
    # PyYAML reads YAML 1.1, where the key `on` is the boolean True (docs/python.md).
    for o in scene["objects"]:
        o["on"] = o.pop(True)
    return scene


@pytest.fixture
def kitchen(kitchen_dict):
    """A fresh deep copy of the kitchen scene as a dict, to modify."""
    return copy.deepcopy(kitchen_dict)


@pytest.fixture(scope="session")
def kitchen_path():
    return str(KITCHEN)


def run_in_threads(work, count, timeout=120):
    """Runs work(k) for k in range(count) on as many threads at once; returns what they raised."""
    errors = []

    def guarded(k):
        try:
            work(k)
        except Exception as e:  # reported to the test
            errors.append(e)

    threads = [threading.Thread(target=guarded, args=(k,)) for k in range(count)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=timeout)
    assert not any(t.is_alive() for t in threads), "a thread did not finish"
    return errors

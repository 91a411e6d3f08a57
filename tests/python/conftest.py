"""Shared fixtures of the Python module's tests (run by CTest: tests/CMakeLists.txt)."""

import copy
import os
import pathlib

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

"""The type stubs (python/arplace/__init__.pyi) list exactly what the module exports."""

import ast
import pathlib

import arplace

STUB = pathlib.Path(__file__).resolve().parents[2] / "python" / "arplace" / "__init__.pyi"


def stub_names():
    names = {}
    for node in ast.parse(STUB.read_text()).body:
        if isinstance(node, ast.ClassDef):
            names[node.name] = {n.name for n in node.body if isinstance(n, ast.FunctionDef)}
        elif isinstance(node, ast.FunctionDef):
            names[node.name] = None
    return names


def test_every_export_has_a_stub_and_every_stub_an_export():
    names = stub_names()
    assert sorted(arplace.__all__) == sorted(names)


def test_every_public_member_of_a_class_has_a_stub():
    for name, members in stub_names().items():
        cls = getattr(arplace, name)
        if members is None or issubclass(cls, Exception):
            continue
        public = {m for m in dir(cls) if not m.startswith("_")}
        assert public == members - {"__init__"}, name

#!/usr/bin/env python3
"""The Python module's overhead (issue 16, item 5; docs/python.md): arplace.query against the same
query in C++ (bench/bench_session.cpp kitchenSceneQuery, Google Benchmark), measured in one run,
alternating the two sides.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_overhead.py [BUILD_DIR] [ROUNDS]

Each round starts the C++ benchmark (its median of 5 repetitions of at least 0.2 s) and then a
Python process that times the query with timeit (the median of 5 repeats of as many calls as take
about 0.2 s), so that both sides run in a fresh process with the same allocator history; the table
gives the median over the rounds of each side and their ratio.
"""

import json
import pathlib
import statistics
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
build = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "build"
rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 3


def cpp_us(obj):
    out = subprocess.run([str(build / "bench" / "arplace_bench_session"), f"--benchmark_filter=kitchenSceneQuery/{obj}$",
                          "--benchmark_repetitions=5", "--benchmark_min_time=0.2", "--benchmark_format=json"],
                         check=True, capture_output=True, text=True).stdout
    rows = json.loads(out)["benchmarks"]
    return next(r["real_time"] for r in rows if r.get("aggregate_name") == "median")


TIMED = """
import json, statistics, sys, timeit
import arplace
scene = arplace.load_scene(sys.argv[1])
catalog = arplace.load_catalog(sys.argv[2])
obj = sys.argv[3]
def call():
    return arplace.query(scene, obj, catalog=catalog, diagnose=False).grid
timer = timeit.Timer(call)
number, _ = timer.autorange()
wall = statistics.median(t / number for t in timer.repeat(repeat=5, number=number)) * 1e6
print(json.dumps({"wall_us": wall}))
"""


def python_us(obj):
    out = subprocess.run([sys.executable, "-c", TIMED, str(ROOT / "scenes" / "kitchen.scene.yaml"), str(ROOT / "models"), obj],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)


print(f"{'object':<8} {'C++ [us]':>10} {'Python [us]':>12} {'Python / C++':>13}")
for obj in ("cup1", "obj2"):
    cpp, py = [], []
    for _ in range(rounds):
        cpp.append(cpp_us(obj))
        py.append(python_us(obj)["wall_us"])
    c, p = statistics.median(cpp), statistics.median(py)
    print(f"{obj:<8} {c:>10.1f} {p:>12.1f} {p / c:>13.3f}")

"""The vehicle kernels compiled ahead, in a second process, while the FEM stages run.

The warm-up must (1) take over all the vehicle stages' compiling on a cold numba cache, so
the run's own process compiles none of it, (2) leave every result as it was (in
test_pipeline_run.py, on the example's run), and (3) stand down where forking is unsafe.
"""

from __future__ import annotations

import json
import os
import pickle
import shutil
import subprocess
import sys
import threading

import pytest

from dihw.pipeline import compile_ahead

FILES = (
    "project_rack_pinion.toml",
    "eddy_rack_pinion_base.toml",
    "quarter_car_rear.toml",
    "full_car.toml",
)

# Runs the example project (shortened to 0.2 s) on an empty numba cache and counts, by
# module, the functions numba compiles in this process (cache loads are not compiles).
COLD_RUN = """
import collections, json, sys
import numba
from numba.core import event
from dihw.pipeline.run import run_project

compiled = collections.Counter()

class Count(event.Listener):
    def on_start(self, ev):
        pass

    def on_end(self, ev):
        compiled[".".join(ev.data["dispatcher"].py_func.__module__.split(".")[:2])] += 1

def control(x):
    return x + 1

lines = []
with event.install_listener("numba:compile", Count()):
    run_project(sys.argv[1], sys.argv[2], log=lines.append, compile_ahead=sys.argv[3] == "1")
    numba.njit(control)(1)  # a compile in this process, which the listener must see
print(json.dumps({"compiled": compiled, "log": lines}))
"""


@pytest.fixture()
def short_example(tmp_path, repo_root):
    for name in FILES:
        shutil.copy(repo_root / "designs" / name, tmp_path / name)
    project = tmp_path / FILES[0]
    text = project.read_text()
    assert 'duration = "5 s"' in text
    project.write_text(text.replace('duration = "5 s"', 'duration = "0.2 s"'))
    return project


@pytest.mark.skipif(not compile_ahead.available(), reason="no fork, one CPU or threads alive")
def test_a_cold_run_compiles_no_vehicle_kernel_in_its_own_process(short_example, tmp_path):
    cache = tmp_path / "numba"
    cache.mkdir()
    got = subprocess.run(
        [sys.executable, "-c", COLD_RUN, str(short_example), str(tmp_path / "out"), "1"],
        env=os.environ | {"NUMBA_CACHE_DIR": str(cache)},
        capture_output=True,
        text=True,
        check=True,
    )
    run = json.loads(got.stdout.splitlines()[-1])
    log = "\n".join(run["log"])
    assert "[3/5] vehicle: computing" in log and "kernels compiled ahead" in log
    assert "[4/5] full_car: computing" in log
    assert log.count("kernels compiled ahead") == 2
    # the listener sees this process's compiles (the control compiled after the run) ...
    assert run["compiled"].get("__main__", 0) == 1
    # ... and none of the vehicle engines' (every kernel came from the warm-up's entries)
    assert run["compiled"].get("dihw.vehicle", 0) == 0
    # numba's cache index of a function can cross its keys between two processes saving
    # at once; only the engines' kernels, which check what they were compiled as, may
    # hold several entries (variants); every helper on disk holds one
    for index in cache.rglob("*.nbi"):
        with index.open("rb") as f:
            pickle.load(f)  # numba's version
            _stamp, overloads = pickle.loads(f.read())
        if "variant_kernel" not in index.name and "full_car_kernel" not in index.name:
            assert len(overloads) <= 1, (index.name, list(overloads))


def test_warm_ups_write_nothing(short_example, tmp_path):
    from dihw.pipeline.project import load_project
    from dihw.pipeline.stage_fullcar import warm_up_full_car
    from dihw.pipeline.stage_vehicle import warm_up_vehicle

    project = load_project(short_example)
    before = sorted(p.name for p in short_example.parent.iterdir())
    warm_up_vehicle(project, frozenset({"flywheel", "eddy"}))
    warm_up_full_car(project, frozenset({"flywheel", "eddy"}))
    assert sorted(p.name for p in short_example.parent.iterdir()) == before


def test_no_warm_up_while_another_thread_runs():
    stop = threading.Event()
    other = threading.Thread(target=stop.wait)
    other.start()
    try:
        assert not compile_ahead.available()
        ahead = compile_ahead.CompileAhead(None, [("vehicle", lambda p, u: None, frozenset())])
        assert not ahead.started
        assert not ahead.wait("vehicle")
    finally:
        stop.set()
        other.join()


@pytest.mark.skipif(not compile_ahead.available(), reason="no fork, one CPU or threads alive")
def test_a_failed_warm_up_leaves_the_stage_to_compile_for_itself():
    def fails(project, upstream):
        raise RuntimeError("warm-up broke")

    ahead = compile_ahead.CompileAhead(None, [("vehicle", fails, frozenset())])
    assert ahead.started
    assert not ahead.wait("vehicle")  # over, in vain: the stage compiles for itself
    assert not ahead.wait("full_car")  # it had no warm-up
    ahead.close()

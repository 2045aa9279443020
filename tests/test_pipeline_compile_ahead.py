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

# Runs the example project (shortened to 0.2 s) on an empty numba cache and records the
# functions numba compiles in this process (cache loads are not compiles): module, and
# how many progress lines had been logged by then (which stage was running).
COLD_RUN = """
import json, sys
import numba
from numba.core import event
from dihw.pipeline.run import run_project

lines, compiled = [], []

class Record(event.Listener):
    def on_start(self, ev):
        pass

    def on_end(self, ev):
        compiled.append((ev.data["dispatcher"].py_func.__module__, len(lines)))

def control(x):
    return x + 1

with event.install_listener("numba:compile", Record()):
    res = run_project(sys.argv[1], sys.argv[2], log=lines.append, compile_ahead=sys.argv[3] == "1")
    numba.njit(control)(1)  # a compile in this process, which the listener must see
rows = {k: res.results[k]["rows"] for k in ("vehicle", "full_car")}
print(json.dumps({"compiled": compiled, "log": lines, "rows": rows}))
"""


LINUX = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="fork: Linux only")


@pytest.fixture()
def short_example(tmp_path, repo_root):
    for name in FILES:
        shutil.copy(repo_root / "designs" / name, tmp_path / name)
    project = tmp_path / FILES[0]
    text = project.read_text()
    assert 'duration = "5 s"' in text
    project.write_text(text.replace('duration = "5 s"', 'duration = "0.2 s"'))
    return project


@pytest.mark.skipif(
    not sys.platform.startswith("linux") or len(os.sched_getaffinity(0)) < 2,
    reason="compiling ahead needs Linux's fork and two CPUs",
)
def test_a_cold_run_compiles_every_vehicle_kernel_before_its_stage_runs(short_example, tmp_path):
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
    log = run["log"]
    at = {}  # each stage's first line (computing), by its tag
    for i, line in enumerate(log):
        at.setdefault(line.split(":")[0], i)
    assert "kernels compiled ahead" in log[at["[3/5] vehicle"]]
    assert "kernels compiled ahead" in log[at["[4/5] full_car"]]
    compiled = [(module, when) for module, when in run["compiled"]]
    # the listener sees this process's compiles (the control compiled after the run) ...
    assert compiled[-1] == ("__main__", len(log))
    # ... none of the quarter car's (the child compiled them) ...
    assert not [c for c in compiled if c[0].startswith("dihw.vehicle.quarter_car")]
    # ... and the full car's only while the vehicle stage waited for the child (before
    # its first line), none while any stage ran: the stages found every kernel compiled
    full = [when for module, when in compiled if module.startswith("dihw.vehicle")]
    assert full and set(full) == {at["[3/5] vehicle"]}
    # the same numbers as the stages compiling for themselves (here, in this process)
    from dihw.pipeline.run import run_project

    plain = run_project(short_example, tmp_path / "plain", log=None, compile_ahead=False)
    for stage in ("vehicle", "full_car"):
        assert json.loads(json.dumps(plain.results[stage]["rows"])) == run["rows"][stage]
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


@LINUX
def test_a_failed_warm_up_leaves_the_stage_to_compile_for_itself(monkeypatch):
    # earlier tests in this process leave threads (tqdm's monitor, Dask's IO loop), which
    # make available() refuse; the child here only raises, so forking beside them is safe
    monkeypatch.setattr(compile_ahead, "available", lambda: True)

    def fails(project, upstream):
        raise RuntimeError("warm-up broke")

    ahead = compile_ahead.CompileAhead(None, [("vehicle", fails, frozenset())])
    assert ahead.started
    assert not ahead.wait("vehicle")  # over, in vain: the stage compiles for itself
    assert not ahead.wait("full_car")  # it had no warm-up
    ahead.close()


@LINUX
def test_later_warm_ups_run_in_this_process_at_the_first_wait(monkeypatch):
    monkeypatch.setattr(compile_ahead, "available", lambda: True)  # as above
    ran = []
    ahead = compile_ahead.CompileAhead(
        None,
        [
            ("vehicle", lambda project, upstream: None, frozenset()),
            ("full_car", lambda project, upstream: ran.append(upstream), frozenset({"eddy"})),
        ],
    )
    assert ahead.started and ran == []  # the child took the first; the second waits here
    assert ahead.wait("vehicle")
    assert ran == [frozenset({"eddy"})]  # run before blocking on the child
    assert ahead.wait("full_car")
    assert ran == [frozenset({"eddy"})]  # once
    ahead.close()


class _Stage:
    """A stand-in stage: computes a number, compiles nothing."""

    def __init__(self, name, compiles_kernels=False):
        self.name, self.needs, self.compiles_kernels = name, (), compiles_kernels

    def applies(self, project):
        return True

    def inputs(self, project):
        return {}

    def run(self, project, upstream, out_dir):
        return {"value": 1.0}

    def checks(self, project, result):
        return []

    def plots(self, result, out_dir):
        return {}


class _WarmStage(_Stage):
    def warm_up(self, project, upstream):
        pass


@pytest.mark.parametrize(
    ("stages", "ahead"),
    [
        # the FEM before the vehicle stages: both warm-ups
        (["fem", "vehicle*", "full_car*"], ["vehicle", "full_car"]),
        # one warm-up with nothing before it computing: the stage compiles for itself
        (["vehicle*"], []),
        # two warm-ups side by side even with nothing before
        (["vehicle*", "full_car*"], ["vehicle", "full_car"]),
        # never beside a stage that compiles engine kernels itself (the coils' lag penalty)
        (["fem", "coils!", "vehicle*", "full_car*"], []),
        # ... unless it comes after the first warm-up, which is over by then
        (["fem", "vehicle*", "coils!", "full_car*"], ["vehicle", "full_car"]),
    ],
)
def test_which_stages_compile_ahead(tmp_path, monkeypatch, stages, ahead):
    from dihw.pipeline import run as run_module
    from dihw.pipeline.cache import StageCache

    started = []

    class Recorder:  # stands for CompileAhead: records the jobs, warms nothing
        def __init__(self, project, jobs):
            started.append([name for name, _, _ in jobs])
            self.names = ()

        def close(self):
            pass

    monkeypatch.setattr(run_module, "CompileAhead", Recorder)
    todo = tuple(
        _WarmStage(s[:-1])
        if s.endswith("*")
        else _Stage(s.rstrip("!"), compiles_kernels=s.endswith("!"))
        for s in stages
    )
    results, _, hits = run_module.run_stages(None, StageCache(tmp_path), todo)
    assert started == [ahead]
    assert not any(hits.values()) and all(r["value"] == 1.0 for r in results.values())

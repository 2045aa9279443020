"""The compiled engines' numba cache follows every engine source, not only the kernel's file.

numba alone keeps serving a cached caller after a callee in another file changed (its
documented limit): dihw.vehicle.compiled_cache stamps the cache with a fingerprint of all
engine sources and flushes it when they change. Checked here on a real numba disk cache.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap

from dihw.vehicle import compiled_cache
from dihw.vehicle.compiled_cache import (
    ENGINE_FINGERPRINT,
    ENGINE_SOURCES,
    STAMP_NAME,
    flush_if_sources_changed,
    sources_fingerprint,
)

_CALLER = """
import numba
from callee import inc

@numba.njit(cache=True)
def f(x):
    return inc(x)
"""

_RUN = """
import sys
sys.path.insert(0, {here!r})
import caller
{guard}
value = caller.f(1)
print(value, caller.f.stats.cache_hits.get(caller.f.signatures[0], 0))
"""


def _run(tmp_path, guard: str = "") -> tuple[int, int]:
    code = _RUN.format(here=str(tmp_path), guard=guard)
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=tmp_path
    ).stdout.split()
    return int(out[0]), int(out[1])


def test_fingerprint_changes_with_any_source(tmp_path):
    a, b = tmp_path / "a.py", tmp_path / "b.py"
    a.write_text("x = 1\n")
    b.write_text("y = 2\n")
    before = sources_fingerprint([a, b])
    assert sources_fingerprint([a, b]) == before
    b.write_text("y = 3\n")
    assert sources_fingerprint([a, b]) != before
    assert 0 <= before < 2**60


def test_engine_fingerprint_covers_the_engines_and_their_shared_laws_and_tables():
    assert set(ENGINE_SOURCES) >= {
        "dihw.vehicle.compiled_laws",
        "dihw.vehicle.compiled_table",
        "dihw.vehicle.quarter_car.compiled",
        "dihw.vehicle.full_car.compiled",
    }
    paths = compiled_cache._engine_paths()
    assert all(p.is_file() for p in paths)
    assert sources_fingerprint(paths) == ENGINE_FINGERPRINT


def test_a_changed_callee_is_served_stale_by_numba_alone_and_fresh_with_the_stamp(tmp_path):
    (tmp_path / "callee.py").write_text(
        "import numba\n\n@numba.njit(cache=True)\ndef inc(x):\n    return x + 1\n"
    )
    (tmp_path / "caller.py").write_text(textwrap.dedent(_CALLER))
    assert _run(tmp_path) == (2, 0)  # compiled and cached
    assert _run(tmp_path) == (2, 1)  # served from the cache
    (tmp_path / "callee.py").write_text(
        "import numba\n\n@numba.njit(cache=True)\ndef inc(x):\n    return x + 10\n"
    )
    # numba's limit: the caller's file did not change, so its stale code is served
    assert _run(tmp_path) == (2, 1)
    guard = (
        "from dihw.vehicle.compiled_cache import flush_if_sources_changed, sources_fingerprint\n"
        "from pathlib import Path\n"
        "fp = sources_fingerprint([Path('callee.py'), Path('caller.py')])\n"
        "print('flushed' if flush_if_sources_changed(caller, fp) else 'kept', file=sys.stderr)"
    )
    assert _run(tmp_path, guard) == (11, 0)  # stamp differed: flushed, compiled afresh
    assert _run(tmp_path, guard) == (11, 1)  # stamp matches: the fresh entry is served
    assert (tmp_path / "__pycache__" / STAMP_NAME).is_file()


def test_a_module_without_a_disk_cache_is_left_alone(tmp_path):
    import types

    module = types.ModuleType("plain")
    assert flush_if_sources_changed(module, 1) is False


def test_a_kernel_serving_for_another_variant_is_caught_and_replaced(monkeypatch):
    """numba's disk cache can serve one variant's machine code under another's key (its
    index is rewritten without a lock by every process that saves to it); the kernels
    report what they were compiled as, and the first call in a process checks it. Here
    the table-damper variant's slot holds the linear-damper kernel, as a mis-served
    entry would: the run warns, compiles the right kernel in memory and matches the
    reference engine."""
    import numpy as np
    import pytest

    from dihw.vehicle.damper_curve import ForceVelocityTable
    from dihw.vehicle.quarter_car import compiled
    from dihw.vehicle.quarter_car.model import QuarterCar
    from dihw.vehicle.quarter_car.simulate import simulate_quarter_car
    from dihw.vehicle.roads import StepRoad

    v = np.linspace(0.0, 2.0, 9)
    car = QuarterCar(b=10.0, damper_curve=ForceVelocityTable(v, 900.0 * v - 100.0 * v**2))
    key = (0, True, False, 0)  # no series branch, table damper, no coil, passive (code 0)
    wrong = compiled.variant_kernel(0, False, False, 0)  # the linear damper's
    monkeypatch.setitem(compiled._VARIANT_KERNELS, key, wrong)
    monkeypatch.setattr(compiled, "_VERIFIED", set())
    with pytest.warns(RuntimeWarning, match="served other code for the quarter-car kernel"):
        got = simulate_quarter_car(car, StepRoad(), duration=0.3, engine="compiled")
    assert compiled._VARIANT_KERNELS[key] is not wrong
    ref = simulate_quarter_car(car, StepRoad(), duration=0.3, engine="reference")
    assert np.max(np.abs(got.z_s - ref.z_s)) < 1e-9 * np.max(np.abs(ref.z_s))
    assert np.max(np.abs(got.z_s)) > 0.05  # the step moved the body


def test_the_crossed_cache_warning_is_shown_not_a_failure_under_the_suite_s_filters():
    """The suite runs on two workers (README's test command, ``-n 2``), which can save cache
    entries of one kernel at once; a crossed entry is the engines' designed recovery (the
    kernel is recompiled, correct), so pyproject's filters show its warning instead of
    failing whichever test hit it, while any other RuntimeWarning still fails."""
    import warnings

    import pytest

    warnings.warn(
        "numba's disk cache served other code for the quarter-car kernel (a test)",
        RuntimeWarning,
        stacklevel=1,
    )
    with pytest.raises(RuntimeWarning):
        warnings.warn("another runtime warning", RuntimeWarning, stacklevel=1)

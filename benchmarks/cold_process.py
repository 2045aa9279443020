"""Run a command in new processes on a new, empty numba cache: the benchmarks' cold start.

The first-call benchmarks (``vehicle_engine.py first``, ``vehicle_fullcar.py first``) and
README's main job cold (``pipeline_example.py --cold``) time a process that compiles every
kernel it runs, then, where they compare, one that loads them from the cache the first
filled. numba reads its cache folder from ``NUMBA_CACHE_DIR`` when it starts, so a new
process on a new folder is the only cold start that does not clear the user's own cache.
"""

from __future__ import annotations

import os
import subprocess
import tempfile
from collections.abc import Sequence
from pathlib import Path


def fresh_cache_runs(
    argv: Sequence[str],
    runs: int = 2,
    env: dict[str, str] | None = None,
    cwd: str | Path | None = None,
) -> list[str]:
    """The standard output of ``runs`` runs of ``argv``, one after another, each in a new
    process, all on one new numba cache folder: the first run finds it empty, the later
    ones find what the first compiled. The folder is removed afterwards.

    Parameters
    ----------
    argv : sequence of str
        The command (e.g. ``[sys.executable, "-c", script]``).
    runs : int
        Number of runs.
    env : dict, optional
        Variables added to this process's environment.
    cwd : str or Path, optional
        Working folder of the runs.

    Raises
    ------
    subprocess.CalledProcessError
        When a run fails (its standard error is on the exception).
    """
    with tempfile.TemporaryDirectory() as cache:
        full_env = os.environ | (env or {}) | {"NUMBA_CACHE_DIR": cache}
        return [
            subprocess.run(
                list(argv), env=full_env, cwd=cwd, capture_output=True, text=True, check=True
            ).stdout
            for _ in range(runs)
        ]

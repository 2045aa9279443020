"""Compile the vehicle engines' kernels while the earlier stages run.

On a cold machine most of a run's vehicle stages is numba compiling their kernels (the
quarter car's variant kernels and the full car's, ~10 s of CPU), not simulating; the
flywheel and FEM eddy stages before them need none of it. A stage that can name that work
without its upstream results (:class:`~dihw.pipeline.stage.CompilesAhead`) gets it done
early: a forked process runs the first such stage's ``warm_up``, filling numba's on-disk
cache, while the parent runs the stages before it; when the parent reaches that stage and
would wait, it first runs the later stages' warm-ups itself (the full car's, compiled
here while the child compiles the quarter car's), then waits for the child and loads the
kernels from the cache. On two cores the two processes are busy at once throughout.

Why this is safe to run at once: numba's cache index of a function is rewritten by whoever
saves an entry to it, without a lock, so two processes saving *different* entries of one
function at the same moment can leave one key pointing at the other's code. The two
processes here compile different engines, whose kernels have index files of their own; the
helpers the engines share or specialise are either compiled in memory with each kernel or
cached under one key only (``tests/test_pipeline_compile_ahead.py`` asserts it on a cold
run), and every kernel checks on its first call what it was compiled as
(both engines' ``compiled`` modules), so a crossed entry is caught and recompiled, never
run. The parent's own stages before (the FEM) compile none of the vehicle functions; a stage
that does (``compiles_kernels``: the coils' lag penalty runs the quarter car) turns the
warm-up off for the run.

The warm-up is an optimisation only: where it cannot run (no ``fork``, other threads
alive, one CPU, or it fails), each stage compiles for itself as before, with the same
results.
"""

from __future__ import annotations

import multiprocessing
import os
import sys
import threading
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from dihw.pipeline.project import Project

__all__ = ["CompileAhead", "available"]

#: How long a stage waits for its warm-up before compiling for itself, s.
WAIT_LIMIT_S = 600.0

WarmUp = tuple[str, Callable[["Project", frozenset[str]], None], frozenset[str]]


def available() -> bool:
    """True where a warm-up process can help and is safe to fork.

    Linux's ``fork`` (the child inherits the loaded modules and the project, so it starts
    compiling at once; a spawned child would import and parse everything again), at least
    two CPUs for this process, and no other Python thread alive (forking a threaded
    process can copy a lock another thread holds).
    """
    if not sys.platform.startswith("linux"):
        return False
    if "fork" not in multiprocessing.get_all_start_methods():
        return False
    if threading.active_count() != 1:
        return False
    return len(os.sched_getaffinity(0)) >= 2


def _child(project: Project, job: WarmUp, done: Any, ok: Any) -> None:
    # the parent reports what it computes; the child's only product is numba's cache
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)
    os.dup2(devnull, 2)
    _name, warm_up, upstream = job
    try:
        warm_up(project, upstream)
        ok.value = 1
    except Exception:
        pass  # the stage then compiles for itself, with the same results
    finally:
        done.set()


class CompileAhead:
    """The warm-ups of one run: the first stage's in a forked process, started at once; the
    later stages' in this process, at the first :meth:`wait`.

    Parameters
    ----------
    project : Project
        The validated project (inherited by the forked child).
    jobs : sequence of (name, warm_up, upstream)
        Each stage's name, its ``warm_up`` and the names of the upstream stages its run
        will see, in stage order.
    """

    def __init__(self, project: Project, jobs: Sequence[WarmUp]) -> None:
        self.names = tuple(name for name, _, _ in jobs)
        self._project = project
        self._own = list(jobs[1:])
        self._own_ok: dict[str, bool] = {}
        self._first = jobs[0][0] if jobs else None
        self._done = self._ok = self._process = None
        if not jobs or not available():
            self._own = []
            return
        ctx = multiprocessing.get_context("fork")
        self._done, self._ok = ctx.Event(), ctx.Value("b", 0, lock=False)
        self._process = ctx.Process(
            target=_child,
            args=(project, jobs[0], self._done, self._ok),
            name="dihw-compile-ahead",
        )
        self._process.daemon = True
        self._process.start()

    @property
    def started(self) -> bool:
        """True when a warm-up process was started."""
        return self._process is not None

    def wait(self, name: str, limit_s: float = WAIT_LIMIT_S) -> bool:
        """Have stage ``name``'s warm-up over; True if it succeeded, False if the stage has
        none, it failed, or the child died or overran ``limit_s`` (the stage then compiles
        for itself).

        The first call runs the later stages' warm-ups here before it blocks on the child's.
        Once this returns, nothing compiles stage ``name``'s kernels in another process.
        """
        while self._own:
            job_name, warm_up, upstream = self._own.pop(0)
            try:
                warm_up(self._project, upstream)
                self._own_ok[job_name] = True
            except Exception:
                self._own_ok[job_name] = False  # the stage then compiles for itself
        if name in self._own_ok:
            return self._own_ok[name]
        if name != self._first or self._process is None:
            return False
        waited = 0.0
        while not self._done.wait(0.1):
            waited += 0.1
            if not self._process.is_alive() or waited > limit_s:
                self.close()
                return False
        return bool(self._ok.value)

    def close(self) -> None:
        """Stop the process if it still runs (a failed or finished run)."""
        if self._process is None:
            return
        if self._process.is_alive():
            self._process.terminate()
        self._process.join()
        self._process = None

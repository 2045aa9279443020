"""Compile the vehicle engines' kernels in a second process while the earlier stages run.

On a cold machine most of a run's vehicle stages is numba compiling their kernels (the
quarter car's variant kernels and the full car's, ~10 s of CPU), not simulating; the
flywheel and FEM eddy stages before them need none of it. A stage that can name that work
without its upstream results (:class:`~dihw.pipeline.stage.CompilesAhead`) gets it done
here: one forked process runs those stages' ``warm_up`` in stage order, filling numba's
on-disk cache, while the parent runs the stages before them; before such a stage computes,
the parent waits until its warm-up is done and then loads the kernels from the cache.

Why one process and the waits: numba's cache index of a function is rewritten by whoever
saves an entry to it, without a lock, so two processes compiling *different*
specialisations of one function at the same time could leave an index entry pointing at
the other's code. Here only the child compiles the vehicle functions until the stage that
needs them starts, and the child compiles them one stage after another; the parent's own
stages before that (the FEM) compile none of them.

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
from typing import TYPE_CHECKING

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


def _child(project: Project, jobs: Sequence[WarmUp], done: Sequence, ok: Sequence) -> None:
    # the parent reports what it computes; the child's only product is numba's cache
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)
    os.dup2(devnull, 2)
    for i, (_name, warm_up, upstream) in enumerate(jobs):
        try:
            warm_up(project, upstream)
            ok[i] = 1
        except Exception:
            pass  # the stage then compiles for itself, with the same results
        finally:
            done[i].set()


class CompileAhead:
    """The warm-up process of one run: started with the stages' warm-ups, awaited by name.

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
        self._done: dict[str, tuple[int, object]] = {}
        self._ok = None
        self._process = None
        if not jobs or not available():
            return
        ctx = multiprocessing.get_context("fork")
        done = [ctx.Event() for _ in jobs]
        self._ok = ctx.Array("b", len(jobs), lock=False)
        self._done = {name: (i, done[i]) for i, name in enumerate(self.names)}
        self._process = ctx.Process(
            target=_child,
            args=(project, tuple(jobs), done, self._ok),
            name="dihw-compile-ahead",
        )
        self._process.daemon = True
        self._process.start()

    @property
    def started(self) -> bool:
        """True when a warm-up process was started."""
        return self._process is not None

    def wait(self, name: str, limit_s: float = WAIT_LIMIT_S) -> bool:
        """Block until stage ``name``'s warm-up is over; True if it succeeded, False if the
        stage has none, it failed, or its process died or overran ``limit_s`` (the stage
        then compiles for itself).

        Once this returns, the child compiles nothing of stage ``name`` or of the stages
        before it any more, so the caller's own compiling cannot race it on those.
        """
        if name not in self._done or self._process is None:
            return False
        i, event = self._done[name]
        waited = 0.0
        while not event.wait(0.1):
            waited += 0.1
            if not self._process.is_alive() or waited > limit_s:
                self.close()
                return False
        return bool(self._ok[i])

    def close(self) -> None:
        """Stop the process if it still runs (a failed or finished run)."""
        if self._process is None:
            return
        if self._process.is_alive():
            self._process.terminate()
        self._process.join()
        self._process = None

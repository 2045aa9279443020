"""numba's disk cache of the compiled engines, kept in step with all of their sources.

numba invalidates a cached function when the file it is defined in changes, but
not when a compiled function it calls, defined in another file, changes: the
caller's cached machine code still holds the old callee, a silently wrong answer
(numba's documented limit). The engines' kernels call the shared laws
(:mod:`dihw.vehicle.compiled_laws`) and tables (:mod:`dihw.vehicle.compiled_table`), so
a ``git pull`` that changed only those would be served stale kernels. Two guards:

* the kernels built per variant are closures that hold :data:`ENGINE_FINGERPRINT`, a
  hash of every engine source, among their cell contents, which numba's cache key
  hashes, so a changed source is a new key;
* :func:`flush_if_sources_changed`, called when each engine module is imported, empties
  the cache index of that module's compiled functions when the fingerprint stored
  beside their cache differs from the current one.

numba's cache can also serve the wrong code outright: its index of a function is
rewritten without a lock by each process that saves an entry, so two processes compiling
two variants of one kernel at the same moment can leave one variant's key pointing at the
other's machine code (numba issue #10128 is the same race on another file). So every
engine kernel returns the variant and source fingerprint it was compiled with, and
:func:`verified_kernel` checks them before a kernel runs any design, replacing a kernel that
answers for another with one compiled in memory.
"""

from __future__ import annotations

import hashlib
import warnings
from collections.abc import Callable
from pathlib import Path
from types import ModuleType
from typing import Any

__all__ = [
    "ENGINE_FINGERPRINT",
    "ENGINE_SOURCES",
    "STAMP_NAME",
    "flush_if_sources_changed",
    "sources_fingerprint",
    "verified_kernel",
]

#: The modules whose numba code the compiled engines' kernels contain.
ENGINE_SOURCES = (
    "dihw.vehicle.compiled_laws",
    "dihw.vehicle.compiled_table",
    "dihw.vehicle.quarter_car.compiled",
    "dihw.vehicle.quarter_car.model",  # node_coefficients, inertial_node_inverse
    "dihw.vehicle.full_car.compiled",
)

#: The file, beside a module's numba cache, that holds the fingerprint it was built from.
STAMP_NAME = "dihw-engine-sources.sha256"


def sources_fingerprint(paths: list[Path] | tuple[Path, ...]) -> int:
    """A 60-bit integer hash of the contents of ``paths``, in order (an int, so that a
    kernel can hold it as a compile-time constant).

    Parameters
    ----------
    paths : sequence of Path
        Source files.
    """
    h = hashlib.sha256()
    for p in paths:
        h.update(Path(p).read_bytes())
        h.update(b"\0")
    return int(h.hexdigest()[:15], 16)


def _engine_paths() -> list[Path]:
    # beside this file, found without importing them (the engines import this module)
    root = Path(__file__).resolve().parents[2]
    return [root.joinpath(*name.split(".")).with_suffix(".py") for name in ENGINE_SOURCES]


#: :func:`sources_fingerprint` of :data:`ENGINE_SOURCES` as installed.
ENGINE_FINGERPRINT = sources_fingerprint(_engine_paths())


def flush_if_sources_changed(module: ModuleType, fingerprint: int = ENGINE_FINGERPRINT) -> bool:
    """Empty numba's disk cache of the compiled functions of ``module`` when the stamp
    beside it names another fingerprint (or none); then write the stamp.

    Best effort: without a writable cache (or with caching off) nothing happens, and
    numba itself then compiles afresh or warns.

    Parameters
    ----------
    module : module
        An engine module; its module-level numba dispatchers with ``cache=True`` are
        the ones flushed.
    fingerprint : int
        The sources' current fingerprint.

    Returns
    -------
    bool
        True when the cache was flushed.
    """
    caches = []
    for obj in vars(module).values():
        cache = getattr(obj, "_cache", None)
        if getattr(obj, "py_func", None) is not None and hasattr(cache, "flush"):
            if getattr(obj.py_func, "__module__", None) == module.__name__:
                caches.append(cache)
    paths = {getattr(c, "cache_path", None) for c in caches} - {None}
    if not paths:
        return False
    try:
        stamps = [Path(p) / STAMP_NAME for p in sorted(paths)]
        want = f"{fingerprint:015x}\n"
        if all(s.is_file() and s.read_text() == want for s in stamps):
            return False
        for c in caches:
            c.flush()
        for s in stamps:
            s.parent.mkdir(parents=True, exist_ok=True)
            s.write_text(want)
    except OSError:
        return False
    return True


def verified_kernel(
    kernel: Any,
    probe: Callable[[Any], tuple],
    want: tuple,
    rebuild: Callable[[], Any],
    name: str,
) -> Any:
    """``kernel`` if it reports being compiled as ``want``, else the same kernel compiled
    afresh in memory (with a warning).

    Parameters
    ----------
    kernel : numba dispatcher
        An engine kernel, compiled or loaded from numba's disk cache by ``probe``.
    probe : callable
        ``probe(kernel)`` calls it on nothing (no designs) and returns what it reports.
    want : tuple
        What it should report: the source fingerprint and its variant.
    rebuild : callable
        ``rebuild()`` returns the same kernel, compiled in memory only.
    name : str
        What the kernel is, for the warning (e.g. ``"quarter-car kernel (0, True, ...)"``).

    Raises
    ------
    RuntimeError
        If the kernel compiled afresh does not report ``want`` either.
    """
    if tuple(probe(kernel)) == want:
        return kernel
    warnings.warn(
        f"numba's disk cache served other code for the {name} "
        "(a concurrent compile or a stale entry); compiling it afresh in memory",
        RuntimeWarning,
        stacklevel=4,
    )
    kernel = rebuild()
    if tuple(probe(kernel)) != want:  # pragma: no cover - numba itself broken
        raise RuntimeError(f"the {name} does not compile as itself")
    return kernel

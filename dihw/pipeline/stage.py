"""The pipeline's stage protocol: inputs -> run -> checks -> plots, and the cache key.

A stage is one module with one object satisfying :class:`Stage`; ``dihw run``
runs the stages of :data:`dihw.pipeline.run.STAGES` that apply to a project,
in order. Adding a stage is writing that module and listing its object there.

The contract that keeps the cache honest:

* :meth:`Stage.inputs` returns, as JSON, *everything* the stage reads from the
  project: the parsed sections it uses and the SHA-256 of every file it reads
  whole (car files, sizing files, material overrides, bundled tables);
* the stage reads upstream results only of the stages in :attr:`Stage.needs`
  (the runner passes no others), whose keys enter its own key;
* its result carries nothing it did not compute from those inputs, so a later
  stage never inherits an input that was not part of some key.

:func:`stage_key` is then a pure function of the stage's inputs, its upstream
keys and the dihw code, and a result can be reused whenever the key matches.
"""

from __future__ import annotations

import hashlib
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

from dihw.pipeline.cache import input_hash

if TYPE_CHECKING:  # the protocol only names the type; importing it would load every model
    from dihw.pipeline.project import Project

__all__ = ["CompilesAhead", "Stage", "bundled_table_digests", "stage_key"]


@runtime_checkable
class Stage(Protocol):
    """One step of ``dihw run``.

    Attributes
    ----------
    name : str
        The stage's name: its cache folder ``OUT/.cache/<name>/``, its output folder
        ``OUT/<name>/`` and its key in the run's results.
    needs : tuple of str
        Stages whose results it reads (those that apply to the project).
    """

    name: str
    needs: tuple[str, ...]

    def applies(self, project: Project) -> bool:
        """True when the project asks for this stage."""
        ...

    def inputs(self, project: Project) -> dict[str, Any]:
        """Everything the stage reads from the project, JSON-ready (what its key hashes)."""
        ...

    def run(self, project: Project, upstream: dict[str, dict], out_dir: Path) -> dict[str, Any]:
        """Compute the stage into ``out_dir``; returns its JSON result (SI units)."""
        ...

    def checks(self, project: Project, result: dict[str, Any]) -> list[dict[str, Any]]:
        """Verdicts against the targets, on every run (targets are not in the key)."""
        ...

    def plots(self, result: dict[str, Any], out_dir: Path) -> dict[str, str]:
        """Write the stage's figures from its result into ``out_dir``; name -> file name."""
        ...


@runtime_checkable
class CompilesAhead(Protocol):
    """A stage whose run compiles numba kernels and that can compile them before its
    upstream results exist (:mod:`dihw.pipeline.compile_ahead` runs it in a second process
    while the earlier stages run)."""

    def warm_up(self, project: Project, upstream: frozenset[str]) -> None:
        """Compile, into numba's on-disk cache, what :meth:`Stage.run` will compile, using
        stand-ins for the results of the ``upstream`` stages it will see (names); computes
        and writes nothing else."""
        ...


def bundled_table_digests(*names: str) -> dict[str, str]:
    """SHA-256 of bundled data tables (``dihw/data/<name>``) a stage reads by name
    (materials, magnets, wires, B-H curves).

    Parameters
    ----------
    *names : str
        File names in ``dihw/data``, e.g. ``"materials.toml"``; none: every table there.
    """
    from importlib.resources import files

    root = files("dihw.data")
    if not names:
        names = tuple(sorted(p.name for p in root.iterdir() if p.name.endswith((".toml", ".csv"))))
    return {name: hashlib.sha256(root.joinpath(name).read_bytes()).hexdigest() for name in names}


def stage_key(stage: Stage, project: Project, keys: dict[str, str]) -> str:
    """The cache key of ``stage`` on ``project``, given the keys of the stages before it.

    Parameters
    ----------
    stage : Stage
        The stage.
    project : Project
        The validated project.
    keys : dict
        Key of each earlier stage that ran (those in ``stage.needs`` enter the key).
    """
    upstream = {n: keys[n] for n in stage.needs if n in keys}
    return input_hash(stage.name, {"inputs": stage.inputs(project), "upstream": upstream})

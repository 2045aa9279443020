"""``dihw run``: a project file through every stage, cached by input hash, into a report.

Stages (:class:`dihw.pipeline.stage.Stage` objects; each one's key hashes its
inputs, the files it reads and the keys of the stages it uses, so changing
only the car re-runs only the vehicle stages)::

    flywheel -> eddy -> [coils] -> vehicle -> [full_car] -> report

Finished stages live in ``OUT/.cache/<stage>/<key>/`` (result.json and the
stage's CSV/PNG files); progress is logged one line per stage, e.g.
``[2/5] eddy: cache hit (3f2a9c1e0b7d)``.
"""

from __future__ import annotations

import copy
import os
import shutil
import time
import uuid
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from dihw.pipeline import stage_coils, stage_eddy, stage_flywheel, stage_fullcar, stage_vehicle
from dihw.pipeline.cache import MANIFEST, RESULT, StageCache
from dihw.pipeline.compile_ahead import CompileAhead
from dihw.pipeline.project import Project, load_project
from dihw.pipeline.stage import CompilesAhead, Stage, stage_key

__all__ = ["LOCK_FILE", "STAGES", "RunResult", "run_project", "run_stages"]

#: Every stage, in the order they run; each project runs those that apply to it.
STAGES: tuple[Stage, ...] = (
    stage_flywheel.STAGE,
    stage_eddy.STAGE,
    stage_coils.STAGE,
    stage_vehicle.STAGE,
    stage_fullcar.STAGE,
)

#: The per-OUT lock file: one run at a time writes into one output folder.
LOCK_FILE = ".dihw-run.lock"


@dataclass(frozen=True)
class RunResult:
    """What :func:`run_project` produced.

    Attributes
    ----------
    results : dict
        Each stage's JSON result by stage name.
    keys : dict
        Each stage's input hash.
    hits : dict
        True for a stage taken from the cache.
    html, markdown : Path
        The report files.
    log : list of str
        The progress lines.
    """

    results: dict[str, dict[str, Any]]
    keys: dict[str, str]
    hits: dict[str, bool]
    html: Path
    markdown: Path
    log: tuple[str, ...]

    @property
    def checks(self) -> list[dict[str, Any]]:
        """Every stage's checks, in stage order."""
        return [c for r in self.results.values() for c in r.get("checks", [])]


def run_stages(
    project: Project,
    cache: StageCache,
    stages: tuple[Stage, ...] | None = None,
    *,
    say: Callable[[str], None] = lambda _s: None,
    total: int | None = None,
    compile_ahead: bool = True,
) -> tuple[dict[str, dict], dict[str, str], dict[str, bool]]:
    """Run the stages that apply to ``project``, each taken from ``cache`` when its key hits.

    A stage sees only the results of the stages it ``needs``, exactly as the cache holds
    them (not the verdicts of their checks, which depend on the targets); a cache entry that
    fails its checksums is reported through ``say`` and recomputed. The checks are evaluated on
    every run, after the cache (the keys exclude the targets, so a changed target
    re-judges cached results instead of recomputing them).

    Parameters
    ----------
    project : Project
        The validated project.
    cache : StageCache
        Where finished stages are kept.
    stages : tuple of Stage
        The stages (default :data:`STAGES`).
    say : callable
        Receives each progress line.
    total : int, optional
        The step count shown in the progress lines (default: the stages that apply).
    compile_ahead : bool
        Let the stages that will compute numba kernels compile them in a second process
        while the earlier stages run (:mod:`dihw.pipeline.compile_ahead`; the same
        results either way, sooner on a cold cache).

    Returns
    -------
    results, keys, hits : dict
        Each stage's JSON result (with ``checks`` and ``figures``), key and cache hit.
    """
    todo = [s for s in (STAGES if stages is None else stages) if s.applies(project)]
    total = total or len(todo)
    stored: dict[str, dict] = {}  # each result as the cache holds it: what later stages see
    results: dict[str, dict] = {}
    keys: dict[str, str] = {}
    hits: dict[str, bool] = {}
    # the keys hash inputs only, so every stage's entry is looked up before any runs, and
    # the stages that will compute and can compile ahead start doing so now
    found = {}
    for stage in todo:
        keys[stage.name] = stage_key(stage, project, keys)
        found[stage.name] = cache.lookup(stage.name, keys[stage.name])
    applied = {s.name for s in todo}
    jobs = [
        (i, (s.name, s.warm_up, frozenset(n for n in s.needs if n in applied)))
        for i, s in enumerate(todo)
        if compile_ahead and isinstance(s, CompilesAhead) and found[s.name][0] is None
    ]
    # worth a second process only with something to do beside it: a stage before the
    # first warm-up that computes, or a second warm-up (else the stage would just wait
    # for the child to do what it can do itself)
    before = todo[: jobs[0][0]] if jobs else []
    alone = all(found[s.name][0] is not None for s in before)
    # and never beside a stage that compiles engine kernels of its own (the coils' lag
    # penalty): two processes must not compile one engine's kernels at once
    beside = any(getattr(s, "compiles_kernels", False) and found[s.name][0] is None for s in before)
    if (len(jobs) == 1 and alone) or beside:
        jobs = []
    ahead = CompileAhead(project, [job for _, job in jobs])
    try:
        for i, stage in enumerate(todo, start=1):
            name, key = stage.name, keys[stage.name]
            tag = f"[{i}/{total}] {name}"
            cached, problem = found[name]
            if problem is not None:
                say(f"{tag}: cache entry {key[:12]} is damaged ({problem}): recomputing")
            hits[name] = cached is not None
            if cached is not None:
                say(f"{tag}: cache hit ({key[:12]})")
                res = cached
            else:
                t0 = time.perf_counter()
                if name in ahead.names and ahead.wait(name):
                    waited = time.perf_counter() - t0
                    ready = f"kernels compiled ahead, {waited:.1f} s wait"
                    say(f"{tag}: computing ({key[:12]}; {ready})")
                else:
                    say(f"{tag}: computing ({key[:12]})")
                upstream = {n: copy.deepcopy(stored[n]) for n in stage.needs if n in stored}
                folder = cache.staging(name)
                try:
                    res = stage.run(project, upstream, folder)
                    res["figures"] = stage.plots(res, folder)
                    # the wait for its kernels included: what the stage cost this run
                    res["elapsed_s"] = time.perf_counter() - t0
                    cache.put(name, key, res, staging=folder)
                finally:
                    shutil.rmtree(folder, ignore_errors=True)  # gone after a commit; else debris
                say(f"{tag}: done in {res['elapsed_s']:.1f} s")
                # what a later hit will read (JSON types), so a hit and a miss pass on the same
                res = cache.get(name, key) or res
            stored[name] = res
            # the verdicts depend on the targets, which no key holds: they go to the report,
            # never to a later stage
            judged = copy.deepcopy(res)
            judged["checks"] = stage.checks(project, judged)
            results[name] = judged
    finally:
        ahead.close()
    return results, keys, hits


def run_project(
    project: Project | str | os.PathLike[str],
    out_dir: str | os.PathLike[str],
    *,
    log: Callable[[str], None] | None = print,
    compile_ahead: bool = True,
) -> RunResult:
    """Run a project through every stage and write ``report.html`` and ``report.md``.

    One run at a time writes into one output folder: a second run into the same
    ``out_dir`` waits for the first (``OUT/.dihw-run.lock``), then finds the first
    one's stages in the cache.

    Parameters
    ----------
    project : Project or path
        A loaded project or its TOML file (validated completely before any stage runs).
    out_dir : path
        Output folder: the report, each stage's files under ``<stage>/``, the cache
        under ``.cache/``.
    log : callable, optional
        Receives each progress line (default ``print``; None for silence).
    compile_ahead : bool
        See :func:`run_stages`.

    Returns
    -------
    RunResult
    """
    from filelock import FileLock, Timeout

    if not isinstance(project, Project):
        project = load_project(project)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    lines: list[str] = []

    def say(text: str) -> None:
        lines.append(text)
        if log is not None:
            log(text)

    lock = FileLock(out / LOCK_FILE)
    try:
        lock.acquire(timeout=0)
    except Timeout:
        say(f"waiting for another dihw run into {out} to finish")
        lock.acquire()
    try:
        return _run_locked(project, out, say, lines, compile_ahead)
    finally:
        lock.release()


def _run_locked(
    project: Project,
    out: Path,
    say: Callable[[str], None],
    lines: list[str],
    compile_ahead: bool,
) -> RunResult:
    cache = StageCache(out / ".cache")
    for stage in STAGES:  # under the lock, half-built folders can only be a killed run's
        cache.sweep(stage.name)
        for debris in out.glob(f".{stage.name}.*-*"):
            shutil.rmtree(debris, ignore_errors=True)
    total = sum(s.applies(project) for s in STAGES) + 1
    results, keys, hits = run_stages(
        project, cache, say=say, total=total, compile_ahead=compile_ahead
    )
    for name, key in keys.items():
        _publish(cache.path(name, key), out / name)
    say(f"[{total}/{total}] report: writing")
    from dihw.pipeline.report_build import build_report

    report = build_report(project, results, keys, hits, out)
    html = report.write_html(out / "report.html")
    md = report.write_markdown(out / "report.md")
    n_fail = sum(not c.passed for c in report.checks)
    say(f"[{total}/{total}] report: {len(report.checks) - n_fail} checks passed, {n_fail} failed")
    say(f"report: {html}")
    return RunResult(results, keys, hits, html, md, tuple(lines))


def _publish(entry: Path, target: Path) -> None:
    """Copy a stage's files (not its result.json and manifest) from the cache to ``OUT/<stage>/``.

    The copy is built beside the target and swapped in by renames, so the folder is at
    every moment either the old one or the complete new one.
    """
    tmp = target.with_name(f".{target.name}.tmp-{uuid.uuid4().hex}")
    shutil.copytree(entry, tmp, ignore=shutil.ignore_patterns(RESULT, MANIFEST))
    old = target.with_name(f".{target.name}.old-{uuid.uuid4().hex}")
    if target.exists():
        os.rename(target, old)
    os.rename(tmp, target)
    shutil.rmtree(old, ignore_errors=True)

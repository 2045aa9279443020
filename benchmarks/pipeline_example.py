"""Benchmark: the main job's example project, cold against a car-only change and a cached run.

Baselines measured in the same run: the cold run (every stage computed) against a re-run
after changing only the car (the vehicle stage alone recomputes, the FEM is a cache hit)
and an unchanged re-run (every stage a cache hit). Then the README's main job as CI runs it,
in a new process on an empty numba cache, with the vehicle kernels compiled ahead in a
second process (the default) against the same run without (``compile_ahead=False``),
alternately, ``--cold N`` pairs (default 2); each line also gives the CPU the rest of the
machine used meanwhile, since on a shared machine the wall times are only as good as that.
Run from the repository root:

    python benchmarks/pipeline_example.py [--cold N]
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import sys
import tempfile
import time
from pathlib import Path

from cold_process import fresh_cache_runs

from dihw.pipeline.run import run_project

FILES = (
    "project_rack_pinion.toml",
    "eddy_rack_pinion_base.toml",
    "quarter_car_rear.toml",
    "full_car.toml",
)


def _timed(path: Path, out: Path) -> tuple[float, dict[str, bool], dict[str, float]]:
    t0 = time.perf_counter()
    c0 = time.process_time()
    res = run_project(path, out, log=None)
    # CPU seconds of this process: on a shared machine the wall time also counts the others
    print(f"  ({time.process_time() - c0:.1f} s CPU)")
    stages = {
        name: float(r["elapsed_s"])
        for name, r in res.results.items()
        if isinstance(r, dict) and "elapsed_s" in r and not res.hits.get(name)
    }
    return time.perf_counter() - t0, res.hits, stages


COLD = """
import sys, time
t0 = time.perf_counter()
from dihw.pipeline.run import run_project
res = run_project(sys.argv[1], sys.argv[2], log=None, compile_ahead=sys.argv[3] == "1")
stages = {k: round(v["elapsed_s"], 1) for k, v in res.results.items() if "elapsed_s" in v}
print(round(time.perf_counter() - t0, 2), stages)
"""


def _busy_cpu_s() -> float:
    """CPU seconds the whole machine has been busy (all cores, /proc/stat)."""
    with open("/proc/stat") as f:
        v = [int(x) for x in f.readline().split()[1:]]
    return (sum(v) - v[3] - v[4]) / os.sysconf("SC_CLK_TCK")


def _cold(project: Path, ahead: bool) -> tuple[float, float, float, str]:
    """(wall s, the run's CPU s, the rest of the machine's CPU s, stage times) of the main
    job in a new process on an empty numba cache."""
    with tempfile.TemporaryDirectory() as out:
        r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        b0, t0 = _busy_cpu_s(), time.perf_counter()
        (stdout,) = fresh_cache_runs(
            [sys.executable, "-c", COLD, str(project), out, "1" if ahead else "0"], runs=1
        )
        wall, b1 = time.perf_counter() - t0, _busy_cpu_s()
        r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    own = r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime
    return wall, own, b1 - b0 - own, stdout.split(" ", 1)[1].strip()


def cold_pairs(pairs: int) -> None:
    project = Path(__file__).resolve().parents[1] / "designs" / FILES[0]
    print(f"\nREADME's main job, new process, empty numba cache ({os.cpu_count()} cores):")
    walls: dict[bool, list[float]] = {True: [], False: []}
    for _ in range(pairs):
        for ahead in (True, False):
            wall, own, other, stages = _cold(project, ahead)
            walls[ahead].append(wall)
            label = "compiled ahead" if ahead else "one process   "
            print(
                f"  {label} {wall:5.1f} s wall, {own:5.1f} s CPU (the rest of the machine "
                f"{100 * other / wall / os.cpu_count():3.0f} % busy); stages {stages}"
            )
    best = {k: min(v) for k, v in walls.items()}
    print(
        f"  best of {pairs}: compiled ahead {best[True]:.1f} s, one process {best[False]:.1f} s "
        f"({best[False] / best[True]:.2f}x)"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cold", type=int, default=2, help="cold pairs to run (0: none)")
    args = parser.parse_args()
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    root = Path(__file__).resolve().parents[1] / "designs"
    with tempfile.TemporaryDirectory() as tmp:
        src = Path(tmp)
        for name in FILES:
            shutil.copy(root / name, src / name)
        project, out = src / FILES[0], src / "out"
        cold, _, stages = _timed(project, out)
        car = src / "quarter_car_rear.toml"
        car.write_text(car.read_text().replace('k = "22000 N/m"', 'k = "25000 N/m"'))
        car_only, hits, _ = _timed(project, out)
        cached, _, _ = _timed(project, out)
    print(f"cold run (every stage):        {cold:6.1f} s")
    for name, seconds in stages.items():
        print(f"  stage {name:<22} {seconds:6.1f} s")
    print(
        f"car changed (hits: {', '.join(k for k, v in hits.items() if v)}): {car_only:6.1f} s "
        f"({cold / car_only:.2f}x faster)"
    )
    print(f"unchanged (every stage cached): {cached:6.1f} s ({cold / cached:.1f}x faster)")
    if args.cold:
        cold_pairs(args.cold)


if __name__ == "__main__":
    main()

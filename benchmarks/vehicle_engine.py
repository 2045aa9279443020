"""Benchmark: the compiled vehicle engines against the Python reference engines, same run.

Measured (5 s at 1 ms, fixed-step DP5, the study's settings):

0. the quarter-car kernels alone (the road sampled beforehand), each variant's own kernel
   (``run_compiled``, the default; passive designs on the law-free variant) against the
   general kernel that reads the variant per design and decides every law
   (``specialise=False``, the engine before the variant kernels) in the same
   process: CPU time per simulation serially, whether the two give the same sums bit for
   bit, the threaded batch rate of 1 000 designs, and the first call in a new process with
   an empty numba cache on each;
1. quarter car, batched, every built-in law on an eddy-like table damper (the
   free-play and switchable inerters among them) and on the linear damper:
   compiled metrics-only batch (:func:`dihw.vehicle.quarter_car.simulate.case_metrics`)
   against the reference engine's vectorised numpy loop on a smaller batch;
2. full car (7 DOF) with table dampers at every corner, batched: compiled against the
   reference loop;
3. one quarter-car simulation with histories, after warm-up, compiled against reference;
4. the first call in a new process with an empty numba cache, against the same call
   with the cache filled: a passive car (the issue's case) and a car under a law;
5. coil-commanded laws (:class:`~dihw.vehicle.coil_driver.CoilControlled`, the setting of
   ``vehicle_coil_lag.py``: skyhook 900/1500 N·s/m through a coil of R = 87.6 Ω, L/R = 12 ms,
   200 V, 2 A, ISO class A at 20 m/s): one simulation with histories, compiled against
   reference (and their largest difference), then a metrics-only batch of skyhook,
   groundhook and hybrid at 100 values of L/R each; then the same with a saturating
   L(i) (:class:`~dihw.vehicle.coil_driver.InductanceTable`, L(0)/R as before, falling
   to a quarter at 2 A), against the constant-L batch in the same run;
6. every law and layout (``every``): each built-in law (the study's case aliases are the
   same laws) on each layout (parallel, gear k_gr = −2 with a 2 kg gear mass, a first-order
   series node, an inertial node) with a table damper and with a linear one, on the ISO
   road: the variant kernel's CPU time per simulation serially and the rate of a threaded
   batch of 1 000 (best of three calls), against the general kernel on each layout's
   passive rows in the same run.

Run from the repository root (numbers in benchmarks/README.md)::

    python benchmarks/vehicle_engine.py          # all
    python benchmarks/vehicle_engine.py kernels  # 0. only
    python benchmarks/vehicle_engine.py first    # 4. only
    python benchmarks/vehicle_engine.py coil     # 5. only
    python benchmarks/vehicle_engine.py every    # 6. only
"""

from __future__ import annotations

import math
import os
import sys
import time
from pathlib import Path

import numba
import numpy as np
from cold_process import fresh_cache_runs

from dihw.vehicle.coil_driver import (
    CoilControlled,
    CoilDriver,
    CurrentDampingMap,
    InductanceTable,
)
from dihw.vehicle.controllers import CONTROLLERS, make_controller
from dihw.vehicle.damper_curve import ForceVelocityTable
from dihw.vehicle.full_car import load_full_car, simulate_full_car
from dihw.vehicle.quarter_car import compiled
from dihw.vehicle.quarter_car.model import GearMechanism, QuarterCar, SeriesBranch
from dihw.vehicle.quarter_car.simulate import (
    QuarterCarCase,
    case_metrics,
    simulate_cases,
    simulate_quarter_car,
)
from dihw.vehicle.quarter_car.time_grid import (
    grid_heights,
    stage_heights,
    step_count,
    window_weights,
)
from dihw.vehicle.roads import StepRoad, iso8608_road

EDDY = ForceVelocityTable(
    np.array([0.0, 0.05, 0.1, 0.2, 0.4, 0.8, 1.6]),
    np.array([0.0, 75.0, 145.0, 260.0, 420.0, 560.0, 640.0]),
)
ROAD = iso8608_road("C", convention="study", seed=1)


def _timed(fn, repeat: int = 1) -> float:
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


#: The benchmarks' layouts (sections 0 and 6): (name, series branch, gear).
EVERY_LAYOUT = {
    "parallel": (None, None),
    "gear k_gr=-2": (None, GearMechanism(k_gr=-2.0, m_gr=2.0)),
    "first-order node": (SeriesBranch(k1=2e4, c1=900.0, k2=5e3, c2=400.0), None),
    "inertial node": (SeriesBranch(c1=900.0, b2=12.0, k2=5e3), None),
}


def _kernel_car(n: int, damper: str, layout: str = "parallel") -> QuarterCar:
    """``n`` designs (b from 0 to 20 kg) on a layout of :data:`EVERY_LAYOUT`, with the
    eddy-like table (``damper="table"``) or the car's linear damper."""
    branch, gear = EVERY_LAYOUT[layout]
    table = EDDY if damper == "table" else None
    return QuarterCar(b=np.linspace(0.0, 20.0, n), damper_curve=table, branch=branch, gear=gear)


def _kernel_rate(car: QuarterCar, ctl) -> float:
    """Sims/s of ``case_metrics`` on a step road, whose sampling costs next to nothing, so
    the rate is the compiled kernel's own."""
    t = _timed(lambda: case_metrics([QuarterCarCase(car, StepRoad(), ctl)]))
    return car.size / t


def _kernel_inputs(car: QuarterCar, law: str):
    """run_compiled's arguments for one car batch under one law on the ISO road at 20 m/s,
    5 s at 1 ms, metrics only (the road sampled here, outside the timing)."""
    dt, steps = 1e-3, step_count(5.0, 1e-3)
    z_stage = stage_heights(ROAD, 20.0, dt, steps)
    z_grid = grid_heights(ROAD, 20.0, dt, z_stage)
    weights, _ = window_weights(np.arange(steps + 1) * dt, (0.0, 5.0))
    table = car.damper_curve is not None
    batch = compiled.encode_case(car, make_controller(law), 0 if table else -1, 0)
    tables = [car.damper_curve] if table else []
    return batch, tables, z_grid[None], z_stage[None], dt, weights


def _cpu(fn, repeat: int = 3) -> float:
    best = np.inf
    for _ in range(repeat):
        t0 = time.process_time()
        fn()
        best = min(best, time.process_time() - t0)
    return best


KERNEL_ROWS = [  # (law, damper, layout); passive rows run the law-free variant kernel
    ("passive", "table", "parallel"),
    ("passive", "linear", "parallel"),
    ("skyhook", "table", "parallel"),
    ("skyhook", "linear", "parallel"),
    ("free_play_inerter", "table", "parallel"),
    ("switchable_inerter", "table", "parallel"),
    ("lqr_semiactive", "table", "parallel"),
    ("case7", "linear", "inertial node"),
]
#: The threaded batch rows (law, damper): the laws on a table damper are the goal's case.
BATCH_ROWS = [("passive", "table"), ("passive", "linear"), ("switchable_inerter", "table")]


def kernels(n_serial: int = 40, n_batch: int = 1000) -> None:
    print(
        f"0. quarter-car kernels alone, variant kernel vs general kernel, same process "
        f"(CPU ms per 5 s simulation, serial, batch of {n_serial}, best of 3)"
    )
    print(
        f"   {'law':<20}{'damper':<8}{'layout':<24}{'general':>9}{'variant':>9}"
        f"{'ratio':>7}  same sums"
    )
    for law, damper, layout in KERNEL_ROWS:
        args = _kernel_inputs(_kernel_car(n_serial, damper, layout), law)
        cpu, sums = {}, {}
        for spec in (False, True):
            compiled.run_compiled(*args, record=False, specialise=spec)  # compile / load
            cpu[spec] = _cpu(
                lambda spec=spec, args=args: compiled.run_compiled(
                    *args, record=False, specialise=spec
                )
            )
            sums[spec] = compiled.run_compiled(*args, record=False, specialise=spec)[1]
        g, v = (1e3 * cpu[k] / n_serial for k in (False, True))
        same = "bit-identical" if np.array_equal(sums[False], sums[True]) else "DIFFERENT"
        print(f"   {law:<20}{damper:<8}{layout:<24}{g:9.2f}{v:9.2f}{g / v:6.1f}x  {same}")
    one_law_kernel(n_serial)
    print(
        f"   threaded batch of {n_batch} ({numba.config.NUMBA_NUM_THREADS} threads), kernel only:"
    )
    for law, damper in BATCH_ROWS:
        args = _kernel_inputs(_kernel_car(n_batch, damper, "parallel"), law)
        out = []
        for spec in (False, True):
            compiled.run_compiled(*args, record=False, specialise=spec)
            calls = []  # a call varies with what else the cores do: five, the best kept
            for _ in range(1 if not spec else 5):
                t0, c0 = time.perf_counter(), time.process_time()
                compiled.run_compiled(*args, record=False, specialise=spec)
                wall, cpu = time.perf_counter() - t0, time.process_time() - c0
                calls.append((n_batch / wall, 1e3 * cpu / n_batch))
            out.append(max(calls))
        (gr, gc), (vr, vc) = out
        print(
            f"   {law:<20}{damper:<8} general {gr:6.0f} sims/s ({gc:.2f} CPU ms each), "
            f"variant {vr:6.0f} sims/s ({vc:.2f} CPU ms each; best of 5 calls, all: "
            f"{', '.join(f'{r:.0f}' for r, _ in calls)}): {vr / gr:.1f}x"
        )
    cold = {spec: _first_call_times(FIRST_CALL_KERNEL.format(spec=spec)) for spec in (0, 1)}
    print(
        "   first call in a new process (imports + one passive simulation with histories), "
        "empty numba cache / filled, wall (CPU):"
    )
    for spec, label in ((0, "general kernel"), (1, "variant kernel")):
        (w0, c0), (w1, c1) = cold[spec]
        print(f"   {label:<16} {w0:5.1f} s ({c0:.1f} s) / {w1:.1f} s ({c1:.1f} s)")


def one_law_kernel(n: int = 40, calls: int = 8) -> None:
    """A law's own kernel (a group of ``compiled.SINGLE_LAW_FROM`` or more designs under one
    law) against the kernel that decides every law, on the same batch: min CPU of
    ``calls`` alternating calls of each, and whether the sums are bit-identical."""
    print(
        f"   one law's own kernel against the one deciding every law (serial, batch of {n}, "
        f"min of {calls} alternating calls, CPU ms per simulation):"
    )
    default = compiled.SINGLE_LAW_FROM
    for law, damper, layout in KERNEL_ROWS:
        if law == "passive":
            continue
        args = _kernel_inputs(_kernel_car(n, damper, layout), law)
        best, sums = {}, {}
        try:
            for _ in range(calls):
                for own in (False, True):
                    compiled.SINGLE_LAW_FROM = 1 if own else default
                    t = _cpu(lambda a=args: compiled.run_compiled(*a, record=False), repeat=1)
                    best[own] = min(best.get(own, np.inf), 1e3 * t / n)
                    sums[own] = compiled.run_compiled(*args, record=False)[1]
        finally:
            compiled.SINGLE_LAW_FROM = default
        same = "bit-identical" if np.array_equal(sums[False], sums[True]) else "DIFFERENT"
        print(
            f"   {law:<20}{damper:<8}{layout:<24}{best[False]:9.3f}{best[True]:9.3f}"
            f"{best[False] / best[True]:6.2f}x  {same}"
        )


def every_law_and_layout(n_serial: int = 40, n_batch: int = 1000) -> None:
    """Section 6: every built-in law on every layout, table and linear damper."""
    laws = [name for name in sorted(CONTROLLERS) if not name.startswith("case")]
    big_kernel = "each law's own kernel" if n_batch >= compiled.SINGLE_LAW_FROM else "shared"
    print(
        f"6. every law and layout: variant kernel, CPU ms per 5 s simulation (serial, batch "
        f"of {n_serial}, best of 3; {n_serial} < compiled.SINGLE_LAW_FROM = "
        f"{compiled.SINGLE_LAW_FROM}: the kernel that decides every law) and a threaded "
        f"batch of {n_batch} ({numba.config.NUMBA_NUM_THREADS} threads, sims/s, best of 3 "
        f"calls, and its CPU ms per simulation; {big_kernel})"
    )
    short = []
    for layout in EVERY_LAYOUT:
        for damper in ("table", "linear"):

            def car(n, layout=layout, damper=damper):
                return _kernel_car(n, damper, layout)

            base = _kernel_inputs(car(n_serial), "passive")
            compiled.run_compiled(*base, record=False, specialise=False)
            general = _cpu(lambda a=base: compiled.run_compiled(*a, record=False, specialise=False))
            general = 1e3 * general / n_serial
            print(f"   {layout}, {damper} damper (general kernel, passive: {general:.2f} ms)")
            for law in laws:
                args = _kernel_inputs(car(n_serial), law)
                compiled.run_compiled(*args, record=False)  # compile / load
                cpu = 1e3 * _cpu(lambda a=args: compiled.run_compiled(*a, record=False)) / n_serial
                big = _kernel_inputs(car(n_batch), law)
                compiled.run_compiled(*big, record=False)
                c0 = time.process_time()
                wall = _timed(lambda a=big: compiled.run_compiled(*a, record=False), repeat=3)
                cpu_big = 1e3 * (time.process_time() - c0) / (3 * n_batch)
                rate = n_batch / wall
                if rate < 5000:
                    short.append(f"{layout}/{damper}/{law}")
                print(
                    f"     {law:<28}{cpu:6.3f} ms ({general / cpu:4.1f}x the general kernel)"
                    f"{rate:8.0f} sims/s ({cpu_big:.3f} ms){'' if rate >= 5000 else '  < 5 000'}"
                )
    groups = sorted({s.rsplit("/", 1)[0] for s in short})
    counts = ", ".join(f"{g} {sum(s.startswith(g + '/') for s in short)}" for g in groups)
    print(f"   below 5 000 sims/s: {len(short)} of {len(laws) * 8} ({counts or 'none'})")


FIRST_CALL_KERNEL = """
import time
t0, c0 = time.perf_counter(), time.process_time()
import numba
import numpy as np
from dihw.vehicle.controllers import Passive
from dihw.vehicle.quarter_car import compiled
from dihw.vehicle.quarter_car.model import QuarterCar
from dihw.vehicle.quarter_car.time_grid import grid_heights, stage_heights, step_count
from dihw.vehicle.roads import StepRoad
steps = step_count(5.0, 1e-3)
zs = stage_heights(StepRoad(), 20.0, 1e-3, steps)
zg = grid_heights(StepRoad(), 20.0, 1e-3, zs)
batch = compiled.encode_case(QuarterCar(b=10.0), Passive(), -1, 0)
compiled.run_compiled(
    batch, [], zg[None], zs[None], 1e-3, np.zeros(steps + 1), True, specialise=bool({spec})
)
print(time.perf_counter() - t0, time.process_time() - c0)
"""


def _first_call_times(script: str) -> list[tuple[float, float]]:
    """(wall s, CPU s) of ``script`` in a new process: with an empty numba cache, then again
    with the cache it filled."""
    runs = fresh_cache_runs([sys.executable, "-c", script])
    return [tuple(float(v) for v in out.split()) for out in runs]


def quarter_car_batch(n: int = 1000, n_ref: int = 8) -> None:
    laws = [k for k in CONTROLLERS if k != "gear_switching"]
    print(f"1. quarter car, batch of {n} per law, 5 s at 1 ms (reference: batch of {n_ref})")
    print(
        f"   {'law':<30}{'damper':<8}{'compiled sims/s':>16}{'step road':>12}"
        f"{'reference sims/s':>18}{'ratio':>8}"
    )
    case_metrics([QuarterCarCase(_kernel_car(64, "table"), ROAD)], duration=0.01)  # compile
    for law in laws:
        for table in (True, False):
            ctl = make_controller(law)
            cases = [QuarterCarCase(_kernel_car(n, "table" if table else "linear"), ROAD, ctl)]
            fast = _timed(lambda cases=cases: case_metrics(cases))
            kernel = _kernel_rate(cases[0].car, ctl)
            if law in ("passive", "free_play_inerter", "lqr_semiactive") and table:
                ref = _timed(
                    lambda ctl=ctl: simulate_quarter_car(
                        _kernel_car(n_ref, "table"), ROAD, controller=ctl, engine="reference"
                    )
                )
                ref_rate = n_ref / ref
                ratio = f"{(n / fast) / ref_rate:7.0f}x"
                ref_txt = f"{ref_rate:18.1f}"
            else:
                ratio, ref_txt = "", f"{'':>18}"
            kind = "table" if table else "linear"
            print(f"   {law:<30}{kind:<8}{n / fast:16.0f}{kernel:12.0f}{ref_txt}{ratio:>8}")
    print(
        "   (compiled sims/s: case_metrics, which also samples the ISO road at the 6 DP5 "
        "stages once per call; step road: the same batch on a step, whose sampling is free)"
    )


def full_car_batch(n: int = 100, n_ref: int = 2) -> None:
    root = Path(__file__).resolve().parents[1]
    car = load_full_car(root / "tests" / "data" / "full_car_study.toml")
    steps = 5001
    rng = np.random.default_rng(0)
    road = np.cumsum(rng.normal(0.0, 1e-3, (steps, 4)), axis=0)

    def run(m: int, engine: str) -> None:
        c = np.broadcast_to(car.c, (m, 4)) * np.linspace(0.5, 1.5, m)[:, None]
        simulate_full_car(car, road, 5.0, c=c, damper_curve=EDDY, engine=engine)

    run(8, "compiled")  # compile
    fast = _timed(lambda: run(n, "compiled"))
    ref = _timed(lambda: run(n_ref, "reference"))
    print(
        f"2. full car with table dampers, batch of {n}: {n / fast:.0f} sims/s compiled, "
        f"{n_ref / ref:.2f} sims/s reference (batch {n_ref}): {(n / fast) / (n_ref / ref):.0f}x"
    )


def one_simulation() -> None:
    car = QuarterCar(b=10.0, damper_curve=EDDY)
    ctl = make_controller("free_play_inerter")
    simulate_quarter_car(car, StepRoad(), controller=ctl)  # warm-up
    fast = _timed(lambda: simulate_quarter_car(car, StepRoad(), controller=ctl), repeat=5)
    ref = _timed(lambda: simulate_quarter_car(car, StepRoad(), controller=ctl, engine="reference"))
    print(
        f"3. one quarter-car simulation (table damper, free-play inerter, histories): "
        f"{1e3 * fast:.1f} ms compiled, {1e3 * ref:.0f} ms reference ({ref / fast:.0f}x)"
    )
    cases = [
        QuarterCarCase(car, road, ctl)
        for road in (StepRoad(), ROAD)
        for ctl in (None, make_controller("free_play_inerter"), make_controller("skyhook"))
    ]
    batch = _timed(lambda: simulate_cases(cases), repeat=3)
    print(f"   the pipeline's shape, {len(cases)} cases in one batch: {1e3 * batch:.1f} ms")


FIRST_CALL = """
import time
t0, c0 = time.perf_counter(), time.process_time()
from dihw.vehicle.quarter_car.model import QuarterCar
from dihw.vehicle.quarter_car.simulate import simulate_quarter_car
from dihw.vehicle.roads import StepRoad
{law_import}
simulate_quarter_car(QuarterCar(b=10.0), StepRoad(){law})
print(time.perf_counter() - t0, time.process_time() - c0)
"""


def first_call(controlled: bool = False) -> None:
    """The issue's first call (a passive car: the law-free kernel), or with a law (the
    switchable inerter: the kernel that decides a law), in a new process."""
    law_import = "from dihw.vehicle.controllers import SwitchableInerter" if controlled else ""
    law = ", controller=SwitchableInerter(b_on=10.0)" if controlled else ""
    (w0, c0), (w1, c1) = _first_call_times(FIRST_CALL.format(law_import=law_import, law=law))
    what = "switchable-inerter law" if controlled else "passive car"
    print(
        f"4. first call in a new process (imports + one simulation, {what}): cold numba "
        f"cache {w0:.1f} s ({c0:.1f} s CPU), filled cache {w1:.1f} s ({c1:.1f} s CPU) "
        f"({w0 / w1:.1f}x)"
    )


def _coil_law(law: str, tau: float, saturating: bool = False) -> CoilControlled:
    r, i_max = 87.6, 2.0
    L = tau * r
    if saturating:  # Ψ = L0 i_s tanh(i / i_s), i_s = 1.52 A: dΨ/di falls to L0 / 4 at 2 A
        i = np.linspace(0.0, i_max, 21)
        L = InductanceTable.from_flux_linkage(i, L * 1.52 * np.tanh(i / 1.52))
    drv = CoilDriver(L, r, voltage_limit=200.0, bandwidth=math.inf, current_limit=i_max)
    cmap = CurrentDampingMap.quadratic(600.0, i_max, c0=900.0, i_max=i_max)
    ctl = make_controller(law, c_min=900.0, c_max=1500.0)
    return CoilControlled(law=ctl, driver=drv, damping_map=cmap, dt=1e-3)


def coil_laws(n_tau: int = 100) -> None:
    car = QuarterCar()
    road = iso8608_road("A", seed=1)
    coil = _coil_law("skyhook", 0.012)
    kw = dict(controller=coil, speed=20.0, duration=5.0)
    simulate_quarter_car(car, road, **{**kw, "duration": 0.01})  # compile / warm-up
    fast = _timed(lambda: simulate_quarter_car(car, road, **kw), repeat=3)
    got = simulate_quarter_car(car, road, **kw)
    e_fast = coil.record["energy"][0]
    t0 = time.perf_counter()
    ref = simulate_quarter_car(car, road, engine="reference", **kw)
    slow = time.perf_counter() - t0
    e_ref = coil.record["energy"][0]
    diff = max(
        float(np.max(np.abs(getattr(got, k) - getattr(ref, k))) / np.max(np.abs(getattr(ref, k))))
        for k in ("z_s", "a_s", "c")
    )
    print(
        f"5. coil-commanded skyhook, one 5 s simulation with histories: {1e3 * fast:.1f} ms "
        f"compiled, {1e3 * slow:.0f} ms reference ({slow / fast:.0f}x); largest relative "
        f"difference {diff:.1e}, energy {e_fast:.6f} J vs {e_ref:.6f} J"
    )
    # both times include sampling the ISO road at the 6 DP5 stages of 5 000 steps, common to
    # both engines; on a step road the engines' own cost shows
    kw_step = {**kw, "controller": _coil_law("skyhook", 0.012)}
    simulate_quarter_car(car, StepRoad(), **kw_step)
    fast_step = _timed(lambda: simulate_quarter_car(car, StepRoad(), **kw_step), repeat=3)
    slow_step = _timed(lambda: simulate_quarter_car(car, StepRoad(), engine="reference", **kw_step))
    print(
        f"   the same on a step road: {1e3 * fast_step:.1f} ms compiled, "
        f"{1e3 * slow_step:.0f} ms reference ({slow_step / fast_step:.0f}x)"
    )
    taus = np.geomspace(1e-3, 0.1, n_tau)
    cases = [
        QuarterCarCase(car, road, _coil_law(law, tau), 20.0)
        for law in ("skyhook", "groundhook", "hybrid")
        for tau in taus
    ]
    case_metrics(cases, duration=0.01)  # compile the threaded kernel
    batch = _timed(lambda: case_metrics(cases))
    print(
        f"   metrics-only batch of {len(cases)} coil cases (3 laws x {n_tau} L/R): "
        f"{len(cases) / batch:.0f} sims/s compiled, {1 / slow:.2f} sims/s reference "
        f"({(len(cases) / batch) * slow:.0f}x)"
    )
    sat = _coil_law("skyhook", 0.012, saturating=True)
    kw_sat = {**kw, "controller": sat}
    got = simulate_quarter_car(car, road, **kw_sat)
    t0 = time.perf_counter()
    ref = simulate_quarter_car(car, road, engine="reference", **kw_sat)
    slow_sat = time.perf_counter() - t0
    diff = max(
        float(np.max(np.abs(getattr(got, k) - getattr(ref, k))) / np.max(np.abs(getattr(ref, k))))
        for k in ("z_s", "a_s", "c")
    )
    cases_sat = [
        QuarterCarCase(car, road, _coil_law(law, tau, saturating=True), 20.0)
        for law in ("skyhook", "groundhook", "hybrid")
        for tau in taus
    ]
    batch_sat = _timed(lambda: case_metrics(cases_sat))
    batch = _timed(lambda: case_metrics(cases))
    print(
        f"   saturating L(i) (21-point table): one ISO run {1e3 * slow_sat:.0f} ms reference, "
        f"largest relative difference {diff:.1e}; metrics-only batch of {len(cases_sat)}: "
        f"{len(cases_sat) / batch_sat:.0f} sims/s against {len(cases) / batch:.0f} sims/s "
        f"with constant L in the same run ({batch_sat / batch:.2f}x the time)"
    )


def main() -> None:
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    if sys.argv[1:] == ["first"]:
        first_call()
        first_call(controlled=True)
        return
    if sys.argv[1:] == ["coil"]:
        coil_laws()
        return
    if sys.argv[1:] == ["kernels"]:
        kernels()
        return
    if sys.argv[1:] == ["every"]:
        every_law_and_layout()
        return
    kernels()
    first_call()
    first_call(controlled=True)
    one_simulation()
    quarter_car_batch()
    full_car_batch()
    coil_laws()
    every_law_and_layout()


if __name__ == "__main__":
    main()

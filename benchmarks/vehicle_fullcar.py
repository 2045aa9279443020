"""Benchmark: batched fixed-step DP5 of the 7-DOF full car against a per-design solve_ivp loop.

Case: 5 s of a front-left 0.1 m road step at 1 ms, a two-state skyhook damper
(900/1500 N·s/m) on every corner, and a batch of designs that differ in the
parallel inertance. The baseline integrates the same model one design at a
time with ``scipy.integrate.solve_ivp`` (RK45, rtol 1e-6, the controller
evaluated inside the right-hand side), measured in the same run. Then the
passive car on the same road: the DP5 step as one linear map against the
generic stage-by-stage DP5 (same answer to round-off). Also the exact
stationary covariance (Lyapunov) per design, and the 10-DOF handling model:
a batch of step steers in one run against the same manoeuvres run one by one.

Then the compiled full car (:mod:`dihw.vehicle.full_car.compiled`) on a batch of
front-left road steps of different heights, in its three variants: a passive car with an
eddy-like table damper at every corner (the pipeline's case), the built-in two-state skyhook
of ``corner_controller`` (the same law as the hook above) on linear dampers, and the skyhook
with the table dampers; against the Python reference loop on the same batch in the same run
(``engine="reference"``); rates per wall second and per CPU second (the machine is shared,
so the CPU rate is the load-independent one), the same compiled batch called a second time
(two calls of the same batch differ on a shared machine), the CPU time per simulation
of a batch run serially (below ``PARALLEL_FROM``, on the calling thread), and the load
average. Each variant is its own kernel, compiled on first use: its first call in a fresh
process with an empty numba cache (``NUMBA_CACHE_DIR`` a new folder) is timed against the
same call with that cache filled.

Then, per variant, the ride metrics alone (``simulate_full_car_metrics``: the kernel variant
that sums the metrics sample by sample and records no history) on the same batch, three
calls, best and all printed with the CPU time per simulation, against the histories batch
followed by ``FullCarResult.metrics()`` (the same numbers from the histories) in the same
run, and the largest relative difference of the two metric sets. The pipeline's case, the
passive car with tables and no histories, also has its first call timed cold and warm.

Run: ``python benchmarks/vehicle_fullcar.py [n_batch]`` from the repository root
(``python benchmarks/vehicle_fullcar.py 128 compiled`` stops after the compiled full car).
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
from cold_process import fresh_cache_runs
from scipy.integrate import solve_ivp

from dihw.vehicle.damper_curve import ForceVelocityTable
from dihw.vehicle.full_car import (
    corner_controller,
    load_full_car,
    simulate_full_car,
    simulate_full_car_metrics,
    state_space,
)
from dihw.vehicle.full_car.compiled import PARALLEL_FROM
from dihw.vehicle.handling.ten_dof import simulate_handling, step_steer

CAR = load_full_car(Path(__file__).resolve().parents[1] / "tests" / "data" / "full_car_study.toml")
DURATION, DT = 5.0, 1e-3
EDDY = ForceVelocityTable(  # an eddy-like curve: linear at low speed, bending over
    np.array([-3.0, -1.0, -0.3, 0.0, 0.3, 1.0, 3.0]),
    np.array([-2400.0, -1500.0, -600.0, 0.0, 600.0, 1500.0, 2400.0]),
)


def _variant(name: str):
    """(controller, damper curve) of a compiled variant by name."""
    law = corner_controller("skyhook", CAR, {"c_min": 900.0, "c_max": 1500.0})
    return {
        "passive car, table damper at every corner": (None, EDDY),
        "skyhook corners, linear dampers": (law, None),
        "skyhook corners, table damper at every corner": (law, EDDY),
    }[name]


VARIANTS = (
    "passive car, table damper at every corner",
    "skyhook corners, linear dampers",
    "skyhook corners, table damper at every corner",
)

_FIRST_CALL = """
import sys, time
c0 = time.process_time()
import numpy as np
sys.path.insert(0, {here!r})
from vehicle_fullcar import CAR, _variant, simulate_full_car, simulate_full_car_metrics
ctl, curve = _variant({name!r})
road = np.zeros((12, 4))
road[:, 0] = 0.1
run = simulate_full_car_metrics if {metrics!r} else simulate_full_car
c1 = time.process_time()
run(CAR, road, 0.011, controller=ctl, damper_curve=curve, engine="compiled")
print(time.process_time() - c1, c1 - c0)
"""


def first_calls() -> None:
    """Each variant's first call in a fresh process: empty numba cache, then filled."""
    import os

    import dihw

    here = str(Path(__file__).resolve().parent)
    # the child imports the dihw this process runs (its folder first on the path; it runs
    # in the benchmarks folder, so a checkout in the current directory cannot shadow it)
    tree = str(Path(dihw.__file__).resolve().parents[1])
    path = os.pathsep.join([tree, *filter(None, [os.environ.get("PYTHONPATH")])])
    for name, metrics in [(v, False) for v in VARIANTS] + [(VARIANTS[0], True)]:
        code = _FIRST_CALL.format(here=here, name=name, metrics=metrics)
        runs = fresh_cache_runs([sys.executable, "-c", code], env={"PYTHONPATH": path}, cwd=here)
        (cold, imports), (warm, _) = ([float(v) for v in r.split()] for r in runs)
        what = f"{name}, metrics only" if metrics else name
        print(
            f"full car, {what} ({tree}): first call in a fresh process {cold:.1f} s CPU, empty "
            f"numba cache, {warm:.2f} s with it filled ({cold / warm:.0f}x; imports "
            f"{imports:.1f} s CPU before it; load average {os.getloadavg()[0]:.1f})"
        )


def compiled_against_reference(n_batch: int) -> None:
    """The compiled full car's variants against the reference loop on the same batch."""
    import os

    n = round(DURATION / DT) + 1
    roads = np.zeros((n_batch, n, 4))
    roads[:, :, 0] = np.linspace(0.02, 0.1, n_batch)[:, None]  # front-left steps
    for name in VARIANTS:
        ctl, curve = _variant(name)
        for warm in (1, PARALLEL_FROM):  # compile (or load) the kernel; start the threads
            simulate_full_car(CAR, roads[:warm, :11], 0.01, controller=ctl, damper_curve=curve)
        rates = {}
        # the compiled batch three times: two calls of the same batch differed by up to
        # 1.5x, on the shared machine and on the idle one alike
        for engine in ("compiled", "again", "third", "reference"):
            w0, c0 = time.perf_counter(), time.process_time()
            got = simulate_full_car(
                CAR,
                roads,
                DURATION,
                DT,
                controller=ctl,
                damper_curve=curve,
                engine="compiled" if engine in ("again", "third") else engine,
            )
            wall, cpu = time.perf_counter() - w0, time.process_time() - c0
            rates[engine] = (n_batch / wall, n_batch / cpu, got)
        dev = np.max(np.abs(rates["compiled"][2].q - rates["reference"][2].q))
        # serially: a batch below PARALLEL_FROM runs on the calling thread; best of three
        n_serial = min(PARALLEL_FROM - 1, n_batch)
        serial = []
        for _ in range(3):
            c0 = time.process_time()
            part = roads[:n_serial]
            simulate_full_car(CAR, part, DURATION, DT, controller=ctl, damper_curve=curve)
            serial.append((time.process_time() - c0) / n_serial)
        print(
            f"full car, {name}, batch of {n_batch}: compiled "
            f"{rates['compiled'][0]:.0f} sims/s ({rates['compiled'][1]:.0f} per CPU-s, "
            f"{1e3 / rates['compiled'][1]:.1f} ms CPU per simulation; serially, {n_serial} "
            f"members on one thread, {1e3 * min(serial):.2f} ms CPU each; called again "
            f"{rates['again'][0]:.0f} and {rates['third'][0]:.0f} sims/s, "
            f"{1e3 / rates['again'][1]:.1f} and {1e3 / rates['third'][1]:.1f} ms CPU per "
            f"simulation), reference loop "
            f"{rates['reference'][0]:.1f} sims/s ({rates['reference'][1]:.1f} per CPU-s), ratio "
            f"{rates['compiled'][0] / rates['reference'][0]:.0f}x wall, "
            f"{rates['compiled'][1] / rates['reference'][1]:.0f}x CPU "
            f"(max difference {dev:.1e} m; load average {os.getloadavg()[0]:.1f})"
        )
        metrics_only(name, ctl, curve, roads, rates["reference"][:2])


def _timed(run):
    """(wall s, CPU s, result) of one call."""
    w0, c0 = time.perf_counter(), time.process_time()
    out = run()
    return time.perf_counter() - w0, time.process_time() - c0, out


def metrics_only(name: str, ctl, curve, roads: np.ndarray, reference: tuple) -> None:
    """One variant's ride metrics without histories against the histories and their
    reduction, on the same batch (three calls each), and the reference loop's rates
    (sims per wall s, per CPU s) measured before on that batch."""
    import os

    from dihw.vehicle.full_car import FullCarMetrics

    n_batch = roads.shape[0]
    kw = dict(controller=ctl, damper_curve=curve, engine="compiled")
    for warm in (1, PARALLEL_FROM):  # compile (or load) the metrics kernel
        simulate_full_car_metrics(CAR, roads[:warm, :11], 0.01, **kw)
    sums = [
        _timed(lambda: simulate_full_car_metrics(CAR, roads, DURATION, DT, **kw)) for _ in range(3)
    ]
    hist = [
        _timed(lambda: simulate_full_car(CAR, roads, DURATION, DT, **kw).metrics())
        for _ in range(3)
    ]
    got, ref = sums[0][2], hist[0][2]
    dev = max(
        float(np.max(np.abs(getattr(got, f) - getattr(ref, f)) / np.abs(getattr(ref, f))))
        for f in FullCarMetrics.__dataclass_fields__
        if np.all(getattr(ref, f) > 0)
    )
    best, best_h = min(sums, key=lambda r: r[0]), min(hist, key=lambda r: r[0])
    rates = ", ".join(f"{n_batch / w:.0f}" for w, _, _ in sums)
    rates_h = ", ".join(f"{n_batch / w:.0f}" for w, _, _ in hist)
    cpu = ", ".join(f"{1e3 * c / n_batch:.2f}" for _, c, _ in sums)
    cpu_h = ", ".join(f"{1e3 * c / n_batch:.2f}" for _, c, _ in hist)
    print(
        f"full car, {name}, batch of {n_batch}, metrics only: best {n_batch / best[0]:.0f} "
        f"sims/s (calls {rates} sims/s; {cpu} ms CPU per simulation); histories then "
        f".metrics(): best {n_batch / best_h[0]:.0f} sims/s (calls {rates_h}; {cpu_h} ms CPU "
        f"per simulation); ratio {best_h[0] / best[0]:.2f}x wall, "
        f"{min(c for _, c, _ in hist) / min(c for _, c, _ in sums):.2f}x CPU (best of each); "
        f"against the reference loop {n_batch / best[0] / reference[0]:.0f}x wall, "
        f"{n_batch / min(c for _, c, _ in sums) / reference[1]:.0f}x CPU ("
        f"largest relative difference of the metrics {dev:.1e}; load average "
        f"{os.getloadavg()[0]:.1f})"
    )


def skyhook(t, s):
    return np.where(s.body_vel * (s.body_vel - s.wheel_vel) > 0, 1500.0, 900.0), B


def baseline_one(b_corner: np.ndarray) -> np.ndarray:
    car = CAR.replace(b=b_corner)
    minv = np.linalg.inv(car.mass_matrix())
    kmat, emat, geo = car.stiffness_matrix(), car.road_matrix(), car.geometry
    zg = np.array([0.1, 0.0, 0.0, 0.0])

    def rhs(t, x):
        q, qd = x[:7], x[7:]
        zsd = geo @ qd[:3]
        c = np.where(zsd * (zsd - qd[3:]) > 0, 1500.0, 900.0)
        qdd = minv @ (-kmat @ q - car.damping_matrix(c) @ qd + emat @ zg)
        return np.concatenate([qd, qdd])

    t_eval = np.arange(round(DURATION / DT) + 1) * DT
    sol = solve_ivp(rhs, (0, DURATION), np.zeros(14), t_eval=t_eval, rtol=1e-6, atol=1e-9)
    return sol.y


if __name__ == "__main__":
    n_batch = int(sys.argv[1]) if len(sys.argv) > 1 else 128
    first_calls()
    compiled_against_reference(n_batch)
    if sys.argv[2:] == ["compiled"]:
        sys.exit(0)
    B = np.linspace(0.0, 20.0, n_batch)[:, None] * np.ones(4)
    road = np.zeros((round(DURATION / DT) + 1, 4))
    road[:, 0] = 0.1

    def best_of_two(run):
        """Fastest of two runs (the first also pays for touching fresh memory)."""
        times = []
        for _ in range(2):
            t0 = time.perf_counter()
            out = run()
            times.append(time.perf_counter() - t0)
        return out, min(times)

    res, t_batch = best_of_two(
        lambda: simulate_full_car(CAR, road, DURATION, DT, controller=skyhook, b=B)
    )

    n_base = 4
    t0 = time.perf_counter()
    for i in range(n_base):
        y = baseline_one(B[i * (n_batch // n_base)])
    t_base = (time.perf_counter() - t0) / n_base
    dev = np.max(np.abs(y[0] - res.q[(n_base - 1) * (n_batch // n_base), :, 0]))

    fast, t_fast = best_of_two(lambda: simulate_full_car(CAR, road, DURATION, DT, b=B))
    generic, t_generic = best_of_two(
        lambda: simulate_full_car(CAR, road, DURATION, DT, b=B, controller=lambda t, s: (CAR.c, B))
    )
    dev_lin = np.max(np.abs(fast.q - generic.q))

    t0 = time.perf_counter()
    n_lyap = 200
    for i in range(n_lyap):
        state_space(CAR.replace(b=B[i % n_batch])).stationary_covariance(2e-4, 0.5)
    t_lyap = (time.perf_counter() - t0) / n_lyap

    rate_batch = n_batch / t_batch
    print(
        f"batched DP5 (1 ms, {n_batch} designs, switching skyhook): {rate_batch:9.1f} sims/s "
        f"({t_batch:.2f} s)"
    )
    print(f"per-design solve_ivp RK45 loop (baseline):          {1 / t_base:9.1f} sims/s")
    print(
        f"ratio batched / baseline: {rate_batch * t_base:.1f}x (max heave difference {dev:.2e} m)"
    )
    print(f"passive, DP5 as one linear map ({n_batch} designs):  {n_batch / t_fast:9.1f} sims/s")
    print(f"passive, generic stage-by-stage DP5:              {n_batch / t_generic:9.1f} sims/s")
    print(
        f"ratio linear map / generic: {t_generic / t_fast:.1f}x "
        f"(max difference {dev_lin:.1e} m); linear map / solve_ivp loop: "
        f"{n_batch / t_fast * t_base:.0f}x"
    )
    print(f"exact stationary covariance (Lyapunov, 18 states): {1 / t_lyap:9.1f} designs/s")

    angles = np.radians(np.linspace(0.5, 4.0, 8))
    steers = [step_steer(a, 0.1, 0.1) for a in angles]
    t0 = time.perf_counter()
    batch = simulate_handling(
        CAR, lambda t: np.array([f(t) for f in steers]), 20.0, duration=1.0, dt=2e-3
    )
    t_hb = time.perf_counter() - t0
    t0 = time.perf_counter()
    singles = [simulate_handling(CAR, f, 20.0, duration=1.0, dt=2e-3) for f in steers]
    t_hs = time.perf_counter() - t0
    dev_h = max(np.max(np.abs(batch.yaw_rate[i] - r.yaw_rate[0])) for i, r in enumerate(singles))
    print(
        f"handling, 8 step steers (1 s at 2 ms): batched {t_hb:.2f} s, one by one {t_hs:.2f} s, "
        f"ratio {t_hs / t_hb:.1f}x (max yaw-rate difference {dev_h:.1e} rad/s)"
    )

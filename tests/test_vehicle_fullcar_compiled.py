"""The compiled full car under every built-in corner law equals the Python reference loop."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from dihw.errors import InputError
from dihw.vehicle.controllers import CONTROLLERS, make_controller
from dihw.vehicle.damper_curve import ForceVelocityTable
from dihw.vehicle.full_car import corner_controller, load_full_car, simulate_full_car

CAR = load_full_car(Path(__file__).parent / "data" / "full_car_study.toml")
EDDY = ForceVelocityTable(  # an eddy-like curve: linear at low speed, bending over
    np.array([-3.0, -1.0, -0.3, 0.0, 0.3, 1.0, 3.0]),
    np.array([-2400.0, -1500.0, -600.0, 0.0, 600.0, 1500.0, 2400.0]),
)


def _distinct_laws() -> list[str]:
    """One name per law the full car realises (no gear layout, no active actuator) and
    per branch of it (the study's case numbers are aliases; the hybrid's weight and its
    continuous form are branches)."""
    out: dict[tuple, str] = {}
    names = set(CONTROLLERS) - {"gear_switching", "lqr_active"}
    for name in sorted(names, key=lambda n: (n.startswith("case"), n)):  # aliases last
        law = make_controller(name)
        key = (type(law), getattr(law, "alpha", None), getattr(law, "continuous", None))
        out.setdefault(key, name)
    return sorted(out.values())


CORNER_LAWS = _distinct_laws()
N = 301  # 0.3 s at 1 ms
ROAD = np.cumsum(np.random.default_rng(4).normal(0.0, 2e-3, (N, 4)), axis=0)  # rough, per wheel


def _close(got, ref):
    for name in ("q", "qd", "qdd", "road", "c", "b"):
        a, r = getattr(got, name), getattr(ref, name)
        assert np.max(np.abs(a - r)) <= 1e-9 * np.max(np.abs(r)), name


@pytest.mark.parametrize("law", CORNER_LAWS)
def test_every_corner_law_equals_the_reference_loop(law):
    """A batch of two (inertance 0 and 5 kg), table dampers on two corners: states,
    accelerations and the decided c and b of every sample to 1e-9."""
    kw = dict(
        controller=corner_controller(law, CAR),
        b=np.array([np.zeros(4), np.full(4, 5.0)]),
        damper_curve=[None, EDDY, EDDY, None],
    )
    got = simulate_full_car(CAR, ROAD, 0.3, engine="compiled", **kw)
    ref = simulate_full_car(CAR, ROAD, 0.3, engine="reference", **kw)
    _close(got, ref)
    assert np.ptp(ref.c) > 0 or np.ptp(ref.b) > 0 or law == "passive"  # the law switched


def test_per_corner_parameters_and_linear_dampers_equal_the_reference_loop():
    law = corner_controller(
        "case7", CAR, {"c_max": [1500.0, 1400.0, 1300.0, 1200.0], "b_on": [14.0, 10.0, 0.0, 6.0]}
    )
    got = simulate_full_car(CAR, ROAD, 0.3, controller=law)  # auto: the compiled engine
    ref = simulate_full_car(CAR, ROAD, 0.3, controller=law, engine="reference")
    _close(got, ref)
    assert set(np.unique(ref.b[0, :, 1])) == {0.0, 10.0} and np.all(ref.b[0, :, 2] == 0.0)


def test_python_hooks_stay_on_the_reference_engine():
    def hook(t, s):
        return np.where(s.body_vel * s.rel_vel < 0, 1500.0, 900.0), CAR.b

    ref = simulate_full_car(CAR, ROAD, 0.3, controller=hook)
    law = simulate_full_car(CAR, ROAD, 0.3, controller=corner_controller("skyhook", CAR))
    _close(law, ref)  # the same two-state skyhook, written as a Python hook
    with pytest.raises(InputError, match="built-in corner laws"):
        simulate_full_car(CAR, ROAD, 0.3, controller=hook, engine="compiled")


def test_each_variant_is_its_own_kernel_and_a_passive_car_without_tables_runs_on_it():
    """Table / no table, law / no law and histories / sums only are eight kernels, built
    once each (numba keys its cache by their constant flags); the one without a table or a
    law, forced, equals the exact linear DP5 map that "auto" runs for a passive car at 1e-9."""
    from dihw.vehicle.full_car.compiled import full_car_kernel

    flags = [(t, c, r) for t in (False, True) for c in (False, True) for r in (False, True)]
    kernels = {f: full_car_kernel(*f) for f in flags}
    assert len({id(k) for k in kernels.values()}) == 8
    assert full_car_kernel(True, False) is kernels[True, False, True]
    b = np.array([np.zeros(4), np.full(4, 5.0)])
    got = simulate_full_car(CAR, ROAD, 0.3, b=b, engine="compiled")
    _close(got, simulate_full_car(CAR, ROAD, 0.3, b=b))


def test_unsigned_table_lookup_is_the_signed_one():
    """The table lookup on unsigned indices (the full car's: no wrap-around guards) gives
    its forces and segments on signed ones (the quarter car's), bit for bit, and both give
    np.interp's force inside the extended table: at the knots, between them, beyond the
    extended table's ends and from a hunted segment far off."""
    import numba

    from dihw.vehicle.compiled_table import table_arrays, table_force

    v, f, s, off, ends = table_arrays([EDDY, ForceVelocityTable(EDDY.velocity, 2 * EDDY.force)])

    @numba.njit
    def both(x, lo, hi, e, j):
        a, ja = table_force(x, v, f, s, lo, hi, e, j)
        b, jb = table_force(x, v, f, s, np.uint64(lo), np.uint64(hi), e, np.uint64(j))
        return a, ja, b, np.int64(jb)

    speeds = np.concatenate([np.linspace(-12.0, 12.0, 481), v, [-1e3, 1e3]])
    for t in range(2):
        lo, hi = int(off[t]), int(off[t + 1])
        for x in speeds:
            for j in (lo, hi - 1, (lo + hi) // 2):
                a, ja, b, jb = both(x, lo, hi, ends[t], j)
                assert a == b and ja == jb, (x, j)
                if ends[t][0] <= x <= ends[t][1]:
                    assert a == np.interp(x, v[lo:hi], f[lo:hi]), (x, j)


def test_a_kernel_serving_for_another_variant_is_caught_and_replaced(monkeypatch):
    """As the quarter car's (tests/test_vehicle_compiled_cache.py): the full-car kernel
    reports what it was compiled as, and one that answers for another variant (as a
    crossed cache entry would) is replaced by one compiled in memory, with a warning."""
    from dihw.vehicle.full_car import compiled

    real = compiled.full_car_kernel

    def mis_served(tabled, controlled, record=True, cache=True):
        # the disk cache's entry holds the variant without tables
        if cache:
            return real(False, controlled, record)
        return real(tabled, controlled, record, cache=False)

    monkeypatch.setattr(compiled, "full_car_kernel", mis_served)
    monkeypatch.setattr(compiled, "_REPLACED", {})
    v = np.linspace(0.0, 2.0, 9)
    curve = ForceVelocityTable(v, 1200.0 * v - 150.0 * v**2)
    road = np.zeros((101, 4))
    road[:, 0] = 0.05
    with pytest.warns(RuntimeWarning, match="served other code for the full-car kernel"):
        got = simulate_full_car(CAR, road, 0.1, damper_curve=curve, engine="compiled")
    ref = simulate_full_car(CAR, road, 0.1, damper_curve=curve, engine="reference")
    _close(got, ref)
    assert np.max(np.abs(ref.q)) > 1e-3  # the step moved the car

"""The compiled quarter-car engine equals the Python reference engine on every law and layout.

Tolerance: every recorded history (z_s, z_u, v_s, v_u, a_s, a_u, c, b, force) agrees
to 1e-9 of that history's largest magnitude. The two engines repeat the same
floating-point operations (the inertial series node's cofactor inverse included), so in
practice they agree to rounding (3e-16 at most, measured on every layout under seven laws).
"""

from __future__ import annotations

import numpy as np
import pytest

from dihw.errors import InputError
from dihw.vehicle.compiled_cache import ENGINE_FINGERPRINT
from dihw.vehicle.controllers import CONTROLLERS, Passive, Setting, make_controller
from dihw.vehicle.damper_curve import ForceVelocityTable
from dihw.vehicle.quarter_car.compiled import RECORDED
from dihw.vehicle.quarter_car.model import GearMechanism, QuarterCar, SeriesBranch
from dihw.vehicle.quarter_car.simulate import QuarterCarCase, simulate_cases, simulate_quarter_car
from dihw.vehicle.roads import BumpRoad, StepRoad, iso8608_road

DURATION = 0.4  # s: long enough for every law to switch many times after the step
EDDY = ForceVelocityTable(  # an eddy-like curve: linear at low speed, bending over
    np.array([0.0, 0.05, 0.1, 0.2, 0.4, 0.8, 1.6]),
    np.array([0.0, 75.0, 145.0, 260.0, 420.0, 560.0, 640.0]),
)

LAYOUTS = {
    "parallel": QuarterCar(b=[0.0, 6.0], c=[1500.0, 1200.0]),
    "table": QuarterCar(b=[0.0, 6.0], damper_curve=EDDY),
    "gear_3": QuarterCar(gear=GearMechanism(k_gr=3.0, m_gr=[2.0, 5.0])),
    "gear_-2": QuarterCar(gear=GearMechanism(k_gr=[-2.0, -16.0], m_gr=5.0)),
    "gear_table": QuarterCar(gear=GearMechanism(k_gr=-2.0, m_gr=2.0), damper_curve=EDDY),
    "series_first_order": QuarterCar(branch=SeriesBranch(k1=[8000.0, 12000.0], c2=900.0)),
    "series_inertial": QuarterCar(branch=SeriesBranch(c1=[900.0, 1400.0], b2=12.0, k2=5e3)),
    "series_gear": QuarterCar(
        b=3.0, gear=GearMechanism(k_gr=2.5, m_gr=1.0), branch=SeriesBranch(c1=900.0, b2=8.0)
    ),
}


def _controllers():
    out = {name: make_controller(name) for name in CONTROLLERS if name != "gear_switching"}
    out["skyhook_per_design"] = make_controller("skyhook", c_max=np.array([1500.0, 2500.0]))
    return out


def _compare(cases):
    compiled = simulate_cases(cases, duration=DURATION, engine="compiled")
    reference = simulate_cases(cases, duration=DURATION, engine="reference")
    for c, got, ref in zip(cases, compiled, reference, strict=True):
        for name in RECORDED:
            a, b = getattr(got, name), getattr(ref, name)
            scale = max(float(np.max(np.abs(b))), 1e-300)
            err = float(np.max(np.abs(a - b)))
            assert err <= 1e-9 * scale, (c.controller, name, err, scale)
        np.testing.assert_array_equal(got.z_g, ref.z_g)
        np.testing.assert_array_equal(got.t, ref.t)


def test_every_law_on_the_parallel_layout_with_and_without_table():
    road = iso8608_road("C", count=200, seed=3)
    cases = [
        QuarterCarCase(
            LAYOUTS[lay], road if "hook" in name or "hybrid" in name else StepRoad(), ctl
        )
        for name, ctl in _controllers().items()
        for lay in ("parallel", "table")
    ]
    _compare(cases)


@pytest.mark.parametrize("layout", [k for k in LAYOUTS if k not in ("parallel", "table")])
def test_every_layout(layout):
    car = LAYOUTS[layout]
    laws = ["passive", "case7", "lqr_semiactive", "skyhook_continuous", "free_play_inerter"]
    cases = [QuarterCarCase(car, StepRoad(), make_controller(n)) for n in laws]
    if car.gear is not None:
        cases.append(QuarterCarCase(car, StepRoad(), make_controller("gear_switching")))
        cases.append(
            QuarterCarCase(car, BumpRoad(), make_controller("gear_switching", k_gr_hard=-4.0))
        )
    _compare(cases)


def test_mixed_batch_equals_one_case_at_a_time():
    # one kernel call over different cars, laws, roads and speeds = each case alone
    cases = [
        QuarterCarCase(LAYOUTS["table"], StepRoad(), make_controller("free_play_inerter")),
        QuarterCarCase(LAYOUTS["series_inertial"], BumpRoad(), None, speed=10.0),
        QuarterCarCase(LAYOUTS["gear_-2"], StepRoad(0.05), make_controller("gear_switching")),
    ]
    together = simulate_cases(cases, duration=DURATION)
    for case, got in zip(cases, together, strict=True):
        alone = simulate_quarter_car(
            case.car, case.road, controller=case.controller, speed=case.speed, duration=DURATION
        )
        np.testing.assert_array_equal(got.z_s, alone.z_s)
        np.testing.assert_array_equal(got.a_s, alone.a_s)


class _Custom(Passive):
    name = "custom"

    def decide(self, s, car):
        return Setting(np.full(s.z_s.shape, 1000.0), np.zeros(s.z_s.shape))


def test_user_law_runs_on_the_reference_engine():
    auto = simulate_quarter_car(QuarterCar(), StepRoad(), controller=_Custom(), duration=0.2)
    ref = simulate_quarter_car(QuarterCar(c=1000.0), StepRoad(), duration=0.2)
    np.testing.assert_allclose(auto.z_s, ref.z_s, rtol=0, atol=1e-15)
    with pytest.raises(InputError, match="not a built-in law"):
        simulate_quarter_car(QuarterCar(), StepRoad(), controller=_Custom(), engine="compiled")
    with pytest.raises(InputError, match="engine = 'fast'"):
        simulate_quarter_car(QuarterCar(), StepRoad(), engine="fast")


# --- full car -----------------------------------------------------------------------------
@pytest.mark.parametrize("threads", ["serial", "parallel"])
def test_full_car_with_table_dampers_equals_the_reference_loop(threads, monkeypatch):
    from dihw.vehicle.full_car import compiled

    if threads == "parallel":  # the threaded kernel on a small batch
        monkeypatch.setattr(compiled, "PARALLEL_FROM", 1)
    from pathlib import Path

    from dihw.vehicle.full_car import load_full_car, simulate_full_car
    from dihw.vehicle.full_car.roads import TrackRoad
    from dihw.vehicle.roads import iso8608_road

    car = load_full_car(Path(__file__).parent / "data" / "full_car_study.toml")
    n = 401
    rng = np.random.default_rng(4)
    sampled = np.cumsum(rng.normal(0.0, 2e-3, (n, 4)), axis=0)  # rough, per-wheel road
    track = TrackRoad(iso8608_road("C", count=200, seed=1), iso8608_road("C", count=200, seed=2))
    c = np.array([car.c, 0.5 * car.c, np.zeros(4)])
    b = np.array([np.zeros(4), np.full(4, 5.0), np.full(4, 12.0)])
    curves = [[EDDY] * 4, [None, EDDY, EDDY, None], [EDDY] * 4]
    for road in (sampled, track):
        kw = dict(c=c, b=b, damper_curve=curves)
        got = simulate_full_car(car, road, 0.4, engine="compiled", **kw)
        ref = simulate_full_car(car, road, 0.4, engine="reference", **kw)
        for name in ("q", "qd", "qdd", "road", "c", "b"):
            a, r = getattr(got, name), getattr(ref, name)
            assert np.max(np.abs(a - r)) <= 1e-9 * np.max(np.abs(r)), name
    with pytest.raises(InputError, match="compiled full car takes ForceVelocityTable dampers"):
        simulate_full_car(car, sampled, 0.4, damper_curve=lambda v: 900.0 * v, engine="compiled")


def test_threaded_quarter_car_kernel_equals_the_serial_one(monkeypatch):
    from dihw.vehicle.quarter_car import compiled

    cases = [
        QuarterCarCase(LAYOUTS[k], StepRoad(), make_controller("case7"))
        for k in ("table", "series_inertial", "gear_-2")
    ]
    serial = simulate_cases(cases, duration=0.2)
    monkeypatch.setattr(compiled, "PARALLEL_FROM", 1)
    threaded = simulate_cases(cases, duration=0.2)
    for a, b in zip(serial, threaded, strict=True):
        np.testing.assert_array_equal(a.z_s, b.z_s)
        np.testing.assert_array_equal(a.a_s, b.a_s)


def test_batch_splits_by_variant_and_each_variant_has_its_own_cached_kernel():
    from dihw.vehicle.quarter_car import compiled
    from dihw.vehicle.quarter_car.compiled import encode_case, stack_batches, variants

    # designs of four variants, interleaved: each variant's indices, in batch order; a group
    # of passive designs only takes the law-free kernel (law code 0), a group with any
    # other law (here the table group, passive and free play, and the small skyhook group)
    # the kernel that decides each design's law (MIXED_LAWS)
    parts = [
        encode_case(LAYOUTS["table"], None, 0, 0),  # 2 designs: parallel, table, passive
        encode_case(LAYOUTS["series_inertial"], None, -1, 0),  # 2: inertial node
        encode_case(LAYOUTS["parallel"], make_controller("skyhook"), -1, 0),  # 2: plain
        encode_case(LAYOUTS["series_first_order"], None, -1, 0),  # 2: first-order node
        encode_case(LAYOUTS["gear_table"], make_controller("free_play_inerter"), 0, 0),  # 1
    ]
    mixed = compiled.MIXED_LAWS
    groups = variants(stack_batches(parts))
    assert list(groups) == [
        (0, True, False, mixed),
        (2, False, False, 0),
        (0, False, False, mixed),
        (1, False, False, 0),
    ]
    np.testing.assert_array_equal(groups[(0, True, False, mixed)], [0, 1, 8])
    np.testing.assert_array_equal(groups[(2, False, False, 0)], [2, 3])
    np.testing.assert_array_equal(groups[(0, False, False, mixed)], [4, 5])
    np.testing.assert_array_equal(groups[(1, False, False, 0)], [6, 7])
    # numba keys a closure's disk-cache entries by its cell contents (with its bytecode and
    # signature): distinct contents per variant keep one variant's code from serving another
    flags = (False, True)
    laws = (mixed, *sorted(set(compiled._LAWS.values())))
    keys = [(k, t, c, w) for k in (0, 1, 2) for t in flags for c in flags for w in laws]
    cells = []
    for key in keys:
        kernel = compiled.variant_kernel(*key)
        assert kernel is compiled.variant_kernel(*key)  # built once
        code = kernel.py_func.__code__
        closure = dict(zip(code.co_freevars, kernel.py_func.__closure__, strict=True))
        names = ("kind", "use_table", "use_coil", "law_code")
        cell = tuple(closure[name].cell_contents for name in names)
        assert cell == key
        # nothing else hashed in but the engines' source fingerprint (compiled_cache)
        assert set(closure) == {*names, "sources"}
        assert closure["sources"].cell_contents == ENGINE_FINGERPRINT
        cells.append(cell)
    assert len(set(cells)) == len(keys)


def _on_the_kernel_deciding_every_law(cases, duration):
    """simulate_cases with every variant group on the kernel that decides each design's law
    (the law field MIXED_LAWS), whatever its laws and size."""
    from dihw.vehicle.quarter_car import compiled

    grouped = compiled.variants
    with pytest.MonkeyPatch.context() as m:
        m.setattr(
            compiled,
            "variants",
            lambda b: {(*k[:3], compiled.MIXED_LAWS): v for k, v in grouped(b).items()},
        )
        return simulate_cases(cases, duration=duration)


def _assert_same_histories(got, want, msg=""):
    for a, b in zip(got, want, strict=True):
        for field in RECORDED:
            np.testing.assert_array_equal(getattr(a, field), getattr(b, field), err_msg=msg)


def test_a_large_group_under_one_law_runs_that_law_s_kernel_with_the_same_numbers(
    monkeypatch,
):
    """A group of SINGLE_LAW_FROM or more designs under one law runs on a kernel compiled
    for that law alone (its decide inlined on a constant code), and gives the numbers of
    the kernel that decides every law, bit for bit: every law code on the linear car, and
    the switchable inerter with a table damper, LQR active on an inertial series node, gear
    switching on a gear with a table damper and a coil-commanded skyhook."""
    from dihw.vehicle.quarter_car import compiled

    monkeypatch.setattr(compiled, "SINGLE_LAW_FROM", 1)
    codes = {}  # one law name per code, on the linear car (c, b and the force all act)
    for name in sorted(CONTROLLERS):
        code = int(compiled.encode_case(LAYOUTS["parallel"], make_controller(name), -1, 0).law[0])
        if name != "gear_switching" and code != 0:
            codes.setdefault(code, name)
    runs = [(name, LAYOUTS["parallel"]) for name in codes.values()]
    runs += [
        ("switchable_inerter", LAYOUTS["table"]),
        ("lqr_active", LAYOUTS["series_inertial"]),
        ("gear_switching", LAYOUTS["gear_table"]),
    ]
    assert len(codes) == 10  # every law code but passive's and gear switching's
    road = iso8608_road("C", count=200, seed=3)
    for name, car in runs:
        ctl = make_controller(name)
        batch = compiled.encode_case(car, ctl, 0 if car.damper_curve is not None else -1, 0)
        assert [k[3] for k in compiled.variants(batch)] == [int(batch.law[0])], name
        cases = [QuarterCarCase(car, road, ctl)]
        own = simulate_cases(cases, duration=0.3)
        _assert_same_histories(own, _on_the_kernel_deciding_every_law(cases, 0.3), name)
    # a coil-commanded law: its inner law's own kernel, with the coil
    from dihw.vehicle.coil_driver import CoilControlled, CoilDriver, CurrentDampingMap

    coil = CoilControlled(
        law=make_controller("skyhook", c_min=300.0, c_max=2300.0),
        driver=CoilDriver(
            inductance=0.5, resistance=10.0, voltage_limit=24.0, bandwidth=1e3, current_limit=3.0
        ),
        damping_map=CurrentDampingMap.quadratic(2000.0, 2.0, c0=300.0, i_max=3.0),
        dt=1e-3,
    )
    batch = compiled.encode_case(LAYOUTS["parallel"], coil, -1, 0, coil=0)
    assert list(compiled.variants(batch)) == [(0, False, True, int(batch.law[0]))]
    cases = [QuarterCarCase(LAYOUTS["parallel"], road, coil)]
    own = simulate_cases(cases, duration=0.3)
    _assert_same_histories(own, _on_the_kernel_deciding_every_law(cases, 0.3), "coil")
    # the small group keeps the shared kernel, and a flag is not a law's code
    monkeypatch.setattr(compiled, "SINGLE_LAW_FROM", 3)
    small = compiled.encode_case(LAYOUTS["table"], make_controller("skyhook"), 0, 0)
    assert [k[3] for k in compiled.variants(small)] == [compiled.MIXED_LAWS]
    with pytest.raises(TypeError, match="law code"):
        compiled.variant_kernel(0, True, False, True)


def test_law_free_kernel_equals_the_law_kernel_on_passive_designs():
    # the law-free kernel holds the car's c, b and k_gr as the passive law's decide does:
    # the same passive designs through both kernels give the same numbers, bit for bit
    from dihw.vehicle.quarter_car import compiled

    car = QuarterCar(b=[0.0, 6.0], c=[1500.0, 1200.0], gear=GearMechanism(k_gr=-2.0, m_gr=2.0))
    cases = [QuarterCarCase(car, StepRoad()), QuarterCarCase(LAYOUTS["table"], BumpRoad())]
    assert all(key[3] == 0 for key in compiled.variants(compiled.encode_case(car, None, -1, 0)))
    law_free = simulate_cases(cases, duration=0.2)
    _assert_same_histories(law_free, _on_the_kernel_deciding_every_law(cases, 0.2))

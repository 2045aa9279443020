"""The full car's ride metrics without histories equal those computed from the histories."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from dihw.errors import InputError, SolverError
from dihw.vehicle.damper_curve import ForceVelocityTable
from dihw.vehicle.full_car import (
    FullCarMetrics,
    corner_controller,
    load_full_car,
    simulate_full_car,
    simulate_full_car_metrics,
)
from dihw.vehicle.full_car.roads import TrackRoad
from dihw.vehicle.roads import StepRoad

CAR = load_full_car(Path(__file__).parent / "data" / "full_car_study.toml")
EDDY = ForceVelocityTable(  # an eddy-like curve: linear at low speed, bending over
    np.array([-3.0, -1.0, -0.3, 0.0, 0.3, 1.0, 3.0]),
    np.array([-2400.0, -1500.0, -600.0, 0.0, 600.0, 1500.0, 2400.0]),
)
N = 301  # 0.3 s at 1 ms
ROAD = np.cumsum(np.random.default_rng(7).normal(0.0, 2e-3, (N, 4)), axis=0)  # rough, per wheel
ROADS = np.stack([ROAD, 0.5 * ROAD[::-1], 2.0 * ROAD])  # a road per member
SKYHOOK = corner_controller("skyhook", CAR, {"c_min": 900.0, "c_max": 1500.0})
FIELDS = [f.name for f in dataclasses.fields(FullCarMetrics)]


def _equal(got: FullCarMetrics, ref: FullCarMetrics) -> None:
    """Every metric of every member to 1e-12 relative (the same kernel's numbers, summed in
    another order), and none of them zero (so the comparison is not empty)."""
    for name in FIELDS:
        a, r = getattr(got, name), getattr(ref, name)
        assert a.shape == r.shape and np.all(r > 0), name
        assert np.max(np.abs(a - r) / r) <= 1e-12, name


@pytest.mark.parametrize(
    ("road", "kw"),
    [
        # the pipeline's case: passive, tables at every corner of two members, none on one
        (ROADS, dict(damper_curve=[[EDDY] * 4, [None] * 4, [EDDY] * 4])),
        # the two-state skyhook on linear dampers, the exact road of a track at every stage
        (TrackRoad(StepRoad(0.05), StepRoad(0.02), 15.0), dict(controller=SKYHOOK)),
        # the skyhook with tables on two corners, a batch of inertances, a sampled road
        (
            ROAD,
            dict(
                controller=SKYHOOK, damper_curve=[EDDY, None, EDDY, None], b=[[0.0] * 4, [8.0] * 4]
            ),
        ),
    ],
    ids=["passive_tables", "skyhook_linear_track", "skyhook_tables_sampled"],
)
def test_metrics_without_histories_equal_those_of_the_histories(road, kw):
    got = simulate_full_car_metrics(CAR, road, 0.3, engine="compiled", **kw)
    res = simulate_full_car(CAR, road, 0.3, engine="compiled", **kw)
    ref = res.metrics()
    _equal(got, ref)
    # the convention, by hand on one member: the plain mean over the samples, t = 0
    # included (here a batch's last member), and the largest magnitude at any sample
    qdd, n = res.qdd[-1], res.t.size
    pitch = np.sqrt(qdd[:, 2] @ qdd[:, 2] / n)
    assert got.rms_pitch_acceleration[-1] == pytest.approx(pitch, rel=1e-12)
    tyre = CAR.k_t * (res.road[-1] - res.q[-1, :, 3:])
    rms_tyre = np.sqrt(np.sum(tyre**2, axis=0) / n)
    assert got.rms_tyre_load[-1] == pytest.approx(rms_tyre, rel=1e-12)
    speed = np.abs(res.qd[-1] @ CAR.deflection_map.T)
    assert got.max_strut_speed[-1] == pytest.approx(speed.max(), rel=1e-12)
    assert res.summary() == ref.summary(0)  # the summary is member 0's metrics


def test_other_engines_reduce_their_histories():
    """A passive car without tables runs on the linear DP5 map, a Python hook on the loop:
    their metrics are the histories' (the same reduction), per member."""
    c = np.array([[1500.0] * 4, [900.0] * 4])
    got = simulate_full_car_metrics(CAR, ROAD, 0.3, c=c)
    _equal(got, simulate_full_car(CAR, ROAD, 0.3, c=c).metrics())

    def hook(t, s):
        return np.where(s.body_vel * s.rel_vel < 0, 1500.0, 900.0), CAR.b

    hooked = simulate_full_car_metrics(CAR, ROAD, 0.3, controller=hook)
    _equal(hooked, simulate_full_car(CAR, ROAD, 0.3, controller=hook).metrics())


def test_a_wrong_law_and_a_divergence_are_reported_as_with_histories(monkeypatch):
    """The kernel's own checks without histories: a law deciding a negative damping (its
    parameters corrupted past the validation) fails with the histories' message, and a
    diverging run with the same SolverError."""
    from dihw.vehicle.full_car import simulate

    real = simulate.encode_case

    def corrupted(*args):
        enc = real(*args)
        params = enc.law_params.copy()
        params[:, 0] = -900.0  # c_min
        return dataclasses.replace(enc, law_params=params)

    monkeypatch.setattr(simulate, "encode_case", corrupted)
    track = TrackRoad(StepRoad(0.05), StepRoad(0.02), 15.0)
    messages = []
    for run in (simulate_full_car, simulate_full_car_metrics):
        with pytest.raises(InputError, match="must return finite, non-negative") as err:
            run(CAR, track, 0.3, controller=SKYHOOK)
        messages.append(str(err.value))
    assert messages[0] == messages[1] and "c=-900" in messages[0]
    monkeypatch.undo()
    stiff = ForceVelocityTable(np.array([0.0, 1.0]), np.array([0.0, 1e6]))
    for run in (simulate_full_car, simulate_full_car_metrics):
        with pytest.raises(SolverError, match="diverged"):
            run(CAR, ROAD, 2.0, dt=0.05, damper_curve=stiff)

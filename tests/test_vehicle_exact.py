"""Exact linear answers: closed forms, Lyapunov against scipy, engine against exact responses."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import solve_continuous_lyapunov
from scipy.optimize import minimize_scalar

from dihw.vehicle.quarter_car.linear import (
    linear_model,
    road_velocity_intensity,
    stationary_rms,
    step_response,
    transfer_function,
)
from dihw.vehicle.quarter_car.model import (
    GearMechanism,
    QuarterCar,
    SeriesBranch,
    critical_stiffness,
    inertial_node_inverse,
    node_coefficients,
    ride_optimal_damping,
)
from dihw.vehicle.quarter_car.simulate import simulate_quarter_car
from dihw.vehicle.roads import StepRoad

LAYOUTS = {
    "parallel": QuarterCar(b=6.0),
    "series_damper_inerter": QuarterCar(c=500.0, branch=SeriesBranch(c1=1000.0, b2=10.0)),
    "series_spring_inerter": QuarterCar(branch=SeriesBranch(k1=8000.0, b2=20.0)),
    "damper_inerter_series_spring": QuarterCar(
        c=800.0, branch=SeriesBranch(c1=1000.0, b1=5.0, k2=40000.0)
    ),
    "spring_damper_series_inerter": QuarterCar(
        c=800.0, branch=SeriesBranch(k1=5000.0, c1=1000.0, b2=8.0)
    ),
    "maxwell_damper": QuarterCar(c=500.0, branch=SeriesBranch(c1=2000.0, k2=30000.0)),
    "gear": QuarterCar(gear=GearMechanism(k_gr=3.0, m_gr=2.0)),
}


def test_critical_stiffness_value():
    assert critical_stiffness(317.5, 45.4, 192000.0) == pytest.approx(94497.5, abs=0.05)


@pytest.mark.parametrize("c", [500.0, 1500.0, 4000.0])
def test_tyre_load_slope_in_b_changes_sign_at_critical_stiffness(c):
    kc = critical_stiffness(317.5, 45.4, 192000.0)
    slopes = []
    for k in (0.99 * kc, 1.01 * kc):
        r = stationary_rms(QuarterCar(k=k, c=c, b=[0.0, 1e-3]), road_class="A")["rms_tyre_load"]
        slopes.append((r[1] - r[0]) / 1e-3)
    assert slopes[0] > 0 > slopes[1]
    # and this car (k = 22 kN/m, below it): any small parallel inertance raises tyre load
    r = stationary_rms(QuarterCar(c=c, b=[0.0, 1e-3]), road_class="A")["rms_tyre_load"]
    assert r[1] > r[0]


def test_ride_optimal_damping_closed_form():
    def f(c):
        return stationary_rms(QuarterCar(c=c), road_class="A")["rms_acceleration"][0]

    best = minimize_scalar(f, bounds=(100.0, 5000.0), method="bounded", options={"xatol": 1e-3}).x
    assert best == pytest.approx(ride_optimal_damping(22000.0, 317.5, 45.4, 192000.0), rel=1e-5)


@pytest.mark.parametrize("name", list(LAYOUTS))
def test_lyapunov_matches_scipy(name):
    car = LAYOUTS[name]
    lin = linear_model(car)
    w = road_velocity_intensity(16e-6, 20.0)
    p = solve_continuous_lyapunov(lin.a[0], -w * np.outer(lin.b[0], lin.b[0]))
    got = stationary_rms(car, roughness=16e-6, speed=20.0)
    assert got["rms_acceleration"][0] == pytest.approx(
        np.sqrt(lin.acceleration[0] @ p @ lin.acceleration[0]), rel=1e-9
    )
    assert got["rms_tyre_load"][0] == pytest.approx(
        np.sqrt(lin.tyre_load[0] @ p @ lin.tyre_load[0]), rel=1e-9
    )


@pytest.mark.parametrize("name", list(LAYOUTS))
def test_lyapunov_matches_frequency_integral(name):
    # σ² = W ∫ |H_v(f)|² df over all f (two-sided), H_v the response to road velocity
    car = LAYOUTS[name]
    f = np.linspace(1e-4, 400.0, 400_001)
    h_disp = transfer_function(car, f, "acceleration")[0]
    h_vel = h_disp / (2j * np.pi * f)
    w = road_velocity_intensity(16e-6, 20.0)
    var = w * 2 * np.trapezoid(np.abs(h_vel) ** 2, f)
    exact = stationary_rms(car, roughness=16e-6)["rms_acceleration"][0]
    assert np.sqrt(var) == pytest.approx(exact, rel=2e-3)  # tail above 400 Hz left out


@pytest.mark.parametrize("name", list(LAYOUTS))
def test_dp5_engine_matches_exact_step_response(name):
    car = LAYOUTS[name]
    r = simulate_quarter_car(car, StepRoad(0.1), duration=1.0)
    exact = step_response(car, r.t, 0.1)
    np.testing.assert_allclose(r.z_s, exact["z_s"], atol=1e-10)
    np.testing.assert_allclose(r.a_s, exact["a_s"], atol=1e-6)  # a_s up to ~10 m/s²
    np.testing.assert_allclose(r.tyre_load, exact["tyre_load"], atol=1e-3)  # N of ~19 kN


def test_transfer_function_static_gain_and_hop_resonance():
    car = QuarterCar()
    h = transfer_function(car, [1e-6], "body")[0, 0]
    assert abs(h) == pytest.approx(1.0, abs=1e-9)  # the body follows a slow road
    f = np.linspace(5, 20, 3001)
    tyre = np.abs(transfer_function(car, f, "tyre_load")[0])
    hop = np.sqrt((22000 + 192000) / 45.4) / (2 * np.pi)
    assert f[np.argmax(tyre)] == pytest.approx(hop, rel=0.06)


def test_study_random_road_b6_lower_acceleration():
    # study: class A (its G), b = 6 kg about 2.1 % lower RMS acceleration than b = 0
    r = stationary_rms(QuarterCar(b=[0.0, 6.0]), road_class="A", convention="study")
    drop = 1 - r["rms_acceleration"][1] / r["rms_acceleration"][0]
    assert drop == pytest.approx(0.021, abs=0.002)
    assert r["rms_tyre_load"][0] == pytest.approx(101.6, rel=0.03)


def test_step_response_on_jittery_timestamps_is_exact_at_each_time():
    """Measured times are nearly, not exactly, uniform: each sample must be the exact
    response at its own time (a reused e^{A dt} would accumulate the 5e-6 relative jitter,
    which the default allclose tolerance used to let through)."""
    rng = np.random.default_rng(3)
    dt = 1e-3
    t = dt * (np.arange(1, 4001) + rng.uniform(-5e-6, 5e-6, 4000))
    car = QuarterCar(b=6.0)
    z = step_response(car, t, 0.1)["z_s"][:, 0]
    from scipy.linalg import expm

    lin = linear_model(car)
    for j in (0, 1999, 3999):  # the exact answer, one matrix exponential per time
        x = expm(lin.a[0] * t[j]) @ (0.1 * lin.b[0])
        assert z[j] == pytest.approx(x[lin.body] + 0.1, rel=1e-12, abs=1e-14)
    uniform = np.linspace(0.0, 4.0, 4001)
    zu = step_response(car, uniform, 0.1)["z_s"][:, 0]  # the fast path, same answer
    assert zu[-1] == pytest.approx(
        (expm(lin.a[0] * 4.0) @ (0.1 * lin.b[0]))[lin.body] + 0.1, rel=1e-9, abs=1e-13
    )


def test_series_node_terms_equal_their_definitions():
    # the first-order node: ẏ solves the node's balance, and the coefficients' force is
    # k2 (y − z_s) + c2 (ẏ − ż_s) of that ẏ (random branches and states, N/m, N·s/m, m, m/s)
    rng = np.random.default_rng(3)
    k1, c1, k2, c2 = rng.uniform([0, 100, 0, 0], [4e4, 3e3, 2e4, 3e3], size=(200, 4)).T
    z_u, z_s, v_u, v_s, y = rng.normal(0, [0.05, 0.05, 0.5, 0.5, 0.05], size=(200, 5)).T
    rate, force = node_coefficients(k1, c1, k2, c2)
    state = (z_u, z_s, v_u, v_s)
    y_dot = sum(r * s for r, s in zip(rate[:4], state, strict=True)) - rate[4] * y
    balance = k1 * (z_u - y) + c1 * (v_u - y_dot) - (k2 * (y - z_s) + c2 * (y_dot - v_s))
    scale = np.abs(k1 * z_u) + np.abs(c1 * v_u) + np.abs(k2 * y) + np.abs(c2 * v_s)
    assert np.max(np.abs(balance) / scale) < 1e-13
    f = sum(b * s for b, s in zip(force[:4], state, strict=True)) + force[4] * y
    np.testing.assert_allclose(f, k2 * (y - z_s) + c2 * (y_dot - v_s), rtol=1e-12, atol=1e-9)
    # the inertial node's inverse against LAPACK's, down to b1 + b2 = 0.01 kg (kg)
    for b1, b2 in ((0.0, 12.0), (5.0, 5.0), (0.005, 0.005)):
        m11, m12, m22 = 320.0 + 10.0, -10.0, 45.0 + 10.0  # the car's, b = 10 kg
        inv = inertial_node_inverse(m11, m12, m22, b1, b2)
        mass = np.array([[m11 + b2, m12, -b2], [m12, m22 + b1, -b1], [-b2, -b1, b1 + b2]])
        ref = np.linalg.inv(mass)
        got = np.array(
            [[inv[0], inv[1], inv[2]], [inv[1], inv[3], inv[4]], [inv[2], inv[4], inv[5]]]
        )
        np.testing.assert_allclose(got, ref, rtol=1e-12, atol=1e-14 * np.abs(ref).max())

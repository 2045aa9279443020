"""Seven-DOF ride model: statics, modes, symmetry, decoupled limit, energy, exact answers."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad, simpson
from scipy.linalg import expm

from dihw.errors import InputError
from dihw.vehicle.full_car import (
    GRAVITY,
    FullCar,
    full_car_from_mapping,
    load_full_car,
    simulate_full_car,
    state_space,
)

DATA = Path(__file__).parent / "data"
STUDY = load_full_car(DATA / "full_car_study.toml")
DT = 1e-3


def step_road(height, wheels, n):
    road = np.zeros((n, 4))
    road[:, wheels] = height
    return road


def quarter_car_step(m_s, m_u, k, c, b, k_t, height, t):
    """Exact step response of the 2-DOF quarter car with a parallel inerter (expm)."""
    mass = np.array([[m_s + b, -b], [-b, m_u + b]])
    stiff = np.array([[k, -k], [-k, k + k_t]])
    damp = np.array([[c, -c], [-c, c]])
    minv = np.linalg.inv(mass)
    a = np.block([[np.zeros((2, 2)), np.eye(2)], [-minv @ stiff, -minv @ damp]])
    x_ss = np.array([height, height, 0.0, 0.0])
    return np.array([x_ss + expm(a * ti) @ (-x_ss) for ti in t])


# --- parameters and statics --------------------------------------------------------
def test_fixture_file_has_the_study_values():
    car = STUDY
    assert (car.m_s, car.I_x, car.I_y, car.I_z) == (1380.0, 380.0, 2444.0, 1500.0)
    np.testing.assert_array_equal(car.m_u, [40.5, 40.5, 45.4, 45.4])
    np.testing.assert_array_equal(car.k, [17000, 17000, 22000, 22000])
    np.testing.assert_array_equal(car.c, [1500] * 4)
    np.testing.assert_array_equal(car.k_t, [192000] * 4)
    assert (car.half_track, car.l_f, car.l_r, car.h_cg) == (0.74, 1.25, 1.51, 0.5)


def test_unit_strings_and_bad_parameters():
    base = {
        "m_s": "1.38 t",
        "I_x": 380,
        "I_y": 2444,
        "I_z": 1500,
        "m_uf": 40.5,
        "m_ur": 45.4,
        "k_f": "17 kN/m",
        "k_r": 22000,
        "c_f": 1500,
        "c_r": 1500,
        "k_t": 192000,
        "half_track": "740 mm",
        "l_f": 1.25,
        "l_r": 1.51,
    }
    car = full_car_from_mapping(base)
    assert car.m_s == pytest.approx(1380.0) and car.half_track == pytest.approx(0.74)
    assert car.k[0] == pytest.approx(17000.0)
    with pytest.raises(InputError, match=r"full_car\.m_s = -1380.0: must be positive"):
        full_car_from_mapping({**base, "m_s": -1380.0})
    with pytest.raises(InputError, match="k_front"):
        full_car_from_mapping({**base, "k_front": 1.0})
    with pytest.raises(InputError, match="l_r"):
        full_car_from_mapping({k: v for k, v in base.items() if k != "l_r"})
    with pytest.raises(InputError, match=r"full_car\.c"):
        STUDY.replace(c=[1500, -1, 1500, 1500])
    with pytest.raises(InputError, match="4 values"):
        STUDY.replace(k=[1.0, 2.0])


def test_per_axle_half_tracks(tmp_path):
    text = (DATA / "full_car_study.toml").read_text()
    same = tmp_path / "same.toml"
    same.write_text(
        text.replace("half_track = 0.74", 'half_track = 0.74\nt_f = "0.74 m"\nt_r = 0.74')
    )
    assert load_full_car(same).half_track_rear is None
    wide = tmp_path / "wide.toml"
    wide.write_text(text.replace("half_track = 0.74", "t_f = 0.74\nt_r = 0.80"))
    car = load_full_car(wide)
    np.testing.assert_allclose(car.geometry[:, 1], [0.74, -0.74, 0.80, -0.80])
    # symmetric heave still gives no roll, and a roll stiffness uses both tracks
    res = simulate_full_car(car, step_road(0.05, [0, 1, 2, 3], 501), duration=0.5)
    assert np.max(np.abs(res.q[..., 1])) < 1e-15
    k_roll = car.stiffness_matrix()[1, 1]
    assert k_roll == pytest.approx(2 * (0.74**2 * 17000 + 0.80**2 * 22000), rel=1e-12)
    none = tmp_path / "none.toml"
    none.write_text(text.replace("half_track = 0.74", "t_f = 0.74"))
    with pytest.raises(InputError, match="half_track"):
        load_full_car(none)


def test_load_file_errors(tmp_path):
    bad = tmp_path / "car.toml"
    bad.write_text("[quarter_car]\nm_s = 1\n")
    with pytest.raises(InputError, match=r"no \[full_car\] table"):
        load_full_car(bad)
    bad.write_text((DATA / "full_car_study.toml").read_text().replace("m_uf = 40.5", "m_uf = 0"))
    with pytest.raises(InputError, match="m_uf"):
        load_full_car(bad)


def test_one_full_car_loader_for_package_and_module(repo_root):
    import dihw.vehicle
    import dihw.vehicle.full_car
    from dihw.vehicle.quarter_car import design_file  # imported here: the package is lazy

    assert dihw.vehicle.load_full_car is dihw.vehicle.full_car.load_full_car
    car = dihw.vehicle.load_full_car(repo_root / "designs" / "full_car.toml")
    assert isinstance(car, FullCar)
    assert car.m_u.tolist() == [40.5, 40.5, 45.4, 45.4]
    assert not hasattr(design_file, "FullCarParameters")


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        # the stricter rule of the two former readers: a zero spring is rejected, not accepted
        ("k_f = 17000.0", "k_f = 0", r"car\.toml:full_car\.k_f = 0\.0: must be positive"),
        ("c_r = 1500.0", "c_r = -1", r"car\.toml:full_car\.c_r = -1\.0: must not be negative"),
        ("I_y = 2444.0", 'I_y = "2444 kg"', r"full_car\.I_y = '2444 kg'.*inertia"),
        ("l_f = 1.25", "l_front = 1.25", r"car\.toml:full_car\.l_f = None: is required"),
        ("l_f = 1.25", "l_f = 1.25\nl_front = 1.25", r"full_car\.l_front = 1\.25: is not a known"),
    ],
)
def test_bad_full_car_value_is_one_error_naming_the_field(tmp_path, old, new, message):
    bad = tmp_path / "car.toml"
    text = (DATA / "full_car_study.toml").read_text()
    assert old in text
    bad.write_text(text.replace(old, new))
    with pytest.raises(InputError, match=message):
        load_full_car(bad)


def test_static_equilibrium_shares_the_weight_by_lever_arms():
    st = STUDY.static_equilibrium()
    wheelbase = STUDY.l_f + STUDY.l_r
    front = STUDY.m_s * GRAVITY * STUDY.l_r / (2 * wheelbase)
    rear = STUDY.m_s * GRAVITY * STUDY.l_f / (2 * wheelbase)
    np.testing.assert_allclose(st["spring_force"], [front, front, rear, rear], rtol=1e-12)
    np.testing.assert_allclose(
        st["tyre_load"], st["spring_force"] + STUDY.m_u * GRAVITY, rtol=1e-12
    )
    assert abs(st["q"][1]) < 1e-15  # symmetric car: no static roll
    # the model works about this equilibrium: no input, no motion
    res = simulate_full_car(STUDY, None, duration=0.1)
    assert np.max(np.abs(res.q)) == 0.0


# --- modes --------------------------------------------------------------------------
def test_modal_frequencies_are_the_generalised_eigenvalues_and_modes_oscillate_purely():
    car = STUDY.replace(c=[0.0] * 4, b=[4.0, 4.0, 6.0, 6.0])
    freqs, modes = car.modal_frequencies()
    lin = state_space(car)
    eig_imag = np.sort(np.abs(np.linalg.eigvals(lin.A).imag))[::2] / (2 * math.pi)
    np.testing.assert_allclose(freqs, eig_imag, rtol=1e-9)
    # each mode shape as initial condition gives q(t) = φ cos(ω t), DP5 at 1 ms to 1e-6
    x0 = np.hstack([0.01 * modes.T / np.max(np.abs(modes), axis=0)[:, None], np.zeros((7, 7))])
    res = simulate_full_car(car, None, duration=1.0, x0=x0)
    expected = x0[:, None, :7] * np.cos(2 * math.pi * freqs[:, None, None] * res.t[None, :, None])
    assert np.max(np.abs(res.q - expected)) < 1e-6 * 0.01


def test_decoupled_car_has_the_quarter_car_frequencies():
    car = STUDY.replace(I_y=STUDY.m_s * STUDY.l_f * STUDY.l_r)
    freqs, _ = car.modal_frequencies()
    wheelbase = car.l_f + car.l_r
    for m_s, m_u, k in (
        (car.m_s * car.l_r / (2 * wheelbase), 40.5, 17000.0),
        (car.m_s * car.l_f / (2 * wheelbase), 45.4, 22000.0),
    ):
        # m_s m_u ω⁴ − (m_s (k + k_t) + m_u k) ω² + k k_t = 0
        roots = np.roots([m_s * m_u, -(m_s * (k + 192000) + m_u * k), k * 192000])
        for f in np.sqrt(roots) / (2 * math.pi):
            assert np.min(np.abs(freqs - f)) < 1e-9 * f


# --- symmetry and decoupling ---------------------------------------------------------
def test_symmetric_heave_input_gives_no_roll_and_balanced_car_no_pitch():
    n = 2001
    res = simulate_full_car(STUDY, step_road(0.05, [0, 1, 2, 3], n), duration=2.0)
    assert np.max(np.abs(res.q[..., 1])) < 1e-15
    assert np.max(np.abs(res.q[..., 2])) > 1e-4  # this car is not pitch-balanced
    balanced = STUDY.replace(l_r=STUDY.l_f, m_u=[40.5] * 4, k=[17000.0] * 4)
    res = simulate_full_car(balanced, step_road(0.05, [0, 1, 2, 3], n), duration=2.0)
    assert np.max(np.abs(res.q[..., 1:3])) < 1e-15
    np.testing.assert_allclose(res.q[..., 3:], res.q[..., 3:4].repeat(4, axis=-1), atol=1e-15)


@pytest.mark.parametrize("b_front", [0.0, 5.0])
def test_decoupled_limit_reduces_to_quarter_cars(b_front):
    """With I_y = m_s l_f l_r a front-axle step moves the front as a quarter car, the rear not."""
    car = STUDY.replace(I_y=STUDY.m_s * STUDY.l_f * STUDY.l_r, b=[b_front, b_front, 0.0, 0.0])
    wheelbase = car.l_f + car.l_r
    n = 1501
    res = simulate_full_car(car, step_road(0.1, [0, 1], n), duration=1.5)
    exact = quarter_car_step(
        car.m_s * car.l_r / (2 * wheelbase),
        40.5,
        17000.0,
        1500.0,
        b_front,
        192000.0,
        0.1,
        res.t[::10],
    )
    np.testing.assert_allclose(res.body_corner[0, ::10, 0], exact[:, 0], rtol=0, atol=1e-9)
    np.testing.assert_allclose(res.q[0, ::10, 3], exact[:, 1], rtol=0, atol=1e-9)
    assert np.max(np.abs(res.body_corner[0, :, 2:])) < 1e-12
    assert np.max(np.abs(res.q[0, :, 5:])) < 1e-12
    assert np.max(np.abs(res.q[0, :, 1])) < 1e-15


def wheel_on_fixed_body_step(m_u, k, c, b, k_t, height, t):
    """Exact step response of a wheel whose body is held still (the warp pattern)."""
    a = np.array([[0.0, 1.0], [-(k + k_t) / (m_u + b), -c / (m_u + b)]])
    x_ss = np.array([k_t * height / (k + k_t), 0.0])
    return np.array([x_ss + expm(a * ti) @ (-x_ss) for ti in t])[:, 0]


def test_single_corner_step_on_a_fully_decoupled_car_is_three_quarter_cars_and_a_warp():
    """Identical corners, I_x = m_s t², I_y = m_s l²: the FL step splits into heave, roll and
    pitch patterns, each a quarter car with sprung mass m_s/4, and a warp pattern the rigid body
    cannot follow (body still). So z_s,FL = ¾ z_s^QC, z_s,FR = z_s,RL = ¼ z_s^QC,
    z_s,RR = −¼ z_s^QC, and the wheels add ±¼ of the held-body wheel response."""
    lever, t_half = 1.38, 0.74
    car = FullCar(
        m_s=1380.0,
        I_x=1380.0 * t_half**2,
        I_y=1380.0 * lever**2,
        I_z=1500.0,
        m_u=45.0,
        k=20000.0,
        c=1500.0,
        b=4.0,
        k_t=192000.0,
        half_track=t_half,
        l_f=lever,
        l_r=lever,
    )
    res = simulate_full_car(car, step_road(0.1, [0], 1501), duration=1.5)
    t = res.t[::10]
    qc = quarter_car_step(1380.0 / 4, 45.0, 20000.0, 1500.0, 4.0, 192000.0, 0.1, t)
    held = wheel_on_fixed_body_step(45.0, 20000.0, 1500.0, 4.0, 192000.0, 0.1, t)
    body = res.body_corner[0, ::10]
    wheel = res.q[0, ::10, 3:]
    np.testing.assert_allclose(body, qc[:, :1] * [0.75, 0.25, 0.25, -0.25], rtol=0, atol=1e-9)
    expected_wheel = qc[:, 1:2] * [0.75, 0.25, 0.25, -0.25] + held[:, None] * [
        0.25,
        -0.25,
        -0.25,
        0.25,
    ]
    np.testing.assert_allclose(wheel, expected_wheel, rtol=0, atol=1e-9)


# --- energy ----------------------------------------------------------------------------
def test_undamped_model_conserves_energy_to_fifth_order():
    rng = np.random.default_rng(5)
    car = STUDY.replace(c=[0.0] * 4, b=[5.0, 5.0, 8.0, 8.0])  # inerters store, never dissipate
    x0 = np.hstack(
        [rng.normal(0, [0.02, 0.01, 0.01, 0.005, 0.005, 0.005, 0.005]), rng.normal(0, 0.2, 7)]
    )
    drift = []
    for dt in (1e-3, 5e-4):
        energy = simulate_full_car(car, None, duration=2.0, dt=dt, x0=x0).energy()[0]
        drift.append(np.max(np.abs(energy / energy[0] - 1)))
    assert drift[0] < 1e-8  # measured 6.0e-9 at 1 ms over 2 s
    assert 25 < drift[0] / drift[1] < 40  # DP5: global error ~ dt⁵, ratio 2⁵ = 32


def test_energy_balance_with_damping_and_road_work():
    """E(T) − E(0) = ∫ Σ k_t (z_g − z_u) ż_g dt − ∫ Σ c δ̇² dt, to 1e-6 of the dissipation."""
    amp = np.array([0.01, 0.02, 0.015, 0.005])
    omega = 2 * math.pi * np.array([1.1, 1.7, 0.9, 2.3])

    def road(t):
        return amp * np.sin(omega * t)

    car = STUDY.replace(b=[3.0, 3.0, 6.0, 6.0])
    res = simulate_full_car(car, road, duration=4.0)
    zg_dot = amp * omega * np.cos(omega * res.t[:, None])
    power_in = np.sum(car.k_t * (res.road[0] - res.q[0, :, 3:]) * zg_dot, axis=1)
    defl_rate = res.qd[0] @ car.deflection_map.T
    power_lost = np.sum(car.c * defl_rate**2, axis=1)
    work_in, lost = simpson(power_in, x=res.t), simpson(power_lost, x=res.t)
    energy = res.energy()[0]
    assert lost > 1.0
    assert abs(energy[-1] - energy[0] - (work_in - lost)) < 1e-6 * lost


# --- exact linear answers ----------------------------------------------------------------
def test_dp5_step_response_matches_matrix_exponential():
    lin = state_space(STUDY)
    n = 1001
    res = simulate_full_car(STUDY, step_road(0.1, [0], n), duration=1.0)
    u = np.array([0.1, 0, 0, 0])
    x_ss = -np.linalg.solve(lin.A, lin.B @ u)
    for j in (10, 100, 500, 1000):
        exact = x_ss + expm(lin.A * res.t[j]) @ (-x_ss)
        np.testing.assert_allclose(np.hstack([res.q[0, j], res.qd[0, j]]), exact, atol=1e-9)
    # output rows agree with the simulated quantities at every sample
    y = np.hstack([res.q[0], res.qd[0]]) @ lin.C.T + res.road[0] @ lin.D.T
    np.testing.assert_allclose(y[:, 0], res.qdd[0, :, 0], atol=1e-9)
    np.testing.assert_allclose(y[:, 7:11], res.tyre_load[0], atol=1e-6)
    np.testing.assert_allclose(y[:, 3:7], res.deflection[0], atol=1e-12)


def test_adaptive_solver_agrees_with_fixed_step_dp5():
    def road(t):
        return np.array([0.02 * math.sin(7.0 * t), 0.0, 0.01 * math.sin(3.0 * t), 0.0])

    car = STUDY.replace(b=[4.0, 4.0, 6.0, 6.0])
    fixed = simulate_full_car(car, road, duration=1.0)
    adaptive = simulate_full_car(car, road, duration=1.0, method="adaptive", rtol=1e-9)
    np.testing.assert_allclose(adaptive.q, fixed.q, rtol=0, atol=1e-9)
    np.testing.assert_allclose(adaptive.qdd, fixed.qdd, rtol=0, atol=1e-6)
    with pytest.raises(InputError, match="needs method='dp5'"):
        simulate_full_car(
            car, road, duration=0.01, method="adaptive", controller=lambda t, s: (car.c, car.b)
        )
    with pytest.raises(InputError, match="method"):
        simulate_full_car(car, road, duration=0.01, method="rk4")


def test_transfer_function_matches_steady_sine_response():
    f = 1.5
    w = 2 * math.pi * f
    res = simulate_full_car(
        STUDY, lambda t: np.array([0.01 * math.sin(w * t), 0, 0, 0]), duration=10.0
    )
    lin = state_space(STUDY)
    h = lin.transfer(w)[0][:, 0]
    tail = res.t > 8.0
    basis = np.column_stack([np.sin(w * res.t[tail]), np.cos(w * res.t[tail])])
    for row, series in (
        (0, res.qdd[0, :, 0]),
        (1, res.qdd[0, :, 1]),
        (7, res.tyre_load[0, :, 0]),
        (3, res.deflection[0, :, 0]),
    ):
        coef, *_ = np.linalg.lstsq(basis, series[tail], rcond=None)
        measured = (coef[0] + 1j * coef[1]) / 0.01  # y = Re(H e^{jωt}) for input sin -> H·(−j)
        np.testing.assert_allclose(measured, h[row], rtol=2e-5)


def test_delayed_rear_input_follows_the_phase_convention_of_the_spectrum():
    """Rear wheel sees the front road τ later: Y = (H_f + H_r e^{−jωτ}) U, as the spectrum uses."""
    f, tau = 1.2, 0.138
    w = 2 * math.pi * f
    res = simulate_full_car(
        STUDY,
        lambda t: 0.01 * np.array([math.sin(w * t), 0.0, math.sin(w * (t - tau)), 0.0]),
        duration=9.0,
    )
    h = state_space(STUDY).transfer(w)[0]
    tail = res.t > 7.0
    basis = np.column_stack([np.sin(w * res.t[tail]), np.cos(w * res.t[tail])])
    coef, *_ = np.linalg.lstsq(basis, res.qdd[0, tail, 2], rcond=None)
    measured = (coef[0] + 1j * coef[1]) / 0.01
    np.testing.assert_allclose(measured, h[2, 0] + h[2, 2] * np.exp(-1j * w * tau), rtol=1e-4)


def test_lyapunov_covariance_matches_frequency_integral():
    lin = state_space(STUDY)
    intensity, omega_c = 2e-4, 0.5
    cov = lin.stationary_covariance(intensity, omega_c)

    def spectral(omega, row):
        h = lin.transfer(omega)[0][row]
        return float(np.sum(np.abs(h) ** 2) * intensity / (omega**2 + omega_c**2)) / math.pi

    for row in (0, 1, 3, 7):
        pieces = [(0, 1), (1, 10), (10, 100), (100, 1e4), (1e4, np.inf)]
        var = sum(
            quad(spectral, a, b, args=(row,), limit=400, epsabs=0, epsrel=1e-10)[0]
            for a, b in pieces
        )
        assert cov[row, row] == pytest.approx(var, rel=1e-5)
    with pytest.raises(InputError, match="intensity"):
        lin.stationary_covariance(np.ones((3, 3)), omega_c)


def test_delayed_road_covariance_limits():
    lin = state_space(STUDY)
    w, wc = 2e-4, 0.5
    both = np.kron(np.ones((2, 2)), np.eye(2))  # rear = front, tracks independent
    got = lin.delayed_road_covariance(w, wc, delay=0.0)
    np.testing.assert_allclose(
        np.diag(got), np.diag(lin.stationary_covariance(w * both, wc)), rtol=1e-6
    )
    got = lin.delayed_road_covariance(w, wc, delay=0.0, track_correlation=1.0)
    same = lin.stationary_covariance(w * np.ones((4, 4)), wc)
    np.testing.assert_allclose(np.diag(got), np.diag(same), rtol=1e-6, atol=1e-12)
    assert got[1, 1] < 1e-12 * got[0, 0]  # identical tracks: no roll
    # with I_y = m_s l_f l_r and identical tracks (no roll to couple the axles) the front
    # corners ignore the rear road, so the delay cannot matter for them, while pitch does
    decoupled = state_space(STUDY.replace(I_y=STUDY.m_s * STUDY.l_f * STUDY.l_r))
    tau = (STUDY.l_f + STUDY.l_r) / 20.0
    v0 = np.diag(decoupled.delayed_road_covariance(w, wc, 0.0, track_correlation=1.0))
    v1 = np.diag(decoupled.delayed_road_covariance(w, wc, tau, track_correlation=1.0))
    np.testing.assert_allclose(v1[[3, 4, 7, 8]], v0[[3, 4, 7, 8]], rtol=1e-6)
    assert abs(v1[2] / v0[2] - 1) > 0.05
    with pytest.raises(InputError, match="track_correlation"):
        lin.delayed_road_covariance(w, wc, tau, track_correlation=1.5)


# --- controller hook, batches, inputs ----------------------------------------------------
def test_constant_controller_reproduces_passive_and_batches_match_single_runs():
    road = step_road(0.05, [0, 3], 1001)
    passive = simulate_full_car(STUDY, road, duration=1.0)
    hooked = simulate_full_car(
        STUDY, road, duration=1.0, controller=lambda t, s: (STUDY.c, STUDY.b)
    )
    np.testing.assert_allclose(hooked.q, passive.q, rtol=0, atol=1e-15)  # generic vs linear map
    cs = np.array([[900.0] * 4, [1500.0] * 4, [3000.0, 3000.0, 900.0, 900.0]])
    batch = simulate_full_car(STUDY, road, duration=1.0, c=cs, b=[2.0, 2.0, 4.0, 4.0])
    for i, c in enumerate(cs):
        single = simulate_full_car(STUDY.replace(c=c, b=[2.0, 2.0, 4.0, 4.0]), road, duration=1.0)
        np.testing.assert_allclose(batch.q[i], single.q[0], rtol=0, atol=1e-14)


def test_switching_controller_sees_consistent_corner_states():
    seen = []

    def skyhook(t, s):  # two-state skyhook with a switchable inerter on relative acceleration
        seen.append((t, s.rel_disp.copy(), s.rel_acc.copy(), s.body_vel.copy()))
        c = np.where(s.body_vel * (s.body_vel - s.wheel_vel) > 0, 1500.0, 900.0)
        b = np.where(s.rel_disp * s.rel_acc >= 0, 0.0, 10.0)
        return c, b

    res = simulate_full_car(STUDY, step_road(0.05, [0], 501), duration=0.5, controller=skyhook)
    rel_acc = res.qdd[0, :, 3:] - res.qdd[0, :, :3] @ STUDY.geometry.T
    for j in (0, 1, 50, 300, 500):
        t, rel_disp, prev_acc, body_vel = seen[j]
        assert t == pytest.approx(res.t[j])
        np.testing.assert_allclose(rel_disp[0], res.deflection[0, j], atol=1e-15)
        np.testing.assert_allclose(body_vel[0], res.qd[0, j, :3] @ STUDY.geometry.T, atol=1e-15)
        np.testing.assert_allclose(prev_acc[0], rel_acc[j - 1] if j else 0.0, atol=1e-12)
    sky = res.qd[0, :, :3] @ STUDY.geometry.T
    law = np.where(sky * (sky - res.qd[0, :, 3:]) > 0, 1500.0, 900.0)
    np.testing.assert_array_equal(res.c[0], law)
    assert {0.0, 10.0} <= set(np.unique(res.b[0]))


def test_bad_simulation_inputs():
    with pytest.raises(InputError, match="shorter than the simulation"):
        simulate_full_car(STUDY, np.zeros((1000, 4)), duration=1.0)
    with pytest.raises(InputError, match=r"\(n_samples, 4\)"):
        simulate_full_car(STUDY, np.zeros((1001, 3)), duration=1.0)
    with pytest.raises(InputError, match="transpose"):
        simulate_full_car(STUDY, np.zeros((4, 1001)), duration=1.0)
    with pytest.raises(InputError, match="multiple of dt"):
        simulate_full_car(STUDY, None, duration=1.0005)
    with pytest.raises(InputError, match="non-negative damping"):
        simulate_full_car(STUDY, None, duration=0.01, controller=lambda t, s: (-1.0, 0.0))
    with pytest.raises(InputError, match="batch size"):
        simulate_full_car(STUDY, np.zeros((2, 11, 4)), duration=0.01, c=np.ones((3, 4)))


def test_full_car_rejects_non_physical_geometry():
    with pytest.raises(InputError, match="half_track"):
        FullCar.from_axles(
            m_s=1380,
            I_x=380,
            I_y=2444,
            I_z=1500,
            m_uf=40.5,
            m_ur=45.4,
            k_f=17000,
            k_r=22000,
            c_f=1500,
            c_r=1500,
            k_t=192000,
            half_track=0.0,
            l_f=1.25,
            l_r=1.51,
        )


# --- CLI (a throwaway group: the vehicle group is assembled on another branch) -------------
def _cli():
    import click

    from dihw.cli.vehicle_full import commands

    @click.group()
    def vehicle():
        pass

    for cmd in commands:
        vehicle.add_command(cmd)
    return vehicle


def _run(args):
    from click.testing import CliRunner

    return CliRunner().invoke(_cli(), args, catch_exceptions=False)


def test_cli_fullcar_json_and_files(tmp_path):
    import json

    car_file = str(DATA / "full_car_study.toml")
    res = _run(
        [
            "fullcar",
            car_file,
            "--wheels",
            "front",
            "--duration",
            "1",
            "--json",
            "--out",
            str(tmp_path),
        ]
    )
    assert res.exit_code == 0, res.output
    report = json.loads(res.output)
    api = simulate_full_car(STUDY, step_road(0.1, [0, 1], 1001), duration=1.0).summary()
    assert report["rms_heave_acceleration_m_s2"] == pytest.approx(
        api["rms_heave_acceleration_m_s2"], rel=1e-12
    )
    assert report["peak_roll_rad"] < 1e-15
    np.testing.assert_allclose(
        report["modal_frequencies_Hz"], STUDY.modal_frequencies()[0], rtol=1e-6
    )
    header = (tmp_path / "fullcar.csv").read_text().splitlines()[0]
    assert "time_s" in header and "tyre_load_FL_N" in header
    assert (tmp_path / "fullcar.png").stat().st_size > 1000


def test_cli_handling_and_errors(tmp_path):
    import json

    car_file = str(DATA / "full_car_study.toml")
    res = _run(
        [
            "handling",
            car_file,
            "--steer-deg",
            "0.5",
            "--duration",
            "1",
            "--dt",
            "0.002",
            "--t-start",
            "0.1",
            "--json",
        ]
    )
    assert res.exit_code == 0, res.output
    report = json.loads(res.output)
    assert report["final_speed_m_s"] == pytest.approx(20.0)
    assert report["understeer_gradient_rad_per_m_s2"] > 0
    assert 0 < report["final_yaw_rate_rad_s"] < 1.05 * report["linear_steady_yaw_rate_rad_s"]
    assert 0.05 < report["response_time_s"] < 0.5
    with pytest.raises(InputError, match="speed"):
        _run(["handling", car_file, "--speed", "0", "--duration", "0.01"])
    with pytest.raises(InputError, match="file"):
        _run(["fullcar", str(tmp_path / "missing.toml")])


def test_public_api_is_documented():
    import inspect

    from dihw.vehicle import full_car, handling
    from dihw.vehicle.handling import tyre

    for module in (full_car, handling, tyre):
        for name in module.__all__:
            obj = getattr(module, name)
            if inspect.isfunction(obj) or inspect.isclass(obj):
                assert inspect.getdoc(obj), f"{module.__name__}.{name} has no docstring"

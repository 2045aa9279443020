"""Fit helpers against exact data: the thin-sheet curve T = T_p·2Ωw/(Ω² + w²)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from dihw.eddy.fit import (
    linear_fit,
    linear_velocity_range,
    peak,
    strut_curve,
    translational_damping,
    two_region_fit,
    write_strut_csv,
)
from dihw.errors import InputError
from dihw.flywheel.transmission import BallScrew, RackPinion

TP, W = 0.8, 137.0  # peak torque N·m at the peak speed w rad/s (off the sample grid)


def thin_sheet(omega):
    return TP * 2 * omega * W / (omega**2 + W**2)


def test_linear_fit_slope_and_r2_match_the_continuous_closed_form():
    h = 100.0
    s = np.linspace(0, h, 40001)
    fit = linear_fit(s, thin_sheet(s), max_speed=h)
    # least squares over a dense uniform grid → ∫ΩT dΩ / ∫Ω² dΩ
    c = 6 * TP * W * (h - W * math.atan(h / W)) / h**3
    assert fit.c == pytest.approx(c, rel=1e-4)
    int_t = TP * W * math.log(1 + h**2 / W**2)
    int_t2 = 4 * TP**2 * W**2 * (math.atan(h / W) / (2 * W) - h / (2 * (h**2 + W**2)))
    ss_res = int_t2 - c**2 * h**3 / 3
    ss_tot = int_t2 - int_t**2 / h
    assert fit.r2 == pytest.approx(1 - ss_res / ss_tot, abs=1e-4)
    assert fit.r2 < 1.0
    # and the low-speed limit of the slope is 2 T_p / w
    low = linear_fit(s, thin_sheet(s), max_speed=1.0)
    assert low.c == pytest.approx(2 * TP / W, rel=1e-4)


def test_linear_fit_of_a_line_is_exact_and_empty_range_is_an_error():
    s = np.linspace(0, 300, 31)
    fit = linear_fit(s, 0.0464 * s)
    assert fit.c == pytest.approx(0.0464, rel=1e-14) and fit.r2 == pytest.approx(1.0)
    assert fit.n == 11  # 0, 10, ..., 100 rad/s
    with pytest.raises(InputError, match=r"max_speed = -1\.0: the fit range holds no"):
        linear_fit(s, s, max_speed=-1.0)
    with pytest.raises(InputError, match="needs one torque per speed"):
        linear_fit(s, s[:-1])


def test_peak_of_a_sampled_thin_sheet_curve():
    s = np.linspace(0, 300, 31)  # 10 rad/s steps: w = 137 falls between samples
    tp, wp = peak(s, thin_sheet(s))
    assert tp == pytest.approx(TP, rel=2e-3)
    assert wp == pytest.approx(W, rel=0.01)
    fine = np.linspace(0, 300, 3001)
    tp, wp = peak(fine, thin_sheet(fine))
    assert tp == pytest.approx(TP, rel=1e-8) and wp == pytest.approx(W, rel=1e-4)
    # a curve still rising at the last speed reports that end point
    assert peak(s[:5], thin_sheet(s[:5])) == (pytest.approx(thin_sheet(40.0)), 40.0)


def test_two_region_fit_recovers_a_hinged_line_exactly():
    s = np.linspace(0, 100, 21)
    t = np.where(s <= 50, 0.01 * s, 0.5 + 0.004 * (s - 50))
    fit = two_region_fit(s, t)
    assert (fit.c1, fit.c2) == (pytest.approx(0.01, rel=1e-12), pytest.approx(0.004, rel=1e-10))
    assert fit.r2 == pytest.approx(1.0) and fit.break_speed == 50.0
    with pytest.raises(InputError, match="break_speed = 120"):
        two_region_fit(s, t, break_speed=120)


def test_transmission_conversions_reproduce_the_study():
    # the study's c_trans: (2π/0.002)² · 0.0232 = 228 975 N·s/m; (2/0.02)² · 0.0464 = 464
    assert translational_damping(0.0232, BallScrew(0.002)) == pytest.approx(228975, rel=1e-4)
    assert translational_damping(0.0464, RackPinion(0.02)) == pytest.approx(464.0)
    assert linear_velocity_range(100.0, RackPinion(0.02)) == (0.0, pytest.approx(1.0))
    v_max = linear_velocity_range(100.0, BallScrew(0.002))[1]
    assert v_max == pytest.approx(0.002 * 100 / (2 * math.pi))
    # the study says this range "maps to only 0.1 m/s": with its own r = L/(2π) it is
    # 0.0318 m/s (0.1 m/s would be 100 rad/s × L/2); the toolkit must not copy that
    assert v_max == pytest.approx(0.0318, rel=1e-3) and v_max < 0.1 / 3


def test_strut_curve_and_csv(tmp_path):
    s = np.linspace(0, 300, 31)
    t = thin_sheet(s)
    v, f = strut_curve(s, t, RackPinion(0.02))
    assert v == pytest.approx(s / 100) and f == pytest.approx(100 * t)
    # power balance F v = T Ω
    assert f * v == pytest.approx(t * s)
    path = tmp_path / "strut.csv"
    write_strut_csv(path, s, t, RackPinion(0.02))
    lines = path.read_text().splitlines()
    assert lines[0] == "velocity_m_s,force_N" and len(lines) == 32
    assert [float(x) for x in lines[-1].split(",")] == pytest.approx([3.0, 100 * thin_sheet(300)])

"""dihw.blas_threads: BLAS on one thread around the solves whose spinning workers slowed
the next kernel (the LQR gains here; the roads' and the FEM's limits are the same call)."""

from __future__ import annotations

import numpy as np
from threadpoolctl import threadpool_info

from dihw.blas_threads import one_blas_thread


def _blas_threads() -> list[int]:
    return [lib["num_threads"] for lib in threadpool_info() if lib["user_api"] == "blas"]


def test_one_blas_thread_limits_inside_and_restores_after():
    before = _blas_threads()
    assert before  # numpy's BLAS is loaded
    with one_blas_thread():
        assert _blas_threads() == [1] * len(before)
    assert _blas_threads() == before


def test_lqr_gains_are_solved_on_one_blas_thread(monkeypatch):
    from dihw.vehicle.quarter_car import lqr
    from dihw.vehicle.quarter_car.model import QuarterCar

    seen = []
    solve = lqr.solve_continuous_are

    def spy(*args, **kwargs):
        seen.append(_blas_threads())
        return solve(*args, **kwargs)

    monkeypatch.setattr(lqr, "solve_continuous_are", spy)
    gains = lqr.lqr_gains(QuarterCar(b=[0.0, 10.0]))
    assert len(seen) == 2 and all(set(t) == {1} for t in seen)
    assert gains.shape == (2, 4) and np.all(np.isfinite(gains))

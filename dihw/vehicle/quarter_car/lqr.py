"""Linear-optimal (LQR) suspension force from weights on ride, travel, grip and force.

Plant: the linear quarter car (:func:`dihw.vehicle.quarter_car.linear.linear_model`,
parallel layout) with an actuator force u between wheel and body (+u on the
body, −u on the wheel), state x = [z_s − z_g, z_u − z_g, ż_s, ż_u]. The cost
E[q_acc z̈_s² + q_defl (z_u − z_s)² + q_tyre (z_u − z_g)² + r u²] has a
cross term because z̈_s depends on u; the gain K (u = −K x) comes from the
continuous algebraic Riccati equation with that cross term.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import solve_continuous_are

from dihw.blas_threads import one_blas_thread
from dihw.errors import InputError
from dihw.vehicle.quarter_car.linear import linear_model
from dihw.vehicle.quarter_car.model import QuarterCar

__all__ = ["lqr_gains"]


def lqr_gains(
    car: QuarterCar,
    *,
    q_acc: float = 1.0,
    q_defl: float = 1e4,
    q_tyre: float = 1e5,
    r: float = 1e-6,
) -> np.ndarray:
    """State-feedback gains K, shape (n_designs, 4), for u = −K x (N per m, N per m/s).

    Parameters
    ----------
    car : QuarterCar
        Parallel layout (optional inerter b); no branch or gear.
    q_acc : float
        Weight on body acceleration², (m/s²)⁻².
    q_defl : float
        Weight on suspension deflection², m⁻².
    q_tyre : float
        Weight on tyre deflection², m⁻².
    r : float
        Weight on actuator force², N⁻² (> 0).
    """
    if car.branch is not None or car.gear is not None:
        raise InputError("layout", "branch/gear", "LQR gains are derived for the parallel layout")
    for name, value in (("q_acc", q_acc), ("q_defl", q_defl), ("q_tyre", q_tyre)):
        if not (np.isfinite(value) and value >= 0):
            raise InputError(f"controller.{name}", value, "must be a non-negative weight")
    if not (np.isfinite(r) and r > 0):
        raise InputError("controller.r", r, "must be a positive weight")
    lin = linear_model(car)
    with one_blas_thread():  # a threaded solve's spinning workers slowed the next kernel 2x
        return _gains(car, lin, q_acc, q_defl, q_tyre, r)


def _gains(car: QuarterCar, lin, q_acc: float, q_defl: float, q_tyre: float, r: float):
    """Each design's K (N/m, N/m, N·s/m, N·s/m) from its Riccati equation (lqr_gains)."""
    gains = np.empty((car.size, 4))
    m_s, m_u, b = car.broadcast("m_s"), car.broadcast("m_u"), car.broadcast("b")
    for i in range(car.size):
        a = lin.a[i]
        mass = np.array([[m_s[i] + b[i], -b[i]], [-b[i], m_u[i] + b[i]]])
        bu = np.zeros(4)
        bu[2:] = np.linalg.solve(mass, [1.0, -1.0])
        c_out = np.array([a[2], [-1.0, 1.0, 0, 0], [0, 1.0, 0, 0]])
        d_out = np.array([bu[2], 0.0, 0.0])
        w = np.diag([q_acc, q_defl, q_tyre])
        q = c_out.T @ w @ c_out
        n_cross = (c_out.T @ w @ d_out)[:, None]
        rr = np.array([[d_out @ w @ d_out + r]])
        p = solve_continuous_are(a, bu[:, None], q, rr, s=n_cross)
        gains[i] = np.linalg.solve(rr, bu[None, :] @ p + n_cross.T)[0]
    return gains

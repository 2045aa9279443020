"""Quarter-car parameters and the suspension layouts built from springs, dampers and inerters.

Every field is a float or a 1-D array (one entry per design of a batch);
arrays broadcast against each other, so one object describes one car or a
batch of many. Conventions (the source study's): z_s body and z_u wheel
displacement, positive up, measured from static equilibrium; the relative
displacement z_r = z_u − z_s (positive in compression). The suspension force
on the body is F = k z_r + c ż_r + b z̈_r; the tyre force on the wheel is
k_t (z_g − z_u).
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields, replace
from typing import Any

import numpy as np

from dihw.errors import InputError

__all__ = [
    "GearMechanism",
    "QuarterCar",
    "SeriesBranch",
    "as_batch",
    "check_gear_ratio",
    "critical_stiffness",
    "inertial_node_inverse",
    "node_coefficients",
    "ride_optimal_damping",
]


def as_batch(
    value: Any, name: str, *, positive: bool = False, allow_zero: bool = True
) -> np.ndarray:
    """Check a scalar or 1-D array of finite numbers and return it as a 1-D float array.

    Parameters
    ----------
    value : float or array_like
        The parameter.
    name : str
        Field name used in the error message.
    positive : bool
        Require values > 0 (or >= 0 when ``allow_zero``).
    allow_zero : bool
        With ``positive``, accept zero.

    Raises
    ------
    InputError
        For non-numbers, non-finite values, more than one dimension or a sign violation.
    """
    if isinstance(value, bool):
        raise InputError(name, value, "expected a number, not a boolean")
    try:
        arr = np.atleast_1d(np.asarray(value, dtype=float))
    except (TypeError, ValueError):
        raise InputError(name, value, "expected a number or an array of numbers") from None
    if arr.ndim != 1 or arr.size == 0:
        raise InputError(name, value, "expected a scalar or a non-empty 1-D array")
    if not np.all(np.isfinite(arr)):
        raise InputError(name, value, "must be finite")
    if positive:
        bad = arr < 0 if allow_zero else arr <= 0
        if np.any(bad):
            first = float(arr[np.argmax(bad)])
            word = "non-negative" if allow_zero else "positive"
            raise InputError(name, first, f"must be {word}")
    return arr


@dataclass(frozen=True)
class SeriesBranch:
    """A two-group series network in parallel with the main spring.

    Group 1 (k1, c1, b1 in parallel) joins the wheel to an internal node;
    group 2 (k2, c2, b2 in parallel) joins that node to the body. Examples:
    a damper in series with an inerter is ``SeriesBranch(c1=c, b2=b)``; a
    spring in series with an inerter ``SeriesBranch(k1=k2, b2=b)``; a
    damper-inerter pair in series with a spring ``SeriesBranch(c1=c, b1=b, k2=k)``.
    The node is massless: if b1 + b2 > 0 it is a second-order node, else
    (c1 + c2 > 0) a first-order one. A node with springs only is rejected
    (use one equivalent spring instead). Units N/m, N·s/m, kg.
    """

    k1: Any = 0.0
    c1: Any = 0.0
    b1: Any = 0.0
    k2: Any = 0.0
    c2: Any = 0.0
    b2: Any = 0.0

    def __post_init__(self) -> None:
        for f in fields(self):
            object.__setattr__(
                self, f.name, as_batch(getattr(self, f.name), f"branch.{f.name}", positive=True)
            )
        inert = self.b1 + self.b2
        if np.any(inert > 0) and np.any(inert == 0):
            raise InputError(
                "branch.b1 + branch.b2",
                inert.tolist(),
                "must be zero for every design of a batch or positive for every one",
            )
        if np.any(inert == 0) and np.any(self.c1 + self.c2 == 0):
            raise InputError(
                "branch",
                "springs only",
                "an internal node joined by springs alone is one equivalent spring; "
                "give c1, c2, b1 or b2",
            )
        empty1 = (self.k1 + self.c1 + self.b1) == 0
        if np.any(empty1) or np.any((self.k2 + self.c2 + self.b2) == 0):
            raise InputError(
                "branch", "empty group", "each group needs a spring, damper or inerter"
            )

    @property
    def inertial(self) -> bool:
        """True when the internal node has inertance (two states), False for one state."""
        return bool(np.all(self.b1 + self.b2 > 0))


GEAR_RATIO_REASON = "must differ from 1 (ρ = k_gr/(k_gr − 1) is infinite at 1)"


def check_gear_ratio(k_gr: Any) -> float | None:
    """The first gear ratio (dimensionless) within 1e-12 of 1, where ρ is infinite, or None.

    Parameters
    ----------
    k_gr : float or array_like
        Gear ratio(s), dimensionless; any value but 1 is valid (negative = a reversing stage).
    """
    arr = np.atleast_1d(np.asarray(k_gr, dtype=float))
    bad = np.abs(arr - 1.0) <= 1e-12
    return float(arr[np.argmax(bad)]) if np.any(bad) else None


@dataclass(frozen=True)
class GearMechanism:
    """Gear (rack) mechanism between wheel, carried gear mass and body.

    Model (documented choice; the study gives only its outline): the spring
    and damper act between the wheel and a gear mass m_gr whose displacement
    is z_m = ρ z_s + (1 − ρ) z_u with ρ = k_gr/(k_gr − 1). The spring then
    deflects ρ (z_s − z_u), the force reaching the body is scaled by ρ², and
    the gear mass adds m_gr w wᵀ (w = [ρ, 1 − ρ]) to the mass matrix: its
    inertia term. Any k_gr ≠ 1 (dimensionless): k_gr > 1 gives ρ > 1 (the
    strut travels further than the wheel), a negative ratio is a reversing
    stage with 0 < ρ < 1 (the study's gear-layout table uses k_gr = −2 and
    −16); m_gr >= 0 kg.
    """

    k_gr: Any = 2.0
    m_gr: Any = 0.0

    def __post_init__(self) -> None:
        k_gr = as_batch(self.k_gr, "gear.k_gr")
        at_one = check_gear_ratio(k_gr)
        if at_one is not None:
            raise InputError("gear.k_gr", at_one, GEAR_RATIO_REASON)
        object.__setattr__(self, "k_gr", k_gr)
        object.__setattr__(self, "m_gr", as_batch(self.m_gr, "gear.m_gr", positive=True))

    @staticmethod
    def rho(k_gr: Any) -> np.ndarray:
        """Kinematic ratio ρ = k_gr/(k_gr − 1) of strut deflection to wheel-body travel."""
        k_gr = np.asarray(k_gr, dtype=float)
        return k_gr / (k_gr - 1.0)


@dataclass(frozen=True)
class QuarterCar:
    """Quarter car: sprung mass, unsprung mass, suspension and tyre.

    Parameters
    ----------
    m_s, m_u : float or array
        Sprung and unsprung mass, kg (> 0).
    k : float or array
        Main suspension spring, N/m (>= 0).
    c : float or array
        Passive damping, N·s/m (>= 0); the default setting of controllers.
    k_t : float or array
        Tyre vertical stiffness, N/m (> 0).
    b : float or array
        Parallel inertance, kg (>= 0).
    branch : SeriesBranch, optional
        Extra series network in parallel with the spring.
    gear : GearMechanism, optional
        Gear-mechanism layout (scales the spring and damper, adds m_gr).
    damper_curve : ForceVelocityTable, optional
        Non-linear damper replacing the linear ``c`` (passive only).
    """

    m_s: Any = 317.5
    m_u: Any = 45.4
    k: Any = 22000.0
    c: Any = 1500.0
    k_t: Any = 192000.0
    b: Any = 0.0
    branch: SeriesBranch | None = None
    gear: GearMechanism | None = None
    damper_curve: Any = field(default=None)

    def __post_init__(self) -> None:
        for name in ("m_s", "m_u", "k_t"):
            object.__setattr__(
                self, name, as_batch(getattr(self, name), name, positive=True, allow_zero=False)
            )
        for name in ("k", "c", "b"):
            object.__setattr__(self, name, as_batch(getattr(self, name), name, positive=True))
        sizes = {v.size for v in self._arrays().values() if v.size > 1}
        if len(sizes) > 1:
            raise InputError("batch", sorted(sizes), "parameter arrays must share one length")

    def _arrays(self) -> dict[str, np.ndarray]:
        out = {n: getattr(self, n) for n in ("m_s", "m_u", "k", "c", "k_t", "b")}
        if self.branch is not None:
            out |= {f"branch.{f.name}": getattr(self.branch, f.name) for f in fields(self.branch)}
        if self.gear is not None:
            out |= {"gear.k_gr": self.gear.k_gr, "gear.m_gr": self.gear.m_gr}
        return out

    @property
    def size(self) -> int:
        """Number of designs in the batch."""
        return max(v.size for v in self._arrays().values())

    def broadcast(self, name: str) -> np.ndarray:
        """Parameter ``name`` (``"k"``, ``"branch.c1"``, ...) as an array of length :attr:`size`."""
        return np.broadcast_to(self._arrays()[name], (self.size,)).astype(float)

    def expanded(self, size: int) -> QuarterCar:
        """This car repeated to a batch of ``size`` designs (a batch must already match)."""
        if size == self.size:
            return self
        if self.size != 1:
            raise InputError("batch", [self.size, size], "car and controller batch sizes differ")
        rep = {n: np.full(size, getattr(self, n)[0]) for n in ("m_s", "m_u", "k", "c", "k_t", "b")}
        return replace(self, **rep)

    def with_(self, **changes: Any) -> QuarterCar:
        """A copy with some fields replaced (validated again)."""
        return replace(self, **changes)


def critical_stiffness(m_s: float, m_u: float, k_t: float) -> float:
    """Suspension stiffness k_t m_s (m_s + 2 m_u) / (2 (m_s + m_u)²), N/m.

    Below it, a small parallel inertance raises the RMS dynamic tyre load
    under white-noise road velocity; above it, lowers it.
    """
    return k_t * m_s * (m_s + 2.0 * m_u) / (2.0 * (m_s + m_u) ** 2)


def ride_optimal_damping(k: float, m_s: float, m_u: float, k_t: float) -> float:
    """Damping k √((m_s + m_u)/k_t), N·s/m, minimising RMS body acceleration.

    Valid for b = 0 under white-noise road velocity.
    """
    return k * np.sqrt((m_s + m_u) / k_t)


def node_coefficients(k1: Any, c1: Any, k2: Any, c2: Any) -> tuple[tuple, tuple]:
    """Coefficients of a first-order series node's rate ẏ and of the branch's force on the
    body k2 (y − z_s) + c2 (ẏ − ż_s) (N) on (z_u, z_s, ż_u, ż_s, y).

    The node's balance k1 (z_u − y) + c1 (ż_u − ẏ) = k2 (y − z_s) + c2 (ẏ − ż_s) solved
    for ẏ with p = 1/(c1 + c2), expanded (each coefficient formed without cancellation
    against another term): ẏ = p k1 z_u + p k2 z_s + p c1 ż_u + p c2 ż_s − p (k1 + k2) y,
    and the force c2 p k1 z_u − k2 c1 p z_s + c2 p c1 ż_u − c2 c1 p ż_s + p (k2 c1 − c2 k1) y.

    Parameters
    ----------
    k1, c1, k2, c2 : float or ndarray
        The branch's stiffnesses (N/m) and damping (N·s/m), c1 + c2 > 0.

    Returns
    -------
    tuple, tuple
        The five coefficients of ẏ (1/s, 1/s, -, -, 1/s) and of the force (N/m, N/m,
        N·s/m, N·s/m, N/m), in that order of the state.
    """
    p = 1.0 / (c1 + c2)
    c2p = c2 * p
    rate = (p * k1, p * k2, p * c1, p * c2, p * (k1 + k2))
    force = (c2p * k1, -(k2 * c1) * p, c2p * c1, -(c2 * c1) * p, p * (k2 * c1 - c2 * k1))
    return rate, force


def inertial_node_inverse(m11: Any, m12: Any, m22: Any, b1: Any, b2: Any) -> tuple:
    """The inverse of an inertial series node's 3×3 mass matrix, by its cofactors.

    The matrix on (z_s, z_u, y) is [[m11 + b2, m12, −b2], [m12, m22 + b1, −b1],
    [−b2, −b1, b1 + b2]] (m11, m12, m22 the 2×2 car's, the gear's included), symmetric
    positive definite; one inverse serves every stage of a step. An explicit inverse
    loses accuracy as the matrix's condition number grows (b1 + b2 far below the car's
    masses): tests/test_vehicle_exact.py holds it to LAPACK's inverse at b1 + b2 = 0.01 kg.

    Parameters
    ----------
    m11, m12, m22 : float or ndarray
        The car's mass matrix entries, kg.
    b1, b2 : float or ndarray
        The branch's inertances, kg (b1 + b2 > 0).

    Returns
    -------
    tuple
        Its six entries (1/kg): (0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2).
    """
    a00, a01, a02 = m11 + b2, m12, -b2
    a11, a12, a22 = m22 + b1, -b1, b1 + b2
    c00 = a11 * a22 - a12 * a12
    c01 = a02 * a12 - a01 * a22
    c02 = a01 * a12 - a02 * a11
    det = a00 * c00 + a01 * c01 + a02 * c02
    return (
        c00 / det,
        c01 / det,
        c02 / det,
        (a00 * a22 - a02 * a02) / det,
        (a01 * a02 - a00 * a12) / det,
        (a00 * a11 - a01 * a01) / det,
    )

"""Boundary conditions, motion and Maxwell-stress bands (small frozen specs)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from dihw.errors import InputError

__all__ = ["Dirichlet", "OpenCircle", "Rotation", "StressBand", "Translation"]


@dataclass(frozen=True)
class Dirichlet:
    """A_z fixed on a named boundary: a constant (Wb/m) or a function value(x, y)."""

    boundary: str
    value: float | Callable = 0.0


@dataclass(frozen=True)
class OpenCircle:
    """Far field on a circular boundary of radius ``radius`` (m) centred at the origin.

    Imposes the exact condition dA'/dr + A'/r = 0 for the dipole (n = 1)
    harmonic of the reaction field A' = A - A0, where A0 = B_x y - B_y x is an
    applied uniform field (T). Exact when the reaction field outside the circle
    is a pure 2-pole field (a conductor in a uniform field, a 2-pole machine);
    for n-pole fields the error of harmonic n falls like (r_source/R)^(2n).
    ``applied_field`` is (B_x, B_y) in T (complex phasors allowed), 0 for none.
    """

    boundary: str
    radius: float
    applied_field: tuple[complex, complex] = (0.0, 0.0)

    def __post_init__(self) -> None:
        if not self.radius > 0:
            raise InputError("open_circle.radius", self.radius, "must be > 0 m")


@dataclass(frozen=True)
class Translation:
    """``regions`` moving along unit vector ``direction``; speed (m/s) is given per solve."""

    regions: tuple[str, ...]
    direction: tuple[float, float] = (1.0, 0.0)

    def velocity(self, x, y):
        """Velocity per unit speed at points (x, y): (u_x, u_y)."""
        return self.direction[0] + 0 * x, self.direction[1] + 0 * y


@dataclass(frozen=True)
class Rotation:
    """Regions rotating about z through ``center`` (m); speed (rad/s) is given per solve.

    Valid in Eulerian form only for regions that are bodies of revolution about
    the centre (discs, annuli), as in any Eulerian motion model.
    """

    regions: tuple[str, ...]
    center: tuple[float, float] = (0.0, 0.0)

    def velocity(self, x, y):
        """Velocity per unit angular speed at (x, y): (-(y - y_c), x - x_c), m/s per rad/s."""
        return -(y - self.center[1]), x - self.center[0]


@dataclass(frozen=True)
class StressBand:
    """Air band over which the Maxwell stress tensor is averaged (Arkkio-style).

    The weight g is 1 on the body side and 0 on the far side and varies
    linearly across the band: in y (``axis='y'``) from ``g1_at`` to ``g0_at``,
    or in radius (``axis='r'``, centre at the origin). The band regions must be
    air (mu_r = 1, sigma = 0) and must separate the body from every other source.
    """

    regions: tuple[str, ...]
    g1_at: float
    g0_at: float
    axis: str = "y"

    def __post_init__(self) -> None:
        if self.axis not in ("y", "r"):
            raise InputError("stress_band.axis", self.axis, "must be 'y' or 'r'")
        if self.g1_at == self.g0_at:
            raise InputError("stress_band.g0_at", self.g0_at, "must differ from g1_at")

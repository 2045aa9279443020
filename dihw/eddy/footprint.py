"""Footprints of magnets and coil cores on the disc plane (polar geometry).

A footprint is the shape a pole face projects on the disc: an annular
sector, a circle, or a complete ring. Each knows its area, whether points lie
inside it, the angle it covers at a radius, and quadrature points over itself.
Angles in rad, lengths in m, the disc centre at the origin.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = [
    "CircleFootprint",
    "Footprint",
    "RingFootprint",
    "SectorFootprint",
    "covered_angle",
    "segment_angles",
]


def segment_angles(segments: int, start_angle: float = 0.0) -> np.ndarray:
    """Centre angles, rad, of ``segments`` footprints spaced evenly from ``start_angle``."""
    return start_angle + 2.0 * np.pi * np.arange(segments) / segments


def _gauss(n: int, a: float, b: float) -> tuple[np.ndarray, np.ndarray]:
    x, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * (b - a) * x + 0.5 * (b + a), 0.5 * (b - a) * w


def _wrap(angle: np.ndarray) -> np.ndarray:
    return (angle + np.pi) % (2.0 * np.pi) - np.pi


class Footprint:
    """Base class of footprint shapes."""

    r_min: float
    r_max: float

    @property
    def area(self) -> float:  # pragma: no cover - abstract
        raise NotImplementedError

    def contains(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:  # pragma: no cover
        raise NotImplementedError

    def angle_at(self, r: np.ndarray) -> np.ndarray:  # pragma: no cover - abstract
        """Angle, rad, this footprint covers on the circle of radius ``r`` (m)."""
        raise NotImplementedError

    def quadrature(self, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # pragma: no cover
        """Points ``x, y`` (m) and weights (m²) integrating smooth functions over the footprint."""
        raise NotImplementedError

    @property
    def centre_radius(self) -> float:
        """Radius, m, of the circle the unrolled section is taken on."""
        return 0.5 * (self.r_min + self.r_max)

    @property
    def section_length(self) -> float:
        """Length, m, of the footprint along the circle of radius :attr:`centre_radius`."""
        return float(self.angle_at(np.array([self.centre_radius]))[0]) * self.centre_radius


@dataclass(frozen=True)
class SectorFootprint(Footprint):
    """Annular sector r_inner ≤ r ≤ r_outer, |θ − angle| ≤ span/2 (m, rad)."""

    r_inner: float
    r_outer: float
    span: float
    angle: float = 0.0

    @property
    def r_min(self) -> float:
        return self.r_inner

    @property
    def r_max(self) -> float:
        return self.r_outer

    @property
    def area(self) -> float:
        return 0.5 * self.span * (self.r_outer**2 - self.r_inner**2)

    def contains(self, x, y):
        r = np.hypot(x, y)
        dtheta = _wrap(np.arctan2(y, x) - self.angle)
        return (r >= self.r_inner) & (r <= self.r_outer) & (np.abs(dtheta) <= 0.5 * self.span)

    def angle_at(self, r):
        r = np.asarray(r, dtype=float)
        return np.where((r >= self.r_inner) & (r <= self.r_outer), self.span, 0.0)

    def quadrature(self, n):
        rq, wr = _gauss(n, self.r_inner, self.r_outer)
        # as many points per length along the arc as across it
        nt = max(n, math.ceil(n * self.span * self.r_outer / (self.r_outer - self.r_inner)))
        tq, wt = _gauss(nt, self.angle - 0.5 * self.span, self.angle + 0.5 * self.span)
        R, T = np.meshgrid(rq, tq, indexing="ij")
        W = np.outer(wr * rq, wt)
        return (R * np.cos(T)).ravel(), (R * np.sin(T)).ravel(), W.ravel()


@dataclass(frozen=True)
class CircleFootprint(Footprint):
    """Disc of radius ``radius`` centred at (centre_radius, angle) in polar coordinates (m, rad)."""

    radius: float
    centre: float
    angle: float = 0.0

    @property
    def r_min(self) -> float:
        return self.centre - self.radius

    @property
    def r_max(self) -> float:
        return self.centre + self.radius

    @property
    def centre_radius(self) -> float:
        return self.centre

    @property
    def area(self) -> float:
        return math.pi * self.radius**2

    @property
    def xy(self) -> tuple[float, float]:
        """Cartesian centre, m."""
        return self.centre * math.cos(self.angle), self.centre * math.sin(self.angle)

    def contains(self, x, y):
        cx, cy = self.xy
        return (x - cx) ** 2 + (y - cy) ** 2 <= self.radius**2

    def angle_at(self, r):
        r = np.asarray(r, dtype=float)
        with np.errstate(divide="ignore", invalid="ignore"):
            c = (r**2 + self.centre**2 - self.radius**2) / (2.0 * r * self.centre)
        half = np.arccos(np.clip(np.nan_to_num(c, nan=2.0), -1.0, 1.0))
        return np.where((r > self.r_min) & (r < self.r_max), 2.0 * half, 0.0)

    def quadrature(self, n):
        rq, wr = _gauss(n, 0.0, self.radius)
        tq = 2.0 * np.pi * (np.arange(2 * n) + 0.5) / (2 * n)  # periodic: the midpoint rule
        wt = np.full(tq.size, 2.0 * np.pi / tq.size)
        R, T = np.meshgrid(rq, tq, indexing="ij")
        W = np.outer(wr * rq, wt)
        cx, cy = self.xy
        return (cx + R * np.cos(T)).ravel(), (cy + R * np.sin(T)).ravel(), W.ravel()


@dataclass(frozen=True)
class RingFootprint(Footprint):
    """Complete ring r_inner ≤ r ≤ r_outer (m): the 'complete coverage' magnet."""

    r_inner: float
    r_outer: float

    @property
    def r_min(self) -> float:
        return self.r_inner

    @property
    def r_max(self) -> float:
        return self.r_outer

    @property
    def area(self) -> float:
        return math.pi * (self.r_outer**2 - self.r_inner**2)

    def contains(self, x, y):
        r = np.hypot(x, y)
        return (r >= self.r_inner) & (r <= self.r_outer)

    def angle_at(self, r):
        r = np.asarray(r, dtype=float)
        return np.where((r >= self.r_inner) & (r <= self.r_outer), 2.0 * np.pi, 0.0)

    def quadrature(self, n):
        rq, wr = _gauss(n, self.r_inner, self.r_outer)
        nt = max(2 * n, math.ceil(n * 2 * np.pi * self.r_outer / (self.r_outer - self.r_inner)))
        tq = 2.0 * np.pi * (np.arange(nt) + 0.5) / nt  # periodic: the midpoint rule
        R, T = np.meshgrid(rq, tq, indexing="ij")
        W = np.outer(wr * rq, np.full(nt, 2.0 * np.pi / nt))
        return (R * np.cos(T)).ravel(), (R * np.sin(T)).ravel(), W.ravel()


def covered_angle(footprints: tuple[Footprint, ...], r: np.ndarray) -> np.ndarray:
    """Total angle, rad, that non-overlapping ``footprints`` cover at radii ``r`` (m)."""
    r = np.asarray(r, dtype=float)
    return sum((fp.angle_at(r) for fp in footprints), np.zeros_like(r))

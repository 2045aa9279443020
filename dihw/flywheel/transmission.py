"""Transmissions of a flywheel inerter: one idea, a ratio r in rad/m.

r is the flywheel rotation per metre of strut travel. Through it a flywheel
of inertia J looks like an inertance b = r² J, a rotary damper c_rot like a
translational damper r² c_rot, the flywheel spins at ω = r v, and a torque T
on the flywheel is a force F = r T at the strut (power balance F v = T ω).
All methods broadcast over numpy arrays.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from dihw.errors import InputError

__all__ = ["BallScrew", "GearTrain", "Hydraulic", "RackPinion", "Transmission"]


def _positive(name: str, value: float) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise InputError(name, value, "must be a finite number")
    if value <= 0:
        raise InputError(name, value, "must be positive")
    return float(value)


class Transmission:
    """Base class: subclasses define :attr:`ratio` (rad/m)."""

    @property
    def ratio(self) -> float:  # pragma: no cover - abstract
        raise NotImplementedError

    @property
    def mechanism(self) -> str:
        """Short name of the mechanism (``"ball_screw"``, ...)."""
        raise NotImplementedError  # pragma: no cover

    def inertance(self, inertia: Any) -> Any:
        """Inertance b = r² J, kg, of a flywheel of inertia ``J`` (kg·m²)."""
        return self.ratio**2 * np.asarray(inertia, dtype=float)

    def damping(self, c_rot: Any) -> Any:
        """Translational damping r² c_rot, N·s/m, of a rotary damper ``c_rot`` (N·m·s/rad)."""
        return self.ratio**2 * np.asarray(c_rot, dtype=float)

    def flywheel_speed(self, strut_velocity: Any) -> Any:
        """Flywheel angular speed ω = r v, rad/s, at strut velocity ``v`` (m/s)."""
        return self.ratio * np.asarray(strut_velocity, dtype=float)

    def strut_velocity(self, flywheel_speed: Any) -> Any:
        """Strut velocity v = ω / r, m/s, at flywheel speed ``ω`` (rad/s)."""
        return np.asarray(flywheel_speed, dtype=float) / self.ratio

    def force_from_torque(self, torque: Any) -> Any:
        """Strut force F = r T, N, from a flywheel torque ``T`` (N·m)."""
        return self.ratio * np.asarray(torque, dtype=float)

    def torque_from_force(self, force: Any) -> Any:
        """Flywheel torque T = F / r, N·m, from a strut force ``F`` (N)."""
        return np.asarray(force, dtype=float) / self.ratio

    def with_gears(self, *stage_ratios: float) -> GearTrain:
        """This transmission followed by gear stages (each flywheel speed / input speed)."""
        return GearTrain(self, tuple(float(s) for s in stage_ratios))


@dataclass(frozen=True)
class BallScrew(Transmission):
    """Ball screw of lead ``lead`` (m of travel per revolution): r = 2π / lead."""

    lead: float

    def __post_init__(self) -> None:
        _positive("lead", self.lead)

    @property
    def ratio(self) -> float:
        return 2.0 * math.pi / self.lead

    @property
    def mechanism(self) -> str:
        return "ball_screw"


@dataclass(frozen=True)
class RackPinion(Transmission):
    """Rack and pinion of pitch diameter ``pinion_diameter`` (m): r = 2 / d_p."""

    pinion_diameter: float

    def __post_init__(self) -> None:
        _positive("pinion_diameter", self.pinion_diameter)

    @property
    def ratio(self) -> float:
        return 2.0 / self.pinion_diameter

    @property
    def mechanism(self) -> str:
        return "rack_pinion"


@dataclass(frozen=True)
class Hydraulic(Transmission):
    """Hydraulic inerter: piston area A (m²) driving a motor of displacement D (m³/rad); r = A/D."""

    piston_area: float
    displacement_per_rad: float

    def __post_init__(self) -> None:
        _positive("piston_area", self.piston_area)
        _positive("displacement_per_rad", self.displacement_per_rad)

    @property
    def ratio(self) -> float:
        return self.piston_area / self.displacement_per_rad

    @property
    def mechanism(self) -> str:
        return "hydraulic"


@dataclass(frozen=True)
class GearTrain(Transmission):
    """A base transmission followed by gear stages that multiply its ratio.

    Each stage ratio is the output (flywheel-side) speed over the input speed,
    so a 3:1 step-up is ``3.0``.
    """

    base: Transmission
    stages: tuple[float, ...]

    def __post_init__(self) -> None:
        if not isinstance(self.base, Transmission):
            raise InputError("base", self.base, "must be a Transmission")
        for i, s in enumerate(self.stages):
            _positive(f"gear_stages[{i}]", s)

    @property
    def gear_ratio(self) -> float:
        """Product of the stage ratios, dimensionless."""
        return math.prod(self.stages)

    @property
    def ratio(self) -> float:
        return self.base.ratio * self.gear_ratio

    @property
    def mechanism(self) -> str:
        return self.base.mechanism

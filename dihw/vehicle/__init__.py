"""Vehicle models: quarter car with inerter layouts and controllers, roads, metrics,
exact linear answers and Pareto fronts.

Conventions that reproduce the source study's published step results
(source-study.md §5; checked in tests/test_vehicle_study_step.py):

* the 0.1 m road step is applied at t = 0, so z_g(0) = 0.1 m and the t = 0
  sample carries the full tyre load k_t·0.1;
* fixed-step Dormand–Prince 5 at 1 ms; metrics over 0–5 s from the 1 ms
  samples; RMS as the trapezoidal time average (the t = 0 and t = 5 s
  samples get half weight);
* controllers are sampled every step and hold their setting over it; laws
  that use the relative acceleration decide with the previous 1 ms sample's
  value (the algebraic-loop treatment), accelerations are recorded with the
  setting applied from that sample;
* transient figures interpolate between samples (linear for the 10/90 % and
  2 %-band crossings, a parabola at the peak); the 2 % band is relative to the
  step height.

Layout: :mod:`dihw.vehicle.quarter_car` (the model and schema, the engines
behind one interface — :func:`simulate_quarter_car` and
:func:`~dihw.vehicle.quarter_car.simulate.simulate_cases` with
``engine="auto" | "compiled" | "reference"`` — the exact linear answers, design
files, sweeps and the Pareto problem), :mod:`dihw.vehicle.full_car`,
:mod:`dihw.vehicle.handling`, and the shared ``roads``, ``controllers``,
``metrics`` (the metric registry), ``step_metrics`` (the one step-figure
implementation, its conventions as options), ``damper_curve``, ``dp5`` and
``plots``.

The full-car and handling models live in their own sub-packages. They run the
quarter-car control laws on each corner
(:func:`~dihw.vehicle.full_car.control.corner_controller`) and drive over the
roads of :mod:`~dihw.vehicle.roads` as two tracks with the rear wheels delayed
by wheelbase/speed (:class:`~dihw.vehicle.full_car.roads.TrackRoad`), with
table dampers at any corner added to its c
(:mod:`~dihw.vehicle.full_car.curves`, the quarter car's
:class:`~dihw.vehicle.damper_curve.ForceVelocityTable`); their
per-wheel arrays put the wheels last, (..., 4), and
:func:`~dihw.vehicle.full_car.roads.wheels_last` is the one conversion from
:func:`~dihw.vehicle.roads.wheel_inputs`' (4, ...).
:func:`load_full_car` (exported here and from ``dihw.vehicle.full_car``) reads
a design file's ``[full_car]`` table into the
:class:`~dihw.vehicle.full_car.model.FullCar` those simulators take.
"""

import importlib
from typing import Any

from dihw.vehicle.controllers import CONTROLLERS, make_controller
from dihw.vehicle.damper_curve import ForceVelocityTable, read_force_velocity_csv
from dihw.vehicle.metrics import response_metrics, rms, step_metrics
from dihw.vehicle.quarter_car.linear import stationary_rms, step_response, transfer_function
from dihw.vehicle.quarter_car.model import (
    GearMechanism,
    QuarterCar,
    SeriesBranch,
    critical_stiffness,
    ride_optimal_damping,
)
from dihw.vehicle.quarter_car.simulate import simulate_quarter_car
from dihw.vehicle.roads import (
    BumpRoad,
    FilteredNoiseRoad,
    PotholeRoad,
    SinusoidSumRoad,
    StepRoad,
    iso8608_road,
    track_pair,
    wheel_inputs,
)

#: Public names imported on first use: the file readers pull in the full car and the
#: pydantic schemas (~0.3 s of imports, ``python -X importtime``), which a simulation
#: does not need (issue 14's first call in a new process).
_ON_FIRST_USE = {
    "load_full_car": "dihw.vehicle.full_car.file",
    "load_vehicle_design": "dihw.vehicle.quarter_car.design_file",
}


def __getattr__(name: str) -> Any:
    if name in _ON_FIRST_USE:
        value = getattr(importlib.import_module(_ON_FIRST_USE[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))


__all__ = [
    "CONTROLLERS",
    "BumpRoad",
    "FilteredNoiseRoad",
    "ForceVelocityTable",
    "GearMechanism",
    "PotholeRoad",
    "QuarterCar",
    "SeriesBranch",
    "SinusoidSumRoad",
    "StepRoad",
    "critical_stiffness",
    "iso8608_road",
    "load_full_car",
    "load_vehicle_design",
    "make_controller",
    "read_force_velocity_csv",
    "response_metrics",
    "ride_optimal_damping",
    "rms",
    "simulate_quarter_car",
    "stationary_rms",
    "step_metrics",
    "step_response",
    "track_pair",
    "transfer_function",
    "wheel_inputs",
]

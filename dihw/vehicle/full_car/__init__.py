"""Seven-degree-of-freedom full-car ride model with per-corner inerters and controllers.

The model lives in small modules; this one gathers their public names:

* :mod:`dihw.vehicle.full_car.model`: :class:`FullCar` (parameters, geometry,
  mass/damping/stiffness matrices, statics, modes), :data:`CORNERS`, :data:`GRAVITY`;
* :mod:`dihw.vehicle.full_car.file`: the ``[full_car]`` design-file table;
* :mod:`dihw.vehicle.full_car.simulate`: :func:`simulate_full_car`, the per-corner
  controller hook (:class:`CornerState`) and :class:`FullCarResult`; the ride metrics
  alone, without histories (:func:`simulate_full_car_metrics`, :class:`FullCarMetrics`);
* :mod:`dihw.vehicle.full_car.roads`: road inputs (:class:`TrackRoad`,
  :func:`track_road`, :func:`road_input`, :func:`road_function`), wheels on the
  last axis;
* :mod:`dihw.vehicle.full_car.control`: quarter-car control laws on each
  corner (:func:`corner_controller`);
* :mod:`dihw.vehicle.full_car.curves`: table (non-linear) dampers at the
  corners (:func:`corner_curves`, :class:`CornerCurves`), added to c by
  ``simulate_full_car(..., damper_curve=...)``;
* :mod:`dihw.vehicle.full_car.linear`: exact linear answers
  (:func:`state_space`, :class:`LinearFullCar`).

``dp5_step`` is :func:`dihw.vehicle.dp5.dp5_step`, the package's one
Dormand–Prince step, ``dp5_step(rhs(stage, x), x, h)``.
"""

from dihw.vehicle.dp5 import dp5_step
from dihw.vehicle.full_car.control import CornerControl, corner_controller, corner_quarter_cars
from dihw.vehicle.full_car.curves import CornerCurves, corner_curves
from dihw.vehicle.full_car.file import full_car_from_mapping, load_full_car
from dihw.vehicle.full_car.linear import LinearFullCar, state_space
from dihw.vehicle.full_car.model import CORNERS, GRAVITY, FullCar, corner_geometry
from dihw.vehicle.full_car.roads import TrackRoad, road_function, road_input, track_road
from dihw.vehicle.full_car.simulate import (
    CornerHook,
    CornerState,
    FullCarMetrics,
    FullCarResult,
    simulate_full_car,
    simulate_full_car_metrics,
)

__all__ = [
    "CORNERS",
    "GRAVITY",
    "CornerControl",
    "CornerCurves",
    "CornerHook",
    "CornerState",
    "FullCar",
    "FullCarMetrics",
    "FullCarResult",
    "LinearFullCar",
    "TrackRoad",
    "corner_controller",
    "corner_curves",
    "corner_geometry",
    "corner_quarter_cars",
    "dp5_step",
    "full_car_from_mapping",
    "load_full_car",
    "road_function",
    "road_input",
    "simulate_full_car",
    "simulate_full_car_metrics",
    "state_space",
    "track_road",
]

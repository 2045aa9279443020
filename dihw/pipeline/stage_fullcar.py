"""Full car (7-DOF ride), when the project asks: the device at every corner, linearised.

The full-car model takes constant (or switched) per-corner c and b, so the
device enters it linearised: b = r² J and c = c_trans (plus the car's own
damper when ``car.damper = "parallel"``) at all four corners, against the
car file as it is. Roads: the project's step under both tracks, and two
independent ISO tracks (left, right) of the project's class and seed; rear
wheels follow the front ones with the wheelbase delay.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from dihw.pipeline.project import Project
from dihw.vehicle.full_car import load_full_car, simulate_full_car
from dihw.vehicle.roads import StepRoad, iso8608_road, track_pair, wheel_inputs

__all__ = ["run_full_car"]


def _rms(x: np.ndarray) -> np.ndarray:
    return np.sqrt(np.mean(x**2, axis=1))


def run_full_car(project: Project, upstream: dict[str, dict]) -> list[dict[str, Any]]:
    """Rows (road, variant, RMS heave/pitch/roll acceleration, mean RMS tyre load and
    deflection over the corners, changes against the reference), SI units.

    Parameters
    ----------
    project : Project
        The validated project.
    upstream : dict
        Results of the earlier stages by stage name (JSON, SI units).
    """
    car = load_full_car(project.full_car_path)
    b = upstream["flywheel"]["inertance"]
    extra = car.c if project.car.damper == "parallel" else np.zeros(4)
    c = np.stack([car.c, upstream["eddy"]["c_trans"] + extra])
    bb = np.stack([car.b, np.full(4, b)])
    opt = project.options
    t = np.arange(round(opt.duration / opt.dt) + 1) * opt.dt
    roads = {}
    speed = project.roads.random.speed if project.roads.random else 20.0
    if project.roads.step is not None:
        step = StepRoad(height=project.roads.step.height)
        roads["step"] = (step, step)
    r = project.roads.random
    if r is not None:
        roads["random"] = track_pair(lambda s: iso8608_road(
            r.road_class, convention=r.convention, seed=s), 0.0, seed=r.seed)
    rows = []
    for name, (left, right) in roads.items():
        z = wheel_inputs(left, right, t, speed, car.l_f + car.l_r).T
        res = simulate_full_car(car, z, opt.duration, opt.dt, c=c, b=bb)
        values = {"rms_heave_acceleration": _rms(res.qdd[:, :, 0]),
                  "rms_roll_acceleration": _rms(res.qdd[:, :, 1]),
                  "rms_pitch_acceleration": _rms(res.qdd[:, :, 2]),
                  "rms_tyre_load": _rms(res.tyre_load).mean(axis=1),
                  "rms_deflection": _rms(res.deflection).mean(axis=1)}
        for i, variant in enumerate(("reference", "linear")):
            row = {"road": name, "variant": variant} | {k: float(v[i])
                                                        for k, v in values.items()}
            for k, v in values.items():
                row[f"change_{k}_pct"] = float(100.0 * (v[i] - v[0]) / v[0])
            rows.append(row)
    return rows

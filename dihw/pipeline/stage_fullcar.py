"""Full car (7-DOF ride), when the project asks: the device at every corner.

Variants, each on every road, against the car file as it is:

* ``reference``: the car file's c and b;
* ``linear``: the device linearised at all four corners, b = r² J and
  c = c_trans (plus the car's own damper when ``car.damper = "parallel"``);
* ``nonlinear``: the eddy stage's real strut force–velocity table (mirrored as
  an odd function, linear beyond its ends) at all four corners, added to the
  car's damper when ``car.damper = "parallel"`` (alone for ``"replace"``), with
  the inerter b: the quarter car's ``nonlinear`` variant on every corner.

Roads: the project's step under both tracks, and two independent ISO tracks
(left, right) of the project's class and seed; rear wheels follow the front
ones with the wheelbase delay. The three variants on both roads run as one batch, for its
ride metrics alone (:func:`~dihw.vehicle.full_car.simulate_full_car_metrics`: no histories).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from dihw.pipeline.project import Project
from dihw.pipeline.stage_vehicle import curve_range_check, flywheel_speed_check, stand_in_upstream
from dihw.vehicle.damper_curve import ForceVelocityTable
from dihw.vehicle.full_car import load_full_car, simulate_full_car_metrics
from dihw.vehicle.road_schema import build_road
from dihw.vehicle.roads import track_pair, wheel_inputs

__all__ = [
    "STAGE",
    "VARIANTS",
    "FullCarStage",
    "full_car_checks",
    "full_car_inputs",
    "full_car_rows",
    "run_full_car",
    "warm_up_full_car",
]

#: The full-car variants, in the order of the rows on each road.
VARIANTS = ("reference", "linear", "nonlinear")


def full_car_inputs(project: Project) -> dict[str, Any]:
    """JSON inputs: the full-car file (content and bytes), how the device joins the car's
    dampers, the roads and the options (the device comes by the upstream stages' keys).

    Parameters
    ----------
    project : Project
        The validated project.
    """
    return {
        "damper": project.raw["car"]["damper"],
        "full_car": project.raw["car"]["full_car"],
        "files": {"full_car": project.files.get("full_car")},
        "roads": project.raw["roads"],
        "options": project.raw["options"],
    }


def full_car_rows(
    project: Project, upstream: dict[str, dict], duration: float | None = None
) -> list[dict[str, Any]]:
    """Rows (road, variant, RMS heave/pitch/roll acceleration, mean RMS tyre load and
    deflection over the corners, largest strut speed over the corners, changes against
    the reference), SI units.

    Parameters
    ----------
    project : Project
        The validated project.
    upstream : dict
        Results of the earlier stages by stage name (JSON, SI units).
    duration : float, optional
        Simulated time, s (default the project's ``options.duration``).
    """
    car = load_full_car(project.full_car_path)
    b = upstream["flywheel"]["inertance"]
    eddy = upstream["eddy"]
    extra = car.c if project.car.damper == "parallel" else np.zeros(4)
    c = np.stack([car.c, eddy["c_trans"] + extra, extra])
    bb = np.stack([car.b, np.full(4, b), np.full(4, b)])
    table = ForceVelocityTable(np.asarray(eddy["velocity_m_s"]), np.asarray(eddy["force_N"]))
    curves = [[None] * 4, [None] * 4, [table] * 4]
    opt = project.options
    duration = opt.duration if duration is None else duration
    t = np.arange(round(duration / opt.dt) + 1) * opt.dt
    speeds = project.roads.speeds()
    roads = {}
    if project.roads.step is not None:
        step = build_road(project.roads.step)
        roads["step"] = (step, step)
    r = project.roads.random
    if r is not None:
        roads["random"] = track_pair(
            lambda s: build_road(r.model_copy(update={"seed": s})), 0.0, seed=r.seed
        )
    # every variant on every road as one batch (a road per member)
    heights = [
        wheel_inputs(left, right, t, speeds[name], car.l_f + car.l_r).T
        for name, (left, right) in roads.items()
    ]
    z = np.stack([h for h in heights for _ in VARIANTS])
    n_roads = len(roads)
    res = simulate_full_car_metrics(
        car,
        z,
        duration,
        opt.dt,
        c=np.tile(c, (n_roads, 1)),
        b=np.tile(bb, (n_roads, 1)),
        damper_curve=curves * n_roads,
    )
    strut_speed = res.max_strut_speed
    values = {
        "rms_heave_acceleration": res.rms_heave_acceleration,
        "rms_roll_acceleration": res.rms_roll_acceleration,
        "rms_pitch_acceleration": res.rms_pitch_acceleration,
        "rms_tyre_load": res.rms_tyre_load.mean(axis=1),
        "rms_deflection": res.rms_deflection.mean(axis=1),
    }
    rows = []
    for j, name in enumerate(roads):
        first = j * len(VARIANTS)
        for i, variant in enumerate(VARIANTS, start=first):
            row = {"road": name, "variant": variant} | {k: float(v[i]) for k, v in values.items()}
            row["max_strut_speed"] = float(strut_speed[i])
            for k, v in values.items():
                # undefined against a zero reference (roll on a symmetric step)
                ref = v[first]
                row[f"change_{k}_pct"] = float(100.0 * (v[i] - ref) / ref) if ref else None
            rows.append(row)
    return rows


def run_full_car(project: Project, upstream: dict[str, dict], out_dir: Path) -> dict[str, Any]:
    """Compute the full-car stage into ``out_dir``: the rows of :func:`full_car_rows`
    (also as ``full_car_metrics.csv``), the largest strut speed and the ranges to check it
    against.

    Parameters
    ----------
    project : Project
        The validated project.
    upstream : dict
        The flywheel and eddy stages' results (JSON, SI units).
    out_dir : Path
        The stage's cache entry folder, where its files are written.
    """
    import pandas as pd

    rows = full_car_rows(project, upstream)
    pd.DataFrame(rows).to_csv(out_dir / "full_car_metrics.csv", index=False)
    return {
        "rows": rows,
        "max_strut_speed": max(r["max_strut_speed"] for r in rows if r["variant"] != "reference"),
        "curve_top_m_s": float(upstream["eddy"]["velocity_m_s"][-1]),
        "ratio": upstream["flywheel"]["ratio"],
    }


def warm_up_full_car(project: Project, upstream: frozenset[str]) -> None:
    """Compile what :func:`run_full_car` will compile: its rows for two steps, the device's
    numbers stood in (:func:`dihw.pipeline.stage_vehicle.stand_in_upstream`); nothing is
    written.

    Parameters
    ----------
    project : Project
        The validated project.
    upstream : frozenset of str
        The upstream stages whose results the run will see.
    """
    full_car_rows(project, stand_in_upstream(upstream), duration=2 * project.options.dt)


def full_car_checks(project: Project, res: dict[str, Any]) -> list[dict[str, Any]]:
    """The full car's strut speeds against the damper curve's range and the flywheel limit.

    Parameters
    ----------
    project : Project
        The validated project.
    res : dict
        The stage's JSON result.
    """
    used, top = res["max_strut_speed"], res["curve_top_m_s"]
    return [
        curve_range_check(used, top, "over the four corners", " (full car)"),
        *flywheel_speed_check(project, used * res["ratio"], " (full car)"),
    ]


class FullCarStage:
    """Stage 5 (:class:`~dihw.pipeline.stage.Stage`), with ``car.full_car``: the 7-DOF ride."""

    name = "full_car"
    needs: tuple[str, ...] = ("flywheel", "eddy")

    def applies(self, project: Project) -> bool:
        """Projects naming a ``car.full_car`` file."""
        return project.full_car_path is not None

    inputs = staticmethod(full_car_inputs)
    run = staticmethod(run_full_car)
    checks = staticmethod(full_car_checks)
    warm_up = staticmethod(warm_up_full_car)

    def plots(self, result: dict[str, Any], out_dir: Path) -> dict[str, str]:
        """None: the report tabulates the rows."""
        return {}


#: The stage object :data:`dihw.pipeline.run.STAGES` lists.
STAGE = FullCarStage()

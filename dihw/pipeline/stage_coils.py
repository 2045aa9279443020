"""Stage 3 (designs with coils): coil current → damping, one torque–speed curve per current.

Each listed current replaces the design's coil current; the curve, fit and
c_trans come from :func:`dihw.pipeline.stage_eddy.curve_result`. The damping
range the coils really give, [min c_trans, max c_trans] over the currents, is
what the semi-active (two-state skyhook) car of the vehicle stage may use. The
map is written as ``coil_map.csv`` and drawn in ``coil_map.png``.

A wound coil (``[design.coils.winding]``, issue 12) adds

* the coil table: :func:`dihw.eddy.coil.design.coil_report` at the design current
  (what ``dihw eddy coil`` prints: winding, R, L, L/R, loss, temperature, driver limits);
* the lag penalty: the vehicle stage's two-state skyhook commanding a coil current
  through the coil's own driver (L(i) = dΨ/di from the cores' B–H flux linkage at
  standstill at the listed currents, :func:`dihw.eddy.coil.design.flux_linkage_curve`;
  hot R; the driver's voltage and current limits, :mod:`dihw.vehicle.coil_driver`;
  run on the compiled engine) against the same law switching the damping
  instantly, on every road of the project: RMS body acceleration and tyre load
  penalties (%) and the electrical energy per km. The car, roads and options then
  enter this stage's cache key.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from dihw.eddy.design import parse_design
from dihw.io.atomic import write_figure
from dihw.pipeline.project import Project
from dihw.pipeline.stage_eddy import curve_result, eddy_inputs
from dihw.pipeline.stage_flywheel import sized_design
from dihw.plotting import new_figure

__all__ = [
    "STAGE",
    "CoilsStage",
    "coil_table",
    "coils_inputs",
    "currents_tabulate_map",
    "is_wound",
    "lag_penalty",
    "run_coils",
    "write_map_csv",
]


def is_wound(project: Project) -> bool:
    """True when the project's coil design has a ``[design.coils.winding]`` table."""
    c = project.design.coils
    return c is not None and c.winding is not None


def coils_inputs(project: Project) -> dict[str, Any]:
    """JSON inputs: the design's magnets and coils, the ``[coils]`` and ``[eddy]`` settings and
    the bundled material tables (the flywheel comes from the flywheel stage's key); for a
    wound coil also the car, roads and options of its lag penalty and the wire table.

    Parameters
    ----------
    project : Project
        The validated project.
    """
    out = eddy_inputs(project) | {"coils_section": project.raw["coils"]}
    if is_wound(project):
        from dihw.pipeline.stage import bundled_table_digests
        from dihw.pipeline.stage_vehicle import vehicle_inputs

        out |= {
            "lag_penalty": vehicle_inputs(project),
            "coil_tables": bundled_table_digests("wires.toml", "bh_curves.toml"),
        }
    return out


def _plot(per: list[dict[str, Any]], path: Path) -> None:
    fig, (a1, a2) = new_figure((10, 4), ncols=2)
    for p in per:
        a1.plot(p["velocity_m_s"], p["force_N"], "o-", ms=3, label=f"{p['current_A']:g} A")
    a1.set_xlabel("strut velocity [m/s]")
    a1.set_ylabel("damper force [N]")
    a1.legend(fontsize=8, title="coil current")
    a2.plot([p["current_A"] for p in per], [p["c_trans"] for p in per], "o-")
    a2.set_xlabel("coil current [A]")
    a2.set_ylabel("strut damping c_trans [N·s/m]")
    for ax in (a1, a2):
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    write_figure(fig, path, dpi=100)


def write_map_csv(per: list[dict[str, Any]], path: Path) -> Path:
    """The current → damping map as CSV (units in the header).

    Parameters
    ----------
    per : list of dict
        The stage's per-current rows.
    path : Path
        The CSV file.
    """
    import pandas as pd

    from dihw.io.atomic import write_text

    frame = pd.DataFrame(
        {
            "current_A": [p["current_A"] for p in per],
            "c_rot_N_m_s_rad": [p["c_rot"] for p in per],
            "c_trans_N_s_m": [p["c_trans"] for p in per],
            "c_rot_low_speed_N_m_s_rad": [p["c_rot_low_speed"] for p in per],
            "c_trans_low_speed_N_s_m": [p["c_trans_low_speed"] for p in per],
        }
    )
    return write_text(path, frame.to_csv(index=False))


def coil_table(design, mesh: str) -> dict[str, Any]:
    """What ``dihw eddy coil`` reports for the wound ``design`` (JSON, units in the keys),
    with the limits it was checked against.

    Parameters
    ----------
    design : EddyDesign
        A design with ``[coils.winding]``.
    mesh : str
        Section mesh level.
    """
    import warnings

    from dihw.eddy.coil.design import coil_report, parse_winding

    with warnings.catch_warnings():
        # near-limit figures are listed in the report's notes, not warned here
        warnings.simplefilter("ignore")
        rep = coil_report(design, mesh=mesh)
    spec = parse_winding(design)
    return rep.to_dict() | {
        "thermal_resistance_K_per_W": spec.thermal_resistance,
        "ambient_temperature_C": spec.ambient_temperature,
        "current_density_max_A_per_mm2": spec.current_density_max * 1e-6,
        "temperature_max_C": spec.temperature_max,
        "driver_voltage_V": spec.driver_voltage,
        "driver_current_A": spec.driver_current,
    }


def _rms(y) -> float:
    return float(np.sqrt(np.mean(np.asarray(y, dtype=float) ** 2)))


def lag_penalty(
    project: Project, upstream: dict[str, dict], per: list[dict[str, Any]], table: dict
) -> dict[str, Any]:
    """The coil-driven two-state skyhook against the same law switching instantly.

    The car, law and damping range are the vehicle stage's skyhook variant (the coils'
    c_trans over the currents, plus the car's damper when ``car.damper = "parallel"``);
    the coil current is a state, L(i) di/dt = u − R i with the driver's voltage and current
    limits (current loop as fast as the voltage allows) and L(i) the incremental inductance
    dΨ/di of the table's B–H flux linkage (``flux_linkage_Wb`` at ``flux_linkage_currents_A``,
    linear between the currents), and the damping is the map c(i) (PCHIP through the listed
    currents).

    Parameters
    ----------
    project : Project
        The validated project (car, roads, options).
    upstream : dict
        Earlier stages' results (the flywheel's inertance).
    per : list of dict
        This stage's per-current rows.
    table : dict
        :func:`coil_table` with the flux linkage Ψ(i) (Wb) at the listed currents, the hot
        resistance and the driver limits.

    Returns
    -------
    dict
        ``rows`` (road, RMS body acceleration m/s² and dynamic tyre load N instant and
        coil-driven, penalties %, electrical energy J and Wh/km), L(i) (H at the listed
        currents), L(0)/R s and the driver.
    """
    import math

    from dihw.pipeline.stage_vehicle import build_roads
    from dihw.vehicle.coil_driver import (
        CoilControlled,
        CoilDriver,
        CurrentDampingMap,
        InductanceTable,
    )
    from dihw.vehicle.controllers import Hybrid
    from dihw.vehicle.quarter_car.model import QuarterCar
    from dihw.vehicle.quarter_car.simulate import simulate_quarter_car

    base = project.vehicle.car
    extra = float(base.c[0]) if project.car.damper == "parallel" else 0.0
    cur = [p["current_A"] for p in per]
    cmap = CurrentDampingMap(tuple(cur), tuple(extra + p["c_trans"] for p in per))
    lo, hi = cmap.c_min, cmap.c_max
    params = {n: float(getattr(base, n)[0]) for n in ("m_s", "m_u", "k", "k_t")}
    car = QuarterCar(**params, c=hi, b=upstream["flywheel"]["inertance"])
    law = Hybrid(c_min=lo, c_max=hi, c_sky=hi, name="skyhook")
    l_of_i = InductanceTable.from_flux_linkage(
        table["flux_linkage_currents_A"], table["flux_linkage_Wb"]
    )
    inductance = float(l_of_i(0.0))
    resistance = table["resistance_hot_ohm"]
    opt = project.options
    rows = []
    for road_name, (road, speed) in build_roads(project).items():
        ref = simulate_quarter_car(
            car, road, controller=law, speed=speed, duration=opt.duration, dt=opt.dt
        )
        driver = CoilDriver(
            l_of_i,
            resistance,
            voltage_limit=table["driver_voltage_V"],
            bandwidth=math.inf,
            current_limit=max(cur),
        )
        coil = CoilControlled(law=law, driver=driver, damping_map=cmap, dt=opt.dt)
        r = simulate_quarter_car(
            car, road, controller=coil, speed=speed, duration=opt.duration, dt=opt.dt
        )
        a0, a1 = _rms(ref.a_s[:, 0]), _rms(r.a_s[:, 0])
        f0, f1 = _rms(ref.tyre_load[:, 0]), _rms(r.tyre_load[:, 0])
        energy = float(coil.record["energy"][0])
        rows.append(
            {
                "road": road_name,
                "rms_acceleration_instant": a0,
                "rms_acceleration_coil": a1,
                "penalty_rms_acceleration_pct": 100.0 * (a1 / a0 - 1.0),
                "rms_tyre_load_instant": f0,
                "rms_tyre_load_coil": f1,
                "penalty_rms_tyre_load_pct": 100.0 * (f1 / f0 - 1.0),
                "energy_J": energy,
                "energy_Wh_per_km": energy / 3600.0 / (speed * opt.duration / 1000.0),
            }
        )
    return {
        "rows": rows,
        "time_constant_s": inductance / resistance,
        "inductance_H": inductance,
        "inductance_model": "L(i) = dΨ/di of the B–H flux linkage at standstill (2-D section "
        "× depth), linear between the listed currents",
        "inductance_currents_A": list(table["flux_linkage_currents_A"]),
        "inductance_of_current_H": [float(x) for x in l_of_i(table["flux_linkage_currents_A"])],
        "resistance_ohm": resistance,
        "voltage_limit_V": table["driver_voltage_V"],
        "current_limit_A": max(cur),
        "c_min": lo,
        "c_max": hi,
    }


def run_coils(project: Project, upstream: dict[str, dict], out_dir: Path) -> dict[str, Any]:
    """Compute the current → damping map into ``out_dir``; JSON result with ``c_min``/``c_max``,
    ``per_current`` (fit and low-speed c_rot N·m·s/rad, c_trans N·s/m per current) and, for a
    wound coil, ``coil_table`` (:func:`coil_table`) and ``lag_penalty`` (:func:`lag_penalty`).

    Parameters
    ----------
    project : Project
        The validated project.
    upstream : dict
        Results of the earlier stages by stage name (JSON, SI units).
    out_dir : Path
        The stage's cache entry folder, where its files are written.
    """
    base = sized_design(project, upstream["flywheel"]).model_dump(mode="json")
    e = project.eddy
    per = []
    for current in project.coils.currents:
        data = {**base, "coils": {**base["coils"], "current": float(current)}}
        design = parse_design(data, where=f"coil current {current:g} A")
        res = curve_result(
            design,
            max_strut_velocity=e.max_strut_velocity,
            points=e.points,
            mesh=project.coils.mesh,
            linear_max_speed=e.linear_max_speed,
            out_dir=out_dir / f"current_{current:g}A",
        )
        per.append(
            {
                "current_A": float(current),
                "c_rot": res["c_rot"],
                "r2": res["r2"],
                "c_trans": res["c_trans"],
                "velocity_m_s": res["velocity_m_s"],
                "force_N": res["force_N"],
                "peak_torque": res["peak_torque"],
                "peak_speed": res["peak_speed"],
                "c_rot_low_speed": res["c_rot_low_speed"],
                "c_trans_low_speed": res["ratio"] ** 2 * res["c_rot_low_speed"],
            }
        )
    _plot(per, out_dir / "coil_map.png")
    write_map_csv(per, out_dir / "coil_map.csv")
    c = np.array([p["c_trans"] for p in per])
    extra: dict[str, Any] = {}
    if is_wound(project):
        design = parse_design(base, where="design")
        extra["coil_table"] = coil_table(design, project.coils.mesh)
        if currents_tabulate_map(project):
            from dihw.eddy.coil.design import flux_linkage_curve

            cur = [p["current_A"] for p in per]
            psi = flux_linkage_curve(design, cur, project.coils.mesh)
            extra["coil_table"] |= {
                "flux_linkage_currents_A": cur,
                "flux_linkage_Wb": [float(x) for x in psi],
            }
            extra["lag_penalty"] = lag_penalty(project, upstream, per, extra["coil_table"])
        else:
            extra["lag_penalty_note"] = (
                "no lag penalty: the coil driver's map c(i) needs currents from 0 A, increasing"
            )
    return extra | {
        "per_current": per,
        "c_min": float(c.min()),
        "c_max": float(c.max()),
        "current_at_min": per[int(c.argmin())]["current_A"],
        "current_at_max": per[int(c.argmax())]["current_A"],
        "figure": "coil_map.png",
        "map_csv": "coil_map.csv",
        "checks": [
            {
                "name": "coil damping range",
                "passed": bool(c.max() > c.min()),
                "detail": f"c_trans {c.min():.4g}–{c.max():.4g} N·s/m over "
                f"{min(project.coils.currents):g}–"
                f"{max(project.coils.currents):g} A",
            }
        ],
    }


def currents_tabulate_map(project: Project) -> bool:
    """True when the listed currents can tabulate c(i) for the coil driver (from 0 A).

    Parameters
    ----------
    project : Project
        The resolved project; its ``[coils] currents`` (A) must start at 0 and increase.
    """
    cur = list(project.coils.currents)
    return cur[0] == 0 and bool(np.all(np.diff(cur) > 0))


class CoilsStage:
    """Stage 3 (:class:`~dihw.pipeline.stage.Stage`), designs with coils: current -> damping."""

    name = "coils"
    needs: tuple[str, ...] = ("flywheel",)
    #: its lag penalty runs the compiled quarter car, with no warm-up of its own, so no
    #: kernels are compiled ahead beside it (dihw.pipeline.compile_ahead)
    compiles_kernels = True

    def applies(self, project: Project) -> bool:
        """Designs with coils and a ``[coils]`` list of currents."""
        return project.has_coils

    inputs = staticmethod(coils_inputs)
    run = staticmethod(run_coils)

    def checks(self, project: Project, result: dict[str, Any]) -> list[dict[str, Any]]:
        """The damping range the currents span (judged when the map was computed)."""
        return list(result.get("checks", []))

    def plots(self, result: dict[str, Any], out_dir: Path) -> dict[str, str]:
        """The current -> damping map (drawn with the map itself)."""
        return {"map": result["figure"]}


#: The stage object :data:`dihw.pipeline.run.STAGES` lists.
STAGE = CoilsStage()

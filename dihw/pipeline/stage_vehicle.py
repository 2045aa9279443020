"""Stage 4: the quarter car with the damper-inerter, against the reference car.

Variants, each on every road of the project (fixed-step DP5, the study's
conventions):

* ``reference``: the car file as it is (its damper c, no inerter);
* ``linear``: inertance b = r² J and damping c_trans (plus the car's c when
  ``car.damper = "parallel"``) — also solved exactly (Lyapunov) on the ISO road;
* ``nonlinear``: the real force–velocity table of the eddy damper (mirrored
  as an odd function) with the inerter b;
* ``free_play`` / ``switching`` when ``[options]`` asks: the table damper with
  the free-play inerter (b on when |z_r| ≥ a) or the switchable-inerter law;
* ``skyhook`` with coils: two-state skyhook between the damping the coils
  really give at their lowest and highest current.

Reported: RMS body acceleration, dynamic tyre load and suspension deflection
and their changes against the reference; step transients; the largest strut
speed each variant reaches (checked against the curve's range and the linear range).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from dihw.io.atomic import write_figure
from dihw.pipeline.project import Project
from dihw.plotting import new_figure
from dihw.vehicle.controllers import FreePlayInerter, Hybrid, SwitchableInerter
from dihw.vehicle.damper_curve import ForceVelocityTable
from dihw.vehicle.metrics import response_metrics
from dihw.vehicle.quarter_car.linear import stationary_rms
from dihw.vehicle.quarter_car.model import QuarterCar
from dihw.vehicle.quarter_car.simulate import QuarterCarCase, simulate_cases
from dihw.vehicle.road_schema import build_road
from dihw.vehicle.roads import Road, StepRoad

__all__ = [
    "METRICS",
    "STAGE",
    "VehicleStage",
    "build_roads",
    "curve_range_check",
    "flywheel_speed_check",
    "plot_changes",
    "plot_step",
    "run_vehicle",
    "stand_in_upstream",
    "vehicle_checks",
    "vehicle_inputs",
    "warm_up_vehicle",
]

METRICS = ("rms_acceleration", "rms_tyre_load", "rms_deflection")


def vehicle_inputs(project: Project) -> dict[str, Any]:
    """JSON inputs: the car (its file's content and bytes), roads and options (the targets
    only enter the checks, evaluated on every run by :func:`vehicle_checks`; the upstream
    stages enter the key by their own keys).

    Parameters
    ----------
    project : Project
        The validated project.
    """
    car = project.raw["car"]
    return {
        "car": {"damper": car["damper"], "file": car["file"]},
        "files": {"car": project.files.get("car")},
        "roads": project.raw["roads"],
        "options": project.raw["options"],
    }


def build_roads(project: Project) -> dict[str, tuple[Road, float]]:
    """The project's roads by name, each with its forward speed (m/s)."""
    speeds = project.roads.speeds()
    duration = project.options.duration
    return {
        name: (build_road(spec, speed=speeds[name], duration=duration), speeds[name])
        for name, spec in (("step", project.roads.step), ("random", project.roads.random))
        if spec is not None
    }


def _car(base: QuarterCar, **kw: Any) -> QuarterCar:
    params = {n: float(getattr(base, n)[0]) for n in ("m_s", "m_u", "k", "c", "k_t", "b")}
    return QuarterCar(**(params | kw))


def _variants(project: Project, up: dict[str, dict]) -> dict[str, tuple[QuarterCar, Any]]:
    base = project.vehicle.car
    c_car = float(base.c[0])
    parallel = project.car.damper == "parallel"
    extra = c_car if parallel else 0.0
    b = up["flywheel"]["inertance"]
    eddy = up["eddy"]
    v = np.asarray(eddy["velocity_m_s"])
    f = np.asarray(eddy["force_N"]) + extra * v
    table = ForceVelocityTable(v, f)
    out: dict[str, tuple[QuarterCar, Any]] = {
        "reference": (_car(base, b=0.0), None),
        "linear": (_car(base, b=b, c=eddy["c_trans"] + extra), None),
        "nonlinear": (_car(base, b=b, damper_curve=table), None),
    }
    opt = project.options
    if opt.free_play is not None:
        out["free_play"] = (
            _car(base, b=b, damper_curve=table),
            FreePlayInerter(b_on=b, a=opt.free_play),
        )
    if opt.switching:
        out["switching"] = (_car(base, b=b, damper_curve=table), SwitchableInerter(b_on=b))
    if "coils" in up:
        lo, hi = up["coils"]["c_min"] + extra, up["coils"]["c_max"] + extra
        out["skyhook"] = (
            _car(base, b=b, c=hi),
            Hybrid(c_min=lo, c_max=hi, c_sky=hi, name="skyhook"),
        )
    return out


def plot_step(frames: dict[str, Any], path: Path) -> Path:
    """Body displacement, acceleration and tyre load after the road step, one line per variant.

    Parameters
    ----------
    frames : dict
        Variant name -> its step history (the ``step_<variant>.csv`` columns).
    path : Path
        The PNG file.
    """
    fig, axes = new_figure((8, 7), nrows=3, sharex=True)
    for name, f in frames.items():
        axes[0].plot(f["time_s"], f["z_s_m"], label=name)
        axes[1].plot(f["time_s"], f["a_s_m_s2"], label=name)
        axes[2].plot(f["time_s"], f["tyre_load_N"], label=name)
    axes[0].set_ylabel("body z_s [m]")
    axes[1].set_ylabel("body acceleration [m/s²]")
    axes[2].set_ylabel("dynamic tyre load [N]")
    axes[2].set_xlabel("time [s]")
    axes[0].legend(fontsize=8, ncol=3)
    for ax in axes:
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    return write_figure(fig, path, dpi=90)


def plot_changes(rows: list[dict[str, Any]], path: Path) -> Path:
    """Bar chart of the RMS changes of every variant against the reference, per road.

    Parameters
    ----------
    rows : list of dict
        The stage's rows (``change_<metric>_pct`` in %).
    path : Path
        The PNG file.
    """
    roads = list(dict.fromkeys(r["road"] for r in rows))  # the project's order
    fig, axes = new_figure((5 * len(roads), 4), ncols=len(roads), squeeze=False)
    labels = {
        "rms_acceleration": "body acc.",
        "rms_tyre_load": "tyre load",
        "rms_deflection": "deflection",
    }
    for ax, road in zip(axes[0], roads, strict=True):
        sel = [r for r in rows if r["road"] == road and r["variant"] != "reference"]
        x = np.arange(len(METRICS))
        w = 0.8 / max(len(sel), 1)
        for i, r in enumerate(sel):
            ax.bar(x + i * w, [r[f"change_{m}_pct"] for m in METRICS], w, label=r["variant"])
        ax.set_xticks(x + 0.4 - w / 2, [labels[m] for m in METRICS])
        ax.axhline(0, color="k", lw=0.8)
        ax.set_ylabel("change against the reference car [%]")
        ax.set_title(f"{road} road")
        ax.grid(True, axis="y", alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    return write_figure(fig, path, dpi=100)


def _cases(
    variants: dict[str, tuple[QuarterCar, Any]], roads: dict[str, tuple[Road, float]]
) -> list[QuarterCarCase]:
    # every variant on every road as one batch of the vehicle engine
    return [
        QuarterCarCase(car, road, controller, speed)
        for road, speed in roads.values()
        for car, controller in variants.values()
    ]


def stand_in_upstream(names: frozenset[str]) -> dict[str, dict]:
    """Stand-ins for the upstream results the vehicle stages' cases are built from (those
    of the stages ``names``): an inertance of 1 kg, a two-point force-velocity curve of
    1000 N·s/m and coils of 500-2000 N·s/m. They have the types of the real results under
    the keys the warm-ups read, so the stages build the same kinds of cases from them
    (what the engines compile for); their values are not used for anything else.
    """
    out: dict[str, dict] = {
        "flywheel": {"inertance": 1.0},
        "eddy": {"velocity_m_s": [0.0, 1.0], "force_N": [0.0, 1000.0], "c_trans": 1000.0},
        "coils": {"c_min": 500.0, "c_max": 2000.0},
    }
    return {k: v for k, v in out.items() if k in names}


def warm_up_vehicle(project: Project, upstream: frozenset[str]) -> None:
    """Compile what :func:`run_vehicle` will compile: the same batch of cases (every
    variant on every road) for two steps, the device's numbers stood in
    (:func:`stand_in_upstream`); nothing is written.

    Parameters
    ----------
    project : Project
        The validated project.
    upstream : frozenset of str
        The upstream stages whose results the run will see.
    """
    opt = project.options
    cases = _cases(_variants(project, stand_in_upstream(upstream)), build_roads(project))
    simulate_cases(cases, duration=2 * opt.dt, dt=opt.dt)


def run_vehicle(project: Project, upstream: dict[str, dict], out_dir: Path) -> dict[str, Any]:
    """Simulate every variant on every road; JSON result with rows, exact RMS and speeds.

    Parameters
    ----------
    project : Project
        The validated project.
    upstream : dict
        Results of the earlier stages by stage name (JSON, SI units).
    out_dir : Path
        The stage's cache entry folder, where its files are written.
    """
    variants = _variants(project, upstream)
    opt = project.options
    rows: list[dict[str, Any]] = []
    step_files: dict[str, str] = {}
    vmax: dict[str, float] = {}
    v_lin = upstream["eddy"]["linear_velocity_range"][1]
    p99_random: dict[str, float] = {}
    roads = build_roads(project)
    responses = iter(simulate_cases(_cases(variants, roads), duration=opt.duration, dt=opt.dt))
    for road_name, (road, _speed) in roads.items():
        step = road.height if isinstance(road, StepRoad) else None
        ref = None
        for name in variants:
            r = next(responses)
            m = response_metrics(r, window=(0.0, opt.duration), step_height=step)
            row = {"road": road_name, "variant": name} | {
                k: float(np.asarray(val)[0]) for k, val in m.items()
            }
            v_r = np.abs(r.v_u[:, 0] - r.v_s[:, 0])
            row["max_strut_speed"] = float(v_r.max())
            vmax[name] = max(vmax.get(name, 0.0), row["max_strut_speed"])
            if road_name == "random":
                p99_random[name] = float(np.percentile(v_r, 99))
            if name == "reference":
                ref = row
            for k in METRICS:
                row[f"change_{k}_pct"] = 100.0 * (row[k] - ref[k]) / ref[k]
            rows.append(row)
            if road_name == "step":
                step_files[name] = f"step_{name}.csv"
                r.to_frame(0).to_csv(out_dir / step_files[name], index=False)
    exact = {}
    if project.roads.random is not None:
        rr = project.roads.random
        for name in ("reference", "linear"):
            got = stationary_rms(
                variants[name][0],
                road_class=rr.road_class,
                convention=rr.convention,
                speed=project.roads.speeds()["random"],
            )
            exact[name] = {k: float(v[0]) for k, v in got.items()}
        ref_e = exact["reference"]
        exact["linear"] |= {
            f"change_{k}_pct": 100.0 * (exact["linear"][k] - ref_e[k]) / ref_e[k] for k in METRICS
        }
    import pandas as pd

    pd.DataFrame(rows).to_csv(out_dir / "vehicle_metrics.csv", index=False)
    return {
        "rows": rows,
        "exact": exact,
        "step_files": step_files,
        "variants": {
            k: {
                "b": float(c.b[0]),
                "c": float(c.c[0]),
                "table_damper": c.damper_curve is not None,
                "controller": "passive" if ctl is None else ctl.name,
            }
            for k, (c, ctl) in variants.items()
        },
        "max_strut_speed": vmax,
        "p99_random_strut_speed": p99_random,
        "curve_top_m_s": float(upstream["eddy"]["velocity_m_s"][-1]),
        "linear_top_m_s": v_lin,
        "ratio": upstream["flywheel"]["ratio"],
    }


def flywheel_speed_check(project: Project, omega: float, model: str = "") -> list[dict[str, Any]]:
    """The bearing-limit check of the peak flywheel speed ``omega`` (rad/s) a model reached
    (empty without ``targets.max_flywheel_speed``).

    Parameters
    ----------
    project : Project
        The validated project.
    omega : float
        Peak flywheel speed, rad/s.
    model : str
        Which simulation reached it, for the check's name (e.g. ``" (full car)"``).
    """
    lim = project.targets.max_flywheel_speed
    if lim is None:
        return []
    return [
        {
            "name": f"flywheel speed in the simulations{model}",
            "passed": omega <= lim,
            "detail": f"peak {omega:.4g} rad/s ({omega * 30 / math.pi:.4g} rpm) vs "
            f"limit {lim:.4g} rad/s",
        }
    ]


def curve_range_check(used: float, top: float, where: str, model: str = "") -> dict[str, Any]:
    """The check that the strut speeds a model reached stay on the damper curve's table.

    Parameters
    ----------
    used : float
        Largest strut speed reached, m/s.
    top : float
        Top of the force-velocity table, m/s (beyond it the table extrapolates linearly).
    where : str
        Where ``used`` was taken, for the detail (e.g. ``"in the simulations"``).
    model : str
        Which simulation reached it, for the check's name (e.g. ``" (full car)"``).
    """
    return {
        "name": f"speed range of the damper curve{model}",
        "passed": used <= top,
        "detail": f"largest strut speed {where} {used:.3g} m/s vs the curve's 0–{top:.3g} m/s "
        "(beyond it the table is extrapolated linearly)",
    }


def vehicle_checks(project: Project, res: dict[str, Any]) -> list[dict[str, Any]]:
    """Checks of a stage-4 result: the strut speeds reached against the curve's range, the
    flywheel speed limit and the fit's linear range.

    Parameters
    ----------
    project : Project
        The validated project.
    res : dict
        The stage's JSON result.
    """
    vmax, p99, v_lin = res["max_strut_speed"], res["p99_random_strut_speed"], res["linear_top_m_s"]
    curve_top = res["curve_top_m_s"]
    used = max(v for k, v in vmax.items() if k != "reference")
    out = [curve_range_check(used, curve_top, "in the simulations")]
    out += flywheel_speed_check(project, used * res["ratio"])
    if "nonlinear" in p99:
        out.append(
            {
                "name": "linear range on the random road",
                "passed": p99["nonlinear"] <= v_lin,
                "detail": f"99th percentile strut speed {p99['nonlinear']:.3g} m/s vs the "
                f"fit's linear range 0–{v_lin:.3g} m/s (the linearised model "
                "holds there)",
            }
        )
    return out


class VehicleStage:
    """Stage 4 (:class:`~dihw.pipeline.stage.Stage`): the quarter car with the device."""

    name = "vehicle"
    needs: tuple[str, ...] = ("flywheel", "eddy", "coils")

    def applies(self, project: Project) -> bool:
        """Every project has a car."""
        return True

    inputs = staticmethod(vehicle_inputs)
    run = staticmethod(run_vehicle)
    checks = staticmethod(vehicle_checks)
    warm_up = staticmethod(warm_up_vehicle)

    def plots(self, result: dict[str, Any], out_dir: Path) -> dict[str, str]:
        """The RMS changes (``rms_changes.png``) and the step response (``step_response.png``,
        from the step histories the run wrote)."""
        import pandas as pd

        figures = {}
        if result["step_files"]:
            frames = {k: pd.read_csv(out_dir / f) for k, f in result["step_files"].items()}
            plot_step(frames, out_dir / "step_response.png")
            figures["step"] = "step_response.png"
        plot_changes(result["rows"], out_dir / "rms_changes.png")
        figures["changes"] = "rms_changes.png"
        return figures


#: The stage object :data:`dihw.pipeline.run.STAGES` lists.
STAGE = VehicleStage()

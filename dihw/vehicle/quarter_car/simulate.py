"""Time simulation of a batch of quarter cars with any layout, element and controller.

The one engine interface: :func:`simulate_quarter_car` (one car batch) and
:func:`simulate_cases` (many cars, laws and roads in one call) take
``engine="auto"`` (the compiled engine :mod:`dihw.vehicle.quarter_car.compiled` for
every built-in law and layout, and for a built-in law commanding a coil through
:class:`~dihw.vehicle.coil_driver.CoilControlled`; the reference engine for a
user-defined controller), ``"compiled"`` or ``"reference"`` (the Python engine below, the
definition the compiled one is tested against). A coil's current-dependent inductance
runs on the compiled engine as a table
(:func:`~dihw.vehicle.coil_driver.tabulated_inductance`): an
:class:`~dihw.vehicle.coil_driver.InductanceTable` exactly, any other L(i) callable
sampled at :data:`~dihw.vehicle.coil_driver.INDUCTANCE_SAMPLES` currents over ± the
current limit, so it differs from the reference engine's direct calls by that
interpolation; wrap the callable in a table (or pass ``engine="reference"``) to compare.

State rows: z_s, z_u, ż_s, ż_u (m, m/s), then the series-branch node (y, and
ẏ for an inertial node). The controller is sampled once per step (see
:mod:`dihw.vehicle.controllers`); the road, the table damper and every
linear element are evaluated at every solver stage. Accelerations are
recorded at each sample with the setting held over the following step.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from dihw.errors import InputError, SolverError
from dihw.vehicle.coil_driver import CoilControlled
from dihw.vehicle.controllers import Controller, Passive, Sample, Setting
from dihw.vehicle.dp5 import dp5_step
from dihw.vehicle.quarter_car import compiled as compiled_engine
from dihw.vehicle.quarter_car.model import (
    GearMechanism,
    QuarterCar,
    inertial_node_inverse,
    node_coefficients,
)
from dihw.vehicle.quarter_car.time_grid import (
    grid_heights,
    stage_heights,
    step_count,
    window_weights,
)
from dihw.vehicle.roads import Road

__all__ = [
    "ENGINES",
    "QUARTER_CAR_SUMS",
    "CarArrays",
    "QuarterCarCase",
    "QuarterCarResponse",
    "case_metrics",
    "simulate_cases",
    "simulate_quarter_car",
    "suspension_derivative",
]

#: Engine names: "auto" picks "compiled" for every built-in law and layout, else "reference".
ENGINES = ("auto", "compiled", "reference")


@dataclass(frozen=True)
class CarArrays:
    """Car parameters broadcast to the batch, built once per simulation with
    :meth:`CarArrays.of` (masses kg, stiffnesses N/m, the gear, the series branch
    and the table damper): the input of :func:`suspension_derivative`."""

    m_s: np.ndarray
    m_u: np.ndarray
    k: np.ndarray
    k_t: np.ndarray
    m_gr: np.ndarray
    k_gr: np.ndarray | None
    branch: dict[str, np.ndarray] | None
    inertial_branch: bool
    curve: Any

    @classmethod
    def of(cls, car: QuarterCar) -> CarArrays:
        """The arrays of ``car``."""
        n = car.size
        branch = None
        if car.branch is not None:
            branch = {f: car.broadcast(f"branch.{f}") for f in ("k1", "c1", "b1", "k2", "c2", "b2")}
        gear = car.gear
        return cls(
            car.broadcast("m_s"),
            car.broadcast("m_u"),
            car.broadcast("k"),
            car.broadcast("k_t"),
            car.broadcast("gear.m_gr") if gear else np.zeros(n),
            car.broadcast("gear.k_gr") if gear else None,
            branch,
            bool(car.branch is not None and car.branch.inertial),
            car.damper_curve,
        )

    @property
    def n_states(self) -> int:
        """Number of states: 4, plus the series-branch node (1 or 2)."""
        if self.branch is None:
            return 4
        return 6 if self.inertial_branch else 5


def suspension_derivative(p: CarArrays, x: np.ndarray, z_g: np.ndarray, s: Setting) -> np.ndarray:
    """dx/dt of the batch at state ``x`` (rows as in the module doc), road ``z_g`` (m).

    Parameters
    ----------
    p : CarArrays
        The car's parameters broadcast to the batch, built once per simulation
        with ``CarArrays.of(car)`` (masses kg, stiffnesses N/m, the gear, the
        series branch and the table damper, if any).
    x : numpy.ndarray
        State, shape (n_states, n): z_s, z_u (m), ż_s, ż_u (m/s), then the
        branch node y (m) and, for an inertial node, ẏ (m/s).
    z_g : numpy.ndarray
        Road height under the wheel, m, shape (n,) (or broadcastable to it).
    s : Setting
        Element settings held over the step: damping c (N·s/m; unused when the
        car has a table damper), inertance b (kg), optional active force (N)
        and optional gear ratio k_gr (-).

    Returns
    -------
    numpy.ndarray
        dx/dt, the shape of ``x``: velocities (m/s) in the position rows and
        accelerations (m/s²) in the velocity rows (ẏ, m/s, in row 4 for a
        first-order node).
    """
    z_s, z_u, v_s, v_u = x[0], x[1], x[2], x[3]
    z_r = z_u - z_s
    v_r = v_u - v_s
    b = s.b
    if p.k_gr is None:
        rho = 1.0
    else:
        rho = GearMechanism.rho(s.k_gr if s.k_gr is not None else p.k_gr)
    if p.curve is None:
        damper = rho * rho * s.c * v_r
    else:
        damper = rho * p.curve(rho * v_r)
    # the spring and active force first, then the damper (whose table lookup takes longest
    # in the compiled engine, which repeats these operations in this order)
    f_main = rho * rho * p.k * z_r
    if s.force is not None:
        f_main = f_main + s.force
    f_main = f_main + damper
    m11 = p.m_s + b + p.m_gr * rho * rho
    m12 = -b + p.m_gr * rho * (1.0 - rho)
    m22 = p.m_u + b + p.m_gr * (1.0 - rho) ** 2
    f_tyre = p.k_t * (z_g - z_u)
    out = np.empty_like(x)
    out[0] = v_s
    out[1] = v_u
    br = p.branch
    if br is None or not p.inertial_branch:
        f_body = f_main
        if br is not None:
            y = x[4]
            # the node's balance k1 (z_u − y) + c1 (ż_u − ẏ) = k2 (y − z_s) + c2 (ẏ − ż_s)
            # gives ẏ, and the branch's force on the body k2 (y − z_s) + c2 (ẏ − ż_s), as
            # linear combinations of the state (coefficients of node_coefficients): neither
            # waits for the damper, which the body force then adds by one sum
            yc, bc = node_coefficients(br["k1"], br["c1"], br["k2"], br["c2"])
            y_dot = ((yc[0] * z_u + yc[1] * z_s) + (yc[2] * v_u + yc[3] * v_s)) - yc[4] * y
            f_branch = ((bc[0] * z_u + bc[1] * z_s) + (bc[2] * v_u + bc[3] * v_s)) + bc[4] * y
            f_body = f_main + f_branch
            out[4] = y_dot
        # the 2×2 mass matrix's inverse applied to the body force and the tyre force (the
        # wheel's force is f_tyre − f_body): coefficients constant over a step, so the
        # compiled engine computes them once a step and a stage divides nothing
        det = m11 * m22 - m12 * m12
        out[2] = ((m22 + m12) / det) * f_body - (m12 / det) * f_tyre
        out[3] = (m11 / det) * f_tyre - ((m11 + m12) / det) * f_body
        return out
    y, v_y = x[4], x[5]
    f1 = br["k1"] * (z_u - y) + br["c1"] * (v_u - v_y)
    f2 = br["k2"] * (y - z_s) + br["c2"] * (v_y - v_s)
    # the 3×3 mass matrix inverted by its cofactors, and the accelerations
    # M⁻¹ (f_main + f2, f_tyre − f_main − f1, f1 − f2) with the f_main terms gathered last:
    # the inverse is constant over a step, so the compiled engine, which repeats these
    # operations, computes it once a step, and a stage's accelerations wait for the damper
    # by one product and one sum only
    i00, i01, i02, i11, i12, i22 = inertial_node_inverse(m11, m12, m22, br["b1"], br["b2"])
    rest = f_tyre - f1
    node = f1 - f2
    out[2] = (i00 * f2 + i01 * rest + i02 * node) + (i00 - i01) * f_main
    out[3] = (i01 * f2 + i11 * rest + i12 * node) + (i01 - i11) * f_main
    out[5] = (i02 * f2 + i12 * rest + i22 * node) + (i02 - i12) * f_main
    out[4] = v_y
    return out


@dataclass(frozen=True)
class QuarterCarResponse:
    """Sampled time histories, shape (n_t, n_designs), SI units.

    Attributes: t (s), z_s, z_u (m), v_s, v_u (m/s), a_s, a_u (m/s²), z_g (m),
    c (N·s/m), b (kg) and force (N) held from each sample, k_t (N/m) per design.
    """

    t: np.ndarray
    z_s: np.ndarray
    z_u: np.ndarray
    v_s: np.ndarray
    v_u: np.ndarray
    a_s: np.ndarray
    a_u: np.ndarray
    z_g: np.ndarray
    c: np.ndarray
    b: np.ndarray
    force: np.ndarray
    k_t: np.ndarray = field(repr=False)

    @property
    def tyre_load(self) -> np.ndarray:
        """Dynamic tyre load k_t (z_g − z_u), N."""
        return self.k_t * (self.z_g - self.z_u)

    @property
    def deflection(self) -> np.ndarray:
        """Suspension deflection z_u − z_s, m (positive in compression)."""
        return self.z_u - self.z_s

    def to_frame(self, design: int = 0):
        """One design's histories as a pandas DataFrame with unit-suffixed columns."""
        import pandas as pd

        return pd.DataFrame(
            {
                "time_s": self.t,
                "z_s_m": self.z_s[:, design],
                "z_u_m": self.z_u[:, design],
                "z_g_m": self.z_g[:, design],
                "a_s_m_s2": self.a_s[:, design],
                "tyre_load_N": self.tyre_load[:, design],
                "deflection_m": self.deflection[:, design],
                "c_N_s_m": self.c[:, design],
                "b_kg": self.b[:, design],
                "force_N": self.force[:, design],
            }
        )


@dataclass(frozen=True)
class QuarterCarCase:
    """One car (or car batch) on one road under one controller, for :func:`simulate_cases`.

    Parameters
    ----------
    car : QuarterCar
        One design or a batch (array parameters).
    road : Road
        Profile z_g(x); the wheel is at x = speed·t.
    controller : Controller, optional
        Control law sampled every step; passive if omitted.
    speed : float
        Forward speed, m/s.
    """

    car: QuarterCar
    road: Road
    controller: Controller | None = None
    speed: float = 20.0


def _checked(case: QuarterCarCase, duration: float) -> tuple[QuarterCar, Controller]:
    controller = case.controller or Passive()
    if controller.needs_gear and case.car.gear is None:
        raise InputError("controller", controller.name, "needs a gear layout ([layout] gear)")
    if not case.speed > 0:
        raise InputError("speed", case.speed, "must be positive (m/s)")
    case.road.check_covers(0.0, case.speed * duration)
    return case.car.expanded(max(case.car.size, controller.size)), controller


def simulate_cases(
    cases: list[QuarterCarCase],
    *,
    duration: float = 5.0,
    dt: float = 1e-3,
    engine: str = "auto",
) -> list[QuarterCarResponse]:
    """Simulate many quarter-car cases (cars, laws, roads, speeds) as one batch.

    With the compiled engine every design of every case runs in one parallel
    kernel call; with the reference engine the cases run one after another.

    Parameters
    ----------
    cases : list of QuarterCarCase
        The cases; each may itself be a batch of designs.
    duration : float
        Simulated time, s (a whole number of steps), shared by all cases.
    dt : float
        Fixed step, s (the study: 1 ms).
    engine : str
        "auto", "compiled" or "reference" (see the module doc).

    Returns
    -------
    list of QuarterCarResponse
        One per case, in order; samples at t = 0, dt, ..., duration.

    Raises
    ------
    InputError
        For an unknown engine, a case the compiled engine cannot run when
        ``engine="compiled"``, or invalid car, road or time-grid values.
    SolverError
        If a simulation diverges.
    """
    if engine not in ENGINES:
        raise InputError("engine", engine, f"expected one of {list(ENGINES)}")
    steps = step_count(duration, dt)
    checked = [_checked(c, duration) for c in cases]
    compiled = [compiled_engine.compiles(ctl) for _, ctl in checked]
    if engine == "compiled" and not all(compiled):
        bad = next(ctl for (_, ctl), ok in zip(checked, compiled, strict=True) if not ok)
        raise InputError("controller", bad.name, _why_not_compiled(bad))
    if engine == "reference" or not all(compiled):
        return [
            _simulate_reference(car, c.road, ctl, c.speed, steps, dt)
            for (car, ctl), c in zip(checked, cases, strict=True)
        ]
    return _simulate_compiled(checked, cases, steps, dt)


#: What :func:`case_metrics` returns (units in :data:`dihw.vehicle.metrics.METRIC_REGISTRY`).
QUARTER_CAR_SUMS = (
    "rms_acceleration",
    "rms_tyre_load",
    "rms_deflection",
    "peak_z_s",
    "max_strut_speed",
)


def case_metrics(
    cases: list[QuarterCarCase],
    *,
    duration: float = 5.0,
    dt: float = 1e-3,
    window: tuple[float, float] | None = None,
) -> dict[str, np.ndarray]:
    """RMS and peak figures of many cases in one compiled batch, without storing histories.

    Parameters
    ----------
    cases : list of QuarterCarCase
        The cases (each may be a batch); built-in laws only.
    duration, dt : float
        Simulated time and fixed step, s.
    window : (float, float), optional
        RMS window, s (default the whole run).

    Returns
    -------
    dict
        Each key of :data:`QUARTER_CAR_SUMS` → array over all designs of all
        cases, in order: trapezoidal RMS body acceleration (m/s²), dynamic
        tyre load (N) and deflection (m) over the window, and over the whole
        run the peak body displacement (m) and the largest |ż_r| (m/s).

    Raises
    ------
    InputError
        For a user-defined controller (use :func:`simulate_cases`) or invalid input.
    SolverError
        If a simulation diverges.
    """
    steps = step_count(duration, dt)
    checked = [_checked(c, duration) for c in cases]
    for _, ctl in checked:
        if not compiled_engine.compiles(ctl):
            raise InputError(
                "controller", ctl.name, f"{_why_not_compiled(ctl)}; use simulate_cases for it"
            )
    t = np.arange(steps + 1) * dt
    weights, span = window_weights(t, window or (0.0, duration))
    batch, tables, maps, z_grid, z_stage, _ = _encode(checked, cases, steps, dt)
    _, sums, finite, _ = compiled_engine.run_compiled(
        batch, tables, z_grid, z_stage, dt, weights, record=False, maps=maps
    )
    if not np.all(finite):
        raise SolverError("quarter-car simulation diverged (non-finite state); reduce dt")
    return {
        "rms_acceleration": np.sqrt(sums[:, 0] * dt / span),
        "rms_tyre_load": np.sqrt(sums[:, 1] * dt / span),
        "rms_deflection": np.sqrt(sums[:, 2] * dt / span),
        "peak_z_s": sums[:, 3],
        "max_strut_speed": sums[:, 4],
    }


def _road_rows(cases: list[QuarterCarCase], steps: int, dt: float):
    """Stacked road heights of the distinct (road, speed) pairs and each case's row."""
    keys: list[tuple[int, float]] = []
    grids, stages, index = [], [], []
    for c in cases:
        key = (id(c.road), float(c.speed))
        if key not in keys:
            keys.append(key)
            stage = stage_heights(c.road, c.speed, dt, steps)
            stages.append(stage)
            grids.append(grid_heights(c.road, c.speed, dt, stage))
        index.append(keys.index(key))
    return np.stack(grids), np.stack(stages), index


def _encode(checked, cases, steps, dt):
    z_grid, z_stage, road_of = _road_rows(cases, steps, dt)
    tables: list[Any] = []
    maps: list[Any] = []
    parts = []
    for (car, ctl), r in zip(checked, road_of, strict=True):
        tab = _index_of(tables, car.damper_curve)
        coil = _index_of(maps, getattr(ctl, "damping_map", None) if _is_coil(ctl) else None)
        parts.append(compiled_engine.encode_case(car, ctl, tab, r, coil))
    return compiled_engine.stack_batches(parts), tables, maps, z_grid, z_stage, road_of


def _why_not_compiled(ctl: Controller) -> str:
    return "is not a built-in law; the compiled engine cannot run it"


def _is_coil(ctl: Controller) -> bool:
    return type(ctl) is CoilControlled


def _index_of(items: list[Any], item: Any) -> int:
    """Index of ``item`` (by identity) in ``items``, appending it first; -1 for None."""
    if item is None:
        return -1
    ids = [id(t) for t in items]
    if id(item) not in ids:
        items.append(item)
        ids.append(id(item))
    return ids.index(id(item))


def _simulate_compiled(checked, cases, steps, dt) -> list[QuarterCarResponse]:
    batch, tables, maps, z_grid, z_stage, road_of = _encode(checked, cases, steps, dt)
    weights = np.zeros(steps + 1)
    hist, sums, finite, coil_hist = compiled_engine.run_compiled(
        batch, tables, z_grid, z_stage, dt, weights, record=True, maps=maps
    )
    if not np.all(finite):
        raise SolverError("quarter-car simulation diverged (non-finite state); reduce dt")
    t = np.arange(steps + 1) * dt
    out, lo = [], 0
    for (car, ctl), r in zip(checked, road_of, strict=True):
        sel = slice(lo, lo + car.size)
        lo += car.size
        rec = {name: hist[i, :, sel] for i, name in enumerate(compiled_engine.RECORDED)}
        if _is_coil(ctl):  # the law's record, as its decide keeps it on the reference engine
            ctl.keep_record(t, coil_hist[0, :, sel], coil_hist[1, :, sel], sums[sel, 5])
        z_g = np.broadcast_to(z_grid[r][:, None], (steps + 1, car.size)).copy()
        out.append(QuarterCarResponse(t=t, z_g=z_g, k_t=car.broadcast("k_t"), **rec))
    return out


def simulate_quarter_car(
    car: QuarterCar,
    road: Road,
    *,
    controller: Controller | None = None,
    speed: float = 20.0,
    duration: float = 5.0,
    dt: float = 1e-3,
    engine: str = "auto",
) -> QuarterCarResponse:
    """Simulate a batch of quarter cars over a road with the fixed-step DP5 solver.

    Parameters
    ----------
    car : QuarterCar
        One design or a batch (array parameters).
    road : Road
        Profile z_g(x); the wheel is at x = speed·t.
    controller : Controller, optional
        Control law sampled every step; passive if omitted.
    speed : float
        Forward speed, m/s.
    duration : float
        Simulated time, s (a whole number of steps).
    dt : float
        Fixed step, s (the study: 1 ms).
    engine : str
        "auto" (compiled for every built-in law and layout), "compiled" or
        "reference" (the Python engine, the definition tests compare against).

    Returns
    -------
    QuarterCarResponse
        Samples at t = 0, dt, ..., duration.
    """
    case = QuarterCarCase(car, road, controller, speed)
    return simulate_cases([case], duration=duration, dt=dt, engine=engine)[0]


def _simulate_reference(
    car: QuarterCar, road: Road, controller: Controller, speed: float, steps: int, dt: float
) -> QuarterCarResponse:
    """The Python reference engine (one car batch, already checked and expanded)."""
    p = CarArrays.of(car)
    n = car.size
    t = np.arange(steps + 1) * dt
    z_g_stage = stage_heights(road, speed, dt, steps)
    z_g_grid = grid_heights(road, speed, dt, z_g_stage)
    x = np.zeros((p.n_states, n))
    rec = {
        name: np.empty((steps + 1, n))
        for name in ("z_s", "z_u", "v_s", "v_u", "a_s", "a_u", "c", "b", "force")
    }
    a_prev = (np.zeros(n), np.zeros(n))
    zero = np.zeros(n)
    for i in range(steps + 1):
        z_g = np.full(n, z_g_grid[i])
        sample = Sample(t[i], x[0], x[1], x[2], x[3], z_g, a_prev[0], a_prev[1])
        setting = controller.decide(sample, car)
        dx = suspension_derivative(p, x, z_g, setting)
        a_prev = (dx[2], dx[3])
        for name, value in (
            ("z_s", x[0]),
            ("z_u", x[1]),
            ("v_s", x[2]),
            ("v_u", x[3]),
            ("a_s", dx[2]),
            ("a_u", dx[3]),
            ("c", setting.c),
            ("b", setting.b),
            ("force", zero if setting.force is None else setting.force),
        ):
            rec[name][i] = value
        if i == steps:
            break
        row = z_g_stage[i]
        x = dp5_step(
            lambda st, xs, row=row, s=setting: suspension_derivative(p, xs, np.full(n, row[st]), s),
            x,
            dt,
        )
    if not np.all(np.isfinite(x)):
        raise SolverError("quarter-car simulation diverged (non-finite state); reduce dt")
    z_g_all = np.broadcast_to(z_g_grid[:, None], (steps + 1, n)).copy()
    return QuarterCarResponse(t=t, z_g=z_g_all, k_t=p.k_t, **rec)

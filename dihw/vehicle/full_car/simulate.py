"""Time simulation of the 7-DOF full car (fixed-step DP5 or adaptive) with per-corner control.

A controller is a callable ``controller(t, corner) -> (c, b)`` given a
:class:`CornerState`; it returns per-corner damping (N·s/m) and inertance
(kg), each broadcastable to (n_batch, 4). It is called once per step and its
settings are held over the step (all Dormand–Prince stages). Because an
acceleration-based law would otherwise be an algebraic loop, the relative
acceleration it sees is the one recorded at the previous output sample
(zero at t = 0). :func:`~dihw.vehicle.full_car.control.corner_controller`
makes such a hook from any quarter-car law of :mod:`dihw.vehicle.controllers`.

A table (non-linear) damper at any corner, ``damper_curve=`` (see
:mod:`dihw.vehicle.full_car.curves`), adds its force F(δ̇) to the linear
damper c there (c from the car, ``c=`` or the controller): "parallel" means
c plus the curve, a curve alone means c = 0 at that corner. It is evaluated
at every solver stage, like the road.

:func:`simulate_full_car_metrics` runs the same simulation for its ride metrics alone
(:class:`FullCarMetrics`, the RMS and peak values :meth:`FullCarResult.metrics` computes
from the histories): on the compiled engine its kernel sums them sample by sample and
records no history, which for a large batch saves most of the memory and the numpy
passes over it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from dihw.errors import InputError
from dihw.resources import time_grid_steps
from dihw.vehicle.coil_driver import CoilControlled
from dihw.vehicle.compiled_laws import SWITCHES_INERTANCE
from dihw.vehicle.damper_curve import ForceVelocityTable
from dihw.vehicle.dp5 import DP5_C, dp5_step
from dihw.vehicle.full_car.compiled import SUMS, run_full_car_compiled
from dihw.vehicle.full_car.curves import corner_curves
from dihw.vehicle.full_car.model import CORNERS, FullCar, checked_array
from dihw.vehicle.full_car.roads import (
    TrackRoad,
    road_function,
    sample_positions,
    stage_positions,
)
from dihw.vehicle.quarter_car.compiled import compiles, encode_case

__all__ = [
    "CornerHook",
    "CornerState",
    "FullCarMetrics",
    "FullCarResult",
    "simulate_full_car",
    "simulate_full_car_metrics",
]


@dataclass(frozen=True)
class CornerState:
    """What a per-corner controller sees at the start of a step (arrays (n_batch, 4)).

    Attributes
    ----------
    rel_disp, rel_vel : numpy.ndarray
        δ = z_u − z_s (m) and δ̇ (m/s).
    rel_acc : numpy.ndarray
        δ̈ at the previous output sample (m/s²), zero at t = 0.
    body_vel, wheel_vel : numpy.ndarray
        Velocity of the body above the corner, ż_s (m/s), and of the wheel, ż_u (m/s).
    body_disp, wheel_disp : numpy.ndarray
        z_s and z_u, m.
    body_acc, wheel_acc : numpy.ndarray
        z̈_s and z̈_u at the previous output sample (m/s²), zero at t = 0.
    road : numpy.ndarray
        Road height under the wheel, z_g, m.
    """

    rel_disp: np.ndarray
    rel_vel: np.ndarray
    rel_acc: np.ndarray
    body_vel: np.ndarray
    wheel_vel: np.ndarray
    body_disp: np.ndarray
    wheel_disp: np.ndarray
    body_acc: np.ndarray
    wheel_acc: np.ndarray
    road: np.ndarray


#: ``controller(t, CornerState) -> (c, b)``: per-corner damping (N·s/m) and inertance (kg).
CornerHook = Callable[[float, CornerState], tuple[Any, Any]]


@dataclass(frozen=True)
class FullCarMetrics:
    """Ride metrics of each batch member over the whole run, SI units.

    An RMS is the plain mean over the output samples (t = 0 included, every sample the
    same weight), √(Σ y_j² / n); a peak is the largest magnitude at any sample.

    Attributes
    ----------
    rms_heave_acceleration : numpy.ndarray
        RMS body heave acceleration, (n_batch,), m/s².
    rms_roll_acceleration, rms_pitch_acceleration : numpy.ndarray
        RMS roll and pitch accelerations, (n_batch,), rad/s².
    rms_tyre_load : numpy.ndarray
        RMS dynamic tyre load k_t (z_g − z_u) per corner (FL, FR, RL, RR), (n_batch, 4), N.
    rms_deflection : numpy.ndarray
        RMS suspension deflection δ = z_u − z_s per corner, (n_batch, 4), m.
    peak_roll, peak_pitch : numpy.ndarray
        Largest |roll| and |pitch|, (n_batch,), rad.
    max_strut_speed : numpy.ndarray
        Largest strut speed |δ̇| over the four corners, (n_batch,), m/s.
    """

    rms_heave_acceleration: np.ndarray
    rms_roll_acceleration: np.ndarray
    rms_pitch_acceleration: np.ndarray
    rms_tyre_load: np.ndarray
    rms_deflection: np.ndarray
    peak_roll: np.ndarray
    peak_pitch: np.ndarray
    max_strut_speed: np.ndarray

    def summary(self, member: int = 0) -> dict[str, Any]:
        """One member's metrics as :meth:`FullCarResult.summary` reports them (units in the
        keys; per-corner values by corner name)."""
        return {
            "rms_heave_acceleration_m_s2": float(self.rms_heave_acceleration[member]),
            "rms_roll_acceleration_rad_s2": float(self.rms_roll_acceleration[member]),
            "rms_pitch_acceleration_rad_s2": float(self.rms_pitch_acceleration[member]),
            "peak_roll_rad": float(self.peak_roll[member]),
            "peak_pitch_rad": float(self.peak_pitch[member]),
            "rms_tyre_load_N": dict(zip(CORNERS, self.rms_tyre_load[member].tolist(), strict=True)),
            "rms_deflection_m": dict(
                zip(CORNERS, self.rms_deflection[member].tolist(), strict=True)
            ),
        }


def _metrics_from_sums(sums: np.ndarray, n: int) -> FullCarMetrics:
    """:class:`FullCarMetrics` from the compiled kernel's per-member sums (its ``SUMS``
    columns) over ``n`` samples."""
    col = {name: i for i, name in enumerate(SUMS)}

    def rms(*names: str) -> np.ndarray:
        return np.sqrt(sums[:, [col[k] for k in names]] / n)

    tyre = rms(*(f"tyre_{w}" for w in CORNERS))
    deflection = rms(*(f"deflection_{w}" for w in CORNERS))
    heave, roll, pitch = rms("acc_heave", "acc_roll", "acc_pitch").T
    return FullCarMetrics(
        rms_heave_acceleration=heave,
        rms_roll_acceleration=roll,
        rms_pitch_acceleration=pitch,
        rms_tyre_load=tyre,
        rms_deflection=deflection,
        peak_roll=sums[:, col["peak_roll"]].copy(),
        peak_pitch=sums[:, col["peak_pitch"]].copy(),
        max_strut_speed=sums[:, col["peak_strut_speed"]].copy(),
    )


@dataclass(frozen=True)
class FullCarResult:
    """Time histories of a full-car run. Arrays carry a leading batch axis (n_batch, n, ...).

    Attributes
    ----------
    t : numpy.ndarray
        Sample times, s.
    q, qd, qdd : numpy.ndarray
        Coordinates, velocities and accelerations, (n_batch, n, 7), SI.
    road : numpy.ndarray
        Road heights under the wheels, (n_batch, n, 4), m.
    c, b : numpy.ndarray
        Damping (N·s/m) and inertance (kg) in force over the step starting at each sample.
    car : FullCar
        The car simulated.
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    road: np.ndarray
    c: np.ndarray
    b: np.ndarray
    car: FullCar

    @property
    def deflection(self) -> np.ndarray:
        """Suspension deflection δ = z_u − z_s per corner, m."""
        return self.q @ self.car.deflection_map.T

    @property
    def tyre_load(self) -> np.ndarray:
        """Dynamic tyre load k_t (z_g − z_u) per corner, N (positive pressing down)."""
        return self.car.k_t * (self.road - self.q[..., 3:])

    @property
    def body_corner(self) -> np.ndarray:
        """Body height above each corner, m."""
        return self.q[..., :3] @ self.car.geometry.T

    def energy(self) -> np.ndarray:
        """Kinetic plus elastic energy (J) of the model at each sample, (n_batch, n).

        Uses the inertance in force at each sample, so it is a conserved
        quantity only for constant b.
        """
        m = self.car.mass_matrix(self.b)
        kin = 0.5 * np.einsum("...i,...ij,...j->...", self.qd, m, self.qd)
        s = self.car.deflection_map
        spring = 0.5 * np.sum(self.car.k * (self.q @ s.T) ** 2, axis=-1)
        tyre = 0.5 * np.sum(self.car.k_t * (self.q[..., 3:] - self.road) ** 2, axis=-1)
        return kin + spring + tyre

    def metrics(self) -> FullCarMetrics:
        """The ride metrics of every member (:class:`FullCarMetrics`), from the histories."""

        def rms(x: np.ndarray) -> np.ndarray:
            return np.sqrt(np.mean(x**2, axis=1))

        strut_speed = self.qd @ self.car.deflection_map.T
        return FullCarMetrics(
            rms_heave_acceleration=rms(self.qdd[:, :, 0]),
            rms_roll_acceleration=rms(self.qdd[:, :, 1]),
            rms_pitch_acceleration=rms(self.qdd[:, :, 2]),
            rms_tyre_load=rms(self.tyre_load),
            rms_deflection=rms(self.deflection),
            peak_roll=np.max(np.abs(self.q[:, :, 1]), axis=1),
            peak_pitch=np.max(np.abs(self.q[:, :, 2]), axis=1),
            max_strut_speed=np.max(np.abs(strut_speed), axis=(1, 2)),
        )

    def summary(self) -> dict[str, Any]:
        """RMS and peak values over the whole run (first batch member), SI units
        (:meth:`FullCarMetrics.summary`)."""
        return self.metrics().summary(0)

    def to_frame(self, member: int = 0) -> Any:
        """One batch member as a pandas DataFrame with units in the column names."""
        import pandas as pd

        cols: dict[str, np.ndarray] = {"time_s": self.t}
        for j, name in enumerate(("heave_m", "roll_rad", "pitch_rad")):
            cols[name] = self.q[member, :, j]
        cols["heave_acceleration_m_s2"] = self.qdd[member, :, 0]
        for i, corner in enumerate(CORNERS):
            cols[f"wheel_{corner}_m"] = self.q[member, :, 3 + i]
            cols[f"road_{corner}_m"] = self.road[member, :, i]
            cols[f"deflection_{corner}_m"] = self.deflection[member, :, i]
            cols[f"tyre_load_{corner}_N"] = self.tyre_load[member, :, i]
        return pd.DataFrame(cols)


def _batch_size(*arrays: Any) -> int:
    sizes = {np.shape(a)[0] for a in arrays if a is not None and np.ndim(a) >= 2}
    if len(sizes) > 1:
        raise InputError("batch", sorted(sizes), "inputs disagree on the batch size")
    return sizes.pop() if sizes else 1


def simulate_full_car(
    car: FullCar,
    road: Any = None,
    duration: float = 5.0,
    dt: float = 1e-3,
    *,
    controller: CornerHook | None = None,
    c: Any = None,
    b: Any = None,
    x0: Any = None,
    method: str = "dp5",
    rtol: float = 1e-8,
    damper_curve: Any = None,
    engine: str = "auto",
) -> FullCarResult:
    """Simulate the 7-DOF ride model with fixed-step Dormand–Prince 5.

    Parameters
    ----------
    car : FullCar
        The car.
    road : None, TrackRoad, callable or array_like
        Road heights under FL, FR, RL, RR, m (see :func:`road_function`). A
        :class:`~dihw.vehicle.full_car.roads.TrackRoad` is evaluated exactly
        at every solver stage; sampled arrays are linear between samples.
    duration : float
        Simulated time, s.
    dt : float
        Fixed step and output sample interval, s (the study used 1 ms).
    controller : callable, optional
        ``controller(t, CornerState) -> (c, b)`` per corner, held over each step.
    c, b : array_like, optional
        Passive damping (N·s/m) and inertance (kg), (4,) or (n_batch, 4):
        a batch of designs; default the car's.
    x0 : array_like, optional
        Initial (q, q̇), (14,) or (n_batch, 14); default static equilibrium.
    method : {"dp5", "adaptive"}
        Fixed-step DP5 at ``dt``, or scipy's adaptive DOP853 (passive cars
        only: a per-step controller needs the fixed step), sampled at ``dt``.
    rtol : float
        Relative tolerance of the adaptive method (absolute: 1e-6 of it, SI).
    damper_curve : optional
        Table dampers added to c: one curve for every corner and batch member,
        four (FL, FR, RL, RR; None for none) or (n_batch, 4) of them. A curve
        is a :class:`~dihw.vehicle.damper_curve.ForceVelocityTable`, a pair
        (velocity m/s, force N) or a callable F(v) (N at strut velocity
        δ̇ = ż_u − ż_s, m/s, positive in compression, as on the quarter car).
    engine : {"auto", "compiled", "reference"}
        "auto" runs ForceVelocityTable dampers and the built-in corner laws of
        :func:`~dihw.vehicle.full_car.control.corner_controller` on the compiled
        engine (:mod:`dihw.vehicle.full_car.compiled`), a passive car without tables
        on the exact linear DP5 map and the rest (callable curves, Python hooks) on
        the Python reference loop; "compiled" insists, "reference" forces the loop.

    Returns
    -------
    FullCarResult
    """
    return _simulate(
        car, road, duration, dt, controller, c, b, x0, method, rtol, damper_curve, engine, True
    )


def simulate_full_car_metrics(
    car: FullCar,
    road: Any = None,
    duration: float = 5.0,
    dt: float = 1e-3,
    *,
    controller: CornerHook | None = None,
    c: Any = None,
    b: Any = None,
    x0: Any = None,
    method: str = "dp5",
    rtol: float = 1e-8,
    damper_curve: Any = None,
    engine: str = "auto",
) -> FullCarMetrics:
    """The ride metrics of :func:`simulate_full_car`'s run, without its histories.

    The same simulation, parameters and engine choice as :func:`simulate_full_car`; the
    result is ``simulate_full_car(...).metrics()`` (:meth:`FullCarResult.metrics`). On the
    compiled engine (table dampers, built-in corner laws, or ``engine="compiled"``) a
    kernel of its own accumulates the metrics' sums sample by sample from the numbers the
    histories would hold and keeps no history (the same sums, summed in another order:
    equal to round-off, tests/test_vehicle_fullcar_metrics.py); the other engines compute
    the histories and reduce them.

    Parameters
    ----------
    car, road, duration, dt, controller, c, b, x0, method, rtol, damper_curve, engine
        As :func:`simulate_full_car`.

    Returns
    -------
    FullCarMetrics
        Per batch member.
    """
    return _simulate(
        car, road, duration, dt, controller, c, b, x0, method, rtol, damper_curve, engine, False
    )


def _simulate(
    car: FullCar,
    road: Any,
    duration: float,
    dt: float,
    controller: CornerHook | None,
    c: Any,
    b: Any,
    x0: Any,
    method: str,
    rtol: float,
    damper_curve: Any,
    engine: str,
    record: bool,
) -> Any:
    """:func:`simulate_full_car` (``record``: a FullCarResult) or
    :func:`simulate_full_car_metrics` (FullCarMetrics)."""
    duration = float(checked_array("duration", duration))
    dt = float(checked_array("dt", dt))
    # 14 states and about 30 recorded series per design
    n_steps = time_grid_steps(duration, dt, columns=48, what="the full-car simulation")
    if n_steps < 1 or abs(n_steps * dt - duration) > 1e-9 * max(duration, 1.0):
        raise InputError("duration", duration, f"must be a positive multiple of dt = {dt:g} s")
    c_des = car.c if c is None else checked_array("c", c, positive=False)
    b_des = car.b if b is None else checked_array("b", b, positive=False)
    for name, arr in (("c", c_des), ("b", b_des)):
        if arr.ndim == 0 or arr.shape[-1] != 4 or arr.ndim > 2:
            raise InputError(name, arr.tolist(), "expected shape (4,) or (n_batch, 4)")
    n = n_steps + 1
    zg = road_function(road, n, dt, car.wheelbase)
    sampled = road is not None and not isinstance(road, TrackRoad) and not callable(road)
    if isinstance(road, TrackRoad):  # exact heights at every DP5 stage, (n - 1, 6, 1, 4)
        stage_z = road.stage_heights(car.wheelbase, dt, n_steps)[:, :, None, :]
        samples = np.concatenate([stage_z[:, 0], stage_z[-1:, -1]])
    elif sampled:  # every sample time at once (the same arithmetic as one by one)
        stage_z = None
        rows = np.asarray(road, dtype=float)
        rows = rows[None] if rows.ndim == 2 else rows
        samples = None  # (n, 1 or n_batch, 4), zg(np.arange(n) * dt), when needed
    else:
        stage_z = None
        samples = np.stack([zg(j * dt) for j in range(n)])  # (n, 1 or n_batch, 4)
    curves = corner_curves(damper_curve)
    curve_batch = None if curves is None or curves.n_batch == 1 else np.zeros((curves.n_batch, 4))
    n_road = rows.shape[0] if sampled else samples.shape[1]
    n_batch = _batch_size(
        c_des, b_des, x0, curve_batch, np.zeros((n_road, 4)) if n_road > 1 else None
    )
    if curves is not None:
        curves = curves.expanded(n_batch)
    x = (
        np.zeros((n_batch, 14))
        if x0 is None
        else np.broadcast_to(checked_array("x0", x0, positive=None), (n_batch, 14)).copy()
    )

    kmat = car.stiffness_matrix()
    emat = car.road_matrix()
    s_map = car.deflection_map
    geo = car.geometry
    c_now = np.broadcast_to(c_des, (n_batch, 4)).copy()
    b_now = np.broadcast_to(b_des, (n_batch, 4)).copy()

    s_t = s_map.T

    def operator(bb: np.ndarray) -> np.ndarray:
        """M⁻¹ [−K | E K_t | −Sᵀ], (n_batch, 7, 15): acts on (q, z_g, strut forces)."""
        minv = np.linalg.inv(car.mass_matrix(bb))
        return np.concatenate([-minv @ kmat, minv @ emat, -minv @ s_t], axis=2)

    op = operator(b_now)

    def rhs_at(z: np.ndarray, xs: np.ndarray) -> np.ndarray:
        q, qd = xs[:, :7], xs[:, 7:]
        v_strut = qd @ s_t
        damper = c_now * v_strut if curves is None else c_now * v_strut + curves.force(v_strut)
        stacked = np.concatenate([q, np.broadcast_to(z, (n_batch, 4)), damper], axis=1)
        return np.concatenate([qd, np.einsum("bij,bj->bi", op, stacked)], axis=1)

    def stage_road(j: int, i: int) -> np.ndarray:
        return zg((j + DP5_C[i]) * dt) if stage_z is None else stage_z[j, i]

    def all_stage_roads() -> np.ndarray:
        """Heights at every DP5 stage time, (n − 1, 6, 1 or n_batch, 4), m."""
        if stage_z is not None:
            return stage_z
        if sampled:
            return zg((np.arange(n - 1)[:, None] + np.asarray(DP5_C)) * dt)
        return np.stack([np.stack([stage_road(j, i) for i in range(6)]) for j in range(n - 1)])

    if method not in ("dp5", "adaptive"):
        raise InputError("method", method, "expected 'dp5' or 'adaptive'")
    if method == "adaptive":
        if controller is not None:
            raise InputError("method", method, "a per-step controller needs method='dp5'")
        res = _run_adaptive(car, lambda t, xs: rhs_at(zg(t), xs), c_now, b_now, x, zg, n, dt, rtol)
        return res if record else res.metrics()
    if engine not in ("auto", "compiled", "reference"):
        raise InputError("engine", engine, "expected 'auto', 'compiled' or 'reference'")
    tables_compile = curves is None or all(
        isinstance(f, ForceVelocityTable) for f, _ in curves.groups
    )
    law_compiles = controller is None or _compiled_corner_law(controller)
    compiled = tables_compile and law_compiles and (controller is not None or curves is not None)
    if engine == "compiled" and not (tables_compile and law_compiles):
        raise InputError(
            "engine",
            engine,
            "the compiled full car takes ForceVelocityTable dampers and the built-in "
            "corner laws of corner_controller",
        )
    if engine == "compiled" or (compiled and engine == "auto"):
        # on a sampled road the kernel interpolates (and records) the heights at the samples
        # and stages from the road's rows
        return _run_compiled(
            car,
            operator,
            op,
            c_now,
            b_now,
            x,
            samples,
            None if sampled else all_stage_roads(),
            curves,
            dt,
            controller,
            rows if sampled else None,
            n,
            record,
        )
    if sampled:
        samples = zg(np.arange(n) * dt)
    if controller is None and curves is None and not callable(road):
        res = _run_linear_map(car, op, c_now, b_now, x, samples, stage_z, dt)
        return res if record else res.metrics()

    # time-major buffers: each sample is one contiguous write
    out_x = np.empty((n, n_batch, 14))
    out_a = np.empty((n, n_batch, 7))
    out_c = np.empty((n, n_batch, 4))
    out_b = np.empty((n, n_batch, 4))
    body_acc_prev = np.zeros((n_batch, 4))
    wheel_acc_prev = np.zeros((n_batch, 4))
    for j in range(n):
        t = j * dt
        z_now = np.broadcast_to(samples[j], (n_batch, 4))
        if controller is not None:
            q, qd = x[:, :7], x[:, 7:]
            zs, zsd = q[:, :3] @ geo.T, qd[:, :3] @ geo.T
            state = CornerState(
                rel_disp=q[:, 3:] - zs,
                rel_vel=qd[:, 3:] - zsd,
                rel_acc=wheel_acc_prev - body_acc_prev,
                body_vel=zsd,
                wheel_vel=qd[:, 3:],
                body_disp=zs,
                wheel_disp=q[:, 3:],
                body_acc=body_acc_prev,
                wheel_acc=wheel_acc_prev,
                road=z_now,
            )
            cc, bb = controller(t, state)
            cc = np.broadcast_to(np.asarray(cc, dtype=float), (n_batch, 4))
            bb = np.broadcast_to(np.asarray(bb, dtype=float), (n_batch, 4))
            if not (np.min(cc) >= 0 and np.min(bb) >= 0 and np.isfinite(np.sum(cc + bb))):
                raise InputError(
                    "controller",
                    f"c={cc.min():g}, b={bb.min():g} at t={t:g}",
                    "must return finite, non-negative damping and inertance",
                )
            c_now = cc
            if not np.array_equal(bb, b_now):
                b_now = bb.copy()
                op = operator(b_now)
        k1 = rhs_at(z_now, x)
        out_x[j], out_a[j], out_c[j], out_b[j] = x, k1[:, 7:], c_now, b_now
        body_acc_prev, wheel_acc_prev = k1[:, 7:10] @ geo.T, k1[:, 10:]
        if j < n - 1:
            # stage 0 is the sample itself: reuse k1
            x = dp5_step(
                lambda i, xs, j=j, k1=k1: k1 if i == 0 else rhs_at(stage_road(j, i), xs), x, dt
            )
    t_grid = np.arange(n) * dt
    road_hist = np.broadcast_to(samples, (n, n_batch, 4)).transpose(1, 0, 2)
    out_x, out_a = out_x.transpose(1, 0, 2), out_a.transpose(1, 0, 2)
    res = FullCarResult(
        t=t_grid,
        q=out_x[..., :7],
        qd=out_x[..., 7:],
        qdd=out_a,
        road=road_hist,
        c=out_c.transpose(1, 0, 2),
        b=out_b.transpose(1, 0, 2),
        car=car,
    )
    return res if record else res.metrics()


def _compiled_corner_law(controller: Any) -> bool:
    """True when the compiled full car runs this per-corner hook: a
    :class:`~dihw.vehicle.full_car.control.CornerControl` around a built-in law (not a
    coil-commanded one, whose coil state lives in Python)."""
    from dihw.vehicle.full_car.control import CornerControl

    return (
        type(controller) is CornerControl
        and type(controller.law) is not CoilControlled
        and compiles(controller.law)
    )


def _run_compiled(
    car, operator, op, c, b, x, samples, stage_z, curves, dt, controller, rows, n, record
) -> FullCarResult | FullCarMetrics:
    """Table dampers and/or built-in corner laws on the compiled engine (the loop's answer);
    ``rows`` (n_road, n_rows, 4), m: a sampled road, interpolated at the samples and stages
    in the kernel (``stage_z`` and ``samples`` None).
    ``record``: the histories (FullCarResult), else the metrics (FullCarMetrics)."""
    n_batch = x.shape[0]
    tables = [] if curves is None else [f for f, _ in curves.groups]
    strut_table = np.full(n_batch * 4, -1, dtype=np.int64)
    if curves is not None:
        for i, (_, idx) in enumerate(curves.groups):
            strut_table[idx] = i
    stage = {}
    if rows is None:
        n_road = max(samples.shape[1], stage_z.shape[2])
        stage_z = np.broadcast_to(stage_z, (n - 1, 6, n_road, 4))
        samples_k = np.broadcast_to(samples, (n, n_road, 4))
    else:
        index, weight = stage_positions(n - 1, dt, rows.shape[1] - 1)
        s_index, s_weight = sample_positions(n, dt, rows.shape[1] - 1)
        stage = {
            "rows": rows,
            "stage_index": index,
            "stage_weight": weight,
            "sample_index": s_index,
            "sample_weight": s_weight,
        }
        samples_k = None
    law = None
    if controller is None:
        ops, op_of = op, np.arange(n_batch)
    else:
        enc = encode_case(controller.corners, controller.law, -1, 0)
        switches = np.isin(enc.law, SWITCHES_INERTANCE)
        b_low = np.where(switches, 0.0, enc.car[:, 5])
        b_high = np.where(switches, enc.law_params[:, 2], enc.car[:, 5])
        bits = (np.arange(16)[:, None] >> np.arange(4)) & 1  # combination mask → corner on/off
        combos = np.where(bits == 1, b_high, b_low)  # (16, 4), kg
        ops, op_of = operator(combos), np.zeros(n_batch, dtype=np.int64)
        law = {"code": enc.law, "params": enc.law_params, "car": enc.car, "b_high": b_high}
    run = run_full_car_compiled(
        ops,
        op_of,
        car.deflection_map,
        c,
        strut_table.reshape(n_batch, 4),
        tables,
        x,
        samples_k,
        stage_z,
        dt,
        law,
        k_t=car.k_t,
        record=record,
        **stage,
    )
    from dihw.errors import SolverError

    out_x, out_a, out_c, out_b = run.x, run.a, run.c, run.b
    bad = run.law_bad
    if law is not None and record:
        wrong = ~(np.isfinite(out_c + out_b) & (out_c >= 0) & (out_b >= 0))
        if np.any(wrong):
            j = int(np.argmax(wrong.any(axis=(0, 2))))
            bad = (j, out_c[:, j], out_b[:, j])
    if bad is not None:
        j, c_j, b_j = bad
        raise InputError(
            "controller",
            f"c={c_j.min():g}, b={b_j.min():g} at t={j * dt:g}",
            "must return finite, non-negative damping and inertance",
        )
    if not np.all(np.isfinite(run.last)):
        raise SolverError("full-car simulation diverged (non-finite state); reduce dt")
    if not record:
        return _metrics_from_sums(run.sums, n)
    if run.road is None:
        road_hist = np.broadcast_to(samples, (n, n_batch, 4)).transpose(1, 0, 2)
    else:  # the kernel's: one road per member, or one for all
        road_hist = np.broadcast_to(run.road, (n_batch, n, 4))
    return FullCarResult(
        t=np.arange(n) * dt,
        q=out_x[..., :7],
        qd=out_x[..., 7:],
        qdd=out_a,
        road=road_hist,
        c=np.broadcast_to(c[:, None, :], (n_batch, n, 4)) if law is None else out_c,
        b=np.broadcast_to(b[:, None, :], (n_batch, n, 4)) if law is None else out_b,
        car=car,
    )


def _run_adaptive(
    car: FullCar,
    rhs: Callable[[float, np.ndarray], np.ndarray],
    c: np.ndarray,
    b: np.ndarray,
    x: np.ndarray,
    zg: Callable[[float], np.ndarray],
    n: int,
    dt: float,
    rtol: float,
) -> FullCarResult:
    """The whole batch as one system through scipy's DOP853, sampled on the output grid."""
    from scipy.integrate import solve_ivp

    from dihw.errors import SolverError

    n_batch = x.shape[0]
    t_grid = np.arange(n) * dt
    sol = solve_ivp(
        lambda t, y: rhs(t, y.reshape(n_batch, 14)).ravel(),
        (0.0, t_grid[-1]),
        x.ravel(),
        method="DOP853",
        t_eval=t_grid,
        rtol=rtol,
        atol=1e-6 * rtol,
        max_step=0.05,
    )
    if not sol.success:
        raise SolverError(f"adaptive full-car integration failed: {sol.message}")
    xs = sol.y.T.reshape(n, n_batch, 14)
    acc = np.stack([rhs(t, xk)[:, 7:] for t, xk in zip(t_grid, xs, strict=True)])
    road = np.stack([np.broadcast_to(zg(t), (n_batch, 4)) for t in t_grid], axis=1)
    xs, acc = xs.transpose(1, 0, 2), acc.transpose(1, 0, 2)
    return FullCarResult(
        t=t_grid,
        q=xs[..., :7],
        qd=xs[..., 7:],
        qdd=acc,
        road=road,
        c=np.broadcast_to(c[:, None, :], (n_batch, n, 4)),
        b=np.broadcast_to(b[:, None, :], (n_batch, n, 4)),
        car=car,
    )


def _apply_over_time(mat: np.ndarray, series: np.ndarray) -> np.ndarray:
    """out[k, b] = mat[b] @ series[k, b] for (n_batch, i, j) and (n, n_batch, j), via BLAS."""
    return np.matmul(mat, series.transpose(1, 2, 0)).transpose(2, 0, 1)


def _run_linear_map(
    car: FullCar,
    op: np.ndarray,
    c: np.ndarray,
    b: np.ndarray,
    x: np.ndarray,
    samples: np.ndarray,
    stage_z: np.ndarray | None,
    dt: float,
) -> FullCarResult:
    """Passive model: the DP5 step as one linear map, then a recurrence.

    With constant c and b a Dormand–Prince step is exactly linear in the
    state and the six stage inputs: x_k+1 = Φ x_k + Σ_i Γ_i u(t_k + c_i dt).
    Φ and Γ_i come from :func:`~dihw.vehicle.dp5.dp5_step` itself, so this is
    the generic path's answer (to round-off) at one small product per step.
    For sampled roads (linear between samples) the stage inputs collapse to
    Γ₀ z_k + Γ₁ z_k+1 with Γ₀ = Σ (1 − c_i) Γ_i and Γ₁ = Σ c_i Γ_i.
    """
    n_batch, n = x.shape[0], samples.shape[0]
    s_map = car.deflection_map
    a = np.zeros((n_batch, 14, 14))
    a[:, :7, 7:] = np.eye(7)
    a[:, 7:, :7] = op[:, :, :7]
    a[:, 7:, 7:] = op[:, :, 11:] @ (c[:, :, None] * s_map)
    bu = np.zeros((n_batch, 14, 4))
    bu[:, 7:] = op[:, :, 7:11]
    phi = dp5_step(lambda _i, m: a @ m, np.broadcast_to(np.eye(14), a.shape), dt)
    gam = [
        dp5_step(lambda i, m, k=k: a @ m + (bu if i == k else 0.0), np.zeros(bu.shape), dt)
        for k in range(6)
    ]
    if stage_z is None:
        gam0 = sum((1.0 - ci) * g for ci, g in zip(DP5_C, gam, strict=True))
        gam1 = sum(ci * g for ci, g in zip(DP5_C, gam, strict=True))
        forcing = _apply_over_time(gam0, samples[:-1]) + _apply_over_time(gam1, samples[1:])
    else:
        forcing = sum(_apply_over_time(g, stage_z[:, i]) for i, g in enumerate(gam))
    out_x = np.empty((n, n_batch, 14))
    out_x[0] = x
    for j in range(n - 1):
        x = np.einsum("bij,bj->bi", phi, x) + forcing[j]
        out_x[j + 1] = x
    out_a = _apply_over_time(a[:, 7:], out_x) + _apply_over_time(bu[:, 7:], samples)
    out_x, out_a = out_x.transpose(1, 0, 2), out_a.transpose(1, 0, 2)
    return FullCarResult(
        t=np.arange(n) * dt,
        q=out_x[..., :7],
        qd=out_x[..., 7:],
        qdd=out_a,
        road=np.broadcast_to(samples.transpose(1, 0, 2), (n_batch, n, 4)),
        c=np.broadcast_to(c[:, None, :], (n_batch, n, 4)),
        b=np.broadcast_to(b[:, None, :], (n_batch, n, 4)),
        car=car,
    )

"""Seven-degree-of-freedom full-car ride model with per-corner inerters and controllers.

Coordinates q = (z, φ, θ, z_FL, z_FR, z_RL, z_RR): heave of the sprung
centre of mass (m, up), roll (rad, positive lifts the left side), pitch
(rad, positive lowers the nose), and the four wheel heights (m), all
measured from static equilibrium. Corner i sits at (x_i, y_i) = (±l, ±t)
(x forward, y left), so the body above it moves by z + y_i φ − x_i θ
(small angles). Each corner has a spring k_i, a damper c_i and a parallel
inerter b_i between wheel and body, and a linear tyre k_t,i to the road:

    F_i = k_i δ_i + c_i δ̇_i + b_i δ̈_i,   δ_i = z_u,i − z_s,i,
    (M₀ + Sᵀ B S) q̈ + Sᵀ C S q̇ + (Sᵀ K S + E K_t Eᵀ) q = E K_t z_g,

with S = [−G | I] mapping q to the deflections δ. The inerter enters the
mass matrix, so the model is linear and has the state-space form of
:func:`state_space` whenever c and b are constant.

A controller is a callable ``controller(t, corner) -> (c, b)`` given a
:class:`CornerState`; it returns per-corner damping (N·s/m) and inertance
(kg), each broadcastable to (n_batch, 4). It is called once per step and its
settings are held over the step (all Dormand–Prince stages). Because an
acceleration-based law would otherwise be an algebraic loop, the relative
acceleration it sees is the one recorded at the previous output sample
(zero at t = 0).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from itertools import pairwise
from typing import Any

import numpy as np

from dihw.errors import InputError
from dihw.vehicle.dp5 import DP5_C, dp5_step
from dihw.vehicle.full_car_roads import TrackRoad

__all__ = [
    "CORNERS",
    "Controller",
    "CornerState",
    "FullCar",
    "FullCarResult",
    "LinearFullCar",
    "corner_geometry",
    "dp5_step",
    "full_car_from_mapping",
    "load_full_car",
    "road_function",
    "simulate_full_car",
    "state_space",
]

#: Wheel order used by every per-corner array.
CORNERS: tuple[str, ...] = ("FL", "FR", "RL", "RR")
GRAVITY = 9.80665  # m/s²

def _check(name: str, value: Any, *, positive: bool | None = True) -> np.ndarray:
    """Finite array; ``positive`` True: > 0, False: ≥ 0, None: any sign."""
    arr = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(arr)):
        raise InputError(name, value, "must be finite")
    if positive is None:
        return arr
    if positive and np.any(arr <= 0):
        raise InputError(name, value, "must be positive")
    if not positive and np.any(arr < 0):
        raise InputError(name, value, "must not be negative")
    return arr


def _per_corner(name: str, value: Any, *, positive: bool) -> np.ndarray:
    arr = _check(name, value, positive=positive)
    arr = np.broadcast_to(arr, (4,)) if arr.ndim == 0 else arr
    if arr.shape != (4,):
        raise InputError(name, value, "expected a scalar or 4 values (FL, FR, RL, RR)")
    return np.array(arr, dtype=float)


@dataclass(frozen=True, eq=False)
class FullCar:
    """Parameters of the 7-DOF ride model (SI units).

    Parameters
    ----------
    m_s : float
        Sprung mass, kg.
    I_x, I_y, I_z : float
        Roll, pitch and yaw inertia of the sprung body, kg·m² (I_z is used by
        the handling model only, as the whole car's yaw inertia).
    m_u, k, c, b, k_t : array_like, shape (4,)
        Per corner (FL, FR, RL, RR): unsprung mass (kg), spring (N/m),
        damper (N·s/m), parallel inertance (kg), tyre stiffness (N/m).
    half_track : float
        Half of the front track, m (and of the rear one unless ``half_track_rear``).
    l_f, l_r : float
        Distances of the front and rear axles from the sprung centre of mass, m.
    h_cg : float, optional
        Height of the sprung centre of mass above the ground, m (handling only).
    half_track_rear : float, optional
        Half of the rear track, m, when it differs from the front.
    """

    m_s: float
    I_x: float
    I_y: float
    I_z: float
    m_u: np.ndarray
    k: np.ndarray
    c: np.ndarray
    b: np.ndarray
    k_t: np.ndarray
    half_track: float
    l_f: float
    l_r: float
    h_cg: float | None = None
    half_track_rear: float | None = None

    def __post_init__(self) -> None:
        for name in ("m_s", "I_x", "I_y", "I_z", "half_track", "l_f", "l_r"):  # > 0
            object.__setattr__(self, name, float(_check(f"full_car.{name}", getattr(self, name))))
        for name, positive in (("m_u", True), ("k", True), ("c", False), ("b", False),
                               ("k_t", True)):
            arr = _per_corner(f"full_car.{name}", getattr(self, name), positive=positive)
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        if self.h_cg is not None:
            object.__setattr__(self, "h_cg",
                               float(_check("full_car.h_cg", self.h_cg, positive=False)))
        if self.half_track_rear is not None:
            object.__setattr__(self, "half_track_rear",
                               float(_check("full_car.half_track_rear", self.half_track_rear)))

    @classmethod
    def from_axles(cls, *, m_s: float, I_x: float, I_y: float, I_z: float, m_uf: float,
                   m_ur: float, k_f: float, k_r: float, c_f: float, c_r: float, k_t: float,
                   half_track: float, l_f: float, l_r: float, b_f: float = 0.0,
                   b_r: float = 0.0, h_cg: float | None = None,
                   half_track_rear: float | None = None) -> FullCar:
        """Build a left/right symmetric car from front and rear axle values (SI)."""
        def pair(front: float, rear: float) -> list[float]:
            return [front, front, rear, rear]

        return cls(m_s=m_s, I_x=I_x, I_y=I_y, I_z=I_z, m_u=pair(m_uf, m_ur), k=pair(k_f, k_r),
                   c=pair(c_f, c_r), b=pair(b_f, b_r), k_t=pair(k_t, k_t),
                   half_track=half_track, l_f=l_f, l_r=l_r, h_cg=h_cg,
                   half_track_rear=half_track_rear)

    def replace(self, **changes: Any) -> FullCar:
        """A copy with some fields changed."""
        fields = {name: getattr(self, name) for name in self.__dataclass_fields__}
        unknown = set(changes) - set(fields)
        if unknown:
            raise InputError("full_car", sorted(unknown), "unknown parameter names")
        fields.update(changes)
        return FullCar(**fields)

    # --- assembled matrices ----------------------------------------------------
    @property
    def wheelbase(self) -> float:
        """l_f + l_r, m."""
        return self.l_f + self.l_r

    @property
    def geometry(self) -> np.ndarray:
        """G (4, 3): body corner heights = G (z, φ, θ)."""
        return corner_geometry(self.half_track, self.l_f, self.l_r, self.half_track_rear)

    @property
    def deflection_map(self) -> np.ndarray:
        """S (4, 7): suspension deflections δ = z_u − z_s = S q."""
        return np.hstack([-self.geometry, np.eye(4)])

    def mass_matrix(self, b: Any = None) -> np.ndarray:
        """M₀ + Sᵀ diag(b) S, (..., 7, 7), kg and kg·m²; ``b`` defaults to the car's."""
        b = self.b if b is None else np.asarray(b, dtype=float)
        m0 = np.diag([self.m_s, self.I_x, self.I_y, *self.m_u])
        s = self.deflection_map
        return m0 + np.einsum("ji,...j,jk->...ik", s, b, s)

    def damping_matrix(self, c: Any = None) -> np.ndarray:
        """Sᵀ diag(c) S, (..., 7, 7); ``c`` defaults to the car's."""
        c = self.c if c is None else np.asarray(c, dtype=float)
        s = self.deflection_map
        return np.einsum("ji,...j,jk->...ik", s, c, s)

    def stiffness_matrix(self) -> np.ndarray:
        """Sᵀ diag(k) S + E diag(k_t) Eᵀ, (7, 7), N/m and N·m/rad."""
        s = self.deflection_map
        kt = np.zeros((7, 7))
        kt[3:, 3:] = np.diag(self.k_t)
        return s.T @ np.diag(self.k) @ s + kt

    def road_matrix(self) -> np.ndarray:
        """E diag(k_t), (7, 4): generalised force per metre of road height, N/m."""
        e = np.zeros((7, 4))
        e[3:, :] = np.diag(self.k_t)
        return e

    def static_equilibrium(self, g: float = GRAVITY) -> dict[str, np.ndarray]:
        """Deflections and forces under gravity, measured from the unloaded springs.

        Returns
        -------
        dict
            ``q`` (7,) static coordinates (m, rad), ``spring_force`` (4,) N
            compressive, ``tyre_load`` (4,) N.
        """
        weight = -g * np.array([self.m_s, 0.0, 0.0, *self.m_u])
        q = np.linalg.solve(self.stiffness_matrix(), weight)
        return {"q": q, "spring_force": self.k * (self.deflection_map @ q),
                "tyre_load": -self.k_t * q[3:]}

    def modal_frequencies(self) -> tuple[np.ndarray, np.ndarray]:
        """Undamped natural frequencies (Hz, ascending) and mass-normalised mode shapes (7, 7)."""
        from scipy.linalg import eigh

        lam, modes = eigh(self.stiffness_matrix(), self.mass_matrix())
        return np.sqrt(lam) / (2.0 * math.pi), modes


def corner_geometry(half_track: float, l_f: float, l_r: float,
                    half_track_rear: float | None = None) -> np.ndarray:
    """Rows (1, y_i, −x_i) of the corners FL, FR, RL, RR, (4, 3); lengths in m.

    Parameters
    ----------
    half_track : float
        Half of the front track, m: the front corners are at y = ±half_track
        (y left); also the rear one unless ``half_track_rear`` is given.
    l_f : float
        Distance from the sprung centre of mass forward to the front axle, m.
    l_r : float
        Distance from the sprung centre of mass back to the rear axle, m.
    half_track_rear : float, optional
        Half of the rear track, m, when it differs from the front.

    Returns
    -------
    numpy.ndarray
        G, (4, 3): the body height above corner i is G[i] · (z, φ, θ) with
        heave z (m), roll φ and pitch θ (rad); the first column is 1, the
        others are lengths in m.
    """
    t_r = half_track if half_track_rear is None else half_track_rear
    x = np.array([l_f, l_f, -l_r, -l_r])
    y = np.array([half_track, -half_track, t_r, -t_r])
    return np.column_stack([np.ones(4), y, -x])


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
Controller = Callable[[float, CornerState], tuple[Any, Any]]


def road_function(road: Any, n_samples: int, dt: float,
                  wheelbase: float | None = None) -> Callable[[float], np.ndarray]:
    """Turn a road input into z_g(t) -> (n_batch, 4) heights, m.

    Parameters
    ----------
    road : None, TrackRoad, callable or array_like
        ``None`` (flat), a :class:`~dihw.vehicle.full_car_roads.TrackRoad`
        (two road profiles at a speed, rear wheels delayed by wheelbase/speed),
        a callable ``t -> (4,) or (n_batch, 4)``, or heights sampled at the
        simulation step, shape (n, 4) or (n_batch, n, 4), row j at t = j dt
        (linear in between); n must be at least ``n_samples``. Wheels are
        always the last axis, order FL, FR, RL, RR.
    n_samples : int
        Number of output samples (steps + 1).
    dt : float
        Step, s.
    wheelbase : float, optional
        Front-to-rear axle distance, m; needed for a ``TrackRoad``.

    Returns
    -------
    callable
        ``z_g(t)``, heights (1 or n_batch, 4), m.
    """
    if road is None:
        return lambda t: np.zeros((1, 4))
    if isinstance(road, TrackRoad):
        if wheelbase is None:
            raise InputError("wheelbase", None, "a TrackRoad needs the car's wheelbase")
        road.heights(np.array([0.0, (n_samples - 1) * dt]), wheelbase)  # covers the run?
        return lambda t: road.heights(t, wheelbase)[None]
    if callable(road):
        def call(t: float) -> np.ndarray:
            z = np.asarray(road(t), dtype=float)
            return z.reshape(1, 4) if z.ndim == 1 else z
        z0 = call(0.0)
        if z0.shape[-1] != 4 or z0.ndim != 2:
            raise InputError("road", f"callable returning shape {np.shape(road(0.0))}",
                             "must return 4 heights (FL, FR, RL, RR) or (n_batch, 4)")
        return call
    z = np.asarray(road, dtype=float)
    if z.ndim == 2 and z.shape[0] == 4 and z.shape[1] != 4:
        raise InputError("road", f"array of shape {z.shape}",
                         "is wheels × time; pass its transpose, shape (n_samples, 4)")
    if z.ndim == 2:
        z = z[None]
    if z.ndim != 3 or z.shape[-1] != 4:
        raise InputError("road", f"array of shape {np.shape(road)}",
                         "expected (n_samples, 4) or (n_batch, n_samples, 4) heights, m")
    if not np.all(np.isfinite(z)):
        raise InputError("road", "array", "contains non-finite heights")
    if z.shape[1] < n_samples:
        raise InputError("road", f"{z.shape[1]} samples",
                         f"is shorter than the simulation ({n_samples} samples at dt = {dt:g} s)")
    n_last = z.shape[1] - 1

    def interp(t: float) -> np.ndarray:
        s = t / dt
        j = min(math.floor(s + 1e-9), n_last - 1)
        w = s - j
        return (1.0 - w) * z[:, j] + w * z[:, j + 1]

    return interp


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

    def summary(self) -> dict[str, Any]:
        """RMS and peak values over the whole run (first batch member), SI units."""
        def rms(x: np.ndarray) -> np.ndarray:
            return np.sqrt(np.mean(x**2, axis=0))

        return {
            "rms_heave_acceleration_m_s2": float(rms(self.qdd[0, :, 0])),
            "rms_roll_acceleration_rad_s2": float(rms(self.qdd[0, :, 1])),
            "rms_pitch_acceleration_rad_s2": float(rms(self.qdd[0, :, 2])),
            "peak_roll_rad": float(np.max(np.abs(self.q[0, :, 1]))),
            "peak_pitch_rad": float(np.max(np.abs(self.q[0, :, 2]))),
            "rms_tyre_load_N": dict(zip(CORNERS, rms(self.tyre_load[0]).tolist(), strict=True)),
            "rms_deflection_m": dict(zip(CORNERS, rms(self.deflection[0]).tolist(), strict=True)),
        }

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


def simulate_full_car(car: FullCar, road: Any = None, duration: float = 5.0, dt: float = 1e-3,
                      *, controller: Controller | None = None, c: Any = None, b: Any = None,
                      x0: Any = None, method: str = "dp5", rtol: float = 1e-8) -> FullCarResult:
    """Simulate the 7-DOF ride model with fixed-step Dormand–Prince 5.

    Parameters
    ----------
    car : FullCar
        The car.
    road : None, TrackRoad, callable or array_like
        Road heights under FL, FR, RL, RR, m (see :func:`road_function`). A
        :class:`~dihw.vehicle.full_car_roads.TrackRoad` is evaluated exactly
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

    Returns
    -------
    FullCarResult
    """
    duration = float(_check("duration", duration))
    dt = float(_check("dt", dt))
    n_steps = round(duration / dt)
    if n_steps < 1 or abs(n_steps * dt - duration) > 1e-9 * max(duration, 1.0):
        raise InputError("duration", duration, f"must be a positive multiple of dt = {dt:g} s")
    c_des = car.c if c is None else _check("c", c, positive=False)
    b_des = car.b if b is None else _check("b", b, positive=False)
    for name, arr in (("c", c_des), ("b", b_des)):
        if arr.ndim == 0 or arr.shape[-1] != 4 or arr.ndim > 2:
            raise InputError(name, arr.tolist(), "expected shape (4,) or (n_batch, 4)")
    n = n_steps + 1
    zg = road_function(road, n, dt, car.wheelbase)
    if isinstance(road, TrackRoad):  # exact heights at every DP5 stage, (n - 1, 6, 1, 4)
        stage_z = road.stage_heights(car.wheelbase, dt, n_steps)[:, :, None, :]
        samples = np.concatenate([stage_z[:, 0], stage_z[-1:, -1]])
    else:
        stage_z = None
        samples = np.stack([zg(j * dt) for j in range(n)])  # (n, 1 or n_batch, 4)
    n_batch = _batch_size(c_des, b_des, x0, samples[0] if samples.shape[1] > 1 else None)
    x = np.zeros((n_batch, 14)) if x0 is None else np.broadcast_to(
        _check("x0", x0, positive=None), (n_batch, 14)).copy()

    kmat = car.stiffness_matrix()
    emat = car.road_matrix()
    s_map = car.deflection_map
    geo = car.geometry
    c_now = np.broadcast_to(c_des, (n_batch, 4)).copy()
    b_now = np.broadcast_to(b_des, (n_batch, 4)).copy()

    s_t = s_map.T

    def operator(bb: np.ndarray) -> np.ndarray:
        """M⁻¹ [−K | E K_t | −Sᵀ], (n_batch, 7, 15): acts on (q, z_g, c ⊙ S q̇)."""
        minv = np.linalg.inv(car.mass_matrix(bb))
        return np.concatenate([-minv @ kmat, minv @ emat, -minv @ s_t], axis=2)

    op = operator(b_now)

    def rhs_at(z: np.ndarray, xs: np.ndarray) -> np.ndarray:
        q, qd = xs[:, :7], xs[:, 7:]
        stacked = np.concatenate([q, np.broadcast_to(z, (n_batch, 4)), c_now * (qd @ s_t)],
                                 axis=1)
        return np.concatenate([qd, np.einsum("bij,bj->bi", op, stacked)], axis=1)

    def stage_road(j: int, i: int) -> np.ndarray:
        return zg((j + DP5_C[i]) * dt) if stage_z is None else stage_z[j, i]

    if method not in ("dp5", "adaptive"):
        raise InputError("method", method, "expected 'dp5' or 'adaptive'")
    if method == "adaptive":
        if controller is not None:
            raise InputError("method", method, "a per-step controller needs method='dp5'")
        return _run_adaptive(car, lambda t, xs: rhs_at(zg(t), xs), c_now, b_now, x, zg, n, dt,
                             rtol)
    if controller is None and not callable(road):
        return _run_linear_map(car, op, c_now, b_now, x, samples, stage_z, dt)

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
            state = CornerState(rel_disp=q[:, 3:] - zs, rel_vel=qd[:, 3:] - zsd,
                                rel_acc=wheel_acc_prev - body_acc_prev, body_vel=zsd,
                                wheel_vel=qd[:, 3:], body_disp=zs, wheel_disp=q[:, 3:],
                                body_acc=body_acc_prev, wheel_acc=wheel_acc_prev, road=z_now)
            cc, bb = controller(t, state)
            cc = np.broadcast_to(np.asarray(cc, dtype=float), (n_batch, 4))
            bb = np.broadcast_to(np.asarray(bb, dtype=float), (n_batch, 4))
            if not (np.min(cc) >= 0 and np.min(bb) >= 0 and np.isfinite(np.sum(cc + bb))):
                raise InputError("controller", f"c={cc.min():g}, b={bb.min():g} at t={t:g}",
                                 "must return finite, non-negative damping and inertance")
            c_now = cc
            if not np.array_equal(bb, b_now):
                b_now = bb.copy()
                op = operator(b_now)
        k1 = rhs_at(z_now, x)
        out_x[j], out_a[j], out_c[j], out_b[j] = x, k1[:, 7:], c_now, b_now
        body_acc_prev, wheel_acc_prev = k1[:, 7:10] @ geo.T, k1[:, 10:]
        if j < n - 1:
            # stage 0 is the sample itself: reuse k1
            x = dp5_step(lambda i, xs, j=j, k1=k1: k1 if i == 0 else rhs_at(stage_road(j, i), xs),
                         x, dt)
    t_grid = np.arange(n) * dt
    road_hist = np.broadcast_to(samples, (n, n_batch, 4)).transpose(1, 0, 2)
    out_x, out_a = out_x.transpose(1, 0, 2), out_a.transpose(1, 0, 2)
    return FullCarResult(t=t_grid, q=out_x[..., :7], qd=out_x[..., 7:], qdd=out_a,
                         road=road_hist, c=out_c.transpose(1, 0, 2),
                         b=out_b.transpose(1, 0, 2), car=car)


def _run_adaptive(car: FullCar, rhs: Callable[[float, np.ndarray], np.ndarray], c: np.ndarray,
                  b: np.ndarray, x: np.ndarray, zg: Callable[[float], np.ndarray], n: int,
                  dt: float, rtol: float) -> FullCarResult:
    """The whole batch as one system through scipy's DOP853, sampled on the output grid."""
    from scipy.integrate import solve_ivp

    from dihw.errors import SolverError

    n_batch = x.shape[0]
    t_grid = np.arange(n) * dt
    sol = solve_ivp(lambda t, y: rhs(t, y.reshape(n_batch, 14)).ravel(), (0.0, t_grid[-1]),
                    x.ravel(), method="DOP853", t_eval=t_grid, rtol=rtol, atol=1e-6 * rtol,
                    max_step=0.05)
    if not sol.success:
        raise SolverError(f"adaptive full-car integration failed: {sol.message}")
    xs = sol.y.T.reshape(n, n_batch, 14)
    acc = np.stack([rhs(t, xk)[:, 7:] for t, xk in zip(t_grid, xs, strict=True)])
    road = np.stack([np.broadcast_to(zg(t), (n_batch, 4)) for t in t_grid], axis=1)
    xs, acc = xs.transpose(1, 0, 2), acc.transpose(1, 0, 2)
    return FullCarResult(t=t_grid, q=xs[..., :7], qd=xs[..., 7:], qdd=acc, road=road,
                         c=np.broadcast_to(c[:, None, :], (n_batch, n, 4)),
                         b=np.broadcast_to(b[:, None, :], (n_batch, n, 4)), car=car)


def _apply_over_time(mat: np.ndarray, series: np.ndarray) -> np.ndarray:
    """out[k, b] = mat[b] @ series[k, b] for (n_batch, i, j) and (n, n_batch, j), via BLAS."""
    return np.matmul(mat, series.transpose(1, 2, 0)).transpose(2, 0, 1)


def _run_linear_map(car: FullCar, op: np.ndarray, c: np.ndarray, b: np.ndarray, x: np.ndarray,
                    samples: np.ndarray, stage_z: np.ndarray | None, dt: float) -> FullCarResult:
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
    gam = [dp5_step(lambda i, m, k=k: a @ m + (bu if i == k else 0.0), np.zeros(bu.shape), dt)
           for k in range(6)]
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
    return FullCarResult(t=np.arange(n) * dt, q=out_x[..., :7], qd=out_x[..., 7:], qdd=out_a,
                         road=np.broadcast_to(samples.transpose(1, 0, 2), (n_batch, n, 4)),
                         c=np.broadcast_to(c[:, None, :], (n_batch, n, 4)),
                         b=np.broadcast_to(b[:, None, :], (n_batch, n, 4)), car=car)


# --- design files ---------------------------------------------------------------
def _full_car_model() -> type:
    from dihw.io.schema import FrozenModel, Quantity

    class FullCarFile(FrozenModel):
        m_s: Quantity("mass")
        I_x: Quantity("inertia")
        I_y: Quantity("inertia")
        I_z: Quantity("inertia")
        m_uf: Quantity("mass")
        m_ur: Quantity("mass")
        k_f: Quantity("stiffness")
        k_r: Quantity("stiffness")
        c_f: Quantity("damping")
        c_r: Quantity("damping")
        k_t: Quantity("stiffness")
        half_track: Quantity("length") | None = None
        t_f: Quantity("length") | None = None
        t_r: Quantity("length") | None = None
        l_f: Quantity("length")
        l_r: Quantity("length")
        b_f: Quantity("mass") = 0.0
        b_r: Quantity("mass") = 0.0
        h_cg: Quantity("length") | None = None

    return FullCarFile


def full_car_from_mapping(data: Any, where: str = "full_car") -> FullCar:
    """Build a :class:`FullCar` from a ``[full_car]`` table (numbers SI or unit strings).

    Keys: m_s, I_x, I_y, I_z, m_uf, m_ur, k_f, k_r, c_f, c_r, k_t, l_f, l_r,
    half_track (both axles) or t_f and t_r (front and rear half tracks, which
    take precedence), and optionally b_f, b_r (parallel inertance, kg) and
    h_cg (m).

    Parameters
    ----------
    data : dict
        The ``[full_car]`` mapping: masses (kg), inertias (kg·m²),
        stiffnesses (N/m), damping (N·s/m), lengths (m), as SI numbers or
        unit strings.
    where : str
        Location named in error messages, e.g. "car.toml:full_car".

    Returns
    -------
    FullCar
        A left/right symmetric car built with :meth:`FullCar.from_axles`.

    Raises
    ------
    InputError
        For an unknown or missing key, a bad value or unit, a negative c_f,
        c_r, b_f, b_r or h_cg, a non-positive other value, or no track width.
    """
    from dihw.io.schema import validate

    model = validate(_full_car_model(), data, where)
    values = model.model_dump()
    for key, value in values.items():
        if value is None:
            continue
        if key in ("c_f", "c_r", "b_f", "b_r", "h_cg"):
            if value < 0:
                raise InputError(f"{where}.{key}", value, "must not be negative")
        elif value <= 0:
            raise InputError(f"{where}.{key}", value, "must be positive")
    t_f = values.pop("t_f") or values["half_track"]
    t_r = values.pop("t_r") or values["half_track"]
    if t_f is None or t_r is None:
        raise InputError(f"{where}.half_track", None, "give half_track, or both t_f and t_r")
    values.update(half_track=t_f, half_track_rear=None if t_r == t_f else t_r)
    return FullCar.from_axles(**values)


def load_full_car(path: Any) -> FullCar:
    """Read the ``[full_car]`` table of a TOML design file into a :class:`FullCar`.

    Parameters
    ----------
    path : str or os.PathLike
        The TOML design file (keys as in :func:`full_car_from_mapping`).

    Returns
    -------
    FullCar
        The car, SI units.

    Raises
    ------
    InputError
        If the file is missing or not TOML, has no ``[full_car]`` table, or a
        value is bad.
    """
    from dihw.io.toml_file import load_toml

    data = load_toml(path)
    if "full_car" not in data:
        raise InputError("file", str(path), "has no [full_car] table")
    return full_car_from_mapping(data["full_car"], where=f"{path}:full_car")


# --- exact linear answers -------------------------------------------------------
@dataclass(frozen=True, eq=False)
class LinearFullCar:
    """ẋ = A x + B z_g, y = C x + D z_g with x = (q, q̇) (14) and z_g the 4 road heights, m.

    Attributes
    ----------
    A, B, C, D : numpy.ndarray
        State-space matrices (SI).
    outputs : tuple of str
        Names (with units) of the rows of y: heave/roll/pitch accelerations,
        the four deflections δ (m), the four dynamic tyre loads (N), heave (m),
        roll and pitch (rad).
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    outputs: tuple[str, ...]

    def transfer(self, omega: Any) -> np.ndarray:
        """Frequency response H(jω) = C (jωI − A)⁻¹ B + D, (n_freq, n_out, 4), at ω (rad/s)."""
        w = np.atleast_1d(np.asarray(omega, dtype=float))
        eye = np.eye(self.A.shape[0])
        res = np.linalg.solve(1j * w[:, None, None] * eye - self.A, self.B)
        return self.C @ res + self.D

    def stationary_covariance(self, intensity: Any, omega_c: float) -> np.ndarray:
        """Output covariance under road heights from filtered white noise.

        Each road height obeys ż_g = −ω_c z_g + w with w white, two-sided
        intensity matrix ``intensity`` (4, 4), m²/s (so road velocity has
        intensity W above ω_c, the ISO 8608 n⁻² road for W = 2π² n0² G_d(n0) V).
        Solves A P + P Aᵀ + B_w W B_wᵀ = 0 for the augmented system.

        Parameters
        ----------
        intensity : array_like
            W, (4, 4) or a scalar for independent wheels, m²/s.
        omega_c : float
            Cut-off of the shaping filter, rad/s (> 0).

        Returns
        -------
        numpy.ndarray
            Covariance of the outputs, (n_out, n_out), SI.
        """
        from scipy.linalg import solve_continuous_lyapunov

        w = np.asarray(intensity, dtype=float)
        w = w * np.eye(4) if w.ndim == 0 else w
        if w.shape != (4, 4) or not np.allclose(w, w.T) or np.any(np.linalg.eigvalsh(w) < -1e-15):
            raise InputError("intensity", w.tolist(), "must be a symmetric PSD (4, 4) matrix")
        omega_c = float(_check("omega_c", omega_c))
        n = self.A.shape[0]
        a = np.block([[self.A, self.B], [np.zeros((4, n)), -omega_c * np.eye(4)]])
        bw = np.vstack([np.zeros((n, 4)), np.eye(4)])
        p = solve_continuous_lyapunov(a, -bw @ w @ bw.T)
        c = np.hstack([self.C, self.D])
        return c @ p @ c.T

    def delayed_road_covariance(self, intensity: float, omega_c: float, delay: float,
                                track_correlation: float = 0.0,
                                epsrel: float = 1e-9) -> np.ndarray:
        """Output covariance under two road tracks with the rear wheels delayed.

        Left and right tracks are filtered white noise as in
        :meth:`stationary_covariance` (intensity W, cut-off ω_c) with a
        frequency-independent coherence ρ; the rear wheels see the front
        wheels' road ``delay`` seconds later (wheelbase / speed). A delay has
        no finite state space, so this integrates the exact spectrum,
        σ² = (1/π) ∫₀^∞ Re(H S_u Hᴴ) dω with S_u = W/(ω² + ω_c²) ·
        [[R, e^{jωτ} R], [e^{−jωτ} R, R]], R = [[1, ρ], [ρ, 1]], adaptively.

        Parameters
        ----------
        intensity : float
            W of each track, m²/s.
        omega_c : float
            Shaping-filter cut-off, rad/s.
        delay : float
            Rear-wheel delay τ, s (≥ 0).
        track_correlation : float
            Coherence ρ of left and right tracks, in [−1, 1].
        epsrel : float
            Relative tolerance of the quadrature.

        Returns
        -------
        numpy.ndarray
            Covariance of the outputs, (n_out, n_out), SI.
        """
        from scipy.integrate import quad_vec

        w_int = float(_check("intensity", intensity, positive=False))
        omega_c = float(_check("omega_c", omega_c))
        delay = float(_check("delay", delay, positive=False))
        rho = float(_check("track_correlation", track_correlation, positive=None))
        if abs(rho) > 1:
            raise InputError("track_correlation", rho, "must lie in [-1, 1]")
        coh = np.array([[1.0, rho], [rho, 1.0]])

        def integrand(omega: float) -> np.ndarray:
            h = self.transfer(omega)[0]
            shift = np.exp(1j * omega * delay)
            s_u = np.block([[coh, shift * coh], [np.conj(shift) * coh, coh]])
            return (h @ s_u @ h.conj().T).real * (w_int / (omega**2 + omega_c**2) / math.pi)

        edges = [0.0, omega_c, 10.0, 100.0, 1000.0, np.inf]
        return sum(quad_vec(integrand, a, b, epsrel=epsrel, epsabs=0.0, limit=2000)[0]
                   for a, b in pairwise(edges))


def state_space(car: FullCar) -> LinearFullCar:
    """The passive (constant c, b) 7-DOF model in state-space form.

    Parameters
    ----------
    car : FullCar
        The car; its own per-corner damping c (N·s/m) and inertance b (kg)
        are held constant.

    Returns
    -------
    LinearFullCar
        ẋ = A x + B z_g, y = C x + D z_g with x = (q, q̇) and the outputs
        named in ``outputs``.
    """
    minv = np.linalg.inv(car.mass_matrix())
    kmat, cmat, emat = car.stiffness_matrix(), car.damping_matrix(), car.road_matrix()
    a = np.block([[np.zeros((7, 7)), np.eye(7)], [-minv @ kmat, -minv @ cmat]])
    b = np.vstack([np.zeros((7, 4)), minv @ emat])
    s = car.deflection_map
    c_rows = [a[7:10], np.hstack([s, np.zeros((4, 7))]),
              np.hstack([np.zeros((4, 3)), -np.diag(car.k_t), np.zeros((4, 7))]),
              np.eye(3, 14)]
    d_rows = [b[7:10], np.zeros((4, 4)), np.diag(car.k_t), np.zeros((3, 4))]
    names = ("heave_acceleration_m_s2", "roll_acceleration_rad_s2", "pitch_acceleration_rad_s2",
             *(f"deflection_{k}_m" for k in CORNERS), *(f"tyre_load_{k}_N" for k in CORNERS),
             "heave_m", "roll_rad", "pitch_rad")
    return LinearFullCar(A=a, B=b, C=np.vstack(c_rows), D=np.vstack(d_rows), outputs=names)

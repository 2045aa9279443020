"""Road profiles of :mod:`dihw.vehicle.roads` under the four wheels of the full car.

A :class:`TrackRoad` is a left and a right track driven over at a constant
speed V: the front wheels are at x = V t, the rear ones at x = V t − L, so
they see the front wheels' road L/V later (L = l_f + l_r, the car's
wheelbase). The full-car models take per-wheel heights with the wheels on
the *last* axis, (..., 4) in the order FL, FR, RL, RR, while
:func:`dihw.vehicle.roads.wheel_inputs` puts them first, (4, ...):
:func:`wheels_last` is the one place where that axis is moved.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from dihw.errors import InputError
from dihw.resources import time_grid_steps
from dihw.units import to_si
from dihw.vehicle.dp5 import DP5_C
from dihw.vehicle.road_schema import ROAD_SPECS, build_road, parse_road
from dihw.vehicle.roads import Road, StepRoad, track_pair, wheel_inputs, wheel_stage_inputs

__all__ = [
    "INPUT_TYPES",
    "ROAD_TYPES",
    "WHEEL_SETS",
    "TrackRoad",
    "road_function",
    "road_input",
    "sample_positions",
    "stage_positions",
    "track_road",
    "wheels_last",
]

#: Road types :func:`track_road` builds (the one road schema,
#: :mod:`dihw.vehicle.road_schema`).
ROAD_TYPES = tuple(ROAD_SPECS)
_RANDOM = ("iso", "noise")
#: Inputs :func:`road_input` builds: time-based step or sine on some wheels, or a profile road.
INPUT_TYPES = ("step", "sine", "bump", "pothole", "iso", "noise")
#: Named sets of wheels (indices into FL, FR, RL, RR) for the time-based inputs.
WHEEL_SETS: dict[str, list[int]] = {
    "all": [0, 1, 2, 3],
    "front": [0, 1],
    "rear": [2, 3],
    "left": [0, 2],
    "right": [1, 3],
    "warp": [0, 3],
    "FL": [0],
    "FR": [1],
    "RL": [2],
    "RR": [3],
}
_WHEEL_INPUT_KEYS = {
    "step": {"height": "length", "t_start": "time"},
    "sine": {"height": "length", "t_start": "time", "frequency": "frequency"},
}


def wheels_last(heights: Any) -> np.ndarray:
    """Move the wheel axis of roads' (4, ...) heights to the end, (..., 4), m.

    Parameters
    ----------
    heights : array_like
        Heights with the wheels (FL, FR, RL, RR) first, as
        :func:`~dihw.vehicle.roads.wheel_inputs` returns them, m.

    Returns
    -------
    numpy.ndarray
        The same heights with the wheels last, the full car's convention, m.
    """
    heights = np.asarray(heights, dtype=float)
    if heights.ndim == 0 or heights.shape[0] != 4:
        raise InputError(
            "heights", f"array of shape {heights.shape}", "expected the wheels first, (4, ...)"
        )
    return np.moveaxis(heights, 0, -1)


@dataclass(frozen=True)
class TrackRoad:
    """Left and right road tracks driven over at a constant speed (rear wheels delayed L/V).

    Parameters
    ----------
    left : Road
        Profile under the left wheels (FL, RL), z_g(x) in m.
    right : Road
        Profile under the right wheels (FR, RR), z_g(x) in m.
    speed : float
        Forward speed V, m/s (> 0).
    """

    left: Road
    right: Road
    speed: float = 20.0

    def __post_init__(self) -> None:
        for name in ("left", "right"):
            if not isinstance(getattr(self, name), Road):
                raise InputError(
                    f"road.{name}",
                    type(getattr(self, name)).__name__,
                    "expected a dihw.vehicle.roads.Road",
                )
        if not (isinstance(self.speed, int | float) and np.isfinite(self.speed) and self.speed > 0):
            raise InputError("road.speed", self.speed, "must be a positive speed in m/s")

    def heights(self, t: Any, wheelbase: float) -> np.ndarray:
        """Heights under FL, FR, RL, RR at times ``t`` (s), shape (*t.shape, 4), m.

        Parameters
        ----------
        t : array_like
            Times, s, any shape.
        wheelbase : float
            Front-to-rear axle distance L, m: the rear wheels lag by L/V.

        Returns
        -------
        numpy.ndarray
            Heights, m, wheels last.
        """
        return wheels_last(wheel_inputs(self.left, self.right, t, self.speed, wheelbase))

    def stage_heights(self, wheelbase: float, dt: float, steps: int) -> np.ndarray:
        """Heights at the Dormand–Prince stage times t_j + c_i dt, (steps, 6, 4), m.

        Parameters
        ----------
        wheelbase : float
            Front-to-rear axle distance L, m.
        dt : float
            Step, s.
        steps : int
            Number of steps j = 0 .. steps − 1.

        Returns
        -------
        numpy.ndarray
            Heights, m: [j, i, wheel] at t = (j + c_i) dt, c_i the DP5 stage fractions.
        """
        return wheels_last(
            wheel_stage_inputs(
                self.left,
                self.right,
                speed=self.speed,
                wheelbase=wheelbase,
                dt=dt,
                steps=steps,
                stage_fractions=DP5_C,
            )
        )


def track_road(spec: Mapping[str, Any], *, duration: float = 5.0) -> TrackRoad:
    """A :class:`TrackRoad` from a road mapping (the ``--road``/``--road-param`` form).

    ``type`` is one of :data:`ROAD_TYPES`; the keys are those of the one road schema,
    :mod:`dihw.vehicle.road_schema` (step: height, position; bump: height, length,
    position; pothole: depth, length, position; iso: class, convention, seed, count,
    n_min, n_max; noise: class, convention, seed, n_c, dx, start, length; every type:
    ``speed``, forward speed, m/s, default 20), plus the two-track keys:

    * ``correlation`` (iso, noise): coherence of the left and right tracks in
      [0, 1] (default 0, independent; 1 is the same profile on both);
    * ``track`` (step, bump, pothole): ``both`` (default), ``left`` or
      ``right``, the side that carries the obstacle (the other one is flat).

    Parameters
    ----------
    spec : mapping
        The road mapping; values SI numbers or unit strings.
    duration : float
        Simulated time, s; only sets the default length of a noise road.

    Returns
    -------
    TrackRoad
        The two tracks and the speed.

    Raises
    ------
    InputError
        For an unknown type or key, or a bad value.
    """
    spec = dict(spec)
    side = spec.pop("track", None)
    correlation = spec.pop("correlation", None)
    road = parse_road(spec)
    speed = road.speed if road.speed is not None else 20.0
    if road.type in _RANDOM:
        if side is not None:
            raise InputError(
                "road.track",
                side,
                f"only for step, bump and pothole "
                f"roads; a {road.type} road has two tracks (use correlation)",
            )
        try:
            correlation = float(0.0 if correlation is None else correlation)
        except (TypeError, ValueError) as exc:
            raise InputError("road.correlation", correlation, f"must be a number ({exc})") from None
        left, right = track_pair(
            lambda s: build_road(
                road.model_copy(update={"seed": s}), speed=speed, duration=duration
            ),
            correlation,
            road.seed,
        )
        return TrackRoad(left, right, speed)
    if correlation is not None:
        raise InputError(
            "road.correlation",
            correlation,
            f"only for iso and noise roads; a {road.type} road uses track=both|left|right",
        )
    side = "both" if side is None else side
    if side not in ("both", "left", "right"):
        raise InputError("road.track", side, "expected 'both', 'left' or 'right'")
    profile = build_road(road, speed=speed, duration=duration)
    flat = StepRoad(height=0.0)
    return TrackRoad(
        flat if side == "right" else profile, flat if side == "left" else profile, speed
    )


def road_input(
    kind: str, params: Mapping[str, Any] | None = None, *, duration: float, dt: float
) -> np.ndarray | TrackRoad:
    """Full-car road input by name: what ``dihw vehicle fullcar --road`` builds.

    ``step`` and ``sine`` are time histories applied to a set of wheels
    (``wheels``, a key of :data:`WHEEL_SETS`, default "FL"; ``height`` m,
    default 0.1; ``t_start`` s, default 0; ``frequency`` Hz for the sine,
    default 1): the step is z_g = height for t >= t_start, the sine
    height · sin(2π f (t − t_start)) after t_start; there is no rear delay.
    ``bump``, ``pothole``, ``iso`` and ``noise`` are road profiles under
    both tracks driven at a speed, built by :func:`track_road` (keys there).

    Parameters
    ----------
    kind : str
        One of :data:`INPUT_TYPES`.
    params : mapping, optional
        The input's keys, SI numbers or unit strings.
    duration : float
        Simulated time, s (> 0).
    dt : float
        Step, s (> 0): the sampling of the step and sine histories.

    Returns
    -------
    numpy.ndarray or TrackRoad
        Heights (n, 4), m, sampled at ``dt`` (step, sine), or the two tracks.

    Raises
    ------
    InputError
        For an unknown kind, key, wheel set or bad value.
    """
    if kind not in INPUT_TYPES:
        raise InputError("road", kind, f"expected one of {list(INPUT_TYPES)}")
    params = dict(params or {})
    if kind not in _WHEEL_INPUT_KEYS:
        return track_road({"type": kind, **params}, duration=duration)
    steps = time_grid_steps(duration, dt, columns=8, what="the full-car road input")
    wheels = params.pop("wheels", "FL")
    if wheels not in WHEEL_SETS:
        raise InputError("road.wheels", wheels, f"expected one of {list(WHEEL_SETS)}")
    keys = _WHEEL_INPUT_KEYS[kind]
    values = {"height": 0.1, "t_start": 0.0, "frequency": 1.0}
    for key, value in params.items():
        if key not in keys:
            raise InputError(
                f"road.{key}",
                value,
                f"unknown for a {kind} input; expected {sorted([*keys, 'wheels'])}",
            )
        values[key] = to_si(value, keys[key], f"road.{key}")
    t = np.arange(steps + 1) * dt
    after = t >= values["t_start"]
    if kind == "step":
        profile = np.where(after, values["height"], 0.0)
    else:
        if not values["frequency"] > 0:
            raise InputError("road.frequency", values["frequency"], "must be positive (Hz)")
        phase = 2 * np.pi * values["frequency"] * (t - values["t_start"])
        profile = np.where(after, values["height"] * np.sin(phase), 0.0)
    road = np.zeros((t.size, 4))
    road[:, WHEEL_SETS[wheels]] = profile[:, None]
    return road


def road_function(
    road: Any, n_samples: int, dt: float, wheelbase: float | None = None
) -> Callable[[float], np.ndarray]:
    """Turn a road input into z_g(t) -> (n_batch, 4) heights, m.

    Parameters
    ----------
    road : None, TrackRoad, callable or array_like
        ``None`` (flat), a :class:`~dihw.vehicle.full_car.roads.TrackRoad`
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
        ``z_g(t)``, heights (1 or n_batch, 4), m; for sampled heights ``t`` may also be
        an array of times, giving (*t.shape, 1 or n_batch, 4).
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
            raise InputError(
                "road",
                f"callable returning shape {np.shape(road(0.0))}",
                "must return 4 heights (FL, FR, RL, RR) or (n_batch, 4)",
            )
        return call
    z = np.asarray(road, dtype=float)
    if z.ndim == 2 and z.shape[0] == 4 and z.shape[1] != 4:
        raise InputError(
            "road",
            f"array of shape {z.shape}",
            "is wheels × time; pass its transpose, shape (n_samples, 4)",
        )
    if z.ndim == 2:
        z = z[None]
    if z.ndim != 3 or z.shape[-1] != 4:
        raise InputError(
            "road",
            f"array of shape {np.shape(road)}",
            "expected (n_samples, 4) or (n_batch, n_samples, 4) heights, m",
        )
    if not np.all(np.isfinite(z)):
        raise InputError("road", "array", "contains non-finite heights")
    if z.shape[1] < n_samples:
        raise InputError(
            "road",
            f"{z.shape[1]} samples",
            f"is shorter than the simulation ({n_samples} samples at dt = {dt:g} s)",
        )
    n_last = z.shape[1] - 1
    z_time = np.moveaxis(z, 1, 0)  # (n, n_batch, 4): one contiguous row per sample

    def interp(t: Any) -> np.ndarray:
        # a scalar or an array of times, elementwise the same arithmetic (so the engines
        # that sample all stage times at once agree with the loop to the last bit)
        s = np.asarray(t, dtype=float) / dt
        if s.ndim:
            out = _interpolate_rows(z_time, s.ravel(), n_last)
            return out.reshape(*s.shape, *z_time.shape[1:])
        j = min(math.floor(s + 1e-9), n_last - 1)
        w = s - j
        return (1.0 - w) * z_time[j] + w * z_time[j + 1]

    return interp


def stage_positions(steps: int, dt: float, n_last: int) -> tuple[np.ndarray, np.ndarray]:
    """Row and weight of a sampled road at every DP5 stage time (j + c_i) dt, (steps, 6).

    The interpolation :func:`road_function` applies to sampled heights (row i and weight w,
    height (1 − w) z_i + w z_{i+1}), with the same arithmetic, so an engine that
    interpolates from these gets the same numbers without a (steps, 6, n_batch, 4) array.

    Parameters
    ----------
    steps : int
        Number of steps j = 0 .. steps − 1.
    dt : float
        Step and sample interval, s.
    n_last : int
        Index of the road's last row (its number of rows − 1).

    Returns
    -------
    tuple of numpy.ndarray
        Rows i (int) and weights w (dimensionless), each (steps, 6).
    """
    s = ((np.arange(steps)[:, None] + np.asarray(DP5_C)) * dt) / dt
    return _row_and_weight(s, n_last)


def sample_positions(n_samples: int, dt: float, n_last: int) -> tuple[np.ndarray, np.ndarray]:
    """Row and weight of a sampled road at every sample time j dt, (n_samples,): what
    :func:`stage_positions` gives for the stage times, with the arithmetic of
    :func:`road_function`'s ``z_g(np.arange(n_samples) * dt)``.

    Parameters
    ----------
    n_samples : int
        Number of samples j = 0 .. n_samples − 1.
    dt : float
        Sample interval, s.
    n_last : int
        Index of the road's last row (its number of rows − 1).

    Returns
    -------
    tuple of numpy.ndarray
        Rows i (int) and weights w (dimensionless), each (n_samples,).
    """
    return _row_and_weight((np.arange(n_samples) * dt) / dt, n_last)


def _row_and_weight(s: np.ndarray, n_last: int) -> tuple[np.ndarray, np.ndarray]:
    # sample positions s = t / dt to row and weight: one rule for the road function
    # (_interpolate_rows) and for the compiled kernel's positions
    row = np.minimum(np.floor(s + 1e-9), n_last - 1)
    return row.astype(np.int64), s - row


def _interpolate_rows(z_time: np.ndarray, s: np.ndarray, n_last: int) -> np.ndarray:
    """Rows of ``z_time`` (n, n_batch, 4) linearly interpolated at sample positions ``s``
    (t / dt), elementwise the arithmetic of :func:`road_function`'s scalar path (numpy, so
    nothing to compile).

    Computed in the road's own member-major layout and returned as a (len(s), n_batch, 4)
    view of it (no transposing copy). The compiled full car interpolates a sampled road
    itself, at the positions of :func:`sample_positions` and :func:`stage_positions`.
    """
    j, w = _row_and_weight(s, n_last)
    w = w[None, :, None]
    z = np.moveaxis(z_time, 0, 1)  # (n_batch, n, 4)
    lo, hi = np.take(z, j, axis=1), np.take(z, j + 1, axis=1)  # member-major, as z
    return np.moveaxis((1.0 - w) * lo + w * hi, 1, 0)

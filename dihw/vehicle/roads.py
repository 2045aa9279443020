"""Road profiles: steps, bumps, potholes, ISO 8608 random roads, sums of sinusoids, filtered noise.

Every road is a profile z_g(x), m, over longitudinal distance x, m. A vehicle
at speed V sees z_g(V t) at the front axle and z_g(V t − L) at the rear
(wheelbase L), so rear wheels are delayed by L/V. :func:`wheel_inputs` turns
a left and a right track into per-wheel arrays for a full car.

ISO 8608 displacement PSD (one-sided, spatial): G_d(n) = G_d(n0) (n/n0)^(−w),
n0 = 0.1 cycle/m, w = 2. Class geometric means G_d(n0) for A..H are
16·4^i × 10⁻⁶ m³ (``convention="iso"``, the default); the source study used
G_A = 4 × 10⁻⁶ m³ with the same factor 4 per class (``convention="study"``).
"""

from __future__ import annotations

import contextlib
from dataclasses import dataclass
from typing import Any

import numpy as np

from dihw.blas_threads import one_blas_thread
from dihw.errors import InputError

__all__ = [
    "ISO_CLASSES",
    "BumpRoad",
    "FilteredNoiseRoad",
    "MixedRoad",
    "PotholeRoad",
    "Road",
    "SinusoidSumRoad",
    "StepRoad",
    "iso8608_psd",
    "iso8608_road",
    "iso_roughness",
    "track_pair",
    "wheel_inputs",
    "wheel_stage_inputs",
]

N0 = 0.1  # reference spatial frequency, cycle/m
ISO_CLASSES = "ABCDEFGH"


def iso_roughness(road_class: str, convention: str = "iso") -> float:
    """G_d(n0), m³, of ISO 8608 class ``road_class`` ("A".."H").

    ``convention="iso"``: the standard's geometric means (A = 16e-6 m³);
    ``"study"``: the source study's A = 4e-6 m³, ×4 per class.
    """
    if not isinstance(road_class, str) or road_class.upper() not in ISO_CLASSES:
        raise InputError("road_class", road_class, f"expected one of {list(ISO_CLASSES)}")
    base = {"iso": 16e-6, "study": 4e-6}.get(convention)
    if base is None:
        raise InputError("convention", convention, "expected 'iso' or 'study'")
    return base * 4.0 ** ISO_CLASSES.index(road_class.upper())


def iso8608_psd(n: Any, roughness: float, waviness: float = 2.0) -> np.ndarray:
    """One-sided displacement PSD G_d(n) = G_d(n0)(n/n0)^(−w), m³, at n (cycle/m).

    Parameters
    ----------
    n : array_like
        Spatial frequencies, cycle/m (> 0).
    roughness : float
        G_d(n0), the PSD at n0 = 0.1 cycle/m, m³ (see :func:`iso_roughness`).
    waviness : float
        Exponent w (dimensionless); ISO 8608 uses 2.

    Returns
    -------
    numpy.ndarray
        G_d(n), m³ (m² per cycle/m), the shape of ``n``.
    """
    return roughness * (np.asarray(n, dtype=float) / N0) ** (-waviness)


class Road:
    """Base class of road profiles; subclasses implement :meth:`elevation`."""

    #: Distance range (m) over which the profile is defined.
    extent: tuple[float, float] = (-np.inf, np.inf)

    def elevation(self, x: Any) -> np.ndarray:  # pragma: no cover - abstract
        """Road height z_g, m, at distance ``x``, m."""
        raise NotImplementedError

    def sample_uniform(self, x0: float, dx: float, count: int) -> np.ndarray:
        """Heights, m, at x0 + dx·j for j = 0..count−1 (subclasses may do this faster)."""
        return self.elevation(x0 + dx * np.arange(count))

    def sample_grids(self, starts: Any, dx: float, count: int) -> np.ndarray:
        """Heights, m, on several uniform grids of one spacing: [i, j] at starts[i] + dx·j.

        What the solvers need at their stage times t_n + c_i dt (one grid per stage
        fraction c_i, and per axle for the full car). This default calls
        :meth:`sample_uniform` once per start; a sum of sinusoids shares its work
        between the grids.

        Parameters
        ----------
        starts : array_like
            First point x0 of each grid, m, shape (n_grids,).
        dx : float
            Spacing, m.
        count : int
            Points per grid.

        Returns
        -------
        numpy.ndarray
            Heights, m, shape (n_grids, count).
        """
        starts = np.atleast_1d(np.asarray(starts, dtype=float))
        out = np.empty((starts.size, int(count)))
        for i, x0 in enumerate(starts):
            out[i] = np.broadcast_to(np.asarray(self.sample_uniform(x0, dx, count), float), count)
        return out

    def check_covers(self, x_min: float, x_max: float, field: str = "road") -> None:
        """Raise InputError if the profile does not cover [x_min, x_max] (m)."""
        lo, hi = self.extent
        if x_min < lo - 1e-9 or x_max > hi + 1e-9:
            raise InputError(
                field,
                f"{lo:g}..{hi:g} m",
                f"is shorter than the simulation, which needs {x_min:g}..{x_max:g} m",
            )


@dataclass(frozen=True)
class StepRoad(Road):
    """A step of ``height`` (m) at distance ``position`` (m); z_g = height for x >= position."""

    height: float = 0.1
    position: float = 0.0

    def elevation(self, x: Any) -> np.ndarray:
        return np.where(np.asarray(x, dtype=float) >= self.position, self.height, 0.0)


@dataclass(frozen=True)
class BumpRoad(Road):
    """One-cosine bump: z_g = h/2 (1 − cos(2π (x − x0)/L)) for x0 <= x <= x0 + L (m)."""

    height: float = 0.05
    length: float = 0.5
    position: float = 1.0

    def __post_init__(self) -> None:
        if not self.length > 0:
            raise InputError("road.length", self.length, "must be positive")

    def elevation(self, x: Any) -> np.ndarray:
        s = (np.asarray(x, dtype=float) - self.position) / self.length
        inside = (s >= 0) & (s <= 1)
        return np.where(inside, 0.5 * self.height * (1 - np.cos(2 * np.pi * s)), 0.0)


@dataclass(frozen=True)
class PotholeRoad(Road):
    """Sharp-edged pothole of ``depth`` (m, > 0) and ``length`` (m) starting at ``position`` (m)."""

    depth: float = 0.05
    length: float = 0.3
    position: float = 1.0

    def __post_init__(self) -> None:
        if not self.length > 0:
            raise InputError("road.length", self.length, "must be positive")
        if not self.depth > 0:
            raise InputError("road.depth", self.depth, "must be positive (a depth below the road)")

    def elevation(self, x: Any) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        return np.where((x >= self.position) & (x <= self.position + self.length), -self.depth, 0.0)


#: Products of at least this many cosines run on one BLAS thread
#: (:func:`dihw.blas_threads.one_blas_thread`).
_LIMIT_BLAS_FROM = 1 << 20


@dataclass(frozen=True)
class SinusoidSumRoad(Road):
    """z_g(x) = Σ a_i cos(2π n_i x + φ_i): n_i cycle/m, a_i m, φ_i rad."""

    wavenumbers: np.ndarray
    amplitudes: np.ndarray
    phases: np.ndarray

    def elevation(self, x: Any) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        flat = x.ravel()
        out = np.empty_like(flat)
        omega = 2 * np.pi * self.wavenumbers
        step = max(1, 2_000_000 // max(1, omega.size))  # bound the temporary matrix
        # the limit costs ~1 ms a call (threadpoolctl inspects the loaded libraries), too
        # much for the solvers' calls at a few points per stage; OpenBLAS threads only the
        # large products anyway
        big = flat.size * omega.size >= _LIMIT_BLAS_FROM
        with one_blas_thread() if big else contextlib.nullcontext():
            for i in range(0, flat.size, step):
                arg = np.multiply.outer(flat[i : i + step], omega) + self.phases
                out[i : i + step] = np.cos(arg) @ self.amplitudes
        return out.reshape(x.shape)

    def sample_uniform(self, x0: float, dx: float, count: int) -> np.ndarray:
        """Heights, m, at x0 + dx·j for j < count (:meth:`sample_grids` with one grid)."""
        return self.sample_grids([x0], dx, count)[0]

    def sample_grids(self, starts: Any, dx: float, count: int) -> np.ndarray:
        """Heights, m, [i, j] at starts[i] + dx·j, by one real matrix product (no per-point cos).

        Split j = m·p + i' (i' < m): with θ_k = ω_k (s + dx·m·p) + φ_k and α_k = ω_k dx i',
        z = Σ_k a_k cos(θ_k + α_k) = Σ_k [cos α_k · a_k cos θ_k − sin α_k · a_k sin θ_k],
        an (m × 2K) by (2K × blocks) product, K the number of sinusoids. The inner factor
        is shared by every grid (they have the same spacing); m ≈ √(n_grids · count)
        balances the cosines of the two factors, about 2K√(n_grids · count) in all
        instead of K · n_grids · count. The phases are the direct sum's to rounding
        (tests/test_vehicle_roads.py holds them to the pointwise :meth:`elevation`).

        Parameters
        ----------
        starts : array_like
            First point x0 of each grid, m, shape (n_grids,).
        dx : float
            Spacing, m.
        count : int
            Points per grid.

        Returns
        -------
        numpy.ndarray
            Heights, m, shape (n_grids, count).
        """
        starts = np.atleast_1d(np.asarray(starts, dtype=float))
        count = int(count)
        omega = 2 * np.pi * self.wavenumbers
        m = max(1, min(count, round(np.sqrt(starts.size * count))))
        blocks = -(-count // m)
        alpha = np.multiply.outer(dx * np.arange(m), omega)  # (m, K)
        inner = np.concatenate([np.cos(alpha), -np.sin(alpha)], axis=1)  # (m, 2K)
        block_start = np.add.outer(starts, dx * m * np.arange(blocks)).ravel()
        theta = np.multiply.outer(omega, block_start) + self.phases[:, None]  # (K, g·blocks)
        amp = self.amplitudes[:, None]
        outer = np.concatenate([amp * np.cos(theta), amp * np.sin(theta)], axis=0)
        with one_blas_thread():
            z = (inner @ outer).reshape(m, starts.size, blocks)  # [i', grid, block]
        return z.transpose(1, 2, 0).reshape(starts.size, blocks * m)[:, :count]

    def variance(self) -> float:
        """Exact mean-square height, m²: Σ a_i²/2."""
        return float(np.sum(self.amplitudes**2) / 2)


def iso8608_road(
    road_class: str = "A",
    *,
    convention: str = "iso",
    n_min: float = 0.01,
    n_max: float = 10.0,
    count: int = 2000,
    seed: int = 0,
    jitter: bool = True,
    waviness: float = 2.0,
) -> SinusoidSumRoad:
    """Random ISO 8608 road as a sum of sinusoids with amplitudes √(2 G_d(n_i) Δn).

    Parameters
    ----------
    road_class : str
        "A".."H".
    convention : str
        "iso" (geometric class means, default) or "study" (G_A = 4e-6 m³).
    n_min, n_max : float
        Spatial-frequency band, cycle/m.
    count : int
        Number of sinusoids (uniform bands of width Δn).
    seed : int
        Seed of the numpy Generator for phases (and jitter): same seed, same road.
    jitter : bool
        Place each sinusoid at a random point of its band (the profile is then
        not periodic with period 1/Δn).
    waviness : float
        PSD exponent w.
    """
    if not (0 < n_min < n_max):
        raise InputError("n_min", n_min, f"must satisfy 0 < n_min < n_max = {n_max}")
    if int(count) < 1:
        raise InputError("count", count, "must be a positive integer")
    rng = np.random.default_rng(seed)
    dn = (n_max - n_min) / count
    offset = rng.uniform(0, 1, count) if jitter else np.full(count, 0.5)
    n = n_min + (np.arange(count) + offset) * dn
    amp = np.sqrt(2 * iso8608_psd(n, iso_roughness(road_class, convention), waviness) * dn)
    return SinusoidSumRoad(n, amp, rng.uniform(0, 2 * np.pi, count))


@dataclass(frozen=True)
class FilteredNoiseRoad(Road):
    """First-order filtered white noise on a distance grid, linearly interpolated between points.

    dz/dx = −2π n_c z + √(2π² n0² G_d(n0)) ξ(x), with ξ unit white noise in
    distance: the ISO 8608 (w = 2) slope intensity above n_c. Generated with
    the exact discrete (AR(1)) update on spacing ``dx`` from ``start`` to
    ``start + length``.
    """

    roughness: float
    length: float
    n_c: float = 0.01
    dx: float = 0.01
    start: float = -5.0
    seed: int = 0

    def __post_init__(self) -> None:
        for name in ("roughness", "length", "n_c", "dx"):
            if not getattr(self, name) > 0:
                raise InputError(f"road.{name}", getattr(self, name), "must be positive")
        a = 2 * np.pi * self.n_c
        intensity = 2 * np.pi**2 * N0**2 * self.roughness
        count = int(np.ceil(self.length / self.dx)) + 1
        rng = np.random.default_rng(self.seed)
        phi = np.exp(-a * self.dx)
        sd = np.sqrt(intensity * (1 - phi**2) / (2 * a))
        from scipy.signal import lfilter

        z0 = rng.normal(0.0, np.sqrt(intensity / (2 * a)))  # start in the stationary state
        noise = rng.normal(0.0, sd, count)
        noise[0] = z0
        object.__setattr__(self, "_z", lfilter([1.0], [1.0, -phi], noise))
        object.__setattr__(self, "extent", (self.start, self.start + (count - 1) * self.dx))

    def elevation(self, x: Any) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        self.check_covers(float(np.min(x)), float(np.max(x)))
        grid = self.start + self.dx * np.arange(self._z.size)
        return np.interp(x, grid, self._z)


@dataclass(frozen=True)
class MixedRoad(Road):
    """Weighted sum of roads: z = Σ w_i z_i(x) (used for partly correlated tracks)."""

    roads: tuple[Road, ...]
    weights: tuple[float, ...]

    def __post_init__(self) -> None:
        lo = max(r.extent[0] for r in self.roads)
        hi = min(r.extent[1] for r in self.roads)
        object.__setattr__(self, "extent", (lo, hi))

    def elevation(self, x: Any) -> np.ndarray:
        return sum(w * r.elevation(x) for r, w in zip(self.roads, self.weights, strict=True))

    def sample_uniform(self, x0: float, dx: float, count: int) -> np.ndarray:
        return sum(
            w * r.sample_uniform(x0, dx, count)
            for r, w in zip(self.roads, self.weights, strict=True)
        )

    def sample_grids(self, starts: Any, dx: float, count: int) -> np.ndarray:
        return sum(
            w * r.sample_grids(starts, dx, count)
            for r, w in zip(self.roads, self.weights, strict=True)
        )


def track_pair(make_track, correlation: float = 0.0, seed: int = 0) -> tuple[Road, Road]:
    """Left and right tracks with correlation coefficient ``correlation`` in [0, 1].

    ``make_track(seed)`` builds one track (for example ``lambda s: iso8608_road("B", seed=s)``).
    Right = ρ·left + √(1 − ρ²)·independent, which keeps the PSD and gives
    correlation ρ; ρ = 1 is the same profile on both sides, ρ = 0 independent.
    """
    if not 0.0 <= correlation <= 1.0:
        raise InputError("correlation", correlation, "must lie in [0, 1]")
    left = make_track(seed)
    if correlation == 1.0:
        return left, left
    other = make_track(seed + 1_000_003)
    if correlation == 0.0:
        return left, other
    return left, MixedRoad((left, other), (correlation, float(np.sqrt(1 - correlation**2))))


def wheel_inputs(left: Road, right: Road, t: Any, speed: float, wheelbase: float) -> np.ndarray:
    """Road heights under the four wheels, m, shape (4, *t.shape): FL, FR, RL, RR.

    Front wheels are at x = V t, rear wheels at x = V t − L (delayed by L/V).
    ``t`` may have any shape (for example (steps, 6) solver stage times); on an evenly
    spaced 1-D ``t`` a road with its own :meth:`Road.sample_grids` (a sum of sinusoids) is
    sampled as two uniform grids, equal to the pointwise heights to rounding and much faster.

    Parameters
    ----------
    left : Road
        Profile under the left wheels (FL, RL), z_g(x) in m.
    right : Road
        Profile under the right wheels (FR, RR), z_g(x) in m.
    t : array_like
        Times, s, any shape.
    speed : float
        Forward speed V, m/s (> 0).
    wheelbase : float
        Front-to-rear axle distance L, m (> 0).

    Returns
    -------
    numpy.ndarray
        Heights, m, shape (4, *t.shape), order FL, FR, RL, RR.

    Raises
    ------
    InputError
        If speed or wheelbase are not positive, or a track is shorter than needed.
    """
    if not speed > 0:
        raise InputError("speed", speed, "must be positive")
    if not wheelbase > 0:
        raise InputError("wheelbase", wheelbase, "must be positive")
    t = np.asarray(t, dtype=float)
    x_front = speed * t
    x_rear = x_front - wheelbase
    for name, track in (("left", left), ("right", right)):
        track.check_covers(float(np.min(x_rear)), float(np.max(x_front)), f"road.{name}")
    step = _uniform_step(t)
    heights = []
    for track in (left, right):
        if step is not None and type(track).sample_grids is not Road.sample_grids:
            # an even time grid on a road with its own grid synthesis (a sum of sinusoids):
            # the two axles as two uniform grids, the pointwise heights to rounding
            starts = [speed * t[0], speed * t[0] - wheelbase]
            heights.append(track.sample_grids(starts, speed * step, t.size))
        else:  # pointwise (the exact positions: a step's edge stays where it is)
            heights.append([track.elevation(x_front), track.elevation(x_rear)])
    return np.stack([heights[0][0], heights[1][0], heights[0][1], heights[1][1]])


def _uniform_step(t: np.ndarray) -> float | None:
    """The spacing of ``t`` (s) if it is an even 1-D grid t_0 + j Δt to within a few ulps
    of its largest value (then the grid's heights are :meth:`Road.sample_grids`' and equal
    the pointwise ones to rounding), else None."""
    if t.ndim != 1 or t.size < 3:
        return None
    step = (t[-1] - t[0]) / (t.size - 1)
    if not step > 0:
        return None
    even = t[0] + step * np.arange(t.size)
    scale = max(abs(t[0]), abs(t[-1]))
    return step if np.max(np.abs(t - even)) <= 4 * np.finfo(float).eps * scale else None


def wheel_stage_inputs(
    left: Road,
    right: Road,
    *,
    speed: float,
    wheelbase: float,
    dt: float,
    steps: int,
    stage_fractions: Any = (0.0, 0.2, 0.3, 0.8, 8 / 9, 1.0),
) -> np.ndarray:
    """Per-wheel heights at solver stage times t_n + c_i dt, shape (4, steps, n_stages), m.

    The default fractions are the Dormand–Prince 5 stages; uniform grids use
    each road's fast :meth:`Road.sample_grids`. Order FL, FR, RL, RR.

    Parameters
    ----------
    left : Road
        Profile under the left wheels (FL, RL), z_g(x) in m.
    right : Road
        Profile under the right wheels (FR, RR), z_g(x) in m.
    speed : float
        Forward speed V, m/s (> 0); front wheels at x = V t, rear at V t − L.
    wheelbase : float
        Front-to-rear axle distance L, m (> 0); each track must cover
        −L .. V dt (steps − 1 + max fraction).
    dt : float
        Step, s (> 0).
    steps : int
        Number of steps n = 0 .. steps − 1 (>= 1).
    stage_fractions : array_like
        Stage offsets c_i as fractions of ``dt`` (dimensionless).

    Returns
    -------
    numpy.ndarray
        Heights, m, shape (4, steps, n_stages).

    Raises
    ------
    InputError
        If speed, wheelbase, dt or steps are not positive, or a track is
        shorter than needed.
    """
    if not speed > 0:
        raise InputError("speed", speed, "must be positive")
    if not wheelbase > 0:
        raise InputError("wheelbase", wheelbase, "must be positive")
    if int(steps) < 1 or not dt > 0:
        raise InputError("steps/dt", (steps, dt), "need steps >= 1 and dt > 0")
    frac = np.asarray(stage_fractions, dtype=float)
    x_end = speed * dt * (steps - 1 + frac.max())
    for name, track in (("left", left), ("right", right)):
        track.check_covers(-wheelbase, x_end, f"road.{name}")
    # one set of grids per track: the stage offsets of the front axle, then of the rear
    starts = [speed * c * dt - offset for offset in (0.0, wheelbase) for c in frac]
    grids = [track.sample_grids(starts, speed * dt, int(steps)) for track in (left, right)]
    out = np.empty((4, int(steps), frac.size))
    for w in range(4):  # FL, FR, RL, RR
        rows = grids[w % 2][(w // 2) * frac.size : (w // 2 + 1) * frac.size]
        out[w] = rows.T
    return out

"""Compiled quarter-car engine: the reference DP5 simulation, in numba, for a batch of cases.

Same model, same arithmetic order and same sampling conventions as the
reference engine :func:`dihw.vehicle.quarter_car.simulate.simulate_quarter_car`
(``engine="reference"``), which stays the definition tests compare against
(tests/test_vehicle_compiled.py holds the two to 1e-9). Covered:

* every law of :mod:`dihw.vehicle.controllers` (passive, skyhook /
  groundhook / hybrid two-state and continuous, force cancellation,
  switchable inerter, the combined laws of the study's cases 5–7, limited
  displacement, free-play inerter, gear switching, LQR active and
  semi-active), by their exact class: a user subclass with its own
  ``decide`` runs on the reference engine;
* every layout: parallel, gear (any k_gr ≠ 1), series networks with a
  first-order or an inertial internal node, and gear plus series;
* table dampers (the eddy force–velocity curve), interpolated at every stage
  exactly as :class:`~dihw.vehicle.damper_curve.ForceVelocityTable` does
  (``np.interp`` on the extended table, linear beyond it);
* coil-commanded laws (:class:`~dihw.vehicle.coil_driver.CoilControlled` around any
  of the laws above): the inner law's code plus a coil (L, R, U_max, ω_c, I_max, the
  law's own dt, and a current-dependent L(i) as its table,
  :func:`~dihw.vehicle.coil_driver.tabulated_inductance`: an
  :class:`~dihw.vehicle.coil_driver.InductanceTable` as it is, any other callable
  sampled at :data:`~dihw.vehicle.coil_driver.INDUCTANCE_SAMPLES` currents), the coil
  current as one extra state per design advanced once per sample by the exact step of
  :func:`~dihw.vehicle.coil_driver.driver_step`, and the current–damping map
  as tables: the PCHIP pieces of :class:`~dihw.vehicle.coil_driver.CurrentDampingMap`
  and its inverse (evaluated as scipy's ``PPoly`` does), or the bilinear table of
  :class:`~dihw.vehicle.coil_driver.CurrentSpeedDampingMap`.

The batch is flat: design ``d`` has its own car row, layout, table, law,
law parameters and road (an index into the stacked road heights), so
designs of different layouts, laws and roads run in one call. The call splits the
batch by variant (series-branch kind, table damper or not, coil or not, and the group's
law: none, one for a large group, or several: :func:`variants`) and runs each on a
kernel specialised to it (the table lookup, the coil and the law's decide are compiled only
into the variants that have them, and only the variant's layout derivative is typed);
a variant's kernel is compiled the first time a batch holds it, and cached on disk
(``cache=True``), so a process compiles only what it runs. Large groups run on threads
over designs (the kernels release the GIL).
"""

from __future__ import annotations

import sys
import warnings
from dataclasses import dataclass
from typing import Any

import numba
import numpy as np
from numba import types
from numba.extending import overload

from dihw.vehicle import controllers as ctl
from dihw.vehicle.coil_driver import CoilControlled, CurrentDampingMap, tabulated_inductance
from dihw.vehicle.compiled_cache import (
    ENGINE_FINGERPRINT,
    flush_if_sources_changed,
    verified_kernel,
)
from dihw.vehicle.compiled_laws import (
    LAW_C5,
    LAW_C6,
    LAW_C7,
    LAW_FC,
    LAW_FREE_PLAY,
    LAW_GEAR,
    LAW_HYBRID,
    LAW_LIMITED,
    LAW_LQR,
    LAW_LQR_SEMI,
    LAW_PASSIVE,
    LAW_SI,
    decide_law,
    decide_state,
)
from dihw.vehicle.compiled_table import table_arrays, table_force
from dihw.vehicle.dp5 import scaled_tableau
from dihw.vehicle.kernel_threads import run_in_threads
from dihw.vehicle.quarter_car.model import QuarterCar, inertial_node_inverse, node_coefficients

__all__ = [
    "COIL_RECORDED",
    "MIXED_LAWS",
    "RECORDED",
    "SINGLE_LAW_FROM",
    "CompiledBatch",
    "coil_map_arrays",
    "compiles",
    "encode_case",
    "run_compiled",
    "stack_batches",
    "variant_kernel",
    "variants",
]

#: A variant's designs run on threads (``numba.config.NUMBA_NUM_THREADS``) when there are at
#: least this many of them; fewer run on the calling thread.
PARALLEL_FROM = 64

#: The law field of a variant (see :func:`variants`) whose designs have different laws: its
#: kernel decides each design's law by its code at run time, one compiled function for all.
MIXED_LAWS = -1

#: A variant group of at least this many designs under one law (not passive) runs on a kernel
#: compiled for that law alone, its decide inlined with the code a constant: the same numbers,
#: 1.06–1.23× faster per simulation (scratch A/B on seven laws and four layouts, and
#: ``benchmarks/vehicle_engine.py kernels``), at no longer a cold compile (about 6 s of CPU
#: either way); smaller groups share the kernel that decides every law (:data:`MIXED_LAWS`),
#: so that trying several laws compiles one kernel, not one each. A law's own kernel saves
#: ~0.05 ms a simulation and costs ~3–4 s once per machine (numba's disk cache keeps it), so
#: it is worth compiling for large batches only.
SINGLE_LAW_FROM = 512

#: Histories the kernel records per design, in this order (SI units).
RECORDED = ("z_s", "z_u", "v_s", "v_u", "a_s", "a_u", "c", "b", "force")

#: Coil histories the kernel records per design (A): the step's mean current and the command.
COIL_RECORDED = ("current", "command")

# coil parameter columns (L H, R Ω, U_max V, ω_c rad/s, I_max A, the law's dt s, the number
# m of L(i) table points, 0 for a constant L); then m currents (A) and m inductances (H)
_COIL = (
    "inductance",
    "resistance",
    "voltage_limit",
    "bandwidth",
    "current_limit",
    "dt",
    "inductance_points",
)
# coil map kinds: PCHIP c(i) and its inverse; bilinear c(i, |v|)
MAP_PCHIP, MAP_SPEED = 0, 1

# car row columns
_CAR = ("m_s", "m_u", "k", "c", "k_t", "b", "gear.m_gr", "gear.k_gr")
_BRANCH = ("k1", "c1", "b1", "k2", "c2", "b2")
# the law codes' parameter columns
_LAW_COLS = (
    "c_min",
    "c_max",
    "b_on",
    "a",
    "alpha",
    "c_sky",
    "c_gnd",
    "continuous",
    "k_gr_hard",
    "k_gr_soft",
    "g0",
    "g1",
    "g2",
    "g3",
)
_LAWS = {
    ctl.Controller: LAW_PASSIVE,
    ctl.Passive: LAW_PASSIVE,
    ctl.Hybrid: LAW_HYBRID,
    ctl.ForceCancellation: LAW_FC,
    ctl.SwitchableInerter: LAW_SI,
    ctl.ForceCancellationInerter: LAW_C5,
    ctl.SpringCancelling: LAW_C6,
    ctl.SpringCancellingBestPair: LAW_C7,
    ctl.LimitedDisplacement: LAW_LIMITED,
    ctl.FreePlayInerter: LAW_FREE_PLAY,
    ctl.GearSwitching: LAW_GEAR,
    ctl.LqrActive: LAW_LQR,
    ctl.LqrSemiActive: LAW_LQR_SEMI,
}


def compiles(controller: ctl.Controller | None) -> bool:
    """True when the compiled engine runs this controller: its exact class is a built-in
    law, or it is a :class:`~dihw.vehicle.coil_driver.CoilControlled` around one (any
    inductance: an L(i) runs as its table)."""
    if type(controller) is CoilControlled:
        return type(controller.law) in _LAWS
    return controller is None or type(controller) in _LAWS


@dataclass(frozen=True)
class CompiledBatch:
    """The flat arrays of one batch of designs (built by :func:`encode_case`, stacked)."""

    car: np.ndarray  # (n, 14): _CAR then _BRANCH columns
    layout: np.ndarray  # (n, 2) int: has gear, branch kind (0 none, 1 first order, 2 inertial)
    law: np.ndarray  # (n,) int
    law_params: np.ndarray  # (n, len(_LAW_COLS))
    table: np.ndarray  # (n,) int, -1 for a linear damper
    road: np.ndarray  # (n,) int
    coil: np.ndarray  # (n,) int: index of the coil map, -1 for a law commanding c directly
    coil_params: np.ndarray  # (n, len(_COIL) + 2 m): _COIL, then the L(i) table (zero-padded)

    @property
    def size(self) -> int:
        """Number of designs."""
        return self.law.size


def _column(value: Any, n: int) -> np.ndarray:
    return np.broadcast_to(np.asarray(value, dtype=float), (n,))


def encode_case(
    car: QuarterCar, controller: ctl.Controller | None, table: int, road: int, coil: int = -1
) -> CompiledBatch:
    """Flat arrays of one car batch under one controller (already expanded to one size).

    Parameters
    ----------
    car : QuarterCar
        The car (batch of ``car.size`` designs).
    controller : Controller or None
        A built-in law (see :func:`compiles`); None is passive.
    table : int
        Index of the car's damper table in the batch's table list, -1 for none.
    road : int
        Index of the road in the batch's stacked road heights.
    coil : int
        For a :class:`~dihw.vehicle.coil_driver.CoilControlled` controller, the index
        of its damping map in the batch's map list (see :func:`coil_map_arrays`).
    """
    n = car.size
    coil_params = np.zeros((n, len(_COIL)))
    if type(controller) is CoilControlled:
        if coil < 0:
            raise ValueError("a coil-commanded law needs the index of its damping map")
        drv = controller.driver
        table_l = tabulated_inductance(drv)
        m = 0 if table_l is None else len(table_l.currents)
        coil_params = np.zeros((n, len(_COIL) + 2 * m))
        coil_params[:, : len(_COIL)] = [
            drv.time_constant * drv.resistance,  # L(0), H
            drv.resistance,
            drv.voltage_limit,
            drv.bandwidth,
            drv.current_limit,
            controller.dt,
            m,
        ]
        if table_l is not None:
            coil_params[:, len(_COIL) :] = np.concatenate([table_l.currents, table_l.inductance])
        controller = controller.law
    else:
        coil = -1
    cols = []
    for name in _CAR:
        if name.startswith("gear."):
            default = 0.0 if name == "gear.m_gr" else 2.0
            cols.append(car.broadcast(name) if car.gear is not None else np.full(n, default))
        else:
            cols.append(car.broadcast(name))
    for name in _BRANCH:
        cols.append(car.broadcast(f"branch.{name}") if car.branch is not None else np.zeros(n))
    kind = 0 if car.branch is None else (2 if car.branch.inertial else 1)
    layout = np.tile(np.array([car.gear is not None, kind], dtype=np.int64), (n, 1))
    controller = controller or ctl.Passive()
    code = _LAWS[type(controller)]
    params = np.zeros((n, len(_LAW_COLS)))
    for j, name in enumerate(_LAW_COLS):
        if name.startswith("g") and name[1:].isdigit():
            gains = getattr(controller, "gains", None)
            if gains is not None:
                params[:, j] = _column(np.atleast_2d(gains)[:, int(name[1:])], n)
            continue
        # the limited-displacement law names its levels c_low/c_high
        alias = {"c_min": "c_low", "c_max": "c_high"}.get(name) if code == LAW_LIMITED else None
        value = getattr(controller, alias or name, None)
        if value is not None:
            params[:, j] = _column(float(value) if isinstance(value, bool) else value, n)
    return CompiledBatch(
        car=np.stack(cols, axis=1),
        layout=layout,
        law=np.full(n, code, dtype=np.int64),
        law_params=params,
        table=np.full(n, table, dtype=np.int64),
        road=np.full(n, road, dtype=np.int64),
        coil=np.full(n, coil, dtype=np.int64),
        coil_params=coil_params,
    )


def stack_batches(parts: list[CompiledBatch]) -> CompiledBatch:
    """One batch of all designs of ``parts``, in order (coil rows zero-padded to the
    longest L(i) table)."""
    width = max(p.coil_params.shape[1] for p in parts)
    coil_params = np.concatenate(
        [np.pad(p.coil_params, ((0, 0), (0, width - p.coil_params.shape[1]))) for p in parts]
    )
    return CompiledBatch(
        *(
            np.concatenate([getattr(p, f) for p in parts])
            for f in ("car", "layout", "law", "law_params", "table", "road", "coil")
        ),
        coil_params,
    )


def coil_map_arrays(maps: list[Any]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Coil damping maps stacked: header (n_maps, 3) int, offsets (n_maps + 1) and data.

    Header row: kind (:data:`MAP_PCHIP` or :data:`MAP_SPEED`), number of currents m,
    number of speeds n_v (0 for PCHIP). Data of a PCHIP map: currents (m), damping (m),
    then the cubic coefficients of c(i) and of i(c), 4 per piece (m − 1 pieces each,
    highest power first, as scipy's ``PPoly.c``); of a speed map: currents (m), speeds
    (n_v), the damping table (m × n_v, row per current).
    """
    head = np.zeros((len(maps), 3), dtype=np.int64)
    parts = []
    for k, mp in enumerate(maps):
        i = np.asarray(mp.currents, dtype=float)
        if isinstance(mp, CurrentDampingMap):
            c = np.asarray(mp.damping, dtype=float)
            fwd, inv = (np.ascontiguousarray(q.T).ravel() for q in mp.pieces)
            head[k] = (MAP_PCHIP, i.size, 0)
            parts.append(np.concatenate([i, c, fwd, inv]))
        else:
            v = np.asarray(mp.velocities, dtype=float)
            head[k] = (MAP_SPEED, i.size, v.size)
            parts.append(np.concatenate([i, v, np.asarray(mp.damping, dtype=float).ravel()]))
    off = np.zeros(len(maps) + 1, dtype=np.int64)
    off[1:] = np.cumsum([p.size for p in parts])
    data = np.concatenate(parts) if parts else np.zeros(0)
    return head, off, data


def run_compiled(
    batch: CompiledBatch,
    tables: list[Any],
    z_grid: np.ndarray,
    z_stage: np.ndarray,
    dt: float,
    weights: np.ndarray,
    record: bool,
    maps: list[Any] | None = None,
    specialise: bool = True,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Run the kernels: histories (9, n_t, n) or (9, 0, 0), sums (n, 6), state flags (n,)
    and coil histories (2, n_t, n) or (2, 0, 0).

    Parameters
    ----------
    batch : CompiledBatch
        The designs.
    tables : list of ForceVelocityTable
        The damper tables ``batch.table`` indexes.
    z_grid : ndarray (n_roads, n_t)
        Road heights at the samples, m.
    z_stage : ndarray (n_roads, n_t − 1, 6)
        Road heights at the DP5 stage times, m.
    dt : float
        Step, s.
    weights : ndarray (n_t,)
        Trapezoidal weights of the metric window per sample.
    record : bool
        Record the histories of :data:`RECORDED` and :data:`COIL_RECORDED` (else only
        the sums).
    maps : list, optional
        The coil damping maps ``batch.coil`` indexes.
    specialise : bool
        Run each variant's designs (see :func:`variants`) on that variant's own kernel
        (default); False runs the whole batch on one general kernel that reads the variant
        per design (the same numbers; slower, kept as the benchmarks' baseline).

    Returns
    -------
    histories, sums, finite, coil_histories
        ``sums`` columns: Σ w a_s², Σ w (k_t (z_g − z_u))², Σ w z_r², max z_s (m),
        max |ż_r| (m/s) over all samples and the coil's electrical energy drawn (J,
        0 without a coil); ``finite`` is 1 where the final state is finite.
    """
    n = batch.size
    n_t = z_grid.shape[1]
    hist = np.empty((len(RECORDED), n_t, n)) if record else np.empty((len(RECORDED), 0, 0))
    n_c = len(COIL_RECORDED)
    coil_hist = np.zeros((n_c, n_t, n)) if record else np.zeros((n_c, 0, 0))
    tab_v, tab_f, tab_s, tab_off, tab_ends = table_arrays(tables)
    map_head, map_off, map_data = coil_map_arrays(maps or [])
    ha, hb = scaled_tableau(dt)
    sums = np.zeros((n, 6))  # each design's kernel writes its own row
    finite = np.zeros(n, dtype=np.int64)
    args = (
        np.ascontiguousarray(batch.car),
        np.ascontiguousarray(batch.layout),
        batch.law,
        np.ascontiguousarray(batch.law_params),
        batch.table,
        batch.road,
        tab_v,
        tab_f,
        tab_s,
        tab_off,
        np.ascontiguousarray(tab_ends),
        np.ascontiguousarray(z_grid),
        np.ascontiguousarray(z_stage),
        ha,
        hb,
        np.ascontiguousarray(weights, dtype=float),
        hist,
        sums,
        finite,
        batch.coil,
        np.ascontiguousarray(batch.coil_params),
        map_head,
        map_off,
        map_data,
        coil_hist,
    )
    with warnings.catch_warnings():  # e.g. a read-only cache folder: not the user's problem
        warnings.simplefilter("ignore", numba.NumbaWarning)
        if specialise:
            for key, designs in variants(batch).items():
                _run_threaded(_verified_kernel(key, args), designs, args)
        else:
            _run_threaded(_kernel_general, np.arange(n), args)
    return hist, sums, finite, coil_hist


def variants(batch: CompiledBatch) -> dict[tuple[int, bool, bool, int], np.ndarray]:
    """The batch's designs grouped by variant, in order of first appearance.

    A variant is (series-branch kind: 0 none, 1 first order, 2 inertial; table damper;
    coil-commanded law; the group's law). Designs are grouped by the first three, so a group
    is never split by law; its law field is then:

    * ``LAW_PASSIVE`` (0) when its designs are all passive: the law-free kernel (no decide is
      called or compiled: the car's own c, b and k_gr hold);
    * a law's code when its designs all have that one law and there are at least
      :data:`SINGLE_LAW_FROM` of them: a kernel compiled for that law alone;
    * :data:`MIXED_LAWS` otherwise: the kernel that decides each design's law by its code.

    Each variant has a kernel of its own, compiled (or loaded from numba's disk cache) the
    first time a batch holds one of its designs; all give the same numbers for a design.

    Returns
    -------
    dict
        (kind, table, coil, law) → the indices of its designs in the batch, ascending.
    """
    keys = np.stack([batch.layout[:, 1], batch.table >= 0, batch.coil >= 0], axis=1)
    uniq, first, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    out = {}
    for u in np.argsort(first):
        designs = np.flatnonzero(inverse.ravel() == u)
        codes = np.unique(batch.law[designs])
        if codes.size == 1 and (codes[0] == LAW_PASSIVE or designs.size >= SINGLE_LAW_FROM):
            law = int(codes[0])
        else:
            law = MIXED_LAWS
        out[(int(uniq[u, 0]), bool(uniq[u, 1]), bool(uniq[u, 2]), law)] = designs
    return out


_VARIANT_KERNELS: dict[tuple[int, bool, bool, int], Any] = {}


def variant_kernel(kind: int, use_table: bool, use_coil: bool, law: int = MIXED_LAWS) -> Any:
    """The compiled kernel of one variant (see :func:`variants`), built on first use.

    numba compiles it, or loads it from its disk cache, on its first call. Each variant is
    its own closure whose cell contents are the variant, and numba keys a closure's cache
    entries by a hash of those contents, so one variant's code is never served for another.

    Parameters
    ----------
    kind : int
        Series branch: 0 none, 1 first-order node, 2 inertial node.
    use_table, use_coil : bool
        Table damper; coil-commanded law.
    law : int
        :data:`MIXED_LAWS`: decide each design's law by its code every step; a law's code
        (:mod:`dihw.vehicle.compiled_laws`): every design has that law, decided by code
        compiled for it alone; ``LAW_PASSIVE``: every design is passive (its law code is
        ignored: the car's c, b and k_gr hold).

    Returns
    -------
    numba dispatcher
        ``kernel(designs, *arrays)``: simulates the batch's designs ``designs`` (indices),
        which must all be of this variant.
    """
    if isinstance(law, bool | np.bool_):  # True == 1 is a law's code, not "some law"
        raise TypeError(f"law must be a law code or MIXED_LAWS, not {law!r}")
    if not MIXED_LAWS <= law <= max(_LAWS.values()):
        raise ValueError(f"law must be a law code or MIXED_LAWS ({MIXED_LAWS}), not {law}")
    key = (int(kind), bool(use_table), bool(use_coil), int(law))
    if key not in _VARIANT_KERNELS:
        _VARIANT_KERNELS[key] = _make_variant_kernel(*key)
    return _VARIANT_KERNELS[key]


_VERIFIED: set[tuple[int, bool, bool, int]] = set()


def _verified_kernel(key: tuple[int, bool, bool, int], args: tuple) -> Any:
    """The kernel of variant ``key``, checked once per process to be that variant's code
    from these sources (:func:`dihw.vehicle.compiled_cache.verified_kernel`)."""
    if key not in _VERIFIED:
        none = np.zeros(0, dtype=np.int64)
        _VARIANT_KERNELS[key] = verified_kernel(
            variant_kernel(*key),
            lambda kernel: kernel(none, *args),
            (ENGINE_FINGERPRINT, *key),
            lambda: _make_variant_kernel(*key, cache=False),
            f"quarter-car kernel {key}",
        )
        _VERIFIED.add(key)
    return _VARIANT_KERNELS[key]


def _run_threaded(kernel, designs: np.ndarray, args: tuple) -> None:
    # threads over interleaved slices of the designs (each design's cost varies little)
    threads = min(numba.config.NUMBA_NUM_THREADS, designs.size)
    if designs.size < PARALLEL_FROM or threads < 2:
        parts = [(designs,)]
    else:
        parts = [(np.ascontiguousarray(designs[k::threads]),) for k in range(threads)]
    run_in_threads(kernel, parts, args, (designs[:0],))


# --- the kernel -------------------------------------------------------------------------
# Written to repeat the reference engine's floating-point operations in the same order
# (dp5_step, suspension_derivative, the controllers' decide, np.interp), so the two agree
# to rounding rather than to a tolerance.

#: Options of the compiled helpers: cached on disk, and called from compiled code only, so
#: without the Python-call and C-callback wrappers numba would otherwise generate for each.
_HELPER = {"cache": True, "no_cpython_wrapper": True, "no_cfunc_wrapper": True}


@numba.njit(**_HELPER)
def _interp(x, v, f, lo, hi):
    # np.interp on v[lo:hi] (extended table: it ends 10 spans beyond the data)
    if x > v[hi - 1]:
        return f[hi - 1]
    if x < v[lo]:
        return f[lo]
    a, b = lo, hi - 1
    while b - a > 1:  # v[a] <= x < v[b] invariant (x == v[b] handled below)
        m = (a + b) // 2
        if v[m] <= x:
            a = m
        else:
            b = m
    j = a
    if x >= v[b]:
        j = b
    if j == hi - 1:
        return f[j]
    if v[j] == x:
        return f[j]
    slope = (f[j + 1] - f[j]) / (v[j + 1] - v[j])
    out = slope * (x - v[j]) + f[j]
    if out != out:  # numpy's NaN guard
        out = slope * (x - v[j + 1]) + f[j + 1]
    return out


# the reference's own series-node terms, compiled (not on disk: their code reaches the disk
# inside each variant kernel)
_node_coefficients = numba.njit(**(_HELPER | {"cache": False}))(node_coefficients)
_inertial_node_inverse = numba.njit(**(_HELPER | {"cache": False}))(inertial_node_inverse)


@numba.njit(**_HELPER)
def _step_terms(c, force, mt):
    """The terms of the derivative that are constant over a step (the setting is held),
    so that a stage evaluation divides nothing: ρ, ρ²c, then the terms of
    :func:`_mass_terms` ``mt`` (which depend on b and k_gr only), then the active force."""
    rho = mt[0]
    return (
        rho,
        rho * rho * c,
        mt[1],
        mt[2],
        mt[3],
        mt[4],
        mt[5],
        mt[6],
        mt[7],
        mt[8],
        mt[9],
        mt[10],
        mt[11],
        mt[12],
        mt[13],
        mt[14],
        mt[15],
        force,
    )


def _mass_terms(b, k_gr, cr, gear, kind):
    """The step terms that depend on the inertance and the gear ratio only: ρ, ρ²k, the
    coefficients of suspension_derivative's accelerations (the mass matrix's inverse
    applied to the body and tyre forces), then the series node's terms of
    :func:`_node_terms` (compiled by its overload)."""
    raise NotImplementedError("compiled only")


@overload(_mass_terms, prefer_literal=True)
def _mass_terms_overload(b, k_gr, cr, gear, kind):
    def terms(b, k_gr, cr, gear, kind):
        if gear:
            rho = k_gr / (k_gr - 1.0)
        else:
            rho = 1.0
        m_gr = cr[6]
        m11 = cr[0] + b + m_gr * rho * rho
        m12 = -b + m_gr * rho * (1.0 - rho)
        m22 = cr[1] + b + m_gr * ((1.0 - rho) * (1.0 - rho))
        det = m11 * m22 - m12 * m12
        return (
            rho,
            rho * rho * cr[2],
            (m22 + m12) / det,
            m12 / det,
            m11 / det,
            (m11 + m12) / det,
            *_node_terms(kind, cr, m11, m12, m22),
        )

    return terms


def _node_terms(kind, cr, m11, m12, m22):
    """The step terms' rows 7–16 for the series node (``kind``: 0 none, 1 first order,
    2 inertial; compiled by its overload, so a variant compiles only its own node's): a
    first-order node's rate and branch force as coefficients on the state
    (model.node_coefficients, as the reference); an inertial node's 3×3 mass matrix
    inverted by its cofactors, as the reference does (simulate.suspension_derivative), its
    six entries and the three differences that multiply the main strut's force; zeros
    without a node."""
    raise NotImplementedError("compiled only")


@overload(_node_terms, prefer_literal=True)
def _node_terms_overload(kind, cr, m11, m12, m22):
    def none(kind, cr, m11, m12, m22):
        return (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)

    def first_order(kind, cr, m11, m12, m22):
        yc, bc = _node_coefficients(cr[8], cr[9], cr[11], cr[12])
        return (yc[0], yc[1], yc[2], yc[3], yc[4], bc[0], bc[1], bc[2], bc[3], bc[4])

    def inertial(kind, cr, m11, m12, m22):
        i00, i01, i02, i11, i12, i22 = _inertial_node_inverse(m11, m12, m22, cr[10], cr[13])
        return (0.0, i00, i01, i02, i11, i12, i22, i00 - i01, i01 - i11, i02 - i12)

    def either(kind, cr, m11, m12, m22):
        if kind == 1:
            return _node_terms(1, cr, m11, m12, m22)
        if kind == 2:
            return _node_terms(2, cr, m11, m12, m22)
        return _node_terms(0, cr, m11, m12, m22)

    if isinstance(kind, types.IntegerLiteral):
        return (none, first_order, inertial)[kind.literal_value]
    return either


# --- the variant switches ------------------------------------------------------------------
# A variant kernel passes the table and coil switches as numba literals; these overloads
# then hand numba only the variant's own branch, so a kernel without a table or a coil never
# types or compiles the table lookup or the coil's functions (with a run-time switch, the
# general kernel's, they keep both branches).


def _damper(v_r, m, use_table, gear, tv, tf, ts, lo, hi, e, j):
    """(main damper force N, table index) at the strut speed ``v_r`` (m/s), the setting's
    ρ²c v_r or ρ f(ρ v_r) of the table (compiled by its overload)."""
    raise NotImplementedError("compiled only")


@overload(_damper, prefer_literal=True)
def _damper_overload(v_r, m, use_table, gear, tv, tf, ts, lo, hi, e, j):
    def linear(v_r, m, use_table, gear, tv, tf, ts, lo, hi, e, j):
        return m[1] * v_r, j

    def table(v_r, m, use_table, gear, tv, tf, ts, lo, hi, e, j):
        # without a gear ρ = 1 and the products by ρ are exact: selects keep them off the
        # stage's critical path (the same numbers)
        rho = m[0]
        fv, j = table_force(rho * v_r if gear else v_r, tv, tf, ts, lo, hi, e, j)
        return (rho * fv if gear else fv), j

    def either(v_r, m, use_table, gear, tv, tf, ts, lo, hi, e, j):
        # the literal-switch overloads, chosen per design at run time
        if use_table:
            return _damper(v_r, m, True, gear, tv, tf, ts, lo, hi, e, j)
        return _damper(v_r, m, False, gear, tv, tf, ts, lo, hi, e, j)

    if isinstance(use_table, types.BooleanLiteral):
        return table if use_table.literal_value else linear
    return either


@numba.njit(inline="always", no_cpython_wrapper=True, no_cfunc_wrapper=True)
def _law_rows(p, car):
    # the law's parameter row and the car row as tuples: the decide, a call of its own,
    # then takes them in registers, without the reference counting of array arguments
    # (measured 1.2–2× faster); inlined into each caller (numba's IR), so nothing of its own
    pt = (p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8], p[9], p[10], p[11])
    pt = (*pt, p[12], p[13])
    ct = (car[0], car[1], car[2], car[3], car[4], car[5], car[6], car[7])
    return pt, ct


def _law(law_code, law, p, car, z_s, z_u, v_s, v_u, zg, as_prev, au_prev):
    """(c N·s/m, b kg, force N, k_gr) of the design's law for the step (compiled by its
    overload): with ``law_code`` :data:`MIXED_LAWS`, the design's law ``law`` decided by
    :func:`~dihw.vehicle.compiled_laws.decide_state`; with a law's code (a variant whose
    designs all have that law), its decide inlined with the code a constant, so only its
    own branch is left (the same numbers); with ``LAW_PASSIVE``, the car's own c, b and
    k_gr, as the passive law decides them."""
    raise NotImplementedError("compiled only")


@overload(_law, prefer_literal=True)
def _law_overload(law_code, law, p, car, z_s, z_u, v_s, v_u, zg, as_prev, au_prev):
    def passive(law_code, law, p, car, z_s, z_u, v_s, v_u, zg, as_prev, au_prev):
        return car[3], car[5], 0.0, car[7]

    def decide(law_code, law, p, car, z_s, z_u, v_s, v_u, zg, as_prev, au_prev):
        pt, ct = _law_rows(p, car)
        return decide_state(law, pt, ct, z_s, z_u, v_s, v_u, zg, as_prev, au_prev)

    def decide_one(law_code, law, p, car, z_s, z_u, v_s, v_u, zg, as_prev, au_prev):
        # the same decide inlined, on the variant's constant code: the call, its argument
        # passing and the other laws' branches are gone (1.06–1.23× on a whole simulation)
        pt, ct = _law_rows(p, car)
        return decide_law(law_code, pt, ct, z_s, z_u, v_s, v_u, zg, as_prev, au_prev)

    if isinstance(law_code, types.IntegerLiteral) and law_code.literal_value != MIXED_LAWS:
        return passive if law_code.literal_value == LAW_PASSIVE else decide_one
    return decide  # the general kernel decides every design's law


def _coil(use_coil, c, x, i_coil, energy, cp, cm, map_head, map_off, map_data):
    """(c N·s/m, coil current A, energy J, step's mean current A, command A) after the
    coil: as CoilControlled.decide, the current commanded for the law's ``c``, one driver
    step, the damping of the mean current (without a coil, ``c`` unchanged; compiled by
    its overload)."""
    raise NotImplementedError("compiled only")


@overload(_coil, prefer_literal=True)
def _coil_overload(use_coil, c, x, i_coil, energy, cp, cm, map_head, map_off, map_data):
    def none(use_coil, c, x, i_coil, energy, cp, cm, map_head, map_off, map_data):
        return c, i_coil, energy, 0.0, 0.0

    def coil(use_coil, c, x, i_coil, energy, cp, cm, map_head, map_off, map_data):
        vr_now = x[3] - x[2]
        cmd = _map_current(c, vr_now, map_head[cm], map_data, map_off[cm])
        i_coil, i_mean, en = _driver_step(cp, i_coil, cmd)
        energy = energy + en
        c = _map_damping(i_mean, vr_now, map_head[cm], map_data, map_off[cm])
        return c, i_coil, energy, i_mean, cmd

    def either(use_coil, c, x, i_coil, energy, cp, cm, map_head, map_off, map_data):
        if use_coil:
            return _coil(True, c, x, i_coil, energy, cp, cm, map_head, map_off, map_data)
        return _coil(False, c, x, i_coil, energy, cp, cm, map_head, map_off, map_data)

    if isinstance(use_coil, types.BooleanLiteral):
        return coil if use_coil.literal_value else none
    return either


def _rhs(x, zg, m, cr, kind, use_table, gear, tv, tf, ts, lo, hi, e, j):
    """(dx/dt, table index) at state ``x`` (a 6-tuple; rows 4–5 unused without a node):
    suspension_derivative for one design, with the step terms ``m`` of :func:`_step_terms`
    (compiled by its overload: a variant types only its own layout's derivative)."""
    raise NotImplementedError("compiled only")


@overload(_rhs, prefer_literal=True)
def _rhs_overload(x, zg, m, cr, kind, use_table, gear, tv, tf, ts, lo, hi, e, j):
    def either(x, zg, m, cr, kind, use_table, gear, tv, tf, ts, lo, hi, e, j):
        if kind == 0:
            return _rhs(x, zg, m, cr, 0, use_table, gear, tv, tf, ts, lo, hi, e, j)
        if kind == 1:
            return _rhs(x, zg, m, cr, 1, use_table, gear, tv, tf, ts, lo, hi, e, j)
        return _rhs(x, zg, m, cr, 2, use_table, gear, tv, tf, ts, lo, hi, e, j)

    if isinstance(kind, types.IntegerLiteral):
        # the layouts' derivatives, each compiled as this overload's implementation
        return (_rhs_plain, _rhs_first_order, _rhs_inertial)[kind.literal_value]
    return either


def _rhs_plain(x, zg, m, cr, kind, use_table, gear, tv, tf, ts, lo, hi, e, j):
    # no series branch: the body force is the main strut's
    z_s, z_u, v_s, v_u = x[0], x[1], x[2], x[3]
    damper, j = _damper(v_u - v_s, m, use_table, gear, tv, tf, ts, lo, hi, e, j)
    f_main = (m[2] * (z_u - z_s) + m[17]) + damper
    f_tyre = cr[4] * (zg - z_u)
    acc_s = m[3] * f_main - m[4] * f_tyre
    acc_u = m[5] * f_tyre - m[6] * f_main
    return (v_s, v_u, acc_s, acc_u, 0.0, 0.0), j


def _rhs_first_order(x, zg, m, cr, kind, use_table, gear, tv, tf, ts, lo, hi, e, j):
    # a first-order series node y: its rate, then the body force through the branch
    z_s, z_u, v_s, v_u, y = x[0], x[1], x[2], x[3], x[4]
    damper, j = _damper(v_u - v_s, m, use_table, gear, tv, tf, ts, lo, hi, e, j)
    f_main = (m[2] * (z_u - z_s) + m[17]) + damper
    f_tyre = cr[4] * (zg - z_u)
    y_dot = ((m[7] * z_u + m[8] * z_s) + (m[9] * v_u + m[10] * v_s)) - m[11] * y
    f_branch = ((m[12] * z_u + m[13] * z_s) + (m[14] * v_u + m[15] * v_s)) + m[16] * y
    f_body = f_main + f_branch
    acc_s = m[3] * f_body - m[4] * f_tyre
    acc_u = m[5] * f_tyre - m[6] * f_body
    return (v_s, v_u, acc_s, acc_u, y_dot, 0.0), j


def _rhs_inertial(x, zg, m, cr, kind, use_table, gear, tv, tf, ts, lo, hi, e, j):
    # an inertial series node (y, ẏ): the step's inverse 3×3 mass matrix applied to the forces
    z_s, z_u, v_s, v_u, y, v_y = x[0], x[1], x[2], x[3], x[4], x[5]
    damper, j = _damper(v_u - v_s, m, use_table, gear, tv, tf, ts, lo, hi, e, j)
    f_main = (m[2] * (z_u - z_s) + m[17]) + damper
    f_tyre = cr[4] * (zg - z_u)
    k1, c1, k2, c2 = cr[8], cr[9], cr[11], cr[12]
    f1 = k1 * (z_u - y) + c1 * (v_u - v_y)
    f2 = k2 * (y - z_s) + c2 * (v_y - v_s)
    rest = f_tyre - f1
    node = f1 - f2
    acc0 = (m[8] * f2 + m[9] * rest + m[10] * node) + m[14] * f_main
    acc1 = (m[9] * f2 + m[11] * rest + m[12] * node) + m[15] * f_main
    acc2 = (m[10] * f2 + m[12] * rest + m[13] * node) + m[16] * f_main
    return (v_s, v_u, acc0, acc1, v_y, acc2), j


@numba.njit(**_HELPER)
def _axpy(x, a, k):
    # x + a k on 6-tuples, as the reference's xs + (h a) k, every row (summing only a
    # layout's own, through a literal overload, saved ~3 % of a simulation and added
    # 1.2-1.4 s to the cold compile of two variants, measured)
    return (
        x[0] + a * k[0],
        x[1] + a * k[1],
        x[2] + a * k[2],
        x[3] + a * k[3],
        x[4] + a * k[4],
        x[5] + a * k[5],
    )


@numba.njit(**_HELPER)
def _sign(x):
    if x > 0:
        return 1.0
    if x < 0:
        return -1.0
    return 0.0


@numba.njit(**_HELPER)
def _driver_step(cp, i0, i_cmd):
    """(i1, i_mean, energy) of one step: coil_driver.driver_step for one design, operation
    for operation (L, or L(i0) from the row's table as np.interp evaluates it)."""
    L, R, U, wc, i_lim, dt = cp[0], cp[1], cp[2], cp[3], cp[4], cp[5]
    m = int(cp[6])
    if m > 0:
        L = _interp(i0, cp[7 : 7 + m], cp[7 + m : 7 + 2 * m], 0, m)
    cmd = min(max(i_cmd, -i_lim), i_lim)
    inf = np.isinf(wc)
    if inf:
        e_lin = 0.0
        if cmd > i0:
            u_start = U
        elif cmd < i0:
            u_start = -U
        else:
            u_start = R * cmd
    else:
        e_lin = np.exp(-wc * dt)
        u_start = R * i0 + L * wc * (cmd - i0)
    i1_lin = cmd + (i0 - cmd) * e_lin
    u_end = R * i1_lin + L * (0.0 if inf else wc) * (cmd - i1_lin)
    free = abs(u_start) <= U * (1 + 1e-12) and abs(u_end) <= U * (1 + 1e-12)
    if inf:
        free = free and cmd == i0
    if free:
        if inf:
            mean_lin = i1_lin
        else:
            mean_lin = cmd + (i0 - cmd) * (1 - e_lin) / (wc * dt)
        u_mean = 0.5 * (u_start + u_end)
        return i1_lin, mean_lin, max(u_mean * mean_lin, 0.0) * dt
    s = _sign(u_start)
    tau = L / R
    target = s * U / R
    e_sat = np.exp(-dt / tau)
    i1 = target + (i0 - target) * e_sat
    mean = target + (i0 - target) * tau / dt * (1 - e_sat)
    over = i1 > cmd if s > 0 else i1 < cmd
    if over:  # the command is reached at t* inside the step; the loop then holds it there
        t_star = tau * np.log(max((i0 - target) / (cmd - target), 1.0))
        part = target * t_star + (i0 - target) * tau * (1 - np.exp(-t_star / tau))
        i1 = cmd
        mean = (part + cmd * (dt - t_star)) / dt
    return i1, mean, max(s * U * mean, 0.0) * dt


@numba.njit(**_HELPER)
def _ppoly(x, xs, coef, m):
    # scipy PPoly at x in [xs[0], xs[m-1]]: the piece with xs[k] <= x < xs[k+1] (the last
    # piece at the right end), then the sum of c_j s^j, lowest power first, as scipy does
    if x >= xs[m - 1]:
        k = m - 2
    else:
        k = 0
        hi = m - 1
        while hi - k > 1:
            mid = (k + hi) // 2
            if xs[mid] <= x:
                k = mid
            else:
                hi = mid
    s = x - xs[k]
    res = 0.0
    z = 1.0
    for kp in range(4):
        res = res + coef[4 * k + 3 - kp] * z * 1.0
        if kp < 3:
            z *= s
    return res


@numba.njit(**_HELPER)
def _speed_rows(v, head, data, o):
    # the damping at each current for the speed |v| (CurrentSpeedDampingMap._rows)
    m, nv = head[1], head[2]
    vel = data[o + m : o + m + nv]
    vv = min(max(abs(v), 0.0), vel[nv - 1])
    rows = np.empty(m)
    for j in range(m):
        rows[j] = _interp(vv, vel, data[o + m + nv + j * nv : o + m + nv + (j + 1) * nv], 0, nv)
    return rows


@numba.njit(**_HELPER)
def _map_damping(i, v, head, data, o):
    """c(|i|) or c(|i|, |v|), N·s/m, as the map's damping_at."""
    m = head[1]
    cur = data[o : o + m]
    a = min(max(abs(i), 0.0), cur[m - 1])
    if head[0] == MAP_PCHIP:
        return _ppoly(a, cur, data[o + 2 * m : o + 2 * m + 4 * (m - 1)], m)
    return _interp(a, cur, _speed_rows(v, head, data, o), 0, m)


@numba.njit(**_HELPER)
def _map_current(c, v, head, data, o):
    """The current giving damping ``c`` (at |v|), A, as the map's current_for."""
    m = head[1]
    if head[0] == MAP_PCHIP:
        damp = data[o + m : o + 2 * m]
        cc = min(max(c, damp[0]), damp[m - 1])
        base = o + 2 * m + 4 * (m - 1)
        return _ppoly(cc, damp, data[base : base + 4 * (m - 1)], m)
    return _interp(c, _speed_rows(v, head, data, o), data[o : o + m], 0, m)


# not on disk: it is specialised per variant (literal arguments), and numba's cache index of
# a function with several keys can cross them between processes compiling at once (see
# _verified_kernel); its code reaches the disk inside each variant kernel, which checks it
@numba.njit(**(_HELPER | {"cache": False}))
def _design_loop(
    d,
    car,
    layout,
    law,
    law_params,
    table,
    road,
    tab_v,
    tab_f,
    tab_s,
    tab_off,
    tab_ends,
    z_grid,
    z_stage,
    ha,
    hb,
    weights,
    hist,
    sums,
    finite,
    coil,
    coil_params,
    map_head,
    map_off,
    map_data,
    coil_hist,
    kind,
    use_table,
    use_coil,
    law_code,
):
    """Simulate design ``d`` of the batch; write its histories and sums.

    ``kind`` (the series branch: 0 none, 1 first order, 2 inertial), ``use_table``,
    ``use_coil`` and ``law_code`` (see :func:`variant_kernel`'s ``law``) are the design's
    variant. A variant kernel passes them as compile-time constants (numba literals), so
    numba's literal overloads (:func:`_rhs`, :func:`_damper`, :func:`_coil`, :func:`_law`)
    hand it only the variant's own branches to type; the general kernel passes them as
    values read from the batch (and decides every design's law).

    The state and the six stage derivatives are tuples (registers, no arrays), the
    terms constant over a step are computed once per step, and the stage-0 derivative
    is the sample's own when the road height there is the sample's (always, for grids
    built by time_grid), so a step costs six derivative evaluations, as the reference's.
    """
    n_t = z_grid.shape[1]
    steps = n_t - 1
    record = hist.shape[1] > 0
    cr = car[d]
    gear = layout[d, 0] != 0
    tab = table[d]
    lw = law[d]
    lp = law_params[d]
    r = road[d]
    lo = hi = j = 0
    e = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    if tab >= 0:
        lo, hi = tab_off[tab], tab_off[tab + 1]
        j = lo
        te = tab_ends[tab]
        e = (te[0], te[1], te[2], te[3], te[4], te[5], te[6], te[7])
    a10 = ha[1, 0]
    a20, a21 = ha[2, 0], ha[2, 1]
    a30, a31, a32 = ha[3, 0], ha[3, 1], ha[3, 2]
    a40, a41, a42, a43 = ha[4, 0], ha[4, 1], ha[4, 2], ha[4, 3]
    a50, a51, a52, a53, a54 = ha[5, 0], ha[5, 1], ha[5, 2], ha[5, 3], ha[5, 4]
    b0, b2, b3, b4, b5 = hb[0], hb[2], hb[3], hb[4], hb[5]
    tv, tf, ts = tab_v, tab_f, tab_s
    x = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    as_prev = 0.0
    au_prev = 0.0
    s_acc = s_tyre = s_defl = 0.0
    peak = -np.inf
    vmax = 0.0
    cm = coil[d]
    cp = coil_params[d]
    i_coil = 0.0  # the coil current, A: the extra state, advanced once per sample
    energy = 0.0
    held = (np.nan, np.nan, np.nan, np.nan)  # the c, b, force and k_gr of m (NaN: none yet)
    mt = _mass_terms(0.0, 2.0, cr, gear, kind)
    m = _step_terms(0.0, 0.0, mt)
    for i in range(n_t):
        zg = z_grid[r, i]
        c, b, force, k_gr = _law(law_code, lw, lp, cr, x[0], x[1], x[2], x[3], zg, as_prev, au_prev)
        c, i_coil, energy, i_mean, cmd = _coil(
            use_coil, c, x, i_coil, energy, cp, cm, map_head, map_off, map_data
        )
        if use_coil and record:
            coil_hist[0, i, d] = i_mean
            coil_hist[1, i, d] = cmd
        # the step terms change only with the setting, and their divisions only with b and
        # k_gr: each part is recomputed when what it depends on changes (a two-state law
        # holds its setting for many samples, a continuous law or LQR its b and k_gr), so
        # the stages need not wait for them (the same numbers: the same functions of the
        # same values)
        if c != held[0] or b != held[1] or force != held[2] or k_gr != held[3]:
            if b != held[1] or k_gr != held[3]:
                mt = _mass_terms(b, k_gr, cr, gear, kind)
            m = _step_terms(c, force, mt)
            held = (c, b, force, k_gr)
        dx, j = _rhs(x, zg, m, cr, kind, use_table, gear, tv, tf, ts, lo, hi, e, j)
        as_prev = dx[2]
        au_prev = dx[3]
        if record:
            hist[0, i, d] = x[0]
            hist[1, i, d] = x[1]
            hist[2, i, d] = x[2]
            hist[3, i, d] = x[3]
            hist[4, i, d] = dx[2]
            hist[5, i, d] = dx[3]
            hist[6, i, d] = c
            hist[7, i, d] = b
            hist[8, i, d] = force
        w = weights[i]
        tyre = cr[4] * (zg - x[1])
        zr = x[1] - x[0]
        s_acc += w * dx[2] * dx[2]
        s_tyre += w * tyre * tyre
        s_defl += w * zr * zr
        if x[0] > peak:
            peak = x[0]
        vr = abs(x[3] - x[2])
        if vr > vmax:
            vmax = vr
        if i == steps:
            break
        k0 = dx
        z0 = z_stage[r, i, 0]
        if z0 != zg:
            k0, j = _rhs(x, z0, m, cr, kind, use_table, gear, tv, tf, ts, lo, hi, e, j)
        xs = _axpy(x, a10, k0)
        k1, j = _rhs(xs, z_stage[r, i, 1], m, cr, kind, use_table, gear, tv, tf, ts, lo, hi, e, j)
        xs = _axpy(_axpy(x, a20, k0), a21, k1)
        k2, j = _rhs(xs, z_stage[r, i, 2], m, cr, kind, use_table, gear, tv, tf, ts, lo, hi, e, j)
        xs = _axpy(_axpy(_axpy(x, a30, k0), a31, k1), a32, k2)
        k3, j = _rhs(xs, z_stage[r, i, 3], m, cr, kind, use_table, gear, tv, tf, ts, lo, hi, e, j)
        xs = _axpy(_axpy(_axpy(_axpy(x, a40, k0), a41, k1), a42, k2), a43, k3)
        k4, j = _rhs(xs, z_stage[r, i, 4], m, cr, kind, use_table, gear, tv, tf, ts, lo, hi, e, j)
        xs = _axpy(_axpy(_axpy(_axpy(_axpy(x, a50, k0), a51, k1), a52, k2), a53, k3), a54, k4)
        k5, j = _rhs(xs, z_stage[r, i, 5], m, cr, kind, use_table, gear, tv, tf, ts, lo, hi, e, j)
        # DP5's b_1 is 0; the reference skips it too
        x = _axpy(_axpy(_axpy(_axpy(_axpy(x, b0, k0), b2, k2), b3, k3), b4, k4), b5, k5)
    sums[d, 0] = s_acc
    sums[d, 1] = s_tyre
    sums[d, 2] = s_defl
    sums[d, 3] = peak
    sums[d, 4] = vmax
    sums[d, 5] = energy
    ok = 1
    n_x = 4 if kind == 0 else (5 if kind == 1 else 6)
    for q in range(n_x):
        if not np.isfinite(x[q]):
            ok = 0
    finite[d] = ok


@numba.njit(cache=True, nogil=True)
def _kernel_general(
    designs,
    car,
    layout,
    law,
    law_params,
    table,
    road,
    tab_v,
    tab_f,
    tab_s,
    tab_off,
    tab_ends,
    z_grid,
    z_stage,
    ha,
    hb,
    weights,
    hist,
    sums,
    finite,
    coil,
    coil_params,
    map_head,
    map_off,
    map_data,
    coil_hist,
):
    # one loop for every variant, the variant read per design (the engine before issue 14's
    # variant kernels; kept as the benchmarks' same-run baseline)
    for q in range(designs.size):
        d = designs[q]
        _design_loop(
            d,
            car,
            layout,
            law,
            law_params,
            table,
            road,
            tab_v,
            tab_f,
            tab_s,
            tab_off,
            tab_ends,
            z_grid,
            z_stage,
            ha,
            hb,
            weights,
            hist,
            sums,
            finite,
            coil,
            coil_params,
            map_head,
            map_off,
            map_data,
            coil_hist,
            layout[d, 1],
            table[d] >= 0,
            coil[d] >= 0,
            MIXED_LAWS,
        )


def _make_variant_kernel(
    kind: int, use_table: bool, use_coil: bool, law_code: int, cache: bool = True
):
    """The kernel of one variant: :func:`_design_loop` with the variant as constants.

    The closure's cell contents (``kind``, ``use_table``, ``use_coil``, ``law_code``) are
    compile-time constants to numba, which passes them on as literals, and numba's disk
    cache keys a closure's entries by a hash of its cell contents as well as its bytecode
    and signature, so each variant is compiled once, cached apart and never served for
    another. The cells also hold the engines' source fingerprint (``sources``), so code
    compiled from other sources of the laws or tables it calls is never served either
    (:mod:`dihw.vehicle.compiled_cache`). ``cache=False`` compiles it in memory only.
    """
    sources = ENGINE_FINGERPRINT

    # returns the variant and the fingerprint it was compiled with
    @numba.njit(cache=cache, nogil=True)
    def variant_kernel(
        designs,
        car,
        layout,
        law,
        law_params,
        table,
        road,
        tab_v,
        tab_f,
        tab_s,
        tab_off,
        tab_ends,
        z_grid,
        z_stage,
        ha,
        hb,
        weights,
        hist,
        sums,
        finite,
        coil,
        coil_params,
        map_head,
        map_off,
        map_data,
        coil_hist,
    ):
        for q in range(designs.size):
            _design_loop(
                designs[q],
                car,
                layout,
                law,
                law_params,
                table,
                road,
                tab_v,
                tab_f,
                tab_s,
                tab_off,
                tab_ends,
                z_grid,
                z_stage,
                ha,
                hb,
                weights,
                hist,
                sums,
                finite,
                coil,
                coil_params,
                map_head,
                map_off,
                map_data,
                coil_hist,
                kind,
                use_table,
                use_coil,
                law_code,
            )
        # what this code was compiled as, for _verified_kernel to check
        return sources, kind, use_table, use_coil, law_code

    return variant_kernel


# numba does not invalidate this module's cached functions when the laws or tables they
# call change in their own files; the stamp beside the cache does (see compiled_cache)
flush_if_sources_changed(sys.modules[__name__])

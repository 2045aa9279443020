"""Compiled full-car engine: the 7-DOF DP5 run with table dampers and per-corner laws, in numba.

The reference is the Python loop of :func:`dihw.vehicle.full_car.simulate.simulate_full_car`
(``engine="reference"``); this kernel repeats its arithmetic (the same operator
M⁻¹ [−K | E K_t | −Sᵀ], built in numpy, the same stage road heights, interpolated in the
kernel for a sampled road, and the tables' ``np.interp`` numbers, the tables stacked by
:func:`dihw.vehicle.compiled_table.table_arrays`) and is held to it at 1e-9 in
tests/test_vehicle_compiled.py and tests/test_vehicle_fullcar_compiled.py. It covers

* passive corners (constant c and b per corner and member), with a
  :class:`~dihw.vehicle.damper_curve.ForceVelocityTable` at any corner or none;
* the built-in quarter-car laws on every corner
  (:func:`~dihw.vehicle.full_car.control.corner_controller`: two-state and continuous
  sky/ground-hook, force cancellation, switchable inerter, the study's cases 5–7,
  limited displacement, free-play inerter, LQR semi-active), decided per corner and
  sample by :func:`dihw.vehicle.compiled_laws.decide_law` as the reference's
  :class:`~dihw.vehicle.full_car.control.CornerControl` does, with or without tables.
  A switched inertance changes the mass matrix: the operators of the 16 on/off
  combinations of the four corners are built once, in numpy as the reference builds
  its one, and the kernel picks the combination decided.

Other per-corner hooks (Python callables, coil-commanded laws) stay on the reference engine.

The kernel is specialised by variant: with or without table dampers, with or without a
corner law, and recording the histories or only the sums of the ride metrics (:data:`SUMS`,
accumulated sample by sample from the numbers the histories would hold, for
:func:`~dihw.vehicle.full_car.simulate.simulate_full_car_metrics`). :func:`full_car_kernel`
builds one compiled function per variant, lazily, the first time a batch needs it, so a
run compiles only what it uses (the pipeline's case, a passive car with tables and no
histories, compiles no law, no inertance switching and no history stores). The variant
flags are closure constants: numba prunes the branches they switch off before it compiles,
and its on-disk cache keys each variant by them (the hash of the closure's cells is part
of the cache index key), so the cache never serves one variant for another. Batches of
:data:`PARALLEL_FROM` or more members run in threads over slices of the batch (the kernel
releases the GIL), which needs no separately compiled parallel kernel.
"""

from __future__ import annotations

import contextlib
import functools
import itertools
import sys
import threading
import warnings
from dataclasses import dataclass
from typing import Any

import numba
import numpy as np

from dihw.vehicle.compiled_cache import (
    ENGINE_FINGERPRINT,
    flush_if_sources_changed,
    verified_kernel,
)
from dihw.vehicle.compiled_laws import decide_law
from dihw.vehicle.compiled_table import table_arrays, table_force
from dihw.vehicle.dp5 import scaled_tableau
from dihw.vehicle.kernel_threads import run_in_threads

__all__ = [
    "PARALLEL_FROM",
    "SUMS",
    "CompiledRun",
    "checked_kernel",
    "full_car_kernel",
    "run_full_car_compiled",
]

#: Batches of at least this many members run in threads (numba.config.NUMBA_NUM_THREADS).
PARALLEL_FROM = 8

#: Columns of the kernel's per-member sums without histories, in this order (SI units): Σ over
#: the samples of the squared heave, roll and pitch accelerations; of each corner's squared
#: dynamic tyre load k_t (z_g − z_u) and squared deflection δ = S q (FL, FR, RL, RR); the
#: largest |roll|, |pitch| and strut speed |δ̇| (over the corners) of any sample.
SUMS = (
    *("acc_heave", "acc_roll", "acc_pitch"),
    *(f"tyre_{w}" for w in ("FL", "FR", "RL", "RR")),
    *(f"deflection_{w}" for w in ("FL", "FR", "RL", "RR")),
    *("peak_roll", "peak_pitch", "peak_strut_speed"),
)


@dataclass(frozen=True)
class CompiledRun:
    """What one compiled batch returns: histories, or the metrics' sums.

    Attributes
    ----------
    x, a : numpy.ndarray or None
        States (n_batch, n, 14) and accelerations (n_batch, n, 7), SI; None without histories.
    c, b : numpy.ndarray or None
        Under a law (with histories), each corner's damping (N·s/m) and inertance (kg) held
        over the step from each sample, (n_batch, n, 4); else None.
    road : numpy.ndarray or None
        On a sampled road (with histories), the heights interpolated at the samples,
        (n_road, n, 4), m (one road for all members or one per member); else None.
    last : numpy.ndarray
        The state at the last sample, (n_batch, 14).
    sums : numpy.ndarray or None
        Without histories, the :data:`SUMS` of each member, (n_batch, len(SUMS)); else None.
    law_bad : tuple or None
        Without histories, under a law that decided a negative or non-finite c or b: its
        first sample and the c (N·s/m) and b (kg) of the members and corners decided wrongly
        there (``(j, c, b)``); else None.
    """

    x: np.ndarray | None
    a: np.ndarray | None
    c: np.ndarray | None
    b: np.ndarray | None
    road: np.ndarray | None
    last: np.ndarray
    sums: np.ndarray | None
    law_bad: tuple[int, np.ndarray, np.ndarray] | None


def run_full_car_compiled(
    ops: np.ndarray,
    op_of: np.ndarray,
    s_map: np.ndarray,
    c: np.ndarray,
    strut_table: np.ndarray,
    tables: list,
    x0: np.ndarray,
    samples: np.ndarray,
    stage_z: np.ndarray,
    dt: float,
    law: dict | None = None,
    rows: np.ndarray | None = None,
    stage_index: np.ndarray | None = None,
    stage_weight: np.ndarray | None = None,
    sample_index: np.ndarray | None = None,
    sample_weight: np.ndarray | None = None,
    k_t: np.ndarray | None = None,
    record: bool = True,
) -> CompiledRun:
    """States (n_batch, n, 14), accelerations (n_batch, n, 7) and, under a law, the
    per-corner damping and inertance held over each step (n_batch, n, 4); or, with
    ``record=False``, only each member's sums of the ride metrics (:data:`SUMS`).

    Parameters
    ----------
    ops : ndarray (n_ops, 7, 15)
        Operators M⁻¹ [−K | E K_t | −Sᵀ]: one per member (passive), or the 16
        inertance combinations of a law, combination ``mask`` (bit w: corner w at its
        higher inertance) at ``op_of[m] + mask``.
    op_of : ndarray (n_batch,) of int
        Index of member m's (first) operator in ``ops``.
    s_map : ndarray (4, 7)
        Strut deflection map S (δ = S q); its first three columns are −G (corner heights
        of the body, z_s = G (z, φ, θ)).
    c : ndarray (n_batch, 4)
        Linear damping per corner, N·s/m (passive; a law decides its own).
    strut_table : ndarray (n_batch, 4) of int
        Index into ``tables`` of each strut's table damper, -1 for none.
    tables : list of ForceVelocityTable
        The distinct tables.
    x0 : ndarray (n_batch, 14)
        Initial (q, q̇).
    samples : ndarray (n, n_road, 4) or None
        Road heights at the samples, m (n_road is 1 or n_batch); None with ``rows``.
    stage_z : ndarray (n − 1, 6, n_road, 4) or None
        Road heights at the DP5 stage times, m; None with ``rows``.
    dt : float
        Step, s.
    law : dict, optional
        The corners' law: ``code`` (4,) int, ``params`` (4, 14) and ``car`` (4, 14) of
        :func:`~dihw.vehicle.quarter_car.compiled.encode_case` for the corners' quarter
        cars, and ``b_high`` (4,), the higher inertance level of each corner, kg.
    rows, stage_index, stage_weight : ndarray, optional
        A sampled road instead of ``stage_z``: its rows (n_road, n_rows, 4), m, and each
        stage's row and weight (n − 1, 6) of :func:`~dihw.vehicle.full_car.roads.stage_positions`;
        the kernel interpolates (1 − w) rows[i] + w rows[i + 1] as the reference's road
        function does (the same numbers, without a (n − 1, 6, n_road, 4) array).
    sample_index, sample_weight : ndarray, optional
        With ``rows``: each sample's row and weight (n,) of
        :func:`~dihw.vehicle.full_car.roads.sample_positions`, interpolated alike.
    k_t : ndarray (4,), optional
        Tyre stiffness per corner, N/m: needed without histories (the tyre-load sums).
    record : bool
        Record the histories (True) or only the sums (False: a kernel of its own).

    Returns
    -------
    CompiledRun
    """
    n_batch = x0.shape[0]
    if rows is None:
        n = samples.shape[0]
        rows = np.zeros((1, 0, 4))
        stage_index = np.zeros((0, 6), dtype=np.int64)
        stage_weight = np.zeros((0, 6))
        sample_index = np.zeros(0, dtype=np.int64)
        sample_weight = np.zeros(0)
        stage_z = np.moveaxis(stage_z, 2, 0)
        samples = np.moveaxis(samples, 1, 0)  # road-major, as the outputs
    else:  # the kernel interpolates the samples too (and records them with the histories)
        n = sample_index.shape[0]
        stage_z = np.zeros((1, 0, 6, 4))
        samples = np.zeros((1, 0, 4))
    n_road = rows.shape[0] if samples.shape[1] == 0 else samples.shape[0]
    tab_v, tab_f, tab_s, tab_off, tab_ends = table_arrays(tables)
    ha, hb = scaled_tableau(dt)
    if record:
        # member-major: each member's history is one contiguous block (time-major writes
        # from a member's loop jump a row of the whole batch per sample: a page per step)
        out_x = np.empty((n_batch, n, 14))
        out_a = np.empty((n_batch, n, 7))
        sums = np.zeros((0, len(SUMS)))
    else:
        out_x, out_a = np.zeros((0, 0, 14)), np.zeros((0, 0, 7))
        sums = np.zeros((n_batch, len(SUMS)))
        if k_t is None:
            raise ValueError("the sums without histories need k_t")
    out_road = np.empty((n_road, n, 4) if record and samples.shape[1] == 0 else (0, 0, 4))
    last = np.empty((n_batch, 14))
    law_bad = np.full(n_batch, -1, dtype=np.int64)  # first sample of a wrong c or b, or -1
    law_bad_cb = np.zeros((n_batch, 8))  # the four c and four b decided there
    k_t = np.zeros(4) if k_t is None else np.ascontiguousarray(k_t, dtype=float)
    if law is None:
        code = np.zeros(0, dtype=np.int64)
        params = car_rows = np.zeros((0, 14))
        b_high = np.zeros(0)
        out_c = out_b = np.zeros((0, 0, 4))
    else:
        code = np.ascontiguousarray(law["code"], dtype=np.int64)
        params = np.ascontiguousarray(law["params"], dtype=float)
        car_rows = np.ascontiguousarray(law["car"], dtype=float)
        b_high = np.ascontiguousarray(law["b_high"], dtype=float)
        shape = (n_batch, n, 4) if record else (0, 0, 4)
        out_c = np.empty(shape)
        out_b = np.empty(shape)
    strut_table = np.ascontiguousarray(strut_table, dtype=np.int64)
    variant = (bool(np.any(strut_table >= 0)), law is not None, bool(record))
    # the road row of each member (one shared row, or one per member)
    road_of = np.arange(n_batch) if n_road > 1 else np.zeros(n_batch, dtype=np.int64)
    # (n_ops, 15, 8): one row per input, its 7 outputs and a zero, so that each row is two
    # packed 4-wide products (the zero column's sum is computed and never read)
    op_rows = np.zeros((ops.shape[0], 15, 8))
    op_rows[:, :, :7] = np.swapaxes(ops, 1, 2)
    args = (
        op_rows,
        np.ascontiguousarray(op_of, dtype=np.int64),
        np.ascontiguousarray(s_map),
        np.ascontiguousarray(s_map.T),  # (7, 4): the four strut velocities as 4-wide sums
        np.ascontiguousarray(c, dtype=float),
        strut_table,
        tab_v,
        tab_f,
        tab_s,
        tab_off,
        tab_ends,
        code,
        params,
        car_rows,
        b_high,
        np.ascontiguousarray(x0, dtype=float),
        np.ascontiguousarray(samples, dtype=float),
        np.ascontiguousarray(stage_z),
        np.ascontiguousarray(rows, dtype=float),
        np.ascontiguousarray(stage_index, dtype=np.uint64),  # unsigned: no wrap-around
        np.ascontiguousarray(stage_weight, dtype=float),
        np.ascontiguousarray(sample_index, dtype=np.uint64),
        np.ascontiguousarray(sample_weight, dtype=float),
        road_of.astype(np.uint64),
        k_t,
        ha,
        hb,
        out_x,
        out_a,
        out_c,
        out_b,
        out_road,
        sums,
        last,
        law_bad,
        law_bad_cb,
    )
    workers = min(int(numba.config.NUMBA_NUM_THREADS), n_batch)
    if n_batch < PARALLEL_FROM:
        workers = 1
    bounds = np.linspace(0, n_batch, workers + 1).round().astype(int)
    with warnings.catch_warnings():  # e.g. a read-only cache folder: not the user's problem
        warnings.simplefilter("ignore", numba.NumbaWarning)
        kernel = checked_kernel(*variant, args)
        run_in_threads(kernel, list(itertools.pairwise(bounds)), args, (0, 0))
    bad = None
    if not record and np.any(law_bad >= 0):
        j = int(law_bad[law_bad >= 0].min())
        at = law_bad_cb[law_bad == j]
        bad = (j, at[:, :4], at[:, 4:])
    return CompiledRun(
        x=out_x if record else None,
        a=out_a if record else None,
        c=out_c if record and law is not None else None,
        b=out_b if record and law is not None else None,
        road=out_road if out_road.shape[0] else None,
        last=last,
        sums=None if record else sums,
        law_bad=bad,
    )


@contextlib.contextmanager
def _slp_vectorised():
    """numba's compilations inside run LLVM's SLP vectoriser (``NUMBA_SLP_VECTORIZE``,
    off by default and read at each compilation; a kernel loaded from the cache is the
    machine code compiled with it).

    It packs the kernel's straight-line 4-wide work (operator rows, stage states) into
    AVX products: without it the restructured kernel measured no faster than before, with
    it 1.3–1.5× (benchmarks/README.md, ``vehicle_fullcar.py``). It does not reassociate
    or contract (no FMA), so the numbers are the scalar code's, bit for bit. The setting is
    process-wide: a lock keeps two runs on threads from restoring it under each other's
    compilation (a compilation elsewhere meanwhile is vectorised too, the same numbers).
    """
    with _SLP_LOCK:
        before = numba.config.SLP_VECTORIZE
        numba.config.SLP_VECTORIZE = 1
        try:
            yield
        finally:
            numba.config.SLP_VECTORIZE = before


_SLP_LOCK = threading.Lock()


_HELPER = dict(cache=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)


@numba.njit(**_HELPER)
def _row(a):
    # the 14 values of a state row, loaded before any store: the stage combinations below
    # then read only registers, which the vectoriser can pack (stores between the loads
    # of an array that may alias keep them scalar)
    return (a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8], a[9], a[10], a[11], a[12], a[13])


@numba.njit(**_HELPER)
def _put(a, t):
    a[0], a[1], a[2], a[3], a[4], a[5], a[6] = t[0], t[1], t[2], t[3], t[4], t[5], t[6]
    a[7], a[8], a[9], a[10], a[11], a[12], a[13] = t[7], t[8], t[9], t[10], t[11], t[12], t[13]


@numba.njit(**_HELPER)
def _axpy(x, a, k):
    # x + a k on 14-tuples, as the reference's xs + (h a) k
    return (
        x[0] + a * k[0],
        x[1] + a * k[1],
        x[2] + a * k[2],
        x[3] + a * k[3],
        x[4] + a * k[4],
        x[5] + a * k[5],
        x[6] + a * k[6],
        x[7] + a * k[7],
        x[8] + a * k[8],
        x[9] + a * k[9],
        x[10] + a * k[10],
        x[11] + a * k[11],
        x[12] + a * k[12],
        x[13] + a * k[13],
    )


@numba.njit(cache=True, inline="always")
def _rhs(x, out, z, op_t, s_t, c, tabs, seg, tab_v, tab_f, tab_s, tlo, thi, tend, tabled):
    # out = [q̇, q̈] with q̈ = op (q, z_g, strut damper forces), the reference's stacked
    # product. Every sum runs in the reference's order; the loops are only interchanged so
    # that independent sums advance together, in scalar accumulators (registers).
    v0 = v1 = v2 = v3 = 0.0
    for i in range(7):
        xi = x[7 + i]
        v0 += xi * s_t[i, 0]
        v1 += xi * s_t[i, 1]
        v2 += xi * s_t[i, 2]
        v3 += xi * s_t[i, 3]
    f0, f1, f2, f3 = c[0] * v0, c[1] * v1, c[2] * v2, c[3] * v3
    if tabled:  # a closure constant of the variant: compiled out without tables
        for w in range(4):
            if tabs[w] >= 0:
                vw = v0 if w == 0 else (v1 if w == 1 else (v2 if w == 2 else v3))
                ft, seg[w] = table_force(vw, tab_v, tab_f, tab_s, tlo[w], thi[w], tend[w], seg[w])
                if w == 0:
                    f0 = f0 + ft
                elif w == 1:
                    f1 = f1 + ft
                elif w == 2:
                    f2 = f2 + ft
                else:
                    f3 = f3 + ft
    # eight sums: the seventh output and the rows' zero pad, two packed products per input
    a0 = a1 = a2 = a3 = a4 = a5 = a6 = a7 = 0.0
    for j in range(15):
        if j < 7:
            sj = x[j]
        elif j < 11:
            sj = z[j - 7]
        elif j == 11:
            sj = f0
        elif j == 12:
            sj = f1
        elif j == 13:
            sj = f2
        else:
            sj = f3
        a0 += op_t[j, 0] * sj
        a1 += op_t[j, 1] * sj
        a2 += op_t[j, 2] * sj
        a3 += op_t[j, 3] * sj
        a4 += op_t[j, 4] * sj
        a5 += op_t[j, 5] * sj
        a6 += op_t[j, 6] * sj
        a7 += op_t[j, 7] * sj
    for i in range(7):
        out[i] = x[7 + i]
    out[7], out[8], out[9], out[10] = a0, a1, a2, a3
    out[11], out[12], out[13], out[14] = a4, a5, a6, a7


@numba.njit(cache=True, inline="always")
def _accumulate(acc, x, k0, z, s_map, s_t, k_t):
    # one sample's terms of SUMS, from the numbers the histories would hold: the state x,
    # the accelerations k0[7:], the road z. δ = S q and δ̇ = S q̇ with S = [−G | I]: the
    # body's three terms, then the wheel's (S's zeros add nothing). Inlined (a called
    # helper measured 1.5x slower); the peaks by comparisons, as the builtins max and abs
    # added ~0.5 s to a cold compile
    for q in range(3):
        a = k0[7 + q]
        acc[q] += a * a
    for w in range(4):
        f = k_t[w] * (z[w] - x[3 + w])
        acc[3 + w] += f * f
        d = s_map[w, 0] * x[0] + s_map[w, 1] * x[1] + s_map[w, 2] * x[2] + x[3 + w]
        v = x[7] * s_t[0, w] + x[8] * s_t[1, w] + x[9] * s_t[2, w] + x[10 + w]
        acc[7 + w] += d * d
        if v < 0.0:
            v = -v
        if v > acc[13]:
            acc[13] = v
    for q in range(1, 3):  # |roll|, |pitch|
        v = x[q]
        if v < 0.0:
            v = -v
        if v > acc[10 + q]:
            acc[10 + q] = v


def full_car_kernel(tabled: bool, controlled: bool, record: bool = True, cache: bool = True):
    """The compiled kernel of one variant: with or without table dampers, with or without a
    corner law, with histories or only the metrics' sums (built once per process, compiled
    or loaded from numba's cache on first call).

    Parameters
    ----------
    tabled : bool
        Some strut has a table damper (``strut_table >= 0``); without, the lookup is
        compiled out.
    controlled : bool
        A corner law decides c and b each step; without, the law, its histories and the
        inertance switching are compiled out.
    record : bool
        Write the histories; without, the kernel accumulates each member's :data:`SUMS`
        instead (the histories' stores compiled out, the sums' arithmetic compiled in).
    cache : bool
        Keep it in numba's disk cache (False: compiled in memory only).

    Returns
    -------
    numba dispatcher
        ``kernel(m_lo, m_hi, *arrays)``: members m_lo .. m_hi − 1 of the batch, written
        into the output arrays (the argument order of :func:`run_full_car_compiled`'s call).
    """
    # one kernel per variant however the flags are passed (functools.cache keys by the call)
    return _full_car_kernel_of(bool(tabled), bool(controlled), bool(record), bool(cache))


@functools.cache
def _full_car_kernel_of(tabled: bool, controlled: bool, record: bool, cache: bool):
    # a cell too, so numba's cache key changes with the laws' and tables' sources
    sources = ENGINE_FINGERPRINT
    len_sums = len(SUMS)

    @numba.njit(cache=cache, nogil=True)
    def kernel(
        m_lo,
        m_hi,
        ops,
        op_of,
        s_map,
        s_t,
        c,
        strut_table,
        tab_v,
        tab_f,
        tab_s,
        tab_off,
        tab_ends,
        code,
        params,
        car_rows,
        b_high,
        x0,
        samples,
        stage_z,
        rows,
        stage_index,
        stage_weight,
        sample_index,
        sample_weight,
        road_of,
        k_t,
        ha,
        hb,
        out_x,
        out_a,
        out_c,
        out_b,
        out_road,
        sums,
        last,
        law_bad,
        law_bad_cb,
    ):
        sampled = sample_index.shape[0] > 0  # a sampled road: interpolate from its rows
        n = sample_index.shape[0] if sampled else samples.shape[1]
        xs = np.zeros(14)
        one = np.uint64(1)
        ks = np.zeros((6, 15))  # each stage's slopes (and the operator's pad sum)
        z = np.zeros(4)  # the road under the wheels at the stage evaluated
        zj = np.zeros(4)  # ... and at the sample
        body_acc = np.zeros(4)  # the previous sample's z̈_s and z̈_u of each corner
        wheel_acc = np.zeros(4)
        bm = np.zeros(4)
        # each strut's table (its bounds in the stacked arrays and its ends), read once per
        # member, and its segment; unsigned: table_force's lookup then emits no wrap-around guards
        seg = np.zeros(4, dtype=np.uint64)
        tlo = np.zeros(4, dtype=np.uint64)
        thi = np.zeros(4, dtype=np.uint64)
        tend = np.zeros((4, 8))
        for m in range(m_lo, m_hi):
            r = road_of[m]
            x = x0[m].copy()
            k_op = op_of[m]
            cm = c[m].copy()
            tabs = strut_table[m]
            body_acc[:] = 0.0
            wheel_acc[:] = 0.0
            for w in range(4):
                t = tabs[w]
                if t >= 0:
                    tlo[w] = seg[w] = tab_off[t]
                    thi[w] = tab_off[t + 1]
                    for i in range(8):
                        tend[w, i] = tab_ends[t, i]
            acc = np.zeros(len_sums)  # this member's sums (without histories)
            for j in range(n):
                for w in range(4):
                    if sampled:
                        i_row = sample_index[j]
                        wt = sample_weight[j]
                        zj[w] = (1.0 - wt) * rows[r, i_row, w] + wt * rows[r, i_row + one, w]
                    else:
                        zj[w] = samples[r, j, w]
                    if record and sampled and r == np.uint64(m):  # each road once: its member, or 0
                        out_road[r, j, w] = zj[w]
                if controlled:
                    mask = 0
                    for w in range(4):
                        # body corner height and velocity, z_s = G (z, φ, θ), G = −S[:, :3]
                        z_s = -s_map[w, 0] * x[0] - s_map[w, 1] * x[1] - s_map[w, 2] * x[2]
                        v_s = -s_map[w, 0] * x[7] - s_map[w, 1] * x[8] - s_map[w, 2] * x[9]
                        cw, bw, _, _ = decide_law(
                            code[w],
                            params[w],
                            car_rows[w],
                            z_s,
                            x[3 + w],
                            v_s,
                            x[10 + w],
                            zj[w],
                            body_acc[w],
                            wheel_acc[w],
                        )
                        cm[w] = cw
                        bm[w] = bw
                        if bw == b_high[w]:
                            mask += 1 << w
                    if not record and law_bad[m] < 0:  # the histories' check, sample by sample
                        for w in range(4):
                            if not (np.isfinite(cm[w] + bm[w]) and cm[w] >= 0.0 and bm[w] >= 0.0):
                                law_bad[m] = j
                        if law_bad[m] >= 0:
                            for w in range(4):
                                law_bad_cb[m, w] = cm[w]
                                law_bad_cb[m, 4 + w] = bm[w]
                    k_op = op_of[m] + mask
                # the six DP5 stages; stage 0 is the sample itself (its derivative is also
                # the recorded acceleration). One derivative site in the loop: it is inlined,
                # and each copy costs compile time.
                for st in range(6):
                    if st == 0:
                        for q in range(14):
                            xs[q] = x[q]
                        for w in range(4):
                            z[w] = zj[w]
                    else:  # xs = x + Σ (h a_i) k_i, in the reference's order
                        xt = _row(x)
                        for i in range(st):
                            xt = _axpy(xt, ha[st, i], _row(ks[i]))
                        _put(xs, xt)
                        for w in range(4):
                            if stage_index.shape[0] > 0:  # a sampled road
                                i_row = stage_index[j, st]
                                wt = stage_weight[j, st]
                                z[w] = (1.0 - wt) * rows[r, i_row, w] + wt * rows[r, i_row + one, w]
                            else:
                                z[w] = stage_z[r, j, st, w]
                    _rhs(  # straight into this stage's row of slopes
                        xs,
                        ks[st],
                        z,
                        ops[k_op],
                        s_t,
                        cm,
                        tabs,
                        seg,
                        tab_v,
                        tab_f,
                        tab_s,
                        tlo,
                        thi,
                        tend,
                        tabled,
                    )
                    if st == 0:
                        if record:
                            for q in range(14):
                                out_x[m, j, q] = x[q]
                            for q in range(7):
                                out_a[m, j, q] = ks[0, 7 + q]
                        else:
                            _accumulate(acc, x, ks[0], zj, s_map, s_t, k_t)
                        if controlled:
                            for w in range(4):
                                if record:
                                    out_c[m, j, w] = cm[w]
                                    out_b[m, j, w] = bm[w]
                                k0 = ks[0]
                                body_acc[w] = (
                                    -s_map[w, 0] * k0[7] - s_map[w, 1] * k0[8] - s_map[w, 2] * k0[9]
                                )
                                wheel_acc[w] = ks[0, 10 + w]
                        if j == n - 1:
                            break
                if j == n - 1:
                    for q in range(14):
                        last[m, q] = x[q]
                    break
                # x + Σ (h b_i) k_i; DP5's b_1 is 0, and the reference skips it too
                xt = _row(x)
                for i in range(6):
                    h = hb[i]
                    if h != 0.0:
                        xt = _axpy(xt, h, _row(ks[i]))
                _put(x, xt)
            if not record:
                for i in range(len_sums):
                    sums[m, i] = acc[i]
        # what this code was compiled as, for checked_kernel to check
        return sources, tabled, controlled, record

    return kernel


def checked_kernel(tabled: bool, controlled: bool, record: bool, args: tuple) -> Any:
    """:func:`full_car_kernel`, compiled or loaded and checked on its first call of every run
    (on no member) to be that variant compiled from these sources
    (:func:`dihw.vehicle.compiled_cache.verified_kernel`; one answering for another variant
    is replaced by one compiled in memory).

    Parameters
    ----------
    tabled, controlled, record : bool
        The variant (see :func:`full_car_kernel`).
    args : tuple
        The kernel's arguments after its member range.
    """
    key = (bool(tabled), bool(controlled), bool(record))
    with _slp_vectorised():  # compile (or load) it here, on no member
        kernel = verified_kernel(
            _REPLACED.get(key) or full_car_kernel(*key),
            lambda kernel: kernel(0, 0, *args),
            (ENGINE_FINGERPRINT, *key),
            lambda: full_car_kernel(*key, cache=False),
            f"full-car kernel {key}",
        )
    if kernel is not full_car_kernel(*key):
        _REPLACED[key] = kernel
    return kernel


_REPLACED: dict[tuple[bool, bool, bool], Any] = {}


# numba does not invalidate this module's cached functions when the laws or tables they
# call change in their own files; the stamp beside the cache does (see compiled_cache)
flush_if_sources_changed(sys.modules[__name__])

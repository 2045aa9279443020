"""Force–velocity tables for the compiled engines: one stacked layout and one lookup.

Both compiled engines (:mod:`dihw.vehicle.quarter_car.compiled` and
:mod:`dihw.vehicle.full_car.compiled`) evaluate a damper table
(:class:`~dihw.vehicle.damper_curve.ForceVelocityTable`, e.g. the eddy curve) at
every DP5 stage, as that class does: ``np.interp`` on its extended table, then
its end slopes beyond it. :func:`table_arrays` stacks a list of tables once per
batch; :func:`table_force` looks one up inside a kernel (:func:`table_force_unsigned`,
the same lookup on unsigned indices, in the full car's).
"""

from __future__ import annotations

import itertools
from typing import Any

import numba
import numpy as np

__all__ = ["table_arrays", "table_force", "table_force_unsigned"]


def table_arrays(
    tables: list[Any],
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The extended tables stacked: velocities (m/s), forces (N), segment slopes (N·s/m),
    offsets (n_tab + 1) and ends (n_tab, 8).

    Table ``t`` is ``v[off[t]:off[t + 1]]``, ``f[...]``. Its slopes are np.interp's
    (f_{j+1} − f_j)/(v_{j+1} − v_j), the same division so the same numbers, and 0 at
    its last knot, where the lookup then returns that knot's force. ``ends`` rows: the
    extension's v_lo, v_hi, the slopes below and above, and the table's own first and
    last velocity and force (for the far extension).

    Parameters
    ----------
    tables : list of ForceVelocityTable
        The tables, in the order the kernels index them.
    """
    v_ext = [t.interpolation_table[0] for t in tables]
    f_ext = [t.interpolation_table[1] for t in tables]
    offsets = np.zeros(len(tables) + 1, dtype=np.int64)
    offsets[1:] = np.cumsum([v.size for v in v_ext])
    ends = np.zeros((len(tables), 8))
    for i, t in enumerate(tables):
        lo, hi, s_lo, s_hi = t.extension_ends
        ends[i] = (lo, hi, s_lo, s_hi, t.velocity[0], t.velocity[-1], t.force[0], t.force[-1])
    v = np.concatenate(v_ext) if v_ext else np.zeros(0)
    f = np.concatenate(f_ext) if f_ext else np.zeros(0)
    s = np.zeros(v.size)
    for lo, hi in itertools.pairwise(offsets):
        s[lo : hi - 1] = np.diff(f[lo:hi]) / np.diff(v[lo:hi])
    return v, f, s, offsets, ends


@numba.njit(cache=True, no_cpython_wrapper=True, no_cfunc_wrapper=True)
def table_force_unsigned(x, v, f, s, lo, hi, e, j):
    """:func:`table_force` on unsigned (uint64) ``lo``, ``hi`` and segment ``j``, returned
    as uint64: the same comparisons and products, so the same numbers (a test holds the two
    equal). numba guards every signed index against a negative value (Python's
    wrap-around), a few instructions per access; with unsigned ones it emits none, which in
    the full car's kernel (24 lookups a step) measured ~1.2× on the whole loop
    (benchmarks/README.md, ``vehicle_fullcar.py``). The quarter car keeps the signed one:
    calling this one from it added a function to each of its variants' cold compiles.
    """
    one = np.uint64(1)
    xc = min(max(x, v[lo]), v[hi - one])
    while j < hi - one and v[j + one] <= xc:
        j += one
    while j > lo and v[j] > xc:
        j -= one
    out = s[j] * (x - v[j]) + f[j]
    out = e[6] + e[2] * (x - e[4]) if x < e[0] else out
    out = e[7] + e[3] * (x - e[5]) if x > e[1] else out
    return out, j


# not on disk: the engines have called it with different types, and a helper numba caches
# under several keys can have them crossed between processes saving at once
# (compiled_cache), unchecked; its code reaches the disk inside the quarter car's kernels,
# which check what they were compiled as (the full car's call table_force_unsigned)
@numba.njit(no_cpython_wrapper=True, no_cfunc_wrapper=True)
def table_force(x, v, f, s, lo, hi, e, j):
    """(force N, segment) of the table ``v[lo:hi]``, ``f[lo:hi]`` of :func:`table_arrays` at
    strut velocity ``x`` (m/s), its slopes ``s`` and its row ``e`` of ends (8 values).

    The segment j (v_j <= x < v_{j+1}, clamped to the table) is hunted from the previous
    one ``j`` (the strut speed moves little between stages: a comparison or two) and the
    force is np.interp's s_j (x − v_j) + f_j, so the same number: at a knot x = v_j the
    product is an exact zero, and the last knot's slope is 0, which gives its force as
    np.interp does. np.interp's NaN guard is left out: with a finite table it acts only on a
    non-finite velocity, a run that has already diverged. Beyond the extended table the end
    slopes apply; those two cases are early returns (rarely taken branches), which measured
    1.09–1.16× faster per quarter-car simulation than computing both ends and selecting
    (same process, bit-identical sums, load 1.4; in an older, differently inlined
    derivative selects had measured faster).
    """
    while j < hi - 1 and v[j + 1] <= x:
        j += 1
    while j > lo and v[j] > x:
        j -= 1
    if x < e[0]:
        return e[6] + e[2] * (x - e[4]), j
    if x > e[1]:
        return e[7] + e[3] * (x - e[5]), j
    return s[j] * (x - v[j]) + f[j], j

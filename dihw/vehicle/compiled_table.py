"""Force–velocity tables for the compiled engines: one stacked layout and one lookup.

Both compiled engines (:mod:`dihw.vehicle.quarter_car.compiled` and
:mod:`dihw.vehicle.full_car.compiled`) evaluate a damper table
(:class:`~dihw.vehicle.damper_curve.ForceVelocityTable`, e.g. the eddy curve) at
every DP5 stage, as that class does: ``np.interp`` on its extended table, then
its end slopes beyond it. :func:`table_arrays` stacks a list of tables once per
batch; :func:`table_force` looks one up inside a kernel (on signed indices in the quarter
car's, unsigned ones in the full car's).
"""

from __future__ import annotations

import itertools
from typing import Any

import numba
import numpy as np
from numba import types
from numba.extending import overload

__all__ = ["table_arrays", "table_force"]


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


def _unit(i):
    """1 in the integer type of ``i`` (compiled by its overload), so that an index stays
    signed or unsigned through the lookup's ``j + 1`` and ``hi - 1``."""
    raise NotImplementedError("compiled only")


@overload(_unit)
def _unit_overload(i):
    if isinstance(i, types.Integer) and not i.signed:
        return lambda i: np.uint64(1)
    return lambda i: 1


# not on disk: the engines have called it with different types, and a helper numba caches
# under several keys can have them crossed between processes saving at once
# (compiled_cache), unchecked; its code reaches the disk inside both engines' kernels,
# which check what they were compiled as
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

    The indices ``lo``, ``hi`` and ``j`` may be signed (the quarter car's) or unsigned
    (uint64, the full car's; ``j`` is returned in the same type). numba guards every signed
    index against a negative value (Python's wrap-around), a few instructions per access;
    with unsigned ones it emits none, which in the full car's kernel (24 lookups a step)
    measured ~1.2× on the whole loop (benchmarks/README.md, ``vehicle_fullcar.py``). The
    quarter car keeps signed ones: its variants compile no second specialisation then.
    """
    one = _unit(j)
    while j < hi - one and v[j + one] <= x:
        j += one
    while j > lo and v[j] > x:
        j -= one
    if x < e[0]:
        return e[6] + e[2] * (x - e[4]), j
    if x > e[1]:
        return e[7] + e[3] * (x - e[5]), j
    return s[j] * (x - v[j]) + f[j], j

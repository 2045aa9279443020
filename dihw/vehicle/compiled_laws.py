"""The built-in control laws' ``decide`` in numba, for the compiled engines.

One corner (or one quarter car) at a time: the law code and parameter row of
:func:`dihw.vehicle.quarter_car.compiled.encode_case` (``law``, ``law_params``, the
``car`` row m_s, m_u, k, c, k_t, b, m_gr, k_gr), the corner's z_s, z_u, ż_s, ż_u (m,
m/s), the road height z_g (m) and the accelerations z̈_s, z̈_u of the previous output
sample (m/s²) give the damping (N·s/m), inertance (kg), active force (N) and gear
ratio held over the step, as each law's ``decide`` in :mod:`dihw.vehicle.controllers`
(the reference, which tests/test_vehicle_compiled.py holds the engines to at 1e-9).
The compiled full car (:mod:`dihw.vehicle.full_car.compiled`) decides its corners
with :func:`decide_law` inlined per corner; the quarter-car kernels of groups with a law
call :func:`decide_state`, the same branches compiled once as a function of their own
(inlining them into both quarter-car kernels tripled their compile time, measured), with
the parameter and car rows as tuples; a group of passive designs runs on a law-free kernel
that neither calls nor compiles it, and a large group under one law on a kernel that inlines
:func:`decide_law` with that law's code a constant.
"""

from __future__ import annotations

import numba
import numpy as np

__all__ = [
    "LAW_C5",
    "LAW_C6",
    "LAW_C7",
    "LAW_FC",
    "LAW_FREE_PLAY",
    "LAW_GEAR",
    "LAW_HYBRID",
    "LAW_LIMITED",
    "LAW_LQR",
    "LAW_LQR_SEMI",
    "LAW_PASSIVE",
    "LAW_SI",
    "SWITCHES_INERTANCE",
    "decide_law",
    "decide_state",
]

#: Law codes of :func:`dihw.vehicle.quarter_car.compiled.encode_case` (one home: the
#: engines' encoder and the compiled decide share them).
LAW_PASSIVE, LAW_HYBRID, LAW_FC, LAW_SI, LAW_C5, LAW_C6, LAW_C7 = range(7)
LAW_LIMITED, LAW_FREE_PLAY, LAW_GEAR, LAW_LQR, LAW_LQR_SEMI = range(7, 12)

#: Law codes whose inertance switches between 0 and b_on (the others keep the car's b).
SWITCHES_INERTANCE = (LAW_SI, LAW_C5, LAW_C6, LAW_C7, LAW_FREE_PLAY)


def _decide(law, p, car, z_s, z_u, v_s, v_u, zg, as_prev, au_prev):
    """(c, b, force, k_gr) of law code ``law`` with parameters ``p`` for one corner."""
    zr = z_u - z_s
    vr = v_u - v_s
    ar = au_prev - as_prev
    c, b, force, k_gr = car[3], car[5], 0.0, car[7]
    c_min, c_max, b_on, a = p[0], p[1], p[2], p[3]
    if law == LAW_HYBRID:
        desired = -p[4] * p[5] * v_s + (1.0 - p[4]) * p[6] * v_u
        if desired * vr > 0:
            if p[7] != 0.0:
                c = desired / (vr if vr != 0 else 1.0)
                c = min(max(c, c_min), c_max)
            else:
                c = c_max
        else:
            c = c_min
    elif law == LAW_FC:
        c = c_min if zr * vr >= 0 else c_max
    elif law == LAW_SI:
        b = 0.0 if zr * ar >= 0 else b_on
    elif law == LAW_C5:
        c = c_min if zr * vr >= 0 else c_max
        b = 0.0 if zr * ar >= 0 else b_on
    elif law == LAW_C6 or law == LAW_C7:
        spring = abs(car[2] * zr)
        iw = zr * ar < 0
        dw = zr * vr < 0
        b = b_on if (iw and spring > abs(0.5 * b_on * ar)) else 0.0
        c_mid = c_min + 0.5 * (c_max - c_min)
        c = c_max if (dw and spring > abs(c_mid * vr)) else c_min
        if law == LAW_C7 and iw and dw:
            target = -car[2] * zr
            best = np.inf
            for jb in range(2):
                bb = b_on if jb == 1 else 0.0
                for jc in range(2):
                    cc = c_max if jc == 1 else c_min
                    err = abs(target - (bb * ar + cc * vr))
                    if err < best:
                        best = err
                        b = bb
                        c = cc
    elif law == LAW_LIMITED:
        c = c_max if abs(zr) >= a else c_min
    elif law == LAW_FREE_PLAY:
        b = b_on if abs(zr) >= a else 0.0
    elif law == LAW_GEAR:
        k_gr = p[8] if v_s * (v_s - v_u) > 0 else p[9]
    elif law == LAW_LQR or law == LAW_LQR_SEMI:
        kx = p[10] * (z_s - zg) + p[11] * (z_u - zg) + p[12] * v_s + p[13] * v_u
        if law == LAW_LQR:
            force = -kx
        else:
            desired = car[3] * vr - kx
            safe = vr if vr != 0 else 1.0
            if desired * vr > 0:
                c = min(max(desired / safe, c_min), c_max)
            else:
                c = c_min
    return c, b, force, k_gr


#: :func:`_decide` inlined into its caller: the full car inlines it per corner, and a
#: quarter-car kernel compiled for one law with that law's code a constant (its other
#: branches then fold away).
decide_law = numba.njit(cache=True, inline="always")(_decide)

#: :func:`_decide` compiled once as a function of its own, not inlined, which the quarter-car
#: kernels call: numba's IR inlining of the law into a wrapper took about 1 s of the cold
#: compile (measured for issue 14), and the same body compiled directly types it once.
decide_state = numba.njit(cache=True)(_decide)

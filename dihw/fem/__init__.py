"""2-D magnetodynamic finite elements (A_z) with moving conductors, on scikit-fem.

Solves  -div(nu grad A) + sigma (j omega A + v . grad A) = J_s + curl(nu B_r)
for the z-component of the magnetic vector potential (per unit depth), with
linear materials per region (``FieldMaterial``: mu_r, sigma, remanence, source
current), Lagrange P1/P2 elements, periodic/antiperiodic strips, Dirichlet or
open (dipole) far-field boundaries, and motion in Eulerian form: translation
along x (``Translation``) or rotation about z (``Rotation``). Stiffness, eddy
mass and motion matrices are assembled once; each speed costs one sparse
factorisation of K + v C (+ j omega M). Consistent SUPG is switched on in
elements whose Peclet number mu sigma |v| h / (2 p) exceeds 1, with a
``CoarseMeshWarning``. Every solve reports the Lorentz force, the Maxwell-
stress force on air bands around the body, torque, eddy loss and the energy
balance F·v = loss (flagged with an ``EnergyBalanceWarning`` beyond 1 %).

Example: drag per unit depth of a disc section (unrolled at the magnets' mean
radius) moving between two rows of alternating magnets, opposite poles facing::

    >>> import numpy as np
    >>> from dihw.fem import (FieldMaterial, PeriodicStrip, Problem, Rect,
    ...                       StressBand, Translation, magnet_row)
    >>> L, n, t, g, hm = 0.24, 4, 0.005, 0.002, 0.01   # 2 pi r_mean, magnets, m
    >>> air = FieldMaterial.air()
    >>> top, m_top = magnet_row("top", n, L / n, 0.02, t + g, hm, b_r=1.2)
    >>> bot, m_bot = magnet_row("bot", n, L / n, 0.02, -g - hm, hm, b_r=1.2)
    >>> rects = (Rect("disc", 0, L, 0, t), Rect("gap_lo", 0, L, -g, 0),
    ...          Rect("gap_hi", 0, L, t, t + g), *top, *bot)
    >>> mats = {"air": air, "gap_lo": air, "gap_hi": air,
    ...         "disc": FieldMaterial.conductor(3.5e7), **m_top, **m_bot}
    >>> mesh = PeriodicStrip(L, -0.1, 0.1, rects).mesh(
    ...     h=0.005, sizes={"disc": 0.001, "gap_lo": 0.001, "gap_hi": 0.001}, h_x=0.002)
    >>> problem = Problem(mesh, mats, element="P2", motion=Translation(("disc",)),
    ...                   stress_bands=[StressBand(("gap_hi",), t, t + g),
    ...                                 StressBand(("gap_lo",), 0, -g)])
    >>> sweep = problem.sweep(np.linspace(1, 30, 4))       # speeds in m/s
    >>> bool(sweep.all_balanced), bool(np.all(sweep.drag > 0))
    (True, True)

Box size rule: keep about one field wavelength (2 L / n here) of air between
the magnets and the A_z = 0 box ends (exp(-2 pi) < 0.2 % of the field there).
Mesh size: about a third of the skin depth (:func:`skin_depth`, slip
frequency 2 pi v / wavelength) across the conductor and a quarter of the gap.
``sweep.drag`` is the drag in N/m of depth (multiply by the radial extent of the
magnets), ``sweep.loss`` the eddy loss in W/m, ``sweep.to_pandas()`` a table.
Verification: :mod:`dihw.fem.verification` (``dihw fem verify``).
"""

from dihw.fem.boundary import Dirichlet, OpenCircle, Rotation, StressBand, Translation
from dihw.fem.circular import CircularLayout, Ring, Sector
from dihw.fem.materials import MU0, FieldMaterial, skin_depth
from dihw.fem.mesh import RegionMesh
from dihw.fem.problem import CoarseMeshWarning, Problem
from dihw.fem.results import EnergyBalanceWarning, FieldSolution, Sweep
from dihw.fem.strip import PeriodicStrip, Rect, magnet_row

__all__ = [
    "MU0",
    "CircularLayout",
    "CoarseMeshWarning",
    "Dirichlet",
    "EnergyBalanceWarning",
    "FieldMaterial",
    "FieldSolution",
    "OpenCircle",
    "PeriodicStrip",
    "Problem",
    "Rect",
    "RegionMesh",
    "Ring",
    "Rotation",
    "Sector",
    "StressBand",
    "Sweep",
    "Translation",
    "magnet_row",
    "skin_depth",
]

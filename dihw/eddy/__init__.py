"""Eddy-current dampers around a conducting flywheel: designs, torque–speed curves, fits.

* :func:`torque_speed_curve` — the full model: the 2-D FEM section through the
  footprints, unrolled round the circumference (:mod:`dihw.eddy.section`), scaled
  once per design to the quasi-3-D low-speed damping (:mod:`dihw.eddy.curve`
  explains the correction k = scale × field factor). Peak and fall included.
* :func:`design_damping` — the quasi-3-D disc-plane model alone (low speed).
* :func:`dihw.eddy.target.target_report` — gap to a target strut damping and
  finite-difference sensitivities.
* study evaluators "section" (FEM) and "quasi3d" (cheap) for :mod:`dihw.study`.

Known limits: the reaction field (peak speed) is the section's, not 3-D; like
poles take their low-speed slope from the 3-D low-Rm solve (:mod:`dihw.eddy.like_poles`)
but their speed dependence from the section; coils are low (small cores).
"""

from dihw.eddy.assumptions import list_assumptions
from dihw.eddy.curve import TorqueSpeedCurve, torque_speed_curve
from dihw.eddy.damping import DesignDamping, design_damping
from dihw.eddy.design import EddyDesign, load_design, parse_design
from dihw.eddy.quasi3d import Quasi3DResult, disc_plane_damping

__all__ = [
    "DesignDamping",
    "EddyDesign",
    "Quasi3DResult",
    "TorqueSpeedCurve",
    "design_damping",
    "disc_plane_damping",
    "list_assumptions",
    "load_design",
    "parse_design",
    "torque_speed_curve",
]

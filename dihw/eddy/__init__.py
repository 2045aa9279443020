"""Eddy-current dampers around a conducting flywheel: designs, low-speed models, fits."""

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

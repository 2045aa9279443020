"""Low-speed damping of a whole design through the quasi-3-D disc-plane model."""

from __future__ import annotations

from dataclasses import dataclass

from dihw.eddy.design import EddyDesign, build_transmission
from dihw.eddy.layout import Layout, build_layout
from dihw.eddy.quasi3d import Quasi3DResult, disc_plane_damping

__all__ = ["DesignDamping", "design_damping"]


@dataclass(frozen=True)
class DesignDamping:
    """Low-speed damping of a design (valid while the reaction field is negligible).

    Attributes
    ----------
    quasi3d : Quasi3DResult
        Disc-plane result and references.
    layout : Layout
        Footprints and their mean flux densities.
    c_rot : float
        Flywheel damping, N·m·s/rad.
    c_rot_segments : float
        Damping per footprint region, N·m·s/rad (c_rot / number of regions).
    c_trans : float
        Strut damping r² c_rot, N·s/m.
    ratio : float
        Transmission ratio r, rad/m.
    """

    quasi3d: Quasi3DResult
    layout: Layout
    c_rot: float
    c_rot_segments: float
    c_trans: float
    ratio: float

    def to_dict(self) -> dict:
        """JSON-ready summary (SI units in the key names)."""
        return {
            "c_rot": self.c_rot,
            "c_rot_segments": self.c_rot_segments,
            "c_trans": self.c_trans,
            "transmission_ratio_rad_m": self.ratio,
            "bz_T": [r.bz for r in self.layout.regions],
            "quasi3d": self.quasi3d.to_dict(),
            "notes": list(self.layout.notes),
        }


def design_damping(design: EddyDesign, refine: float = 1.0, order: int = 2) -> DesignDamping:
    """Low-speed c_rot and c_trans of ``design`` from the disc-plane model.

    Parameters
    ----------
    design : EddyDesign
        A validated design.
    refine : float
        Mesh refinement factor (2 halves the element sizes).
    order : {1, 2}
        Element order of the current-flow potential.
    """
    layout = build_layout(design)
    disc = layout.disc
    fps = tuple(r.footprint for r in layout.regions)
    bz = tuple(r.bz for r in layout.regions)
    smallest = min(min(fp.r_max - fp.r_min, fp.section_length) for fp in fps)
    h_fp = smallest / (12.0 * refine)
    h_far = max(h_fp, 0.5 * (disc.d_o - disc.d_i) / (6.0 * refine))
    q = disc_plane_damping(0.5 * disc.d_i, 0.5 * disc.d_o, disc.t, disc.material.conductivity,
                           fps, bz, h_footprint=h_fp, h_far=h_far, order=order)
    ratio = build_transmission(design.transmission).ratio
    return DesignDamping(q, layout, q.c_rot, q.c_rot / len(fps), ratio**2 * q.c_rot, ratio)

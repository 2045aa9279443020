"""Regenerate ``spoked_flywheel.stl`` (units: mm): a rim, a hub and five spokes, 6 mm thick.

Run ``python tests/data/make_spoked_flywheel.py``. The outline is built with
shapely and extruded with manifold3d, so the mesh is watertight by
construction; the test computes its inertia independently from the same
outline by Green's theorem (``outline()`` below).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import shapely
from shapely import affinity
from shapely.geometry import Point, box

THICKNESS_MM = 6.0


def outline() -> shapely.Polygon:
    """Planar outline in mm: rim 60–73 mm, hub 8–20 mm, five 8 mm spokes."""
    rim = Point(0, 0).buffer(73.0, quad_segs=64).difference(Point(0, 0).buffer(60.0, quad_segs=64))
    hub = Point(0, 0).buffer(20.0, quad_segs=32).difference(Point(0, 0).buffer(8.0, quad_segs=32))
    spoke = box(15.0, -4.0, 65.0, 4.0)
    spokes = [affinity.rotate(spoke, 72.0 * k, origin=(0, 0)) for k in range(5)]
    return shapely.union_all([rim, hub, *spokes])


def build() -> object:
    import manifold3d
    import trimesh

    poly = shapely.geometry.polygon.orient(outline(), sign=1.0)
    contours = [np.asarray(poly.exterior.coords)[:-1]]
    contours += [np.asarray(r.coords)[:-1] for r in poly.interiors]
    section = manifold3d.CrossSection(contours, manifold3d.FillRule.EvenOdd)
    solid = section.extrude(THICKNESS_MM).to_mesh()
    return trimesh.Trimesh(vertices=solid.vert_properties[:, :3], faces=solid.tri_verts)


if __name__ == "__main__":
    mesh = build()
    assert mesh.is_watertight
    mesh.export(Path(__file__).with_name("spoked_flywheel.stl"))
    print(len(mesh.faces), "faces; volume", mesh.volume, "mm^3")

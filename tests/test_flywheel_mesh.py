"""Flywheels of any shape from meshes (trimesh) against independent integrals."""

from pathlib import Path

import numpy as np
import pytest
import trimesh

from dihw.errors import DataFileError, InputError
from dihw.flywheel import disc_inertia, disc_mass
from dihw.flywheel.mesh import MeshFlywheel

DATA = Path(__file__).resolve().parent / "data"


def test_mesh_disc_matches_analytic_inertia(tmp_path):
    mesh = trimesh.creation.annulus(r_min=10.0, r_max=73.0, height=5.0, sections=256)  # mm
    path = tmp_path / "disc.stl"
    mesh.export(path)
    fly = MeshFlywheel.from_file(path, length_unit="mm", material="Al")
    assert fly.inertia == pytest.approx(disc_inertia(0.146, 0.020, 0.005, 2700.0), rel=0.005)
    assert fly.mass == pytest.approx(disc_mass(0.146, 0.020, 0.005, 2700.0), rel=0.005)
    assert fly.outer_radius == pytest.approx(0.073, rel=1e-6)  # STL stores float32
    assert fly.centre_offset == pytest.approx(0.0, abs=1e-9)


def _polar_moment(poly) -> float:
    """∫ r² dA of a polygon with holes by Green's theorem (independent of trimesh)."""
    from shapely.geometry.polygon import orient

    poly = orient(poly, sign=1.0)  # exterior counter-clockwise, holes clockwise

    def ring(coords):
        x, y = np.asarray(coords).T
        x1, y1 = np.roll(x, -1), np.roll(y, -1)
        cross = x * y1 - x1 * y
        ix = np.sum(cross * (y**2 + y * y1 + y1**2)) / 12.0
        iy = np.sum(cross * (x**2 + x * x1 + x1**2)) / 12.0
        return ix + iy

    return ring(poly.exterior.coords) + sum(ring(r.coords) for r in poly.interiors)


def test_spoked_flywheel_stl_matches_green_theorem_integral():
    import importlib.util

    spec = importlib.util.spec_from_file_location("make_spoked", DATA / "make_spoked_flywheel.py")
    maker = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(maker)
    outline = maker.outline()
    fly = MeshFlywheel.from_file(DATA / "spoked_flywheel.stl", length_unit="mm", material="Al")
    rho, t = 2700.0, maker.THICKNESS_MM * 1e-3
    expected_j = rho * t * _polar_moment(outline) * 1e-12  # mm^4 -> m^4
    expected_m = rho * t * outline.area * 1e-6
    assert fly.inertia == pytest.approx(expected_j, rel=1e-6)
    assert fly.mass == pytest.approx(expected_m, rel=1e-6)
    # and the rim dominates: a bare rim ring carries most of the inertia
    rim_only = disc_inertia(0.146, 0.120, t, rho)
    assert 0.8 < rim_only / fly.inertia < 1.0


def test_parallel_axis_for_an_offset_spin_axis():
    mesh = trimesh.creation.cylinder(radius=0.05, height=0.01, sections=256)
    centred = MeshFlywheel.from_trimesh(mesh, density=7800.0)
    offset = MeshFlywheel.from_trimesh(mesh, density=7800.0, point=(0.02, 0.0, 0.0))
    assert offset.inertia == pytest.approx(centred.inertia + centred.mass * 0.02**2, rel=1e-9)
    assert offset.centre_offset == pytest.approx(0.02)


def test_open_mesh_is_rejected_with_the_file_named(tmp_path):
    mesh = trimesh.creation.box(extents=(1.0, 1.0, 1.0))
    mesh.update_faces(np.arange(len(mesh.faces)) != 0)  # punch a hole
    path = tmp_path / "open.stl"
    mesh.export(path)
    with pytest.raises(DataFileError, match=r"open.stl: mesh = 'open surface': is not watertight"):
        MeshFlywheel.from_file(path, length_unit="mm", material="Al")


def test_mesh_input_errors(tmp_path):
    mesh = trimesh.creation.box(extents=(1.0, 1.0, 1.0))
    with pytest.raises(InputError, match="give exactly one of them"):
        MeshFlywheel.from_trimesh(mesh)
    with pytest.raises(InputError, match=r"axis = \(0, 0, 0\)"):
        MeshFlywheel.from_trimesh(mesh, density=1.0, axis=(0, 0, 0))
    with pytest.raises(InputError, match="unknown material"):
        MeshFlywheel.from_trimesh(mesh, material="cheese")
    with pytest.raises(InputError, match="mesh file"):
        MeshFlywheel.from_file(tmp_path / "missing.stl", length_unit="mm", density=1.0)
    path = tmp_path / "box.stl"
    mesh.export(path)
    with pytest.raises(InputError, match="units = '1 kg'"):
        MeshFlywheel.from_file(path, length_unit="kg", density=1.0)

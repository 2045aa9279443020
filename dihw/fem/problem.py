"""The magnetodynamic A_z problem: assembled once, solved per speed.

Each solve forms S = K + s C + j omega M (+ SUPG terms where the element
Peclet number exceeds 1) in the reduced space and factorises it once.
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Iterable, Mapping
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu

from dihw.blas_threads import one_blas_thread
from dihw.errors import InputError, SolverError
from dihw.fem.assembly import Operators, assemble_operators
from dihw.fem.boundary import Dirichlet, OpenCircle, Rotation, StressBand, Translation
from dihw.fem.dofmap import DofMap, build_dofmap
from dihw.fem.materials import MU0, FieldMaterial
from dihw.fem.mesh import RegionMesh

__all__ = ["CoarseMeshWarning", "Problem"]


class CoarseMeshWarning(UserWarning):
    """The mesh is too coarse for the requested speed (element Peclet number > 1)."""


def _facet_ids(mesh_sk, pairs: np.ndarray) -> np.ndarray:
    f = np.sort(mesh_sk.facets, axis=0)
    key = {(int(a), int(b)): i for i, (a, b) in enumerate(f.T)}
    p = np.sort(pairs, axis=0)
    try:
        return np.array([key[(int(a), int(b))] for a, b in p.T], dtype=np.int64)
    except KeyError as exc:
        raise InputError("boundary", exc.args[0], "node pair is not a mesh edge") from None


@dataclass(frozen=True, eq=False)
class _Reduced:
    K: sp.csr_matrix
    M: sp.csr_matrix
    C: sp.csr_matrix
    f: np.ndarray
    fK: np.ndarray
    fM: np.ndarray
    fC: np.ndarray


def _residual(S, x, rhs) -> float:
    if not np.all(np.isfinite(x)):
        return np.inf
    return float(np.linalg.norm(S @ x - rhs) / max(np.linalg.norm(rhs), 1e-300))


def _factor_solve(S, rhs, speed: float, omega: float):
    """Sparse LU with BLAS limited to one thread (:mod:`dihw.blas_threads`: SuperLU's
    supernodal kernels gain nothing from BLAS threads at these sizes, and on a loaded
    machine spinning OpenBLAS threads slowed a factorisation down by up to 50x)."""
    with one_blas_thread():
        return _factor_solve_unlimited(S, rhs, speed, omega)


def _factor_solve_unlimited(S, rhs, speed: float, omega: float):
    """Symmetric-pattern ordering without pivoting first (the matrix is structurally
    symmetric and dominated by the symmetric stiffness: ~4x less fill than COLAMD
    with pivoting), falling back to partial pivoting if the residual is poor."""
    try:
        lu = splu(
            S, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options=dict(SymmetricMode=True)
        )
        x = lu.solve(rhs)
        res = _residual(S, x, rhs)
        if res < 1e-9:
            return x, res
    except RuntimeError:
        pass
    try:
        lu = splu(S)
        x = lu.solve(rhs)
    except RuntimeError as exc:
        raise SolverError(
            f"singular system at speed {speed:g}, omega {omega:g}: {exc} "
            "(check that every conductor region is connected to a boundary "
            "condition and that no material is degenerate)"
        ) from None
    if not np.all(np.isfinite(x)):
        raise SolverError(f"non-finite solution at speed {speed:g}, omega {omega:g}")
    return x, _residual(S, x, rhs)


class Problem:
    """A 2-D magnetodynamic problem in A_z, assembled once.

    Parameters
    ----------
    mesh : RegionMesh
        Mesh with region names (e.g. from :meth:`PeriodicStrip.mesh`).
    materials : mapping
        Region name -> :class:`FieldMaterial`; every region needs one.
    element : {"P1", "P2"}
        Lagrange element order.
    motion : Translation or Rotation, optional
        Moving conductor regions; the speed (m/s or rad/s) is given per solve.
    boundaries : sequence of Dirichlet / OpenCircle
        Default for a periodic strip: A_z = 0 on "bottom" and "top".
    antiperiodic : bool
        Tie the strip ends with A(x + L) = -A(x) instead of A(x + L) = A(x).
    stress_bands : sequence of StressBand
        Air bands around the body for the Maxwell-stress force/torque (and the
        energy-balance check). Without them the Lorentz force is used for the
        balance, which then only checks quadrature.
    body : sequence of str, optional
        Regions whose Lorentz force/torque is reported; default the moving ones.
    supg : bool
        Streamline-upwind stabilisation where the element Peclet number
        mu sigma |v| h / (2 p) exceeds 1 (weight coth(Pe) - 1/Pe).
    """

    def __init__(
        self,
        mesh: RegionMesh,
        materials: Mapping[str, FieldMaterial],
        element: str = "P1",
        motion: Translation | Rotation | None = None,
        boundaries: Iterable[Dirichlet | OpenCircle] | None = None,
        antiperiodic: bool = False,
        stress_bands: Iterable[StressBand] = (),
        body: Iterable[str] | None = None,
        supg: bool = True,
    ) -> None:
        from skfem import Basis, ElementTriP1, ElementTriP2, FacetBasis

        t0 = time.perf_counter()
        self._inputs = dict(
            mesh=mesh,
            materials=materials,
            element=element,
            motion=motion,
            boundaries=None if boundaries is None else list(boundaries),
            antiperiodic=antiperiodic,
            stress_bands=tuple(stress_bands),
            body=None if body is None else tuple(body),
            supg=supg,
        )
        boundaries = self._inputs["boundaries"]
        stress_bands = self._inputs["stress_bands"]
        if antiperiodic and mesh.periodic_x is None:
            raise InputError("antiperiodic", True, "the mesh is not periodic in x")
        if element not in ("P1", "P2"):
            raise InputError("element", element, "must be 'P1' or 'P2'")
        for name in mesh.region_names:
            if name not in materials:
                raise InputError("materials", name, "region has no material")
            if not isinstance(materials[name], FieldMaterial):
                raise InputError(f"materials[{name!r}]", materials[name], "not a FieldMaterial")
        for name in materials:
            if name not in mesh.region_names:
                raise InputError(
                    "materials", name, f"no such region in the mesh {list(mesh.region_names)}"
                )
        self.mesh = mesh
        self.materials = dict(materials)
        self.element = element
        self.degree = 1 if element == "P1" else 2
        self.motion = motion
        self.supg = supg
        self.stress_bands = tuple(stress_bands)
        mats = [self.materials[n] for n in mesh.region_names]
        r = mesh.region_index
        self.nu_e = np.array([m.nu for m in mats])[r]
        self.mu_e = 1.0 / self.nu_e
        self.sigma_e = np.array([m.sigma for m in mats])[r]
        self.moving_e = np.zeros(mesh.n_elements, dtype=bool)
        if motion is not None:
            self.moving_e = mesh.mask(motion.regions)
            if not np.any(self.sigma_e[self.moving_e] > 0):
                raise InputError("motion.regions", motion.regions, "no moving region conducts")
        self.body = (
            tuple(body)
            if body is not None
            else (tuple(motion.regions) if motion is not None else ())
        )
        self.body_e = mesh.mask(self.body) if self.body else np.zeros(mesh.n_elements, bool)
        for band in self.stress_bands:
            m = mesh.mask(band.regions)
            if np.any(self.sigma_e[m] > 0) or np.any(np.abs(self.mu_e[m] / MU0 - 1) > 1e-12):
                raise InputError("stress_band.regions", band.regions, "band must be air")
        self.br_e = np.array([m.remanence for m in mats]).T[:, r]
        self.h_e = mesh.element_size()
        self.mesh_sk = mesh.to_skfem()
        elem = ElementTriP1() if element == "P1" else ElementTriP2()
        self.basis = Basis(self.mesh_sk, elem, intorder=2 * self.degree)
        if boundaries is None:
            boundaries = (
                [Dirichlet("bottom"), Dirichlet("top")]
                if {"bottom", "top"} <= set(mesh.boundaries)
                else []
            )
        boundaries = list(boundaries)
        fixed, values = [], []
        robin_basis = robin_data = None
        doflocs = self.basis.doflocs
        for bc in boundaries:
            if bc.boundary not in mesh.boundaries:
                raise InputError("boundary", bc.boundary, f"not in mesh {list(mesh.boundaries)}")
            facets = _facet_ids(self.mesh_sk, mesh.boundaries[bc.boundary])
            if isinstance(bc, Dirichlet):
                dofs = self.basis.get_dofs(facets=facets).flatten()
                val = (
                    bc.value(doflocs[0, dofs], doflocs[1, dofs])
                    if callable(bc.value)
                    else np.full(dofs.size, float(bc.value))
                )
                fixed.append(dofs)
                values.append(np.broadcast_to(val, dofs.shape).astype(complex))
            elif isinstance(bc, OpenCircle):
                if robin_basis is not None:
                    raise InputError("boundaries", bc, "only one OpenCircle is supported")
                robin_basis = FacetBasis(
                    self.mesh_sk, elem, facets=facets, intorder=2 * self.degree
                )
                robin_data = (bc.radius, *bc.applied_field)
            else:
                raise InputError("boundaries", bc, "not a Dirichlet or OpenCircle")
        fixed_a = np.concatenate(fixed) if fixed else np.zeros(0, dtype=np.int64)
        vals_a = np.concatenate(values) if values else np.zeros(0, dtype=complex)
        fixed_a, first = np.unique(fixed_a, return_index=True)
        vals_a = vals_a[first]
        if np.all(vals_a.imag == 0):
            vals_a = vals_a.real
        self.has_gauge = fixed_a.size > 0 or robin_basis is not None
        self.dofmap: DofMap = build_dofmap(doflocs, fixed_a, vals_a, mesh.periodic_x, antiperiodic)
        self.js_q = self._source_at_quadrature(mats)
        coeff = dict(
            nu=self.nu_e,
            sigma=self.sigma_e,
            moving=self.moving_e,
            brx=self.br_e[0],
            bry=self.br_e[1],
            js=self.js_q,
            nu0=1 / MU0,
        )
        ops: Operators = assemble_operators(
            self.basis, coeff, motion, self.h_e, self.degree, robin_basis, robin_data
        )
        self.ops = ops
        T = self.dofmap.T
        aD = self.dofmap.lift()
        Kf = ops.K + (ops.robin if ops.robin is not None else 0)
        f = ops.f + (ops.robin_f if ops.robin_f is not None else 0)
        self._red = _Reduced(
            K=(T.T @ Kf @ T).tocsr(),
            M=(T.T @ ops.M @ T).tocsr(),
            C=(T.T @ ops.C @ T).tocsr(),
            f=T.T @ f,
            fK=-(T.T @ (Kf @ aD)),
            fM=-(T.T @ (ops.M @ aD)),
            fC=-(T.T @ (ops.C @ aD)),
        )
        self.is_complex_source = bool(np.any(np.iscomplex(ops.f)) or np.any(np.imag(aD) != 0))
        self.assembly_time = time.perf_counter() - t0

    def _source_at_quadrature(self, mats) -> np.ndarray:
        x, y = np.asarray(self.basis.global_coordinates())
        js = np.zeros(x.shape, dtype=complex)
        for i, m in enumerate(mats):
            sel = self.mesh.region_index == i
            if callable(m.current_density):
                val = np.asarray(m.current_density(x[sel], y[sel]), dtype=complex)
                if val.shape != x[sel].shape or not np.all(np.isfinite(val)):
                    raise InputError(
                        f"materials[{self.mesh.region_names[i]!r}].current_density",
                        m.current_density,
                        "must return finite values of x's shape",
                    )
                js[sel] = val
            else:
                js[sel] = complex(m.current_density)
        return js

    def reassembled(self) -> Problem:
        """A new problem from the same inputs (same mesh), assembled from scratch."""
        return Problem(**self._inputs)

    @property
    def n_dofs(self) -> int:
        """Number of unknowns after Dirichlet elimination and periodic ties."""
        return self.dofmap.n_reduced

    def peclet(self, speed: float) -> np.ndarray:
        """Element Peclet number mu sigma |v| h / (2 p) of the moving elements (0 elsewhere)."""
        pe = np.zeros(self.mesh.n_elements)
        if self.motion is None or speed == 0:
            return pe
        c = self.mesh.centroids()
        ux, uy = self.motion.velocity(c[0], c[1])
        vel = abs(speed) * np.hypot(ux, uy)
        m = self.moving_e
        pe[m] = self.mu_e[m] * self.sigma_e[m] * vel[m] * self.h_e[m] / (2 * self.degree)
        return pe

    def system(self, speed: float = 0.0, omega: float = 0.0):
        """Reduced matrix and right-hand side at ``speed`` (m/s or rad/s) and ``omega`` (rad/s).

        Returns (S, rhs, max_peclet, n_supg_elements).
        """
        R = self._red
        complex_ = omega != 0 or self.is_complex_source
        S = R.K + speed * R.C
        rhs = R.f + R.fK + speed * R.fC
        if omega != 0:
            S = S + 1j * omega * R.M
            rhs = rhs + 1j * omega * R.fM
        pe = self.peclet(speed)
        n_supg = 0
        if self.supg and self.motion is not None and speed != 0 and np.any(pe > 1):
            o = self.ops
            pe_entry = pe[o.supg_elem]
            on = pe_entry > 1
            xi = np.zeros_like(pe_entry)
            xi[on] = 1 / np.tanh(pe_entry[on]) - 1 / pe_entry[on]
            data = abs(speed) * xi * o.supg_diff + np.sign(speed) * xi * o.supg_lap
            if omega != 0:
                data = data + 1j * omega * np.sign(speed) * xi * o.supg_mass
            n = self.dofmap.T.shape[0]
            D = sp.csr_matrix((data, (o.supg_rows, o.supg_cols)), shape=(n, n))
            T = self.dofmap.T
            S = S + (T.T @ D @ T)
            rhs = rhs - T.T @ (D @ self.dofmap.lift())
            n_supg = int(np.count_nonzero(pe > 1))
        if not complex_:
            S = S.real if np.iscomplexobj(S.data) else S
            rhs = np.real(rhs)
        return S.tocsc(), rhs, float(pe.max()), n_supg

    def solve_potential(self, speed: float = 0.0, omega: float = 0.0):
        """Solve and return (full DOF vector of A_z in Wb/m, info dict)."""
        if not self.has_gauge and (omega == 0 or not np.any(self.sigma_e > 0)):
            raise SolverError(
                "singular system: no Dirichlet or open boundary fixes A_z "
                "(add Dirichlet('bottom'), ... or an OpenCircle)"
            )
        if not (np.isfinite(speed) and np.isfinite(omega)):
            raise InputError("speed", (speed, omega), "speed and omega must be finite")
        if speed != 0 and self.motion is None:
            raise InputError("speed", speed, "the problem has no moving region (motion=None)")
        t0 = time.perf_counter()
        S, rhs, pe_max, n_supg = self.system(speed, omega)
        if n_supg:
            warnings.warn(
                f"mesh too coarse for speed {speed:g}: element Peclet number up to {pe_max:.3g} "
                f"(> 1) in {n_supg} elements; SUPG stabilisation active there, refine the "
                "moving conductor along the motion",
                CoarseMeshWarning,
                stacklevel=3,
            )
        x, res = _factor_solve(S, rhs, speed, omega)
        if res > 1e-6:
            raise SolverError(
                f"solve residual {res:.2e} at speed {speed:g}: system is "
                "singular or ill-conditioned (check materials and boundaries)"
            )
        a = self.dofmap.T @ x + self.dofmap.lift()
        info = dict(max_peclet=pe_max, n_supg_elements=n_supg, solve_time=time.perf_counter() - t0)
        return a, info

    def solve(self, speed: float = 0.0, omega: float = 0.0):
        """Solve at one speed and post-process: returns a :class:`FieldSolution`."""
        from dihw.fem.postprocess import evaluate

        a, info = self.solve_potential(speed, omega)
        return evaluate(self, a, speed, omega, info)

    def sweep(self, speeds, omega: float = 0.0):
        """Solve at every speed (one factorisation each, no re-assembly): a :class:`Sweep`."""
        from dihw.fem.results import Sweep

        sp_ = np.atleast_1d(np.asarray(speeds, dtype=float))
        return Sweep(tuple(self.solve(float(s), omega) for s in sp_))

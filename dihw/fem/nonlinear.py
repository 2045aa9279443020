"""Saturating iron in the 2-D A_z problem: Newton's method with a backtracking line search.

Magnetostatics and the steady moving-conductor problem (DC sources, static
iron, a linear conductor moving in Eulerian form) with regions whose
reluctivity depends on |B| through a :class:`~dihw.fem.bh_curve.BHCurve`:

    -div(ν(|∇A|) ∇A) + σ s u·∇A = J_s + curl(ν B_r).

The motion term is linear in A, so Newton linearises only the iron. The
linear part (air, magnets, coils, the moving disc, SUPG where needed) is the
assembled :class:`~dihw.fem.problem.Problem` with the iron regions given the
vacuum reluctivity ν0; the iron adds, per Newton step, on its own elements
(scikit-fem forms on a sub-basis)

    residual   R(A)   = ∫ (ν(|∇A|) − ν0) ∇A·∇v
    Jacobian   J(A)u  = ∫ (ν − ν0) ∇u·∇v + (ν'(|∇A|)/|∇A|) (∇A·∇u)(∇A·∇v).

The first step from A = 0 is the linear solve with the initial permeability.
Each step is accepted when the residual norm falls by the Armijo factor
(1 − 1e-4 α), halving α otherwise. Every solve returns a :class:`NewtonReport`
(iterations, residual history, step lengths, timings) with its field; a solve
that does not reach the tolerance raises :class:`~dihw.errors.SolverError`
naming the residual reached.
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterable, Mapping
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from dihw.blas_threads import one_blas_thread
from dihw.errors import InputError, SolverError
from dihw.fem.bh_curve import BHCurve
from dihw.fem.boundary import Dirichlet, OpenCircle, Rotation, StressBand, Translation
from dihw.fem.materials import MU0, FieldMaterial
from dihw.fem.mesh import RegionMesh
from dihw.fem.problem import Problem
from dihw.fem.results import FieldSolution

__all__ = [
    "NewtonReport",
    "NonlinearMaterial",
    "NonlinearProblem",
    "NonlinearSolution",
    "newton_iron_terms",
]

ARMIJO = 1e-4
"""Sufficient-decrease constant of the backtracking line search."""


@dataclass(frozen=True)
class NonlinearMaterial:
    """A static soft-magnetic region with a B–H curve.

    Parameters
    ----------
    bh : BHCurve
        The material's B–H curve.
    sigma : float
        Conductivity, S/m. Carries no current in the DC / steady problems solved
        here (the region is static); kept for reporting.
    name : str
        Label used in messages.
    """

    bh: BHCurve
    sigma: float = 0.0
    name: str = "iron"

    def __post_init__(self) -> None:
        if not isinstance(self.bh, BHCurve):
            raise InputError(f"{self.name}.bh", self.bh, "not a BHCurve")
        if not (math.isfinite(self.sigma) and self.sigma >= 0):
            raise InputError(f"{self.name}.sigma", self.sigma, "conductivity must be >= 0 S/m")


@dataclass(frozen=True)
class NewtonReport:
    """How a non-linear solve converged.

    Attributes
    ----------
    iterations : int
        Newton steps taken.
    residuals : tuple of float
        Relative residual norm ‖r‖ / ‖f‖ before the first step and after each step.
    step_lengths : tuple of float
        Line-search step length α of each step (1 = full Newton step).
    converged : bool
        The last residual is below ``tolerance``.
    tolerance : float
        Relative residual tolerance.
    time_per_iteration : float
        Mean wall time of one step (iron assembly + factorisation + line search), s.
    """

    iterations: int
    residuals: tuple[float, ...]
    step_lengths: tuple[float, ...]
    converged: bool
    tolerance: float
    time_per_iteration: float

    @property
    def convergence_ratios(self) -> tuple[float, ...]:
        """r_{k+1} / r_k² for successive residuals (bounded near the solution when the
        convergence is quadratic)."""
        r = self.residuals
        return tuple(r[k + 1] / r[k] ** 2 for k in range(len(r) - 1) if r[k] > 0)


@dataclass(frozen=True, eq=False)
class NonlinearSolution:
    """A solved non-linear problem: the field, its Newton report and the iron's state.

    Attributes
    ----------
    field : FieldSolution
        Forces, torque, loss and energy balance (as for a linear solve).
    newton : NewtonReport
        Iterations and residuals of this solve.
    iron_b_max : float
        Largest |B| at any quadrature point of the non-linear regions, T.
    iron_mu_r_min : float
        Smallest relative (secant) permeability μ_r = B/(μ0 H) there, dimensionless.
    """

    field: FieldSolution
    newton: NewtonReport
    iron_b_max: float
    iron_mu_r_min: float

    @property
    def potential(self) -> np.ndarray:
        """A_z at all DOFs, Wb/m."""
        return self.field.potential

    @property
    def drag(self) -> float:
        """Force opposing the motion, N/m."""
        return self.field.drag

    @property
    def braking_torque(self) -> float:
        """Torque opposing positive rotation, N·m/m."""
        return self.field.braking_torque


def newton_iron_terms(basis, a: np.ndarray, curves, nu_base: float):
    """Iron residual vector and Jacobian at the full DOF vector ``a`` (scikit-fem forms).

    Parameters
    ----------
    basis : skfem.CellBasis
        Sub-basis on the iron elements (global DOF numbering).
    a : ndarray
        A_z at all DOFs, Wb/m.
    curves : sequence of (BHCurve, ndarray)
        Each curve with the boolean mask of the sub-basis elements it applies to.
    nu_base : float
        Reluctivity already in the linear operator for these elements, m/H.

    Returns
    -------
    residual : ndarray
        ∫ (ν − ν_base) ∇A·∇v, A/m per unit depth.
    jacobian : scipy.sparse.csr_matrix
        Its derivative with respect to the DOFs.
    b : ndarray
        |B| at the quadrature points, T, shape (n_elements, n_q).
    nu : ndarray
        ν(|B|) there, m/H.
    """
    from skfem import BilinearForm, LinearForm
    from skfem.helpers import dot, grad

    ga = basis.interpolate(a).grad
    gx, gy = np.asarray(ga[0]), np.asarray(ga[1])
    b = np.hypot(gx, gy)
    nu = np.empty_like(b)
    dn = np.empty_like(b)
    for curve, sel in curves:
        nu[sel], dn[sel] = curve.reluctivity(b[sel])

    @LinearForm
    def res(v, w):
        return w.c * (w.gx * v.grad[0] + w.gy * v.grad[1])

    @BilinearForm
    def jac(u, v, w):
        gu = w.gx * u.grad[0] + w.gy * u.grad[1]
        gv = w.gx * v.grad[0] + w.gy * v.grad[1]
        return w.c * dot(grad(u), grad(v)) + w.d * gu * gv

    c = nu - nu_base
    r = res.assemble(basis, c=c, gx=gx, gy=gy)
    J = jac.assemble(basis, c=c, d=dn, gx=gx, gy=gy)
    return r, J.tocsr(), b, nu


def _lu_solve(J: sp.spmatrix, rhs: np.ndarray) -> np.ndarray:
    from scipy.sparse.linalg import splu

    J = J.tocsc()

    def run():
        try:
            lu = splu(
                J,
                permc_spec="MMD_AT_PLUS_A",
                diag_pivot_thresh=0.0,
                options=dict(SymmetricMode=True),
            )
            x = lu.solve(rhs)
            if np.all(np.isfinite(x)) and np.linalg.norm(J @ x - rhs) <= 1e-9 * max(
                np.linalg.norm(rhs), 1e-300
            ):
                return x
        except RuntimeError:
            pass
        try:
            return splu(J).solve(rhs)
        except RuntimeError as exc:
            raise SolverError(f"singular Newton Jacobian: {exc}") from None

    with one_blas_thread():
        return run()


class NonlinearProblem:
    """A 2-D A_z problem with saturating iron, solved by Newton's method.

    Parameters
    ----------
    mesh : RegionMesh
        Mesh with region names.
    materials : mapping
        Region name -> :class:`~dihw.fem.materials.FieldMaterial` (linear) or
        :class:`NonlinearMaterial` (B–H curve); every region needs one.
    element, motion, boundaries, antiperiodic, stress_bands, body, supg
        As for :class:`~dihw.fem.problem.Problem`. Non-linear regions must not move.
    tolerance : float
        Relative residual ‖r‖/‖f‖ at which Newton stops.
    max_iterations : int
        Newton steps allowed before a :class:`~dihw.errors.SolverError`.
    """

    def __init__(
        self,
        mesh: RegionMesh,
        materials: Mapping[str, FieldMaterial | NonlinearMaterial],
        element: str = "P1",
        motion: Translation | Rotation | None = None,
        boundaries: Iterable[Dirichlet | OpenCircle] | None = None,
        antiperiodic: bool = False,
        stress_bands: Iterable[StressBand] = (),
        body: Iterable[str] | None = None,
        supg: bool = True,
        tolerance: float = 1e-10,
        max_iterations: int = 50,
    ) -> None:
        if not (0 < tolerance < 1):
            raise InputError("tolerance", tolerance, "must be in (0, 1)")
        if not (isinstance(max_iterations, int) and max_iterations >= 1):
            raise InputError("max_iterations", max_iterations, "must be an integer >= 1")
        self.tolerance = float(tolerance)
        self.max_iterations = max_iterations
        nonlinear = {n: m for n, m in materials.items() if isinstance(m, NonlinearMaterial)}
        if motion is not None:
            moving = set(nonlinear) & set(motion.regions)
            if moving:
                raise InputError(
                    "motion.regions", sorted(moving), "non-linear (B-H) regions must be static"
                )
        linear = {
            n: (FieldMaterial(mu_r=1.0, sigma=m.sigma, name=m.name) if n in nonlinear else m)
            for n, m in materials.items()
        }
        self.linear_problem = Problem(
            mesh,
            linear,
            element=element,
            motion=motion,
            boundaries=boundaries,
            antiperiodic=antiperiodic,
            stress_bands=stress_bands,
            body=body,
            supg=supg,
        )
        self.nonlinear_materials = nonlinear
        self.nu_base = 1.0 / MU0
        if nonlinear:
            mask = mesh.mask(tuple(nonlinear))
            self.iron_elements = np.flatnonzero(mask)
            self.iron_basis = self.linear_problem.basis.with_elements(self.iron_elements)
            reg = mesh.region_index[self.iron_elements]
            self.curves = tuple(
                (m.bh, reg == mesh.region_names.index(n)) for n, m in nonlinear.items()
            )
        else:
            self.iron_elements = np.zeros(0, dtype=np.int64)
            self.iron_basis = None
            self.curves = ()

    @property
    def mesh(self) -> RegionMesh:
        return self.linear_problem.mesh

    @property
    def n_dofs(self) -> int:
        """Unknowns after Dirichlet elimination and periodic ties."""
        return self.linear_problem.n_dofs

    def _terms(self, a):
        if self.iron_basis is None:
            n = a.size
            return np.zeros(n), sp.csr_matrix((n, n)), np.zeros((0, 1)), np.zeros((0, 1))
        return newton_iron_terms(self.iron_basis, a, self.curves, self.nu_base)

    def solve_potential(self, speed: float = 0.0, initial: np.ndarray | None = None):
        """Newton solve at ``speed`` (m/s or rad/s, DC sources).

        Parameters
        ----------
        speed : float
            Speed of the moving conductor.
        initial : ndarray, optional
            Start value of A_z at all DOFs (Wb/m), e.g. the solution at a nearby
            speed; default A_z = 0 (the first step is then the initial-permeability
            linear solve).

        Returns
        -------
        a : ndarray
            A_z at all DOFs, Wb/m.
        report : NewtonReport
            Iterations and residuals.
        info : dict
            Solver data for :func:`dihw.fem.postprocess.evaluate`.
        """
        lp = self.linear_problem
        if not lp.has_gauge:
            raise SolverError("singular system: no Dirichlet or open boundary fixes A_z")
        if not math.isfinite(speed):
            raise InputError("speed", speed, "must be finite")
        if speed != 0 and lp.motion is None:
            raise InputError("speed", speed, "the problem has no moving region (motion=None)")
        if lp.is_complex_source:
            raise InputError("materials", "complex source", "non-linear solves are DC only")
        t0 = time.perf_counter()
        S, rhs, pe_max, n_supg = lp.system(speed, 0.0)
        T = lp.dofmap.T
        lift = lp.dofmap.lift()
        lift = np.real(lift) if np.iscomplexobj(lift) else lift
        scale = max(float(np.linalg.norm(rhs)), 1e-300)
        if initial is None:
            x = np.zeros(S.shape[0])
        else:
            x = np.asarray(T.T @ (np.real(initial) - lift), dtype=float)
            # T has orthogonal columns of 0/±1 entries; T^T T is diagonal (periodic ties)
            d = np.asarray((T.T @ T).diagonal()).ravel()
            x = x / np.where(d > 0, d, 1.0)

        def residual(x):
            a = T @ x + lift
            r_nl, J_nl, b, nu = self._terms(a)
            return S @ x - rhs + T.T @ r_nl, J_nl, a, b, nu

        r, J_nl, a, b, nu = residual(x)
        norms = [float(np.linalg.norm(r)) / scale]
        steps = []
        it = 0
        while norms[-1] > self.tolerance and it < self.max_iterations:
            J = (S + T.T @ J_nl @ T).tocsc()
            dx = _lu_solve(J, -r)
            alpha, base = 1.0, norms[-1]
            while True:
                r_new, J_new, a_new, b_new, nu_new = residual(x + alpha * dx)
                n_new = float(np.linalg.norm(r_new)) / scale
                if n_new <= (1 - ARMIJO * alpha) * base or alpha < 1e-6:
                    break
                alpha *= 0.5
            x = x + alpha * dx
            r, J_nl, a, b, nu = r_new, J_new, a_new, b_new, nu_new
            norms.append(n_new)
            steps.append(alpha)
            it += 1
            if alpha < 1e-6 and n_new > base:
                break
        dt = time.perf_counter() - t0
        report = NewtonReport(
            iterations=it,
            residuals=tuple(norms),
            step_lengths=tuple(steps),
            converged=norms[-1] <= self.tolerance,
            tolerance=self.tolerance,
            time_per_iteration=dt / max(it, 1),
        )
        if not report.converged:
            raise SolverError(
                f"Newton did not converge at speed {speed:g}: relative residual "
                f"{norms[-1]:.2e} after {it} steps (tolerance {self.tolerance:g}; "
                f"history {', '.join(f'{v:.1e}' for v in norms[-5:])})"
            )
        info = dict(max_peclet=pe_max, n_supg_elements=n_supg, solve_time=dt)
        self._last_iron = (b, nu)
        return a, report, info

    def iron_flux_density(self, a: np.ndarray) -> np.ndarray:
        """|B| (T) at the quadrature points of the non-linear regions for A_z ``a`` (Wb/m)."""
        if self.iron_basis is None:
            return np.zeros((0, 1))
        return self._terms(np.real(a))[2]

    def solve(self, speed: float = 0.0, initial: np.ndarray | None = None) -> NonlinearSolution:
        """Solve at one speed and post-process: a :class:`NonlinearSolution`."""
        from dihw.fem.postprocess import evaluate

        a, report, info = self.solve_potential(speed, initial)
        b, nu = self._last_iron
        field = evaluate(self.linear_problem, a, speed, 0.0, info)
        if b.size:
            b_max = float(b.max())
            mu_min = float(np.min(1.0 / (MU0 * nu)))
        else:
            b_max, mu_min = 0.0, math.nan
        return NonlinearSolution(field, report, b_max, mu_min)

    def sweep(self, speeds) -> tuple[NonlinearSolution, ...]:
        """Solve at every speed, each Newton solve starting from the previous solution."""
        out = []
        start = None
        for s in np.atleast_1d(np.asarray(speeds, dtype=float)):
            sol = self.solve(float(s), start)
            start = sol.potential
            out.append(sol)
        return tuple(out)

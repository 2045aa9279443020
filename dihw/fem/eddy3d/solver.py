"""Time-harmonic 3-D eddy currents on lowest-order Nédélec tets (reduced-field A* formulation).

The source (a coil or a uniform applied field) is not meshed: its vector potential
``A_s`` (Coulomb gauge, known in closed form or by Biot–Savart) is given at points,
and the edge-element unknown is the reaction potential ``A_r`` of the eddy currents.
With the modified potential ``A* = A_s + A_r`` (the electric scalar potential
absorbed, E = −jω A*), the fields satisfy, for μ = μ0 everywhere,

    curl curl A_r + jω μ0 σ A_r = −jω μ0 σ A_s     in the conductor,
    curl curl A_r + ε A_r      = 0                 in air,
    n × A_r = 0                                    on the outer box (B·n = 0).

The tiny ``ε`` in air (``regularisation / L²``, L the box diagonal) only fixes the
gauge of the otherwise singular air block; it carries no current. Because A_s is in
the Coulomb gauge and the conductor term has no gauge freedom, the eddy current
``J = −jω σ A*`` is weakly divergence-free, normal component at the surface included.

Discrete energy identity (what :func:`energy_balance` checks): testing with the
conjugate of A_r gives ``jω σ ∫ A*·conj(A_r)`` real and negative up to the air term,
so the reaction field does no net work and the Joule loss ``½∫|J|²/σ`` equals the
power ``½ Re ∫ E_s·conj(J)`` delivered by the source's induced field E_s = −jω A_s.

Fields off the conductor come from Biot–Savart of the eddy currents
(:func:`eddy_flux_density`), which is exact for μ = μ0 and avoids the
piecewise-constant curl of the lowest-order elements.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from dihw.blas_threads import one_blas_thread
from dihw.errors import InputError
from dihw.fem.materials import MU0

__all__ = [
    "EddySolution3D",
    "eddy_current_density",
    "eddy_flux_density",
    "energy_balance",
    "joule_loss",
    "magnetic_moment",
    "solve_reduced_eddy",
]

SourcePotential = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True)
class EddySolution3D:
    """A solved reduced-field eddy-current problem.

    Attributes
    ----------
    basis : skfem.CellBasis
        Nédélec (ElementTetN0) basis on the whole mesh.
    conductor : ndarray of int
        Indices of the conducting tetrahedra.
    sigma : float
        Conductivity of the conductor, S/m.
    omega : float
        Angular frequency, rad/s.
    reaction : ndarray of complex
        Edge DOFs of the reaction potential A_r, V·s/m (phasor amplitude).
    source_potential : callable
        ``A_s(points (3, n)) -> (3, n)`` source vector potential, V·s/m.
    unknowns : int
        Free edge DOFs solved for.
    seconds_assemble, seconds_solve : float
        Wall time of assembly (incl. the source potential) and of the sparse solve, s.
    """

    basis: object
    conductor: np.ndarray
    sigma: float
    omega: float
    reaction: np.ndarray
    source_potential: SourcePotential
    unknowns: int
    seconds_assemble: float
    seconds_solve: float


def solve_reduced_eddy(
    mesh,
    conductor: np.ndarray,
    sigma: float,
    omega: float,
    source_potential: SourcePotential,
    regularisation: float = 1e-6,
    solver: str = "auto",
) -> EddySolution3D:
    """Solve for the eddy currents a known source induces in a μ0 conductor.

    Parameters
    ----------
    mesh : skfem.MeshTet
        Tetrahedral mesh of the conductor and the surrounding air box, m.
    conductor : ndarray of int
        Indices of the conducting tetrahedra.
    sigma : float
        Conductivity, S/m (> 0).
    omega : float
        Angular frequency, rad/s (> 0).
    source_potential : callable
        Source vector potential A_s at points (3, n) -> (3, n), V·s/m, Coulomb gauge.
    regularisation : float
        Dimensionless air gauge term ε·L² (L the mesh's bounding-box diagonal).
    solver : {"auto", "superlu", "pardiso"}
        Sparse direct solver: SciPy's SuperLU on the complex system, or MKL PARDISO
        (``pypardiso``, optional, not a dependency) on its real 2×2 block form;
        ``"auto"`` takes PARDISO when it is installed (see benchmarks/README.md).

    Returns
    -------
    EddySolution3D
    """
    from skfem import Basis, BilinearForm, ElementTetN0, LinearForm, condense
    from skfem.helpers import curl, dot

    if not sigma > 0:
        raise InputError("sigma", sigma, "conductivity must be > 0 S/m")
    if not omega > 0:
        raise InputError("omega", omega, "angular frequency must be > 0 rad/s")
    conductor = np.asarray(conductor, dtype=int)
    if conductor.size == 0:
        raise InputError("conductor", "[]", "no conducting tetrahedra")
    t0 = time.perf_counter()
    basis = Basis(mesh, ElementTetN0(), intorder=2)
    nq = basis.X.shape[1]
    in_cond = np.zeros(mesh.t.shape[1], bool)
    in_cond[conductor] = True
    lo, hi = mesh.p.min(axis=1), mesh.p.max(axis=1)
    eps_air = regularisation / float(np.sum((hi - lo) ** 2))
    # per-quadrature-point coefficients: mu0*sigma in the conductor, eps in air
    cond_q = np.repeat(in_cond[:, None], nq, axis=1)
    a_s = np.zeros((3, mesh.t.shape[1], nq))
    xq = basis.mapping.F(basis.X, tind=conductor)  # (3, ncond, nq)
    a_s[:, conductor, :] = source_potential(xq.reshape(3, -1)).reshape(xq.shape)

    @BilinearForm
    def curlcurl(u, v, w):
        return dot(curl(u), curl(v))

    @BilinearForm
    def weighted_mass(u, v, w):
        return w.c * dot(u, v)

    @LinearForm
    def source(v, w):
        return w.c * dot(w.a, v)

    kc = curlcurl.assemble(basis)
    m_cond = weighted_mass.assemble(basis, c=cond_q.astype(float))
    m_air = weighted_mass.assemble(basis, c=(~cond_q).astype(float))
    f_src = source.assemble(basis, c=cond_q.astype(float), a=a_s)
    k = kc + (1j * omega * MU0 * sigma) * m_cond + eps_air * m_air
    rhs = (-1j * omega * MU0 * sigma) * f_src
    t1 = time.perf_counter()
    boundary = basis.get_dofs().all()
    a_mat, b_vec, x_full, interior = condense(k.tocsr(), rhs, D=boundary)
    x_full = np.zeros(basis.N, complex)
    x_full[interior] = _solve_complex(a_mat, b_vec.astype(complex), solver)
    t2 = time.perf_counter()
    return EddySolution3D(
        basis=basis,
        conductor=conductor,
        sigma=float(sigma),
        omega=float(omega),
        reaction=x_full,
        source_potential=source_potential,
        unknowns=int(interior.size),
        seconds_assemble=t1 - t0,
        seconds_solve=t2 - t1,
    )


def _solve_complex(a_mat, b_vec: np.ndarray, solver: str) -> np.ndarray:
    """Solve the complex symmetric system with the chosen sparse direct solver."""
    if solver not in ("auto", "superlu", "pardiso"):
        raise InputError("solver", solver, "expected auto, superlu or pardiso")
    if solver in ("auto", "pardiso"):
        try:
            import pypardiso
        except ImportError:
            if solver == "pardiso":
                raise InputError(
                    "solver", solver, "pypardiso is not installed (pip install pypardiso)"
                ) from None
        else:
            import scipy.sparse as sp

            n = a_mat.shape[0]
            real = sp.bmat([[a_mat.real, -a_mat.imag], [a_mat.imag, a_mat.real]], format="csr")
            x = pypardiso.spsolve(real, np.concatenate([b_vec.real, b_vec.imag]))
            return x[:n] + 1j * x[n:]
    from scipy.sparse.linalg import splu

    # spinning BLAS threads on a loaded 2-core machine slowed this factorisation from
    # ~7 s to ~5 min on the coarse TEAM 7 system (dihw.blas_threads)
    with one_blas_thread():
        # symmetric-structure ordering without pivoting: COLAMD with partial pivoting
        # fills in 2.2x more on this curl-curl matrix (5.7e6 against 2.6e6, coarse TEAM 7)
        lu = splu(
            a_mat.tocsc(),
            permc_spec="MMD_AT_PLUS_A",
            diag_pivot_thresh=0.0,
            options={"SymmetricMode": True},
        )
        return lu.solve(b_vec)


def _conductor_quadrature(sol: EddySolution3D):
    """Conductor quadrature points (3, n) m, weights (n,) m³ and J = −jωσ A* (3, n) A/m²."""
    basis = sol.basis
    tind = sol.conductor
    xq = basis.mapping.F(basis.X, tind=tind)  # (3, nc, nq)
    detj = np.abs(basis.mapping.detDF(basis.X, tind=tind))  # (nc, nq)
    weights = (detj * basis.W[None, :]).reshape(-1)
    ar = (
        np.asarray(basis.interpolate(sol.reaction.real))[:, tind, :]
        + 1j * np.asarray(basis.interpolate(sol.reaction.imag))[:, tind, :]
    )
    pts = xq.reshape(3, -1)
    a_tot = ar.reshape(3, -1) + sol.source_potential(pts)
    return pts, weights, -1j * sol.omega * sol.sigma * a_tot


def eddy_current_density(sol: EddySolution3D, points: np.ndarray) -> np.ndarray:
    """Eddy-current density phasor J = −jωσ(A_s + A_r) at conductor ``points`` (3, n), A/m².

    Parameters
    ----------
    sol : EddySolution3D
        A solution from :func:`solve_reduced_eddy`.
    points : ndarray (3, n)
        Points inside the conductor, m.
    """
    points = np.asarray(points, float)
    probes = sol.basis.probes(points)
    ar = (probes @ sol.reaction).reshape(3, -1)
    return -1j * sol.omega * sol.sigma * (ar + sol.source_potential(points))


def joule_loss(sol: EddySolution3D) -> float:
    """Time-averaged Joule loss ½∫|J|²/σ dV, W.

    Parameters
    ----------
    sol : EddySolution3D
        A solution from :func:`solve_reduced_eddy`.
    """
    _, w, j = _conductor_quadrature(sol)
    return float(0.5 * np.sum(w * np.sum(np.abs(j) ** 2, axis=0)) / sol.sigma)


def energy_balance(sol: EddySolution3D) -> dict:
    """Joule loss against the power the source's induced field E_s = −jω A_s delivers.

    Parameters
    ----------
    sol : EddySolution3D
        A solution from :func:`solve_reduced_eddy`.


    Returns
    -------
    dict
        ``joule_W``, ``source_W`` (= ½ Re ∫ E_s·conj(J) dV) and ``relative_error``.
    """
    pts, w, j = _conductor_quadrature(sol)
    e_s = -1j * sol.omega * sol.source_potential(pts)
    p_src = float(0.5 * np.real(np.sum(w * np.sum(e_s * np.conj(j), axis=0))))
    p_joule = float(0.5 * np.sum(w * np.sum(np.abs(j) ** 2, axis=0)) / sol.sigma)
    return {
        "joule_W": p_joule,
        "source_W": p_src,
        "relative_error": abs(p_src - p_joule) / p_joule,
    }


def magnetic_moment(sol: EddySolution3D) -> np.ndarray:
    """Magnetic dipole moment of the eddy currents, ½∫ r × J dV (3,), A·m² (phasor).

    Parameters
    ----------
    sol : EddySolution3D
        A solution from :func:`solve_reduced_eddy`.
    """
    pts, w, j = _conductor_quadrature(sol)
    return 0.5 * np.sum(w * np.cross(pts, j, axis=0), axis=1)


def eddy_flux_density(sol: EddySolution3D, points: np.ndarray, chunk: int = 200) -> np.ndarray:
    """Flux density phasor of the eddy currents at ``points`` (3, n) by Biot–Savart, T.

    The conductor's quadrature points act as current elements; use it at points at
    least a few element sizes away from the conductor.

    Parameters
    ----------
    sol : EddySolution3D
        A solution from :func:`solve_reduced_eddy`.
    points : ndarray (3, n)
        Field points, m.
    chunk : int
        Field points per vectorised block (memory bound).
    """
    src, w, j = _conductor_quadrature(sol)
    jw = j * w
    points = np.asarray(points, float)
    out = np.zeros(points.shape, complex)
    for s in range(0, points.shape[1], chunk):
        p = points[:, s : s + chunk]
        r = p[:, :, None] - src[:, None, :]  # (3, np, nsrc)
        r3 = np.sum(r * r, axis=0) ** 1.5
        out[:, s : s + chunk] = np.sum(np.cross(jw[:, None, :], r, axis=0) / r3, axis=2)
    return MU0 / (4 * np.pi) * out

"""Eigen-solvers for the gyroscopic system ``M q'' + G q' + K q = 0`` (knows nothing of blades).

With M, K symmetric positive definite and G skew, ``x = (q, lambda q)`` turns the quadratic
problem into ``lambda A x = B x`` with ``A = diag(K, M)`` symmetric positive definite and
``B = [[0, K], [-K, -G]]`` skew.  With ``A = L L^T`` the matrix ``i L^-1 B L^-T`` is Hermitian:
all eigenvalues are ``lambda = i omega`` with real omega; the dense path diagonalises that
Hermitian matrix directly and is the reference.  The sparse path runs shift-invert Lanczos in
real arithmetic on an equivalent skew-adjoint operator that needs only solves with K
(symblade.linalg.lanczos): by a band Cholesky factor, or by a StiffnessSolver the caller passes
in (for a blade, the solves in deformation coordinates of symblade.fem, which stay accurate on
fine meshes).  Given approximate modes that include every wanted one (a coarse mesh's,
symblade.fem.prolongation), block Krylov steps from them (symblade.linalg.block_krylov) take the
place of the Lanczos run.  If K is not positive definite (divergence), a general dense solver
takes over with a warning, and says so if modes grow.  That no mode below the highest one found is missing
(a single Krylov sequence finds one vector of a multiple eigenvalue) is checked by Sylvester's
inertia of ``K - w^2 M + i w G`` on small systems (frequencies_below), by a probe run in the
complement of the converged modes on large ones.
"""
from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sps

from . import banded, block_krylov, lanczos, resources
from .banded import BandMatrix
from ..errors import InputError, NotConverged, NotPositiveDefinite, SymbladeWarning
from .options import SolverOptions, resolve


@dataclass(frozen=True)
class Eigenpairs:
    omega: np.ndarray  # circular frequencies [rad/s], ascending, >= 0
    vectors: np.ndarray  # (n, n_modes) complex q, normalised q^H M q = 1
    method: str
    # lambda [1/s] of each mode (motion q exp(lambda t)) from the general solver, rounding
    # removed (classify_eigenvalues: i omega neutral, 0 rigid); None: all neutral, i omega
    eigenvalues: np.ndarray | None = None


@dataclass(frozen=True)
class StiffnessSolver:
    """Solves with the stiffness matrix K, supplied by the caller: ``vector(load, out)`` sets
    out = K^-1 load for a vector (n,), ``columns(load, out)`` the same for a C-order block
    (n, k)."""
    vector: Callable[[np.ndarray, np.ndarray], None]
    columns: Callable[[np.ndarray, np.ndarray], None]


def band_stiffness_solver(K) -> StiffnessSolver:
    """Solves by a band Cholesky factor of K (raises NotPositiveDefinite if K is not positive
    definite)."""
    vector = lanczos.band_solver(_band_cholesky(as_band(K, False).upper, "stiffness"))

    def columns(load, out):
        for column in range(load.shape[1]):
            vector(np.ascontiguousarray(load[:, column]), out[:, column])

    return StiffnessSolver(vector, columns)


def _symmetric_scaling(diagonal):
    diagonal = np.asarray(diagonal, dtype=float)
    if not np.all(diagonal > 0):
        raise NotPositiveDefinite("stiffness matrix has a non-positive diagonal entry")
    return 1.0 / np.sqrt(diagonal)


def as_band(matrix, skew: bool) -> BandMatrix:
    return matrix if isinstance(matrix, BandMatrix) else BandMatrix.from_matrix(matrix, skew)


def _band_cholesky(matrix, what: str) -> np.ndarray:
    """The band Cholesky factor of a BandMatrix (kept with it) or of an upper band."""
    factor, failed_row = matrix.cholesky if isinstance(matrix, BandMatrix) else \
        banded.cholesky_upper(matrix)
    if failed_row >= 0:
        raise NotPositiveDefinite(f"{what} matrix is not positive definite (pivot {failed_row})")
    return factor


def normalised_eigenpairs(omega, q, M, method, eigenvalues=None, mass_norms=None,
                          mass_factor=None) -> Eigenpairs:
    """The pairs in ascending omega, each vector of unit M-norm with its largest component real
    and positive (so that modes compare across solvers and speeds); ``mass_norms``: the vectors'
    M-norms where the caller has them, else |Um q| from the band factor ``mass_factor`` Um of M
    = Um^T Um where given, else from M @ q."""
    order = np.argsort(omega, kind="stable")
    omega, q = omega[order], q[:, order].astype(complex, copy=False)  # a copy: scaled in place
    eigenvalues = None if eigenvalues is None else eigenvalues[order]
    rows = None
    if mass_norms is not None:
        norms = np.asarray(mass_norms)[order]
    elif mass_factor is not None:
        norms, rows = banded.factor_norms(mass_factor, q)
    else:
        norms = np.sqrt(np.real(np.einsum("ij,ij->j", q.conj(), M @ q)))
    if rows is None:
        rows = np.argmax(q.real**2 + q.imag**2, axis=0)
    # phase: the largest component real and positive
    largest = q[rows, np.arange(q.shape[1])]
    q *= np.abs(largest) / largest / norms
    return Eigenpairs(omega, q, method, eigenvalues)


def solve_dense(M, G, K, n_modes: int) -> Eigenpairs:
    """Hermitian reduction, dense; the reference for the sparse path."""
    M, G, K = (_dense(m) for m in (M, G, K))
    scale = _symmetric_scaling(np.diag(K))
    Ms, Gs, Ks = (scale[:, None] * m * scale[None, :] for m in (M, G, K))
    for name, matrix in (("stiffness", Ks), ("mass", Ms)):
        if not np.all(np.isfinite(matrix)):
            raise NotPositiveDefinite(f"{name} matrix has entries that are not finite")
    try:
        lk = sla.cholesky(Ks, lower=True)
    except np.linalg.LinAlgError as error:
        raise NotPositiveDefinite(f"stiffness matrix is not positive definite ({error})") from None
    try:
        lm = sla.cholesky(Ms, lower=True)
    except np.linalg.LinAlgError as error:
        raise NotPositiveDefinite(f"mass matrix is not positive definite ({error})") from None
    n = K.shape[0]
    coupling = lk.T @ sla.solve_triangular(lm, np.eye(n), lower=True).T  # Lk^-1 K Lm^-T
    gyro = sla.solve_triangular(lm, sla.solve_triangular(lm, Gs, lower=True).T, lower=True).T
    skew_matrix = np.block([[np.zeros((n, n)), coupling], [-coupling.T, -gyro]])
    # the eigenvalues of H come in pairs -omega, omega, all omega > 0 (K, M positive definite):
    # the n_modes lowest frequencies are the n_modes negative eigenvalues nearest zero, found
    # without the other eigenpairs (the cost of the other eigenvectors is most of a full solve)
    values, vectors = sla.eigh(1j * skew_matrix, subset_by_index=[max(n - n_modes, 0), n - 1])
    omega = -values  # H y = -omega y
    positive = np.where(omega > 0)[0]
    positive = positive[np.argsort(omega[positive])][:n_modes]
    y = vectors[:n, positive]
    q = sla.solve_triangular(lk.T, y, lower=False) * scale[:, None]
    return normalised_eigenpairs(omega[positive], q, M, "dense-hermitian")


def solve_sparse(M, G, K, n_modes: int, options: SolverOptions | None = None,
                 stiffness_solver: StiffnessSolver | None = None, start=None) -> Eigenpairs:
    """Shift-invert Lanczos (symblade.linalg.lanczos) with solves by K and a band Cholesky factor
    of M.

    ``stiffness_solver``: the solves with K (for a blade, in deformation coordinates, accurate on
    any mesh); otherwise K is factorised in band storage (band_stiffness_solver).  ``start``:
    approximate modes (omega (k,), q (n, k) complex) known to include every wanted one,
    k >= n_modes, or a callable returning them (built when needed and released once used: the
    memory of fine meshes), such as a coarse mesh's modes on this mesh
    (symblade.fem.prolongation).  Block Krylov steps from them (symblade.linalg.block_krylov)
    then replace the Lanczos run, which remains the fallback should they not converge.  Either
    way the frequencies agree with the dense path to about tol^2 (relative, ``options.tol``),
    the modes to about tol.
    """
    options = resolve(options)
    M, G = as_band(M, False), as_band(G, True)
    mass_factor = _band_cholesky(M, "mass")
    stiffness = band_stiffness_solver(K) if stiffness_solver is None else stiffness_solver
    if start is not None:
        try:
            refined = _refine(stiffness, G.upper, mass_factor, start, n_modes, options)
        except block_krylov.NotConverged:
            refined = None  # the start was not good enough: the method that needs none
        if refined is not None:
            return normalised_eigenpairs(1.0 / refined[0], refined[1], M, "sparse-block-krylov",
                                         mass_factor=mass_factor)
    count_below = None
    # the count factorises Q(sigma) in the coordinates K is given in, whose condition number
    # grows as n^4 for a blade's nodal K: only small systems are counted
    if K.shape[0] <= options.inertia_dofs:
        K_band = as_band(K, False)

        def count_below(omega):
            return frequencies_below(M, G, K_band, omega, options)

    inverse_omega, q = lanczos.lowest_modes(stiffness.vector, G.upper, mass_factor, n_modes,
                                            options, count_below)
    return normalised_eigenpairs(1.0 / inverse_omega, q, M, "sparse-lanczos",
                                 mass_factor=mass_factor)


def frequencies_below(M, G, K, omega: float, options: SolverOptions | None = None):
    """The number of eigenfrequencies in (0, omega) of M q'' + G q' + K q = 0 (K, M positive
    definite), or None if the factorisation cannot tell (a pivot below
    ``options.inertia_pivot`` relative to the largest diagonal entry).

    With x = (q, omega q) the problem is the definite pencil ``A x = omega B x``, A = diag(K, M),
    B = [[-iG, M], [M, 0]]; the Schur complement of ``B - A / sigma`` on its lower block is
    ``-Q(sigma) / sigma`` with the Hermitian ``Q(sigma) = K - sigma^2 M + i sigma G``, so by
    Sylvester's law of inertia the count is the number of negative eigenvalues of Q(sigma),
    read off an LDL^H factorisation of its band (symblade.linalg.banded.quadratic_inertia)."""
    M, G, K = as_band(M, False), as_band(G, True), as_band(K, False)
    negative, smallest = banded.quadratic_inertia(K.upper, M.upper, G.upper, omega)
    return int(negative) if smallest > resolve(options).inertia_pivot else None


def _refine(stiffness, gyroscopic, mass_factor, start, n_modes, options=None):
    """symblade.linalg.block_krylov.refine_modes from start modes (omega, q) or a callable giving
    them (None: no start, and the result is None); ``stiffness``: a StiffnessSolver."""

    def solve_stiffness(load):
        out = np.empty_like(load)
        stiffness.columns(load, out)
        return out

    pending = [start() if callable(start) else start]  # released once the block is built
    if pending[0] is None:  # no start after all (e.g. a coarse mesh without a sparse solution)
        return None

    def start_block():
        """(a, z) = (mu y, Um y), mu = -i / omega: the real and imaginary parts side by side,
        built with as few copies of the block as possible (fine meshes)."""
        omega, q = (np.asarray(part) for part in pending.pop())
        if q.ndim != 2 or q.shape[0] != mass_factor.shape[0] or q.shape[1] < n_modes or \
                omega.shape != (q.shape[1],) or not np.all(omega > 0):
            raise ValueError(f"start must be (omega (k,) > 0, q ({mass_factor.shape[0]}, k)) "
                             f"with k >= n_modes = {n_modes}")
        k = q.shape[1]
        a = np.hstack([q.real, q.imag])  # (Re y, Im y) for now
        del q
        z = np.empty_like(a)
        banded.upper_product_columns(mass_factor, a, z)
        real = a[:, :k].copy()
        a[:, :k] = a[:, k:] / omega  # Re(mu y) = Im y / omega
        a[:, k:] = real / -omega  # Im(mu y) = -Re y / omega
        return a, z

    return block_krylov.refine_modes(solve_stiffness, gyroscopic, mass_factor, start_block,
                                     n_modes, options)


def _dense(matrix) -> np.ndarray:
    if isinstance(matrix, BandMatrix):
        return matrix.toarray()
    return np.asarray(matrix.toarray() if sps.issparse(matrix) else matrix, dtype=float)


def solve_general(M, G, K, n_modes: int, options: SolverOptions | None = None, reason: str = "",
                  memory_limit=None, rigid_possible: bool | None = None) -> Eigenpairs:
    """Companion linearisation and a general dense eigen-solver (any K), up to
    ``options.general_dense_dofs`` degrees of freedom (its memory grows as n^2, its time as
    n^3) and within ``memory_limit`` (symblade.linalg.resources); ``reason``: why it is used,
    for its error.  ``rigid_possible``: whether a rigid mode (a zero eigenvalue) can exist,
    False for a clamped blade; None: wherever the symmetric part of K is not positive
    definite (classify_eigenvalues)."""
    n = K.shape[0]
    limit = resolve(options).general_dense_dofs
    reason = reason or "the general dense eigen-solver was called"
    if n > limit:
        raise NotPositiveDefinite(
            f"{reason}, and it takes at most {limit} degrees of freedom, not {n} "
            "(its memory grows as n^2): solve this case on a coarser mesh")
    if not resources.fits(n, n_modes, "general", memory_limit):
        raise NotPositiveDefinite(
            f"{reason}, and it does not fit: {resources.estimate(n, n_modes, 'general').describe()}"
            f", more than the memory limit of {resources.format_bytes(resources.memory_limit(memory_limit))}: "
            "solve this case on a coarser mesh")
    M, G, K = (_dense(m) for m in (M, G, K))
    # the symmetric scaling of solve_dense (q = D p): the pencil's entries, and with them the
    # eigenvalues' rounding, shrink from omega_max^2 (nodal coordinates) to order one
    diagonal = np.abs(np.diag(K))
    scale = 1.0 / np.sqrt(np.where(diagonal > 0.0, diagonal, 1.0))
    Ms, Gs, Ks = (scale[:, None] * m * scale[None, :] for m in (M, G, K))
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-Ks, -Gs]])
    b = np.block([[np.eye(n), np.zeros((n, n))], [np.zeros((n, n)), Ms]])
    # a zero eigenvalue (a rigid mode) needs a singular K: with a Cholesky factor of K none is
    # rounded to zero, since the normwise rounding bound of a badly scaled pencil (a deformed
    # blade's tangent holding its stiff strains' penalty) can exceed its lowest |lambda|
    singular_possible = not _positive_definite(Ks) if rigid_possible is None else rigid_possible
    # a neutral oscillation is a conservative system's (M, K symmetric, G skew): with damping
    # or aerodynamic loads a real part below the normwise rounding bound is still the motion's
    # (the bound of a penalty-scaled pencil exceeds a lag mode's damping of 3e-4 by far)
    conservative = np.array_equal(M, M.T) and np.array_equal(G, -G.T) and np.array_equal(K, K.T)
    del Ms, Gs, Ks
    values, left, right = sla.eig(a, b, left=True, right=True)
    nearest = np.argsort(np.abs(values))[:4 * n_modes + 4]  # both of each conjugate pair
    bounds = rounding_bounds(values[nearest], left[:, nearest], right[:, nearest], a, b)
    cleaned = classify_eigenvalues(values[nearest], left[:, nearest], right[:, nearest], a, b,
                                   zero_possible=singular_possible,
                                   neutral_possible=conservative, bounds=bounds)
    raw = values[nearest]
    # keep one of each conjugate pair: Im(lambda) >= 0, both of a real pair (growing and
    # decaying); a rigid mode is a double zero (q = p, q = p t), its two roundings one mode
    rigid = np.flatnonzero(cleaned == 0.0)
    moving = np.flatnonzero((cleaned != 0.0) & (raw.imag >= -1e-9 * np.abs(raw)))
    chosen = np.concatenate([rigid[:(rigid.size + 1) // 2], moving])
    chosen = chosen[np.argsort(np.abs(cleaned[chosen]), kind="stable")][:n_modes]
    lambdas = cleaned[chosen]
    # growth worth a warning: beyond rounding (a conservative system's real parts within it
    # are already gone; a damped or aerodynamic one keeps them, as its damping ratios say)
    growing = lambdas.real > (0.0 if conservative else bounds[chosen])
    if np.any(growing):  # |lambda| alone would hide that the motion grows
        worst = lambdas[growing][np.argmax(lambdas[growing].real)]
        warnings.warn(f"unstable: {int(growing.sum())} of the {len(lambdas)} lowest modes grow "
                      f"(largest growth rate Re(lambda) = {worst.real:.4g} 1/s at "
                      f"|lambda| = {abs(worst):.4g} rad/s); frequencies_hz report |lambda| / 2 pi",
                      SymbladeWarning, stacklevel=3)
    q = right[:n, nearest[chosen]] * scale[:, None]
    return normalised_eigenpairs(np.abs(lambdas), q, M, "general-dense", lambdas)


# A real part (or a modulus) below this many times the eigenvalue's rounding bound is rounding.
ROUNDING_SAFETY = 10.0


def _positive_definite(matrix: np.ndarray) -> bool:
    """A Cholesky factor of the symmetric part of ``matrix`` exists."""
    try:
        np.linalg.cholesky(0.5 * (matrix + matrix.T))
    except np.linalg.LinAlgError:
        return False
    return True


def rounding_bounds(values, left, right, a, b) -> np.ndarray:
    """ROUNDING_SAFETY times the first-order perturbation of each simple eigenvalue of the
    pencil ``lambda b x = a x`` under a backward error of eps times the pencil's (Frobenius)
    norms: ``eps (|a| + |lambda| |b|) |x| |y| / |y^H b x|`` with the right and left eigenvectors
    x, y (Higham and Higham 1998); inf where the condition is unbounded (a double zero)."""
    eps = np.finfo(float).eps
    size_a, size_b = np.linalg.norm(a), np.linalg.norm(b)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        product = np.abs(np.einsum("ij,ij->j", left.conj(), b @ right))
        condition = np.linalg.norm(left, axis=0) * np.linalg.norm(right, axis=0) / product
        bound = ROUNDING_SAFETY * eps * (size_a + np.abs(values) * size_b) * condition
    return np.where(np.isfinite(bound), bound, np.inf)


def classify_eigenvalues(values, left, right, a, b, zero_possible: bool = True,
                         neutral_possible: bool = True, bounds=None) -> np.ndarray:
    """The eigenvalues of the pencil ``lambda b x = a x`` with their rounding removed: 0 where
    |lambda| is within its rounding bound (``rounding_bounds``, or ``bounds`` given; a rigid,
    neutral mode; never where ``zero_possible`` is False),
    i |Im(lambda)| where |Re(lambda)| is, or is below 1e-8 |lambda| (a neutral oscillation; only
    where ``neutral_possible``: a conservative system's, whose eigenvalues are imaginary but for
    its instabilities), else lambda (growing or decaying).

    The bound is relative to the problem's scale, not to |lambda|, so near zero (a hinge's rigid
    mode) it does not shrink with lambda, and a double zero (|y^H b x| -> 0) is recognised by
    its unbounded condition."""
    bound = rounding_bounds(values, left, right, a, b) if bounds is None else bounds
    out = values.astype(complex)
    if neutral_possible:
        neutral = np.abs(out.real) <= np.maximum(bound, 1e-8 * np.abs(out))
        out[neutral] = 1j * np.abs(out[neutral].imag)
    if zero_possible:
        out[np.isfinite(values) & (np.abs(values) <= bound)] = 0.0
    return out


def solve_gyroscopic(M, G, K, n_modes: int, method: str = "auto", stiffness_solver=None,
                     start=None, options: SolverOptions | None = None,
                     memory_limit=None, indefinite: str = "general") -> Eigenpairs:
    """The n_modes lowest modes of M q'' + G q' + K q = 0 (method: auto, sparse, dense, general).

    ``stiffness_solver``: a callable returning the StiffnessSolver of K, used by the sparse path
    (it raises NotPositiveDefinite when K is not positive definite); ``start``: see
    solve_sparse (ignored by the dense paths); ``options``: the solvers' tolerances and limits
    (default SolverOptions()).  When a path fails, the next one takes over with a
    SymbladeWarning naming what failed: Lanczos not converging -> the dense Hermitian reduction
    (if it fits in ``memory_limit``, see symblade.linalg.resources) -> the general dense solver;
    a matrix that is not positive definite -> the general dense solver (``indefinite``
    "general"), or NotPositiveDefinite raised (``indefinite`` "raise": a caller that stops at a
    divergence rather than paying for the dense solve)."""
    options = resolve(options)
    n = K.shape[0]
    if not 1 <= n_modes <= n:
        raise InputError(f"n_modes must be between 1 and {n} (degrees of freedom), got {n_modes!r}")
    if method not in ("auto", "sparse", "dense", "general"):
        raise InputError(f"method must be auto, sparse, dense or general, got {method!r}")
    if method == "general":
        return solve_general(M, G, K, n_modes, options,
                             reason="the general dense eigen-solver was requested "
                                    "(method='general')", memory_limit=memory_limit)
    try:
        small = 2 * n <= 4 * n_modes + 20
        structured = sps.issparse(K) or isinstance(K, BandMatrix)
        if method == "dense" or (method == "auto" and (small or not structured)):
            return solve_dense(M, G, K, n_modes)
        solver = stiffness_solver() if stiffness_solver is not None else None
        try:
            return solve_sparse(M, G, K, n_modes, options, stiffness_solver=solver,
                                start=start)
        except RuntimeError as error:  # NotConverged, or a Krylov space exhausted
            failure = f"the sparse eigen-solver did not converge ({error})"
        if not resources.fits(n, n_modes, "dense", memory_limit):
            raise NotConverged(f"{failure}, and the dense Hermitian reduction that would replace "
                               f"it does not fit: {resources.estimate(n, n_modes, 'dense').describe()}"
                               f", above the memory limit of "
                               f"{resources.format_bytes(resources.memory_limit(memory_limit))}; "
                               "try fewer modes or another mesh") from None
        warnings.warn(f"{failure}: falling back to the dense Hermitian reduction", SymbladeWarning,
                      stacklevel=2)
        return solve_dense(M, G, K, n_modes)
    except NotPositiveDefinite as error:
        if indefinite == "raise":
            raise
        reason = not_positive_definite_reason(error)
        warnings.warn(f"Hermitian reduction not possible: {reason}; falling back to the general "
                      "dense eigen-solver", SymbladeWarning, stacklevel=2)
    return solve_general(M, G, K, n_modes, options, reason=reason,
                         memory_limit=memory_limit)


def not_positive_definite_reason(error) -> str:
    """What a NotPositiveDefinite says, with the likely cause of the matrix it names."""
    text = str(error)
    if "mass" in text:
        return (f"{text} (a direction without mass or rotary inertia, such as zero mass "
                "moments of inertia of the sections)")
    return f"{text} (the blade may be past a divergence)"

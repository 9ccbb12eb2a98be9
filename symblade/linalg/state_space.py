"""Eigen-solver for the general problem ``M q'' + D q' + K q = 0`` (knows nothing of blades).

D is any velocity matrix (a skew gyroscopic part plus damping, symmetric or not), K any
non-singular stiffness (symmetric or not: the aerodynamic stiffness is not); M is symmetric
positive definite.  The companion (state-space) form with ``x = (q, lambda q)``,

    [[0, I], [-K, -D]] x = lambda [[I, 0], [0, M]] x,

is solved by shift-invert about zero: ``T = A^-1 B`` maps ``(x1, x2)`` to
``(-K^-1 (M x2 + D x1), x1)`` and has the eigenvalues ``mu = 1 / lambda``, so its largest |mu|
are the modes of smallest |lambda|.  T needs one solve with K and products with M and D: K is
factorised once (for a blade, the solves in deformation coordinates of symblade.fem.deformation,
which keep their digits on fine meshes; else a band Cholesky factor where K is symmetric
positive definite, else LAPACK's band LU where K is banded, else a sparse LU), and the products
keep the band structure (M x_2 + D x_1 one compiled pass where both are banded), so a step
costs O(n b).  An Arnoldi process in real arithmetic (``arnoldi``, restarted by Stewart's
Krylov-Schur method where one Krylov space of its limit does not converge: wanted modes beside
a cluster of overdamped roots) finds both members of each conjugate pair; one of each
(Im lambda >= 0) is kept.  The dense reference is
symblade.linalg.gyroscopic.solve_general.
"""
from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np
import scipy.linalg.lapack
import scipy.sparse as sps
import scipy.sparse.linalg as spla

from ..errors import NotConverged, NotPositiveDefinite
from .banded import BandMatrix
from .gyroscopic import StiffnessSolver, band_stiffness_solver
from .options import SolverOptions, resolve


# the residual below which a Ritz pair of a chosen (not the largest) mu counts as converged,
# relative to the largest |mu|: a hundred times the rounding of double precision
ROUNDING_FLOOR = 100.0 * np.finfo(float).eps
# the largest residual ||H y - theta y|| / ||H||_F of a Ritz vector's coefficients y by inverse
# iteration (``hessenberg_eigenvectors``; some 1e-13 on a blade's Krylov process): ten thousand
# times the rounding of double precision, past which dgeev's own vectors are taken
VECTOR_RESIDUAL = 1e4 * np.finfo(float).eps
# the Krylov-Schur restarts (``arnoldi``) past which the eigen-solver gives up: each keeps half
# the Arnoldi basis beyond the wanted pairs; one to four suffice where the wanted eigenvalues
# neighbour the DTU 10 MW blade's cluster of overdamped roots
MAX_RESTARTS = 20
# the restarts in a row that do not halve the largest unconverged residual, past which the
# wanted pairs are taken to stagnate (members of a cluster too tight for one Krylov vector)
STALLED_RESTARTS = 3


@dataclass(frozen=True)
class ComplexEigenpairs:
    eigenvalues: np.ndarray  # lambda [1/s], Im >= 0, ascending |lambda|
    vectors: np.ndarray  # (n, n_modes) complex q, normalised q^H M q = 1
    method: str


@numba.njit(cache=True, nogil=True)
def fused_band_product(mass, velocity, lower, x, out):
    """out = M x[n:] + D x[:n] for M and D on one general band by diagonals, diagonal k holding
    ``A[i, i + k - lower]`` at column i (``band_diagonals``): the state-space step's load in
    one pass, each diagonal a contiguous (vectorised) loop."""
    width, n = mass.shape
    for i in range(n):
        out[i] = 0.0
    for k in range(width):
        offset = k - lower
        first, stop = max(0, -offset), min(n, n - offset)
        # slices, so that the loop's indices start at zero (no wraparound test to vectorise)
        m, v, o = mass[k, first:stop], velocity[k, first:stop], out[first:stop]
        xm, xv = x[n + first + offset:n + stop + offset], x[first + offset:stop + offset]
        for i in range(stop - first):
            o[i] += m[i] * xm[i] + v[i] * xv[i]


@numba.njit(cache=True, nogil=True)
def add_band_product(upper, lower, x, out):
    """out += A x for the band matrix A stored by diagonals (``upper[d, i] = A[i, i + d]``,
    d >= 0, ``lower[d, i] = A[i + d, i]``, d >= 1): each row's terms added in the order of the
    super-diagonals, then the sub-diagonals, each outward, a diagonal at a time (a contiguous
    loop that vectorises, not one latency-bound chain a row)."""
    width, n = upper.shape
    for d in range(min(width, n)):
        # slices, so that the loop's indices start at zero (no wraparound test to vectorise)
        diagonal, source, target = upper[d, :n - d], x[d:], out[:n - d]
        for i in range(n - d):
            target[i] += diagonal[i] * source[i]
    for d in range(1, min(width, n)):
        diagonal, source, target = lower[d, :n - d], x[:n - d], out[d:]
        for i in range(n - d):
            target[i] += diagonal[i] * source[i]


@numba.njit(cache=True, nogil=True)
def paired_band_product(mass_upper, mass_lower, velocity_upper, velocity_lower, x, rest,
                        mass_part, out):
    """out = M x[n:] + (D x[:n] + rest) for M and D by diagonals (``add_band_product``;
    ``rest`` of size 0 for none, ``mass_part`` a workspace of size n): the state-space step's
    load in one compiled call, each sum as ``BandOperator``'s product and the additions in the
    order of ``M @ x2 + (D @ x1 + rest)``."""
    n = out.size
    out[:] = 0.0
    add_band_product(velocity_upper, velocity_lower, x[:n], out)
    for i in range(rest.size):
        out[i] += rest[i]
    mass_part[:] = 0.0
    add_band_product(mass_upper, mass_lower, x[n:], mass_part)
    for i in range(n):
        out[i] += mass_part[i]


@numba.njit(cache=True, nogil=True)
def band_lu_solve(factor, pivots, lower, scaling, load, out):
    """out = S A^-1 S load from LAPACK's band LU of S A S (dgbtrf's ``factor`` with ``lower``
    sub-diagonals, its 0-based ``pivots``; S = diag(``scaling``)): dgbtrs's row interchanges and
    multipliers, then its column-oriented back substitution with U (lower + upper
    super-diagonals), in one compiled pass instead of a BLAS call per column."""
    n = out.size
    diagonal = factor.shape[0] - 1 - lower  # the row of U's diagonal, kl + ku
    for i in range(n):
        out[i] = scaling[i] * load[i]
    # slices, so that the inner loops' indices start at zero (no wraparound test to vectorise)
    for j in range(n - 1):
        pivot = pivots[j]
        if pivot != j:
            out[pivot], out[j] = out[j], out[pivot]
        value = out[j]
        count = min(lower, n - 1 - j)
        multipliers, below = factor[diagonal + 1:diagonal + 1 + count, j], out[j + 1:j + 1 + count]
        for r in range(count):
            below[r] -= multipliers[r] * value
    for j in range(n - 1, -1, -1):
        value = out[j] / factor[diagonal, j]
        out[j] = value
        first = max(0, j - diagonal)
        column, above = factor[diagonal + first - j:diagonal, j], out[first:j]
        for i in range(j - first):
            above[i] -= value * column[i]
    for i in range(n):
        out[i] *= scaling[i]


def band_diagonals(matrix, lower: int, upper: int) -> np.ndarray:
    """(lower + upper + 1, n): the scipy.sparse ``matrix``'s band by diagonals, diagonal k
    holding ``matrix[i, i + k - lower]`` at column i (``fused_band_product``)."""
    rows, columns, values = _entries(matrix)
    diagonals = np.zeros((lower + upper + 1, matrix.shape[0]))
    diagonals[columns - rows + lower, rows] = values
    return diagonals


def _fused_load(M, D):
    """x -> M x[n:] + D x[:n] by one compiled band pass where M and D are sparse (or
    BandMatrix) with a narrow band, else None."""
    if not all(sps.issparse(X) or isinstance(X, BandMatrix) for X in (M, D)):
        return None
    matrices = [X.to_sparse() if isinstance(X, BandMatrix) else X for X in (M, D)]
    n = matrices[0].shape[0]
    lower, upper = (max(pair) for pair in zip(*(band_limits(X) for X in matrices)))
    if not _band_worthwhile(n, lower, upper):
        return None
    mass, velocity = (band_diagonals(X, lower, upper) for X in matrices)

    def load(x, out):
        fused_band_product(mass, velocity, lower, x, out)

    return load


def _paired_load(M, D):
    """x -> M x[n:] + D x[:n] by one compiled call (``paired_band_product``) where M is a
    BandMatrix and D has a ``band_part`` (a BandOperator) and a ``remainder`` (x -> the rest
    of D x, a full strain damping's product; None where D is all band), else None."""
    band = getattr(D, "band_part", None)
    if not (isinstance(M, BandMatrix) and isinstance(band, BandOperator)):
        return None
    mass = BandOperator([M])
    diagonals = [*mass.diagonals, *band.diagonals]
    none, mass_part = np.empty(0), np.empty(M.shape[0])

    def load(x, out):
        rest = D.remainder(x[:out.size])
        paired_band_product(*diagonals, x, none if rest is None else rest, mass_part, out)

    return load


class BandOperator:
    """A sum of symmetric and skew BandMatrix terms as one general band: ``@`` a real vector
    by a compiled loop, other operands by the terms' own products."""

    def __init__(self, terms):
        self.terms = list(terms)
        n = self.terms[0].shape[0]
        width = max(t.upper.shape[1] for t in self.terms)
        self.upper, self.lower = np.zeros((n, width)), np.zeros((n, width))
        for term in self.terms:
            w = term.upper.shape[1]
            self.upper[:, :w] += term.upper
            self.lower[:, :w] += term.sign * term.upper
        self.shape = (n, n)
        # by diagonals (add_band_product's layout)
        self.diagonals = tuple(np.ascontiguousarray(X.T) for X in (self.upper, self.lower))

    def __matmul__(self, x):
        x = np.asarray(x)
        if x.ndim == 1 and x.dtype == np.float64:
            out = np.zeros_like(x)
            add_band_product(*self.diagonals, x, out)
            return out
        return sum(term @ x for term in self.terms)

    def toarray(self) -> np.ndarray:
        return sum(term.toarray() for term in self.terms)


def _product(matrix):
    """x -> matrix @ x for a BandMatrix, scipy.sparse or dense matrix, or an object with @."""
    if isinstance(matrix, np.ndarray) or sps.issparse(matrix):
        return lambda x: matrix @ x
    return matrix.__matmul__


def _entries(matrix) -> tuple:
    """(rows, columns, values) of a scipy.sparse matrix, each (row, column) once."""
    matrix = sps.csr_matrix(matrix)
    matrix.sum_duplicates()
    rows = np.repeat(np.arange(matrix.shape[0]), np.diff(matrix.indptr))
    return rows, matrix.indices.astype(np.int64), matrix.data


def band_limits(matrix) -> tuple:
    """(sub-, super-diagonals) of a scipy.sparse matrix: the widths of its band."""
    rows, columns, _ = _entries(matrix)
    return offset_limits(rows - columns)


def offset_limits(offsets: np.ndarray) -> tuple:
    """(sub-, super-diagonals) of the band holding entries at ``offsets`` = row - column."""
    return int(max(offsets.max(initial=0), 0)), int(max(-offsets.min(initial=0), 0))


def _band_worthwhile(n: int, lower: int, upper: int) -> bool:
    """A band factor pays where LAPACK's band storage is well under the dense matrix."""
    return (2 * lower + upper + 1) * 4 <= n


def band_lu_solver(matrix, lower: int, upper: int) -> StiffnessSolver:
    """Solves with a non-singular (n, n) scipy.sparse ``matrix`` of ``lower`` sub- and ``upper``
    super-diagonals by LAPACK's band LU with partial pivoting (dgbtrf, dgbtrs), on the
    coordinates scaled by diag(|K|)^-1/2 (the displacements' and the rotations' stiffnesses,
    orders of magnitude apart on a fine mesh, brought to one so that the pivoting keeps its
    digits); NotPositiveDefinite where it is singular."""
    n = matrix.shape[0]
    diagonal = np.abs(matrix.diagonal())
    scaling = 1.0 / np.sqrt(np.where(diagonal > 0.0, diagonal, 1.0))
    row, column, values = _entries(matrix)
    band = np.zeros((2 * lower + upper + 1, n))  # LAPACK's layout: lower rows for the fill
    band[lower + upper + row - column, column] = values * scaling[row] * scaling[column]
    factor, pivots, info = scipy.linalg.lapack.dgbtrf(band, lower, upper, overwrite_ab=True)
    if info > 0:
        raise NotPositiveDefinite(f"stiffness matrix is singular (band LU: zero pivot at row "
                                  f"{info})")
    solve = scipy.linalg.lapack.dgbtrs

    def vector(load, out):
        band_lu_solve(factor, pivots, lower, scaling, load, out)

    def columns(load, out):
        out[:] = scaling[:, None] * solve(factor, lower, upper, scaling[:, None] * load,
                                          pivots)[0]

    return StiffnessSolver(vector, columns)


def general_stiffness_solver(K) -> tuple:
    """(StiffnessSolver, name): a band Cholesky factor where K is a symmetric positive definite
    BandMatrix ("cholesky"), else an LU factorisation ("lu"): LAPACK's band LU where K's band
    is narrow (``band_lu_solver``, a blade's K), else a sparse LU (any non-singular K)."""
    if isinstance(K, BandMatrix) and not K.skew:
        try:
            return band_stiffness_solver(K), "cholesky"
        except NotPositiveDefinite:
            pass
    matrix = sps.csc_matrix(K.to_sparse() if isinstance(K, BandMatrix) else K)
    lower, upper = band_limits(matrix)
    if _band_worthwhile(matrix.shape[0], lower, upper):
        return band_lu_solver(matrix, lower, upper), "lu"
    try:
        factor = spla.splu(matrix)
    except RuntimeError as error:  # "Factor is exactly singular"
        raise NotPositiveDefinite(f"stiffness matrix is singular ({error})") from None

    def vector(load, out):
        out[:] = factor.solve(load)

    def columns(load, out):
        out[:] = factor.solve(load)

    return StiffnessSolver(vector, columns), "lu"


def normalised(q: np.ndarray, M) -> np.ndarray:
    """Columns scaled to q^H M q = 1, the largest component real and positive."""
    q = np.array(q, dtype=complex)
    norms = np.sqrt(np.real(np.einsum("ij,ij->j", q.conj(), _product(M)(q))))
    largest = q[np.argmax(q.real**2 + q.imag**2, axis=0), np.arange(q.shape[1])]
    return q * (np.abs(largest) / largest / norms)


def select(mu: np.ndarray, n_modes: int) -> np.ndarray:
    """The indices of one of each conjugate pair of mu = 1 / lambda (Im lambda >= 0, i.e.
    Im mu <= 0; real eigenvalues, overdamped motions, each count), the n_modes of largest
    |mu|."""
    keep = np.where(mu.imag <= 1e-9 * np.abs(mu))[0]
    return keep[np.argsort(-np.abs(mu[keep]), kind="stable")][:n_modes]


def solve_state_space(M, D, K, n_modes: int, stiffness_solver: StiffnessSolver | None = None,
                      options: SolverOptions | None = None,
                      first_steps: int | None = None, growth: float = 0.0) -> ComplexEigenpairs:
    """The n_modes eigenvalues of smallest |lambda| of M q'' + D q' + K q = 0 and their modes
    (module docstring).  ``D``, ``M``: matrices or objects with ``@`` (vectors); ``K``: the
    stiffness, factorised unless ``stiffness_solver`` (solves with K) is given; ``options.tol``:
    the Ritz pairs' residuals are at most tol^2 relative (``arnoldi``), the eigenvalues then
    agree with the dense companion form to about 1e-10 relative on a blade; ``first_steps``:
    the Arnoldi process's first size and ``growth`` its extension a check (``arnoldi``)."""
    options = resolve(options)
    n = K.shape[0]
    if stiffness_solver is None:
        stiffness_solver, kind = general_stiffness_solver(K)
        method = f"sparse-state-space-{kind}"
    else:
        method = "sparse-state-space"
    fused = _fused_load(M, D) or _paired_load(M, D)
    if fused is None:
        mass = _product(BandOperator([M]) if isinstance(M, BandMatrix) else M)
        velocity = _product(D)
    # T x is written into one array, which the Arnoldi process copies into its basis before
    # the next step
    load, image = np.empty(n), np.empty(2 * n)
    solution = image[:n]

    def step(x):
        x = np.asarray(x, dtype=float).ravel()
        if fused is None:
            load[:] = mass(x[n:]) + velocity(x[:n])
        else:
            fused(x, load)
        stiffness_solver.vector(load, solution)
        np.negative(solution, out=solution)
        image[n:] = x[:n]
        return image

    values, q = arnoldi(step, 2 * n, min(2 * n_modes + 2, 2 * n - 2), options,
                        first_steps=first_steps, growth=growth,
                        keep=lambda mu: select(mu, n_modes), components=n)
    values = 1.0 / values
    order = np.argsort(np.abs(values), kind="stable")
    values, q = values[order], q[:, order]
    if values.size < n_modes:
        raise NotConverged(f"the sparse state-space eigen-solver found {values.size} modes, "
                           f"{n_modes} were asked for")
    return ComplexEigenpairs(values, normalised(q, M), method)


@numba.njit(cache=True, nogil=True)
def orthogonalised(basis, j, w, hessenberg):
    """Arnoldi step j's classical Gram-Schmidt: w minus its projection on the Krylov rows
    ``basis[:j + 1]``, a second pass only where the first cancelled most of w (Daniel, Gragg,
    Kaufman and Stewart's criterion, ||w_after|| <= ||w_before|| / sqrt 2); the projections
    added to ``hessenberg[:j + 1, j]``, w overwritten; returns ||w||.  One compiled call instead
    of a dozen numpy calls a step, with numpy's BLAS calls (a dot product for the first row,
    as numpy's matmul takes, then matrix-vector products), so the same sums to the bit."""
    rows = basis[:j + 1]
    norm = np.sqrt(np.dot(w, w))
    for _ in range(2):
        if j == 0:
            coefficients = np.array([np.dot(rows[0], w)])
        else:
            coefficients = np.dot(rows, w)
        w -= np.dot(coefficients, rows)
        for i in range(j + 1):
            hessenberg[i, j] += coefficients[i]
        norm, previous = np.sqrt(np.dot(w, w)), norm
        if norm > 0.7071 * previous:
            break
    return norm


@numba.njit(cache=True, nogil=True)
def hessenberg_eigenvectors(hessenberg, shifts, vectors):
    """vectors[:, i]: the unit eigenvector of the upper Hessenberg matrix for its eigenvalue
    ``shifts[i]``, by inverse iteration (LAPACK's dlaein: the LU factor of H - shift I with
    adjacent row interchanges, its pivots kept above eps ||H||, a solve with U from the vector
    of ones, then one with L U); a shift that is the conjugate of the one before takes the
    conjugate vector.  The Krylov process wants a few of a hundred vectors, which dgeev would
    all compute from the Schur form.  Returns the largest residual ||H y - shift y|| relative
    to ||H||_F (the caller's check that each vector is one)."""
    k = hessenberg.shape[0]
    scale = np.sqrt(np.sum(hessenberg * hessenberg))
    floor = np.finfo(np.float64).eps * scale
    upper = np.zeros((k, k), dtype=np.complex128)
    multipliers = np.empty(k, dtype=np.complex128)
    swapped = np.zeros(k, dtype=np.bool_)
    carry = np.empty(k, dtype=np.complex128)  # row j of H - shift I as the elimination leaves it
    x = np.empty(k, dtype=np.complex128)
    worst = 0.0
    for i in range(shifts.size):
        shift = shifts[i]
        if i > 0 and shift.imag != 0.0 and shift == np.conj(shifts[i - 1]):
            for r in range(k):
                vectors[r, i] = np.conj(vectors[r, i - 1])
            continue
        for c in range(k):
            carry[c] = hessenberg[0, c]
        carry[0] -= shift
        for j in range(k - 1):
            below, pivot = hessenberg[j + 1, j], carry[j]
            swapped[j] = abs(below) > abs(pivot.real) + abs(pivot.imag)
            if swapped[j]:  # row j + 1 of H - shift I is U's row j, the carried row goes on
                upper[j, j] = below if abs(below) >= floor else floor
                for c in range(j + 1, k):
                    upper[j, c] = hessenberg[j + 1, c]
                upper[j, j + 1] -= shift
                multiplier = pivot / upper[j, j]
                for c in range(j + 1, k):
                    carry[c] -= multiplier * upper[j, c]
            else:
                for c in range(j, k):
                    upper[j, c] = carry[c]
                if abs(pivot.real) + abs(pivot.imag) < floor:
                    upper[j, j] = floor
                multiplier = below / upper[j, j]
                for c in range(j + 1, k):
                    carry[c] = hessenberg[j + 1, c] - multiplier * upper[j, c]
                carry[j + 1] -= shift
            multipliers[j] = multiplier
        last = carry[k - 1]
        upper[k - 1, k - 1] = last if abs(last.real) + abs(last.imag) >= floor else floor
        for r in range(k):
            x[r] = 1.0
        for sweep in range(2):
            if sweep == 1:
                for j in range(k - 1):
                    if swapped[j]:
                        x[j], x[j + 1] = x[j + 1], x[j] - multipliers[j] * x[j + 1]
                    else:
                        x[j + 1] -= multipliers[j] * x[j]
            for r in range(k - 1, -1, -1):
                total = x[r]
                for c in range(r + 1, k):
                    total -= upper[r, c] * x[c]
                x[r] = total / upper[r, r]
            norm = np.sqrt(np.sum(x.real**2 + x.imag**2))
            for r in range(k):
                x[r] /= norm
        residual = 0.0
        for r in range(k):
            total = -shift * x[r]
            for c in range(max(0, r - 1), k):
                total += hessenberg[r, c] * x[c]
            residual += total.real**2 + total.imag**2
        worst = max(worst, np.sqrt(residual))
        for r in range(k):
            vectors[r, i] = x[r]
    return worst / scale


def ritz_pairs(hessenberg: np.ndarray, wanted: int) -> tuple:
    """(theta, best, y): the eigenvalues theta of the Hessenberg matrix (numpy's eigvals: dgeev's
    balanced QR algorithm without the Schur vectors, the same values bit for bit as numpy's eig
    below some 150 rows; past that its aggressive early deflation takes other sums, and the
    values are eig's to rounding), the indices ``best`` of
    the ``wanted`` of largest |theta|, and their unit eigenvectors y (``hessenberg_eigenvectors``,
    else, where inverse iteration leaves a residual above VECTOR_RESIDUAL, numpy's eig)."""
    theta = np.linalg.eigvals(hessenberg)
    best = np.argsort(-np.abs(theta), kind="stable")[:wanted]
    y = np.empty((hessenberg.shape[0], best.size), dtype=complex)
    shifts = theta[best].astype(complex)  # (eigvals returns real values where all are real)
    if not hessenberg_eigenvectors(hessenberg, shifts, y) <= VECTOR_RESIDUAL:
        y = np.linalg.eig(hessenberg)[1][:, best]
    return theta, best, y


def _combination(rows: np.ndarray, coefficients: np.ndarray) -> np.ndarray:
    """rows.T @ coefficients for real rows and complex coefficients as one real product of
    the coefficients' real and imaginary parts side by side (the same sums as the complex
    product, without a complex copy of the rows)."""
    pairs = np.ascontiguousarray(coefficients, dtype=complex)
    shape = pairs.shape
    pairs = pairs.reshape(shape[0], -1)
    product = rows.T @ pairs.view(float)
    return np.ascontiguousarray(product).view(complex).reshape((rows.shape[1],) + shape[1:])


def arnoldi(operator, size: int, wanted: int, options: SolverOptions, choose=None,
            limit: int | None = None, start=None, first_steps: int | None = None,
            growth: float = 0.0, keep=None, components: int | None = None):
    """(mu, x): the ``wanted`` eigenvalues of largest |mu| of the linear ``operator`` (a function
    of a vector of ``size``; its result may be an array of its own that the next call
    overwrites) and their eigenvectors, by an Arnoldi process with classical
    Gram-Schmidt, repeated where it cancels (Daniel, Gragg, Kaufman and Stewart's criterion),
    extended until every wanted Ritz pair's residual is at most tol^2 |mu| (``options.tol``);
    deterministic (a fixed start vector, or ``start``).  ``choose(theta, ritz, residual)``, if
    given, names the wanted Ritz pairs instead of the largest |mu|: the indices into the Ritz
    values theta (``ritz(indices)`` gives their vectors, ``residual`` every pair's residual
    norm), ``wanted`` of them once they are all there, each converged at a residual of at most
    tol^2 |mu| or ROUNDING_FLOOR times the largest |mu|; ``limit``: the size of the Krylov
    space (default max(4 wanted + 40, 200)), past which (``choose`` not given) it is restarted
    (``krylov_schur_restart``, keeping the Ritz pairs of largest |mu|: the wanted and half the
    rest) and extended to ``limit`` again, with a wanted pair that ``keep`` drops converged
    once its Ritz value plus residual lies below the kept |mu|; NotConverged after
    MAX_RESTARTS restarts, or STALLED_RESTARTS in a row without progress; ``first_steps``:
    the steps before the first check (default 2 wanted + 28; then 8 more a check, or
    ``growth`` times the steps taken where that is more: each check is an eigen-solve of the
    Hessenberg matrix, dearer than the Arnoldi steps a larger extension may take beyond the
    fewest needed); ``keep(mu)``: the indices
    of the converged wanted mu whose eigenvectors are returned (default all), and
    ``components``: how many leading components of them (default all), so that no Ritz vector
    is formed in full that the caller drops.  Written out rather than ARPACK's: its eigenvector
    extraction (dneupd) spends most of a small solve in multi-threaded BLAS calls on tiny
    matrices."""
    tolerance = options.tol**2
    limit = min(size, limit or max(4 * wanted + 40, 200))
    basis = np.empty((limit + 1, size))  # the Krylov vectors as rows
    hessenberg = np.zeros((limit + 1, limit))
    if start is None:
        start = np.random.default_rng(0).standard_normal(size)
    basis[0] = start / np.linalg.norm(start)
    steps, target = 0, min(limit, first_steps or 2 * wanted + 28)
    restarts, stalled, least = 0, 0, np.inf
    while True:
        for j in range(steps, target):
            w = np.ascontiguousarray(operator(basis[j]), dtype=float)
            norm = orthogonalised(basis, j, w, hessenberg)
            hessenberg[j + 1, j] = norm
            if norm == 0.0:  # an invariant subspace: its Ritz pairs are exact
                target = j + 1
                break
            np.divide(w, norm, out=basis[j + 1])
        steps = target
        if choose is None and restarts:  # a restarted H is no longer Hessenberg
            theta, y = np.linalg.eig(hessenberg[:steps, :steps])
            best = np.argsort(-np.abs(theta), kind="stable")[:wanted]
            wanted_y = y[:, best]
        elif choose is None:  # only the wanted pairs' vectors
            theta, best, wanted_y = ritz_pairs(hessenberg[:steps, :steps], wanted)
        else:
            theta, y = np.linalg.eig(hessenberg[:steps, :steps])
            residuals = np.abs(hessenberg[steps, steps - 1] * y[steps - 1])
            best = np.asarray(choose(theta, lambda k: _combination(basis[:steps], y[:, k]),
                                     residuals), dtype=int)
            wanted_y = y[:, best]
        residual = np.abs(hessenberg[steps, steps - 1] * wanted_y[steps - 1])
        complete = best.size == wanted
        bound = tolerance * np.abs(theta[best])
        if choose is not None:
            # chosen pairs may lie far below the largest |mu|, whose rounding (eps |mu|_max)
            # bounds every residual
            bound = np.maximum(bound, ROUNDING_FLOOR * np.max(np.abs(theta)))
        kept = np.arange(best.size) if keep is None else keep(theta[best])
        converged = residual <= bound
        if restarts and complete:
            # a wanted pair that is not returned guards only that none lies above the returned
            # ones: its Ritz value, moved by its residual, below the smallest returned |mu|
            guards = np.setdiff1d(np.arange(best.size), kept)
            floor = np.min(np.abs(theta[best[kept]]), initial=np.inf)
            converged[guards] |= np.abs(theta[best[guards]]) + residual[guards] < floor
        if (complete and np.all(converged)) or steps == size:
            return theta[best[kept]], _combination(basis[:steps, :components],
                                                   wanted_y[:, kept])
        if steps >= limit:
            worst = np.max(np.where(converged, 0.0, residual / bound), initial=0.0) * tolerance
            stalled = stalled + 1 if restarts and worst > 0.5 * least else 0
            least = min(least, worst)
            if choose is not None or restarts == MAX_RESTARTS or stalled == STALLED_RESTARTS:
                stall = (f", {stalled} restarts without progress: the wanted eigenvalues reach "
                         f"into a cluster too close to resolve; ask for "
                         f"{_fewer_modes(converged[kept]) if keep is not None else 'fewer modes'}"
                         if stalled == STALLED_RESTARTS else "")
                raise NotConverged(
                    f"the sparse state-space eigen-solver did not converge in {steps} Arnoldi "
                    f"steps{f' and {restarts} restarts' if restarts else ''} ({best.size} of "
                    f"{wanted} wanted Ritz pairs, largest relative residual {worst:.3g}"
                    f"{stall})")
            steps = krylov_schur_restart(basis, hessenberg, steps,
                                         wanted + (limit - wanted) // 2)
            restarts += 1
            # after a restart, one check a full basis: each is a dense eigen-solve of H
            target = limit
            continue
        # an even extension: an odd space may hold a lone real Ritz value among the wanted,
        # not yet converged (the conjugate pairs' Ritz values come in pairs)
        target = min(limit, steps + max(8, 2 * int(growth * steps / 2)))


def _fewer_modes(converged: np.ndarray) -> str:
    """How many modes to ask for where the kept ones (``converged``: theirs, smallest |lambda|
    first) do not all converge: as many as converged before the first that did not."""
    below = int(np.argmin(converged)) if not np.all(converged) else converged.size
    return f"at most {below} modes (those converged)" if below else "fewer modes"


def schur_block_eigenvalues(schur_form: np.ndarray) -> np.ndarray:
    """The eigenvalues of a real Schur form in its diagonal order, a 2 x 2 block's pair from
    its entries (LAPACK's standardised block [[a, b], [c, a]], b c < 0: a +- i sqrt(-b c))."""
    values = np.diag(schur_form).astype(complex)
    for i in np.flatnonzero(np.diag(schur_form, -1)):
        imaginary = np.sqrt(abs(schur_form[i, i + 1] * schur_form[i + 1, i]))
        values[i] = 0.5 * (schur_form[i, i] + schur_form[i + 1, i + 1]) + 1j * imaginary
        values[i + 1] = np.conj(values[i])
    return values


def krylov_schur_restart(basis: np.ndarray, hessenberg: np.ndarray, steps: int,
                         kept: int) -> int:
    """Stewart's Krylov-Schur restart (SIAM J. Matrix Anal. Appl. 23, 2002) of the Arnoldi
    relation ``A V_m = V_m H_m + h v_{m+1} e_m^T`` (m = ``steps``, V the rows of ``basis``):
    with the real Schur form H_m = Z T Z^T reordered (dtrsen) so that its ``kept`` eigenvalues
    of largest |mu| lead (a conjugate pair whole, so some one more), the relation
    ``A V_m Z_k = V_m Z_k T_k + v_{m+1} (h Z[m - 1, :k])`` of k columns is kept, in place:
    ``basis[:k]`` = (V_m Z_k)^T, ``basis[k]`` = v_{m+1}, ``hessenberg[:k + 1, :k]`` the
    Schur block over the row h Z[m - 1, :k].  Returns k, the size the Arnoldi process goes on
    from; NotConverged where the reordering fails (eigenvalues too close to swap)."""
    schur_form, vectors = scipy.linalg.schur(hessenberg[:steps, :steps], output="real")
    magnitude = np.abs(schur_block_eigenvalues(schur_form))
    cut = np.sort(magnitude)[::-1][kept - 1]
    schur_form, vectors, _, _, k, _, _, info = scipy.linalg.lapack.dtrsen(
        (magnitude >= cut).astype(np.int32), schur_form, vectors, job="N")
    if info != 0:
        raise NotConverged(f"the sparse state-space eigen-solver could not restart: the "
                           f"reordering of the Schur form of its {steps} Arnoldi steps failed "
                           f"(dtrsen info {info})")
    coupling = hessenberg[steps, steps - 1] * vectors[steps - 1, :k]
    basis[:k] = vectors[:, :k].T @ basis[:steps]
    basis[k] = basis[steps]
    hessenberg[:] = 0.0
    hessenberg[:k, :k] = np.triu(schur_form[:k, :k], -1)
    hessenberg[k, :k] = coupling
    return k

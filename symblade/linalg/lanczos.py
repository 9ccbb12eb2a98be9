"""Shift-invert Lanczos for the gyroscopic problem, in real arithmetic (Numba).

For ``(lambda^2 M + lambda G + K) y = 0`` with mu = 1/lambda, the pair (p, z) = (K x, Um y),
x = mu y, M = Um^T Um, evolves under the operator

    C (p, z) = (-G a - Um^T z, Um a),   a = K^-1 p,          C v = mu v,

which is skew-adjoint in the inner product <v, w> = p_v^T K^-1 p_w + z_v^T z_w (positive
definite for K and M positive definite): its eigenvalues mu = -i/omega are imaginary and the
mode is y = a / mu.  Only solves with K are needed, never a factor of K, and they come from
the caller: ``solve(load, out)`` sets out = K^-1 load (for a blade, the solves in deformation
coordinates of symblade.fem.deformation, which keep fine meshes accurate; band_solver gives one
from a band Cholesky factor for any other system).  Each basis vector keeps a = K^-1 p beside
(p, z), so inner products cost no extra solves.  The step loop runs in Python around compiled
kernels, one call per solve with K.

Lanczos on a skew-adjoint operator has no diagonal coefficients:
``C Q_m = Q_m T_m + beta_m q_{m+1} e_m^T`` with T_m tridiagonal, zero diagonal,
``T[j+1, j] = beta_j = -T[j, j+1]``.  ``i T_m = D J_m D^H`` with ``D = diag(i^j)`` and J_m the real
symmetric tridiagonal matrix of off-diagonal beta, so the Ritz values 1/omega are eigenvalues of
J_m, its eigenvectors s give the Ritz vectors ``Q_m D s``, and ``beta_m |s_m|`` is the residual
norm of each pair.  The vectors are reorthogonalised in full (classical Gram-Schmidt, repeated
while it cancels), so the basis stays orthonormal to rounding and no spurious copies appear.
"""
from __future__ import annotations

from functools import partial

import numpy as np
import scipy.linalg as sla
from scipy.linalg import lapack

from ..kernel_cache import njit
from .banded import solve_factored
from ..errors import NotConverged
from .options import SolverOptions, resolve


def band_solver(band_factor):
    """``solve(load, out)``, out = K^-1 load, from the band factor Uk of K = Uk^T Uk."""
    return partial(solve_factored, band_factor, np.empty(band_factor.shape[0]))


def by_diagonals(upper: np.ndarray) -> np.ndarray:
    """A band matrix's upper band ``upper[i, d]`` (symblade.linalg.banded) stored by diagonals,
    ``diagonals[d, i] = upper[i, d]``: the layout _apply runs through, each diagonal contiguous."""
    return np.ascontiguousarray(upper.T)


@njit(cache=True, nogil=True)
def _apply(mass_diagonals, gyroscopic_diagonals, a, z, w_p, w_z):
    """(w_p, w_z) = (-(G a + Um^T z), Um a), the bands by diagonals (by_diagonals; G skew, from
    its strict upper band): one contiguous pass per diagonal and product, which the compiler
    vectorises (a pass over the rows, scattering into w_p, does not: about twice as slow)."""
    mass_width, n = mass_diagonals.shape
    for i in range(n):
        w_p[i] = 0.0
        w_z[i] = 0.0
    for d in range(mass_width):
        diagonal = mass_diagonals[d]
        for i in range(n - d):
            w_z[i] += diagonal[i] * a[i + d]
        for i in range(n - d):
            w_p[i + d] -= diagonal[i] * z[i]
    for d in range(1, gyroscopic_diagonals.shape[0]):
        diagonal = gyroscopic_diagonals[d]
        for i in range(n - d):
            w_p[i] -= diagonal[i] * a[i + d]
        for i in range(n - d):
            w_p[i + d] += diagonal[i] * a[i]


@njit(cache=True, nogil=True)
def _add_scaled(target, scale, values):
    """target += scale * values, as a loop (array expressions compile several times slower; a
    scale of -1 subtracts exactly)."""
    for i in range(target.size):
        target[i] += scale * values[i]


@njit(cache=True, nogil=True)
def _b_inner(basis_a, basis_z, w_p, w_z, j):
    """<q_k, w> for the rows k < j."""
    inner = basis_a[:j] @ w_p
    _add_scaled(inner, 1.0, basis_z[:j] @ w_z)
    return inner


@njit(cache=True, nogil=True)
def _orthogonalise(basis, locked, w_p, w_z, j):
    """One classical Gram-Schmidt pass of (w_p, w_z) against the rows k <= j of the basis and the
    locked vectors; returns the squared norm of the removed part."""
    basis_p, basis_z, basis_a = basis
    locked_p, locked_z, locked_a = locked
    c = _b_inner(basis_a, basis_z, w_p, w_z, j + 1)
    _add_scaled(w_p, -1.0, basis_p[:j + 1].T @ c)
    _add_scaled(w_z, -1.0, basis_z[:j + 1].T @ c)
    part = c @ c
    if locked_p.shape[0]:
        c = _b_inner(locked_a, locked_z, w_p, w_z, locked_p.shape[0])
        _add_scaled(w_p, -1.0, locked_p.T @ c)
        _add_scaled(w_z, -1.0, locked_z.T @ c)
        part += c @ c
    return part


@njit(cache=True, nogil=True)
def _expand(gyroscopic, mass_factor, basis, beta, w_p, w_z, j):
    """w = C q_j + beta_{j-1} q_{j-1} (its orthogonalisation passes follow, _orthogonalise);
    the bands by diagonals (by_diagonals)."""
    basis_p, basis_z, basis_a = basis
    _apply(mass_factor, gyroscopic, basis_a[j], basis_z[j], w_p, w_z)
    if j > 0:
        _add_scaled(w_p, beta[j - 1], basis_p[j - 1])
        _add_scaled(w_z, beta[j - 1], basis_z[j - 1])


@njit(cache=True, nogil=True)
def _after_solve(basis, beta, w_p, w_z, w_a, j, part, removed, passes):
    """After the solve w_a = K^-1 w_p of an orthogonalisation pass that removed ``part``: if the
    pass cancelled little of w (or was the third), store q_{j+1} and beta_j and return
    (-1, removed) -- or (0, removed) at an invariant subspace; else (1, removed): another pass
    is due."""
    basis_p, basis_z, basis_a = basis
    norm_squared = max(w_a @ w_p + w_z @ w_z, 0.0)
    removed += part
    if not norm_squared > 0.25 * (norm_squared + part) and passes < 3:  # |w| before the pass
        return 1, removed
    norm = np.sqrt(norm_squared)
    applied = np.sqrt(norm_squared + removed)
    if norm <= 1e-13 * applied:  # C q_j lies in the basis: an invariant subspace
        beta[j] = 0.0
        return 0, removed
    beta[j] = norm
    for i in range(w_p.size):
        basis_p[j + 1, i] = w_p[i] / norm
        basis_z[j + 1, i] = w_z[i] / norm
        basis_a[j + 1, i] = w_a[i] / norm
    return -1, removed


@njit(cache=True, nogil=True)
def _candidate(gyroscopic, mass_factor, basis, locked, beta, w_p, w_z, j):
    """w = C q_j + beta_{j-1} q_{j-1} after its first orthogonalisation pass (_expand,
    _orthogonalise); returns the squared norm the pass removed."""
    _expand(gyroscopic, mass_factor, basis, beta, w_p, w_z, j)
    return _orthogonalise(basis, locked, w_p, w_z, j)


@njit(cache=True, nogil=True)
def _advance(gyroscopic, mass_factor, basis, locked, beta, w_p, w_z, w_a, j, part, removed,
             passes, stop):
    """After the solve w_a = K^-1 w_p: _after_solve, then the next pass -- another over w (status
    1) or, with q_{j+1} stored (status -1) and j + 2 < stop, the first over the next candidate
    (_candidate); returns (status, removed, the squared norm the next pass removed)."""
    status, removed = _after_solve(basis, beta, w_p, w_z, w_a, j, part, removed, passes)
    if status > 0:
        part = _orthogonalise(basis, locked, w_p, w_z, j)
    elif status < 0 and j + 2 < stop:
        part = _candidate(gyroscopic, mass_factor, basis, locked, beta, w_p, w_z, j + 1)
    return status, removed, part


def lanczos_steps(solve, gyroscopic, mass_factor, locked, basis, beta, start, stop):
    """Extend the Lanczos basis from ``start`` to ``stop`` vectors.

    ``solve(load, out)``: out = K^-1 load; ``gyroscopic``, ``mass_factor``: G's strict upper
    band and Um's upper band, stored by diagonals (by_diagonals).  basis = (P, Z, A) row
    arrays: vector j is (P[j], Z[j]) with A[j] = K^-1 P[j]; row 0 must hold the normalised start
    vector, orthogonal to ``locked`` (the same triple for converged vectors spanning an
    invariant subspace, kept out of the new Krylov space).  beta[j] couples vectors j and j + 1.  The vectors are
    reorthogonalised in full, the pass repeated while it cancels (DGKS, at most three passes),
    and a = K^-1 p is solved afresh after each pass: updated along with p it would carry the
    rounding of the cancelled parts.  Returns the number of vectors built (less than ``stop`` at
    an invariant subspace)."""
    n = basis[0].shape[1]
    w_p, w_z, w_a = np.empty(n), np.empty(n), np.empty(n)
    if start >= stop:
        return stop
    # two compiled calls per pass (the solve, and _advance: its vector stored and the next
    # pass made): each call from Python costs microseconds of argument handling, as much as a
    # tenth of a step on a 64-element blade
    j = start - 1
    part = _candidate(gyroscopic, mass_factor, basis, locked, beta, w_p, w_z, j)
    removed, passes = 0.0, 1
    while True:
        solve(w_p, w_a)
        status, removed, part = _advance(gyroscopic, mass_factor, basis, locked, beta, w_p, w_z,
                                         w_a, j, part, removed, passes, stop)
        if status > 0:
            passes += 1
        elif status == 0:
            return j + 1
        else:
            j += 1
            if j >= stop - 1:
                return stop
            removed, passes = 0.0, 1


# Separated eigenvalues of the projected problem: relative gaps to their neighbours of at least
# this (LAPACK's dstein orthogonalises its inverse iterates below 1e-3 of the norm) take the
# compiled path of _largest_eigenpairs; closer ones, the SVD.
SEPARATION = 1e-3


@njit(cache=True, nogil=True)
def _twisted_vector(beta, theta, floor, down, up, z):
    """z (unnormalised) from the twisted factorisation of J - theta I (zero diagonal,
    off-diagonal ``beta``): L D L^T from the top (pivots ``down``), U D U^T from the bottom
    (``up``), joined at the row r where the twist gamma_r = down_r + up_r + theta is smallest
    in magnitude, z_r = 1 (Parlett and Dhillon's getvec); returns (gamma_r, |z|^2): then
    (J - theta I) z = gamma_r e_r and the Rayleigh quotient of z is theta + gamma_r / |z|^2."""
    m = beta.size + 1
    down[0] = -theta
    for i in range(1, m):
        if abs(down[i - 1]) < floor:
            down[i - 1] = -floor
        down[i] = -theta - beta[i - 1] * beta[i - 1] / down[i - 1]
    up[m - 1] = -theta
    for i in range(m - 2, -1, -1):
        if abs(up[i + 1]) < floor:
            up[i + 1] = -floor
        up[i] = -theta - beta[i] * beta[i] / up[i + 1]
    twist, twist_gamma = 0, np.inf
    for i in range(m):
        gamma = down[i] + up[i] + theta
        if abs(gamma) < abs(twist_gamma):
            twist, twist_gamma = i, gamma
    z[twist] = 1.0
    for i in range(twist - 1, -1, -1):
        z[i] = -beta[i] / down[i] * z[i + 1]
    for i in range(twist + 1, m):
        z[i] = -beta[i - 1] / up[i] * z[i - 1]
    squared = 0.0
    for i in range(m):
        squared += z[i] * z[i]
    return twist_gamma, squared


@njit(cache=True, nogil=True)
def _separated_pairs(beta, count, values, vectors, first):
    """The ``count`` largest eigenpairs of J (zero diagonal, off-diagonal ``beta``, size
    beta.size + 1), from the ``first`` (0: the largest) on, into ``values`` (descending) and the
    columns of ``vectors``, if they are separated from their neighbours (relative gaps of
    SEPARATION) and their residuals at rounding level; returns whether.  Bisection on the Sturm
    counts (all values at once, so that their independent divisions overlap) isolates each
    value to 1e-4 of the largest, a Rayleigh quotient iteration on the twisted vector
    (_twisted_vector) converges it; O(m) per pair instead of a dense SVD."""
    m = beta.size + 1
    lowest = max(first - 1, 0)  # lanes: the neighbours of the pairs computed too, for the gaps
    wanted = count + 1 - lowest
    largest_beta = 0.0
    for i in range(m - 1):
        largest_beta = max(largest_beta, abs(beta[i]))
    bound = 2.0 * largest_beta * (1.0 + 1e-12) + 1e-300
    floor = 2.2250738585072014e-308 * max(1.0, largest_beta * largest_beta)
    eps = 2.220446049250313e-16
    low, high, middle = np.zeros(wanted), np.full(wanted, bound), np.empty(wanted)
    pivots = np.empty(wanted)
    counts = np.empty(wanted, dtype=np.int64)
    for _ in range(60):
        done = True
        for v in range(wanted):
            middle[v] = 0.5 * (low[v] + high[v])
            if high[v] - low[v] > 1e-4 * (high[0] if lowest == 0 else bound):
                done = False
        if done:
            break
        for v in range(wanted):  # Sturm counts: eigenvalues below middle
            pivot = -middle[v]
            if abs(pivot) < floor:
                pivot = -floor
            pivots[v] = pivot
            counts[v] = 1 if pivot < 0.0 else 0
        for i in range(1, m):
            square = beta[i - 1] * beta[i - 1]
            for v in range(wanted):
                pivot = -middle[v] - square / pivots[v]
                if abs(pivot) < floor:
                    pivot = -floor
                pivots[v] = pivot
                counts[v] += 1 if pivot < 0.0 else 0
        for v in range(wanted):  # lane v: the (m - 1 - lowest - v)-th value, ascending
            if counts[v] > m - 1 - lowest - v:
                high[v] = middle[v]
            else:
                low[v] = middle[v]
    else:
        return False
    top = bound / 2.0  # (the largest beta: within a factor two of the largest value)
    for v in range(wanted - 1):
        if not low[v] > 0.0 or low[v] - high[v + 1] < SEPARATION * top:
            return False
    down, up, z = np.empty(m), np.empty(m), np.empty(m)
    for pair in range(first, count):
        v = pair - lowest
        theta = middle[v]
        for _ in range(12):
            gamma, squared = _twisted_vector(beta, theta, floor, down, up, z)
            step = gamma / squared
            theta += step
            if not low[v] <= theta <= high[v]:
                return False
            if abs(step) <= 2.0 * eps * theta:
                break
        else:
            return False
        gamma, squared = _twisted_vector(beta, theta, floor, down, up, z)
        norm = np.sqrt(squared)
        if not abs(gamma) <= 1e3 * eps * top * norm:  # the residual |J z - theta z|
            return False
        values[pair] = theta
        for i in range(m):
            vectors[i, pair] = z[i] / norm
    return True


def _largest_eigenpairs(beta, count):
    """The ``count`` largest eigenpairs (descending) of the symmetric tridiagonal J with zero
    diagonal and off-diagonal ``beta``: where they are separated, by _separated_pairs (O(m)
    per pair).  Otherwise, as J is bipartite: for even size its eigenpairs are
    (+-sigma, (u, +-v) / sqrt 2) from the singular triplets of the bidiagonal B with
    B[k, k] = beta[2k], B[k, k - 1] = beta[2k - 1] (even rows u, odd rows v), and an SVD of the
    half-size B is cheaper than a tridiagonal eigen-solver."""
    m = beta.size + 1
    if count < m:
        values, vectors = np.empty(count), np.empty((m, count))
        if _separated_pairs(np.ascontiguousarray(beta, dtype=float), count, values, vectors, 0):
            return values, vectors
    if m % 2:  # odd size (an invariant subspace): the general tridiagonal solver
        values, vectors = sla.eigh_tridiagonal(np.zeros(m), beta)
        return values[::-1][:count], vectors[:, ::-1][:, :count]
    bidiagonal = np.diag(beta[0::2]) + np.diag(beta[1::2], -1)
    u, sigma, vt = np.linalg.svd(bidiagonal)
    vectors = np.empty((m, count))
    vectors[0::2] = u[:, :count] / np.sqrt(2.0)
    vectors[1::2] = vt[:count].T / np.sqrt(2.0)
    return sigma[:count], vectors


# No run for n_modes wanted modes has converged before about 3 n_modes + 14 vectors (measured
# on the paper's blades and BModes Test01, 1 to 18 modes, 12 to 256 elements: 3.6 to 5 vectors
# per mode), so the first convergence check is there (even); from there the run is checked
# every second vector (CHECK_INTERVAL), each check screened first by the pair that converges
# last (_may_have_converged).
def _first_check(n_modes):
    return 3 * n_modes + 14 - (3 * n_modes + 14) % 2


# Vectors between convergence checks (even: the bipartite J of an even basis, see
# _largest_eigenpairs).  A check screened out costs the bisection and Rayleigh quotient
# iteration of one pair (_separated_pairs; LAPACK's dstebz and dstein where a neighbour is
# close); a full check, every wanted pair (the bidiagonal SVD where values are close).
CHECK_INTERVAL = 2


def _may_have_converged(beta, count, tol):
    """Whether the count-th largest Ritz pair of J (zero diagonal, off-diagonal ``beta[:-1]``,
    the basis' coupling to the next vector ``beta[-1]``) meets the convergence test of
    _krylov_run, by _separated_pairs (where a neighbour is close, LAPACK's bisection dstebz
    and inverse iteration dstein): the highest wanted frequency's pair is the last to converge
    in the runs measured, so a run whose pair fails is not converged and the full check (every
    pair, _largest_eigenpairs) is skipped; when it passes, the full check decides."""
    m = beta.size
    if count < m:
        values, vectors = np.empty(count), np.empty((m, count))
        if _separated_pairs(np.ascontiguousarray(beta[:-1], dtype=float), count, values,
                            vectors, count - 1):
            return abs(beta[-1] * vectors[-1, count - 1]) <= tol * values[count - 1]
    diagonal = np.zeros(m)
    found, values, block, split, info = lapack.dstebz(diagonal, beta[:-1], 3, 0.0, 0.0,
                                                      m - count + 1, m - count + 1, 0.0, "E")
    if info != 0 or found != 1 or not values[0] > 0.0:
        return True  # (let the full check decide)
    vector, info = lapack.dstein(diagonal, beta[:-1], values[:1], block, split)
    return info != 0 or abs(beta[-1] * vector[-1, 0]) <= tol * values[0]


def _empty_triple(rows, n):
    return tuple(np.zeros((rows, n)) for _ in range(3))


def _unfilled_triple(rows, n):
    """Basis rows to be filled (lanczos_steps writes each row before any reads it)."""
    return tuple(np.empty((rows, n)) for _ in range(3))


def _krylov_run(operator, locked, n_modes, options, rng, max_steps=None):
    """Largest n_modes Ritz pairs restricted to the complement of ``locked``.

    Runs until all are converged (``max_steps`` None) or for ``max_steps`` steps.  Returns
    (values descending, ritz, converged), ``ritz(part)`` giving the Ritz vectors' part 0, 1 or
    2 (p, z or a) as an (n, n_modes) complex array, each built only when asked for."""
    solve, tol = operator[0], options.tol
    n = locked[0].shape[1]
    # capped: a basis of the whole space would not fit in memory on fine meshes
    available = min(2 * n - locked[0].shape[0], options.lanczos_steps(n_modes))
    steps = min(available - available % 2, max_steps or _first_check(n_modes))  # even, see above
    basis = _unfilled_triple(min(available, max_steps or 4 * n_modes + 24) + 1, n)
    beta = np.zeros(available)
    start_p, start_z, start_a = rng.standard_normal(n), rng.standard_normal(n), np.empty(n)
    solve(start_p, start_a)
    if locked[0].shape[0]:
        start = _orthonormalised((start_p[:, None], start_z[:, None], start_a[:, None]), locked)
        for row, part in zip(basis, start):
            row[0] = part[0]
    else:  # one vector and nothing to project off: normalised in the inner product
        scale = 1.0 / np.sqrt(start_a @ start_p + start_z @ start_z)
        for row, part in zip(basis, (start_p, start_z, start_a)):
            np.multiply(part, scale, out=row[0])
    built = 1
    while True:
        if basis[0].shape[0] < steps + 1:
            grow = steps + 1 - basis[0].shape[0]
            basis = tuple(np.vstack([rows, np.empty((grow, n))]) for rows in basis)
        built = lanczos_steps(*operator, locked, basis, beta, built, steps + 1)
        exhausted = built <= steps  # an invariant subspace of dimension ``built``
        m = built if exhausted else steps
        count = min(n_modes, m // 2)
        last = max_steps is not None or exhausted or steps >= available - 2
        if not last and count == n_modes and not _may_have_converged(beta[:m], count, tol):
            steps = min(available - available % 2, steps + CHECK_INTERVAL)
            continue
        values, vectors = _largest_eigenpairs(beta[:m - 1], count)
        residual = np.abs(beta[m - 1] * vectors[-1]) if not exhausted else np.zeros(count)
        converged = count == n_modes and values[-1] > 0 and np.all(residual <= tol * values)
        if converged or last:
            break
        steps = min(available - available % 2, steps + CHECK_INTERVAL)
    # Ritz vectors Q D s with D = diag(i^j): even rows real, odd rows imaginary
    signs = np.where(np.arange(m) % 4 < 2, 1.0, -1.0)[:, None] * vectors

    def ritz(part):
        rows = basis[part]
        out = np.empty((n, count), dtype=complex)  # filled by parts: no complex temporaries
        out.real = rows[0:m:2].T @ signs[0::2]
        out.imag = rows[1:m:2].T @ signs[1::2]
        return out

    return values, ritz, converged


def _orthonormalised(columns, locked):
    """An orthonormal (p, z, a) row triple spanning ``columns`` (a (p, z, a) triple of (n, k)
    real arrays) projected off the rows of ``locked`` (Cholesky QR in the inner product)."""
    p, z, a = (np.array(part, dtype=float) for part in columns)
    for _ in range(2):
        if locked[0].shape[0]:
            c = locked[2] @ p + locked[1] @ z
            p, z, a = p - locked[0].T @ c, z - locked[1].T @ c, a - locked[2].T @ c
        gram = a.T @ p + z.T @ z
        inverse = np.linalg.inv(np.linalg.cholesky(0.5 * (gram + gram.T)).T)  # R^-1, R^T R = gram
        p, z, a = p @ inverse, z @ inverse, a @ inverse
    return tuple(np.ascontiguousarray(part.T) for part in (p, z, a))


def lowest_modes(solve, gyroscopic, mass_factor, n_modes: int,
                 options: SolverOptions | None = None, count_below=None):
    """The n_modes largest 1/omega (descending) with their modes y = K^-1 p (n, n_modes).

    ``solve(load, out)``: out = K^-1 load (see band_solver).  Converged when every wanted pair's
    residual ``beta_m |s_m|`` is at most ``options.tol`` times its Ritz value: the frequency
    error is then of order tol^2 / (relative gap to the next one), the mode's of order tol.  A
    single Krylov sequence finds one vector of a multiple eigenvalue (a section with equal flap
    and lag properties at rest).  ``count_below(omega)``, if given, returns the number of frequencies in
    (0, omega) or None if it cannot tell (symblade.linalg.gyroscopic: Sylvester's inertia); when
    it counts exactly the modes found below (1 + options.count_margin) times the highest (a
    frequency just above the highest merely sends the solver to the probe run), none is missing.
    Otherwise a second, short run in the complement of the converged modes looks for any
    1/omega above the smallest one found, and such modes are converged and merged until none
    is left.  Raises NotConverged (a RuntimeError) if the Krylov space is exhausted first."""
    options = resolve(options)
    tol = options.tol
    operator = (solve, by_diagonals(gyroscopic), by_diagonals(mass_factor))
    rng = np.random.default_rng(20261212)  # deterministic results
    n = mass_factor.shape[0]
    values, ritz_of, converged = _krylov_run(operator, _empty_triple(0, n), n_modes, options, rng)
    if converged and count_below is not None and \
            count_below((1.0 + options.count_margin) / values[-1]) == n_modes:
        return values, ritz_of(2)
    ritz = tuple(ritz_of(part) for part in range(3))
    while converged:
        locked = _orthonormalised(tuple(np.column_stack([part.real, part.imag]) for part in ritz),
                                  _empty_triple(0, n))
        if 2 * n - locked[0].shape[0] < 4:
            return values, ritz[2]
        probe, _, _ = _krylov_run(operator, locked, 1, options, rng,
                                  max_steps=max(options.probe_steps, n_modes))
        if probe[0] <= values[-1] * (1.0 + tol):
            return values, ritz[2]
        extra, extra_ritz_of, converged = _krylov_run(operator, locked, n_modes, options, rng)
        extra_ritz = tuple(extra_ritz_of(part) for part in range(3))
        merged = np.argsort(np.concatenate([values, extra]))[::-1][:n_modes]
        values = np.concatenate([values, extra])[merged]
        ritz = tuple(np.column_stack([old, new])[:, merged] for old, new in zip(ritz, extra_ritz))
    raise NotConverged(f"Lanczos: {n_modes} modes did not converge in "
                       f"{min(2 * n, options.lanczos_steps(n_modes))} steps")

"""Refinement of approximate modes by block Krylov steps and Rayleigh-Ritz (nested iteration).

Given approximate modes of the gyroscopic problem that include every wanted one -- a coarse
mesh's modes carried over to a fine mesh (symblade.fem.prolongation) -- the wanted invariant
subspace is found from a few blocks of the skew-adjoint operator C of symblade.linalg.lanczos,

    V = [X_0, X_1, ...],  X_0 = orth(C U),  X_{j+1} = orth(C X_j against V),

with U the start block: the real and imaginary parts of each start mode's (a, z) = (mu y, Um y).
Applying C before anything else damps the start's error in the high modes (an interpolation's
error lives there) by the ratio of the frequencies.  The projected matrix H = V^T <C V> is skew
(block tridiagonal up to rounding); the Ritz values 1/omega are the eigenvalues of i H, and the
residual of a Ritz pair V s is R s_last, R the part of C X_last outside the basis, whose Gram
matrix gives its norm (the block Arnoldi relation).  One classical Gram-Schmidt pass is enough
for that test; when the basis grows, a second pass makes the new block orthogonal to rounding.
The converged pairs pass the test of symblade.linalg.lanczos, residual <= tol * 1/omega, so both
solvers return the same eigenpairs, the frequencies to about tol^2.

Every operation on the basis is a matrix product of blocks (BLAS 3) and every solve with K takes
a block of right-hand sides (the caller's block solve; for a blade, in deformation coordinates,
symblade.fem.deformation.solve_columns): on fine meshes that is many times cheaper than
single-vector Lanczos, whose full reorthogonalisation streams the whole basis from
memory once per vector.  Nothing here checks that the start has a component in every wanted
mode: the caller gives a start known to (the complete spectrum of a converged coarse mesh, found
with the missing-mode probe of symblade.linalg.lanczos) and compares the result with it.
"""
from __future__ import annotations

import numpy as np
from scipy.linalg import blas

from . import threads
from ..errors import NotConverged
from .banded import add_band_product_columns, upper_product_columns, upper_transposed_product_columns
from .options import SolverOptions, resolve


def _apply(gyroscopic, mass_factor, a, z, overwrite=False):
    """C (p, z) without the solve: (-(G a + Um^T z), Um a) for blocks of columns; with
    ``overwrite`` the new z goes into z's memory (a start block that is used only once)."""
    p_new = np.empty_like(a)
    upper_transposed_product_columns(mass_factor, z, p_new)
    add_band_product_columns(gyroscopic, -1.0, a, p_new)
    p_new *= -1.0
    z_new = z if overwrite else np.empty_like(a)
    upper_product_columns(mass_factor, a, z_new)
    return p_new, z_new


# The products of (n, k) blocks below run on row ranges shared between two threads
# (symblade.linalg.threads; BLAS itself stays on one thread, whose idle workers would spin against
# the compiled kernels).

def _times(part, transform):
    """part @ transform, in place when transform is square (row blocks: no second copy of a
    fine mesh's block)."""
    if transform.shape[0] != transform.shape[1]:
        return part @ transform

    def rows(first, stop):
        for start in range(first, stop, 4096):
            end = min(start + 4096, stop)
            part[start:end] = part[start:end] @ transform

    threads.split(rows, part.shape[0], part.size)
    return part


def _inner(first, second):
    """<first_i, second_j> = a_i^T p_j + z_i^T z_j; first a (p, z, a) block, second (p, z)."""
    def rows(start, stop):
        return first[2][start:stop].T @ second[0][start:stop] + \
            first[1][start:stop].T @ second[1][start:stop]

    return sum(threads.split(rows, first[1].shape[0], first[1].size))


def _orthonormalise(block, gram, floor, solve_stiffness):
    """(X, R): X = (p, z, a) orthonormal in the inner product with block = X R, for a (p, z, a)
    block and its Gram matrix; the block's arrays are overwritten.  Columns whose norm is below
    ``floor`` are dropped (an invariant subspace was reached: they would be rounding noise), and
    so are directions in which the others are dependent to rounding."""
    norms = np.sqrt(np.maximum(np.diag(gram), 0.0))
    kept = np.flatnonzero(norms > floor)
    scale = 1.0 / norms[kept]  # columns of unit norm first: the Gram matrix is then well scaled
    values, vectors = np.linalg.eigh(scale[:, None] * gram[np.ix_(kept, kept)] * scale[None, :])
    independent = values > 1e-14 * values[-1]
    values, vectors = values[independent], vectors[:, independent]
    transform = np.zeros((gram.shape[0], values.size))  # zero rows for the dropped columns
    transform[kept] = scale[:, None] * vectors / np.sqrt(values)
    coupling = np.zeros((values.size, gram.shape[0]))
    coupling[:, kept] = (np.sqrt(values)[:, None] * vectors.T) / scale[None, :]
    x = tuple(_times(part, transform) for part in block)  # block is overwritten
    if values[0] < 1e-4 * values[-1]:
        # ill-conditioned: the combination cancelled; a = K^-1 p afresh (combined along with p
        # it carries that rounding, amplified by K^-1 on a fine mesh), then a Cholesky QR pass
        x = (x[0], x[1], solve_stiffness(np.ascontiguousarray(x[0])))
        check = _inner(x, x[:2])
        upper = np.linalg.cholesky(0.5 * (check + check.T)).T
        inverse = np.linalg.inv(upper)
        x = tuple(_times(part, inverse) for part in x)
        coupling = upper @ coupling
    return x, coupling


def _project_out(blocks, p, z, a=None):
    """One classical Gram-Schmidt pass: removes from (p, z) -- and a, if given -- in place their
    components along the orthonormal ``blocks``; returns the coefficients, one matrix per block."""
    coefficients = [_inner(block, (p, z)) for block in blocks]
    for block, c in zip(blocks, coefficients):
        for part, basis in zip((p, z) if a is None else (p, z, a), block):
            _subtract_product(part, basis, c)
    return coefficients


def _subtract_product(target, basis, coefficients):
    """target -= basis @ coefficients in place; for C-ordered arrays by BLAS dgemm with beta=1,
    without a temporary of the size of the basis."""
    if not (target.flags.c_contiguous and basis.flags.c_contiguous):
        target -= basis @ coefficients  # dgemm would work on a copy of target
        return

    def rows(start, stop):
        blas.dgemm(-1.0, coefficients.T, basis[start:stop].T, beta=1.0, c=target[start:stop].T,
                   overwrite_c=True)

    threads.split(rows, target.shape[0], target.size)


def refine_modes(solve_stiffness, gyroscopic, mass_factor, start_block, n_modes: int,
                 options: SolverOptions | None = None):
    """The n_modes largest 1/omega (descending) and their modes y ~ a (n, n_modes) complex.

    ``solve_stiffness(p)``: K^-1 p for a block of columns (n, k); ``gyroscopic``: G's upper band
    (skew); ``mass_factor``: band Cholesky factor Um, M = Um^T Um; ``start_block()``: returns the
    start block U as real (a, z), each (n, k) with k >= 2 n_modes (see the module docstring) --
    a callable, so that its memory is released once C has been applied to it.  Raises
    NotConverged if ``options.max_blocks`` blocks of C (fewer if the basis would take more than
    ``options.basis_memory``, at least 2) do not converge every wanted pair to residual
    <= tol / omega, or as soon as the rate at which the residuals fall says they will not.
    Memory: about 3 (max_blocks + 2) k vectors of length n."""
    options = resolve(options)
    tol = options.tol

    def image_of(a, z, overwrite=False):
        """(p, z) of C applied to a block given by its a and z."""
        return _apply(gyroscopic, mass_factor, np.ascontiguousarray(a), np.ascontiguousarray(z),
                      overwrite)

    p, z = image_of(*start_block(), overwrite=True)
    if p.shape[1] < 2 * n_modes:
        raise ValueError(f"start block of {p.shape[1]} columns for {n_modes} modes: need >= 2 "
                         "per mode")
    max_blocks = min(options.max_blocks, max(2, options.basis_memory // (3 * p.nbytes)))
    blocks = [_first_block(p, z, solve_stiffness)]
    del p, z
    couplings = {}  # (i, j): X_i^T <C X_j>, the blocks of the projected matrix H
    worst = None  # the largest residual / value after the previous block
    while True:
        last = len(blocks) - 1
        p, z = image_of(blocks[-1][2], blocks[-1][1])
        for i, c in enumerate(_project_out(blocks, p, z)):
            couplings[i, last] = c
        # the part of C X_last outside the basis: its Gram matrix gives the residual norms, so
        # one pass is enough for the convergence test; a afresh (see _orthonormalise)
        a = solve_stiffness(p)
        gram = _inner((p, z, a), (p, z))
        offsets = np.cumsum([0] + [block[0].shape[1] for block in blocks])
        values, vectors = _ritz_pairs(couplings, offsets, n_modes)
        ends = vectors[offsets[last]:]  # ||C V s - mu V s|| = ||residual block s_last||
        residual = np.sqrt(np.maximum(np.einsum("ij,ij->j", ends.conj(),
                                                0.5 * (gram + gram.T) @ ends).real, 0.0))
        if values.size == n_modes and values[-1] > 0 and np.all(residual <= tol * values):
            n = p.shape[0]
            del p, z, a  # the modes need only the basis' a parts: fine meshes' memory
            parts = [block[2] for block in blocks]
            blocks.clear()
            return values, _ritz_vectors(parts, offsets, vectors, n)
        previous, worst = worst, np.max(residual / np.abs(values))
        left = max_blocks - len(blocks)
        # the residuals fall about geometrically from block to block
        hopeless = previous is not None and worst * min(worst / previous, 1.0) ** left > tol
        if left == 0 or hopeless:
            raise NotConverged(f"block Krylov refinement: {n_modes} modes not converged in "
                               f"{len(blocks)} blocks (largest residual / value {worst:.2e}, "
                               f"tolerance {tol:.1e}, at most {max_blocks} blocks)")
        _next_block(blocks, couplings, (p, z, a), 1e-12 * values[0], solve_stiffness)
        del p, z, a


def _first_block(p, z, solve_stiffness):
    """X_0 = orth(C U) from the (p, z) of C U (overwritten)."""
    image = (p, z, solve_stiffness(p))
    gram = _inner(image, image[:2])
    first, _ = _orthonormalise(image, gram, 1e-12 * np.sqrt(np.max(np.diag(gram))),
                               solve_stiffness)
    return first


def _ritz_pairs(couplings, offsets, n_modes):
    """The n_modes largest eigenvalues (descending) of i H and their eigenvectors, H the skew
    projected matrix assembled from its blocks."""
    h = np.zeros((offsets[-1], offsets[-1]))
    for (i, j), c in couplings.items():
        h[offsets[i]:offsets[i + 1], offsets[j]:offsets[j + 1]] = c
    h = 0.5 * (h - h.T)  # skew up to rounding; the subdiagonal blocks are the R_j
    values, vectors = np.linalg.eigh(1j * h)
    order = np.argsort(values)[::-1][:n_modes]
    return values[order], vectors[:, order]


def _ritz_vectors(parts, offsets, vectors, n):
    """The modes a = V_a s (n, n_modes) complex from the a parts of the basis' blocks, by real
    products: no complex copy of a."""
    ritz = np.zeros((n, vectors.shape[1]), dtype=complex)
    for part, start in zip(parts, offsets):
        coefficients = vectors[start:start + part.shape[1]]
        ritz.real += part @ coefficients.real
        ritz.imag += part @ coefficients.imag
    return ritz


def _next_block(blocks, couplings, image, floor, solve_stiffness):
    """Appends X_{last+1} to ``blocks``: the part ``image`` = (p, z, a) of C X_last outside the
    basis made orthonormal (its arrays are overwritten); the second pass's coefficients are
    added to ``couplings``, and R = couplings[last + 1, last] set."""
    last = len(blocks) - 1
    # the second pass makes the new block orthogonal to rounding; what it removes is tiny, so a
    # follows along without another solve
    for i, c in enumerate(_project_out(blocks, *image)):
        couplings[i, last] += c
    gram = _inner(image, image[:2])
    following, coupling = _orthonormalise(image, 0.5 * (gram + gram.T), floor, solve_stiffness)
    if following[0].shape[1] == 0:
        raise NotConverged("block Krylov refinement: the Krylov space is exhausted")
    couplings[last + 1, last] = coupling
    blocks.append(following)

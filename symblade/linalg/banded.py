"""Band storage for the blade's matrices, with compiled kernels (Numba) for the solver's hot path.

A symmetric or skew-symmetric matrix of half-bandwidth b is kept as its upper band,
``upper[i, d] = A[i, i + d]`` for d = 0..b (rows past the end padded with zeros): rows are
contiguous, so the Cholesky factorisation, the triangular solves and the products below walk
memory in order and cost O(n b) (O(n b^2) for the factorisation), never O(n^2).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import scipy.sparse as sps

from ..kernel_cache import njit
from . import threads



@njit(cache=True, nogil=True)
def cholesky_upper(upper):
    """U with A = U^T U, in the same band layout; (U, i) with i = -1 on success, else the row
    whose pivot is not positive (A is then not positive definite)."""
    n, width = upper.shape
    factor = upper.copy()
    for i in range(n):
        pivot = factor[i, 0]
        if not pivot > 0.0:  # also catches NaN
            return factor, i
        pivot = np.sqrt(pivot)
        factor[i, 0] = pivot
        for d in range(1, width):
            factor[i, d] /= pivot
        for d1 in range(1, min(width, n - i)):
            scaled = factor[i, d1]
            if scaled != 0.0:
                row = factor[i + d1]
                for d2 in range(d1, width):
                    row[d2 - d1] -= scaled * factor[i, d2]
    return factor, -1


@njit(cache=True, nogil=True)
def quadratic_inertia(stiffness, mass, gyroscopic, omega):
    """(negative pivots, smallest |pivot| / largest |diagonal|) of L D L^H = Q for the Hermitian
    Q = K - omega^2 M + i omega G, from the upper bands of K, M (symmetric) and G (skew), without
    pivoting.  By Sylvester's law of inertia the first is the number of negative eigenvalues of
    Q; the second says how reliable that is (a tiny pivot: the count may be off).  O(n b^2);
    the band's real and imaginary parts in two real arrays (a third off complex arithmetic)."""
    n = stiffness.shape[0]
    width = max(stiffness.shape[1], mass.shape[1], gyroscopic.shape[1])
    real, imaginary = np.zeros((n, width)), np.zeros((n, width))
    for i in range(n):
        for d in range(stiffness.shape[1]):
            real[i, d] += stiffness[i, d]
        for d in range(mass.shape[1]):
            real[i, d] -= omega * omega * mass[i, d]
        for d in range(1, gyroscopic.shape[1]):
            imaginary[i, d] += omega * gyroscopic[i, d]
    largest = 0.0
    for i in range(n):
        largest = max(largest, abs(real[i, 0]))
    negative, smallest = 0, np.inf
    for i in range(n):
        pivot = real[i, 0]
        if pivot < 0.0:
            negative += 1
        smallest = min(smallest, abs(pivot))
        if not smallest > 0.0:  # also catches NaN
            return negative, 0.0
        last = min(width, n - i)
        for d1 in range(1, last):
            scaled_real = real[i, d1] / pivot  # conj(Q[i, i + d1]) / pivot
            scaled_imaginary = -imaginary[i, d1] / pivot
            if scaled_real != 0.0 or scaled_imaginary != 0.0:
                row = i + d1
                for d2 in range(d1, last):
                    value_real, value_imaginary = real[i, d2], imaginary[i, d2]
                    real[row, d2 - d1] -= scaled_real * value_real - \
                        scaled_imaginary * value_imaginary
                    imaginary[row, d2 - d1] -= scaled_real * value_imaginary + \
                        scaled_imaginary * value_real
    return negative, smallest / largest


@njit(cache=True, nogil=True)
def solve_upper(factor, y, out):
    """out = U^-1 y (back substitution)."""
    n, width = factor.shape
    for i in range(n - 1, -1, -1):
        total = y[i]
        for d in range(1, min(width, n - i)):
            total -= factor[i, d] * out[i + d]
        out[i] = total / factor[i, 0]


@njit(cache=True, nogil=True)
def solve_upper_transposed(factor, y, out):
    """out = U^-T y (forward substitution, column-oriented so that rows stay contiguous)."""
    n, width = factor.shape
    for i in range(n):  # out = y (a loop: a slice assignment compiles Numba's shape checks)
        out[i] = y[i]
    for i in range(n):
        value = out[i] / factor[i, 0]
        out[i] = value
        for d in range(1, min(width, n - i)):
            out[i + d] -= factor[i, d] * value


@njit(cache=True, nogil=True)
def solve_factored(factor, work, y, out):
    """out = A^-1 y from the factor U of A = U^T U (``work``: n scratch values)."""
    solve_upper_transposed(factor, y, work)
    solve_upper(factor, work, out)


# All kernels release the GIL (nogil): a coarse mesh's solve runs beside the fine assembly, and
# the block kernels below take a range of output rows, written as gathers (each row sums its own
# band) so that two threads can share the rows without adding into the same one.

@njit(cache=True, nogil=True)
def _upper_product_rows(factor, x, out, first, stop):
    n, width = factor.shape
    k = x.shape[1]
    for i in range(first, stop):
        for j in range(k):
            out[i, j] = 0.0
        for d in range(min(width, n - i)):
            value = factor[i, d]
            for j in range(k):
                out[i, j] += value * x[i + d, j]


@njit(cache=True, nogil=True)
def _upper_transposed_product_rows(factor, x, out, first, stop):
    width = factor.shape[1]
    k = x.shape[1]
    for i in range(first, stop):
        for j in range(k):
            out[i, j] = 0.0
        for d in range(min(width, i + 1)):
            value = factor[i - d, d]
            for j in range(k):
                out[i, j] += value * x[i - d, j]


@njit(cache=True, nogil=True)
def _add_band_product_rows(upper, sign, x, out, first, stop):
    n, width = upper.shape
    k = x.shape[1]
    for i in range(first, stop):
        value = upper[i, 0]
        for j in range(k):
            out[i, j] += value * x[i, j]
        for d in range(1, min(width, n - i)):
            value = upper[i, d]
            for j in range(k):
                out[i, j] += value * x[i + d, j]
        for d in range(1, min(width, i + 1)):
            value = sign * upper[i - d, d]
            for j in range(k):
                out[i, j] += value * x[i - d, j]


def upper_product_columns(factor, x, out):
    """out = U x for a block of columns x (n, k), C order (the inner loops run along k)."""
    threads.split(_upper_product_rows, x.shape[0], x.size, factor, x, out)


def upper_transposed_product_columns(factor, x, out):
    """out = U^T x for a block of columns x (n, k), C order."""
    threads.split(_upper_transposed_product_rows, x.shape[0], x.size, factor, x, out)


def add_band_product_columns(upper, sign, x, out):
    """out += A x for a block of columns x (n, k), C order; A by its upper band, sign = +1
    symmetric, -1 skew (the diagonal of a skew matrix is zero)."""
    threads.split(_add_band_product_rows, x.shape[0], x.size, upper, sign, x, out)


@njit(cache=True, nogil=True)
def scatter_elements(element, dof_map, sign, out):
    """Add the upper part of element matrices (n_elements, n, n) into the band ``out``; global
    indices ``dof_map`` (n_elements, n), -1 for a clamped DOF; sign as in
    add_band_product_columns."""
    n_elements, size = dof_map.shape
    for e in range(n_elements):
        for a in range(size):
            row = dof_map[e, a]
            if row < 0:
                continue
            for b in range(size):
                column = dof_map[e, b]
                if column > row or (column == row and sign > 0):
                    out[row, column - row] += element[e, a, b]


@njit(cache=True, nogil=True)
def _factor_norms(factor, parts):
    """factor_norms on the real and imaginary parts side by side, ``parts`` (n, 2k)."""
    n, width = factor.shape
    columns = parts.shape[1]
    squares, peaks = np.zeros(columns // 2), np.zeros(columns // 2)
    largest = np.zeros(columns // 2, dtype=np.int64)
    row = np.empty(columns)
    for i in range(n):
        for j in range(columns):
            row[j] = 0.0
        for d in range(min(width, n - i)):
            value = factor[i, d]
            for j in range(columns):
                row[j] += value * parts[i + d, j]
        for j in range(columns // 2):
            squares[j] += row[2 * j] * row[2 * j] + row[2 * j + 1] * row[2 * j + 1]
            real, imaginary = parts[i, 2 * j], parts[i, 2 * j + 1]
            magnitude = real * real + imaginary * imaginary
            if magnitude > peaks[j]:
                peaks[j], largest[j] = magnitude, i
    return np.sqrt(squares), largest


def factor_norms(factor, vectors) -> tuple:
    """(|U q| = sqrt(q^H A q), the row of q's largest |component|) of every complex column q of
    ``vectors`` (n, k) for the upper band U of a factor A = U^T U: half the products of A's
    symmetric band, on the real and imaginary parts side by side (a real kernel, which the
    compiler vectorises)."""
    parts = np.ascontiguousarray(vectors, dtype=complex).view(np.float64)
    return _factor_norms(factor, parts)


@njit(cache=True, nogil=True)
def block_energies(upper, components, n_components, vectors):
    """(n_modes, n_components): Re q^H A q restricted to the diagonal blocks of each component,
    for complex mode columns ``vectors`` (n, n_modes) and a symmetric band matrix A."""
    n, width = upper.shape
    energies = np.zeros((vectors.shape[1], n_components))
    for i in range(n):
        ci = components[i]
        for d in range(min(width, n - i)):
            j = i + d
            if components[j] != ci or upper[i, d] == 0.0:
                continue
            factor = upper[i, d] if d == 0 else 2.0 * upper[i, d]
            for m in range(vectors.shape[1]):
                energies[m, ci] += factor * (vectors[i, m].conjugate() * vectors[j, m]).real
    return energies


@dataclass(frozen=True)
class BandMatrix:
    """A symmetric (``skew=False``) or skew-symmetric real band matrix, by its upper band."""

    upper: np.ndarray
    skew: bool = False

    @property
    def shape(self) -> tuple:
        return (self.upper.shape[0],) * 2

    @property
    def bandwidth(self) -> int:
        return self.upper.shape[1] - 1

    @property
    def sign(self) -> float:
        return -1.0 if self.skew else 1.0

    @cached_property
    def cholesky(self) -> tuple:
        """cholesky_upper(upper): (U, -1), or (partial U, row) where the matrix is not positive
        definite; computed once per matrix (its band must not change afterwards)."""
        return cholesky_upper(self.upper)

    def __matmul__(self, x):
        x = np.asarray(x)
        columns = x.reshape(x.shape[0], -1)
        if np.iscomplexobj(columns):  # a real matrix: the real and imaginary parts interleaved
            real_view = np.ascontiguousarray(columns, dtype=complex).view(float)
            return (self @ real_view).view(complex).reshape(x.shape)
        out = np.zeros(columns.shape)
        add_band_product_columns(self.upper, self.sign, np.ascontiguousarray(columns, dtype=float),
                                 out)
        return out.reshape(x.shape)

    def __mul__(self, factor: float) -> "BandMatrix":
        return BandMatrix(self.upper * factor, self.skew)

    __rmul__ = __mul__

    def to_sparse(self) -> sps.csr_matrix:
        n, width = self.upper.shape
        # upper[i, d] = A[i, i + d]; the strict part mirrored (times sign) below the diagonal
        rows = np.broadcast_to(np.arange(n)[:, None], (n, width))
        columns = rows + np.arange(width)[None, :]
        kept = (columns < n) & (self.upper != 0.0)
        rows, columns, values = rows[kept], columns[kept], self.upper[kept]
        strict = rows != columns
        return sps.csr_matrix((np.concatenate([values, self.sign * values[strict]]),
                               (np.concatenate([rows, columns[strict]]),
                                np.concatenate([columns, rows[strict]]))), shape=(n, n))

    def toarray(self) -> np.ndarray:
        return self.to_sparse().toarray()

    @classmethod
    def from_matrix(cls, matrix, skew: bool | None = None) -> "BandMatrix":
        """The band of a scipy.sparse or dense matrix; symmetric or skew, as detected if None."""
        coo = sps.coo_matrix(matrix)
        if skew is None:
            skew = bool(coo.nnz) and abs(coo + coo.T).max() <= 1e-14 * abs(coo).max() and \
                not np.any(coo.diagonal())
        offsets = coo.col - coo.row
        keep = offsets >= (1 if skew else 0)
        width = int(offsets[keep].max()) + 1 if keep.any() else 1
        n = matrix.shape[0]
        upper = np.zeros((n, width))
        np.add.at(upper, (coo.row[keep], offsets[keep]), coo.data[keep])
        return cls(upper, bool(skew))

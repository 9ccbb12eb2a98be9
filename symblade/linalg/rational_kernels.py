"""Compiled kernels of the rational eigenproblem T(lambda) q = 0 (knows nothing of blades):
T's band values at one lambda and sparse products with complex columns, without scipy.sparse's
Python overhead on a solve's many small calls.

    T(lambda) = lambda^2 M + lambda D + K + H diag(phi(lambda)) (A_g + lambda A_r),
    phi_p(lambda) = lag sum_k A_k lambda / (lambda + beta_k S_p),

(symblade.analysis.aeroelastic, (R1)): M, D, K by their entries on the band, the wake term by
the entries H[i, p] A_g[p, j] and H[i, p] A_r[p, j] of each point p.
"""
from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True, nogil=True)
def rational_band(value, lag, jones, rates, positions, mass, velocity, stiffness,
                  wake_positions, wake_points, wake_angles, wake_angle_rates, out):
    """out (flat, complex) = T(value)'s entries: lambda^2 M + lambda D + K at
    ``positions`` (each once), and phi_p(lambda) (H A_g + lambda H A_r)_p at ``wake_positions``
    (``wake_points`` their points p, duplicates summed); ``jones`` (A_1, beta_1, A_2, beta_2),
    ``rates`` the points' S_p, ``lag`` the factor of phi."""
    square = value * value
    out[:] = 0.0
    for e in range(positions.size):
        out[positions[e]] += square * mass[e] + value * velocity[e] + stiffness[e]
    a1, b1, a2, b2 = jones[0], jones[1], jones[2], jones[3]
    phi = np.empty(rates.size, dtype=np.complex128)
    for p in range(rates.size):
        phi[p] = lag * (a1 * value / (value + b1 * rates[p]) + a2 * value / (value + b2 * rates[p]))
    for e in range(wake_positions.size):
        out[wake_positions[e]] += phi[wake_points[e]] * (wake_angles[e]
                                                        + value * wake_angle_rates[e])


@numba.njit(cache=True, nogil=True)
def csr_columns_product(indptr, indices, data, x, out):
    """out = A x for the real CSR matrix A (``indptr``, ``indices``, ``data``) and a real
    (columns, m) ``x`` (a complex block's real view: its real and imaginary parts side by
    side), row by row."""
    rows, m = out.shape
    for i in range(rows):
        row = out[i]
        for k in range(m):
            row[k] = 0.0
        for entry in range(indptr[i], indptr[i + 1]):
            a, source = data[entry], x[indices[entry]]
            for k in range(m):
                row[k] += a * source[k]


class RealRows:
    """A real scipy.sparse matrix kept as CSR arrays, ``@`` complex (or real) vectors and
    blocks of columns by ``csr_columns_product``."""

    def __init__(self, matrix):
        matrix = matrix.tocsr(copy=True)
        matrix.sum_duplicates()
        self.indptr = matrix.indptr.astype(np.int64)
        self.indices = matrix.indices.astype(np.int64)
        self.data = np.ascontiguousarray(matrix.data, dtype=float)
        self.shape = matrix.shape

    def __matmul__(self, x):
        x = np.asarray(x)
        single = x.ndim == 1
        block = np.ascontiguousarray(x.reshape(x.shape[0], -1), dtype=complex)
        out = np.empty((self.shape[0], block.shape[1]), dtype=complex)
        csr_columns_product(self.indptr, self.indices, self.data, block.view(float),
                            out.view(float))
        return out[:, 0] if single else out

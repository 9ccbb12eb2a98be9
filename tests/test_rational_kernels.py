"""The rational eigenproblem's compiled band values and products (symblade.linalg.rational_kernels,
RationalProblem.band and .evaluate) against T(lambda) of (R1) written out densely in the test:
lambda^2 M + lambda D + K + H diag(phi(lambda)) (A_g + lambda A_r), phi_p = sum_k A_k lambda /
(lambda + beta_k S_p), on the coordinates scaled by diag(K)^-1/2, with explicit zeros in the
matrices (a band stored by diagonals holds them) that must not widen T's band."""
import numpy as np
import pytest
import scipy.sparse as sps

from symblade.analysis import aeroelastic
from symblade.fem import aerodynamics
from symblade.linalg import rational_kernels

N, POINTS, BLOCK = 24, 10, 4  # dofs; points, each coupling BLOCK neighbouring dofs


def _band(rng, width, symmetric):
    dense = np.zeros((N, N))
    for offset in range(-width, width + 1):
        dense += np.diag(rng.standard_normal(N - abs(offset)), offset)
    return dense + dense.T if symmetric else dense


@pytest.fixture(scope="module")
def problem():
    rng = np.random.default_rng(3)
    M = _band(rng, 2, True) + 10.0 * np.eye(N)
    D = _band(rng, 2, False)
    K = _band(rng, 3, True) + 40.0 * np.eye(N)
    H, A_g, A_r = np.zeros((N, POINTS)), np.zeros((POINTS, N)), np.zeros((POINTS, N))
    for p in range(POINTS):
        first = 2 * p
        H[first:first + BLOCK, p] = rng.standard_normal(BLOCK)
        A_g[p, first:first + BLOCK] = rng.standard_normal(BLOCK)
        A_r[p, first:first + BLOCK] = rng.standard_normal(BLOCK)
    rates = rng.uniform(5.0, 500.0, POINTS)

    def with_zeros(dense, width):
        # explicit zeros on the diagonals beyond the matrix's band, as a band by diagonals
        # stores them
        offsets = list(range(-width, width + 1))
        return sps.diags([np.diagonal(dense, k) for k in offsets], offsets, format="csr")

    sparse = (with_zeros(M, 6), with_zeros(D, 6), sps.csc_matrix(K))
    # a point's entry of H at a dof it does not reach, stored as an explicit zero
    forces = sps.csr_matrix(H)
    forces = sps.csr_matrix((np.append(forces.data, 0.0), (
        np.append(np.repeat(np.arange(N), np.diff(forces.indptr)), N - 1),
        np.append(forces.indices, 0))), shape=H.shape)
    wake = (forces, sps.csr_matrix(A_g), sps.csr_matrix(A_r), rates)
    return aeroelastic.RationalProblem(*sparse, wake), (M, D, K, H, A_g, A_r, rates)


def _dense_T(dense, value):
    M, D, K, H, A_g, A_r, rates = dense
    (a1, b1), (a2, b2) = aerodynamics.wagner_jones()
    phi = a1 * value / (value + b1 * rates) + a2 * value / (value + b2 * rates)
    T = value**2 * M + value * D + K + H @ np.diag(phi) @ (A_g + value * A_r)
    scaling = 1.0 / np.sqrt(np.abs(np.diag(K)))
    return scaling[:, None] * T * scaling[None, :]


@pytest.mark.parametrize("value", [-3.0 + 40.0j, -0.5 + 2.0j, 10.0 + 0.0j])
def test_the_band_values_are_the_dense_T(problem, value):
    rational, dense = problem
    T = _dense_T(dense, value)
    band = rational.band(value)
    lower, upper = rational.lower, rational.upper
    # the band's widths are T's own, the explicit zeros beyond it left out
    rows, columns = np.nonzero(T)
    assert (lower, upper) == (int(np.max(rows - columns)), int(np.max(columns - rows)))
    unpacked = np.zeros_like(T)
    for j in range(N):
        for i in range(max(0, j - upper), min(N, j + lower + 1)):
            unpacked[i, j] = band[lower + upper + i - j, j]
    assert np.max(np.abs(unpacked - T)) <= 1e-13 * np.max(np.abs(T))
    # the factor reuses a given array and solves with T
    solve = rational.factor(value, storage=np.zeros_like(band, order="F"))
    load = np.random.default_rng(1).standard_normal((N, 2)) + 0j
    assert np.max(np.abs(T @ solve(load.copy()) - load)) <= 1e-11


def test_the_products_are_the_dense_ones(problem):
    rational, dense = problem
    values = np.array([-3.0 + 40.0j, -0.5 + 2.0j])
    q = np.random.default_rng(2).standard_normal((N, 2)) * (1.0 + 0.5j)
    terms, derivative = rational.evaluate(values, q)
    for k, value in enumerate(values):
        T = _dense_T(dense, value)
        assert np.max(np.abs(terms[:, :, k].sum(axis=0) - T @ q[:, k])) <= \
            1e-13 * np.max(np.abs(T)) * np.max(np.abs(q))
        step = 1e-6 * abs(value)  # T' by a central difference of the dense T
        slope = (_dense_T(dense, value + step) - _dense_T(dense, value - step)) / (2 * step)
        assert np.max(np.abs(derivative[:, k] - slope @ q[:, k])) <= \
            1e-7 * np.max(np.abs(slope)) * np.max(np.abs(q))


def test_real_rows_times_complex_columns():
    rng = np.random.default_rng(4)
    matrix = sps.random(30, 20, density=0.2, random_state=5, format="csr")
    rows = rational_kernels.RealRows(matrix)
    block = rng.standard_normal((20, 3)) + 1j * rng.standard_normal((20, 3))
    assert np.allclose(rows @ block, matrix.toarray() @ block, rtol=0, atol=1e-14)
    assert np.allclose(rows @ block[:, 0], matrix.toarray() @ block[:, 0], rtol=0, atol=1e-14)

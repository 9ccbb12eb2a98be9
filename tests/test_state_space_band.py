"""The band pieces of the aeroelastic solve against dense computations written out here: the
non-symmetric stiffness's band LU (symblade.linalg.state_space.band_lu_solver) against
numpy.linalg.solve, the state-space step's fused band product against the two sparse
products, the damped step's paired band load against the dense products and (bit for bit)
the row-wise band products, the compiled Gram-Schmidt step against the classical one written
out with numpy, the Arnoldi process's real-by-complex combination against the complex product, the
wanted Ritz vectors by inverse iteration against numpy's eig, and the aerodynamic matrices' global assembly on the cached mesh pattern against a loop over the
elements' entries."""
import numpy as np
import pytest
import scipy.linalg
import scipy.sparse as sps

import symblade
from symblade.analysis import aeroelastic
from symblade.errors import NotPositiveDefinite
from symblade.fem import aerodynamics
from symblade.fem.assembly import element_dof_map
from symblade.fem.blade import PRINCETON
from symblade.linalg import state_space
from symblade.linalg.banded import BandMatrix


def _band(n, lower, upper, rng, scales=None):
    """A random non-symmetric band matrix, diagonally dominant, rows and columns scaled."""
    diagonals = [rng.standard_normal(n - abs(d)) for d in range(-lower, upper + 1)]
    matrix = sps.diags(diagonals, list(range(-lower, upper + 1)), shape=(n, n)).toarray()
    matrix += np.diag(2.0 * np.abs(matrix).sum(axis=1))
    if scales is not None:
        matrix = scales[:, None] * matrix * scales[None, :]
    return matrix


def _checked_vector_solve(solver, dense, load):
    """The solver's one-vector solve, asserted within 1e-12 of numpy's dense solve."""
    out = np.empty(load.size)
    solver.vector(load, out)
    expected = np.linalg.solve(dense, load)
    assert np.linalg.norm(out - expected) <= 1e-12 * np.linalg.norm(expected)
    return out


@pytest.mark.parametrize("lower, upper", [(1, 1), (15, 14), (3, 0)])
def test_the_band_lu_solves_a_badly_scaled_non_symmetric_system(lower, upper):
    # displacement- and rotation-like unknowns six orders of magnitude apart, as on a fine mesh
    n, rng = 160, np.random.default_rng(lower + 7 * upper)
    scales = np.where(np.arange(n) % 2 == 0, 1e3, 1e-3)
    dense = _band(n, lower, upper, rng, scales)
    solver = state_space.band_lu_solver(sps.csr_matrix(dense), lower, upper)
    load = rng.standard_normal(n)
    out = _checked_vector_solve(solver, dense, load)
    loads = rng.standard_normal((n, 3))
    outs = np.empty((n, 3))
    solver.columns(loads, outs)
    assert np.abs(outs - np.linalg.solve(dense, loads)).max() <= \
        1e-12 * np.abs(np.linalg.solve(dense, loads)).max()


@pytest.mark.parametrize("lower, upper", [(1, 1), (15, 14), (3, 0)])
def test_the_band_lu_interchanges_rows_where_a_pivot_is_small(lower, upper):
    # a diagonally dominant band matrix with the rows of every third pair swapped: its
    # diagonal then holds off-diagonal entries, smaller than those below them, so partial
    # pivoting interchanges the rows back (one more sub- and super-diagonal)
    n, rng = 160, np.random.default_rng(3 + lower + 7 * upper)
    dense = _band(n, lower, upper, rng)
    swapped = np.arange(0, n - 1, 3)
    dense[np.concatenate([swapped, swapped + 1])] = dense[np.concatenate([swapped + 1, swapped])]
    solver = state_space.band_lu_solver(sps.csr_matrix(dense), lower + 1, upper + 1)
    load = rng.standard_normal(n)
    out = _checked_vector_solve(solver, dense, load)
    # the compiled one-vector solve is LAPACK's dgbtrs (``columns``) on the same factor
    columns = np.empty((n, 1))
    solver.columns(load[:, None], columns)
    assert np.abs(out - columns[:, 0]).max() <= 1e-13 * np.abs(columns).max()


def test_the_general_solver_takes_the_band_lu_where_the_band_is_narrow_and_sparse_lu_else():
    rng = np.random.default_rng(2)
    narrow = sps.csc_matrix(_band(200, 2, 3, rng))
    wide = sps.csc_matrix(_band(40, 12, 12, rng))  # its band storage near the dense matrix
    for matrix in (narrow, wide):
        solver, kind = state_space.general_stiffness_solver(matrix)
        assert kind == "lu"
        load, out = rng.standard_normal(matrix.shape[0]), np.empty(matrix.shape[0])
        solver.vector(load, out)
        expected = np.linalg.solve(matrix.toarray(), load)
        assert np.linalg.norm(out - expected) <= 1e-12 * np.linalg.norm(expected)
    assert state_space._band_worthwhile(200, 2, 3)
    assert not state_space._band_worthwhile(40, 12, 12)


def test_a_singular_band_stiffness_is_refused_by_name():
    dense = _band(30, 2, 2, np.random.default_rng(4))
    dense[:, 7] = 0.0  # a column of zeros: exactly singular
    with pytest.raises(NotPositiveDefinite, match="singular"):
        state_space.band_lu_solver(sps.csr_matrix(dense), 2, 2)


def test_the_fused_band_product_is_the_two_products():
    rng = np.random.default_rng(5)
    n = 90
    M = sps.csr_matrix(_band(n, 4, 4, rng))
    D = sps.csr_matrix(_band(n, 6, 2, rng))  # another band: the load takes the wider one
    load = state_space._fused_load(M, D)
    x, out = rng.standard_normal(2 * n), np.empty(n)
    load(x, out)
    expected = M.toarray() @ x[n:] + D.toarray() @ x[:n]
    assert np.abs(out - expected).max() <= 1e-13 * np.abs(expected).max()
    # an operand without a band (a function of a vector): the solver's own products
    assert state_space._fused_load(M, aeroelastic._Operator(lambda v: D @ v, n)) is None


class _BandPlusRest:
    """A velocity operator with a band part and a full remainder (as a damped blade's)."""

    def __init__(self, band, rest):
        self.band_part, self.rest = band, rest

    def remainder(self, x):
        return self.rest @ x


def test_the_paired_band_load_is_the_products_summed_in_the_same_order():
    rng = np.random.default_rng(7)
    n = 80
    symmetric = _band(n, 5, 5, rng)
    M = BandMatrix(np.array([np.r_[np.diag(symmetric, d), np.zeros(d)] for d in range(6)]).T)
    skew = np.triu(rng.standard_normal((n, n)), 1) * (np.abs(np.subtract.outer(
        np.arange(n), np.arange(n))) <= 3)
    G = BandMatrix(np.array([np.r_[np.diag(skew, d), np.zeros(d)] for d in range(4)]).T,
                   skew=True)
    band = state_space.BandOperator([G, M])
    rest = rng.standard_normal((n, n))
    x, out = rng.standard_normal(2 * n), np.empty(n)
    state_space._paired_load(M, _BandPlusRest(band, rest))(x, out)
    dense_mass = np.triu(symmetric, 0) * (np.subtract.outer(np.arange(n), np.arange(n)) >= -5)
    dense_mass = dense_mass + np.triu(dense_mass, 1).T
    expected = dense_mass @ x[n:] + (skew - skew.T + dense_mass + rest) @ x[:n]
    assert np.abs(out - expected).max() <= 1e-13 * np.abs(expected).max()
    # the same sums as the row-wise band products: M @ x2 + (D_band @ x1 + rest x1), bit for bit
    rows = state_space.BandOperator([M]) @ x[n:] + (band @ x[:n] + rest @ x[:n])
    assert np.array_equal(out, rows)
    # an all-band D (no remainder) and a D without a band part
    band_only = _BandPlusRest(band, None)
    band_only.remainder = lambda v: None
    state_space._paired_load(M, band_only)(x, out)
    assert np.array_equal(out, state_space.BandOperator([M]) @ x[n:] + band @ x[:n])
    assert state_space._paired_load(M, aeroelastic._Operator(lambda v: v, n)) is None


def test_the_compiled_gram_schmidt_step_is_the_classical_one_written_out():
    rng = np.random.default_rng(8)
    size, steps = 60, 12
    basis, _ = np.linalg.qr(rng.standard_normal((size, steps)))
    basis = np.ascontiguousarray(basis.T)
    for j, w in ((0, rng.standard_normal(size)), (steps - 1, rng.standard_normal(size)),
                 (steps - 1, basis[:steps].T @ rng.standard_normal(steps)
                  + 1e-6 * rng.standard_normal(size))):  # the last cancels: a second pass
        hessenberg = np.zeros((steps + 1, steps))
        expected_w, expected_column = w.copy(), np.zeros(j + 1)
        norm = np.linalg.norm(expected_w)
        for _ in range(2):
            coefficients = basis[:j + 1] @ expected_w
            expected_w -= coefficients @ basis[:j + 1]
            expected_column += coefficients
            norm, previous = np.linalg.norm(expected_w), norm
            if norm > 0.7071 * previous:
                break
        w = w.copy()
        assert state_space.orthogonalised(basis, j, w, hessenberg) == norm
        assert np.array_equal(w, expected_w)
        assert np.array_equal(hessenberg[:j + 1, j], expected_column)
        assert np.abs(basis[:j + 1] @ w).max() <= 1e-13 * np.linalg.norm(w)


def test_the_ritz_vectors_combination_is_the_complex_product():
    rng = np.random.default_rng(6)
    rows = rng.standard_normal((12, 50))
    coefficients = rng.standard_normal((12, 5)) + 1j * rng.standard_normal((12, 5))
    for y in (coefficients, coefficients[:, 3]):
        expected = rows.T.astype(complex) @ y
        assert np.abs(state_space._combination(rows, y) - expected).max() <= \
            1e-14 * np.abs(expected).max()


def test_the_wanted_ritz_vectors_by_inverse_iteration_are_eigs_vectors():
    """A real Hessenberg matrix with conjugate pairs and real eigenvalues, and one whose first
    columns ask for row interchanges (small diagonal): each wanted vector y is eig's up to its
    phase, H y = theta y to rounding, and the Ritz values are eig's bit for bit."""
    rng = np.random.default_rng(4)
    for diagonal in (1.0, 1e-3):
        hessenberg = np.triu(rng.standard_normal((40, 40)), -1)
        hessenberg[np.diag_indices(40)] *= diagonal
        theta, best, y = state_space.ritz_pairs(hessenberg, 12)
        reference, vectors = np.linalg.eig(hessenberg)
        assert np.array_equal(theta, reference)
        assert np.any(theta[best].imag != 0.0) and np.any(theta[best].imag == 0.0)
        expected = vectors[:, best]
        phase = np.sum(expected.conj() * y, axis=0)
        assert np.allclose(np.abs(phase), 1.0, rtol=0, atol=1e-10)
        assert np.abs(y - expected * phase).max() < 1e-10
        assert np.abs(hessenberg @ y - y * theta[best]).max() < \
            100 * np.finfo(float).eps * np.linalg.norm(hessenberg)
        pairs = np.flatnonzero(theta[best][1:] == theta[best][:-1].conj()) + 1
        assert pairs.size and np.array_equal(y[:, pairs], y[:, pairs - 1].conj())


def test_the_ritz_vectors_of_a_real_spectrum_by_inverse_iteration():
    rng = np.random.default_rng(7)
    off = rng.standard_normal(29)
    hessenberg = np.diag(rng.standard_normal(30)) + np.diag(off, 1) + np.diag(off, -1)
    theta, best, y = state_space.ritz_pairs(hessenberg, 8)
    assert theta.dtype == float and np.array_equal(theta, np.linalg.eigvals(hessenberg))
    assert np.abs(hessenberg @ y - y * theta[best]).max() < \
        100 * np.finfo(float).eps * np.linalg.norm(hessenberg)


def test_the_ritz_pairs_of_a_large_hessenberg_matrix_are_eigs_to_rounding():
    """Past some 150 rows eigvals and eig part ways in the last bits; the wanted pairs of a
    200-row Hessenberg matrix with conjugate pairs and real eigenvalues (orthogonally similar
    to a block diagonal one: its eigenvalues well conditioned) are eig's to rounding."""
    rng = np.random.default_rng(11)
    size = 200
    block = np.zeros((size, size))
    for start in range(0, 120, 2):
        real, imaginary = rng.uniform(0.5, 3.0), rng.uniform(0.1, 2.0)
        block[start:start + 2, start:start + 2] = [[real, imaginary], [-imaginary, real]]
    block[120:, 120:] = np.diag(rng.uniform(-3.0, 3.0, size - 120))
    rotation = np.linalg.qr(rng.standard_normal((size, size)))[0]
    hessenberg = scipy.linalg.hessenberg(rotation @ block @ rotation.T)
    theta, best, y = state_space.ritz_pairs(hessenberg, 40)
    reference = np.linalg.eig(hessenberg)[0]
    assert np.abs(np.sort_complex(theta) - np.sort_complex(reference)).max() < \
        1e-12 * np.abs(reference).max()
    assert np.any(theta[best].imag != 0.0) and np.any(theta[best].imag == 0.0)
    assert np.abs(hessenberg @ y - y * theta[best]).max() < \
        100 * np.finfo(float).eps * np.linalg.norm(hessenberg)


def test_ritz_vectors_left_unconverged_by_inverse_iteration_are_taken_from_eig(monkeypatch):
    rng = np.random.default_rng(5)
    hessenberg = np.triu(rng.standard_normal((20, 20)), -1)
    monkeypatch.setattr(state_space, "hessenberg_eigenvectors",
                        lambda matrix, shifts, vectors: np.nan)
    theta, best, y = state_space.ritz_pairs(hessenberg, 6)
    assert np.array_equal(y, np.linalg.eig(hessenberg)[1][:, best])


@pytest.fixture(scope="module")
def hover_matrices():
    blade = symblade.princeton_blade("IV")
    aero = symblade.Aerodynamics.thin_airfoil(PRINCETON["chord"], (PRINCETON["chord"] / 4, 0.0))
    return aeroelastic.aeroelastic_system(blade, aero, 6.0, 0.0, 1.225, 4, 4).matrices


def test_the_global_assembly_is_the_elements_entries_summed_one_by_one(hover_matrices):
    matrices = hover_matrices
    dof_map = element_dof_map(4, matrices.order, matrices.root_free, matrices.shear_flexible)
    n_global, size = int(dof_map.max()) + 1, dof_map.shape[1]
    rng = np.random.default_rng(8)
    element = {"a": rng.standard_normal((4, size, size)),
               "b": rng.standard_normal((4, size, size))}
    assembled = aerodynamics._global(element, 4, matrices.order, matrices.root_free,
                                     matrices.shear_flexible)
    for key, values in element.items():
        expected = np.zeros((n_global, n_global))
        for e in range(4):
            for a in range(size):
                for b in range(size):
                    if dof_map[e, a] >= 0 and dof_map[e, b] >= 0:
                        expected[dof_map[e, a], dof_map[e, b]] += values[e, a, b]
        assert np.abs(assembled[key].toarray() - expected).max() <= 1e-14 * np.abs(expected).max()
    # the shared pattern is not changed through one matrix
    assembled["a"].data[:] = 0.0
    assembled["a"].eliminate_zeros()
    again = aerodynamics._global(element, 4, matrices.order, matrices.root_free,
                                 matrices.shear_flexible)
    assert again["a"].nnz == assembled["b"].nnz > 0

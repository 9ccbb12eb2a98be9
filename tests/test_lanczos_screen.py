"""The screen of a Lanczos convergence check (symblade.linalg.lanczos._may_have_converged)
against a dense eigen-solve of the projected tridiagonal: it passes a run exactly when the
residual of the count-th largest Ritz pair meets the tolerance; and the compiled eigenpairs of
that tridiagonal (_separated_pairs) against the same dense solve."""
import numpy as np

from symblade.linalg import lanczos


def _dense_residual(beta, count):
    """beta_m |s_m| / theta of the count-th largest eigenpair (theta, s) of the tridiagonal J
    with zero diagonal and off-diagonal beta[:-1], by numpy's dense symmetric solver."""
    m = beta.size
    J = np.diag(beta[:-1], 1) + np.diag(beta[:-1], -1)
    values, vectors = np.linalg.eigh(J)
    return abs(beta[-1] * vectors[-1, m - count]) / values[m - count]


def test_the_screen_passes_exactly_the_runs_whose_highest_wanted_pair_converged():
    rng = np.random.default_rng(7)
    decided, checked = set(), 0
    for trial in range(150):
        m, count = 2 * int(rng.integers(6, 30)), int(rng.integers(1, 6))
        # a decaying coupling: the largest Ritz values converge first, as in shift-invert
        beta = np.exp(-np.linspace(0.0, rng.uniform(0.0, 4.0), m)) * rng.uniform(0.1, 1.0, m)
        residual = _dense_residual(beta, count)
        if residual < 1e-10:  # (the eigenvector's last component is rounding there)
            continue
        checked += 1
        for tol in (0.5 * residual, 2.0 * residual):
            passed = lanczos._may_have_converged(beta, count, tol)
            assert passed == (residual <= tol), (trial, m, count, residual, tol)
            decided.add(passed)
    assert decided == {True, False} and checked >= 30  # both outcomes met, on many runs


def test_the_compiled_pairs_of_the_projected_problem_are_the_dense_solvers():
    """Bisection and the Rayleigh quotient iteration on twisted vectors, where the values are
    separated, agree with numpy's dense symmetric solver to rounding (values relative to the
    largest, vectors up to their sign); where they are not, the SVD path is taken."""
    rng = np.random.default_rng(11)
    taken = 0
    for trial in range(200):
        m = 2 * int(rng.integers(3, 40))
        count = int(rng.integers(1, m // 2))
        first = int(rng.integers(0, count))
        beta = np.exp(-np.linspace(0.0, rng.uniform(0.0, 5.0), m - 1)) * \
            rng.uniform(0.05, 1.0, m - 1)
        values, vectors = np.empty(count), np.empty((m, count))
        if not lanczos._separated_pairs(beta, count, values, vectors, first):
            continue
        taken += 1
        J = np.diag(beta, 1) + np.diag(beta, -1)
        dense_values, dense_vectors = np.linalg.eigh(J)
        expected = dense_values[::-1][first:count]
        assert np.max(np.abs(values[first:count] - expected)) <= 1e-14 * dense_values[-1]
        cosines = np.abs(np.sum(vectors[:, first:count] * dense_vectors[:, ::-1][:, first:count],
                                axis=0))
        assert np.all(np.abs(cosines - 1.0) <= 1e-13), (trial, cosines)
        largest, _ = lanczos._largest_eigenpairs(beta, count)
        assert np.allclose(largest, dense_values[::-1][:count], rtol=0.0,
                           atol=1e-14 * dense_values[-1])
    assert taken >= 60  # (the fast path taken on most of these spectra)

"""The packed band LU of symblade.fem.mixed_tangent: its solves skip only exact zeros.

Oracle: LAPACK's own band solve (dgbtrs) with the same factor, and a dense solve, on a band
matrix whose columns reach unevenly into the band (as the element-ordered unknowns do).
"""
import numpy as np
import scipy.linalg.lapack as lapack

from symblade.fem import mixed_tangent


def test_the_packed_solve_is_lapacks_band_solve():
    rng = np.random.default_rng(11)
    n, half = 90, mixed_tangent.HALF_BAND
    rows, columns = np.indices((n, n))
    inside = np.abs(rows - columns) <= half
    # uneven reach: each column's entries stop at a random distance below and above it
    reach = rng.integers(0, half + 1, size=(2, n))
    kept = inside & (rows - columns <= reach[0][None, :]) & (columns - rows <= reach[1][None, :])
    dense = np.where(kept & (rng.random((n, n)) < 0.7), rng.standard_normal((n, n)), 0.0)
    dense[np.arange(n), np.arange(n)] += 0.1  # non-singular, yet pivoting (small diagonal)
    band = np.zeros((3 * half + 1, n), order="F")
    band[2 * half + rows[inside] - columns[inside], columns[inside]] = dense[inside]
    factor, pivots, info = lapack.dgbtrf(band, half, half)
    assert info == 0 and np.any(pivots != np.arange(n))
    packed = mixed_tangent._packed(factor, half)
    assert packed[1][-1] < half * n and packed[3][-1] < 2 * half * n  # zeros were left out
    load = rng.standard_normal((n, 3))
    got = np.empty_like(load)
    mixed_tangent._band_lu_solve_columns(packed, pivots, np.arange(n), load, got)
    expected, info = lapack.dgbtrs(factor, half, half, load, pivots)
    assert info == 0
    scale = np.abs(expected).max()
    assert np.abs(got - expected).max() < 1e-12 * scale
    assert np.abs(dense @ got - load).max() < 1e-10 * np.abs(dense).max() * scale

"""The gyroscopic eigen-solvers against each other and a general dense solver."""

import dataclasses

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse as sps

import symblade
from symblade.analysis.modal import system_matrices
from symblade.fem import deformation
from symblade.fem.assembly import assemble
from symblade.linalg import banded, gyroscopic
from symblade.linalg.banded import BandMatrix


def banded_spd(n, rng, bandwidth=3):
    a = np.zeros((n, n))
    for d in range(bandwidth + 1):
        values = rng.uniform(-1, 1, n - d)
        a += np.diag(values, d) + (np.diag(values, -d) if d else 0)
    return a + (2 * bandwidth + 2) * np.eye(n)


def gyroscopic_system(n=40, seed=0):
    rng = np.random.default_rng(seed)
    M = banded_spd(n, rng)
    K = banded_spd(n, rng) * 50
    G = np.triu(rng.uniform(-1, 1, (n, n)), 1) * (np.abs(np.subtract.outer(range(n), range(n))) <= 3)
    G = G - G.T
    return M, G, K


def reference_omegas(M, G, K, n_modes):
    n = K.shape[0]
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-K, -G]])
    b = np.block([[np.eye(n), np.zeros((n, n))], [np.zeros((n, n)), M]])
    values = sla.eigvals(a, b)
    return np.sort(values.imag[values.imag > 0])[:n_modes]


@pytest.mark.parametrize("method", ["dense", "sparse"])
def test_structured_solvers_match_a_general_solver(method):
    M, G, K = gyroscopic_system()
    pairs = gyroscopic.solve_gyroscopic(sps.csr_matrix(M), sps.csr_matrix(G), sps.csr_matrix(K), 8, method)
    assert np.allclose(pairs.omega, reference_omegas(M, G, K, 8), rtol=1e-10)
    for omega, q in zip(pairs.omega, pairs.vectors.T):  # residual of the quadratic problem
        residual = (-omega**2 * M + 1j * omega * G + K) @ q
        assert np.linalg.norm(residual) < 1e-8 * np.linalg.norm(K @ q)
        assert np.isclose(np.real(q.conj() @ M @ q), 1.0)


def test_an_indefinite_stiffness_too_large_for_the_dense_solver_is_refused():
    """Past a divergence only the general dense solver applies; a fine mesh would exhaust the
    memory, so the error says so instead (case IV with precone at 6 Hz is past one)."""
    import dataclasses

    blade = dataclasses.replace(symblade.princeton_blade("IV"), precone_deg=2.5)
    with pytest.warns(RuntimeWarning, match="not positive definite"):
        with pytest.raises(gyroscopic.NotPositiveDefinite, match="at most 3000 degrees of freedom"):
            symblade.solve(blade, 6.0, 1024, 6)


def test_indefinite_stiffness_falls_back_with_a_warning():
    M, G, K = gyroscopic_system()
    K = K - 60 * np.eye(K.shape[0]) * 10  # past divergence
    with pytest.warns(RuntimeWarning) as caught:  # the fallback, and that modes grow
        pairs = gyroscopic.solve_gyroscopic(sps.csr_matrix(M), sps.csr_matrix(G), sps.csr_matrix(K), 4)
    messages = " ".join(str(w.message) for w in caught)
    assert "not positive definite" in messages or "non-positive" in messages
    assert pairs.method == "general-dense"
    assert np.all(np.isfinite(pairs.omega))


def test_bad_mode_count_is_a_clear_error():
    M, G, K = gyroscopic_system(6)
    with pytest.raises(ValueError, match="n_modes"):
        gyroscopic.solve_gyroscopic(M, G, K, 0)


@pytest.mark.parametrize("case", ["I", "II", "III", "IV"])
def test_fast_path_matches_the_dense_reference_on_the_paper_cases(case):
    """The Lanczos path against the dense Hermitian reduction (64 elements, 18 modes,
    at the highest speed of the paper), frequencies to 1e-8 and the modes themselves."""
    blade = symblade.princeton_blade(case)
    fast = symblade.solve(blade, 7.0, 64, 18)
    dense = symblade.solve(blade, 7.0, 64, 18, method="dense")
    assert fast.method == "sparse-lanczos" and dense.method == "dense-hermitian"
    assert np.max(np.abs(fast.frequencies_hz / dense.frequencies_hz - 1)) < 1e-8
    assert fast.labels == dense.labels
    mass = assemble(blade, 64).mass()
    overlap = np.abs(np.einsum("ij,ij->j", fast.vectors.conj(), mass @ dense.vectors))
    assert np.all(overlap > 1 - 1e-8)  # both mass-normalised: |<q_fast, q_dense>_M| = 1


def test_a_double_eigenvalue_is_found_twice():
    """Equal flap and lag properties at rest: every bending frequency is double.  One Krylov
    sequence sees a single vector of each pair; the count of frequencies (at 32 elements) finds
    more than were found, and the probe in the complement finds the others.  The reference: at
    rest G = 0 and the problem is the real symmetric pencil K q = omega^2 M q, solved densely as
    M q = mu K q for its largest mu = 1 / omega^2 (accurate relative to the lowest frequencies,
    where K q = lambda M q is accurate only relative to the highest)."""
    base = symblade.princeton_blade("I")
    section = dataclasses.replace(base.section, EI_lag=base.section.EI_flap,
                                  mass_inertia_lag=base.section.mass_inertia_flap)
    blade = dataclasses.replace(base, section=section)
    for n_elements, n_modes in ((128, 6), (32, 10)):
        fast = symblade.solve(blade, 0.0, n_elements, n_modes)
        matrices = assemble(blade, n_elements)
        assert matrices.gyroscopic(0.0) is None or not np.any(matrices.gyroscopic(0.0).upper)
        n = matrices.n_dofs
        inverse_squares = sla.eigh(matrices.mass().toarray(), matrices.stiffness(0.0).toarray(),
                                   eigvals_only=True, subset_by_index=[n - n_modes, n - 1])
        reference_hz = np.sort(inverse_squares**-0.5) / (2 * np.pi)
        assert np.allclose(fast.frequencies_hz, reference_hz, rtol=1e-7)
        assert np.allclose(fast.frequencies_hz[0::2], fast.frequencies_hz[1::2], rtol=1e-7)


def test_band_storage_round_trip_and_products():
    M, G, K = gyroscopic_system(30, seed=3)
    for matrix, skew in ((K, False), (G, True)):
        band = BandMatrix.from_matrix(matrix)
        assert band.skew == skew and band.bandwidth == 3
        assert np.array_equal(band.toarray(), matrix)
        x = np.random.default_rng(1).standard_normal((30, 2)) + 1j
        assert np.allclose(band @ x, matrix @ x, rtol=1e-14, atol=1e-12)
    factor, failed = banded.cholesky_upper(BandMatrix.from_matrix(K).upper)
    assert failed == -1
    upper = BandMatrix(factor).toarray()
    upper = np.triu(upper)
    assert np.allclose(upper.T @ upper, K, rtol=1e-13, atol=1e-10)
    _, failed = banded.cholesky_upper(BandMatrix.from_matrix(-K).upper)
    assert failed == 0


def test_fine_meshes_keep_the_lowest_frequencies():
    """Solves in deformation coordinates (symblade.fem.deformation): no loss of digits as the mesh is
    refined, where a nodal-coordinate factorisation loses about eps n^4 (2e-5 at 1024 elements,
    measured).  The cubic element is converged far below these tolerances at 256 elements."""
    blade = symblade.princeton_blade("IV")
    reference = symblade.solve(blade, 6.0, 256, 6).frequencies_hz
    fine = symblade.solve(blade, 6.0, 4096, 6).frequencies_hz
    assert np.max(np.abs(fine / reference - 1)) < 1e-8


def test_chain_solve_matches_a_dense_solve():
    matrices = assemble(symblade.princeton_blade("IV"), 16)
    omega = 2 * np.pi * 6.0
    load = np.random.default_rng(0).standard_normal(matrices.n_dofs)
    out = np.empty_like(load)
    deformation.solve(*matrices.deformation_factors(omega), load, out)
    expected = np.linalg.solve(matrices.stiffness(omega).toarray(), load)
    assert np.allclose(out, expected, rtol=1e-11, atol=1e-11 * np.abs(expected).max())


def test_block_solves_and_products_match_single_vectors():
    """The block kernels (rows or columns shared between two threads on a mesh this fine)
    against one vector at a time and scipy.sparse."""
    matrices = assemble(symblade.princeton_blade("IV"), 1024)
    factors = matrices.deformation_factors(2 * np.pi * 6.0)
    load = np.random.default_rng(5).standard_normal((matrices.n_dofs, 24))
    out = np.empty_like(load)
    deformation.solve_columns(*factors, load, out)
    for column in (0, 11, 23):
        single = np.empty(matrices.n_dofs)
        deformation.solve(*factors, np.ascontiguousarray(load[:, column]), single)
        assert np.allclose(out[:, column], single, rtol=0, atol=1e-13 * np.abs(single).max())
    for matrix in (matrices.Ms, matrices.Dg, matrices.Kg):
        expected = matrix.to_sparse() @ load
        assert np.allclose(matrix @ load, expected, rtol=0, atol=1e-13 * np.abs(expected).max())
    factor, _ = banded.cholesky_upper(matrices.Ms.upper)
    upper = BandMatrix(factor).to_sparse()
    upper = sps.triu(upper).tocsr()  # U itself: the band holds its rows
    for kernel, reference in ((banded.upper_product_columns, upper @ load),
                              (banded.upper_transposed_product_columns, upper.T @ load)):
        kernel(factor, load, out)
        assert np.allclose(out, reference, rtol=0, atol=1e-13 * np.abs(reference).max())


def test_quadratic_inertia_counts_the_negative_eigenvalues():
    """Of the Hermitian K - w^2 M + i w G for random bands of different widths."""
    rng = np.random.default_rng(7)
    n = 60

    def band(width, skew):
        a = np.triu(rng.standard_normal((n, n)), 1 if skew else 0)
        a *= np.subtract.outer(np.arange(n), np.arange(n)) >= -width
        return BandMatrix.from_matrix(a - a.T if skew else a + np.triu(a, 1).T, skew)

    K, M, G = band(4, False), band(2, False), band(3, True)
    omega = 0.7
    full = K.toarray() - omega**2 * M.toarray() + 1j * omega * G.toarray()
    negative, smallest = banded.quadratic_inertia(K.upper, M.upper, G.upper, omega)
    assert 10 < negative < 50 and negative == np.sum(np.linalg.eigvalsh(full) < 0)
    assert 0 < smallest < 1


def test_frequency_count_follows_the_spectrum():
    """frequencies_below (Sylvester's inertia of K - w^2 M + i w G) between the frequencies of a
    general dense solver, for a random gyroscopic system and for the paper's rotating blade."""
    M, G, K = gyroscopic_system(40, seed=2)
    blade = system_matrices(assemble(symblade.princeton_blade("IV"), 12), 6.0)
    for matrices, omegas in (((M, G, K), reference_omegas(M, G, K, 12)),
                             (blade, 2 * np.pi * symblade.solve(symblade.princeton_blade("IV"), 6.0,
                                                                12, 12, method="general").frequencies_hz)):
        between = np.concatenate([[0.5 * omegas[0]], np.sqrt(omegas[:-1] * omegas[1:])])
        counts = [gyroscopic.frequencies_below(*matrices, omega) for omega in between]
        assert counts == list(range(len(omegas)))


def test_the_frequency_count_replaces_the_probe_and_changes_nothing(monkeypatch):
    """Up to SolverOptions.inertia_dofs the count of frequencies below the highest one found
    stands in for the Lanczos solver's probe run; both accept the same Krylov run here, bit for bit."""
    from symblade.linalg import lanczos

    runs = []
    krylov_run = lanczos._krylov_run
    monkeypatch.setattr(lanczos, "_krylov_run", lambda *a, **k: runs.append(1) or krylov_run(*a, **k))
    blade = symblade.princeton_blade("IV")
    counted = symblade.solve(blade, 6.0, 64, 18)
    assert len(runs) == 1  # no probe run
    probed = symblade.solve(blade, 6.0, 64, 18, options=symblade.SolverOptions(inertia_dofs=0))
    assert len(runs) == 3  # the probe's
    assert np.array_equal(counted.frequencies_hz, probed.frequencies_hz)
    assert np.array_equal(counted.vectors, probed.vectors)


def test_the_mass_norms_from_the_factor_are_those_of_the_full_band():
    """banded.factor_norms: |Um q| for M = Um^T Um equals sqrt(q^H M q) by the dense M, and the
    rows of the largest |q_i| are numpy's; a sparse solve's modes have unit mass norm to
    rounding with their largest component real and positive."""
    from symblade.linalg import banded
    from symblade.linalg.banded import BandMatrix

    M, _, _ = gyroscopic_system()
    band = BandMatrix.from_matrix(M, skew=False)
    factor, failed = banded.cholesky_upper(band.upper)
    assert failed == -1
    rng = np.random.default_rng(3)
    q = rng.standard_normal((M.shape[0], 5)) + 1j * rng.standard_normal((M.shape[0], 5))
    norms, rows = banded.factor_norms(factor, q)
    assert np.allclose(norms, np.sqrt(np.real(np.einsum("ij,ij->j", q.conj(), M @ q))),
                       rtol=1e-13, atol=0)
    assert np.array_equal(rows, np.argmax(np.abs(q), axis=0))
    blade = symblade.princeton_blade("IV")
    result = symblade.solve(blade, 6.0, 16, 6)
    assert result.method == "sparse-lanczos"
    mass = system_matrices(assemble(blade, 16), 6.0)[0]
    vectors = result.vectors
    assert np.allclose(np.real(np.einsum("ij,ij->j", vectors.conj(), mass @ vectors)), 1.0,
                       rtol=0, atol=1e-12)
    largest = vectors[np.argmax(np.abs(vectors), axis=0), np.arange(vectors.shape[1])]
    assert np.all(largest.real > 0) and np.all(np.abs(largest.imag) <= 1e-14 * largest.real)


def test_the_general_solver_about_a_curved_blades_deformed_state_rounds_no_mode_to_zero():
    """A curved blade's deformed state (a positive definite tangent holding the stiff strains'
    penalty, a badly scaled pencil): the general dense solver returns its modes, not rigid
    zeros; they agree with the default solve's to the formed tangent's rounding."""
    import warnings

    section = symblade.princeton_blade("IV").section
    angle = np.linspace(0.0, 0.4, 5)
    axis = symblade.ReferenceAxis(np.column_stack([4.0 * np.sin(angle), 0.3 * angle**2,
                                                   4.0 * (1.0 - np.cos(angle))]))
    blade = symblade.Blade(length=axis.length, section=section, axis=axis)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", symblade.SymbladeWarning)
        general = symblade.solve(blade, 0.0, 16, 4, equilibrium="deformed", method="general")
    default = symblade.solve(blade, 0.0, 16, 4, equilibrium="deformed")
    assert general.method == "general-dense" and np.all(general.frequencies_hz > 10.0)
    assert general.frequencies_hz == pytest.approx(default.frequencies_hz, rel=1e-4)

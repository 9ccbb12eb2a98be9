"""Nested iteration: prolongation of coarse-mesh modes and their block Krylov refinement."""

import dataclasses
import math

import numpy as np
import pytest
import scipy.sparse as sps
from scipy.interpolate import CubicHermiteSpline

import symblade
from symblade.analysis.modal import solve_matrices, system_matrices
from symblade.fem import prolongation
from symblade.fem.assembly import assemble
from symblade.linalg import banded, block_krylov, gyroscopic
from symblade.linalg.banded import BandMatrix
from symblade.linalg.options import SolverOptions

from test_eigen import gyroscopic_system


@pytest.mark.parametrize("order", [1, 2, 3])
def test_prolongation_is_exact_on_a_subdividing_mesh(order):
    """Every coarse field (bubbles included) is a field of a mesh that subdivides the coarse
    one, so the element integrals -- kinetic, strain, gyroscopic -- are unchanged."""
    blade = symblade.princeton_blade("IV")
    coarse, fine = assemble(blade, 8, order), assemble(blade, 24, order)
    vectors = np.random.default_rng(1).standard_normal((coarse.n_dofs, 3))
    carried = prolongation.prolongate(vectors, coarse.node_positions, order, fine.node_positions)
    for name in ("Ms", "Ks", "Dg"):
        before = vectors.T @ (getattr(coarse, name) @ vectors)
        after = carried.T @ (getattr(fine, name) @ carried)
        assert np.allclose(after, before, rtol=1e-11, atol=1e-11 * np.abs(before).max()), name


def test_prolongation_onto_a_mesh_that_does_not_subdivide():
    """The bending fields at the fine nodes are the coarse Hermite cubics (scipy's
    CubicHermiteSpline of the coarse nodal values and slopes as the oracle)."""
    blade = symblade.princeton_blade("IV")
    coarse, fine = assemble(blade, 7), assemble(blade, 30)
    vectors = np.random.default_rng(2).standard_normal((coarse.n_dofs, 2))
    carried = prolongation.prolongate(vectors, coarse.node_positions, 3, fine.node_positions)
    padded = np.vstack([vectors, np.zeros((1, 2))])
    coarse_nodal = padded[coarse.nodal_indices]  # (nodes, 6, k), root zeros
    fine_nodal = np.vstack([carried, np.zeros((1, 2))])[fine.nodal_indices]
    for value, slope in ((1, 2), (3, 4)):  # v, v' and w, w'
        for k in range(2):
            spline = CubicHermiteSpline(coarse.node_positions, coarse_nodal[:, value, k],
                                        coarse_nodal[:, slope, k])
            assert np.allclose(fine_nodal[:, value, k], spline(fine.node_positions), atol=1e-12)
            assert np.allclose(fine_nodal[:, slope, k], spline(fine.node_positions, 1), atol=1e-11)


def _disturbed_modes(matrices, n_modes, size, seed):
    M, G, K = system_matrices(matrices, 6.0)
    dense = gyroscopic.solve_dense(M, G, K, n_modes)
    rng = np.random.default_rng(seed)
    start = (dense.omega * (1 + size * rng.standard_normal(n_modes)),
             dense.vectors * (1 + size * rng.standard_normal(dense.vectors.shape)))
    return (M, G, K), dense, start


@pytest.mark.parametrize("size, max_blocks", [(1e-8, 3), (1e-3, 8)])
def test_refinement_from_disturbed_modes_matches_the_dense_solver(size, max_blocks):
    """The dense modes of a 16-element blade, disturbed by ``size`` in every component, as the
    start for 8 of them: the further off, the more blocks."""
    (M, G, K), dense, start = _disturbed_modes(assemble(symblade.princeton_blade("IV"), 16),
                                               11, size, seed=3)
    stiffness = _band_stiffness(K)
    mass_factor, _ = banded.cholesky_upper(M.upper)
    values, a = gyroscopic._refine(stiffness, G.upper, mass_factor, start, 8,
                                   SolverOptions(tol=1e-7, max_blocks=max_blocks))
    assert np.allclose(1.0 / values, dense.omega[:8], rtol=1e-11)
    pairs = gyroscopic.normalised_eigenpairs(1.0 / values, a, M, "")
    mac = np.abs(np.einsum("ij,ij->j", pairs.vectors.conj(), M @ dense.vectors[:, :8]))
    assert np.allclose(mac, 1.0, atol=1e-9)


def test_solve_sparse_takes_a_start():
    (M, G, K), dense, start = _disturbed_modes(assemble(symblade.princeton_blade("IV"), 16),
                                               11, 1e-8, seed=4)
    pairs = gyroscopic.solve_sparse(M, G, K, 8, start=start)
    assert pairs.method == "sparse-block-krylov"
    assert np.allclose(pairs.omega, dense.omega[:8], rtol=1e-11)


def _band_stiffness(K):
    return gyroscopic.band_stiffness_solver(K)


def test_a_poor_start_falls_back_to_lanczos():
    """Three blocks from random vectors do not converge: the method that needs no start runs."""
    M, G, K = gyroscopic_system(n=60)
    rng = np.random.default_rng(4)
    start = (np.ones(8), rng.standard_normal((60, 8)) + 1j * rng.standard_normal((60, 8)))
    mass_factor, _ = banded.cholesky_upper(BandMatrix.from_matrix(M).upper)
    with pytest.raises(block_krylov.NotConverged):
        gyroscopic._refine(_band_stiffness(K), BandMatrix.from_matrix(G, True).upper, mass_factor,
                      start, 8, SolverOptions(tol=1e-7, max_blocks=3))
    pairs = gyroscopic.solve_sparse(sps.csr_matrix(M), sps.csr_matrix(G), sps.csr_matrix(K), 8,
                               start=start)
    assert pairs.method == "sparse-lanczos"
    assert np.allclose(pairs.omega, gyroscopic.solve_dense(M, G, K, 8).omega, rtol=1e-11)


def test_a_hopeless_refinement_stops_early():
    """Random start vectors on a 64-element blade: the residuals fall far too slowly for the
    tolerance, and the refinement says so after a few blocks instead of running to the limit."""
    matrices = assemble(symblade.princeton_blade("IV"), 64)
    M, G, K = system_matrices(matrices, 6.0)
    rng = np.random.default_rng(6)
    n = matrices.n_dofs
    start = (np.ones(8), rng.standard_normal((n, 8)) + 1j * rng.standard_normal((n, 8)))
    mass_factor, _ = banded.cholesky_upper(M.upper)
    with pytest.raises(block_krylov.NotConverged, match=r"in [2-5] blocks .* at most 30 blocks"):
        gyroscopic._refine(_band_stiffness(K), G.upper, mass_factor, start, 8,
                           SolverOptions(tol=1e-12, max_blocks=30))


def test_start_of_the_wrong_shape_is_refused():
    M, G, K = gyroscopic_system()
    with pytest.raises(ValueError, match="start must be"):
        gyroscopic.solve_sparse(M, G, K, 8, start=(np.ones(4), np.ones((40, 4))))


def test_fine_mesh_from_a_coarse_start_matches_lanczos():
    """symblade.solve on 4096 elements starts from 1024 elements' modes; Lanczos on the same
    matrices without a start is the reference (frequencies to rounding, modes to the
    solver's tolerance)."""
    blade = symblade.princeton_blade("IV")
    nested_result = symblade.solve(blade, 6.0, 4096, 18)
    assert nested_result.method == "sparse-block-krylov"
    matrices = assemble(blade, 4096)
    reference = solve_matrices(matrices, blade, 6.0, 18)
    assert reference.method == "sparse-lanczos"
    assert np.allclose(nested_result.frequencies_hz, reference.frequencies_hz, rtol=1e-12)
    mac = np.abs(np.einsum("ij,ij->j", nested_result.vectors.conj(),
                           matrices.mass() @ reference.vectors))
    assert np.allclose(mac, 1.0, atol=1e-10)
    assert math.isclose(nested_result.frequencies_hz[0], 2.2923971, rel_tol=1e-7)


def test_linear_elements_are_not_nested():
    """Order 1 converges as h^2: a coarse start would need more blocks than Lanczos costs."""
    result = symblade.solve(symblade.princeton_blade("IV"), 6.0, 4096, 4, order=1)
    assert result.method == "sparse-lanczos"


def test_a_fine_mesh_that_disagrees_with_its_coarse_mesh_is_solved_afresh():
    """The safeguard against a coarse mesh that is not converged for the blade: with no
    disagreement tolerated the fine mesh is solved without a start, with the same result."""
    blade = symblade.princeton_blade("II")
    nested_result = symblade.solve(blade, 4.0, 4096, 6)
    afresh = symblade.solve(blade, 4.0, 4096, 6,
                            options=symblade.SolverOptions(nested_agreement=0.0))
    assert (nested_result.method, afresh.method) == ("sparse-block-krylov", "sparse-lanczos")
    assert np.allclose(afresh.frequencies_hz, nested_result.frequencies_hz, rtol=1e-12)


def test_a_fresh_process_may_start_with_a_nested_solve():
    """The nested iteration's threads load the generated kernels side by side: a fresh process
    whose first solve is a nested one must not take a kernel module half loaded (an
    AttributeError on a kernel its body has not defined yet)."""
    import subprocess
    import sys

    code = ("import symblade\n"
            "result = symblade.solve(symblade.princeton_blade('I'), 7.0, 4096, 18)\n"
            "print(result.method)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
    assert "block-krylov" in done.stdout


def test_a_damped_fine_mesh_computes_no_coarse_modes(monkeypatch):
    """The damped (state-space) solver takes no start: a blade whose theory's damping term is
    not zero for it (here C = alpha M, as the documented damping term of docs/extending.md,
    stood in for by the theory's declared damping) solves its fine mesh without the coarse
    mesh's modes, with the result of the same solve without nesting (bit for bit), and every
    mode of the blade at rest has the damping ratio alpha / (2 omega_n) of C = alpha M."""
    from symblade.analysis import modal

    alpha = 0.3
    monkeypatch.setattr(modal, "declares_damping", lambda: True)
    monkeypatch.setattr(modal, "declared_damping_matrix",
                        lambda matrices, omega: BandMatrix(alpha * matrices.mass().upper))
    solved = []
    real_solve = modal.solve

    def counted(blade, speed, n_elements, *arguments, **keywords):
        solved.append(n_elements)
        return real_solve(blade, speed, n_elements, *arguments, **keywords)

    monkeypatch.setattr(modal, "solve", counted)
    blade = symblade.princeton_blade("I")
    nested = SolverOptions(nested_above=256, nested_coarse=64, threads=1)
    result = modal.solve(blade, 0.0, 256, 4, options=nested)
    assert solved == [256]  # no coarse (64-element) solve
    assert result.method.startswith("sparse-state-space")
    plain = modal.solve(blade, 0.0, 256, 4, options=SolverOptions(threads=1))
    assert np.array_equal(result.eigenvalues, plain.eigenvalues)
    omega = 2 * math.pi * result.natural_frequencies_hz
    np.testing.assert_allclose(result.damping_ratios, alpha / (2 * omega), rtol=1e-9)
    monkeypatch.setattr(modal, "declares_damping", lambda: False)  # the shipped theory
    monkeypatch.setattr(modal, "declared_damping_matrix", lambda matrices, omega: None)
    solved.clear()  # and a blade's structural damping (Blade.damping): no coarse solve either
    structural = dataclasses.replace(blade, damping=symblade.Damping.rayleigh(mass=alpha))
    assert modal.solve(structural, 0.0, 256, 4, options=nested).damped and solved == [256]

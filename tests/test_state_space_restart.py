"""The sparse state-space eigen-solver past its Arnoldi limit: the DTU 10 MW blade's htc damping
puts an accumulation of overdamped (real) roots just above its 42nd mode, where the wanted
Ritz pairs converge too slowly for one Krylov space of the default size; the Krylov-Schur
restarts carry the solve on, and its eigenvalues are the dense companion form's."""
import numpy as np
import pytest

import symblade
from symblade.linalg import state_space
from symblade.linalg.options import SolverOptions


@pytest.fixture(scope="module")
def dtu_blade():
    return symblade.read_blade_file(symblade.data_path("DTU_10MW_RWT.htc")).blade


def test_the_modes_beside_a_cluster_of_overdamped_roots_are_the_dense_ones(dtu_blade,
                                                                             monkeypatch):
    restarts = []
    restart = state_space.krylov_schur_restart
    monkeypatch.setattr(state_space, "krylov_schur_restart",
                        lambda *args: restarts.append(args[2]) or restart(*args))
    sparse = symblade.solve(dtu_blade, 0.0, 24, 42)
    dense = symblade.solve(dtu_blade, 0.0, 24, 42, method="general")
    assert sparse.method.startswith("sparse-state-space") and dense.method == "general-dense"
    assert restarts  # the case needs a restart: one Krylov space of the default size fails
    np.testing.assert_allclose(sparse.eigenvalues, dense.eigenvalues, rtol=1e-9)


def test_an_operator_with_no_dominant_eigenvalues_still_raises_not_converged():
    # a random orthogonal matrix: every eigenvalue on the unit circle, no gap to converge on
    size = 400
    rotation, _ = np.linalg.qr(np.random.default_rng(3).standard_normal((size, size)))
    with pytest.raises(symblade.NotConverged, match="restarts"):
        state_space.arnoldi(lambda x: rotation @ x, size, 20, SolverOptions(), limit=60)


def _separated_then_cluster(size=400, modes=30):
    """(matrix, its eigenvalues of largest magnitude): a symmetric operator of known
    eigenvalues, ``modes`` well apart, then 200 within 2e-8 relative of each other just below;
    no Ritz vector in that cluster gets a residual under its spread, far above tol^2."""
    rng = np.random.default_rng(5)
    separated = 1.0 / (1.0 + np.arange(modes))
    cluster = 0.9 / modes * (1.0 - 1e-10 * np.arange(200))
    rest = rng.uniform(-0.01, 0.01, size - modes - cluster.size)
    rotation, _ = np.linalg.qr(rng.standard_normal((size, size)))
    return rotation @ np.diag(np.concatenate([separated, cluster, rest])) @ rotation.T, separated


def test_a_guard_pair_inside_a_tight_cluster_need_not_converge_after_a_restart():
    # the two guard pairs beyond the 30 kept reach into the cluster
    size, modes = 400, 30
    matrix, separated = _separated_then_cluster(size, modes)
    mu, vectors = state_space.arnoldi(
        lambda x: matrix @ x, size, modes + 2, SolverOptions(), limit=100,
        keep=lambda mu: np.argsort(-np.abs(mu), kind="stable")[:modes])
    order = np.argsort(-mu.real)
    np.testing.assert_allclose(mu.real[order], separated, rtol=1e-12)
    np.testing.assert_array_less(np.abs(mu.imag), 1e-12)
    residuals = np.linalg.norm(matrix @ vectors - vectors * mu, axis=0)
    np.testing.assert_array_less(residuals / np.abs(mu), 1e-12)


def test_modes_asked_into_a_tight_cluster_name_how_many_converged_below_it():
    # two kept modes inside the cluster: they cannot converge, and the error names the 30
    # below it
    size, modes = 400, 30
    matrix, _ = _separated_then_cluster(size, modes)
    with pytest.raises(symblade.NotConverged, match=r"ask for at most 30 modes"):
        state_space.arnoldi(lambda x: matrix @ x, size, modes + 4, SolverOptions(), limit=100,
                            keep=lambda mu: np.argsort(-np.abs(mu), kind="stable")[:modes + 2])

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

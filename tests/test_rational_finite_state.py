"""The finite-state aeroelastic solve with the wake states eliminated (the rational eigenproblem
T(lambda) q = 0 of symblade.analysis.aeroelastic.RationalProblem, Newton's method from the
quasi-steady modes) against the dense eigen-solver of the first-order system with the states
(finite_state_modes(..., dense=True)), on small meshes: a rotor in hover with a pure lag mode
and spread wake roots, a hinged blade whose flap mode the air damps heavily, and the Goland
wing near flutter, where the wake's lag moves a mode far from its quasi-steady value."""
import numpy as np
import pytest
import scipy.sparse as sps

import symblade
from symblade.analysis import aeroelastic
from symblade.fem.blade import PRINCETON
from symblade.linalg import state_space
from symblade.reports import flutter as report


def _operands(system):
    mass = system.mass + system.aerodynamic["mass"]
    velocity = sps.csr_matrix(system.velocity.toarray()) + system.aerodynamic["damping"]
    stiffness = system.stiffness + system.aerodynamic["stiffness"]
    return mass, velocity, stiffness, system.wake


def _hover():
    blade = symblade.princeton_blade("IV")
    aerodynamics = symblade.Aerodynamics.thin_airfoil(PRINCETON["chord"],
                                                      (PRINCETON["chord"] / 4, 0.0))
    return dict(blade=blade, aerodynamics=aerodynamics, rotor_speed_hz=6.0, n_elements=8)


def _hinged():
    # a stiff blade on a central flap hinge in dense air: Lock number 9.4, flap damping
    # ratio gamma / 16 near 0.6 quasi-steady (stiff, not rigid: the dense reference's rounding
    # grows with the stiffness)
    section = symblade.Section(mass_per_length=10.0, EA=1e8, EI_flap=1e6, EI_lag=1e6, GJ=1e6,
                               mass_inertia_flap=1e-6, mass_inertia_lag=1e-6)
    blade = symblade.Blade(length=5.0, section=section, root=symblade.Root.hinge(flap=True))
    aerodynamics = symblade.Aerodynamics.thin_airfoil(0.2, (0.05, 0.0))
    return dict(blade=blade, aerodynamics=aerodynamics, rotor_speed_hz=2.0, air_density=5.0,
                n_elements=8)


def _goland():
    blade, aerodynamics = report.goland_wing()
    return dict(blade=blade, aerodynamics=aerodynamics, flow_speed=140.0,
                air_density=report.GOLAND["air_density"], n_elements=16)


CASES = {"hover": (_hover, 6), "hinged": (_hinged, 4), "goland": (_goland, 4)}


@pytest.fixture(scope="module", params=sorted(CASES))
def case(request):
    arguments, n_modes = CASES[request.param]
    arguments = arguments()
    system = aeroelastic.aeroelastic_system(**arguments, n_modes=n_modes)
    dense = aeroelastic.finite_state_modes(*_operands(system), n_modes, dense=True)
    return request.param, arguments, n_modes, system, dense


def test_the_rational_solve_gives_the_dense_modes(case):
    """Every one of the lowest modes, none lost or doubled: the eigenvalues to 1e-8 relative,
    the shapes (both normalised q^H M q = 1) to 1e-6, and the result's first-order vectors
    x = (q, lambda q, z_1, z_2) are eigenvectors of the system with the states."""
    name, arguments, n_modes, system, dense = case
    result = symblade.aeroelastic_solve(**arguments, n_modes=n_modes)
    assert result.method == "rational-finite-state"
    assert result.state_eigenvalues.size == 0
    assert np.max(np.abs(result.eigenvalues / dense[0] - 1.0)) < 1e-8
    mass = _operands(system)[0]
    overlap = np.abs(np.einsum("ij,ij->j", result.vectors.conj(), mass @ dense[1]))
    assert overlap == pytest.approx(1.0, rel=1e-6)
    A, B = aeroelastic.finite_state_system(*_operands(system))
    x = result.first_order_vectors
    residual = np.linalg.norm(A @ x - (B @ x) * result.eigenvalues, axis=0)
    assert np.all(residual <= 1e-7 * np.linalg.norm(abs(A) @ abs(x), axis=0))


def test_the_cases_hold_what_they_are_chosen_for(case):
    """The hover case has a pure lag mode and wake roots nearer zero than its modes; the hinged
    blade's flap mode is damped beyond 0.4; on the Goland wing the first mode lies more than a
    quarter of its |lambda| from its quasi-steady value (the Newton start)."""
    name, arguments, n_modes, system, dense = case
    result = symblade.aeroelastic_solve(**arguments, n_modes=n_modes)
    if name == "hover":
        assert result.labels[0].endswith("Lag")
        assert np.count_nonzero(np.abs(dense[2]) < np.abs(dense[0][-1])) > n_modes
    elif name == "hinged":
        flap = int(np.flatnonzero(result.participation[:, 0] > 0.9)[0])
        assert result.damping_ratios[flap] > 0.4
    else:
        quasi = symblade.aeroelastic_solve(**arguments, n_modes=n_modes,
                                           unsteady="quasi-steady")
        assert abs(result.eigenvalues[0] - quasi.eigenvalues[0]) > \
            0.25 * abs(result.eigenvalues[0])


def test_wake_roots_runs_the_arnoldi_process_with_the_states():
    arguments = _hover()
    fast = symblade.aeroelastic_solve(**arguments, n_modes=4)
    full = symblade.aeroelastic_solve(**arguments, n_modes=4, wake_roots=True)
    assert full.method == "sparse-finite-state" and full.state_eigenvalues.size > 0
    assert np.max(np.abs(fast.eigenvalues / full.eigenvalues - 1.0)) < 1e-8
    with pytest.raises(symblade.InputError, match="wake_roots must be True or False, got 1"):
        symblade.aeroelastic_solve(**arguments, n_modes=4, wake_roots=1)


def test_an_uncertified_mode_hands_the_solve_to_the_arnoldi_process(monkeypatch):
    """Where a mode's residual on T(lambda) exceeds the bound (here every one: the bound set
    below rounding) rational_modes declines, and the solve is the Arnoldi process's."""
    arguments = _hover()
    system = aeroelastic.aeroelastic_system(**arguments, n_modes=4)
    monkeypatch.setattr(aeroelastic, "ROUNDING_BOUND", 0.0)
    assert aeroelastic.rational_modes(*_operands(system), 4) is None
    result = system.modes(4)
    assert result.method == "sparse-finite-state"


@pytest.fixture(scope="module")
def past_flutter():
    """The Goland wing at 170 m/s, past its flutter speed: there the wake's lag moves the
    flutter mode more than SEED_DISTANCE |lambda| from its quasi-steady start."""
    arguments = dict(_goland(), flow_speed=170.0)
    system = aeroelastic.aeroelastic_system(**arguments, n_modes=4)
    dense = aeroelastic.finite_state_modes(*_operands(system), 4, dense=True)
    return arguments, system, dense


def test_a_mode_far_from_its_start_is_followed_as_the_lag_grows(past_flutter, monkeypatch):
    """The mode is followed from its quasi-steady start as the lag grows (``_continued``, each
    step near the one before): the rational solve vouches for the modes, which are the dense
    ones; one jump to the whole lag (LAG_STEPS = (1,)) is refused, and the solve is then the
    Arnoldi process's, with the same modes."""
    arguments, system, dense = past_flutter
    calls = []
    continued = aeroelastic._continued
    monkeypatch.setattr(aeroelastic, "_continued",
                        lambda *a: calls.append(a[1]) or continued(*a))
    result = system.modes(4)
    assert result.method == "rational-finite-state" and calls
    assert np.max(np.abs(result.eigenvalues / dense[0] - 1.0)) < 1e-8
    assert np.any(result.damping_ratios < 0.0)  # past flutter indeed
    monkeypatch.setattr(aeroelastic, "LAG_STEPS", (1.0,))
    assert aeroelastic.rational_modes(*_operands(system), 4) is None
    fallback = system.modes(4)
    assert fallback.method == "sparse-finite-state"
    assert np.max(np.abs(fallback.eigenvalues / dense[0] - 1.0)) < 1e-8


def test_the_rayleigh_start_lies_nearer_a_mode_the_lag_moves(case):
    """The scalar root of c^H T(lambda) q (``RationalProblem.rayleigh_start``) from each
    quasi-steady pair, against the dense reference's mode: where the wake's lag moves the mode
    by more than 1 % of its |lambda| (the Goland wing's first two, the hinged blade's flap) the
    start is at least 1.5 times nearer than the quasi-steady eigenvalue; elsewhere it stays
    within 1 % (it is a one-sided estimate, not always nearer)."""
    name, arguments, n_modes, system, dense = case
    M, D, K, wake = _operands(system)
    seeds = state_space.solve_state_space(sps.csr_matrix(M), sps.csr_matrix(D),
                                          sps.csc_matrix(K), n_modes, None, None)
    problem = aeroelastic.RationalProblem(M, D, K, wake)
    moved = 0
    for seed, vector in zip(seeds.eigenvalues, seeds.vectors.T):
        start = vector / problem.scaling
        mode = dense[0][np.argmin(np.abs(dense[0] - seed))]
        rayleigh = problem.rayleigh_start(complex(seed), start,
                                          start.conj() / np.vdot(start, start))
        before, after = abs(seed - mode) / abs(mode), abs(rayleigh - mode) / abs(mode)
        if before > 0.01:
            moved += 1
            assert after < before / 1.5
        else:
            assert after < 0.01
    assert moved >= {"goland": 2, "hinged": 1, "hover": 0}[name]

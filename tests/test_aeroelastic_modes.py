"""The modes about the aeroelastic steady state: the load stiffness (symblade.fem.load_stiffness)
as the derivative of the loads, Beck's column (a cantilever under a follower tip force) and
the DTU 10 MW blade at 11 m/s."""
import math

import numpy as np
import pytest
import scipy.integrate

import symblade
from symblade.analysis import aeroelastic_modes, deformed_modes
from symblade.analysis.statics import equilibrium_nodes, equilibrium_of
from symblade.fem import deformed as fem_deformed
from symblade.fem import statics as fem_statics
from symblade.fem.load_stiffness import band_to_sparse, gibbs_rotations, load_stiffness
from symblade.linalg import state_space

EI, MASS, LENGTH = 1.0e6, 10.0, 10.0


def cantilever(n_elements):
    """An Euler-Bernoulli cantilever (rotary inertia negligible, stiff in shear and torsion)."""
    section = symblade.Section(mass_per_length=MASS, EA=1e12, EI_flap=EI, EI_lag=4 * EI,
                               GJ=1e6, mass_inertia_flap=1e-9, mass_inertia_lag=1e-9)
    blade = symblade.Blade(length=LENGTH, section=section)
    return blade, deformed_modes.modal_model(blade, n_elements)


def test_gibbs_rotations_are_the_kernels():
    c = np.random.default_rng(1).normal(size=(7, 3))
    np.testing.assert_allclose(gibbs_rotations(c), fem_statics.rotation_matrices(c),
                               atol=1e-15)


def smooth_loads(positions, rotations):
    """A load that turns with the sections and grows with the position: (force, moment)."""
    force = np.einsum("nij,j->ni", rotations, [30.0, -200.0, 500.0]) \
        + 40.0 * np.cross(positions, [0.0, 1.0, 2.0])
    moment = np.einsum("nij,j->ni", rotations, [80.0, 10.0, -30.0]) + 5.0 * positions**2
    return force, moment


@pytest.mark.parametrize("distributed", [True, False])
def test_load_stiffness_is_the_derivative_of_the_statics_generalised_forces(distributed):
    """The loads' share of the tangent, the statics' dead-load Jacobian + K_load, equals the
    central differences of the statics' own generalised forces (its residual with the loads,
    evaluated at each perturbed state, minus the residual without: its Gauss rule and
    dead_moment_load, not (L1)'s weights), within 1e-7 of its largest entry; it is not
    symmetric."""
    # a soft beam: its strain energy's gradient, which cancels in the load share, is small
    # beside the loads, so that its round-off does not cloud the differences
    section = symblade.Section(mass_per_length=1.0, EA=10.0, EI_flap=1.0, EI_lag=2.0, GJ=1.0,
                               mass_inertia_flap=0.1, mass_inertia_lag=0.1)
    statics = fem_statics.build_model(symblade.Blade(length=LENGTH, section=section), 3, 1e2)
    nodes = statics.reference_nodes()
    rng = np.random.default_rng(2)
    nodes[1:] += rng.normal(scale=0.05, size=(statics.n_nodes - 1, 6))

    def linearised(values, loads):
        return fem_statics.linearise(statics, values, statics.loaded_table(loads, 1.0), loads,
                                     1.0)

    def load_share(values):
        """(the residual's load part, the loads' part of the statics' tangent) at values."""
        force, moment = smooth_loads(values[:, :3], fem_statics.rotation_matrices(values[:, 3:]))
        if distributed:
            loads = fem_statics.StaticLoads(
                distributed=symblade.analysis.statics._distributed(force, statics),
                nodal_moments=fem_statics.consistent_nodal_moments(statics.lengths, moment))
        else:
            loads = fem_statics.StaticLoads(nodal_moments=moment)
        loaded, free = linearised(values, loads), linearised(values, fem_statics.StaticLoads())
        residual = loaded.residual - free.residual
        if not distributed:  # concentrated forces: their generalised forces are the forces
            residual -= np.column_stack([force[1:], np.zeros_like(force[1:])]).ravel()
        return residual, loaded.band - free.band

    dead = band_to_sparse(load_share(nodes)[1])
    stiffness = (dead + load_stiffness(statics, nodes, smooth_loads, distributed)).toarray()
    step = 1e-6
    differences = np.empty_like(stiffness)
    for j in range(stiffness.shape[1]):
        node, value = 1 + j // 6, j % 6
        plus, minus = nodes.copy(), nodes.copy()
        plus[node, value] += step
        minus[node, value] -= step
        differences[:, j] = (load_share(plus)[0] - load_share(minus)[0]) / (2 * step)
    assert np.abs(stiffness - differences).max() < 1e-7 * np.abs(differences).max()
    assert np.abs(stiffness - stiffness.T).max() > 0.1 * np.abs(stiffness).max()


def follower_tip(load):
    """A compressive tip force ``load`` [N] along the tip section's axis, turning with it."""
    def loads(positions, rotations):
        force = np.zeros(positions.shape, dtype=rotations.dtype)
        force[-1] = -load * rotations[-1, :, 0]
        return force, np.zeros_like(force)

    return loads


def beck_eigenvalues(model, load, n_modes=4):
    """The eigenvalues lambda [1/s] of the cantilever under the follower tip force."""
    statics = model.statics
    loads = fem_statics.StaticLoads(tip_force=np.array([-load, 0.0, 0.0]))
    nodes = equilibrium_nodes(equilibrium_of(statics, loads))
    tangent = fem_statics.linearise(statics, nodes, statics.loaded_table(loads, 1.0), loads,
                                    1.0).band
    stiffness = band_to_sparse(tangent) + load_stiffness(statics, nodes, follower_tip(load),
                                                         distributed=False)
    mass, _ = fem_deformed.inertia_matrices(statics, nodes, model.inertia)
    velocity = np.zeros(stiffness.shape)
    return state_space.solve_state_space(mass, velocity, stiffness.tocsc(), n_modes).eigenvalues


@pytest.fixture(scope="module")
def beck():
    return cantilever(12)[1]


def test_a_small_follower_force_shifts_the_first_frequency_as_the_perturbation_formula(beck):
    """d(omega_1^2)/dP = (phi(L) phi'(L) - int phi'^2) / (m int phi^2) of the clamped-free
    Euler-Bernoulli mode phi: the compressive dead load softens (-int phi'^2), the follower
    direction stiffens (+phi phi' at the tip); central differences at P = +-0.1 EI/L^2."""
    beta = 1.8751040687119611 / LENGTH
    sigma = (math.cosh(beta * LENGTH) + math.cos(beta * LENGTH)) / \
        (math.sinh(beta * LENGTH) + math.sin(beta * LENGTH))

    def phi(x):
        return math.cosh(beta * x) - math.cos(beta * x) - sigma * (math.sinh(beta * x)
                                                                    - math.sin(beta * x))

    def slope(x):
        return beta * (math.sinh(beta * x) + math.sin(beta * x)
                       - sigma * (math.cosh(beta * x) - math.cos(beta * x)))

    norm = scipy.integrate.quad(lambda x: phi(x)**2, 0.0, LENGTH)[0]
    bending = scipy.integrate.quad(lambda x: slope(x)**2, 0.0, LENGTH)[0]
    expected = (phi(LENGTH) * slope(LENGTH) - bending) / (MASS * norm)
    load = 0.1 * EI / LENGTH**2
    up, down = (abs(beck_eigenvalues(beck, p, 2)[0])**2 for p in (load, -load))
    assert (up - down) / (2 * load) == pytest.approx(expected, rel=1e-4)
    assert expected > 0.0  # Beck's column: the first frequency rises with the follower load


# the straight state under the compression is judged as a dead load would be (buckled above
# Euler's load); a follower load has no potential, the flutter below decides its stability
@pytest.mark.filterwarnings("ignore:unstable equilibrium:symblade.errors.SymbladeWarning")
def test_becks_column_flutters_at_20_05_ei_over_l2(beck):
    """Beck's column (Beck 1952): the first two bending frequencies meet and flutter sets in at
    P = 20.05 EI/L^2; below it the motion is undamped, above it one mode grows."""
    below = beck_eigenvalues(beck, 19.6 * EI / LENGTH**2)
    above = beck_eigenvalues(beck, 20.5 * EI / LENGTH**2)
    assert np.abs(below.real).max() < 1e-6 * np.abs(below).max()
    assert above.real.max() > 0.05 * np.abs(above[0])


@pytest.fixture(scope="module")
def dtu_rated():
    axis = symblade.read_hawc2_htc(symblade.data_path("DTU_10MW_RWT.htc"))
    blade, aero = axis.blade(), axis.aerodynamics()
    wind, pitch, rpm = axis.operation()[6]
    assert wind == 11.0
    state = symblade.rotor_steady_state(blade, aero, rpm / 60.0, wind_speed=wind,
                                        pitch_deg=pitch, n_elements=16)
    return blade, state


def test_the_section_loads_of_the_steady_state_are_its_loads(dtu_rated):
    """The quasi-steady load function (symblade.aero.section_loads) at the converged state
    gives back the BEM's loads (the coupling's last change is 1e-8), and its complex-step
    derivative is its own central difference quotient."""
    _, state = dtu_rated
    nodes = equilibrium_nodes(state.equilibrium)
    inflow = aeroelastic_modes.held_inflow(state, state.stations.span.to_numpy())
    force, moment = inflow.loads(nodes[:, :3], gibbs_rotations(nodes[:, 3:]))
    scale = np.abs(state.bem.force).max()
    assert np.abs(force - state.bem.force).max() < 1e-7 * scale
    stations_moment = state.stations[["moment_x", "moment_y", "moment_z"]].to_numpy()
    assert np.abs(moment - stations_moment).max() < 1e-7 * np.abs(stations_moment).max()
    from symblade.fem.load_stiffness import load_jacobians

    jacobian = load_jacobians(nodes, inflow.loads)[0]
    for k, step in ((2, 1e-4), (3, 1e-6)):  # the flap position and a rotation parameter
        plus, minus = nodes.copy(), nodes.copy()
        plus[:, k] += step
        minus[:, k] -= step
        quotient = (inflow.loads(plus[:, :3], gibbs_rotations(plus[:, 3:]))[0]
                    - inflow.loads(minus[:, :3], gibbs_rotations(minus[:, 3:]))[0]) / (2 * step)
        assert np.abs(jacobian[:, :, k] - quotient).max() < 1e-5 * np.abs(quotient).max()


def test_dtu_modes_about_the_rated_steady_state(dtu_rated):
    """The 10 modes about the 11 m/s steady state against the same blade in vacuum at the same
    speed: the follower loads raise the first torsion and lower the second lag frequency (the
    directions HAWCStab2 reports, docs/aerodynamics.md), structural damping carried."""
    blade, state = dtu_rated
    speed = state.rotor_speed_hz
    loaded = symblade.solve(blade, speed, n_elements=16, n_modes=10, steady_state=state)
    vacuum = symblade.solve(state.blade, speed, n_elements=16, n_modes=10,
                            equilibrium="deformed")
    assert loaded.method.startswith("sparse-state-space")
    change = loaded.frequencies_hz / vacuum.frequencies_hz - 1.0
    torsion = vacuum.labels.index("1. Tors")
    assert change[torsion] > 0.01
    assert change[vacuum.labels.index("2. Lag")] < -0.005
    # the structural damping (damping_posdef) of every mode, of its size in vacuum
    assert np.all(loaded.damping_ratios > 0.5 * vacuum.damping_ratios)
    assert np.all(loaded.damping_ratios < 2.0 * vacuum.damping_ratios)
    with pytest.raises(symblade.InputError, match="n_elements=12"):
        symblade.solve(blade, speed, n_elements=12, steady_state=state)
    with pytest.raises(symblade.InputError, match="rotor speed"):
        symblade.solve(blade, 2 * speed, n_elements=16, steady_state=state)
    with pytest.raises(symblade.InputError, match="RotorSteadyState"):
        symblade.solve(blade, speed, n_elements=16, steady_state=state.equilibrium)
    with pytest.raises(symblade.InputError, match="method='dense'"):
        symblade.solve(blade, speed, n_elements=16, method="dense", steady_state=state)
    with pytest.raises(symblade.InputError, match="contradicts"):
        symblade.solve(blade, speed, n_elements=16, equilibrium="undeformed",
                       steady_state=state)


def test_a_pitched_blade_keeps_its_last_station_at_the_tip(dtu_rated):
    """The pitched curved blade's stations follow its new arc length, the tip's exactly: a
    mesh node at the tip (the modes' section offsets there) must not fall past it."""
    from symblade.analysis.rotor import pitched_blade

    blade, _ = dtu_rated
    for pitch in (1.52, 4.1, 22.05):
        pitched = pitched_blade(blade, pitch)
        assert pitched.section.stations[-1] == pitched.length
        assert pitched.section.stations[0] == 0.0

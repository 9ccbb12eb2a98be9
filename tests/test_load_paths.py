"""The steady state's Newton path: a diverging load step is halved at once without changing the
path that converges, and on a real blade and on the paper's blade IV (rigid in shear: the
shear penalty, symblade.fem.mixed_tangent) two load paths give the same modes.

Oracles: Newton's method without the early halving (``DIVERGING_TURN`` infinite: every step
iterated until it converges or reaches a failure of its own) and the modes about an equilibrium
reached along another path (a warm start from another rotor speed's equilibrium, below and
above the speed); for the predictor's first stress, the axial force of the centrifugal load
outboard of a straight blade (closed form).
"""
import dataclasses
import math

import numpy as np
import pytest

import symblade
from symblade.analysis import deformed_modes
from symblade.analysis.statics import equilibrium_of
from symblade.fem import statics as fem_statics


def _centrifugal(speed_hz):
    return fem_statics.StaticLoads(rotor_speed_squared=(2.0 * math.pi * speed_hz) ** 2)


def _cold(model, loads):
    fem_statics.EQUILIBRIA.clear()  # Newton's method itself, not a kept state
    return fem_statics.solve(model, loads)


def test_a_diverging_step_is_halved_at_once_on_the_same_load_path(monkeypatch):
    """Blade IV at 7 Hz from the straight blade: the steps whose rotation increments grow past
    DIVERGING_TURN while the residual grows fail (and are halved) after fewer iterations; the
    steps that converge are those of the unabridged iteration, so the equilibrium is the same
    bit for bit."""
    model = fem_statics.build_model(symblade.princeton_blade("IV"), 32,
                                    deformed_modes.MODAL_SHEAR_PENALTY)
    loads = _centrifugal(7.0)
    nodes, history = _cold(model, loads)
    limit = fem_statics.DIVERGING_TURN
    monkeypatch.setattr(fem_statics, "DIVERGING_TURN", math.inf)
    full_nodes, full_history = _cold(model, loads)
    fem_statics.EQUILIBRIA.clear()

    halved = [s for s in history if s.reason.startswith("Newton's method diverged (the rotation")]
    assert halved, "no step was halved early: the test says nothing"
    assert np.array_equal(nodes, full_nodes)
    converged = [(s.load_factor, s.residual_norms) for s in history if s.converged]
    assert converged == [(s.load_factor, s.residual_norms) for s in full_history if s.converged]
    assert [s.load_factor for s in history] == [s.load_factor for s in full_history]
    iterations = sum(len(s.residual_norms) - 1 for s in history)
    assert iterations < sum(len(s.residual_norms) - 1 for s in full_history)
    for step in halved:  # the grown increment is the last one recorded
        assert step.increment_norms[-1] > limit


@pytest.fixture(scope="module")
def dtu():
    blade = symblade.read_hawc2_htc(symblade.data_path("DTU_10MW_RWT.htc")).blade()
    return dataclasses.replace(blade, damping=None)


def test_two_load_paths_give_the_same_frequencies_on_a_real_blade(dtu):
    """DTU 10 MW (htc, curved axis) at 10 rpm, 64 elements: the modes about the equilibrium
    found from the straight blade and about those found from the 7 rpm and the 13 rpm
    equilibria (other Newton paths, the same equilibrium) agree to 1e-10 (measured 5.2e-12 for
    both: the blade's frequencies move by some 1e-12 under a round-off change of the state,
    where the paper's blades move by 1e-7, test_deformed_fan)."""
    model = deformed_modes.modal_model(dtu, 64)
    speed = 10.0 / 60.0
    cold = deformed_modes.solve_deformed(dtu, speed, 64, 10, "auto", True, model=model)
    for other_rpm in (7.0, 13.0):
        start = equilibrium_of(model.statics, _centrifugal(other_rpm / 60.0))
        warm = deformed_modes.solve_deformed(dtu, speed, 64, 10, "auto", True, initial=start,
                                             model=model)
        assert warm.equilibrium.warm_start and warm.equilibrium.converged_steps == (True,)
        assert not np.array_equal(warm.equilibrium.residual_norms,
                                  cold.equilibrium.residual_norms)  # another path
        assert np.allclose(warm.frequencies_hz, cold.frequencies_hz, rtol=1e-10, atol=0.0), \
            other_rpm


def test_two_load_paths_give_the_same_frequencies_on_a_blade_rigid_in_shear():
    """Blade IV at 6 Hz, 64 elements (sections rigid in shear: the modal shear penalty): the
    modes about the equilibrium from the straight blade (3 load steps) and about those from
    the 5.76 Hz and the 6.12 Hz equilibria agree to 1e-10 (measured 2.7e-11 and 9.3e-12; with
    K_T factorised as formed, whose entries hold the penalty, they differed by 1e-7)."""
    blade = symblade.princeton_blade("IV")
    model = deformed_modes.modal_model(blade, 64)
    fem_statics.EQUILIBRIA.clear()
    cold = deformed_modes.solve_deformed(blade, 6.0, 64, 18, "auto", True, model=model)
    for other in (5.76, 6.12):
        start = equilibrium_of(model.statics, _centrifugal(other))
        warm = deformed_modes.solve_deformed(blade, 6.0, 64, 18, "auto", True, initial=start,
                                             model=model)
        assert warm.equilibrium.converged_steps == (True,)
        assert not np.array_equal(warm.equilibrium.node_positions,
                                  cold.equilibrium.node_positions)  # another state's last bits
        assert np.allclose(warm.frequencies_hz, cold.frequencies_hz, rtol=1e-10, atol=0.0), \
            other


def test_the_predictors_first_stress_is_the_centrifugal_tension():
    """The predictor (the first tangent of a load step takes the resultants in equilibrium with
    the step's load) on a straight uniform blade at rest: the axial force of the load outboard,
    N(s) = m Omega^2 (R (L - s) + (L^2 - s^2) / 2) with R the hub radius, at the Gauss points,
    no shear, torsion or bending.  The discrete values are exact: N is quadratic, and the
    two-point rule integrates N times the quadratic element's shape slopes (cubic) exactly."""
    mass, length, hub, omega = 3.0, 2.0, 0.5, 7.0
    section = symblade.Section(mass_per_length=mass, EA=4e6, EI_flap=3e2, EI_lag=5e2, GJ=2e2,
                               mass_inertia_flap=0.0, mass_inertia_lag=0.0)
    model = fem_statics.build_model(symblade.Blade(length=length, section=section,
                                                   hub_radius=hub), 4)
    loads = fem_statics.StaticLoads(rotor_speed_squared=omega**2)
    nodes = model.reference_nodes()
    table = model.loaded_table(loads, 1.0)
    strains = np.empty(model.gauss_span.shape + (6,))
    jacobians = np.empty(model.gauss_span.shape + (6, fem_statics.ELEMENT_VALUES))
    fem_statics._statics().element_strains(nodes, model.lengths, table, strains, jacobians)
    residual = fem_statics.linearise(model, nodes, table, loads, 1.0).residual
    stress = fem_statics.equilibrium_resultants(model, jacobians, residual)
    s = model.gauss_span
    tension = mass * omega**2 * (hub * (length - s) + (length**2 - s**2) / 2.0)
    assert np.abs(strains).max() == 0.0  # C e is zero: the stress is the predictor's alone
    np.testing.assert_allclose(stress[..., 0], tension, rtol=1e-12, atol=0.0)
    assert np.abs(stress[..., 1:]).max() < 1e-12 * tension.max()


def test_the_reintegrated_positions_carry_the_linearised_force_resultants():
    """The first Newton increment of blade IV at 6 Hz from the straight blade (16 elements, the
    predictor's tangent), then the positions re-integrated from the root: the rotations and the
    clamp are untouched, the force resultants C e of the new iterate (its strains evaluated
    afresh by the kernel) are those of the linearised strains (measured 8.9e-10 of the largest:
    the strains' rounding times the shear penalty), and the residual, which the linear move of
    the positions filled with the stiff axis' stretch, falls by orders of magnitude (measured
    3.2e-6 of it: 8.4e4 against 2.7e10)."""
    model = fem_statics.build_model(symblade.princeton_blade("IV"), 16,
                                    deformed_modes.MODAL_SHEAR_PENALTY)
    loads = _centrifugal(6.0)
    kernels = fem_statics._statics()
    table = model.loaded_table(loads, 1.0)
    nodes = model.reference_nodes()
    shape = model.gauss_span.shape
    strains, jacobians = np.empty(shape + (6,)), np.empty(shape + (6, fem_statics.ELEMENT_VALUES))
    kernels.element_strains(nodes, model.lengths, table, strains, jacobians)
    state = fem_statics.linearise(model, nodes, table, loads, 1.0)
    stress = fem_statics.equilibrium_resultants(model, jacobians, state.residual)
    correction = np.empty((model.n_elements, fem_statics.ELEMENT_VALUES,
                           fem_statics.ELEMENT_VALUES))
    kernels.element_strain_curvature(nodes, model.lengths, table, np.ascontiguousarray(stress),
                                     correction)
    band = np.empty_like(state.band)
    fem_statics._scatter(np.zeros((model.n_elements, fem_statics.ELEMENT_VALUES)), correction,
                         np.empty(band.shape[1]), band, np.empty(6))
    increment = fem_statics.band_to_dense(state.band + band)
    increment = np.linalg.solve(increment, -state.residual)
    moved = nodes.copy()
    moved[1:] += increment.reshape(-1, 6)
    linearised = strains + np.einsum("eqia,ea->eqi", jacobians,
                                     fem_statics._element_values(model, increment))
    reintegrated = fem_statics._reintegrated(model, moved.copy(), table, linearised)

    assert np.array_equal(reintegrated[:, 3:], moved[:, 3:])
    assert np.array_equal(reintegrated[0], nodes[0])
    kernels.element_strains(reintegrated, model.lengths, table, strains, jacobians)
    forces = np.einsum("eqij,eqj->eqi", model.stiffness, strains)[..., :3]
    expected = np.einsum("eqij,eqj->eqi", model.stiffness, linearised)[..., :3]
    assert np.abs(forces - expected).max() < 1e-8 * np.abs(expected).max()
    residuals = [np.linalg.norm(fem_statics.linearise(model, x, table, loads, 1.0).residual)
                 for x in (moved, reintegrated)]
    assert residuals[1] < 1e-3 * residuals[0], residuals

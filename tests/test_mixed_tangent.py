"""The tangent of a blade rigid in shear with its stiff strains in mixed form
(symblade.fem.mixed_tangent).

Oracles: the kernels' own tangent K_T (the Hessian of symblade.theory.statics), the section
resultants C e of a converged equilibrium, and a dense solve with K_T.
"""
import dataclasses
import math

import numpy as np
import pytest

import symblade
from symblade.analysis import deformed_modes
from symblade.fem import kernels
from symblade.fem import mixed_tangent
from symblade.fem import statics as fem_statics


def _centrifugal(speed_hz):
    return fem_statics.StaticLoads(rotor_speed_squared=(2.0 * math.pi * speed_hz) ** 2)


@pytest.fixture(scope="module")
def blade_iv():
    """Blade IV (shear centre and tension centre off the pitch axis, pitch 15 deg) at 6 Hz on
    8 elements: model, equilibrium nodes, loads."""
    model = fem_statics.build_model(symblade.princeton_blade("IV"), 8,
                                    deformed_modes.MODAL_SHEAR_PENALTY)
    loads = _centrifugal(6.0)
    nodes, _ = fem_statics.solve(model, loads)
    return model, nodes, loads


def _strains(model, nodes):
    shape = model.gauss_span.shape
    strains = np.empty(shape + (6,))
    jacobians = np.empty(shape + (6, fem_statics.ELEMENT_VALUES))
    kernels.statics_module().element_strains(np.ascontiguousarray(nodes), model.lengths,
                                             model.table, strains, jacobians)
    return strains, jacobians


def _load_forces(model, nodes, loads):
    """The loads' generalised forces: minus the residual of the potential without strain
    energy (every C_ij zero)."""
    table = model.loaded_table(loads, 1.0)
    columns = kernels.statics_module().STATION_PARAMETERS
    for i in range(6):
        for j in range(i, 6):
            table[..., columns.index(f"C_{i + 1}{j + 1}")] = 0.0
    return fem_statics.linearise(model, nodes, table, loads, 1.0).residual


def test_the_stiff_split_of_the_section_stiffness_is_exact(blade_iv):
    """C = C_0 + P^T G_s P with G_s = diag(EA, GA, GA) (a classic section's centred stiffness)
    and C_0 free of them: its centred stiffness keeps only torsion and bending."""
    model, _, _ = blade_iv
    projection, stiff, rest = mixed_tangent.penalty_split(model)
    section = model.blade.section
    penalty = fem_statics.shear_stiffness(max(section.EI_flap, section.EI_lag), model.blade.length,
                                          deformed_modes.MODAL_SHEAR_PENALTY)
    assert np.allclose(stiff, np.diag([section.EA, penalty, penalty]), rtol=1e-14,
                       atol=1e-14 * penalty)
    rebuilt = rest + np.swapaxes(projection, -1, -2) @ stiff @ projection
    assert np.allclose(rebuilt, model.stiffness, rtol=0.0, atol=1e-15 * penalty)
    # the stiff strains carry no energy in C_0: C_0 annihilates the strains that only stretch
    # or shear (those with zero torsion and curvatures)
    assert np.abs(rest[..., :3]).max() < 1e-14 * penalty


def test_the_recovered_resultants_are_those_of_the_equilibrium(blade_iv):
    """At the converged steady state the resultants in equilibrium with the loads equal the
    section resultants C e (to the residual's round-off); on the straight blade under the same
    loads (no equilibrium) they do not."""
    model, nodes, loads = blade_iv
    strains, jacobians = _strains(model, nodes)
    recovered = mixed_tangent.equilibrium_resultants(model, jacobians,
                                                     _load_forces(model, nodes, loads))
    constitutive = np.einsum("eqij,eqj->eqi", model.stiffness, strains)
    scale = np.abs(constitutive).max()
    assert np.abs(recovered - constitutive).max() < 1e-8 * scale
    straight = model.reference_nodes()
    strains, jacobians = _strains(model, straight)
    recovered = mixed_tangent.equilibrium_resultants(model, jacobians,
                                                     _load_forces(model, straight, loads))
    assert np.abs(recovered - np.einsum("eqij,eqj->eqi", model.stiffness, strains)).max() \
        > 1e-2 * scale


def test_the_saddle_point_system_solves_with_the_tangent(blade_iv):
    """K_T^-1 f from the mixed system against a dense solve with the kernels' K_T: the same to
    the condition of K_T (whose entries hold the penalty) times eps."""
    model, nodes, loads = blade_iv
    dense = fem_statics.band_to_dense(
        fem_statics.linearise(model, nodes, model.loaded_table(loads, 1.0), loads, 1.0).band)
    solver = mixed_tangent.MixedTangent(model, nodes, loads)
    load = np.random.default_rng(5).standard_normal((dense.shape[0], 3))
    expected = np.linalg.solve(dense, load)
    bound = np.linalg.cond(dense) * np.finfo(float).eps
    got = solver.solve(load)
    assert np.abs(got - expected).max() < 10.0 * bound * np.abs(expected).max()
    out = np.empty(dense.shape[0])
    solver.solver().vector(load[:, 0], out)
    assert np.array_equal(out, got[:, 0])


def test_the_modal_models_speed_free_parts_solve_as_the_ones_kept_by_value(blade_iv):
    """The speed-free parts the modal model keeps give the same solves, bit for bit, as those
    of the cache by value; a load on a single value (mostly exact zeros, which the solve does
    not skip) against the dense solve with the kernels' K_T."""
    model, nodes, loads = blade_iv
    kept = deformed_modes.modal_model(symblade.princeton_blade("IV"), 8).mixed
    assert kept is not None
    by_value = mixed_tangent.MixedTangent(model, nodes, loads)
    from_model = mixed_tangent.MixedTangent(model, nodes, loads, kept)
    dense = fem_statics.band_to_dense(
        fem_statics.linearise(model, nodes, model.loaded_table(loads, 1.0), loads, 1.0).band)
    load = np.zeros(dense.shape[0])
    load[-4] = 1.0  # a tip moment
    expected = np.linalg.solve(dense, load)
    got = from_model.solve(load)
    assert np.array_equal(got, by_value.solve(load))
    bound = np.linalg.cond(dense) * np.finfo(float).eps
    assert np.abs(got - expected).max() < 10.0 * bound * np.abs(expected).max()


def test_only_blades_rigid_in_shear_take_it():
    """Sections rigid in shear take the mixed form; sections with GA, the factorised K_T."""
    assert mixed_tangent.rigid_in_shear(symblade.princeton_blade("IV"))
    section = symblade.princeton_blade("IV").section
    flexible = dataclasses.replace(symblade.princeton_blade("IV"), section=dataclasses.replace(
        section, GA_flap=1e8, GA_lag=1e8))
    assert not mixed_tangent.rigid_in_shear(flexible)


def test_the_first_frequency_at_rest_is_that_of_the_straight_element():
    """Blade IV at rest on 128 elements: the deformed path's first frequency (the straight
    configuration, the shear penalty in mixed form) against the linear element's in deformation
    coordinates at 256 elements (accurate on any mesh).  Measured 1.4e-8 (the penalty's shear
    flexibility and the discretisation; 1.3e-8 at 64 elements); with K_T factorised as formed
    its round-off left 7.3e-6 (3.7e-7 at 64 elements)."""
    blade = symblade.princeton_blade("IV")
    reference = symblade.solve(blade, 0.0, n_elements=256, n_modes=2).frequencies_hz[0]
    deformed = symblade.solve(blade, 0.0, n_elements=128, n_modes=2, equilibrium="deformed")
    assert abs(deformed.frequencies_hz[0] / reference - 1.0) < 1e-7

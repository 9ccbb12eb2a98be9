"""The labels' coordinates about a deformed state: the inverses of the local maps in closed
form and the stiffness transformed to those coordinates by node blocks
(symblade.fem.deformed.local_transformations_and_inverses, transformed_upper).

Oracles: numpy's general inverse of each 6 x 6 map, and the dense product A^-T K A^-1 of the
whole block-diagonal A^-1 with the dense K."""
from dataclasses import replace

import numpy as np
import pytest

import symblade
from symblade.analysis import deformed_modes
from symblade.analysis.statics import equilibrium_nodes
from symblade.fem import deformed as fem_deformed
from symblade.linalg.banded import BandMatrix

N_ELEMENTS = 8


def swept(blade):
    """The blade along an axis curved in the rotor plane (the axis frames in the maps)."""
    x = np.linspace(0.0, blade.length, 9)
    axis = symblade.ReferenceAxis(np.column_stack([x, 0.03 * x**2, np.zeros_like(x)]))
    return replace(blade, length=axis.length, axis=axis)


@pytest.fixture(scope="module", params=["IV", "III swept"])
def deformed_state(request):
    """(the modal model, the nodal values, K_T's upper band) of the blade at 6 Hz."""
    blade = symblade.princeton_blade(request.param.split()[0])
    if request.param.endswith("swept"):
        blade = swept(blade)
    result = symblade.solve(blade, 6.0, N_ELEMENTS, 4, equilibrium="deformed")
    model = deformed_modes.modal_model(blade, N_ELEMENTS)
    return (model, equilibrium_nodes(result.equilibrium),
            fem_deformed.general_to_upper(result.equilibrium.tangent))


def test_the_closed_form_inverses_are_the_maps_inverses(deformed_state):
    model, nodes, _ = deformed_state
    maps, inverses = fem_deformed.local_transformations_and_inverses(model.statics, nodes,
                                                                      model.offsets)
    assert np.abs(nodes[:, 3:]).max() > 0.1  # sections turned: R and T are not the identity
    assert np.allclose(inverses, np.linalg.inv(maps), rtol=0.0, atol=1e-13)


def test_the_block_transformation_is_the_dense_product(deformed_state):
    model, nodes, upper = deformed_state
    _, inverses = fem_deformed.local_transformations_and_inverses(model.statics, nodes,
                                                                   model.offsets)
    inverses = inverses[1:]  # the free nodes'
    n = upper.shape[0]
    dense_inverse = np.zeros((n, n))
    for k, block in enumerate(inverses):
        dense_inverse[6 * k:6 * k + 6, 6 * k:6 * k + 6] = block
    stiffness = BandMatrix(upper).toarray()
    expected = dense_inverse.T @ stiffness @ dense_inverse
    transformed = BandMatrix(fem_deformed.transformed_upper(upper, inverses)).toarray()
    assert np.abs(transformed - expected).max() <= 1e-13 * np.abs(expected).max()


def test_the_local_maps_python_twin_is_the_compiled_kernel():
    """An uncompiled call of the labels' local maps runs their NumPy twin
    (symblade.kernel_cache.python_twin): the same maps and inverses, to rounding."""
    from symblade import kernel_cache

    rng = np.random.default_rng(3)
    n = 7
    rotations = np.linalg.qr(rng.standard_normal((n, 3, 3)))[0]
    inverse_transpose = np.eye(3) + 0.3 * rng.standard_normal((n, 3, 3))
    offsets = np.tile(np.eye(6), (n, 1, 1))
    offsets[:, :3, 3:] = 0.1 * rng.standard_normal((n, 3, 3))
    compiled = [np.empty((n, 6, 6)) for _ in range(2)]
    twin = [np.empty((n, 6, 6)) for _ in range(2)]
    fem_deformed._local_maps(rotations, inverse_transpose, offsets, *compiled)
    kernel_cache.own_stand_in(fem_deformed._local_maps.py_func)(rotations, inverse_transpose,
                                                                 offsets, *twin)
    for mine, theirs in zip(compiled, twin):
        assert np.allclose(mine, theirs, rtol=0, atol=1e-13)
    assert np.allclose(compiled[0] @ compiled[1], np.eye(6), atol=1e-12)

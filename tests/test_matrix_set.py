"""The solver takes the matrix set as the theory declares it: roles, powers of Omega, factors."""
import dataclasses
import math
import warnings

import numpy as np
import pytest

import symblade
from symblade.fem import kernels
from symblade.fem.assembly import assemble
from symblade.linalg.banded import BandMatrix
from symblade.analysis.modal import solve_matrices


def test_the_declared_set_is_equation_three():
    terms = {t["name"]: (t["role"], t["speed_power"], t["factor"])
             for t in kernels.declarations().MATRICES}
    assert terms == {"Ks": ("stiffness", 0, 1.0), "Kf": ("stiffness", 2, -1.0),
                     "Kg": ("stiffness", 2, 1.0), "Dg": ("gyroscopic", 1, 2.0),
                     "Ms": ("mass", 0, 1.0), "Mr": ("mass", 0, 1.0)}
    m = assemble(symblade.princeton_blade("IV"), 8)
    assert np.array_equal(m.mass().toarray(), m.Ms.toarray() + m.Mr.toarray())
    omega = 2 * math.pi * 6.0
    expected = m.Ks.toarray() + omega**2 * (m.Kg.toarray() - m.Kf.toarray())
    assert np.array_equal(m.stiffness(omega).toarray(), expected)
    assert np.array_equal(m.gyroscopic(omega).toarray(), 2 * omega * m.Dg.toarray())


def test_a_damping_matrix_of_the_theory_is_carried_by_the_state_space_solver():
    """Mass-proportional damping C = a M keeps |lambda| = the undamped omega (lambda^2 + a lambda
    + omega^2 = 0) and gives zeta = a / (2 omega); the same term zero for the blade leaves the
    solve on the gyroscopic path, bit for bit and without a warning."""
    blade = symblade.princeton_blade("III")
    matrices = assemble(blade, 8)
    undamped = solve_matrices(matrices, blade, 0.0, 6)
    term = dict(name="Cm", role="damping", speed_power=0, factor=0.3, description="test")

    def with_damping(band):
        return dataclasses.replace(matrices, terms=(*matrices.terms, term),
                                   matrices={**matrices.matrices, "Cm": BandMatrix(band)})

    result = solve_matrices(with_damping(matrices.mass().upper), blade, 0.0, 6)
    assert result.method.startswith("sparse-state-space")
    np.testing.assert_allclose(result.natural_frequencies_hz, undamped.frequencies_hz, rtol=1e-9)
    omega = 2 * math.pi * undamped.frequencies_hz
    np.testing.assert_allclose(result.damping_ratios, 0.3 / (2 * omega), rtol=1e-6)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        zero = solve_matrices(with_damping(np.zeros_like(matrices.mass().upper)), blade, 0.0, 6)
    assert zero.method == undamped.method
    assert np.array_equal(zero.frequencies_hz, undamped.frequencies_hz)
    assert np.array_equal(zero.vectors, undamped.vectors)


@pytest.mark.parametrize("name", ["princeton_IV.toml", "Test01_nonunif_blade.bmi"])
def test_element_matrices_of_some_outputs_are_those_of_all(name):
    """assembly.element_matrices(..., outputs=("Ks",)): the Ks of every element as the call for
    every output gives it, bit for bit, chunk by chunk (kernels.leading_blocks: the full layout
    of a fine mesh is not held beside it), on the closed-form (uniform) and quadrature paths."""
    from symblade.fem import assembly
    from symblade.io.formats import read_blade_file
    from symblade.io.shipped import data_path

    blade = read_blade_file(data_path(name)).blade
    n = kernels.ELEMENT_CHUNK + 5  # more than one chunk
    every = assembly.element_matrices(blade, n, 3)
    ks = assembly.element_matrices(blade, n, 3, outputs=("Ks",))
    assert ks.shape == (n, 1) + every.shape[2:]
    assert np.array_equal(ks[:, 0], every[:, kernels.declarations().OUTPUTS.index("Ks")])

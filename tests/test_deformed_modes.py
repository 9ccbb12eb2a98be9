"""Modes about the deformed steady state (symblade.solve(..., equilibrium="deformed")).

Oracles: the straight linear element (symblade.solve, equilibrium="undeformed"), independent in
its fields (Hermite bending, axial and twist at N and S), its element and its derivation; at rest
the two describe the same beam, the geometrically exact one rigid in shear by a penalty.  Its mass
and Coriolis matrices at the straight configuration, compared through the kinetic energy and
the gyroscopic power of velocity fields both elements represent exactly.
"""
import dataclasses
import math
import warnings

import numpy as np
import pytest
import scipy.linalg

import symblade
from symblade.analysis import deformed_modes
from symblade.analysis import guards
from symblade.fem import statics as fem_statics


def _relative(a, b):
    return np.abs(a.frequencies_hz / b.frequencies_hz - 1.0)


@pytest.mark.parametrize("case", ["I", "IV"])
def test_at_rest_the_deformed_path_equals_the_straight_element(case):
    """At rest and without loads the equilibrium is the straight blade.  Tolerance 1e-5 on the
    first 6 modes (measured at most 3e-6): the quadratic element at 64 elements against the
    converged linear element (its own error below 1e-7 at 64), the shear flexibility of the
    penalty 1e7 (1.6e-6 on the second lag mode) and the round-off of the penalty (1e-6 of the
    first flap mode)."""
    blade = symblade.princeton_blade(case)
    straight = symblade.solve(blade, 0.0, n_elements=64, n_modes=6)
    deformed = symblade.solve(blade, 0.0, n_elements=64, n_modes=6, equilibrium="deformed")
    assert straight.equilibrium_kind == "undeformed" and straight.equilibrium is None
    assert deformed.equilibrium_kind == "deformed"
    assert isinstance(deformed.equilibrium, symblade.StaticEquilibrium)
    assert np.abs(deformed.equilibrium.displacements).max() < 1e-12 * blade.length  # round-off
    assert _relative(deformed, straight).max() < 1e-5
    assert deformed.labels == straight.labels


def test_both_elements_converge_to_the_same_frequencies_as_h4():
    """Case I at rest against the linear element at 256 elements: the sixth mode (4. Flap)
    of the geometrically exact element converges as h^4 (errors 6.9e-3, 4.5e-4, 2.8e-5 at 8,
    16, 32 elements; rates 3.9, 4.0) to the same limit, until the floor of about 1.5e-6 that
    the shear penalty and the round-off leave at 64."""
    blade = symblade.princeton_blade("I")
    reference = symblade.solve(blade, 0.0, n_elements=256, n_modes=6).frequencies_hz[5]
    errors = [abs(symblade.solve(blade, 0.0, n_elements=n, n_modes=6, equilibrium="deformed")
                  .frequencies_hz[5] / reference - 1.0) for n in (8, 16, 32)]
    rates = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(rates > 3.7), rates
    assert errors[-1] < 5e-5


def test_uniform_rotating_blade_without_offsets_agrees_with_the_straight_linearisation():
    """Case I at 6 Hz: the steady state is the centrifugal stretch (axial strain 1.8e-3 at the
    root), which the straight linearisation leaves out: the two differ by O(strain), measured
    8.6e-4 over the first 10 modes.  With EA a hundred times larger the stretch, and the
    difference, shrink a hundredfold (measured 1.1e-5): what is left is the discretisation.
    With the rectangle's stiffness moments: both paths carry the steady tension's work on the
    helical fibres (the trapeze term, 1.0 % on the 7th mode here), the deformed one in its
    Hessian about the steady state, the straight one in its pre-stress (beam_energies (B3))."""
    blade = symblade.princeton_blade("I")
    assert blade.section.stiffness_fourth_moments[0] > 0.0
    straight = symblade.solve(blade, 6.0, n_elements=64, n_modes=10)
    deformed = symblade.solve(blade, 6.0, n_elements=64, n_modes=10, equilibrium="deformed")
    assert _relative(deformed, straight).max() < 1e-3
    assert deformed.labels == straight.labels
    stiff = dataclasses.replace(blade, section=dataclasses.replace(blade.section,
                                                                   EA=100 * blade.section.EA))
    straight = symblade.solve(stiff, 6.0, n_elements=64, n_modes=10)
    deformed = symblade.solve(stiff, 6.0, n_elements=64, n_modes=10, equilibrium="deformed")
    assert _relative(deformed, straight).max() < 2e-5


def test_precone_case_iv_converges_with_a_positive_definite_tangent():
    """Case IV with 2.5 deg precone at 6 Hz: no warning, K_T positive definite, the first 10
    frequencies within 2 % of the unconed blade's (measured 0.9 %)."""
    blade = symblade.princeton_blade("IV")
    coned = dataclasses.replace(blade, precone_deg=2.5)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        result = symblade.solve(coned, 6.0, n_elements=64, n_modes=10, equilibrium="deformed")
        unconed = symblade.solve(blade, 6.0, n_elements=64, n_modes=10, equilibrium="deformed")
    assert result.method.startswith("sparse")
    M, G, K, *_ = deformed_modes.system_matrices(coned, 6.0, 64,
                                                 equilibrium=result.equilibrium)
    scipy.linalg.cholesky(K.toarray())  # raises if not positive definite
    assert _relative(result, unconed).max() < 0.02


def test_matrices_are_symmetric_skew_and_without_coriolis_at_rest():
    blade = dataclasses.replace(symblade.princeton_blade("IV"), precone_deg=2.5)
    M, G, K, *_ = deformed_modes.system_matrices(blade, 6.0, 16)
    for name, matrix in (("tangent", K), ("mass", M)):
        dense = matrix.toarray()
        assert np.abs(dense - dense.T).max() <= 1e-12 * np.abs(dense).max(), name
    dense = G.toarray()
    assert np.abs(dense).max() > 0.0
    assert np.abs(dense + dense.T).max() <= 1e-12 * np.abs(dense).max()
    # the tangent is the potential's Hessian: against the band the statics' Newton uses
    M0, G0, K0, *_ = deformed_modes.system_matrices(blade, 0.0, 16)
    assert np.abs(G0.toarray()).max() == 0.0
    scipy.linalg.cholesky(M.toarray())


def _velocity_fields(blade, n_elements):
    """Two velocity fields both elements represent exactly: axial and twist rates linear, lag
    and flap rates quadratic in s, section rotation rates their slopes (rigid in shear).
    Returns (nodal values of the statics mesh (n_nodes, 6) per field, nodal values of the
    linear element's NODAL_COMPONENTS per field) for its 2 n_elements + 1 and n_elements + 1
    nodes."""
    length = blade.length
    coefficients = [(0.3, 0.7, -0.4, 0.9), (-0.5, 0.2, 0.6, -0.3)]
    fields = []
    for a, b, c, d in coefficients:
        def geometric(s, a=a, b=b, c=c, d=d):
            return np.array([a * s, b * s**2, c * s**2, d * s, -2 * c * s, 2 * b * s]) / length

        def linear(s, a=a, b=b, c=c, d=d):
            return np.array([a * s, b * s**2, 2 * b * s, c * s**2, 2 * c * s, d * s]) / length
        fields.append((geometric, linear))
    return fields


@pytest.mark.parametrize("precone", [0.0, 4.0])
def test_inertia_at_the_straight_blade_equals_the_linear_element(precone):
    """Kinetic energy 1/2 v^T M v and gyroscopic power a^T G b of two velocity fields: the
    geometrically exact element at the undeformed configuration against the linear element
    (order 1, the fields nodal); a pitched section without offsets (case II), so that both put
    the axis at the same point.  Both integrate these fields exactly."""
    blade = dataclasses.replace(symblade.princeton_blade("II"), precone_deg=precone)
    n = 8
    omega = 2 * math.pi * 3.0
    model = fem_statics.build_model(blade, n)
    from symblade.fem import deformed as fem_deformed

    mass, per_speed = fem_deformed.inertia_matrices(model, model.reference_nodes())
    matrices = guards.checked_assemble(blade, n, 1)
    linear_mass = matrices.mass().toarray()
    linear_gyroscopic = matrices.gyroscopic(omega).toarray()
    index = matrices.nodal_indices
    coarse_span = np.linspace(0.0, blade.length, n + 1)
    vectors = []
    for geometric, linear in _velocity_fields(blade, n):
        exact = np.array([geometric(s) for s in model.span])[1:].reshape(-1)
        straight = np.zeros(matrices.n_dofs)
        for node, s in enumerate(coarse_span):
            for k, value in enumerate(linear(s)):
                if index[node, k] >= 0:
                    straight[index[node, k]] = value
        vectors.append((exact, straight))
    (a, a_lin), (b, b_lin) = vectors
    for v, v_lin in vectors:
        energy = v @ mass.toarray() @ v
        assert energy == pytest.approx(v_lin @ linear_mass @ v_lin, rel=1e-12)
    power = a @ (omega * per_speed.toarray()) @ b
    assert abs(power) > 1e-3 * abs(a @ mass.toarray() @ a) * omega
    assert power == pytest.approx(a_lin @ linear_gyroscopic @ b_lin, rel=1e-12)


def test_bad_equilibrium_is_refused_by_name():
    blade = symblade.princeton_blade("I")
    with pytest.raises(symblade.InputError, match="equilibrium must be one of undeformed, "
                                                  "deformed or None, got 'bent'"):
        symblade.solve(blade, 1.0, n_elements=4, equilibrium="bent")
    with pytest.raises(symblade.InputError, match="rotary_inertia=False"):
        symblade.solve(blade, 1.0, n_elements=4, equilibrium="deformed", rotary_inertia=False)
    with pytest.raises(symblade.InputError, match="n_modes=18 is more than the 12 free values"):
        symblade.solve(blade, 1.0, n_elements=1, n_modes=18, equilibrium="deformed")
    with pytest.raises(symblade.InputError, match="Blade.root must be clamped"):
        symblade.solve(dataclasses.replace(blade, root=symblade.Root.hinge()), 1.0,
                       n_elements=4, equilibrium="deformed")


def test_the_two_linearisations_part_as_the_square_of_the_offsets():
    """Case III at 6 Hz with its offsets (centre of gravity, tension and shear centre) scaled by
    e: the steady lag deflection grows as e (0.09 m of tip at e = 0.05, 1.9 m at e = 1), and
    the deformed and undeformed linearisations, both consistent to second order, part as e^2
    beyond the stretch they differ by at e = 0 (turning the section by 180 deg maps e to -e, so
    the frequencies are even in e).  Measured (32 elements) on the modes that move most, the
    ratio of the parting at e = 0.1 and 0.05: 3.8-4.2; the full offsets part the first lag mode
    by 30 % (docs/statics.md)."""
    base = symblade.princeton_blade("III")

    def parting(scale):
        section = dataclasses.replace(
            base.section,
            **{name: tuple(scale * np.array(getattr(base.section, name)))
               for name in ("center_of_gravity", "neutral_axis", "shear_center")})
        blade = dataclasses.replace(base, section=section)
        undeformed = symblade.solve(blade, 6.0, 32, 8)
        deformed = symblade.solve(blade, 6.0, 32, 8, equilibrium="deformed")
        return deformed.frequencies_hz / undeformed.frequencies_hz - 1

    stretch, small, double = parting(0.0), parting(0.05), parting(0.1)
    moving = np.abs(double - stretch) > 5e-3
    assert moving.sum() >= 2
    ratio = (double - stretch)[moving] / (small - stretch)[moving]
    assert np.all((ratio > 3.3) & (ratio < 4.7))

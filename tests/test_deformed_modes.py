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
from symblade.analysis import guards, modal, modes
from symblade.fem import statics as fem_statics
from symblade.linalg.banded import BandMatrix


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


# --- energy shares: the rest of the tangent (centrifugal terms, steady stress) is split by its
# own diagonal blocks, as the straight element splits its K(Omega) - K(0); the strain energy by
# kind (symblade.analysis.modes)

def _test01():
    return symblade.read_bmodes(symblade.data_path("Test01_nonunif_blade.bmi")).blade


def _blade(name):
    return _test01() if name == "Test01" else symblade.princeton_blade(name)


def _deformed_parts(blade, speed, n_elements, n_modes):
    """(result, strain, rest, potential) of the modes about the deformed state: the kind
    energies, the rest's diagonal blocks (deformed_modes.energy_parts) and q^H K_T q."""
    system = deformed_modes.system_matrices(blade, speed, n_elements)
    stiffness, model, nodes = system[2], system[4], system[5]
    result = deformed_modes.modal_result(blade, speed, n_modes, "auto", system)
    strain, rest = deformed_modes.energy_parts(model, nodes, stiffness, result.vectors)
    return result, strain, rest, modes.quadratic_form(stiffness, result.vectors)


@pytest.mark.parametrize("name", ["IV", "Test01"])
def test_at_rest_the_tangent_is_its_material_part(name):
    """0 Hz, straight and unloaded: K_T is the strain energy's Hessian without stress, the
    material part J^T C J whose energy the kinds split, entry by entry to round-off; so the
    rest's blocks vanish and the shares are the kind energies' (blade IV: offsets and 15 deg
    pitch; Test01: twisted, offsets).  The whole K_T's own blocks there gave the first flap mode
    of Test01 0.50 torsion, of blade II 0.35 lag."""
    blade = _blade(name)
    system = deformed_modes.system_matrices(blade, 0.0, 16)
    stiffness, model, nodes = system[2], system[4], system[5]
    material = deformed_modes.material_stiffness(model, nodes)
    # measured 1.2e-16 and 1.8e-16 of the largest entry (the shear penalty's)
    assert np.abs(stiffness.upper - material.upper).max() < 1e-13 * np.abs(stiffness.upper).max()
    result, strain, rest, potential = _deformed_parts(blade, 0.0, 16, 4)
    # the round-off of the penalty's entries in q^H R q: measured 2e-6 and 8e-6 of the
    # potential, the shares 1e-7 from the kinds'
    assert np.abs(rest).max(axis=1).max() < 1e-4 * potential.min()
    np.testing.assert_allclose(result.participation, strain / strain.sum(axis=1)[:, None],
                               atol=1e-5)


@pytest.mark.parametrize("name, speed", [("II", 1.0), ("Test01", 0.5)])
def test_the_rest_is_split_as_the_straight_element_splits_its_rotation_part(name, speed):
    """At a low rotor speed (small steady deflection) the rest of K_T (K_T less its material
    part: the centrifugal terms and the steady stress on the second-order strains) is the
    straight element's rotation part K(Omega) - K(0), and its diagonal blocks over the same
    components (the lag and flap displacements of S with their rotations, the twist, the axial
    displacement of N, in the unpitched and untwisted section axes) split it alike, for a
    pitched (II, 15 deg) and a twisted blade with offsets (Test01).  Measured within 2.9e-4
    (II at 1 Hz, the rest 4-70 % of the modes' potential energy; Test01 at 0.5 Hz, 2-22 %),
    growing with the steady deflection as the speed squared (7e-5 and 9e-5 at half those
    speeds, 5e-3 for Test01 at 1 Hz); held to 2e-3.  The whole K_T's blocks, which split the
    rest before, are 0.24 off here (II, first flap mode at 1 Hz: 0.75 flap against 0.99)."""
    blade = _blade(name)
    deformed, strain, rest, potential = _deformed_parts(blade, speed, 32, 4)
    assert np.all(potential - strain.sum(axis=1) > 0.02 * potential)  # a rest to split
    rest = np.clip(rest, 0.0, None)
    straight = symblade.solve(blade, speed, 32, 4)
    matrices = guards.checked_assemble(blade, 32, modal.DEFAULT_ORDER)
    rotation = BandMatrix(matrices.stiffness(2.0 * math.pi * speed).upper
                          - matrices.stiffness(0.0).upper)
    assert deformed.labels == straight.labels
    np.testing.assert_allclose(rest / rest.sum(axis=1)[:, None],
                               modes.participation(straight.vectors, rotation,
                                                   matrices.dof_components), atol=2e-3)


def test_test01_flap_modes_take_no_torsion_share_under_rotation():
    """BModes Test01 (twisted, offsets), the first four modes up to its 1 Hz: the torsion
    shares stay those of the straight element, as the shapes do.  The whole K_T's diagonal
    blocks, which split the rest before, gave the first flap mode 0.036, 0.111, 0.244 torsion
    at 0.25, 0.5, 1 Hz (the straight element 0.0016-0.0006).  Measured within 0.0014 on the
    first flap mode (at rest too: the two elements' own difference) and below 0.01 on all
    four; held to 0.003 and 0.02."""
    blade = _test01()
    torsion = modes.COMPONENTS.index("torsion")
    for speed in (0.0, 0.25, 0.5, 1.0):
        straight = symblade.solve(blade, speed, 32, 4)
        deformed = symblade.solve(blade, speed, 32, 4, equilibrium="deformed")
        assert deformed.labels == straight.labels == ("1. Flap", "1. Lag", "2. Flap", "2. Lag")
        assert abs(deformed.participation[0, torsion]
                   - straight.participation[0, torsion]) < 3e-3, speed
        assert deformed.participation[:, torsion].max() < 0.02, speed


def test_pitched_blade_flap_mode_shares_agree_with_the_straight_element_under_rotation():
    """Princeton blade II (15 deg pitch, no offsets) at 6 Hz: the first flap mode's potential
    energy is 95 % centrifugal stiffening, which both elements split by the diagonal blocks of
    the same operator, and 5 % strain energy, which both split by the section's own centred
    strains (a pure flap mode at rest: 1.0 flap; the straight element's blade-frame blocks
    give 0.65).  Measured 4e-4 apart (0.9725 and 0.9729 flap); held to that strain fraction.
    The whole K_T's blocks gave 0.638 flap, 0.362 lag."""
    blade = symblade.princeton_blade("II")
    straight = symblade.solve(blade, 6.0, 32, 4)
    system = deformed_modes.system_matrices(blade, 6.0, 32)
    deformed = deformed_modes.modal_result(blade, 6.0, 4, "auto", system)
    assert deformed.labels == straight.labels
    flap = deformed.labels.index("1. Flap")
    vector = deformed.vectors[:, [flap]]
    fraction = (deformed_modes.kind_energies(system[4], system[5], vector).sum()
                / modes.quadratic_form(system[2], vector)[0])
    assert fraction < 0.06
    np.testing.assert_allclose(deformed.participation[flap], straight.participation[flap],
                               atol=fraction)
    lag = deformed.labels.index("1. Lag")  # measured 0.003 apart
    np.testing.assert_allclose(deformed.participation[lag], straight.participation[lag],
                               atol=0.01)


def test_case_iii_modes_are_named_as_the_deformed_multibody_chain_names_them():
    """Blade III at 6 Hz (offsets; the steady state deflects 1.9 m): symblade.mbs's chain about
    its own deformed equilibrium, labelled by the diagonal blocks of its joint coordinates'
    stiffness (flap and lag rotations, torsion, elongation), names the first ten modes as the
    elements do.  With the rest of K_T split by K_T's own blocks the elements named seven of
    them differently (2. Lag, 2. Tors, 3. Tors, 4. Tors, 5. Flap, 5. Tors, 6. Tors)."""
    from symblade.mbs import chain

    blade = symblade.princeton_blade("III")
    multibody = chain.solve(blade, 6.0, 64, 10, reference="deformed")
    deformed = symblade.solve(blade, 6.0, 16, 10, equilibrium="deformed")
    # the same modes: 16 elements within 5e-4 of the chain's extrapolation (docs/statics.md);
    # the 64-body chain itself within 1e-2
    assert np.abs(deformed.frequencies_hz / multibody.frequencies_hz - 1).max() < 1e-2
    assert deformed.labels == tuple(multibody.labels)

"""The energy shares that name modes do not depend on the reference axis.

One physical blade described about two reference points (every offset of its sections shifted
by the same vector) must get the same shares and labels, on the linear element and on the
geometrically exact one; the earlier measure (diagonal blocks of K over the degrees of freedom,
``modes.participation``) is so on the straight element, whose degrees of freedom sit at N and
S, but not on curved blades (docs/validation-blades.md).  Under rotation the reference
point moves along the rotor axis only (a shift across it would move the blade off the radial
line through the hub, another blade).  Oracles: the blade itself, described twice; the shares of
a section without offsets, whose bending and extension do not couple."""
import math
from dataclasses import replace

import numpy as np
import pytest

import symblade
from symblade.analysis import modes

N_ELEMENTS = 16
N_MODES = 8


def described_about(blade, shift):
    """The same blade about the reference point ``shift`` (eta, zeta) [m] in the section
    frame from its own: every offset moved by -shift."""
    def moved(point):
        return (point[0] - shift[0], point[1] - shift[1])
    section = blade.section
    return replace(blade, section=replace(
        section, center_of_gravity=moved(section.center_of_gravity),
        neutral_axis=moved(section.neutral_axis), shear_center=moved(section.shear_center)))


def along_rotor_axis(blade, distance):
    """(eta, zeta) of a step ``distance`` [m] along the rotor axis (the rotor frame's z) in the
    frame of the blade's pitched section."""
    pitch = math.radians(blade.section.pitch_deg)
    return (distance * math.sin(pitch), distance * math.cos(pitch))


def swept(blade):
    """The blade along an axis curved in the rotor plane (lag): its flap axis stays the rotor
    axis, so a step of the reference point along it is the same step at every section."""
    x = np.linspace(0.0, blade.length, 9)
    axis = symblade.ReferenceAxis(np.column_stack([x, 0.03 * x**2, np.zeros_like(x)]))
    return replace(blade, length=axis.length, axis=axis)


CASES = [  # (blade, equilibrium, rotor speed [Hz], shift: None along the rotor axis)
    ("IV", "undeformed", 0.0, (0.12, -0.05)),
    ("IV", "undeformed", 6.0, None),
    ("IV", "deformed", 0.0, (0.12, -0.05)),
    ("IV", "deformed", 6.0, None),
    ("III swept", "deformed", 0.0, None),
    ("III swept", "deformed", 6.0, None),
]


@pytest.mark.parametrize("case, equilibrium, speed, shift", CASES)
def test_moving_the_reference_point_leaves_shares_and_labels(case, equilibrium, speed, shift):
    blade = symblade.princeton_blade(case.split()[0])  # offsets; IV: 15 deg pitch
    if case.endswith("swept"):
        blade = swept(blade)
    if shift is None:
        shift = along_rotor_axis(blade, 0.1)
    moved = described_about(blade, shift)
    first, second = (symblade.solve(b, speed, N_ELEMENTS, N_MODES, equilibrium=equilibrium)
                     for b in (blade, moved))
    # the straight element keeps its frequencies to round-off (1e-12); the geometrically exact
    # one (its shear penalty, docs/statics.md, and the solved steady state) to 2e-7 at rest and
    # 5e-6 at 6 Hz, its shares to 2e-6 and 6e-5 (measured): held to ten times that
    tolerance = 1e-9 if equilibrium == "undeformed" else (2e-5 if speed == 0 else 6e-4)
    # the same physical blade: the same frequencies (the theory's own invariance)
    np.testing.assert_allclose(second.frequencies_hz, first.frequencies_hz, rtol=tolerance / 10)
    np.testing.assert_allclose(second.participation, first.participation, atol=tolerance)
    assert second.labels == first.labels


def test_the_shares_sum_the_strain_energy_of_an_uncoupled_blade():
    """A section without offsets or pitch: each mode is pure flap, lag, torsion or extension,
    and its share of its own kind is 1."""
    blade = symblade.princeton_blade("I")
    result = symblade.solve(blade, 0.0, N_ELEMENTS, N_MODES)
    np.testing.assert_allclose(result.participation.max(axis=1), 1.0, atol=1e-9)
    np.testing.assert_allclose(result.participation.sum(axis=1), 1.0, rtol=1e-12)


@pytest.mark.parametrize("case", ["IV", "III swept"])
def test_at_rest_the_kinds_energies_sum_to_the_potential_energy(case):
    """At rest the tangent of the geometrically exact element is the strain energy's Hessian
    (no stress, no centrifugal terms): the kinds' strain energies from the strain Jacobians sum
    to q^H K_T q of every mode."""
    from symblade.analysis import deformed_modes

    blade = symblade.princeton_blade(case.split()[0])
    if case.endswith("swept"):
        blade = swept(blade)
    system = deformed_modes.system_matrices(blade, 0.0, N_ELEMENTS)
    stiffness, model, nodes = system[2], system[4], system[5]
    result = deformed_modes.modal_result(blade, 0.0, N_MODES, "auto", system)
    energies = deformed_modes.kind_energies(model, nodes, result.vectors)
    # measured: within 5e-7 (IV) and 5e-6 (swept) of each other, the order of the shear
    # penalty's own share of the modes (1 / MODAL_SHEAR_PENALTY)
    np.testing.assert_allclose(energies.sum(axis=1),
                               modes.quadratic_form(stiffness, result.vectors), rtol=2e-5)


@pytest.mark.parametrize("htc, labels", [
    ("IEA_15MW_RWT_WTG_bodies_noFPM.htc", ("1. Flap", "1. Lag", "2. Flap", "2. Lag")),
    ("DTU_10MW_RWT.htc", ("1. Flap", "1. Lag", "2. Flap", "2. Lag")),
])
def test_curved_blades_bend_without_axial_energy(htc, labels):
    """Pre-bent blades whose neutral axes lie far from their c2_def axes: their bending modes
    store next to nothing in axial strain (the diagonal blocks of K at the reference axis gave
    the DTU blade's first lag mode 49 % "elongation")."""
    import warnings

    with warnings.catch_warnings():  # the IEA set ends short of the axis' end: held, as it says
        warnings.simplefilter("ignore", symblade.SymbladeWarning)
        blade = symblade.read_hawc2_htc(symblade.data_path(htc)).blade()
    result = symblade.solve(blade, 0.0, 32, 4)
    assert result.labels == labels
    elongation = modes.COMPONENTS.index("elongation")
    assert result.participation[:, elongation].max() < 0.01
    kinds = [modes.COMPONENTS.index(modes.kind_of(label)) for label in labels]
    assert all(result.participation[k, kind] > 0.85 for k, kind in enumerate(kinds))

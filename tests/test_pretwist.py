"""Pre-twist: the helical fibres' extension-twist coupling and twist stiffening.

A uniform strip twisted linearly by 90 deg over its length, with S = N = M at the centre: by
symmetry its third moments vanish and bending stays apart from the extension-twist pair, whose
energy density is 1/2 (EA u'^2 + 2 k I_p u' phi' + (GJ + k^2 J_4) phi'^2) (I_p = int E p^2,
J_4 = int E p^4).  With constant coefficients and clamped-free ends that pair has the exact
modes sin((2n - 1) pi x / 2L) for both fields.
"""
import math

import numpy as np
import pytest

import symblade
from symblade.fem import kernels
from symblade.fem.sections import kernel_values

CHORD, THICKNESS, LENGTH = 0.1, 0.01, 1.0
YOUNG, SHEAR, DENSITY = 2.1e11, 8.1e10, 7850.0
TWIST_DEG = 90.0


def strip(pitch_deg=0.0):
    return symblade.Section.rectangle(CHORD, THICKNESS, YOUNG, SHEAR, DENSITY, 1.0,
                                      pitch_deg=pitch_deg)


def twisted_strip_blade():
    table = symblade.SectionTable((0.0, LENGTH), (strip(0.0), strip(TWIST_DEG)))
    return symblade.Blade(length=LENGTH, section=table)


def _pair_stiffness(section, rate):
    """(EA, k I_p, GJ + k^2 J_4) from the section data, the oracle's own arithmetic."""
    polar = section.EI_flap + section.EI_lag
    eta4, _, eta2zeta2, _, zeta4 = section.stiffness_fourth_moments
    return section.EA, rate * polar, section.GJ + rate**2 * (eta4 + 2 * eta2zeta2 + zeta4)


def test_condensed_twist_stiffness_is_chus_thin_strip_result():
    """The generated station kernel, axial condensed: GJ + k^2 E (b^5 t + b t^5) / 180, the
    classical thin-strip GJ + E b^5 t k^2 / 180 (attributed to Chu 1951; the formula is worked
    out by hand in the module docstring's terms: int E p^4 - (int E p^2)^2 / EA for a
    rectangle) and its thickness-direction twin."""
    rate = math.radians(TWIST_DEG) / LENGTH
    section = strip()
    module = kernels.station_module()
    values = dict(kernel_values(section), twist_rate=rate, radius=1.0,
                  **{name: 0.0 for name in ("N_x", "Q_y", "Q_z", "M_x", "M_y", "M_z")})
    arguments = kernels.table(kernels.declarations().STATION_PARAMETERS, values, 1)[0]
    fields = kernels.declarations().FIELDS
    densities = np.zeros((len(kernels.declarations().OUTPUTS), len(fields), len(fields)))
    module.density_matrices(*arguments, densities)
    du, dphi = fields.index("du"), fields.index("dphi")
    stiffness = densities[0]
    condensed = stiffness[dphi, dphi] - stiffness[du, dphi] ** 2 / stiffness[du, du]
    chu = section.GJ + rate**2 * YOUNG * (CHORD**5 * THICKNESS + CHORD * THICKNESS**5) / 180
    assert condensed == pytest.approx(chu, rel=1e-12)
    assert condensed / section.GJ - 1 > 0.1  # an 11 % stiffening for this strip: not negligible


def test_extension_twist_pair_of_a_twisted_strip_matches_the_exact_solution():
    rate = math.radians(TWIST_DEG) / LENGTH
    section = strip()
    ea, coupling, twist_stiffness = _pair_stiffness(section, rate)
    stiffness = np.array([[ea, coupling], [coupling, twist_stiffness]])
    inertia = np.diag([section.mass_per_length,
                       section.mass_inertia_flap + section.mass_inertia_lag])
    exact = np.sqrt(np.linalg.eigvals(np.linalg.solve(inertia, stiffness)).real)
    torsion_wave, axial_wave = np.sort(exact)
    result = symblade.solve(twisted_strip_blade(), 0.0, 64, 24)
    for kind, wave in (("Tors", torsion_wave), ("Long", axial_wave)):
        found = [f for f, label in zip(result.frequencies_hz, result.labels)
                 if label.endswith(kind)]
        expected = [(2 * n - 1) * wave / (4 * LENGTH) for n in range(1, len(found) + 1)]
        assert len(found) >= 1
        assert np.allclose(found, expected, rtol=1e-7), kind
    # without the helix the torsion would be the plain GJ wave: the coupling is really there
    plain = math.sqrt(section.GJ / inertia[1, 1]) / (4 * LENGTH)
    first_torsion = next(f for f, label in zip(result.frequencies_hz, result.labels)
                         if label == "1. Tors")
    assert first_torsion / plain - 1 > 0.03


def test_equal_bending_stiffnesses_make_pre_twist_invisible_to_bending():
    """A section with EI_flap = EI_lag has no preferred axis: turning it along the span changes
    no bending frequency (the helper check of the pre-twist path that needs no literature)."""
    square = symblade.Section.rectangle(0.02, 0.02, YOUNG, SHEAR, DENSITY, 0.141 * 3)
    straight = symblade.Blade(length=LENGTH, section=square)
    twisted = symblade.Blade(length=LENGTH, section=symblade.SectionTable(
        (0.0, LENGTH), (square, symblade.Section.rectangle(0.02, 0.02, YOUNG, SHEAR, DENSITY,
                                                          0.141 * 3, pitch_deg=TWIST_DEG))))
    a, b = (symblade.solve(blade, 0.0, 32, 8) for blade in (straight, twisted))
    bending = [i for i, label in enumerate(a.labels) if "Flap" in label or "Lag" in label]
    assert np.allclose(a.frequencies_hz[bending], b.frequencies_hz[bending], rtol=1e-9)


def test_moments_are_validated():
    with pytest.raises(ValueError, match="stiffness_fourth_moments"):
        symblade.Section(1.0, 1e6, 1.0, 1.0, 1.0, 0.0, 0.0,
                         stiffness_fourth_moments=(1e-9, 0.0, 0.0, 0.0, 1.0))
    with pytest.raises(ValueError, match="stiffness_third_moments"):
        symblade.Section(1.0, 1e6, 1.0, 1.0, 1.0, 0.0, 0.0, stiffness_third_moments=(1.0, 2.0))

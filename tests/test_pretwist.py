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
from symblade.fem.sections import kernel_values, steady_strain_values
from trapeze_oracle import torsion_with_trapeze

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
    values.update(steady_strain_values(values, np.zeros(6)))  # unloaded: no steady strain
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


def exact_extension_twist_waves(section):
    """(torsion, axial) wave speeds [m/s] of the twisted strip's exact extension-twist pair, and
    its inertia diag(m, I_p): the eigenvalues of the 2x2 pair stiffness over the inertia."""
    rate = math.radians(TWIST_DEG) / LENGTH
    ea, coupling, twist_stiffness = _pair_stiffness(section, rate)
    stiffness = np.array([[ea, coupling], [coupling, twist_stiffness]])
    inertia = np.diag([section.mass_per_length,
                       section.mass_inertia_flap + section.mass_inertia_lag])
    exact = np.sqrt(np.linalg.eigvals(np.linalg.solve(inertia, stiffness)).real)
    torsion_wave, axial_wave = np.sort(exact)
    return torsion_wave, axial_wave, inertia


def test_extension_twist_pair_of_a_twisted_strip_matches_the_exact_solution():
    section = strip()
    torsion_wave, axial_wave, inertia = exact_extension_twist_waves(section)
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


# ---- the same declaration on the geometrically exact path (symblade.theory.beam_energies) -------
def _frequencies_of(result, kind):
    return np.array([f for f, label in zip(result.frequencies_hz, result.labels)
                     if label.endswith(kind)])


@pytest.fixture(scope="module")
def deformed_strip():
    return symblade.solve(twisted_strip_blade(), 0.0, 32, 16, equilibrium="deformed")


def test_twisted_strip_on_the_deformed_path_matches_the_exact_solution(deformed_strip):
    """The helical fibres' energy is declared once (beam_energies (B2)): the geometrically
    exact element about the (unloaded) reference carries the same extension-twist pair as the
    linear element, against the same exact solution."""
    section = strip()
    torsion_wave, axial_wave, inertia = exact_extension_twist_waves(section)
    assert deformed_strip.equilibrium_kind == "deformed"
    # the first mode of each kind: the quadratic elements' error, (k h)^4 with h = L / 32, is
    # 1e-6 there and 81 times that on the second
    for kind, wave in (("Tors", torsion_wave), ("Long", axial_wave)):
        found = _frequencies_of(deformed_strip, kind)
        assert found[0] == pytest.approx(wave / (4 * LENGTH), rel=1e-5), kind
    plain = math.sqrt(section.GJ / inertia[1, 1]) / (4 * LENGTH)
    assert _frequencies_of(deformed_strip, "Tors")[0] / plain - 1 > 0.03


# A rotating uniform strip (no pre-twist, chord in the rotor plane, S = N = M at its centre):
# its torsion decouples from bending and extension, and the steady tension of the centrifugal
# field works on the fibres' helices (the trapeze term).
HUB_RADIUS, ROTOR_SPEED = 0.5, 100.0  # m, rad/s


def trapeze_oracle(section, n_modes=1, n_terms=48):
    """The rotating strip's torsion with and without the trapeze term (tests/trapeze_oracle.py)."""
    return torsion_with_trapeze(section, LENGTH, HUB_RADIUS, ROTOR_SPEED, n_modes, n_terms)


def rotating_strip_blade():
    return symblade.Blade(length=LENGTH, section=strip(), hub_radius=HUB_RADIUS)


def test_trapeze_oracle_converges():
    """The oracle's own check: more terms change its frequencies by less than 1e-9."""
    a, b = trapeze_oracle(strip(), n_terms=48)[0], trapeze_oracle(strip(), n_terms=72)[0]
    assert np.allclose(a, b, rtol=1e-9)


def test_tension_stiffens_the_torsion_through_the_fibres_helices_on_the_deformed_path():
    """About the steady state, the Hessian of the declared strain energy holds the trapeze
    term Gamma_x0 Ep2 kappa_x^2 (beam_energies (B2)): the rotating strip's torsion frequencies
    are those of GJ + T(x) k_A^2, the first 0.95 % above that of GJ alone.  Measured: within
    1.4e-6 on 32 and 64 elements alike; at twice the speed 2.1e-5 (16 times as much: the part
    second order in the load, which the oracle leaves out, not the trapeze term's 3.6 %)."""
    section = strip()
    with_trapeze, without = trapeze_oracle(section)
    result = symblade.solve(rotating_strip_blade(), ROTOR_SPEED / (2 * math.pi), 32, 8,
                            equilibrium="deformed")
    found = 2 * math.pi * _frequencies_of(result, "Tors")
    assert found[0] == pytest.approx(with_trapeze[0], rel=5e-6)
    assert with_trapeze[0] / without[0] - 1 > 0.009


@pytest.mark.parametrize("n_elements", [8, 32])
def test_tension_stiffens_the_torsion_through_the_fibres_helices_on_the_linear_element(n_elements):
    """The linear element about the straight, pre-stressed reference takes the same term from
    the declaration (beam_energies.prestressed_density (B3), the steady strain N / EA): the
    rotating strip's first torsion frequency is that of GJ + T(x) k_A^2, not GJ's.  The
    oracle's 0.95 % between the two is 2000 times the tolerance, so an element without the
    term fails here; uniform blades take the closed-form kernels (8 elements) and span tables
    the quadrature of the station kernels (32 elements, a table of two equal sections)."""
    section = strip()
    with_trapeze, without = trapeze_oracle(section)
    blade = rotating_strip_blade() if n_elements == 8 else symblade.Blade(
        length=LENGTH, section=symblade.SectionTable((0.0, LENGTH), (section, section)),
        hub_radius=HUB_RADIUS)
    result = symblade.solve(blade, ROTOR_SPEED / (2 * math.pi), n_elements, 8)
    assert result.equilibrium_kind != "deformed"
    found = 2 * math.pi * _frequencies_of(result, "Tors")
    assert found[0] == pytest.approx(with_trapeze[0], rel=5e-6)
    assert with_trapeze[0] / without[0] - 1 > 0.009

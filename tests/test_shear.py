"""Transverse shear (Timoshenko) and general 6x6 sections, against independent answers."""
import math
import warnings

import numpy as np
import pytest
from scipy.optimize import brentq

from symblade import Blade, InputError, MatrixSection, Section, princeton_blade, solve
from symblade.fem.blade import RECTANGLE_SHEAR_COEFFICIENT

from beam_oracle import exact_frequencies_hz

STEEL = dict(young=210e9, shear=210e9 / 2.6, density=7850.0)


def rectangle(length, thickness, chord, shear_coefficient=RECTANGLE_SHEAR_COEFFICIENT, **others):
    return Section.rectangle(chord, thickness, STEEL["young"], STEEL["shear"], STEEL["density"],
                             0.8, shear_coefficient=shear_coefficient, **others)


def matrices_of(section: Section):
    """The 6x6 stiffness and mass of an unpitched, offset-free classic section, written out
    by hand (the oracle's input)."""
    stiffness = np.diag([section.EA, section.GA_lag, section.GA_flap, section.GJ,
                         section.EI_flap, section.EI_lag])
    mass = np.diag([section.mass_per_length] * 3 + [
        section.mass_inertia_flap + section.mass_inertia_lag, section.mass_inertia_flap,
        section.mass_inertia_lag])
    return stiffness, mass


def matched(computed, exact):
    """For each exact frequency the relative error of the nearest computed one."""
    computed = np.asarray(computed)
    return np.array([abs(computed[np.argmin(abs(computed - f))] / f - 1.0) for f in exact])


def test_thick_timoshenko_beam_matches_the_exact_solution():
    """L/h = 4 steel, k = 5/6, at rest, 64 elements: every flap and lag frequency within 1e-4
    of the transfer-matrix solution (torsion and extension too)."""
    length, thickness, chord = 1.0, 0.25, 0.15
    section = rectangle(length, thickness, chord)
    exact = exact_frequencies_hz(*matrices_of(section), length, highest_hz=6000.0)
    assert len(exact) >= 10
    result = solve(Blade(length, section), 0.0, 64, len(exact) + 4)
    errors = matched(result.frequencies_hz, exact)
    assert errors.max() < 1e-4, (exact, errors)
    # shear matters here: the Euler-Bernoulli beam is far off
    rigid = solve(Blade(length, rectangle(length, thickness, chord, None)), 0.0, 64, 4)
    assert rigid.frequencies_hz[1] / result.frequencies_hz[1] - 1 > 0.03


def test_convergence_rate_of_the_shear_element():
    """The frequency error of the thick beam falls as h^4 (the Hermite beam's rate)."""
    length, thickness, chord = 1.0, 0.25, 0.15
    section = rectangle(length, thickness, chord)
    exact = exact_frequencies_hz(*matrices_of(section), length, highest_hz=2500.0)
    errors = []
    for n in (4, 8, 16):
        result = solve(Blade(length, section), 0.0, n, len(exact) + 4)
        errors.append(matched(result.frequencies_hz, exact).max())
    rates = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert rates.min() > 3.5, (errors, rates)


def _euler_bernoulli_roots(n):
    roots = []
    for k in range(n):
        a = (k + 0.5) * math.pi
        roots.append(brentq(lambda x: 1 + math.cos(x) * math.cosh(x), a - 0.9, a + 0.9))
    return np.array(roots)


def test_thin_beam_with_shear_does_not_lock():
    """L/h = 1000 with shear on, 64 elements: the exact Timoshenko frequencies within 1e-6, the
    Hermite beam's own mesh error (a locking element would be stiff by orders of magnitude
    more), and the first two Euler-Bernoulli ones within 1e-5 (from the third flap mode on, the
    physical shear and rotary-inertia correction, of order (b h)^2 (1 + E / (k G)) / 24, exceeds
    1e-5: 1.3e-5 for the third; the exact comparison covers them)."""
    length, thickness, chord = 10.0, 0.01, 0.05
    section = rectangle(length, thickness, chord)
    exact = exact_frequencies_hz(*matrices_of(section), length, highest_hz=3.5)
    result = solve(Blade(length, section), 0.0, 64, 8)
    assert matched(result.frequencies_hz, exact).max() < 1e-6
    flap = np.array(sorted(f for f, label in zip(result.frequencies_hz, result.labels)
                           if "Flap" in label)[:2])
    roots = _euler_bernoulli_roots(2)
    euler_bernoulli = roots**2 / (2 * math.pi * length**2) * math.sqrt(
        section.EI_flap / section.mass_per_length)
    assert np.abs(flap / euler_bernoulli - 1).max() < 1e-5


def coupled_matrix_section(pitch_deg=0.0):
    """A composite-like section: bend-twist and extension-twist couplings, shear-torsion
    coupling (shear centre off the axis), offsets of the tension centre and the centre of
    gravity."""
    stiffness = np.diag([2.0e9, 1.5e8, 1.0e8, 4.0e6, 2.0e7, 8.0e7])
    stiffness[3, 4] = stiffness[4, 3] = 0.4 * math.sqrt(4.0e6 * 2.0e7)  # flap bending-twist
    stiffness[0, 3] = stiffness[3, 0] = 0.3 * math.sqrt(2.0e9 * 4.0e6)  # extension-twist
    stiffness[0, 5] = stiffness[5, 0] = -2.0e9 * 0.03  # tension centre at eta = 0.03
    stiffness[1, 3] = stiffness[3, 1] = -1.5e8 * 0.01  # shear centre at zeta = 0.01
    m, eta, zeta = 60.0, 0.05, -0.01
    return MatrixSection.from_constants(stiffness, m, (eta, zeta), 0.08, 0.9, 0.01, pitch_deg)


def test_coupled_six_by_six_beam_matches_the_exact_solution():
    length = 6.0
    section = coupled_matrix_section()
    exact = exact_frequencies_hz(section.stiffness, section.mass, length, highest_hz=260.0)
    assert len(exact) >= 8
    result = solve(Blade(length, section), 0.0, 64, len(exact) + 4)
    assert matched(result.frequencies_hz, exact).max() < 1e-4


def test_classic_and_matrix_paths_agree():
    """A classic section with shear, converted with to_matrix_section, gives the same
    frequencies within 1e-10 (rotating, pitched, with offsets)."""
    classic = princeton_blade("IV")
    section = Section.rectangle(0.2, 0.05, 71.73e9, 26.9e9, 2796.0, 0.843,
                                shear_coefficient=RECTANGLE_SHEAR_COEFFICIENT, pitch_deg=15.0,
                                center_of_gravity=(0.2, 0.1), neutral_axis=(-0.2, -0.1),
                                shear_center=(0.1, -0.2))
    a = solve(Blade(classic.length, section), 6.0, 32, 12)
    b = solve(Blade(classic.length, section.to_matrix_section()), 6.0, 32, 12)
    assert np.abs(a.frequencies_hz / b.frequencies_hz - 1).max() < 1e-10


def test_stiff_shear_approaches_the_rigid_element():
    blade = princeton_blade("III")
    rigid = solve(blade, 6.0, 32, 10).frequencies_hz
    stiff = Section.rectangle(0.2, 0.05, 71.73e9, 26.9e9, 2796.0, 0.843, shear_coefficient=1e6,
                              center_of_gravity=(0.2, 0.1), neutral_axis=(-0.2, -0.1),
                              shear_center=(0.1, -0.2))
    flexible = solve(Blade(8.0, stiff), 6.0, 32, 10).frequencies_hz
    assert np.abs(flexible / rigid - 1).max() < 1e-7


def _rotation(angle_deg):
    c, s = math.cos(math.radians(angle_deg)), math.sin(math.radians(angle_deg))
    r = np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
    return np.kron(np.eye(2), r)


def test_pitch_rotates_the_matrices():
    """A section pitched by 20 deg equals the unpitched section of the rotated matrices."""
    pitched = coupled_matrix_section(20.0)
    r = _rotation(20.0)
    turned = MatrixSection(r @ pitched.stiffness @ r.T, r @ pitched.mass @ r.T)
    a = solve(Blade(6.0, pitched, hub_radius=1.0), 4.0, 32, 10).frequencies_hz
    b = solve(Blade(6.0, turned, hub_radius=1.0), 4.0, 32, 10).frequencies_hz
    assert np.abs(a / b - 1).max() < 1e-10


def test_mirror_image_has_the_same_frequencies():
    """Reflecting the section in zeta (translations P, rotations -P, P = diag(1, 1, -1))."""
    section = coupled_matrix_section()
    d = np.diag([1.0, 1.0, -1.0, -1.0, -1.0, 1.0])
    mirrored = MatrixSection(d @ section.stiffness @ d, d @ section.mass @ d)
    a = solve(Blade(6.0, section), 0.0, 32, 10).frequencies_hz
    b = solve(Blade(6.0, mirrored), 0.0, 32, 10).frequencies_hz
    assert np.abs(a / b - 1).max() < 1e-10


def test_shear_stiffnesses_go_together():
    with pytest.raises(InputError, match="GA_flap"):
        Section(1.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, GA_flap=1e6)
    with pytest.raises(InputError, match="GA_lag must be positive"):
        Section(1.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, GA_flap=1e6, GA_lag=-1.0)
    with pytest.raises(InputError, match="GA_flap and GA_lag"):
        princeton_blade("I").section.to_matrix_section()


def test_mixed_shear_table_is_refused():
    from symblade import SectionTable
    rigid = princeton_blade("I").section
    flexible = rectangle(8.0, 0.05, 0.2)
    with pytest.raises(InputError, match="shear"):
        solve(Blade(8.0, SectionTable((0.0, 8.0), (rigid, flexible))), 0.0, 8, 4)


@pytest.mark.parametrize("change, message", [
    (lambda k, m: (k.__setitem__((2, 4), k[2, 4] + 1e3), m), r"stiffness must be symmetric: \[2, 4\]"),
    (lambda k, m: (k.__setitem__((1, 1), -1.0), m), r"stiffness\[1, 1\] must be positive"),
    (lambda k, m: (k.__setitem__((0, 0), math.nan), m), r"stiffness\[0, 0\] must be finite"),
    (lambda k, m: (k, m.__setitem__((1, 1), 2.0 * m[1, 1])), r"mass\[1, 1\] .* rigid section"),
])
def test_matrix_section_errors_name_the_entry(change, message):
    section = coupled_matrix_section()
    stiffness, mass = section.stiffness.copy(), section.mass.copy()
    change(stiffness, mass)
    with pytest.raises(InputError, match=message):
        MatrixSection(stiffness, mass)


def test_matrix_section_not_positive_definite_is_refused():
    stiffness = np.diag([1e9, 1e8, 1e8, 1e6, 1e7, 1e7])
    stiffness[0, 4] = stiffness[4, 0] = 2e8  # EA zeta^2 > EI: no real section
    with pytest.raises(InputError, match="not positive definite"):
        MatrixSection(stiffness, coupled_matrix_section().mass)


def test_polar_inertia_mismatch_warns_and_keeps_the_torsional_inertia():
    mass = coupled_matrix_section().mass.copy()
    mass[3, 3] *= 1.1
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        section = MatrixSection(coupled_matrix_section().stiffness, mass)
    assert any("polar inertia" in str(w.message) for w in caught)
    polar = mass[3, 3] - section.mass_per_length * sum(c**2 for c in section.center_of_gravity)
    assert section.mass_inertia_flap + section.mass_inertia_lag == pytest.approx(polar, rel=1e-12)

"""The linear element's trapeze terms about the whole steady strain e0, H e0 = sigma0.

H is the declared strain energy's Hessian in the strains at the straight reference: the section
stiffness C plus the pre-twisted section's helical fibres' coupling.  Checked against the fibres'
energy differentiated and integrated over a rectangle by hand, and e0 against sigma0 with H
written out by hand.  A rotating strip (S = N = M at its centre, no precone) pitched or
pre-twisted: the centrifugal torque of its pitched sections twists it steadily beside the
tension's stretch, and on the pre-twisted strip each stretches it as well as twists it (k Ep2
in H).  Oracle: the Hessian of the helical fibres' energy about those steady strains written out
by hand (tests/trapeze_oracle.py, steady_twist_trapeze_energies), against the energy of the
element's Kg for the fields phi = x and u = x (linear axial and twist fields, which the element
of order 1 represents exactly; no other term of Kg acts on them: the section's rotation about
its own axis leaves the strains first order).  Then the two linearisations of a section with
stiffness moments and steady moments, and of a strongly pre-twisted strip: the deformed-state
path takes the whole strain energy about its steady state, the linear element its expansion
about e0.
"""
import dataclasses
import math

import numpy as np
import pytest
import sympy as sp

import symblade
from symblade.errors import TheoryError
from symblade.fem import assembly, kernels, sections
from symblade.theory import beam_energies, energies, parameters
from symblade.theory import kinematics as kin
from trapeze_oracle import steady_twist_trapeze_energies

LENGTH, HUB_RADIUS = 1.0, 0.5
YOUNG, SHEAR, DENSITY = 2.1e11, 8.1e10, 7850.0


def strip(pitch_deg, chord=0.1, thickness=0.01, shear_coefficient=None):
    return symblade.Section.rectangle(chord, thickness, YOUNG, SHEAR, DENSITY, 1.0,
                                      shear_coefficient, pitch_deg=pitch_deg)


def twisted_strip(root_deg, tip_deg, **dimensions):
    table = symblade.SectionTable((0.0, LENGTH), (strip(root_deg, **dimensions),
                                                  strip(tip_deg, **dimensions)))
    return symblade.Blade(length=LENGTH, section=table, hub_radius=HUB_RADIUS)


def test_the_trapeze_density_is_the_fibres_hessian_about_the_whole_steady_strain():
    """The declared density about e0 (symbols) against the fibres' cubic energy differentiated
    by hand: with ``F(e) = Gamma_x(S) Ep2 + kappa_eta Ep2_zeta - kappa_zeta Ep2_eta`` and
    ``Gamma_x(S) = Gamma_x + kappa_eta zeta_S - kappa_zeta eta_S`` the cubic part of (B2) is
    ``kappa_x^2 F / 2 + k Ep4 kappa_x^3 / 2``, whose Hessian linear in e0 is
    ``F(e0) kappa_x^2 / 2 + kappa_x0 kappa_x F(e) + 3/2 k Ep4 kappa_x0 kappa_x^2``, e the
    linear element's first-order strains at B (every offset and the pitch symbolic)."""
    ep2, ep2_eta, ep2_zeta, ep4 = kin.pretwist_moments
    eta_s, zeta_s = kin.shear_center

    def fibre_moment(e):
        axial_at_s = e[0] + e[4] * zeta_s - e[5] * eta_s
        return axial_at_s * ep2 + e[4] * ep2_zeta - e[5] * ep2_eta

    e1 = beam_energies.linear_beam().strains.applyfunc(beam_energies.first_order)
    e0 = energies.steady_strain_symbols
    twist, twist0 = e1[3], e0[3]
    by_hand = (fibre_moment(e0) * twist**2 / 2 + twist0 * twist * fibre_moment(e1)
               + sp.Rational(3, 2) * kin.twist_rate * ep4 * twist0 * twist**2)
    assert sp.expand(energies.trapeze_density() - by_hand) == 0


def test_the_linear_elements_strain_energy_is_the_reference_hessians_quadratic_form():
    """U_strain (energies.strain_energy, the declared strain energy's second-order part on the
    linear element's fields) is 1/2 e1^T H e1 exactly, e1 the first-order strains and H
    (energies.strain_hessian) the Hessian the steady strains solve: the helical fibres'
    quadratic part is in the elastic stiffness once, and the second-order strains e2 take no
    share of it (dU = 0 at the unstressed reference), so the pre-stress work sigma0 . e2 and
    the trapeze terms hold none of it."""
    e1 = beam_energies.linear_beam().strains.applyfunc(beam_energies.first_order)
    hessian = energies.strain_hessian()
    assert sp.expand(energies.strain_energy() - (e1.T * hessian * e1)[0, 0] / 2) == 0
    helix = hessian - kin.stiffness_matrix
    assert helix[0, 3] == kin.twist_rate * kin.pretwist_moments[0]  # the term C alone lacks


def _fibre_hessian(section, chord, thickness, twist_rate, n_points=24):
    """The Hessian of the homogeneous rectangle's fibre energy in the six strains at B at the
    straight reference, by Gauss quadrature over the rectangle: the fibre at p from S (its
    centre, at r_S from B) is stretched by ``Gamma_x + kappa_eta (zeta_S + p_zeta) - kappa_zeta
    (eta_S + p_eta) + |p|^2 (k kappa_x + kappa_x^2 / 2)``, whose gradient at the reference is
    ``a(p) = (1, 0, 0, k |p|^2, zeta_S + p_zeta, -(eta_S + p_eta))``: H = int E a a^T dA plus
    the St Venant GJ on the twist (rigid in shear: no shear stiffness)."""
    nodes, weights = np.polynomial.legendre.leggauss(n_points)
    eta_s, zeta_s = section.shear_center
    hessian = np.zeros((6, 6))
    for p_eta, w_eta in zip(nodes * chord / 2, weights * chord / 2):
        for p_zeta, w_zeta in zip(nodes * thickness / 2, weights * thickness / 2):
            gradient = np.array([1.0, 0.0, 0.0, twist_rate * (p_eta**2 + p_zeta**2),
                                 zeta_s + p_zeta, -(eta_s + p_eta)])
            hessian += YOUNG * w_eta * w_zeta * np.outer(gradient, gradient)
    hessian[3, 3] += section.GJ
    return hessian


@pytest.mark.parametrize("twist_deg", [0.0, 60.0])
def test_the_steady_strains_stiffness_is_the_fibres_hessian_at_the_reference(twist_deg):
    """H (fem.sections.reference_stiffness, the generated Hessian of the declared strain energy)
    of a pitched strip whose centre (S = N = M) is off the pitch axis, pre-twisted by 60 deg
    over 1 m, against the fibres' energy differentiated and integrated over the rectangle by
    hand (``_fibre_hessian``): C plus k Ep2 between the stretch and the twist, k^2 Ep4 on the
    twist and -k eta_S Ep2 between the twist and the lag curvature.  Measured 1e-15 of the
    largest entry; without pre-twist H is C, bit for bit."""
    centre = (0.03, -0.004)
    section = symblade.Section.rectangle(0.2, 0.005, YOUNG, SHEAR, DENSITY, 1.0, pitch_deg=20.0,
                                         neutral_axis=centre, shear_center=centre,
                                         center_of_gravity=centre)
    rate = math.radians(twist_deg) / LENGTH
    values = dict(sections.kernel_values(section), twist_rate=rate)
    found = sections.reference_stiffness(values)
    expected = _fibre_hessian(section, 0.2, 0.005, rate)
    assert np.allclose(found, expected, rtol=0, atol=1e-12 * np.abs(expected).max())
    coupling = found - sections.stiffness_of(values)
    if twist_deg == 0.0:
        assert np.array_equal(found, sections.stiffness_of(values))
    else:  # the helical terms are there, and large: k Ep2 about twice sqrt(EA GJ)
        assert coupling[0, 3] ** 2 > 2.0 * found[0, 0] * section.GJ
        assert coupling[3, 5] != 0.0


def _random_sections(rigid_in_shear, twist_rate):
    """Kernel values of three stations: random coupled stiffness, pre-twist moments, offsets
    and pitch (a section rigid in shear without stiffness in its shear strains)."""
    rng = np.random.default_rng(3)
    factor = rng.normal(size=(3, 6, 6))
    stiffness = factor @ np.swapaxes(factor, 1, 2) + 6.0 * np.eye(6)
    if rigid_in_shear:
        stiffness[:, [1, 2], :] = stiffness[:, :, [1, 2]] = 0.0
    values = {f"C{i + 1}{j + 1}": stiffness[:, i, j] for i in range(6) for j in range(i, 6)}
    values.update({name: 0.0 for name in (*kernels.declarations().KERNEL_PARAMETERS, "precone")
                   if name not in values})
    values.update(pitch=rng.uniform(-1.0, 1.0, 3), eta_S=rng.normal(size=3) * 0.1,
                  zeta_S=rng.normal(size=3) * 0.1, Ep2=rng.uniform(0.5, 1.0, 3),
                  Ep2_eta=rng.normal(size=3) * 0.1, Ep2_zeta=rng.normal(size=3) * 0.1,
                  Ep4=rng.uniform(1.0, 2.0, 3), twist_rate=np.full(3, twist_rate))
    return values, stiffness, rng.normal(size=(3, 6))


def _hessian_by_hand(values, stiffness, k):
    """C plus the helical fibres' quadratic part k kappa_x F + k^2 Ep4 kappa_x^2 / 2 with
    F = Gamma_x(S) Ep2 + kappa_eta Ep2_zeta - kappa_zeta Ep2_eta and Gamma_x(S) = Gamma_x +
    kappa_eta zeta_S - kappa_zeta eta_S, differentiated twice by hand."""
    ep2, rate = values["Ep2"][k], values["twist_rate"][k]
    helix = np.zeros((6, 6))
    helix[0, 3] = rate * ep2
    helix[3, 4] = rate * (ep2 * values["zeta_S"][k] + values["Ep2_zeta"][k])
    helix[3, 5] = -rate * (ep2 * values["eta_S"][k] + values["Ep2_eta"][k])
    helix += helix.T
    helix[3, 3] = rate**2 * values["Ep4"][k]
    return stiffness[k] + helix


@pytest.mark.parametrize("rigid_in_shear", [False, True])
@pytest.mark.parametrize("twist_rate", [0.0, 0.8])
def test_the_kernels_steady_strains_solve_the_reference_hessian_for_the_steady_resultants(
        rigid_in_shear, twist_rate):
    """The six steady strains the kernels take (fem.sections.steady_strain_values) against
    sigma0 built by hand: the moment about S moved to B (M_B = M_S + r_S x F, r_S = R(theta)
    (eta_S, zeta_S)), both vectors turned into the section frame by R(theta)^T, and H e0 =
    sigma0 solved with H written out by hand (``_hessian_by_hand``; on the four strains with
    stiffness for a section rigid in shear, its shear strains zero); random coupled stiffness,
    pre-twist moments, offsets, pitch and resultants at three stations.  Then the theory's
    statement, energies.steady_strain_equation() = H e0 - sigma0 = 0 at the same numbers.
    Without pre-twist they are C^-1 sigma0 as the inverse of C on the kept strains gives them,
    bit for bit."""
    values, stiffness, resultants = _random_sections(rigid_in_shear, twist_rate)
    kept = [0, 3, 4, 5] if rigid_in_shear else list(range(6))
    found = sections.steady_strain_values(values, resultants)
    found = np.column_stack([found[f"steady_strain_{s}"] for s in kernels.declarations().STRAINS])
    symbols = parameters.declared_symbols()
    for k in range(3):
        c, s = math.cos(values["pitch"][k]), math.sin(values["pitch"][k])
        turn = np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])  # section -> blade frame
        shear_center = turn @ [0.0, values["eta_S"][k], values["zeta_S"][k]]
        force, moment = resultants[k, :3], resultants[k, 3:]
        sigma = np.concatenate([turn.T @ force, turn.T @ (moment + np.cross(shear_center, force))])
        hessian = _hessian_by_hand(values, stiffness, k)
        expected = np.zeros(6)
        expected[kept] = np.linalg.solve(hessian[np.ix_(kept, kept)], sigma[kept])
        assert np.allclose(found[k], expected, rtol=0, atol=1e-12 * np.abs(expected).max())
        numbers = {symbols[name]: value[k] for name, value in values.items()
                   if name in symbols and np.ndim(value)}
        numbers.update({kin.twist_rate: twist_rate, kin.pitch: values["pitch"][k],
                        **dict(zip(energies.steady_strain_symbols, found[k])),
                        **dict(zip([*energies.cutting_force, *energies.cutting_moment],
                                   resultants[k]))})
        residual = np.array(energies.steady_strain_equation().xreplace(numbers).evalf(),
                            dtype=float).ravel()
        assert np.allclose(residual[kept], 0.0, rtol=0, atol=1e-12 * np.abs(sigma).max())
        if twist_rate == 0.0:
            rigid = np.all(stiffness[k] == 0.0, axis=-1)
            inverse = np.linalg.inv(stiffness[k] + np.eye(6) * rigid) * np.outer(~rigid, ~rigid)
            assert np.array_equal(found[k], np.einsum("ij,j->i", inverse, sigma))


def test_a_singular_hessian_is_refused_by_name():
    """An H without stiffness in a combination of strains has no steady state: here a strip's
    pre-twist moments without their fourth moment (Ep4 = 0) at the twist rate where the
    extension-twist coupling k Ep2 is the whole sqrt(EA GJ), which leaves
    ``[[EA, k Ep2], [k Ep2, GJ]]`` singular; the steady strains are refused, the strains named.
    At half that twist rate they are solved."""
    section = strip(0.0)
    values = dict(sections.kernel_values(section))
    values.update(Ep2=section.EI_flap + section.EI_lag, Ep4=0.0)
    values["twist_rate"] = math.sqrt(section.EA * section.GJ) / values["Ep2"]
    with pytest.raises(TheoryError, match="singular .* axial, twist"):
        sections.steady_strain_values(values, np.ones(6))
    values["twist_rate"] *= 0.5
    assert np.isfinite(sections.steady_strain_values(values, np.ones(6))["steady_strain_twist"])


def kg_energies(blade, n_elements):
    """(1/2 phi^T Kg phi, u^T Kg phi) per Omega^2 of phi = x, u = x on the order-1 element."""
    element = assembly.element_matrices(blade, n_elements, 1)
    kg = element[:, kernels.declarations().OUTPUTS.index("Kg")]
    names = kernels.element_module(1).DOF_NAMES[:kg.shape[-1]]
    nodes = np.linspace(0.0, blade.length, n_elements + 1)

    def field(name):
        values = np.zeros((n_elements, kg.shape[-1]))
        values[:, names.index(f"{name}_a")], values[:, names.index(f"{name}_b")] = \
            nodes[:-1], nodes[1:]
        return values

    twist, axial = field("phi"), field("u")
    return (0.5 * np.einsum("ei,eij,ej->", twist, kg, twist),
            np.einsum("ei,eij,ej->", axial, kg, twist))


@pytest.mark.parametrize("shear_coefficient", [None, 5 / 6])
def test_steady_twist_of_a_pitched_strip_couples_extension_and_twist(shear_coefficient):
    """Uniform strip at 30 deg pitch (closed-form kernels, exact in the span): the steady twist
    couples u' and phi' by kappa_x0 Ep2; rigid in shear and shear-flexible (the compliance on
    four strains, and on six).  The kernels integrate polynomials exactly: measured 7e-16,
    tolerance 1e-10."""
    section = strip(30.0, shear_coefficient=shear_coefficient)
    blade = symblade.Blade(length=LENGTH, section=section, hub_radius=HUB_RADIUS)
    by_tension, by_steady_twist, cross = steady_twist_trapeze_energies(
        section, LENGTH, HUB_RADIUS, 0.0)
    assert by_steady_twist == 0.0 and cross < 0.0  # the torque turns the chord to the plane
    twist, found_cross = kg_energies(blade, 8)
    assert twist == pytest.approx(by_tension, rel=1e-10)
    assert found_cross == pytest.approx(cross, rel=1e-10)


@pytest.mark.parametrize("shear_coefficient", [None, 5 / 6])
def test_steady_twist_stiffens_a_pre_twisted_strip_through_its_helices(shear_coefficient):
    """A strip twisted from 0 to 60 deg over its span (station kernels, Gauss quadrature): the
    steady twist adds 3/2 k Ep4 kappa_x0 phi'^2 to the steady stretch's trapeze term (here
    -39 % of it: the tension, through the helices' k Ep2, and the torque twist against the
    pre-twist) and couples u' and phi' by kappa_x0 Ep2; the steady strains solve the whole
    extension-twist Hessian (the oracle's 2x2, ``H e0 = sigma0``).  Measured agreement 6e-15
    at 32 elements: tolerance 1e-10."""
    blade = twisted_strip(0.0, 60.0, shear_coefficient=shear_coefficient)
    section = blade.section.sections[0]
    by_tension, by_steady_twist, cross = steady_twist_trapeze_energies(
        section, LENGTH, HUB_RADIUS, math.radians(60.0) / LENGTH)
    assert by_steady_twist / by_tension < -0.3
    twist, found_cross = kg_energies(blade, 32)
    assert twist == pytest.approx(by_tension + by_steady_twist, rel=1e-10)
    assert found_cross == pytest.approx(cross, rel=1e-10)


def _shifts(blade, rotor_speed_hz, equilibrium):
    """(omega^2 at the speed less at rest [rad^2/s^2], labels) of the first 8 modes, one path."""
    def solved(speed):
        return symblade.solve(blade, speed, 32, 8, equilibrium=equilibrium)
    rest, turning = solved(0.0), solved(rotor_speed_hz)
    return (2 * math.pi) ** 2 * (turning.frequencies_hz**2 - rest.frequencies_hz**2), rest.labels


def test_the_two_linearisations_agree_on_an_offset_section_with_stiffness_moments():
    """A strip whose neutral axis N is 20 mm chordwise from S and M, with the rectangle's
    stiffness moments (an idealised offset section, span table of equal sections): the tension
    at N bends it steadily in lag (kappa_zeta0), the offset gives Ep2_eta, and the trapeze terms
    of that curvature are of the size of the tension's.  The shift of every torsion mode's
    omega^2 with the rotor speed on the two paths, the deformed-state one (the whole strain
    energy about its steady state) and the linear element (its expansion about e0, H e0 =
    sigma0, here H = C: no pre-twist), agree to the order of the steady deformation and exactly in the limit: measured
    parting 5.4e-4 and 8.0e-4 at 2 Hz, 2.2e-3 and 3.2e-3 at 4 Hz (four times: O(Omega^2)).
    Expanded about the tension's N / EA alone the linear element's shifts part from the deformed
    path's by -48 % and -61 % at both speeds."""
    section = dataclasses.replace(strip(0.0), neutral_axis=(0.02, 0.0))
    assert section.stiffness_fourth_moments[0] > 0.0
    blade = symblade.Blade(length=LENGTH, section=symblade.SectionTable(
        (0.0, LENGTH), (section, section)), hub_radius=HUB_RADIUS)
    partings = []
    for speed in (2.0, 4.0):
        linear, labels = _shifts(blade, speed, "undeformed")
        deformed, deformed_labels = _shifts(blade, speed, "deformed")
        assert deformed_labels == labels
        torsion = [k for k, label in enumerate(labels) if "Tors" in label]
        assert len(torsion) == 2
        partings.append(deformed[torsion] / linear[torsion] - 1.0)
    small, large = partings
    assert np.all(np.abs(small) < 2e-3), small
    assert np.all((large / small > 3.5) & (large / small < 4.5)), large / small


def test_the_two_linearisations_agree_on_a_strongly_pre_twisted_strip():
    """A strip 0.2 m by 5 mm twisted by 60 deg over 1 m, whose extension-twist coupling k Ep2
    is about twice sqrt(EA GJ): the tension twists it steadily and the torque stretches it
    (H e0 = sigma0, H with k Ep2), and the trapeze terms about that steady state move its
    torsion modes.  The shift of each torsion mode's omega^2 with the rotor speed on the
    deformed-state path and on the linear element agree to the order of the steady deformation,
    O(Omega^2) relative: measured parting 4.9e-4 and 3.0e-4 at 1 Hz, 2.0e-3 and 1.2e-3 at 2 Hz
    (four times).  With e0 = C^-1 sigma0 (the coupling's share of the steady strain left out)
    the linear element's shifts were 78 % larger than the deformed path's at both speeds.  The
    modes are paired by their frequency at rest (the coupled pair's labels may differ between
    the paths' elements)."""
    blade = twisted_strip(0.0, 60.0, chord=0.2, thickness=0.005)
    section = blade.section.sections[0]
    rate = math.radians(60.0) / LENGTH
    assert rate * (section.EI_flap + section.EI_lag) > 1.5 * math.sqrt(section.EA * section.GJ)
    paths = ("undeformed", "deformed")
    rest = {path: symblade.solve(blade, 0.0, 32, 8, equilibrium=path) for path in paths}
    linear_rest, deformed_rest = (rest[path].frequencies_hz for path in paths)
    torsion = [k for k, label in enumerate(rest["undeformed"].labels) if "Tors" in label]
    assert len(torsion) == 2
    paired = [int(np.argmin(np.abs(deformed_rest - linear_rest[k]))) for k in torsion]
    assert np.allclose(deformed_rest[paired], linear_rest[torsion], rtol=1e-3)
    partings = []
    for speed in (1.0, 2.0):
        shift = {path: (2 * math.pi) ** 2 * (symblade.solve(blade, speed, 32, 8, equilibrium=path)
                                             .frequencies_hz ** 2 - rest[path].frequencies_hz ** 2)
                 for path in paths}
        assert np.all(shift["undeformed"][torsion] < 0.0)
        partings.append(shift["deformed"][paired] / shift["undeformed"][torsion] - 1.0)
    small, large = partings
    assert np.all(np.abs(small) < 1e-3), small
    assert np.all((large / small > 3.5) & (large / small < 4.5)), large / small

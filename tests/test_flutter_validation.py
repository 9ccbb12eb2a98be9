"""Flutter and divergence of symblade's aeroelastic model (symblade.aeroelastic_solve under
symblade.flutter_boundary / divergence_boundary) against the independent answers of
tests/aeroelastic_oracle.py and the published Goland values (docs/validation-flutter.md):

* a rigid wing on root springs is the typical section: the oracle's Jones state-space section
  for the finite-state model (its eigenvalues and flutter point; Theodorsen's determinant
  within the Jones approximation's own gap), the oracle's quasi-steady strips for the
  quasi-steady one;
* a uniform cantilevered wing diverges at q_D = pi^2 GJ / (4 L^2 e c a);
* the Goland wing, each reading of its pitch inertia, against the assumed-modes oracle, and
  against Goland's 137.2 m/s / 70.7 rad/s where the reading and density are the ones that
  reproduce it in strip theory;
* the flutter speed converges with the mesh at the element's rate, and with the wake points.
Small meshes (8-16 elements) and short sweeps keep it to seconds per solve sweep."""
import functools
import math

import numpy as np
import pytest

import symblade
from symblade.reports import flutter as report

import aeroelastic_oracle as oracle

GOLAND_RHO = oracle.GOLAND["air_density"]
JONES_POLE_1 = min(oracle.JONES_B)  # the wake's slower pole, per U / b


@functools.lru_cache(maxsize=None)
def goland_flutter(reading, density=GOLAND_RHO, n_elements=8):
    """The finite-state Goland flutter search, shared by the tests that read it (8 elements:
    the flutter speed moves by less than 2e-3 from 8 to 16, test_goland_flutter_speed_converges_with_the_mesh)."""
    return report.goland_flutter(reading, density, n_elements=n_elements)


# ---------------------------------------------------------------------------------------------
# The typical section: a rigid wing on a plunge and a pitch spring at the root

SECTION = dict(mu=20.0, a=-0.2, x_theta=0.1, r_squared=0.24, sigma=0.4)
CHORD, SPAN, RHO = 1.0, 1.0, 1.225
OMEGA_THETA = 2 * math.pi * 5.0  # rad/s


def rigid_section_wing():
    """(blade, aerodynamics) of SECTION: b = CHORD / 2, B on the elastic axis, the plunge and
    pitch springs at the root carrying the whole span (per unit span times SPAN), EI and GJ
    10^4 times stiffer than the springs' modes need (the wing moves rigidly)."""
    b = CHORD / 2
    m = SECTION["mu"] * math.pi * RHO * b ** 2
    inertia_about_axis = m * b ** 2 * SECTION["r_squared"]
    to_gravity = SECTION["x_theta"] * b  # aft of the elastic axis
    section = symblade.Section(
        mass_per_length=m, EA=1e12, EI_flap=1e9, EI_lag=1e11, GJ=1e8,
        mass_inertia_flap=1e-9, mass_inertia_lag=inertia_about_axis - m * to_gravity ** 2 - 1e-9,
        center_of_gravity=(-to_gravity, 0.0))
    root = symblade.Root.springs(axial=math.inf, lag=math.inf,
                                 flap=m * (SECTION["sigma"] * OMEGA_THETA) ** 2 * SPAN,
                                 torsion=inertia_about_axis * OMEGA_THETA ** 2 * SPAN,
                                 lag_rotation=math.inf, flap_rotation=math.inf)
    blade = symblade.Blade(length=SPAN, section=section, root=root)
    # A at the quarter chord: (1/2 + a) b ahead of the elastic axis
    ahead = (0.5 + SECTION["a"]) * b
    return blade, symblade.Aerodynamics.thin_airfoil(chord=CHORD, aerodynamic_center=(ahead, 0.0))


@pytest.fixture(scope="module")
def section_oracle():
    return oracle.typical_section(**SECTION, b=CHORD / 2, omega_theta=OMEGA_THETA, rho=RHO)


def test_rigid_section_wing_vibrates_as_the_section(section_oracle):
    """Wind off: the blade's two lowest modes are the section's coupled plunge and pitch."""
    blade, _ = rigid_section_wing()
    expected = np.sort(np.sqrt(np.linalg.eigvals(np.linalg.solve(section_oracle.mass,
                                                                 section_oracle.stiffness)).real))
    result = symblade.solve(blade, n_elements=4, n_modes=2)
    assert 2 * np.pi * np.asarray(result.frequencies_hz) == pytest.approx(expected, rel=1e-4)


@pytest.fixture(scope="module")
def section_flutter(section_oracle):
    """The oracle's section flutter points: (Theodorsen's (speed, omega, k), Jones' (speed,
    omega))."""
    theodorsen = section_oracle.k_method_flutter(RHO)
    jones = oracle.first_crossing(section_oracle, RHO, np.linspace(0.5, 1.3, 17) * theodorsen[0],
                                  "jones")
    return theodorsen, jones


def test_typical_section_finite_state_eigenvalues_are_the_jones_sections(section_oracle,
                                                                        section_flutter):
    """One speed near flutter, eigenvalue by eigenvalue: symblade's two finite-state modes are
    the oracle's Jones state-space section's structural roots (the wing's flexibility aside), and
    the wake's real roots that the coupling moves (one of them out of the poles' interval,
    toward zero, where it must not be taken for a mode) are among symblade's state eigenvalues."""
    blade, aerodynamics = rigid_section_wing()
    speed = section_flutter[0][0]
    expected, _ = section_oracle.structural_modes(RHO, speed, "jones")
    result = symblade.aeroelastic_solve(blade, aerodynamics, flow_speed=speed, air_density=RHO,
                                        n_elements=4, n_modes=2, unsteady="finite-state",
                                        wake_roots=True)
    assert result.eigenvalues == pytest.approx(expected, rel=1e-4, abs=1e-3)
    everything = np.linalg.eigvals(section_oracle.state_matrix(RHO, speed, "jones"))
    wake = everything[np.abs(everything.imag) < 1e-9 * np.abs(everything)].real
    assert wake.size == 2 and wake.max() > -JONES_POLE_1 * speed / (CHORD / 2)
    for root in wake:
        assert np.min(np.abs(result.state_eigenvalues - root)) < 1e-4 * abs(root)


def test_typical_section_finite_state_matches_the_jones_oracle_and_theodorsen(section_flutter):
    """The same model as the oracle's Jones section: its flutter point within 0.1 %; against
    Theodorsen's determinant within the oracle's own Jones-to-Theodorsen gap (the approximation
    of C(k), not symblade's) plus that 0.1 %."""
    (theodorsen, omega_theodorsen, _), (jones, omega_jones) = section_flutter
    blade, aerodynamics = rigid_section_wing()
    found = symblade.flutter_boundary(blade, aerodynamics, np.linspace(0.5, 1.3, 9) * theodorsen,
                                      air_density=RHO, n_elements=4, n_modes=2,
                                      unsteady="finite-state")
    assert found.found, found.reason
    assert found.speed == pytest.approx(jones, rel=1e-3)
    assert 2 * math.pi * found.frequency_hz == pytest.approx(omega_jones, rel=1e-3)
    gap = abs(jones / theodorsen - 1)
    assert gap < 0.01  # Jones' two poles: C(k) within about 2 % in magnitude
    assert found.speed == pytest.approx(theodorsen, rel=gap + 1e-3)
    assert 2 * math.pi * found.frequency_hz == pytest.approx(
        omega_theodorsen, rel=abs(omega_jones / omega_theodorsen - 1) + 1e-3)


def test_typical_section_quasi_steady_matches_the_oracle(section_oracle):
    blade, aerodynamics = rigid_section_wing()
    expected = oracle.quasi_steady_hurwitz_flutter(section_oracle, RHO,
                                                   np.linspace(1.0, 120.0, 240))
    speeds = np.linspace(0.5, 1.3, 9) * expected
    found = symblade.flutter_boundary(blade, aerodynamics, speeds, air_density=RHO,
                                      n_elements=4, n_modes=2, unsteady="quasi-steady")
    assert found.found, found.reason
    # for a diagnosis: the same strips without the apparent mass
    circulatory = oracle.first_crossing(section_oracle, RHO, np.linspace(1.0, 120.0, 120),
                                        "circulatory")[0]
    assert found.speed == pytest.approx(expected, rel=0.005), \
        f"quasi-steady with apparent mass {expected:.4g} m/s, without {circulatory:.4g} m/s"


# ---------------------------------------------------------------------------------------------
# Divergence of a uniform cantilevered wing


@pytest.mark.parametrize("unsteady", ["quasi-steady", "finite-state"])
def test_uniform_wing_divergence_matches_the_closed_form(unsteady):
    """q_D = pi^2 GJ / (4 L^2 e c a), e = 0.08 c the distance from A (quarter chord) to the
    elastic axis (33 % chord): a static instability, the same for both aerodynamic models.

    The diverging mode is the twist sin(pi x / 2L) together with the bending its lift makes, and
    that bending holds most of its strain energy, so its label is a flap: the lift per span
    q_D c a theta = pi^2 GJ theta / (4 L^2 e) bends the wing with a root moment of about
    0.74 GJ theta / e, and the bending energy (about M^2 L / (6 EI)) against the twist's
    (GJ (pi / 2L)^2 theta^2 L / 4) is about 6.75 GJ L^2 / EI = 25 for the Goland wing."""
    blade, aerodynamics = report.goland_wing("elastic axis")
    wing = report.GOLAND
    e = (wing["elastic_axis_chord"] - 0.25) * wing["chord"]
    q_divergence = math.pi ** 2 * wing["torsion_stiffness"] / (
        4 * wing["span"] ** 2 * e * wing["chord"] * 2 * math.pi)
    expected = math.sqrt(2 * q_divergence / GOLAND_RHO)
    # (a grid that does not hold the expected speed: the crossing is found, not a grid point)
    found = symblade.divergence_boundary(blade, aerodynamics,
                                         np.linspace(0.83, 1.23, 5) * expected,
                                         air_density=GOLAND_RHO, n_elements=16, n_modes=4,
                                         unsteady=unsteady)
    assert found.found, found.reason
    assert found.frequency_hz == 0.0
    assert (found.speed / expected) ** 2 == pytest.approx(1.0, rel=0.005)  # q within 0.5 %
    assert "Flap" in found.label


# ---------------------------------------------------------------------------------------------
# The Goland wing


@pytest.mark.parametrize("reading", ["elastic axis", "centre of gravity"])
def test_goland_blade_vibrates_as_the_assumed_modes_wing(reading):
    """The structure alone (symblade.solve, no air): the coupled bending-torsion frequencies
    of the Goland blade against the oracle's assumed modes."""
    blade, _ = report.goland_wing(reading)
    model = oracle.goland_model(oracle.goland_inertia_about_axis(reading), 4, 4)
    expected = np.sort(np.sqrt(np.linalg.eigvals(np.linalg.solve(model.mass,
                                                                 model.stiffness)).real))[:3]
    result = symblade.solve(blade, n_elements=32, n_modes=4)
    flap_torsion = [f for f, label in zip(result.frequencies_hz, result.labels)
                    if "Lag" not in label and "Long" not in label][:3]
    assert 2 * np.pi * np.array(flap_torsion) == pytest.approx(expected, rel=2e-3)


@pytest.fixture(scope="module")
def goland_oracle():
    return {(row["reading"], row["air_density"]): row for row in oracle.goland_rows()}


def test_the_validation_document_carries_the_oracle_numbers(goland_oracle):
    """docs/validation-flutter.md is written from the oracle: its table is today's."""
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "docs" / "validation-flutter.md").read_text()
    for (reading, density), row in goland_oracle.items():
        cells = f"| {reading} | {density:.3f} | {row['inertia']:.4f} | " \
                f"{row['theodorsen_speed']:.2f} | {row['theodorsen_omega']:.2f} | " \
                f"{row['jones_speed']:.2f} | {row['jones_omega']:.2f} | " \
                f"{row['quasi_steady_speed']:.2f} |"
        assert cells in text


@pytest.mark.parametrize("reading", oracle.INERTIA_READINGS)
def test_goland_finite_state_matches_the_assumed_modes_oracle(goland_oracle, reading):
    """Like for like, the oracle's Jones states on its assumed modes: within 1e-4 (5e-6 and
    3e-6 on 8 elements, the two discretisations' difference); Theodorsen's exact lift deficiency,
    which Jones' two poles approximate: within 1.5 % and 2 %."""
    expected = goland_oracle[(reading, GOLAND_RHO)]
    found = goland_flutter(reading)
    assert found.found, found.reason
    omega = 2 * math.pi * found.frequency_hz
    assert found.speed == pytest.approx(expected["jones_speed"], rel=1e-4)
    assert omega == pytest.approx(expected["jones_omega"], rel=1e-4)
    assert found.speed == pytest.approx(expected["theodorsen_speed"], rel=0.015)
    assert omega == pytest.approx(expected["theodorsen_omega"], rel=0.02)


def test_goland_quasi_steady_matches_the_oracle(goland_oracle):
    expected = goland_oracle[("elastic axis", GOLAND_RHO)]["quasi_steady_speed"]
    found = report.goland_flutter("elastic axis", GOLAND_RHO, n_elements=16,
                                  unsteady="quasi-steady",
                                  speeds=np.linspace(0.7, 1.3, 7) * expected)
    assert found.found, found.reason
    assert found.speed == pytest.approx(expected, rel=0.01)


@pytest.mark.parametrize("reading, density", [("elastic axis", 1.225),
                                              ("centre of gravity", GOLAND_RHO)])
def test_goland_against_the_published_flutter_point(goland_oracle, reading, density):
    """Goland's 137.2 m/s and 70.7 rad/s: reproduced in strip theory by the elastic-axis
    reading at sea-level density (the data of Bisplinghoff-Ashley-Halfman) and by the
    centre-of-gravity reading at 1.02 kg/m^3 (docs/validation-flutter.md); within the strip
    model's spread of the published values (135.4-141 m/s).  The frequency: as close to the
    published one as the independent strip theory of the oracle is (3.5 % below it in the
    centre-of-gravity reading), within the 2 % symblade and the oracle agree to."""
    goland = report.PUBLISHED[0]
    found = goland_flutter(reading, density)
    assert found.found, found.reason
    assert found.speed == pytest.approx(goland["speed"], rel=0.02)
    strip_theory = goland_oracle[(reading, density)]
    oracle_gap = abs(strip_theory["theodorsen_omega"] / goland["omega"] - 1)
    assert 2 * math.pi * found.frequency_hz == pytest.approx(goland["omega"],
                                                             rel=oracle_gap + 0.02)


def test_goland_flutter_speed_converges_with_the_mesh():
    coarse = goland_flutter("elastic axis")
    fine = goland_flutter("elastic axis", n_elements=16)
    assert coarse.found and fine.found
    assert coarse.speed == pytest.approx(fine.speed, rel=2e-3)
    assert coarse.label == fine.label


def test_goland_flutter_speed_converges_at_the_elements_rate():
    """The order-3 element interpolates the bending by Hermite cubics (eigenvalue errors
    O(h^4) for the fourth-order bending operator, 2 (p + 1 - m) with p = 3, m = 2) and the
    twist by cubics (O(h^6)): the flutter speed and frequency on 4, 8, 16 elements converge at
    the bending's order 4, their changes shrinking sixteenfold a halving.  In the wake states'
    Gauss points per element (a k-point rule exact to degree 2k - 1) the change from 2 to 3
    points is below a twentieth of the change from 1 to 2."""
    rows = report.convergence_rows(elements=(4, 8, 16), wake_points=(1, 2, 3), wake_elements=8,
                                   speeds=(140.0, 150.0))
    for quantity in ("speed", "omega"):
        (order,) = report.observed_orders([row[quantity] for row in rows["mesh"]])
        assert 3.5 < order < 4.5, (quantity, order)
    speeds = [row["speed"] for row in rows["wake"]]
    assert abs(speeds[2] - speeds[1]) < 0.05 * abs(speeds[1] - speeds[0])


def test_goland_sweep_marks_the_unstable_points():
    found = goland_flutter("elastic axis")
    branch = found.branch
    assert branch is not None  # (None would index every branch)
    below = found.parameter < found.speed
    assert not found.unstable[below, branch].any()
    assert found.unstable[np.argmax(found.parameter > found.speed), branch]
    assert found.unstable.shape == (len(report.GOLAND_SPEEDS), len(found.labels))

"""The rotation's stiffening, (f^2(Omega) - f^2(0)) / (Omega / 2 pi)^2 per mode, of symblade's
linear element against an independent rotating Euler-Bernoulli beam (tests/rotating_beam_oracle.py)
and that oracle against the Rayleigh quotient of the exact cantilever modes; the DTU 10 MW
blade's coefficients with each coupling switched off (docs/validation-blades.md)."""
from dataclasses import replace

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq

import symblade
from symblade.fem.blade import SectionTable

import rotating_beam_oracle as oracle

SPEED_HZ = 10.0 / 60.0


def cantilever_mode(n):
    """The n-th (1-based) clamped-free mode shape of the uniform unit beam and its slope."""
    beta = brentq(lambda b: np.cos(b) * np.cosh(b) + 1.0, (n - 0.5) * np.pi - 0.4,
                  (n - 0.5) * np.pi + 0.4)
    sigma = (np.sinh(beta) - np.sin(beta)) / (np.cosh(beta) + np.cos(beta))

    def shape(x):
        return np.cosh(beta * x) - np.cos(beta * x) - sigma * (np.sinh(beta * x)
                                                               - np.sin(beta * x))

    def slope(x):
        return beta * (np.sinh(beta * x) + np.sin(beta * x) - sigma * (np.cosh(beta * x)
                                                                       - np.cos(beta * x)))
    return shape, slope


def southwell_first_order(n, hub_ratio):
    """Southwell's coefficient of the n-th flap mode of the uniform cantilever (m = EI = L = 1)
    with hub radius ``hub_ratio`` L, to first order in Omega^2: the Rayleigh quotient of the
    tension N / (m Omega^2 L^2) = (1 - x^2) / 2 + h (1 - x) on the exact mode at rest."""
    shape, slope = cantilever_mode(n)
    tension = quad(lambda x: ((1 - x**2) / 2 + hub_ratio * (1 - x)) * slope(x)**2, 0, 1,
                   limit=200)[0]
    return tension / quad(lambda x: shape(x)**2, 0, 1, limit=200)[0]


@pytest.mark.parametrize("hub_ratio", [0.0, 0.3])
def test_the_oracle_reproduces_southwells_coefficients_of_the_uniform_cantilever(hub_ratio):
    computed = oracle.first_order_coefficients([0.0, 1.0], [1.0, 1.0], [1.0, 1.0], n_modes=4,
                                               hub_radius=hub_ratio, n_elements=80)
    expected = [southwell_first_order(n, hub_ratio) for n in range(1, 5)]
    assert computed == pytest.approx(expected, rel=1e-7)
    if hub_ratio == 0.0:  # the classic value of the first flap mode
        assert computed[0] == pytest.approx(1.1933, abs=1e-4)


def uniform_blade(hub_radius, cone_deg, torsion_stiffness=2e10):
    """A uniform 40 m blade; its torsion stiff by default, which the uncoupled oracle assumes
    (the cone's flap moment couples lag and torsion: see the test of that below)."""
    section = symblade.Section(mass_per_length=300.0, EA=1e11, EI_flap=4e8, EI_lag=1.6e9,
                               GJ=torsion_stiffness, mass_inertia_flap=1e-6,
                               mass_inertia_lag=1e-6)
    return symblade.Blade(40.0, section, hub_radius=hub_radius, precone_deg=cone_deg)


def symblade_coefficients(blade, n_elements, kind, count, speed_hz=SPEED_HZ):
    """The coefficients of the first ``count`` modes labelled ``kind`` (Coriolis and rotary
    inertia dropped, as in the oracle)."""
    results = [symblade.solve(blade, speed, n_elements, 14, coriolis=False,
                              rotary_inertia=False) for speed in (0.0, speed_hz)]
    picked = [k for k, label in enumerate(results[0].labels) if label.endswith(kind)][:count]
    assert [results[1].labels[k] for k in picked] == [results[0].labels[k] for k in picked]
    at_rest, rotating = (r.frequencies_hz[picked] for r in results)
    return (rotating**2 - at_rest**2) / speed_hz**2


@pytest.mark.parametrize("hub_radius, cone_deg", [(0.0, 0.0), (4.0, 0.0), (4.0, -6.0)])
def test_linear_element_stiffens_flap_and_lag_as_the_oracle(hub_radius, cone_deg):
    blade = uniform_blade(hub_radius, cone_deg)
    section = blade.section
    for kind, stiffness in (("Flap", section.EI_flap), ("Lag", section.EI_lag)):
        expected = oracle.stiffening_coefficients(
            [0.0, blade.length], [section.mass_per_length] * 2, [stiffness] * 2, SPEED_HZ,
            hub_radius=hub_radius, cone_deg=cone_deg, direction=kind.lower(), n_modes=4)
        computed = symblade_coefficients(blade, 24, kind, 4)
        assert computed == pytest.approx(expected, rel=2e-3), kind


def test_the_cones_flap_moment_couples_lag_with_a_soft_torsion():
    # the steady flap shear and moment of the coned blade (lag-torsion coupling by the flap
    # bending moment and shear in U_prestress, docs/theory.md) lower the lag modes' stiffening
    # below the uncoupled beam's by a second-order coupling: measured -0.59 % on the first lag
    # mode at GJ = 2e8 N m^2, -0.05 % at 2e9, none without cone
    expected = oracle.stiffening_coefficients([0.0, 40.0], [300.0] * 2, [1.6e9] * 2, SPEED_HZ,
                                              hub_radius=4.0, cone_deg=-6.0, direction="lag",
                                              n_modes=4)
    soft, stiffer = (symblade_coefficients(uniform_blade(4.0, -6.0, gj), 24, "Lag", 4)
                     for gj in (2e8, 2e9))
    assert np.all(soft < stiffer) and np.all(stiffer < expected)
    assert soft[0] / expected[0] - 1 == pytest.approx(-5.9e-3, abs=1e-3)
    uncone = symblade_coefficients(uniform_blade(4.0, 0.0, 2e8), 24, "Lag", 4)
    assert uncone == pytest.approx(oracle.stiffening_coefficients(
        [0.0, 40.0], [300.0] * 2, [1.6e9] * 2, SPEED_HZ, hub_radius=4.0, direction="lag",
        n_modes=4), rel=2e-3)


def test_the_trapeze_quotient_of_a_uniform_bar_is_the_rayleigh_quotient_of_its_sine_mode():
    from symblade.reports.dtu_stiffening import tension_twist_quotient
    section = symblade.Section(mass_per_length=300.0, EA=1e11, EI_flap=4e8, EI_lag=1.6e9,
                               GJ=2e8, mass_inertia_flap=30.0, mass_inertia_lag=120.0)
    blade = symblade.Blade(40.0, section)
    result = symblade.solve(blade, 0.0, 48, 8)
    mode = result.labels.index("1. Tors")
    # phi = sin(pi x / 2 L) (the bar's first torsion mode), N = m (L^2 - x^2) / 2 per Omega^2,
    # k_A^2 = (EI_flap + EI_lag) / EA, torsional inertia I_m,flap + I_m,lag
    length, m = blade.length, section.mass_per_length
    gyration2 = (section.EI_flap + section.EI_lag) / section.EA
    k = np.pi / (2 * length)
    tension = quad(lambda x: m * (length**2 - x**2) / 2 * gyration2 * (k * np.cos(k * x))**2,
                   0, length)[0]
    inertia = (section.mass_inertia_flap + section.mass_inertia_lag) * length / 2
    assert tension_twist_quotient(result, mode) == pytest.approx(tension / inertia, rel=2e-3)


def _dtu_blade():
    """The DTU 10 MW blade of its htc file without its structural damping (the coefficients
    compare undamped natural frequencies)."""
    return replace(symblade.read_hawc2_htc(symblade.data_path("DTU_10MW_RWT.htc")).blade(),
                   damping=None)


def _dtu_straightened():
    return _dtu_blade().straightened()


def _coefficients(blade, n_elements, **options):
    at_rest, rotating = (symblade.solve(blade, speed, n_elements, 12, **options)
                         for speed in (0.0, SPEED_HZ))
    return at_rest, (rotating.frequencies_hz**2 - at_rest.frequencies_hz**2) / SPEED_HZ**2


@pytest.fixture(scope="module")
def dtu_uncoupled():
    from symblade.reports.dtu_stiffening import uncoupled
    return _coefficients(uncoupled(_dtu_straightened()), 32, rotary_inertia=False,
                         coriolis=False)


def test_uncoupled_dtu_blade_stiffens_its_flap_modes_as_the_oracle(dtu_uncoupled):
    at_rest, computed = dtu_uncoupled
    blade = at_rest.blade
    table = blade.section
    stations = np.asarray(table.stations)
    mass = [s.mass_per_length for s in table.sections]
    expected = oracle.stiffening_coefficients(
        stations, mass, [s.EI_flap for s in table.sections], SPEED_HZ,
        hub_radius=blade.hub_radius, cone_deg=blade.precone_deg, n_modes=5)
    flaps = [at_rest.labels.index(f"{n}. Flap") for n in range(1, 6)]
    # measured: 1.87 / 5.55 / 11.30 / 19.13 / 29.22 (oracle 1.87 / 5.56 / 11.31 / 19.14 / 29.23);
    # the oracle's and symblade's meshes sample the 50 linear st pieces differently
    assert computed[flaps] == pytest.approx(expected, rel=3e-3)
    lags = [at_rest.labels.index(f"{n}. Lag") for n in range(1, 4)]
    expected = oracle.stiffening_coefficients(
        stations, mass, [s.EI_lag for s in table.sections], SPEED_HZ,
        hub_radius=blade.hub_radius, cone_deg=blade.precone_deg, direction="lag", n_modes=3)
    assert computed[lags] == pytest.approx(expected, rel=1e-2)


def test_straight_dtu_torsion_with_the_trapeze_term_lands_on_hawcstab2s():
    from symblade.reports.dtu_stiffening import (stiffening_coefficients,
                                                 tension_twist_quotient)
    from symblade.reports.real_blades import reference_frequencies
    at_rest, computed = _coefficients(_dtu_straightened(), 32)
    torsion = at_rest.labels.index("1. Tors")
    hawcstab2 = stiffening_coefficients(reference_frequencies("dtu10mw"),
                                        reference_frequencies("dtu10mw", SPEED_HZ), SPEED_HZ)[7]
    # measured at 32 elements: symblade 0.07, the omitted term's quotient 2.75, HAWCStab2 2.99
    assert abs(computed[torsion]) < 0.3
    assert computed[torsion] + tension_twist_quotient(at_rest, torsion) == pytest.approx(
        hawcstab2, abs=0.3)


def test_hawc2s_element_constant_tension_raises_the_coefficients():
    # HAWC2's two-node elements between the c2_def points carry a constant axial force, the
    # element mean of the tension: on the uncoupled DTU beam that raises the 1st to 5th flap
    # coefficients (measured +1.3 / +3.6 / +4.8 / +4.1 / +2.0 %, the same to 1e-6 on 80 and
    # 160 elements), the direction of HAWCStab2's differences from the uncoupled beam, and a
    # small part of their size
    axis = symblade.read_hawc2_htc(symblade.data_path("DTU_10MW_RWT.htc"))
    blade = _dtu_straightened()
    table = blade.section
    data = (np.asarray(table.stations), [s.mass_per_length for s in table.sections],
            [s.EI_flap for s in table.sections])
    options = dict(hub_radius=blade.hub_radius, cone_deg=blade.precone_deg, n_modes=5)
    rises = []
    for n_elements in (80, 160):
        exact = oracle.first_order_coefficients(*data, n_elements=n_elements, **options)
        held = oracle.first_order_coefficients(*data, constant_tension_between=axis.arc_length,
                                               n_elements=n_elements, **options)
        rises.append(held / exact - 1)
    assert np.allclose(rises[0], rises[1], rtol=0, atol=1e-5)
    assert 0.005 < rises[0][0] < 0.02
    assert np.all(rises[0][1:] > 0.015) and np.all(rises[0][1:] < 0.06)


def _element_means(stations, values, edges):
    """Each element's mean of the column ``values``, linear between ``stations`` (a dense
    midpoint rule, independent of symblade.io.hawc2_elements)."""
    means = []
    for a, b in zip(edges[:-1], edges[1:]):
        x = a + (b - a) * (np.arange(4000) + 0.5) / 4000
        means.append(np.interp(x, stations, values).mean())
    return np.array(means)


def test_hawc2s_26_elements_move_the_uncoupled_coefficients_by_a_few_percent():
    # HAWC2's whole discretisation of the uncoupled DTU beam: the properties constant over its
    # 26 elements (their means), one two-node (Hermite) element each, the element-mean tension.
    # Measured: +1.5 / +4.2 / +5.8 / +5.7 / +3.1 % on the 1st to 5th flap coefficients (the
    # properties alone +0.4 to +2.0 %, the mesh with them +0.2 to +1.7 %): a fraction of
    # HAWCStab2's +11 to +41 % over symblade's and CASEStab's (docs/validation-blades.md)
    axis = symblade.read_hawc2_htc(symblade.data_path("DTU_10MW_RWT.htc"))
    blade = _dtu_straightened()
    table = blade.section
    stations = np.asarray(table.stations)
    mass = np.array([s.mass_per_length for s in table.sections])
    stiffness = np.array([s.EI_flap for s in table.sections])
    options = dict(hub_radius=blade.hub_radius, cone_deg=blade.precone_deg, n_modes=5)
    exact = oracle.first_order_coefficients(stations, mass, stiffness, **options)
    edges = np.asarray(axis.arc_length)
    # a step table: each element's means held from its first to its last node
    steps = np.repeat(edges, 2)[1:-1] + np.concatenate([[0.0, 0.0],
                                                         np.tile([1e-9, 0.0], len(edges) - 2)])
    held_mass = np.repeat(_element_means(stations, mass, edges), 2)
    held_stiffness = np.repeat(_element_means(stations, stiffness, edges), 2)
    hawc2 = oracle.first_order_coefficients(steps, held_mass, held_stiffness, nodes=edges,
                                            constant_tension_between=edges, **options)
    rise = hawc2 / exact - 1
    assert np.all(rise > 0.01) and np.all(rise < 0.07)


@pytest.fixture(scope="module")
def curved_torsion():
    """The first torsion's coefficient of the curved DTU blade with its pre-bend times 1 and
    1/2, with and without cone (32 elements), and of the straightened blade on the linear
    element and on the geometrically exact path."""
    from symblade.reports.dtu_stiffening import prebend_scaled
    blade = _dtu_blade()
    coefficients, runs = {}, {}
    for factor in (1.0, 0.5):
        for cone in (True, False):
            case = prebend_scaled(blade, factor)
            case = case if cone else replace(case, precone_deg=0.0)
            at_rest, computed = runs[factor, cone] = _coefficients(case, 32)
            coefficients[factor, cone] = computed[at_rest.labels.index("1. Tors")]
    straight = [_coefficients(blade.straightened(), 32, equilibrium=kind)
                for kind in ("undeformed", "deformed")]
    return coefficients, [computed[at_rest.labels.index("1. Tors")]
                          for at_rest, computed in straight], runs[1.0, True]


def test_the_curved_blades_torsion_falls_with_moment_times_curvature(curved_torsion):
    # measured at 48 elements: no cone -6.38 / -1.58 (full / half pre-bend), the cone's part
    # -3.63 / -1.89, the straightened blade +0.07 (linear element), +0.12 (deformed path)
    coefficients, (straight, straight_deformed), _ = curved_torsion
    assert abs(straight) < 0.3 and abs(straight_deformed) < 0.3
    flat = {f: coefficients[f, False] - straight for f in (1.0, 0.5)}
    coned = {f: coefficients[f, True] - coefficients[f, False] for f in (1.0, 0.5)}
    assert flat[1.0] < -4.0 and 3.0 < flat[1.0] / flat[0.5] < 5.0  # pre-bend squared
    assert coned[1.0] < -2.0 and 1.5 < coned[1.0] / coned[0.5] < 2.5  # cone times pre-bend


def test_the_curved_blade_stiffens_as_casestab_on_hawc2s_elements_not_as_hawcstab2(
        curved_torsion):
    # CASEStab (an independent co-rotational beam code) on HAWC2's own 26 elements of this
    # model: its flap coefficients and the torsion's fall with rotation are symblade's, where
    # HAWCStab2's lie 11 to 41 % higher and its torsion rises.  Measured at 32 elements:
    # symblade 1.79 / 5.40 / 10.63 / 15.15 / 27.35 (1st to 5th flap), torsion -10.0;
    # CASEStab 1.78 / 5.29 / 10.20 / 14.32 / 25.53, -12.8; HAWCStab2 1.84 / 6.00 / 13.18 /
    # 21.32 / 35.93, +2.99
    from symblade.reports.dtu_hawcstab2 import CASESTAB_HAWC2_ELEMENTS_HZ, HAWCSTAB2_NAMES
    from symblade.reports.dtu_stiffening import stiffening_coefficients
    from symblade.reports.real_blades import reference_frequencies
    at_rest, computed = curved_torsion[2]
    casestab = stiffening_coefficients(*CASESTAB_HAWC2_ELEMENTS_HZ, SPEED_HZ)
    hawcstab2 = stiffening_coefficients(reference_frequencies("dtu10mw"),
                                        reference_frequencies("dtu10mw", SPEED_HZ), SPEED_HZ)
    flaps = [HAWCSTAB2_NAMES.index(f"{n}F") for n in range(1, 6)]
    symblade_flaps = computed[[at_rest.labels.index(f"{n}. Flap") for n in range(1, 6)]]
    assert symblade_flaps == pytest.approx(casestab[flaps], rel=0.08)
    higher = flaps[1:]
    assert np.all(hawcstab2[higher] > 1.1 * casestab[higher])
    assert np.all(hawcstab2[higher] > 1.1 * symblade_flaps[1:])
    torsion = HAWCSTAB2_NAMES.index("1T")
    assert casestab[torsion] < 0 and computed[at_rest.labels.index("1. Tors")] < 0 < \
        hawcstab2[torsion]


def test_the_curved_blades_torsion_fall_is_mostly_its_straightening():
    from symblade.reports.dtu_stiffening import straightening
    blade = _dtu_blade()
    unbent = straightening(blade, n_elements=32)
    # measured at 32 and 64 elements alike: 24 % of the tip's pre-bend straightened at 10 rpm;
    # the torsion falls by 20.9 mHz, the at-rest blade with 24 % less pre-bend by 16.4 mHz
    assert 0.15 < unbent["share"] < 0.35
    assert unbent["rotating"] < 0 and unbent["straightened"] < 0
    assert 0.5 < unbent["straightened"] / unbent["rotating"] < 1.0


def test_the_propeller_moment_of_a_twisted_bar_follows_each_sections_pitch():
    # the tennis-racket term: a section turned by theta from the rotor plane resists a twist by
    # Omega^2 (I_m,lag - I_m,flap) cos(2 theta) phi^2 / 2; with the pitch linear from 0 to 60 deg
    # along a bar stiff in bending, first order in Omega^2, on the sine mode of the bar's twist
    length, inertia_flap, inertia_lag, twist_deg = 30.0, 30.0, 120.0, 60.0

    def section(pitch):
        return symblade.Section(mass_per_length=300.0, EA=1e12, EI_flap=1e12, EI_lag=1e12,
                                GJ=4e7, mass_inertia_flap=inertia_flap,
                                mass_inertia_lag=inertia_lag, pitch_deg=pitch)
    blade = symblade.Blade(length, SectionTable((0.0, length), (section(0.0), section(twist_deg))))
    at_rest, computed = _coefficients(blade, 32)
    torsion = at_rest.labels.index("1. Tors")
    k = np.pi / (2 * length)

    def pitch(x):
        return np.radians(twist_deg) * x / length
    stiffening = quad(lambda x: (inertia_lag - inertia_flap) * np.cos(2 * pitch(x))
                      * np.sin(k * x)**2, 0, length)[0]
    inertia = (inertia_lag + inertia_flap) * length / 2
    # measured 0.04956 against 0.04962 (the sine is the mode of the untwisted bar only)
    assert computed[torsion] == pytest.approx(stiffening / inertia, rel=5e-3)

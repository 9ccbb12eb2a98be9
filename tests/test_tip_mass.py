"""Tip mass: a rigid body at the tip against closed-form cantilever and torsion-bar answers."""
import math

import numpy as np
import pytest
from scipy.optimize import brentq

import symblade
from sections import euler_bernoulli_section


def light_section(**overrides):
    return euler_bernoulli_section(**{**dict(mass_per_length=2.0, EA=1e12, EI_flap=1e6,
                                             EI_lag=4e6, GJ=2e5), **overrides})


def test_cantilever_with_tip_mass_frequency_equation():
    """1 + cos(bL) cosh(bL) + mu bL (cos(bL) sinh(bL) - sin(bL) cosh(bL)) = 0, mu = M / (m L)."""
    section, L, M = light_section(), 10.0, 30.0
    mu = M / (section.mass_per_length * L)
    equation = lambda x: 1 + math.cos(x) * math.cosh(x) + mu * x * (math.cos(x) * math.sinh(x) - math.sin(x) * math.cosh(x))
    roots = [brentq(equation, a, b) for a, b in ((0.5, 2.0), (2.0, 5.0), (5.0, 8.5))]
    exact = np.array(roots) ** 2 / (2 * math.pi * L**2) * math.sqrt(section.EI_flap / section.mass_per_length)
    blade = symblade.Blade(L, section, tip_mass=symblade.TipMass(M))
    result = symblade.solve(blade, 0.0, 64, 6)
    flap = np.array([f for f, l in zip(result.frequencies_hz, result.labels) if "Flap" in l])[:3]
    assert np.allclose(flap, exact, rtol=3e-7)  # the Hermite element's h^4 error of mode 3: 1e-7


def test_torsion_bar_with_tip_inertia():
    """(w L / c) tan(w L / c) = I_bar L / J_tip for a clamped bar carrying a rotary inertia."""
    section, L, J = light_section(EI_flap=1e12, EI_lag=1e12, mass_inertia_flap=0.01,
                                  mass_inertia_lag=0.02), 5.0, 0.2
    polar = 0.03
    speed = math.sqrt(section.GJ / polar)
    x = brentq(lambda x: x * math.tan(x) - polar * L / J, 1e-6, math.pi / 2 - 1e-9)
    exact = x * speed / L / (2 * math.pi)
    tip = symblade.TipMass(1e-9, inertia=(J, J / 2, J / 2, 0.0, 0.0, 0.0))  # Ixx about the span
    result = symblade.solve(symblade.Blade(L, section, tip_mass=tip), 0.0, 32, 2)
    assert result.labels[0] == "1. Tors"
    assert result.frequencies_hz[0] == pytest.approx(exact, rel=1e-8)


def test_tip_mass_adds_its_centrifugal_force_and_stays_in_equilibrium():
    section, L, M = light_section(), 10.0, 30.0
    blade = symblade.Blade(L, section, hub_radius=1.0, tip_mass=symblade.TipMass(M, center=(0.3, 0.0, 0.0)))
    omega2 = (2 * math.pi * 3.0) ** 2
    cf = symblade.cutting_forces(blade, 3.0, [0.0, L])
    tip_force = M * omega2 * (1.0 + L + 0.3)
    assert cf.normal_force[1] == pytest.approx(tip_force)
    assert cf.normal_force[0] == pytest.approx(tip_force + section.mass_per_length * omega2 * ((11.0**2 - 1.0) / 2))
    # rotating: stiffer flap than at rest, and the table path agrees with the uniform path
    table = symblade.Blade(L, symblade.SectionTable((0.0, L), (section, section)), 1.0, blade.tip_mass)
    f_uniform = symblade.solve(blade, 3.0, 32, 4).frequencies_hz
    f_table = symblade.solve(table, 3.0, 32, 4).frequencies_hz
    assert np.allclose(f_uniform, f_table, rtol=1e-9)
    assert f_uniform[0] > symblade.solve(blade, 0.0, 32, 4).frequencies_hz[0]


def test_offset_tip_mass_keeps_the_matrices_symmetric():
    from symblade.fem.assembly import assemble

    blade = symblade.Blade(8.0, symblade.princeton_blade("IV").section,
                           tip_mass=symblade.TipMass(20.0, (0.1, 0.05, -0.02), (0.5, 0.3, 0.4, 0.01, 0.02, 0.03)))
    m = assemble(blade, 8)
    for name in ("Ks", "Kf", "Kg", "Ms"):
        a = getattr(m, name).toarray()
        assert np.abs(a - a.T).max() <= 1e-12 * np.abs(a).max()
    g = m.Dg.toarray()
    assert np.abs(g + g.T).max() <= 1e-12 * np.abs(g).max()


def test_unphysical_tip_inertia_is_rejected():
    with pytest.raises(ValueError, match="triangle inequality"):
        symblade.TipMass(40.0, inertia=(2.5, 1.75, 10.0, 0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="TipMass.mass must be non-negative"):
        symblade.TipMass(-1.0)


def test_independent_tip_inertias_waive_only_the_triangle_inequality():
    tip = symblade.TipMass(40.0, inertia=(2.5, 1.75, 10.0, 0.0, 0.0, 0.0), physical=False)
    assert tip.inertia[2] == 10.0
    assert symblade.TipMass.triangle_violation(tip.inertia) == \
        "Izz = 10 > Ixx + Iyy = 2.5 + 1.75 = 4.25"
    assert symblade.TipMass.triangle_violation((1.0, 1.0, 1.5, 0.0, 0.0, 0.0)) is None
    with pytest.raises(ValueError, match="not a physical .positive semi-definite"):
        symblade.TipMass(1.0, inertia=(-1.0, 1.0, 1.0, 0.0, 0.0, 0.0), physical=False)
    with pytest.raises(ValueError, match="TipMass.mass must be non-negative"):
        symblade.TipMass(-1.0, physical=False)
    with pytest.raises(ValueError, match="TipMass.mass must be finite, got nan"):
        symblade.TipMass(float("nan"), physical=False)
    with pytest.raises(ValueError, match="TipMass.physical must be True or False, got 0"):
        symblade.TipMass(1.0, physical=0)

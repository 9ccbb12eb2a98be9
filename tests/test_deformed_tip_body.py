"""A rigid tip body and a mass product of inertia on the geometrically exact blade (statics and
modes about the deformed state).

Oracles: the linear element's tip body and product of inertia at rest (the straight blade is
the equilibrium there), the clamp's force against the centrifugal force of the deformed blade
and body (Simpson's rule over the nodes), and the closed-form stretch of a rotating bar with a
tip mass.
"""
import dataclasses
import math

import numpy as np
import pytest

import symblade
from symblade import TipMass

from test_statics import _about_x

BODY = TipMass(25.0, center=(0.05, 0.08, -0.03), inertia=(0.6, 0.4, 0.5, 0.02, -0.01, 0.03))


@pytest.mark.parametrize("case", ["I", "IV"])
def test_at_rest_a_tip_body_is_the_linear_elements(case):
    """At rest the deformed path with a tip body (offset centre of gravity, full inertia
    tensor) against the linear element with the same body: the first 8 modes within 1e-5 (the
    penalty's floor, as without a body)."""
    blade = dataclasses.replace(symblade.princeton_blade(case), tip_mass=BODY)
    straight = symblade.solve(blade, 0.0, 64, 8)
    deformed = symblade.solve(blade, 0.0, 64, 8, equilibrium="deformed")
    np.testing.assert_allclose(deformed.frequencies_hz, straight.frequencies_hz, rtol=1e-5)
    assert deformed.labels == straight.labels


def test_at_rest_a_mass_product_of_inertia_is_the_linear_elements():
    """A matrix section whose second mass moments are not principal (int rho eta zeta about M
    half the largest possible), with rotary inertias large enough to matter: the deformed path
    against the linear element, which carries the product, within 1e-5; the product itself
    moves them by up to 4.3e-3."""
    classic = dataclasses.replace(symblade.princeton_blade("III").section, GA_flap=2.24e8,
                                  GA_lag=2.24e8)
    stiffness = classic.to_matrix_section().stiffness

    def section(product):
        return symblade.MatrixSection.from_constants(
            stiffness, mass_per_length=27.96, center_of_gravity=(0.2, 0.1),
            mass_inertia_flap=2.0, mass_inertia_lag=3.0, mass_product_of_inertia=product)

    blade = symblade.Blade(8.0, section(0.5 * math.sqrt(6.0)))
    straight = symblade.solve(blade, 0.0, 64, 8)
    deformed = symblade.solve(blade, 0.0, 64, 8, equilibrium="deformed")
    np.testing.assert_allclose(deformed.frequencies_hz, straight.frequencies_hz, rtol=1e-5)
    principal = symblade.solve(symblade.Blade(8.0, section(0.0)), 0.0, 64, 8)
    assert np.abs(straight.frequencies_hz / principal.frequencies_hz - 1).max() > 2e-3  # 4.3e-3


def test_the_clamp_carries_the_centrifugal_force_of_blade_and_body():
    """Blade IV with the body at 4 Hz: the clamp's force equals the centrifugal force of the
    deformed blade (m Omega^2 P x_M, Simpson's rule over the nodes) and of the body (M Omega^2 P
    x_G) to 1e-9 of it."""
    blade = dataclasses.replace(symblade.princeton_blade("IV"), tip_mass=BODY)
    speed = 2 * math.pi * 4.0
    result = symblade.static_equilibrium(blade, rotor_speed_hz=4.0, n_elements=64)
    section = blade.section
    frames = result.rotation_matrices() @ _about_x(section.pitch_deg)
    centres = result.node_positions + frames @ np.array([0.0, *section.center_of_gravity])
    weights = np.full(129, 2.0)
    weights[1::2] = 4.0
    weights[[0, -1]] = 1.0
    weights *= (blade.length / 128) / 3
    body = result.node_positions[-1] + frames[-1] @ np.array(BODY.center)
    field = np.vstack([centres, body])
    field[:, 2] = 0.0  # the rotor plane: P drops z
    force = speed**2 * (section.mass_per_length * np.einsum("n,nk->k", weights, field[:-1])
                        + BODY.mass * field[-1])
    np.testing.assert_allclose(result.root_reaction[:3], -force, rtol=0,
                               atol=1e-9 * np.abs(force).max())


def test_a_rotating_bar_with_a_tip_mass_stretches_as_the_closed_form():
    """EA u'' = -m Omega^2 (R + x + u), u(0) = 0, EA u'(L) = M Omega^2 (R + L + u(L)): with
    k^2 = m Omega^2 / EA, u + R + x = A cos kx + B sin kx.  A soft bar (EA small) so that the
    stretch is large; 16 elements, measured 2e-8 of the tip's stretch."""
    section = symblade.Section(EA=2.0e6, EI_flap=1.0e4, EI_lag=2.0e4, GJ=1.0e4,
                               mass_per_length=10.0, mass_inertia_flap=1e-3,
                               mass_inertia_lag=2e-3)
    length, hub, tip_mass = 4.0, 1.0, 8.0
    blade = symblade.Blade(length, section, hub_radius=hub, tip_mass=TipMass(tip_mass))
    omega = 2 * math.pi * 3.0
    result = symblade.static_equilibrium(blade, rotor_speed_hz=3.0, n_elements=16)
    k = math.sqrt(section.mass_per_length * omega**2 / section.EA)
    # u(0) = 0: A = hub; tip: EA (u'(L) ) = M Omega^2 (hub + L + u(L))
    ea, m_tip = section.EA, tip_mass * omega**2
    c, s = math.cos(k * length), math.sin(k * length)
    # EA (-A k s + B k c - 1) = M Omega^2 (A c + B s)
    b = (m_tip * hub * c + ea * (1 + hub * k * s)) / (ea * k * c - m_tip * s)
    x = result.span
    exact = hub * np.cos(k * x) + b * np.sin(k * x) - hub - x
    stretch = result.displacements[:, 0]
    assert abs(exact[-1]) > 1e-2 * length
    np.testing.assert_allclose(stretch, exact, rtol=0, atol=1e-7 * abs(exact[-1]))


def test_a_tip_body_on_the_axis_keeps_the_deformed_and_undeformed_linearisations_together():
    """Blade I with a body on its axis (no lateral offset: the steady state is the stretch), 6 Hz:
    the deformed linearisation within 0.15 % of the undeformed one (measured 1.0e-3, without a
    body 8.6e-4: the stretch the undeformed one leaves out).  With the rectangle's stiffness
    moments, whose trapeze term both linearisations carry (tests/test_deformed_modes.py), the
    body's centrifugal force included in the tension."""
    body = TipMass(25.0, center=(0.05, 0.0, 0.0), inertia=(0.6, 0.4, 0.5, 0.0, 0.0, 0.0))
    blade = dataclasses.replace(symblade.princeton_blade("I"), tip_mass=body)
    undeformed = symblade.solve(blade, 6.0, 64, 8)
    deformed = symblade.solve(blade, 6.0, 64, 8, equilibrium="deformed")
    np.testing.assert_allclose(deformed.frequencies_hz, undeformed.frequencies_hz, rtol=1.5e-3)
    assert deformed.labels == undeformed.labels


def test_a_tip_body_on_a_turned_straight_axis_is_the_straight_blades():
    """The blade with the body turned rigidly (a straight axis swept and coned): the same
    frequencies at rest (the body's frame is the tip section's Lambda0)."""
    section = symblade.Section.rectangle(chord=0.2, thickness=0.05, young=7.0e10,
                                         shear=2.7e10, density=2700.0,
                                         torsion_coefficient=0.843, shear_coefficient=5 / 6)
    straight = symblade.Blade(8.0, section, tip_mass=BODY)
    direction = np.array([math.cos(0.3), 0.2, math.sin(0.3)])
    direction /= np.linalg.norm(direction)
    axis = symblade.ReferenceAxis(np.outer(np.linspace(0.0, 8.0, 5), direction))
    turned = dataclasses.replace(straight, axis=axis)
    a = symblade.solve(straight, 0.0, 16, 8, equilibrium="deformed")
    b = symblade.solve(turned, 0.0, 16, 8)
    np.testing.assert_allclose(b.frequencies_hz, a.frequencies_hz, rtol=5e-8)

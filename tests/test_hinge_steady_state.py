"""The hinged blade's own steady state (symblade.fem.steady_state): the steady flap and lag angles
about the hinge, the hinge moments there and the modes about it.

Oracles, derived by hand for a rigid uniform blade (mass m per length, length L, hinge offset
e, centre of gravity offset from the hinge's axis point by z in flap or y in lag): the moment of
the centrifugal forces Omega^2 (X, Y, 0) dm about the flap hinge, Omega^2 g(beta) with
``g = int X Z dm`` (X, Z the point's radial and axial coordinates after the turn), and about the
lag hinge, ``-Omega^2 e int Y dm``; the steady angle balances it against the spring, and the
hinged rigid blade's frequency is ``omega^2 = Omega^2 g'(beta) / I_hinge`` (flap) or
``Omega^2 e int (dY/dzeta) dm / I_hinge`` (lag).  Without hinge offset the flap balance has the
closed form ``tan 2 beta = -3 z L / (L^2 - 3 z^2 - 3 i / m)`` (i the section's flap inertia).
"""
import dataclasses
import math

import numpy as np
import pytest
from scipy.optimize import brentq

import symblade
from symblade import Root
from symblade.fem.steady_state import root_steady_state

MASS, LENGTH, SECTION_INERTIA = 10.0, 5.0, 1e-9
SPEED = 6.0  # Hz
OMEGA = 2.0 * math.pi * SPEED
OFFSET = 0.1  # m, the centre of gravity from the hinge's axis point


def rigid_blade(root, hub_radius=0.0, center_of_gravity=(0.0, 0.0)):
    section = symblade.Section(mass_per_length=MASS, EA=1e14, EI_flap=1e14, EI_lag=1e14, GJ=1e14,
                               mass_inertia_flap=SECTION_INERTIA,
                               mass_inertia_lag=SECTION_INERTIA,
                               center_of_gravity=center_of_gravity)
    return symblade.Blade(LENGTH, section, hub_radius=hub_radius, root=root)


def flap_balance(beta, e, z=OFFSET):
    """g(beta) = int X Z dm of the rigid blade turned by beta about the flap hinge."""
    c, s = math.cos(beta), math.sin(beta)
    return (MASS * (e * (LENGTH**2 / 2 * s + z * LENGTH * c)
                    + s * c * (LENGTH**3 / 3 - z * z * LENGTH)
                    + z * (c * c - s * s) * LENGTH**2 / 2) - s * c * SECTION_INERTIA * LENGTH)


def test_the_closed_form_flap_angle_of_a_free_hinge_on_the_rotor_axis():
    state = root_steady_state(rigid_blade(Root.hinge(), 0.0, (0.0, OFFSET)), SPEED)
    closed_form = 0.5 * math.atan(-3 * OFFSET * LENGTH / (
        LENGTH**2 - 3 * OFFSET**2 - 3 * SECTION_INERTIA / MASS))
    assert state.flap_angle_deg == pytest.approx(math.degrees(closed_form), rel=1e-9)
    assert state.lag_angle_deg == 0.0


@pytest.mark.parametrize("hub_radius", [0.5, 2.0])
def test_a_free_flap_hinge_carries_no_moment(hub_radius):
    blade = rigid_blade(Root.hinge(), hub_radius, (0.0, OFFSET))
    state = root_steady_state(blade, SPEED)
    beta = brentq(lambda b: flap_balance(b, hub_radius), -0.5, 0.5, xtol=1e-15)
    assert math.radians(state.flap_angle_deg) == pytest.approx(beta, rel=1e-9)
    forces = symblade.cutting_forces(blade, SPEED, [0.0, LENGTH / 2])
    clamped = symblade.cutting_forces(dataclasses.replace(blade, root=Root()), SPEED, [0.0])
    # the cantilever's root moment, the moment the hinge cannot carry, is gone
    assert abs(clamped.flap_moment[0]) > 1e3
    assert abs(forces.flap_moment[0]) < 1e-12 * abs(clamped.flap_moment[0]) * LENGTH
    assert state.flap_moment == pytest.approx(forces.flap_moment[0], abs=1e-9)


def test_a_flap_spring_carries_spring_times_angle():
    spring = 2e4  # N m/rad
    blade = rigid_blade(Root.hinge(flap_spring=spring), 0.5, (0.0, OFFSET))
    state = root_steady_state(blade, SPEED)
    beta = brentq(lambda b: OMEGA**2 * flap_balance(b, 0.5) + spring * b, -0.5, 0.5, xtol=1e-15)
    assert math.radians(state.flap_angle_deg) == pytest.approx(beta, rel=1e-9)
    moment = symblade.cutting_forces(blade, SPEED, [0.0]).flap_moment[0]
    # the flap angle turns about -y (tip up): the spring's moment about y is -k beta
    assert moment == pytest.approx(-spring * beta, rel=1e-9)
    at_rest = root_steady_state(blade, 0.0)
    assert at_rest.flap_angle_deg == 0.0 and at_rest.blade is blade


def test_a_free_lag_hinge_points_the_centre_of_gravity_at_the_rotor_axis():
    """-Omega^2 e int Y dm = 0: tan zeta = -2 y / L, whatever the hinge offset."""
    for hub_radius in (0.5, 2.0):
        blade = rigid_blade(Root.hinge(flap=False, lag=True), hub_radius, (OFFSET, 0.0))
        state = root_steady_state(blade, SPEED)
        assert state.lag_angle_deg == pytest.approx(math.degrees(math.atan(-2 * OFFSET / LENGTH)),
                                                    rel=1e-9)
        assert abs(symblade.cutting_forces(blade, SPEED, [0.0]).lag_moment[0]) < 1e-9


def test_the_hinged_rigid_blade_swings_about_its_steady_angle():
    e = 0.5
    beta = brentq(lambda b: flap_balance(b, e), -0.5, 0.5, xtol=1e-15)
    slope = (flap_balance(beta + 1e-6, e) - flap_balance(beta - 1e-6, e)) / 2e-6
    inertia = MASS * (LENGTH**3 / 3 + OFFSET**2 * LENGTH) + SECTION_INERTIA * LENGTH
    flap = symblade.solve(rigid_blade(Root.hinge(), e, (0.0, OFFSET)), SPEED, 32, 1)
    assert flap.labels[0] == "1. Flap"
    assert flap.frequencies_hz[0] == pytest.approx(
        OMEGA * math.sqrt(slope / inertia) / (2 * math.pi), rel=1e-7)
    zeta = math.atan(-2 * OFFSET / LENGTH)
    stiffness = MASS * e * (LENGTH**2 / 2 * math.cos(zeta) - OFFSET * LENGTH * math.sin(zeta))
    inertia = MASS * (LENGTH**3 / 3 + OFFSET**2 * LENGTH) + SECTION_INERTIA * LENGTH
    lag = symblade.solve(rigid_blade(Root.hinge(flap=False, lag=True), e, (OFFSET, 0.0)), SPEED,
                         32, 1)
    assert lag.labels[0] == "1. Lag"
    assert lag.frequencies_hz[0] == pytest.approx(
        OMEGA * math.sqrt(stiffness / inertia) / (2 * math.pi), rel=1e-7)


@pytest.fixture(scope="module")
def readme_hinged():
    section = symblade.Section.rectangle(chord=0.2, thickness=0.05, young=71.73e9, shear=26.9e9,
                                         density=2796.0, torsion_coefficient=0.843,
                                         center_of_gravity=(0.2, 0.1), pitch_deg=10.0)
    return symblade.Blade(length=8.0, section=section, hub_radius=0.4,
                          root=Root.hinge(flap=True, lag=True, lag_spring=5e3))


def test_flap_and_lag_hinges_together(readme_hinged):
    """Both hinges of the README's example: the flap moment vanishes, the lag moment is the
    lag spring's, along a section table as on the uniform blade."""
    state = root_steady_state(readme_hinged, SPEED)
    assert state.flap_angle_deg < 0 and state.lag_angle_deg < 0
    forces = symblade.cutting_forces(readme_hinged, SPEED, [0.0])
    scale = abs(symblade.cutting_forces(dataclasses.replace(readme_hinged, root=Root()), SPEED,
                                        [0.0]).flap_moment[0])
    assert abs(forces.flap_moment[0]) < 1e-12 * scale
    assert forces.lag_moment[0] == pytest.approx(5e3 * math.radians(state.lag_angle_deg),
                                                 rel=1e-9)
    section = readme_hinged.section
    table = dataclasses.replace(readme_hinged, section=symblade.SectionTable(
        (0.0, 3.0, 8.0), (section, section, section)))
    assert root_steady_state(table, SPEED).flap_angle_deg == pytest.approx(state.flap_angle_deg,
                                                                           rel=1e-9)
    assert root_steady_state(table, SPEED).lag_angle_deg == pytest.approx(state.lag_angle_deg,
                                                                          rel=1e-9)
    np.testing.assert_allclose(symblade.solve(table, SPEED, 16, 4).frequencies_hz,
                               symblade.solve(readme_hinged, SPEED, 16, 4).frequencies_hz,
                               rtol=1e-9)


def test_a_free_hinge_keeps_its_angles_at_rest(readme_hinged):
    free = dataclasses.replace(readme_hinged, root=Root.hinge(flap=True))
    turning = root_steady_state(free, SPEED)
    assert root_steady_state(free, 0.5).flap_angle_deg == pytest.approx(turning.flap_angle_deg,
                                                                        rel=1e-12)
    assert root_steady_state(free, 0.0).flap_angle_deg == pytest.approx(turning.flap_angle_deg,
                                                                        rel=1e-12)


@pytest.mark.parametrize("root", [Root.hinge(flap=True, lag=True, lag_spring=5e3),
                                  Root.hinge(flap=True, lag=True)], ids=["sprung", "free"])
def test_the_fan_and_the_sweep_take_the_steady_angles(readme_hinged, root):
    """A spring's angles change with the speed (the fan assembles per speed), free hinges keep
    theirs (assembled once)."""
    blade = dataclasses.replace(readme_hinged, root=root)
    speeds = [3.0, 6.0]
    fan = symblade.fan_diagram(blade, speeds, n_elements=16, n_modes=3)
    for k, speed in enumerate(speeds):
        alone = symblade.solve(blade, speed, 16, 3).frequencies_hz
        np.testing.assert_allclose(np.sort(fan.frequencies_hz[k]), np.sort(alone), rtol=1e-7)
    table = symblade.sweep({"hinged": blade}, rotor_speeds_hz=[6.0], n_elements=16, n_modes=3)
    np.testing.assert_allclose(np.sort(table.frequency_hz.to_numpy()),
                               np.sort(symblade.solve(blade, 6.0, 16, 3).frequencies_hz),
                               rtol=1e-9)


def test_a_lag_hinge_refuses_a_matrix_section_it_would_have_to_move(readme_hinged):
    flexible = dataclasses.replace(readme_hinged.section, GA_flap=1e8, GA_lag=1e8)
    matrix = dataclasses.replace(readme_hinged, section=flexible.to_matrix_section())
    with pytest.raises(symblade.InputError, match="a MatrixSection cannot be moved"):
        symblade.solve(matrix, SPEED, 8, 2)
    flap_only = dataclasses.replace(matrix, root=Root.hinge(flap=True))
    assert root_steady_state(flap_only, SPEED).flap_angle_deg < 0


def _sprung(direction, spring, hub_radius=0.5, **section):
    values = dict.fromkeys(("axial", "lag", "flap", "torsion", "lag_rotation", "flap_rotation"),
                           math.inf)
    values[direction] = spring
    blade = rigid_blade(Root.springs(**values), hub_radius)
    return dataclasses.replace(blade, section=dataclasses.replace(blade.section, **section))


def test_translational_root_springs_carry_the_root_force():
    """The rigid blade moves out (in) until k t = Omega^2 m L (e + t + L / 2) (resp. the lag
    force Omega^2 m L (y + t) of a lag offset y)."""
    spring = 3e6
    state = root_steady_state(_sprung("axial", spring), SPEED)
    expected = OMEGA**2 * MASS * LENGTH * (0.5 + LENGTH / 2) / (spring - OMEGA**2 * MASS * LENGTH)
    assert state.root_displacement[0] == pytest.approx(expected, rel=1e-9)
    blade = _sprung("lag", 2e5, center_of_gravity=(OFFSET, 0.0))
    state = root_steady_state(blade, SPEED)
    expected = OMEGA**2 * MASS * LENGTH * OFFSET / (2e5 - OMEGA**2 * MASS * LENGTH)
    assert state.root_displacement[1] == pytest.approx(expected, rel=1e-9)
    assert symblade.cutting_forces(blade, SPEED, [0.0]).lag_shear[0] == pytest.approx(
        2e5 * expected, rel=1e-9)


def test_a_torsion_spring_carries_the_propeller_moment():
    """-Omega^2 L (i_lag - i_flap) sin 2 (theta + phi) / 2 = k phi: the section twists toward
    the rotor plane."""
    spring, pitch = 500.0, math.radians(20.0)
    blade = _sprung("torsion", spring, mass_inertia_lag=0.02, mass_inertia_flap=0.002,
                    pitch_deg=20.0)
    state = root_steady_state(blade, SPEED)
    phi = brentq(lambda p: -OMEGA**2 * LENGTH * 0.018 / 2 * math.sin(2 * (pitch + p)) - spring * p,
                 -1.0, 1.0, xtol=1e-15)
    assert math.radians(state.torsion_angle_deg) == pytest.approx(phi, rel=1e-9)
    assert symblade.cutting_forces(blade, SPEED, [0.0]).torsion_moment[0] == pytest.approx(
        spring * phi, rel=1e-9)



def test_case_iv_on_a_flap_hinge_carries_no_root_moment():
    """The paper's case IV on a flap hinge: the cantilever's root flap moment (3.8e5 N m at
    6 Hz) was the hinged blade's; at the steady flap angle the hinge carries none."""
    blade = dataclasses.replace(symblade.princeton_blade("IV"), root=Root.hinge())
    clamped = symblade.cutting_forces(symblade.princeton_blade("IV"), SPEED, [0.0]).flap_moment[0]
    hinged = symblade.cutting_forces(blade, SPEED, [0.0, 4.0])
    assert abs(clamped) > 3e5
    assert abs(hinged.flap_moment[0]) < 1e-12 * abs(clamped)
    assert abs(hinged.flap_moment[1]) > 1e-3 * abs(clamped)  # the span still bends
    assert root_steady_state(blade, SPEED).flap_angle_deg < -3.0

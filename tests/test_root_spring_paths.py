"""A flap hinge with a spring (Root.hinge(flap_spring=k), docs/extending.md "Root conditions") on
every path against the rigid blade on a sprung, offset flap hinge, derived here.

The blade: uniform, mass m per length, length L outboard of the hinge at the hub radius e, its
centre of gravity z above the pitch axis (flap), the sections' flap inertia i about it, so stiff
that it stays rigid.  Turned by beta about the hinge (tip up), the point at span s and flap
offset zeta sits at X = e + s cos(beta) - zeta sin(beta) (radial), Z = s sin(beta) +
zeta cos(beta) (axial); the centrifugal potential -1/2 Omega^2 int X^2 dm has the moment about
the hinge Omega^2 g(beta), g = int X Z dm, which is

    g(beta) = m [e (L^2/2 sin(beta) + z L cos(beta)) + sin(beta) cos(beta) (L^3/3 - z^2 L)
                 + z cos(2 beta) L^2/2] - sin(beta) cos(beta) i L,

the spring's k beta.  The steady angle solves Omega^2 g(beta) + k beta = 0, the hinge's rigid
flap frequency is omega^2 = (Omega^2 g'(beta) + k) / I_hinge with I_hinge = int (s^2 + zeta^2) dm
= m (L^3/3 + z^2 L) + i L.  Without offset (z = 0, i -> 0) beta = 0 and
omega^2 = Omega^2 (1 + 3 e / (2 L)) + 3 k / (m L^3): the classical articulated rotor's
1 + 3 e / (2 (R - e)) per rev, R = e + L, stiffened by the spring.

Paths: the default sparse solver, the nested iteration (a fine mesh started from a coarse one),
shear-flexible sections (GA_flap, GA_lag) and the steady state of the hinge
(symblade.root_steady_state, its cutting_forces); the geometrically exact statics and the modes
about the deformed state carry clamped roots only and refuse a hinge by name.
"""
import dataclasses
import math

import pytest
from scipy.optimize import brentq

import symblade
from symblade import Root

MASS, LENGTH, HUB, OFFSET, SECTION_INERTIA = 10.0, 5.0, 0.5, 0.1, 1e-9  # kg/m, m, m, m, kg m
SPRING = 2e4  # N m/rad
SPEED = 6.0  # Hz
OMEGA = 2.0 * math.pi * SPEED
# N, N m^2: so stiff that the blade's own compliance against the spring, k L / EI = 1e-9,
# moves the hinge's frequency by a few 1e-10 (the tolerance 1e-9 below)
RIGID = 1e14


def blade(offset=OFFSET, **stiffness):
    section = symblade.Section(mass_per_length=MASS, EA=RIGID, EI_flap=RIGID, EI_lag=RIGID,
                               GJ=RIGID, mass_inertia_flap=SECTION_INERTIA,
                               mass_inertia_lag=SECTION_INERTIA, center_of_gravity=(0.0, offset),
                               **stiffness)
    return symblade.Blade(LENGTH, section, hub_radius=HUB, root=Root.hinge(flap_spring=SPRING))


def moment(beta, z):
    """g(beta) of the module docstring."""
    c, s = math.cos(beta), math.sin(beta)
    return (MASS * (HUB * (LENGTH**2 / 2 * s + z * LENGTH * c) + s * c * (LENGTH**3 / 3 - z * z * LENGTH)
                    + z * (c * c - s * s) * LENGTH**2 / 2) - s * c * SECTION_INERTIA * LENGTH)


def moment_slope(beta, z):
    """g'(beta), differentiated by hand."""
    c, s = math.cos(beta), math.sin(beta)
    return (MASS * (HUB * (LENGTH**2 / 2 * c - z * LENGTH * s)
                    + math.cos(2 * beta) * (LENGTH**3 / 3 - z * z * LENGTH)
                    - z * math.sin(2 * beta) * LENGTH**2)
            - math.cos(2 * beta) * SECTION_INERTIA * LENGTH)


def steady_angle(z, speed=OMEGA):
    return brentq(lambda b: speed**2 * moment(b, z) + SPRING * b, -0.5, 0.5, xtol=1e-16)


def hinge_frequency_hz(z, speed=OMEGA):
    inertia = MASS * (LENGTH**3 / 3 + z * z * LENGTH) + SECTION_INERTIA * LENGTH
    stiffness = speed**2 * moment_slope(steady_angle(z, speed), z) + SPRING
    return math.sqrt(stiffness / inertia) / (2 * math.pi)


def test_the_oracle_against_the_classical_articulated_rotor():
    """z = 0: beta = 0 and omega^2 = Omega^2 (1 + 3 e / (2 L)) + 3 k / (m L^3) (up to the
    sections' inertia i = 1e-9); g' against a central difference of g."""
    assert steady_angle(0.0) == 0.0
    classical = OMEGA**2 * (1 + 1.5 * HUB / LENGTH) + 3 * SPRING / (MASS * LENGTH**3)
    assert hinge_frequency_hz(0.0) == pytest.approx(math.sqrt(classical) / (2 * math.pi),
                                                    rel=1e-9)
    beta = steady_angle(OFFSET)
    assert -0.1 < beta < -1e-3  # the offset mass pulls the blade down, the spring holds it
    step = 1e-5
    assert moment_slope(beta, OFFSET) == pytest.approx(
        (moment(beta + step, OFFSET) - moment(beta - step, OFFSET)) / (2 * step), rel=1e-8)


@pytest.mark.parametrize("offset", [0.0, OFFSET], ids=["centred", "offset"])
def test_the_sprung_hinge_on_the_default_path(offset):
    result = symblade.solve(blade(offset), SPEED, 16, 1)
    assert result.method.startswith("sparse") and result.labels[0] == "1. Flap"
    assert result.frequencies_hz[0] == pytest.approx(hinge_frequency_hz(offset), rel=1e-9)
    at_rest = symblade.solve(blade(offset), 0.0, 16, 1).frequencies_hz[0]
    assert at_rest == pytest.approx(hinge_frequency_hz(offset, 0.0), rel=1e-9)


def test_the_sprung_hinge_on_the_nested_path():
    options = symblade.SolverOptions(nested_above=256, nested_coarse=64)
    result = symblade.solve(blade(), SPEED, 256, 2, options=options)
    assert result.method == "sparse-block-krylov"
    assert result.frequencies_hz[0] == pytest.approx(hinge_frequency_hz(OFFSET), rel=1e-9)


def test_the_sprung_hinge_with_shear_flexible_sections():
    flexible = blade(GA_flap=RIGID, GA_lag=RIGID)
    result = symblade.solve(flexible, SPEED, 16, 1)
    assert result.labels[0] == "1. Flap"
    assert result.frequencies_hz[0] == pytest.approx(hinge_frequency_hz(OFFSET), rel=1e-9)
    state = symblade.root_steady_state(flexible, SPEED)
    assert math.radians(state.flap_angle_deg) == pytest.approx(steady_angle(OFFSET), rel=1e-9)


def test_the_steady_hinge_angle_and_its_moment():
    """The steady state of the hinge: the angle of the balance, the spring's moment -k beta at
    the root (the flap angle turns about -y), none on the unsprung hinge."""
    beta = steady_angle(OFFSET)
    state = symblade.root_steady_state(blade(), SPEED)
    assert math.radians(state.flap_angle_deg) == pytest.approx(beta, rel=1e-9)
    root_moment = symblade.cutting_forces(blade(), SPEED, [0.0]).flap_moment[0]
    assert root_moment == pytest.approx(-SPRING * beta, rel=1e-9)


def test_the_geometrically_exact_paths_refuse_the_hinge_by_name():
    hinged = blade()
    with pytest.raises(symblade.InputError, match="Blade.root must be clamped, got free "
                                                  "directions flap_rotation"):
        symblade.solve(hinged, SPEED, 4, 1, equilibrium="deformed")
    with pytest.raises(symblade.InputError, match="Blade.root must be clamped"):
        symblade.static_equilibrium(hinged, SPEED, 4)
    axis = symblade.ReferenceAxis([[0.0, 0.0, 0.0], [LENGTH / 2, 0.0, 0.01], [LENGTH, 0.0, 0.04]])
    curved = dataclasses.replace(hinged, length=axis.length, axis=axis)
    with pytest.raises(symblade.InputError, match="Blade.root must be clamped"):
        symblade.solve(curved, SPEED, 4, 1)  # a blade with an axis: "deformed" by default

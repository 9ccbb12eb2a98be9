"""Blades with a reference axis (symblade.ReferenceAxis): the curve itself, its special cases and
independent answers for a curved cantilever.

Oracles: the circle the axis interpolates; Castigliano's theorem for a quarter-circle cantilever
(complementary energy of bending, torsion and normal force, integrated by scipy); invariance of
the frequencies under a rigid turn of a straight blade; a straight, twisted axis against the same
twist given as the sections' pitch.  (Frequencies of curved beams against an exact transfer
matrix: tests/test_curved_axis.py.)
"""
import dataclasses
import warnings

import numpy as np
import pytest
from scipy.integrate import quad

import symblade
from symblade import Blade, ReferenceAxis, Section, SectionTable

LENGTH = 8.0
RADIUS = 2.0 * LENGTH / np.pi  # a quarter circle of arc length LENGTH


def _section(shear_coefficient=5.0 / 6.0):
    return Section.rectangle(chord=0.2, thickness=0.05, young=7.0e10, shear=2.7e10,
                             density=2700.0, torsion_coefficient=0.843,
                             shear_coefficient=shear_coefficient)


def _quarter_circle(points=33):
    """In the (x, z) plane, from the root along x, bending toward +z (flap)."""
    angle = np.linspace(0.0, np.pi / 2, points)
    return ReferenceAxis(np.column_stack([RADIUS * np.sin(angle), np.zeros(points),
                                          RADIUS * (1 - np.cos(angle))]))


def test_the_axis_follows_the_circle_by_arc_length():
    axis = _quarter_circle()
    assert axis.length == pytest.approx(np.pi / 2 * RADIUS, rel=2e-7)
    s = np.linspace(0.0, axis.length, 101)
    points = axis.positions(s)
    # on the circle, and at the angle s / R: the spline's error through 33 points
    assert np.abs(np.hypot(points[:, 0], points[:, 2] - RADIUS) - RADIUS).max() < 5e-7 * RADIUS
    angle = np.arctan2(points[:, 0], RADIUS - points[:, 2])
    assert np.abs(angle * RADIUS - s).max() < 5e-7 * RADIUS
    frames = axis.frames(s)
    np.testing.assert_allclose(np.einsum("mji,mjk->mik", frames, frames),
                               np.broadcast_to(np.eye(3), frames.shape), atol=1e-14)
    assert np.allclose(np.linalg.det(frames), 1.0)
    # the lag axis stays y for a curve in the (x, z) plane; the flap axis turns with it
    np.testing.assert_allclose(frames[:, :, 1], np.broadcast_to([0.0, 1.0, 0.0], (101, 3)),
                               atol=1e-14)
    np.testing.assert_allclose(frames[-1, :, 0], [0.0, 0.0, 1.0], atol=3e-3)


def test_bad_axes_are_refused_by_name():
    with pytest.raises(symblade.InputError, match=r"ReferenceAxis.points must be an \(n, 3\)"):
        ReferenceAxis([[0.0, 0.0, 0.0]])
    with pytest.raises(symblade.InputError, match=r"must be finite: row 1 is \[1.0, nan, 0.0\]"):
        ReferenceAxis([[0.0, 0.0, 0.0], [1.0, np.nan, 0.0]])
    with pytest.raises(symblade.InputError, match="rows 1 and 2 coincide"):
        ReferenceAxis([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    with pytest.raises(symblade.InputError, match=r"one value per point \(2\), got 3"):
        ReferenceAxis([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]], twist_deg=[0.0, 1.0, 2.0])
    axis = _quarter_circle()
    with pytest.raises(symblade.InputError, match="must be the arc length of Blade.axis"):
        Blade(LENGTH * 1.01, _section(), axis=axis)
    with pytest.raises(symblade.InputError, match="Blade.axis must be a symblade.ReferenceAxis"):
        Blade(LENGTH, _section(), axis=np.eye(3))


def test_the_straight_element_refuses_a_curved_blade_and_the_default_is_deformed():
    blade = Blade(_quarter_circle().length, _section(), axis=_quarter_circle())
    with pytest.raises(symblade.InputError, match="equilibrium='undeformed' is the straight"):
        symblade.solve(blade, 0.0, 8, 4, equilibrium="undeformed")
    with pytest.raises(symblade.InputError, match="is straight and does not carry Blade.axis"):
        symblade.fem.assembly.assemble(blade, 8)
    with pytest.raises(symblade.InputError, match="is straight and does not carry Blade.axis"):
        symblade.cutting_forces(blade, 1.0, [0.0])
    result = symblade.solve(blade, 0.0, 8, 4)
    assert result.equilibrium_kind == "deformed"


def test_a_straight_axis_is_the_straight_blade():
    section = _section(None)
    straight = Blade(LENGTH, section)
    axis = ReferenceAxis(np.column_stack([np.linspace(0.0, LENGTH, 5), np.zeros(5),
                                          np.zeros(5)]))
    assert axis.straight
    along = Blade(LENGTH, section, axis=axis)
    for speed in (0.0, 4.0):
        a = symblade.solve(straight, speed, 16, 8, equilibrium="deformed")
        b = symblade.solve(along, speed, 16, 8)
        np.testing.assert_array_equal(a.frequencies_hz, b.frequencies_hz)
    a = symblade.static_equilibrium(straight, 4.0, 16, tip_force=(0.0, 10.0, 50.0))
    b = symblade.static_equilibrium(along, 4.0, 16, tip_force=(0.0, 10.0, 50.0))
    np.testing.assert_array_equal(a.node_positions, b.node_positions)


def test_a_two_point_axis_is_a_straight_line():
    """Two points: the straight line between them (Akima needs three points); along x it is the
    blade without an axis, turned it keeps the frequencies (as the five-point axes above)."""
    section = _section(None)
    along_x = ReferenceAxis([[0.0, 0.0, 0.0], [LENGTH, 0.0, 0.0]])
    assert along_x.straight
    assert along_x.length == LENGTH  # the chord, not the quadrature's round-off
    np.testing.assert_allclose(along_x.positions(np.array([0.0, 1.0, LENGTH])),
                               [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [LENGTH, 0.0, 0.0]], atol=1e-14)
    np.testing.assert_allclose(along_x.frames([0.0, LENGTH]),
                               np.broadcast_to(np.eye(3), (2, 3, 3)), atol=1e-15)
    reference = symblade.solve(Blade(LENGTH, section), 4.0, 16, 8, equilibrium="deformed")
    straight = symblade.solve(Blade(LENGTH, section, axis=along_x), 4.0, 16, 8)
    np.testing.assert_array_equal(straight.frequencies_hz, reference.frequencies_hz)
    direction = np.array([np.cos(0.3), 0.2, np.sin(0.3)]) / np.linalg.norm([np.cos(0.3), 0.2,
                                                                            np.sin(0.3)])
    turned_axis = ReferenceAxis([[0.0, 0.0, 0.0], LENGTH * direction])
    np.testing.assert_allclose(turned_axis.positions([0.5 * LENGTH]), [0.5 * LENGTH * direction],
                               atol=1e-14)
    np.testing.assert_allclose(turned_axis.tangents([0.0, LENGTH]), [direction, direction],
                               atol=1e-15)
    at_rest = symblade.solve(Blade(LENGTH, _section()), 0.0, 16, 8, equilibrium="deformed")
    turned = symblade.solve(Blade(turned_axis.length, _section(), axis=turned_axis), 0.0, 16, 8)
    np.testing.assert_allclose(turned.frequencies_hz, at_rest.frequencies_hz, rtol=5e-8)


@pytest.mark.parametrize("direction", [(np.cos(0.3), np.sin(0.3), 0.0),
                                       (np.cos(0.3), 0.0, np.sin(0.3)),
                                       (np.cos(0.3), 0.2, np.sin(0.3))])
def test_a_turned_straight_blade_has_the_same_frequencies(direction):
    """A rigid turn of the whole blade at rest: measured 1e-10 to 4e-9 (the round-off of the
    stiff axial terms mixed into the turned components)."""
    section = _section()
    reference = symblade.solve(Blade(LENGTH, section), 0.0, 16, 8, equilibrium="deformed")
    direction = np.asarray(direction) / np.linalg.norm(direction)
    axis = ReferenceAxis(np.outer(np.linspace(0.0, LENGTH, 5), direction))
    turned = symblade.solve(Blade(LENGTH, section, axis=axis), 0.0, 16, 8)
    np.testing.assert_allclose(turned.frequencies_hz, reference.frequencies_hz, rtol=5e-8)
    assert turned.labels == reference.labels


def test_the_axis_twist_is_the_sections_pitch():
    """Twist on a straight axis and the same twist as the sections' pitch: one blade (measured
    6e-10 at rest, 7e-12 at 5 Hz)."""
    section = _section()
    twist = np.linspace(20.0, -5.0, 6)
    stations = np.linspace(0.0, LENGTH, 6)
    points = np.column_stack([stations, np.zeros(6), np.zeros(6)])
    twisted = Blade(LENGTH, section, axis=ReferenceAxis(points, twist))
    pitched = Blade(LENGTH, SectionTable(tuple(stations), tuple(
        dataclasses.replace(section, pitch_deg=t) for t in twist)))
    for speed in (0.0, 5.0):
        a = symblade.solve(twisted, speed, 16, 10)
        b = symblade.solve(pitched, speed, 16, 10, equilibrium="deformed")
        np.testing.assert_allclose(a.frequencies_hz, b.frequencies_hz, rtol=1e-8)


def _castigliano_tip(force, section):
    """Tip displacement of the quarter circle under a small tip force (blade frame), by
    Castigliano: d_i = dU*/dF_i with U* = int (M_y^2 / 2 EI_flap + N^2 / 2 EA) R dphi in the
    plane, int (M_b^2 / 2 EI_lag + T^2 / 2 GJ) R dphi out of it (shear rigid)."""
    fx, fy, fz = force

    def in_plane(phi):
        tip_arm = np.array([RADIUS * (1 - np.sin(phi)), 0.0, RADIUS * np.cos(phi)])
        tangent = np.array([np.cos(phi), 0.0, np.sin(phi)])
        # dM_y/dF, dN/dF for F = (F_x, F_z): M_y = (arm x F)_y, N = F . t
        moment = np.array([tip_arm[2], -tip_arm[0]])
        normal = np.array([tangent[0], tangent[2]])
        return moment, normal

    def integrand(phi, i):
        moment, normal = in_plane(phi)
        load = np.array([fx, fz])
        return RADIUS * ((moment @ load) * moment[i] / section.EI_flap
                         + (normal @ load) * normal[i] / section.EA)

    dx = quad(integrand, 0.0, np.pi / 2, args=(0,), epsabs=0.0, epsrel=1e-13)[0]
    dz = quad(integrand, 0.0, np.pi / 2, args=(1,), epsabs=0.0, epsrel=1e-13)[0]
    dy = fy * RADIUS**3 * (np.pi / (4 * section.EI_lag) + (3 * np.pi / 4 - 2) / section.GJ)
    return np.array([dx, dy, dz])


@pytest.mark.parametrize("force", [(1e-3, 0.0, 0.0), (0.0, 1e-3, 0.0), (0.0, 0.0, 1e-3)])
def test_quarter_circle_cantilever_under_a_small_tip_force(force):
    """Linear response of the curved cantilever at 32 elements, the circle through 65 points:
    measured within 1.2e-7 to 2.9e-7 of the largest component (through 17, 33, 65, 129 points
    the out-of-plane error is 1.2e-5, 1.2e-6, 2.9e-7, 6e-8: the spline's geometry)."""
    section = _section(None)
    axis = _quarter_circle(65)
    blade = Blade(axis.length, section, axis=axis)
    expected = _castigliano_tip(force, section)
    tip = symblade.static_equilibrium(blade, tip_force=force, n_elements=32).displacements[-1]
    assert np.abs(tip - expected).max() < 1e-6 * np.abs(expected).max()


def test_precone_sweep_of_case_iv_at_6_hz_is_smooth():
    """Blade IV at 6 Hz about its deformed steady state, precone 0 to 5 deg in 1 deg steps
    (16 elements): every frequency changes by at most 0.5 % per step (measured 0.36 % at 32
    elements), smoothly, and no warning (a positive definite tangent at every step)."""
    blade = symblade.princeton_blade("IV")
    rows = []
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for precone in range(6):
            coned = dataclasses.replace(blade, precone_deg=float(precone))
            rows.append(symblade.solve(coned, 6.0, 16, 8, equilibrium="deformed").frequencies_hz)
    frequencies = np.array(rows)
    steps = np.diff(frequencies, axis=0) / frequencies[:-1]
    assert np.abs(steps).max() < 0.005
    # smooth: the second differences are small against the first
    curvature = np.abs(np.diff(frequencies, 2, axis=0)) / frequencies[1:-1]
    assert curvature.max() < 0.5 * np.abs(steps).max() + 1e-6


def test_a_blade_file_carries_the_axis(tmp_path):
    """[blade.axis] in a blade file: read, written back by blade_toml, the same blade; the
    length may be left to the axis."""
    from symblade.io.blade_toml import blade_toml, read_blade

    path = tmp_path / "curved.toml"
    path.write_text("""
[blade]
hub_radius = 1.0
[blade.axis]
points = [[0, 0, 0], [4, 0, -0.05], [8, 0.1, -0.2]]
twist_deg = [10, 4, 0]
[section.rectangle]
chord = 0.2
thickness = 0.05
young = 7e10
shear = 2.7e10
density = 2700.0
torsion_coefficient = 0.843
""")
    blade = read_blade(path)
    assert blade.axis is not None and blade.length == blade.axis.length
    np.testing.assert_array_equal(blade.axis.twist_deg, [10.0, 4.0, 0.0])
    again = tmp_path / "again.toml"
    again.write_text(blade_toml(blade))
    copy = read_blade(again)
    assert copy == blade
    a = symblade.solve(blade, 0.0, 8, 4)
    b = symblade.solve(copy, 0.0, 8, 4)
    np.testing.assert_array_equal(a.frequencies_hz, b.frequencies_hz)
    path.write_text(path.read_text().replace("twist_deg = [10, 4, 0]", "twist = [10, 4, 0]"))
    with pytest.raises(symblade.InputFileError, match="twist"):
        read_blade(path)

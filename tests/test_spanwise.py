"""Span-varying blades (SectionTable): exactness for uniform blades, convergence to many uniform
pieces, cutting forces against an independent integral of the centrifugal load."""
import dataclasses
import math

import numpy as np
import pytest

import symblade
from symblade.fem import kernels
from symblade.fem.assembly import element_matrices, fill_steady_strains
from symblade.fem.sections import kernel_values


def tapered_blade(offsets=True, pitch_deg=10.0):
    """Linear taper root to tip: mass, stiffnesses and inertias halve, offsets move."""
    root = symblade.princeton_blade("III" if offsets else "I").section
    root = dataclasses.replace(root, pitch_deg=pitch_deg)
    scale = lambda s, f: dataclasses.replace(
        s, mass_per_length=s.mass_per_length * f, EA=s.EA * f, EI_flap=s.EI_flap * f**2,
        EI_lag=s.EI_lag * f, GJ=s.GJ * f**2, mass_inertia_flap=s.mass_inertia_flap * f,
        mass_inertia_lag=s.mass_inertia_lag * f,
        center_of_gravity=tuple(0.5 * c for c in s.center_of_gravity) if offsets else (0, 0))
    tip = scale(root, 0.5)
    return symblade.Blade(8.0, symblade.SectionTable((0.0, 8.0), (root, tip)))


def test_uniform_blade_as_a_table_is_exactly_the_uniform_blade():
    blade = symblade.princeton_blade("IV")
    table = symblade.Blade(8.0, symblade.SectionTable((0.0, 2.0, 8.0), (blade.section,) * 3))
    for order in (1, 3):
        closed, quadrature = element_matrices(blade, 16, order), element_matrices(table, 16, order)
        for k in range(5):
            assert np.abs(quadrature[:, k] - closed[:, k]).max() <= 1e-14 * np.abs(closed[:, k]).max()
    f0 = symblade.solve(blade, 6.0, 32, 12).frequencies_hz
    f1 = symblade.solve(table, 6.0, 32, 12).frequencies_hz
    assert np.allclose(f0, f1, rtol=1e-9)


def _piecewise_uniform_frequencies(blade, rotor_speed_hz, n_pieces, n_modes):
    """Independent oracle: n uniform pieces (midpoint sections) with the closed-form kernels and
    their own tip-to-root pre-stress recursion (moment moved between shear centres)."""
    from symblade.analysis.modal import solve_matrices
    from symblade.fem.assembly import from_elements
    from symblade.fem.blade import interpolated_section

    names = kernels.declarations().ELEMENT_PARAMETERS
    h = blade.length / n_pieces
    table = np.zeros((n_pieces, len(names)))
    outboard = np.zeros(6)
    previous_shear = None
    for e in range(n_pieces - 1, -1, -1):
        section = interpolated_section(blade.section, (e + 0.5) * h)
        values = kernel_values(section)
        theta = values["pitch"]
        shear = np.array([0.0, values["eta_S"] * math.cos(theta) - values["zeta_S"] * math.sin(theta),
                          values["eta_S"] * math.sin(theta) + values["zeta_S"] * math.cos(theta)])
        if previous_shear is not None:  # the moment about the outboard piece's S, moved to ours
            outboard[3:] += np.cross(previous_shear - shear, outboard[:3])
        table[e, names.index("length")] = h
        table[e, names.index("radius_start")] = blade.hub_radius + e * h
        for name, value in values.items():
            table[e, names.index(name)] = value
        for name, value in zip(("outboard_N_x", "outboard_Q_y", "outboard_Q_z", "outboard_M_x",
                                "outboard_M_y", "outboard_M_z"), outboard):
            table[e, names.index(name)] = value
        fill_steady_strains(table[e:e + 1], values)
        outboard = kernels.element_cutting_forces(0.0, table[e])
        previous_shear = shear
    order = 3
    element = kernels.element_matrices(order, table)
    matrices = from_elements(element, order, np.linspace(0, blade.length, n_pieces + 1))
    return solve_matrices(matrices, blade, rotor_speed_hz, n_modes).frequencies_hz


@pytest.mark.parametrize("offsets", [False, True])
def test_tapered_blade_converges_to_many_uniform_pieces(offsets):
    blade = tapered_blade(offsets)
    ours = symblade.solve(blade, 6.0, 128, 12).frequencies_hz
    pieces = {n: _piecewise_uniform_frequencies(blade, 6.0, n, 12) for n in (256, 512)}
    error = {n: np.abs(pieces[n] / ours - 1).max() for n in pieces}
    assert error[512] < 2e-6  # piecewise-constant sections: an O(h^2) approximation
    assert error[512] < 0.35 * error[256]


def test_tapered_cutting_forces_against_an_integral_of_the_load():
    blade = tapered_blade(offsets=True)
    omega2 = (2 * math.pi * 5.0) ** 2
    x = np.array([0.0, 3.0, 7.0])
    cf = symblade.cutting_forces(blade, 5.0, x)
    m0, m1 = blade.section.sections[0].mass_per_length, blade.section.sections[1].mass_per_length
    mass = lambda s: m0 + (m1 - m0) * s / 8.0
    s = np.linspace(0, 8, 200001)
    for k, x0 in enumerate(x):
        inside = s >= x0
        normal = omega2 * np.trapezoid(mass(s[inside]) * s[inside], s[inside])
        assert np.isclose(cf.normal_force[k], normal, rtol=1e-8)


def test_section_table_validation():
    section = symblade.princeton_blade("I").section
    with pytest.raises(ValueError, match="stations must increase"):
        symblade.SectionTable((0.0, 3.0, 2.0), (section,) * 3)
    with pytest.raises(ValueError, match=r"stations\[0\] must be 0"):
        symblade.SectionTable((1.0, 3.0), (section,) * 2)
    with pytest.raises(ValueError, match="must be the tip"):
        symblade.Blade(8.0, symblade.SectionTable((0.0, 7.0), (section,) * 2))
    with pytest.raises(ValueError, match="straight uniform blades without tip mass or precone"):
        symblade.mbs.solve(tapered_blade(), 0.0, 8, 4)


# Pre-twisted uniform cantilever, Euler-Bernoulli, stiffness ratio EI_max / EI_min = 4, linear
# twist 0 -> beta: omega sqrt(m L^4 / EI_min) of the first two modes.  Oracle: an independent
# finite-element solution (two-plane Hermite bending with principal axes turning along the span,
# 40 and 80 elements agreeing to the digits shown) made for this project by a second engineer; the
# classical tables of this problem (Carnegie, Dawson; reviewed by Rosen 1991) were not reachable
# from this offline workplace.
PRETWISTED = {0.0: (3.5160, 7.0320), 30.0: (3.5245, 6.9586), 45.0: (3.5351, 6.8720),
              60.0: (3.5496, 6.7597), 90.0: (3.5900, 6.4850)}


@pytest.mark.parametrize("twist", sorted(PRETWISTED))
def test_pretwisted_cantilever_bending(twist):
    EI, m, L = 1e6, 10.0, 10.0
    root = symblade.Section(mass_per_length=m, EA=1e13, EI_flap=EI, EI_lag=4 * EI, GJ=1e12,
                            mass_inertia_flap=1e-9, mass_inertia_lag=1e-9)
    tip = dataclasses.replace(root, pitch_deg=twist)
    blade = symblade.Blade(L, symblade.SectionTable((0.0, L), (root, tip)))
    result = symblade.solve(blade, 0.0, 64, 2)
    nondimensional = result.frequencies_hz * 2 * math.pi / math.sqrt(EI / (m * L**4))
    assert np.allclose(nondimensional, PRETWISTED[twist], rtol=3e-5, atol=0)

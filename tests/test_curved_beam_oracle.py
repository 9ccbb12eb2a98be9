"""The curved-beam oracle against closed forms: Castigliano's theorem for quarter-circle and
helical cantilevers, the free ring's frequencies (Hoppe), the straight beam, and invariances."""
import math

import numpy as np
import pytest
from scipy.integrate import quad_vec
from scipy.linalg import eig

import beam_oracle
from beam_oracle import _skew
from curved_beam_oracle import (exact_frequencies_hz, frame, rotation_about_e1,
                                static_tip_response, system_matrix)

# a diagonal section [N, N, N, N m^2, N m^2, N m^2]: EA, GA_lag, GA_flap, GJ, EI_flap, EI_lag
EA, GA_LAG, GA_FLAP, GJ, EI_FLAP, EI_LAG = 2.0e9, 3.0e8, 2.0e8, 4.0e6, 2.0e7, 8.0e7


def diagonal_stiffness(axial=EA, shear=(GA_LAG, GA_FLAP)):
    return np.diag([axial, *shear, GJ, EI_FLAP, EI_LAG])


def coupled_section():
    """A composite-like 6x6 stiffness (bend-twist, extension-twist, offset tension and shear
    centres) and a mass with the centre of gravity off the axis, written out by hand."""
    stiffness = diagonal_stiffness()
    stiffness[3, 4] = stiffness[4, 3] = 0.4 * math.sqrt(GJ * EI_FLAP)
    stiffness[0, 3] = stiffness[3, 0] = 0.3 * math.sqrt(EA * GJ)
    stiffness[0, 5] = stiffness[5, 0] = -EA * 0.03
    stiffness[1, 3] = stiffness[3, 1] = -GA_LAG * 0.01
    m, r = 60.0, np.array([0.0, 0.05, -0.01])  # [kg/m], centre of gravity [m]
    # velocity of the centre of gravity u + th x r = u - [r x] th
    to_cg = np.hstack([np.eye(3), -_skew(r)])
    inertia = np.diag([0.9, 0.08, 0.82])  # [kg m], about the centre of gravity
    mass = m * to_cg.T @ to_cg
    mass[3:, 3:] += inertia
    return stiffness, mass


def test_straight_limit_reproduces_the_straight_oracle():
    stiffness, mass = coupled_section()
    straight = beam_oracle.exact_frequencies_hz(stiffness, mass, 6.0, highest_hz=260.0)
    curved = exact_frequencies_hz(stiffness, mass, 6.0, (0.0, 0.0, 0.0), highest_hz=260.0)
    assert len(straight) >= 8
    assert np.abs(curved / straight - 1).max() < 1e-12


# A quarter circle of radius R in the lag plane, k0 = (0, 0, 1/R): root at the origin along x,
# tip at (R, R) along y; the tip's section frame is e1 = y, e2 = -x, e3 = z.  The cantilever is
# statically determinate, so Castigliano's theorem with the full strain energy
# 1/2 int (N^2/EA + V^2/GA + T^2/GJ + M^2/EI) ds is exact for the linear beam; at the angle psi
# from the root, under a tip force P:
#   along z (out of plane): T = P R (1 - sin psi), M_eta = -P R cos psi, V_flap = P;
#   along x (radial at the tip): N = P cos psi, V = -P sin psi, M_zeta = -P R cos psi;
#   along y (tangential at the tip): N = P sin psi, V = P cos psi, M_zeta = P R (1 - sin psi),
# and int_0^(pi/2) of cos^2, sin^2, (1 - sin)^2, cos (1 - sin), sin cos, cos, 1 - sin are
# pi/4, pi/4, 3 pi/4 - 2, 1/2, 1/2, 1, pi/2 - 1.  For EA, GA -> oo these are the inextensible
# Euler-Bernoulli answers (Roark's Formulas for Stress and Strain, curved cantilevers).
RADIUS, LOAD = 3.0, 1.0e4  # [m], [N]
QUARTER = (0.0, 0.0, 1.0 / RADIUS)


def tip_in_root_frame(stiffness, force_root, curvature=QUARTER, length=math.pi / 2 * RADIUS):
    """Tip displacement and rotation (root frame) under a tip force given in the root frame."""
    tip_frame = frame(curvature, length)
    u, th = static_tip_response(stiffness, length, curvature, tip_frame.T @ force_root)
    return tip_frame @ u, tip_frame @ th


def test_quarter_circle_out_of_plane_load_is_castiglianos():
    u, _ = tip_in_root_frame(diagonal_stiffness(), (0.0, 0.0, LOAD))
    expected = LOAD * RADIUS**3 * (math.pi / (4 * EI_FLAP) + (3 * math.pi / 4 - 2) / GJ) \
        + LOAD * RADIUS * math.pi / (2 * GA_FLAP)
    assert u[2] == pytest.approx(expected, rel=1e-10)
    assert abs(u[0]) + abs(u[1]) < 1e-12 * abs(u[2])  # out of plane only
    # the textbook form, shear rigid: delta = P R^3 [pi/(4 EI) + (3 pi/4 - 2)/GJ]
    rigid = diagonal_stiffness(EA * 1e8, (GA_LAG * 1e8, GA_FLAP * 1e8))
    u, _ = tip_in_root_frame(rigid, (0.0, 0.0, LOAD))
    textbook = LOAD * RADIUS**3 * (math.pi / (4 * EI_FLAP) + (3 * math.pi / 4 - 2) / GJ)
    assert u[2] == pytest.approx(textbook, rel=1e-6)


def test_quarter_circle_in_plane_loads_are_castiglianos():
    stiffness = diagonal_stiffness()
    p, r, ei, ga = LOAD, RADIUS, EI_LAG, GA_LAG

    def exact(value):  # (approx's default absolute 1e-12 would dominate these millimetres)
        return pytest.approx(value, rel=1e-10, abs=0.0)

    u, th = tip_in_root_frame(stiffness, (p, 0.0, 0.0))  # radial at the tip
    assert u[0] == exact(p * r * math.pi / 4 * (r**2 / ei + 1 / EA + 1 / ga))
    assert u[1] == exact(p * r * (-r**2 / ei + 1 / EA - 1 / ga) / 2)
    assert th[2] == exact(-p * r**2 / ei)
    u, th = tip_in_root_frame(stiffness, (0.0, p, 0.0))  # tangential at the tip
    assert u[1] == exact(
        p * r * ((3 * math.pi / 4 - 2) * r**2 / ei + math.pi / 4 * (1 / EA + 1 / ga)))
    assert u[0] == exact(p * r * (-r**2 / ei + 1 / EA - 1 / ga) / 2)
    assert th[2] == exact(p * r**2 * (math.pi / 2 - 1) / ei)
    # the inextensible Euler-Bernoulli arc: pi P R^3 / (4 EI), (3 pi / 4 - 2) P R^3 / EI
    rigid = diagonal_stiffness(EA * 1e8, (GA_LAG * 1e8, GA_FLAP * 1e8))
    assert tip_in_root_frame(rigid, (p, 0.0, 0.0))[0][0] == pytest.approx(
        math.pi * p * r**3 / (4 * ei), rel=1e-6)
    assert tip_in_root_frame(rigid, (0.0, p, 0.0))[0][1] == pytest.approx(
        (3 * math.pi / 4 - 2) * p * r**3 / ei, rel=1e-6)


def test_helix_with_coupled_section_is_castiglianos():
    """A helical cantilever with the coupled section: the tip flexibility (6x6, root frame) by
    Castigliano's theorem, int B^T C^-1 B ds, B(s) the section resultants of a unit tip load in
    the section frame at s (the position x0(s) and frame by quadrature of the reference axis
    itself), equals the transfer matrix's."""
    stiffness, _ = coupled_section()
    curvature, length = np.array([0.15, -0.1, 0.25]), 7.0
    compliance = np.linalg.inv(stiffness)

    def position(s):  # x0(s) = int_0^s Lambda0 e1
        return quad_vec(lambda t: frame(curvature, t)[:, 0], 0.0, s, epsabs=1e-14)[0]

    tip = position(length)

    def integrand(s):
        to_section = frame(curvature, s).T
        b = np.zeros((6, 6))  # (F, M) at s from the tip force and moment, root frame
        b[0:3, 0:3] = to_section
        b[3:6, 0:3] = to_section @ _skew(tip - position(s))  # (x_tip - x0) x F
        b[3:6, 3:6] = to_section
        return b.T @ compliance @ b

    castigliano = quad_vec(integrand, 0.0, length, epsabs=0.0, epsrel=1e-12)[0]
    tip_frame = frame(curvature, length)
    oracle = np.zeros((6, 6))
    for j in range(6):
        load = np.zeros(6)
        load[j] = 1.0
        u, th = static_tip_response(stiffness, length, curvature, tip_frame.T @ load[:3],
                                    tip_frame.T @ load[3:])
        oracle[:, j] = np.concatenate([tip_frame @ u, tip_frame @ th])
    scale = np.diag([1.0, 1.0, 1.0, length, length, length])  # rotations against displacements
    assert np.abs(scale @ (oracle - castigliano) @ scale).max() < 1e-9 * np.abs(
        scale @ castigliano @ scale).max()


def ring_frequencies_hz(stiffness, mass, radius, waves):
    """The free circular ring's frequencies [Hz] with ``waves`` waves round it: fields of the
    form y e^(i n s / R) in moving-frame components are periodic, so y' = (i n / R) y = A y,
    a generalised eigenproblem (A(0) - i n / R) y = omega^2 B y, A(omega) = A(0) - omega^2 B."""
    curvature = (0.0, 0.0, 1.0 / radius)
    a0 = system_matrix(stiffness, mass, curvature, 0.0)
    b = a0 - system_matrix(stiffness, mass, curvature, 1.0)
    squares = eig(a0 - 1j * waves / radius * np.eye(12), b, right=False)
    squares = squares[np.isfinite(squares)]
    return np.sort(np.sqrt(np.abs(squares.real))) / (2 * np.pi)


def test_free_ring_has_hoppes_frequencies():
    """Inextensible, shear rigid, no rotary inertia: Hoppe's ring (Blevins, Formulas for
    Natural Frequency and Mode Shape, rings), omega^2 = EI n^2 (n^2 - 1)^2 / (m R^4 (n^2 + 1))
    in plane and EI n^2 (n^2 - 1)^2 / (m R^4 (n^2 + EI/GJ)) out of plane; n = 1 (and the
    rigid motions) at zero frequency."""
    stiffness = diagonal_stiffness(EA * 1e6, (GA_LAG * 1e6, GA_FLAP * 1e6))
    m, radius = 60.0, 2.0
    mass = np.diag([m, m, m, 0.0, 0.0, 0.0])
    for n in (1, 2, 3, 5):
        computed = ring_frequencies_hz(stiffness, mass, radius, n)
        scale = n * (n**2 - 1) / (2 * np.pi * radius**2 * math.sqrt(m))
        in_plane = scale * math.sqrt(EI_LAG / (n**2 + 1))
        out_of_plane = scale * math.sqrt(EI_FLAP / (n**2 + EI_FLAP / GJ))
        if n == 1:
            assert computed[:2].max() < 1e-6 * math.sqrt(EI_FLAP / m) / radius**2
            continue
        for expected in (in_plane, out_of_plane):
            assert np.abs(computed / expected - 1).min() < 1e-5, (n, computed, expected)


@pytest.mark.parametrize("angle_deg", [90.0, 37.0])
def test_turning_the_section_and_the_curvature_together_changes_nothing(angle_deg):
    """k0 = (0, 0, 1/R) with the section turned about the tangent by Q equals k0 = Q (0, 0, 1/R)
    (at 90 deg: the arc in the flap plane with flap and lag properties swapped)."""
    stiffness, mass = coupled_section()
    q = np.kron(np.eye(2), rotation_about_e1(angle_deg))
    curvature = np.array([0.0, 0.0, 1.0 / 4.0])
    a = exact_frequencies_hz(stiffness, mass, 6.0, curvature, highest_hz=320.0)
    b = exact_frequencies_hz(q @ stiffness @ q.T, q @ mass @ q.T, 6.0, q[:3, :3] @ curvature,
                             highest_hz=320.0)
    assert len(a) >= 8 and len(a) == len(b)
    assert np.abs(a / b - 1).max() < 1e-11


def test_large_radius_approaches_the_straight_beam_at_second_order():
    """A section unchanged by a half turn about the tangent (the diagonal one) makes the
    frequencies even in k0 = (0, k_eta, k_zeta) (the half turn takes k0 to -k0): their distance
    from the straight beam's falls as 1/R^2.  (The coupled section has a first-order term.)"""
    stiffness, mass = diagonal_stiffness(), np.diag([60.0, 60.0, 60.0, 0.9, 0.08, 0.82])
    straight = beam_oracle.exact_frequencies_hz(stiffness, mass, 6.0, highest_hz=150.0)
    distances = []
    for radius in (80.0, 160.0, 320.0):
        curved = exact_frequencies_hz(stiffness, mass, 6.0, (0.0, 0.3 / radius, 1.0 / radius),
                                      highest_hz=150.0)
        distances.append(np.abs(curved / straight - 1).max())
    rates = np.log2(np.array(distances[:-1]) / np.array(distances[1:]))
    assert np.abs(rates - 2.0).max() < 0.03, (distances, rates)

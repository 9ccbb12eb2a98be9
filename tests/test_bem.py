"""Blade element momentum theory (symblade.aero.bem) against independent computations written
here: the textbook (a, a') fixed point of a wind turbine, a hover fixed point on (induced
velocity, swirl), blade element theory where the induction vanishes, Glauert's optimum rotor
(the Betz limit); the statics' nodal moments against closed forms; the coupled steady state's
moment transfer and its errors."""
import math

import numpy as np
import pytest

import symblade
from symblade.aero import bem
from symblade.aero.bem import StationGeometry, solve_bem
from symblade.analysis.statics import equilibrium_of
from symblade.fem import statics as fem_statics
from symblade.fem.axis import pitch_rotations

LIFT_SLOPE = 2.0 * math.pi
LINEAR_RANGE_DEG = 20.0


def linear_polar(span, chord, twist_deg=None, drag=0.0, n_blades=3, center=None):
    """Sections whose lift is exactly LIFT_SLOPE alpha within +-20 deg (table points there, so
    the linear interpolation is exact), a flat plate's beyond; constant drag, no moment."""
    span = np.atleast_1d(np.asarray(span, dtype=float))
    angles = np.array([-180.0, -90.0, -LINEAR_RANGE_DEG, LINEAR_RANGE_DEG, 90.0, 180.0])
    peak = LIFT_SLOPE * math.radians(LINEAR_RANGE_DEG)
    lift = np.array([0.0, 0.0, -peak, peak, 0.0, 0.0])
    n = span.size
    return symblade.Aerodynamics(
        span=span, chord=np.broadcast_to(chord, (n,)).astype(float),
        aerodynamic_center=np.zeros((n, 2)) if center is None else center,
        relative_thickness=np.zeros(n), angle_deg=angles, polar_thickness=np.zeros(1),
        lift=lift[None, :], drag=np.full((1, 6), drag), moment=np.zeros((1, 6)),
        twist_deg=twist_deg, n_blades=n_blades)


def straight_geometry(radius, chord, twist_deg, tip_radius, hub_radius=0.0):
    """Stations of a straight, unconed blade along x (A on the pitch axis), each section turned
    by twist_deg (symblade's sign: leading edge toward +z, downwind)."""
    radius = np.asarray(radius, dtype=float)
    position = np.column_stack([radius, np.zeros_like(radius), np.zeros_like(radius)])
    return StationGeometry(position, pitch_rotations(np.radians(twist_deg)),
                           np.broadcast_to(chord, radius.shape).astype(float),
                           np.array([0.0, 0.0, 1.0]), tip_radius, hub_radius)


def textbook_bem(radius, chord, twist_deg, tip_radius, omega, wind, n_blades, drag, density,
                 hub_radius=None):
    """Hansen's fixed point on (a, a'): phi from the induction, alpha = phi + twist, the normal
    and tangential force coefficients, Prandtl's tip loss (times the hub loss, the same form in
    (r - R_hub) / R_hub, if hub_radius), a = 1 / (4 F sin^2 phi / (sigma Cn) + 1), a' = 1 /
    (4 F sin phi cos phi / (sigma Ct) - 1), relaxed until it stops moving."""
    a = np.full(np.shape(radius), 0.3)
    a_prime = np.zeros(np.shape(radius))
    sigma = chord * n_blades / (2.0 * math.pi * radius)
    for _ in range(20000):
        phi = np.arctan2((1.0 - a) * wind, (1.0 + a_prime) * omega * radius)
        alpha = phi + np.radians(twist_deg)
        cl, cd = LIFT_SLOPE * alpha, drag
        normal = cl * np.cos(phi) + cd * np.sin(phi)
        tangential = cl * np.sin(phi) - cd * np.cos(phi)
        F = 2.0 / math.pi * np.arccos(np.exp(-n_blades * (tip_radius - radius)
                                             / (2.0 * radius * np.sin(phi))))
        if hub_radius is not None:
            F = F * 2.0 / math.pi * np.arccos(np.exp(-n_blades * (radius - hub_radius)
                                                     / (2.0 * hub_radius * np.sin(phi))))
        new_a = 1.0 / (4.0 * F * np.sin(phi)**2 / (sigma * normal) + 1.0)
        new_prime = 1.0 / (4.0 * F * np.sin(phi) * np.cos(phi) / (sigma * tangential) - 1.0)
        if max(np.abs(new_a - a).max(), np.abs(new_prime - a_prime).max()) < 1e-15:
            break
        a, a_prime = a + 0.3 * (new_a - a), a_prime + 0.3 * (new_prime - a_prime)
    W = wind * (1.0 - a) / np.sin(phi)
    q = 0.5 * density * W**2 * chord
    return dict(a=a, a_prime=a_prime, alpha=alpha, normal=q * normal, tangential=q * tangential)


@pytest.mark.parametrize("hub_radius", [None, 4.0])
def test_wind_turbine_stations_match_the_textbook_fixed_point(hub_radius):
    radius = np.array([5.0, 15.0, 30.0, 45.0, 58.0, 62.0])
    chord = np.array([3.5, 3.5, 3.0, 2.4, 1.7, 1.2])
    twist = np.array([-40.0, -12.0, -6.0, -3.0, -1.0, -0.5])
    tip, omega, wind, blades, drag, density = 63.0, 1.2, 9.0, 3, 0.01, 1.225
    sections = linear_polar(radius, chord, drag=drag).at(radius)
    geometry = straight_geometry(radius, chord, twist, tip, hub_radius or 0.0)
    solved = solve_bem(geometry, sections, omega, wind, density, blades, tip_loss=True,
                       hub_loss=hub_radius is not None)
    oracle = textbook_bem(radius, chord, twist, tip, omega, wind, blades, drag, density,
                          hub_radius)
    assert np.all(oracle["a"] < bem.HIGH_INDUCTION)  # the momentum branch, no correction
    assert np.all(np.abs(oracle["alpha"]) < math.radians(LINEAR_RANGE_DEG))  # the oracle's cl
    np.testing.assert_allclose(-solved.axial_induced / wind, oracle["a"], rtol=1e-6)
    np.testing.assert_allclose(-solved.tangential_induced / (omega * radius),
                               oracle["a_prime"], rtol=1e-6)
    np.testing.assert_allclose(solved.angle_of_attack, oracle["alpha"], rtol=1e-6)
    np.testing.assert_allclose(solved.force[:, 2], oracle["normal"], rtol=1e-6)
    np.testing.assert_allclose(solved.force[:, 1], oracle["tangential"], rtol=1e-6)


def test_hover_stations_match_a_fixed_point_on_inflow_and_swirl():
    """Hover: no wind, the air drawn down through the disc (w < 0 along the rotor axis): the
    inflow v and swirl u_t from thrust = 4 pi rho r v^2 and torque force = -4 pi rho r v u_t per
    unit span, iterated directly."""
    radius = np.array([1.5, 3.0, 5.0, 7.0])
    chord, twist = 0.4, np.array([12.0, 9.0, 7.0, 6.0])
    omega, blades, drag, density = 30.0, 4, 0.012, 1.225
    sections = linear_polar(radius, chord, drag=drag).at(radius)
    solved = solve_bem(straight_geometry(radius, chord, twist, 8.0), sections, omega, 0.0,
                       density, blades, tip_loss=False)
    v, u = np.full(radius.shape, 5.0), np.zeros(radius.shape)
    for _ in range(5000):
        tangential_speed = omega * radius - u
        phi = np.arctan2(v, tangential_speed)
        alpha = np.radians(twist) - phi
        q = 0.5 * density * (v**2 + tangential_speed**2) * chord
        cl = LIFT_SLOPE * alpha
        thrust = q * (cl * np.cos(phi) - drag * np.sin(phi))
        along_motion = -q * (cl * np.sin(phi) + drag * np.cos(phi))
        new_v = np.sqrt(blades * thrust / (4.0 * math.pi * density * radius))
        new_u = -blades * along_motion / (4.0 * math.pi * density * radius * new_v)
        v, u = v + 0.5 * (new_v - v), u + 0.5 * (new_u - u)
    np.testing.assert_allclose(-solved.axial_induced, v, rtol=1e-6)
    np.testing.assert_allclose(solved.tangential_induced, u, rtol=1e-6)
    np.testing.assert_allclose(solved.force[:, 2], thrust, rtol=1e-6)
    assert np.all(solved.force[:, 2] > 0.0)  # lift along +z, the rotor axis: up


def test_vanishing_solidity_is_blade_element_theory():
    """With the chord -> 0 the induction vanishes and the loads are those of the sections in
    the undisturbed flow W = V e_z - Omega r e_y."""
    radius = np.array([10.0, 25.0, 40.0])
    chord, twist = 1e-5, np.array([-25.0, -3.0, 0.0])
    omega, wind, density = 1.0, 8.0, 1.225
    sections = linear_polar(radius, chord, drag=0.02).at(radius)
    solved = solve_bem(straight_geometry(radius, chord, twist, 45.0), sections, omega, wind,
                       density, 3, tip_loss=False)
    phi = np.arctan2(wind, omega * radius)
    alpha = phi + np.radians(twist)
    q = 0.5 * density * (wind**2 + (omega * radius)**2) * chord
    normal = q * (LIFT_SLOPE * alpha * np.cos(phi) + 0.02 * np.sin(phi))
    assert np.abs(solved.axial_induced / wind).max() < 1e-5
    np.testing.assert_allclose(solved.angle_of_attack, alpha, rtol=1e-5)
    np.testing.assert_allclose(solved.force[:, 2], normal, rtol=1e-5)


def glauert_optimum(tip_speed_ratio, inner, outer, n=200):
    """Glauert's optimum rotor without drag and losses: per local speed ratio x the axial
    induction a from x^2 = (1 - a) (4 a - 1)^2 / (1 - 3 a), a' = (1 - 3 a) / (4 a - 1), and the
    power coefficient of the annulus from inner to outer (fractions of the tip radius), 8 /
    lambda^2 int a' (1 - a) x^3 dx (Gauss-Legendre on n points)."""
    from scipy.optimize import brentq

    def induction(x):
        return brentq(lambda a: (1 - a) * (4 * a - 1)**2 / (1 - 3 * a) - x * x,
                      0.25 + 1e-15, 1.0 / 3.0 - 1e-15, xtol=1e-16)

    nodes, weights = np.polynomial.legendre.leggauss(n)
    lo, hi = inner * tip_speed_ratio, outer * tip_speed_ratio
    x = lo + (hi - lo) * (nodes + 1) / 2
    a = np.array([induction(v) for v in x])
    a_prime = (1 - 3 * a) / (4 * a - 1)
    cp = 8 / tip_speed_ratio**2 * np.sum(weights * (hi - lo) / 2 * a_prime * (1 - a) * x**3)
    return induction, cp


@pytest.fixture(scope="module")
def stiff_blade():
    """A straight blade of 40 m so stiff that its deflection under the rotor's loads is below
    1e-7 of its length: the aerodynamics of a rigid rotor."""
    section = symblade.Section.rectangle(chord=3.0, thickness=3.0, young=2e15, shear=8e14,
                                         density=1.0, torsion_coefficient=0.8)
    return symblade.Blade(length=40.0, section=section, hub_radius=10.0)


def test_glauert_optimum_rotor_reaches_the_betz_limit(stiff_blade):
    """The rotor twisted and tapered to Glauert's optimum at tip speed ratio 10 (design lift
    LIFT_SLOPE * 6 deg, no drag, no tip loss): its power coefficient is Glauert's within the
    discretisation; with the hub's disc (Glauert's share) added, that is within 1.3 % of
    Betz's 16/27 (Glauert's wake rotation: 0.988 of it at this tip speed ratio)."""
    ratio, wind, hub_fraction, blades = 10.0, 10.0, 0.2, 3
    tip = stiff_blade.hub_radius + stiff_blade.length
    omega = ratio * wind / tip
    induction, cp_glauert = glauert_optimum(ratio, hub_fraction, 1.0)
    span = np.linspace(0.0, stiff_blade.length, 401)
    radius = stiff_blade.hub_radius + span
    a = np.array([induction(omega * r / wind) for r in radius])
    a_prime = (1 - 3 * a) / (4 * a - 1)
    phi = np.arctan2(1 - a, (1 + a_prime) * omega * radius / wind)
    alpha = math.radians(6.0)
    cl = LIFT_SLOPE * alpha
    chord = 8 * math.pi * radius * a * np.sin(phi)**2 / ((1 - a) * blades * cl * np.cos(phi))
    aero = linear_polar(span, chord, twist_deg=np.degrees(alpha - phi), n_blades=blades)
    state = symblade.rotor_steady_state(stiff_blade, aero, omega / (2 * math.pi),
                                        wind_speed=wind, n_elements=64, tip_loss=False)
    cp = state.power_w / (0.5 * 1.225 * math.pi * tip**2 * wind**3)
    assert np.abs(state.tip_displacement).max() < 1e-7 * stiff_blade.length
    np.testing.assert_allclose(state.stations.axial_induction,
                               np.interp(state.stations.span, span, a), rtol=2e-4)
    assert cp == pytest.approx(cp_glauert, rel=1e-6)  # the same annulus, hub to tip
    whole_disc = cp + glauert_optimum(ratio, 1e-9, hub_fraction)[1]
    assert 0.987 * 16 / 27 < whole_disc < 16 / 27


def test_nodal_moments_bend_and_twist_a_cantilever_as_the_closed_forms():
    """A uniform distributed torque m_x and lag moment m_z per unit span on a clamped blade:
    tip twist m_x L^2 / (2 GJ) and tip lag deflection m_z L^3 / (3 EI_lag) (small loads)."""
    section = symblade.Section.rectangle(chord=0.3, thickness=0.1, young=70e9, shear=27e9,
                                         density=2700.0, torsion_coefficient=0.8)
    blade = symblade.Blade(length=5.0, section=section)
    model = fem_statics.build_model(blade, 16)
    torque, lag_moment = 1e-3 * section.GJ / blade.length**2, 1e-3 * section.EI_lag / \
        blade.length**3
    per_length = np.tile([torque, 0.0, lag_moment], (model.n_nodes, 1))
    loads = fem_statics.StaticLoads(nodal_moments=fem_statics.consistent_nodal_moments(
        model.lengths, per_length))
    equilibrium = equilibrium_of(model, loads)
    L = blade.length
    assert equilibrium.rotations[-1, 0] == pytest.approx(torque * L**2 / (2 * section.GJ),
                                                         rel=1e-5)
    assert equilibrium.displacements[-1, 1] == pytest.approx(
        lag_moment * L**3 / (3 * section.EI_lag), rel=1e-3)
    np.testing.assert_allclose(equilibrium.root_reaction[3:], [-torque * L, 0.0,
                                                               -lag_moment * L], atol=1e-6)


def test_the_pitching_moment_twists_the_blade_through_the_statics():
    """The same rotor with and without a moment coefficient about A = B: the extra twist of
    the tip is the torsion of the stations' extra moment, int_0^L (int_s^L m_x) / GJ ds, the
    blade soft in torsion only a little (linear)."""
    section = symblade.Section.rectangle(chord=0.5, thickness=0.1, young=70e9, shear=27e9,
                                         density=2700.0, torsion_coefficient=0.8)
    blade = symblade.Blade(length=8.0, section=section, hub_radius=0.5)
    states = [symblade.rotor_steady_state(
        blade, symblade.Aerodynamics.thin_airfoil(0.5, moment=cm, n_blades=4), 4.0,
        pitch_deg=-8.0, n_elements=32) for cm in (0.0, -0.02)]
    span = states[0].stations.span.to_numpy()
    extra = (states[1].stations.moment_x - states[0].stations.moment_x).to_numpy()
    outboard = np.array([np.trapezoid(extra[k:], span[k:]) for k in range(span.size)])
    twist = np.trapezoid(outboard, span) / section.GJ
    measured = states[1].equilibrium.rotations[-1, 0] - states[0].equilibrium.rotations[-1, 0]
    assert twist < 0.0  # nose-down moment, leading edge turned down
    assert measured == pytest.approx(twist, rel=2e-2)


def test_a_bem_that_does_not_converge_raises_with_its_residual(monkeypatch):
    radius = np.array([20.0, 40.0])
    sections = linear_polar(radius, 2.0).at(radius)
    monkeypatch.setattr(bem, "MAX_ITERATIONS", 1)
    with pytest.raises(symblade.NotConverged, match="relative residual"):
        solve_bem(straight_geometry(radius, 2.0, [-5.0, -2.0], 41.0), sections, 1.0, 10.0,
                  1.225, 3)


def test_rotor_steady_state_refuses_bad_arguments(stiff_blade):
    aero = symblade.Aerodynamics.thin_airfoil(1.0)
    with pytest.raises(symblade.InputError, match="number of blades"):
        symblade.rotor_steady_state(stiff_blade, aero, 0.5, wind_speed=8.0)
    with pytest.raises(symblade.InputError, match="air_density"):
        symblade.rotor_steady_state(stiff_blade, aero, 0.5, air_density=0.0, n_blades=3)
    with pytest.raises(symblade.InputError, match="rotor_speed_hz"):
        symblade.rotor_steady_state(stiff_blade, aero, float("nan"), n_blades=3)
    short = linear_polar([0.0, 30.0], 1.0)
    with pytest.raises(symblade.InputError, match="cover span 0 .. 30 m"):
        symblade.rotor_steady_state(stiff_blade, short, 0.5, wind_speed=8.0)
    with pytest.raises(symblade.InputError, match=r"rotor_steady_state with n_elements=1000000: "
                                                  r".* need about .* of memory"):
        symblade.rotor_steady_state(stiff_blade, aero, 0.5, n_blades=3, n_elements=10**6)


def test_an_ideally_twisted_hovering_rotor_has_uniform_inflow_and_a_figure_of_merit_of_one(
        stiff_blade):
    """Hover, no drag, no losses, constant chord, the twist of uniform inflow v in
    small-angle strip theory (cl = 8 pi v^2 / (B c Omega^2 r), theta = alpha + atan(v / Omega
    r)): the inflow is v within the small-angle error phi^2 (phi = 9 deg at the root: 2.5 %; the
    BEM keeps the exact angles and the swirl) and the figure of merit
    T^(3/2) / (sqrt(2 rho A) P), the ideal power of momentum theory over the power, is within
    1 % below 1 (the swirl's and the nonuniformity's losses)."""
    blades, chord, omega, inflow = 4, 1.5, 5.0, 8.0
    span = np.linspace(0.0, stiff_blade.length, 401)
    radius = stiff_blade.hub_radius + span
    cl = 8 * math.pi * inflow**2 / (blades * chord * omega**2 * radius)
    twist = np.degrees(cl / LIFT_SLOPE + np.arctan(inflow / (omega * radius)))
    aero = linear_polar(span, chord, twist_deg=twist, n_blades=blades)
    state = symblade.rotor_steady_state(stiff_blade, aero, omega / (2 * math.pi),
                                        tip_loss=False, n_elements=64)
    inner = state.stations.iloc[1:-1]  # the root and tip nodes are the disc's edges
    largest_phi = math.atan(inflow / (omega * stiff_blade.hub_radius))
    np.testing.assert_allclose(-inner.axial_induced_velocity, inflow, rtol=largest_phi**2)
    area = math.pi * ((stiff_blade.hub_radius + stiff_blade.length)**2
                      - stiff_blade.hub_radius**2)
    ideal = state.thrust_n**1.5 / math.sqrt(2 * 1.225 * area)
    assert state.power_w < 0.0  # the rotor takes power from its shaft
    assert 0.99 < ideal / -state.power_w < 1.0


def test_high_induction_follows_buhls_thrust_coefficient():
    """Heavily loaded stations (axial induction above 0.4): the thrust side of the momentum
    balance is Buhl's C_T = 8/9 + (4 F - 40/9) a + (50/9 - 4 F) a^2; the two balances in (a,
    a') solved here by scipy's fsolve."""
    from scipy.optimize import fsolve

    radius = np.array([30.0, 40.0])
    chord, twist = np.array([5.0, 4.5]), np.array([-2.0, -1.0])
    tip, omega, wind, blades, drag, density = 45.0, 1.6, 7.0, 3, 0.01, 1.225
    sections = linear_polar(radius, chord, drag=drag).at(radius)
    solved = solve_bem(straight_geometry(radius, chord, twist, tip), sections, omega, wind,
                       density, blades)

    def balances(x, r, c, theta):
        a, a_prime = x
        axial, tangential = wind * (1 - a), omega * r * (1 + a_prime)
        phi = math.atan2(axial, tangential)
        cl = LIFT_SLOPE * (phi + math.radians(theta))
        q = 0.5 * density * (axial**2 + tangential**2) * c
        F = 2 / math.pi * math.acos(math.exp(-blades * (tip - r) / (2 * r * math.sin(phi))))
        ct = 8 / 9 + (4 * F - 40 / 9) * a + (50 / 9 - 4 * F) * a * a if a > 0.4 else \
            4 * F * a * (1 - a)
        thrust = blades * q * (cl * math.cos(phi) + drag * math.sin(phi))
        torque_force = blades * q * (cl * math.sin(phi) - drag * math.cos(phi))
        annulus = 2 * math.pi * r
        return [thrust / (0.5 * density * wind**2 * annulus) - ct,
                torque_force - 4 * math.pi * density * r * F * axial * a_prime * omega * r]

    for k in range(radius.size):
        (a, a_prime), _, found, message = fsolve(
            balances, [0.5, 0.01], args=(radius[k], chord[k], twist[k]), xtol=1e-12,
            full_output=True)
        assert found == 1, message
        assert a > 0.45
        assert -solved.axial_induced[k] / wind == pytest.approx(a, rel=1e-6)
        assert -solved.tangential_induced[k] / (omega * radius[k]) == pytest.approx(a_prime,
                                                                                    rel=1e-6)


def test_a_coned_rotor_sees_the_axial_flow_normal_to_its_blade():
    """Precone b: the blade along the coned x, radius r = s cos b, the annulus dr = ds cos b;
    the section sees the axial flow's part normal to its axis, V (1 - a) cos b (the part along
    the blade drops out), and its normal force has the share cos b along the rotor axis.  The
    two balances in (a, a') written in these scalars and solved by fsolve."""
    from scipy.optimize import fsolve

    cone = math.radians(-12.0)  # toward upwind, as a wind turbine's
    span = np.array([20.0, 35.0, 50.0])
    chord, twist = np.array([3.0, 2.2, 1.5]), np.array([-6.0, -3.0, -1.0])
    tip_span, omega, wind, blades, drag, density = 60.0, 1.0, 9.0, 3, 0.01, 1.225
    axis = np.array([math.sin(cone), 0.0, math.cos(cone)])
    geometry = StationGeometry(np.column_stack([span, 0 * span, 0 * span]),
                               pitch_rotations(np.radians(twist)), chord, axis,
                               tip_span * math.cos(cone), 0.0)
    sections = linear_polar(span, chord, drag=drag).at(span)
    solved = solve_bem(geometry, sections, omega, wind, density, blades)

    def balances(x, s, c, theta):
        a, a_prime = x
        r = s * math.cos(cone)
        axial, tangential = wind * (1 - a), omega * r * (1 + a_prime)
        normal = axial * math.cos(cone)
        phi_n = math.atan2(normal, tangential)
        cl = LIFT_SLOPE * (phi_n + math.radians(theta))
        q = 0.5 * density * (normal**2 + tangential**2) * c
        phi = math.atan2(axial, tangential)
        F = 2 / math.pi * math.acos(math.exp(-blades * (tip_span * math.cos(cone) - r)
                                             / (2 * r * math.sin(phi))))
        cn = cl * math.cos(phi_n) + drag * math.sin(phi_n)
        ct = cl * math.sin(phi_n) - drag * math.cos(phi_n)
        annulus = 4 * math.pi * density * r * math.cos(cone) * F
        return [blades * q * cn * math.cos(cone) - annulus * wind**2 * a * (1 - a),
                blades * q * ct - annulus * axial * a_prime * omega * r]

    for k in range(span.size):
        (a, a_prime), _, found, message = fsolve(
            balances, [0.3, 0.01], args=(span[k], chord[k], twist[k]), xtol=1e-12,
            full_output=True)
        assert found == 1, message
        assert -solved.axial_induced[k] / wind == pytest.approx(a, rel=1e-6)
        r = span[k] * math.cos(cone)
        assert -solved.tangential_induced[k] / (omega * r) == pytest.approx(a_prime, rel=1e-6)


@pytest.fixture(scope="module")
def paper_hover():
    """The paper's blade I (rooted on the rotor axis) with a thin airfoil of drag 0.01 whose
    aerodynamic centre lies a quarter chord ahead of the pitch axis: the root station's A is
    off the axis by that offset but sweeps no annulus (its e1 is normal to e_r)."""
    return symblade.princeton_blade("I"), symblade.Aerodynamics.thin_airfoil(
        0.2, (0.05, 0.0), drag=0.01)


def test_a_rotor_rooted_on_its_axis_hovers_alike_at_opposite_pitches(paper_hover):
    """The symmetric airfoil at +-8 deg: the thrust changes sign, the power, the induced
    speeds and the mirrored angles of attack stay (the root station without momentum
    balance, the start of the inflow along the thrust's reaction)."""
    blade, aero = paper_hover
    down, up = (symblade.rotor_steady_state(blade, aero, 6.0, pitch_deg=pitch, n_blades=4,
                                            n_elements=8) for pitch in (-8.0, 8.0))
    assert down.thrust_n > 1e4
    assert up.thrust_n == pytest.approx(-down.thrust_n, rel=1e-8)
    assert up.power_w == pytest.approx(down.power_w, rel=1e-8)
    np.testing.assert_allclose(up.stations.axial_induced_velocity,
                               -down.stations.axial_induced_velocity, rtol=1e-7, atol=1e-9)
    np.testing.assert_allclose(up.stations.tangential_induced_velocity,
                               down.stations.tangential_induced_velocity, rtol=1e-7, atol=1e-9)
    np.testing.assert_allclose(up.stations.angle_of_attack_deg.iloc[1:],
                               -down.stations.angle_of_attack_deg.iloc[1:], atol=1e-7)
    assert down.stations.lift.iloc[0] == 0.0  # the root station: the loads' limit


def test_a_hover_without_thrust_says_why_it_has_no_steady_state(paper_hover):
    """At zero pitch the symmetric airfoil makes no thrust, and momentum theory has no swirl
    for its drag's torque: refused with the reason."""
    blade, aero = paper_hover
    with pytest.raises(symblade.NotConverged, match="makes no thrust.*drag's torque"):
        symblade.rotor_steady_state(blade, aero, 6.0, n_blades=4, n_elements=8)

"""Geometrically nonlinear statics (symblade.static_equilibrium) against independent answers.

Oracles: the circular arc of a cantilever under a tip moment; the elastica under a tip force
(integrated here by shooting); the closed-form axial solution of a rotating bar; the linear
Euler-Bernoulli element of symblade.fem.assembly for small loads; equilibrium of the whole
blade; invariance under a rotation of section and loads; finite differences of the residual.

The test sections are rigid in shear (the penalty GA = 1e8 EI / L^2 of symblade.fem.statics:
shear deflection 3e-8 of bending) and nearly inextensible (EA = 1e8 EI / L^2: a tip force P
stretches the blade by P L / EA = 1e-8 L at P L^2 / EI = 1), so the inextensible
Euler-Bernoulli answers apply to about 1e-8 L.
"""
import dataclasses
import math
import types

import numpy as np
import pytest
import scipy.sparse.linalg
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

import symblade
from symblade.fem import assembly
from symblade.fem import statics as fem_statics

LENGTH = 2.0
EI = 3.0
SLENDER = symblade.Section(mass_per_length=1.5, EA=1e8 * EI / LENGTH**2, EI_flap=EI, EI_lag=EI,
                           GJ=2.0, mass_inertia_flap=0.0, mass_inertia_lag=0.0)
BEAM = symblade.Blade(length=LENGTH, section=SLENDER)


def elastica_tip(load: float):
    """(x, z) / L of the tip of the inextensible cantilever under a dead tip force P normal to
    its axis, load = P L^2 / EI: theta'' = -load cos(theta), theta(0) = 0, theta'(1) = 0."""
    def shoot(curvature):
        solution = solve_ivp(lambda s, y: [y[1], -load * math.cos(y[0]), math.cos(y[0]),
                                           math.sin(y[0])],
                             (0.0, 1.0), [0.0, curvature, 0.0, 0.0], rtol=1e-12, atol=1e-14)
        return solution.y[:, -1]

    curvature = brentq(lambda k: shoot(k)[1], 1e-12, load, xtol=1e-15)
    end = shoot(curvature)
    return end[2], end[3]


def test_tip_moment_bends_the_cantilever_into_the_quarter_circle():
    """M L / EI = pi / 2: the exact arc of radius rho = EI / M = 2 L / pi, tip at (rho, 0, rho),
    the tip section turned by 90 deg about -y; every node on the arc."""
    moment = math.pi / 2 * EI / LENGTH
    result = symblade.static_equilibrium(BEAM, n_elements=64, tip_moment=(0.0, -moment, 0.0))
    rho = 2 * LENGTH / math.pi
    assert np.linalg.norm(result.tip_position - [rho, 0.0, rho]) < 1e-4 * LENGTH
    assert np.linalg.norm(result.tip_position - [rho, 0.0, rho]) < 1e-8 * LENGTH  # measured 2e-9
    radius = np.hypot(result.node_positions[:, 0], result.node_positions[:, 2] - rho)
    assert np.abs(radius - rho).max() < 1e-8 * LENGTH
    angle = result.span / rho  # the arc's angle at each node
    np.testing.assert_allclose(result.rotations[:, 1], -angle, atol=1e-8)
    np.testing.assert_allclose(result.rotations[:, [0, 2]], 0.0, atol=1e-12)
    # a constant bending moment throughout, in the section frame (the eta axis stays y): at the
    # Gauss points to 1e-9, at the tip node, extrapolated from them, to 6e-7 (measured)
    np.testing.assert_allclose(result.section_forces[:, 4], -moment, rtol=1e-6)
    np.testing.assert_allclose(result.section_forces[:-1, 4], -moment, rtol=1e-7)


def test_tip_force_gives_the_elastica():
    """P L^2 / EI = 1: tip deflection 0.30172 L, shortening 0.05643 L (the elastica)."""
    x, z = elastica_tip(1.0)
    assert (round(z, 5), round(1 - x, 5)) == (0.30172, 0.05643)
    result = symblade.static_equilibrium(BEAM, n_elements=64, tip_force=(0.0, 0.0, EI / LENGTH**2))
    error = result.tip_position / LENGTH - [x, 0.0, z]
    assert np.abs(error).max() < 1e-4
    assert np.abs(error).max() < 5e-8  # measured 1e-8: the extension P L / EA


def test_elastica_converges_at_the_fourth_power_of_the_element_length():
    """Quadratic elements on the reduced Gauss rule: nodal errors fall as h^4 (measured 3.9 to
    4.2 between 2 and 16 elements; the extension floor 1e-8 L limits finer meshes)."""
    x, z = elastica_tip(1.0)
    errors = []
    for n in (2, 4, 8, 16):
        result = symblade.static_equilibrium(BEAM, n_elements=n, tip_force=(0, 0, EI / LENGTH**2))
        errors.append(np.linalg.norm(result.tip_position / LENGTH - [x, 0.0, z]))
    rates = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert rates.min() > 3.7, rates
    assert errors[-1] < 1e-7


def test_quarter_circle_converges_at_the_fourth_power_of_the_element_length():
    moment = math.pi / 2 * EI / LENGTH
    rho = 2 * LENGTH / math.pi
    errors = [np.linalg.norm(symblade.static_equilibrium(
        BEAM, n_elements=n, tip_moment=(0, -moment, 0)).tip_position - [rho, 0, rho])
        for n in (4, 8, 16, 32)]
    rates = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert rates.min() > 3.9, rates  # measured 4.31, 4.09, 4.02


def test_rotating_bar_stretches_as_the_closed_form_solution():
    """EA u'' = -m Omega^2 (R + x + u), u(0) = 0, N(L) = 0: with k^2 = m Omega^2 / EA,
    u = R cos(kx) + B sin(kx) - (R + x), B = (1 + R k sin(kL)) / (k cos(kL)).  The strain
    Gamma_x = |x'| - 1 of a straight bar is u' exactly, so the nonlinear bar obeys exactly this
    equation (deformation-dependent centrifugal field included)."""
    length, hub, mass, stiffness, speed_hz = 10.0, 2.0, 12.0, 4e6, 3.0
    section = symblade.Section(mass_per_length=mass, EA=stiffness, EI_flap=1e5, EI_lag=2e5,
                               GJ=1e5, mass_inertia_flap=0.0, mass_inertia_lag=0.0)
    blade = symblade.Blade(length=length, section=section, hub_radius=hub)
    omega = 2 * math.pi * speed_hz
    k = math.sqrt(mass * omega**2 / stiffness)
    b = (1 + hub * k * math.sin(k * length)) / (k * math.cos(k * length))

    def exact(x):
        return hub * np.cos(k * x) + b * np.sin(k * x) - (hub + x)

    result = symblade.static_equilibrium(blade, rotor_speed_hz=speed_hz, n_elements=16)
    assert exact(length) > 0.05  # a large stretch: 6.2 cm
    np.testing.assert_allclose(result.displacements[:, 0], exact(result.span),
                               rtol=0, atol=1e-7 * exact(length))  # measured 1.7e-8 (h^4)
    np.testing.assert_allclose(result.displacements[:, 1:], 0.0, atol=1e-12)
    # the normal force EA u' at the root against the closed form's
    root_force = stiffness * (b * k - 1)  # EA u'(0)
    assert result.cutting_forces[0, 0] == pytest.approx(root_force, rel=1e-3)
    assert -result.root_reaction[0] == pytest.approx(root_force, rel=1e-9)


def test_a_small_load_on_the_rotating_blade_meets_the_linear_stiffness():
    """The increment of a small tip load on the blade spinning at 6 Hz against K(Omega) q = f of
    the linear element (Ks - Omega^2 Kf + Omega^2 Kg: centrifugal stiffening, spin softening,
    the pitch's flap-lag coupling).  The nonlinear base state is the stretched blade (EA = 1e12:
    stretch 7e-6 m), the linear one the undeformed; measured agreement 2e-6 of the response."""
    section = symblade.Section(mass_per_length=28.0, EA=1e12, EI_flap=1.5e5, EI_lag=2.4e6,
                               GJ=5e4, mass_inertia_flap=0.0, mass_inertia_lag=0.0,
                               pitch_deg=15.0)
    blade = symblade.Blade(length=8.0, section=section, hub_radius=0.5)
    speed_hz, force, moment = 6.0, np.array([0.0, 1e-2, 1e-2]), np.array([1e-3, 0.0, 0.0])
    base = symblade.static_equilibrium(blade, rotor_speed_hz=speed_hz, n_elements=32)
    loaded = symblade.static_equilibrium(blade, rotor_speed_hz=speed_hz, n_elements=32,
                                         tip_force=force, tip_moment=moment)
    response = loaded.displacements[-1] - base.displacements[-1]
    turn = loaded.rotations[-1] - base.rotations[-1]
    matrices = assembly.assemble(blade, n_elements=32, order=3)
    stiffness = matrices.stiffness(2 * math.pi * speed_hz).to_sparse().tocsc()
    load = np.zeros(matrices.n_dofs)
    tip = matrices.nodal_indices[-1]
    to_b = np.array([[1, 0, 0, 0, 0, 0], [0, 1, 0, 0, 0, 0], [0, 0, 0, 1, 0, 0]], dtype=float)
    to_theta = np.array([[0, 0, 0, 0, 0, 1], [0, 0, 0, 0, -1, 0], [0, 0, 1, 0, 0, 0]],
                        dtype=float)
    load[tip] = to_b.T @ force + to_theta.T @ moment
    q = scipy.sparse.linalg.spsolve(stiffness, load)
    at_rest = _linear_tip_response(blade, 32, force, moment)[0]
    assert np.abs(to_b @ q[tip] - at_rest).max() > 0.3 * np.abs(at_rest).max()  # stiffened
    np.testing.assert_allclose(response, to_b @ q[tip], rtol=0,
                               atol=1e-5 * np.abs(response).max())
    np.testing.assert_allclose(turn, to_theta @ q[tip], rtol=0, atol=1e-5 * np.abs(turn).max())


def test_precone_tilts_the_centrifugal_force():
    """A stiff blade coned by b toward the rotor axis (rotor axis (sin b, 0, cos b) in the blade
    frame): the clamp carries -int m Omega^2 (R + s) P e1 ds, P e1 = (cos^2 b, 0, -sin b cos b),
    to the blade's deflection (1e-8 of the span here)."""
    section = symblade.Section(mass_per_length=30.0, EA=1e13, EI_flap=1e12, EI_lag=1e12,
                               GJ=1e12, mass_inertia_flap=0.0, mass_inertia_lag=0.0)
    cone, hub, length, speed_hz = math.radians(8.0), 1.5, 10.0, 2.0
    blade = symblade.Blade(length=length, section=section, hub_radius=hub, precone_deg=8.0)
    result = symblade.static_equilibrium(blade, rotor_speed_hz=speed_hz, n_elements=8)
    total = 30.0 * (2 * math.pi * speed_hz) ** 2 * (hub * length + length**2 / 2)
    expected = -total * np.array([math.cos(cone) ** 2, 0.0, -math.sin(cone) * math.cos(cone)])
    np.testing.assert_allclose(result.root_reaction[:3], expected, rtol=1e-7)


def test_the_paper_blade_with_offsets_at_6_hz_finds_its_deformed_equilibrium():
    """Blade IV (M and N 0.45 m apart on a 0.2 m chord, 15 deg pitch) at 6 Hz: the centrifugal
    force at M and the tension at N bend it by 1.7 m in lag; Newton reaches it at the full load
    in one step (the predictor's first stress and the positions re-integrated from the
    rotations, symblade.fem.statics) and ends at the residual's round-off (the shear penalty's
    GA eps).  The clamp carries the centrifugal
    force of the deformed mass, m Omega^2 P (R + x_M) integrated by Simpson's rule over the nodes
    (measured 5e-11 of it at 64 elements)."""
    blade = symblade.princeton_blade("IV")
    speed = 2 * math.pi * 6.0
    result = symblade.static_equilibrium(blade, rotor_speed_hz=6.0, n_elements=64)
    assert result.load_factors == (1.0,) and result.converged_steps == (True,)
    assert result.displacements[-1, 1] < -1.5
    section = blade.section
    offset = _about_x(section.pitch_deg) @ [0.0, *section.center_of_gravity]
    centres = result.node_positions + result.rotation_matrices() @ offset
    weights = np.full(129, 2.0)
    weights[1::2] = 4.0
    weights[[0, -1]] = 1.0
    weights *= (8.0 / 128) / 3
    field = centres.copy()
    field[:, 2] = 0.0  # the rotor plane: P drops z
    force = section.mass_per_length * speed**2 * np.einsum("n,nk->k", weights, field)
    np.testing.assert_allclose(result.root_reaction[:3], -force, rtol=0,
                               atol=1e-9 * np.abs(force).max())


def _linear_tip_response(blade, n_elements, force, moment):
    """Tip displacement of B and rotation from symblade's linear element: K q = f with the
    tip loads' generalised forces on (u_N, v_S, v', w_S, w', phi).

    Linear kinematics (symblade.theory.kinematics): the section turns by theta = (phi, -w',
    v'); B's displacement is d_B = (u + v' eta_N,y + w' zeta_N,z, v + phi z_S, w - phi y_S)
    with N and S in blade-frame components."""
    matrices = assembly.assemble(blade, n_elements=n_elements, order=3)
    stiffness = matrices.Ks.to_sparse().tocsc()
    section = blade.tip_section
    pitch = math.radians(section.pitch_deg)
    rotate = np.array([[math.cos(pitch), -math.sin(pitch)], [math.sin(pitch), math.cos(pitch)]])
    n_y, n_z = rotate @ section.neutral_axis
    s_y, s_z = rotate @ section.shear_center
    #               u    v    v'   w    w'   phi
    to_b = np.array([[1, 0, n_y, 0, n_z, 0],
                     [0, 1, 0, 0, 0, s_z],
                     [0, 0, 0, 1, 0, -s_y]], dtype=float)
    to_theta = np.array([[0, 0, 0, 0, 0, 1], [0, 0, 0, 0, -1, 0], [0, 0, 1, 0, 0, 0]],
                        dtype=float)
    load = np.zeros(matrices.n_dofs)
    tip = matrices.nodal_indices[-1]
    load[tip] = to_b.T @ force + to_theta.T @ moment
    q = scipy.sparse.linalg.spsolve(stiffness, load)
    return to_b @ q[tip], to_theta @ q[tip]


def test_small_loads_reproduce_the_linear_element():
    """The paper's blade with offsets and 15 deg pitch under a small tip force and moment.

    Differences allowed, relative to the tip response: the nonlinear terms, of the order of
    the tip rotation (here 7e-8 rad; at 100 times the load the shortening 1/2 int w'^2 ds is
    1.5e-6 of the response), and the round-off of positions of the order of L (1e-15 m, 5e-9 of
    the response); the shear flexibility of the penalty, 3e-8; both elements are nodally exact
    for tip loads on a uniform blade."""
    blade = symblade.princeton_blade("IV")
    force = np.array([0.2, 1.0, -1.5]) * 1e-4
    moment = np.array([0.3, -0.5, 0.8]) * 1e-4
    linear_b, linear_theta = _linear_tip_response(blade, 16, force, moment)
    result = symblade.static_equilibrium(blade, n_elements=16, tip_force=force,
                                         tip_moment=moment)
    scale = np.abs(linear_b).max()
    assert 1e-9 * blade.length < scale < 1e-7 * blade.length
    np.testing.assert_allclose(result.displacements[-1], linear_b, rtol=0, atol=1e-6 * scale)
    np.testing.assert_allclose(result.rotations[-1], linear_theta,
                               atol=1e-6 * np.abs(linear_theta).max())


def test_small_loads_on_a_span_varying_blade_reproduce_the_linear_element():
    """The DTU 10 MW blade's sections (SectionTable, 51 stations, structural pitch from -43 to
    +4 deg) without their offsets under a small tip force: both models interpolate the sections
    between the stations and converge to the same beam; at 64 elements they agree within 1e-4
    of the tip deflection (measured 1.5e-5; 4e-7 at 128 elements).

    With the offsets (shear centres up to 0.4 m off the pitch axis, varying along the span) the
    two differ by 0.5 % of the flap deflection, converged: the linear element constrains the
    shear-centre line's slopes (w at S), the 6x6 stiffness at B the pitch axis' (C of a classic
    section sees its offsets as locally constant), which differ by phi d(S)/ds."""
    import dataclasses

    stations = symblade.read_hawc2_st(symblade.data_path("DTU_10MW_RWT_Blade_st.dat")).section
    centred = tuple(dataclasses.replace(s, neutral_axis=(0.0, 0.0), shear_center=(0.0, 0.0),
                                        center_of_gravity=(0.0, 0.0)) for s in stations.sections)
    blade = symblade.Blade(length=stations.stations[-1],
                           section=symblade.SectionTable(stations.stations, centred))
    force = np.array([0.0, 2.0, 10.0])
    linear_b, _ = _linear_tip_response(blade, 64, force, np.zeros(3))
    result = symblade.static_equilibrium(blade, n_elements=64, tip_force=force)
    scale = np.abs(linear_b).max()
    assert scale > 1e-4
    np.testing.assert_allclose(result.displacements[-1], linear_b, rtol=0, atol=1e-4 * scale)


def test_large_loads_step_and_impossible_loads_raise_the_clear_error():
    """P L^2 / EI = 10 does not converge in one Newton solve from the straight blade: the step
    is halved, then lengthened again, and the equilibrium is the elastica's.  A tip moment that
    would turn the tip by 1.9 * 180 deg is past the rotation parameters' range (180 deg): the
    error says how far the load got."""
    x, z = elastica_tip(10.0)
    result = symblade.static_equilibrium(BEAM, n_elements=64, tip_force=(0, 0, 10 * EI / LENGTH**2))
    assert not all(result.converged_steps) and result.converged_steps[-1]
    assert result.load_factors[-1] == 1.0 and min(result.load_factors) <= 0.5
    assert np.abs(result.tip_position / LENGTH - [x, 0.0, z]).max() < 1e-6
    with pytest.raises(symblade.StaticsNotConverged, match="180 deg") as caught:
        symblade.static_equilibrium(BEAM, n_elements=16,
                                    tip_moment=(0, -1.9 * math.pi * EI / LENGTH, 0))
    assert isinstance(caught.value, symblade.NotConverged)
    assert 0.4 < caught.value.load_factor < 0.53  # 0.526 of the moment turns the tip by 180 deg
    assert caught.value.history and not caught.value.history[-1].converged


def test_near_180_deg_the_mesh_must_resolve_the_rotations():
    """M L / EI = 0.95 pi turns the tip by 171 deg: resolved by 64 elements (arc within 1e-5 L);
    0.98 pi (176 deg) is refused with the reason rather than answered by one of the spurious
    equilibria the Gibbs parameters admit there (tip errors of 1e-2 L)."""
    curvature = 0.95 * math.pi / LENGTH
    result = symblade.static_equilibrium(BEAM, n_elements=64,
                                         tip_moment=(0, -curvature * EI, 0))
    rho = 1 / curvature
    exact = [rho * math.sin(curvature * LENGTH), 0.0, rho * (1 - math.cos(curvature * LENGTH))]
    assert np.linalg.norm(result.tip_position - exact) < 1e-5 * LENGTH  # measured 6e-6
    with pytest.raises(symblade.StaticsNotConverged, match="does not resolve the rotations"):
        symblade.static_equilibrium(BEAM, n_elements=64,
                                    tip_moment=(0, -0.98 * math.pi / LENGTH * EI, 0))


def test_a_stiff_axis_converges_in_one_load_step():
    """EA L^2 / EI = 1e4 with the shear penalty GA = 1e8 EI / L^2: plain Newton diverges from
    the straight blade (spurious resultants GA O(theta^3) of the first iterate in the tangent)
    and needed 131 load steps, 1498 iterations, for the quarter circle; the mixed integration
    point iteration takes one step (5 iterations with the positions re-integrated from the
    rotations, symblade.fem.statics; 6 without)."""
    section = symblade.Section(mass_per_length=1.0, EA=1e4 * EI / LENGTH**2, EI_flap=EI,
                               EI_lag=EI, GJ=2.0, mass_inertia_flap=0.0, mass_inertia_lag=0.0)
    blade = symblade.Blade(length=LENGTH, section=section)
    result = symblade.static_equilibrium(blade, n_elements=64,
                                         tip_moment=(0, -math.pi / 2 * EI / LENGTH, 0))
    rho = 2 * LENGTH / math.pi
    assert result.load_factors == (1.0,) and result.iterations <= 6  # measured 5
    # the extensible arc: the bending moment leaves the axis unstretched
    assert np.linalg.norm(result.tip_position - [rho, 0.0, rho]) < 1e-8 * LENGTH


def _offset_section(pitch_deg):
    return symblade.Section(mass_per_length=20.0, EA=5e7, EI_flap=4e4, EI_lag=9e4, GJ=3e4,
                            mass_inertia_flap=0.02, mass_inertia_lag=0.1,
                            center_of_gravity=(0.05, 0.02), neutral_axis=(-0.03, 0.01),
                            shear_center=(0.02, -0.015), pitch_deg=pitch_deg)


def _about_x(angle_deg):
    c, s = math.cos(math.radians(angle_deg)), math.sin(math.radians(angle_deg))
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def test_a_load_rotated_with_the_section_gives_the_rotated_answer():
    """Pitching the sections by 35 deg and turning every dead load with them by 35 deg about
    the span turns the whole deformed blade (positions, rotation vectors, resultants)."""
    q = _about_x(35.0)
    loads = dict(tip_force=np.array([-800.0, 1500.0, 2500.0]),
                 tip_moment=np.array([300.0, -900.0, 400.0]), gravity=np.array([1.0, -4.0, -9.0]))
    distributed = np.array([10.0, 80.0, -150.0])
    first = symblade.static_equilibrium(symblade.Blade(length=4.0, section=_offset_section(10.0)),
                                        n_elements=12, distributed_load=lambda s: distributed,
                                        **loads)
    turned = symblade.static_equilibrium(
        symblade.Blade(length=4.0, section=_offset_section(45.0)), n_elements=12,
        distributed_load=lambda s: q @ distributed, **{k: q @ v for k, v in loads.items()})
    assert np.abs(first.rotations).max() > 0.3  # large rotations
    np.testing.assert_allclose(turned.node_positions, first.node_positions @ q.T, atol=1e-10)
    np.testing.assert_allclose(turned.rotations, first.rotations @ q.T, atol=1e-9)
    # the resultants carry the shear penalty's round-off, GA eps L / h (GA = 6e11 N here)
    scale = np.abs(first.cutting_forces).max()
    np.testing.assert_allclose(turned.cutting_forces[:, :3], first.cutting_forces[:, :3] @ q.T,
                               rtol=0, atol=1e-6 * scale)
    np.testing.assert_allclose(turned.cutting_forces[:, 3:], first.cutting_forces[:, 3:] @ q.T,
                               rtol=0, atol=1e-6 * scale)
    np.testing.assert_allclose(turned.section_forces, first.section_forces, rtol=0,
                               atol=1e-6 * scale)


def _loaded_model(tip_moment):
    """A pre-bent, swept, twisted blade with offsets, a tip body with offsets and products of
    inertia, precone and hub radius, on a random deformed state."""
    angle = np.linspace(0.0, 0.4, 5)
    axis = symblade.ReferenceAxis(np.column_stack([4.0 * np.sin(angle), 0.3 * angle**2,
                                                   4.0 * (1.0 - np.cos(angle))]),
                                  twist_deg=[10.0, 6.0, 3.0, 1.0, 0.0])
    body = symblade.TipMass(3.0, center=(0.05, 0.04, -0.02),
                            inertia=(0.06, 0.04, 0.05, 0.002, -0.001, 0.003))
    blade = symblade.Blade(length=axis.length, section=_offset_section(20.0), hub_radius=1.5,
                           precone_deg=4.0, axis=axis, tip_mass=body)
    model = fem_statics.build_model(blade, 3)
    loads = fem_statics.StaticLoads(
        rotor_speed_squared=30.0, gravity=np.array([2.0, -3.0, -9.81]),
        tip_force=np.array([100.0, -200.0, 300.0]), tip_moment=np.array(tip_moment),
        distributed=np.full((3, 2, 3), [5.0, -20.0, 40.0]))
    rng = np.random.default_rng(7)
    nodes = model.reference_nodes()
    nodes[1:] += 0.2 * rng.standard_normal(nodes[1:].shape)
    return model, loads, nodes


def _finite_difference(function, values, step=1e-6):
    columns = []
    for k in range(values.size):
        delta = np.zeros(values.size)
        delta[k] = step
        columns.append((function(values + delta) - function(values - delta)) / (2 * step))
    return np.array(columns).T


def test_tangent_is_the_derivative_of_the_residual():
    """At a random deformed state of a curved blade with a tip body, with every load
    (centrifugal with precone, gravity, distributed, tip force and a dead moment about three
    axes)."""
    model, loads, nodes = _loaded_model([300.0, -900.0, 400.0])
    table = model.loaded_table(loads, 1.0)

    def residual(free):
        state = fem_statics.linearise(model, fem_statics._with_free(nodes, free), table, loads,
                                      1.0)
        return state.residual

    state = fem_statics.linearise(model, nodes, table, loads, 1.0)
    tangent = fem_statics.band_to_dense(state.band)
    numeric = _finite_difference(residual, fem_statics._free(nodes))
    assert np.abs(tangent - numeric).max() < 1e-7 * np.abs(tangent).max()
    # a dead moment about several axes is not conservative: the tangent's skew part is that of
    # its load stiffness, in the tip's rotation parameters
    load, jacobian = np.empty(3), np.empty((3, 3))
    fem_statics.kernels.statics_module().dead_moment_load(*nodes[-1, 3:], *loads.tip_moment,
                                                          load, jacobian)
    skew = tangent - tangent.T
    assert np.abs(jacobian - jacobian.T).max() > 100.0  # N m
    np.testing.assert_allclose(skew[-3:, -3:], -(jacobian - jacobian.T), rtol=0, atol=1e-2)
    skew[-3:, -3:] = 0.0
    assert np.abs(skew).max() < 1e-12 * np.abs(tangent).max()


def _field_matrix(statics, q, length):
    """B (12, 18): the fields (x, x', c, c') at Gauss point q from the element's three nodes'
    values (x, c), written out: node a's shape value and slope on each component."""
    b = np.zeros((12, 18))
    for a in range(3):
        for m in range(2):  # positions, rotation parameters
            for k in range(3):
                b[6 * m + k, 6 * a + 3 * m + k] = statics.SHAPE_VALUES[q, a]
                b[6 * m + 3 + k, 6 * a + 3 * m + k] = statics.SHAPE_SLOPES[q, a] / length
    return b


def test_the_element_kernels_are_the_gauss_rule_of_the_point_kernels():
    """The element kernels (which apply the field matrix by its structure) against the point
    kernels carried to the element's values by B written out: sum_q w_q h B^T g and
    B^T H B of the potential and of the strains' curvature, J B of the strains; and the
    deformed inertia's element matrices against N^T m N with N = (N_0 I, N_1 I, N_2 I)."""
    from symblade.fem import deformed

    model, loads, nodes = _loaded_model([300.0, -900.0, 400.0])
    statics = fem_statics.kernels.statics_module()
    table = model.loaded_table(loads, 1.0)
    n = model.n_elements
    energy, gradient, hessian = np.empty(n), np.empty((n, 18)), np.empty((n, 18, 18))
    statics.element_potentials(nodes, model.lengths, table, energy, gradient, hessian)
    strains, jacobians = np.empty((n, 2, 6)), np.empty((n, 2, 6, 18))
    statics.element_strains(nodes, model.lengths, table, strains, jacobians)
    weights = np.random.default_rng(3).standard_normal((n, 2, 6))
    curvature = np.empty((n, 18, 18))
    statics.element_strain_curvature(nodes, model.lengths, table, weights, curvature)
    g, h, c = np.empty(12), np.empty((12, 12)), np.empty((12, 12))
    point_strains, point_jacobian = np.empty(6), np.empty((6, 12))
    for e in range(n):
        values = nodes[2 * e:2 * e + 3].ravel()
        expected = [0.0, np.zeros(18), np.zeros((18, 18)), np.zeros((18, 18))]
        for q in range(2):
            b = _field_matrix(statics, q, model.lengths[e])
            fields = b @ values
            weight = statics.GAUSS_WEIGHTS[q] * model.lengths[e]
            expected[0] += weight * statics.point_potential(fields, table[e, q], g, h)
            expected[1] += weight * (b.T @ g)
            expected[2] += weight * (b.T @ h @ b)
            statics.point_strain_curvature(fields, table[e, q], weights[e, q], c)
            expected[3] += weight * (b.T @ c @ b)
            statics.point_strains(fields, table[e, q], point_strains, point_jacobian)
            np.testing.assert_allclose(strains[e, q], point_strains, rtol=0,
                                       atol=1e-14 * np.abs(point_strains).max())
            np.testing.assert_allclose(jacobians[e, q], point_jacobian @ b, rtol=0,
                                       atol=1e-14 * np.abs(jacobians[e, q]).max())
        for got, want in zip((energy[e], gradient[e], hessian[e], curvature[e]), expected):
            np.testing.assert_allclose(got, want, rtol=0, atol=1e-13 * np.abs(want).max())
    inertia = fem_statics.kernels.deformed_inertia_module()
    parameters = deformed.inertia_table(model)
    mass, gyroscopic = np.empty((n, 18, 18)), np.empty((n, 18, 18))
    inertia.element_inertia(nodes, model.lengths, parameters, mass, gyroscopic)
    m, r = np.empty((6, 6)), np.empty((6, 6))
    for e in range(n):
        want_mass, want_gyroscopic = np.zeros((18, 18)), np.zeros((18, 18))
        for q in range(inertia.MASS_GAUSS_WEIGHTS.size):
            shape = np.hstack([value * np.eye(6) for value in inertia.MASS_SHAPE_VALUES[q]])
            inertia.point_inertia(shape @ nodes[2 * e:2 * e + 3].ravel(), parameters[e, q], m, r)
            weight = inertia.MASS_GAUSS_WEIGHTS[q] * model.lengths[e]
            want_mass += weight * (shape.T @ m @ shape)
            want_gyroscopic += weight * (shape.T @ r @ shape)
        np.testing.assert_allclose(mass[e], want_mass, rtol=0, atol=1e-14 * np.abs(want_mass).max())
        np.testing.assert_allclose(gyroscopic[e], want_gyroscopic, rtol=0,
                                   atol=1e-14 * np.abs(want_gyroscopic).max())


def test_the_field_matrix_the_element_kernels_apply_is_the_theorys_layout():
    """The element kernels apply B by a fixed structure (_element_fields, _field_rows,
    _add_field_form: each value of a node enters one field by its shape value
    and one by its slope; the deformed inertia takes a node's values as its CONFIGURATION).
    That structure is the one read off the theory's symbols: which of statics.FIELDS is which
    position or rotation parameter or the slope of one, a node's values (x, c), three nodes; so
    that a theory reordering or adding fields fails here rather than giving wrong tangents."""
    from symblade.theory import deformed_inertia
    from symblade.theory import statics as theory

    statics = fem_statics.kernels.statics_module()
    node_values = (*theory.position, *theory.gibbs)  # a node's values as the model stores them
    n = len(node_values)
    assert tuple(deformed_inertia.CONFIGURATION) == node_values
    assert theory.NODE_VALUES == n and len(theory.NODE_XI) == 3
    slope_of = dict(zip((*theory.position_slope, *theory.gibbs_slope), node_values))
    length = 0.7
    nodes = np.random.default_rng(7).standard_normal((3, n))
    fields = np.empty(len(theory.FIELDS))
    for q in range(statics.GAUSS_WEIGHTS.size):
        want = np.zeros((len(theory.FIELDS), 3 * n))
        for i, field in enumerate(theory.FIELDS):
            if field in slope_of:
                want[i, node_values.index(slope_of[field])::n] = statics.SHAPE_SLOPES[q] / length
            else:
                want[i, node_values.index(field)::n] = statics.SHAPE_VALUES[q]
        transposed = np.empty_like(want.T)
        statics._field_rows(q, length, np.eye(len(theory.FIELDS)), transposed)
        assert np.array_equal(transposed.T, want)
        statics._element_fields(nodes, 0, q, length, fields)
        np.testing.assert_allclose(fields, want @ nodes.ravel(), rtol=0, atol=1e-14)


def test_without_a_tip_moment_the_residual_is_the_gradient_of_the_energy():
    """Conservative loads: the residual is the gradient of the potential energy and the
    tangent is symmetric (to round-off)."""
    model, loads, nodes = _loaded_model([0.0, 0.0, 0.0])
    table = model.loaded_table(loads, 1.0)

    def energy(free):
        return np.array([fem_statics.linearise(model, fem_statics._with_free(nodes, free),
                                               table, loads, 1.0).energy])

    state = fem_statics.linearise(model, nodes, table, loads, 1.0)
    gradient = _finite_difference(energy, fem_statics._free(nodes))[0]
    assert np.abs(gradient - state.residual).max() < 1e-7 * np.abs(state.residual).max()
    tangent = fem_statics.band_to_dense(state.band)
    assert np.abs(tangent - tangent.T).max() < 1e-12 * np.abs(tangent).max()


def test_the_root_carries_the_tip_loads():
    """Equilibrium of the whole deformed blade: the clamp's force is -F and its moment about the
    root -(x_tip x F + M), exact for the discrete solution up to the sum of the residual Newton
    leaves (at most sqrt(n_values) 1e-10 of the load, measured 8e-10); near the tip the resultants are the
    tip loads, at a node the moment M + (x_tip - x) x F (to the element's accuracy)."""
    force, moment = np.array([300.0, -500.0, 900.0]), np.array([200.0, -400.0, 100.0])
    result = symblade.static_equilibrium(symblade.Blade(length=4.0, section=_offset_section(20.0)),
                                         n_elements=32, tip_force=force, tip_moment=moment)
    tip = result.tip_position
    assert np.abs(result.rotations).max() > 0.05
    scale = np.abs(force).max()
    np.testing.assert_allclose(result.root_reaction[:3], -force, rtol=0, atol=1e-8 * scale)
    np.testing.assert_allclose(result.root_reaction[3:], -(np.cross(tip, force) + moment),
                               rtol=0, atol=1e-8 * scale * 4.0)
    lever = tip - result.node_positions
    expected = np.hstack([np.broadcast_to(force, lever.shape), moment + np.cross(lever, force)])
    np.testing.assert_allclose(result.cutting_forces, expected, rtol=0,
                               atol=1e-4 * np.abs(expected).max())


def test_distributed_load_as_nodal_array_equals_the_callable():
    """A load linear in the span as a callable and as its nodal values: the same quadrature."""
    def load(s):
        return np.array([0.0, 20.0 * s, -50.0 + 10.0 * s])

    blade = symblade.Blade(length=4.0, section=_offset_section(20.0))
    first = symblade.static_equilibrium(blade, n_elements=8, distributed_load=load)
    nodal = np.array([load(s) for s in np.linspace(0.0, 4.0, 17)])
    second = symblade.static_equilibrium(blade, n_elements=8, distributed_load=nodal)
    np.testing.assert_allclose(second.node_positions, first.node_positions, atol=1e-13)
    total = np.array([0.0, 20.0 * 8.0, -50.0 * 4.0 + 10.0 * 8.0])  # int_0^4 f ds
    np.testing.assert_allclose(first.root_reaction[:3], -total, rtol=0, atol=1e-8 * 200.0)


def test_gravity_weighs_the_blade_at_its_centre_of_gravity():
    """The clamp carries the weight m g L, and the moment of the weight hanging at the deformed
    centres of gravity x + R Q_p r_M (Simpson's rule over the nodes)."""
    blade = symblade.Blade(length=4.0, section=_offset_section(20.0))
    g = np.array([0.0, 0.0, -9.81])
    result = symblade.static_equilibrium(blade, n_elements=32, gravity=g)
    weight = 20.0 * 4.0 * g
    np.testing.assert_allclose(result.root_reaction[:3], -weight, rtol=0, atol=1e-8 * 784.8)
    offset = _about_x(20.0) @ [0.0, *blade.section.center_of_gravity]
    centres = result.node_positions + result.rotation_matrices() @ offset
    assert np.abs(centres[:, 2] - result.node_positions[:, 2] - offset[2]).max() > 5e-5
    weights = np.full(65, 2.0)
    weights[1::2] = 4.0
    weights[[0, -1]] = 1.0
    weights *= (4.0 / 64) / 3  # Simpson's rule on the 65 nodes
    moment = np.einsum("n,nk->k", weights, np.cross(centres, 20.0 * g))
    np.testing.assert_allclose(result.root_reaction[3:], -moment, rtol=0, atol=1e-6 * 1569.0)


def test_a_blade_of_two_equal_stations_is_the_uniform_blade():
    section = _offset_section(20.0)
    uniform = symblade.Blade(length=4.0, section=section)
    table = symblade.Blade(length=4.0, section=symblade.SectionTable((0.0, 4.0), (section, section)))
    kwargs = dict(n_elements=8, tip_force=(0, 2000.0, 5000.0), rotor_speed_hz=2.0)
    np.testing.assert_allclose(symblade.static_equilibrium(table, **kwargs).node_positions,
                               symblade.static_equilibrium(uniform, **kwargs).node_positions,
                               atol=1e-12)


def test_a_newton_solve_of_64_elements_takes_a_few_iterations():
    """(Its time is benchmarks/run.py's, not a test's.)"""
    fem_statics.EQUILIBRIA.clear()  # Newton's method, not a kept equilibrium
    result = symblade.static_equilibrium(BEAM, n_elements=64, tip_force=(0, 0, EI / LENGTH**2))
    assert result.iterations <= 6  # measured 4


@pytest.mark.parametrize("arguments, field", [
    (dict(tip_force=(1.0, 2.0)), "tip_force"),
    (dict(tip_moment=(0.0, math.nan, 0.0)), "tip_moment"),
    (dict(gravity="down"), "gravity"),
    (dict(distributed_load=np.zeros((5, 3))), "distributed_load"),
    (dict(distributed_load=lambda s: (0.0, 1.0)), "distributed_load"),
    (dict(n_elements=0), "n_elements"),
    (dict(rotor_speed_hz=math.inf), "rotor_speed_hz"),
])
def test_bad_arguments_are_refused_by_name(arguments, field):
    with pytest.raises(symblade.InputError, match=field):
        symblade.static_equilibrium(BEAM, **arguments)


def test_blades_the_statics_does_not_carry_are_refused_by_name():
    with pytest.raises(symblade.InputError, match="root"):
        symblade.static_equilibrium(symblade.Blade(length=2.0, section=SLENDER,
                                                   root=symblade.Root.hinge()))


def test_matrix_and_classic_sections_give_the_same_deflection():
    """A shear-flexible classic section and its MatrixSection: the same static state (C and the
    mass constants reach the statics by the linear element's path).  Without the stiffness
    moments, which a 6x6 matrix cannot hold: with them the classic section's statics carry the
    helical fibres' trapeze term (tension times twist, 2e-7 of the deflection here)."""
    section = dataclasses.replace(
        symblade.Section.rectangle(0.2, 0.05, 71.73e9, 26.9e9, 2796.0, 0.843,
                                   shear_coefficient=5 / 6, pitch_deg=15.0,
                                   neutral_axis=(-0.02, -0.01), shear_center=(0.01, -0.02)),
        stiffness_third_moments=(0.0,) * 4, stiffness_fourth_moments=(0.0,) * 5)
    loads = dict(rotor_speed_hz=1.0, tip_force=(0.0, 100.0, 300.0), n_elements=16)
    classic = symblade.static_equilibrium(symblade.Blade(8.0, section), **loads)
    matrix = symblade.static_equilibrium(symblade.Blade(8.0, section.to_matrix_section()), **loads)
    assert np.abs(classic.node_positions - matrix.node_positions).max() < 1e-10 * 8.0


def test_resultants_at_a_state_that_cannot_carry_a_load_are_refused_by_name():
    """A state whose elements' strain Jacobians are singular has no resultants in equilibrium
    with the loads: a SymbladeError naming the elements, not LAPACK's "singular matrix"."""
    model = types.SimpleNamespace(n_elements=3, lengths=np.full(3, 0.5))
    jacobians = np.zeros((3, 2, 6, fem_statics.ELEMENT_VALUES))
    with pytest.raises(symblade.SymbladeError, match=r"element\(s\) \[0, 1, 2\] of 3"):
        fem_statics.equilibrium_resultants(model, jacobians, np.ones(3 * 12))


def test_the_load_scale_is_the_undeformed_residual_kept_once_per_direction():
    """load_scale, the warm starts' convergence scale: the norm of the undeformed blade's
    residual under the loads, to rounding, the potentials evaluated once for all loads of one
    direction (a fan's speeds)."""
    from symblade.fem import statics as fem_statics

    model = fem_statics.build_model(symblade.princeton_blade("IV"), 8)

    def direct(loads):
        state = fem_statics.linearise(model, model.reference_nodes(),
                                      model.loaded_table(loads, 1.0), loads, 1.0)
        return float(np.linalg.norm(state.residual))

    fem_statics.SCALES.clear()
    for hz in (0.5, 3.0, 6.0, 7.0):
        loads = fem_statics.StaticLoads(rotor_speed_squared=(2 * np.pi * hz) ** 2)
        assert fem_statics.load_scale(model, loads) == pytest.approx(direct(loads), rel=1e-13)
    assert len(fem_statics.SCALES._values) == 1
    mixed = fem_statics.StaticLoads(rotor_speed_squared=30.0, gravity=np.array([0.0, 0.0, -9.81]),
                                    tip_force=np.array([0.0, 5.0, -40.0]))
    assert fem_statics.load_scale(model, mixed) == pytest.approx(direct(mixed), rel=1e-13)
    assert fem_statics.load_scale(model, fem_statics.StaticLoads()) == 0.0

"""The aeroelastic solve about the BEM steady state (symblade.aeroelastic_solve(...,
steady_state=)) against the undeformed solve in its limit, a hinged rigid blade's decay rate and
a finite-difference linearisation of one station's loads written here."""
import dataclasses
import math

import numpy as np
import pytest

import symblade
from symblade.analysis import aeroelastic_modes
from symblade.analysis.statics import equilibrium_nodes
from symblade.fem.load_stiffness import gibbs_rotations, load_jacobians

# --- the zero-wind, zero-load limit: the undeformed aeroelastic solve ------------------------
# The paper's blade I at zero pitch in hover: its symmetric thin airfoil at zero angle of
# attack carries no lift, so the BEM's induction vanishes; the state-based matrices then are the
# undeformed theory's (A1)-(A8) at the sections' steady positions.  Both without tip loss (the
# undeformed theory has none).  The centrifugal field still stretches the blade: blade I's tip
# moves out by u = 9.5 mm (u / x = 1.2e-3 at the tip, 1.8e-3 at the root), and the state's
# sections, further out, see the larger speed Omega (x + u); the undeformed theory linearises
# about r = x.  That raises the state's flap damping by 0.23 % once the mesh has converged (16
# and 32 elements; 0.27 % on 8) and moves the lag frequency by 0.08 %: a model difference (the
# steady extension), not a discretisation one.  With the axial stiffness made a thousand times
# larger the extension goes (u / x ~ 1e-6) and the two paths agree as the mesh is refined:
# 4e-4 on 8 elements, 5e-6 on 32, 2.6e-6 on 64 (both paths take the polar's slope as its
# table segment's; a central difference over +-0.5 deg on one of them leaves a floor of 7e-5).

HOVER_HZ, N_HOVER = 6.0, 8


def without_stiffness_moments(blade):
    """The blade with its rectangle's E-weighted fourth moments left out: the helical fibres'
    trapeze term (B2) is taken by the operating state about its whole steady strain (tension
    and the thrust's curvatures and twist), by the undeformed linearisation about the
    centrifugal tension's strain only (docs/limitations.md); left out, the two compare on the
    rest."""
    return dataclasses.replace(blade, section=dataclasses.replace(
        blade.section, stiffness_fourth_moments=(0.0,) * 5))


@pytest.fixture(scope="module")
def unloaded_hover():
    blade = without_stiffness_moments(symblade.princeton_blade("I"))
    aerodynamics = symblade.Aerodynamics.thin_airfoil(0.2, (0.05, 0.0))
    state = symblade.rotor_steady_state(blade, aerodynamics, HOVER_HZ, n_blades=4,
                                        n_elements=N_HOVER, tip_loss=False)
    return blade, aerodynamics, state


def test_zero_load_limit_is_the_undeformed_aeroelastic_solve(unloaded_hover):
    blade, aerodynamics, state = unloaded_hover
    assert abs(state.thrust_n) < 1e-3 and np.abs(state.tip_displacement[1:]).max() < 1e-9
    about = symblade.aeroelastic_solve(blade, aerodynamics, HOVER_HZ, n_elements=N_HOVER,
                                       n_modes=6, unsteady="quasi-steady", steady_state=state)
    undeformed = symblade.aeroelastic_solve(blade, aerodynamics, HOVER_HZ, n_elements=N_HOVER,
                                            n_modes=6, unsteady="quasi-steady")
    assert about.labels == undeformed.labels
    np.testing.assert_allclose(about.natural_frequencies_hz, undeformed.natural_frequencies_hz,
                               rtol=2e-3)
    flap = [k for k, label in enumerate(about.labels) if label.endswith("Flap")]
    assert min(about.damping_ratios[flap]) > 0.01  # the aerodynamic flap damping is there
    np.testing.assert_allclose(about.damping_ratios[flap], undeformed.damping_ratios[flap],
                               rtol=5e-3)
    # the stretched blade's sections sit further out: more damping on the first two flap modes
    # (the third's 8-element discretisation error is larger than the extension's share)
    assert np.all(about.damping_ratios[flap[:2]] > undeformed.damping_ratios[flap[:2]])
    torsion = about.labels.index("1. Tors")
    assert about.damping_ratios[torsion] == pytest.approx(undeformed.damping_ratios[torsion],
                                                          rel=2e-2)
    # the lag modes: no lift, no drag, so no aerodynamic damping
    lag = [k for k, label in enumerate(about.labels) if label.endswith("Lag")]
    np.testing.assert_allclose(about.damping_ratios[lag], 0.0, atol=1e-6)
    # the wake states: the same lift deficiency on the same flap modes
    about = symblade.aeroelastic_solve(blade, aerodynamics, HOVER_HZ, n_elements=N_HOVER,
                                       n_modes=4, steady_state=state)
    undeformed = symblade.aeroelastic_solve(blade, aerodynamics, HOVER_HZ, n_elements=N_HOVER,
                                            n_modes=4)
    for label in ("1. Flap", "2. Flap"):
        k, j = about.labels.index(label), undeformed.labels.index(label)
        assert about.damping_ratios[k] == pytest.approx(undeformed.damping_ratios[j], rel=5e-3)
        assert about.natural_frequencies_hz[k] == pytest.approx(
            undeformed.natural_frequencies_hz[j], rel=2e-3)


def _axially_stiff(blade, factor=1e3):
    return dataclasses.replace(blade, section=dataclasses.replace(
        blade.section, EA=factor * blade.section.EA))


@pytest.mark.parametrize("unsteady", ["quasi-steady", "finite-state"])
def test_zero_load_limit_without_the_extension_agrees_with_the_mesh(unsteady):
    blade = _axially_stiff(symblade.princeton_blade("I"))
    aerodynamics = symblade.Aerodynamics.thin_airfoil(0.2, (0.05, 0.0))
    differences = []
    for n_elements in (8, 32):
        state = symblade.rotor_steady_state(blade, aerodynamics, HOVER_HZ, n_blades=4,
                                            n_elements=n_elements, tip_loss=False)
        assert abs(state.tip_displacement[0]) < 2e-5  # the extension is gone
        about = symblade.aeroelastic_solve(blade, aerodynamics, HOVER_HZ,
                                           n_elements=n_elements, n_modes=3, unsteady=unsteady,
                                           steady_state=state)
        undeformed = symblade.aeroelastic_solve(blade, aerodynamics, HOVER_HZ,
                                                n_elements=n_elements, n_modes=3,
                                                unsteady=unsteady)
        k, j = about.labels.index("1. Flap"), undeformed.labels.index("1. Flap")
        differences.append(abs(about.damping_ratios[k] / undeformed.damping_ratios[j] - 1.0))
    assert differences[1] < 1e-5
    assert differences[1] < differences[0] / 10.0  # converging with the mesh


def test_bad_input_about_a_state(unloaded_hover):
    blade, aerodynamics, state = unloaded_hover
    with pytest.raises(symblade.InputError, match="n_elements=16"):
        symblade.aeroelastic_solve(blade, aerodynamics, HOVER_HZ, n_elements=16,
                                   steady_state=state)
    with pytest.raises(symblade.InputError, match="rotor speed"):
        symblade.aeroelastic_solve(blade, aerodynamics, 2 * HOVER_HZ, n_elements=N_HOVER,
                                   steady_state=state)
    with pytest.raises(symblade.InputError, match="flow_speed"):
        symblade.aeroelastic_solve(blade, aerodynamics, HOVER_HZ, flow_speed=5.0,
                                   n_elements=N_HOVER, steady_state=state)
    with pytest.raises(symblade.InputError, match="air_density"):
        symblade.aeroelastic_solve(blade, aerodynamics, HOVER_HZ, air_density=1.0,
                                   n_elements=N_HOVER, steady_state=state)
    other = symblade.Aerodynamics.thin_airfoil(0.2, (0.05, 0.0))
    with pytest.raises(symblade.InputError, match="aerodynamics"):
        symblade.aeroelastic_solve(blade, other, HOVER_HZ, n_elements=N_HOVER,
                                   steady_state=state)
    with pytest.raises(symblade.InputError, match="RotorSteadyState"):
        symblade.aeroelastic_solve(blade, aerodynamics, HOVER_HZ, n_elements=N_HOVER,
                                   steady_state=state.equilibrium)


# --- a rigid blade on a soft flap spring in hover, about its coned steady state ---------------
# The statics take clamped roots only, so the hinge is a soft first element (length eps, flap
# stiffness k eps: a spring k) and the rest of the blade rigid.  A rigid blade hinged at
# e = eps / 2 (the spring's middle) with the spring k: I beta'' + c beta' + (k + K_cf) beta = 0,
# I = m (R - e)^3 / 3, the aerodynamic damping moment of the flap rate (angle of attack
# -(r - e) beta' / (Omega r) at radius r, lift 1/2 rho c a (Omega r)^2 times it, arm r - e)
# c = 1/2 rho c a Omega int_e^R r (r - e)^2 dr, with the apparent mass I + pi rho b^2 (R - e)^3
# / 3.  The decay rate -Re(lambda) = c / (2 I) does not depend on the spring: with e = 0 it is
# gamma Omega / 16 (gamma = rho a c R^4 / I the Lock number), the central hinge's gamma / 16
# damping ratio at omega_n = Omega.  The coning (here 0.45 deg) changes it by its square, the
# inflow angle phi and the angle of attack alpha of the pitched blade by about phi alpha
# (the lift's change with the normal velocity is -U_T (1 - phi alpha - phi^2 / 2) in units of
# 1/2 rho c a): 0.3 % here, 1.6 % at twice the pitch.

RADIUS, CHORD, MASS, ROTOR_HZ, AIR, N_SPRING = 5.0, 0.2, 10.0, 2.0, 1.225, 16


def _section(flap_stiffness):
    return symblade.Section(mass_per_length=MASS, EA=1e10, EI_flap=flap_stiffness, EI_lag=1e8,
                            GJ=1e8, mass_inertia_flap=1e-6, mass_inertia_lag=1e-6)


@pytest.fixture(scope="module")
def spring_hinged_state():
    eps, omega = RADIUS / N_SPRING, 2.0 * math.pi * ROTOR_HZ
    spring = 0.2 * MASS * RADIUS**3 / 3.0 * omega**2  # a fifth of the centrifugal stiffness
    soft, rigid = _section(spring * eps), _section(1e8)
    table = symblade.SectionTable(stations=(0.0, eps, 1.02 * eps, RADIUS),
                                  sections=(soft, soft, rigid, rigid))
    blade = symblade.Blade(length=RADIUS, section=table)
    aerodynamics = symblade.Aerodynamics.thin_airfoil(CHORD, (CHORD / 4, 0.0))
    state = symblade.rotor_steady_state(blade, aerodynamics, ROTOR_HZ, pitch_deg=-4.0,
                                        air_density=AIR, n_elements=N_SPRING, n_blades=3,
                                        tip_loss=False)
    return state, aerodynamics, eps / 2.0


@pytest.mark.parametrize("apparent_mass", [False, True])
def test_hinged_rigid_blade_about_its_coned_state_decays_at_the_lock_rate(spring_hinged_state,
                                                                          apparent_mass):
    state, aerodynamics, e = spring_hinged_state
    cone = math.degrees(math.atan2(state.tip_displacement[2], RADIUS - e))
    assert 0.3 < cone < 2.0
    omega = 2.0 * math.pi * ROTOR_HZ
    inertia = MASS * (RADIUS - e) ** 3 / 3.0
    apparent = math.pi * AIR * (CHORD / 2) ** 2 * (RADIUS - e) ** 3 / 3.0 if apparent_mass \
        else 0.0
    damping = 0.5 * AIR * CHORD * 2.0 * math.pi * omega * ((RADIUS - e) ** 4 / 4.0
                                                         + e * (RADIUS - e) ** 3 / 3.0)
    result = symblade.aeroelastic_solve(state.blade, aerodynamics, ROTOR_HZ, air_density=AIR,
                                        n_elements=N_SPRING, n_modes=3, unsteady="quasi-steady",
                                        steady_state=state, apparent_mass=apparent_mass)
    assert result.labels[0] == "1. Flap"
    decay = -result.eigenvalues[0].real
    assert decay == pytest.approx(damping / (2.0 * (inertia + apparent)), rel=1e-2)
    # the central hinge's Lock-number rate, which the offset lowers by about 2 e / R here
    lock = AIR * 2.0 * math.pi * CHORD * RADIUS**4 / (MASS * RADIUS**3 / 3.0)
    if not apparent_mass:
        assert decay == pytest.approx(lock * omega / 16.0, rel=0.05)


# --- one station's linearisation against finite differences of loads written here ------------
# The quasi-steady circulatory loads of one section, written again: the pitch axis B at x, the
# chord frame F = R(c) F_0 (R of the Gibbs parameters c, as the statics write it), moving at x'
# and omega; the air's velocity at the three-quarter-chord point T, (V + w) a + (u_t - Omega r)
# e_t - (x' + omega x r_BT), without its component along the span e_1 = F e_x; the angle of
# attack atan2(W . e_zeta, -W . e_eta); lift and drag 1/2 rho c |W|^2 (c_l L + c_d D) at A (D =
# W / |W|, L = D x e_1), the moment 1/2 rho c^2 |W|^2 c_m e_1 about A, moved to B.  Its central
# differences in x, c, x' and c' (omega = (dR/dc_k R^T)^vee c'_k) are the derivatives the
# solve assembles; the follower part, the steady load turned with the section at fixed angle of
# attack and speed, is the follower model's (aeroelastic_modes.follower_loads).

def _gibbs(c):
    skew = np.array([[0, -c[2], c[1]], [c[2], 0, -c[0]], [-c[1], c[0], 0]])
    return np.eye(3) + 4.0 / (4.0 + c @ c) * (skew + 0.5 * skew @ skew)


def _station_loads(inflow, node, x, c, velocity, rates, frozen=None):
    sections = inflow.sections
    chord = sections.chord[node]
    frame = _gibbs(c) @ inflow.chord_frames[node]
    e1, e_eta, e_zeta = frame[:, 0], frame[:, 1], frame[:, 2]
    eta_A, zeta_A = sections.aerodynamic_center[node]
    arm_A = eta_A * e_eta + zeta_A * e_zeta
    arm_T = arm_A - 0.5 * chord * e_eta
    step = 1e-7
    omega = sum(rates[k] * _axial((_gibbs(c + step * np.eye(3)[k]) - _gibbs(c - step * np.eye(3)[k]))
                                  / (2 * step) @ _gibbs(c).T) for k in range(3))
    a = inflow.rotor_axis
    point = inflow.hub + x + arm_T
    perpendicular = point - (point @ a) * a
    radius = np.linalg.norm(perpendicular)
    tangential = np.cross(a, perpendicular / radius)
    W = (inflow.wind_speed + inflow.axial_induced[node]) * a \
        + (inflow.tangential_induced[node] - inflow.rotor_speed * radius) * tangential \
        - (velocity + np.cross(omega, arm_T))
    W = W - (W @ e1) * e1
    speed = np.linalg.norm(W)
    alpha = math.atan2(W @ e_zeta, -(W @ e_eta))
    if frozen is not None:  # the steady loads turned with the section
        alpha, speed, W_steady = frozen
        W = speed * (W_steady[0] * e_eta + W_steady[1] * e_zeta)
    cl, cd, cm = (float(np.real(v[node])) for v in sections.coefficients(
        np.full(sections.chord.size, alpha)))
    drag = W / speed
    lift = np.cross(drag, e1)
    q = 0.5 * inflow.density * speed**2 * chord
    force = q * (cl * lift + cd * drag)
    return force, q * chord * cm * e1 + np.cross(arm_A, force), (alpha, speed,
                                                                (W @ e_eta / speed,
                                                                 W @ e_zeta / speed))


def _axial(skew):
    return np.array([skew[2, 1], skew[0, 2], skew[1, 0]])


@pytest.fixture(scope="module")
def loaded_hover():
    blade = symblade.princeton_blade("I")
    aerodynamics = symblade.Aerodynamics.thin_airfoil(0.2, (0.05, 0.0), moment=-0.02)
    state = symblade.rotor_steady_state(blade, aerodynamics, HOVER_HZ, pitch_deg=-8.0,
                                        n_blades=4, n_elements=N_HOVER)
    return state


def test_one_station_linearisation_against_finite_differences(loaded_hover):
    state = loaded_hover
    nodes = equilibrium_nodes(state.equilibrium)
    inflow = aeroelastic_modes.held_inflow(state, state.stations.span.to_numpy())
    jacobians = aeroelastic_modes.motion_jacobians(inflow, nodes, apparent_mass=False)
    node = 9  # a loaded node mid-span of the 17
    assert state.bem.axial_induced[node] != 0.0 and abs(state.bem.lift[node]) > 10.0
    x0, c0, zero = nodes[node, :3], nodes[node, 3:], np.zeros(3)
    force0, moment0, steady = _station_loads(inflow, node, x0, c0, zero, zero)
    np.testing.assert_allclose(force0, jacobians["state"].force[node], rtol=1e-10, atol=1e-9)

    def difference(function, h):
        columns = []
        for k in range(6):
            plus, minus = function(h * np.eye(6)[k]), function(-h * np.eye(6)[k])
            columns.append(np.concatenate([plus[0] - minus[0], plus[1] - minus[1]]) / (2 * h))
        return np.array(columns).T

    def by_values(delta, frozen=None):
        return _station_loads(inflow, node, x0 + delta[:3], c0 + delta[3:], zero, zero, frozen)

    def by_rates(delta):
        return _station_loads(inflow, node, x0, c0, delta[:3], delta[3:])

    for role, function, h in (("stiffness", by_values, 1e-6), ("damping", by_rates, 1e-4)):
        expected = difference(function, h)
        force, moment = jacobians[role]
        got = np.vstack([force[node], moment[node]])
        assert np.abs(got - expected).max() < 1e-5 * np.abs(expected).max(), role
    # the split: the follower model's jacobian is the part at frozen angle of attack and speed
    total = difference(by_values, 1e-6)
    follower = difference(lambda d: by_values(d, frozen=steady), 1e-6)
    f_load, m_load = load_jacobians(nodes, aeroelastic_modes.follower_loads(
        state.equilibrium.rotation_matrices(), jacobians["state"].force,
        jacobians["state"].moment))
    np.testing.assert_allclose(np.vstack([f_load[node], m_load[node]]), follower,
                               atol=1e-5 * np.abs(follower).max())
    assert np.abs(total - follower).max() > 0.1 * np.abs(follower).max()  # the lift slope's


def test_apparent_mass_of_a_station(loaded_hover):
    """(M2): the acceleration of B normal to the chord meets the air's inertia pi rho b^2 per
    unit span, along the chord normal e_zeta; along the chord none."""
    state = loaded_hover
    nodes = equilibrium_nodes(state.equilibrium)
    inflow = aeroelastic_modes.held_inflow(state, state.stations.span.to_numpy())
    force, _ = aeroelastic_modes.motion_jacobians(inflow, nodes)["mass"]
    node = 9
    frame = gibbs_rotations(nodes[node:node + 1, 3:])[0] @ \
        inflow.chord_frames[node]
    normal = frame[:, 2]
    air = math.pi * inflow.density * (inflow.sections.chord[node] / 2) ** 2
    np.testing.assert_allclose(force[node][:, :3], -air * np.outer(normal, normal),
                               atol=1e-12 * air)


def test_the_report_tracks_branches_through_reordering_and_spare_roots():
    """The DTU report's tracking (symblade.reports.aeroelastic_operating.track): two modes
    that swap order between points, and a spare real root appearing, keep their branches."""
    from symblade.reports.aeroelastic_operating import track

    shapes = np.eye(4, dtype=complex)
    first = (np.array([-1 + 5j, -0.1 + 6j, -3 + 9j]), shapes[:, :3])
    # the second point: the first two modes swapped (by frequency), a real root in front
    second = (np.array([-4.0 + 0j, -0.1 + 5.9j, -1.2 + 6.1j, -3 + 9j]),
              shapes[:, [3, 1, 0, 2]])
    columns = track([first, second], 3)
    np.testing.assert_array_equal(columns[0], [0, 1, 2])
    np.testing.assert_array_equal(columns[1], [2, 1, 3])


def test_the_operating_state_solved_by_the_rational_problem_is_the_dense_solve():
    """The DTU 10 MW blade at 11 m/s about its steady state, 16 elements: the finite-state
    modes of aeroelastic_solve (the rational eigenproblem with the wake eliminated) are the
    structural eigenvalues of the dense eigen-solve of the first-order system with the wake
    states (finite_state_modes(..., dense=True)) and of its Arnoldi process, to 1e-8."""
    import scipy.sparse as sps

    from symblade.analysis import aeroelastic
    from symblade.analysis.modal import _VelocityMatrix
    from symblade.io.hawc2_htc import read_hawc2_htc
    from symblade.io.shipped import data_path
    from symblade.reports.operating import HTC

    axis = read_hawc2_htc(data_path(HTC))
    blade, aerodynamics = axis.blade(), axis.aerodynamics()
    wind, pitch, rpm = next(point for point in axis.operation() if point[0] == 11.0)
    state = symblade.rotor_steady_state(blade, aerodynamics, rpm / 60.0, wind_speed=wind,
                                        pitch_deg=pitch, n_elements=16)
    modes = symblade.aeroelastic_solve(state.blade, aerodynamics, rpm / 60.0, n_elements=16,
                                       n_modes=8, steady_state=state)
    assert modes.method == "rational-finite-state"
    _, mass, velocity, damping, stiffness, wake = aeroelastic.system_about_state(state)
    damping = sps.csr_matrix(_VelocityMatrix(velocity).toarray()) + damping
    for dense in (True, False):
        reference = aeroelastic.finite_state_modes(mass, damping, stiffness, wake, 8,
                                                   dense=dense)[0]
        reference = reference[np.argsort(np.abs(reference), kind="stable")]
        assert np.max(np.abs(np.sort_complex(modes.eigenvalues) /
                             np.sort_complex(reference) - 1.0)) < 1e-8

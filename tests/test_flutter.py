"""symblade.flutter_boundary and symblade.divergence_boundary on analytic systems: the search,
the tracking and the refinement, with the eigen-solve injected (``solver=``): the typical
section of tests/aeroelastic_oracle.py, whose crossings are known independently (closed forms,
the Hurwitz criterion of the characteristic polynomial)."""
import dataclasses
import math
from types import SimpleNamespace

import numpy as np
import pytest

import symblade
from symblade.errors import InputError

import aeroelastic_oracle as oracle

# Hodges and Pierce's section (Introduction to Structural Dynamics and Aeroelasticity, sect. 5.5)
CASE = dict(mu=20.0, a=-0.2, x_theta=0.1, r_squared=0.24, sigma=0.4)
# a divergence-prone variant: the elastic axis far aft of the aerodynamic centre
AFT = dict(mu=20.0, a=0.4, x_theta=-0.1, r_squared=0.24, sigma=0.4)
RADIUS = 2.0  # the rotor-sweep system: flow speed 2 pi RADIUS n


def section_solver(model, aerodynamics, rotor_speed_hz=0.0, flow_speed=0.0, air_density=1.0):
    """The contract of symblade.aeroelastic_solve for a strip model: ``aerodynamics`` names
    the oracle's model; at rotor speed n the section sees 2 pi RADIUS n besides the flow."""
    speed = flow_speed + 2 * math.pi * RADIUS * rotor_speed_hz
    values, shapes = model.structural_modes(air_density, speed, aerodynamics)
    return SimpleNamespace(eigenvalues=values, mode_shapes=shapes,
                           labels=[f"{k + 1}. mode" for k in range(len(values))])


@pytest.fixture(scope="module")
def section():
    return oracle.typical_section(**CASE)


def test_steady_flutter_and_divergence_match_the_closed_forms():
    """Steady aerodynamics: the frequencies merge at the closed-form speed (B^2 = 4 A C) and the
    torsion stiffness vanishes at q_D = k_theta / (2 b a0 e)."""
    model = oracle.typical_section(**AFT)
    flutter, divergence = oracle.steady_closed_form(**AFT)
    speeds = np.linspace(0.05, 1.2 * max(flutter, divergence) if math.isfinite(flutter)
                         else 1.2 * divergence, 40)
    found = symblade.divergence_boundary(model, "steady", speeds, air_density=1.0,
                                         solver=section_solver)
    assert found.found and found.frequency_hz == 0.0
    assert found.speed == pytest.approx(divergence, rel=2e-4)
    assert found.label == "1. mode" or found.label == "2. mode"
    model = oracle.typical_section(**CASE)
    flutter, divergence = oracle.steady_closed_form(**CASE)
    assert flutter < divergence
    speeds = np.linspace(0.05, 1.1 * flutter, 30)
    found = symblade.flutter_boundary(model, "steady", speeds, air_density=1.0,
                                      solver=section_solver)
    assert found.found
    assert found.speed == pytest.approx(flutter, rel=2e-4)


def test_quasi_steady_flutter_matches_the_hurwitz_criterion(section):
    speeds = np.linspace(0.05, 1.5, 25)
    expected = oracle.quasi_steady_hurwitz_flutter(section, 1.0, np.linspace(0.05, 1.5, 200))
    found = symblade.flutter_boundary(section, "quasi-steady", speeds, air_density=1.0,
                                      solver=section_solver, tolerance=1e-7)
    assert found.found
    assert found.speed == pytest.approx(expected, abs=2e-7)
    # the tracked branch's damping changes sign across the boundary, the table marks it
    branch = found.branch
    assert found.damping_ratios[0, branch] > 0
    assert found.unstable[-1, branch] and not found.unstable[0, branch]
    assert found.unstable.shape == found.eigenvalues.shape == (len(speeds), 2)
    assert found.frequency_hz > 0


def test_jones_states_flutter_matches_an_independent_scan(section):
    """Wagner's function in Jones' approximation: the oracle's own scan (Brent on the largest
    real part) and the search agree; both near Theodorsen's k-method answer."""
    speeds = np.linspace(0.2, 3.0, 15)
    expected, omega = oracle.first_crossing(section, 1.0, np.linspace(0.2, 3.0, 57), "jones")
    found = symblade.flutter_boundary(section, "jones", speeds, air_density=1.0,
                                      solver=section_solver)
    assert found.speed == pytest.approx(expected, rel=1e-4)
    assert 2 * math.pi * found.frequency_hz == pytest.approx(omega, rel=1e-3)
    theodorsen_speed, _, _ = section.k_method_flutter(1.0)
    assert found.speed == pytest.approx(theodorsen_speed, rel=0.02)


def test_no_crossing_in_the_range_is_not_a_clipped_number(section):
    found = symblade.flutter_boundary(section, "jones", np.linspace(0.2, 1.5, 6),
                                      air_density=1.0, solver=section_solver)
    assert not found.found and found.speed is None and found.frequency_hz is None
    assert "stays damped" in found.reason
    above = symblade.flutter_boundary(section, "jones", np.linspace(2.5, 3.0, 3),
                                      air_density=1.0, solver=section_solver)
    assert not above.found and "already unstable" in above.reason
    # the unstable points are in the table, marked
    assert above.unstable.any()
    none = symblade.divergence_boundary(section, "jones", np.linspace(0.2, 1.5, 4),
                                        air_density=1.0, solver=section_solver)
    assert not none.found and "no frequency reaches zero" in none.reason
    model = oracle.typical_section(**AFT)
    _, divergence = oracle.steady_closed_form(**AFT)
    past = symblade.divergence_boundary(model, "steady", [1.1 * divergence, 1.2 * divergence],
                                        air_density=1.0, solver=section_solver)
    assert not past.found and "already diverged" in past.reason and past.speed is None


def test_a_crossing_in_the_last_interval_and_at_the_end(section):
    expected = oracle.quasi_steady_hurwitz_flutter(section, 1.0, np.linspace(0.05, 1.5, 200))
    speeds = np.array([0.1, 0.5, expected - 0.2, expected + 1e-3])
    found = symblade.flutter_boundary(section, "quasi-steady", speeds, air_density=1.0,
                                      solver=section_solver, tolerance=1e-8)
    assert found.found and found.speed == pytest.approx(expected, abs=1e-7)
    assert speeds[-2] < found.speed <= speeds[-1]


def test_rotor_speed_sweep(section):
    expected = oracle.quasi_steady_hurwitz_flutter(section, 1.0, np.linspace(0.05, 1.5, 200))
    found = symblade.flutter_boundary(section, "quasi-steady", rotor_speeds_hz=np.linspace(
        0.01, 0.15, 15), air_density=1.0, solver=section_solver, tolerance=1e-9)
    assert found.found and found.swept == "rotor_speed_hz" and found.speed == 0.0
    assert found.rotor_speed_hz == pytest.approx(expected / (2 * math.pi * RADIUS), abs=1e-8)


def test_table_csv_and_figure(section, tmp_path):
    found = symblade.flutter_boundary(section, "quasi-steady", np.linspace(0.05, 1.5, 8),
                                      air_density=1.0, solver=section_solver)
    path = tmp_path / "sweep.csv"
    found.to_csv(path)
    rows = path.read_text().splitlines()
    assert rows[0].startswith("flow_speed_m_per_s,branch,frequency_hz")
    assert len(rows) == 1 + 8 * 2
    assert any(row.endswith("True") for row in rows[1:])
    import matplotlib

    matplotlib.use("Agg")
    figure = found.plot(title="typical section")
    assert len(figure.axes) == 2


def with_an_extra_mode(mode):
    """section_solver with one more mode: ``mode(flow_speed)`` gives its eigenvalue [1/s] and
    which of two coordinates of its own is its shape (a rotor's lightly damped lag mode beside
    the section, or a mode entering the solved ones in another's place), labelled "extra"."""
    def solve(*args, flow_speed=0.0, **kwargs):
        result = section_solver(*args, flow_speed=flow_speed, **kwargs)
        eigenvalue, coordinate = mode(flow_speed)
        n = result.mode_shapes.shape[1]
        shapes = np.zeros((len(result.eigenvalues) + 1, n + 2), dtype=complex)
        shapes[:-1, :n] = result.mode_shapes
        shapes[-1, n + coordinate] = 1.0
        return SimpleNamespace(eigenvalues=np.append(result.eigenvalues, eigenvalue),
                               mode_shapes=shapes, labels=result.labels + ["extra"])
    return solve


def test_a_neutral_mode_beside_the_flutter_leaves_the_crossing_and_its_frequency(section):
    """A mode barely damped at every speed (zeta 1e-8, as a rotor's lag modes in hover) keeps
    the largest damping margin below the crossing: the search finds the same crossing, and the
    frequency and branch reported are those of the mode that goes unstable, not the neutral
    one's."""
    speeds = np.linspace(0.05, 1.5, 25)
    alone = symblade.flutter_boundary(section, "quasi-steady", speeds, air_density=1.0,
                                      solver=section_solver, tolerance=1e-3)
    neutral = 5.0 * (-1e-8 + 1j)
    beside = symblade.flutter_boundary(section, "quasi-steady", speeds, air_density=1.0,
                                       solver=with_an_extra_mode(lambda speed: (neutral, 0)),
                                       tolerance=1e-3)
    assert beside.found and beside.speed == pytest.approx(alone.speed, abs=2e-3)
    assert beside.label == alone.label != "extra"
    assert beside.frequency_hz == pytest.approx(alone.frequency_hz, rel=1e-3)
    assert abs(beside.frequency_hz - abs(neutral) / (2 * math.pi)) > 0.1 * beside.frequency_hz
    assert beside.reason == ""
    # the same mode slightly unstable throughout: the crossing stays, its reason names the mode
    growing = symblade.flutter_boundary(section, "quasi-steady", speeds, air_density=1.0,
                                        solver=with_an_extra_mode(lambda speed: (5.0 * (1e-6 + 1j),
                                                                                 0)),
                                        tolerance=1e-3)
    assert growing.found and growing.speed == pytest.approx(alone.speed, abs=2e-3)
    assert growing.label == alone.label
    assert growing.reason == ("already unstable at the first value, 0.05 m/s: extra (zeta "
                              "-1e-06); the crossing found is the first of a mode damped below it")


def test_divergence_names_the_branch_that_collapses_not_the_lowest_frequency():
    """A neutral mode below the divergent one in frequency: the branch named is the one whose
    frequency collapses (real eigenvalues past the crossing, one of them through zero; the
    tracking may give the branch either)."""
    model = oracle.typical_section(**AFT)
    _, divergence = oracle.steady_closed_form(**AFT)
    speeds = np.array([0.5, 0.8, 1.1, 1.4]) * divergence
    neutral = 1e-3 * (-1e-5 + 1j)
    found = symblade.divergence_boundary(model, "steady", speeds, air_density=1.0,
                                         solver=with_an_extra_mode(lambda speed: (neutral, 0)))
    assert found.found and found.speed == pytest.approx(divergence, rel=2e-4)
    k = np.searchsorted(speeds, found.speed)
    collapsed = [j for j, value in enumerate(found.eigenvalues[k])
                 if abs(value.imag) <= 1e-9 * abs(value)]
    assert found.label != "extra" and collapsed == [found.branch]


def test_a_mode_that_takes_a_lost_branchs_place_is_no_crossing(section):
    """Above 0.5 m/s the last of the solved modes is another one (as a lag mode entering the
    n_modes of smallest |lambda| on a rotor): of a shape of its own and slightly unstable.  The
    branch of the mode it replaces is lost there (NaN), not followed onto it, so no crossing is
    read from one mode's damping to the other's."""
    def swapping(speed):
        return (3.0 * (1e-4 + 1j), 1) if speed >= 0.5 else (3.0 * (-3e-3 + 1j), 0)

    found = symblade.flutter_boundary(section, "quasi-steady", np.linspace(0.05, 0.9, 10),
                                      air_density=1.0, solver=with_an_extra_mode(swapping))
    assert not found.found and "stays damped" not in found.reason
    assert "modes are unstable at 0.522222, 0.616667, 0.711111, 0.805556, 0.9 m/s, but none " \
           "continues a damped mode" in found.reason
    assert "between 0.427778 and 0.522222 m/s a mode outside the tracked branches is unstable " \
           "above; refined, it continues no damped mode" in found.reason
    column = found.labels.index("extra")
    lost = np.isnan(found.eigenvalues[:, column])
    assert np.array_equal(lost, found.parameter >= 0.5)
    assert np.all(np.isnan(found.mac[found.parameter[1:] >= 0.5, column]))


def test_a_branch_the_coarse_step_loses_is_found_crossing_in_between(section):
    """A mode whose shape turns by 80 deg between the sweep's two speeds (MAC 0.03: the step
    loses its branch) while its damping passes through zero at 0.6 m/s: the crossing is found
    and refined there (where its shape is followed), not reported as "stays damped"; with
    twelve speeds the same crossing is found on the branch followed."""
    def turning(*args, flow_speed=0.0, **kwargs):
        result = section_solver(*args, flow_speed=flow_speed, **kwargs)
        angle = 0.5 * math.pi * flow_speed / 0.9
        n = result.mode_shapes.shape[1]
        shapes = np.zeros((len(result.eigenvalues) + 1, n + 2), dtype=complex)
        shapes[:-1, :n] = result.mode_shapes
        shapes[-1, n:] = math.cos(angle), math.sin(angle)
        eigenvalue = 3.0 * (0.01 * (flow_speed - 0.6) + 1j)
        return SimpleNamespace(eigenvalues=np.append(result.eigenvalues, eigenvalue),
                               mode_shapes=shapes, labels=result.labels + ["turning"])

    coarse = symblade.flutter_boundary(section, "quasi-steady", [0.05, 0.9], air_density=1.0,
                                       solver=turning, tolerance=1e-6)
    assert np.isnan(coarse.eigenvalues[1, coarse.labels.index("turning")])  # lost
    assert coarse.found and coarse.speed == pytest.approx(0.6, abs=1e-6)
    # (at the crossing its shape is again within LOST_MAC of the one at 0.05 m/s: its branch)
    assert coarse.label == "turning" and coarse.branch == coarse.labels.index("turning")
    finer = symblade.flutter_boundary(section, "quasi-steady", np.linspace(0.05, 0.9, 12),
                                      air_density=1.0, solver=turning, tolerance=1e-6)
    assert finer.speed == pytest.approx(0.6, abs=1e-6)
    assert finer.label == "turning" and finer.branch == finer.labels.index("turning")


def test_the_branch_that_crosses_is_refined_beside_one_that_turns_stable():
    """Two modes whose shapes turn by 45 deg over one step: A unstable at the first speed and
    damped at the second, B the other way, its damping through zero at 1.94286 m/s.  The
    refinement follows the tracked branches (a separate assignment of the unstable mode took A
    to B's mode, and reported the range's end on A)."""
    def solver(*args, flow_speed=0.0, **kwargs):
        p = flow_speed - 1.0
        turn = math.pi / 4 * p
        a = [math.cos(turn), 0.0, math.sin(turn)]
        b = [math.sin(turn), math.cos(turn), 0.0]
        values = [3 * (1e-3 + 1j) + p * (3.6 * (-1e-2 + 1j) - 3 * (1e-3 + 1j)),
                  5 * (-1e-2 + 1j) + p * (3.03 * (1e-3 + 1j) - 5 * (-1e-2 + 1j))]
        return SimpleNamespace(eigenvalues=np.array(values),
                               mode_shapes=np.array([a, b], dtype=complex), labels=["A", "B"])

    found = symblade.flutter_boundary(None, None, [1.0, 2.0], air_density=1.0, solver=solver,
                                      tolerance=1e-6)
    crossing = 1.0 + 0.05 / (0.05 + 3.03e-3)  # B's real part through zero
    assert found.found and found.speed == pytest.approx(crossing, abs=1e-6)
    assert (found.label, found.branch) == ("B", 1)


def test_a_mode_entering_unstable_near_another_is_no_crossing(section):
    """Above 0.5 m/s a slightly unstable mode takes a lost mode's place, sharing MAC 0.2 with
    the section's first mode and 2 % above its frequency: across the refined bracket it
    continues no damped mode (MAC 0.9 at least), so the crossing found is the section's."""
    def solver(model, aerodynamics, flow_speed=0.0, **kwargs):
        values, shapes = model.structural_modes(1.0, flow_speed, aerodynamics)
        n = shapes.shape[1]
        out = np.zeros((len(values) + 1, n + 2), dtype=complex)
        out[:-1, :n] = shapes
        first = int(np.argmin(np.abs(values)))
        if flow_speed >= 0.5:
            out[-1, :n] = math.sqrt(0.2) * shapes[first] / np.linalg.norm(shapes[first])
            out[-1, n + 1] = math.sqrt(0.8)
            extra = complex(1e-4 * abs(values[first]), 1.02 * abs(values[first].imag))
        else:
            out[-1, n] = 1.0
            extra = 3.0 * (-3e-3 + 1j)
        return SimpleNamespace(eigenvalues=np.append(values, extra), mode_shapes=out,
                               labels=[f"{k + 1}. mode" for k in range(len(values))] + ["extra"])

    speeds = np.linspace(0.05, 1.5, 25)
    alone = symblade.flutter_boundary(section, "quasi-steady", speeds, air_density=1.0,
                                      solver=section_solver, tolerance=1e-4)
    found = symblade.flutter_boundary(section, "quasi-steady", speeds, air_density=1.0,
                                      solver=solver, tolerance=1e-4)
    assert found.found and found.speed == pytest.approx(alone.speed, abs=1e-4)
    assert found.label == alone.label
    assert found.reason.startswith("between 0.472917 and 0.533333 m/s a mode outside the "
                                   "tracked branches is unstable above")


def test_a_rotor_mode_lost_between_two_speeds_is_found_crossing():
    """Blade I with its centre of gravity 5 cm behind the pitch axis, A 5 cm ahead, in hover:
    a flap mode goes unstable at 7.852 Hz, its shape changing too much between 4 and 8 Hz for
    the branch to be followed; the sweep [4, 8] finds the crossing that finer sweeps find
    (it had said every branch stays damped)."""
    blade = symblade.princeton_blade("I")
    blade = dataclasses.replace(blade, section=dataclasses.replace(
        blade.section, center_of_gravity=(-0.05, 0.0)))
    aerodynamics = symblade.Aerodynamics.thin_airfoil(0.2, (0.05, 0.0), drag=0.01)
    found = symblade.flutter_boundary(blade, aerodynamics, rotor_speeds_hz=[4.0, 8.0],
                                      n_elements=16, n_modes=8)
    assert found.found and found.rotor_speed_hz == pytest.approx(7.8521, abs=1e-3)
    assert found.frequency_hz == pytest.approx(14.531, abs=1e-2)
    # named by its own label at the crossing, marked: no tracked branch leads to it
    assert (found.branch, found.label) == (None, "1. Flap (its label there; no tracked branch)")


def test_a_refinement_solve_that_fails_is_repeated_then_named(section):
    """A refinement solve that does not converge (as one at a singular stiffness) is repeated
    halfway to the bracket's middle; one that fails there too ends the search with the bracket
    reached and the tolerance to ask for."""
    expected = oracle.quasi_steady_hurwitz_flutter(section, 1.0, np.linspace(0.05, 1.5, 200))
    speeds = np.linspace(0.05, 1.5, 25)
    failed = []

    def failing_near(width, always):
        def solve(*args, flow_speed=0.0, **kwargs):
            if abs(flow_speed - expected) < width and flow_speed not in speeds:
                failed.append(flow_speed)
                if always or len(failed) == 1:
                    raise symblade.NotConverged("the test's solve fails here")
            return section_solver(*args, flow_speed=flow_speed, **kwargs)
        return solve

    found = symblade.flutter_boundary(section, "quasi-steady", speeds, air_density=1.0,
                                      solver=failing_near(1e-2, False), tolerance=1e-7)
    assert found.found and found.speed == pytest.approx(expected, abs=2e-7)
    assert len(failed) > 1
    failed.clear()
    with pytest.raises(symblade.NotConverged, match=r"inside the bracket \[.*ask for a tolerance"):
        symblade.flutter_boundary(section, "quasi-steady", speeds, air_density=1.0,
                                  solver=failing_near(0.1, True), tolerance=1e-7)
    assert len(failed) == 2


@pytest.mark.parametrize("arguments, message", [
    (dict(speeds=[1.0]), "at least two"),
    (dict(speeds=[2.0, 1.0]), "strictly increasing"),
    (dict(speeds=[-1.0, 1.0]), "must not be negative"),
    (dict(speeds=[0.0, float("nan")]), "finite"),
    (dict(speeds=None), "neither"),
    (dict(speeds=[0.0, 1.0], rotor_speeds_hz=[0.0, 1.0]), "both"),
    (dict(speeds=[0.0, 1.0], air_density=0.0), "air_density"),
    (dict(speeds=[0.0, 1.0], tolerance=-1.0), "tolerance"),
])
def test_bad_arguments_name_the_field(section, arguments, message):
    with pytest.raises(InputError, match=message):
        symblade.flutter_boundary(section, "quasi-steady", solver=section_solver, **arguments)


# ---------------------------------------------------------------------------------------------
# The oracles themselves: what they reproduce


def test_oracle_typical_section_reproduces_the_textbook_flutter(section):
    """Hodges and Pierce's section (mu 20, a -1/5, x_theta 1/10, r^2 6/25, sigma 2/5): the
    flutter speed U/(b omega_theta) of Theodorsen's theory is about 2.2 (their sect. 5.5), the
    steady-theory one 1.84 (their sect. 5.3) and the divergence speed
    U_D = b omega_theta sqrt(mu r^2 / (2 (a + 1/2))) = 2.83 b omega_theta."""
    speed, omega, k = section.k_method_flutter(1.0)
    assert 2.1 < speed < 2.25 and 0.6 < omega < 0.7
    assert k == pytest.approx(omega / speed)
    steady, divergence = oracle.steady_closed_form(**CASE)
    # q_D = k_theta / (2 b a0 e) with k_theta = mu pi rho b^4 r^2 omega^2, e = b (a + 1/2)
    assert divergence == pytest.approx(math.sqrt(CASE["mu"] * CASE["r_squared"] /
                                                 (2 * (CASE["a"] + 0.5))), rel=1e-12)
    assert 1.8 < steady < 1.9
    jones, jones_omega = oracle.first_crossing(section, 1.0, np.linspace(1.0, 3.0, 21), "jones")
    assert jones == pytest.approx(speed, rel=0.01)
    assert jones_omega == pytest.approx(omega, rel=0.01)


def test_oracle_goland_modes_and_inertia_readings():
    """The assumed-modes Goland wing: the uncoupled first bending and torsion frequencies in
    closed form (1.8751^2 sqrt(EI / m L^4), pi / 2 sqrt(GJ / I L^2)) with the coupling switched
    off; the coupled flutter speed converged in the number of modes; the three readings of the
    8.64 kg m ordered as the inertia about the elastic axis grows."""
    wing = oracle.GOLAND
    uncoupled = dict(wing, gravity_chord=wing["elastic_axis_chord"])
    model = oracle.goland_model(wing["inertia"], 3, 3, wing=uncoupled)
    omegas = np.sort(np.sqrt(np.linalg.eigvals(np.linalg.solve(model.mass, model.stiffness)).real))
    length = wing["span"]
    bending = 1.8751041 ** 2 * math.sqrt(wing["bending_stiffness"] / (wing["mass"] * length ** 4))
    torsion = math.pi / 2 * math.sqrt(wing["torsion_stiffness"] / (wing["inertia"] * length ** 2))
    assert omegas[0] == pytest.approx(bending, rel=1e-6)
    assert omegas[1] == pytest.approx(torsion, rel=1e-6)
    speeds = [oracle.goland_model(wing["inertia"], n, n).k_method_flutter(1.02)[0]
              for n in (2, 4)]
    assert speeds[1] == pytest.approx(speeds[0], rel=1e-4)
    inertias = [oracle.goland_inertia_about_axis(r) for r in oracle.INERTIA_READINGS]
    assert inertias[0] == wing["inertia"] < inertias[2] < inertias[1]
    assert inertias[1] == pytest.approx(8.64 + 35.71 * (0.1 * 1.8288) ** 2)


def jones_deficiency(k):
    """Jones' C(k): 1 - sum A_i i k / (i k + b_i)."""
    return 1 - sum(a * 1j * k / (1j * k + b) for a, b in zip(oracle.JONES_A, oracle.JONES_B))


@pytest.mark.parametrize("model, deficiency", [("quasi-steady", lambda k: 1.0),
                                               ("jones", jones_deficiency)])
def test_oracle_state_space_matches_its_harmonic_form(section, model, deficiency):
    """The same aerodynamics twice: the state-space eigenproblem in time (lag states) and the
    k-method with the lift deficiency C(k) of that model in frequency give one flutter point."""
    harmonic, omega, _ = section.k_method_flutter(1.0, deficiency=deficiency)
    speed, state_omega = oracle.first_crossing(section, 1.0, np.linspace(0.1, 3.0, 30), model)
    # (the scan stops at a damping ratio of -1e-9, a neutral band for rounding)
    assert speed == pytest.approx(harmonic, rel=1e-6)
    assert state_omega == pytest.approx(omega, rel=1e-6)


def test_tracking_follows_the_branches_whatever_the_solver_order(section):
    """The branches are matched by shape and eigenvalue, not by position: a solver returning
    its modes in reversed order at every other speed gives the same table and boundary."""
    calls = []

    def shuffled(model, aerodynamics, **arguments):
        result = section_solver(model, aerodynamics, **arguments)
        calls.append(None)
        if len(calls) % 2 == 0:
            result.eigenvalues, result.mode_shapes = result.eigenvalues[::-1], result.mode_shapes[::-1]
        return result

    speeds = np.linspace(0.2, 3.0, 15)
    plain = symblade.flutter_boundary(section, "jones", speeds, air_density=1.0,
                                      solver=section_solver)
    mixed = symblade.flutter_boundary(section, "jones", speeds, air_density=1.0, solver=shuffled)
    np.testing.assert_allclose(mixed.eigenvalues, plain.eigenvalues, rtol=1e-12)
    assert mixed.speed == pytest.approx(plain.speed, rel=1e-9)
    assert mixed.label == plain.label
    np.testing.assert_allclose(mixed.mac, plain.mac, rtol=1e-9)


def test_paper_stability_report_plumbing():
    """symblade.reports.paper_stability with the eigen-solve replaced by a typical section with
    Jones' states (A 0.3 b ahead of the elastic axis B) whose centre of gravity follows the
    blade's (x_theta = -eta_M / b): the mass-balance sweep reads each moved section and shows
    the classic result, the flutter speed rising as the centre of gravity moves forward and no
    flutter in the range once it is ahead of A; the markdown lists every case and offset."""
    from symblade.reports import paper_stability as report

    def solver(blade, aerodynamics, rotor_speed_hz=0.0, flow_speed=0.0, air_density=1.0,
               n_elements=None, n_modes=None, unsteady=None):
        b = aerodynamics.chord[0] / 2
        x_theta = -blade.section.center_of_gravity[0] / b
        model = oracle.typical_section(mu=20.0, a=-0.2, x_theta=x_theta, r_squared=0.24,
                                       sigma=0.4)
        return section_solver(model, "jones", rotor_speed_hz=rotor_speed_hz,
                              flow_speed=flow_speed, air_density=1.0)

    speeds = np.linspace(0.01, 0.22, 12)  # flow speeds 2 pi RADIUS n up to 2.76 b omega_theta
    balance = report.mass_balance(gravity_offsets=[-0.04, 0.0, 0.04], rotor_speeds_hz=speeds,
                                  tolerance=None, solver=solver)
    assert [offset for offset, _ in balance] == [-0.04, 0.0, 0.04]
    aft, middle, ahead = (boundary for _, boundary in balance)
    assert aft.found and middle.found and not ahead.found
    assert aft.rotor_speed_hz < middle.rotor_speed_hz
    boundaries = report.case_boundaries(cases=("I", "III"), rotor_speeds_hz=speeds,
                                        flows={"hover": 0.0}, tolerance=None, solver=solver)
    text = report.stability_markdown(boundaries, balance)
    assert "| I | hover |" in text and "| III | hover |" in text and "| -0.0400 |" in text

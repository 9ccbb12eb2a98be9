"""Arguments that would give another blade's modes, spurious modes or a confident wrong number
are refused by name, and the solver paths that could give them agree with the others."""
import dataclasses
import math

import numpy as np
import pytest

import symblade
from symblade import InputError
from symblade.reports.flutter import goland_wing
from symblade.reports.paper_stability import paper_aerodynamics

N = 8  # elements: these are checks of the paths, not of convergence


@pytest.fixture(scope="module")
def hover_state():
    """Blade I in hover at 6 Hz on a drag-free thin airfoil, its collective up by 2 deg (pitch
    toward feather -2 deg)."""
    aerodynamics = symblade.Aerodynamics.thin_airfoil(0.2, (0.05, 0.0))
    return symblade.rotor_steady_state(symblade.princeton_blade("I"), aerodynamics, 6.0,
                                       pitch_deg=-2.0, n_elements=N, n_blades=4), aerodynamics


def test_a_steady_state_of_another_blade_is_refused(hover_state):
    state, aerodynamics = hover_state
    other = symblade.princeton_blade("IV")
    with pytest.raises(InputError, match="not the blade steady_state was solved for"):
        symblade.aeroelastic_solve(other, aerodynamics, 6.0, n_elements=N, n_modes=4,
                                   steady_state=state)
    with pytest.raises(InputError, match="not the blade steady_state was solved for"):
        symblade.solve(other, 6.0, n_elements=N, n_modes=4, steady_state=state)
    # the blade the state was pitched from, and the state's own pitched blade, are the same
    given = symblade.aeroelastic_solve(symblade.princeton_blade("I"), aerodynamics, 6.0,
                                       n_elements=N, n_modes=4, steady_state=state)
    own = symblade.aeroelastic_solve(state.blade, aerodynamics, 6.0, n_elements=N, n_modes=4,
                                     steady_state=state)
    np.testing.assert_array_equal(given.eigenvalues, own.eigenvalues)


def test_the_dense_modes_about_a_steady_state_are_the_sparse_ones(hover_state):
    """42 modes take the sparse state-space solver, 44 the dense companion form, whose rounding
    test must not take the penalty's stiff modes for rigid zeros (with NaN damping, first) on a
    clamped blade."""
    state, aerodynamics = hover_state
    sparse, dense = (symblade.aeroelastic_solve(state.blade, aerodynamics, 6.0, n_elements=N,
                                                n_modes=n, unsteady="quasi-steady",
                                                steady_state=state) for n in (42, 44))
    assert sparse.method.startswith("sparse") and dense.method == "general-dense"
    # the same modes (measured within 4e-8, the two solvers' rounding of the steady state's
    # penalty-scaled tangent), where a rigid zero would be off by all of its frequency
    np.testing.assert_allclose(dense.frequencies_hz[:10], sparse.frequencies_hz[:10], rtol=1e-6)
    # and the same damping: the aerodynamic system is not conservative, so no real part is
    # taken for rounding (the dense path's normwise bound had set the first lag mode's 3.2e-4,
    # and the seventh flap mode's 2.5e-3, to zero; measured 1.6e-8 apart now)
    np.testing.assert_allclose(dense.damping_ratios[:12], sparse.damping_ratios[:12], rtol=0,
                               atol=1e-7)
    assert sparse.damping_ratios[0] > 3e-4
    assert dense.labels[:10] == sparse.labels[:10]


def test_a_hinged_blade_at_rest_has_its_rigid_and_elastic_modes():
    """A flap hinge without a spring at rotor speed 0 has a rigid mode: its stiffness is
    singular, which the sparse state-space solver would factorise into near-zero spurious
    modes.  Without air the modes are the structure's (symblade.solve, dense there too)."""
    hinged = dataclasses.replace(symblade.princeton_blade("IV"), root=symblade.Root.hinge(flap=True))
    aeroelastic = symblade.aeroelastic_solve(hinged, paper_aerodynamics(), 0.0, n_elements=N,
                                             n_modes=4, air_density=0.0)
    structural = symblade.solve(hinged, 0.0, N, 4)
    assert aeroelastic.frequencies_hz[0] == 0.0 and aeroelastic.damping_ratios[0] == 0.0
    np.testing.assert_allclose(aeroelastic.frequencies_hz[1:], structural.frequencies_hz[1:],
                               rtol=1e-6)
    assert aeroelastic.labels[1:] == structural.labels[1:]


def test_aeroelastic_arguments_out_of_range_are_refused():
    blade = symblade.princeton_blade("IV")
    with pytest.raises(InputError, match=r"n_modes must be between 1 and 80 .* got 500"):
        symblade.aeroelastic_solve(blade, paper_aerodynamics(), 6.0, n_elements=N, n_modes=500,
                                   unsteady="quasi-steady")
    with pytest.raises(InputError, match="rotor_speed_hz must not be negative"):
        symblade.aeroelastic_solve(blade, paper_aerodynamics(), -6.0, n_elements=N, n_modes=4)
    with pytest.raises(InputError, match="rotor_speed_hz=1e\\+100 is out of range"):
        symblade.aeroelastic_solve(blade, paper_aerodynamics(), 1e100, n_elements=N, n_modes=4,
                                   unsteady="quasi-steady")
    with pytest.raises(InputError, match="rotor_speed_hz=1e\\+20 is out of range"):
        symblade.solve(blade, 1e20, N, 4)
    # a million Hz: the bending degrees of freedom lose their elastic stiffness to rounding
    # (zero frequencies came out); 1e5 Hz still resolves them, past the blade's centrifugal
    # divergence in elongation (its axial frequency some 300 Hz: a growing mode, warned of)
    with pytest.raises(InputError, match="rotor_speed_hz=1000000.0 is out of range: .* of a "
                                         "degree of freedom below double precision's"):
        symblade.solve(symblade.princeton_blade("I"), 1e6, N, 4)
    with pytest.warns(symblade.SymbladeWarning) as caught:
        fast = symblade.solve(symblade.princeton_blade("I"), 1e5, N, 4)
    assert any("unstable: 2 of the 4 lowest modes grow" in str(w.message) for w in caught)
    assert np.all(fast.frequencies_hz > 8e3)
    # dynamic pressures that overflow: named, not a singular system from the solver
    for flow in ({"flow_speed": 1e300}, {"air_density": 1e150, "flow_speed": 1e100}):
        with pytest.raises(InputError, match="aerodynamic loads overflow: air_density="):
            symblade.aeroelastic_solve(blade, paper_aerodynamics(), 6.0, n_elements=N,
                                       n_modes=4, **flow)


def test_an_aerodynamic_centre_outside_the_section_and_a_negative_drag_are_refused():
    with pytest.raises(InputError, match=r"aerodynamic_center\[0\] = \(25, 0\) m lies more "
                                         r"than a chord \(0.2 m\)"):
        symblade.Aerodynamics.thin_airfoil(0.2, (25.0, 0.0))
    section = symblade.Aerodynamics.thin_airfoil(0.2, (0.05, 0.0))
    with pytest.raises(InputError, match=r"drag must not be negative, got drag\[0, 0\] = -1"):
        dataclasses.replace(section, drag=section.drag - 1.0)


def test_a_tolerance_wider_than_the_bracket_is_refused():
    """Unrefined, the bracket [100, 200] m/s holds the torsion branch that crosses first and a
    flap branch unstable at 200 m/s too, which would be named."""
    wing, aerodynamics = goland_wing()
    boundary = symblade.flutter_boundary(wing, aerodynamics, [100.0, 200.0], n_elements=N,
                                         n_modes=4, air_density=1.02)
    assert boundary.label == "1. Tors"
    with pytest.raises(InputError, match=r"tolerance=101.0 is not below the width of the "
                                         r"bracket \[100, 200\]"):
        symblade.flutter_boundary(wing, aerodynamics, [100.0, 200.0], n_elements=N, n_modes=4,
                                  air_density=1.02, tolerance=101.0)


def test_extrapolate_gives_no_limit_where_the_errors_do_not_shrink():
    assert math.isnan(symblade.extrapolate(1.0, 2.0, 4.0))  # diverging
    assert math.isnan(symblade.extrapolate(1.0, 1.00000001, 1.00000002))  # within rounding
    assert symblade.extrapolate(2.0, 1.2, 1.04) == pytest.approx(1.0)
    for bad in ((True, 2, 3), ("1", "2", "3")):
        with pytest.raises(InputError, match="extrapolate takes real numbers"):
            symblade.extrapolate(*bad)


def test_coupling_controls_and_crossing_orders_are_refused_by_name(hover_state):
    _, aerodynamics = hover_state
    blade = symblade.princeton_blade("I")
    for keywords, message in (({"max_iterations": 0}, "max_iterations must be a positive"),
                              ({"tolerance": math.nan}, "tolerance must be a finite number"),
                              ({"tolerance": -1.0}, "tolerance must be positive")):
        with pytest.raises(InputError, match=message):
            symblade.rotor_steady_state(blade, aerodynamics, 6.0, n_elements=N, n_blades=4,
                                        **keywords)
    fan = symblade.fan_diagram(blade, [0.0, 1.0, 2.0], N, 2, progress=False)
    with pytest.raises(InputError, match="orders must be a sequence of positive integers"):
        symblade.campbell_crossings(fan, orders=3)
    with pytest.raises(InputError, match="fan must be a symblade.FanDiagram"):
        symblade.campbell_crossings(None)


def test_the_fan_command_refuses_bad_orders_before_solving(capsys):
    from symblade.cli import main

    path = symblade.data_path("princeton_I.toml")
    assert main(["fan", str(path), "--orders", "0", "--elements", str(N)]) == 2
    assert "--orders must be positive integers, got 0" in capsys.readouterr().err
    assert main(["fan", str(path), "--start", "-5", "--elements", str(N)]) == 2
    assert "--start must be a rotor speed >= 0" in capsys.readouterr().err
    assert main(["fan", str(path), "--to", "1e12", "--steps", "2", "--elements", str(N)]) == 2
    assert "the rotor speed [Hz] of --start .. --to=1000000000000.0 is out of range" in \
        capsys.readouterr().err
    assert main(["paper", "--fan-steps", "-1", "--out", "unused"]) == 2  # (before any table)
    assert "--fan-steps must be at least 2" in capsys.readouterr().err


def test_a_readers_numeric_option_must_be_a_number():
    """True is no length: it read as a 1 m blade (7251 Hz), as a 1 m hub radius."""
    from symblade.io.formats import read_blade_file

    elastodyn = symblade.data_path("IEA-15-240-RWT_ElastoDyn_blade.dat")
    for call in (lambda: symblade.read_elastodyn(elastodyn, length=True),
                 lambda: read_blade_file(elastodyn, length=True),
                 lambda: symblade.read_elastodyn(elastodyn, length=117.0, hub_radius="3"),
                 lambda: symblade.read_windio(symblade.data_path("IEA-15-240-RWT.yaml"),
                                              hub_radius=True)):
        with pytest.raises(InputError, match="must be a number, got"):
            call()
    with pytest.raises(InputError, match="hawc2_set must be .main set, sub set., two positive "
                                         "integers, got 5"):
        read_blade_file(symblade.data_path("DTU_10MW_RWT_Blade_st.dat"), hawc2_set=5)
    # a bool is an int to Python: True, True would have read set 1 1
    st = symblade.data_path("DTU_10MW_RWT_Blade_st.dat")
    for main_set, sub_set, name in ((True, True, "main_set"), (1, 1.0, "sub_set"),
                                    (0, 1, "main_set")):
        with pytest.raises(InputError, match=f"{name} must be a positive integer, got"):
            symblade.read_hawc2_st(st, main_set, sub_set)


def test_angles_of_many_turns_are_refused(hover_state):
    """A pitch of 1e20 deg held only its last digits as an angle (it differed from 1e20 % 360):
    beyond ANGLE_LIMIT_DEG (278 turns) a pitch or twist is refused, naming it."""
    _, aerodynamics = hover_state
    blade = symblade.princeton_blade("IV")
    section = blade.section
    for call, name in (
            (lambda: dataclasses.replace(section, pitch_deg=1e20), "Section.pitch_deg"),
            (lambda: symblade.MatrixSection(np.eye(6), np.eye(6), pitch_deg=-2e5),
             "MatrixSection.pitch_deg"),
            (lambda: symblade.ReferenceAxis([[0, 0, 0], [8, 0, 0]], twist_deg=[0, 1e6]),
             "ReferenceAxis.twist_deg"),
            (lambda: symblade.rotor_steady_state(blade, aerodynamics, 6.0, pitch_deg=3e5),
             "rotor_steady_state: pitch_deg")):
        with pytest.raises(InputError, match=f"{name} must lie within \\+-100000 deg, got"):
            call()
    assert dataclasses.replace(section, pitch_deg=-1e5).pitch_deg == -1e5


def test_a_blade_too_slender_for_the_statics_is_refused():
    """A 1e8 m blade (L^2 EA / EI = 4.8e19) had zero frequencies about its deformed state and a
    false buckling warning; the straight path carries it: its first flap frequency is the
    Euler-Bernoulli cantilever's (the rotary inertia's share gone at this slenderness)."""
    blade = dataclasses.replace(symblade.princeton_blade("I"), length=1e8)
    with pytest.raises(InputError, match=r"Blade.length = 100000000.0 m: L\^2 EA / EI = 4.8e\+19 "
                                         r"\(EA 7.173e\+08 N, EI 1.494e\+05 N m\^2\), beyond"):
        symblade.solve(blade, 0.0, N, 2, equilibrium="deformed")
    with pytest.raises(InputError, match="beyond the 1e\\+15 the geometrically exact statics"):
        symblade.static_equilibrium(blade, 0.0, N)
    section = blade.section
    cantilever = 1.8751040687**2 / (2 * math.pi * 1e8**2) * math.sqrt(
        section.EI_flap / section.mass_per_length)
    # (8 elements: 2.1e-6 above it; approx's default absolute 1e-12 Hz would pass anything)
    assert symblade.solve(blade, 0.0, N, 1).frequencies_hz[0] == pytest.approx(
        cantilever, rel=1e-5, abs=0.0)


def test_an_axis_that_folds_back_is_refused():
    """Rows out of order fold the axis back: its arc length would count a span twice (a 12 m
    blade from an 8 m axis)."""
    with pytest.raises(InputError, match=r"turns by 180.0 deg \(90 or more folds it back\) at "
                                         r"row 1"):
        symblade.ReferenceAxis([[0, 0, 0], [4, 0, 0], [2, 0, 0], [8, 0, 0]])
    with pytest.raises(InputError, match="turns by 90.0 deg"):
        symblade.ReferenceAxis([[0, 0, 0], [4, 0, 0], [4, 0, 1], [4, 0, 0]])
    assert symblade.ReferenceAxis([[0, 0, 0], [4, 0, 0.1], [8, 0, 0.4]]).length > 8.0


def test_file_options_a_format_does_not_take_are_refused_not_dropped():
    """--length, --hub-radius and --set on a file that gives its own are not dropped in
    silence."""
    from symblade.io.formats import read_blade_file

    toml = symblade.data_path("princeton_I.toml")
    with pytest.raises(InputError, match=r"length=-3.0 and hub_radius=1.0 do not apply to a "
                                         r"symblade TOML file"):
        read_blade_file(toml, length=-3.0, hub_radius=1.0)
    with pytest.raises(InputError, match=r"hawc2_set=\(1, 2\) does not apply to a HAWC2 model"):
        read_blade_file(symblade.data_path("DTU_10MW_RWT.htc"), hawc2_set=(1, 2))
    with pytest.raises(InputError, match="hub_radius must be a finite length >= 0"):
        read_blade_file(symblade.data_path("IEA-15-240-RWT.yaml"), hub_radius=math.nan)


def test_a_sweeps_method_and_the_bem_switches_are_refused_up_front(hover_state):
    _, aerodynamics = hover_state
    with pytest.raises(InputError, match="method must be one of auto, sparse, dense, general, "
                                         "got 'denes'"):
        symblade.sweep({"I": symblade.princeton_blade("I")}, [0.0, 1.0], n_elements=N,
                       n_modes=2, method="denes")
    with pytest.raises(InputError, match="tip_loss must be True or False, got 'yes'"):
        symblade.rotor_steady_state(symblade.princeton_blade("I"), aerodynamics, 6.0,
                                    n_elements=N, n_blades=4, tip_loss="yes")


def test_an_unknown_option_of_a_stability_boundary_is_named():
    wing, aerodynamics = goland_wing()
    with pytest.raises(InputError, match=r"unknown option\(s\) 'bogus': "
                                         r"symblade.aeroelastic_solve takes .*n_elements"):
        symblade.flutter_boundary(wing, aerodynamics, [100.0, 200.0], n_elements=N, bogus=1)

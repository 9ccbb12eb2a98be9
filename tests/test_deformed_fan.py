"""Fan diagrams, sweeps and the command line about the deformed steady state; warm starts of
the steady state (symblade.fem.statics.solve's ``initial``).

Oracles: independent ``symblade.solve(..., equilibrium="deformed")`` calls (cold starts from the
straight blade) and the cold-started equilibrium itself.
"""
import math

import numpy as np
import pytest

import symblade
from symblade.analysis import deformed_modes
from symblade.analysis.fan import fan_diagram
from symblade.analysis.statics import equilibrium_of
from symblade.cli import main
from symblade.fem import statics as fem_statics
from symblade.io.blade_toml import example_blade_path

SPEEDS = np.linspace(0.0, 6.0, 7)


def _centrifugal(speed_hz):
    return fem_statics.StaticLoads(rotor_speed_squared=(2.0 * math.pi * speed_hz) ** 2)


@pytest.fixture(scope="module")
def fan_iv():
    return fan_diagram(symblade.princeton_blade("IV"), SPEEDS, 8, 4, equilibrium="deformed",
                       threads=1, progress=False)


def test_warm_start_finds_the_cold_equilibrium_in_fewer_iterations():
    """Blade IV at 7 Hz (sections turned by 64 deg): from the straight blade it needs load
    steps (the full load's first step fails); from the 6.5 Hz equilibrium one Newton solve in
    less than half the iterations.  Same equilibrium to 1e-9 L."""
    blade = symblade.princeton_blade("IV")
    model = fem_statics.build_model(blade, 16)
    near = equilibrium_of(model, _centrifugal(6.5))
    cold = equilibrium_of(model, _centrifugal(7.0))
    warm = equilibrium_of(model, _centrifugal(7.0), initial=near)
    assert warm.warm_start and not cold.warm_start
    assert len(warm.load_factors) == 1 and warm.converged_steps == (True,)
    assert len(cold.load_factors) > 1 and not cold.converged_steps[0]
    assert warm.iterations < cold.iterations / 2
    assert np.abs(warm.node_positions - cold.node_positions).max() < 1e-9 * blade.length
    assert np.abs(warm.rotations - cold.rotations).max() < 1e-9


def test_a_failed_warm_start_steps_the_load_on_and_is_recorded():
    """From the equilibrium at 0.25 Hz (next to rest) the full load of 7 Hz fails for blade IV,
    as it does from the straight blade: the first step (load factor 1, warm_start) is recorded
    as failed, the load steps follow from the given state (its loads are proportional) and
    reach the cold equilibrium."""
    blade = symblade.princeton_blade("IV")
    model = fem_statics.build_model(blade, 16)
    cold = equilibrium_of(model, _centrifugal(7.0))
    warm = equilibrium_of(model, _centrifugal(7.0), initial=equilibrium_of(model, _centrifugal(0.25)))
    assert warm.warm_start and warm.load_factors[0] == 1.0 and not warm.converged_steps[0]
    assert warm.converged_steps[-1] and warm.load_factors[-1] == 1.0
    assert np.abs(warm.node_positions - cold.node_positions).max() < 1e-9 * blade.length


def test_the_secant_start_of_two_equilibria_converges_sooner_to_the_same_state():
    """Blade IV at 6 Hz, 16 elements: Newton's method from the secant extrapolation in Omega^2
    of the 5.8 and 5.9 Hz equilibria (``equilibrium_of(..., before=)``) reaches the residual's
    noise in one iteration, where the first from the 5.9 Hz one alone leaves a residual of some
    1e2 N (measured 6.4e-2 N against 1.1e2 N), and finds the cold equilibrium.  The iterations
    after that are at the noise (how many the stopping test takes there, 2 or 3 in all, turns on
    the residual's last bits), so their count is compared only as at most the warm start's."""
    blade = symblade.princeton_blade("IV")
    model = fem_statics.build_model(blade, 16)
    before, initial = (equilibrium_of(model, _centrifugal(s)) for s in (5.8, 5.9))
    cold = equilibrium_of(model, _centrifugal(6.0))
    warm = equilibrium_of(model, _centrifugal(6.0), initial=initial)
    secant = equilibrium_of(model, _centrifugal(6.0), initial=initial, before=before)
    assert secant.warm_start and secant.converged_steps == (True,)
    assert secant.iterations <= warm.iterations
    assert secant.residual_norms[0][1] < 1e-2 * warm.residual_norms[0][1]
    assert np.abs(secant.node_positions - cold.node_positions).max() < 1e-9 * blade.length
    assert np.abs(secant.rotations - cold.rotations).max() < 1e-9


def test_a_failed_secant_start_steps_the_load_on_from_the_last_equilibrium():
    """Extrapolated from 0.5 and 1 Hz to 6 Hz the secant start is far off and its Newton solve
    fails: the load steps go on from the 1 Hz equilibrium (not from the extrapolation, which is
    in equilibrium under no load) and reach the cold equilibrium."""
    blade = symblade.princeton_blade("IV")
    model = fem_statics.build_model(blade, 16)
    cold = equilibrium_of(model, _centrifugal(6.0))
    initial, before = (equilibrium_of(model, _centrifugal(s)) for s in (1.0, 0.5))
    warm = equilibrium_of(model, _centrifugal(6.0), initial=initial, before=before)
    assert warm.warm_start and not warm.converged_steps[0] and warm.converged_steps[-1]
    # the load steps start at 1 Hz's factor (1/6)^2, halfway from it first
    assert warm.load_factors[1] == pytest.approx(0.5 + 0.5 / 36.0, rel=1e-12)
    assert np.abs(warm.node_positions - cold.node_positions).max() < 1e-9 * blade.length


def test_a_bad_warm_start_never_gives_a_wrong_answer():
    """A start far from any equilibrium (and from loads not proportional: no load factor to go
    on from) falls back to the load steps from the straight blade."""
    blade = symblade.princeton_blade("IV")
    model = fem_statics.build_model(blade, 8)
    cold = equilibrium_of(model, _centrifugal(6.0))
    nodes = model.reference_nodes()
    nodes[1:, 1] = 3.0 * blade.length  # every node thrown sideways
    positions, history = fem_statics.solve(model, _centrifugal(6.0), nodes)
    assert history[0].warm_start and not history[0].converged
    assert np.abs(positions[:, :3] - cold.node_positions).max() < 1e-9 * blade.length


def test_warm_start_of_another_mesh_is_refused_by_name():
    blade = symblade.princeton_blade("I")
    other = equilibrium_of(fem_statics.build_model(blade, 4), _centrifugal(1.0))
    with pytest.raises(symblade.InputError, match="initial is an equilibrium of 4 elements"):
        equilibrium_of(fem_statics.build_model(blade, 8), _centrifugal(1.0), initial=other)
    with pytest.raises(symblade.InputError, match=r"initial must hold .* shape \(17, 6\)"):
        fem_statics.solve(fem_statics.build_model(blade, 8), _centrifugal(1.0), np.zeros((5, 6)))


def test_a_secant_start_without_the_equilibrium_it_extrapolates_is_refused_by_name():
    """``before`` is the equilibrium before ``initial`` on a path of loads: given alone it
    extrapolates nothing, and is refused (as fem_statics.solve refuses ``predicted`` without
    ``initial``) rather than dropped in silence."""
    model = fem_statics.build_model(symblade.princeton_blade("I"), 4)
    before = equilibrium_of(model, _centrifugal(0.5))
    with pytest.raises(symblade.InputError, match="before .* needs initial"):
        equilibrium_of(model, _centrifugal(1.0), before=before)


def test_deformed_fan_equals_independent_solves(fan_iv):
    """Each speed of the fan (the refined ones too) against a cold symblade.solve.  The steady
    states agree to 1e-9 L; the frequencies to 1e-10 (measured at most 1.5e-11; with K_T
    factorised as formed, whose entries hold the modal shear penalty, the round-off difference
    between two converged equilibria moved them by up to 1.2e-7: symblade.fem.mixed_tangent)."""
    blade = fan_iv.blade
    for k, speed in enumerate(fan_iv.rotor_speeds_hz):
        result = fan_iv.results[k]
        alone = symblade.solve(blade, speed, 8, 8, equilibrium="deformed")
        assert np.abs(result.equilibrium.node_positions
                      - alone.equilibrium.node_positions).max() < 1e-9 * blade.length
        columns = [list(result.frequencies_hz).index(f) for f in fan_iv.frequencies_hz[k]]
        assert np.allclose(fan_iv.frequencies_hz[k], alone.frequencies_hz[columns], rtol=1e-10,
                           atol=0.0), speed


def test_deformed_fan_is_the_solve_about_its_own_equilibria(fan_iv):
    """Given the fan's steady state, the solve reproduces the fan's frequencies exactly."""
    blade = fan_iv.blade
    model = deformed_modes.modal_model(blade, 8)
    for k in (1, len(fan_iv.rotor_speeds_hz) - 1):
        result = fan_iv.results[k]
        system = deformed_modes.system_matrices(blade, result.rotor_speed_hz, 8,
                                                equilibrium=result.equilibrium, model=model)
        again = deformed_modes.modal_result(blade, result.rotor_speed_hz, 8, "auto", system)
        assert np.array_equal(again.frequencies_hz, result.frequencies_hz)


def test_deformed_fan_records_its_kind_and_warm_starts(fan_iv):
    assert fan_iv.equilibrium_kind == "deformed"
    assert all(r.equilibrium_kind == "deformed" for r in fan_iv.results)
    assert all(isinstance(r.equilibrium, symblade.StaticEquilibrium) for r in fan_iv.results)
    assert not fan_iv.results[0].equilibrium.warm_start  # the first speed starts straight
    assert all(r.equilibrium.warm_start for r in fan_iv.results[1:])
    assert fan_iv.minimum_mac >= fan_iv.mac_threshold
    straight = fan_diagram(fan_iv.blade, SPEEDS[:2], 8, 4, progress=False)
    assert straight.equilibrium_kind == "undeformed" and straight.results[0].equilibrium is None


def test_deformed_fan_does_not_depend_on_the_thread_count(fan_iv):
    fem_statics.EQUILIBRIA.clear()  # the steady states solved again, on two threads
    two = fan_diagram(fan_iv.blade, SPEEDS, 8, 4, equilibrium="deformed", threads=2,
                      progress=False)
    assert np.array_equal(two.rotor_speeds_hz, fan_iv.rotor_speeds_hz)
    assert np.array_equal(two.frequencies_hz, fan_iv.frequencies_hz)


def test_bad_equilibrium_is_refused_by_name():
    blade = symblade.princeton_blade("I")
    with pytest.raises(symblade.InputError, match="equilibrium must be one of undeformed, "
                                                  "deformed or None, got 'bent'"):
        fan_diagram(blade, SPEEDS, 4, 2, equilibrium="bent")
    with pytest.raises(symblade.InputError, match="equilibrium must be one of .* got 'bent'"):
        symblade.sweep(blade, [0.0], 4, 2, equilibrium="bent")


def test_sweep_passes_and_records_the_equilibrium():
    blade = symblade.princeton_blade("IV")
    frame = symblade.sweep(blade, [0.0, 3.0], 8, 4, equilibrium="deformed")
    assert set(frame["equilibrium_kind"]) == {"deformed"} and set(frame["status"]) == {"ok"}
    alone = symblade.solve(blade, 3.0, 8, 4, equilibrium="deformed")
    assert np.array_equal(frame["frequency_hz"].to_numpy()[4:], alone.frequencies_hz)
    straight = symblade.sweep(blade, [3.0], 8, 4)
    assert set(straight["equilibrium_kind"]) == {"undeformed"}


def test_modes_command_takes_the_equilibrium(tmp_path, capsys):
    table, dataset = tmp_path / "modes.csv", tmp_path / "modes.nc"
    code = main(["modes", str(example_blade_path("IV")), "--rotor-speed", "6", "--elements", "8",
                 "--modes", "4", "--equilibrium", "deformed", "--csv", str(table),
                 "--netcdf", str(dataset)])
    out = capsys.readouterr().out
    assert code == 0 and "about the deformed steady state" in out
    alone = symblade.solve(symblade.princeton_blade("IV"), 6.0, 8, 4, equilibrium="deformed")
    assert f"{alone.frequencies_hz[0]:15.4f}" in out
    assert "equilibrium_kind=deformed" in table.read_text().splitlines()[0]
    assert symblade.results.read_netcdf(dataset).attrs["equilibrium_kind"] == "deformed"


def test_fan_command_takes_the_equilibrium(tmp_path, capsys):
    table, dataset = tmp_path / "fan.csv", tmp_path / "fan.nc"
    code = main(["fan", str(example_blade_path("IV")), "--to", "3", "--steps", "4", "--modes",
                 "3", "--elements", "8", "--threads", "1", "--equilibrium", "deformed",
                 "--csv", str(table), "--netcdf", str(dataset)])
    assert code == 0 and "about the deformed steady state" in capsys.readouterr().out
    rows = table.read_text().splitlines()
    assert rows[0].endswith(",equilibrium_kind") and rows[1].endswith(",deformed")
    assert symblade.results.read_netcdf(dataset).attrs["equilibrium_kind"] == "deformed"


def test_command_line_refuses_a_bad_equilibrium(capsys):
    with pytest.raises(SystemExit):
        main(["modes", str(example_blade_path("IV")), "--equilibrium", "bent"])
    assert "invalid choice: 'bent'" in capsys.readouterr().err

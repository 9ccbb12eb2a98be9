"""Campbell diagrams: crossings of tracked branches with the orders nP, and the plots."""
import math
from types import SimpleNamespace

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

import symblade  # noqa: E402
from symblade.analysis.campbell import (branch_crossings, campbell_crossings,  # noqa: E402
                                        crossings_markdown, write_crossings_csv)
from symblade.analysis.fan import modal_assurance  # noqa: E402
from symblade.errors import InputError  # noqa: E402
from symblade.reports.campbell_plot import plot_campbell  # noqa: E402


def synthetic_fan():
    speeds = np.linspace(0.0, 1.0, 11)
    linear = 1.0 + 0.5 * speeds  # meets 3P at n = 0.4 (a grid speed), 6P at 1/5.5
    # Southwell's form: meets 3P at n = 0.8/sqrt(7), 6P at 0.8/sqrt(34)
    stiffened = np.sqrt(0.8**2 + 2.0 * speeds**2)
    return SimpleNamespace(labels=["1. Flap", "1. Lag"], rotor_speeds_hz=speeds,
                           frequencies_hz=np.column_stack([linear, stiffened]))


def test_southwell_branch_crossing_is_exact():
    """f^2 = 0.64 + 2 n^2 (a branch stiffened by the rotation) meets 3P at n = 0.8 / sqrt(7):
    the interpolation of f^2 linear in n^2 finds it exactly on the coarse grid."""
    fan = synthetic_fan()
    found = branch_crossings(fan.rotor_speeds_hz, fan.frequencies_hz[:, 1], 3, "1. Lag")
    assert len(found) == 1
    assert math.isclose(found[0].rotor_speed_hz, 0.8 / math.sqrt(7.0), rel_tol=1e-12)
    assert math.isclose(found[0].frequency_hz, 2.4 / math.sqrt(7.0), rel_tol=1e-12)
    assert math.isclose(found[0].rpm, 48.0 / math.sqrt(7.0), rel_tol=1e-12)


def test_other_branch_crossings_converge_in_the_square_of_the_step():
    """f = 1 + 0.5 n (no Southwell form) meets 6P at n = 1 / 5.5: second order in the step."""
    errors = []
    for count in (11, 41, 161):
        speeds = np.linspace(0.0, 1.0, count)
        (c,) = branch_crossings(speeds, 1.0 + 0.5 * speeds, 6)
        errors.append(abs(c.rotor_speed_hz - 1 / 5.5))
    assert errors[-1] < 1e-5
    assert errors[0] / errors[1] > 10.0 and errors[1] / errors[2] > 10.0  # (steps 4x finer)


def test_all_crossings_sorted_and_written(tmp_path):
    found = campbell_crossings(synthetic_fan(), orders=(3, 6))
    assert [(c.branch, c.order) for c in found] == [("1. Lag", 6), ("1. Flap", 6), ("1. Lag", 3),
                                                    ("1. Flap", 3)]
    # the Southwell branch's 6P crossing exactly, the linear branch's to its interpolation
    assert math.isclose(found[0].rotor_speed_hz, 0.8 / math.sqrt(34.0), rel_tol=1e-12)
    assert math.isclose(found[1].rotor_speed_hz, 1 / 5.5, rel_tol=3e-3)
    path = tmp_path / "crossings.csv"
    write_crossings_csv(found, path)
    lines = path.read_text().splitlines()
    assert lines[0] == "branch,order,rotor_speed_hz,rpm,frequency_hz"
    assert lines[4].startswith("1. Flap,3P,")
    for line, crossing in zip(lines[1:], found):  # every digit
        assert [float(v) for v in line.split(",")[2:]] == [
            crossing.rotor_speed_hz, crossing.rpm, crossing.frequency_hz]
    assert "| 1. Flap | 3P | 24.000 |" in crossings_markdown(found)


def test_no_crossing_at_rest_and_bad_orders():
    assert campbell_crossings(synthetic_fan(), orders=(1,)) == []  # 1P stays below both
    with pytest.raises(InputError, match="positive integers"):
        campbell_crossings(synthetic_fan(), orders=(0,))
    assert symblade.campbell_crossings is campbell_crossings


@pytest.fixture(scope="module")
def blade_iv_fans():
    """Blade IV's fans of 8 and 15 speeds from rest to 7 Hz (32 elements, 8 branches)."""
    blade = symblade.princeton_blade("IV")
    return [symblade.fan_diagram(blade, np.linspace(0.0, 7.0, n), 32, 8, progress=False)
            for n in (8, 15)]


def test_refined_crossings_are_roots_of_the_solved_branch(blade_iv_fans):
    """Refined, every crossing of the coarse fan is a speed where a solve there has the branch
    (the mode whose shape is the fan's at the neighbouring speed) at order x speed within 1e-8;
    the same from the finer fan within 1e-9, where the coarse fan's interpolated crossings are
    off by up to 0.64 % (the first flap branch's 1P)."""
    coarse, fine = blade_iv_fans
    blade = coarse.blade
    refined, interpolated = (campbell_crossings(coarse, (1, 2, 3), refine=value)
                             for value in (True, False))
    again = campbell_crossings(fine, (1, 2, 3), refine=True)
    assert [(c.branch, c.order) for c in refined] == [(c.branch, c.order) for c in again]
    assert len(refined) >= 6
    moved = 0.0
    for c, d, e in zip(refined, again, interpolated):
        assert math.isclose(c.rotor_speed_hz, d.rotor_speed_hz, rel_tol=1e-9), (c, d)
        moved = max(moved, abs(e.rotor_speed_hz / c.rotor_speed_hz - 1.0))
        at = symblade.solve(blade, c.rotor_speed_hz, 32, 8)
        below = int(np.searchsorted(coarse.rotor_speeds_hz, c.rotor_speed_hz)) - 1
        column = coarse.labels.index(c.branch)
        reference = coarse.results[below].vectors[:, [coarse.columns[below][column]]]
        mac = modal_assurance(reference, at.vectors)[0]
        frequency = at.frequencies_hz[int(np.argmax(mac))]
        assert math.isclose(frequency, c.order * c.rotor_speed_hz, rel_tol=1e-8), (c, frequency)
        assert c.frequency_hz == c.order * c.rotor_speed_hz
    assert 5e-3 < moved < 7e-3  # (the refinement is not the interpolation)


def test_a_refinement_out_of_steps_says_so(blade_iv_fans, monkeypatch):
    from symblade.analysis import campbell

    monkeypatch.setattr(campbell, "REFINE_ITERATIONS", 1)
    with pytest.warns(symblade.SymbladeWarning, match="still above 1e-09 of it after 1 steps"):
        campbell_crossings(blade_iv_fans[0], (1,), refine=True)


def test_refine_refuses_bad_arguments(blade_iv_fans):
    with pytest.raises(InputError, match="refine must be True or False"):
        campbell_crossings(blade_iv_fans[0], (3,), refine="yes")
    with pytest.raises(InputError, match="tolerance"):
        campbell_crossings(blade_iv_fans[0], (3,), refine=True, tolerance=0.5)
    with pytest.raises(InputError, match="must be a symblade.FanDiagram"):
        campbell_crossings(synthetic_fan(), (3,), refine=True)


@pytest.mark.parametrize("unit", ["rpm", "hz", "per-rev"])
def test_plots(unit, tmp_path):
    fan = symblade.fan_diagram(symblade.princeton_blade("I"), np.linspace(0, 7, 8), 16, 4,
                               threads=1)
    figure = plot_campbell(fan, unit, orders=(1, 2, 3), rated=6.0 * (60 if unit == "rpm" else 1)
                           if unit != "per-rev" else 6.0)
    figure.savefig(tmp_path / f"campbell_{unit}.png")
    texts = [t.get_text() for t in figure.axes[0].texts]
    assert {"1P", "2P", "3P"} <= set(texts)
    colours = {line.get_color() for line in figure.axes[0].lines[-len(fan.labels) - 1:]}
    assert len(colours) >= len(fan.labels)  # a colour per branch
    with pytest.raises(ValueError, match="unit"):
        plot_campbell(fan, "rad/s")

"""Fan diagrams: the paper's crossing/veering findings, branch continuity, tracking robustness."""
import csv

import numpy as np
import pytest

import symblade
from symblade.errors import InputError
from symblade.cli import main
from symblade.analysis.fan import fan_diagram, figure_label, modal_assurance
from symblade.io.blade_toml import example_blade_path

SPEEDS = np.linspace(0.0, 7.0, 71)
BRANCHES = {"I": 10, "II": 10, "III": 13, "IV": 13}


@pytest.fixture(scope="module")
def fans():
    return {case: fan_diagram(symblade.princeton_blade(case), SPEEDS, 32, n)
            for case, n in BRANCHES.items()}


def crossings(fan, a, b):
    j, k = fan.labels.index(a), fan.labels.index(b)
    difference = np.sign(fan.frequencies_hz[:, j] - fan.frequencies_hz[:, k])
    return int(np.count_nonzero(np.diff(difference)))


def test_symmetric_unpitched_first_flap_crosses_first_lag(fans):
    assert crossings(fans["I"], "1. Flap", "1. Lag") == 1


def test_pitched_first_flap_and_lag_veer(fans):
    fan = fans["II"]
    assert crossings(fan, "1. Flap", "1. Lag") == 0
    # the veering exchanges the character: the lowest branch is lag-dominated at 7 Hz
    j = fan.labels.index("1. Flap")
    assert fan.participation[0, j].argmax() == 0 and fan.participation[-1, j].argmax() == 1


@pytest.mark.parametrize("case", ["III", "IV"])
def test_with_offsets_no_branch_crosses_another(fans, case):
    fan = fans[case]
    ranks = np.argsort(np.argsort(fan.frequencies_hz, axis=1), axis=1)
    assert np.all(ranks == ranks[0])


@pytest.mark.parametrize("case", sorted(BRANCHES))
def test_branches_are_continuous_and_tracking_evidence_is_good(fans, case):
    fan = fans[case]
    assert fan.minimum_mac >= fan.mac_threshold
    f, n = fan.frequencies_hz, fan.rotor_speeds_hz
    # each step: the tracked value is nearer its own linear extrapolation than any other branch is
    for k in range(2, len(n)):
        predicted = f[k - 1] + (f[k - 1] - f[k - 2]) * (n[k] - n[k - 1]) / (n[k - 1] - n[k - 2])
        own = np.abs(f[k] - predicted)
        others = np.abs(f[k][None, :] - predicted[:, None]) + np.diag(np.full(f.shape[1], np.inf))
        assert np.all(own <= others.min(axis=1) + 1e-9), (case, n[k])


@pytest.mark.parametrize("case", ["I", "II", "IV"])
def test_tracking_does_not_depend_on_the_step(fans, case):
    """Steps of 0.5 Hz, halved where the MAC drops, give the branches of steps of 0.1 Hz, up to
    the last speed before a veering narrower than the coarse step.  Blade II's 4th flap and 1st
    torsion (the torsion raised by the trapeze term) veer at 6.60 Hz, weakly coupled by the
    pitched section: a gap of 0.024 Hz, the modes mixed over 6.58-6.62 Hz and each mode's MAC
    0.999 between 6.5 and 7.0 Hz (measured, 32 elements), so no tracking by MAC sees that veering
    from the coarse step's ends and the coarse fan crosses the branches; the fine fan resolves
    it (a step's MAC 0.90) and its branches do not cross.  There the fans are compared at
    6.5 Hz."""
    last = 6.5 if case == "II" else 7.0
    coarse = fan_diagram(symblade.princeton_blade(case), np.linspace(0.0, last, round(2 * last) + 1),
                         32, BRANCHES[case])
    fine = fans[case]
    assert coarse.labels == fine.labels
    at_last = np.flatnonzero(np.isclose(fine.rotor_speeds_hz, last, rtol=0, atol=1e-12))[0]
    assert np.allclose(coarse.frequencies_hz[-1], fine.frequencies_hz[at_last], rtol=1e-9)
    if case == "II":
        assert crossings(fine, "4. Flap", "1. Tors") == 0


def test_labels_are_the_labels_of_the_modes_at_the_lowest_speed(fans):
    fan = fans["III"]
    assert fan.label_speed_hz == 0.0
    result = symblade.solve(symblade.princeton_blade("III"), 0.0, 32, 17)
    assert fan.labels == list(result.labels[:13])
    assert fan.label_sources == list(result.label_sources[:13])
    assert [figure_label(label) for label in fan.labels[:3]] == ["1.ZZ", "1.YY", "2.ZZ"]


def test_mac_of_a_mode_with_itself_is_one():
    result = symblade.solve(symblade.princeton_blade("IV"), 6.0, 16, 6)
    from symblade.fem.assembly import assemble

    mac = modal_assurance(result.vectors, result.vectors, assemble(symblade.princeton_blade("IV"), 16).mass())
    assert np.allclose(np.diag(mac), 1.0)
    assert np.all(mac <= 1.0 + 1e-12)


def test_csv_round_trip(fans, tmp_path):
    path = tmp_path / "fan.csv"
    fans["II"].to_csv(path)
    with open(path) as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == fans["II"].frequencies_hz.size
    frequencies = np.array([float(r["frequency_hz"]) for r in rows]).reshape(fans["II"].frequencies_hz.shape)
    assert np.array_equal(frequencies, fans["II"].frequencies_hz)  # every digit
    speeds = np.array([float(r["rotor_speed_hz"]) for r in rows[::len(fans["II"].labels)]])
    assert np.array_equal(speeds, fans["II"].rotor_speeds_hz)


def test_fan_command_writes_plot_and_csv(tmp_path, capsys):
    png, table = tmp_path / "fan.png", tmp_path / "fan.csv"
    code = main(["fan", str(example_blade_path("IV")), "--to", "7", "--steps", "8", "--modes", "4",
                 "--elements", "16", "--threads", "1", "--plot", str(png), "--csv", str(table)])
    assert code == 0 and png.stat().st_size > 10000 and table.exists()
    assert "1. Lag" in capsys.readouterr().out
    code = main(["fan", str(example_blade_path("IV")), "--steps", "8", "--threads", "0"])
    assert code != 0 and "threads must be a positive integer, got 0" in capsys.readouterr().err


def test_bad_speeds_are_rejected():
    with pytest.raises(ValueError, match="strictly increasing"):
        fan_diagram(symblade.princeton_blade("I"), [0.0, 2.0, 1.0], 8, 3)


def test_a_fan_whose_results_do_not_fit_is_refused_before_solving(monkeypatch):
    """The results' memory (FAN_COPIES_PER_SPEED copies of the modes a speed) against the
    limit: 1000 speeds of 11 modes on 8 elements keep about 28 MB."""
    monkeypatch.setenv("SYMBLADE_MEMORY_LIMIT", "2M")
    with pytest.raises(InputError, match="a fan diagram of 1000 rotor speeds keeps 11 modes of "
                                         "80 degrees of freedom at each, about 26.9 MiB, more "
                                         "than the memory limit of 2 MiB"):
        fan_diagram(symblade.princeton_blade("I"), np.linspace(0.0, 6.0, 1000), 8, 7)


def test_fan_diagram_is_public():
    fan = symblade.fan_diagram(symblade.princeton_blade("I"), [0.0, 3.0, 6.0], n_elements=8, n_modes=3)
    assert fan.frequencies_hz.shape == (3, 3) and fan.labels[0] == "1. Flap"


def test_threads_do_not_change_the_fan():
    """The requested speeds are solved concurrently; each solve is deterministic, so one thread
    and three give the same branches, bit for bit, halved steps included (case IV on 15 speeds
    inserts 12)."""
    speeds = np.linspace(0.0, 7.0, 15)
    one, three = (fan_diagram(symblade.princeton_blade("IV"), speeds, 32, BRANCHES["IV"],
                              threads=count) for count in (1, 3))
    assert len(one.rotor_speeds_hz) > len(speeds)
    assert np.array_equal(one.rotor_speeds_hz, three.rotor_speeds_hz)
    assert np.array_equal(one.frequencies_hz, three.frequencies_hz)
    assert np.array_equal(one.mac, three.mac)


def test_bad_thread_count_is_rejected():
    with pytest.raises(ValueError, match="threads must be a positive integer, got 0"):
        fan_diagram(symblade.princeton_blade("I"), [0.0, 2.0], 8, 3, threads=0)

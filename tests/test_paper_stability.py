"""The paper's blade with a thin-airfoil section (symblade.reports.paper_stability, `symblade
stability`): the physics of its stability sweeps on small meshes, and the command's files."""
import numpy as np
import pytest

import symblade
from symblade.cli import main
from symblade.fem.blade import PRINCETON, princeton_blade
from symblade.reports import paper_stability as report

CHORD = PRINCETON["chord"]
# the mass-balance checks' sweep: coarse, on 8 elements (the report's 16 move the crossings by
# a few per cent, not their order)
SPEEDS_HZ = np.linspace(4.0, 16.0, 7)
OFFSETS = (0.375 * CHORD, 0.25 * CHORD, 0.0, -0.25 * CHORD)  # ahead of A, at A, at B, aft of B


@pytest.fixture(scope="module")
def balance():
    return dict(report.mass_balance(OFFSETS, SPEEDS_HZ, n_elements=8, n_modes=8, tolerance=0.5))


def test_mass_balance_stable_with_the_centre_of_gravity_ahead_of_A(balance):
    """The classic mass-balance result: a centre of gravity an eighth of a chord ahead of the
    aerodynamic centre leaves every branch damped over the range, said with its reason, not
    a clipped number."""
    ahead = balance[OFFSETS[0]]
    assert not ahead.found and ahead.rotor_speed_hz is None
    assert "every complex branch stays damped" in ahead.reason
    assert np.all(ahead.damping_ratios[np.isfinite(ahead.damping_ratios)] > -1e-6)


def test_mass_balance_boundary_falls_as_the_centre_of_gravity_moves_aft(balance):
    """From A through B to a quarter chord aft of B the flutter rotor speed falls strictly, and
    each crossing is one: damped at the sweep's point below it, unstable at the one above; the
    frequency reported is the crossing branch's (between its frequencies at those points, give
    or take a fifth where the coalescing pair's frequencies move), not that of one of the
    nearly neutral lag modes (damped by the drag alone)."""
    speeds = [balance[offset].rotor_speed_hz for offset in OFFSETS[1:]]
    assert all(balance[offset].found for offset in OFFSETS[1:]), \
        [balance[offset].reason for offset in OFFSETS[1:]]
    assert speeds[0] > speeds[1] > speeds[2] > SPEEDS_HZ[0]
    for offset in OFFSETS[1:]:
        boundary = balance[offset]
        k = np.searchsorted(SPEEDS_HZ, boundary.rotor_speed_hz)
        assert boundary.branch is not None  # (None would index every branch)
        assert not boundary.unstable[k - 1, boundary.branch]
        branch = boundary.frequencies_hz[k - 1:k + 1, boundary.branch]
        assert 0.8 * branch.min() < boundary.frequency_hz < 1.2 * branch.max()


def test_finite_state_lag_modes_of_the_unpitched_blade_in_hover_are_structural():
    """At zero pitch in hover without inflow and drag the steady lift is zero, so in-plane
    motion of case I (no offsets) meets no first-order aerodynamic force: its lag modes are the
    structure's, undamped, in the finite-state solve too (none taken for a wake mode)."""
    blade = princeton_blade("I")
    no_drag = symblade.Aerodynamics.thin_airfoil(CHORD, aerodynamic_center=(CHORD / 4, 0.0))
    aero = symblade.aeroelastic_solve(blade, no_drag, rotor_speed_hz=6.0, n_elements=8,
                                      n_modes=8)
    structure = symblade.solve(blade, rotor_speed_hz=6.0, n_elements=8, n_modes=12)
    lag = [k for k, label in enumerate(structure.labels) if "Lag" in label
           and structure.frequencies_hz[k] <= aero.natural_frequencies_hz.max() * (1 + 1e-6)]
    assert len(lag) >= 2
    found = [k for k, label in enumerate(aero.labels) if "Lag" in label]
    np.testing.assert_allclose(aero.frequencies_hz[found],
                               structure.frequencies_hz[lag], rtol=1e-8)
    np.testing.assert_allclose(aero.damping_ratios[found], 0.0, atol=1e-8)


def test_stability_command_writes_its_files(tmp_path, capsys):
    out, doc = tmp_path / "out", tmp_path / "docs" / "stability.md"
    doc.parent.mkdir()
    code = main(["stability", "--out", str(out), "--doc", str(doc), "--cases", "III",
                 "--climb", "5", "--start", "1", "--to", "7", "--steps", "3", "--elements", "4",
                 "--modes", "6", "--tolerance", "1", "--gravity-offsets", "0.375", "-0.25"])
    assert code == 0
    captured = capsys.readouterr()
    assert "symblade stability: 4/4 sweeps" in captured.err
    names = {p.name for p in out.iterdir()}
    assert {"paper-stability.md", "mass-balance.png", "campbell-III-hover.png",
            "campbell-III-climb-5-m-s.png", "campbell-III-hover.csv"} <= names
    text = doc.read_text()
    assert "| III | climb 5 m/s |" in text and "| 0.0750 | +0.125 |" in text
    assert "4 elements" in text
    for link in ("../out/mass-balance.png", "../out/campbell-III-hover.png"):
        assert f"]({link})" in text and (doc.parent / link).exists()


def test_stability_command_refuses_bad_input(tmp_path, capsys):
    assert main(["stability", "--out", str(tmp_path), "--cases", "V"]) == 2
    assert "--cases must be among I II III IV, got 'V'" in capsys.readouterr().err
    # each bad number named alone
    for arguments, message in [(["--steps", "1"], "--steps must be at least 2, got 1"),
                               (["--start", "3", "--to", "2"],
                                "--to must be above --start (3.0), got 2.0"),
                               (["--tolerance", "nan"],
                                "--tolerance must be positive [Hz], got nan"),
                               (["--climb", "-5"],
                                "--climb must be a climb speed >= 0 [m/s], got -5.0"),
                               (["--gravity-offsets", "0.1", "inf"],
                                "--gravity-offsets must be finite")]:
        assert main(["stability", "--out", str(tmp_path), *arguments]) == 2
        assert message in capsys.readouterr().err
    assert not any(tmp_path.iterdir())  # refused before anything is solved or written


def test_the_stability_page_carries_what_the_code_gives_for_case_I():
    """docs/validation-stability.md (written by `symblade stability` with its defaults) holds
    the rows the code gives today for case I in hover: a page left stale by a change of the
    aerodynamics or of the search fails here."""
    from pathlib import Path

    page = Path(__file__).resolve().parents[1] / "docs" / "validation-stability.md"
    boundaries = report.case_boundaries(cases=("I",), flows={"hover": 0.0})
    rows = [line for line in report.stability_markdown(boundaries, []).splitlines()
            if line.startswith("| I | hover |")]
    assert len(rows) == 1
    assert rows[0] in page.read_text().splitlines()

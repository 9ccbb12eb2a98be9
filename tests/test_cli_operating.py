"""``symblade operating``: the steady state and the damped modes per wind speed of the shipped
DTU 10 MW htc, in process, on a coarse mesh."""
import numpy as np
import pandas as pd
import pytest

import symblade
from symblade.cli import main

HTC = str(symblade.data_path("DTU_10MW_RWT.htc"))
ELEMENTS, MODES = 8, 4


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    out = tmp_path_factory.mktemp("operating")
    import contextlib
    import io

    stdout, stderr = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
        status = main(["operating", HTC, "--wind", "7:11:4", "--elements", str(ELEMENTS),
                       "--modes", str(MODES), "--out", str(out)])
    return status, out, stdout.getvalue(), stderr.getvalue()


def test_the_sweep_writes_its_table_and_figures(sweep):
    status, out, stdout, stderr = sweep
    assert status == 0, stderr
    assert (out / "modes_against_wind_speed.png").stat().st_size > 0
    assert (out / "rotor_against_wind_speed.png").stat().st_size > 0
    assert "symblade operating: 1/2 wind speeds" in stderr  # a progress line per point
    assert "symblade operating: 2/2 wind speeds" in stderr
    table = pd.read_csv(out / "operating.csv")
    np.testing.assert_array_equal(table.wind_speed, [7.0, 11.0])
    assert {f"zeta_{k}" for k in range(1, MODES + 1)} <= set(table.columns)


def test_the_table_is_the_library_answer_at_the_operation_files_points(sweep):
    """11 m/s is a point of operation.dat: its pitch and rotor speed, and the state and modes
    the library gives there."""
    _, out, _, _ = sweep
    row = pd.read_csv(out / "operating.csv").iloc[1]
    htc = symblade.read_hawc2_htc(HTC)
    wind, pitch, rpm = htc.operation()[6]
    assert (row.wind_speed, row.pitch_deg, row.rotor_speed_rpm) == (wind, pitch, rpm)
    blade = htc.blade()
    state = symblade.rotor_steady_state(blade, htc.aerodynamics(), rpm / 60.0,
                                        wind_speed=wind, pitch_deg=pitch, n_elements=ELEMENTS)
    modes = symblade.solve(blade, rpm / 60.0, n_elements=ELEMENTS, n_modes=MODES,
                           steady_state=state)
    assert row.power_w == pytest.approx(state.power_w, rel=1e-9)
    assert row.tip_z == pytest.approx(state.tip_displacement[2], rel=1e-9)
    np.testing.assert_allclose([row[f"f_{k}"] for k in range(1, MODES + 1)],
                               modes.frequencies_hz, rtol=1e-9)
    np.testing.assert_allclose([row[f"zeta_{k}"] for k in range(1, MODES + 1)],
                               modes.damping_ratios, rtol=1e-6)


def test_a_wind_speed_between_the_operation_files_points_interpolates_them(sweep):
    _, out, _, _ = sweep
    row = pd.read_csv(out / "operating.csv").iloc[0]
    table = symblade.read_hawc2_htc(HTC).operation()
    assert row.pitch_deg == pytest.approx(np.interp(7.0, table[:, 0], table[:, 1]))
    assert row.rotor_speed_rpm == pytest.approx(np.interp(7.0, table[:, 0], table[:, 2]))


@pytest.mark.parametrize("arguments, message", [
    (["--wind", "5:x"], "--wind must be start:stop"),
    (["--wind", "30"], "outside the operation table"),
    (["--wind", "8", "--rpm", "0"], "needs a turning rotor"),
    (["--wind", "8", "--elements", "0"], "--elements must be a positive integer"),
])
def test_bad_input_is_one_line(capsys, tmp_path, arguments, message):
    status = main(["operating", HTC, *arguments, "--out", str(tmp_path)])
    error = capsys.readouterr().err.strip().splitlines()
    assert status == 2
    assert error[-1].startswith("symblade operating: ") and message in error[-1]
    assert len([line for line in error if "Traceback" in line]) == 0


def test_rpm_and_pitch_override_the_operation_file(tmp_path, capsys):
    status = main(["operating", HTC, "--wind", "30", "--rpm", "9", "--pitch", "20",
                   "--elements", "4", "--modes", "2", "--out", str(tmp_path)])
    assert status == 0, capsys.readouterr().err
    row = pd.read_csv(tmp_path / "operating.csv").iloc[0]
    assert (row.wind_speed, row.pitch_deg, row.rotor_speed_rpm) == (30.0, 20.0, 9.0)
    assert main(["operating", HTC, "--wind", "30", "--rpm", "9", "--pitch", "20",
                 "--elements", "4", "--modes", "2", "--out", str(tmp_path)]) == 2
    assert "exists (use --force" in capsys.readouterr().err

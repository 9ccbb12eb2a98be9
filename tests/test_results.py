"""Results files: NetCDF and CSV round trips."""
import numpy as np

import symblade
from symblade import results
from symblade.analysis.fan import fan_diagram


def test_modes_netcdf_and_csv_round_trip(tmp_path):
    result = symblade.solve(symblade.princeton_blade("IV"), 6.0, 16, 6)
    path = tmp_path / "modes.nc"
    results.write_netcdf(results.modes_dataset(result), path)
    back = results.read_netcdf(path)
    assert np.array_equal(back["frequency_hz"].values, result.frequencies_hz)
    assert list(back["label"].values) == list(result.labels)
    shapes = back["shape_real"].values + 1j * back["shape_imag"].values
    assert np.array_equal(shapes, result.mode_shapes)
    assert list(back["component"].values) == ["axial", "lag", "lag_rotation", "flap", "flap_rotation", "twist"]
    assert back.attrs["rotor_speed_hz"] == 6.0
    table = tmp_path / "modes.csv"
    results.write_modes_csv(result, table)
    read = results.read_modes_csv(table)
    assert np.array_equal(read["frequency_hz"], result.frequencies_hz)
    assert np.array_equal(read["mode_shapes"], result.mode_shapes)
    assert read["label"] == list(result.labels)


def test_fan_netcdf_round_trip(tmp_path):
    fan = fan_diagram(symblade.princeton_blade("II"), np.linspace(0, 6, 7), 8, 4)
    path = tmp_path / "fan.nc"
    results.write_netcdf(results.fan_dataset(fan), path)
    back = results.read_netcdf(path)
    assert np.array_equal(back["frequency_hz"].values, fan.frequencies_hz)
    assert np.array_equal(back["speed"].values, fan.rotor_speeds_hz)
    assert list(back["branch"].values) == fan.labels
    assert np.array_equal(back["mac_to_next"].values, fan.mac)

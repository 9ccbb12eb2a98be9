"""Results files: atomic writes, no silent overwrite, readers that reject incomplete files."""
import os

import numpy as np
import pytest

import symblade
from symblade import mbs, results
from symblade.errors import InputFileError, SymbladeError
from symblade.analysis.fan import fan_diagram


@pytest.fixture(scope="module")
def fem():
    return symblade.solve(symblade.princeton_blade("IV"), 6.0, 8, 4)


@pytest.fixture(scope="module")
def multibody():
    return mbs.solve(symblade.princeton_blade("IV"), 6.0, 8, 4)


def leftovers(directory):
    return sorted(p.name for p in directory.iterdir() if p.name.startswith("."))


def test_each_result_kind_has_its_own_columns_and_reads_back(tmp_path, fem, multibody):
    for result, kind, components in ((fem, "fem", results.KIND_COMPONENTS["fem"]),
                                     (multibody, "multibody", results.JOINT_COMPONENTS)):
        path = tmp_path / f"{kind}.csv"
        results.write_modes_csv(result, path)
        lines = path.read_text().splitlines()
        assert lines[0].startswith("# symblade modes; kind=" + kind)
        header = lines[1].split(",")
        assert header[6:] == [f"{c}_{p}" for c in components for p in ("real", "imag")]
        assert header[1:4] == ["frequency_hz", "natural_frequency_hz", "damping_ratio"]
        assert all(len(line.split(",")) == len(header) for line in lines[2:])
        back = results.read_modes_csv(path)
        assert back["kind"] == kind and back["components"] == components
        assert np.array_equal(back["frequency_hz"], result.frequencies_hz)
        assert np.array_equal(back["mode_shapes"], result.mode_shapes)
        stations = result.node_positions if kind == "fem" else result.joint_stations
        assert np.array_equal(back["station"], stations)
        assert back["label"] == list(result.labels)
        assert back["metadata"]["n_modes"] == len(result.frequencies_hz)
    data = results.read_netcdf(_netcdf(tmp_path, multibody))
    assert list(data["component"].values) == list(results.JOINT_COMPONENTS)
    assert np.array_equal(data["shape_real"].values + 1j * data["shape_imag"].values,
                          multibody.mode_shapes)


def _netcdf(directory, result, name="modes.nc"):
    path = directory / name
    results.write_netcdf(results.modes_dataset(result), path, overwrite=True)
    return path


def test_writers_refuse_to_overwrite_unless_asked(tmp_path, fem):
    fan = fan_diagram(symblade.princeton_blade("II"), np.linspace(0, 6, 3), 8, 2)
    writers = {"modes.csv": lambda p, **kw: results.write_modes_csv(fem, p, **kw),
               "modes.nc": lambda p, **kw: results.write_netcdf(results.modes_dataset(fem), p, **kw),
               "fan.csv": lambda p, **kw: results.write_fan_csv(fan, p, **kw)}
    for name, write in writers.items():
        path = tmp_path / name
        path.write_text("precious")
        with pytest.raises(results.ResultsFileExists, match=f"{path} exists.*overwrite=True"):
            write(path)
        assert path.read_text() == "precious"
        write(path, overwrite=True)
        assert path.read_text() != "precious" if name.endswith("csv") else path.stat().st_size > 100
    assert leftovers(tmp_path) == []
    assert issubclass(results.ResultsFileExists, SymbladeError)
    assert issubclass(results.ResultsFileExists, FileExistsError)


def test_a_write_failing_midway_leaves_the_old_file_intact(tmp_path, fem, monkeypatch):
    csv_path, nc_path = tmp_path / "modes.csv", _netcdf(tmp_path, fem)
    results.write_modes_csv(fem, csv_path)
    old_csv, old_nc = csv_path.read_bytes(), nc_path.read_bytes()
    real_rows = results._modes_csv_rows

    def rows_then_fail(result, kind):
        for k, row in enumerate(real_rows(result, kind)):
            if k == 5:
                raise OSError(28, "No space left on device")
            yield row

    monkeypatch.setattr(results, "_modes_csv_rows", rows_then_fail)
    with pytest.raises(OSError, match="No space left"):
        results.write_modes_csv(fem, csv_path, overwrite=True)

    import xarray as xr

    def half_written(self, path, **kwargs):
        with open(path, "wb") as handle:
            handle.write(b"CDF\x01" + b"\0" * 64)
        raise RuntimeError("disk full while writing")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", half_written)
    with pytest.raises(RuntimeError, match="disk full"):
        results.write_netcdf(results.modes_dataset(fem), nc_path, overwrite=True)
    assert csv_path.read_bytes() == old_csv and nc_path.read_bytes() == old_nc
    assert leftovers(tmp_path) == []  # no temporary file left behind
    # and a new file that fails is not created at all
    with pytest.raises(RuntimeError):
        results.write_netcdf(results.modes_dataset(fem), tmp_path / "new.nc")
    assert not (tmp_path / "new.nc").exists() and leftovers(tmp_path) == []


def test_an_unwritable_place_names_the_target(tmp_path, fem):
    missing = tmp_path / "no" / "such" / "dir" / "modes.csv"
    with pytest.raises(FileNotFoundError) as caught:
        results.write_modes_csv(fem, missing)
    assert caught.value.filename == str(missing)


def test_written_file_has_ordinary_permissions(tmp_path, fem):
    path = tmp_path / "modes.csv"
    results.write_modes_csv(fem, path)
    umask = os.umask(0)
    os.umask(umask)
    assert path.stat().st_mode & 0o777 == 0o666 & ~umask


def _cut(tmp_path, fem, edit, name="cut.csv"):
    path = tmp_path / "full.csv"
    results.write_modes_csv(fem, path, overwrite=True)
    lines = path.read_text().splitlines(keepends=True)
    target = tmp_path / name
    target.write_text("".join(edit(lines)))
    return target


N_STATIONS = 9  # 8 elements


@pytest.mark.parametrize("edit,message", [
    (lambda lines: lines[:2 + 3 * N_STATIONS], r"holds 3 of the 4 modes its first line declares"),
    (lambda lines: lines[:-4], r"mode 4 has 5 of the 9 stations"),
    (lambda lines: lines[:7] + lines[8:], r"mode 1 has 8 of the 9 stations .*a deleted row"),
    (lambda lines: lines[:-1] + [lines[-1][:-12]], r"incomplete last line"),
    (lambda lines: lines[:-1] + [lines[-1].rsplit(",", 3)[0] + "\n"], r"15 fields, expected 18"),
    (lambda lines: lines[:5] + [lines[5].replace(",", ",x", 1)] + lines[6:], r"line 6: .*x"),
    (lambda lines: lines[:5] + [lines[4]] + lines[6:], r"line 6: mode 1 at station .* second"),
    (lambda lines: [lines[0].replace("n_modes=4", "n_modes=three")] + lines[1:],
     r"line 1: n_modes missing or not an integer"),
    (lambda lines: [lines[0].replace("kind=fem", "kind=multibody")] + lines[1:],
     r"line 2: header .* does not match a multibody modes file \(the header of a fem result\)"),
    (lambda lines: [lines[0].replace("n_modes=4", "n_modes=99999999999999")] + lines[1:],
     r"holds 4 of the 99999999999999 modes"),  # (at once: no list of the missing ones)
    (lambda lines: [lines[0].replace("rotor_speed_hz=", "rotor_speed_hz=nan#")] + lines[1:],
     r"line 1: rotor_speed_hz must be a finite number"),
    (lambda lines: lines[:5] + [lines[5].rsplit(",", 1)[0] + ",nan\n"] + lines[6:],
     r"line 6: the station and the mode shape's values must be finite"),
    (lambda lines: lines[1:2], r"no rows after the header"),
    (lambda lines: [], r"empty file"),
])
def test_incomplete_or_damaged_csv_is_rejected_naming_the_file(tmp_path, fem, edit, message):
    path = _cut(tmp_path, fem, edit)
    with pytest.raises(InputFileError, match=message) as caught:
        results.read_modes_csv(path)
    assert str(caught.value).startswith(f"{path}: ")


def test_multibody_rows_under_the_finite_element_header_are_rejected(tmp_path, multibody):
    path = tmp_path / "mixed.csv"
    results.write_modes_csv(multibody, path)
    lines = path.read_text().splitlines(keepends=True)
    fem_header = ",".join(results._modes_header("fem")) + "\r\n"
    path.write_text("".join([fem_header] + lines[2:]))  # the old writer's layout
    with pytest.raises(InputFileError, match=r"line 2: 14 fields, expected 18"):
        results.read_modes_csv(path)


def test_a_file_without_the_first_line_is_read_and_checked(tmp_path, fem):
    path = _cut(tmp_path, fem, lambda lines: lines[1:])
    back = results.read_modes_csv(path)
    assert np.array_equal(back["mode_shapes"], fem.mode_shapes) and back["kind"] == "fem"
    path = _cut(tmp_path, fem, lambda lines: lines[1:7] + lines[8:])
    with pytest.raises(InputFileError, match="mode 1 has 8 of the 9 stations"):
        results.read_modes_csv(path)


def test_missing_file_is_an_input_file_error(tmp_path):
    for reader in (results.read_modes_csv, results.read_netcdf):
        with pytest.raises(InputFileError, match=f"{tmp_path / 'absent'}: "):
            reader(tmp_path / "absent")


def test_corrupted_or_truncated_netcdf_is_one_clean_error(tmp_path, fem):
    data = _netcdf(tmp_path, fem).read_bytes()
    damaged = {"header": data[:10], "early": data[:100], "half": data[:len(data) // 2],
               "last bytes": data[:-8], "scribbled": data[:200] + b"x" * 60 + data[260:],
               "not netcdf": b"mode,frequency_hz\n1,2\n"}
    for name, content in damaged.items():
        path = tmp_path / "damaged.nc"
        path.write_bytes(content)
        with pytest.raises(InputFileError, match=r"not a readable NetCDF file") as caught:
            results.read_netcdf(path)
        assert str(caught.value).startswith(f"{path}: "), name
        assert caught.value.__suppress_context__ and caught.value.__cause__ is None, name


def test_netcdf_layout_is_checked(tmp_path, fem):
    dataset = results.modes_dataset(fem)
    path = tmp_path / "x.nc"
    results.write_netcdf(dataset.drop_vars("shape_imag"), path)
    with pytest.raises(InputFileError, match="without the variable 'shape_imag'"):
        results.read_netcdf(path)
    results.write_netcdf(dataset.isel(mode=slice(0, 3)), path, overwrite=True)
    with pytest.raises(InputFileError, match="holds 3 modes, its attributes declare 4"):
        results.read_netcdf(path)
    results.write_netcdf(dataset[["frequency_hz"]].assign_attrs(symblade_kind="other"), path,
                         overwrite=True)
    with pytest.raises(InputFileError, match="not a symblade modes or fan dataset"):
        results.read_netcdf(path)

"""The command line's output files: results printed first, existing files kept without --force,
an unwritable output one line on stderr and exit code 2."""
import re
import subprocess
import sys

import pytest

from symblade import results
from symblade.cli import main
from symblade.kernel_cache import COMPILING_NOTE
from symblade.io.blade_toml import example_blade_path

MODES = ["modes", str(example_blade_path("II")), "--rotor-speed", "6", "--modes", "4",
         "--elements", "16"]
FAN = ["fan", str(example_blade_path("IV")), "--to", "4", "--steps", "3", "--modes", "3",
       "--elements", "8", "--threads", "1"]


PROGRESS_LINE = re.compile(r"^[\w ]+: \d+/\d+ \w+, [\d.]+ s$")  # symblade.analysis.progress


def one_line(err):
    """The one line of stderr besides the progress lines and the compiling note."""
    lines = [line for line in err.strip().splitlines()
             if line != COMPILING_NOTE and not PROGRESS_LINE.match(line)]
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


@pytest.mark.parametrize("option", ["--csv", "--netcdf"])
def test_modes_keeps_an_existing_file_without_force(tmp_path, capsys, option):
    path = tmp_path / "out.file"
    path.write_text("precious")
    assert main([*MODES, option, str(path)]) == 2
    captured = capsys.readouterr()
    assert one_line(captured.err) == f"symblade modes: {path} exists (use --force to replace it)"
    assert "1. Lag" in captured.out and "3.29" in captured.out  # the results came first
    assert path.read_text() == "precious"
    assert main([*MODES, option, str(path), "--force"]) == 0
    assert f"wrote {path}" in capsys.readouterr().out
    if option == "--csv":
        assert len(results.read_modes_csv(path)["frequency_hz"]) == 4
    else:
        assert results.read_netcdf(path).sizes["mode"] == 4


def test_modes_reports_an_unwritable_path(tmp_path, capsys):
    missing = tmp_path / "no" / "such" / "modes.csv"
    directory = tmp_path / "a-directory"
    directory.mkdir()
    good = tmp_path / "modes.nc"
    assert main([*MODES, "--csv", str(missing), "--netcdf", str(good)]) == 2
    captured = capsys.readouterr()
    assert one_line(captured.err) == f"symblade modes: cannot write {missing}: No such file or directory"
    assert "1. Lag" in captured.out and f"wrote {good}" in captured.out  # the other file is written
    assert main([*MODES, "--csv", str(directory), "--force"]) == 2
    assert one_line(capsys.readouterr().err).startswith(f"symblade modes: cannot write {directory}: ")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a-directory", "modes.nc"]


def test_fan_prints_first_and_keeps_existing_files(tmp_path, capsys):
    table, plot = tmp_path / "fan.csv", tmp_path / "fan.png"
    table.write_text("precious")
    assert main([*FAN, "--csv", str(table), "--plot", str(plot)]) == 2
    captured = capsys.readouterr()
    assert one_line(captured.err) == f"symblade fan: {table} exists (use --force to replace it)"
    assert "branches over" in captured.out and f"wrote {plot}" in captured.out
    assert table.read_text() == "precious" and plot.stat().st_size > 10000
    assert main([*FAN, "--csv", str(table), "--plot", str(plot), "--force"]) == 0
    assert table.read_text().startswith("rotor_speed_hz,branch")


def test_fan_reports_an_unknown_image_format(tmp_path, capsys):
    plot = tmp_path / "fan.nosuchformat"
    assert main([*FAN, "--plot", str(plot)]) == 2
    line = one_line(capsys.readouterr().err)
    assert line.startswith(f"symblade fan: cannot write {plot}: ") and "not supported" in line
    assert list(tmp_path.iterdir()) == []  # no temporary file left behind


def test_paper_reports_an_unusable_output_directory(tmp_path, capsys):
    occupied = tmp_path / "a-file"
    occupied.write_text("")
    assert main(["paper", "--out", str(occupied), "--tables", "6", "--no-figures"]) == 2
    assert one_line(capsys.readouterr().err).startswith(f"symblade paper: cannot write {occupied}")


def test_no_traceback_from_the_installed_command(tmp_path):
    missing = tmp_path / "missing" / "modes.csv"
    done = subprocess.run([sys.executable, "-m", "symblade", *MODES, "--csv", str(missing)],
                          capture_output=True, text=True)
    assert done.returncode == 2 and "1. Lag" in done.stdout
    assert one_line(done.stderr) == f"symblade modes: cannot write {missing}: No such file or directory"


def test_an_output_that_is_the_input_or_another_output_is_refused(tmp_path, capsys):
    """Even with --force: the blade file would be replaced by the results, or the first output
    by the second."""
    blade = tmp_path / "blade.toml"
    blade.write_text(example_blade_path("II").read_text())
    modes = [MODES[0], str(blade), *MODES[2:]]
    assert main([*modes, "--csv", str(blade), "--force"]) == 2
    assert one_line(capsys.readouterr().err) == \
        f"symblade modes: {blade} is the input file; nothing written"
    assert blade.read_text() == example_blade_path("II").read_text()
    both = tmp_path / "out.file"
    assert main([*modes, "--csv", str(both), "--netcdf", str(both), "--force"]) == 2
    assert one_line(capsys.readouterr().err) == \
        f"symblade modes: {both} is given for two outputs; nothing written"
    assert not both.exists()

"""Rotor speeds in rpm on the command line, a fan's default range from the blade, and a fan that
meets a divergence (stiffness no longer positive definite) stopping there with a warning."""
import re

import numpy as np
import pytest

import symblade
from symblade.analysis import guards
from symblade.analysis.modal import system_matrices
from symblade.cli import main
from symblade.errors import InputError, SymbladeWarning
from symblade.io.blade_toml import example_blade_path

TOML = str(example_blade_path("II"))


def _frequencies(out: str) -> list:
    return [line.split()[1] for line in out.splitlines() if re.match(r"\s+\d+\s+\d", line)]


def test_modes_takes_rpm_and_prints_the_unit_given(capsys):
    assert main(["modes", TOML, "--rpm", "360", "--modes", "4", "--elements", "16"]) == 0
    in_rpm = capsys.readouterr().out
    assert "n = 360 rpm," in in_rpm.splitlines()[0]
    assert main(["modes", TOML, "--rotor-speed", "6", "--modes", "4", "--elements", "16"]) == 0
    in_hz = capsys.readouterr().out
    assert "n = 6 Hz (360 rpm)," in in_hz.splitlines()[0]
    assert _frequencies(in_rpm) == _frequencies(in_hz) and len(_frequencies(in_hz)) == 4


@pytest.mark.parametrize("value", ["nan", "-5", "inf"])
def test_modes_refuses_a_bad_rpm_by_its_name(capsys, value):
    assert main(["modes", TOML, f"--rpm={value}"]) == 2
    assert capsys.readouterr().err.startswith("symblade modes: --rpm must be")


def test_fan_default_range_ends_where_1p_meets_the_lowest_frequency(capsys):
    lowest = symblade.solve(symblade.read_blade_file(TOML).blade, 0.0, 8, 1).frequencies_hz[0]
    assert main(["fan", TOML, "--rpm", "--steps", "3", "--elements", "8", "--modes", "2",
                 "--threads", "1"]) == 0
    out = capsys.readouterr().out
    assert f"up to {lowest * 60:.4g} rpm" in out
    header = next(line for line in out.splitlines() if line.strip().startswith("branch"))
    assert header.split()[-2] == f"{lowest * 60:.3g}"  # the table's last speed [rpm]


@pytest.fixture(scope="module")
def diverging_blade():
    """The IEA 15 MW st blade straight: its stiffness loses positive definiteness between 1 and
    2 Hz (an independent check: the smallest eigenvalue of the dense stiffness matrix)."""
    blade = symblade.read_blade_file(symblade.data_path("IEA_15MW_RWT_Blade_st_noFPM.st")).blade
    matrices = guards.checked_assemble(blade, 16, 3)
    lowest = {n: np.linalg.eigvalsh(system_matrices(matrices, n)[2].toarray())[0]
              for n in (1.0, 2.0)}
    assert lowest[1.0] > 0 > lowest[2.0]
    return blade


def test_a_fan_stops_at_a_divergence(diverging_blade):
    with pytest.warns(SymbladeWarning, match="not positive definite at 2 Hz.*stops at 1 Hz"):
        fan = symblade.fan_diagram(diverging_blade, [0.0, 1.0, 2.0, 3.0], 16, 3, threads=1)
    assert list(fan.rotor_speeds_hz) == [0.0, 1.0]
    assert fan.frequencies_hz.shape == (2, 3)


def test_a_fan_past_divergence_from_the_start_is_refused(diverging_blade):
    with pytest.raises(InputError, match="past a divergence at the lowest rotor speed, 2 Hz"):
        symblade.fan_diagram(diverging_blade, [2.0, 3.0], 16, 3, threads=1)


@pytest.mark.parametrize("command, example", [
    (["modes", TOML], "symblade modes FILE --rpm 9.6"),
    (["elastodyn", TOML], "symblade elastodyn FILE --rpm 9.6"),
    (["report", TOML], "symblade report FILE --rpm 9.6"),
    (["blades"], "symblade blades --rpm 9.6"),
    (["operating", "DTU_10MW_RWT.htc"], "symblade operating FILE.htc --rpm 9.6")])
def test_a_bare_rpm_says_what_to_write(capsys, command, example):
    """`--rpm` without its number (the rotor speed on every command but fan) is refused before
    any file is read, with an example to copy and the speed used without it."""
    with pytest.raises(SystemExit) as stop:
        main([*command, "--rpm"])
    last = capsys.readouterr().err.splitlines()[-1]
    assert stop.value.code == 2 and "expected one argument" not in last
    assert last.startswith(f"symblade {command[0]}: error: argument --rpm: give the rotor speed "
                           f"[rpm] after it, e.g. `{example}`; without --rpm: ")
    with pytest.raises(SystemExit):  # the file read as the speed: named as what --rpm takes
        main([command[0], "--rpm", *command[1:]] if len(command) > 1 else [*command, "--rpm=x"])
    assert "argument --rpm: takes a rotor speed [rpm], e.g. --rpm 9.6; got" in \
        capsys.readouterr().err

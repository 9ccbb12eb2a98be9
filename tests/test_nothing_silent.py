"""Failures stated, not silent: resource guards before a solve, the eigen-solvers' fallback chain,
and clear errors in place of tracebacks from deep inside."""
import dataclasses
import math
import shutil
import time
import warnings

import pytest

import symblade
from symblade import InputError, SymbladeError, SymbladeWarning
from symblade.io.blade_toml import BladeFileError, read_blade
from symblade.io.bmodes import BModesFileError, read_bmodes
from symblade.io.hawc2 import HAWC2FileError, read_hawc2_st
from symblade.linalg import resources

BMI = symblade.data_path("blades/Test01_nonunif_blade.bmi")
SECTIONS = symblade.data_path("blades/blade_sec_props.dat")


def _soft_torsion(case):
    """The paper's blade with a near-zero GJ and no stiffness moments: under rotation nothing
    but the propeller moment stiffens its twist, so its torsion modes cluster at the propeller
    frequency (with the rectangle's moments the tension's trapeze term N k_A^2 would stiffen
    and spread them)."""
    blade = symblade.princeton_blade(case)
    return dataclasses.replace(blade, section=dataclasses.replace(
        blade.section, GJ=1e-3, stiffness_third_moments=(0.0,) * 4,
        stiffness_fourth_moments=(0.0,) * 5))


# --- resource guards -------------------------------------------------------------------------

def test_a_million_elements_is_refused_at_once_with_the_estimate():
    start = time.perf_counter()
    with pytest.raises(InputError, match=r"sparse eigen-solve of 10000000 degrees of freedom "
                                         r"needs about [\d.]+ GiB.*more than the memory limit"):
        symblade.solve(symblade.princeton_blade("IV"), 0.0, n_elements=10**6)
    assert time.perf_counter() - start < 5.0


def test_dense_at_600_elements_is_refused(monkeypatch):
    monkeypatch.setenv(resources.ENVIRONMENT, "8G")
    with pytest.raises(InputError, match=r"dense eigen-solve of 6000 degrees of freedom .* "
                                         r"memory limit of 8 GiB"):
        symblade.solve(symblade.princeton_blade("I"), 0.0, n_elements=600, method="dense")


def test_memory_limit_argument_overrides_and_is_checked():
    blade = symblade.princeton_blade("I")
    with pytest.raises(InputError, match="memory limit of 1 MiB"):
        symblade.solve(blade, 0.0, n_elements=64, memory_limit=2**20)
    assert symblade.solve(blade, 0.0, n_elements=8, n_modes=3, memory_limit=math.inf)
    with pytest.raises(InputError, match="memory_limit must be a positive number"):
        symblade.solve(blade, 0.0, n_elements=8, n_modes=3, memory_limit=-1)


def test_bad_environment_limit_is_named(monkeypatch):
    monkeypatch.setenv(resources.ENVIRONMENT, "lots")
    with pytest.raises(InputError, match=resources.ENVIRONMENT):
        symblade.solve(symblade.princeton_blade("I"), 0.0, n_elements=8, n_modes=3)


def test_the_memory_model_bounds_the_measured_peaks():
    # peaks measured above the baseline (ru_maxrss, the paper's blade): the model stays above them
    measured = [("sparse", 10240, 18, 86.9e6), ("sparse", 20480, 40, 301.7e6),
                ("sparse", 81920, 18, 460.7e6), ("dense", 1000, 18, 318.5e6),
                ("dense", 2000, 18, 1261.8e6), ("general", 500, 18, 64.4e6)]
    for method, n, n_modes, peak in measured:
        estimate = resources.estimate(n, n_modes, method).bytes
        assert peak < estimate < 4 * peak, (method, n, estimate, peak)


def test_statics_of_ten_million_elements_are_refused_at_once_with_the_estimate():
    start = time.perf_counter()
    with pytest.raises(InputError, match=r"static_equilibrium with n_elements=10000000: the "
                                         r"geometrically exact statics of 120000000 values need "
                                         r"about [\d.]+ GiB.*more than the memory limit"):
        symblade.static_equilibrium(symblade.princeton_blade("IV"), 6.0, 10**7)
    assert time.perf_counter() - start < 5.0
    with pytest.raises(InputError, match="memory limit of 1 MiB"):
        symblade.static_equilibrium(symblade.princeton_blade("IV"), 6.0, 64, memory_limit=2**20)
    with pytest.raises(InputError, match="memory_limit must be a positive number"):
        symblade.static_equilibrium(symblade.princeton_blade("IV"), 6.0, 8, memory_limit=0)


@pytest.mark.parametrize("call", [
    lambda b: symblade.solve(b, 6.0, n_elements=10**6, equilibrium="deformed"),
    lambda b: symblade.fan_diagram(b, [0.0, 6.0], n_elements=10**6, equilibrium="deformed"),
    lambda b: symblade.solve(b, 6.0, n_elements=64, equilibrium="deformed", memory_limit=2**20)])
def test_the_deformed_solve_is_refused_at_once_with_the_estimate(call):
    start = time.perf_counter()
    with pytest.raises(InputError, match=r"equilibrium='deformed' with n_elements=\d+.*the steady "
                                         r"state's statics \(about [\d.]+ [kMGT]iB.*sparse "
                                         r"eigen-solve of \d+ degrees of freedom.*more than the "
                                         r"memory limit"):
        call(symblade.princeton_blade("IV"))
    assert time.perf_counter() - start < 5.0


def test_the_statics_memory_model_bounds_the_measured_peaks():
    # peaks measured above the baseline (ru_maxrss of a fresh process, blade I at 6 Hz)
    from symblade.analysis import guards

    for n_elements, peak in ((2000, 55.4e6), (8000, 227.0e6)):
        estimate = guards.statics_estimate(n_elements).bytes
        assert peak < estimate < 2 * peak, (n_elements, estimate, peak)
    for n_elements, n_modes, peak in ((2000, 18, 242.5e6), (8000, 18, 696.2e6)):
        estimate = guards.check_deformed_resources(n_elements, n_modes, "auto", math.inf).bytes
        assert peak < estimate < 4 * peak, (n_elements, estimate, peak)


def test_modes_about_the_deformed_state_beyond_their_accurate_meshes():
    """Round-off of the nodal tangent: refused above 4096 elements, a warning above 1024 for a
    blade whose tangent is formed (flexible in shear), none for one rigid in shear (the mixed
    tangent)."""
    from symblade.analysis import guards

    blade = symblade.princeton_blade("IV")
    flexible = dataclasses.replace(blade, section=dataclasses.replace(
        blade.section, GA_flap=1e9, GA_lag=1e9))
    start = time.perf_counter()
    with pytest.raises(InputError, match=r"n_elements=4097: at most 4096 elements, as the tangent "
                                         r"about the deformed state of sections flexible in "
                                         r"shear or matrix sections is factorised in nodal "
                                         r"coordinates.*12 % at 100000"):
        symblade.solve(blade, 6.0, 4097, 4, equilibrium="deformed")
    with pytest.raises(InputError, match="at most 4096 elements"):
        symblade.fan_diagram(blade, [0.0, 6.0], n_elements=5000, equilibrium="deformed")
    assert time.perf_counter() - start < 5.0
    with pytest.warns(SymbladeWarning, match=r"n_elements=1025: above 1024 elements the "
                                             r"frequencies lose digits"):
        guards.check_deformed_mesh(1025, flexible)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        guards.check_deformed_mesh(1024, flexible)
        guards.check_deformed_mesh(4096, blade)


# --- the fallback chain ----------------------------------------------------------------------

@pytest.mark.parametrize("case", ["I", "IV"])
def test_near_zero_torsion_stiffness_solves_with_a_warning(case):
    with pytest.warns(SymbladeWarning) as record:
        result = symblade.solve(_soft_torsion(case), 6.0, n_elements=16, n_modes=6)
    assert all(math.isfinite(f) for f in result.frequencies_hz)
    text = " ".join(str(w.message) for w in record)
    if case == "I":  # K positive definite: Lanczos fails on the cluster of torsion modes
        assert result.method == "dense-hermitian"
        assert "sparse eigen-solver did not converge" in text and "Lanczos" in text
    else:  # offsets: past a divergence
        assert result.method == "general-dense"
        assert "stiffness matrix is not positive definite" in text


def test_requested_general_solver_says_so_when_too_large():
    with pytest.raises(SymbladeError, match=r"method='general'") as error:
        symblade.solve(symblade.princeton_blade("I"), 0.0, n_elements=400, method="general")
    assert "divergence" not in str(error.value)


def test_zero_rotary_inertias_are_named_as_the_cause():
    blade = symblade.princeton_blade("I")
    section = dataclasses.replace(blade.section, mass_inertia_flap=0.0, mass_inertia_lag=0.0)
    with pytest.warns(SymbladeWarning, match="mass matrix is not positive definite.*rotary inertia"):
        symblade.solve(symblade.Blade(8.0, section), 0.0, n_elements=8, n_modes=4)


@pytest.mark.parametrize("change", [dict(tip_mass=symblade.TipMass(1e300)), dict(length=1e100),
                                    dict(length=1e-300)])
def test_absurd_scales_give_a_result_or_an_input_error(change):
    blade = dataclasses.replace(symblade.princeton_blade("IV"), **change)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            result = symblade.solve(blade, 6.0, n_elements=8, n_modes=4)
        except InputError as error:
            assert "double precision" in str(error)
        else:
            assert all(math.isfinite(f) for f in result.frequencies_hz)


# --- tracebacks become clear errors ----------------------------------------------------------

def test_overflowing_rectangle():
    with pytest.raises(InputError, match="Section.rectangle.*double precision"):
        symblade.Section.rectangle(chord=1e300, thickness=0.05, young=7e10, shear=2.7e10,
                                   density=2800.0, torsion_coefficient=0.84)


def test_tiny_blade():
    blade = symblade.Blade(length=1e-300, section=symblade.princeton_blade("I").section)
    with pytest.raises(InputError, match="length 1e-300 m"):
        symblade.solve(blade, 0.0, n_elements=8, n_modes=4)


def test_huge_rotor_speed():
    with pytest.raises(InputError, match="rotor_speed_hz=1e\\+200"):
        symblade.solve(symblade.princeton_blade("I"), 1e200, n_elements=8, n_modes=4)


def test_cutting_forces_without_stations():
    with pytest.raises(InputError, match="stations"):
        symblade.cutting_forces(symblade.princeton_blade("I"), 6.0, stations=[])


def test_fan_diagram_without_modes():
    with pytest.raises(InputError, match="n_modes must be a positive integer"):
        symblade.fan_diagram(symblade.princeton_blade("I"), range(3), n_modes=0)


def test_extrapolate_refuses_nan():
    with pytest.raises(InputError, match="f_coarse must be finite"):
        symblade.extrapolate(math.nan, 1, 1)


def _case_with_sections(tmp_path, section_lines, name="props.dat", quote="'"):
    (tmp_path / name).write_text("\n".join(section_lines) + "\n")
    text = open(BMI).read().replace("'blade_sec_props.dat'", f"{quote}{name}{quote}")
    (tmp_path / "case.bmi").write_text(text)
    return tmp_path / "case.bmi"


def test_bmodes_zero_sections(tmp_path):
    lines = open(SECTIONS).read().splitlines()
    lines[1] = "0        n_secs:     number of blade sections"
    with pytest.raises(BModesFileError, match=r"props.dat:2: n_secs must be a whole number"):
        read_bmodes(_case_with_sections(tmp_path, lines))


def test_bmodes_section_file_name_with_a_space(tmp_path):
    lines = open(SECTIONS).read().splitlines()
    case = read_bmodes(_case_with_sections(tmp_path, lines, "blade props.dat"))
    assert case.blade.length == pytest.approx(33.25)
    unquoted = read_bmodes(_case_with_sections(tmp_path, lines, "blade props 2.dat", quote=""))
    assert unquoted.blade == case.blade


@pytest.mark.parametrize("reader, error", [(read_bmodes, BModesFileError),
                                           (read_hawc2_st, HAWC2FileError),
                                           (read_blade, BladeFileError)])
def test_binary_input_files_name_the_file(tmp_path, reader, error):
    path = tmp_path / "blade.bin"
    path.write_bytes(bytes(range(256)) * 4)
    with pytest.raises(error, match="blade.bin: not a text file"):
        reader(path)


def test_binary_section_file_names_the_file(tmp_path):
    shutil.copy(BMI, tmp_path / "case.bmi")
    (tmp_path / "blade_sec_props.dat").write_bytes(b"\xff\xfe\x00\x01" * 100)
    with pytest.raises(BModesFileError, match="blade_sec_props.dat: not a text file"):
        read_bmodes(tmp_path / "case.bmi")

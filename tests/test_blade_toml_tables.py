"""Span-varying sections in blade TOML files ([[section.stations]]): the documented syntax, exact
round trips against the Python SectionTable, and errors that name file, key and value."""
import dataclasses
import re
import warnings

import numpy as np
import pytest

import symblade
from symblade.fem import kernels
from symblade.io import blade_toml
from symblade.io.blade_toml import BladeFileError, blade_toml as to_toml, read_blade

ROOT_KEYS = ("mass_per_length = 30.0\nEA = 7.5e8\nEI_flap = 1.6e5\nEI_lag = 2.5e6\nGJ = 1.4e5\n"
             "mass_inertia_flap = 0.0012\nmass_inertia_lag = 0.021\n")
TIP_KEYS = ("mass_per_length = 25.0\nEA = 6.9e8\nEI_flap = 1.4e5\nEI_lag = 2.3e6\nGJ = 1.2e5\n"
            "mass_inertia_flap = 0.0010\nmass_inertia_lag = 0.019\n")


def _two_stations(tmp_path, root_extra="", tip_extra="", common="", x_tip="8.0", name="b.toml"):
    path = tmp_path / name
    path.write_text(f"[blade]\nlength = 8.0\n[section]\n{common}"
                    f"[[section.stations]]\nx = 0.0\n{ROOT_KEYS}{root_extra}"
                    f"[[section.stations]]\nx = {x_tip}\n{TIP_KEYS}{tip_extra}")
    return path


def _frequencies(blade):
    return symblade.solve(blade, 6.0, n_elements=16, n_modes=8).frequencies_hz


def test_the_documented_example_reads_and_equals_its_python_section_table(tmp_path):
    blocks = re.findall(r"```toml\n(.*?)```", blade_toml.__doc__, re.S)
    table_block = next(b for b in blocks if "[[section.stations]]" in b)
    path = tmp_path / "doc.toml"
    path.write_text(table_block)
    blade = read_blade(path)
    root = symblade.Section(30.0, 7.5e8, 1.6e5, 2.5e6, 1.4e5, 0.0012, 0.021,
                            center_of_gravity=(0.2, 0.1), pitch_deg=12.0)
    tip = symblade.Section(25.0, 6.9e8, 1.4e5, 2.3e6, 1.2e5, 0.0010, 0.019,
                           center_of_gravity=(0.2, 0.1), pitch_deg=0.0)
    python = symblade.Blade(8.0, symblade.SectionTable((0.0, 8.0), (root, tip)))
    assert blade == python
    assert np.array_equal(_frequencies(blade), _frequencies(python))  # exactly


def test_a_real_table_round_trips_exactly_through_a_blade_file(tmp_path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", symblade.SymbladeWarning)  # Test02's tip inertias
        case = symblade.read_bmodes(symblade.data_path("Test02_blade_with_tip_mass.bmi"))
    path = tmp_path / "test02.toml"
    path.write_text(to_toml(case.blade))
    blade = read_blade(path)
    assert blade == case.blade  # 21 stations, tip mass with independent inertias
    ours, theirs = (symblade.solve(b, case.rotor_speed_hz, n_elements=24, n_modes=6)
                    for b in (blade, case.blade))
    assert np.array_equal(ours.frequencies_hz, theirs.frequencies_hz)


def test_uniform_hinged_blades_round_trip(tmp_path):
    blade = symblade.Blade(8.0, symblade.princeton_blade("IV").section, hub_radius=0.4,
                           root=symblade.Root.hinge(flap=True, lag=True, lag_spring=5e3),
                           tip_mass=symblade.TipMass(2.0, (0.0, 0.05, 0.0)))
    path = tmp_path / "hinged.toml"
    path.write_text(to_toml(blade))
    assert read_blade(path) == blade


def test_keys_common_to_every_station_and_a_common_rectangle(tmp_path):
    path = tmp_path / "strip.toml"
    path.write_text("[blade]\nlength = 8.0\n[section]\nshear_center = [0.01, 0.0]\n"
                    "[section.rectangle]\nchord = 0.2\nthickness = 0.05\nyoung = 71.73e9\n"
                    "shear = 26.9e9\ndensity = 2796.0\ntorsion_coefficient = 0.843\n"
                    "[[section.stations]]\nx = 0\npitch_deg = 20.0\n"
                    "[[section.stations]]\nx = 8\npitch_deg = -20.0\n")
    table = read_blade(path).section
    rectangle = symblade.Section.rectangle(0.2, 0.05, 71.73e9, 26.9e9, 2796.0, 0.843,
                                           shear_center=(0.01, 0.0), pitch_deg=20.0)
    assert table.sections[0] == rectangle
    assert table.sections[1].pitch_deg == -20.0 and table.sections[1].EA == rectangle.EA


def test_optional_keys_left_out_at_a_station_take_their_default(tmp_path):
    table = read_blade(_two_stations(tmp_path, root_extra="pitch_deg = 5.0\n")).section
    assert table.sections[0].pitch_deg == 5.0 and table.sections[1].pitch_deg == 0.0


def test_the_section_keys_are_the_declared_constants(tmp_path):
    required, optional = blade_toml.section_keys()
    declared = kernels.declarations().SECTION_CONSTANTS
    assert set(required) | set(optional) == {c["name"] for c in declared}
    assert set(required) == {c["name"] for c in declared if c["default"] is None}
    for key in required:  # each required key is required at every station
        text = _two_stations(tmp_path).read_text()
        tip = text.index("[[section.stations]]\nx = 8.0")
        path = tmp_path / "missing.toml"
        path.write_text(text[:tip] + re.sub(rf"^{key} = .*\n", "", text[tip:], flags=re.M))
        with pytest.raises(BladeFileError, match=rf"missing key section.stations\[1\].{key}\b"):
            read_blade(path)


@pytest.mark.parametrize("value", ['"7.5e8"', "true"])
def test_station_values_of_the_wrong_kind_name_file_station_key_and_value(tmp_path, value):
    path = _two_stations(tmp_path, tip_extra=f"neutral_axis = [0.0, {value}]\n")
    with pytest.raises(BladeFileError, match=rf"b.toml: section.stations\[1\]: "
                                             rf"Section.neutral_axis must be a number, got "):
        read_blade(path)
    path = _two_stations(tmp_path, x_tip=value)
    with pytest.raises(BladeFileError, match=rf"b.toml: section.stations\[1\].x must be a "
                                             rf"number \[m from the root\], got "):
        read_blade(path)
    text = _two_stations(tmp_path).read_text().replace("EI_lag = 2.3e6", f"EI_lag = {value}")
    path.write_text(text)
    with pytest.raises(BladeFileError, match=rf"section.stations\[1\]: Section.EI_lag must be a "
                                             rf"number, got ('7.5e8'|True)"):
        read_blade(path)


@pytest.mark.parametrize("x_tip, message", [
    ("0.0", r"section.stations\[1\].x must increase along the span: 0.0 after "
            r"section.stations\[0\].x = 0.0"),
    ("-1.0", r"section.stations\[1\].x must increase along the span: -1.0 after"),
    ("7.5", r"section.stations\[1\].x = 7.5 must be the tip, blade.length = 8.0"),
])
def test_stations_must_run_from_root_to_tip(tmp_path, x_tip, message):
    with pytest.raises(BladeFileError, match=message):
        read_blade(_two_stations(tmp_path, x_tip=x_tip))


@pytest.mark.parametrize("text, message", [
    ("[section]\nstations = 3\n", "section.stations must be an array of tables"),
    ("[[section.stations]]\nx = 0.0\n" + ROOT_KEYS, "needs at least two stations"),
    ("[section]\nGJ = 1.0\n[[section.stations]]\nx = 0.0\n" + ROOT_KEYS +
     "[[section.stations]]\nx = 8.0\n" + TIP_KEYS,
     r"section.stations\[0\].GJ is also given in \[section\]"),
    ("[[section.stations]]\n" + ROOT_KEYS + "[[section.stations]]\nx = 8.0\n" + TIP_KEYS,
     r"missing key section.stations\[0\].x"),
    ("[[section.stations]]\nx = 0.5\n" + ROOT_KEYS + "[[section.stations]]\nx = 8.0\n" + TIP_KEYS,
     r"section.stations\[0\].x must be 0 \(the root\), got 0.5"),
    ("[[section.stations]]\nx = 0.0\nspan = 1\n" + ROOT_KEYS + "[[section.stations]]\nx = 8.0\n"
     + TIP_KEYS, r"unknown key section.stations\[0\].span"),
])
def test_table_errors_name_the_key(tmp_path, text, message):
    path = tmp_path / "bad.toml"
    path.write_text("[blade]\nlength = 8.0\n" + text)
    with pytest.raises(BladeFileError, match=message) as error:
        read_blade(path)
    assert str(path) in str(error.value)


NONE_DEFAULTS = [c["name"] for c in kernels.declarations().SECTION_CONSTANTS
                 if c["default"] is not None and all(v is None for v in c["default"])]


@pytest.mark.skipif(not NONE_DEFAULTS, reason="no constant declared with a None default")
def test_constants_that_may_be_left_out_are_given_at_every_station_or_at_none(tmp_path):
    given = "".join(f"{key} = 1.0e6\n" for key in NONE_DEFAULTS)
    path = _two_stations(tmp_path, root_extra=given)
    with pytest.raises(BladeFileError, match=rf"section.stations\[1\].{NONE_DEFAULTS[0]} is "
                                             rf"missing but given at section.stations\[0\]"):
        read_blade(path)
    everywhere = read_blade(_two_stations(tmp_path, given, given, name="everywhere.toml"))
    assert all(getattr(section, key) == 1.0e6 for section in everywhere.section.sections
               for key in NONE_DEFAULTS)
    nowhere = read_blade(_two_stations(tmp_path, name="nowhere.toml"))
    assert all(getattr(section, key) is None for section in nowhere.section.sections
               for key in NONE_DEFAULTS)
    assert read_blade(tmp_path / "nowhere.toml") == read_blade(
        _write(tmp_path / "again.toml", to_toml(nowhere)))  # None is written as left out


def _write(path, text):
    path.write_text(text)
    return path


def test_the_readme_example_reads(tmp_path):
    from pathlib import Path

    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    block = next(b for b in re.findall(r"```toml\n(.*?)```", readme, re.S)
                 if "[[section.stations]]" in b)
    path = tmp_path / "readme.toml"
    path.write_text(block)
    table = read_blade(path).section
    assert table.stations == (0.0, 8.0) and table.sections[1].center_of_gravity == (0.2, 0.1)


def test_a_matrix_section_is_not_written_as_a_blade_file():
    classic = dataclasses.replace(symblade.princeton_blade("IV").section, GA_flap=1.0e8,
                                  GA_lag=1.0e8)
    section = classic.to_matrix_section()
    with pytest.raises(symblade.InputError, match="blade_toml: Blade.section is a MatrixSection"):
        to_toml(symblade.Blade(8.0, section))

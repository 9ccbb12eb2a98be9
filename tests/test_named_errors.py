"""Bad input is an InputError (a SymbladeError) naming the field and the value, never an
OverflowError, TypeError or bare ValueError from inside; the command line answers with one line;
readers refuse what they cannot read unambiguously and read what they can (Latin-1)."""
import contextlib
import dataclasses
import io
import re

import numpy as np
import pytest

import symblade
from symblade import InputError, mbs
from symblade.cli import main
from symblade.io.blade_toml import BladeFileError, read_blade
from symblade.io.elastodyn import ElastoDynFileError
from symblade.io.hawc2 import HAWC2FileError, read_hawc2_st
from symblade.io.windio import WindIOFileError, read_windio
from symblade.kernel_cache import COMPILING_NOTE
from symblade.linalg.gyroscopic import solve_gyroscopic

BIG = 10**400  # an integer past the range of double precision (1.8e308)
IV_TOML = symblade.data_path("princeton_IV.toml")
ELASTODYN = symblade.data_path("blades/IEA-15-240-RWT_ElastoDyn_blade.dat")


@pytest.fixture(scope="module")
def blade():
    return symblade.princeton_blade("IV")


@pytest.mark.parametrize("make, field", [
    (lambda b: symblade.Blade(BIG, b.section), "Blade.length"),
    (lambda b: symblade.Blade(8.0, b.section, hub_radius=BIG), "Blade.hub_radius"),
    (lambda b: symblade.Blade(8.0, b.section, precone_deg=-BIG), "Blade.precone_deg"),
    (lambda b: dataclasses.replace(b.section, EI_flap=BIG), "Section.EI_flap"),
    (lambda b: dataclasses.replace(b.section, center_of_gravity=(BIG, 0)),
     "Section.center_of_gravity"),
    (lambda b: symblade.Section.rectangle(chord=BIG, thickness=0.05, young=7e10, shear=2.7e10,
                                          density=2796, torsion_coefficient=0.8),
     "Section.rectangle.chord"),
    (lambda b: symblade.TipMass(BIG), "TipMass.mass"),
    (lambda b: symblade.TipMass(1.0, inertia=(BIG, 0, 0, 0, 0, 0)), "TipMass.inertia"),
    (lambda b: symblade.Root(flap=BIG), "Root.flap"),
    (lambda b: symblade.SectionTable((0, BIG), (b.section, b.section)), "SectionTable.stations"),
    (lambda b: symblade.MatrixSection(np.full((6, 6), BIG, dtype=object), np.eye(6)),
     "MatrixSection.stiffness"),
    (lambda b: symblade.MatrixSection(np.eye(6), np.eye(6), BIG), "MatrixSection.pitch_deg"),
    (lambda b: symblade.ReferenceAxis([[0, 0, 0], [BIG, 0, 0]]), "ReferenceAxis.points"),
    (lambda b: symblade.solve(b, BIG, 4, 3), "rotor_speed_hz"),
    (lambda b: symblade.static_equilibrium(b, BIG, 4), "rotor_speed_hz"),
    (lambda b: symblade.static_equilibrium(b, 0.0, 4, tip_force=(BIG, 0, 0)), "tip_force"),
    (lambda b: symblade.fan_diagram(b, [0, BIG], 4, 3), "rotor_speeds_hz"),
    (lambda b: symblade.sweep(b, [BIG], 4, 3), "rotor_speeds_hz"),
    (lambda b: mbs.solve(b, BIG, 4, 3), "rotor_speed_hz"),
])
def test_integers_past_double_precision_are_refused_by_name(blade, make, field):
    with pytest.raises(InputError, match=re.escape(field) + r".* must be .*(finite|number)"):
        make(blade)


def test_integers_past_double_precision_in_toml_and_windio(tmp_path):
    text = IV_TOML.read_text()
    for old, key in (("length = 8.0", "Blade.length"), ("density = 2796.0", "density")):
        path = tmp_path / "blade.toml"
        path.write_text(text.replace(old, f"{old.split(' =')[0]} = {BIG}"))
        with pytest.raises(BladeFileError, match=f"{path}: .*{key} must be finite, got an "
                                                 "integer of 401 digits"):
            read_blade(path)
    yaml = symblade.data_path("IEA-15-240-RWT.yaml").read_text()
    lines = yaml.splitlines()
    number = next(i for i, line in enumerate(lines) if "twist:" in line) + 1  # its grid
    lines[number] = re.sub(r"\[0\.0,", f"[0.0, {BIG},", lines[number], count=1)
    path = tmp_path / "blade.yaml"
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(WindIOFileError, match=r"blade.yaml:\d+: .*grid\[1\] must be a finite "
                                              "number"):
        read_windio(path).blade


def test_a_rotor_speed_whose_square_overflows_is_refused_by_the_statics(blade):
    with pytest.raises(InputError, match=r"rotor_speed_hz=1e\+160 is out of range: \(2 pi "
                                         r"Omega\)\^2 overflows double precision"):
        symblade.static_equilibrium(blade, 1e160, 4)


@pytest.mark.parametrize("keyword, value, message", [
    ("mac_threshold", "a", "mac_threshold must be a number in (0, 1), got 'a'"),
    ("mac_threshold", True, "mac_threshold must be a number in (0, 1), got True"),
    ("mac_threshold", float("nan"), "mac_threshold must be a number in (0, 1), got nan"),
    ("max_halvings", -1, "max_halvings must be a non-negative integer, got -1"),
    ("max_halvings", 2.5, "max_halvings must be a non-negative integer, got 2.5"),
])
def test_fan_options_of_the_wrong_kind(blade, keyword, value, message):
    with pytest.raises(InputError, match=re.escape(message)):
        symblade.fan_diagram(blade, [0.0, 1.0], 4, 3, **{keyword: value})


def test_more_modes_than_degrees_of_freedom_names_the_count_asked(blade):
    message = (r"n_modes must be between 1 and 40 \(the degrees of freedom of n_elements=4, "
               r"order=3\), got 1000")
    with pytest.raises(InputError, match=message):
        symblade.solve(blade, 0.0, 4, 1000)
    with pytest.raises(InputError, match=message):  # not 1004: the fan's spare modes
        symblade.fan_diagram(blade, [0.0, 1.0], 4, 1000)
    with pytest.raises(InputError, match=r"n_modes=1000 is more than the 48 free values of "
                                         r"n_elements=4 about the deformed state"):
        symblade.fan_diagram(blade, [0.0, 1.0], 4, 1000, equilibrium="deformed")
    # as many branches as the mesh has: the spare modes shrink to fit
    assert symblade.fan_diagram(blade, [0.0, 1.0], 1, 6, order=1).frequencies_hz.shape == (2, 6)
    with pytest.raises(InputError, match="n_bodies must be a positive integer, got 0"):
        mbs.solve(blade, 0.0, 0, 3)
    eye = np.eye(3)
    with pytest.raises(InputError, match=r"n_modes must be between 1 and 3 .*got 4"):
        solve_gyroscopic(eye, 0 * eye, eye, 4)


def _cli(argv):
    """(exit code, stdout, stderr) of the command line run in this process."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main([str(a) for a in argv])
    return code, out.getvalue(), err.getvalue()


@pytest.mark.parametrize("command", ["modes", "fan"])
def test_statics_not_converged_is_one_line_on_the_command_line(command):
    extra = ["--rotor-speed", "20"] if command == "modes" else ["--to", "20", "--steps", "2",
                                                                "--threads", "1"]
    code, _, err = _cli([command, IV_TOML, "--equilibrium", "deformed", "--elements", "8",
                         "--modes", "2", *extra])
    # besides the progress lines of the speeds solved before (a log's: symblade.analysis.progress)
    # and the one compile note of a process that compiles
    lines = [line for line in err.splitlines() if not re.match(r"^[\w ]+: \d+/\d+ \w+, ", line)
             and line != COMPILING_NOTE]
    assert code == 2 and len(lines) == 1
    assert lines[0].startswith(f"symblade {command}: static equilibrium not found: Newton failed")


def test_elastodyn_tables_that_cannot_be_a_directory(tmp_path):
    occupied = tmp_path / "tables"
    occupied.write_text("a file")
    out = tmp_path / "shapes.dat"
    base = ["elastodyn", ELASTODYN, "--length", "117", "--elements", "24", "--modes", "6"]
    code, stdout, err = _cli([*base, "--tables", occupied, "--out", out])
    assert code == 2 and out.exists() and f"wrote {out}" in stdout  # the rest is written
    assert err == f"symblade elastodyn: cannot make the --tables directory {occupied}: not a " \
                  "directory\n"
    code, _, err = _cli([*base, "--tables", occupied / "sub"])
    assert code == 2 and err == (f"symblade elastodyn: cannot make the --tables directory "
                                 f"{occupied / 'sub'}: Not a directory\n")
    assert occupied.read_text() == "a file"


def test_elastodyn_rpm_is_named_as_rpm():
    code, _, err = _cli(["elastodyn", ELASTODYN, "--length", "117", "--rpm", "nan"])
    assert code == 2 and err == ("symblade elastodyn: --rpm must be a finite rotor speed >= 0 "
                                 "[rpm], got nan\n")
    code, _, err = _cli(["elastodyn", ELASTODYN, "--length", "117", "--rpm", "1e200"])
    assert code == 2 and "--rotor-speed" not in err and err.startswith(
        "symblade elastodyn: --rpm/60=1.6666666666666667e+198 is out of range")


def test_a_hawc2_set_defined_twice_is_refused_by_name(tmp_path):
    lines = symblade.data_path("blades/DTU_10MW_RWT_Blade_st.dat").read_text().splitlines()
    start = next(i for i, line in enumerate(lines) if line.split()[:1] == ["$1"])
    count = int(lines[start].split()[1])
    path = tmp_path / "twice.st"
    path.write_text("\n".join(lines + lines[start:start + count + 1]) + "\n")
    with pytest.raises(HAWC2FileError, match=rf"twice.st:{len(lines) + 1}: sub-set \$1 of main "
                                             rf"set #1 is defined a second time \(first at line "
                                             rf"{start + 1}\)"):
        read_hawc2_st(path)


def test_the_elastodyn_reader_reads_latin_1_and_names_binary_files(tmp_path):
    text = ELASTODYN.read_text()
    latin = tmp_path / "latin.dat"
    # a comment with a degree sign and an accent, saved by an editor in Latin-1
    latin.write_bytes(text.replace("IEA 15 MW Offshore Reference Turbine",
                                   "IEA 15 MW, twist in \u00b0, r\u00e9f\u00e9rence")
                      .encode("latin-1"))
    # against the same file in UTF-8 beside it (the shipped one sits beside its main file,
    # which gives the hub radius and precone)
    utf8 = tmp_path / "utf8.dat"
    utf8.write_text(text)
    assert symblade.read_elastodyn(latin, length=117.0) == \
        symblade.read_elastodyn(utf8, length=117.0)
    binary = tmp_path / "binary.dat"
    binary.write_bytes(text.encode() + b"\0\x01\x02")
    with pytest.raises(ElastoDynFileError, match=r"binary.dat: not a text file \(it holds binary "
                                                 r"data\); expected a blade file \(ElastoDyn\)"):
        symblade.read_elastodyn(binary, length=117.0)


@pytest.mark.parametrize("name", ["princeton_IV.toml", "blades/IEA-15-240-RWT.yaml",
                                  "blades/DTU_10MW_RWT_Blade_st.dat"])
def test_a_byte_order_mark_is_no_part_of_an_input_file(tmp_path, name):
    from symblade.io.formats import read_blade_file

    source = symblade.data_path(name)
    marked = tmp_path / source.name
    marked.write_bytes(b"\xef\xbb\xbf" + source.read_bytes())
    assert read_blade_file(str(marked)).blade == read_blade_file(str(source)).blade

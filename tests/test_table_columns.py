"""Every table reader counts the values of a row exactly: a number split in two (``0.086`` typed
``0.0 86``) or a value missing would shift the later columns of the row into the wrong fields,
so the row is refused with the file, the line, and the expected and found counts.  Each case
edits one row of a shipped file; the unedited file is read by the readers' own tests."""
import re
import shutil

import pytest

import symblade
from symblade.io.beamdyn import BeamDynFileError, read_beamdyn_stations, read_primary_axis
from symblade.io.bmodes import BModesFileError, read_bmodes
from symblade.io.elastodyn import ElastoDynFileError, read_properties
from symblade.io.hawc2 import HAWC2FileError, read_st_sets
from symblade.io.hawc2_htc import HTCFileError, read_hawc2_htc


def _edited(folder, name, line, edit, companions=()):
    """A copy of the shipped file ``name`` in ``folder`` with ``edit(tokens)`` applied to the
    tokens of its 1-based ``line`` (the companion files copied beside it)."""
    lines = symblade.data_path(name).read_text().splitlines()
    lines[line - 1] = "  ".join(edit(lines[line - 1].split()))
    path = folder / name
    path.write_text("\n".join(lines) + "\n")
    for companion in companions:
        shutil.copy(symblade.data_path(companion), folder / companion)
    return path


def _split(index):
    """The token at ``index`` typed with a blank after its first three characters."""
    return lambda tokens: (tokens[:index] + [tokens[index][:3], tokens[index][3:]]
                           + tokens[index + 1:])


def _drop(index):
    return lambda tokens: tokens[:index] + tokens[index + 1:]


CASES = ("a value too many", "a value missing")


def _line_of(name, pattern):
    lines = symblade.data_path(name).read_text().splitlines()
    return next(n for n, text in enumerate(lines, 1) if re.search(pattern, text))


def test_the_bmodes_row_of_the_report(tmp_path):
    """0.086 (cg_offst of the fourth station) typed 0.0 86: read shifted, the shear centre was
    -86 m and the first frequency 1.29 Hz instead of 1.78."""
    line = _line_of("blade_sec_props.dat", r"^0\.10526 ")
    props = _edited(tmp_path, "blade_sec_props.dat", line,
                    lambda t: [("0.0 86" if token == "0.086" else token) for token in t])
    shutil.copy(symblade.data_path("Test01_nonunif_blade.bmi"), tmp_path)
    assert "0.0 86" in props.read_text()
    with pytest.raises(BModesFileError, match=rf"blade_sec_props.dat:{line}: expected 13 values "
                                              r"\(the columns of the header on line 4\), found 14"):
        read_bmodes(tmp_path / "Test01_nonunif_blade.bmi")


@pytest.mark.parametrize("edit, found", [(_split(4), 14), (_drop(12), 12)], ids=CASES)
def test_bmodes_rows_hold_exactly_the_header_columns(tmp_path, edit, found):
    line = _line_of("blade_sec_props.dat", r"^0\.42105 ")
    _edited(tmp_path, "blade_sec_props.dat", line, edit)
    shutil.copy(symblade.data_path("Test01_nonunif_blade.bmi"), tmp_path)
    with pytest.raises(BModesFileError,
                       match=rf"blade_sec_props.dat:{line}: expected 13 values .* found {found}$"):
        read_bmodes(tmp_path / "Test01_nonunif_blade.bmi")


@pytest.mark.parametrize("edit, found", [(_split(3), 7), (_drop(5), 5)], ids=CASES)
def test_elastodyn_rows_hold_exactly_the_header_columns(tmp_path, edit, found):
    name = "IEA-15-240-RWT_ElastoDyn_blade.dat"
    line = _line_of(name, r"^\s*BlFract") + 5
    path = _edited(tmp_path, name, line, edit)
    with pytest.raises(ElastoDynFileError, match=rf"{name}:{line}: 6 columns expected \(the header "
                                                 rf"on line {line - 5}: BlFract PitchAxis .*\), "
                                                 rf"found {found}$"):
        read_properties(path)
    with pytest.raises(ElastoDynFileError, match=rf"{name}:{line}: 6 columns expected"):
        symblade.read_elastodyn(path, length=117.0)


@pytest.mark.parametrize("edit, found", [(_split(1), 5), (_drop(3), 3)], ids=CASES)
def test_beamdyn_key_points_hold_exactly_four_values(tmp_path, edit, found):
    name = "IEA-15-240-RWT_BeamDyn.dat"
    line = _line_of(name, r"^\s*kp_xr") + 4
    path = _edited(tmp_path, name, line, edit)
    with pytest.raises(BeamDynFileError, match=rf"{name}:{line}: a key point reads the 4 values "
                                               rf"kp_xr kp_yr kp_zr initial_twist, found {found}"):
        read_primary_axis(path)


@pytest.mark.parametrize("edit, found", [(_split(2), 7), (_drop(5), 5)], ids=CASES)
def test_beamdyn_matrix_rows_hold_exactly_six_values(tmp_path, edit, found):
    name = "IEA-15-240-RWT_BeamDyn_blade.dat"
    line = _line_of(name, "DISTRIBUTED PROPERTIES") + 4  # the third row of the first stiffness
    path = _edited(tmp_path, name, line, edit)
    with pytest.raises(BeamDynFileError, match=rf"{name}:{line}: row 3 of the stiffness matrix of "
                                               rf"station eta = 0.0 must hold 6 numbers, got "
                                               rf"{found}"):
        read_beamdyn_stations(path)


@pytest.mark.parametrize("edit, found", [(_split(3), 20), (_drop(7), 18)], ids=CASES)
def test_hawc2_st_rows_hold_exactly_their_layout(tmp_path, edit, found):
    name = "DTU_10MW_RWT_Blade_st.dat"
    line = _line_of(name, r"^\$1 ") + 4
    path = _edited(tmp_path, name, line, edit)
    with pytest.raises(HAWC2FileError, match=rf"{name}:{line}: 19 columns expected \(classic: r, "
                                             rf".*\), got {found}$"):
        read_st_sets(path)


@pytest.mark.parametrize("edit, found", [(_split(3), 6), (_drop(4), 4)], ids=CASES)
def test_htc_c2_def_sections_hold_exactly_five_values(tmp_path, edit, found):
    name = "IEA_15MW_RWT_WTG_bodies_noFPM.htc"
    line = _line_of(name, r"^\s*sec\s+5\s+-1\.344445e-01")
    path = _edited(tmp_path, name, line, lambda t: edit(t[:-1] + [t[-1].rstrip(";")]) + [";"],
                   companions=("IEA_15MW_RWT_Blade_st_noFPM.st",))
    with pytest.raises(HTCFileError, match=rf"{name}:{line} \(block 'c2_def of main_body blade1'\)"
                                           rf": sec needs exactly 5 values \(number, x, y, z, "
                                           rf"twist\), found {found}"):
        read_hawc2_htc(path)

"""symblade.read_hawc2_htc on the DTU 10 MW model file, on edited copies of it and on small
hand-written models; oracles: the numbers printed in the file, read_hawc2_st, a polyline."""
import math
import shutil
import warnings

import numpy as np
import pytest

import symblade
from symblade.io.hawc2_htc import HTCFileError

HTC = symblade.data_path("DTU_10MW_RWT.htc")
ST = symblade.data_path("DTU_10MW_RWT_Blade_st.dat")


def test_the_dtu_10mw_blade_axis():
    axis = symblade.read_hawc2_htc(HTC)
    assert axis.sections.shape == (27, 4)
    assert axis.hub_radius == pytest.approx(2.8)
    assert axis.cone_deg == pytest.approx(2.5)
    assert axis.st_set == (1, 1) and not axis.fpm
    assert axis.st_file is not None and axis.st_file.samefile(ST)
    assert axis.st_filename == "./data/DTU_10MW_RWT_Blade_st.dat"
    # sec 27: -8.98940E-02 -3.33685E+00 8.63655E+01 3.42796E+00 (sec 1 at y = 7.006e-05)
    np.testing.assert_allclose(axis.positions[-1], [86.3655, -0.0898940, -3.33685 - 7.006e-5])
    assert axis.prebend == pytest.approx(-3.33692, abs=1e-5)
    assert axis.twist_deg[0] == -14.5 and axis.twist_deg[-1] == 3.42796
    # the arc length: above the chords' polyline, by less than a centimetre
    polyline = np.linalg.norm(np.diff(axis.positions, axis=0), axis=1).sum()
    assert polyline <= axis.length < polyline + 0.01
    assert np.all(np.diff(axis.arc_length) > 0)


def test_the_blade_of_the_axis_carries_the_curve_and_the_twist():
    axis = symblade.read_hawc2_htc(HTC)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        blade = axis.blade()  # "auto": the DTU st file's r runs to the tip's z
    assert blade.section.stations == axis.blade(st_radius="z").section.stations
    straight = symblade.read_hawc2_st(ST)
    assert blade.hub_radius == pytest.approx(2.8)
    assert blade.precone_deg == pytest.approx(-2.5)  # upwind cone, flap axis downwind
    assert blade.length == pytest.approx(axis.length, rel=1e-12)
    np.testing.assert_allclose(blade.axis.points, axis.positions, atol=1e-12)
    np.testing.assert_array_equal(blade.axis.twist_deg, axis.twist_deg)
    # the sections keep their structural pitch (the twist is the axis'), each at the arc length
    # where the axis reaches the station's r along its span coordinate (st_radius="z")
    assert [s.pitch_deg for s in blade.section.sections] == \
        [s.pitch_deg for s in straight.section.sections]
    radii = np.array(straight.section.stations)
    stations = np.array(blade.section.stations)
    np.testing.assert_allclose(blade.axis.positions(stations[:-1])[:, 0], radii[:-1], atol=1e-9)
    assert stations[0] == 0.0 and np.all(np.diff(stations) > np.diff(radii) * (1 - 1e-12))
    for a, b in zip(blade.section.sections, straight.section.sections):
        assert (a.EI_flap, a.shear_center, a.mass_per_length) == \
            (b.EI_flap, b.shear_center, b.mass_per_length)


def test_a_copied_body_and_its_hub():
    axis = symblade.read_hawc2_htc(HTC, body="blade2")
    np.testing.assert_array_equal(axis.sections, symblade.read_hawc2_htc(HTC).sections)
    assert axis.hub_radius == pytest.approx(2.8) and axis.cone_deg == pytest.approx(2.5)


def _edited(tmp_path, old, new, count=1):
    text = HTC.read_text()
    assert old in text
    path = tmp_path / "model.htc"
    path.write_text(text.replace(old, new, count))
    return path


@pytest.mark.parametrize("old, new, expected", [
    ("sec\t5\t-5.41282E-02", "sec\t5\t-5.41x82E-02",
     r"model\.htc:131 \(block 'c2_def of main_body blade1'\): sec values .* must be numbers"),
    ("sec\t9\t-3.99194E-01\t-4.88317E-03\t1.50100E+01",
     "sec\t9\t-3.99194E-01\t-4.88317E-03\t1.00100E+01",
     r"model\.htc:135 \(c2_def of main_body blade1\): z must increase"),
    ("nsec 27 ;", "nsec 28 ;", r"model\.htc:125 \(c2_def of main_body blade1\): nsec 28 "
                               r"announces 28 sections, the block has 27"),
    ("     end c2_def ;                                 \n   end main_body;\n;\n  begin main_body;"
     "\n    name           blade2",
     "   end main_body;\n;\n  begin main_body;\n    name           blade2",
     r"model\.htc:154: 'end main_body' closes block 'c2_def' opened at line 125"),
    ("      set 1 1 ;                set subset", "      set 1 1                 set subset",
     r"model\.htc:123 \(in block 'timoschenko_input'\): a command must end with ';'"),
])
def test_a_broken_htc_names_file_line_and_block(tmp_path, old, new, expected):
    """Lines of the DTU file: 123 set, 125 begin c2_def, 131 sec 5, 135 sec 9, 154 end c2_def."""
    path = _edited(tmp_path, old, new)
    with pytest.raises(HTCFileError, match=expected):
        symblade.read_hawc2_htc(path)


def test_a_file_of_another_kind_is_said_not_to_be_an_htc_file(tmp_path):
    path = tmp_path / "blade.htc"
    path.write_text("====== BModes v3.00 Main Input File ======\nblade\n")
    with pytest.raises(HTCFileError, match=r"blade\.htc:1 .*not a HAWC2 htc file\? its first "
                                           "command must end with ';', got '====== BModes"):
        symblade.read_hawc2_htc(path)


def test_an_unclosed_block_and_an_unknown_body_are_named(tmp_path):
    path = tmp_path / "model.htc"
    path.write_text(HTC.read_text().replace("end new_htc_structure;", ";"))
    with pytest.raises(HTCFileError, match="block 'new_htc_structure' opened at line 15 is never "
                                           "closed"):
        symblade.read_hawc2_htc(path)
    with pytest.raises(HTCFileError, match="no main_body named 'blade9' .*blade1"):
        symblade.read_hawc2_htc(HTC, body="blade9")
    assert issubclass(HTCFileError, symblade.InputFileError)


def test_the_st_file_is_found_or_given(tmp_path):
    shutil.copy(HTC, tmp_path / "alone.htc")
    axis = symblade.read_hawc2_htc(tmp_path / "alone.htc")
    assert axis.st_file is None
    with pytest.raises(HTCFileError, match=r"st file './data/DTU_10MW_RWT_Blade_st\.dat' .* "
                                           "give st_file="):
        axis.blade()
    given = symblade.read_hawc2_htc(tmp_path / "alone.htc", st_file=ST)
    assert given.blade(st_radius="z").length == pytest.approx(axis.length)
    (tmp_path / "htc").mkdir()
    (tmp_path / "data").mkdir()
    shutil.copy(HTC, tmp_path / "htc" / "model.htc")
    shutil.copy(ST, tmp_path / "data" / "DTU_10MW_RWT_Blade_st.dat")  # HAWC2's folder layout
    found = symblade.read_hawc2_htc(tmp_path / "htc" / "model.htc")
    assert found.st_file.samefile(tmp_path / "data" / "DTU_10MW_RWT_Blade_st.dat")


STRAIGHT = """; a straight blade without orientation
begin new_htc_structure;
  begin main_body;
    name        blade1 ;
    begin timoschenko_input ;
      filename ./DTU_10MW_RWT_Blade_st.dat;
      set 1 1 ;
    end timoschenko_input;
    begin c2_def;
      nsec 3;
      sec 1 0.0 0.0 0.0 10.0 ;
      sec 2 0.0 0.0 40.0 0.0 ;
      sec 3 0.0 0.0 86.366 -10.0 ;
    end c2_def ;
  end main_body;
end new_htc_structure;
"""


def test_a_straight_axis_reads_without_a_warning(tmp_path):
    path = tmp_path / "straight.htc"
    path.write_text(STRAIGHT)
    shutil.copy(ST, tmp_path / ST.name)
    axis = symblade.read_hawc2_htc(path)
    assert axis.hub_radius is None and axis.cone_deg is None
    assert axis.length == pytest.approx(86.366, rel=1e-14)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        blade = axis.blade()
    assert blade.hub_radius == 0.0 and blade.precone_deg == 0.0
    assert blade.length == pytest.approx(86.366, rel=1e-14)
    assert blade.axis.straight is False  # straight, but twisted
    straight = symblade.read_hawc2_st(ST)
    r = straight.section.stations[10]
    assert blade.axis.twist_at(r)[0] == pytest.approx(10.0 - 10.0 * r / 40.0, rel=1e-12)
    assert blade.section.sections[10].pitch_deg == straight.section.sections[10].pitch_deg
    assert math.isclose(blade.section.stations[10], r, rel_tol=1e-12)

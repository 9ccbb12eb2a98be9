"""Readers for BModes and HAWC2 files, each on a real file, and their errors."""
import numpy as np
import pytest

import symblade
from symblade.io.bmodes import BModesFileError, bmodes_discretisation, read_bmodes
from symblade.io.hawc2 import HAWC2FileError, read_hawc2_st
from symblade.reports.real_blades import data_path, reference_frequencies

BMI = data_path("Test01_nonunif_blade.bmi")
ST = data_path("DTU_10MW_RWT_Blade_st.dat")


def test_bmodes_sample_is_read_with_its_conventions():
    case = read_bmodes(BMI)
    blade = case.blade
    assert case.rotor_speed_hz == pytest.approx(1.0)  # 60 rpm
    assert blade.hub_radius == 1.75 and blade.length == pytest.approx(33.25)
    table = blade.section
    assert len(table.stations) == 21 and table.stations[-1] == pytest.approx(33.25)
    root, tip = table.sections[0], table.sections[-1]
    assert root.mass_per_length == pytest.approx(1447.607) and root.pitch_deg == pytest.approx(11.1)
    assert tip.EI_lag == pytest.approx(7.87e6) and tip.GJ == pytest.approx(0.18e6)
    # chordwise offsets, positive toward the trailing edge in BModes
    assert tip.center_of_gravity == pytest.approx((-0.22, 0.0))
    assert tip.shear_center == pytest.approx((-0.098, 0.0))
    # edge inertia about the reference axis in the file, about M in symblade
    assert tip.mass_inertia_lag == pytest.approx(0.747 - 11.353 * 0.22**2)


def test_bmodes_sample_matches_bmodes_on_its_own_discretisation():
    case = read_bmodes(BMI)
    reference = reference_frequencies("bmodes_test01")
    ours = symblade.solve(bmodes_discretisation(case), case.rotor_speed_hz, 100, len(reference),
                          coriolis=False).frequencies_hz
    # BModes has no bending rotary inertia and its own element; 12 modes within 1.2 %
    assert np.all(np.abs(ours / reference - 1) < 0.012)
    assert np.all(np.abs(ours[:2] / reference[:2] - 1) < 1e-3)


def test_bmodes_errors_name_file_line_and_field(tmp_path):
    text = BMI.read_text()
    bad = tmp_path / "bad.bmi"
    bad.write_text(text.replace("60.0      rot_rpm", "sixty     rot_rpm"))
    (tmp_path / "blade_sec_props.dat").write_text(data_path("blade_sec_props.dat").read_text())
    with pytest.raises(BModesFileError, match=r"bad.bmi:7: rot_rpm must be a number, got 'sixty'"):
        read_bmodes(bad)
    bad.write_text(text.replace("0.        precone", "2.5       precone"))
    assert read_bmodes(bad).blade.precone_deg == 2.5
    bad.write_text(text.replace("0.        ixy_tip", "0.3       ixy_tip"))
    with pytest.raises(BModesFileError, match="ixy_tip = 0.3: products of inertia"):
        read_bmodes(bad)
    props = data_path("blade_sec_props.dat").read_text()
    (tmp_path / "blade_sec_props.dat").write_text(props.replace("0.10526  11.100", "0.01000  11.100"))
    bad.write_text(text)
    with pytest.raises(BModesFileError, match="sec_loc must increase"):
        read_bmodes(bad)
    (tmp_path / "blade_sec_props.dat").write_text(props.replace("axial_stff", "axial_stif"))
    with pytest.raises(BModesFileError, match="missing column 'axial_stff'"):
        read_bmodes(bad)
    with pytest.raises(BModesFileError, match="cannot read"):
        read_bmodes(tmp_path / "missing.bmi")
    (tmp_path / "blade_sec_props.dat").write_text(props)
    locations = "0.  0.08  0.16  0.24  0.32  0.40  0.48  0.56  0.64  0.72  0.80  0.90   1.0"
    for changed, message in ((locations.replace("0.24", "0.16"), r"bad.bmi:48: el_loc must "
                                                                  r"increase, got 0.16 after 0.16"),
                             (locations.replace("1.0", "0.95"), r"bad.bmi:48: the last el_loc "
                                                                  r"must be 1, got 0.95"),
                             (locations.replace("0.  ", "0.1 "), r"the first el_loc must be 0")):
        bad.write_text(text.replace(locations, changed))
        with pytest.raises(BModesFileError, match=message):
            read_bmodes(bad)
    bad.write_text(text.replace("12        nselt", "0         nselt"))
    with pytest.raises(BModesFileError, match=r"bad.bmi:46: nselt must be a positive integer"):
        read_bmodes(bad)


def test_bmodes_negative_values_are_values_not_comment_lines(tmp_path):
    """A line starting with "-" is a divider only where it is not a number: a negative pitch,
    precone or rotor speed is read, and every field after it stays on its own line."""
    (tmp_path / "blade_sec_props.dat").write_text(data_path("blade_sec_props.dat").read_text())
    path = tmp_path / "negative.bmi"
    path.write_text(BMI.read_text().replace("0.        precone", "-2.5      precone")
                    .replace("0.        bl_thp", "-5.       bl_thp"))
    case = read_bmodes(path)
    assert case.blade.precone_deg == -2.5 and case.rotor_speed_hz == pytest.approx(1.0)
    # the pitch is each section's bl_thp + str_tw: 5 deg less than the file's own
    original = read_bmodes(BMI).blade.section.sections
    assert [s.pitch_deg for s in case.blade.section.sections] == pytest.approx(
        [s.pitch_deg - 5.0 for s in original])
    assert case.element_locations == read_bmodes(BMI).element_locations


def test_fortran_exponents_and_a_spaced_marker_read_as_the_files_themselves(tmp_path):
    """HAWC2 reads its st file with Fortran's list-directed input, so 1.0D+03 is a number there;
    BeamDyn's DISTRIBUTED PROPERTIES marker is found whatever the white space between its
    words.  Each edited copy gives the original's blade."""
    st = tmp_path / "blade_st.dat"
    st.write_text(ST.read_text().replace("E+", "D+").replace("E-", "D-"))
    assert read_hawc2_st(st).section == read_hawc2_st(ST).section
    blade_file = data_path("IEA-15-240-RWT_BeamDyn_blade.dat")
    spaced = tmp_path / blade_file.name  # beside a copy of its primary file
    spaced.write_text(blade_file.read_text().replace("DISTRIBUTED PROPERTIES",
                                                     "DISTRIBUTED\t  PROPERTIES"))
    primary = data_path("IEA-15-240-RWT_BeamDyn.dat")
    (tmp_path / primary.name).write_text(primary.read_text())
    assert symblade.read_beamdyn(spaced) == symblade.read_beamdyn(blade_file)
    with pytest.raises(symblade.InputFileError, match="no-folder.*cannot read"):
        symblade.read_beamdyn(tmp_path / "no-folder" / "blade.dat", length=117.0)


def test_hawc2_st_file_is_read_as_a_straight_blade():
    blade = read_hawc2_st(ST)
    assert blade.length == pytest.approx(86.366) and len(blade.section.stations) == 51
    root = blade.section.sections[0]
    assert root.mass_per_length == pytest.approx(1189.5105466400)
    assert root.EI_flap == pytest.approx(1.2612377674200e10 * 4.9056946702000)
    stiff = read_hawc2_st(ST, 1, 2)  # the stiff sub-set
    assert stiff.section.sections[0].EI_flap > 1e6 * root.EI_flap


def test_hawc2_blade_frequencies_near_hawcstab2():
    blade = read_hawc2_st(ST)
    reference = reference_frequencies("dtu10mw")
    result = symblade.solve(blade, 0.0, 64, 3)
    assert list(result.labels) == ["1. Flap", "1. Lag", "2. Flap"]
    # the st file alone: a straight, untwisted axis (the curved blade of the htc file is
    # tests/test_dtu10mw_hawcstab2.py), Timoshenko: the first flap 0.8 %, first edge 1.8 %,
    # second flap 0.5 % above HAWCStab2, the edge modes stiffer without the twist's coupling
    assert np.all(np.abs(result.frequencies_hz / reference[:3] - 1) < 0.02)


def test_hawc2_errors_name_file_line_and_field(tmp_path):
    lines = ST.read_text().splitlines()
    bad = tmp_path / "bad_st.dat"
    with pytest.raises(HAWC2FileError, match=r"no set #1 \$3 \(available: #1 \$1, #1 \$2\)"):
        read_hawc2_st(ST, 1, 3)
    broken = list(lines)
    broken[6] = broken[6].replace("2.01520E+00", "2.0152O+00")
    bad.write_text("\n".join(broken))
    with pytest.raises(HAWC2FileError, match=r"bad_st.dat:7: column r must be a number"):
        read_hawc2_st(bad)
    broken = list(lines)
    broken[6] = "\t".join(broken[6].split()[:10])
    bad.write_text("\n".join(broken))
    with pytest.raises(HAWC2FileError, match=r"bad_st.dat:7: 19 columns expected"):
        read_hawc2_st(bad)
    broken = list(lines)
    broken[6], broken[7] = broken[7], broken[6]
    bad.write_text("\n".join(broken))
    with pytest.raises(HAWC2FileError, match="r must increase"):
        read_hawc2_st(bad)


def test_blades_report_command(tmp_path):
    from symblade.cli import main

    out = tmp_path / "blades.md"
    assert main(["blades", "--out", str(out)]) == 0
    text = out.read_text()
    assert "BModes sample blade" in text and "DTU 10 MW" in text


TEST02 = data_path("Test02_blade_with_tip_mass.bmi")


def test_bmodes_tip_inertias_that_make_no_rigid_body_are_read_with_a_warning():
    with pytest.warns(symblade.SymbladeWarning) as caught:
        case = read_bmodes(TEST02)
    message = str(caught[0].message)
    assert "Test02_blade_with_tip_mass.bmi:19" in message  # the tip_mass line
    assert "ixx_tip = 10, iyy_tip = 1.75, izz_tip = 2.5" in message
    assert "triangle inequality" in message
    assert "lag = 9.9 > torsion + flap = 2.4 + 1.75 = 4.15" in message  # about the c.g.
    tip = case.blade.tip_mass
    assert not tip.physical and tip.mass == 40.0
    assert tip.inertia[:3] == pytest.approx((2.5 - 40 * 0.05**2, 1.75, 10.0 - 40 * 0.05**2))


def test_bmodes_tip_inertias_that_make_no_rigid_body_are_refused_when_strict():
    with pytest.raises(BModesFileError, match=r"Test02_blade_with_tip_mass.bmi:19: the tip mass "
                       r"and its inertias .* do not make a rigid body: .*triangle inequality.*"
                       r"Izz = 9.9 > Ixx \+ Iyy"):
        read_bmodes(TEST02, strict=True)
    with pytest.raises(symblade.InputError, match="strict must be True or False, got 'yes'"):
        read_bmodes(TEST02, strict="yes")


def test_bmodes_rigid_tip_inertias_read_without_warning(tmp_path):
    import warnings

    (tmp_path / "blade_sec_props.dat").write_text(data_path("blade_sec_props.dat").read_text())
    path = tmp_path / "tip.bmi"
    path.write_text(TEST02.read_text().replace("10.0      ixx_tip", "4.0       ixx_tip"))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert read_bmodes(path, strict=True).blade.tip_mass.physical


def test_bmodes_tip_mass_of_independent_inertias_keeps_the_mass_matrix_positive_definite():
    from symblade.fem.assembly import assemble

    with pytest.warns(symblade.SymbladeWarning):
        case = read_bmodes(TEST02)
    mass = assemble(case.blade, 16).Ms.toarray()
    assert np.linalg.eigvalsh(mass).min() > 0
    # at rest a tip mass only adds kinetic energy: every frequency of the blade goes down
    n = 12
    with_tip = symblade.solve(case.blade, 0.0, 32, n).frequencies_hz
    without = symblade.solve(read_bmodes(BMI).blade, 0.0, 32, n).frequencies_hz
    assert np.all(with_tip < without) and np.all(np.isfinite(with_tip))


def test_bmodes_tip_mass_is_read(tmp_path):
    text = data_path("Test02_blade_with_tip_mass.bmi").read_text()
    (tmp_path / "blade_sec_props.dat").write_text(data_path("blade_sec_props.dat").read_text())
    path = tmp_path / "tip.bmi"
    path.write_text(text.replace("10.0      ixx_tip", "4.0       ixx_tip"))
    tip = read_bmodes(path).blade.tip_mass
    assert tip.mass == 40.0 and tip.center == pytest.approx((0.0, -0.05, 0.0))
    assert tip.inertia[:3] == pytest.approx((2.5 - 40 * 0.05**2, 1.75, 4.0 - 40 * 0.05**2))


def test_bmodes_tip_mass_case_against_bmodes_on_its_own_discretisation():
    """Test02: BModes carries the tip mass in its mass matrix only, without its centrifugal
    force; symblade carries both.  So the torsion modes, which that force hardly moves, agree
    as for Test01, and the tip mass lowers every mode in both codes, the flap modes less in
    symblade (the tip's tension stiffens them)."""
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", symblade.SymbladeWarning)
        case = read_bmodes(TEST02)
    reference = reference_frequencies("bmodes_test02")
    reference_01 = reference_frequencies("bmodes_test01")
    n = len(reference)
    ours = symblade.solve(bmodes_discretisation(case), case.rotor_speed_hz, 100, n,
                          coriolis=False)
    ours_01 = symblade.solve(bmodes_discretisation(read_bmodes(BMI)), case.rotor_speed_hz, 100,
                             n, coriolis=False).frequencies_hz
    f = ours.frequencies_hz
    torsion = np.array(["Tors" in label for label in ours.labels])
    flap = np.array(["Flap" in label for label in ours.labels])
    assert torsion.sum() == 3 and flap.sum() == 5
    assert np.all(np.abs(f[torsion] / reference[torsion] - 1) < 0.012)
    assert np.all(f < ours_01) and np.all(reference < reference_01)
    assert np.all(f[flap] / ours_01[flap] > reference[flap] / reference_01[flap])

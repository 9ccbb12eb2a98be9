"""The readers of 6x6 section matrices on the IEA 15 MW blade, which the shipped files describe in
four formats: HAWC2 classic and FPM st, BeamDyn, WindIO.  Values "read by eye" are copied from
the file named; every other expected value is computed from another of the files, so that a
wrong axis, sign or reference point in one reader shows as a disagreement between formats."""
import math
import shutil

import numpy as np
import pytest
import yaml

import symblade
from symblade.io.beamdyn import (BeamDynFileError, read_beamdyn_sections,
                                 read_beamdyn_stations)
from symblade.io.formats import detect_format
from symblade.io.hawc2 import (HAWC2FileError, _principal, read_hawc2_sections, read_st_sets)
from symblade.io.section_matrices import moved_to_pitch_axis
from symblade.io.windio import WindIOFileError, read_windio_sections

FPM = symblade.data_path("IEA_15MW_RWT_Blade_st_FPM.st")
CLASSIC = symblade.data_path("IEA_15MW_RWT_Blade_st_noFPM.st")
BEAMDYN = symblade.data_path("IEA-15-240-RWT_BeamDyn_blade.dat")
WINDIO = symblade.data_path("IEA-15-240-RWT.yaml")


@pytest.fixture(scope="module")
def windio():
    return read_windio_sections(WINDIO)


@pytest.fixture(scope="module")
def windio_data():
    with open(WINDIO) as handle:
        return yaml.load(handle, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))


@pytest.fixture(scope="module")
def axis_length(windio):
    """The length of the WindIO reference axis [m], the BeamDyn blade's (its primary file, which
    has the key points, is not shipped)."""
    return windio[0].stations[-1]


def at_point(section, point):
    """The stiffness matrix of a section at ``point`` (eta, zeta) [m from the pitch axis]."""
    return moved_to_pitch_axis(section.stiffness, -point[0], -point[1])


def invariants(section):
    """What does not depend on a format's reference point or frame orientation."""
    tension = section.tension_center
    at_tension = at_point(section, tension)
    bending, vectors = np.linalg.eigh(at_tension[4:, 4:])
    shear = section.shear_center
    return {"EA": section.stiffness[0, 0], "EI_flap": bending[0], "EI_lag": bending[1],
            "GJ": at_point(section, shear)[3, 3], "m": section.mass_per_length,
            "flap": section.mass_inertia_flap,
            # the direction of the flap principal axis in the blade frame [deg, modulo 180]
            "angle": (math.degrees(math.atan2(vectors[1, 0], vectors[0, 0])) + section.pitch_deg),
            "shear_from_tension": np.subtract(shear, tension),
            "gravity_from_tension": np.subtract(section.center_of_gravity, tension)}


def unpitched(point, pitch_deg):
    c, s = math.cos(math.radians(pitch_deg)), math.sin(math.radians(pitch_deg))
    return np.array([point[0] * c - point[1] * s, point[0] * s + point[1] * c])


# -- HAWC2: FPM told from classic by the columns ---------------------------------------------

def test_layouts_are_told_from_the_columns_not_the_name(tmp_path):
    fpm, classic = read_st_sets(FPM), read_st_sets(CLASSIC)
    assert sorted(fpm) == [(1, 1)] and sorted(classic) == [(1, 1), (2, 1)]
    assert {row["layout"] for _, row in fpm[1, 1]} == {"FPM"} and len(fpm[1, 1]) == 26
    assert {row["layout"] for _, row in classic[1, 1]} == {"classic"}
    misnamed = tmp_path / "blade_noFPM_classic.st"
    shutil.copy(FPM, misnamed)
    assert {row["layout"] for _, row in read_st_sets(misnamed)[1, 1]} == {"FPM"}
    assert detect_format(misnamed) == "hawc2"


def test_fpm_spot_values_from_the_file():
    table = read_hawc2_sections(FPM)
    assert len(table.stations) == 26 and table.stations[-1] == pytest.approx(117.17944874363)
    assert type(table.sections[0]).__name__ == "MatrixSection"
    assert table.sources[0].endswith("IEA_15MW_RWT_Blade_st_FPM.st:6")
    root = table.sections[0]
    # read by eye from line 6: m, K33 (axial), pitch; the axial stiffness does not change when the
    # matrix is moved or turned
    assert root.mass_per_length == 3.1265243837780e+03
    assert root.stiffness[0, 0] == pytest.approx(4.6038157334468e+10, rel=1e-14)
    assert root.pitch_deg == -6.0000870286029e+00
    # at the elastic centre the relabelled matrix is K: K11 -> gamma_eta, K66 -> twist
    at_centre = at_point(root, root.tension_center)
    assert at_centre[1, 1] == pytest.approx(6.7269806300528e+09, rel=1e-12)
    assert at_centre[3, 3] == pytest.approx(8.7412309114908e+10, rel=1e-12)
    # K12 (gamma_x, gamma_y) -> (gamma_eta, gamma_zeta), K16 (gamma_x, kappa_z) -> (gamma_eta,
    # kappa_x), K26 -> (gamma_zeta, kappa_x)
    assert at_centre[1, 2] == pytest.approx(-2.2070863839243e+06, rel=1e-9)
    assert at_centre[1, 3] == pytest.approx(-4.0229939372056e+07, rel=1e-9)
    assert at_centre[2, 3] == pytest.approx(-1.5751145000198e+07, rel=1e-9)


def test_fpm_matrices_are_symmetric_and_positive_definite():
    for section in read_hawc2_sections(FPM).sections:
        for matrix in (section.stiffness, section.mass):
            assert np.array_equal(matrix, matrix.T)
            scale = np.sqrt(np.diag(matrix))
            assert np.linalg.eigvalsh(matrix / np.outer(scale, scale)).min() > 0


def test_fpm_and_classic_files_map_to_the_same_section():
    """The two st files of one blade: the FPM matrices, relabelled and moved to C1/2, have the
    classic file's elastic centre, shear centre, bending and torsion stiffnesses and mass
    properties.  The shear centre checks the signs of the shear-torsion entries K16, K26."""
    fpm = read_hawc2_sections(FPM)
    classic = read_hawc2_sections(CLASSIC)
    rows = read_st_sets(CLASSIC)[1, 1]
    assert fpm.stations == classic.stations
    for matrix, plain, (line, row) in zip(fpm.sections, classic.sections, rows):
        pitch = math.radians(row["pitch"])
        assert matrix.pitch_deg == pytest.approx(row["pitch"], abs=1e-6), line
        assert matrix.tension_center == pytest.approx(_principal(row["x_e"], row["y_e"], pitch),
                                                      abs=1e-9)
        assert matrix.shear_center == pytest.approx(_principal(row["x_sh"], row["y_sh"], pitch),
                                                    abs=1e-9)
        at_tension = at_point(matrix, matrix.tension_center)
        assert at_tension[4, 4] == pytest.approx(plain.EI_flap, rel=1e-9)
        assert at_tension[5, 5] == pytest.approx(plain.EI_lag, rel=1e-9)
        assert at_tension[4, 5] == pytest.approx(0.0, abs=1e-9 * plain.EI_lag)  # principal axes
        assert at_point(matrix, matrix.shear_center)[3, 3] == pytest.approx(plain.GJ, rel=1e-9)
        # the classic file's E A is not the FPM file's K33 (E fits the bending stiffnesses, and
        # one modulus per section cannot fit both of a composite section): up to 7.5 % apart
        assert matrix.stiffness[0, 0] == pytest.approx(plain.EA, rel=0.08)
        # shear stiffnesses k G A against K11, K22: up to 5.2 % apart in the files
        at_shear = at_point(matrix, matrix.shear_center)
        assert at_shear[1, 1] == pytest.approx(row["k_x"] * row["G"] * row["A"], rel=0.055)
        assert at_shear[2, 2] == pytest.approx(row["k_y"] * row["G"] * row["A"], rel=0.055)
        assert matrix.mass_per_length == plain.mass_per_length
        # the files' pitch angles differ in their eighth digit (1e-7 deg): 1e-8 m on the offsets
        assert matrix.center_of_gravity == pytest.approx(plain.center_of_gravity, abs=1e-8)
        assert matrix.mass_inertia_flap == pytest.approx(plain.mass_inertia_flap, rel=1e-9)
        assert matrix.mass_inertia_lag == pytest.approx(plain.mass_inertia_lag, rel=1e-9)
        # no product of inertia about the elastic centre (FPM) or about M (classic reader)
        dy, dz = np.subtract(plain.center_of_gravity, plain.neutral_axis)
        assert matrix.mass_product_of_inertia == pytest.approx(
            -plain.mass_per_length * dy * dz, rel=1e-9, abs=1e-9)


def test_a_classic_radius_of_gyration_below_the_offset_names_its_columns(tmp_path):
    """ri_x, ri_y are about the elastic centre: shorter than the centre of gravity's distance
    from it they would give negative section inertias, and the error names the columns."""
    lines = symblade.data_path("DTU_10MW_RWT_Blade_st.dat").read_text().splitlines()
    values = lines[6].split()  # line 7
    lines[6] = "\t".join(values[:2] + ["1.0E+03"] + values[3:])  # x_cg 1 km
    bad = tmp_path / "bad_st.dat"
    bad.write_text("\n".join(lines))
    with pytest.raises(HAWC2FileError, match=r"bad_st.dat:7: column ri_y = 1.76496296044 m, the "
                                             r"radius of gyration about the elastic centre, is "
                                             r"less than the centre of gravity's distance 1000 m"):
        read_hawc2_sections(bad)


def test_fpm_errors_name_file_line_and_column(tmp_path):
    lines = FPM.read_text().splitlines()
    bad = tmp_path / "bad_FPM.st"

    def broken(number, text):
        changed = list(lines)
        changed[number - 1] = text
        bad.write_text("\n".join(changed))

    values = lines[6].split()  # line 7, the second station
    broken(7, "\t".join(values[:29]))
    with pytest.raises(HAWC2FileError, match=r"bad_FPM.st:7: 30 columns expected \(FPM: r, m"):
        read_hawc2_sections(bad)
    broken(7, "\t".join(values[:22] + ["4.4e1O"] + values[23:]))
    with pytest.raises(HAWC2FileError, match=r"bad_FPM.st:7: column K35 must be a number"):
        read_hawc2_sections(bad)
    broken(7, "\t".join(values[:20] + ["-" + values[20]] + values[21:]))  # K33 < 0
    with pytest.raises(HAWC2FileError, match=r"bad_FPM.st:7: the stiffness matrix of columns "
                                             r"K11..K66 must be positive definite: its diagonal "
                                             r"entry \[3,3\]"):
        read_hawc2_sections(bad)
    big = float(values[9]) * 2  # K12 twice K11: not positive definite
    broken(7, "\t".join(values[:10] + [repr(big)] + values[11:]))
    with pytest.raises(HAWC2FileError, match="bad_FPM.st:7: .* not positive definite"):
        read_hawc2_sections(bad)
    broken(6, "\t".join(lines[5].split()[:19]))  # a classic-length first row under the FPM header
    with pytest.raises(HAWC2FileError, match=r"bad_FPM.st:6: the column header on line 4 names "
                                             r"the FPM columns"):
        read_hawc2_sections(bad)


# -- BeamDyn ----------------------------------------------------------------------------------

def test_beamdyn_spot_values_from_the_file(axis_length):
    table = read_beamdyn_sections(BEAMDYN, length=axis_length)
    assert len(table.stations) == 26
    assert table.stations[1] == pytest.approx(0.01 * axis_length)
    assert table.stations[-1] == axis_length
    assert table.sources[0].endswith("IEA-15-240-RWT_BeamDyn_blade.dat:11")
    root = table.sections[0]
    # read by eye from lines 12-24: K33 = EA, K66 = GJ, K11 (x_1 shear) -> gamma_zeta,
    # K22 (x_2 shear) -> gamma_eta, K44 (about x_1) -> kappa_zeta, K55 (about x_2) -> kappa_eta,
    # K34 -> -(Gamma_x, kappa_zeta) coupling sign: x_2 = -eta
    assert root.stiffness[0, 0] == 4.6051081603604736e+10
    assert root.stiffness[3, 3] == 8.7489183048032883e+10
    assert root.stiffness[2, 2] == 6.7403759942007923e+09
    assert root.stiffness[1, 1] == 6.7290887653959208e+09
    assert root.stiffness[5, 5] == 1.4962901263796594e+11
    assert root.stiffness[4, 4] == 1.4972909591641461e+11
    assert root.stiffness[0, 5] == pytest.approx(-1.0924947421434e+09, rel=1e-12)
    assert root.mass_per_length == 3.1274021155424143e+03
    # M16 = -m Y_cm, M26 = m X_cm (lines 19-24): centre of gravity (eta, zeta) = (-Y_cm, X_cm)
    assert root.center_of_gravity == pytest.approx((7.3931954710604941e+01 / 3.1274021155424143e+03,
                                                    -2.3227931035313248e-01 / 3.1274021155424143e+03))
    # the primary file beside it gives the twist: initial_twist 1.55946e+01 deg at the root
    assert root.pitch_deg == -15.5946


def test_beamdyn_and_hawc2_files_describe_the_same_sections(axis_length, windio_data, tmp_path):
    """BeamDyn's frame mapped as (x, eta, zeta) = (x_3, -x_2, x_1): at every station the
    stiffnesses, the principal bending direction and the positions of the shear centre and the
    centre of gravity from the tension centre agree with the HAWC2 FPM file, and the reference
    points differ by (0.5 - pitch_axis) chord along the chord (pitch axis vs half chord).  The
    blade file is read without its primary file, whose twist the st file leaves to the htc."""
    shutil.copy(BEAMDYN, tmp_path / BEAMDYN.name)
    beamdyn = read_beamdyn_sections(tmp_path / BEAMDYN.name, length=axis_length)
    hawc2 = read_hawc2_sections(FPM)
    shape = windio_data["components"]["blade"]["outer_shape_bem"]
    for i, (ours, theirs) in enumerate(zip(beamdyn.sections, hawc2.sections)):
        eta = beamdyn.stations[i] / axis_length
        a, b = invariants(ours), invariants(theirs)
        # the tip section (eta = 1, a 0.5 m chord) differs most between the files: 5.4 % in GJ
        close = 0.06 if eta == 1.0 else 0.005
        for name in ("EA", "EI_flap", "EI_lag", "GJ", "m"):
            assert a[name] == pytest.approx(b[name], rel=close), (eta, name)
        assert a["flap"] == pytest.approx(b["flap"], rel=0.05 if eta == 1.0 else 0.015), eta
        if b["EI_lag"] > 1.2 * b["EI_flap"]:  # principal axes defined (not the round root)
            assert (a["angle"] - b["angle"] + 90) % 180 - 90 == pytest.approx(0.0, abs=0.1), eta
        chord = np.interp(eta, shape["chord"]["grid"], shape["chord"]["values"])
        pitch_axis = np.interp(eta, shape["pitch_axis"]["grid"], shape["pitch_axis"]["values"])
        # largest (2.2 % of the chord) at eta 0.15-0.2, where the files' sections differ most
        for name in ("shear_from_tension", "gravity_from_tension"):
            assert np.hypot(*(a[name] - unpitched(b[name], 0.0))) < 0.025 * chord, (eta, name)
        offset = unpitched(theirs.tension_center, theirs.pitch_deg) - np.array(ours.tension_center)
        assert offset == pytest.approx([(0.5 - pitch_axis) * chord, 0.0], abs=0.01), eta


def test_beamdyn_lag_inertia_is_the_st_files_m_ri_y_squared(axis_length):
    """A difference between the formats, not a reader's: the IEA 15 MW st files' m ri_y^2 is the
    BeamDyn (and WindIO) lag inertia about the centre of gravity, where HAWC2 defines ri_y about
    the elastic centre."""
    beamdyn = read_beamdyn_sections(BEAMDYN, length=axis_length)
    rows = read_st_sets(FPM)[1, 1]
    for section, (line, row) in list(zip(beamdyn.sections, rows))[:-1]:
        assert section.mass_inertia_lag == pytest.approx(row["m"] * row["ri_y"] ** 2,
                                                         rel=0.004), line


def test_beamdyn_primary_file_gives_length_and_twist(tmp_path):
    blade_file = tmp_path / "blade.dat"
    shutil.copy(BEAMDYN, blade_file)
    primary = tmp_path / "primary.dat"
    primary.write_text("\n".join([
        "------- BEAMDYN V1.00.* INPUT FILE --------", "test blade",
        "---------------------- GEOMETRY PARAMETER ----------",
        "1   member_total    - Total number of members (-)",
        "3   kp_total        - Total number of key points (-)",
        "1 3 - Member number; Number of key points in this member",
        "  kp_xr  kp_yr  kp_zr  initial_twist", "  (m)  (m)  (m)  (deg)",
        "0.0 0.0 0.0 10.0", "0.0 0.0 60.0 0.0", "-3.0 0.0 100.0 -4.0",
        "---------------------- MATERIAL PARAMETER ----------",
        '"blade.dat"    BldFile  - Name of file containing properties for blade (quoted string)',
        ""]))
    # the arc length of the spline through the key points (kp_zr, -kp_yr, kp_xr): above their
    # polyline, the kink at the second point rounded (2.3 cm longer)
    axis = symblade.ReferenceAxis([[0.0, 0.0, 0.0], [60.0, 0.0, 0.0], [100.0, 0.0, -3.0]])
    length, second = axis.length, axis.arc_length[1]
    assert 60.0 + math.hypot(3.0, 40.0) < length < 60.0 + math.hypot(3.0, 40.0) + 0.03
    beside = read_beamdyn_sections(blade_file)  # the primary file beside it names the blade file
    given = read_beamdyn_sections(blade_file, primary=primary)
    for table in (beside, given):
        assert table.stations[-1] == pytest.approx(length)
        assert table.sections[0].pitch_deg == -10.0  # IEC twist about -x_3
        assert table.sections[-1].pitch_deg == pytest.approx(4.0)
        # eta = 0.5: 0.5 length along the axis, between the first two key points, the twist
        # linear in the arc length
        middle = table.stations.index(next(s for s in table.stations if s / length > 0.499))
        assert table.sections[middle].pitch_deg == \
            pytest.approx(-10.0 * (1 - 0.5 * length / second))
    longer = read_beamdyn_sections(blade_file, length=120.0)  # the length given wins
    assert longer.stations[-1] == 120.0 and longer.sections[0].pitch_deg == -10.0
    alone = tmp_path / "alone"
    alone.mkdir()
    shutil.copy(BEAMDYN, alone / BEAMDYN.name)
    with pytest.raises(BeamDynFileError, match="does not hold the blade length"):
        read_beamdyn_sections(alone / BEAMDYN.name)
    # a kp_total short of the table's rows read the axis short of its tip, in silence
    primary.write_text(primary.read_text().replace("3   kp_total", "2   kp_total"))
    with pytest.raises(BeamDynFileError, match=r"primary.dat:11: kp_total = 2 key points "
                                               r"announced \(line 5\), but the table goes on"):
        read_beamdyn_sections(blade_file, primary=primary)


def test_beamdyn_errors_name_file_line_and_entry(tmp_path):
    lines = BEAMDYN.read_text().splitlines()
    bad = tmp_path / "bad_blade.dat"

    def broken(number, text):
        changed = list(lines)
        changed[number - 1] = text
        bad.write_text("\n".join(changed))

    row = lines[12].split()  # line 13: row 2 of the root stiffness matrix
    broken(13, "\t".join(["1.0e9"] + row[1:]))
    with pytest.raises(BeamDynFileError, match=r"bad_blade.dat:12: the stiffness matrix of "
                                               r"station eta = 0.0 must be symmetric: \[1,2\] = "
                                               r".* but \[2,1\] = 1000000000.0 \(line 13\)"):
        read_beamdyn_sections(bad, length=117.0)
    broken(13, "\t".join([row[0], "2.65e6x"] + row[2:]))
    with pytest.raises(BeamDynFileError, match=r"bad_blade.dat:13: stiffness matrix entry \[2,2\] "
                                               r"must be a number"):
        read_beamdyn_sections(bad, length=117.0)
    broken(13, "\t".join(row[:5]))
    with pytest.raises(BeamDynFileError, match=r"bad_blade.dat:13: row 2 of the stiffness matrix "
                                               r"of station eta = 0.0 must hold 6 numbers"):
        read_beamdyn_sections(bad, length=117.0)
    mass = lines[18].split()  # line 19: row 1 of the root mass matrix
    broken(19, "\t".join(["-" + mass[0]] + mass[1:]))
    with pytest.raises(BeamDynFileError, match=r"bad_blade.dat:19: the mass matrix of station "
                                               r"eta = 0.0 must be positive definite"):
        read_beamdyn_sections(bad, length=117.0)
    broken(4, "27   station_total    - Number of blade input stations (-)")
    with pytest.raises(BeamDynFileError, match=r"station_total = 27 stations announced \(line 4\)"):
        read_beamdyn_sections(bad, length=117.0)
    broken(24, "")  # the first mass matrix one row short: the next station's eta is read as its row
    with pytest.raises(BeamDynFileError, match=r"bad_blade.dat:26: row 6 of the mass matrix of "
                                               r"station eta = 0.0 must hold 6 numbers, got 1"):
        read_beamdyn_sections(bad, length=117.0)
    with pytest.raises(BeamDynFileError, match="length must be a positive number"):
        read_beamdyn_sections(BEAMDYN, length=-1.0)


# -- WindIO -----------------------------------------------------------------------------------

def test_windio_six_x_six_is_the_beamdyn_file(windio, windio_data):
    """WindIO 1.x six_x_six: the BeamDyn file's matrices digit for digit (upper triangles), on the
    same grid; the sections equal the BeamDyn reader's with the length of the axis."""
    table, axis, twist, version = windio
    assert version == "1" and len(table.stations) == 26
    six = windio_data["components"]["blade"]["elastic_properties_mb"]["six_x_six"]
    upper = np.triu_indices(6)
    raw = read_beamdyn_stations(BEAMDYN)
    assert six["stiff_matrix"]["grid"] == [eta for _, eta, _, _ in raw]
    for i, (_, eta, stiffness, mass) in enumerate(raw):
        assert six["stiff_matrix"]["values"][i] == list(stiffness[upper])
        assert six["inertia_matrix"]["values"][i] == list(mass[upper])
    beamdyn = read_beamdyn_sections(BEAMDYN, length=table.stations[-1])
    assert beamdyn.stations == pytest.approx(table.stations, rel=1e-15)
    for ours, theirs in zip(table.sections, beamdyn.sections):
        scale = np.abs(theirs.stiffness).max()
        assert np.abs(ours.stiffness - theirs.stiffness).max() < 1e-11 * scale
        assert np.array_equal(ours.mass, theirs.mass)


def test_windio_keeps_axis_and_twist(windio):
    table, axis, twist, _ = windio
    assert axis.shape == (26, 3)
    # read by eye: reference_axis x ends at -4.0 (pre-bend), z at 117.0; twist starts at
    # 0.27217629557079365 rad
    assert axis[-1] == pytest.approx([-4.0, 0.0, 117.0])
    assert twist[0] == pytest.approx(math.degrees(0.27217629557079365), rel=1e-14)
    assert table.sections[0].pitch_deg == pytest.approx(-twist[0], rel=1e-14)
    # span along the curved axis: longer than the straight line from root to tip, shorter than
    # the way along z and then x
    assert math.hypot(117.0, 4.0) < table.stations[-1] < 117.0 + 4.0
    assert table.stations[5] / table.stations[-1] == pytest.approx(0.05)


def _v2_from_v1(data):
    """A windIO 2.x document of the v1 data, converted as windIO's v1p0_v2p0.py converts it."""
    blade = data["components"]["blade"]
    six = blade["elastic_properties_mb"]["six_x_six"]
    stiffness = {"grid": six["stiff_matrix"]["grid"]}
    names = [f"K{i + 1}{j + 1}" for i in range(6) for j in range(i, 6)]
    for k, name in enumerate(names):
        stiffness[name] = [row[k] for row in six["stiff_matrix"]["values"]]
    rows = six["inertia_matrix"]["values"]
    inertia = {"grid": six["inertia_matrix"]["grid"], "mass": [r[0] for r in rows],
               "cm_x": [r[10] / r[0] for r in rows], "cm_y": [-r[5] / r[0] for r in rows],
               "i_edge": [r[15] for r in rows], "i_flap": [r[18] for r in rows],
               "i_plr": [r[20] for r in rows], "i_cp": [-r[16] for r in rows]}
    twist = {"grid": six["twist"]["grid"],
             "values": [math.degrees(value) for value in six["twist"]["values"]]}
    return {"windIO_version": "2.0", "components": {
        "hub": {"diameter": data["components"]["hub"]["diameter"],
                "cone_angle": math.degrees(data["components"]["hub"]["cone_angle"])},
        "blade": {"reference_axis": six["reference_axis"], "outer_shape": {"twist": twist},
                  "structure": {"elastic_properties": {"stiffness_matrix": stiffness,
                                                       "inertia_matrix": inertia}}}}}


def test_windio_2_layout_reads_as_the_1_layout(tmp_path, windio, windio_data):
    """No windIO 2.x file of the blade is shipped: the test writes one from the 1.x file."""
    path = tmp_path / "v2.yaml"
    path.write_text(yaml.safe_dump(_v2_from_v1(windio_data)))
    table, axis, twist, version = read_windio_sections(path)
    assert version == "2"
    assert table.stations == windio[0].stations and np.array_equal(axis, windio[1])
    assert twist == pytest.approx(windio[2], rel=1e-14)
    for ours, theirs in zip(table.sections, windio[0].sections):
        assert np.array_equal(ours.stiffness, theirs.stiffness)
        assert np.allclose(ours.mass, theirs.mass, rtol=1e-14, atol=1e-13)
        assert ours.pitch_deg == pytest.approx(theirs.pitch_deg, rel=1e-14)
    # cone_angle in deg in 2.x, toward -z for an upwind rotor (the default), +z downwind
    assert symblade.read_windio(path).blade.precone_deg == pytest.approx(-4.0)
    data = _v2_from_v1(windio_data)
    data["assembly"] = {"rotor_orientation": "Downwind"}
    path.write_text(yaml.safe_dump(data))
    assert symblade.read_windio(path).blade.precone_deg == pytest.approx(4.0)
    # the file's field is named, not the blade's precone_deg derived from it
    data["components"]["hub"]["cone_angle"] = 1e6
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(WindIOFileError, match=r"components.hub.cone_angle.*must lie within "
                                             r"\+-90 deg, got 1000000.0 deg"):
        symblade.read_windio(path)


def test_windio_numbers_as_yaml_1_2_reads_them(tmp_path, windio):
    path = tmp_path / "yaml12.yaml"
    path.write_text(WINDIO.read_text().replace("[6740375994.200792,", "[6.740375994200792e9,", 1))
    assert read_windio_sections(path)[0].sections[0] == windio[0].sections[0]


def test_windio_errors_name_file_line_and_path(tmp_path, windio_data):
    bad = tmp_path / "bad.yaml"
    data = _v2_from_v1(windio_data)
    data["components"]["blade"]["structure"]["elastic_properties"]["stiffness_matrix"]["K34"][3] = "x"
    bad.write_text(yaml.safe_dump(data))
    with pytest.raises(WindIOFileError, match=r"bad.yaml:\d+: components.blade.structure."
                                              r"elastic_properties.stiffness_matrix.K34\[3\] must be "
                                              r"a finite number, got 'x'"):
        read_windio_sections(bad)
    data = _v2_from_v1(windio_data)
    del data["components"]["blade"]["structure"]["elastic_properties"]["inertia_matrix"]["i_cp"]
    bad.write_text(yaml.safe_dump(data))
    with pytest.raises(WindIOFileError, match=r"bad.yaml:\d+: components.blade.structure."
                                              r"elastic_properties.inertia_matrix.i_cp is missing"):
        read_windio_sections(bad)
    data = _v2_from_v1(windio_data)
    data["components"]["blade"]["structure"]["elastic_properties"]["stiffness_matrix"]["K33"][7] = -1.0
    bad.write_text(yaml.safe_dump(data))
    with pytest.raises(WindIOFileError, match=r"bad.yaml:\d+: components.blade.structure.elastic_"
                                              r"properties.stiffness_matrix must give a positive "
                                              r"definite stiffness matrix at grid point 7 \(0.1\): "
                                              r"its diagonal entry \[3,3\] = -1.0"):
        read_windio_sections(bad)
    data = dict(windio_data)
    data["components"] = {"blade": {"outer_shape_bem": {}}}
    bad.write_text(yaml.safe_dump(data))
    with pytest.raises(WindIOFileError, match=r"bad.yaml: no blade section matrices: neither "
                                              r"components.blade.elastic_properties_mb.six_x_six"):
        read_windio_sections(bad)
    v1 = WINDIO.read_text().replace("6740375994.200792, 2653738.5919261174, 0.0,",
                                    "6740375994.200792, 2653738.5919261174,", 1)
    bad.write_text(v1)
    with pytest.raises(WindIOFileError, match=r"bad.yaml:341: components.blade.elastic_properties_mb"
                                              r".six_x_six.stiff_matrix.values\[0\] must hold 21 "
                                              r"numbers \(the upper triangle of a 6 x 6 matrix, row "
                                              r"by row: K11, K12, \.\.\., K16, K22, \.\.\., K66\), "
                                              r"got 20"):
        read_windio_sections(bad)
    bad.write_text("components: [a\n")
    with pytest.raises(WindIOFileError, match=r"bad.yaml:2: not valid YAML"):
        read_windio_sections(bad)


def test_formats_detected():
    assert detect_format(FPM) == "hawc2"
    assert detect_format(BEAMDYN) == "beamdyn"
    assert detect_format(WINDIO) == "windio"


# -- blades and the command line ---------------------------------------------------------------

def test_readers_return_their_blades(axis_length, tmp_path):
    """The st file alone is straight; BeamDyn with its primary file beside it and WindIO carry
    the curved reference axis (tests/test_curved_readers.py)."""
    fpm = symblade.read_hawc2_st(FPM)
    assert fpm.length == pytest.approx(117.17944874363) and len(fpm.section.stations) == 26
    assert fpm.axis is None
    beamdyn = symblade.read_beamdyn(BEAMDYN, hub_radius=3.97)
    assert beamdyn.length == pytest.approx(axis_length, rel=1e-6) and beamdyn.hub_radius == 3.97
    assert beamdyn.axis is not None
    with pytest.raises(BeamDynFileError, match="primary input file is 117.1.* m long"):
        symblade.read_beamdyn(BEAMDYN, length=120.0)
    shutil.copy(BEAMDYN, tmp_path / BEAMDYN.name)
    alone = symblade.read_beamdyn(tmp_path / BEAMDYN.name, length=axis_length)
    assert alone.length == axis_length and alone.axis is None
    read = symblade.read_windio(WINDIO)
    # read by eye: hub diameter 7.94 m, cone_angle 0.06981317007977318 rad (4 deg), an upwind
    # rotor: the cone tilts the blades upwind, toward the pressure side, symblade's -z
    assert read.blade.hub_radius == 3.97 and read.blade.precone_deg == pytest.approx(-4.0)
    assert read.blade.length == axis_length and read.reference_axis.shape == (26, 3)
    assert read.blade.axis.length == axis_length


@pytest.mark.parametrize("name, options", [("IEA_15MW_RWT_Blade_st_FPM.st", []),
                                           ("IEA-15-240-RWT_BeamDyn_blade.dat",
                                            ["--length", "117.15"]),
                                           ("IEA-15-240-RWT.yaml", [])])
def test_modes_command_reads_matrix_files(name, options, capsys):
    from symblade.cli import main

    argv = ["modes", str(symblade.data_path(name)), "--elements", "16", "--modes", "3", *options]
    assert main(argv) == 0
    assert "1. Flap" in capsys.readouterr().out


# -- frequencies of the IEA 15 MW blade at rest, the formats against each other ---------------

ELEMENTS, MODES = 48, 8  # 48 elements: the first 8 frequencies within 2e-6 of 96 elements
LABELS = ("1. Flap", "1. Lag", "2. Flap", "2. Lag", "3. Flap", "1. Tors", "3. Lag", "4. Flap")


def _at_rest(table):
    blade = symblade.Blade(length=table.stations[-1],
                           section=symblade.SectionTable(table.stations, table.sections))
    result = symblade.solve(blade, 0.0, ELEMENTS, MODES)
    assert result.labels == LABELS
    return result.frequencies_hz


def _inertia_about_gravity(table, path):
    """The st file's sections with m ri^2 taken about the centre of gravity, as the IEA 15 MW
    BeamDyn and WindIO files have them (test_beamdyn_lag_inertia_is_the_st_files_m_ri_y_squared)."""
    from symblade.io.section_matrices import rigid_slice_mass

    sections = []
    for section, (_, row) in zip(table.sections, read_st_sets(path)[1, 1]):
        m, pitch = row["m"], math.radians(row["pitch"])
        flap, lag = m * row["ri_x"] ** 2, m * row["ri_y"] ** 2
        inertia = rigid_slice_mass(m, (0.0, 0.0), np.diag([flap + lag, flap, lag]))
        gravity = _principal(row["x_cg"], row["y_cg"], pitch)
        sections.append(symblade.MatrixSection(section.stiffness,
                                               moved_to_pitch_axis(inertia, *gravity),
                                               section.pitch_deg))
    return type(table)(table.stations, tuple(sections), table.sources)


@pytest.fixture(scope="module")
def frequencies(axis_length, windio, tmp_path_factory):
    """The straight blades; the BeamDyn file without its primary file (no twist, as the st
    files)."""
    alone = tmp_path_factory.mktemp("beamdyn") / BEAMDYN.name
    shutil.copy(BEAMDYN, alone)
    fpm = read_hawc2_sections(FPM)
    windio_untwisted = type(windio[0])(windio[0].stations, tuple(
        symblade.MatrixSection(s.stiffness, s.mass, 0.0) for s in windio[0].sections), ())
    return {"fpm": _at_rest(fpm), "classic": _at_rest(read_hawc2_sections(CLASSIC)),
            "fpm_gravity": _at_rest(_inertia_about_gravity(fpm, FPM)),
            "beamdyn": _at_rest(read_beamdyn_sections(alone, length=axis_length)),
            "windio": _at_rest(windio[0]), "windio_untwisted": _at_rest(windio_untwisted)}


def _differences(frequencies, a, b):
    return frequencies[a] / frequencies[b] - 1


def test_fpm_and_classic_st_frequencies(frequencies):
    # measured: within 0.19 % (the 3. Lag); the classic file's EA and GA are not the FPM's
    assert np.all(np.abs(_differences(frequencies, "classic", "fpm")) < 0.01)


def test_beamdyn_and_hawc2_frequencies(frequencies):
    torsion = LABELS.index("1. Tors")
    bending = [i for i in range(MODES) if i != torsion]
    difference = _differences(frequencies, "beamdyn", "fpm")
    # measured: the seven bending modes within 0.15 %
    assert np.all(np.abs(difference[bending]) < 0.02)
    # the torsion mode 4.5 % lower: the BeamDyn polar inertia is up to 15 % larger than the st
    # file's read as HAWC2 defines ri (about the elastic centre); with the st file's m ri^2 about
    # the centre of gravity instead every mode agrees within 0.1 %
    assert -0.05 < difference[torsion] < -0.04
    assert np.all(np.abs(_differences(frequencies, "beamdyn", "fpm_gravity")) < 0.002)


def test_windio_and_hawc2_frequencies(frequencies):
    torsion = LABELS.index("1. Tors")
    bending = [i for i in range(MODES) if i != torsion]
    # measured: the bending modes within 0.95 %, torsion as for BeamDyn (same mass matrices)
    assert np.all(np.abs(_differences(frequencies, "windio", "fpm")[bending]) < 0.02)
    assert np.all(np.abs(_differences(frequencies, "windio", "fpm_gravity")) < 0.02)
    # what remains is the twist, which the HAWC2 st reader does not have (its c2_def is in the
    # .htc file): without it, the WindIO blade is the BeamDyn blade
    assert np.all(np.abs(_differences(frequencies, "windio_untwisted", "beamdyn")) < 1e-9)
    assert np.any(np.abs(_differences(frequencies, "windio", "windio_untwisted")) > 0.005)


def test_blade_file_writer_refuses_matrix_sections():
    from symblade.io.blade_toml import blade_toml

    with pytest.raises(symblade.InputError, match="MatrixSection; blade files hold classic sections"):
        blade_toml(symblade.read_hawc2_st(FPM))

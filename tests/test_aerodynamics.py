"""Section aerodynamics (symblade.Aerodynamics), the HAWC2 ae / pc / operation readers and their
errors, and the DTU 10 MW rotor's steady state against HAWCStab2's (hs2.pwr)."""
import math
import shutil

import numpy as np
import pytest
import scipy.integrate

import symblade
from symblade.io.hawc2_aero import AeroFileError
from symblade.reports.operating import hawcstab2_power_curve

HTC = "DTU_10MW_RWT.htc"
FILES = ("DTU_10MW_RWT.htc", "DTU_10MW_RWT_Blade_st.dat", "DTU_10MW_RWT_ae.dat",
         "DTU_10MW_RWT_pc.dat", "operation.dat")


@pytest.fixture(scope="module")
def dtu():
    axis = symblade.read_hawc2_htc(symblade.data_path(HTC))
    return axis, axis.blade(), axis.aerodynamics()


def pc_tables(path):
    """{thickness: (n, 4) rows} of the pc file's first set, parsed here line by line."""
    lines = [line.split() for line in path.read_text().splitlines() if line.strip()]
    tables, k = {}, 2
    for _ in range(int(lines[1][0])):
        rows, thickness = int(lines[k][1]), float(lines[k][2])
        tables[thickness] = np.array(lines[k + 1:k + 1 + rows], dtype=float)[:, :4]
        k += 1 + rows
    return tables


def test_the_dtu_aero_block_is_read(dtu):
    axis, blade, aero = dtu
    ae = np.loadtxt(symblade.data_path("DTU_10MW_RWT_ae.dat"), skiprows=2, usecols=(0, 1, 2),
                    comments=";", max_rows=40)
    assert aero.n_blades == 3
    assert aero.span.size == 40 and aero.span[-1] == pytest.approx(blade.length, rel=1e-12)
    np.testing.assert_array_equal(aero.chord, ae[:, 1])
    np.testing.assert_array_equal(aero.relative_thickness, ae[:, 2])
    # A a quarter chord ahead of the c2_def half-chord point B
    np.testing.assert_array_equal(aero.aerodynamic_center[:, 0], ae[:, 1] / 4)
    np.testing.assert_array_equal(aero.aerodynamic_center[:, 1], 0.0)
    # the ae radius is the c2_def z (the file ends at the tip's z, 86.366 m for 86.3655): the
    # stations are where the axis reaches it
    z = blade.axis.positions(aero.span)[:, 0]
    np.testing.assert_allclose(z[:-1], ae[:-1, 0], atol=1e-6)
    assert z[-1] == pytest.approx(ae[-1, 0], abs=1e-3)
    np.testing.assert_allclose(aero.twist_deg, np.interp(aero.span, blade.axis._knot_arc,
                                                         axis.twist_deg), atol=1e-12)
    assert aero.angle_deg[0] == -180.0 and aero.angle_deg[-1] == 180.0


def test_polars_are_interpolated_linearly_in_thickness_as_hawc2(dtu):
    _, _, aero = dtu
    tables = pc_tables(symblade.data_path("DTU_10MW_RWT_pc.dat"))
    thin, thick = tables[24.1], tables[30.1]
    np.testing.assert_array_equal(aero.polar_thickness, sorted(tables))
    # a station of 27.1 % (half way) at an angle of the tables and at one between them
    station = aero.span[np.searchsorted(-aero.relative_thickness, -27.1)]
    thickness = np.interp(station, aero.span, aero.relative_thickness)
    weight = (thickness - 24.1) / (30.1 - 24.1)
    for alpha in (4.0, 4.37):
        expected = [(1 - weight) * np.interp(alpha, thin[:, 0], thin[:, c])
                    + weight * np.interp(alpha, thick[:, 0], thick[:, c]) for c in (1, 2, 3)]
        got = aero.coefficients([station], [alpha])
        np.testing.assert_allclose(np.ravel(got), expected, rtol=1e-12)


def test_thin_airfoil():
    aero = symblade.Aerodynamics.thin_airfoil(0.4, aerodynamic_center=(0.1, 0.0), drag=0.01,
                                              moment=-0.02, zero_lift_angle_deg=-2.0)
    assert aero.uniform and aero.chord[0] == 0.4
    cl, cd, cm = aero.coefficients([3.0, 3.0], [-2.0, 1.0])
    assert cl[0] == pytest.approx(0.0, abs=1e-12)
    assert cl[1] == pytest.approx(math.pi * math.sin(2 * math.radians(3.0)), rel=1e-5)
    np.testing.assert_array_equal(cd, 0.01)
    np.testing.assert_array_equal(cm, -0.02)
    with pytest.raises(symblade.InputError, match="chord must be positive"):
        symblade.Aerodynamics.thin_airfoil(0.0)
    with pytest.raises(symblade.InputError, match="lift_slope"):
        symblade.Aerodynamics.thin_airfoil(1.0, lift_slope=float("nan"))
    with pytest.raises(symblade.InputError, match=r"lift_slope must be positive .*-6.28"):
        symblade.Aerodynamics.thin_airfoil(1.0, lift_slope=-6.28)
    with pytest.raises(symblade.InputError, match="drag must not be negative, got -0.1"):
        symblade.Aerodynamics.thin_airfoil(1.0, drag=-0.1)


def test_aerodynamics_refuses_bad_tables():
    good = symblade.Aerodynamics.thin_airfoil(1.0)
    fields = {name: getattr(good, name) for name in (
        "span", "chord", "aerodynamic_center", "relative_thickness", "angle_deg",
        "polar_thickness", "lift", "drag", "moment")}
    with pytest.raises(symblade.InputError, match="must span -180 .. 180"):
        symblade.Aerodynamics(**{**fields, "angle_deg": good.angle_deg * 0.5})
    with pytest.raises(symblade.InputError, match="angle_deg must increase"):
        symblade.Aerodynamics(**{**fields, "angle_deg": good.angle_deg[::-1]})
    lift = good.lift.copy()
    lift[0, 7] = np.nan
    with pytest.raises(symblade.InputError, match="lift must be finite"):
        symblade.Aerodynamics(**{**fields, "lift": lift})
    with pytest.raises(symblade.InputError, match="outside the polars' thicknesses"):
        symblade.Aerodynamics(**{**fields, "relative_thickness": np.array([12.0])})


def test_operation_file(dtu):
    axis, _, _ = dtu
    points = axis.operation()
    assert points.shape == (21, 3)
    np.testing.assert_array_equal(points[:, 0], np.arange(5.0, 26.0))
    np.testing.assert_array_equal(points[6], [11.0, 0.0, 9.6])


def _copy(tmp_path):
    for name in FILES:
        shutil.copy(symblade.data_path(name), tmp_path / name)
    return tmp_path


def _edit(path, old, new, count=1):
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new, count))


def _reader_error(tmp_path, match):
    with pytest.raises(AeroFileError, match=match) as error:
        symblade.read_hawc2_htc(tmp_path / HTC).aerodynamics()
    return str(error.value)


def test_a_polar_short_of_180_deg_is_refused(tmp_path):
    _copy(tmp_path)
    pc = tmp_path / "DTU_10MW_RWT_pc.dat"
    _edit(pc, " 1       105  24.10000", " 1       104  24.10000")
    _edit(pc, "-180.00000   0.00000   0.00000   0.00000\n", "", 1)
    message = _reader_error(tmp_path, r"DTU_10MW_RWT_pc.dat:3: field 'alpha' of table 1 "
                                      r"\(thickness 24.1 %\) must span -180 .. 180")
    assert "-175 .. 180" in message


def test_angles_that_do_not_increase_are_refused(tmp_path):
    _copy(tmp_path)
    _edit(tmp_path / "DTU_10MW_RWT_pc.dat", "-170.00000   0.34200", "-176.00000   0.34200")
    _reader_error(tmp_path, r"DTU_10MW_RWT_pc.dat:6: field 'alpha' must increase, got -176.0 "
                            r"after -175.0")


def test_a_nan_coefficient_is_refused(tmp_path):
    _copy(tmp_path)
    _edit(tmp_path / "DTU_10MW_RWT_pc.dat", "-175.00000   0.17360", "-175.00000   nan")
    _reader_error(tmp_path, r"DTU_10MW_RWT_pc.dat:5: .*field 'cl' must be finite")


def test_a_thickness_outside_the_pc_set_is_refused(tmp_path):
    _copy(tmp_path)
    _edit(tmp_path / "DTU_10MW_RWT_ae.dat", "6.6506E+01	3.1161E+00	2.4100E+01",
          "6.6506E+01	3.1161E+00	2.2000E+01")
    _reader_error(tmp_path, r"DTU_10MW_RWT_ae.dat:30: field 'thickness' 22 % lies outside "
                            r"the thicknesses of pc set 1 .* \(24.1 .. 100 %\)")


def test_an_ae_file_shorter_than_the_blade_is_refused(tmp_path):
    _copy(tmp_path)
    ae = tmp_path / "DTU_10MW_RWT_ae.dat"
    lines = ae.read_text().splitlines()
    lines[1] = "1  38"
    ae.write_text("\n".join(lines[:40]) + "\n")
    _reader_error(tmp_path, r"DTU_10MW_RWT_ae.dat:40: field 'r' ends at 8\d\.\d+ m, short of "
                            r"the blade")


def test_an_ae_file_that_ends_early_is_refused(tmp_path):
    _copy(tmp_path)
    ae = tmp_path / "DTU_10MW_RWT_ae.dat"
    ae.write_text("\n".join(ae.read_text().splitlines()[:20]) + "\n")
    _reader_error(tmp_path, r"DTU_10MW_RWT_ae.dat:20: the HAWC2 ae file ends before row 19")


@pytest.fixture(scope="module")
def dtu_states(dtu):
    axis, blade, aero = dtu
    points = axis.operation()
    return {float(v): symblade.rotor_steady_state(blade, aero, rpm / 60.0, wind_speed=v,
                                                  pitch_deg=pitch)
            for v, pitch, rpm in points[[1, 6, 10, 15]]}


def test_dtu_power_thrust_and_deflection_against_hawcstab2(dtu, dtu_states):
    """Two independent BEM steady states of the same model (HAWCStab2's on its Timoshenko
    elements, symblade's on the geometrically exact beam): power within 5 % and thrust within
    3 % at 6, 11, 15 and 20 m/s; the flapwise tip deflection from 6 to 11 m/s (HAWCStab2's tip
    y, whose frame, the coned hub's, is an assumption here: differences cancel its origin)
    within 5 %."""
    axis, _, _ = dtu
    reference = {row[0]: row for row in hawcstab2_power_curve()}
    for wind, state in dtu_states.items():
        hs2 = reference[wind]
        assert state.power_w / 1e3 == pytest.approx(hs2[1], rel=0.05), wind
        assert state.thrust_n / 1e3 == pytest.approx(hs2[2], rel=0.03), wind
    flap = dtu_states[11.0].tip_displacement[2] - dtu_states[6.0].tip_displacement[2]
    assert flap == pytest.approx(reference[11.0][11] - reference[6.0][11], rel=0.05)
    rated = dtu_states[11.0]
    assert 9e6 < rated.power_w < 1.1e7  # the DTU 10 MW report: 10.64 MW aerodynamic, rated


def test_dtu_stations(dtu_states):
    """Below rated the induction sits near Betz's 1/3 over the outer blade, the tip loss takes
    the tip's load, and the thrust is the integral of the stations' axial force."""
    state = dtu_states[11.0]
    stations = state.stations
    outer = stations[(stations.span > 30.0) & (stations.span < 75.0)]
    assert outer.axial_induction.between(0.2, 0.4).all()
    assert stations.tip_loss.iloc[-1] == 0.0 and stations.lift.iloc[-1] == 0.0
    assert stations.tip_loss.iloc[-2] > 0.0 and stations.lift.iloc[-2] > 0.0
    assert stations.angle_of_attack_deg.iloc[60:-5].between(-2.0, 12.0).all()
    precone = math.radians(state.blade.precone_deg)
    axial = stations.force_x * math.sin(precone) + stations.force_z * math.cos(precone)
    thrust = 3 * scipy.integrate.simpson(axial, x=stations.span)  # quadratic per element
    assert thrust == pytest.approx(state.thrust_n, rel=1e-12)
    assert state.equilibrium.n_elements == 64
    assert state.coupling_changes[-1] <= 1e-8


def test_steady_state_results_file(dtu_states, tmp_path):
    state = dtu_states[11.0]
    path = tmp_path / "steady.csv"
    symblade.write_steady_state_csv(state, path)
    back = symblade.read_steady_state_csv(path)
    assert back["power_w"] == state.power_w and back["thrust_n"] == state.thrust_n
    assert back["n_blades"] == 3 and back["tip_z"] == state.tip_displacement[2]
    assert back["stations"].equals(state.stations)
    with pytest.raises(symblade.results.ResultsFileExists):
        symblade.write_steady_state_csv(state, path)
    lines = path.read_text().splitlines()
    path.write_text("\n".join(lines[:-3]) + "\n")
    with pytest.raises(symblade.InputFileError, match="126 station rows, line 1 declares 129"):
        symblade.read_steady_state_csv(path)
    # rows swapped or repeated: refused, naming the line; a byte-order mark is no field
    for rows in (lines[:4] + [lines[5], lines[4]] + lines[6:], lines[:5] + [lines[4]] + lines[6:]):
        path.write_text("\n".join(rows) + "\n")
        with pytest.raises(symblade.InputFileError, match=r"steady.csv:6: span .* after .*: the "
                                                           r"stations must increase"):
            symblade.read_steady_state_csv(path)
    path.write_text("\ufeff" + "\n".join(lines) + "\n", encoding="utf-8")
    assert symblade.read_steady_state_csv(path)["stations"].equals(state.stations)

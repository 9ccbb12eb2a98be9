"""The WindIO reader of the blade's aerodynamic sections (symblade.read_windio_aerodynamics)
against the IEA 15 MW file's tables read here, its errors, and the IEA 15 MW rotor's steady
state at 10 m/s against the reference turbine's report."""
import math

import numpy as np
import pytest
import yaml

import symblade
from symblade.io.windio import WindIOFileError

WINDIO = symblade.data_path("IEA-15-240-RWT.yaml")


@pytest.fixture(scope="module")
def document():
    with open(WINDIO) as file:
        return yaml.load(file, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))


@pytest.fixture(scope="module")
def aero():
    return symblade.read_windio_aerodynamics(WINDIO)


def shape(document):
    return document["components"]["blade"]["outer_shape_bem"]


def airfoil(document, name):
    return next(a for a in document["airfoils"] if a["name"] == name)


def test_chord_and_thickness_follow_the_outer_shape(document, aero):
    length = aero.span[-1]
    chord = shape(document)["chord"]
    for k in (0, 10, 30, len(chord["grid"]) - 1):
        assert aero.at(chord["grid"][k] * length).chord[0] == \
            pytest.approx(chord["values"][k], rel=1e-12)
    position = shape(document)["airfoil_position"]
    thickness = [100.0 * airfoil(document, label)["relative_thickness"]
                 for label in position["labels"]]
    for k in (1, 3, 6):
        assert aero.at(position["grid"][k] * length).relative_thickness[0] == \
            pytest.approx(thickness[k], rel=1e-12)
        middle = 0.5 * (position["grid"][k] + position["grid"][k + 1])
        assert aero.at(middle * length).relative_thickness[0] == \
            pytest.approx(0.5 * (thickness[k] + thickness[k + 1]), rel=1e-12)
    assert aero.n_blades == document["assembly"]["number_of_blades"] == 3


def test_a_polar_value_is_the_airfoils_table_in_degrees(document, aero):
    position = shape(document)["airfoil_position"]
    k = position["labels"].index("FFA-W3-241")
    polar = airfoil(document, "FFA-W3-241")["polars"][0]
    span = position["grid"][k] * aero.span[-1]
    for j in (20, 60, 75):
        lift, drag, moment = aero.coefficients(span, math.degrees(polar["c_l"]["grid"][j]))
        assert lift[0] == pytest.approx(polar["c_l"]["values"][j], rel=1e-9)
        assert drag[0] == pytest.approx(np.interp(polar["c_l"]["grid"][j], polar["c_d"]["grid"],
                                                  polar["c_d"]["values"]), rel=1e-9)
        assert moment[0] == pytest.approx(np.interp(polar["c_l"]["grid"][j],
                                                    polar["c_m"]["grid"],
                                                    polar["c_m"]["values"]), rel=1e-9)
    # +-180 deg: linear across the wrap between the table's last (3.14) and first (-3.14) points
    lift = aero.coefficients(span, 180.0)[0][0]
    assert lift == pytest.approx(0.5 * (polar["c_l"]["values"][0] + polar["c_l"]["values"][-1]))


def test_the_aerodynamic_centre_lies_ahead_of_the_pitch_axis(document, aero):
    outer = shape(document)
    position = outer["airfoil_position"]
    k = position["labels"].index("FFA-W3-241")
    grid = position["grid"][k]
    chord = np.interp(grid, outer["chord"]["grid"], outer["chord"]["values"])
    pitch_axis = np.interp(grid, outer["pitch_axis"]["grid"], outer["pitch_axis"]["values"])
    center = airfoil(document, "FFA-W3-241")["aerodynamic_center"]
    assert pitch_axis > center  # the quarter chord lies between the leading edge and B
    eta, zeta = aero.at(grid * aero.span[-1]).aerodynamic_center[0]
    assert eta == pytest.approx((pitch_axis - center) * chord, rel=1e-12)
    assert eta > 0.0 and zeta == 0.0


def written(tmp_path, document, change):
    data = yaml.load(yaml.dump(document, Dumper=getattr(yaml, "CSafeDumper", yaml.SafeDumper)),
                     Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
    change(data)
    path = tmp_path / "changed.yaml"
    path.write_text(yaml.dump(data, Dumper=getattr(yaml, "CSafeDumper", yaml.SafeDumper)))
    return path


def short_polar(data):
    polar = next(a for a in data["airfoils"] if a["name"] == "FFA-W3-241")["polars"][0]
    polar["c_l"]["grid"], polar["c_l"]["values"] = polar["c_l"]["grid"][5:-5], \
        polar["c_l"]["values"][5:-5]


def unknown_label(data):
    data["components"]["blade"]["outer_shape_bem"]["airfoil_position"]["labels"][4] = "NACA-0012"


@pytest.mark.parametrize("change, field", [
    (lambda data: data["components"]["blade"]["outer_shape_bem"].pop("chord"),
     "components.blade.outer_shape_bem.chord.grid is missing"),
    (lambda data: data.pop("airfoils"), "airfoils is missing"),
    (unknown_label, "airfoil_position.labels[4] 'NACA-0012' names no airfoil"),
    (short_polar, "c_l.grid must span -pi .. pi"),
    (lambda data: data["components"]["blade"].pop("outer_shape_bem"),
     "outer_shape_bem is missing"),
])
def test_bad_input_is_named_by_file_and_field(tmp_path, document, change, field):
    path = written(tmp_path, document, change)
    with pytest.raises(WindIOFileError, match=str(path)) as error:
        symblade.read_windio_aerodynamics(path)
    assert field in str(error.value)


def test_the_iea_15mw_rotor_at_10_m_s(document, aero):
    """The steady state at 7.55 rpm, 10 m/s, pitch 0 against the IEA 15 MW report (Gaertner
    et al. 2020, NREL/TP-5000-75698): peak power coefficient 0.489 (its Table 1-1, a rigid
    rotor's BEM with hub and tilt), thrust coefficient about 0.8 below rated (its Fig. 3.1).
    The blade here bends (its tip some 14 m downwind) and coned -4 deg, no tilt, no hub or
    tower, at a tip speed ratio of 9.5 (the report's optimum 9.0): the power coefficient must
    lie below the report's peak and within 15 % of it, the thrust coefficient within 0.65 ..
    0.85."""
    windio = symblade.read_windio(WINDIO)
    assert windio.aerodynamics().span == pytest.approx(aero.span, rel=0.0, abs=0.0)
    assert aero.span[-1] == pytest.approx(windio.blade.length, rel=1e-12)
    state = symblade.rotor_steady_state(windio.blade, aero, rotor_speed_hz=7.55 / 60,
                                        wind_speed=10.0, pitch_deg=0.0)
    radius = document["assembly"]["rotor_diameter"] / 2
    dynamic_pressure = 0.5 * state.air_density * 10.0 ** 2 * math.pi * radius ** 2
    power_coefficient = state.power_w / (dynamic_pressure * 10.0)
    thrust_coefficient = state.thrust_n / dynamic_pressure
    assert 0.85 * 0.489 < power_coefficient < 0.489
    assert 0.65 < thrust_coefficient < 0.85
    assert state.n_blades == 3


def test_an_outer_shape_twist_unlike_the_structures_is_warned_about(tmp_path, document):
    def turned(data):
        outer = data["components"]["blade"]["outer_shape_bem"]
        # a new mapping: the file's outer shape and elastic properties share one (a YAML alias)
        outer["twist"] = {"grid": list(outer["twist"]["grid"]),
                          "values": [value + 0.01 for value in outer["twist"]["values"]]}

    with pytest.warns(symblade.SymbladeWarning, match="differs from the elastic properties"):
        symblade.read_windio_aerodynamics(written(tmp_path, document, turned))

"""ElastoDyn blade files: the reader, the fitted mode-shape polynomials against the IEA 15 MW
blade's own, and the command."""
import math

import numpy as np
import pytest

import symblade
from symblade.analysis.elastodyn_shapes import (elastodyn_fits, fit_polynomial, mac,
                                                polynomial)
from symblade.io import elastodyn

IEA15 = "blades/IEA-15-240-RWT_ElastoDyn_blade.dat"
LENGTH = 117.0  # TipRad - HubRad of the IEA 15 MW main ElastoDyn file


@pytest.fixture(scope="module")
def iea15():
    path = symblade.data_path(IEA15)
    blade = symblade.read_elastodyn(path, length=LENGTH, hub_radius=3.97)
    result = symblade.solve(blade, 0.0, 96, 10)
    return path, blade, result


def test_reader_maps_the_table(iea15):
    path, blade, _ = iea15
    rows = elastodyn.read_properties(path)
    assert len(rows) == 50 and len(blade.section.stations) == 50
    assert blade.length == LENGTH and blade.hub_radius == 3.97
    first = blade.section.sections[0]
    assert first.mass_per_length == rows[0][1]["BMassDen"]
    assert first.EI_flap == rows[0][1]["FlpStff"] and first.EI_lag == rows[0][1]["EdgStff"]
    assert first.pitch_deg == rows[0][1]["StrcTwst"]
    assert first.GJ == elastodyn.TORSION_FACTOR * max(first.EI_flap, first.EI_lag)
    assert math.isclose(blade.section.stations[24], rows[24][1]["BlFract"] * LENGTH)


def test_coefficients_match_the_files(iea15):
    path, blade, result = iea15
    reference = elastodyn.read_mode_shapes(path)
    fits = elastodyn_fits(blade, result=result)
    x = np.linspace(0.0, 1.0, 201)
    macs = {name: mac(fit.evaluate(x), polynomial(reference[name], x))
            for name, fit in fits.items()}
    for name, fit in fits.items():
        assert abs(math.fsum(fit.coefficients) - 1.0) <= 1e-12
        assert fit.mac > 0.9999 and fit.rms_residual < 5e-3
    assert macs["BldFl1Sh"] >= 0.99 and macs["BldEdgSh"] >= 0.99
    assert macs["BldFl2Sh"] >= 0.99  # measured 0.99994
    assert fits["BldFl1Sh"].label == "1. Flap" and fits["BldEdgSh"].label == "1. Lag"


def test_public_coefficients_function():
    blade = symblade.read_elastodyn(symblade.data_path(IEA15), length=LENGTH)
    coefficients = symblade.elastodyn_coefficients(blade, rotor_speed_hz=7.55 / 60, n_elements=48)
    for name in ("BldFl1Sh", "BldFl2Sh", "BldEdgSh"):
        assert len(coefficients[name]) == 5
        assert abs(math.fsum(coefficients[name]) - 1.0) <= 1e-12
    assert set(coefficients["fit"]) == {"BldFl1Sh", "BldFl2Sh", "BldEdgSh"}


def test_a_mesh_too_coarse_for_the_fit_is_refused():
    """Four free coefficients need four nodes between root and tip: on three elements the
    least-squares fit would be exact on any shape (residual 0, MAC 1) and say nothing."""
    blade = symblade.read_elastodyn(symblade.data_path(IEA15), length=LENGTH)
    with pytest.raises(symblade.InputError, match="needs at least 4 nodes between root and tip, "
                                                  r"the mesh has 2 \(3 elements\)"):
        symblade.elastodyn_coefficients(blade, n_elements=3, n_modes=6)
    assert len(symblade.elastodyn_coefficients(blade, n_elements=5, n_modes=6)["BldFl1Sh"]) == 5


def test_torsion_and_axial_defaults_do_not_matter(iea15, monkeypatch):
    _, _, result = iea15
    monkeypatch.setattr(elastodyn, "TORSION_FACTOR", 10 * elastodyn.TORSION_FACTOR)
    monkeypatch.setattr(elastodyn, "AXIAL_FACTOR", 10 * elastodyn.AXIAL_FACTOR)
    stiffer = symblade.read_elastodyn(symblade.data_path(IEA15), length=LENGTH, hub_radius=3.97)
    again = symblade.solve(stiffer, 0.0, 96, 6)
    assert np.allclose(again.frequencies_hz, result.frequencies_hz[:6], rtol=1e-9, atol=0)


def test_constrained_fit_recovers_a_polynomial():
    x = np.linspace(0, 1, 40)
    exact = (0.3, 1.2, -0.9, 0.6, -0.2)
    assert np.allclose(fit_polynomial(x, polynomial(exact, x)), exact, atol=1e-9)
    fitted = fit_polynomial(x, np.sin(x) ** 2)  # not a polynomial; phi(1) pinned to 1 anyway
    assert abs(math.fsum(fitted) - 1.0) <= 1e-12


def test_length_required(tmp_path):
    copy = tmp_path / "blade.dat"
    copy.write_text(symblade.data_path(IEA15).read_text())
    with pytest.raises(elastodyn.ElastoDynFileError, match="length"):
        symblade.read_elastodyn(copy)
    main = tmp_path / "main.dat"
    main.write_text('120.97   TipRad   - tip radius\n3.97   HubRad  - hub\n-4.0   PreCone(1) - c\n'
                    '"blade.dat"   BldFile(1)  - blade file\n')
    blade = symblade.read_elastodyn(copy)
    assert math.isclose(blade.length, 117.0) and blade.hub_radius == 3.97
    assert blade.precone_deg == -4.0


def test_errors_name_file_line_and_field(tmp_path):
    text = symblade.data_path(IEA15).read_text().splitlines()
    number = next(i for i, line in enumerate(text) if line.split()[:1] == ["BlFract"]) + 3
    tokens = text[number].split()
    tokens[4] = "stiff"
    text[number] = "  ".join(tokens)
    bad = tmp_path / "bad.dat"
    bad.write_text("\n".join(text) + "\n")
    with pytest.raises(elastodyn.ElastoDynFileError, match=rf"bad.dat:{number + 1}: FlpStff"):
        symblade.read_elastodyn(bad, length=10.0)


def test_format_round_trip(tmp_path):
    coefficients = elastodyn.read_mode_shapes(symblade.data_path(IEA15))
    text = elastodyn.format_mode_shapes(coefficients)
    path = tmp_path / "shapes.dat"
    path.write_text(text)
    assert elastodyn.read_mode_shapes(path) == coefficients

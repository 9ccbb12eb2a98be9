"""The paper's Tables 7-12 (and the SIMPACK limits of Tables 1-6) reproduced."""
import numpy as np
import pytest

import symblade
from trapeze_oracle import torsion_with_trapeze

TABLE_CASES = {7: ("I", 0.0), 8: ("I", 6.0), 9: ("II", 6.0), 10: ("III", 0.0), 11: ("III", 6.0),
               12: ("IV", 6.0)}


def column(rows, table, name):
    return np.array([r[name] for r in rows if r["table"] == table])


def labels(rows, table):
    return [r["label"] for r in rows if r["table"] == table]


@pytest.fixture(scope="module")
def results():
    cache = {}

    def get(case, speed, n_elements=64):
        key = case, speed, n_elements
        if key not in cache:
            cache[key] = symblade.solve(symblade.princeton_blade(case), speed, n_elements, 18)
        return cache[key]

    return get


def trapeze_ratio(case, speed, n_modes):
    """f(GJ + T k_A^2) / f(GJ) of the blade's first torsion modes (tests/trapeze_oracle.py)."""
    blade = symblade.princeton_blade(case)
    with_term, without = torsion_with_trapeze(blade.section, blade.length, blade.hub_radius,
                                              2 * np.pi * speed, n_modes)
    return with_term / without


@pytest.mark.parametrize("table", [7, 8, 9])
def test_symmetric_tables_match_gyrblad_64(table, paper_rows, results):
    """Every row within 3e-4 of GYRBLAD-64, the torsion rows under rotation after the trapeze
    term: symblade carries the tension's work on the rectangle's helical fibres,
    N k_A^2 phi'^2 / 2, which GYRBLAD and SIMPACK leave out.  The independent torsion of the bar
    (tests/trapeze_oracle.py) without it is SIMPACK's extrapolated 43.5359 and 129.6311 Hz
    (Table 2) to the printed digits, with it 1.013 % and 0.815 % higher (15 deg pitch: 1.015 %,
    0.815 %); the torsion rows are compared with the paper's value times that ratio."""
    case, speed = TABLE_CASES[table]
    result = results(case, speed)
    reference = column(paper_rows, table, "gyrblad_64")
    torsion = np.array(["Tors" in label for label in labels(paper_rows, table)])
    if table == 9:  # GYRBLAD prints the 0-deg torsion at 15 deg; SIMPACK's limit (Table 3) is right
        reference[torsion] = column(paper_rows, 3, "simpack_extrap")[torsion]
    reference[torsion] *= trapeze_ratio(case, speed, torsion.sum())
    difference = result.frequencies_hz / reference - 1
    if table == 9:
        assert np.all(np.abs(difference[torsion]) < 1e-4), np.round(100 * difference, 4)
    assert np.all(np.abs(difference) < 3e-4), np.round(100 * difference, 4)


@pytest.mark.parametrize("table", [7, 8, 9])
def test_symmetric_labels_match_the_paper(table, paper_rows, results):
    assert list(results(*TABLE_CASES[table]).labels) == labels(paper_rows, table)


def test_offsets_at_rest_match_simpack_limit(paper_rows, results):
    result = results("III", 0.0, 256)
    extrapolated = column(paper_rows, 4, "simpack_extrap")
    assert np.all(np.abs(result.frequencies_hz / extrapolated - 1) < 5e-4)


@pytest.mark.parametrize("table", [11, 12])
def test_offsets_rotating_against_gyrblad_64(table, paper_rows, results):
    """The offset cases' sections have no stiffness moments (Section.rectangle: N and S apart
    are not a homogeneous rectangle's), as in GYRBLAD's model."""
    section = symblade.princeton_blade(TABLE_CASES[table][0]).section
    assert not any(section.stiffness_fourth_moments)
    result = results(*TABLE_CASES[table])
    difference = np.abs(result.frequencies_hz / column(paper_rows, table, "gyrblad_64") - 1)
    assert difference.max() < 7.5e-3
    assert np.median(difference) < 2e-3


@pytest.mark.parametrize("case", ["III", "IV"])
@pytest.mark.parametrize("speed", [0.0, 6.0])
def test_64_elements_within_0_02_percent_of_512(case, speed, results):
    coarse, fine = results(case, speed, 64), results(case, speed, 512)
    assert np.all(np.abs(coarse.frequencies_hz / fine.frequencies_hz - 1) < 2e-4)

"""The paper report's column dictionary of tables.csv and its label notes."""
import numpy as np
import pytest

from symblade.reports import paper


@pytest.fixture(scope="module")
def rows(paper_rows):
    """Tables 1 and 7 (case I at rest) reproduced: every kind of column tables.csv has."""
    return paper.reproduce(rows=[r for r in paper_rows if r["table"] in (1, 7)])


def test_every_column_of_tables_csv_is_described(rows):
    text = paper.columns_markdown(rows)
    for name in rows[0]:
        assert paper.column_description(name) is not None, name
        assert f"| `{name}` |" in text
    assert paper.column_description("symblade_999") is None  # an unknown column is not guessed
    unit, meaning = paper.column_description("symblade_64_vs_gyrblad_64_pct")
    assert unit == "%" and meaning == "100 (symblade_64 / gyrblad_64 - 1)"
    assert paper.column_description("symblade_linear_32")[1].endswith(
        "32 elements, GYRBLAD's linear axial and twist fields")


def test_the_paper_differences_are_to_gyrblad_64_of_the_same_case(paper_rows):
    # what the dictionary says of the *_err_pct columns, checked on the paper's printed numbers:
    # Tables 1-6 are the cases of Tables 7-12, whose GYRBLAD-64 column is the reference
    gyrblad = {(r["table"], r["mode"]): r["gyrblad_64"] for r in paper_rows if r["table"] >= 7}
    checked = 0
    for row in paper_rows:
        reference = gyrblad[max(row["table"], row["table"] + 6 * (row["table"] <= 6)), row["mode"]]
        for name in ("gyrblad_32", "simpack_32", "simpack_64", "simpack_128", "simpack_extrap"):
            if row.get(name) is not None and row.get(f"{name}_err_pct") is not None:
                assert row[f"{name}_err_pct"] == pytest.approx(
                    100 * (row[name] / reference - 1), abs=0.0051), (row["table"], row["mode"], name)
                checked += 1
    assert checked > 700
    assert "Table t + 6" in paper.column_description("simpack_32_err_pct")[1]


def test_label_notes_say_how_the_ordinals_were_counted(rows):
    text = paper.validation_markdown(rows)
    assert "Ordinals from the shape: 18 of 18 modes. Every label is the one the frequency " \
           "order gives." in text
    assert all(r["symblade_label_source"] == "shape" for r in rows)
    assert [r["symblade_label"] for r in rows if r["table"] == 7] == \
        [r["label"] for r in rows if r["table"] == 7]
    changed = [dict(r) for r in rows if r["table"] == 7]
    changed[3]["symblade_label_by_order"] = "3. Flap"
    changed[3]["symblade_label"] = "4. Flap"
    note = paper._ordinal_notes(changed)[0]
    assert "mode 4 4. Flap (frequency order: 3. Flap)" in note
    assert np.isfinite([r["symblade_64"] for r in rows]).all()

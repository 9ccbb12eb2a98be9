"""The documents written from the code hold what the code gives today (and docs/campbell.md's DTU
10 MW crossings, written by hand from the fan command): a change of the physics or
of a report that leaves one of them stale fails here (docs/validation-stability.md and
docs/validation-flutter.md have their own checks, in test_paper_stability.py and
test_flutter_validation.py; docs/validation.md's Tables 6 and 12 in test_cli.py's run of
`symblade paper`)."""
from pathlib import Path

DOCS = Path(__file__).resolve().parents[1] / "docs"


def test_the_real_blades_page_is_what_symblade_blades_writes():
    from symblade.reports.real_blades import blades_markdown

    assert blades_markdown(0.0) == (DOCS / "validation-blades.md").read_text()


def test_the_aerodynamics_tables_are_what_the_operating_report_writes():
    from symblade.reports import operating

    text = (DOCS / "aerodynamics.md").read_text()
    for begin, end, lines in operating.tables():
        assert operating.rewritten(text, begin, end, lines) == text, begin


def test_the_campbell_page_holds_the_dtu_crossings_the_fan_command_gives():
    """docs/campbell.md's DTU 10 MW table: the fan command's crossings of its example (25
    speeds, 0-12 rpm, 4 branches, 3P and 6P), as crossings_markdown writes them."""
    import numpy as np

    import symblade
    from symblade.analysis.campbell import campbell_crossings, crossings_markdown

    blade = symblade.read_hawc2_st(symblade.data_path("DTU_10MW_RWT_Blade_st.dat"), 1, 1)
    fan = symblade.fan_diagram(blade, np.linspace(0.0, 12.0, 25) / 60.0, 64, 4, progress=False)
    rows = crossings_markdown(campbell_crossings(fan, (3, 6))).splitlines()
    page = (DOCS / "campbell.md").read_text().splitlines()
    assert len(rows) == 4 and all(row in page for row in rows), rows

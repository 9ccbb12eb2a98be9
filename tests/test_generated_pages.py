"""The documents written from the code hold what the code gives today: a change of the physics or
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

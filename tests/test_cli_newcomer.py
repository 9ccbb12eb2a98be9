"""A newcomer's first hour on the command line: fan's ``--rpm RATED``, warnings as one plain line
each, counts that say what is done (fan progress, report speeds and figures) and the report's
HTML and CSV forms agreeing with its markdown and with a solve made here."""
import csv
import re
import subprocess
import sys
from pathlib import Path

import pytest

import symblade
from symblade.analysis.elastodyn_shapes import elastodyn_fits
from symblade.cli import main

TEST01 = str(symblade.data_path("blades/Test01_nonunif_blade.bmi"))
SMALL_FAN = ["--steps", "3", "--elements", "8", "--modes", "2", "--threads", "1"]


def _table(out: str) -> list:
    """The printed fan table: its header (speeds) and rows."""
    lines = out.splitlines()
    start = next(k for k, line in enumerate(lines) if line.lstrip().startswith("branch"))
    return lines[start:start + 3]


def test_fan_rpm_with_a_value_is_the_rated_speed(capsys):
    """`--rpm 60` is `--rpm --rated 60`, the fan running to 1.25 x 60 = 75 rpm."""
    assert main(["fan", TEST01, "--rpm", "60", *SMALL_FAN]) == 0
    given = capsys.readouterr().out
    assert "--to not given: up to 75 rpm, 1.25 x the rated speed" in given
    assert main(["fan", TEST01, "--rpm", "--rated", "60", "--to", "75", *SMALL_FAN]) == 0
    spelled = capsys.readouterr().out
    assert _table(given) == _table(spelled)
    assert _table(given)[0].split()[1:] == ["0", "37.5", "75", "[rpm]"]


def test_fan_rpm_spellings_that_cannot_be_meant(capsys):
    assert main(["fan", TEST01, "--rpm", "60", "--rated", "50", *SMALL_FAN]) == 2
    assert capsys.readouterr().err == ("symblade fan: --rpm 60 and --rated 50 are two rated "
                                       "speeds: give one\n")
    assert main(["fan", TEST01, "--rpm", "-5", *SMALL_FAN]) == 2
    assert "--rpm must be a finite rated speed > 0 [rpm]" in capsys.readouterr().err
    with pytest.raises(SystemExit) as stop:  # the file after a bare --rpm: argparse's own exit
        main(["fan", "--rpm", TEST01])
    assert stop.value.code == 2
    assert "write the blade file first" in capsys.readouterr().err


def test_fan_progress_counts_the_speeds_the_header_counts(capsys):
    assert main(["fan", TEST01, "--to", "1", *SMALL_FAN]) == 0
    captured = capsys.readouterr()
    header = re.search(r"over (\d+) speeds \((\d+) inserted", captured.out)
    requested = int(header.group(1)) - int(header.group(2))
    counts = re.findall(r"^fan diagram: (\d+)/(\d+) speeds", captured.err, re.M)
    assert counts == [(str(k), str(requested)) for k in range(1, requested + 1)] and requested == 3


def test_warnings_are_one_plain_line_each_and_once():
    """In the command line's display: no file name, no source line, one line per text."""
    code = ("import warnings\n"
            "from symblade.cli import plain_warnings\n"
            "from symblade.errors import SymbladeWarning\n"
            "def first(): warnings.warn('the chain does not carry\\n  a term', SymbladeWarning)\n"
            "def second(): warnings.warn('the chain does not carry a term', SymbladeWarning)\n"
            "with plain_warnings('paper'):\n"
            "    first(); second(); first()\n"
            "warnings.warn('after', SymbladeWarning)\n")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         cwd=Path(symblade.__file__).parents[1], timeout=120)
    lines = run.stderr.splitlines()
    assert run.returncode == 0 and lines[0] == ("symblade paper: warning: the chain does not "
                                                "carry a term")
    assert len(lines) == 2 and "SymbladeWarning: after" in lines[1]  # the default again after


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("report") / "r"
    code = main(["report", TEST01, "--elements", "12", "--modes", "5", "--steps", "3",
                 "--out", str(out), "--format", "md", "html", "csv"])
    return code, out


def test_report_draws_every_mode_asked_and_counts_its_speeds(report):
    code, out = report
    assert code == 0
    assert sorted(p.name for p in out.glob("mode*.png")) == [f"mode0{k}.png" for k in range(1, 6)]
    text = (out / "report.md").read_text()
    rows = list(csv.DictReader((out / "campbell.csv").open()))
    speeds = {float(r["rotor_speed_hz"]) for r in rows}
    inserted = len({float(r["rotor_speed_hz"]) for r in rows if r["requested"] == "False"})
    assert len(speeds) - inserted == 3
    counted = "3 speeds," if not inserted else \
        f"3 requested speeds, {inserted} more inserted where the MAC between steps dropped,"
    assert counted in text


def test_report_csv_and_html_say_what_the_markdown_says(report):
    _, out = report
    case = symblade.read_bmodes(TEST01)
    result = symblade.solve(case.blade, case.rotor_speed_hz, 12, 5)
    rows = list(csv.DictReader((out / "frequencies.csv").open()))
    assert [float(r["frequency_hz"]) for r in rows] == [float(f) for f in result.frequencies_hz]
    assert [r["label"] for r in rows] == list(result.labels)
    fits = elastodyn_fits(case.blade, result=result)
    coefficients = list(csv.DictReader((out / "elastodyn.csv").open()))
    assert [float(r["coefficient"]) for r in coefficients] == [
        c for fit in fits.values() for c in fit.coefficients]
    page = (out / "report.html").read_text()
    markdown = (out / "report.md").read_text()
    table_rows = [line for line in markdown.splitlines()
                  if line.startswith("|") and not re.fullmatch(r"[|:\- ]+", line)]
    assert page.count("<tr>") == len(table_rows)
    for k, f in enumerate(result.frequencies_hz, 1):
        assert f'<td class="number">{k}</td><td class="number">{f:.4f}</td>' in page
    assert page.count("<img ") == markdown.count("![") == 6
    assert "BldFl1Sh(2)" in page and "<script" not in page


def test_report_formats_refused_by_name(tmp_path, capsys):
    with pytest.raises(SystemExit):
        main(["report", TEST01, "--format", "pdf", "--out", str(tmp_path)])
    assert "invalid choice: 'pdf'" in capsys.readouterr().err


def test_a_second_report_leaves_no_file_of_the_earlier_one(report, tmp_path, capsys):
    """A second report into the same directory with fewer --modes and only md removes the
    earlier report's files it does not write (mode figures, report.html, the CSV tables:
    symblade's, recognised by their PNG mark, text and headers), never a user's file."""
    import shutil

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from symblade.reports.plots import written_by_symblade

    out = tmp_path / "r"
    shutil.copytree(report[1], out)
    shutil.copyfile(out / "mode01.png", out / "mode07.png")  # an earlier run's, as symblade wrote
    figure = plt.figure()
    figure.savefig(out / "mode09.png")  # a user's figure of the same pattern of name
    plt.close(figure)
    (out / "elastodyn.csv").write_text("my,own\n1,2\n")  # a user's table of a report's name
    (out / "notes.md").write_text("Written by `symblade report`. My notes\n")
    assert written_by_symblade(out / "mode05.png") and not written_by_symblade(out / "mode09.png")
    again = ["report", TEST01, "--elements", "12", "--modes", "3", "--steps", "3", "--out",
             str(out)]
    assert main(again) == 2  # the earlier files are kept unless --force
    assert "exists (use --force" in capsys.readouterr().err
    assert (out / "mode05.png").exists() and (out / "report.html").exists()
    assert main([*again, "--force"]) == 0
    assert sorted(p.name for p in out.iterdir()) == [
        "campbell.png", "elastodyn.csv", "mode01.png", "mode02.png", "mode03.png", "mode09.png",
        "notes.md", "report.md"]
    listed = re.findall(r"\]\((mode\d+\.png)\)", (out / "report.md").read_text())
    assert listed == ["mode01.png", "mode02.png", "mode03.png"]
    assert (out / "elastodyn.csv").read_text() == "my,own\n1,2\n"

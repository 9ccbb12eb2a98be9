"""The command line: modes, paper (reduced), errors."""
import csv
import subprocess
import sys
from pathlib import Path

from symblade.reports import paper
from symblade.cli import main
from symblade.io.blade_toml import example_blade_path


def test_modes_prints_the_table(capsys):
    assert main(["modes", str(example_blade_path("II")), "--rotor-speed", "6", "--modes", "4"]) == 0
    out = capsys.readouterr().out
    assert "1. Lag" in out and "3.29" in out


def test_modes_reports_a_bad_file(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text("[blade]\nlength = 8\n")
    assert main(["modes", str(bad)]) == 2
    assert "missing table [section]" in capsys.readouterr().err


def test_python_dash_m_runs_help():
    done = subprocess.run([sys.executable, "-m", "symblade", "--help"], capture_output=True, text=True)
    assert done.returncode == 0 and "generate" in done.stdout


def test_reproduce_reduced_against_seed_tables():
    rows = [r for r in paper.seed_tables() if r["table"] in (4, 7)]
    reduced = (("symblade_32", 32, 3), ("symblade_64", 64, 3))
    out = paper.reproduce(reduced, rows)
    assert len(out) == 36
    for row in out:
        if row["table"] == 7:
            assert abs(row["symblade_64_vs_gyrblad_64_pct"]) < 0.03
        else:
            assert abs(row["symblade_64_vs_simpack_extrap_pct"]) < 0.05


def test_paper_command_writes_csv_and_report(tmp_path):
    assert main(["paper", "--out", str(tmp_path), "--tables", "6", "12", "--fan-steps", "15"]) == 0
    for name in paper.FIGURES:
        assert (tmp_path / name).stat().st_size > 10000, name
    with open(tmp_path / "tables.csv") as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == 36
    assert {"symblade_32", "symblade_64", "symblade_64_vs_gyrblad_64_pct", "symblade_label"} <= set(rows[0])
    for row in rows:
        if row["table"] == "12":
            assert abs(float(row["symblade_64_vs_gyrblad_64_pct"])) < 0.75
    report = (tmp_path / "report.md").read_text()
    assert "Table 12" in report
    # docs/validation.md (the command's --validation-doc on all tables) holds these two tables
    # as today's code gives them
    validation = (Path(__file__).resolve().parents[1] / "docs" / "validation.md").read_text()
    for table in (12, 6):
        section = report.split(f"## Table {table}:")[1].split("\n#")[0]
        assert section in validation, table


def test_paper_command_rejects_unknown_tables(tmp_path, capsys):
    assert main(["paper", "--out", str(tmp_path), "--tables", "13"]) == 2
    assert "no table 13" in capsys.readouterr().err

"""``symblade elastodyn --validate / --patch`` on the shipped IEA 15 MW ElastoDyn deck, one deck
and several: the deck's coefficients read here from the file's text, the differences and the
RMS deviations recomputed here from them, the patched file byte-identical but for its fifteen
coefficient values, and the errors naming the option or the line."""
import csv
import math
import re
import shutil

import numpy as np
import pytest

import symblade
from symblade.analysis.elastodyn_shapes import elastodyn_fits
from symblade.cli import main
from symblade.io.formats import read_blade_file

BLADE = symblade.data_path("blades/IEA-15-240-RWT_ElastoDyn_blade.dat")
MAIN = symblade.data_path("blades/IEA-15-240-RWT-Monopile_ElastoDyn.dat")
MESH = ["--elements", "24", "--modes", "8"]
LABEL = re.compile(r"^\s*(\S+)\s+(BldFl1Sh|BldFl2Sh|BldEdgSh)\((\d)\)")


def coefficients_in(path) -> dict:
    """{(shape, power): value} of the BldFl1Sh/BldFl2Sh/BldEdgSh lines, read from the text."""
    found = {}
    for line in path.read_text().splitlines():
        match = LABEL.match(line)
        if match:
            found[(match.group(2), int(match.group(3)))] = float(match.group(1))
    return found


@pytest.fixture(scope="module")
def fits():
    """symblade's fit of the blade file's blade at rest, as the command makes it."""
    return elastodyn_fits(read_blade_file(BLADE).blade, 0.0, 24, 8)


@pytest.fixture(scope="module")
def validated(tmp_path_factory, fits):
    directory = tmp_path_factory.mktemp("validate")
    table = directory / "validate.csv"
    return main(["elastodyn", str(BLADE), "--validate", "--csv", str(table), *MESH]), table


def test_validate_tables_the_deck_against_symblade(validated, fits, capsys):
    code, table = validated
    rows = list(csv.DictReader(table.open()))
    deck = coefficients_in(BLADE)
    assert len(deck) == 15 and len(rows) == 15
    for row in rows:
        key = (row["shape"], int(row["power"]))
        fitted = fits[row["shape"]].coefficients[key[1] - 2]
        assert float(row["deck_coefficient"]) == deck[key]
        assert float(row["symblade_coefficient"]) == fitted
        assert float(row["difference"]) == deck[key] - fitted
    for name, fit in fits.items():
        # the deck's polynomial against symblade's tip-normalised shape, evaluated here
        polynomial = sum(deck[(name, k)] * fit.x**k for k in range(2, 7))
        rms = math.sqrt(np.mean((polynomial - fit.shape) ** 2))
        row = next(r for r in rows if r["shape"] == name)
        assert math.isclose(float(row["deck_rms"]), rms, rel_tol=1e-5)
        expected = "agrees" if rms < 0.01 else "approximate" if rms < 0.1 else "differs"
        assert row["verdict"] == expected
    assert code == (1 if any(r["verdict"] == "differs" for r in rows) else 0)


def test_patch_changes_only_the_coefficient_values(tmp_path, fits, capsys):
    patched = tmp_path / "patched_blade.dat"
    assert main(["elastodyn", str(BLADE), "--patch", "--out", str(patched), *MESH]) == 0
    old, new = BLADE.read_bytes().splitlines(True), patched.read_bytes().splitlines(True)
    assert len(old) == len(new)
    changed = [k for k, (a, b) in enumerate(zip(old, new)) if a != b]
    assert len(changed) == 15
    for k in changed:  # the label and comment in the same bytes and columns
        assert LABEL.match(old[k].decode()) and old[k].split()[1:] == new[k].split()[1:]
        assert old[k].index(old[k].split()[1]) == new[k].index(new[k].split()[1])
    written = coefficients_in(patched)
    for name, fit in fits.items():
        assert tuple(written[(name, k)] for k in range(2, 7)) == fit.coefficients
    # the patched deck validates as symblade's own fit: no difference, the fit's own residual
    length = read_blade_file(MAIN).blade.length  # the file copied away from its main deck
    table = tmp_path / "again.csv"
    assert main(["elastodyn", str(patched), "--length", repr(length), "--validate", "--csv",
                 str(table), *MESH]) == 0
    rows = list(csv.DictReader(table.open()))
    assert all(float(r["difference"]) == 0.0 for r in rows)
    assert all(math.isclose(float(r["deck_rms"]), fits[r["shape"]].rms_residual, rel_tol=1e-5)
               for r in rows)
    assert "verdict: agrees" in capsys.readouterr().out
    # existing output kept without --force
    assert main(["elastodyn", str(BLADE), "--patch", "--out", str(patched), *MESH]) == 2
    assert "use --force" in capsys.readouterr().err


def test_a_batch_of_decks(tmp_path, capsys):
    """The main deck and a blade file beside its own main deck: a summary line each, one CSV;
    the main deck at its RotSpeed (read here from its text), the blade file at rest."""
    copy = tmp_path / "decks"
    copy.mkdir()
    shutil.copy(BLADE, copy / "other_blade.dat")
    (copy / "other_main.dat").write_text(MAIN.read_text().replace(
        "IEA-15-240-RWT_ElastoDyn_blade.dat", "other_blade.dat"))
    table = tmp_path / "all.csv"
    code = main(["elastodyn", str(MAIN), str(copy / "other_main.dat"), "--validate", "--csv",
                 str(table), "--patch", "--out", str(tmp_path / "patched"), *MESH])
    out = capsys.readouterr().out
    rpm = float(re.search(r"^(\S+)\s+RotSpeed", MAIN.read_text(), re.M).group(1))
    assert f"{rpm:g} rpm" in out
    summary = [line for line in out.split("summary:\n", 1)[1].splitlines()
               if line.startswith("  ")]
    assert [line.split()[-1] for line in summary] == [str(MAIN), str(copy / "other_main.dat")]
    rows = list(csv.DictReader(table.open()))
    decks = {str(MAIN), str(copy / "other_main.dat")}
    assert len(rows) == 30 and {r["deck"] for r in rows} == decks
    assert code in (0, 1)
    assert sorted(p.name for p in (tmp_path / "patched").iterdir()) == [
        "IEA-15-240-RWT_ElastoDyn_blade.dat", "other_blade.dat"]


def test_a_directory_stands_for_its_main_decks(tmp_path, capsys):
    """The shipped folder: its one main ElastoDyn file (the BeamDyn, HAWC2 and ElastoDyn blade
    .dat files beside it are none), validated as a batch; a folder without one is named."""
    code = main(["elastodyn", str(MAIN.parent), "--validate", *MESH])
    out = capsys.readouterr().out
    summary = [line.split()[-1] for line in out.split("summary:\n", 1)[1].splitlines()]
    assert summary == [str(MAIN)] and code in (0, 1)
    assert main(["elastodyn", str(tmp_path), "--validate"]) == 2
    assert capsys.readouterr().err == (f"symblade elastodyn: {tmp_path}: no main ElastoDyn file "
                                       "(a .dat with TipRad, HubRad and BldFile1) in this "
                                       "directory or below\n")


def test_the_same_blade_file_is_not_patched_twice(tmp_path, capsys):
    code = main(["elastodyn", str(MAIN), str(BLADE), "--patch", "--out", str(tmp_path), *MESH])
    assert code == 2
    assert "is already the patched blade file of" in capsys.readouterr().err


@pytest.mark.parametrize("arguments, message", [
    ([str(BLADE), str(MAIN)], "several files (2) or a directory need --validate or --patch"),
    ([str(BLADE), "--patch"], "--patch needs --out"),
    ([str(BLADE), "--csv", "x.csv"], "--csv is the table of --validate"),
    ([str(BLADE), "--validate", "--out", "x.dat"], "--out with --validate is the patched file's"),
    ([str(BLADE), "--validate", "--tables", "t"], "--tables takes one blade file, without"),
    ([str(BLADE), "--rpm", "-1"], "--rpm must be a finite rotor speed >= 0 [rpm], got -1.0"),
])
def test_deck_options_refused_by_name(arguments, message, capsys):
    assert main(["elastodyn", *arguments]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"symblade elastodyn: {message}") and err.count("\n") == 1


def test_a_deck_without_a_coefficient_line_is_named(tmp_path, capsys):
    deck = tmp_path / "blade.dat"
    deck.write_text("".join(line for line in BLADE.read_text().splitlines(True)
                            if "BldFl2Sh(4)" not in line))
    assert main(["elastodyn", str(deck), "--length", "117", "--validate", *MESH]) == 2
    assert "no BldFl2Sh(4) line" in capsys.readouterr().err


def test_a_deck_far_from_the_blade_differs(tmp_path, capsys):
    """BldFl1Sh set to x^6 (flat to mid-span, nothing like a bending mode): 'differs' and exit
    code 1."""
    deck = tmp_path / "blade.dat"
    text = BLADE.read_text()
    for power in range(2, 7):
        text = re.sub(rf"^\S+(\s+BldFl1Sh\({power}\))", ("1.0" if power == 6 else "0.0") + r"\1",
                      text, flags=re.M)
    deck.write_text(text)
    assert main(["elastodyn", str(deck), "--length", "117", "--validate", *MESH]) == 1
    out = capsys.readouterr().out
    assert re.search(r"^BldFl1Sh .* differs$", out, re.M) and "verdict: differs" in out

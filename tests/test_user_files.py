"""A user's own files end to end: main ElastoDyn decks and BeamDyn primary files read for their
blades, ``--primary``, ``symblade examples``, ``symblade report``, and a ModalResult drawn and
saved (plot_mode, to_json, save, symblade.results.read_modes_json)."""
import dataclasses
import json
import math
import shutil

import numpy as np
import pytest

import symblade
from symblade.cli import main
from symblade.errors import InputError, InputFileError
from symblade.io import elastodyn
from symblade.io.formats import detect_format, read_blade_file

ELASTODYN_BLADE = "IEA-15-240-RWT_ElastoDyn_blade.dat"
ELASTODYN_MAIN = "IEA-15-240-RWT-Monopile_ElastoDyn.dat"
BEAMDYN_BLADE = "IEA-15-240-RWT_BeamDyn_blade.dat"
BEAMDYN_PRIMARY = "IEA-15-240-RWT_BeamDyn.dat"
TEST01 = "Test01_nonunif_blade.bmi"


def _sections(blade):
    return blade.section.stations, blade.section.sections


def test_shipped_main_and_primary_files_are_told_apart():
    assert detect_format(symblade.data_path(ELASTODYN_MAIN)) == "elastodyn_main"
    assert detect_format(symblade.data_path(BEAMDYN_PRIMARY)) == "beamdyn_primary"
    assert detect_format(symblade.data_path(ELASTODYN_BLADE)) == "elastodyn"
    assert detect_format(symblade.data_path(BEAMDYN_BLADE)) == "beamdyn"


def test_shipped_main_deck_gives_the_blade_its_geometry_and_speed():
    """The numbers as printed in the shipped main file (TipRad 120.97, HubRad 3.97, PreCone(1)
    -4, RotSpeed 7.55 rpm)."""
    read = read_blade_file(symblade.data_path(ELASTODYN_MAIN))
    assert math.isclose(read.blade.length, 120.97 - 3.97, rel_tol=1e-15)
    assert read.blade.hub_radius == 3.97 and read.blade.precone_deg == -4.0
    assert math.isclose(read.rotor_speed_hz, 7.55 / 60.0, rel_tol=1e-15)


def test_main_deck_in_another_folder(tmp_path):
    """A deck of the test's own numbers naming its blade file in a sub-folder, as written."""
    (tmp_path / "blades").mkdir()
    blade_file = tmp_path / "blades" / "my_blade.dat"
    shutil.copyfile(symblade.data_path(ELASTODYN_BLADE), blade_file)
    deck = tmp_path / "turbine_ElastoDyn.dat"
    deck.write_text("------- ELASTODYN INPUT FILE ----\ntest deck\n"
                    "12.0   RotSpeed    - rotor speed (rpm)\n"
                    "50.0   TipRad      - tip radius (m)\n2.0   HubRad   - hub radius (m)\n"
                    "2.5   PreCone(1)  - cone (deg)\n"
                    '"blades/my_blade.dat"   BldFile1  - blade 1\n'
                    '"blades/my_blade.dat"   BldFile2  - blade 2\n')
    read = read_blade_file(deck)
    assert read.format == "elastodyn_main" and read.rotor_speed_hz == 0.2
    assert read.blade.length == 48.0 and read.blade.hub_radius == 2.0
    assert read.blade.precone_deg == 2.5
    alone = symblade.read_elastodyn(blade_file, length=48.0, hub_radius=2.0, precone_deg=2.5)
    assert _sections(read.blade) == _sections(alone)
    # the options override the deck
    assert read_blade_file(deck, length=40.0, hub_radius=1.0).blade.length == 40.0
    deck.write_text(deck.read_text().replace("blades/my_blade.dat", "elsewhere/none.dat"))
    with pytest.raises(InputFileError, match=r"turbine_ElastoDyn.dat:7: BldFile1 names "
                                             r"'elsewhere/none.dat'"):
        read_blade_file(deck)
    deck.write_text(deck.read_text().replace("50.0   TipRad", "1.0   TipRad"))
    with pytest.raises(InputFileError, match="turbine_ElastoDyn.dat:4: TipRad must exceed HubRad"):
        elastodyn.read_elastodyn_main(deck)
    # each field's own line
    deck.write_text(deck.read_text().replace("1.0   TipRad", "50.0   TipRad").replace(
        "2.0   HubRad", "-2.0   HubRad"))
    with pytest.raises(InputFileError, match="turbine_ElastoDyn.dat:5: HubRad must be >= 0, got "
                                             "-2.0"):
        elastodyn.read_elastodyn_main(deck)
    deck.write_text(deck.read_text().replace("-2.0   HubRad", "2.0   HubRad").replace(
        "2.5   PreCone(1)", "1e6   PreCone(1)"))
    with pytest.raises(InputFileError, match=r"turbine_ElastoDyn.dat:6: PreCone\(1\) must lie "
                                             r"within \+-90 deg, got 1000000.0"):
        elastodyn.read_elastodyn_main(deck)


@pytest.fixture(scope="module")
def lonely_beamdyn(tmp_path_factory):
    """The BeamDyn blade file alone in one folder, its primary file in another."""
    folder = tmp_path_factory.mktemp("beamdyn")
    (folder / "blade").mkdir()
    (folder / "primary").mkdir()
    blade = folder / "blade" / BEAMDYN_BLADE
    primary = folder / "primary" / BEAMDYN_PRIMARY
    shutil.copyfile(symblade.data_path(BEAMDYN_BLADE), blade)
    shutil.copyfile(symblade.data_path(BEAMDYN_PRIMARY), primary)
    primary.write_text(primary.read_text().replace(f'"{BEAMDYN_BLADE}"',
                                                   f'"../blade/{BEAMDYN_BLADE}"'))
    return blade, primary


def test_beamdyn_primary_given_or_read_itself(lonely_beamdyn):
    blade_file, primary = lonely_beamdyn
    expected = symblade.read_beamdyn(symblade.data_path(BEAMDYN_BLADE))
    for read in (read_blade_file(blade_file, primary=primary), read_blade_file(primary)):
        assert read.blade.axis is not None
        assert read.blade.length == expected.length
        assert _sections(read.blade) == _sections(expected)
    with pytest.raises(InputError, match="primary="):
        read_blade_file(symblade.data_path(TEST01), primary=primary)


def test_cli_reads_main_decks_and_primary_files(lonely_beamdyn, capsys):
    blade_file, primary = lonely_beamdyn
    assert main(["modes", str(symblade.data_path(ELASTODYN_MAIN)), "--elements", "12",
                 "--modes", "2"]) == 0
    out = capsys.readouterr().out
    assert f"n = {7.55 / 60:g} Hz" in out and "1. Flap" in out
    assert main(["modes", str(blade_file)]) == 2  # no length, no primary file beside
    err = capsys.readouterr().err
    assert "--length" in err and "--primary" in err and err.count("\n") == 1
    runs = []
    for argv in ([str(blade_file), "--primary", str(primary)], [str(primary)]):
        assert main(["modes", *argv, "--elements", "8", "--modes", "2"]) == 0
        runs.append([line for line in capsys.readouterr().out.splitlines()
                     if line.strip()[:1].isdigit()])
    assert runs[0] == runs[1] and len(runs[0]) == 2
    assert main(["modes", str(symblade.data_path(TEST01)), "--primary", str(primary)]) == 2
    assert "--primary" in capsys.readouterr().err


def test_examples_list_and_copy(tmp_path, capsys):
    from symblade.io.shipped import shipped_names

    names = shipped_names()
    assert main(["examples"]) == 0
    listed = capsys.readouterr().out
    assert all(name in listed for name in names)
    assert main(["examples", "--copy", str(tmp_path)]) == 0
    capsys.readouterr()
    for name in names:
        assert (tmp_path / name).read_bytes() == symblade.data_path(name).read_bytes()
    # the copies find each other: the primary file its blade, the blade file its main deck
    copied = read_blade_file(tmp_path / "blades" / ELASTODYN_BLADE)
    assert copied.blade.length == 117.0
    assert read_blade_file(tmp_path / "blades" / BEAMDYN_PRIMARY).format == "beamdyn_primary"
    assert main(["examples", "--copy", str(tmp_path)]) == 2
    assert "--force" in capsys.readouterr().err
    assert main(["examples", "--copy", str(tmp_path), "--force"]) == 0


@pytest.fixture(scope="module")
def test01_result():
    case = symblade.read_bmodes(symblade.data_path(TEST01))
    return symblade.solve(case.blade, case.rotor_speed_hz, 12, 5)


def test_json_round_trip(test01_result, tmp_path):
    # damped: the damped and natural frequencies and the ratios differ from mode to mode
    result = symblade.solve(dataclasses.replace(test01_result.blade,
                                                damping=symblade.Damping.rayleigh(stiffness=1e-3)),
                            test01_result.rotor_speed_hz, 12, 5)
    assert result.damping_ratios.min() > 0
    path = tmp_path / "modes.json"
    result.save(path)
    read = symblade.results.read_modes_json(path)
    assert np.array_equal(read["frequency_hz"], result.frequencies_hz)
    assert np.array_equal(read["natural_frequency_hz"], result.natural_frequencies_hz)
    assert np.array_equal(read["damping_ratio"], result.damping_ratios)
    assert np.array_equal(read["mode_shapes"], result.mode_shapes)
    assert np.array_equal(read["station"], result.node_positions)
    assert np.array_equal(read["participation"], result.participation)
    assert read["label"] == list(result.labels)
    assert read["label_source"] == list(result.label_sources)
    assert read["metadata"]["rotor_speed_hz"] == result.rotor_speed_hz
    assert read["metadata"]["blade"]["hub_radius_m"] == result.blade.hub_radius
    with pytest.raises(FileExistsError):
        result.save(path)
    result.save(path, overwrite=True)
    document = json.loads(path.read_text())
    del document["modes"][1]["shape_imag"]
    path.write_text(json.dumps(document))
    with pytest.raises(InputFileError, match="no field 'shape_imag'"):
        symblade.results.read_modes_json(path)
    path.write_text('{"format": "something else"}')
    with pytest.raises(InputFileError, match="not a symblade modes JSON file"):
        symblade.results.read_modes_json(path)
    path.write_text("{")
    with pytest.raises(InputFileError, match="not JSON"):
        symblade.results.read_modes_json(path)


def test_plot_mode(test01_result):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    result = test01_result
    figure = result.plot_mode(1)
    assert len(figure.axes) == 4
    line = figure.axes[0].get_lines()[0]
    assert np.array_equal(line.get_xdata(), result.node_positions)
    assert f"mode 2: {result.labels[1]}" in figure.axes[0].get_title()
    plt.close(figure)
    figure = result.plot_mode(-1, style="deformed")
    assert f"mode 5: {result.labels[4]}" in figure.axes[0].get_title()
    plt.close(figure)
    figure = result.plot_mode(f"  {result.labels[2].upper()} ")  # (by its label)
    assert f"mode 3: {result.labels[2]}" in figure.axes[0].get_title()
    plt.close(figure)
    for bad in (5, 1.0, True):
        with pytest.raises(InputError, match="index must be"):
            result.plot_mode(bad)
    with pytest.raises(InputError, match="no mode of this result has that label; its labels: "
                                         + result.labels[0]):
        result.plot_mode("7. Flap")
    with pytest.raises(InputError, match="style must be"):
        result.plot_mode(0, style="movie")


def test_report(tmp_path, capsys):
    out = tmp_path / "report"
    argv = ["report", str(symblade.data_path(TEST01)), "--elements", "12", "--modes", "4",
            "--steps", "3", "--out", str(out)]
    assert main(argv) == 0
    assert "wrote 6 files" in capsys.readouterr().out
    names = {"report.md", "campbell.png", "mode01.png", "mode02.png", "mode03.png", "mode04.png"}
    assert {p.name for p in out.iterdir()} == names
    text = (out / "report.md").read_text()
    case = symblade.read_bmodes(symblade.data_path(TEST01))
    result = symblade.solve(case.blade, case.rotor_speed_hz, 12, 4)
    for k, (f, label) in enumerate(zip(result.frequencies_hz, result.labels), 1):
        assert f"| {k} | {f:.4f} | {label} |" in text
    # the fan runs to 1.25 x the file's 60 rpm, its table to the last speed
    assert "| branch | 0 rpm | 37.5 rpm | 75 rpm |" in text
    assert "BldFl1Sh(2)" in text and text.count("![") == 5
    assert main(argv) == 2
    assert "use --force" in capsys.readouterr().err
    for bad in (["--steps", "1"], ["--to", "0"], ["--rpm", "-3"]):
        assert main([*argv, "--force", *bad]) == 2
        err = capsys.readouterr().err
        assert err.startswith("symblade report: --steps must be") and err.count("\n") == 1
    assert main([*argv, "--force", "--rpm", "30", "--to", "40"]) == 0
    assert "| branch | 0 rpm | 20 rpm | 40 rpm |" in (out / "report.md").read_text()

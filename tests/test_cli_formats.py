"""The command line reads every blade format, tells them apart, and names its own options in
errors; `symblade elastodyn`, the Campbell options of `symblade fan`, `--version`."""
import pytest

import symblade
from symblade.cli import main
from symblade.io.formats import UnknownFormatError, detect_format, read_blade_file

DATA = {"toml": "princeton_I.toml", "bmodes": "blades/Test01_nonunif_blade.bmi",
        "hawc2": "blades/DTU_10MW_RWT_Blade_st.dat",
        "elastodyn": "blades/IEA-15-240-RWT_ElastoDyn_blade.dat"}


@pytest.mark.parametrize("kind", sorted(DATA))
def test_formats_detected(kind):
    assert detect_format(symblade.data_path(DATA[kind])) == kind


def test_unknown_format(tmp_path):
    path = tmp_path / "notes.txt"
    path.write_text("nothing here\n")
    with pytest.raises(UnknownFormatError, match="unknown blade file format"):
        read_blade_file(path)


@pytest.mark.parametrize("kind", sorted(DATA))
def test_modes_reads_every_format(kind, capsys):
    argv = ["modes", str(symblade.data_path(DATA[kind])), "--elements", "16", "--modes", "3"]
    if kind == "elastodyn":
        argv += ["--length", "117"]
    assert main(argv) == 0
    assert "1. Flap" in capsys.readouterr().out


def test_errors_name_options(tmp_path, capsys):
    elastodyn = tmp_path / "blade.dat"  # alone: the main ElastoDyn file is shipped beside it
    elastodyn.write_text(symblade.data_path(DATA["elastodyn"]).read_text())
    assert main(["modes", str(elastodyn)]) == 2
    assert "--length" in capsys.readouterr().err
    assert main(["modes", str(symblade.data_path(DATA["toml"])), "--elements", "0"]) == 2
    err = capsys.readouterr().err
    assert "--elements must be" in err and "n_elements" not in err
    assert main(["fan", str(symblade.data_path(DATA["toml"])), "--steps", "1"]) == 2
    assert "--steps" in capsys.readouterr().err
    # refused before the speeds are allocated (8 GB) or any is solved
    assert main(["fan", str(symblade.data_path(DATA["toml"])), "--steps", "1000000000",
                 "--to", "7"]) == 2
    assert "a fan diagram of 1000000000 rotor speeds keeps" in capsys.readouterr().err
    assert main(["report", str(symblade.data_path(DATA["toml"])), "--steps", "1000000000",
                 "--out", str(tmp_path / "report")]) == 2
    assert "a fan diagram of 1000000000 rotor speeds keeps" in capsys.readouterr().err
    assert not (tmp_path / "report").exists()
    assert main(["stability", "--steps", "1000000000", "--out", str(tmp_path / "sweeps")]) == 2
    assert "a stability sweep of 1000000000 values keeps" in capsys.readouterr().err
    assert main(["modes", str(symblade.data_path(DATA["hawc2"])), "--set", "1", "9"]) == 2
    assert "no set #1 $9" in capsys.readouterr().err
    # a field of the file keeps its name: it is no option
    flat = tmp_path / "flat.toml"
    flat.write_text(symblade.data_path(DATA["toml"]).read_text().replace(
        "length = 8.0", "length = 0.0", 1))
    assert main(["modes", str(flat)]) == 2
    assert "Blade.length must be positive, got 0.0" in capsys.readouterr().err
    unknown = tmp_path / "blade.xyz"
    unknown.write_text("1 2 3\n")
    assert main(["fan", str(unknown)]) == 2
    assert capsys.readouterr().err.count("\n") == 1


def test_version(capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["--version"])
    assert exit_.value.code == 0 and capsys.readouterr().out.strip() == \
        f"symblade {symblade.__version__}"


def test_fan_campbell_options(tmp_path, capsys):
    crossings, plot = tmp_path / "crossings.csv", tmp_path / "campbell.png"
    assert main(["fan", str(symblade.data_path(DATA["hawc2"])), "--rpm", "--to", "12",
                 "--steps", "7", "--modes", "2", "--elements", "24", "--orders", "3", "6",
                 "--rated", "9.6", "--crossings", str(crossings), "--plot", str(plot)]) == 0
    out = capsys.readouterr().out
    assert "[rpm]" in out and "1. Flap x 6P" in out
    lines = crossings.read_text().splitlines()
    assert lines[0] == "branch,order,rotor_speed_hz,rpm,frequency_hz"
    assert lines[1].startswith("1. Flap,6P,") and 6.0 < float(lines[1].split(",")[3]) < 6.8
    assert plot.stat().st_size > 0
    # solved for instead of interpolated: about the deformed state of the curved blade, the
    # first flap branch at 6P there (a solve at that speed)
    refined = tmp_path / "refined.csv"
    assert main(["fan", str(symblade.data_path(DATA["hawc2"])), "--rpm", "--to", "12",
                 "--steps", "7", "--modes", "2", "--elements", "24", "--orders", "6",
                 "--crossings", str(refined), "--refine-crossings"]) == 0
    row = refined.read_text().splitlines()[1].split(",")
    rpm = float(row[3])
    assert row[:2] == ["1. Flap", "6P"] and rpm != float(lines[1].split(",")[3])
    assert abs(rpm / float(lines[1].split(",")[3]) - 1.0) < 0.01
    flap = symblade.solve(symblade.read_blade_file(symblade.data_path(DATA["hawc2"])).blade,
                          rpm / 60.0, 24, 2)
    assert flap.labels[0] == "1. Flap"
    assert abs(flap.frequencies_hz[0] / (6.0 * rpm / 60.0) - 1.0) < 1e-8


def test_elastodyn_command(tmp_path, capsys):
    out, tables = tmp_path / "shapes.dat", tmp_path / "tables"
    assert main(["elastodyn", str(symblade.data_path(DATA["elastodyn"])), "--length", "117",
                 "--rpm", "7.56", "--elements", "48", "--out", str(out),
                 "--tables", str(tables)]) == 0
    from symblade.io.elastodyn import read_mode_shapes

    shapes = read_mode_shapes(out)
    assert all(abs(sum(c) - 1.0) < 1e-12 for c in shapes.values())
    assert sorted(p.name for p in tables.iterdir()) == ["BldEdgSh.csv", "BldFl1Sh.csv",
                                                       "BldFl2Sh.csv"]
    last = (tables / "BldFl1Sh.csv").read_text().splitlines()[-1].split(",")
    assert float(last[0]) == 1.0 and abs(float(last[1]) - 1.0) < 1e-12
    assert "MAC fit" in capsys.readouterr().out

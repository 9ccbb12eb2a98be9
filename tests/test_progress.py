"""Progress bars on sweeps, fans and the paper's tables: shown on request, quiet when standard
error is not a terminal (as under pytest's capture)."""
import numpy as np

import symblade
from symblade.kernel_cache import COMPILING_NOTE
from symblade.reports import paper


def without_compiling_note(err: str) -> str:
    """Standard error less the library's one compile note (a log's too; written by whichever
    test first compiles in this process)."""
    return err.replace(COMPILING_NOTE + "\n", "", 1)


def test_sweep_progress(capsys):
    blade = symblade.princeton_blade("I")
    symblade.sweep(blade, [0.0, 1.0], n_elements=8, n_modes=2)
    assert without_compiling_note(capsys.readouterr().err) == ""
    symblade.sweep(blade, [0.0, 1.0], n_elements=8, n_modes=2, progress=True)
    assert "sweep" in capsys.readouterr().err


def test_fan_progress(capsys):
    blade = symblade.princeton_blade("I")
    symblade.fan_diagram(blade, np.linspace(0, 1, 3), 8, 2, threads=1)
    assert without_compiling_note(capsys.readouterr().err) == ""
    symblade.fan_diagram(blade, np.linspace(0, 1, 3), 8, 2, threads=1, progress=True)
    assert "fan diagram" in capsys.readouterr().err


def test_paper_progress(capsys):
    rows = [r for r in paper.seed_tables() if r["table"] == 7][:2]
    paper.reproduce(discretisations=(("symblade_8", 8, 3),), rows=rows)
    assert without_compiling_note(capsys.readouterr().err) == ""
    paper.reproduce(discretisations=(("symblade_8", 8, 3),), rows=rows, progress=True)
    assert "paper tables" in capsys.readouterr().err


def test_progress_off_a_terminal_is_a_line_per_step(capsys):
    """Asked for where standard error is no terminal (a log, a pipe): plain lines, no bar."""
    blade = symblade.princeton_blade("I")
    symblade.fan_diagram(blade, np.linspace(0, 1, 3), 8, 2, threads=1, progress=True)
    lines = without_compiling_note(capsys.readouterr().err).splitlines()
    assert [line.split(",")[0] for line in lines] == ["fan diagram: 1/3 speeds",
                                                      "fan diagram: 2/3 speeds",
                                                      "fan diagram: 3/3 speeds"]
    assert not any("\r" in line for line in lines)


def test_cli_fan_progress_in_a_log(capsys):
    from symblade.cli import main

    assert main(["fan", str(symblade.data_path("Test01_nonunif_blade.bmi")), "--to", "1",
                 "--steps", "3", "--elements", "8", "--modes", "2", "--threads", "1"]) == 0
    err = capsys.readouterr().err
    assert "fan diagram: 3/3 speeds" in err


def test_the_fan_closes_its_bar_when_a_solve_fails(monkeypatch):
    """An error in the middle of a fan (here a solve that fails at the second speed) leaves no
    bar open on the terminal."""
    import pytest

    from symblade.analysis import fan

    blade = symblade.princeton_blade("I")
    first = symblade.solve(blade, 0.0, n_elements=8, n_modes=2)
    bars = []

    class Bar:
        def __init__(self, *arguments, **options):
            self.closed = False
            bars.append(self)

        def update(self, steps):
            pass

        def close(self):
            self.closed = True

    def solve_at(speed):
        if speed > 0.0:
            raise RuntimeError("a solve that fails")
        return first

    monkeypatch.setattr(fan, "progress_bar", Bar)
    with pytest.raises(RuntimeError, match="a solve that fails"):
        fan._track(blade, np.array([0.0, 1.0]), solve_at, lambda result: None, 2, 0.8, 2, True)
    assert [bar.closed for bar in bars] == [True]

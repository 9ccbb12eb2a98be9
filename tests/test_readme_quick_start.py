"""The README's quick start on the user's own blade runs as written: each command of its shell
block, in order, in a fresh directory (in-process, through symblade.cli.main)."""
import re
import shlex
from pathlib import Path

from symblade.cli import main

ROOT = Path(__file__).resolve().parents[1]


def quick_start_commands() -> list:
    text = (ROOT / "README.md").read_text()
    section = text.split("## Your own blade", 1)[1].split("\n## ", 1)[0]
    block = re.search(r"```sh\n(.*?)```", section, re.S).group(1)
    return [shlex.split(line) for line in block.splitlines() if line.strip()]


def test_the_quick_start_runs_as_written(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    commands = quick_start_commands()
    assert commands and all(words[0] == "symblade" for words in commands)
    assert commands[0][:2] == ["symblade", "examples"]  # the files the others read
    for words in commands:
        assert main(words[1:]) == 0, (words, capsys.readouterr().err[-2000:])
    out = capsys.readouterr().out
    assert "1. Flap" in out and "1. Lag" in out
    assert (tmp_path / "campbell.png").stat().st_size > 0
    assert (tmp_path / "test01-report" / "report.md").exists()

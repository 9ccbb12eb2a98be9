"""What a writer does with what is already at its path: links followed, character devices and FIFOs
written through (never replaced), directories refused by name, dead writers' temporary files
removed; and files that read back exactly (the fan CSV's numbers, a modes CSV with a BOM)."""
import csv
import fcntl
import os
import stat
import threading

import numpy as np
import pytest

import symblade
from symblade import InputError, results
from symblade.analysis.fan import FanDiagram
from symblade.files import NotARegularFile, atomic_output, remove_stale_temporaries


@pytest.fixture(scope="module")
def fem():
    return symblade.solve(symblade.princeton_blade("IV"), 6.0, 4, 3)


@pytest.fixture
def no_replace(monkeypatch):
    """os.replace and os.link fail the test: a device or FIFO must never be renamed over."""
    def forbidden(*args, **kwargs):
        raise AssertionError(f"renamed over {args}")

    monkeypatch.setattr(os, "replace", forbidden)
    monkeypatch.setattr(os, "link", forbidden)


def test_a_symbolic_link_is_followed_and_stays_a_link(tmp_path, fem):
    target, link = tmp_path / "data" / "modes.csv", tmp_path / "latest.csv"
    target.parent.mkdir()
    target.write_text("old")
    link.symlink_to(target)
    with pytest.raises(results.ResultsFileExists):
        results.write_modes_csv(fem, link)
    results.write_modes_csv(fem, link, overwrite=True)
    assert link.is_symlink() and os.readlink(link) == str(target)
    assert np.array_equal(results.read_modes_csv(target)["frequency_hz"], fem.frequencies_hz)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["data", "latest.csv"]
    assert sorted(p.name for p in target.parent.iterdir()) == ["modes.csv"]


def test_a_dangling_link_creates_its_target(tmp_path, fem):
    link = tmp_path / "latest.csv"
    link.symlink_to(tmp_path / "new.csv")
    results.write_modes_csv(fem, link, overwrite=True)
    assert link.is_symlink() and (tmp_path / "new.csv").is_file()


def test_a_fifo_is_written_through(tmp_path, fem, no_replace):
    fifo = tmp_path / "pipe.csv"
    os.mkfifo(fifo)
    received = []
    reader = threading.Thread(target=lambda: received.append(fifo.read_text()), daemon=True)
    reader.start()
    results.write_modes_csv(fem, fifo, overwrite=True)
    reader.join(10)
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)
    assert received and received[0].startswith("# symblade modes; kind=fem")
    assert [p.name for p in tmp_path.iterdir()] == ["pipe.csv"]


def test_a_character_device_is_written_through_never_replaced(fem, no_replace):
    results.write_modes_csv(fem, "/dev/null", overwrite=True)
    with pytest.raises(OSError, match="No space left on device"):
        results.write_modes_csv(fem, "/dev/full", overwrite=True)
    for device in ("/dev/null", "/dev/full"):
        assert stat.S_ISCHR(os.lstat(device).st_mode)
    assert not [name for name in os.listdir("/dev") if ".tmp" in name]


def test_a_directory_or_a_link_to_one_is_refused_by_name(tmp_path, fem):
    directory = tmp_path / "out.csv"
    directory.mkdir()
    with pytest.raises(NotARegularFile, match=f"{directory} is a directory"):
        results.write_modes_csv(fem, directory, overwrite=True)
    link = tmp_path / "link.csv"
    link.symlink_to(directory)
    with pytest.raises(NotARegularFile, match=f"{directory} \\(the target of the link {link}\\) "
                                              "is a directory"):
        results.write_modes_csv(fem, link, overwrite=True)
    assert directory.is_dir() and link.is_symlink()


@pytest.mark.parametrize("overwrite", ["no", 1, None, "False"])
def test_overwrite_must_be_a_bool(tmp_path, fem, overwrite):
    path = tmp_path / "modes.csv"
    path.write_text("precious")
    with pytest.raises(InputError, match=f"overwrite must be True or False, got {overwrite!r}"):
        results.write_modes_csv(fem, path, overwrite=overwrite)
    assert path.read_text() == "precious"


def test_temporary_files_of_killed_writers_are_removed_on_the_next_write(tmp_path, fem):
    target = tmp_path / "modes.csv"
    dead = [tmp_path / ".modes.csv.0badf00d.tmp.csv", tmp_path / ".modes.csv.deadbeef.tmp.csv"]
    alive = tmp_path / ".modes.csv.c0ffee00.tmp.csv"  # a writer still at work holds its lock
    others = [tmp_path / ".other.csv.0badf00d.tmp.csv", tmp_path / ".modes.csv.keep.tmp.csv"]
    for path in (*dead, alive, *others):
        path.write_text("partial")
    held = os.open(alive, os.O_RDONLY)
    fcntl.flock(held, fcntl.LOCK_EX)
    try:
        results.write_modes_csv(fem, target)
    finally:
        os.close(held)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        [target.name, alive.name, *(p.name for p in others)])
    assert remove_stale_temporaries(target) == [alive]  # its writer gone, it goes too


def test_a_writer_locks_its_temporary_file_while_it_writes(tmp_path):
    target = tmp_path / "table.txt"
    with atomic_output(target) as temporary:
        temporary.write_text("half")
        assert remove_stale_temporaries(target) == [] and temporary.exists()
    assert target.read_text() == "half"


def test_a_modes_csv_with_a_byte_order_mark_is_read(tmp_path, fem):
    plain, marked = tmp_path / "modes.csv", tmp_path / "bom.csv"
    results.write_modes_csv(fem, plain)
    marked.write_bytes(b"\xef\xbb\xbf" + plain.read_bytes())  # as a spreadsheet saves it
    back = results.read_modes_csv(marked)
    assert np.array_equal(back["frequency_hz"], fem.frequencies_hz)
    assert np.array_equal(back["mode_shapes"], fem.mode_shapes)
    headerless = tmp_path / "headerless.csv"  # the older form, without the first line
    headerless.write_bytes(b"\xef\xbb\xbf" + b"".join(plain.read_bytes().splitlines(True)[1:]))
    assert np.array_equal(results.read_modes_csv(headerless)["frequency_hz"], fem.frequencies_hz)


def test_the_fan_csv_keeps_every_digit(tmp_path):
    speeds = np.array([100.0, 100.00001, 100.00002, 1 / 3])
    rng = np.random.default_rng(5)
    frequencies = 1.0 + rng.random((4, 2)) / 7.0
    participation = rng.random((4, 2, 4))
    fan = FanDiagram(blade=symblade.princeton_blade("IV"), rotor_speeds_hz=speeds,
                     frequencies_hz=frequencies, labels=["1. Flap", "1. Lag"],
                     mac=rng.random((3, 2)), requested=np.ones(4, dtype=bool),
                     participation=participation, mac_threshold=0.9)
    path = tmp_path / "fan.csv"
    results.write_fan_csv(fan, path)
    with open(path, newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert len({r["rotor_speed_hz"] for r in rows}) == 4
    assert np.array_equal([float(r["rotor_speed_hz"]) for r in rows[::2]], speeds)
    assert np.array_equal(np.reshape([float(r["frequency_hz"]) for r in rows], (4, 2)),
                          frequencies)
    assert np.array_equal([float(r["mac_to_next"]) for r in rows[:6]], fan.mac.ravel())
    shares = [[float(r[f"share_{c}"]) for c in ("flap", "lag", "torsion", "elongation")]
              for r in rows]
    assert np.array_equal(np.reshape(shares, (4, 2, 4)), participation)


def test_the_temporary_file_of_a_writer_killed_by_sigkill_goes_with_the_next_write(tmp_path, fem):
    import signal
    import subprocess
    import sys

    target = tmp_path / "modes.csv"
    writer = subprocess.Popen(
        [sys.executable, "-c", "import sys, time\n"
         "from symblade.files import atomic_output\n"
         "with atomic_output(sys.argv[1]) as temporary:\n"
         "    temporary.write_text('half a file')\n"
         "    print(temporary, flush=True)\n"
         "    time.sleep(600)\n", str(target)],
        stdout=subprocess.PIPE, text=True, env={**os.environ, "PYTHONPATH": os.pathsep.join(
            [os.path.dirname(os.path.dirname(symblade.__file__)), os.environ.get("PYTHONPATH", "")])})
    try:
        temporary = writer.stdout.readline().strip()
        assert os.path.basename(temporary).startswith(".modes.csv.")
        results.write_modes_csv(fem, tmp_path / "other.csv")  # another target: not touched
        assert remove_stale_temporaries(target) == []  # its writer lives and holds the lock
        writer.send_signal(signal.SIGKILL)
        writer.wait(30)
    finally:
        writer.kill()
        writer.stdout.close()
    assert os.path.exists(temporary)  # what SIGKILL leaves behind
    results.write_modes_csv(fem, target)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["modes.csv", "other.csv"]

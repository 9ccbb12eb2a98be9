"""symblade.sweep under faults: dead workers, failed futures, unstable points, partial output."""
import dataclasses
import importlib
import math
import os
import re
import warnings
from concurrent.futures import BrokenExecutor, Executor, Future, ProcessPoolExecutor

import numpy as np
import pandas as pd
import pytest
import scipy.linalg as sla

import symblade
from symblade.fem.assembly import assemble
from symblade.linalg.gyroscopic import _dense
from symblade.io.results import ResultsFileExists
from symblade.analysis.modal import system_matrices

N_ELEMENTS = 8
N_MODES = 3
SPEEDS = [0.0, 4.0]
PARENT = os.getpid()
sweep_module = importlib.import_module("symblade.analysis.sweeps")


def _unpickle_in_parent_only(parent, fields):
    """Unpickling a KillerBlade outside the test process ends that process on the spot, as a
    segfault or the OOM killer would end a worker."""
    if os.getpid() != parent:
        os._exit(17)
    return KillerBlade(**fields)


@dataclasses.dataclass(frozen=True)
class KillerBlade(symblade.Blade):
    def __reduce__(self):
        fields = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        return _unpickle_in_parent_only, (PARENT, fields)


def blade_sets(killer_at=None):
    base = symblade.princeton_blade("IV")
    sets = []
    for k, length in enumerate((7.0, 8.0, 9.0, 10.0, 11.0)):
        cls = KillerBlade if k == killer_at else symblade.Blade
        sets.append(({"case": k, "length_m": length}, cls(length=length, section=base.section)))
    return sets


@pytest.fixture(scope="module")
def serial():
    return symblade.sweep(blade_sets(), SPEEDS, n_elements=N_ELEMENTS, n_modes=N_MODES)


def test_a_killed_worker_fails_its_point_and_every_other_point_is_returned(serial, tmp_path):
    output = tmp_path / "partial.csv"
    with ProcessPoolExecutor(max_workers=2) as executor:
        frame = symblade.sweep(blade_sets(killer_at=2), SPEEDS, n_elements=N_ELEMENTS,
                               n_modes=N_MODES, executor=executor, output=output)
    failed = frame[frame["status"] == "failed"]
    assert list(failed["case"]) == [2, 2] and list(failed["rotor_speed_hz"]) == SPEEDS
    assert (failed["length_m"] == 9.0).all()  # the point keeps its parameters
    assert all(e.startswith("BrokenProcessPool: ") for e in failed["error"])
    others = frame[frame["case"] != 2].reset_index(drop=True)
    expected = serial[serial["case"] != 2].reset_index(drop=True)
    pd.testing.assert_frame_equal(others, expected, check_exact=True)
    # the failed rows sit where the point's rows would: sweep order is kept
    assert list(frame["case"]) == [c for c in range(5) for _ in SPEEDS
                                   for _ in range(1 if c == 2 else N_MODES)]
    written = pd.read_csv(output, keep_default_na=False, na_values=[""])
    assert len(written) == len(frame) and list(written.columns) == list(frame.columns)
    assert np.array_equal(written["frequency_hz"].to_numpy(), frame["frequency_hz"].to_numpy(),
                          equal_nan=True)
    assert list(written["status"]) == list(frame["status"])


class _FlakyExecutor(Executor):
    """Runs the worker in this process; the future of the point at ``fail_speed`` fails as a
    lost worker's would, or every submission raises ``BrokenExecutor`` once ``broken``."""

    def __init__(self, fail_speed=None, broken=False):
        self.fail_speed, self.broken, self.calls = fail_speed, broken, 0

    def submit(self, fn, *args, **kwargs):
        self.calls += 1
        if self.broken:
            raise BrokenExecutor("the pool is gone")
        future = Future()
        if args[1] == self.fail_speed:
            future.set_exception(ConnectionError("worker lost"))
        else:
            future.set_result(fn(*args, **kwargs))
        return future


def test_a_failed_future_is_a_failed_point(serial):
    frame = symblade.sweep(blade_sets(), SPEEDS, n_elements=N_ELEMENTS, n_modes=N_MODES,
                           executor=_FlakyExecutor(fail_speed=4.0))
    failed = frame[frame["status"] == "failed"]
    assert list(failed["case"]) == list(range(5)) and (failed["rotor_speed_hz"] == 4.0).all()
    assert (failed["error"] == "ConnectionError: worker lost").all()
    ok = frame[frame["status"] == "ok"].reset_index(drop=True)
    pd.testing.assert_frame_equal(ok, serial[serial["rotor_speed_hz"] == 0.0]
                                  .reset_index(drop=True), check_exact=True)


def test_an_executor_that_cannot_be_rebuilt_fails_every_point_without_hanging():
    frame = symblade.sweep(blade_sets(), SPEEDS, n_elements=N_ELEMENTS, n_modes=N_MODES,
                           executor=_FlakyExecutor(broken=True))
    assert len(frame) == 10 and (frame["status"] == "failed").all()
    assert (frame["error"] == "BrokenExecutor: the pool is gone").all()


def precone_blade_and_unstable_speed():
    """The rotating-shaft instability (see test_precone): along the rotor axis, between the first
    lag and the first flap frequency, the blade diverges."""
    blade = dataclasses.replace(symblade.princeton_blade("I"), precone_deg=90.0)
    at_rest = symblade.solve(blade, 0.0, 16, 4).frequencies_hz
    return blade, 0.5 * (at_rest[0] + at_rest[1])


def test_growing_modes_are_unstable_with_their_growth_rates():
    blade, speed = precone_blade_and_unstable_speed()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        frame = symblade.sweep(blade, [0.0, speed], n_elements=16, n_modes=4)
    message = next(str(w.message) for w in caught if str(w.message).startswith("unstable"))
    worst = float(re.search(r"Re\(lambda\) = ([0-9.e+-]+)", message).group(1))
    at_rest, spinning = frame[frame["rotor_speed_hz"] == 0.0], frame[frame["rotor_speed_hz"] == speed]
    assert (at_rest["status"] == "ok").all() and (at_rest["growth_rate_per_s"] == 0.0).all()
    assert (spinning["status"] == "unstable").all() and (spinning["error"] == "").all()
    # the independent reference: every eigenvalue of the companion pencil
    M, G, K = (_dense(m) for m in system_matrices(assemble(blade, 16, 3), speed))
    n = K.shape[0]
    values = sla.eigvals(np.block([[np.zeros((n, n)), np.eye(n)], [-K, -G]]),
                         np.block([[np.eye(n), np.zeros((n, n))], [np.zeros((n, n)), M]]))
    growth = spinning["growth_rate_per_s"].to_numpy()
    assert growth.max() == pytest.approx(values.real.max(), rel=1e-8)
    assert growth.max() == pytest.approx(worst, rel=1e-3)
    assert growth.min() == pytest.approx(-growth.max(), rel=1e-8)  # the decaying partner
    moving = growth != 0.0
    assert moving.sum() == 2
    # a divergence: real lambda, no oscillation; not the growth rate posing as a frequency
    assert np.all(spinning["frequency_hz"].to_numpy()[moving] < 1e-6)
    neutral = spinning["frequency_hz"].to_numpy()[~moving]
    wanted = np.sort(np.abs(values.imag[np.abs(values.real) < 1e-6 * np.abs(values)]))
    assert np.allclose(neutral, np.unique(wanted.round(9))[:len(neutral)] / (2 * math.pi),
                       rtol=1e-7)


def test_partial_output_holds_the_points_finished_before_an_interruption(tmp_path, monkeypatch):
    monkeypatch.setattr(sweep_module, "PARTIAL_WRITE_INTERVAL_S", 0.0)
    real, calls = sweep_module._solve_point, []

    def interrupted(*task):
        calls.append(task)
        if len(calls) == 4:
            raise KeyboardInterrupt
        return real(*task)

    monkeypatch.setattr(sweep_module, "_solve_point", interrupted)
    output = tmp_path / "partial.csv"
    with pytest.raises(KeyboardInterrupt):
        symblade.sweep(blade_sets(), SPEEDS, n_elements=N_ELEMENTS, n_modes=N_MODES,
                       output=output)
    written = pd.read_csv(output)
    assert len(written) == 3 * N_MODES and (written["status"] == "ok").all()
    assert list(written["case"]) == [0] * 2 * N_MODES + [1] * N_MODES
    assert [p.name for p in tmp_path.iterdir()] == ["partial.csv"]  # no temporary file left


def test_partial_output_final_file_is_the_frame(tmp_path, serial):
    output = tmp_path / "sweep.csv"
    frame = symblade.sweep(blade_sets(), SPEEDS, n_elements=N_ELEMENTS, n_modes=N_MODES,
                           output=output)
    pd.testing.assert_frame_equal(frame, serial, check_exact=True)
    back = pd.read_csv(output, dtype={"mode": "Int64", "label": str, "status": str, "error": str},
                       keep_default_na=False)
    # the same values; the string columns' dtype depends on the pandas version
    pd.testing.assert_frame_equal(back, frame, check_exact=True, check_dtype=False)


def test_an_existing_output_is_refused_before_solving(tmp_path, monkeypatch):
    output = tmp_path / "sweep.csv"
    output.write_text("keep me")

    def never(*task):
        raise AssertionError("solved although the output cannot be written")

    monkeypatch.setattr(sweep_module, "_solve_point", never)
    with pytest.raises(ResultsFileExists, match="sweep.csv exists"):
        symblade.sweep(blade_sets(), SPEEDS, output=output)
    assert output.read_text() == "keep me"


@pytest.mark.parametrize("where", ["missing directory", "disk full"])
def test_an_output_that_cannot_be_written_costs_no_result(tmp_path, serial, monkeypatch, where):
    monkeypatch.setattr(sweep_module, "PARTIAL_WRITE_INTERVAL_S", 0.0)  # a write per point
    if where == "disk full":  # /dev/full: every write fails with ENOSPC
        output, reason = "/dev/full", "No space left on device"

        def never(*args):  # the device is written through, never replaced (even as root)
            raise AssertionError(f"os.replace{args} called for a character device")

        monkeypatch.setattr(os, "replace", never)
    else:
        output, reason = tmp_path / "gone" / "sweep.csv", "No such file or directory"
    with warnings.catch_warnings(record=True) as record:
        warnings.simplefilter("always")
        frame = symblade.sweep(blade_sets(), SPEEDS, n_elements=N_ELEMENTS, n_modes=N_MODES,
                               output=output, overwrite=True)
    pd.testing.assert_frame_equal(frame, serial, check_exact=True)  # every point solved
    messages = [str(w.message) for w in record if issubclass(w.category, symblade.SymbladeWarning)]
    partial = [f"sweep: cannot write the partial results to {output} ({reason}); the sweep goes "
               "on solving (the file is tried again) and returns its frame"]
    assert messages == (partial if where == "missing directory" else []) + [
        f"sweep: cannot write the results to {output} ({reason}); the frame is returned, the "
        "file is left as it was"]  # the partial writes warn once (a device gets none), the last
    assert os.path.exists("/dev/full") and not os.path.isfile("/dev/full")


def test_a_fifo_output_receives_the_frame_once(tmp_path, serial):
    import threading

    fifo = tmp_path / "sweep.csv"
    os.mkfifo(fifo)
    received = []
    reader = threading.Thread(target=lambda: received.append(fifo.read_text()), daemon=True)
    reader.start()
    frame = symblade.sweep(blade_sets(), SPEEDS, n_elements=N_ELEMENTS, n_modes=N_MODES,
                           output=fifo, overwrite=True)
    reader.join(30)
    assert received == [frame.to_csv(index=False, lineterminator="\n")]
    assert [p.name for p in tmp_path.iterdir()] == ["sweep.csv"] and not fifo.is_file()

"""symblade.sweep: tidy DataFrames of many solves, serial or on executors, failures as rows."""
import dataclasses
import math
import pickle
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

import numpy as np
import pandas as pd
import pytest

import symblade
from symblade import InputError
from symblade.analysis.sweeps import RESULT_COLUMNS, _solve_point

N_ELEMENTS = 16
N_MODES = 4
SPEEDS = [0.0, 3.0, 6.0]
COLUMNS = ["rotor_speed_hz", "mode", "frequency_hz", "growth_rate_per_s", "label", "share_flap",
           "share_lag", "share_torsion", "share_elongation", "equilibrium_kind", "status", "error"]


@pytest.fixture(scope="module")
def blades():
    return {case: symblade.princeton_blade(case) for case in ("IV", "I")}


@pytest.fixture(scope="module")
def serial(blades):
    return symblade.sweep(blades, SPEEDS, n_elements=N_ELEMENTS, n_modes=N_MODES)


def design_study():
    """Two pitch settings of the paper's blade, one of them with a mesh that cannot be built."""
    base = symblade.princeton_blade("III")
    sets = []
    for pitch in (0.0, 15.0):
        section = dataclasses.replace(base.section, pitch_deg=pitch)
        sets.append(({"pitch_deg": pitch, "n_elements": N_ELEMENTS},
                     symblade.Blade(length=base.length, section=section)))
    sets.append(({"pitch_deg": 15.0, "n_elements": 0}, sets[1][1]))
    return sets


def test_columns_and_row_order(serial):
    assert list(serial.columns) == ["blade", *COLUMNS]
    assert tuple(COLUMNS) == RESULT_COLUMNS
    assert len(serial) == 2 * len(SPEEDS) * N_MODES
    assert list(serial["blade"]) == ["IV"] * 12 + ["I"] * 12
    assert list(serial["rotor_speed_hz"]) == [s for s in SPEEDS for _ in range(N_MODES)] * 2
    assert list(serial["mode"]) == list(range(1, N_MODES + 1)) * 6
    assert (serial["status"] == "ok").all() and (serial["error"] == "").all()
    shares = serial[["share_flap", "share_lag", "share_torsion", "share_elongation"]].to_numpy()
    assert np.allclose(shares.sum(axis=1), 1.0)


def test_serial_sweep_equals_direct_solves(serial, blades):
    for (name, speed), group in serial.groupby(["blade", "rotor_speed_hz"], sort=False):
        result = symblade.solve(blades[name], speed, N_ELEMENTS, N_MODES)
        assert np.array_equal(group["frequency_hz"].to_numpy(), result.frequencies_hz)
        assert list(group["label"]) == list(result.labels)
        assert np.array_equal(group[["share_flap", "share_lag", "share_torsion",
                                     "share_elongation"]].to_numpy(), result.participation)
    # the sweep responds to its arguments: a different speed gives different frequencies
    assert not np.allclose(serial["frequency_hz"][:N_MODES], serial["frequency_hz"][N_MODES:8])


def test_single_blade_and_solve_options(blades):
    frame = symblade.sweep(blades["IV"], [6.0], n_elements=N_ELEMENTS, n_modes=3, order=1,
                           method="dense")
    result = symblade.solve(blades["IV"], 6.0, N_ELEMENTS, 3, order=1, method="dense")
    assert list(frame["blade"]) == ["blade"] * 3
    assert np.array_equal(frame["frequency_hz"].to_numpy(), result.frequencies_hz)
    cubic = symblade.solve(blades["IV"], 6.0, N_ELEMENTS, 3)
    assert not np.array_equal(result.frequencies_hz, cubic.frequencies_hz)


@pytest.mark.parametrize("pool", [ThreadPoolExecutor, ProcessPoolExecutor])
def test_executors_give_the_serial_frame(serial, blades, pool):
    with pool(max_workers=2) as executor:
        frame = symblade.sweep(blades, SPEEDS, n_elements=N_ELEMENTS, n_modes=N_MODES,
                               executor=executor)
    pd.testing.assert_frame_equal(frame, serial, check_exact=True)


def test_a_failing_point_is_a_failed_row_and_the_rest_succeed():
    frame = symblade.sweep(design_study(), [2.0, 6.0], n_modes=N_MODES)
    assert list(frame.columns) == ["pitch_deg", "n_elements", *COLUMNS]
    ok, failed = frame[frame["status"] == "ok"], frame[frame["status"] == "failed"]
    assert len(ok) == 2 * 2 * N_MODES and len(failed) == 2  # one row per failed point
    assert list(failed["rotor_speed_hz"]) == [2.0, 6.0]
    assert (failed["n_elements"] == 0).all()
    assert failed["frequency_hz"].isna().all() and failed["mode"].isna().all()
    assert all(e == "InputError: n_elements must be a positive integer, got 0"
               for e in failed["error"])
    assert (ok["error"] == "").all() and ok["frequency_hz"].notna().all()
    # failed rows keep their place: blade order, then speed
    assert list(frame["status"]) == ["ok"] * 4 * N_MODES + ["failed"] * 2
    # the pitch changes the result; the pitched blade's values are those of a direct solve
    pitched = frame[(frame["pitch_deg"] == 15.0) & (frame["status"] == "ok")
                    & (frame["rotor_speed_hz"] == 6.0)]
    direct = symblade.solve(design_study()[1][1], 6.0, N_ELEMENTS, N_MODES)
    assert np.array_equal(pitched["frequency_hz"].to_numpy(), direct.frequencies_hz)


def test_too_many_modes_for_one_mesh_fails_only_that_point(blades):
    sets = [({"n_modes": 200, "n_elements": 2}, blades["I"]), ({"n_elements": 4}, blades["I"])]
    frame = symblade.sweep(sets, [1.0], n_modes=2)
    assert list(frame["status"]) == ["failed", "ok", "ok"]
    assert frame["error"][0].startswith("InputError: n_modes must be between 1 and")
    assert math.isnan(frame["n_modes"][1])  # a parameter missing from a set is NaN


def test_worker_and_arguments_are_picklable(blades):
    worker = pickle.loads(pickle.dumps(_solve_point))
    blade = pickle.loads(pickle.dumps(blades["IV"]))
    assert blade == blades["IV"]
    result = worker(blade, 6.0, {"n_elements": 4, "n_modes": 2})
    assert result["status"] == "ok" and len(result["frequencies_hz"]) == 2
    assert pickle.loads(pickle.dumps(result))["labels"] == result["labels"]


@pytest.mark.parametrize("call,message", [
    (lambda b: symblade.sweep([], [1.0]), "blades must not be empty"),
    (lambda b: symblade.sweep({}, [1.0]), "blades must not be empty"),
    (lambda b: symblade.sweep("IV", [1.0]), "blades must be a symblade.Blade, a mapping"),
    (lambda b: symblade.sweep({"x": 3}, [1.0]), r"blades\['x'\] must be a symblade.Blade, got int"),
    (lambda b: symblade.sweep([b], [1.0]), r"blades\[0\] is a bare Blade"),
    (lambda b: symblade.sweep([({"a": 1}, b, 2)], [1.0]), r"blades\[0\] must be a \(parameters"),
    (lambda b: symblade.sweep([(3, b)], [1.0]), r"blades\[0\]\[0\] must be a dict"),
    (lambda b: symblade.sweep([({"a": 1}, "b")], [1.0]), r"blades\[0\]\[1\] must be a symblade"),
    (lambda b: symblade.sweep([({"mode": 1}, b)], [1.0]), "parameter name 'mode' clashes"),
    (lambda b: symblade.sweep([({1: 1}, b)], [1.0]), "parameter names must be strings, got 1"),
    (lambda b: symblade.sweep(b, 6.0), "rotor_speeds_hz must be an iterable of speeds in Hz, got 6.0"),
    (lambda b: symblade.sweep(b, np.array(6.0)), "rotor_speeds_hz must be an iterable"),
    (lambda b: symblade.sweep(b, []), "rotor_speeds_hz must contain at least one speed"),
    (lambda b: symblade.sweep(b, [1.0, math.nan]), "rotor_speeds_hz must be finite, got nan"),
    (lambda b: symblade.sweep(b, ["fast"]), "rotor_speeds_hz must hold numbers, got 'fast'"),
    (lambda b: symblade.sweep(b, [1.0], n_elements=0), "n_elements must be a positive integer, got 0"),
    (lambda b: symblade.sweep(b, [1.0], n_modes=2.5), "n_modes must be a positive integer, got 2.5"),
    (lambda b: symblade.sweep(b, [1.0], n_modes=True), "n_modes must be a positive integer, got True"),
    (lambda b: symblade.sweep(b, [1.0], pitch=3), "unknown solve option 'pitch'"),
    (lambda b: symblade.sweep(b, [1.0], executor=4), "executor must be None, a concurrent.futures"),
    (lambda b: symblade.sweep(b, [10**400]), "rotor_speeds_hz must be finite, got 1000"),
    (lambda b: symblade.sweep(b, [1.0], output="x.csv", overwrite="no"),
     "overwrite must be True or False, got 'no'"),
    (lambda b: symblade.sweep(b, [1.0], equilibrium="bent"), "equilibrium must be"),
    (lambda b: symblade.sweep(b, [1.0], options=3), "options"),
])
def test_bad_arguments_are_named(blades, call, message):
    with pytest.raises(InputError, match=message):
        call(blades["I"])


def test_dask_local_cluster_gives_the_serial_frame(serial, blades):
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        frame = symblade.sweep(blades, SPEEDS, n_elements=N_ELEMENTS, n_modes=N_MODES,
                               executor=client)
        # the concurrent.futures face of the same client works too
        through_executor = symblade.sweep(blades, SPEEDS, n_elements=N_ELEMENTS, n_modes=N_MODES,
                                          executor=client.get_executor())
        workers = client.run(lambda: __import__("os").getpid())
    assert len(set(workers.values())) == 2  # two separate worker processes did the work
    # dask's nanny starts workers with OPENBLAS_NUM_THREADS=1, and a different BLAS thread count
    # rounds the last bits of the mode vectors differently (measured: shares 3e-13 relative);
    # labels, modes, statuses and the row order must be identical, the numbers equal to rounding
    for result in (frame, through_executor):
        pd.testing.assert_frame_equal(result, serial, check_exact=False, rtol=1e-10, atol=1e-12)
        for column in ("blade", "rotor_speed_hz", "mode", "label", "status", "error"):
            assert result[column].equals(serial[column]), column

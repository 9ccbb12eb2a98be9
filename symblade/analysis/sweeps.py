"""Parameter and rotor-speed sweeps: many ``symblade.solve`` calls, one tidy pandas DataFrame.

A sweep runs ``symblade.solve`` at every (blade, rotor speed) point, serially in this process or
on any executor with a ``submit`` method: a ``concurrent.futures`` executor (threads, processes)
or a ``dask.distributed.Client``.  Workers receive only picklable values (Blade and Section are
frozen dataclasses) and the module-level function ``_solve_point``; they return plain arrays and
strings, never the (large) ModalResult.  A point that raises, or whose worker dies, is reported as
one row with status "failed" and the error message, the rest of the sweep goes on.  A point with
growing modes (past a divergence or a flutter-like instability, found by the general solver) has
status "unstable" and the modes' growth rates in a column of their own.
"""
from __future__ import annotations

import inspect
import math
import numbers
import os
import time
import warnings
from collections import deque
from collections.abc import Mapping
from concurrent.futures import (FIRST_COMPLETED, BrokenExecutor, Executor, ProcessPoolExecutor,
                                ThreadPoolExecutor, wait)

import numpy as np

from ..errors import InputError, SymbladeError, SymbladeWarning
from ..fem.blade import Blade
from .modes import COMPONENTS
from ..linalg.options import resolve
from .modal import METHODS, resolve_equilibrium, solve
from .progress import progress_bar

SHARE_COLUMNS = tuple(f"share_{c}" for c in COMPONENTS)  # flap, lag, torsion, elongation
RESULT_COLUMNS = ("rotor_speed_hz", "mode", "frequency_hz", "growth_rate_per_s", "label",
                  *SHARE_COLUMNS, "equilibrium_kind", "status", "error")
# Keyword arguments of symblade.solve that a sweep may pass on (besides n_elements, n_modes).
_SOLVE_KEYWORDS = tuple(name for name in inspect.signature(solve).parameters
                        if name not in ("blade", "rotor_speed_hz"))
_EXTRA_OPTIONS = tuple(name for name in _SOLVE_KEYWORDS
                       if name not in ("n_elements", "n_modes", "equilibrium"))
# Partial results are rewritten at most this often [s] while a sweep runs (each rewrite writes
# the whole file: more often would make a long sweep's writing grow quadratically).
PARTIAL_WRITE_INTERVAL_S = 1.0


def _solve_point(blade, rotor_speed_hz, options):
    """Worker: one symblade.solve; returns a small picklable dict, never raises for bad input.

    status "ok": every mode neutral, growth rates 0.  status "unstable": some mode grows; for
    each mode whose eigenvalue lambda has a real part beyond the solve's rounding (the general
    solver's, symblade.linalg.gyroscopic.classify_eigenvalues) the growth rate is Re(lambda)
    [1/s] (negative: the decaying partner) and the frequency Im(lambda) / 2 pi, 0 for a
    divergence; "unstable" too about a steady state that is not stable (StaticEquilibrium
    .stable)."""
    try:
        result = solve(blade, rotor_speed_hz, **options)
        frequencies = np.asarray(result.frequencies_hz, dtype=float)
        growth = np.zeros(len(frequencies))
        status = "ok"
        if result.eigenvalues is not None:  # only the general solver finds non-neutral modes
            values = np.asarray(result.eigenvalues)
            moving = values.real != 0.0
            growth = np.where(moving, values.real, 0.0)
            frequencies = np.where(moving, np.abs(values.imag) / (2.0 * math.pi), frequencies)
            if np.any(growth > 0):
                status = "unstable"
        if result.equilibrium is not None and result.equilibrium.stable is False:
            status = "unstable"  # about a buckled steady state, whichever modes were asked for
    except Exception as error:  # noqa: BLE001 - every failure of a point becomes a "failed" row
        return _failure(error)
    return {"status": status, "error": "", "frequencies_hz": frequencies,
            "growth_rate_per_s": growth, "labels": tuple(result.labels),
            "participation": np.asarray(result.participation)}


def _failure(error) -> dict:
    return {"status": "failed", "error": f"{type(error).__name__}: {error}"}


def _positive_int(name, value):
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < 1:
        raise InputError(f"{name} must be a positive integer, got {value!r}")
    return int(value)


def _blade_sets(blades):
    """-> (parameter column names, [(parameters dict, Blade), ...]) in the caller's order."""
    if isinstance(blades, Blade):
        return ["blade"], [({"blade": "blade"}, blades)]
    if isinstance(blades, Mapping):
        if not blades:
            raise InputError("blades must not be empty, got an empty mapping")
        sets = []
        for name, blade in blades.items():
            if not isinstance(blade, Blade):
                raise InputError(f"blades[{name!r}] must be a symblade.Blade, got "
                                 f"{type(blade).__name__}")
            sets.append(({"blade": name}, blade))
        return ["blade"], sets
    if isinstance(blades, (str, bytes)) or not hasattr(blades, "__iter__"):
        raise InputError("blades must be a symblade.Blade, a mapping {name: Blade} or a list of "
                         f"(parameters dict, Blade) pairs, got {type(blades).__name__}")
    items = list(blades)
    if not items:
        raise InputError("blades must not be empty, got an empty sequence")
    columns, sets = [], []
    for k, item in enumerate(items):
        if isinstance(item, Blade):
            raise InputError(f"blades[{k}] is a bare Blade: a list must hold (parameters dict, "
                             "Blade) pairs; use a mapping {name: Blade} to name blades")
        try:
            parameters, blade = item
        except (TypeError, ValueError):
            raise InputError(f"blades[{k}] must be a (parameters dict, Blade) pair, got "
                             f"{item!r}") from None
        if not isinstance(parameters, Mapping):
            raise InputError(f"blades[{k}][0] must be a dict of parameters, got "
                             f"{type(parameters).__name__}")
        if not isinstance(blade, Blade):
            raise InputError(f"blades[{k}][1] must be a symblade.Blade, got {type(blade).__name__}")
        for key in parameters:
            if not isinstance(key, str):
                raise InputError(f"blades[{k}]: parameter names must be strings, got {key!r}")
            if key in RESULT_COLUMNS:
                raise InputError(f"blades[{k}]: parameter name {key!r} clashes with a result "
                                 f"column (reserved: {', '.join(RESULT_COLUMNS)})")
            if key not in columns:
                columns.append(key)
        sets.append((dict(parameters), blade))
    return columns, sets


def _speeds(rotor_speeds_hz):
    if isinstance(rotor_speeds_hz, (str, bytes)) or not hasattr(rotor_speeds_hz, "__iter__"):
        raise InputError(f"rotor_speeds_hz must be an iterable of speeds in Hz, got "
                         f"{rotor_speeds_hz!r}")
    try:
        values = list(rotor_speeds_hz)
    except TypeError:  # e.g. a 0-d numpy array
        raise InputError(f"rotor_speeds_hz must be an iterable of speeds in Hz, got "
                         f"{rotor_speeds_hz!r}") from None
    if not values:
        raise InputError("rotor_speeds_hz must contain at least one speed, got an empty iterable")
    speeds = []
    for value in values:
        try:
            speed = float(value)
        except (TypeError, ValueError):
            raise InputError(f"rotor_speeds_hz must hold numbers, got {value!r}") from None
        except OverflowError:  # an integer past the range of floats
            speed = math.inf
        if not math.isfinite(speed):
            raise InputError(f"rotor_speeds_hz must be finite, got {value!r}")
        speeds.append(speed)
    return speeds


def _check_executor(executor):
    if executor is None or isinstance(executor, Executor):
        return
    if callable(getattr(executor, "submit", None)) and callable(getattr(executor, "gather", None)):
        return
    raise InputError("executor must be None, a concurrent.futures.Executor or a "
                     f"dask.distributed.Client, got {type(executor).__name__}")


def _outcomes(tasks, executor):
    """(task index, _solve_point(*task)) for every task once, in the order they finish."""
    if executor is None:
        for index, task in enumerate(tasks):
            yield index, _solve_point(*task)
    elif isinstance(executor, Executor):
        yield from _executor_outcomes(tasks, executor)
    else:
        yield from _dask_outcomes(tasks, executor)


def _replacement(executor):
    """A new executor like a broken one (same kind, workers, start method, initializer), or
    None for a kind the sweep cannot rebuild."""
    if isinstance(executor, ProcessPoolExecutor):
        options = {"max_workers": getattr(executor, "_max_workers", None),
                   "mp_context": getattr(executor, "_mp_context", None),
                   "initializer": getattr(executor, "_initializer", None),
                   "initargs": getattr(executor, "_initargs", ())}
        if getattr(executor, "_max_tasks_per_child", None) is not None:
            options["max_tasks_per_child"] = executor._max_tasks_per_child
        return ProcessPoolExecutor(**options)
    if isinstance(executor, ThreadPoolExecutor):
        return ThreadPoolExecutor(max_workers=getattr(executor, "_max_workers", None),
                                  initializer=getattr(executor, "_initializer", None),
                                  initargs=getattr(executor, "_initargs", ()))
    return None


def _window(tasks, pending, executor, limit):
    """Submit pending tasks, at most ``limit`` in flight, and yield their outcomes as they
    finish; return (indices whose future failed because the executor broke, that error)."""
    in_flight, suspects, broken = {}, [], None
    try:
        while in_flight or (pending and broken is None):
            while pending and broken is None and (limit is None or len(in_flight) < limit):
                try:
                    future = executor.submit(_solve_point, *tasks[pending[0]])
                except BrokenExecutor as error:
                    broken = error
                    break
                in_flight[future] = pending.popleft()
            if not in_flight:
                break
            done, _ = wait(in_flight, return_when=FIRST_COMPLETED)
            for future in done:
                index = in_flight.pop(future)
                try:
                    outcome = future.result()
                except BrokenExecutor as error:
                    # which of the points in flight killed the worker is unknown: retried alone
                    suspects.append(index)
                    broken = error
                    continue
                except Exception as error:  # noqa: BLE001 - e.g. a result that cannot be pickled
                    outcome = _failure(error)
                yield index, outcome
    finally:  # the sweep is interrupted: do not leave its points queued on the caller's executor
        for future in in_flight:
            future.cancel()
    return sorted(suspects), broken


def _executor_outcomes(tasks, executor):
    """Outcomes on a concurrent.futures executor that survive a broken executor (a dead worker
    process breaks a ProcessPoolExecutor and fails every future in it).

    At most twice as many points as workers are in flight, so that a break fails only those;
    each of them is then run alone on a new executor: a point that breaks that one too is the
    culprit and a failed point, the others give their results.  The new executors are the
    sweep's own and shut down when it ends; the caller's executor is never shut down."""
    workers = getattr(executor, "_max_workers", None)
    limit = 2 * workers if isinstance(workers, int) and workers > 0 else None
    pending, owned = deque(range(len(tasks))), []

    def replace(current):
        if current in owned:
            current.shutdown(wait=False, cancel_futures=True)
        new = _replacement(current)
        if new is None:
            return None
        owned.append(new)
        return new

    try:
        while True:
            suspects, broken = yield from _window(tasks, pending, executor, limit)
            if broken is None:
                return
            executor = replace(executor)
            if executor is None:  # cannot rebuild it: every point left fails with its error
                for index in [*suspects, *pending]:
                    yield index, _failure(broken)
                return
            for index in suspects:
                try:
                    outcome = executor.submit(_solve_point, *tasks[index]).result()
                except BrokenExecutor as error:
                    outcome = _failure(error)
                    executor = replace(executor)
                    if executor is None:
                        yield index, outcome
                        for rest in [*suspects[suspects.index(index) + 1:], *pending]:
                            yield rest, _failure(error)
                        return
                except Exception as error:  # noqa: BLE001
                    outcome = _failure(error)
                yield index, outcome
    finally:
        for own in owned:
            own.shutdown(wait=True, cancel_futures=True)


def _dask_outcomes(tasks, client):
    """Outcomes on a dask.distributed.Client; a task that errs (KilledWorker when its workers
    keep dying) is a failed point.  pure=False: every point is its own task (no hashing of the
    arguments to deduplicate them)."""
    futures = [client.submit(_solve_point, *task, pure=False) for task in tasks]
    try:
        from distributed import as_completed
    except ImportError:  # a client-like object without dask installed: in task order
        finished = iter(futures)
    else:
        finished = as_completed(futures)
    index_of = {future.key: index for index, future in enumerate(futures)}
    remaining = set(index_of)
    try:
        for future in finished:
            try:
                outcome = future.result()
            except Exception as error:  # noqa: BLE001 - KilledWorker, a lost scheduler, ...
                outcome = _failure(error)
            remaining.discard(future.key)
            yield index_of[future.key], outcome
    finally:
        left = [future for future in futures if future.key in remaining]
        if left and callable(getattr(client, "cancel", None)):
            client.cancel(left)


class _PartialCsv:
    """The rows of the points finished so far, rewritten atomically (symblade.results) at most
    every PARTIAL_WRITE_INTERVAL_S; ``finish`` writes the complete frame in sweep order.

    The results come first: a write that fails (a full or read-only file system, a file put in
    its place meanwhile) is a SymbladeWarning naming the file (once for the partial writes,
    which are tried again); the sweep goes on solving and still returns its frame."""

    def __init__(self, path, columns, overwrite):
        from ..files import ResultsFileExists, writes_through

        if not isinstance(overwrite, bool):
            raise InputError(f"overwrite must be True or False, got {overwrite!r}")
        self.path, self.overwrite, self.written = path, overwrite, False
        if not overwrite and os.path.lexists(path):  # before any point is solved
            raise ResultsFileExists(f"{path} exists; pass overwrite=True to replace it")
        self.chunks = [",".join(columns) + "\n"]
        self.last = -math.inf
        self.dirty = False
        self.warned = False
        # a pipe or a device (/dev/stdout) receives the frame once, not each rewrite
        self.stream = overwrite and writes_through(path)

    def add(self, frame):
        self.chunks.append(frame.to_csv(header=False, index=False, lineterminator="\n"))
        self.dirty = True
        if not self.stream and time.monotonic() - self.last >= PARTIAL_WRITE_INTERVAL_S:
            self.flush()

    def flush(self):
        if self.dirty:
            if self._write(lambda handle: handle.write("".join(self.chunks)), "partial"):
                self.dirty = False

    def finish(self, frame):
        self._write(lambda handle: frame.to_csv(handle, index=False, lineterminator="\n"),
                    "final")

    def _write(self, write, what) -> bool:
        from ..files import atomic_output

        try:
            with atomic_output(self.path, overwrite=self.overwrite or self.written) as temporary:
                with open(temporary, "w", newline="") as handle:
                    write(handle)
        except (OSError, SymbladeError) as error:
            self.last = time.monotonic()  # the next attempt after the interval, not at once
            reason = getattr(error, "strerror", None) or str(error)
            if what == "final":
                warnings.warn(f"sweep: cannot write the results to {self.path} ({reason}); the "
                              "frame is returned, the file is left as it was", SymbladeWarning,
                              stacklevel=4)
            elif not self.warned:
                warnings.warn(f"sweep: cannot write the partial results to {self.path} "
                              f"({reason}); the sweep goes on solving (the file is tried again) "
                              "and returns its frame", SymbladeWarning, stacklevel=5)
                self.warned = True
            return False
        self.written, self.last = True, time.monotonic()
        return True


def _point_records(columns, parameters, speed, equilibrium, outcome) -> dict:
    """Columns -> lists: the rows of one point (one per mode, or one for a failed point)."""
    import pandas as pd

    if outcome["status"] == "failed":
        count = 1
        rows = dict(mode=[pd.NA], frequency_hz=[math.nan], growth_rate_per_s=[math.nan],
                    label=[""], **{c: [math.nan] for c in SHARE_COLUMNS})
    else:
        frequencies = outcome["frequencies_hz"]
        count = len(frequencies)
        rows = dict(mode=list(range(1, count + 1)), frequency_hz=list(frequencies),
                    growth_rate_per_s=list(outcome["growth_rate_per_s"]),
                    label=list(outcome["labels"]),
                    **{c: list(outcome["participation"][:, k]) for k, c in enumerate(SHARE_COLUMNS)})
    records = {name: [parameters.get(name, math.nan)] * count for name in columns}
    records["rotor_speed_hz"] = [speed] * count
    records.update(rows)
    records["equilibrium_kind"] = [equilibrium] * count
    records["status"] = [outcome["status"]] * count
    records["error"] = [outcome["error"]] * count
    return {name: records[name] for name in (*columns, *RESULT_COLUMNS)}


def _frame(columns, records):
    import pandas as pd

    frame = pd.DataFrame(records, columns=[*columns, *RESULT_COLUMNS])
    frame["mode"] = frame["mode"].astype("Int64")
    for name in ("rotor_speed_hz", "frequency_hz", "growth_rate_per_s", *SHARE_COLUMNS):
        frame[name] = frame[name].astype(float)
    return frame


def sweep(blades, rotor_speeds_hz, n_elements: int = 64, n_modes: int = 18, executor=None,
          output=None, overwrite: bool = False, progress=None, options=None,
          equilibrium: str | None = None, **solve_options):
    """Solve every (blade, rotor speed) point; return one tidy ``pandas.DataFrame``.

    ``blades``: a ``symblade.Blade``, a mapping ``{name: Blade}`` (a ``blade`` column holds the
    name; "blade" for a single Blade) or a list of ``(parameters, Blade)`` pairs, e.g. from a
    design study, whose parameter names become columns (a set lacking a name gets NaN there).
    A parameter named like a keyword of ``symblade.solve`` (``n_elements``, ``n_modes``,
    ``order``, ``method``) is also used as that option for its blade, e.g. a convergence study
    over ``n_elements``; such per-blade values are not checked beforehand, a bad one fails the
    blade's points only.  ``rotor_speeds_hz``: an iterable of finite speeds [Hz].
    ``executor``: None (serial, in process), a ``concurrent.futures.Executor`` or a
    ``dask.distributed.Client``.  ``options``: the solvers' tolerances, limits and thread
    budget (symblade.SolverOptions) for every point.  ``solve_options``: further keywords of
    ``symblade.solve`` (``order``, ``method``, ``coriolis``).

    Rows: blade order, then speed order, then mode.  Columns: the parameter columns (or
    ``blade``), ``rotor_speed_hz``, ``mode`` (1-based), ``frequency_hz``, ``growth_rate_per_s``,
    ``label``, ``share_flap``, ``share_lag``, ``share_torsion``, ``share_elongation``,
    ``equilibrium_kind`` (the point's ``equilibrium``), ``status`` and ``error`` (``"ExceptionType: message"``, empty unless failed).  Status:

    - "ok": every mode neutral; growth rates 0.
    - "unstable": some mode grows, or the steady state of ``equilibrium="deformed"`` is not
      stable.  A mode whose eigenvalue lambda has a real part beyond the rounding of the solve
      (relative to the problem's scale: symblade.linalg.gyroscopic.classify_eigenvalues; a
      rigid mode, such as a hinge's at rest, is neutral) has ``growth_rate_per_s`` = Re(lambda)
      (> 0 growing, < 0 its decaying partner) and ``frequency_hz`` = |Im(lambda)| / 2 pi (0 for
      a divergence); the others as for "ok".
    - "failed": the point raised or its worker died; one row with NaN frequency, growth rate
      and shares, no mode and an empty label.  A failure never stops the other points.

    On a ``concurrent.futures`` executor a dead worker (a crash, ``os._exit``, the OOM killer)
    breaks a ``ProcessPoolExecutor``: the sweep goes on on a new executor of the same kind and
    size (its own, shut down at the end; the caller's broken one is left to the caller), retries
    the points that were in flight one at a time and records the one that kills its worker again
    as failed.  On a dask client a point whose workers keep dying fails with dask's KilledWorker.

    ``output``: a CSV path receiving the rows of the points finished so far while the sweep runs
    (in the order they finish, rewritten atomically at most every PARTIAL_WRITE_INTERVAL_S and
    when interrupted), finally the returned frame itself (``DataFrame.to_csv``, no index).  An
    existing file is refused (``ResultsFileExists``, before anything is solved) unless
    ``overwrite`` (a bool).  A write that fails (disk full, read-only) costs no result: it is a
    SymbladeWarning naming the file, the sweep goes on and returns its frame.  A FIFO or a
    character device (``/dev/stdout``) as ``output`` receives the frame once, at the end (or
    the rows finished so far when interrupted).  ``progress``: progress of the points (a bar on a terminal, a line per
    point elsewhere; default: only on a terminal).
    """
    columns, sets = _blade_sets(blades)
    speeds = _speeds(rotor_speeds_hz)
    defaults = {"n_elements": _positive_int("n_elements", n_elements),
                "n_modes": _positive_int("n_modes", n_modes),
                "equilibrium": equilibrium}
    for name in solve_options:
        if name not in _EXTRA_OPTIONS:
            raise InputError(f"unknown solve option {name!r} (symblade.solve accepts "
                             f"{', '.join(_EXTRA_OPTIONS)} besides n_elements and n_modes)")
    if solve_options.get("method", "auto") not in METHODS:  # (refused once, not at every point)
        raise InputError(f"method must be one of {', '.join(METHODS)}, got "
                         f"{solve_options['method']!r}")
    defaults.update(solve_options)
    if options is not None:
        defaults["options"] = resolve(options)
    _check_executor(executor)
    partial = None if output is None else _PartialCsv(output, [*columns, *RESULT_COLUMNS],
                                                      overwrite)

    tasks, points = [], []
    for parameters, blade in sets:
        options = dict(defaults)
        options.update({k: v for k, v in parameters.items() if k in _SOLVE_KEYWORDS})
        options["equilibrium"] = resolve_equilibrium(blade, options["equilibrium"])
        tasks.extend((blade, speed, options) for speed in speeds)
        points.extend((parameters, speed, options["equilibrium"]) for speed in speeds)

    per_point = [None] * len(tasks)
    bar = progress_bar(len(tasks), "sweep", progress, unit="point")
    try:
        for index, outcome in _outcomes(tasks, executor):
            per_point[index] = _point_records(columns, *points[index], outcome)
            bar.update(1)
            if partial is not None:
                partial.add(_frame(columns, per_point[index]))
    except BaseException:
        if partial is not None:  # keep what was solved; the interruption itself is re-raised
            try:
                partial.flush()
            except Exception:  # noqa: BLE001 - the original error matters more
                pass
        raise
    finally:
        bar.close()
    records = {name: [v for point in per_point for v in point[name]]
               for name in (*columns, *RESULT_COLUMNS)}
    frame = _frame(columns, records)
    if partial is not None:
        partial.finish(frame)
    return frame

"""Shared fixtures: the paper's tables, the kernels compiled on both cores before a run of the
suite, and the jobs that run beside the suite."""
import functools
import os
import subprocess
import sys
import threading
import warnings
from concurrent.futures import Future
from pathlib import Path

import pytest

# One BLAS thread unless the environment says otherwise, set before numpy loads (the processes
# the suite starts inherit it): the second core runs PRECOMPILE and the background jobs, and on
# busy cores OpenBLAS's threads spin waiting for each other (measured on a shared 2-core machine,
# test_eigen.py and test_fan.py: 110 s of CPU and 1089 s wall with the default two threads, 15 s
# and 131 s with one; each of its paper cases against the dense reference 15-28 s against 1 s).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
# The suite's processes compile (or load) their kernels: no first solve runs uncompiled beside
# a background compile that would outlive its test (tests/test_tiered_first_solve.py unsets it
# where it tests that)
os.environ["SYMBLADE_BACKGROUND_COMPILE"] = "0"

import symblade  # noqa: E402
from symblade.theory import memo  # noqa: E402
from symblade.reports.paper import seed_tables  # noqa: E402

TESTS = Path(__file__).resolve().parent

# The background jobs that start first (the longest: they would otherwise end the run)
LONGEST = ("foundation_copy", "rayleigh_free_copy")

# The variable that names, for the background jobs' processes, the file that exists once
# PRECOMPILE has ended (set only in a run with PRECOMPILE): a job that copies the test process's
# compiled kernels waits for it (tests/test_theory_changes.py, Copy.seed_kernel_cache).
PRECOMPILED = "SYMBLADE_TESTS_PRECOMPILED"

# Two processes compiling different kernels into the kernel cache at once (the axial/twist
# orders other than the default one and the aeroelastic strips; the other steps of `symblade
# warm-up` with the default order): the tests then load what they would have compiled one after the other.
PRECOMPILE = (
    "from symblade import princeton_blade, solve, warm_up\n"
    "from symblade.analysis.modal import DEFAULT_ORDER\n"
    "from symblade.fem.kernels import orders\n"
    "for order in orders():\n"
    "    if order != DEFAULT_ORDER:\n"
    "        solve(princeton_blade('IV'), 1.0, 8, 6, order=order)\n"
    "warm_up._aeroelastic()\n",
    "from symblade import princeton_blade, solve, warm_up\n"
    "solve(princeton_blade('IV'), 1.0, 8, 6)\n"
    "for what, step in warm_up.STEPS:\n"
    "    if step not in (warm_up._uniform_orders, warm_up._aeroelastic):\n"
    "        step()\n",
)


@pytest.fixture(scope="session")
def paper_rows():
    return seed_tables()


class BackgroundJobs:
    """The jobs of ``background``: one after the other on a thread of their own; while this
    process waits for one that is not done, a helper thread takes queued jobs too (the one
    waited for first), so that the waiting process's core works.  The helper takes no new job
    once nobody waits: the suite's own tests keep their core."""

    def __init__(self, jobs: list):
        self._queue = list(jobs)  # [(name, call)], in order
        self.futures = {name: Future() for name, _ in jobs}
        self._lock = threading.Lock()
        self._waiting = []  # the names this process waits for
        self._helper = None  # the second thread while it takes jobs
        self._threads = [self._start(helper=False)]

    def _start(self, helper: bool) -> threading.Thread:
        thread = threading.Thread(target=self._work, args=(helper,), daemon=True,
                                  name="background-helper" if helper else "background")
        thread.start()
        return thread

    def _next(self, helper: bool):
        with self._lock:
            if not self._queue or (helper and not self._waiting):
                if helper:
                    self._helper = None
                return None
            waited = [i for i, (name, _) in enumerate(self._queue) if name in self._waiting]
            return self._queue.pop(waited[0] if waited else 0)

    def _work(self, helper: bool) -> None:
        while (job := self._next(helper)) is not None:
            name, call = job
            future = self.futures[name]
            if not future.set_running_or_notify_cancel():
                continue
            try:
                outcome, failed = call(), False
            except BaseException as error:  # the test that waits for it raises it
                outcome, failed = error, True
            with self._lock:  # nobody waits for it now: before the helper takes another job
                self._waiting = [waited for waited in self._waiting if waited != name]
                (future.set_exception if failed else future.set_result)(outcome)

    def result(self, name: str):
        future = self.futures[name]
        with self._lock:
            if future.done():
                return future.result()
            self._waiting.append(name)
            if self._helper is None and self._queue:
                self._helper = self._start(helper=True)
                self._threads.append(self._helper)
        return future.result()

    def shutdown(self) -> None:
        with self._lock:
            for name, _ in self._queue:
                self.futures[name].cancel()
            self._queue.clear()
        for thread in self._threads:
            thread.join()


class _Job:
    """What ``background[name]`` is: ``result()`` waits for the job (BackgroundJobs.result)."""

    def __init__(self, jobs: BackgroundJobs, name: str):
        self._jobs, self._name = jobs, name

    def result(self):
        return self._jobs.result(self._name)


def _waits_for_background(item) -> bool:
    return "background" in getattr(item, "fixturenames", ())


def pytest_collection_modifyitems(session, config, items):
    """The tests that wait for a background job run last (in their order): the suite's other
    tests run while the jobs do, instead of waiting for them in the middle of the run."""
    items[:] = ([item for item in items if not _waits_for_background(item)]
                + [item for item in items if _waits_for_background(item)])


@pytest.fixture(scope="session", autouse=True)
def background_started(request, tmp_path_factory):
    """The jobs of ``background``, started as the session starts, beside PRECOMPILE in a run of
    most of the suite (on a warm kernel cache that only loads the kernels, a few seconds): their
    first steps are SymPy work that loads no kernel, and a job that copies this process's
    compiled kernels waits for PRECOMPILED first.  Their processes share one directory of
    derivation products (symblade.theory.memo), so that what the regenerated copies derive
    alike is derived once."""
    items = request.session.items
    modules = {getattr(item, "module", None) for item in items} - {None}
    precompiling = 2 * len(modules) >= len(list(TESTS.rglob("test_*.py")))
    waiting = dict.fromkeys(item.module for item in items if _waits_for_background(item))
    jobs = [(name, job) for module in waiting
            for name, job in getattr(module, "BACKGROUND", {}).items()]
    jobs.sort(key=lambda job: job[0] not in LONGEST)  # stable: the longest first
    environment = dict(os.environ)
    environment.setdefault(memo.ENVIRONMENT_VARIABLE, str(tmp_path_factory.mktemp("derivations")))
    compiled = tmp_path_factory.getbasetemp() / "precompiled"
    if precompiling:
        environment[PRECOMPILED] = str(compiled)
    runner = BackgroundJobs([(name, functools.partial(job, tmp_path_factory.mktemp(name),
                                                      environment)) for name, job in jobs])
    try:
        if precompiling:
            try:
                precompile()
            finally:
                compiled.touch()
        yield {name: _Job(runner, name) for name, _ in jobs}
    finally:
        runner.shutdown()


@pytest.fixture(scope="session")
def background(background_started):
    """Fixtures that are chains of other processes (regenerating a copy of the package, deriving
    every module again, building wheels and virtual environments) start as the session does,
    one after the other on a thread of their own (the longest first, LONGEST; a second thread
    joins while this process waits, BackgroundJobs), and the tests that take them run last
    (pytest_collection_modifyitems): this process mostly runs other tests meanwhile, so on two
    cores the jobs run beside them instead of after them.  A test module offers them as
    ``BACKGROUND = {name: job}``, ``job(directory, environment)`` returning what its tests check
    (``directory`` a fresh temporary one; ``environment`` the variables as the session started,
    for the processes it starts: a test's monkeypatched variables are not theirs); a test takes
    it with ``background[name].result()``, where a job's exception is raised.  Only the jobs of
    modules with a selected test that uses this fixture run."""
    return background_started


def precompile() -> None:
    """PRECOMPILE's processes, with this copy of symblade (a failure is a warning: the tests
    compile what they need anyway, and report the failure themselves)."""
    package = str(Path(symblade.__file__).resolve().parents[1])
    # each process compiles in itself: a first solve's compile helper (parallel_compile) in
    # both would compile the same solver kernels twice, on the cores the two processes use
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([package, os.environ.get("PYTHONPATH", "")]),
               SYMBLADE_PARALLEL_COMPILE="0")
    runs = [subprocess.Popen([sys.executable, "-W", "ignore", "-c", code], cwd=package, env=env,
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
            for code in PRECOMPILE]
    for run in runs:
        _, error = run.communicate()
        if run.returncode != 0:
            warnings.warn(f"compiling the kernels before the tests failed: {error[-2000:]}")

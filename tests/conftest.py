"""Shared fixtures: the paper's tables, the kernels compiled on both cores as a run of the suite
starts (beside its first tests), and the jobs that run beside the suite."""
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
# The suite's kernels compile at LLVM optimisation level 1 (Numba's NUMBA_OPT, default 3) unless
# the environment sets a level, set before Numba loads (the processes the suite starts inherit
# it): on an empty kernel cache PRECOMPILE compiles for some 300 s of CPU, 12 % less at level 1
# (LLVM's passes are cheaper; Numba's typing is not), with the same results bit for bit (without
# fast-math no level reorders a floating-point operation) and no slower kernels
# (docs/performance.md, "Test suite").
os.environ.setdefault("NUMBA_OPT", "1")

import symblade  # noqa: E402
from symblade import kernel_cache  # noqa: E402

# ... into a kernel cache of the suite's own, beside the user's (the processes it starts
# inherit it too): Numba's cache entries do not record the level they were compiled at, so the
# user's solves never load a kernel the suite compiled, nor the suite one compiled at another level
os.environ[kernel_cache.ENVIRONMENT_VARIABLE] = str(
    kernel_cache.cache_root() / f"tests-optimisation-level-{os.environ['NUMBA_OPT']}")

from symblade.analysis import parallel_compile  # noqa: E402
from symblade.theory import memo  # noqa: E402
from symblade.reports.paper import seed_tables  # noqa: E402

TESTS = Path(__file__).resolve().parent

# The background jobs that start first, side by side, each on a thread of its own (the longest:
# run one after the other, the second of them ended the run)
LONGEST = ("foundation_copy", "rayleigh_free_copy")

# The niceness the background jobs' own threads and processes add to the session's: the test
# process and PRECOMPILE take the cores first
BACKGROUND_NICENESS = 10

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


# The test modules that run first, in this order, while PRECOMPILE compiles: they derive SymPy
# expressions or check generated files and load few kernels (test_codegen's kernel tests, last);
# a kernel one of them loads is waited for while PRECOMPILE runs (Precompile.loads_wait).
# Every other test starts once PRECOMPILE has ended, as it would without this order.
BESIDE_PRECOMPILE = ("test_beam_energies.py", "test_jet_oracle.py", "test_section_motion_theory.py",
                     "theory/test_classic.py", "theory/test_deformed_inertia.py",
                     "theory/test_document.py", "theory/test_equilibrium.py",
                     "theory/test_integrated_potential.py", "theory/test_kinematics.py",
                     "theory/test_memo.py", "test_codegen.py")


@pytest.fixture(scope="session")
def paper_rows():
    return seed_tables()


class BackgroundJobs:
    """The jobs of ``background``: one after the other on ``lines`` threads of their own (each
    takes the next queued job when it is done with one); while this process waits for one that
    is not done, a helper thread takes queued jobs too (the one waited for first), so that the
    waiting process's core works.  The helper takes no new job once nobody waits: the suite's
    own tests keep their core."""

    def __init__(self, jobs: list, lines: int = 1):
        self._queue = list(jobs)  # [(name, call)], in order
        self.futures = {name: Future() for name, _ in jobs}
        self._lock = threading.Lock()
        self._waiting = []  # the names this process waits for
        self._helper = None  # the second thread while it takes jobs
        self._threads = [self._start(helper=False) for _ in range(max(1, min(lines, len(jobs))))]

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
        if not helper and hasattr(os, "nice"):
            os.nice(BACKGROUND_NICENESS)  # (Linux: this thread alone; its processes inherit it)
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


def _beside_precompile(item) -> int | None:
    """The place of the item's module in BESIDE_PRECOMPILE, None if it is not there (or the item
    waits for a background job)."""
    path = Path(item.path).resolve()
    if not path.is_relative_to(TESTS) or _waits_for_background(item):
        return None
    name = path.relative_to(TESTS).as_posix()
    return BESIDE_PRECOMPILE.index(name) if name in BESIDE_PRECOMPILE else None


def pytest_collection_modifyitems(session, config, items):
    """The tests of BESIDE_PRECOMPILE first (while PRECOMPILE compiles), and the tests that wait
    for a background job last (in their order): the suite's other tests run while the jobs
    do, instead of waiting for them in the middle of the run."""
    first = sorted((item for item in items if _beside_precompile(item) is not None),
                   key=_beside_precompile)  # (stable: each module's tests in their order)
    last = [item for item in items if _waits_for_background(item)]
    chosen = {id(item) for item in first + last}
    items[:] = first + [item for item in items if id(item) not in chosen] + last


_PRECOMPILING: list = []  # the session's Precompile, while it may still run


@pytest.hookimpl(tryfirst=True)
def pytest_runtest_setup(item):
    """A test outside BESIDE_PRECOMPILE starts once PRECOMPILE has ended (its fixtures too)."""
    if _PRECOMPILING and _beside_precompile(item) is None:
        _PRECOMPILING.pop().wait()


@pytest.fixture(scope="session", autouse=True)
def background_started(request, tmp_path_factory):
    """The jobs of ``background``, started as the session starts, beside PRECOMPILE in a run of
    most of the suite (on a warm kernel cache that only loads the kernels, a few seconds; the
    tests of BESIDE_PRECOMPILE run meanwhile, the others after it): the jobs' first steps are
    SymPy work that loads no kernel, and a job that copies this process's compiled kernels
    waits for PRECOMPILED first.  Their processes share one directory of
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
                                                      environment)) for name, job in jobs],
                            lines=sum(name in LONGEST for name, _ in jobs))
    compiling = Precompile(compiled) if precompiling else None
    try:
        if compiling is not None:
            if items and _beside_precompile(items[0]) is not None:
                _PRECOMPILING.append(compiling)  # (pytest_runtest_setup waits for it)
            else:
                compiling.wait()
        yield {name: _Job(runner, name) for name, _ in jobs}
    finally:
        if compiling is not None:
            _PRECOMPILING.clear()
            compiling.wait()
        runner.shutdown()


@pytest.fixture(scope="session")
def background(background_started):
    """Fixtures that are chains of other processes (regenerating a copy of the package, deriving
    every module again, building wheels and virtual environments) start as the session does,
    on threads of their own (the longest, LONGEST, side by side, each on a thread that then
    takes the other jobs one after the other; a further thread joins while this process waits,
    BackgroundJobs), and the tests that take them run last
    (pytest_collection_modifyitems): this process mostly runs other tests meanwhile, so on two
    cores the jobs run beside them instead of after them.  A test module offers them as
    ``BACKGROUND = {name: job}``, ``job(directory, environment)`` returning what its tests check
    (``directory`` a fresh temporary one; ``environment`` the variables as the session started,
    for the processes it starts: a test's monkeypatched variables are not theirs); a test takes
    it with ``background[name].result()``, where a job's exception is raised.  Only the jobs of
    modules with a selected test that uses this fixture run."""
    return background_started


class Precompile:
    """PRECOMPILE's processes, with this copy of symblade, started at once; ``marker`` is
    created when both have ended.  While they run, this process does not compile a kernel
    they may be compiling: a missing cache entry is looked up again until they have written it
    or ended (symblade.kernel_cache.WAIT_FOR_ENTRY), and no first solve starts its compile
    helper (symblade.analysis.parallel_compile, whose kernels they compile).  A failure is a
    warning: the tests compile what they need anyway, and report the failure themselves."""

    def __init__(self, marker: Path):
        package = str(Path(symblade.__file__).resolve().parents[1])
        # each process compiles in itself: a first solve's compile helper (parallel_compile)
        # in both would compile the same solver kernels twice, on the cores the two use
        env = dict(os.environ, SYMBLADE_PARALLEL_COMPILE="0",
                   PYTHONPATH=os.pathsep.join([package, os.environ.get("PYTHONPATH", "")]))
        self._marker = marker
        self._runs = [subprocess.Popen([sys.executable, "-W", "ignore", "-c", code], cwd=package,
                                       env=env, stdout=subprocess.DEVNULL,
                                       stderr=subprocess.PIPE, text=True)
                      for code in PRECOMPILE]
        self._errors = []
        self._ended = threading.Event()
        self._waiter = threading.Thread(target=self._reap, daemon=True, name="precompile")
        self._waiter.start()
        self._start_helper = parallel_compile.start_helper
        parallel_compile.start_helper = lambda arguments: False
        if kernel_cache.WAIT_FOR_ENTRY[0] is None:
            kernel_cache.WAIT_FOR_ENTRY[0] = self.loads_wait

    def _reap(self) -> None:
        try:
            for run in self._runs:
                _, error = run.communicate()
                if run.returncode != 0:
                    self._errors.append(error[-2000:])
        finally:
            self._marker.touch()
            self._ended.set()

    def loads_wait(self, py_func) -> bool:
        """WAIT_FOR_ENTRY's answer: a missing entry may still come while PRECOMPILE runs."""
        return not self._ended.is_set()

    def wait(self) -> None:
        """Until both processes have ended; then this process compiles as usual."""
        self._waiter.join()
        if parallel_compile.start_helper is not self._start_helper:
            parallel_compile.start_helper = self._start_helper
        if kernel_cache.WAIT_FOR_ENTRY[0] == self.loads_wait:
            kernel_cache.WAIT_FOR_ENTRY[0] = None
        while self._errors:
            warnings.warn(f"compiling the kernels before the tests failed: {self._errors.pop()}")

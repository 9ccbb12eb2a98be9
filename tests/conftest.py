"""Shared fixtures: the paper's tables, the kernels compiled on both cores before a run of the
suite, and the jobs that run beside the suite."""
import os
import subprocess
import sys
import warnings
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

# One BLAS thread unless the environment says otherwise, set before numpy loads (the processes
# the suite starts inherit it): the second core runs PRECOMPILE and the background jobs, and on
# busy cores OpenBLAS's threads spin waiting for each other (measured on a shared 2-core machine,
# test_eigen.py and test_fan.py: 110 s of CPU and 1089 s wall with the default two threads, 15 s
# and 131 s with one; each of its paper cases against the dense reference 15-28 s against 1 s).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import symblade  # noqa: E402
from symblade.reports.paper import seed_tables  # noqa: E402

TESTS = Path(__file__).resolve().parent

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


@pytest.fixture(scope="session", autouse=True)
def background_started(request, tmp_path_factory):
    """The jobs of ``background``, started as the session starts (after PRECOMPILE in a run of
    most of the suite; on a warm kernel cache that only loads the kernels, a few seconds)."""
    items = request.session.items
    modules = {getattr(item, "module", None) for item in items} - {None}
    if 2 * len(modules) >= len(list(TESTS.rglob("test_*.py"))):
        precompile()
    waiting = dict.fromkeys(item.module for item in items if "background" in item.fixturenames)
    jobs = [(name, job) for module in waiting
            for name, job in getattr(module, "BACKGROUND", {}).items()]
    environment = dict(os.environ)
    pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="background")
    try:
        yield {name: pool.submit(job, tmp_path_factory.mktemp(name), environment)
               for name, job in jobs}
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


@pytest.fixture(scope="session")
def background(background_started):
    """Fixtures that are chains of other processes (regenerating a copy of the package, deriving
    every module again, building wheels and virtual environments) start as the session does,
    one after the other on a thread of their own, in the order the suite reaches them: this
    process mostly waits for them, so on two cores they run beside the other tests instead of
    after them.  A test module offers them as ``BACKGROUND = {name: job}``,
    ``job(directory, environment)`` returning what its tests check (``directory`` a fresh
    temporary one; ``environment`` the variables as the session started, for the processes it
    starts: a test's monkeypatched variables are not theirs); a test takes it with
    ``background[name].result()``, where a job's exception is raised.  Only the jobs of modules
    with a selected test that uses this fixture run."""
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

"""The tiered first solve (symblade.analysis.parallel_compile.first_solve): a small solve whose
kernels are not cached runs uncompiled, with the same results as the compiled solve, while one
background compile fills the cache for the next process; the uncompiled mode is per thread."""
import os
import signal
import subprocess
import sys
import threading
import types
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numba
import pytest

import symblade
from symblade import kernel_cache
from symblade.analysis import parallel_compile

PACKAGE_PARENT = str(Path(symblade.__file__).resolve().parents[1])

# Solved uncompiled first (in a fresh interpreter, so that no kernel is loaded yet), then
# compiled; prints the largest relative differences of the frequencies and the mode shapes.
UNCOMPILED_AGAINST_COMPILED = """
import sys
import numpy as np
import numba.core.registry
import symblade
from symblade.analysis import parallel_compile
from symblade.linalg.options import SolverOptions

def compiled_signatures():
    return sum(len(value.signatures) for name, module in list(sys.modules.items())
               if name.startswith("symblade") for value in list(vars(module).values())
               if isinstance(value, numba.core.registry.CPUDispatcher))

case = symblade.read_bmodes(symblade.data_path("Test01_nonunif_blade.bmi"))
arguments = dict(n_elements=12, n_modes=8, options=SolverOptions(threads=1))
with parallel_compile.uncompiled(from_cache=False):
    python = symblade.solve(case.blade, case.rotor_speed_hz, **arguments)
assert compiled_signatures() == 0, "a kernel was compiled or loaded in the uncompiled solve"
compiled = symblade.solve(case.blade, case.rotor_speed_hz, **arguments)
assert compiled_signatures() > 0
frequencies = np.abs(python.frequencies_hz / compiled.frequencies_hz - 1).max()
shapes = max(np.abs(p - c).max() / np.abs(c).max()
             for p, c in zip(python.mode_shapes, compiled.mode_shapes))
assert python.labels == compiled.labels and python.method == compiled.method
# about the deformed state (a curved blade: its statics' Newton iteration as Python too)
curved = symblade.read_hawc2_htc(symblade.data_path("DTU_10MW_RWT.htc")).blade()
arguments = dict(n_elements=8, n_modes=4, options=SolverOptions(threads=1))
with parallel_compile.uncompiled(from_cache=False):
    before = compiled_signatures()
    python = symblade.solve(curved, 0.16, **arguments)
    assert compiled_signatures() == before, "a kernel was compiled about the deformed state"
compiled = symblade.solve(curved, 0.16, **arguments)
assert python.equilibrium_kind == compiled.equilibrium_kind == "deformed"
deformed = np.abs(python.frequencies_hz / compiled.frequencies_hz - 1).max()
print(frequencies, shapes, deformed)
"""


def _environment(**variables):
    return dict(os.environ, PYTHONPATH=os.pathsep.join(
        p for p in (PACKAGE_PARENT, os.environ.get("PYTHONPATH")) if p), **variables)


def test_an_uncompiled_solve_agrees_with_the_compiled_one_to_rounding():
    """Every kernel run as Python (none compiled or loaded: no dispatcher has a signature
    after it), the element quadrature as NumPy products: the frequencies and the mass-normalised
    mode shapes of the compiled solve (here from the suite's cache; its first solve not
    tiered, so that it cannot run uncompiled itself) to 1e-12; and the frequencies about a
    curved blade's deformed state."""
    run = subprocess.run([sys.executable, "-c", UNCOMPILED_AGAINST_COMPILED],
                         capture_output=True, text=True, timeout=600,
                         env=_environment(**{parallel_compile.ENVIRONMENT_VARIABLE: "0"}))
    assert run.returncode == 0, run.stderr
    frequencies, shapes, deformed = (float(x) for x in run.stdout.split())
    assert frequencies < 1e-12 and shapes < 1e-12 and deformed < 1e-12, run.stdout


def make_kernels():
    """Two fresh compiled functions, ``outer`` calling ``inner``: (inner, outer)."""
    @numba.njit
    def inner(x):
        return 2.0 * x

    @numba.njit
    def outer(x):
        return inner(x) + 1.0

    return inner, outer


def test_uncompiled_calls_are_per_thread(monkeypatch):
    """Within interpreted() a kernel without a compiled version runs as its Python function on
    that thread only: another thread at the same moment, and a pool thread the block starts,
    compile and run it compiled (the process's modules are never changed)."""
    kernel_cache.install()
    monkeypatch.setattr(kernel_cache, "is_symblade_source", lambda path: True)
    inner, outer = make_kernels()
    inside, release = threading.Event(), threading.Event()
    seen = {}

    def uncompiled_thread():
        with kernel_cache.interpreted():
            seen["value"] = outer(3.0)
            seen["compiled inside"] = list(outer.signatures) + list(inner.signatures)
            with ThreadPoolExecutor(1) as pool:  # (a pool thread does not inherit the mode)
                pooled_inner, pooled_outer = make_kernels()
                seen["pool"] = pool.submit(pooled_outer, 1.0).result()
                seen["pool compiled"] = bool(pooled_outer.signatures)
            inside.set()
            release.wait(60)
            seen["still uncompiled"] = kernel_cache.is_interpreted()

    thread = threading.Thread(target=uncompiled_thread)
    thread.start()
    assert inside.wait(60)
    other_inner, other_outer = make_kernels()
    assert other_outer(2.0) == 5.0 and other_outer.signatures  # compiled beside the block
    release.set()
    thread.join(60)
    assert seen == {"value": 7.0, "compiled inside": [], "pool": 3.0, "pool compiled": True,
                    "still uncompiled": True}
    assert not kernel_cache.is_interpreted()
    assert outer(3.0) == 7.0 and outer.signatures  # after the block: compiled as usual


def test_uncompiled_calls_can_be_restricted_to_some_kernels(monkeypatch):
    """interpreted(selected) runs as Python only the kernels ``selected`` names (the compile
    helper's: the generated ones), and a Python kernel calling another still compiles that one
    where it is not selected (the solver kernels the helper is there to compile)."""
    kernel_cache.install()
    monkeypatch.setattr(kernel_cache, "is_symblade_source", lambda path: True)
    monkeypatch.setattr(kernel_cache, "STAND_IN", [lambda py_func: py_func])
    inner, outer = make_kernels()
    with kernel_cache.interpreted(lambda py_func: py_func.__name__ == "outer"):
        assert kernel_cache.is_interpreted()
        assert outer(3.0) == 7.0
    assert not outer.signatures and list(inner.signatures) == [(numba.float64,)]
    assert not kernel_cache.is_interpreted()


def test_the_first_solve_chooses_uncompiled_only_for_a_small_mesh_with_a_cold_cache(
        monkeypatch, capsys):
    started = []
    monkeypatch.setattr(parallel_compile, "_BACKGROUND", [])
    monkeypatch.setattr(parallel_compile, "start_helper", lambda arguments: started.append(
        "helper"))
    monkeypatch.setattr(parallel_compile, "start_background", lambda arguments: started.append(
        "background") or True)
    monkeypatch.setattr(parallel_compile, "background_running", lambda: False)
    monkeypatch.setattr(kernel_cache.NOTE, "said", set())
    monkeypatch.setattr(kernel_cache.NOTE, "enabled", True)
    monkeypatch.delenv(parallel_compile.ENVIRONMENT_VARIABLE, raising=False)
    monkeypatch.delenv(parallel_compile.BACKGROUND_VARIABLE, raising=False)
    monkeypatch.setattr(parallel_compile, "_COMPILE_ONLY", [False])
    monkeypatch.setattr(parallel_compile, "_solver_kernels_loaded", lambda deformed: False)
    small, large = parallel_compile.INTERPRETED_DOFS, parallel_compile.INTERPRETED_DOFS + 1

    def chosen(n_dofs, deformed=False):
        with parallel_compile.first_solve({}, n_dofs, deformed) as uncompiled:
            assert kernel_cache.is_interpreted() == uncompiled
            return uncompiled

    monkeypatch.setattr(parallel_compile, "_solver_kernels_cached", lambda deformed: True)
    assert not chosen(small) and started == ["helper"]  # a warm cache
    monkeypatch.setattr(parallel_compile, "_solver_kernels_cached", lambda deformed: False)
    assert not chosen(large) and started == ["helper"] * 2
    assert chosen(small) and started == ["helper"] * 2 + ["background"]
    assert not kernel_cache.is_interpreted()
    ended = types.SimpleNamespace(poll=lambda: 0)
    monkeypatch.setattr(parallel_compile, "_BACKGROUND", [ended])  # its compile ended
    assert not chosen(small) and started[-1] == "helper"
    monkeypatch.setattr(parallel_compile, "background_running", lambda: True)  # another's
    assert chosen(small) and started.count("background") == 1
    before = len(started)
    assert not chosen(parallel_compile.INTERPRETED_DEFORMED_VALUES + 1, deformed=True)
    assert len(started) == before  # (about the deformed state: no helper)
    assert chosen(parallel_compile.INTERPRETED_DEFORMED_VALUES, deformed=True)
    # a process that runs the kernels compiled already (an earlier solve loaded them) keeps
    # them, its threads and no note, whatever another process's background compile does
    monkeypatch.setattr(parallel_compile, "_solver_kernels_loaded", lambda deformed: True)
    assert not chosen(small) and not chosen(parallel_compile.INTERPRETED_DEFORMED_VALUES, True)
    monkeypatch.setattr(parallel_compile, "_solver_kernels_loaded", lambda deformed: False)
    for variable in (parallel_compile.BACKGROUND_VARIABLE, parallel_compile.ENVIRONMENT_VARIABLE):
        monkeypatch.setenv(variable, "0")
        assert not chosen(small)
        monkeypatch.delenv(variable)
    parallel_compile.compile_every_solve()  # (symblade warm-up)
    assert not chosen(small)
    assert capsys.readouterr().err == parallel_compile.INTERPRETED_NOTE + "\n"  # once


def test_a_process_with_compiled_kernels_does_not_run_uncompiled(monkeypatch):
    """The solve's marker kernel with a compiled version in this process (here a stand-in with
    one signature) counts as loaded; without one, as not."""
    monkeypatch.setattr(parallel_compile, "_marker_kernel",
                        lambda deformed: types.SimpleNamespace(signatures=[("float64",)]))
    assert parallel_compile._solver_kernels_loaded() and \
        parallel_compile._solver_kernels_loaded(True)
    monkeypatch.setattr(parallel_compile, "_marker_kernel",
                        lambda deformed: types.SimpleNamespace(signatures=[]))
    assert not parallel_compile._solver_kernels_loaded()


def test_the_background_compile_is_a_new_session_holding_the_lock(monkeypatch, tmp_path):
    """Where the process cannot fork (other threads run), the background compile is a new
    interpreter in its own session that inherits the lock's descriptor; the lock file names
    it; while the lock is held another start is refused."""
    started = []

    class Process:
        pid = 4242

        def __init__(self, command, **options):
            started.append((command, options))

        def poll(self):
            return None

    monkeypatch.setattr(kernel_cache, "_DIRECTORY", [tmp_path])
    monkeypatch.setattr(parallel_compile.subprocess, "Popen", Process)
    monkeypatch.setattr(parallel_compile, "_can_fork", lambda: False)
    monkeypatch.setattr(parallel_compile, "_BACKGROUND", [])
    assert not parallel_compile.background_running()
    assert parallel_compile.start_background({"rotor_speed_hz": 1.0})
    (command, options), = started
    assert command[-2] == "--background" and options["start_new_session"]
    assert options["env"].get(parallel_compile.ENVIRONMENT_VARIABLE) != "0"
    lock_file = tmp_path / parallel_compile.BACKGROUND_LOCK
    assert lock_file.read_text() == "4242\n"
    Path(command[-1]).unlink()
    # the lock as the background process would hold it: its own open descriptor
    import fcntl

    with open(lock_file) as held:
        fcntl.flock(held, fcntl.LOCK_EX | fcntl.LOCK_NB)
        assert parallel_compile.background_running()
        assert not parallel_compile.start_background({}) and len(started) == 1
    assert not parallel_compile.background_running()


FIRST_SOLVE = """
import numpy as np, symblade
case = symblade.read_bmodes(symblade.data_path("Test01_nonunif_blade.bmi"))
result = symblade.solve(case.blade, case.rotor_speed_hz, n_elements=12, n_modes=8)
from symblade.analysis import parallel_compile
print(parallel_compile.background_running(), *result.frequencies_hz.tolist())
"""


def empty_cache_background_compile(directory: Path, variables: dict):
    """An empty cache: the first process solves uncompiled (the note only on stderr) and leaves
    a background compile running; after it has ended, a second process loads every kernel of
    the same solve from the cache (none compiled: no compile note) and gets the same
    frequencies.  Returns the two processes' outputs."""
    cache = directory / "cache"
    environment = dict(variables, SYMBLADE_CACHE_DIR=str(cache), PYTHONPATH=os.pathsep.join(
        p for p in (PACKAGE_PARENT, variables.get("PYTHONPATH")) if p))
    for name in (parallel_compile.ENVIRONMENT_VARIABLE, parallel_compile.BACKGROUND_VARIABLE):
        environment.pop(name, None)  # (the suite turns the tier off: tests/conftest.py)

    def run(*arguments):
        done = subprocess.run([sys.executable, *arguments], capture_output=True, text=True,
                              timeout=900, env=environment, cwd=directory)
        assert done.returncode == 0, done.stderr
        return done

    first = run("-c", FIRST_SOLVE)
    try:
        waited = run("-m", "symblade.analysis.parallel_compile", "--wait")
    finally:  # (never leave it running: stop it where the wait failed)
        _stop_background(cache)
    second = run("-c", FIRST_SOLVE)
    return first.stdout, first.stderr, waited.returncode, second.stdout, second.stderr, \
        sorted(p.name for p in cache.glob("*/*"))


def _stop_background(cache: Path) -> None:
    """Kill the session of a background compile that still holds its lock in ``cache``
    (background_pid: only then is the process id in the lock file its own)."""
    for directory in cache.glob("*/"):
        pid = parallel_compile.background_pid(directory)
        if pid:
            try:
                os.killpg(pid, signal.SIGKILL)
            except (ProcessLookupError, PermissionError):
                pass  # (ended meanwhile)


BACKGROUND = {"empty_cache_background_compile": empty_cache_background_compile}


def test_an_empty_cache_gives_a_background_compile_that_a_second_process_loads(background):
    first, first_note, waited, second, second_note, entries = \
        background["empty_cache_background_compile"].result()
    assert first_note == parallel_compile.INTERPRETED_NOTE + "\n"
    assert first.split()[0] == "True"  # it returned while its background compile ran
    assert waited == 0
    assert second_note == ""  # loaded: neither compiled nor uncompiled
    assert second.split()[0] == "False"
    assert [float(f) for f in second.split()[1:]] == pytest.approx(
        [float(f) for f in first.split()[1:]], rel=1e-12, abs=0)
    assert {"fem", "linalg", "analysis", "generated"} <= {e.split("_")[0] for e in entries}


def test_a_lock_file_that_cannot_be_opened_is_no_background_compile(monkeypatch, tmp_path):
    """A lock file this process may not open (another user's in a shared cache) is not taken
    for a background compile that runs for ever (every small solve uncompiled, --wait for its
    whole time limit): none runs, and none is started."""
    monkeypatch.setattr(kernel_cache, "_DIRECTORY", [tmp_path])
    (tmp_path / parallel_compile.BACKGROUND_LOCK).write_text("4242\n")
    opened = os.open

    def refuse_lock(path, *arguments, **options):
        if Path(path).name == parallel_compile.BACKGROUND_LOCK:
            raise PermissionError(13, "Permission denied", str(path))
        return opened(path, *arguments, **options)

    monkeypatch.setattr(parallel_compile.os, "open", refuse_lock)
    assert not parallel_compile.background_running()
    assert parallel_compile.wait_for_background(timeout=0.0)
    assert not parallel_compile.start_background({"rotor_speed_hz": 1.0})


def test_a_helper_forked_by_the_background_compile_does_not_hold_its_lock(monkeypatch, tmp_path):
    """The background compile's forked helper closes its copy of the lock's descriptor: once
    the background process is gone (here: its descriptor closed), the lock is free although
    the helper still runs."""
    import fcntl
    import time

    monkeypatch.setattr(kernel_cache, "_DIRECTORY", [tmp_path])
    monkeypatch.setattr(parallel_compile, "run_helper", lambda arguments: time.sleep(20))
    lock = os.open(tmp_path / parallel_compile.BACKGROUND_LOCK, os.O_RDWR | os.O_CREAT)
    fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)  # as the background compile holds it
    helper = parallel_compile._forked_helper({})
    try:
        os.close(lock)  # (the background compile ends)
        deadline = time.monotonic() + 15.0  # (a loaded machine: the helper's start may lag)
        while parallel_compile.background_running() and time.monotonic() < deadline:
            time.sleep(0.1)
        assert helper.poll() is None  # still running
        assert not parallel_compile.background_running()
    finally:
        helper.terminate()
        helper.wait()


def test_the_forked_background_compile_closes_the_pipes_it_inherits(monkeypatch):
    """A program that writes to a pipe and then closes its end: its reader sees the end of file
    at once, not when the background compile forked meanwhile has ended."""
    import time

    monkeypatch.setattr(parallel_compile, "run_background", lambda arguments: time.sleep(20))
    read_end, write_end = os.pipe()
    background = parallel_compile._forked_background({})
    try:
        os.write(write_end, b"table")
        os.close(write_end)
        started = time.monotonic()
        with os.fdopen(read_end, "rb") as reader:
            assert reader.read() == b"table"
        assert time.monotonic() - started < 10.0 and background.poll() is None
    finally:
        background.terminate()
        background.wait()


def test_the_background_compile_leaves_no_process_id_in_the_lock_file(monkeypatch, tmp_path):
    """After its solve the background compile empties the lock file it holds: a process id
    read from it later would name another process."""
    import fcntl

    from symblade.analysis import modal

    monkeypatch.setattr(kernel_cache, "_DIRECTORY", [tmp_path])
    monkeypatch.setattr(modal, "solve", lambda **arguments: None)
    monkeypatch.setattr(parallel_compile, "_COMPILE_ONLY", [False])
    monkeypatch.setattr(kernel_cache.NOTE, "enabled", True)
    previous = signal.getsignal(signal.SIGALRM)
    lock = os.open(tmp_path / parallel_compile.BACKGROUND_LOCK, os.O_RDWR | os.O_CREAT)
    try:
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)  # (as the background compile holds it)
        os.write(lock, b"4242\n")
        parallel_compile.run_background({})
        assert (tmp_path / parallel_compile.BACKGROUND_LOCK).read_text() == ""
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)
        os.close(lock)


# One of the processes of a simultaneous start, once per cache directory of argv[1] (one
# repetition each, imported once): released at the instant argv[2] (and REPETITION_GAP seconds
# later for each next directory), it decides whether a background compile runs (starting one if
# none does; here one that runs until all three processes have decided, or the file "release"
# appears) and reads its process id, or (argv[3] "poll") only reads the id as soon as the lock
# is held; then it leaves a file "decided-<pid>" in the directory.
SIMULTANEOUS = """
import os, sys, time
from pathlib import Path
from symblade import kernel_cache
from symblade.analysis import parallel_compile
directory = None

def run_background(arguments):
    deadline = time.time() + 60.0
    while len(list(directory.glob("decided-*"))) < 3 and \\
            not (directory / "release").exists() and time.time() < deadline:
        time.sleep(0.02)

parallel_compile.run_background = run_background
for repetition, name in enumerate(sys.argv[1].split(os.pathsep)):
    directory = Path(name)
    kernel_cache._DIRECTORY[:] = [directory]
    parallel_compile._BACKGROUND.clear()  # (the former repetition's, in another directory)
    go = float(sys.argv[2]) + REPETITION_GAP * repetition
    time.sleep(max(0.0, go - time.time() - 0.05))
    while time.time() < go:
        pass
    if sys.argv[3] == "poll":
        pid, deadline = None, time.time() + 30.0
        while pid is None and time.time() < deadline:
            pid = parallel_compile.background_pid()
        print("poll", pid)
    else:
        compiling = parallel_compile._background_compiling({})
        started = parallel_compile._BACKGROUND[0].pid if parallel_compile._BACKGROUND else 0
        print(compiling, started, parallel_compile.background_pid())
    sys.stdout.flush()
    (directory / f"decided-{os.getpid()}").touch()
"""
REPETITION_GAP = 0.3  # [s]


def test_two_processes_starting_together_agree_on_one_background_compile(tmp_path):
    """Two solving processes and a reader released at the same instant, a few times: exactly
    one background compile starts, both solving processes take it for running (neither
    compiles in the foreground beside it), and every reader of the lock file gets its process
    id (never an empty file or a former compile's id, which would name another process)."""
    import time

    directories = [tmp_path / str(repetition) for repetition in range(3)]
    for directory in directories:
        directory.mkdir()
        (directory / parallel_compile.BACKGROUND_LOCK).write_text("4242\n")  # a killed one's
    go = str(time.time() + 1.5)
    script = SIMULTANEOUS.replace("REPETITION_GAP", repr(REPETITION_GAP))
    processes = [subprocess.Popen([sys.executable, "-c", script,
                                   os.pathsep.join(map(str, directories)), go, role],
                                  stdout=subprocess.PIPE, text=True, env=_environment())
                 for role in ("solve", "solve", "poll")]
    try:
        outputs = [p.communicate(timeout=120)[0].splitlines() for p in processes]
    finally:
        for directory in directories:
            (directory / "release").touch()  # (the background compiles end)
    assert all(p.returncode == 0 for p in processes), outputs
    assert all(len(lines) == len(directories) for lines in outputs), outputs
    for repetition in range(len(directories)):
        (*solving, poll) = [lines[repetition].split() for lines in outputs]
        started = [int(started) for _, started, _ in solving if started != "0"]
        assert len(started) == 1, outputs
        assert [compiling for compiling, _, _ in solving] == ["True", "True"], outputs
        assert [pid for _, _, pid in solving] == [str(started[0])] * 2, outputs
        assert poll == ["poll", str(started[0])], outputs


KERNELS = """
from numba import njit


@njit(cache=True)
def written(x):
    return 2.0 * x


@njit(cache=True)
def later(x):
    return 3.0 * x
"""


def test_an_uncompiled_call_loads_what_the_cache_holds(monkeypatch, tmp_path):
    """Within interpreted(), a kernel whose compiled version is in the cache (written by
    another process: here an earlier import of the same module) is loaded from it and runs
    compiled, none compiles, and one the cache lacks runs as Python -- until another process
    writes it, when the next call loads it; a directory unchanged since a miss is not read."""
    import importlib.util

    kernel_cache.install()
    monkeypatch.setattr(kernel_cache, "is_symblade_source", lambda path: True)
    monkeypatch.setattr(kernel_cache, "_DIRECTORY", [tmp_path / "cache"])
    ran_as_python = []
    monkeypatch.setattr(kernel_cache, "STAND_IN",
                        [lambda py_func: ran_as_python.append(py_func.__name__) or py_func])
    source = tmp_path / "loose_kernels.py"
    source.write_text(KERNELS)

    def imported():  # (a fresh module: its dispatchers know only the cache)
        spec = importlib.util.spec_from_file_location("loose_kernels", source)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        return module

    writer = imported()
    assert writer.written(1.0) == 2.0  # compiled and cached ("the background compile")
    solver = imported()
    with numba.core.event.install_recorder("numba:compile") as recorder, \
            kernel_cache.interpreted():
        assert solver.written(2.0) == 4.0 and solver.later(2.0) == 6.0
        assert list(solver.written.signatures) == [(numba.float64,)]  # loaded: compiled code
        assert ran_as_python == ["later"] and not solver.later.signatures
        with ThreadPoolExecutor(1) as pool:  # another thread's compile writes its entry
            assert pool.submit(writer.later, 1.0).result() == 3.0
        assert solver.later(1.0) == 3.0 and list(solver.later.signatures) == [(numba.float64,)]
    compiled = [e.data["dispatcher"] for _, e in recorder.buffer if e.is_start]
    assert ran_as_python == ["later"] and compiled == [writer.later]  # (the writer's only)
    assert kernel_cache.loaded_while_interpreted(solver.written)
    assert not kernel_cache.loaded_while_interpreted(writer.written)
    # a miss in a directory that has settled since: the next call does not read the cache
    monkeypatch.setattr(kernel_cache, "_SETTLED_NS", 0)
    reader = imported()
    loads = []
    real_load = reader.later._cache.load_overload
    monkeypatch.setattr(reader.later._cache, "load_overload",
                        lambda *arguments: loads.append(1) or real_load(*arguments))
    for cache_file in list(tmp_path.rglob("*later*.nb*")):  # (the entry gone again)
        cache_file.unlink()
    with kernel_cache.interpreted():
        assert reader.later(1.0) == reader.later(2.0) / 2.0 == 3.0
    assert len(loads) == 1 and not reader.later.signatures
    with kernel_cache.interpreted(from_cache=False):  # (the uncompiled solve of the test above)
        assert reader.written(1.0) == 2.0 and not reader.written.signatures


def test_a_miss_for_some_argument_types_does_not_hide_others_the_cache_holds(monkeypatch,
                                                                             tmp_path):
    """Within interpreted(), a kernel the cache holds for float arguments but not for integer
    ones: the integer call runs as Python, and the float call after it, in the same settled
    directory, still loads its compiled version (a miss is one argument types', not the
    function's)."""
    import importlib.util

    kernel_cache.install()
    monkeypatch.setattr(kernel_cache, "is_symblade_source", lambda path: True)
    monkeypatch.setattr(kernel_cache, "_DIRECTORY", [tmp_path / "cache"])
    monkeypatch.setattr(kernel_cache, "_SETTLED_NS", 0)
    ran_as_python = []
    monkeypatch.setattr(kernel_cache, "STAND_IN",
                        [lambda py_func: ran_as_python.append(py_func.__name__) or py_func])
    source = tmp_path / "typed_kernels.py"
    source.write_text(KERNELS)

    def imported():
        spec = importlib.util.spec_from_file_location("typed_kernels", source)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        return module

    assert imported().written(1.0) == 2.0  # cached for float64 only
    solver = imported()
    with kernel_cache.interpreted():
        assert solver.written(1) == 2 and ran_as_python == ["written"]  # int64: not cached
        assert solver.written(2.0) == 4.0
    assert ran_as_python == ["written"]
    assert list(solver.written.signatures) == [(numba.float64,)]


def test_testing_the_lock_leaves_no_copy_of_its_descriptor_holding_it(monkeypatch, tmp_path):
    """background_running and background_pid take the lock to test it: a copy of the
    descriptor that took it (a process forked meanwhile by another thread, here a dup) does
    not keep it held after the test, so that no background compile is seen running for as
    long as that copy lives."""
    monkeypatch.setattr(kernel_cache, "_DIRECTORY", [tmp_path])
    copies = []
    taken = parallel_compile._try_lock

    def copied(*arguments, **options):
        descriptor = taken(*arguments, **options)
        if descriptor is not None:
            copies.append(os.dup(descriptor))
        return descriptor

    monkeypatch.setattr(parallel_compile, "_try_lock", copied)
    try:
        for test in (parallel_compile.background_running, parallel_compile.background_pid):
            assert not test() and not test() and len(copies) == 2
            while copies:
                os.close(copies.pop())
    finally:
        while copies:
            os.close(copies.pop())


def test_a_gate_held_too_long_leaves_the_block_ungated(monkeypatch, tmp_path):
    """A process stopped while it holds the gate (a debugger, a suspended job) delays the
    others' tests of the lock by GATE_WAIT at most: then they run ungated."""
    import fcntl
    import time

    monkeypatch.setattr(kernel_cache, "_DIRECTORY", [tmp_path])
    monkeypatch.setattr(parallel_compile, "GATE_WAIT", 0.2)
    holder = os.open(tmp_path / parallel_compile.BACKGROUND_GATE, os.O_RDWR | os.O_CREAT)
    try:
        fcntl.flock(holder, fcntl.LOCK_EX)  # (another open file: it blocks this process too)
        start = time.monotonic()
        assert not parallel_compile.background_running()
        assert 0.2 <= time.monotonic() - start < 5.0
    finally:
        os.close(holder)
    start = time.monotonic()
    assert not parallel_compile.background_running()
    assert time.monotonic() - start < 0.2  # the gate free: no wait

"""A first solve's kernels: compiled on two cores, or a small solve run uncompiled while they
compile in the background.

Tiered first solve.  When a solve finds its solver kernels missing from the kernel cache
(symblade.kernel_cache: a fresh install, a new build) and its mesh has at most
INTERPRETED_DOFS degrees of freedom (first_solve), it

- starts one background compile (start_background), unless one is running already (this
  process's or another's: it holds BACKGROUND_LOCK in the cache directory, a lock the system
  releases when the holder ends, so that a killed one blocks nobody): a process in its own
  session, its streams on /dev/null, that runs the same solve compiled (with the two-process
  scheme below), writes the cache and exits; stopped after BACKGROUND_TIME_LIMIT seconds.
  Whoever tests, takes or names that lock does so holding BACKGROUND_GATE (a second lock, held
  for a moment only), so that a test never collides with another test or a start, and the
  lock file's process id is written before anyone can see the lock held (background_pid).  Numba
  writes each cache file whole (a temporary file, then renamed), so a background compile killed
  at any moment leaves no broken entry (an index without its data file reads as missing);
- runs this solve uncompiled: every symblade kernel that the cache does not hold (yet) as its
  Python function (symblade.kernel_cache.interpreted; the generated element quadrature, the
  statics' field-matrix products and the deformed inertia as NumPy products, python_stand_in),
  those it holds loaded from it and compiled, on one thread (Python holds the GIL), the same
  algorithm: the results agree with the compiled solve's to rounding.  One note line says so.

A later solve of the same process runs compiled once the background compile has filled the
cache, uncompiled again while it runs (if small), and as below otherwise.  Being a per-thread
context variable, the uncompiled mode changes nothing that other threads see (fan_diagram's
solves on two threads, the nested iteration's coarse solve): each solve decides for itself.
Larger meshes, SYMBLADE_BACKGROUND_COMPILE=0 (this tier off), SYMBLADE_PARALLEL_COMPILE=0
(this and the helper below off), a private temporary cache and ``symblade warm-up``
(compile_every_solve) keep the behaviour below.  About the deformed state (no helper) the
same holds up to INTERPRETED_DEFORMED_VALUES free values.

Two processes.  Numba compiles one function at a time per process (under its compiler lock), and a solve
reaches its kernels in order: the generated station kernels first (densities, quadrature,
centrifugal load), then the deformation-coordinate factor, the band and Lanczos
kernels and the modal energies.  When a solve finds the latter missing from the kernel cache
(symblade.kernel_cache: a fresh install, a new build), it starts one helper process (a fork of
this one on Linux, which saves the helper the second of CPU a new interpreter spends importing
NumPy, SciPy and Numba; a new interpreter elsewhere) that runs the same solve with the same
arguments, but with the generated kernels and the quadrature's carry from the tip run as plain
Python (their ``py_func``; the element quadrature as NumPy products): the helper compiles, at
once, exactly the solver kernels and type signatures this solve will reach, and writes them to
the shared cache, where this process finds them when it gets there: a missing entry of a kernel
the helper compiles is waited for while the helper runs (symblade.kernel_cache.WAIT_FOR_ENTRY),
and whatever it did not write is compiled here once it has exited.  So that this process is not
idle while it waits, it compiles the kernels that follow the eigen-solve first
(compile_after_eigen_solve), then the station kernels.  The results are this process's alone.

Started once per process at most, only with two or more CPUs available, never from the helper
itself, and not when the environment variable SYMBLADE_PARALLEL_COMPILE is "0".  The helper is stopped when this process
exits (Numba writes each cache file whole, so an interrupted helper leaves no broken entry).
"""
from __future__ import annotations

import atexit
import contextlib
import os
import pickle
import signal
import stat
import subprocess
import sys
import tempfile
import threading
import time
import warnings
from pathlib import Path

try:
    import fcntl
except ImportError:  # (not on Windows: no tiered first solve there)
    fcntl = None

ENVIRONMENT_VARIABLE = "SYMBLADE_PARALLEL_COMPILE"  # "0": neither helper nor background
BACKGROUND_VARIABLE = "SYMBLADE_BACKGROUND_COMPILE"  # "0": no uncompiled first solve
_HELPERS: list = []  # the helper processes started by this process
_STARTED = [0.0]  # time.monotonic() when the helper started
# Seconds after which a helper still running is taken to hang and is stopped (a cold compile of
# the solver kernels takes some 10 s on a quiet machine, minutes on a loaded one)
HELPER_TIME_LIMIT = 900.0

# The largest mesh (degrees of freedom) whose first solve runs uncompiled: as Python, a solve
# costs about 1.5 s + 3 s per 1000 degrees of freedom of CPU (18 modes), where compiling its
# kernels costs some 20 s, 10-12 s on two cores (docs/performance.md, "First solve after an
# install")
INTERPRETED_DOFS = 1500
# The same about the deformed state (free values, 12 per element): about 0.6 s + 4.5 s per
# 1000 values as Python, where compiling its kernels costs some 35 s of CPU in one process
INTERPRETED_DEFORMED_VALUES = 2000
BACKGROUND_LOCK = "background-compile.lock"  # in the build's cache directory
# Held (for a moment) around every test, start and reading of BACKGROUND_LOCK
BACKGROUND_GATE = "background-compile.gate"
GATE_WAIT = 10.0  # seconds: the longest wait for the gate, then the block runs ungated
BACKGROUND_TIME_LIMIT = 900  # seconds
INTERPRETED_NOTE = ("symblade: this solve runs uncompiled while the kernels compile in the "
                    "background (once) ...")
_BACKGROUND: list = []  # the background compile this process started (at most one)
_COMPILE_ONLY = [False]  # this process compiles every solve (a background compile, warm-up)


def _available_cpus() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # (not on every platform)
        return os.cpu_count() or 1


def has_cache_entry(dispatcher) -> bool:
    """A compiled function of symblade has an entry (an index file) in the kernel cache."""
    cache = dispatcher._cache
    return (Path(cache._cache_path) / f"{cache._impl.filename_base}.nbi").exists()


def _marker_kernel(deformed: bool):
    """A kernel that only the solve compiles, late: the deformation-coordinate factor, or
    about the deformed state the generated strains."""
    from ..fem import deformation, kernels

    return kernels.statics_module().element_strains if deformed else deformation.factor


def _solver_kernels_cached(deformed: bool = False) -> bool:
    """The kernels of the solve are in the cache (``_marker_kernel``'s entry)."""
    return has_cache_entry(_marker_kernel(deformed))


def _solver_kernels_loaded(deformed: bool = False) -> bool:
    """This process runs the solve's kernels compiled already (``_marker_kernel`` has a
    compiled version: an earlier solve compiled or loaded them, not an uncompiled solve that
    found it in the cache, which may hold some of the kernels only), so that an uncompiled
    mode would change nothing but its thread count."""
    from .. import kernel_cache

    marker = _marker_kernel(deformed)
    return bool(marker.signatures) and not kernel_cache.loaded_while_interpreted(marker)


def _shared_cache() -> bool:
    """The kernels are cached in the user's cache directory (not a private temporary one, which
    another process would not find)."""
    from .. import kernel_cache

    return kernel_cache.cache_directory() == kernel_cache.cache_root() / kernel_cache.build_key()


@contextlib.contextmanager
def first_solve(solve_arguments: dict, n_dofs: int, deformed: bool = False):
    """The block runs ``symblade.analysis.modal.solve(**solve_arguments)`` (a mesh of
    ``n_dofs`` degrees of freedom; ``deformed``: about the deformed state, ``n_dofs`` its free
    values): uncompiled, beside a background compile, when its kernels are not cached and the
    mesh is small (the block's value True; see the module's docstring), else compiled (False),
    with the compile helper where it is missing (not about the deformed state)."""
    from .. import kernel_cache

    tiered = not _COMPILE_ONLY[0] and fcntl is not None and "0" not in (
        os.environ.get(ENVIRONMENT_VARIABLE), os.environ.get(BACKGROUND_VARIABLE)) and \
        n_dofs <= (INTERPRETED_DEFORMED_VALUES if deformed else INTERPRETED_DOFS) and \
        not _solver_kernels_loaded(deformed) and _shared_cache()  # (the cheap test first)
    # (while a background compile runs, the cache may hold some of the kernels only)
    if not tiered or not (background_running() or (not _solver_kernels_cached(deformed) and
                                                    _background_compiling(solve_arguments))):
        if not deformed:
            start_helper(solve_arguments)
        yield False
        return
    kernel_cache.NOTE.say(INTERPRETED_NOTE)
    with uncompiled():
        yield True


@contextlib.contextmanager
def uncompiled(from_cache: bool = True):
    """Within the block, on this thread, symblade's kernels that are not compiled yet are
    loaded from the kernel cache where it holds them (``from_cache``: a background compile may
    have written some), else run as Python (python_stand_in); none is compiled."""
    from .. import kernel_cache

    kernel_cache.STAND_IN[0] = python_stand_in
    with kernel_cache.interpreted(from_cache=from_cache):
        yield


def compile_every_solve() -> None:
    """From now on this process's solves compile their kernels (``symblade warm-up``): none
    runs uncompiled."""
    _COMPILE_ONLY[0] = True


def _lock_path(name: str = BACKGROUND_LOCK, directory: Path | None = None) -> Path:
    from .. import kernel_cache

    return (directory or kernel_cache.cache_directory()) / name


@contextlib.contextmanager
def _gate(directory: Path | None = None):
    """The block runs holding BACKGROUND_GATE: no other process tests, takes or names the
    background compile's lock meanwhile.  (Others hold it for a moment only, so this waits for
    it, at most GATE_WAIT seconds: a process stopped within its block (a debugger, a suspended
    job) must not stop the others' first solves; a gate file that cannot be opened or locked,
    or not within that time, leaves the block ungated.)  The lock is
    released explicitly: a process forked within the block shares the descriptor's lock until
    it closes its copy."""
    try:
        descriptor = os.open(_lock_path(BACKGROUND_GATE, directory), os.O_RDWR | os.O_CREAT,
                             0o644)
    except OSError:
        yield
        return
    try:
        deadline = time.monotonic() + GATE_WAIT
        while True:
            try:
                fcntl.flock(descriptor, fcntl.LOCK_EX | fcntl.LOCK_NB)
                break
            except BlockingIOError:
                if time.monotonic() > deadline:
                    break
                time.sleep(0.002)
            except OSError:
                break
        yield
    finally:
        _release(descriptor)


def _release(descriptor: int) -> None:
    """Unlock and close a lock's descriptor: unlocked explicitly, since a process forked
    meanwhile (by another thread, e.g. a worker pool's) shares the descriptor's lock until it
    closes its copy, and would hold the lock as long as it lives."""
    with contextlib.suppress(OSError):
        fcntl.flock(descriptor, fcntl.LOCK_UN)
    os.close(descriptor)


def _try_lock(held: list = None, directory: Path | None = None):
    """A descriptor of the lock file holding its lock, or None where another process holds
    it (then True is appended to ``held``) or it cannot be opened (nothing appended)."""
    try:
        descriptor = os.open(_lock_path(BACKGROUND_LOCK, directory), os.O_RDWR | os.O_CREAT,
                             0o644)
    except OSError:
        return None
    try:
        fcntl.flock(descriptor, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        os.close(descriptor)
        if held is not None:
            held.append(True)
        return None
    return descriptor


def background_running() -> bool:
    """A background compile (of this process or another) is running for this build: another
    process holds the lock (a lock file that cannot be opened, e.g. another user's, counts as
    none running, not as one running for ever)."""
    if fcntl is None:
        return False
    held = []
    with _gate():  # (a test of its own would make another process's test or start fail)
        descriptor = _try_lock(held)
        if descriptor is not None:
            _release(descriptor)  # (the lock just taken)
    return bool(held)


def background_pid(directory: Path | None = None) -> int | None:
    """The process id of the background compile running for this build (also its session's
    and process group's: it leads a session of its own), read while it holds the lock; None
    where none runs, or where it is ending (it empties the file after its solve).  The id is
    written, within the gate, before the lock can be seen held: never empty or a former
    compile's for a running one.  ``directory``: the build's cache directory (default this
    process's, symblade.kernel_cache.cache_directory)."""
    if fcntl is None:
        return None
    held = []
    with _gate(directory):
        descriptor = _try_lock(held, directory)
        if descriptor is not None:
            _release(descriptor)
        if not held:
            return None
        with contextlib.suppress(OSError, ValueError):
            return int(_lock_path(BACKGROUND_LOCK, directory).read_text().strip())
    return None


def wait_for_background(timeout: float = BACKGROUND_TIME_LIMIT) -> bool:
    """Wait until no background compile runs for this build (at most ``timeout`` seconds);
    whether none runs."""
    deadline = time.monotonic() + timeout
    for process in _BACKGROUND:
        process.poll()  # (reaps this process's own: it must not stay a zombie)
    while background_running():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.1)
        for process in _BACKGROUND:
            process.poll()
    return True


_STARTING = threading.Lock()


def _background_compiling(solve_arguments: dict) -> bool:
    """A background compile runs for this build: another process's, or this process's, started
    now if it has started none (one that ended without filling the cache is not started
    again: this process then compiles as without it)."""
    with _STARTING:
        for process in _BACKGROUND:
            process.poll()
        if background_running():
            return True
        if _BACKGROUND:
            return False
        # (not started: another process may have started one since the test above)
        return start_background(solve_arguments) or background_running()


def start_background(solve_arguments: dict) -> bool:
    """Start the background compile of ``solve(**solve_arguments)`` holding the lock (a fork of
    this process on Linux with no other thread running, else a new interpreter); whether it
    was started (False also when another process holds the lock)."""
    with _gate():  # (the process id written before another process can see the lock held)
        lock = _try_lock()
        if lock is None:
            return False
        try:  # the background process holds the lock through its own copy of the descriptor
            process = _forked_background(solve_arguments) if _can_fork() else \
                _background_interpreter(solve_arguments, lock)
            if process is not None:  # (its process id, for whoever must stop it: background_pid)
                os.ftruncate(lock, 0)
                os.write(lock, f"{process.pid}\n".encode())
        finally:
            os.close(lock)
    if process is None:
        return False
    _BACKGROUND.append(process)
    return True


def _forked_background(solve_arguments: dict):
    """The background compile as a copy of this process in a session of its own."""
    pid = os.fork()
    if pid:
        return _ForkedHelper(pid)
    code = 1
    try:
        _close_inherited(BACKGROUND_GATE)  # (the gate is its parent's, released by it)
        os.setsid()  # (no signal of this process's terminal reaches it)
        for number in (signal.SIGTERM, signal.SIGINT, signal.SIGHUP):
            signal.signal(number, signal.SIG_DFL)
        devnull = os.open(os.devnull, os.O_RDWR)
        for stream in range(3):
            os.dup2(devnull, stream)
        _close_inherited_pipes(devnull)
        warnings.simplefilter("ignore")
        run_background(solve_arguments)
        code = 0
    finally:
        os._exit(code)


def _background_interpreter(solve_arguments: dict, lock: int):
    """The background compile as a new Python process in a session of its own, inheriting the
    lock's descriptor; None if it cannot be started."""
    from .. import kernel_cache

    return _new_interpreter(solve_arguments, kernel_cache.cache_root(), "--background",
                            start_new_session=True, pass_fds=(lock,))


def _end_background(number, frame):
    """SIGALRM in a background compile past its time limit: it and its helper end at once."""
    os.killpg(os.getpgid(0), signal.SIGKILL)


def run_background(solve_arguments: dict) -> None:
    """The background compile's work: the solve, compiled (the kernels written to the cache),
    with the compile helper beside it; ended by SIGALRM after BACKGROUND_TIME_LIMIT seconds."""
    from .. import kernel_cache
    from .modal import solve

    _COMPILE_ONLY[0] = True
    kernel_cache.NOTE.enabled = False
    signal.signal(signal.SIGALRM, _end_background)
    signal.alarm(BACKGROUND_TIME_LIMIT)
    try:
        solve(**solve_arguments)
    finally:
        while _HELPERS:  # (ended, or ending: it stops at the inertia count)
            _HELPERS.pop().wait()
        _clear_lock_owner()


def start_helper(solve_arguments: dict) -> bool:
    """Start the helper for ``symblade.analysis.modal.solve(**solve_arguments)`` if the solver
    kernels are not in the cache and the conditions above hold; whether it was started.  On
    Linux, with no other thread running, the helper is a fork of this process (_forked_helper);
    elsewhere a new interpreter (_new_interpreter)."""
    if _HELPERS or os.environ.get(ENVIRONMENT_VARIABLE) == "0" or _solver_kernels_loaded() or \
            _available_cpus() < 2:
        return False  # (kernels running compiled here were compiled or found in the cache)
    from .. import kernel_cache
    from ..fem import deformation

    root = kernel_cache.cache_root()
    if has_cache_entry(deformation.factor) or \
            kernel_cache.cache_directory() != root / kernel_cache.build_key():
        return False  # (a private temporary cache, which the helper would not find)
    helper = _forked_helper(solve_arguments) if _can_fork() else \
        _new_interpreter(solve_arguments, root)
    if helper is None:
        return False
    if not _HELPERS:
        atexit.register(stop_helpers)
    _HELPERS.append(helper)
    _STARTED[0] = time.monotonic()
    kernel_cache.WAIT_FOR_ENTRY[0] = _helper_compiles
    compile_after_eigen_solve()
    return True


def _can_fork() -> bool:
    """A copy of this process can be the helper: Linux's fork (elsewhere fork is unsafe with
    the system's libraries or missing), and no other thread running (a forked copy has only
    the calling thread: one holding a lock would leave it held)."""
    return sys.platform.startswith("linux") and hasattr(os, "fork") and \
        threading.active_count() == 1


class _ForkedHelper:
    """A helper forked from this process: the interface of subprocess.Popen that stop_helpers
    and _helper_compiles use.  Only the process that forked it can reap it: in a copy of that
    process (a fork of a sweep's worker pool) or where the children are reaped by the system
    (SIGCHLD ignored) it counts as ended."""

    def __init__(self, pid: int):
        self.pid, self.returncode, self.owner = pid, None, os.getpid()

    def _reap(self, options: int):
        if os.getpid() != self.owner:
            self.returncode = 0
            return
        try:
            pid, status = os.waitpid(self.pid, options)
        except ChildProcessError:
            self.returncode = 0
            return
        if pid:
            self.returncode = os.waitstatus_to_exitcode(status)

    def poll(self):
        if self.returncode is None:
            self._reap(os.WNOHANG)
        return self.returncode

    def terminate(self):
        if self.poll() is None:
            os.kill(self.pid, signal.SIGTERM)

    def wait(self):
        if self.returncode is None:
            self._reap(0)
        return self.returncode


def _inherited_descriptors():
    """(descriptor, os.stat_result, target path) of this process's open descriptors above the
    standard streams (none where there is no /proc)."""
    try:
        names = os.listdir("/proc/self/fd")
    except OSError:
        return
    for name in names:
        descriptor = int(name)
        if descriptor <= 2:
            continue
        try:
            target, status = os.readlink(f"/proc/self/fd/{name}"), os.fstat(descriptor)
        except OSError:  # (the listing's own descriptor, closed meanwhile)
            continue
        yield descriptor, status, target


def _close_inherited(*names) -> None:
    """Close this (forked) process's descriptors of the files ``names`` of the cache directory
    (default BACKGROUND_LOCK and BACKGROUND_GATE): a helper forked by a background compile
    would otherwise hold the lock after that compile has been killed, and every small solve
    would run uncompiled until the helper ends."""
    for descriptor, _, target in list(_inherited_descriptors()):
        if os.path.basename(target) in (names or (BACKGROUND_LOCK, BACKGROUND_GATE)):
            os.close(descriptor)


def _close_inherited_pipes(devnull: int) -> None:
    """Release the pipes and sockets a forked background compile inherits: a reader of a pipe
    whose write end the calling program holds would otherwise wait for its end of file until the
    background compile ends.  Each descriptor is pointed at ``devnull`` (/dev/null) rather than
    closed: a Python object of the program that owns it may close it later, and a closed number
    could by then be a file of the background compile's own."""
    for descriptor, status, _ in list(_inherited_descriptors()):
        if stat.S_ISFIFO(status.st_mode) or stat.S_ISSOCK(status.st_mode):
            os.dup2(devnull, descriptor)


def _clear_lock_owner() -> None:
    """Empty the lock file this background compile holds (its process id, written by
    start_background, names no process once it has ended)."""
    with _gate():
        for descriptor, _, target in list(_inherited_descriptors()):
            if os.path.basename(target) == BACKGROUND_LOCK:
                with contextlib.suppress(OSError):
                    os.ftruncate(descriptor, 0)


def _forked_helper(solve_arguments: dict):
    """The helper as a copy of this process (os.fork): it starts with the modules this process
    has imported (NumPy, SciPy, Numba, symblade: most of a second interpreter's CPU second of
    start-up saved), runs run_helper and ends without running this process's exit handlers."""
    from .. import kernel_cache

    pid = os.fork()
    if pid:
        return _ForkedHelper(pid)
    code = 1
    try:  # the helper: nothing of it reaches this process's streams
        for number in (signal.SIGTERM, signal.SIGINT):  # (stop_helpers must be able to end it)
            signal.signal(number, signal.SIG_DFL)
        _close_inherited()
        devnull = os.open(os.devnull, os.O_RDWR)
        for stream in range(3):
            os.dup2(devnull, stream)
        warnings.simplefilter("ignore")
        os.environ[ENVIRONMENT_VARIABLE] = "0"
        kernel_cache.NOTE.enabled = False
        run_helper(solve_arguments)
        code = 0
    finally:
        os._exit(code)


def _new_interpreter(solve_arguments: dict, root: Path, *flags, **popen_options):
    """The helper (or with the flag "--background", the background compile) as a new Python
    process (``python -m`` this module), its arguments in a temporary pickle file, which it
    deletes; None if it cannot be started."""
    from .. import kernel_cache

    package_parent = str(Path(__file__).resolve().parents[2])
    environment = dict(os.environ, **{kernel_cache.ENVIRONMENT_VARIABLE: str(root)})
    if not flags:  # (the helper starts no helper; the background compile does)
        environment[ENVIRONMENT_VARIABLE] = "0"
    environment["PYTHONPATH"] = os.pathsep.join(
        p for p in (package_parent, os.environ.get("PYTHONPATH")) if p)
    with tempfile.NamedTemporaryFile("wb", prefix="symblade-solve-", suffix=".pickle",
                                     delete=False) as arguments:
        path = Path(arguments.name)
    try:
        path.write_bytes(pickle.dumps(solve_arguments))
        return subprocess.Popen([sys.executable, "-W", "ignore", "-m", __name__, *flags,
                                 str(path)], stdin=subprocess.DEVNULL,
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                env=environment, **popen_options)
    except Exception:  # (a blade that cannot be pickled, no process): no helper, no harm
        path.unlink(missing_ok=True)
        return None


def compile_after_eigen_solve() -> None:
    """Compile now the kernels a solve reaches after its eigen-solve (the inertia count that
    certifies it, the mass norms |Um q| of the normalisation, the modal energies, the labels' sign
    changes), by calls on
    tiny arrays of the solve's own argument types (C-ordered float64 bands, int64 components,
    complex128 modes): this process would otherwise wait, idle, for the helper's Lanczos
    kernels and compile these after them."""
    import numpy as np

    from ..linalg import banded
    from . import modes

    band = np.zeros((2, 2))
    banded.quadratic_inertia(band, band, band, 0.0)
    banded.factor_norms(band, np.zeros((2, 1), dtype=complex))
    banded.block_energies(band, np.zeros(2, dtype=np.int64), 1, np.zeros((2, 1), dtype=complex))
    shape = np.zeros((1, 2), dtype=complex)
    modes._sign_changes(shape, shape, np.arange(2.0))


def _compiled_here(py_func) -> bool:
    """The helper runs this function as Python: this process compiles it.  (The helper
    compiles the classic-section mapping, the first generated kernels a solve calls, and
    reaches them before this process does: that balances the two processes' work.)"""
    module = py_func.__module__
    return (module.startswith("symblade.generated.") and module != "symblade.generated.classic") \
        or module == "symblade.fem.quadrature"


def _compiled_after_eigen_solve(py_func) -> bool:
    """One of the kernels compile_after_eigen_solve compiles in this process (the helper stops
    before them)."""
    from ..linalg import banded
    from . import modes

    return py_func in (banded.quadratic_inertia.py_func, banded._factor_norms.py_func,
                       banded.block_energies.py_func, modes._sign_changes_along_span.py_func)


def _helper_compiles(py_func) -> bool:
    """A helper is still running and compiles ``py_func`` (so its cache entry is worth waiting
    for rather than compiling it here too)."""
    if _compiled_here(py_func) or _compiled_after_eigen_solve(py_func):
        return False
    if time.monotonic() - _STARTED[0] > HELPER_TIME_LIMIT:
        stop_helpers()  # (a helper that hangs: this process compiles what is left)
    return any(h.poll() is None for h in _HELPERS)


def stop_helpers() -> None:
    """Stop the helpers still running (their finished cache entries stay)."""
    while _HELPERS:
        helper = _HELPERS.pop()
        if helper.poll() is None:
            helper.terminate()
        helper.wait()


def _numpy_quadrature(module):
    """The generated ``element_quadrature`` of ``module`` as NumPy products (the same sum, in
    NumPy's order: equal to rounding)."""
    import numpy as np

    densities_of = module.density_matrices

    def element_quadrature(parameters, weights, shape_values, length, out):
        n_fields = shape_values.shape[1]
        densities = np.empty((out.shape[1], n_fields, n_fields))
        out[:] = 0.0
        for e in range(parameters.shape[0]):
            for q in range(weights.size):
                densities_of(*parameters[e, q], densities)
                b = shape_values[q]
                out[e] += (weights[q] * length) * (b.T @ densities @ b)

    return element_quadrature


def _numpy_field_products(module):
    """The generated statics' products with the field matrix B (``_field_rows``,
    ``_add_field_form``, which the compiled kernels apply by B's structure)
    as NumPy products with B written out: equal to rounding, and as Python a few matrix products
    instead of loops over B's entries."""
    import numpy as np

    columns = np.arange(18)  # element value 6 a + 3 m + k: node a, field 6 m + k
    node = columns // 6
    field = 6 * ((columns % 6) // 3) + columns % 3

    def field_matrix(q, length):
        b = np.zeros((12, 18))
        b[field, columns] = module.SHAPE_VALUES[q, node]
        b[field + 3, columns] = module.SHAPE_SLOPES[q, node] / length
        return b

    def _field_rows(q, length, h, out):
        out[:] = field_matrix(q, length).T @ h

    def _add_field_form(q, length, weight, h, rows, out):
        b = field_matrix(q, length)
        out += weight * (b.T @ h @ b)

    return {"_field_rows": _field_rows, "_add_field_form": _add_field_form}


def _numpy_inertia(module):
    """The generated deformed inertia's ``element_inertia`` as NumPy products, N^T m N with
    N = (N_0 I, N_1 I, N_2 I) (the same products, in NumPy's order: equal to rounding)."""
    import numpy as np

    point_inertia = module.point_inertia

    def element_inertia(nodes, lengths, parameters, mass, gyroscopic):
        m, g = np.empty((6, 6)), np.empty((6, 6))
        mass[:] = 0.0
        gyroscopic[:] = 0.0
        for e in range(lengths.size):
            for q in range(module.MASS_GAUSS_WEIGHTS.size):
                shape = np.kron(module.MASS_SHAPE_VALUES[q][None, :], np.eye(6))  # (6, 18)
                point_inertia(shape @ nodes[2 * e:2 * e + 3].ravel(), parameters[e, q], m, g)
                weight = module.MASS_GAUSS_WEIGHTS[q] * lengths[e]
                mass[e] += weight * (shape.T @ m @ shape)
                gyroscopic[e] += weight * (shape.T @ g @ shape)

    return element_inertia


# elements a batch stand-in evaluates at a time (its temporaries: an array of that many values
# for each line of the kernel)
_BATCH_CHUNK = 1024


class _ElementwiseMath:
    """The math module for the generated kernels run on arrays: sqrt by NumPy (correctly
    rounded, as math's), every other function element by element through the math module itself
    (the values of a scalar call; a kernel calls them a few times an element), its constants as
    they are."""

    def __init__(self):
        import numpy as np

        self.sqrt = np.sqrt

    def __getattr__(self, name):
        import math

        import numpy as np

        value = getattr(math, name)
        if callable(value):
            value = np.vectorize(value, otypes=[np.float64])
        setattr(self, name, value)
        return value


def _numpy_batch(module, loop_name: str, kernel_name: str):
    """A generated batch loop ``loop_name`` (``parameters`` row e -> ``out[e]`` by the
    straight-line kernel ``kernel_name``, after leading scalar arguments such as the cutting
    forces' xi) as one call of that kernel's Python code on the parameters' columns: each line
    of the kernel one NumPy operation over the elements, the loop's operations in its order
    (equal to rounding), instead of every line interpreted once per element.  A kernel that
    does not run on arrays (a branch on a value, as a theory's piecewise term would print) runs
    in the loop as Python."""
    from types import FunctionType

    import numpy as np

    loop = getattr(module, loop_name).py_func
    scalar = getattr(module, kernel_name).py_func
    on_columns = FunctionType(scalar.__code__, dict(scalar.__globals__, math=_ElementwiseMath()))

    def batch(*arguments):
        *leading, parameters, out = arguments
        for first in range(0, parameters.shape[0], _BATCH_CHUNK):
            stop = first + _BATCH_CHUNK
            try:  # out[k, i, j] written for all the chunk's elements at once: the element last
                on_columns(*leading, *np.ascontiguousarray(parameters[first:stop].T),
                           np.moveaxis(out[first:stop], 0, -1))
            except (TypeError, ValueError):  # (the truth value of an array: a branch)
                loop(*leading, parameters[first:stop], out[first:stop])

    return batch


# the generated batch loops an uncompiled call runs as one call of their kernel on the
# parameters' columns (_numpy_batch): loop -> kernel
BATCH_LOOPS = {"element_matrices_batch": "element_matrices",
               "element_cutting_forces_batch": "element_cutting_forces"}

# the generated kernels an uncompiled call runs as NumPy products: name -> the stand-in of a
# module's kernel of that name
_NUMPY_STAND_INS = {"element_quadrature": _numpy_quadrature, "element_inertia": _numpy_inertia,
                    **{loop: (lambda module, loop=loop, kernel=kernel:
                              _numpy_batch(module, loop, kernel))
                       for loop, kernel in BATCH_LOOPS.items()},
                    **{name: (lambda module, name=name: _numpy_field_products(module)[name])
                       for name in ("_field_rows", "_add_field_form")}}
_STAND_INS: dict = {}


def python_stand_in(py_func):
    """What an uncompiled call of ``py_func`` runs (symblade.kernel_cache.STAND_IN): the
    generated element quadrature, the statics' field-matrix products and the deformed inertia's
    element matrices as NumPy products (_NUMPY_STAND_INS), any other function its own
    (symblade.kernel_cache.own_stand_in)."""
    from .. import kernel_cache

    build = _NUMPY_STAND_INS.get(py_func.__name__)
    if build is not None and py_func.__module__.startswith("symblade.generated."):
        stand_in = _STAND_INS.get(py_func)
        if stand_in is None:
            stand_in = _STAND_INS[py_func] = build(sys.modules[py_func.__module__])
        return stand_in
    return kernel_cache.own_stand_in(py_func)


class _Handover(Exception):
    """The helper has reached the kernels this process compiles after its own (the inertia
    count that certifies the eigen-solve, the modal energies): it stops there."""


def _hand_over(*arguments):
    raise _Handover


def run_helper(solve_arguments: dict) -> None:
    """The helper's work: the solve with the generated kernels and the carry as Python
    (python_stand_in, on this thread: the kernels this process compiles, _compiled_here), up to
    the inertia count after the eigen-solve.  This process compiles the station kernels (about
    8 s of CPU for a BModes blade) while the helper compiles the deformation-coordinate factor,
    the band Cholesky and the Lanczos kernels (about 8 s after its start-up); what follows the
    eigen-solve this process compiles itself, which balances the two."""
    from .. import kernel_cache
    from ..linalg import banded
    from .modal import solve

    kernel_cache.STAND_IN[0] = python_stand_in
    banded.quadratic_inertia = _hand_over
    with kernel_cache.interpreted(_compiled_here):
        try:
            solve(**solve_arguments)
        except _Handover:
            pass


if __name__ == "__main__":
    from symblade.analysis import parallel_compile as _module  # (this module, not __main__)

    if sys.argv[1:] == ["--wait"]:  # (for scripts: wait for a background compile to end)
        sys.exit(0 if _module.wait_for_background() else 1)
    if len(sys.argv) < 2 or not Path(sys.argv[-1]).is_file():  # (a solve's own call: a file)
        print("usage: python -m symblade.analysis.parallel_compile --wait  (wait until a "
              "background compile of the kernels has ended; exit 1 if it failed)",
              file=sys.stderr)
        sys.exit(0 if sys.argv[1:] in (["--help"], ["-h"]) else 2)
    _arguments = Path(sys.argv[-1])
    _solve_arguments = pickle.loads(_arguments.read_bytes())
    _arguments.unlink()
    if sys.argv[1] == "--background":
        _module.run_background(_solve_arguments)
    else:
        _module.run_helper(_solve_arguments)

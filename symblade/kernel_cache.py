"""Where the compiled kernels are kept: a per-user cache directory, never the package directory.

Every ``@njit(cache=True)`` function of symblade (the generated kernels and the hand-written
ones) is cached by Numba in

    $SYMBLADE_CACHE_DIR, else $XDG_CACHE_HOME/symblade, else ~/.cache/symblade

under a sub-directory named for the theory hash of the generated kernels, the Numba version and
the Python version, so that an upgrade never reads another build's machine code and an old
build's directory can be deleted as a whole.  Files in the package directory are left alone:
a read-only installation works, and no sequence of installs (plain, then editable) leaves
cache folders behind in site-packages.  Where the cache directory cannot be written, a private
temporary directory is used instead (SymbladeWarning).

Only symblade's own functions are steered (a cache locator that answers for files inside the
package and its generated kernels); Numba's settings for other code are not changed, and
NUMBA_CACHE_DIR does not move symblade's kernels (SYMBLADE_CACHE_DIR does).  A cache
entry that cannot be read back (a truncated or garbled file) is discarded with a
SymbladeWarning and the kernel compiled again.  While a kernel really compiles (not when it is
loaded from the cache), one line "compiling kernels (once) ..." is written to standard error (by
the command line always, by the library when standard error is a terminal).

Interpreted solves: within ``interpreted()`` (a context variable, so per thread), a call of one
of symblade's compiled functions that finds no compiled version for its argument types loads it
from the cache where the cache holds it (written meanwhile by a background compile: a load
costs milliseconds, and the function then runs compiled), and otherwise runs its Python
function (``py_func``, its ``python_twin`` where a kernel written for the compiler has one, or
the stand-in STAND_IN gives for it) instead of compiling it: the same algorithm, no
compilation, and nothing of the process's modules changed, so that other threads compile and
run compiled code as usual (symblade.analysis.parallel_compile).  A function whose cache
directory has not changed since its last miss for the same argument types is not looked up
again for them.
``run_as_python(sources)`` does the same in every thread of the process for the functions of
some source files only (and for a function called with one of them as an argument), every
other function compiling or loading from the cache as usual.
"""
from __future__ import annotations

import contextlib
import contextvars
import os
import sys
import tempfile
import threading
import time
import warnings
from functools import lru_cache
from pathlib import Path

ENVIRONMENT_VARIABLE = "SYMBLADE_CACHE_DIR"
COMPILING_NOTE = "symblade: compiling kernels (once) ..."

_PACKAGE = Path(__file__).resolve().parent


def cache_root() -> Path:
    """The user's cache directory for symblade ($SYMBLADE_CACHE_DIR, $XDG_CACHE_HOME/symblade or
    ~/.cache/symblade)."""
    configured = os.environ.get(ENVIRONMENT_VARIABLE)
    if configured:
        return Path(configured).expanduser()
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "symblade"


def _theory_hash() -> str:
    from .fingerprint import generated_directory, recorded_hashes, split_module

    try:
        parts = split_module((generated_directory() / "__init__.py").read_text())
    except OSError:
        parts = None
    return (recorded_hashes(parts[0]).get("THEORY_SOURCE_HASH") if parts else None) or "none"


def build_key() -> str:
    """The name of this build's sub-directory: theory hash, Numba and Python versions."""
    import numba

    return (f"theory-{_theory_hash()}-numba-{numba.__version__}"
            f"-py{sys.version_info[0]}{sys.version_info[1]}")


def _writable(directory: Path) -> bool:
    try:
        directory.mkdir(parents=True, exist_ok=True)
        tempfile.TemporaryFile(dir=directory).close()
    except OSError:
        return False
    return True


_DIRECTORY: list = []  # the directory chosen in this process (chosen once, on first use)
_CHOOSING = threading.Lock()


def cache_directory() -> Path:
    """This build's cache directory (created): cache_root() / build_key(), or a private temporary
    directory (with a SymbladeWarning) where that cannot be written."""
    with _CHOOSING:
        if not _DIRECTORY:
            preferred = cache_root() / build_key()
            if _writable(preferred):
                _DIRECTORY.append(preferred)
            else:
                from .errors import SymbladeWarning

                fallback = Path(tempfile.mkdtemp(prefix="symblade-kernels-"))
                warnings.warn(f"the kernel cache directory {preferred} cannot be written: "
                              f"compiled kernels are kept in {fallback} for this run only (set "
                              f"{ENVIRONMENT_VARIABLE} to a writable directory)",
                              SymbladeWarning, stacklevel=2)
                _DIRECTORY.append(fallback)
        return _DIRECTORY[0]


@lru_cache(maxsize=None)
def _source_roots() -> tuple:
    from .fingerprint import generated_directory

    return _PACKAGE, generated_directory().resolve()


@lru_cache(maxsize=None)
def is_symblade_source(py_file: str) -> bool:
    """The file is part of this copy of symblade (the package or its generated kernels)."""
    try:
        path = Path(py_file).resolve()
    except (OSError, ValueError):
        return False
    return any(path.is_relative_to(root) for root in _source_roots())


def _locator_class():
    from numba.core import caching

    class KernelCacheLocator(caching._SourceFileBackedLocatorMixin, caching._CacheLocator):
        """Numba cache locator for symblade's files: cache_directory(), one sub-directory per
        source directory (as Numba's own locators name them)."""

        def __init__(self, py_func, py_file):
            self._py_file = py_file
            self._lineno = py_func.__code__.co_firstlineno
            self._cache_path = os.path.join(cache_directory(),
                                            self.get_suitable_cache_subpath(py_file))

        def get_cache_path(self):
            return self._cache_path

        @classmethod
        def from_function(cls, py_func, py_file):
            if not is_symblade_source(py_file):
                return None
            return super().from_function(py_func, py_file)

    return KernelCacheLocator


# WAIT_FOR_ENTRY[0]: None, or f(py_func) -> True while another process is expected to write the
# function's missing cache entry (symblade.analysis.parallel_compile); the load then waits for it
WAIT_FOR_ENTRY: list = [None]


def _guarded_load(original):
    """Cache.load_overload that, for symblade's functions, treats an entry it cannot read back as
    missing: warn, delete the function's index and data files, compile again.  A missing entry
    that another process is writing (WAIT_FOR_ENTRY) is waited for instead of compiled."""

    def load_overload(self, sig, target_context):
        if not isinstance(getattr(self._impl, "locator", None), _LOCATOR):
            return original(self, sig, target_context)
        try:
            index = Path(self._cache_path) / f"{self._impl.filename_base}.nbi"
            waits = WAIT_FOR_ENTRY[0] is not None and not _INTERPRETED.get()  # (else: Python)
            seen = _stamp(index) if waits else None
            loaded = original(self, sig, target_context)
            if loaded is None and waits:
                written = False
                while loaded is None and WAIT_FOR_ENTRY[0](self._py_func):
                    time.sleep(0.02)  # another process is compiling it: read its index anew
                    # once that process has written the index: Numba writes the index before
                    # the data file, so read again until the data is there too
                    written = written or _stamp(index) != seen
                    if written:
                        loaded = original(self, sig, target_context)
                if loaded is None and written:  # (the process ended after its last write)
                    loaded = original(self, sig, target_context)
            return loaded
        except Exception as error:  # any failure to unpickle or rebuild: the entry is broken
            from .errors import SymbladeWarning

            removed = _discard_entries(self)
            warnings.warn(f"a compiled-kernel cache entry of {self._py_func.__qualname__} could "
                          f"not be read ({type(error).__name__}: {error}); discarded "
                          f"{removed} file(s) in {self._cache_path} and compiling again",
                          SymbladeWarning, stacklevel=2)
            return None

    return load_overload


def _stamp(path: Path):
    """(modification time, size) of a file, None if there is none."""
    try:
        status = path.stat()
    except OSError:
        return None
    return status.st_mtime_ns, status.st_size


def _discard_entries(cache) -> int:
    """Delete the index and data files of one cached function; the number deleted."""
    base = cache._impl.filename_base
    removed = 0
    for path in Path(cache._cache_path).glob(f"{base}.*"):
        if path.suffix in (".nbi", ".nbc"):
            try:
                path.unlink()
                removed += 1
            except OSError:
                pass
    return removed


_INTERPRETED = contextvars.ContextVar("symblade_interpreted", default=False)


def python_twin(twin):
    """Decorator, under ``@njit``: ``twin`` (the same arguments, the same results to rounding)
    is what an interpreted call runs in place of the function's own Python code, which is
    written for the compiler (loops a Python interpreter would take seconds over)."""
    def attach(function):
        function.python_twin = twin
        return function
    return attach


def own_stand_in(py_func):
    """The Python function an interpreted call of ``py_func`` runs: its python_twin, else
    itself."""
    return getattr(py_func, "python_twin", py_func)


# STAND_IN[0](py_func) -> the function run for it in an interpreted call (own_stand_in, or an
# equivalent that runs faster as Python: the element quadrature as NumPy products)
STAND_IN: list = [own_stand_in]


_FROM_CACHE = contextvars.ContextVar("symblade_interpreted_from_cache", default=True)


@contextlib.contextmanager
def interpreted(selected=None, from_cache: bool = True):
    """Within the block, on this thread, symblade's compiled functions that have no compiled
    version for a call are loaded from the cache where it holds them (``from_cache``), else
    run as Python (STAND_IN) instead of compiling: all of them, or those whose Python function
    ``selected(py_func)`` is true (the others compile as usual)."""
    token = _INTERPRETED.set(selected or True)
    cache_token = _FROM_CACHE.set(from_cache)
    try:
        yield
    finally:
        _FROM_CACHE.reset(cache_token)
        _INTERPRETED.reset(token)


# Per function and argument types, its cache directory's stamp at its last miss there
# (_load_cached)
_MISSED: dict = {}
# The mark of a function loaded from the cache by an interpreted call (an attribute of its
# dispatcher, which it lives and dies with)
_LOADED_MARK = "_symblade_loaded_while_interpreted"
# A cache directory changed less than this long ago [ns] may change again within the same tick
# of the file system's clock (a few milliseconds), unseen by its stamp: its functions are looked
# up at every call meanwhile.  (An entry missed so stays missed until the directory changes
# again: the function then runs as Python, as without the cache.)
_SETTLED_NS = 100_000_000


def loaded_while_interpreted(dispatcher) -> bool:
    """An interpreted call loaded ``dispatcher`` from the cache (it then runs compiled, though
    no solve of this process has compiled or loaded it as such)."""
    return getattr(dispatcher, _LOADED_MARK, False)


def _directory_stamp(path: str):
    """The modification time [ns] of a cache directory (a file written or renamed there moves
    it), "missing" where there is none, None where it changed too recently to be trusted."""
    try:
        changed = os.stat(path).st_mtime_ns
    except OSError:
        return "missing"
    return changed if time.time_ns() - changed > _SETTLED_NS else None


def _load_cached(dispatcher, args):
    """The compiled version of ``dispatcher`` for ``args`` loaded from the cache, as Numba's
    Dispatcher.compile loads it (added to its overloads), or None where the cache has none."""
    cache = dispatcher._cache
    path = getattr(cache, "_cache_path", None)
    if path is None:
        return None
    from numba.core.compiler_lock import global_compiler_lock
    from numba.core.dispatcher import OmittedArg

    if any(isinstance(a, OmittedArg) for a in args):
        return None
    signature = tuple(dispatcher.typeof_pyval(a) for a in args)
    # (per argument types: a miss of one says nothing of another the cache may hold)
    missed = (dispatcher, signature)
    stamp = _directory_stamp(path)
    if stamp is not None and _MISSED.get(missed) == stamp:
        return None  # (nothing written there since the last miss)
    with global_compiler_lock:
        existing = dispatcher.overloads.get(signature)
        if existing is not None:
            return existing.entry_point
        loaded = cache.load_overload(signature, dispatcher.targetctx)
        if loaded is None:
            _MISSED[missed] = stamp
            return None
        dispatcher._cache_hits[signature] += 1
        if not loaded.objectmode:
            dispatcher.targetctx.insert_user_function(loaded.entry_point, loaded.fndesc,
                                                      [loaded.library])
        dispatcher.add_overload(loaded)
    setattr(dispatcher, _LOADED_MARK, True)
    return loaded.entry_point


def is_interpreted() -> bool:
    """This thread is within ``interpreted()``."""
    return bool(_INTERPRETED.get())


# The source files (resolved paths) whose functions run as Python in every thread of this
# process (run_as_python); empty: none
_PYTHON_SOURCES: set = set()


def run_as_python(sources) -> None:
    """From now on, in every thread of this process, symblade's compiled functions defined in
    the files ``sources`` (paths) run as Python (STAND_IN) instead of compiling, and so does a
    compiled function called with one of them as an argument (a kernel passed in, which it
    would otherwise compile into itself); every other function compiles or loads from the
    cache as usual.  For a process that runs a few small solves with newly generated kernels
    (a regenerated copy of the package in the test suite), where compiling those kernels
    would cost far more CPU than running them as Python once.  A function compiled before
    the call keeps its compiled version."""
    _PYTHON_SOURCES.update(str(Path(source).resolve()) for source in sources)


@lru_cache(maxsize=None)
def _resolved(py_file: str) -> str:
    return str(Path(py_file).resolve())


def _runs_as_python(dispatcher, args) -> bool:
    """``run_as_python`` names the dispatcher's file, or that of a dispatcher among ``args``."""
    from numba.core.dispatcher import Dispatcher

    return bool(_PYTHON_SOURCES) and any(
        _resolved(function.py_func.__code__.co_filename) in _PYTHON_SOURCES
        for function in (dispatcher, *args) if isinstance(function, Dispatcher))


def _interpreting_compile(original):
    """Dispatcher._compile_for_args (what a call without a matching compiled version runs;
    Numba calls what it returns) that, within ``interpreted()``, loads symblade's functions
    from the cache where it holds them, and otherwise, and for the functions of
    ``run_as_python``, returns their Python stand-in instead of compiling them."""

    def compile_for_args(self, *args, **kws):
        selected = _INTERPRETED.get()
        interpreted_call = selected is True or (selected and selected(self.py_func))
        if (interpreted_call or _runs_as_python(self, args)) and \
                is_symblade_source(self.py_func.__code__.co_filename):
            if interpreted_call and _FROM_CACHE.get() and not kws:
                loaded = _load_cached(self, args)
                if loaded is not None:
                    return loaded
            return STAND_IN[0](self.py_func)
        return original(self, *args, **kws)

    return compile_for_args


class _CompilationNote:
    """Numba compile-event listener: the note on standard error, once per process, when one of
    symblade's functions really compiles, on a terminal and in a log alike (one plain line, so
    that a log says why the first call is slow).  ``enabled``: True (the default), or False to
    keep standard error quiet."""

    def __init__(self):
        self.shown = False
        self.enabled = True
        self.said = set()

    def say(self, text: str) -> None:
        """Write ``text`` as a note on standard error, once per process (if enabled)."""
        if self.enabled and text not in self.said:
            self.said.add(text)
            print(text, file=sys.stderr, flush=True)

    def on_start(self, event):
        if self.shown or not self.enabled:
            return
        dispatcher = event.data.get("dispatcher") if isinstance(event.data, dict) else None
        code = getattr(getattr(dispatcher, "py_func", None), "__code__", None)
        if code is not None and is_symblade_source(code.co_filename):
            self.shown = True
            print(COMPILING_NOTE, file=sys.stderr, flush=True)


def _compile_listener(base):
    """A numba.core.event.Listener passing compile starts to NOTE."""

    class Listener(base):
        def on_start(self, event):
            NOTE.on_start(event)

        def on_end(self, event):
            pass

    return Listener()


def _remembered_scalar_typing(original):
    """BaseFunction.get_call_type that remembers the signature of a function called on scalar
    types only (numbers and booleans, literal constants among them: ``2 * a``, ``x ** 3``,
    ``math.sin(a)``, ``min(a, b)``; no keywords).

    Numba types every scalar operation afresh, trying each of the function's templates --
    NumPy's ufunc loop search among them for the operators -- in type inference and again in
    lowering; the generated kernels are long runs of scalar products, sums and integer powers,
    and this search was a third of their compile time.  The answer depends only on the function
    type, the typing context and the argument types (a literal's type carries its value, so
    ``x ** 2`` and ``x ** 3`` are different keys), so it is looked up once per combination;
    anything else (arrays, tuples, keywords) takes Numba's own path."""
    from numba.core import types

    scalar = (types.Number, types.Boolean)
    remembered = {}

    def get_call_type(self, context, args, kws):
        if kws or not all(isinstance(a, scalar) for a in args):
            return original(self, context, args, kws)
        key = (self, id(context), tuple(args))
        signature = remembered.get(key)
        if signature is None or signature.args not in self._impl_keys:  # (lowering needs it)
            signature = remembered[key] = original(self, context, args, kws)
        return signature

    return get_call_type


_LOCATOR = None
_INSTALLING = threading.Lock()
NOTE = _CompilationNote()


def install() -> None:
    """Put the locator first in Numba's list, guard cache loads, listen for compilations,
    remember the typing of functions on scalars, let interpreted() calls run as Python (once;
    before any of symblade's kernels is defined)."""
    global _LOCATOR
    with _INSTALLING:
        if _LOCATOR is not None:
            return
        from numba.core import caching, event
        from numba.core.dispatcher import Dispatcher
        from numba.core.types import functions

        locator = _locator_class()
        implementation = getattr(caching, "CacheImpl", None) or caching._CacheImpl
        implementation._locator_classes.insert(0, locator)
        caching.Cache.load_overload = _guarded_load(caching.Cache.load_overload)
        event.register("numba:compile", _compile_listener(event.Listener))
        functions.BaseFunction.get_call_type = _remembered_scalar_typing(
            functions.BaseFunction.get_call_type)
        Dispatcher._compile_for_args = _interpreting_compile(Dispatcher._compile_for_args)
        _LOCATOR = locator


def njit(*args, **kwargs):
    """numba.njit with symblade's cache in place (install() first): the decorator of every
    compiled function in the package."""
    install()
    import numba

    return numba.njit(*args, **kwargs)

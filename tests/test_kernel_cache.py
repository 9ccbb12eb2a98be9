"""The compiled-kernel cache: outside the package, per theory/Numba/Python build, configurable,
a fallback where it cannot be written, and a broken entry discarded and compiled again."""
import math
import os
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

import symblade
from symblade import kernel_cache
from symblade.errors import SymbladeWarning
from symblade.fem import deformation

PACKAGE = Path(symblade.__file__).resolve().parent


@pytest.fixture
def private_cache(tmp_path, monkeypatch):
    """This process's kernel cache directory moved to tmp_path for the test."""
    monkeypatch.setattr(kernel_cache, "_DIRECTORY", [tmp_path])
    return tmp_path


def test_cache_root_follows_the_environment(monkeypatch, tmp_path):
    monkeypatch.setenv("SYMBLADE_CACHE_DIR", str(tmp_path / "mine"))
    assert kernel_cache.cache_root() == tmp_path / "mine"
    monkeypatch.delenv("SYMBLADE_CACHE_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert kernel_cache.cache_root() == tmp_path / "xdg" / "symblade"
    monkeypatch.delenv("XDG_CACHE_HOME")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert kernel_cache.cache_root() == tmp_path / "home" / ".cache" / "symblade"


def test_build_key_names_theory_numba_and_python():
    import numba

    from symblade.fem.kernels import generated_directory

    key = kernel_cache.build_key()
    header = (generated_directory() / "__init__.py").read_text()
    theory = header.split('THEORY_SOURCE_HASH = "')[1][:16]
    assert key == f"theory-{theory}-numba-{numba.__version__}-py{sys.version_info[0]}" \
                  f"{sys.version_info[1]}"


def test_compiled_functions_are_cached_outside_the_package():
    cache = deformation.transport._cache
    path = Path(cache.cache_path).resolve()
    assert not path.is_relative_to(PACKAGE)
    assert path.is_relative_to(kernel_cache.cache_directory().resolve())
    assert kernel_cache.cache_directory().name == kernel_cache.build_key()


def test_other_code_keeps_numbas_own_cache(tmp_path):
    import importlib.util

    source = tmp_path / "user_module.py"
    source.write_text("from numba import njit\n\n@njit(cache=True)\ndef twice(x):\n"
                      "    return 2 * x\n")
    spec = importlib.util.spec_from_file_location("user_module", source)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert Path(module.twice._cache.cache_path) == tmp_path / "__pycache__"


def test_an_unwritable_cache_directory_falls_back_with_a_warning(monkeypatch, tmp_path):
    blocker = tmp_path / "a_file"
    blocker.write_text("not a directory")
    monkeypatch.setenv("SYMBLADE_CACHE_DIR", str(blocker / "cache"))
    monkeypatch.setattr(kernel_cache, "_DIRECTORY", [])
    with pytest.warns(SymbladeWarning, match="cannot be written"):
        directory = kernel_cache.cache_directory()
    assert directory.is_dir() and os.access(directory, os.W_OK)
    assert not directory.resolve().is_relative_to(PACKAGE)
    # a kernel compiles and runs with its cache there
    fresh = kernel_cache.njit(cache=True)(deformation.transport.py_func)
    assert np.array_equal(fresh(2.0), deformation.transport.py_func(2.0))
    assert Path(fresh._cache.cache_path).is_relative_to(directory)


def _compiled_once(private_cache):
    """A fresh dispatcher of a small kernel, compiled and saved in the private cache."""
    kernel = kernel_cache.njit(cache=True)(deformation.transport.py_func)
    kernel(1.5)
    files = sorted(Path(kernel._cache.cache_path).glob("deformation.transport-*"))
    assert {f.suffix for f in files} == {".nbi", ".nbc"}
    return files


@pytest.mark.parametrize("broken", ["truncated data", "garbage index"])
def test_a_broken_cache_entry_is_discarded_and_compiled_again(private_cache, broken):
    files = _compiled_once(private_cache)
    if broken == "truncated data":
        data = next(f for f in files if f.suffix == ".nbc")
        data.write_bytes(data.read_bytes()[:100])
    else:
        index = next(f for f in files if f.suffix == ".nbi")
        index.write_bytes(b"\x80\x04 not a pickle at all")
    reloaded = kernel_cache.njit(cache=True)(deformation.transport.py_func)
    with pytest.warns(SymbladeWarning, match="could not be read.*compiling again"):
        result = reloaded(1.5)
    assert np.array_equal(result, deformation.transport.py_func(1.5))
    # the entry written again is sound: a third dispatcher loads it without a word
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        again = kernel_cache.njit(cache=True)(deformation.transport.py_func)
        assert np.array_equal(again(1.5), result)
    assert again.stats.cache_hits and not again.stats.cache_misses


def test_the_compiling_note_is_written_only_when_compiling(private_cache, capsys, monkeypatch):
    monkeypatch.setattr(kernel_cache.NOTE, "enabled", True)  # as the command line sets it
    monkeypatch.setattr(kernel_cache.NOTE, "shown", False)
    kernel = kernel_cache.njit(cache=True)(deformation.transport.py_func)
    kernel(0.5)
    assert capsys.readouterr().err.strip() == kernel_cache.COMPILING_NOTE
    monkeypatch.setattr(kernel_cache.NOTE, "shown", False)
    loaded = kernel_cache.njit(cache=True)(deformation.transport.py_func)
    loaded(0.5)  # from the cache: no note
    assert loaded.stats.cache_hits
    assert capsys.readouterr().err == ""


def test_the_library_notes_compiling_off_a_terminal_too(private_cache, capsys, monkeypatch):
    """Standard error captured (no terminal, as a log): the library's first compile still says
    so, in one plain line (no bar, no carriage return), and only once; ``enabled = False``
    keeps it quiet."""
    monkeypatch.setattr(kernel_cache.NOTE, "shown", False)
    assert kernel_cache.NOTE.enabled is True  # the default, not only the command line's
    kernel_cache.njit(cache=True)(deformation.transport.py_func)(0.5)  # compiles
    kernel_cache.njit(cache=False)(deformation.transport.py_func)(0.5)  # again: no second note
    assert capsys.readouterr().err == kernel_cache.COMPILING_NOTE + "\n"
    monkeypatch.setattr(kernel_cache.NOTE, "shown", False)
    monkeypatch.setattr(kernel_cache.NOTE, "enabled", False)
    kernel_cache.njit(cache=False)(deformation.transport.py_func)(0.5)  # compiles, quietly
    assert capsys.readouterr().err == ""


def test_warm_up_command_runs_its_steps_and_reports_each(monkeypatch, capsys):
    """The command's wiring (its real steps compile every kernel: minutes on a cold cache)."""
    from symblade import warm_up
    from symblade.cli import main

    ran = []
    monkeypatch.setattr(warm_up, "STEPS", (("one small kernel", lambda: ran.append(
        deformation.transport(1.0))),))
    assert main(["warm-up"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0] == f"kernel cache: {kernel_cache.cache_directory()}"
    assert out[1].startswith("[1/1] one small kernel: ") and out[2].startswith("kernels compiled")
    assert len(ran) == 1


def test_remembered_scalar_typing_keeps_argument_types_apart():
    """The typing remembered per argument types (kernel_cache._remembered_scalar_typing) gives
    each combination its own signature: the same operator or function on floats and on
    integers, and on literal constants of different values, in one kernel and in a second one
    typed after it, returns what Python computes, of the same type (repr: 49 is not 49.0).
    Numba's integer powers are products (x ** 3 = x (x x)), as written here."""
    import math

    @kernel_cache.njit
    def first(x, n):
        return (x ** 2, n ** 2, x ** 3, n ** 3, 2 * x, 2 * n, 3 * x, x ** 2,
                math.sin(x), min(x, 2.0), min(n, 2), abs(-n), abs(-x), n < x, x < 2)

    @kernel_cache.njit
    def second(n, x):
        return n ** 3, x ** 3, n ** 2, 3 * n, 3 * x

    x, n = 1.1, 7
    assert repr(first(x, n)) == repr((x * x, 49, x * (x * x), 343, 2 * x, 14, 3 * x, x * x,
                                      math.sin(x), x, 2, 7, x, False, True))
    assert repr(second(n, x)) == repr((343, x * (x * x), 49, 21, 3 * x))


def test_a_plain_solve_compiles_only_the_kernels_it_uses():
    """A BModes blade solved about its straight state loads no generated module of another path
    (statics, deformed state, tip body, cutting forces) and compiles each kernel it calls for one
    type signature only: what the first solve after an install pays for (the steady strains'
    Hessian, generated/steady_strain.py, is numpy: nothing to compile)."""
    import json
    import subprocess

    script = (
        "import json, sys, warnings; warnings.simplefilter('ignore'); import symblade\n"
        "from numba.core.registry import CPUDispatcher\n"
        "case = symblade.read_bmodes(symblade.data_path('Test01_nonunif_blade.bmi'))\n"
        "symblade.solve(case.blade, case.rotor_speed_hz, n_elements=64, n_modes=18)\n"
        "kernels = {f'{m}.{name}': len(d.signatures) for m in list(sys.modules)\n"
        "           if m.startswith('symblade') for name, d in vars(sys.modules[m]).items()\n"
        "           if isinstance(d, CPUDispatcher) and d.signatures}\n"
        "print(json.dumps([sorted(m for m in sys.modules if m.startswith('symblade.generated.')),\n"
        "                  kernels]))\n")
    run = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                         cwd=PACKAGE.parent, env={**os.environ, "PYTHONPATH": str(PACKAGE.parent)},
                         timeout=600)
    assert run.returncode == 0, run.stderr
    modules, kernels = json.loads(run.stdout.splitlines()[-1])
    assert set(modules) == {f"symblade.generated.{name}" for name in
                            ("parameters", "classic", "station", "steady_strain",
                             "element_order3")}
    assert kernels and set(kernels.values()) == {1}, kernels
    assert "symblade.generated.station.element_quadrature" in kernels


def test_a_load_waits_while_another_process_writes_the_entry(private_cache, monkeypatch):
    """A missing entry another process is writing (WAIT_FOR_ENTRY) is looked up again until that
    process is done, then compiled here if it still is not there."""
    asked = []

    def writing(py_func):
        asked.append(py_func)
        return len(asked) < 4  # 'still being written' three times, then 'done'

    monkeypatch.setattr(kernel_cache, "WAIT_FOR_ENTRY", [writing])
    kernel = kernel_cache.njit(cache=True)(deformation.transport.py_func)
    assert np.array_equal(kernel(0.5), deformation.transport.py_func(0.5))
    assert asked == [deformation.transport.py_func] * 4 and kernel.stats.cache_misses


def test_a_load_reads_again_until_the_data_follows_the_index(private_cache, monkeypatch):
    """Numba writes an entry's index before its data file: a load that finds the other
    process's index without the data reads again until the data is there (not compiling the
    kernel a second time)."""
    index, data = sorted(_compiled_once(private_cache), key=lambda f: f.suffix != ".nbi")
    saved = {path: path.read_bytes() for path in (index, data)}
    index.unlink()
    data.unlink()
    asked = []

    def writing(py_func):
        asked.append(py_func)
        if len(asked) == 1:
            index.write_bytes(saved[index])
        elif len(asked) == 3:
            data.write_bytes(saved[data])
        return len(asked) < 10

    monkeypatch.setattr(kernel_cache, "WAIT_FOR_ENTRY", [writing])
    kernel = kernel_cache.njit(cache=True)(deformation.transport.py_func)
    assert np.array_equal(kernel(1.5), deformation.transport.py_func(1.5))
    assert kernel.stats.cache_hits and not kernel.stats.cache_misses
    assert len(asked) == 3


def test_the_kernels_compiled_beside_the_helper_have_the_solves_signatures():
    """compile_after_eigen_solve's tiny calls compile the signatures the solve itself uses (one
    kernel each, not a second one)."""
    from symblade.analysis import parallel_compile
    from symblade.linalg import banded

    case = symblade.read_bmodes(symblade.data_path("Test01_nonunif_blade.bmi"))
    result = symblade.solve(case.blade, case.rotor_speed_hz, n_elements=64, n_modes=18)
    assert result.method == "sparse-lanczos"
    kernels = (banded.quadratic_inertia, banded._factor_norms, banded.block_energies)
    used = [set(kernel.signatures) for kernel in kernels]
    assert all(used)
    parallel_compile.compile_after_eigen_solve()
    assert [set(kernel.signatures) for kernel in kernels] == used


def test_the_helper_starts_only_for_a_cold_cache_with_a_second_cpu(monkeypatch, tmp_path):
    from symblade.analysis import parallel_compile

    symblade.solve(symblade.princeton_blade("I"), 1.0, n_elements=4, n_modes=2)  # (compiled)
    started = []

    class Process:
        def __init__(self, command, **options):
            started.append((command, options["env"]))

        def poll(self):
            return None  # running

        def terminate(self):
            pass

        def wait(self):
            pass

    monkeypatch.setattr(parallel_compile.subprocess, "Popen", Process)
    monkeypatch.setattr(parallel_compile, "_HELPERS", [])
    monkeypatch.setattr(kernel_cache, "WAIT_FOR_ENTRY", [None])
    monkeypatch.setattr(parallel_compile, "_available_cpus", lambda: 2)
    monkeypatch.setattr(parallel_compile, "_can_fork", lambda: False)  # (a new interpreter)
    monkeypatch.delenv(parallel_compile.ENVIRONMENT_VARIABLE, raising=False)
    arguments = {"blade": symblade.princeton_blade("I"), "rotor_speed_hz": 1.0}
    assert parallel_compile.has_cache_entry(deformation.factor)  # (the suite's warm cache)
    assert not parallel_compile.start_helper(arguments) and not started
    monkeypatch.setattr(parallel_compile, "has_cache_entry", lambda dispatcher: False)
    monkeypatch.setattr(parallel_compile, "_available_cpus", lambda: 1)
    assert not parallel_compile.start_helper(arguments)
    monkeypatch.setattr(parallel_compile, "_available_cpus", lambda: 2)
    monkeypatch.setenv(parallel_compile.ENVIRONMENT_VARIABLE, "0")
    assert not parallel_compile.start_helper(arguments)
    monkeypatch.delenv(parallel_compile.ENVIRONMENT_VARIABLE)
    assert not parallel_compile.start_helper(arguments)  # this process runs them compiled
    monkeypatch.setattr(parallel_compile, "_solver_kernels_loaded", lambda deformed=False: False)
    assert parallel_compile.start_helper(arguments) and len(started) == 1
    assert not parallel_compile.start_helper(arguments) and len(started) == 1  # once only
    command, environment = started[0]
    assert command[-2] == parallel_compile.__name__
    assert environment[parallel_compile.ENVIRONMENT_VARIABLE] == "0"  # no helper of the helper
    assert Path(environment["SYMBLADE_CACHE_DIR"]) / kernel_cache.build_key() == \
        kernel_cache.cache_directory()
    import pickle

    sent = Path(command[-1])
    assert pickle.loads(sent.read_bytes()) == arguments
    sent.unlink()
    # the solver kernels are waited for while the helper runs, the station kernels never
    from symblade.fem import kernels

    station = kernels._module("station")
    assert parallel_compile._helper_compiles(deformation.factor.py_func)
    assert not parallel_compile._helper_compiles(station.density_matrices.py_func)
    assert kernel_cache.WAIT_FOR_ENTRY[0] is parallel_compile._helper_compiles


FORKED_HELPERS = """
import sys
import symblade
from symblade.analysis import parallel_compile
from symblade.fem import kernels
from symblade.linalg import banded

inertia, station = banded.quadratic_inertia, kernels._module("station")
solved = parallel_compile._forked_helper(
    {"blade": symblade.princeton_blade("I"), "rotor_speed_hz": 1.0, "n_elements": 4,
     "n_modes": 4})
failed = parallel_compile._forked_helper({"blade": symblade.princeton_blade("I"),
                                          "rotor_speed_hz": 1.0, "n_elements": -1})
assert solved.wait() == 0 and solved.poll() == 0
assert failed.wait() == 1
failed.terminate()  # (ended: nothing to stop)
assert banded.quadratic_inertia is inertia  # this process's kernels untouched
assert hasattr(station.density_matrices, "py_func")
print("done")
"""


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the helper forks on Linux only")
def test_a_forked_helper_runs_the_solve_apart_and_reports_its_end():
    """The helper forked from a process runs the solve (here on the suite's warm cache) with
    its kernels as Python in its own copy of the modules, writes nothing to that process's
    streams and ends with its exit code: 0 after the solve, 1 when the solve fails.  The fork
    is made in a fresh interpreter (one thread, as the helper requires: the suite's process
    runs background threads)."""
    import subprocess

    environment = dict(os.environ, PYTHONPATH=os.pathsep.join(
        p for p in (str(Path(symblade.__file__).resolve().parents[1]),
                    os.environ.get("PYTHONPATH")) if p))
    run = subprocess.run([sys.executable, "-c", FORKED_HELPERS], capture_output=True, text=True,
                         timeout=600, env=environment)
    assert run.returncode == 0, run.stderr
    assert run.stdout == "done\n"  # nothing of the helpers reached the streams


def test_the_helpers_quadrature_is_the_generated_one():
    """The helper runs the element quadrature as NumPy products: the same matrices as the
    compiled loops (to rounding), so that its solve takes the same path."""
    from symblade.analysis import parallel_compile
    from symblade.fem import kernels

    station = kernels._module("station")
    rng = np.random.default_rng(7)
    n_parameters = len(kernels.declarations().STATION_PARAMETERS)
    parameters = rng.uniform(0.5, 2.0, (2, 3, n_parameters))
    weights, shape_values = rng.uniform(0.1, 0.5, 3), rng.standard_normal((3, station.N_FIELDS, 9))
    n_outputs = len(kernels.declarations().OUTPUTS)
    compiled, numpy = (np.empty((2, n_outputs, 9, 9)) for _ in range(2))
    station.element_quadrature(parameters, weights, shape_values, 0.7, compiled)
    python_station = type(station)("python_station")
    vars(python_station).update({"density_matrices": station.density_matrices.py_func})
    parallel_compile._numpy_quadrature(python_station)(parameters, weights, shape_values, 0.7,
                                                        numpy)
    assert np.allclose(numpy, compiled, rtol=1e-12, atol=1e-12 * np.abs(compiled).max())
    assert np.abs(compiled).max() > 0


@pytest.mark.parametrize("module_name, batch, leading", [
    *((f"element_order{order}", "element_matrices_batch", ()) for order in (1, 2, 3)),
    ("cutting_forces", "element_cutting_forces_batch", (0.3,))])
def test_an_uncompiled_batch_loop_is_the_compiled_one(module_name, batch, leading):
    """An uncompiled call runs a generated batch loop (row e of the element parameters ->
    out[e]) as one call of its kernel on the parameters' columns (python_stand_in): the compiled
    loop's values to rounding, every entry of out written (it starts as garbage), over more
    elements than the stand-in takes at a time and with angles (the pitch, the precone) that
    differ between elements."""
    from symblade.analysis import parallel_compile
    from symblade.fem import kernels

    module = kernels._module(module_name)
    names = kernels.declarations().ELEMENT_PARAMETERS
    rng = np.random.default_rng(11)
    n_elements = parallel_compile._BATCH_CHUNK + 37
    parameters = rng.uniform(0.5, 2.0, (n_elements, len(names)))
    parameters[:, names.index("pitch")] = rng.uniform(-1.0, 1.0, n_elements)
    shape = (n_elements, 6) if leading else (n_elements, len(kernels.declarations().OUTPUTS),
                                             module.N_DOFS, module.N_DOFS)
    compiled, numpy = np.empty(shape), np.full(shape, np.nan)
    kernel = getattr(module, batch)
    kernel(*leading, parameters, compiled)
    stand_in = parallel_compile.python_stand_in(kernel.py_func)
    assert stand_in is not kernel.py_func
    stand_in(*leading, parameters, numpy)
    scale = np.abs(compiled).reshape(n_elements, -1).max(axis=1)
    assert np.all(scale > 0)
    error = np.abs(numpy - compiled).reshape(n_elements, -1).max(axis=1)
    assert np.all(error <= 1e-13 * scale), error.max()


def _branching_kernel(a, b, out):
    out[:] = 0.0
    out[0] = math.cos(a) * b
    if a > 0.5:  # (a branch on a value: no array runs through it)
        out[1] = b


def _branching_loop(parameters, out):
    for e in range(parameters.shape[0]):
        _branching_kernel(parameters[e, 0], parameters[e, 1], out[e])


def test_a_batch_loop_whose_kernel_branches_runs_as_its_loop():
    """A kernel that does not run on arrays (a branch on a value) runs in its loop as Python:
    the same values as the loop itself."""
    from types import SimpleNamespace

    from symblade.analysis import parallel_compile

    module = SimpleNamespace(loop=SimpleNamespace(py_func=_branching_loop),
                             kernel=SimpleNamespace(py_func=_branching_kernel))
    parameters = np.random.default_rng(2).uniform(0.0, 1.0, (parallel_compile._BATCH_CHUNK + 3, 2))
    expected, found = np.empty((parameters.shape[0], 2)), np.full((parameters.shape[0], 2), np.nan)
    _branching_loop(parameters, expected)
    parallel_compile._numpy_batch(module, "loop", "kernel")(parameters, found)
    assert np.array_equal(found, expected) and np.any(expected[:, 1] > 0)


def test_the_uncompiled_statics_products_are_the_compiled_ones():
    """An uncompiled deformed solve runs the generated statics' field-matrix products and the
    deformed inertia's element matrices as NumPy products (python_stand_in): the same values as
    the compiled kernels (to rounding), so that its Newton path and modes are the compiled
    ones."""
    from symblade.analysis import parallel_compile
    from symblade.fem import deformed, kernels
    from symblade.fem import statics as fem_statics

    statics, inertia = kernels.statics_module(), kernels.deformed_inertia_module()
    rng = np.random.default_rng(5)
    h = rng.standard_normal((12, 12))
    h += h.T
    rows = np.empty((18, 12))
    for name, arguments, shape in (("_field_rows", (1, 0.7, h), (18, 12)),
                                   ("_field_rows", (0, 0.7, h[:6].T), (18, 6)),  # a transposed view
                                   ("_add_field_form", (1, 0.7, 0.35, h, rows), (18, 18))):
        kernel = getattr(statics, name)
        compiled, numpy = np.ones(shape), np.ones(shape)
        kernel(*arguments, compiled)
        stand_in = parallel_compile.python_stand_in(kernel.py_func)
        assert stand_in is not kernel.py_func
        stand_in(*arguments, numpy)
        assert np.allclose(numpy, compiled, rtol=0, atol=1e-14 * np.abs(compiled).max())
        assert np.abs(compiled - 1.0).max() > 1.0
    model = fem_statics.build_model(symblade.princeton_blade("IV"), 3)
    nodes = model.reference_nodes()
    nodes[1:] += 0.1 * rng.standard_normal(nodes[1:].shape)
    table = deformed.inertia_table(model)
    compiled, numpy = (np.empty((3, 18, 18)) for _ in range(2))
    compiled_g, numpy_g = (np.empty((3, 18, 18)) for _ in range(2))
    inertia.element_inertia(nodes, model.lengths, table, compiled, compiled_g)
    stand_in = parallel_compile.python_stand_in(inertia.element_inertia.py_func)
    assert stand_in is not inertia.element_inertia.py_func
    stand_in(nodes, model.lengths, table, numpy, numpy_g)
    for got, want in ((numpy, compiled), (numpy_g, compiled_g)):
        assert np.allclose(got, want, rtol=0, atol=1e-14 * np.abs(want).max())
        assert np.abs(want).max() > 0


def test_the_helper_runs_a_solve_with_python_station_kernels(tmp_path):
    """The helper process itself (warm cache: it compiles nothing here): it reads its arguments,
    deletes their file and runs the solve with the generated kernels as Python."""
    import pickle
    import subprocess

    arguments = tmp_path / "arguments.pickle"
    case = symblade.read_bmodes(symblade.data_path("Test01_nonunif_blade.bmi"))
    arguments.write_bytes(pickle.dumps({"blade": case.blade, "rotor_speed_hz": 1.0,
                                        "n_elements": 8, "n_modes": 4}))
    run = subprocess.run([sys.executable, "-m", "symblade.analysis.parallel_compile",
                          str(arguments)], capture_output=True, text=True, cwd=PACKAGE.parent,
                         env={**os.environ, "PYTHONPATH": str(PACKAGE.parent)}, timeout=600)
    assert run.returncode == 0, run.stderr
    assert not arguments.exists()



def test_run_as_python_runs_the_named_files_functions_as_python_in_every_thread(
        monkeypatch, tmp_path):
    """run_as_python: a compiled function of a named file runs as its Python function, never
    compiled, on any thread, and so does one called with such a function as an argument
    (which would compile it into itself); a function of another file compiles as usual."""
    from concurrent.futures import ThreadPoolExecutor

    import numba

    kernel_cache.install()
    monkeypatch.setattr(kernel_cache, "is_symblade_source", lambda path: True)
    monkeypatch.setattr(kernel_cache, "_PYTHON_SOURCES", set())
    source = tmp_path / "rewritten.py"
    source.write_text("def twice(x):\n    return 2.0 * x\n")
    namespace = {}
    exec(compile(source.read_text(), str(source), "exec"), namespace)
    twice = numba.njit(namespace["twice"])

    @numba.njit
    def plus_one_of(kernel, x):
        return kernel(x) + 1.0

    @numba.njit
    def thrice(x):
        return 3.0 * x

    kernel_cache.run_as_python([source])
    with ThreadPoolExecutor(1) as pool:
        assert pool.submit(twice, 2.0).result() == 4.0
    assert twice(1.0) == 2.0 and plus_one_of(twice, 1.0) == 3.0
    assert not twice.signatures and not plus_one_of.signatures
    assert thrice(1.0) == 3.0 and thrice.signatures


def test_a_kernels_python_twin_runs_uncompiled_with_the_compiled_sums():
    """A hand-written kernel written for the compiler (loops over the modes' columns) runs as its
    python_twin when uncompiled, in either stand-in (the kernel cache's own and the first
    solve's): the kinds' strain energies of the modes about a steady state, the same sums to
    rounding."""
    from symblade.analysis import deformed_modes, parallel_compile

    blade = symblade.princeton_blade("IV")
    result = symblade.solve(blade, 6.0, 8, 6, equilibrium="deformed")
    model = deformed_modes.modal_model(blade, 8)
    nodes = deformed_modes.equilibrium_nodes(result.equilibrium)
    jacobians, weights = deformed_modes._strain_jacobians(model.statics, nodes)
    arguments = (jacobians, np.ascontiguousarray(weights), model.kind_parts,
                 np.ascontiguousarray(result.vectors.real),
                 np.ascontiguousarray(result.vectors.imag))
    kernel = deformed_modes._kind_energies
    twin = kernel_cache.own_stand_in(kernel.py_func)
    assert twin is not kernel.py_func and parallel_compile.python_stand_in(kernel.py_func) is twin
    compiled, numpy = np.full((6, 4), np.nan), np.full((6, 4), np.nan)
    kernel(*arguments, compiled)
    twin(*arguments, numpy)
    assert np.all(compiled >= 0.0) and np.all(compiled.sum(axis=1) > 0.0)
    assert np.allclose(numpy, compiled, rtol=0, atol=1e-10 * np.abs(compiled).max())


def test_lapacks_band_routines_without_the_gil_are_scipys():
    """symblade.linalg.band_lapack: dgbtrf and dpbsv called from compiled code give SciPy's
    wrappers' factors and solutions bit for bit, and so do their Python twins (what an
    uncompiled call runs)."""
    from scipy.linalg import lapack

    from symblade.linalg import band_lapack

    rng = np.random.default_rng(11)
    n, lower, upper = 40, 3, 2
    band = np.asfortranarray(rng.standard_normal((2 * lower + upper + 1, n)))
    band[lower + upper] += 10.0
    factor, pivots, info = lapack.dgbtrf(band.copy(order="F"), lower, upper)
    for function in (band_lapack.band_lu_factor, band_lapack.band_lu_factor.py_func):
        mine = band.copy(order="F")
        found, found_info = function(mine, lower, upper)
        assert found_info == info == 0
        assert np.array_equal(mine, factor) and np.array_equal(found, pivots)
    kd = 4
    rows = rng.standard_normal((kd + 1, n))
    rows[kd] = np.abs(rows[kd]) + 3 * kd
    right = rng.standard_normal(n)
    _, solution, info = lapack.dpbsv(rows, right)
    for function in (band_lapack.band_cholesky_solve, band_lapack.band_cholesky_solve.py_func):
        kept = rows.copy(), right.copy()
        found, found_info = function(rows, right)
        assert found_info == info == 0 and np.array_equal(found, solution)
        assert np.array_equal(rows, kept[0]) and np.array_equal(right, kept[1])
    rows[kd, 7] = -1.0  # not positive definite
    assert band_lapack.band_cholesky_solve(rows, right)[1] > 0

"""A theory change is one edit plus `symblade generate`: performed on a copy of the package, as
docs/extending.md tells a user to do it (its examples taken from the document as written), and
checked against independent answers."""
import difflib
import json
import math
import re
import shutil
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

import sympy as sp
from scipy.optimize import brentq

import coupling_oracle
import symblade
from symblade.fem import kernels
from symblade.theory import beam_energies
from symblade.theory import kinematics as kin

ROOT = Path(__file__).resolve().parents[1]
# tests/conftest.py's PRECOMPILED: the file that exists once PRECOMPILE has ended
PRECOMPILED = "SYMBLADE_TESTS_PRECOMPILED"


class Copy:
    """A copy of the package (theory, generated kernels) run in fresh interpreters."""

    def __init__(self, path: Path, environment: dict):
        self.path, self.environment = path, environment
        shutil.copytree(ROOT / "symblade", path / "symblade")
        shutil.copytree(ROOT / "generated", path / "generated")
        shutil.copy2(ROOT / "pyproject.toml", path / "pyproject.toml")

    def edit(self, relative: str, old: str, new: str) -> None:
        path = self.path / "symblade" / relative
        text = path.read_text()
        assert text.count(old) == 1, f"{relative}: {old!r} not found once"
        path.write_text(text.replace(old, new))

    def run(self, *arguments, code: str | None = None) -> subprocess.CompletedProcess:
        command = [sys.executable, "-c", code] if code else [sys.executable, "-m", *arguments]
        env = dict(self.environment, PYTHONPATH=str(self.path))
        return subprocess.run(command, cwd=self.path, env=env, capture_output=True, text=True,
                              timeout=1800)  # (a hang guard: a loaded machine compiles slowly)

    def generate(self, *options: str) -> set:
        """The documented command (it also writes the copy's docs/theory*.md, unless
        ``--no-docs``: where no test reads them); the names of the files it wrote.  Then the
        copy's kernel cache is seeded (seed_kernel_cache)."""
        done = self.run("symblade", "generate", *options)
        assert done.returncode == 0, done.stderr[-3000:]
        self.seed_kernel_cache()
        return {Path(line.split()[1]).name for line in done.stdout.splitlines()
                if line.startswith("wrote ")}

    def kernel_cache_directory(self, root: Path) -> Path:
        """symblade.kernel_cache.cache_directory() of the copy of symblade at ``root``, in this
        copy's environment (a fresh interpreter: the key holds that copy's theory hash)."""
        done = subprocess.run(
            [sys.executable, "-c",
             "from symblade import kernel_cache; print(kernel_cache.cache_directory())"],
            cwd=root, env=dict(self.environment, PYTHONPATH=str(root)), capture_output=True,
            text=True, timeout=300)
        assert done.returncode == 0, done.stderr[-3000:]
        return Path(done.stdout.strip().splitlines()[-1])

    def seed_kernel_cache(self) -> int:
        """Copy this package's compiled kernels of every source file the copy holds byte for
        byte into the copy's kernel cache, so that its interpreters load every kernel but those
        of the files the theory change rewrote (which they run as Python: PRELUDE); the number
        of cache files copied.

        Numba stamps a file's entries with the SHA-256 of its source and keeps them in a
        sub-directory named for the source directory's path, so an entry copied into the
        copy's sub-directory of the same file is loaded there, and one of a changed file is
        refused by its stamp (compiled afresh).  This is sound because every compiled function
        depends only on its own file: the generated modules import only math, numpy and numba,
        the hand-written kernels call no generated kernel (one passed as an argument is typed
        by its dispatcher, never found in another interpreter's cache) and read only literal
        constants of hand-written modules (statics.HALF_BAND, assembly.NODE_DOFS, ...), which a
        theory change leaves as they are."""
        from numba.core.caching import _CacheLocator

        compiled = self.environment.get(PRECOMPILED)
        waited = 0
        while compiled and not Path(compiled).exists() and waited < 1800:
            time.sleep(1)  # this process's cache is still being filled by PRECOMPILE
            waited += 1
        source_cache, target_cache = (self.kernel_cache_directory(root)
                                      for root in (ROOT, self.path))
        copied = 0
        for package in ("symblade", "generated"):
            for source in sorted((ROOT / package).rglob("*.py")):
                target = self.path / source.relative_to(ROOT)
                if not target.exists() or target.read_bytes() != source.read_bytes():
                    continue
                entries = source_cache / _CacheLocator.get_suitable_cache_subpath(str(source))
                into = target_cache / _CacheLocator.get_suitable_cache_subpath(str(target))
                # the data files before the indexes that name them
                for pattern in (f"{source.stem}.*.nbc", f"{source.stem}.*.nbi"):
                    for entry in sorted(entries.glob(pattern)):
                        into.mkdir(parents=True, exist_ok=True)
                        shutil.copy2(entry, into / entry.name)
                        copied += 1
        return copied

    def rewritten(self) -> list:
        """The copy's generated modules that the theory change rewrote or added (those whose
        compiled kernels seed_kernel_cache cannot copy)."""
        return [str(path.resolve()) for path in sorted((self.path / "generated").glob("*.py"))
                if not (ROOT / "generated" / path.name).exists()
                or (ROOT / "generated" / path.name).read_bytes() != path.read_bytes()]

    def results(self, *scripts: str) -> list:
        """What each script prints last (a JSON line), all run in one fresh interpreter (one
        start and one load of the compiled kernels for all of them), where the kernels of the
        modules the theory change rewrote run as Python (PRELUDE)."""
        end = f"\nprint({SCRIPT_END!r})\n"
        prelude = PRELUDE.format(root=str(self.path), rewritten=self.rewritten())
        done = self.run(code=prelude + end.join(scripts) + end)
        assert done.returncode == 0, done.stderr[-3000:]
        outputs = done.stdout.split(SCRIPT_END + "\n")[:len(scripts)]
        return [json.loads(output.strip().splitlines()[-1]) for output in outputs]


SCRIPT_END = "-- end of script --"


# The kernels of the rewritten modules run as Python in every thread of the copy's interpreter
# (symblade.kernel_cache.run_as_python; the element quadrature as NumPy products, as in a
# first solve run uncompiled), every other kernel loaded from the seeded cache: compiling the
# rewritten ones was most of a copy's CPU, several times what the scripts' solves cost as
# Python (docs/performance.md, "Test suite").
PRELUDE = """
import json, math, warnings
import numpy as np
import symblade
assert symblade.__file__.startswith({root!r}), symblade.__file__
from symblade import kernel_cache
from symblade.analysis import parallel_compile
import os, sys
REWRITTEN = set({rewritten!r})
kernel_cache.STAND_IN[0] = parallel_compile.python_stand_in
kernel_cache.run_as_python(REWRITTEN)
kernel_cache.install()  # (its hook first: the recording below wraps it)
from numba.core.dispatcher import Dispatcher
CALLED = {{}}  # a rewritten kernel run as Python -> the Numba types of its first call's arguments
_run_as_python = Dispatcher._compile_for_args

def _recording(self, *args, **kws):
    if self not in CALLED and os.path.realpath(self.py_func.__code__.co_filename) in REWRITTEN:
        CALLED[self] = tuple(self.typeof_pyval(a) for a in args)
    return _run_as_python(self, *args, **kws)

Dispatcher._compile_for_args = _recording
"""

# Whether the rewritten kernels the scripts before it called (CALLED) would compile for the
# argument types they were called with, short of compiling them: Numba's type inference of
# each (the part of a compile that checks what the printer wrote: every name, function and
# operation supported for those types; docs/performance.md, "Test suite"), {"typed": {kernel:
# return type}, "errors": {kernel: error}}.  A kernel that calls another kernel (a loop) is not
# typed itself, which would compile the kernel it calls.  Run as Python, a batch loop (row e of
# the parameters -> out[e]) calls its kernel once on the parameters' columns
# (symblade.analysis.parallel_compile.BATCH_LOOPS): that kernel is typed for the arguments the
# compiled loop passes it (the loop's leading arguments, a float of each parameter, out[e]).
TYPE_INFERENCE = """
from numba.core import compiler, typed_passes
from numba.core.registry import cpu_target
cpu_target.target_context.refresh()
out = {"typed": {}, "errors": {}}
for loop, loop_types in list(CALLED.items()):
    kernel_name = parallel_compile.BATCH_LOOPS.get(loop.py_func.__name__)
    if kernel_name is not None:
        *leading, parameters, rows_out = loop_types
        kernel = getattr(sys.modules[loop.py_func.__module__], kernel_name)
        count = kernel.py_func.__code__.co_argcount - len(leading) - 1
        CALLED.setdefault(kernel, (*leading, *[parameters.dtype] * count,
                                   rows_out.copy(ndim=rows_out.ndim - 1)))
for kernel, argument_types in CALLED.items():
    module = sys.modules[kernel.py_func.__module__]
    if any(isinstance(getattr(module, name, None), Dispatcher)
           for name in kernel.py_func.__code__.co_names):
        continue
    name = module.__name__.rsplit(".", 1)[-1] + "." + kernel.py_func.__name__
    try:
        typed = typed_passes.type_inference_stage(
            cpu_target.typing_context, cpu_target.target_context,
            compiler.run_frontend(kernel.py_func), argument_types, None)
        out["typed"][name] = str(typed.return_type)
    except Exception as error:
        out["errors"][name] = type(error).__name__ + ": " + str(error)
print(json.dumps(out))
"""

EXISTING_BLADES = """
from importlib import resources
data = resources.files("symblade").joinpath("data", "blades")
bmodes = symblade.read_bmodes(str(data / "Test01_nonunif_blade.bmi"))
blades = {"IV": (symblade.princeton_blade("IV"), 6.0),
          "bmodes": (bmodes.blade, bmodes.rotor_speed_hz)}
results = {name: symblade.solve(blade, speed, 32, 12) for name, (blade, speed) in blades.items()}
print(json.dumps({name: {"frequencies": [float(f).hex() for f in result.frequencies_hz],
                         "method": result.method, "damped": result.damped}
                  for name, result in results.items()}))
"""

FOUNDATION = """
section = dict(mass_per_length=20.0, EA=1e9, EI_flap=2e5, EI_lag=4e6, GJ=1e5,
               mass_inertia_flap=0.0, mass_inertia_lag=0.01)

def flap(result):
    return [float(f) for f, label in zip(result.frequencies_hz, result.labels) if "Flap" in label]

nested = symblade.SolverOptions(nested_above=256, nested_coarse=64)
out = {}
for k in (0.0, 3e4):
    blade = symblade.Blade(length=6.0, section=symblade.Section(**section, foundation_stiffness=k))
    result = symblade.solve(blade, 0.0, 64, 14)
    out[str(k)] = [(float(f), label) for f, label in zip(result.frequencies_hz, result.labels)]
    out["method"] = result.method
    fine = symblade.solve(blade, 0.0, 256, 14, options=nested)
    out["nested " + str(k)], out["nested method"] = flap(fine), fine.method
    # (16 elements: the shift is exact on any mesh, and the shear-flexible element's massless
    # rotations take it to the general dense solver, 60 s of CPU on 64 elements)
    shear = symblade.Section(**section, foundation_stiffness=k, GA_flap=2e7, GA_lag=2e7)
    out["shear " + str(k)] = flap(symblade.solve(symblade.Blade(length=6.0, section=shear),
                                                 0.0, 16, 14))
    for n in (16, 32):
        deformed = symblade.solve(blade, 0.0, n, 10, equilibrium="deformed")
        out[f"deformed {n} {k}"], out["deformed kind"] = flap(deformed), deformed.equilibrium_kind
    for n in (8, 16):
        tip = symblade.static_equilibrium(blade, 0.0, n, tip_force=(0.0, 0.0, 1.0)).tip_position
        out[f"tip {n} {k}"] = float(tip[2])
import symblade.mbs
founded = dict(section, foundation_stiffness=3e4)
paths = {"multibody": lambda s: symblade.mbs.solve(
             symblade.Blade(length=6.0, section=symblade.Section(**s)), 0.0, 8, 4),
         "matrix": lambda s: symblade.Section(**dict(s, mass_inertia_flap=0.05), GA_flap=2e7,
                                              GA_lag=2e7).to_matrix_section()}
for path, call in paths.items():
    call(section)  # at its default the constant is no obstacle
    try:
        call(founded)
        out["refused " + path] = None
    except symblade.InputError as error:
        out["refused " + path] = str(error)
print(json.dumps(out))
"""

COUPLING = """
section = dict(mass_per_length=20.0, EA=1e9, EI_flap=2e5, EI_lag=4e6, GJ=1e5,
               mass_inertia_flap=0.05, mass_inertia_lag=0.2)
out = {}
for coupling in (0.0, 7e4):
    blade = symblade.Blade(length=6.0, section=symblade.Section(**section,
                                                                bending_torsion_coupling=coupling))
    runs = [("undeformed", n) for n in (16, 64, 4096)] + [("deformed", n) for n in (16, 32, 64)]
    for kind, n in runs:
        result = symblade.solve(blade, 0.0, n, 8, equilibrium=kind)
        out[f"{kind} {n} {coupling}"] = [(float(f), label) for f, label in
                                         zip(result.frequencies_hz, result.labels)]
    shear = symblade.Blade(length=6.0, section=symblade.Section(
        **section, bending_torsion_coupling=coupling, GA_flap=1e11, GA_lag=1e11))
    result = symblade.solve(shear, 0.0, 64, 8)
    out[f"shear 64 {coupling}"] = [(float(f), label) for f, label in
                                   zip(result.frequencies_hz, result.labels)]
    static = symblade.static_equilibrium(blade, 0.0, 16, tip_moment=(1.0, 0.0, 0.0))
    out[f"static 16 {coupling}"] = {"twist": float(static.rotation_matrices()[-1][2, 1]),
                                    "flap": float(static.displacements[-1][2])}
print(json.dumps(out))
"""

# C = alpha M as a matrix of the theory (docs/extending.md, "Add a matrix"): its coefficient
# mass_damping zero and not, on the sparse path, 4096 elements, rotating without Coriolis, and
# the paths that do not carry it
DAMPING = """
section = dict(mass_per_length=20.0, EA=1e9, EI_flap=2e5, EI_lag=4e6, GJ=1e5,
               mass_inertia_flap=0.05, mass_inertia_lag=0.2)
alpha = 0.8

def blade(value):
    return symblade.Blade(length=6.0, section=symblade.Section(**section, mass_damping=value))

def record(result):
    values = result.eigenvalues
    return {"method": result.method, "frequencies": [float(f).hex() for f in result.frequencies_hz],
            "natural": [float(f) for f in result.natural_frequencies_hz],
            "ratios": [float(z) for z in result.damping_ratios],
            "eigenvalues": None if values is None else [[float(v.real), float(v.imag)]
                                                        for v in values]}

out = {}
for value in (0.0, alpha):
    for name, speed, n, coriolis in (("rest 64", 0.0, 64, True), ("rest 4096", 0.0, 4096, True),
                                     ("rotating 64", 2.0, 64, False),
                                     ("coriolis 64", 2.0, 64, True)):
        out[f"{name} {value}"] = record(symblade.solve(blade(value), speed, n, 8,
                                                       coriolis=coriolis))
    out[f"tip {value}"] = float(symblade.static_equilibrium(blade(value), 2.0, 8,
                                                            tip_force=(0, 0, 1.0)).tip_position[2])
out["deformed 0.0"] = record(symblade.solve(blade(0.0), 2.0, 16, 6, equilibrium="deformed"))
import dataclasses
import symblade.mbs
paths = {"deformed": lambda b: symblade.solve(b, 2.0, 16, 6, equilibrium="deformed"),
         "multibody": lambda b: symblade.mbs.solve(b, 0.0, 8, 4),
         "matrix": lambda b: dataclasses.replace(b.section, GA_flap=2e7,
                                                 GA_lag=2e7).to_matrix_section()}
for path, call in paths.items():
    try:
        call(blade(alpha))
        out["refused " + path] = None
    except symblade.InputError as error:
        out["refused " + path] = str(error)
print(json.dumps(out))
"""


ADDED_MASS = """
section = dict(mass_per_length=20.0, EA=1e9, EI_flap=2e5, EI_lag=4e6, GJ=1e5,
               mass_inertia_flap=0.0, mass_inertia_lag=0.01)
out = {}
for added in (0.0, 5.0):
    blade = symblade.Blade(length=6.0, section=symblade.Section(**section, added_flap_mass=added))
    for kind, n in (("undeformed", 64), ("deformed", 16)):
        result = symblade.solve(blade, 0.0, n, 10, equilibrium=kind)
        out[f"{kind} {added}"] = [(float(f), label)
                                  for f, label in zip(result.frequencies_hz, result.labels)]
print(json.dumps(out))
"""


def extending_example(heading: str) -> str:
    """The first Python block under a heading of docs/extending.md, as the reader sees it."""
    text = (ROOT / "docs" / "extending.md").read_text()
    section = text[text.index(f"## {heading}\n"):]
    return textwrap.dedent(re.search(r"```python\n(.*?)```", section, re.S).group(1))


def write_energy_example(copy: "Copy", example: str) -> None:
    """Step 1 of "Add an energy term": the example replaces the return line of
    theory/beam_energies.py's strain energy that it extends."""
    path = copy.path / "symblade" / "theory" / "beam_energies.py"
    first = example.splitlines()[0].strip().replace("return (", "return ", 1).rstrip()
    lines = path.read_text().splitlines(keepends=True)
    found = [i for i, line in enumerate(lines) if line.strip() == first]
    assert len(found) == 1, f"beam_energies.py has no line {first!r}"
    indent = lines[found[0]][:len(lines[found[0]]) - len(lines[found[0]].lstrip())]
    lines[found[0]] = textwrap.indent(example, indent)
    path.write_text("".join(lines))


def write_kinetic_example(copy: "Copy", example: str) -> None:
    """Step 1 of "Add a kinetic energy term": the example replaces the return statement of
    theory/beam_energies.py's kinetic energy, which is the example without its added line."""
    lines = example.rstrip("\n").splitlines()
    added = [i for i, line in enumerate(lines) if "added_flap_mass" in line]
    assert added == [len(lines) - 1], example
    statement = lines[:-1]
    statement[-1] += ")"
    copy.edit("theory/beam_energies.py", textwrap.indent("\n".join(statement) + "\n", "    "),
              textwrap.indent("\n".join(lines) + "\n", "    "))


def write_matrix_example(copy: "Copy", example: str) -> None:
    """"Add a matrix": the example joins theory/equation.py's MATRICES after the rotary
    inertia's term."""
    anchor = '               _mass(energies.kinetic_energy_rotary), switch="rotary_inertia"),\n'
    copy.edit("theory/equation.py", anchor, anchor + textwrap.indent(example, "    "))


def foundation_chain(path: Path, environment: dict) -> tuple:
    """A Winkler foundation 1/2 k_f w^2 in the strain energy: first written as docs/extending.md's
    example but with an undeclared sp.Symbol (what the copy then says: on import, to
    `generate --check` and to `generate`); then docs/extending.md's two steps exactly as written
    (the energy term, the declaration), `symblade generate`, and the same constant declared last
    instead, with a bending-torsion coupling in the strains, docs/extending.md's added mass in
    the kinetic energy and its mass-proportional damping matrix ("Add a matrix"), all in one
    regeneration."""
    copy = Copy(path, environment)
    example = extending_example("Add an energy term")
    assert 'parameters.symbol("foundation_stiffness")' in example
    write_energy_example(copy, example.replace('parameters.symbol("foundation_stiffness")',
                                               'sp.Symbol("foundation_stiffness")'))
    undeclared = {"import": copy.run(code="import symblade"),
                  "check": copy.run("symblade", "generate", "--check"),
                  "generate": copy.run("symblade", "generate")}
    # the plain symbol back to the example's: energies.py now holds it exactly as written
    copy.edit("theory/beam_energies.py", 'sp.Symbol("foundation_stiffness")',
              'parameters.symbol("foundation_stiffness")')
    declaration = textwrap.indent(extending_example("Add a section constant"), "    ")
    anchor = '    Constant("mass_inertia_flap",'
    copy.edit("theory/parameters.py", anchor, declaration + anchor)
    written = copy.generate()
    check = copy.run("symblade", "generate", "--check")
    theory = (copy.path / "docs" / "theory.md").read_text()
    before = (ROOT / "generated" / "element_order3.py").read_text().splitlines()
    after = (copy.path / "generated" / "element_order3.py").read_text().splitlines()
    changed = [line for line in difflib.unified_diff(before, after, lineterm="", n=0)
               if line[:1] in "+-" and line[:3] not in ("+++", "---")]
    existing, foundation, typed = copy.results(EXISTING_BLADES, FOUNDATION, TYPE_INFERENCE)
    first = {"existing": existing, "foundation": foundation, "changed_lines": changed,
             "written": written, "check": check, "theory": theory, "typed": typed}
    # the same constant declared last instead (and the order-3 kernels only, to save time),
    # with a bending-torsion coupling K kappa_x kappa_eta added, written in the strains
    copy.edit("theory/interpolation.py", "ORDERS = (1, 2, 3)", "ORDERS = (3,)")
    copy.edit("theory/parameters.py", declaration, "")
    copy.edit("theory/parameters.py", "# Constants of the blade rather than of a section.",
              "SECTION = (*SECTION, Constant('foundation_stiffness', ('foundation_stiffness',), "
              "'N/m^2', 'nonnegative',\n             'Winkler foundation', (0.0,)),\n"
              "           Constant('bending_torsion_coupling', ('bending_torsion_coupling',), "
              "'N m^2', 'real',\n             'twist-flap curvature coupling', (0.0,)),\n"
              "           Constant('added_flap_mass', ('added_flap_mass',), 'kg/m', "
              "'nonnegative',\n             'added mass on the flap motion', (0.0,)),\n"
              "           Constant('mass_damping', ('mass_damping',), '1/s', 'nonnegative',\n"
              "             'mass-proportional damping coefficient', (0.0,)))\n\n"
              "# Constants of the blade rather than of a section.")
    copy.edit("theory/beam_energies.py", "beam.displacement[2]**2 / 2)",
              "beam.displacement[2]**2 / 2\n"
              "            + parameters.symbol('bending_torsion_coupling') * strains[3] * strains[4])")
    write_kinetic_example(copy, extending_example("Add a kinetic energy term"))
    write_matrix_example(copy, extending_example("Add a matrix"))
    copy.generate("--no-docs")
    existing, coupling, added_mass, damping = copy.results(EXISTING_BLADES, COUPLING, ADDED_MASS,
                                                           DAMPING)
    last = {"existing": existing, "coupling": coupling, "added mass": added_mass,
            "damping": damping}
    return undeclared, first, last


def rayleigh_free_chain(path: Path, environment: dict) -> dict:
    """The bending slopes' rotations carry no inertia (Euler-Bernoulli), and axial and twist
    fields of degree 4 besides 1 to 3 (docs/extending.md's "Change the interpolation" as
    written)."""
    copy = Copy(path, environment)
    copy.edit("theory/interpolation.py", "ORDERS = (1, 2, 3)", "ORDERS = (1, 2, 3, 4)")
    copy.edit("theory/equation.py",
              '    MatrixTerm("Mr", "mass", 0, 1.0, "rotary inertia of the bending rotations",\n'
              '               _mass(energies.kinetic_energy_rotary), switch="rotary_inertia"),\n',
              "")
    written = copy.generate("--no-docs")
    euler_bernoulli, convergence = copy.results(EULER_BERNOULLI, CONVERGENCE)
    return {"written": written, "euler_bernoulli": euler_bernoulli, "convergence": convergence}


# the two copies' chains of fresh interpreters (SymPy deriving, Numba compiling) run beside the
# other tests (tests/conftest.py)
BACKGROUND = {"foundation_copy": foundation_chain, "rayleigh_free_copy": rayleigh_free_chain}


@pytest.fixture(scope="module")
def foundation_results(background):
    return background["foundation_copy"].result()[1:]


def test_an_undeclared_constant_is_refused_and_an_edited_theory_warns(background):
    undeclared = background["foundation_copy"].result()[0]
    warned = undeclared["import"]
    assert "symblade generate" in warned.stderr and "SymbladeWarning" in warned.stderr
    stale = undeclared["check"]
    assert stale.returncode == 1 and "beam_energies.py" in stale.stdout  # why: its input changed
    done = undeclared["generate"]
    assert done.returncode == 2
    assert "foundation_stiffness" in done.stderr and "not declared" in done.stderr


def test_the_documented_example_generates_and_checks(foundation_results):
    """`symblade generate` writes the kernels and the theory documents, the foundation term
    printed in the flap energy under its declaration; only what the change touches is derived
    again (the linear element and the statics, and the deformed modes' inertia, whose declared
    kinetic energy may take a new declaration; not the tip bodies); `generate --check` then
    passes."""
    first = foundation_results[0]
    written = first["written"]
    assert {"element_order3.py", "statics.py", "theory.md"} <= written, written
    for untouched in ("deformed_tip.py", "tip_body.py", "root.py"):
        assert untouched not in written, written
    assert first["check"].returncode == 0, first["check"].stdout
    flap = first["theory"].split("**flap**")[1].split("**")[0]
    assert "Winkler foundation under the flap displacement" in flap


def test_the_documented_example_s_rewritten_kernels_pass_numba_s_type_inference(
        foundation_results):
    """The copies' scripts run the kernels a theory change rewrote as Python (PRELUDE), where a
    user's solve compiles them: every rewritten kernel the documented example's solves called
    passes Numba's type inference for the argument types of those calls (TYPE_INFERENCE),
    among them the element kernel and the statics' potential the foundation rewrote."""
    typed = foundation_results[0]["typed"]
    assert not typed["errors"], typed["errors"]
    assert {"element_order3.element_matrices", "statics.point_potential"} <= set(typed["typed"]), \
        typed


def test_the_foundation_shifts_every_flap_mode_by_k_over_m_on_the_default_path(foundation_results):
    results = foundation_results[0]["foundation"]
    assert results["method"].startswith("sparse")
    bare, founded = results["0.0"], results["30000.0"]
    flap_bare = [f for f, label in bare if "Flap" in label]
    flap_founded = [f for f, label in founded if "Flap" in label]
    assert len(flap_bare) >= 5
    for f0, f in zip(flap_bare, flap_founded):
        shift = (2 * math.pi) ** 2 * (f**2 - f0**2)
        assert shift == pytest.approx(3e4 / 20.0, rel=1e-8)


def _shifts(bare, founded):
    """omega^2 - omega_0^2 [rad^2/s^2] of the flap modes, from frequencies in Hz."""
    assert len(bare) >= 3 and len(founded) == len(bare)
    return np.array([(2 * math.pi) ** 2 * (f**2 - f0**2) for f0, f in zip(bare, founded)])


def test_the_foundation_shifts_every_flap_mode_by_k_over_m_on_the_nested_and_shear_paths(
        foundation_results):
    """A foundation under the flap displacement of a uniform beam whose flap motion carries no
    rotary inertia adds k_f w^2 / 2 to a mass m w^2 / 2 of the same shape: every flap mode's
    omega^2 rises by exactly k_f / m, whatever the shape (the consistent mass and the
    foundation share the interpolation of w)."""
    results = foundation_results[0]["foundation"]
    assert results["nested method"] == "sparse-block-krylov"
    for path in ("nested", "shear"):
        shifts = _shifts(results[f"{path} 0.0"], results[f"{path} 30000.0"])
        assert np.allclose(shifts, 3e4 / 20.0, rtol=1e-8, atol=0), (path, shifts)


def test_the_foundation_reaches_the_deformed_modes(foundation_results):
    """The geometrically exact beam carries the same declared term: the flap omega^2 shift
    tends to k_f / m as the mesh is refined (its element integrates the foundation by the
    two-point rule and the mass by the three-point rule, so the two differ by the quadrature
    error of a degree-4 integrand, O(h^4))."""
    results = foundation_results[0]["foundation"]
    assert results["deformed kind"] == "deformed"
    errors = [np.abs(_shifts(results[f"deformed {n} 0.0"], results[f"deformed {n} 30000.0"])[:3]
                     / (3e4 / 20.0) - 1).max() for n in (16, 32)]
    assert errors[1] < 1e-3 and errors[0] / errors[1] > 8, errors


def winkler_cantilever_tip(force, stiffness, foundation, length):
    """Tip deflection of a cantilever on a Winkler foundation under a tip force (Hetenyi 1946):
    ``EI w'''' + k w = 0``, ``w = e^(bx) (A cos bx + B sin bx) + e^(-bx) (C cos bx + D sin bx)``
    with ``b = (k / 4 EI)^(1/4)``; clamped, ``w(0) = w'(0) = 0``; free, ``w''(L) = 0`` and
    ``EI w'''(L) = -F``.  The four conditions are solved for A..D."""
    b = (foundation / (4 * stiffness)) ** 0.25

    def basis(x, order):
        """The order-th derivatives of the four basis functions at x: e^((s + i) b x) has the
        derivative (s + i) b e^((s + i) b x); its real and imaginary parts are the cos and
        sin functions."""
        out = []
        for sign in (1, -1):
            value = np.exp(complex(sign, 1) * b * x) * (complex(sign, 1) * b) ** order
            out += [value.real, value.imag]
        return out

    matrix = np.array([basis(0.0, 0), basis(0.0, 1), basis(length, 2), basis(length, 3)])
    rhs = np.array([0.0, 0.0, 0.0, -force / stiffness])
    return float(np.dot(basis(length, 0), np.linalg.solve(matrix, rhs)))


def test_winkler_oracle_against_its_limits():
    """The oracle: nearly without foundation the cantilever's F L^3 / 3 EI; a long beam's tip
    on a foundation tends to the semi-infinite beam's free end, 2 F b / k."""
    assert winkler_cantilever_tip(2.0, 5.0, 1e-9, 3.0) == pytest.approx(2.0 * 27 / 15, rel=1e-6)
    b = (1e4 / (4 * 5.0)) ** 0.25
    assert winkler_cantilever_tip(2.0, 5.0, 1e4, 30.0) == pytest.approx(2 * 2.0 * b / 1e4,
                                                                        rel=1e-9)


def test_the_foundation_reaches_the_statics(foundation_results):
    """static_equilibrium's tip deflection under a small tip force (1 N: rotations of 1e-4,
    so the geometric nonlinearity is far below the tolerance) against the closed form, with and
    without the foundation, converging with the mesh."""
    results = foundation_results[0]["foundation"]
    for k in (0.0, 3e4):
        exact = winkler_cantilever_tip(1.0, 2e5, max(k, 1e-9), 6.0)
        errors = [abs(results[f"tip {n} {k}"] / exact - 1) for n in (8, 16)]
        assert errors[1] < 1e-4, (k, errors)
        assert errors[1] < errors[0] or errors[1] < 1e-8, (k, errors)
    assert results["tip 16 30000.0"] < 0.5 * results["tip 16 0.0"]


def test_the_multibody_chain_and_matrix_sections_refuse_the_foundation_by_name(
        foundation_results):
    """Neither the multibody chain nor a 6x6 MatrixSection carries a foundation: a non-zero one
    is refused naming the constant and the path, never dropped."""
    results = foundation_results[0]["foundation"]
    for path, name in (("multibody", "multibody chain"), ("matrix", "MatrixSection")):
        message = results["refused " + path]
        assert message and "foundation_stiffness" in message and name in message, message


# the coupled beam of COUPLING: N, N m^2, kg/m, kg m, m
COUPLED = dict(EI=2e5, GJ=1e5, m=20.0, i=0.05, polar=0.25, length=6.0)


def test_the_coupling_oracle_against_its_limits():
    """Without coupling and rotary inertia the transfer-matrix oracle gives the Euler-Bernoulli
    cantilever's flap frequencies (beta_n L of 1 + cos cosh = 0) and the bar's torsion ones
    ((2k - 1) pi / 2L sqrt(GJ / I_p)); the coupling's sign does not matter (phi -> -phi)."""
    beta = [brentq(lambda b: 1 + math.cos(b) * math.cosh(b), (k - 0.5) * math.pi - 0.5,
                   (k - 0.5) * math.pi + 0.5, xtol=1e-15) for k in range(1, 5)]
    L, EI, GJ, m, polar = (COUPLED[k] for k in ("length", "EI", "GJ", "m", "polar"))
    flap = [b * b / L**2 * math.sqrt(EI / m) / (2 * math.pi) for b in beta]
    torsion = [(2 * k - 1) * math.pi / (2 * L) * math.sqrt(GJ / polar) / (2 * math.pi)
               for k in (1, 2)]
    exact = sorted(flap + torsion)[:6]
    found = coupling_oracle.natural_frequencies_hz(6, **dict(COUPLED, i=0.0), c=0.0)
    np.testing.assert_allclose(found, exact, rtol=1e-12, atol=0)
    plus, minus = (coupling_oracle.natural_frequencies_hz(6, **COUPLED, c=c) for c in (7e4, -7e4))
    np.testing.assert_allclose(plus, minus, rtol=1e-13, atol=0)
    assert np.abs(plus / coupling_oracle.natural_frequencies_hz(6, **COUPLED, c=0.0) - 1).max() \
        > 0.05


def test_the_copy_s_coupling_is_the_oracle_s():
    """The copy writes K kappa_x kappa_eta with the strains of the Beam (theory/beam_energies.py);
    on the linear element of an unpitched section without offsets their first-order parts are
    kappa_x = phi' and kappa_eta = -w'' (the flap rotation is -w'), so the term is
    -K w'' phi': the oracle's c = -K (whose sign does not matter)."""
    beam = beam_energies.linear_beam()
    straight = {kin.pitch: 0, **{s: 0 for s in (*kin.shear_center, *kin.neutral_axis)}}
    twist, curvature = (beam_energies.first_order(beam.strains[k]).xreplace(straight)
                        for k in (3, 4))
    assert sp.expand(twist * curvature + kin.ddw * kin.dphi) == 0, (twist, curvature)


def _coupled(modes):
    """The flap and torsion frequencies [Hz] of (frequency, label) pairs: the lag modes of the
    unpitched section are uncoupled from them, the axial ones far above."""
    return np.array([f for f, label in modes if "Lag" not in label and "Long" not in label])


@pytest.fixture(scope="module")
def coupling_errors(foundation_results):
    """{(path, elements, K): the largest relative error of the copy's flap and torsion
    frequencies against the transfer-matrix oracle}."""
    results = foundation_results[1]["coupling"]
    errors, exact = {}, {}
    for key, modes in results.items():
        kind, n, value = key.split()
        if kind == "static":
            continue
        found = _coupled(modes)
        assert found.size >= 5, (key, modes)
        if (found.size, value) not in exact:
            exact[found.size, value] = coupling_oracle.natural_frequencies_hz(
                found.size, **COUPLED, c=-float(value))
        errors[kind, int(n), float(value)] = np.abs(found / exact[found.size, value] - 1).max()
    return errors


def test_a_bending_torsion_coupling_on_the_linear_element_is_exact(coupling_errors):
    """K kappa_x kappa_eta written once in the strains: the linear element's flap and torsion
    frequencies, coupled and not, against the exact solution of the coupled beam, converging
    as h^4 (Hermite cubic flap, cubic twist field) to the rounding on 4096 elements (there
    the nested iteration of the default path)."""
    for value in (0.0, 7e4):
        e16, e64, e4096 = (coupling_errors["undeformed", n, value] for n in (16, 64, 4096))
        assert e64 < 1e-5 and e4096 < 1e-11, (value, e16, e64, e4096)
        assert e16 / e64 > 100, (value, e16, e64)


def test_a_bending_torsion_coupling_reaches_the_deformed_modes(coupling_errors):
    """The geometrically exact beam's modes about its (here undeformed) steady state carry the
    same declared term: they converge to the exact coupled solution with the mesh, as h^4
    (its quadratic elements' eigenvalues)."""
    for value in (0.0, 7e4):
        e16, e32, e64 = (coupling_errors["deformed", n, value] for n in (16, 32, 64))
        assert e64 < 1e-5 and e32 / e64 > 8 and e16 / e32 > 8, (value, e16, e32, e64)


def test_a_bending_torsion_coupling_reaches_the_shear_flexible_element(coupling_errors):
    """The shear-flexible element carries the declared coupling: with a shear stiffness of
    GA = 1e11 N (EI k^2 / GA below 4e-6 for these modes) its flap and torsion frequencies are
    those of the exact coupled Euler-Bernoulli beam within 1e-5 at 64 elements, where the
    coupling itself moves them by up to tens of percent."""
    for value in (0.0, 7e4):
        assert coupling_errors["shear", 64, value] < 1e-5, (value, coupling_errors)


def test_a_bending_torsion_coupling_reaches_the_statics(foundation_results):
    """static_equilibrium under a tip torque T = 1 N m (rotations below 1e-4, so the geometric
    nonlinearity is far below the tolerance): with U = 1/2 EI w''^2 + 1/2 GJ phi'^2 + c w''
    phi' (c = -K, the copy's K kappa_x kappa_eta on the unpitched section) and no transverse
    load, the bending moment EI w'' + c phi' vanishes along the span and the torque GJ phi' +
    c w'' is T, so the strains are uniform: phi' = T / (GJ - c^2 / EI), w'' = -c phi' / EI; the
    tip twist phi' L and flap deflection w'' L^2 / 2.  The quadratic elements hold uniform
    strains exactly."""
    results = foundation_results[1]["coupling"]
    EI, GJ, length = COUPLED["EI"], COUPLED["GJ"], COUPLED["length"]
    for value in (0.0, 7e4):
        c = -value
        twist_rate = 1.0 / (GJ - c * c / EI)
        found = results[f"static 16 {value}"]
        assert found["twist"] == pytest.approx(twist_rate * length, rel=1e-6), (value, found)
        assert found["flap"] == pytest.approx(-c * twist_rate / EI * length**2 / 2, rel=1e-6,
                                              abs=1e-15), (value, found)


def test_an_added_mass_in_the_kinetic_energy_reaches_the_linear_and_deformed_paths(
        foundation_results):
    """docs/extending.md's added mass 1/2 m_a (dz_B/dt)^2, written once in the declared kinetic
    energy: on a uniform beam whose flap motion carries no rotary inertia the flap mass is
    m + m_a with the mode shapes unchanged, so every flap omega^2 is scaled by exactly
    m / (m + m_a), on the linear element and on the deformed path (whose mass integration is
    exact for the consistent mass of either); the lag modes do not move.  The deformed path's
    mass is singular in the flap rotation (no flap inertia), so its modes come from the general
    dense solver, whose eigenvalues carry an absolute error of rounding times the axial
    stiffness scale: 7e-6 of the first flap omega^2 here, less for the higher modes."""
    results = foundation_results[1]["added mass"]
    for kind, tolerance in (("undeformed", 1e-8), ("deformed", 2e-5)):
        for family, expected, count in (("Flap", 20.0 / 25.0, 3), ("Lag", 1.0, 2)):
            bare, loaded = (np.array([f for f, label in results[f"{kind} {added}"]
                                      if family in label][:count]) for added in (0.0, 5.0))
            assert bare.size == count and loaded.size == count, (kind, family, results)
            assert np.allclose((loaded / bare) ** 2, expected, rtol=tolerance, atol=0), \
                (kind, family, bare, loaded)


ALPHA = 0.8  # 1/s, DAMPING's mass_damping


@pytest.fixture(scope="module")
def damping_results(foundation_results):
    return foundation_results[1]["damping"]


@pytest.mark.parametrize("case", ["rest 64", "rest 4096", "rotating 64"])
def test_a_mass_proportional_damping_matrix_is_exact_on_the_sparse_path(damping_results, case):
    """docs/extending.md's "Add a matrix", C = alpha M with alpha a declared constant, in the same
    regeneration as the other terms.  With C = alpha M, q = e^(-alpha t / 2) p turns
    M q'' + C q' + K q = 0 into M p'' + (K - alpha^2/4 M) p = 0: every mode keeps its shape and
    has lambda = -alpha/2 +- i sqrt(omega_n^2 - alpha^2/4), |lambda| = omega_n the undamped
    frequency, damping ratio alpha / (2 omega_n).  So at rest (64 elements and 4096, the sparse
    state-space solver on both) and rotating without the Coriolis matrix (K(Omega) symmetric,
    omega_n the rotating blade's)."""
    bare, damped = damping_results[f"{case} 0.0"], damping_results[f"{case} {ALPHA}"]
    assert "state-space" not in bare["method"] and not any(bare["ratios"]), bare
    assert damped["method"].startswith("sparse-state-space"), damped["method"]
    omega = 2 * math.pi * np.array([float.fromhex(f) for f in bare["frequencies"]])
    eigenvalues = np.array([complex(*v) for v in damped["eigenvalues"]])
    np.testing.assert_allclose(2 * math.pi * np.array(damped["natural"]), omega, rtol=1e-9,
                               atol=0)
    np.testing.assert_allclose(damped["ratios"], ALPHA / (2 * omega), rtol=1e-8, atol=0)
    assert np.all(np.abs(eigenvalues.real + ALPHA / 2) <= 1e-9 * omega), eigenvalues
    np.testing.assert_allclose(eigenvalues.imag, np.sqrt(omega**2 - ALPHA**2 / 4), rtol=1e-9,
                               atol=0)


def test_a_damping_matrix_the_other_paths_do_not_carry_is_refused_by_name(damping_results):
    """The damping matrix is the linear element's only: about a deformed state (the default of
    a blade with a curved axis) a non-zero one is refused naming the matrix, a zero one leaves
    that path as it was (undamped, gyroscopic); the multibody chain and matrix sections refuse
    its coefficient by name; the statics, with no rates, are the same with and without it."""
    message = damping_results["refused deformed"]
    assert message and "Cm" in message and "equilibrium='undeformed'" in message, message
    undamped = damping_results["deformed 0.0"]
    assert "state-space" not in undamped["method"] and not any(undamped["ratios"]), undamped
    for path, name in (("multibody", "multibody chain"), ("matrix", "MatrixSection")):
        message = damping_results["refused " + path]
        assert message and "mass_damping" in message and name in message, message
    assert damping_results["tip 0.0"] == damping_results[f"tip {ALPHA}"]


def renumbered_away(changed: list, moved: int) -> list:
    """The changed kernel lines less the removed/added pairs that differ only in the output
    index of ``out[k, i, j]``, moved from ``moved`` to ``moved + 1``."""
    index = re.compile(rf"out\[{moved + 1}, ")
    added = {}
    for position, line in enumerate(changed):
        if line.startswith("+") and index.search(line):
            added.setdefault(index.sub(f"out[{moved}, ", line[1:]), []).append(position)
    dropped = set()
    for position, line in enumerate(changed):
        if line.startswith("-") and added.get(line[1:]):
            dropped.update((position, added[line[1:]].pop()))
    return [line for position, line in enumerate(changed) if position not in dropped]


def test_a_one_term_change_rewrites_only_the_lines_it_touches(foundation_results):
    """The foundation sits under the flap displacement of the pitch axis B, ``w_B = w - y_S phi``
    to first order (the kernel's shear centre offset is symbolic): it enters the entries between
    the element DOFs that carry w (w, dw and the flap shear strain at both ends) or the twist
    (phi at both ends and inside): 10 DOFs, 55 entries of the upper triangle, each at most two
    lines (removed and added, or added with its mirror), in the stiffness and in its new nodal
    part (a foundation loads rigid motions); content-named common subexpressions keep every
    other line of the kernel as it was.  The rest: the header's record of the changed inputs (a
    line per changed source file) and body hash, the signatures and calls with the new
    argument, and the new coefficients.  The foundation's nodal output Ks_nodal comes before
    Kg_nodal (the nodal part of Kg beside its trapeze term), so Kg_nodal's lines move to the
    next output index and change in that index only: those pairs are the renumbering, not a
    change of content."""
    changed = renumbered_away(foundation_results[0]["changed_lines"],
                              kernels.declarations().OUTPUTS.index("Kg_nodal"))
    dofs = [n for n in kernels.element_module(3).DOF_NAMES
            if n[:2] in ("w_", "dw") or n.startswith(("gamma_z", "phi"))]
    assert len(dofs) == 10
    n = len(dofs)
    assert 0 < len(changed) <= 2 * 2 * n * (n + 1) // 2 + 20, "\n".join(changed)
    assert sum("foundation_stiffness" in line for line in changed) >= 2


def test_where_a_constant_is_declared_changes_no_result(foundation_results):
    """Bit for bit, and on the same solver: the second copy declares the constants elsewhere
    and adds the coupling, the added mass and a damping matrix, all zero for these blades (the
    damping's zero coefficient leaves them on the undamped gyroscopic path)."""
    first, last = foundation_results
    assert first["existing"] == last["existing"]  # bit for bit
    for name, solved in last["existing"].items():
        assert not solved["damped"] and "state-space" not in solved["method"], solved
    ours = symblade.solve(symblade.princeton_blade("IV"), 6.0, 32, 12)  # the unchanged theory's
    assert first["existing"]["IV"]["method"] == ours.method
    assert np.allclose([float.fromhex(f) for f in first["existing"]["IV"]["frequencies"]],
                       ours.frequencies_hz, rtol=1e-12, atol=0)


EULER_BERNOULLI = """
section = dict(mass_per_length=20.0, EA=1e9, EI_flap=2e5, EI_lag=4e6, GJ=1e5,
               mass_inertia_flap=0.05, mass_inertia_lag=0.2)
length = 6.0
result = symblade.solve(symblade.Blade(length=length, section=symblade.Section(**section)),
                        0.0, 128, 18)
print(json.dumps([(float(f), label) for f, label in zip(result.frequencies_hz, result.labels)]))
"""

CONVERGENCE = """
section = dict(mass_per_length=20.0, EA=1e7, EI_flap=2e9, EI_lag=4e9, GJ=1e4,
               mass_inertia_flap=0.05, mass_inertia_lag=0.2)
out = {}
for order in (3, 4):
    for n in (2, 4, 8):
        result = symblade.solve(symblade.Blade(length=6.0, section=symblade.Section(**section)),
                                0.0, n, 3, order=order)
        out[f"{order}-{n}"] = [float(f) for f in result.frequencies_hz]
print(json.dumps(out))
"""


@pytest.fixture(scope="module")
def rayleigh_free_copy(background):
    results = background["rayleigh_free_copy"].result()
    written = results["written"]
    assert "statics.py" not in written and "tip_body.py" not in written, written
    return results


def test_without_rotary_inertia_the_frequencies_are_euler_bernoulli(rayleigh_free_copy):
    beta = [1.8751040687119611, 4.6940911329741745, 7.8547574382376126, 10.995540734875467]
    modes = rayleigh_free_copy["euler_bernoulli"]
    for kind, stiffness in (("Flap", 2e5), ("Lag", 4e6)):
        found = [f for f, label in modes if kind in label][:4]
        exact = [b**2 / 6.0**2 * math.sqrt(stiffness / 20.0) / (2 * math.pi) for b in beta]
        assert np.allclose(found, exact, rtol=1e-7, atol=0), kind


def test_axial_and_twist_fields_of_degree_four_converge_as_h_to_the_eighth(rayleigh_free_copy):
    """Axial and torsion frequencies of a uniform clamped-free bar: (2k - 1) c / (4 L); a
    degree-p field's eigenvalue error falls as h^(2p)."""
    results = rayleigh_free_copy["convergence"]
    torsion, axial = math.sqrt(1e4 / 0.25) / (4 * 6.0), math.sqrt(1e7 / 20.0) / (4 * 6.0)
    exact = sorted([torsion, 3 * torsion, axial])
    for order in (3, 4):
        errors = [np.abs(np.array(results[f"{order}-{n}"]) / exact - 1).max() for n in (2, 4, 8)]
        rates = [math.log2(a / b) for a, b in zip(errors, errors[1:])]
        assert min(rates) > 2 * order - 0.5, (order, errors, rates)

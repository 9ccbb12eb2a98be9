"""The one place that loads the generated kernels, and builds their argument tables by name.

The kernels live in the ``generated`` directory beside the package (a source tree, an editable
install) or inside it (an installed wheel); they are loaded from the files as
``symblade.generated.<module>``, and each is checked against its birth certificate first: a
module whose text was edited after generation is refused (symblade.errors.TheoryError), never
half used.  Their compiled code is cached outside the package (symblade.kernel_cache).  Loading
is lazy so that ``symblade generate`` runs while ``generated/`` is stale or
missing.  ``check_theory`` warns when the theory on disk is not the one the kernels were
generated from.
"""
from __future__ import annotations

import importlib.util
import math
import sys
import threading
import warnings
from functools import lru_cache
from pathlib import Path

import numpy as np

from .. import fingerprint, kernel_cache
from ..errors import InputError, SymbladeWarning, TheoryError
from ..fingerprint import body_matches, recorded_hashes, split_module, theory_source_hash


def generated_directory() -> Path:
    """The kernels of this copy of symblade (fingerprint.generated_directory), which must exist."""
    directory = fingerprint.generated_directory()
    if not (directory / "__init__.py").exists():
        raise TheoryError(f"no generated kernels in {directory}: run `symblade generate`")
    return directory


def _verified_source(path: Path) -> str:
    if not path.exists():
        raise TheoryError(f"generated kernel module {path} is missing: run `symblade generate`")
    text = path.read_text()
    if not body_matches(text):
        raise TheoryError(f"{path} differs from what `symblade generate` wrote (edited by hand?): "
                          "run `symblade generate`")
    return text


# one loader at a time: a module is in sys.modules before its body has run (its numba
# functions are still being defined), and threads that solve side by side (nested iteration,
# fan diagrams) must not take it half made
_LOADING = threading.RLock()


@lru_cache(maxsize=None)
def _module(name: str):
    with _LOADING:
        return _load(name)


def _load(name: str):
    directory = generated_directory()
    package = "symblade.generated"
    if package not in sys.modules:  # the package object, without importing another copy
        spec = importlib.util.spec_from_file_location(
            package, directory / "__init__.py", submodule_search_locations=[str(directory)])
        module = importlib.util.module_from_spec(spec)
        _verified_source(directory / "__init__.py")
        sys.modules[package] = module
        spec.loader.exec_module(module)
    if not name:
        return sys.modules[package]
    path = directory / f"{name}.py"
    if "numba" in _verified_source(path):
        kernel_cache.install()  # before the module's @njit(cache=True) decorators run
    full_name = f"{package}.{name}"
    if full_name not in sys.modules:
        spec = importlib.util.spec_from_file_location(full_name, path)
        module = importlib.util.module_from_spec(spec)
        sys.modules[full_name] = module
        spec.loader.exec_module(module)
    return sys.modules[full_name]


def declarations():
    """The theory's declarations as plain data (symblade.generated.parameters)."""
    return _module("parameters")


def check_theory(sources=None) -> bool:
    """Warn (SymbladeWarning) when the theory's code differs from the one the kernels record;
    True when they agree.  Costs a parse of the theory sources, no SymPy work."""
    try:
        parts = split_module((generated_directory() / "__init__.py").read_text())
    except (OSError, TheoryError):
        return False
    recorded = recorded_hashes(parts[0]).get("THEORY_SOURCE_HASH") if parts else None
    current = theory_source_hash(sources)
    if current is None or recorded == current:
        return True
    warnings.warn("the theory in symblade/theory was changed after the kernels in generated/ "
                  "were written: results use the old kernels until `symblade generate` is run",
                  SymbladeWarning, stacklevel=3)
    return False


def orders() -> tuple:
    return declarations().ORDERS


def element_module(order: int):
    valid = orders()
    if isinstance(order, bool) or not isinstance(order, (int, np.integer)) or order not in valid:
        raise InputError(f"order must be one of {valid} (generated kernels), got {order!r}")
    return _module(f"element_order{int(order)}")


def tip_module():
    """Nodal matrices and centrifugal load of a rigid tip body."""
    return _module("tip_body")


def root_module():
    """Nodal matrices of the root springs."""
    return _module("root")


def classic_module():
    """The mapping of classic sections to the kernels' section constants."""
    return _module("classic")


def statics_module():
    """The geometrically exact statics: potential, resultants, dead moment, classic section."""
    return _module("statics")


def deformed_inertia_module():
    """Mass and gyroscopic matrices of the geometrically exact blade about a deformed state."""
    return _module("deformed_inertia")


def deformed_tip_module():
    """A rigid tip body on the geometrically exact blade: potential, mass and gyroscopic."""
    return _module("deformed_tip")


def aerodynamics_module():
    """The sections' aerodynamic densities, element quadrature and wake coupling."""
    return _module("aerodynamics")


def station_module():
    """Density, load and shape-function kernels at one station (span-varying blades)."""
    return _module("station")


def steady_strain_module():
    """The stiffness the steady strains solve: the strain energy's Hessian at the reference."""
    return _module("steady_strain")


def table(columns: tuple, values: dict, rows: int) -> np.ndarray:
    """(rows, len(columns)) float64 table with column c = values[c] (a number or an array of
    rows values): kernel arguments by name, never by position."""
    missing = [c for c in columns if c not in values]
    if missing:
        raise TheoryError(f"no value for kernel argument(s) {', '.join(missing)}: the kernels in "
                          "generated/ expect arguments the blade description does not provide "
                          "(stale kernels? run `symblade generate`)")
    out = np.empty((rows, len(columns)))
    for k, name in enumerate(columns):
        out[:, k] = values[name]
    return out


def element_matrices(order: int, parameters: np.ndarray, size: int | None = None,
                     outputs: tuple | None = None) -> np.ndarray:
    """(n_elements, outputs, n, n) element matrices (OUTPUTS of the declarations, or the
    ``outputs`` named) for rows of element parameters (columns ELEMENT_PARAMETERS); ``size``:
    only the leading size x size block of each (the element without its shear strains; see
    leading_blocks)."""
    module = element_module(order)
    parameters = np.ascontiguousarray(parameters, dtype=np.float64)
    return leading_blocks(lambda first, stop, out: module.element_matrices_batch(
        parameters[first:stop], out), parameters.shape[0], module.N_DOFS, size, outputs)


# Elements computed at a time where only a leading block of their matrices, or some of the
# outputs, are kept: the kernels write the full layout, which for a whole fine mesh would be held
# beside the kept part (a sixteen-thousand-element mesh's full layout is 370 MB).
ELEMENT_CHUNK = 1024


def leading_blocks(fill, n_elements: int, n_dofs: int, size: int | None = None,
                   outputs: tuple | None = None) -> np.ndarray:
    """(n_elements, outputs, size, size): the leading size x size block of the element matrices
    (outputs, n_dofs, n_dofs) that ``fill(first, stop, out)`` writes into ``out`` for the
    elements first..stop-1, of every output (OUTPUTS of the declarations) or of the ``outputs``
    named; ELEMENT_CHUNK elements at a time through one scratch array when a part is dropped,
    all at once into the result otherwise (size None: n_dofs)."""
    names = declarations().OUTPUTS
    kept = list(range(len(names))) if outputs is None else [names.index(o) for o in outputs]
    size = n_dofs if size is None else size
    if size == n_dofs and outputs is None:
        out = np.empty((n_elements, len(names), n_dofs, n_dofs))
        fill(0, n_elements, out)
        return out
    out = np.empty((n_elements, len(kept), size, size))
    scratch = np.empty((min(n_elements, ELEMENT_CHUNK), len(names), n_dofs, n_dofs))
    for first in range(0, n_elements, ELEMENT_CHUNK):
        stop = min(first + ELEMENT_CHUNK, n_elements)
        part = scratch[:stop - first]  # (a leading slice: C order, as the kernels take it)
        fill(first, stop, part)
        out[first:stop] = part[:, kept, :size, :size]
    return out


def element_cutting_forces(xi: float, parameters: np.ndarray) -> np.ndarray:
    """Six resultants per Omega^2 (N, Q_y, Q_z, M_x, M_y, M_z about S) at local xi of one element."""
    out = np.empty(6)
    _module("cutting_forces").element_cutting_forces(float(xi), *map(float, parameters), out)
    return out


def element_cutting_forces_batch(xi: float, parameters: np.ndarray) -> np.ndarray:
    """(rows, 6) resultants per Omega^2 at local xi of every row of element parameters."""
    parameters = np.ascontiguousarray(parameters, dtype=np.float64)
    out = np.empty((parameters.shape[0], 6))
    _module("cutting_forces").element_cutting_forces_batch(float(xi), parameters, out)
    return out


def fill_outboard_resultants(parameters: np.ndarray, tip: np.ndarray) -> None:
    """Fill the outboard_* columns of a uniform blade's element table (rows root to tip, float64,
    C order) from the resultants ``tip`` at the tip inwards, element by element."""
    _module("cutting_forces").fill_outboard_resultants(
        parameters, np.ascontiguousarray(tip, dtype=np.float64))


def radians(constant: dict, values: tuple) -> tuple:
    """A declared constant's values in kernel units (degrees -> radians)."""
    return tuple(math.radians(v) for v in values) if constant["degrees"] else tuple(values)

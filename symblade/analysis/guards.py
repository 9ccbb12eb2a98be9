"""Checks around a solve that turn what would fail deep inside (memory exhausted, overflowing
floating-point values, non-finite results) into an InputError stating the cause, before or as
it happens."""
from __future__ import annotations

import contextlib
import warnings

import numpy as np

from ..errors import InputError, SymbladeError, SymbladeWarning
from ..fem.assembly import BladeMatrices, assemble, dofs_per_element_block, root_free_values
from ..fem.sections import blade_shear_flexible
from ..fem.blade import Blade
from ..fem.value_cache import ValueCache
from ..linalg import resources
from ..linalg.banded import BandMatrix

# The largest ratio of the diagonal entries of the mass or the stiffness matrix accepted (the
# shipped blades: 1e7 to 3e8 from 512 to 4096 elements, growing as n^2): beyond it the blade's
# values span more orders of magnitude than a solve in double precision resolves (a tip mass of
# 1e300 kg, a blade of 1e100 m).
DIAGONAL_SPAN = 1e30
# Above this rotor speed [Hz], (2 pi Omega)^2 times a blade's values leaves double precision.
SPEED_LIMIT = 1e150
# Peak memory of the geometrically exact statics per element [bytes] (station table, element
# gradients and Hessians, strains and their Jacobians, the tangent's band and its LU factor):
# measured 28.4 kB at 2000 and 29.1 kB at 8000 elements (ru_maxrss of a fresh process, the
# paper's blade I at 6 Hz), rounded up.
STATICS_BYTES_PER_ELEMENT = 32768.0
# Time of one Newton iteration per element [s] (element kernels, band solve), an order of
# magnitude on one core of a shared machine (reported only): 3.3 s for 8000 elements and
# 3 iterations with the load's scale and the resultants, about 6 evaluations.
STATICS_SECONDS_PER_ELEMENT = 7e-5
# free values per element of the statics mesh (two free nodes of six values)
STATICS_VALUES_PER_ELEMENT = 12
# Memory a fan diagram keeps per speed, in copies of the complex mode vectors (16 n_dofs bytes a
# mode): the vectors, the nodal shapes, the tracking's weighted vectors; measured 284 kB a speed
# for blade IV (640 DOFs, 17 modes solved, 80 speeds), 1.6 copies, rounded up.
FAN_COPIES_PER_SPEED = 2.0


def n_dofs(blade: Blade, n_elements: int, order: int) -> int:
    """The degrees of freedom of the blade's mesh, before assembling it."""
    return len(root_free_values(blade.root)) + n_elements * dofs_per_element_block(
        order, blade_shear_flexible(blade))


def check_mode_count(blade: Blade, n_elements: int, n_modes: int, order: int) -> int:
    """The degrees of freedom of the mesh, or an InputError when n_modes exceeds them."""
    n = n_dofs(blade, n_elements, order)
    if n_modes > n:
        raise InputError(f"n_modes must be between 1 and {n} (the degrees of freedom of "
                         f"n_elements={n_elements}, order={order}), got {n_modes!r}")
    return n


def solver_path(n: int, n_modes: int, method: str) -> str:
    """The eigen-solver a method runs first on n DOFs (symblade.linalg.gyroscopic)."""
    if method == "auto":
        return "dense" if 2 * n <= 4 * n_modes + 20 else "sparse"
    return method


def check_resources(blade: Blade, n_elements: int, n_modes: int, order: int, method: str,
                    memory_limit=None, nested_coarse: int | None = None) -> resources.Estimate:
    """The estimated cost of the solve, or an InputError stating it and the memory limit
    (symblade.linalg.resources) when it exceeds it.  ``nested_coarse``: the elements of a coarse
    solve running beside it (nested iteration)."""
    n = check_mode_count(blade, n_elements, n_modes, order)
    path = solver_path(n, n_modes, method)
    what = f"n_elements={n_elements}, order={order}, n_modes={n_modes}, method={method!r}"
    cost = resources.estimate(n, n_modes, path)
    if nested_coarse:
        coarse = resources.estimate(n_dofs(blade, nested_coarse, order), n_modes, path)
        cost = resources.Estimate(path, n, cost.bytes + coarse.bytes, cost.seconds + coarse.seconds)
    resources.refuse_above(cost, memory_limit, what)
    return cost


# The finest meshes of the modes about the deformed state with a formed tangent (sections
# flexible in shear, matrix sections): it is factorised in nodal coordinates (positions and
# rotation parameters, not the straight element's deformation coordinates), whose condition
# number grows with the number of elements, and the frequencies lose digits to round-off.
# Measured with the formed tangent on the paper's blade IV at 6 Hz (first three frequencies
# against 256 elements, where the quadratic element has converged to 1e-6): 1024 elements within
# 6e-6; 4096 within 6e-5; 8192 3e-4; 16384 1.2e-3; 100000 12 % (docs/statics.md).  Sections
# rigid in shear take the mixed tangent (symblade.fem.mixed_tangent): within 3.4e-10 at 4096.
DEFORMED_ACCURATE_ELEMENTS = 1024  # above: a warning for a formed tangent
DEFORMED_MAX_ELEMENTS = 4096  # above: refused


def check_deformed_mesh(n_elements: int, blade) -> None:
    """Refuse the modes about the deformed state beyond DEFORMED_MAX_ELEMENTS; warn beyond
    DEFORMED_ACCURATE_ELEMENTS where the tangent is formed and factorised in nodal coordinates
    (a blade not rigid in shear), saying why (its round-off)."""
    from ..fem.mixed_tangent import rigid_in_shear

    why = (f"the tangent about the deformed state of sections flexible in shear or matrix "
           f"sections is factorised in nodal coordinates, whose round-off grows with the mesh "
           f"(measured with that tangent on blade IV at 6 Hz against 256 elements: within 6e-6 "
           f"up to {DEFORMED_ACCURATE_ELEMENTS} elements, 6e-5 at {DEFORMED_MAX_ELEMENTS}, "
           "3e-4 at 8192, 1.2e-3 at 16384, 12 % at 100000); the quadratic element has "
           "converged to about 1e-6 at 256 elements")
    if n_elements > DEFORMED_MAX_ELEMENTS:
        raise InputError(f"equilibrium='deformed' with n_elements={n_elements}: at most "
                         f"{DEFORMED_MAX_ELEMENTS} elements, as {why}; use fewer elements")
    if n_elements > DEFORMED_ACCURATE_ELEMENTS and not rigid_in_shear(blade):
        warnings.warn(f"equilibrium='deformed' with n_elements={n_elements}: above "
                      f"{DEFORMED_ACCURATE_ELEMENTS} elements the frequencies lose digits, as "
                      f"{why}", SymbladeWarning, stacklevel=4)


def statics_estimate(n_elements: int) -> resources.Estimate:
    """The estimated peak memory and the time of one Newton iteration of the statics on
    ``n_elements`` elements (before anything is allocated)."""
    return resources.Estimate("statics", STATICS_VALUES_PER_ELEMENT * int(n_elements),
                              STATICS_BYTES_PER_ELEMENT * n_elements,
                              STATICS_SECONDS_PER_ELEMENT * n_elements)


def _limit_text(budget: float, argument: bool = True) -> str:
    return (f"the memory limit of {resources.format_bytes(budget)} ("
            + ("argument memory_limit, " if argument else "")
            + f"environment variable {resources.ENVIRONMENT}, default "
            f"{resources.MEMORY_FRACTION:g} of the physical memory)")


def check_statics_resources(n_elements: int, memory_limit=None,
                            caller: str = "static_equilibrium") -> resources.Estimate:
    """The estimated cost of static_equilibrium on ``n_elements`` elements, or an InputError
    stating it and the memory limit when it exceeds it (``caller``: the function named)."""
    cost = statics_estimate(n_elements)
    budget = resources.memory_limit(memory_limit)
    if cost.bytes > budget:
        raise InputError(
            f"{caller} with n_elements={n_elements}: the geometrically exact statics of "
            f"{cost.n_dofs} values need about {resources.format_bytes(cost.bytes)} of memory and "
            f"{resources.format_seconds(cost.seconds)} per Newton iteration, more than "
            f"{_limit_text(budget)}; use fewer elements")
    return cost


def check_deformed_resources(n_elements: int, n_modes: int, method: str,
                             memory_limit=None) -> resources.Estimate:
    """The estimated cost of the modes about the deformed state (the steady state's statics
    and the eigen-solve of its 12 n_elements free values, held at once), or an InputError
    stating it and the memory limit when it exceeds it."""
    statics = statics_estimate(n_elements)
    n = statics.n_dofs
    eigen = resources.estimate(n, n_modes, solver_path(n, n_modes, method))
    total = resources.Estimate(eigen.method, n, eigen.bytes + statics.bytes,
                               eigen.seconds + statics.seconds)
    budget = resources.memory_limit(memory_limit)
    if total.bytes > budget:
        raise InputError(
            f"equilibrium='deformed' with n_elements={n_elements}, n_modes={n_modes}, "
            f"method={method!r}: the steady state's statics (about "
            f"{resources.format_bytes(statics.bytes)}, "
            f"{resources.format_seconds(statics.seconds)} per Newton iteration) and {eigen.describe()}"
            f", together about {resources.format_bytes(total.bytes)}, more than "
            f"{_limit_text(budget)}; use fewer elements or modes")
    return total


def check_fan_resources(n_speeds: int, n_dofs_: int, n_modes: int,
                        what: str = "a fan diagram of {} rotor speeds") -> resources.Estimate:
    """The estimated memory of a sweep's results (``n_speeds`` speeds, ``n_modes`` modes of
    ``n_dofs_`` degrees of freedom each, FAN_COPIES_PER_SPEED: a fan diagram's, a stability
    boundary's sweep), or an InputError stating it and the memory limit when it exceeds it
    (before any speed is solved or the speeds allocated; ``what``: the sweep, its count as
    {})."""
    kept = resources.Estimate("fan", int(n_dofs_), FAN_COPIES_PER_SPEED * 16.0 * n_modes
                              * n_dofs_ * float(n_speeds), 0.0)
    budget = resources.memory_limit()
    if kept.bytes > budget:
        raise InputError(f"{what.format(n_speeds)} keeps {n_modes} modes of "
                         f"{n_dofs_} degrees of freedom at each, about "
                         f"{resources.format_bytes(kept.bytes)}, more than "
                         f"{_limit_text(budget, argument=False)}; use fewer speeds")
    return kept


@contextlib.contextmanager
def finite_arithmetic(what: str):
    """Floating-point failures (overflow, division by zero) inside become an InputError naming
    ``what``; SymbladeErrors pass through."""
    try:
        yield
    except SymbladeError:
        raise
    except ArithmeticError as error:  # OverflowError, ZeroDivisionError, FloatingPointError
        raise InputError(f"{what}: the values overflow double precision "
                         f"({type(error).__name__}: {error}); rescale the blade's values") from None


def _all_finite(matrix) -> bool:
    data = getattr(matrix, "upper", None)
    data = matrix if data is None else data
    if hasattr(data, "toarray"):
        data = data.toarray()
    return bool(np.all(np.isfinite(np.asarray(data))))


def matrices_bytes(matrices: BladeMatrices) -> int:
    """The memory of a blade's matrices as a solve leaves them: the bands, their sums per role
    and power (BladeMatrices.by_power, at most as much again), the mass matrix's band Cholesky
    factor (one band at most the widest) and the deformation-coordinate parts."""
    parts = (matrices.deformation_stiffness, matrices.nodal_stiffness, matrices.tip_stiffness,
             matrices.root_stiffness)
    bands = [m.upper.nbytes for m in matrices.matrices.values()]
    return 2 * sum(bands) + max(bands, default=0) + \
        sum(value.nbytes for part in parts for value in part.values())


# A blade's matrices per power of the rotor speed, kept by value (symblade.fem.value_cache):
# they do not depend on the speed, so the solves of one blade and mesh at any speed share them
# (its consumers only read them: the matrices at a speed are their sums, the mass matrix the
# kept sum itself).  Meshes whose matrices pass 64 MB (some thousands of elements, where the
# assembly is a small part of a solve) are assembled afresh rather than held in memory.
ASSEMBLED = ValueCache(8, max_bytes=64 << 20, weight=matrices_bytes)


def checked_assemble(blade: Blade, n_elements: int, order: int) -> BladeMatrices:
    """symblade.fem.assembly.assemble, refusing a blade whose element matrices overflow; kept by
    value (ASSEMBLED), so that solving an equal blade on the same mesh again assembles nothing."""
    return ASSEMBLED.get((blade, n_elements, order),
                         lambda: _checked_assemble(blade, n_elements, order))


def _checked_assemble(blade: Blade, n_elements: int, order: int) -> BladeMatrices:
    what = (f"the element matrices of the blade (length {blade.length!r} m, {n_elements} "
            f"elements of {blade.length / n_elements!r} m)")
    with finite_arithmetic(what), np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        matrices = assemble(blade, n_elements, order)
    if not _all_finite(matrices.mass()) or not _all_finite(matrices.stiffness(0.0)):
        raise InputError(f"{what} have entries that are not finite (overflow of double "
                         "precision); rescale the blade's values")
    return matrices


def check_system(M, G, K, rotor_speed_hz: float) -> None:
    """The system matrices at the rotor speed must be finite."""
    for name, matrix in (("mass", M), ("gyroscopic", G), ("stiffness", K)):
        if not _all_finite(matrix):
            raise InputError(f"the {name} matrix at rotor_speed_hz={rotor_speed_hz!r} has entries "
                             "that are not finite (overflow of double precision); the speed or "
                             "the blade's values are out of range")
    for name, matrix in (("mass", M), ("stiffness", K)):
        diagonal = np.abs(matrix.upper[:, 0] if isinstance(matrix, BandMatrix) else
                          np.diag(np.asarray(matrix)))
        diagonal = diagonal[diagonal > 0]
        if diagonal.size and diagonal.max() > DIAGONAL_SPAN * diagonal.min():
            raise InputError(f"the {name} matrix at rotor_speed_hz={rotor_speed_hz!r} has diagonal "
                             f"entries from {diagonal.min():.3g} to {diagonal.max():.3g}, a span "
                             f"beyond {DIAGONAL_SPAN:g} that double precision cannot resolve: the "
                             "blade's values (lengths, masses, stiffnesses, tip mass) are out of "
                             "scale with each other")


# The elastic stiffness of a degree of freedom keeps at least this relative resolution against
# its centrifugal part: below it K(Omega)'s rounding reaches the lowest modes' own stiffness
CENTRIFUGAL_RESOLUTION = 1e-6


def check_centrifugal_scale(matrices: BladeMatrices, rotor_speed_hz: float, stiffness) -> None:
    """The elastic stiffness K(0) must survive the rounding of the centrifugal terms in
    ``stiffness`` = K(Omega), degree of freedom by degree of freedom: refused where eps times a
    diagonal entry's centrifugal part exceeds CENTRIFUGAL_RESOLUTION of its elastic part, at
    speeds beyond any rotor's (the paper blade from about 4e5 Hz, where K(Omega) rounded lost
    its positive definiteness and the lowest frequencies came out as zeros)."""
    diagonal = matrices.stiffness(0.0).upper[:, 0]
    at_rest, centrifugal = np.abs(diagonal), np.abs(stiffness.upper[:, 0] - diagonal)
    elastic = at_rest > 0.0
    if not np.any(elastic):
        return
    ratio = centrifugal[elastic] / at_rest[elastic]
    k = int(np.argmax(ratio))
    if ratio[k] * np.finfo(float).eps > CENTRIFUGAL_RESOLUTION:
        raise InputError(f"rotor_speed_hz={rotor_speed_hz!r} is out of range: its centrifugal "
                         f"stiffness ({centrifugal[elastic][k]:.3g}) leaves the elastic one "
                         f"({at_rest[elastic][k]:.3g}) of a degree of freedom below double "
                         f"precision's resolution ({ratio[k]:.3g} times it)")


def check_frequencies(frequencies_hz, what: str) -> None:
    if not np.all(np.isfinite(frequencies_hz)):
        raise InputError(f"{what}: the eigen-solver returned frequencies that are not finite "
                         f"({frequencies_hz!r}): the blade's values are out of the range double "
                         "precision resolves")


def check_speed(rotor_speed_hz: float) -> None:
    """(2 pi Omega)^2 must be a finite double."""
    if not abs(rotor_speed_hz) <= SPEED_LIMIT:
        raise InputError(f"rotor_speed_hz={rotor_speed_hz!r} is out of range: (2 pi Omega)^2 "
                         "overflows double precision "
                         f"(|rotor_speed_hz| must be at most {SPEED_LIMIT:g})")

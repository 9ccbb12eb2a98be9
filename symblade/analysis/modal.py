"""Blade -> matrices -> eigen-solver -> modal result."""
from __future__ import annotations

import math
import numbers
import warnings
from dataclasses import dataclass

import numpy as np

from . import guards, modes
from ..errors import InputError, SymbladeWarning
from ..fem import kernels, prolongation
from ..fem.assembly import BladeMatrices
from ..fem.blade import Blade
from ..fem.sections import blade_shear_flexible
from ..fem.stiffness import deformation_solver
from ..linalg import gyroscopic, threads
from ..linalg.banded import BandMatrix
from ..linalg.options import SolverOptions, resolve

DEFAULT_ORDER = 3
NODAL_COMPONENTS = ("axial", "lag", "lag_rotation", "flap", "flap_rotation", "twist")


@dataclass(frozen=True)
class ModalResult:
    """Lowest modes of the rotating blade.

    ``frequencies_hz``: ascending [Hz].  ``mode_shapes``: complex array (n_modes, n_nodes, 6), node 0
    at the clamped root, components NODAL_COMPONENTS = axial displacement of N [m], lag
    displacement of S [m], the section's lag rotation [rad], flap displacement of S [m], the
    flap rotation [rad], twist about S [rad] (the rotations are the slopes dv/dx, dw/dx where the
    sections are rigid in shear); mass-normalised (q^H M q = 1, M the mass matrix solved with),
    the largest DOF real and positive.

    ``labels``: "k. Kind" per mode (symblade.analysis.modes): the kind its dominant energy
    share, k from its shape (zero crossings of the kind's displacement + 1) where the modes of
    that kind give distinct, ascending ordinals, else its rank among them in frequency;
    ``label_sources`` says which, "shape" or "order", per mode.

    ``equilibrium_kind``: "undeformed" (the linear element about the straight blade) or
    "deformed" (the geometrically exact element about the steady state ``equilibrium``, a
    symblade.StaticEquilibrium; its ``vectors`` are the free nodal values (x, c) of that
    element, its ``mode_shapes`` the components at the pitch axis in the deformed section's
    axes, the slopes taken as the section rotations; ``order`` = 2, the element's degree).
    """

    blade: Blade
    rotor_speed_hz: float
    n_elements: int
    order: int
    frequencies_hz: np.ndarray
    mode_shapes: np.ndarray
    node_positions: np.ndarray
    method: str
    vectors: np.ndarray  # all global DOFs (n_dofs, n_modes), bubbles included
    participation: np.ndarray  # (n_modes, 4) shares (flap, lag, torsion, elongation), analysis.modes
    labels: tuple  # "1. Flap", "1. Lag", ... per mode
    label_sources: tuple = ()  # "shape" | "order" per mode: how each label's ordinal was found
    # the state the modes are linearised about: "undeformed" (the straight blade, pre-stressed)
    # or "deformed" (the geometrically exact steady state, then ``equilibrium`` holds it)
    equilibrium: object = None  # symblade.StaticEquilibrium for "deformed", else None
    equilibrium_kind: str = "undeformed"
    # lambda [1/s] of each mode (motion q exp(lambda t)) where the general solver found them:
    # Re the growth rate, rounding removed (symblade.linalg.gyroscopic.classify_eigenvalues:
    # i omega for a neutral mode, 0 for a rigid one); None from the Hermitian solvers (all
    # neutral, lambda = i omega)
    eigenvalues: np.ndarray | None = None


def system_matrices(matrices: BladeMatrices, rotor_speed_hz: float, coriolis: bool = True):
    """(M, G, K) of M q'' + G q' + K q = 0 at the rotor speed, each the sum of the declared
    matrices of its role (symblade.theory.equation): G = 2 Omega Dg (0 without Coriolis) plus
    any damping matrices."""
    omega = 2.0 * math.pi * rotor_speed_hz
    gyroscopic = matrices.gyroscopic(omega)
    if gyroscopic is None:
        gyroscopic = BandMatrix(np.zeros((matrices.n_dofs, 1)), skew=True)
    gyroscopic = gyroscopic * (1.0 if coriolis else 0.0)
    damping = matrices.damping(omega)
    if damping is not None:
        gyroscopic = gyroscopic.toarray() + damping.toarray()
    return matrices.mass(), gyroscopic, matrices.stiffness(omega)


METHODS = ("auto", "sparse", "dense", "general")
EQUILIBRIA = ("undeformed", "deformed")


def resolve_equilibrium(blade: Blade, equilibrium: str | None) -> str:
    """The state a solve linearises about: ``equilibrium`` as given ("undeformed" or
    "deformed"), or for None the default, "undeformed" for a straight blade and "deformed" for a
    blade with a reference axis (which only the geometrically exact element carries)."""
    if equilibrium is None:
        return "undeformed" if blade.axis is None else "deformed"
    if not isinstance(equilibrium, str) or equilibrium not in EQUILIBRIA:
        raise InputError(f"equilibrium must be one of {', '.join(EQUILIBRIA)} or None, got "
                         f"{equilibrium!r}")
    if equilibrium == "undeformed" and blade.axis is not None:
        raise InputError("equilibrium='undeformed' is the straight blade's linear element; a "
                         "blade with a reference axis (Blade.axis) is linearised about its "
                         "steady state: equilibrium='deformed' (the default for it)")
    return equilibrium


def _count(name: str, value) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise InputError(f"{name} must be a positive integer, got {value!r}")
    return int(value)


def check_arguments(blade, rotor_speed_hz, n_elements, n_modes, order, method, coriolis,
                    rotary_inertia=True) -> float:
    """Refuse arguments of the wrong kind with a message naming them; returns the speed [Hz]."""
    if not isinstance(blade, Blade):
        raise InputError(f"blade must be a symblade.Blade, got {type(blade).__name__}")
    if isinstance(rotor_speed_hz, bool) or not isinstance(rotor_speed_hz, numbers.Real):
        raise InputError(f"rotor_speed_hz must be a number [Hz], got {rotor_speed_hz!r}")
    if not math.isfinite(rotor_speed_hz):
        raise InputError(f"rotor_speed_hz must be finite, got {rotor_speed_hz!r}")
    _count("n_elements", n_elements)
    _count("n_modes", n_modes)
    kernels.element_module(order)  # one of the generated orders
    if method not in METHODS:
        raise InputError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    if not isinstance(coriolis, (bool, np.bool_)):
        raise InputError(f"coriolis must be True or False, got {coriolis!r}")
    if not isinstance(rotary_inertia, (bool, np.bool_)):
        raise InputError(f"rotary_inertia must be True or False, got {rotary_inertia!r}")
    return float(rotor_speed_hz)


def solve(blade: Blade, rotor_speed_hz: float = 0.0, n_elements: int = 64, n_modes: int = 18,
          order: int = DEFAULT_ORDER, method: str = "auto", coriolis: bool = True,
          options: SolverOptions | None = None, memory_limit=None,
          rotary_inertia: bool = True, equilibrium: str | None = None) -> ModalResult:
    """Lowest ``n_modes`` of the blade at ``rotor_speed_hz`` [Hz] with ``n_elements`` elements.

    ``equilibrium``: the state the motion is linearised about.  "undeformed": the straight
    blade, pre-stressed by the centrifugal field (the linear element of symblade.theory).
    "deformed": the steady state at the rotor speed (``symblade.static_equilibrium``), about
    which the geometrically exact beam is linearised (tangent stiffness, mass and Coriolis
    matrices of the deformed configuration; docs/statics.md); ``order`` and ``options``'
    nested iteration do not apply (its element is quadratic in every field), a clamped root
    and rotary inertia are required (a tip body is carried).  None (the default): "undeformed" for a
    straight blade, "deformed" for a blade with a reference axis (``Blade.axis``); the result's
    ``equilibrium_kind`` says which was used.

    ``order`` is the polynomial degree of the axial and twist fields (1 = GYRBLAD's linear
    element); ``method`` chooses the eigen-solver (see symblade.linalg.gyroscopic.solve_gyroscopic);
    ``coriolis=False`` drops the gyroscopic matrix, as codes like BModes do, to reproduce their
    numbers (the modes are then real up to a phase); ``rotary_inertia=False`` drops the rotary
    inertia of the bending rotations from the mass matrix (the matrix Mr; the torsional inertia
    stays), the Euler-Bernoulli beam of BModes and ElastoDyn at rest; the centrifugal and
    Coriolis terms of that inertia (in Kf and Dg, zero at rest) stay.  ``options``: the solvers' tolerances,
    limits and thread budget (symblade.SolverOptions; None: the defaults).  From
    ``options.nested_above`` elements on (order >= 2), the sparse solver starts from a coarser
    mesh's modes (nested iteration, see SolverOptions); the result's ``method`` names the solver
    that produced the modes.  ``memory_limit`` [bytes]: the budget of the solve, refused with an
    InputError stating the estimate beyond it (default: the environment variable
    SYMBLADE_MEMORY_LIMIT, else half the physical memory; see symblade.linalg.resources).
    """
    speed = check_arguments(blade, rotor_speed_hz, n_elements, n_modes, order, method, coriolis,
                            rotary_inertia)
    if resolve_equilibrium(blade, equilibrium) == "deformed":
        return _solve_about_deformed(blade, speed, n_elements, n_modes, method, coriolis,
                                     options, memory_limit, rotary_inertia)
    if not rotary_inertia and blade_shear_flexible(blade):
        # the rotations of a Timoshenko beam without rotary inertia carry no mass: they would
        # have to be condensed statically, which the solvers do not do
        raise InputError("rotary_inertia=False needs sections rigid in shear (no GA_flap, "
                         "GA_lag, no MatrixSection): without rotary inertia the section "
                         "rotations of a Timoshenko beam carry no mass")
    options = resolve(options)
    guards.check_speed(speed)
    guards.check_resources(blade, n_elements, n_modes, order, method, memory_limit)
    if method in ("dense", "general") and isinstance(n_elements, int) and \
            n_elements > options.accurate_elements:
        _warn_inaccurate(n_elements, method, options.accurate_elements)
    if not _nested(n_elements, n_modes, order, method, options):
        matrices = guards.checked_assemble(blade, n_elements, order)
        return solve_matrices(matrices.switched(rotary_inertia=rotary_inertia), blade, speed,
                              n_modes, method, coriolis, options=options, memory_limit=memory_limit)
    return _solve_nested(blade, speed, n_elements, n_modes, order, method, coriolis, options,
                         memory_limit, rotary_inertia)


def _solve_about_deformed(blade, speed, n_elements, n_modes, method, coriolis, options,
                          memory_limit, rotary_inertia):
    from . import deformed_modes

    if not rotary_inertia:
        # the geometrically exact section carries its rotary inertia by construction
        raise InputError("rotary_inertia=False is not available with equilibrium='deformed' "
                         "(the geometrically exact element has no switch for the rotary inertia)")
    check_deformed_arguments(blade, n_elements, n_modes, method, memory_limit)
    guards.check_speed(speed)
    return deformed_modes.solve_deformed(blade, speed, int(n_elements), int(n_modes), method,
                                         coriolis, options, memory_limit)


def check_deformed_arguments(blade, n_elements, n_modes, method="auto",
                             memory_limit=None) -> None:
    """What the modes about the deformed state need: a blade the statics carry, no more
    modes than free values, and memory for them (guards.check_deformed_resources)."""
    from ..fem import statics as fem_statics

    fem_statics.check_blade(blade)
    free_values = 12 * int(n_elements)  # two free nodes of six values per element
    if n_modes > free_values:
        raise InputError(f"n_modes={n_modes!r} is more than the {free_values} free values of "
                         f"n_elements={n_elements!r} about the deformed state")
    guards.check_deformed_resources(int(n_elements), int(n_modes), method, memory_limit)
    guards.check_deformed_mesh(int(n_elements))


def _warn_inaccurate(n_elements, method, accurate_elements):
    # a factorisation of K in nodal coordinates, whose condition number grows as n^4 for the
    # bending fields, costs digits of the lowest frequencies (docs/performance-notes.md)
    warnings.warn(f"n_elements={n_elements} with method={method!r}: above "
                  f"{accurate_elements} elements the condition number of the nodal stiffness "
                  "matrix (growing as n^4) spoils the lowest frequencies of the dense path "
                  "(2e-5 relative at 1024, 12 % at 10000 elements for the paper's blade); "
                  "the default sparse path solves in deformation coordinates and keeps them",
                  SymbladeWarning, stacklevel=3)


def _nested(n_elements, n_modes, order, method, options) -> bool:
    """Whether the fine mesh starts from a coarse mesh's modes: sparse path, order >= 2 (linear
    axial and twist elements converge as h^2, and their start needs as many blocks as Lanczos
    costs), fine enough, and few enough modes for the coarse mesh to resolve."""
    return method in ("auto", "sparse") and order != 1 and \
        isinstance(n_elements, (int, np.integer)) and n_elements >= options.nested_above and \
        4 * (n_modes + options.nested_guard) <= options.nested_coarse


def _solve_nested(blade, speed, n_elements, n_modes, order, method, coriolis, options,
                  memory_limit, rotary_inertia):
    """Nested iteration: the coarse mesh's modes, carried onto the fine mesh
    (symblade.fem.prolongation), start the sparse solver; the guard modes speed up the
    convergence of the highest wanted ones.  The coarse solve runs beside the fine mesh's
    assembly and factorisation (symblade.linalg.threads.background); the start waits for it."""
    with threads.background(options.threads) as background:
        coarse_solve = background.submit(solve, blade, speed, options.nested_coarse,
                                         n_modes + options.nested_guard, order, method, coriolis,
                                         options, memory_limit, rotary_inertia)
        matrices = guards.checked_assemble(blade, n_elements, order).switched(
            rotary_inertia=rotary_inertia)

        def start():
            coarse = coarse_solve.result()
            if not coarse.method.startswith("sparse"):  # K not positive definite: no start
                return None
            return (2.0 * math.pi * coarse.frequencies_hz,
                    prolongation.prolongate(coarse.vectors, coarse.node_positions, order,
                                            matrices.node_positions, matrices.root_free,
                                            matrices.shear_flexible))

        result = solve_matrices(matrices, blade, speed, n_modes, method, coriolis, start, options,
                                memory_limit)
        coarse = coarse_solve.result()
    if result.method == "sparse-block-krylov":
        agreement = np.abs(result.frequencies_hz / coarse.frequencies_hz[:n_modes] - 1.0)
        if agreement.max() > options.nested_agreement:
            # the coarse mesh is not converged for this blade (or lacks a mode): start afresh
            return solve_matrices(matrices, blade, speed, n_modes, method, coriolis,
                                  options=options, memory_limit=memory_limit)
    return result


def solve_matrices(matrices: BladeMatrices, blade: Blade, rotor_speed_hz: float, n_modes: int,
                   method: str = "auto", coriolis: bool = True, start=None,
                   options: SolverOptions | None = None, memory_limit=None) -> ModalResult:
    """``start``: approximate modes (omega [rad/s], q) for the sparse solver, see
    symblade.linalg.gyroscopic.solve_sparse; ``options``, ``memory_limit``: see solve."""
    options = resolve(options)
    with guards.finite_arithmetic(f"the system matrices at rotor_speed_hz={rotor_speed_hz!r}"):
        M, G, K = system_matrices(matrices, rotor_speed_hz, coriolis)
    guards.check_system(M, G, K, rotor_speed_hz)
    omega = 2.0 * math.pi * rotor_speed_hz
    if not isinstance(G, BandMatrix):  # a damping matrix: only the general solver carries it
        warnings.warn("the theory declares a damping matrix, which the gyroscopic solvers cannot "
                      "carry: solving with the general dense eigen-solver", SymbladeWarning,
                      stacklevel=3)
        method = "general"
    with threads.budget(options.threads):
        pairs = gyroscopic.solve_gyroscopic(M, G, K, n_modes, method,
                                            stiffness_solver=lambda: deformation_solver(matrices,
                                                                                        omega),
                                            start=start, options=options,
                                            memory_limit=memory_limit)
    guards.check_frequencies(pairs.omega, f"{matrices.n_elements} elements at "
                             f"rotor_speed_hz={rotor_speed_hz!r}")
    index = matrices.nodal_indices
    padded = np.vstack([pairs.vectors, np.zeros((1, pairs.vectors.shape[1]))])
    shapes = padded[index].transpose(2, 0, 1)  # root row index -1 -> zeros
    shares = modes.participation(pairs.vectors, K, matrices.dof_components)
    labels, sources = modes.label_modes(shares, shapes, matrices.node_positions,
                                        not matrices.shear_flexible)
    return ModalResult(blade=blade, rotor_speed_hz=rotor_speed_hz, n_elements=matrices.n_elements,
                       order=matrices.order, frequencies_hz=pairs.omega / (2.0 * math.pi),
                       mode_shapes=shapes, node_positions=matrices.node_positions,
                       method=pairs.method, vectors=pairs.vectors, participation=shares,
                       labels=tuple(labels), label_sources=tuple(sources),
                       eigenvalues=pairs.eigenvalues)

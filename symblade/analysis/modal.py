"""Blade -> matrices -> eigen-solver -> modal result."""
from __future__ import annotations

import math
import numbers
import warnings
from dataclasses import dataclass, replace

import numpy as np

from . import guards, modes
from ..errors import InputError, NotPositiveDefinite, SymbladeWarning
from ..fem import kernels, prolongation
from ..fem import steady_state as root_steady  # the hinged root's steady angles
from ..fem.assembly import BladeMatrices
from ..fem.kind_stiffness import kind_stiffness_matrices
from ..fem.blade import Blade
from ..fem.damping import blade_damping
from ..fem.damping_matrix import DampingMatrix
from ..fem.sections import blade_shear_flexible
from ..fem.stiffness import deformation_solver
from ..linalg import gyroscopic, threads
from ..linalg.banded import BandMatrix
from ..linalg.options import SolverOptions, resolve
from . import parallel_compile

DEFAULT_ORDER = 3
NODAL_COMPONENTS = ("axial", "lag", "lag_rotation", "flap", "flap_rotation", "twist")


@dataclass(frozen=True)
class ModalResult:
    """Lowest modes of the rotating blade.

    ``frequencies_hz``: the (damped) frequencies Im(lambda) / 2 pi [Hz] of the eigenvalues
    lambda = -zeta omega_n + i omega_n sqrt(1 - zeta^2), as HAWCStab2 reports them;
    ``natural_frequencies_hz``: the undamped natural frequencies |lambda| / 2 pi [Hz], ascending
    (the modes' order); ``damping_ratios``: zeta = -Re(lambda) / |lambda| (a fraction, not %);
    ``log_decrements``: 2 pi zeta / sqrt(1 - zeta^2), the logarithm of the ratio of successive
    amplitudes (infinite for an overdamped motion).  Without damping (Blade.damping None or
    zero) the ratios are zero and the damped and natural frequencies the same.  ``mode_shapes``: complex array (n_modes, n_nodes, 6), node 0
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
    natural_frequencies_hz: np.ndarray = None  # |lambda| / 2 pi; None: frequencies_hz (undamped)
    damping_ratios: np.ndarray = None  # -Re(lambda) / |lambda|; None: zeros (undamped)
    # lambda [1/s] of each mode (motion q exp(lambda t)) where the general or the damped solver
    # found them: Re the growth rate; the general solver's with their rounding removed
    # (symblade.linalg.gyroscopic.classify_eigenvalues: i omega neutral, 0 rigid); None from
    # the Hermitian solvers (all neutral, lambda = i omega)
    eigenvalues: np.ndarray | None = None

    def __post_init__(self):
        frequencies = np.asarray(self.frequencies_hz, dtype=float)
        if self.natural_frequencies_hz is None:
            object.__setattr__(self, "natural_frequencies_hz", frequencies)
        if self.damping_ratios is None:
            object.__setattr__(self, "damping_ratios", np.zeros_like(frequencies))

    @property
    def log_decrements(self) -> np.ndarray:
        """2 pi zeta / sqrt(1 - zeta^2) per mode (inf where zeta >= 1)."""
        return log_decrements(self.damping_ratios)

    @property
    def damped(self) -> bool:
        """Whether any mode has a damping ratio that is not zero."""
        return bool(np.any(self.damping_ratios != 0.0))

    def _mode_index(self, index) -> int:
        """The position of mode ``index``: an integer (0-based, negative from the highest) or
        a label of ``labels`` ("1. Flap"; case and surrounding blanks ignored) that one mode
        has."""
        count = len(self.frequencies_hz)
        if isinstance(index, str):
            wanted = " ".join(index.split()).casefold()
            matches = [k for k, label in enumerate(self.labels)
                       if " ".join(label.split()).casefold() == wanted]
            if len(matches) == 1:
                return matches[0]
            found = "modes " + ", ".join(str(k) for k in matches) if matches else "no mode"
            raise InputError(f"index {index!r}: {found} of this result has that label; its "
                             f"labels: {', '.join(self.labels)}")
        if isinstance(index, bool) or not isinstance(index, (int, np.integer)) or \
                not -count <= index < count:
            raise InputError(f"index must be an integer mode index 0..{count - 1} (0 the lowest "
                             f"mode) or a mode's label, got {index!r}")
        return int(index) % count

    def plot_mode(self, index, style: str = "components", title=None, amplitude=0.08):
        """A matplotlib figure of mode ``index`` (0-based, as ``frequencies_hz``, or a label of
        ``labels`` such as "1. Tors"); its axes are
        ``figure.axes``.  ``style`` "components": the real and imaginary parts of flap, lag,
        elongation and torsion along the span (symblade.reports.plots.plot_mode_components);
        "deformed": a 3-D drawing of the deformed blade, the largest displacement ``amplitude``
        x length (plot_deformed_mode).  The title names the mode, its label and how the label's
        ordinal was found."""
        from ..reports import plots

        index = self._mode_index(index)
        if style == "components":
            return plots.plot_mode_components(self, index, title=title)
        if style == "deformed":
            return plots.plot_deformed_mode(self, index, amplitude=amplitude, title=title)
        raise InputError(f"style must be 'components' or 'deformed', got {style!r}")

    def to_json(self) -> str:
        """The result as a JSON document (MODES_JSON_FORMAT): frequencies [Hz] (damped and
        natural) and damping ratios, labels and their sources, energy shares, the complex mode
        shapes (real and imaginary parts, components NODAL_COMPONENTS) at the nodes [m along the span], the rotor speed [Hz], the mesh, the
        solver and the equilibrium kind; the blade by its length, hub radius [m] and precone
        [deg] only.  Floats are written to the last digit; symblade.results.read_modes_json
        reads it back."""
        import json

        from .modes import COMPONENTS

        shapes = np.asarray(self.mode_shapes)
        sources = self.label_sources or ("",) * len(self.labels)
        document = {
            "format": MODES_JSON_FORMAT, "rotor_speed_hz": float(self.rotor_speed_hz),
            "n_elements": int(self.n_elements), "order": int(self.order), "method": self.method,
            "equilibrium_kind": self.equilibrium_kind,
            "blade": {"length_m": float(self.blade.length),
                      "hub_radius_m": float(self.blade.hub_radius),
                      "precone_deg": float(self.blade.precone_deg)},
            "components": list(NODAL_COMPONENTS), "shares": list(COMPONENTS),
            "node_positions_m": [float(x) for x in self.node_positions],
            "modes": [{"frequency_hz": float(f), "natural_frequency_hz": float(natural),
                       "damping_ratio": float(ratio), "label": label, "label_source": source,
                       "participation": [float(v) for v in shares],
                       "shape_real": shape.real.tolist(), "shape_imag": shape.imag.tolist()}
                      for f, natural, ratio, label, source, shares, shape in
                      zip(self.frequencies_hz, self.natural_frequencies_hz, self.damping_ratios,
                          self.labels, sources, self.participation, shapes)]}
        return json.dumps(document, indent=1)

    def save(self, path, overwrite: bool = False) -> None:
        """Write ``to_json()`` to ``path``, atomically (symblade.files.atomic_output: a file
        that exists is replaced only with ``overwrite``)."""
        from ..files import atomic_output

        text = self.to_json()
        with atomic_output(path, overwrite) as temporary:
            with open(temporary, "w") as handle:
                handle.write(text + "\n")


# The "format" field of ModalResult.to_json's document (and the version of its layout).
MODES_JSON_FORMAT = "symblade modes json 1"


def log_decrements(damping_ratios) -> np.ndarray:
    """The logarithmic decrement 2 pi zeta / sqrt(1 - zeta^2) of damping ratios zeta (inf for
    zeta >= 1, an overdamped motion)."""
    zeta = np.asarray(damping_ratios, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(zeta < 1.0, 2.0 * np.pi * zeta / np.sqrt(np.maximum(1.0 - zeta**2, 0.0)),
                        np.inf)


def frequencies_of(eigenvalues) -> tuple:
    """(damped frequencies Im / 2 pi [Hz], natural frequencies |lambda| / 2 pi [Hz], damping
    ratios -Re / |lambda|, 0 for a rigid mode's lambda = 0) of eigenvalues lambda [1/s]."""
    eigenvalues = np.asarray(eigenvalues, dtype=complex)
    magnitude = np.abs(eigenvalues)
    ratios = -eigenvalues.real / np.where(magnitude > 0.0, magnitude, 1.0)
    return np.abs(eigenvalues.imag) / (2.0 * math.pi), magnitude / (2.0 * math.pi), ratios


def system_matrices(matrices: BladeMatrices, rotor_speed_hz: float, coriolis: bool = True,
                    declared_damping: bool = True):
    """(M, G, K) of M q'' + G q' + K q = 0 at the rotor speed, each the sum of the declared
    matrices of its role (symblade.theory.equation): G = 2 Omega Dg (0 without Coriolis) plus
    (``declared_damping``) the theory's damping matrices, if any is not zero."""
    omega = 2.0 * math.pi * rotor_speed_hz
    gyroscopic = matrices.gyroscopic(omega)
    if gyroscopic is None:
        gyroscopic = BandMatrix(np.zeros((matrices.n_dofs, 1)), skew=True)
    if not coriolis:
        gyroscopic = gyroscopic * 0.0
    damping = declared_damping_matrix(matrices, omega) if declared_damping else None
    if damping is not None:
        gyroscopic = gyroscopic.toarray() + damping.toarray()
    stiffness = matrices.stiffness(omega)
    if omega != 0.0:
        guards.check_centrifugal_scale(matrices, rotor_speed_hz, stiffness)
    return matrices.mass(), gyroscopic, stiffness


def declared_damping_matrix(matrices: BladeMatrices, omega: float) -> BandMatrix | None:
    """The theory's damping matrices (role "damping") at the circular rotor speed, None where
    the theory declares none or they are all zero for this blade (a coefficient zero)."""
    damping = matrices.damping(omega)
    return None if damping is None or not np.any(damping.upper) else damping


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
    try:
        finite = math.isfinite(rotor_speed_hz)
    except OverflowError:  # an integer past the range of double precision
        finite = False
    if not finite:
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
          rotary_inertia: bool = True, equilibrium: str | None = None,
          steady_state=None) -> ModalResult:
    """Lowest ``n_modes`` of the blade at ``rotor_speed_hz`` [Hz] with ``n_elements`` elements.

    ``steady_state``: a symblade RotorSteadyState (symblade.rotor_steady_state): the modes
    about that aeroelastic steady state, its pitched blade on its mesh (``n_elements`` must be
    the state's, ``rotor_speed_hz`` its rotor speed; ``blade`` the blade it was solved for),
    the tangent with the follower-load stiffness of the steady aerodynamic loads (they turn
    with the sections; not symmetric, so the state-space solver), structural damping carried;
    no aerodynamic damping or unsteady aerodynamics (symblade.analysis.aeroelastic_modes).
    Implies equilibrium "deformed".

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
    A small solve whose kernels are not compiled yet runs them as Python, on one thread, while
    a background process compiles them (symblade.analysis.parallel_compile.first_solve): the
    same results to rounding.
    """
    speed = check_arguments(blade, rotor_speed_hz, n_elements, n_modes, order, method, coriolis,
                            rotary_inertia)
    if steady_state is not None:
        return _solve_about_steady_state(blade, speed, n_elements, n_modes, method, coriolis,
                                         options, memory_limit, rotary_inertia, equilibrium,
                                         steady_state)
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
    if not _nested(n_elements, n_modes, order, method, options) or \
            blade_damping(blade) is not None:
        arguments = dict(blade=blade, rotor_speed_hz=speed, n_elements=n_elements,
                         n_modes=n_modes, order=order, method=method, coriolis=coriolis,
                         options=options, memory_limit=memory_limit,
                         rotary_inertia=rotary_inertia, equilibrium="undeformed")
        with parallel_compile.first_solve(arguments, guards.n_dofs(blade, n_elements, order)) \
                as uncompiled:
            if uncompiled:  # (Python kernels hold the GIL: a second thread would only wait)
                options = replace(options, threads=1)
            matrices = guards.checked_assemble(root_steady.steady_blade(blade, speed),
                                               n_elements, order)
            return solve_matrices(matrices.switched(rotary_inertia=rotary_inertia), blade,
                                  speed, n_modes, method, coriolis, options=options,
                                  memory_limit=memory_limit)
    return _solve_nested(blade, speed, n_elements, n_modes, order, method, coriolis, options,
                         memory_limit, rotary_inertia)


def _solve_about_deformed(blade, speed, n_elements, n_modes, method, coriolis, options,
                          memory_limit, rotary_inertia):
    from . import deformed_modes

    if not rotary_inertia:
        # the geometrically exact section carries its rotary inertia by construction
        raise InputError("rotary_inertia=False is not available with equilibrium='deformed' "
                         "(the geometrically exact element has no switch for the rotary inertia)")
    free_values = check_deformed_arguments(blade, n_elements, n_modes, method, memory_limit)
    guards.check_speed(speed)
    arguments = dict(blade=blade, rotor_speed_hz=speed, n_elements=n_elements, n_modes=n_modes,
                     method=method, coriolis=coriolis, options=options,
                     memory_limit=memory_limit, equilibrium="deformed")
    with parallel_compile.first_solve(arguments, free_values, deformed=True) as uncompiled:
        if uncompiled:  # (Python kernels hold the GIL: a second thread would only wait)
            options = replace(resolve(options), threads=1)
        return deformed_modes.solve_deformed(blade, speed, int(n_elements), int(n_modes),
                                             method, coriolis, options, memory_limit)


def _solve_about_steady_state(blade, speed, n_elements, n_modes, method, coriolis, options,
                              memory_limit, rotary_inertia, equilibrium, steady_state):
    from . import aeroelastic_modes

    if equilibrium not in (None, "deformed"):
        raise InputError(f"steady_state= gives the modes about the deformed aeroelastic steady "
                         f"state; equilibrium={equilibrium!r} contradicts it (give None or "
                         f"'deformed')")
    if not rotary_inertia:
        raise InputError("rotary_inertia=False is not available about a steady state (the "
                         "geometrically exact element has no switch for the rotary inertia)")
    aeroelastic_modes.check_state(steady_state, speed, n_elements, blade)
    check_deformed_arguments(steady_state.blade, n_elements, n_modes, method, memory_limit)
    guards.check_speed(speed)
    return aeroelastic_modes.solve_about_steady_state(steady_state, speed, int(n_elements),
                                                      int(n_modes), method, coriolis, options,
                                                      memory_limit)


def check_deformed_arguments(blade, n_elements, n_modes, method="auto",
                             memory_limit=None) -> int:
    """What the modes about the deformed state need: a blade the statics carry, no more
    modes than free values, and memory for them (guards.check_deformed_resources); returns the
    count of free values."""
    from ..fem import statics as fem_statics

    fem_statics.check_blade(blade)
    free_values = 12 * int(n_elements)  # two free nodes of six values per element
    if n_modes > free_values:
        raise InputError(f"n_modes={n_modes!r} is more than the {free_values} free values of "
                         f"n_elements={n_elements!r} about the deformed state")
    guards.check_deformed_resources(int(n_elements), int(n_modes), method, memory_limit)
    guards.check_deformed_mesh(int(n_elements), blade)
    return free_values


def _warn_inaccurate(n_elements, method, accurate_elements):
    # a factorisation of K in nodal coordinates, whose condition number grows as n^4 for the
    # bending fields, costs digits of the lowest frequencies (docs/performance-notes.md)
    warnings.warn(f"n_elements={n_elements} with method={method!r}: above "
                  f"{accurate_elements} elements the condition number of the nodal stiffness "
                  "matrix (growing as n^4) spoils the lowest frequencies of the dense path "
                  "(2e-5 relative at 1024, 12 % at 10000 elements for the paper's blade); "
                  "the default sparse path solves in deformation coordinates and keeps them",
                  SymbladeWarning, stacklevel=3)


def declares_damping() -> bool:
    """The theory declares a damping matrix (a MatrixTerm of role "damping"; none in the
    shipped theory): whether it is zero for a blade, its assembled matrices tell
    (declared_damping_matrix)."""
    return any(term["role"] == "damping" for term in kernels.declarations().MATRICES)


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
    assembly and factorisation (symblade.linalg.threads.background); the start waits for it.
    A damping term of the theory that is not zero for the blade sends the solve to the damped
    (state-space) solver, which takes no start: the fine mesh is then assembled first and
    solved alone, no coarse mesh's modes computed."""
    def assembled():
        return guards.checked_assemble(root_steady.steady_blade(blade, speed), n_elements,
                                       order).switched(rotary_inertia=rotary_inertia)

    matrices = None
    if declares_damping():
        matrices = assembled()
        if declared_damping_matrix(matrices, 2.0 * math.pi * speed) is not None:
            return solve_matrices(matrices, blade, speed, n_modes, method, coriolis,
                                  options=options, memory_limit=memory_limit)
    with threads.background(options.threads) as background:
        coarse_solve = background.submit(solve, blade, speed, options.nested_coarse,
                                         n_modes + options.nested_guard, order, method, coriolis,
                                         options, memory_limit, rotary_inertia)
        if matrices is None:
            matrices = assembled()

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
                   options: SolverOptions | None = None, memory_limit=None,
                   indefinite: str = "general") -> ModalResult:
    """``start``: approximate modes (omega [rad/s], q) for the sparse solver, see
    symblade.linalg.gyroscopic.solve_sparse; ``options``, ``memory_limit``: see solve;
    ``indefinite``: a stiffness that is not positive definite goes to the general solver
    ("general") or raises NotPositiveDefinite ("raise"; see gyroscopic.solve_gyroscopic).

    A blade with damping (Blade.damping, symblade.fem.damping; or a damping matrix of the
    theory that is not zero for it) is solved by the sparse state-space solver
    (symblade.linalg.state_space; "general": the dense companion form); without, by the
    gyroscopic solvers, untouched by the damping's existence."""
    options = resolve(options)
    omega = 2.0 * math.pi * rotor_speed_hz
    with guards.finite_arithmetic(f"the system matrices at rotor_speed_hz={rotor_speed_hz!r}"):
        M, G, K = system_matrices(matrices, rotor_speed_hz, coriolis, declared_damping=False)
        damping = _damping(matrices, blade, omega)
    guards.check_system(M, G, K, rotor_speed_hz)
    eigenvalues = None
    with threads.budget(options.threads):
        if damping is None:
            pairs = gyroscopic.solve_gyroscopic(M, G, K, n_modes, method,
                                                stiffness_solver=lambda: deformation_solver(
                                                    matrices, omega),
                                                start=start, options=options,
                                                memory_limit=memory_limit, indefinite=indefinite)
        else:
            pairs = _solve_damped(matrices, M, G, damping, K, n_modes, method, omega, options,
                                  memory_limit)
            eigenvalues = pairs.eigenvalues
    guards.check_frequencies(pairs.omega, f"{matrices.n_elements} elements at "
                             f"rotor_speed_hz={rotor_speed_hz!r}")
    index = matrices.nodal_indices
    padded = np.vstack([pairs.vectors, np.zeros((1, pairs.vectors.shape[1]))])
    shapes = padded[index].transpose(2, 0, 1)  # root row index -1 -> zeros
    shares = modes.participation(pairs.vectors, K, matrices.dof_components,
                                 kind_stiffness_matrices(matrices))
    labels, sources = modes.label_modes(shares, shapes, matrices.node_positions,
                                        not matrices.shear_flexible)
    if eigenvalues is None:
        frequencies, natural, ratios = pairs.omega / (2.0 * math.pi), None, None
    else:
        frequencies, natural, ratios = frequencies_of(eigenvalues)
    return ModalResult(blade=blade, rotor_speed_hz=rotor_speed_hz, n_elements=matrices.n_elements,
                       order=matrices.order, frequencies_hz=frequencies,
                       mode_shapes=shapes, node_positions=matrices.node_positions,
                       method=pairs.method, vectors=pairs.vectors, participation=shares,
                       labels=tuple(labels), label_sources=tuple(sources),
                       natural_frequencies_hz=natural, damping_ratios=ratios,
                       eigenvalues=pairs.eigenvalues)


class _VelocityMatrix:
    """D = G + C of the damped problem: its band parts (the skew G, alpha M, the theory's
    damping) as one band operator, the strain damping in deformation coordinates
    (symblade.fem.damping_matrix); ``toarray`` for the dense solver."""

    def __init__(self, parts):
        from ..linalg.state_space import BandOperator

        self.strain = [p for p in parts if isinstance(p, DampingMatrix)]
        bands = [p for p in parts if not isinstance(p, DampingMatrix)]
        bands += [p.mass * p.alpha for p in self.strain if p.alpha]
        self.bands = BandOperator(bands)
        self.shape = self.bands.shape

    @property
    def band_part(self):
        """The band parts' sum (symblade.linalg.state_space pairs its product with M's)."""
        return self.bands

    def remainder(self, x):
        """The strain damping's product (None without): D x = band_part @ x + remainder(x)."""
        total = None
        for part in self.strain:
            total = part.strain_times(x) if total is None else total + part.strain_times(x)
        return total

    def __matmul__(self, x):
        rest = self.remainder(x)
        return self.bands @ x if rest is None else self.bands @ x + rest

    def toarray(self):
        return self.bands.toarray() + sum(part.strain.toarray() for part in self.strain)


def _damping(matrices: BladeMatrices, blade: Blade, omega: float):
    """The damping matrices of the solve (the blade's and the theory's), None without any."""
    from ..fem.damping_matrix import damping_matrix

    parts = [damping_matrix(blade, matrices), declared_damping_matrix(matrices, omega)]
    return [p for p in parts if p is not None] or None


def _solve_damped(matrices, M, G, damping, K, n_modes, method, omega, options, memory_limit):
    """damped_pairs with the solves by K in deformation coordinates (a sparse LU of K where K
    is not positive definite, past a divergence)."""
    try:
        solver = deformation_solver(matrices, omega)
    except NotPositiveDefinite:
        solver = None
    return damped_pairs(M, [G, *damping], K, n_modes, method, solver, options, memory_limit)


def damped_pairs(M, velocity_parts, K, n_modes, method, stiffness_solver=None, options=None,
                 memory_limit=None) -> gyroscopic.Eigenpairs:
    """Eigen-pairs (omega = |lambda|, with the eigenvalues lambda) of M q'' + D q' + K q = 0,
    D the sum of ``velocity_parts`` (BandMatrix terms and DampingMatrix): the sparse
    state-space solver (``stiffness_solver``: its solves by K, else K factorised), or the dense
    companion form for method "general" and, with "auto", systems too small for a Krylov
    method; "dense" (the undamped Hermitian reduction) is refused."""
    from ..linalg import state_space

    if method == "dense":
        raise InputError("method='dense' is the Hermitian reduction of the undamped gyroscopic "
                         "problem and cannot carry damping: solve a damped blade with "
                         "method='auto', 'sparse' or 'general'")
    velocity = _VelocityMatrix(velocity_parts)
    n = K.shape[0]
    if method == "general" or (method == "auto" and 2 * n <= 4 * n_modes + 20):
        return gyroscopic.solve_general(M, velocity.toarray(), K, n_modes, options,
                                        reason="the damped blade is solved by the general dense "
                                               "eigen-solver", memory_limit=memory_limit)
    pairs = state_space.solve_state_space(M, velocity, K, n_modes, stiffness_solver, options)
    return gyroscopic.Eigenpairs(np.abs(pairs.eigenvalues), pairs.vectors, pairs.method,
                                 pairs.eigenvalues)

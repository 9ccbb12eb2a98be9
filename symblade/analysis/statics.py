"""``static_equilibrium``: the geometrically nonlinear static deflection of a clamped blade.

The blade is a geometrically exact (Simo-Reissner) beam along its pitch axis
(symblade.theory.statics): strains ``Gamma = R^T x' - e1``, ``kappa = axial(R^T R')`` in the
section frame, strain energy ``1/2 e^T C e`` with the section's 6x6 stiffness C at the pitch
axis, rotations by Gibbs parameters (below 180 deg), three-node quadratic elements on the
reduced two-point Gauss rule; Newton's method with load stepping (symblade.fem.statics).
"""
from __future__ import annotations

import math
import numbers
import warnings
from dataclasses import dataclass, field

import numpy as np

from . import guards
from ..errors import InputError, SymbladeWarning
from ..fem import statics as fem_statics
from ..fem.blade import Blade
from . import guards


@dataclass(frozen=True)
class StaticEquilibrium:
    """The deformed blade, node by node from root to tip (3-node elements: 2 n_elements + 1
    nodes).  Blade frame: x radial (span), y lag, z flap; lengths in m from the undeformed root's
    pitch axis.

    ``span``: the nodes' arc lengths along the undeformed axis; ``node_positions`` (n_nodes, 3):
    the deformed positions of the pitch axis; ``displacements``: node_positions minus the
    undeformed ones ((span, 0, 0) for a straight blade, the reference axis at the nodes' arc
    lengths otherwise);
    ``rotations`` (n_nodes, 3): rotation vectors (angle [rad] times unit axis, blade frame) of the
    sections relative to their undeformed orientation; ``gibbs`` the rotation parameters
    c = 2 tan(angle / 2) axis the solver uses.

    ``cutting_forces`` (n_nodes, 6): (n_x, n_y, n_z, m_x, m_y, m_z) in the blade frame, the force
    [N] and the moment [N m] about the deformed pitch axis point that the part outboard of a
    section exerts on the part inboard (tension positive); ``section_forces`` the same in the
    section frame of the deformed section (N, Q_eta, Q_zeta, M_x, M_eta, M_zeta) = C e.  Both come
    from the constitutive law at the reduced Gauss points, linear within an element and averaged
    at shared nodes (second-order accurate in the element length; exact for constant resultants).
    ``root_reaction`` (6): force and moment (about the root) of the clamp on the blade, from the
    discrete equilibrium (exact for the discrete solution).

    ``load_factors``: the load factor of every load step tried (a failed step is halved);
    ``residual_norms``: per step, the residual norm [N, N m mixed] before each Newton iteration;
    ``converged_steps``: per step, whether it converged.  ``warm_start``: the first step was
    Newton's method at the full load from given nodal values (``equilibrium_of``'s
    ``initial``, e.g. a neighbouring rotor speed's equilibrium); when it did not converge
    (``converged_steps[0]`` False) the load stepping followed (symblade.fem.statics.solve).
    ``loads``: the symblade.fem.statics.StaticLoads of this equilibrium.  A solve repeated
    with the same blade, mesh, loads and start finds the equilibrium kept
    (symblade.fem.statics.EQUILIBRIA, bit for bit what Newton's method gives again) and
    reports the load steps and residuals of the solve that found it.

    ``stable``: whether the tangent (the Hessian of the potential, its symmetric part with a
    dead tip moment) is positive definite at the equilibrium; ``negative_tangent_eigenvalues``
    counts the directions in which the energy falls, ``smallest_tangent_eigenvalue`` is the
    smallest eigenvalue, in the mixed units of the nodal values (N/m, N m per rotation
    parameter squared): its sign, not its size, is independent of the parametrisation.  An
    unstable equilibrium (a buckled state, e.g. axial compression above the buckling load,
    found on the straight path) is returned with a SymbladeWarning naming the loads; a
    neighbouring equilibrium of lower energy exists.  Under a dead tip moment, which is not
    conservative in three dimensions (the tangent is not symmetric), the energy does not decide
    the stability: ``stable`` is None, the count and the smallest eigenvalue are those of the
    tangent's symmetric part.
    """

    span: np.ndarray
    node_positions: np.ndarray
    displacements: np.ndarray
    rotations: np.ndarray
    gibbs: np.ndarray
    cutting_forces: np.ndarray
    section_forces: np.ndarray
    root_reaction: np.ndarray
    load_factors: tuple
    residual_norms: tuple
    converged_steps: tuple
    n_elements: int
    warm_start: bool = False
    loads: fem_statics.StaticLoads | None = None
    # the tangent (Hessian of the potential, with the dead tip loads' Jacobian) at the
    # equilibrium, general band storage of symblade.fem.statics; None where not kept
    tangent: np.ndarray | None = field(default=None, repr=False)
    # the tangent's inertia (symblade.fem.statics.tangent_inertia): stable when it is positive
    # definite (None: a dead tip moment, not conservative), how many eigenvalues are negative
    stable: bool | None = True
    negative_tangent_eigenvalues: int = 0

    @property
    def tip_position(self) -> np.ndarray:
        return self.node_positions[-1]

    @property
    def smallest_tangent_eigenvalue(self) -> float:
        """The smallest eigenvalue of the tangent's symmetric part (symblade.fem.statics
        .smallest_eigenvalue, computed on each call; NaN without the tangent)."""
        if self.tangent is None:
            return math.nan
        return fem_statics.smallest_eigenvalue(self.tangent)

    @property
    def iterations(self) -> int:
        """Newton iterations over all load steps."""
        return sum(len(r) - 1 for r in self.residual_norms)

    def rotation_matrices(self) -> np.ndarray:
        """(n_nodes, 3, 3): R of every node (blade-frame components), from the Gibbs parameters."""
        return fem_statics.rotation_matrices(self.gibbs)


def _vector(name: str, value) -> np.ndarray:
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"static_equilibrium: {name} must be three numbers, got {value!r}") \
            from None
    except OverflowError:  # an integer past the range of double precision
        array = np.full(3, math.inf)
    if array.shape != (3,):
        raise InputError(f"static_equilibrium: {name} must be three numbers (x, y, z), got "
                         f"{value!r}")
    if not np.all(np.isfinite(array)):
        raise InputError(f"static_equilibrium: {name} must be finite, got {value!r}")
    return array


def _distributed(value, model) -> np.ndarray | None:
    """The distributed force at the Gauss points (n_elements, 2, 3): from a callable of the span
    position s [m] returning (f_x, f_y, f_z) [N/m], or from an array (n_nodes, 3) of nodal values
    interpolated quadratically within each element."""
    if value is None:
        return None
    from ..fem import kernels

    if callable(value):
        out = np.empty(model.gauss_span.shape + (3,))
        for index in np.ndindex(model.gauss_span.shape):
            s = float(model.gauss_span[index])
            out[index] = _vector(f"distributed_load({s:.6g})", value(s))
        return out
    try:
        nodal = np.asarray(value, dtype=float)
    except OverflowError:
        raise InputError("static_equilibrium: distributed_load must be finite (it holds an "
                         "integer past the range of double precision)") from None
    except (TypeError, ValueError):
        raise InputError("static_equilibrium: distributed_load must be a callable of the span "
                         f"position or an array (n_nodes, 3), got {value!r}") from None
    if nodal.shape != (model.n_nodes, 3):
        raise InputError(f"static_equilibrium: distributed_load as an array must have one row "
                         f"(f_x, f_y, f_z) per node, shape ({model.n_nodes}, 3) for "
                         f"{model.n_elements} elements, got shape {nodal.shape}")
    if not np.all(np.isfinite(nodal)):
        raise InputError("static_equilibrium: distributed_load must be finite")
    shape = kernels.statics_module().SHAPE_VALUES  # [Gauss point, node]
    elements = np.stack([nodal[0:-1:2], nodal[1::2], nodal[2::2]], axis=1)  # (e, node, 3)
    return np.einsum("qa,ead->eqd", shape, elements)


def static_equilibrium(blade: Blade, rotor_speed_hz: float = 0.0, n_elements: int = 64,
                       tip_force=(0.0, 0.0, 0.0), tip_moment=(0.0, 0.0, 0.0),
                       distributed_load=None, gravity=None,
                       memory_limit=None) -> StaticEquilibrium:
    """The static equilibrium of the clamped blade under dead loads and the centrifugal field.

    Loads, all in the (rotating) blade frame: ``tip_force`` [N] at the tip's pitch axis and
    ``tip_moment`` [N m], both dead (fixed in direction); ``distributed_load`` [N/m] at the pitch
    axis, dead: a callable ``f(s) -> (f_x, f_y, f_z)`` of the undeformed span position s [m] or an
    array (2 n_elements + 1, 3) of nodal values; ``gravity`` [m/s^2] acting on the mass (at the
    centre of gravity); the centrifugal field of ``rotor_speed_hz`` about the rotor axis (+z,
    tilted by the blade's precone) at the deformed positions of the mass, hub radius included.

    ``memory_limit`` [bytes]: the budget, refused at once with an InputError stating the
    estimate beyond it (default: the environment variable SYMBLADE_MEMORY_LIMIT, else half the
    physical memory; symblade.analysis.guards.check_statics_resources).

    Raises symblade.StaticsNotConverged (a NotConverged) when Newton's method fails with the load
    step halved down to symblade.fem.statics.MIN_LOAD_STEP, e.g. when a section would turn by
    180 deg or more.
    """
    if not isinstance(blade, Blade):
        raise InputError(f"static_equilibrium: blade must be a symblade.Blade, got "
                         f"{type(blade).__name__}")
    fem_statics.check_blade(blade)
    if isinstance(n_elements, bool) or not isinstance(n_elements, numbers.Integral) or \
            n_elements < 1:
        raise InputError(f"static_equilibrium: n_elements must be a positive integer, got "
                         f"{n_elements!r}")
    try:
        finite = not isinstance(rotor_speed_hz, bool) and \
            isinstance(rotor_speed_hz, numbers.Real) and math.isfinite(rotor_speed_hz)
    except OverflowError:  # an integer past the range of double precision
        finite = False
    if not finite:
        raise InputError(f"static_equilibrium: rotor_speed_hz must be a finite number, got "
                         f"{rotor_speed_hz!r}")
    guards.check_speed(float(rotor_speed_hz))  # (2 pi Omega)^2 within double precision
    guards.check_statics_resources(int(n_elements), memory_limit)
    model = fem_statics.build_model(blade, int(n_elements))
    loads = fem_statics.StaticLoads(
        rotor_speed_squared=(2.0 * math.pi * float(rotor_speed_hz)) ** 2,
        gravity=np.zeros(3) if gravity is None else _vector("gravity", gravity),
        tip_force=_vector("tip_force", tip_force), tip_moment=_vector("tip_moment", tip_moment),
        distributed=_distributed(distributed_load, model))
    return equilibrium_of(model, loads)


def equilibrium_nodes(equilibrium: StaticEquilibrium) -> np.ndarray:
    """(n_nodes, 6): the solver's nodal values (position of B, Gibbs parameters)."""
    return np.column_stack([equilibrium.node_positions, equilibrium.gibbs])


def equilibrium_of(model, loads, initial: StaticEquilibrium | None = None,
                   before: StaticEquilibrium | None = None) -> StaticEquilibrium:
    """The StaticEquilibrium of a statics model (symblade.fem.statics.build_model) under the
    loads (symblade.fem.statics.StaticLoads); ``initial``: an equilibrium of the same mesh to
    start Newton's method from (a warm start, see symblade.fem.statics.solve; if its loads are
    proportional to these, the load steps go on from it when the first Newton solve fails).
    ``before``: with ``initial``, the equilibrium before it on a path of proportional loads (a
    fan's speed before the previous one): Newton's method then starts from the secant
    extrapolation of the two to these loads (symblade.fem.statics.secant_prediction), the load
    steps still from ``initial``; ignored where the loads are not proportional."""
    start = factor = predicted = None
    for name, given in (("initial", initial), ("before", before)):
        if given is None:
            continue
        if not isinstance(given, StaticEquilibrium):
            raise InputError(f"{name} must be a symblade.StaticEquilibrium, got "
                             f"{type(given).__name__}")
        if given.n_elements != model.n_elements:
            raise InputError(f"{name} is an equilibrium of {given.n_elements} elements, the "
                             f"model has n_elements={model.n_elements}")
    if before is not None and initial is None:
        raise InputError("before (the equilibrium before initial on a path of loads) needs "
                         "initial, the equilibrium it extrapolates with")
    if initial is not None:
        start = equilibrium_nodes(initial)
        if initial.loads is not None:
            factor = fem_statics.proportional_factor(initial.loads, loads)
        if before is not None and before.loads is not None and factor is not None:
            before_factor = fem_statics.proportional_factor(before.loads, loads)
            if before_factor is not None and before_factor != factor:
                predicted = fem_statics.secant_prediction(equilibrium_nodes(before),
                                                          before_factor, start, factor)
    nodes, history = fem_statics.solve(model, loads, start, factor, predicted)
    forces = fem_statics.resultants(model, nodes, loads)
    state = history[-1].linearisation if history and history[-1].load_factor == 1.0 else None
    if state is None:  # unloaded: the straight blade, no Newton step
        state = fem_statics.linearise(model, nodes, model.loaded_table(loads, 1.0), loads, 1.0)
    c = nodes[:, 3:]
    size = np.linalg.norm(c, axis=1)
    angle = 2.0 * np.arctan(size / 2.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        axis_scale = np.where(size > 0.0, angle / np.where(size > 0.0, size, 1.0), 1.0)
    positions = nodes[:, :3].copy()
    negative = fem_statics.tangent_inertia(state.band)
    # a dead moment is not conservative in three dimensions (its load stiffness is not
    # symmetric): the energy criterion does not decide the stability then
    conservative = not np.any(loads.tip_moment)
    if negative and conservative:
        warnings.warn(f"unstable equilibrium: {describe_loads(loads)} on {model.n_elements} "
                      f"elements: the tangent has {negative} negative eigenvalue"
                      f"{'s' if negative > 1 else ''} (smallest "
                      f"{fem_statics.smallest_eigenvalue(state.band):.4g}), the energy falls "
                      "away from this state (buckled: e.g. axial compression above the buckling "
                      "load, the straight path followed); StaticEquilibrium.stable is False and "
                      "modes about it include growing ones", SymbladeWarning, stacklevel=3)
    return StaticEquilibrium(
        span=model.span.copy(), node_positions=positions,
        displacements=positions - model.reference_positions,
        rotations=c * axis_scale[:, None], gibbs=c.copy(), cutting_forces=forces[:, :6],
        section_forces=forces[:, 6:], root_reaction=state.root.copy(),
        load_factors=tuple(s.load_factor for s in history),
        residual_norms=tuple(tuple(s.residual_norms) for s in history),
        converged_steps=tuple(s.converged for s in history), n_elements=int(model.n_elements),
        warm_start=bool(history) and history[0].warm_start, loads=loads, tangent=state.band,
        stable=(not negative) if conservative else None, negative_tangent_eigenvalues=negative)


def describe_loads(loads: fem_statics.StaticLoads) -> str:
    """The loads by the names of static_equilibrium's arguments, those that are not zero."""
    speed = math.sqrt(loads.rotor_speed_squared) / (2.0 * math.pi)
    parts = [f"rotor_speed_hz={speed:.6g}"]
    for name in ("gravity", "tip_force", "tip_moment"):
        value = getattr(loads, name)
        if np.any(value):
            parts.append(f"{name}=({', '.join(f'{v:.6g}' for v in value)})")
    if loads.distributed is not None and np.any(loads.distributed):
        parts.append("a distributed_load")
    return ", ".join(parts)

"""Geometrically nonlinear statics of the clamped blade: assembly and Newton's method.

The potential and its derivatives come from the generated kernels of symblade.theory.statics
(a Simo-Reissner beam with Gibbs rotation parameters, three-node quadratic elements on the
reduced two-point Gauss rule).  Here: the station table (sections at the Gauss points, their 6x6
stiffness C, mass constants and loads), the assembly of gradient and tangent into band storage,
the dead tip loads, and Newton's method with load stepping.

Unknowns: per node the deformed position (x, y, z) of the pitch axis point B [m, from the
undeformed root] and the Gibbs parameters (c_x, c_y, c_z) of the section rotation relative to
its undeformed orientation, node by node root to tip; the root node is clamped (x = 0, c = 0).
The undeformed positions are those of the blade's reference axis (straight along x without
one), its section frames Lambda0 (symblade.fem.axis) and the element's interpolated tangent
are the reference of the strains (symblade.theory.statics, S1).  Nodes 2e, 2e + 1, 2e + 2 belong to
element e, so the tangent is a band of half-width 17.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import cached_property

import numpy as np
import scipy.linalg

from ..kernel_cache import njit
from ..linalg.band_lapack import band_cholesky_solve
from . import kernels, quadrature, sections
from .axis import section_frames
from .blade import Blade, Section
from .value_cache import ValueCache, digest_key
from ..errors import InputError, StaticsNotConverged, SymbladeError

# Shear stiffness of a section rigid in shear [N]: GA = SHEAR_PENALTY max(EI_flap, EI_lag) /
# L^2, so that a cantilever's shear deflection, 3 EI / (GA L^2) of its bending deflection, is
# 3e-8 of it; per element GA h^2 / EI = 1e8 / n^2 keeps the tangent well conditioned.
SHEAR_PENALTY = 1e8
HALF_BAND = 17  # an element couples 18 consecutive values
ELEMENT_VALUES = 18

MAX_ITERATIONS = 20
# a residual this many times the load's: Newton has left its basin, the step is halved
DIVERGENCE = 1e12
# the largest rotation-resolution indicator of an element (unresolved_elements)
RESOLUTION = 0.1
# Newton stops when the residual, as forces and moments (physical_residual), is below
# RESIDUAL_TOLERANCE of the load's (the residual of the undeformed blade under the full load), or
# when it stopped falling (not halved by an iteration: quadratic convergence would have squared
# it) and is either below ROUND_OFF_TOLERANCE of the load's or the last increment moved no
# position by more than INCREMENT_TOLERANCE of the blade length and no rotation parameter by
# more, or below the round-off estimate ROUND_OFF_FLOOR eps GA sin(theta_max) sqrt(n_values) / h:
# with the shear penalty GA = 1e8 EI / L^2 the residual's noise is of that size, measured 0.2 N
# (1.5e-6 of the load) on the paper's blade IV at 6 Hz (sections turned by up to 36 deg), where
# the estimate is 1.1 N and the answer moves by 1e-7 m against a ten times softer penalty.
RESIDUAL_TOLERANCE = 1e-10
ROUND_OFF_TOLERANCE = 1e-6
ROUND_OFF_FLOOR = 10.0
INCREMENT_TOLERANCE = 1e-12
MIN_LOAD_STEP = 1.0 / 1024  # load stepping halves the step down to this before giving up
# Newton's iteration is taken as diverging (the step is halved at once) when its increment of
# the rotation parameters grows from one iteration to the next beyond DIVERGING_TURN (|dc| = 1:
# from no rotation, a section turned by 53 deg in one iteration) while the residual grows too.
# On the paper's blades III and IV at 3, 6, 7, 8 and 10 Hz (32 and 64 elements, from the
# straight blade, every load step iterated on) every step that met this went on to the 180 deg
# end of the parameters' range, and none that converged met it; blade IV at 6 Hz converges at
# the full load with an increment growing to 1.10 while the residual falls.
DIVERGING_TURN = 1.0
# |c| of a rotation by 179 deg: beyond it an iterate is taken as leaving the parametrisation's
# range (rotations below 180 deg)
GIBBS_LIMIT = 2.0 * math.tan(math.radians(179.0) / 2.0)


def _statics():
    return kernels.statics_module()


def shear_stiffness(stiffest_bending: float, length: float, penalty: float | None = None) -> float:
    """The shear stiffness GA [N] given to sections rigid in shear: ``penalty`` (SHEAR_PENALTY
    unless given) times the largest EI over L^2."""
    penalty = SHEAR_PENALTY if penalty is None else penalty
    return penalty * stiffest_bending / (length * length)


def gauss_point_sections(blade: Blade, gauss_span: np.ndarray,
                         shear_penalty: float | None = None) -> dict:
    """The kernels' section constants at the Gauss points (symblade.fem.sections: as the linear
    element interpolates them), by name, arrays shaped like gauss_span.  Sections rigid in shear
    get ``shear_stiffness`` (with ``shear_penalty``) as GA at their shear centre."""
    shape = gauss_span.shape
    if blade.uniform:
        section = blade.section
        if isinstance(section, Section) and section.GA_flap is None:
            penalty = shear_stiffness(max(section.EI_flap, section.EI_lag), blade.length,
                                      shear_penalty)
            section = replace(section, GA_flap=penalty, GA_lag=penalty)
        values = {name: np.full(shape, value) for name, value in
                  sections.kernel_values(section, blade.precone_deg).items()}
    else:
        stations, table = sections.table_values(blade.section, blade.precone_deg)
        if "GA_flap" in table and not sections.blade_shear_flexible(blade):
            penalty = shear_stiffness(max(table["EI_flap"].max(), table["EI_lag"].max()),
                                      blade.length, shear_penalty)
            table = table.with_columns(GA_flap=np.full(stations.size, penalty),
                                       GA_lag=np.full(stations.size, penalty))
        points = quadrature.interpolate_sections(stations, table, gauss_span.ravel())
        values = {name: np.asarray(value).reshape(shape) for name, value in points.items()}
    return values


def twist_rates(blade: Blade, span: np.ndarray) -> np.ndarray:
    """The pre-twist rate [rad/m] at the span points ``span`` [m] (arc length): the sections'
    d pitch / ds as the linear element takes it (symblade.fem.quadrature.twist_rate; zero on a
    uniform blade) plus the reference axis' d twist / ds (linear between its points), the turn
    of the section frame about the axis (symblade.fem.axis.section_frames).  It enters the
    helical fibres' energy only, through the pre-twist moments."""
    rates = np.zeros(span.shape)
    if not blade.uniform:
        stations, table = sections.table_values(blade.section, blade.precone_deg)
        rates += np.asarray(quadrature.twist_rate(stations, table, span.ravel())).reshape(
            span.shape)
    if blade.axis is not None:
        knots, twist = blade.axis._knot_arc, np.radians(blade.axis.twist_deg)
        slopes = np.diff(twist) / np.diff(knots)
        interval = np.clip(np.searchsorted(knots, span, side="right") - 1, 0, slopes.size - 1)
        rates += slopes[interval]
    return rates


@dataclass(frozen=True)
class StaticLoads:
    """Loads in the blade frame: rotor speed squared [rad^2/s^2], gravity [m/s^2], dead tip
    force [N] and moment [N m], distributed force per unit span at the Gauss points
    (n_elements, 2, 3) [N/m] or None, dead moments [N m] at the nodes (n_nodes, 3) or None
    (a distributed moment's consistent nodal values, ``consistent_nodal_moments``)."""

    rotor_speed_squared: float = 0.0
    gravity: np.ndarray = field(default_factory=lambda: np.zeros(3))
    tip_force: np.ndarray = field(default_factory=lambda: np.zeros(3))
    tip_moment: np.ndarray = field(default_factory=lambda: np.zeros(3))
    distributed: np.ndarray | None = None
    nodal_moments: np.ndarray | None = None


def consistent_nodal_moments(lengths: np.ndarray, per_length: np.ndarray) -> np.ndarray:
    """(n_nodes, 3) [N m]: the nodal moments of a distributed moment [N m/m] given by its nodal
    values (n_nodes, 3), interpolated quadratically within each element (nodes 2e, 2e + 1,
    2e + 2): the integrals of each node's shape function times it, h/30 [[4, 2, -1], [2, 16,
    2], [-1, 2, 4]] per element of length h."""
    weights = np.array([[4.0, 2.0, -1.0], [2.0, 16.0, 2.0], [-1.0, 2.0, 4.0]]) / 30.0
    elements = np.stack([per_length[0:-1:2], per_length[1::2], per_length[2::2]], axis=1)
    local = np.einsum("ab,ebk->eak", weights, elements) * lengths[:, None, None]
    out = np.zeros_like(per_length)
    out[0:-1:2] += local[:, 0]
    out[1::2] += local[:, 1]
    out[2::2] += local[:, 2]
    return out


@dataclass
class StaticModel:
    """The mesh and station table of a blade: node span positions, element lengths and the
    kernels' STATION_PARAMETERS at every Gauss point (n_elements, 2, columns) without loads."""

    blade: Blade
    n_elements: int
    span: np.ndarray  # (n_nodes,) [m], arc length along the reference axis
    lengths: np.ndarray  # (n_elements,) [m]
    gauss_span: np.ndarray  # (n_elements, 2) [m]
    table: np.ndarray
    stiffness: np.ndarray  # (n_elements, 2, 6, 6): C at the Gauss points
    reference_positions: np.ndarray  # (n_nodes, 3) [m]: the undeformed pitch axis
    tip_parameters: np.ndarray | None = None  # the tip body's TIP_PARAMETERS without loads
    axis_frames: np.ndarray | None = None  # (n_nodes, 3, 3): the axis frames A at the nodes

    @property
    def n_nodes(self) -> int:
        return self.span.size

    @cached_property
    def value_key(self) -> tuple:
        """All that Newton's method reads of the model (not the blade itself, whose pickling
        costs more than these arrays'): the mesh, station table, section stiffness, undeformed
        positions, tip body and blade length, as one digest (symblade.fem.value_cache), taken
        once, since a model is not changed in place (build_model)."""
        return digest_key((self.n_elements, self.lengths, self.table, self.stiffness,
                           self.reference_positions, self.tip_parameters, self.blade.length))

    def reference_nodes(self) -> np.ndarray:
        """(n_nodes, 6): the undeformed configuration (positions, zero rotation parameters)."""
        nodes = np.zeros((self.n_nodes, 6))
        nodes[:, :3] = self.reference_positions
        return nodes

    def loaded_table(self, loads: StaticLoads, factor: float) -> np.ndarray:
        """The station table with the loads scaled by the load factor."""
        columns = _statics().STATION_PARAMETERS
        table = _with_field_loads(self.table, columns, loads, factor)
        if loads.distributed is not None:
            for k, name in enumerate(("f_x", "f_y", "f_z")):
                table[..., columns.index(name)] = factor * loads.distributed[..., k]
        return table

    def loaded_tip(self, loads: StaticLoads, factor: float) -> np.ndarray | None:
        """The tip body's parameters with the loads scaled by the load factor (None: no body)."""
        if self.tip_parameters is None:
            return None
        return _with_field_loads(self.tip_parameters,
                                 kernels.deformed_tip_module().TIP_PARAMETERS, loads, factor)


def _with_field_loads(table: np.ndarray, columns, loads: StaticLoads, factor: float):
    """A copy of ``table`` with the centrifugal field and gravity, scaled by the load factor,
    in the ``columns`` named rotor_speed_squared, g_x, g_y, g_z."""
    table = table.copy()
    table[..., columns.index("rotor_speed_squared")] = factor * loads.rotor_speed_squared
    for k, name in enumerate(("g_x", "g_y", "g_z")):
        table[..., columns.index(name)] = factor * loads.gravity[k]
    return table


def tip_parameters(blade: Blade) -> np.ndarray | None:
    """The tip body's TIP_PARAMETERS (symblade.theory.deformed_tip) without loads: its mass,
    centre of gravity and inertia tensor, the tip section's undeformed frame, precone [rad] and
    hub radius; None without a tip mass."""
    body = blade.tip_mass
    if body is None:
        return None
    columns = kernels.deformed_tip_module().TIP_PARAMETERS
    row = np.zeros(len(columns))
    names = ("tip_mass", "tip_axial", "tip_eta", "tip_zeta", "tip_Ixx", "tip_Iyy", "tip_Izz",
             "tip_Ixy", "tip_Ixz", "tip_Iyz")
    for name, value in zip(names, (body.mass, *body.center, *body.inertia)):
        row[columns.index(name)] = value
    set_frames(row, {name: k for k, name in enumerate(columns)},
               section_frames(blade.axis, [blade.length],
                              math.radians(blade.tip_section.pitch_deg))[0])
    row[columns.index("precone")] = math.radians(blade.precone_deg)
    row[columns.index("hub_radius")] = blade.hub_radius
    return row


def set_frames(table: np.ndarray, index: dict, frames: np.ndarray) -> None:
    """table[..., frame_ij] = frames[..., i, j]: the undeformed section frames Lambda0 into the
    columns ``index`` names (symblade.theory.statics.reference_frame)."""
    for i in range(3):
        for j in range(3):
            table[..., index[f"frame_{i + 1}{j + 1}"]] = frames[..., i, j]


def station_table(blade: Blade, span: np.ndarray, columns, shear_penalty: float | None = None):
    """(table, values) at the span points ``span`` [m]: ``table`` (span.shape + (len(columns),))
    with the section and blade constants (the mass constants, precone [rad], the constants a
    declared energy adds, symblade.theory.beam_energies), hub radius and undeformed section
    frames in the ``columns`` named (the rest zero), ``values`` the sections' kernel constants
    there (gauss_point_sections)."""
    index = {name: k for k, name in enumerate(columns)}
    values = gauss_point_sections(blade, span, shear_penalty)
    table = np.zeros(span.shape + (len(columns),))
    for name, value in values.items():
        if name in index:
            table[..., index[name]] = value
    table[..., index["hub_radius"]] = blade.hub_radius
    if "twist_rate" in index:
        table[..., index["twist_rate"]] = twist_rates(blade, span)
    frames = section_frames(blade.axis, span.ravel(), values["pitch"].ravel())
    set_frames(table, index, frames.reshape(span.shape + (3, 3)))
    return table, values


# the statics models of the last few blades and meshes (their station tables and frames)
MODELS = ValueCache(8)


def build_model(blade: Blade, n_elements: int, shear_penalty: float | None = None) -> StaticModel:
    """Uniform mesh of n_elements three-node elements along the reference axis; sections at the
    Gauss points (linear between a SectionTable's stations); ``shear_penalty``: see
    ``shear_stiffness``.  Built once per blade (by value), mesh and penalty and then shared
    (MODELS): the model is not to be changed in place."""
    return MODELS.get(("statics", blade, int(n_elements), shear_penalty),
                      lambda: _build_model(blade, int(n_elements), shear_penalty))


def _build_model(blade: Blade, n_elements: int, shear_penalty: float | None) -> StaticModel:
    statics = _statics()
    length = blade.length
    span = np.linspace(0.0, length, 2 * n_elements + 1)
    lengths = np.diff(span[::2])
    gauss_span = span[:-1:2, None] + lengths[:, None] * statics.GAUSS_POINTS[None, :]
    if blade.axis is None:
        positions = np.zeros((span.size, 3))
        positions[:, 0] = span
    else:
        positions = blade.axis.positions(span)
    columns = statics.STATION_PARAMETERS
    index = {name: k for k, name in enumerate(columns)}
    table, values = station_table(blade, gauss_span, columns, shear_penalty)
    stiffnesses = np.empty((n_elements, statics.GAUSS_POINTS.size, 6, 6))
    stiffnesses[:] = sections.stiffness_of(values)
    check_slenderness(length, stiffnesses)
    for i in range(6):
        for j in range(i, 6):
            table[..., index[f"C_{i + 1}{j + 1}"]] = stiffnesses[:, :, i, j]
    # the element's tangent of the reference positions: the discrete reference is strain free
    element_nodes = positions[2 * np.arange(n_elements)[:, None] + np.arange(3)[None, :]]
    tangents = np.einsum("qa,eak->eqk", statics.SHAPE_SLOPES, element_nodes) / lengths[:, None, None]
    references = np.einsum("qa,eak->eqk", statics.SHAPE_VALUES, element_nodes)
    for i, name in enumerate(("dx0_B", "dy0_B", "dz0_B")):
        table[..., index[name]] = tangents[..., i]
    for i, name in enumerate(("x0_B", "y0_B", "z0_B")):
        table[..., index[name]] = references[..., i]
    frames = None if blade.axis is None else blade.axis.frames(span)
    return StaticModel(blade, n_elements, span, lengths, gauss_span, table, stiffnesses,
                       positions, tip_parameters(blade), frames)


@njit(cache=True, nogil=True)
def _scatter(gradient, hessian, out_gradient, out_band, out_root):
    """Element arrays -> the free values' gradient and general band (rows u + i - j, u = l =
    HALF_BAND), the clamped root node's gradient into out_root."""
    out_gradient[:] = 0.0
    out_band[:, :] = 0.0
    out_root[:] = 0.0
    u = 17
    for e in range(gradient.shape[0]):
        for a in range(18):
            i = 12 * e + a - 6
            if i < 0:
                out_root[a] += gradient[e, a]
                continue
            out_gradient[i] += gradient[e, a]
            for b in range(18):
                j = 12 * e + b - 6
                if j >= 0:
                    out_band[u + i - j, j] += hessian[e, a, b]


@dataclass
class Linearisation:
    """Residual (n_free,), tangent in general band storage, energy (of the conservative part)
    and the root's residual (the negative of the support's reaction)."""

    residual: np.ndarray
    band: np.ndarray
    energy: float
    root: np.ndarray


def linearise(model: StaticModel, nodes: np.ndarray, table: np.ndarray, loads: StaticLoads,
              factor: float) -> Linearisation:
    """Residual and tangent at the nodal values ``nodes`` (n_nodes, 6) under factor x loads:
    gradient of the potential minus the dead tip loads' generalised forces."""
    statics = _statics()
    n = model.n_elements
    energy = np.empty(n)
    gradient = np.empty((n, ELEMENT_VALUES))
    hessian = np.empty((n, ELEMENT_VALUES, ELEMENT_VALUES))
    statics.element_potentials(np.ascontiguousarray(nodes), model.lengths, table, energy,
                               gradient, hessian)
    n_free = 6 * (model.n_nodes - 1)
    residual = np.empty(n_free)
    band = np.empty((2 * HALF_BAND + 1, n_free))
    root = np.empty(6)
    _scatter(gradient, hessian, residual, band, root)
    tip = nodes[-1]
    total = float(energy.sum())
    body = model.loaded_tip(loads, factor)
    if body is not None:  # the tip body's potential on the tip node's six values
        body_gradient, body_hessian = np.empty(6), np.empty((6, 6))
        total += kernels.deformed_tip_module().tip_potential(
            np.ascontiguousarray(tip), body, body_gradient, body_hessian)
        residual[-6:] += body_gradient
        for i in range(6):
            for j in range(6):
                band[HALF_BAND + i - j, n_free - 6 + j] += body_hessian[i, j]
    force = factor * loads.tip_force
    residual[-6:-3] -= force
    total -= float(force @ tip[:3])
    if loads.nodal_moments is not None or np.any(loads.tip_moment):
        moments = np.zeros((model.n_nodes, 3))
        moments[-1] = factor * loads.tip_moment
        if loads.nodal_moments is not None:
            moments += factor * loads.nodal_moments
        root[3:] -= moments[0]  # the clamped root node's rotation parameters are zero: T = I
        loaded = np.flatnonzero(np.any(moments[1:] != 0.0, axis=1)) + 1
        if loaded.size:
            _dead_moments(statics.dead_moment_load, np.ascontiguousarray(nodes[:, 3:]), moments,
                          loaded, residual, band)
    return Linearisation(residual, band, total, root)


@njit(cache=True)
def _dead_moments(kernel, gibbs, moments, loaded, residual, band):
    """The dead moments at the nodes ``loaded``: their generalised forces T(c)^T M (``kernel``,
    symblade.theory.statics.dead_moment_load) off the residual, their Jacobian off the band."""
    load, jacobian = np.empty(3), np.empty((3, 3))
    for node in loaded:
        kernel(gibbs[node, 0], gibbs[node, 1], gibbs[node, 2], moments[node, 0],
               moments[node, 1], moments[node, 2], load, jacobian)
        first = 6 * (node - 1) + 3
        for i in range(3):
            residual[first + i] -= load[i]
            for j in range(3):
                band[HALF_BAND + i - j, first + j] -= jacobian[i, j]
def symmetric_upper_band(band: np.ndarray) -> np.ndarray:
    """The symmetric part (A + A^T) / 2 of a general band (rows HALF_BAND + i - j) as its upper
    band upper[i, d] = A[i, i + d] (symblade.linalg.banded.BandMatrix's layout)."""
    u, n = HALF_BAND, band.shape[1]
    upper = np.zeros((n, u + 1))
    upper[:, 0] = band[u]
    for d in range(1, min(u, n - 1) + 1):
        upper[:n - d, d] = 0.5 * (band[u - d, d:] + band[u + d, :n - d])
    return upper


@njit(cache=True, nogil=True)
def _eigenvalues_below(upper, shift):
    """The number of eigenvalues of the symmetric band ``upper`` below ``shift``: the negative
    pivots of L D L^T = A - shift I (no pivoting; Sylvester's law of inertia, the Sturm count of
    band eigen-solvers).  A zero pivot is taken as a tiny positive one."""
    n, width = upper.shape
    work = upper.copy()
    for i in range(n):
        work[i, 0] -= shift
    tiny = 1e-300
    count = 0
    for i in range(n):
        pivot = work[i, 0]
        if pivot == 0.0:
            pivot = tiny
        if pivot < 0.0:
            count += 1
        last = min(width, n - i)
        for d1 in range(1, last):
            factor = work[i, d1] / pivot
            if factor != 0.0:
                row = work[i + d1]
                for d2 in range(d1, last):
                    row[d2 - d1] -= factor * work[i, d2]
    return count


def tangent_inertia(band: np.ndarray) -> int:
    """The number of negative eigenvalues of the symmetric part of the tangent (general band
    storage): the negative pivots of its L D L^T factorisation (O(n HALF_BAND^2)).

    At an equilibrium under conservative loads the tangent is the Hessian of the potential: the
    equilibrium is stable when it is positive definite, and by Sylvester's law its inertia does
    not depend on the parametrisation of the rotations (the gradient vanishes, so another
    parametrisation's Hessian is J^T K J)."""
    return int(_eigenvalues_below(symmetric_upper_band(band), 0.0))


def smallest_eigenvalue(band: np.ndarray) -> float:
    """The smallest eigenvalue of the symmetric part of the tangent (general band storage), in
    the solver's mixed units (N/m, N per rotation parameter, N m per rotation parameter
    squared): bisected between Gershgorin's lower bound and the smallest diagonal entry by the
    count of eigenvalues below a shift (tangent_inertia's factorisation), to about eps times the
    largest diagonal entry (its rounding); some 50 factorisations."""
    upper = symmetric_upper_band(band)
    diagonal = upper[:, 0]
    off = np.abs(upper[:, 1:]).sum(axis=1)  # Gershgorin's radii: the row right of the diagonal
    n = upper.shape[0]
    for d in range(1, min(upper.shape[1], n)):  # and left of it, A[i, i - d] = upper[i - d, d]
        off[d:] += np.abs(upper[:n - d, d])
    low = float((diagonal - off).min())
    resolution = 4.0 * np.finfo(float).eps * float(np.abs(diagonal).max())
    high = float(diagonal.min()) + resolution  # at most the smallest diagonal entry
    while high - low > resolution:
        middle = 0.5 * (low + high)
        if _eigenvalues_below(upper, middle) > 0:
            high = middle
        else:
            low = middle
    return 0.5 * (low + high)


def band_to_dense(band: np.ndarray) -> np.ndarray:
    """The full matrix of a general band (tests and diagnostics)."""
    n = band.shape[1]
    dense = np.zeros((n, n))
    for j in range(n):
        for i in range(max(0, j - HALF_BAND), min(n, j + HALF_BAND + 1)):
            dense[i, j] = band[HALF_BAND + i - j, j]
    return dense


def _free(nodes: np.ndarray) -> np.ndarray:
    return nodes[1:].reshape(-1)


def _with_free(nodes: np.ndarray, values: np.ndarray) -> np.ndarray:
    out = nodes.copy()
    out[1:] = values.reshape(-1, 6)
    return out


@dataclass
class NewtonStep:
    """One load step: its load factor, the residual norms (before each iteration and after the
    last), the increments' largest position and rotation-parameter changes, and whether it
    converged (a failed step is halved).  ``warm_start``: the step started from the given
    initial values (solve's ``initial``), not from the last equilibrium of the load stepping.
    ``linearisation``: residual and tangent at the converged values (None if not converged)."""

    load_factor: float
    residual_norms: list
    increment_norms: list
    converged: bool
    reason: str = ""
    warm_start: bool = False
    linearisation: Linearisation | None = field(default=None, repr=False)


def _tangent_solve(band: np.ndarray, right: np.ndarray, symmetric: bool) -> np.ndarray:
    """The Newton increment: the tangent (general band) solved for ``right``.  A symmetric
    tangent (conservative loads: no dead moment) is tried by LAPACK's band Cholesky (dpbsv on its
    upper rows, a third of the band LU's work; symblade.linalg.band_lapack), which refuses a
    tangent that is not positive definite (away from a stable equilibrium); that one, and an
    unsymmetric one, by the band LU with partial pivoting."""
    if symmetric:
        solution, info = band_cholesky_solve(band[:HALF_BAND + 1], right)
        if info == 0:
            return solution
    return scipy.linalg.solve_banded((HALF_BAND, HALF_BAND), band, right, check_finite=False)


def _element_values(model: StaticModel, free: np.ndarray) -> np.ndarray:
    """(n_elements, 18): the values of each element's three nodes from the free values (the
    clamped root's are zero)."""
    full = np.zeros((model.n_nodes, 6))
    full[1:] = free.reshape(-1, 6)
    index = 2 * np.arange(model.n_elements)[:, None] + np.arange(3)[None, :]
    return full[index].reshape(model.n_elements, ELEMENT_VALUES)


def physical_residual(nodes: np.ndarray, residual: np.ndarray) -> np.ndarray:
    """The residual as forces [N] and moments [N m] per free node (n_nodes - 1, 6): the
    generalised forces on the rotation parameters turned into moments, T(c)^-T r."""
    per_node = residual.reshape(-1, 6)
    out = per_node.copy()
    _statics().nodal_moments(np.ascontiguousarray(nodes[1:, 3:]),
                             np.ascontiguousarray(per_node[:, 3:]), out[:, 3:])
    return out


def equilibrium_resultants(model: StaticModel, jacobians: np.ndarray,
                           residual: np.ndarray) -> np.ndarray:
    """(n_elements, 2, 6): the Gauss points' resultants sigma that balance ``residual`` on the
    free values, ``sum_(e, q) w_q h_e J_eq^T sigma_eq = -residual``: with the residual of the
    potential without strain energy (minus the loads' generalised forces), the resultants in
    equilibrium with the loads.
    The discrete cantilever is statically determinate: twelve resultants per element against
    the twelve values of its middle and end nodes, solved element by element from the tip (the
    end node's equations hold the next element's resultants too)."""
    n = model.n_elements
    weights = model.lengths[:, None] * _statics().GAUSS_WEIGHTS[None, :]
    # (n, 18, 12): the element's generalised forces from its twelve resultants
    forces = np.swapaxes(weights[:, :, None, None] * jacobians, 2, 3)
    forces = np.moveaxis(forces, 1, 2).reshape(n, ELEMENT_VALUES, 12)
    out = np.empty((n, 12))
    try:
        _equilibrium_resultants(np.ascontiguousarray(forces), -residual.reshape(-1, 12), out)
    except np.linalg.LinAlgError:
        # (a state whose Gauss-point strain Jacobians cannot carry a load: a section turned
        # through 90 degrees about itself, far outside a blade's steady state)
        singular = [e for e in range(n) if np.linalg.cond(forces[e, 6:, :]) > 1e14]
        raise SymbladeError(
            f"the resultants in equilibrium with the loads are not defined at this state: "
            f"element(s) {singular[:5]} of {n} have singular strain Jacobians") from None
    return out.reshape(n, 2, 6)


@njit(cache=True, nogil=True)
def _equilibrium_resultants(forces, load, out):
    """equilibrium_resultants' back substitution: ``forces`` (n, 18, 12) the elements'
    generalised forces per resultant, ``load`` (n, 12) the right-hand side per element."""
    carried = np.zeros(6)
    for e in range(forces.shape[0] - 1, -1, -1):
        right = load[e].copy()
        right[6:] -= carried
        out[e] = np.linalg.solve(forces[e, 6:, :], right)
        carried = forces[e, :6] @ out[e]


def _newton(model, nodes, loads, factor, scale, first=None):
    """Newton's method at one load factor from ``nodes``: (nodes, NewtonStep); ``first``: the
    Linearisation at ``nodes`` under these loads, if at hand.

    Mixed integration point iteration (Magisano, Leonetti and Garcea 2017): the section
    resultants at the Gauss points are carried from one iteration to the next, updated with the
    linearised strains ``sigma = C (e + J delta)``, and the tangent's geometric part takes them in
    place of ``C e`` of the new iterate.  For stiff constraints (the shear penalty, EA >> EI/L^2)
    this keeps the spurious resultants of a large step (C times an O(theta^2) strain error) out
    of the tangent; the right-hand side is the residual itself, so the equilibrium found is the
    same, and the iteration stays quadratic.  The first iteration's resultants are those in
    equilibrium with the step's load at its start (equilibrium_resultants, a predictor): from the
    straight blade C e is zero, and a tangent without the centrifugal tension's stiffening sent
    the first increment of blade IV at 6 Hz past DIVERGING_TURN down to 1/16 of the load.  After
    every increment the positions are re-integrated from the rotations (_reintegrated), so that
    the stiff strains of the new iterate are the linearised ones: the residual then holds no
    penalty-sized part of the step's O(theta^2) stretch (blade IV at 6 Hz from the straight blade:
    the full load in 6 iterations, where 3 load steps of 13 iterations did without).  An
    iteration whose rotation increments grow past DIVERGING_TURN while its residual grows ends
    the step as failed (the load stepping halves it)."""
    statics = _statics()
    table = model.loaded_table(loads, factor)
    length = model.blade.length
    step = NewtonStep(factor, [], [], False)
    symmetric = not np.any(loads.tip_moment) and (loads.nodal_moments is None
                                                  or not np.any(loads.nodal_moments))
    n_free = 6 * (model.n_nodes - 1)
    shape = (model.n_elements, statics.GAUSS_POINTS.size)
    strains = np.empty(shape + (6,))
    jacobians = np.empty(shape + (6, ELEMENT_VALUES))
    resultants = None
    previous_turn = math.inf  # the first increment is not compared
    shear = float(np.abs(model.stiffness[..., 1:3, 1:3]).max())
    largest_gibbs = float(np.linalg.norm(nodes[:, 3:], axis=1).max())
    for _ in range(MAX_ITERATIONS + 1):
        # the residual's round-off: the shear strains R^T x' - e1 of sections turned by theta
        # carry eps sin(theta) of error, GA times it through the slopes 1/h, over n values
        turned = math.sin(min(2.0 * math.atan(largest_gibbs / 2.0), 0.5 * math.pi))
        floor = ROUND_OFF_FLOOR * np.finfo(float).eps * shear * turned \
            / float(model.lengths.min()) * math.sqrt(n_free)
        state = first if first is not None and not step.residual_norms else \
            linearise(model, nodes, table, loads, factor)
        norm = float(np.linalg.norm(physical_residual(nodes, state.residual)))
        step.residual_norms.append(norm)
        if not math.isfinite(norm) or norm > DIVERGENCE * scale:
            step.reason = "Newton's method diverged"
            return nodes, step
        stalled = len(step.residual_norms) > 1 and norm > 0.5 * step.residual_norms[-2]
        if norm <= RESIDUAL_TOLERANCE * scale or (stalled and (
                norm <= max(ROUND_OFF_TOLERANCE * scale, floor)
                or step.increment_norms[-1] <= INCREMENT_TOLERANCE)):
            unresolved = unresolved_elements(model, nodes)
            if unresolved.size:
                step.reason = (f"the mesh does not resolve the rotations of elements "
                               f"{', '.join(map(str, unresolved[:5]))} (near 180 deg the rotation "
                               "parameters need finer elements)")
                return nodes, step
            step.converged = True
            step.linearisation = state
            return nodes, step
        if len(step.increment_norms) == MAX_ITERATIONS:
            step.reason = f"no convergence in {MAX_ITERATIONS} iterations"
            return nodes, step
        contiguous = np.ascontiguousarray(nodes)
        statics.element_strains(contiguous, model.lengths, table, strains, jacobians)
        # the geometric stiffness takes the carried resultants, at the first iteration (the
        # predictor) those in equilibrium with the load: C e plus the resultants that balance
        # the residual (its strain energy's part is sum w h J^T C e)
        weights = (equilibrium_resultants(model, jacobians, state.residual)
                   if resultants is None else
                   resultants - np.einsum("eqij,eqj->eqi", model.stiffness, strains))
        correction = np.empty((model.n_elements, ELEMENT_VALUES, ELEMENT_VALUES))
        statics.element_strain_curvature(contiguous, model.lengths, table,
                                         np.ascontiguousarray(weights), correction)
        band = np.empty_like(state.band)
        _scatter(np.zeros((model.n_elements, ELEMENT_VALUES)), correction,
                 np.empty(n_free), band, np.empty(6))
        band += state.band  # (the caller's linearisation kept)
        state = Linearisation(state.residual, band, state.energy, state.root)
        try:
            increment = _tangent_solve(state.band, -state.residual, symmetric)
        except (np.linalg.LinAlgError, ValueError):
            step.reason = "the tangent is singular"
            return nodes, step
        if not np.isfinite(increment).all():
            step.reason = "the tangent is singular"
            return nodes, step
        per_node = increment.reshape(-1, 6)
        turn = float(np.abs(per_node[:, 3:]).max())
        step.increment_norms.append(max(float(np.abs(per_node[:, :3]).max()) / length, turn))
        falling = len(step.residual_norms) > 1 and norm < step.residual_norms[-2]
        if turn > DIVERGING_TURN and turn > previous_turn and not falling:
            step.reason = (f"Newton's method diverged (the rotation parameters' increment grew "
                           f"to {turn:.3g})")
            return nodes, step
        previous_turn = turn
        linearised = strains + np.einsum("eqia,ea->eqi", jacobians,
                                         _element_values(model, increment))
        resultants = np.einsum("eqij,eqj->eqi", model.stiffness, linearised)
        nodes = _reintegrated(model, _with_free(nodes, _free(nodes) + increment), table,
                              linearised)
        largest_gibbs = float(np.linalg.norm(nodes[:, 3:], axis=1).max())
        if largest_gibbs > GIBBS_LIMIT:
            step.reason = "a rotation reached 180 deg, the end of the rotation parameters' range"
            return nodes, step
    return nodes, step  # not reached


def _reintegrated(model, nodes, table, linearised):
    """``nodes`` (changed in place, C-ordered) with the positions re-integrated from the root
    at their rotations, so that the force resultants C e of each Gauss point are those of the
    linearised strains ``linearised`` (n_elements, 2, 6) at its curvatures.

    The strains Gamma = Lambda0^T (R^T x' - t0) (symblade.theory.statics, S1) are linear in the
    positions at fixed rotations, so the element strain Jacobian's position columns map a
    position change exactly.  The targets: with the curvatures kappa of the new rotations, the
    Gamma that keeps n = C_GG Gamma + C_Gk kappa at the linearised n, Gamma_lin - C_GG^-1 C_Gk
    (kappa - kappa_lin).  Element by element from the clamped root, the two Gauss points' three
    Gamma each fix the middle and end node's positions given the start node's.  A large Newton
    increment of the rotations moves the positions linearly, which stretches and shears the
    stiff axis by O(theta^2): with EA and the shear penalty that is a spurious residual of the
    penalty's size (blade IV at 6 Hz: 1.8e10 against the load's 1.4e5 after the first
    increment, 4.3e4 re-integrated)."""
    statics = _statics()
    if statics.GAUSS_POINTS.size != 2:
        # (the sweep's 6 x 6 system: two Gauss points' Gamma fix an element's two new nodes)
        raise SymbladeError(f"the positions' re-integration needs two Gauss points per element "
                            f"(three nodes); the generated statics has "
                            f"{statics.GAUSS_POINTS.size}")
    shape = (model.n_elements, statics.GAUSS_POINTS.size)
    strains = np.empty(shape + (6,))
    jacobians = np.empty(shape + (6, ELEMENT_VALUES))
    statics.element_strains(nodes, model.lengths, table, strains, jacobians)
    _reintegrate_positions(nodes, strains, jacobians, model.stiffness,
                           np.ascontiguousarray(linearised))
    return nodes


@njit(cache=True, nogil=True)
def _reintegrate_positions(nodes, strains, jacobians, stiffness, linearised):
    """_reintegrated's sweep from the root: per element the 6 x 6 system of its Gauss points'
    Gamma in the middle and end node's position changes, the start node's change carried; the
    targets Gamma_lin - C_GG^-1 C_Gk (kappa - kappa_lin) per Gauss point."""
    carried = np.zeros(3)
    system = np.empty((6, 6))
    right = np.empty(6)
    coupled = np.empty(3)
    target = np.empty((2, 3))
    for e in range(strains.shape[0]):
        for q in range(2):
            for i in range(3):
                value = 0.0
                for k in range(3):
                    value += stiffness[e, q, i, 3 + k] * (strains[e, q, 3 + k]
                                                          - linearised[e, q, 3 + k])
                coupled[i] = value
            shift = np.linalg.solve(np.ascontiguousarray(stiffness[e, q, :3, :3]), coupled)
            for i in range(3):
                target[q, i] = linearised[e, q, i] - shift[i]
        for q in range(2):
            for i in range(3):
                value = target[q, i] - strains[e, q, i]
                for k in range(3):
                    value -= jacobians[e, q, i, k] * carried[k]
                    system[3 * q + i, k] = jacobians[e, q, i, 6 + k]
                    system[3 * q + i, 3 + k] = jacobians[e, q, i, 12 + k]
                right[3 * q + i] = value
        change = np.linalg.solve(system, right)
        for k in range(3):
            nodes[2 * e + 1, k] += change[k]
            nodes[2 * e + 2, k] += change[3 + k]
            carried[k] = change[3 + k]


def rotation_matrices(gibbs: np.ndarray) -> np.ndarray:
    """(n, 3, 3): R of each row of rotation parameters (the kernel of symblade.theory.statics)."""
    out = np.empty((gibbs.shape[0], 3, 3))
    _statics().rotation_matrices(np.ascontiguousarray(gibbs, dtype=np.float64), out)
    return out


def unresolved_elements(model: StaticModel, nodes: np.ndarray) -> np.ndarray:
    """Indices of the elements whose rotation the quadratic Gibbs parameters do not resolve.

    c = 2 tan(angle / 2) steepens without bound toward 180 deg: the interpolation error of the
    angle grows as (turn per element)^3 |c|^2 / 4 where |c| is large, and beyond some size the
    equations have spurious solutions (sections wound between the Gauss points, unseen by the
    reduced rule).  The indicator psi^3 |c|_max^2 / 4, psi the angle of R_a^T R_b between the
    element's end nodes, must stay below RESOLUTION.  Calibrated on the cantilever under a tip
    moment: accepted 4 elements at 90 deg (0.06), 16 at 144 deg (0.04, tip error 4e-6 L) and 64
    at 171 deg (0.016, 6e-6 L); refused 16 at 162 deg (0.22, 2.4e-4 L) and the spurious
    equilibria near 180 deg (1.6 and more, errors of 1e-2 L)."""
    rotations = rotation_matrices(nodes[:, 3:])
    relative = np.einsum("eji,ejk->eik", rotations[0:-1:2], rotations[2::2])
    cosine = np.clip((np.trace(relative, axis1=1, axis2=2) - 1.0) / 2.0, -1.0, 1.0)
    turn = np.arccos(cosine)
    size = np.linalg.norm(nodes[:, 3:], axis=1) ** 2
    largest = np.maximum(np.maximum(size[0:-1:2], size[1::2]), size[2::2])
    return np.flatnonzero(turn**3 * largest / 4.0 > RESOLUTION)


def rotation_angles_deg(nodes: np.ndarray) -> np.ndarray:
    """The rotation angle of every node's section [deg] (2 atan(|c| / 2))."""
    return np.degrees(2.0 * np.arctan(np.linalg.norm(nodes[:, 3:], axis=1) / 2.0))


def _history_bytes(solution) -> int:
    """The bytes of a kept (nodes, history): its nodes and linearisations."""
    nodes, history = solution
    return nodes.nbytes + sum(step.linearisation.band.nbytes + step.linearisation.residual.nbytes
                              for step in history if step.linearisation is not None)


# The equilibria of the last solves, by the value of what Newton's method reads of the model
# (``_equilibrium_key``), the loads and the start: a solve repeated with the same arguments (a
# user's second solve of a blade at one speed, a fan diagram drawn again) returns the first
# one's equilibrium bit for bit instead of repeating Newton's method, which is deterministic, so
# the answer is the same.
EQUILIBRIA = ValueCache(256, max_bytes=64 << 20, weight=_history_bytes)


def _equilibrium_key(model: StaticModel, loads: StaticLoads, initial, initial_factor,
                     predicted) -> tuple:
    """All that ``_solve`` reads: the model's value (StaticModel.value_key), the loads and the
    starts."""
    return ("equilibrium", *model.value_key, loads, initial, initial_factor, predicted)


def _copied(solution):
    """A copy of (nodes, history) that its receiver may change without changing the kept one."""
    nodes, history = solution
    steps = []
    for step in history:
        state = step.linearisation
        if state is not None:
            state = Linearisation(state.residual.copy(), state.band.copy(), state.energy,
                                  state.root.copy())
        steps.append(replace(step, residual_norms=list(step.residual_norms),
                             increment_norms=list(step.increment_norms), linearisation=state))
    return nodes.copy(), steps


def solve(model: StaticModel, loads: StaticLoads, initial: np.ndarray | None = None,
          initial_factor: float | None = None, predicted: np.ndarray | None = None):
    """Nodal values (n_nodes, 6) of the equilibrium under the loads, and the list of
    NewtonSteps (the last one's ``linearisation`` kept, the earlier steps' dropped).  Kept by
    the value of the arguments (EQUILIBRIA): a repeated solve returns the same equilibrium and
    history without solving again.

    Without ``initial`` the load factor goes from 0 (the undeformed blade) to 1 in steps, a step
    halved when Newton fails.  ``initial`` (n_nodes, 6): nodal values to start from, e.g. the
    equilibrium of a neighbouring rotor speed (a warm start): Newton's method is tried once at
    the full load from them (the first NewtonStep, ``warm_start``).  If that fails, the load
    steps go on from ``initial`` at ``initial_factor`` (the load factor of these loads it is in
    equilibrium under, e.g. (Omega_initial / Omega)^2 for the centrifugal field; above 1 the
    steps lower the load), else, and if that fails too, from the undeformed blade.
    ``predicted`` (n_nodes, 6), with ``initial``: nodal values nearer the new equilibrium than
    ``initial`` (an extrapolation along a path of loads, ``secant_prediction``) that the full
    load's Newton solve starts from instead; ``initial`` stays the equilibrium the load steps go
    on from should it fail.  The convergence test is the same either way (the residual against
    the load's residual at the straight blade), so a poor start costs iterations, never
    accuracy.  Raises StaticsNotConverged when the step falls below MIN_LOAD_STEP from the
    undeformed blade."""
    if predicted is not None and initial is None:
        raise InputError("predicted nodal values need the equilibrium they extrapolate, initial")
    return _copied(EQUILIBRIA.get(
        _equilibrium_key(model, loads, initial, initial_factor, predicted),
        lambda: _last_linearisation(*_solve(model, loads, initial, initial_factor, predicted))))


def _last_linearisation(nodes, history):
    """(nodes, history) with the linearisations of all but the last step dropped."""
    for step in history[:-1]:
        step.linearisation = None
    return nodes, history


def _solve(model: StaticModel, loads: StaticLoads, initial, initial_factor, predicted=None):
    """solve without the cache."""
    undeformed = model.reference_nodes()
    reference = None  # the undeformed blade's linearisation: the load steps' first iterate
    if initial is None:
        reference = linearise(model, undeformed, model.loaded_table(loads, 1.0), loads, 1.0)
        scale = float(np.linalg.norm(reference.residual))
    else:
        scale = load_scale(model, loads)
    history = []
    if scale == 0.0:
        return undeformed, history
    if initial is not None:
        start = warm_start_nodes(model, initial)
        first = start if predicted is None else warm_start_nodes(model, predicted)
        trial, step = _newton(model, first, loads, 1.0, scale)
        step.warm_start = True
        history.append(step)
        if step.converged:
            return trial, history
        if initial_factor is not None and math.isfinite(initial_factor):
            try:  # the first step, the whole way, has just failed
                return _load_stepping(model, loads, start, scale, history, initial_factor, 0.5)
            except StaticsNotConverged:
                pass
    return _load_stepping(model, loads, undeformed, scale, history, first=reference)


# The load scales of the unit loads of a direction on a model (load_scale): a fan's speeds
# share one
SCALES = ValueCache(64)


def load_scale(model: StaticModel, loads: StaticLoads) -> float:
    """The norm of the undeformed blade's residual under ``loads``, the convergence test's
    scale: |f| times that of the loads / f, f the largest load value, whose scale is kept by
    value (SCALES), so that the loads of one direction (a fan's centrifugal loads) evaluate the
    potentials at the undeformed blade once.  The residual there is linear in the loads but for
    the internal forces of a reference that is not stress-free to round-off (a curved axis:
    within 8.2e-9 of the direct norm on DTU 10 MW, 1.3e-7 on IEA 15 MW, from 1 to 12 rpm),
    which a scale of tolerances does not feel."""
    values = _load_values(loads)
    if not np.any(values):
        return 0.0
    f = float(values[int(np.argmax(np.abs(values)))])

    def scaled(value):
        return None if value is None else np.asarray(value) / f

    unit = StaticLoads(loads.rotor_speed_squared / f, scaled(loads.gravity),
                       scaled(loads.tip_force), scaled(loads.tip_moment),
                       scaled(loads.distributed), scaled(loads.nodal_moments))

    def unit_scale():
        residual = linearise(model, model.reference_nodes(), model.loaded_table(unit, 1.0),
                             unit, 1.0).residual
        return float(np.linalg.norm(residual))

    return abs(f) * SCALES.get(("load scale", *model.value_key, unit), unit_scale)


def warm_start_nodes(model: StaticModel, initial) -> np.ndarray:
    """``initial`` as the solver's start: (n_nodes, 6) finite values, the root clamped."""
    nodes = np.array(initial, dtype=float)
    if nodes.shape != (model.n_nodes, 6):
        raise InputError(f"initial must hold the nodal values (x, c) of the {model.n_elements}-"
                         f"element mesh, shape ({model.n_nodes}, 6), got shape {nodes.shape}")
    if not np.all(np.isfinite(nodes)):
        raise InputError("initial must be finite nodal values")
    nodes[0] = model.reference_nodes()[0]  # the clamp
    return nodes


def _load_stepping(model, loads, nodes, scale, history, start=0.0, size=1.0, first=None):
    """The load factor from ``start`` (``nodes`` in equilibrium there; 0: the undeformed blade)
    to 1 in steps, ``size`` the first one as a share of the way, the steps appended to
    ``history``: see solve.  ``first``: the Linearisation at ``nodes`` under the full loads, if
    at hand (the first step's first iteration when that step goes the whole way)."""
    done, factor = 0.0, start  # share of the way from start to 1, and its load factor
    while done < 1.0:
        # each step starts from the last equilibrium, its first tangent stiffened by the new
        # load's stress (_newton); a secant predictor, linear in positions and rotation
        # parameters, stretches stiff axes: it doubled the iterations on blade IV
        share = min(1.0, done + size)
        target = 1.0 if share == 1.0 else start + share * (1.0 - start)
        trial, step = _newton(model, nodes, loads, target, scale,
                              first if done == 0.0 and target == 1.0 else None)
        history.append(step)
        if step.converged:
            nodes, done, factor = trial, share, target
            if len(step.residual_norms) <= 8:  # an easy step: try a longer one next
                size = min(1.0, 2.0 * size)
            continue
        size /= 2.0
        if size < MIN_LOAD_STEP:
            angle = float(rotation_angles_deg(nodes).max())
            raise StaticsNotConverged(
                f"static equilibrium not found: Newton failed at load factor {target:.6g} "
                f"({step.reason}) with the load step halved to {size * 2:.3g} of the load; the "
                f"last equilibrium found carries {factor:.6g} of the load, its largest section "
                f"rotation {angle:.1f} deg (the rotation parameters cover rotations below 180 "
                "deg; a load beyond that, or past a limit point, has no equilibrium here)",
                load_factor=factor, history=history)
    return nodes, history


def secant_prediction(before: np.ndarray, before_factor: float, initial: np.ndarray,
                      initial_factor: float) -> np.ndarray:
    """The nodal values at the load factor 1 extrapolated linearly in the load factor from two
    equilibria of the same loads' path, ``before`` at ``before_factor`` and ``initial`` at
    ``initial_factor`` (their nodal values (n_nodes, 6)): a start for ``solve`` (its
    ``predicted``).  Along the 71 speeds of a fan of blade IV from 0 to 7 Hz (64 elements, the
    factor (Omega_k / Omega)^2) Newton's method took 144 iterations from it, 210 from the last
    equilibrium alone."""
    return initial + (initial - before) * ((1.0 - initial_factor)
                                           / (initial_factor - before_factor))


def _load_values(loads: StaticLoads) -> np.ndarray:
    """Every value of the loads in one vector."""
    distributed = np.zeros(0) if loads.distributed is None else np.ravel(loads.distributed)
    moments = np.zeros(0) if loads.nodal_moments is None else np.ravel(loads.nodal_moments)
    return np.concatenate([[loads.rotor_speed_squared], loads.gravity, loads.tip_force,
                           loads.tip_moment, distributed, moments])


def proportional_factor(loads: StaticLoads, reference: StaticLoads) -> float | None:
    """f with ``loads`` = f ``reference`` (every load), or None if they are not proportional."""
    a, b = _load_values(loads), _load_values(reference)
    if a.shape != b.shape or not np.any(b):
        return None
    k = int(np.argmax(np.abs(b)))
    factor = float(a[k] / b[k])
    scaled = factor * b
    # (np.allclose's test with atol 0, without its handling of infinities: the loads are finite)
    return factor if bool(np.all(np.abs(a - scaled) <= 1e-12 * np.abs(scaled))) else None


def resultants(model: StaticModel, nodes: np.ndarray, loads: StaticLoads) -> np.ndarray:
    """(n_nodes, 12): the stress resultants (n, m in the blade frame, then dU/de in the
    section frame: C e and the helical fibres' part), linear in each element through its two
    Gauss points' values, averaged at the nodes elements
    share."""
    statics = _statics()
    table = model.loaded_table(loads, 1.0)
    at_points = np.empty((model.n_elements, statics.GAUSS_POINTS.size, 12))
    statics.element_resultants(np.ascontiguousarray(nodes), model.lengths, table, at_points)
    first, second = statics.GAUSS_POINTS
    out = np.zeros((model.n_nodes, 12))
    count = np.zeros(model.n_nodes)
    for a, xi in enumerate(statics.NODE_XI):
        t = (xi - first) / (second - first)
        values = at_points[:, 0] + t * (at_points[:, 1] - at_points[:, 0])
        out[a:a + 2 * model.n_elements:2] += values  # element e's node a is node 2e + a
        count[a:a + 2 * model.n_elements:2] += 1.0
    return out / count[:, None]


# The most L^2 EA / EI (the blade's length, the largest axial and the smallest bending
# stiffness of its points) the statics resolve: on its nodal positions and rotations the
# axial and the bending energies of a stretch of blade differ by that factor.  Measured on the
# paper's blade I at rest (its frequencies about the deformed state against the straight
# blade's, scaled in length only): within the meshes' discretisation difference (2.4e-7 on 64
# to 4096 elements, 8e-5 on 16) up to 9.7e14 on 64, 1024 and 4096 elements and 4.8e15 on 64
# and 256; 110 % off at 9.4e15 on 64 elements, 89 % at 1.2e17 on 16.  The paper's blade has
# 3.1e5, BModes' Test01 4.4e7, DTU 10 MW 7.5e7, IEA 15 MW 2.5e8.
SLENDERNESS_LIMIT = 1e15


def check_slenderness(length: float, stiffnesses: np.ndarray) -> None:
    """InputError where L^2 EA / EI of the blade (``length`` [m], the section stiffnesses
    (..., 6, 6) at its points) exceeds SLENDERNESS_LIMIT (the paper's blade 460 km long)."""
    axial = float(stiffnesses[..., 0, 0].max())
    bending = float(np.minimum(stiffnesses[..., 4, 4], stiffnesses[..., 5, 5]).min())
    slenderness = length * length * (axial / bending)
    if not slenderness <= SLENDERNESS_LIMIT:
        raise InputError(f"Blade.length = {length!r} m: L^2 EA / EI = {slenderness:.3g} (EA "
                         f"{axial:.4g} N, EI {bending:.4g} N m^2), beyond the "
                         f"{SLENDERNESS_LIMIT:g} the geometrically exact statics resolve in "
                         "double precision; a straight blade's modes about the undeformed "
                         "state (equilibrium='undeformed', in deformation coordinates) carry it")


def check_blade(blade: Blade) -> None:
    """The blades this solver carries: clamped (said by name otherwise)."""
    if blade.root.free:
        raise InputError(f"static_equilibrium: Blade.root must be clamped, got free directions "
                         f"{', '.join(blade.root.free)}")


"""Modes of the rotating blade linearised about its deformed steady state.

The steady state at the rotor speed is ``static_equilibrium`` (the geometrically exact beam of
symblade.theory.statics under the centrifugal field); about it the small motion obeys
``M q'' + Omega G q' + K_T q = 0`` (symblade.theory.deformed_inertia, symblade.fem.deformed):
K_T the Hessian of the total potential, M and G the mass and Coriolis matrices of the deformed
configuration.  The modes come from symblade.linalg.gyroscopic.solve_gyroscopic; for sections
rigid in shear its solves with K_T are those of symblade.fem.mixed_tangent.

A blade with damping (Blade.damping, symblade.fem.damping) adds ``C q'`` with C = alpha M +
the Hessian, at the deformed state and without loads, of the strain energy at the damping's
scaled strains (the same section constants as the linear element's, symblade.fem.damping_matrix
.damped_constants, in the statics' stations); about the undeformed reference it is that
element's C, about a deformed one it also holds the scaled static strains' geometric term, small
with them.  It is solved by the sparse state-space solver (symblade.linalg.state_space).

Labels: a mode's nodal increments are turned into the straight element's components in the axes
of the deformed section (without pitch,
symblade.fem.deformed.local_transformations_and_inverses): the axial displacement of the
tension centre (elongation), the lag and flap displacements of the shear centre with the
rotations about z (lag) and y (flap), the rotation about x (torsion); the shapes are those
components, the slopes taken as the rotations.  A kind's share is its strain energy per centred
strain (``kind_energies``) plus its diagonal block, in those coordinates, of the rest of K_T
(K_T less its material part: the centrifugal terms and the steady stress on the second-order
strains; ``energy_parts``), normalised (symblade.analysis.modes.combined_shares).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np

from . import guards, modes
from .statics import StaticEquilibrium, equilibrium_nodes, equilibrium_of
from ..fem import deformed as fem_deformed
from ..fem import mixed_tangent as fem_mixed
from ..fem import kernels, sections
from ..fem import statics as fem_statics
from ..fem.damping import blade_damping
from ..fem.damping_matrix import damped_constants
from ..fem.dofs import COMPONENTS
from ..fem.sections import kind_stiffness
from ..fem.value_cache import ValueCache, digest_key
from ..kernel_cache import njit, python_twin
from ..linalg import gyroscopic, threads
from ..linalg.banded import BandMatrix
from ..linalg.options import resolve
from ..errors import InputError, NotPositiveDefinite

# The shear penalty of the modes (GA = MODAL_SHEAR_PENALTY max(EI) / L^2), softer than the
# statics' 1e8: the tangent's condition number grows with it, and on the paper's blade I at 64
# elements the penalty 1e8 cost 3e-4 of the first flap frequency (round-off; the same with
# iterative refinement of the solves), 1e7 1.2e-6; the shear flexibility it leaves shifts the
# second lag frequency by 1.6e-6 (1.6e-5 at 1e6).  The steady state is solved with the same
# penalty, so that K_T is the Hessian at its equilibrium.
MODAL_SHEAR_PENALTY = 1e7
# the statics element's polynomial degree (quadratic Lagrange in every field)
ELEMENT_ORDER = 2
# component of each local value (dx, dy, dz, theta_x, theta_y, theta_z), indices of COMPONENTS
_LOCAL_COMPONENTS = tuple(COMPONENTS.index(c) for c in
                          ("elongation", "lag", "flap", "torsion", "flap", "lag"))


@dataclass(frozen=True)
class ModalModel:
    """What the modes about deformed states of one blade and mesh share over rotor speeds: the
    statics model (with MODAL_SHEAR_PENALTY), the sections' mass constants at the mass's Gauss
    points (symblade.fem.deformed.inertia_table) and the offsets of the labels' coordinates
    (symblade.fem.deformed.section_offsets), the kinds' parts of the section stiffness
    (symblade.fem.sections.kind_stiffness) and the mixed tangent's speed-free parts; none
    depends on the speed or the state."""

    statics: fem_statics.StaticModel
    inertia: np.ndarray
    offsets: np.ndarray
    # (kinds, n_elements, Gauss points, 6, 6): each kind's part of the section stiffness, in
    # the order of COMPONENTS (kind_energies)
    kind_parts: np.ndarray | None = None
    # the mixed tangent's speed-free parts (symblade.fem.mixed_tangent.speed_free_parts) for
    # sections rigid in shear, None otherwise
    mixed: fem_mixed.SpeedFreeParts | None = None

    @cached_property
    def inertia_key(self) -> tuple:
        """All that symblade.fem.deformed.inertia_matrices reads of the model besides the state,
        as one digest (symblade.fem.value_cache), taken once: a model is not changed in place."""
        statics = self.statics
        return digest_key((statics.n_elements, statics.lengths, statics.tip_parameters,
                           self.inertia))


# the modal models of the last few blades and meshes
MODELS = ValueCache(8)


def modal_model(blade, n_elements: int) -> ModalModel:
    """The ModalModel of the blade on ``n_elements`` elements, built once per blade (by value)
    and mesh (MODELS) and shared: not to be changed in place."""
    def build():
        statics = fem_statics.build_model(blade, n_elements, MODAL_SHEAR_PENALTY)
        mixed = fem_mixed.speed_free_parts(statics) if fem_mixed.rigid_in_shear(statics.blade) \
            else None
        return ModalModel(statics, fem_deformed.inertia_table(statics),
                          fem_deformed.section_offsets(statics), kind_parts(statics), mixed)

    return MODELS.get(("modal", blade, int(n_elements)), build)


def system_matrices(blade, rotor_speed_hz: float, n_elements: int, coriolis: bool = True,
                    equilibrium: StaticEquilibrium | None = None,
                    initial: StaticEquilibrium | None = None, model: ModalModel | None = None,
                    before: StaticEquilibrium | None = None):
    """(M, G, K_T, equilibrium, model, nodes) about the steady state at the rotor speed [Hz]:
    BandMatrix of the free values, G = Omega G_1 (zero without Coriolis), ``model`` the
    ModalModel (built unless given).  The steady state is ``equilibrium`` if given, else solved
    with MODAL_SHEAR_PENALTY, Newton's method warm-started from ``initial`` (an equilibrium of
    the same mesh, e.g. at a neighbouring speed) if given, from the secant extrapolation of
    ``before`` and ``initial`` if both are (symblade.analysis.statics.equilibrium_of)."""
    if model is None:
        model = modal_model(blade, n_elements)
    omega = 2.0 * math.pi * rotor_speed_hz
    loads = centrifugal_loads(rotor_speed_hz)
    solved = equilibrium is None
    if solved:
        equilibrium = equilibrium_of(model.statics, loads, initial, before)
    nodes = equilibrium_nodes(equilibrium)
    if solved:  # its last Newton linearisation is this model's tangent there
        stiffness = BandMatrix(fem_deformed.general_to_upper(equilibrium.tangent))
    else:  # given: perhaps of another model (mesh, shear penalty)
        stiffness = fem_deformed.tangent_stiffness(model.statics, nodes, loads)
    mass, per_speed = _inertia_matrices(model, nodes)
    coriolis_matrix = BandMatrix(per_speed.upper * (omega if coriolis else 0.0), skew=True)
    return mass, coriolis_matrix, stiffness, equilibrium, model, nodes


# the mass and Coriolis matrices of the last few states (a kept steady state's, symblade.fem
# .statics.EQUILIBRIA, on a repeated solve), by the value of all that inertia_matrices reads
INERTIA = ValueCache(64, max_bytes=32 << 20,
                     weight=lambda pair: pair[0].upper.nbytes + pair[1].upper.nbytes)


def _inertia_matrices(model: ModalModel, nodes: np.ndarray):
    """symblade.fem.deformed.inertia_matrices of the model at ``nodes``, kept (INERTIA); the
    caller's own copies."""
    statics = model.statics
    mass, per_speed = INERTIA.get(
        ("inertia", *model.inertia_key, nodes),
        lambda: fem_deformed.inertia_matrices(statics, nodes, model.inertia))
    return BandMatrix(mass.upper.copy()), BandMatrix(per_speed.upper.copy(), skew=per_speed.skew)


def damping_matrices(blade, model: ModalModel, nodes: np.ndarray, mass: BandMatrix):
    """The blade's damping about the state ``nodes`` (module docstring) as BandMatrix terms
    (alpha M, the strain part), None without damping.  A damping matrix of the theory
    (symblade.theory.equation, role "damping") is the linear element's only: not zero for the
    blade, it is refused by name (refuse_declared_damping)."""
    refuse_declared_damping(blade, model.statics.n_elements)
    damping = blade_damping(blade)
    if damping is None:
        return None
    parts = [mass * damping.mass_coefficient] if damping.mass_coefficient else []
    if any(damping.stiffness):
        statics = model.statics
        damped = DAMPED_MODELS.get(("damped", blade, statics.blade, statics.n_elements),
                                   lambda: _damped_model(blade, statics, damping))
        parts.append(fem_deformed.tangent_stiffness(damped, nodes, fem_statics.StaticLoads()))
    return parts


def refuse_declared_damping(blade, n_elements: int) -> None:
    """InputError naming each damping matrix of the theory (symblade.theory.equation, role
    "damping") that is not zero for the blade: the geometrically exact beam has no such term
    (its matrices are the declared energies'), so about a deformed state it would be dropped.
    Whether it is zero is read from the linear element's matrix of the blade's sections on the
    same mesh (straight: the matrix does not depend on the axis), assembled only where the
    theory declares such a term."""
    declared = [t for t in kernels.declarations().MATRICES if t["role"] == "damping"]
    if not declared:
        return
    from .modal import DEFAULT_ORDER

    straight = replace(blade, axis=None) if getattr(blade, "axis", None) is not None else blade
    matrices = guards.checked_assemble(straight, n_elements, DEFAULT_ORDER).matrices
    for term in declared:
        if np.any(matrices[term["name"]].upper):
            raise InputError(f"the modes about a deformed state do not carry the damping matrix "
                             f"{term['name']} of the theory ({term['description']}), which is "
                             f"not zero for this blade: solve it with equilibrium='undeformed' "
                             f"(a straight blade), or give its coefficients zero")


# the statics models with the damping's scaled section stiffness of the last few blades
DAMPED_MODELS = ValueCache(8)


def _damped_model(blade, statics: fem_statics.StaticModel, damping) -> fem_statics.StaticModel:
    """The statics model with the section stiffness C replaced by the damping's scaled one
    (symblade.fem.damping_matrix.damped_constants), whose Hessian without loads is the strain
    part of the damping."""
    values = fem_statics.gauss_point_sections(blade, statics.gauss_span, MODAL_SHEAR_PENALTY)
    stiffness = np.ascontiguousarray(sections.stiffness_of(
        damped_constants(values, damping.strain_coefficients())))
    table = statics.table.copy()
    index = {name: k for k, name in enumerate(kernels.statics_module().STATION_PARAMETERS)}
    for i in range(6):
        for j in range(i, 6):
            table[..., index[f"C_{i + 1}{j + 1}"]] = stiffness[..., i, j]
    return replace(statics, table=table, stiffness=stiffness)


def solve_deformed(blade, rotor_speed_hz: float, n_elements: int, n_modes: int, method: str,
                   coriolis: bool, options=None, memory_limit=None,
                   initial: StaticEquilibrium | None = None, model: ModalModel | None = None):
    """The ModalResult of the modes about the deformed steady state (``equilibrium_kind`` =
    "deformed", ``equilibrium`` the StaticEquilibrium); ``initial``, ``model``: see
    system_matrices."""
    system = system_matrices(blade, rotor_speed_hz, n_elements, coriolis, initial=initial,
                             model=model)
    return modal_result(blade, rotor_speed_hz, n_modes, method, system, options, memory_limit)


def kind_parts(statics: fem_statics.StaticModel) -> np.ndarray:
    """(kinds, n_elements, Gauss points, 6, 6): the kinds' parts of the section stiffness at the
    Gauss points (symblade.fem.sections.kind_stiffness), in the order of COMPONENTS."""
    values = fem_statics.gauss_point_sections(statics.blade, statics.gauss_span,
                                              MODAL_SHEAR_PENALTY)
    centres = ((values["eta_N"], values["zeta_N"]), (values["eta_S"], values["zeta_S"]))
    return np.array([kind_stiffness(statics.stiffness, *centres, kind) for kind in COMPONENTS])


def _strain_jacobians(statics: fem_statics.StaticModel, nodes: np.ndarray):
    """(J, w): the theory's strain Jacobian de = J dq at the Gauss points about the state
    ``nodes`` (n_elements, Gauss points, 6, element values; symblade.theory.statics, generated
    element_strains) and the Gauss rule's weights (n_elements, Gauss points)."""
    shape = statics.gauss_span.shape
    strains, jacobians = np.empty(shape + (6,)), np.empty(shape + (6, fem_statics.ELEMENT_VALUES))
    kernels.statics_module().element_strains(np.ascontiguousarray(nodes), statics.lengths,
                                             statics.table, strains, jacobians)
    weights = statics.lengths[:, None] * kernels.statics_module().GAUSS_WEIGHTS[None, :]
    return jacobians, weights


def kind_energies(model: ModalModel, nodes: np.ndarray, vectors: np.ndarray,
                  jacobians=None) -> np.ndarray:
    """(n_modes, 4) twice the strain energy of each kind (flap, lag, torsion, elongation) of
    the mode columns ``vectors`` (free values) about the state ``nodes``: the increments'
    strains at the Gauss points, de = J dq with J the theory's strain Jacobian there
    (symblade.theory.statics, generated element_strains), in the kind's part of the
    stiffness (symblade.fem.sections.kind_stiffness): the Gauss rule's sum of
    Re de^H (S^T D S) de.  The stress of the steady state on the second-order strains (the
    centrifugal stiffening) is no strain energy of the motion and stays out: the kinds sum to
    the mode's energy in material_stiffness.  ``jacobians``: _strain_jacobians about ``nodes``,
    if at hand."""
    statics = model.statics
    jacobians, weights = jacobians or _strain_jacobians(statics, nodes)
    parts = kind_parts(statics) if model.kind_parts is None else model.kind_parts
    energies = np.empty((vectors.shape[1], len(COMPONENTS)))
    # real and imaginary parts apart: Re de^H P de = a^T P a + b^T P b
    _kind_energies(np.ascontiguousarray(jacobians), np.ascontiguousarray(weights),
                   np.ascontiguousarray(parts), np.ascontiguousarray(vectors.real),
                   np.ascontiguousarray(vectors.imag), energies)
    return energies


def _kind_energies_as_numpy(jacobians, weights, parts, real, imaginary, out):
    """_kind_energies by batched NumPy products (its Python twin: the same sums, to rounding)."""
    n_elements, n_modes = weights.shape[0], real.shape[1]
    free = np.concatenate([real, imaginary], axis=1)
    full = np.zeros((n_elements * 2 + 1, 6, 2 * n_modes))
    full[1:] = free.reshape(-1, 6, 2 * n_modes)
    index = 2 * np.arange(n_elements)[:, None] + np.arange(3)[None, :]
    element_values = full[index].reshape(n_elements, 1, 18, 2 * n_modes)
    strain = jacobians @ element_values
    for k in range(parts.shape[0]):
        both = np.einsum("eq,eqim->m", weights, strain * (parts[k] @ strain))
        out[:, k] = both[:n_modes] + both[n_modes:]


@njit(cache=True, nogil=True)
@python_twin(_kind_energies_as_numpy)
def _kind_energies(jacobians, weights, parts, real, imaginary, out):
    """kind_energies' sums: ``jacobians`` (n_elements, Gauss points, 6, 18), ``weights``
    (n_elements, Gauss points), ``parts`` (kinds, n_elements, Gauss points, 6, 6), the mode
    columns' free values by real and imaginary part (n_free, n_modes); element e's values are
    those of its nodes 2e, 2e + 1, 2e + 2 (the clamped root's zero).  Each symmetric part's form
    by its upper triangle; the innermost loops run over the columns, which the compiler
    vectorises."""
    n_elements, points = weights.shape
    kinds, n_modes = parts.shape[0], real.shape[1]
    columns = 2 * n_modes
    values = np.zeros((18, columns))  # an element's values, the real parts' columns first
    strain = np.empty((6, columns))
    energies = np.zeros((kinds, columns))
    for e in range(n_elements):
        for a in range(18):
            row = 12 * e + a - 6  # the free index of the element's value a
            if row >= 0:
                values[a, :n_modes] = real[row]
                values[a, n_modes:] = imaginary[row]
        for q in range(points):
            jacobian = jacobians[e, q]
            strain[:, :] = 0.0
            for i in range(6):
                for a in range(18):
                    factor = jacobian[i, a]
                    for c in range(columns):
                        strain[i, c] += factor * values[a, c]
            for k in range(kinds):
                part = parts[k, e, q]
                for i in range(6):
                    for j in range(i, 6):
                        factor = (1.0 if i == j else 2.0) * weights[e, q] * part[i, j]
                        if factor != 0.0:
                            for c in range(columns):
                                energies[k, c] += factor * strain[i, c] * strain[j, c]
    for m in range(n_modes):
        for k in range(kinds):
            out[m, k] = energies[k, m] + energies[k, n_modes + m]


def material_stiffness(model: ModalModel, nodes: np.ndarray, jacobians=None) -> BandMatrix:
    """The material part of K_T about the state ``nodes``: the Gauss rule's sum of J^T C J (J
    the strain Jacobian, C the section stiffness, the shear penalty's included), the strain
    energy's Hessian less the steady stress's term on the second-order strains; a mode's
    energy in it is the sum of its kind_energies.  K_T less it is the rest: the centrifugal
    potential's Hessian and that stress term (the centrifugal stiffening), zero at rest.
    ``jacobians``: _strain_jacobians about ``nodes``, if at hand."""
    statics = model.statics
    jacobians, weights = jacobians or _strain_jacobians(statics, nodes)
    upper = np.empty((6 * (statics.n_nodes - 1), fem_statics.HALF_BAND + 1))
    _material_band(np.ascontiguousarray(jacobians), np.ascontiguousarray(statics.stiffness),
                   np.ascontiguousarray(weights), upper)
    return BandMatrix(upper)


def _material_band_as_numpy(jacobians, stiffness, weights, upper):
    """_material_band by batched NumPy products (its Python twin)."""
    elements = np.einsum("eq,eqab->eab", weights,
                         np.swapaxes(jacobians, -1, -2) @ (stiffness @ jacobians))
    fem_deformed.scatter_upper(np.ascontiguousarray(elements), upper)


@njit(cache=True, nogil=True)
@python_twin(_material_band_as_numpy)
def _material_band(jacobians, stiffness, weights, upper):
    """material_stiffness' upper band: the sum over elements e and Gauss points q of
    w_eq J_eq^T C_eq J_eq (J (6, 18) on the element's values, nodes 2e to 2e + 2) on and above
    the diagonal of the free values (the clamped root's six dropped)."""
    upper[:, :] = 0.0
    product = np.empty((6, 18))
    for e in range(jacobians.shape[0]):
        for q in range(jacobians.shape[1]):
            jacobian, section, weight = jacobians[e, q], stiffness[e, q], weights[e, q]
            for i in range(6):  # C J
                for b in range(18):
                    value = 0.0
                    for k in range(6):
                        value += section[i, k] * jacobian[k, b]
                    product[i, b] = value
            for a in range(18):
                row = 12 * e + a - 6  # the free index of the element's value a
                if row < 0:
                    continue
                for b in range(a, 18):
                    value = 0.0
                    for k in range(6):
                        value += jacobian[k, a] * product[k, b]
                    upper[row, b - a] += weight * value


def centrifugal_loads(rotor_speed_hz: float) -> fem_statics.StaticLoads:
    """The steady state's loads at the rotor speed [Hz]: the centrifugal ones alone."""
    omega = 2.0 * math.pi * rotor_speed_hz
    return fem_statics.StaticLoads(rotor_speed_squared=omega * omega)


def mixed_stiffness_solver(model: ModalModel, nodes: np.ndarray, rotor_speed_hz: float,
                           equilibrium: StaticEquilibrium):
    """The eigen-solve's solves with K_T for a blade rigid in shear: a callable returning the
    StiffnessSolver of symblade.fem.mixed_tangent (the axial and shear strains in mixed form,
    the geometric part from resultants in equilibrium with the centrifugal load), which keeps
    the frequencies to round-off of the bending stiffness where K_T's own entries, of the shear
    penalty's size, would move them by 1e-7; None (K_T factorised as it is) for sections
    flexible in shear or matrix sections, and about a steady state that is not stable (the
    general solver's fallback)."""
    if equilibrium.stable is not True or not fem_mixed.rigid_in_shear(model.statics.blade):
        return None
    loads = centrifugal_loads(rotor_speed_hz)

    def solver():
        try:
            return fem_mixed.MixedTangent(model.statics, nodes, loads, model.mixed).solver()
        except np.linalg.LinAlgError as error:
            raise NotPositiveDefinite(f"stiffness matrix: {error}") from None

    return solver


def modal_result(blade, rotor_speed_hz: float, n_modes: int, method: str, system, options=None,
                 memory_limit=None, stiffness=None):
    """The ModalResult of the system_matrices ``system``: eigen-solve, shapes and labels.
    ``stiffness``: the whole stiffness of the eigen-solve where it is not the system's
    symmetric K (a non-symmetric load stiffness, symblade.analysis.aeroelastic_modes; the
    system's K then only weighs the labels' energy shares); it goes to the state-space
    solver."""
    from .modal import damped_pairs

    options = resolve(options)
    M, G, K, equilibrium, model, nodes = system
    n_elements = model.statics.n_elements
    guards.check_system(M, G, K, rotor_speed_hz)
    damping = damping_matrices(blade, model, nodes, M)
    with threads.budget(options.threads):
        if damping is None and stiffness is None:
            pairs = gyroscopic.solve_gyroscopic(
                M, G, K, n_modes, method, options=options, memory_limit=memory_limit,
                stiffness_solver=mixed_stiffness_solver(model, nodes, rotor_speed_hz,
                                                        equilibrium))
        else:
            pairs = damped_pairs(M, [G, *(damping or [])], K if stiffness is None else
                                 stiffness, n_modes, method, None, options, memory_limit)
    guards.check_frequencies(pairs.omega, f"{n_elements} elements about the deformed state at "
                             f"rotor_speed_hz={rotor_speed_hz!r}")
    return result_of_pairs(blade, rotor_speed_hz, system, pairs,
                           damping is not None or stiffness is not None)


def local_components(maps, vectors: np.ndarray) -> np.ndarray:
    """The mode columns ``vectors`` (free values) as the local components of the labels (module
    docstring), ordered as _LOCAL_COMPONENTS at every free node; ``maps``: the nodes'
    symblade.fem.deformed.local_transformations_and_inverses."""
    transformation = maps[0][1:]  # the free nodes'
    # (a batched matrix product: numpy's einsum of real by complex blocks took 8 times as long)
    return (transformation @ vectors.reshape(-1, 6, vectors.shape[1])).reshape(vectors.shape)


def energy_parts(model: ModalModel, nodes: np.ndarray, stiffness: BandMatrix,
                 vectors: np.ndarray, maps=None) -> tuple:
    """(strain, rest), each (n_modes, 4) by kind (flap, lag, torsion, elongation), of the mode
    columns ``vectors`` about ``nodes`` in K_T = ``stiffness``: the kind_energies and, of the
    rest R = K_T less its material_stiffness (the centrifugal terms, the steady stress on the
    second-order strains), the diagonal block of each kind in the local components: R's energy
    in the mode's components of that kind alone.  Not K_T's own blocks: those of the material
    part count a pitched or twisted section's bending, and the shear penalty, in blocks whose
    couplings cancel them (Princeton blade II at rest: a pure flap mode 0.65 flap, 0.35 lag;
    BModes Test01: its first flap mode 0.50 torsion).  About the straight blade R is the
    straight element's K(Omega) - K(0), whose diagonal blocks split it alike
    (tests/test_deformed_modes.py).  ``maps``: the nodes'
    symblade.fem.deformed.local_transformations_and_inverses, if at hand."""
    if maps is None:
        maps = fem_deformed.local_transformations_and_inverses(model.statics, nodes,
                                                               model.offsets)
    jacobians = _strain_jacobians(model.statics, nodes)  # (both parts' strains)
    rest = stiffness.upper - material_stiffness(model, nodes, jacobians).upper
    # R in the local coordinates y = A q: A^-T R A^-1 (block diagonal A keeps the band)
    rest_local = BandMatrix(fem_deformed.transformed_upper(rest, maps[1][1:]))
    components = np.tile(np.array(_LOCAL_COMPONENTS), vectors.shape[0] // 6)
    return (kind_energies(model, nodes, vectors, jacobians),
            modes.diagonal_block_energies(local_components(maps, vectors), rest_local,
                                          components))


def result_of_pairs(blade, rotor_speed_hz: float, system, pairs, damped: bool):
    """The ModalResult of the eigen-pairs ``pairs`` of the system_matrices ``system``: shapes
    in the deformed sections' axes and labels (module docstring); ``damped``: frequencies,
    natural frequencies and damping ratios from the complex eigenvalues."""
    from .modal import ModalResult, frequencies_of

    M, G, K, equilibrium, model, nodes = system
    n_elements = model.statics.n_elements
    maps = fem_deformed.local_transformations_and_inverses(model.statics, nodes, model.offsets)
    local = local_components(maps, pairs.vectors)
    shares = modes.combined_shares(*energy_parts(model, nodes, K, pairs.vectors, maps))
    per_node = local.T.reshape(local.shape[1], -1, 6)
    shapes = np.zeros((local.shape[1], model.statics.n_nodes, 6), dtype=complex)
    # NODAL_COMPONENTS: axial, lag, lag slope, flap, flap slope, twist (the slopes as the
    # section rotations: theta_z for lag, -theta_y for flap)
    shapes[:, 1:] = per_node[:, :, [0, 1, 5, 2, 4, 3]] * np.array([1, 1, 1, 1, -1, 1])
    labels, sources = modes.label_modes(shares, shapes, model.statics.span)
    frequencies, natural, ratios = pairs.omega / (2.0 * math.pi), None, None
    if damped:
        frequencies, natural, ratios = frequencies_of(pairs.eigenvalues)
    return ModalResult(blade=blade, rotor_speed_hz=rotor_speed_hz, n_elements=n_elements,
                       order=ELEMENT_ORDER, frequencies_hz=frequencies,
                       natural_frequencies_hz=natural, damping_ratios=ratios,
                       mode_shapes=shapes, node_positions=model.statics.span.copy(),
                       method=pairs.method, vectors=pairs.vectors, participation=shares,
                       labels=tuple(labels), label_sources=tuple(sources),
                       equilibrium=equilibrium, equilibrium_kind="deformed",
                       eigenvalues=pairs.eigenvalues)

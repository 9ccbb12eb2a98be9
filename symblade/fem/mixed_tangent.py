"""Solves with the tangent stiffness of a blade rigid in shear, its stiff strains in mixed form.

A classic section rigid in shear carries the penalty ``GA = penalty max EI / L^2`` at its shear
centre (symblade.fem.statics.shear_stiffness), and its axial stiffness EA is large too against
the bending stiffness of a short element.  At every Gauss point of the statics' element ``C =
C_0 + P^T G_s P``: P (3 x 6) the rows of the centring that give the stiff strains (the axial
strain of the tension centre, the shear strains of the shear centre) from the pitch axis' strains
(symblade.fem.matrix_section.centring), G_s their centred stiffness (diag(EA, GA, GA) for a
classic section), C_0 the rest (torsion and bending).  The tangent

    K_T = K_0 + sum_(e, q) B_eq^T D_eq B_eq,   B_eq = P_eq J_eq,   D_eq = w_q h_e G_s,

(J the theory's strain Jacobian at the point, w_q h_e the reduced Gauss rule's weight; K_0 the
Hessian of the potential with C_0 in place of C and the geometric part of the whole stress) holds
entries of the size of the penalty, and rounding them at eps of their size moves the blade's
lowest frequencies, whose modes barely strain in shear, by eps times the penalty over the bending
stiffness: on the paper's blade IV at 6 Hz (penalty 1e7, 64 elements) a relative change of one
unit in the last place of every entry of K_T moves them by 4e-7 to 8e-7.  Here K_T is never
formed: ``K_T x = f`` is the saddle-point system

    [ K_0   B^T    ] [x]   [f]
    [ B    -D^-1   ] [s] = [0]      (s = D B x: the stiff resultants times the weights),

whose entries are of the size of the bending stiffness, the strain Jacobian and the compliance,
so that rounding each of them changes the stiff part only relatively (Hellinger-Reissner's mixed
form of that energy; eliminating s gives K_T exactly): the same change of one unit in the last
place of its entries moves blade IV's frequencies by at most 4e-12.

The geometric part takes the resultants in equilibrium with the loads (``equilibrium_resultants``)
rather than C e, whose stiff components rest on strains at round-off times the penalty: the same
at an exact equilibrium, and free of the state's last bits.

The system is factorised by LAPACK's band LU (partial pivoting; symblade.linalg.band_lapack, which
releases the GIL) with the unknowns ordered element by element (the element's middle node, its
resultants at the two Gauss points, its end node); the factor is packed column by column to its
last non-zero entry, which that order leaves well inside the band's room for fill (_packed).
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from . import kernels, sections
from . import statics as fem_statics
from .blade import Section
from .matrix_section import centring
from .statics import equilibrium_resultants
from .value_cache import ValueCache
from ..kernel_cache import njit
from ..linalg.band_lapack import band_lu_factor
from ..linalg.gyroscopic import StiffnessSolver

# the stiff strains in mixed form: the axial strain of the tension centre and the shear strains
# of the shear centre (the first three centred strains)
STIFF = 3
# unknowns per element: its middle node (6 values), the stiff strains' resultants (two Gauss
# points) and its end node (6); the half-width of the augmented band: with its start node (6)
_CHUNK = 12 + 2 * STIFF
HALF_BAND = _CHUNK + 5


def rigid_in_shear(blade) -> bool:
    """Whether the blade's sections are classic ones rigid in shear (GA None), which the statics
    give the shear penalty (symblade.fem.statics.gauss_point_sections)."""
    parts = [blade.section] if blade.uniform else list(blade.section.sections)
    return all(isinstance(s, Section) for s in parts) and not sections.blade_shear_flexible(blade)


def penalty_split(model: fem_statics.StaticModel):
    """(P, G_s, C_0) at the Gauss points: P (n_elements, 2, 3, 6) the stiff strains (the axial
    strain of the tension centre, the shear strains of the shear centre) from the pitch axis'
    strains, G_s (..., 3, 3) their centred stiffness and C_0 (..., 6, 6) = C - P^T G_s P
    (module docstring)."""
    values = fem_statics.gauss_point_sections(model.blade, model.gauss_span)  # N and S only
    s = centring((values["eta_N"], values["zeta_N"]), (values["eta_S"], values["zeta_S"]))
    # the stiff strains' columns of S^-1 are unit vectors (S's off-diagonal entries are in the
    # curvatures' columns): their centred stiffness is C's own block
    stiff = model.stiffness[..., :STIFF, :STIFF]
    projection = s[..., :STIFF, :]
    rest = model.stiffness - np.swapaxes(projection, -1, -2) @ stiff @ projection
    return projection, stiff, rest


def _new_index(n_free: int) -> np.ndarray:
    """The augmented system's index of every free nodal value: element e's unknowns are its
    middle node's six values, its resultants at the two Gauss points and its end node's six
    values, from _CHUNK e on."""
    node = np.arange(n_free) // 6 + 1
    component = np.arange(n_free) % 6
    element = (node - 1) // 2
    return np.where(node % 2 == 1, _CHUNK * element, _CHUNK * element + 6 + 2 * STIFF) + component


@njit(cache=True, nogil=True)
def _packed(factor, lower):
    """LAPACK's band LU (dgbtrf's ``factor``, kl = ku = ``lower``) packed column by column as
    far as each column's last non-zero entry: (the multipliers of L below the diagonal, where
    column j's start at ``below[j]`` and end at ``below[j + 1]``; the entries of U above the
    diagonal, column j's ascending from its first non-zero row, between ``above[j]`` and
    ``above[j + 1]``; U's diagonal).  The element-ordered unknowns leave much of the band's room
    for fill empty (on blade IV, 64 elements, on average 14 of L's 23 rows and 28 of U's 46):
    only exact zeros are left out (the packed factor: 0.4 MB against the band's 0.65 MB on
    64 elements)."""
    n = factor.shape[1]
    kv = 2 * lower
    below = np.zeros(n + 1, dtype=np.int64)
    above = np.zeros(n + 1, dtype=np.int64)
    for j in range(n):
        reach_below = 0
        for k in range(min(lower, n - j - 1), 0, -1):
            if factor[kv + k, j] != 0.0:
                reach_below = k
                break
        reach_above = 0
        for k in range(min(kv, j), 0, -1):
            if factor[kv - k, j] != 0.0:
                reach_above = k
                break
        below[j + 1] = below[j] + reach_below
        above[j + 1] = above[j] + reach_above
    multipliers = np.empty(below[n])
    upper = np.empty(above[n])
    diagonal = np.empty(n)
    for j in range(n):
        for k in range(below[j + 1] - below[j]):
            multipliers[below[j] + k] = factor[kv + 1 + k, j]
        reach_above = above[j + 1] - above[j]
        for k in range(reach_above):
            upper[above[j] + k] = factor[kv - reach_above + k, j]
        diagonal[j] = factor[kv, j]
    return multipliers, below, upper, above, diagonal


@njit(cache=True, nogil=True)
def _band_lu_solve(factor, pivots, index, load, out):
    """out <- (A^-1 r)[index], r the vector with ``load`` at ``index`` (zero elsewhere), from
    LAPACK's band LU of A (dgbtrf, ``pivots`` 0-based; ``factor``: its _packed columns): the
    row interchanges and L forward, U backward."""
    multipliers, below, upper, above, diagonal = factor
    n = diagonal.size
    right = np.zeros(n)
    for k in range(index.size):
        right[index[k]] = load[k]
    # the column loops run over slices, which the compiler vectorises (indexing ``right`` at
    # an offset inside the loop it does not), and without a test for a zero value (an exact
    # zero subtracts nothing; the test keeps them from vectorising): 28 us a solve on blade
    # IV at 64 elements, 57 us with both
    for j in range(n - 1):
        p = pivots[j]
        value = right[p]
        right[p] = right[j]
        right[j] = value
        first = below[j]
        reach = below[j + 1] - first
        rows = right[j + 1:j + 1 + reach]
        column = multipliers[first:first + reach]
        for k in range(reach):
            rows[k] -= column[k] * value
    for j in range(n - 1, -1, -1):
        value = right[j] / diagonal[j]
        right[j] = value
        first = above[j]
        reach = above[j + 1] - first
        rows = right[j - reach:j]
        column = upper[first:first + reach]
        for k in range(reach):
            rows[k] -= column[k] * value
    for k in range(index.size):
        out[k] = right[index[k]]


@njit(cache=True, nogil=True)
def _band_lu_solve_columns(factor, pivots, index, load, out):
    """_band_lu_solve of every column of ``load`` (n_free, k) into ``out``, in one call."""
    for c in range(load.shape[1]):
        _band_lu_solve(factor, pivots, index, load[:, c], out[:, c])


@njit(cache=True, nogil=True)
def _assemble(band_general, curvature, coupling, compliance, index, general_half_band,
              half_band, out):
    """The augmented band (LAPACK's dgbtrf layout, kl = ku = HALF_BAND) of the saddle-point
    system: K_0 (the general band of the free values, rows u + i - j) with the element matrices
    ``curvature`` added, the couplings B (n, 2, STIFF, 18) of each element's values to its
    resultants and their compliances -D^-1 (n, 2, STIFF, STIFF); ``index``: the augmented index
    of every free value."""
    u = general_half_band
    kv = 2 * half_band
    n_free = band_general.shape[1]
    out[:, :] = 0.0
    for j in range(n_free):
        for i in range(max(0, j - u), min(n_free, j + u + 1)):
            value = band_general[u + i - j, j]
            if value != 0.0:
                out[kv + index[i] - index[j], index[j]] += value
    stiff = coupling.shape[2]
    chunk = 12 + 2 * stiff
    for e in range(curvature.shape[0]):
        for a in range(18):
            i = 12 * e + a - 6
            if i < 0:
                continue
            row = index[i]
            for b in range(18):
                j = 12 * e + b - 6
                if j >= 0:
                    out[kv + row - index[j], index[j]] += curvature[e, a, b]
            for q in range(2):
                for k in range(stiff):
                    force = chunk * e + 6 + stiff * q + k
                    value = coupling[e, q, k, a]
                    out[kv + force - row, row] += value
                    out[kv + row - force, force] += value
        for q in range(2):
            for k in range(stiff):
                for m in range(stiff):
                    first = chunk * e + 6 + stiff * q
                    out[kv + k - m, first + m] += compliance[e, q, k, m]


@dataclass(frozen=True)
class SpeedFreeParts:
    """What the mixed tangents of one statics model share over speeds and states: P at the
    Gauss points, the model with C_0 in place of C in its station table, the compliances
    -D^-1 and the augmented index of every free value (speed_free_parts)."""

    projection: np.ndarray
    rest_model: fem_statics.StaticModel
    compliance: np.ndarray
    index: np.ndarray


def speed_free_parts(model: fem_statics.StaticModel) -> SpeedFreeParts:
    """The SpeedFreeParts of the model (penalty_split, module docstring), built afresh: the
    caller keeps them (symblade.analysis.deformed_modes.ModalModel, or PARTS)."""
    projection, stiff, rest = penalty_split(model)
    weights = model.lengths[:, None] * kernels.statics_module().GAUSS_WEIGHTS[None, :]
    compliance = -np.linalg.inv(weights[..., None, None] * stiff)
    table = model.table.copy()
    columns = kernels.statics_module().STATION_PARAMETERS
    for i in range(6):
        for j in range(i, 6):
            table[..., columns.index(f"C_{i + 1}{j + 1}")] = rest[..., i, j]
    return SpeedFreeParts(projection, replace(model, table=table), compliance,
                          _new_index(6 * (model.n_nodes - 1)))


# the speed-free parts of the last few models, for callers that do not keep them
PARTS = ValueCache(8)


def _parts(model: fem_statics.StaticModel) -> SpeedFreeParts:
    return PARTS.get(
        ("mixed", model.n_elements, model.lengths, model.table, model.stiffness, model.blade),
        lambda: speed_free_parts(model))


class MixedTangent:
    """The factorised saddle-point system of K_T (module docstring) at the nodal values
    ``nodes`` under ``loads``; ``solver()`` the symblade.linalg.gyroscopic.StiffnessSolver of
    its solves with K_T.  ``parts``: the model's speed_free_parts where the caller keeps them
    (else kept by value, PARTS)."""

    def __init__(self, model: fem_statics.StaticModel, nodes: np.ndarray,
                 loads: fem_statics.StaticLoads, parts: SpeedFreeParts | None = None):
        statics = kernels.statics_module()
        parts = _parts(model) if parts is None else parts
        projection, compliance, self.index = parts.projection, parts.compliance, parts.index
        table = parts.rest_model.loaded_table(loads, 1.0)
        n = model.n_elements
        contiguous = np.ascontiguousarray(nodes)
        state = fem_statics.linearise(model, contiguous, table, loads, 1.0)
        strains = np.empty(model.gauss_span.shape + (6,))
        jacobians = np.empty(model.gauss_span.shape + (6, fem_statics.ELEMENT_VALUES))
        statics.element_strains(contiguous, model.lengths, table, strains, jacobians)
        # the geometric part takes the resultants in equilibrium with the loads in place of
        # C e (whose stiff part rests on strains at round-off times the penalty): K_0 holds
        # C_0 e, and the rest balances the residual of K_0's potential (its loads less C_0 e)
        stress = equilibrium_resultants(model, jacobians, state.residual)
        curvature = np.empty((n, fem_statics.ELEMENT_VALUES, fem_statics.ELEMENT_VALUES))
        statics.element_strain_curvature(contiguous, model.lengths, table,
                                         np.ascontiguousarray(stress), curvature)
        self.size = _CHUNK * n
        band = np.empty((3 * HALF_BAND + 1, self.size), order="F")  # dgbtrf factorises in place
        _assemble(state.band, curvature, np.ascontiguousarray(projection @ jacobians),
                  compliance, self.index, fem_statics.HALF_BAND, HALF_BAND, band)
        self.pivots, info = band_lu_factor(band, HALF_BAND, HALF_BAND)
        if info != 0:
            raise np.linalg.LinAlgError(f"the mixed tangent is singular (pivot {info})")
        self.factor = _packed(band, HALF_BAND)

    def solve(self, load: np.ndarray) -> np.ndarray:
        """K_T^-1 load for a vector (n_free,) or columns (n_free, k)."""
        out = np.empty(load.shape)
        self._into(load, out)
        return out

    def _into(self, load, out):
        if load.ndim == 1:
            _band_lu_solve(self.factor, self.pivots, self.index, load, out)
            return
        _band_lu_solve_columns(self.factor, self.pivots, self.index, load, out)

    def solver(self) -> StiffnessSolver:
        """The StiffnessSolver of symblade.linalg.gyroscopic: its solves with K_T."""
        return StiffnessSolver(self._into, self._into)

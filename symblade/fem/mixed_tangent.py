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

The system is factorised by LAPACK's band LU (partial pivoting) with the unknowns ordered element
by element (the element's middle node, its resultants at the two Gauss points, its end node).
"""
from __future__ import annotations

import numpy as np
import scipy.linalg.lapack as lapack
import scipy.sparse as sps
import scipy.sparse.linalg as spl

from . import kernels, sections
from . import statics as fem_statics
from .blade import Section
from .matrix_section import centring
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
    values = fem_statics.gauss_point_sections(model.blade, model.gauss_span)
    s = centring((values["eta_N"], values["zeta_N"]), (values["eta_S"], values["zeta_S"]))
    # the stiff strains' columns of S^-1 are unit vectors (S's off-diagonal entries are in the
    # curvatures' columns): their centred stiffness is C's own block
    stiff = model.stiffness[..., :STIFF, :STIFF]
    projection = s[..., :STIFF, :]
    rest = model.stiffness - np.swapaxes(projection, -1, -2) @ stiff @ projection
    return projection, stiff, rest


def _new_index(n_free: int) -> np.ndarray:
    """The augmented system's index of every free nodal value (node m's six values: after its
    element's start node when m is a middle node, after the shear forces when an end node)."""
    node = np.arange(n_free) // 6 + 1
    component = np.arange(n_free) % 6
    element = (node - 1) // 2
    return np.where(node % 2 == 1, _CHUNK * element, _CHUNK * element + 6 + 2 * STIFF) + component


def equilibrium_resultants(model: fem_statics.StaticModel, jacobians: np.ndarray,
                            residual: np.ndarray) -> np.ndarray:
    """(n_elements, 2, 6): the change of the Gauss points' resultants that brings them into
    equilibrium with the loads, ``sum_(e, q) w_q h_e J_eq^T delta_sigma_eq = -residual`` (the
    free values' residual of the resultants C e).  The cantilever is statically determinate in
    the discrete sense too: twelve resultants per element against twelve free values (its
    middle and end nodes), so the system is square and, element by element from the tip,
    triangular in blocks; zero at an exact equilibrium."""
    n = model.n_elements
    weights = model.lengths[:, None] * kernels.statics_module().GAUSS_WEIGHTS[None, :]
    values = weights[:, :, None, None] * jacobians  # (n, q, 6, 18)
    element = np.arange(n)[:, None, None, None]
    rows = np.broadcast_to(12 * element + np.arange(fem_statics.ELEMENT_VALUES) - 6,
                           values.shape)
    columns = np.broadcast_to(12 * element + 6 * np.arange(2)[None, :, None, None] +
                              np.arange(6)[None, None, :, None], values.shape)
    keep = rows >= 0
    system = sps.csc_matrix((values[keep], (rows[keep], columns[keep])), shape=(12 * n, 12 * n))
    return spl.splu(system).solve(-residual).reshape(n, 2, 6)


class MixedTangent:
    """The factorised saddle-point system of K_T (module docstring) at the nodal values
    ``nodes`` under ``loads``; ``solver()`` the symblade.linalg.gyroscopic.StiffnessSolver of
    its solves with K_T."""

    def __init__(self, model: fem_statics.StaticModel, nodes: np.ndarray,
                 loads: fem_statics.StaticLoads):
        statics = kernels.statics_module()
        projection, shear, rest = penalty_split(model)
        n = model.n_elements
        columns = statics.STATION_PARAMETERS
        table = model.loaded_table(loads, 1.0)
        for i in range(6):
            for j in range(i, 6):
                table[..., columns.index(f"C_{i + 1}{j + 1}")] = rest[..., i, j]
        contiguous = np.ascontiguousarray(nodes)
        state = fem_statics.linearise(model, contiguous, table, loads, 1.0)
        strains = np.empty(model.gauss_span.shape + (6,))
        jacobians = np.empty(model.gauss_span.shape + (6, fem_statics.ELEMENT_VALUES))
        statics.element_strains(contiguous, model.lengths, table, strains, jacobians)
        # the geometric part takes the resultants in equilibrium with the loads in place of
        # C e (which rests on shear strains at round-off, times the penalty): the kernels'
        # C_0 e is in K_0, the rest added.  The loads' generalised forces are the residual of
        # the potential without strain energy.
        unstrained = model.loaded_table(loads, 1.0)
        for i in range(6):
            for j in range(i, 6):
                unstrained[..., columns.index(f"C_{i + 1}{j + 1}")] = 0.0
        loading = fem_statics.linearise(model, contiguous, unstrained, loads, 1.0).residual
        stress = equilibrium_resultants(model, jacobians, loading) - \
            np.einsum("eqij,eqj->eqi", rest, strains)
        curvature = np.empty((n, fem_statics.ELEMENT_VALUES, fem_statics.ELEMENT_VALUES))
        statics.element_strain_curvature(contiguous, model.lengths, table,
                                         np.ascontiguousarray(stress), curvature)
        n_free = state.band.shape[1]
        added = np.empty_like(state.band)
        fem_statics._scatter(np.zeros((n, fem_statics.ELEMENT_VALUES)), curvature,
                             np.empty(n_free), added, np.empty(6))
        self.n_free = n_free
        self.index = _new_index(n_free)
        size = _CHUNK * n
        band = np.zeros((3 * HALF_BAND + 1, size))
        u = fem_statics.HALF_BAND
        rows, cols = np.nonzero(np.ones_like(state.band, dtype=bool))
        free_rows = rows - u + cols  # the general band's row u + i - j holds A[i, j]
        keep = (free_rows >= 0) & (free_rows < n_free)
        i, j = self.index[free_rows[keep]], self.index[cols[keep]]
        values = (state.band + added)[rows[keep], cols[keep]]
        # the general band also holds the structural zeros between nodes of different elements
        coupled = np.abs(i - j) <= HALF_BAND
        self._add(band, i[coupled], j[coupled], values[coupled])
        # B = P J on the element's values, and -D^-1 on the shear forces
        weights = model.lengths[:, None] * statics.GAUSS_WEIGHTS[None, :]
        coupling = projection @ jacobians  # (n, 2, STIFF, 18)
        element_free = 12 * np.arange(n)[:, None] + np.arange(fem_statics.ELEMENT_VALUES) - 6
        force_index = _CHUNK * np.arange(n)[:, None, None] + 6 + \
            STIFF * np.arange(2)[None, :, None] + np.arange(STIFF)[None, None, :]  # (n, q, k)
        valid = element_free >= 0
        value_index = np.where(valid, self.index[np.maximum(element_free, 0)], -1)
        r = np.broadcast_to(force_index[..., None], coupling.shape)
        c = np.broadcast_to(value_index[:, None, None, :], coupling.shape)
        mask = np.broadcast_to(valid[:, None, None, :], coupling.shape)
        self._add(band, r[mask], c[mask], coupling[mask])
        self._add(band, c[mask], r[mask], coupling[mask])
        compliance = -np.linalg.inv(weights[..., None, None] * shear)  # (n, q, STIFF, STIFF)
        r = np.broadcast_to(force_index[..., :, None], compliance.shape)
        c = np.broadcast_to(force_index[..., None, :], compliance.shape)
        self._add(band, r.ravel(), c.ravel(), compliance.ravel())
        self.factor, self.pivots, info = lapack.dgbtrf(band, HALF_BAND, HALF_BAND)
        if info != 0:
            raise np.linalg.LinAlgError(f"the mixed tangent is singular (pivot {info})")
        self.size = size

    @staticmethod
    def _add(band, rows, cols, values):
        np.add.at(band, (2 * HALF_BAND + rows - cols, cols), values)

    def solve(self, load: np.ndarray) -> np.ndarray:
        """K_T^-1 load for a vector (n_free,) or columns (n_free, k)."""
        right = np.zeros((self.size,) + load.shape[1:])
        right[self.index] = load
        out, info = lapack.dgbtrs(self.factor, HALF_BAND, HALF_BAND, right, self.pivots)
        return out[self.index]

    def solver(self):
        def vector(load, out):
            out[:] = self.solve(load)

        def columns(load, out):
            out[:] = self.solve(load)

        return StiffnessSolver(vector, columns)

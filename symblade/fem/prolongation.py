"""Fine-mesh modes from a coarse mesh (nested iteration): prolongation and the start block.

A coarse mesh's modes, written on a fine mesh, are a start block for
symblade.linalg.block_krylov.refine_modes, which turns them into the fine mesh's own modes to the
solver's tolerance.  The coarse fields are evaluated with the element's shape functions (the
generated ``shape_functions_order{p}``, so the coarse bubbles count) at the fine nodes, and the
fine bubbles of u and phi are fitted at interior points of each fine element: a fine mesh that
subdivides the coarse one represents the coarse fields exactly.  On any other fine mesh the
error is a wiggle at the scale of a fine element, a combination of the fine mesh's highest
modes, which the solver's first application of the shift-invert operator damps by the ratio of
their frequencies to the wanted ones.  What remains is the coarse mesh's own discretisation
error, which falls as its element length cubed (docs/performance-notes.md).
"""
from __future__ import annotations

import numpy as np

from ..kernel_cache import njit
from .assembly import NODE_DOFS, SHEAR_DOFS, dofs_per_element_block, element_dof_map
from .quadrature import element_shape_values

FIELD_ROWS = (0, 2, 3, 5, 6, 8)  # u, v, dv, w, dw, phi of the field vector g (theory.kinematics)
SHEAR_ROWS = (10, 12)  # gamma_y, gamma_z


def _shape_polynomials(order: int, length: float, rows=FIELD_ROWS) -> np.ndarray:
    """(degree + 1, len(rows), n_element_dofs): coefficients in xi of the shape functions of
    the fields ``rows`` of g."""
    degree = max(3, order)
    samples = np.linspace(0.0, 1.0, degree + 1)
    values = element_shape_values(order, samples, length)[:, list(rows)]
    vandermonde = np.vander(samples, degree + 1, increasing=True)
    return np.linalg.solve(vandermonde, values.reshape(degree + 1, -1)).reshape(
        degree + 1, len(rows), -1)


def prolongate(vectors: np.ndarray, coarse_positions: np.ndarray, order: int,
               fine_positions: np.ndarray, root_free: tuple = (),
               shear_flexible: bool = False) -> np.ndarray:
    """Global DOF vectors (n_coarse_dofs, k) of a uniform coarse mesh -> the fine mesh's.

    Both meshes are uniform (symblade.fem.assembly) and span the same blade; ``order`` is the
    elements' axial/twist degree.  The fine nodal values are the coarse fields at the fine nodes;
    the fine bubbles of u and phi are fitted at interior points of each fine element, so a fine
    mesh that subdivides the coarse one represents the coarse fields exactly.  ``root_free``:
    the root's free values (symblade.fem.assembly), the same on both meshes.  The shear strains
    of a fine element (``shear_flexible``) are the coarse ones at its ends."""
    if np.iscomplexobj(vectors):  # the map is real
        k = vectors.shape[1]
        both = prolongate(np.hstack([vectors.real, vectors.imag]), coarse_positions, order,
                          fine_positions, root_free, shear_flexible)
        out = np.empty((both.shape[0], k), dtype=complex)
        out.real, out.imag = both[:, :k], both[:, k:]
        return out
    coarse_elements = coarse_positions.size - 1
    h = (coarse_positions[-1] - coarse_positions[0]) / coarse_elements
    coarse_map = element_dof_map(coarse_elements, order, root_free, shear_flexible)
    n = coarse_map.shape[1]
    polynomials = np.ascontiguousarray(_shape_polynomials(order, h)[:, :, :n])
    padded = np.vstack([vectors, np.zeros((1, vectors.shape[1]))])  # index -1: the clamped root
    element_values = np.ascontiguousarray(padded[coarse_map])
    fine_elements = fine_positions.size - 1
    fine_h = (fine_positions[-1] - fine_positions[0]) / fine_elements
    bubbles = order - 1
    interior = np.arange(1, bubbles + 1) / (bubbles + 1)  # where the fine bubbles are fitted
    fine_shapes = np.einsum("pd,dfj->pfj", interior[:, None] ** np.arange(polynomials.shape[0]),
                            _shape_polynomials(order, fine_h))  # (points, 6, element dofs)
    fitted = [np.linalg.inv(fine_shapes[:, field, first:first + bubbles]) if bubbles else
              np.zeros((0, 0)) for field, first in ((0, 2 * NODE_DOFS),
                                                    (5, 2 * NODE_DOFS + bubbles))]
    r = len(root_free)
    out = np.zeros((r + fine_elements * dofs_per_element_block(order, shear_flexible),
                    vectors.shape[1]))
    out[:r] = vectors[:r]
    fine_map = element_dof_map(fine_elements, order, root_free, shear_flexible)
    _carry(polynomials, element_values, h, fine_h, interior, fine_shapes, np.array(fitted),
           fine_map, out)
    if shear_flexible:
        shear = np.ascontiguousarray(_shape_polynomials(order, h, SHEAR_ROWS)[:, :, :n])
        _shear_strains(shear, element_values, h, fine_h, fine_map, out)
    return out


@njit(cache=True, nogil=True)
def _shear_strains(polynomials, element_values, h, fine_h, dof_map, out):
    """The fine elements' shear strains (the last SHEAR_DOFS of each: gamma_y, gamma_z at the
    element's two ends) from the coarse fields just inside each end."""
    first = dof_map.shape[1] - 4
    values = np.empty((2, out.shape[1]))
    for e in range(dof_map.shape[0]):
        for end in range(2):
            x = (e + end + (1e-9 if end == 0 else -1e-9)) * fine_h
            _coarse_fields(polynomials, element_values, h, x, values)
            for strain in range(2):
                row = dof_map[e, first + 2 * strain + end]
                for c in range(out.shape[1]):
                    out[row, c] = values[strain, c]


@njit(cache=True, nogil=True)
def _coarse_fields(polynomials, element_values, h, x, out):
    """out (fields, k) = the coarse mesh's fields (rows of ``polynomials``) at span position x
    (from the root)."""
    coarse_elements = element_values.shape[0]
    element = min(max(int(x / h), 0), coarse_elements - 1)
    xi = x / h - element
    for f in range(out.shape[0]):
        for c in range(out.shape[1]):
            out[f, c] = 0.0
    for f in range(polynomials.shape[1]):
        for j in range(polynomials.shape[2]):
            shape, power = 0.0, 1.0
            for d in range(polynomials.shape[0]):
                shape += polynomials[d, f, j] * power
                power *= xi
            if shape != 0.0:
                for c in range(out.shape[1]):
                    out[f, c] += shape * element_values[element, j, c]


@njit(cache=True, nogil=True)
def _carry(polynomials, element_values, h, fine_h, interior, fine_shapes, fitted, dof_map, out):
    """The loop of prolongate over the fine elements, root to tip (see there)."""
    node = NODE_DOFS
    k = out.shape[1]
    bubbles = interior.size
    inboard, outboard = np.empty((node, k)), np.empty((node, k))
    _coarse_fields(polynomials, element_values, h, 0.0, inboard)  # the root's values
    fields, rest = np.empty((node, k)), np.empty((bubbles, k))
    for e in range(dof_map.shape[0]):
        _coarse_fields(polynomials, element_values, h, (e + 1) * fine_h, outboard)
        for f in range(node):
            for c in range(k):
                out[dof_map[e, node + f], c] = outboard[f, c]
        for which in range(2):  # the bubbles of u and phi
            field = 0 if which == 0 else 5
            first = 2 * node + which * bubbles
            for i in range(bubbles):
                _coarse_fields(polynomials, element_values, h, (e + interior[i]) * fine_h, fields)
                for c in range(k):
                    value = fields[field, c]
                    for j in range(node):
                        value -= fine_shapes[i, field, j] * inboard[j, c]
                        value -= fine_shapes[i, field, node + j] * outboard[j, c]
                    rest[i, c] = value
            for r in range(bubbles):
                row = dof_map[e, first + r]
                for c in range(k):
                    value = 0.0
                    for i in range(bubbles):
                        value += fitted[which, r, i] * rest[i, c]
                    out[row, c] = value
        inboard, outboard = outboard, inboard

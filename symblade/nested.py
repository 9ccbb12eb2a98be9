"""Fine-mesh modes from a coarse mesh (nested iteration): prolongation and the start block.

A coarse mesh's modes, written on a fine mesh, are a start block for
symblade.block_krylov.refine_modes, which turns them into the fine mesh's own modes to the
solver's tolerance.  The coarse fields are evaluated with the element's shape functions (the
generated ``shape_functions_order{p}``, so the coarse bubbles count) at the fine nodes; the fine
bubbles are left zero.  The error of that is a wiggle at the scale of a fine element, a
combination of the fine mesh's highest modes, which the solver's first application of the
shift-invert operator damps by the ratio of their frequencies to the wanted ones.
"""
from __future__ import annotations

import numpy as np

from . import kernels
from .assembly import NODE_DOFS, element_dof_map, nodal_index_table

FIELD_ROWS = (0, 2, 3, 5, 6, 8)  # u, v, v', w, w', phi of the field vector g (theory.kinematics)


def _shape_polynomials(order: int, length: float) -> np.ndarray:
    """(degree + 1, 6, n_element_dofs): coefficients in xi of the nodal fields' shape functions."""
    kernel = getattr(kernels.station_module(), f"shape_functions_order{order}")
    degree = max(3, order)
    samples = np.linspace(0.0, 1.0, degree + 1)
    values = []
    for xi in samples:
        out = np.empty((10, kernels.element_module(order).N_DOFS))
        kernel(float(xi), float(length), out)
        values.append(out[list(FIELD_ROWS)])
    vandermonde = np.vander(samples, degree + 1, increasing=True)
    return np.linalg.solve(vandermonde, np.array(values).reshape(degree + 1, -1)).reshape(
        degree + 1, len(FIELD_ROWS), -1)


def prolongate(vectors: np.ndarray, coarse_positions: np.ndarray, order: int,
               fine_positions: np.ndarray) -> np.ndarray:
    """Global DOF vectors (n_coarse_dofs, k) of a uniform coarse mesh -> the fine mesh's.

    Both meshes are uniform (symblade.assembly) and span the same blade; ``order`` is the
    elements' axial/twist degree.  The fine nodal values are the coarse fields at the fine nodes;
    the fine bubbles of u and phi are fitted at interior points of each fine element, so a fine
    mesh that subdivides the coarse one represents the coarse fields exactly."""
    if np.iscomplexobj(vectors):  # the map is real
        k = vectors.shape[1]
        both = prolongate(np.hstack([vectors.real, vectors.imag]), coarse_positions, order,
                          fine_positions)
        out = np.empty((both.shape[0], k), dtype=complex)
        out.real, out.imag = both[:, :k], both[:, k:]
        return out
    coarse_elements = coarse_positions.size - 1
    h = (coarse_positions[-1] - coarse_positions[0]) / coarse_elements
    polynomials = _shape_polynomials(order, h)
    padded = np.vstack([vectors, np.zeros((1, vectors.shape[1]))])  # index -1: the clamped root
    element_values = padded[element_dof_map(coarse_elements, order)]  # (elements, dofs, k)

    def coarse_fields(x):
        """(points, 6, k): u, v, v', w, w', phi of the coarse mesh at ascending span positions x."""
        local = (x - coarse_positions[0]) / h
        element = np.clip(local.astype(np.int64), 0, coarse_elements - 1)
        powers = (local - element)[:, None] ** np.arange(polynomials.shape[0])
        shape = (powers @ polynomials.reshape(polynomials.shape[0], -1)).reshape(
            x.size, len(FIELD_ROWS), -1)
        values = np.empty((x.size, len(FIELD_ROWS), vectors.shape[1]))
        bounds = np.searchsorted(element, np.arange(coarse_elements + 1))
        for e in np.flatnonzero(np.diff(bounds)):  # one product per coarse element
            points = slice(bounds[e], bounds[e + 1])
            values[points] = shape[points] @ element_values[e]
        return values

    fine_elements = fine_positions.size - 1
    out = np.zeros((fine_elements * (NODE_DOFS + 2 * (order - 1)), vectors.shape[1]))
    rows = nodal_index_table(fine_elements, order)[1:]  # (fine nodes, 6)
    dof_map = element_dof_map(fine_elements, order)
    bubbles = order - 1
    if bubbles:
        fine_h = (fine_positions[-1] - fine_positions[0]) / fine_elements
        interior = np.arange(1, bubbles + 1) / (bubbles + 1)
        fine_shapes = np.einsum("pd,dfj->pfj", interior[:, None] ** np.arange(
            polynomials.shape[0]), _shape_polynomials(order, fine_h))  # (points, 6, dofs)
    for chunk in np.array_split(np.arange(fine_elements), max(1, fine_elements // 2048)):
        out[rows[chunk].ravel()] = coarse_fields(fine_positions[chunk + 1]).reshape(
            -1, vectors.shape[1])
        if not bubbles:
            continue
        x = fine_positions[chunk][:, None] + interior[None, :] * fine_h
        target = coarse_fields(x.ravel()).reshape(chunk.size, bubbles, 6, -1)
        nodal = out[np.where(dof_map[chunk, :2 * NODE_DOFS] >= 0, dof_map[chunk, :2 * NODE_DOFS],
                             out.shape[0] - 1)]
        nodal[dof_map[chunk, :2 * NODE_DOFS] < 0] = 0.0  # the clamped root
        for field, first in ((0, 2 * NODE_DOFS), (5, 2 * NODE_DOFS + bubbles)):  # u, phi
            columns = slice(first, first + bubbles)
            rest = target[:, :, field].transpose(1, 0, 2) - np.tensordot(
                fine_shapes[:, field, :2 * NODE_DOFS], nodal, axes=([1], [1]))
            amplitudes = np.tensordot(np.linalg.inv(fine_shapes[:, field, columns]), rest, 1)
            out[dof_map[chunk, columns].ravel()] = amplitudes.transpose(1, 0, 2).reshape(
                -1, vectors.shape[1])
    return out

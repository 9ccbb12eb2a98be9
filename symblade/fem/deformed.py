"""The system matrices of the geometrically exact blade linearised about a deformed state.

``M q'' + Omega G q' + K_T q = 0`` on the free nodal values of the statics' mesh (per node x, y,
z of the pitch axis and the Gibbs parameters c_x, c_y, c_z, node by node from the root; the
clamped root node removed): K_T the Hessian of the total potential of symblade.theory.statics
(strain energy and centrifugal potential), M and G the inertia of
symblade.theory.deformed_inertia (mass (D3) and gyroscopic (D4) densities), all at the
equilibrium's nodal values.  Each is a band of half-width 17 (an element couples 18
consecutive values), returned as symblade.linalg.banded.BandMatrix.
"""
from __future__ import annotations

import numpy as np

from ..kernel_cache import njit, python_twin
from . import kernels
from . import statics as fem_statics
from .axis import pitch_rotations
from ..linalg.banded import BandMatrix


def inertia_table(model: fem_statics.StaticModel) -> np.ndarray:
    """(n_elements, 3, INERTIA_PARAMETERS): the section's mass constants, undeformed section
    frame, precone and hub radius at the three-point rule's points of every element (the
    sections as the statics interpolate them, symblade.fem.statics.gauss_point_sections)."""
    inertia = kernels.deformed_inertia_module()
    points = inertia.MASS_GAUSS_POINTS
    span = model.span[:-1:2, None] + model.lengths[:, None] * points[None, :]
    table, _ = fem_statics.station_table(model.blade, span, inertia.INERTIA_PARAMETERS)
    return table


@njit(cache=True, nogil=True)
def scatter_upper(element, out):
    """Element matrices (n_elements, 18, 18) -> the upper band out[i, d] = A[i, i + d] of the
    free values (the clamped root node's six values dropped)."""
    out[:, :] = 0.0
    for e in range(element.shape[0]):
        for a in range(18):
            i = 12 * e + a - 6
            if i < 0:
                continue
            for b in range(18):
                j = 12 * e + b - 6
                if j >= i:
                    out[i, j - i] += element[e, a, b]


def inertia_matrices(model: fem_statics.StaticModel, nodes: np.ndarray,
                     table: np.ndarray | None = None):
    """(M, G): the mass and the gyroscopic matrix per unit rotor speed [rad/s] at the nodal
    values ``nodes`` (n_nodes, 6), BandMatrix of the free values; ``table``: the model's
    inertia_table, if at hand (it does not depend on the state)."""
    inertia = kernels.deformed_inertia_module()
    n = model.n_elements
    mass = np.empty((n, fem_statics.ELEMENT_VALUES, fem_statics.ELEMENT_VALUES))
    gyroscopic = np.empty_like(mass)
    inertia.element_inertia(np.ascontiguousarray(nodes), model.lengths,
                            inertia_table(model) if table is None else table, mass, gyroscopic)
    n_free = 6 * (model.n_nodes - 1)
    upper_mass = np.empty((n_free, fem_statics.HALF_BAND + 1))
    upper_gyroscopic = np.empty_like(upper_mass)
    scatter_upper(mass, upper_mass)
    scatter_upper(gyroscopic, upper_gyroscopic)
    if model.tip_parameters is not None:  # the tip body on the tip node's six values
        body_mass, body_gyroscopic = np.empty((6, 6)), np.empty((6, 6))
        kernels.deformed_tip_module().tip_inertia(np.ascontiguousarray(nodes[-1]),
                                                  model.tip_parameters, body_mass,
                                                  body_gyroscopic)
        for d in range(6):
            rows = np.arange(n_free - 6, n_free - d)
            upper_mass[rows, d] += np.diagonal(body_mass, d)
            upper_gyroscopic[rows, d] += np.diagonal(body_gyroscopic, d)
    return BandMatrix(upper_mass), BandMatrix(upper_gyroscopic, skew=True)


def tangent_stiffness(model: fem_statics.StaticModel, nodes: np.ndarray,
                      loads: fem_statics.StaticLoads) -> BandMatrix:
    """K_T: the Hessian of the total potential under the loads at ``nodes``, the upper band of
    the statics' general band (symmetric for conservative loads: no dead tip moment)."""
    state = fem_statics.linearise(model, nodes, model.loaded_table(loads, 1.0), loads, 1.0)
    return BandMatrix(general_to_upper(state.band))


def general_to_upper(band: np.ndarray) -> np.ndarray:
    """The upper band upper[i, d] = A[i, i + d] of a general band (rows u + i - j)."""
    u = fem_statics.HALF_BAND
    n = band.shape[1]
    upper = np.zeros((n, u + 1))
    for d in range(u + 1):
        upper[:n - d, d] = band[u - d, d:]
    return upper


def local_transformations_and_inverses(model: fem_statics.StaticModel, nodes: np.ndarray,
                                       offsets: np.ndarray | None = None):
    """(the local transformations, their inverses), both (n_nodes, 6, 6).

    The local transformation of a node maps increments (dx, dc) of its values to the straight
    element's components in the axes of the deformed section without its pitch and twist, ``R
    A`` (A the untwisted axis frame, symblade.fem.axis; the identity for a straight blade): the
    axial displacement of the tension centre N, the lag and flap displacements of the shear
    centre S, and the rotation vector, ``d_P = (R A)^T dx + theta x Q_x(twist + pitch) r_P``
    with ``theta = (R A)^T T(c) dc``, R and T of the node's Gibbs parameters
    (symblade.theory.statics: delta theta = T delta c, blade frame).  At S the shear strains of
    a classic section are the slopes of d_S less the rotations, so the stiffness energy of the
    penalty falls in the lag and flap blocks.  ``offsets``: the model's section_offsets, if at
    hand (they do not depend on the state).

    The map is ``O F``: F = diag((R A)^T, (R A)^T T) and O the section_offsets, the identity
    plus couplings of the displacements to the rotations only (rows 0-2, columns 3-5), whose
    square is zero; so its inverse is ``F^-1 O^-1`` with ``F^-1 = diag(R A, T^-1 R A)`` (R A a
    rotation) and ``O^-1 = 2 I - O``, T^-1 the transpose of the kernel's T^-T (no general 6 x 6
    inverse)."""
    statics = kernels.statics_module()
    gibbs = np.ascontiguousarray(nodes[:, 3:])
    rotations = fem_statics.rotation_matrices(gibbs)
    n = gibbs.shape[0]
    # the kernel gives T^-T f; its columns for f = e_k are the rows of T^-1
    inverse_transpose = np.empty((n, 3, 3))
    for k in range(3):
        forces = np.zeros((n, 3))
        forces[:, k] = 1.0
        column = np.empty((n, 3))
        statics.nodal_moments(gibbs, forces, column)
        inverse_transpose[:, :, k] = column
    if model.blade.axis is not None:
        rotations = rotations @ model.axis_frames
    offsets = section_offsets(model) if offsets is None else offsets
    maps, inverses = np.empty((n, 6, 6)), np.empty((n, 6, 6))
    _local_maps(rotations, inverse_transpose, np.ascontiguousarray(offsets), maps, inverses)
    return maps, inverses


def _local_maps_as_numpy(rotations, inverse_transpose, offsets, maps, inverses):
    """_local_maps by batched NumPy products (its Python twin)."""
    n = rotations.shape[0]
    inverse_variation = np.transpose(inverse_transpose, (0, 2, 1))  # T^-1
    transposed = np.transpose(rotations, (0, 2, 1))
    frames, inverse_frames = np.zeros((n, 6, 6)), np.zeros((n, 6, 6))
    frames[:, :3, :3] = transposed
    frames[:, 3:, 3:] = transposed @ np.linalg.inv(inverse_variation)
    inverse_frames[:, :3, :3] = rotations
    inverse_frames[:, 3:, 3:] = inverse_variation @ rotations
    maps[:] = offsets @ frames
    inverses[:] = inverse_frames @ (2.0 * np.eye(6) - offsets)


@njit(cache=True, nogil=True)
@python_twin(_local_maps_as_numpy)
def _local_maps(rotations, inverse_transpose, offsets, maps, inverses):
    """local_transformations_and_inverses per node: ``rotations`` R A, ``inverse_transpose``
    T^-T, ``offsets`` O; maps O F with F = diag((R A)^T, (R A)^T T), inverses F^-1 (2 I - O)
    with F^-1 = diag(R A, T^-1 R A), T from T^-1 by its adjugate (a 3 x 3 inverse)."""
    frames = np.zeros((6, 6))
    inverse_frames = np.zeros((6, 6))
    variation = np.empty((3, 3))
    cofactor = np.empty((3, 3))
    for node in range(rotations.shape[0]):
        t = inverse_transpose[node].T  # T^-1
        for i in range(3):
            for j in range(3):
                a, b = (i + 1) % 3, (i + 2) % 3
                c, d = (j + 1) % 3, (j + 2) % 3
                cofactor[i, j] = t[a, c] * t[b, d] - t[a, d] * t[b, c]
        determinant = t[0, 0] * cofactor[0, 0] + t[0, 1] * cofactor[0, 1] + t[0, 2] * cofactor[0, 2]
        for i in range(3):
            for j in range(3):
                variation[i, j] = cofactor[j, i] / determinant
        r = rotations[node]
        for i in range(3):
            for j in range(3):
                frames[i, j] = r[j, i]
                inverse_frames[i, j] = r[i, j]
                value = 0.0
                inverse_value = 0.0
                for k in range(3):
                    value += r[k, i] * variation[k, j]
                    inverse_value += t[i, k] * r[k, j]
                frames[3 + i, 3 + j] = value
                inverse_frames[3 + i, 3 + j] = inverse_value
        o = offsets[node]
        for i in range(6):
            for j in range(6):
                value = 0.0
                inverse_value = 0.0
                for k in range(6):
                    value += o[i, k] * frames[k, j]
                    inverse_value += inverse_frames[i, k] * ((2.0 if k == j else 0.0) - o[k, j])
                maps[node, i, j] = value
                inverses[node, i, j] = inverse_value


def section_offsets(model: fem_statics.StaticModel) -> np.ndarray:
    """(n_nodes, 6, 6): per node the map from (displacement of B, rotation) in the section's
    axes to the components of the local transformations: rows 0 at the tension centre N, rows 1
    and 2 at the shear centre S (``d_P = d_B + theta x Q_x(twist + pitch) r_P``), the rotation
    unchanged.  The sections at the nodes as the statics interpolate them (all nodes at once,
    symblade.fem.statics.gauss_point_sections)."""
    blade = model.blade
    values = fem_statics.gauss_point_sections(blade, model.span)
    twist = 0.0 if blade.axis is None else np.radians(blade.axis.twist_at(model.span))
    turn = pitch_rotations(values["pitch"] + twist)
    zero = np.zeros(model.n_nodes)
    neutral = np.einsum("nij,nj->ni", turn, np.column_stack([zero, values["eta_N"],
                                                             values["zeta_N"]]))
    shear = np.einsum("nij,nj->ni", turn, np.column_stack([zero, values["eta_S"],
                                                           values["zeta_S"]]))
    out = np.zeros((model.n_nodes, 6, 6))
    out[:, range(6), range(6)] = 1.0
    # theta x r = -skew(r) theta: row 0 at N (r_x = 0), rows 1 and 2 at S
    out[:, 0, 4], out[:, 0, 5] = neutral[:, 2], -neutral[:, 1]
    out[:, 1, 3], out[:, 1, 5] = -shear[:, 2], shear[:, 0]
    out[:, 2, 3], out[:, 2, 4] = shear[:, 1], -shear[:, 0]
    return out


def transformed_upper(upper: np.ndarray, inverse: np.ndarray) -> np.ndarray:
    """The upper band of A^-T K A^-1 for a block-diagonal A of 6x6 node blocks: ``upper`` the
    band of K on the free values (half-width 17), ``inverse`` (n_free_nodes, 6, 6) the blocks
    of A^-1.  An element couples nodes at most two apart, so K's node blocks K_ij (j - i = 0, 1,
    2) carry all of it and transform one by one, A_i^-T K_ij A_j^-1: the band is kept."""
    out = np.zeros_like(upper)
    _transformed_blocks(np.ascontiguousarray(upper), np.ascontiguousarray(inverse), out)
    return out


@njit(cache=True, nogil=True)
def _transformed_blocks(upper, inverse, out):
    """transformed_upper's node blocks: K_ij read from the upper band (the diagonal block's
    lower half mirrored from its upper), A_i^-T K_ij A_j^-1 written back on and above the
    diagonal."""
    n_nodes = inverse.shape[0]
    block = np.empty((6, 6))
    left = np.empty((6, 6))
    for i in range(n_nodes):
        for d in range(3):
            j = i + d
            if j >= n_nodes:
                break
            for a in range(6):
                for b in range(6):
                    shift = 6 * d + b - a
                    if shift >= 0:
                        block[a, b] = upper[6 * i + a, shift]
                    else:
                        block[a, b] = upper[6 * i + b, -shift]
            for a in range(6):  # A_i^-T K_ij
                for b in range(6):
                    value = 0.0
                    for k in range(6):
                        value += inverse[i, k, a] * block[k, b]
                    left[a, b] = value
            for a in range(6):  # (A_i^-T K_ij) A_j^-1, on and above the diagonal
                for b in range(6):
                    shift = 6 * d + b - a
                    if shift >= 0:
                        value = 0.0
                        for k in range(6):
                            value += left[a, k] * inverse[j, k, b]
                        out[6 * i + a, shift] = value

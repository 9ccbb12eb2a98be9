"""Static solves ``K(Omega) q = f`` of the clamped blade that keep their accuracy on fine meshes.

The stiffness of a bending beam in nodal (absolute) coordinates has a condition number growing as
n^4: its entries are of order EI/h^3 while the lowest modes see EI/L^3, so rounding the assembled
entries or factorising them costs about eps n^4 of the lowest frequencies
(docs/performance-notes.md).  The elastic energy of an element depends only on its deformation: with the rigid
transport ``P`` of the inboard node's values (u, v, dv, w, dw, phi; dv, dw the section
rotations) over the element length h,

    x_k = (q_k - P q_{k-1}, bubbles of element k),   Ks_e(q_{k-1}, q_k, b) = x_k^T D_k x_k,

D_k being the element's own stiffness clamped at its inboard node (the lower right block of the
generated Ks).  The centrifugal part E = Omega^2 (Kg - Kf) is not transport-invariant and stays in
nodal coordinates.  Eliminating x_n, x_{n-1}, ... from the tip inwards (a block Gaussian
elimination of K in deformation coordinates) carries the condensed centrifugal stiffness S_k of
the outboard blade at node k:

    H_xx = D_k + E_bb + [S_k 0; 0 0],   H_xq = E_ba + E_bb' P + [S_k P; 0],
    S_{k-1} = H_qq - H_xq^T H_xx^-1 H_xq,

where the subtracted term is small against H_qq's parts (H_xx is dominated by D_k), so nothing
cancels.  A solve then sums loads from the tip inwards and integrates deformations from the root
outwards: the operations of a statics hand calculation, accurate to rounding in any mesh.
"""
from __future__ import annotations

import numpy as np

from ..kernel_cache import njit
from ..linalg import threads

NODE = 6


@njit(cache=True, nogil=True)
def transport(length):
    """Rigid transport of (u, v, dv, w, dw, phi) over ``length``: v_b = v_a + length dv_a, ..."""
    p = np.eye(NODE)
    p[1, 2] = length
    p[3, 4] = length
    return p


@njit(cache=True, nogil=True)
def factor(clamped, centrifugal, tip, lengths):
    """Cholesky factors (lower) of H_xx and W = H_xx^-1 H_xq of every element, tip first; the
    factors' diagonals are stored inverted (1 / L_ii: the substitutions of a solve multiply
    rather than divide on their chain of dependent rows, a fifth off a solve's time).

    clamped (n, m, m): D_k; centrifugal (n, 6 + m, 6 + m): E of each element in its DOF order
    (inboard node, outboard node, bubbles); tip (6, 6): E of the tip body at the tip node.
    Returns (cholesky, coupling, root, failed): root (6, 6) is the condensed stiffness S_0 of the
    whole blade at the root node's values (the root's own terms not included), failed = -1 or
    the element whose H_xx is not positive definite (K is then not positive definite).

    Written out in scalar loops, the transports P and P^T as the two entries they add
    (_times_transport): array expressions and matrix products compile several times slower.
    Every call of a helper passes the same argument types (scalars, C-ordered arrays; no
    literal integers, no strided columns), so that each compiles for one signature only."""
    n, m = clamped.shape[0], clamped.shape[1]
    cholesky = np.zeros((n, m, m))
    coupling = np.zeros((n, m, NODE))
    condensed = tip.copy()
    hxx, hxq, column_values = np.empty((m, m)), np.empty((m, NODE)), np.empty(m)
    outboard, inboard = np.empty((NODE, NODE)), np.empty((NODE, NODE))
    for k in range(n - 1, -1, -1):
        length = lengths[k]
        e = centrifugal[k]
        for i in range(m):  # H_xx = D_k + E_bb + [S_k 0; 0 0]
            for j in range(m):
                hxx[i, j] = clamped[k, i, j] + e[NODE + i, NODE + j]
        for i in range(NODE):
            for j in range(NODE):
                hxx[i, j] += condensed[i, j]
        for i in range(m):  # H_xq = E_ba + E_bb' P + [S_k P; 0]
            for j in range(NODE):
                hxq[i, j] = e[NODE + i, j] + _times_transport(
                    e[NODE + i, NODE + j], e[NODE + i, NODE + 1], e[NODE + i, NODE + 3], j, length)
        for i in range(NODE):
            for j in range(NODE):
                hxq[i, j] += _times_transport(condensed[i, j], condensed[i, 1], condensed[i, 3], j,
                                              length)
        for i in range(m):  # hxx = L L^T
            for j in range(i + 1):
                total = hxx[i, j]
                for r in range(j):
                    total -= cholesky[k, i, r] * cholesky[k, j, r]
                if i == j:
                    if not total > 0.0:
                        return cholesky, coupling, condensed, k
                    cholesky[k, i, i] = 1.0 / np.sqrt(total)  # stored inverted
                else:
                    cholesky[k, i, j] = total * cholesky[k, j, j]
        w = coupling[k]
        for i in range(m):
            for j in range(NODE):
                w[i, j] = hxq[i, j]
        for column in range(NODE):  # (through a contiguous copy of the column, see above)
            for i in range(m):
                column_values[i] = w[i, column]
            _cholesky_solve(cholesky[k], column_values)
            for i in range(m):
                w[i, column] = column_values[i]
        # S_{k-1} = E_aa + E_ab P + P^T (E_ba' + (E_bb' + S_k) P) - H_xq^T W, symmetrised
        for i in range(NODE):
            for j in range(NODE):
                inboard[i, j] = e[i, j] + _times_transport(
                    e[i, NODE + j], e[i, NODE + 1], e[i, NODE + 3], j, length)
                outboard[i, j] = e[NODE + i, NODE + j] + condensed[i, j]
        for i in range(NODE):
            for j in range(NODE):
                condensed[i, j] = e[NODE + i, j] + _times_transport(
                    outboard[i, j], outboard[i, 1], outboard[i, 3], j, length)
        for j in range(NODE):  # P^T: rows 2 and 4 take the length times rows 1 and 3
            for i in range(NODE):
                value = condensed[i, j]
                if i == 2:
                    value += length * condensed[1, j]
                elif i == 4:
                    value += length * condensed[3, j]
                inboard[i, j] += value
        for i in range(NODE):
            for j in range(NODE):
                total = 0.0
                for r in range(m):
                    total += hxq[r, i] * w[r, j]
                outboard[i, j] = inboard[i, j] - total
        for i in range(NODE):
            for j in range(NODE):
                condensed[i, j] = 0.5 * (outboard[i, j] + outboard[j, i])
    return cholesky, coupling, condensed, -1


@njit(cache=True, nogil=True)
def _times_transport(entry, v_entry, w_entry, column, length):
    """(B P)[row, column] for six columns B of a row and the rigid transport P of ``length``
    (transport), from the row's ``entry`` B[row, column] and its v and w entries B[row, 1],
    B[row, 3]: column dv adds length times v, dw length times w."""
    value = entry
    if column == 2:
        value += length * v_entry
    elif column == 4:
        value += length * w_entry
    return value


@njit(cache=True, nogil=True)
def _cholesky_solve(lower, b):
    """b <- (L L^T)^-1 b in place; ``lower`` with its diagonal stored inverted (factor)."""
    m = lower.shape[0]
    for i in range(m):
        total = b[i]
        for r in range(i):
            total -= lower[i, r] * b[r]
        b[i] = total * lower[i, i]
    for i in range(m - 1, -1, -1):
        total = b[i]
        for r in range(i + 1, m):
            total -= lower[r, i] * b[r]
        b[i] = total * lower[i, i]


@njit(cache=True, nogil=True)
def solve(cholesky, coupling, lengths, root_index, root_cholesky, load, out):
    """out = K^-1 load in global DOFs: the free root values (root_index: which of the root
    node's six, root_cholesky: lower factor of their condensed stiffness), then per element its
    bubbles and its outboard node's values.

    Written out in scalars: the transports P and P^T touch only v, w (no matrix products),
    nothing is allocated per element, and no slice is assigned (loops compile faster)."""
    n, m = cholesky.shape[0], cholesky.shape[1]
    bubbles = m - NODE
    r = root_index.size
    deformation = np.empty((n, m))
    accumulated = np.empty(NODE)
    for c in range(NODE):  # the tip node
        accumulated[c] = load[r + (n - 1) * m + bubbles + c]
    for k in range(n - 1, -1, -1):  # loads from the tip inwards
        local = deformation[k]
        for c in range(NODE):
            local[c] = accumulated[c]
        for i in range(bubbles):
            local[NODE + i] = load[r + k * m + i]
        if k > 0 or r > 0:  # P^T s - W^T l + f of the inboard node (before l is overwritten)
            length = lengths[k]
            accumulated[2] += length * accumulated[1]
            accumulated[4] += length * accumulated[3]
            w = coupling[k]
            for c in range(NODE):
                total = 0.0
                for i in range(m):
                    total += w[i, c] * local[i]
                inboard_load = load[r + (k - 1) * m + bubbles + c] if k > 0 else 0.0
                accumulated[c] += inboard_load - total
        _cholesky_solve(cholesky[k], local)
    nodal = np.zeros(NODE)
    if r > 0:  # the root's own values from their condensed stiffness
        root = np.empty(r)
        for i in range(r):
            root[i] = accumulated[root_index[i]] + load[i]
        _cholesky_solve(root_cholesky, root)
        for i in range(r):
            nodal[root_index[i]] = root[i]
            out[i] = root[i]
    x = np.empty(m)
    for k in range(n):  # deformations from the root outwards
        w = coupling[k]
        for i in range(m):
            total = deformation[k, i]
            for c in range(NODE):
                total -= w[i, c] * nodal[c]
            x[i] = total
        length = lengths[k]
        nodal[1] += length * nodal[2]
        nodal[3] += length * nodal[4]
        for c in range(NODE):
            nodal[c] += x[c]
            out[r + k * m + bubbles + c] = nodal[c]
        for i in range(bubbles):
            out[r + k * m + i] = x[NODE + i]


@njit(cache=True, nogil=True)
def _cholesky_solve_columns(lower, b):
    """b <- (L L^T)^-1 b in place for a block of columns b (m, k); ``lower`` with its diagonal
    stored inverted (factor)."""
    m, k_columns = b.shape
    for i in range(m):
        for r in range(i):
            factor = lower[i, r]
            for j in range(k_columns):
                b[i, j] -= factor * b[r, j]
        inverse = lower[i, i]
        for j in range(k_columns):
            b[i, j] *= inverse
    for i in range(m - 1, -1, -1):
        for r in range(i + 1, m):
            factor = lower[r, i]
            for j in range(k_columns):
                b[i, j] -= factor * b[r, j]
        inverse = lower[i, i]
        for j in range(k_columns):
            b[i, j] *= inverse


def solve_columns(cholesky, coupling, lengths, root_index, root_cholesky, load, out):
    """out = K^-1 load for a block of columns (n_dofs, k), C order: ``solve`` with the inner
    loops along the columns, several times cheaper per column than one solve each; the columns
    are shared between two threads.  (``solve`` stays written for one vector: for Lanczos'
    single right-hand sides it is twice as fast as this with one column.)"""
    threads.split(_solve_column_range, load.shape[1], load.size, cholesky, coupling, lengths,
                  root_index, root_cholesky, load, out)


@njit(cache=True, nogil=True)
def _solve_column_range(cholesky, coupling, lengths, root_index, root_cholesky, load, out,
                        first, stop):
    """solve_columns for the columns first..stop-1."""
    n, m = cholesky.shape[0], cholesky.shape[1]
    bubbles = m - NODE
    r = root_index.size
    k_columns = stop - first
    deformation = np.empty((n, m, k_columns))
    accumulated = np.empty((NODE, k_columns))
    for c in range(NODE):
        for j in range(k_columns):
            accumulated[c, j] = load[r + (n - 1) * m + bubbles + c, first + j]
    for k in range(n - 1, -1, -1):  # loads from the tip inwards
        local = deformation[k]
        for c in range(NODE):
            for j in range(k_columns):
                local[c, j] = accumulated[c, j]
        for i in range(bubbles):
            for j in range(k_columns):
                local[NODE + i, j] = load[r + k * m + i, first + j]
        if k > 0 or r > 0:
            length = lengths[k]
            w = coupling[k]
            for j in range(k_columns):
                accumulated[2, j] += length * accumulated[1, j]
                accumulated[4, j] += length * accumulated[3, j]
            for c in range(NODE):
                if k > 0:
                    for j in range(k_columns):
                        accumulated[c, j] += load[r + (k - 1) * m + bubbles + c, first + j]
                for i in range(m):
                    factor = w[i, c]
                    for j in range(k_columns):
                        accumulated[c, j] -= factor * local[i, j]
        _cholesky_solve_columns(cholesky[k], local)
    nodal = np.zeros((NODE, k_columns))
    if r > 0:  # the root's own values from their condensed stiffness
        root = np.empty((r, k_columns))
        for i in range(r):
            for j in range(k_columns):
                root[i, j] = accumulated[root_index[i], j] + load[i, first + j]
        _cholesky_solve_columns(root_cholesky, root)
        for i in range(r):
            for j in range(k_columns):
                nodal[root_index[i], j] = root[i, j]
                out[i, first + j] = root[i, j]
    for k in range(n):  # deformations from the root outwards
        w = coupling[k]
        x = deformation[k]  # becomes the deformation proper, in place
        for i in range(m):
            for c in range(NODE):
                factor = w[i, c]
                for j in range(k_columns):
                    x[i, j] -= factor * nodal[c, j]
        length = lengths[k]
        for j in range(k_columns):
            nodal[1, j] += length * nodal[2, j]
            nodal[3, j] += length * nodal[4, j]
        for c in range(NODE):
            for j in range(k_columns):
                nodal[c, j] += x[c, j]
                out[r + k * m + bubbles + c, first + j] = nodal[c, j]
        for i in range(bubbles):
            for j in range(k_columns):
                out[r + k * m + i, first + j] = x[NODE + i, j]

"""The damping matrix C of a blade on a mesh (symblade.fem.damping says what it is made of):
alpha times the mass matrix plus the generated Ks of the blade with the damping's scaled section
constants."""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numba
import numpy as np

from ..linalg.banded import BandMatrix, scatter_elements
from . import assembly, kernels, sections
from .damping import blade_damping
from .matrix_section import centring
from .value_cache import ValueCache

NODE = 6


def damped_constants(values: dict, coefficients: np.ndarray) -> dict:
    """Kernel constants (by name, numbers or arrays) whose strain energy is the damping's: the
    stiffness ``S^T sqrt(B) C_c sqrt(B) S`` and the scaled pre-twist moments (module
    docstring)."""
    names = sections.stiffness_names()
    stiffness = sections.stiffness_of(values)
    s = centring((values["eta_N"], values["zeta_N"]), (values["eta_S"], values["zeta_S"]))
    inverse = np.linalg.inv(s)
    centred = np.swapaxes(inverse, -1, -2) @ stiffness @ inverse
    root = np.sqrt(coefficients)
    damped = np.swapaxes(s, -1, -2) @ (root[:, None] * centred * root[None, :]) @ s
    out = dict(values)
    out.update({names[i][j]: damped[..., i, j] for i in range(6) for j in range(i, 6)})
    strains = kernels.declarations().STRAINS
    twist = coefficients[strains.index("twist")]
    about_eta = coefficients[strains.index("curvature_eta")]
    about_zeta = coefficients[strains.index("curvature_zeta")]
    for name, factor in (("Ep2", twist), ("Ep4", twist), ("Ep2_eta", math.sqrt(twist * about_zeta)),
                         ("Ep2_zeta", math.sqrt(twist * about_eta))):
        if name in out:
            out[name] = np.asarray(values[name]) * factor
    return out


@dataclass(frozen=True)
class DampingMatrix:
    """C of a blade on a mesh: ``alpha`` times the mass matrix ``mass`` plus the strain part,
    kept as the elements' stiffness clamped at their inboard node (``clamped``, (n, m, m), the
    deformation coordinates of symblade.fem.deformation) so that products with it keep their
    digits on fine meshes, and as a band (``strain``) for the dense solver."""

    alpha: float
    mass: BandMatrix
    strain: BandMatrix
    clamped: np.ndarray
    lengths: np.ndarray
    root_free: tuple

    @property
    def shape(self) -> tuple:
        return self.mass.shape

    @cached_property
    def root_index(self) -> np.ndarray:
        """``root_free`` as the compiled product's int64 array (built once, not every step)."""
        return np.array(self.root_free, dtype=np.int64)

    def __matmul__(self, x):
        """C x for a vector or block of columns (real or complex), the strain part in
        deformation coordinates."""
        out = self.strain_times(x)
        return out + self.alpha * (self.mass @ x) if self.alpha else out

    def strain_times(self, x) -> np.ndarray:
        """C_strain x in deformation coordinates (compiled for a real vector)."""
        x = np.asarray(x)
        if x.ndim == 1 and x.dtype == np.float64:
            out = np.empty_like(x)
            deformation_product_vector(self.clamped, self.lengths, self.root_index, x, out)
            return out
        return deformation_product(self.clamped, self.lengths, self.root_free, x)

    def toarray(self) -> np.ndarray:
        dense = self.strain.toarray()
        return dense + self.alpha * self.mass.toarray() if self.alpha else dense


def deformation_product(clamped, lengths, root_free, q):
    """sum_k A_k^T D_k A_k q: the product of the assembled clamped element matrices D_k with q
    (global DOFs: the free root values, then per element its bubbles and outboard node), where
    A_k q = (q_k - P q_(k-1), bubbles of k) are element k's deformation coordinates
    (symblade.fem.deformation: P the rigid transport over the element)."""
    n, m = clamped.shape[:2]
    bubbles = m - NODE
    r = len(root_free)
    q = np.asarray(q)
    tail = q.shape[1:]
    body = q[r:].reshape(n, m, *tail)
    nodes = np.zeros((n + 1, NODE, *tail), dtype=q.dtype)
    nodes[0, list(root_free)] = q[:r]
    nodes[1:] = body[:, bubbles:]
    h = lengths.reshape(n, *([1] * len(tail)))
    deformation = np.empty((n, m, *tail), dtype=q.dtype)
    deformation[:, :NODE] = nodes[1:] - nodes[:-1]
    deformation[:, 1] -= h * nodes[:-1, 2]
    deformation[:, 3] -= h * nodes[:-1, 4]
    deformation[:, NODE:] = body[:, :bubbles]
    loads = np.einsum("kij,kj...->ki...", clamped, deformation)
    node_loads = np.zeros_like(nodes, dtype=loads.dtype)
    node_loads[1:] += loads[:, :NODE]
    node_loads[:-1] -= loads[:, :NODE]
    node_loads[:-1, 2] -= h * loads[:, 1]
    node_loads[:-1, 4] -= h * loads[:, 3]
    out = np.empty((r + n * m, *tail), dtype=loads.dtype)
    out[:r] = node_loads[0, list(root_free)]
    out_body = out[r:].reshape(n, m, *tail)
    out_body[:, :bubbles] = loads[:, NODE:]
    out_body[:, bubbles:] = node_loads[1:]
    return out


@numba.njit(cache=True, nogil=True)
def deformation_product_vector(clamped, lengths, root_index, q, out):
    """deformation_product for one real vector, compiled: out = C_strain q."""
    n, m = clamped.shape[0], clamped.shape[1]
    bubbles = m - NODE
    r = root_index.size
    inboard = np.zeros(NODE)
    for i in range(r):
        inboard[root_index[i]] = q[i]
    inboard_load = np.zeros(NODE)
    x = np.empty(m)
    out[:] = 0.0
    for k in range(n):
        h = lengths[k]
        start = r + k * m
        for c in range(NODE):
            x[c] = q[start + bubbles + c] - inboard[c]
        x[1] -= h * inboard[2]
        x[3] -= h * inboard[4]
        for b in range(bubbles):
            x[NODE + b] = q[start + b]
        for i in range(m):
            total = 0.0
            for j in range(m):
                total += clamped[k, i, j] * x[j]
            if i < NODE:
                out[start + bubbles + i] += total
                inboard_load[i] = total
            else:
                out[start + i - NODE] += total
        # the inboard node takes -P^T of the element's node load
        inboard_load[2] += h * inboard_load[1]
        inboard_load[4] += h * inboard_load[3]
        if k == 0:
            for i in range(r):
                out[i] -= inboard_load[root_index[i]]
        else:
            previous = r + (k - 1) * m + bubbles
            for c in range(NODE):
                out[previous + c] -= inboard_load[c]
        for c in range(NODE):
            inboard[c] = q[start + bubbles + c]


# The strain part of a blade's damping on a mesh, kept by value (symblade.fem.value_cache): the
# damped solves of one blade and mesh at any speed share it, as they share the assembly
# (symblade.analysis.guards.ASSEMBLED); its consumers only read it.  At most 64 MB of parts are
# kept (a 4096-element mesh's is 8.5 MB), the least recently used dropped first.
STRAIN_PARTS = ValueCache(8, max_bytes=64 << 20,
                          weight=lambda part: sum(array.nbytes for array in part))


def damping_matrix(blade, matrices) -> DampingMatrix | None:
    """The damping of ``blade`` (Blade.damping) on the mesh of ``matrices`` (its BladeMatrices,
    switched as they are solved), None without damping or with all coefficients zero."""
    damping = blade_damping(blade)
    if damping is None:
        return None
    strain, band = STRAIN_PARTS.get(
        (blade, matrices.n_elements, matrices.order, matrices.root_free,
         matrices.shear_flexible, matrices.Ks.upper.shape),
        lambda: _strain_part(blade, damping, matrices))
    return DampingMatrix(alpha=damping.mass_coefficient, mass=matrices.mass(),
                         strain=BandMatrix(band), clamped=strain,
                         lengths=np.diff(matrices.node_positions), root_free=matrices.root_free)


def _strain_part(blade, damping, matrices) -> tuple:
    """(the elements' strain damping clamped at their inboard node, the assembled band's upper
    part) of ``blade`` on the mesh of ``matrices``."""
    coefficients = damping.strain_coefficients()
    n, order = matrices.n_elements, matrices.order
    element = assembly.element_matrices(blade, n, order,
                                        lambda values: damped_constants(values, coefficients),
                                        ("Ks",))
    strain = np.ascontiguousarray(element[:, 0])
    dof_map = assembly.element_dof_map(n, order, matrices.root_free, matrices.shear_flexible)
    band = np.zeros_like(matrices.Ks.upper)
    scatter_elements(strain, dof_map, 1.0, band)
    return np.ascontiguousarray(strain[:, NODE:, NODE:]), band

"""The strain energy of a blade on a mesh by kind (flap, lag, torsion, elongation): for each kind
the generated Ks of the blade with the kind's part of its section stiffness.

A section's strain energy density 1/2 e^T C e (e the strains at the pitch axis in the section
frame) splits by kind as 1/2 e^T C_k e, C_k = S^T D_k S the kind's part of the centred stiffness
(symblade.fem.sections.kind_stiffness: its diagonal block and half of each cross term), so that
sum_k C_k = C.  Ks is affine in C: the element stiffness of the constants with C_k in place of
C and without the pre-twist moments (the helical fibres' energy, no kind's), less the one
without any section stiffness (what else Ks holds, a declared foundation say, no kind's
either), is the kind's part K_k of Ks.  q^T K_k q is then a mode's strain energy of that kind,
measured in the section's own strains as about the deformed state
(symblade.analysis.deformed_modes.kind_energies), where the blade frame's diagonal blocks of K
count a pitched or twisted section's bending in both the flap and the lag block.
"""
from __future__ import annotations

import numpy as np

from ..linalg.banded import BandMatrix, scatter_elements
from . import assembly, sections
from .dofs import COMPONENTS
from .value_cache import ValueCache

# the pre-twist moments of the helical fibres (symblade.theory.energies.strain_energy): their
# energy belongs to no kind (a twist's coupling with extension and bending)
PRETWIST_MOMENTS = ("Ep2", "Ep2_eta", "Ep2_zeta", "Ep4")


def kind_constants(values: dict, kind: str | None) -> dict:
    """Kernel constants (by name, numbers or arrays) whose strain energy is the kind's part of
    the section's: C_k in place of the stiffness, no pre-twist moments (module docstring); for
    ``kind`` None no stiffness at all (what Ks holds besides the section's: a declared
    foundation, say)."""
    names = sections.stiffness_names()
    stiffness = sections.stiffness_of(values)
    part = 0.0 * stiffness if kind is None else sections.kind_stiffness(
        stiffness, (values["eta_N"], values["zeta_N"]), (values["eta_S"], values["zeta_S"]), kind)
    out = dict(values)
    out.update({names[i][j]: part[..., i, j] for i in range(6) for j in range(i, 6)})
    out.update({name: 0.0 * np.asarray(values[name]) for name in PRETWIST_MOMENTS if name in out})
    return out


# The kinds' parts of a blade's Ks on a mesh, kept by value (symblade.fem.value_cache), as the
# assembly itself is: the solves of one blade and mesh at any speed share them.
PARTS = ValueCache(8, max_bytes=64 << 20, weight=lambda parts: sum(p.upper.nbytes for p in parts))


def kind_stiffness_matrices(matrices) -> tuple | None:
    """(K_flap, K_lag, K_torsion, K_elongation), BandMatrix in the order of COMPONENTS, of the
    blade of ``matrices`` (symblade.fem.assembly.BladeMatrices) on their mesh; None for matrices
    not assembled from a blade."""
    blade = matrices.blade
    if blade is None:
        return None
    kept = matrices.__dict__.get("_kind_parts")  # the solves of one assembly: no digest again
    if kept is not None:
        return kept

    def build():
        # Ks is affine in C: a kind's part is its Ks less the one without any section stiffness
        rest = _strain_band(blade, matrices, None)
        return tuple(BandMatrix(_strain_band(blade, matrices, kind) - rest) for kind in COMPONENTS)

    kept = PARTS.get((blade, matrices.n_elements, matrices.order, matrices.root_free,
                      matrices.shear_flexible, matrices.Ks.upper.shape), build)
    matrices.__dict__["_kind_parts"] = kept
    return kept


def _strain_band(blade, matrices, kind: str | None) -> np.ndarray:
    """The upper band of the generated Ks with kind_constants(..., kind)."""
    element = assembly.element_matrices(blade, matrices.n_elements, matrices.order,
                                        lambda values: kind_constants(values, kind), ("Ks",))
    band = np.zeros_like(matrices.Ks.upper)
    scatter_elements(element[:, 0],
                     assembly.element_dof_map(matrices.n_elements, matrices.order,
                                              matrices.root_free, matrices.shear_flexible),
                     1.0, band)
    return band

"""Structural damping of the blade: Rayleigh's and HAWC2's per-direction form, and its matrix.

The damping adds ``C q'`` to the equation of motion, ``M q'' + (G + C) q' + K q = 0``, with

    C = alpha M + C_strain,    C_strain = the stiffness matrix of the strain energy
                                          U_strain(sqrt(B) e) (symblade.theory.energies),

M the mass matrix (the kinetic energies T_mass and T_rotary, Ms + Mr) and C_strain the matrix of
the strain energy evaluated at the strains scaled per component by the square roots of their
stiffness-proportional coefficients ``B = diag(b_axial, b_shear_eta, b_shear_zeta, b_twist,
b_curvature_eta, b_curvature_zeta)`` [s]: a Rayleigh dissipation function ``1/2 (sqrt(B) e_t)^T
C_c (sqrt(B) e_t)`` in the centred strains e of the section (the axial strain of the tension
centre N, the shear strains of the shear centre S, twist and curvatures: the strains in which a
classic section is diag(EA, GA_lag, GA_flap, GJ, EI_flap, EI_lag),
symblade.fem.matrix_section.centring).  It is positive semi-definite for every section and
non-negative coefficients.  With equal coefficients b it is ``b Ks`` exactly, and for
``C = alpha M + beta Ks`` on an undamped M, Ks system each mode has the damping ratio
``zeta = alpha / (2 omega) + beta omega / 2`` (omega its undamped circular frequency).

No kernel of its own (symblade.fem.damping_matrix builds it): C_strain is the generated Ks of the same blade whose section constants
(the 6x6 stiffness at the pitch axis and the pre-twist moments) are those of the scaled strain
energy, ``S^T sqrt(B) C_c sqrt(B) S`` with the centring S.  The pre-twist moments scale with the
coefficients of the strains they couple (Ep2, Ep4 by b_twist, Ep2_eta by sqrt(b_twist
b_curvature_zeta), Ep2_zeta by sqrt(b_twist b_curvature_eta)), which is the scaled energy where
the tension centre lies on the shear centre or the coefficients are equal.  The root's springs
and the tip body's stiffness carry no stiffness-proportional damping; the tip body's mass is in
M.

HAWC2's ``damping_posdef Mx My Mz Kx Ky Kz`` (``damping_aniso``, which model converters write
for bodies with fully populated 6x6 sections, as welib's OpenFAST-to-HAWC2 converter does, is
read as the same six numbers; its own definition was not found in a public copy) names the
coefficients by HAWC2's section axes (x
chordwise, y flapwise, z along the span; symblade's eta, zeta and x).  A stiffness coefficient
belongs to the bending that deflects the section along its axis and to the shear strain along it
(Kx: chordwise, the curvature about zeta and the shear along eta; Ky: flapwise, the curvature
about eta and the shear along zeta), Kz to the torsion and the extension, as in M. H. Hansen,
"Anisotropic damping of Timoshenko beam elements", Risoe-R-1267(EN), 2001, whose per-direction
coefficients Project Chrono's ``chrono::fea::DampingCoefficients`` takes over and documents
(its x the beam axis: "damping coefficient along y axis (shear) and about z axis (bending)").  HAWCStab2's own standstill results for the DTU 10 MW blade
(CASEToolBox, casestab/tests/DTU10MW/HAWCStab2_results/blade.cmb, from its htc's
``damping_posdef 0 0 0 1.53e-3 2.55e-3 3.3e-4``) confirm the assignment: the first flap mode has
beta_effective = 2 zeta / omega = 2.53e-3 (Ky), the first edge mode 1.62e-3 (Kx), the first
torsion mode 4.4e-4 (Kz with its coupling).  The HAWC2 manual's own text of the command was not
found in a public copy.  The mass coefficients Mx My Mz [1/s] multiply the kinetic energy of the
translations along those axes: only equal ones (alpha M) are carried here, the generated kernels
having no kinetic energy per direction; unequal ones are refused by name.
"""
from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from . import kernels

# per strain of symblade.theory.parameters.STRAINS: which of the (x, y, z) coefficients (HAWC2's
# chordwise, flapwise, span/torsion) it takes
STRAIN_DIRECTIONS = {"axial": 2, "shear_eta": 0, "shear_zeta": 1, "twist": 2,
                     "curvature_eta": 1, "curvature_zeta": 0}


def _coefficients(name: str, values, count: int) -> tuple:
    if count == 1:
        values = (values,)
    elif isinstance(values, (str, bytes)) or not hasattr(values, "__len__") or \
            len(values) != count:
        raise InputError(f"Damping {name} must be {count} numbers (x, y, z), got {values!r}")
    out = []
    for value in values:
        if isinstance(value, bool) or not isinstance(value, numbers.Real) or \
                not math.isfinite(value) or value < 0:
            raise InputError(f"Damping {name} must be finite non-negative numbers, got {values!r}")
        out.append(float(value))
    return tuple(out)


@dataclass(frozen=True)
class Damping:
    """Structural damping of a blade (module docstring): ``mass`` (x, y, z) mass-proportional
    coefficients [1/s], ``stiffness`` (x, y, z) stiffness-proportional coefficients [s], both
    in HAWC2's order: x chordwise (symblade's eta, lag), y flapwise (zeta), z the span (torsion,
    extension).  Build it with ``Damping.rayleigh`` or ``Damping.hawc2``."""

    mass: tuple = (0.0, 0.0, 0.0)
    stiffness: tuple = (0.0, 0.0, 0.0)

    def __post_init__(self):
        object.__setattr__(self, "mass", _coefficients("mass", self.mass, 3))
        object.__setattr__(self, "stiffness", _coefficients("stiffness", self.stiffness, 3))
        if len(set(self.mass)) > 1:
            raise InputError(f"Damping mass coefficients per direction {self.mass!r} differ: "
                             "only equal ones (alpha M, the whole kinetic energy) are carried, "
                             "the generated kernels have no kinetic energy per direction")

    @classmethod
    def rayleigh(cls, mass: float = 0.0, stiffness: float = 0.0) -> "Damping":
        """C = alpha M + beta Ks: ``mass`` alpha [1/s], ``stiffness`` beta [s]."""
        alpha = _coefficients("rayleigh mass", mass, 1)[0]
        beta = _coefficients("rayleigh stiffness", stiffness, 1)[0]
        return cls((alpha,) * 3, (beta,) * 3)

    @classmethod
    def hawc2(cls, mass=(0.0, 0.0, 0.0), stiffness=(0.0, 0.0, 0.0)) -> "Damping":
        """HAWC2's ``damping_posdef Mx My Mz Kx Ky Kz``: ``mass`` (Mx, My, Mz) [1/s],
        ``stiffness`` (Kx, Ky, Kz) [s], in HAWC2's section axes (module docstring)."""
        return cls(mass, stiffness)

    @property
    def zero(self) -> bool:
        """No damping at all: the solve stays on the undamped (gyroscopic) path."""
        return not any(self.mass) and not any(self.stiffness)

    @property
    def mass_coefficient(self) -> float:
        """alpha [1/s] of alpha M."""
        return self.mass[0]

    def strain_coefficients(self) -> np.ndarray:
        """B per strain, in the order of symblade.theory.parameters.STRAINS [s]."""
        strains = kernels.declarations().STRAINS
        return np.array([self.stiffness[STRAIN_DIRECTIONS[s]] for s in strains])


def blade_damping(blade) -> Damping | None:
    """The blade's damping if it has any that is not zero, else None."""
    damping = getattr(blade, "damping", None)
    return None if damping is None or damping.zero else damping

"""The equation of motion as a set of named matrices (SymPy only).

Each matrix is the quadratic form of one energy density over the field vector g
(kinematics.FIELDS) or its rates, and enters the equation of motion with a role and a power of
the rotor speed Omega [rad/s]:

    sum_mass M q'' + (sum_gyroscopic + sum_damping) q' + sum_stiffness K q = 0,

each term ``factor * Omega^speed_power * matrix``.  Today's set gives equation (3) of the paper,
``(Ms + Mr) q'' + 2 Omega Dg q' + (Ks - Omega^2 Kf + Omega^2 Kg) q = 0`` (Mr: the
rotary inertia of the bending rotations, which the paper's Ms contains).  Adding a matrix (a damping
matrix, an aerodynamic stiffness) is one more entry here: code generation, assembly and the
solvers take the set as declared; a ``damping`` matrix that is not zero for a blade sends its
solve to the sparse state-space solver (symblade.linalg.state_space), one that is zero leaves it on
the gyroscopic path.  A blade's structural damping (symblade.Damping) is not a matrix of its own
here: it is made of the declared energies, alpha times the kinetic energies' mass matrices (Ms +
Mr) plus the strain energy's Ks at scaled strains (symblade.fem.damping), built from the
generated kernels.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import sympy as sp

from . import energies
from . import kinematics as kin
from . import parameters

ROLES = ("stiffness", "gyroscopic", "damping", "mass")


@dataclass(frozen=True)
class MatrixTerm:
    name: str
    role: str
    speed_power: int
    factor: float
    description: str
    density: Callable[[], sp.Matrix]  # the density over g (stiffness) or its rates
    switch: str | None = None  # a keyword of symblade.solve that leaves the term out when False

    def __post_init__(self):
        if self.role not in ROLES:
            raise ValueError(f"matrix {self.name}: role must be one of {ROLES}, got {self.role!r}")


def _stiffness(energy):
    return lambda: energies.quadratic_form(parameters.declared_as(energy()), kin.FIELDS)


def _gyroscopic():
    coupling = energies.quadratic_form(
        parameters.declared_as(energies.kinetic_energy_gyroscopic()), kin.FIELD_RATES, kin.FIELDS)
    return (coupling - coupling.T) / 2


def _mass(energy):
    return lambda: energies.quadratic_form(parameters.declared_as(energy()), kin.FIELD_RATES)


MATRICES = (
    MatrixTerm("Ks", "stiffness", 0, 1.0, "elastic stiffness (strain energy)",
               _stiffness(energies.strain_energy)),
    MatrixTerm("Kf", "stiffness", 2, -1.0, "centrifugal stiffness per Omega^2 (spin softening, "
               "propeller moment)", _stiffness(energies.centrifugal_energy)),
    MatrixTerm("Kg", "stiffness", 2, 1.0, "geometric stiffness per Omega^2 (work of the "
               "centrifugal pre-stress, and the strain energy's Hessian about its steady strain)",
               _stiffness(lambda: energies.prestress_energy() + energies.trapeze_energy())),
    MatrixTerm("Dg", "gyroscopic", 1, 2.0, "Coriolis matrix per Omega (skew)", _gyroscopic),
    MatrixTerm("Ms", "mass", 0, 1.0, "mass matrix (translational and torsional inertia)",
               _mass(energies.kinetic_energy_mass)),
    MatrixTerm("Mr", "mass", 0, 1.0, "rotary inertia of the bending rotations",
               _mass(energies.kinetic_energy_rotary), switch="rotary_inertia"),
)
MATRIX_NAMES = tuple(m.name for m in MATRICES)


def matrix_term(name: str) -> MatrixTerm:
    for term in MATRICES:
        if term.name == name:
            return term
    raise KeyError(f"no matrix {name!r} is declared in symblade/theory/equation.py")

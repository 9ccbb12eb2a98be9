"""Root conditions: springs between the blade's inboard end and the hub (SymPy only).

The root node carries the six nodal values (u, v, dv, w, dw, phi) of the blade's inboard end.
A clamped direction is removed from the system; a free one may hold a spring:

    U_root = 1/2 sum_i k_i q_i^2,

with the translational springs (axial, lag, flap) in N/m, the torsion spring and the rotational
springs about the lag axis z (q = dv) and the flap axis y (q = dw, the rotation being -dw) in
N m/rad.  A flap or lag hinge at the blade's inboard end is that end with one rotation free and
everything else clamped; an articulated rotor's hinge offset is the hub radius.
"""
from __future__ import annotations

import sympy as sp

from . import kinematics as kin

# direction name -> the nodal value it acts on (order of symblade.Root.springs' arguments)
DIRECTIONS = {"axial": "u", "lag": "v", "flap": "w", "torsion": "phi", "lag_rotation": "dv",
              "flap_rotation": "dw"}
root_springs = {name: sp.Symbol(f"root_spring_{name}", nonnegative=True) for name in DIRECTIONS}
ROOT_PARAMETERS = tuple(root_springs.values())
NODE_FIELDS = (kin.u, kin.v, kin.dv, kin.w, kin.dw, kin.phi)


def root_energy() -> sp.Expr:
    """U_root of the springs on the root node's values."""
    field = {str(f): f for f in NODE_FIELDS}
    return sum(k * field[DIRECTIONS[name]] ** 2 for name, k in root_springs.items()) / 2


def root_energies() -> dict:
    """Quadratic forms over the root node's (u, v, dv, w, dw, phi): the stiffness Ks."""
    return {"Ks": sp.hessian(root_energy(), NODE_FIELDS)}

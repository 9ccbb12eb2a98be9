"""Shape functions of the beam element on the local coordinate xi in [0, 1] (SymPy only).

Bending (v, w on the shear-centre line): Hermite cubics in the nodal values and slopes, the slope
at a node being the section's rotation (dv, dw, continuous from element to element) plus the
element's transverse shear strain there.  The shear strains gamma_y, gamma_z are linear in each
element and belong to it alone (``gamma_y_0``, ``gamma_y_1``: its values at the two ends), so
that v and w stay continuous, the rotations continuous, and the shear strains free to jump with
the section: a Timoshenko element that contains the Euler-Bernoulli one exactly (gamma = 0)
and so cannot lock in shear.  Rigid in shear, the gamma degrees of freedom are left out and the
element is the Hermite beam of the paper.  Axial displacement of N and twist about S: the linear
hat functions plus hierarchical Lobatto bubbles up to polynomial degree ``order`` (order 1 is
GYRBLAD's linear element).  Nodal values stay the values at the nodes, the bubbles vanish there.

Element degrees of freedom, in this order (``element_dof_names``):
``u_a v_a dv_a w_a dw_a phi_a  u_b v_b dv_b w_b dw_b phi_b  u_2..u_p  phi_2..phi_p``
``gamma_y_0 gamma_y_1 gamma_z_0 gamma_z_1`` (the last four only where the section is flexible in
shear).
"""
from __future__ import annotations

import sympy as sp

from . import kinematics as kin

xi = sp.Symbol("xi", real=True)
length = sp.Symbol("length", positive=True)

NODE_FIELDS = ("u", "v", "dv", "w", "dw", "phi")
SHEAR_DOFS = ("gamma_y_0", "gamma_y_1", "gamma_z_0", "gamma_z_1")
# Polynomial degrees of the axial and twist fields for which kernels are generated.
ORDERS = (1, 2, 3)


def hermite_cubics():
    """Value/slope functions on [0, L] in xi: (H_va, H_sa, H_vb, H_sb), slopes in d/dx."""
    return (1 - 3 * xi**2 + 2 * xi**3, length * (xi - 2 * xi**2 + xi**3),
            3 * xi**2 - 2 * xi**3, length * (xi**3 - xi**2))


def lobatto(order: int):
    """Hat functions then bubbles of degree 2..order: (P_k(s) - P_{k-2}(s)) / sqrt(2 (2k - 1))."""
    s = 2 * xi - 1
    functions = [1 - xi, xi]
    for k in range(2, order + 1):
        bubble = (sp.legendre(k, s) - sp.legendre(k - 2, s)) / sp.sqrt(2 * (2 * k - 1))
        functions.append(sp.expand(bubble))
    return functions


def element_dof_names(order: int):
    nodal = [f"{name}_{end}" for end in "ab" for name in NODE_FIELDS]
    bubbles = [f"{name}_{k}" for name in ("u", "phi") for k in range(2, order + 1)]
    return nodal + bubbles + list(SHEAR_DOFS)


def field_interpolation(order: int) -> sp.Matrix:
    """B(xi): the field vector g = (u, u', v, dv, dv', w, dw, dw', phi, phi', gamma_y, gamma_y',
    gamma_z, gamma_z') = B q_element (kinematics.FIELDS), dv = v' - gamma_y, dw = w' - gamma_z."""
    names = element_dof_names(order)
    n = len(names)
    index = {name: i for i, name in enumerate(names)}
    hermite = hermite_cubics()
    axial = lobatto(order)
    axial_dofs = ["u_a", "u_b"] + [f"u_{k}" for k in range(2, order + 1)]
    twist_dofs = ["phi_a", "phi_b"] + [f"phi_{k}" for k in range(2, order + 1)]

    def row(pairs):
        r = [sp.S.Zero] * n
        for dof, function in pairs:
            r[index[dof]] += function
        return r

    u_row = row(zip(axial_dofs, axial))
    phi_row = row(zip(twist_dofs, axial))
    ends = (1 - xi, xi)
    gamma_y_row = row(zip(["gamma_y_0", "gamma_y_1"], ends))
    gamma_z_row = row(zip(["gamma_z_0", "gamma_z_1"], ends))
    # the Hermite slope at a node: the rotation plus the shear strain
    v_row = row(zip(["v_a", "dv_a", "gamma_y_0", "v_b", "dv_b", "gamma_y_1"],
                    [hermite[0], hermite[1], hermite[1], hermite[2], hermite[3], hermite[3]]))
    w_row = row(zip(["w_a", "dw_a", "gamma_z_0", "w_b", "dw_b", "gamma_z_1"],
                    [hermite[0], hermite[1], hermite[1], hermite[2], hermite[3], hermite[3]]))

    def d_dx(r):
        return [sp.diff(f, xi) / length for f in r]

    def minus(a, b):
        return [p - q for p, q in zip(a, b)]

    lag_rotation = minus(d_dx(v_row), gamma_y_row)
    flap_rotation = minus(d_dx(w_row), gamma_z_row)
    rows = [u_row, d_dx(u_row), v_row, lag_rotation, d_dx(lag_rotation),
            w_row, flap_rotation, d_dx(flap_rotation), phi_row, d_dx(phi_row),
            gamma_y_row, d_dx(gamma_y_row), gamma_z_row, d_dx(gamma_z_row)]
    assert len(rows) == len(kin.FIELDS)
    return sp.Matrix(rows).applyfunc(sp.expand)

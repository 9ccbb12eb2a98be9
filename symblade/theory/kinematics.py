"""Kinematics of a rigid cross-section of a rotating beam (SymPy only).

Frames and conventions (docs/theory.md):

* rotating blade frame: x radial along the span, y lag (in the rotor plane), z flap (parallel to
  the rotor axis); the rotor turns with Omega about +z;
* section coordinates (eta, zeta) are (y, z) at zero pitch; the pitch angle theta rotates the whole
  section about x: ``y = eta cos(theta) - zeta sin(theta)``, ``z = eta sin(theta) + zeta cos(theta)``;
* characteristic points, all given in the section frame relative to the pitch axis B:
  centre of gravity M, neutral (tension) axis N, shear centre S.

Displacement field (the cross-section rigid in its plane): a section point at
offset ``r`` from the span axis moves to ``x e1 + r_S + U_S + R (r - r_S)`` with ``U_S`` the
displacement of the shear centre and ``R`` the section rotation with rotation vector
``th = (phi, -dw, dv)``: ``dv`` and ``dw`` are the section's lag and flap rotations, which differ
from the slopes of S's line by the transverse shear strains, ``v_S' = dv + gamma_y`` and
``w_S' = dw + gamma_z`` (Timoshenko).  Rigid in shear, gamma = 0 and the rotations are the
slopes (Euler-Bernoulli).  The axial degree of freedom is the displacement ``u`` of the neutral
axis N.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from . import parameters

# The declared kernel and blade constants (symblade.theory.parameters), by name.
stiffness_matrix = parameters.stiffness_matrix()  # 6x6 at the pitch axis, section frame
pretwist_moments = parameters.symbol("pretwist_moments")
mass_per_length = parameters.symbol("mass_per_length")
mass_inertia_flap = parameters.symbol("mass_inertia_flap")  # integral of rho zeta^2 about M
mass_inertia_lag = parameters.symbol("mass_inertia_lag")  # integral of rho eta^2 about M
mass_product_of_inertia = parameters.symbol("mass_product_of_inertia")  # rho eta zeta about M
center_of_gravity = parameters.symbol("center_of_gravity")
neutral_axis = parameters.symbol("neutral_axis")
shear_center = parameters.symbol("shear_center")
pitch = parameters.symbol("pitch_deg")  # radians in the theory
precone = parameters.symbol("precone_deg")  # radians in the theory

# Pre-twist: the rate d(pitch)/dx [rad/m] of a blade whose sections turn along the span, derived
# by the assembler from the pitch distribution.
twist_rate = sp.Symbol("twist_rate", real=True)

# Local coordinates of a section point relative to M (mass integrals) or N (stiffness integrals),
# along the section's own axes.
local_eta, local_zeta = sp.symbols("eta_local zeta_local", real=True)

# The displacement fields at a span station and their span derivatives (the "field vector" g).
u, du = sp.symbols("u du")  # axial displacement of N and its span derivative
v, dv, ddv = sp.symbols("v dv ddv")  # lag displacement of S, lag rotation and its derivative
w, dw, ddw = sp.symbols("w dw ddw")  # flap displacement of S, flap rotation and its derivative
phi, dphi = sp.symbols("phi dphi")  # twist about S
gamma_y, dgamma_y = sp.symbols("gamma_y dgamma_y")  # lag (y) transverse shear strain at S
gamma_z, dgamma_z = sp.symbols("gamma_z dgamma_z")  # flap (z) transverse shear strain at S
FIELDS = (u, du, v, dv, ddv, w, dw, ddw, phi, dphi, gamma_y, dgamma_y, gamma_z, dgamma_z)
# Their time derivatives, one symbol per field (most enter only the kinetic energy).
FIELD_RATES = tuple(sp.Symbol(f"{f.name}_t") for f in FIELDS)

e1 = sp.Matrix([1, 0, 0])
e3 = sp.Matrix([0, 0, 1])


def rotor_axis() -> sp.Matrix:
    """Unit vector of the rotor axis (Omega's direction) in the blade frame: (sin b, 0, cos b)
    for the precone b; e3 without precone."""
    return sp.Matrix([sp.sin(precone), 0, sp.cos(precone)])


def normal_to_rotor_axis(a: sp.Matrix) -> sp.Matrix:
    """The part of a vector normal to the rotor axis: the direction of the centrifugal field."""
    n = rotor_axis()
    return a - n * n.dot(a)


def pitch_rotation(angle=pitch) -> sp.Matrix:
    """2x2 rotation taking section (eta, zeta) to blade-frame (y, z) components."""
    c, s = sp.cos(angle), sp.sin(angle)
    return sp.Matrix([[c, -s], [s, c]])


def in_blade_frame(point_section) -> sp.Matrix:
    """(0, y, z) of a section-frame point (eta, zeta), rotated by the pitch."""
    yz = pitch_rotation() * sp.Matrix(point_section)
    return sp.Matrix([0, yz[0], yz[1]])


def skew(a: sp.Matrix) -> sp.Matrix:
    """Cross-product matrix: skew(a) * b == a x b."""
    return sp.Matrix([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])


def axial_vector(a: sp.Matrix) -> sp.Matrix:
    """Inverse of skew for the skew part of a 3x3 matrix."""
    return sp.Matrix([a[2, 1] - a[1, 2], a[0, 2] - a[2, 0], a[1, 0] - a[0, 1]]) / 2


@dataclass(frozen=True)
class SectionPoint:
    """A generic point of the cross-section, ``r = origin + R_pitch (eta_local, zeta_local)``.

    ``origin`` is M for mass-weighted integrals and N for stiffness-weighted ones, so that the
    section's first moments about it vanish and its second moments are the section constants.
    """

    origin_section: tuple

    @property
    def position(self) -> sp.Matrix:
        origin = in_blade_frame(self.origin_section)
        local = in_blade_frame((local_eta, local_zeta))
        return origin + local


MASS_POINT = SectionPoint(center_of_gravity)

# Section integrals of monomials in the local coordinates: {(i, j): integral of weight eta^i zeta^j}.
MASS_MOMENTS = {(0, 0): mass_per_length, (1, 0): 0, (0, 1): 0,
                (2, 0): mass_inertia_lag, (0, 2): mass_inertia_flap,
                (1, 1): mass_product_of_inertia}


def section_integral(integrand: sp.Expr, moments: dict) -> sp.Expr:
    """Integrate a polynomial in the local section coordinates over the section, given the
    section's moments (MASS_MOMENTS, or symblade.theory.classic.STIFFNESS_MOMENTS)."""
    poly = sp.Poly(sp.expand(integrand), local_eta, local_zeta)
    total = sp.S.Zero
    for (i, j), coefficient in poly.terms():
        if (i, j) not in moments:
            raise ValueError(f"section integrand term of degree {i + j} has no section constant")
        total += coefficient * moments[(i, j)]
    return total


def shear_center_position() -> sp.Matrix:
    return in_blade_frame(shear_center)


def rotation_vector() -> sp.Matrix:
    """Small rotation of the section: twist phi, flap rotation dw (about -y), lag rotation dv."""
    return sp.Matrix([phi, -dw, dv])


def rotation_vector_derivative() -> sp.Matrix:
    return sp.Matrix([dphi, -ddw, ddv])


def shear_center_displacement() -> sp.Matrix:
    """U_S with the axial part expressed through the axial displacement u of N (first order):
    S is carried by the section from N, ``u_S = u + (th x (r_S - r_N))_x``."""
    arm = shear_center_position() - in_blade_frame(neutral_axis)
    return sp.Matrix([u + rotation_vector().cross(arm)[0], v, w])


def shear_center_displacement_derivative() -> sp.Matrix:
    """U_S' of a uniform section; the slopes are the rotations plus the shear strains."""
    arm = shear_center_position() - in_blade_frame(neutral_axis)
    return sp.Matrix([du + rotation_vector_derivative().cross(arm)[0], dv + gamma_y,
                      dw + gamma_z])


def rotation_matrix(th: sp.Matrix) -> sp.Matrix:
    """R = exp(skew(th)) to second order in th."""
    k = skew(th)
    return sp.eye(3) + k + k * k / 2


def as_rates(expr):
    """The same kinematic quantity written in the time derivatives of the fields."""
    return expr.xreplace(dict(zip(FIELDS, FIELD_RATES)))


def displacement_first_order(point: sp.Matrix) -> sp.Matrix:
    """d1 = U_S + th x (r - r_S): the displacement of a section point, linear part."""
    return shear_center_displacement() + rotation_vector().cross(point - shear_center_position())


def displacement_second_order(point: sp.Matrix) -> sp.Matrix:
    """d2 = 1/2 th x (th x (r - r_S)): the second-order part of the section rotation."""
    th = rotation_vector()
    return th.cross(th.cross(point - shear_center_position())) / 2


_order = sp.Symbol("order_bookkeeping")


def _split_orders(expr: sp.Matrix):
    """(first-order, second-order) parts of an expression in the fields."""
    scaled = expr.xreplace({f: _order * f for f in FIELDS})
    scaled = scaled.applyfunc(lambda e: sp.expand(e))
    first = scaled.applyfunc(lambda e: e.coeff(_order, 1))
    second = scaled.applyfunc(lambda e: e.coeff(_order, 2))
    return first, second


def beam_strains():
    """Force and moment strains of the rigid section, split by order.

    ``Gamma = R^T (e1 + U_S') - e1`` and ``skew(kappa) = R^T R'``; returns
    ``(Gamma1, Gamma2, kappa1, kappa2)``.  With R to second order this gives the second-order
    strain measures of a rigid section ``Gamma2 = 1/2 th x (th x e1) - th x U'`` and ``kappa2 = -1/2 th x th'``.
    """
    th, dth = rotation_vector(), rotation_vector_derivative()
    rotation = rotation_matrix(th)
    rotation_derivative = skew(dth) + (skew(dth) * skew(th) + skew(th) * skew(dth)) / 2
    force_strain = rotation.T * (e1 + shear_center_displacement_derivative()) - e1
    moment_strain = axial_vector(rotation.T * rotation_derivative)
    gamma1, gamma2 = _split_orders(force_strain)
    kappa1, kappa2 = _split_orders(moment_strain)
    return gamma1, gamma2, kappa1, kappa2


def to_section_frame(a: sp.Matrix) -> sp.Matrix:
    """Blade-frame components (x, y, z) of a vector -> section-frame ones (x, eta, zeta)."""
    eta_zeta = pitch_rotation().T * sp.Matrix(a[1:])
    return sp.Matrix([a[0], *eta_zeta])


def section_strains() -> sp.Matrix:
    """The strains e of the section at the pitch axis B, section frame, first order:
    ``(Gamma_x, gamma_eta, gamma_zeta, kappa_x, kappa_eta, kappa_zeta)`` (parameters.STRAINS).

    Moved from S to B by the rigid section, ``Gamma_B = Gamma_S + kappa x (r_B - r_S)``; kappa is
    the same everywhere in the section."""
    gamma1, _, kappa1, _ = beam_strains()
    at_pitch_axis = gamma1 - kappa1.cross(shear_center_position())
    return sp.Matrix([*to_section_frame(at_pitch_axis), *to_section_frame(kappa1)]).applyfunc(
        sp.expand)

"""Energy densities (per unit span) of the rotating offset beam, second order in the motion.

Each function returns a SymPy expression in the field vector ``g`` (kinematics.FIELDS) and, for
the kinetic terms, its rates.  The Lagrangian per unit length is

    T_mass + Omega * T_gyroscopic + Omega^2 * T_centrifugal - U_strain - Omega^2 * U_prestress,

which gives equation (3) of the paper, ``(Ks - Omega^2 Kf + Omega^2 Kg) u + 2 Omega Dg u' +
Ms u'' = 0`` (docs/theory.md).  Terms linear in the motion cancel at the reference state
(``first_order_residual``); what remains are the quadratic forms below.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from . import beam_energies, polynomial
from . import kinematics as kin

# Radius of the span station (distance of B from the rotor centre), m.
radius = beam_energies.radius
# Cutting forces of the steady rotating state per Omega^2: force on the inboard part's cut face
# (normal force, lag shear, flap shear) and moment about the shear centre (torsion, flap, lag).
cutting_force = sp.Matrix(sp.symbols("N_x Q_y Q_z", real=True))
cutting_moment = sp.Matrix(sp.symbols("M_x M_y M_z", real=True))


def _mass_position() -> sp.Matrix:
    return kin.MASS_POINT.position


def _in_plane(a: sp.Matrix) -> sp.Matrix:
    """P: projection normal to the rotor axis, the direction of the centrifugal field (without
    precone: the rotor plane, dropping z)."""
    return kin.normal_to_rotor_axis(a)


def strain_energy() -> sp.Expr:
    """U_strain = 1/2 e^T C e + U_pretwist: the general section of a 6x6 stiffness C at the pitch
    axis (strains e of kinematics.section_strains; a classic section fills C through
    symblade.theory.classic).  ``1/2 e^T C e`` and every term added to it are declared once in
    the geometrically exact beam's variables (symblade.theory.beam_energies.strain_energy); this
    is their second-order part about the straight reference (B1).

    ``U_pretwist = k phi' (Gamma_x(S) Ep2 + kappa_eta Ep2_zeta - kappa_zeta Ep2_eta)
    + 1/2 k^2 phi'^2 Ep4`` (k = twist_rate = d pitch / dx) is the second-order part of the
    helical fibres' energy (beam_energies (B2)).  It couples extension and twist, bending and
    twist, and stiffens the twist by k^2 int E p^4: with the extension condensed,
    GJ + k^2 (int E p^4 - (int E p^2)^2 / EA); for a thin strip of width b and thickness t,
    int p^4 dA = t b^5 / 80 and (int p^2 dA)^2 / A = t b^5 / 144, so GJ + E t b^5 k^2 / 180,
    the classical thin-strip result.  Rigid motions have phi' = 0, so the term adds no
    stiffness to them.  The trapeze term of (B2) is cubic: it reaches the linear element only
    about a pre-stressed state, not here.
    """
    return sp.expand(beam_energies.linear_density(beam_energies.strain_energy))


def _per_rotor_speed(energy, power: int) -> sp.Expr:
    """The coefficient of Omega^power in an energy polynomial in the rotor speed (by
    differentiation: no expansion of the energy)."""
    speed = beam_energies.rotor_speed
    return sp.diff(energy, speed, power).xreplace({speed: 0}) / sp.factorial(power)


@lru_cache(maxsize=None)
def kinetic_energy_mass() -> sp.Expr:
    """T_mass = 1/2 int rho |d1_t|^2 dA - T_rotary: translational and torsional inertia, the
    second-order part of the declared kinetic energy at rest (beam_energies (B2), Omega^0)
    less its bending rotary inertia."""
    relative = lambda beam: (_per_rotor_speed(beam_energies.kinetic_energy(beam), 0)
                             - beam_energies.bending_rotary_inertia(beam))
    return beam_energies.linear_density(relative)


@lru_cache(maxsize=None)
def kinetic_energy_rotary() -> sp.Expr:
    """T_rotary = 1/2 int rho |w_b x r_M|^2: the rotary inertia of the bending rotations
    ``w_b = (0, -dw_t, dv_t)`` about the centre of gravity (Rayleigh beam), the second-order
    part of the declared one (beam_energies.bending_rotary_inertia).

    With the section's first moments about M zero, ``1/2 int rho |d1_t|^2`` is
    ``1/2 m |U_M,t|^2 + 1/2 int rho |th_t x r_M|^2``, and for a point in the section plane
    ``|th x r|^2 = phi^2 |r|^2 + |w_b x r|^2``: the torsional and the bending rotary inertia add
    without coupling, so the bending part can be switched off alone (``rotary_inertia=False``,
    the Euler-Bernoulli beams of BModes and ElastoDyn; the inertia's centrifugal and Coriolis
    terms stay in T_centrifugal and T_gyroscopic)."""
    return beam_energies.linear_density(beam_energies.bending_rotary_inertia)


@lru_cache(maxsize=None)
def kinetic_energy_gyroscopic() -> sp.Expr:
    """T_gyro / Omega = int rho d1_t . (n x d1) dA, n the rotor axis: the Coriolis coupling.

    The second-order part of the declared kinetic energy's Omega-term int rho X_t . (n x X)
    (beam_energies (B2)) less int rho X_t . (n x X0), X0 the reference position: that is the
    total time derivative d/dt int rho X . (n x X0), which exerts no force (its coupling of rates
    and fields is symmetric, the equation of motion takes the skew part)."""
    beam = beam_energies.linear_beam()
    coriolis = lambda b: _per_rotor_speed(beam_energies.kinetic_energy(b), 1)
    return sp.expand(beam_energies.linear_density(coriolis, beam)
                     - beam_energies.linear_density(coriolis, beam_energies.reference_beam(beam)))


def reference_position(point: sp.Matrix) -> sp.Matrix:
    """X = radius e1 + r: position of a section point in the undeformed rotating blade."""
    return radius * kin.e1 + point


@lru_cache(maxsize=None)
def centrifugal_energy() -> sp.Expr:
    """T_centrifugal / Omega^2 = 1/2 int rho (|P d1|^2 + 2 P X . P d2) dA.

    The second-order part of 1/2 Omega^2 int rho |P (X + d)|^2, the declared centrifugal
    potential's negative (beam_energies.centrifugal_potential): spin softening, and through
    d2 (second-order section rotation) the torsional propeller moment and its offset analogues.
    """
    return beam_energies.linear_density(
        lambda beam: -_per_rotor_speed(beam_energies.centrifugal_potential(beam), 2))


def prestress_energy() -> sp.Expr:
    """U_prestress / Omega^2 = F . Gamma2 + M_S . kappa2: work of the steady cutting forces."""
    _, gamma2, _, kappa2 = kin.beam_strains()
    return sp.expand(cutting_force.dot(gamma2) + cutting_moment.dot(kappa2))


def centrifugal_load():
    """Distributed force per Omega^2 and moment about S per Omega^2 of the centrifugal field.

    ``f = int rho P X dA`` and ``m = int rho (r - r_S) x P X dA``.
    """
    point = _mass_position()
    field = _in_plane(reference_position(point))
    force = field.applyfunc(lambda e: kin.section_integral(e, kin.MASS_MOMENTS))
    arm = point - kin.shear_center_position()
    moment = arm.cross(field).applyfunc(lambda e: kin.section_integral(e, kin.MASS_MOMENTS))
    return force.applyfunc(sp.expand), moment.applyfunc(sp.expand)


def first_order_residual():
    """Linear terms of the total potential density, before integration by parts.

    ``F . Gamma1 + M . kappa1 - int rho P X . P d1 dA`` (per Omega^2).  With the cutting forces in
    equilibrium (F' + f = 0, M' + e1 x F + m = 0) its span integral vanishes for every admissible
    motion: the reference state is an equilibrium.  Tests integrate it by parts.
    """
    gamma1, _, kappa1, _ = kin.beam_strains()
    point = _mass_position()
    d1 = _in_plane(kin.displacement_first_order(point))
    x = _in_plane(reference_position(point))
    work = kin.section_integral(x.dot(d1), kin.MASS_MOMENTS)
    return sp.expand(cutting_force.dot(gamma1) + cutting_moment.dot(kappa1) - work)


def quadratic_form(energy: sp.Expr, left, right=None) -> sp.Matrix:
    """Matrix A with energy = 1/2 left^T A left (right None) or left^T A right: read off the
    monomials of a quadratic energy (polynomial.quadratic_coefficients), else differentiated."""
    matrix = polynomial.quadratic_coefficients(energy, left, right)
    if matrix is not None:
        return matrix
    if right is None:
        return sp.hessian(energy, left).applyfunc(sp.expand)
    return sp.Matrix(len(left), len(right),
                     lambda i, j: sp.expand(sp.diff(energy, left[i], right[j])))

"""Energy densities (per unit span) of the rotating offset beam, second order in the motion.

Each function returns a SymPy expression in the field vector ``g`` (kinematics.FIELDS) and, for
the kinetic terms, its rates.  The Lagrangian per unit length is

    T_mass + Omega * T_gyroscopic + Omega^2 * T_centrifugal - U_strain - Omega^2 * U_prestress,

which gives equation (3) of the paper, ``(Ks - Omega^2 Kf + Omega^2 Kg) u + 2 Omega Dg u' +
Ms u'' = 0`` (docs/theory.md).  Terms linear in the motion cancel at the reference state
(``first_order_residual``); what remains are the quadratic forms below.
"""
from __future__ import annotations

import dataclasses
from functools import lru_cache

import sympy as sp

from . import beam_energies, polynomial
from . import kinematics as kin
from . import parameters

# Radius of the span station (distance of B from the rotor centre), m.
radius = beam_energies.radius
# Cutting forces of the steady rotating state per Omega^2: force on the inboard part's cut face
# (normal force, lag shear, flap shear) and moment about the shear centre (torsion, flap, lag).
cutting_force = sp.Matrix(sp.symbols("N_x Q_y Q_z", real=True))
cutting_moment = sp.Matrix(sp.symbols("M_x M_y M_z", real=True))
# The steady strains e0 per Omega^2 of the reference line at B (section frame, the order of
# parameters.STRAINS): station inputs beside the cutting forces, the solution of
# ``H e0 = sigma0`` (``steady_strain_equation``, H the strain energy's Hessian at the straight
# reference) computed numerically from the section constants and the steady resultants
# (symblade.fem.sections.steady_strain_values), so that the kernels take six numbers and no
# symbolic inverse.
STEADY_STRAINS = tuple(f"steady_strain_{strain}" for strain in parameters.STRAINS)
steady_strain_symbols = sp.Matrix(sp.symbols(" ".join(STEADY_STRAINS), real=True))


def strain_energy() -> sp.Expr:
    """U_strain = 1/2 e^T C e + U_pretwist: the general section of a 6x6 stiffness C at the pitch
    axis (strains e of kinematics.section_strains; a classic section fills C through
    symblade.theory.classic).  ``1/2 e^T C e`` and every term added to it are declared once in
    the geometrically exact beam's variables (symblade.theory.beam_energies.strain_energy); this
    is their second-order part about the straight reference (B1), ``1/2 e1^T H e1`` with H the
    declared energy's Hessian in the strains there (``strain_hessian``) and e1 the first-order
    strains.

    ``U_pretwist = k phi' (Gamma_x(S) Ep2 + kappa_eta Ep2_zeta - kappa_zeta Ep2_eta)
    + 1/2 k^2 phi'^2 Ep4`` (k = twist_rate = d pitch / dx) is the second-order part of the
    helical fibres' energy (beam_energies (B2)), ``H - C`` in the strains.  It couples
    extension and twist, bending and twist, and stiffens the twist by k^2 int E p^4: with the
    extension condensed, GJ + k^2 (int E p^4 - (int E p^2)^2 / EA); for a thin strip of width b
    and thickness t, int p^4 dA = t b^5 / 80 and (int p^2 dA)^2 / A = t b^5 / 144, so
    GJ + E t b^5 k^2 / 180, the classical thin-strip result.  Rigid motions have phi' = 0, so
    the term adds no stiffness to them.  The trapeze term of (B2) is cubic: it reaches the
    linear element about the pre-stressed state, in trapeze_energy (Kg).
    """
    return sp.expand(beam_energies.linear_density(beam_energies.strain_energy))


@lru_cache(maxsize=None)
def strain_hessian() -> sp.Matrix:
    """H: the Hessian of the declared strain energy density (beam_energies.strain_energy, all of
    it) in the six strains at B (section frame, the order of parameters.STRAINS) at the straight,
    unstressed reference (beam_energies.reference_hessian): the section stiffness C plus the
    helical fibres' quadratic part, in the section constants and the twist rate.  Without
    pre-twist (k = 0) it is C.  The stiffness the steady strains solve
    (``steady_strain_equation``); generated as a station kernel (generated/steady_strain.py)."""
    return beam_energies.reference_hessian(beam_energies.strain_energy)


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


@lru_cache(maxsize=None)
def centrifugal_energy() -> sp.Expr:
    """T_centrifugal / Omega^2 = 1/2 int rho (|P d1|^2 + 2 P X . P d2) dA.

    The second-order part of 1/2 Omega^2 int rho |P (X + d)|^2, the declared centrifugal
    potential's negative (beam_energies.centrifugal_potential): spin softening, and through
    d2 (second-order section rotation) the torsional propeller moment and its offset analogues.
    """
    return beam_energies.linear_density(
        lambda beam: -_per_rotor_speed(beam_energies.centrifugal_potential(beam), 2))


def steady_resultants() -> sp.Matrix:
    """sigma0 = (F, M_B) per Omega^2 at the pitch axis B, section frame: the steady cutting force
    and its moment about B, ``M_B = M_S + r_S x F`` (the kernels' moment is about S), turned by
    the pitch as the strains of the linear Beam are (beam_energies.linear_beam)."""
    moment = cutting_moment + kin.shear_center_position().cross(cutting_force)
    return sp.Matrix([*kin.to_section_frame(cutting_force), *kin.to_section_frame(moment)])


def steady_strain_equation() -> sp.Matrix:
    """``H e0 - sigma0``, zero for the steady strains per Omega^2 of the reference line at B
    (``steady_strain_symbols``, section frame, the order of parameters.STRAINS): H the declared
    strain energy's Hessian at the straight reference (``strain_hessian``), sigma0 the steady
    resultants (``steady_resultants``).  The steady state of the load sigma0 has
    ``dU(e0) = sigma0``; to first order in the load ``dU(e0) = H e0`` (beam_energies (B4)), so
    all six: the tension's stretch, the shear forces' shear strains, the torque's twist
    kappa_x0 and the bending moments' curvatures, each with the couplings H gives them, the
    pre-twisted section's helical fibres' among them (a twist rate couples the tension and the
    twist: ``k Ep2`` in H).  The kernels take e0, solved numerically per station
    (symblade.fem.sections.steady_strain_values; a section rigid in shear on its other four
    strains, its shear strains zero)."""
    return strain_hessian() * steady_strain_symbols - steady_resultants()


@lru_cache(maxsize=None)
def prestress_energy() -> sp.Expr:
    """U_prestress / Omega^2 = sigma0 . e_2: the work of the steady stress resultants
    (``steady_resultants``, in equilibrium with the declared centrifugal load) on the
    second-order part of the strains of the linear Beam (beam_energies.linear_beam, the exact
    strains to second order).  The strain energy of the pre-stressed reference about its steady
    strains e0 (``H e0 = sigma0``, ``steady_strain_equation``) is, at second order in the
    motion and first in the load (beam_energies (B4)),

        1/2 e_1^T H e_1 + sigma0 . e_2 + 1/2 e_1^T (d3U e0) e_1:

    the first is U_strain (``strain_energy``: the 6x6 stiffness's and the helical fibres'
    quadratic parts, H the whole Hessian at the straight reference), the second this, the
    third the trapeze terms (``trapeze_energy``).  None holds another's part: the reference is
    unstressed (dU(0) = 0), so the second-order strains e_2 enter through sigma0 alone, and
    sigma0 is the whole ``dU(e0) = H e0``, the helical fibres' share of the steady stress
    included.  With the section frame turned back to the blade frame it is
    ``F . Gamma_2 + M_S . kappa_2`` at the shear centre S."""
    work = (steady_resultants().T * beam_energies.linear_beam().strains)[0, 0]
    return _turned_back_by_the_pitch(beam_energies.second_order(work))


def _turned_back_by_the_pitch(expr: sp.Expr) -> sp.Expr:
    """``expr`` with ``cos(pitch)^2 = 1 - sin(pitch)^2`` used until it is at most linear in the
    cosine: the pitch rotation's orthogonality, which the product of two vectors turned into the
    section frame leaves as ``cos^2 + sin^2`` (the remainder of the division by
    ``cos^2 + sin^2 - 1`` in the cosine, unique)."""
    cosine, sine = sp.Dummy("cosine"), sp.Dummy("sine")
    trigonometric = {sp.cos(kin.pitch): cosine, sp.sin(kin.pitch): sine}
    remainder = sp.rem(sp.expand(expr.xreplace(trigonometric)), cosine**2 + sine**2 - 1, cosine)
    return sp.expand(remainder.xreplace({v: k for k, v in trigonometric.items()}))


def _rigid_section_motion(translation: sp.Matrix, rotation: sp.Matrix) -> beam_energies.Beam:
    """The straight reference's section moved rigidly, to first order: S translated by
    ``translation`` and the section turned by the small rotation vector ``rotation`` about S."""
    reference = beam_energies.reference_beam(beam_energies.linear_beam())
    turn = kin.skew(rotation)
    arm = -kin.shear_center_position()  # r_B - r_S, B the origin
    return dataclasses.replace(reference, position=reference.position + translation + turn * arm,
                               axes=(sp.eye(3) + turn) * reference.axes)


def trapeze_density() -> sp.Expr:
    """U_trapeze / Omega^2 in the steady strains as symbols (``steady_strain_symbols``): the
    strain energy's Hessian about the steady strains (beam_energies.prestressed_density (B4)),
    the part of the pre-stressed reference's quadratic form that neither U_strain (the Hessian
    H at the reference) nor the work on the second-order strains (prestress_energy) holds.
    For the declared energy it is the cubic part of the helical fibres' energy (B2) about e0,
    with ``F = Gamma_x(S) Ep2 + kappa_eta Ep2_zeta - kappa_zeta Ep2_eta`` and F0 the same of e0:

        F0 kappa_x^2 / 2 + kappa_x0 kappa_x F + 3/2 k Ep4 kappa_x0 kappa_x^2:

    the steady fibre stress's work on the fibres that a twist rate inclines (for the tension
    alone ``Gamma_x0 Ep2 phi'^2 / 2 = N k_A^2 phi'^2 / 2``, k_A^2 = Ep2 / EA; the steady
    curvatures add ``(kappa_eta0 Ep2_zeta - kappa_zeta0 Ep2_eta) kappa_x^2 / 2``), and the
    steady twist's: the fibres it inclines stretched by the motion's strains, and the helix of
    the pre-twist inclined further.  e0 is the whole steady strain of ``H e0 = sigma0``: on a
    pre-twisted section the tension twists it (``k Ep2`` in H) and the torque stretches it."""
    return beam_energies.prestressed_density(beam_energies.strain_energy, steady_strain_symbols)


@lru_cache(maxsize=None)
def trapeze_energy() -> sp.Expr:
    """U_trapeze / Omega^2 as Kg takes it: ``trapeze_density`` with the pitch turned back, in
    the station's steady strains (the solution of ``H e0 = sigma0``,
    ``steady_strain_equation``) as the six inputs ``steady_strain_symbols``: the kernels
    receive e0 computed from the section constants, the twist rate and the cutting forces
    (symblade.fem.sections.steady_strain_values)."""
    return _turned_back_by_the_pitch(trapeze_density())


def centrifugal_load():
    """(f, m_S): the centrifugal load per Omega^2, ``_centrifugal_load`` as two 3-vectors."""
    load = _centrifugal_load()
    return sp.Matrix(load[:3]), sp.Matrix(load[3:])


@lru_cache(maxsize=None)
def _centrifugal_load() -> tuple:
    """Distributed force per Omega^2 and moment about S per Omega^2 of the centrifugal field:
    the first variation of the declared centrifugal potential (beam_energies (B3)) at the
    straight reference under a rigid motion of the section, ``delta V = -Omega^2 (f . delta t +
    m_S . delta theta)``, which is ``f = int rho P X dA`` and ``m_S = int rho (r - r_S) x P X dA``.
    """
    translation, rotation = (sp.Matrix(sp.symbols(f"{name}1:4", real=True))
                             for name in ("virtual_translation", "virtual_rotation"))
    potential = _per_rotor_speed(beam_energies.centrifugal_potential(
        _rigid_section_motion(translation, rotation)), 2)
    at_reference = {s: 0 for s in (*translation, *rotation)}
    return tuple(_unit_rotor_axis(-sp.diff(potential, s).xreplace(at_reference))
                 for s in (*translation, *rotation))


def _unit_rotor_axis(expr: sp.Expr) -> sp.Expr:
    """``expr`` with the rotor axis' unit length ``sin(precone)^2 + cos(precone)^2 = 1`` used: a
    differentiation through the projection ``P = I - n n^T`` leaves ``P^T P`` for ``P``, and so
    terms ``|n|^2 h`` with h homogeneous in (sin, cos) of the precone; each homogeneous part
    of degree d that is such a multiple, from the highest down, is replaced by h (degree d - 2)."""
    sine, cosine = sp.Dummy("sine"), sp.Dummy("cosine")
    trigonometric = {sp.sin(kin.precone): sine, sp.cos(kin.precone): cosine}
    poly = sp.Poly(sp.expand(expr.xreplace(trigonometric)), sine, cosine)
    unit = sp.Poly(sine**2 + cosine**2, sine, cosine)
    for degree in range(poly.total_degree(), 1, -1):
        part = sp.Poly.from_dict({m: c for m, c in poly.terms() if sum(m) == degree}, sine, cosine)
        if part.is_zero:
            continue
        quotient, remainder = sp.div(part, unit)
        if remainder.is_zero:
            poly = poly - part + quotient
    return sp.expand(poly.as_expr().xreplace({v: k for k, v in trigonometric.items()}))


def first_order_residual():
    """Linear terms of the total potential density per Omega^2, before integration by parts:
    the first-order part of ``sigma0 . e + V / Omega^2`` on the linear Beam, the steady stress's
    work on the strains and the declared centrifugal potential (B3), which is
    ``F . Gamma1 + M_S . kappa1 - int rho P X . P d1 dA``.  With the cutting forces in
    equilibrium (F' + f = 0, M' + e1 x F + m = 0) its span integral vanishes for every
    admissible motion: the reference state is an equilibrium.  Tests integrate it by parts.
    """
    beam = beam_energies.linear_beam()
    work = (steady_resultants().T * beam.strains)[0, 0]
    potential = _per_rotor_speed(beam_energies.centrifugal_potential(beam), 2)
    return sp.expand(_turned_back_by_the_pitch(beam_energies.first_order(work))
                     + beam_energies.first_order(potential))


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

"""Energy densities declared once, in the variables of the geometrically exact beam (SymPy only).

A span station of the beam is a ``Beam``: the displacement ``d = x - x0`` of its pitch axis point
B, the rotation R of its section, its strains ``e = (Gamma, kappa)`` at B in the section frame
(symblade.theory.statics, (S1)) and its 6x6 section stiffness C at B.  The densities here are
functions of a Beam; each path of the product evaluates the same function on its own Beam:

* the geometrically exact statics and the deformed modes (symblade.theory.statics) on the
  exact one, ``statics.exact_beam()``: positions, Gibbs rotation, strains (S1);
* the linear element (symblade.theory.energies) on ``linear_beam()``, the small motion of the
  straight, pitched reference written in the linear element's fields u, v, w, phi and slopes
  (symblade.theory.kinematics) to second order, and takes the density's second-order part
  (``second_order``): with the Gibbs vector ``c = theta + O(theta^3)`` the two rotations agree
  to that order, so the linear element's quadratic form is the exact beam's Hessian at the
  unstressed straight reference.                                                          (B1)

The kinetic energy (with its Coriolis and centrifugal parts) is declared here too, in the
station's motion: the position X_B of B from the rotor centre, the section axes ``A = R Lambda0``
(Lambda0 the undeformed section frame), their rates and the section's mass moments.  The linear
element's mass, rotary-inertia, Coriolis and centrifugal densities are its second-order parts
(symblade.theory.energies), the deformed modes' inertia is its Hessian in the rates
(symblade.theory.deformed_inertia).  A term written here once therefore reaches the linear
element, the statics and the deformed modes (docs/extending.md).  The centrifugal potential (B3)
is one declaration too: the statics' (S4) on the exact beam; on the linear one its second-order
part (spin softening, propeller moments), its first variation (the centrifugal load) and,
through the steady cutting forces in equilibrium with that load, the pre-stress work on the
strains' second-order part (symblade.theory.energies).
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import sympy as sp

from . import kinematics as kin
from . import parameters, polynomial

# The rotor speed Omega [rad/s] about the rotor axis (kinematics.rotor_axis, tilted by the
# precone), and the linear element's station radius (distance of B from the rotor centre) [m].
rotor_speed = sp.Symbol("rotor_speed", real=True)
radius = sp.Symbol("radius", positive=True)


@dataclass(frozen=True)
class SectionMass:
    """The section's mass per unit span, centre of gravity M from B and second moments about M."""

    per_length: sp.Expr  # m [kg/m]
    center_of_gravity: sp.Matrix  # r_M = (eta_M, zeta_M) from B, section frame [m]
    inertia: sp.Matrix  # J = int rho (eta, zeta)^T (eta, zeta) dA about M, 2x2 [kg m]

    def moments(self) -> sp.Matrix:
        """int rho p p^T dA with p = (1, eta, zeta) from B: the moments of every section integral
        of a quadratic in the section coordinates (parallel axes, ``S = J + m r_M r_M^T``)."""
        first = self.per_length * self.center_of_gravity
        second = self.inertia + self.per_length * self.center_of_gravity * self.center_of_gravity.T
        return sp.Matrix(sp.BlockMatrix([[sp.Matrix([[self.per_length]]), first.T], [first, second]]))


def declared_section_mass() -> SectionMass:
    """The mass constants of symblade.theory.parameters (kinematics' names)."""
    return SectionMass(kin.mass_per_length, sp.Matrix(kin.center_of_gravity),
                       sp.Matrix([[kin.mass_inertia_lag, kin.mass_product_of_inertia],
                                  [kin.mass_product_of_inertia, kin.mass_inertia_flap]]))


@dataclass(frozen=True)
class Beam:
    """One span station of the beam (blade-frame vectors, section-frame strains); the motion
    (position, axes, their rates, mass) is what the kinetic energy needs, a static path leaves
    it out."""

    displacement: sp.Matrix  # d = x - x0 of the pitch axis point B [m], blade frame
    rotation: sp.Matrix  # R, the section's rotation from its undeformed orientation
    strains: sp.Matrix  # (Gamma_x, gamma_eta, gamma_zeta, kappa_x, kappa_eta, kappa_zeta) at B
    stiffness: sp.Matrix  # 6x6 section stiffness C at B, section frame
    position: sp.Matrix | None = None  # X_B, B from the rotor centre [m], blade frame
    axes: sp.Matrix | None = None  # A = R Lambda0: the section axes (x, eta, zeta) as columns
    velocity: sp.Matrix | None = None  # dX_B/dt in the rotating blade frame [m/s]
    axes_rate: sp.Matrix | None = None  # dA/dt = skew(omega) A, omega the angular velocity
    mass: SectionMass | None = None


def strain_energy(beam: Beam) -> sp.Expr:
    """U = 1/2 e^T C e per unit span (statics (S2)) plus the helical fibres' energy
    (``helical_fibre_energy``, (B2)), and the terms a model adds to it."""
    strains = beam.strains
    return (strains.T * beam.stiffness * strains)[0, 0] / 2 + helical_fibre_energy(beam)


# ---- the helical fibres of a pre-twisted beam (B2) -----------------------------------------
# the fibre's offset p from the shear centre S (section axes) and the square of its length |p|^2
_fibre_eta, _fibre_zeta, _fibre_radius_squared = sp.symbols("p_eta p_zeta p_squared", real=True)


def helical_fibre_strain(beam: Beam) -> tuple:
    """(eps, eps0): the axial strain of the fibre at p from S of a pre-twisted beam, and its
    part ``eps0 = Gamma_x(S) + kappa_eta p_zeta - kappa_zeta p_eta`` that 1/2 e^T C e holds.

    The fibre is a helix about S inclined by k |p| (k = twist_rate = d pitch / ds): a twist
    rate kappa_x turns it by kappa_x |p| more, which stretches it by
    ``k |p|^2 kappa_x + |p|^2 kappa_x^2 / 2`` (the first the helix's inclination, the second
    the trapeze term: the fibre's slope kappa_x |p| lengthens it by its square's half).
    Kept: first order in the inclination k |p| (below 0.05 on blades) and second order in the
    twist; the second-order strains of bending and shear are left out, as 1/2 e^T C e leaves
    them (its strains are those of (S1)).  Gamma_x(S) is Gamma_x at B moved to S by the rigid
    section: ``Gamma_x + kappa_eta zeta_S - kappa_zeta eta_S``."""
    axial, _, _, twist, curvature_eta, curvature_zeta = beam.strains
    eta_s, zeta_s = kin.shear_center
    axial_at_s = axial + curvature_eta * zeta_s - curvature_zeta * eta_s
    eps0 = axial_at_s + curvature_eta * _fibre_zeta - curvature_zeta * _fibre_eta
    helix = _fibre_radius_squared * (kin.twist_rate * twist + twist**2 / 2)
    return eps0 + helix, eps0


def _pretwist_section_integral(integrand: sp.Expr) -> sp.Expr:
    """int E (.) dA of a polynomial in p_eta, p_zeta and |p|^2 whose every term carries |p|^2:
    the pre-twist moments (parameters.KERNEL ``pretwist_moments``) by monomial."""
    ep2, ep2_eta, ep2_zeta, ep4 = parameters.symbol("pretwist_moments")
    moments = {(1, 0, 0): ep2, (1, 1, 0): ep2_eta, (1, 0, 1): ep2_zeta, (2, 0, 0): ep4}
    poly = sp.Poly(sp.expand(integrand), _fibre_radius_squared, _fibre_eta, _fibre_zeta)
    total = sp.S.Zero
    for monomial, coefficient in poly.terms():
        if monomial not in moments:
            raise ValueError(f"helical-fibre integrand term {monomial} has no pre-twist moment")
        total += coefficient * moments[monomial]
    return total


def helical_fibre_energy(beam: Beam) -> sp.Expr:
    """U_helix = 1/2 int E (eps^2 - eps0^2) dA of ``helical_fibre_strain``: the fibres' energy
    beyond the 1/2 e^T C e that holds eps0, integrated over the section with the pre-twist
    moments Ep2 = int E |p|^2, Ep2_eta, Ep2_zeta = int E |p|^2 (p_eta, p_zeta), Ep4 = int E |p|^4
    dA (p from S).  With ``F = Gamma_x(S) Ep2 + kappa_eta Ep2_zeta - kappa_zeta Ep2_eta``:

        U_helix = (k kappa_x + kappa_x^2 / 2) F + Ep4 (k kappa_x + kappa_x^2 / 2)^2 / 2.   (B2)

    Its quadratic part about the unstressed state is the linear element's pre-twist energy
    ``k kappa_x F + k^2 kappa_x^2 Ep4 / 2`` (extension-twist and bending-twist coupling, the
    twist stiffening k^2 Ep4); its cubic part ``kappa_x^2 F / 2`` is the trapeze term: F is the
    fibres' stress moment int sigma |p|^2 dA, so about a state of axial strain Gamma_x0 it
    stiffens the twist by Gamma_x0 Ep2 = N k_A^2 (k_A^2 = Ep2 / EA for a classic section)."""
    eps, eps0 = helical_fibre_strain(beam)
    return _pretwist_section_integral((eps**2 - eps0**2) / 2)


def _section_integral(first, second, mass: SectionMass) -> sp.Expr:
    """int rho f . g dA of two fields linear over the section, ``f = f_B + F (eta, zeta)``
    given as (f_B, F) with F 3x2: ``trace([f_B F] S [g_B G]^T)`` with S = mass.moments()."""
    left, right = (sp.Matrix.hstack(at_axis, spread) for at_axis, spread in (first, second))
    return (left * mass.moments() * right.T).trace()


def kinetic_energy(beam: Beam) -> sp.Expr:
    """T = 1/2 int rho |V|^2 dA per unit span, V = X_t + Omega n x X the absolute velocity of
    the section point ``X = X_B + A (0, eta, zeta)``, blade frame turning with Omega about n:

        T = 1/2 int rho |X_t|^2 + Omega int rho X_t . (n x X) + Omega^2 / 2 int rho |P X|^2   (B2)

    (P the projection normal to n, ``|n x X| = |P X|``; the last term is -centrifugal_potential).
    Relative velocity of the section point ``X_t = X_B,t + A_t (0, eta, zeta)``."""
    n = kin.rotor_axis()
    spread, spread_rate = beam.axes[:, 1:], beam.axes_rate[:, 1:]
    relative = (beam.velocity, spread_rate)
    carried = (n.cross(beam.position), kin.skew(n) * spread)
    return (_section_integral(relative, relative, beam.mass) / 2
            + rotor_speed * _section_integral(relative, carried, beam.mass)
            - centrifugal_potential(beam))


def centrifugal_potential(beam: Beam) -> sp.Expr:
    """V = -1/2 Omega^2 int rho |P X|^2 dA: the centrifugal field's potential per unit span, X
    the section point ``X_B + A (0, eta, zeta)`` from the rotor centre, P the projection normal to
    the rotor axis n (kinematics.rotor_axis).  About the centre of gravity M (parallel axes):

        V = -1/2 Omega^2 (m |P X_M|^2 + trace(P A J A^T P)),  X_M = X_B + A (0, r_M),   (B3)

    J the second mass moments about M (section frame, ``SectionMass.inertia``).  The statics
    take it on the exact beam (statics (S4)), the linear element its second-order part
    (energies.centrifugal_energy, the spin softening and the propeller moments), its first
    variation at the reference (``centrifugal_load``) and, through the steady cutting forces
    in equilibrium with that load, the pre-stress work (energies.prestress_energy)."""
    n = kin.rotor_axis()
    projection = sp.eye(3) - n * n.T
    mass = beam.mass
    center = projection * (beam.position + beam.axes * sp.Matrix([0, *mass.center_of_gravity]))
    spread = (projection * beam.axes * sp.diag(0, mass.inertia) * beam.axes.T * projection).trace()
    return -rotor_speed**2 / 2 * (mass.per_length * center.dot(center) + spread)


def bending_rotary_inertia(beam: Beam) -> sp.Expr:
    """The part of 1/2 int rho |X_t|^2 that the section's bending rotations carry about M:
    ``1/2 b^T J b`` with ``b = A_t^T a_1`` (eta, zeta), a_1 the section normal; the rate of the
    section point along the normal is ``a_1 . X_t = a_1 . X_B,t + b . (eta, zeta)``.  A
    Rayleigh beam carries it, an Euler-Bernoulli beam leaves it out (the rotary_inertia
    switch); the torsional inertia and the rotations' Coriolis and centrifugal parts stay."""
    normal = beam.axes[:, 0]
    rate = beam.axes_rate[:, 1:].T * normal
    return (rate.T * beam.mass.inertia * rate)[0, 0] / 2


def declared_constants(density) -> tuple:
    """The declared section constants (symblade.theory.parameters) that a density contains
    besides its Beam's variables and stiffness, by name: the kernel arguments a path must
    take for it."""
    symbols = lambda prefix, n: sp.Matrix(sp.symbols(f"{prefix}1:{n + 1}", real=True))
    square = lambda prefix, n: sp.Matrix(n, n, list(symbols(prefix, n * n)))
    mass = SectionMass(sp.Symbol("probe_m", real=True), symbols("probe_r", 2), square("probe_J", 2))
    probe = Beam(symbols("probe_d", 3), square("probe_R", 3), symbols("probe_e", 6),
                 square("probe_C", 6), symbols("probe_X", 3), square("probe_A", 3),
                 symbols("probe_V", 3), square("probe_At", 3), mass)
    declared = parameters.declared_symbols()
    used = parameters.declared_as(sp.sympify(density(probe))).free_symbols
    return tuple(sorted((declared[s.name] for s in used if s.name in declared),
                        key=lambda s: s.name))


# ---- the linear element's Beam -----------------------------------------------------------------
_order = sp.Symbol("order_bookkeeping")


def linear_beam() -> Beam:
    """The Beam of the linear element's fields to second order (B1).

    Rotation ``R = exp(skew(theta))`` with ``theta = (phi, -dw, dv)`` (kinematics.rotation_matrix);
    B is carried by the section from the shear centre, ``d_B = U_S + (R - I)(r_B - r_S)``; the
    strains at B follow from those at S by the rigid section, ``Gamma_B = Gamma_S + kappa x
    (r_B - r_S)`` (exact: ``x_B' = x_S' + R' (r_B - r_S)``)."""
    th = kin.rotation_vector()
    rotation = kin.rotation_matrix(th)
    arm = -kin.shear_center_position()  # r_B - r_S, B the origin
    displacement = kin.shear_center_displacement() + (rotation - sp.eye(3)) * arm
    gamma1, gamma2, kappa1, kappa2 = kin.beam_strains()
    kappa = kappa1 + kappa2
    force_strain = gamma1 + gamma2 + kappa.cross(arm)
    strains = sp.Matrix([*kin.to_section_frame(force_strain), *kin.to_section_frame(kappa)])
    axes = rotation * sp.Matrix.hstack(kin.e1, kin.in_blade_frame((1, 0)), kin.in_blade_frame((0, 1)))
    return Beam(displacement, rotation, strains, kin.stiffness_matrix,
                radius * kin.e1 + displacement, axes, _rate(displacement), _rate(axes),
                declared_section_mass())


def _rate(expr: sp.Matrix) -> sp.Matrix:
    """d/dt of an expression in the linear element's fields: sum_f d expr/d f f_t."""
    return sum((expr.diff(f) * rate for f, rate in zip(kin.FIELDS, kin.FIELD_RATES)),
               sp.zeros(*expr.shape))


def reference_beam(beam: Beam) -> Beam:
    """The same station with its position and axes at the straight reference (the fields zero),
    its rates kept."""
    at_rest = {f: 0 for f in kin.FIELDS}
    return Beam(beam.displacement, beam.rotation, beam.strains, beam.stiffness,
                beam.position.xreplace(at_rest), beam.axes.xreplace(at_rest), beam.velocity,
                beam.axes_rate, beam.mass)


def second_order(expr: sp.Expr) -> sp.Expr:
    """The part of ``expr`` quadratic in the linear element's fields and their rates
    (kinematics.FIELDS, FIELD_RATES): carried by degree (polynomial.homogeneous_part), or
    the second derivative in a bookkeeping factor of the motion where it is no polynomial."""
    variables = (*kin.FIELDS, *kin.FIELD_RATES)
    part = polynomial.homogeneous_part(expr, variables, 2)
    if part is not None:
        return part
    scaled = sp.sympify(expr).xreplace({f: _order * f for f in variables})
    return sp.expand(scaled.diff(_order, 2).xreplace({_order: 0}) / 2)


def first_order(expr: sp.Expr) -> sp.Expr:
    """The part of ``expr`` linear in the linear element's fields and their rates."""
    scaled = sp.sympify(expr).xreplace({f: _order * f for f in (*kin.FIELDS, *kin.FIELD_RATES)})
    return sp.expand(scaled.diff(_order).xreplace({_order: 0}))


# the six strains as variables of a density at the straight reference (``reference_hessian``)
_reference_strains = sp.Matrix(sp.symbols("reference_strain1:7", real=True))


def reference_hessian(density, beam: Beam | None = None) -> sp.Matrix:
    """H = d2U/de2 at e = 0: the Hessian of a Beam density in its six strains (at B, section
    frame, the order of parameters.STRAINS) at the straight, unstressed reference (the linear
    element's fields zero).  For the declared strain energy (``strain_energy``) it is the
    section stiffness C plus the helical fibres' quadratic part (B2),
    ``k kappa_x F + k^2 Ep4 kappa_x^2 / 2`` (k = twist_rate, F = Gamma_x(S) Ep2 + kappa_eta
    Ep2_zeta - kappa_zeta Ep2_eta), and whatever else a model declares in the strains; a term of
    the displacement alone (a foundation) has none.  The density's quadratic part on the linear
    element's first-order strains e1 is ``1/2 e1^T H e1`` (energies.strain_energy), and the
    straight reference's steady strains solve ``H e0 = sigma0`` to first order in the load
    (B4)."""
    beam = linear_beam() if beam is None else beam
    at_reference = {f: 0 for f in (*kin.FIELDS, *kin.FIELD_RATES)}
    energy = parameters.declared_as(sp.sympify(density(
        dataclasses.replace(beam, strains=_reference_strains)))).xreplace(at_reference)
    unstrained = {e: 0 for e in _reference_strains}
    return sp.hessian(energy, _reference_strains).xreplace(unstrained).applyfunc(sp.expand)


def prestressed_density(density, steady_strains: sp.Matrix, beam: Beam | None = None) -> sp.Expr:
    """The part of a Beam density's quadratic form about a steady state of strains e0 (at B,
    section frame) that is linear in e0 and that the reference's pre-stress does not hold.

    About e0 the density of strains ``e0 + e1 + e2`` (e1, e2 the first- and second-order
    strains of the motion, ``linear_beam``) is, to second order in the motion,

        U(e0) + dU(e0) . (e1 + e2) + 1/2 e1^T d2U(e0) e1,                                  (B4)

    and to first order in the steady state (U(0) = 0, dU(0) = 0 at the unstressed reference)
    ``dU(e0) = H e0`` and ``d2U(e0) = H + d3U e0``, H the Hessian at the reference
    (``reference_hessian``: C and the helical fibres' quadratic part).  The steady strains solve
    ``H e0 = sigma0``, sigma0 the steady stress resultants in equilibrium with the load (the
    linear element's: energies.steady_strain_equation), so that ``dU(e0) = sigma0`` and the
    three terms of the quadratic form are, without overlap: ``1/2 e1^T H e1``, the
    density's second-order part about the reference (the elastic stiffness, U_strain, which
    holds the helical fibres' quadratic part: the straight reference's ``dU(0) = 0`` leaves e2
    no share of it); ``sigma0 . e2``, the pre-stress work (energies.prestress_energy); and this,
    ``1/2 e1^T (d3U e0) e1``, zero for a density quadratic in the strains (1/2 e^T C e), for
    the helical fibres' (B2) the trapeze terms of the whole steady strain
    (energies.trapeze_density).  With ``C e0 = sigma0`` in its place (e0 without the pre-twist
    coupling's share), ``dU(e0) = H e0`` would differ from the sigma0 of the pre-stress by
    the coupling's ``(H - C) e0`` and the trapeze terms would be taken about another steady
    state than the one the load makes.  ``steady_strains`` may carry a load's symbols (the
    linear element's six per Omega^2, energies.steady_strain_symbols).  e1 is ``first_order``
    of the Beam's strains."""
    beam = linear_beam() if beam is None else beam
    load = sp.Symbol("steady_state_bookkeeping")
    about_steady = dataclasses.replace(
        beam, strains=beam.strains.applyfunc(first_order) + load * steady_strains)
    quadratic = second_order(parameters.declared_as(sp.sympify(density(about_steady))))
    return sp.expand(quadratic.diff(load).xreplace({load: 0}))


def linear_density(density, beam: Beam | None = None) -> sp.Expr:
    """The linear element's quadratic density of a Beam density: its second-order part on
    ``linear_beam()`` (B1), or on the Beam given."""
    beam = linear_beam() if beam is None else beam
    return second_order(parameters.declared_as(sp.sympify(density(beam))))

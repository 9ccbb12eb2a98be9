"""Geometrically exact statics of the rotating blade: a Simo-Reissner beam (SymPy only).

Reference configuration (blade frame x radial, y lag, z flap; s the arc length along the
undeformed pitch axis B from the root): the position ``x0(s)`` of B, its unit tangent
``t0 = x0'`` and the undeformed section frame ``Lambda0(s)``, whose columns are the section axes
(x along t0, eta, zeta) in blade-frame components.  A straight blade has ``x0 = s e1``,
``t0 = e1`` and ``Lambda0 = Q_p``, the pitch rotation about x; a curved and twisted axis turns
Lambda0 with the tangent and the twist (symblade.fem.axis builds it).

Configuration: the deformed position ``x(s)`` of B and the rotation ``R(s)`` of the section
relative to its undeformed orientation.  The section's material frame is ``Lambda = R
Lambda0``, so that strains and resultants in the section frame (x, eta, zeta) of symblade's
conventions are

    Gamma = Lambda^T x' - Lambda0^T x0' = Lambda0^T (R^T x' - t0),
    kappa = axial(Lambda^T Lambda') - axial(Lambda0^T Lambda0') = Lambda0^T axial(R^T R')  (S1)

(Simo 1985; an initially curved and twisted beam: the reference curvature, pre-bend, sweep and
the pre-twist of a span-varying pitch, drops out of the strains exactly, since
``axial(Lambda^T Lambda') = Lambda0^T axial(R^T R') + axial(Lambda0^T Lambda0')``).  Strain energy per unit span ``1/2 e^T C e`` with ``e = (Gamma, kappa)`` and the 6x6
section stiffness C at B in the section frame (conventions: order Gamma_x, gamma_eta,
gamma_zeta, kappa_x, kappa_eta, kappa_zeta).                                               (S2)

Rotations are parametrised by the Gibbs (Cayley-Rodrigues) vector ``c = 2 tan(angle/2) n``:

    R = I + 4 / (4 + c.c) (skew(c) + skew(c)^2 / 2),                                      (S3)

rational in c, so that every derived expression stays rational (no trigonometric functions of the
unknowns); it covers rotation angles below 180 deg.  Its curvature, derived below, is
``axial(R^T R') = 4 / (4 + c.c) (c' - c x c' / 2)`` and its spatial variation
``delta theta = 4 / (4 + c.c) (delta c + c x delta c / 2)``.

Loads (potential energies per unit span, all with the deformed configuration):

* centrifugal: ``-1/2 Omega^2 int rho |P X|^2 dA``, X the position of a section point from the
  rotor centre, ``X = hub_radius e1 + x + R Lambda0 r`` (r over the section), P the projection normal
  to the rotor axis (tilted by the precone, symblade.theory.kinematics.rotor_axis): the declared
  centrifugal potential (symblade.theory.beam_energies (B3)) of the exact beam, whose
  second-order part is the linear element's centrifugal energy and whose first variation its
  centrifugal load;                                                                        (S4)
* gravity: ``-m g . (x + R Lambda0 r_M)``;                                                      (S5)
* a distributed dead force f per unit span at the pitch axis: ``-f . x``.                   (S6)

Tip loads are dead (fixed in the blade frame): a force F at the tip's pitch axis with potential
``-F . x_tip``, and a moment M whose virtual work ``M . delta theta`` has no potential in general
(a fixed-axis moment is not conservative for rotations about two axes, Argyris 1982): its load
vector ``T(c)^T M`` and that vector's Jacobian are derived here (``dead_moment_load``).

The element (``element_interpolation``): three nodes at xi = 0, 1/2, 1 carrying (x, c), quadratic
Lagrange interpolation of positions and rotation parameters (total Lagrangian), integrated by the
reduced two-point Gauss rule, which leaves no shear locking and no spurious zero-energy mode
(12 strains at two points against 18 - 6 rigid-body values).

The section stiffness C is the kernels' (symblade.theory.classic for a classic section, the
matrices of a matrix section), at the Gauss points as the linear element interpolates it
(symblade.fem.sections).
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from . import beam_energies
from . import kinematics as kin
from . import memo
from . import parameters

# ---- fields at a span station (the kernel's variables) ---------------------------------------
# deformed position of the pitch axis point B from the undeformed root, blade frame [m]
position = sp.Matrix(sp.symbols("x_B y_B z_B", real=True))
position_slope = sp.Matrix(sp.symbols("dx_B dy_B dz_B", real=True))  # d/ds [-]
# Gibbs rotation parameters of the section rotation R (blade frame) and their span derivative
gibbs = sp.Matrix(sp.symbols("c_x c_y c_z", real=True))
gibbs_slope = sp.Matrix(sp.symbols("dc_x dc_y dc_z", real=True))  # [1/m]
FIELDS = (*position, *position_slope, *gibbs, *gibbs_slope)

# ---- constants at a station ----------------------------------------------------------------
# 6x6 section stiffness at B in the section frame (symmetric: the upper triangle names it)
_STIFFNESS_NAMES = [[f"C_{min(i, j) + 1}{max(i, j) + 1}" for j in range(6)] for i in range(6)]
section_stiffness = sp.Matrix(6, 6, lambda i, j: sp.Symbol(_STIFFNESS_NAMES[i][j], real=True))
STIFFNESS_ENTRIES = tuple(section_stiffness[i, j] for i in range(6) for j in range(i, 6))
rotor_speed_squared = sp.Symbol("rotor_speed_squared", nonnegative=True)  # Omega^2 [rad^2/s^2]
hub_radius = sp.Symbol("hub_radius", nonnegative=True)  # root's distance from the rotor centre
gravity = sp.Matrix(sp.symbols("g_x g_y g_z", real=True))  # [m/s^2], blade frame
distributed_force = sp.Matrix(sp.symbols("f_x f_y f_z", real=True))  # [N/m] at B, blade frame
MASS_CONSTANTS = (kin.mass_per_length, *kin.center_of_gravity, kin.mass_inertia_flap,
                  kin.mass_inertia_lag, kin.mass_product_of_inertia)
# the reference configuration at a station (S1): the undeformed section frame Lambda0 (its
# columns the section axes x, eta, zeta in blade-frame components) and the slope t0 = dx0/ds
# of the undeformed pitch axis (the interpolated one of the element, so that the discrete
# reference is free of strain)
reference_frame = sp.Matrix(3, 3, lambda i, j: sp.Symbol(f"frame_{i + 1}{j + 1}", real=True))
reference_tangent = sp.Matrix(sp.symbols("dx0_B dy0_B dz0_B", real=True))
# the undeformed position x0 of B at the station (the displacement x - x0 of the declared
# energies, symblade.theory.beam_energies)
reference_position = sp.Matrix(sp.symbols("x0_B y0_B z0_B", real=True))
REFERENCE_PARAMETERS = (*reference_frame, *reference_tangent)
# the pre-twist rate k = d pitch / ds [rad/m] of the helical fibres (beam_energies (B2)), the
# section's turning about the axis that the pitch distribution gives (as the linear element)
_STATION = (*REFERENCE_PARAMETERS, kin.twist_rate, kin.precone, hub_radius, rotor_speed_squared, *MASS_CONSTANTS,
            *gravity, *distributed_force, *STIFFNESS_ENTRIES, *reference_position)
# ... and the section constants the declared strain energy contains besides C (a foundation)
STATION_PARAMETERS = (*_STATION, *(s for s in beam_energies.declared_constants(
    beam_energies.strain_energy) if s not in _STATION))

# tip moment [N m], blade frame
tip_moment = sp.Matrix(sp.symbols("M_x M_y M_z", real=True))

# ---- element ---------------------------------------------------------------------------------
xi = sp.Symbol("xi", real=True)  # element coordinate, 0 at its inboard node, 1 at its outboard
NODE_XI = (sp.S.Zero, sp.Rational(1, 2), sp.S.One)
NODE_VALUES = 6  # (x, y, z, c_x, c_y, c_z) per node


def _lagrange(points, k):
    value = sp.S.One
    for j, p in enumerate(points):
        if j != k:
            value *= (xi - p) / (points[k] - p)
    return sp.expand(value)


def shape_functions() -> tuple:
    """Quadratic Lagrange polynomials on the element's three nodes (xi = 0, 1/2, 1)."""
    return tuple(_lagrange(NODE_XI, k) for k in range(len(NODE_XI)))


def gauss_rule() -> tuple:
    """The reduced two-point Gauss rule on [0, 1]: (points, weights), exact for cubics."""
    roots = sp.Poly(sp.legendre(2, 2 * xi - 1), xi).all_roots()
    return tuple(sp.nsimplify(r) for r in roots), (sp.Rational(1, 2), sp.Rational(1, 2))


def element_interpolation():
    """(values, slopes): the shape functions and their xi-derivatives at the Gauss points,
    each a tuple per Gauss point of a tuple per node (divide slopes by the element length)."""
    points, _ = gauss_rule()
    functions = shape_functions()
    values = tuple(tuple(sp.nsimplify(f.subs(xi, p)) for f in functions) for p in points)
    slopes = tuple(tuple(sp.nsimplify(sp.diff(f, xi).subs(xi, p)) for f in functions)
                   for p in points)
    return values, slopes


# ---- rotations -------------------------------------------------------------------------------
def gibbs_rotation(c: sp.Matrix = gibbs) -> sp.Matrix:
    """R(c) of (S3): orthogonal for every c, rotation angle 2 atan(|c| / 2)."""
    k = kin.skew(c)
    return (sp.eye(3) + 4 / (4 + c.dot(c)) * (k + k * k / 2)).applyfunc(sp.factor)


def _rotation_derivative(increment: sp.Matrix) -> sp.Matrix:
    """dR = sum_k dR/dc_k increment_k: the derivative of R along c's increment (or slope)."""
    rotation = gibbs_rotation()
    return sum((rotation.diff(gibbs[k]) * increment[k] for k in range(3)), sp.zeros(3, 3))


@lru_cache(maxsize=None)
def material_curvature() -> sp.Matrix:
    """axial(R^T R') in the blade axes of the undeformed section, from (S3) and c'."""
    return kin.axial_vector(gibbs_rotation().T * _rotation_derivative(gibbs_slope)) \
        .applyfunc(sp.factor)


@lru_cache(maxsize=None)
def spatial_variation_matrix() -> sp.Matrix:
    """T(c) with delta theta = T delta c, skew(delta theta) = delta R R^T (blade frame)."""
    increments = sp.Matrix(sp.symbols("delta_c_x delta_c_y delta_c_z", real=True))
    variation = kin.axial_vector(_rotation_derivative(increments) * gibbs_rotation().T)
    return variation.applyfunc(sp.factor).jacobian(increments).applyfunc(sp.factor)


@lru_cache(maxsize=None)
def section_strains() -> sp.Matrix:
    """e = (Gamma, kappa) of (S1) in the section frame."""
    rotation = gibbs_rotation()
    frame = reference_frame
    force_strain = (rotation.T * position_slope - reference_tangent).applyfunc(sp.factor)
    return sp.Matrix([*(frame.T * force_strain), *(frame.T * material_curvature())])


# ---- energies per unit span ------------------------------------------------------------------
def exact_beam() -> beam_energies.Beam:
    """The station as symblade.theory.beam_energies declares its energies: displacement
    ``x - x0`` of B, rotation (S3), strains (S1), section stiffness C, and the static part of its
    motion: B from the rotor centre ``hub_radius e1 + x``, section axes ``R Lambda0``, mass."""
    rotation = gibbs_rotation()
    return beam_energies.Beam(position - reference_position, rotation, section_strains(),
                              section_stiffness, hub_radius * kin.e1 + position,
                              rotation * reference_frame, mass=beam_energies.declared_section_mass())


def strain_energy_density() -> sp.Expr:
    """(S2): 1/2 e^T C e and the terms added to it (symblade.theory.beam_energies)."""
    return parameters.declared_as(beam_energies.strain_energy(exact_beam()))


def _center_of_gravity_offset() -> sp.Matrix:
    """R Lambda0 r_M: the deformed offset of M from the axis point B."""
    return gibbs_rotation() * reference_frame * sp.Matrix([0, *kin.center_of_gravity])


def centrifugal_potential_density() -> sp.Expr:
    """(S4): the declared centrifugal potential (beam_energies (B3)) of the exact beam."""
    potential = beam_energies.centrifugal_potential(exact_beam())
    return potential.xreplace({beam_energies.rotor_speed**2: rotor_speed_squared})


def gravity_potential_density() -> sp.Expr:
    """(S5): -m g . x_M."""
    return -kin.mass_per_length * gravity.dot(position + _center_of_gravity_offset())


def distributed_load_potential_density() -> sp.Expr:
    """(S6): -f . x."""
    return -distributed_force.dot(position)


def potential_density() -> sp.Expr:
    """The total potential energy per unit span at a station: strain energy plus the
    potentials of the centrifugal field, gravity and the distributed dead force."""
    return (strain_energy_density() + centrifugal_potential_density()
            + gravity_potential_density() + distributed_load_potential_density())


@lru_cache(maxsize=None)
def potential_derivatives():
    """(density, gradient, Hessian) of ``potential_density`` in FIELDS: the element's
    contribution at a Gauss point is ``w L B^T gradient`` and ``w L B^T Hessian B``, exact since
    the fields are linear in the nodal values.

    The strain energy's part by the chain rule through the strains e(FIELDS) (``U`` of strain
    symbols, then e substituted): ``g = U_e J + dU/dq`` and ``H = J^T U_ee J + sum_i U_e,i
    d2e_i/dq^2`` (and the mixed terms of a density that also holds the displacement or the
    rotation), so that the strains' derivatives are shared subexpressions of every term and a
    density of higher degree in the strains (the helical fibres' (B2)) stays a short kernel."""
    strains = sp.Matrix(sp.symbols("strain_e1:7", real=True))
    energy = parameters.declared_as(beam_energies.strain_energy(beam_energies.Beam(
        position - reference_position, gibbs_rotation(), strains, section_stiffness)))
    loads = (centrifugal_potential_density() + gravity_potential_density()
             + distributed_load_potential_density())
    e, jacobian, curvature = strain_derivatives()
    at_state = dict(zip(strains, e))
    stress = [sp.diff(energy, s) for s in strains]
    n = len(FIELDS)
    explicit = [sp.diff(energy, f) for f in FIELDS]
    mixed = [[sp.diff(stress[i], f) for f in FIELDS] for i in range(6)]
    at = lambda expr: sp.sympify(expr).xreplace(at_state)
    # the loads' derivatives are kept by the loads' content (memo): a change of the strain energy
    # leaves them as they are
    load_gradient, load_hessian = memo.remembered("potential-loads", (loads, *FIELDS), lambda: (
        [sp.diff(loads, f) for f in FIELDS],
        {(a, b): sp.diff(loads, FIELDS[a], FIELDS[b]) for a in range(n) for b in range(a, n)}))
    density = at(energy) + loads
    gradient = [at(explicit[a] + sum(stress[i] * jacobian[i, a] for i in range(6)))
                + load_gradient[a] for a in range(n)]
    stress_weights = {w: at(stress[i]) for i, w in enumerate(strain_weights)}
    hessian = {}
    for a in range(n):
        for b in range(a, n):
            term = sp.diff(explicit[a], FIELDS[b]) + sum(
                mixed[i][a] * jacobian[i, b] + mixed[i][b] * jacobian[i, a]
                + sum(sp.diff(stress[i], strains[j]) * jacobian[i, a] * jacobian[j, b]
                      for j in range(6)) for i in range(6))
            hessian[(a, b)] = (at(term) + curvature[(a, b)].xreplace(stress_weights)
                               + load_hessian[(a, b)])
    return density, gradient, hessian


# weights of the strains' second derivatives (the mixed iteration's stress corrections)
strain_weights = sp.Matrix(sp.symbols("s_1:7", real=True))


@lru_cache(maxsize=None)
def strain_derivatives():
    """(e, de/dfields (6x12), sum_i s_i d2e_i/dfields^2 (12x12 upper triangle as a dict)).

    For Newton's method with stresses at the Gauss points (the mixed integration point
    iteration of Magisano, Leonetti and Garcea 2017): the potential's Hessian is
    ``J^T C J + sum_i (C e)_i H_i + loads``; with resultants ``sigma`` carried at the points,
    updated by the linearised strains ``sigma = C (e + J delta)``, the tangent takes
    ``sigma`` in the geometric term, i.e. adds ``sum_i s_i H_i`` with ``s = sigma - C e``."""
    e = section_strains()
    jacobian = e.jacobian(FIELDS)
    weighted = (strain_weights.T * e)[0, 0]
    curvature = {(i, j): sp.diff(weighted, FIELDS[i], FIELDS[j])
                 for i in range(len(FIELDS)) for j in range(i, len(FIELDS))}
    return e, jacobian, curvature


@lru_cache(maxsize=None)
def stress_resultants() -> sp.Matrix:
    """(n, m) in the blade frame then (N, M) = dU/de in the section frame: 12 values.

    (N, M) is the gradient of the declared strain energy (beam_energies.strain_energy) in the
    strains, C e and the helical fibres' part (B2); n, m: force and moment (about the deformed
    B) that the outboard part exerts on the inboard part across the section,
    ``n = R Lambda0 N``, ``m = R Lambda0 M``."""
    strains = sp.Matrix(sp.symbols("resultant_e1:7", real=True))
    energy = parameters.declared_as(beam_energies.strain_energy(beam_energies.Beam(
        position - reference_position, gibbs_rotation(), strains, section_stiffness)))
    at_state = dict(zip(strains, section_strains()))
    material = sp.Matrix([sp.diff(energy, e).xreplace(at_state) for e in strains])
    frame = gibbs_rotation() * reference_frame
    return sp.Matrix([*(frame * material[:3, 0]), *(frame * material[3:, 0]), *material])


@lru_cache(maxsize=None)
def moment_of_generalised_force() -> sp.Matrix:
    """T(c)^-T: the spatial moment whose virtual work M . delta theta equals a generalised force
    r . delta c on the rotation parameters (r = T^T M).  Near 180 deg T shrinks as 4 / |c|^2, so a
    residual in c is small there whatever the moment left unbalanced: Newton's convergence is
    judged on the moments."""
    return spatial_variation_matrix().T.inv().applyfunc(sp.factor)


@lru_cache(maxsize=None)
def dead_moment_load():
    """(load, Jacobian): the generalised force ``T(c)^T M`` of a dead moment M on the rotation
    parameters (virtual work ``M . delta theta``) and its derivative in c (not symmetric)."""
    load = (spatial_variation_matrix().T * tip_moment).applyfunc(sp.factor)
    return load, load.jacobian(gibbs)
